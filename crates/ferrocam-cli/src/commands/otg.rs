//! `ferrocam otg`: time-optimal torque-rate-, torque- and speed-limited trajectories of one
//! axis (thesis §2.6–§3.7, SPEC §5), one case from flags or a batch of JSON lines.

use std::io::{BufRead, BufReader, Write as _};
use std::path::PathBuf;

use anyhow::{Context, Result};
use ferrocam::error::Readable;
use ferrocam::load::Load;
use ferrocam::optimize::{OptimizeOptions, optimize_cycle};
use ferrocam::otg::{
    AxisState, ContinuousTrajectory, OtgAxis, OtgLimits, OtgTarget, Sample, SampledTrajectory,
    VaryingJerkLimits, VaryingJerkTrajectory, VaryingLimits, VaryingSampledTrajectory,
    VaryingTrajectory, follow_deadbeat, limit_violation, rest_to_rest_duration,
    worst_case_duration, worst_case_execution,
};
use ferrocam_cli::config::Config;
use ferrocam_cli::config::load::LoadSection;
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

/// Arguments of `ferrocam otg`. Defaults: the SPEC §5 reference axis; with CONFIG its
/// `[axis]` and `[load]` (varying inertia and load torque, continuous mode by default).
#[derive(clap::Args)]
pub struct Args {
    /// TOML configuration: its `[load]` (any kind) is then the load of the single case, and
    /// `[axis]` gives the defaults of the constant inertia and the torque limit. Also the
    /// mechanism of `--stroke` (without it, the built-in reference mechanism).
    config: Option<PathBuf>,
    /// The shortest forward and backward strokes of the configured mechanism (varying
    /// inertia and load torque, peak torque, with `--torque-rate-limit` jerk-limited),
    /// against the worst-case constant-limit plan and the energy-optimal cheb7 profile at
    /// the configured cycle.
    #[arg(long, conflicts_with_all = ["to", "batch"])]
    stroke: bool,
    /// Target position θ_f (rad).
    #[arg(long, allow_hyphen_values = true, required_unless_present_any = ["batch", "stroke"])]
    to: Option<f64>,
    /// Start position θ0 (rad).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    from: f64,
    /// Start speed ω0 [rad/s].
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    from_speed: f64,
    /// Start motor torque τ0 [N·m] (with a load the start holds it: T_l(θ0)/G).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    from_torque: f64,
    /// Target speed ω_f [rad/s]; the target torque holds it (T_l/G).
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    to_speed: f64,
    /// Load inertia J [kg·m²] (default 0.1); with a CONFIG load the constant part added to
    /// J_l(θ) (default: `[axis] rotor_inertia`).
    #[arg(long, allow_hyphen_values = true)]
    inertia: Option<f64>,
    /// Gear factor G (default 33; with a CONFIG load 1).
    #[arg(long, allow_hyphen_values = true)]
    gear: Option<f64>,
    /// Constant load torque T_l [N·m] (SPEC §6 sign); not with a CONFIG load.
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    load_torque: f64,
    /// Torque rate limit |u| [N·m/s] (default 100; with a CONFIG load or `--stroke`
    /// absent means no torque-rate limit).
    #[arg(long, allow_hyphen_values = true)]
    torque_rate_limit: Option<f64>,
    /// Torque limit |τ| [N·m] (default 0.5; with CONFIG `[axis] peak_torque`).
    #[arg(long, allow_hyphen_values = true)]
    torque_limit: Option<f64>,
    /// Speed limit |ω| [rad/s] (default 2; with CONFIG or `--stroke` 314.16 = 3000 rpm).
    #[arg(long, allow_hyphen_values = true)]
    speed_limit: Option<f64>,
    /// Sample time h (s).
    #[arg(long, default_value_t = 0.4e-3, allow_hyphen_values = true)]
    sample_time: f64,
    /// Sampled or continuous mode (default sampled; with a CONFIG load continuous, and
    /// sampled without `--torque-rate-limit` bounds the torque change per sample by the
    /// torque limits only).
    #[arg(long, value_enum)]
    mode: Option<Mode>,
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

/// The default speed limit with a configured mechanism: 3000 rpm, as the reference motor.
const MACHINE_SPEED: f64 = ferrocam::reference::SPEED_LIMIT;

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
    max_violation: Option<f64>,
    final_error: Option<f64>,
}

impl Planned {
    fn outcome(&self) -> Outcome {
        Outcome {
            ok: true,
            duration_s: Some(self.duration),
            samples: (!self.samples.is_empty()).then(|| self.samples.len() - 1),
            max_violation: self.max_violation,
            final_error: self.final_error,
            error: None,
        }
    }
}

/// The most samples a trajectory written to CSV may have (40 bytes each in memory): a
/// longer move is refused before anything is allocated.
const MAX_SAMPLES: f64 = 2.0e6;

/// Refuses a grid of `duration / h` samples larger than [`MAX_SAMPLES`].
fn check_grid_size(duration: f64, h: f64) -> Result<()> {
    let samples = (duration / h).ceil();
    anyhow::ensure!(
        samples <= MAX_SAMPLES,
        "the trajectory lasts {} s, {} samples at {h} s: more than the {MAX_SAMPLES:.0} samples a trajectory file may have (use a larger --sample-time or a shorter move)",
        Readable(duration),
        Readable(samples)
    );
    Ok(())
}

fn plan(axis: &OtgAxis, start: &AxisState, target: &OtgTarget, mode: Mode) -> Result<Planned> {
    // The continuous optimum is cheap whatever the duration and bounds the sampled one.
    let continuous = ContinuousTrajectory::new(axis, start, target)?;
    check_grid_size(continuous.duration(), axis.sample_time())?;
    let (samples, duration, follow) = match mode {
        Mode::Sampled => {
            let traj = SampledTrajectory::new(axis, start, target)?;
            let follow = follow_deadbeat(axis, traj.samples()).max_violation;
            (traj.samples().to_vec(), traj.duration(), follow)
        }
        Mode::Continuous => (continuous.sample_grid(), continuous.duration(), 0.0),
    };
    let last = samples.last().context("empty trajectory")?;
    let hold = axis.load_torque() / axis.gear();
    let final_error = (last.position - target.position)
        .abs()
        .max((last.speed - target.speed).abs())
        .max((last.torque - hold).abs());
    Ok(Planned {
        max_violation: Some(limit_violation(axis, &samples).max(follow)),
        samples,
        duration,
        final_error: Some(final_error),
    })
}

/// A rest-to-rest move with a position-dependent load. Continuous mode: the continuous
/// plan on the grid t = 0, h, 2h, …: jerk-limited with a torque-rate limit (min, max);
/// without one the torque jumps, and the rate column is the difference quotient of the
/// sampled torque. Sampled mode: whole samples, u held over each (the torque linear
/// between samples; without a torque-rate limit only the torque limits bound its change
/// per sample), the state integrated on the true model.
fn plan_varying(
    load: &dyn Load,
    limits: &VaryingLimits,
    torque_rate: Option<(f64, f64)>,
    (from, to): (f64, f64),
    h: f64,
    mode: Mode,
) -> Result<Planned> {
    anyhow::ensure!(
        h > 0.0 && h.is_finite(),
        "sample_time must be > 0 s, got {h}"
    );
    let grid = |duration: f64| -> Result<_> {
        check_grid_size(duration, h)?;
        let n = (duration / h).ceil() as usize;
        Ok((0..=n).map(move |k| (k, n, (k as f64 * h).min(duration))))
    };
    let (duration, samples) = match (torque_rate, mode) {
        (None, Mode::Sampled) => {
            // The continuous optimum bounds the sample count before any allocation.
            check_grid_size(rest_to_rest_duration(&load, limits, from, to)?, h)?;
            let traj =
                VaryingSampledTrajectory::without_torque_rate_limit(&load, limits, from, to, h)?;
            (traj.duration(), traj.samples().to_vec())
        }
        (Some((torque_rate_min, torque_rate_max)), Mode::Sampled) => {
            let jerk = VaryingJerkLimits {
                base: *limits,
                torque_rate_min,
                torque_rate_max,
            };
            // The continuous plan (a few ms) bounds the sample count before any allocation.
            check_grid_size(
                VaryingJerkTrajectory::new(&load, &jerk, from, to)?.duration(),
                h,
            )?;
            let traj = VaryingSampledTrajectory::new(&load, &jerk, from, to, h)?;
            (traj.duration(), traj.samples().to_vec())
        }
        (Some((torque_rate_min, torque_rate_max)), Mode::Continuous) => {
            let jerk = VaryingJerkLimits {
                base: *limits,
                torque_rate_min,
                torque_rate_max,
            };
            let traj = VaryingJerkTrajectory::new(&load, &jerk, from, to)?;
            let samples = grid(traj.duration())?
                .map(|(k, n, time)| {
                    let (s, u) = traj.at(time)?;
                    Ok(Sample {
                        time,
                        torque_rate: if k < n { u } else { 0.0 },
                        torque: s.torque,
                        position: s.position,
                        speed: s.speed,
                    })
                })
                .collect::<Result<Vec<_>, ferrocam::otg::OtgError>>()?;
            (traj.duration(), samples)
        }
        (None, Mode::Continuous) => {
            let traj = VaryingTrajectory::new(&load, limits, from, to)?;
            let mut samples = grid(traj.duration())?
                .map(|(_, _, time)| {
                    let s = traj.at(time)?;
                    Ok(Sample {
                        time,
                        torque_rate: 0.0,
                        torque: s.torque,
                        position: s.position,
                        speed: s.speed,
                    })
                })
                .collect::<Result<Vec<_>, ferrocam::otg::OtgError>>()?;
            for k in 1..samples.len() {
                let dt = samples[k].time - samples[k - 1].time;
                if dt > 0.0 {
                    samples[k - 1].torque_rate = (samples[k].torque - samples[k - 1].torque) / dt;
                }
            }
            (traj.duration(), samples)
        }
    };
    // Relative excess over the torque and speed limits (the torque rate is a limit or 0
    // by construction).
    let violation = samples
        .iter()
        .map(|s| {
            ((s.torque - limits.torque_max) / limits.torque_max)
                .max((limits.torque_min - s.torque) / limits.torque_min.abs())
                .max((s.speed.abs() - limits.speed_max) / limits.speed_max)
        })
        .fold(0.0_f64, f64::max);
    let last = samples.last().context("empty trajectory")?;
    let hold = load.torque(to) / limits.gear;
    let final_error = (last.position - to)
        .abs()
        .max(last.speed.abs())
        .max((last.torque - hold).abs());
    Ok(Planned {
        samples,
        duration,
        max_violation: Some(violation),
        final_error: Some(final_error),
    })
}

/// Rest to rest is all the varying planner does: other start or target states are refused.
fn ensure_rest(start_speed: f64, start_torque: f64, target_speed: f64) -> Result<()> {
    anyhow::ensure!(
        start_speed == 0.0 && start_torque == 0.0 && target_speed == 0.0,
        "with a position-dependent load only rest-to-rest moves are planned (start speed and torque and target speed 0; the start holds T_l(θ0)/G)"
    );
    Ok(())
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
    let (planned, mode) = if let Some(path) = &args.config {
        let config = Config::from_file(path)?;
        let machine = config.machine()?;
        let mode = args.mode.unwrap_or(Mode::Continuous);
        anyhow::ensure!(
            args.load_torque == 0.0,
            "--load-torque is not used with a CONFIG load (its [load] gives T_l)"
        );
        ensure_rest(args.from_speed, args.from_torque, args.to_speed)?;
        let torque = args.torque_limit.unwrap_or(machine.axis.peak_torque);
        let limits = VaryingLimits {
            constant_inertia: args.inertia.unwrap_or(machine.axis.rotor_inertia),
            gear: args.gear.unwrap_or(1.0),
            torque_min: -torque,
            torque_max: torque,
            speed_min: -args.speed_limit.unwrap_or(MACHINE_SPEED),
            speed_max: args.speed_limit.unwrap_or(MACHINE_SPEED),
        };
        let rate = args.torque_rate_limit.map(|u| (-u, u));
        let planned = plan_varying(
            machine.load.as_ref(),
            &limits,
            rate,
            (args.from, to),
            args.sample_time,
            mode,
        )
        .with_context(|| format!("{}: [load]", config.name()))?;
        (planned, mode)
    } else {
        let limits = OtgLimits::symmetric(
            args.torque_rate_limit.unwrap_or(100.0),
            args.torque_limit.unwrap_or(0.5),
            args.speed_limit.unwrap_or(2.0),
        );
        let axis = OtgAxis::new(
            args.inertia.unwrap_or(0.1),
            args.gear.unwrap_or(33.0),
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
        let mode = args.mode.unwrap_or(Mode::Sampled);
        (plan(&axis, &start, &target, mode)?, mode)
    };
    let outcome = planned.outcome();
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
    if args.json {
        println!("{}", serde_json::to_string(&outcome)?);
    } else {
        let mode = match mode {
            Mode::Sampled => "sampled",
            Mode::Continuous => "continuous",
        };
        println!("mode           {mode}");
        println!("duration       {:.6} ms", planned.duration * 1e3);
        println!("samples        {}", planned.samples.len() - 1);
        println!(
            "max violation  {:.3e} (relative to the limit)",
            planned.max_violation.unwrap_or(0.0)
        );
        println!("final error    {:.3e}", planned.final_error.unwrap_or(0.0));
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
    /// Inertia [kg·m²]; with `load` the constant part (rotor through the gear) added to
    /// the load's J_l(θ).
    inertia: f64,
    gear: f64,
    #[serde(default)]
    load_torque: f64,
    sample_time: f64,
    /// Default sampled; with `load` continuous (sampled with or without
    /// `limits.torque_rate`).
    mode: Option<Mode>,
    /// A position-dependent load, as `[load]` of the config (`{"kind": "table", "path": …}`
    /// with the path relative to the batch file or absolute; polynomial and slider-crank
    /// are scaled to the reference stroke, SPEC §4).
    load: Option<LoadSection>,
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
    /// Required without a load; with a load, absent means no torque-rate limit.
    torque_rate: Option<f64>,
    torque: f64,
    speed: f64,
    torque_rate_min: Option<f64>,
    torque_min: Option<f64>,
    speed_min: Option<f64>,
}

fn batch_case(line: &str, base_dir: &std::path::Path) -> Result<Planned> {
    let c: BatchCase = serde_json::from_str(line)?;
    let l = &c.limits;
    if let Some(section) = &c.load {
        let (load, what) = section.instantiate(base_dir, ferrocam::reference::STROKE)?;
        anyhow::ensure!(
            c.load_torque == 0.0,
            "load_torque must be 0 with a load (the load gives T_l)"
        );
        anyhow::ensure!(
            l.speed_min.is_none_or(|v| v == -l.speed),
            "speed_min must be -speed with a load"
        );
        ensure_rest(c.start.velocity, c.start.torque, c.target.velocity)?;
        let limits = VaryingLimits {
            constant_inertia: c.inertia,
            gear: c.gear,
            torque_min: l.torque_min.unwrap_or(-l.torque),
            torque_max: l.torque,
            speed_min: -l.speed,
            speed_max: l.speed,
        };
        let rate = l.torque_rate.map(|u| (l.torque_rate_min.unwrap_or(-u), u));
        return plan_varying(
            load.as_ref(),
            &limits,
            rate,
            (c.start.position, c.target.position),
            c.sample_time,
            c.mode.unwrap_or(Mode::Continuous),
        )
        .with_context(|| what);
    }
    let torque_rate = l
        .torque_rate
        .context("limits.torque_rate is required without a load")?;
    let limits = OtgLimits {
        torque_rate_min: l.torque_rate_min.unwrap_or(-torque_rate),
        torque_rate_max: torque_rate,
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
    plan(&axis, &start, &target, c.mode.unwrap_or_default())
}

fn run_batch(path: &PathBuf) -> Result<()> {
    let file =
        std::fs::File::open(path).with_context(|| format!("cannot open {}", path.display()))?;
    let base_dir = path.parent().unwrap_or_else(|| std::path::Path::new("."));
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    for (i, line) in BufReader::new(file).lines().enumerate() {
        let line = line.with_context(|| format!("{}:{}: cannot read", path.display(), i + 1))?;
        if line.trim().is_empty() {
            continue;
        }
        let outcome = match batch_case(&line, base_dir) {
            Ok(p) => p.outcome(),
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

/// One stroke of `--stroke`.
#[derive(Serialize)]
struct StrokeMove {
    /// Time-optimal duration on the true varying model (s).
    time_optimal_s: f64,
    /// Duration of the worst-case constant-limit plan (s).
    worst_case_s: Option<f64>,
    /// How much shorter the time-optimal move is than the worst-case plan [%].
    shorter_percent: Option<f64>,
    /// With a torque-rate limit: the worst-case plan executed on the true model needs this
    /// fraction of the torque limit (> 1: it is not feasible) …
    worst_case_torque_ratio: Option<f64>,
    /// … and of the torque-rate limit.
    worst_case_torque_rate_ratio: Option<f64>,
    /// The configured movement time (s).
    configured_s: f64,
    /// Peak and RMS torque of the energy-optimal cheb7 profile at the configured time [N·m].
    cheb7_peak_torque_nm: f64,
    cheb7_rms_torque_nm: f64,
}

/// The stroke figures of `--stroke`.
#[derive(Serialize)]
struct Stroke {
    stroke_rad: f64,
    peak_torque_nm: f64,
    speed_limit_rad_per_s: f64,
    torque_rate_limit_nm_per_s: Option<f64>,
    forward: StrokeMove,
    backward: StrokeMove,
}

fn stroke_move(
    load: &dyn Load,
    limits: &VaryingLimits,
    rate: Option<f64>,
    (from, to): (f64, f64),
    configured_s: f64,
    cheb7: &ferrocam::optimize::Optimized,
) -> Result<StrokeMove> {
    let (time_optimal_s, worst) = match rate {
        Some(u) => {
            let jerk = VaryingJerkLimits {
                base: *limits,
                torque_rate_min: -u,
                torque_rate_max: u,
            };
            let t = VaryingJerkTrajectory::new(&load, &jerk, from, to)?.duration();
            (t, worst_case_execution(&load, &jerk, from, to)?)
        }
        None => (rest_to_rest_duration(&load, limits, from, to)?, None),
    };
    let worst_case_s = match rate {
        Some(_) => worst.map(|w| w.duration),
        None => worst_case_duration(&load, limits, from, to)?,
    };
    Ok(StrokeMove {
        time_optimal_s,
        worst_case_s,
        shorter_percent: worst_case_s.map(|w| 100.0 * (1.0 - time_optimal_s / w)),
        worst_case_torque_ratio: worst.map(|w| w.torque_ratio),
        worst_case_torque_rate_ratio: worst.map(|w| w.torque_rate_ratio),
        configured_s,
        cheb7_peak_torque_nm: cheb7.peak_after,
        cheb7_rms_torque_nm: cheb7.rms_after,
    })
}

fn run_stroke(args: &Args) -> Result<()> {
    let config = Config::from_optional_file(args.config.as_deref())?;
    let machine = config.machine()?;
    let speed = args.speed_limit.unwrap_or(MACHINE_SPEED);
    let peak = args.torque_limit.unwrap_or(machine.axis.peak_torque);
    let limits = VaryingLimits {
        constant_inertia: machine.axis.rotor_inertia,
        gear: 1.0,
        torque_min: -peak,
        torque_max: peak,
        speed_min: -speed,
        speed_max: speed,
    };
    let (load, d) = (machine.load.as_ref(), machine.cycle.stroke);
    let rate = args.torque_rate_limit;
    let cheb7 = optimize_cycle(
        load,
        machine.axis.rotor_inertia,
        &machine.cycle,
        7,
        config.optimize.load_torque(),
        &OptimizeOptions::default(),
    )
    .context("energy-optimal cheb7 profiles at the configured cycle")?;
    let s = Stroke {
        stroke_rad: d,
        peak_torque_nm: peak,
        speed_limit_rad_per_s: speed,
        torque_rate_limit_nm_per_s: rate,
        forward: stroke_move(
            load,
            &limits,
            rate,
            (0.0, d),
            machine.cycle.t_ab,
            &cheb7.forward,
        )
        .context("forward stroke A → B")?,
        backward: stroke_move(
            load,
            &limits,
            rate,
            (d, 0.0),
            machine.cycle.t_ba,
            &cheb7.backward,
        )
        .context("backward stroke B → A")?,
    };
    if args.json {
        println!("{}", serde_json::to_string(&s)?);
        return Ok(());
    }
    let ms = |t: Option<f64>| t.map_or("—".to_owned(), |t| format!("{:.3} ms", t * 1e3));
    let jerk = rate.map_or("no torque-rate limit".to_owned(), |u| {
        format!("torque rate ≤ {u} N·m/s")
    });
    println!("stroke {d:.4} rad, peak torque ±{peak} N·m, speed ≤ {speed:.2} rad/s, {jerk}");
    println!(
        "              time-optimal   worst-case constant   shorter   configured   cheb7 T_max / T_RMS at configured"
    );
    for (name, m) in [("A → B (t_AB)", &s.forward), ("B → A (t_BA)", &s.backward)] {
        println!(
            "{name}  {:>12}   {:>19}   {:>7}   {:>10}   {:.2} / {:.2} N·m",
            ms(Some(m.time_optimal_s)),
            ms(m.worst_case_s),
            m.shorter_percent
                .map_or("—".to_owned(), |p| format!("{p:.1} %")),
            ms(Some(m.configured_s)),
            m.cheb7_peak_torque_nm,
            m.cheb7_rms_torque_nm
        );
    }
    for (name, m) in [("A → B", &s.forward), ("B → A", &s.backward)] {
        if let (Some(t), Some(r)) = (m.worst_case_torque_ratio, m.worst_case_torque_rate_ratio) {
            println!(
                "{name}: the worst-case plan executed on the true model needs {:.1} % of the torque limit and {:.1} % of the torque-rate limit{}",
                100.0 * t,
                100.0 * r,
                if t > 1.0 || r > 1.0 {
                    " (not feasible)"
                } else {
                    ""
                }
            );
        }
    }
    Ok(())
}
