//! The phase-plane sweeps. With x = ṡ² and u = s̈ (dx/ds = 2u), every constraint bounds u
//! linearly in x: u ∈ [α(s, x), β(s, x)], the slowest constraint governing at each point.
//!
//! 1. Backward from rest at the end, the *controllable bound* B(s): the largest x at s
//!    from which the end can still be reached. It follows the braking curve dx/ds = 2α
//!    backward; where that meets the maximum-velocity curve (MVC) it slides along the MVC
//!    for as long as the MVC falls (going backward) no faster than full braking allows
//!    (MVC' ≥ 2α), and leaves it by the braking curve where that fails — the tangent,
//!    singular (zero-inertia) and velocity-limit switching points of Pham (2014) and of
//!    Shiller and Lu (1992) are the points where B leaves the MVC.
//! 2. Forward from rest at the start, the profile F(s): the accelerating curve
//!    dx/ds = 2β until it meets B, then B for as long as following it is feasible (on
//!    braking curves always; on the MVC while MVC' ≤ 2β, a cruise along a speed limit),
//!    then the accelerating curve again.
//!
//! F is the time-optimal profile: no feasible profile lies above it (the continuous form of
//! the reachability argument of TOPP-RA). Curves are integrated by adaptive
//! Dormand–Prince 8(5) steps; where a curve meets its bound is located on the cubic
//! Hermite interpolant of its step by the Illinois method; the ends of slides are roots of
//! the slide conditions, marched in steps of S/[`SLIDE_STEPS`] and refined the same way.

use alloc::vec::Vec;

use super::PathError;
use super::model::{Binding, CeilingBy, Evaluator, PathDynamics};
use crate::math::sqrt;
use crate::numerics::{DormandPrince, dormand_prince_step};

/// How a stretch of the profile moves.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Motion {
    /// The largest acceleration the limits allow.
    Accelerate,
    /// The largest braking the limits allow.
    Brake,
    /// Along the maximum-velocity curve (a speed limit, or a constraint with a = 0).
    Slide,
}

/// A point of a profile: path parameter s, x = ṡ², the path acceleration u = s̈ applied
/// from it (dx/ds = 2u) and the limit that sets u.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Node {
    pub(super) s: f64,
    pub(super) x: f64,
    pub(super) u: f64,
    pub(super) by: Option<Binding>,
    pub(super) motion: Motion,
    /// Time of the interval from this node to the next (larger s), where the integration
    /// gave it; NaN where the trajectory integrates it on the interpolant.
    pub(super) dt_next: f64,
}

/// x and dx/ds at `s` on the cubic Hermite interpolant between `n0` and `n1` (s₀ < s₁).
pub(super) fn hermite(n0: &Node, n1: &Node, s: f64) -> (f64, f64) {
    let h = n1.s - n0.s;
    if h <= 0.0 {
        // A zero-length interval (a meeting at a node): its end.
        return (n1.x, 2.0 * n1.u);
    }
    let t = (s - n0.s) / h;
    let (m0, m1) = (2.0 * n0.u * h, 2.0 * n1.u * h);
    let (t2, t3) = (t * t, t * t * t);
    let x = (2.0 * t3 - 3.0 * t2 + 1.0) * n0.x
        + (t3 - 2.0 * t2 + t) * m0
        + (-2.0 * t3 + 3.0 * t2) * n1.x
        + (t3 - t2) * m1;
    let dx = ((6.0 * t2 - 6.0 * t) * n0.x
        + (3.0 * t2 - 4.0 * t + 1.0) * m0
        + (-6.0 * t2 + 6.0 * t) * n1.x
        + (3.0 * t2 - 2.0 * t) * m1)
        / h;
    (x, dx)
}

/// Relative tolerance of the curve integration: the duration to about 1e-9 and the
/// Hermite interpolant between steps to about 1e-9.
const CURVE_RTOL: f64 = 1e-8;

/// Root tolerance of the meeting and leaving points, relative to S.
const ROOT_TOLERANCE: f64 = 1e-13;

/// Steps per path length of the march along a slide of the MVC.
pub(super) const SLIDE_STEPS: f64 = 32.0;

/// The first nudge past a point where a curve leaving the MVC meets it again at once,
/// relative to S (growing tenfold per retry up to [`MAX_NUDGE`]).
const NUDGE: f64 = 1e-9;

/// The largest nudge, relative to S.
const MAX_NUDGE: f64 = 1e-3;

/// Where the slide conditions take the window: this fraction below the MVC.
const BELOW: f64 = 1e-6;

/// Step of the one-sided differences of the MVC's slope, relative to S.
const SLOPE_STEP: f64 = 1e-6;

/// Most pieces (curves and slides) of one sweep.
pub const MAX_PIECES: usize = 256;

/// Most nodes of one profile.
pub const MAX_NODES: usize = 200_000;

/// A curve that meets its bound within this distance of its start (relative to S) is a
/// graze at its own starting point, not a meeting.
const GRAZE: f64 = 1e-9;

/// Relative slack of a curve's meeting with its bound (rounding at tangent points).
const EVENT_RTOL: f64 = 1e-12;

/// The Illinois root of `g` between `lo` and `hi`, kept within them: where `g` is not
/// finite there (a zero-inertia point) the method's answer may not be, and the middle of
/// the bracket is taken instead.
fn root(g: impl Fn(f64) -> f64, lo: f64, hi: f64, tolerance: f64) -> f64 {
    let (g_lo, g_hi) = (guarded(&g, lo), guarded(&g, hi));
    root_from(g, (lo, g_lo), (hi, g_hi), tolerance)
}

/// `g` at `x`, NaN where `x` is not finite.
fn guarded(g: &impl Fn(f64) -> f64, x: f64) -> f64 {
    if x.is_finite() { g(x) } else { f64::NAN }
}

/// [`root`] with `g` at the ends of the bracket known (as `g` gives them).
fn root_from(
    g: impl Fn(f64) -> f64,
    (lo, g_lo): (f64, f64),
    (hi, g_hi): (f64, f64),
    tolerance: f64,
) -> f64 {
    let r = crate::numerics::illinois_from(|x| guarded(&g, x), lo, hi, g_lo, g_hi, tolerance);
    if r.is_finite() && r >= lo.min(hi) && r <= lo.max(hi) {
        r
    } else {
        0.5 * (lo + hi)
    }
}

/// Which extreme acceleration a curve applies.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Extreme {
    /// β, forward.
    Accelerate,
    /// α, backward.
    Brake,
}

/// A piece of the controllable bound B.
enum Piece {
    /// A braking curve, nodes in increasing s.
    Curve(Vec<Node>),
    /// The MVC over [from, to].
    Slide { from: f64, to: f64 },
}

impl Piece {
    fn span(&self) -> (f64, f64) {
        match self {
            Self::Curve(n) => (n[0].s, n[n.len() - 1].s),
            Self::Slide { from, to } => (*from, *to),
        }
    }
}

/// The controllable bound B(s), pieces in increasing s covering [0, S].
pub(super) struct Bound {
    pieces: Vec<Piece>,
}

/// Value and slope on a node list (increasing s) at `s`.
fn on_nodes(nodes: &[Node], s: f64) -> (f64, f64) {
    let i = nodes
        .partition_point(|n| n.s <= s)
        .clamp(1, nodes.len().max(2) - 1);
    if nodes.len() == 1 {
        return (nodes[0].x, 2.0 * nodes[0].u);
    }
    hermite(&nodes[i - 1], &nodes[i], s)
}

impl Bound {
    fn piece_at(&self, s: f64) -> usize {
        self.pieces
            .partition_point(|p| p.span().1 < s)
            .min(self.pieces.len() - 1)
    }

    /// B(s).
    fn at<D: PathDynamics<K>, const K: usize>(&self, ev: &Evaluator<'_, D, K>, s: f64) -> f64 {
        match &self.pieces[self.piece_at(s)] {
            Piece::Curve(nodes) => on_nodes(nodes, s).0,
            Piece::Slide { .. } => ev.ceiling(s).0,
        }
    }
}

/// One-sided second-order slope of the MVC at `s`, from the side `dir` (−1 left, +1
/// right; the other side where this one leaves [0, S]).
fn ceiling_slope<D: PathDynamics<K>, const K: usize>(
    ev: &Evaluator<'_, D, K>,
    s: f64,
    dir: f64,
) -> f64 {
    let length = ev.length;
    let mut h = dir * SLOPE_STEP * length;
    if !(0.0..=length).contains(&(s + 2.0 * h)) {
        h = -h;
    }
    let f0 = ev.ceiling(s).0;
    let f1 = ev.ceiling(s + h).0;
    let f2 = ev.ceiling(s + 2.0 * h).0;
    (-3.0 * f0 + 4.0 * f1 - f2) / (2.0 * h)
}

/// Slope of the ceiling set by `by` alone at `s` (central difference, or one-sided at
/// the ends of the path).
fn binding_slope<D: PathDynamics<K>, const K: usize>(
    ev: &Evaluator<'_, D, K>,
    s: f64,
    by: CeilingBy,
) -> f64 {
    let h = SLOPE_STEP * ev.length;
    let (a, b) = ((s - h).max(0.0), (s + h).min(ev.length));
    (ev.ceiling_of(b, by) - ev.ceiling_of(a, by)) / (b - a)
}

/// The parameter σ along a curve from (s0, x0) towards `end`: from rest σ = √|s − s0|, in
/// which both x ≈ 2|u₀| σ² and dt/dσ = 2σ/√x are regular; otherwise σ = |s − s0|.
#[derive(Debug, Clone, Copy)]
struct Sigma {
    s0: f64,
    /// +1 towards larger s, −1 towards smaller.
    dir: f64,
    from_rest: bool,
    length: f64,
}

impl Sigma {
    fn new(s0: f64, x0: f64, end: f64, length: f64) -> Self {
        Self {
            s0,
            dir: if end > s0 { 1.0 } else { -1.0 },
            from_rest: x0 <= 0.0,
            length,
        }
    }

    /// σ at `end`.
    fn span(&self, end: f64) -> f64 {
        if self.from_rest {
            sqrt((end - self.s0).abs())
        } else {
            (end - self.s0).abs()
        }
    }

    /// s(σ), within [0, S].
    fn s(&self, sigma: f64) -> f64 {
        let d = if self.from_rest { sigma * sigma } else { sigma };
        (self.s0 + self.dir * d).clamp(0.0, self.length)
    }

    /// |ds/dσ|.
    fn stretch(&self, sigma: f64) -> f64 {
        if self.from_rest { 2.0 * sigma } else { 1.0 }
    }
}

/// The extreme acceleration at (s, x) and the limit that sets it. Above the ceiling where
/// the window closes the window is empty and, near a zero-inertia point, its ends move
/// steeply with x: evaluated at most on that ceiling, the curve's slope stays regular
/// there.
fn extreme_at<D: PathDynamics<K>, const K: usize>(
    ev: &Evaluator<'_, D, K>,
    extreme: Extreme,
    s: f64,
    x: f64,
) -> (f64, Option<Binding>) {
    let (alpha, beta, by_a, by_b) = ev.window_within(s, x);
    match extreme {
        Extreme::Accelerate => (beta, by_b),
        Extreme::Brake => (alpha, by_a),
    }
}

/// Appends `node`, within [`MAX_NODES`].
fn push<E>(nodes: &mut Vec<Node>, node: Node) -> Result<(), PathError<E>> {
    if nodes.len() >= MAX_NODES {
        return Err(PathError::WorkLimit {
            what: "profile nodes",
            limit: MAX_NODES,
        });
    }
    nodes.push(node);
    Ok(())
}

/// The time of the interval just integrated, set on its node on the side of larger s.
fn set_dt(nodes: &mut [Node], dir: f64, dt: f64) {
    let n = nodes.len();
    if dir > 0.0 {
        nodes[n - 2].dt_next = dt;
    } else {
        nodes[n - 1].dt_next = dt;
    }
}

/// A state of the curve's integration: σ, [x, t] and their slopes.
type Step = (f64, [f64; 2], [f64; 2]);

/// Where the curve passes above `bound` inside the step from `a` to `b` (σ of the whole
/// curve up to `span`; `f` the curve's right-hand side): the root of the gap on the cubic
/// Hermite interpolant in σ of x (past a graze at the curve's start), refined once by
/// integrating from `a` to that root and taking the root again on the interpolant of
/// the part that holds it, whose end is then close to it (the interpolant's error
/// vanishes at its ends like the square of the distance; a long step's interpolant
/// alone missed the meeting with the speed limit by 8e-6 of the delta robot's reference
/// line); the time there on the same interpolant of t. Returns σ and t of the meeting.
fn meeting<D: PathDynamics<K>, const K: usize>(
    ev: &Evaluator<'_, D, K>,
    sig: &Sigma,
    span: f64,
    f: &impl Fn(f64, [f64; 2]) -> [f64; 2],
    (a, b): (Step, Step),
    bound: &impl Fn(f64) -> f64,
) -> Result<(f64, f64), PathError<D::Error>> {
    let lo = a.0.max(GRAZE * span).min(b.0);
    let on = |(sa, ya, ka): Step, (sb, yb, kb): Step, c: usize| {
        let end = |x: f64, slope: f64, at: f64| Node {
            s: at,
            x,
            u: 0.5 * slope * (sb - sa),
            by: None,
            motion: Motion::Slide,
            dt_next: 0.0,
        };
        let (na, nb) = (end(ya[c], ka[c], 0.0), end(yb[c], kb[c], 1.0));
        move |sg: f64| hermite(&na, &nb, (sg - sa) / (sb - sa)).0
    };
    let first_root = |a: Step, b: Step| {
        let x = on(a, b, 0);
        let gap = |sg: f64| x(sg) - bound(sig.s(sg));
        let lo = lo.max(a.0);
        if gap(lo) > 0.0 {
            lo
        } else {
            root(gap, lo, b.0, ROOT_TOLERANCE * span)
        }
    };
    let hit = first_root(a, b);
    let (a, b, hit) = if hit > lo && hit < b.0 {
        let (y, _, k) = dormand_prince_step(f, a.0, a.1, hit - a.0, a.2, [CURVE_RTOL; 2]);
        let m = (hit, y, k);
        ev.check()?;
        if y[0] > bound(sig.s(hit)) {
            (a, m, first_root(a, m))
        } else {
            (m, b, first_root(m, b))
        }
    } else {
        (a, b, hit)
    };
    ev.check()?;
    Ok((hit, on(a, b, 1)(hit)))
}

/// The time offset the integration starts at: of the order of the curve's duration, so
/// that the relative error control holds the time to an absolute tolerance.
fn time_offset(sig: &Sigma, end: f64, x0: f64, u0: f64) -> f64 {
    let offset = if sig.from_rest {
        sqrt(2.0 * (end - sig.s0).abs() / u0.abs())
    } else {
        (end - sig.s0).abs() / sqrt(x0)
    };
    if offset.is_finite() && offset > 0.0 {
        offset
    } else {
        1.0
    }
}

/// Integrates the extreme curve from (`s0`, `x0`) towards `end`, appending its nodes in
/// the order met (the first is the start), until it passes above `bound`: then the last
/// node is the meeting point (x on the bound) and its s is returned.
///
/// The state is [x, t] with t the time along the curve, in the parameter [`Sigma`]; each
/// node's `dt_next` is the time of the interval it bounds on the side of larger s.
fn curve<D: PathDynamics<K>, const K: usize>(
    ev: &Evaluator<'_, D, K>,
    (s0, x0): (f64, f64),
    end: f64,
    extreme: Extreme,
    bound: &impl Fn(f64) -> f64,
    nodes: &mut Vec<Node>,
) -> Result<Option<f64>, PathError<D::Error>> {
    let sig = Sigma::new(s0, x0, end, ev.length);
    let span = sig.span(end);
    let f = |sigma: f64, y: [f64; 2]| {
        let u = extreme_at(ev, extreme, sig.s(sigma), y[0]).0;
        let ds = sig.stretch(sigma);
        // dx/dσ = 2u ds/dσ along the direction of travel; dt/dσ = |ds/dσ|/√x, at rest the
        // limit 2/√(2|u|) of 2σ/√x.
        let dt = if y[0] > 0.0 && (sigma > 0.0 || !sig.from_rest) {
            ds / sqrt(y[0])
        } else {
            2.0 / sqrt(2.0 * u.abs())
        };
        [sig.dir * 2.0 * u * ds, dt]
    };
    let motion = match extreme {
        Extreme::Accelerate => Motion::Accelerate,
        Extreme::Brake => Motion::Brake,
    };
    let node = |s: f64, x: f64| {
        let (u, by) = extreme_at(ev, extreme, s, x);
        Node {
            s,
            x,
            u,
            by,
            motion,
            dt_next: f64::NAN,
        }
    };
    let start = node(s0, x0);
    push(nodes, start)?;
    if span == 0.0 {
        return Ok(None);
    }
    let offset = time_offset(&sig, end, x0, start.u);
    let mut stepper = DormandPrince::new(&f, 0.0, [x0, offset], span, CURVE_RTOL);
    let mut prev = (0.0, [x0, offset], stepper.slope());
    while !stepper.done() {
        let (sigma, y, k) = match stepper.step(&f) {
            Ok(step) => step,
            Err(e) => {
                ev.check()?;
                return Err(PathError::Stalled {
                    s: sig.s(e.at),
                    step: e.step,
                });
            }
        };
        ev.check()?;
        let (s, x) = (sig.s(sigma), y[0]);
        let limit = bound(s);
        ev.check()?;
        if x > limit * (1.0 + EVENT_RTOL) && sigma > GRAZE * span {
            let (hit, t_hit) = meeting(ev, &sig, span, &f, (prev, (sigma, y, k)), bound)?;
            let s_hit = sig.s(hit);
            push(nodes, node(s_hit, bound(s_hit)))?;
            set_dt(nodes, sig.dir, t_hit - prev.1[1]);
            ev.check()?;
            return Ok(Some(s_hit));
        }
        push(nodes, node(s, x.max(0.0)))?;
        set_dt(nodes, sig.dir, y[1] - prev.1[1]);
        prev = (sigma, y, k);
    }
    Ok(None)
}

/// From `from` towards `to` along the MVC, the first point where `keeps` turns negative
/// (NaN counts as negative); `to` if it never does.
fn slide_end<D: PathDynamics<K>, const K: usize>(
    ev: &Evaluator<'_, D, K>,
    from: f64,
    to: f64,
    keeps: &impl Fn(f64) -> f64,
) -> Result<f64, PathError<D::Error>> {
    let fails = |v: f64| v.is_nan() || v < 0.0;
    let first = keeps(from);
    if fails(first) {
        ev.check()?;
        return Ok(from);
    }
    let step = ev.length / SLIDE_STEPS;
    let dir = if to > from { 1.0 } else { -1.0 };
    let mut prev = (from, first);
    let mut prev_by = ev.ceiling(from).1;
    let before = 3.0 * SLOPE_STEP * ev.length;
    let tolerance = ROOT_TOLERANCE * ev.length;
    loop {
        let next = if (to - prev.0).abs() <= step {
            to
        } else {
            prev.0 + dir * step
        };
        let value = keeps(next);
        // Between two samples the limit that sets the MVC may change, and the MVC turn too
        // steeply for the slide on either side of such a change (a corner of two pairs of
        // torque limits, a speed limit rising steeply where a joint reverses just before
        // one): each change is checked in order, on the side the slide comes from (where
        // the difference stencil lies before it) and at the change itself, and the slide
        // ends at the first failure (the root on the stretch of one limit before it).
        let by = ev.ceiling(next).1;
        let (changes, count) = kinks(ev, (prev.0, prev_by), (next, by))?;
        let mut stretch = prev;
        for &(at, _) in &changes[..count] {
            let approach = at - dir * before;
            if (approach - stretch.0) * dir > 0.0 {
                let v = keeps(approach);
                if fails(v) {
                    ev.check()?;
                    return Ok(root_from(keeps, stretch, (approach, v), tolerance));
                }
            }
            let v = keeps(at);
            if fails(v) {
                ev.check()?;
                return Ok(at);
            }
            stretch = (at, v);
        }
        if fails(value) {
            ev.check()?;
            // The bracket's ends are known: the root search starts from them.
            return Ok(root_from(keeps, stretch, (next, value), tolerance));
        }
        if next == to {
            return Ok(to);
        }
        prev = (next, value);
        prev_by = by;
    }
}

/// The controllable bound B by the backward sweep.
pub(super) fn backward<D: PathDynamics<K>, const K: usize>(
    ev: &Evaluator<'_, D, K>,
) -> Result<Bound, PathError<D::Error>> {
    let length = ev.length;
    let ceiling = |s: f64| ev.ceiling(s).0;
    // Sliding backward needs the MVC's left slope ≥ 2α just below it (at a zero-inertia
    // point the window opens steeply below the MVC, where it is a point).
    let keeps = |s: f64| {
        let x = ev.ceiling(s).0;
        let alpha = ev.window(s, x * (1.0 - BELOW)).0;
        ceiling_slope(ev, s, -1.0) - 2.0 * alpha
    };
    let mut pieces = Vec::new();
    let (mut s, mut x) = (length, 0.0);
    for _ in 0..MAX_PIECES {
        let mut nodes = Vec::new();
        let mut hit = curve(ev, (s, x), 0.0, Extreme::Brake, &ceiling, &mut nodes)?;
        // A curve leaving the MVC that meets it again at once left on the wrong side of a
        // zero-inertia point (where α on the MVC jumps): start it a little further on.
        let mut nudge = NUDGE * length;
        while let Some(s_hit) = hit
            && x > 0.0
            && s - s_hit < NUDGE * length
        {
            if nudge > MAX_NUDGE * length || s - nudge <= 0.0 {
                return Err(PathError::Stalled { s, step: nudge });
            }
            let from = s - nudge;
            pieces.push(Piece::Slide { from, to: s });
            (s, x) = (from, ceiling(from));
            ev.check()?;
            nodes.clear();
            hit = curve(ev, (s, x), 0.0, Extreme::Brake, &ceiling, &mut nodes)?;
            nudge *= 10.0;
        }
        nodes.reverse();
        pieces.push(Piece::Curve(nodes));
        let Some(s_hit) = hit else {
            pieces.reverse();
            return Ok(Bound { pieces });
        };
        let s_leave = slide_end(ev, s_hit, 0.0, &keeps)?;
        pieces.push(Piece::Slide {
            from: s_leave,
            to: s_hit,
        });
        if s_leave <= 0.0 {
            pieces.reverse();
            return Ok(Bound { pieces });
        }
        s = s_leave;
        x = ceiling(s_leave);
        ev.check()?;
    }
    Err(PathError::WorkLimit {
        what: "pieces of the backward sweep",
        limit: MAX_PIECES,
    })
}

/// The profile by the forward sweep under the controllable bound `bound`.
pub(super) fn forward<D: PathDynamics<K>, const K: usize>(
    ev: &Evaluator<'_, D, K>,
    bound: &Bound,
) -> Result<Vec<Node>, PathError<D::Error>> {
    let length = ev.length;
    let mut out = Vec::new();
    let (mut s, mut x) = (0.0, 0.0);
    let below = |s: f64| bound.at(ev, s);
    for _ in 0..MAX_PIECES {
        let mark = out.len();
        let mut hit = curve(ev, (s, x), length, Extreme::Accelerate, &below, &mut out)?;
        // As in the backward sweep: a curve that meets B at once is nudged on along it.
        let mut nudge = NUDGE * length;
        while let Some(s_hit) = hit
            && x > 0.0
            && s_hit - s < NUDGE * length
        {
            if nudge > MAX_NUDGE * length || s + nudge >= length {
                return Err(PathError::Stalled { s, step: nudge });
            }
            out.truncate(mark);
            let to = s + nudge;
            sample_slide(ev, s, to, &mut out)?;
            (s, x) = (to, ev.ceiling(to).0);
            ev.check()?;
            hit = curve(ev, (s, x), length, Extreme::Accelerate, &below, &mut out)?;
            nudge *= 10.0;
        }
        let Some(s_hit) = hit else {
            let end = out[out.len() - 1];
            return Err(PathError::Unverified {
                s: end.s,
                what: "the speed² where the forward sweep reaches the end without meeting the braking curve",
                value: end.x,
            });
        };
        match follow(ev, bound, s_hit, &mut out)? {
            None => return Ok(out),
            Some(s_leave) => {
                s = s_leave;
                x = ev.ceiling(s_leave).0;
                ev.check()?;
            }
        }
    }
    Err(PathError::WorkLimit {
        what: "pieces of the forward sweep",
        limit: MAX_PIECES,
    })
}

/// Follows B from `from`, appending nodes, to the end (`None`) or to the point on a slide
/// where following stops being feasible (returned).
fn follow<D: PathDynamics<K>, const K: usize>(
    ev: &Evaluator<'_, D, K>,
    bound: &Bound,
    from: f64,
    out: &mut Vec<Node>,
) -> Result<Option<f64>, PathError<D::Error>> {
    // Following the MVC forward needs its right slope ≤ 2β on it.
    let keeps = |s: f64| {
        let x = ev.ceiling(s).0;
        let beta = ev.window(s, x * (1.0 - BELOW)).1;
        2.0 * beta - ceiling_slope(ev, s, 1.0)
    };
    for piece in &bound.pieces[bound.piece_at(from)..] {
        let (a, b) = piece.span();
        let start = from.max(a);
        match piece {
            Piece::Curve(nodes) => {
                if start <= nodes[0].s {
                    // The whole curve: its nodes keep their integrated times.
                    out.extend(nodes.iter());
                } else if start < b {
                    let (x, _) = on_nodes(nodes, start);
                    let (alpha, _, by, _) = ev.window(start, x);
                    out.push(Node {
                        s: start,
                        x,
                        u: alpha,
                        by,
                        motion: Motion::Brake,
                        dt_next: f64::NAN,
                    });
                    out.extend(nodes.iter().filter(|n| n.s > start));
                }
            }
            Piece::Slide { to, .. } => {
                let end = slide_end(ev, start, *to, &keeps)?;
                sample_slide(ev, start, end, out)?;
                if end < *to {
                    return Ok(Some(end));
                }
            }
        }
        if out.len() > MAX_NODES {
            return Err(PathError::WorkLimit {
                what: "profile nodes",
                limit: MAX_NODES,
            });
        }
    }
    ev.check()?;
    Ok(None)
}

/// Relative tolerance of the Hermite interpolant along a slide.
const SLIDE_RTOL: f64 = 1e-10;

/// Deepest bisection of a slide interval.
const SLIDE_DEPTH: usize = 12;

/// Nodes along the MVC over [a, b] (a < b): initial points every S/8, a node pair at
/// each change of the limit that sets the MVC (located by the Illinois method on the two
/// limits' curves), and bisection until the Hermite interpolant meets the MVC at the
/// middle of every interval within [`SLIDE_RTOL`].
fn sample_slide<D: PathDynamics<K>, const K: usize>(
    ev: &Evaluator<'_, D, K>,
    a: f64,
    b: f64,
    out: &mut Vec<Node>,
) -> Result<(), PathError<D::Error>> {
    if b <= a {
        return Ok(());
    }
    let node = |s: f64, by: CeilingBy| slide_node(ev, s, by);
    let n = crate::math::ceil((b - a) / (ev.length / 8.0)).max(1.0) as usize;
    let mut prev_s = a;
    let mut prev_by = ev.ceiling(a).1;
    let mut left = node(a, prev_by);
    for i in 1..=n {
        let s = if i == n {
            b
        } else {
            a + (b - a) * i as f64 / n as f64
        };
        let by = ev.ceiling(s).1;
        ev.check()?;
        let (changes, count) = kinks(ev, (prev_s, prev_by), (s, by))?;
        for &(kink, next) in &changes[..count] {
            // The corner as two nodes at one s, each with its own limit's slope (the
            // interpolant up to it must take the slope of the limit it follows).
            let right = node(kink, prev_by);
            refine(ev, &left, &right, prev_by, 0, out)?;
            push(out, right)?;
            left = node(kink, next);
            prev_by = next;
        }
        let right = node(s, by);
        refine(ev, &left, &right, by, 0, out)?;
        left = right;
        (prev_s, prev_by) = (s, by);
    }
    out.push(left);
    ev.check()
}

/// Most changes of the limit that sets the MVC between two samples of a slide.
const MAX_KINKS: usize = 16;

/// The changes [`kinks`] finds: where each is and the limit after it, and how many.
type Kinks = ([(f64, CeilingBy); MAX_KINKS], usize);

/// Every change of the limit that sets the MVC from `from` (s and that limit) to `to`, in
/// order of travel: where each is and the limit after it (the first `count` entries), the
/// last being `to.1`.
///
/// # Errors
/// [`PathError::WorkLimit`] past [`MAX_KINKS`] changes; the dynamics' fault if one is met.
fn kinks<D: PathDynamics<K>, const K: usize>(
    ev: &Evaluator<'_, D, K>,
    from: (f64, CeilingBy),
    to: (f64, CeilingBy),
) -> Result<Kinks, PathError<D::Error>> {
    let mut changes = [(0.0, CeilingBy::None); MAX_KINKS];
    let mut at = from;
    for (count, slot) in changes.iter_mut().enumerate() {
        if at.1 == to.1 {
            return Ok((changes, count));
        }
        at = kink(ev, at, to);
        ev.check()?;
        *slot = at;
    }
    if at.1 == to.1 {
        return Ok((changes, MAX_KINKS));
    }
    Err(PathError::WorkLimit {
        what: "changes of the limit that sets the MVC between two samples of a slide",
        limit: MAX_KINKS,
    })
}

/// Where the limit `from.1` that sets the MVC at `from.0` stops setting it on the way
/// to `to.0` (set by `to.1` there), and the limit that sets it after that point. First
/// the root of the difference of the two limits' ceilings, taken if the MVC is set by
/// both there (to 1e-6) and by `from.1` just before it; else — a third limit lower than
/// both on the way, or a pair of rows whose ceiling passes through a pole, where the
/// difference changes sign without a root — bisection on which limit sets the MVC, to
/// [`ROOT_TOLERANCE`].
fn kink<D: PathDynamics<K>, const K: usize>(
    ev: &Evaluator<'_, D, K>,
    from: (f64, CeilingBy),
    to: (f64, CeilingBy),
) -> (f64, CeilingBy) {
    let tolerance = ROOT_TOLERANCE * ev.length;
    let gap = |t: f64| ev.ceiling_of(t, from.1) - ev.ceiling_of(t, to.1);
    let at = root(gap, from.0, to.0, tolerance);
    let (mvc, _) = ev.ceiling(at);
    let agrees = |x: f64| (x - mvc).abs() <= 1e-6 * mvc.abs();
    let just_before = at - (to.0 - from.0).signum() * 16.0 * tolerance;
    if agrees(ev.ceiling_of(at, from.1))
        && agrees(ev.ceiling_of(at, to.1))
        && ev.ceiling(just_before).1 == from.1
    {
        return (at, to.1);
    }
    let (mut lo, mut hi) = (from.0, to.0);
    // At most ~60 halvings from a bracket of the path's length to the tolerance.
    while (hi - lo).abs() > tolerance {
        let mid = 0.5 * (lo + hi);
        if mid == lo || mid == hi {
            break;
        }
        if ev.ceiling(mid).1 == from.1 {
            lo = mid;
        } else {
            hi = mid;
        }
    }
    (hi, ev.ceiling(hi).1)
}

/// A node on the MVC at `s` from the limit `by`, its slope by central difference; where
/// that limit's own formula is not finite (a pair of rows through a zero-inertia point)
/// the MVC itself and its one-sided slope.
fn slide_node<D: PathDynamics<K>, const K: usize>(
    ev: &Evaluator<'_, D, K>,
    s: f64,
    by: CeilingBy,
) -> Node {
    let (mut x, mut slope) = (ev.ceiling_of(s, by), binding_slope(ev, s, by));
    if !(x.is_finite() && slope.is_finite()) {
        x = ev.ceiling(s).0;
        slope = ceiling_slope(ev, s, 1.0);
    }
    Node {
        s,
        x,
        u: 0.5 * slope,
        by: by.binding(),
        motion: Motion::Slide,
        dt_next: f64::NAN,
    }
}

/// Appends `left` and the nodes strictly between it and `right` along the ceiling `by`.
fn refine<D: PathDynamics<K>, const K: usize>(
    ev: &Evaluator<'_, D, K>,
    left: &Node,
    right: &Node,
    by: CeilingBy,
    depth: usize,
    out: &mut Vec<Node>,
) -> Result<(), PathError<D::Error>> {
    if out.len() >= MAX_NODES {
        return Err(PathError::WorkLimit {
            what: "profile nodes",
            limit: MAX_NODES,
        });
    }
    if right.s <= left.s {
        return Ok(());
    }
    let mid = 0.5 * (left.s + right.s);
    let (guess, _) = hermite(left, right, mid);
    let close = |x: f64| (guess - x).abs() <= SLIDE_RTOL * x.abs().max(left.x).max(right.x);
    // The limit's value at the middle decides; its slope (two more evaluations) is needed
    // only for a middle that becomes a node.
    let x = ev.ceiling_of(mid, by);
    if depth >= SLIDE_DEPTH || (x.is_finite() && close(x)) {
        out.push(*left);
        return Ok(());
    }
    let middle = slide_node(ev, mid, by);
    if close(middle.x) {
        out.push(*left);
        return Ok(());
    }
    refine(ev, left, &middle, by, depth + 1, out)?;
    refine(ev, &middle, right, by, depth + 1, out)
}
