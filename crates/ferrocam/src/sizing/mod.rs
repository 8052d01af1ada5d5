//! Motor and gear sizing for a point-to-point cycle on a position-dependent load.
//!
//! - [`Motor`], [`TorqueSpeedCurve`], [`Gear`]: the drive, with the efficiency model of
//!   [`Gear`] (motoring and generating) and the load seen through it ([`Reflected`]).
mod gear;
mod motor;

pub use gear::{Gear, Reflected};
pub use motor::{MAX_CURVE_POINTS, Motor, TorqueSpeedCurve};
