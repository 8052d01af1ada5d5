//! `[cycle]`: the point-to-point cycle A → B → A (§2.2, Fig. 5 of Vanbecelaere et al. (2022)).

use ferrocam::error::{check_at_least, check_at_most, check_positive};
use ferrocam::machine::CycleTimes;
use ferrocam::reference;
use serde::Deserialize;

/// `[cycle]` keys; defaults are the reference cycle (the built-in reference mechanism).
#[derive(Debug, Clone, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct CycleSection {
    /// Stroke Δθ from A to B, motor angle [°]. Default 173.8.
    pub stroke_deg: f64,
    /// Forward movement time A → B \[s\]. Default 0.07375.
    pub t_ab: f64,
    /// Rest in B \[s\]. Default 0.09375.
    pub t_b: f64,
    /// Backward movement time B → A \[s\]. Default 0.0575.
    pub t_ba: f64,
    /// Rest in A \[s\]. Default 0.075.
    pub t_a: f64,
}

impl Default for CycleSection {
    fn default() -> Self {
        let c = reference::cycle();
        Self {
            stroke_deg: c.stroke.to_degrees(),
            t_ab: c.t_ab,
            t_b: c.t_b,
            t_ba: c.t_ba,
            t_a: c.t_a,
        }
    }
}

impl CycleSection {
    /// The validated cycle in SI units.
    ///
    /// # Errors
    /// The first key that is not finite or out of range (stroke and movement times > 0,
    /// rests ≥ 0), named as in the file.
    pub fn to_cycle(&self) -> Result<CycleTimes, ferrocam::InvalidValue> {
        // Checked in degrees here so that the message quotes the value as written.
        check_positive("stroke_deg", "> 0°", self.stroke_deg)?;
        check_at_least("stroke_deg", ">= 1e-4°", self.stroke_deg, 1e-4)?;
        check_at_most("stroke_deg", "<= 1e6°", self.stroke_deg, 1e6)?;
        let cycle = CycleTimes {
            stroke: self.stroke_deg.to_radians(),
            t_ab: self.t_ab,
            t_b: self.t_b,
            t_ba: self.t_ba,
            t_a: self.t_a,
        };
        cycle.validate()?;
        Ok(cycle)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_the_reference_cycle() {
        let c = CycleSection::default().to_cycle().unwrap();
        let r = reference::cycle();
        assert!((c.stroke - r.stroke).abs() < 1e-15);
        assert_eq!(
            (c.t_ab, c.t_b, c.t_ba, c.t_a),
            (r.t_ab, r.t_b, r.t_ba, r.t_a)
        );
    }

    #[test]
    fn names_the_bad_key() {
        let mut c = CycleSection {
            stroke_deg: 0.0,
            ..CycleSection::default()
        };
        assert_eq!(c.to_cycle().unwrap_err().name, "stroke_deg");
        c.stroke_deg = 90.0;
        c.t_ba = f64::INFINITY;
        assert_eq!(c.to_cycle().unwrap_err().name, "t_ba");
    }
}
