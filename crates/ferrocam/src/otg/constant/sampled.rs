//! Sampled mode: the construction of Bäckström (2014) on the zero-order-hold axis (§3.2–§3.3,
//! §3.7).
//!
//! 1. Forward from the start the maximal sampled path (u_pmax, [`step_forward`] with u_max).
//! 2. From each forward sample, the braking search: the synchronisation u_min (eq. 2.73)
//!    followed by the backward path into the goal speed with zero torque — computed as the
//!    fastest exact sampled braking from that state, i.e. the minimal path with the goal
//!    speed as its speed limit, which aligns torque and speed (eq. 2.68–2.72) and returns
//!    the position where the braking ends.
//! 3. Lock to first (§3.7): for a length of n samples, starting at n = ceil(T/h) with T the
//!    continuous optimum, take the last forward sample i whose braking — padded with the
//!    goal speed to n samples — does not pass the goal position. The switch lies inside
//!    sample i: bisect the torque rate of that sample for two braking trajectories that
//!    bracket the goal position at sample n. Both are exact sampled trajectories from the
//!    start; their interpolation with the constant that puts sample n exactly on the goal
//!    is again exact (the dynamics are linear) and within the limits (they are convex).
//!    Where the error is not monotone in that torque rate and the tails below cannot
//!    bracket either, the torque rate of samples i − 3 to i + 1 on a grid: the nearest
//!    errors below and above the goal make the pair (two trajectories of n samples are all
//!    the interpolation needs).
//!    If no pair exists (or the patch breaks a limit), the same search runs on forward
//!    paths that start with 1, 2, 3, 4, 6 or 8 samples of the minimal path (u_pmin): a
//!    dip at the start gives the fractional sample away where every tail from the
//!    maximal path arrives early or breaks a limit.
//!    If none succeeds, n + 1 to n + 7 are tried (each with the dips too); beyond,
//!    where the feasible lengths can be blocked for many samples, n + 15, n + 31, …,
//!    n + 4095, and from the first that succeeds a bisection back towards the last failure;
//!    each of these lengths is tried with the maximal forward path and then with the turn:
//!    the minimal forward path throughout, switched to the braking inside the last sample
//!    whose braking still fits in n samples or an earlier one (its torque rate bisected).
//!
//! A state too slow to pass the goal speed from above lands on it from below instead. When
//! every braking arrives early, the fractional sample is given away by a tail that dips
//! below the goal speed, or that lands on it from below under a lower acceleration ceiling.
//! Where a length is far beyond the time-optimal one (with a non-zero goal speed the
//! durations just above T can be blocked: arriving later means giving away v_f times the
//! delay in distance, so the trajectory must turn back — Ruckig's blocked intervals), the
//! last family cruises at a speed v_c between the far speed limit and the goal speed:
//! braking to v_c, the samples left over at v_c, then the maximal path up to the goal
//! speed; v_c is bisected for the bracketing pair as above. The cruise lands on v_c with
//! zero acceleration at a sample, which can cost a sample where the fastest turn back
//! passes its extremal speed inside one; the turn above (minimal path, then the braking)
//! has no such landing, and gives the fraction away by its switching torque rate (or,
//! after the whole turn, by a dip below the goal speed or a lower acceleration ceiling).
//! A start that must cross a speed limit first runs the sampled brake pre-phase
//! (`sampled_brake`; see [`crate::otg::ContinuousTrajectory`] for the continuous one): full
//! negative torque rate for whole samples, the last one clipped at the torque limit, until
//! the speed is back within its limit. Its excursion beyond the limit exceeds the
//! continuous brake's a²/(2 j_dn) by at most h·|a|/2 (the clipped sample). A start that
//! need not cross in continuous time can still have to on a coarse grid: where even the
//! fastest rising torque on the grid (`step::lowest_speed`, capped at the torque limit for
//! whole samples) carries the speed beyond a limit, no sampled trajectory of any length
//! keeps it. Such a start runs the grid brake (`grid_brake`) first: that fastest rising
//! torque until the speed is back within the limit at a sample, which passes the limit
//! by the least any sampled trajectory must, at most v_lo − (v₀ − a₀²/(2 j_up)) + h·|a₀|/2
//! ≤ h·|a₀|/2 (mirrored for v_hi); `limit_violation` and `follow_deadbeat` report it.
//!
//! Every patch is checked against the limits before it is returned — torque rate, torque
//! and speed at the samples, and the speed between them: inside a sample the speed peaks
//! where the acceleration crosses zero, and a coarse sample can put that peak beyond the
//! speed limit although both samples are within it; the tails of the longer lengths can
//! also pass the torque limit. A failed patch is discarded and the search goes on. Where no
//! length up to ceil(T/h) + 4095 gives a patch, [`OtgError::NoSampledPatch`] is returned:
//! never a wrong trajectory. On the 10 000 random cases of `tests/otg_oracle.rs`: 9 429 take
//! ceil(T/h) samples, 513 one more, 36 two more, 15 three to seven more, 7 more than seven
//! (+10, +205, +540, +648, +989, +2 460, +2 515), none finds no patch (brake starts
//! counted from where the brake ends, i.e. from the first sample that need not cross a
//! limit in continuous time nor on the grid). Among them 4 starts must pass a speed limit
//! on the grid (h = 0.40 to 1.34 s; the LP of `tests/otg_sampled_lp.py --prefix` confirms
//! that no sampled trajectory keeps the limits for them): their grid brakes (1 or 2
//! samples) pass it by 0.011 to 0.140 rad/s, against bounds of 0.32 to 2.19 rad/s, and two
//! take ceil(T/h), two one more (the LP finds ceil(T/h) from the brake's end infeasible for
//! both). Six cases are blocked in continuous time beyond
//! ceil(T/h) + 1 (`rsruckig` with a minimum duration): all but the +10 one, each exactly
//! ceil(D/h) samples long with D the shortest duration Ruckig allows past its blocked
//! interval, hence minimal (the turn took the +206, +649, +990, +2 461 and +2 516 of the
//! cruise one sample down to that). The feasibility LP of `tests/otg_sampled_lp.py --between` (limits at
//! and between the samples) proves the other counts beyond ceil(T/h) + 1 minimal: every
//! shorter length is infeasible for the 50 cases of + 2 to + 7 without a brake start and
//! for the +10.
//!
//! [`step_forward`]: super::step_forward

use alloc::vec::Vec;

use super::axis::OtgAxis;
use super::continuous::plan;
use super::kinematics::{Kin, Kstate, brake};
use super::step::{greedy_jerk, jerk_bounds, lowest_speed};
use crate::math::{ceil, floor};
use crate::otg::{AxisState, OtgError, OtgTarget, Sample};

/// A time-optimal trajectory on the sample grid: one [`Sample`] per sample time from the
/// start to the goal, exact on the zero-order-hold dynamics.
#[derive(Debug, Clone, PartialEq)]
pub struct SampledTrajectory {
    axis: OtgAxis,
    samples: Vec<Sample>,
}

/// The most sample steps the search of [`SampledTrajectory::new`] takes over all the paths
/// and tails it tries (each tail costs one step per sample it covers): a few seconds at
/// most. The hardest of the 10 000 random cases of the oracle test (a length far past a
/// blocked interval) takes 1.16·10⁸; fine grids, where a move is ten thousand samples or
/// more, can exhaust it, and the search then stops with
/// [`OtgError::SampledSearchExhausted`] (continuous mode, or a larger sample time, plans
/// them).
pub const SAMPLED_WORK: usize = 150_000_000;

/// The work left to the search, in sample steps.
struct Work(core::cell::Cell<usize>);

impl Work {
    /// Takes one step; false once none is left.
    fn spend(&self) -> bool {
        let left = self.0.get();
        self.0.set(left.saturating_sub(1));
        left > 0
    }
}

/// Runs the maximal sampled path from `y` (in a frame with limits `lim`, where `sign`
/// maps back to the solved frame) until it lands on `lim.v_hi` with zero acceleration.
/// Appends the jerks (solved frame) to `jerks` if given; returns the number of samples and
/// the end position (solved frame), or `None` after `max_steps` or if a sample passes
/// `lim.v_lo`, the speed limit on the far side (the synchronisation can overshoot the
/// speed to land on by more than the limits allow when the samples are coarse).
fn land(
    mut y: Kstate,
    lim: &Kin,
    sign: f64,
    h: f64,
    max_steps: usize,
    work: &Work,
    mut jerks: Option<&mut Vec<f64>>,
) -> Option<(usize, f64)> {
    // Landing tolerance: 1e-9 of one sample's change of acceleration and of speed; the
    // exact approach lands to rounding (~1e-16 of them).
    let tol_a = 1e-9 * h * lim.j_dn;
    let tol_v = 1e-9 * h * h * lim.j_dn;
    for n in 0..max_steps {
        if y.a.abs() <= tol_a && (y.v - lim.v_hi).abs() <= tol_v {
            return Some((n, sign * y.p));
        }
        if !work.spend() {
            return None;
        }
        // Above the speed to land on and slowing: synchronise with full torque rate
        // (u_min of eq. 2.73 in the solved frame) until the speed has passed it; from then
        // on the exact maximal step.
        let j = if y.v > lim.v_hi && y.a < 0.0 {
            lim.j_up.min((lim.a_hi - y.a) / h)
        } else {
            greedy_jerk(&y, lim, h)
        };
        if let Some(list) = jerks.as_deref_mut() {
            list.push(sign * j);
        }
        y = y.advance(j, h);
        if y.v < lim.v_lo - tol_v {
            return None;
        }
    }
    None
}

/// The braking from `x` in the solved frame to the goal speed `vf` with zero acceleration:
/// the minimal sampled path whose speed limit is `vf` if `x` can pass `vf` from above,
/// else the maximal one with that limit, landing from below. Same returns as [`land`].
fn braking(
    x: &Kstate,
    vf: f64,
    k: &Kin,
    h: f64,
    max_steps: usize,
    work: &Work,
    jerks: Option<&mut Vec<f64>>,
) -> Option<(usize, f64)> {
    // Mirrored, braking down to vf is the maximal path up to −vf.
    let kb = Kin {
        v_hi: -vf,
        ..k.mirrored()
    };
    let y = x.neg();
    // The speed where the acceleration can first be zero again (eq. 2.75), mirrored.
    let turn = if y.a >= 0.0 {
        y.v + y.a * y.a / (2.0 * kb.j_dn)
    } else {
        y.v - y.a * y.a / (2.0 * kb.j_up)
    };
    if turn > kb.v_hi + 1e-9 * h * h * kb.j_dn {
        land(*x, &Kin { v_hi: vf, ..*k }, 1.0, h, max_steps, work, jerks)
    } else {
        land(y, &kb, -1.0, h, max_steps, work, jerks)
    }
}

/// The braking from `x` down to `v_dip` ≤ `vf`, a cruise at `v_dip` for `hold` samples,
/// then the maximal sampled path back up to `vf` with zero acceleration: with `v_dip` =
/// `vf` the plain braking; below it the tail gives time away by slowing down (and, with
/// the cruise, by a whole number of samples at the lower speed). Same returns as [`land`].
#[allow(clippy::too_many_arguments)]
fn tail(
    x: &Kstate,
    v_dip: f64,
    vf: f64,
    hold: usize,
    k: &Kin,
    h: f64,
    max_steps: usize,
    work: &Work,
    mut jerks: Option<&mut Vec<f64>>,
) -> Option<(usize, f64)> {
    let (down, end) = braking(x, v_dip, k, h, max_steps, work, jerks.as_deref_mut())?;
    if let Some(list) = jerks.as_deref_mut() {
        list.resize(list.len() + hold, 0.0);
    }
    let (down, end) = (down + hold, end + v_dip * h * hold as f64);
    if v_dip >= vf {
        return Some((down, end));
    }
    let from = Kstate {
        p: end,
        v: v_dip,
        a: 0.0,
    };
    let (up, end) = land(
        from,
        &Kin { v_hi: vf, ..*k },
        1.0,
        h,
        max_steps,
        work,
        jerks,
    )?;
    Some((down + up, end))
}

/// The brake pre-phases on the sample grid. A start that must cross a speed limit (see
/// [`crate::otg::ContinuousTrajectory`]) gets jerk −j_dn, limited to keep a ≥ a_lo, for whole
/// samples until the acceleration is ≤ 0 and the speed back within v_hi (mirrored for
/// v_lo), or earlier where one more sample would make the return to zero acceleration
/// from below pass v_lo. A start that need not cross in continuous time but must on the
/// grid gets [`grid_brake`] (and the first brake after it, should it end on a start that
/// must cross). Returns the jerks (original frame) and the state after them.
fn sampled_brake(x0: Kstate, k: &Kin, h: f64) -> (Vec<f64>, Kstate) {
    let mut jerks = Vec::new();
    let x0 = if brake(&x0, k)[0].1 == 0.0 {
        grid_brake(x0, k, h, &mut jerks)
    } else {
        x0
    };
    let [(j0, t0), _] = brake(&x0, k);
    if t0 == 0.0 {
        return (jerks, x0);
    }
    let (sign, k, mut y) = if j0 < 0.0 {
        (1.0, *k, x0)
    } else {
        (-1.0, k.mirrored(), x0.neg())
    };
    while y.a > 0.0 || y.v > k.v_hi {
        let j = (-k.j_dn).max((k.a_lo - y.a) / h);
        let next = y.advance(j, h);
        if next.a < 0.0 && next.v - next.a * next.a / (2.0 * k.j_up) < k.v_lo {
            break;
        }
        jerks.push(sign * j);
        y = next;
    }
    (jerks, if sign > 0.0 { y } else { y.neg() })
}

/// The minimal-excursion brake for a start that need not cross a speed limit in
/// continuous time but must on the grid of `h` [s]: where even the fastest rising
/// acceleration the grid allows ([`lowest_speed`]: jerk min(j_up, (a_hi − a)/h) for whole
/// samples) carries the speed below v_lo, no sampled trajectory keeps the limit, and this
/// one passes it least — every admissible trajectory is at every instant at most as fast
/// (see [`lowest_speed`]), so its speed dips lowest at the instant this one's does. Runs
/// that path (mirrored for v_hi) until the speed at a sample is back within the limit,
/// with a ≥ 0; the time-optimal trajectory goes on from there. The excursion is
/// v_lo − `lowest_speed`(x0) ≤ v_lo − (v₀ − a₀²/(2 j_up)) + h·|a₀|/2 ≤ h·|a₀|/2: the
/// continuous return to zero acceleration keeps the limit, and only the last sample of the
/// rise, where the torque limit caps the jerk at j′ = (a_hi − a_k)/h ≥ |a_k|/h, loses up
/// to a_k²/(2 j′) ≤ h·|a_k|/2 ≤ h·|a₀|/2 against it. Appends the jerks to `jerks` and
/// returns the state after them (`x0` for any other start).
fn grid_brake(x0: Kstate, k: &Kin, h: f64, jerks: &mut Vec<f64>) -> Kstate {
    let slack = slack(k.v_lo, k.v_hi);
    let (sign, k, mut y) = if lowest_speed(&x0, k, h) < k.v_lo - slack {
        (1.0, *k, x0)
    } else if lowest_speed(&x0.neg(), &k.mirrored(), h) < -k.v_hi - slack {
        (-1.0, k.mirrored(), x0.neg())
    } else {
        return x0;
    };
    // Ends: the acceleration rises by min(h·j_up, a_hi − a) > 0 per sample up to a_hi,
    // and from a ≥ 0 on the speed climbs back.
    while lowest_speed(&y, &k, h) < k.v_lo - slack {
        let j = k.j_up.min((k.a_hi - y.a) / h);
        jerks.push(sign * j);
        y = y.advance(j, h);
    }
    if sign > 0.0 { y } else { y.neg() }
}

/// The slack of the limit checks on [`lo`, `hi`]: 1e-9 of the larger magnitude, which
/// covers the rounding of a trajectory that lands on a limit.
fn slack(lo: f64, hi: f64) -> f64 {
    1e-9 * hi.abs().max(lo.abs())
}

/// Whether the trajectory from `x0` with `jerks` (sample time `h`) keeps the limits `k`:
/// the jerks, the acceleration and the speed at every sample, and the speed between the
/// samples too — inside a sample the acceleration is linear and the speed quadratic, with
/// its extremum where the acceleration crosses zero. Within [`slack`] of the limits.
fn within_limits(x0: Kstate, jerks: &[f64], k: &Kin, h: f64) -> bool {
    let inside = |x: f64, lo: f64, hi: f64| {
        let slack = slack(lo, hi);
        x <= hi + slack && x >= lo - slack
    };
    let mut x = x0;
    jerks.iter().all(|&j| {
        let peak_ok = x
            .inner_speed(j, h)
            .is_none_or(|v| inside(v, k.v_lo, k.v_hi));
        x = x.advance(j, h);
        peak_ok
            && inside(j, -k.j_dn, k.j_up)
            && inside(x.a, k.a_lo, k.a_hi)
            && inside(x.v, k.v_lo, k.v_hi)
    })
}

/// The largest step of the length search beyond ceil(T/h) + 7: lengths up to
/// ceil(T/h) + 2 · `FAR_SAMPLES` − 1 are probed.
const FAR_SAMPLES: usize = 2048;

/// Numbers of minimal-path samples the forward path may start with (0: the maximal path).
const DIPS: [usize; 7] = [0, 1, 2, 3, 4, 6, 8];

/// Torque-rate intervals of the last-resort grid over one sample.
const GRID: usize = 16;

/// A candidate trajectory: the forward path to sample i, optionally torque rate j over
/// sample i, then the [`tail`] dipping to v_dip and landing with acceleration ceiling a_cap;
/// the samples left to n are spent at v_dip between dip and landing if the flag is set,
/// else at the goal speed after the landing.
type Spec = (usize, Option<f64>, f64, f64, bool);

/// A one-parameter family of tails (see [`Spec`]): the parameter q is v_dip, or a_cap if
/// [`Family::Cap`].
#[derive(Clone, Copy)]
enum Family {
    /// Dip to q, the rest at the goal speed.
    Dip,
    /// Land with acceleration ceiling q.
    Cap,
    /// Dip to q and cruise there for the rest.
    Cruise,
    /// Torque rate q over sample i, then the braking: the turn of a minimal forward path,
    /// which needs too many samples where q holds the acceleration (low q).
    Turn,
}

/// Bisects the parameter q in [`lo`, `hi`] of a family whose position error `error(q)`
/// grows with q, is −∞ where the tail cannot end on the goal speed and +∞ where it needs
/// too many samples (low q). Returns two parameters with finite errors ≤ 0 and > 0.
fn bracket(
    error: impl Fn(f64) -> f64,
    mut lo: f64,
    mut hi: f64,
) -> Option<((f64, f64), (f64, f64))> {
    let mut under = None;
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        let e = error(mid);
        if e <= 0.0 {
            lo = mid;
            if e > f64::NEG_INFINITY {
                under = Some((mid, e));
            }
        } else if e < f64::INFINITY {
            hi = mid;
            if let Some(u) = under {
                return Some((u, (mid, e)));
            }
        } else {
            lo = mid;
        }
    }
    None
}

/// Two tails that bracket the goal position at the last sample, with their errors.
type Pair = (Spec, f64, Spec, f64);

/// The lock-to-first search of one sampled move, in the solved frame (§3.7; the module
/// documentation describes its steps): the forward path it extends as it needs, and what
/// every step shares.
struct Search {
    k: Kin,
    h: f64,
    x0: Kstate,
    goal: Kstate,
    /// Bound on the number of samples of any braking: generous, only a safety net; a tail
    /// for a length of n samples may take up to n (a cruise at a low speed).
    max_steps: usize,
    work: Work,
    /// The forward sample where the continuous plan switches.
    estimate: usize,
    /// The limits the patch is checked against.
    checked: Kin,
    /// Forward path: the maximal path after `fwd_dip` samples of the minimal one.
    fwd: Vec<Kstate>,
    fwd_jerks: Vec<f64>,
    fwd_dip: usize,
}

impl Search {
    fn new(p: &super::continuous::Plan, k: Kin, h: f64, x0: Kstate, goal: Kstate) -> Self {
        let (k, x0, goal) = if p.sign > 0.0 {
            (k, x0, goal)
        } else {
            (k.mirrored(), x0.neg(), goal.neg())
        };
        // The speed limits the patch is checked against: a start the brake pre-phase left
        // beyond one (it stops a sample early rather than pass the other limit) keeps the
        // brake's excursion, x0's turning speed (eq. 2.75) plus h·|a|/2 for the sampling.
        let turn_hi = x0.v + x0.a.max(0.0) * x0.a / (2.0 * k.j_dn);
        let turn_lo = x0.v - x0.a.min(0.0) * x0.a / (2.0 * k.j_up);
        let sampling = h * x0.a.abs() / 2.0;
        let checked = Kin {
            v_hi: if turn_hi > k.v_hi {
                turn_hi + sampling
            } else {
                k.v_hi
            },
            v_lo: if turn_lo < k.v_lo {
                turn_lo - sampling
            } else {
                k.v_lo
            },
            ..k
        };
        Self {
            k,
            h,
            x0,
            goal,
            max_steps: 4 * (p.duration() / h) as usize + 64,
            work: Work(core::cell::Cell::new(SAMPLED_WORK)),
            estimate: floor(p.t_fwd / h).max(0.0) as usize,
            checked,
            fwd: alloc::vec![x0],
            fwd_jerks: Vec::new(),
            fwd_dip: 0,
        }
    }

    /// Forward sample `i`, extending the path as needed.
    fn forward(&mut self, i: usize) -> Kstate {
        while self.fwd.len() <= i {
            let x = self.fwd[self.fwd.len() - 1];
            let j = greedy_jerk(&x, &self.k, self.h);
            self.fwd_jerks.push(j);
            self.fwd.push(x.advance(j, self.h));
        }
        self.fwd[i]
    }

    /// Starts the forward path with `dip` samples of the minimal path (u_pmin, the exact
    /// greedy step towards the lower limits).
    fn set_dip(&mut self, dip: usize) {
        if dip == self.fwd_dip {
            return;
        }
        self.fwd.truncate(1);
        self.fwd_jerks.clear();
        let km = self.k.mirrored();
        for _ in 0..dip {
            let x = self.fwd[self.fwd.len() - 1];
            let j = -greedy_jerk(&x.neg(), &km, self.h);
            self.fwd_jerks.push(j);
            self.fwd.push(x.advance(j, self.h));
        }
        self.fwd_dip = dip;
    }

    /// Position error at sample n of: forward to `x` at sample i, the tail of a spec
    /// (i, j, v_dip, a_cap, cruise) — dip to v_dip, land on the goal speed with the
    /// acceleration ceiling a_cap —, then the goal speed (or v_dip for a cruise): −∞ if
    /// the tail cannot end on the goal speed yet, +∞ if it needs more than n samples.
    fn error_tail(
        &self,
        x: &Kstate,
        (_, _, v_dip, a_cap, cruise): Spec,
        i: usize,
        n: usize,
    ) -> f64 {
        let capped = Kin {
            a_hi: a_cap,
            ..self.k
        };
        let rest = if cruise { v_dip } else { self.goal.v };
        let steps = self.max_steps.max(n + 1);
        match tail(
            x,
            v_dip,
            self.goal.v,
            0,
            &capped,
            self.h,
            steps,
            &self.work,
            None,
        ) {
            None => f64::NEG_INFINITY,
            Some((len, _)) if i + len > n => f64::INFINITY,
            Some((len, end)) => end + rest * self.h * (n - i - len) as f64 - self.goal.p,
        }
    }

    /// [`Self::error_tail`] of the plain braking.
    fn error_at(&self, x: &Kstate, i: usize, n: usize) -> f64 {
        self.error_tail(x, (i, None, self.goal.v, self.k.a_hi, false), i, n)
    }

    /// Where the tails start: the continuous estimate, or where the forward path is the
    /// minimal path throughout (the turn of a length past a blocked interval), where the
    /// estimate says nothing, the last sample whose braking fits in n samples (bisected).
    fn anchor(&mut self, dip: usize, n: usize) -> usize {
        if dip + 1 < n {
            return self.estimate;
        }
        let (mut fits, mut long) = (0, n - 1);
        while long - fits > 1 {
            let mid = fits + (long - fits) / 2;
            let x = self.forward(mid);
            if self.error_at(&x, mid, n) < f64::INFINITY {
                fits = mid;
            } else {
                long = mid;
            }
        }
        fits
    }

    /// The tail families from the forward samples: earlier starts leave the tail more
    /// samples, so the candidates go back from `anchor` to the start; the first family that
    /// brackets the goal gives the pair.
    fn tails(&mut self, families: &[Family], anchor: usize, n: usize) -> Option<Pair> {
        let (k, h, goal) = (self.k, self.h, self.goal);
        let mut tried = None;
        for back in [0, 1, 2, 4, 8, 16, 32, 64, 128, usize::MAX] {
            let i = anchor.min(n - 1).saturating_sub(back);
            if tried.replace(i) == Some(i) {
                break;
            }
            let x = self.forward(i);
            if self.error_at(&x, i, n) <= 0.0 {
                continue;
            }
            for &family in families {
                let (lo, hi) = match family {
                    Family::Cap => (0.0, k.a_hi),
                    Family::Dip | Family::Cruise => (k.v_lo, goal.v),
                    Family::Turn => jerk_bounds(&x, &k, h),
                };
                let spec = |q: f64| match family {
                    Family::Dip => (i, None, q, k.a_hi, false),
                    Family::Cap => (i, None, goal.v, q, false),
                    Family::Cruise => (i, None, q, k.a_hi, true),
                    Family::Turn => (i, Some(q), goal.v, k.a_hi, false),
                };
                if let Some(((q_a, e_a), (q_b, e_b))) = bracket(
                    |q| match family {
                        Family::Turn => self.error_at(&x.advance(q, h), i + 1, n),
                        _ => self.error_tail(&x, spec(q), i, n),
                    },
                    lo,
                    hi,
                ) {
                    return Some((spec(q_a), e_a, spec(q_b), e_b));
                }
            }
        }
        None
    }

    /// The switch inside the last forward sample i whose braking does not overshoot at
    /// sample n. Family Z(j): forward to i, torque rate j over sample i, then the braking;
    /// its error at sample n grows with j. Bisect j for a pair that brackets the goal
    /// position (lock to first interpolates between them).
    fn switch_pair(&mut self, dip: usize, n: usize) -> (usize, Option<Pair>) {
        let mut i = self.estimate.max(dip).min(n - 1);
        while i > 0 {
            let x = self.forward(i);
            if self.error_at(&x, i, n) <= 0.0 {
                break;
            }
            i -= 1;
        }
        while i + 1 < n {
            let x = self.forward(i + 1);
            if self.error_at(&x, i + 1, n) > 0.0 {
                break;
            }
            i += 1;
        }
        self.forward(i + 1);
        let (k, h, goal) = (self.k, self.h, self.goal);
        let x = self.fwd[i];
        let (mut lo, mut hi) = jerk_bounds(&x, &k, h);
        let mut under = None;
        for _ in 0..60 {
            let mid = 0.5 * (lo + hi);
            let e = self.error_at(&x.advance(mid, h), i + 1, n);
            if e <= 0.0 {
                lo = mid;
                if e > f64::NEG_INFINITY {
                    under = Some((mid, e));
                    if e >= -1e-13 * (1.0 + goal.p.abs()) {
                        let spec = (i, Some(mid), goal.v, k.a_hi, false);
                        return (i, Some((spec, e, spec, e)));
                    }
                }
            } else {
                hi = mid;
                if let Some((j_under, e_under)) = under
                    && e < f64::INFINITY
                {
                    let pair = (
                        (i, Some(j_under), goal.v, k.a_hi, false),
                        e_under,
                        (i, Some(mid), goal.v, k.a_hi, false),
                        e,
                    );
                    return (i, Some(pair));
                }
            }
        }
        (i, None)
    }

    /// Last resort, where the error is not monotone in the torque rate: the torque rate of
    /// samples i − 3 to i + 1 on a grid, and the finite errors nearest the goal from below
    /// and from above — lock to first needs no more than two trajectories of n samples that
    /// bracket the goal.
    fn grid_pair(&mut self, i: usize, n: usize) -> Option<Pair> {
        let (mut below, mut above) = (None::<(Spec, f64)>, None::<(Spec, f64)>);
        for s in i.saturating_sub(3)..(i + 2).min(n) {
            let x = self.forward(s);
            let (j_lo, j_hi) = jerk_bounds(&x, &self.k, self.h);
            for g in 0..=GRID {
                let j = j_lo + (j_hi - j_lo) * g as f64 / GRID as f64;
                let e = self.error_at(&x.advance(j, self.h), s + 1, n);
                let spec = (s, Some(j), self.goal.v, self.k.a_hi, false);
                let side = if e <= 0.0 { &mut below } else { &mut above };
                if e.is_finite() && side.is_none_or(|(_, near)| e.abs() < near.abs()) {
                    *side = Some((spec, e));
                }
            }
        }
        below
            .zip(above)
            .map(|((spec_a, e_a), (spec_b, e_b))| (spec_a, e_a, spec_b, e_b))
    }

    /// The jerks of n samples: forward to sample i, the torque rate j over it if given,
    /// then the tail of the spec, padded with the goal speed.
    fn make(&self, (i, j, v_dip, a_cap, cruise): Spec, n: usize) -> Vec<f64> {
        let mut jerks = self.fwd_jerks[..i].to_vec();
        let mut x = self.fwd[i];
        if let Some(j) = j {
            jerks.push(j);
            x = x.advance(j, self.h);
        }
        let capped = Kin {
            a_hi: a_cap,
            ..self.k
        };
        let steps = self.max_steps.max(n + 1);
        let hold = if cruise {
            tail(
                &x,
                v_dip,
                self.goal.v,
                0,
                &capped,
                self.h,
                steps,
                &self.work,
                None,
            )
            .map_or(0, |(len, _)| n.saturating_sub(jerks.len() + len))
        } else {
            0
        };
        let (v_goal, h) = (self.goal.v, self.h);
        tail(
            &x,
            v_dip,
            v_goal,
            hold,
            &capped,
            h,
            steps,
            &self.work,
            Some(&mut jerks),
        );
        jerks.resize(n, 0.0);
        jerks
    }

    /// One length n with a forward path that starts with `dip` samples of the minimal path:
    /// where every tail from the maximal path misses the goal, slowing down at the start
    /// gives the fractional sample away instead. The lock-to-first patch of n samples, if
    /// one keeps the limits.
    fn attempt_dip(&mut self, dip: usize, n: usize) -> Option<Vec<f64>> {
        self.set_dip(dip);
        let anchor = self.anchor(dip, n);
        let (i, pair) = self.switch_pair(dip, n);
        // Every braking arrives too early (the goal speed is near the cruise speed, or the
        // landing on it from below is already the maximal path): give the fractional sample
        // away, either by dipping below the goal speed (parameter v_dip) or by landing on it
        // from below with a lower acceleration ceiling (parameter a_cap). Where the goal
        // speed is reached long before sample n (a duration past a blocked interval,
        // Ruckig's term): the time is spent cruising at v_dip below the goal speed, down to
        // the far speed limit (going back where v_dip < 0).
        let families: &[Family] = if dip + 1 >= n {
            &[Family::Turn, Family::Dip, Family::Cap]
        } else {
            &[Family::Dip, Family::Cap]
        };
        let (spec_a, e_a, spec_b, e_b) = pair
            .or_else(|| self.tails(families, anchor, n))
            .or_else(|| self.grid_pair(i, n))
            .or_else(|| self.tails(&[Family::Cruise], anchor, n))?;
        let (early, late) = (self.make(spec_a, n), self.make(spec_b, n));
        // The interpolation constant from the exact ends of the two trajectories.
        let (x0, goal, h) = (self.x0, self.goal, self.h);
        let end = |jerks: &[f64]| jerks.iter().fold(x0, |x, &j| x.advance(j, h)).p - goal.p;
        let (e_a, e_b) = if e_a == e_b {
            (e_a, e_b)
        } else {
            (end(&early), end(&late))
        };
        let lambda = if e_b > e_a { e_b / (e_b - e_a) } else { 1.0 };
        let jerks: Vec<f64> = (0..n)
            .map(|step| lambda * early[step] + (1.0 - lambda) * late[step])
            .collect();
        // The interpolation keeps the limits at the samples; between them the speed peaks
        // where the acceleration crosses zero, which a coarse sample can put beyond the
        // speed limit. The tails of longer lengths are not always within the limits either.
        // Every candidate is checked; a failed one, another length.
        within_limits(x0, &jerks, &self.checked, h).then_some(jerks)
    }

    /// A length n, first with the maximal forward path, then with the dips.
    fn attempt(&mut self, n: usize) -> Option<Vec<f64>> {
        DIPS.iter()
            .take_while(|&&dip| dip < n)
            .find_map(|&dip| self.attempt_dip(dip, n))
    }

    /// A far length n: the maximal forward path, then the turn (a minimal forward path of
    /// n − 1 samples, from which the tails start at the last sample whose braking fits).
    fn far(&mut self, n: usize) -> Option<Vec<f64>> {
        self.attempt_dip(0, n)
            .or_else(|| self.attempt_dip(n - 1, n))
    }

    /// The jerks of the shortest length found from `first` = ⌈T/h⌉: the lengths up to
    /// `first` + 7 one by one; beyond, where the feasible lengths can be blocked for many
    /// samples, probes at `first` + 15, + 31, … + 4095, and from the first that succeeds a
    /// bisection back to the shortest success after the last failure.
    fn solve(&mut self, first: usize) -> Option<Vec<f64>> {
        if let Some(jerks) = (first..first + 8).find_map(|n| self.attempt(n)) {
            return Some(jerks);
        }
        let (mut failed, mut step) = (first + 7, 8);
        while step <= FAR_SAMPLES {
            let n = failed + step;
            if let Some(jerks) = self.far(n) {
                let mut best = (n, jerks);
                while best.0 - failed > 1 {
                    let mid = failed + (best.0 - failed) / 2;
                    match self.far(mid) {
                        Some(jerks) => best = (mid, jerks),
                        None => failed = mid,
                    }
                }
                return Some(best.1);
            }
            failed = n;
            step *= 2;
        }
        None
    }
}

impl SampledTrajectory {
    /// The sampled time-optimal trajectory of `axis` from `start` to `target`.
    ///
    /// # Errors
    /// As [`crate::otg::ContinuousTrajectory::new`], and [`OtgError::NoSampledPatch`] if no
    /// pair of braking trajectories brackets the goal within the limits in the lengths
    /// searched, up to ceil(T/h) + 4095 samples (see the module documentation) — which
    /// does not prove that none exists.
    ///
    /// A start that must cross a speed limit begins with the sampled brake pre-phase, one
    /// that must cross it on the sample grid only with the grid brake (see the module
    /// documentation for both excursions); the count ceil(T/h) then applies to the rest,
    /// from where the brake ends.
    ///
    /// The front door [`plan`](crate::otg::plan) calls it for a constant load with a
    /// torque-rate limit in sampled mode:
    ///
    /// ```
    /// use ferrocam::load::ConstantLoad;
    /// use ferrocam::otg::{AxisState, Input, Limits, Mode, OtgTarget, Planner, plan};
    /// // J = 0.1 kg·m², G = 33, |u| ≤ 100 N·m/s, |τ| ≤ 0.5 N·m, |ω| ≤ 2 rad/s, 0 → 0.05 rad.
    /// let input = Input {
    ///     load: ConstantLoad::new(0.1)?,
    ///     inertia: 0.0,
    ///     gear: 33.0,
    ///     start: AxisState::default(),
    ///     target: OtgTarget { position: 0.05, speed: 0.0 },
    ///     limits: Limits::symmetric(Some(100.0), 0.5, 2.0),
    ///     mode: Mode::Sampled { sample_time: 4e-4 },
    /// };
    /// let traj = plan(&input)?;
    /// assert_eq!(traj.planner(), Planner::ConstantSampled);
    /// // 106 samples of 0.4 ms = 42.4 ms: Bäckström (2014), §4.6, Fig. 4.31.
    /// assert_eq!(traj.samples(4e-4)?.len() - 1, 106);
    /// # Ok::<(), Box<dyn std::error::Error>>(())
    /// ```
    pub fn new(axis: &OtgAxis, start: &AxisState, target: &OtgTarget) -> Result<Self, OtgError> {
        let (start, goal) = axis.check(start, target)?;
        let k = axis.kin();
        let h = axis.sample_time();
        let (brake_jerks, x0) = sampled_brake(start, &k, h);
        let p = plan(x0, goal, &k).ok_or(OtgError::NoPlan)?;
        crate::otg::state::sample_intervals(p.duration(), h)?;
        let first = ceil(p.duration() / h - 1e-9).max(1.0) as usize;
        let mut search = Search::new(&p, k, h, x0, goal);
        let solved = search.solve(first);
        if solved.is_none() && search.work.0.get() == 0 {
            return Err(OtgError::SampledSearchExhausted {
                samples: first,
                work: SAMPLED_WORK,
            });
        }
        let mut jerks = brake_jerks;
        jerks.extend(
            solved
                .ok_or(OtgError::NoSampledPatch)?
                .iter()
                .map(|j| p.sign * j),
        );
        let mut samples = Vec::with_capacity(jerks.len() + 1);
        let mut x = start;
        for step in 0..=jerks.len() {
            let j = jerks.get(step).copied().unwrap_or(0.0);
            let s = axis.axis_state(&x);
            samples.push(Sample {
                time: step as f64 * h,
                torque_rate: axis.torque_rate(j),
                torque: s.torque,
                position: s.position,
                speed: s.speed,
            });
            x = x.advance(j, h);
        }
        Ok(Self {
            axis: *axis,
            samples,
        })
    }

    /// The samples, from the start (time 0) to the goal (time = duration).
    #[must_use]
    pub fn samples(&self) -> &[Sample] {
        &self.samples
    }

    /// Duration \[s\]: whole samples.
    #[must_use]
    pub fn duration(&self) -> f64 {
        self.samples.last().map_or(0.0, |s| s.time)
    }

    /// The state at time `t` \[s\], between the samples too (exact: the torque rate of each
    /// sample is held until the next); before 0 the first sample, after the end the last
    /// one moving on at its speed.
    #[must_use]
    pub fn at(&self, t: f64) -> Sample {
        let samples = &self.samples;
        let last = samples[samples.len() - 1];
        if t >= last.time {
            return Sample {
                time: t,
                torque_rate: 0.0,
                position: last.position + last.speed * (t - last.time),
                ..last
            };
        }
        let k = samples.partition_point(|s| s.time <= t).saturating_sub(1);
        let s = &samples[k];
        let x = Kstate {
            p: s.position,
            v: s.speed,
            a: self.axis.acceleration(s.torque),
        };
        let y = x.advance(self.axis.jerk(s.torque_rate), (t - s.time).max(0.0));
        Sample {
            time: t.max(0.0),
            torque_rate: s.torque_rate,
            torque: self.axis.torque(y.a),
            position: y.p,
            speed: y.v,
        }
    }

    /// The axis the trajectory was planned for.
    #[must_use]
    pub fn axis(&self) -> &OtgAxis {
        &self.axis
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::otg::OtgLimits;

    /// The limit check of a patch: hand-computed triple-integrator samples (h = 1 s).
    #[test]
    fn limit_check_at_and_between_samples() {
        let k = |v_hi: f64| Kin {
            a_hi: 1.0,
            a_lo: -1.0,
            j_up: 2.0,
            j_dn: 2.0,
            v_hi,
            v_lo: -1.0,
        };
        let rest = Kstate::default();
        // Jerk 1, 1 from rest: a = 1, then 2 > a_hi.
        assert!(!within_limits(rest, &[1.0, 1.0], &k(5.0), 1.0));
        // Jerk 1, −1: a = 1, 0 and v = 0.5, 1.0 — within v_hi = 2, not within 0.9.
        assert!(within_limits(rest, &[1.0, -1.0], &k(2.0), 1.0));
        assert!(!within_limits(rest, &[1.0, -1.0], &k(0.9), 1.0));
        // Jerk 3 > j_up.
        assert!(!within_limits(rest, &[3.0], &k(2.0), 1.0));
        // From a = 1, jerk −2: v(t) = t − t², 0 at both samples, peak 0.25 at t = 0.5.
        let x0 = Kstate { a: 1.0, ..rest };
        assert!(within_limits(x0, &[-2.0], &k(0.3), 1.0));
        assert!(!within_limits(x0, &[-2.0], &k(0.2), 1.0));
    }

    /// A start that needs no brake in continuous time (v − a²/(2 j) = −3.45 − 2.2²/19.2 =
    /// −3.702 > −3.84) but must pass the speed limit on a 0.65 s grid: the torque limit
    /// caps the first torque rate at (0.75 + 2.2)/0.65 = 4.538, and the speed bottoms out
    /// at −3.45 − 2.2²·0.65/(2·2.95) = −3.98322 inside that sample, 0.14322 beyond the
    /// limit (within the bound −3.84 + 3.702 + 0.65·2.2/2 = 0.577). The grid brake takes
    /// exactly that path, `limit_violation` and `follow_deadbeat` report it, and the
    /// trajectory ends on the target. On a 0.1 s grid the start keeps the limit.
    #[test]
    fn coarse_grid_start_brakes_with_the_least_excursion() {
        use crate::otg::limit_violation;
        let limits = OtgLimits {
            torque_rate_min: -9.6,
            torque_rate_max: 9.6,
            torque_min: -2.4,
            torque_max: 0.75,
            speed_min: -3.84,
            speed_max: 0.5,
        };
        let start = AxisState {
            position: 0.0,
            speed: -3.45,
            torque: -2.2,
        };
        let target = OtgTarget {
            position: -5.0,
            speed: 0.0,
        };
        let axis = |h| OtgAxis::new(1.0, 1.0, 0.0, limits, h).unwrap();
        let traj = SampledTrajectory::new(&axis(0.65), &start, &target).unwrap();
        let s = traj.samples();
        assert!((s[0].torque_rate - 2.95 / 0.65).abs() < 1e-12, "{:?}", s[0]);
        let lowest = -3.45 - 2.2 * 2.2 * 0.65 / (2.0 * 2.95);
        let x = Kstate {
            p: 0.0,
            v: s[0].speed,
            a: s[0].torque,
        };
        let inner = x.inner_speed(s[0].torque_rate, 0.65).unwrap();
        assert!((inner - lowest).abs() < 1e-12, "{inner}");
        // 1e-12: rounding of the hand-computed figure; the violation is relative to 3.84.
        let violation = limit_violation(&axis(0.65), s);
        assert!(
            (violation - (-3.84 - lowest) / 3.84).abs() < 1e-12,
            "{violation}"
        );
        // The deadbeat plant follows it exactly, so it reports the same excursion.
        let follow = crate::otg::follow_deadbeat(&axis(0.65), s);
        assert!(
            (follow.max_violation - violation).abs() < 1e-12,
            "{follow:?}"
        );
        let last = s[s.len() - 1];
        assert!(
            (last.position + 5.0).abs() < 1e-9 && last.speed.abs() < 1e-9,
            "{last:?}"
        );
        let fine = SampledTrajectory::new(&axis(0.1), &start, &target).unwrap();
        assert!(limit_violation(&axis(0.1), fine.samples()) < 1e-9);
    }
}
