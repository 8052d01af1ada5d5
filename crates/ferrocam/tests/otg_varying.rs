//! Varying dynamics without torque-rate limit against an independent fine-grid phase-plane
//! integration (the time-optimal path-parametrisation reference): J(q) = 0.01·(2 + cos q)
//! kg·m², T_l(q) = 1.5 sin q N·m, |τ| ≤ 10 N·m, |ω| ≤ 20 rad/s, G = 1, rest to rest from 0;
//! and the jerk-limited planner replayed on an independent RK4. Durations and refusals go
//! through the front door `otg::plan`; the phase records, trajectories and the internals
//! of the jerk-limited search through the planners' own types.

use ferrocam::load::Load;
use ferrocam::otg::{
    Mode, VaryingJerkLimits, VaryingJerkTrajectory, VaryingLimits, VaryingTrajectory,
    worst_case_execution,
};

#[path = "common/true_model.rs"]
mod true_model;
use true_model::{JERK, LIMITS, Pendulum, planned_duration, rk4_step, symmetric_jerk_limits};

/// Fine-grid phase plane of the pendulum with `limits`, from rest at `from` to rest at `to`
/// (either direction): E = ω²/2 on a uniform grid of `n` intervals, forward from `from`
/// with the torque towards the goal and backward from `to` with the braking one (classical
/// RK4 in θ, dE/dθ = (G τ − T_l − J' E)/J for steps of either sign), both clamped at the
/// speed limit of the move's direction (`speed_max` towards larger θ, −`speed_min`
/// towards smaller); the profile is their minimum, and the time of each interval is
/// 2|Δθ|/(ω_i + ω_{i+1}), exact for constant acceleration within the interval.
fn fine_grid(limits: &VaryingLimits, (from, to): (f64, f64), n: usize) -> f64 {
    let (push, brake, w) = if to > from {
        (limits.torque_max, limits.torque_min, limits.speed_max)
    } else {
        (limits.torque_min, limits.torque_max, -limits.speed_min)
    };
    let e_max = 0.5 * w * w;
    let slope = |q: f64, e: f64, tau: f64| {
        let (j, dj) = Pendulum.inertia(q);
        (limits.gear * tau - Pendulum.torque(q) - dj * e) / (limits.constant_inertia + j)
    };
    let dq = (to - from) / n as f64;
    let rk4 = |q: f64, e: f64, h: f64, tau: f64| {
        let k1 = slope(q, e, tau);
        let k2 = slope(q + h / 2.0, e + h / 2.0 * k1, tau);
        let k3 = slope(q + h / 2.0, e + h / 2.0 * k2, tau);
        let k4 = slope(q + h, e + h * k3, tau);
        (e + h / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)).min(e_max)
    };
    let at = |i: usize| from + i as f64 * dq;
    let mut fwd = vec![0.0; n + 1];
    for i in 0..n {
        fwd[i + 1] = rk4(at(i), fwd[i], dq, push);
    }
    let mut bwd = vec![0.0; n + 1];
    for i in (0..n).rev() {
        bwd[i] = rk4(at(i + 1), bwd[i + 1], -dq, brake);
    }
    let speed = |i: usize| (2.0 * fwd[i].min(bwd[i])).sqrt();
    (0..n)
        .map(|i| 2.0 * dq.abs() / (speed(i) + speed(i + 1)))
        .sum()
}

/// The fine grid's Richardson extrapolation on its O(Δθ²) error: 400 000 and 800 000
/// intervals.
fn fine_grid_reference(limits: &VaryingLimits, the_move: (f64, f64)) -> f64 {
    let (coarse, fine) = (
        fine_grid(limits, the_move, 400_000),
        fine_grid(limits, the_move, 800_000),
    );
    fine + (fine - coarse) / 3.0
}

#[test]
fn durations_match_the_fine_grid_phase_plane() {
    for q_f in [1.0, 2.5] {
        let ours =
            planned_duration(&Pendulum, &LIMITS, None, (0.0, q_f), Mode::Continuous).unwrap();
        let reference = fine_grid_reference(&LIMITS, (0.0, q_f));
        let rel = (ours - reference).abs() / reference;
        println!("q_f = {q_f}: {ours:.12} s, fine grid {reference:.12} s, relative {rel:e}");
        // 1e-5: the bound the planner was specified to; the grid itself is good to ~1e-8 after extrapolation.
        assert!(rel < 1e-5, "{q_f}: {ours} vs {reference}");
    }
}

/// An asymmetric speed range, −12 ≤ ω ≤ 20 rad/s: moves to larger θ cruise at 20 rad/s,
/// moves to smaller θ at 12 rad/s, against the fine grid of the same range; the move to
/// larger θ takes as long as with the symmetric ±20 rad/s, the mirrored one (0 → −2.5 rad,
/// J even and T_l odd) as long as 0 → 2.5 rad with ±12 rad/s. The trajectory replays on the
/// independent RK4 within the range, and so does the jerk-limited plan; a speed range that
/// does not hold zero is refused naming the bound.
#[test]
fn asymmetric_speed_range_against_the_fine_grid() {
    let range = VaryingLimits {
        speed_min: -12.0,
        ..LIMITS
    };
    let slow = VaryingLimits {
        speed_min: -12.0,
        speed_max: 12.0,
        ..LIMITS
    };
    for (from, to) in [(0.0, 2.5), (0.0, -2.5), (2.5, 0.0), (-0.5, 1.4)] {
        let ours = planned_duration(&Pendulum, &range, None, (from, to), Mode::Continuous).unwrap();
        let reference = fine_grid_reference(&range, (from, to));
        let rel = (ours - reference).abs() / reference;
        let traj = VaryingTrajectory::new(&Pendulum, &range, from, to).unwrap();
        println!(
            "{from} → {to} in [-12, 20] rad/s: {ours:.12} s, fine grid {reference:.12} s, relative {rel:.1e}, phases {:?}",
            traj.phases()
        );
        // Measured ≤ 3e-10 (as the symmetric cases): 1e-8 is the fine grid's own accuracy.
        assert!(rel < 1e-8, "{from} → {to}: {ours} vs {reference}");
        // All four moves cruise, at the limit of their direction.
        assert!(traj.phases()[1] > 0.0, "{from} → {to}");
        let (end, _, peak, excess) = replay(&Pendulum, &range, &traj, from, to, 20_000);
        let w = if to > from { 20.0 } else { 12.0 };
        assert!((end[0] - to).abs() < 1e-8 * (to - from).abs(), "{end:?}");
        assert!(
            peak <= w * (1.0 + 1e-9) && peak > w * (1.0 - 1e-9),
            "{peak}"
        );
        assert!(excess <= 0.0, "{excess}");
        let jerk = VaryingJerkLimits {
            base: range,
            ..JERK
        };
        let plan = VaryingJerkTrajectory::new(&Pendulum, &jerk, from, to).unwrap();
        let peak = assert_replays(&Pendulum, &jerk, (from, to), &plan, 20_000, 1e-9);
        assert!(peak <= w * (1.0 + 1e-9), "{from} → {to}: {peak}");
    }
    let same = |a: f64, b: f64| (a - b).abs() <= 1e-12 * a;
    let duration = |l: &VaryingLimits, to: f64| {
        planned_duration(&Pendulum, l, None, (0.0, to), Mode::Continuous).unwrap()
    };
    assert!(same(duration(&range, 2.5), duration(&LIMITS, 2.5)));
    assert!(same(duration(&range, -2.5), duration(&slow, 2.5)));
    for (bad, name) in [(0.0, "speed_min"), (f64::NAN, "speed_min")] {
        let l = VaryingLimits {
            speed_min: bad,
            ..LIMITS
        };
        let err = planned_duration(&Pendulum, &l, None, (0.0, 1.0), Mode::Continuous).unwrap_err();
        assert!(err.to_string().contains(name), "{err}");
    }
}

#[test]
fn bad_limits_name_the_position() {
    let weak = VaryingLimits {
        torque_max: 1.0,
        torque_min: -1.0,
        ..LIMITS
    };
    let err = planned_duration(&Pendulum, &weak, None, (0.0, 2.5), Mode::Continuous).unwrap_err();
    // T_l = 1.5 sin q exceeds 1 N·m on (asin(2/3), π − asin(2/3)) = (0.7297, 2.4119) rad;
    // the error names the first point there that one of the two paths evaluated.
    assert!(err.to_string().starts_with("at theta = "), "{err}");
    let ferrocam::otg::OtgError::NotHoldable { theta, hold, .. } = err else {
        panic!("{err}");
    };
    assert!(
        1.5 * theta.sin() > 1.0 && (hold - 1.5 * theta.sin()).abs() < 1e-15,
        "{theta} {hold}"
    );
    assert!(planned_duration(&Pendulum, &LIMITS, None, (1.0, 1.0), Mode::Continuous).is_err());
    // The move back is planned mirrored (q = −θ); its error is in the caller's frame.
    let err = planned_duration(&Pendulum, &weak, None, (2.5, 0.0), Mode::Continuous).unwrap_err();
    let ferrocam::otg::OtgError::NotHoldable { theta, hold, .. } = err else {
        panic!("{err}");
    };
    assert!(
        1.5 * theta.sin() > 1.0 && (hold - 1.5 * theta.sin()).abs() < 1e-15,
        "{theta} {hold}"
    );
    let weak_jerk = VaryingJerkLimits { base: weak, ..JERK };
    let err = VaryingJerkTrajectory::new(&Pendulum, &weak_jerk, 0.0, 2.5).unwrap_err();
    assert!(
        matches!(err, ferrocam::otg::OtgError::NotHoldable { theta, .. } if 1.5 * theta.sin() > 1.0),
        "{err}"
    );
    let bad_rate = VaryingJerkLimits {
        torque_rate_min: 0.0,
        ..JERK
    };
    let err = VaryingJerkTrajectory::new(&Pendulum, &bad_rate, 0.0, 1.0).unwrap_err();
    assert!(err.to_string().contains("torque_rate_min"), "{err}");
}

/// The move back equals the move forward of the mirrored pendulum, and the worst-case
/// constant plan is slower than the exact one.
#[test]
fn backward_move_and_worst_case() {
    let there = planned_duration(&Pendulum, &LIMITS, None, (0.0, 2.5), Mode::Continuous).unwrap();
    let back = planned_duration(&Pendulum, &LIMITS, None, (2.5, 0.0), Mode::Continuous).unwrap();
    // The model is invariant under time reversal (θ̈ and θ̇² keep their signs) and the torque
    // limits are symmetric, so the move back takes as long; and q → −q maps 0 → −2.5 onto
    // 0 → 2.5 (J even, T_l odd). 1e-9: integration tolerance.
    let mirrored =
        planned_duration(&Pendulum, &LIMITS, None, (0.0, -2.5), Mode::Continuous).unwrap();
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

/// Simulates the seven phases (torque rate, duration) of a plan on the true model from rest
/// at `from` with an independent fixed-step RK4 (`n` steps per phase): torque linear in time,
/// except in the cruise (index 3), where it is the torque that holds the speed limit of the
/// move's direction, τ_c(θ) = (T_l(θ) + ½ J'(θ) ω_max²)/G. Returns the end [θ, ω], the largest |ω| and the
/// largest relative excess of the cruise torque and of its rate over their limits.
fn simulate(
    load: &impl Load,
    limits: &VaryingJerkLimits,
    from: f64,
    phases: &[(f64, f64)],
    n: usize,
) -> ([f64; 2], f64, f64) {
    let base = &limits.base;
    // The cruise runs at the speed limit of the move's direction (the first phase raises
    // the torque towards the goal).
    let w = if phases[0].0 > 0.0 {
        base.speed_max
    } else {
        -base.speed_min
    };
    let hold = |q: f64| (load.torque(q) + 0.5 * load.inertia(q).1 * w * w) / base.gear;
    let mut y = [from, 0.0];
    let mut tau = load.torque(from) / base.gear;
    let (mut peak, mut cruise_excess) = (0.0_f64, 0.0_f64);
    for (i, &(u, d)) in phases.iter().enumerate() {
        let cruise = i == 3 && d > 0.0;
        let h = d / n as f64;
        let mut torque = |t: f64, q: f64| if cruise { hold(q) } else { tau + u * t };
        for k in 0..n {
            let before = y[0];
            y = rk4_step(load, base, y, k as f64 * h, h, &mut torque);
            if cruise {
                let (t_a, t_b) = (hold(before), hold(y[0]));
                let rate = (t_b - t_a) / h;
                cruise_excess = cruise_excess
                    .max((t_b - base.torque_max) / base.torque_max)
                    .max((base.torque_min - t_b) / base.torque_min.abs())
                    .max((rate - limits.torque_rate_max) / limits.torque_rate_max)
                    .max((limits.torque_rate_min - rate) / limits.torque_rate_min.abs());
            }
            peak = peak.max(y[1].abs());
        }
        tau = if cruise { hold(y[0]) } else { tau + u * d };
    }
    (y, peak, cruise_excess)
}

/// The plan's torque stays within its limits and its torque rates are the limits or zero,
/// checked on the returned phases (torque is piecewise linear, so its extremes are at the
/// phase ends); returns the largest violation relative to the limit.
fn phase_violation(
    load: &impl Load,
    limits: &VaryingJerkLimits,
    from: f64,
    phases: &[(f64, f64)],
) -> f64 {
    let b = &limits.base;
    let mut tau = load.torque(from) / b.gear;
    let mut worst = 0.0_f64;
    for (i, &(u, d)) in phases.iter().enumerate() {
        assert!(d >= 0.0, "negative phase {d}");
        // Index 3 is the cruise: its mean rate is given (checked by `simulate`).
        assert!(
            i == 3 || u == 0.0 || u == limits.torque_rate_max || u == limits.torque_rate_min,
            "torque rate {u}"
        );
        tau += u * d;
        worst = worst
            .max((tau - b.torque_max) / b.torque_max)
            .max((b.torque_min - tau) / b.torque_min.abs());
    }
    worst
}

/// Jerk-limited plans of the pendulum, simulated by an independent fixed-step RK4 on the
/// true model: within all limits to 1e-9 and at the goal (θ, ω, τ = T_l(θ_f)/G) to 1e-9.
#[test]
fn jerk_limited_pendulum_reaches_the_goal_within_the_limits() {
    for (from, to) in [
        (0.0, 1.0),
        (0.0, -1.0),
        (0.0, 0.3),
        (0.5, 1.4),
        (1.2, 0.4),
        (0.0, 2.5),
        (2.5, -0.5),
    ] {
        let traj = VaryingJerkTrajectory::new(&Pendulum, &JERK, from, to).unwrap();
        let phases = traj.phases();
        assert!(phase_violation(&Pendulum, &JERK, from, &phases) <= 1e-9);
        // 20 000 RK4 steps per phase (h ≤ 3 µs): global error ~h⁴ ≪ 1e-12.
        let (end, peak, cruise_excess) = simulate(&Pendulum, &JERK, from, &phases, 20_000);
        let tau_end = Pendulum.torque(from) + phases.iter().map(|p| p.0 * p.1).sum::<f64>();
        let topp =
            planned_duration(&Pendulum, &LIMITS, None, (from, to), Mode::Continuous).unwrap();
        println!(
            "{from} → {to} rad: {:.9} s (no torque-rate limit {topp:.9} s), end θ error {:.1e}, ω {:.1e}, τ error {:.1e}, peak speed {peak:.3} rad/s, cruise {:.6} s",
            traj.duration(),
            end[0] - to,
            end[1],
            tau_end - Pendulum.torque(to),
            phases[3].1
        );
        // 1e-9: the bound the planner was specified to; the integration tolerance is 1e-11 relative.
        assert!((end[0] - to).abs() < 1e-9, "{end:?}");
        assert!(end[1].abs() < 1e-9, "{end:?}");
        assert!((tau_end - Pendulum.torque(to)).abs() < 1e-9);
        assert!(peak <= LIMITS.speed_max * (1.0 + 1e-9), "{peak}");
        assert!(cruise_excess <= 1e-9, "{cruise_excess}");
        // The torque-rate limit can only cost time.
        assert!(traj.duration() > topp);
        // The library's own evaluation agrees with the simulation (1e-9: both ≤ 1e-10).
        let (state, _) = traj.at(traj.duration()).unwrap();
        assert!((state.position - end[0]).abs() < 1e-9 && (state.speed - end[1]).abs() < 1e-9);
    }
}

/// The plan's peak speed is the true maximum of ω, also inside an integration step (the
/// accepted steps of the 1e-10 integration are up to ~1 ms long, and their end speeds alone
/// missed the pendulum's 1 rad peak by 1.1e-4 relative): against the independent RK4
/// simulation, and a speed limit 1e-7 below that peak must give a cruise that keeps it.
#[test]
fn peak_speed_is_the_true_maximum() {
    let reference = ferrocam::reference::load();
    let d = reference.stroke();
    peak_case(&Pendulum, &JERK, 0.0, 1.0);
    peak_case(&Pendulum, &JERK, 1.0, 0.0);
    peak_case(
        &reference,
        &ferrocam::reference::varying_jerk_limits(),
        0.0,
        d,
    );
}

/// [`peak_speed_is_the_true_maximum`] for one move, with `limits` but no speed limit
/// (1e4 rad/s), then with the speed limit 1e-7 below the simulated peak.
fn peak_case(load: &impl Load, limits: &VaryingJerkLimits, from: f64, to: f64) {
    let with_speed = |w: f64| VaryingJerkLimits {
        base: VaryingLimits {
            speed_min: -w,
            speed_max: w,
            ..limits.base
        },
        ..*limits
    };
    let (planned, simulated, _) = peak_check(load, &with_speed(1e4), from, to);
    println!("peak {planned:.12} rad/s, simulated {simulated:.12} rad/s");
    // The simulation samples ω every ≤ 0.3 µs (below the maximum by ≤ ½ ω̈ (0.15 µs)²,
    // < 1e-10 relative) and its RK4 error is ≪ 1e-12: the two agree to 1e-9 relative
    // (measured 2e-12 … 2e-11; the end speeds of the steps alone were up to 1.1e-4 low).
    assert!(
        (planned - simulated).abs() <= 1e-9 * simulated,
        "{planned} vs {simulated}"
    );
    let capped = with_speed(simulated * (1.0 - 1e-7));
    let (_, peak, cruise) = peak_check(load, &capped, from, to);
    assert!(cruise > 0.0, "no cruise");
    assert!(peak <= capped.base.speed_max * (1.0 + 1e-9), "{peak}");
}

/// The plan from `from` to `to`: its peak speed, the largest |ω| of its RK4 simulation
/// (200 000 steps per phase) and its cruise length [s].
fn peak_check(load: &impl Load, limits: &VaryingJerkLimits, from: f64, to: f64) -> (f64, f64, f64) {
    let traj = VaryingJerkTrajectory::new(load, limits, from, to).unwrap();
    let phases = traj.phases();
    let (_, simulated, _) = simulate(load, limits, from, &phases, 200_000);
    (traj.peak_speed(), simulated, phases[3].1)
}

/// A cam-like load with nine lobes per radian: J = 0.01·(1 + 0.2 sin 9q) kg·m²,
/// T_l = 5 cos 9q N·m.
#[derive(Debug)]
struct Lobed;
impl Load for Lobed {
    fn inertia(&self, q: f64) -> (f64, f64) {
        (
            0.01 * (1.0 + 0.2 * (9.0 * q).sin()),
            0.018 * (9.0 * q).cos(),
        )
    }
    fn torque(&self, q: f64) -> f64 {
        5.0 * (9.0 * q).cos()
    }
}

/// A lobed load that defeated the single-root search: on it the stopping position is
/// not monotone in the switch t₁, and the speed of the plan without speed limit has
/// humps (38.3 and 36.2 rad/s) before its 39.07 rad/s peak (1 → −0.7 rad at ±10 N·m and
/// ±8000 N·m/s). With a 38.5 rad/s limit every candidate of the root scan is refused:
/// the cruise whose sync phase peaks at the limit passes it again on a later hump (it
/// was refused as `VaryingCruise` before the candidates were replayed). The refusal names
/// the position and the (backward, in this move's direction) speed.
#[test]
fn lobed_overspeed_is_refused_naming_position_and_speed() {
    let limits = VaryingJerkLimits {
        base: VaryingLimits {
            speed_min: -1e4,
            speed_max: 1e4,
            ..LIMITS
        },
        torque_rate_min: -8000.0,
        torque_rate_max: 8000.0,
    };
    let free = VaryingJerkTrajectory::new(&Lobed, &limits, 1.0, -0.7).unwrap();
    // Humps of |ω| (400 points): local maxima (38.3, 36.2 rad/s) and dips before the peak.
    let speeds: Vec<f64> = (0..=400)
        .map(|i| {
            let t = free.duration() * f64::from(i) / 400.0;
            free.at(t).unwrap().0.speed.abs()
        })
        .collect();
    let humps = speeds
        .windows(3)
        .filter(|w| w[1] > w[0] && w[1] >= w[2] && w[1] > 30.0)
        .count();
    assert!(humps >= 2, "{speeds:?}");
    let capped = VaryingJerkLimits {
        base: VaryingLimits {
            speed_min: -38.5,
            speed_max: 38.5,
            ..LIMITS
        },
        ..limits
    };
    let err = VaryingJerkTrajectory::new(&Lobed, &capped, 1.0, -0.7).unwrap_err();
    println!("{err}");
    let ferrocam::otg::OtgError::SpeedLimitBroken {
        theta,
        speed,
        limit,
    } = err
    else {
        panic!("{err}");
    };
    assert_eq!(limit, 38.5);
    // Moving to smaller θ: the speed is negative, beyond the limit but not beyond the
    // free plan's peak, and the position lies on the move.
    assert!(
        speed < -38.5 && -speed <= free.peak_speed() * (1.0 + 1e-9),
        "{speed}"
    );
    assert!((-0.7..=1.0).contains(&theta), "{theta}");
}

/// The case found by the previous helper: J = 0.01·(1 + 0.1 sin 9q) kg·m²,
/// T_l = 6 cos 9q N·m, ±10 N·m, ±200 N·m/s.
#[derive(Debug)]
struct Lobed6;
impl Load for Lobed6 {
    fn inertia(&self, q: f64) -> (f64, f64) {
        (
            0.01 * (1.0 + 0.1 * (9.0 * q).sin()),
            0.009 * (9.0 * q).cos(),
        )
    }
    fn torque(&self, q: f64) -> f64 {
        6.0 * (9.0 * q).cos()
    }
}

/// Replays a jerk-limited plan on the independent RK4 (`n` steps per phase) and asserts
/// that it reaches the goal and keeps every limit; `tol` is the relative tolerance of
/// the replay (its RK4 error; the plan itself is good to ~1e-10).
fn assert_replays(
    load: &impl Load,
    limits: &VaryingJerkLimits,
    (from, to): (f64, f64),
    traj: &VaryingJerkTrajectory<'_, impl Load>,
    n: usize,
    tol: f64,
) -> f64 {
    let phases = traj.phases();
    assert!(
        phase_violation(load, limits, from, &phases) <= 1e-9,
        "{phases:?}"
    );
    let (end, peak, cruise_excess) = simulate(load, limits, from, &phases, n);
    let span = (to - from).abs();
    assert!((end[0] - to).abs() <= tol * span, "{from} → {to}: {end:?}");
    assert!(
        end[1].abs() <= tol * peak.max(1.0),
        "{from} → {to}: {end:?}"
    );
    assert!(
        peak <= limits.base.speed_max * (1.0 + tol),
        "{from} → {to}: {peak}"
    );
    assert!(cruise_excess <= tol, "{from} → {to}: {cruise_excess}");
    peak
}

/// On the lobed loads the duration does not grow as the speed limit is raised, and every
/// plan replays on the independent RK4 to the goal within all limits. The helper's case
/// (−0.25 → 0.7 rad at ±200 N·m/s) took 0.1666 s at 26 rad/s but 0.1940 s at 28 rad/s,
/// its plan reversing to −20.5 rad/s without limit; now the landing never reverses and
/// the plan peaks at 12.04 rad/s (below that, the cruise's torque rate, ~54 ω N·m/s for
/// 6 cos 9q, exceeds 200 N·m/s: refused). The other lobed case (1 → −0.7 rad at
/// ±8000 N·m/s) cruises below its 39.07 rad/s peak where its humps allow.
#[test]
fn lobed_duration_is_monotone_in_the_speed_limit() {
    let sweep = |load: &dyn Load, rate: f64, (from, to): (f64, f64), speeds: &[f64]| {
        let mut last: Option<(f64, f64)> = None;
        let mut planned = 0;
        for &w in speeds {
            let l = symmetric_jerk_limits(w, rate);
            match VaryingJerkTrajectory::new(&load, &l, from, to) {
                Ok(traj) => {
                    // 20 000 steps per phase (h ≤ 5 µs): the replay is good to ≪ 1e-9.
                    let peak = assert_replays(&load, &l, (from, to), &traj, 20_000, 1e-9);
                    println!(
                        "{from} → {to}, {w} rad/s: {:.9} s, peak {peak:.4} rad/s, cruise {:.6} s",
                        traj.duration(),
                        traj.phases()[3].1
                    );
                    if let Some((w0, t0)) = last {
                        // 1e-9: equal plans differ by their root accuracy only.
                        assert!(
                            traj.duration() <= t0 * (1.0 + 1e-9),
                            "{w0} rad/s: {t0} s, {w} rad/s: {} s",
                            traj.duration()
                        );
                    }
                    last = Some((w, traj.duration()));
                    planned += 1;
                }
                Err(e) => println!("{from} → {to}, {w} rad/s: {e}"),
            }
        }
        planned
    };
    let helper = sweep(
        &Lobed6,
        200.0,
        (-0.25, 0.7),
        &[6.0, 10.0, 12.0, 12.5, 13.0, 20.0, 26.0, 28.0, 1e4],
    );
    assert!(helper >= 6, "{helper}");
    let other = sweep(
        &Lobed,
        8000.0,
        (1.0, -0.7),
        &[30.0, 34.0, 36.0, 37.0, 38.0, 38.5, 39.0, 40.0, 1e4],
    );
    println!("planned {helper} of 9 and {other} of 9");
}

/// With constant J and T_l the varying planner must reproduce the closed-form constant
/// planner, including asymmetric torque-rate limits.
#[test]
fn jerk_limited_constant_load_matches_the_closed_form() {
    use ferrocam::otg::{AxisState, ContinuousTrajectory, OtgAxis, OtgLimits, OtgTarget};
    let load = ferrocam::load::ConstantLoad::new(0.05)
        .unwrap()
        .with_torque(2.0)
        .unwrap();
    // 200 rad/s is never reached; at 15 rad/s the longer moves cruise.
    for (speed, (from, to)) in [200.0, 15.0]
        .into_iter()
        .flat_map(|v| [(0.0, 0.4), (0.0, 3.0), (1.0, -2.0), (0.0, 1e-3)].map(|m| (v, m)))
    {
        let limits = VaryingJerkLimits {
            base: VaryingLimits {
                constant_inertia: 0.01,
                gear: 2.0,
                torque_min: -8.0,
                torque_max: 10.0,
                speed_min: -speed,
                speed_max: speed,
            },
            torque_rate_min: -300.0,
            torque_rate_max: 500.0,
        };
        let b = &limits.base;
        let axis = OtgAxis::new(
            0.06,
            2.0,
            2.0,
            OtgLimits {
                torque_rate_min: -300.0,
                torque_rate_max: 500.0,
                torque_min: -8.0,
                torque_max: 10.0,
                speed_min: b.speed_min,
                speed_max: b.speed_max,
            },
            1e-3,
        )
        .unwrap();
        let ours = VaryingJerkTrajectory::new(&load, &limits, from, to).unwrap();
        let start = AxisState {
            position: from,
            speed: 0.0,
            torque: 1.0,
        };
        let exact = ContinuousTrajectory::new(
            &axis,
            &start,
            &OtgTarget {
                position: to,
                speed: 0.0,
            },
        )
        .unwrap();
        let rel = (ours.duration() - exact.duration()).abs() / exact.duration();
        println!(
            "{speed} rad/s, {from} → {to}: {} s vs closed form {} s ({rel:.1e}) {:?} {:?}",
            ours.duration(),
            exact.duration(),
            ours.phases(),
            exact.phases().collect::<Vec<_>>()
        );
        // 1e-9: the switching instants are roots to 1e-13 s of a 1e-10-accurate integration.
        assert!(
            rel < 1e-9,
            "{from} → {to}: {} vs {}",
            ours.duration(),
            exact.duration()
        );
    }
}

/// As the torque-rate limit grows the plan tends to the plan without it: each torque
/// transition takes Δτ/u, and the 40 N·m of transitions at u = 1e6 N·m/s bound the extra time.
#[test]
fn large_torque_rate_tends_to_the_topp_duration() {
    let fast = VaryingJerkLimits {
        torque_rate_min: -1e6,
        torque_rate_max: 1e6,
        ..JERK
    };
    let traj = VaryingJerkTrajectory::new(&Pendulum, &fast, 0.0, 1.0).unwrap();
    let topp = planned_duration(&Pendulum, &LIMITS, None, (0.0, 1.0), Mode::Continuous).unwrap();
    let extra = traj.duration() - topp;
    println!(
        "u = 1e6: {} s, TOPP {topp} s, extra {extra:e} s",
        traj.duration()
    );
    assert!(extra > 0.0 && extra < 40.0 / 1e6, "{extra}");
}

/// The cruise at the speed limit: at u → ∞ the plan tends to the TOPP plan of 2.5 rad
/// (which cruises), and a cruise the torque rate cannot follow is refused naming the
/// position.
#[test]
fn jerk_limited_cruise() {
    let fast = VaryingJerkLimits {
        torque_rate_min: -1e6,
        torque_rate_max: 1e6,
        ..JERK
    };
    let traj = VaryingJerkTrajectory::new(&Pendulum, &fast, 0.0, 2.5).unwrap();
    let topp = planned_duration(&Pendulum, &LIMITS, None, (0.0, 2.5), Mode::Continuous).unwrap();
    let extra = traj.duration() - topp;
    println!(
        "2.5 rad, u = 1e6: {} s, TOPP {topp} s, extra {extra:e} s",
        traj.duration()
    );
    // As in `large_torque_rate_tends_to_the_topp_duration`: 40 N·m of transitions at 1e6.
    assert!(extra > 0.0 && extra < 40.0 / 1e6, "{extra}");
    assert!(traj.phases()[3].1 > 0.0);
    // J = 0.02 kg·m², T_l = 0.5 sin 10q: at 20 rad/s the cruise torque changes at up to
    // 0.5·10·20 = 100 N·m/s, twice the 50 N·m/s allowed.
    #[derive(Debug)]
    struct Wavy;
    impl Load for Wavy {
        fn inertia(&self, _: f64) -> (f64, f64) {
            (0.02, 0.0)
        }
        fn torque(&self, q: f64) -> f64 {
            0.5 * (10.0 * q).sin()
        }
    }
    let slow = VaryingJerkLimits {
        torque_rate_min: -50.0,
        torque_rate_max: 50.0,
        ..JERK
    };
    let err = VaryingJerkTrajectory::new(&Wavy, &slow, 0.0, 8.0).unwrap_err();
    println!("{err}");
    assert!(
        matches!(err, ferrocam::otg::OtgError::CruiseInfeasible { .. }),
        "{err}"
    );
}

/// Bad loads: a table that does not cover the move, and a total inertia ≤ 0 — errors that
/// name the positions.
#[test]
fn bad_loads_name_the_position() {
    use ferrocam::load::{TableLoad, TablePoint};
    let rows: Vec<TablePoint> = (0..=10)
        .map(|i| TablePoint {
            theta: 0.1 * f64::from(i),
            inertia: 0.01 + 0.001 * f64::from(i),
            torque: None,
        })
        .collect();
    let table = TableLoad::new(&rows).unwrap();
    let err = planned_duration(&table, &LIMITS, None, (0.0, 1.5), Mode::Continuous).unwrap_err();
    assert!(err.to_string().contains("1.5"), "{err}");
    let err = VaryingJerkTrajectory::new(&table, &JERK, 0.2, -0.1).unwrap_err();
    assert!(err.to_string().contains("-0.1"), "{err}");
    #[derive(Debug)]
    struct Negative;
    impl Load for Negative {
        fn inertia(&self, q: f64) -> (f64, f64) {
            (0.01 - 0.02 * q, -0.02)
        }
    }
    let err = planned_duration(&Negative, &LIMITS, None, (0.0, 1.0), Mode::Continuous).unwrap_err();
    println!("{err}");
    let theta = match err {
        ferrocam::otg::OtgError::NonPositiveInertia { theta, .. } => theta,
        ferrocam::otg::OtgError::Load(ferrocam::load::LoadError::NonPositiveInertia {
            theta,
            ..
        }) => theta,
        _ => panic!("{err}"),
    };
    // J = 0.01 − 0.02 q is ≤ 0 from q = 0.5 on (to the goal at 1).
    assert!((0.5..=1.0).contains(&theta), "{theta}");
}

/// The reference mechanism's stroke with a torque-rate limit against the worst-case
/// constant plan, and the worst-case plan executed on the true model.
#[test]
fn reference_stroke_against_the_worst_case_plan() {
    let load = ferrocam::reference::load();
    let limits = ferrocam::reference::varying_jerk_limits();
    let d = load.stroke();
    for (from, to) in [(0.0, d), (d, 0.0)] {
        let traj = VaryingJerkTrajectory::new(&load, &limits, from, to).unwrap();
        let (end, peak, _) = simulate(&load, &limits, from, &traj.phases(), 20_000);
        // 1e-9 relative to the stroke and the peak speed (the integration's tolerance is
        // 1e-10 relative to the state).
        assert!(
            (end[0] - to).abs() < 1e-9 * d && end[1].abs() < 1e-9 * peak,
            "{end:?}"
        );
        assert!(peak <= limits.base.speed_max);
        let worst = worst_case_execution(&load, &limits, from, to)
            .unwrap()
            .unwrap();
        let shorter = 100.0 * (1.0 - traj.duration() / worst.duration);
        println!(
            "{from:.3} → {to:.3} rad: varying {:.4} ms, worst-case constant {:.4} ms ({shorter:.1} % shorter); worst case on the true model needs {:.3}× the torque and {:.3}× the torque rate limit",
            traj.duration() * 1e3,
            worst.duration * 1e3,
            worst.torque_ratio,
            worst.torque_rate_ratio
        );
        // A worst-case plan that is feasible on the true model bounds the optimum.
        if worst.torque_ratio <= 1.0 && worst.torque_rate_ratio <= 1.0 {
            assert!(traj.duration() <= worst.duration);
        }
    }
}

/// The same comparison on the pendulum test cases.
#[test]
fn pendulum_against_the_worst_case_plan() {
    for (from, to) in [(0.0, 1.0), (0.0, 0.3), (0.5, 1.4)] {
        let traj = VaryingJerkTrajectory::new(&Pendulum, &JERK, from, to).unwrap();
        let worst = worst_case_execution(&Pendulum, &JERK, from, to)
            .unwrap()
            .unwrap();
        println!(
            "pendulum {from} → {to} rad: varying {:.4} ms, worst case {:.4} ms ({:.1} % shorter), worst case needs {:.4}× torque, {:.4}× torque rate",
            traj.duration() * 1e3,
            worst.duration * 1e3,
            100.0 * (1.0 - traj.duration() / worst.duration),
            worst.torque_ratio,
            worst.torque_rate_ratio
        );
        if worst.torque_ratio <= 1.0 && worst.torque_rate_ratio <= 1.0 {
            assert!(traj.duration() <= worst.duration);
        }
    }
}

/// Replays the torque of a [`VaryingTrajectory`] on the true model with an independent
/// fixed-step RK4 in time (`n` steps per phase, aligned with the phase boundaries where the
/// torque jumps): full torque towards the goal, the trajectory's own torque along the cruise
/// (queried strictly inside it), full braking torque. Returns the final [θ, ω], the
/// largest gap between the replayed state and `at` at the phase ends (position [rad],
/// speed [rad/s]), the peak speed and the largest torque excess over the limits relative to
/// them.
fn replay(
    load: &impl Load,
    limits: &VaryingLimits,
    traj: &VaryingTrajectory<'_, impl Load>,
    from: f64,
    to: f64,
    n: usize,
) -> ([f64; 2], [f64; 2], f64, f64) {
    let (push, brake) = if to > from {
        (limits.torque_max, limits.torque_min)
    } else {
        (limits.torque_min, limits.torque_max)
    };
    let mut y = [from, 0.0];
    let (mut gap, mut peak, mut excess) = ([0.0_f64; 2], 0.0_f64, 0.0_f64);
    let mut start = 0.0;
    for (i, &d) in traj.phases().iter().enumerate() {
        if d == 0.0 {
            continue;
        }
        let end = start + d;
        let h = d / n as f64;
        let mut torque = |t: f64, _: f64| {
            let tau = match i {
                0 => push,
                2 => brake,
                _ => traj.at(t.clamp(start, end - 1e-12)).unwrap().torque,
            };
            excess = excess
                .max((tau - limits.torque_max) / limits.torque_max)
                .max((limits.torque_min - tau) / limits.torque_min.abs());
            tau
        };
        for k in 0..n {
            y = rk4_step(load, limits, y, start + k as f64 * h, h, &mut torque);
            peak = peak.max(y[1].abs());
        }
        // `at` just before the phase end (its torque changes there, the state does not).
        let s = traj.at(end - 1e-12).unwrap();
        gap[0] = gap[0].max((s.position - y[0]).abs());
        gap[1] = gap[1].max((s.speed - y[1]).abs());
        start = end;
    }
    (y, gap, peak, excess)
}

/// Without torque-rate limit the queried trajectory, replayed on the true model by an
/// independent integrator, reaches the goal within the limits (pendulum cases with and
/// without cruise, both directions, and the reference stroke at ±42 N·m, 314 rad/s).
#[test]
fn unlimited_rate_trajectory_replays_to_the_goal() {
    let stroke_limits = ferrocam::reference::varying_limits();
    let reference = ferrocam::reference::load();
    let d = reference.stroke();
    let mut cases: Vec<(&dyn Load, VaryingLimits, f64, f64)> = vec![];
    for (from, to) in [(0.0, 1.0), (0.0, 2.5), (2.5, 0.0), (-0.5, 1.4)] {
        cases.push((&Pendulum, LIMITS, from, to));
    }
    cases.push((&reference, stroke_limits, 0.0, d));
    cases.push((&reference, stroke_limits, d, 0.0));
    for (load, limits, from, to) in cases {
        let traj = VaryingTrajectory::new(&load, &limits, from, to).unwrap();
        let expected =
            planned_duration(&load, &limits, None, (from, to), Mode::Continuous).unwrap();
        assert_eq!(traj.duration(), expected);
        let (end, gap, peak, excess) = replay(&load, &limits, &traj, from, to, 20_000);
        println!(
            "{from} → {to}: {:.9} s, phases {:?}, end {end:?}, gap {gap:?}, peak {peak}, excess {excess}",
            traj.duration(),
            traj.phases()
        );
        // The phase durations come from the phase-plane paths at relative tolerance 1e-9
        // (within 3e-10 of the reference above); a switch off by δ moves the end by about
        // a·δ in speed, i.e. ~1e-9 of the peak speed. Measured worst: 1.5e-9 of the
        // stroke in position, 1.9e-9 of the peak speed (reference stroke back); 1e-8
        // leaves a factor 5. RK4 with 20,000 steps per phase adds < 1e-12.
        let span = (to - from).abs();
        assert!((end[0] - to).abs() < 1e-8 * span, "{end:?}");
        assert!(end[1].abs() < 1e-8 * peak, "{end:?}");
        assert!(gap[0] < 1e-8 * span && gap[1] < 1e-8 * peak, "{gap:?}");
        // Torques are the limits or the cruise torque (checked within the limits); the
        // cruise runs at the limit itself, the replay reaches it within its 1e-9.
        assert!(excess <= 0.0, "{excess}");
        assert!(peak <= limits.speed_max * (1.0 + 1e-9), "{peak}");
        // The queried torque in the full-torque phases is the limit, the end holds T_l/G.
        let mid = traj.at(0.5 * traj.phases()[0]).unwrap();
        let push = if to > from {
            limits.torque_max
        } else {
            limits.torque_min
        };
        assert_eq!(mid.torque, push);
        let last = traj.at(traj.duration()).unwrap();
        assert_eq!((last.position, last.speed), (to, 0.0));
        assert_eq!(last.torque, load.torque(to) / limits.gear);
    }
    // The 2.5 rad pendulum move and the −0.5 → 1.4 rad one cruise, the 1 rad one does not.
    let cruise = |from, to| {
        VaryingTrajectory::new(&Pendulum, &LIMITS, from, to)
            .unwrap()
            .phases()[1]
    };
    assert!(cruise(0.0, 2.5) > 0.0 && cruise(-0.5, 1.4) > 0.0 && cruise(0.0, 1.0) == 0.0);
}

/// A cruise whose holding torque (T_l + ½ J' ω_max²)/G leaves the torque limits is refused
/// naming the position, in either direction.
#[test]
fn unlimited_rate_cruise_beyond_the_torque_limit_is_refused() {
    /// J = 1 + 0.1 (q − 10)²: J' = 0.2 (q − 10), so cruising at 5 rad/s needs
    /// 2.5 (q − 10) N·m, beyond ±10 N·m for |q − 10| > 4.
    #[derive(Debug)]
    struct Bowl;
    impl Load for Bowl {
        fn inertia(&self, q: f64) -> (f64, f64) {
            (1.0 + 0.1 * (q - 10.0) * (q - 10.0), 0.2 * (q - 10.0))
        }
    }
    let limits = VaryingLimits {
        torque_min: -10.0,
        torque_max: 10.0,
        speed_min: -5.0,
        speed_max: 5.0,
        ..LIMITS
    };
    for (from, to) in [(0.0, 20.0), (20.0, 0.0)] {
        let err = VaryingTrajectory::new(&Bowl, &limits, from, to).unwrap_err();
        let ferrocam::otg::OtgError::CruiseInfeasible { theta, torque, .. } = err else {
            panic!("{from} → {to}: {err}");
        };
        println!("{from} → {to}: {err}");
        assert!((torque - 2.5 * (theta - 10.0)).abs() < 1e-12, "{err}");
        assert!(torque.abs() > 10.0, "{err}");
        assert!(err.to_string().starts_with("at theta = "), "{err}");
        assert!(planned_duration(&Bowl, &limits, None, (from, to), Mode::Continuous).is_err());
    }
}

/// A random lobed load: J = 0.01·(1 + a sin(kq + φ)) kg·m², T_l = b cos(kq + φ) N·m.
#[derive(Debug)]
struct RandomLobed {
    a: f64,
    b: f64,
    k: f64,
    phi: f64,
}
impl Load for RandomLobed {
    fn inertia(&self, q: f64) -> (f64, f64) {
        let x = self.k * q + self.phi;
        (
            0.01 * (1.0 + self.a * x.sin()),
            0.01 * self.a * self.k * x.cos(),
        )
    }
    fn torque(&self, q: f64) -> f64 {
        self.b * (self.k * q + self.phi).cos()
    }
}

/// Outcomes of [`lobed_sweep`]: plans, then errors by kind.
#[derive(Debug, Default)]
struct Outcomes {
    planned: usize,
    speed_limit: usize,
    cruise_infeasible: usize,
    varying_cruise: usize,
    stop_jumps: usize,
    cruise_entry_jumps: usize,
    other: usize,
    /// Largest relative end error or limit excess of a replayed plan.
    worst: f64,
}

impl Outcomes {
    fn count(&mut self, e: &ferrocam::otg::OtgError) {
        use ferrocam::otg::OtgError as E;
        match e {
            E::SpeedLimitBroken { .. } => self.speed_limit += 1,
            E::CruiseInfeasible { .. } => self.cruise_infeasible += 1,
            E::VaryingCruise { .. } => self.varying_cruise += 1,
            E::StopJumps { .. } => self.stop_jumps += 1,
            E::CruiseEntryJumps { .. } => self.cruise_entry_jumps += 1,
            _ => {
                println!("other: {e}");
                self.other += 1;
            }
        }
    }
}

/// `cases` random lobed moves (seeded splitmix64: a ∈ [0, 0.3], b ∈ [0, 7] N·m,
/// k ∈ [3, 11] rad⁻¹, φ ∈ [0, 2π), start in [−1, 1] rad, 0.2–1.5 rad either way,
/// ±10 N·m, torque rate 200–8000 N·m/s log-uniform, speed limit 8–45 rad/s or, in half
/// the cases, 0.9–0.999 of the peak of the jerk-limited plan without it), planned with
/// and without torque-rate limit; every returned plan is replayed on the independent RK4
/// (5000 steps per phase) and must reach the goal within all limits: jerk-limited plans
/// to 1e-7 relative (RK4 error on up to eleven lobes per radian at 45 rad/s; the plans
/// are good to ~1e-10), plans without torque-rate limit to 1e-6 (see below).
fn lobed_sweep(cases: usize, mut seed: u64) -> (Outcomes, Outcomes) {
    let mut uniform = |lo: f64, hi: f64| {
        seed = seed.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = seed;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * (z >> 11) as f64 / (1u64 << 53) as f64
    };
    let (mut jerk, mut free) = (Outcomes::default(), Outcomes::default());
    for _ in 0..cases {
        let load = RandomLobed {
            a: uniform(0.0, 0.3),
            b: uniform(0.0, 7.0),
            k: uniform(3.0, 11.0),
            phi: uniform(0.0, std::f64::consts::TAU),
        };
        let from = uniform(-1.0, 1.0);
        let d = uniform(0.2, 1.5);
        let to = if uniform(0.0, 1.0) < 0.5 {
            from + d
        } else {
            from - d
        };
        let rate = 200.0 * 40f64.powf(uniform(0.0, 1.0));
        let with_speed = |speed_max: f64| symmetric_jerk_limits(speed_max, rate);
        // Half the cases just below the peak of the plan without speed limit (where the
        // humps of the speed matter), if there is one.
        let (w_lo, w_hi) = (uniform(8.0, 45.0), uniform(0.9, 0.999));
        let w = match VaryingJerkTrajectory::new(&load, &with_speed(1e4), from, to) {
            Ok(free) if uniform(0.0, 1.0) < 0.5 => w_hi * free.peak_speed(),
            _ => w_lo,
        };
        let limits = with_speed(w);
        let base = limits.base;
        match VaryingJerkTrajectory::new(&load, &limits, from, to) {
            Ok(traj) => {
                let phases = traj.phases();
                let (end, peak, cruise) = simulate(&load, &limits, from, &phases, 5000);
                let worst = ((end[0] - to).abs() / d)
                    .max(end[1].abs() / peak)
                    .max(peak / w - 1.0)
                    .max(cruise);
                jerk.worst = jerk.worst.max(worst);
                assert_replays(&load, &limits, (from, to), &traj, 5000, 1e-7);
                jerk.planned += 1;
            }
            Err(e) => jerk.count(&e),
        }
        match VaryingTrajectory::new(&load, &base, from, to) {
            Ok(traj) => {
                let (end, _, peak, excess) = replay(&load, &base, &traj, from, to, 5000);
                // 1e-6: the phase-plane durations are less accurate on lobed loads than on
                // the pendulum (the replay is converged: 50 000 steps per phase change
                // nothing): measured up to 1.5e-7 of the span at the end and 1.3e-7 above
                // the speed limit (the full-torque phase a few ns long).
                let worst = ((end[0] - to).abs() / d)
                    .max(end[1].abs() / peak)
                    .max(peak / base.speed_max - 1.0);
                free.worst = free.worst.max(worst);
                assert!(worst < 1e-6, "{load:?} {from} → {to}: {end:?} {peak}");
                assert!(excess <= 0.0, "{excess}");
                free.planned += 1;
            }
            Err(e) => free.count(&e),
        }
    }
    println!("{cases} lobed moves, jerk-limited: {jerk:?}; no torque-rate limit: {free:?}");
    (jerk, free)
}

/// A move of the random sweep whose stopping position jumps over the goal: for switches
/// up to t₁ = 0.0544 s the landing stalls at θ ≈ 0.008 rad (a dip of the speed to zero),
/// beyond it the axis passes the dip and stops beyond the goal at 0.195 rad. The sign
/// change is refused as such, naming the switch and the stopping position there (it was
/// an untyped `NoPlan` from the replay guard).
#[test]
fn stop_that_jumps_over_the_goal_is_refused() {
    let load = RandomLobed {
        a: 0.1409669457241614,
        b: 6.663372691784453,
        k: 9.364162192825251,
        phi: 3.808354439106418,
    };
    let rate = 215.36416720957595;
    let limits = VaryingJerkLimits {
        base: VaryingLimits {
            speed_min: -15.334162467459738,
            speed_max: 15.334162467459738,
            ..LIMITS
        },
        torque_rate_min: -rate,
        torque_rate_max: rate,
    };
    let (from, to) = (-0.7454790715122608, 0.19453612976086765);
    let err = VaryingJerkTrajectory::new(&load, &limits, from, to).unwrap_err();
    println!("{err}");
    let ferrocam::otg::OtgError::StopJumps { switch, stop } = err else {
        panic!("{err}");
    };
    assert!(
        switch > 0.0 && (from..to).contains(&stop),
        "{switch} {stop}"
    );
    // Far from the goal: a jump, not a root missed by the root's accuracy.
    assert!(to - stop > 0.1, "{stop}");
}

/// The random sweep's lobed moves whose cruise the single-switch structure could not
/// build, refused with an untyped `NoPlan` before (`lobed_sweep(2000, 11)` had six): the
/// switch t₁c whose sync phase should peak at the speed limit is a root across a jump of
/// that peak (the acceleration reaches zero on another hump for the switches on either
/// side), named as such; and two cruises whose landing was searched up to the goal across
/// positions whose holding torque is below τ_min (no braking can start there): one now
/// finds its landing before them and fails the cruise check naming the position, the
/// other is planned.
#[test]
fn cruise_refusals_name_their_cause() {
    let case = |a: f64, b: f64, k: f64, phi: f64, rate: f64, w: f64| {
        let load = RandomLobed { a, b, k, phi };
        (load, symmetric_jerk_limits(w, rate))
    };
    let (load, limits) = case(
        0.21554949464900858,
        6.5927018902054675,
        7.545675272409188,
        3.974679964740881,
        251.2230036257003,
        8.978809568799322,
    );
    let err = VaryingJerkTrajectory::new(&load, &limits, 0.9288528775266494, 0.3003411267108087)
        .unwrap_err();
    println!("{err}");
    let ferrocam::otg::OtgError::CruiseEntryJumps {
        switch,
        speed,
        limit,
    } = err
    else {
        panic!("{err}");
    };
    // Moving to smaller θ: the peak is negative and well beyond the limit (a jump).
    assert!(
        switch > 0.0 && limit == limits.base.speed_max,
        "{switch} {limit}"
    );
    assert!(-speed > limit * (1.0 + 1e-3), "{speed}");
    let (load, limits) = case(
        0.12044118408792547,
        4.475548599929712,
        10.050113692180055,
        2.5651162397036034,
        2525.0698011707123,
        31.692158558625266,
    );
    let (from, to) = (0.7933756790796085, -0.23825303022966526);
    let err = VaryingJerkTrajectory::new(&load, &limits, from, to).unwrap_err();
    println!("{err}");
    let ferrocam::otg::OtgError::CruiseInfeasible {
        theta,
        torque,
        torque_rate,
    } = err
    else {
        panic!("{err}");
    };
    // On the move, where the cruise torque (T_l + ½ J' ω²)/G or its rate leaves the limits
    // (here the rate: the landing is found before the torque would leave them).
    let hold = load.torque(theta) + 0.5 * load.inertia(theta).1 * limits.base.speed_max.powi(2);
    assert!(
        (to..from).contains(&theta) && (hold - torque).abs() < 1e-9,
        "{theta} {torque}"
    );
    assert!(
        !(LIMITS.torque_min..=LIMITS.torque_max).contains(&torque)
            || !(limits.torque_rate_min..=limits.torque_rate_max).contains(&torque_rate),
        "{torque} {torque_rate}"
    );
    let (load, limits) = case(
        0.15908979161292497,
        3.8361865997390474,
        7.538701929752521,
        3.01099028210463,
        4681.333592348487,
        35.8825354564077,
    );
    let (from, to) = (0.9603656845079078, -0.40207669210738683);
    let traj = VaryingJerkTrajectory::new(&load, &limits, from, to).unwrap();
    assert!(traj.phases()[3].1 > 0.0, "{:?}", traj.phases());
    assert_replays(&load, &limits, (from, to), &traj, 20_000, 1e-9);
}

/// A few random lobed moves (a few seconds in debug); none returned breaks a limit.
#[test]
fn random_lobed_plans_keep_the_limits() {
    let (jerk, free) = lobed_sweep(20, 7);
    assert!(jerk.planned + free.planned > 0);
}

/// The longer sweep: `cargo test --release -p ferrocam --test otg_varying -- --ignored
/// random_lobed_sweep --nocapture` (about a minute in release).
#[test]
#[ignore = "long: 2000 random lobed moves"]
fn random_lobed_sweep() {
    lobed_sweep(2000, 11);
}

/// A long move with a small torque-rate limit against the slider-crank (100 N·m/s against
/// 42 N·m, 1 rad, speed limit 2 rad/s), horizontal and vertical: every trial integrates a
/// long, oscillating path, and the search used to take 10–100 s. It ends now within
/// [`VARYING_WORK`] load evaluations, with a plan or with the typed error naming that bound
/// (the sampled planner searches on the continuous one's plan).
#[test]
fn slow_torque_rate_on_the_slider_crank_ends_within_the_work_bound() {
    use ferrocam::load::SliderCrank;
    use ferrocam::otg::{OtgError, VARYING_WORK, VaryingSampledTrajectory};
    for gravity in [[0.0, 0.0], [-9.81, 0.0]] {
        let load = SliderCrank::new(ferrocam::reference::geometry(), gravity).unwrap();
        let limits = VaryingJerkLimits {
            base: VaryingLimits::symmetric(0.0032, 1.0, -42.0, 42.0, 2.0),
            torque_rate_min: -100.0,
            torque_rate_max: 100.0,
        };
        let outcome = if gravity[0] == 0.0 {
            VaryingSampledTrajectory::new(&load, &limits, 0.0, 1.0, 4e-4).map(|_| ())
        } else {
            VaryingJerkTrajectory::new(&load, &limits, 0.0, 1.0).map(|_| ())
        };
        {
            match outcome {
                Err(OtgError::WorkExhausted { evaluations }) => {
                    assert_eq!(evaluations, VARYING_WORK);
                }
                Ok(()) | Err(OtgError::VaryingCruise { .. }) => {}
                Err(e) => panic!("{gravity:?}: unexpected {e}"),
            }
        }
    }
}
