//! Three pendulum arms of different loads on a straight line in joint space, the
//! position-dependent phase-synchronisation case of tests/otg_multi_line.rs and
//! benches/multi.rs.
#![allow(dead_code)]

use ferrocam::load::Load;
use ferrocam::otg::{AxisState, Input, Limits, Mode, OtgTarget};

/// A pendulum arm: J(q) = base + swing·cos q kg·m², T_l(q) = weight·sin q N·m.
#[derive(Debug, Clone, Copy)]
pub struct Arm {
    pub base: f64,
    pub swing: f64,
    pub weight: f64,
}

impl Load for Arm {
    fn inertia(&self, q: f64) -> (f64, f64) {
        (self.base + self.swing * q.cos(), -self.swing * q.sin())
    }
    fn torque(&self, q: f64) -> f64 {
        self.weight * q.sin()
    }
}

/// (arm, gear, from [rad], to [rad], |τ| ≤ [N·m], |ω| ≤ [rad/s]) of the three axes.
pub const AXES: [(Arm, f64, f64, f64, f64, f64); 3] = [
    (
        Arm {
            base: 0.02,
            swing: 0.01,
            weight: 1.5,
        },
        1.0,
        0.0,
        2.0,
        10.0,
        20.0,
    ),
    (
        Arm {
            base: 0.05,
            swing: 0.02,
            weight: 3.0,
        },
        2.0,
        0.5,
        -0.5,
        6.0,
        10.0,
    ),
    (
        Arm {
            base: 0.01,
            swing: 0.005,
            weight: 0.5,
        },
        1.0,
        -1.0,
        0.5,
        4.0,
        15.0,
    ),
];

/// The three axes from rest to rest, with the torque-rate limit `rate` [N·m/s] if given.
pub fn axes(rate: Option<f64>) -> [Input<Arm>; 3] {
    AXES.map(|(arm, gear, from, to, torque, speed)| Input {
        load: arm,
        inertia: 0.0,
        gear,
        start: AxisState {
            position: from,
            speed: 0.0,
            torque: arm.torque(from) / gear,
        },
        target: OtgTarget {
            position: to,
            speed: 0.0,
        },
        limits: Limits::symmetric(rate, torque, speed),
        mode: Mode::Continuous,
    })
}
