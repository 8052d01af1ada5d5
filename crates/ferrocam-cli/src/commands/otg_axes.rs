//! `ferrocam otg CONFIG --axes` and the multi-axis lines of `ferrocam otg --batch`: several
//! axes synchronised (time, phase, none) through the library's `ferrocam::otg::plan_multi`;
//! this module only reads and writes.

use std::path::Path;

use anyhow::{Context, Result};
use ferrocam::load::Load;
use ferrocam::otg::{MAX_SAMPLES, Mode, MultiTrajectory, Sync, plan_multi};
use ferrocam_cli::config::Config;
use ferrocam_cli::config::axes::{entries, inputs};
use ferrocam_cli::output::OutDir;
use ferrocam_cli::plot::{Figure, Panel};
use serde::{Deserialize, Serialize};

use super::otg::ModeArg;

/// How the axes move together.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, clap::ValueEnum, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum SyncArg {
    /// All axes reach their targets at the same instant, each on its own profile.
    #[default]
    Time,
    /// All axes stay on the straight line in joint space.
    Phase,
    /// Each axis alone.
    None,
}

impl From<SyncArg> for Sync {
    fn from(s: SyncArg) -> Self {
        match s {
            SyncArg::Time => Self::Time,
            SyncArg::Phase => Self::Phase,
            SyncArg::None => Self::None,
        }
    }
}

/// What a multi-axis move gave (one JSON object, or one batch line).
#[derive(Debug, Serialize)]
pub struct MultiOutcome {
    ok: bool,
    sync: Option<&'static str>,
    duration_s: Option<f64>,
    /// Sample intervals of the common duration on the sample grid, ⌈T/h⌉.
    samples: Option<u64>,
    /// Each axis's own time-optimal duration.
    axis_durations_s: Option<Vec<f64>>,
    max_violation: Option<f64>,
    final_error: Option<f64>,
    /// The largest distance from the straight line in joint space, relative to its length.
    max_line_deviation: Option<f64>,
    error: Option<String>,
}

impl MultiOutcome {
    /// A failed line.
    pub fn failed(error: String) -> Self {
        Self {
            ok: false,
            sync: None,
            duration_s: None,
            samples: None,
            axis_durations_s: None,
            max_violation: None,
            final_error: None,
            max_line_deviation: None,
            error: Some(error),
        }
    }

    fn of<L: Load>(multi: &MultiTrajectory<'_, L>, sample_time: f64) -> Result<Self> {
        let intervals = (multi.duration() / sample_time).ceil();
        Ok(Self {
            ok: true,
            sync: Some(multi.sync().name()),
            duration_s: Some(multi.duration()),
            samples: (intervals < 1e15).then_some(intervals as u64),
            axis_durations_s: Some(multi.axis_durations()?.to_vec()),
            max_violation: Some(multi.limit_violation()?),
            final_error: Some(multi.final_error()?),
            max_line_deviation: Some(multi.max_line_deviation()?),
            error: None,
        })
    }
}

fn mode(mode: Option<ModeArg>, sample_time: f64) -> Mode {
    match mode {
        Some(ModeArg::Sampled) => Mode::Sampled { sample_time },
        _ => Mode::Continuous,
    }
}

/// One multi-axis batch line: `{"axes": [...], "sync": "time", "mode": …, "sample_time": …}`.
#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct MultiLine {
    axes: Vec<serde_json::Value>,
    #[serde(default)]
    sync: SyncArg,
    /// Default continuous.
    mode: Option<ModeArg>,
    /// Sample time [s] of sampled mode and of the sample count; default 0.25 ms.
    sample_time: Option<f64>,
}

/// Answers one multi-axis batch line.
///
/// # Errors
/// Bad JSON (naming the key), an invalid axis (naming its index and value), or a move that
/// cannot be planned.
pub fn answer_line(line: &str, base_dir: &Path) -> Result<MultiOutcome> {
    let m: MultiLine = serde_json::from_str(line)?;
    let h = m
        .sample_time
        .unwrap_or(ferrocam::reference::axis().sample_time);
    let inputs = inputs(&entries(m.axes)?, base_dir, mode(m.mode, h))?;
    let multi = plan_multi(&inputs, m.sync.into())?;
    MultiOutcome::of(&multi, h)
}

/// Runs `ferrocam otg CONFIG --axes`.
///
/// # Errors
/// A config without `[[axes]]`, an invalid axis (naming the file, the axis and the value),
/// a move that cannot be planned, or output files that cannot be written.
pub fn run(
    config: &Path,
    sync: SyncArg,
    mode_arg: Option<ModeArg>,
    sample_time: Option<f64>,
    out_dir: &Path,
    json: bool,
) -> Result<()> {
    let config_file = Config::from_file(config)?;
    let name = config.display().to_string();
    anyhow::ensure!(
        !config_file.axes.is_empty(),
        "{name}: --axes needs at least one [[axes]] table"
    );
    let h = sample_time.unwrap_or(config_file.axis.sample_time);
    let base = config.parent().unwrap_or_else(|| Path::new("."));
    let inputs = entries(config_file.axes)
        .and_then(|axes| inputs(&axes, base, mode(mode_arg, h)))
        .with_context(|| format!("{name}: [[axes]]"))?;
    let multi = plan_multi(&inputs, sync.into()).with_context(|| format!("{name}: [[axes]]"))?;
    let outcome = MultiOutcome::of(&multi, h)?;
    let n = (multi.duration() / h).ceil();
    anyhow::ensure!(
        n.is_finite() && n * multi.len() as f64 <= MAX_SAMPLES as f64,
        "the move lasts {} s: {n} samples of {h} s on {} axes, more than the {MAX_SAMPLES} allowed",
        multi.duration(),
        multi.len()
    );
    let n = n as usize;
    let mut header = vec!["t_s".to_owned()];
    for i in 0..multi.len() {
        for column in [
            "torque_rate_nm_per_s",
            "torque_nm",
            "position_rad",
            "speed_rad_per_s",
        ] {
            header.push(format!("axis{i}_{column}"));
        }
    }
    let mut rows = Vec::with_capacity(n + 1);
    for k in 0..=n {
        let t = (k as f64 * h).min(multi.duration());
        let mut row = vec![t];
        for traj in multi.axes() {
            let s = traj.at(t)?;
            let rate = if k == n { 0.0 } else { s.torque_rate };
            row.extend([rate, s.torque, s.position, s.speed]);
        }
        rows.push(row);
    }
    let out = OutDir::create(out_dir)?;
    let header: Vec<&str> = header.iter().map(String::as_str).collect();
    out.write_csv("otg_axes.csv", &header, &rows)?;
    let title = format!(
        "Time-optimal move of {} axes, {} synchronisation",
        multi.len(),
        multi.sync().name()
    );
    let mut figure = Figure::new(title, "time t [s]");
    for (label, column) in [
        ("u [N·m/s]", 1),
        ("τ [N·m]", 2),
        ("ω [rad/s]", 4),
        ("θ [rad]", 3),
    ] {
        let mut panel = Panel::new(label);
        for i in 0..multi.len() {
            let points = rows
                .iter()
                .map(|r| (r[0], r[4 * i + column]))
                .collect::<Vec<_>>();
            panel = panel.line(format!("axis {i}"), points);
        }
        figure = figure.panel(panel);
    }
    figure.save(&out, "otg_axes")?;
    let files = out.commit()?;
    if json {
        return ferrocam_cli::output::print(&(serde_json::to_string(&outcome)? + "\n"));
    }
    use std::fmt::Write as _;
    let mut text = String::new();
    writeln!(text, "sync            {}", multi.sync().name())?;
    writeln!(text, "duration        {:.6} ms", multi.duration() * 1e3)?;
    if let Some(h) = multi
        .axis(0)
        .and_then(ferrocam::otg::Trajectory::sample_time)
    {
        writeln!(
            text,
            "samples         {n} of {h} s (continuous {:.6} ms)",
            multi.continuous_duration() * 1e3
        )?;
    }
    let own_durations = outcome.axis_durations_s.as_deref().unwrap_or_default();
    for (i, (traj, own)) in multi.axes().zip(own_durations).enumerate() {
        writeln!(
            text,
            "axis {i}          alone {:.6} ms, {}",
            own * 1e3,
            traj.planner().name()
        )?;
    }
    writeln!(
        text,
        "max violation   {:.3e} (relative to the limit)",
        outcome.max_violation.unwrap_or(0.0)
    )?;
    writeln!(
        text,
        "final error     {:.3e}",
        outcome.final_error.unwrap_or(0.0)
    )?;
    writeln!(
        text,
        "line deviation  {:.3e} (of the straight line's length)",
        outcome.max_line_deviation.unwrap_or(0.0)
    )?;
    for f in files {
        writeln!(text, "wrote           {}", f.display())?;
    }
    ferrocam_cli::output::print(&text)
}
