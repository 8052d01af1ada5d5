//! Optimizer tests against the reference mechanism's figures (`crate::reference`) and the
//! optimizer's own invariants.

use super::*;
use crate::profile::MotionLaw;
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

#[test]
fn reproduces_the_spec_cheb7_forward_optimum() {
    let best = optimize(
        &reference_problem(Direction::Forward),
        Direction::Forward,
        7,
        &OptimizeOptions::default(),
    )
    .unwrap();
    let p = best.profile.free_coefficients();
    eprintln!(
        "cheb7 fwd: p = {p:?}, rms {} -> {} ({:.4}), peak {} -> {} ({:.4}), {} iterations, {} evaluations",
        best.rms_before,
        best.rms_after,
        best.rms_change(),
        best.peak_before,
        best.peak_after,
        best.peak_change(),
        best.iterations,
        best.evaluations
    );
    assert!(best.converged && best.is_monotonic());
    // The reference optimum's p6, p7 are known to 8 decimals; checked to ±1e-6.
    assert!((p[0] - -0.00136028).abs() < 1e-6, "p6 = {}", p[0]);
    assert!((p[1] - 0.01042414).abs() < 1e-6, "p7 = {}", p[1]);
    // The reference optimum: 13.398 and 21.113 N·m (printed to 3 decimals), −37.1 % and −44.6 % (to
    // 0.1 %): tolerances are half the last printed digit.
    assert!((best.rms_after - 13.398).abs() < 5e-4, "{}", best.rms_after);
    assert!(
        (best.peak_after - 21.113).abs() < 5e-4,
        "{}",
        best.peak_after
    );
    assert!((best.rms_change() - -0.371).abs() < 5e-4);
    assert!((best.peak_change() - -0.446).abs() < 5e-4);
    assert!((best.rms_before - 21.299).abs() < 5e-4 && (best.peak_before - 38.099).abs() < 5e-4);
}

#[test]
fn the_backward_optimum_is_the_mirrored_forward_one() {
    let options = OptimizeOptions::default();
    let fwd = optimize(
        &reference_problem(Direction::Forward),
        Direction::Forward,
        9,
        &options,
    )
    .unwrap();
    // Backward over the same time (Vanbecelaere et al. 2022, App. B): φ_bwd(x; p) = φ_fwd(−x; (−1)^m p_m).
    let cycle = reference::cycle();
    let same_time = TorqueProblem::new(
        &reference::load(),
        reference::axis().rotor_inertia,
        cycle.stroke,
        cycle.t_ab,
        LoadTorque::Neglect,
    )
    .unwrap();
    let bwd = optimize(&same_time, Direction::Backward, 9, &options).unwrap();
    let mirrored = fwd.profile.reversed();
    for (a, b) in mirrored
        .coefficients()
        .iter()
        .zip(bwd.profile.coefficients())
    {
        // Both optima are converged to ~1e-10 in the coefficients.
        assert!((a - b).abs() < 1e-8, "{a} vs {b}");
    }
    assert!((fwd.rms_change() - bwd.rms_change()).abs() < 1e-9);
    assert!((fwd.peak_change() - bwd.peak_change()).abs() < 1e-7);
    // In t_BA the cheb7 p6 is unchanged and p7 negated (App. B and eq. 38 of Vanbecelaere et al. 2022).
    let short = optimize(
        &reference_problem(Direction::Backward),
        Direction::Backward,
        7,
        &options,
    )
    .unwrap();
    assert!(short.converged && short.is_monotonic());
    eprintln!("cheb7 bwd in t_BA: {:?}", short.profile.free_coefficients());
}

#[test]
fn a_higher_degree_is_never_worse() {
    let problem = reference_problem(Direction::Forward);
    let options = OptimizeOptions::default();
    let mut last = f64::INFINITY;
    for degree in (5..=17).step_by(2) {
        let best = optimize(&problem, Direction::Forward, degree, &options).unwrap();
        eprintln!(
            "n = {degree}: rms {} ({:.4}), peak {} , {} it, {} ev, converged {}, monotonic {}",
            best.rms_after,
            best.rms_change(),
            best.peak_after,
            best.iterations,
            best.evaluations,
            best.converged,
            best.is_monotonic()
        );
        assert!(best.converged);
        // The degree-n optimum is a feasible degree-(n+2) profile: only rounding may
        // make the larger one look worse.
        assert!(best.rms_after <= last * (1.0 + 1e-12), "n = {degree}");
        last = best.rms_after;
    }
}

#[test]
fn a_warm_start_at_the_optimum_stops_at_once() {
    let problem = reference_problem(Direction::Forward);
    let options = OptimizeOptions::default();
    let first = optimize(&problem, Direction::Forward, 7, &options).unwrap();
    let again = optimize_from(&problem, &first.profile, &options).unwrap();
    assert!(again.converged && again.iterations <= 1);
    assert!((again.rms_after - first.rms_after).abs() < 1e-12 * first.rms_after);
}

#[test]
fn the_whole_cycle_uses_t_ab_and_t_ba() {
    let both = optimize_cycle(
        &reference::load(),
        reference::axis().rotor_inertia,
        &reference::cycle(),
        7,
        LoadTorque::Neglect,
        &OptimizeOptions::default(),
    )
    .unwrap();
    // Without load torque the backward optimum is the mirrored forward optimum for its own
    // time; the reductions are the same in both directions (eq. 10 and 38 of
    // Vanbecelaere et al. 2022 mirror each other without T_l).
    assert!((both.forward.rms_change() - both.backward.rms_change()).abs() < 1e-3);
    // Shorter time: more torque (T ∝ 1/t² for the same shape).
    let ratio = both.backward.rms_before / both.forward.rms_before;
    let t = reference::cycle();
    assert!((ratio - (t.t_ab / t.t_ba).powi(2)).abs() < 1e-9);
}

#[test]
fn bad_settings_are_typed_errors() {
    let problem = reference_problem(Direction::Forward);
    for degree in [0, 4, 32] {
        assert!(matches!(
            optimize(
                &problem,
                Direction::Forward,
                degree,
                &OptimizeOptions::default()
            ),
            Err(OptimizeError::Profile(ProfileError::Degree { .. }))
        ));
    }
    for tolerance in [0.0, -1.0, f64::NAN] {
        let options = OptimizeOptions {
            gradient_tolerance: tolerance,
            ..OptimizeOptions::default()
        };
        assert!(matches!(
            optimize(&problem, Direction::Forward, 7, &options),
            Err(OptimizeError::Invalid(_))
        ));
    }
    // Out of iterations: a result, honestly marked.
    let options = OptimizeOptions {
        max_iterations: 1,
        ..OptimizeOptions::default()
    };
    let early = optimize(&problem, Direction::Forward, 7, &options).unwrap();
    assert!(!early.converged && early.iterations == 1);
}
/// Constant inertia and a load torque 5 sin(2πθ/Δθ) N·m over a 3 rad stroke: in a slow
/// movement the least RMS torque swings back against the load near the end.
struct Wavy;
impl crate::load::Load for Wavy {
    fn inertia(&self, _theta: f64) -> (f64, f64) {
        (0.01, 0.0)
    }
    fn torque(&self, theta: f64) -> f64 {
        5.0 * crate::math::sin(2.0 * core::f64::consts::PI * theta / 3.0)
    }
}

#[test]
fn a_reversing_optimum_is_reported() {
    let options = OptimizeOptions::default();
    let slow = TorqueProblem::new(&Wavy, 0.0, 3.0, 1.0, LoadTorque::Include).unwrap();
    let best = optimize(&slow, Direction::Forward, 7, &options).unwrap();
    assert!(best.converged && !best.is_monotonic());
    let r = best.reversal.unwrap();
    // The profile really runs backwards there (velocity against the direction).
    assert!(r.velocity < -0.1 && best.profile.evaluate(r.x).velocity == r.velocity);
    // Faster, the same load is passed monotonically.
    let fast = TorqueProblem::new(&Wavy, 0.0, 3.0, 0.3, LoadTorque::Include).unwrap();
    assert!(
        optimize(&fast, Direction::Forward, 7, &options)
            .unwrap()
            .is_monotonic()
    );
}

#[test]
fn the_peak_of_a_flattened_optimum_is_the_true_one() {
    // The cheb15 optimum spreads the torque over several lobes of nearly equal height:
    // the hardest case for picking the right lobe.
    let problem = reference_problem(Direction::Forward);
    let best = optimize(
        &problem,
        Direction::Forward,
        15,
        &OptimizeOptions::default(),
    )
    .unwrap();
    let sampled = (0..=100_000)
        .map(|i| {
            problem
                .torque_at(&best.profile, -1.0 + i as f64 / 50_000.0)
                .abs()
        })
        .fold(0.0, f64::max);
    // Never below a sample; above the best sample by at most ~½|T''|(1e-5)² ≈ 1e-8.
    assert!(best.peak_after >= sampled && best.peak_after - sampled < 1e-7 * sampled);
}

#[test]
fn a_too_coarse_working_rule_is_refined() {
    // An 8-point rule integrates T² of the optimum only to ~1e-4: the optimizer notices the
    // mismatch with the converged figure and refines the rule until they agree.
    let fine = reference_problem(Direction::Forward);
    let coarse = fine.with_quadrature_points(8).unwrap();
    let options = OptimizeOptions::default();
    let reference = optimize(&fine, Direction::Forward, 7, &options).unwrap();
    // The 8-point rule really is off at the optimum, so the refinement must run.
    let off = coarse.rms_and_gradient(&reference.profile, &mut []) / reference.rms_after - 1.0;
    assert!(off.abs() > 1e-8, "{off:e}");
    let refined = optimize(&coarse, Direction::Forward, 7, &options).unwrap();
    assert!(refined.converged);
    for (a, b) in refined
        .profile
        .free_coefficients()
        .iter()
        .zip(reference.profile.free_coefficients())
    {
        assert!((a - b).abs() < 1e-8, "{a} vs {b}");
    }
    assert!((refined.rms_after - reference.rms_after).abs() < 1e-10 * reference.rms_after);
}

/// The reference mechanism as a 1° table (like `examples/reference-table.csv`): the
/// not-a-knot spline is within 2e-8 of J and 8e-6 of dJ/dθ (relative), the series stop at
/// the spline's floor (`ChebyshevFit`'s plateau rule, measured 1.4e-6) instead of running
/// to degree 256, and the optimum's T_RMS and T_max are the formula's within that reported
/// model error (T is linear in J and dJ/dφ).
#[test]
fn a_one_degree_table_gives_the_formulas_optimum() {
    use crate::load::{TableLoad, TablePoint};
    let crank = reference::load();
    let degrees = reference::STROKE.to_degrees();
    let rows: Vec<TablePoint> = (0..=174)
        .map(|d| f64::from(d).min(degrees).to_radians())
        .map(|theta| TablePoint {
            theta,
            inertia: crank.inertia(theta).0,
            torque: None,
        })
        .collect();
    let table = TableLoad::new(&rows).unwrap();
    let (jr, cycle) = (reference::axis().rotor_inertia, reference::cycle());
    let solve = |load: &dyn Load| {
        let problem =
            TorqueProblem::for_cycle(load, jr, &cycle, Direction::Forward, LoadTorque::Neglect)
                .unwrap();
        let best = optimize(&problem, Direction::Forward, 7, &OptimizeOptions::default()).unwrap();
        (problem.model_error(), best.rms_after, best.peak_after)
    };
    let (error, rms, peak) = solve(&table);
    let (_, rms_formula, peak_formula) = solve(&crank);
    eprintln!(
        "1° table: model error {error:e}, T_RMS {rms} vs {rms_formula}, T_max {peak} vs {peak_formula}"
    );
    assert!(error < 1e-5, "{error:e}");
    assert!((rms - rms_formula).abs() <= error * rms_formula);
    assert!((peak - peak_formula).abs() <= error * peak_formula);
}
