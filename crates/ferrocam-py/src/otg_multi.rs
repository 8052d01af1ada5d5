//! `ferrocam.otg.plan_multi`: several axes moved together through the library's
//! `otg::plan_multi` — all at their targets at the same instant (time synchronisation), on
//! the straight line in joint space (phase synchronisation; A. Bäckström, "Time-Optimal
//! Control by Iterating Forward and Backward in Time", MSc thesis, Department of Automatic
//! Control, Lund University, 2014, §1.2), or each alone. One value per axis in every
//! argument; the result answers for all axes at once, arrays shaped (times, axes).

use ferrocam::otg::{
    self, AxisState, Input, Limits, MAX_AXES, MultiTrajectory, OtgTarget, Sample, Sync as AxesSync,
};
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PySequence};

use crate::args::{Floats, common_length, floats_or_scalar};
use crate::errors::{self, argument};
use crate::load::{LoadModel, PyLoad};
use crate::otg::{DETACH_FROM, axis_load, bounds, is_number, parse_mode, phase_list, samples_dict};

type Planned<'a> = MultiTrajectory<'a, LoadModel>;

self_cell::self_cell!(
    /// A planned multi-axis move: the inputs it owns and the trajectories that borrow them.
    struct Axes {
        owner: Vec<Input<LoadModel>>,
        #[covariant]
        dependent: Planned,
    }
);

/// A planned multi-axis move: its common duration, the state of every axis at any time,
/// samples on a grid, each axis's phases and the checks. Times in s, positions in rad,
/// speeds in rad/s, torques in N·m, torque rates in N·m/s; arrays of states are shaped
/// (number of times, number of axes).
#[pyclass(module = "ferrocam", name = "MultiTrajectory", frozen)]
pub struct PyMultiTrajectory {
    planned: Axes,
}

impl PyMultiTrajectory {
    fn multi(&self) -> &Planned<'_> {
        self.planned.borrow_dependent()
    }

    /// The states of every axis at every time of `times`, time by time.
    fn states(&self, times: &[f64]) -> Result<Vec<Sample>, otg::OtgError> {
        let multi = self.multi();
        let mut out = Vec::with_capacity(times.len() * multi.len());
        for &t in times {
            for traj in multi.axes() {
                out.push(traj.at(t)?);
            }
        }
        Ok(out)
    }

    /// Axis `axis` (from 0), or an error naming the argument.
    fn axis(&self, axis: i64) -> PyResult<&otg::Trajectory<'_, LoadModel>> {
        let n = self.multi().len();
        usize::try_from(axis)
            .ok()
            .and_then(|i| self.multi().axis(i))
            .ok_or_else(|| argument(format!("axis must be in 0..{n} (from 0), got {axis}")))
    }
}

#[pymethods]
impl PyMultiTrajectory {
    /// The common duration [s]: every axis ends then (with sync="none" the longest of the
    /// axes' own durations). In sampled mode a whole number of samples.
    #[getter]
    fn duration(&self) -> f64 {
        self.multi().duration()
    }

    /// The common duration in continuous time [s] (in sampled mode, the bound the sampled
    /// duration is measured against).
    #[getter]
    fn continuous_duration(&self) -> f64 {
        self.multi().continuous_duration()
    }

    /// Each axis's own time-optimal duration [s], alone and in continuous time (with
    /// sync="none" in the mode planned): an array of one value per axis. For a line of the
    /// path-constrained core each axis is planned alone when this is read.
    #[getter]
    fn axis_durations<'py>(&self, py: Python<'py>) -> PyResult<Bound<'py, numpy::PyArray1<f64>>> {
        let multi = self.multi();
        let own = py.detach(|| multi.axis_durations()).map_err(errors::otg)?;
        Ok(own.to_vec().into_pyarray(py))
    }

    /// How the axes were synchronised: "time", "phase" or "none".
    #[getter]
    fn sync(&self) -> &'static str {
        self.multi().sync().name()
    }

    /// The number of axes.
    #[getter]
    fn n_axes(&self) -> usize {
        self.multi().len()
    }

    fn __len__(&self) -> usize {
        self.multi().len()
    }

    /// The sample time h [s] of a sampled move, None in continuous mode.
    #[getter]
    fn sample_time(&self) -> Option<f64> {
        match self.planned.borrow_owner()[0].mode {
            otg::Mode::Continuous => None,
            otg::Mode::Sampled { sample_time } => Some(sample_time),
        }
    }

    /// Which planner produced each axis, axis 0 first (e.g. "constant dynamics,
    /// synchronised to the common duration").
    #[getter]
    fn planners(&self) -> Vec<&'static str> {
        self.multi().axes().map(|t| t.planner().name()).collect()
    }

    /// The state of every axis at time `t` [s] (a number or a 1-D array): a dict with
    /// "time" (`t`) and "position", "speed", "torque", "torque_rate" — arrays of one value
    /// per axis for a number, of shape (len(t), number of axes) for an array. Before 0 the
    /// start, after an axis's end its target.
    fn at<'py>(&self, py: Python<'py>, t: &Bound<'py, PyAny>) -> PyResult<Bound<'py, PyDict>> {
        if is_number(t) {
            let t: f64 = t.extract()?;
            let samples = self.states(&[t]).map_err(errors::otg)?;
            let d = samples_dict(py, &[t], &samples, None)?;
            d.set_item("time", t)?;
            return Ok(d);
        }
        let times = floats_or_scalar(t, "t")?;
        let values = times.values();
        let run = || self.states(values);
        let samples = if values.len() * self.multi().len() >= DETACH_FROM {
            py.detach(run)
        } else {
            run()
        }
        .map_err(errors::otg)?;
        samples_dict(py, values, &samples, Some(self.multi().len()))
    }

    /// Every axis on the grid t = 0, h, 2h, … and at the common end t = duration, as
    /// `at` gives them ("time" of shape (m,), the others (m, number of axes)), with the
    /// torque rate 0 at the end; `h` [s] > 0.
    fn samples<'py>(&self, py: Python<'py>, h: f64) -> PyResult<Bound<'py, PyDict>> {
        let multi = self.multi();
        // The grid of the axis that lasts the common duration (with time or phase
        // synchronisation every axis does).
        let longest = multi
            .axes()
            .max_by(|a, b| a.duration().total_cmp(&b.duration()))
            .ok_or_else(|| argument("a move without axes has no samples"))?;
        let (times, samples) = py
            .detach(|| {
                let grid: Vec<f64> = longest.samples(h)?.iter().map(|s| s.time).collect();
                let mut samples = self.states(&grid)?;
                let n = multi.len();
                let last = samples.len() - n;
                samples[last..].iter_mut().for_each(|s| s.torque_rate = 0.0);
                Ok::<_, otg::OtgError>((grid, samples))
            })
            .map_err(errors::otg)?;
        samples_dict(py, &times, &samples, Some(multi.len()))
    }

    /// The phases of axis `axis` (from 0), as `Trajectory.phases` lists them: (duration
    /// [s], kind, value) with kind "torque_rate" (N·m/s), "torque" (N·m), "cruise" (rad/s)
    /// or "line" (a stretch of the straight line in joint space; value NaN).
    fn phases(&self, axis: i64) -> PyResult<Vec<(f64, &'static str, f64)>> {
        Ok(phase_list(self.axis(axis)?))
    }

    /// The largest violation of the limits over every axis, relative to the limit it
    /// breaks; 0 if all hold.
    fn limit_violation(&self, py: Python<'_>) -> PyResult<f64> {
        let multi = self.multi();
        py.detach(|| multi.limit_violation()).map_err(errors::otg)
    }

    /// How far the farthest axis ends from its target: the largest of the position
    /// [rad], speed [rad/s] and torque [N·m] errors over the axes.
    fn final_error(&self, py: Python<'_>) -> PyResult<f64> {
        let multi = self.multi();
        py.detach(|| multi.final_error()).map_err(errors::otg)
    }

    /// The distance of the joint position at `t` [s] (a number or a 1-D array) from the
    /// straight line through the start and target positions, relative to the line's length
    /// (0 if no axis moves): a float for a number, an array for an array.
    fn line_deviation<'py>(
        &self,
        py: Python<'py>,
        t: &Bound<'py, PyAny>,
    ) -> PyResult<Bound<'py, PyAny>> {
        let multi = self.multi();
        if is_number(t) {
            let d = multi.line_deviation(t.extract()?).map_err(errors::otg)?;
            return Ok(d.into_pyobject(py)?.into_any());
        }
        let times = floats_or_scalar(t, "t")?;
        let values = times.values();
        let deviations = py
            .detach(|| {
                values
                    .iter()
                    .map(|&t| multi.line_deviation(t))
                    .collect::<Result<Vec<_>, _>>()
            })
            .map_err(errors::otg)?;
        Ok(deviations.into_pyarray(py).into_any())
    }

    /// The largest `line_deviation` at every phase end of every axis and at points inside
    /// each phase: about 1e-16 with sync="phase".
    fn max_line_deviation(&self, py: Python<'_>) -> PyResult<f64> {
        let multi = self.multi();
        py.detach(|| multi.max_line_deviation())
            .map_err(errors::otg)
    }

    fn __repr__(&self) -> String {
        let multi = self.multi();
        format!(
            "<ferrocam.MultiTrajectory {} axes, {} synchronisation, {:.9} s>",
            multi.len(),
            multi.sync().name(),
            multi.duration()
        )
    }
}

/// `sync` by name.
fn parse_sync(sync: &str) -> PyResult<AxesSync> {
    match sync {
        "time" => Ok(AxesSync::Time),
        "phase" => Ok(AxesSync::Phase),
        "none" => Ok(AxesSync::None),
        other => Err(argument(format!(
            "sync must be \"time\", \"phase\" or \"none\", got {other:?}"
        ))),
    }
}

/// The first of `arrays` with more than one value (the one that sets the number of axes),
/// or the first.
fn setting<'a>(arrays: &[(&'a str, &Floats<'_>)]) -> &'a str {
    arrays
        .iter()
        .find(|(_, a)| a.len() != 1)
        .or(arrays.first())
        .map_or("start_position", |(name, _)| name)
}

/// The load of every axis: None (no load beyond `inertia`), one Load for every axis, or a
/// sequence of one Load or None per axis; its length sets the number of axes when every
/// array is a number. Returns the loads and the number of axes.
fn axis_loads(
    loads: Option<&Bound<'_, PyAny>>,
    n: usize,
    arrays: &[(&str, &Floats<'_>)],
) -> PyResult<(Vec<LoadModel>, usize)> {
    let Some(loads) = loads else {
        return Ok((vec![axis_load(None)?; n], n));
    };
    if let Ok(one) = loads.cast::<PyLoad>() {
        return Ok((vec![axis_load(Some(one.get()))?; n], n));
    }
    let wrong = |what: String| argument(format!("loads must be {what}"));
    let seq = loads.cast::<PySequence>().map_err(|_| {
        wrong(format!(
            "None, a ferrocam.Load or a sequence of one Load or None per axis, got a {}",
            loads
                .get_type()
                .name()
                .map_or_else(|_| "?".into(), |n| n.to_string())
        ))
    })?;
    let count = seq.len()?;
    if count == 0 {
        return Err(argument(format!(
            "loads has no entries: one load (or None) per axis, 1 to {MAX_AXES} axes"
        )));
    }
    let broadcast = arrays.iter().all(|(_, a)| a.len() == 1);
    if count != n && !broadcast {
        return Err(argument(format!(
            "loads has {count} entries and {} has {n} values: one load (or None) per axis",
            setting(arrays)
        )));
    }
    let models = (0..count)
        .map(|i| {
            let item = seq.get_item(i)?;
            if item.is_none() {
                return axis_load(None);
            }
            let load = item.cast::<PyLoad>().map_err(|_| {
                argument(format!(
                    "loads[{i}] must be a ferrocam.Load or None, got a {}",
                    item.get_type()
                        .name()
                        .map_or_else(|_| "?".into(), |n| n.to_string())
                ))
            })?;
            axis_load(Some(load.get()))
        })
        .collect::<PyResult<Vec<_>>>()?;
    Ok((models, count))
}

/// Plans the move of several axes together (1 to 8). Every argument holds one value per
/// axis — a 1-D array, or a number for every axis — with the meaning and units of
/// `otg.plan`: start position [rad], speed [rad/s] and motor torque [N·m], target position
/// and speed, the limits |u| ≤ `torque_rate` [N·m/s] (None: no torque-rate limit on any
/// axis), |τ| ≤ `torque` [N·m] and |ω| ≤ `speed` [rad/s] (`*_min` for separate lower
/// limits), `inertia` J [kg·m²] and `gear` G (both 1 by default); `loads` is None, one
/// Load for every axis or a sequence of one Load (or None) per axis, its J_l(θ) added to
/// `inertia`. `sync` is "time" (all axes arrive at the same instant, each on its own
/// profile), "phase" (all stay on the straight line in joint space) or "none" (each alone;
/// the duration is the longest). `mode` is "continuous" or "sampled" (one common grid of
/// `sample_time` [s]). Returns a MultiTrajectory; raises ArgumentError naming the argument
/// for arrays of different lengths, NaN or a wrong shape, and OtgError naming the axis
/// (from 0) for a move the planner refuses.
#[pyfunction]
#[pyo3(signature = (
    start_position, start_velocity, start_torque, target_position, target_velocity,
    torque_rate, torque, speed, inertia=None, gear=None, *, loads=None, sync="time",
    mode="continuous", sample_time=None, torque_rate_min=None, torque_min=None, speed_min=None
))]
#[allow(clippy::too_many_arguments)]
fn otg_plan_multi<'py>(
    py: Python<'py>,
    start_position: &Bound<'py, PyAny>,
    start_velocity: &Bound<'py, PyAny>,
    start_torque: &Bound<'py, PyAny>,
    target_position: &Bound<'py, PyAny>,
    target_velocity: &Bound<'py, PyAny>,
    torque_rate: Option<&Bound<'py, PyAny>>,
    torque: &Bound<'py, PyAny>,
    speed: &Bound<'py, PyAny>,
    inertia: Option<&Bound<'py, PyAny>>,
    gear: Option<&Bound<'py, PyAny>>,
    loads: Option<&Bound<'py, PyAny>>,
    sync: &str,
    mode: &str,
    sample_time: Option<f64>,
    torque_rate_min: Option<&Bound<'py, PyAny>>,
    torque_min: Option<&Bound<'py, PyAny>>,
    speed_min: Option<&Bound<'py, PyAny>>,
) -> PyResult<PyMultiTrajectory> {
    let sync = parse_sync(sync)?;
    let mode = parse_mode(mode, sample_time)?;
    if torque_rate.is_none() && torque_rate_min.is_some() {
        return Err(argument(
            "torque_rate_min needs torque_rate (None: no torque-rate limit on any axis)",
        ));
    }
    let one = pyo3::types::PyFloat::new(py, 1.0).into_any();
    let required = [
        ("start_position", start_position),
        ("start_velocity", start_velocity),
        ("start_torque", start_torque),
        ("target_position", target_position),
        ("target_velocity", target_velocity),
        ("torque", torque),
        ("speed", speed),
        ("inertia", inertia.unwrap_or(&one)),
        ("gear", gear.unwrap_or(&one)),
    ];
    let optional = [
        ("torque_rate", torque_rate),
        ("torque_rate_min", torque_rate_min),
        ("torque_min", torque_min),
        ("speed_min", speed_min),
    ];
    let values = required
        .iter()
        .map(|(name, v)| floats_or_scalar(v, name))
        .collect::<PyResult<Vec<_>>>()?;
    let limits = optional
        .iter()
        .map(|(name, v)| v.map(|v| floats_or_scalar(v, name)).transpose())
        .collect::<PyResult<Vec<_>>>()?;
    let pairs: Vec<(&str, &Floats<'_>)> = required
        .iter()
        .map(|(name, _)| *name)
        .zip(&values)
        .chain(
            optional
                .iter()
                .zip(&limits)
                .filter_map(|((name, _), a)| a.as_ref().map(|a| (*name, a))),
        )
        .collect();
    let n = common_length(&pairs)?;
    let (loads, n) = axis_loads(loads, n, &pairs)?;
    if n == 0 || n > MAX_AXES {
        return Err(argument(format!(
            "{} has {n} values: a multi-axis move takes 1 to {MAX_AXES} axes, one value per axis",
            setting(&pairs)
        )));
    }
    let inputs: Vec<Input<LoadModel>> = loads
        .into_iter()
        .enumerate()
        .map(|(i, load)| {
            let [p0, v0, t0, pf, vf, tau, w, j, g] = std::array::from_fn(|k| values[k].at(i));
            let limit = |k: usize| limits[k].as_ref().map(|a| a.at(i));
            Input {
                load,
                inertia: j,
                gear: g,
                start: AxisState {
                    position: p0,
                    speed: v0,
                    torque: t0,
                },
                target: OtgTarget {
                    position: pf,
                    speed: vf,
                },
                limits: Limits {
                    torque_rate: limit(0).map(|u| bounds(u, limit(1))),
                    torque: bounds(tau, limit(2)),
                    speed: bounds(w, limit(3)),
                },
                mode,
            }
        })
        .collect();
    let planned = py
        .detach(move || Axes::try_new(inputs, |axes| otg::plan_multi(axes, sync)))
        .map_err(errors::otg)?;
    Ok(PyMultiTrajectory { planned })
}

/// Adds the multi-axis planner and its result class.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyMultiTrajectory>()?;
    m.add_function(wrap_pyfunction!(otg_plan_multi, m)?)?;
    Ok(())
}
