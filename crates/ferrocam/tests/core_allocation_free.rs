//! The real-time profile evaluation and the optimizer allocate nothing: a counting global
//! allocator sees no allocation on the test's thread while they run (the harness's other
//! threads may allocate meanwhile; they are not counted).

#[path = "common/counting_alloc.rs"]
mod counting_alloc;

use counting_alloc::allocations_during;
use ferrocam::optimize::{OptimizeOptions, optimize};
use ferrocam::profile::{Chebyshev, ClassicLaw, ClassicShape, Direction, PtpCycle};
use ferrocam::reference;
use ferrocam::torque::{LoadTorque, TorqueProblem};

#[test]
fn profiles_torque_and_optimizer_do_not_allocate() {
    let (count, ()) = allocations_during(|| {
        let cycle = reference::cycle();
        let fwd = Chebyshev::new(Direction::Forward, &[-0.00136028, 0.01042414]).unwrap();
        let ptp = PtpCycle::new(fwd, fwd.reversed(), cycle).unwrap();
        let classic = PtpCycle::new(
            ClassicLaw::new(ClassicShape::ModifiedSine, Direction::Forward),
            ClassicLaw::new(ClassicShape::ModifiedSine, Direction::Backward),
            cycle,
        )
        .unwrap();
        let mut sum = 0.0;
        for i in 0..1200 {
            let t = i as f64 * 0.25e-3;
            sum += ptp.at(t).kinematics.position + classic.at(t).kinematics.acceleration;
        }
        let problem = TorqueProblem::for_cycle(
            &reference::load(),
            reference::axis().rotor_inertia,
            &cycle,
            Direction::Forward,
            LoadTorque::Neglect,
        )
        .unwrap();
        let best = optimize(
            &problem,
            Direction::Forward,
            15,
            &OptimizeOptions::default(),
        )
        .unwrap();
        assert!(best.converged && sum.is_finite());
    });
    assert_eq!(count, 0);
}

#[test]
fn delta_robot_per_sample_does_not_allocate() {
    use ferrocam::robot::delta::{DeltaRobot, PathPoint, PlateMotion};
    let robot = DeltaRobot::reference();
    let (count, sum) = allocations_during(|| {
        let mut sum = 0.0;
        for k in 0..1000 {
            let s = f64::from(k) * 1e-3;
            let position = [0.2 * s, -0.8, -0.1 * s];
            let motion = PlateMotion {
                position,
                velocity: [1.0, 0.5, -0.2],
                acceleration: [10.0, -3.0, 5.0],
            };
            let torque = robot.inverse_dynamics(&motion).unwrap().motor_torque;
            let theta = robot.inverse_kinematics(position).unwrap();
            let back = robot.forward_kinematics(theta).unwrap();
            let path = robot
                .path_coefficients(&PathPoint {
                    position,
                    dp_ds: [0.2, 0.0, -0.1],
                    d2p_ds2: [0.0; 3],
                })
                .unwrap();
            let jacobian = robot.jacobian(position).unwrap();
            sum += torque[0] + back[1] + path.a[2] + jacobian.joint_speeds([1.0, 0.0, 0.0])[1];
        }
        sum
    });
    assert_eq!(count, 0);
    assert!(sum.is_finite());
}
