//! The on-line loop on the reference mechanism (paper §4, Table 1; §5.2) with the
//! simulator's noise preset, against the off-line optimum on the true load.

use ferrocam::estimate::{EstimatorConfig, FitConfig, RootSelection};
use ferrocam::load::{SliderCrank, SliderCrankGeometry};
use ferrocam::profile::Phase;
use ferrocam::reference;
use ferrocam::sim::{
    AdaptiveRun, AdaptiveSettings, Cause, EstimationTiming, EventTime, MeasurementConfig,
    OfflineRun, Payload, Reduction, Sequencer, SimulationConfig, Trigger, TwoMass,
    offline_comparison, run_adaptive,
};

fn config() -> SimulationConfig {
    SimulationConfig {
        estimation: Some(reference::estimation()),
        measurement: MeasurementConfig::REALISTIC,
        ..reference::simulation()
    }
}

fn estimator() -> EstimatorConfig {
    let e = reference::estimation();
    let (axis, cycle) = (reference::axis(), reference::cycle());
    EstimatorConfig {
        axis,
        frequency: e.frequency,
        stroke: cycle.stroke,
        selection: RootSelection::Lower,
        fit: FitConfig::for_movement(5, e.slowdown * cycle.t_ba / axis.sample_time),
    }
}

/// The reference slider-crank with the sledge mass × (1 + `change`).
fn heavier(change: f64) -> SliderCrank {
    let g = reference::geometry();
    SliderCrank::new(
        SliderCrankGeometry {
            sledge_mass: g.sledge_mass * (1.0 + change),
            ..g
        },
        [0.0, 0.0],
    )
    .unwrap()
}

fn plant(after: SliderCrank) -> TwoMass<Payload<SliderCrank>> {
    let payload = Payload::new(reference::load(), after, 0.0032, reference::STROKE).unwrap();
    TwoMass::new(&reference::axis(), payload, reference::STROKE).unwrap()
}

fn online(cycles: u32, change: Option<&EventTime>) -> AdaptiveRun {
    run_adaptive(
        config(),
        &estimator(),
        plant(heavier(0.2)),
        reference::load(),
        &AdaptiveSettings::reference(cycles),
        change,
        &mut || 0.0,
    )
    .unwrap()
}

fn offline(load: SliderCrank) -> OfflineRun {
    let payload = Payload::new(load, load, 0.0032, reference::STROKE).unwrap();
    let plant = TwoMass::new(&reference::axis(), payload, reference::STROKE).unwrap();
    offline_comparison(config(), plant, load, &AdaptiveSettings::reference(3)).unwrap()
}

fn rel(a: f64, b: f64) -> f64 {
    a / b - 1.0
}

/// Paper Table 1 on the reference mechanism, noise preset on. Targets (brief/SPEC §4):
/// on-line T_RMS within 2 % of the off-line optimum both ways; forward reductions within
/// ±3 points of the one-mass optimum (−37.1 % RMS, −44.6 % peak, SPEC §4) — the closed loop
/// adds tracking and the two-mass coupling, and the fit error (ε ≈ 0.03) moves the optimum;
/// the backward cheb5 run saturates at the 42 N·m peak torque, which is why its reductions
/// are smaller (paper: −28.2 % / −16.1 %).
#[test]
fn on_line_comes_within_two_percent_of_the_off_line_optimum() {
    let run = online(3, None);
    let off = offline(reference::load());
    let (c1, c3) = (run.cycle(1).unwrap(), run.cycle(3).unwrap());
    assert!(!c1.estimation && run.cycle(2).unwrap().estimation && !c3.estimation);
    assert_eq!(c1.forward_profile.degree(), 5);
    assert_eq!(c3.forward_profile.degree(), 7);
    let u = &run.updates[0];
    assert_eq!((u.cycle, u.applied_from, u.overrun), (2, Some(3), false));
    assert!(u.rejected.is_none());
    // Paper §4.4: ε ≈ 0.03 on the machine; the simulation with the noise preset must do
    // at least as well as that (measured 0.026).
    assert!(u.fit_error < 0.03, "ε = {}", u.fit_error);
    let (fwd, bwd) = (off.optimized.forward, off.optimized.backward);
    let f = rel(c3.forward.rms_torque, fwd.rms_torque);
    let b = rel(c3.backward.rms_torque, bwd.rms_torque);
    println!("on-line vs off-line T_RMS: forward {f:+.4}, backward {b:+.4}");
    assert!(
        (0.0..0.02).contains(&f) && (0.0..0.02).contains(&b),
        "{f} {b}"
    );
    let online_fwd = Reduction::between(&c1.forward, &c3.forward);
    let online_bwd = Reduction::between(&c1.backward, &c3.backward);
    println!("on-line forward {online_fwd:?}, backward {online_bwd:?}");
    println!("off-line {:?}", off.reductions());
    assert!((online_fwd.rms + 0.371).abs() < 0.03, "{online_fwd:?}");
    assert!((online_fwd.peak + 0.446).abs() < 0.03, "{online_fwd:?}");
    // Cycle 1 backward saturates (cheb5 needs ~63 N·m in 57.5 ms), the optimum does not.
    assert!(c1.backward.saturated_samples > 0 && c3.backward.saturated_samples == 0);
    assert!((c1.backward.max_torque - 42.0).abs() < 1e-9);
    // The same run, cycle 1, is the off-line run's cycle 1 (same noise seed, same samples).
    assert_eq!(c1.forward, off.cheb5.forward);
}

/// Paper §5.2 with the trigger of §6: +20 % sledge mass after the forward movement of
/// cycle 4. The backward movement of cycle 4 needs more torque, the trigger fires, cycle 5
/// estimates, cycle 6 runs the new optimum. Target: its reductions against cheb5 on the
/// new mass within 3 points of the off-line optimum for the new mass.
#[test]
fn a_payload_change_is_detected_and_re_optimized() {
    let change = EventTime {
        cycle: 4,
        phase: Phase::RestB,
        offset: 0.0,
    };
    let run = online(6, Some(&change));
    assert_eq!(run.payload_changed_in, Some(4));
    assert_eq!(run.updates.len(), 2);
    let u = &run.updates[1];
    let Cause::RmsRise { cycle, phase, rise } = u.cause else {
        panic!("{:?}", u.cause);
    };
    assert_eq!(
        (cycle, phase, u.cycle, u.applied_from),
        (4, Phase::Backward, 5, Some(6))
    );
    assert!(rise > 0.05 && u.payload_changed);
    let off = offline(heavier(0.2));
    let c6 = run.cycle(6).unwrap();
    let (of, ob) = off.reductions();
    let nf = Reduction::between(&off.cheb5.forward, &c6.forward);
    let nb = Reduction::between(&off.cheb5.backward, &c6.backward);
    println!("after the change: on-line {nf:?} {nb:?}, off-line {of:?} {ob:?}");
    for (a, b) in [
        (nf.rms, of.rms),
        (nf.peak, of.peak),
        (nb.rms, ob.rms),
        (nb.peak, ob.peak),
    ] {
        assert!((a - b).abs() < 0.03, "{a} vs {b}");
    }
    // The re-optimized coefficients moved (the heavier sledge asks for a different cam).
    let (p3, p6) = (run.cycle(3).unwrap().forward_profile, c6.forward_profile);
    assert!((p3.free_coefficients()[1] - p6.free_coefficients()[1]).abs() > 1e-4);
}

/// An unchanged machine does not trigger: the cycle-to-cycle scatter stays far below 5 %.
#[test]
fn no_trigger_without_a_change_and_the_schedule_re_estimates() {
    let run = online(5, None);
    assert_eq!(run.updates.len(), 1);
    let r4 = rel(
        run.cycle(4).unwrap().backward.rms_torque,
        run.cycle(3).unwrap().backward.rms_torque,
    );
    assert!(r4.abs() < 1e-3, "{r4}");
    let mut settings = AdaptiveSettings::reference(5);
    settings.trigger = Trigger {
        every: Some(2),
        rms_rise: None,
    };
    let run = run_adaptive(
        config(),
        &estimator(),
        plant(reference::load()),
        reference::load(),
        &settings,
        None,
        &mut || 0.0,
    )
    .unwrap();
    let cycles: Vec<u32> = run.updates.iter().map(|u| u.cycle).collect();
    assert_eq!(cycles, [2, 4]);
    assert_eq!(run.updates[1].cause, Cause::Schedule);
    assert!(run.cycle(4).unwrap().estimation && !run.cycle(5).unwrap().estimation);
    // Warm-started from the first optimum on the same machine: hardly moves.
    let (a, b) = (
        run.cycle(3).unwrap().forward_profile,
        run.cycle(5).unwrap().forward_profile,
    );
    assert!((a.free_coefficients()[1] - b.free_coefficients()[1]).abs() < 1e-3);
}

/// A solve slower than t_A is an overrun: the profiles start one cycle later.
#[test]
fn an_overrun_delays_the_new_profiles_by_one_cycle() {
    let mut now = 0.0;
    let mut slow_clock = || {
        now += 0.05; // each reading 50 ms after the previous one
        now
    };
    let run = run_adaptive(
        config(),
        &estimator(),
        plant(reference::load()),
        reference::load(),
        &AdaptiveSettings::reference(4),
        None,
        &mut slow_clock,
    )
    .unwrap();
    // Two clock readings 50 ms apart: within t_A = 75 ms, no overrun.
    assert!((run.updates[0].solve_time - 0.05).abs() < 1e-12);
    assert!(!run.updates[0].overrun);
    let mut now = 0.0;
    let mut slower = || {
        now += 0.1;
        now
    };
    let run = run_adaptive(
        config(),
        &estimator(),
        plant(reference::load()),
        reference::load(),
        &AdaptiveSettings::reference(4),
        None,
        &mut slower,
    )
    .unwrap();
    let u = &run.updates[0];
    assert!(u.overrun && (u.available_time - 0.075).abs() < 1e-15);
    assert_eq!(u.applied_from, Some(4));
    assert_eq!(run.cycle(3).unwrap().forward_profile.degree(), 5);
    assert_eq!(run.cycle(4).unwrap().forward_profile.degree(), 7);
}

#[test]
fn bad_settings_are_rejected() {
    let run = |config: SimulationConfig, settings: AdaptiveSettings| {
        run_adaptive(
            config,
            &estimator(),
            plant(reference::load()),
            reference::load(),
            &settings,
            None,
            &mut || 0.0,
        )
        .map(|_| ())
        .unwrap_err()
        .to_string()
    };
    let e = run(config(), AdaptiveSettings::reference(2));
    assert!(e.contains("cycles must be > the estimation cycle"), "{e}");
    let no_estimation = SimulationConfig {
        estimation: None,
        ..config()
    };
    let e = run(no_estimation, AdaptiveSettings::reference(3));
    assert!(e.contains("estimation movement is needed"), "{e}");
    let mut first = config();
    first.estimation.as_mut().unwrap().cycle = 1;
    let e = run(first, AdaptiveSettings::reference(3));
    assert!(e.contains(">= 2"), "{e}");
    let mut s = AdaptiveSettings::reference(3);
    s.degree = 4;
    assert!(run(config(), s).contains("degree must be >= 5"));
    let mut s = AdaptiveSettings::reference(3);
    s.trigger.every = Some(1);
    assert!(run(config(), s).contains(">= 2 cycles"));
    let mut s = AdaptiveSettings::reference(3);
    s.trigger.rms_rise = Some(-0.1);
    assert!(run(config(), s).contains("rms_rise must be > 0"));
}

#[test]
fn re_estimation_cannot_be_scheduled_into_the_past() {
    let times = reference::cycle();
    let mut seq = Sequencer::new(times, 0.25e-3, None).unwrap();
    assert!(seq.schedule_estimation(3).is_err());
    let timing = EstimationTiming {
        cycle: 2,
        slowdown: 10.0,
        window: 50,
        settle_tolerance: 3e-3,
        max_settle_samples: 2000,
    };
    let mut seq = Sequencer::new(times, 0.25e-3, Some(timing)).unwrap();
    assert!(seq.schedule_estimation(1).is_err());
    seq.schedule_estimation(4).unwrap();
    assert_eq!(seq.estimation_cycle(), Some(4));
    assert_eq!(seq.phase_durations(4)[2], 10.0 * times.t_ba);
    assert_eq!(seq.phase_durations(2)[2], times.t_ba);
}
