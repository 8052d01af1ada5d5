use super::{Chebyshev, Direction, Kinematics, MotionLaw};
use crate::math::{cos, sin, sqrt};
use core::f64::consts::PI;

/// The classic rest-to-rest motion laws engineers compare against.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ClassicShape {
    /// Trapezoidal velocity with equal thirds of acceleration, constant velocity and
    /// deceleration: the "1/3-profile" of Vanbecelaere et al. 2022. Acceleration jumps, so the jerk is
    /// unbounded (impulses at the joins, reported as 0 between them).
    Trapezoidal,
    /// Cycloidal: s = u − sin(2πu)/(2π); acceleration continuous, jerk jumps at the ends.
    Cycloidal,
    /// The 3-4-5 polynomial s = 10u³ − 15u⁴ + 6u⁵, identical to the cheb5 profile.
    Polynomial345,
    /// Modified sine: a sine acceleration pulse split at u = 1/8 and 7/8 (quarter-period
    /// sine of period ¼ at the ends, half-period of period ¾ in the middle).
    ModifiedSine,
}

/// The characteristic values of a law on unit axes s(u), u, s ∈ [0, 1]: Cv = max |s'|,
/// Ca = max |s''|, Cj = max |s'''| (∞ where the acceleration jumps). The physical peaks of
/// a stroke Δθ in time T are Cv Δθ/T, Ca Δθ/T², Cj Δθ/T³.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CharacteristicValues {
    /// Cv, peak velocity coefficient.
    pub velocity: f64,
    /// Ca, peak acceleration coefficient.
    pub acceleration: f64,
    /// Cj, peak jerk coefficient (`f64::INFINITY` for the trapezoidal law).
    pub jerk: f64,
}

impl ClassicShape {
    /// Cv, Ca, Cj in closed form.
    #[must_use]
    pub fn characteristic_values(self) -> CharacteristicValues {
        let (velocity, acceleration, jerk) = match self {
            Self::Trapezoidal => (1.5, 4.5, f64::INFINITY),
            Self::Cycloidal => (2.0, 2.0 * PI, 4.0 * PI * PI),
            Self::Polynomial345 => (15.0 / 8.0, 10.0 / sqrt(3.0), 60.0),
            Self::ModifiedSine => (
                4.0 * PI / (4.0 + PI),
                4.0 * PI * PI / (4.0 + PI),
                16.0 * PI * PI * PI / (4.0 + PI),
            ),
        };
        CharacteristicValues {
            velocity,
            acceleration,
            jerk,
        }
    }

    /// s, s', s'', s''' by u on unit axes, for 0 ≤ u ≤ 1.
    fn unit(self, u: f64) -> [f64; 4] {
        match self {
            Self::Trapezoidal => {
                const A: f64 = 4.5;
                if u < 1.0 / 3.0 {
                    [0.5 * A * u * u, A * u, A, 0.0]
                } else if u <= 2.0 / 3.0 {
                    [0.25 + 1.5 * (u - 1.0 / 3.0), 1.5, 0.0, 0.0]
                } else {
                    let r = 1.0 - u;
                    [1.0 - 0.5 * A * r * r, A * r, -A, 0.0]
                }
            }
            Self::Cycloidal => {
                let w = 2.0 * PI;
                let (s, c) = (sin(w * u), cos(w * u));
                [u - s / w, 1.0 - c, w * s, w * w * c]
            }
            Self::Polynomial345 => {
                // The same polynomial as cheb5: one implementation, two names.
                let k = Chebyshev::cheb5(Direction::Forward).evaluate(2.0 * u - 1.0);
                [
                    0.5 * (k.position + 1.0),
                    k.velocity,
                    2.0 * k.acceleration,
                    4.0 * k.jerk,
                ]
            }
            Self::ModifiedSine => {
                let k = 1.0 / (4.0 + PI);
                // Ends: s = k(πu − ¼ sin 4πu) (+ 4k at the far end); middle:
                // s = k(2 + πu − 9/4 sin(π/3 + 4πu/3)).
                let (offset, amplitude, w, phase) = if u < 0.125 {
                    (0.0, 0.25, 4.0 * PI, 0.0)
                } else if u <= 0.875 {
                    (2.0, 2.25, 4.0 * PI / 3.0, PI / 3.0)
                } else {
                    (4.0, 0.25, 4.0 * PI, 0.0)
                };
                let (s, c) = (sin(phase + w * u), cos(phase + w * u));
                [
                    k * (offset + PI * u - amplitude * s),
                    k * (PI - amplitude * w * c),
                    k * amplitude * w * w * s,
                    k * amplitude * w * w * w * c,
                ]
            }
        }
    }
}

/// A classic law moving in a direction; backward runs the forward law backwards in time.
///
/// ```
/// use ferrocam::profile::{ClassicLaw, ClassicShape, Direction, MotionLaw};
/// let law = ClassicLaw::new(ClassicShape::Cycloidal, Direction::Forward);
/// // Peak scaled velocity φ' = Cv at mid-stroke.
/// assert!((law.evaluate(0.0).velocity - 2.0).abs() < 1e-15);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub struct ClassicLaw {
    shape: ClassicShape,
    direction: Direction,
}

impl ClassicLaw {
    /// `shape` moving in `direction`.
    #[must_use]
    pub const fn new(shape: ClassicShape, direction: Direction) -> Self {
        Self { shape, direction }
    }

    /// The shape.
    #[must_use]
    pub const fn shape(&self) -> ClassicShape {
        self.shape
    }

    /// φ..φ''' of the forward law: φ = 2s − 1 with u = (x + 1)/2, so φ' = s', φ'' = s''/2,
    /// φ''' = s'''/4.
    fn forward(&self, x: f64) -> Kinematics {
        let [s, v, a, j] = self.shape.unit(0.5 * (x + 1.0));
        Kinematics {
            position: 2.0 * s - 1.0,
            velocity: v,
            acceleration: 0.5 * a,
            jerk: 0.25 * j,
        }
    }
}

impl MotionLaw for ClassicLaw {
    fn evaluate(&self, x: f64) -> Kinematics {
        let sign = self.direction.sign();
        if x < -1.0 {
            return Kinematics::rest(-sign);
        }
        if x > 1.0 {
            return Kinematics::rest(sign);
        }
        match self.direction {
            Direction::Forward => self.forward(x),
            Direction::Backward => self.forward(-x).time_reversed(),
        }
    }

    fn direction(&self) -> Direction {
        self.direction
    }

    /// The segment joins (symmetric about x = 0, so the same both ways).
    fn breakpoints(&self) -> &[f64] {
        match self.shape {
            ClassicShape::Trapezoidal => &[-1.0 / 3.0, 1.0 / 3.0],
            ClassicShape::ModifiedSine => &[-0.75, 0.75],
            ClassicShape::Cycloidal | ClassicShape::Polynomial345 => &[],
        }
    }
}
