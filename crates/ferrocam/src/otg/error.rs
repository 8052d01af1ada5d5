//! Why a time-optimal trajectory cannot be planned: one error type for every planner.
//!
//! Equation numbers are those of A. Bäckström, "Time-Optimal Control by Iterating Forward
//! and Backward in Time", MSc thesis, Department of Automatic Control, Lund University,
//! 2014 (ISRN LUTFD2/TFRT--5944--SE).

use crate::error::{InvalidValue, Readable};

/// Why a time-optimal trajectory cannot be planned.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum OtgError {
    /// A parameter broke its rule (not finite, not positive, eq. 2.34 of Bäckström (2014)).
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
    /// A start value lies outside its limits.
    #[error("start {name} must be within [{min}, {max}] {unit}, got {value}")]
    StartOutsideLimits {
        /// `torque` or `speed`.
        name: &'static str,
        /// Unit of the value.
        unit: &'static str,
        /// The start value.
        value: f64,
        /// Lower limit.
        min: f64,
        /// Upper limit.
        max: f64,
    },
    /// The target speed lies outside the speed limits.
    #[error("target speed must be within [{min}, {max}] rad/s, got {speed}")]
    TargetSpeedUnreachable {
        /// Target speed [rad/s].
        speed: f64,
        /// Lower speed limit [rad/s].
        min: f64,
        /// Upper speed limit [rad/s].
        max: f64,
    },
    /// The torque limits cannot hold the load at rest at `theta`.
    #[error(
        "at theta = {theta} rad the holding torque T_l/G = {} N·m lies outside the torque limits [{min}, {max}] N·m",
        Readable(*hold)
    )]
    NotHoldable {
        /// Position \[rad\].
        theta: f64,
        /// Holding torque there [N·m].
        hold: f64,
        /// Lower torque limit [N·m].
        min: f64,
        /// Upper torque limit [N·m].
        max: f64,
    },
    /// The total inertia is not positive at `theta`.
    #[error("at theta = {theta} rad the total inertia is {inertia} kg·m², it must be > 0")]
    NonPositiveInertia {
        /// Position \[rad\].
        theta: f64,
        /// Total inertia there [kg·m²].
        inertia: f64,
    },
    /// The load model does not cover the motion or is not finite there (names the position).
    #[error(transparent)]
    Load(#[from] crate::load::LoadError),
    /// The jerk-limited varying-dynamics plan would pass the speed limit, and its braking
    /// would have to start before a cruise at the speed limit is reached (not constructed).
    #[error(
        "the jerk-limited plan under varying dynamics would reach {speed} rad/s, above the speed limit {limit} rad/s, and must brake before it can cruise there (not supported)"
    )]
    VaryingCruise {
        /// Peak speed of the plan without cruise [rad/s].
        speed: f64,
        /// The speed limit [rad/s].
        limit: f64,
    },
    /// The varying-dynamics plan would pass the speed limit in either direction (the
    /// fastest point found, forward or backward, and no admissible plan was found).
    #[error(
        "at theta = {theta} rad the varying-dynamics plan would move at {speed} rad/s, beyond the speed limit of {limit} rad/s in that direction"
    )]
    SpeedLimitBroken {
        /// Position \[rad\].
        theta: f64,
        /// Speed there [rad/s] (negative: moving towards smaller θ).
        speed: f64,
        /// The magnitude of the limit broken [rad/s]: `speed_max` for a positive `speed`,
        /// −`speed_min` for a negative one.
        limit: f64,
    },
    /// The jerk-limited plan under varying dynamics has no root of its switch: the
    /// stopping position jumps over the goal at the switch instant `switch`, because the
    /// landing stalls on the way (a dip of the speed to zero on a lobed load) for the
    /// earlier switches; the single-switch structure has no plan there.
    #[error(
        "the jerk-limited plan under varying dynamics stops at theta = {stop} rad for the switch at {switch} s and jumps over the goal there (the landing stalls on the way): no single-switch plan"
    )]
    StopJumps {
        /// Switch instant t₁ \[s\].
        switch: f64,
        /// Stopping position for that switch \[rad\].
        stop: f64,
    },
    /// The jerk-limited plan under varying dynamics cannot enter its cruise at the speed
    /// limit: the peak speed of the sync phase (where the falling torque stops the
    /// acceleration) jumps over the limit at the switch instant `switch` instead of
    /// crossing it, because the acceleration of the sync phase reaches zero on different
    /// humps of a lobed load for the switches on either side; no single-switch plan enters
    /// the cruise there.
    #[error(
        "the jerk-limited plan under varying dynamics cannot enter the cruise at the speed limit {limit} rad/s: for the switch at {switch} s its sync phase peaks at {speed} rad/s, jumping over the limit there"
    )]
    CruiseEntryJumps {
        /// Switch instant t₁ \[s\].
        switch: f64,
        /// Peak speed of the sync phase for that switch [rad/s] (negative for a move to
        /// smaller θ).
        speed: f64,
        /// The magnitude of the speed limit of the move's direction [rad/s].
        limit: f64,
    },
    /// Cruising at the speed limit would need a torque or torque rate beyond the limits.
    #[error(
        "at theta = {theta} rad the cruise at the speed limit needs torque {torque} N·m and torque rate {torque_rate} N·m/s, beyond the limits"
    )]
    CruiseInfeasible {
        /// Position \[rad\].
        theta: f64,
        /// Torque that holds the speed limit there [N·m].
        torque: f64,
        /// Its rate along the cruise [N·m/s].
        torque_rate: f64,
    },
    /// A limit or distance whose magnitude leaves the range in which the planners'
    /// arithmetic keeps its digits.
    #[error(
        "{name} = {} {unit} lies outside the range the planner computes exactly ({}…{} in magnitude): rescale the units or change the limits",
        Readable(*value),
        Readable(crate::otg::MIN_MAGNITUDE),
        Readable(crate::otg::MAX_MAGNITUDE)
    )]
    Magnitude {
        /// What (`speed_max`, `acceleration G·torque_max/J`, `distance`, …).
        name: &'static str,
        /// Its unit.
        unit: &'static str,
        /// The value.
        value: f64,
    },
    /// The planner for this case moves from rest to rest only (position-dependent loads, or
    /// no torque-rate limit), and the start or target is not at rest.
    #[error(
        "this planner moves from rest to rest (a position-dependent load or no torque-rate limit): {name} must be {} (at rest, holding the load), got {}",
        Readable(*required),
        Readable(*value)
    )]
    NotRestToRest {
        /// `start speed`, `start torque` or `target speed`.
        name: &'static str,
        /// The value given.
        value: f64,
        /// The value at rest.
        required: f64,
    },
    /// Sampling the trajectory would take more samples than allowed.
    #[error(
        "the trajectory lasts {} s: {} samples at {} s, more than the {limit} samples allowed (use a larger sample time or a shorter move)",
        Readable(*duration),
        Readable(*samples),
        Readable(*sample_time)
    )]
    TooManySamples {
        /// Duration \[s\].
        duration: f64,
        /// Sample time \[s\].
        sample_time: f64,
        /// Samples it would take.
        samples: f64,
        /// The most allowed.
        limit: usize,
    },
    /// A planned trajectory failed its final check (not finite, or not at the target).
    #[error(
        "the planned trajectory failed its check: {what} is {} (a defect; please report the case)",
        Readable(*value)
    )]
    Unverified {
        /// What was checked.
        what: &'static str,
        /// The value found.
        value: f64,
    },
    /// An adaptive integration of the model stalled (its step size collapsed): the model is
    /// not finite or too stiff where it stood.
    #[error(transparent)]
    Integration(#[from] crate::numerics::StepCollapsed),
    /// No forward/backward match was found (a defect; please report the case).
    #[error("no forward/backward match found for this case")]
    NoPlan,
    /// The sampled search used up its work bound before it found a patch (fine grids:
    /// every tail it tries costs one step per sample).
    #[error(
        "the sampled search stopped after {work} sample steps without a patch for this move of at least {samples} samples: use a larger sample time or continuous mode"
    )]
    SampledSearchExhausted {
        /// The shortest length it tried \[samples\].
        samples: usize,
        /// Its work bound \[sample steps\].
        work: usize,
    },
    /// A jerk-limited varying planner spent its budget of load evaluations without a plan
    /// (a small torque-rate limit against a large, quickly varying load makes every trial
    /// integration long).
    #[error(
        "the varying-dynamics planner stopped after {evaluations} load evaluations without a plan: raise the torque-rate limit, shorten the move, or plan without a torque-rate limit"
    )]
    WorkExhausted {
        /// Its work bound \[load evaluations\].
        evaluations: usize,
    },
    /// The sampled construction found no crossing of the forward and braking paths in the
    /// lengths it searches (this does not prove that no sampled trajectory exists).
    #[error("the sampled forward/backward construction found no patch for this case")]
    NoSampledPatch,
}
