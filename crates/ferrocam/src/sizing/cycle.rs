//! Figures of a whole point-to-point cycle against a motor: RMS torque with the dwells and
//! their holding torque, peaks, operating points and the verdict.

use crate::load::Load;
use crate::machine::CycleTimes;
use crate::math::sqrt;
use crate::optimize::{Utilisation, utilisation};
use crate::profile::{Direction, MotionLaw};
use crate::torque::{LoadTorque, TorqueError, TorqueProblem};

use super::{Gear, Motor};

/// The two movement objectives of a cycle for one drive, set up once: the load's series
/// are fitted once and shared; duration and drive are cheap to change
/// ([`TorqueProblem::with_duration`], [`TorqueProblem::with_drive`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CycleProblem {
    /// A → B in t_AB.
    pub forward: TorqueProblem,
    /// B → A in t_BA.
    pub backward: TorqueProblem,
    /// The cycle (stroke on the load side).
    pub times: CycleTimes,
    /// Motor torque holding the load at rest in A and in B [N·m] (T_l/(G η), the motoring
    /// rule of [`Gear`]; 0 when the load torque is neglected).
    pub holding: [f64; 2],
}

impl CycleProblem {
    /// The cycle `times` of `load` (load side) driven by `motor` through `gear`.
    ///
    /// # Errors
    /// As [`TorqueProblem::for_cycle`] and [`TorqueProblem::with_drive`].
    pub fn new<L: Load + ?Sized>(
        load: &L,
        times: &CycleTimes,
        motor: &Motor,
        gear: Gear,
        load_torque: LoadTorque,
    ) -> Result<Self, TorqueError> {
        motor.validate()?;
        let forward = TorqueProblem::for_cycle(
            load,
            motor.rotor_inertia,
            times,
            Direction::Forward,
            load_torque,
        )?
        .with_drive(motor.rotor_inertia, gear)?;
        let hold = |theta: f64| match load_torque {
            LoadTorque::Include => load.torque(theta) * gear.reflection(0.0),
            LoadTorque::Neglect => 0.0,
        };
        Ok(Self {
            forward,
            backward: forward.with_duration(times.t_ba)?,
            times: *times,
            holding: [hold(0.0), hold(times.stroke)],
        })
    }

    /// The same cycle with other movement times (dwells kept).
    ///
    /// # Errors
    /// [`TorqueError::Invalid`] for a time that is not finite and > 0.
    pub fn with_times(&self, t_ab: f64, t_ba: f64) -> Result<Self, TorqueError> {
        Ok(Self {
            forward: self.forward.with_duration(t_ab)?,
            backward: self.backward.with_duration(t_ba)?,
            times: CycleTimes {
                t_ab,
                t_ba,
                ..self.times
            },
            holding: self.holding,
        })
    }

    /// The same cycle driven by `motor` through `gear` (holding torques re-reflected).
    ///
    /// # Errors
    /// As [`TorqueProblem::with_drive`].
    pub fn with_drive(&self, motor: &Motor, gear: Gear) -> Result<Self, TorqueError> {
        motor.validate()?;
        let old = self.forward.gear().reflection(0.0);
        let new = gear.reflection(0.0);
        Ok(Self {
            forward: self.forward.with_drive(motor.rotor_inertia, gear)?,
            backward: self.backward.with_drive(motor.rotor_inertia, gear)?,
            times: self.times,
            holding: self.holding.map(|h| h / old * new),
        })
    }

    /// The objective of one movement.
    #[must_use]
    pub fn movement(&self, direction: Direction) -> &TorqueProblem {
        match direction {
            Direction::Forward => &self.forward,
            Direction::Backward => &self.backward,
        }
    }
}

/// RMS over the whole cycle [N·m] from the movements' RMS values `rms` (forward, backward)
/// and the holding torques `holding` (in A, in B):
/// T_RMS² = (t_AB T_AB² + t_B T_B² + t_BA T_BA² + t_A T_A²) / (t_AB + t_B + t_BA + t_A).
#[must_use]
pub fn cycle_rms(times: &CycleTimes, rms: [f64; 2], holding: [f64; 2]) -> f64 {
    let sum = times.t_ab * rms[0] * rms[0]
        + times.t_b * holding[1] * holding[1]
        + times.t_ba * rms[1] * rms[1]
        + times.t_a * holding[0] * holding[0];
    sqrt(sum / times.period())
}

/// One movement against the motor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MovementFigures {
    /// T_RMS over the movement [N·m].
    pub rms: f64,
    /// max |T| [N·m].
    pub peak: f64,
    /// Time of the peak from the movement's start \[s\].
    pub peak_time: f64,
    /// Torque and speed against the torque–speed curve and the speed limit.
    pub utilisation: Utilisation,
}

/// What fails, if anything.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Verdict {
    /// Cycle RMS above the rated torque.
    pub thermal: bool,
    /// Torque above the torque–speed curve somewhere.
    pub peak: bool,
    /// Speed above the limit somewhere.
    pub speed: bool,
}

impl Verdict {
    /// Nothing fails.
    #[must_use]
    pub fn passes(&self) -> bool {
        !(self.thermal || self.peak || self.speed)
    }
}

impl core::fmt::Display for Verdict {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        if self.passes() {
            return f.write_str("passes");
        }
        f.write_str("fails:")?;
        for (failed, what) in [
            (self.thermal, " thermal (RMS above rated torque)"),
            (self.peak, " peak (torque above the torque-speed curve)"),
            (self.speed, " speed (above the maximum speed)"),
        ] {
            if failed {
                f.write_str(what)?;
            }
        }
        Ok(())
    }
}

/// A cycle against a motor.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CycleFigures {
    /// A → B.
    pub forward: MovementFigures,
    /// B → A.
    pub backward: MovementFigures,
    /// Holding torque in A and in B [N·m].
    pub holding: [f64; 2],
    /// RMS over the whole cycle, dwells with their holding torque included [N·m].
    pub rms_torque: f64,
    /// max |T| over the cycle [N·m].
    pub peak_torque: f64,
    /// max |θ̇_m| over the cycle \[rad/s\].
    pub peak_speed: f64,
    /// RMS / rated torque (≤ 1 passes).
    pub thermal_utilisation: f64,
    /// Peak torque / peak torque at standstill.
    pub peak_utilisation: f64,
    /// max |T| / T_peak(|θ̇_m|) against the torque–speed curve (≤ 1 passes).
    pub curve_utilisation: f64,
    /// Peak speed / maximum speed (≤ 1 passes).
    pub speed_utilisation: f64,
    /// What fails.
    pub verdict: Verdict,
}

/// The figures of `forward` and `backward` over `problem`'s cycle against `motor` (whose
/// drive `problem` models). A ratio counts as met up to 1 + 1e-9 (the constrained optimizer
/// meets limits to 1e-10).
///
/// # Errors
/// As [`TorqueProblem::figures`].
pub fn cycle_figures(
    problem: &CycleProblem,
    forward: &impl MotionLaw,
    backward: &impl MotionLaw,
    motor: &Motor,
) -> Result<CycleFigures, TorqueError> {
    let one = |p: &TorqueProblem, law: &dyn DynLaw| -> Result<MovementFigures, TorqueError> {
        let f = law.figures(p)?;
        Ok(MovementFigures {
            rms: f.rms,
            peak: f.peak,
            peak_time: f.peak_time,
            utilisation: law.utilisation(p, motor),
        })
    };
    let fwd = one(&problem.forward, &forward)?;
    let bwd = one(&problem.backward, &backward)?;
    let hold_peak = problem.holding[0].abs().max(problem.holding[1].abs());
    let rms_torque = cycle_rms(&problem.times, [fwd.rms, bwd.rms], problem.holding);
    let peak_torque = fwd.peak.max(bwd.peak).max(hold_peak);
    let peak_speed = fwd.utilisation.peak_speed.max(bwd.utilisation.peak_speed);
    let curve_utilisation = fwd
        .utilisation
        .torque
        .max(bwd.utilisation.torque)
        .max(hold_peak / motor.peak_torque_at(0.0));
    let speed_utilisation = peak_speed / motor.max_speed;
    let thermal_utilisation = rms_torque / motor.rated_torque;
    let met = |u: f64| u <= 1.0 + 1e-9;
    Ok(CycleFigures {
        forward: fwd,
        backward: bwd,
        holding: problem.holding,
        rms_torque,
        peak_torque,
        peak_speed,
        thermal_utilisation,
        peak_utilisation: peak_torque / motor.peak_torque,
        curve_utilisation,
        speed_utilisation,
        verdict: Verdict {
            thermal: !met(thermal_utilisation),
            peak: !met(curve_utilisation),
            speed: !met(speed_utilisation),
        },
    })
}

/// A motion law behind a reference, for the closures above.
trait DynLaw {
    fn figures(&self, p: &TorqueProblem) -> Result<crate::torque::TorqueFigures, TorqueError>;
    fn utilisation(&self, p: &TorqueProblem, motor: &Motor) -> Utilisation;
}

impl<M: MotionLaw> DynLaw for &M {
    fn figures(&self, p: &TorqueProblem) -> Result<crate::torque::TorqueFigures, TorqueError> {
        p.figures(*self)
    }
    fn utilisation(&self, p: &TorqueProblem, motor: &Motor) -> Utilisation {
        utilisation(p, *self, motor)
    }
}

/// One operating point of the motor: speed and torque at a time of the cycle.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OperatingPoint {
    /// Time from the start of the cycle \[s\].
    pub time: f64,
    /// Motor speed θ̇_m \[rad/s\] (negative on the way back).
    pub speed: f64,
    /// Motor torque [N·m].
    pub torque: f64,
}

/// Most points per movement of [`operating_points`].
#[cfg(feature = "alloc")]
pub const MAX_OPERATING_POINTS: usize = 100_000;

/// The motor's operating points along both movements of `problem`'s cycle, `per_movement`
/// (2..=[`MAX_OPERATING_POINTS`]) evenly spaced in time over each, the dwells' holding
/// torque at their start: what to lay over the torque–speed curve.
///
/// # Errors
/// [`crate::InvalidValue`] naming `per_movement` outside its range.
#[cfg(feature = "alloc")]
pub fn operating_points(
    problem: &CycleProblem,
    forward: &impl MotionLaw,
    backward: &impl MotionLaw,
    per_movement: usize,
) -> Result<alloc::vec::Vec<OperatingPoint>, crate::InvalidValue> {
    if !(2..=MAX_OPERATING_POINTS).contains(&per_movement) {
        return Err(crate::InvalidValue::new(
            "per_movement",
            "between 2 and 100000",
            per_movement as f64,
        ));
    }
    let c = &problem.times;
    let mut out = alloc::vec::Vec::with_capacity(2 * per_movement + 2);
    let mut movement = |p: &TorqueProblem, law: &dyn Fn(f64) -> (f64, f64), start: f64| {
        for i in 0..per_movement {
            let x = -1.0 + 2.0 * i as f64 / (per_movement - 1) as f64;
            let (torque, velocity) = law(x);
            out.push(OperatingPoint {
                time: start + 0.5 * p.duration() * (x + 1.0),
                speed: p.speed_scale() * velocity,
                torque,
            });
        }
    };
    let f = |x: f64| {
        (
            problem.forward.torque_at(forward, x),
            forward.evaluate(x).velocity,
        )
    };
    let b = |x: f64| {
        (
            problem.backward.torque_at(backward, x),
            backward.evaluate(x).velocity,
        )
    };
    movement(&problem.forward, &f, 0.0);
    movement(&problem.backward, &b, c.t_ab + c.t_b);
    for (time, torque) in [
        (c.t_ab, problem.holding[1]),
        (c.period() - c.t_a, problem.holding[0]),
    ] {
        out.push(OperatingPoint {
            time,
            speed: 0.0,
            torque,
        });
    }
    Ok(out)
}
