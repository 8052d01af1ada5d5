//! Torque objective tests against the reference mechanism's figures (`crate::reference`),
//! brute force and central differences.

use super::*;
use crate::load::{ConstantLoad, PolynomialLoad, SliderCrank};
use crate::profile::ClassicLaw;
use crate::reference;

fn reference_problem(direction: Direction) -> TorqueProblem {
    TorqueProblem::for_cycle(
        &reference::load(),
        reference::axis().rotor_inertia,
        &reference::cycle(),
        direction,
        LoadTorque::Neglect,
    )
    .unwrap()
}

/// The reference mechanism mounted vertically: gravity along the guide, so T_l ≠ 0.
fn vertical_crank() -> SliderCrank {
    SliderCrank::new(reference::geometry(), [-9.81, 0.0]).unwrap()
}

/// T_RMS and max |T| by brute force: eq. (9) ([`one_mass_torque`], checked on its own by
/// `one_mass_torque_balances_the_power`) straight from the load model at 10⁶ midpoints
/// of the movement time, spread over the law's segments in proportion to their length so
/// that no cell straddles a join (midpoint rule error ~h²/24·|(T²)''| ≈ 1e-12 relative).
fn brute_force<L: Load, M: MotionLaw>(
    load: &L,
    movement: &Movement<M>,
    tl: LoadTorque,
) -> (f64, f64) {
    const N: usize = 1_000_000;
    let (jr, dur) = (reference::axis().rotor_inertia, movement.duration());
    let (mut sum, mut peak) = (0.0, 0.0_f64);
    let mut edges = vec![-1.0];
    edges.extend_from_slice(movement.law().breakpoints());
    edges.push(1.0);
    for w in edges.windows(2) {
        let (a, b) = (w[0], w[1]);
        let cells = (N as f64 * (b - a) / 2.0).round() as usize;
        let h = (b - a) / cells as f64;
        for i in 0..cells {
            let x = a + h * (i as f64 + 0.5);
            let t = one_mass_torque(load, jr, &movement.at(0.5 * dur * (x + 1.0)), tl);
            sum += 0.5 * h * t * t;
            peak = peak.max(t.abs());
        }
    }
    (sqrt(sum), peak)
}

/// Eq. (9) is the power balance of the one-mass axis: (T − T_l) θ̇ = d/dt (½ J θ̇²). Checked
/// along cheb5 on the vertical crank (dJ/dθ and T_l both ≠ 0) against a central difference
/// of the kinetic energy with step 1e-6 s: truncation ~h²/6·|E‴| and rounding ~1e-16·E/h
/// stay below 1e-8 of the power scale (measured 6.5e-9), so 1e-7 relative is safe; a
/// factor 0.6 instead of ½ on the velocity term gives 0.1.
#[test]
fn one_mass_torque_balances_the_power() {
    let (load, jr) = (vertical_crank(), reference::axis().rotor_inertia);
    let movement = Movement::new(
        Chebyshev::cheb5(Direction::Forward),
        reference::STROKE,
        0.07375,
    )
    .unwrap();
    let energy = |t: f64| {
        let k = movement.at(t);
        0.5 * (jr + load.inertia(k.position).0) * k.velocity * k.velocity
    };
    let (h, mut scale, mut worst) = (1e-6, 0.0_f64, 0.0_f64);
    for i in 1..50 {
        let t = movement.duration() * f64::from(i) / 50.0;
        let k = movement.at(t);
        let inertial =
            one_mass_torque(&load, jr, &k, LoadTorque::Include) - load.torque(k.position);
        let power = inertial * k.velocity;
        let derivative = (energy(t + h) - energy(t - h)) / (2.0 * h);
        scale = scale.max(power.abs());
        worst = worst.max((power - derivative).abs());
    }
    assert!(worst <= 1e-7 * scale, "{worst:e} of {scale:e}");
}

#[test]
fn reproduces_the_spec_cheb5_forward_figures() {
    let problem = reference_problem(Direction::Forward);
    let f = problem
        .figures(&Chebyshev::cheb5(Direction::Forward))
        .unwrap();
    eprintln!(
        "cheb5 forward: rms {} peak {} at {} s; {} points, fit lengths {} {} , model error {:e}",
        f.rms,
        f.peak,
        f.peak_time,
        problem.quadrature_points(),
        problem.inertia.coefficients().len(),
        problem.slope.coefficients().len(),
        problem.model_error()
    );
    // The reference mechanism's cheb5 figures, 21.299 and 38.099 N·m, to ±0.1 %.
    assert!((f.rms - 21.299).abs() < 1e-3 * 21.299, "{}", f.rms);
    assert!((f.peak - 38.099).abs() < 1e-3 * 38.099, "{}", f.peak);
    assert!(problem.model_error() < 1e-12);
}

#[test]
fn series_model_agrees_with_the_direct_evaluation_and_brute_force() {
    // Two profiles, with and without the load torque (vertical mounting).
    let cheb7 = Chebyshev::new(Direction::Forward, &[-0.00136028, 0.01042414]).unwrap();
    let cases = [
        (cheb7, LoadTorque::Neglect),
        (Chebyshev::cheb5(Direction::Backward), LoadTorque::Include),
    ];
    let load = vertical_crank();
    let jr = reference::axis().rotor_inertia;
    for (profile, tl) in cases {
        let cycle = reference::cycle();
        let problem = TorqueProblem::for_cycle(&load, jr, &cycle, profile.direction(), tl).unwrap();
        let movement = Movement::new(profile, cycle.stroke, problem.duration()).unwrap();
        let series = problem.figures(&profile).unwrap();
        let direct = rms_and_peak(&load, jr, &movement, tl).unwrap();
        let (rms_bf, peak_bf) = brute_force(&load, &movement, tl);
        // Both converged to 1e-10 and the series are exact to ~1e-13: agree to 1e-9.
        assert!((series.rms - direct.rms).abs() < 1e-9 * direct.rms);
        assert!((series.peak - direct.peak).abs() < 1e-9 * direct.peak);
        assert!((series.peak_time - direct.peak_time).abs() < 1e-6 * problem.duration());
        // 1e-7 against 10⁶ points.
        assert!(
            (direct.rms - rms_bf).abs() < 1e-7 * rms_bf,
            "{} vs {rms_bf}",
            direct.rms
        );
        // The refined peak is the true one: never below a sample, and the grid's best
        // sample (spacing 7e-8 s) is within ~|T''|h²/8 ≈ 1e-10 relative of it.
        assert!(direct.peak >= peak_bf && direct.peak - peak_bf < 1e-9 * peak_bf);
        // The fast working rule agrees with the converged figure.
        let fast = problem.rms_and_gradient(&profile, &mut []);
        assert!((fast - series.rms).abs() < 1e-9 * series.rms);
    }
}

#[test]
fn classic_laws_are_integrated_across_their_joins() {
    let load = reference::load();
    let jr = reference::axis().rotor_inertia;
    for shape in [ClassicShape::Trapezoidal, ClassicShape::ModifiedSine] {
        let law = ClassicLaw::new(shape, Direction::Forward);
        let movement = Movement::new(law, reference::STROKE, 0.07375).unwrap();
        let direct = rms_and_peak(&load, jr, &movement, LoadTorque::Neglect).unwrap();
        let (rms_bf, peak_bf) = brute_force(&load, &movement, LoadTorque::Neglect);
        assert!((direct.rms - rms_bf).abs() < 1e-7 * rms_bf, "{shape:?}");
        // The trapezoid's peak is a one-sided limit at a join, where |dT/dt| ≈ 4e3 N·m/s:
        // the nearest midpoint (3.7e-8 s away) sees up to ~1.5e-4 N·m (4e-6) less.
        assert!(direct.peak >= peak_bf - 1e-9 && direct.peak - peak_bf < 1e-5 * peak_bf);
    }
}

use crate::profile::ClassicShape;

/// Fourth-order central differences of T_RMS by p_m. T depends on p_m through
/// h_m'' ~ m⁴, so T_RMS varies on a coefficient scale δ_m ≈ 0.01·(6/m)⁴; the step
/// h_m = 1e-3·δ_m keeps the truncation ~(h_m/δ_m)⁴·|g| ≈ 1e-12·|g| and the rounding
/// ~1e-16·T_RMS/h_m ≲ 1e-8 (m = 15), so 1e-7 absolute + 1e-7 relative is a safe bound.
fn check_gradient(problem: &TorqueProblem, profile: &Chebyshev) {
    let free = profile.free_coefficients();
    let mut grad = [0.0; MAX_DEGREE];
    problem.rms_and_gradient(profile, &mut grad);
    for m in 0..free.len() {
        let h = 1e-5 * (6.0 / (m + 6) as f64).powi(4);
        let at = |delta: f64| {
            let mut p = free.to_vec();
            p[m] += delta;
            let q = Chebyshev::new(profile.direction(), &p).unwrap();
            problem.rms_and_gradient(&q, &mut [])
        };
        let numeric = (8.0 * (at(h) - at(-h)) - (at(2.0 * h) - at(-2.0 * h))) / (12.0 * h);
        assert!(
            (numeric - grad[m]).abs() < 1e-7 + 1e-7 * grad[m].abs(),
            "p{}: analytic {} numeric {numeric}",
            m + 6,
            grad[m]
        );
    }
}

#[test]
fn analytic_gradient_matches_central_differences() {
    let problem = reference_problem(Direction::Forward);
    check_gradient(
        &problem,
        &Chebyshev::with_degree(Direction::Forward, 7).unwrap(),
    );
    check_gradient(
        &problem,
        &Chebyshev::new(Direction::Forward, &[-0.00136028, 0.01042414]).unwrap(),
    );
    // A degree-15 profile that stays on the stroke (max |φ| ≈ 1.003).
    let free15: Vec<f64> = (6..=15)
        .map(|m| 0.0004 * (-1.0f64).powi(m) / m as f64)
        .collect();
    check_gradient(
        &problem,
        &Chebyshev::new(Direction::Forward, &free15).unwrap(),
    );
    // With the load torque (its slope enters through the series derivative).
    let vertical = TorqueProblem::for_cycle(
        &vertical_crank(),
        reference::axis().rotor_inertia,
        &reference::cycle(),
        Direction::Backward,
        LoadTorque::Include,
    )
    .unwrap();
    check_gradient(
        &vertical,
        &Chebyshev::new(Direction::Backward, &[0.001, -0.01, 0.002]).unwrap(),
    );
}

#[test]
fn bad_inputs_are_typed_errors() {
    let load = reference::load();
    let jr = 0.0032;
    let s = reference::STROKE;
    for (stroke, duration, name) in [
        (0.0, 0.07, "stroke"),
        (s, 0.0, "duration"),
        (s, -0.07, "duration"),
        (s, f64::NAN, "duration"),
        (f64::INFINITY, 0.07, "stroke"),
    ] {
        match TorqueProblem::new(&load, jr, stroke, duration, LoadTorque::Neglect) {
            Err(TorqueError::Invalid(e)) => assert_eq!(e.name, name),
            other => panic!("{other:?}"),
        }
    }
    let mut cycle = reference::cycle();
    cycle.t_ba = -0.05;
    assert!(matches!(
        TorqueProblem::for_cycle(&load, jr, &cycle, Direction::Backward, LoadTorque::Neglect),
        Err(TorqueError::Invalid(_))
    ));
    // J_l(φ) = 0.002 − 0.004 φ² is negative near the ends of the stroke; J_r = 0.001 does
    // not make up for it at A.
    let dipping = PolynomialLoad::new(&[0.002, 0.0, -0.004], 2.0).unwrap();
    assert!(matches!(
        TorqueProblem::new(&dipping, 0.001, 2.0, 0.1, LoadTorque::Neglect),
        Err(TorqueError::Load(LoadError::NonPositiveInertia { .. }))
    ));
    // Zero inertia everywhere.
    let nothing = ConstantLoad::new(0.0).unwrap();
    assert!(matches!(
        TorqueProblem::new(&nothing, 0.0, 1.0, 0.1, LoadTorque::Neglect),
        Err(TorqueError::Load(LoadError::NonPositiveInertia { .. }))
    ));
    // Beyond the slider-crank's stroke.
    assert!(matches!(
        TorqueProblem::new(&load, jr, 4.0, 0.1, LoadTorque::Neglect),
        Err(TorqueError::Load(LoadError::OutsideDomain { .. }))
    ));
    assert!(matches!(
        rms_and_peak(
            &nothing,
            0.0,
            &Movement::new(Chebyshev::cheb5(Direction::Forward), 1.0, 1.0).unwrap(),
            LoadTorque::Neglect
        ),
        Err(TorqueError::Load(_))
    ));
    // Finite inputs whose squared torque overflows: named as such, not as a quadrature
    // that did not settle.
    for huge in [
        ConstantLoad::new(1e300).unwrap(),
        ConstantLoad::new(0.01).unwrap().with_torque(1e300).unwrap(),
    ] {
        match TorqueProblem::new(&huge, jr, 1.0, 0.1, LoadTorque::Include) {
            Err(TorqueError::Overflow { mean_square }) => assert!(!mean_square.is_finite()),
            other => panic!("{other:?}"),
        }
    }
}

#[test]
fn constant_inertia_has_the_closed_form_rms() {
    // J constant: T = J θ̈, and for cheb5 ∫ φ''² dx = 120/7 · (1/8)² ·... computed exactly:
    // φ'' = (−60x + 60x³)/8, ∫₋₁¹ φ''² dx = (3600/64)·∫(x − x³)² dx = (3600/64)·(16/105).
    let (j, stroke, dur) = (0.01, 2.0, 0.5);
    let problem = TorqueProblem::new(
        &ConstantLoad::new(j).unwrap(),
        0.0,
        stroke,
        dur,
        LoadTorque::Neglect,
    )
    .unwrap();
    let f = problem
        .figures(&Chebyshev::cheb5(Direction::Forward))
        .unwrap();
    let c = stroke / (dur * dur);
    let integral = 3600.0 / 64.0 * 16.0 / 105.0;
    let rms = 2.0 * c * j * sqrt(0.5 * integral);
    assert!((f.rms - rms).abs() < 1e-12 * rms);
    // Peak of |φ''| at x = ±1/√3: (60/8)(2/(3√3)).
    let peak = 2.0 * c * j * 7.5 * 2.0 / (3.0 * sqrt(3.0));
    assert!((f.peak - peak).abs() < 1e-12 * peak);
}

#[test]
fn a_spline_table_load_reports_its_model_error() {
    use crate::load::{TableLoad, TablePoint};
    // The reference mechanism exported as a 60-row table (C² splines: the series of
    // dJ/dφ converge only algebraically).
    let crank = reference::load();
    let rows: Vec<TablePoint> = (0..60)
        .map(|i| {
            let theta = reference::STROKE * i as f64 / 59.0;
            TablePoint {
                theta,
                inertia: crank.inertia(theta).0,
                torque: None,
            }
        })
        .collect();
    let table = TableLoad::new(&rows).unwrap();
    let jr = reference::axis().rotor_inertia;
    let cycle = reference::cycle();
    let problem =
        TorqueProblem::for_cycle(&table, jr, &cycle, Direction::Forward, LoadTorque::Neglect)
            .unwrap();
    let cheb5 = Chebyshev::cheb5(Direction::Forward);
    let series = problem.figures(&cheb5).unwrap();
    let movement = Movement::new(cheb5, cycle.stroke, cycle.t_ab).unwrap();
    let direct = rms_and_peak(&table, jr, &movement, LoadTorque::Neglect).unwrap();
    let error = problem.model_error();
    eprintln!(
        "table: model error {error:e}, rms {} vs {}",
        series.rms, direct.rms
    );
    // The series cannot reach 1e-13 on a spline, and says so; its T_RMS is then off by
    // no more than the reported relative error of J and dJ/dφ (T is linear in them).
    assert!(error > 1e-13);
    assert!((series.rms - direct.rms).abs() <= error * direct.rms);
    // The table is close to the mechanism it samples (the cheb5 figure to 0.1 %).
    assert!((direct.rms - 21.299).abs() < 0.02);
}

#[test]
fn segments_are_sorted_and_clipped() {
    let (segs, count) = segments(&[0.5, -0.25, 0.5, 3.0, -1.0]);
    assert_eq!(&segs[..count], &[(-1.0, -0.25), (-0.25, 0.5), (0.5, 1.0)]);
    let (segs, count) = segments(&[]);
    assert_eq!(&segs[..count], &[(-1.0, 1.0)]);
}
