//! One module per subcommand: its `Args` (clap) and its `run`.

pub mod bode;
pub mod cam;
pub mod check;
pub mod delta;
mod delta_plan;
pub mod demo;
pub mod estimate;
pub mod identify;
pub mod online;
pub mod optimize;
pub mod otg;
mod otg_axes;
pub mod simulate;
pub mod size;
