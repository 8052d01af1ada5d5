//! The cycle-time / RMS-torque trade-off: from the time-optimal minimum to three times it,
//! the constrained energy-optimal profile per degree, the shortest movement per degree
//! and the classic laws beside them.

use alloc::vec::Vec;

use crate::load::Load;
use crate::optimize::{
    ConstrainedError, OptimizeOptions, optimize, optimize_within_from, shortest_duration,
};
use crate::otg::{AxisState, Input, Limits, Mode, OtgTarget, plan};
use crate::profile::{Chebyshev, ClassicLaw, ClassicShape, Direction};
use crate::torque::LoadTorque;

use super::{CycleFigures, CycleProblem, Gear, Motor, SizingError, cycle_figures};

/// The shortest rest-to-rest movement over `stroke` \[rad\] (load side) of `load` that
/// `motor` through `gear` allows, from the time-optimal planner (bang-bang torque with a
/// speed-limited cruise, through [`crate::otg::plan`] without a torque-rate limit). The
/// only call of the planner in this module.
///
/// Limits: the constant peak torque and the speed limit. A torque–speed curve that lowers
/// the torque at speed is not modelled by the planner, so with one this is a lower bound.
/// The planner models a gear as lossless; with η < 1 it is given the motoring rule
/// throughout (the load side gets G η τ, and the rotor counts with η G² J_r), which
/// overstates the braking phases' loss, so the minimum is an upper bound by at most the
/// braking phases' gain (none for η = 1).
///
/// # Errors
/// [`SizingError::Otg`] if the planner rejects the move (e.g. a load torque beyond the
/// peak torque).
pub fn time_optimal_minimum<L: Load + ?Sized>(
    load: &L,
    stroke: f64,
    motor: &Motor,
    gear: Gear,
    load_torque: LoadTorque,
    direction: Direction,
) -> Result<f64, SizingError> {
    let (from, to) = match direction {
        Direction::Forward => (0.0, stroke),
        Direction::Backward => (stroke, 0.0),
    };
    let limits = Limits::symmetric(None, motor.peak_torque, motor.max_speed / gear.ratio);
    let inertia = gear.efficiency * gear.ratio * gear.ratio * motor.rotor_inertia;
    let gear = gear.ratio * gear.efficiency;
    match load_torque {
        LoadTorque::Include => rest_to_rest(load, inertia, gear, limits, (from, to)),
        LoadTorque::Neglect => rest_to_rest(WithoutTorque(load), inertia, gear, limits, (from, to)),
    }
}

/// The time-optimal rest-to-rest duration \[s\] of `load` from `from` to `to`.
fn rest_to_rest<M: Load>(
    load: M,
    inertia: f64,
    gear: f64,
    limits: Limits,
    (from, to): (f64, f64),
) -> Result<f64, SizingError> {
    let start = AxisState {
        position: from,
        speed: 0.0,
        torque: load.torque(from) / gear,
    };
    let input = Input {
        load,
        inertia,
        gear,
        start,
        target: OtgTarget {
            position: to,
            speed: 0.0,
        },
        limits,
        mode: Mode::Continuous,
    };
    Ok(plan(&input)?.duration())
}

/// A load with its torque left out.
struct WithoutTorque<'a, L: ?Sized>(&'a L);

impl<L: Load + ?Sized> Load for WithoutTorque<'_, L> {
    fn inertia(&self, theta: f64) -> (f64, f64) {
        self.0.inertia(theta)
    }
    fn domain(&self) -> Option<(f64, f64)> {
        self.0.domain()
    }
    fn is_constant(&self) -> bool {
        self.0.is_constant()
    }
}

/// A motion law of the trade-off.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Law {
    /// The energy-optimal Chebyshev profile of this degree within the limits (5: cheb5).
    Chebyshev(usize),
    /// A classic law.
    Classic(ClassicShape),
}

/// One point of the trade-off: a cycle with both movements at `factor` times their
/// time-optimal minimum (dwells as configured).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParetoPoint {
    /// The law.
    pub law: Law,
    /// t_AB / (time-optimal t_AB); also t_BA / (time-optimal t_BA), except at a degree's
    /// shortest movement, where each has its own.
    pub factor: f64,
    /// Forward movement time \[s\].
    pub t_ab: f64,
    /// Backward movement time \[s\].
    pub t_ba: f64,
    /// The whole cycle \[s\].
    pub cycle_time: f64,
    /// RMS torque over the cycle [N·m].
    pub rms: f64,
    /// Peak torque over the cycle [N·m].
    pub peak: f64,
    /// Whether the law meets the torque–speed curve and the speed limit (the thermal
    /// limit is the motor's rating, not a limit of the law).
    pub feasible: bool,
}

/// The shortest movements of one degree ([`shortest_duration`], both ways).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ShortestCycle {
    /// The degree.
    pub degree: usize,
    /// Shortest forward and backward movement times \[s\].
    pub durations: [f64; 2],
}

/// The whole trade-off ([`tradeoff`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Tradeoff {
    /// Time-optimal forward and backward movement times \[s\] ([`time_optimal_minimum`]).
    pub time_optimal: [f64; 2],
    /// Per degree, its shortest movements.
    pub shortest: Vec<ShortestCycle>,
    /// The points, per law from the longest time to the shortest.
    pub points: Vec<ParetoPoint>,
}

/// The classic laws of the trade-off and the catalogue ranking.
pub const CLASSIC_LAWS: [ClassicShape; 3] = [
    ClassicShape::Trapezoidal,
    ClassicShape::Cycloidal,
    ClassicShape::ModifiedSine,
];

/// Most sweep steps of [`tradeoff`].
pub const MAX_STEPS: usize = 200;

/// The trade-off of `problem`'s cycle (its load `load` on the load side) for `motor`
/// through the problem's gear: `steps` ≥ 2 movement-time factors from 1 to 3 of the
/// time-optimal minimum, for each Chebyshev degree of `degrees` the constrained optimum
/// (infeasible below its shortest movement, then the unconstrained optimum's figures are
/// given) plus its shortest movement as the left end, and [`CLASSIC_LAWS`].
///
/// # Errors
/// [`SizingError::Invalid`] for `steps` outside 2..=[`MAX_STEPS`] or a degree outside
/// 5..=31, and the errors of the optimizers and the planner.
pub fn tradeoff<L: Load + ?Sized>(
    load: &L,
    problem: &CycleProblem,
    motor: &Motor,
    load_torque: LoadTorque,
    degrees: &[usize],
    steps: usize,
    options: &OptimizeOptions,
) -> Result<Tradeoff, SizingError> {
    if !(2..=MAX_STEPS).contains(&steps) {
        return Err(SizingError::Invalid(crate::InvalidValue::new(
            "steps",
            "between 2 and 200",
            steps as f64,
        )));
    }
    let gear = problem.forward.gear();
    let stroke = problem.times.stroke;
    let time_optimal = [Direction::Forward, Direction::Backward]
        .map(|d| time_optimal_minimum(load, stroke, motor, gear, load_torque, d));
    let time_optimal = [time_optimal[0].clone()?, time_optimal[1].clone()?];
    let factors: Vec<f64> = (0..steps)
        .rev()
        .map(|i| 1.0 + 2.0 * i as f64 / (steps - 1) as f64)
        .collect();
    let mut points = Vec::new();
    let mut shortest = Vec::new();
    let point = |law, factor, times: &CycleProblem, figures: &CycleFigures, feasible| ParetoPoint {
        law,
        factor,
        t_ab: times.times.t_ab,
        t_ba: times.times.t_ba,
        cycle_time: times.times.period(),
        rms: figures.rms_torque,
        peak: figures.peak_torque,
        feasible,
    };
    for &degree in degrees {
        let mut best = [
            Chebyshev::with_degree(Direction::Forward, degree)?,
            Chebyshev::with_degree(Direction::Backward, degree)?,
        ];
        let short = [Direction::Forward, Direction::Backward]
            .map(|d| shortest_duration(problem.movement(d), motor, d, degree, options));
        let short = [short[0].clone()?, short[1].clone()?];
        let durations = [short[0].duration, short[1].duration];
        shortest.push(ShortestCycle { degree, durations });
        for &factor in &factors {
            let at = problem.with_times(factor * time_optimal[0], factor * time_optimal[1])?;
            let (_, figures, feasible) = within_limits(&at, motor, &mut best, durations, options)?;
            points.push(point(
                Law::Chebyshev(degree),
                factor,
                &at,
                &figures,
                feasible,
            ));
        }
        let at = problem.with_times(durations[0], durations[1])?;
        let figures = cycle_figures(&at, &short[0].profile, &short[1].profile, motor)?;
        let factor = durations[0] / time_optimal[0];
        points.push(point(Law::Chebyshev(degree), factor, &at, &figures, true));
    }
    for shape in CLASSIC_LAWS {
        for &factor in &factors {
            let at = problem.with_times(factor * time_optimal[0], factor * time_optimal[1])?;
            let figures = classic_cycle(&at, motor, shape)?;
            let feasible = !(figures.verdict.peak || figures.verdict.speed);
            points.push(point(Law::Classic(shape), factor, &at, &figures, feasible));
        }
    }
    Ok(Tradeoff {
        time_optimal,
        shortest,
        points,
    })
}

/// The cycle of a classic law both ways.
///
/// # Errors
/// As [`cycle_figures`].
pub fn classic_cycle(
    problem: &CycleProblem,
    motor: &Motor,
    shape: ClassicShape,
) -> Result<CycleFigures, SizingError> {
    Ok(cycle_figures(
        problem,
        &ClassicLaw::new(shape, Direction::Forward),
        &ClassicLaw::new(shape, Direction::Backward),
        motor,
    )?)
}

/// The constrained optimum both ways from the profiles `start` (updated to the result),
/// with its figures; the unconstrained optimum and `false` where a movement is shorter than
/// `shortest` allows or the constrained search found nothing.
fn within_limits(
    problem: &CycleProblem,
    motor: &Motor,
    start: &mut [Chebyshev; 2],
    shortest: [f64; 2],
    options: &OptimizeOptions,
) -> Result<([Chebyshev; 2], CycleFigures, bool), SizingError> {
    let mut feasible = true;
    let mut laws = *start;
    for (k, direction) in [Direction::Forward, Direction::Backward]
        .into_iter()
        .enumerate()
    {
        let movement = problem.movement(direction);
        let reachable = movement.duration() >= shortest[k] * (1.0 + 1e-9);
        let solved = if reachable {
            match optimize_within_from(movement, motor, &start[k], options) {
                Ok(r) => Some(r.profile),
                Err(ConstrainedError::Infeasible { .. }) => None,
                Err(err) => return Err(err.into()),
            }
        } else {
            None
        };
        laws[k] = match solved {
            Some(profile) => {
                start[k] = profile;
                profile
            }
            None => {
                feasible = false;
                optimize(movement, direction, start[k].degree(), options)?.profile
            }
        };
    }
    let figures = cycle_figures(problem, &laws[0], &laws[1], motor)?;
    Ok((laws, figures, feasible))
}

/// The constrained optimum of degree `degree` both ways over `problem`'s times: the
/// profiles, their figures, and whether they meet the limits (if not, the unconstrained
/// optimum).
///
/// # Errors
/// As [`tradeoff`].
pub fn optimized_cycle(
    problem: &CycleProblem,
    motor: &Motor,
    degree: usize,
    options: &OptimizeOptions,
) -> Result<([Chebyshev; 2], CycleFigures, bool), SizingError> {
    let mut start = [
        Chebyshev::with_degree(Direction::Forward, degree)?,
        Chebyshev::with_degree(Direction::Backward, degree)?,
    ];
    within_limits(problem, motor, &mut start, [0.0; 2], options)
}
