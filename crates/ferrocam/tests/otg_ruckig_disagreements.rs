//! Where the continuous time-optimal duration (planned through the front door `otg::plan`)
//! differs from Ruckig's (`rsruckig`, the Rust port of Ruckig), which one is optimal.
//!
//! The oracle for such a case is Ruckig itself with all limits scaled by 1 ± 1e-9: looser
//! limits can only allow faster trajectories and tighter ones only slower, so the optimum
//! T* lies in [T(1 + 1e-9), T(1 − 1e-9)] if Ruckig is right at the perturbed limits (where
//! no switching instant lands exactly on a limit any more). Our duration must lie in that
//! bracket, and our trajectory must keep the original limits: it is replayed by exact
//! integration of its phases, independent of the library's own evaluation.
//!
//! The campaign (`#[ignore]`, about 10 s in release for 10⁶ cases):
//!
//! ```text
//! cargo test --release -p ferrocam --test otg_ruckig_disagreements -- --ignored --nocapture
//! ```
//!
//! with `OTG_CAMPAIGN_CASES=N` for another count than 10⁶ and `OTG_CAMPAIGN_SEED=S` (an
//! integer) for another set of cases.

use ferrocam::load::ConstantLoad;
use ferrocam::otg::{AxisState, Control, Mode, OtgAxis, OtgLimits, OtgTarget, plan};
use rsruckig::prelude::*;

#[path = "common/otg_cases.rs"]
mod otg_cases;
use otg_cases::{Case, Rng, brake_excursion, case, input, ruckig_input};

/// The planned trajectory of `c` (continuous time).
type Planned<'a> = ferrocam::otg::Trajectory<'a, ConstantLoad>;

/// What the exact replay of a trajectory found: the largest excursion beyond a limit
/// (speed beyond the brake's own excursion, acceleration, jerk) and the miss at the end.
#[derive(Debug)]
struct Replay {
    violation: f64,
    end_miss: f64,
}

/// Integrates the phases of `traj` from the start of `c` (J = G = 1: torque rate = jerk,
/// torque = acceleration) with the closed-form cubic of each phase, and checks the limits
/// at every phase end and at the speed's extremum inside a phase.
fn replay(c: &Case, traj: &Planned<'_>) -> Replay {
    let l = c.axis.limits();
    let over = brake_excursion(c, 0.0);
    let (mut p, mut v, mut a) = (c.start.position, c.start.speed, c.start.torque);
    let mut violation = 0.0_f64;
    let speed = |v: f64, violation: &mut f64| {
        *violation = violation
            .max(v - l.speed_max - over)
            .max(l.speed_min - over - v);
    };
    for phase in traj.phases() {
        let Control::TorqueRate(j) = phase.control else {
            panic!("{phase:?}: a constant-dynamics phase holds a torque rate");
        };
        let t = phase.duration;
        violation = violation
            .max(j - l.torque_rate_max)
            .max(l.torque_rate_min - j);
        let crossing = -a / j;
        if j != 0.0 && crossing > 0.0 && crossing < t {
            speed(v + a * crossing / 2.0, &mut violation);
        }
        p += t * (v + t * (a / 2.0 + t * j / 6.0));
        v += t * (a + t * j / 2.0);
        a += t * j;
        speed(v, &mut violation);
        violation = violation.max(a - l.torque_max).max(l.torque_min - a);
    }
    let end_miss = ((p - c.target.position).abs() / (1.0 + c.target.position.abs()))
        .max((v - c.target.speed).abs())
        .max(a.abs());
    Replay {
        violation,
        end_miss,
    }
}

/// rsruckig's duration for `c` with every limit scaled by `scale`; `None` if it rejects the
/// input (a target speed beyond the tightened limit) or fails.
fn ruckig_scaled(c: &Case, scale: f64) -> Option<f64> {
    let l = c.axis.limits();
    let mut input = ruckig_input(c);
    input.max_velocity[0] = l.speed_max * scale;
    input.min_velocity = Some(daov_stack![l.speed_min * scale]);
    input.max_acceleration[0] = l.torque_max * scale;
    input.min_acceleration = Some(daov_stack![l.torque_min * scale]);
    input.max_jerk[0] = l.torque_rate_max * scale;
    let mut otg = Ruckig::<1, ThrowErrorHandler>::new(None, c.axis.sample_time());
    let mut traj = Trajectory::new(None);
    otg.calculate(&input, &mut traj).ok()?;
    Some(traj.get_duration())
}

/// How a case came out.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Verdict {
    /// Durations within 1e-9 relative.
    Agree,
    /// Ruckig slower; ours is feasible and inside the perturbed-limit bracket: Ruckig's
    /// profile is valid but not time-optimal.
    RuckigSlower,
    /// Ours slower than Ruckig: a defect of ours (none now; 60 in the campaign's 10⁶ cases
    /// before the falling piece was searched part by part).
    OursSlower,
    /// Ruckig fails on the case; ours is feasible and inside the perturbed-limit bracket.
    RuckigFailed,
    /// Ruckig slower or failing, but ours outside the bracket or infeasible (a defect), or
    /// no bracket.
    Unresolved,
}

/// Relative tolerance of a comparison: 1e-9 of the duration (at least of 1 ms).
fn tolerance(t: f64) -> f64 {
    1e-9 * t.max(1e-3)
}

fn judge(c: &Case) -> (Verdict, f64, f64) {
    let planned = input(c, Mode::Continuous);
    let ours = plan(&planned)
        .unwrap_or_else(|e| panic!("{e}: {:?} {:?} {:?}", c.axis.limits(), c.start, c.target));
    let t = ours.duration();
    let theirs = ruckig_scaled(c, 1.0).unwrap_or(f64::NAN);
    if (t - theirs).abs() <= tolerance(t) {
        return (Verdict::Agree, t, theirs);
    }
    let r = replay(c, &ours);
    let feasible = r.violation <= 1e-9 && r.end_miss <= 1e-9;
    // Loosened by 1e-9 Ruckig is at most T*; tightened at least (if it accepts the input).
    let loose = ruckig_scaled(c, 1.0 + 1e-9);
    let tight = ruckig_scaled(c, 1.0 - 1e-9);
    // 3e-9: the perturbation itself moves the optimum by up to about 1e-9 relative per
    // limit (d T*/d log(limit) is at most T* for each of the three).
    let slack = 3.0 * tolerance(t);
    let above_loose = loose.is_some_and(|lo| t >= lo - slack);
    let below_tight = tight.is_none_or(|hi| t <= hi + slack);
    let in_bracket = above_loose && below_tight;
    let resolved = feasible && in_bracket;
    let verdict = if t > theirs {
        Verdict::OursSlower
    } else if !resolved {
        Verdict::Unresolved
    } else if theirs.is_nan() {
        Verdict::RuckigFailed
    } else {
        Verdict::RuckigSlower
    };
    (verdict, t, theirs)
}

/// A case where Ruckig is slow, on the kinematic axis (J = G = 1): the start's fastest
/// return to zero acceleration ends exactly on the lower speed limit, v₀ − a₀²/(2 j) = −v_max.
/// Ruckig 0.19.4 (C++) answers 9.706 s there and 5.179 s with v_max × (1 ± 1e-9).
fn peak_on_speed_limit() -> Case {
    let (v_max, a_max, j_max) = (0.604656323133023, 0.9293138329312559, 1219.1512981698866);
    Case {
        axis: OtgAxis::new(
            1.0,
            1.0,
            0.0,
            OtgLimits::symmetric(j_max, a_max, v_max),
            1e-3,
        )
        .unwrap(),
        start: AxisState {
            position: -0.05803047149245982,
            speed: -0.6043893001547223,
            torque: -0.8068970326336985,
        },
        target: OtgTarget {
            position: -2.9927587778711784,
            speed: 0.0,
        },
    }
}

/// The same case mirrored (p, v, a) → (−p, −v, −a): the peak lands on the upper limit.
fn mirrored(c: &Case) -> Case {
    Case {
        axis: c.axis,
        start: AxisState {
            position: -c.start.position,
            speed: -c.start.speed,
            torque: -c.start.torque,
        },
        target: OtgTarget {
            position: -c.target.position,
            speed: -c.target.speed,
        },
    }
}

#[test]
fn start_peak_on_the_speed_limit() {
    let c = peak_on_speed_limit();
    let l = c.axis.limits();
    // The construction of the case: the return ends on the limit to the last digits.
    let peak = c.start.speed - c.start.torque.powi(2) / (2.0 * l.torque_rate_max);
    assert!((peak - l.speed_min).abs() < 1e-15, "{peak}");
    let flipped = mirrored(&c);
    for c in [c, flipped] {
        let planned = input(&c, Mode::Continuous);
        let traj = plan(&planned).unwrap();
        let t = traj.duration();
        // 5.179 s: Ruckig 0.19.4 (C++) with v_max × (1 ± 1e-9).
        assert!((t - 5.179).abs() < 5e-4, "{t}");
        let r = replay(&c, &traj);
        assert!(r.violation <= 1e-12 && r.end_miss <= 1e-12, "{r:?}");
        let (loose, tight) = (
            ruckig_scaled(&c, 1.0 + 1e-9).unwrap(),
            ruckig_scaled(&c, 1.0 - 1e-9).unwrap(),
        );
        assert!(
            t >= loose - 3.0 * tolerance(t) && t <= tight + 3.0 * tolerance(t),
            "{loose} ≤ {t} ≤ {tight}"
        );
        // Ruckig's own answer is never faster than ours (it may be slower, as here).
        let theirs = ruckig_scaled(&c, 1.0).unwrap();
        println!("ours {t}, rsruckig {theirs}, with limits × (1 ± 1e-9) {loose} {tight}");
        assert!(theirs >= t - tolerance(t), "{theirs} {t}");
        assert_eq!(judge(&c).0, Verdict::RuckigSlower);
    }
}

/// Cases the campaign found where the planner as it was before was slower than Ruckig (60
/// of 10⁶, by up to 3.7×): up-down-up profiles whose acceleration keeps its sign, the
/// switch inside the start's first ramp, where the gap crosses zero two or three times.
/// Each now agrees with rsruckig to 1e-9 relative and replays within the limits.
#[test]
fn up_down_up_with_the_acceleration_of_one_sign() {
    let limits = |j: f64, a_lo: f64, a_hi: f64, v_lo: f64, v_hi: f64| OtgLimits {
        torque_rate_min: -j,
        torque_rate_max: j,
        torque_min: a_lo,
        torque_max: a_hi,
        speed_min: v_lo,
        speed_max: v_hi,
    };
    let cases = [
        // Two roots; Ruckig 1.5361 s, formerly 2.7140 s.
        (
            limits(
                3.0683774487291684,
                -4.258226550860056,
                2.517357120769887,
                -1.5809269303449645,
                2.665095494203398,
            ),
            [-2.747118664363659, 2.573085389446004, -4.056992129318588],
            [-2.018119346245039, -0.6561303798576805],
        ),
        // The start holds the acceleration limit: the gap is stationary at t = 0; Ruckig
        // 2.1111 s, formerly 4.0721 s.
        (
            limits(
                2.9230315032239456,
                -3.3073927839618125,
                4.846729093121553,
                -3.4600453242841396,
                3.2643127687465436,
            ),
            [2.7021194490798788, 1.6863903115640588, -3.3073927839618125],
            [-0.09488516447893147, -3.2607674141857537],
        ),
        // Three roots (two extrema, equal signs at both ends); Ruckig 3.4419 s, formerly
        // 5.1397 s.
        (
            limits(
                1.465370012664272,
                -4.567600713461504,
                3.3221013631473433,
                -3.545068518813129,
                4.437080300557458,
            ),
            [1.7463879637627624, 2.5276612759401615, -2.676700562197156],
            [-1.107733587707675, -3.1510344593200745],
        ),
        // Mirrored sign of the acceleration; Ruckig 2.4390 s, formerly 5.0460 s.
        (
            limits(
                1.1707533046581127,
                -0.579140106404633,
                3.3408160404053695,
                -4.57595911663067,
                1.419815778341994,
            ),
            [1.018093897134741, -2.010584286503038, 2.271802357836692],
            [0.8136723111523265, 0.9972676308182509],
        ),
    ];
    for (l, [p, v, a], [pf, vf]) in cases {
        let c = Case {
            axis: OtgAxis::new(1.0, 1.0, 0.0, l, 1e-3).unwrap(),
            start: AxisState {
                position: p,
                speed: v,
                torque: a,
            },
            target: OtgTarget {
                position: pf,
                speed: vf,
            },
        };
        let (verdict, ours, theirs) = judge(&c);
        assert_eq!(verdict, Verdict::Agree, "ours {ours} ruckig {theirs}");
        let r = replay(&c, &plan(&input(&c, Mode::Continuous)).unwrap());
        assert!(r.violation <= 1e-12 && r.end_miss <= 1e-12, "{r:?}");
    }
}

/// A random case of the oracle test's kind, with probability ½ pushed onto a degenerate
/// contact: the start's fastest return to zero acceleration ending exactly on a speed
/// limit (as above), the start at a speed limit with zero acceleration, the start at an
/// acceleration limit, the target speed at a speed limit, or the target at the start
/// position. Returns the case and the class (0 = generic).
fn degenerate_case(rng: &mut Rng) -> (Case, usize) {
    let mut c = case(rng);
    if rng.next() < 0.5 {
        return (c, 0);
    }
    let l = *c.axis.limits();
    let class = 1 + (rng.next() * 5.0) as usize % 5;
    let j = l.torque_rate_max;
    match class {
        1 => {
            // v₀ ∓ a₀²/(2 j) on the limit the acceleration drives towards, if that start
            // lies within the limits.
            let a = c.start.torque;
            let v = if a < 0.0 {
                l.speed_min + a * a / (2.0 * j)
            } else {
                l.speed_max - a * a / (2.0 * j)
            };
            c.start.speed = v.clamp(l.speed_min, l.speed_max);
        }
        2 => {
            c.start.speed = if rng.next() < 0.5 {
                l.speed_min
            } else {
                l.speed_max
            };
            c.start.torque = 0.0;
        }
        3 => {
            c.start.torque = if rng.next() < 0.5 {
                l.torque_min
            } else {
                l.torque_max
            };
        }
        4 => {
            c.target.speed = if rng.next() < 0.5 {
                l.speed_min
            } else {
                l.speed_max
            };
        }
        _ => c.target.position = c.start.position,
    }
    (c, class)
}

const CLASSES: [&str; 6] = [
    "generic",
    "start peak on a speed limit",
    "start at a speed limit, a = 0",
    "start at an acceleration limit",
    "target speed at a speed limit",
    "target position = start position",
];

/// 10⁶ cases (or `OTG_CAMPAIGN_CASES`): every case agrees with Ruckig or is one where
/// Ruckig is slower or fails and ours is feasible and inside the perturbed-limit bracket;
/// none is unresolved and none has ours slower. Prints the counts per class.
#[test]
#[ignore = "campaign of 10⁶ cases, ~10 s in release"]
fn campaign_against_ruckig() {
    let n: usize = std::env::var("OTG_CAMPAIGN_CASES")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(1_000_000);
    let seed = std::env::var("OTG_CAMPAIGN_SEED")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(0xD15A_6EED_2026_u64);
    let mut rng = Rng(seed);
    // Per class: cases, agree, Ruckig slower, ours slower, Ruckig failed, unresolved.
    let mut counts = [[0usize; 6]; 6];
    let mut worst_gain = (0.0_f64, 0.0_f64, 0.0_f64);
    for _ in 0..n {
        let (c, class) = degenerate_case(&mut rng);
        let (verdict, ours, theirs) = judge(&c);
        let column = match verdict {
            Verdict::Agree => 1,
            Verdict::RuckigSlower => 2,
            Verdict::OursSlower => 3,
            Verdict::RuckigFailed => 4,
            Verdict::Unresolved => 5,
        };
        counts[class][0] += 1;
        counts[class][column] += 1;
        if verdict != Verdict::Agree {
            if verdict == Verdict::RuckigSlower && theirs - ours > worst_gain.0 {
                worst_gain = (theirs - ours, ours, theirs);
            }
            if verdict != Verdict::RuckigSlower {
                println!(
                    "{verdict:?} ({}): ours {ours} ruckig {theirs}: {:?} {:?} {:?}",
                    CLASSES[class],
                    c.axis.limits(),
                    c.start,
                    c.target
                );
            }
        }
    }
    println!(
        "{n} cases: class: [cases, agree (1e-9), Ruckig slower, ours slower, Ruckig failed, \
         unresolved]"
    );
    for (name, row) in CLASSES.iter().zip(&counts) {
        println!("  {name}: {row:?}");
    }
    println!(
        "largest gain over Ruckig: {:.3e} s (ours {}, Ruckig {})",
        worst_gain.0, worst_gain.1, worst_gain.2
    );
    let total = |k: usize| counts.iter().map(|row| row[k]).sum::<usize>();
    assert_eq!(total(3) + total(5), 0, "see the cases printed above");
}
