use super::Load;
use crate::error::{InvalidValue, check_finite, check_non_negative, check_positive};
use crate::math::{asin, sin_cos, sqrt};
use core::f64::consts::PI;

/// Dimensions and masses of an offset slider-crank (the reference mechanism:
/// [`crate::reference::geometry`]).
///
/// The crank turns about the origin; the sledge is guided on the line y = `offset`. The
/// connecting rod has its centre of mass `rod_com` from the crank pin.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SliderCrankGeometry {
    /// Crank radius r \[m\].
    pub crank_radius: f64,
    /// Rod length l \[m\].
    pub rod_length: f64,
    /// Distance a of the rod's centre of mass from the crank pin \[m\].
    pub rod_com: f64,
    /// Rod mass m_c \[kg\].
    pub rod_mass: f64,
    /// Rod inertia about its centre of mass I_c [kg·m²].
    pub rod_inertia: f64,
    /// Sledge mass m_s \[kg\].
    pub sledge_mass: f64,
    /// Crank and coupling inertia about the crank pivot I_k [kg·m²].
    pub crank_inertia: f64,
    /// Offset e of the sledge guide from the crank pivot \[m\].
    pub offset: f64,
}

impl SliderCrankGeometry {
    /// Stroke Δθ = q_B − q_A \[rad\] between the two dead centres for these dimensions.
    #[must_use]
    pub fn stroke(&self) -> f64 {
        let (r, l, e) = (self.crank_radius, self.rod_length, self.offset);
        PI + asin(e / (l + r)) - asin(e / (l - r))
    }

    /// The offset e \[m\] that makes the dead-centre-to-dead-centre stroke equal `stroke`
    /// \[rad\] for crank radius `r` and rod length `l` \[m\] (bisection to machine precision).
    ///
    /// # Errors
    /// If `r`, `l` are not positive with l > r, or `stroke` is not in (0, π] rad (an offset
    /// only shortens the stroke below π).
    pub fn offset_for_stroke(r: f64, l: f64, stroke: f64) -> Result<f64, InvalidValue> {
        check_positive("crank_radius", "> 0 m", r)?;
        check_positive("rod_length", "> 0 m", l)?;
        if l <= r {
            return Err(InvalidValue::new("rod_length", "> crank_radius", l));
        }
        if !(stroke > 0.0 && stroke <= PI) {
            return Err(InvalidValue::new(
                "stroke",
                "in (0, π] rad for a slider-crank",
                stroke,
            ));
        }
        let stroke_of = |e: f64| PI + asin(e / (l + r)) - asin(e / (l - r));
        // The stroke falls monotonically from π at e = 0 as e grows toward l − r.
        let (mut lo, mut hi) = (0.0, l - r);
        for _ in 0..200 {
            let mid = 0.5 * (lo + hi);
            if stroke_of(mid) > stroke {
                lo = mid;
            } else {
                hi = mid;
            }
            if hi - lo <= f64::EPSILON * hi {
                break;
            }
        }
        Ok(0.5 * (lo + hi))
    }
}

/// An offset slider-crank seen from the motor on the crank (direct drive), over its stroke
/// from the folded dead centre A to the extended dead centre B (the reference mechanism:
/// [`crate::reference::load`]).
///
/// J_l(θ) = I_k + m_s x_s'² + m_c |G'|² + I_c β'² with ' = d/dq and θ = q − q_A; dJ_l/dθ is
/// analytic. With a gravity vector in the mechanism plane (mounted vertically), T_l(θ) is the
/// holding torque −g·(m_s p_s' + m_c G').
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SliderCrank {
    geometry: SliderCrankGeometry,
    gravity: [f64; 2],
    crank_angle_a: f64,
    /// 1/l [1/m].
    inv_rod_length: f64,
}

/// Positions and their first and second derivatives by the crank angle q.
struct Kinematics {
    beta_1: f64,
    beta_2: f64,
    sledge_1: f64,
    sledge_2: f64,
    com_1: [f64; 2],
    com_2: [f64; 2],
}

impl SliderCrank {
    /// A slider-crank with `gravity` [m/s²] in the mechanism frame (x along the guide, y
    /// across it); `[0.0, 0.0]` when the mechanism moves in a horizontal plane.
    ///
    /// # Errors
    /// If a dimension is not positive, a mass or inertia is negative, the rod is not longer
    /// than crank radius plus offset (the folded dead centre would not exist), the rod's
    /// centre of mass is off the rod, or gravity is not finite.
    pub fn new(geometry: SliderCrankGeometry, gravity: [f64; 2]) -> Result<Self, InvalidValue> {
        let g = &geometry;
        check_positive("crank_radius", "> 0 m", g.crank_radius)?;
        check_positive("rod_length", "> 0 m", g.rod_length)?;
        check_finite("offset", g.offset)?;
        if g.rod_length <= g.crank_radius + g.offset.abs() {
            return Err(InvalidValue::new(
                "rod_length",
                "> crank_radius + |offset| m",
                g.rod_length,
            ));
        }
        if !(0.0..=g.rod_length).contains(&g.rod_com) {
            return Err(InvalidValue::new(
                "rod_com",
                "in [0, rod_length] m",
                g.rod_com,
            ));
        }
        check_non_negative("rod_mass", ">= 0 kg", g.rod_mass)?;
        check_non_negative("rod_inertia", ">= 0 kg·m²", g.rod_inertia)?;
        check_non_negative("sledge_mass", ">= 0 kg", g.sledge_mass)?;
        check_non_negative("crank_inertia", ">= 0 kg·m²", g.crank_inertia)?;
        check_finite("gravity x", gravity[0])?;
        check_finite("gravity y", gravity[1])?;
        let crank_angle_a = PI + asin(g.offset / (g.rod_length - g.crank_radius));
        Ok(Self {
            geometry,
            gravity,
            crank_angle_a,
            inv_rod_length: 1.0 / g.rod_length,
        })
    }

    /// The geometry.
    #[must_use]
    pub fn geometry(&self) -> &SliderCrankGeometry {
        &self.geometry
    }

    /// Stroke Δθ \[rad\] from dead centre A to dead centre B.
    #[must_use]
    pub fn stroke(&self) -> f64 {
        self.geometry.stroke()
    }

    /// Crank angle q_A \[rad\] at position A (θ = 0).
    #[must_use]
    pub fn crank_angle_a(&self) -> f64 {
        self.crank_angle_a
    }

    /// Sledge position x_s \[m\] at motor angle `theta` \[rad\].
    #[must_use]
    pub fn sledge_position(&self, theta: f64) -> f64 {
        let g = &self.geometry;
        let (sq, cq) = sin_cos(theta + self.crank_angle_a);
        let sin_beta = (g.offset - g.crank_radius * sq) * self.inv_rod_length;
        g.crank_radius * cq + g.rod_length * sqrt(1.0 - sin_beta * sin_beta)
    }

    #[inline(always)]
    fn kinematics(&self, theta: f64) -> Kinematics {
        let g = &self.geometry;
        let (l, a) = (g.rod_length, g.rod_com);
        let (sq, cq) = sin_cos(theta + self.crank_angle_a);
        let (rs, rc) = (g.crank_radius * sq, g.crank_radius * cq);
        // l sin β = e − r sin q; the rod never passes vertical, so cos β > 0.
        let sb = (g.offset - rs) * self.inv_rod_length;
        let cb = sqrt(1.0 - sb * sb);
        let (lsb, lcb, asb, acb) = (l * sb, l * cb, a * sb, a * cb);
        // β' = −r cos q/(l cos β), β'' = (r sin q + l sin β β'²)/(l cos β).
        let inv_lcb = 1.0 / lcb;
        let beta_1 = -rc * inv_lcb;
        let beta_1_sq = beta_1 * beta_1;
        let beta_2 = (rs + lsb * beta_1_sq) * inv_lcb;
        let sledge_1 = -rs - lsb * beta_1;
        let sledge_2 = -rc - lcb * beta_1_sq - lsb * beta_2;
        let com_1 = [-rs - asb * beta_1, rc + acb * beta_1];
        let com_2 = [
            -rc - acb * beta_1_sq - asb * beta_2,
            -rs - asb * beta_1_sq + acb * beta_2,
        ];
        Kinematics {
            beta_1,
            beta_2,
            sledge_1,
            sledge_2,
            com_1,
            com_2,
        }
    }

    /// J_l and dJ_l/dθ from the kinematics at a position.
    fn inertia_from(&self, k: &Kinematics) -> (f64, f64) {
        let g = &self.geometry;
        let com_sq = k.com_1[0] * k.com_1[0] + k.com_1[1] * k.com_1[1];
        let com_dot = k.com_1[0] * k.com_2[0] + k.com_1[1] * k.com_2[1];
        let j = g.crank_inertia
            + g.sledge_mass * k.sledge_1 * k.sledge_1
            + g.rod_mass * com_sq
            + g.rod_inertia * k.beta_1 * k.beta_1;
        let dj = 2.0
            * (g.sledge_mass * k.sledge_1 * k.sledge_2
                + g.rod_mass * com_dot
                + g.rod_inertia * k.beta_1 * k.beta_2);
        (j, dj)
    }

    /// Whether gravity acts in the mechanism plane (else T_l = 0).
    fn has_gravity(&self) -> bool {
        let [gx, gy] = self.gravity;
        gx != 0.0 || gy != 0.0
    }

    /// T_l from the kinematics at a position (with gravity).
    fn torque_from(&self, k: &Kinematics) -> f64 {
        let [gx, gy] = self.gravity;
        let g = &self.geometry;
        -(gx * (g.sledge_mass * k.sledge_1 + g.rod_mass * k.com_1[0])
            + gy * g.rod_mass * k.com_1[1])
    }
}

impl Load for SliderCrank {
    fn inertia(&self, theta: f64) -> (f64, f64) {
        self.inertia_from(&self.kinematics(theta))
    }

    fn torque(&self, theta: f64) -> f64 {
        if self.has_gravity() {
            self.torque_from(&self.kinematics(theta))
        } else {
            0.0
        }
    }

    /// One evaluation of the kinematics (one sine and cosine) for both.
    fn inertia_and_torque(&self, theta: f64) -> (f64, f64, f64) {
        let k = self.kinematics(theta);
        let (j, dj) = self.inertia_from(&k);
        let torque = if self.has_gravity() {
            self.torque_from(&k)
        } else {
            0.0
        };
        (j, dj, torque)
    }

    fn domain(&self) -> Option<(f64, f64)> {
        Some((0.0, self.stroke()))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::math::{cos, sin};
    use crate::reference;

    #[test]
    fn slope_matches_central_differences() {
        let crank = reference::load();
        let h = 1e-6;
        for i in 0..=40 {
            let theta = crank.stroke() * i as f64 / 40.0;
            let (_, dj) = crank.inertia(theta);
            let fd = (crank.inertia(theta + h).0 - crank.inertia(theta - h).0) / (2.0 * h);
            assert!((dj - fd).abs() < 1e-8, "theta {theta}: {dj} vs {fd}");
        }
    }

    #[test]
    fn inertia_is_the_kinetic_energy_of_the_parts() {
        // ½ J_l q̇² must equal the kinetic energy computed from finite-difference velocities.
        let crank = reference::load();
        let g = *crank.geometry();
        let pos = |theta: f64| {
            let q = theta + crank.crank_angle_a();
            let pin = [g.crank_radius * cos(q), g.crank_radius * sin(q)];
            let beta = asin((g.offset - g.crank_radius * sin(q)) / g.rod_length);
            let com = [
                pin[0] + g.rod_com * cos(beta),
                pin[1] + g.rod_com * sin(beta),
            ];
            (crank.sledge_position(theta), com, beta)
        };
        let h = 1e-6;
        for theta in [0.3, 1.0, 1.7, 2.5] {
            let (s0, c0, b0) = pos(theta - h);
            let (s1, c1, b1) = pos(theta + h);
            let v = |a: f64, b: f64| (b - a) / (2.0 * h);
            let energy = g.crank_inertia
                + g.sledge_mass * v(s0, s1).powi(2)
                + g.rod_mass * (v(c0[0], c1[0]).powi(2) + v(c0[1], c1[1]).powi(2))
                + g.rod_inertia * v(b0, b1).powi(2);
            assert!((crank.inertia(theta).0 - energy).abs() < 1e-9);
        }
    }

    #[test]
    fn gravity_torque_is_the_slope_of_the_potential_energy() {
        let vertical = SliderCrank::new(*reference::load().geometry(), [-9.81, 0.0]).unwrap();
        let g = *vertical.geometry();
        let potential = |theta: f64| {
            let q = theta + vertical.crank_angle_a();
            let beta = asin((g.offset - g.crank_radius * sin(q)) / g.rod_length);
            let com_x = g.crank_radius * cos(q) + g.rod_com * cos(beta);
            9.81 * (g.sledge_mass * vertical.sledge_position(theta) + g.rod_mass * com_x)
        };
        let h = 1e-6;
        for theta in [0.1, 0.9, 1.6, 2.9] {
            let fd = (potential(theta + h) - potential(theta - h)) / (2.0 * h);
            assert!((vertical.torque(theta) - fd).abs() < 1e-7);
        }
        assert_eq!(reference::load().torque(1.0), 0.0);
    }

    /// The combined evaluation is the separate ones, horizontal and vertical.
    #[test]
    fn inertia_and_torque_is_inertia_then_torque() {
        let horizontal = reference::load();
        let vertical = SliderCrank::new(*horizontal.geometry(), [-9.81, 0.0]).unwrap();
        for crank in [horizontal, vertical] {
            for i in 0..=200 {
                crate::load::assert_combined_is_separate(
                    &crank,
                    crank.stroke() * f64::from(i) / 200.0,
                );
            }
        }
    }

    #[test]
    fn rejects_impossible_geometry() {
        let mut g = *reference::load().geometry();
        g.rod_length = 0.09;
        assert!(SliderCrank::new(g, [0.0; 2]).is_err());
        let mut g = *reference::load().geometry();
        g.sledge_mass = -1.0;
        assert!(SliderCrank::new(g, [0.0; 2]).is_err());
        assert!(SliderCrankGeometry::offset_for_stroke(0.05, 0.22, 3.5).is_err());
    }
}
