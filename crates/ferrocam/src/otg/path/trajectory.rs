//! The parameterised path s(t): the profile's nodes with their times, queried at any time.

use alloc::vec;
use alloc::vec::Vec;

use super::PathError;
use super::model::{Binding, PathDynamics};
use super::sweep::{Motion, Node, hermite};
use crate::math::sqrt;
use crate::numerics::{GaussLegendre, newton_bracketed};

/// The state of the path parameter at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PathSample {
    /// Time from the start \[s\].
    pub time: f64,
    /// Path parameter s.
    pub s: f64,
    /// Path speed ṡ (per second).
    pub s_dot: f64,
    /// Path acceleration s̈ (per second²).
    pub s_ddot: f64,
    /// Path jerk s⃛ (per second³), from the curve of s̈ along the path.
    pub s_dddot: f64,
}

/// What governs one stretch of a profile.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stretch {
    /// Start and end of the stretch in s.
    pub s: (f64, f64),
    /// Start and end in time \[s\].
    pub t: (f64, f64),
    /// The limit that sets s̈ there (an acceleration or braking limit, or the speed limit
    /// or zero-inertia row along which the profile slides); `None` where nothing limits.
    pub binding: Option<Binding>,
    /// How the profile moves there.
    pub motion: Motion,
}

/// Gauss–Legendre points per interval of the time integral.
const QUADRATURE_POINTS: usize = 8;

/// The time-optimal parameterisation s(t) of a path s ∈ [0, S] from rest to rest (see
/// [`plan_path`](super::plan_path)); with a smoothing window W > 0 (the torque-rate-limited
/// variant, [`plan_path_rate_limited`](super::plan_path_rate_limited)) the path parameter is
/// the moving average over W of the profile's s(t), so that s̈ is continuous and s⃛ bounded.
#[derive(Debug, Clone)]
pub struct PathTrajectory {
    nodes: Vec<Node>,
    /// Time at each node.
    times: Vec<f64>,
    /// ∫₀ᵗ s dτ at each node.
    moments: Vec<f64>,
    /// Per interval: its time over the interpolant's integral of it (1 where the
    /// interpolant gave the time), so that partial times add up to the interval's.
    scale: Vec<f64>,
    core: f64,
    window: f64,
    length: f64,
    evaluations: usize,
    quadrature: GaussLegendre,
}

impl PathTrajectory {
    /// From the profile's nodes (increasing s, a switch as two nodes at one s).
    pub(super) fn new(nodes: Vec<Node>, length: f64, evaluations: usize) -> Self {
        let quadrature = GaussLegendre::new(QUADRATURE_POINTS).unwrap_or_else(|_| unreachable!());
        let mut times = Vec::with_capacity(nodes.len());
        let mut moments = Vec::with_capacity(nodes.len());
        let mut scale = Vec::with_capacity(nodes.len());
        let (mut t, mut m) = (0.0, 0.0);
        times.push(0.0);
        moments.push(0.0);
        for w in nodes.windows(2) {
            if w[1].s > w[0].s {
                let (dt, dm) = integral(&quadrature, &w[0], &w[1], w[0].s, w[1].s);
                // The integrated time where the sweep gave it, and ∫ s dt as s₀ dt plus
                // the interpolant's ∫ (s − s₀) dt.
                let r = if w[0].dt_next.is_finite() && dt > 0.0 {
                    w[0].dt_next / dt
                } else {
                    1.0
                };
                t += r * dt;
                m += w[0].s * r * dt + r * dm;
                scale.push(r);
            } else {
                scale.push(1.0);
            }
            times.push(t);
            moments.push(m);
        }
        Self {
            nodes,
            times,
            moments,
            scale,
            core: t,
            window: 0.0,
            length,
            evaluations,
            quadrature,
        }
    }

    /// The interval whose time, integrated along its curve, differs most from its
    /// interpolant's: its start s and the ratio of the two (1 where they agree or where
    /// the interpolant gave the time).
    pub(super) fn worst_time_ratio(&self) -> (f64, f64) {
        self.scale
            .iter()
            .zip(&self.nodes)
            .fold((0.0, 1.0), |worst, (&r, n)| {
                if (r - 1.0).abs() > (worst.1 - 1.0).abs() || r.is_nan() {
                    (n.s, r)
                } else {
                    worst
                }
            })
    }

    /// With the moving average over `window` \[s\].
    pub(super) fn smoothed(mut self, window: f64) -> Self {
        self.window = window;
        self
    }

    /// Duration \[s\] (the profile's, plus the smoothing window).
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.core + self.window
    }

    /// The smoothing window W \[s\] (0 without a torque-rate limit).
    #[must_use]
    pub fn window(&self) -> f64 {
        self.window
    }

    /// The duration of the time-optimal profile without smoothing \[s\].
    #[must_use]
    pub fn profile_duration(&self) -> f64 {
        self.core
    }

    /// The path length S.
    #[must_use]
    pub fn length(&self) -> f64 {
        self.length
    }

    /// The profile's nodes (s, ṡ², s̈): its resolution.
    #[must_use]
    pub fn node_count(&self) -> usize {
        self.nodes.len()
    }

    /// How many evaluations of the dynamics the plan took.
    #[must_use]
    pub fn evaluations(&self) -> usize {
        self.evaluations
    }

    /// The profile ṡ² at `s` (on the profile itself, without smoothing).
    #[must_use]
    pub fn speed_squared_at(&self, s: f64) -> f64 {
        let i = self.interval_of_s(s);
        hermite(
            &self.nodes[i],
            &self.nodes[i + 1],
            s.clamp(self.nodes[i].s, self.nodes[i + 1].s),
        )
        .0
        .max(0.0)
    }

    /// The stretches of the profile, merged where the same limit governs (times of the
    /// profile; with smoothing they start up to W/2 later on average).
    #[must_use]
    pub fn stretches(&self) -> Vec<Stretch> {
        let mut out: Vec<Stretch> = Vec::new();
        for i in 0..self.nodes.len() - 1 {
            let (n0, n1) = (&self.nodes[i], &self.nodes[i + 1]);
            if n1.s <= n0.s {
                continue;
            }
            let (binding, motion) = (n0.by, n0.motion);
            match out.last_mut() {
                Some(last) if last.binding == binding && last.motion == motion => {
                    last.s.1 = n1.s;
                    last.t.1 = self.times[i + 1];
                }
                _ => out.push(Stretch {
                    s: (n0.s, n1.s),
                    t: (self.times[i], self.times[i + 1]),
                    binding,
                    motion,
                }),
            }
        }
        out
    }

    /// The interval (index of its first node, of positive length) containing `s`.
    fn interval_of_s(&self, s: f64) -> usize {
        let n = self.nodes.len();
        let mut i = self
            .nodes
            .partition_point(|node| node.s <= s)
            .clamp(1, n - 1)
            - 1;
        while i + 1 < n - 1 && self.nodes[i + 1].s <= self.nodes[i].s {
            i += 1;
        }
        while i > 0 && self.nodes[i + 1].s <= self.nodes[i].s {
            i -= 1;
        }
        i
    }

    /// The profile's (s, ṡ, s̈, du/ds, ∫ s dt) at time `t` of the profile (clamped).
    fn profile_at(&self, t: f64) -> (f64, f64, f64, f64, f64) {
        let n = self.nodes.len();
        if t <= 0.0 {
            return (0.0, 0.0, 0.0, 0.0, 0.0);
        }
        if t >= self.core {
            return (
                self.length,
                0.0,
                0.0,
                0.0,
                self.moments[n - 1] + self.length * (t - self.core),
            );
        }
        let i = self.interval_at(t);
        let (n0, n1) = (&self.nodes[i], &self.nodes[i + 1]);
        let (t0, t1) = (self.times[i], self.times[i + 1]);
        // Measured from the end whose speed is not zero (the other may be a rest point).
        let from_end = n1.x <= 0.0;
        let r = self.scale[i];
        let elapsed = |s: f64| -> (f64, f64) {
            if from_end {
                let (dt, dm) = integral(&self.quadrature, n0, n1, s, n1.s);
                let dt = r * dt;
                (t1 - dt, self.moments[i + 1] - n0.s * dt - r * dm)
            } else {
                let (dt, dm) = integral(&self.quadrature, n0, n1, n0.s, s);
                let dt = r * dt;
                (t0 + dt, self.moments[i] + n0.s * dt + r * dm)
            }
        };
        let g = |s: f64| {
            let (x, _) = hermite(n0, n1, s);
            (elapsed(s).0 - t, 1.0 / sqrt(x.max(1e-300)))
        };
        let s = newton_bracketed(g, n0.s, n1.s, t0 - t, t1 - t);
        let (x, dx) = hermite(n0, n1, s);
        let h = n1.s - n0.s;
        let tau = (s - n0.s) / h;
        let (m0, m1) = (2.0 * n0.u * h, 2.0 * n1.u * h);
        let d2x = ((12.0 * tau - 6.0) * n0.x
            + (6.0 * tau - 4.0) * m0
            + (-12.0 * tau + 6.0) * n1.x
            + (6.0 * tau - 2.0) * m1)
            / (h * h);
        (s, sqrt(x.max(0.0)), 0.5 * dx, 0.5 * d2x, elapsed(s).1)
    }

    /// [`Self::at`] with ṡ kept to the maximum-velocity curve and s̈ taken from the dynamics where the profile accelerates or brakes
    /// at a limit (β(s, ṡ²) or α(s, ṡ²) at the interpolated state, rather than the slope of
    /// the interpolant between the profile's nodes, which is good to ~1e-6): the limit
    /// that governs is then met to rounding. Smoothed trajectories are returned as by
    /// [`Self::at`].
    ///
    /// # Errors
    /// As the dynamics at that point.
    pub fn at_on<D: PathDynamics<K>, const K: usize>(
        &self,
        dynamics: &D,
        t: f64,
    ) -> Result<PathSample, PathError<D::Error>> {
        let mut p = self.at(t);
        if self.window > 0.0 || p.time <= 0.0 || p.time >= self.core {
            return Ok(p);
        }
        let motion = self.nodes[self.interval_at(p.time)].motion;
        let rows = dynamics
            .rows(p.s)
            .map_err(|error| PathError::Dynamics { s: p.s, error })?;
        let limits = dynamics.limits();
        // ṡ² at most on the MVC (the interpolant may pass it by ~1e-9 near a slide).
        let x = (p.s_dot * p.s_dot).min(super::model::ceiling(&rows, &limits).0);
        p.s_dot = sqrt(x);
        let (alpha, beta, _, _) = super::model::window(&rows, &limits, x);
        p.s_ddot = match motion {
            Motion::Accelerate => beta,
            Motion::Brake => alpha,
            // Along a speed limit the slope of the interpolant, kept within the window
            // (it meets an end of the window where the slide ends).
            Motion::Slide => p.s_ddot.clamp(alpha.min(beta), beta.max(alpha)),
        };
        Ok(p)
    }

    /// The interval (index of its first node) the profile is in at time `t` of the profile.
    fn interval_at(&self, t: f64) -> usize {
        let n = self.nodes.len();
        let mut i = self.times.partition_point(|&ti| ti <= t).clamp(1, n - 1) - 1;
        while i + 1 < n - 1 && self.nodes[i + 1].s <= self.nodes[i].s {
            i += 1;
        }
        i
    }

    /// The state at time `t` \[s\] (clamped to [0, duration]).
    #[must_use]
    pub fn at(&self, t: f64) -> PathSample {
        let t = t.clamp(0.0, self.duration());
        if self.window == 0.0 {
            let (s, s_dot, s_ddot, du_ds, _) = self.profile_at(t);
            return PathSample {
                time: t,
                s,
                s_dot,
                s_ddot,
                s_dddot: s_dot * du_ds,
            };
        }
        let w = self.window;
        let (s1, v1, a1, _, m1) = self.profile_at(t);
        let (s0, v0, a0, _, m0) = self.profile_at(t - w);
        PathSample {
            time: t,
            s: ((m1 - m0) / w).clamp(0.0, self.length),
            s_dot: (s1 - s0) / w,
            s_ddot: (v1 - v0) / w,
            s_dddot: (a1 - a0) / w,
        }
    }

    /// Where s̈ of the profile jumps, and by how much: (s, Δs̈) at the start (from rest),
    /// at every switch and at the end (to rest).
    #[must_use]
    pub fn jumps(&self) -> Vec<(f64, f64)> {
        let n = self.nodes.len();
        let mut out = vec![(0.0, self.nodes[0].u)];
        for i in 1..n {
            let (a, b) = (&self.nodes[i - 1], &self.nodes[i]);
            if a.s == b.s && a.u != b.u {
                out.push((b.s, b.u - a.u));
            }
        }
        out.push((self.length, -self.nodes[n - 1].u));
        out
    }

    /// The times where s̈ of the profile jumps (switches, the start and the end), and with
    /// smoothing also those plus W: where the smoothed s⃛ jumps.
    #[must_use]
    pub fn switch_times(&self) -> Vec<f64> {
        let mut out = Vec::new();
        for i in 0..self.nodes.len() {
            let jump = i == 0
                || i + 1 == self.nodes.len()
                || (self.nodes[i].s == self.nodes[i - 1].s
                    && self.nodes[i].u != self.nodes[i - 1].u);
            if jump {
                out.push(self.times[i]);
                if self.window > 0.0 {
                    out.push(self.times[i] + self.window);
                }
            }
        }
        out
    }
}

/// (∫ ds/√x, ∫ (s − s₀) ds/√x) over [lo, hi] within the interval `n0`..`n1` on its Hermite
/// interpolant; an end at rest (x = 0) is taken with the substitution s = end ± (hi − lo) τ²,
/// which makes the integrand regular.
fn integral(rule: &GaussLegendre, n0: &Node, n1: &Node, lo: f64, hi: f64) -> (f64, f64) {
    if hi <= lo {
        return (0.0, 0.0);
    }
    let at_rest_lo = n0.x <= 0.0 && lo == n0.s;
    let at_rest_hi = n1.x <= 0.0 && hi == n1.s;
    // Split only where a number lies between the ends: [lo, hi] of adjacent floats would
    // split into itself and recurse until the stack overflows.
    let mid = 0.5 * (lo + hi);
    let splittable = lo < mid && mid < hi;
    if at_rest_lo && at_rest_hi && splittable {
        let (a, b) = integral(rule, n0, n1, lo, mid);
        let (c, d) = integral(rule, n0, n1, mid, hi);
        return (a + c, b + d);
    }
    // 1/√x is analytic with its nearest singularity where x = 0: split where x varies by
    // more than a factor 2 so that it stays far from the interval (GL-8 then ~1e-14). An
    // end where the interpolant is not positive is not split further: every part of it
    // would be split again, 2⁴⁰ parts down to the 1e-12 width.
    if !(at_rest_lo || at_rest_hi) {
        let (x0, x1) = (hermite(n0, n1, lo).0, hermite(n0, n1, hi).0);
        if x0.min(x1) > 0.0
            && x0.max(x1) > 2.0 * x0.min(x1)
            && hi - lo > 1e-12 * (n1.s - n0.s)
            && splittable
        {
            let (a, b) = integral(rule, n0, n1, lo, mid);
            let (c, d) = integral(rule, n0, n1, mid, hi);
            return (a + c, b + d);
        }
    }
    let len = hi - lo;
    let mut t = 0.0;
    let mut m = 0.0;
    if at_rest_lo || at_rest_hi {
        let (origin, sign) = if at_rest_lo { (lo, 1.0) } else { (hi, -1.0) };
        let nodes = rule.nodes();
        for (k, &w) in nodes.iter().zip(rule.weights()) {
            let tau = 0.5 * (k + 1.0);
            let s = origin + sign * len * tau * tau;
            let x = hermite(n0, n1, s).0;
            if x > 0.0 {
                let f = 2.0 * len * tau / sqrt(x);
                t += 0.5 * w * f;
                m += 0.5 * w * f * (s - n0.s);
            }
        }
    } else {
        for (k, &w) in rule.nodes().iter().zip(rule.weights()) {
            let s = lo + 0.5 * len * (k + 1.0);
            let f = 1.0 / sqrt(hermite(n0, n1, s).0.max(1e-300));
            t += 0.5 * len * w * f;
            m += 0.5 * len * w * f * (s - n0.s);
        }
    }
    (t, m)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// x = 2s (constant path acceleration 1 from rest), s(t) = t²/2: the times of the two
    /// intervals [0, ½] and [½, 1] are 1 and √2 − 1.
    fn nodes(dt: [f64; 2]) -> Vec<Node> {
        let node = |s: f64, dt_next: f64| Node {
            s,
            x: 2.0 * s,
            u: 1.0,
            by: None,
            motion: Motion::Accelerate,
            dt_next,
        };
        alloc::vec![node(0.0, dt[0]), node(0.5, dt[1]), node(1.0, f64::NAN)]
    }

    /// Integrated times that agree with the interpolant give a ratio of 1; one that does
    /// not is found with the interval it belongs to.
    #[test]
    fn worst_time_ratio_finds_the_interval_that_disagrees() {
        let exact = [1.0, core::f64::consts::SQRT_2 - 1.0];
        let (_, r) = PathTrajectory::new(nodes(exact), 1.0, 0).worst_time_ratio();
        assert!((r - 1.0).abs() < 1e-12, "{r}");
        let off = [exact[0], 1.3 * exact[1]];
        let (s, r) = PathTrajectory::new(nodes(off), 1.0, 0).worst_time_ratio();
        assert_eq!(s, 0.5);
        assert!((r - 1.3).abs() < 1e-9, "{r}");
        let unknown = [f64::NAN, f64::NAN];
        assert_eq!(
            PathTrajectory::new(nodes(unknown), 1.0, 0)
                .worst_time_ratio()
                .1,
            1.0
        );
    }
}
