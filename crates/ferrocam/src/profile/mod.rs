//! Rest-to-rest point-to-point profiles: Chebyshev profiles of any degree (Vanbecelaere et
//! al. 2022, §2.2, App. A/B), the classic motion laws as baselines, the mapping to physical
//! time and angle (eq. 4–5) and the whole point-to-point cycle.
//!
//! Reference: F. Vanbecelaere, N. Van Oosterwyck, S. Derammelaere, A. Cuyt, M. Monte,
//! K. Stockman, "On-line motion profile optimization for reciprocating mechanisms",
//! Mechanism and Machine Theory, 2022, doi:10.1016/j.mechmachtheory.2022.104833
//! ("Vanbecelaere et al. 2022"; equation, section and figure numbers are theirs).
//!
//! A profile is described on scaled axes: scaled time x ∈ [−1, 1] and scaled position
//! φ ∈ [−1, 1], with θ = (Δθ/2)(φ + 1) measured from position A (eq. 5 and 35) for both
//! directions. A **forward** law moves φ from −1 to 1 (A → B), a **backward** law from 1
//! to −1 (B → A). Derivatives ' are by x.
//!
//! Everything here is a real-time block: fixed-size storage, no allocation, `no_std`.
//!
//! ```
//! use ferrocam::profile::{Chebyshev, Direction, MotionLaw, Movement};
//! // The cheb7 forward optimum of the reference mechanism: the 173.8° stroke in 73.75 ms.
//! let cheb7 = Chebyshev::new(Direction::Forward, &[-0.00136028, 0.01042414])?;
//! let movement = Movement::new(cheb7, ferrocam::reference::STROKE, 0.07375)?;
//! let halfway = movement.at(0.07375 / 2.0);
//! assert!(halfway.velocity > 0.0);
//! assert!((movement.at(0.07375).position - ferrocam::reference::STROKE).abs() < 1e-12);
//! # Ok::<(), ferrocam::profile::ProfileError>(())
//! ```

mod chebyshev;
mod classic;
mod movement;

pub(crate) use chebyshev::constraint_correction;
pub use chebyshev::{Chebyshev, MAX_DEGREE, Reversal};
pub use classic::{CharacteristicValues, ClassicLaw, ClassicShape};
pub use movement::{CycleSample, Movement, Phase, PtpCycle};

use crate::error::InvalidValue;
use crate::numerics::LANES;

/// Which way a rest-to-rest law moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Direction {
    /// A → B: φ(−1) = −1, φ(1) = 1 (eq. 7).
    Forward,
    /// B → A: φ(−1) = 1, φ(1) = −1 (eq. 36).
    Backward,
}

impl Direction {
    /// +1 forward, −1 backward: the sign of φ(1) and of the velocity.
    #[must_use]
    pub const fn sign(self) -> f64 {
        match self {
            Self::Forward => 1.0,
            Self::Backward => -1.0,
        }
    }

    /// The other direction.
    #[must_use]
    pub const fn reversed(self) -> Self {
        match self {
            Self::Forward => Self::Backward,
            Self::Backward => Self::Forward,
        }
    }
}

/// A position and its first three time derivatives.
///
/// For a [`MotionLaw`] these are φ, φ', φ'', φ''' on the scaled axes (dimensionless); for a
/// [`Movement`] or [`PtpCycle`] they are θ \[rad\], θ̇ [rad/s], θ̈ [rad/s²], θ⃛ [rad/s³].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Kinematics {
    /// φ or θ.
    pub position: f64,
    /// φ' or θ̇.
    pub velocity: f64,
    /// φ'' or θ̈.
    pub acceleration: f64,
    /// φ''' or θ⃛.
    pub jerk: f64,
}

impl Kinematics {
    /// At rest at `position`.
    #[must_use]
    pub const fn rest(position: f64) -> Self {
        Self {
            position,
            velocity: 0.0,
            acceleration: 0.0,
            jerk: 0.0,
        }
    }

    /// The same motion run backwards in time (x → −x): odd derivatives change sign.
    #[must_use]
    pub const fn time_reversed(self) -> Self {
        Self {
            position: self.position,
            velocity: -self.velocity,
            acceleration: self.acceleration,
            jerk: -self.jerk,
        }
    }
}

/// A rest-to-rest law on the scaled axes: φ(x) with φ(±1) = ±1 (forward) or ∓1
/// (backward), and zero velocity at both ends.
pub trait MotionLaw {
    /// φ, φ', φ'', φ''' at scaled time `x`; outside [−1, 1] the law rests at its end
    /// positions.
    fn evaluate(&self, x: f64) -> Kinematics;

    /// [`MotionLaw::evaluate`] at [`LANES`] points at once (the quadrature and peak
    /// searches take points in batches; a law may evaluate them side by side).
    fn evaluate_lanes(&self, x: &[f64; LANES]) -> [Kinematics; LANES] {
        let mut out = [Kinematics::default(); LANES];
        for (o, &xl) in out.iter_mut().zip(x) {
            *o = self.evaluate(xl);
        }
        out
    }

    /// Which way the law moves.
    fn direction(&self) -> Direction;

    /// Scaled times inside (−1, 1), ascending, where φ'' or φ''' jumps (a classic law's
    /// segment joins); quadrature and peak searches split there. Empty for smooth laws.
    fn breakpoints(&self) -> &[f64] {
        &[]
    }
}

impl<L: MotionLaw + ?Sized> MotionLaw for &L {
    fn evaluate(&self, x: f64) -> Kinematics {
        (**self).evaluate(x)
    }
    fn evaluate_lanes(&self, x: &[f64; LANES]) -> [Kinematics; LANES] {
        (**self).evaluate_lanes(x)
    }
    fn direction(&self) -> Direction {
        (**self).direction()
    }
    fn breakpoints(&self) -> &[f64] {
        (**self).breakpoints()
    }
}

/// Why a profile could not be built.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ProfileError {
    /// A value broke its rule (a non-finite coefficient, a duration ≤ 0, a stroke ≤ 0, …).
    #[error(transparent)]
    Invalid(#[from] InvalidValue),
    /// The Chebyshev degree is outside 5..=[`MAX_DEGREE`].
    #[error("Chebyshev profile degree must be between 5 and {max}, got {degree}")]
    Degree {
        /// The degree asked for.
        degree: usize,
        /// The largest degree supported ([`MAX_DEGREE`]).
        max: usize,
    },
    /// A cycle was given a law that moves the wrong way.
    #[error("the {movement} movement of a cycle needs a {expected:?} law, got a {got:?} one")]
    WrongDirection {
        /// `"A→B"` or `"B→A"`.
        movement: &'static str,
        /// The direction that movement needs.
        expected: Direction,
        /// The direction of the law given.
        got: Direction,
    },
}

#[cfg(test)]
mod tests;
