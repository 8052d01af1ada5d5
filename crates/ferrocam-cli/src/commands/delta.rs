//! `ferrocam delta`: the delta robot's kinematics and rigid-body dynamics
//! ([`ferrocam::robot::delta`]). The robot is the config's `[robot]` section, or the
//! built-in reference robot without one. Positions in m, joint angles in rad (arm side).

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow, bail};
use ferrocam::error::Readable;
use ferrocam::robot::delta::{
    Conditioning, DeltaRobot, JointDynamics, MIN_CONDITIONING, PlateMotion, Triple,
};
use ferrocam_cli::config::Config;
use ferrocam_cli::output::{OutDir, print};
use serde::Serialize;

/// Arguments of `ferrocam delta`.
#[derive(clap::Args)]
pub struct Args {
    #[command(subcommand)]
    command: Command,
}

#[derive(clap::Subcommand)]
enum Command {
    /// Inverse kinematics: joint angles (rad, elbows out) for a plate position (m).
    #[command(override_usage = "ferrocam delta ik [CONFIG] X,Y,Z [--json]")]
    Ik(PointArgs),
    /// Forward kinematics: the plate position (m) for joint angles (rad).
    #[command(override_usage = "ferrocam delta fk [CONFIG] T1,T2,T3 [--json]")]
    Fk(PointArgs),
    /// Rigid-body inverse dynamics along a plate path: joint motion, arm and motor
    /// torques, peaks against the motor limits.
    #[command(override_usage = "ferrocam delta dynamics [CONFIG] PATH.csv [--out DIR] [--json]")]
    Dynamics(DynamicsArgs),
    /// Time-optimal straight-line move of the plate under the motors' peak torque, speed
    /// and (optionally) torque rate: duration, what limits where, a trajectory CSV and plots.
    #[command(
        name = "move",
        override_usage = "ferrocam delta move [CONFIG] --from X,Y,Z --to X,Y,Z [--torque-rate-limit] [--worst-case] [--joint-line] [--out DIR] [--json]"
    )]
    Move(super::delta_plan::MoveArgs),
    /// The pick-and-place cycle (25 mm up, 305 mm across, 25 mm down and back): cycle time,
    /// against payload, the motor torque feedforward per axis as CSV, plots.
    #[command(
        override_usage = "ferrocam delta cycle [CONFIG] [--payload-range A..B] [--out DIR] [--json]"
    )]
    Cycle(super::delta_plan::CycleArgs),
}

/// `[CONFIG] VALUES [--json]`.
#[derive(clap::Args)]
struct PointArgs {
    /// TOML configuration with a `[robot]` section (optional; without it the reference
    /// robot), or the values when there is no config.
    #[arg(value_name = "CONFIG", allow_hyphen_values = true)]
    first: String,
    /// Three numbers separated by commas: X,Y,Z of the plate centre \[m\] (ik) or the
    /// joint angles T1,T2,T3 \[rad\] (fk).
    #[arg(value_name = "VALUES", allow_hyphen_values = true)]
    second: Option<String>,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    json: bool,
}

/// `[CONFIG] PATH.csv [--out DIR] [--json]`.
#[derive(clap::Args)]
struct DynamicsArgs {
    /// TOML configuration with a `[robot]` section (optional), or the path CSV.
    #[arg(value_name = "CONFIG")]
    first: PathBuf,
    /// The plate path: CSV with columns t,x,y,z,vx,vy,vz,ax,ay,az (s, m, m/s, m/s²), time
    /// increasing; lines starting with `#` are comments.
    #[arg(value_name = "PATH.csv")]
    second: Option<PathBuf>,
    /// Directory for dynamics.csv, created if needed.
    #[arg(long, value_name = "DIR", default_value = "ferrocam-out")]
    out: PathBuf,
    /// A row closer than this to a singularity (or beyond one) is an error: the
    /// dimensionless conditioning of the library's workspace check, 1 best, 0 singular;
    /// torques grow as 1/conditioning toward it.
    #[arg(long, value_name = "C", default_value_t = 1e-3)]
    min_conditioning: f64,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    json: bool,
}

/// Runs `ferrocam delta <command>`.
pub fn run(args: &Args) -> Result<()> {
    match &args.command {
        Command::Ik(a) => inverse_kinematics(a),
        Command::Fk(a) => forward_kinematics(a),
        Command::Dynamics(a) => dynamics(a),
        Command::Move(a) => super::delta_plan::run_move(a),
        Command::Cycle(a) => super::delta_plan::run_cycle(a),
    }
}

/// The config (if two positionals were given) and the robot it describes.
fn robot(config: Option<&Path>) -> Result<(String, DeltaRobot)> {
    let config = Config::from_optional_file(config)?;
    Ok((config.name(), config.delta_robot()?))
}

/// (config, values) from one or two positionals.
fn split<T: Clone>(first: &T, second: Option<&T>) -> (Option<T>, T) {
    match second {
        Some(values) => (Some(first.clone()), values.clone()),
        None => (None, first.clone()),
    }
}

/// Three comma-separated numbers, e.g. `0.1,-0.8,0`.
fn parse_triple(text: &str, what: &str) -> Result<[f64; 3]> {
    if text.starts_with("--") {
        bail!("unknown option `{text}` (see --help)");
    }
    let parts: Vec<&str> = text.split(',').map(str::trim).collect();
    let numbers: Option<Vec<f64>> = parts.iter().map(|p| p.parse().ok()).collect();
    match numbers.as_deref() {
        Some(&[a, b, c]) => Ok([a, b, c]),
        _ => bail!("{what} `{text}`: expected three numbers separated by commas"),
    }
}

/// A pose as `delta ik` and `delta fk` print it.
#[derive(Serialize)]
struct PoseReport {
    robot: String,
    x_m: f64,
    y_m: f64,
    z_m: f64,
    theta1_rad: f64,
    theta2_rad: f64,
    theta3_rad: f64,
    /// G θ_i \[rad\].
    motor_angle_rad: [f64; 3],
    /// [`Conditioning::parallel`].
    parallel_conditioning: f64,
    /// [`Conditioning::serial`].
    serial_conditioning: [f64; 3],
    /// Reachable, elbows out, in the plate-below assembly mode and at least
    /// [`MIN_CONDITIONING`] from every singularity.
    in_workspace: bool,
}

impl PoseReport {
    fn new(
        robot_name: String,
        robot: &DeltaRobot,
        position: [f64; 3],
        theta: [f64; 3],
        conditioning: Conditioning,
        in_workspace: bool,
    ) -> Self {
        let gear = robot.parameters().gear;
        Self {
            robot: robot_name,
            x_m: position[0],
            y_m: position[1],
            z_m: position[2],
            theta1_rad: theta[0],
            theta2_rad: theta[1],
            theta3_rad: theta[2],
            motor_angle_rad: theta.map(|t| gear * t),
            parallel_conditioning: conditioning.parallel,
            serial_conditioning: conditioning.serial,
            in_workspace,
        }
    }

    fn print(&self, json: bool, title: &str) -> Result<()> {
        if json {
            return print(&format!("{}\n", serde_json::to_string(self)?));
        }
        let mut s = String::new();
        let theta = [self.theta1_rad, self.theta2_rad, self.theta3_rad];
        let _ = writeln!(s, "{title} ({})", self.robot);
        let _ = writeln!(
            s,
            "  plate centre (x, y, z) = ({:.6}, {:.6}, {:.6}) m",
            self.x_m, self.y_m, self.z_m
        );
        let _ = writeln!(
            s,
            "  arm  θ [rad]      θ [°]       motor G·θ [rad]  serial conditioning"
        );
        let arms = theta
            .iter()
            .zip(&self.motor_angle_rad)
            .zip(&self.serial_conditioning);
        for (i, ((t, motor), serial)) in arms.enumerate() {
            let _ = writeln!(
                s,
                "  {}    {:<+11.6} {:<+11.4} {:<+16.4} {:.4}",
                i + 1,
                t,
                t.to_degrees(),
                motor,
                serial
            );
        }
        let _ = writeln!(
            s,
            "  parallel conditioning {:.4}; {}",
            self.parallel_conditioning,
            if self.in_workspace {
                "in the workspace"
            } else {
                "NOT in the workspace"
            }
        );
        print(&s)
    }
}

/// The robot's name, the robot and the three values of `ik` or `fk`.
fn point_inputs(args: &PointArgs, what: &str) -> Result<(String, DeltaRobot, [f64; 3])> {
    let (config, values) = split(&args.first, args.second.as_ref());
    let values = parse_triple(&values, what)?;
    let (name, robot) = robot(config.as_deref().map(Path::new))?;
    Ok((name, robot, values))
}

fn inverse_kinematics(args: &PointArgs) -> Result<()> {
    let (name, robot, position) = point_inputs(args, "plate position X,Y,Z [m]")?;
    let theta = robot
        .inverse_kinematics(position)
        .with_context(|| format!("{name}: inverse kinematics"))?;
    let conditioning = robot.conditioning(position)?;
    let workspace = robot.check_workspace(position, MIN_CONDITIONING);
    if let Err(err) = &workspace {
        eprintln!("warning: {err}");
    }
    PoseReport::new(
        name,
        &robot,
        position,
        theta,
        conditioning,
        workspace.is_ok(),
    )
    .print(args.json, "inverse kinematics, elbows out")
}

fn forward_kinematics(args: &PointArgs) -> Result<()> {
    let (name, robot, theta) = point_inputs(args, "joint angles T1,T2,T3 [rad]")?;
    // An arm's angle is one turn at most: beyond it the motor angle G·θ loses its meaning
    // (and overflows for huge angles).
    for (i, t) in theta.iter().enumerate() {
        anyhow::ensure!(
            t.abs() <= std::f64::consts::TAU,
            "joint angle T{} = {t} rad is outside ±2π rad (one turn of the arm)",
            i + 1
        );
    }
    let position = robot
        .forward_kinematics(theta)
        .with_context(|| format!("{name}: forward kinematics"))?;
    // The plate position is checked by the inverse kinematics: back to the same angles
    // only where every elbow is out.
    let conditioning = robot.conditioning(position)?;
    let back = robot.inverse_kinematics(position)?;
    let elbows_out = back.iter().zip(theta).all(|(b, t)| (b - t).abs() < 1e-9);
    let workspace = robot.check_workspace(position, MIN_CONDITIONING);
    if !elbows_out {
        eprintln!(
            "warning: at these angles an elbow points in; with the elbows out the same plate position needs {} rad",
            Triple(back)
        );
    } else if let Err(err) = &workspace {
        eprintln!("warning: {err}");
    }
    PoseReport::new(
        name,
        &robot,
        position,
        theta,
        conditioning,
        elbows_out && workspace.is_ok(),
    )
    .print(args.json, "forward kinematics, plate below")
}

/// The path CSV's columns, in the order [`PlateMotion`] takes them.
const PATH_COLUMNS: [&str; 10] = ["t", "x", "y", "z", "vx", "vy", "vz", "ax", "ay", "az"];

/// One row of the path and what the robot does there.
struct Sample {
    line: u64,
    t: f64,
    joints: JointDynamics,
    conditioning: Conditioning,
}

/// Reads the path CSV and runs the inverse dynamics on each row: every value a finite
/// number, time strictly increasing, every position in the workspace at least
/// `min_conditioning` from the singularities.
fn read_path(path: &Path, robot: &DeltaRobot, min_conditioning: f64) -> Result<Vec<Sample>> {
    let name = path.display();
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .comment(Some(b'#'))
        .from_path(path)
        .with_context(|| format!("cannot read path {name}"))?;
    let header = reader
        .headers()
        .with_context(|| format!("{name}: cannot read the header"))?
        .clone();
    if let Some(unknown) = header.iter().find(|h| !PATH_COLUMNS.contains(h)) {
        bail!(
            "{name}: unknown column `{unknown}` (expected {})",
            PATH_COLUMNS.join(",")
        );
    }
    let mut index = [0usize; 10];
    for (slot, wanted) in index.iter_mut().zip(PATH_COLUMNS) {
        *slot = header.iter().position(|h| h == wanted).ok_or_else(|| {
            anyhow!(
                "{name}: missing column `{wanted}` (the header must name {})",
                PATH_COLUMNS.join(",")
            )
        })?;
    }
    let mut samples: Vec<Sample> = Vec::new();
    for record in reader.records() {
        let record = record.map_err(|err| {
            let line = err.position().map_or(0, csv::Position::line);
            anyhow!("{name}:{line}: {err}")
        })?;
        let line = record.position().map_or(0, csv::Position::line);
        let mut v = [0.0; 10];
        for ((value, &col), column) in v.iter_mut().zip(&index).zip(PATH_COLUMNS) {
            let text = record.get(col).unwrap_or("");
            *value = text
                .parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| {
                    anyhow!(
                        "{name}:{line}: column `{column}` must be a finite number, got `{text}`"
                    )
                })?;
        }
        let t = v[0];
        if let Some(previous) = samples.last() {
            anyhow::ensure!(
                t > previous.t,
                "{name}:{line}: t = {t} s is not after the previous row's {} s (time must increase)",
                previous.t
            );
        }
        let motion = PlateMotion {
            position: [v[1], v[2], v[3]],
            velocity: [v[4], v[5], v[6]],
            acceleration: [v[7], v[8], v[9]],
        };
        let at = || format!("{name}:{line}: t = {t} s");
        let conditioning = robot
            .check_workspace(motion.position, min_conditioning)
            .with_context(at)?;
        let joints = robot.inverse_dynamics(&motion).with_context(at)?;
        samples.push(Sample {
            line,
            t,
            joints,
            conditioning,
        });
    }
    anyhow::ensure!(
        !samples.is_empty(),
        "{name}: the path has a header but no rows"
    );
    Ok(samples)
}

/// Where one motor quantity exceeds its limit along the path.
#[derive(Serialize)]
struct Violation {
    axis: usize,
    /// `motor_torque`, `motor_torque_rate` or `motor_speed`.
    quantity: &'static str,
    /// The limit, in the unit of `unit`.
    limit: f64,
    /// The largest magnitude along the path.
    peak: f64,
    unit: &'static str,
    /// Time of the first row over the limit \[s\] and its line in the CSV.
    first_t_s: f64,
    first_line: u64,
    /// Rows over the limit.
    rows: usize,
}

/// The `--json` object of `delta dynamics`.
#[derive(Serialize)]
struct DynamicsReport {
    robot: String,
    path: String,
    rows: usize,
    t_start_s: f64,
    t_end_s: f64,
    /// max |τ_i| per axis, arm side \[N·m\].
    peak_torque_nm: [f64; 3],
    /// max |τ_i / G| \[N·m\].
    peak_motor_torque_nm: [f64; 3],
    /// max |G θ̇_i| \[rpm\].
    peak_motor_speed_rpm: [f64; 3],
    /// max |Δτ_m / Δt| between consecutive rows \[N·m/s\] (0 with one row).
    peak_motor_torque_rate_nm_per_s: [f64; 3],
    motor_peak_torque_nm: f64,
    motor_torque_rate_nm_per_s: f64,
    motor_max_speed_rpm: f64,
    /// Smallest conditioning along the path.
    min_parallel_conditioning: f64,
    min_serial_conditioning: [f64; 3],
    violations: Vec<Violation>,
    out: String,
}

/// `speed` \[rad/s\] in rpm.
fn rpm(speed: f64) -> f64 {
    speed * 30.0 / std::f64::consts::PI
}

/// The violations of `limit` by `|value(k, i)|` over the samples, per axis.
fn violations(
    samples: &[Sample],
    quantity: &'static str,
    unit: &'static str,
    limit: f64,
    value: impl Fn(usize, usize) -> f64,
) -> Vec<Violation> {
    (0..3)
        .filter_map(|i| {
            let over: Vec<usize> = (0..samples.len())
                .filter(|&k| value(k, i).abs() > limit)
                .collect();
            let &first = over.first()?;
            Some(Violation {
                axis: i + 1,
                quantity,
                limit,
                peak: (0..samples.len()).fold(0.0f64, |m, k| m.max(value(k, i).abs())),
                unit,
                first_t_s: samples[first].t,
                first_line: samples[first].line,
                rows: over.len(),
            })
        })
        .collect()
}

fn dynamics(args: &DynamicsArgs) -> Result<()> {
    let (config, path) = split(&args.first, args.second.as_ref());
    let (name, robot) = robot(config.as_deref())?;
    let p = *robot.parameters();
    anyhow::ensure!(
        args.min_conditioning.is_finite()
            && (MIN_CONDITIONING..1.0).contains(&args.min_conditioning),
        "--min-conditioning must be in [{MIN_CONDITIONING}, 1), got {}",
        args.min_conditioning
    );
    let samples = read_path(&path, &robot, args.min_conditioning)?;
    let rate = |k: usize, i: usize| {
        if k == 0 {
            0.0
        } else {
            let (a, b) = (&samples[k - 1], &samples[k]);
            (b.joints.motor_torque[i] - a.joints.motor_torque[i]) / (b.t - a.t)
        }
    };
    let torque = |k: usize, i: usize| samples[k].joints.motor_torque[i];
    let speed = |k: usize, i: usize| rpm(p.gear * samples[k].joints.omega[i]);
    let peak = |f: &dyn Fn(usize, usize) -> f64| -> [f64; 3] {
        std::array::from_fn(|i| (0..samples.len()).fold(0.0f64, |m, k| m.max(f(k, i).abs())))
    };
    let max_rpm = rpm(p.motor_max_speed);
    let mut found = violations(&samples, "motor_torque", "N·m", p.motor_peak_torque, torque);
    found.extend(violations(
        &samples,
        "motor_torque_rate",
        "N·m/s",
        p.motor_torque_rate,
        rate,
    ));
    found.extend(violations(&samples, "motor_speed", "rpm", max_rpm, speed));
    let min_of = |f: &dyn Fn(&Conditioning) -> f64| {
        samples
            .iter()
            .fold(f64::INFINITY, |m, s| m.min(f(&s.conditioning)))
    };
    let report = DynamicsReport {
        robot: name,
        path: path.display().to_string(),
        rows: samples.len(),
        t_start_s: samples[0].t,
        t_end_s: samples[samples.len() - 1].t,
        peak_torque_nm: peak(&|k, i| samples[k].joints.torque[i]),
        peak_motor_torque_nm: peak(&torque),
        peak_motor_speed_rpm: peak(&speed),
        peak_motor_torque_rate_nm_per_s: peak(&rate),
        motor_peak_torque_nm: p.motor_peak_torque,
        motor_torque_rate_nm_per_s: p.motor_torque_rate,
        motor_max_speed_rpm: max_rpm,
        min_parallel_conditioning: min_of(&|c| c.parallel),
        min_serial_conditioning: std::array::from_fn(|i| min_of(&|c| c.serial[i])),
        violations: found,
        out: args.out.display().to_string(),
    };
    let out = OutDir::create(&args.out)?;
    let header = [
        "t",
        "theta1",
        "theta2",
        "theta3",
        "omega1",
        "omega2",
        "omega3",
        "alpha1",
        "alpha2",
        "alpha3",
        "torque1",
        "torque2",
        "torque3",
        "motor_torque1",
        "motor_torque2",
        "motor_torque3",
    ];
    let rows = samples.iter().map(|s| {
        let j = &s.joints;
        let mut row = vec![s.t];
        for part in [j.theta, j.omega, j.alpha, j.torque, j.motor_torque] {
            row.extend(part);
        }
        row
    });
    out.write_csv("dynamics.csv", &header, rows)?;
    out.commit()?;
    for v in &report.violations {
        eprintln!(
            "warning: axis {}: {} exceeds the limit {} {}: up to {:.4} {}, first at t = {} s ({}:{}), {} of {} rows",
            v.axis,
            v.quantity.replace('_', " "),
            Readable(v.limit),
            v.unit,
            v.peak,
            v.unit,
            v.first_t_s,
            report.path,
            v.first_line,
            v.rows,
            report.rows
        );
    }
    if args.json {
        return print(&format!("{}\n", serde_json::to_string(&report)?));
    }
    print(&report.table())
}

impl DynamicsReport {
    fn table(&self) -> String {
        let mut s = String::new();
        let _ = writeln!(
            s,
            "delta dynamics ({}): {} rows, t = {} .. {} s from {}",
            self.robot, self.rows, self.t_start_s, self.t_end_s, self.path
        );
        let _ = writeln!(
            s,
            "  axis  peak torque [N·m]  peak motor torque [N·m]  peak motor speed [rpm]  peak motor torque rate [N·m/s]"
        );
        for i in 0..3 {
            let _ = writeln!(
                s,
                "  {}     {:<18.4} {:<24.4} {:<23.1} {:.1}",
                i + 1,
                self.peak_torque_nm[i],
                self.peak_motor_torque_nm[i],
                self.peak_motor_speed_rpm[i],
                self.peak_motor_torque_rate_nm_per_s[i]
            );
        }
        let _ = writeln!(
            s,
            "  motor limits: {} N·m, {} N·m/s, {} rpm — {}",
            self.motor_peak_torque_nm,
            self.motor_torque_rate_nm_per_s,
            Readable(self.motor_max_speed_rpm),
            if self.violations.is_empty() {
                "all kept".to_owned()
            } else {
                format!("{} exceeded (see the warnings)", self.violations.len())
            }
        );
        let _ = writeln!(
            s,
            "  conditioning along the path: parallel >= {:.4}, serial >= {:.4} / {:.4} / {:.4}",
            self.min_parallel_conditioning,
            self.min_serial_conditioning[0],
            self.min_serial_conditioning[1],
            self.min_serial_conditioning[2]
        );
        let _ = writeln!(s, "  wrote dynamics.csv to {}", self.out);
        s
    }
}
