//! `ferrocam estimate TRACE.csv`: the on-line inertia estimator run off-line over a recorded
//! trace — the discrete estimates Ĵ_l(n), the fitted polynomial Ĵ_l(φ) and plots against
//! the configured load.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use ferrocam::estimate::{EstimationRun, Measurement, estimate_trace};
use ferrocam::load::{Load, PolynomialLoad};
use ferrocam_cli::config::Config;
use ferrocam_cli::output::OutDir;
use ferrocam_cli::plot::{Figure, Panel};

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
    /// Name of the time column (s).
    #[arg(long, value_name = "NAME", default_value = "t")]
    pub time_column: String,
    /// Name of the motor position column [rad from A].
    #[arg(long, value_name = "NAME", default_value = "theta")]
    pub position_column: String,
    /// Name of the motor speed column (rad/s).
    #[arg(long, value_name = "NAME", default_value = "speed")]
    pub speed_column: String,
    /// Name of the motor torque column (N·m).
    #[arg(long, value_name = "NAME", default_value = "torque")]
    pub torque_column: String,
    /// Name of the x_est column (0/1). Default: `x_est` if the trace has it, otherwise the
    /// whole trace is one estimation interval.
    #[arg(long, value_name = "NAME")]
    pub estimating_column: Option<String>,
}

/// Runs the estimator over the trace and writes `estimates.csv`, `fit.csv` and the plots
/// `estimate_time` and `estimate_theta` (SVG and PNG) into `--out`.
pub fn run(args: &Args) -> Result<()> {
    let config = Config::from_optional_file(args.config.as_deref())?;
    let machine = config.machine()?;
    let estimator = config.estimator_config(&machine, args.frequency)?;
    let frequency = estimator.frequency;
    let trace = read_trace(&args.trace, args, machine.axis.sample_time)?;
    let run = estimate_trace(&estimator, &trace.measurements)?;
    let Some(last) = run.fits.last() else {
        bail!(
            "{}: no estimate: the trace has {} rows, {} of them with x_est; an estimation interval needs more than two windows of N = {} samples",
            args.trace.display(),
            trace.measurements.len(),
            trace.measurements.iter().filter(|m| m.estimating).count(),
            run.window
        );
    };
    let reference = machine.load.as_ref();
    let fit = &last.load;
    let stroke = machine.cycle.stroke;
    let error = ferrocam::estimate::fit_error(fit, reference, stroke);
    let out = OutDir::create(&args.out)?;
    write_outputs(&out, &trace.times, &run, fit, reference, stroke)?;
    out.commit()?;
    let summary = Summary {
        coefficients: fit.coefficients().to_vec(),
        phi_domain: [-1.0, 1.0],
        samples_used: last.samples_used,
        rms_error_vs_reference: error,
        frequency,
        window: run.window,
        intervals: run.fits.len(),
        stroke_rad: stroke,
    };
    if args.json {
        println!("{}", serde_json::to_string(&summary)?);
    } else {
        print!("{}", summary.table(&config.name(), &args.out));
    }
    Ok(())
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
    /// ε = RMS(Ĵ_l − J_l)/mean(J_l) over the stroke against the configured load.
    rms_error_vs_reference: f64,
    /// Tracking frequency (Hz).
    frequency: f64,
    /// Window N (samples).
    window: usize,
    /// Estimation intervals found (one fit each).
    intervals: usize,
    /// Stroke Δθ (rad).
    stroke_rad: f64,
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
        let _ = writeln!(
            s,
            "  error vs load    ε = RMS(Ĵ_l − J_l)/mean(J_l) = {:.4}",
            self.rms_error_vs_reference
        );
        let _ = writeln!(s, "  Ĵ_l(φ) = Σ a_i φ^i [kg·m²], φ = 2θ/Δθ − 1:");
        for (i, a) in self.coefficients.iter().enumerate() {
            let _ = writeln!(s, "    a_{i} = {a:+.6e}");
        }
        let _ = writeln!(
            s,
            "  wrote estimates.csv, fit.csv, estimate_time.svg/png, estimate_theta.svg/png to {}",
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
    let flag = |b: bool| if b { 1.0 } else { 0.0 };
    let rows = times.iter().zip(&run.estimates).map(|(&t, e)| {
        [
            t,
            e.position,
            e.modulus,
            e.modulus_average,
            e.roots.lower,
            e.roots.upper,
            e.inertia,
            flag(e.threshold),
            flag(e.upper),
            flag(e.fitted),
        ]
    });
    out.write_csv(
        "estimates.csv",
        &[
            "t",
            "theta_delayed",
            "modulus",
            "modulus_avg",
            "j_l1",
            "j_l2",
            "j_l",
            "x_th",
            "x_sel",
            "fitted",
        ],
        rows,
    )?;
    let grid: Vec<[f64; 3]> = stroke_grid(stroke)
        .map(|theta| [theta, fit.inertia(theta).0, reference.inertia(theta).0])
        .collect();
    out.write_csv("fit.csv", &["theta", "j_l_fit", "j_l_reference"], &grid)?;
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

/// Reads and checks `path`: named columns present, every value a finite number, time
/// strictly increasing in steps of `sample_time` (within 1 %: a gap or a jitter larger than
/// that would shift the DFT), x_est 0 or 1.
fn read_trace(path: &Path, args: &Args, sample_time: f64) -> Result<Trace> {
    let name = path.display();
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .with_context(|| format!("cannot read trace {name}"))?;
    let header = reader
        .headers()
        .with_context(|| format!("{name}: cannot read the header row"))?
        .clone();
    let column = |wanted: &str, flag: &str| -> Result<usize> {
        header.iter().position(|h| h == wanted).with_context(|| {
            format!(
                "{name}: no column `{wanted}` ({flag}); the header has: {}",
                header.iter().collect::<Vec<_>>().join(", ")
            )
        })
    };
    let time = column(&args.time_column, "--time-column")?;
    let position = column(&args.position_column, "--position-column")?;
    let speed = column(&args.speed_column, "--speed-column")?;
    let torque = column(&args.torque_column, "--torque-column")?;
    let estimating = match &args.estimating_column {
        Some(c) => Some(column(c, "--estimating-column")?),
        None => header.iter().position(|h| h == "x_est"),
    };
    let mut times = Vec::new();
    let mut measurements = Vec::new();
    for record in reader.records() {
        let record = record.with_context(|| format!("{name}: malformed row"))?;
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
        let t = value(time)?;
        if let Some(&previous) = times.last() {
            let step: f64 = t - previous;
            if step <= 0.0 {
                bail!(
                    "{name}:{line}: time {t} s is not after the previous row's {previous} s (time must increase)"
                );
            }
            if (step - sample_time).abs() > 0.01 * sample_time {
                bail!(
                    "{name}:{line}: time step {step} s from the previous row, expected the sample time {sample_time} s ([axis] sample_time): a gap or a different sampling"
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
        times.push(t);
        measurements.push(Measurement {
            position: value(position)?,
            speed: value(speed)?,
            torque: value(torque)?,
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
