use super::{Direction, Kinematics, MotionLaw, ProfileError};
use crate::error::check_positive;
use crate::machine::CycleTimes;
use crate::math::floor;

/// A law run over a stroke in a given time: θ(t), θ̇, θ̈, θ⃛ with θ measured from
/// position A.
///
/// Scaling (eq. 4–5): x = 2t/T − 1 and θ = (Δθ/2)(φ + 1), so θ̇ = Δθ φ'/T,
/// θ̈ = 2Δθ φ''/T², θ⃛ = 4Δθ φ'''/T³. A forward law runs A → B (0 → Δθ), a backward law
/// B → A (Δθ → 0). Before t = 0 and after t = T the axis rests at the end positions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Movement<L> {
    law: L,
    stroke: f64,
    duration: f64,
}

impl<L: MotionLaw> Movement<L> {
    /// `law` over a stroke Δθ = `stroke` \[rad\] in `duration` T \[s\].
    ///
    /// # Errors
    /// [`ProfileError::Invalid`] if `stroke` or `duration` is not finite and > 0.
    pub fn new(law: L, stroke: f64, duration: f64) -> Result<Self, ProfileError> {
        check_positive("stroke", "> 0 rad", stroke)?;
        check_positive("duration", "> 0 s", duration)?;
        Ok(Self {
            law,
            stroke,
            duration,
        })
    }

    /// θ \[rad\], θ̇ [rad/s], θ̈ [rad/s²], θ⃛ [rad/s³] at time `t` \[s\] from the start.
    #[must_use]
    pub fn at(&self, t: f64) -> Kinematics {
        let (dth, tt) = (self.stroke, self.duration);
        let k = self.law.evaluate(self.scaled_time(t));
        Kinematics {
            position: 0.5 * dth * (k.position + 1.0),
            velocity: dth * k.velocity / tt,
            acceleration: 2.0 * dth * k.acceleration / (tt * tt),
            jerk: 4.0 * dth * k.jerk / (tt * tt * tt),
        }
    }

    /// Scaled time x = 2t/T − 1 (eq. 4).
    #[must_use]
    pub fn scaled_time(&self, t: f64) -> f64 {
        2.0 * t / self.duration - 1.0
    }

    /// The law.
    #[must_use]
    pub fn law(&self) -> &L {
        &self.law
    }

    /// Stroke Δθ \[rad\].
    #[must_use]
    pub fn stroke(&self) -> f64 {
        self.stroke
    }

    /// Duration T \[s\].
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.duration
    }
}

/// Which part of the point-to-point cycle a time falls in (the booleans x_AB, x_B, x_BA,
/// x_A of Vanbecelaere et al. 2022, §4.2).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Phase {
    /// Moving A → B.
    Forward,
    /// Resting in B.
    RestB,
    /// Moving B → A.
    Backward,
    /// Resting in A.
    RestA,
}

/// The state of the cycle at one time.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CycleSample {
    /// Which part of the cycle.
    pub phase: Phase,
    /// Time since the start of that part \[s\].
    pub phase_time: f64,
    /// θ \[rad\] from A and its derivatives.
    pub kinematics: Kinematics,
}

/// The repeating point-to-point cycle (eq. 22): A → B with the forward law in t_AB, rest in
/// B for t_B, B → A with the backward law in t_BA, rest in A for t_A.
///
/// ```
/// use ferrocam::profile::{Chebyshev, Direction, Phase, PtpCycle};
/// let cycle = PtpCycle::new(
///     Chebyshev::cheb5(Direction::Forward),
///     Chebyshev::cheb5(Direction::Backward),
///     ferrocam::reference::cycle(),
/// )?;
/// let s = cycle.at(0.1); // 100 ms: resting in B
/// assert_eq!(s.phase, Phase::RestB);
/// assert!((s.kinematics.position - ferrocam::reference::STROKE).abs() < 1e-12);
/// # Ok::<(), ferrocam::profile::ProfileError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PtpCycle<F, B> {
    forward: Movement<F>,
    backward: Movement<B>,
    times: CycleTimes,
}

impl<F: MotionLaw, B: MotionLaw> PtpCycle<F, B> {
    /// The cycle with `forward` for A → B and `backward` for B → A over `times`.
    ///
    /// # Errors
    /// [`ProfileError::Invalid`] if `times` do not validate, [`ProfileError::WrongDirection`]
    /// if `forward` is not a forward law or `backward` not a backward one.
    pub fn new(forward: F, backward: B, times: CycleTimes) -> Result<Self, ProfileError> {
        times.validate()?;
        for (movement, expected, got) in [
            ("A→B", Direction::Forward, forward.direction()),
            ("B→A", Direction::Backward, backward.direction()),
        ] {
            if got != expected {
                return Err(ProfileError::WrongDirection {
                    movement,
                    expected,
                    got,
                });
            }
        }
        Ok(Self {
            forward: Movement::new(forward, times.stroke, times.t_ab)?,
            backward: Movement::new(backward, times.stroke, times.t_ba)?,
            times,
        })
    }

    /// The state at time `t` \[s\] from the start of a cycle; the cycle repeats, so any `t`
    /// is taken modulo the period. A non-finite `t` gives NaN kinematics.
    #[must_use]
    pub fn at(&self, t: f64) -> CycleSample {
        let c = &self.times;
        let period = c.period();
        let mut rest = t - period * floor(t / period);
        let stroke = c.stroke;
        let phases = [
            (Phase::Forward, c.t_ab),
            (Phase::RestB, c.t_b),
            (Phase::Backward, c.t_ba),
            (Phase::RestA, c.t_a),
        ];
        let mut chosen = (Phase::RestA, rest);
        for (phase, length) in phases {
            if rest < length {
                chosen = (phase, rest);
                break;
            }
            rest -= length;
        }
        let (phase, phase_time) = chosen;
        let kinematics = if !t.is_finite() {
            Kinematics {
                position: f64::NAN,
                velocity: f64::NAN,
                acceleration: f64::NAN,
                jerk: f64::NAN,
            }
        } else {
            match phase {
                Phase::Forward => self.forward.at(phase_time),
                Phase::RestB => Kinematics::rest(stroke),
                Phase::Backward => self.backward.at(phase_time),
                Phase::RestA => Kinematics::rest(0.0),
            }
        };
        CycleSample {
            phase,
            phase_time,
            kinematics,
        }
    }

    /// The forward movement A → B.
    #[must_use]
    pub fn forward(&self) -> &Movement<F> {
        &self.forward
    }

    /// The backward movement B → A.
    #[must_use]
    pub fn backward(&self) -> &Movement<B> {
        &self.backward
    }

    /// The cycle times.
    #[must_use]
    pub fn times(&self) -> &CycleTimes {
        &self.times
    }
}
