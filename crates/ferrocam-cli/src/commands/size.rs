//! `ferrocam size`: the motor and gear for the configured cycle — cycle figures of the
//! energy-optimal profile within the motor's limits, the cycle-time / RMS trade-off, the
//! RMS-optimal gear ratio and a motor catalogue ranked; table or JSON, CSV, plots and an
//! HTML report into `--out`.

use std::fmt::Write as _;
use std::path::PathBuf;

use anyhow::{Context, Result, bail};
use ferrocam::optimize::OptimizeOptions;
use ferrocam::profile::{Chebyshev, ClassicLaw, ClassicShape, Direction};
use ferrocam::sizing::{
    CycleFigures, CycleProblem, GearChoice, Law, MotorRating, OperatingPoint, Tradeoff,
    classic_cycle, cycle_figures, operating_points, optimal_gear_ratio, optimized_cycle,
    rate_motors, smallest_passing, tradeoff,
};
use ferrocam_cli::args::CommonArgs;
use ferrocam_cli::config::Config;
use ferrocam_cli::config::drive::read_catalogue;
use ferrocam_cli::output::{OutDir, print};
use ferrocam_cli::plot::{Figure, Panel};
use ferrocam_cli::report::Report;
use serde_json::json;

/// Arguments of `ferrocam size`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    common: CommonArgs,
    /// Motor catalogue (TOML, `[[motor]]` entries with `name` and the `[motor]` keys) to
    /// rank against the cycle.
    #[arg(long, value_name = "FILE")]
    catalog: Option<PathBuf>,
    /// Gear ratios searched for the RMS-optimal one, `A..B` (default: a quarter to four
    /// times the configured ratio).
    #[arg(long, value_name = "A..B")]
    gear: Option<String>,
}

/// Chebyshev degrees of the trade-off besides the configured one.
const TRADEOFF_DEGREES: [usize; 3] = [5, 7, 11];
/// Movement-time steps of the trade-off from 1× to 3× the time-optimal minimum.
const TRADEOFF_STEPS: usize = 11;

/// Everything `size` computes.
pub struct Sized {
    degree: usize,
    motor: ferrocam::sizing::Motor,
    gear: ferrocam::sizing::Gear,
    optimized: CycleFigures,
    optimized_within_limits: bool,
    cheb5: CycleFigures,
    modified_sine: CycleFigures,
    tradeoff: Tradeoff,
    gear_choice: GearChoice,
    ratings: Vec<MotorRating>,
    /// (profile, operating points) of the optimum, cheb5 and the modified sine.
    operating: Vec<(String, Vec<OperatingPoint>)>,
}

/// Operating points per movement in the plot.
const OPERATING_POINTS: usize = 200;

/// Parses `A..B` into (A, B) with 0 < A < B.
fn gear_range(text: &str) -> Result<(f64, f64)> {
    let Some((a, b)) = text.split_once("..") else {
        bail!("--gear must read A..B (e.g. 1..20), got {text:?}");
    };
    let parse = |s: &str| {
        s.trim()
            .parse::<f64>()
            .with_context(|| format!("--gear {text:?}: {s:?} is not a number"))
    };
    let (a, b) = (parse(a)?, parse(b)?);
    if !(a.is_finite() && b.is_finite() && a > 0.0 && b > a) {
        bail!("--gear must have 0 < A < B, got {a}..{b}");
    }
    Ok((a, b))
}

/// Runs the whole sizing computation for `config`.
///
/// # Errors
/// An invalid config, catalogue or `--gear`, or a computation that failed.
pub fn compute(config: &Config, catalog: Option<&PathBuf>, gear: Option<&str>) -> Result<Sized> {
    let job = config.sizing()?;
    let range = match gear {
        Some(text) => gear_range(text)?,
        None => (0.25 * job.gear.ratio, 4.0 * job.gear.ratio),
    };
    let catalogue = catalog.map(|p| read_catalogue(p)).transpose()?;
    let options = OptimizeOptions::default();
    let problem = CycleProblem::new(&job.load, &job.cycle, &job.motor, job.gear, job.load_torque)
        .context("setting up the cycle's torque problem")?;
    let (laws, optimized, optimized_within_limits) =
        optimized_cycle(&problem, &job.motor, job.degree, &options)
            .context("optimizing the cycle within the motor's limits")?;
    let cheb5 = cycle_figures(
        &problem,
        &Chebyshev::cheb5(Direction::Forward),
        &Chebyshev::cheb5(Direction::Backward),
        &job.motor,
    )?;
    let modified_sine = classic_cycle(&problem, &job.motor, ClassicShape::ModifiedSine)?;
    let sine = |d| ClassicLaw::new(ClassicShape::ModifiedSine, d);
    let operating = vec![
        (
            format!("cheb{} optimum", job.degree),
            operating_points(&problem, &laws[0], &laws[1], OPERATING_POINTS)?,
        ),
        (
            "cheb5".to_owned(),
            operating_points(
                &problem,
                &Chebyshev::cheb5(Direction::Forward),
                &Chebyshev::cheb5(Direction::Backward),
                OPERATING_POINTS,
            )?,
        ),
        (
            "modified sine".to_owned(),
            operating_points(
                &problem,
                &sine(Direction::Forward),
                &sine(Direction::Backward),
                OPERATING_POINTS,
            )?,
        ),
    ];
    let mut degrees = TRADEOFF_DEGREES.to_vec();
    if !degrees.contains(&job.degree) {
        degrees.push(job.degree);
    }
    let tradeoff = tradeoff(
        &job.load,
        &problem,
        &job.motor,
        job.load_torque,
        &degrees,
        TRADEOFF_STEPS,
        &options,
    )
    .context("computing the cycle-time / RMS trade-off")?;
    let gear_choice = optimal_gear_ratio(&problem, &job.motor, range, job.degree, &options)
        .context("searching the RMS-optimal gear ratio")?;
    let ratings = match catalogue {
        Some(list) => rate_motors(&problem, &list, job.gear, job.degree, &options)
            .context("rating the catalogue motors")?,
        None => Vec::new(),
    };
    Ok(Sized {
        degree: job.degree,
        motor: job.motor,
        gear: job.gear,
        optimized,
        optimized_within_limits,
        cheb5,
        modified_sine,
        tradeoff,
        gear_choice,
        ratings,
        operating,
    })
}

/// Runs `ferrocam size`.
///
/// # Errors
/// As [`compute`], and output files that cannot be written.
pub fn run(args: &Args) -> Result<()> {
    let config = Config::from_optional_file(args.common.config.as_deref())?;
    let sized = compute(&config, args.catalog.as_ref(), args.gear.as_deref())?;
    let out = OutDir::create(&args.common.out)?;
    write_files(&sized, &out)?;
    let written = out.commit()?;
    if args.common.json {
        print(&format!(
            "{}\n",
            serde_json::to_string_pretty(&to_json(&sized))?
        ))
    } else {
        let mut text = table(&sized);
        for path in written {
            let _ = writeln!(text, "wrote {}", path.display());
        }
        print(&text)
    }
}

fn rpm(rad_s: f64) -> f64 {
    rad_s * 30.0 / std::f64::consts::PI
}

fn law_name(law: Law) -> String {
    match law {
        Law::Chebyshev(5) => "cheb5".to_owned(),
        Law::Chebyshev(n) => format!("cheb{n}"),
        Law::Classic(ClassicShape::Trapezoidal) => "1/3-profile".to_owned(),
        Law::Classic(ClassicShape::Cycloidal) => "cycloidal".to_owned(),
        Law::Classic(ClassicShape::Polynomial345) => "3-4-5 polynomial".to_owned(),
        Law::Classic(ClassicShape::ModifiedSine) => "modified sine".to_owned(),
    }
}

fn cycle_json(f: &CycleFigures) -> serde_json::Value {
    json!({
        "rms_torque_nm": f.rms_torque,
        "peak_torque_nm": f.peak_torque,
        "peak_speed_rpm": rpm(f.peak_speed),
        "thermal_utilisation": f.thermal_utilisation,
        "peak_utilisation": f.peak_utilisation,
        "curve_utilisation": f.curve_utilisation,
        "speed_utilisation": f.speed_utilisation,
        "holding_torque_nm": {"a": f.holding[0], "b": f.holding[1]},
        "forward": {"rms_nm": f.forward.rms, "peak_nm": f.forward.peak,
                    "peak_time_s": f.forward.peak_time,
                    "peak_speed_rpm": rpm(f.forward.utilisation.peak_speed)},
        "backward": {"rms_nm": f.backward.rms, "peak_nm": f.backward.peak,
                     "peak_time_s": f.backward.peak_time,
                     "peak_speed_rpm": rpm(f.backward.utilisation.peak_speed)},
        "passes": f.verdict.passes(),
        "verdict": f.verdict.to_string(),
    })
}

/// The `--json` object.
#[must_use]
pub fn to_json(s: &Sized) -> serde_json::Value {
    let mut cycle = cycle_json(&s.optimized);
    cycle["degree"] = json!(s.degree);
    cycle["within_limits"] = json!(s.optimized_within_limits);
    let smallest = |pick: fn(&MotorRating) -> &CycleFigures| {
        smallest_passing(&s.ratings, pick).map(|r| r.name.clone())
    };
    json!({
        "motor": {
            "rotor_inertia_kgm2": s.motor.rotor_inertia,
            "peak_torque_nm": s.motor.peak_torque,
            "rated_torque_nm": s.motor.rated_torque,
            "max_speed_rpm": rpm(s.motor.max_speed),
        },
        "cycle": cycle,
        "cheb5": cycle_json(&s.cheb5),
        "modified_sine": cycle_json(&s.modified_sine),
        "gear": {
            "configured_ratio": s.gear.ratio,
            "efficiency": s.gear.efficiency,
            "configured_rms_torque_nm": s.gear_choice.configured_rms,
            "optimal_ratio": s.gear_choice.ratio,
            "rms_torque_nm": s.gear_choice.rms,
            "within_limits": s.gear_choice.within_limits,
            "cycle": cycle_json(&s.gear_choice.figures),
        },
        "time_optimal_s": {"forward": s.tradeoff.time_optimal[0],
                           "backward": s.tradeoff.time_optimal[1]},
        "shortest": s.tradeoff.shortest.iter().map(|c| json!({
            "degree": c.degree,
            "forward_s": c.durations[0],
            "backward_s": c.durations[1],
            "forward_over_time_optimal": c.durations[0] / s.tradeoff.time_optimal[0],
            "backward_over_time_optimal": c.durations[1] / s.tradeoff.time_optimal[1],
        })).collect::<Vec<_>>(),
        "pareto": s.tradeoff.points.iter().map(|p| json!({
            "law": law_name(p.law),
            "degree": match p.law { Law::Chebyshev(n) => json!(n), Law::Classic(_) => json!(null) },
            "factor": p.factor,
            "movement_time_s": p.t_ab,
            "backward_time_s": p.t_ba,
            "cycle_time_s": p.cycle_time,
            "rms_nm": p.rms,
            "peak_nm": p.peak,
            "feasible": p.feasible,
        })).collect::<Vec<_>>(),
        "motors": s.ratings.iter().map(|r| json!({
            "name": r.name,
            "rated_torque_nm": r.motor.rated_torque,
            "peak_torque_nm": r.motor.peak_torque,
            "passes": r.optimized.verdict.passes(),
            "thermal_utilisation": r.optimized.thermal_utilisation,
            "verdict": r.optimized.verdict.to_string(),
            "cheb5": {"passes": r.cheb5.verdict.passes(),
                      "thermal_utilisation": r.cheb5.thermal_utilisation},
            "modified_sine": {"passes": r.modified_sine.verdict.passes(),
                              "thermal_utilisation": r.modified_sine.thermal_utilisation},
        })).collect::<Vec<_>>(),
        "smallest_motor": {
            "optimized": smallest(|r| &r.optimized),
            "cheb5": smallest(|r| &r.cheb5),
            "modified_sine": smallest(|r| &r.modified_sine),
        },
    })
}

fn figures_row(name: &str, f: &CycleFigures) -> Vec<String> {
    vec![
        name.to_owned(),
        format!("{:.3}", f.rms_torque),
        format!("{:.3}", f.peak_torque),
        format!("{:.0}", rpm(f.peak_speed)),
        format!("{:.3}", f.thermal_utilisation),
        format!("{:.3}", f.curve_utilisation),
        f.verdict.to_string(),
    ]
}

const FIGURES_HEADER: [&str; 7] = [
    "profile",
    "T_RMS cycle [N·m]",
    "T_max [N·m]",
    "n_max [rpm]",
    "RMS/rated",
    "T/T_peak(n)",
    "verdict",
];

fn rows(s: &Sized) -> Vec<Vec<String>> {
    vec![
        figures_row(&format!("cheb{} optimum", s.degree), &s.optimized),
        figures_row("cheb5", &s.cheb5),
        figures_row("modified sine", &s.modified_sine),
    ]
}

fn motor_rows(s: &Sized) -> Vec<Vec<String>> {
    s.ratings
        .iter()
        .map(|r| {
            let pass = |f: &CycleFigures| {
                format!(
                    "{} {:.2}",
                    if f.verdict.passes() { "pass" } else { "fail" },
                    f.thermal_utilisation
                )
            };
            vec![
                r.name.clone(),
                format!("{:.2}", r.motor.rated_torque),
                format!("{:.1}", r.motor.peak_torque),
                pass(&r.optimized),
                pass(&r.cheb5),
                pass(&r.modified_sine),
            ]
        })
        .collect()
}

const MOTOR_HEADER: [&str; 6] = [
    "motor",
    "rated [N·m]",
    "peak [N·m]",
    "optimized (RMS/rated)",
    "cheb5",
    "modified sine",
];

/// The human-readable summary.
#[must_use]
pub fn table(s: &Sized) -> String {
    let mut t = String::new();
    let _ = writeln!(t, "{}", table_intro(s));
    let line = |t: &mut String, cells: &[String]| {
        let _ = writeln!(
            t,
            "  {:<16} {:>17} {:>12} {:>12} {:>10} {:>12}  {}",
            cells[0], cells[1], cells[2], cells[3], cells[4], cells[5], cells[6]
        );
    };
    let header: Vec<String> = FIGURES_HEADER.iter().map(|h| (*h).to_owned()).collect();
    line(&mut t, &header);
    for row in rows(s) {
        line(&mut t, &row);
    }
    if !s.optimized_within_limits {
        let _ = writeln!(
            t,
            "  note: no cheb{} profile meets the limits at these movement times; the row \
             shows the unconstrained optimum",
            s.degree
        );
    }
    let g = &s.gear_choice;
    let _ = writeln!(
        t,
        "RMS-optimal gear ratio {:.4}: cycle RMS of the unconstrained optimum {:.3} N·m (at the configured {}: {:.3} N·m, {:+.1} %){}",
        g.ratio,
        g.rms,
        s.gear.ratio,
        g.configured_rms,
        100.0 * (g.rms / g.configured_rms - 1.0),
        if g.within_limits {
            ""
        } else {
            "; outside the motor's limits there"
        }
    );
    let to = &s.tradeoff.time_optimal;
    let _ = writeln!(
        t,
        "Time-optimal movements: A→B {:.3} ms, B→A {:.3} ms; shortest Chebyshev movements:",
        to[0] * 1e3,
        to[1] * 1e3
    );
    for c in &s.tradeoff.shortest {
        let _ = writeln!(
            t,
            "  cheb{:<3} A→B {:.3} ms ({:+.1} %), B→A {:.3} ms ({:+.1} %)",
            c.degree,
            c.durations[0] * 1e3,
            100.0 * (c.durations[0] / to[0] - 1.0),
            c.durations[1] * 1e3,
            100.0 * (c.durations[1] / to[1] - 1.0)
        );
    }
    if !s.ratings.is_empty() {
        let _ = writeln!(t, "Catalogue (smallest rated torque first):");
        for row in motor_rows(s) {
            let _ = writeln!(
                t,
                "  {:<14} {:>8} {:>8}  {:<22} {:<10} {}",
                row[0], row[1], row[2], row[3], row[4], row[5]
            );
        }
        let name = |pick: fn(&MotorRating) -> &CycleFigures| {
            smallest_passing(&s.ratings, pick).map_or("none".to_owned(), |r| r.name.clone())
        };
        let _ = writeln!(
            t,
            "Smallest passing motor: optimized {}, cheb5 {}, modified sine {}",
            name(|r| &r.optimized),
            name(|r| &r.cheb5),
            name(|r| &r.modified_sine)
        );
    }
    t
}

fn pareto_figure(s: &Sized) -> Figure {
    let mut panel = Panel::new("cycle T_RMS [N·m]");
    let mut laws: Vec<Law> = Vec::new();
    for p in &s.tradeoff.points {
        if !laws.contains(&p.law) {
            laws.push(p.law);
        }
    }
    for law in laws {
        let mut points: Vec<(f64, f64)> = s
            .tradeoff
            .points
            .iter()
            .filter(|p| p.law == law && p.feasible)
            .map(|p| (p.cycle_time, p.rms))
            .collect();
        points.sort_by(|a, b| a.0.total_cmp(&b.0));
        if !points.is_empty() {
            panel = panel.line(law_name(law), points);
        }
    }
    Figure::new(
        "Cycle time against RMS torque (profiles within the motor's limits)",
        "cycle time [s]",
    )
    .panel(panel)
}

fn operating_figure(s: &Sized) -> Figure {
    let m = &s.motor;
    let top = rpm(m.max_speed);
    let mut curve: Vec<(f64, f64)> = if m.curve.points().is_empty() {
        vec![(0.0, m.peak_torque), (top, m.peak_torque)]
    } else {
        m.curve.points().iter().map(|p| (rpm(p.0), p.1)).collect()
    };
    curve.push((top, m.peak_torque_at(m.max_speed)));
    curve.push((top, 0.0));
    let mut panel = Panel::new("|torque| [N·m]")
        .line("peak torque curve", curve)
        .line(
            "rated torque",
            [(0.0, m.rated_torque), (top, m.rated_torque)],
        );
    for (name, points) in &s.operating {
        panel = panel.points(
            name.clone(),
            points.iter().map(|p| (rpm(p.speed.abs()), p.torque.abs())),
        );
    }
    let rms = [(0.0, s.optimized.rms_torque), (top, s.optimized.rms_torque)];
    Figure::new(
        "Operating points (both movements) against the torque-speed curve",
        "|speed| [rpm]",
    )
    .panel(panel.line(format!("cycle RMS, cheb{} optimum", s.degree), rms))
}

fn write_files(s: &Sized, out: &OutDir) -> Result<()> {
    let pareto: Vec<[f64; 7]> = s
        .tradeoff
        .points
        .iter()
        .map(|p| {
            let degree = match p.law {
                Law::Chebyshev(n) => n as f64,
                Law::Classic(_) => 0.0,
            };
            [
                degree,
                p.t_ab,
                p.t_ba,
                p.cycle_time,
                p.rms,
                p.peak,
                f64::from(u8::from(p.feasible)),
            ]
        })
        .collect();
    out.write_csv(
        "pareto.csv",
        &[
            "degree_or_0_classic",
            "t_ab_s",
            "t_ba_s",
            "cycle_time_s",
            "rms_nm",
            "peak_nm",
            "feasible",
        ],
        pareto,
    )?;
    let pareto_fig = pareto_figure(s);
    pareto_fig.save(out, "pareto")?;
    let operating = operating_figure(s);
    operating.save(out, "operating_points")?;
    let mut report = Report::new("ferrocam size: motor and gear for the cycle");
    report.paragraph(&table_intro(s));
    report.heading("Cycle figures");
    let header: Vec<&str> = FIGURES_HEADER.to_vec();
    report.table(&header, &rows(s));
    report.figure(&operating)?;
    report.heading("Cycle time against RMS torque");
    report.figure(&pareto_fig)?;
    report.heading("Gear ratio");
    report.paragraph(&format!(
        "The RMS-optimal gear ratio is {:.4}, with a cycle RMS of {:.3} N·m against {:.3} N·m at the configured ratio {}.",
        s.gear_choice.ratio, s.gear_choice.rms, s.gear_choice.configured_rms, s.gear.ratio
    ));
    if !s.ratings.is_empty() {
        report.heading("Motor catalogue");
        report.table(&MOTOR_HEADER, &motor_rows(s));
    }
    report.note(
        "Cycle RMS includes the dwells with their holding torque. The time-optimal minimum \
         uses the constant peak torque and the speed limit.",
    );
    report.save(out, "report.html")
}

fn table_intro(s: &Sized) -> String {
    let m = &s.motor;
    format!(
        "Motor: J_r = {} kg·m², peak {} N·m, rated {} N·m, {:.0} rpm; gear G = {}, η = {}",
        m.rotor_inertia,
        m.peak_torque,
        m.rated_torque,
        rpm(m.max_speed),
        s.gear.ratio,
        s.gear.efficiency
    )
}

#[cfg(test)]
mod tests {
    #[test]
    fn gear_ranges_parse_or_say_why() {
        assert_eq!(super::gear_range("1..20").unwrap(), (1.0, 20.0));
        for bad in ["5", "a..3", "3..1", "0..2", "1..inf"] {
            assert!(super::gear_range(bad).is_err(), "{bad}");
        }
    }
}
