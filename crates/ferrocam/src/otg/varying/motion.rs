//! Motions of the true model J(θ) θ̈ + ½ J'(θ) θ̇² + T_l(θ) = G τ in time under a torque
//! that is linear within each phase (τ̇ = u constant), by the adaptive Dormand–Prince 8(5)
//! integration at the varying module's phase tolerance: one phase at a time
//! ([`integrate_phase`]), or a recorded [`Motion`] of a few phases that keeps its accepted
//! steps, so that the state anywhere on it is one partial step from a node (as accurate as
//! an accepted step) and a search along the motion does not integrate it from its start
//! again. Both track the extremes of the speed, inside the steps too ([`step_extreme`]).

use super::phase_plane::{PHASE_RTOL, VaryingLimits};
use crate::load::Load;
use crate::numerics::{DormandPrince, Node, dormand_prince_step};
use crate::otg::OtgError;

/// θ̈ [rad/s²] of the true model at the state `y` = [θ, ω] with the motor torque `tau`.
pub(super) fn acceleration<L: Load>(load: &L, l: &VaryingLimits, y: [f64; 2], tau: f64) -> f64 {
    let (jl, djl, tl) = load.inertia_and_torque(y[0]);
    (l.gear * tau - tl - 0.5 * djl * y[1] * y[1]) / (l.constant_inertia + jl)
}

/// The states [θ, ω] of a motion where its speed is largest and smallest (forward and
/// backward extremes).
#[derive(Debug, Clone, Copy)]
pub(super) struct SpeedRange {
    /// The state with the largest ω.
    pub(super) max: [f64; 2],
    /// The state with the smallest ω (most backward).
    pub(super) min: [f64; 2],
}

impl SpeedRange {
    pub(super) fn new(y: [f64; 2]) -> Self {
        Self { max: y, min: y }
    }

    pub(super) fn include(&mut self, y: [f64; 2]) {
        if y[1] > self.max[1] {
            self.max = y;
        }
        if y[1] < self.min[1] {
            self.min = y;
        }
    }

    pub(super) fn merge(&mut self, other: &Self) {
        self.include(other.max);
        self.include(other.min);
    }

    /// Largest speed magnitude [rad/s].
    pub(super) fn magnitude(&self) -> f64 {
        self.max[1].max(-self.min[1])
    }
}

/// Which extremes of the speed inside the accepted steps a motion tracks (each costs two
/// partial steps in a step where the acceleration changes sign that way).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Extremes {
    /// Only the states at the accepted steps.
    Nodes,
    /// Also the minima of ω inside the steps.
    Minima,
    /// Also the maxima and the minima.
    Both,
}

/// The right-hand side of one phase in its own time t (from 0): [ω, θ̈] with the torque
/// `tau` + `u` t.
fn phase_rhs<L: Load>(
    load: &L,
    l: VaryingLimits,
    tau: f64,
    u: f64,
) -> impl Fn(f64, [f64; 2]) -> [f64; 2] + '_ {
    move |t, y| [y[1], acceleration(load, &l, y, tau + u * t)]
}

/// [θ, ω] of the true model after `dur` \[s\] from `y` with the torque τ(t) = `tau` + `u` t,
/// by the adaptive Dormand–Prince integration in time (relative tolerance `rtol`),
/// and the extremes of the speed on the way: at the accepted steps, and within a step where
/// the acceleration changes sign ([`step_extreme`]) as `extremes` asks. With `u` = 0 and `y` at rest this is
/// also the time-reversed motion (the model is even in θ̇): from rest at the goal it runs
/// the braking phase backwards, with the speed's sign flipped. The first trial step is
/// `first_step` \[s\] if it is finite and > 0 (a sample time: one step), else a sixteenth
/// of the phase.
pub(super) fn integrate_phase<L: Load>(
    load: &L,
    l: &VaryingLimits,
    (y, tau): ([f64; 2], f64),
    (u, dur, first_step): (f64, f64, f64),
    extremes: Extremes,
    rtol: f64,
) -> Result<([f64; 2], SpeedRange), OtgError> {
    let mut range = SpeedRange::new(y);
    if dur <= 0.0 {
        return Ok((y, range));
    }
    let rhs = phase_rhs(load, *l, tau, u);
    let stepper = DormandPrince::new(&rhs, 0.0, y, dur, rtol).first_step(first_step);
    let end = stepper.run(&rhs, |a, b| {
        range.include(b.1);
        if let Some(extreme) = step_extreme(&rhs, &a, &b, extremes) {
            range.include(extreme);
        }
        Ok::<(), OtgError>(())
    })?;
    Ok((end, range))
}

/// The state at the extreme of the speed inside the accepted step from `a` to `b` (nodes
/// (t, [θ, ω], [ω, θ̈])), if the acceleration changes sign there: a maximum (θ̈ from > 0 to
/// ≤ 0) or a minimum, if `extremes` tracks that kind. The cubic Hermite interpolant of ω on the step ([`step_peak`]) gives a
/// first guess x₀ (a fraction of the step), one Newton step on θ̈ = 0 with the acceleration
/// at x₀ (from the partial step there) and the interpolant's curvature gives x₁; of the two
/// states, integrated there by partial steps, the more extreme is taken. Near the extreme ω
/// is flat, so its error is ½ |ω̈| (δt)² for an error δt of the instant: the Newton step
/// squares the interpolant's δt (measured on the pendulum: 2e-9 of the peak from x₀ alone
/// with steps of a few ms, ≤ 1e-12 with x₁).
pub(super) fn step_extreme(
    rhs: &impl Fn(f64, [f64; 2]) -> [f64; 2],
    a: &Node<2>,
    b: &Node<2>,
    extremes: Extremes,
) -> Option<[f64; 2]> {
    let s = if extremes == Extremes::Both && a.2[1] > 0.0 && b.2[1] <= 0.0 {
        1.0
    } else if extremes != Extremes::Nodes && a.2[1] < 0.0 && b.2[1] >= 0.0 {
        -1.0
    } else {
        return None;
    };
    let dt = b.0 - a.0;
    let (x0, curvature) = step_peak(dt, [s * a.1[1], s * b.1[1]], [s * a.2[1], s * b.2[1]]);
    let (y0, _, f0) = dormand_prince_step(rhs, a.0, a.1, x0 * dt, a.2, [PHASE_RTOL; 2]);
    // Newton on s θ̈(x) = 0 in the step fraction x: d(s θ̈)/dx = ω''(x)/dt of the interpolant.
    let x1 = if curvature < 0.0 {
        (x0 - s * f0[1] * dt / curvature).clamp(0.0, 1.0)
    } else {
        x0
    };
    if x1 == x0 {
        return Some(y0);
    }
    let (y1, _, _) = dormand_prince_step(rhs, a.0, a.1, x1 * dt, a.2, [PHASE_RTOL; 2]);
    Some(if s * y1[1] > s * y0[1] { y1 } else { y0 })
}

/// Where within a step of length `dt` [s] with end speeds `w` and end accelerations `acc`
/// (the first > 0 ≥ the second) the speed peaks, as a fraction x ∈ (0, 1] of the step: the
/// maximum of the cubic Hermite interpolant ω(x) = c₀ + c₁ x + c₂ x² + c₃ x³, the root of
/// ω'(x) = c₁ + 2 c₂ x + 3 c₃ x² there; with the interpolant's ω''(x) = 2 c₂ + 6 c₃ x
/// [rad/s per step fraction²] at that point.
fn step_peak(dt: f64, w: [f64; 2], acc: [f64; 2]) -> (f64, f64) {
    let (m0, m1) = (dt * acc[0], dt * acc[1]);
    let c1 = m0;
    let c2 = -3.0 * w[0] - 2.0 * m0 + 3.0 * w[1] - m1;
    let c3 = 2.0 * w[0] + m0 - 2.0 * w[1] + m1;
    // ω'(0) = m0 > 0 ≥ ω'(1) = m1: one root in (0, 1]; the stable quadratic formula.
    let disc = (c2 * c2 - 3.0 * c1 * c3).max(0.0);
    let q = -(c2 + crate::math::sqrt(disc).copysign(c2));
    let roots = [if c3 != 0.0 { q / (3.0 * c3) } else { f64::NAN }, c1 / q];
    let x = roots
        .into_iter()
        .find(|x| (0.0..=1.0).contains(x))
        .unwrap_or(1.0);
    (x, 2.0 * c2 + 6.0 * c3 * x)
}

/// Most phases of a [`Motion`].
pub(super) const MOTION_PHASES: usize = 2;

/// Most accepted steps a [`Motion`] keeps; beyond them it is integrated on from its last
/// kept node for each query (correct, without the saving).
const MOTION_NODES: usize = 256;

/// A kept point of a [`Motion`]: its phase, the time in that phase \[s\], [θ, ω], [ω, θ̈]
/// there, and the extremes of the speed from the motion's start to it.
#[derive(Debug, Clone, Copy)]
struct MotionNode {
    phase: usize,
    t: f64,
    y: [f64; 2],
    f: [f64; 2],
    range: SpeedRange,
}

/// The state of a [`Motion`] at a time: [θ, ω], the torque \[N·m\], [ω, θ̈] and the
/// extremes of the speed from the start (those inside steps only if the motion tracks them).
#[derive(Debug, Clone, Copy)]
pub(super) struct MotionPoint {
    pub(super) y: [f64; 2],
    pub(super) torque: f64,
    pub(super) slope: [f64; 2],
    pub(super) range: SpeedRange,
}

/// A motion of the true model from a state with up to [`MOTION_PHASES`] phases of constant
/// torque rate, integrated lazily (as far as it was queried) and kept at its accepted steps.
/// It does not hold the load: every call that integrates takes it (always the same one).
#[derive(Clone, Copy)]
pub(super) struct Motion {
    limits: VaryingLimits,
    /// Relative tolerance of the integration.
    rtol: f64,
    /// (torque rate [N·m/s], duration \[s\]) of each phase.
    phases: [(f64, f64); MOTION_PHASES],
    /// Torque \[N·m\] and time \[s\] at the start of each phase.
    starts: [(f64, f64); MOTION_PHASES],
    count: usize,
    /// The extremes of the speed tracked inside the steps.
    extremes: Extremes,
    /// The last accepted step not cut short by a phase end \[s\] (the next phase's first).
    step: f64,
    nodes: [MotionNode; MOTION_NODES],
    len: usize,
    /// The integration under way (`None` once every phase is done).
    stepper: Option<DormandPrince<2>>,
}

impl core::fmt::Debug for Motion {
    fn fmt(&self, f: &mut core::fmt::Formatter<'_>) -> core::fmt::Result {
        f.debug_struct("Motion")
            .field("phases", &&self.phases[..self.count])
            .field("start", &self.nodes[0].y)
            .field("nodes", &self.len)
            .finish_non_exhaustive()
    }
}

impl Motion {
    /// The motion from `y` with torque `tau` \[N·m\] through `phases` (torque rate, duration;
    /// at most [`MOTION_PHASES`], zero-length ones skipped), tracking `extremes` of the
    /// speed inside the steps, integrated at the relative tolerance `rtol`.
    pub(super) fn new<L: Load>(
        load: &L,
        limits: &VaryingLimits,
        (y, tau): ([f64; 2], f64),
        phases: &[(f64, f64)],
        (extremes, rtol): (Extremes, f64),
    ) -> Self {
        let mut own = [(0.0, 0.0); MOTION_PHASES];
        let mut starts = [(tau, 0.0); MOTION_PHASES];
        let mut count = 0;
        let (mut torque, mut time) = (tau, 0.0);
        for &(u, d) in phases.iter().filter(|p| p.1 > 0.0).take(MOTION_PHASES) {
            own[count] = (u, d);
            starts[count] = (torque, time);
            torque += u * d;
            time += d;
            count += 1;
        }
        let f = [y[1], acceleration(load, limits, y, tau)];
        let first = MotionNode {
            phase: 0,
            t: 0.0,
            y,
            f,
            range: SpeedRange::new(y),
        };
        let mut motion = Self {
            limits: *limits,
            rtol,
            phases: own,
            starts,
            count,
            extremes,
            step: f64::NAN,
            nodes: [first; MOTION_NODES],
            len: 1,
            stepper: None,
        };
        motion.stepper = motion.start_phase(load, 0, y);
        motion
    }

    /// The end of the last phase \[s\].
    pub(super) fn duration(&self) -> f64 {
        match self.count {
            0 => 0.0,
            n => self.starts[n - 1].1 + self.phases[n - 1].1,
        }
    }

    fn rhs<'l, L: Load>(
        &self,
        load: &'l L,
        phase: usize,
    ) -> impl Fn(f64, [f64; 2]) -> [f64; 2] + 'l {
        phase_rhs(
            load,
            self.limits,
            self.starts[phase].0,
            self.phases[phase].0,
        )
    }

    fn start_phase<L: Load>(
        &self,
        load: &L,
        phase: usize,
        y: [f64; 2],
    ) -> Option<DormandPrince<2>> {
        (phase < self.count).then(|| {
            DormandPrince::new(
                &self.rhs(load, phase),
                0.0,
                y,
                self.phases[phase].1,
                self.rtol,
            )
            .first_step(self.step)
        })
    }

    fn global(&self, node: &MotionNode) -> f64 {
        self.starts[node.phase].1 + node.t
    }

    fn last(&self) -> MotionNode {
        self.nodes[self.len - 1]
    }

    /// Keeps `node` (the caller checked there is room).
    fn push(&mut self, node: MotionNode) {
        self.nodes[self.len] = node;
        self.len += 1;
    }

    /// Whether another step can be integrated and kept (two nodes where a phase ends).
    fn growing(&self) -> bool {
        self.stepper.is_some() && self.len + 2 <= MOTION_NODES
    }

    /// One more accepted step (the next phase started where one ends).
    fn advance<L: Load>(&mut self, load: &L) -> Result<(), OtgError> {
        let Some(mut stepper) = self.stepper else {
            return Ok(());
        };
        let prev = self.last();
        let phase = prev.phase;
        let rhs = self.rhs(load, phase);
        let (t, y, f) = stepper.step(&rhs)?;
        let mut range = prev.range;
        range.include(y);
        if let Some(extreme) =
            step_extreme(&rhs, &(prev.t, prev.y, prev.f), &(t, y, f), self.extremes)
        {
            range.include(extreme);
        }
        let done = stepper.done();
        if !done {
            self.step = t - prev.t;
        }
        self.stepper = Some(stepper);
        self.push(MotionNode {
            phase,
            t,
            y,
            f,
            range,
        });
        if done {
            self.stepper = self.start_phase(load, phase + 1, y);
            if self.stepper.is_some() {
                let tau = self.starts[phase + 1].0;
                self.push(MotionNode {
                    phase: phase + 1,
                    t: 0.0,
                    y,
                    f: [y[1], acceleration(load, &self.limits, y, tau)],
                    range,
                });
            }
        }
        Ok(())
    }

    /// Integrates on until the motion covers `t` \[s\] (or ends, or its buffer is full).
    pub(super) fn extend_to<L: Load>(&mut self, load: &L, t: f64) -> Result<(), OtgError> {
        while self.growing() && self.global(&self.last()) < t {
            self.advance(load)?;
        }
        Ok(())
    }

    /// The state at `t` \[s\], 0 ≤ `t` ≤ [`Self::duration`] (clamped), by a partial step
    /// from the last node at or before it.
    ///
    /// # Errors
    /// [`OtgError::Integration`] if the integration fails on the way.
    pub(super) fn at<L: Load>(&mut self, load: &L, t: f64) -> Result<MotionPoint, OtgError> {
        self.extend_to(load, t)?;
        self.at_kept(load, t)
    }

    /// [`Self::at`] on the part integrated so far (on from its last kept node beyond it).
    ///
    /// # Errors
    /// [`OtgError::Integration`] if the integration beyond the kept nodes fails.
    pub(super) fn at_kept<L: Load>(&self, load: &L, t: f64) -> Result<MotionPoint, OtgError> {
        let t = t.clamp(0.0, self.duration());
        let kept = &self.nodes[..self.len];
        let i = kept.partition_point(|n| self.global(n) <= t).max(1) - 1;
        let mut node = kept[i];
        if i + 1 == self.len && self.stepper.is_some() && t > self.global(&node) {
            // Beyond the kept nodes (the buffer is full): on from the last kept one.
            node = self.run_to(load, node, t)?;
        }
        let phase = node.phase;
        let local = (t - self.starts[phase].1).clamp(0.0, self.phases[phase].1.max(0.0));
        let torque = self.starts[phase].0 + self.phases[phase].0 * local;
        let h = local - node.t;
        if h <= 0.0 {
            return Ok(MotionPoint {
                y: node.y,
                torque,
                slope: node.f,
                range: node.range,
            });
        }
        let rhs = self.rhs(load, phase);
        let (y, _, f) = dormand_prince_step(&rhs, node.t, node.y, h, node.f, [self.rtol; 2]);
        let mut range = node.range;
        range.include(y);
        if let Some(extreme) = step_extreme(
            &rhs,
            &(node.t, node.y, node.f),
            &(local, y, f),
            self.extremes,
        ) {
            range.include(extreme);
        }
        Ok(MotionPoint {
            y,
            torque,
            slope: f,
            range,
        })
    }

    /// From `node` on to the last node at or before `t` of a fresh integration (not kept).
    fn run_to<L: Load>(
        &self,
        load: &L,
        mut node: MotionNode,
        t: f64,
    ) -> Result<MotionNode, OtgError> {
        loop {
            let phase = node.phase;
            let rhs = self.rhs(load, phase);
            let span = self.phases[phase].1 - node.t;
            let mut stepper = DormandPrince::new(&rhs, node.t, node.y, span, self.rtol);
            while !stepper.done() {
                let (s, y, f) = stepper.step(&rhs)?;
                if self.starts[phase].1 + s > t {
                    return Ok(node);
                }
                let mut range = node.range;
                range.include(y);
                if let Some(extreme) =
                    step_extreme(&rhs, &(node.t, node.y, node.f), &(s, y, f), self.extremes)
                {
                    range.include(extreme);
                }
                node = MotionNode {
                    phase,
                    t: s,
                    y,
                    f,
                    range,
                };
            }
            if phase + 1 >= self.count || self.starts[phase + 1].1 > t {
                return Ok(node);
            }
            let tau = self.starts[phase + 1].0;
            node = MotionNode {
                phase: phase + 1,
                t: 0.0,
                f: [node.y[1], acceleration(load, &self.limits, node.y, tau)],
                ..node
            };
        }
    }

    /// The kept nodes of phase `phase` so far, as (time \[s\], [θ, ω], [ω, θ̈]) from the
    /// motion's start.
    pub(super) fn phase_nodes(&self, phase: usize) -> impl Iterator<Item = Node<2>> + '_ {
        self.nodes[..self.len]
            .iter()
            .filter(move |n| n.phase == phase)
            .map(|n| (self.global(n), n.y, n.f))
    }

    /// Integrates one more step; `false` once the motion has ended (or its buffer is full).
    pub(super) fn grow<L: Load>(&mut self, load: &L) -> Result<bool, OtgError> {
        if !self.growing() {
            return Ok(false);
        }
        self.advance(load)?;
        Ok(true)
    }
}
