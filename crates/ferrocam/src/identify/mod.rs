//! Axis identification: the experiments and estimates that give the rest of ferrocam its
//! model of the axis — inertia, friction and drive dynamics — as A. Bäckström,
//! "Time-Optimal Control by Iterating Forward and Backward in Time", MSc thesis, Department
//! of Automatic Control, Lund University, 2014 (ISRN LUTFD2/TFRT--5944--SE), measured them
//! on a delta robot (§2.4–2.5, §3.1–3.2, §4.1–4.5 there).
//!
//! - [`arx`] (feature `alloc`): ARX models of any order by least squares (eq. 2.28–2.29)
//!   and by instrumental variables (eq. 2.30–2.32), with the parameter covariance.
//! - [`validate`] (feature `alloc`): residual analysis on further data sets — residual σ,
//!   autocorrelation and residual–input cross-correlation with their 95 % and 99 % bounds,
//!   a joint cross-correlation test, simulated output, step responses (§4.5).
//! - [`transfer`] (feature `alloc`): transfer functions, polynomial roots, zero-order-hold
//!   sampling (c2d, eq. 2.82–2.84) and its inverse (d2c, as eq. 4.10–4.11).
//! - [`inertia`]: the pendulum test (eq. 2.20–2.23) and the oscillation-torque test
//!   (eq. 2.24–2.27).
//! - [`friction`] (feature `alloc`): the friction map of §4.4 — mean torque per position
//!   bin at constant speed, its Coulomb and viscous parts.
//!
//! The experiments themselves run on the simulated axis in [`crate::sim::Experiment`]
//! (PRBS of eq. 3.1, sinusoidal reference, constant speed).
//!
//! ## Convention
//!
//! An ARX model of order n predicts
//! y_{k+1} = a_1 y_k + … + a_n y_{k−n+1} + b_1 u_k + … + b_n u_{k−n+1},
//! i.e. H(z) = (b_1 z^{n−1} + … + b_n) / (z^n − a_1 z^{n−1} − … − a_n). Tables 4.2 and 4.4
//! of Bäckström (2014) list the coefficients of these polynomials lowest power first, the
//! denominator's with their signs in the polynomial: its order-2 IV model
//! a = (0.4596, −1.4453), b = (−0.1770, 0.1915) is a_1 = 1.4453, a_2 = −0.4596,
//! b_1 = 0.1915, b_2 = −0.1770 here, H(z) = (0.1915 z − 0.1770) / (z² − 1.4453 z + 0.4596).
//!
//! ## Linear algebra
//!
//! The regressions are tall and dense (20 000 × 60 for an order-30 model), so they are
//! solved with [`faer`], a well-kept pure-Rust dense linear-algebra crate: blocked
//! Householder QR with SIMD kernels, and the eigenvalues of companion matrices for
//! polynomial roots. faer builds without `std` (with `alloc`), so it sits behind the
//! `alloc` feature and the real-time blocks never see it. It was preferred to `nalgebra`
//! because its QR is blocked and vectorised, which a tall 20 000 × 61 factorisation needs
//! for the target of one order-30 fit in ≤ 10 ms (the `identify` benchmark measures it).
//! No normal equations are formed: least squares comes from the QR factor R of the
//! column-scaled regression, and so does the covariance σ̂² (ΦᵀΦ)⁻¹ = σ̂² R⁻¹ R⁻ᵀ. With
//! `std` on a machine of two or more cores, a large regression is factored as a tall-skinny
//! QR: the R of each half of the rows in its own thread, then the R of the two stacked —
//! Householder reflections throughout, as stable as one QR of the whole matrix.
//!
//! ## Further reading
//!
//! L. Ljung, *System Identification: Theory for the User*, 2nd ed., Prentice Hall, 1999:
//! ch. 7 (least squares, instrumental variables) and ch. 16 (residual analysis, the
//! cross-correlation test and its variance).

#[cfg(feature = "alloc")]
pub mod arx;
#[cfg(feature = "alloc")]
pub mod friction;
pub mod inertia;
#[cfg(feature = "alloc")]
mod linalg;
#[cfg(feature = "alloc")]
pub mod transfer;
#[cfg(feature = "alloc")]
pub mod validate;

use crate::error::{InvalidValue, Readable};

/// Why an identification was refused.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IdentifyError {
    /// A parameter broke its rule.
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
    /// A data value is NaN or infinite.
    #[error("{signal} sample {index} (0-based) is {value}: every sample must be finite")]
    NotFinite {
        /// Which signal (`input`, `output`, `torque`, ...).
        signal: &'static str,
        /// 0-based sample index.
        index: usize,
        /// The value.
        value: f64,
    },
    /// Two signals that must be sampled together differ in length.
    #[error("the {first} has {first_len} samples but the {second} has {second_len}")]
    LengthMismatch {
        /// The first signal.
        first: &'static str,
        /// Its length.
        first_len: usize,
        /// The second signal.
        second: &'static str,
        /// Its length.
        second_len: usize,
    },
    /// The model order is outside 1..=[`arx::MAX_ORDER`].
    #[error("model order must be 1..={max}, got {order}")]
    Order {
        /// The order asked for.
        order: usize,
        /// The largest order allowed.
        max: usize,
    },
    /// Fewer samples than the regression needs.
    #[error(
        "an order-{order} model has {parameters} parameters and needs more than {needed} samples, got {samples}"
    )]
    TooFewSamples {
        /// The model order.
        order: usize,
        /// Its parameters (2 × order).
        parameters: usize,
        /// Samples given.
        samples: usize,
        /// Samples needed (at least this many plus one).
        needed: usize,
    },
    /// The regression would not fit in memory.
    #[error(
        "an order-{order} regression on {samples} samples has {entries} entries, more than the {limit} allowed (lower the order or shorten the data)"
    )]
    TooLarge {
        /// The model order.
        order: usize,
        /// Samples given.
        samples: usize,
        /// Matrix entries it would need.
        entries: usize,
        /// The limit.
        limit: usize,
    },
    /// The regression (or the instruments) are rank-deficient: the data do not determine
    /// the parameters.
    #[error(
        "the {what} is singular: the data do not determine `{parameter}` (reciprocal condition {}); is the input constant or too slow for the order?",
        Readable(*rcond)
    )]
    Singular {
        /// Which matrix (`regression`, `instrument matrix`).
        what: &'static str,
        /// The parameter whose column is (nearly) a combination of the others.
        parameter: ParameterName,
        /// Estimated reciprocal condition number.
        rcond: f64,
    },
    /// A model simulated on an input diverged (an unstable model).
    #[error(
        "the order-{order} model diverges when simulated on the {what}: |ŷ| exceeds {} at sample {index} (an unstable model)",
        Readable(*limit)
    )]
    Diverged {
        /// The model order.
        order: usize,
        /// What it was simulated on.
        what: &'static str,
        /// 0-based sample index.
        index: usize,
        /// The bound exceeded.
        limit: f64,
    },
    /// A discrete pole has no continuous-time equivalent under zero-order hold.
    #[error(
        "discrete pole z = {re} {sign} {im_abs}j has no continuous-time zero-order-hold equivalent ({reason})",
        sign = if *im < 0.0 { "-" } else { "+" },
        im_abs = im.abs()
    )]
    NoContinuousPole {
        /// Real part.
        re: f64,
        /// Imaginary part.
        im: f64,
        /// Why (`at the origin`, `on the negative real axis`).
        reason: &'static str,
    },
    /// Two poles coincide, which the partial-fraction conversion cannot take.
    #[error(
        "poles {first_re} {}{}j and {second_re} {}{}j coincide (relative distance {}): repeated poles are not supported",
        if *first_im < 0.0 { "-" } else { "+" }, first_im.abs(),
        if *second_im < 0.0 { "-" } else { "+" }, second_im.abs(),
        Readable(*distance)
    )]
    RepeatedPole {
        /// First pole, real part.
        first_re: f64,
        /// First pole, imaginary part.
        first_im: f64,
        /// Second pole, real part.
        second_re: f64,
        /// Second pole, imaginary part.
        second_im: f64,
        /// |p₁ − p₂| / max(|p₁|, |p₂|, 1/h-scale).
        distance: f64,
    },
    /// The eigenvalue iteration for polynomial roots did not converge.
    #[error("the roots of the degree-{degree} polynomial did not converge")]
    Roots {
        /// Polynomial degree.
        degree: usize,
    },
    /// A transfer function is not usable (zero denominator, improper, ...).
    #[error("transfer function: {reason}")]
    TransferFunction {
        /// What is wrong.
        reason: &'static str,
    },
    /// No sample passed a selection.
    #[error("no usable sample: {reason}")]
    NoSamples {
        /// Why none passed.
        reason: &'static str,
    },
    /// A result came out non-finite or outside its physical range.
    #[error("{what} came out as {}: {reason}", Readable(*value))]
    BadResult {
        /// Which result.
        what: &'static str,
        /// Its value.
        value: f64,
        /// Why it is refused.
        reason: &'static str,
    },
}

/// An ARX parameter's name: `a_3` or `b_1` (1-based, as in eq. 2.28).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ParameterName {
    /// a_i, the coefficient of y_{k−i+1}.
    A(usize),
    /// b_i, the coefficient of u_{k−i+1}.
    B(usize),
}

impl ParameterName {
    /// The name of column `column` (0-based) of an order-`order` regression.
    #[must_use]
    pub fn of_column(column: usize, order: usize) -> Self {
        if column < order {
            Self::A(column + 1)
        } else {
            Self::B(column - order + 1)
        }
    }
}

impl core::fmt::Display for ParameterName {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        match self {
            Self::A(i) => write!(f, "a_{i}"),
            Self::B(i) => write!(f, "b_{i}"),
        }
    }
}

/// Checks that every value of `values` is finite.
///
/// # Errors
/// [`IdentifyError::NotFinite`] naming `signal` and the first bad index.
pub fn check_samples(signal: &'static str, values: &[f64]) -> Result<(), IdentifyError> {
    match values.iter().position(|v| !v.is_finite()) {
        Some(index) => Err(IdentifyError::NotFinite {
            signal,
            index,
            value: values[index],
        }),
        None => Ok(()),
    }
}

/// Checks that `first` and `second` have the same length.
///
/// # Errors
/// [`IdentifyError::LengthMismatch`].
pub fn check_same_length(
    (first, a): (&'static str, &[f64]),
    (second, b): (&'static str, &[f64]),
) -> Result<(), IdentifyError> {
    if a.len() == b.len() {
        Ok(())
    } else {
        Err(IdentifyError::LengthMismatch {
            first,
            first_len: a.len(),
            second,
            second_len: b.len(),
        })
    }
}
