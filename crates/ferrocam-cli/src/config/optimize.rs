//! `[optimize]`: the energy-optimal profile search (paper §2.3).

use serde::Deserialize;

/// Which movements to optimize.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Direction {
    /// A → B only.
    Forward,
    /// B → A only.
    Backward,
    /// Both movements.
    Both,
}

/// `[optimize]` keys.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OptimizeSection {
    /// Degree n of the Chebyshev profile, ≥ 5 (5 = cheb5, nothing free). Default 7.
    pub degree: usize,
    /// `"forward"`, `"backward"` or `"both"`. Default `"both"`.
    pub direction: Direction,
}

impl Default for OptimizeSection {
    fn default() -> Self {
        Self {
            degree: 7,
            direction: Direction::Both,
        }
    }
}
