//! Gear ratio and motor choice for the energy-optimal profile.

use alloc::string::String;
use alloc::vec::Vec;

use crate::numerics::maximize;
use crate::optimize::{OptimizeOptions, optimize_from};
use crate::profile::{Chebyshev, ClassicShape, Direction};

use super::{CycleFigures, CycleProblem, Gear, Motor, SizingError, classic_cycle, cycle_figures};
use super::{cycle_rms, optimized_cycle};

/// The gear ratio that minimises the cycle RMS ([`optimal_gear_ratio`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GearChoice {
    /// The optimal ratio G*.
    pub ratio: f64,
    /// Cycle RMS of the optimized profile at G* [N·m].
    pub rms: f64,
    /// Cycle RMS of the optimized profile at the configured ratio [N·m].
    pub configured_rms: f64,
    /// The cycle at G* with the optimum within the motor's limits (or the unconstrained
    /// optimum if none is within them).
    pub figures: CycleFigures,
    /// Whether the optimum at G* meets the torque–speed curve and the speed limit.
    pub within_limits: bool,
}

/// Tolerance of the ratio search, in ln G.
const RATIO_TOLERANCE: f64 = 1e-9;

/// The gear ratio in `range` (G_min, G_max) that minimises the cycle RMS of the T_RMS
/// optimum of `degree` (unconstrained: the limits are then checked at G*, and the figures
/// are those of the constrained optimum there), for `problem`'s load and cycle with
/// `motor` and the problem's gear efficiency. Brent's method on ln G.
///
/// For a constant load inertia J_l without load torque, T_m = (G J_r + J_l/G) θ̈ for any
/// profile, so G* = √(J_l/J_r) (the classic inertia match).
///
/// # Errors
/// [`SizingError::Invalid`] for a range that is not 0 < G_min < G_max (finite); the
/// optimizer's errors.
pub fn optimal_gear_ratio(
    problem: &CycleProblem,
    motor: &Motor,
    range: (f64, f64),
    degree: usize,
    options: &OptimizeOptions,
) -> Result<GearChoice, SizingError> {
    let (lo, hi) = range;
    crate::error::check_positive("gear range start", "> 0", lo)?;
    if !(hi.is_finite() && hi > lo) {
        return Err(SizingError::Invalid(crate::InvalidValue::new(
            "gear range end",
            "> its start",
            hi,
        )));
    }
    let efficiency = problem.forward.gear().efficiency;
    let configured = problem.forward.gear().ratio;
    let mut start = [
        Chebyshev::with_degree(Direction::Forward, degree)?,
        Chebyshev::with_degree(Direction::Backward, degree)?,
    ];
    let mut failure: Option<SizingError> = None;
    let rms_at = |ratio: f64, start: &mut [Chebyshev; 2]| -> Result<f64, SizingError> {
        let geared = problem.with_drive(motor, Gear::new(ratio, efficiency)?)?;
        let mut rms = [0.0; 2];
        for (k, d) in [Direction::Forward, Direction::Backward]
            .into_iter()
            .enumerate()
        {
            let o = optimize_from(geared.movement(d), &start[k], options)?;
            start[k] = o.profile;
            rms[k] = o.rms_after;
        }
        Ok(cycle_rms(&geared.times, rms, geared.holding))
    };
    let (log_ratio, _) = maximize(
        |u| match rms_at(crate::math::exp(u), &mut start) {
            Ok(rms) => -rms,
            Err(err) => {
                failure.get_or_insert(err);
                f64::NEG_INFINITY
            }
        },
        crate::math::ln(lo),
        crate::math::ln(hi),
        RATIO_TOLERANCE,
    );
    if let Some(err) = failure {
        return Err(err);
    }
    let ratio = crate::math::exp(log_ratio);
    let rms = rms_at(ratio, &mut start)?;
    let configured_rms = rms_at(configured, &mut start)?;
    let at = problem.with_drive(motor, Gear::new(ratio, efficiency)?)?;
    let (_, figures, within_limits) = optimized_cycle(&at, motor, degree, options)?;
    Ok(GearChoice {
        ratio,
        rms,
        configured_rms,
        figures,
        within_limits,
    })
}

/// A catalogue motor.
#[derive(Debug, Clone, PartialEq)]
pub struct CatalogueMotor {
    /// Its name.
    pub name: String,
    /// Its figures.
    pub motor: Motor,
}

/// One catalogue motor on the cycle with three profiles.
#[derive(Debug, Clone, PartialEq)]
pub struct MotorRating {
    /// The motor's name.
    pub name: String,
    /// The motor.
    pub motor: Motor,
    /// The energy-optimal profile within this motor's limits (its rotor inertia counts).
    pub optimized: CycleFigures,
    /// The cheb5 (3-4-5 polynomial) profile.
    pub cheb5: CycleFigures,
    /// The modified-sine law.
    pub modified_sine: CycleFigures,
}

/// Rates every motor of `catalogue` on `problem`'s load and cycle through `gear` with the
/// constrained optimum of `degree`, cheb5 and the modified sine, smallest rated torque
/// first.
///
/// # Errors
/// A motor that does not validate, and the optimizer's errors.
pub fn rate_motors(
    problem: &CycleProblem,
    catalogue: &[CatalogueMotor],
    gear: Gear,
    degree: usize,
    options: &OptimizeOptions,
) -> Result<Vec<MotorRating>, SizingError> {
    let mut ratings = Vec::with_capacity(catalogue.len());
    for entry in catalogue {
        let motor = entry.motor;
        let at = problem.with_drive(&motor, gear)?;
        let (_, optimized, _) = optimized_cycle(&at, &motor, degree, options)?;
        let cheb5 = cycle_figures(
            &at,
            &Chebyshev::cheb5(Direction::Forward),
            &Chebyshev::cheb5(Direction::Backward),
            &motor,
        )?;
        let modified_sine = classic_cycle(&at, &motor, ClassicShape::ModifiedSine)?;
        ratings.push(MotorRating {
            name: entry.name.clone(),
            motor,
            optimized,
            cheb5,
            modified_sine,
        });
    }
    ratings.sort_by(|a, b| a.motor.rated_torque.total_cmp(&b.motor.rated_torque));
    Ok(ratings)
}

/// The first rating (smallest rated torque, as [`rate_motors`] sorts) whose `profile`
/// passes.
#[must_use]
pub fn smallest_passing(
    ratings: &[MotorRating],
    profile: impl Fn(&MotorRating) -> &CycleFigures,
) -> Option<&MotorRating> {
    ratings.iter().find(|r| profile(r).verdict.passes())
}
