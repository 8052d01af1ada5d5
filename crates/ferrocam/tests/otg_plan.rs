//! The front door `otg::plan`: which planner each input reaches, and that every trajectory
//! answers the same questions consistently (duration, state at any time, samples, phases,
//! limit and end checks), whatever planned it. The planners' own accuracy is tested against
//! their references in otg_oracle.rs, otg_varying.rs and otg_varying_sampled.rs.

use ferrocam::load::{ConstantLoad, Load, TableLoad, TablePoint};
use ferrocam::otg::{
    AxisState, Bounds, Control, Input, Limits, Mode, OtgError, OtgTarget, Planner, plan,
};
use proptest::prelude::*;

/// The constant-inertia reference axis of Bäckström (2014), §4.6: J = 0.1 kg·m², G = 33,
/// |u| ≤ 100 N·m/s, |τ| ≤ 0.5 N·m, |ω| ≤ 2 rad/s, rest to `to` rad.
fn reference(to: f64, mode: Mode) -> Input<ConstantLoad> {
    Input {
        load: ConstantLoad::new(0.1).unwrap(),
        inertia: 0.0,
        gear: 33.0,
        start: AxisState::default(),
        target: OtgTarget {
            position: to,
            speed: 0.0,
        },
        limits: Limits::symmetric(Some(100.0), 0.5, 2.0),
        mode,
    }
}

/// A pendulum J = 0.01 (2 + cos θ) kg·m², T_l = 1.5 sin θ N·m as a 1° table over −10°…100°.
fn pendulum() -> TableLoad {
    let rows = (-10..=100)
        .map(|deg| {
            let q = f64::from(deg).to_radians();
            TablePoint {
                theta: q,
                inertia: 0.01 * (2.0 + q.cos()),
                torque: Some(1.5 * q.sin()),
            }
        })
        .collect::<Vec<_>>();
    TableLoad::new(&rows).unwrap()
}

fn pendulum_input(torque_rate: Option<f64>, mode: Mode) -> Input<TableLoad> {
    let load = pendulum();
    let start = AxisState {
        position: 0.0,
        speed: 0.0,
        torque: load.torque(0.0),
    };
    Input {
        load,
        inertia: 0.0,
        gear: 1.0,
        start,
        target: OtgTarget {
            position: 1.0,
            speed: 0.0,
        },
        limits: Limits::symmetric(torque_rate, 10.0, 20.0),
        mode,
    }
}

/// Every trajectory: phases sum to the duration, `samples` on its grid equal `at` there,
/// the state is continuous in time at a phase boundary, and the checks pass.
fn consistent<L: Load>(input: &Input<L>, planner: Planner) {
    let traj = plan(input).unwrap();
    assert_eq!(traj.planner(), planner);
    let total: f64 = traj.phases().map(|p| p.duration).sum();
    assert!(
        (total - traj.duration()).abs() <= 1e-12 * traj.duration(),
        "{planner:?}: phases {total} vs {}",
        traj.duration()
    );
    let h = traj.duration() / 37.0;
    let samples = traj.samples(h).unwrap();
    assert_eq!(samples.len(), 38);
    for s in &samples[..37] {
        let at = traj.at(s.time).unwrap();
        assert_eq!(at.position, s.position, "{planner:?}");
        assert_eq!(at.torque, s.torque, "{planner:?}");
    }
    // The end of the grid is the end of the trajectory.
    assert_eq!(samples[37].time, traj.duration());
    assert!(traj.limit_violation().unwrap() <= 1e-9, "{planner:?}");
    assert!(traj.final_error().unwrap() <= 1e-9, "{planner:?}");
    // Position and speed are continuous across the first phase boundary.
    let t1 = traj.phases().next().unwrap().duration;
    let (a, b) = (traj.at(t1 - 1e-9).unwrap(), traj.at(t1 + 1e-9).unwrap());
    assert!((a.position - b.position).abs() < 1e-6, "{planner:?}");
    assert!((a.speed - b.speed).abs() < 1e-4, "{planner:?}");
}

#[test]
fn each_input_reaches_its_planner() {
    consistent(
        &reference(0.05, Mode::Continuous),
        Planner::ConstantContinuous,
    );
    consistent(
        &reference(0.05, Mode::Sampled { sample_time: 4e-4 }),
        Planner::ConstantSampled,
    );
    consistent(
        &pendulum_input(None, Mode::Continuous),
        Planner::VaryingContinuous,
    );
    consistent(
        &pendulum_input(Some(1000.0), Mode::Continuous),
        Planner::VaryingJerk,
    );
    consistent(
        &pendulum_input(Some(1000.0), Mode::Sampled { sample_time: 1e-3 }),
        Planner::VaryingSampled,
    );
    consistent(
        &pendulum_input(None, Mode::Sampled { sample_time: 1e-3 }),
        Planner::VaryingSampled,
    );
    // Constant dynamics without a torque-rate limit: the phase-plane planner. At
    // a = 165 rad/s² the speed limit 2 rad/s is reached after 2/165 s, so the move over
    // 0.05 rad takes 2/165 + 0.05/2 s.
    let mut input = reference(0.05, Mode::Continuous);
    input.limits.torque_rate = None;
    let traj = plan(&input).unwrap();
    assert_eq!(traj.planner(), Planner::VaryingContinuous);
    let want = 2.0 / 165.0 + 0.05 / 2.0;
    assert!((traj.duration() - want).abs() < 1e-9 * want);
}

/// The four cases of Bäckström (2014), §4.6 (Fig. 4.27, 4.29, 4.31, 4.33), through the
/// front door: continuous durations to 1e-9 relative against their closed forms (and
/// those to 7 digits), and 12, 82, 106 and 119 samples of 0.4 ms, each ending on the
/// target and keeping the limits at every sample.
#[test]
fn reference_figures_through_the_front_door() {
    // j = G u / J = 33 000 rad/s³, a = G τ / J = 165 rad/s², v = 2 rad/s.
    let (j, a, v) = (33_000.0_f64, 165.0_f64, 2.0_f64);
    // 0.0001 rad: no limit reached, T = 4 (d / (2 j))^(1/3).
    let t1 = 4.0 * (1e-4 / (2.0 * j)).cbrt();
    // 0.03 rad: acceleration limit reached, speed not: with ramps of a/j and plateaus t_p,
    // d = a (a/j + t_p)(2a/j + t_p), so T = a/j + √((a/j)² + 4 d/a).
    let t2 = a / j + ((a / j) * (a / j) + 4.0 * 0.03 / a).sqrt();
    // 0.05 rad: all limits, T = d/v + v/a + a/j.
    let t3 = 0.05 / v + v / a + a / j;
    // 1 rad with |u| ≤ 2000 N·m/s, |τ| ≤ 10 N·m, |ω| ≤ 30 rad/s: all limits again.
    let big = Limits::symmetric(Some(2000.0), 10.0, 30.0);
    let t4 = 1.0 / 30.0 + 30.0 / (33.0 * 10.0 / 0.1) + (33.0 * 10.0 / 0.1) / (33.0 * 2000.0 / 0.1);
    let sampled = Mode::Sampled { sample_time: 4e-4 };
    for (d, limits, want, rounded, samples) in [
        (1e-4, None, t1, 4.59422e-3, 12),
        (0.03, None, t2, 32.42759e-3, 82),
        (0.05, None, t3, 42.12121e-3, 106),
        (1.0, Some(big), t4, 47.42424e-3, 119),
    ] {
        let with = |mode| {
            let mut input = reference(d, mode);
            if let Some(l) = limits {
                input.limits = l;
            }
            input
        };
        let (ci, si) = (with(Mode::Continuous), with(sampled));
        let c = plan(&ci).unwrap();
        assert!(
            (c.duration() - want).abs() <= 1e-9 * want,
            "{d} rad: {} vs {want}",
            c.duration()
        );
        assert!((want - rounded).abs() < 1e-8, "{want} vs {rounded}");
        let s = plan(&si).unwrap();
        let grid = s.samples(4e-4).unwrap();
        assert_eq!(grid.len() - 1, samples, "{d} rad");
        assert!((s.continuous_duration().unwrap() - c.duration()).abs() < 1e-15);
        let last = grid.last().unwrap();
        assert!((last.position - d).abs() < 1e-9 * d.max(1e-3), "{last:?}");
        assert!(
            last.speed.abs() < 1e-9 && last.torque.abs() < 1e-9,
            "{last:?}"
        );
        let l = si.limits;
        for g in &grid {
            let u = l.torque_rate.unwrap();
            assert!(g.torque_rate.abs() <= u.max * (1.0 + 1e-9), "{g:?}");
            assert!(g.torque.abs() <= l.torque.max * (1.0 + 1e-9), "{g:?}");
            assert!(g.speed.abs() <= l.speed.max * (1.0 + 1e-9), "{g:?}");
        }
        assert!(s.limit_violation().unwrap() <= 1e-9 && c.limit_violation().unwrap() <= 1e-9);
    }
    // The constant trajectory's phases for 0.05 rad: up, hold, down, cruise, down, hold, up.
    let input = reference(0.05, Mode::Continuous);
    let rates: Vec<f64> = plan(&input)
        .unwrap()
        .phases()
        .map(|p| match p.control {
            Control::TorqueRate(u) => u,
            other => panic!("{other:?}"),
        })
        .collect();
    assert_eq!(rates, [100.0, 0.0, -100.0, 0.0, -100.0, 0.0, 100.0]);
}

#[test]
fn varying_phase_record_names_torques_and_cruise() {
    let mut input = pendulum_input(None, Mode::Continuous);
    input.limits.speed = Bounds::symmetric(8.0);
    let traj = plan(&input).unwrap();
    let controls: Vec<Control> = traj.phases().map(|p| p.control).collect();
    assert_eq!(
        controls,
        [
            Control::Torque(10.0),
            Control::Cruise(8.0),
            Control::Torque(-10.0)
        ]
    );
    // Along the cruise the speed is the limit and the torque holds it.
    let accel = traj.phases().next().unwrap().duration;
    let s = traj.at(accel + 0.01).unwrap();
    assert!((s.speed - 8.0).abs() < 1e-12, "{s:?}");
    assert!(traj.limit_violation().unwrap() <= 1e-9);
}

#[test]
fn refusals_are_typed_and_name_the_value() {
    // A position-dependent load plans rest to rest only.
    let mut input = pendulum_input(None, Mode::Continuous);
    input.start.speed = 1.0;
    assert!(matches!(
        plan(&input),
        Err(OtgError::NotRestToRest {
            name: "start speed",
            ..
        })
    ));
    // Magnitudes that leave the planner no digits.
    let mut input = reference(1.0, Mode::Continuous);
    input.load = ConstantLoad::new(1e-300).unwrap();
    let e = plan(&input).unwrap_err();
    assert!(matches!(e, OtgError::Magnitude { .. }), "{e}");
    assert!(e.to_string().contains("acceleration"), "{e}");
    let mut input = reference(1.0, Mode::Sampled { sample_time: 4e-4 });
    input.limits = Limits::symmetric(Some(1e300), 1e300, 1e300);
    assert!(matches!(plan(&input), Err(OtgError::Magnitude { .. })));
    // A sampled move of more than MAX_SAMPLES samples is refused before it is built.
    let e = plan(&reference(1e9, Mode::Sampled { sample_time: 4e-4 })).unwrap_err();
    assert!(matches!(e, OtgError::TooManySamples { .. }), "{e}");
    // The continuous plan of the same move is answered; only its samples are refused.
    let far = reference(1e9, Mode::Continuous);
    let c = plan(&far).unwrap();
    assert!((c.duration() - (1e9 / 2.0 + 2.0 / 165.0 + 165.0 / 33_000.0)).abs() < 1e-6);
    assert!(matches!(
        c.samples(4e-4),
        Err(OtgError::TooManySamples { .. })
    ));
    // Bad limits, states and sample times.
    let mut input = reference(1.0, Mode::Continuous);
    input.limits.speed.min = 0.5;
    assert!(
        plan(&input)
            .unwrap_err()
            .to_string()
            .starts_with("speed_min must be < 0")
    );
    let e = plan(&reference(f64::NAN, Mode::Continuous)).unwrap_err();
    assert!(
        e.to_string().contains("target position must be finite"),
        "{e}"
    );
    let e = plan(&reference(1.0, Mode::Sampled { sample_time: 0.0 })).unwrap_err();
    assert!(e.to_string().contains("sample_time must be > 0 s"), "{e}");
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(300))]

    /// Random inputs, valid or not, never panic: a result passes its checks or the error
    /// says what was wrong.
    #[test]
    fn any_input_gives_a_checked_result_or_an_error(
        inertia in prop_oneof![Just(0.0), 1e-6..10.0, Just(f64::NAN), Just(1e-300)],
        gear in prop_oneof![Just(1.0), 0.5..50.0, Just(-1.0), Just(0.0)],
        rate in prop_oneof![Just(None), (1.0..1e5).prop_map(Some), Just(Some(f64::INFINITY))],
        torque in prop_oneof![0.1..50.0, Just(1e300), Just(-1.0)],
        speed in prop_oneof![0.1..400.0, Just(0.0)],
        from in -3.0..3.0,
        to in prop_oneof![-3.0..3.0, Just(1e12), Just(f64::INFINITY)],
        v0 in prop_oneof![Just(0.0), -5.0..5.0],
        sampled in prop_oneof![Just(None), (1e-4..1e-2).prop_map(Some), Just(Some(-1.0))],
    ) {
        let input = Input {
            load: ConstantLoad::new(0.05).unwrap(),
            inertia: if inertia.is_nan() { 0.0 } else { inertia },
            gear,
            start: AxisState { position: from, speed: v0, torque: 0.0 },
            target: OtgTarget { position: to, speed: 0.0 },
            limits: Limits::symmetric(rate, torque, speed),
            mode: sampled.map_or(Mode::Continuous, |sample_time| Mode::Sampled { sample_time }),
        };
        match plan(&input) {
            Ok(traj) => {
                prop_assert!(traj.duration().is_finite() && traj.duration() >= 0.0);
                let scale = (to - from).abs().max(1.0);
                prop_assert!(traj.final_error().unwrap() <= 1e-9 * scale.max(2.0 * speed).max(2.0 * torque));
            }
            Err(e) => prop_assert!(!e.to_string().is_empty()),
        }
    }
}
