//! The servo-axis simulator: plants (two-mass eq. 1, one-mass eq. 9, optionally with
//! friction), measurement realism, the point-to-point cycle sequencer of §4.2 and the closed
//! loop that ties them to the cascade controller of [`crate::control`]; and the
//! identification experiments ([`Experiment`]: PRBS, sine, constant speed) that
//! [`crate::identify`] works on.
//!
//! A [`Simulation`] advances one controller sample per [`Simulation::step`] without
//! allocating; [`Simulation::run_cycles`] (feature `alloc`) records a whole trace.
//!
//! Reference: F. Vanbecelaere, N. Van Oosterwyck, S. Derammelaere, A. Cuyt, M. Monte,
//! K. Stockman, "On-line motion profile optimization for reciprocating mechanisms",
//! Mechanism and Machine Theory, 2022, doi:10.1016/j.mechmachtheory.2022.104833
//! ("Vanbecelaere et al. 2022"; equation, section and figure numbers are theirs).
//!
//! ```
//! use ferrocam::profile::{Chebyshev, Direction};
//! use ferrocam::reference;
//! use ferrocam::sim::{OneMass, Simulation, SimulationConfig};
//!
//! let config = reference::simulation();
//! let plant = OneMass::new(&config.axis, reference::load(), reference::STROKE)?;
//! let (forward, backward) = (
//!     Chebyshev::cheb5(Direction::Forward),
//!     Chebyshev::cheb5(Direction::Backward),
//! );
//! let mut sim = Simulation::new(config, plant, reference::load(), forward, backward)?;
//! let trace = sim.run_cycles(1)?;
//! assert_eq!(trace.len(), 1200); // 300 ms at 0.25 ms
//! # Ok::<(), ferrocam::sim::SimError>(())
//! ```

#[cfg(feature = "alloc")]
mod adaptive;
mod experiment;
mod friction;
mod payload;
mod plant;
mod prbs;
mod sensor;
mod sequencer;
mod simulation;

pub use crate::profile::Phase;
#[cfg(feature = "alloc")]
pub use adaptive::{
    AdaptiveError, AdaptiveRun, AdaptiveSettings, Cause, CycleRecord, Feedforward, OfflineRun,
    Reduction, Rejection, Trigger, Update, offline_comparison, run_adaptive,
};
pub use experiment::{Excitation, Experiment, ExperimentSample};
pub use friction::Friction;
pub use payload::Payload;
pub use plant::{MAX_PHASE_PER_SUBSTEP, MAX_SUBSTEPS, OneMass, Plant, PlantState, TwoMass};
pub use prbs::{MAX_PRBS_BITS, MIN_PRBS_BITS, Prbs};
pub use sensor::{MeasurementConfig, Sensor, SplitMix64};
pub use sequencer::{
    EstimationTiming, EventTime, Flags, MAX_SLOWDOWN, Sequencer, Tick, check_slowdown, phase_name,
};
pub use simulation::{
    EstimationSettings, MAX_RUN_SAMPLES, MAX_RUN_SUBSTEPS, Sample, Simulation, SimulationConfig,
    divergence,
};
#[cfg(feature = "alloc")]
pub use simulation::{MovementSummary, summarize};

use crate::error::{Approx, InvalidValue, Readable};
use crate::freq::FreqError;
use crate::load::LoadError;

/// Why a simulation was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SimError {
    /// A parameter broke its rule.
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
    /// The load cannot carry the motion.
    #[error(transparent)]
    Load(#[from] LoadError),
    /// The controller is unusable (unstable loop).
    #[error(transparent)]
    Freq(#[from] FreqError),
    /// The injection's frequency gives no whole SDFT window on the sample grid.
    #[error(transparent)]
    Window(#[from] crate::estimate::TrackingWindowError),
    /// The run would record more samples than [`MAX_RUN_SAMPLES`].
    #[error(
        "the run would take {} samples, more than the {limit} a run may have (at t_s = {sample_time} s: {} s of machine time); use fewer cycles, shorter movement, rest or settling times, a smaller slow-down, or a longer sample time",
        Approx(*samples),
        Approx(*limit as f64 * *sample_time)
    )]
    TooLong {
        /// The samples the run would take (an upper bound; may be infinite).
        samples: f64,
        /// [`MAX_RUN_SAMPLES`].
        limit: u64,
        /// The sample time \[s\].
        sample_time: f64,
    },
    /// The run would integrate more RK4 sub-steps than [`MAX_RUN_SUBSTEPS`].
    #[error(
        "the run would integrate {} RK4 sub-steps ({per_sample} per sample for the two-mass coupling), more than the {limit} a run may take; use fewer or shorter cycles, a softer coupling (stiffness), or the one-mass plant",
        Approx(*substeps)
    )]
    TooMuchWork {
        /// Sub-steps the run would take.
        substeps: f64,
        /// Sub-steps per sample.
        per_sample: u32,
        /// [`MAX_RUN_SUBSTEPS`].
        limit: u64,
    },
    /// The two-mass coupling is so stiff or so damped (or the rotor so light) that
    /// resolving its fastest mode would take more than [`MAX_SUBSTEPS`] RK4 sub-steps per
    /// sample.
    #[error(
        "the coupling's fastest mode (stiffness k and damping b on 1/J_r + 1/J_l,min) at {} rad/s needs {} RK4 sub-steps per sample of {sample_time} s, more than the {limit} allowed (rate x sample time <= {}); use a softer or less damped coupling, a heavier rotor, a shorter sample time, or the one-mass plant for a rigid coupling",
        Approx(*resonance),
        Approx(*substeps),
        Approx(f64::from(*limit) * MAX_PHASE_PER_SUBSTEP)
    )]
    TooStiff {
        /// The fastest mode's rate |λ|max \[1/s\].
        resonance: f64,
        /// The sub-steps it would need per sample.
        substeps: f64,
        /// The sample time \[s\].
        sample_time: f64,
        /// [`MAX_SUBSTEPS`].
        limit: u32,
    },
    /// The simulated state or torque stopped being a finite number.
    #[error(
        "the simulation diverged at t = {} s ({what} = {}): the loop is numerically unstable for these values; check the axis, the gains and the load",
        Readable(*time),
        Readable(*value)
    )]
    Diverged {
        /// When \[s\].
        time: f64,
        /// Which quantity.
        what: &'static str,
        /// Its value.
        value: f64,
    },
    /// A duration does not fit into the phase it must lie in.
    #[error("{what} ({duration} s) does not fit into {phase} ({available} s)")]
    DoesNotFit {
        /// What does not fit.
        what: &'static str,
        /// Its duration or offset \[s\].
        duration: f64,
        /// The phase.
        phase: &'static str,
        /// The phase's duration \[s\].
        available: f64,
    },
}
