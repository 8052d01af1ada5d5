//! The TOML configuration shared by every command, and how it becomes library values.
//!
//! One typed struct per section, each in its own module: `[cycle]` ([`cycle`]), `[axis]`
//! ([`axis`]), `[load]` ([`load`]), `[optimize]` ([`optimize`]). Every struct denies unknown
//! keys, so a typo is an error that names the key and the file. Every key has a default —
//! the built-in reference mechanism (SPEC §4) — so a command reads only the sections it
//! needs and a config may leave the rest out.
//!
//! Adding a section is local: write `config/<section>.rs` with a
//! `#[derive(Deserialize)] #[serde(deny_unknown_fields, default)]` struct that implements
//! `Default`, and add one field to [`Config`].
//!
//! ```toml
//! [cycle]
//! stroke_deg = 173.8
//! t_ab = 0.07375
//! [load]
//! kind = "table"
//! path = "inertia.csv"
//! ```

pub mod axis;
pub mod cycle;
pub mod load;
pub mod optimize;
mod table;

use std::path::{Path, PathBuf};

use anyhow::{Context, Result};
use ferrocam::load::Load;
use ferrocam::machine::{Axis, CycleTimes};
use serde::Deserialize;

/// A whole configuration file. Missing sections take their defaults.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Config {
    /// `[cycle]`: stroke and movement/rest times.
    pub cycle: cycle::CycleSection,
    /// `[axis]`: motor, coupling and drive.
    pub axis: axis::AxisSection,
    /// `[load]`: what the axis drives.
    pub load: load::LoadSection,
    /// `[optimize]`: the energy-optimal profile search.
    pub optimize: optimize::OptimizeSection,
    /// Where the config came from (`None` for the built-in reference); relative paths in
    /// the config are resolved against its directory.
    #[serde(skip)]
    source: Option<PathBuf>,
}

/// The mechanism a config describes, as validated library values.
pub struct Machine {
    /// The servo axis.
    pub axis: Axis,
    /// The point-to-point cycle.
    pub cycle: CycleTimes,
    /// The load, checked over the whole stroke: in its domain, finite, J_r + J_l > 0.
    pub load: Box<dyn Load>,
}

impl Config {
    /// The built-in reference mechanism (every key at its default).
    #[must_use]
    pub fn reference() -> Self {
        Self::default()
    }

    /// Reads `path`, or returns the reference config when `path` is `None`.
    ///
    /// # Errors
    /// If the file cannot be read (the message names the path) or is not valid TOML for
    /// this schema (the message names the file, line and key).
    pub fn from_optional_file(path: Option<&Path>) -> Result<Self> {
        path.map_or_else(|| Ok(Self::reference()), Self::from_file)
    }

    /// Reads and parses the TOML file `path`.
    ///
    /// # Errors
    /// If the file cannot be read or does not match the schema; the message names the path
    /// and, for schema errors, the line and key.
    pub fn from_file(path: &Path) -> Result<Self> {
        let text = std::fs::read_to_string(path)
            .with_context(|| format!("cannot read config file {}", path.display()))?;
        let mut config: Self = toml::from_str(&text)
            .with_context(|| format!("invalid config file {}", path.display()))?;
        config.source = Some(path.to_path_buf());
        Ok(config)
    }

    /// How error messages name this config: its path, or `built-in reference`.
    #[must_use]
    pub fn name(&self) -> String {
        self.source.as_ref().map_or_else(
            || "built-in reference".to_owned(),
            |p| p.display().to_string(),
        )
    }

    /// The directory relative paths in this config are resolved against.
    fn base_dir(&self) -> &Path {
        self.source
            .as_deref()
            .and_then(Path::parent)
            .unwrap_or_else(|| Path::new("."))
    }

    /// Builds and validates the axis, the cycle and the load. The load is checked over the
    /// whole stroke with [`ferrocam::load::check_motion`].
    ///
    /// # Errors
    /// The first invalid value, naming the config file, the section and key (or the table
    /// file and line) and the rule it broke.
    pub fn machine(&self) -> Result<Machine> {
        let name = self.name();
        let axis = self
            .axis
            .to_axis()
            .with_context(|| format!("{name}: [axis]"))?;
        let cycle = self
            .cycle
            .to_cycle()
            .with_context(|| format!("{name}: [cycle]"))?;
        let load = self
            .load
            .build(self.base_dir(), &cycle, &axis)
            .with_context(|| format!("{name}: [load]"))?;
        Ok(Machine { axis, cycle, load })
    }
}
