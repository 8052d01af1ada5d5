//! `ferrocam optimize`: energy-optimal Chebyshev profiles for the configured mechanism
//! (§2.3 of Vanbecelaere et al. (2022): minimum RMS motor torque, eq. 9–11 forward, eq. 38 backward), compared with
//! cheb5 and the classic laws; cam tables and plots into `--out`.

use std::fmt::Write as _;
use std::time::Instant;

use anyhow::{Context, Result};
use ferrocam::optimize::{OptimizeOptions, Optimized, optimize};
use ferrocam::profile::{Chebyshev, ClassicLaw, ClassicShape, Direction, MotionLaw, Movement};
use ferrocam::torque::{LoadTorque, TorqueFigures, TorqueProblem};
use ferrocam_cli::args::CommonArgs;
use ferrocam_cli::config::optimize::Directions;
use ferrocam_cli::config::{Config, Machine};
use ferrocam_cli::output::{OutDir, print, table_number};
use ferrocam_cli::plot::{Figure, Panel};
use ferrocam_cli::warnings::Warnings;
use serde::Serialize;

/// Arguments of `ferrocam optimize`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    common: CommonArgs,
    /// Chebyshev degree n ≥ 5 (overrides `[optimize] degree`).
    #[arg(long)]
    degree: Option<usize>,
    /// Which movements to optimize (overrides `[optimize] direction`).
    #[arg(long, value_enum)]
    direction: Option<Directions>,
}

/// The classic laws compared against, with their table names.
const BASELINES: [(ClassicShape, &str); 4] = [
    (ClassicShape::Trapezoidal, "1/3-profile"),
    (ClassicShape::Cycloidal, "cycloidal"),
    (ClassicShape::Polynomial345, "3-4-5 polynomial"),
    (ClassicShape::ModifiedSine, "modified sine"),
];

/// What to optimize: the mechanism and the settings, validated.
pub struct Job {
    machine: Machine,
    degree: usize,
    directions: Directions,
    load_torque: LoadTorque,
}

impl Job {
    /// The job a config describes, with `degree` and `directions` overriding its
    /// `[optimize]` section when given.
    ///
    /// # Errors
    /// An invalid config, or a degree the profiles do not support (naming where it came
    /// from).
    pub fn new(
        config: &Config,
        degree: Option<usize>,
        directions: Option<Directions>,
    ) -> Result<Self> {
        let section = &config.optimize;
        let (degree, source) = match degree {
            Some(d) => (d, "--degree".to_owned()),
            None => (
                section.degree,
                format!("{}: [optimize] degree", config.name()),
            ),
        };
        Chebyshev::with_degree(Direction::Forward, degree).context(source)?;
        Ok(Self {
            machine: config.machine()?,
            degree,
            directions: directions.unwrap_or(section.direction),
            load_torque: section.load_torque(),
        })
    }
}

/// One optimized movement with its baselines.
pub struct MovementResult {
    direction: Direction,
    problem: TorqueProblem,
    optimized: Optimized,
    solve_time_s: f64,
    /// (name, figures) of the classic laws, in [`BASELINES`] order.
    baselines: Vec<(&'static str, TorqueFigures)>,
}

impl MovementResult {
    fn movement<L: MotionLaw>(&self, law: L, job: &Job) -> Result<Movement<L>> {
        Ok(Movement::new(
            law,
            job.machine.cycle.stroke,
            self.problem.duration(),
        )?)
    }

    fn trapezoidal(&self) -> &TorqueFigures {
        &self.baselines[0].1
    }
}

/// Optimizes the selected movements of `job`.
///
/// # Errors
/// If the torque problem cannot be set up (a load the quadrature cannot integrate) or a
/// figure does not converge.
pub fn solve(job: &Job) -> Result<Vec<MovementResult>> {
    let machine = &job.machine;
    job.directions
        .selected()
        .iter()
        .map(|&direction| {
            let problem = TorqueProblem::for_cycle(
                &machine.load,
                machine.axis.rotor_inertia,
                &machine.cycle,
                direction,
                job.load_torque,
            )
            .with_context(|| format!("setting up the {} torque problem", name(direction)))?;
            let start = Instant::now();
            let optimized = optimize(&problem, direction, job.degree, &OptimizeOptions::default())
                .with_context(|| format!("optimizing the {} movement", name(direction)))?;
            let solve_time_s = start.elapsed().as_secs_f64();
            let figures = [
                optimized.rms_before,
                optimized.rms_after,
                optimized.peak_before,
                optimized.peak_after,
            ];
            anyhow::ensure!(
                figures.iter().all(|v| v.is_finite()),
                "the {} torque is not a finite number (T_RMS {} → {} N·m, T_max {} → {} N·m): the cycle times, stroke and load give torques beyond what f64 carries",
                name(direction),
                figures[0],
                figures[1],
                figures[2],
                figures[3]
            );
            let baselines = BASELINES
                .iter()
                .map(|&(shape, label)| {
                    Ok((label, problem.figures(&ClassicLaw::new(shape, direction))?))
                })
                .collect::<Result<_>>()?;
            Ok(MovementResult {
                direction,
                problem,
                optimized,
                solve_time_s,
                baselines,
            })
        })
        .collect()
}

fn name(direction: Direction) -> &'static str {
    match direction {
        Direction::Forward => "forward",
        Direction::Backward => "backward",
    }
}

/// Relative change after/before − 1 as a signed percentage to 0.1 % (no "−0.0 %").
fn percent(after: f64, before: f64) -> String {
    let tenths = (1000.0 * (after / before - 1.0)).round();
    format!("{:+.1} %", if tenths == 0.0 { 0.0 } else { tenths / 10.0 })
}

/// The human-readable table of all movements, with warnings for a reversing optimum, a
/// search that did not converge and torques beyond the drive's peak.
#[must_use]
pub fn table(job: &Job, results: &[MovementResult]) -> String {
    let mut s = String::new();
    let cycle = &job.machine.cycle;
    for r in results {
        let o = &r.optimized;
        let (arrow, duration) = match r.direction {
            Direction::Forward => ("A → B", cycle.t_ab),
            Direction::Backward => ("B → A", cycle.t_ba),
        };
        let free: Vec<String> = o
            .profile
            .free_coefficients()
            .iter()
            .enumerate()
            .map(|(i, p)| format!("p{} = {p:+.8}", i + 6))
            .collect();
        let _ = writeln!(
            s,
            "{} {arrow}: {:.2}° in {:.2} ms, cheb{} optimum {} ({} iterations, {:.2} ms)",
            capitalized(name(r.direction)),
            cycle.stroke.to_degrees(),
            duration * 1e3,
            job.degree,
            if free.is_empty() {
                "—".to_owned()
            } else {
                free.join(", ")
            },
            o.iterations,
            r.solve_time_s * 1e3
        );
        let _ = writeln!(
            s,
            "  {:<18} {:>12} {:>12} {:>13} {:>11} {:>13} {:>11}",
            "law",
            "T_RMS [N·m]",
            "T_max [N·m]",
            "RMS vs cheb5",
            "RMS vs 1/3",
            "max vs cheb5",
            "max vs 1/3"
        );
        let cheb5 = TorqueFigures {
            rms: o.rms_before,
            peak: o.peak_before,
            peak_time: f64::NAN,
        };
        let optimum = format!("cheb{} optimized", job.degree);
        let rows = r
            .baselines
            .iter()
            .map(|(label, f)| (*label, f.rms, f.peak))
            .chain([
                ("cheb5", cheb5.rms, cheb5.peak),
                (optimum.as_str(), o.rms_after, o.peak_after),
            ]);
        let third = r.trapezoidal();
        for (label, rms, peak) in rows {
            let _ = writeln!(
                s,
                "  {label:<18} {} {} {:>13} {:>11} {:>13} {:>11}",
                table_number(rms, 3, 12),
                table_number(peak, 3, 12),
                percent(rms, cheb5.rms),
                percent(rms, third.rms),
                percent(peak, cheb5.peak),
                percent(peak, third.peak)
            );
        }
        for warning in movement_warnings(job, r) {
            let _ = writeln!(s, "  WARNING: {warning}");
        }
        s.push('\n');
    }
    s
}

/// The warnings of one movement: a reversing optimum, a search that did not converge, a
/// peak beyond the drive's.
fn movement_warnings(job: &Job, r: &MovementResult) -> Vec<String> {
    let o = &r.optimized;
    let cycle = &job.machine.cycle;
    let duration = r.problem.duration();
    let dir = name(r.direction);
    let mut warnings = Vec::new();
    if let Some(rev) = o.reversal {
        let t = 0.5 * duration * (rev.x + 1.0);
        warnings.push(format!(
            "the {dir} optimum is not monotonic: the axis reverses at t = {:.3} ms \
             (θ̇ = {:.4} rad/s against the movement); use a lower degree or check the load",
            t * 1e3,
            rev.velocity * cycle.stroke / duration
        ));
    }
    if !o.converged {
        warnings.push(format!(
            "the {dir} search stopped before converging; the optimum is approximate"
        ));
    }
    let limit = job.machine.axis.peak_torque;
    let optimum = format!("cheb{} optimized", job.degree);
    let over: Vec<String> = [("cheb5", o.peak_before), (optimum.as_str(), o.peak_after)]
        .iter()
        .filter(|(_, peak)| *peak > limit)
        .map(|(label, peak)| format!("{label} ({peak:.1} N·m)"))
        .collect();
    if !over.is_empty() {
        warnings.push(format!(
            "{dir}: T_max of {} exceeds [axis] peak_torque = {limit} N·m; the drive would saturate",
            over.join(" and ")
        ));
    }
    warnings
}

/// Every warning of the run, movement by movement.
#[must_use]
pub fn warnings(job: &Job, results: &[MovementResult]) -> Warnings {
    let mut all = Warnings::default();
    for r in results {
        all.extend(movement_warnings(job, r));
    }
    all
}

fn capitalized(word: &str) -> String {
    let mut chars = word.chars();
    chars
        .next()
        .map(|c| c.to_uppercase().chain(chars).collect())
        .unwrap_or_default()
}

/// The `--json` record of one movement (torques in N·m).
#[derive(Serialize)]
struct MovementJson<'a> {
    degree: usize,
    free_coefficients: &'a [f64],
    coefficients: &'a [f64],
    rms_before: f64,
    rms_after: f64,
    peak_before: f64,
    peak_after: f64,
    iterations: usize,
    solve_time_s: f64,
}

/// `{"forward": {...}, "backward": {...}, "warnings": [...]}` with the movements that were
/// optimized.
#[must_use]
pub fn json(results: &[MovementResult], warnings: &Warnings) -> serde_json::Value {
    let map = results
        .iter()
        .map(|r| {
            let o = &r.optimized;
            let record = MovementJson {
                degree: o.profile.degree(),
                free_coefficients: o.profile.free_coefficients(),
                coefficients: o.profile.coefficients(),
                rms_before: o.rms_before,
                rms_after: o.rms_after,
                peak_before: o.peak_before,
                peak_after: o.peak_after,
                iterations: o.iterations,
                solve_time_s: r.solve_time_s,
            };
            (
                name(r.direction).to_owned(),
                serde_json::to_value(record).unwrap_or_default(),
            )
        })
        .chain([(
            "warnings".to_owned(),
            serde_json::to_value(warnings).unwrap_or_default(),
        )])
        .collect();
    serde_json::Value::Object(map)
}

/// Samples θ, θ̇, θ̈ and T of `law` at the axis sample time over the movement, the end
/// included: rows `[t, θ, θ̇, θ̈, T]` (s, rad, rad/s, rad/s², N·m).
fn cam_rows<L: MotionLaw + Copy>(job: &Job, r: &MovementResult, law: L) -> Result<Vec<[f64; 5]>> {
    let movement = r.movement(law, job)?;
    let (duration, step) = (movement.duration(), job.machine.axis.sample_time);
    let steps = (duration / step).floor();
    // Guard the count against absurd sample times (validated > 0, but tiny).
    anyhow::ensure!(
        steps < 1e7,
        "[axis] sample_time = {step} s gives more than 10⁷ cam-table rows over {duration} s"
    );
    let mut times: Vec<f64> = (0..=steps as usize).map(|k| k as f64 * step).collect();
    if duration - times[times.len() - 1] > 1e-9 * step {
        times.push(duration);
    }
    Ok(times
        .into_iter()
        .map(|t| {
            let k = movement.at(t);
            let torque = r.problem.torque_at(&law, movement.scaled_time(t));
            [t, k.position, k.velocity, k.acceleration, torque]
        })
        .collect())
}

/// Stages `cam_<direction>.csv` (the optimized movement at the sample time) and
/// `optimize_<direction>.svg/.png` (cheb5 against the optimum) for every movement.
///
/// # Errors
/// If a file cannot be written.
pub fn write_outputs(job: &Job, results: &[MovementResult], out: &OutDir) -> Result<()> {
    for r in results {
        let dir = name(r.direction);
        let optimum = cam_rows(job, r, r.optimized.profile)?;
        let cheb5 = cam_rows(job, r, Chebyshev::cheb5(r.direction))?;
        out.write_csv(
            &format!("cam_{dir}.csv"),
            &[
                "t_s",
                "theta_rad",
                "omega_rad_s",
                "alpha_rad_s2",
                "torque_nm",
            ],
            &optimum,
        )?;
        let label = format!("cheb{} optimized", job.degree);
        let series = |rows: &[[f64; 5]], col: usize, scale: f64| -> Vec<(f64, f64)> {
            rows.iter()
                .map(|row| (row[0] * 1e3, row[col] * scale))
                .collect()
        };
        let panel = |title: &str, col: usize, scale: f64| {
            Panel::new(title)
                .line("cheb5", series(&cheb5, col, scale))
                .line(label.as_str(), series(&optimum, col, scale))
        };
        Figure::new(
            format!(
                "{} movement: cheb5 (T_RMS {:.2} N·m) vs {label} (T_RMS {:.2} N·m)",
                capitalized(dir),
                r.optimized.rms_before,
                r.optimized.rms_after
            ),
            "time t [ms]",
        )
        .panel(panel("position θ [°]", 1, 180.0 / std::f64::consts::PI))
        .panel(panel("speed dθ/dt [rad/s]", 2, 1.0))
        .panel(panel("acceleration d²θ/dt² [rad/s²]", 3, 1.0))
        .panel(panel("motor torque T [N·m]", 4, 1.0))
        .save(out, &format!("optimize_{dir}"))?;
    }
    Ok(())
}

/// Optimizes, then prints the table or the JSON and writes the outputs.
pub fn run(args: &Args) -> Result<()> {
    let config = Config::from_optional_file(args.common.config.as_deref())?;
    config.note_unused("optimize", &["cycle", "axis", "load", "optimize"], &[]);
    let job = Job::new(&config, args.degree, args.direction)?;
    let results = solve(&job)?;
    let out = OutDir::create(&args.common.out)?;
    write_outputs(&job, &results, &out)?;
    out.commit()?;
    let warnings = warnings(&job, &results);
    warnings.emit();
    if args.common.json {
        print(&format!("{}\n", json(&results, &warnings)))
    } else {
        print(&format!(
            "{}Cam tables and plots written to {}\n",
            table(&job, &results),
            args.common.out.display()
        ))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use ferrocam::profile::Reversal;

    #[test]
    fn a_reversing_optimum_is_reported() {
        let job = Job::new(&Config::reference(), None, Some(Directions::Forward)).unwrap();
        let mut results = solve(&job).unwrap();
        assert!(!table(&job, &results).contains("WARNING"));
        // No mechanism at hand makes the optimum reverse; the report must still say so
        // when the library detects it.
        results[0].optimized.reversal = Some(Reversal {
            x: 0.0,
            velocity: -0.01,
        });
        let text = table(&job, &results);
        assert!(
            text.contains("WARNING: the forward optimum is not monotonic"),
            "{text}"
        );
        // x = 0 is mid-movement: t = 36.875 ms.
        assert!(text.contains("t = 36.875 ms"), "{text}");
    }
}
