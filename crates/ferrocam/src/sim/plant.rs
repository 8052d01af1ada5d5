//! The plants: the two-mass model of eq. (1) and the one-mass model of eq. (9), both
//! integrated with fixed-step RK4 at the controller rate, optionally with friction on the
//! motor shaft ([`Friction`], off by default).

use super::SimError;
use super::friction::Friction;
use crate::error::check_positive;
use crate::load::{Load, check_motion};
use crate::machine::Axis;
use crate::math::{ceil, sqrt};
use crate::numerics::rk4_step;

/// Largest phase advance ω_max·h \[rad\] of the fastest coupling mode per RK4 sub-step.
///
/// On an undamped oscillator RK4 loses (ωh)⁶/144 of the amplitude and shifts the frequency
/// by (ωh)⁴/120 per step; at ωh = 0.6 that is 3.2e-4 and 1.1e-3, while the coupling's own
/// damping removes ζωh ≈ 0.05 of the amplitude per step on the reference axis (ζ ≈ 0.1 at
/// the smallest load inertia), so the numerical damping stays below 1 % of the physical
/// one. At the estimator's frequencies (≤ 200 Hz, ωh ≤ 0.31) the errors are 100× smaller.
/// The reference axis (ω_max = 2090 rad/s, t_s = 0.25 ms, ω_max t_s = 0.52) gets one
/// sub-step per sample; a stiffer coupling or a slower controller gets more.
pub const MAX_PHASE_PER_SUBSTEP: f64 = 0.6;

/// The most RK4 sub-steps per sample [`TwoMass::new`] accepts: ω_max t_s ≤ 600, a
/// resonance 600 times faster than the sample rate. Beyond it the coupling is rigid for
/// the controller, the one-mass plant describes it, and the two-mass run would take more
/// than a thousand times the reference axis's work per sample.
pub const MAX_SUBSTEPS: u32 = 1000;

/// Number of positions at which [`TwoMass::new`] scans the load for its smallest inertia.
const INERTIA_SCAN: usize = 256;

/// Largest λh per RK4 sub-step for the friction's speed slope λ = (∂T_f/∂θ̇)/J: RK4 is
/// stable up to λh ≈ 2.79 on a real decay; 1 keeps the smoothed Coulomb step accurate.
const MAX_FRICTION_DECAY_PER_SUBSTEP: f64 = 1.0;

/// Sub-steps per sample of `sample_time` \[s\] that resolve `friction` on inertia
/// `inertia` [kg·m²] (1 without friction).
fn friction_substeps(friction: &Friction, inertia: f64, sample_time: f64) -> u32 {
    let decay = friction.max_speed_slope() / inertia;
    ceil(decay * sample_time / MAX_FRICTION_DECAY_PER_SUBSTEP).max(1.0) as u32
}

/// The state of a plant: rotor and load angle and speed (equal for the one-mass model).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct PlantState {
    /// Motor (rotor) angle θ \[rad\] from A.
    pub motor_angle: f64,
    /// Motor speed θ̇ [rad/s].
    pub motor_speed: f64,
    /// Load angle θ_l \[rad\] (motor side of the coupling).
    pub load_angle: f64,
    /// Load speed θ̇_l [rad/s].
    pub load_speed: f64,
}

/// A plant advanced one controller sample at a time (real-time block: no allocation).
pub trait Plant {
    /// The load model the plant drives.
    type Load: Load;
    /// Applies motor torque `torque` [N·m], clamped to the peak torque, for one sample
    /// t_s and returns the torque actually applied.
    fn step(&mut self, torque: f64) -> f64;
    /// The current state.
    fn state(&self) -> PlantState;
    /// The load the plant drives, mutable so that a payload change can be applied
    /// (see [`super::Payload`]).
    fn load_mut(&mut self) -> &mut Self::Load;
    /// Sets the state (rad, rad/s); the one-mass plant takes the motor angle and speed.
    fn set_state(&mut self, state: PlantState);
    /// Integration steps per sample, the measure of a sample's work for the run budget
    /// ([`super::MAX_RUN_SUBSTEPS`]). One unless the plant subdivides the sample.
    fn substeps_per_sample(&self) -> u32 {
        1
    }
}

/// The two-mass model of eq. (1) (T_l positive where the motor must supply it):
///
/// J_r θ̈ = T − b(θ̇ − θ̇_l) − k(θ − θ_l),
/// J_l(θ_l) θ̈_l + ½ J_l'(θ_l) θ̇_l² + T_l(θ_l) = k(θ − θ_l) + b(θ̇ − θ̇_l).
///
/// Each sample t_s is split into n equal RK4 sub-steps with
/// n = ⌈ω_max t_s / [`MAX_PHASE_PER_SUBSTEP`]⌉, where ω_max is the fastest mode of the
/// coupling at the smallest load inertia on the stroke: the resonance √(k (1/J_r + 1/J_l,min))
/// while the coupling oscillates, the faster real root when its damping b is so high
/// (a very light rotor) that it does not. The torque is held over the sample (zero-order hold,
/// like a drive).
#[derive(Debug, Clone, PartialEq)]
pub struct TwoMass<L> {
    load: L,
    rotor_inertia: f64,
    stiffness: f64,
    damping: f64,
    peak_torque: f64,
    substep: f64,
    substeps: u32,
    friction: Option<Friction>,
    x: [f64; 4],
}

impl<L: Load> TwoMass<L> {
    /// The two-mass plant of `axis` driving `load`, at rest in A (θ = θ_l = 0), for motion
    /// on `[0, stroke]` \[rad\] (where the load is checked and scanned for J_l,min).
    ///
    /// # Errors
    /// [`SimError`] for a bad axis or stroke, or a load that is not defined or not
    /// positive on the stroke; [`SimError::TooStiff`] if the coupling needs more than
    /// [`MAX_SUBSTEPS`] sub-steps per sample.
    pub fn new(axis: &Axis, load: L, stroke: f64) -> Result<Self, SimError> {
        axis.validate()?;
        check_positive("stroke", "> 0 rad", stroke)?;
        check_motion(&load, axis.rotor_inertia, 0.0, stroke)?;
        let (min_inertia, _) = crate::load::inertia_range(&load, stroke, INERTIA_SCAN);
        // 1/J_r + 1/J_l,min; a massless load node leaves the coupling on the rotor alone.
        let mobility = 1.0 / axis.rotor_inertia
            + if min_inertia > 0.0 {
                1.0 / min_inertia
            } else {
                0.0
            };
        let omega_max = fastest_mode(axis.stiffness, axis.damping, mobility);
        let substeps = ceil(omega_max * axis.sample_time / MAX_PHASE_PER_SUBSTEP).max(1.0);
        // Also catches a non-finite resonance (J_r + J_l,min underflowing to nothing).
        if !(substeps.is_finite() && substeps <= f64::from(MAX_SUBSTEPS)) {
            return Err(SimError::TooStiff {
                resonance: omega_max,
                substeps,
                sample_time: axis.sample_time,
                limit: MAX_SUBSTEPS,
            });
        }
        let mut plant = Self {
            load,
            rotor_inertia: axis.rotor_inertia,
            stiffness: axis.stiffness,
            damping: axis.damping,
            peak_torque: axis.peak_torque,
            substep: 0.0,
            substeps: 1,
            friction: None,
            x: [0.0; 4],
        };
        plant.set_substeps(axis.sample_time, substeps as u32);
        Ok(plant)
    }

    /// The same plant with `friction` on the rotor (J_r θ̈ gains −T_f(θ, θ̇)), with as many
    /// more RK4 sub-steps as the friction's slope at zero speed needs.
    ///
    /// # Errors
    /// [`SimError::Invalid`] for a friction field out of range.
    pub fn with_friction(mut self, friction: Friction) -> Result<Self, SimError> {
        friction.validate()?;
        let sample_time = self.substep * f64::from(self.substeps);
        let needed = friction_substeps(&friction, self.rotor_inertia, sample_time);
        self.set_substeps(sample_time, self.substeps.max(needed));
        self.friction = Some(friction);
        Ok(self)
    }

    /// Overrides the number of RK4 sub-steps per sample of `sample_time` \[s\] (≥ 1), e.g.
    /// for a convergence study.
    pub fn set_substeps(&mut self, sample_time: f64, substeps: u32) {
        self.substeps = substeps.max(1);
        self.substep = sample_time / f64::from(self.substeps);
    }

    /// RK4 sub-steps per sample.
    #[must_use]
    pub fn substeps(&self) -> u32 {
        self.substeps
    }

    /// The total energy ½J_r θ̇² + ½J_l θ̇_l² + ½k(θ − θ_l)² \[J\] (kinetic plus spring; the
    /// load torque's potential is not included).
    #[must_use]
    pub fn energy(&self) -> f64 {
        let [th, w, thl, wl] = self.x;
        let jl = self.load.inertia(thl).0;
        0.5 * self.rotor_inertia * w * w
            + 0.5 * jl * wl * wl
            + 0.5 * self.stiffness * (th - thl) * (th - thl)
    }

    fn derivative(&self, x: &[f64; 4], torque: f64) -> [f64; 4] {
        let [th, w, thl, wl] = *x;
        let coupling = self.stiffness * (th - thl) + self.damping * (w - wl);
        let (jl, djl) = self.load.inertia(thl);
        let tl = self.load.torque(thl);
        let friction = self.friction.map_or(0.0, |f| f.torque(th, w));
        [
            w,
            (torque - friction - coupling) / self.rotor_inertia,
            wl,
            (coupling - tl - 0.5 * djl * wl * wl) / jl,
        ]
    }
}

impl<L: Load> Plant for TwoMass<L> {
    type Load = L;
    fn step(&mut self, torque: f64) -> f64 {
        let torque = torque.clamp(-self.peak_torque, self.peak_torque);
        for _ in 0..self.substeps {
            self.x = rk4_step(&self.x, self.substep, |x| self.derivative(x, torque));
        }
        torque
    }

    fn state(&self) -> PlantState {
        PlantState {
            motor_angle: self.x[0],
            motor_speed: self.x[1],
            load_angle: self.x[2],
            load_speed: self.x[3],
        }
    }

    fn load_mut(&mut self) -> &mut L {
        &mut self.load
    }

    /// Sets the state [θ, θ̇, θ_l, θ̇_l] (rad, rad/s).
    fn set_state(&mut self, state: PlantState) {
        self.x = [
            state.motor_angle,
            state.motor_speed,
            state.load_angle,
            state.load_speed,
        ];
    }

    fn substeps_per_sample(&self) -> u32 {
        self.substeps
    }
}

/// |λ|max \[1/s\] of the coupling mode ẍ + b m ẋ + k m x = 0 (x = θ − θ_l, m = `mobility`
/// = 1/J_r + 1/J_l): √(k m) while it oscillates, (b m + √(b²m² − 4 k m))/2 once the
/// damping makes it real — then the faster real root, which RK4 must resolve as well.
fn fastest_mode(stiffness: f64, damping: f64, mobility: f64) -> f64 {
    let (km, bm) = (stiffness * mobility, damping * mobility);
    let discriminant = bm * bm - 4.0 * km;
    if discriminant > 0.0 {
        0.5 * (bm + sqrt(discriminant))
    } else {
        sqrt(km)
    }
}

/// The one-mass model of eq. (9): (J_r + J_l(θ)) θ̈ + ½ J_l'(θ) θ̇² + T_l(θ) = T, one RK4
/// step per sample (no coupling mode to resolve), more with friction.
#[derive(Debug, Clone, PartialEq)]
pub struct OneMass<L> {
    load: L,
    rotor_inertia: f64,
    min_inertia: f64,
    peak_torque: f64,
    sample_time: f64,
    substeps: u32,
    friction: Option<Friction>,
    x: [f64; 2],
}

impl<L: Load> OneMass<L> {
    /// The one-mass plant of `axis` (k and b unused) driving `load` on `[0, stroke]`, at
    /// rest in A.
    ///
    /// # Errors
    /// As [`TwoMass::new`].
    pub fn new(axis: &Axis, load: L, stroke: f64) -> Result<Self, SimError> {
        axis.validate()?;
        check_positive("stroke", "> 0 rad", stroke)?;
        check_motion(&load, axis.rotor_inertia, 0.0, stroke)?;
        let (min_load, _) = crate::load::inertia_range(&load, stroke, INERTIA_SCAN);
        Ok(Self {
            load,
            rotor_inertia: axis.rotor_inertia,
            min_inertia: axis.rotor_inertia + min_load.max(0.0),
            peak_torque: axis.peak_torque,
            sample_time: axis.sample_time,
            substeps: 1,
            friction: None,
            x: [0.0; 2],
        })
    }

    /// The same plant with `friction` on the shaft, with as many RK4 sub-steps per sample
    /// as the friction's slope at zero speed needs on the smallest total inertia.
    ///
    /// # Errors
    /// [`SimError::Invalid`] for a friction field out of range.
    pub fn with_friction(mut self, friction: Friction) -> Result<Self, SimError> {
        friction.validate()?;
        self.substeps = friction_substeps(&friction, self.min_inertia, self.sample_time);
        self.friction = Some(friction);
        Ok(self)
    }

    fn derivative(&self, x: &[f64; 2], torque: f64) -> [f64; 2] {
        let [th, w] = *x;
        let (jl, djl) = self.load.inertia(th);
        let friction = self.friction.map_or(0.0, |f| f.torque(th, w));
        [
            w,
            (torque - friction - self.load.torque(th) - 0.5 * djl * w * w)
                / (self.rotor_inertia + jl),
        ]
    }
}

impl<L: Load> Plant for OneMass<L> {
    type Load = L;
    fn step(&mut self, torque: f64) -> f64 {
        let torque = torque.clamp(-self.peak_torque, self.peak_torque);
        let h = self.sample_time / f64::from(self.substeps);
        for _ in 0..self.substeps {
            self.x = rk4_step(&self.x, h, |x| self.derivative(x, torque));
        }
        torque
    }

    fn state(&self) -> PlantState {
        PlantState {
            motor_angle: self.x[0],
            motor_speed: self.x[1],
            load_angle: self.x[0],
            load_speed: self.x[1],
        }
    }

    fn load_mut(&mut self) -> &mut L {
        &mut self.load
    }

    fn set_state(&mut self, state: PlantState) {
        self.x = [state.motor_angle, state.motor_speed];
    }
}
