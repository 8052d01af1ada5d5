//! `ferrocam identify friction SLOW.csv FAST.csv [--bin-deg 0.109] [--inertia J] [--out DIR]
//! [--json]`: the friction map of §4.4 of Bäckström (2014).

use std::fmt::Write as _;
use std::io::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use ferrocam::identify::friction::{ConstantSpeedRun, FrictionMap, FrictionSettings, friction_map};
use ferrocam_cli::columns::{Column, Columns, read_columns};
use ferrocam_cli::output::{OutDir, csv_number, print};
use ferrocam_cli::plot::{Figure, Panel};
use serde::Serialize;

/// Arguments of `ferrocam identify friction`.
#[derive(clap::Args)]
pub struct Args {
    /// The slow constant-speed run (CSV with a header: time, motor angle, speed, torque).
    pub slow: PathBuf,
    /// The fast run in the same direction (leave it out for a map without the viscous
    /// part). Several passes over the same positions may be in one file.
    pub fast: Option<PathBuf>,
    /// Width of the position bins [°].
    #[arg(long, value_name = "DEG", default_value_t = 0.109)]
    pub bin_deg: f64,
    /// Samples whose speed is off the run's median by more than this fraction are left out.
    #[arg(long, default_value_t = 0.5)]
    pub speed_tolerance: f64,
    /// Load inertia J_l [kg·m²] to write `friction-load.csv`, a `[load] kind = "table"`
    /// file with the Coulomb map as load torque (a friction feedforward for this direction).
    #[arg(long, value_name = "J")]
    pub inertia: Option<f64>,
    /// Name of the time column [s].
    #[arg(long, value_name = "NAME", default_value = "t")]
    pub time_column: String,
    /// Name of the motor angle column [rad].
    #[arg(long, value_name = "NAME", default_value = "position_rad")]
    pub position_column: String,
    /// Name of the motor speed column [rad/s].
    #[arg(long, value_name = "NAME", default_value = "speed_rad_s")]
    pub speed_column: String,
    /// Name of the motor torque column [N·m].
    #[arg(long, value_name = "NAME", default_value = "torque_nm")]
    pub torque_column: String,
    /// Directory for the output files, created if needed.
    #[arg(long, value_name = "DIR", default_value = "ferrocam-out")]
    pub out: PathBuf,
    /// Print one JSON object instead of the table.
    #[arg(long)]
    pub json: bool,
}

#[derive(Serialize)]
struct Report {
    viscous: f64,
    viscous_standard_error: f64,
    bins: usize,
    common_bins: usize,
    coulomb_rms: f64,
    slow_speed: f64,
    fast_speed: Option<f64>,
    load_table: Option<String>,
}

fn read(path: &Path, args: &Args) -> Result<Columns> {
    read_columns(
        path,
        Some(Column::new(&args.time_column, "--time-column")),
        &[
            Column::new(&args.position_column, "--position-column"),
            Column::new(&args.speed_column, "--speed-column"),
            Column::new(&args.torque_column, "--torque-column"),
        ],
    )
}

fn as_run(c: &Columns) -> ConstantSpeedRun<'_> {
    ConstantSpeedRun {
        position: &c.values[0],
        speed: &c.values[1],
        torque: &c.values[2],
    }
}

/// Maps the friction, writes `friction.csv` (and `friction-load.csv`), plots and prints.
pub fn run(args: &Args) -> Result<()> {
    if !(args.bin_deg > 0.0 && args.bin_deg.is_finite()) {
        bail!("--bin-deg must be > 0°, got {}", args.bin_deg);
    }
    if let Some(j) = args.inertia
        && !(j > 0.0 && j.is_finite())
    {
        bail!("--inertia must be > 0 kg·m², got {j}");
    }
    let slow = read(&args.slow, args)?;
    let fast = args.fast.as_deref().map(|p| read(p, args)).transpose()?;
    let settings = FrictionSettings {
        bin_width: args.bin_deg.to_radians(),
        speed_tolerance: args.speed_tolerance,
        ..FrictionSettings::default()
    };
    let files = match &args.fast {
        Some(f) => format!("{} and {}", args.slow.display(), f.display()),
        None => args.slow.display().to_string(),
    };
    let map = friction_map(
        &as_run(&slow),
        fast.as_ref().map(as_run).as_ref(),
        &settings,
    )
    .with_context(|| files.clone())?;
    let out = OutDir::create(&args.out)?;
    write_files(&out, &map, args.inertia)?;
    out.commit()?;
    let report = Report {
        viscous: map.viscous,
        viscous_standard_error: map.viscous_standard_error,
        bins: map.bins.len(),
        common_bins: map.common_bins,
        coulomb_rms: map.coulomb_rms,
        slow_speed: map.slow_speed,
        fast_speed: map.fast_speed,
        load_table: args
            .inertia
            .map(|_| out_path(&args.out, "friction-load.csv")),
    };
    if args.json {
        return print(&format!("{}\n", serde_json::to_string(&report)?));
    }
    let mut s = String::new();
    writeln!(s, "friction map of {files}:")?;
    writeln!(
        s,
        "  {} bins of {}°, slow run {:.4} rad/s{}",
        report.bins,
        args.bin_deg,
        map.slow_speed,
        map.fast_speed.map_or_else(String::new, |f| format!(
            ", fast run {f:.4} rad/s ({} common bins)",
            map.common_bins
        ))
    )?;
    writeln!(
        s,
        "  viscous v = {:.5} ± {:.5} N·m·s/rad, Coulomb part RMS {:.5} N·m (min {:.5}, max {:.5})",
        map.viscous,
        map.viscous_standard_error,
        map.coulomb_rms,
        map.bins
            .iter()
            .map(|b| b.coulomb)
            .fold(f64::INFINITY, f64::min),
        map.bins
            .iter()
            .map(|b| b.coulomb)
            .fold(f64::NEG_INFINITY, f64::max)
    )?;
    writeln!(
        s,
        "  wrote friction.csv, friction.svg/png{} to {}",
        if args.inertia.is_some() {
            ", friction-load.csv ([load] kind = \"table\")"
        } else {
            ""
        },
        args.out.display()
    )?;
    print(&s)
}

fn out_path(dir: &Path, name: &str) -> String {
    dir.join(name).display().to_string()
}

fn write_files(out: &OutDir, map: &FrictionMap, inertia: Option<f64>) -> Result<()> {
    // A bin the fast run (or no fast run) does not cover has empty fast cells.
    out.write_with("friction.csv", |w| {
        writeln!(
            w,
            "theta_deg,coulomb_nm,slow_mean_nm,slow_std_nm,slow_samples,fast_mean_nm,fast_std_nm,fast_samples"
        )?;
        for b in &map.bins {
            let fast = b.fast.map_or_else(
                || ",,0".to_owned(),
                |f| format!("{},{},{}", csv_number(f.mean), csv_number(f.std), f.count),
            );
            writeln!(
                w,
                "{},{},{},{},{},{fast}",
                csv_number(b.theta.to_degrees()),
                csv_number(b.coulomb),
                csv_number(b.slow.mean),
                csv_number(b.slow.std),
                b.slow.count
            )?;
        }
        Ok(())
    })?;
    if let Some(j) = inertia {
        out.write_csv(
            "friction-load.csv",
            &["theta_deg", "inertia_kgm2", "load_torque_nm"],
            map.bins
                .iter()
                .map(|b| [b.theta.to_degrees(), j, b.coulomb]),
        )?;
    }
    let deg = |b: &ferrocam::identify::friction::FrictionBin| b.theta.to_degrees();
    let mut panel = Panel::new("torque [N·m]")
        .line("slow: mean", map.bins.iter().map(|b| (deg(b), b.slow.mean)))
        .line(
            "slow: mean ± std",
            map.bins.iter().map(|b| (deg(b), b.slow.mean + b.slow.std)),
        )
        .line(
            "",
            map.bins.iter().map(|b| (deg(b), b.slow.mean - b.slow.std)),
        );
    if map.fast_speed.is_some() {
        let fast = || map.bins.iter().filter_map(|b| b.fast.map(|f| (deg(b), f)));
        panel = panel
            .line("fast: mean", fast().map(|(t, f)| (t, f.mean)))
            .line("fast: mean ± std", fast().map(|(t, f)| (t, f.mean + f.std)))
            .line("", fast().map(|(t, f)| (t, f.mean - f.std)));
    }
    Figure::new(
        "Friction map: mean torque per position bin",
        "motor angle θ [°]",
    )
    .panel(panel)
    .panel(
        Panel::new("Coulomb part c(θ) [N·m]")
            .line("c(θ)", map.bins.iter().map(|b| (deg(b), b.coulomb))),
    )
    .save(out, "friction")
}
