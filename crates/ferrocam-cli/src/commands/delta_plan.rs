//! `ferrocam delta move` and `ferrocam delta cycle`: time-optimal plate moves of the delta
//! robot under its motors' peak torque, speed and (optionally) torque rate
//! ([`ferrocam::robot::delta::plan_move`]), and the pick-and-place cycle against the
//! payload ([`ferrocam::robot::delta::plan_cycle`]).

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use ferrocam::otg::path::{Limit, Motion};
use ferrocam::robot::delta::{
    DeltaMove, DeltaParameters, DeltaRobot, Gate, JointLinePath, LinePath, MoveOptions, MoveSample,
    PlatePath, cycle_times, max_payload, plan_cycle, plan_move, worst_case_move,
};
use ferrocam_cli::config::Config;
use ferrocam_cli::output::{OutDir, print};
use ferrocam_cli::plot::{Figure, Panel};
use serde::Serialize;

/// `ferrocam delta move` arguments.
#[derive(clap::Args)]
pub struct MoveArgs {
    /// TOML configuration with a `[robot]` section (optional: the built-in reference robot).
    #[arg(value_name = "CONFIG")]
    config: Option<PathBuf>,
    /// Start of the plate's straight line, X,Y,Z \[m\].
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true)]
    from: String,
    /// End of the line, X,Y,Z \[m\].
    #[arg(long, value_name = "X,Y,Z", allow_hyphen_values = true)]
    to: String,
    /// Limit the motor torque rate too (a jerk-limited move).
    #[arg(long)]
    torque_rate_limit: bool,
    /// Also plan the move with constant worst-case limits and execute it on the true dynamics.
    #[arg(long)]
    worst_case: bool,
    /// Also plan the straight line in joint space between the same end points.
    #[arg(long)]
    joint_line: bool,
    /// Sample time of the trajectory CSV \[s\].
    #[arg(long, value_name = "H", default_value_t = 1e-3)]
    sample_time: f64,
    /// Directory for move.csv and move.svg/png, created if needed.
    #[arg(long, value_name = "DIR", default_value = "ferrocam-out")]
    out: PathBuf,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    json: bool,
}

/// `ferrocam delta cycle` arguments.
#[derive(clap::Args)]
pub struct CycleArgs {
    /// TOML configuration with a `[robot]` section (optional: the built-in reference robot).
    #[arg(value_name = "CONFIG")]
    config: Option<PathBuf>,
    /// Payloads of the sweep, A..B \[kg\] (default 0 .. 90 % of the largest the motors hold).
    #[arg(long, value_name = "A..B")]
    payload_range: Option<String>,
    /// Points of the payload sweep.
    #[arg(long, value_name = "N", default_value_t = 10)]
    points: usize,
    /// Limit the motor torque rate too.
    #[arg(long)]
    torque_rate_limit: bool,
    /// Sample time of the feedforward CSV \[s\].
    #[arg(long, value_name = "H", default_value_t = 1e-3)]
    sample_time: f64,
    /// Directory for the CSVs and plots, created if needed.
    #[arg(long, value_name = "DIR", default_value = "ferrocam-out")]
    out: PathBuf,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    json: bool,
}

/// Three comma-separated numbers.
fn triple(text: &str, what: &str) -> Result<[f64; 3]> {
    let parts: Vec<Option<f64>> = text.split(',').map(|p| p.trim().parse().ok()).collect();
    match parts.as_slice() {
        [Some(a), Some(b), Some(c)] => Ok([*a, *b, *c]),
        _ => bail!("--{what} `{text}`: expected three numbers separated by commas, X,Y,Z in m"),
    }
}

fn robot(config: Option<&std::path::Path>) -> Result<(String, DeltaRobot)> {
    let config = Config::from_optional_file(config)?;
    Ok((config.name(), config.delta_robot()?))
}

fn rpm(w: f64) -> f64 {
    w * 30.0 / std::f64::consts::PI
}

/// One stretch of the plan for the report.
#[derive(Serialize)]
struct BindingReport {
    from_s_m: f64,
    to_s_m: f64,
    from_t_s: f64,
    to_t_s: f64,
    motor: Option<usize>,
    limit: Option<&'static str>,
    motion: &'static str,
}

fn bindings<P: PlatePath>(m: &DeltaMove<P>) -> Vec<BindingReport> {
    m.stretches()
        .into_iter()
        .map(|s| BindingReport {
            from_s_m: s.s.0,
            to_s_m: s.s.1,
            from_t_s: s.t.0,
            to_t_s: s.t.1,
            motor: s.binding.map(|b| b.constraint + 1),
            limit: s.binding.map(|b| match b.limit {
                Limit::TorqueMax | Limit::TorqueMin => "torque",
                Limit::SpeedMax | Limit::SpeedMin => "speed",
            }),
            motion: match s.motion {
                Motion::Accelerate => "accelerate",
                Motion::Brake => "brake",
                Motion::Slide => "at the speed limit",
            },
        })
        .collect()
}

/// Peak |motor torque| and |motor speed| per axis over `samples`.
fn peaks(samples: &[MoveSample]) -> ([f64; 3], [f64; 3]) {
    let mut torque = [0.0_f64; 3];
    let mut speed = [0.0_f64; 3];
    for s in samples {
        for k in 0..3 {
            torque[k] = torque[k].max(s.motor_torque[k].abs());
            speed[k] = speed[k].max(rpm(s.motor_speed[k].abs()));
        }
    }
    (torque, speed)
}

/// The samples as CSV rows: t, s, ṡ, s̈, plate position, velocity, acceleration, joint
/// angles, motor speeds (rpm), motor torques.
const MOVE_HEADER: [&str; 23] = [
    "t",
    "s",
    "s_dot",
    "s_ddot",
    "x",
    "y",
    "z",
    "vx",
    "vy",
    "vz",
    "ax",
    "ay",
    "az",
    "theta1",
    "theta2",
    "theta3",
    "motor_speed1_rpm",
    "motor_speed2_rpm",
    "motor_speed3_rpm",
    "motor_torque1",
    "motor_torque2",
    "motor_torque3",
    "plate_speed",
];

fn move_row(s: &MoveSample, t0: f64) -> Vec<f64> {
    let mut row = vec![t0 + s.time, s.s, s.s_dot, s.s_ddot];
    row.extend(s.position);
    row.extend(s.velocity);
    row.extend(s.acceleration);
    row.extend(s.theta);
    row.extend(s.motor_speed.map(rpm));
    row.extend(s.motor_torque);
    row.push(s.velocity.iter().map(|v| v * v).sum::<f64>().sqrt());
    row
}

/// Motor torques and speeds against time.
fn motor_figure(title: &str, samples: &[MoveSample], p: &DeltaParameters) -> Figure {
    let mut torque = Panel::new("motor torque [N·m]");
    let mut speed = Panel::new("motor speed [rpm]");
    for k in 0..3 {
        torque = torque.line(
            format!("motor {}", k + 1),
            samples.iter().map(|s| (s.time, s.motor_torque[k])),
        );
        speed = speed.line(
            format!("motor {}", k + 1),
            samples.iter().map(|s| (s.time, rpm(s.motor_speed[k]))),
        );
    }
    let d = samples.last().map_or(0.0, |s| s.time);
    torque = torque
        .line(
            "peak torque",
            [(0.0, p.motor_peak_torque), (d, p.motor_peak_torque)],
        )
        .line(
            "-peak torque",
            [(0.0, -p.motor_peak_torque), (d, -p.motor_peak_torque)],
        );
    let max = rpm(p.motor_max_speed);
    speed = speed
        .line("speed limit", [(0.0, max), (d, max)])
        .line("-speed limit", [(0.0, -max), (d, -max)]);
    Figure::new(title, "time t [s]").panel(torque).panel(speed)
}

#[derive(Serialize)]
struct MoveReport {
    robot: String,
    from_m: [f64; 3],
    to_m: [f64; 3],
    torque_rate_limit: bool,
    duration_s: f64,
    samples: usize,
    peak_motor_torque_nm: [f64; 3],
    peak_motor_speed_rpm: [f64; 3],
    binding: Vec<BindingReport>,
    smoothing_window_s: f64,
    worst_case_duration_s: Option<f64>,
    worst_case_torque_ratio: Option<f64>,
    worst_case_speed_ratio: Option<f64>,
    worst_case_torque_rate_ratio: Option<f64>,
    joint_line_duration_s: Option<f64>,
    joint_line_max_deviation_mm: Option<f64>,
    out: String,
}

/// Runs `ferrocam delta move`.
pub fn run_move(args: &MoveArgs) -> Result<()> {
    let (name, robot) = robot(args.config.as_deref())?;
    let from = triple(&args.from, "from")?;
    let to = triple(&args.to, "to")?;
    let options = MoveOptions {
        torque_rate: args.torque_rate_limit,
        ..MoveOptions::default()
    };
    let line = LinePath::new(from, to).context("the move")?;
    let planned = plan_move(&robot, &line, &options).context("the move")?;
    let samples = planned.samples(args.sample_time).context("--sample-time")?;
    let worst = if args.worst_case {
        Some(worst_case_move(&robot, &line, &options).context("the worst-case plan")?)
    } else {
        None
    };
    let joint = if args.joint_line {
        let path = JointLinePath::new(&robot, from, to).context("the joint line")?;
        let m = plan_move(&robot, &path, &options).context("the joint line")?;
        // Largest distance of the plate from the straight line.
        let (dir, len) = {
            let d: Vec<f64> = (0..3).map(|i| to[i] - from[i]).collect();
            let l = d.iter().map(|v| v * v).sum::<f64>().sqrt();
            ([d[0] / l, d[1] / l, d[2] / l], l)
        };
        let mut off = 0.0_f64;
        for i in 0..=1000 {
            let p = path.point(f64::from(i) / 1000.0)?.position;
            let r: Vec<f64> = (0..3).map(|k| p[k] - from[k]).collect();
            let along = (r[0] * dir[0] + r[1] * dir[1] + r[2] * dir[2]).clamp(0.0, len);
            let d2: f64 = (0..3).map(|k| (r[k] - along * dir[k]).powi(2)).sum();
            off = off.max(d2.sqrt());
        }
        Some((m.duration(), 1e3 * off))
    } else {
        None
    };
    let (torque, speed) = peaks(&samples);
    let report = MoveReport {
        robot: name,
        from_m: from,
        to_m: to,
        torque_rate_limit: args.torque_rate_limit,
        duration_s: planned.duration(),
        samples: samples.len(),
        peak_motor_torque_nm: torque,
        peak_motor_speed_rpm: speed,
        binding: bindings(&planned),
        smoothing_window_s: planned.trajectory().window(),
        worst_case_duration_s: worst.map(|w| w.duration),
        worst_case_torque_ratio: worst.map(|w| w.torque_ratio),
        worst_case_speed_ratio: worst.map(|w| w.speed_ratio),
        worst_case_torque_rate_ratio: worst.map(|w| w.torque_rate_ratio),
        joint_line_duration_s: joint.map(|j| j.0),
        joint_line_max_deviation_mm: joint.map(|j| j.1),
        out: args.out.display().to_string(),
    };
    let out = OutDir::create(&args.out)?;
    out.write_csv(
        "move.csv",
        &MOVE_HEADER,
        samples.iter().map(|s| move_row(s, 0.0)),
    )?;
    motor_figure(
        "delta move: motor torque and speed",
        &samples,
        robot.parameters(),
    )
    .save(&out, "move")?;
    out.commit()?;
    if args.json {
        return print(&format!("{}\n", serde_json::to_string(&report)?));
    }
    let mut s = String::new();
    let _ = writeln!(
        s,
        "delta move ({}), {}",
        report.robot,
        if args.torque_rate_limit {
            "torque, speed and torque-rate limits"
        } else {
            "torque and speed limits"
        }
    );
    let _ = writeln!(
        s,
        "  from ({:.4}, {:.4}, {:.4}) m to ({:.4}, {:.4}, {:.4}) m: {:.6} s",
        from[0], from[1], from[2], to[0], to[1], to[2], report.duration_s
    );
    let _ = writeln!(s, "  motor  peak torque [N·m]  peak speed [rpm]");
    for k in 0..3 {
        let _ = writeln!(s, "  {}      {:<19.4} {:.1}", k + 1, torque[k], speed[k]);
    }
    let _ = writeln!(s, "  what limits where:");
    for b in &report.binding {
        let who = match (b.motor, b.limit) {
            (Some(m), Some(l)) => format!("motor {m} {l}"),
            _ => "nothing".into(),
        };
        let _ = writeln!(
            s,
            "    s {:.4} .. {:.4} m, t {:.4} .. {:.4} s: {} ({})",
            b.from_s_m, b.to_s_m, b.from_t_s, b.to_t_s, b.motion, who
        );
    }
    if let Some(w) = worst {
        let _ = writeln!(
            s,
            "  worst-case constant limits: {:.6} s ({:+.1} %); on the true dynamics torque {:.3}, speed {:.3}, torque rate {:.3} of the limits",
            w.duration,
            100.0 * (w.duration / report.duration_s - 1.0),
            w.torque_ratio,
            w.speed_ratio,
            w.torque_rate_ratio
        );
    }
    if let Some((d, off)) = joint {
        let _ = writeln!(
            s,
            "  straight line in joint space: {d:.6} s ({:+.1} %), the plate up to {off:.2} mm off the line",
            100.0 * (d / report.duration_s - 1.0)
        );
    }
    let _ = writeln!(s, "  wrote move.csv, move.svg, move.png to {}", report.out);
    print(&s)
}

#[derive(Serialize)]
struct SweepPoint {
    payload_kg: f64,
    cycle_time_s: f64,
    there_s: f64,
    back_s: f64,
}

#[derive(Serialize)]
struct CycleReport {
    robot: String,
    torque_rate_limit: bool,
    payload_kg: f64,
    cycle_time_s: f64,
    there_s: f64,
    back_s: f64,
    max_payload_kg: f64,
    sweep: Vec<SweepPoint>,
    out: String,
}

/// `A..B` in kg.
fn payload_range(text: &str) -> Result<(f64, f64)> {
    let parse = |p: &str| {
        p.trim()
            .parse::<f64>()
            .ok()
            .filter(|v| v.is_finite() && *v >= 0.0)
    };
    match text.split_once("..").map(|(a, b)| (parse(a), parse(b))) {
        Some((Some(a), Some(b))) if a <= b => Ok((a, b)),
        _ => bail!("--payload-range `{text}`: expected A..B with 0 <= A <= B in kg, e.g. 0..10"),
    }
}

/// Runs `ferrocam delta cycle`.
pub fn run_cycle(args: &CycleArgs) -> Result<()> {
    let (name, robot) = robot(args.config.as_deref())?;
    if !(2..=1000).contains(&args.points) {
        bail!("--points {}: expected 2 to 1000", args.points);
    }
    let options = MoveOptions {
        torque_rate: args.torque_rate_limit,
        ..MoveOptions::default()
    };
    let gate = Gate::standard();
    let cycle = plan_cycle(&robot, &gate, &options).context("the cycle")?;
    let max = max_payload(&robot, &gate, &options).context("the largest payload")?;
    let (a, b) = match &args.payload_range {
        Some(r) => payload_range(r)?,
        None => (0.0, 0.9 * max),
    };
    let payloads: Vec<f64> = (0..args.points)
        .map(|i| a + (b - a) * i as f64 / (args.points - 1) as f64)
        .collect();
    let sweep = cycle_times(&robot, &gate, &options, &payloads).context("the payload sweep")?;
    let there = cycle
        .there
        .samples(args.sample_time)
        .context("--sample-time")?;
    let back = cycle
        .back
        .samples(args.sample_time)
        .context("--sample-time")?;
    let report = CycleReport {
        robot: name,
        torque_rate_limit: args.torque_rate_limit,
        payload_kg: robot.parameters().payload_mass,
        cycle_time_s: cycle.cycle_time(),
        there_s: cycle.there.duration(),
        back_s: cycle.back.duration(),
        max_payload_kg: max,
        sweep: sweep
            .iter()
            .map(|p| SweepPoint {
                payload_kg: p.payload,
                cycle_time_s: p.cycle_time,
                there_s: p.there,
                back_s: p.back,
            })
            .collect(),
        out: args.out.display().to_string(),
    };
    let out = OutDir::create(&args.out)?;
    let t_back = cycle.there.duration();
    let rows = there
        .iter()
        .map(|s| move_row(s, 0.0))
        .chain(back.iter().map(|s| move_row(s, t_back)));
    out.write_csv("cycle.csv", &MOVE_HEADER, rows)?;
    out.write_csv(
        "cycle_payload.csv",
        &["payload_kg", "cycle_time_s", "there_s", "back_s"],
        sweep
            .iter()
            .map(|p| [p.payload, p.cycle_time, p.there, p.back]),
    )?;
    let mut all: Vec<MoveSample> = there.clone();
    all.extend(back.iter().map(|s| MoveSample {
        time: s.time + t_back,
        ..*s
    }));
    motor_figure(
        "pick-and-place cycle: motor torque feedforward and speed",
        &all,
        robot.parameters(),
    )
    .save(&out, "cycle")?;
    Figure::new("pick-and-place cycle time against payload", "payload [kg]")
        .panel(Panel::new("cycle time [s]").line(
            "25 / 305 / 25 mm, there and back",
            sweep.iter().map(|p| (p.payload, p.cycle_time)),
        ))
        .save(&out, "cycle_payload")?;
    out.commit()?;
    if args.json {
        return print(&format!("{}\n", serde_json::to_string(&report)?));
    }
    let mut s = String::new();
    let _ = writeln!(
        s,
        "delta pick-and-place cycle ({}): 25 mm up, 305 mm across, 25 mm down and back, corners blended over 20 mm",
        report.robot
    );
    let _ = writeln!(
        s,
        "  at {} kg payload: {:.6} s (there {:.6} s, back {:.6} s)",
        report.payload_kg, report.cycle_time_s, report.there_s, report.back_s
    );
    let _ = writeln!(s, "  the motors hold up to {:.3} kg on the gate", max);
    let _ = writeln!(s, "  payload [kg]  cycle time [s]");
    for p in &report.sweep {
        let _ = writeln!(s, "  {:<13.3} {:.6}", p.payload_kg, p.cycle_time_s);
    }
    let _ = writeln!(
        s,
        "  wrote cycle.csv (feedforward), cycle_payload.csv, cycle.svg/png, cycle_payload.svg/png to {}",
        report.out
    );
    print(&s)
}
