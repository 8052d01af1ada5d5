//! Small numerical building blocks shared by the profile, torque and optimizer code:
//! Chebyshev series (Clenshaw evaluation with derivatives, interpolation), Gauss–Legendre
//! quadrature, a bracketed 1-D maximizer and three-vectors ([`vec3`]). All fixed-size, no allocation, `no_std`.

mod extremum;
mod gauss;
mod series;
pub mod vec3;

pub use extremum::maximize;
pub use gauss::{GaussLegendre, MAX_GAUSS_POINTS};
pub use series::{ChebyshevFit, LANES, MAX_FIT_LEN, clenshaw, clenshaw_lanes, lobatto_points};
