//! The exceptions: every error is a `ferrocam.FerrocamError`, a `ValueError`, with the
//! library's message; one subclass per area, and `ArgumentError` for an argument of the
//! wrong shape, dtype or length (or not finite), named in the message.

use std::fmt::Display;

use pyo3::create_exception;
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;

create_exception!(
    ferrocam,
    FerrocamError,
    PyValueError,
    "Every error ferrocam raises: a ValueError whose message names the value and the rule."
);
create_exception!(
    ferrocam,
    ArgumentError,
    FerrocamError,
    "An argument of the wrong shape, dtype or length, or not finite; the message names it."
);
create_exception!(
    ferrocam,
    ConfigError,
    FerrocamError,
    "A configuration (TOML file or keyword sections) that cannot be read or breaks a rule."
);
create_exception!(
    ferrocam,
    LoadError,
    FerrocamError,
    "A load model that cannot be built or cannot carry the motion."
);
create_exception!(
    ferrocam,
    ProfileError,
    FerrocamError,
    "A motion profile that cannot be built (degree, coefficients, stroke, duration)."
);
create_exception!(
    ferrocam,
    OptimizeError,
    FerrocamError,
    "An energy-optimal profile search that cannot be set up or failed."
);
create_exception!(
    ferrocam,
    SimulationError,
    FerrocamError,
    "A closed-loop simulation or on-line run that cannot be set up or failed."
);
create_exception!(
    ferrocam,
    EstimateError,
    FerrocamError,
    "An inertia estimator that cannot be built."
);
create_exception!(
    ferrocam,
    OtgError,
    FerrocamError,
    "A time-optimal trajectory that cannot be planned or evaluated."
);
create_exception!(
    ferrocam,
    IdentifyError,
    FerrocamError,
    "An identification that cannot run on the data (sizes, conditioning, values)."
);
create_exception!(
    ferrocam,
    RobotError,
    FerrocamError,
    "A delta-robot computation outside the workspace or with invalid parameters."
);
create_exception!(
    ferrocam,
    SizingError,
    FerrocamError,
    "A sizing computation that cannot be set up or failed."
);

/// Adds the exception classes to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add("FerrocamError", py.get_type::<FerrocamError>())?;
    m.add("ArgumentError", py.get_type::<ArgumentError>())?;
    m.add("ConfigError", py.get_type::<ConfigError>())?;
    m.add("LoadError", py.get_type::<LoadError>())?;
    m.add("ProfileError", py.get_type::<ProfileError>())?;
    m.add("OptimizeError", py.get_type::<OptimizeError>())?;
    m.add("SimulationError", py.get_type::<SimulationError>())?;
    m.add("EstimateError", py.get_type::<EstimateError>())?;
    m.add("OtgError", py.get_type::<OtgError>())?;
    m.add("IdentifyError", py.get_type::<IdentifyError>())?;
    m.add("RobotError", py.get_type::<RobotError>())?;
    m.add("SizingError", py.get_type::<SizingError>())?;
    Ok(())
}

/// An [`ArgumentError`] with `message`.
pub fn argument(message: impl Into<String>) -> PyErr {
    ArgumentError::new_err(message.into())
}

/// A library error of one area as its exception.
macro_rules! area {
    ($name:ident, $class:ident) => {
        #[doc = concat!("The library error `e` as a [`", stringify!($class), "`].")]
        pub fn $name(e: impl Display) -> PyErr {
            $class::new_err(e.to_string())
        }
    };
}
area!(load, LoadError);
area!(profile, ProfileError);
area!(otg, OtgError);
area!(estimate, EstimateError);
area!(identify, IdentifyError);
area!(robot, RobotError);
area!(sizing, SizingError);

/// An error of a job run through the CLI's configuration: the whole chain of context in
/// the message (file, section, key, then the library's rule), raised as the class of the
/// library error at its root — a configuration that did not parse is a [`ConfigError`].
pub fn job(e: &anyhow::Error) -> PyErr {
    let message = format!("{e:#}");
    for cause in e.chain() {
        if cause.is::<ferrocam::otg::OtgError>() {
            return OtgError::new_err(message);
        }
        if cause.is::<ferrocam::optimize::OptimizeError>()
            || cause.is::<ferrocam::torque::TorqueError>()
        {
            return OptimizeError::new_err(message);
        }
        if cause.is::<ferrocam::sim::SimError>() || cause.is::<ferrocam::sim::AdaptiveError>() {
            return SimulationError::new_err(message);
        }
        if cause.is::<ferrocam::estimate::EstimateError>() {
            return EstimateError::new_err(message);
        }
        if cause.is::<ferrocam::load::LoadError>() {
            return LoadError::new_err(message);
        }
        if cause.is::<ferrocam::profile::ProfileError>() {
            return ProfileError::new_err(message);
        }
        if cause.is::<ferrocam::robot::delta::DeltaError>() {
            return RobotError::new_err(message);
        }
    }
    ConfigError::new_err(message)
}
