//! `ferrocam otg`: time-optimal torque-rate-, torque- and speed-limited trajectories of one
//! axis (thesis §2.6–§3.7, SPEC §5), one case from flags or a batch of JSON lines.

use std::io::{BufRead, BufReader, Write as _};
use std::path::PathBuf;

use anyhow::{Context, Result};
use ferrocam::otg::{
    AxisState, ContinuousTrajectory, OtgAxis, OtgLimits, OtgTarget, Sample, SampledTrajectory,
    VaryingLimits, follow_deadbeat, limit_violation, rest_to_rest_duration, worst_case_duration,
};
use ferrocam_cli::config::Config;
use ferrocam_cli::output::OutDir;
use ferrocam_cli::plot::{Figure, Panel};
use serde::{Deserialize, Serialize};

/// Sampled (the thesis's construction on the sample grid) or continuous (exact switching).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Mode {
    /// Whole samples, exact on the zero-order-hold dynamics.
    #[default]
    Sampled,
    /// Continuous time, exact duration.
    Continuous,
}

/// Arguments of `ferrocam otg`. Defaults: the SPEC §5 reference axis.
#[derive(clap::Args)]
pub struct Args {
    /// TOML configuration for `--stroke` (without it, the built-in reference mechanism).
    config: Option<PathBuf>,
    /// The shortest forward and backward strokes of the configured mechanism (varying
    /// inertia and load torque, peak torque, no torque-rate limit), against the worst-case
    /// constant-limit plan and the configured cycle.
    #[arg(long, conflicts_with_all = ["to", "batch"])]
    stroke: bool,
    /// Target position θ_f [rad].
    #[arg(long, allow_hyphen_values = true, required_unless_present_any = ["batch", "stroke"])]
    to: Option<f64>,
    /// Start position θ0 [rad].
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    from: f64,
    /// Start speed ω0 [rad/s].
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    from_speed: f64,
    /// Start motor torque τ0 [N·m].
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    from_torque: f64,
    /// Target speed ω_f [rad/s]; the target torque holds it (T_l/G).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    to_speed: f64,
    /// Load inertia J [kg·m²].
    #[arg(long, default_value_t = 0.1, allow_hyphen_values = true)]
    inertia: f64,
    /// Gear factor G.
    #[arg(long, default_value_t = 33.0, allow_hyphen_values = true)]
    gear: f64,
    /// Constant load torque T_l [N·m] (SPEC §6 sign).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    load_torque: f64,
    /// Torque rate limit |u| [N·m/s].
    #[arg(long, default_value_t = 100.0, allow_hyphen_values = true)]
    torque_rate_limit: f64,
    /// Torque limit |τ| [N·m].
    #[arg(long, default_value_t = 0.5, allow_hyphen_values = true)]
    torque_limit: f64,
    /// Speed limit |ω| [rad/s] (default 2; with `--stroke` 314.16 = 3000 rpm).
    #[arg(long, allow_hyphen_values = true)]
    speed_limit: Option<f64>,
    /// Sample time h [s].
    #[arg(long, default_value_t = 0.4e-3, allow_hyphen_values = true)]
    sample_time: f64,
    /// Sampled or continuous mode.
    #[arg(long, value_enum, default_value_t = Mode::Sampled)]
    mode: Mode,
    /// Batch: one JSON case per line; one JSON result per line on stdout.
    #[arg(long, value_name = "FILE.jsonl", conflicts_with = "to")]
    batch: Option<PathBuf>,
    /// Directory for otg.csv and the plots.
    #[arg(long, value_name = "DIR", default_value = "ferrocam-out")]
    out: PathBuf,
    /// Print one JSON object with the results instead of the table.
    #[arg(long)]
    json: bool,
}

/// What one planned case gave.
#[derive(Debug, Serialize)]
struct Outcome {
    ok: bool,
    duration_s: Option<f64>,
    samples: Option<usize>,
    max_violation: Option<f64>,
    final_error: Option<f64>,
    error: Option<String>,
}

/// A planned case: its samples and figures.
struct Planned {
    samples: Vec<Sample>,
    duration: f64,
    max_violation: f64,
    final_error: f64,
}

fn plan(axis: &OtgAxis, start: &AxisState, target: &OtgTarget, mode: Mode) -> Result<Planned> {
    let (samples, duration, follow) = match mode {
        Mode::Sampled => {
            let traj = SampledTrajectory::new(axis, start, target)?;
            let follow = follow_deadbeat(axis, traj.samples()).max_violation;
            (traj.samples().to_vec(), traj.duration(), follow)
        }
        Mode::Continuous => {
            let traj = ContinuousTrajectory::new(axis, start, target)?;
            (traj.sample_grid(), traj.duration(), 0.0)
        }
    };
    let last = samples.last().context("empty trajectory")?;
    let hold = axis.load_torque() / axis.gear();
    let final_error = (last.position - target.position)
        .abs()
        .max((last.speed - target.speed).abs())
        .max((last.torque - hold).abs());
    Ok(Planned {
        max_violation: limit_violation(axis, &samples).max(follow),
        samples,
        duration,
        final_error,
    })
}

/// Runs `ferrocam otg`.
///
/// # Errors
/// Invalid limits or states (naming the value), an unreadable batch file, or output files
/// that cannot be written.
pub fn run(args: &Args) -> Result<()> {
    if let Some(batch) = &args.batch {
        return run_batch(batch);
    }
    if args.stroke {
        return run_stroke(args);
    }
    let to = args.to.context("--to is required without --batch")?;
    let limits = OtgLimits::symmetric(
        args.torque_rate_limit,
        args.torque_limit,
        args.speed_limit.unwrap_or(2.0),
    );
    let axis = OtgAxis::new(
        args.inertia,
        args.gear,
        args.load_torque,
        limits,
        args.sample_time,
    )?;
    let start = AxisState {
        position: args.from,
        speed: args.from_speed,
        torque: args.from_torque,
    };
    let target = OtgTarget {
        position: to,
        speed: args.to_speed,
    };
    let planned = plan(&axis, &start, &target, args.mode)?;
    let out = OutDir::create(&args.out)?;
    let rows: Vec<[f64; 5]> = planned
        .samples
        .iter()
        .map(|s| [s.time, s.torque_rate, s.torque, s.position, s.speed])
        .collect();
    out.write_csv(
        "otg.csv",
        &[
            "t_s",
            "torque_rate_Nm_per_s",
            "torque_Nm",
            "position_rad",
            "speed_rad_per_s",
        ],
        &rows,
    )?;
    let series = |i: usize| rows.iter().map(move |r| (r[0], r[i])).collect::<Vec<_>>();
    Figure::new("Time-optimal trajectory", "time t [s]")
        .panel(Panel::new("u [N·m/s]").line("torque rate", series(1)))
        .panel(Panel::new("τ [N·m]").line("torque", series(2)))
        .panel(Panel::new("ω [rad/s]").line("speed", series(4)))
        .panel(Panel::new("θ [rad]").line("position", series(3)))
        .save(&out, "otg")?;
    let files = out.commit()?;
    let outcome = Outcome {
        ok: true,
        duration_s: Some(planned.duration),
        samples: Some(planned.samples.len() - 1),
        max_violation: Some(planned.max_violation),
        final_error: Some(planned.final_error),
        error: None,
    };
    if args.json {
        println!("{}", serde_json::to_string(&outcome)?);
    } else {
        let mode = match args.mode {
            Mode::Sampled => "sampled",
            Mode::Continuous => "continuous",
        };
        println!("mode           {mode}");
        println!("duration       {:.6} ms", planned.duration * 1e3);
        println!("samples        {}", planned.samples.len() - 1);
        println!(
            "max violation  {:.3e} (relative to the limit)",
            planned.max_violation
        );
        println!("final error    {:.3e}", planned.final_error);
        for f in files {
            println!("wrote          {}", f.display());
        }
    }
    Ok(())
}

/// One batch case, as read from a JSON line.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BatchCase {
    start: BatchStart,
    target: BatchTarget,
    limits: BatchLimits,
    inertia: f64,
    gear: f64,
    #[serde(default)]
    load_torque: f64,
    sample_time: f64,
    #[serde(default)]
    mode: Mode,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BatchStart {
    position: f64,
    #[serde(default)]
    velocity: f64,
    #[serde(default)]
    torque: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BatchTarget {
    position: f64,
    #[serde(default)]
    velocity: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BatchLimits {
    torque_rate: f64,
    torque: f64,
    speed: f64,
    torque_rate_min: Option<f64>,
    torque_min: Option<f64>,
    speed_min: Option<f64>,
}

fn batch_case(line: &str) -> Result<Planned> {
    let c: BatchCase = serde_json::from_str(line)?;
    let l = &c.limits;
    let limits = OtgLimits {
        torque_rate_min: l.torque_rate_min.unwrap_or(-l.torque_rate),
        torque_rate_max: l.torque_rate,
        torque_min: l.torque_min.unwrap_or(-l.torque),
        torque_max: l.torque,
        speed_min: l.speed_min.unwrap_or(-l.speed),
        speed_max: l.speed,
    };
    let axis = OtgAxis::new(c.inertia, c.gear, c.load_torque, limits, c.sample_time)?;
    let start = AxisState {
        position: c.start.position,
        speed: c.start.velocity,
        torque: c.start.torque,
    };
    let target = OtgTarget {
        position: c.target.position,
        speed: c.target.velocity,
    };
    plan(&axis, &start, &target, c.mode)
}

fn run_batch(path: &PathBuf) -> Result<()> {
    let file =
        std::fs::File::open(path).with_context(|| format!("cannot open {}", path.display()))?;
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    for (i, line) in BufReader::new(file).lines().enumerate() {
        let line = line.with_context(|| format!("{}:{}: cannot read", path.display(), i + 1))?;
        if line.trim().is_empty() {
            continue;
        }
        let outcome = match batch_case(&line) {
            Ok(p) => Outcome {
                ok: true,
                duration_s: Some(p.duration),
                samples: Some(p.samples.len() - 1),
                max_violation: Some(p.max_violation),
                final_error: Some(p.final_error),
                error: None,
            },
            Err(e) => Outcome {
                ok: false,
                duration_s: None,
                samples: None,
                max_violation: None,
                final_error: None,
                error: Some(format!("{}:{}: {e:#}", path.display(), i + 1)),
            },
        };
        writeln!(out, "{}", serde_json::to_string(&outcome)?)?;
    }
    Ok(())
}

/// The stroke figures of `--stroke`.
#[derive(Serialize)]
struct Stroke {
    stroke_rad: f64,
    speed_limit_rad_per_s: f64,
    t_ab_s: f64,
    t_ab_worst_case_s: Option<f64>,
    t_ba_s: f64,
    t_ba_worst_case_s: Option<f64>,
    t_ab_configured_s: f64,
    t_ba_configured_s: f64,
}

fn run_stroke(args: &Args) -> Result<()> {
    let config = Config::from_optional_file(args.config.as_deref())?;
    let machine = config.machine()?;
    let speed = args.speed_limit.unwrap_or(100.0 * std::f64::consts::PI);
    let limits = VaryingLimits {
        constant_inertia: machine.axis.rotor_inertia,
        gear: 1.0,
        torque_min: -machine.axis.peak_torque,
        torque_max: machine.axis.peak_torque,
        speed_max: speed,
    };
    let (load, d) = (&machine.load, machine.cycle.stroke);
    let s = Stroke {
        stroke_rad: d,
        speed_limit_rad_per_s: speed,
        t_ab_s: rest_to_rest_duration(load, &limits, 0.0, d).context("forward stroke A → B")?,
        t_ab_worst_case_s: worst_case_duration(load, &limits, 0.0, d)?,
        t_ba_s: rest_to_rest_duration(load, &limits, d, 0.0).context("backward stroke B → A")?,
        t_ba_worst_case_s: worst_case_duration(load, &limits, d, 0.0)?,
        t_ab_configured_s: machine.cycle.t_ab,
        t_ba_configured_s: machine.cycle.t_ba,
    };
    if args.json {
        println!("{}", serde_json::to_string(&s)?);
    } else {
        let ms = |t: Option<f64>| t.map_or("—".to_owned(), |t| format!("{:.3} ms", t * 1e3));
        println!(
            "stroke {:.4} rad, peak torque ±{} N·m, speed ≤ {speed:.2} rad/s, no torque-rate limit",
            d, machine.axis.peak_torque
        );
        println!("            time-optimal   worst-case constant   configured");
        println!(
            "A → B (t_AB)  {:>12}   {:>19}   {:>10}",
            ms(Some(s.t_ab_s)),
            ms(s.t_ab_worst_case_s),
            ms(Some(s.t_ab_configured_s))
        );
        println!(
            "B → A (t_BA)  {:>12}   {:>19}   {:>10}",
            ms(Some(s.t_ba_s)),
            ms(s.t_ba_worst_case_s),
            ms(Some(s.t_ba_configured_s))
        );
    }
    Ok(())
}
