//! Profile tests against closed forms, eq. (8) and (37) of Vanbecelaere et al. 2022, the
//! backward profile of its App. B and brute force.

use super::chebyshev::constraint_correction;
use super::*;
use crate::machine::CycleTimes;
use core::f64::consts::PI;

/// Deterministic pseudo-random numbers in [−1, 1) (a 64-bit LCG), so failures reproduce.
struct Lcg(u64);
impl Lcg {
    fn next(&mut self) -> f64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (self.0 >> 11) as f64 / (1u64 << 52) as f64 - 1.0
    }
}

/// Sum of |p_i| times the end value of T_i^(d): the size of the terms that cancel in the
/// d-th derivative at an end, which bounds its rounding error.
fn term_scale(p: &[f64], d: usize) -> f64 {
    p.iter()
        .enumerate()
        .map(|(i, &c)| {
            let i2 = (i * i) as f64;
            c.abs() * [1.0, i2, i2 * (i2 - 1.0) / 3.0][d]
        })
        .sum()
}

#[test]
fn end_conditions_hold_for_every_degree_and_direction() {
    let mut rng = Lcg(7);
    let mut worst = [0.0_f64; 3];
    for degree in 5..=25 {
        for direction in [Direction::Forward, Direction::Backward] {
            for _ in 0..20 {
                let free: Vec<f64> = (6..=degree).map(|_| 0.05 * rng.next()).collect();
                let cheb = Chebyshev::new(direction, &free).unwrap();
                assert_eq!(cheb.degree(), degree);
                assert_eq!(cheb.free_coefficients(), &free[..]);
                let s = direction.sign();
                for (x, want) in [(-1.0, -s), (1.0, s)] {
                    let k = cheb.evaluate(x);
                    let residual = [k.position - want, k.velocity, k.acceleration];
                    for d in 0..3 {
                        // Absolute 1e-12 on φ; the derivatives at an end are sums of terms
                        // up to i²(i²−1)/3·|p_i| ≈ 1e5·|p_i| at n = 25 that cancel, so
                        // 1e-12 is relative to that term size (rounding is ~1e-16 of it).
                        let scale = term_scale(cheb.coefficients(), d).max(1.0);
                        worst[d] = worst[d].max(residual[d].abs() / scale);
                        assert!(
                            residual[d].abs() <= 1e-12 * scale,
                            "n = {degree}, {direction:?}, x = {x}, d = {d}: {}",
                            residual[d]
                        );
                    }
                }
            }
        }
    }
    eprintln!("worst relative end-condition residuals: {worst:?}");
}

#[test]
fn reproduces_eq_8_and_eq_37() {
    for (p6, p7) in [(0.0, 0.0), (-0.00136028, 0.01042414), (0.3, -0.7)] {
        let f = Chebyshev::new(Direction::Forward, &[p6, p7]).unwrap();
        let b = Chebyshev::new(Direction::Backward, &[p6, p7]).unwrap();
        // Eq. (8) (forward) and eq. (37) (backward), p0..p5.
        let eq8 = [
            -10.0 * p6,
            -5.0 * p7 + 75.0 / 64.0,
            15.0 * p6,
            9.0 * p7 - 25.0 / 128.0,
            -6.0 * p6,
            -5.0 * p7 + 3.0 / 128.0,
        ];
        let eq37 = [
            -10.0 * p6,
            -5.0 * p7 - 75.0 / 64.0,
            15.0 * p6,
            9.0 * p7 + 25.0 / 128.0,
            -6.0 * p6,
            -5.0 * p7 - 3.0 / 128.0,
        ];
        for i in 0..6 {
            // Values of order 1 computed in a few operations: a few ulps.
            assert!((f.coefficients()[i] - eq8[i]).abs() < 1e-15, "p{i} fwd");
            assert!((b.coefficients()[i] - eq37[i]).abs() < 1e-15, "p{i} bwd");
        }
    }
}

#[test]
fn constraint_correction_matches_the_spec_closed_forms() {
    for m in 6..=MAX_DEGREE {
        let mf = m as f64;
        let c = constraint_correction(m);
        let want = if m % 2 == 0 {
            [
                -(mf - 4.0) * (mf - 2.0) * (mf + 2.0) * (mf + 4.0) / 64.0,
                0.0,
                mf * mf * (mf - 4.0) * (mf + 4.0) / 48.0,
                0.0,
                -mf * mf * (mf - 2.0) * (mf + 2.0) / 192.0,
                0.0,
            ]
        } else {
            [
                0.0,
                -(mf - 5.0) * (mf - 3.0) * (mf + 3.0) * (mf + 5.0) / 192.0,
                0.0,
                (mf - 5.0) * (mf - 1.0) * (mf + 1.0) * (mf + 5.0) / 128.0,
                0.0,
                -(mf - 3.0) * (mf - 1.0) * (mf + 1.0) * (mf + 3.0) / 384.0,
            ]
        };
        for j in 0..6 {
            // Values up to ~1.4e4 from exact integer determinants: relative 1e-14.
            assert!(
                (c[j] - want[j]).abs() <= 1e-14 * want[j].abs().max(1.0),
                "m = {m}, c{j}: {} vs {}",
                c[j],
                want[j]
            );
        }
    }
}

#[test]
fn cheb5_is_the_3_4_5_polynomial_in_both_directions() {
    for i in 0..=200 {
        let x = -1.0 + i as f64 / 100.0;
        let f = Chebyshev::cheb5(Direction::Forward).evaluate(x);
        let closed = (15.0 * x - 10.0 * x.powi(3) + 3.0 * x.powi(5)) / 8.0;
        let closed_d1 = (15.0 - 30.0 * x * x + 15.0 * x.powi(4)) / 8.0;
        let closed_d2 = (-60.0 * x + 60.0 * x.powi(3)) / 8.0;
        let closed_d3 = (-60.0 + 180.0 * x * x) / 8.0;
        assert!((f.position - closed).abs() < 1e-15);
        assert!((f.velocity - closed_d1).abs() < 1e-14);
        assert!((f.acceleration - closed_d2).abs() < 1e-14);
        assert!((f.jerk - closed_d3).abs() < 1e-13);
        let b = Chebyshev::cheb5(Direction::Backward).evaluate(x);
        assert!((b.position + closed).abs() < 1e-15);
        // Degree 9 with zero free coefficients is the same curve.
        let n9 = Chebyshev::with_degree(Direction::Forward, 9).unwrap();
        assert!((n9.evaluate(x).position - closed).abs() < 1e-15);
    }
}

#[test]
fn backward_is_the_forward_run_backwards_in_time() {
    let (p6, p7) = (-0.00136028, 0.01042414);
    let fwd = Chebyshev::new(Direction::Forward, &[p6, p7]).unwrap();
    // Vanbecelaere et al. 2022, App. B: φ_bwd(x; p6, p7) = φ_fwd(−x; p6, −p7).
    let bwd = Chebyshev::new(Direction::Backward, &[p6, -p7]).unwrap();
    assert_eq!(fwd.reversed().direction(), Direction::Backward);
    for (a, b) in fwd.reversed().coefficients().iter().zip(bwd.coefficients()) {
        assert!((a - b).abs() < 1e-15);
    }
    for i in 0..=40 {
        let x = -1.0 + i as f64 / 20.0;
        let (f, b) = (fwd.evaluate(-x), bwd.evaluate(x));
        assert!((f.position - b.position).abs() < 1e-15);
        assert!((f.velocity + b.velocity).abs() < 1e-14);
        assert!((f.acceleration - b.acceleration).abs() < 1e-13);
    }
}

#[test]
fn bad_degrees_and_coefficients_are_typed_errors() {
    assert_eq!(
        Chebyshev::with_degree(Direction::Forward, 4),
        Err(ProfileError::Degree { degree: 4, max: 31 })
    );
    assert!(matches!(
        Chebyshev::with_degree(Direction::Forward, 32),
        Err(ProfileError::Degree { degree: 32, .. })
    ));
    assert!(matches!(
        Chebyshev::new(Direction::Forward, &[0.0; 27]),
        Err(ProfileError::Degree { degree: 32, .. })
    ));
    assert!(Chebyshev::new(Direction::Forward, &[0.0; 26]).is_ok());
    let err = Chebyshev::new(Direction::Backward, &[0.0, f64::NAN]).unwrap_err();
    assert!(matches!(err, ProfileError::Invalid(_)), "{err}");
    assert_eq!(
        Chebyshev::with_degree(Direction::Forward, 4)
            .unwrap_err()
            .to_string(),
        "Chebyshev profile degree must be between 5 and 31, got 4"
    );
}

/// The smallest velocity along the direction on a dense grid: the brute-force reference
/// for [`Chebyshev::reversal`].
fn dense_min_velocity(cheb: &Chebyshev) -> (f64, f64) {
    let s = cheb.direction().sign();
    (0..=100_000)
        .map(|i| -1.0 + i as f64 / 50_000.0)
        .map(|x| (x, s * cheb.evaluate(x).velocity))
        .fold((0.0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a })
}

#[test]
fn reversal_is_found_where_brute_force_finds_it() {
    let monotonic = Chebyshev::new(Direction::Forward, &[-0.00136028, 0.01042414]).unwrap();
    assert_eq!(monotonic.reversal(), None);
    assert!(dense_min_velocity(&monotonic).1 > -1e-12);
    for (direction, free) in [
        (Direction::Forward, vec![0.0, 0.2]),
        (Direction::Backward, vec![0.0, 0.2]),
        (Direction::Forward, vec![0.1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.02]),
    ] {
        let cheb = Chebyshev::new(direction, &free).unwrap();
        let (_, v_dense) = dense_min_velocity(&cheb);
        assert!(v_dense < -1e-3, "test profile must reverse");
        let r = cheb.reversal().expect("a reversal");
        // The refined minimum is at least as deep as the grid's (spacing 2e-5, so the grid
        // misses the depth by at most ~|φ'''|·(1e-5)² ≈ 1e-8), and it is where it says.
        let along = direction.sign() * r.velocity;
        assert!(along <= v_dense + 1e-15 && along > v_dense - 1e-7);
        assert_eq!(cheb.evaluate(r.x).velocity, r.velocity);
    }
}

/// Largest |s'|, |s''|, |s'''| on unit axes over a dense grid including the ends.
fn sampled_peaks(law: &ClassicLaw) -> [f64; 3] {
    let mut peaks = [0.0_f64; 3];
    for i in 0..=200_000 {
        let k = law.evaluate(-1.0 + i as f64 / 100_000.0);
        // s' = φ', s'' = 2φ'', s''' = 4φ'''.
        let unit = [k.velocity, 2.0 * k.acceleration, 4.0 * k.jerk];
        for (p, u) in peaks.iter_mut().zip(unit) {
            *p = p.max(u.abs());
        }
    }
    peaks
}

const SHAPES: [ClassicShape; 4] = [
    ClassicShape::Trapezoidal,
    ClassicShape::Cycloidal,
    ClassicShape::Polynomial345,
    ClassicShape::ModifiedSine,
];

#[test]
fn classic_characteristic_values_match_their_closed_forms() {
    // Textbook values to 4 decimals (e.g. Norton, "Cam design and manufacturing
    // handbook"), typed as printed: an independent check of the closed forms.
    #[allow(clippy::approx_constant)]
    let textbook = [(1.5, 4.5), (2.0, 6.2832), (1.875, 5.7735), (1.7596, 5.5280)];
    for (shape, (cv, ca)) in SHAPES.into_iter().zip(textbook) {
        let c = shape.characteristic_values();
        assert!((c.velocity - cv).abs() < 1e-4 && (c.acceleration - ca).abs() < 1e-4);
        for direction in [Direction::Forward, Direction::Backward] {
            let law = ClassicLaw::new(shape, direction);
            // The peaks of smooth maxima are sampled to ~(1e-5)² relative; the grid
            // contains the ends and the joins, where the other peaks sit.
            let [v, a, j] = sampled_peaks(&law);
            assert!((v - c.velocity).abs() < 1e-8 * c.velocity);
            assert!((a - c.acceleration).abs() < 1e-8 * c.acceleration);
            if c.jerk.is_finite() {
                assert!((j - c.jerk).abs() < 1e-8 * c.jerk, "{shape:?}");
            }
        }
    }
    assert!(
        ClassicShape::Trapezoidal
            .characteristic_values()
            .jerk
            .is_infinite()
    );
    assert!((ClassicShape::ModifiedSine.characteristic_values().jerk - 69.47).abs() < 0.01);
    assert!((ClassicShape::Cycloidal.characteristic_values().jerk - 4.0 * PI * PI).abs() < 1e-12);
}

#[test]
fn classic_laws_are_continuous_rest_to_rest() {
    for shape in SHAPES {
        for direction in [Direction::Forward, Direction::Backward] {
            let law = ClassicLaw::new(shape, direction);
            let s = direction.sign();
            // Rest to rest: positions and zero velocity at the ends.
            let (a, b) = (law.evaluate(-1.0), law.evaluate(1.0));
            assert!((a.position + s).abs() < 1e-15 && (b.position - s).abs() < 1e-15);
            assert!(a.velocity.abs() < 1e-15 && b.velocity.abs() < 1e-15);
            // Only the trapezoidal law starts with a finite acceleration.
            let starts_accelerating = shape == ClassicShape::Trapezoidal;
            assert_eq!(a.acceleration.abs() > 1.0, starts_accelerating, "{shape:?}");
            // Outside the movement: at rest.
            assert_eq!(law.evaluate(1.5), Kinematics::rest(s));
            assert_eq!(law.evaluate(-1.5), Kinematics::rest(-s));
            // Continuity across every join (and the time reversal holds).
            for &x in law.breakpoints() {
                let (l, r) = (law.evaluate(x - 1e-9), law.evaluate(x + 1e-9));
                assert!((l.position - r.position).abs() < 1e-8);
                assert!((l.velocity - r.velocity).abs() < 1e-7);
                let jump = (l.acceleration - r.acceleration).abs();
                assert_eq!(jump > 1.0, starts_accelerating, "{shape:?} at {x}");
            }
            let fwd = ClassicLaw::new(shape, Direction::Forward);
            for i in 0..=20 {
                let x = -1.0 + i as f64 / 10.0;
                let reversed = ClassicLaw::new(shape, Direction::Backward).evaluate(-x);
                assert!((reversed.position - fwd.evaluate(x).position).abs() < 1e-15);
            }
        }
    }
    // 3-4-5 on unit axes.
    let law = ClassicLaw::new(ClassicShape::Polynomial345, Direction::Forward);
    for i in 0..=10 {
        let u = i as f64 / 10.0;
        let s = 10.0 * u.powi(3) - 15.0 * u.powi(4) + 6.0 * u.powi(5);
        assert!((0.5 * (law.evaluate(2.0 * u - 1.0).position + 1.0) - s).abs() < 1e-15);
    }
}

#[test]
fn movement_maps_eq_4_and_5_and_its_derivatives_are_consistent() {
    let cheb7 = Chebyshev::new(Direction::Forward, &[-0.00136028, 0.01042414]).unwrap();
    let (stroke, duration) = (3.0, 0.07375);
    let m = Movement::new(cheb7, stroke, duration).unwrap();
    assert!(m.at(0.0).position.abs() < 1e-15);
    assert!((m.at(duration).position - stroke).abs() < 1e-14);
    assert_eq!(m.at(-1.0), Kinematics::rest(0.0));
    assert_eq!(m.at(1.0), Kinematics::rest(stroke));
    // Central differences of θ, θ̇, θ̈ give θ̇, θ̈, θ⃛ (h = 1e-6 s: truncation ~h² of the
    // next derivative, rounding ~1e-16·value/h).
    let h = 1e-6;
    for i in 1..20 {
        let t = duration * i as f64 / 20.0;
        let (lo, mid, hi) = (m.at(t - h), m.at(t), m.at(t + h));
        let check = |num: f64, exact: f64| {
            assert!(
                (num - exact).abs() < 1e-5 * exact.abs().max(1.0),
                "{num} vs {exact}"
            )
        };
        check((hi.position - lo.position) / (2.0 * h), mid.velocity);
        check((hi.velocity - lo.velocity) / (2.0 * h), mid.acceleration);
        check((hi.acceleration - lo.acceleration) / (2.0 * h), mid.jerk);
    }
    // Backward movement runs Δθ → 0.
    let back = Movement::new(Chebyshev::cheb5(Direction::Backward), stroke, 0.0575).unwrap();
    assert!(
        (back.at(0.0).position - stroke).abs() < 1e-14 && back.at(0.0575).position.abs() < 1e-14
    );
    for (s, t) in [
        (0.0, 1.0),
        (-1.0, 1.0),
        (1.0, 0.0),
        (1.0, f64::NAN),
        (f64::INFINITY, 1.0),
    ] {
        assert!(matches!(
            Movement::new(cheb7, s, t),
            Err(ProfileError::Invalid(_))
        ));
    }
}

#[test]
fn ptp_cycle_runs_forward_rest_backward_rest_and_repeats() {
    let times = crate::reference::cycle();
    let cycle = PtpCycle::new(
        ClassicLaw::new(ClassicShape::Cycloidal, Direction::Forward),
        Chebyshev::cheb5(Direction::Backward),
        times,
    )
    .unwrap();
    let stroke = times.stroke;
    let cases = [
        (0.0, Phase::Forward, 0.0),
        (0.05, Phase::Forward, f64::NAN),
        (0.1, Phase::RestB, stroke),
        (0.2, Phase::Backward, f64::NAN),
        (0.25, Phase::RestA, 0.0),
        (0.3, Phase::Forward, 0.0),
        (-0.05, Phase::RestA, 0.0),
    ];
    for (t, phase, position) in cases {
        let s = cycle.at(t);
        assert_eq!(s.phase, phase, "t = {t}");
        if position.is_finite() {
            assert!((s.kinematics.position - position).abs() < 1e-12, "t = {t}");
        }
    }
    // Continuous at the joins of the phases.
    let joins = [
        times.t_ab,
        times.t_ab + times.t_b,
        times.t_ab + times.t_b + times.t_ba,
    ];
    for t in joins {
        let (l, r) = (cycle.at(t - 1e-9).kinematics, cycle.at(t + 1e-9).kinematics);
        assert!((l.position - r.position).abs() < 1e-6 && (l.velocity - r.velocity).abs() < 1e-5);
    }
    // Wrong direction and bad times are typed errors.
    let fwd = Chebyshev::cheb5(Direction::Forward);
    assert!(matches!(
        PtpCycle::new(fwd, fwd, times),
        Err(ProfileError::WrongDirection {
            movement: "B→A",
            ..
        })
    ));
    let bad = CycleTimes { t_ba: 0.0, ..times };
    assert!(matches!(
        PtpCycle::new(fwd, fwd.reversed(), bad),
        Err(ProfileError::Invalid(_))
    ));
    assert!(cycle.at(f64::NAN).kinematics.position.is_nan());
}

#[test]
fn lane_evaluation_equals_point_evaluation() {
    use crate::numerics::LANES;
    let cheb = Chebyshev::new(Direction::Backward, &[0.01, -0.02, 0.003, 0.001]).unwrap();
    let law = ClassicLaw::new(ClassicShape::Cycloidal, Direction::Forward);
    let x: [f64; LANES] = [-1.5, -1.0, -0.6, -0.1, 0.0, 0.45, 1.0, 2.0];
    let (a, b) = (cheb.evaluate_lanes(&x), law.evaluate_lanes(&x));
    for l in 0..LANES {
        assert_eq!(a[l], cheb.evaluate(x[l]), "x = {}", x[l]);
        assert_eq!(b[l], law.evaluate(x[l]));
    }
}

mod properties {
    use super::*;
    use proptest::prelude::*;

    fn profiles() -> impl Strategy<Value = Chebyshev> {
        (
            prop::bool::ANY,
            prop::collection::vec(-0.05f64..0.05, 0..=MAX_DEGREE - 5),
        )
            .prop_map(|(forward, free)| {
                let direction = if forward {
                    Direction::Forward
                } else {
                    Direction::Backward
                };
                Chebyshev::new(direction, &free).unwrap()
            })
    }

    proptest! {
        /// End conditions for any degree and coefficients, relative to the size of the
        /// cancelling terms (see `end_conditions_hold_for_every_degree_and_direction`).
        #[test]
        fn end_conditions_hold(cheb in profiles()) {
            let s = cheb.direction().sign();
            for (x, want) in [(-1.0, -s), (1.0, s)] {
                let k = cheb.evaluate(x);
                let residual = [k.position - want, k.velocity, k.acceleration];
                for (d, r) in residual.iter().enumerate() {
                    let scale = term_scale(cheb.coefficients(), d).max(1.0);
                    prop_assert!(r.abs() <= 1e-12 * scale);
                }
            }
        }

        /// Running a profile backwards twice gives it back exactly; once, it mirrors in time.
        #[test]
        fn time_reversal_round_trips(cheb in profiles(), x in -1.0f64..1.0) {
            prop_assert_eq!(cheb.reversed().reversed(), cheb);
            let (a, b) = (cheb.evaluate(x), cheb.reversed().evaluate(-x));
            let scale = term_scale(cheb.coefficients(), 1).max(1.0);
            prop_assert!((a.position - b.position).abs() <= 1e-14 * scale);
            prop_assert!((a.velocity + b.velocity).abs() <= 1e-14 * scale);
        }

        /// The free coefficients given are the ones kept.
        #[test]
        fn free_coefficients_round_trip(cheb in profiles()) {
            let again = Chebyshev::new(cheb.direction(), cheb.free_coefficients()).unwrap();
            prop_assert_eq!(again, cheb);
        }
    }
}
