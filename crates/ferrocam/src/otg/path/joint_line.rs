//! The axes of N one-axis moves on one straight line in joint space — the phase
//! synchronisation of Bäckström (2014), §1.2: every axis as slow as the slowest, so that
//! all arrive together — as path constraints for the core.
//!
//! With q_i(s) = q_i0 + s Δ_i, s ∈ [0, 1], axis i's model J_i(q) q̈ + ½ J_i'(q) q̇² + T_l,i(q)
//! = G_i τ_i (J_i the input's constant inertia plus its load's) gives q̇ = Δ_i ṡ,
//! q̈ = Δ_i s̈ and so τ_i = a_i s̈ + b_i ṡ² + c_i with a_i = J_i Δ_i / G_i,
//! b_i = ½ J_i' Δ_i² / G_i, c_i = T_l,i / G_i, and the axis speed d_i ṡ with d_i = Δ_i.

use super::model::{PathDynamics, PathLimit, PathRow};
use crate::load::Load;
use crate::otg::{Input, Mode, OtgError};

/// N one-axis moves on a line in joint space, as the constraints of a path s ∈ [0, 1].
#[derive(Debug, Clone, Copy)]
pub struct JointLine<'a, L: Load, const N: usize> {
    inputs: &'a [Input<L>; N],
}

/// The joint line of `inputs`: each a rest-to-rest move in continuous mode (start at rest
/// holding its load, target speed 0), validated as [`crate::otg::plan`] validates it. An
/// axis whose start and target coincide stays put (a = b = d = 0: only its holding torque
/// is checked). The torque-rate limit of an axis carries over as the rate limit of its
/// constraint.
///
/// # Errors
/// [`OtgError`] naming the first input's value that breaks its rule, or the mode.
pub fn joint_line<L: Load, const N: usize>(
    inputs: &[Input<L>; N],
) -> Result<JointLine<'_, L, N>, OtgError> {
    for input in inputs {
        input.validate()?;
        input.check_rest_to_rest()?;
        if input.mode != Mode::Continuous {
            return Err(crate::InvalidValue::new(
                "mode",
                "continuous for a joint line (sample time given)",
                f64::NAN,
            )
            .into());
        }
        crate::load::check_motion(
            &input.load,
            input.inertia,
            input.start.position,
            input.target.position,
        )?;
    }
    Ok(JointLine { inputs })
}

impl<'a, L: Load, const N: usize> JointLine<'a, L, N> {
    /// The error of the first axis whose load inertia is negative or whose total inertia
    /// is not positive at `s` (out of [`PathDynamics::rows`]: it is rare).
    #[cold]
    fn non_positive(&self, s: f64) -> OtgError {
        let (theta, jl, total) = self
            .inputs
            .iter()
            .map(|i| {
                let q = i.start.position + s * (i.target.position - i.start.position);
                let jl = i.load.inertia(q).0;
                (q, jl, i.inertia + jl)
            })
            .find(|&(_, jl, total)| jl < 0.0 || total <= 0.0)
            .unwrap_or((f64::NAN, f64::NAN, f64::NAN));
        crate::load::LoadError::NonPositiveInertia {
            theta,
            load_inertia: jl,
            total_inertia: total,
        }
        .into()
    }

    /// The joint line of `inputs` already validated as [`joint_line`] validates them, but
    /// for its sampled scan of each load along its move: instead, the rows refuse a load
    /// inertia that is negative or a total that is not positive wherever the core evaluates
    /// them.
    pub(crate) fn checked(inputs: &'a [Input<L>; N]) -> Self {
        Self { inputs }
    }

    /// Axis positions q_i(s) \[rad\].
    #[must_use]
    pub fn positions(&self, s: f64) -> [f64; N] {
        self.inputs
            .map_ref(|i| i.start.position + s * (i.target.position - i.start.position))
    }
}

/// `array.map` on a borrowed array.
trait MapRef<T, const N: usize> {
    fn map_ref<U>(&self, f: impl FnMut(&T) -> U) -> [U; N];
}

impl<T, const N: usize> MapRef<T, N> for [T; N] {
    fn map_ref<U>(&self, mut f: impl FnMut(&T) -> U) -> [U; N] {
        core::array::from_fn(|i| f(&self[i]))
    }
}

impl<L: Load, const N: usize> PathDynamics<N> for JointLine<'_, L, N> {
    type Error = OtgError;
    fn length(&self) -> f64 {
        1.0
    }
    fn limits(&self) -> [PathLimit; N] {
        self.inputs.map_ref(|i| PathLimit {
            torque: i.limits.torque,
            speed: i.limits.speed,
            torque_rate: i.limits.torque_rate,
        })
    }
    /// # Errors
    /// [`LoadError::NonPositiveInertia`](crate::load::LoadError::NonPositiveInertia) where an
    /// axis's load inertia is negative or its total inertia not positive.
    fn rows(&self, s: f64) -> Result<[PathRow; N], OtgError> {
        let mut physical = true;
        let rows = self.inputs.map_ref(|i| {
            let delta = i.target.position - i.start.position;
            let q = i.start.position + s * delta;
            let (jl, djl) = i.load.inertia(q);
            let total = i.inertia + jl;
            // (NaN passes here: the core names a coefficient that is not finite.)
            physical &= !(jl < 0.0 || total <= 0.0);
            PathRow {
                a: total * delta / i.gear,
                b: 0.5 * djl * delta * delta / i.gear,
                c: i.load.torque(q) / i.gear,
                d: delta,
            }
        });
        if physical {
            Ok(rows)
        } else {
            Err(self.non_positive(s))
        }
    }
    fn speeds(&self, _s: f64) -> Result<[f64; N], OtgError> {
        Ok(self
            .inputs
            .map_ref(|i| i.target.position - i.start.position))
    }
}
