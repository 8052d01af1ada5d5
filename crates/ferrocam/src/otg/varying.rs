//! Varying dynamics without a torque-rate limit (issue 7, first part): the axis
//! J(θ) θ̈ + ½ J'(θ) θ̇² + T_l(θ) = G τ (SPEC §5–§6) with τ_min ≤ τ ≤ τ_max and |ω| ≤ ω_max,
//! rest to rest. The forward path accelerates with τ_max from the start, the backward path
//! brakes with τ_min into the goal (thesis §2.6 with the jerk limit removed); where they meet
//! is the switch, and the speed limit adds a cruise between them.
//!
//! Both paths are integrated in the position with E = ω²/2, for which
//! dE/dθ = (G τ − T_l(θ) − J'(θ) E)/J(θ) is regular at rest, and the time
//! dt/dθ = 1/√(2E). With θ = θ_0 + σ² from the start (θ = θ_f − σ² from the goal) the time
//! integrand is regular too, so an adaptive Dormand–Prince 5(4) integration with relative
//! tolerance 1e-12 gives the duration to about 1e-10 (the test's fine-grid reference agrees
//! to 1e-7). Each path is integrated once and kept (fixed size); switching points are
//! located on them by regula falsi (Illinois) to about 1e-13 rad.

use super::axis::OtgError;
use crate::error::{InvalidValue, check_finite, check_positive};
use crate::load::Load;
use crate::math::sqrt;

/// Limits and constant part of a varying-dynamics axis without torque-rate limit.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VaryingLimits {
    /// Constant inertia at the motor added to the load's J_l(θ) [kg·m²] (rotor, ≥ 0).
    pub constant_inertia: f64,
    /// Gear factor G (> 0).
    pub gear: f64,
    /// Smallest motor torque [N·m].
    pub torque_min: f64,
    /// Largest motor torque [N·m].
    pub torque_max: f64,
    /// Speed limit |ω| [rad/s].
    pub speed_max: f64,
}

/// Dormand–Prince 5(4) coefficients.
const C: [f64; 7] = [0.0, 1.0 / 5.0, 3.0 / 10.0, 4.0 / 5.0, 8.0 / 9.0, 1.0, 1.0];
const A: [[f64; 6]; 7] = [
    [0.0; 6],
    [1.0 / 5.0, 0.0, 0.0, 0.0, 0.0, 0.0],
    [3.0 / 40.0, 9.0 / 40.0, 0.0, 0.0, 0.0, 0.0],
    [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0, 0.0, 0.0, 0.0],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
        0.0,
        0.0,
    ],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
        0.0,
    ],
    [
        35.0 / 384.0,
        0.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
];
const B5: [f64; 7] = [
    35.0 / 384.0,
    0.0,
    500.0 / 1113.0,
    125.0 / 192.0,
    -2187.0 / 6784.0,
    11.0 / 84.0,
    0.0,
];
const B4: [f64; 7] = [
    5179.0 / 57600.0,
    0.0,
    7571.0 / 16695.0,
    393.0 / 640.0,
    -92097.0 / 339200.0,
    187.0 / 2100.0,
    1.0 / 40.0,
];

/// Relative tolerance of the adaptive integration.
const RTOL: f64 = 1e-10;

/// One Dormand–Prince step of size `h` from (`s`, `y`): the fifth-order result and the
/// error estimate relative to the tolerance (≤ 1 accepts).
fn dp_step(f: &impl Fn(f64, [f64; 2]) -> [f64; 2], s: f64, y: [f64; 2], h: f64) -> ([f64; 2], f64) {
    let mut k = [[0.0; 2]; 7];
    for i in 0..7 {
        let mut yi = y;
        for (j, kj) in k.iter().enumerate().take(i) {
            for d in 0..2 {
                yi[d] += h * A[i][j] * kj[d];
            }
        }
        k[i] = f(s + C[i] * h, yi);
    }
    let mut y5 = y;
    let mut err = 0.0_f64;
    for d in 0..2 {
        let (mut d5, mut d4) = (0.0, 0.0);
        for i in 0..7 {
            d5 += B5[i] * k[i][d];
            d4 += B4[i] * k[i][d];
        }
        y5[d] += h * d5;
        let scale = RTOL * (y[d].abs().max(y5[d].abs()) + 1e-300) + 1e-300;
        err = err.max((h * (d5 - d4)).abs() / scale);
    }
    (y5, err)
}

/// Most accepted steps a path may take (fixed size, no allocation).
const NODES: usize = 1024;

/// A path integrated once from σ = 0 to its end: the accepted steps, so that any point is
/// one partial step from a node (as accurate as the accepted step itself).
struct Curve {
    sigma: [f64; NODES],
    y: [[f64; 2]; NODES],
    len: usize,
}

impl Curve {
    fn new(f: &impl Fn(f64, [f64; 2]) -> [f64; 2], end: f64) -> Result<Self, OtgError> {
        let mut c = Self {
            sigma: [0.0; NODES],
            y: [[0.0; 2]; NODES],
            len: 1,
        };
        let (mut s, mut y) = (0.0, [0.0, 0.0]);
        let mut h = end / 16.0;
        while s < end {
            h = h.min(end - s);
            let (y5, err) = dp_step(f, s, y, h);
            if err <= 1.0 {
                s += h;
                y = y5;
                if c.len == NODES {
                    return Err(OtgError::NoPlan);
                }
                c.sigma[c.len] = s;
                c.y[c.len] = y;
                c.len += 1;
            }
            h *= if err == 0.0 {
                5.0
            } else {
                (0.9 * crate::math::powf(err, -0.2)).clamp(0.2, 5.0)
            };
        }
        Ok(c)
    }

    fn at(&self, f: &impl Fn(f64, [f64; 2]) -> [f64; 2], sigma: f64) -> [f64; 2] {
        let i = self.sigma[..self.len]
            .partition_point(|&s| s <= sigma)
            .max(1)
            - 1;
        dp_step(f, self.sigma[i], self.y[i], sigma - self.sigma[i]).0
    }
}

/// One path of the phase plane: from rest at `origin` moving in `direction` (+1 away to
/// larger θ, −1 to smaller) under constant motor torque `torque`, parameterised by
/// σ = √|θ − origin|. State [E, t].
struct PhasePath<'a, L: Load> {
    load: &'a L,
    limits: &'a VaryingLimits,
    origin: f64,
    direction: f64,
    torque: f64,
    curve: Curve,
    /// The first position where the load cannot be held (θ, T_l/G, true) or the inertia is
    /// not positive (θ, J, false).
    fault: core::cell::Cell<Option<(f64, f64, bool)>>,
}

impl<'a, L: Load> PhasePath<'a, L> {
    /// Acceleration along the direction of travel at θ with E = ω²/2.
    fn slope(&self, theta: f64, energy: f64) -> f64 {
        let (jl, djl) = self.load.inertia(theta);
        let j = self.limits.constant_inertia + jl;
        let load_torque = self.load.torque(theta);
        // Checked wherever the integration looks: the load must be holdable at rest,
        // τ_min < T_l/G < τ_max, and the inertia positive.
        let hold = load_torque / self.limits.gear;
        let l = self.limits;
        if self.fault.get().is_none() {
            if !(l.torque_min < hold && hold < l.torque_max) {
                self.fault.set(Some((theta, hold, true)));
            } else if j.is_nan() || j <= 0.0 {
                self.fault.set(Some((theta, j, false)));
            }
        }
        // dE/dθ along +θ: (G τ − T_l − J' E)/J; along −θ the same with dθ negative.
        (l.gear * self.torque - load_torque - djl * energy) / j
    }

    fn rhs(&self, sigma: f64, y: [f64; 2]) -> [f64; 2] {
        let theta = self.origin + self.direction * sigma * sigma;
        let de_dtheta = self.slope(theta, y[0].max(0.0));
        let de_dsigma = 2.0 * sigma * self.direction * de_dtheta;
        // dt/dσ = 2σ/√(2E), regular: E ≈ |dE/dθ|₀ σ² near the origin.
        let dt = if y[0] > 0.0 && sigma > 0.0 {
            2.0 * sigma / sqrt(2.0 * y[0])
        } else {
            2.0 / sqrt(2.0 * (self.direction * de_dtheta).abs())
        };
        [de_dsigma, dt]
    }

    /// The path from `origin` over the whole move to `far`.
    fn new(
        load: &'a L,
        limits: &'a VaryingLimits,
        origin: f64,
        far: f64,
        torque: f64,
    ) -> Result<Self, OtgError> {
        let mut path = Self {
            load,
            limits,
            origin,
            direction: if far > origin { 1.0 } else { -1.0 },
            torque,
            curve: Curve {
                sigma: [0.0; NODES],
                y: [[0.0; 2]; NODES],
                len: 1,
            },
            fault: core::cell::Cell::new(None),
        };
        let curve = Curve::new(&|s, y| path.rhs(s, y), sqrt((far - origin).abs()));
        if let Some((theta, value, holdable)) = path.fault.get() {
            return Err(if holdable {
                OtgError::NotHoldable {
                    theta,
                    hold: value,
                    min: limits.torque_min,
                    max: limits.torque_max,
                }
            } else {
                OtgError::NonPositiveInertia {
                    theta,
                    inertia: value,
                }
            });
        }
        path.curve = curve?;
        Ok(path)
    }

    /// [E, t] at position `theta`.
    fn at(&self, theta: f64) -> [f64; 2] {
        let sigma = sqrt((theta - self.origin).abs());
        self.curve.at(&|s, y| self.rhs(s, y), sigma)
    }
}

/// Root of a sign change of `g` between `lo` and `hi` (either order): the Illinois variant
/// of regula falsi, to 1e-13 rad (about ten evaluations).
fn bisect(g: impl Fn(f64) -> f64, mut lo: f64, mut hi: f64) -> f64 {
    let (mut g_lo, mut g_hi) = (g(lo), g(hi));
    let mut side = 0i8;
    for _ in 0..200 {
        if (hi - lo).abs() <= 1e-13 || g_lo == g_hi {
            break;
        }
        let x = (lo * g_hi - hi * g_lo) / (g_hi - g_lo);
        let gx = g(x);
        if gx == 0.0 {
            return x;
        }
        if (gx > 0.0) == (g_lo > 0.0) {
            if (x - lo).abs() <= 1e-14 {
                return x;
            }
            lo = x;
            g_lo = gx;
            if side == -1 {
                g_hi *= 0.5;
            }
            side = -1;
        } else {
            if (hi - x).abs() <= 1e-14 {
                return x;
            }
            hi = x;
            g_hi = gx;
            if side == 1 {
                g_lo *= 0.5;
            }
            side = 1;
        }
    }
    0.5 * (lo + hi)
}

/// The load seen in the mirrored coordinate q = −θ: a move to smaller θ becomes one to
/// larger q; inertia is even, its slope and the load torque are odd.
struct Mirrored<'a, L: Load>(&'a L);

impl<L: Load> Load for Mirrored<'_, L> {
    fn inertia(&self, q: f64) -> (f64, f64) {
        let (j, dj) = self.0.inertia(-q);
        (j, -dj)
    }
    fn torque(&self, q: f64) -> f64 {
        -self.0.torque(-q)
    }
}

/// The time-optimal duration [s] of the rest-to-rest move from `from` to `to` (motor
/// angles, rad, either direction) without torque-rate limit, for the exact varying model.
///
/// ```
/// use ferrocam::load::ConstantLoad;
/// use ferrocam::otg::{rest_to_rest_duration, VaryingLimits};
/// let limits = VaryingLimits {
///     constant_inertia: 0.0, gear: 1.0, torque_min: -1.0, torque_max: 1.0, speed_max: 10.0,
/// };
/// // Constant J = 1: bang-bang over 1 rad takes 2 s.
/// let t = rest_to_rest_duration(&ConstantLoad::new(1.0)?, &limits, 0.0, 1.0)?;
/// assert!((t - 2.0).abs() < 1e-9);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// Invalid limits, `to` = `from`, or the first position met by the forward integration
/// (every point it evaluates is checked) where the torque limits cannot hold the load at
/// rest or the inertia is not positive.
pub fn rest_to_rest_duration<L: Load>(
    load: &L,
    limits: &VaryingLimits,
    from: f64,
    to: f64,
) -> Result<f64, OtgError> {
    if to < from {
        let mirrored = VaryingLimits {
            torque_min: -limits.torque_max,
            torque_max: -limits.torque_min,
            ..*limits
        };
        return increasing(&Mirrored(load), &mirrored, -from, -to);
    }
    increasing(load, limits, from, to)
}

/// The worst-case constant-limit plan of the same move (what a planner with constant
/// limits, such as Ruckig, must use): the acceleration and deceleration limits are the
/// least the torque limits give anywhere on the move with the largest local inertia and
/// load torque, J(θ) and T_l(θ) sampled at 1025 points; the ½ J'(θ) ω² torque, which
/// constant limits cannot express, is left out, so the plan need not be feasible on the
/// true model. Returns the duration [s] of the bang-bang move with these limits and the
/// speed limit, or `None` if the worst case leaves no acceleration.
///
/// # Errors
/// As [`rest_to_rest_duration`].
pub fn worst_case_duration<L: Load>(
    load: &L,
    limits: &VaryingLimits,
    from: f64,
    to: f64,
) -> Result<Option<f64>, OtgError> {
    // Validates the move as the exact planner does.
    rest_to_rest_duration(load, limits, from, to)?;
    let dir = if to > from { 1.0 } else { -1.0 };
    let (mut acc, mut dec) = (f64::INFINITY, f64::INFINITY);
    let (lo, hi) = (
        limits.gear * limits.torque_min,
        limits.gear * limits.torque_max,
    );
    let (push, brake) = if dir > 0.0 { (hi, lo) } else { (lo, hi) };
    for i in 0..=1024 {
        let theta = from + (to - from) * f64::from(i) / 1024.0;
        let j = limits.constant_inertia + load.inertia(theta).0;
        let tl = load.torque(theta);
        acc = acc.min(dir * (push - tl) / j);
        dec = dec.min(-dir * (brake - tl) / j);
    }
    if acc <= 0.0 || dec <= 0.0 {
        return Ok(None);
    }
    let d = (to - from).abs();
    let v = limits.speed_max;
    let ramps = v * v / (2.0 * acc) + v * v / (2.0 * dec);
    Ok(Some(if ramps <= d {
        v / acc + v / dec + (d - ramps) / v
    } else {
        let peak = sqrt(2.0 * d * acc * dec / (acc + dec));
        peak / acc + peak / dec
    }))
}

fn increasing<L: Load>(
    load: &L,
    limits: &VaryingLimits,
    from: f64,
    to: f64,
) -> Result<f64, OtgError> {
    check_finite("from", from)?;
    check_finite("to", to)?;
    if to <= from {
        return Err(InvalidValue::new("to", "different from `from`", to).into());
    }
    check_positive("gear", "> 0", limits.gear)?;
    check_positive("speed_max", "> 0 rad/s", limits.speed_max)?;
    let forward = PhasePath::new(load, limits, from, to, limits.torque_max)?;
    let backward = PhasePath::new(load, limits, to, from, limits.torque_min)?;
    let e_max = 0.5 * limits.speed_max * limits.speed_max;
    // Where each path reaches the speed limit, if before the other end.
    let reach = |path: &PhasePath<'_, L>, far: f64| -> Option<f64> {
        (path.at(far)[0] >= e_max).then(|| bisect(|th| path.at(th)[0] - e_max, path.origin, far))
    };
    let f_limit = reach(&forward, to);
    let b_limit = reach(&backward, from);
    if let (Some(fc), Some(bc)) = (f_limit, b_limit)
        && fc <= bc
    {
        return Ok(forward.at(fc)[1] + (bc - fc) / limits.speed_max + backward.at(bc)[1]);
    }
    // Otherwise the paths meet below the speed limit: between the backward path's limit
    // point (or the start) and the forward path's (or the goal).
    let lo = b_limit.unwrap_or(from);
    let hi = f_limit.unwrap_or(to);
    let gap = |th: f64| forward.at(th)[0] - backward.at(th)[0];
    let switch = bisect(gap, lo, hi);
    Ok(forward.at(switch)[1] + backward.at(switch)[1])
}
