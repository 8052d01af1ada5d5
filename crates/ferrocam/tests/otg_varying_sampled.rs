//! The sampled mode under varying dynamics, replayed by an independent fixed-step
//! RK4 on the true model J(θ) θ̈ + ½ J'(θ) θ̇² + T_l(θ) = G τ with the samples' torque rates
//! held over each sample: within all limits (at and between samples) to 1e-9, at the goal,
//! and no faster than the continuous plan. Pendulum: J(q) = 0.01·(2 + cos q) kg·m²,
//! T_l(q) = 1.5 sin q N·m, |τ| ≤ 10 N·m, |u| ≤ 1000 N·m/s, |ω| ≤ 20 rad/s, G = 1. Every
//! move checked is also planned through the front door `otg::plan`, which must reach the
//! same planner (the same duration); the samples are checked on the planner's own type.

use ferrocam::load::Load;
use ferrocam::otg::{
    Mode, Sample, VaryingJerkLimits, VaryingJerkTrajectory, VaryingLimits,
    VaryingSampledTrajectory, rest_to_rest_duration,
};

#[path = "common/true_model.rs"]
mod true_model;
use true_model::{JERK, Pendulum, planned_duration, rk4_step};

/// Result of a replay: the end state and the worst relative limit excesses.
struct Replay {
    end: [f64; 2],
    /// Largest |ω| met at any RK4 step (between samples included) [rad/s].
    peak: f64,
    /// Largest torque excess over the limits, relative to them.
    torque_excess: f64,
    /// Largest torque-rate excess over the limits, relative to them.
    rate_excess: f64,
    /// Largest gap between the replayed state and a sample [rad], [rad/s].
    gap: [f64; 2],
}

/// Replays the samples' torque rates from rest at the first sample with `n` classical RK4
/// steps per sample (torque linear within the sample, starting from the first sample's
/// torque and accumulating u h — the library's own torques are not used).
fn replay(
    load: &impl Load,
    b: &VaryingLimits,
    rate: Option<(f64, f64)>,
    samples: &[Sample],
    n: usize,
) -> Replay {
    let h = samples[1].time - samples[0].time;
    let mut y = [samples[0].position, samples[0].speed];
    let mut tau = samples[0].torque;
    let mut out = Replay {
        end: y,
        peak: 0.0,
        torque_excess: f64::NEG_INFINITY,
        rate_excess: f64::NEG_INFINITY,
        gap: [0.0, 0.0],
    };
    for pair in samples.windows(2) {
        let u = pair[0].torque_rate;
        out.gap[0] = out.gap[0].max((y[0] - pair[0].position).abs());
        out.gap[1] = out.gap[1].max((y[1] - pair[0].speed).abs());
        if let Some((rate_min, rate_max)) = rate {
            out.rate_excess = out
                .rate_excess
                .max((u - rate_max) / rate_max)
                .max((rate_min - u) / rate_min.abs());
        }
        let dt = h / n as f64;
        for k in 0..n {
            y = rk4_step(load, b, y, k as f64 * dt, dt, &mut |t, _| tau + u * t);
            out.peak = out.peak.max(y[1].abs());
        }
        // Torque is linear within a sample: its extremes are at the sample ends.
        for t in [tau, tau + u * h] {
            out.torque_excess = out
                .torque_excess
                .max((t - b.torque_max) / b.torque_max)
                .max((b.torque_min - t) / b.torque_min.abs());
        }
        tau += u * h;
    }
    out.end = y;
    out
}

/// Checks one sampled jerk-limited move against its replay and returns (samples beyond
/// ⌈T/h⌉, duration / continuous duration − 1, samples N).
fn check(
    load: &impl Load,
    limits: &VaryingJerkLimits,
    from: f64,
    to: f64,
    h: f64,
    n: usize,
) -> (usize, f64, usize) {
    let traj = VaryingSampledTrajectory::new(load, limits, from, to, h).unwrap();
    let rate = Some((limits.torque_rate_min, limits.torque_rate_max));
    if !load.is_constant() {
        let mode = Mode::Sampled { sample_time: h };
        let front = planned_duration(load, &limits.base, rate, (from, to), mode).unwrap();
        assert_eq!(front, traj.duration(), "{from} → {to}");
    }
    check_traj(load, &limits.base, rate, &traj, (from, to), n)
}

/// Checks a sampled move `traj` against its replay with `n` RK4 steps per sample, within
/// the limits `b` and the torque-rate limits `rate` [N·m/s] (if any), and returns (samples
/// beyond ⌈T/h⌉ for its continuous duration T, duration / T − 1, samples N).
fn check_traj(
    load: &impl Load,
    b: &VaryingLimits,
    rate: Option<(f64, f64)>,
    traj: &VaryingSampledTrajectory,
    (from, to): (f64, f64),
    n: usize,
) -> (usize, f64, usize) {
    let h = traj.sample_time();
    let s = traj.samples();
    let r = replay(load, b, rate, s, n);
    let tau_end = s[0].torque + s.iter().map(|p| p.torque_rate * h).sum::<f64>();
    let stroke = (to - from).abs();
    let extra = s.len() - 1 - (traj.continuous_duration() / h - 1e-9).ceil() as usize;
    println!(
        "{from} → {to} rad, h = {h}: {} samples (+{extra}), {:.6} ms vs continuous {:.6} ms; replay end θ error {:.1e}, ω {:.1e}, τ {:.1e}; gaps {:.1e} rad, {:.1e} rad/s; peak {:.4} rad/s",
        s.len() - 1,
        traj.duration() * 1e3,
        traj.continuous_duration() * 1e3,
        r.end[0] - to,
        r.end[1],
        tau_end - load.torque(to) / b.gear,
        r.gap[0],
        r.gap[1],
        r.peak
    );
    // The goal: 1e-9 relative to the stroke and to the speed limit of the move's direction
    // (speed_max towards larger θ, −speed_min towards smaller). The library's samples land
    // within 1e-11; the rest is the two integrations' error (1e-9 relative tolerance, RK4
    // with n steps per sample).
    let w = b.speed_towards(from, to);
    assert!((r.end[0] - to).abs() < 1e-9 * stroke, "{:?}", r.end);
    assert!(r.end[1].abs() < 1e-9 * w, "{:?}", r.end);
    assert!((tau_end - load.torque(to) / b.gear).abs() < 1e-9);
    assert!(r.gap[0] < 1e-9 * stroke && r.gap[1] < 1e-9 * w);
    // Limits (1e-9 relative), the speed between samples included.
    assert!(r.torque_excess <= 1e-9, "{}", r.torque_excess);
    assert!(r.rate_excess <= 1e-9, "{}", r.rate_excess);
    assert!(r.peak <= w * (1.0 + 1e-9), "{}", r.peak);
    // Never faster than the continuous optimum.
    assert!(traj.duration() >= traj.continuous_duration());
    let rel = traj.duration() / traj.continuous_duration() - 1.0;
    (extra, rel, s.len() - 1)
}

#[test]
fn pendulum_samples_replay_to_the_goal_within_the_limits() {
    let mut extras = [0usize; ferrocam::otg::EXTRA_SAMPLES + 1];
    let mut worst = 0.0_f64;
    for (from, to) in [(0.0, 1.0), (0.0, -1.0), (0.0, 0.3), (0.5, 1.4), (1.2, 0.4)] {
        for h in [1e-3, 2.5e-4, 1.7e-4] {
            // 40 RK4 steps per sample (≤ 25 µs): error ~ (25 µs)⁴ scale ≪ 1e-12.
            let (extra, rel, _) = check(&Pendulum, &JERK, from, to, h, 40);
            extras[extra] += 1;
            worst = worst.max(rel);
        }
    }
    println!("samples beyond ⌈T/h⌉: {extras:?}; largest sampled/continuous − 1 = {worst:.3e}");
}

/// A deterministic sweep of 60 pendulum moves (start in [−1, 1] rad, stroke ±[0.02, 2]
/// rad, h in [0.1, 2] ms, a linear congruential generator): every one is constructed and
/// replays within the limits, those whose continuous plan cruises at the speed limit
/// included; reports how many cruise and the distribution of extra samples.
#[test]
fn pendulum_sweep() {
    let mut state: u64 = 0x2545_f491_4f6c_dd1d;
    let mut next = move || {
        state = state
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        (state >> 11) as f64 / (1u64 << 53) as f64
    };
    let (mut extras, mut cruise) = ([0usize; ferrocam::otg::EXTRA_SAMPLES + 1], 0);
    let (mut worst, mut worst_cruise) = (0.0_f64, 0.0_f64);
    for _ in 0..60 {
        let from = 2.0 * next() - 1.0;
        let stroke = 0.02 + 1.98 * next();
        let to = if next() < 0.5 {
            from + stroke
        } else {
            from - stroke
        };
        let h = 1e-4 + 1.9e-3 * next();
        // 20 RK4 steps per sample (≤ 0.1 ms): error ≪ 1e-12.
        let (extra, rel, _) = check(&Pendulum, &JERK, from, to, h, 20);
        let plan = VaryingJerkTrajectory::new(&Pendulum, &JERK, from, to).unwrap();
        if plan.phases()[3].1 > 0.0 {
            cruise += 1;
            worst_cruise = worst_cruise.max(rel);
        }
        extras[extra] += 1;
        worst = worst.max(rel);
    }
    println!(
        "sweep: {cruise} cruise at the speed limit (worst sampled/continuous − 1 = {worst_cruise:.3e}); samples beyond ⌈T/h⌉: {extras:?}; largest sampled/continuous − 1 = {worst:.3e}"
    );
    // The deterministic sweep contains cruising plans (22 of the 60), so the sampled
    // cruise is exercised.
    assert!(cruise > 0);
}

/// The reference mechanism's stroke at ±42 N·m, 21 kN·m/s, 314 rad/s, h = 0.25 ms.
#[test]
fn reference_stroke_sampled() {
    let load = ferrocam::reference::load();
    let limits = ferrocam::reference::varying_jerk_limits();
    let d = load.stroke();
    for (from, to) in [(0.0, d), (d, 0.0)] {
        check(&load, &limits, from, to, 2.5e-4, 20);
    }
}

/// The 2.5 rad move cruises at 20 rad/s (also at a 10× faster torque rate, where the
/// cruise is longer), both directions: replays within the limits and reaches the goal.
#[test]
fn sampled_cruise_at_the_speed_limit() {
    let fast = VaryingJerkLimits {
        torque_rate_min: -1e4,
        torque_rate_max: 1e4,
        ..JERK
    };
    for limits in [&JERK, &fast] {
        let plan = VaryingJerkTrajectory::new(&Pendulum, limits, 0.0, 2.5).unwrap();
        assert!(plan.phases()[3].1 > 0.0, "the continuous plan cruises");
        for (from, to) in [(0.0, 2.5), (2.5, 0.0)] {
            for h in [1e-3, 2.5e-4] {
                // 20 RK4 steps per sample (≤ 50 µs): error ≪ 1e-12.
                check(&Pendulum, limits, from, to, h, 20);
            }
        }
    }
}

/// An asymmetric speed range, −12 ≤ ω ≤ 20 rad/s: the 2.5 rad moves cruise at the limit of
/// their direction on the sample grid too (the move to smaller θ at 12 rad/s, in more
/// samples), with and without torque-rate limit.
#[test]
fn sampled_asymmetric_speed_range() {
    let jerk = VaryingJerkLimits {
        base: VaryingLimits {
            speed_min: -12.0,
            ..JERK.base
        },
        ..JERK
    };
    let mut samples = vec![];
    for (from, to) in [(0.0, 2.5), (0.0, -2.5)] {
        let (_, _, n) = check(&Pendulum, &jerk, from, to, 1e-3, 20);
        let free = VaryingSampledTrajectory::without_torque_rate_limit(
            &Pendulum, &jerk.base, from, to, 1e-3,
        )
        .unwrap();
        check_traj(&Pendulum, &jerk.base, None, &free, (from, to), 20);
        let w = jerk.base.speed_towards(from, to);
        // Near the limit of its direction (the samples cut the corners: measured 0.99 w).
        assert!(free.peak_speed() > 0.98 * w, "{}", free.peak_speed());
        samples.push(n);
    }
    assert!(samples[1] > samples[0], "{samples:?}");
}

#[test]
fn bad_sample_time_is_refused() {
    let err = VaryingSampledTrajectory::new(&Pendulum, &JERK, 0.0, 1.0, -1e-3).unwrap_err();
    assert!(err.to_string().contains("sample_time"), "{err}");
    let rate = Some((JERK.torque_rate_min, JERK.torque_rate_max));
    let mode = Mode::Sampled { sample_time: -1e-3 };
    let err = planned_duration(&Pendulum, &JERK.base, rate, (0.0, 1.0), mode).unwrap_err();
    assert!(err.to_string().contains("sample_time"), "{err}");
}

/// A constant load against the constant-dynamics sampled mode (`SampledTrajectory`, the
/// exact sampled construction of Bäckström (2014), time-optimal on the grid): the varying sampled mode
/// can never use fewer samples, and its samples are reported next to it. Also very coarse
/// samples (a move of 4 samples).
#[test]
fn constant_load_against_the_constant_sampled_mode() {
    use ferrocam::load::ConstantLoad;
    use ferrocam::otg::{AxisState, OtgAxis, OtgLimits, OtgTarget, SampledTrajectory};
    let load = ConstantLoad::new(0.01).unwrap();
    let limits = VaryingJerkLimits {
        base: VaryingLimits {
            constant_inertia: 0.0,
            ..JERK.base
        },
        ..JERK
    };
    let axis_limits = OtgLimits::symmetric(1000.0, 10.0, 20.0);
    for (to, h) in [(0.3, 1e-3), (0.3, 2e-2), (0.6, 2.5e-4), (0.05, 1e-3)] {
        let ours = VaryingSampledTrajectory::new(&load, &limits, 0.0, to, h).unwrap();
        let axis = OtgAxis::new(0.01, 1.0, 0.0, axis_limits, h).unwrap();
        let target = OtgTarget {
            position: to,
            speed: 0.0,
        };
        let exact = SampledTrajectory::new(&axis, &AxisState::default(), &target).unwrap();
        let (n, m) = (ours.samples().len() - 1, exact.samples().len() - 1);
        println!(
            "constant J, 0 → {to} rad, h = {h}: varying sampled {n}, constant sampled {m} samples"
        );
        assert!(n >= m, "{n} < {m}");
        // The front door gives a constant load with a torque-rate limit the constant
        // sampled mode.
        let mode = Mode::Sampled { sample_time: h };
        let rate = Some((limits.torque_rate_min, limits.torque_rate_max));
        let front = planned_duration(&load, &limits.base, rate, (0.0, to), mode).unwrap();
        assert_eq!(front, exact.duration());
        check(&load, &limits, 0.0, to, h, 40);
    }
}

/// A torque-rate limit ±u [N·m/s] on `base`, or none.
fn sampled(
    load: &impl Load,
    base: &VaryingLimits,
    rate: Option<f64>,
    (from, to): (f64, f64),
    h: f64,
) -> usize {
    // 20 RK4 steps per sample (≤ 50 µs): error ≪ 1e-12.
    let (extra, _, n) = if let Some(u) = rate {
        let limits = VaryingJerkLimits {
            base: *base,
            torque_rate_min: -u,
            torque_rate_max: u,
        };
        check(load, &limits, from, to, h, 20)
    } else {
        let traj =
            VaryingSampledTrajectory::without_torque_rate_limit(load, base, from, to, h).unwrap();
        // The continuous bound is the no-jerk optimum (checked against the fine-grid phase
        // plane in `otg_varying.rs`).
        let t0 = rest_to_rest_duration(load, base, from, to).unwrap();
        assert_eq!(traj.continuous_duration(), t0);
        let mode = Mode::Sampled { sample_time: h };
        let front = planned_duration(load, base, None, (from, to), mode).unwrap();
        assert_eq!(front, traj.duration());
        check_traj(load, base, None, &traj, (from, to), 20)
    };
    println!("  torque-rate limit {rate:?} N·m/s: {n} samples, +{extra} beyond ⌈T/h⌉");
    n
}

/// The sample counts at torque-rate limits from the reference 21 000 N·m/s up to 1e7 N·m/s
/// (where the ramps are far shorter than a sample: 84 N·m at 1e7 N·m/s take 8.4 µs) and
/// without one, at sample time `h`, for the pendulum moves `pendulum` and the reference
/// stroke both ways (if `reference`): each replays within the limits to the goal, and the
/// count never grows as the limit is raised or removed.
fn rate_sweep(h: f64, pendulum: &[(f64, f64)], reference: bool) {
    let rates = [
        Some(ferrocam::reference::TORQUE_RATE_LIMIT),
        Some(1e5),
        Some(1e7),
        None,
    ];
    let load = ferrocam::reference::load();
    let d = load.stroke();
    let mut counts = Vec::new();
    for &(from, to) in pendulum {
        let n: Vec<usize> = rates
            .iter()
            .map(|&u| sampled(&Pendulum, &JERK.base, u, (from, to), h))
            .collect();
        counts.push((from, to, n));
    }
    let strokes: &[(f64, f64)] = if reference {
        &[(0.0, d), (d, 0.0)]
    } else {
        &[]
    };
    for &(from, to) in strokes {
        let base = ferrocam::reference::varying_limits();
        let n: Vec<usize> = rates
            .iter()
            .map(|&u| sampled(&load, &base, u, (from, to), h))
            .collect();
        counts.push((from, to, n));
    }
    for (from, to, n) in counts {
        println!("{from:.4} → {to:.4} rad, h = {h}: samples at {rates:?} N·m/s: {n:?}");
        assert!(n.windows(2).all(|w| w[1] <= w[0]), "{n:?}");
    }
}

/// The pendulum's 1 rad and cruising 2.5 rad moves, both directions.
const PENDULUM_MOVES: [(f64, f64); 4] = [(0.0, 1.0), (1.0, 0.0), (0.0, 2.5), (2.5, 0.0)];

/// [`rate_sweep`] at h = 1 ms (pendulum and reference stroke) and 0.25 ms (reference
/// stroke).
#[test]
fn torque_rate_limits_up_to_none() {
    rate_sweep(1e-3, &PENDULUM_MOVES, true);
    rate_sweep(2.5e-4, &[], true);
}

/// [`rate_sweep`] of the pendulum at h = 0.25 ms (a test of its own: about 3 s unoptimised).
#[test]
fn torque_rate_limits_up_to_none_fine_pendulum() {
    rate_sweep(2.5e-4, &PENDULUM_MOVES, false);
}
