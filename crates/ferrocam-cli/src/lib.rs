//! The infrastructure every `ferrocam` command shares: the TOML configuration
//! ([`config`]), shared arguments ([`args`]), input files as people have them ([`input`]),
//! named CSV columns ([`columns`]), all-or-nothing output files and CSV ([`output`]),
//! warnings for stderr and JSON ([`warnings`]),
//! SVG/PNG plots ([`plot`]), self-contained HTML reports ([`report`]), a progress bar
//! ([`progress`]) and the jobs that more than one front end runs ([`online`],
//! [`simulate`]). The commands themselves live
//! in the binary (`src/commands/<name>.rs`, each with `Args` and `run`).
//!
//! A command typically reads:
//!
//! ```no_run
//! # fn main() -> anyhow::Result<()> {
//! use ferrocam_cli::{config::Config, output, plot};
//! # let args = ferrocam_cli::args::CommonArgs { config: None, out: "out".into(), json: false };
//! let config = Config::from_optional_file(args.config.as_deref())?;
//! let machine = config.machine()?; // validated Axis, CycleTimes and Box<dyn Load>
//! let out = output::OutDir::create(&args.out)?;
//! let rows = [[0.0, machine.load.inertia(0.0).0]];
//! out.write_csv("inertia.csv", &["theta_rad", "inertia_kgm2"], rows)?;
//! plot::Figure::new("Load inertia", "motor angle θ [rad]")
//!     .panel(plot::Panel::new("J_l [kg·m²]").line("J_l", rows.map(|r| (r[0], r[1]))))
//!     .save(&out, "inertia")?;
//! out.commit()?; // all files appear together, or none if anything failed
//! # Ok(())
//! # }
//! ```

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod args;
pub mod columns;
pub mod config;
pub mod input;
pub mod online;
pub mod output;
pub mod plot;
pub mod progress;
pub mod report;
pub mod simulate;
pub mod warnings;
