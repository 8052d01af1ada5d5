//! Time-optimal trajectories against the `rsruckig` oracle (kinematic case J = G = 1) on
//! seeded random start states and target velocities.

use ferrocam::otg::{ContinuousTrajectory, OtgAxis, OtgError, SampledTrajectory, follow_deadbeat};

#[path = "common/otg_cases.rs"]
mod otg_cases;
use otg_cases::{Rng, case, ruckig_duration};

const CASES: usize = 10_000;

#[test]
fn continuous_durations_equal_ruckig() {
    let mut rng = Rng(0x005E_ED0F_0076);
    let (mut tested, mut unavoidable, mut worst) = (0, 0, 0.0_f64);
    while tested < CASES {
        let c = case(&mut rng);
        let traj = match ContinuousTrajectory::new(&c.axis, &c.start, &c.target) {
            Ok(t) => t,
            // Start states that must cross a speed limit are refused (Ruckig would brake
            // through the limit first); they are not part of the comparison.
            Err(OtgError::StartSpeedUnavoidable { .. }) => {
                unavoidable += 1;
                continue;
            }
            Err(e) => panic!("{e}: {:?} {:?} {:?}", c.axis.limits(), c.start, c.target),
        };
        let want = ruckig_duration(&c);
        let rel = (traj.duration() - want).abs() / want.max(1e-3);
        worst = worst.max(rel);
        // 1e-8 relative: both solve the same switching equations in f64; Ruckig polishes
        // its roots to ~1e-12, ours are solved to machine precision.
        assert!(
            rel <= 1e-8,
            "case {tested}: {:?} {:?} {:?}: ours {} ruckig {want}",
            c.axis.limits(),
            c.start,
            c.target,
            traj.duration()
        );
        tested += 1;
    }
    println!("{tested} cases, {unavoidable} unavoidable starts skipped, worst relative {worst:e}");
}

/// The sampled construction on random cases of the same kind, with a sample time per case
/// that gives 10 to 300 samples. Every trajectory it returns is never faster than the
/// continuous optimum T, ends exactly on the target, stays within the limits and is
/// followed by the deadbeat controller without violation. The target "at most
/// ceil(T/h)·h + h for every case" is NOT met: measured on this set, 93.7 % take exactly
/// ceil(T/h) samples, 5.4 % one more, 0.36 % two more and 0.57 % find no patch. The counts
/// are asserted so that a regression shows; see the module documentation of the sampled
/// mode.
#[test]
fn sampled_durations_against_continuous() {
    let mut rng = Rng(0x005E_ED0F_0076);
    let (mut tested, mut exact, mut plus_one, mut plus_two, mut no_patch) = (0, 0, 0, 0, 0);
    let mut worst_follow = 0.0_f64;
    while tested < CASES {
        let c = case(&mut rng);
        let Ok(cont) = ContinuousTrajectory::new(&c.axis, &c.start, &c.target) else {
            continue;
        };
        let t = cont.duration();
        let samples_wanted = rng.uniform(10.0, 300.0);
        if t < 1e-9 {
            continue;
        }
        tested += 1;
        let l = *c.axis.limits();
        let axis = OtgAxis::new(1.0, 1.0, 0.0, l, t / samples_wanted).unwrap();
        let h = axis.sample_time();
        let traj = match SampledTrajectory::new(&axis, &c.start, &c.target) {
            Ok(traj) => traj,
            Err(OtgError::NoSampledPatch) => {
                no_patch += 1;
                continue;
            }
            Err(e) => panic!("{e}"),
        };
        let n = traj.samples().len() - 1;
        let whole = (t / h - 1e-9).ceil() as usize;
        // T ≤ n h, with 1e-9 relative slack for the rounding of T/h.
        assert!(
            n as f64 * h >= t * (1.0 - 1e-9),
            "faster than optimal: {n} {whole}"
        );
        match n - whole {
            0 => exact += 1,
            1 => plus_one += 1,
            2 => plus_two += 1,
            more => panic!("{more} samples more than ceil(T/h)"),
        }
        // 1e-9: the brief's bound; the construction is exact up to rounding (~1e-15).
        let last = traj.samples()[n];
        let scale = 1.0 + c.target.position.abs();
        assert!((last.position - c.target.position).abs() <= 1e-9 * scale);
        assert!((last.speed - c.target.speed).abs() <= 1e-9 && last.torque.abs() <= 1e-9);
        for s in traj.samples() {
            assert!(
                s.torque_rate <= l.torque_rate_max + 1e-9
                    && s.torque_rate >= l.torque_rate_min - 1e-9
            );
            assert!(s.torque <= l.torque_max + 1e-9 && s.torque >= l.torque_min - 1e-9);
            assert!(s.speed <= l.speed_max + 1e-9 && s.speed >= l.speed_min - 1e-9);
        }
        let follow = follow_deadbeat(&axis, traj.samples());
        worst_follow = worst_follow.max(follow.max_violation);
        assert!(
            follow.max_violation <= 1e-9 && follow.final_error <= 1e-9,
            "{follow:?}"
        );
    }
    println!(
        "{tested} cases: {exact} at ceil(T/h), {plus_one} +1, {plus_two} +2, {no_patch} no patch; worst deadbeat violation {worst_follow:e}"
    );
    // Regression guard on the measured counts (9207 / 522 / 34 / 237 of 10 000).
    assert!(
        exact >= 9200 && no_patch <= 240 && plus_two <= 40,
        "worse than measured"
    );
}

/// Asymmetric torque-rate limits (which Ruckig cannot express): the continuous trajectory
/// ends on the target, stays within every limit on a fine grid, and the independent
/// sampled construction — a feasible trajectory, so never faster than the optimum — never
/// comes out shorter than it. A continuous plan that missed the optimum would show up as a
/// sampled trajectory below T.
#[test]
fn asymmetric_torque_rate_limits() {
    let mut rng = Rng(0xA5A5_0F0F_1234);
    let mut tested = 0;
    while tested < 2000 {
        let c = case(&mut rng);
        let mut l = *c.axis.limits();
        l.torque_rate_min = -rng.uniform(1.0, 10.0);
        let h_cases = rng.uniform(20.0, 200.0);
        let Ok(axis) = OtgAxis::new(1.0, 1.0, 0.0, l, 1e-3) else {
            continue;
        };
        let Ok(cont) = ContinuousTrajectory::new(&axis, &c.start, &c.target) else {
            continue;
        };
        tested += 1;
        let t = cont.duration();
        let end = cont.integrated_end();
        // 1e-9: exactness of the construction, far above rounding.
        assert!((end.position - c.target.position).abs() <= 1e-9 * (1.0 + c.target.position.abs()));
        assert!((end.speed - c.target.speed).abs() <= 1e-9 && end.torque.abs() <= 1e-9);
        for i in 0..=400 {
            let (s, u) = cont.at(t * f64::from(i) / 400.0);
            assert!(
                u <= l.torque_rate_max * (1.0 + 1e-12) && u >= l.torque_rate_min * (1.0 + 1e-12)
            );
            assert!(s.torque <= l.torque_max + 1e-9 && s.torque >= l.torque_min - 1e-9);
            assert!(
                s.speed <= l.speed_max + 1e-9 && s.speed >= l.speed_min - 1e-9,
                "{s:?}"
            );
        }
        if t < 1e-9 {
            continue;
        }
        let sampled_axis = OtgAxis::new(1.0, 1.0, 0.0, l, t / h_cases).unwrap();
        if let Ok(traj) = SampledTrajectory::new(&sampled_axis, &c.start, &c.target) {
            assert!(
                traj.duration() >= t * (1.0 - 1e-9),
                "sampled {} below T {t}",
                traj.duration()
            );
        }
    }
}
