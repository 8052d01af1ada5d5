//! Identification experiments on the simulated axis (§3.1–3.2 and §4.3–4.4 of
//! Bäckström (2014), reference in [`crate::identify`]): a PRBS torque with the
//! position-stabilising term of eq. (3.1), a sinusoidal position reference for the
//! oscillation-torque inertia test (eq. 2.24), and constant-speed runs for the friction map.
//!
//! The PRBS runs open loop (the drive takes the torque directly); the other two run under
//! the cascade controller of [`crate::control`], with speed and torque feedforward from a
//! model load if one is given. [`Experiment::step`] advances one sample without allocating.

use super::SimError;
use super::plant::{Plant, PlantState};
use super::prbs::Prbs;
use super::sensor::{MeasurementConfig, Sensor};
use crate::control::{Controller, ControllerGains};
use crate::error::{check_finite, check_non_negative, check_positive};
use crate::load::Load;
use crate::machine::Axis;
use crate::math::{cos, sin};
use crate::profile::Kinematics;
use core::f64::consts::PI;

/// What drives the axis.
#[derive(Debug, Clone, PartialEq)]
pub enum Excitation {
    /// Eq. (3.1): T = A·s(n) − K_p (θ − θ_test) − K_d θ̇, open loop, with s(n) a zero-mean
    /// maximal-length sequence held for some samples ([`Prbs`]). The speed term K_d θ̇ is
    /// not in eq. (3.1); without friction the position term alone leaves an undamped
    /// oscillation that the PRBS drives ever further, so give it a little damping.
    Prbs {
        /// Amplitude A [N·m], > 0.
        amplitude: f64,
        /// The sequence.
        sequence: Prbs,
        /// Position gain K_p [N·m/rad], ≥ 0.
        position_gain: f64,
        /// Speed gain K_d [N·m·s/rad], ≥ 0.
        speed_gain: f64,
        /// The test position θ_test \[rad\] the axis starts at and is held around.
        test_position: f64,
    },
    /// The position reference θ*(t) = θ_c + A sin(2πft) (eq. 2.24), through the controller;
    /// the axis starts on the reference (θ = θ_c, θ̇ = 2πfA).
    Sine {
        /// Amplitude A \[rad\], > 0.
        amplitude: f64,
        /// Frequency f \[Hz\], > 0.
        frequency: f64,
        /// Centre θ_c \[rad\].
        centre: f64,
    },
    /// The position reference θ*(t) = θ_0 + v t, through the controller; the axis starts
    /// on the reference at speed v.
    ConstantSpeed {
        /// Speed v [rad/s], ≠ 0.
        speed: f64,
        /// Start θ_0 \[rad\].
        start: f64,
    },
}

impl Excitation {
    /// Checks the numbers of the excitation.
    ///
    /// # Errors
    /// [`SimError::Invalid`] naming the first value out of range.
    pub fn validate(&self) -> Result<(), SimError> {
        match self {
            Self::Prbs {
                amplitude,
                position_gain,
                speed_gain,
                test_position,
                ..
            } => {
                check_positive("amplitude", "> 0 N·m", *amplitude)?;
                check_non_negative("position_gain", ">= 0 N·m/rad", *position_gain)?;
                check_non_negative("speed_gain", ">= 0 N·m·s/rad", *speed_gain)?;
                check_finite("test_position", *test_position)?;
            }
            Self::Sine {
                amplitude,
                frequency,
                centre,
            } => {
                check_positive("amplitude", "> 0 rad", *amplitude)?;
                check_positive("frequency", "> 0 Hz", *frequency)?;
                check_finite("centre", *centre)?;
            }
            Self::ConstantSpeed { speed, start } => {
                check_finite("speed", *speed)?;
                if *speed == 0.0 {
                    return Err(crate::InvalidValue::new("speed", "!= 0 rad/s", 0.0).into());
                }
                check_finite("start", *start)?;
            }
        }
        Ok(())
    }

    /// The position reference at time `t` \[s\] (position, speed, acceleration, jerk); `None`
    /// for the open-loop PRBS.
    #[must_use]
    pub fn reference(&self, t: f64) -> Option<Kinematics> {
        match *self {
            Self::Prbs { .. } => None,
            Self::Sine {
                amplitude,
                frequency,
                centre,
            } => {
                let w = 2.0 * PI * frequency;
                let (s, c) = (sin(w * t), cos(w * t));
                Some(Kinematics {
                    position: centre + amplitude * s,
                    velocity: amplitude * w * c,
                    acceleration: -amplitude * w * w * s,
                    jerk: -amplitude * w * w * w * c,
                })
            }
            Self::ConstantSpeed { speed, start } => Some(Kinematics {
                position: start + speed * t,
                velocity: speed,
                acceleration: 0.0,
                jerk: 0.0,
            }),
        }
    }

    /// Where the axis starts, at rest or on the reference.
    fn initial_state(&self) -> PlantState {
        let (position, speed) = match self {
            Self::Prbs { test_position, .. } => (*test_position, 0.0),
            _ => self
                .reference(0.0)
                .map_or((0.0, 0.0), |k| (k.position, k.velocity)),
        };
        PlantState {
            motor_angle: position,
            motor_speed: speed,
            load_angle: position,
            load_speed: speed,
        }
    }
}

/// One recorded sample (SI units).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ExperimentSample {
    /// t = n t_s \[s\].
    pub time: f64,
    /// Position reference θ* \[rad\] (the test position for the PRBS).
    pub position_ref: f64,
    /// Measured motor angle \[rad\].
    pub position: f64,
    /// Measured motor speed [rad/s].
    pub speed: f64,
    /// Torque applied over this sample (commanded, after saturation) [N·m].
    pub torque_ref: f64,
    /// Measured motor torque [N·m].
    pub torque: f64,
    /// True motor angle \[rad\].
    pub true_position: f64,
    /// True motor speed [rad/s].
    pub true_speed: f64,
}

/// An experiment on plant `P` with feedforward model `L` (`None`: no feedforward).
#[derive(Debug, Clone)]
pub struct Experiment<P, L> {
    plant: P,
    model: Option<L>,
    excitation: Excitation,
    controller: Controller,
    sensor: Sensor,
    sample_time: f64,
    index: u64,
}

impl<P: Plant, L: Load> Experiment<P, L> {
    /// An experiment of `excitation` on `plant` (an `axis` plant, put in its initial state
    /// here), with the cascade controller `gains`, sensors `measurement`, and speed and
    /// torque feedforward from `model` if given (the load torque of the model included:
    /// a friction map read as a load table compensates friction this way).
    ///
    /// # Errors
    /// [`SimError`] for a bad axis, gain, measurement or excitation value.
    pub fn new(
        axis: &Axis,
        gains: ControllerGains,
        measurement: MeasurementConfig,
        excitation: Excitation,
        mut plant: P,
        model: Option<L>,
    ) -> Result<Self, SimError> {
        axis.validate()?;
        excitation.validate()?;
        let controller = Controller::new(
            gains,
            axis.rotor_inertia,
            axis.peak_torque,
            axis.sample_time,
        )?;
        let mut sensor = Sensor::new(measurement, axis.sample_time)?;
        let start = excitation.initial_state();
        plant.set_state(start);
        // The encoder's speed needs a previous count: measure where the axis was one
        // sample before the start.
        let _ = sensor.motion(&PlantState {
            motor_angle: start.motor_angle - start.motor_speed * axis.sample_time,
            ..start
        });
        Ok(Self {
            plant,
            model,
            excitation,
            controller,
            sensor,
            sample_time: axis.sample_time,
            index: 0,
        })
    }

    /// The plant.
    pub fn plant(&self) -> &P {
        &self.plant
    }

    /// Advances one sample (real-time block: no allocation) and returns it.
    pub fn step(&mut self) -> ExperimentSample {
        let h = self.sample_time;
        let t = self.index as f64 * h;
        let state = self.plant.state();
        let (position, speed) = self.sensor.motion(&state);
        let (position_ref, demand) = match &mut self.excitation {
            Excitation::Prbs {
                amplitude,
                sequence,
                position_gain,
                speed_gain,
                test_position,
            } => (
                *test_position,
                *amplitude * sequence.next_sample()
                    - *position_gain * (position - *test_position)
                    - *speed_gain * speed,
            ),
            excitation => {
                let setpoint = excitation.reference(t).unwrap_or(Kinematics::rest(0.0));
                // The torque is held over [t, t + h): feed forward its middle.
                let target = excitation
                    .reference(t + 0.5 * h)
                    .unwrap_or(Kinematics::rest(0.0));
                let model = self.model.as_ref().map(|m| (m, &target));
                let command = self
                    .controller
                    .update(&setpoint, position, speed, model, 0.0);
                (setpoint.position, command.torque)
            }
        };
        let torque = self.plant.step(demand);
        self.index += 1;
        ExperimentSample {
            time: t,
            position_ref,
            position,
            speed,
            torque_ref: torque,
            torque: self.sensor.torque(torque),
            true_position: state.motor_angle,
            true_speed: state.motor_speed,
        }
    }

    /// Runs `samples` samples and records them.
    #[cfg(feature = "alloc")]
    pub fn run(&mut self, samples: usize) -> alloc::vec::Vec<ExperimentSample> {
        (0..samples).map(|_| self.step()).collect()
    }
}
