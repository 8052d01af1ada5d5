//! The HTML report of `ferrocam online` / `ferrocam demo`: the tables and the figures of
//! Fig. 18–19 and 25 of Vanbecelaere et al. (2022) for this run.

use anyhow::Result;
use ferrocam::load::Load;
use ferrocam::sim::{Sample, phase_name};
use ferrocam_cli::plot::{Figure, Panel};
use ferrocam_cli::report::Report;

use super::{Job, METRICS, Outcome, PAPER_TABLE1, cause_text, outcome_text, percent};

/// Points along the stroke for the inertia figure.
const STROKE_POINTS: u32 = 400;

/// The work whose experiment the report repeats, in full.
pub const REFERENCE: &str = "F. Vanbecelaere, N. Van Oosterwyck, S. Derammelaere, A. Cuyt, M. Monte, K. Stockman, \"On-line motion profile optimization for reciprocating mechanisms\", Mechanism and Machine Theory, 2022, doi:10.1016/j.mechmachtheory.2022.104833";

/// The report: summary, tables, figures.
///
/// # Errors
/// If a figure cannot be drawn.
pub fn build(job: &Job, outcome: &Outcome, text: &str) -> Result<Report> {
    let mut r = Report::new("ferrocam — on-line motion profile optimization");
    r.paragraph(&format!(
        "{} — the experiment of §4–5 (Table 1, Fig. 18, 19, 25) of {REFERENCE}.",
        job.name
    ));
    if let Some(line) = text.lines().nth(1) {
        r.note(line.trim());
    }
    r.note(
        "Every figure below was computed in this run. Reductions are T(optimized)/T(reference) − 1. \
         Off-line: the same degree optimized on the true load and run in the same closed loop.",
    );

    table1_section(&mut r, job, outcome);
    change_section(&mut r, job, outcome);
    cycles_section(&mut r, outcome);
    updates_table(&mut r, outcome);
    r.heading("Estimated and true inertia (Fig. 18, 25 of Vanbecelaere et al., 2022)");
    r.figure(&inertia_figure(job, outcome))?;
    r.heading(
        "Position setpoint and motor torque per cycle (Fig. 19 of Vanbecelaere et al., 2022)",
    );
    r.figure(&per_cycle_figure(outcome))?;
    r.heading("The whole run");
    r.figure(&run_figure(outcome))?;
    r.heading("Free coefficients per cycle (Fig. 25 of Vanbecelaere et al., 2022)");
    r.figure(&coefficient_figure(outcome))?;
    Ok(r)
}

/// Table 1 of Vanbecelaere et al. (2022) as computed in this run, beside the published
/// one on the reference mechanism.
fn table1_section(r: &mut Report, job: &Job, outcome: &Outcome) {
    r.heading("Table 1 — optimized cycle vs cycle 1");
    match outcome.table1() {
        Some(t) => {
            let mut header = vec![
                "",
                "on-line A→B",
                "on-line B→A",
                "off-line A→B",
                "off-line B→A",
            ];
            if job.reference {
                header.extend([
                    "published on-line A→B",
                    "published on-line B→A",
                    "published off-line A→B",
                ]);
            }
            let rows: Vec<Vec<String>> = METRICS
                .iter()
                .enumerate()
                .map(|(m, label)| {
                    let mut cells = vec![(*label).to_owned()];
                    cells.extend(t.cells(m));
                    if job.reference {
                        cells.extend(PAPER_TABLE1.map(|p| percent([p.0, p.1][m])));
                    }
                    cells
                })
                .collect();
            r.table(&header, &rows);
            r.note(&format!(
                "Optimized cycle {}. On-line T_RMS over the off-line optimum: {}.{}",
                t.cycle,
                t.gap_text(),
                if job.reference {
                    " The published columns are Table 1 of Vanbecelaere et al. (2022), for their own pick-and-place unit, shown for comparison only."
                } else {
                    ""
                }
            ));
        }
        None => r.paragraph("No optimized cycle on the unchanged load in this run."),
    }
}

/// The mass change and the comparison on the changed load.
fn change_section(r: &mut Report, job: &Job, outcome: &Outcome) {
    if let Some(change) = &job.change {
        r.heading("Mass change (§5.2 of Vanbecelaere et al. (2022))");
        r.paragraph(&format!(
            "{} {} in cycle {}, {}.",
            change.what,
            percent(change.fraction),
            change.event.cycle,
            phase_name(change.event.phase)
        ));
        match outcome.change_table() {
            Some(t) => {
                let c = &t.comparison;
                let rows: Vec<Vec<String>> = METRICS
                    .iter()
                    .enumerate()
                    .map(|(m, label)| {
                        let mut cells = vec![(*label).to_owned()];
                        cells.extend(c.cells(m));
                        cells
                    })
                    .collect();
                r.table(
                    &[
                        "vs cheb5 on the changed load",
                        "on-line A→B",
                        "on-line B→A",
                        "off-line A→B",
                        "off-line B→A",
                    ],
                    &rows,
                );
                r.note(&format!(
                    "Re-estimated in cycle {}, optimized cycle {}. On-line T_RMS over the off-line optimum for the changed load: {}.",
                    t.estimation_cycle,
                    c.cycle,
                    c.gap_text()
                ));
            }
            None => r.paragraph(
                "No cycle was optimized on an estimate of the changed load in this run.",
            ),
        }
    }
}

/// One row per cycle: torques, the change against cycle 1, coefficients, events.
fn cycles_section(r: &mut Report, outcome: &Outcome) {
    r.heading("Cycles");
    let rows: Vec<Vec<String>> = outcome
        .run
        .cycles
        .iter()
        .map(|c| {
            let free = c.forward_profile.free_coefficients();
            let p = |i: usize| free.get(i).map_or("—".to_owned(), |v| format!("{v:+.8}"));
            let delta = outcome.rms_vs_cycle1(c);
            let sat = |n: usize| {
                if n > 0 {
                    format!(" ({n} saturated)")
                } else {
                    String::new()
                }
            };
            vec![
                c.index.to_string(),
                format!("cheb{}", c.forward_profile.degree()),
                format!("{:.3}", c.forward.rms_torque),
                format!(
                    "{:.3}{}",
                    c.forward.max_torque,
                    sat(c.forward.saturated_samples)
                ),
                format!("{:.3}", c.backward.rms_torque),
                format!(
                    "{:.3}{}",
                    c.backward.max_torque,
                    sat(c.backward.saturated_samples)
                ),
                delta.0,
                delta.1,
                p(0),
                p(1),
                if c.estimation {
                    "estimation".to_owned()
                } else {
                    String::new()
                },
            ]
        })
        .collect();
    r.table(
        &[
            "cycle",
            "profile",
            "A→B T_RMS [N·m]",
            "A→B T_max [N·m]",
            "B→A T_RMS [N·m]",
            "B→A T_max [N·m]",
            "A→B T_RMS vs cycle 1",
            "B→A T_RMS vs cycle 1",
            "p6 (A→B)",
            "p7 (A→B)",
            "",
        ],
        &rows,
    );
}

/// One row per estimation and what became of it.
fn updates_table(r: &mut Report, outcome: &Outcome) {
    let updates: Vec<Vec<String>> = outcome
        .run
        .updates
        .iter()
        .map(|u| {
            vec![
                u.cycle.to_string(),
                cause_text(&u.cause),
                if u.fit_error.is_finite() {
                    format!("{:.2} %", 100.0 * u.fit_error)
                } else {
                    "—".to_owned()
                },
                format!("{:.3}", u.solve_time * 1e3),
                format!("{:.0}", u.available_time * 1e3),
                outcome_text(u),
            ]
        })
        .collect();
    r.table(
        &[
            "estimation cycle",
            "cause",
            "ε = RMS(Ĵ_l − J_l)/mean J_l",
            "solve [ms]",
            "available t_A [ms]",
            "outcome",
        ],
        &updates,
    );
}

fn curve(load: &dyn Load, stroke: f64) -> Vec<(f64, f64)> {
    (0..=STROKE_POINTS)
        .map(|i| {
            let theta = stroke * f64::from(i) / f64::from(STROKE_POINTS);
            (theta.to_degrees(), load.inertia(theta).0)
        })
        .collect()
}

fn inertia_figure(job: &Job, outcome: &Outcome) -> Figure {
    let stroke = job.machine.cycle.stroke;
    let mut panel =
        Panel::new("load inertia J_l [kg·m²]").line("true J_l", curve(&*job.machine.load, stroke));
    if let Some(change) = &job.change {
        panel = panel.line("true J_l after the change", curve(&*change.load, stroke));
    }
    for u in &outcome.run.updates {
        if let Some(fit) = &u.fit {
            panel = panel.line(
                format!("Ĵ_l estimated in cycle {}", u.cycle),
                curve(fit, stroke),
            );
        }
    }
    Figure::new("Estimated vs true load inertia", "motor angle θ from A [°]").panel(panel)
}

/// The samples of one cycle, with the time since the cycle's start \[s\].
struct CycleSamples<'a> {
    index: u32,
    estimation: bool,
    samples: Vec<(f64, &'a Sample)>,
}

fn cycles_of(trace: &[Sample]) -> Vec<CycleSamples<'_>> {
    let mut out: Vec<CycleSamples<'_>> = Vec::new();
    for s in trace {
        if out.last().is_none_or(|c| c.index != s.cycle) {
            out.push(CycleSamples {
                index: s.cycle,
                estimation: false,
                samples: Vec::new(),
            });
        }
        if let Some(last) = out.last_mut() {
            let t0 = last.samples.first().map_or(s.time, |f| f.1.time);
            last.estimation |= s.flags.estimation;
            last.samples.push((s.time - t0, s));
        }
    }
    out
}

fn per_cycle_figure(outcome: &Outcome) -> Figure {
    let cycles = cycles_of(&outcome.run.trace);
    let full_speed = cycles.iter().filter(|c| !c.estimation);
    let mut position = Panel::new("setpoint θ* [°]");
    let mut torque = Panel::new("motor torque T [N·m]");
    for CycleSamples { index, samples, .. } in full_speed {
        let degree = outcome
            .run
            .cycle(*index)
            .map_or(5, |c| c.forward_profile.degree());
        let label = format!("cycle {index} (cheb{degree})");
        position = position.line(
            label.clone(),
            samples
                .iter()
                .map(|(t, s)| (t * 1e3, s.theta_ref.to_degrees())),
        );
        torque = torque.line(label, samples.iter().map(|(t, s)| (t * 1e3, s.torque)));
    }
    Figure::new("Full-speed cycles", "time in the cycle [ms]")
        .panel(position)
        .panel(torque)
}

fn run_figure(outcome: &Outcome) -> Figure {
    let trace = &outcome.run.trace;
    // Every second sample: the figure stays light and still resolves the 80 Hz injection
    // (25 points per period).
    let series = |f: fn(&Sample) -> f64| trace.iter().step_by(2).map(move |s| (s.time, f(s)));
    Figure::new("The whole run", "time t [s]")
        .panel(
            Panel::new("position [°]")
                .line("setpoint θ*", series(|s| s.theta_ref.to_degrees()))
                .line("motor θ", series(|s| s.theta.to_degrees())),
        )
        .panel(Panel::new("motor torque T [N·m]").line("T", series(|s| s.torque)))
        .panel(Panel::new("x_est").line(
            "estimation interval",
            series(|s| f64::from(u8::from(s.flags.estimation))),
        ))
}

fn coefficient_figure(outcome: &Outcome) -> Figure {
    let cycles = &outcome.run.cycles;
    let coefficient = |backward: bool, i: usize| {
        cycles.iter().map(move |c| {
            let p = if backward {
                c.backward_profile
            } else {
                c.forward_profile
            };
            (
                f64::from(c.index),
                p.free_coefficients().get(i).copied().unwrap_or(0.0),
            )
        })
    };
    Figure::new("Optimized coefficients (0 = cheb5)", "cycle")
        .panel(
            Panel::new("p6")
                .line("A→B", coefficient(false, 0))
                .points("B→A", coefficient(true, 0)),
        )
        .panel(
            Panel::new("p7")
                .line("A→B", coefficient(false, 1))
                .points("B→A", coefficient(true, 1)),
        )
}
