//! Kinematics against independent references: the closure of each arm, round trips,
//! central differences of the forward kinematics, the printed eq. (2.3).

use super::*;
use crate::numerics::vec3::{Vec3, add, dot, scale, sub};

/// splitmix64: a reproducible uniform source for dense sampling.
pub(crate) struct Rng(pub u64);

impl Rng {
    pub(crate) fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        lo + (hi - lo) * (z >> 11) as f64 / (1u64 << 53) as f64
    }

    /// A point of the reference robot's nominal workspace: the cylinder of radius 0.4 m
    /// for y in [-1.0, -0.6] m (conditioning ≥ 0.14 there).
    pub(crate) fn workspace_point(&mut self) -> Vec3 {
        loop {
            let (x, z) = (self.uniform(-0.4, 0.4), self.uniform(-0.4, 0.4));
            if x * x + z * z <= 0.16 {
                return [x, self.uniform(-1.0, -0.6), z];
            }
        }
    }
}

fn distance(a: Vec3, b: Vec3) -> f64 {
    let d = sub(a, b);
    dot(d, d).sqrt()
}

/// The elbow E_i for joint angle θ_i, written from the frame's definition.
fn elbow(robot: &DeltaRobot, i: usize, theta: f64) -> Vec3 {
    let p = robot.parameters();
    let u = ARM_DIRECTIONS[i];
    let q = theta + p.beta;
    add(
        scale(p.r0, u),
        add(scale(p.r1 * q.cos(), u), [0.0, -p.r1 * q.sin(), 0.0]),
    )
}

/// |E_i − P_i| − r2 for each arm.
fn closure(robot: &DeltaRobot, position: Vec3, theta: Vec3) -> Vec3 {
    let p = robot.parameters();
    core::array::from_fn(|i| {
        let attachment = add(position, scale(p.r3, ARM_DIRECTIONS[i]));
        distance(elbow(robot, i, theta[i]), attachment) - p.r2
    })
}

/// A robot with β ≠ 0 and other lengths, to test the general geometry.
fn bent() -> DeltaRobot {
    DeltaRobot::new(DeltaParameters {
        r0: 0.15,
        r1: 0.30,
        r2: 0.70,
        r3: 0.07,
        beta: 0.2,
        ..DeltaParameters::reference()
    })
    .unwrap()
}

#[test]
fn round_trips_hold_to_1e_12_over_the_workspace() {
    let mut rng = Rng(1);
    for robot in [DeltaRobot::reference(), bent()] {
        let mut worst = (0.0f64, 0.0f64);
        for _ in 0..20_000 {
            let p = rng.workspace_point();
            let Ok(theta) = robot.inverse_kinematics(p) else {
                continue;
            };
            // Scale ≈ 1 m and 1 rad: absolute errors.
            assert!(closure(&robot, p, theta).iter().all(|e| e.abs() < 1e-14));
            let back = robot.forward_kinematics(theta).unwrap();
            worst.0 = worst.0.max(distance(back, p));
            let again = robot.inverse_kinematics(back).unwrap();
            worst.1 = worst.1.max(distance(again, theta));
        }
        assert!(worst.0 < 1e-12 && worst.1 < 1e-12, "{worst:?}");
        println!(
            "FK∘IK within {:.1e} m, IK∘FK within {:.1e} rad",
            worst.0, worst.1
        );
    }
}

#[test]
fn forward_then_inverse_is_the_identity_in_the_elbows_out_mode() {
    let robot = DeltaRobot::reference();
    let DeltaParameters { r1, r2, r3, .. } = *robot.parameters();
    let mut rng = Rng(2);
    let mut checked = 0;
    for _ in 0..20_000 {
        let theta: Vec3 = core::array::from_fn(|_| rng.uniform(-0.6, 1.4));
        let Ok(p) = robot.forward_kinematics(theta) else {
            continue;
        };
        assert!(closure(&robot, p, theta).iter().all(|e| e.abs() < 1e-14));
        // The elbows-out test at θ itself: the lower arm leans toward the elbow's motion.
        let elbows_out = (0..3).all(|i| {
            let h = 1e-6;
            let tangent = scale(
                0.5 / h,
                sub(
                    elbow(&robot, i, theta[i] + h),
                    elbow(&robot, i, theta[i] - h),
                ),
            );
            let link = sub(
                add(p, scale(r3, ARM_DIRECTIONS[i])),
                elbow(&robot, i, theta[i]),
            );
            dot(link, tangent) / (r1 * r2) > 1e-3
        });
        if !elbows_out {
            continue;
        }
        let c = robot.conditioning(p).unwrap();
        if c.parallel > 1e-3 {
            let inverse = robot.inverse_kinematics(p).unwrap();
            assert!(
                distance(inverse, theta) < 1e-12,
                "θ {theta:?} -> {p:?} -> {inverse:?}"
            );
            checked += 1;
        }
    }
    assert!(checked > 5000, "{checked}");
}

/// Bäckström (2014) eq. (2.1)–(2.4) for arm 1 as printed (numerator of (2.3)
/// l2² − l1² − r1²) and with the cosine theorem's sign.
fn printed_ik_arm1(robot: &DeltaRobot, p: Vec3, printed: bool) -> f64 {
    let DeltaParameters {
        r0,
        r1,
        r2,
        r3,
        beta,
        ..
    } = *robot.parameters();
    let l1 = ((r0 - p[0] - r3).powi(2) + p[1] * p[1]).sqrt();
    let l2 = (r2 * r2 - p[2] * p[2]).sqrt();
    let phi1 = ((p[0] + r3 - r0) / l1).acos();
    let numerator = if printed {
        l2 * l2 - l1 * l1 - r1 * r1
    } else {
        r1 * r1 + l1 * l1 - l2 * l2
    };
    let phi2 = (numerator / (2.0 * r1 * l1)).acos();
    phi1 - phi2 - beta
}

#[test]
fn printed_eq_2_3_breaks_the_closure_and_the_corrected_one_is_the_inverse_kinematics() {
    let robot = DeltaRobot::reference();
    let mut rng = Rng(3);
    let (mut off, mut largest) = (0, 0.0f64);
    for _ in 0..10_000 {
        let p = rng.workspace_point();
        let theta = robot.inverse_kinematics(p).unwrap();
        let corrected = printed_ik_arm1(&robot, p, false);
        assert!((corrected - theta[0]).abs() < 1e-12);
        let printed = printed_ik_arm1(&robot, p, true);
        let broken = closure(&robot, p, [printed, theta[1], theta[2]])[0];
        // The printed angle is φ1 + φ2 − π (arccos(−x) = π − arccos x): right only where
        // the angle φ2 at the axis happens to be 90°.
        largest = largest.max(broken.abs());
        if broken.abs() > 0.01 {
            off += 1;
        }
    }
    // More than 1 cm off at most points of the workspace.
    assert!(off > 8000 && largest > 0.2, "{off} {largest}");
    println!("printed eq. (2.3): closure error > 1 cm at {off} of 10000 points, up to {largest} m");
}

/// ∂FK/∂θ_j by the eighth-order central difference, step 1e-3 rad: truncation
/// ~h⁸ f⁽⁹⁾ ≈ 1e-13 m/rad near the edge of the workspace, rounding ~1e-16 m / 1e-3 rad
/// = 1e-13 m/rad.
fn fk_column(robot: &DeltaRobot, theta: Vec3, j: usize) -> Vec3 {
    const W: [f64; 4] = [4.0 / 5.0, -1.0 / 5.0, 4.0 / 105.0, -1.0 / 280.0];
    let h = 1e-3;
    let at = |k: f64| {
        let mut t = theta;
        t[j] += k * h;
        robot.forward_kinematics(t).unwrap()
    };
    let mut sum = [0.0; 3];
    for (k, w) in W.iter().enumerate() {
        let d = (k + 1) as f64;
        sum = add(sum, scale(*w, sub(at(d), at(-d))));
    }
    scale(1.0 / h, sum)
}

#[test]
fn the_jacobian_is_the_derivative_of_the_forward_kinematics() {
    let mut rng = Rng(4);
    let mut worst = 0.0f64;
    for robot in [DeltaRobot::reference(), bent()] {
        for _ in 0..500 {
            let p = rng.workspace_point();
            let Ok(theta) = robot.inverse_kinematics(p) else {
                continue;
            };
            let jacobian = robot.jacobian(p).unwrap();
            for j in 0..3 {
                let numeric = fk_column(&robot, theta, j);
                for (row, n) in jacobian.plate_from_joint.iter().zip(numeric) {
                    // Entries are ~0.1–1 m/rad.
                    assert!((row[j] - n).abs() < 1e-10, "{p:?} column {j}");
                    worst = worst.max((row[j] - n).abs());
                }
            }
            // Both directions are inverse to each other.
            let speeds = [0.3, -1.1, 0.7];
            let round = jacobian.joint_speeds(jacobian.plate_velocity(speeds));
            assert!(distance(round, speeds) < 1e-12);
        }
    }
    println!("Jacobian within {worst:.1e} m/rad of the differences");
}

#[test]
fn conditioning_vanishes_at_the_edge_of_reach_and_the_workspace_check_names_it() {
    let robot = DeltaRobot::reference();
    // Outward along x at y = -0.9 until arm 1 is stretched: bisect the reach boundary.
    let (mut inside, mut outside) = (0.0, 1.0);
    for _ in 0..200 {
        let mid = 0.5 * (inside + outside);
        if robot.inverse_kinematics([mid, -0.9, 0.0]).is_ok() {
            inside = mid;
        } else {
            outside = mid;
        }
    }
    let edge = robot.conditioning([inside, -0.9, 0.0]).unwrap();
    let (singularity, worst) = edge.worst();
    assert!(worst < 1e-6, "{edge:?}");
    assert_ne!(singularity, Singularity::Parallel);
    let err = robot
        .check_workspace([inside, -0.9, 0.0], 0.01)
        .unwrap_err();
    assert!(matches!(
        err,
        DeltaError::Singular {
            singularity: Singularity::Serial { .. },
            ..
        }
    ));
    assert!(
        err.to_string().contains("serial singularity of arm"),
        "{err}"
    );
    let err = robot.jacobian([inside, -0.9, 0.0]).unwrap_err();
    assert!(matches!(err, DeltaError::Singular { .. }), "{err}");
    let err = robot.inverse_kinematics([outside, -0.9, 0.0]).unwrap_err();
    assert!(
        matches!(
            err,
            DeltaError::Unreachable {
                reach: Reach::TooFar { .. },
                ..
            }
        ),
        "{err}"
    );
    // The parallel measure is the determinant of the unit lower-arm directions.
    let p = [0.1, -0.8, 0.05];
    let theta = robot.inverse_kinematics(p).unwrap();
    let w: [Vec3; 3] = core::array::from_fn(|i| {
        let attachment = add(p, scale(0.05, ARM_DIRECTIONS[i]));
        scale(1.0 / 0.8, sub(attachment, elbow(&robot, i, theta[i])))
    });
    let det = dot(w[0], crate::numerics::vec3::cross(w[1], w[2]));
    let c = robot.check_workspace(p, 0.1).unwrap();
    assert!((c.parallel - det.abs()).abs() < 1e-15 && det > 0.0);
}

#[test]
fn bad_points_and_angles_get_errors_naming_the_arm_and_value() {
    let robot = DeltaRobot::reference();
    let err = robot.inverse_kinematics([0.0, -0.8, 0.9]).unwrap_err();
    assert!(err.to_string().starts_with("arm 1 cannot reach the plate position (x, y, z) = (0, -0.8, 0.9) m: its lower-arm attachment is 0.9 m out of the arm's plane"), "{err}");
    let err = robot.inverse_kinematics([0.0, -0.05, 0.0]).unwrap_err();
    assert!(
        matches!(
            err,
            DeltaError::Unreachable {
                arm: 1,
                reach: Reach::TooNear { .. },
                ..
            }
        ),
        "{err}"
    );
    let err = robot.inverse_kinematics([0.0, f64::NAN, 0.0]).unwrap_err();
    assert_eq!(err.to_string(), "y must be finite, got NaN");
    let err = robot
        .forward_kinematics([0.0, 0.0, f64::INFINITY])
        .unwrap_err();
    assert_eq!(err.to_string(), "theta3 must be finite, got inf");
    // Long upper arms stretched out: the shifted elbows are 1.13 m from the centre, the
    // lower arms 0.3 m long.
    let long = DeltaRobot::new(DeltaParameters {
        r1: 1.0,
        r2: 0.3,
        lower_inertia: 0.0,
        ..DeltaParameters::reference()
    })
    .unwrap();
    let err = long.forward_kinematics([0.0; 3]).unwrap_err();
    assert!(matches!(err, DeltaError::NoAssembly { .. }), "{err}");
    // Random points and angles, wild or NaN: an error or a consistent answer, never a panic.
    let mut rng = Rng(5);
    for k in 0..20_000 {
        let mut p: Vec3 = core::array::from_fn(|_| rng.uniform(-3.0, 3.0));
        if k % 7 == 0 {
            p[k % 3] = f64::NAN;
        }
        if let Ok(theta) = robot.inverse_kinematics(p) {
            assert!(closure(&robot, p, theta).iter().all(|e| e.abs() < 1e-12));
        }
        let theta: Vec3 = core::array::from_fn(|_| rng.uniform(-7.0, 7.0));
        if let Ok(q) = robot.forward_kinematics(theta) {
            assert!(closure(&robot, q, theta).iter().all(|e| e.abs() < 1e-12));
        }
    }
}
