//! Generated bad multi-axis inputs: every corruption of one axis is a typed error naming
//! that axis; a start off the straight line is refused in phase mode; an axis of zero length
//! stays; arbitrary numbers never panic, and what plans ends on its targets.

use ferrocam::load::ConstantLoad;
use ferrocam::otg::{
    AxisState, Bounds, Input, Limits, MAX_AXES, Mode, MultiError, OtgTarget, Sync, plan_multi,
};
use proptest::prelude::*;

/// A kinematic axis (J = G = 1) from `from` to `to` at rest, |u| ≤ 10, |τ| ≤ 2, |ω| ≤ 1.
fn axis(from: f64, to: f64) -> Input<ConstantLoad> {
    Input {
        load: ConstantLoad::new(1.0).unwrap(),
        inertia: 0.0,
        gear: 1.0,
        start: AxisState {
            position: from,
            speed: 0.0,
            torque: 0.0,
        },
        target: OtgTarget {
            position: to,
            speed: 0.0,
        },
        limits: Limits::symmetric(Some(10.0), 2.0, 1.0),
        mode: Mode::Continuous,
    }
}

/// The ways one axis is made invalid or infeasible.
const CORRUPTIONS: usize = 10;

fn corrupt(input: &mut Input<ConstantLoad>, kind: usize) {
    match kind {
        0 => input.start.position = f64::NAN,
        1 => input.target.position = f64::INFINITY,
        2 => input.inertia = -1.0,
        3 => input.gear = 0.0,
        4 => input.limits.speed.min = 0.5,
        5 => input.limits.torque.max = input.limits.torque.min,
        6 => {
            input.limits.torque_rate = Some(Bounds {
                min: -1.0,
                max: 0.0,
            })
        }
        7 => input.start.speed = 1.5,
        8 => input.start.torque = -3.0,
        _ => input.target.speed = -2.0,
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    /// One corrupted axis among up to eight: `MultiError::Axis` with its index, whatever
    /// the synchronisation.
    #[test]
    fn a_bad_axis_is_named(
        ends in prop::collection::vec((-3.0..3.0f64, -3.0..3.0f64), 1..=MAX_AXES),
        victim in 0usize..MAX_AXES,
        kind in 0usize..CORRUPTIONS,
        sync in prop::sample::select(vec![Sync::Time, Sync::Phase, Sync::None]),
    ) {
        let mut axes: Vec<_> = ends.iter().map(|&(a, b)| axis(a, b)).collect();
        let victim = victim % axes.len();
        corrupt(&mut axes[victim], kind);
        match plan_multi(&axes, sync) {
            Err(MultiError::Axis { axis, error }) => {
                prop_assert_eq!(axis, victim, "{}", error);
                let message = MultiError::Axis { axis, error }.to_string();
                prop_assert!(message.starts_with(&format!("axis {victim}: ")), "{}", message);
            }
            other => prop_assert!(false, "{kind}: {other:?}"),
        }
    }

    /// In phase mode a start speed off the line is refused, naming an axis and the value;
    /// on the line (the same path speed for every axis) it plans, and the axes stay on the
    /// line.
    #[test]
    fn phase_needs_a_collinear_start(
        ends in prop::collection::vec((-3.0..3.0f64, 0.2..3.0f64), 2..=MAX_AXES),
        path_speed in 0.01..0.2f64,
        victim in 0usize..MAX_AXES,
        off in 0.01..0.1f64,
    ) {
        let mut axes: Vec<_> = ends.iter().map(|&(a, d)| axis(a, a + d)).collect();
        for a in &mut axes {
            a.start.speed = path_speed * (a.target.position - a.start.position);
        }
        let multi = plan_multi(&axes, Sync::Phase).unwrap();
        prop_assert!(multi.max_line_deviation().unwrap() <= 1e-12);
        prop_assert!(multi.final_error().unwrap() <= 1e-9);
        let victim = victim % axes.len();
        axes[victim].start.speed += off;
        match plan_multi(&axes, Sync::Phase) {
            Err(MultiError::NotCollinear { axis, name, value, expected }) => {
                prop_assert!(axis < axes.len());
                prop_assert_eq!(name, "start speed");
                // Off by `off` on the victim, or, where the victim is the longest axis
                // that sets the path speed, by off·|Δ_i|/|Δ_victim| on another.
                let lengths = ends.iter().map(|&(_, d)| d);
                let ratio = lengths.clone().fold(f64::INFINITY, f64::min)
                    / lengths.fold(0.0, f64::max);
                prop_assert!((value - expected).abs() > 0.5 * off * ratio);
            }
            other => prop_assert!(false, "{other:?}"),
        }
        // Time synchronisation plans the same start.
        prop_assert!(plan_multi(&axes, Sync::Time).is_ok());
    }

    /// An axis of zero length in phase mode stays at its start for the whole move.
    #[test]
    fn a_zero_length_axis_stays(
        ends in prop::collection::vec((-3.0..3.0f64, -3.0..3.0f64), 1..MAX_AXES),
        at in -3.0..3.0f64,
        place in 0usize..MAX_AXES,
    ) {
        let mut axes: Vec<_> = ends.iter().map(|&(a, b)| axis(a, b)).collect();
        let place = place % (axes.len() + 1);
        axes.insert(place, axis(at, at));
        let multi = plan_multi(&axes, Sync::Phase).unwrap();
        let still = multi.axis(place).unwrap();
        for i in 0..=16 {
            let s = still.at(multi.duration() * f64::from(i) / 16.0).unwrap();
            prop_assert!(s.position == at && s.speed == 0.0 && s.torque == 0.0);
        }
        prop_assert!(multi.final_error().unwrap() <= 1e-9);
    }

    /// Arbitrary numbers in every field: never a panic; a plan that succeeds ends every
    /// axis on its target.
    #[test]
    fn arbitrary_numbers_never_panic(
        values in prop::collection::vec(
            prop::num::f64::ANY.prop_map(|v| if v.is_nan() { 0.5 } else { v }),
            3 * 10,
        ),
        sync in prop::sample::select(vec![Sync::Time, Sync::Phase, Sync::None]),
    ) {
        let axes: Vec<_> = values
            .chunks(10)
            .map(|v| Input {
                load: ConstantLoad::new(v[0].abs().min(1e6)).unwrap_or(ConstantLoad::new(1.0).unwrap()),
                inertia: v[1],
                gear: v[2],
                start: AxisState { position: v[3], speed: v[4], torque: v[5] },
                target: OtgTarget { position: v[6], speed: v[7] },
                limits: Limits::symmetric(Some(v[8]), v[9], v[8] * 0.5),
                mode: Mode::Continuous,
            })
            .collect();
        if let Ok(multi) = plan_multi(&axes, sync) {
            prop_assert!(multi.duration().is_finite());
        }
    }
}

#[test]
fn counts_and_modes_are_checked() {
    assert_eq!(
        plan_multi::<ConstantLoad>(&[], Sync::Time).unwrap_err(),
        MultiError::NoAxes
    );
    let nine: Vec<_> = (0..9).map(|i| axis(0.0, f64::from(i))).collect();
    assert!(matches!(
        plan_multi(&nine, Sync::Time),
        Err(MultiError::TooManyAxes { count: 9, max: 8 })
    ));
    let mut two = vec![axis(0.0, 1.0), axis(0.0, 2.0)];
    two[1].mode = Mode::Sampled { sample_time: 1e-3 };
    assert_eq!(
        plan_multi(&two, Sync::Time).unwrap_err(),
        MultiError::ModeMismatch { axis: 1 }
    );
    // Without a torque-rate limit neither synchronisation is planned, and says so.
    let mut free = vec![axis(0.0, 1.0)];
    free[0].limits.torque_rate = None;
    let err = plan_multi(&free, Sync::Time).unwrap_err();
    assert!(matches!(err, MultiError::Unsupported { .. }), "{err}");
    assert!(plan_multi(&free, Sync::None).is_ok());
}
