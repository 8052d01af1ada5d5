//! `[optimize]`: the energy-optimal profile search (§2.3 of Vanbecelaere et al. (2022)).

use ferrocam::profile::Direction;
use ferrocam::torque::LoadTorque;
use serde::Deserialize;

/// Which movements to optimize.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, serde::Serialize, clap::ValueEnum)]
#[serde(rename_all = "kebab-case")]
pub enum Directions {
    /// A → B only.
    Forward,
    /// B → A only.
    Backward,
    /// Both movements.
    Both,
}

/// `[optimize]` keys.
#[derive(Debug, Clone, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct OptimizeSection {
    /// Degree n of the Chebyshev profile, ≥ 5 (5 = cheb5, nothing free). Default 7.
    pub degree: usize,
    /// `"forward"`, `"backward"` or `"both"`. Default `"both"`.
    pub direction: Directions,
    /// Whether the objective includes the load torque T_l(θ) of eq. (9). Default `true`;
    /// `false` is eq. (10) of Vanbecelaere et al. (2022), which neglects it (no difference without T_l).
    pub include_load_torque: bool,
}

impl OptimizeSection {
    /// Whether the objective includes T_l, as the library's switch.
    #[must_use]
    pub fn load_torque(&self) -> LoadTorque {
        if self.include_load_torque {
            LoadTorque::Include
        } else {
            LoadTorque::Neglect
        }
    }
}

impl Directions {
    /// The library directions selected, forward first.
    #[must_use]
    pub fn selected(self) -> &'static [Direction] {
        match self {
            Self::Forward => &[Direction::Forward],
            Self::Backward => &[Direction::Backward],
            Self::Both => &[Direction::Forward, Direction::Backward],
        }
    }
}

impl Default for OptimizeSection {
    fn default() -> Self {
        Self {
            degree: 7,
            direction: Directions::Both,
            include_load_torque: true,
        }
    }
}
