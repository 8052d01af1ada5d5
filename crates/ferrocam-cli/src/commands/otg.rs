//! `ferrocam otg`: time-optimal torque-rate-, torque- and speed-limited trajectories of one
//! axis, one case from flags or a batch of JSON lines. Every case goes through the library's
//! one entry point, `ferrocam::otg::plan`; this module only reads and writes. Several axes
//! (`--axes`, and batch lines with `"axes"`) are in [`super::otg_axes`].

use std::io::{BufRead, BufReader, Write as _};
use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use ferrocam::load::{ConstantLoad, Load};
use ferrocam::optimize::{OptimizeOptions, optimize_cycle};
use ferrocam::otg::{
    AxisState, Bounds, Input, Limits, Mode, OtgTarget, Trajectory, plan, worst_case,
};
use ferrocam_cli::config::Config;
use ferrocam_cli::config::load::LoadSection;
use ferrocam_cli::output::OutDir;
use ferrocam_cli::plot::{Figure, Panel};
use serde::{Deserialize, Serialize};

use super::otg_axes::{self, MultiOutcome, SyncArg};

/// Sampled (whole samples on the zero-order-hold dynamics) or continuous (exact switching).
#[derive(Debug, Clone, Copy, PartialEq, Eq, clap::ValueEnum, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum ModeArg {
    /// Whole samples, exact on the zero-order-hold dynamics.
    Sampled,
    /// Continuous time, exact duration.
    Continuous,
}

/// Flags that describe one case; none of them applies to `--batch` or `--stroke`.
const CASE_FLAGS: [&str; 13] = [
    "to",
    "to_deg",
    "from",
    "from_deg",
    "from_speed",
    "from_torque",
    "to_speed",
    "inertia",
    "gear",
    "load_torque",
    "sample_time",
    "mode",
    "out",
];

/// Arguments of `ferrocam otg`. Without CONFIG the axis is the constant-inertia reference
/// axis (J = 0.1 kg·m², G = 33, 100 N·m/s, 0.5 N·m, 2 rad/s, sampled at 0.4 ms); with CONFIG
/// its `[load]` (any kind, position-dependent inertia and load torque) and `[axis]`.
#[derive(clap::Args)]
pub struct Args {
    /// TOML configuration: its `[load]` is the load of the single case, `[axis]` gives the
    /// constant inertia (`rotor_inertia`), the torque limit (`peak_torque`) and the sample
    /// time; also the mechanism of `--stroke` (without it, the built-in reference
    /// mechanism). Not used with `--batch` (each line gives its own axis).
    #[arg(conflicts_with = "batch")]
    config: Option<PathBuf>,
    /// The shortest forward and backward strokes of the configured mechanism (varying
    /// inertia and load torque, peak torque, with `--torque-rate-limit` jerk-limited, in
    /// continuous time), against the worst-case constant-limit plan and the energy-optimal
    /// cheb7 profile at the configured cycle.
    #[arg(long, conflicts_with_all = CASE_FLAGS, conflicts_with = "batch")]
    stroke: bool,
    /// Several axes: the `[[axes]]` tables of CONFIG (each with its own start, target,
    /// limits, inertia, gear and optional `[axes.load]`), moved together as `--sync` says;
    /// writes otg_axes.csv (a column group per axis) and plots.
    #[arg(long, requires = "config", conflicts_with_all = ["stroke", "to", "to_deg", "from", "from_deg",
          "from_speed", "from_torque", "to_speed", "inertia", "gear", "load_torque",
          "torque_rate_limit", "torque_limit", "speed_limit"])]
    axes: bool,
    /// How the axes of `--axes` move together: `time` (all arrive at once, each on its own
    /// profile), `phase` (on the straight line in joint space) or `none` (each alone).
    #[arg(long, value_enum, default_value_t = SyncArg::Time, requires = "axes")]
    sync: SyncArg,
    /// Target position θ_f [rad].
    #[arg(long, allow_hyphen_values = true, conflicts_with = "to_deg",
          required_unless_present_any = ["batch", "stroke", "to_deg", "axes"])]
    to: Option<f64>,
    /// Target position θ_f [°] (instead of `--to`).
    #[arg(long, allow_hyphen_values = true)]
    to_deg: Option<f64>,
    /// Start position θ0 [rad] (default 0).
    #[arg(long, allow_hyphen_values = true, conflicts_with = "from_deg")]
    from: Option<f64>,
    /// Start position θ0 [°] (instead of `--from`).
    #[arg(long, allow_hyphen_values = true)]
    from_deg: Option<f64>,
    /// Start speed ω0 [rad/s].
    #[arg(long, default_value_t = 0.0, allow_hyphen_values = true)]
    from_speed: f64,
    /// Start motor torque τ0 [N·m] (default: the torque that holds the load at θ0, T_l/G).
    #[arg(long, allow_hyphen_values = true)]
    from_torque: Option<f64>,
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
    /// Constant load torque T_l [N·m] (the torque the motor must supply to hold the load);
    /// not with a CONFIG load, whose `[load]` gives T_l.
    #[arg(long, allow_hyphen_values = true)]
    load_torque: Option<f64>,
    /// Torque rate limit |u| [N·m/s] (default 100; with a CONFIG load or `--stroke` absent
    /// means no torque-rate limit).
    #[arg(long, allow_hyphen_values = true)]
    torque_rate_limit: Option<f64>,
    /// Torque limit |τ| [N·m] (default 0.5; with CONFIG `[axis] peak_torque`).
    #[arg(long, allow_hyphen_values = true)]
    torque_limit: Option<f64>,
    /// Speed limit |ω| [rad/s] (default 2; with CONFIG or `--stroke` 314.16 = 3000 rpm).
    #[arg(long, allow_hyphen_values = true)]
    speed_limit: Option<f64>,
    /// Sample time h [s] of sampled mode and of the trajectory file (default 0.4 ms; with
    /// CONFIG its `[axis] sample_time`).
    #[arg(long, allow_hyphen_values = true)]
    sample_time: Option<f64>,
    /// Sampled or continuous (default sampled; with a CONFIG load continuous).
    #[arg(long, value_enum)]
    mode: Option<ModeArg>,
    /// Batch: one JSON case per line; one JSON result per line on stdout.
    #[arg(long, value_name = "FILE.jsonl", conflicts_with_all = CASE_FLAGS, conflicts_with = "json")]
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

/// One case: what to plan, and the sample time of its trajectory file and sample count.
struct Case {
    input: Input<Box<dyn Load>>,
    sample_time: f64,
    /// How messages name the load, if it came from a file.
    what: Option<String>,
}

/// What one planned case gave.
#[derive(Debug, Serialize)]
struct Outcome {
    ok: bool,
    planner: Option<&'static str>,
    duration_s: Option<f64>,
    /// Sample intervals: of the sampled trajectory, or ⌈T/h⌉ of the continuous one.
    samples: Option<u64>,
    max_violation: Option<f64>,
    final_error: Option<f64>,
    error: Option<String>,
}

impl Outcome {
    fn failed(error: String) -> Self {
        Self {
            ok: false,
            planner: None,
            duration_s: None,
            samples: None,
            max_violation: None,
            final_error: None,
            error: Some(error),
        }
    }
}

/// Plans `case` and measures the result (no samples are made: the duration of a continuous
/// move of any length is answered).
fn answer(case: &Case) -> Result<(Trajectory<'_, Box<dyn Load>>, Outcome)> {
    let traj = match &case.what {
        Some(what) => plan(&case.input).with_context(|| what.clone())?,
        None => plan(&case.input)?,
    };
    let duration = traj.duration();
    let intervals = (duration / case.sample_time).ceil();
    let outcome = Outcome {
        ok: true,
        planner: Some(traj.planner().name()),
        duration_s: Some(duration),
        samples: (intervals < 1e15).then_some(intervals as u64),
        max_violation: Some(traj.limit_violation()?),
        final_error: Some(traj.final_error()?),
        error: None,
    };
    Ok((traj, outcome))
}

fn case_from_args(args: &Args) -> Result<Case> {
    let deg = |rad: Option<f64>, deg: Option<f64>| rad.or(deg.map(f64::to_radians));
    let to = deg(args.to, args.to_deg).context("--to is required without --batch")?;
    let from = deg(args.from, args.from_deg).unwrap_or(0.0);
    let (input, sample_time, what) = if let Some(path) = &args.config {
        let config = Config::from_file(path)?;
        let machine = config.machine()?;
        anyhow::ensure!(
            args.load_torque.is_none(),
            "--load-torque is not used with a CONFIG load (its [load] gives T_l)"
        );
        let h = args.sample_time.unwrap_or(config.axis.sample_time);
        let torque = args.torque_limit.unwrap_or(machine.axis.peak_torque);
        let input = Input {
            load: machine.load,
            inertia: args.inertia.unwrap_or(machine.axis.rotor_inertia),
            gear: args.gear.unwrap_or(1.0),
            start: AxisState::default(),
            target: OtgTarget::default(),
            limits: Limits::symmetric(
                args.torque_rate_limit,
                torque,
                args.speed_limit.unwrap_or(MACHINE_SPEED),
            ),
            mode: Mode::Continuous,
        };
        (input, h, Some(format!("{}: [load]", config.name())))
    } else {
        let load = ConstantLoad::new(args.inertia.unwrap_or(0.1))
            .and_then(|l| l.with_torque(args.load_torque.unwrap_or(0.0)))?;
        let input = Input {
            load: Box::new(load) as Box<dyn Load>,
            inertia: 0.0,
            gear: args.gear.unwrap_or(33.0),
            start: AxisState::default(),
            target: OtgTarget::default(),
            limits: Limits::symmetric(
                Some(args.torque_rate_limit.unwrap_or(100.0)),
                args.torque_limit.unwrap_or(0.5),
                args.speed_limit.unwrap_or(2.0),
            ),
            mode: Mode::Continuous,
        };
        (input, args.sample_time.unwrap_or(0.4e-3), None)
    };
    let sampled = match args.mode {
        Some(m) => m == ModeArg::Sampled,
        None => args.config.is_none(),
    };
    let hold = input.holding_torque(from);
    let input = Input {
        start: AxisState {
            position: from,
            speed: args.from_speed,
            torque: args.from_torque.unwrap_or(hold),
        },
        target: OtgTarget {
            position: to,
            speed: args.to_speed,
        },
        mode: if sampled {
            Mode::Sampled { sample_time }
        } else {
            Mode::Continuous
        },
        ..input
    };
    Ok(Case {
        input,
        sample_time,
        what,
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
    if let (true, Some(config)) = (args.axes, &args.config) {
        return otg_axes::run(
            config,
            args.sync,
            args.mode,
            args.sample_time,
            &args.out,
            args.json,
        );
    }
    let case = case_from_args(args)?;
    let (traj, outcome) = answer(&case)?;
    // Only the trajectory file has a size limit (checked before anything is allocated).
    let samples = traj.samples(case.sample_time)?;
    let out = OutDir::create(&args.out)?;
    let rows: Vec<[f64; 5]> = samples
        .iter()
        .map(|s| [s.time, s.torque_rate, s.torque, s.position, s.speed])
        .collect();
    out.write_csv(
        "otg.csv",
        &[
            "t_s",
            "torque_rate_nm_per_s",
            "torque_nm",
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
    let mut text = String::new();
    if args.json {
        text = serde_json::to_string(&outcome)? + "\n";
    } else {
        use std::fmt::Write as _;
        let planner = traj.planner().name();
        writeln!(text, "planner        {planner}")?;
        writeln!(text, "duration       {:.6} ms", traj.duration() * 1e3)?;
        if let Some(h) = traj.sample_time() {
            writeln!(text, "samples        {} of {h} s", samples.len() - 1)?;
        }
        writeln!(
            text,
            "max violation  {:.3e} (relative to the limit)",
            outcome.max_violation.unwrap_or(0.0)
        )?;
        writeln!(
            text,
            "final error    {:.3e}",
            outcome.final_error.unwrap_or(0.0)
        )?;
        for f in files {
            writeln!(text, "wrote          {}", f.display())?;
        }
    }
    ferrocam_cli::output::print(&text)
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
    /// Default sampled; with `load` continuous.
    mode: Option<ModeArg>,
    /// A load, as `[load]` of the config (`{"kind": "table", "path": …}` with the path
    /// relative to the batch file or absolute; polynomial and slider-crank are scaled to the
    /// reference stroke).
    load: Option<LoadSection>,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct BatchStart {
    position: f64,
    #[serde(default)]
    velocity: f64,
    /// Default: the torque that holds the load at the start.
    torque: Option<f64>,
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
    /// Absent: no torque-rate limit (rest-to-rest moves only).
    torque_rate: Option<f64>,
    torque: f64,
    speed: f64,
    torque_rate_min: Option<f64>,
    torque_min: Option<f64>,
    speed_min: Option<f64>,
}

fn case_from_line(line: &str, base_dir: &Path) -> Result<Case> {
    let c: BatchCase = serde_json::from_str(line)?;
    let l = &c.limits;
    let (load, what, sampled_by_default): (Box<dyn Load>, Option<String>, bool) = match &c.load {
        Some(section) => {
            anyhow::ensure!(
                c.load_torque == 0.0,
                "load_torque must be 0 with a load (the load gives T_l)"
            );
            let (load, what) = section.instantiate(base_dir, ferrocam::reference::STROKE)?;
            (load, Some(what), false)
        }
        None => (
            Box::new(ConstantLoad::new(0.0)?.with_torque(c.load_torque)?),
            None,
            true,
        ),
    };
    let sampled = c.mode.map_or(sampled_by_default, |m| m == ModeArg::Sampled);
    let limits = Limits {
        torque_rate: l.torque_rate.map(|u| Bounds {
            min: l.torque_rate_min.unwrap_or(-u),
            max: u,
        }),
        torque: Bounds {
            min: l.torque_min.unwrap_or(-l.torque),
            max: l.torque,
        },
        speed: Bounds {
            min: l.speed_min.unwrap_or(-l.speed),
            max: l.speed,
        },
    };
    let hold = load.torque(c.start.position) / c.gear;
    let input = Input {
        load,
        inertia: c.inertia,
        gear: c.gear,
        start: AxisState {
            position: c.start.position,
            speed: c.start.velocity,
            torque: c.start.torque.unwrap_or(hold),
        },
        target: OtgTarget {
            position: c.target.position,
            speed: c.target.velocity,
        },
        limits,
        mode: if sampled {
            Mode::Sampled {
                sample_time: c.sample_time,
            }
        } else {
            Mode::Continuous
        },
    };
    Ok(Case {
        input,
        sample_time: c.sample_time,
        what,
    })
}

/// The answer to one batch line as a JSON object: a multi-axis line (with `"axes"`) or a
/// one-axis one; errors become a failed outcome naming `at` (file and line).
fn answer_line(line: &str, base_dir: &Path, at: &str) -> Result<String> {
    let multi =
        serde_json::from_str::<serde_json::Value>(line).is_ok_and(|v| v.get("axes").is_some());
    Ok(if multi {
        let o = otg_axes::answer_line(line, base_dir)
            .unwrap_or_else(|e| MultiOutcome::failed(format!("{at}: {e:#}")));
        serde_json::to_string(&o)?
    } else {
        let o = case_from_line(line, base_dir)
            .and_then(|c| Ok(answer(&c)?.1))
            .unwrap_or_else(|e| Outcome::failed(format!("{at}: {e:#}")));
        serde_json::to_string(&o)?
    })
}

fn run_batch(path: &Path) -> Result<()> {
    let file = ferrocam_cli::input::open(path, "batch file", ferrocam_cli::input::MAX_CSV_BYTES)?;
    let base_dir = path.parent().unwrap_or_else(|| Path::new("."));
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let mut reader = BufReader::new(file);
    let mut bytes = Vec::new();
    for number in 1.. {
        bytes.clear();
        let read = reader
            .read_until(b'\n', &mut bytes)
            .with_context(|| format!("{}:{number}: cannot read", path.display()))?;
        if read == 0 {
            break;
        }
        let outcome = match std::str::from_utf8(&bytes) {
            Err(_) => Some(serde_json::to_string(&Outcome::failed(format!(
                "{}:{number}: the line is not UTF-8 text",
                path.display()
            )))?),
            Ok(line) => {
                // A UTF-8 byte-order mark on the first line, CRLF line ends.
                let line = line.trim_start_matches('\u{feff}').trim();
                (!line.is_empty())
                    .then(|| answer_line(line, base_dir, &format!("{}:{number}", path.display())))
                    .transpose()?
            }
        };
        if let Some(outcome) = outcome {
            writeln!(out, "{outcome}").context("cannot write to standard output")?;
        }
    }
    out.flush().context("cannot write to standard output")?;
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
    input: &Input<&dyn Load>,
    configured_s: f64,
    cheb7: &ferrocam::optimize::Optimized,
) -> Result<StrokeMove> {
    let time_optimal_s = plan(input)?.duration();
    let worst = worst_case(input)?;
    let worst_case_s = worst.map(|w| w.duration);
    Ok(StrokeMove {
        time_optimal_s,
        worst_case_s,
        shorter_percent: worst_case_s.map(|w| 100.0 * (1.0 - time_optimal_s / w)),
        worst_case_torque_ratio: worst.and_then(|w| w.torque_ratio),
        worst_case_torque_rate_ratio: worst.and_then(|w| w.torque_rate_ratio),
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
    let stroke = |from: f64, to: f64| Input {
        load,
        inertia: machine.axis.rotor_inertia,
        gear: 1.0,
        start: AxisState {
            position: from,
            speed: 0.0,
            torque: load.torque(from),
        },
        target: OtgTarget {
            position: to,
            speed: 0.0,
        },
        limits: Limits::symmetric(rate, peak, speed),
        mode: Mode::Continuous,
    };
    let s = Stroke {
        stroke_rad: d,
        peak_torque_nm: peak,
        speed_limit_rad_per_s: speed,
        torque_rate_limit_nm_per_s: rate,
        forward: stroke_move(&stroke(0.0, d), machine.cycle.t_ab, &cheb7.forward)
            .context("forward stroke A → B")?,
        backward: stroke_move(&stroke(d, 0.0), machine.cycle.t_ba, &cheb7.backward)
            .context("backward stroke B → A")?,
    };
    if args.json {
        return ferrocam_cli::output::print(&(serde_json::to_string(&s)? + "\n"));
    }
    use std::fmt::Write as _;
    let mut text = String::new();
    let ms = |t: Option<f64>| t.map_or("—".to_owned(), |t| format!("{:.3} ms", t * 1e3));
    let jerk = rate.map_or("no torque-rate limit".to_owned(), |u| {
        format!("torque rate ≤ {u} N·m/s")
    });
    writeln!(
        text,
        "stroke {d:.4} rad, peak torque ±{peak} N·m, speed ≤ {speed:.2} rad/s, {jerk}"
    )?;
    writeln!(
        text,
        "              time-optimal   worst-case constant   shorter   configured   cheb7 T_max / T_RMS at configured"
    )?;
    for (name, m) in [("A → B (t_AB)", &s.forward), ("B → A (t_BA)", &s.backward)] {
        writeln!(
            text,
            "{name}  {:>12}   {:>19}   {:>7}   {:>10}   {:.2} / {:.2} N·m",
            ms(Some(m.time_optimal_s)),
            ms(m.worst_case_s),
            m.shorter_percent
                .map_or("—".to_owned(), |p| format!("{p:.1} %")),
            ms(Some(m.configured_s)),
            m.cheb7_peak_torque_nm,
            m.cheb7_rms_torque_nm
        )?;
    }
    for (name, m) in [("A → B", &s.forward), ("B → A", &s.backward)] {
        if let (Some(t), Some(r)) = (m.worst_case_torque_ratio, m.worst_case_torque_rate_ratio) {
            writeln!(
                text,
                "{name}: the worst-case plan executed on the true model needs {:.1} % of the torque limit and {:.1} % of the torque-rate limit{}",
                100.0 * t,
                100.0 * r,
                if t > 1.0 || r > 1.0 {
                    " (not feasible)"
                } else {
                    ""
                }
            )?;
        }
    }
    ferrocam_cli::output::print(&text)
}
