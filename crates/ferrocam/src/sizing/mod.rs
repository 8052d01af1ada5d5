//! Motor and gear sizing for a point-to-point cycle on a position-dependent load.
//!
//! - [`Motor`], [`TorqueSpeedCurve`], [`Gear`]: the drive, with the efficiency model of
//!   [`Gear`] (motoring and generating) and the load seen through it ([`Reflected`]).
#[cfg(feature = "alloc")]
mod cam;
mod cycle;
mod gear;
mod motor;
#[cfg(feature = "alloc")]
mod selection;
#[cfg(feature = "alloc")]
mod tradeoff;

#[cfg(feature = "alloc")]
pub use cam::{CamPoint, CamSegment, MAX_CAM_POINTS, SegmentLaw, cam_segments, cam_table};
pub use cycle::{
    CycleFigures, CycleProblem, MovementFigures, OperatingPoint, Verdict, cycle_figures, cycle_rms,
};
#[cfg(feature = "alloc")]
pub use cycle::{MAX_OPERATING_POINTS, operating_points};
pub use gear::{Gear, Reflected};
pub use motor::{CurveError, MAX_CURVE_POINTS, Motor, TorqueSpeedCurve};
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
