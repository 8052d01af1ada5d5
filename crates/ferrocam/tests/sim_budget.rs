//! The simulator's size checks: absurd magnitudes of times, slow-downs, cycle counts,
//! stiffness or rotor inertia are refused before any step with the figure and the limit,
//! never a panic, an abort on allocation or a run of hours; and for any input the bound of
//! an accepted run lies within the budget.

use ferrocam::reference;
use ferrocam::sim::{
    MAX_RUN_SAMPLES, MAX_SUBSTEPS, SimError, Simulation, SimulationConfig, TwoMass,
};
use proptest::prelude::*;

fn simulation(
    config: SimulationConfig,
) -> Result<
    Simulation<
        TwoMass<ferrocam::load::SliderCrank>,
        ferrocam::load::SliderCrank,
        ferrocam::profile::Chebyshev,
    >,
    SimError,
> {
    let plant = TwoMass::new(&config.axis, reference::load(), config.cycle.stroke)?;
    Simulation::cheb5(config, plant, reference::load())
}

fn estimating() -> SimulationConfig {
    SimulationConfig {
        estimation: Some(reference::estimation()),
        ..reference::simulation()
    }
}

#[test]
fn absurd_runs_are_refused_with_the_figure() {
    // 4 294 967 295 cycles of 1200 samples.
    let sim = simulation(reference::simulation()).unwrap();
    match sim.check_run(u32::MAX) {
        Err(SimError::TooLong { samples, limit, .. }) => {
            assert!(
                (samples - 1200.0 * f64::from(u32::MAX)).abs() < 1e6,
                "{samples}"
            );
            assert_eq!(limit, MAX_RUN_SAMPLES);
        }
        other => panic!("{other:?}"),
    }
    // A movement of 1e5 s: 4e8 samples in one cycle.
    let mut config = reference::simulation();
    config.cycle.t_ab = 1e5;
    let e = simulation(config).unwrap().check_run(1).unwrap_err();
    assert!(
        e.to_string().contains("the run would take 4e8 samples"),
        "{e}"
    );
    // A slow-down of 10⁶ is beyond the accepted 10⁴; 10⁴ makes the estimation movement
    // 575 s long: 2.3·10⁶ samples.
    let mut config = estimating();
    config.estimation.as_mut().unwrap().slowdown = 1e6;
    assert!(matches!(simulation(config), Err(SimError::Invalid(_))));
    config.estimation.as_mut().unwrap().slowdown = 1e4;
    let e = simulation(config).unwrap().check_run(3).unwrap_err();
    assert!(matches!(e, SimError::TooLong { .. }), "{e}");
    // A longest settling time of 10⁹ s.
    let mut config = estimating();
    config.estimation.as_mut().unwrap().max_settle_time = 1e9;
    let e = simulation(config).unwrap().check_run(3).unwrap_err();
    assert!(matches!(e, SimError::TooLong { .. }), "{e}");
    // The reference run passes with its bound.
    assert_eq!(
        simulation(reference::simulation()).unwrap().check_run(3),
        Ok(3600)
    );
}

#[test]
fn a_coupling_too_stiff_or_too_damped_for_the_sample_time_is_refused() {
    let mut axis = reference::axis();
    axis.stiffness = 1e12;
    let e = TwoMass::new(&axis, reference::load(), reference::STROKE).unwrap_err();
    let SimError::TooStiff {
        substeps, limit, ..
    } = e
    else {
        panic!("{e:?}");
    };
    assert_eq!((substeps, limit), (13406.0, MAX_SUBSTEPS));
    // A very light rotor: the damping b (1/J_r + 1/J_l) = 4e7 1/s is the fastest mode,
    // real, not the resonance √(k (1/J_r + 1/J_l)) = 6.5e5 rad/s; RK4 at the resonance's
    // step would blow up on it (|λ h| ≈ 37 > 2.8).
    let mut axis = reference::axis();
    axis.rotor_inertia = 1e-8;
    let e = TwoMass::new(&axis, reference::load(), reference::STROKE).unwrap_err();
    let SimError::TooStiff { resonance, .. } = e else {
        panic!("{e:?}");
    };
    assert!((resonance / 4e7 - 1.0).abs() < 1e-3, "{resonance}");
    // The reference axis needs one sub-step per sample.
    let plant = TwoMass::new(&reference::axis(), reference::load(), reference::STROKE).unwrap();
    assert_eq!(plant.substeps(), 1);
}

/// A magnitude from 10⁻¹⁵ to 10¹⁵ of either sign.
fn magnitude() -> impl Strategy<Value = f64> {
    (-15..15_i32, 1.0..10.0_f64, any::<bool>())
        .prop_map(|(e, m, negative)| if negative { -1.0 } else { 1.0 } * m * 10f64.powi(e))
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// Whatever the magnitudes, setting up and sizing a run returns: an error, or a bound
    /// within the budget.
    #[test]
    fn sizing_never_panics(
        t_ab in magnitude(), t_ba in magnitude(), t_a in magnitude(),
        sample_time in magnitude(), stiffness in magnitude(), rotor in magnitude(),
        slowdown in magnitude(), settle in magnitude(), cycles in any::<u32>(),
    ) {
        let mut config = estimating();
        config.cycle.t_ab = t_ab;
        config.cycle.t_ba = t_ba;
        config.cycle.t_a = t_a;
        config.axis.sample_time = sample_time;
        config.axis.stiffness = stiffness;
        config.axis.rotor_inertia = rotor;
        let estimation = config.estimation.as_mut().unwrap();
        estimation.slowdown = slowdown;
        estimation.max_settle_time = settle;
        if let Ok(sim) = simulation(config)
            && let Ok(bound) = sim.check_run(cycles)
        {
            prop_assert!(bound <= MAX_RUN_SAMPLES);
        }
    }
}

#[test]
fn a_slowdown_beyond_1e4_is_refused() {
    use ferrocam::sim::check_slowdown;
    assert_eq!(check_slowdown(10.0), Ok(10.0));
    assert_eq!(
        check_slowdown(1e300).unwrap_err().to_string(),
        "slowdown must be <= 1e4, got 1e300"
    );
    assert!(check_slowdown(0.5).is_err() && check_slowdown(f64::NAN).is_err());
}
