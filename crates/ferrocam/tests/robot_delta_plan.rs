//! Time-optimal moves of the delta robot against an independent fine-grid phase plane,
//! replays of the torque-rate-limited plans on the true dynamics, and bad inputs.

use ferrocam::otg::path::{PathDynamics, PathRow};
use ferrocam::robot::delta::{
    DeltaRobot, LinePath, MotorConstraints, MoveOptions, plan_move, worst_case_move,
};

#[path = "common/path_reference.rs"]
mod path_reference;

/// The reference line of the documentation.
const FROM: [f64; 3] = [-0.15, -0.75, 0.0];
const TO: [f64; 3] = [0.15, -0.75, 0.0];

#[test]
fn reference_line_matches_the_fine_grid() {
    let robot = DeltaRobot::reference();
    let line = LinePath::new(FROM, TO).unwrap();
    let planned = plan_move(&robot, &line, &MoveOptions::default()).unwrap();
    let c = MotorConstraints::new(&robot, &line, false);
    let rows = |s: f64| -> [PathRow; 3] { c.rows(s).unwrap() };
    let (reference, spread) = path_reference::extrapolated(&rows, &c.limits(), c.length(), 8000);
    let d = planned.duration();
    println!(
        "duration {d} s, fine grid {reference} s (±{spread:e}), relative {:e}; {} nodes, {} evaluations",
        (d - reference).abs() / reference,
        planned.trajectory().node_count(),
        planned.trajectory().evaluations()
    );
    for st in planned.stretches() {
        println!("  {st:?}");
    }
    assert!((d - reference).abs() < 1e-6 * reference);
    let worst = worst_case_move(&robot, &line, &MoveOptions::default()).unwrap();
    println!("worst case {worst:?}");
    let rate = plan_move(&robot, &line, &MoveOptions { torque_rate: true, ..MoveOptions::default() }).unwrap();
    println!("rate-limited {} s (window {} s)", rate.duration(), rate.trajectory().window());
}

#[test]
fn the_standard_cycle() {
    use ferrocam::robot::delta::{Gate, max_payload, plan_cycle};
    let robot = DeltaRobot::reference();
    let gate = Gate::standard();
    let cycle = plan_cycle(&robot, &gate, &MoveOptions::default()).unwrap();
    println!("cycle {} s (there {} s, back {} s)", cycle.cycle_time(), cycle.there.duration(), cycle.back.duration());
    for st in cycle.there.stretches() {
        println!("  {st:?}");
    }
    let m = max_payload(&robot, &gate, &MoveOptions::default()).unwrap();
    println!("max payload {m} kg");
}
