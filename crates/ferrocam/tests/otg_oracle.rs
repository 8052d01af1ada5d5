//! Time-optimal trajectories against the `rsruckig` oracle (kinematic case J = G = 1) on
//! seeded random start states and target velocities, planned through the front door
//! `otg::plan`.

use ferrocam::otg::{Mode, OtgAxis, OtgError, Planner, Sample, follow_deadbeat, plan};

#[path = "common/otg_cases.rs"]
mod otg_cases;
use otg_cases::{
    Case, Rng, after_brake, brake_excursion, case, grid_crossing, input, must_cross,
    ruckig_duration,
};
use rsruckig::prelude::*;

const CASES: usize = 10_000;

#[test]
fn continuous_durations_equal_ruckig() {
    let mut rng = Rng(0x005E_ED0F_0076);
    let (mut tested, mut braked, mut worst) = (0, 0, 0.0_f64);
    while tested < CASES {
        let c = case(&mut rng);
        let planned = input(&c, Mode::Continuous);
        let traj = plan(&planned)
            .unwrap_or_else(|e| panic!("{e}: {:?} {:?} {:?}", c.axis.limits(), c.start, c.target));
        assert_eq!(traj.planner(), Planner::ConstantContinuous);
        // Starts that must cross a speed limit begin with the brake pre-phase (Ruckig's too).
        if must_cross(&c) {
            braked += 1;
        }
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
    println!("{tested} cases ({braked} with a brake pre-phase), worst relative {worst:e}");
    // The set must exercise the brake (about 10 % of the starts).
    assert!(braked > 500, "{braked}");
}

/// The sampled construction on random cases of the same kind, with a sample time per case
/// that gives 10 to 300 samples. Every trajectory is never faster than the continuous
/// optimum T, at most 4095 samples longer than ceil(T/h)·h (the construction's length
/// search; the aim is one — see the counts at the end), ends exactly on the
/// target, stays within the limits (beyond the speed limit only by the brake excursion of
/// a start that must cross it, in continuous time or on the grid) and is followed by the
/// deadbeat controller exactly. (About 150 lines: one loop that keeps the counts; the
/// checks of each case are the helpers below it.)
#[test]
fn sampled_durations_against_continuous() {
    let mut rng = Rng(0x005E_ED0F_0076);
    // Counts of n − ceil(T/h) = 0, 1, 2, more; no patch; and the same for braked starts.
    let (mut tested, mut extra, mut no_patch) = (0, [0usize; 4], 0);
    // Starts that must pass a speed limit on the sample grid although not in continuous
    // time (no sampled trajectory keeps the limit): planned with the grid brake.
    let mut grid_crossings = 0;
    let (mut braked, mut braked_extra) = (0, [0usize; 4]);
    // Cases beyond ceil(T/h) + 1 (or without patch) for which no trajectory of duration
    // ceil(T/h)·h to (ceil(T/h) + 1)·h exists even in continuous time (Ruckig's blocked
    // intervals): for them the bound ceil(T/h) + 1 is impossible.
    let mut blocked = 0;
    let mut worst_follow = 0.0_f64;
    // Cases beyond ceil(T/h) + 7: found by the probing length search.
    let mut far = 0;
    // Largest n − (continuous lower bound) over the blocked cases.
    let mut blocked_gap = 0;
    while tested < CASES {
        let c = case(&mut rng);
        let t = plan(&input(&c, Mode::Continuous)).unwrap().duration();
        let samples_wanted = rng.uniform(10.0, 300.0);
        if t < 1e-9 {
            continue;
        }
        tested += 1;
        let l = *c.axis.limits();
        let h = t / samples_wanted;
        let sampled = input(&c, Mode::Sampled { sample_time: h });
        let traj = match plan(&sampled) {
            Ok(traj) => traj,
            Err(OtgError::NoSampledPatch) => {
                no_patch += 1;
                let whole = (t / h - 1e-9).ceil() as usize;
                let proven = !must_cross(&c) && continuous_bound(&c, whole, h) > whole + 1;
                if proven {
                    blocked += 1;
                }
                println!(
                    "no patch (blocked {proven}): {:?} {:?} {:?} h={h:e} T={t:e}",
                    l, c.start, c.target
                );
                continue;
            }
            Err(e) => panic!("{e}"),
        };
        assert_eq!(traj.planner(), Planner::ConstantSampled);
        let samples = traj.samples(h).unwrap();
        // A braked start is compared from where its sampled brake ends: the sampled and
        // the continuous brake leave the speed limit differently (the sampled one lands on
        // the torque limit at a sample), so only the rest is a like-for-like comparison.
        let (m, rest) = after_brake(&c, &samples, h);
        let t = if m == 0 {
            t
        } else {
            plan(&input(&rest, Mode::Continuous)).unwrap().duration()
        };
        let n = samples.len() - 1 - m;
        let (v_min, v_max) = speed_extremes(&samples, h);
        // A grid crossing passes the limit by the least any sampled trajectory must
        // (`grid_crossing`'s speed, to 1e-9 rad/s: the construction is exact to rounding),
        // within the documented bound v_lim − (v₀ − a₀²/(2 j)) + h·|a₀|/2 ≤ h·|a₀|/2, and
        // `limit_violation` reports it.
        let mut excursion = brake_excursion(&c, h);
        if let Some(lowest) = grid_crossing(&c, h) {
            grid_crossings += 1;
            let (reached, limit, bound) = grid_crossing_reached(&c, h, (v_min, v_max), lowest);
            excursion = (reached - limit).abs();
            let own = traj.limit_violation().unwrap();
            assert!(own >= excursion / limit.abs() * (1.0 - 1e-9), "{own}");
            println!(
                "grid crossing ({reached} beyond {limit}, bound {bound}, +{} after {m} \
                 brake samples): {:?} {:?} {:?} h={h:e} T={t:e}",
                n - (t / h - 1e-9).ceil() as usize,
                l,
                c.start,
                c.target
            );
        }
        let whole = (t / h - 1e-9).ceil() as usize;
        // T ≤ n h, with 1e-9 relative slack for the rounding of T/h.
        assert!(
            n as f64 * h >= t * (1.0 - 1e-9),
            "faster than optimal: {n} {whole} {:?} {:?} {:?} h={h:e}",
            l,
            c.start,
            c.target
        );
        let over = (n - whole).min(3);
        assert!(
            n - whole <= 4095,
            "{} samples more than ceil(T/h)",
            n - whole
        );
        if n - whole > 7 {
            far += 1;
        }
        extra[over] += 1;
        if must_cross(&c) {
            braked += 1;
            braked_extra[over] += 1;
        }
        if over > 1 {
            // The lower bound on n from continuous time (blocked durations), for starts
            // without a brake (the others are compared from where the brake ends).
            let bound = if m == 0 {
                continuous_bound(&c, whole, h)
            } else {
                whole
            };
            if bound > whole + 1 {
                blocked += 1;
                blocked_gap = blocked_gap.max(n - bound);
            }
            println!(
                "+{} (continuous bound +{}): {:?} {:?} {:?} h={h:e} T={t:e}",
                n - whole,
                bound - whole,
                l,
                c.start,
                c.target
            );
        }
        assert_ends_within_limits(&c, &samples, h, excursion);
        // The plant follows exactly: no violation beyond the trajectory's own (the brake's).
        let own = traj.limit_violation().unwrap();
        worst_follow = worst_follow.max(follow_excess(&c, &samples, h, own));
    }
    println!(
        "{tested} cases: n - ceil(T/h) = 0, 1, 2, more: {extra:?} ({far} beyond + 7), \
         {no_patch} no patch, {grid_crossings} grid crossings (planned with the grid brake) \
         ({blocked} of the beyond-target cases provably blocked, n at most \
         {blocked_gap} above their continuous bound); {braked} braked starts: \
         {braked_extra:?}; worst extra deadbeat violation {worst_follow:e}"
    );
    // The target of every case within ceil(T/h) + 1, no failure, is NOT met, and
    // cannot be for every case: with a non-zero target speed the feasible durations need
    // not form an interval (a late arrival must give away distance v_f·δ), so
    // (ceil(T/h) + 1)·h can lie in a blocked interval — `blocked` counts the cases Ruckig
    // proves so; a sample-only LP (see the README) proves more. The grid crossings have no
    // sampled trajectory within the limits at all (the LP of `otg_sampled_lp.py --prefix`
    // confirms it independently), so they are planned with the least excursion and
    // counted from where that brake ends. This guards the measured counts (9429 / 513 /
    // 36 / 22 of which 7 beyond + 7, 0 no patch, 4 grid crossings — a property of the
    // seeded set, checked exactly —, 6 blocked and these exactly on their continuous
    // bound, of 10 000) against regressions: a case may only move to fewer
    // samples.
    assert!(
        extra[0] >= 9429
            && extra[0] + extra[1] >= 9942
            && extra[0] + extra[1] + extra[2] >= 9974
            && no_patch == 0
            && grid_crossings == 4
            && blocked >= 6
            && blocked_gap == 0,
        "worse than measured"
    );
}

/// The speed's extremes over a sampled trajectory, at and between the samples (where the
/// torque, = acceleration for J = G = 1, crosses zero inside a sample of `h` \[s\]).
fn speed_extremes(samples: &[Sample], h: f64) -> (f64, f64) {
    let (mut v_min, mut v_max) = (f64::INFINITY, f64::NEG_INFINITY);
    for s in samples {
        let crossing = -s.torque / s.torque_rate;
        let inner = (crossing > 0.0 && crossing < h).then(|| s.speed + s.torque * crossing / 2.0);
        for v in [Some(s.speed), inner].into_iter().flatten() {
            v_min = v_min.min(v);
            v_max = v_max.max(v);
        }
    }
    (v_min, v_max)
}

/// For a grid crossing of `c` on the grid of `h` with the speed extremes `(v_min, v_max)`:
/// the speed reached, the limit passed and the documented bound on the excursion,
/// v_lim − (v₀ − a₀²/(2 j)) + h·|a₀|/2; asserts that the speed reached is `lowest` (the
/// least any sampled trajectory must reach, to 1e-9 rad/s) and within the bound.
fn grid_crossing_reached(
    c: &Case,
    h: f64,
    (v_min, v_max): (f64, f64),
    lowest: f64,
) -> (f64, f64, f64) {
    let l = c.axis.limits();
    let (v, a) = (c.start.speed, c.start.torque);
    let (reached, limit, over) = if a < 0.0 {
        (
            v_min,
            l.speed_min,
            l.speed_min - (v - a * a / (2.0 * l.torque_rate_max)),
        )
    } else {
        (
            v_max,
            l.speed_max,
            v + a * a / (2.0 * -l.torque_rate_min) - l.speed_max,
        )
    };
    let bound = over + h * a.abs() / 2.0;
    let excursion = (reached - limit).abs();
    assert!(
        (reached - lowest).abs() <= 1e-9 && excursion <= bound + 1e-9,
        "grid crossing to {reached}, least {lowest}, bound {bound} beyond {limit}"
    );
    (reached, limit, bound)
}

/// The end of a sampled trajectory of `c` on the target (to 1e-9: the construction is
/// exact up to rounding, ~1e-15), and its torque rate, torque and speed at and between the
/// samples within the limits (the speed beyond them by `excursion` at most).
fn assert_ends_within_limits(c: &Case, samples: &[Sample], h: f64, excursion: f64) {
    let l = c.axis.limits();
    let last = samples[samples.len() - 1];
    let scale = 1.0 + c.target.position.abs();
    assert!(
        (last.position - c.target.position).abs() <= 1e-9 * scale,
        "{last:?} {:?} {:?} {:?} h={h:e} braked {}",
        l,
        c.start,
        c.target,
        must_cross(c)
    );
    assert!((last.speed - c.target.speed).abs() <= 1e-9 && last.torque.abs() <= 1e-9);
    // Between the samples: the speed's extremum inside a sample, where the torque
    // (= acceleration, J = G = 1) crosses zero, within the same bounds.
    for s in samples {
        let crossing = -s.torque / s.torque_rate;
        if crossing > 0.0 && crossing < h {
            let v = s.speed + s.torque * crossing / 2.0;
            assert!(
                v <= l.speed_max + excursion + 1e-9 && v >= l.speed_min - excursion - 1e-9,
                "{v} inside {s:?} {l:?} {:?} {:?} h={h:e}",
                c.start,
                c.target
            );
        }
    }
    for s in samples {
        assert!(
            s.torque_rate <= l.torque_rate_max + 1e-9 && s.torque_rate >= l.torque_rate_min - 1e-9
        );
        assert!(
            s.torque <= l.torque_max + 1e-9 && s.torque >= l.torque_min - 1e-9,
            "{s:?} {:?} {:?} {:?} h={h:e}",
            l,
            c.start,
            c.target
        );
        assert!(
            s.speed <= l.speed_max + excursion + 1e-9 && s.speed >= l.speed_min - excursion - 1e-9,
            "{s:?} {excursion} {:?} {:?} {:?} h={h:e}",
            l,
            c.start,
            c.target
        );
    }
}

/// How far the deadbeat follower's largest violation exceeds the trajectory's own `own`;
/// asserts that it follows exactly (to 1e-9).
fn follow_excess(c: &Case, samples: &[Sample], h: f64, own: f64) -> f64 {
    let axis = OtgAxis::new(1.0, 1.0, 0.0, *c.axis.limits(), h).unwrap();
    let follow = follow_deadbeat(&axis, samples);
    assert!(
        follow.max_violation <= own + 1e-9
            && follow.max_position_error <= 1e-9
            && follow.final_error <= 1e-9,
        "{follow:?}"
    );
    follow.max_violation - own
}

/// The smallest sample count n ≥ `whole` that continuous time allows for case `c` with
/// sample time `h`: Ruckig, asked for a duration of at least `whole`·h, returns the
/// shortest feasible one D (past a blocked interval if `whole`·h lies in one); a sampled
/// trajectory within the limits is a continuous one, so n·h ≥ D. 1e-9 relative: far above
/// Ruckig's rounding, far below a sample.
fn continuous_bound(c: &otg_cases::Case, whole: usize, h: f64) -> usize {
    let mut input = otg_cases::ruckig_input(c);
    input.minimum_duration = Some(whole as f64 * h);
    let mut otg = Ruckig::<1, ThrowErrorHandler>::new(None, c.axis.sample_time());
    let mut traj = Trajectory::new(None);
    otg.calculate(&input, &mut traj)
        .expect("ruckig rejects the case");
    ((traj.get_duration() / h - 1e-9).ceil() as usize).max(whole)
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
        let c = otg_cases::Case { axis, ..c };
        let continuous = input(&c, Mode::Continuous);
        let cont = plan(&continuous).unwrap();
        tested += 1;
        let excursion = brake_excursion(&c, 0.0);
        let t = cont.duration();
        // 1e-9: exactness of the construction, far above rounding (the end integrated
        // through the phases).
        let miss = cont.final_error().unwrap();
        assert!(miss <= 1e-9 * (1.0 + c.target.position.abs()), "{miss}");
        for i in 0..=400 {
            let s = cont.at(t * f64::from(i) / 400.0).unwrap();
            let u = s.torque_rate;
            assert!(
                u <= l.torque_rate_max * (1.0 + 1e-12) && u >= l.torque_rate_min * (1.0 + 1e-12)
            );
            assert!(s.torque <= l.torque_max + 1e-9 && s.torque >= l.torque_min - 1e-9);
            assert!(
                s.speed <= l.speed_max + excursion + 1e-9
                    && s.speed >= l.speed_min - excursion - 1e-9,
                "{s:?}"
            );
        }
        if t < 1e-9 {
            continue;
        }
        let h = t / h_cases;
        let sampled = input(&c, Mode::Sampled { sample_time: h });
        if let Ok(traj) = plan(&sampled) {
            let (m, rest) = after_brake(&c, &traj.samples(h).unwrap(), h);
            let t = if m == 0 {
                t
            } else {
                plan(&input(&rest, Mode::Continuous)).unwrap().duration()
            };
            let rest_duration = traj.duration() - m as f64 * h;
            assert!(
                rest_duration >= t * (1.0 - 1e-9),
                "sampled {rest_duration} below T {t}"
            );
        }
    }
}
