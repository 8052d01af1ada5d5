//! The servo-axis simulator: plants (two-mass eq. 1, one-mass eq. 9, optionally with
//! friction), measurement realism, the point-to-point cycle sequencer of §4.2 and the closed
//! loop that ties them to the cascade controller of [`crate::control`]; and the
//! identification experiments ([`Experiment`]: PRBS, sine, constant speed) that
//! [`crate::identify`] works on.
//!
//! A [`Simulation`] advances one controller sample per [`Simulation::step`] without
//! allocating; [`Simulation::run_cycles`] (feature `alloc`) records a whole trace.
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
//! let trace = sim.run_cycles(1);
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
pub use plant::{MAX_PHASE_PER_SUBSTEP, OneMass, Plant, PlantState, TwoMass};
pub use prbs::{MAX_PRBS_BITS, MIN_PRBS_BITS, Prbs};
pub use sensor::{MeasurementConfig, Sensor, SplitMix64};
pub use sequencer::{
    EstimationTiming, EventTime, Flags, Sequencer, Tick, check_slowdown, phase_name,
};
pub use simulation::{EstimationSettings, Sample, Simulation, SimulationConfig};
#[cfg(feature = "alloc")]
pub use simulation::{MovementSummary, summarize};

use crate::error::InvalidValue;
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
