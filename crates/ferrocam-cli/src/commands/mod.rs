//! One module per subcommand: its `Args` (clap) and its `run`.

pub mod check;
pub mod demo;
pub mod optimize;
pub mod otg;
