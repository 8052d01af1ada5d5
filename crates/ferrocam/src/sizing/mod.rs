//! Motor and gear sizing for a point-to-point cycle on a position-dependent load: which
//! motor and gear, how fast the machine can run with them, and what to load into the drive.
//!
//! - [`Motor`], [`TorqueSpeedCurve`], [`Gear`]: the drive, with the efficiency model of
//!   [`Gear`] (motoring and generating) and the load seen through it ([`Reflected`]).
//! - [`CycleProblem`], [`cycle_figures`]: the whole cycle against a motor — RMS with the
//!   dwells and their holding torque ([`cycle_rms`]), peaks, the torque–speed curve, the
//!   verdict; [`operating_points`] for plots.
//! - [`tradeoff`]: cycle time against RMS torque from the time-optimal minimum
//!   ([`time_optimal_minimum`], the one call of [`crate::otg`]) to three times it, with the
//!   constrained optimum of [`crate::optimize::optimize_within`] per degree, the shortest
//!   movement per degree ([`crate::optimize::shortest_duration`]) and the classic laws.
//! - [`optimal_gear_ratio`], [`rate_motors`]: the RMS-optimal gear ratio and a catalogue
//!   ranked for the optimized profile, cheb5 and the modified sine.
//! - [`cam_table`], [`cam_segments`]: the cycle over a virtual master as rows or segments.
//!
//! Loads, strokes and cam slaves are on the load side; torques and speeds are the motor's.
//! The profiles and the torque objective are those of F. Vanbecelaere, N. Van Oosterwyck,
//! S. Derammelaere, A. Cuyt, M. Monte, K. Stockman, "On-line motion profile optimization
//! for reciprocating mechanisms", Mechanism and Machine Theory, 2022,
//! doi:10.1016/j.mechmachtheory.2022.104833 (eq. 6–11, 38); the time-optimal minimum
//! follows A. Bäckström, "Time-Optimal Control by Iterating Forward and Backward in Time",
//! MSc thesis, Department of Automatic Control, Lund University, 2014
//! (ISRN LUTFD2/TFRT--5944--SE), §2.6 without the jerk limit.
//!
//! ```
//! use ferrocam::optimize::OptimizeOptions;
//! use ferrocam::sizing::{CycleProblem, Gear, Motor, optimized_cycle};
//! use ferrocam::torque::LoadTorque;
//! let motor = Motor::new(0.0032, 42.0, 14.0, 314.0)?; // J_r, peak, rated, ω_max
//! let problem = CycleProblem::new(&ferrocam::reference::load(), &ferrocam::reference::cycle(),
//!     &motor, Gear::DIRECT, LoadTorque::Include)?;
//! let (_, figures, within) = optimized_cycle(&problem, &motor, 7, &OptimizeOptions::default())?;
//! assert!(within && figures.verdict.passes());
//! assert!((figures.rms_torque - 11.715).abs() < 1e-3); // over the 300 ms cycle
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
#[cfg(feature = "alloc")]
mod cam;
mod cycle;
#[cfg(feature = "alloc")]
mod selection;
#[cfg(feature = "alloc")]
mod tradeoff;

pub use crate::machine::{CurveError, Gear, MAX_CURVE_POINTS, Motor, Reflected, TorqueSpeedCurve};
#[cfg(feature = "alloc")]
pub use cam::{CamPoint, CamSegment, MAX_CAM_POINTS, SegmentLaw, cam_segments, cam_table};
pub use cycle::{
    CycleFigures, CycleProblem, MovementFigures, OperatingPoint, Verdict, cycle_figures, cycle_rms,
};
#[cfg(feature = "alloc")]
pub use cycle::{MAX_OPERATING_POINTS, operating_points};
#[cfg(feature = "alloc")]
pub use selection::{
    CatalogueMotor, GearChoice, MotorRating, optimal_gear_ratio, rate_motors, smallest_passing,
};
#[cfg(feature = "alloc")]
pub use tradeoff::{
    CLASSIC_LAWS, Law, MAX_STEPS, ParetoPoint, ShortestCycle, Tradeoff, classic_cycle,
    optimized_cycle, time_optimal_minimum, tradeoff,
};

use crate::InvalidValue;
use crate::optimize::{ConstrainedError, OptimizeError};
use crate::otg::OtgError;
use crate::profile::ProfileError;
use crate::torque::TorqueError;

/// Why a sizing computation could not run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SizingError {
    /// A value broke its rule.
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
    /// A profile could not be built.
    #[error(transparent)]
    Profile(#[from] ProfileError),
    /// The torque problem could not be set up or evaluated.
    #[error(transparent)]
    Torque(#[from] TorqueError),
    /// An optimization failed.
    #[error(transparent)]
    Optimize(#[from] OptimizeError),
    /// A constrained optimization failed.
    #[error(transparent)]
    Constrained(#[from] ConstrainedError),
    /// The time-optimal planner rejected the move.
    #[error(transparent)]
    Otg(#[from] OtgError),
}
