//! Generic numerical building blocks, each with its own tests: Chebyshev series (Clenshaw
//! evaluation with derivatives, interpolation), Gauss–Legendre quadrature, bracketed 1-D
//! extremum finders, bracketed root finders, ODE integrators (RK4, adaptive
//! Dormand–Prince 8(5)), small dense linear algebra (products, Cholesky inverse, matrix
//! exponential), complex numbers and three-vectors ([`vec3`]). All fixed-size, no
//! allocation, `no_std`.

mod complex;
mod extremum;
mod gauss;
mod linalg;
mod ode;
mod roots;
mod series;
pub mod vec3;

pub use complex::Complex;
pub use extremum::{maximize, stationary_bracketed};
pub use gauss::{GaussLegendre, MAX_GAUSS_POINTS};
pub use linalg::{cholesky_inverse, expm, identity, mat_mul};
pub use ode::{DormandPrince, Node, StepCollapsed, dormand_prince_step, rk4_step, rk4_step_from};
pub use roots::{illinois, illinois_from, newton_bracketed, newton_from};
pub use series::{ChebyshevFit, LANES, MAX_FIT_LEN, clenshaw, clenshaw_lanes, lobatto_points};
