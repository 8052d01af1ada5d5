//! The path-constrained time-optimal core against closed forms, the one-axis phase-plane
//! planner and an independent fine-grid phase plane (tests/common/path_reference.rs).

use core::convert::Infallible;

use ferrocam::load::Load;
use ferrocam::otg::path::{PathFn, PathLimit, PathRow, plan_path};
use ferrocam::otg::{Bounds, rest_to_rest_duration};

#[path = "common/path_reference.rs"]
mod path_reference;
#[path = "common/true_model.rs"]
mod true_model;
use true_model::{LIMITS, Pendulum};

fn limit(torque: f64, speed: f64) -> PathLimit {
    PathLimit {
        torque: Bounds::symmetric(torque),
        speed: Bounds::symmetric(speed),
        torque_rate: None,
    }
}

#[test]
fn constant_inertia_is_bang_bang_or_trapezoid() {
    for (speed, expected) in [(10.0, 2f64.sqrt()), (1.0, 1.5)] {
        let path = PathFn {
            length: 1.0,
            limits: [limit(4.0, speed)],
            rows: |_s: f64| {
                Ok::<_, Infallible>([PathRow {
                    a: 2.0,
                    b: 0.0,
                    c: 0.0,
                    d: 1.0,
                }])
            },
        };
        let t = plan_path(&path).unwrap();
        println!(
            "{speed}: {} ({} nodes, {} evaluations)",
            t.duration(),
            t.node_count(),
            t.evaluations()
        );
        assert!((t.duration() - expected).abs() < 1e-9, "{}", t.duration());
        for k in 0..=20 {
            let time = t.duration() * k as f64 / 20.0;
            let p = t.at(time);
            // Closed form of the trapezoid (or triangle).
            let (acc, v) = (2.0, speed.min(2f64.sqrt()));
            let ramp = v / acc;
            let s = if time < ramp {
                0.5 * acc * time * time
            } else if time < expected - ramp {
                0.5 * acc * ramp * ramp + v * (time - ramp)
            } else {
                let left = expected - time;
                1.0 - 0.5 * acc * left * left
            };
            assert!((p.s - s).abs() < 1e-9, "{time}: {} vs {s}", p.s);
        }
    }
}

/// The pendulum of the one-axis tests as a path with one constraint: a = J/G,
/// b = J'/(2G), c = T_l/G, d = 1.
fn pendulum_rows(s: f64) -> [PathRow; 1] {
    let (j, dj) = Pendulum.inertia(s);
    [PathRow {
        a: j,
        b: 0.5 * dj,
        c: Pendulum.torque(s),
        d: 1.0,
    }]
}

#[test]
fn one_axis_matches_the_phase_plane_planner_and_the_fine_grid() {
    let limits = [limit(LIMITS.torque_max, LIMITS.speed_max)];
    for length in [1.0, 2.5, 6.0] {
        let path = PathFn {
            length,
            limits,
            rows: |s: f64| Ok::<_, Infallible>(pendulum_rows(s)),
        };
        let t = plan_path(&path).unwrap();
        let one_axis = rest_to_rest_duration(&Pendulum, &LIMITS, 0.0, length).unwrap();
        let (reference, spread) =
            path_reference::extrapolated(&pendulum_rows, &limits, length, 20_000);
        println!(
            "{length}: {} s, one-axis {one_axis} s, fine grid {reference} s (±{spread:e}); {} nodes, {} evaluations",
            t.duration(),
            t.node_count(),
            t.evaluations()
        );
        let (e1, e2) = (
            (t.duration() - one_axis).abs() / one_axis,
            (t.duration() - reference).abs() / reference,
        );
        println!("  relative to the one-axis planner {e1:e}, to the fine grid {e2:e}");
        assert!(e1 < 1e-6 && e2 < 1e-6);
    }
}

/// Two pendulum axes on a line in joint space: axis 1 from 0 to 2 rad (G = 1), axis 2
/// from 0.5 to −0.5 rad (G = 2, |τ| ≤ 6 N·m).
fn two_axes() -> [ferrocam::otg::Input<Pendulum>; 2] {
    use ferrocam::otg::{AxisState, Input, Limits, Mode, OtgTarget};
    let axis = |from: f64, to: f64, gear: f64, torque: f64| Input {
        load: Pendulum,
        inertia: 0.0,
        gear,
        start: AxisState {
            position: from,
            speed: 0.0,
            torque: Pendulum.torque(from) / gear,
        },
        target: OtgTarget {
            position: to,
            speed: 0.0,
        },
        limits: Limits::symmetric(None, torque, 20.0),
        mode: Mode::Continuous,
    };
    [axis(0.0, 2.0, 1.0, 10.0), axis(0.5, -0.5, 2.0, 6.0)]
}

#[test]
fn joint_line_matches_the_fine_grid_and_beats_the_worst_case_inertia() {
    use ferrocam::otg::path::joint_line;
    let inputs = two_axes();
    let line = joint_line(&inputs).unwrap();
    let planned = plan_path(&line).unwrap();
    // The reference's rows straight from the pendulum, not through the adapter.
    let rows = |s: f64| -> [PathRow; 2] {
        core::array::from_fn(|i| {
            let input = &inputs[i];
            let delta = input.target.position - input.start.position;
            let q = input.start.position + s * delta;
            let (j, dj) = (0.01 * (2.0 + q.cos()), -0.01 * q.sin());
            PathRow {
                a: j * delta / input.gear,
                b: 0.5 * dj * delta * delta / input.gear,
                c: 1.5 * q.sin() / input.gear,
                d: delta,
            }
        })
    };
    let limits = [limit(10.0, 20.0), limit(6.0, 20.0)];
    let (reference, spread) = path_reference::extrapolated(&rows, &limits, 1.0, 20_000);
    let d = planned.duration();
    let rel = (d - reference).abs() / reference;
    println!("joint line {d} s, fine grid {reference} s (±{spread:e}), relative {rel:e}");
    assert!(rel < 1e-6);
    // Each axis with its worst-case inertia J_max = 0.03 kg·m² and its largest holding
    // torque taken off its limits (what a planner with constant limits must assume).
    let worst = PathFn {
        length: 1.0,
        limits: [
            limit(10.0 - 1.5, 20.0),
            limit(6.0 - 0.75 * 0.5f64.sin(), 20.0),
        ],
        rows: |_s: f64| {
            Ok::<_, Infallible>(core::array::from_fn::<_, 2, _>(|i| {
                let input = &inputs[i];
                let delta = input.target.position - input.start.position;
                PathRow {
                    a: 0.03 * delta / input.gear,
                    b: 0.0,
                    c: 0.0,
                    d: delta,
                }
            }))
        },
    };
    let w = plan_path(&worst).unwrap().duration();
    println!(
        "worst-case inertia {w} s: the varying dynamics are {:.1} % faster",
        100.0 * (w - d) / w
    );
    assert!(w > d);
}
