//! The servo-axis simulator: plants (two-mass eq. 1, one-mass eq. 9), measurement realism,
//! the point-to-point cycle sequencer of §4.2 and the closed loop that ties them to the
//! cascade controller of [`crate::control`].
//!
//! A [`Simulation`] advances one controller sample per [`Simulation::step`] without
//! allocating; [`Simulation::run_cycles`] (feature `alloc`) records a whole trace.
//!
//! ```
//! use ferrocam::sim::{Movement, OneMass, Simulation, SimulationConfig};
//! use ferrocam::reference;
//!
//! /// The quintic rest-to-rest law φ = (15x − 10x³ + 3x⁵)/8 and its mirror image.
//! struct Quintic(f64);
//! impl Movement for Quintic {
//!     fn scaled(&self, x: f64) -> [f64; 3] {
//!         let x2 = x * x;
//!         let s = self.0;
//!         [s * (15.0 * x - 10.0 * x * x2 + 3.0 * x * x2 * x2) / 8.0,
//!          s * (15.0 - 30.0 * x2 + 15.0 * x2 * x2) / 8.0,
//!          s * (-60.0 * x + 60.0 * x * x2) / 8.0]
//!     }
//! }
//!
//! let config = SimulationConfig::reference();
//! let plant = OneMass::new(&config.axis, reference::load(), reference::STROKE)?;
//! let mut sim = Simulation::new(config, plant, reference::load(), Quintic(1.0), Quintic(-1.0))?;
//! let trace = sim.run_cycles(1);
//! assert_eq!(trace.len(), 1200); // 300 ms at 0.25 ms
//! # Ok::<(), ferrocam::sim::SimError>(())
//! ```

mod payload;
mod plant;
mod sensor;
mod sequencer;
mod simulation;

pub use payload::Payload;
pub use plant::{MAX_PHASE_PER_SUBSTEP, OneMass, Plant, PlantState, TwoMass};
pub use sensor::{MeasurementConfig, Sensor, SplitMix64};
pub use sequencer::{
    EstimationTiming, EventTime, Flags, Movement, Phase, Sequencer, Tick, phase_name,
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
    /// The controller or the injection is unusable (unstable loop, non-integer window).
    #[error(transparent)]
    Freq(#[from] FreqError),
    /// A duration does not fit into the phase it must lie in.
    #[error("{what} ({duration} s) does not fit into {phase} ({available} s)")]
    DoesNotFit {
        /// What does not fit.
        what: &'static str,
        /// Its duration or offset [s].
        duration: f64,
        /// The phase.
        phase: &'static str,
        /// The phase's duration [s].
        available: f64,
    },
}
