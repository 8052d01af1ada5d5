//! `ferrocam.otg`: time-optimal trajectories of one axis (A. Bäckström, "Time-Optimal
//! Control by Iterating Forward and Backward in Time", MSc thesis, Department of Automatic
//! Control, Lund University, 2014): one call for one move through the library's front door
//! `otg::plan`, and a batch call over arrays of moves, planned in parallel.

use std::num::NonZeroUsize;
use std::sync::Mutex;

use ferrocam::load::ConstantLoad;
use ferrocam::otg::{
    self, AxisState, Bounds, Control, Input, Limits, Mode, OtgError, OtgTarget, Sample, Trajectory,
};
use numpy::{IntoPyArray, PyArrayMethods};
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyFloat, PyInt, PyList};

use crate::args::{Floats, common_length, floats_or_scalar};
use crate::errors::{self, argument};
use crate::load::{LoadModel, PyLoad};

type Planned<'a> = Trajectory<'a, LoadModel>;

self_cell::self_cell!(
    /// A planned move: the input it owns and the trajectory that borrows it.
    struct Move {
        owner: Input<LoadModel>,
        #[covariant]
        dependent: Planned,
    }
);

/// A planned time-optimal trajectory: its duration, its state at any time, samples on a
/// grid, its phases and its checks. Times in s, positions in rad, speeds in rad/s, torques
/// in N·m, torque rates in N·m/s.
#[pyclass(module = "ferrocam", name = "Trajectory", frozen)]
pub struct PyTrajectory {
    planned: Move,
}

/// States as a dict of arrays: "time" from `times`, and "position", "speed", "torque" and
/// "torque_rate" from `samples` — 1-D for one axis (`axes` None), else of shape
/// (len(times), axes) with the axes of one time in a row.
pub(crate) fn samples_dict<'py>(
    py: Python<'py>,
    times: &[f64],
    samples: &[Sample],
    axes: Option<usize>,
) -> PyResult<Bound<'py, PyDict>> {
    let column = |f: fn(&Sample) -> f64| -> PyResult<Bound<'py, PyAny>> {
        let values = samples.iter().map(f).collect::<Vec<f64>>().into_pyarray(py);
        Ok(match axes {
            None => values.into_any(),
            Some(n) => values.reshape([times.len(), n])?.into_any(),
        })
    };
    let d = PyDict::new(py);
    d.set_item("time", times.to_vec().into_pyarray(py))?;
    d.set_item("position", column(|s| s.position)?)?;
    d.set_item("speed", column(|s| s.speed)?)?;
    d.set_item("torque", column(|s| s.torque)?)?;
    d.set_item("torque_rate", column(|s| s.torque_rate)?)?;
    Ok(d)
}

/// The times of one axis's samples.
fn times_of(samples: &[Sample]) -> Vec<f64> {
    samples.iter().map(|s| s.time).collect()
}

/// Whether `t` is a Python number (not an array): `at` then answers with numbers.
pub(crate) fn is_number(t: &Bound<'_, PyAny>) -> bool {
    t.is_instance_of::<PyFloat>() || t.is_instance_of::<PyInt>()
}

/// The phases of `traj` as `Trajectory.phases` lists them.
pub(crate) fn phase_list(traj: &Trajectory<'_, LoadModel>) -> Vec<(f64, &'static str, f64)> {
    traj.phases()
        .map(|p| match p.control {
            Control::TorqueRate(u) => (p.duration, "torque_rate", u),
            Control::Torque(t) => (p.duration, "torque", t),
            Control::Cruise(w) => (p.duration, "cruise", w),
            Control::Line(_) => (p.duration, "line", f64::NAN),
        })
        .collect()
}

/// Arrays longer than this are evaluated with the GIL released.
pub(crate) const DETACH_FROM: usize = 256;

#[pymethods]
impl PyTrajectory {
    /// Duration [s]: exact in continuous mode, whole samples in sampled mode.
    #[getter]
    fn duration(&self) -> f64 {
        self.planned.borrow_dependent().duration()
    }

    /// The continuous time-optimal duration [s] (in sampled mode, the lower bound the
    /// sampled trajectory is measured against).
    #[getter]
    fn continuous_duration(&self) -> PyResult<f64> {
        self.planned
            .borrow_dependent()
            .continuous_duration()
            .map_err(errors::otg)
    }

    /// Which planner produced it, e.g. "constant dynamics, continuous".
    #[getter]
    fn planner(&self) -> &'static str {
        self.planned.borrow_dependent().planner().name()
    }

    /// The sample time h [s] of a sampled trajectory, None in continuous mode.
    #[getter]
    fn sample_time(&self) -> Option<f64> {
        self.planned.borrow_dependent().sample_time()
    }

    /// The state at time `t` [s] (a number or a 1-D array): a dict with "time",
    /// "position", "speed", "torque" and "torque_rate" — floats for a number, arrays for an
    /// array. Before 0 the start, after the end the target.
    fn at<'py>(&self, py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
        let traj = self.planned.borrow_dependent();
        if is_number(t) {
            let s = traj.at(t.extract()?).map_err(errors::otg)?;
            let d = PyDict::new(py);
            d.set_item("time", s.time)?;
            d.set_item("position", s.position)?;
            d.set_item("speed", s.speed)?;
            d.set_item("torque", s.torque)?;
            d.set_item("torque_rate", s.torque_rate)?;
            return Ok(d);
        }
        let times = floats_or_scalar(t, "t")?;
        let values = times.values();
        let run = || {
            values
                .iter()
                .map(|&t| traj.at(t))
                .collect::<Result<Vec<_>, _>>()
        };
        let samples = if values.len() >= DETACH_FROM {
            py.detach(run)
        } else {
            run()
        }
        .map_err(errors::otg)?;
        samples_dict(py, &times_of(&samples), &samples, None)
    }

    /// The trajectory on the grid t = 0, h, 2h, … and its end at t = duration, as a dict of
    /// arrays ("time", "position", "speed", "torque", "torque_rate"); `h` [s] > 0.
    fn samples<'py>(&self, py: Python<'py>, h: f64) -> PyResult<Bound<'py, PyDict>> {
        let traj = self.planned.borrow_dependent();
        let samples = py.detach(|| traj.samples(h)).map_err(errors::otg)?;
        samples_dict(py, &times_of(&samples), &samples, None)
    }

    /// The phases in order: a list of (duration [s], kind, value) with kind "torque_rate"
    /// (value in N·m/s), "torque" (N·m, held at a limit), "cruise" (the speed, rad/s) or
    /// "line" (a straight line in joint space, which one axis of this planner never makes;
    /// value NaN).
    fn phases(&self) -> Vec<(f64, &'static str, f64)> {
        phase_list(self.planned.borrow_dependent())
    }

    /// The largest violation of the limits along the trajectory, relative to the limit it
    /// breaks; 0 if all hold.
    fn limit_violation(&self, py: Python<'_>) -> PyResult<f64> {
        let traj = self.planned.borrow_dependent();
        py.detach(|| traj.limit_violation()).map_err(errors::otg)
    }

    /// How far the end lies from the target: the largest of the position [rad], speed
    /// [rad/s] and torque [N·m] errors.
    fn final_error(&self, py: Python<'_>) -> PyResult<f64> {
        let traj = self.planned.borrow_dependent();
        py.detach(|| traj.final_error()).map_err(errors::otg)
    }

    fn __repr__(&self) -> String {
        let traj = self.planned.borrow_dependent();
        format!(
            "<ferrocam.Trajectory {:.9} s, {}>",
            traj.duration(),
            traj.planner().name()
        )
    }
}

/// The mode of `mode` ("continuous" or "sampled") and `sample_time` [s] (for "sampled"
/// only).
pub(crate) fn parse_mode(mode: &str, sample_time: Option<f64>) -> PyResult<Mode> {
    match (mode, sample_time) {
        ("continuous", None) => Ok(Mode::Continuous),
        ("sampled", Some(h)) => Ok(Mode::Sampled { sample_time: h }),
        ("sampled", None) => Err(argument("mode \"sampled\" needs sample_time [s]")),
        ("continuous", Some(_)) => Err(argument(
            "sample_time is for mode=\"sampled\"; mode \"continuous\" has none",
        )),
        (other, _) => Err(argument(format!(
            "mode must be \"continuous\" or \"sampled\", got {other:?}"
        ))),
    }
}

/// The load of an axis: `load`, or none (J is the axis's own inertia).
pub(crate) fn axis_load(load: Option<&PyLoad>) -> PyResult<LoadModel> {
    Ok(match load {
        Some(l) => l.model.clone(),
        None => LoadModel::Constant(ConstantLoad::new(0.0).map_err(errors::otg)?),
    })
}

/// Bounds [min, max] from a symmetric limit and an optional separate minimum.
pub(crate) fn bounds(limit: f64, min: Option<f64>) -> Bounds {
    Bounds {
        min: min.unwrap_or(-limit),
        max: limit,
    }
}

/// Plans the time-optimal move of one axis J(θ) θ̈ + ½ J'(θ) θ̇² + T_l(θ) = G τ with
/// J(θ) = `inertia` + J_l(θ) of `load` (none: J = `inertia`), from the start state
/// (position [rad], speed [rad/s], motor torque [N·m]) to the target (position, speed; the
/// torque then holds the load), within |u| ≤ `torque_rate` [N·m/s] (None: no torque-rate
/// limit), |τ| ≤ `torque` [N·m] and |ω| ≤ `speed` [rad/s] — with `*_min` for separate lower
/// limits. `mode` is "continuous" (exact switching instants) or "sampled" (whole samples of
/// `sample_time` [s]). Returns a Trajectory; raises OtgError with the planner's reason.
#[pyfunction]
#[pyo3(signature = (
    start_position, start_velocity, start_torque, target_position, target_velocity,
    torque_rate, torque, speed, inertia=1.0, gear=1.0, *, load=None, mode="continuous",
    sample_time=None, torque_rate_min=None, torque_min=None, speed_min=None
))]
#[allow(clippy::too_many_arguments)]
fn otg_plan(
    py: Python<'_>,
    start_position: f64,
    start_velocity: f64,
    start_torque: f64,
    target_position: f64,
    target_velocity: f64,
    torque_rate: Option<f64>,
    torque: f64,
    speed: f64,
    inertia: f64,
    gear: f64,
    load: Option<PyRef<'_, PyLoad>>,
    mode: &str,
    sample_time: Option<f64>,
    torque_rate_min: Option<f64>,
    torque_min: Option<f64>,
    speed_min: Option<f64>,
) -> PyResult<PyTrajectory> {
    let mode = parse_mode(mode, sample_time)?;
    let load = axis_load(load.as_deref())?;
    let fast = load.is_constant_model() && mode == Mode::Continuous;
    let input = Input {
        load,
        inertia,
        gear,
        start: AxisState {
            position: start_position,
            speed: start_velocity,
            torque: start_torque,
        },
        target: OtgTarget {
            position: target_position,
            speed: target_velocity,
        },
        limits: Limits {
            torque_rate: torque_rate.map(|u| bounds(u, torque_rate_min)),
            torque: bounds(torque, torque_min),
            speed: bounds(speed, speed_min),
        },
        mode,
    };
    let plan = move || Move::try_new(input, otg::plan);
    // The closed-form planner takes about a microsecond: releasing the GIL would cost a
    // good part of that. The others take milliseconds.
    let planned = if fast { plan() } else { py.detach(plan) }.map_err(errors::otg)?;
    Ok(PyTrajectory { planned })
}

/// The arguments of the batch cases: each column holds one value per case, or one value
/// for every case (its stride is then 0).
struct Batch<'a> {
    columns: [(&'a [f64], usize); 10],
}

impl<'a> Batch<'a> {
    fn new(columns: [&'a [f64]; 10]) -> Self {
        Self {
            columns: columns.map(|c| (c, usize::from(c.len() != 1))),
        }
    }

    /// The continuous duration of case `i` [s].
    fn duration(&self, i: usize) -> Result<f64, OtgError> {
        let v = |k: usize| {
            let (c, stride) = self.columns[k];
            c[i * stride]
        };
        let input = Input {
            load: ConstantLoad::new(v(8))?,
            inertia: 0.0,
            gear: v(9),
            start: AxisState {
                position: v(0),
                speed: v(1),
                torque: v(2),
            },
            target: OtgTarget {
                position: v(3),
                speed: v(4),
            },
            limits: Limits::symmetric(Some(v(5)), v(6), v(7)),
            mode: Mode::Continuous,
        };
        // Read the duration where the plan lies (moving the trajectory out of the result
        // would copy its ~500 bytes once more per case).
        match &otg::plan(&input) {
            Ok(trajectory) => Ok(trajectory.duration()),
            Err(e) => Err(e.clone()),
        }
    }

    /// Cases `from..from + durations.len()`: their durations, NaN and (with `reasons`)
    /// the library's message where a case has no plan.
    fn run(&self, from: usize, durations: &mut [f64], reasons: Option<&mut [Option<String>]>) {
        match reasons {
            Some(reasons) => {
                for (k, (d, r)) in durations.iter_mut().zip(reasons).enumerate() {
                    match self.duration(from + k) {
                        Ok(t) => *d = t,
                        Err(e) => {
                            *d = f64::NAN;
                            *r = Some(e.to_string());
                        }
                    }
                }
            }
            None => {
                for (k, d) in durations.iter_mut().enumerate() {
                    *d = self.duration(from + k).unwrap_or(f64::NAN);
                }
            }
        }
    }

    /// All cases on `workers` threads (the calling one among them), which take blocks of
    /// [`BLOCK`] cases in turn until none is left: a thread that the machine's other work
    /// slows down takes fewer blocks instead of holding up the end.
    fn run_parallel(
        &self,
        workers: usize,
        durations: &mut [f64],
        reasons: Option<&mut [Option<String>]>,
    ) {
        type Block<'d> = (usize, (&'d mut [f64], Option<&'d mut [Option<String>]>));
        let reason_blocks = reasons
            .into_iter()
            .flat_map(|r| r.chunks_mut(BLOCK))
            .map(Some)
            .chain(std::iter::repeat_with(|| None));
        let blocks = Mutex::new(durations.chunks_mut(BLOCK).zip(reason_blocks).enumerate());
        let work = || {
            loop {
                let next: Option<Block<'_>> = blocks
                    .lock()
                    .unwrap_or_else(std::sync::PoisonError::into_inner)
                    .next();
                let Some((k, (d, r))) = next else { break };
                self.run(k * BLOCK, d, r);
            }
        };
        std::thread::scope(|scope| {
            for _ in 1..workers {
                scope.spawn(work);
            }
            work();
        });
    }
}

/// Cases a thread takes at a time (about a millisecond of planning).
const BLOCK: usize = 1024;

/// Cases per thread below which the batch stays on one thread.
const CASES_PER_THREAD: usize = 2048;

/// Plans many one-axis moves with constant inertia in one call: equal-length 1-D float
/// arrays (numbers broadcast) of start position [rad], speed [rad/s] and motor torque
/// [N·m], target position and speed, the symmetric limits of torque rate [N·m/s], torque
/// [N·m] and speed [rad/s], the inertia J [kg·m²] and the gear G. Returns the array of
/// continuous time-optimal durations [s], NaN where a move has no plan; with
/// `return_reasons=True` the tuple (durations, reasons), reasons[i] the library's message
/// for a NaN and None otherwise. The cases are split over `threads` threads (default: one
/// per core), with the GIL released.
#[pyfunction]
#[pyo3(signature = (
    start_position, start_velocity, start_torque, target_position, target_velocity,
    torque_rate, torque, speed, inertia=None, gear=None, *, return_reasons=false, threads=None
))]
#[allow(clippy::too_many_arguments)]
fn otg_plan_batch<'py>(
    py: Python<'py>,
    start_position: &Bound<'py, PyAny>,
    start_velocity: &Bound<'py, PyAny>,
    start_torque: &Bound<'py, PyAny>,
    target_position: &Bound<'py, PyAny>,
    target_velocity: &Bound<'py, PyAny>,
    torque_rate: &Bound<'py, PyAny>,
    torque: &Bound<'py, PyAny>,
    speed: &Bound<'py, PyAny>,
    inertia: Option<&Bound<'py, PyAny>>,
    gear: Option<&Bound<'py, PyAny>>,
    return_reasons: bool,
    threads: Option<usize>,
) -> PyResult<Bound<'py, PyAny>> {
    let one = PyFloat::new(py, 1.0).into_any();
    let named = [
        ("start_position", start_position),
        ("start_velocity", start_velocity),
        ("start_torque", start_torque),
        ("target_position", target_position),
        ("target_velocity", target_velocity),
        ("torque_rate", torque_rate),
        ("torque", torque),
        ("speed", speed),
        ("inertia", inertia.unwrap_or(&one)),
        ("gear", gear.unwrap_or(&one)),
    ];
    let arrays = named
        .iter()
        .map(|(name, v)| floats_or_scalar(v, name))
        .collect::<PyResult<Vec<_>>>()?;
    let pairs: Vec<(&str, &Floats<'_>)> = named.iter().map(|(n, _)| *n).zip(&arrays).collect();
    let n = common_length(&pairs)?;
    if threads == Some(0) {
        return Err(argument("threads must be >= 1, got 0"));
    }
    let batch = Batch::new(std::array::from_fn(|k| arrays[k].values()));
    let mut durations = vec![f64::NAN; n];
    let mut reasons: Vec<Option<String>> = if return_reasons {
        vec![None; n]
    } else {
        Vec::new()
    };
    let cores = std::thread::available_parallelism().map_or(1, NonZeroUsize::get);
    let workers = threads
        .unwrap_or(cores)
        .min(n.div_ceil(CASES_PER_THREAD))
        .max(1);
    py.detach(|| {
        let r = return_reasons.then_some(&mut reasons[..]);
        if workers == 1 {
            batch.run(0, &mut durations, r);
        } else {
            batch.run_parallel(workers, &mut durations, r);
        }
    });
    let durations = durations.into_pyarray(py).into_any();
    if return_reasons {
        let reasons = PyList::new(py, reasons)?;
        Ok((durations, reasons).into_pyobject(py)?.into_any())
    } else {
        Ok(durations)
    }
}

/// For the benchmark script: the mean wall time [s] of `repeats` calls of the library's
/// `otg::plan` on one constant-dynamics continuous move, timed in Rust (what a Python call
/// of `plan` is compared against).
#[pyfunction]
#[pyo3(signature = (repeats, start_position, start_velocity, start_torque, target_position, target_velocity, torque_rate, torque, speed, inertia=1.0, gear=1.0))]
#[allow(clippy::too_many_arguments)]
fn otg_plan_rust_seconds(
    py: Python<'_>,
    repeats: u32,
    start_position: f64,
    start_velocity: f64,
    start_torque: f64,
    target_position: f64,
    target_velocity: f64,
    torque_rate: f64,
    torque: f64,
    speed: f64,
    inertia: f64,
    gear: f64,
) -> PyResult<f64> {
    let input = Input {
        load: ConstantLoad::new(inertia).map_err(errors::otg)?,
        inertia: 0.0,
        gear,
        start: AxisState {
            position: start_position,
            speed: start_velocity,
            torque: start_torque,
        },
        target: OtgTarget {
            position: target_position,
            speed: target_velocity,
        },
        limits: Limits::symmetric(Some(torque_rate), torque, speed),
        mode: Mode::Continuous,
    };
    let repeats = repeats.max(1);
    py.detach(|| {
        let start = std::time::Instant::now();
        let mut total = 0.0;
        for _ in 0..repeats {
            total += std::hint::black_box(otg::plan(std::hint::black_box(&input)))
                .map_err(errors::otg)?
                .duration();
        }
        std::hint::black_box(total);
        Ok(start.elapsed().as_secs_f64() / f64::from(repeats))
    })
}

/// Adds the planner functions and the trajectory class.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyTrajectory>()?;
    m.add_function(wrap_pyfunction!(otg_plan, m)?)?;
    m.add_function(wrap_pyfunction!(otg_plan_batch, m)?)?;
    m.add_function(wrap_pyfunction!(otg_plan_rust_seconds, m)?)?;
    Ok(())
}
