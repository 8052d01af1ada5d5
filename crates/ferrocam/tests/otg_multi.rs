//! Multi-axis synchronisation against the `rsruckig` oracle (kinematic axes J = G = 1) on
//! seeded random 3-DoF cases with random start states and target speeds, and phase
//! synchronisation against the one-axis problem of the path parameter.

use ferrocam::load::ConstantLoad;
use ferrocam::otg::{
    AxisState, Bounds, ContinuousTrajectory, Input, Limits, Mode, OtgTarget, Sync, plan, plan_multi,
};

#[path = "common/otg_cases.rs"]
mod otg_cases;
use otg_cases::{Case, Rng, brake_excursion, case, input, ruckig_input_dofs, time_sync_cases};
use rsruckig::prelude::*;

/// Random 3-DoF cases of the time-synchronisation comparison.
const TIME_CASES: usize = 10_000;

fn ruckig(cases: &[Case; 3], sync: Synchronization) -> Trajectory<3> {
    let mut otg = Ruckig::<3, ThrowErrorHandler>::new(None, 1e-3);
    let mut traj = Trajectory::new(None);
    otg.calculate(&ruckig_input_dofs(cases.each_ref(), sync), &mut traj)
        .expect("ruckig rejects the case");
    traj
}

/// Replays a kinematic trajectory (J = G = 1: torque = acceleration, torque rate = jerk)
/// from its start through its phases in closed form, independently of the library's
/// evaluation: whether it ends on the target (1e-9) and keeps every limit (1e-9, plus the
/// brake excursion `allowed` [rad/s] of a start that must cross a speed limit), at the phase
/// ends and at the speed's extremum inside each phase.
fn replays(traj: &ferrocam::otg::Trajectory<'_, ConstantLoad>, c: &Case, allowed: f64) -> bool {
    let l = c.axis.limits();
    let (mut p, mut v, mut a) = (c.start.position, c.start.speed, c.start.torque);
    let speed_ok = |v: f64| v <= l.speed_max + allowed + 1e-9 && v >= l.speed_min - allowed - 1e-9;
    let mut ok = true;
    for phase in traj.phases() {
        let ferrocam::otg::Control::TorqueRate(j) = phase.control else {
            return false;
        };
        let t = phase.duration;
        ok &= j <= l.torque_rate_max * (1.0 + 1e-12) && j >= l.torque_rate_min * (1.0 + 1e-12);
        let zero = -a / j;
        if zero > 0.0 && zero < t {
            ok &= speed_ok(v + a * zero + j * zero * zero / 2.0);
        }
        p += v * t + a * t * t / 2.0 + j * t * t * t / 6.0;
        v += a * t + j * t * t / 2.0;
        a += j * t;
        ok &= speed_ok(v) && a <= l.torque_max + 1e-9 && a >= l.torque_min - 1e-9;
    }
    let scale = 1.0 + c.target.position.abs();
    ok && (p - c.target.position).abs() <= 1e-9 * scale
        && (v - c.target.speed).abs() <= 1e-9
        && a.abs() <= 1e-9
}

/// Time synchronisation on 10 000 random 3-DoF cases against Ruckig's: the common
/// duration equals Ruckig's to 1e-9 relative except where ours is shorter and its
/// trajectories replay exactly within the limits (then Ruckig's is not time-optimal);
/// never longer. Each axis's own minimum is never above the one-axis planner's (the same
/// replay shows the shorter ones valid); every axis ends on its target at the common end
/// to 1e-9 and keeps its limits (beyond them only by the brake excursion of a start that
/// must cross a speed limit).
#[test]
fn time_sync_durations_equal_ruckig() {
    let (mut worst, mut shorter, mut blocked, mut braked) = (0.0_f64, 0, 0, 0);
    let mut own_shorter = 0;
    for (i, cases) in time_sync_cases(TIME_CASES).iter().enumerate() {
        let axes = cases.each_ref().map(|c| input(c, Mode::Continuous));
        let multi = plan_multi(&axes, Sync::Time).unwrap_or_else(|e| panic!("case {i}: {e}"));
        let want = ruckig(cases, Synchronization::Time).get_duration();
        let allowed = cases.each_ref().map(|c| brake_excursion(c, 0.0));
        // 1e-9 relative: both solve switching equations to ~1e-12; min 1 ms for the moves
        // that are nearly at their target already.
        let rel = (multi.duration() - want) / want.max(1e-3);
        if rel < -1e-9 {
            let valid = multi
                .axes()
                .zip(cases)
                .zip(allowed)
                .all(|((t, c), e)| replays(t, c, e));
            assert!(
                valid,
                "case {i}: ours {} below Ruckig's {want} does not replay",
                multi.duration()
            );
            shorter += 1;
        } else {
            worst = worst.max(rel.abs());
            assert!(
                rel <= 1e-9,
                "case {i}: ours {} above Ruckig's {want}",
                multi.duration()
            );
        }
        let slowest = multi
            .axis_durations()
            .unwrap()
            .iter()
            .copied()
            .fold(0.0, f64::max);
        if multi.duration() > slowest * (1.0 + 1e-9) {
            blocked += 1;
        }
        for (a, (traj, c)) in multi.axes().zip(cases).enumerate() {
            let alone = ContinuousTrajectory::new(&c.axis, &c.start, &c.target)
                .unwrap()
                .duration();
            let own = multi.axis_durations().unwrap()[a];
            assert!(
                own <= alone + 1e-9 * alone.max(1e-3),
                "case {i} axis {a}: own minimum {own} above the one-axis planner's {alone}"
            );
            if own < alone - 1e-9 * alone.max(1e-3) {
                own_shorter += 1;
                let one = [input(c, Mode::Continuous)];
                let single = plan_multi(&one, Sync::Time).unwrap();
                assert!((single.duration() - own).abs() <= 1e-12 * own);
                assert!(
                    replays(single.axis(0).unwrap(), c, allowed[a]),
                    "case {i} axis {a}"
                );
            }
            assert!(
                traj.final_error().unwrap() <= 1e-9,
                "case {i} axis {a}: {}",
                traj.final_error().unwrap()
            );
            if allowed[a] > 0.0 {
                braked += 1;
            }
            let l = c.axis.limits();
            let relative = allowed[a] / l.speed_max.min(-l.speed_min);
            let v = traj.limit_violation().unwrap();
            assert!(
                v <= relative + 1e-9,
                "case {i} axis {a}: violation {v} > {relative}"
            );
            assert!(replays(traj, c, allowed[a]), "case {i} axis {a}");
        }
    }
    println!(
        "{TIME_CASES} cases: {shorter} shorter than Ruckig's (replayed valid), the others equal \
         to {worst:e} relative; {blocked} with a common duration above the slowest axis's \
         minimum (blocked); {own_shorter} axes whose own minimum is below the one-axis \
         planner's (replayed valid); {braked} braked axes"
    );
    // The set must exercise the blocked intervals and the brake.
    assert!(blocked > 100 && braked > 1000, "{blocked} {braked}");
}

/// A random rest-to-rest 3-DoF case (positions, asymmetric limits).
fn rest_to_rest(rng: &mut Rng) -> [Case; 3] {
    [0, 1, 2].map(|_| {
        let mut c = case(rng);
        c.start = AxisState {
            position: c.start.position,
            speed: 0.0,
            torque: 0.0,
        };
        c.target = OtgTarget {
            position: c.target.position,
            speed: 0.0,
        };
        c
    })
}

/// The largest distance of Ruckig's trajectory from the straight line, relative to its
/// length, at 200 instants.
fn ruckig_line_deviation(traj: &Trajectory<3>, cases: &[Case; 3]) -> f64 {
    let delta: Vec<f64> = cases
        .iter()
        .map(|c| c.target.position - c.start.position)
        .collect();
    let length2: f64 = delta.iter().map(|d| d * d).sum();
    let mut worst = 0.0_f64;
    for k in 0..=200 {
        let t = traj.get_duration() * f64::from(k) / 200.0;
        let mut p = daov_stack![0.0, 0.0, 0.0];
        traj.at_time(
            t,
            &mut Some(&mut p),
            &mut None,
            &mut None,
            &mut None,
            &mut None,
        );
        let d: Vec<f64> = (0..3).map(|i| p[i] - cases[i].start.position).collect();
        let k = d.iter().zip(&delta).map(|(a, b)| a * b).sum::<f64>() / length2;
        let off2: f64 = d
            .iter()
            .zip(&delta)
            .map(|(a, b)| (a - k * b) * (a - k * b))
            .sum();
        worst = worst.max((off2 / length2).sqrt());
    }
    worst
}

/// Phase synchronisation from rest to rest: the duration equals the one-axis plan of the
/// path parameter with the scaled limits (worked out here per direction) to 1e-9, and the
/// trajectory stays on the line to 1e-12 of its length. Counts how often Ruckig's own
/// phase synchronisation leaves the line on the same cases (it falls back to time
/// synchronisation without saying so).
#[test]
fn phase_sync_is_the_path_problem() {
    let mut rng = Rng(0x9A5E_0000_0042);
    let n = 2000;
    let (mut worst_line, mut ruckig_off_line, mut ruckig_longer) = (0.0_f64, 0, 0);
    let mut ruckig_off_line_symmetric = 0;
    for i in 0..n {
        let cases = rest_to_rest(&mut rng);
        let axes = cases.each_ref().map(|c| input(c, Mode::Continuous));
        let multi = plan_multi(&axes, Sync::Phase).unwrap_or_else(|e| panic!("case {i}: {e}"));
        // The path's limits: an axis of distance Δ bounds ṡ by v_max/Δ for Δ > 0 and by
        // v_min/Δ for Δ < 0 (and the same for s̈, s⃛).
        let (mut v, mut vn, mut a, mut an, mut j) =
            (f64::MAX, f64::MAX, f64::MAX, f64::MAX, f64::MAX);
        for c in &cases {
            let l = c.axis.limits();
            let d = c.target.position - c.start.position;
            let (up, down) = if d > 0.0 { (1.0, -1.0) } else { (-1.0, 1.0) };
            let pick = |max: f64, min: f64, s: f64| if s > 0.0 { max } else { -min };
            v = v.min(pick(l.speed_max, l.speed_min, up) / d.abs());
            vn = vn.min(pick(l.speed_max, l.speed_min, down) / d.abs());
            a = a.min(pick(l.torque_max, l.torque_min, up) / d.abs());
            an = an.min(pick(l.torque_max, l.torque_min, down) / d.abs());
            j = j.min(l.torque_rate_max / d.abs());
        }
        let path = Input {
            load: ConstantLoad::new(1.0).unwrap(),
            inertia: 0.0,
            gear: 1.0,
            start: AxisState::default(),
            target: OtgTarget {
                position: 1.0,
                speed: 0.0,
            },
            limits: Limits {
                torque_rate: Some(Bounds::symmetric(j)),
                torque: Bounds { min: -an, max: a },
                speed: Bounds { min: -vn, max: v },
            },
            mode: Mode::Continuous,
        };
        let want = plan(&path).unwrap().duration();
        assert!(
            (multi.duration() - want).abs() <= 1e-9 * want,
            "case {i}: {} vs {want} {:?} {:?}",
            multi.duration(),
            path.limits,
            cases
                .each_ref()
                .map(|c| (c.start.position, c.target.position))
        );
        let line = multi.max_line_deviation().unwrap();
        worst_line = worst_line.max(line);
        assert!(line <= 1e-12, "case {i}: {line}");
        assert!(multi.final_error().unwrap() <= 1e-9);
        assert!(multi.limit_violation().unwrap() <= 1e-9);
        let theirs = ruckig(&cases, Synchronization::Phase);
        if ruckig_line_deviation(&theirs, &cases) > 1e-6 {
            ruckig_off_line += 1;
        }
        if theirs.get_duration() > want * (1.0 + 1e-9) {
            ruckig_longer += 1;
        }
        // The same cases with symmetric limits (the maxima on both sides).
        let symmetric = cases.each_ref().map(|c| {
            let l = *c.axis.limits();
            let axis = ferrocam::otg::OtgAxis::new(
                1.0,
                1.0,
                0.0,
                ferrocam::otg::OtgLimits::symmetric(l.torque_rate_max, l.torque_max, l.speed_max),
                1e-3,
            )
            .unwrap();
            Case { axis, ..*c }
        });
        let theirs = ruckig(&symmetric, Synchronization::Phase);
        if ruckig_line_deviation(&theirs, &symmetric) > 1e-6 {
            ruckig_off_line_symmetric += 1;
        }
    }
    println!(
        "{n} rest-to-rest cases: worst line deviation {worst_line:e}; Ruckig's phase \
         synchronisation leaves the line in {ruckig_off_line} (with symmetric limits in \
         {ruckig_off_line_symmetric}), is longer than ours in {ruckig_longer}"
    );
    assert_eq!(ruckig_longer, 0);
}

/// Sampled mode: every axis ends on the same sample; the common duration is the first
/// whole number of samples at or above the continuous one that no axis blocks. Counts the
/// extra samples over ⌈T/h⌉.
#[test]
fn sampled_time_sync_on_one_grid() {
    let mut rng = Rng(0x5A3F_0000_0007);
    let n = 2000;
    let mut extra = [0usize; 3];
    for i in 0..n {
        let cases = [case(&mut rng), case(&mut rng), case(&mut rng)];
        let continuous = cases.each_ref().map(|c| input(c, Mode::Continuous));
        let t = plan_multi(&continuous, Sync::Time).unwrap().duration();
        let h = t / rng.uniform(10.0, 300.0);
        let axes = cases
            .each_ref()
            .map(|c| input(c, Mode::Sampled { sample_time: h }));
        let multi = plan_multi(&axes, Sync::Time).unwrap_or_else(|e| panic!("case {i}: {e}"));
        let samples = multi.duration() / h;
        assert!((samples - samples.round()).abs() < 1e-9, "{samples}");
        assert!((multi.continuous_duration() - t).abs() <= 1e-12 * t);
        let over = samples.round() as usize - (t / h).ceil() as usize;
        extra[over.min(2)] += 1;
        for (traj, c) in multi.axes().zip(&cases) {
            assert!(traj.final_error().unwrap() <= 1e-9);
            let grid = traj.samples(h).unwrap();
            assert_eq!(grid.len() as f64 - 1.0, samples.round());
            let l = c.axis.limits();
            let allowed = brake_excursion(c, 0.0) / l.speed_max.min(-l.speed_min);
            assert!(traj.limit_violation().unwrap() <= allowed + 1e-9);
        }
    }
    println!("{n} sampled cases: extra samples over ceil(T/h) = 0, 1, more: {extra:?}");
}
