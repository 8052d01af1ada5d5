//! Phase synchronisation of axes with position-dependent dynamics: three pendulum arms of
//! different loads on a straight line in joint space, planned by `plan_multi` through the
//! path-constrained core, against an independent fine-grid phase-plane integration of the
//! line (tests/common/path_reference.rs), replayed on the true model with a torque-rate
//! limit, and against planning every axis with its worst-case inertia.

use core::convert::Infallible;

use ferrocam::load::Load;
use ferrocam::otg::path::{PathFn, PathLimit, PathRow, plan_path};
use ferrocam::otg::{Bounds, Control, Input, Limits, Mode, MultiError, Planner, Sync, plan_multi};

#[path = "common/path_reference.rs"]
mod path_reference;

#[path = "common/arms.rs"]
mod arms;
use arms::{AXES, Arm, axes};

/// The line's constraints straight from the arms' formulas (not through the library's
/// adapter).
fn rows(s: f64) -> [PathRow; 3] {
    AXES.map(|(arm, gear, from, to, _, _)| {
        let delta = to - from;
        let q = from + s * delta;
        PathRow {
            a: (arm.base + arm.swing * q.cos()) * delta / gear,
            b: -0.5 * arm.swing * q.sin() * delta * delta / gear,
            c: arm.weight * q.sin() / gear,
            d: delta,
        }
    })
}

fn limits() -> [PathLimit; 3] {
    AXES.map(|(_, _, _, _, torque, speed)| PathLimit {
        torque: Bounds::symmetric(torque),
        speed: Bounds::symmetric(speed),
        torque_rate: None,
    })
}

#[test]
fn phase_without_a_rate_limit_is_the_fine_grid_phase_plane_of_the_line() {
    let inputs = axes(None);
    let multi = plan_multi(&inputs, Sync::Phase).unwrap();
    let (reference, spread) = path_reference::extrapolated(&rows, &limits(), 1.0, 20_000);
    let d = multi.duration();
    let rel = (d - reference).abs() / reference;
    let deviation = multi.max_line_deviation().unwrap();
    let violation = multi.limit_violation().unwrap();
    let end = multi.final_error().unwrap();
    let own_durations = multi.axis_durations().unwrap();
    println!(
        "3 arms on the line: {d} s, fine grid {reference} s (±{spread:e}), relative {rel:e}; \
         own durations {:?} s; line deviation {deviation:e}, limit violation {violation:e}, \
         end error {end:e}",
        &own_durations[..]
    );
    assert!(rel < 1e-6, "{rel:e}");
    assert!(deviation <= 1e-12, "{deviation:e}");
    assert!(violation < 1e-9, "{violation:e}");
    assert!(end < 1e-9, "{end:e}");
    for (traj, own) in multi.axes().zip(own_durations.iter()) {
        assert_eq!(traj.planner(), Planner::JointLine);
        assert_eq!(traj.duration(), d);
        assert!(*own <= d * (1.0 + 1e-9));
        // Some axis's limit governs every stretch but the rests at the ends.
        let governed = traj
            .phases()
            .filter(|p| matches!(p.control, Control::Line(Some(_))))
            .count();
        assert!(governed >= 2);
    }
    // The line is as slow as its slowest axis alone, or slower.
    let slowest = own_durations.iter().fold(0.0_f64, |m, &t| m.max(t));
    assert!(d >= slowest);
}

#[test]
fn phase_beats_every_axis_at_its_worst_case_inertia() {
    let inputs = axes(None);
    let d = plan_multi(&inputs, Sync::Phase).unwrap().duration();
    // Each axis with its largest inertia on its move, J_max, and its largest holding
    // torque taken off its torque limits (what a planner of constant limits must assume),
    // on the same line.
    let worst: [(f64, f64); 3] = AXES.map(|(arm, gear, from, to, torque, _)| {
        let (mut j, mut hold) = (0.0_f64, 0.0_f64);
        for i in 0..=1024 {
            let q = from + (to - from) * f64::from(i) / 1024.0;
            j = j.max(arm.inertia(q).0);
            hold = hold.max(arm.torque(q).abs() / gear);
        }
        (j, torque - hold)
    });
    let path = PathFn {
        length: 1.0,
        limits: core::array::from_fn::<_, 3, _>(|i| PathLimit {
            torque: Bounds::symmetric(worst[i].1),
            ..limits()[i]
        }),
        rows: |_s: f64| {
            Ok::<_, Infallible>(core::array::from_fn::<_, 3, _>(|i| {
                let (_, gear, from, to, _, _) = AXES[i];
                PathRow {
                    a: worst[i].0 * (to - from) / gear,
                    b: 0.0,
                    c: 0.0,
                    d: to - from,
                }
            }))
        },
    };
    let w = plan_path(&path).unwrap().duration();
    println!(
        "worst-case inertia on the line {w} s, position-dependent {d} s: {:.1} % faster",
        100.0 * (w - d) / w
    );
    assert!(w > d);
}

/// The torque-rate-limited line replayed: every axis's planned torque drives its true
/// model (classical RK4, written here), whose speeds, the torques and their rates stay
/// within the limits to 1e-9, and which ends on the target.
#[test]
fn phase_with_a_rate_limit_replays_within_the_limits() {
    let rate = 200.0;
    let inputs = axes(Some(rate));
    let multi = plan_multi(&inputs, Sync::Phase).unwrap();
    let unlimited = axes(None);
    let free = plan_multi(&unlimited, Sync::Phase).unwrap().duration();
    let d = multi.duration();
    assert!(d > free);
    let n = 40_000;
    let h = d / f64::from(n);
    let mut worst = [0.0_f64; 3];
    let (mut drift, mut peak_rate) = (0.0_f64, 0.0_f64);
    for (traj, input) in multi.axes().zip(&inputs) {
        let (arm, gear) = (input.load, input.gear);
        let l = &input.limits;
        let torque = |t: f64| traj.at(t).unwrap().torque;
        let f = |t: f64, y: [f64; 2]| {
            let (j, dj) = arm.inertia(y[0]);
            [
                y[1],
                (gear * torque(t) - arm.torque(y[0]) - 0.5 * dj * y[1] * y[1]) / j,
            ]
        };
        let mut y = [input.start.position, 0.0];
        let mut previous = torque(0.0);
        for k in 0..n {
            let t = f64::from(k) * h;
            let add = |y: [f64; 2], k: [f64; 2], c: f64| [y[0] + c * k[0], y[1] + c * k[1]];
            let k1 = f(t, y);
            let k2 = f(t + h / 2.0, add(y, k1, h / 2.0));
            let k3 = f(t + h / 2.0, add(y, k2, h / 2.0));
            let k4 = f(t + h, add(y, k3, h));
            y = core::array::from_fn(|i| {
                y[i] + h / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
            });
            let tau = torque(t + h);
            let planned = traj.at(t + h).unwrap();
            drift = drift.max((y[0] - planned.position).abs());
            worst[0] = worst[0].max(l.speed.violation(y[1]));
            worst[1] = worst[1].max(l.torque.violation(tau));
            // The mean rate over the step is a rate of the torque within it.
            worst[2] = worst[2].max(Bounds::symmetric(rate).violation((tau - previous) / h));
            peak_rate = peak_rate.max(((tau - previous) / h).abs());
            previous = tau;
        }
        let e = (y[0] - input.target.position).abs().max(y[1].abs());
        drift = drift.max(e);
    }
    println!(
        "rate-limited line {d} s (without the rate limit {free} s); replay violations \
         speed {:e}, torque {:e}, torque rate {:e} (its peak {peak_rate} N·m/s of {rate}); \
         replay off the plan by {drift:e} rad",
        worst[0], worst[1], worst[2]
    );
    assert!(worst.iter().all(|&w| w <= 1e-9), "{worst:?}");
    assert!(drift < 1e-6, "{drift:e}");
    assert!(multi.max_line_deviation().unwrap() <= 1e-12);
}

/// The error of a phase plan that must fail.
fn failure(inputs: &[Input<Arm>]) -> MultiError {
    let Err(err) = plan_multi(inputs, Sync::Phase) else {
        panic!("planned");
    };
    err
}

#[test]
fn bad_lines_are_typed_and_name_the_axis() {
    // A start that moves: the path-constrained line is planned from rest only.
    let mut moving = axes(None);
    moving[2].start.speed = 0.1;
    let err = failure(&moving);
    assert!(matches!(err, MultiError::Axis { axis: 2, .. }), "{err}");
    assert!(err.to_string().starts_with("axis 2: "), "{err}");
    // An axis too weak to hold its load somewhere on the line.
    // (Axis 0 needs 1.5 N·m at π/2, 1.36 N·m at its target.)
    let mut weak = axes(None);
    weak[0].limits = Limits::symmetric(None, 1.4, 20.0);
    let err = failure(&weak);
    assert!(matches!(err, MultiError::Axis { axis: 0, .. }), "{err}");
    assert!(err.to_string().contains("holding torque"), "{err}");
    // An arm whose inertia turns negative before its target (J = 0.02 + 0.06 cos q < 0
    // beyond q = 1.91 rad; it moves from 0 to 2 rad): refused, naming the axis.
    let mut unphysical = axes(None);
    unphysical[0].load.swing = 0.06;
    let err = failure(&unphysical);
    assert!(matches!(err, MultiError::Axis { axis: 0, .. }), "{err}");
    assert!(err.to_string().contains("inertia"), "{err}");
    // A torque-rate limit on some axes only; the sampled grid.
    let mut mixed = axes(None);
    mixed[0].limits.torque_rate = Some(Bounds::symmetric(100.0));
    assert!(matches!(failure(&mixed), MultiError::Unsupported { .. }));
    let mut sampled = axes(None);
    for a in &mut sampled {
        a.mode = Mode::Sampled { sample_time: 1e-3 };
    }
    assert!(matches!(failure(&sampled), MultiError::Unsupported { .. }));
    // A zero-length axis stays where it is.
    let mut still = axes(None);
    still[1].target.position = still[1].start.position;
    let multi = plan_multi(&still, Sync::Phase).unwrap();
    let a = multi.axis(1).unwrap();
    for k in 0..=10 {
        let s = a.at(multi.duration() * f64::from(k) / 10.0).unwrap();
        assert_eq!(s.position, still[1].start.position);
        assert_eq!(s.speed, 0.0);
    }
}
