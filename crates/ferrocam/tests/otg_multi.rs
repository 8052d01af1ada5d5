//! Multi-axis synchronisation against the `rsruckig` oracle (kinematic axes J = G = 1) on
//! seeded random 3-DoF cases with random start states and target speeds.

use ferrocam::load::ConstantLoad;
use ferrocam::otg::{Bounds, Input, Limits, Mode, Sync, plan_multi};

#[path = "common/otg_cases.rs"]
mod otg_cases;
use otg_cases::{Case, Rng, case};
use rsruckig::prelude::*;

/// One axis of a case as a front-door input.
fn input(c: &Case) -> Input<ConstantLoad> {
    let l = c.axis.limits();
    Input {
        load: ConstantLoad::new(1.0).unwrap(),
        inertia: 0.0,
        gear: 1.0,
        start: c.start,
        target: c.target,
        limits: Limits {
            torque_rate: Some(Bounds {
                min: l.torque_rate_min,
                max: l.torque_rate_max,
            }),
            torque: Bounds {
                min: l.torque_min,
                max: l.torque_max,
            },
            speed: Bounds {
                min: l.speed_min,
                max: l.speed_max,
            },
        },
        mode: Mode::Continuous,
    }
}

/// Ruckig's input for three cases as one 3-DoF move.
fn ruckig_input(cases: &[Case; 3], sync: Synchronization) -> InputParameter<3> {
    let mut input = InputParameter::new(None);
    input.synchronization = sync;
    let mut vmin = [0.0; 3];
    let mut amin = [0.0; 3];
    for (i, c) in cases.iter().enumerate() {
        let l = c.axis.limits();
        input.current_position[i] = c.start.position;
        input.current_velocity[i] = c.start.speed;
        input.current_acceleration[i] = c.start.torque;
        input.target_position[i] = c.target.position;
        input.target_velocity[i] = c.target.speed;
        input.target_acceleration[i] = 0.0;
        input.max_velocity[i] = l.speed_max;
        input.max_acceleration[i] = l.torque_max;
        input.max_jerk[i] = l.torque_rate_max;
        vmin[i] = l.speed_min;
        amin[i] = l.torque_min;
    }
    input.min_velocity = Some(daov_stack![vmin[0], vmin[1], vmin[2]]);
    input.min_acceleration = Some(daov_stack![amin[0], amin[1], amin[2]]);
    input
}

fn ruckig(cases: &[Case; 3], sync: Synchronization) -> Trajectory<3> {
    let mut otg = Ruckig::<3, ThrowErrorHandler>::new(None, 1e-3);
    let mut traj = Trajectory::new(None);
    otg.calculate(&ruckig_input(cases, sync), &mut traj)
        .expect("ruckig rejects the case");
    traj
}

#[test]
fn time_sync_durations_equal_ruckig() {
    let mut rng = Rng(0x3D0F_5EED_0001);
    let n = 2000;
    let (mut worst, mut differ) = (0.0_f64, 0);
    for i in 0..n {
        let cases = [case(&mut rng), case(&mut rng), case(&mut rng)];
        let axes = cases.each_ref().map(input);
        let multi = plan_multi(&axes, Sync::Time).unwrap_or_else(|e| panic!("case {i}: {e}"));
        let want = ruckig(&cases, Synchronization::Time).get_duration();
        let rel = (multi.duration() - want).abs() / want.max(1e-3);
        worst = worst.max(rel);
        if rel > 1e-9 {
            differ += 1;
            println!("case {i}: ours {} ruckig {want} own {:?}", multi.duration(), multi.axis_durations());
        }
        assert!(multi.final_error().unwrap() <= 1e-9, "case {i}");
        for (a, (traj, c)) in multi.axes().zip(&cases).enumerate() {
            let v = traj.limit_violation().unwrap();
            let allowed = otg_cases::brake_excursion(c, 0.0);
            if v > 1e-9 && allowed == 0.0 {
                for t in 0..=20 { let s = traj.at(multi.duration() * t as f64 / 20.0).unwrap(); println!("{s:?}"); }
                for p in traj.phases() { println!("{p:?}"); }
                panic!("case {i} axis {a}: violation {v}, {:?} {:?} {:?}", c.axis.limits(), c.start, c.target);
            }
        }
    }
    println!("{n} cases, {differ} differ, worst {worst:e}");
    assert_eq!(differ, 0);
}
