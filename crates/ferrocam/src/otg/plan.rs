//! The front door: one function plans every move, whatever the dynamics and the mode.

use super::constant::continuous::ContinuousTrajectory;
#[cfg(feature = "alloc")]
use super::constant::sampled::SampledTrajectory;
use super::trajectory::{Kind, Trajectory, hold};
use super::varying::jerk::{VaryingJerkLimits, VaryingJerkTrajectory};
#[cfg(feature = "alloc")]
use super::varying::sampled::VaryingSampledTrajectory;
use super::varying::trajectory::VaryingTrajectory;
use crate::load::Load;
use crate::otg::{Input, Mode, OtgError};

/// Plans the time-optimal move of `input` (Bäckström 2014, §2.6–§3.7: forward from the
/// start, backward from the goal, joined where they meet).
///
/// The planner follows from the input:
///
/// | load | torque-rate limit | mode | planner |
/// |---|---|---|---|
/// | constant ([`Load::is_constant`]) | yes | continuous | closed-form switching instants, any start state and target speed, allocation-free |
/// | constant | yes | sampled | the sampled construction on the zero-order-hold dynamics |
/// | any | no | continuous | the phase-plane planner, rest to rest |
/// | position-dependent | yes | continuous | the jerk-limited varying planner, rest to rest |
/// | position-dependent, or no limit | any | sampled | the varying planner on the sample grid, rest to rest |
///
/// The result is checked before it is returned: a finite duration, and the end at the
/// target (to 1e-9 of the move's scale for the constant-dynamics planners; the varying ones
/// replay their candidates on the true model while planning).
///
/// # Errors
/// [`OtgError`]: an invalid value or magnitude ([`Input::validate`]), a start outside the
/// limits, a target speed beyond them, a load that cannot be held or carried somewhere on
/// the move (naming the position), a start not at rest where the planner needs one, or
/// what the planner met (each variant names it).
pub fn plan<L: Load>(input: &Input<L>) -> Result<Trajectory<'_, L>, OtgError> {
    input.validate()?;
    let (from, to) = (input.start.position, input.target.position);
    let kind = match (input.load.is_constant(), input.limits.torque_rate) {
        (true, Some(_)) => {
            let axis = input.constant_axis()?;
            match input.mode {
                Mode::Continuous => Kind::Continuous(ContinuousTrajectory::new(
                    &axis,
                    &input.start,
                    &input.target,
                )?),
                #[cfg(feature = "alloc")]
                Mode::Sampled { .. } => {
                    Kind::Sampled(SampledTrajectory::new(&axis, &input.start, &input.target)?)
                }
            }
        }
        (_, rate) => {
            input.check_rest_to_rest()?;
            let base = input.varying_limits();
            let jerk = rate.map(|u| VaryingJerkLimits {
                base,
                torque_rate_min: u.min,
                torque_rate_max: u.max,
            });
            match (jerk, input.mode) {
                (None, Mode::Continuous) => {
                    Kind::Varying(hold(VaryingTrajectory::new(&input.load, &base, from, to)?))
                }
                (Some(jerk), Mode::Continuous) => {
                    Kind::VaryingJerk(VaryingJerkTrajectory::new(&input.load, &jerk, from, to)?)
                }
                #[cfg(feature = "alloc")]
                (None, Mode::Sampled { sample_time }) => {
                    Kind::VaryingSampled(VaryingSampledTrajectory::without_torque_rate_limit(
                        &input.load,
                        &base,
                        from,
                        to,
                        sample_time,
                    )?)
                }
                #[cfg(feature = "alloc")]
                (Some(jerk), Mode::Sampled { sample_time }) => Kind::VaryingSampled(
                    VaryingSampledTrajectory::new(&input.load, &jerk, from, to, sample_time)?,
                ),
            }
        }
    };
    let trajectory = Trajectory { kind, input };
    verify(&trajectory)?;
    Ok(trajectory)
}

/// The checks of [`plan`] on its result.
fn verify<L: Load>(trajectory: &Trajectory<'_, L>) -> Result<(), OtgError> {
    let duration = trajectory.duration();
    if !(duration.is_finite() && duration >= 0.0) {
        return Err(OtgError::Unverified {
            what: "the duration",
            value: duration,
        });
    }
    let input = trajectory.input();
    let l = &input.limits;
    let scale = (input.target.position - input.start.position)
        .abs()
        .max(l.speed.max - l.speed.min)
        .max(l.torque.max - l.torque.min)
        .max(1.0);
    let checked = match &trajectory.kind {
        Kind::Continuous(_) => true,
        #[cfg(feature = "alloc")]
        Kind::Sampled(_) | Kind::VaryingSampled(_) => true,
        _ => false,
    };
    if checked {
        let error = trajectory.final_error()?;
        if error.is_nan() || error > 1e-9 * scale {
            return Err(OtgError::Unverified {
                what: "the distance of the end from the target",
                value: error,
            });
        }
    }
    Ok(())
}

/// The move of a position-dependent load planned as a planner with constant limits must
/// plan it (Ruckig, Reflexxes): with the worst case of the torque limits over the move.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WorstCase {
    /// Duration of the constant-limit plan \[s\].
    pub duration: f64,
    /// With a torque-rate limit: the largest motor torque the true model needs along the
    /// plan, as a fraction of its limit (> 1: the plan is not feasible).
    pub torque_ratio: Option<f64>,
    /// With a torque-rate limit: the same for the torque rate.
    pub torque_rate_ratio: Option<f64>,
}

/// The worst-case constant-limit plan of a rest-to-rest `input` (continuous time): without a
/// torque-rate limit [`worst_case_duration`](crate::otg::worst_case_duration), with one
/// [`worst_case_execution`](crate::otg::worst_case_execution), which also executes the plan on
/// the true model. `None` if the worst case leaves no acceleration.
///
/// # Errors
/// As [`plan`] for the validation of the move.
pub fn worst_case<L: Load>(input: &Input<L>) -> Result<Option<WorstCase>, OtgError> {
    input.validate()?;
    input.check_rest_to_rest()?;
    let base = input.varying_limits();
    let (from, to) = (input.start.position, input.target.position);
    Ok(match input.limits.torque_rate {
        None => super::varying::phase_plane::worst_case_duration(&input.load, &base, from, to)?
            .map(|duration| WorstCase {
                duration,
                torque_ratio: None,
                torque_rate_ratio: None,
            }),
        Some(u) => {
            let jerk = VaryingJerkLimits {
                base,
                torque_rate_min: u.min,
                torque_rate_max: u.max,
            };
            super::varying::jerk::worst_case_execution(&input.load, &jerk, from, to)?.map(|w| {
                WorstCase {
                    duration: w.duration,
                    torque_ratio: Some(w.torque_ratio),
                    torque_rate_ratio: Some(w.torque_rate_ratio),
                }
            })
        }
    })
}
