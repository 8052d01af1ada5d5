//! The sampled mode under varying dynamics (issue 7): one sample per sample time h of the
//! jerk-limited rest-to-rest move of J(θ) θ̈ + ½ J'(θ) θ̇² + T_l(θ) = G τ, τ̇ = u (SPEC §5–§6),
//! with u constant within each sample (the thesis's zero-order hold, §2.10) and the state
//! advanced by integrating the true model over the sample (adaptive Dormand–Prince,
//! relative tolerance 1e-10).
//!
//! The constant-dynamics closed forms of [`SampledTrajectory`](super::SampledTrajectory)
//! (exact sample, eq. 3.12) do not carry over, so the construction starts from the
//! continuous plan of [`VaryingJerkTrajectory`] and keeps its phase structure: the torque
//! rises at u_max to τ_max and holds it until the switch t₁, falls at u_min to τ_min and
//! holds it for the rest of the brake length s, then rises in a straight line to the
//! holding torque T_l(θ_f)/G exactly at the last sample N h (N ≥ ⌈T/h⌉). The sampled torque
//! is that profile at the sample instants and linear in between, so every sample's u is
//! the mean rate of the profile over the sample and torque and torque rate stay within
//! their limits by construction. The two free parameters (t₁, s) are solved by a damped
//! Newton method with a finite-difference Jacobian on the true model so that the last
//! sample lands on θ_f at rest; when no solution with a final ramp within the torque-rate
//! limit exists on N samples, N + 1 is tried (up to [`EXTRA_SAMPLES`] more).
//!
//! Plans that cruise at the speed limit are not constructed ([`OtgError::SampledCruise`]):
//! the torque that holds ω_max is not linear in time, so a sampled cruise would have to run
//! slightly below the limit, which is not implemented.

use alloc::vec::Vec;

use super::axis::OtgError;
use super::sampled::Sample;
use super::varying::{Mirrored, VaryingLimits, mirror_limits, unmirror};
use super::varying_jerk::{VaryingJerkLimits, VaryingJerkTrajectory, integrate_phase};
use crate::load::Load;

/// How many samples beyond ⌈T/h⌉ are tried before giving up.
pub const EXTRA_SAMPLES: usize = 4;

/// Newton iterations per sample count.
const NEWTON_ITERATIONS: usize = 40;

/// A jerk-limited rest-to-rest move of the varying model on the sample grid.
#[derive(Debug, Clone, PartialEq)]
pub struct VaryingSampledTrajectory {
    samples: Vec<Sample>,
    sample_time: f64,
    continuous_duration: f64,
    peak_speed: f64,
}

/// The planning-frame torque profile: rise at u_max to τ_max, hold to t₁, fall at u_min to
/// τ_min, hold to t₁ + s, then a straight line to τ_goal at `end`.
#[derive(Debug, Clone, Copy)]
struct Profile {
    tau0: f64,
    tau_goal: f64,
    tau_min: f64,
    tau_max: f64,
    u_min: f64,
    u_max: f64,
    /// Sample time h [s].
    h: f64,
    /// Number of samples N.
    n: usize,
    /// N h [s].
    end: f64,
}

/// Samples and the largest speed met at an accepted integration step [rad/s].
type Run = Option<(Vec<Sample>, f64)>;

impl Profile {
    /// Torque at the switch and at the start of the final ramp, and the ramp's rate; `None`
    /// if the final ramp does not fit before `end` within the torque-rate limits.
    fn corners(&self, t1: f64, s: f64) -> Option<(f64, f64, f64)> {
        if t1 < 0.0 || s < 0.0 {
            return None;
        }
        let tau1 = (self.tau0 + self.u_max * t1).min(self.tau_max);
        let tau2 = (tau1 + self.u_min * s).max(self.tau_min);
        let left = self.end - t1 - s;
        if left <= 0.0 {
            return None;
        }
        let rate = (self.tau_goal - tau2) / left;
        (rate <= self.u_max && rate >= self.u_min).then_some((tau1, tau2, rate))
    }

    /// Torque at time `t` for the corners of [`Self::corners`].
    fn at(&self, t1: f64, s: f64, corners: (f64, f64, f64), t: f64) -> f64 {
        let (tau1, tau2, rate) = corners;
        if t <= t1 {
            (self.tau0 + self.u_max * t).min(self.tau_max)
        } else if t <= t1 + s {
            (tau1 + self.u_min * (t - t1)).max(self.tau_min)
        } else if t < self.end {
            tau2 + rate * (t - t1 - s)
        } else {
            self.tau_goal
        }
    }
}

/// The samples of the profile with parameters (t₁, s), integrated on the true model from
/// rest at `from` (planning frame), and the largest speed met at an accepted integration
/// step; `None` if the profile is not admissible.
fn run<L: Load>(
    load: &L,
    l: &VaryingLimits,
    profile: &Profile,
    from: f64,
    t1: f64,
    s: f64,
) -> Result<Run, OtgError> {
    let (h, n) = (profile.h, profile.n);
    let Some(corners) = profile.corners(t1, s) else {
        return Ok(None);
    };
    let mut samples = Vec::with_capacity(n + 1);
    let mut y = [from, 0.0];
    let mut tau = profile.tau0;
    let mut peak = 0.0_f64;
    for k in 0..n {
        let next = if k + 1 == n {
            profile.tau_goal
        } else {
            profile.at(t1, s, corners, (k + 1) as f64 * h)
        };
        let u = (next - tau) / h;
        samples.push(Sample {
            time: k as f64 * h,
            torque_rate: u,
            torque: tau,
            position: y[0],
            speed: y[1],
        });
        let (end, p) = integrate_phase(load, l, y, tau, u, h)?;
        peak = peak.max(p).max(end[1]);
        y = end;
        tau = next;
    }
    samples.push(Sample {
        time: n as f64 * h,
        torque_rate: 0.0,
        torque: tau,
        position: y[0],
        speed: y[1],
    });
    Ok(Some((samples, peak)))
}

/// Solves (t₁, s) so that the last sample lands on `to` at rest; `None` if Newton finds no
/// admissible solution within [`NEWTON_ITERATIONS`].
fn solve<L: Load>(
    load: &L,
    l: &VaryingLimits,
    profile: &Profile,
    (from, to): (f64, f64),
    guess: (f64, f64),
    speed_scale: f64,
) -> Result<Run, OtgError> {
    // Residual scaled to comparable units: position error [rad] and speed error times a
    // time scale.
    let scale = (to - from).abs() / speed_scale;
    let residual = |t1: f64, s: f64| -> Result<Option<Landing>, OtgError> {
        Ok(run(load, l, profile, from, t1, s)?.map(|(samples, peak)| {
            let last = samples[samples.len() - 1];
            ([last.position - to, last.speed * scale], samples, peak)
        }))
    };
    let (mut t1, mut s) = guess;
    let Some((mut r, mut samples, mut peak)) = residual(t1, s)? else {
        return Ok(None);
    };
    // Done when θ is within 1e-11 of the stroke (plus 1e-13 rad) and ω within 1e-11 of the
    // peak speed: two orders below the 1e-9 the replay checks, and above the noise of the
    // 1e-10 relative integration tolerance once it averages over many samples.
    let tol = 1e-11 * (to - from).abs() + 1e-13;
    let delta = 1e-7 * profile.end;
    for _ in 0..NEWTON_ITERATIONS {
        if r[0].abs() <= tol && r[1].abs() <= tol {
            return Ok(Some((samples, peak)));
        }
        // Forward differences (one-sided so t₁, s stay ≥ 0).
        let Some((r_t, _, _)) = residual(t1 + delta, s)? else {
            return Ok(None);
        };
        let Some((r_s, _, _)) = residual(t1, s + delta)? else {
            return Ok(None);
        };
        let a = [(r_t[0] - r[0]) / delta, (r_t[1] - r[1]) / delta];
        let b = [(r_s[0] - r[0]) / delta, (r_s[1] - r[1]) / delta];
        let det = a[0] * b[1] - b[0] * a[1];
        if det == 0.0 || !det.is_finite() {
            return Ok(None);
        }
        let dt1 = -(r[0] * b[1] - b[0] * r[1]) / det;
        let ds = -(a[0] * r[1] - r[0] * a[1]) / det;
        // Damping: halve the step until admissible and not worse.
        let norm = r[0].abs().max(r[1].abs());
        let mut step = 1.0;
        let mut accepted = false;
        for _ in 0..30 {
            if let Some((rn, sn, pn)) = residual(t1 + step * dt1, s + step * ds)?
                && rn[0].abs().max(rn[1].abs()) < norm
            {
                (t1, s, r, samples, peak) = (t1 + step * dt1, s + step * ds, rn, sn, pn);
                accepted = true;
                break;
            }
            step *= 0.5;
        }
        if !accepted {
            return Ok(None);
        }
    }
    Ok(None)
}

impl VaryingSampledTrajectory {
    /// The sampled jerk-limited rest-to-rest move from `from` to `to` \[rad\] (either
    /// direction) with sample time `sample_time` \[s\].
    ///
    /// ```
    /// use ferrocam::load::ConstantLoad;
    /// use ferrocam::otg::{VaryingJerkLimits, VaryingLimits, VaryingSampledTrajectory};
    /// let base = VaryingLimits {
    ///     constant_inertia: 0.0, gear: 1.0, torque_min: -1.0, torque_max: 1.0, speed_max: 10.0,
    /// };
    /// let limits = VaryingJerkLimits { base, torque_rate_min: -1e3, torque_rate_max: 1e3 };
    /// let load = ConstantLoad::new(1.0)?;
    /// let traj = VaryingSampledTrajectory::new(&load, &limits, 0.0, 1.0, 1e-3)?;
    /// let last = traj.samples().last().unwrap();
    /// assert!((last.position - 1.0).abs() < 1e-9 && last.speed.abs() < 1e-9);
    /// assert!(traj.duration() >= traj.continuous_duration());
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    ///
    /// # Errors
    /// As [`VaryingJerkTrajectory::new`]; an invalid sample time;
    /// [`OtgError::SampledCruise`] if the continuous plan cruises at the speed limit;
    /// [`OtgError::NoSampledPatch`] if no sample count up to ⌈T/h⌉ + [`EXTRA_SAMPLES`]
    /// gives an admissible landing, or if the sampled move would pass the speed limit.
    pub fn new<L: Load>(
        load: &L,
        limits: &VaryingJerkLimits,
        from: f64,
        to: f64,
        sample_time: f64,
    ) -> Result<Self, OtgError> {
        crate::error::check_positive("sample_time", "> 0 s", sample_time)?;
        let plan = VaryingJerkTrajectory::new(load, limits, from, to)?;
        let phases = plan.phases();
        if phases[3].1 > 0.0 {
            return Err(OtgError::SampledCruise {
                limit: limits.base.speed_max,
                cruise: phases[3].1,
            });
        }
        let guess = (phases[0].1 + phases[1].1, phases[4].1 + phases[5].1);
        let continuous_duration = plan.duration();
        let speed_scale = plan.peak_speed().max(f64::MIN_POSITIVE);
        let b = &limits.base;
        let found = if to >= from {
            build(
                load,
                b,
                (limits.torque_rate_min, limits.torque_rate_max),
                (from, to),
                (continuous_duration, sample_time),
                guess,
                speed_scale,
            )?
        } else {
            build(
                &Mirrored(load),
                &mirror_limits(b),
                (-limits.torque_rate_max, -limits.torque_rate_min),
                (-from, -to),
                (continuous_duration, sample_time),
                guess,
                speed_scale,
            )
            .map_err(unmirror)?
            .map(|(samples, peak)| {
                let flip = |s: Sample| Sample {
                    time: s.time,
                    torque_rate: -s.torque_rate,
                    torque: -s.torque,
                    position: -s.position,
                    speed: -s.speed,
                };
                (samples.into_iter().map(flip).collect(), peak)
            })
        };
        let (samples, peak_speed) = found.ok_or(OtgError::NoSampledPatch)?;
        Ok(Self {
            samples,
            sample_time,
            continuous_duration,
            peak_speed,
        })
    }

    /// The samples (t, u, τ, θ, ω), the first at rest at the start, the last at rest at the
    /// goal with the holding torque; u is held from each sample to the next.
    #[must_use]
    pub fn samples(&self) -> &[Sample] {
        &self.samples
    }

    /// Duration \[s\]: a whole number of sample times, ≥ the continuous plan's.
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.sample_time * (self.samples.len() - 1) as f64
    }

    /// Duration of the continuous plan \[s\] ([`VaryingJerkTrajectory::duration`]).
    #[must_use]
    pub fn continuous_duration(&self) -> f64 {
        self.continuous_duration
    }

    /// Sample time \[s\].
    #[must_use]
    pub fn sample_time(&self) -> f64 {
        self.sample_time
    }

    /// Largest speed magnitude \[rad/s\] met at an accepted integration step (between
    /// samples included).
    #[must_use]
    pub fn peak_speed(&self) -> f64 {
        self.peak_speed
    }
}

/// Residual (position error [rad], speed error times a time scale [rad]), samples and peak
/// speed.
type Landing = ([f64; 2], Vec<Sample>, f64);

/// Tries N = ⌈T/h⌉ … ⌈T/h⌉ + [`EXTRA_SAMPLES`] in the planning frame, for the continuous
/// duration T and sample time h.
fn build<L: Load>(
    load: &L,
    l: &VaryingLimits,
    (u_min, u_max): (f64, f64),
    (from, to): (f64, f64),
    (continuous, h): (f64, f64),
    guess: (f64, f64),
    speed_scale: f64,
) -> Result<Option<(Vec<Sample>, f64)>, OtgError> {
    // A continuous duration within 1e-9 of a whole number of samples needs no extra one.
    let first = crate::math::ceil(continuous / h - 1e-9).max(1.0) as usize;
    for n in first..=first + EXTRA_SAMPLES {
        let profile = Profile {
            tau0: load.torque(from) / l.gear,
            tau_goal: load.torque(to) / l.gear,
            tau_min: l.torque_min,
            tau_max: l.torque_max,
            u_min,
            u_max,
            h,
            n,
            end: n as f64 * h,
        };
        if let Some((samples, peak)) = solve(load, l, &profile, (from, to), guess, speed_scale)?
            && peak <= l.speed_max
        {
            return Ok(Some((samples, peak)));
        }
    }
    Ok(None)
}
