//! The control-loop block: one call per sample time, in the manner of Ruckig's `update`.

use super::axis::{AxisState, OtgAxis, OtgError, OtgTarget};
use super::continuous::ContinuousTrajectory;

/// One output of [`OnlineGenerator::update`].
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
/// use ferrocam::otg::{AxisState, OnlineGenerator, OtgAxis, OtgTarget};
/// let axis = OtgAxis::reference();
/// let mut otg = OnlineGenerator::new(&axis, AxisState::default());
/// let target = OtgTarget { position: 0.05, speed: 0.0 };
/// let mut cycles = 0;
/// while !otg.update(&target)?.finished {
///     cycles += 1;
/// }
/// assert_eq!(cycles, 105); // 42.12 ms at 0.4 ms: the 106th sample is on the target
/// # Ok::<(), ferrocam::otg::OtgError>(())
/// ```
#[derive(Debug, Clone)]
pub struct OnlineGenerator {
    axis: OtgAxis,
    state: AxisState,
    target: Option<OtgTarget>,
    trajectory: Option<ContinuousTrajectory>,
    time: f64,
}

impl OnlineGenerator {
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
