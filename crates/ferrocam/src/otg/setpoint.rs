//! The control-loop block: one call per sample time, in the manner of Ruckig's `update`.

use super::constant::axis::OtgAxis;
use super::constant::continuous::ContinuousTrajectory;
use crate::load::ConstantLoad;
use crate::otg::{AxisState, Input, OtgError, OtgTarget};

/// One output of [`SetpointGenerator::update`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Setpoint {
    /// The state to command for this sample.
    pub state: AxisState,
    /// Torque rate [N·m/s] of the trajectory at this sample.
    pub torque_rate: f64,
    /// Whether the target has been reached.
    pub finished: bool,
}

/// Time-optimal setpoints for a control loop: each [`update`](Self::update) returns the
/// next sample of the continuous time-optimal trajectory to the target, and plans anew from
/// the current setpoint when the target changes (on-line replanning from a moving state).
/// Fixed-size, allocation-free, `no_std`.
///
/// ```
/// use ferrocam::load::ConstantLoad;
/// use ferrocam::otg::{AxisState, Input, Limits, Mode, OtgTarget, SetpointGenerator, plan};
/// // J = 0.1 kg·m², G = 33, |u| ≤ 100 N·m/s, |τ| ≤ 0.5 N·m, |ω| ≤ 2 rad/s, 0 → 0.05 rad.
/// let input = Input {
///     load: ConstantLoad::new(0.1)?,
///     inertia: 0.0,
///     gear: 33.0,
///     start: AxisState::default(),
///     target: OtgTarget { position: 0.05, speed: 0.0 },
///     limits: Limits::symmetric(Some(100.0), 0.5, 2.0),
///     mode: Mode::Continuous,
/// };
/// // One update every 0.4 ms.
/// let mut otg = SetpointGenerator::from_input(&input, 4e-4)?;
/// let mut cycles = 0;
/// while !otg.update(&input.target)?.finished {
///     cycles += 1;
/// }
/// // The samples of the trajectory `plan` gives for the same move: 42.12 ms at 0.4 ms, the
/// // 106th sample on the target.
/// let duration = plan(&input)?.duration();
/// assert_eq!(cycles + 1, (duration / 4e-4).ceil() as usize);
/// assert_eq!(cycles, 105);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug, Clone)]
pub struct SetpointGenerator {
    axis: OtgAxis,
    state: AxisState,
    target: Option<OtgTarget>,
    trajectory: Option<ContinuousTrajectory>,
    time: f64,
}

impl SetpointGenerator {
    /// A generator for `axis` whose current setpoint is `start`.
    #[must_use]
    pub fn new(axis: &OtgAxis, start: AxisState) -> Self {
        Self {
            axis: *axis,
            state: start,
            target: None,
            trajectory: None,
            time: 0.0,
        }
    }

    /// A generator for the axis and limits of `input` (a constant load with a torque-rate
    /// limit; its mode and target are not used: each [`update`](Self::update) gives the
    /// target), one update every `sample_time` h \[s\], whose current setpoint is
    /// `input.start`. The trajectories are those [`plan`](crate::otg::plan) gives in
    /// continuous mode.
    ///
    /// # Errors
    /// As [`Input::validate`]; [`OtgError::Invalid`] without a torque-rate limit or if h is
    /// not > 0, and if the torque limits do not hold the load.
    pub fn from_input(input: &Input<ConstantLoad>, sample_time: f64) -> Result<Self, OtgError> {
        input.validate()?;
        let axis = input.constant_axis_sampled(sample_time)?;
        Ok(Self::new(&axis, input.start))
    }

    /// Sets the current state (e.g. a measured one); the next update plans from it.
    pub fn reset(&mut self, state: AxisState) {
        self.state = state;
        self.trajectory = None;
    }

    /// The current setpoint.
    #[must_use]
    pub fn state(&self) -> &AxisState {
        &self.state
    }

    /// The trajectory being followed, if any.
    #[must_use]
    pub fn trajectory(&self) -> Option<&ContinuousTrajectory> {
        self.trajectory.as_ref()
    }

    /// Advances one sample time towards `target` and returns the new setpoint. Plans a new
    /// time-optimal trajectory from the current setpoint if `target` differs from the last
    /// one or after [`reset`](Self::reset).
    ///
    /// # Errors
    /// [`OtgError`] if the target is unreachable or the current state lies outside the
    /// limits; the generator then keeps its state.
    pub fn update(&mut self, target: &OtgTarget) -> Result<Setpoint, OtgError> {
        if self.trajectory.is_none() || self.target != Some(*target) {
            self.trajectory = Some(ContinuousTrajectory::new(&self.axis, &self.state, target)?);
            self.target = Some(*target);
            self.time = 0.0;
        }
        let Some(trajectory) = &self.trajectory else {
            return Err(OtgError::NoPlan);
        };
        self.time += self.axis.sample_time();
        let (state, torque_rate) = trajectory.at(self.time);
        self.state = state;
        Ok(Setpoint {
            state,
            torque_rate,
            finished: self.time >= trajectory.duration(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    /// A measured state that must cross the speed limit (1.99 rad/s with full torque on the
    /// reference axis of Bäckström (2014), §4.6) is no error: the generator brakes back inside the limit, as Ruckig does,
    /// and reaches the target. The speed exceeds 2 rad/s only during the brake, and never the
    /// brake's peak 1.99 + a²/(2 j) = 2.4025 rad/s.
    #[test]
    fn brakes_from_a_state_that_must_cross_the_speed_limit() {
        let axis = OtgAxis::reference();
        let mut otg = SetpointGenerator::new(&axis, AxisState::default());
        otg.reset(AxisState {
            position: 0.0,
            speed: 1.99,
            torque: 0.5,
        });
        let target = OtgTarget {
            position: 0.05,
            speed: 0.0,
        };
        // Peak speed of the brake: start speed + a²/(2 j), a = 165 rad/s², j = 33 000 rad/s³.
        let peak = 1.99 + 165.0 * 165.0 / (2.0 * 33_000.0);
        let (mut top, mut over_after_brake) = (0.0_f64, false);
        let mut back_inside = false;
        for _ in 0..10_000 {
            let s = otg.update(&target).unwrap();
            top = top.max(s.state.speed);
            if s.state.speed <= 2.0 && s.state.torque < 0.0 {
                back_inside = true;
            } else if back_inside && s.state.speed > 2.0 + 1e-12 {
                over_after_brake = true;
            }
            if s.finished {
                assert!((s.state.position - 0.05).abs() < 1e-12 && s.state.speed.abs() < 1e-12);
                break;
            }
        }
        assert!(otg.trajectory().is_some_and(|t| t.duration() > 0.0));
        assert!(top > 2.0 && top <= peak + 1e-12, "{top} {peak}");
        assert!(back_inside && !over_after_brake);
    }
}
