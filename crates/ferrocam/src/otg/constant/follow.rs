//! The deadbeat follow check (Bäckström 2014, §2.9–§2.10, §3.7; reference in
//! [`crate::otg`]): a plant starting in the first
//! sample's state follows the trajectory under deadbeat state feedback (all closed-loop
//! poles at zero) with the trajectory's torque rate as feed-forward. A trajectory that is
//! exact on the sampled dynamics is followed without error; a jump between samples shows
//! up as a tracking error that the deadbeat controller removes within three samples, and
//! as the limit violations that removing it costs.

use super::axis::OtgAxis;
use super::kinematics::Kstate;
use crate::otg::Sample;

/// What following a trajectory with the deadbeat controller gave.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct FollowReport {
    /// Largest limit violation of the followed plant (torque rate, torque, speed at and
    /// between the samples), each relative to the limit it broke; 0 if all stay within.
    pub max_violation: f64,
    /// Largest position error of the plant against the trajectory \[rad\].
    pub max_position_error: f64,
    /// Largest of the plant's final position \[rad\], speed [rad/s] and torque [N·m]
    /// deviation from the last sample, three samples after the end.
    pub final_error: f64,
}

/// Relative amount by which `value` leaves [`min`, `max`], 0 inside.
fn violation(value: f64, min: f64, max: f64) -> f64 {
    crate::otg::Bounds { min, max }.violation(value)
}

/// Largest violation of the limits of `axis` by the state `x` held with jerk `j` for one
/// sample of `h` [s] (torque rate, torque and speed at the sample, and the speed's
/// extremum inside the sample, where the acceleration crosses zero), each relative to the
/// limit it broke; 0 if all lie within.
fn sample_violation(axis: &OtgAxis, x: &Kstate, j: f64, h: f64) -> f64 {
    let l = axis.limits();
    let speed = |v: f64| violation(v, l.speed_min, l.speed_max);
    violation(axis.torque_rate(j), l.torque_rate_min, l.torque_rate_max)
        .max(violation(axis.torque(x.a), l.torque_min, l.torque_max))
        .max(speed(x.v))
        .max(x.inner_speed(j, h).map_or(0.0, speed))
}

/// The kinematic state of a sample.
fn kin(axis: &OtgAxis, s: &Sample) -> Kstate {
    Kstate {
        p: s.position,
        v: s.speed,
        a: axis.acceleration(s.torque),
    }
}

/// Largest limit violation of `samples` themselves (torque rate, torque, speed, and the
/// speed between the samples: its extremum inside a sample, where the torque passes the
/// holding torque), each relative to the limit it broke; 0 if all lie within.
#[must_use]
pub fn limit_violation(axis: &OtgAxis, samples: &[Sample]) -> f64 {
    let h = axis.sample_time();
    samples.iter().fold(0.0, |worst: f64, s| {
        let j = axis.jerk(s.torque_rate);
        worst.max(sample_violation(axis, &kin(axis, s), j, h))
    })
}

/// Deadbeat gain for the sampled triple integrator in (a, v, p) with jerk input, by
/// Ackermann's formula L = [0 0 1] W⁻¹ A³ with W = [B, AB, A²B] (worked out by hand).
fn deadbeat_gain(h: f64) -> [f64; 3] {
    [11.0 / (6.0 * h), 2.0 / (h * h), 1.0 / (h * h * h)]
}

/// Follows `samples` of a trajectory for `axis` with the deadbeat controller and reports
/// the largest limit violation and tracking errors. Allocation-free.
///
/// ```
/// use ferrocam::load::ConstantLoad;
/// use ferrocam::otg::{AxisState, Input, Limits, Mode, OtgAxis, OtgTarget, follow_deadbeat, plan};
/// // The axis of `OtgAxis::reference`: J = 0.1 kg·m², G = 33, |u| ≤ 100 N·m/s,
/// // |τ| ≤ 0.5 N·m, |ω| ≤ 2 rad/s, h = 0.4 ms.
/// let input = Input {
///     load: ConstantLoad::new(0.1)?,
///     inertia: 0.0,
///     gear: 33.0,
///     start: AxisState::default(),
///     target: OtgTarget { position: 0.03, speed: 0.0 },
///     limits: Limits::symmetric(Some(100.0), 0.5, 2.0),
///     mode: Mode::Sampled { sample_time: 4e-4 },
/// };
/// let samples = plan(&input)?.samples(4e-4)?;
/// let report = follow_deadbeat(&OtgAxis::reference(), &samples);
/// assert!(report.max_violation < 1e-9 && report.max_position_error < 1e-12);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[must_use]
pub fn follow_deadbeat(axis: &OtgAxis, samples: &[Sample]) -> FollowReport {
    let Some(first) = samples.first() else {
        return FollowReport::default();
    };
    let h = axis.sample_time();
    let gain = deadbeat_gain(h);
    let kin = |s: &Sample| kin(axis, s);
    let last = samples[samples.len() - 1];
    let mut x = kin(first);
    let mut report = FollowReport::default();
    // Three samples beyond the end: the reference rests at the last sample's motion.
    for k in 0..samples.len() + 3 {
        let (reference, feed) = match samples.get(k) {
            Some(s) => (kin(s), s.torque_rate),
            None => (
                kin(&last).advance(0.0, (k + 1 - samples.len()) as f64 * h),
                0.0,
            ),
        };
        let j_ff = axis.gear() * feed / axis.inertia();
        let e = [reference.a - x.a, reference.v - x.v, reference.p - x.p];
        let j = j_ff + gain[0] * e[0] + gain[1] * e[1] + gain[2] * e[2];
        let torque = axis.torque(x.a);
        report.max_position_error = report.max_position_error.max(e[2].abs());
        report.max_violation = report.max_violation.max(sample_violation(axis, &x, j, h));
        if k + 1 == samples.len() + 3 {
            let end = kin(&last).advance(0.0, 3.0 * h);
            report.final_error = (x.p - end.p)
                .abs()
                .max((x.v - end.v).abs())
                .max((torque - last.torque).abs());
        }
        if k + 1 < samples.len() + 3 {
            x = x.advance(j, h);
        }
    }
    report
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A − B L is nilpotent: any error dies in three samples (poles at zero, §2.10).
    #[test]
    fn gain_is_deadbeat() {
        let h = 4e-4;
        let g = deadbeat_gain(h);
        let mut e = Kstate {
            p: 1e-3,
            v: -0.2,
            a: 3.0,
        };
        for _ in 0..3 {
            let j = -(g[0] * e.a + g[1] * e.v + g[2] * e.p);
            e = e.advance(j, h);
        }
        assert!(
            e.p.abs() < 1e-15 && e.v.abs() < 1e-12 && e.a.abs() < 1e-8,
            "{e:?}"
        );
    }

    /// A jump in a trajectory (here: one torque sample raised by 0.05 N·m, as an inexact
    /// patch would leave) shows up as a tracking error and a limit violation.
    #[test]
    fn detects_a_jump() {
        use crate::otg::{AxisState, OtgTarget, SampledTrajectory};
        let axis = OtgAxis::reference();
        let target = OtgTarget {
            position: 0.03,
            speed: 0.0,
        };
        let traj = SampledTrajectory::new(&axis, &AxisState::default(), &target).unwrap();
        let clean = follow_deadbeat(&axis, traj.samples());
        // Rounding only: the trajectory runs on its limits.
        assert!(
            clean.max_violation < 1e-12 && clean.max_position_error < 1e-15,
            "{clean:?}"
        );
        let mut samples = traj.samples().to_vec();
        samples[40].torque += 0.05;
        let jumped = follow_deadbeat(&axis, &samples);
        assert!(jumped.max_violation > 0.1, "{jumped:?}");
        assert!(jumped.max_position_error > 1e-9, "{jumped:?}");
        assert!(jumped.final_error < 1e-12, "{jumped:?}");
    }
}
