//! The delta robot's rigid-body dynamics against independent references:
//!
//! - the power balance Σ τ_i θ̇_i = dE/dt along random smooth plate trajectories, with the
//!   energy E of every body computed here from the body velocities, and dE/dt by an
//!   eighth-order central difference;
//! - the static torques against the virtual work of the weights: ∂V/∂θ_i by finite
//!   differences of the potential energy V(θ) through the forward kinematics;
//! - a Newton–Euler formulation written here after Bäckström (2014), eq. (2.5)–(2.17),
//!   with its corrections, and the printed eq. (2.5) failing the power balance;
//! - the path coefficients against the full inverse dynamics at random (s, ṡ, s̈);
//! - random bad input: an error, never a panic or a non-finite torque.
//!
//! A. Bäckström, "Time-Optimal Control by Iterating Forward and Backward in Time", MSc
//! thesis, Department of Automatic Control, Lund University, 2014
//! (ISRN LUTFD2/TFRT--5944--SE).

// Arm i indexes several per-arm arrays at once.
#![allow(clippy::needless_range_loop)]

use ferrocam::numerics::vec3::{Vec3, add, cross, dot, scale, sub};
use ferrocam::robot::delta::{
    ARM_DIRECTIONS, DeltaError, DeltaParameters, DeltaRobot, GRAVITY, JointDynamics, PathPoint,
    PlateMotion,
};
use proptest::prelude::*;

/// A smooth plate trajectory p(t) = centre + Σ_k amplitude_k sin(ω_k t + φ_k) per axis.
#[derive(Debug, Clone)]
struct Trajectory {
    centre: Vec3,
    /// (amplitude [m], angular frequency [rad/s], phase [rad]) per axis and harmonic.
    harmonics: [[(f64, f64, f64); 3]; 3],
}

impl Trajectory {
    /// Position, velocity and acceleration at `t`.
    fn at(&self, t: f64) -> PlateMotion {
        let mut m = PlateMotion {
            position: self.centre,
            velocity: [0.0; 3],
            acceleration: [0.0; 3],
        };
        for axis in 0..3 {
            for &(a, w, phi) in &self.harmonics[axis] {
                let (s, c) = (w * t + phi).sin_cos();
                m.position[axis] += a * s;
                m.velocity[axis] += a * w * c;
                m.acceleration[axis] -= a * w * w * s;
            }
        }
        m
    }
}

/// Trajectories inside the reference robot's workspace: centre within 0.2 m of the axis
/// at y in [-0.85, -0.75], three harmonics of at most 0.05 m each, periods 0.2 to 2 s —
/// peak speeds up to about 4.5 m/s and accelerations up to 140 m/s².
fn trajectory() -> impl Strategy<Value = Trajectory> {
    let harmonic = (0.0..0.05f64, 3.0..30.0f64, 0.0..6.3f64);
    let axis = [harmonic.clone(), harmonic.clone(), harmonic];
    (
        (-0.14..0.14f64, -0.85..-0.75f64, -0.14..0.14f64),
        [axis.clone(), axis.clone(), axis],
    )
        .prop_map(|((x, y, z), harmonics)| Trajectory {
            centre: [x, y, z],
            harmonics,
        })
}

fn robot_variants() -> [DeltaRobot; 2] {
    [
        DeltaRobot::reference(),
        // Other lengths, β ≠ 0, a counterweighted upper arm, a heavy payload.
        DeltaRobot::new(DeltaParameters {
            r0: 0.15,
            r1: 0.30,
            r2: 0.70,
            r3: 0.07,
            beta: 0.2,
            upper_com: -0.03,
            payload_mass: 2.0,
            upper_inertia: 0.05,
            ..DeltaParameters::reference()
        })
        .unwrap(),
    ]
}

/// Elbow position, velocity and acceleration of arm i, from the frame's definition
/// E_i = r0 u_i + r1 (cos q u_i − sin q e_y), q = θ + β.
fn elbow(p: &DeltaParameters, i: usize, theta: f64, omega: f64, alpha: f64) -> [Vec3; 3] {
    let u = ARM_DIRECTIONS[i];
    let (s, c) = (theta + p.beta).sin_cos();
    let radial = |k: f64| scale(k, u);
    let up = |k: f64| [0.0, k, 0.0];
    let position = add(radial(p.r0 + p.r1 * c), up(-p.r1 * s));
    let d1 = add(radial(-p.r1 * s), up(-p.r1 * c));
    let d2 = add(radial(-p.r1 * c), up(p.r1 * s));
    [
        position,
        scale(omega, d1),
        add(scale(alpha, d1), scale(omega * omega, d2)),
    ]
}

/// Kinetic and potential energy of all bodies [J] for the plate at `m` with joint angles
/// and speeds `j` (from the kinematics, tested in the library): upper arms rotating about
/// their axes, lower arms as rods translating with their centre and rotating with
/// ω = v × v̇ / r2², plate and payload translating.
fn energy(p: &DeltaParameters, m: &PlateMotion, j: &JointDynamics) -> f64 {
    let plate = p.plate_mass + p.payload_mass;
    let mut e = 0.5 * plate * dot(m.velocity, m.velocity) + plate * GRAVITY * m.position[1];
    for i in 0..3 {
        let [elbow, elbow_velocity, _] = elbow(p, i, j.theta[i], j.omega[i], 0.0);
        let end = add(m.position, scale(p.r3, ARM_DIRECTIONS[i]));
        let centre = scale(0.5, add(elbow_velocity, m.velocity));
        let link = sub(end, elbow);
        let spin = scale(
            1.0 / (p.r2 * p.r2),
            cross(link, sub(m.velocity, elbow_velocity)),
        );
        let com_height = -p.upper_com * (j.theta[i] + p.beta).sin();
        e += 0.5 * p.upper_inertia * j.omega[i] * j.omega[i]
            + p.upper_mass * GRAVITY * com_height
            + 0.5 * p.lower_mass * dot(centre, centre)
            + 0.5 * p.lower_inertia * dot(spin, spin)
            + p.lower_mass * GRAVITY * 0.5 * (elbow[1] + end[1]);
    }
    e
}

/// d/dt of `f` at `t` by the eighth-order central difference with step `h`.
fn derivative(f: impl Fn(f64) -> f64, t: f64, h: f64) -> f64 {
    const W: [f64; 4] = [4.0 / 5.0, -1.0 / 5.0, 4.0 / 105.0, -1.0 / 280.0];
    W.iter()
        .enumerate()
        .map(|(k, w)| {
            let d = (k + 1) as f64 * h;
            w * (f(t + d) - f(t - d))
        })
        .sum::<f64>()
        / h
}

/// Step of the central differences of the energy and the joint angles and speeds [s] (see
/// the power-balance property).
const DIFFERENCE_STEP: f64 = 5e-4;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    /// Σ τ_i θ̇_i = dE/dt to 1e-9 of the trajectory's peak power. The energy's difference
    /// with h = 0.5 ms: the kinetic energy holds products of the harmonics (up to 30 rad/s
    /// each, so combination frequencies to ~90 rad/s), truncation ~(ω h)⁸ ≤ (0.045)⁸ ≈
    /// 2e-11 relative (at h = 1 ms a generated case was off by 4e-9); rounding ~1e-16 · E / h
    /// with E ≈ 10 J (mostly potential) ≈ 2e-12 W against peak powers of 1–100 W, a bound of
    /// its own for trajectories of small amplitude whose peak power is far less. The joint
    /// speeds and accelerations are checked the same way as derivatives of θ and θ̇.
    #[test]
    fn power_balance_holds_along_random_trajectories(traj in trajectory()) {
        for robot in robot_variants() {
            // The smaller variant cannot reach every generated path: only paths inside its
            // workspace (checked every 0.1 ms over the sampled span) are tested.
            prop_assume!((-100..19_600).all(|k| robot
                .inverse_dynamics(&traj.at(1e-4 * f64::from(k)))
                .is_ok()));
            let p = robot.parameters();
            let dynamics = |t: f64| robot.inverse_dynamics(&traj.at(t)).unwrap();
            let e = |t: f64| energy(p, &traj.at(t), &dynamics(t));
            let samples: Vec<f64> = (0..40).map(|k| 0.05 * f64::from(k)).collect();
            let power: Vec<f64> = samples
                .iter()
                .map(|&t| {
                    let j = dynamics(t);
                    (0..3).map(|i| j.torque[i] * j.omega[i]).sum()
                })
                .collect();
            let peak = power.iter().fold(0.0f64, |m, p| m.max(p.abs())).max(1e-3);
            for (&t, &pw) in samples.iter().zip(&power) {
                let rate = derivative(e, t, DIFFERENCE_STEP);
                // Rounding of the energy itself: E carries ~64 ε of relative error (a
                // sum of many body terms), and the difference divides it by h, which
                // dominates for trajectories of small amplitude and a peak power far
                // below 1 W.
                let rounding = 64.0 * f64::EPSILON * e(t).abs() / DIFFERENCE_STEP;
                prop_assert!(
                    (pw - rate).abs() <= 1e-9 * peak + rounding,
                    "t {t}: {pw} vs {rate} (peak {peak}, rounding {rounding})"
                );
                let j = dynamics(t);
                for i in 0..3 {
                    let speed = derivative(|t| dynamics(t).theta[i], t, DIFFERENCE_STEP);
                    let acceleration = derivative(|t| dynamics(t).omega[i], t, DIFFERENCE_STEP);
                    prop_assert!((speed - j.omega[i]).abs() <= 1e-9 * (1.0 + j.omega[i].abs()));
                    prop_assert!((acceleration - j.alpha[i]).abs() <= 1e-8 * (1.0 + j.alpha[i].abs()));
                }
            }
        }
    }
}

/// Potential energy of all bodies [J] at joint angles `theta`, the plate where the
/// forward kinematics puts it.
fn potential(robot: &DeltaRobot, theta: Vec3) -> f64 {
    let p = robot.parameters();
    let plate = robot.forward_kinematics(theta).unwrap();
    let mut v = (p.plate_mass + p.payload_mass) * GRAVITY * plate[1];
    for i in 0..3 {
        let [elbow, ..] = elbow(p, i, theta[i], 0.0, 0.0);
        let end = add(plate, scale(p.r3, ARM_DIRECTIONS[i]));
        v += p.upper_mass * GRAVITY * (-p.upper_com * (theta[i] + p.beta).sin())
            + p.lower_mass * GRAVITY * 0.5 * (elbow[1] + end[1]);
    }
    v
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]

    /// At rest the torques are ∂V/∂θ_i (virtual work of the weights), to 1e-9 N·m against
    /// torques of 1–10 N·m: eighth-order central differences with h = 1e-3 rad,
    /// truncation ~h⁸ V⁽⁹⁾ ≈ 1e-13 N·m, rounding ~1e-16 · 10 J / 1e-3 rad ≈ 1e-12 N·m.
    #[test]
    fn static_torques_are_the_virtual_work_of_the_weights(
        x in -0.3..0.3f64, y in -1.0..-0.6f64, z in -0.3..0.3f64,
    ) {
        for robot in robot_variants() {
            let position = [x, y, z];
            let Ok(rest) = robot.inverse_dynamics(&PlateMotion {
                position,
                velocity: [0.0; 3],
                acceleration: [0.0; 3],
            }) else {
                continue;
            };
            for i in 0..3 {
                let v = |x: f64| {
                    let mut t = rest.theta;
                    t[i] = x;
                    potential(&robot, t)
                };
                let dv = derivative(v, rest.theta[i], 1e-3);
                prop_assert!((dv - rest.torque[i]).abs() < 1e-9, "{position:?} arm {i}: {dv} vs {}", rest.torque[i]);
                prop_assert!((rest.motor_torque[i] * robot.parameters().gear - rest.torque[i]).abs() < 1e-12);
            }
        }
    }
}

/// Solves Σ_i x_i c_i = b for the columns c_i by Cramer's rule.
fn solve_columns(c: [Vec3; 3], b: Vec3) -> Vec3 {
    let det = dot(c[0], cross(c[1], c[2]));
    [
        dot(b, cross(c[1], c[2])) / det,
        dot(c[0], cross(b, c[2])) / det,
        dot(c[0], cross(c[1], b)) / det,
    ]
}

/// The torques on the upper arms by Newton–Euler after Bäckström (2014), eq. (2.5)–(2.17),
/// in world vectors: each lower arm a rod with the end accelerations a_top (elbow) and
/// a_bottom (plate) (2.5), its forces (2.6)–(2.7) with the unknown forces along the rods
/// from the plate's equation (2.11)–(2.15), and each upper arm's moment balance
/// (2.16)–(2.17) about its axis, τ counted positive with θ. `printed_eq_2_5`: the rods'
/// angular acceleration as printed, θ̈ = (2/r2) e × a_top, instead of
/// (1/r2) e × (a_top − a_bottom).
fn newton_euler(robot: &DeltaRobot, m: &PlateMotion, printed_eq_2_5: bool) -> Vec3 {
    let p = robot.parameters();
    let j = robot.inverse_dynamics(m).unwrap();
    let g = [0.0, -GRAVITY, 0.0];
    let mut across = [[0.0; 3]; 3];
    let mut along = [[0.0; 3]; 3];
    let mut sum_across = [0.0; 3];
    let mut rods = [([0.0; 3], [0.0; 3], [0.0; 3]); 3];
    for i in 0..3 {
        let [elbow, _, a_top] = elbow(p, i, j.theta[i], j.omega[i], j.alpha[i]);
        let a_bottom = m.acceleration;
        let end = add(m.position, scale(p.r3, ARM_DIRECTIONS[i]));
        // e_y of the rod's frame: from the plate up to the elbow.
        let e = scale(1.0 / p.r2, sub(elbow, end));
        let a_m = scale(0.5, add(a_top, a_bottom));
        let angular = if printed_eq_2_5 {
            scale(2.0 / p.r2, cross(e, a_top))
        } else {
            scale(1.0 / p.r2, cross(e, sub(a_top, a_bottom)))
        };
        // (2.6)-(2.7): F_bottom across the rod; the along-rod part is the unknown F_iy.
        let net = scale(p.lower_mass, sub(a_m, g));
        let net_across = sub(net, scale(dot(net, e), e));
        let moment = scale(2.0 / p.r2 * p.lower_inertia, cross(angular, e));
        across[i] = scale(0.5, sub(net_across, moment));
        along[i] = e;
        sum_across = add(sum_across, across[i]);
        rods[i] = (elbow, net, e);
    }
    // (2.11)-(2.15): m a = m g − Σ F_bottom on the plate.
    let plate = p.plate_mass + p.payload_mass;
    let rhs = sub(scale(plate, sub(g, m.acceleration)), sum_across);
    let f_along = solve_columns(along, rhs);
    core::array::from_fn(|i| {
        let (elbow_point, net, e) = rods[i];
        let f_bottom = add(across[i], scale(f_along[i], e));
        let f_top = sub(net, f_bottom);
        let u = ARM_DIRECTIONS[i];
        let axis_point = scale(p.r0, u);
        // Positive θ turns about e_y × u_i.
        let k = cross([0.0, 1.0, 0.0], u);
        let crank = sub(elbow_point, axis_point);
        let com = scale(p.upper_com / p.r1, crank);
        // (2.16)-(2.17): I θ̈ = τ + moment of −F_top at the elbow + moment of the weight.
        p.upper_inertia * j.alpha[i] + dot(cross(crank, f_top), k)
            - dot(cross(com, scale(p.upper_mass, g)), k)
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    /// The corrected Newton–Euler formulation agrees with the library to 1e-10 of the
    /// torque scale; with eq. (2.5) as printed the torques are off and the power balance
    /// fails.
    #[test]
    fn newton_euler_agrees_and_the_printed_eq_2_5_does_not(traj in trajectory(), t in 0.0..2.0f64) {
        let robot = DeltaRobot::reference();
        let m = traj.at(t);
        let j = robot.inverse_dynamics(&m).unwrap();
        let scale = j.torque.iter().fold(1.0f64, |s, x| s.max(x.abs()));
        let corrected = newton_euler(&robot, &m, false);
        for i in 0..3 {
            prop_assert!((corrected[i] - j.torque[i]).abs() < 1e-10 * scale, "{corrected:?} vs {:?}", j.torque);
        }
    }
}

#[test]
fn the_printed_eq_2_5_breaks_the_power_balance() {
    let robot = DeltaRobot::reference();
    // A brisk circle at y = -0.8: 0.15 m radius, 2.5 Hz.
    let w = 2.0 * std::f64::consts::PI * 2.5;
    let traj = Trajectory {
        centre: [0.0, -0.8, 0.0],
        harmonics: [
            [
                (0.15, w, 0.5 * std::f64::consts::PI),
                (0.0, 1.0, 0.0),
                (0.0, 1.0, 0.0),
            ],
            [(0.0, 1.0, 0.0); 3],
            [(0.15, w, 0.0), (0.0, 1.0, 0.0), (0.0, 1.0, 0.0)],
        ],
    };
    let p = robot.parameters();
    let e = |t: f64| {
        let m = traj.at(t);
        energy(p, &m, &robot.inverse_dynamics(&m).unwrap())
    };
    let (mut worst, mut peak) = (0.0f64, 0.0f64);
    for k in 0..40 {
        let t = 0.01 * f64::from(k);
        let m = traj.at(t);
        let j = robot.inverse_dynamics(&m).unwrap();
        let printed = newton_euler(&robot, &m, true);
        let power: f64 = (0..3).map(|i| printed[i] * j.omega[i]).sum();
        let exact: f64 = (0..3).map(|i| j.torque[i] * j.omega[i]).sum();
        let rate = derivative(e, t, 1e-3);
        assert!((exact - rate).abs() < 1e-9 * exact.abs().max(1.0));
        worst = worst.max((power - rate).abs());
        peak = peak.max(rate.abs());
    }
    // Off by more than 2 % of the peak power.
    println!("printed eq. (2.5): power balance off by {worst} W of {peak} W peak");
    assert!(worst > 0.02 * peak, "{worst} of {peak}");
}

/// A random curve p(s) = p0 + s d1 + s² d2 + a sin(k s) with its derivatives.
fn curve_point(p0: Vec3, d1: Vec3, d2: Vec3, wave: (Vec3, f64), s: f64) -> PathPoint {
    let (a, k) = wave;
    PathPoint {
        position: add(
            add(p0, scale(s, d1)),
            add(scale(s * s, d2), scale((k * s).sin(), a)),
        ),
        dp_ds: add(add(d1, scale(2.0 * s, d2)), scale(k * (k * s).cos(), a)),
        d2p_ds2: add(scale(2.0, d2), scale(-k * k * (k * s).sin(), a)),
    }
}

fn vec3(range: f64) -> impl Strategy<Value = Vec3> {
    [-range..range, -range..range, -range..range]
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(256))]

    /// a s̈ + b ṡ² + c and d ṡ equal the inverse dynamics' motor torques and joint speeds
    /// at p = p(s), ṗ = p' ṡ, p̈ = p' s̈ + p'' ṡ² to 1e-12 of the torque scale (the same
    /// arithmetic up to rounding).
    #[test]
    fn path_coefficients_match_the_inverse_dynamics(
        p0 in vec3(0.15), d1 in vec3(0.2), d2 in vec3(0.1), a in vec3(0.03), k in 0.0..10.0f64,
        s in 0.0..1.0f64, s_dot in -5.0..5.0f64, s_ddot in -100.0..100.0f64,
    ) {
        let p0 = add(p0, [0.0, -0.8, 0.0]);
        for robot in robot_variants() {
            let point = curve_point(p0, d1, d2, (a, k), s);
            if robot.check_workspace(point.position, 0.01).is_err() {
                continue;
            }
            let coefficients = robot.path_coefficients(&point).unwrap();
            let full = robot.inverse_dynamics(&PlateMotion {
                position: point.position,
                velocity: scale(s_dot, point.dp_ds),
                acceleration: add(scale(s_ddot, point.dp_ds), scale(s_dot * s_dot, point.d2p_ds2)),
            }).unwrap();
            let torque = coefficients.motor_torque(s_dot, s_ddot);
            let speed = coefficients.joint_speed(s_dot);
            let gear = robot.parameters().gear;
            let motor_speed = coefficients.motor_speed(s_dot);
            let scale = full.motor_torque.iter().fold(1e-3f64, |m, x| m.max(x.abs()));
            for i in 0..3 {
                prop_assert!((torque[i] - full.motor_torque[i]).abs() <= 1e-12 * scale);
                prop_assert!((speed[i] - full.omega[i]).abs() <= 1e-12 * (1.0 + full.omega[i].abs()));
                prop_assert!((motor_speed[i] - gear * full.omega[i]).abs() <= 1e-10 * (1.0 + full.omega[i].abs()));
                prop_assert_eq!(coefficients.theta[i], full.theta[i]);
            }
        }
    }

    /// Random plate motions, wild or not finite: an error, or finite torques.
    #[test]
    fn random_bad_motions_get_errors_not_panics(
        position in vec3(3.0), velocity in vec3(1e3), acceleration in vec3(1e6),
        spoil in 0usize..12, bad in prop::sample::select(vec![f64::NAN, f64::INFINITY, -f64::INFINITY, 1e300]),
    ) {
        let robot = DeltaRobot::reference();
        let mut m = PlateMotion { position, velocity, acceleration };
        if spoil < 9 {
            let target = match spoil / 3 { 0 => &mut m.position, 1 => &mut m.velocity, _ => &mut m.acceleration };
            target[spoil % 3] = bad;
        }
        match robot.inverse_dynamics(&m) {
            Ok(j) => prop_assert!(j.torque.iter().chain(&j.omega).chain(&j.alpha).all(|x| x.is_finite())),
            Err(DeltaError::Invalid(e)) => prop_assert!(!e.value.is_finite() && spoil < 9),
            Err(e) => prop_assert!(!e.to_string().is_empty()),
        }
    }
}

#[test]
fn the_payload_adds_its_weight_and_errors_name_the_value() {
    let reference = DeltaRobot::reference();
    let heavier = DeltaRobot::new(DeltaParameters {
        payload_mass: 1.5,
        ..DeltaParameters::reference()
    })
    .unwrap();
    // On the axis of symmetry each arm carries a third of the extra kilogram's weight.
    let at_rest = |r: &DeltaRobot| {
        r.path_coefficients(&PathPoint {
            position: [0.0, -0.8, 0.0],
            dp_ds: [0.0, 1.0, 0.0],
            d2p_ds2: [0.0; 3],
        })
        .unwrap()
    };
    let (light, heavy) = (at_rest(&reference), at_rest(&heavier));
    for i in 0..3 {
        // Virtual work: Σ τ_i d_i δy = m g δy with d_i = dθ_i/dy, and by symmetry the
        // three τ_i are equal.
        let expected = GRAVITY / 3.0 / light.d[i] / 33.0;
        assert!(
            (heavy.c[i] - light.c[i] - expected).abs() < 1e-12,
            "{} vs {expected}",
            heavy.c[i] - light.c[i]
        );
    }
    let err = reference
        .inverse_dynamics(&PlateMotion {
            position: [0.0, -0.8, 0.0],
            velocity: [0.0, f64::NAN, 0.0],
            acceleration: [0.0; 3],
        })
        .unwrap_err();
    assert_eq!(err.to_string(), "vy must be finite, got NaN");
    let err = reference
        .path_coefficients(&PathPoint {
            position: [0.0, -0.8, 0.0],
            dp_ds: [0.0; 3],
            d2p_ds2: [f64::INFINITY, 0.0, 0.0],
        })
        .unwrap_err();
    assert_eq!(err.to_string(), "d2x_ds2 must be finite, got inf");
}
