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
//!
//! ## Example
//!
//! A time-optimal move through the one entry point of the planners, [`otg::plan`]: an
//! axis of J = 0.1 kg·m² behind a gear of 33 with |u| ≤ 100 N·m/s, |τ| ≤ 0.5 N·m and
//! |ω| ≤ 2 rad/s, from rest to 0.05 rad at rest, in continuous time and on a 0.4 ms grid
//! (the case of A. Bäckström, "Time-Optimal Control by Iterating Forward and Backward in
//! Time", MSc thesis, Lund University, 2014, Fig. 4.31):
//!
//! ```
//! use ferrocam::load::ConstantLoad;
//! use ferrocam::otg::{AxisState, Input, Limits, Mode, OtgTarget, plan};
//! let mut input = Input {
//!     load: ConstantLoad::new(0.1)?,
//!     inertia: 0.0,
//!     gear: 33.0,
//!     start: AxisState::default(),
//!     target: OtgTarget { position: 0.05, speed: 0.0 },
//!     limits: Limits::symmetric(Some(100.0), 0.5, 2.0),
//!     mode: Mode::Continuous,
//! };
//! let traj = plan(&input)?;
//! assert!((traj.duration() - 0.042_121_21).abs() < 1e-8); // d/v + v/a + a/j
//! assert_eq!(traj.phases().count(), 7);
//! input.mode = Mode::Sampled { sample_time: 4e-4 };
//! assert_eq!(plan(&input)?.samples(4e-4)?.len(), 107); // 106 samples of 0.4 ms, and t = 0
//! # Ok::<(), Box<dyn std::error::Error>>(())
//! ```
//!
//! Any [`load::Load`] in place of the constant load plans the move under position-dependent
//! inertia and load torque (rest to rest); [`otg`] lists which planner serves which input.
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

/// The Rust examples of the repository's README, compiled and run by `cargo test`.
#[cfg(doctest)]
#[doc = include_str!("../../../README.md")]
struct ReadmeExamples;

/// The Rust examples of the time-optimal guide, compiled and run by `cargo test`.
#[cfg(doctest)]
#[doc = include_str!("../../../docs/time-optimal.md")]
struct TimeOptimalGuideExamples;
pub mod machine;
pub mod reference;
pub mod robot;
pub mod sim;
pub mod sizing;
