//! `ferrocam bode [CONFIG] [--out DIR] [--json]`: the frequency responses of the axis under
//! the cascade controller (§3.2, Fig. 11 of Vanbecelaere et al. (2022)) and the tracking-frequency advisor.

use std::fmt::Write as _;

use anyhow::{Context, Result};
use ferrocam::control::Injection;
use ferrocam::freq::{self, AdvisorInput, Candidate, ClosedLoop};
use ferrocam::sim::check_slowdown;
use ferrocam_cli::args::CommonArgs;
use ferrocam_cli::config::Config;
use ferrocam_cli::output::{OutDir, print};
use ferrocam_cli::plot::{Figure, Panel, Scale};
use ferrocam_cli::warnings::Warnings;
use serde::Serialize;

/// Arguments of `ferrocam bode`.
#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    common: CommonArgs,
}

/// SDFT windows the advisor considers: N = 20 … 100 samples (400 … 40 Hz at 0.25 ms).
const WINDOWS: (u32, u32) = (20, 100);
/// Frequency grid of the plots and the CSV: 0.1 Hz … 1 kHz, 100 points per decade.
const GRID: (f64, f64, usize) = (0.1, 1000.0, 400);
/// Positions at which the load is scanned for its inertia range.
const INERTIA_SCAN: usize = 1000;

#[derive(Serialize)]
struct Report {
    bandwidth_hz: f64,
    dpr: f64,
    candidates: Vec<CandidateJson>,
    warnings: Warnings,
}

#[derive(Serialize)]
struct CandidateJson {
    frequency_hz: f64,
    window: u32,
    g3_gain: f64,
    amplitude_for_dpr: f64,
    crosses_switching: bool,
}

impl From<&Candidate> for CandidateJson {
    fn from(c: &Candidate) -> Self {
        Self {
            frequency_hz: c.frequency_hz,
            window: c.window,
            g3_gain: c.g3_gain,
            amplitude_for_dpr: c.amplitude_for_dpr,
            crosses_switching: c.crosses_switching,
        }
    }
}

/// Computes the responses at the smallest and largest load inertia on the stroke, writes
/// `bode.csv`, `bode.svg`, `bode.png`, and prints the bandwidth, the DPR and the advisor's
/// candidates.
pub fn run(args: &Args) -> Result<()> {
    let config = Config::from_optional_file(args.common.config.as_deref())?;
    config.note_unused(
        "bode",
        &["cycle", "axis", "load", "controller", "estimation"],
        &[],
    );
    let name = config.name();
    let machine = config.machine()?;
    let gains = config
        .controller
        .to_gains()
        .with_context(|| format!("{name}: [controller]"))?;
    let est = &config.estimation;
    let (axis, cycle) = (machine.axis, machine.cycle);
    let window = Injection::new(est.amplitude, est.frequency, axis.sample_time)
        .with_context(|| format!("{name}: [estimation]"))?
        .window();
    check_slowdown(est.slowdown).with_context(|| format!("{name}: [estimation]"))?;
    let (j_min, j_max) = ferrocam::load::inertia_range(&*machine.load, cycle.stroke, INERTIA_SCAN);
    let input = AdvisorInput {
        axis,
        gains,
        min_load_inertia: j_min,
        max_load_inertia: j_max,
        stroke: cycle.stroke,
        movement_time: est.slowdown * cycle.t_ba,
    };
    let mut candidates = Vec::new();
    freq::advise(&input, WINDOWS.0, WINDOWS.1, |c| candidates.push(c))
        .with_context(|| format!("{name}: [controller] on [axis] and [load]"))?;
    let low = ClosedLoop::new(&axis, j_min, gains)?;
    let high = ClosedLoop::new(&axis, j_max, gains)?;
    let bandwidth = high.bandwidth()?;
    let dpr = high.dpr(
        est.amplitude,
        est.frequency,
        cycle.stroke,
        input.movement_time,
    );

    anyhow::ensure!(
        bandwidth.is_finite() && dpr.is_finite(),
        "{name}: the bandwidth ({bandwidth} Hz) or the DPR ({dpr}) is not a finite number for these [axis], [controller] and [estimation] values"
    );
    let mut warnings = Warnings::default();
    if dpr < freq::MIN_DPR {
        warnings.push(format!(
            "the injection gives DPR = {dpr:.4} at J_l,max, below the guideline {}: the estimate will be noisy; raise [estimation] amplitude or choose a frequency from the candidates",
            freq::MIN_DPR
        ));
    }

    let out = OutDir::create(&args.common.out)?;
    write_plots(&out, &low, &high)?;
    out.commit()?;
    warnings.emit();

    if args.common.json {
        let report = Report {
            bandwidth_hz: bandwidth,
            dpr,
            candidates: candidates.iter().map(CandidateJson::from).collect(),
            warnings,
        };
        return print(&format!("{}\n", serde_json::to_string(&report)?));
    }
    let mut text = String::new();
    writeln!(
        text,
        "{name}: load inertia {j_min:.6} .. {j_max:.6} kg·m² over the stroke"
    )?;
    writeln!(
        text,
        "  bandwidth of G1 (−3 dB) at J_l,max: {bandwidth:.3} Hz"
    )?;
    writeln!(
        text,
        "  DPR at J_l,max: {dpr:.4} (A = {} N·m, f = {} Hz, N = {window}, B→A slowed ×{}; guideline ≥ {})",
        est.amplitude,
        est.frequency,
        est.slowdown,
        freq::MIN_DPR
    )?;
    writeln!(
        text,
        "  tracking-frequency candidates (|G3| at J_l,max; A for DPR = 0.05):"
    )?;
    writeln!(
        text,
        "      f [Hz]    N   |G3| [(rad/s)/(N·m)]   A [N·m]   crosses J_ls   N ≥ 50"
    )?;
    for c in candidates
        .iter()
        .filter(|c| c.window % 5 == 0 || c.window == window)
    {
        writeln!(
            text,
            "    {:8.3} {:4}   {:20.4}   {:7.3}   {:>12}   {:>6}",
            c.frequency_hz,
            c.window,
            c.g3_gain,
            c.amplitude_for_dpr,
            if c.crosses_switching { "yes" } else { "no" },
            if c.meets_window_guideline {
                "yes"
            } else {
                "no"
            },
        )?;
    }
    writeln!(
        text,
        "  wrote bode.csv, bode.svg, bode.png to {}",
        args.common.out.display()
    )?;
    print(&text)
}

/// `bode.csv` (gains in dB, G1 phase in degrees, at both inertias) and the Bode figure.
fn write_plots(out: &OutDir, low: &ClosedLoop, high: &ClosedLoop) -> Result<()> {
    let (f0, f1, n) = GRID;
    let freqs: Vec<f64> = (0..=n)
        .map(|i| f0 * (f1 / f0).powf(i as f64 / n as f64))
        .collect();
    // Per inertia and frequency: |H|, |G1|, ∠G1, |G2|, |G3|.
    let curves = |cl: &ClosedLoop| -> Vec<[f64; 5]> {
        freqs
            .iter()
            .map(|&f| {
                let (g1, g2, g3) = cl.responses(f);
                [
                    freq::db(cl.plant(f)),
                    freq::db(g1),
                    g1.arg().to_degrees(),
                    freq::db(g2),
                    freq::db(g3),
                ]
            })
            .collect()
    };
    let (lo, hi) = (curves(low), curves(high));
    let rows = freqs.iter().zip(lo.iter().zip(&hi)).map(|(&f, (a, b))| {
        let mut row = [0.0; 11];
        row[0] = f;
        row[1..6].copy_from_slice(a);
        row[6..11].copy_from_slice(b);
        row
    });
    out.write_csv(
        "bode.csv",
        &[
            "frequency_hz",
            "h_db_min",
            "g1_db_min",
            "g1_phase_deg_min",
            "g2_db_min",
            "g3_db_min",
            "h_db_max",
            "g1_db_max",
            "g1_phase_deg_max",
            "g2_db_max",
            "g3_db_max",
        ],
        rows,
    )?;
    let labels = [
        format!("J_l,min = {:.6} kg·m²", low.load_inertia),
        format!("J_l,max = {:.6} kg·m²", high.load_inertia),
    ];
    let panel = |title: &str, column: usize| {
        Panel::new(title)
            .line(
                labels[0].clone(),
                freqs.iter().zip(&lo).map(|(&f, r)| (f, r[column])),
            )
            .line(
                labels[1].clone(),
                freqs.iter().zip(&hi).map(|(&f, r)| (f, r[column])),
            )
    };
    Figure::new(
        "Axis under the cascade controller (eq. 2, 18)",
        "frequency f [Hz]",
    )
    .x_scale(Scale::Log)
    .panel(panel("|H| θ̇/T [dB (rad/s)/(N·m)]", 0))
    .panel(panel("|G1| θ/θ* [dB]", 1))
    .panel(panel("∠G1 [°]", 2))
    .panel(panel("|G2| θ̇/θ* [dB 1/s]", 3))
    .panel(panel("|G3| θ̇/T_inj [dB (rad/s)/(N·m)]", 4))
    .save(out, "bode")
}
