//! The start and target states of a move.

/// The state of the axis: position θ \[rad\], speed ω [rad/s], motor torque τ [N·m].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct AxisState {
    /// Position θ \[rad\].
    pub position: f64,
    /// Speed ω [rad/s].
    pub speed: f64,
    /// Motor torque τ [N·m].
    pub torque: f64,
}

/// Where the trajectory ends: position θ_f \[rad\] and speed ω_f [rad/s], with zero
/// acceleration, i.e. the holding torque τ_f = T_l/G (τ_f = 0 without load torque).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct OtgTarget {
    /// Target position θ_f \[rad\].
    pub position: f64,
    /// Target speed ω_f [rad/s].
    pub speed: f64,
}

/// The state of a trajectory at one instant: a sample of a sampled trajectory, or any
/// point of a continuous one.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Sample {
    /// Time from the start \[s\].
    pub time: f64,
    /// Torque rate u held from this sample to the next [N·m/s] (0 on the last sample).
    pub torque_rate: f64,
    /// Motor torque τ [N·m].
    pub torque: f64,
    /// Position θ \[rad\].
    pub position: f64,
    /// Speed ω [rad/s].
    pub speed: f64,
}

/// The most samples [`Trajectory::samples`](crate::otg::Trajectory::samples) returns (40 bytes each).
#[cfg(feature = "alloc")]
pub const MAX_SAMPLES: usize = 2_000_000;

/// ⌈`duration`/`sample_time`⌉, the sample intervals of a trajectory on a grid, if the
/// samples (one more) stay within [`MAX_SAMPLES`]: every sampled planner and
/// [`Trajectory::samples`](crate::otg::Trajectory::samples) check this before allocating.
#[cfg(feature = "alloc")]
pub(crate) fn sample_intervals(
    duration: f64,
    sample_time: f64,
) -> Result<usize, crate::otg::OtgError> {
    let intervals = crate::math::ceil(duration / sample_time);
    if intervals.is_nan() || intervals >= MAX_SAMPLES as f64 {
        return Err(crate::otg::OtgError::TooManySamples {
            duration,
            sample_time,
            samples: intervals + 1.0,
            limit: MAX_SAMPLES,
        });
    }
    Ok(intervals as usize)
}
