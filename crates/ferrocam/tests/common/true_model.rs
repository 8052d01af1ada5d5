//! The varying-dynamics test axis — the pendulum J(q) = 0.01·(2 + cos q) kg·m²,
//! T_l(q) = 1.5 sin q N·m with |τ| ≤ 10 N·m, |ω| ≤ 20 rad/s, G = 1 (and |u| ≤ 1000 N·m/s
//! where jerk-limited) — and the independent integrator the tests replay plans with: a
//! classical fixed-step RK4 of the true model J(θ) θ̈ + ½ J'(θ) θ̇² + T_l(θ) = G τ
//! written apart from the library's adaptive Dormand–Prince; and the front door
//! [`plan`] for the tests of planner results.
#![allow(dead_code)]

use ferrocam::load::Load;
use ferrocam::otg::{
    AxisState, Bounds, Input, Limits, Mode, OtgError, OtgTarget, VaryingJerkLimits, VaryingLimits,
    plan,
};

#[derive(Debug)]
pub struct Pendulum;
impl Load for Pendulum {
    fn inertia(&self, q: f64) -> (f64, f64) {
        (0.01 * (2.0 + q.cos()), -0.01 * q.sin())
    }
    fn torque(&self, q: f64) -> f64 {
        1.5 * q.sin()
    }
}

/// The pendulum's torque and speed limits.
pub const LIMITS: VaryingLimits = VaryingLimits::symmetric(0.0, 1.0, -10.0, 10.0, 20.0);

/// The same with the torque-rate limit ±1000 N·m/s.
pub const JERK: VaryingJerkLimits = VaryingJerkLimits {
    base: LIMITS,
    torque_rate_min: -1000.0,
    torque_rate_max: 1000.0,
};

/// [`LIMITS`] with the speed limited to ±`speed` [rad/s] and the torque rate to ±`rate`
/// [N·m/s].
pub fn symmetric_jerk_limits(speed: f64, rate: f64) -> VaryingJerkLimits {
    VaryingJerkLimits {
        base: VaryingLimits {
            speed_min: -speed,
            speed_max: speed,
            ..LIMITS
        },
        torque_rate_min: -rate,
        torque_rate_max: rate,
    }
}

/// One classical RK4 step of `h` [s] of the true model of `load` on the axis `limits`
/// (gear and constant inertia) from `y` = [θ, ω] at time `t0` [s], with the motor torque
/// `torque(t, θ)` [N·m] (called at the four stages in order).
pub fn rk4_step(
    load: &impl Load,
    limits: &VaryingLimits,
    y: [f64; 2],
    t0: f64,
    h: f64,
    torque: &mut impl FnMut(f64, f64) -> f64,
) -> [f64; 2] {
    let mut f = |t: f64, y: [f64; 2]| {
        let (jl, djl) = load.inertia(y[0]);
        let tau = torque(t, y[0]);
        let acc = (limits.gear * tau - load.torque(y[0]) - 0.5 * djl * y[1] * y[1])
            / (limits.constant_inertia + jl);
        [y[1], acc]
    };
    let add = |y: [f64; 2], k: [f64; 2], c: f64| [y[0] + c * k[0], y[1] + c * k[1]];
    let k1 = f(t0, y);
    let k2 = f(t0 + h / 2.0, add(y, k1, h / 2.0));
    let k3 = f(t0 + h / 2.0, add(y, k2, h / 2.0));
    let k4 = f(t0 + h, add(y, k3, h));
    core::array::from_fn(|d| y[d] + h / 6.0 * (k1[d] + 2.0 * k2[d] + 2.0 * k3[d] + k4[d]))
}

/// The duration [s] of the rest-to-rest move `from` → `to` [rad] of `load` with `limits` and
/// the torque-rate bounds `torque_rate` (min, max) [N·m/s] if any, planned through the front
/// door [`plan`] in `mode`.
pub fn planned_duration<L: Load>(
    load: &L,
    limits: &VaryingLimits,
    torque_rate: Option<(f64, f64)>,
    (from, to): (f64, f64),
    mode: Mode,
) -> Result<f64, OtgError> {
    let input = Input {
        load,
        inertia: limits.constant_inertia,
        gear: limits.gear,
        start: AxisState {
            position: from,
            speed: 0.0,
            torque: load.torque(from) / limits.gear,
        },
        target: OtgTarget {
            position: to,
            speed: 0.0,
        },
        limits: Limits {
            torque_rate: torque_rate.map(|(min, max)| Bounds { min, max }),
            torque: Bounds {
                min: limits.torque_min,
                max: limits.torque_max,
            },
            speed: Bounds {
                min: limits.speed_min,
                max: limits.speed_max,
            },
        },
        mode,
    };
    Ok(plan(&input)?.duration())
}
