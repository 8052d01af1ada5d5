//! # ferrocam
//!
//! Motion for servo axes whose dynamics change with position: energy-optimal Chebyshev
//! point-to-point profiles, on-line inertia estimation, and time-optimal trajectories under
//! position-dependent inertia and load torque.
//!
//! All quantities are SI inside the library: rad, s, N·m, kg·m². The library does no file or
//! terminal I/O; the `ferrocam` binary (crate `ferrocam-cli`) does.
//!
//! ## Features
//!
//! - `std` (default): float functions from the standard library, `std::error::Error`.
//! - `alloc`: heap-backed batch APIs (tables, whole trajectories, simulations).
//! - `libm`: float functions from the pure-Rust `libm` crate, for `no_std` targets.
//!
//! The real-time blocks (profile evaluation, estimator, controller, trajectory steps) need
//! neither `std` nor `alloc`.
#![cfg_attr(not(test), no_std)]
#![forbid(unsafe_code)]
#![warn(missing_docs)]

#[cfg(feature = "alloc")]
extern crate alloc;
#[cfg(feature = "std")]
extern crate std;

pub mod control;
pub mod error;
pub mod estimate;
pub mod freq;
pub mod identify;
pub mod load;
pub mod math;
pub mod numerics;
pub mod optimize;
pub mod otg;
pub mod profile;
pub mod torque;

pub use error::InvalidValue;
pub mod machine;
pub mod reference;
pub mod robot;
pub mod sim;
pub mod sizing;
