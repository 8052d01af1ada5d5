//! On-line inertia estimation (Vanbecelaere et al. 2022, §3, §4.3–4.4, §5.1).
//!
//! A torque A·sin(2πft) is injected during the slowed estimation movement (x_est high).
//! Per controller sample the [`InertiaEstimator`]
//!
//! 1. tracks the first DFT bin of motor torque T and speed θ̇ over one period N = 1/(f·t_s)
//!    with two [`SlidingDft`]s (eq. 12–13, drift-free form);
//! 2. forms the modulus M = |X₁\[θ̇\]|/|X₁\[T\]| (eq. 14) and converts it to both load inertias
//!    J_l1, J_l2 that the two-mass model gives for it ([`ModulusToInertia`], eq. 15–16);
//! 3. selects one ([`RootSelection`]: J_l1 only, or the threshold scheme around the
//!    switching point (J_ls, M_s) of eq. 23 and 27);
//! 4. fits Ĵ_l(φ) recursively ([`PolynomialFit`], eq. 24–26) at the position delayed to the
//!    DFT window's centre.
//!
//! Every per-sample block is `no_std`, allocation-free and of fixed size.
//! [`estimate_trace`] (feature `alloc`) runs it over a recorded trace.
//!
//! Units: kg·m², rad, rad/s, N·m, s, Hz; M in (rad/s)/(N·m).
//!
//! Reference: F. Vanbecelaere, N. Van Oosterwyck, S. Derammelaere, A. Cuyt, M. Monte,
//! K. Stockman, "On-line motion profile optimization for reciprocating mechanisms",
//! Mechanism and Machine Theory, 2022, doi:10.1016/j.mechmachtheory.2022.104833
//! ("Vanbecelaere et al. 2022"; equation, section and figure numbers are theirs).

mod accuracy;
mod conversion;
mod estimator;
#[cfg(feature = "alloc")]
mod offline;
mod rls;
mod sdft;
mod selection;
mod window;

pub use accuracy::{FIT_ERROR_POINTS, fit_error};
pub use conversion::{InertiaRoots, ModulusToInertia};
pub use estimator::{
    DEFAULT_WINDOW_CAPACITY, Estimate, EstimateError, EstimatorConfig, FIT_PHI_LIMIT,
    InertiaEstimator, Measurement,
};
#[cfg(feature = "alloc")]
pub use offline::{
    EstimationRun, FitRejected, IntervalFit, MIN_COVERAGE, MIN_SAMPLES_PER_COEFFICIENT,
    estimate_trace,
};
pub use rls::{
    DEFAULT_FIT_DEGREE, DEFAULT_INITIAL_VARIANCE, FitConfig, MAX_FIT_DEGREE, PolynomialFit,
};
pub use sdft::{SlidingDft, TrackingWindowError, WindowLengthError, tracking_window};
pub use selection::{Choice, DEFAULT_THRESHOLD_FACTOR, RootSelection, RootSelector};
