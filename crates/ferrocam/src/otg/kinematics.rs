//! The axis in kinematic variables: acceleration a = (G τ − T_l)/J, jerk j = G u/J.
//!
//! With constant dynamics the axis of SPEC §5 is a pure triple integrator in these variables,
//! so both modes work on [`Kstate`] and [`Kin`] and convert at the edges.

/// Kinematic limits: a_lo < 0 < a_hi, v_lo < 0 < v_hi, jerk in [−j_dn, j_up].
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Kin {
    pub a_hi: f64,
    pub a_lo: f64,
    pub j_up: f64,
    /// Magnitude of the smallest jerk (> 0).
    pub j_dn: f64,
    pub v_hi: f64,
    pub v_lo: f64,
}

impl Kin {
    /// The limits seen in the mirrored frame (p, v, a) → (−p, −v, −a): the "down" direction
    /// of the thesis (u_pmin, Appendix 7.2) becomes the "up" direction (u_pmax, §2.6).
    pub fn mirrored(&self) -> Self {
        Self {
            a_hi: -self.a_lo,
            a_lo: -self.a_hi,
            j_up: self.j_dn,
            j_dn: self.j_up,
            v_hi: -self.v_lo,
            v_lo: -self.v_hi,
        }
    }
}

/// Kinematic state: position p [rad], velocity v [rad/s], acceleration a [rad/s²].
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(crate) struct Kstate {
    pub p: f64,
    pub v: f64,
    pub a: f64,
}

impl Kstate {
    /// The state after `t` [s] of constant jerk `j` [rad/s³] (exact).
    #[inline]
    pub fn advance(&self, j: f64, t: f64) -> Self {
        Self {
            p: self.p + t * (self.v + t * (self.a / 2.0 + t * j / 6.0)),
            v: self.v + t * (self.a + t * j / 2.0),
            a: self.a + t * j,
        }
    }

    /// The state in the mirrored frame.
    #[inline]
    pub fn neg(&self) -> Self {
        Self {
            p: -self.p,
            v: -self.v,
            a: -self.a,
        }
    }
}
