//! The cycle sequencer, the estimation movement, events and bad input.

use ferrocam::load::Load;
use ferrocam::profile::{Chebyshev, Direction};
use ferrocam::reference;
use ferrocam::sim::{
    EventTime, MeasurementConfig, Payload, Phase, Plant, SimError, Simulation, SimulationConfig,
    TwoMass, summarize,
};

fn estimating_config() -> SimulationConfig {
    SimulationConfig {
        estimation: Some(reference::estimation()),
        ..reference::simulation()
    }
}

fn simulation(
    config: SimulationConfig,
) -> Result<
    Simulation<TwoMass<ferrocam::load::SliderCrank>, ferrocam::load::SliderCrank, Chebyshev>,
    SimError,
> {
    let plant = TwoMass::new(&config.axis, reference::load(), reference::STROKE)?;
    Simulation::cheb5(config, plant, reference::load())
}

/// Cycle 2 of the paper's sequence (Fig. 13–14): the backward movement slowed ×10, x_est
/// rising one period 1/f = 50 samples before x_BA and falling once settled in A.
#[test]
fn estimation_cycle_timing() {
    let mut sim = simulation(estimating_config()).unwrap();
    let trace = sim.run_cycles(3).unwrap();
    for s in &trace {
        let f = s.flags;
        let n = [f.forward, f.rest_b, f.backward, f.rest_a];
        assert_eq!(n.iter().filter(|b| **b).count(), 1, "{s:?}");
        assert!(!f.estimation || s.cycle == 2);
        assert_eq!(
            s.torque_injection != 0.0,
            f.estimation && s.torque_injection != 0.0
        );
    }
    let est: Vec<_> = trace.iter().filter(|s| s.flags.estimation).collect();
    let first_ba = trace
        .iter()
        .position(|s| s.cycle == 2 && s.phase == Phase::Backward)
        .unwrap();
    let first_est = trace.iter().position(|s| s.flags.estimation).unwrap();
    assert_eq!(first_ba - first_est, 50);
    // One contiguous interval.
    assert_eq!(
        est.last().unwrap().index - est[0].index + 1,
        est.len() as u64
    );
    let backward: Vec<_> = trace
        .iter()
        .filter(|s| s.cycle == 2 && s.phase == Phase::Backward)
        .collect();
    assert_eq!(backward.len(), 2300);
    // x_est falls in the rest in A after the settling time, once the error averaged over the
    // last whole period (blocks of 50 samples from the first sample in A; the criterion sees
    // them one sample late) is within 3 mrad, and not one period earlier.
    let last = est.last().unwrap();
    assert_eq!(last.phase, Phase::RestA);
    let settle = last.phase_sample as usize + 1;
    assert_eq!(settle % 50, 0, "{settle}");
    assert!(settle < 2000, "timed out");
    let mean_error = |end: usize| {
        trace[end - 50..end]
            .iter()
            .map(|s| s.theta_ref - s.theta_measured)
            .sum::<f64>()
            / 50.0
    };
    let end = last.index as usize + 1;
    assert!(mean_error(end).abs() <= 3e-3);
    assert!(mean_error(end - 50).abs() > 3e-3);
    // The settling time extends the rest in A; the full t_A = 75 ms follows it:
    // 300 ms + (300 ms + 9 × 57.5 ms + t_set) + 300 ms at 0.25 ms per sample.
    eprintln!("t_set = {} ms", settle as f64 * 0.25);
    assert_eq!(trace.len(), 1200 + 1200 + 2070 + settle + 1200);
    let after = &trace[last.index as usize + 1];
    assert!(after.phase == Phase::RestA && !after.flags.estimation);
    let rest_after = trace
        .iter()
        .filter(|s| s.cycle == 2 && s.phase == Phase::RestA && !s.flags.estimation)
        .count();
    assert_eq!(rest_after, 300);
    // The injection is A sin(2π k/50) from the rise of x_est.
    let k = 12;
    let expected = 5.0 * (2.0 * std::f64::consts::PI * k as f64 / 50.0).sin();
    assert!((est[k].torque_injection - expected).abs() < 1e-12);
    // Slowed ×10 and without feedforward the position lags the reference: by eq. (19) the
    // profile is a half sine of amplitude Δθ/2 at f_PTP = 1/(2 · 575 ms), so the error
    // amplitude is about |1 − G1(f_PTP)| Δθ/2 (eq. 18, at J_l,max). The profile is not a pure
    // sine and J_l varies along the stroke, hence the ±30 % band.
    let moves = summarize(&trace, 0.25e-3);
    let slowed = moves
        .iter()
        .find(|m| m.cycle == 2 && m.phase == Phase::Backward)
        .unwrap();
    eprintln!("slowed backward: {slowed:?}");
    assert_eq!(slowed.saturated_samples, 0);
    let g1 = ferrocam::freq::ClosedLoop::new(&reference::axis(), 0.008867, reference::controller())
        .unwrap()
        .responses(1.0 / (2.0 * 0.575))
        .0;
    let lag = (ferrocam::numerics::Complex::from(1.0) - g1).abs() * reference::STROKE / 2.0;
    let ratio = slowed.max_tracking_error / lag;
    assert!(
        (0.7..1.3).contains(&ratio),
        "{ratio}: {slowed:?}, predicted {lag}"
    );
}

/// The est helper's reference run with the `--noise` preset: the measured signals carry the
/// encoder quantization and torque noise, and the same seed reproduces the run.
#[test]
fn noisy_measurements_are_seeded() {
    let config = SimulationConfig {
        measurement: MeasurementConfig::REALISTIC,
        ..estimating_config()
    };
    let a = simulation(config).unwrap().run_cycles(1).unwrap();
    let b = simulation(config).unwrap().run_cycles(1).unwrap();
    assert_eq!(a, b);
    let per_count = 2.0 * std::f64::consts::PI / f64::from(1u32 << 20);
    let noise: Vec<f64> = a.iter().map(|s| s.torque_measured - s.torque).collect();
    let sigma = (noise.iter().map(|n| n * n).sum::<f64>() / noise.len() as f64).sqrt();
    // 1200 samples: the standard error of σ is σ/√2400 ≈ 2 %; allow 10 %.
    assert!((sigma - 0.1).abs() < 0.01, "σ = {sigma}");
    for s in &a {
        let counts = s.theta_measured / per_count;
        assert!((counts - counts.round()).abs() < 1e-6);
        assert!(s.theta_measured <= s.theta + 1e-12 && s.theta - s.theta_measured < per_count);
    }
}

/// A payload change after the forward movement of cycle 2 (paper §5.2): the backward
/// movement of cycle 2 needs more torque than that of cycle 1.
#[test]
fn payload_change_takes_effect_at_the_event() {
    let config = reference::simulation();
    let mut heavy_geometry = reference::geometry();
    heavy_geometry.sledge_mass *= 1.2;
    let heavy = ferrocam::load::SliderCrank::new(heavy_geometry, [0.0, 0.0]).unwrap();
    let plant = TwoMass::new(
        &config.axis,
        Payload::new(
            reference::load(),
            heavy,
            config.axis.rotor_inertia,
            reference::STROKE,
        )
        .unwrap(),
        reference::STROKE,
    )
    .unwrap();
    let mut sim = Simulation::cheb5(config, plant, reference::load()).unwrap();
    // After the forward movement of cycle 1, so that the unsaturated forward movement of
    // cycle 2 shows the heavier sledge.
    let change = EventTime {
        cycle: 1,
        phase: Phase::RestB,
        offset: 0.0,
    };
    let mut trace = Vec::new();
    sim.run_cycles_with_payload_change(2, &change, |sim, s| {
        // The hook runs after the sample: the first sample of the rest in B already ran on
        // the new load.
        let changed = sim.plant_mut().load_mut().is_changed();
        assert_eq!(changed, s.cycle == 2 || s.phase != Phase::Forward, "{s:?}");
        trace.push(*s);
    })
    .unwrap();
    let moves = summarize(&trace, 0.25e-3);
    // +20 % sledge mass raises J_l by up to ~0.0015 kg·m² (most of J_l is the sledge).
    assert!(moves[2].rms_torque > moves[0].rms_torque + 1.0, "{moves:?}");
    // The load after the change is checked up front: J_l = 0.002 − 0.003 φ² is negative
    // near the ends of the stroke.
    let stroke = reference::STROKE;
    let good = ferrocam::load::PolynomialLoad::new(&[0.004], stroke).unwrap();
    let bad = ferrocam::load::PolynomialLoad::new(&[0.002, 0.0, -0.003], stroke).unwrap();
    assert!(Payload::new(good, bad, 0.0032, stroke).is_err());
    assert!(Payload::new(good, good, 0.0032, stroke).is_ok());
    let late = EventTime {
        offset: 0.2, // t_b = 93.75 ms
        ..change
    };
    assert!(matches!(
        sim.sequencer().event_offset(&late),
        Err(SimError::DoesNotFit { .. })
    ));
}

/// Profiles set during a run take effect at the next cycle.
#[test]
fn profiles_switch_at_the_cycle_start() {
    let mut sim = simulation(reference::simulation()).unwrap();
    sim.run_cycles(1).unwrap();
    sim.set_profiles(
        Chebyshev::cheb5(Direction::Forward),
        Chebyshev::cheb5(Direction::Backward),
    );
    let trace = sim.run_cycles(2).unwrap();
    assert_eq!(trace.len(), 1200);
    assert_eq!(trace[0].cycle, 2);
    assert_eq!(trace[0].theta_ref, 0.0);
}

#[test]
fn bad_input_is_rejected_with_a_clear_error() {
    let base = estimating_config();
    let message = |c: SimulationConfig| simulation(c).err().map(|e| e.to_string());

    let mut c = base;
    c.axis.sample_time = 0.0;
    assert_eq!(message(c).unwrap(), "sample_time must be > 0 s, got 0");
    let mut c = base;
    c.axis.stiffness = -4220.0;
    assert!(message(c).unwrap().starts_with("stiffness must be > 0"));
    let mut c = base;
    c.axis.rotor_inertia = -0.0032;
    assert!(message(c).unwrap().starts_with("rotor_inertia must be > 0"));
    let mut c = base;
    c.gains.position_gain = 100.0;
    c.gains.integral_gain = 100.0;
    c.gains.speed_gain = 0.5;
    assert!(message(c).unwrap().contains("unstable"), "{:?}", message(c));
    let mut c = base;
    c.estimation.as_mut().unwrap().frequency = 70.0;
    assert!(message(c).unwrap().contains("must be an integer"));
    let mut c = base;
    c.cycle.t_b = 0.01; // shorter than the 12.5 ms lead 1/f
    assert!(
        message(c)
            .unwrap()
            .contains("does not fit into the rest in B")
    );
    let mut c = base;
    c.estimation.as_mut().unwrap().max_settle_time = -0.1;
    assert!(
        message(c)
            .unwrap()
            .starts_with("max_settle_time must be >= 0")
    );
    let mut c = base;
    c.estimation.as_mut().unwrap().slowdown = 0.5;
    assert!(message(c).unwrap().starts_with("slowdown must be >= 1"));
    let mut c = base;
    c.cycle.t_ab = -0.07;
    assert_eq!(message(c).unwrap(), "t_ab must be > 0 s, got -0.07");
    // A negative load inertia is caught where the load meets the stroke.
    #[derive(Debug)]
    struct Negative;
    impl Load for Negative {
        fn inertia(&self, _: f64) -> (f64, f64) {
            (-0.001, 0.0)
        }
    }
    let err = TwoMass::new(&base.axis, Negative, reference::STROKE).unwrap_err();
    assert!(
        err.to_string().contains("the load inertia is -0.001"),
        "{err}"
    );
}
