//! The sampled mode under varying dynamics: one sample per sample time h of the
//! rest-to-rest move of J(θ) θ̈ + ½ J'(θ) θ̇² + T_l(θ) = G τ, τ̇ = u, with or without a
//! torque-rate limit, u constant within each sample (the zero-order hold of §2.10 of
//! Bäckström (2014): the torque is linear between samples) and the state advanced by
//! integrating the true model over the sample (adaptive Dormand–Prince 8(5), relative
//! tolerance 1e-9, from one whole-sample trial step). Moves to smaller θ are planned in the
//! mirrored frame q = −θ, where the speed range [speed_min, speed_max] becomes
//! [−speed_max, −speed_min]; the samples keep both bounds, between samples too.
//!
//! The constant-dynamics closed forms of [`SampledTrajectory`](crate::otg::SampledTrajectory)
//! (exact sample, eq. 3.12 of Bäckström (2014)) do not carry over, so the construction starts from the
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
//! Fast torque rates. No sample-to-sample torque change within the torque limits exceeds
//! τ_max − τ_min, so a torque-rate limit beyond ±(τ_max − τ_min)/h admits the same samples
//! as that one, and the construction clamps it there (its continuous plan then seeds the
//! samples); no torque-rate limit at all
//! ([`VaryingSampledTrajectory::without_torque_rate_limit`]) is the same construction at
//! ±(τ_max − τ_min)/h. The profile's rise and its braking fall last at least one sample
//! each (a shorter one is stretched to h; the cruise's sync fall keeps the continuous
//! plan's length): a ramp shorter than a sample gives the same sample torques as the
//! stretched one, shifted, but over part of each sample its start would change none of
//! them, and Newton stalls there (before, the reference stroke at 1e6 N·m/s and h = 1 ms
//! found no solution; with the clamp alone, pendulum moves of the sweep test still did
//! not).
//!
//! Plans that cruise at the speed limit keep the continuous plan's switch t₁ and sync
//! phase (u_min for d, the sync peak at ω_max at t₁ + d) and insert a sampled cruise
//! between the sync phase and the braking: the torque that holds a speed is not linear in
//! time, so from the first sample at or after t₁ + d the cruise speed ω_c is the speed there
//! (at most ω_max (1 − [`CRUISE_MARGIN`]); the sampled sync phase, whose corners are cut by
//! the linear interpolation, stays below the continuous one) and each cruise sample's end
//! torque is set by a deadbeat law on the linearised sample (`cruise_step`), clamped to the
//! torque and torque-rate limits. The braking starts at t₁ + d + c from the torque holding
//! ω_c at the predicted position. The Newton unknowns are then the cruise length c and the
//! brake length s; the replay's speed check (at and between samples) guards ω ≤ ω_max.
//!
//! Reference: A. Bäckström, "Time-Optimal Control by Iterating Forward and Backward in Time", MSc thesis,
//! Department of Automatic Control, Lund University, 2014 (ISRN LUTFD2/TFRT--5944--SE).

use alloc::vec::Vec;

use super::jerk::{VaryingJerkLimits, VaryingJerkTrajectory};
use super::motion::{Extremes, SpeedRange, integrate_phase};
use super::phase_plane::{
    Budgeted, Mirrored, PHASE_RTOL, VaryingLimits, mirror_limits, rest_to_rest_duration, unmirror,
};
use crate::load::Load;
use crate::otg::OtgError;
use crate::otg::Sample;
use crate::otg::state::sample_intervals;

/// How many samples beyond ⌈T/h⌉ are tried before giving up.
pub const EXTRA_SAMPLES: usize = 4;

/// Relative margin of the sampled cruise speed below the speed limit.
pub const CRUISE_MARGIN: f64 = 1e-7;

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
    /// The start t₁ + d [s] of the sampled cruise (`None`: no cruise).
    cruise: Option<f64>,
}

/// Free parameters of a profile: switch t₁, cruise length c, brake length s [s].
#[derive(Debug, Clone, Copy)]
struct Params {
    t1: f64,
    c: f64,
    s: f64,
}

/// Samples and the extremes of the speed met (forward and backward, within the samples too).
type Run = Option<(Vec<Sample>, SpeedRange)>;

impl Profile {
    /// Torque [N·m] `t` [s] into a ramp from `a` to `b` at the torque-rate magnitude `rate`
    /// [N·m/s], stretched to last at least one sample h (then at the lower rate |b − a|/h):
    /// the sample torques of a shorter ramp are those of the stretched one, shifted, but its
    /// start would leave them unchanged over part of each sample (no Newton step there).
    fn ramp(&self, (a, b): (f64, f64), rate: f64, t: f64) -> f64 {
        let span = ((b - a) / rate).abs().max(self.h);
        a + (b - a) * (t / span).clamp(0.0, 1.0)
    }

    /// Torque at the switch [N·m].
    fn switch_torque(&self, t1: f64) -> f64 {
        self.ramp((self.tau0, self.tau_max), self.u_max, t1)
    }

    /// The braking from torque `tau_b` at `t_b` [s] for brake length `s`: the torque at the
    /// start of the final ramp and the ramp's rate; `None` if the final ramp does not fit
    /// before `end` within the torque-rate limits.
    fn brake(&self, t_b: f64, tau_b: f64, s: f64) -> Option<(f64, f64)> {
        let tau2 = self.ramp((tau_b, self.tau_min), self.u_min, s);
        let left = self.end - t_b - s;
        if left <= 0.0 {
            return None;
        }
        let rate = (self.tau_goal - tau2) / left;
        (rate <= self.u_max && rate >= self.u_min).then_some((tau2, rate))
    }

    /// Torque at time `t` outside the cruise: rise and hold to `t1`, the sync fall at u_min
    /// from there (cruising plans only: its length is the continuous plan's), and from `t_b`
    /// the braking from `tau_b` for `s` with the corners of [`Self::brake`].
    fn at(&self, t1: f64, (t_b, tau_b, s): (f64, f64, f64), brake: (f64, f64), t: f64) -> f64 {
        let (tau2, rate) = brake;
        if t <= t1 {
            self.ramp((self.tau0, self.tau_max), self.u_max, t)
        } else if t <= t_b {
            (self.switch_torque(t1) + self.u_min * (t - t1)).max(self.tau_min)
        } else if t <= t_b + s {
            self.ramp((tau_b, self.tau_min), self.u_min, t - t_b)
        } else if t < self.end {
            tau2 + rate * (t - t_b - s)
        } else {
            self.tau_goal
        }
    }
}

/// The torque [N·m] that holds speed `w` [rad/s] at θ: (T_l + ½ J' w²)/G.
fn holding_torque<L: Load>(load: &L, l: &VaryingLimits, theta: f64, w: f64) -> f64 {
    (load.torque(theta) + 0.5 * load.inertia(theta).1 * w * w) / l.gear
}

/// The torque [N·m] at the end of a cruise sample from state `y` with torque `tau` that
/// holds the speed `w` [rad/s]: with the torque excess e = τ − τ_w(θ) over the holding
/// torque τ_w and the speed error δ = ω − w, the linearised sample
/// δ' = δ + G h (e + e')/(2 J) with e' = −e/2 − J δ/(G h) takes both to zero in two
/// samples (deadbeat); clamped to the torque and torque-rate limits.
fn cruise_step<L: Load>(
    load: &L,
    l: &VaryingLimits,
    profile: &Profile,
    y: [f64; 2],
    tau: f64,
    w: f64,
) -> f64 {
    let h = profile.h;
    let j = l.constant_inertia + load.inertia(y[0]).0;
    let excess = tau - holding_torque(load, l, y[0], w);
    let want =
        holding_torque(load, l, y[0] + y[1] * h, w) - 0.5 * excess + j * (w - y[1]) / (l.gear * h);
    want.clamp(tau + profile.u_min * h, tau + profile.u_max * h)
        .clamp(profile.tau_min, profile.tau_max)
}

/// The samples of the profile with parameters `p`, integrated on the true model from
/// rest at `from` (planning frame), and the largest speed magnitude met (forward or
/// backward, within the samples too); `None` if the profile is not admissible.
fn run<L: Load>(
    load: &L,
    l: &VaryingLimits,
    profile: &Profile,
    from: f64,
    p: Params,
) -> Result<Run, OtgError> {
    let (h, n) = (profile.h, profile.n);
    if p.t1 < 0.0 || p.s < 0.0 || p.c < 0.0 {
        return Ok(None);
    }
    // The braking start: after the cruise, or at the switch without one.
    let t_c1 = profile.cruise.unwrap_or(p.t1);
    let t_b = if profile.cruise.is_some() {
        t_c1 + p.c
    } else {
        p.t1
    };
    let mut brake = None;
    if profile.cruise.is_none() {
        let tau1 = profile.switch_torque(p.t1);
        let Some(corners) = profile.brake(t_b, tau1, p.s) else {
            return Ok(None);
        };
        brake = Some((tau1, corners));
    }
    // The cruise speed ω_c, set at the first sample of the cruise.
    let mut w_c = None;
    let mut samples = Vec::with_capacity(n + 1);
    let mut y = [from, 0.0];
    let mut tau = profile.tau0;
    let mut range = SpeedRange::new(y);
    for k in 0..n {
        let (t, t_next) = (k as f64 * h, (k + 1) as f64 * h);
        let next = if k + 1 == n {
            profile.tau_goal
        } else if profile.cruise.is_some() && t >= t_c1 && t_next <= t_b {
            let w = *w_c.get_or_insert(y[1].min(l.speed_max * (1.0 - CRUISE_MARGIN)));
            cruise_step(load, l, profile, y, tau, w)
        } else {
            if brake.is_none() && t_next > t_b {
                // The braking starts from the holding torque at the cruise's predicted end.
                let w = *w_c.get_or_insert(y[1].min(l.speed_max * (1.0 - CRUISE_MARGIN)));
                let tau_b = holding_torque(load, l, y[0] + y[1] * (t_b - t), w);
                let Some(corners) = profile.brake(t_b, tau_b, p.s) else {
                    return Ok(None);
                };
                brake = Some((tau_b, corners));
            }
            let (tau_b, corners) = brake.unwrap_or((0.0, (0.0, 0.0)));
            profile.at(p.t1, (t_b, tau_b, p.s), corners, t_next)
        };
        let u = (next - tau) / h;
        // The profile keeps u within its limits by construction (rounding aside); the
        // sample that leaves the cruise is checked.
        if u > profile.u_max * (1.0 + 1e-12) || u < profile.u_min * (1.0 + 1e-12) {
            return Ok(None);
        }
        samples.push(Sample {
            time: t,
            torque_rate: u,
            torque: tau,
            position: y[0],
            speed: y[1],
        });
        let (end, pk) = integrate_phase(load, l, (y, tau), (u, h, h), Extremes::Both, PHASE_RTOL)?;
        range.merge(&pk);
        range.include(end);
        y = end;
        tau = next;
    }
    if brake.is_none() {
        return Ok(None);
    }
    samples.push(Sample {
        time: n as f64 * h,
        torque_rate: 0.0,
        torque: tau,
        position: y[0],
        speed: y[1],
    });
    Ok(Some((samples, range)))
}

/// Solves the two unknowns (a, b) — (t₁, s) without cruise, (c, s) with one, mapped to
/// the profile's parameters by `params` — so that the last sample lands on `to` at rest;
/// `None` if Newton finds no admissible solution within [`NEWTON_ITERATIONS`].
fn solve<L: Load>(
    load: &L,
    l: &VaryingLimits,
    profile: &Profile,
    (from, to): (f64, f64),
    params: &impl Fn(f64, f64) -> Params,
    guess: (f64, f64),
    speed_scale: f64,
) -> Result<Run, OtgError> {
    // Residual scaled to comparable units: position error [rad] and speed error times a
    // time scale.
    let scale = (to - from).abs() / speed_scale;
    let residual = |t1: f64, s: f64| -> Result<Option<Landing>, OtgError> {
        Ok(
            run(load, l, profile, from, params(t1, s))?.map(|(samples, peak)| {
                let last = samples[samples.len() - 1];
                ([last.position - to, last.speed * scale], samples, peak)
            }),
        )
    };
    let (mut t1, mut s) = guess;
    let Some((mut r, mut samples, mut peak)) = residual(t1, s)? else {
        return Ok(None);
    };
    // Done when θ is within 1e-11 of the stroke (plus 1e-13 rad) and ω within 1e-11 of the
    // peak speed: two orders below the 1e-9 the replay checks, and above the noise of the
    // integration (≤ 1e-10 relative) once it averages over many samples.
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
    /// direction) with sample time `sample_time` \[s\]. Torque-rate limits beyond
    /// ±(τ_max − τ_min)/h constrain no sample sequence and are planned as that (the samples
    /// are then those of [`Self::without_torque_rate_limit`]); the continuous bound is the
    /// continuous plan with the limits given.
    ///
    /// ```
    /// use ferrocam::load::ConstantLoad;
    /// use ferrocam::otg::{VaryingJerkLimits, VaryingLimits, VaryingSampledTrajectory};
    /// let base = VaryingLimits {
    ///     constant_inertia: 0.0, gear: 1.0, torque_min: -1.0, torque_max: 1.0,
    ///     speed_min: -10.0, speed_max: 10.0,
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
    /// [`OtgError::NoSampledPatch`] if no sample count up to ⌈T/h⌉ + [`EXTRA_SAMPLES`]
    /// gives an admissible landing, or if the sampled move would pass the speed limit (in
    /// either direction, between the samples too).
    pub fn new<L: Load>(
        load: &L,
        limits: &VaryingJerkLimits,
        from: f64,
        to: f64,
        sample_time: f64,
    ) -> Result<Self, OtgError> {
        crate::error::check_positive("sample_time", "> 0 s", sample_time)?;
        let plan = VaryingJerkTrajectory::new(load, limits, from, to)?;
        sample_intervals(plan.duration(), sample_time)?;
        let grid = grid_limits(limits, sample_time);
        if grid == *limits {
            Self::on_grid(load, &grid, &plan, plan.duration(), (from, to), sample_time)
        } else {
            let seed = VaryingJerkTrajectory::new(load, &grid, from, to)?;
            Self::on_grid(load, &grid, &seed, plan.duration(), (from, to), sample_time)
        }
    }

    /// The sampled rest-to-rest move without a torque-rate limit. The torque is still
    /// linear between samples (the deadbeat follower applies it so), so the
    /// sample-to-sample torque change is all that is limited, and only by the torque limits:
    /// it is at most τ_max − τ_min. The move is therefore [`Self::new`] with the torque-rate
    /// limit ±(τ_max − τ_min)/h, which constrains no sequence of sample torques within the
    /// torque limits (and which [`Self::new`] uses for any larger limit); its continuous
    /// duration is the one without torque-rate limit ([`rest_to_rest_duration`], a lower
    /// bound of the sampled one).
    ///
    /// ```
    /// use ferrocam::load::ConstantLoad;
    /// use ferrocam::otg::{VaryingLimits, VaryingSampledTrajectory};
    /// let limits = VaryingLimits {
    ///     constant_inertia: 0.0, gear: 1.0, torque_min: -1.0, torque_max: 1.0,
    ///     speed_min: -10.0, speed_max: 10.0,
    /// };
    /// let load = ConstantLoad::new(1.0)?;
    /// let traj =
    ///     VaryingSampledTrajectory::without_torque_rate_limit(&load, &limits, 0.0, 1.0, 1e-3)?;
    /// // Bang-bang over 1 rad takes 2 s; the sampled move a few samples more.
    /// assert!((traj.continuous_duration() - 2.0).abs() < 1e-9);
    /// assert!(traj.duration() >= 2.0 && traj.duration() < 2.005);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    ///
    /// # Errors
    /// As [`rest_to_rest_duration`] and [`Self::new`].
    pub fn without_torque_rate_limit<L: Load>(
        load: &L,
        limits: &VaryingLimits,
        from: f64,
        to: f64,
        sample_time: f64,
    ) -> Result<Self, OtgError> {
        crate::error::check_positive("sample_time", "> 0 s", sample_time)?;
        let continuous = rest_to_rest_duration(load, limits, from, to)?;
        sample_intervals(continuous, sample_time)?;
        let unlimited = VaryingJerkLimits {
            base: *limits,
            torque_rate_min: f64::NEG_INFINITY,
            torque_rate_max: f64::INFINITY,
        };
        let grid = grid_limits(&unlimited, sample_time);
        let seed = VaryingJerkTrajectory::new(load, &grid, from, to)?;
        Self::on_grid(load, &grid, &seed, continuous, (from, to), sample_time)
    }

    /// The samples seeded by the continuous jerk-limited `plan` with the limits `limits`
    /// of [`grid_limits`], reporting `continuous_duration` \[s\] as the continuous bound.
    fn on_grid<L: Load>(
        load: &L,
        limits: &VaryingJerkLimits,
        plan: &VaryingJerkTrajectory<'_, L>,
        continuous_duration: f64,
        (from, to): (f64, f64),
        sample_time: f64,
    ) -> Result<Self, OtgError> {
        let phases = plan.phases().map(|(_, d)| d);
        let seed_duration = plan.duration();
        let speed_scale = plan.peak_speed().max(f64::MIN_POSITIVE);
        let b = &limits.base;
        let budget = Budgeted::new(load);
        let flip = |s: Sample| Sample {
            time: s.time,
            torque_rate: -s.torque_rate,
            torque: -s.torque,
            position: -s.position,
            speed: -s.speed,
        };
        let found = budget.finish(if to >= from {
            build(
                &budget,
                b,
                (limits.torque_rate_min, limits.torque_rate_max),
                (from, to),
                (seed_duration, sample_time),
                &phases,
                speed_scale,
            )
        } else {
            build(
                &Mirrored(&budget),
                &mirror_limits(b),
                (-limits.torque_rate_max, -limits.torque_rate_min),
                (-from, -to),
                (seed_duration, sample_time),
                &phases,
                speed_scale,
            )
            .map_err(unmirror)
            .map(|found| {
                found.map(|(samples, peak)| (samples.into_iter().map(flip).collect(), peak))
            })
        })?;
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

    /// Duration of the continuous optimum \[s\]: [`VaryingJerkTrajectory::duration`], or
    /// [`rest_to_rest_duration`] without a torque-rate limit.
    #[must_use]
    pub fn continuous_duration(&self) -> f64 {
        self.continuous_duration
    }

    /// Sample time \[s\].
    #[must_use]
    pub fn sample_time(&self) -> f64 {
        self.sample_time
    }

    /// The state at time `t` \[s\] between the samples too: the true model of `load` with
    /// `limits` (those it was planned with) integrated from the sample before `t` with the
    /// sample's torque rate; before 0 the first sample, after the end the last.
    ///
    /// # Errors
    /// As [`VaryingJerkTrajectory::at`].
    pub fn at<L: Load>(
        &self,
        load: &L,
        limits: &VaryingLimits,
        t: f64,
    ) -> Result<Sample, OtgError> {
        let samples = &self.samples;
        let last = samples[samples.len() - 1];
        if t >= last.time {
            return Ok(Sample { time: t, ..last });
        }
        let k = samples.partition_point(|s| s.time <= t).saturating_sub(1);
        let s = &samples[k];
        let dt = (t - s.time).max(0.0);
        let (y, _) = integrate_phase(
            load,
            limits,
            ([s.position, s.speed], s.torque),
            (s.torque_rate, dt, dt),
            Extremes::Nodes,
            PHASE_RTOL,
        )?;
        Ok(Sample {
            time: s.time + dt,
            torque_rate: s.torque_rate,
            torque: s.torque + s.torque_rate * dt,
            position: y[0],
            speed: y[1],
        })
    }

    /// Largest speed magnitude \[rad/s\] met at an accepted integration step (between
    /// samples included).
    #[must_use]
    pub fn peak_speed(&self) -> f64 {
        self.peak_speed
    }
}

/// The torque-rate limits clamped to ±(τ_max − τ_min)/h [N·m/s]: no sample-to-sample
/// torque change within the torque limits exceeds τ_max − τ_min, so beyond that a limit
/// admits the same samples, and the continuous plan at the clamped rate seeds them better
/// (its sync phase and cruise are what the samples can follow).
fn grid_limits(limits: &VaryingJerkLimits, h: f64) -> VaryingJerkLimits {
    let span = (limits.base.torque_max - limits.base.torque_min) / h;
    VaryingJerkLimits {
        torque_rate_min: limits.torque_rate_min.max(-span),
        torque_rate_max: limits.torque_rate_max.min(span),
        ..*limits
    }
}

/// Residual (position error [rad], speed error times a time scale [rad]), samples and the
/// extremes of the speed.
type Landing = ([f64; 2], Vec<Sample>, SpeedRange);

/// Tries N = ⌈T/h⌉ … ⌈T/h⌉ + [`EXTRA_SAMPLES`] in the planning frame, for the duration T
/// of the continuous jerk-limited plan (a lower bound: the samples keep its limits), sample
/// time h and the continuous plan's seven phase durations `phases`
/// (which seed the unknowns; a cruise there gives a sampled cruise).
fn build<L: Load>(
    load: &L,
    l: &VaryingLimits,
    (u_min, u_max): (f64, f64),
    (from, to): (f64, f64),
    (continuous, h): (f64, f64),
    phases: &[f64; 7],
    speed_scale: f64,
) -> Result<Option<(Vec<Sample>, f64)>, OtgError> {
    let t1 = phases[0] + phases[1];
    let brake = phases[4] + phases[5];
    let cruise = (phases[3] > 0.0).then_some(t1 + phases[2]);
    let (guess, params): ((f64, f64), &dyn Fn(f64, f64) -> Params) = if cruise.is_some() {
        ((phases[3], brake), &|c, s| Params { t1, c, s })
    } else {
        ((t1, brake), &|t1, s| Params { t1, c: 0.0, s })
    };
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
            cruise,
        };
        if let Some((samples, range)) =
            solve(load, l, &profile, (from, to), &params, guess, speed_scale)?
            && range.max[1] <= l.speed_max
            && range.min[1] >= l.speed_min
        {
            return Ok(Some((samples, range.magnitude())));
        }
    }
    Ok(None)
}
