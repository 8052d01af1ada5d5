use crate::load::Load;

/// A load that changes once during a run (a payload picked up, paper §5.2): `before` until
/// [`Payload::change`] is called, `after` from then on.
#[derive(Debug, Clone, PartialEq)]
pub struct Payload<L> {
    before: L,
    after: L,
    changed: bool,
}

impl<L: Load> Payload<L> {
    /// `before` now, `after` once changed.
    pub const fn new(before: L, after: L) -> Self {
        Self {
            before,
            after,
            changed: false,
        }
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
