//! Physics checks of the plants and the closed loop against closed forms and SPEC §4.

use ferrocam::freq::ClosedLoop;
use ferrocam::load::{ConstantLoad, Load};
use ferrocam::profile::{Chebyshev, Direction, Kinematics, Movement};
use ferrocam::reference;
use ferrocam::sim::{OneMass, Phase, Plant, PlantState, Simulation, TwoMass, summarize};
use ferrocam::torque::{LoadTorque, rms_and_peak};
use std::f64::consts::PI;

/// With T = 0 and b = 0 the two-mass energy is conserved while J_l changes with θ_l; the
/// ½ dJ_l/dθ_l θ̇_l² term is what makes this hold.
#[test]
fn two_mass_energy_is_conserved_with_varying_inertia() {
    let mut axis = reference::axis();
    axis.damping = 0.0;
    let mut plant = TwoMass::new(&axis, reference::load(), reference::STROKE).unwrap();
    // RK4's energy error per step is about (ωh)⁶/72 at the coupling mode; 1e-6 over the
    // 4000 samples of 1 s at ω_max = 2090 rad/s needs ωh ≲ 0.03, i.e. 20 sub-steps.
    plant.set_substeps(axis.sample_time, 20);
    plant.set_state(PlantState {
        motor_angle: 0.5,
        motor_speed: 2.0,
        load_angle: 0.499,
        load_speed: 2.0,
    });
    let e0 = plant.energy();
    let (j_start, _) = reference::load().inertia(0.499);
    for _ in 0..4000 {
        plant.step(0.0);
    }
    let s = plant.state();
    let (j_end, _) = reference::load().inertia(s.load_angle);
    // The load moved through the inertia peak: J_l changed a lot.
    assert!(
        s.load_angle > 2.0 && (j_end - j_start).abs() > 1e-3,
        "{s:?}"
    );
    let drift = (plant.energy() - e0).abs() / e0;
    eprintln!("relative energy drift over 1 s: {drift:.2e}");
    assert!(drift < 1e-6, "relative energy drift {drift:e}");
}

/// The default sub-step rule (one RK4 step per sample on the reference axis) against a
/// 16× finer integration of the same closed-loop cycle: the coupling's physical damping
/// dominates RK4's numerical damping, so the two agree closely.
#[test]
fn default_substeps_match_a_fine_integration() {
    let axis = reference::axis();
    let coarse = TwoMass::new(&axis, reference::load(), reference::STROKE).unwrap();
    assert_eq!(coarse.substeps(), 1);
    let mut fine = coarse.clone();
    fine.set_substeps(axis.sample_time, 16);
    let (a, b) = (forward_torques(coarse), forward_torques(fine));
    let worst = a
        .iter()
        .zip(&b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max);
    eprintln!("largest torque difference, 1 vs 16 sub-steps: {worst:.2e} N·m");
    // 0.1 % of the 39 N·m peak.
    assert!(worst < 0.04, "largest torque difference {worst} N·m");
}

/// Open-loop small-signal run at the maximum load inertia: the speed/torque ratio at 80 Hz
/// reproduces |H(j2π·80)| of eq. (2).
#[test]
fn small_signal_run_reproduces_the_plant_gain() {
    let axis = reference::axis();
    let jl = 0.008867; // SPEC §4, J_l,max
    let load = ConstantLoad::new(jl).unwrap();
    let mut plant = TwoMass::new(&axis, load, reference::STROKE).unwrap();
    let n = 50; // 80 Hz at 0.25 ms
    let (mut xs, mut xt) = ((0.0, 0.0), (0.0, 0.0));
    // 0.5 s for the coupling mode (decay rate b(1/J_r + 1/J_l)/2 = 85 1/s) to die out,
    // then a DFT of the speed and the held torque over 20 whole periods.
    let settle = 2000;
    let periods = 20;
    for i in 0..settle + periods * n {
        let phase = 2.0 * PI * (i % n) as f64 / n as f64;
        let torque = 0.1 * phase.sin();
        let speed = plant.state().motor_speed;
        plant.step(torque);
        if i >= settle {
            xs.0 += speed * phase.cos();
            xs.1 += speed * phase.sin();
            xt.0 += torque * phase.cos();
            xt.1 += torque * phase.sin();
        }
    }
    let measured = f64::hypot(xs.0, xs.1) / f64::hypot(xt.0, xt.1);
    let h = ClosedLoop::new(&axis, jl, reference::controller())
        .unwrap()
        .plant(80.0)
        .abs();
    // The zero-order hold scales the fundamental by sinc(π f t_s) = 0.99934, and its images
    // at (N ± 1) f = 3.92 and 4.08 kHz, where |H| ≈ 1/(J_r ω) and the hold passes 1/49 of
    // the amplitude, alias back onto f with about 0.3 % each: 0.8 % measured. The brief
    // allows 1 %.
    let rel = (measured - h).abs() / h;
    eprintln!("small-signal |θ̇/T| {measured:.6} vs |H(80 Hz)| {h:.6}: {rel:.2e}");
    assert!(rel < 0.01, "measured {measured}, |H| {h}, {rel:e}");
}

/// Closed-loop injection run at rest: the speed/injection ratio at 80 Hz against |G3|
/// (eq. 18). The sampled controller acts on the measurement of the start of each sample,
/// a delay of about t_s/2 (3.6° at 80 Hz) the continuous G3 does not have.
#[test]
fn closed_loop_injection_matches_g3() {
    let axis = reference::axis();
    let jl = 0.008867;
    let load = ConstantLoad::new(jl).unwrap();
    let mut plant = TwoMass::new(&axis, load, reference::STROKE).unwrap();
    let mut controller = ferrocam::control::Controller::new(
        reference::controller(),
        axis.rotor_inertia,
        axis.peak_torque,
        axis.sample_time,
    )
    .unwrap();
    let n = 50;
    let (mut xs, mut xi) = ((0.0, 0.0), (0.0, 0.0));
    let settle = 4000;
    for i in 0..settle + 40 * n {
        let phase = 2.0 * PI * (i % n) as f64 / n as f64;
        let inj = 5.0 * phase.sin();
        let s = plant.state();
        let cmd = controller.update(
            &Kinematics::rest(0.0),
            s.motor_angle,
            s.motor_speed,
            None::<(&ConstantLoad, &Kinematics)>,
            inj,
        );
        plant.step(cmd.torque);
        if i >= settle {
            xs.0 += s.motor_speed * phase.cos();
            xs.1 += s.motor_speed * phase.sin();
            xi.0 += inj * phase.cos();
            xi.1 += inj * phase.sin();
        }
    }
    let measured = f64::hypot(xs.0, xs.1) / f64::hypot(xi.0, xi.1);
    let g3 = ClosedLoop::new(&axis, jl, reference::controller())
        .unwrap()
        .responses(80.0)
        .2
        .abs();
    let rel = (measured - g3).abs() / g3;
    eprintln!("closed-loop |θ̇/T_inj| {measured:.6} vs |G3(80 Hz)| {g3:.6}: {rel:.2e}");
    // |G3(80 Hz)| ≈ 0.091 is mostly the plant (|H| ≈ 0.089): the controller's delay changes
    // it by well under 2 %.
    assert!(rel < 0.02, "measured {measured}, |G3| {g3}, {rel:e}");
}

/// Runs one forward movement of cheb5 at full speed with feedforward and returns the applied
/// torques.
fn forward_torques<P: Plant>(plant: P) -> Vec<f64> {
    let config = reference::simulation();
    let mut sim = Simulation::cheb5(config, plant, reference::load()).unwrap();
    sim.run_cycles(1)
        .unwrap()
        .iter()
        .filter(|s| s.phase == Phase::Forward)
        .map(|s| s.torque)
        .collect()
}

/// As the coupling stiffens the two-mass motor torque converges to the one-mass torque
/// (the difference falls about as 1/k). Much stiffer still (4.22e6 N·m/rad, damping ratio
/// 0.003) the sample-to-sample torque steps ring the nearly undamped coupling mode and the
/// difference grows again to a few mN·m, so the sequence stops at 100×.
#[test]
fn stiff_coupling_converges_to_one_mass() {
    let axis = reference::axis();
    let one = forward_torques(OneMass::new(&axis, reference::load(), reference::STROKE).unwrap());
    let rms = |v: &[f64]| (v.iter().map(|t| t * t).sum::<f64>() / v.len() as f64).sqrt();
    let mut previous = f64::INFINITY;
    for k in [4.22e3, 4.22e4, 4.22e5] {
        let mut stiff = axis;
        stiff.stiffness = k;
        let two =
            forward_torques(TwoMass::new(&stiff, reference::load(), reference::STROKE).unwrap());
        let diff: Vec<f64> = one.iter().zip(&two).map(|(a, b)| a - b).collect();
        let d = rms(&diff);
        eprintln!("k = {k:e}: RMS torque difference {d:.4} N·m");
        assert!(d < 0.2 * previous, "k = {k}: {d} not 5× below {previous}");
        previous = d;
    }
    // At 100× the reference stiffness the difference is below 0.1 % of the 21.3 N·m RMS.
    assert!(previous < 1e-3 * rms(&one), "{previous}");
}

/// SPEC §4 cheb5 at full speed on the two-mass plant, feedforward on: the forward torque RMS
/// is within 3 % of the one-mass objective 21.299 N·m, the tracking error is small, and the
/// backward movement saturates at the 42 N·m peak torque.
#[test]
fn reference_cycle_on_the_two_mass_plant() {
    let config = reference::simulation();
    let plant = TwoMass::new(&config.axis, reference::load(), reference::STROKE).unwrap();
    let mut sim = Simulation::cheb5(config, plant, reference::load()).unwrap();
    let trace = sim.run_cycles(1).unwrap();
    let moves = summarize(&trace, config.axis.sample_time);
    assert_eq!(moves.len(), 2);
    let (fwd, bwd) = (moves[0], moves[1]);
    eprintln!("{fwd:?}\n{bwd:?}");
    assert_eq!(fwd.phase, Phase::Forward);
    // The objective of the foundation issue (one-mass eq. 9–11), which SPEC §4 gives as
    // 21.299 N·m.
    let movement = Movement::new(
        Chebyshev::cheb5(Direction::Forward),
        reference::STROKE,
        config.cycle.t_ab,
    )
    .unwrap();
    let one_mass_rms = rms_and_peak(
        &reference::load(),
        config.axis.rotor_inertia,
        &movement,
        LoadTorque::Neglect,
    )
    .unwrap()
    .rms;
    assert!((one_mass_rms - 21.299).abs() < 5e-4);
    assert!(
        (fwd.rms_torque - one_mass_rms).abs() <= 0.03 * one_mass_rms,
        "forward T_RMS {}",
        fwd.rms_torque
    );
    assert_eq!(fwd.saturated_samples, 0);
    // Feedforward carries the movement: the error stays within 1 % of the stroke.
    assert!(
        fwd.max_tracking_error < 0.01 * reference::STROKE,
        "{}",
        fwd.max_tracking_error
    );
    assert!(bwd.saturated_samples > 0 && (bwd.max_torque - 42.0).abs() < 1e-12);
}

/// SPEC §6 sign convention: T_l is the torque the motor must supply to hold the load. With
/// the spring pre-deflected by T_l/k and the motor supplying T = T_l, both masses stay at
/// rest; the one-mass plant holds still with T = T_l too.
#[test]
fn load_torque_is_held_by_the_same_motor_torque() {
    let axis = reference::axis();
    let holding = 3.0;
    let load = ConstantLoad::new(0.005)
        .unwrap()
        .with_torque(holding)
        .unwrap();
    let mut two = TwoMass::new(&axis, load, reference::STROKE).unwrap();
    let deflection = holding / axis.stiffness;
    two.set_state(PlantState {
        motor_angle: 1.0 + deflection,
        motor_speed: 0.0,
        load_angle: 1.0,
        load_speed: 0.0,
    });
    let mut one = OneMass::new(&axis, load, reference::STROKE).unwrap();
    for _ in 0..4000 {
        two.step(holding);
        one.step(holding);
    }
    let s = two.state();
    // Exact equilibrium: only rounding moves it.
    assert!(
        (s.load_angle - 1.0).abs() < 1e-12 && s.load_speed.abs() < 1e-9,
        "{s:?}"
    );
    assert!((s.motor_angle - s.load_angle - deflection).abs() < 1e-12);
    let o = one.state();
    assert!(
        o.motor_angle.abs() < 1e-12 && o.motor_speed.abs() < 1e-12,
        "{o:?}"
    );
    // And with the opposite torque the load accelerates the other way (T_l adds up).
    let mut drop = OneMass::new(&axis, load, reference::STROKE).unwrap();
    drop.step(-holding);
    assert!(drop.state().motor_speed < 0.0);
}

/// The torque feedforward carries the load torque with the plant's sign: on the vertically
/// mounted mechanism, moved 10× slower than the reference cycle so that gravity (up to
/// about 1 N·m) dominates the 0.4 N·m of inertial torque, the feedforward from the
/// gravity-aware model tracks far better than the one from the horizontal model, which
/// leaves gravity to the PI loop.
#[test]
fn feedforward_carries_gravity_with_the_right_sign() {
    let vertical = ferrocam::load::SliderCrank::new(reference::geometry(), [0.0, -9.81]).unwrap();
    let mut config = reference::simulation();
    config.cycle.t_ab *= 10.0;
    config.cycle.t_ba *= 10.0;
    let error_with = |model: ferrocam::load::SliderCrank| {
        let plant = TwoMass::new(&config.axis, vertical, reference::STROKE).unwrap();
        let mut sim = Simulation::cheb5(config, plant, model).unwrap();
        summarize(&sim.run_cycles(1).unwrap(), config.axis.sample_time)[0].max_tracking_error
    };
    let (aware, blind) = (error_with(vertical), error_with(reference::load()));
    eprintln!(
        "max forward tracking error: gravity-aware model {aware:.2e} rad, horizontal model {blind:.2e} rad"
    );
    assert!(aware < 0.2 * blind, "{aware} vs {blind}");
}

/// With the exact model on the one-mass plant, the torque feedforward aimed at the middle of
/// each held sample reproduces the one-mass objective (eq. 9–11: 21.299 N·m for cheb5
/// forward, SPEC §4) and leaves almost no work to the feedback.
#[test]
fn exact_feedforward_on_the_one_mass_plant_is_the_objective() {
    let config = reference::simulation();
    let plant = OneMass::new(&config.axis, reference::load(), reference::STROKE).unwrap();
    let mut sim = Simulation::cheb5(config, plant, reference::load()).unwrap();
    let forward = summarize(&sim.run_cycles(1).unwrap(), config.axis.sample_time)[0];
    eprintln!("{forward:?}");
    // The sampled RMS over 295 held samples against the integral: the midpoint rule's
    // error, (t_s/T)²/24 relative of the curvature, is far below 1e-4.
    assert!(
        (forward.rms_torque - 21.299).abs() < 1e-3 * 21.299,
        "{forward:?}"
    );
    // 0.1 mrad of 3 rad: RK4 and the hold, not the controller, set the error.
    assert!(forward.max_tracking_error < 1e-4, "{forward:?}");
}

/// The sampled stability check against brute force: the real controller on the real
/// two-mass plant (constant load, no torque limit), from a 1 mrad position error, run for
/// 2 s. At 0.99× the largest K_ps the check accepts the error dies away, at 1.01× it grows
/// — at the smallest and the largest load inertia of the reference stroke. (The limit,
/// 25.59 N·m·s/rad, is K_ps t_s / J_r ≈ 2: the rotor alone, above the coupling resonance.)
#[test]
fn sampled_stability_limit_matches_the_simulated_loop() {
    use ferrocam::control::Controller;
    use ferrocam::freq::FreqError;
    let axis = reference::axis();
    for jl in [0.001384, 0.008867] {
        let stable = |kps: f64| {
            let mut gains = reference::controller();
            gains.speed_gain = kps;
            match ClosedLoop::new(&axis, jl, gains).unwrap().check_stable() {
                Ok(()) => true,
                Err(FreqError::UnstableSampled { .. }) => false,
                Err(e) => panic!("{e}"),
            }
        };
        // Bisection for the limit: the reference K_ps = 1.1 is stable, 200 is not.
        let (mut lo, mut hi) = (1.1, 200.0);
        assert!(stable(lo) && !stable(hi));
        while hi - lo > 1e-6 * hi {
            let mid = 0.5 * (lo + hi);
            if stable(mid) {
                lo = mid;
            } else {
                hi = mid;
            }
        }
        let final_error = |kps: f64| {
            let mut gains = reference::controller();
            gains.speed_gain = kps;
            let mut wide = axis;
            // As good as unlimited: the largest peak torque an axis may have.
            wide.peak_torque = 1e7;
            let load = ConstantLoad::new(jl).unwrap();
            let mut plant = TwoMass::new(&wide, load, 1.0).unwrap();
            let mut controller = Controller::new(
                gains,
                axis.rotor_inertia,
                wide.peak_torque,
                axis.sample_time,
            )
            .unwrap();
            let target = Kinematics::rest(1e-3);
            for _ in 0..8000 {
                let s = plant.state();
                let command = controller.update(
                    &target,
                    s.motor_angle,
                    s.motor_speed,
                    None::<(&ConstantLoad, &Kinematics)>,
                    0.0,
                );
                plant.step(command.torque);
            }
            (plant.state().motor_angle - 1e-3).abs()
        };
        let (below, above) = (final_error(0.99 * lo), final_error(1.01 * lo));
        println!(
            "J_l = {jl}: K_ps limit {lo:.4} N·m·s/rad; error after 2 s {below:e} / {above:e} rad"
        );
        assert!(below < 1e-9, "0.99× the limit: {below}");
        assert!(above > 1.0, "1.01× the limit: {above}");
    }
}
