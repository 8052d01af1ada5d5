//! `ferrocam.sim`: the closed-loop servo axis over whole point-to-point cycles (the trace
//! as arrays) and the on-line optimization experiment (§4–5 of F. Vanbecelaere et al.,
//! "On-line motion profile optimization for reciprocating mechanisms", Mechanism and
//! Machine Theory, 2022, doi:10.1016/j.mechmachtheory.2022.104833), both run by the CLI
//! library's jobs.

use std::path::PathBuf;

use ferrocam::sim::{CycleRecord, MovementSummary, Reduction, phase_name, summarize};
use ferrocam_cli::online::{Comparison, Job, MassChange, Outcome, solve};
use ferrocam_cli::simulate::{self, COLUMNS, ProfileChoice, row, trace};
use numpy::IntoPyArray;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::config::Source;
use crate::errors::{self, argument};

fn movement_dict<'py>(py: Python<'py>, m: &MovementSummary) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("cycle", m.cycle)?;
    d.set_item("movement", phase_name(m.phase))?;
    d.set_item("duration", m.duration)?;
    d.set_item("rms_torque", m.rms_torque)?;
    d.set_item("max_torque", m.max_torque)?;
    d.set_item("max_tracking_error", m.max_tracking_error)?;
    d.set_item("final_tracking_error", m.final_tracking_error)?;
    d.set_item("saturated_samples", m.saturated_samples)?;
    Ok(d)
}

/// Simulates the closed loop of a mechanism over `cycles` cycles (None: `[simulation]
/// cycles`): `config` a TOML path (None: the reference) with keyword sections over it
/// (`controller={"speed_gain": 1.2}`, `simulation={"plant": "one-mass"}`), `profile`
/// "cheb5" or "optimized" (the `[optimize]` optimum), `estimate` the slowed estimation
/// movement with torque injection in `[simulation] estimation_cycle`, `noise` the
/// measurement realism. Returns (columns, movements): the trace as a dict of arrays named
/// as trace.csv's columns (t_s [s], theta_ref_rad, theta_rad, theta_load_rad [rad],
/// speed_rad_s [rad/s], torque_nm, torque_inj_nm [N·m], the phase flags x_ab, x_b, x_ba, x_a, x_est as 0/1) and one
/// dict of figures per movement.
#[pyfunction]
#[pyo3(signature = (config=None, *, cycles=None, profile="cheb5", estimate=false, noise=false, **sections))]
fn sim_simulate<'py>(
    py: Python<'py>,
    config: Option<PathBuf>,
    cycles: Option<u32>,
    profile: &str,
    estimate: bool,
    noise: bool,
    sections: Option<&Bound<'py, PyDict>>,
) -> PyResult<(Bound<'py, PyDict>, Bound<'py, PyList>)> {
    let profile = match profile {
        "cheb5" => ProfileChoice::Cheb5,
        "optimized" => ProfileChoice::Optimized,
        other => {
            return Err(argument(format!(
                "profile must be \"cheb5\" or \"optimized\", got {other:?}"
            )));
        }
    };
    let source = Source::new(config, sections)?;
    let (columns, moves) = py
        .detach(|| -> anyhow::Result<_> {
            let config = source.read()?;
            let job = simulate::Job::new(&config, cycles, profile, estimate, noise)?;
            let samples = trace(&job)?;
            let mut columns = vec![Vec::with_capacity(samples.len()); COLUMNS.len()];
            for s in &samples {
                for (column, value) in columns.iter_mut().zip(row(s)) {
                    column.push(value);
                }
            }
            Ok((columns, summarize(&samples, job.machine.axis.sample_time)))
        })
        .map_err(|e| errors::job(&e))?;
    let d = PyDict::new(py);
    for (name, column) in COLUMNS.iter().zip(columns) {
        d.set_item(*name, column.into_pyarray(py))?;
    }
    let list = PyList::empty(py);
    for m in &moves {
        list.append(movement_dict(py, m)?)?;
    }
    Ok((d, list))
}

fn reduction<'py>(py: Python<'py>, r: &Reduction) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("rms", r.rms)?;
    d.set_item("peak", r.peak)?;
    Ok(d)
}

fn pair<'py>(py: Python<'py>, p: &(Reduction, Reduction)) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("forward", reduction(py, &p.0)?)?;
    d.set_item("backward", reduction(py, &p.1)?)?;
    Ok(d)
}

fn comparison<'py>(py: Python<'py>, c: &Comparison) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("cycle", c.cycle)?;
    d.set_item("online", pair(py, &c.online)?)?;
    d.set_item("offline", pair(py, &c.offline)?)?;
    let gap = PyDict::new(py);
    gap.set_item("forward", c.gap.0)?;
    gap.set_item("backward", c.gap.1)?;
    d.set_item("online_over_offline_rms", gap)?;
    Ok(d)
}

fn cycle<'py>(py: Python<'py>, c: &CycleRecord) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("index", c.index)?;
    d.set_item("estimation", c.estimation)?;
    for (name, m, p) in [
        ("forward", &c.forward, &c.forward_profile),
        ("backward", &c.backward, &c.backward_profile),
    ] {
        let one = movement_dict(py, m)?;
        one.set_item("free_coefficients", p.free_coefficients().to_vec())?;
        d.set_item(name, one)?;
    }
    Ok(d)
}

fn outcome<'py>(py: Python<'py>, o: &Outcome) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    let cycles = PyList::empty(py);
    for c in &o.run.cycles {
        cycles.append(cycle(py, c)?)?;
    }
    d.set_item("cycles", cycles)?;
    d.set_item(
        "table1",
        o.table1().map(|c| comparison(py, &c)).transpose()?,
    )?;
    let change = o
        .change_table()
        .map(|t| -> PyResult<_> {
            let c = comparison(py, &t.comparison)?;
            c.set_item("estimation_cycle", t.estimation_cycle)?;
            Ok(c)
        })
        .transpose()?;
    d.set_item("mass_change", change)?;
    let updates = PyList::empty(py);
    for u in &o.run.updates {
        let one = PyDict::new(py);
        one.set_item("cycle", u.cycle)?;
        one.set_item("cause", format!("{:?}", u.cause))?;
        one.set_item("fit_error", u.fit_error)?;
        one.set_item("solve_time", u.solve_time)?;
        one.set_item("available_time", u.available_time)?;
        one.set_item("overrun", u.overrun)?;
        one.set_item("applied_from", u.applied_from)?;
        one.set_item("rejected", u.rejected.as_ref().map(|r| format!("{r:?}")))?;
        one.set_item(
            "fit_coefficients",
            u.fit.as_ref().map(|f| f.coefficients().to_vec()),
        )?;
        updates.append(one)?;
    }
    d.set_item("updates", updates)?;
    d.set_item("epsilon", o.run.updates.first().map(|u| u.fit_error))?;
    Ok(d)
}

/// Runs the on-line optimization experiment (what `ferrocam demo` runs on the reference):
/// cheb5 in cycle 1, estimation, optimized profiles, a payload change and the
/// re-optimization, against the off-line optimum on the true load. `config` a TOML path
/// (None: the reference), `cycles` (None: `[online] cycles`), `mass_change` a pair
/// (fraction, cycle) (None: `[online]`'s, 0.2 at cycle 4; (0, 1): none), `degree` the
/// Chebyshev degree of the optimized profiles, 5 to 31 (None: `[online] degree`, else
/// `[optimize] degree`). Returns a dict:
/// "cycles" (per-cycle figures and profiles), "table1" (reductions of the first optimized
/// cycle against cycle 1, on-line and off-line, as negative fractions), "mass_change",
/// "updates" and "epsilon" (ε of the first fit).
#[pyfunction]
#[pyo3(signature = (config=None, *, cycles=None, mass_change=None, degree=None, **sections))]
fn sim_online<'py>(
    py: Python<'py>,
    config: Option<PathBuf>,
    cycles: Option<u32>,
    mass_change: Option<(f64, u32)>,
    degree: Option<usize>,
    sections: Option<&Bound<'py, PyDict>>,
) -> PyResult<Bound<'py, PyDict>> {
    let source = Source::new(config.clone(), sections)?;
    let reference = config.is_none();
    let result = py
        .detach(|| -> anyhow::Result<Outcome> {
            let config = source.read()?;
            let change = mass_change.map(|(fraction, cycle)| MassChange { fraction, cycle });
            let job = Job::new(&config, reference, cycles, change, degree)?;
            solve(&job)
        })
        .map_err(|e| errors::job(&e))?;
    outcome(py, &result)
}

/// Adds the simulator functions.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_function(wrap_pyfunction!(sim_simulate, m)?)?;
    m.add_function(wrap_pyfunction!(sim_online, m)?)?;
    Ok(())
}
