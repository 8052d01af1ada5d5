//! Why a path cannot be parameterised in time.

use crate::error::{InvalidValue, Readable};

/// Why the time-optimal parameterisation of a path failed. `E` is the error of the
/// path's own dynamics ([`PathDynamics::Error`](super::PathDynamics::Error)).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum PathError<E> {
    /// A limit or the path length broke its rule.
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
    /// The path's dynamics could not be evaluated at `s` (the path leaves the model's
    /// domain there: out of reach, at a singularity, …).
    #[error("at s = {} along the path: {error}", Readable(*s))]
    Dynamics {
        /// Path parameter where the evaluation failed.
        s: f64,
        /// What the dynamics reported.
        error: E,
    },
    /// A coefficient of the dynamics is not finite at `s`.
    #[error("at s = {} along the path constraint {constraint}'s coefficients are not finite", Readable(*s))]
    NotFinite {
        /// Path parameter.
        s: f64,
        /// The constraint, 1-based.
        constraint: usize,
    },
    /// The limits of a constraint cannot hold the path at rest at `s`: its value at rest
    /// c(s) lies outside (or on) its limits, so the path cannot stand or creep there.
    #[error(
        "at s = {} along the path constraint {constraint} needs {} at rest (holding against gravity or the load), outside its limits [{}, {}]",
        Readable(*s), Readable(*hold), Readable(*min), Readable(*max)
    )]
    NotHoldable {
        /// Path parameter.
        s: f64,
        /// The constraint, 1-based.
        constraint: usize,
        /// Its value at rest c(s).
        hold: f64,
        /// Its lower limit.
        min: f64,
        /// Its upper limit.
        max: f64,
    },
    /// The adaptive integration of a phase-plane curve stalled at `s`: the dynamics are
    /// not finite or too stiff there.
    #[error("the phase-plane integration stalled at s = {}: its step fell to {} (the dynamics are not finite or too stiff there)", Readable(*s), Readable(*step))]
    Stalled {
        /// Path parameter.
        s: f64,
        /// The step it would have needed.
        step: f64,
    },
    /// A bounded search used up its work.
    #[error(
        "the path parameterisation used up its bound of {limit} {what} (a path this irregular is not supported)"
    )]
    WorkLimit {
        /// What was counted.
        what: &'static str,
        /// The bound.
        limit: usize,
    },
    /// The profile failed its final check (a defect; please report the case).
    #[error("the path profile failed its check at s = {}: {what} is {}", Readable(*s), Readable(*value))]
    Unverified {
        /// Where.
        s: f64,
        /// What was checked.
        what: &'static str,
        /// The value found.
        value: f64,
    },
}

impl<E> PathError<E> {
    /// The same error with the dynamics' error mapped by `f`.
    pub fn map_dynamics<F>(self, f: impl FnOnce(E) -> F) -> PathError<F> {
        match self {
            Self::Invalid(e) => PathError::Invalid(e),
            Self::Dynamics { s, error } => PathError::Dynamics { s, error: f(error) },
            Self::NotFinite { s, constraint } => PathError::NotFinite { s, constraint },
            Self::NotHoldable {
                s,
                constraint,
                hold,
                min,
                max,
            } => PathError::NotHoldable {
                s,
                constraint,
                hold,
                min,
                max,
            },
            Self::Stalled { s, step } => PathError::Stalled { s, step },
            Self::WorkLimit { what, limit } => PathError::WorkLimit { what, limit },
            Self::Unverified { s, what, value } => PathError::Unverified { s, what, value },
        }
    }
}
