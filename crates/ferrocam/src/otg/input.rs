//! What a move is planned from: the axis (constant inertia, gear and any [`Load`]), the start
//! and target states, the limits and the mode.

use crate::error::{InvalidValue, check_finite, check_non_negative, check_positive};
use crate::load::Load;
use crate::otg::{AxisState, OtgAxis, OtgError, OtgLimits, OtgTarget, VaryingLimits};

/// A closed interval [min, max] of one limited quantity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Bounds {
    /// Smallest allowed value (< 0 for torque rate and speed).
    pub min: f64,
    /// Largest allowed value (> 0 for torque rate and speed).
    pub max: f64,
}

impl Bounds {
    /// [−`limit`, `limit`].
    #[must_use]
    pub const fn symmetric(limit: f64) -> Self {
        Self {
            min: -limit,
            max: limit,
        }
    }

    /// Whether `value` lies in [min, max].
    #[must_use]
    pub fn contains(&self, value: f64) -> bool {
        (self.min..=self.max).contains(&value)
    }

    /// How far `value` lies outside, relative to the bound it passes; 0 inside.
    #[must_use]
    pub fn violation(&self, value: f64) -> f64 {
        if value > self.max {
            (value - self.max) / self.max.abs()
        } else if value < self.min {
            (self.min - value) / self.min.abs()
        } else {
            0.0
        }
    }
}

/// The limits of one axis, each with its own minimum and maximum (eq. 2.33–2.34 of
/// Bäckström 2014): the motor torque rate u (optional: without it the torque may jump), the
/// motor torque τ and the axis speed ω.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Limits {
    /// Torque rate u [N·m/s], min < 0 < max; `None` for no torque-rate limit.
    pub torque_rate: Option<Bounds>,
    /// Motor torque τ [N·m], min < holding torque < max everywhere on the move.
    pub torque: Bounds,
    /// Speed ω [rad/s], min < 0 < max.
    pub speed: Bounds,
}

impl Limits {
    /// Symmetric limits: |u| ≤ `torque_rate` [N·m/s] (or none), |τ| ≤ `torque` [N·m],
    /// |ω| ≤ `speed` [rad/s].
    #[must_use]
    pub const fn symmetric(torque_rate: Option<f64>, torque: f64, speed: f64) -> Self {
        Self {
            torque_rate: match torque_rate {
                Some(u) => Some(Bounds::symmetric(u)),
                None => None,
            },
            torque: Bounds::symmetric(torque),
            speed: Bounds::symmetric(speed),
        }
    }

    /// Checks that every bound is finite and that the torque rate and the speed have
    /// min < 0 < max and the torque min < max (eq. 2.34; the holding torque is checked
    /// against the torque limits where the planners meet it).
    ///
    /// # Errors
    /// [`OtgError::Invalid`] naming the first bound that breaks its rule.
    pub fn validate(&self) -> Result<(), OtgError> {
        let mut names = [
            ("torque_min", self.torque.min),
            ("torque_max", self.torque.max),
            ("speed_min", self.speed.min),
            ("speed_max", self.speed.max),
            ("torque_rate_min", -1.0),
            ("torque_rate_max", 1.0),
        ];
        if let Some(u) = self.torque_rate {
            names[4].1 = u.min;
            names[5].1 = u.max;
        }
        for (name, v) in names {
            check_finite(name, v)?;
        }
        let rule = |name, rule, value| Err(InvalidValue::new(name, rule, value).into());
        if let Some(u) = self.torque_rate {
            if u.min >= 0.0 {
                return rule("torque_rate_min", "< 0 N·m/s (eq. 2.34)", u.min);
            }
            if u.max <= 0.0 {
                return rule("torque_rate_max", "> 0 N·m/s (eq. 2.34)", u.max);
            }
        }
        if self.torque.max <= self.torque.min {
            return rule("torque_max", "> torque_min N·m (eq. 2.34)", self.torque.max);
        }
        if self.speed.min >= 0.0 {
            return rule("speed_min", "< 0 rad/s (eq. 2.34)", self.speed.min);
        }
        if self.speed.max <= 0.0 {
            return rule("speed_max", "> 0 rad/s (eq. 2.34)", self.speed.max);
        }
        Ok(())
    }
}

/// Continuous time (exact switching instants) or whole samples of the controller.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub enum Mode {
    /// Continuous time: the exact time-optimal duration.
    #[default]
    Continuous,
    /// Whole samples of `sample_time` h \[s\]: the torque rate is held over each sample
    /// (without a torque-rate limit the torque is linear between samples), exact on the
    /// sampled dynamics (feature `alloc`).
    #[cfg(feature = "alloc")]
    Sampled {
        /// Sample time h \[s\], > 0.
        sample_time: f64,
    },
}

/// One move to plan: the axis, where it starts and ends, its limits and the mode.
///
/// The axis model is J(θ) θ̈ + ½ J'(θ) θ̇² + T_l(θ) = G τ with J(θ) = `inertia` + J_l(θ),
/// where θ is the axis position after the gear \[rad\], τ the motor torque and J_l, T_l come
/// from `load` (a [`ConstantLoad`](crate::load::ConstantLoad) for constant dynamics, any
/// other [`Load`] for position-dependent ones).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Input<L: Load> {
    /// What the axis drives: J_l(θ) [kg·m²], its slope and T_l(θ) [N·m], on the axis side
    /// of the gear.
    pub load: L,
    /// Constant inertia added to J_l(θ) [kg·m²], ≥ 0, on the same side (e.g. the rotor
    /// through the gear, G² J_rotor).
    pub inertia: f64,
    /// Gear factor G, > 0: the axis sees G τ.
    pub gear: f64,
    /// Start state; with a position-dependent load at rest holding the load (speed 0,
    /// torque T_l(θ₀)/G).
    pub start: AxisState,
    /// Target position and speed (the target torque holds the load: T_l(θ_f)/G).
    pub target: OtgTarget,
    /// Torque-rate, torque and speed limits.
    pub limits: Limits,
    /// Continuous or sampled.
    pub mode: Mode,
}

/// Largest magnitude of a kinematic limit (speed, acceleration G τ/J, jerk G u/J) and of a
/// distance the planners accept: their closed forms square and cube these, which stays far
/// inside the range of `f64` up to here (and beyond it loses all digits).
pub const MAX_MAGNITUDE: f64 = 1e30;

/// Smallest magnitude of a non-zero kinematic limit the planners accept (durations scale
/// with its inverse).
pub const MIN_MAGNITUDE: f64 = 1e-30;

impl<L: Load> Input<L> {
    /// The holding torque T_l(θ)/G [N·m] at `theta`.
    #[must_use]
    pub fn holding_torque(&self, theta: f64) -> f64 {
        self.load.torque(theta) / self.gear
    }

    /// Checks the values every planner needs: finite states, inertia ≥ 0, gear and sample
    /// time > 0, the limits ([`Limits::validate`]), and the magnitudes of the kinematic
    /// limits at the start within [`MIN_MAGNITUDE`]…[`MAX_MAGNITUDE`] and the distance below
    /// [`MAX_MAGNITUDE`].
    ///
    /// # Errors
    /// [`OtgError::Invalid`] or [`OtgError::Magnitude`] naming the value.
    pub fn validate(&self) -> Result<(), OtgError> {
        check_non_negative("inertia", ">= 0 kg·m²", self.inertia)?;
        check_positive("gear", "> 0", self.gear)?;
        check_finite("start position", self.start.position)?;
        check_finite("start speed", self.start.speed)?;
        check_finite("start torque", self.start.torque)?;
        check_finite("target position", self.target.position)?;
        check_finite("target speed", self.target.speed)?;
        #[cfg(feature = "alloc")]
        if let Mode::Sampled { sample_time } = self.mode {
            check_positive("sample_time", "> 0 s", sample_time)?;
        }
        self.limits.validate()?;
        let (jl, _) = self.load.inertia(self.start.position);
        let j = self.inertia + jl;
        let l = &self.limits;
        let magnitude = |name, unit, value: f64| {
            let m = value.abs();
            if m.is_finite() && (value == 0.0 || (MIN_MAGNITUDE..=MAX_MAGNITUDE).contains(&m)) {
                Ok(())
            } else {
                Err(OtgError::Magnitude { name, unit, value })
            }
        };
        magnitude("speed_min", "rad/s", l.speed.min)?;
        magnitude("speed_max", "rad/s", l.speed.max)?;
        let distance = self.target.position - self.start.position;
        if distance.abs() > MAX_MAGNITUDE {
            return Err(OtgError::Magnitude {
                name: "distance",
                unit: "rad",
                value: distance,
            });
        }
        if j > 0.0 && j.is_finite() {
            let acc = |tau: f64| self.gear * tau / j;
            magnitude("acceleration G·torque_min/J", "rad/s²", acc(l.torque.min))?;
            magnitude("acceleration G·torque_max/J", "rad/s²", acc(l.torque.max))?;
            if let Some(u) = l.torque_rate {
                magnitude("jerk G·torque_rate_min/J", "rad/s³", acc(u.min))?;
                magnitude("jerk G·torque_rate_max/J", "rad/s³", acc(u.max))?;
            }
        }
        Ok(())
    }

    /// The constant-dynamics axis of a constant load: J = `inertia` + J_l, T_l, the limits,
    /// and the sample time (1 s in continuous mode, where it is not used).
    pub(crate) fn constant_axis(&self) -> Result<OtgAxis, OtgError> {
        let h = match self.mode {
            #[cfg(feature = "alloc")]
            Mode::Sampled { sample_time } => sample_time,
            Mode::Continuous => 1.0,
        };
        self.constant_axis_sampled(h)
    }

    /// [`Self::constant_axis`] with sample time `sample_time` h \[s\].
    pub(crate) fn constant_axis_sampled(&self, sample_time: f64) -> Result<OtgAxis, OtgError> {
        let (jl, _) = self.load.inertia(self.start.position);
        let l = &self.limits;
        let rate = l.torque_rate.ok_or(OtgError::Invalid(InvalidValue::new(
            "torque_rate",
            "given for the constant-dynamics planner",
            f64::NAN,
        )))?;
        let limits = OtgLimits {
            torque_rate_min: rate.min,
            torque_rate_max: rate.max,
            torque_min: l.torque.min,
            torque_max: l.torque.max,
            speed_min: l.speed.min,
            speed_max: l.speed.max,
        };
        OtgAxis::new(
            self.inertia + jl,
            self.gear,
            self.load.torque(self.start.position),
            limits,
            sample_time,
        )
    }

    /// The limits of the varying-dynamics planners.
    pub(crate) fn varying_limits(&self) -> Result<VaryingLimits, OtgError> {
        let l = &self.limits;
        if l.speed.min != -l.speed.max {
            return Err(InvalidValue::new(
                "speed_min",
                "equal to -speed_max for a position-dependent load or without a torque-rate limit",
                l.speed.min,
            )
            .into());
        }
        Ok(VaryingLimits {
            constant_inertia: self.inertia,
            gear: self.gear,
            torque_min: l.torque.min,
            torque_max: l.torque.max,
            speed_max: l.speed.max,
        })
    }

    /// For a planner that moves from rest to rest: the start at rest holding the load, the
    /// target speed 0.
    pub(crate) fn check_rest_to_rest(&self) -> Result<(), OtgError> {
        let hold = self.holding_torque(self.start.position);
        let tolerance = 1e-9 * (self.limits.torque.max - self.limits.torque.min);
        let rest = [
            ("start speed", self.start.speed, 0.0),
            ("start torque", self.start.torque, hold),
            ("target speed", self.target.speed, 0.0),
        ];
        for (name, value, required) in rest {
            let tol = if name == "start torque" {
                tolerance
            } else {
                0.0
            };
            if (value - required).abs() > tol {
                return Err(OtgError::NotRestToRest {
                    name,
                    value,
                    required,
                });
            }
        }
        Ok(())
    }
}
