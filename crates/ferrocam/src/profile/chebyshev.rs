use super::{Direction, Kinematics, MotionLaw, ProfileError};
use crate::error::check_finite;
use crate::numerics::{LANES, clenshaw, clenshaw_lanes, lobatto_points, maximize};

/// Highest Chebyshev degree a [`Chebyshev`] profile holds (fixed-size storage).
pub const MAX_DEGREE: usize = 31;

/// Lowest degree: the six end conditions use up p_0..p_5.
const MIN_DEGREE: usize = 5;

/// A Chebyshev rest-to-rest profile φ(x) = Σ_{i=0..n} p_i T_i(x) (eq. 6), any degree
/// 5 ≤ n ≤ [`MAX_DEGREE`].
///
/// The free coefficients are p_6..p_n; p_0..p_5 follow from the six end conditions
/// φ(∓1) = ∓1 (forward, eq. 7) or ±1 (backward, eq. 36) and φ'(±1) = φ''(±1) = 0, solved
/// for any degree: with T_i(±1) = (±1)^i, T_i'(±1) = (±1)^(i+1) i² and
/// T_i''(±1) = (±1)^i i²(i² − 1)/3, the conditions split into three sums over even i
/// (= 0) and three over odd i (= ±1, 0, 0), each a 3×3 system in p_0, p_2, p_4 or
/// p_1, p_3, p_5 (determinants 768 and 3072). All free coefficients zero give the cheb5
/// profile φ = ±(15x − 10x³ + 3x⁵)/8, whatever the degree.
///
/// ```
/// use ferrocam::profile::{Chebyshev, Direction, MotionLaw};
/// let cheb7 = Chebyshev::new(Direction::Forward, &[0.01, 0.02])?; // p6, p7
/// // Eq. (8): p4 = −6 p6, p5 = −5 p7 + 3/128.
/// assert!((cheb7.coefficients()[4] + 0.06).abs() < 1e-15);
/// assert!((cheb7.coefficients()[5] - (-0.1 + 3.0 / 128.0)).abs() < 1e-15);
/// let end = cheb7.evaluate(1.0);
/// assert!((end.position - 1.0).abs() < 1e-14 && end.velocity.abs() < 1e-13);
/// # Ok::<(), ferrocam::profile::ProfileError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Chebyshev {
    coefficients: [f64; MAX_DEGREE + 1],
    degree: usize,
    direction: Direction,
}

/// A place inside the stroke where a profile moves against its direction (the velocity
/// changes sign): the mechanism would reverse, which a rest-to-rest profile must not do.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Reversal {
    /// Scaled time x ∈ (−1, 1) of the strongest reversal.
    pub x: f64,
    /// φ'(x) there: its sign is opposite to the direction's.
    pub velocity: f64,
}

impl Chebyshev {
    /// The profile moving in `direction` with free coefficients `free` = [p_6, …, p_n]
    /// (degree n = 5 + `free.len()`); p_0..p_5 are solved from the end conditions.
    ///
    /// # Errors
    /// [`ProfileError::Degree`] if n > [`MAX_DEGREE`], [`ProfileError::Invalid`] if a
    /// coefficient is not finite.
    pub fn new(direction: Direction, free: &[f64]) -> Result<Self, ProfileError> {
        let degree = MIN_DEGREE + free.len();
        if degree > MAX_DEGREE {
            return Err(ProfileError::Degree {
                degree,
                max: MAX_DEGREE,
            });
        }
        let mut coefficients = [0.0; MAX_DEGREE + 1];
        for (dst, &p) in coefficients[MIN_DEGREE + 1..].iter_mut().zip(free) {
            *dst = check_finite("Chebyshev coefficient", p)?;
        }
        let low = solve_end_conditions(direction.sign(), &coefficients[..=degree]);
        coefficients[..=MIN_DEGREE].copy_from_slice(&low);
        Ok(Self {
            coefficients,
            degree,
            direction,
        })
    }

    /// The cheb5 profile held as degree `degree` (all free coefficients zero): the
    /// optimizer's starting point.
    ///
    /// # Errors
    /// [`ProfileError::Degree`] if `degree` is outside 5..=[`MAX_DEGREE`].
    pub fn with_degree(direction: Direction, degree: usize) -> Result<Self, ProfileError> {
        if !(MIN_DEGREE..=MAX_DEGREE).contains(&degree) {
            return Err(ProfileError::Degree {
                degree,
                max: MAX_DEGREE,
            });
        }
        Self::new(
            direction,
            &[0.0; MAX_DEGREE - MIN_DEGREE][..degree - MIN_DEGREE],
        )
    }

    /// The cheb5 profile ±(15x − 10x³ + 3x⁵)/8, the 3-4-5 polynomial law.
    #[must_use]
    pub fn cheb5(direction: Direction) -> Self {
        let mut coefficients = [0.0; MAX_DEGREE + 1];
        let low = solve_end_conditions(direction.sign(), &coefficients[..=MIN_DEGREE]);
        coefficients[..=MIN_DEGREE].copy_from_slice(&low);
        Self {
            coefficients,
            degree: MIN_DEGREE,
            direction,
        }
    }

    /// The degree n.
    #[must_use]
    pub fn degree(&self) -> usize {
        self.degree
    }

    /// All coefficients p_0..p_n.
    #[must_use]
    pub fn coefficients(&self) -> &[f64] {
        &self.coefficients[..=self.degree]
    }

    /// The free coefficients p_6..p_n (empty for cheb5).
    #[must_use]
    pub fn free_coefficients(&self) -> &[f64] {
        &self.coefficients[MIN_DEGREE + 1..=self.degree]
    }

    /// The same movement run backwards in time, φ(−x), which moves the other way: its
    /// coefficients are (−1)^i p_i. For cheb7, φ_bwd(x; p6, p7) = φ_fwd(−x; p6, −p7)
    /// (the backward profile of Vanbecelaere et al. 2022, App. B).
    #[must_use]
    pub fn reversed(&self) -> Self {
        let mut coefficients = self.coefficients;
        for p in coefficients.iter_mut().skip(1).step_by(2) {
            *p = -*p;
        }
        Self {
            coefficients,
            degree: self.degree,
            direction: self.direction.reversed(),
        }
    }

    /// The strongest place where the velocity runs against the direction by more than
    /// 1e-10 of the peak velocity, or `None` if the profile is monotonic.
    ///
    /// φ' is sampled at 16n Chebyshev-spaced points (16 per oscillation of a degree-n
    /// polynomial) and every local minimum of the velocity along the direction is refined
    /// by Brent's method. The 1e-10 threshold lies far above the rounding noise of φ' near
    /// the ends (where φ' has a double zero) and far below any reversal that matters.
    #[must_use]
    pub fn reversal(&self) -> Option<Reversal> {
        let sign = self.direction.sign();
        let along = |x: f64| sign * clenshaw::<2>(self.coefficients(), x)[1];
        let samples = 16 * self.degree;
        let mut nodes = [0.0; 16 * MAX_DEGREE + 1];
        lobatto_points(samples, &mut nodes);
        let node = |j: usize| nodes[j];
        let mut velocity = [0.0; 16 * MAX_DEGREE + 1];
        for first in (0..=samples).step_by(LANES) {
            let mut x = [1.0; LANES];
            for (l, xl) in x.iter_mut().enumerate() {
                if first + l <= samples {
                    *xl = node(first + l);
                }
            }
            let [_, v] = clenshaw_lanes::<2>(self.coefficients(), &x);
            for l in 0..LANES.min(samples + 1 - first) {
                velocity[first + l] = sign * v[l];
            }
        }
        let velocity = &velocity[..=samples];
        let peak = velocity.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
        let mut worst: Option<(f64, f64)> = None;
        for j in 1..samples {
            let here = velocity[j];
            if here <= velocity[j - 1] && here <= velocity[j + 1] {
                let (x, v) = maximize(|x| -along(x), node(j - 1), node(j + 1), 1e-13);
                let v = -v;
                if worst.is_none_or(|(_, w)| v < w) {
                    worst = Some((x, v));
                }
            }
        }
        match worst {
            Some((x, v)) if v < -1e-10 * peak => Some(Reversal {
                x,
                velocity: sign * v,
            }),
            _ => None,
        }
    }
}

impl MotionLaw for Chebyshev {
    /// φ..φ''' by one differentiated Clenshaw pass over p_0..p_n.
    fn evaluate(&self, x: f64) -> Kinematics {
        if x < -1.0 {
            return Kinematics::rest(-self.direction.sign());
        }
        if x > 1.0 {
            return Kinematics::rest(self.direction.sign());
        }
        let [position, velocity, acceleration, jerk] = clenshaw::<4>(self.coefficients(), x);
        Kinematics {
            position,
            velocity,
            acceleration,
            jerk,
        }
    }

    fn evaluate_lanes(&self, x: &[f64; LANES]) -> [Kinematics; LANES] {
        let [position, velocity, acceleration, jerk] = clenshaw_lanes::<4>(self.coefficients(), x);
        let mut out = [Kinematics::default(); LANES];
        for (l, o) in out.iter_mut().enumerate() {
            *o = if x[l].abs() > 1.0 {
                self.evaluate(x[l])
            } else {
                Kinematics {
                    position: position[l],
                    velocity: velocity[l],
                    acceleration: acceleration[l],
                    jerk: jerk[l],
                }
            };
        }
        out
    }

    fn direction(&self) -> Direction {
        self.direction
    }
}

/// p_0..p_5 such that Σ p_i T_i, with the given p_6..p_n (`coefficients[6..]`; the first six
/// are ignored), meets the end conditions with φ(1) = `end` and φ(−1) = −`end` (`end` = ±1,
/// or 0 for the homogeneous part).
fn solve_end_conditions(end: f64, coefficients: &[f64]) -> [f64; 6] {
    // Moments Σ p_m, Σ m² p_m, Σ m²(m² − 1) p_m of the free coefficients, even and odd apart.
    let mut moments = [[0.0; 3]; 2];
    for (m, &p) in coefficients.iter().enumerate().skip(MIN_DEGREE + 1) {
        let m2 = (m * m) as f64;
        let row = &mut moments[m % 2];
        row[0] += p;
        row[1] += m2 * p;
        row[2] += m2 * (m2 - 1.0) * p;
    }
    // Rows [1, i², i²(i² − 1)] for i = 0, 2, 4 and i = 1, 3, 5.
    let even = solve3(
        [[1.0, 1.0, 1.0], [0.0, 4.0, 16.0], [0.0, 12.0, 240.0]],
        [-moments[0][0], -moments[0][1], -moments[0][2]],
    );
    let odd = solve3(
        [[1.0, 1.0, 1.0], [1.0, 9.0, 25.0], [0.0, 72.0, 600.0]],
        [end - moments[1][0], -moments[1][1], -moments[1][2]],
    );
    [even[0], odd[0], even[1], odd[1], even[2], odd[2]]
}

/// The change of p_0..p_5 per unit of the free coefficient p_m (m ≥ 6): with it,
/// ∂φ/∂p_m = T_m + Σ_j c_j(m) T_j (eq. 8 and App. A of Vanbecelaere et al. 2022, for any degree: the
/// end conditions keep holding).
pub(crate) fn constraint_correction(m: usize) -> [f64; 6] {
    let mut unit = [0.0; MAX_DEGREE + 1];
    unit[m.min(MAX_DEGREE)] = 1.0;
    solve_end_conditions(0.0, &unit[..=m.min(MAX_DEGREE)])
}

/// Solves the 3×3 system `a` · u = `b` by Cramer's rule (the matrices here are small
/// integer matrices with determinants 768 and 3072, so the determinants are exact).
fn solve3(a: [[f64; 3]; 3], b: [f64; 3]) -> [f64; 3] {
    let det = |m: [[f64; 3]; 3]| {
        m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1])
            - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0])
            + m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0])
    };
    let d = det(a);
    let mut u = [0.0; 3];
    for (col, ui) in u.iter_mut().enumerate() {
        let mut m = a;
        for (row, &bi) in b.iter().enumerate() {
            m[row][col] = bi;
        }
        *ui = det(m) / d;
    }
    u
}
