//! Phase synchronisation of axes with constant dynamics: the straight line in joint space
//! as the one-axis problem of the path parameter s ∈ [0, 1] (§1.2 of Bäckström 2014).
//!
//! On the line axis i is at θ_i = θ_i,0 + Δ_i s with Δ_i its distance, so its speed,
//! acceleration and jerk are Δ_i ṡ, Δ_i s̈, Δ_i s⃛: each of its limits bounds the path's by
//! the limit divided by Δ_i (a negative Δ_i swaps a limit's minimum and maximum). The path
//! gets the tightest of them, v_s = min_i v_i/|Δ_i| and so on per direction, and its
//! time-optimal trajectory (or, in sampled mode, its profile of the smallest whole number
//! of samples it can meet) scaled by Δ_i is every axis's trajectory. An axis of zero length
//! stays; a start or target speed (or start torque) off the line is refused.

use super::profile::SyncedProfile;
use super::timed::{TIMED_PHASES, TimedAxis};
use super::{MAX_AXES, MultiError, MultiTrajectory, place, search, timed_axes};
use crate::load::Load;
use crate::otg::constant::axis::{OtgAxis, OtgLimits};
use crate::otg::constant::kinematics::{Kin, Kstate};
use crate::otg::{AxisState, Input, OtgError, OtgTarget};

/// Relative tolerance of the collinearity checks, of each axis's speed or acceleration
/// range: far above rounding, far below anything a user means.
const COLLINEAR: f64 = 1e-9;

/// One axis in kinematic variables.
struct Line {
    axis: OtgAxis,
    k: Kin,
    start: Kstate,
    goal: Kstate,
}

/// The phase-synchronised profiles of `axes` (constant dynamics, torque-rate limits).
pub(super) fn plan<'a, L: Load>(
    axes: &'a [Input<L>],
    h: Option<f64>,
    out: &mut MultiTrajectory<'a, L>,
) -> Result<(), MultiError> {
    // Each axis alone: its own minimum, and the check of its start and target.
    let mut own = [None; MAX_AXES];
    timed_axes(axes, &mut own)?;
    for (i, t) in own.iter().flatten().enumerate() {
        out.own.get_or_insert_default()[i] = t.min_duration();
    }
    let mut lines = [const { None }; MAX_AXES];
    for (line, t) in lines.iter_mut().zip(own.iter().flatten()) {
        let axis = *t.axis();
        *line = Some(Line {
            axis,
            k: axis.kin(),
            start: t.start(),
            goal: t.goal(),
        });
    }
    let lines = &lines[..axes.len()];
    let distance = |l: &Line| l.goal.p - l.start.p;
    let longest = lines
        .iter()
        .flatten()
        .enumerate()
        .max_by(|a, b| distance(a.1).abs().total_cmp(&distance(b.1).abs()))
        .map_or(0, |(i, _)| i);
    let reference = lines[longest].as_ref().map_or(1.0, distance);
    let path = |l: &Option<Line>| {
        l.as_ref()
            .map_or((0.0, 0.0, 0.0), |l| (l.start.v, l.start.a, l.goal.v))
    };
    let (v0, a0, vf) = path(&lines[longest]);
    let (s_v0, s_a0, s_vf) = if reference == 0.0 {
        (0.0, 0.0, 0.0)
    } else {
        (v0 / reference, a0 / reference, vf / reference)
    };
    for (i, l) in lines.iter().flatten().enumerate() {
        let d = distance(l);
        let v_tol = COLLINEAR * (l.k.v_hi - l.k.v_lo);
        let a_tol = COLLINEAR * (l.k.a_hi - l.k.a_lo);
        let checks = [
            ("start speed", l.start.v, d * s_v0, v_tol, false),
            ("start torque", l.start.a, d * s_a0, a_tol, true),
            ("target speed", l.goal.v, d * s_vf, v_tol, false),
        ];
        for (name, value, on_line, tolerance, torque) in checks {
            if (value - on_line).abs() > tolerance {
                let as_given = |a: f64| if torque { l.axis.torque(a) } else { a };
                return Err(MultiError::NotCollinear {
                    axis: i,
                    name,
                    value: as_given(value),
                    expected: as_given(on_line),
                });
            }
        }
    }
    if reference == 0.0 {
        for (i, (l, input)) in lines.iter().flatten().zip(axes).enumerate() {
            place(out, i, input, SyncedProfile::stay(&l.axis, l.start, 0.0))?;
        }
        return Ok(());
    }
    let s_axis = path_axis(lines).map_err(MultiError::axis(longest))?;
    let clamp = |x: f64, lo: f64, hi: f64| x.clamp(lo, hi);
    let sl = s_axis.limits();
    let s_start = AxisState {
        position: 0.0,
        speed: clamp(s_v0, sl.speed_min, sl.speed_max),
        torque: clamp(s_a0, sl.torque_min, sl.torque_max),
    };
    let s_target = OtgTarget {
        position: 1.0,
        speed: clamp(s_vf, sl.speed_min, sl.speed_max),
    };
    let s = TimedAxis::new(&s_axis, &s_start, &s_target).map_err(MultiError::axis(longest))?;
    let timed = [Some(s)];
    out.continuous_duration = s.min_duration();
    let mut found = [[(0.0, 0.0); TIMED_PHASES]; MAX_AXES];
    out.duration = search(&timed, s.min_duration(), h, &mut found)?;
    let phases = found[0];
    for (i, (l, input)) in lines.iter().flatten().zip(axes).enumerate() {
        let d = distance(l);
        let profile = if d == 0.0 {
            SyncedProfile::stay(&l.axis, l.start, out.duration)
        } else {
            let start = Kstate {
                p: l.start.p,
                v: d * s_start.speed,
                a: d * s_start.torque,
            };
            SyncedProfile::new(&l.axis, start, &phases.map(|(j, t)| (d * j, t)), l.goal)
        };
        place(out, i, input, profile)?;
    }
    Ok(())
}

/// The path parameter's axis: J = G = 1 (torque = s̈, torque rate = s⃛) with the tightest of
/// the axes' limits divided by their distances, per direction.
fn path_axis(lines: &[Option<Line>]) -> Result<OtgAxis, OtgError> {
    let mut s = Kin {
        a_hi: f64::INFINITY,
        a_lo: f64::NEG_INFINITY,
        j_up: f64::INFINITY,
        j_dn: f64::INFINITY,
        v_hi: f64::INFINITY,
        v_lo: f64::NEG_INFINITY,
    };
    for l in lines.iter().flatten() {
        let d = l.goal.p - l.start.p;
        if d == 0.0 {
            continue;
        }
        let k = if d > 0.0 { l.k } else { l.k.mirrored() };
        let m = d.abs();
        s.a_hi = s.a_hi.min(k.a_hi / m);
        s.a_lo = s.a_lo.max(k.a_lo / m);
        s.j_up = s.j_up.min(k.j_up / m);
        s.j_dn = s.j_dn.min(k.j_dn / m);
        s.v_hi = s.v_hi.min(k.v_hi / m);
        s.v_lo = s.v_lo.max(k.v_lo / m);
    }
    OtgAxis::new(
        1.0,
        1.0,
        0.0,
        OtgLimits {
            torque_rate_min: -s.j_dn,
            torque_rate_max: s.j_up,
            torque_min: s.a_lo,
            torque_max: s.a_hi,
            speed_min: s.v_lo,
            speed_max: s.v_hi,
        },
        1.0,
    )
}
