//! Phase synchronisation through the path-constrained core: the straight line in joint
//! space as a path s ∈ [0, 1] whose constraints are the axes' torque and speed limits
//! ([`joint_line`]), planned by [`plan_path`] (or [`plan_path_rate_limited`] with a
//! torque-rate limit on every axis). Each axis's torque
//! τ_i = (J_i(q_i) Δ_i s̈ + ½ J_i'(q_i) Δ_i² ṡ² + T_l,i(q_i))/G_i bounds (s̈, ṡ²) at every
//! point of the line and the slowest governs there (Bäckström 2014, §1.2, with the
//! position-dependent dynamics of §2.6): without a torque-rate limit this is the
//! time-optimal parameterisation of the line. Every axis's trajectory is
//! q_i(t) = q_i,0 + s(t) Δ_i on the one shared s(t).

use alloc::sync::Arc;

use super::{MultiError, MultiTrajectory, own_duration, verify};
use crate::load::Load;
use crate::otg::path::{
    JointLine, PathError, PathSample, PathTrajectory, Stretch, plan_path, plan_path_rate_limited,
};
use crate::otg::trajectory::Kind;
use crate::otg::varying::phase_plane::check_domain;
use crate::otg::{AxisState, Input, OtgError, Trajectory};

/// The path state of a line's trajectory at a time, on the line's own dynamics.
type SampleFn<L> = fn(&[Input<L>], &PathTrajectory, f64) -> Result<PathSample, PathError<OtgError>>;

/// One axis of a straight line in joint space: the shared path parameter s(t) and the
/// line's axes, to evaluate it on their dynamics.
#[derive(Debug, Clone)]
pub(crate) struct LineProfile<'a, L: Load> {
    path: Arc<PathTrajectory>,
    axes: &'a [Input<L>],
    sample: SampleFn<L>,
}

/// Relative step of the central differences of the load along the axis's move, for the
/// torque rate.
const DERIVATIVE_STEP: f64 = 1e-5;

impl<L: Load> LineProfile<'_, L> {
    /// Duration \[s\].
    pub fn duration(&self) -> f64 {
        self.path.duration()
    }

    /// The path state at `t` \[s\] (clamped to the move), with s̈ from the line's
    /// dynamics where a limit governs.
    fn path_at(&self, t: f64) -> Result<PathSample, OtgError> {
        (self.sample)(self.axes, &self.path, t).map_err(|e| match e {
            PathError::Dynamics { error, .. } => error,
            _ => OtgError::Unverified {
                what: "the path state at the time asked",
                value: t,
            },
        })
    }

    /// The state of the axis of `input` at `t` \[s\] and its torque rate [N·m/s]
    /// (d/dt of its torque along the path; the torque jumps where s̈ does).
    pub fn at(&self, input: &Input<L>, t: f64) -> Result<(AxisState, f64), OtgError> {
        let p = self.path_at(t)?;
        let (from, to) = (input.start.position, input.target.position);
        let delta = to - from;
        let q = from + p.s * delta;
        let (v, a, jerk) = (p.s_dot * delta, p.s_ddot * delta, p.s_dddot * delta);
        let load = &input.load;
        let (jl, djl) = load.inertia(q);
        let inertia = input.inertia + jl;
        let torque = (inertia * a + 0.5 * djl * v * v + load.torque(q)) / input.gear;
        // J'' and T_l' by central differences within the move.
        let h = DERIVATIVE_STEP * delta.abs();
        let (lo, hi) = ((q - h).max(from.min(to)), (q + h).min(from.max(to)));
        let (ddjl, dtl) = if hi > lo {
            (
                (load.inertia(hi).1 - load.inertia(lo).1) / (hi - lo),
                (load.torque(hi) - load.torque(lo)) / (hi - lo),
            )
        } else {
            (0.0, 0.0)
        };
        let rate =
            (inertia * jerk + 2.0 * djl * v * a + 0.5 * ddjl * v * v * v + dtl * v) / input.gear;
        let state = AxisState {
            position: q,
            speed: v,
            torque,
        };
        Ok((state, rate))
    }

    /// The stretches of the path, each with what governs it (the last one lasts to the
    /// end, the smoothing window included).
    pub fn stretches(&self) -> alloc::vec::Vec<Stretch> {
        let mut stretches = self.path.stretches();
        if let Some(last) = stretches.last_mut() {
            last.t.1 = self.path.duration();
        }
        stretches
    }
}

/// The error of a line that failed: the first axis that cannot make its own move alone
/// ([`own_duration`]), named, or else the line's own error.
fn diagnose<L: Load>(inputs: &[Input<L>], error: PathError<OtgError>) -> MultiError {
    inputs
        .iter()
        .enumerate()
        .find_map(|(i, input)| own_duration(input).err().map(MultiError::axis(i)))
        .unwrap_or(MultiError::Line { error })
}

/// [`PathTrajectory::at_on`] on the joint line of `axes`, which hold `N` inputs.
fn sample<L: Load, const N: usize>(
    axes: &[Input<L>],
    path: &PathTrajectory,
    t: f64,
) -> Result<PathSample, PathError<OtgError>> {
    let inputs: &[Input<L>; N] = axes.try_into().map_err(|_| {
        crate::InvalidValue::new("axes of the line", "as many as planned", axes.len() as f64)
    })?;
    path.at_on(&JointLine::checked(inputs), t)
}

/// The phase-synchronised move of `axes` (continuous mode, rest to rest) through the
/// path-constrained core, into `out`.
pub(super) fn plan_line<'a, L: Load>(
    axes: &'a [Input<L>],
    out: &mut MultiTrajectory<'a, L>,
) -> Result<(), MultiError> {
    match axes.len() {
        1 => plan_n::<L, 1>(axes, out),
        2 => plan_n::<L, 2>(axes, out),
        3 => plan_n::<L, 3>(axes, out),
        4 => plan_n::<L, 4>(axes, out),
        5 => plan_n::<L, 5>(axes, out),
        6 => plan_n::<L, 6>(axes, out),
        7 => plan_n::<L, 7>(axes, out),
        8 => plan_n::<L, 8>(axes, out),
        count => Err(MultiError::TooManyAxes {
            count,
            max: super::MAX_AXES,
        }),
    }
}

/// [`plan_line`] of `N` axes.
fn plan_n<'a, L: Load, const N: usize>(
    axes: &'a [Input<L>],
    out: &mut MultiTrajectory<'a, L>,
) -> Result<(), MultiError> {
    let inputs: &'a [Input<L>; N] = axes.try_into().map_err(|_| MultiError::TooManyAxes {
        count: axes.len(),
        max: N,
    })?;
    let limited = inputs
        .iter()
        .filter(|i| i.limits.torque_rate.is_some())
        .count();
    if limited != 0 && limited != N {
        return Err(MultiError::Unsupported {
            what: "phase synchronisation with a torque-rate limit on some axes only",
        });
    }
    // Each axis checked alone, so that an error names it: at rest at both ends, its move
    // within its load's domain. Whether each can make its move on its load is what the line
    // finds out: should the line fail, each axis's own plan names the one that cannot
    // ([`diagnose`]). The axes' own durations are planned only when asked for
    // ([`MultiTrajectory::axis_durations`]).
    for (i, input) in inputs.iter().enumerate() {
        let axis = MultiError::axis(i);
        input.check_rest_to_rest().map_err(&axis)?;
        check_domain(&input.load, input.start.position, input.target.position).map_err(&axis)?;
    }
    let line = JointLine::checked(inputs);
    let path = if limited == 0 {
        plan_path(&line)
    } else {
        plan_path_rate_limited(&line)
    }
    .map_err(|error| diagnose(inputs, error))?;
    let path = Arc::new(path);
    out.duration = path.duration();
    out.continuous_duration = out.duration;
    for (i, input) in inputs.iter().enumerate() {
        let traj = out.axes[i].insert(Trajectory {
            kind: Kind::Line(LineProfile {
                path: Arc::clone(&path),
                axes,
                sample: sample::<L, N>,
            }),
            input,
        });
        verify(traj).map_err(MultiError::axis(i))?;
    }
    Ok(())
}
