//! `[load]`: what the axis drives, selected by `kind`.
//!
//! | kind | keys |
//! |---|---|
//! | `reference` (default) | none: the built-in reference slider-crank |
//! | `table` | `path`: CSV `theta_deg,inertia_kgm2[,load_torque_nm]`, relative to the config |
//! | `polynomial` | `coefficients`: J_l(φ) = Σ a_i φ^i [kg·m²], φ = 2θ/Δθ − 1 |
//! | `constant` | `inertia` [kg·m²], `torque` [N·m] (default 0) |
//! | `slider-crank` | geometry, masses, `offset`, `gravity` (defaults: the reference) |

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, anyhow};
use ferrocam::load::{
    ConstantLoad, Load, LoadError, PolynomialLoad, SliderCrank, SliderCrankGeometry, check_motion,
};
use ferrocam::machine::{Axis, CycleTimes};
use ferrocam::reference;
use serde::Deserialize;

/// The `[load]` section: one variant per `kind`.
#[derive(Debug, Clone, Deserialize, serde::Serialize)]
#[serde(tag = "kind", rename_all = "kebab-case", deny_unknown_fields)]
pub enum LoadSection {
    /// The built-in reference slider-crank, mounted horizontally (the built-in reference mechanism). A struct
    /// variant without fields, so that serde rejects any other key beside `kind`.
    Reference {},
    /// A table exported from CAD or a multibody tool, spline-interpolated.
    Table {
        /// CSV file with header `theta_deg,inertia_kgm2[,load_torque_nm]`: θ is the motor
        /// angle from A [°], J_l the load inertia reflected to the motor [kg·m²] (without
        /// the rotor), T_l the holding torque [N·m]. Relative to the config file.
        path: PathBuf,
    },
    /// A power series in the scaled position φ = 2θ/Δθ − 1 over the stroke (the form the
    /// on-line estimator fits, eq. 24–25 of Vanbecelaere et al. (2022)).
    Polynomial {
        /// a_0, a_1, ... of J_l(φ) = Σ a_i φ^i [kg·m²], at most 16.
        coefficients: Vec<f64>,
    },
    /// A position-independent load.
    Constant {
        /// J_l [kg·m²], ≥ 0.
        inertia: f64,
        /// Constant load torque T_l [N·m]. Default 0.
        #[serde(default)]
        torque: f64,
    },
    /// An offset slider-crank on the motor shaft (direct drive), stroke from the folded to
    /// the extended dead centre.
    SliderCrank(SliderCrankSection),
}

/// `kind = "slider-crank"` keys; each defaults to the reference mechanism (the built-in reference mechanism).
#[derive(Debug, Clone, Deserialize, serde::Serialize)]
#[serde(deny_unknown_fields, default)]
pub struct SliderCrankSection {
    /// Crank radius r \[m\]. Default 0.05.
    pub crank_radius: f64,
    /// Rod length l \[m\]. Default 0.22.
    pub rod_length: f64,
    /// Distance of the rod's centre of mass from the crank pin \[m\]. Default 0.11.
    pub rod_com: f64,
    /// Rod mass \[kg\]. Default 0.3.
    pub rod_mass: f64,
    /// Rod inertia about its centre of mass [kg·m²]. Default 0.00121.
    pub rod_inertia: f64,
    /// Sledge mass \[kg\]. Default 2.264.
    pub sledge_mass: f64,
    /// Crank and coupling inertia about the pivot [kg·m²]. Default 0.001134.
    pub crank_inertia: f64,
    /// Offset e of the sledge guide from the crank pivot \[m\]. Default: the offset that makes
    /// the dead-centre-to-dead-centre stroke equal `[cycle] stroke_deg`.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub offset: Option<f64>,
    /// Gravity [m/s²] in the mechanism frame (x along the guide, y across it). Default
    /// `[0.0, 0.0]` (horizontal mounting); a vertical guide with the sledge above the crank
    /// is `[-9.81, 0.0]`.
    pub gravity: [f64; 2],
}

impl Default for SliderCrankSection {
    fn default() -> Self {
        let g = reference::geometry();
        Self {
            crank_radius: g.crank_radius,
            rod_length: g.rod_length,
            rod_com: g.rod_com,
            rod_mass: g.rod_mass,
            rod_inertia: g.rod_inertia,
            sledge_mass: g.sledge_mass,
            crank_inertia: g.crank_inertia,
            offset: None,
            gravity: [0.0, 0.0],
        }
    }
}

impl Default for LoadSection {
    fn default() -> Self {
        Self::Reference {}
    }
}

impl SliderCrankSection {
    fn to_load(&self, stroke: f64) -> Result<SliderCrank> {
        let offset = match self.offset {
            Some(e) => e,
            None => {
                SliderCrankGeometry::offset_for_stroke(self.crank_radius, self.rod_length, stroke)
                    .context("deriving `offset` from [cycle] stroke_deg")?
            }
        };
        let geometry = SliderCrankGeometry {
            crank_radius: self.crank_radius,
            rod_length: self.rod_length,
            rod_com: self.rod_com,
            rod_mass: self.rod_mass,
            rod_inertia: self.rod_inertia,
            sledge_mass: self.sledge_mass,
            crank_inertia: self.crank_inertia,
            offset,
        };
        Ok(SliderCrank::new(geometry, self.gravity)?)
    }
}

impl LoadSection {
    /// Builds the load and checks it over the stroke `[0, cycle.stroke]` with the rotor
    /// inertia of `axis`; `base_dir` resolves a table's relative path.
    ///
    /// # Errors
    /// An invalid key, an unreadable or invalid table (naming file and line), or a load
    /// that leaves its domain or has J_r + J_l ≤ 0 somewhere on the stroke (naming θ in °).
    pub fn build(&self, base_dir: &Path, cycle: &CycleTimes, axis: &Axis) -> Result<Box<dyn Load>> {
        let stroke = cycle.stroke;
        let (load, what) = self.instantiate(base_dir, stroke)?;
        check_motion(&load, axis.rotor_inertia, 0.0, stroke)
            .map_err(|err| describe_motion_error(&err, stroke))
            .with_context(|| what)?;
        Ok(load)
    }

    /// Builds the load without checking it over a motion (callers that move elsewhere than
    /// over `[0, stroke]` check their own motion), and how messages name it. `stroke`
    /// scales the polynomial's φ and fixes the slider-crank's offset.
    ///
    /// # Errors
    /// An invalid key or an unreadable or invalid table (naming file and line).
    pub fn instantiate(&self, base_dir: &Path, stroke: f64) -> Result<(Box<dyn Load>, String)> {
        Ok(match self {
            Self::Reference {} => (Box::new(reference::load()), "the reference load".into()),
            Self::Table { path } => {
                let path = base_dir.join(path);
                let table = super::table::read(&path)?;
                (Box::new(table), format!("load table {}", path.display()))
            }
            Self::Polynomial { coefficients } => {
                let load =
                    PolynomialLoad::new(coefficients, stroke).context("key `coefficients`")?;
                (Box::new(load), "the polynomial load".into())
            }
            Self::Constant { inertia, torque } => {
                let load = ConstantLoad::new(*inertia)
                    .context("key `inertia`")?
                    .with_torque(*torque)
                    .context("key `torque`")?;
                (Box::new(load), "the constant load".into())
            }
            Self::SliderCrank(section) => (
                Box::new(section.to_load(stroke)?),
                "the slider-crank".into(),
            ),
        })
    }
}

/// [`check_motion`]'s error in the user's units (degrees), naming the config keys involved.
fn describe_motion_error(err: &LoadError, stroke: f64) -> anyhow::Error {
    let deg = |rad: f64| rad * 180.0 / PI;
    match *err {
        LoadError::OutsideDomain {
            domain_from,
            domain_to,
            ..
        } => anyhow!(
            "it covers theta = {:.4}° to {:.4}° but the stroke ([cycle] stroke_deg) runs from 0° to {:.4}°",
            deg(domain_from),
            deg(domain_to),
            deg(stroke)
        ),
        LoadError::NonPositiveInertia {
            theta,
            load_inertia,
            total_inertia,
        } => anyhow!(
            "the load inertia must be >= 0 and J_r + J_l > 0 on the whole stroke; at theta = {:.4}° \
             J_l = {load_inertia} kg·m² (J_r + J_l = {} kg·m², J_r from [axis] rotor_inertia)",
            deg(theta),
            // The sum's binary rounding (…0000000005) is noise: 1e-12 kg·m² is far below
            // any inertia a user states.
            (total_inertia * 1e12).round() / 1e12
        ),
        LoadError::NotFinite { theta } => {
            anyhow!("the load is not finite at theta = {:.4}°", deg(theta))
        }
        ref other => anyhow!("{other}"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn build(section: &LoadSection) -> Result<Box<dyn Load>> {
        section.build(Path::new("."), &reference::cycle(), &reference::axis())
    }

    #[test]
    fn default_slider_crank_is_the_reference() {
        let load = build(&LoadSection::SliderCrank(SliderCrankSection::default())).unwrap();
        let reference = reference::load();
        for i in 0..=20 {
            let theta = reference::STROKE * f64::from(i) / 20.0;
            let (a, b) = (load.inertia(theta), reference.inertia(theta));
            // The offset is derived by the same bisection: identical to the last bits.
            assert!((a.0 - b.0).abs() < 1e-15 && (a.1 - b.1).abs() < 1e-13);
        }
    }

    #[test]
    fn negative_inertia_on_the_stroke_names_the_angle() {
        // J_l(φ) = 0.001 φ: negative on the first half of the stroke, J_r = 0.0032 does
        // not save it from going negative (the load inertia itself must be ≥ 0).
        let Err(err) = build(&LoadSection::Polynomial {
            coefficients: vec![0.0, 0.001],
        }) else {
            panic!("a negative inertia was accepted");
        };
        let msg = format!("{err:#}");
        assert!(msg.contains("theta = 0.0000°"), "{msg}");
    }
}
