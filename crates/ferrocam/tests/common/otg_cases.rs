//! Seeded random time-optimal cases (kinematic axis J = G = 1) and the rsruckig oracle,
//! shared by the oracle tests and the benchmarks.
#![allow(dead_code)]

use ferrocam::otg::{AxisState, OtgAxis, OtgLimits, OtgTarget};
use rsruckig::prelude::*;

/// xorshift64*: reproducible cases without an extra dependency.
pub struct Rng(pub u64);
impl Rng {
    pub fn next(&mut self) -> f64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        (x.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// One random kinematic case: asymmetric speed and acceleration limits, symmetric jerk
/// (Ruckig has one jerk limit), any start within the limits, target speed within them.
pub struct Case {
    pub axis: OtgAxis,
    pub start: AxisState,
    pub target: OtgTarget,
}

pub fn case(rng: &mut Rng) -> Case {
    let j = rng.uniform(1.0, 10.0);
    let limits = OtgLimits {
        torque_rate_min: -j,
        torque_rate_max: j,
        torque_min: -rng.uniform(0.5, 5.0),
        torque_max: rng.uniform(0.5, 5.0),
        speed_min: -rng.uniform(0.5, 5.0),
        speed_max: rng.uniform(0.5, 5.0),
    };
    let axis = OtgAxis::new(1.0, 1.0, 0.0, limits, 1e-3).unwrap();
    let start = AxisState {
        position: rng.uniform(-3.0, 3.0),
        speed: rng.uniform(limits.speed_min, limits.speed_max),
        torque: rng.uniform(limits.torque_min, limits.torque_max),
    };
    let target = OtgTarget {
        position: rng.uniform(-3.0, 3.0),
        speed: if rng.next() < 0.3 {
            0.0
        } else {
            rng.uniform(limits.speed_min, limits.speed_max)
        },
    };
    Case {
        axis,
        start,
        target,
    }
}

/// Ruckig's input for case `c`.
pub fn ruckig_input(c: &Case) -> InputParameter<1> {
    let l = c.axis.limits();
    let mut input = InputParameter::new(None);
    input.current_position[0] = c.start.position;
    input.current_velocity[0] = c.start.speed;
    // Ruckig's acceleration is G τ / J = τ here.
    input.current_acceleration[0] = c.start.torque;
    input.target_position[0] = c.target.position;
    input.target_velocity[0] = c.target.speed;
    input.target_acceleration[0] = 0.0;
    input.max_velocity[0] = l.speed_max;
    input.min_velocity = Some(daov_stack![l.speed_min]);
    input.max_acceleration[0] = l.torque_max;
    input.min_acceleration = Some(daov_stack![l.torque_min]);
    input.max_jerk[0] = l.torque_rate_max;
    input
}

/// Ruckig's time-optimal duration for case `c`.
pub fn ruckig_duration(c: &Case) -> f64 {
    let mut otg = Ruckig::<1, ThrowErrorHandler>::new(None, c.axis.sample_time());
    let input = ruckig_input(c);
    let mut traj = Trajectory::new(None);
    let result = otg
        .calculate(&input, &mut traj)
        .expect("ruckig rejects the case");
    assert_eq!(result, RuckigResult::Working);
    traj.get_duration()
}
