//! The identification methods end to end on the simulated reference axis (two-mass plant,
//! SPEC §4 axis): the oscillation-torque inertia test (Bäckström (2014), eq. 2.24–2.27),
//! the friction map (§4.4) and its feedforward, and ARX/IV of speed from torque under the
//! PRBS of eq. (3.1), compared with the plant's own frequency response.

use ferrocam::freq::ClosedLoop;
use ferrocam::identify::arx::{IoData, instrument, instrumental_variables, least_squares};
use ferrocam::identify::friction::{ConstantSpeedRun, FrictionSettings, friction_map};
use ferrocam::identify::inertia::{OscillationTest, oscillation_inertia};
use ferrocam::load::{ConstantLoad, Load, TableLoad, TablePoint};
use ferrocam::reference;
use ferrocam::sim::{
    Excitation, Experiment, ExperimentSample, Friction, MeasurementConfig, Prbs, TwoMass,
};
use std::f64::consts::PI;

/// Where the reference mechanism's inertia peaks (SPEC §4: 96.14°, J_l = 0.008867 kg·m²),
/// flat to second order: the oscillation and the PRBS run there.
const THETA_MAX: f64 = 96.14 * PI / 180.0;

fn run<L: Load>(
    excitation: Excitation,
    measurement: MeasurementConfig,
    friction: Option<Friction>,
    plant_load: L,
    model: Option<&dyn Load>,
    samples: usize,
) -> Vec<ExperimentSample> {
    let axis = reference::axis();
    let mut plant = TwoMass::new(&axis, plant_load, reference::STROKE).unwrap();
    if let Some(f) = friction {
        plant = plant.with_friction(f).unwrap();
    }
    let mut e = Experiment::new(
        &axis,
        reference::controller(),
        measurement,
        excitation,
        plant,
        model,
    )
    .unwrap();
    e.run(samples)
}

/// The oscillation test on the reference axis at the mechanism's largest inertia, with the
/// noise preset (2^20-count encoder, σ = 0.1 N·m torque noise): A = 0.038 rad at 5 Hz (one
/// of the thesis's §4.3 frequencies), the controller with feedforward from the mechanism
/// model. With α = 0.3 the estimate is within 1 % of J_r + J_l; with α = 0 the samples near
/// the zero crossings of sin ωt, where eq. (2.26) divides the noise by almost nothing, blow
/// up the mean and the variance. (At 10 Hz the coupling makes the load look
/// 1/(1 − ω² J_l/k) = 0.8 % heavier, +0.6 % on the total.)
#[test]
fn oscillation_inertia_on_the_simulated_axis() {
    let load = reference::load();
    let truth = reference::axis().rotor_inertia + load.inertia(THETA_MAX).0;
    let (amplitude, frequency) = (0.038, 5.0);
    let trace = run(
        Excitation::Sine {
            amplitude,
            frequency,
            centre: THETA_MAX,
        },
        MeasurementConfig::REALISTIC,
        None,
        load,
        Some(&load),
        16_000,
    );
    // The first 0.25 s settle the controller's integral.
    let steady = &trace[1000..];
    let time: Vec<f64> = steady.iter().map(|s| s.time).collect();
    let torque: Vec<f64> = steady.iter().map(|s| s.torque).collect();
    let estimate = |alpha| {
        oscillation_inertia(
            &OscillationTest {
                amplitude,
                frequency,
                alpha,
            },
            &time,
            &torque,
        )
        .unwrap()
    };
    let selected = estimate(0.3);
    let all = estimate(0.0);
    println!(
        "J_r + J_l = {truth:.6}; α = 0.3: {:.6} (var {:.3e}, {} samples, {:+.3} %); α = 0: {:.6} (var {:.3e}, {} samples, {:+.3} %)",
        selected.inertia,
        selected.variance,
        selected.samples_used,
        100.0 * (selected.inertia / truth - 1.0),
        all.inertia,
        all.variance,
        all.samples_used,
        100.0 * (all.inertia / truth - 1.0)
    );
    assert!((selected.inertia / truth - 1.0).abs() < 0.01);
    assert!(all.variance > 10.0 * selected.variance);
}

/// A known friction on the rotor — Coulomb c(θ) = 0.3 + 0.1 sin(2πθ/10°) N·m, viscous
/// 0.1 N·m·s/rad — mapped from constant-speed runs over 20° at the thesis's 2.18 °/s (one
/// pass) and 43.64 °/s (eight passes, each with its own noise) with the noise preset: the Coulomb map is within its standard error per bin
/// (the normalized errors have RMS ≈ 1, none beyond 4.5), the viscous coefficient within
/// 5 %. Fed forward (as the load torque of a table load), the map cuts the tracking error.
#[test]
fn friction_map_on_the_simulated_axis() {
    let friction = Friction {
        coulomb: 0.3,
        ripple: 0.1,
        ripple_period: 10f64.to_radians(),
        ripple_phase: 0.0,
        viscous: 0.1,
        smoothing_speed: 0.01,
    };
    let inertia = 0.005;
    let load = ConstantLoad::new(inertia).unwrap();
    let start = 20f64.to_radians();
    let (slow_speed, fast_speed) = (2.18f64.to_radians(), 43.64f64.to_radians());
    let span = 20f64.to_radians();
    let samples = |speed: f64| (span / speed / reference::axis().sample_time) as usize;
    let constant = |speed, model: &dyn Load, seed| {
        run(
            Excitation::ConstantSpeed { speed, start },
            MeasurementConfig {
                seed,
                ..MeasurementConfig::REALISTIC
            },
            Some(friction),
            load,
            Some(model),
            samples(speed),
        )
    };
    let slow = constant(slow_speed, &load, 1);
    let fast = constant(fast_speed, &load, 1);
    let passes: Vec<ExperimentSample> = (1..=8)
        .flat_map(|seed| constant(fast_speed, &load, seed))
        .collect();
    let as_run = |t: &[ExperimentSample]| {
        (
            t.iter().map(|s| s.position).collect::<Vec<_>>(),
            t.iter().map(|s| s.speed).collect::<Vec<_>>(),
            t.iter().map(|s| s.torque).collect::<Vec<_>>(),
        )
    };
    let (p1, s1, t1) = as_run(&slow);
    let (p2, s2, t2) = as_run(&passes);
    let map = friction_map(
        &ConstantSpeedRun {
            position: &p1,
            speed: &s1,
            torque: &t1,
        },
        Some(&ConstantSpeedRun {
            position: &p2,
            speed: &s2,
            torque: &t2,
        }),
        &FrictionSettings::default(),
    )
    .unwrap();
    // Interior bins (the ends are covered in part).
    let inner = &map.bins[1..map.bins.len() - 1];
    let z: Vec<f64> = inner
        .iter()
        .map(|b| (b.coulomb - friction.coulomb_at(b.theta)) / b.slow.standard_error())
        .collect();
    let z_rms = (z.iter().map(|v| v * v).sum::<f64>() / z.len() as f64).sqrt();
    let z_max = z.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let se = inner.iter().map(|b| b.slow.standard_error()).sum::<f64>() / inner.len() as f64;
    println!(
        "{} bins, mean SE {se:.4} N·m, normalized error RMS {z_rms:.2}, max {z_max:.2}; viscous {:.4} ± {:.4} (true 0.1)",
        inner.len(),
        map.viscous,
        map.viscous_standard_error
    );
    assert!(z_rms < 1.3 && z_max < 4.5, "{z_rms} {z_max}");
    assert!((map.viscous / 0.1 - 1.0).abs() < 0.05, "{}", map.viscous);

    // Feedforward of the map as T_l(θ) of a table load, as the thesis's Fig. 4.2: the
    // torque the feedback must still supply (applied minus feedforward, its mean removed)
    // and the tracking error fall.
    let points: Vec<TablePoint> = map
        .bins
        .iter()
        .map(|b| TablePoint {
            theta: b.theta,
            inertia,
            torque: Some(b.coulomb),
        })
        .collect();
    let table = TableLoad::new(&points).unwrap();
    let h = reference::axis().sample_time;
    let rms_about_mean = |x: &[f64]| {
        let mean = x.iter().sum::<f64>() / x.len() as f64;
        (x.iter().map(|v| (v - mean) * (v - mean)).sum::<f64>() / x.len() as f64).sqrt()
    };
    let figures = |t: &[ExperimentSample], model: &dyn Load, speed: f64| {
        let steady = &t[t.len() / 10..];
        let feedback: Vec<f64> = steady
            .iter()
            .map(|s| s.torque_ref - model.torque(start + speed * (s.time + 0.5 * h)))
            .collect();
        let error: Vec<f64> = steady
            .iter()
            .map(|s| s.position_ref - s.true_position)
            .collect();
        (rms_about_mean(&feedback), rms_about_mean(&error))
    };
    for (speed, without) in [(slow_speed, &slow), (fast_speed, &fast)] {
        let with = constant(speed, &table, 1);
        let (fb0, e0) = figures(without, &load, speed);
        let (fb1, e1) = figures(&with, &table, speed);
        println!(
            "{:.2} °/s: feedback torque RMS {fb0:.4} -> {fb1:.4} N·m ({:.0} % less), tracking error RMS {e0:.3e} -> {e1:.3e} rad ({:.0} % less)",
            speed.to_degrees(),
            100.0 * (1.0 - fb1 / fb0),
            100.0 * (1.0 - e1 / e0)
        );
        assert!(fb1 < 0.5 * fb0, "{fb0} -> {fb1}");
        assert!(e1 < e0, "{e0} -> {e1}");
    }
}

/// PRBS of eq. (3.1) on the reference axis at θ_test = 96.14° (K_p = 20 N·m/rad and a
/// damping K_d = 0.5 N·m·s/rad hold it there), 1 N·m, 11-bit register held 8 samples, three
/// data sets of 20 000 samples, exact speed at the sampling instants: ARX of the motor
/// speed from the applied torque by LS (order 3, which the zero-order-hold sampled two-mass
/// plant is exactly) and by IV (order 3, instruments from an order-30 LS model), d2c, and
/// the continuous response against the plant's own H(jω) (freq module) at J_l(θ_test) over
/// 1–200 Hz.
#[test]
fn prbs_identification_matches_the_plant() {
    let h = reference::axis().sample_time;
    let load = reference::load();
    let plant = ClosedLoop::new(
        &reference::axis(),
        load.inertia(THETA_MAX).0,
        reference::controller(),
    )
    .unwrap();
    let sets = prbs_sets(MeasurementConfig::IDEAL);
    let d: Vec<IoData> = sets
        .iter()
        .map(|(u, y)| IoData::new(u, y).unwrap())
        .collect();
    let ls = least_squares(&d[0], 3, h).unwrap();
    let high = least_squares(&d[0], 30, h).unwrap();
    let z = instrument(&high.model, &d[1]).unwrap();
    let iv = instrumental_variables(&d[1], &z, 3, h).unwrap();
    for (method, fit) in [("LS", &ls), ("IV", &iv)] {
        let g = fit.model.transfer_function().d2c().unwrap();
        let (mut mag, mut phase) = (0.0f64, 0.0f64);
        let mut f = 1.0;
        while f <= 200.0 {
            let (a, b) = (g.response(f), plant.plant(f));
            mag = mag.max((a.abs() / b.abs() - 1.0).abs());
            phase = phase.max((a / b).arg().to_degrees().abs());
            f *= 1.02;
        }
        println!(
            "{method} order 3: |H| error max {:.3} %, phase error max {:.3}° over 1–200 Hz; poles {:?}",
            100.0 * mag,
            phase,
            g.poles().unwrap()
        );
        assert!(mag < 0.01 && phase < 0.5, "{mag} {phase}");
    }
}

/// The same experiment with the noise preset: the speed is now the backward difference of
/// a 2^20-count encoder, the mean speed over the last sample, which lags half a sample (a
/// pole near z = 0 that the plant's order-3 model does not have) and is quantized to
/// 0.024 rad/s. The one-step residual on the third data set stays within 15 % of the
/// speed, but the cross-correlation test rejects the models (the quantization error is not
/// independent of the input), and a pure simulation drifts with the plant's integrator.
#[test]
fn prbs_identification_with_the_noise_preset() {
    let h = reference::axis().sample_time;
    let sets = prbs_sets(MeasurementConfig::REALISTIC);
    let d: Vec<IoData> = sets
        .iter()
        .map(|(u, y)| IoData::new(u, y).unwrap())
        .collect();
    let high = least_squares(&d[0], 30, h).unwrap();
    let z = instrument(&high.model, &d[1]).unwrap();
    for order in [3, 4] {
        let ls = least_squares(&d[0], order, h).unwrap();
        let iv = instrumental_variables(&d[1], &z, order, h).unwrap();
        let speed = d[2].output();
        let speed_rms = (speed.iter().map(|v| v * v).sum::<f64>() / speed.len() as f64).sqrt();
        for (method, fit) in [("LS", &ls), ("IV", &iv)] {
            let v = ferrocam::identify::validate::validate(&fit.model, &d[2]).unwrap();
            println!(
                "noise preset, {method} order {order}: residual σ {:.4} rad/s (speed RMS {speed_rms:.3}), cross statistic {:.1} (threshold {:.1}), simulation fit {:?} %",
                v.residual_sigma, v.cross_statistic, v.cross_threshold_95, v.simulation_fit
            );
            assert!(v.residual_sigma < 0.15 * speed_rms, "{}", v.residual_sigma);
        }
    }
}

/// Three PRBS data sets (applied torque, measured speed) at θ_test.
fn prbs_sets(measurement: MeasurementConfig) -> Vec<(Vec<f64>, Vec<f64>)> {
    (1..=3)
        .map(|seed: u32| {
            let trace = run(
                Excitation::Prbs {
                    amplitude: 1.0,
                    sequence: Prbs::new(11, 8, seed * 77).unwrap(),
                    position_gain: 20.0,
                    speed_gain: 0.5,
                    test_position: THETA_MAX,
                },
                MeasurementConfig {
                    seed: u64::from(seed),
                    ..measurement
                },
                None,
                reference::load(),
                None,
                20_000,
            );
            let excursion = trace
                .iter()
                .map(|s| (s.true_position - THETA_MAX).abs())
                .fold(0.0, f64::max);
            assert!(excursion < 3f64.to_radians(), "{excursion}");
            (
                trace.iter().map(|s| s.torque_ref).collect(),
                trace.iter().map(|s| s.speed).collect(),
            )
        })
        .collect()
}
