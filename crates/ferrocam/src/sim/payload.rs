use crate::load::{Load, LoadError, check_motion};

/// A load that changes once during a run (a payload picked up, Vanbecelaere et al. 2022, §5.2): `before` until
/// [`Payload::change`] is called, `after` from then on.
#[derive(Debug, Clone, PartialEq)]
pub struct Payload<L> {
    before: L,
    after: L,
    changed: bool,
}

impl<L: Load> Payload<L> {
    /// `before` now, `after` once changed; both are checked for a motion over
    /// [0, `stroke`] \[rad\] with rotor inertia `rotor_inertia` [kg·m²]
    /// ([`check_motion`]), so the change cannot make the plant's inertia invalid.
    ///
    /// # Errors
    /// [`LoadError`] of the first load that cannot carry the motion.
    pub fn new(before: L, after: L, rotor_inertia: f64, stroke: f64) -> Result<Self, LoadError> {
        check_motion(&before, rotor_inertia, 0.0, stroke)?;
        check_motion(&after, rotor_inertia, 0.0, stroke)?;
        Ok(Self {
            before,
            after,
            changed: false,
        })
    }

    /// Switches to the second load.
    pub fn change(&mut self) {
        self.changed = true;
    }

    /// True once changed.
    #[must_use]
    pub fn is_changed(&self) -> bool {
        self.changed
    }

    fn current(&self) -> &L {
        if self.changed {
            &self.after
        } else {
            &self.before
        }
    }
}

impl<L: Load> Load for Payload<L> {
    fn inertia(&self, theta: f64) -> (f64, f64) {
        self.current().inertia(theta)
    }
    fn torque(&self, theta: f64) -> f64 {
        self.current().torque(theta)
    }
    fn domain(&self) -> Option<(f64, f64)> {
        // The narrower of the two, so that a motion checked before the change also fits
        // after it.
        match (self.before.domain(), self.after.domain()) {
            (Some((a0, a1)), Some((b0, b1))) => Some((a0.max(b0), a1.min(b1))),
            (a, None) => a,
            (None, b) => b,
        }
    }
}
