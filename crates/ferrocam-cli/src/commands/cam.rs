//! `ferrocam cam`: the whole cycle (both movements and both dwells) as a cam table over a
//! virtual master (`cam.csv`, fixed precision, slave in the unit of `[units]`) and as a
//! segment list (`cam_segments.json`), for the energy-optimal profile within the motor's
//! limits.

use std::io::Write as _;

use anyhow::{Context, Result, bail};
use ferrocam::optimize::OptimizeOptions;
use ferrocam::profile::{Chebyshev, PtpCycle};
use ferrocam::sizing::{CycleProblem, SegmentLaw, cam_segments, cam_table, optimized_cycle};
use ferrocam_cli::args::CommonArgs;
use ferrocam_cli::config::Config;
use ferrocam_cli::config::drive::SlaveUnit;
use ferrocam_cli::output::{OutDir, print};
use serde_json::json;

/// Arguments of `ferrocam cam`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    common: CommonArgs,
    /// Rows of the table over one cycle, both ends included (≥ 2).
    #[arg(long, value_name = "N", default_value_t = 3601)]
    points: usize,
    /// Master range of one cycle [°].
    #[arg(long, value_name = "DEG", default_value_t = 360.0)]
    master_range: f64,
    /// Slave unit (overrides `[units] slave`).
    #[arg(long, value_enum)]
    units: Option<SlaveUnit>,
}

/// The master ranges of one cycle that work [°].
const MASTER_RANGE: std::ops::RangeInclusive<f64> = 1e-3..=1e6;

/// Runs `ferrocam cam`.
///
/// # Errors
/// An invalid config, `--points` below 2 or too large, a master range outside
/// [`MASTER_RANGE`], a unit without its scale, or files that cannot be written.
pub fn run(args: &Args) -> Result<()> {
    let config = Config::from_optional_file(args.common.config.as_deref())?;
    if args.points < 2 {
        bail!("--points must be at least 2, got {}", args.points);
    }
    // A master range of 1e-300° makes the slave's derivatives per master degree overflow.
    if !(MASTER_RANGE.contains(&args.master_range)) {
        bail!(
            "--master-range must be in [{}, {}]°, got {:e}",
            MASTER_RANGE.start(),
            MASTER_RANGE.end(),
            args.master_range
        );
    }
    let unit = args.units.unwrap_or(config.units.slave);
    let (scale, decimals) = config
        .units
        .scale(unit)
        .with_context(|| format!("{}: [units]", config.name()))?;
    let job = config.sizing()?;
    let problem = CycleProblem::new(&job.load, &job.cycle, &job.motor, job.gear, job.load_torque)?;
    let (laws, _, within) = optimized_cycle(
        &problem,
        &job.motor,
        job.degree,
        &OptimizeOptions::default(),
    )?;
    let cycle: PtpCycle<Chebyshev, Chebyshev> = PtpCycle::new(laws[0], laws[1], job.cycle)?;
    let table = cam_table(&cycle, args.points, args.master_range).context("--points")?;
    let segments = cam_segments(
        &cycle,
        SegmentLaw::Chebyshev(laws[0]),
        SegmentLaw::Chebyshev(laws[1]),
        args.master_range,
    )?;
    let name = unit.name();
    let derivative_decimals = decimals.max(6) + 3;
    let out = OutDir::create(&args.common.out)?;
    out.write_with("cam.csv", |w| {
        writeln!(
            w,
            "master_deg,slave_{name},velocity_{name}_per_master_deg,acceleration_{name}_per_master_deg2"
        )?;
        for p in &table {
            writeln!(
                w,
                "{},{},{},{}",
                fixed(p.master, 6),
                fixed(p.position * scale, decimals),
                fixed(p.velocity * scale, derivative_decimals),
                fixed(p.acceleration * scale, derivative_decimals),
            )?;
        }
        Ok(())
    })?;
    let segment_json: Vec<_> = segments
        .iter()
        .map(|s| {
            let law = match s.law {
                SegmentLaw::Chebyshev(p) => json!({
                    "kind": "chebyshev",
                    "degree": p.degree(),
                    "coefficients": p.coefficients(),
                    "form": "slave = slave_start + (slave_end - slave_start) * (phi(x) - phi(-1)) / (phi(1) - phi(-1)), \
                             phi(x) = sum_i coefficients[i] T_i(x), x = 2 (master - master_start) / (master_end - master_start) - 1",
                }),
                SegmentLaw::Classic(shape) => json!({"kind": format!("{shape:?}")}),
                SegmentLaw::Dwell => json!({"kind": "dwell"}),
            };
            json!({
                "law": law,
                "master_deg": [s.master.0, s.master.1],
                "slave": [s.slave.0 * scale, s.slave.1 * scale],
                "velocity_per_master_deg": [s.velocity.0 * scale, s.velocity.1 * scale],
                "acceleration_per_master_deg2": [s.acceleration.0 * scale, s.acceleration.1 * scale],
            })
        })
        .collect();
    let document = json!({
        "master": {"unit": "deg", "range": args.master_range,
                   "cycle_time_s": job.cycle.period()},
        "slave": {"unit": name, "per_rad": scale},
        "segments": segment_json,
    });
    out.write_with("cam_segments.json", |w| {
        serde_json::to_writer_pretty(&mut *w, &document)?;
        writeln!(w)?;
        Ok(())
    })?;
    let written = out.commit()?;
    let summary = json!({
        "points": args.points,
        "master_range_deg": args.master_range,
        "unit": name,
        "decimals": decimals,
        "degree": job.degree,
        "within_limits": within,
        "segments": segments.len(),
        "files": written.iter().map(|p| p.display().to_string()).collect::<Vec<_>>(),
    });
    if args.common.json {
        print(&format!("{}\n", serde_json::to_string_pretty(&summary)?))
    } else {
        let mut text = format!(
            "cam table: {} points over {}° of master, slave in {name} with {decimals} decimals, \
             cheb{} profile{}\n",
            args.points,
            args.master_range,
            job.degree,
            if within {
                " within the motor's limits"
            } else {
                " (no profile of this degree meets the motor's limits; unconstrained optimum)"
            }
        );
        for path in written {
            text.push_str(&format!("wrote {}\n", path.display()));
        }
        print(&text)
    }
}

/// `v` with `decimals` decimals, without the sign of a value that rounds to zero
/// (`-0.000` is float noise at a rest).
fn fixed(v: f64, decimals: usize) -> String {
    let text = format!("{v:.decimals$}");
    match text.strip_prefix('-') {
        Some(rest) if rest.chars().all(|c| c == '0' || c == '.') => rest.to_owned(),
        _ => text,
    }
}
