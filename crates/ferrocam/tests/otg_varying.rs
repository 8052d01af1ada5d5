//! Varying dynamics without torque-rate limit against an independent fine-grid phase-plane
//! integration (the TOPP reference of issue 7): J(q) = 0.01·(2 + cos q) kg·m²,
//! T_l(q) = 1.5 sin q N·m, |τ| ≤ 10 N·m, |ω| ≤ 20 rad/s, G = 1, rest to rest from 0.

use ferrocam::load::Load;
use ferrocam::otg::{VaryingLimits, rest_to_rest_duration};

struct Pendulum;
impl Load for Pendulum {
    fn inertia(&self, q: f64) -> (f64, f64) {
        (0.01 * (2.0 + q.cos()), -0.01 * q.sin())
    }
    fn torque(&self, q: f64) -> f64 {
        1.5 * q.sin()
    }
}

const LIMITS: VaryingLimits = VaryingLimits {
    constant_inertia: 0.0,
    gear: 1.0,
    torque_min: -10.0,
    torque_max: 10.0,
    speed_max: 20.0,
};

/// Fine-grid phase plane: E = ω²/2 on a uniform grid of `n` intervals, forward with
/// τ_max from 0 and backward with τ_min from q_f (classical RK4 in q), both clamped at
/// the speed limit; the profile is their minimum, and the time of each interval is
/// 2Δq/(ω_i + ω_{i+1}), exact for constant acceleration within the interval.
fn fine_grid(q_f: f64, n: usize) -> f64 {
    let e_max = 0.5 * LIMITS.speed_max * LIMITS.speed_max;
    let slope = |q: f64, e: f64, tau: f64| {
        let (j, dj) = Pendulum.inertia(q);
        (tau - Pendulum.torque(q) - dj * e) / j
    };
    let dq = q_f / n as f64;
    let rk4 = |q: f64, e: f64, h: f64, tau: f64| {
        let k1 = slope(q, e, tau);
        let k2 = slope(q + h / 2.0, e + h / 2.0 * k1, tau);
        let k3 = slope(q + h / 2.0, e + h / 2.0 * k2, tau);
        let k4 = slope(q + h, e + h * k3, tau);
        (e + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)).min(e_max)
    };
    let mut fwd = vec![0.0; n + 1];
    for i in 0..n {
        fwd[i + 1] = rk4(i as f64 * dq, fwd[i], dq, LIMITS.torque_max);
    }
    let mut bwd = vec![0.0; n + 1];
    for i in (0..n).rev() {
        bwd[i] = rk4((i + 1) as f64 * dq, bwd[i + 1], -dq, LIMITS.torque_min);
    }
    let speed = |i: usize| (2.0 * fwd[i].min(bwd[i])).sqrt();
    (0..n).map(|i| 2.0 * dq / (speed(i) + speed(i + 1))).sum()
}

#[test]
fn durations_match_the_fine_grid_phase_plane() {
    for q_f in [1.0, 2.5] {
        let ours = rest_to_rest_duration(&Pendulum, &LIMITS, 0.0, q_f).unwrap();
        // Richardson on the O(Δq²) grid: 400 000 and 800 000 intervals.
        let (coarse, fine) = (fine_grid(q_f, 400_000), fine_grid(q_f, 800_000));
        let reference = fine + (fine - coarse) / 3.0;
        let rel = (ours - reference).abs() / reference;
        println!("q_f = {q_f}: {ours:.12} s, fine grid {reference:.12} s, relative {rel:e}");
        // 1e-5: the bound; the grid itself is good to ~1e-8 after extrapolation.
        assert!(rel < 1e-5, "{q_f}: {ours} vs {reference}");
    }
}

#[test]
fn bad_limits_name_the_position() {
    let weak = VaryingLimits {
        torque_max: 1.0,
        torque_min: -1.0,
        ..LIMITS
    };
    let err = rest_to_rest_duration(&Pendulum, &weak, 0.0, 2.5).unwrap_err();
    // T_l = 1.5 sin q exceeds 1 N·m first at q = asin(2/3) = 0.7297 rad; the error names
    // the first point the integration evaluated beyond it.
    assert!(err.to_string().starts_with("at theta = "), "{err}");
    let ferrocam::otg::OtgError::NotHoldable { theta, hold, .. } = err else {
        panic!("{err}");
    };
    assert!(
        (0.7297..0.8).contains(&theta) && hold > 1.0,
        "{theta} {hold}"
    );
    assert!(rest_to_rest_duration(&Pendulum, &LIMITS, 1.0, 1.0).is_err());
}

/// The move back equals the move forward of the mirrored pendulum, and the worst-case
/// constant plan is slower than the exact one.
#[test]
fn backward_move_and_worst_case() {
    let there = rest_to_rest_duration(&Pendulum, &LIMITS, 0.0, 2.5).unwrap();
    let back = rest_to_rest_duration(&Pendulum, &LIMITS, 2.5, 0.0).unwrap();
    // The model is invariant under time reversal (θ̈ and θ̇² keep their signs) and the torque
    // limits are symmetric, so the move back takes as long; and q → −q maps 0 → −2.5 onto
    // 0 → 2.5 (J even, T_l odd). 1e-9: integration tolerance.
    let mirrored = rest_to_rest_duration(&Pendulum, &LIMITS, 0.0, -2.5).unwrap();
    assert!(
        (mirrored - there).abs() < 1e-9 * there,
        "{mirrored} {there}"
    );
    assert!((back - there).abs() < 1e-9 * there, "{back} {there}");
    let worst = ferrocam::otg::worst_case_duration(&Pendulum, &LIMITS, 0.0, 2.5)
        .unwrap()
        .unwrap();
    println!("0 → 2.5 rad: exact {there:.6} s, back {back:.6} s, worst-case constant {worst:.6} s");
    assert!(worst > there);
}
