//! `ferrocam estimate TRACE.csv`: the on-line inertia estimator run off-line over a recorded
//! trace — the discrete estimates Ĵ_l(n), the fitted polynomial Ĵ_l(φ) and plots against
//! the configured load.

use std::f64::consts::PI;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use ferrocam::error::Approx;
use ferrocam::estimate::{EstimationRun, Measurement, estimate_trace};
use ferrocam::load::{Load, PolynomialLoad};
use ferrocam_cli::config::Config;
use ferrocam_cli::output::{OutDir, csv_number, print};
use ferrocam_cli::plot::{Figure, Panel};
use ferrocam_cli::warnings::Warnings;

/// Arguments of `ferrocam estimate`.
#[derive(Debug, clap::Args)]
pub struct Args {
    /// The recorded trace: a CSV with a header row, e.g. what `ferrocam simulate` writes
    /// (t, theta, speed, torque, …, x_est). SI units: s, rad (motor angle from A), rad/s,
    /// N·m.
    pub trace: PathBuf,
    /// TOML configuration: axis (J_r, k, b, t_s), cycle, `[estimator]`, and the load the
    /// estimate is compared with. Without it, the built-in reference mechanism.
    #[arg(long, value_name = "CONFIG")]
    pub config: Option<PathBuf>,
    /// Tracking frequency f of the injected torque (Hz); 1/(f·t_s) must be whole. Default:
    /// `[estimation] frequency` (80 Hz).
    #[arg(long, value_name = "F")]
    pub frequency: Option<f64>,
    /// Directory for the output files, created if needed.
    #[arg(long, value_name = "DIR", default_value = "ferrocam-out")]
    pub out: PathBuf,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
    /// Name of the time column \[s\]. Default: `t_s`, or `t` (older traces).
    #[arg(long, value_name = "NAME")]
    pub time_column: Option<String>,
    /// Name of the motor position column, the angle from A: in rad, or in degrees if the
    /// name ends in `_deg`. Default: `theta_rad`, `theta_deg` or `theta` (rad).
    #[arg(long, value_name = "NAME")]
    pub position_column: Option<String>,
    /// Name of the motor speed column: in rad/s, or in °/s if the name ends in `_deg_s`.
    /// Default: `speed_rad_s`, `speed_deg_s` or `speed` (rad/s).
    #[arg(long, value_name = "NAME")]
    pub speed_column: Option<String>,
    /// Name of the motor torque column \[N·m\]. Default: `torque_nm` or `torque`.
    #[arg(long, value_name = "NAME")]
    pub torque_column: Option<String>,
    /// Name of the x_est column (0/1). Default: `x_est` if the trace has it, otherwise the
    /// whole trace is one estimation interval.
    #[arg(long, value_name = "NAME")]
    pub estimating_column: Option<String>,
}

/// The most rows a trace may have: 2·10⁶, 500 s at 0.25 ms (about 250 MB in memory with
/// the estimates).
pub(crate) const MAX_TRACE_ROWS: usize = 2_000_000;

/// The sections `estimate` reads.
const SECTIONS: [&str; 5] = ["cycle", "axis", "load", "estimation", "estimator"];

/// How far a trace's position may leave the stroke, as a fraction of it: the tracking
/// error and the injected ripple, as [`ferrocam::estimate::FIT_PHI_LIMIT`] allows.
const STROKE_MARGIN: f64 = 0.5 * (ferrocam::estimate::FIT_PHI_LIMIT - 1.0);

/// Runs the estimator over the trace and writes `estimates.csv`, `fit.csv`, the fit as a
/// load table `fit_load.csv` and as a config `fit.toml`, and the plots `estimate_time` and
/// `estimate_theta` (SVG and PNG) into `--out`.
pub fn run(args: &Args) -> Result<()> {
    let config = Config::from_optional_file(args.config.as_deref())?;
    config.note_unused("estimate", &SECTIONS, &[]);
    let machine = config.machine()?;
    let estimator = config.estimator_config(&machine, args.frequency)?;
    let frequency = estimator.frequency;
    let stroke = machine.cycle.stroke;
    let trace = read_trace(&args.trace, args, machine.axis.sample_time, stroke)?;
    let run = estimate_trace(&estimator, &trace.measurements)?;
    let name = args.trace.display();
    let Some(last) = run.fits.last() else {
        bail!(
            "{name}: no estimate: the trace has {} rows, {} of them with x_est; an estimation interval needs more than two windows of N = {} samples, with the torque injected at {frequency} Hz",
            trace.measurements.len(),
            trace.measurements.iter().filter(|m| m.estimating).count(),
            run.window
        );
    };
    last.validate(machine.axis.rotor_inertia, stroke)
        .with_context(|| {
            format!(
                "{name}: the estimate is not usable (is the torque injected at {frequency} Hz while x_est is 1, and [axis] the axis that recorded the trace?); nothing written"
            )
        })?;
    let reference = machine.load.as_ref();
    let fit = &last.load;
    // None where the configured load has no inertia to compare with.
    let error =
        Some(ferrocam::estimate::fit_error(fit, reference, stroke)).filter(|e| e.is_finite());
    let mut warnings = Warnings::default();
    if let Some(error) = error.filter(|&e| e > super::online::FIT_WARNING) {
        warnings.push(format!(
            "the fit is {:.1} % (RMS) off the configured load ({} [load]); if that load is the machine's, the trace or [axis] do not match it",
            100.0 * error,
            config.name()
        ));
    }
    let fit_config = config.with_polynomial_load(fit.coefficients())?;
    let out = OutDir::create(&args.out)?;
    write_outputs(&out, &trace.times, &run, fit, reference, stroke)?;
    out.write_with("fit.toml", |w| {
        writeln!(
            w,
            "# The load inertia fitted by `ferrocam estimate` from {name}: [load] is the\n\
             # polynomial J_l(phi), phi = 2 theta / stroke - 1 over [cycle] stroke_deg; the other\n\
             # sections are the config the estimate used. Read it with any command, e.g.\n\
             # `ferrocam optimize fit.toml`.\n"
        )?;
        Ok(w.write_all(fit_config.as_bytes())?)
    })?;
    out.commit()?;
    warnings.emit();
    let summary = Summary {
        coefficients: fit.coefficients().to_vec(),
        phi_domain: [-1.0, 1.0],
        samples_used: last.samples_used,
        rms_error_vs_reference: error,
        frequency,
        window: run.window,
        intervals: run.fits.len(),
        stroke_rad: stroke,
        warnings,
    };
    if args.json {
        print(&format!("{}\n", serde_json::to_string(&summary)?))
    } else {
        print(&summary.table(&config.name(), &args.out))
    }
}

/// The `--json` object.
#[derive(serde::Serialize)]
struct Summary {
    /// a_0..a_d of Ĵ_l(φ) = Σ a_i φ^i (kg·m²) (the last interval's fit).
    coefficients: Vec<f64>,
    /// φ = 2θ/Δθ − 1 runs over [−1, 1] on the stroke.
    phi_domain: [f64; 2],
    /// Discrete estimates that went into that fit.
    samples_used: usize,
    /// ε = RMS(Ĵ_l − J_l)/mean(J_l) over the stroke against the configured load (null
    /// where that load's mean inertia is 0).
    rms_error_vs_reference: Option<f64>,
    /// Tracking frequency (Hz).
    frequency: f64,
    /// Window N (samples).
    window: usize,
    /// Estimation intervals found (one fit each).
    intervals: usize,
    /// Stroke Δθ (rad).
    stroke_rad: f64,
    /// Warnings (also on stderr).
    warnings: Warnings,
}

impl Summary {
    fn table(&self, config: &str, out: &Path) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "inertia estimate ({config}): f = {} Hz, N = {}, {} interval(s)",
            self.frequency, self.window, self.intervals
        );
        let _ = writeln!(s, "  samples used     {}", self.samples_used);
        let _ = match self.rms_error_vs_reference {
            Some(e) => writeln!(
                s,
                "  error vs load    ε = RMS(Ĵ_l − J_l)/mean(J_l) = {e:.4}"
            ),
            None => writeln!(
                s,
                "  error vs load    — (the configured load has no inertia to compare with)"
            ),
        };
        let _ = writeln!(s, "  Ĵ_l(φ) = Σ a_i φ^i [kg·m²], φ = 2θ/Δθ − 1:");
        for (i, a) in self.coefficients.iter().enumerate() {
            let _ = writeln!(s, "    a_{i} = {a:+.6e}");
        }
        let _ = writeln!(
            s,
            "  wrote estimates.csv, fit.csv, fit_load.csv, fit.toml, estimate_time.svg/png, estimate_theta.svg/png to {}",
            out.display()
        );
        s
    }
}

/// Points of the stroke at which fit and reference are compared and tabulated.
const STROKE_POINTS: usize = 2000;

fn stroke_grid(stroke: f64) -> impl Iterator<Item = f64> {
    (0..=STROKE_POINTS).map(move |i| stroke * i as f64 / STROKE_POINTS as f64)
}

fn write_outputs(
    out: &OutDir,
    times: &[f64],
    run: &EstimationRun,
    fit: &PolynomialLoad,
    reference: &dyn Load,
    stroke: f64,
) -> Result<()> {
    // The estimator has no figure before its window is full or while a NaN input heals
    // (its NaN): an empty cell.
    let cell = |v: f64| {
        if v.is_finite() {
            csv_number(v)
        } else {
            String::new()
        }
    };
    out.write_with("estimates.csv", |w| {
        writeln!(
            w,
            "t_s,theta_delayed_rad,modulus_rad_s_per_nm,modulus_avg_rad_s_per_nm,j_l1_kgm2,j_l2_kgm2,j_l_kgm2,x_th,x_sel,fitted"
        )?;
        for (&t, e) in times.iter().zip(&run.estimates) {
            writeln!(
                w,
                "{},{},{},{},{},{},{},{},{},{}",
                csv_number(t),
                cell(e.position),
                cell(e.modulus),
                cell(e.modulus_average),
                cell(e.roots.lower),
                cell(e.roots.upper),
                cell(e.inertia),
                u8::from(e.threshold),
                u8::from(e.upper),
                u8::from(e.fitted)
            )?;
        }
        Ok(())
    })?;
    let grid: Vec<[f64; 3]> = stroke_grid(stroke)
        .map(|theta| [theta, fit.inertia(theta).0, reference.inertia(theta).0])
        .collect();
    out.write_csv(
        "fit.csv",
        &["theta_rad", "j_l_fit_kgm2", "j_l_reference_kgm2"],
        &grid,
    )?;
    // The fit as a load table (`[load] kind = "table"`), every 0.1 % of the stroke.
    out.write_csv(
        "fit_load.csv",
        &["theta_deg", "inertia_kgm2"],
        grid.iter().step_by(2).map(|r| [r[0].to_degrees(), r[1]]),
    )?;
    let estimated = || {
        times
            .iter()
            .zip(&run.estimates)
            .filter(|(_, e)| e.inertia.is_finite())
    };
    Figure::new("Discrete inertia estimate", "time t [s]")
        .panel(
            Panel::new("load inertia J_l [kg·m²]")
                .points("Ĵ_l(n)", estimated().map(|(&t, e)| (t, e.inertia)))
                .line(
                    "J_l(θ(n)) configured load",
                    estimated().map(|(&t, e)| (t, reference.inertia(e.position).0)),
                ),
        )
        .save(out, "estimate_time")?;
    Figure::new("Inertia estimate over the stroke", "motor angle θ [°]")
        .panel(
            Panel::new("load inertia J_l [kg·m²]")
                .points(
                    "Ĵ_l(n)",
                    estimated().map(|(_, e)| (e.position.to_degrees(), e.inertia)),
                )
                .line(
                    "fitted Ĵ_l(θ)",
                    grid.iter().map(|r| (r[0].to_degrees(), r[1])),
                )
                .line(
                    "configured J_l(θ)",
                    grid.iter().map(|r| (r[0].to_degrees(), r[2])),
                ),
        )
        .save(out, "estimate_theta")?;
    Ok(())
}

/// A trace as the estimator takes it.
struct Trace {
    times: Vec<f64>,
    measurements: Vec<Measurement>,
}

/// A column of the trace: its index and the factor to SI units.
struct Column {
    index: usize,
    scale: f64,
}

/// The column `given` (with `flag`), or the first of `defaults` the header has; a name
/// ending in one of `degree_suffixes` is in degrees and converted to rad.
fn column(
    header: &[String],
    name: &str,
    given: Option<&str>,
    flag: &str,
    defaults: &[&str],
    degree_suffix: &str,
) -> Result<Column> {
    let found = match given {
        Some(wanted) => header.iter().position(|h| h == wanted),
        None => defaults
            .iter()
            .find_map(|d| header.iter().position(|h| h == d)),
    };
    let index = found.with_context(|| {
        format!(
            "{name}:1: no column {} ({flag}); the header has: {}",
            given.map_or_else(
                || defaults
                    .iter()
                    .map(|d| format!("`{d}`"))
                    .collect::<Vec<_>>()
                    .join(" or "),
                |g| format!("`{g}`")
            ),
            header.join(", ")
        )
    })?;
    let degrees = !degree_suffix.is_empty() && header[index].ends_with(degree_suffix);
    Ok(Column {
        index,
        scale: if degrees { PI / 180.0 } else { 1.0 },
    })
}

/// Reads and checks `path`: named columns present and named once, every value a finite
/// number, time strictly increasing in steps of `sample_time` (within 1 %: a gap or a
/// jitter larger than that would shift the DFT), the position within the stroke
/// `[0, stroke]` (to a margin), x_est 0 or 1.
fn read_trace(path: &Path, args: &Args, sample_time: f64, stroke: f64) -> Result<Trace> {
    let name = path.display().to_string();
    let mut reader = ferrocam_cli::input::csv_reader(path, "trace", false)?;
    let header = ferrocam_cli::input::csv_header(&mut reader, &name)?;
    let pick = |given: &Option<String>, flag, defaults: &[&str], deg| {
        column(&header, &name, given.as_deref(), flag, defaults, deg)
    };
    let time = pick(&args.time_column, "--time-column", &["t_s", "t"], "")?;
    let position = pick(
        &args.position_column,
        "--position-column",
        &["theta_rad", "theta_deg", "theta"],
        "_deg",
    )?;
    let speed = pick(
        &args.speed_column,
        "--speed-column",
        &["speed_rad_s", "speed_deg_s", "speed"],
        "_deg_s",
    )?;
    let torque = pick(
        &args.torque_column,
        "--torque-column",
        &["torque_nm", "torque"],
        "",
    )?;
    let estimating = match &args.estimating_column {
        Some(c) => Some(pick(&Some(c.clone()), "--estimating-column", &[], "")?.index),
        None => header.iter().position(|h| h == "x_est"),
    };
    let margin = STROKE_MARGIN * stroke;
    let mut times = Vec::new();
    let mut measurements = Vec::new();
    for record in reader.records() {
        anyhow::ensure!(
            times.len() < MAX_TRACE_ROWS,
            "{name}: more than the {MAX_TRACE_ROWS} rows a trace may have (at [axis] sample_time = {sample_time} s: {} s); cut it to the estimation movements",
            Approx(MAX_TRACE_ROWS as f64 * sample_time)
        );
        let record = record.map_err(|err| {
            let line = err.position().map_or(0, csv::Position::line);
            anyhow::anyhow!("{name}:{line}: malformed row: {err}")
        })?;
        // The header is line 1.
        let line = record.position().map_or(0, csv::Position::line);
        let value = |index: usize| -> Result<f64> {
            let text = record.get(index).unwrap_or("");
            let v: f64 = text.parse().with_context(|| {
                format!(
                    "{name}:{line}: column `{}` is not a number: `{text}`",
                    &header[index]
                )
            })?;
            if !v.is_finite() {
                bail!("{name}:{line}: column `{}` is {v}", &header[index]);
            }
            Ok(v)
        };
        let t = value(time.index)?;
        if let Some(&previous) = times.last() {
            let step: f64 = t - previous;
            if step <= 0.0 {
                bail!(
                    "{name}:{line}: time {t} s is not after the previous row's {previous} s (time must increase)"
                );
            }
            if (step - sample_time).abs() > 0.01 * sample_time {
                bail!(
                    "{name}:{line}: time step {} s from the previous row, expected the sample time {sample_time} s ([axis] sample_time): a gap or a different sampling",
                    Approx(step)
                );
            }
        }
        let estimating = match estimating {
            None => true,
            Some(index) => match value(index)? {
                0.0 => false,
                1.0 => true,
                other => bail!(
                    "{name}:{line}: column `{}` must be 0 or 1, got {other}",
                    &header[index]
                ),
            },
        };
        let theta = value(position.index)? * position.scale;
        if !(-margin..=stroke + margin).contains(&theta) {
            bail!(
                "{name}:{line}: position `{}` = {} rad is outside the stroke 0 to {} rad ([cycle] stroke_deg) by more than {} %: the trace must hold the motor angle from A (in rad; a column in degrees is named `*_deg`)",
                &header[position.index],
                Approx(theta),
                Approx(stroke),
                Approx(100.0 * STROKE_MARGIN)
            );
        }
        times.push(t);
        measurements.push(Measurement {
            position: theta,
            speed: value(speed.index)? * speed.scale,
            torque: value(torque.index)?,
            estimating,
        });
    }
    if measurements.is_empty() {
        bail!("{name}: the trace has a header but no rows");
    }
    Ok(Trace {
        times,
        measurements,
    })
}
