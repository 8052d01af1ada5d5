//! On-line inertia estimation (paper §3, §4.3–4.4, §5.1).
mod sdft;
mod two_mass;
mod window;

pub use sdft::{Complex, SlidingDft, WindowLengthError};
pub use two_mass::{InertiaRoots, ModulusToInertia, SwitchingPoint, TwoMass};
