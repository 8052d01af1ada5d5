//! The axis model of Bäckström (2014), §2.6 and §3.2: state (τ, θ, ω), input u = τ̇,
//! ω̇ = (G τ − T_l)/J, with limits on u, τ and ω, and its validation (eq. 2.34).

use super::kinematics::{Kin, Kstate};
use crate::error::{InvalidValue, check_finite, check_positive};
use crate::otg::{AxisState, OtgError, OtgTarget};

/// Limits of one axis, each with its own minimum and maximum (Bäckström 2014, eq. 2.33).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OtgLimits {
    /// Smallest torque rate u_min [N·m/s], < 0.
    pub torque_rate_min: f64,
    /// Largest torque rate u_max [N·m/s], > 0.
    pub torque_rate_max: f64,
    /// Smallest motor torque τ_min [N·m], below the holding torque T_l/G.
    pub torque_min: f64,
    /// Largest motor torque τ_max [N·m], above the holding torque T_l/G.
    pub torque_max: f64,
    /// Smallest speed ω_min [rad/s], < 0.
    pub speed_min: f64,
    /// Largest speed ω_max [rad/s], > 0.
    pub speed_max: f64,
}

impl OtgLimits {
    /// Symmetric limits |u| ≤ `torque_rate` [N·m/s], |τ| ≤ `torque` [N·m], |ω| ≤ `speed` [rad/s].
    #[must_use]
    pub const fn symmetric(torque_rate: f64, torque: f64, speed: f64) -> Self {
        Self {
            torque_rate_min: -torque_rate,
            torque_rate_max: torque_rate,
            torque_min: -torque,
            torque_max: torque,
            speed_min: -speed,
            speed_max: speed,
        }
    }
}

/// One servo axis for time-optimal trajectories: a triple integrator from torque rate to
/// position with inertia J, gear factor G and a constant load torque T_l (Bäckström 2014, §2.6, with T_l = −G τ_grav):
/// τ̇ = u, θ̇ = ω, ω̇ = (G τ − T_l)/J.
///
/// With J = G = 1 and T_l = 0 the torque is the acceleration and the torque rate the jerk:
/// [`OtgAxis::kinematic`] offers that case with Ruckig's v, a, j limits.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OtgAxis {
    inertia: f64,
    gear: f64,
    load_torque: f64,
    limits: OtgLimits,
    sample_time: f64,
}

fn rule(name: &'static str, rule: &'static str, value: f64) -> InvalidValue {
    InvalidValue::new(name, rule, value)
}

impl OtgAxis {
    /// An axis of load inertia `inertia` J [kg·m²], gear factor `gear` G, constant load
    /// torque `load_torque` T_l [N·m] (the torque the load needs to be held, as in [`crate::load`]),
    /// `limits` and `sample_time` h \[s\].
    ///
    /// # Errors
    /// [`OtgError::Invalid`] if a value is not finite, J, G or h is not > 0, or the limits
    /// break eq. (2.34): u_min < 0 < u_max, τ_min < T_l/G < τ_max, ω_min < 0 < ω_max.
    pub fn new(
        inertia: f64,
        gear: f64,
        load_torque: f64,
        limits: OtgLimits,
        sample_time: f64,
    ) -> Result<Self, OtgError> {
        check_positive("inertia", "> 0 kg·m²", inertia)?;
        check_positive("gear", "> 0", gear)?;
        check_finite("load_torque", load_torque)?;
        check_positive("sample_time", "> 0 s", sample_time)?;
        let l = limits;
        for (name, v) in [
            ("torque_rate_min", l.torque_rate_min),
            ("torque_rate_max", l.torque_rate_max),
            ("torque_min", l.torque_min),
            ("torque_max", l.torque_max),
            ("speed_min", l.speed_min),
            ("speed_max", l.speed_max),
        ] {
            check_finite(name, v)?;
        }
        if l.torque_rate_min >= 0.0 {
            return Err(rule("torque_rate_min", "< 0 N·m/s (eq. 2.34)", l.torque_rate_min).into());
        }
        if l.torque_rate_max <= 0.0 {
            return Err(rule("torque_rate_max", "> 0 N·m/s (eq. 2.34)", l.torque_rate_max).into());
        }
        let hold = load_torque / gear;
        if l.torque_min >= hold {
            return Err(rule(
                "torque_min",
                "below the holding torque T_l/G (eq. 2.34)",
                l.torque_min,
            )
            .into());
        }
        if l.torque_max <= hold {
            return Err(rule(
                "torque_max",
                "above the holding torque T_l/G (eq. 2.34)",
                l.torque_max,
            )
            .into());
        }
        if l.speed_min >= 0.0 {
            return Err(rule("speed_min", "< 0 rad/s (eq. 2.34)", l.speed_min).into());
        }
        if l.speed_max <= 0.0 {
            return Err(rule("speed_max", "> 0 rad/s (eq. 2.34)", l.speed_max).into());
        }
        Ok(Self {
            inertia,
            gear,
            load_torque,
            limits,
            sample_time,
        })
    }

    /// The kinematic case J = G = 1, T_l = 0 with symmetric Ruckig-style limits: speed
    /// `max_velocity` [rad/s], acceleration `max_acceleration` [rad/s²] (= torque) and jerk
    /// `max_jerk` [rad/s³] (= torque rate).
    ///
    /// # Errors
    /// As [`OtgAxis::new`].
    pub fn kinematic(
        max_velocity: f64,
        max_acceleration: f64,
        max_jerk: f64,
        sample_time: f64,
    ) -> Result<Self, OtgError> {
        Self::new(
            1.0,
            1.0,
            0.0,
            OtgLimits::symmetric(max_jerk, max_acceleration, max_velocity),
            sample_time,
        )
    }

    /// The reference axis of Bäckström (2014), §4.6: I = 0.1 kg·m², G = 33, h = 0.4 ms, u = 100 N·m/s,
    /// τ = 0.5 N·m, ω = 2 rad/s, no load torque.
    #[must_use]
    pub const fn reference() -> Self {
        Self {
            inertia: 0.1,
            gear: 33.0,
            load_torque: 0.0,
            limits: OtgLimits::symmetric(100.0, 0.5, 2.0),
            sample_time: 0.4e-3,
        }
    }

    /// The same axis with other `limits`.
    ///
    /// # Errors
    /// As [`OtgAxis::new`].
    pub fn with_limits(&self, limits: OtgLimits) -> Result<Self, OtgError> {
        Self::new(
            self.inertia,
            self.gear,
            self.load_torque,
            limits,
            self.sample_time,
        )
    }

    /// Load inertia J [kg·m²].
    #[must_use]
    pub const fn inertia(&self) -> f64 {
        self.inertia
    }
    /// Gear factor G.
    #[must_use]
    pub const fn gear(&self) -> f64 {
        self.gear
    }
    /// Load torque T_l [N·m].
    #[must_use]
    pub const fn load_torque(&self) -> f64 {
        self.load_torque
    }
    /// The limits.
    #[must_use]
    pub const fn limits(&self) -> &OtgLimits {
        &self.limits
    }
    /// Sample time h \[s\].
    #[must_use]
    pub const fn sample_time(&self) -> f64 {
        self.sample_time
    }

    /// Acceleration [rad/s²] produced by motor torque `torque` [N·m].
    pub(crate) fn acceleration(&self, torque: f64) -> f64 {
        (self.gear * torque - self.load_torque) / self.inertia
    }
    /// Motor torque [N·m] for acceleration `acceleration` [rad/s²].
    pub(crate) fn torque(&self, acceleration: f64) -> f64 {
        (self.inertia * acceleration + self.load_torque) / self.gear
    }
    /// Jerk [rad/s³] of torque rate `torque_rate` [N·m/s].
    #[cfg(feature = "alloc")]
    pub(crate) fn jerk(&self, torque_rate: f64) -> f64 {
        self.gear * torque_rate / self.inertia
    }
    /// Torque rate [N·m/s] for jerk `jerk` [rad/s³].
    pub(crate) fn torque_rate(&self, jerk: f64) -> f64 {
        self.inertia * jerk / self.gear
    }

    /// The limits as kinematic limits (acceleration, jerk, velocity).
    pub(crate) fn kin(&self) -> Kin {
        let l = &self.limits;
        Kin {
            a_hi: self.acceleration(l.torque_max),
            a_lo: self.acceleration(l.torque_min),
            j_up: self.gear * l.torque_rate_max / self.inertia,
            j_dn: -self.gear * l.torque_rate_min / self.inertia,
            v_hi: l.speed_max,
            v_lo: l.speed_min,
        }
    }

    /// Checks `start` and `target` against the limits and returns them as kinematic states.
    pub(crate) fn check(
        &self,
        start: &AxisState,
        target: &OtgTarget,
    ) -> Result<(Kstate, Kstate), OtgError> {
        check_finite("start position", start.position)?;
        check_finite("start speed", start.speed)?;
        check_finite("start torque", start.torque)?;
        check_finite("target position", target.position)?;
        check_finite("target speed", target.speed)?;
        let l = &self.limits;
        let inside = |name, unit, value: f64, min: f64, max: f64| {
            if value < min || value > max {
                Err(OtgError::StartOutsideLimits {
                    name,
                    unit,
                    value,
                    min,
                    max,
                })
            } else {
                Ok(())
            }
        };
        inside("torque", "N·m", start.torque, l.torque_min, l.torque_max)?;
        inside("speed", "rad/s", start.speed, l.speed_min, l.speed_max)?;
        if target.speed < l.speed_min || target.speed > l.speed_max {
            return Err(OtgError::TargetSpeedUnreachable {
                speed: target.speed,
                min: l.speed_min,
                max: l.speed_max,
            });
        }
        Ok((
            Kstate {
                p: start.position,
                v: start.speed,
                a: self.acceleration(start.torque),
            },
            Kstate {
                p: target.position,
                v: target.speed,
                a: 0.0,
            },
        ))
    }

    /// The physical state for kinematic state `x`.
    pub(crate) fn axis_state(&self, x: &Kstate) -> AxisState {
        AxisState {
            position: x.p,
            speed: x.v,
            torque: self.torque(x.a),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn limits_must_satisfy_eq_2_34() {
        let ok = OtgLimits::symmetric(100.0, 0.5, 2.0);
        assert!(OtgAxis::new(0.1, 33.0, 0.0, ok, 4e-4).is_ok());
        let bad = |l: OtgLimits, tl: f64| OtgAxis::new(0.1, 33.0, tl, l, 4e-4).unwrap_err();
        let e = bad(
            OtgLimits {
                speed_min: 0.5,
                ..ok
            },
            0.0,
        );
        assert_eq!(
            e.to_string(),
            "speed_min must be < 0 rad/s (eq. 2.34), got 0.5"
        );
        assert!(
            bad(ok, 33.0 * 0.6)
                .to_string()
                .starts_with("torque_max must be above")
        );
        assert!(matches!(
            bad(
                OtgLimits {
                    torque_rate_min: 0.0,
                    ..ok
                },
                0.0
            ),
            OtgError::Invalid(_)
        ));
        assert!(OtgAxis::new(0.1, 33.0, 0.0, ok, 0.0).is_err());
        assert!(OtgAxis::new(0.1, 33.0, 0.0, ok, -1e-3).is_err());
        assert!(OtgAxis::new(f64::NAN, 33.0, 0.0, ok, 1e-3).is_err());
        assert!(
            OtgAxis::new(
                0.1,
                33.0,
                0.0,
                OtgLimits {
                    speed_max: f64::INFINITY,
                    ..ok
                },
                1e-3
            )
            .is_err()
        );
    }

    #[test]
    fn start_and_target_are_checked() {
        let axis = OtgAxis::reference();
        let target = OtgTarget {
            position: 0.05,
            speed: 0.0,
        };
        let start = |speed, torque| AxisState {
            position: 0.0,
            speed,
            torque,
        };
        assert!(axis.check(&start(0.0, 0.0), &target).is_ok());
        assert!(matches!(
            axis.check(&start(2.5, 0.0), &target),
            Err(OtgError::StartOutsideLimits { name: "speed", .. })
        ));
        assert!(matches!(
            axis.check(&start(0.0, 0.6), &target),
            Err(OtgError::StartOutsideLimits { name: "torque", .. })
        ));
        let fast = OtgTarget {
            position: 0.0,
            speed: -3.0,
        };
        assert!(matches!(
            axis.check(&start(0.0, 0.0), &fast),
            Err(OtgError::TargetSpeedUnreachable { .. })
        ));
        assert!(
            axis.check(&start(f64::NAN, 0.0), &target)
                .unwrap_err()
                .to_string()
                .contains("start speed must be finite")
        );
    }
}
