//! Inverse and forward kinematics, the Jacobian and the workspace check.

use super::error::{DeltaError, Reach, Singularity};
use super::params::DeltaParameters;
use crate::error::{InvalidValue, check_finite};
use crate::math::{atan2, sin_cos, sqrt};
use crate::numerics::vec3::{Vec3, add, cross, dot, scale, sub};

/// √3/2 = sin 120°.
const SIN_120: f64 = 0.866_025_403_784_438_6;

/// The unit vectors u_i = (cos α_i, 0, sin α_i), α_i = 0°, 120°, 240°, from the origin
/// toward axis i.
pub const ARM_DIRECTIONS: [Vec3; 3] =
    [[1.0, 0.0, 0.0], [-0.5, 0.0, SIN_120], [-0.5, 0.0, -SIN_120]];

/// The smallest conditioning ([`Conditioning`]) at which the Jacobian and the dynamics are
/// computed; closer to a singularity they return [`DeltaError::Singular`]. Joint speeds
/// and torques grow as 1/conditioning toward a singularity, so at this bound they are
/// about 10⁶ times their values in the middle of the workspace.
pub const MIN_CONDITIONING: f64 = 1e-6;

/// How far a pose is from the singularities, as dimensionless measures: 1 is the best, 0
/// is the singularity.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Conditioning {
    /// det[ŵ1 ŵ2 ŵ3] of the unit lower-arm directions (elbow to plate), signed so that it
    /// is positive in the assembly mode [`DeltaRobot::forward_kinematics`] returns (the
    /// plate below the other solution): 0 at the parallel singularity, negative beyond.
    pub parallel: f64,
    /// ŵ_i · t̂_i per arm, the cosine of the angle between the lower arm and the direction
    /// in which the elbow moves: 0 at arm i's serial singularity (the arm stretched or
    /// folded in its plane), positive with the elbow out.
    pub serial: [f64; 3],
}

impl Conditioning {
    /// The smallest of the four measures and the singularity it belongs to.
    #[must_use]
    pub fn worst(&self) -> (Singularity, f64) {
        let mut worst = (Singularity::Parallel, self.parallel);
        for (i, &s) in self.serial.iter().enumerate() {
            if s < worst.1 {
                worst = (Singularity::Serial { arm: i + 1 }, s);
            }
        }
        worst
    }
}

/// A validated delta robot: the three-arm parallel robot of Bäckström (2014), §2.1–2.3.
///
/// Frame: origin at the centre of the base between the three axes, y up, gravity along
/// −y. Arm i moves in the vertical plane through u_i ([`ARM_DIRECTIONS`]); its joint
/// angle θ_i is 0 with the axis–elbow line horizontal and pointing outward (for β = 0 the
/// upper arm itself), positive with the elbow moving down. The elbow is at
/// E_i = r0 u_i + r1 (cos q_i u_i − sin q_i e_y) with q_i = θ_i + β, the lower arm's
/// plate end at P_i = p + r3 u_i, and the lower arm closes the loop: |E_i − P_i| = r2.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DeltaRobot {
    params: DeltaParameters,
}

/// The kinematic state of one pose, shared by the Jacobian and the dynamics.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Pose {
    pub position: Vec3,
    /// cos q_i of the axis–elbow line.
    pub cos_q: Vec3,
    /// sin q_i of the axis–elbow line (q_i = θ_i + β, up negative).
    pub sin_q: Vec3,
    /// E_i − O_i, from the axis to the elbow (also −d²E_i/dθ_i²).
    pub crank: [Vec3; 3],
    /// dE_i/dθ_i.
    pub tangent: [Vec3; 3],
    /// v_i = P_i − E_i, the lower arm from elbow to plate.
    pub link: [Vec3; 3],
    /// b_i = v_i · dE_i/dθ_i.
    pub lever: Vec3,
    /// v2 × v3, v3 × v1, v1 × v2: the columns of det · A⁻¹ for A with rows v_i.
    pub cofactor: [Vec3; 3],
    /// det A = v1 · (v2 × v3).
    pub det: f64,
}

/// Checks that the three components of `v` are finite, naming them `names`.
pub(crate) fn check_finite3(names: [&'static str; 3], v: Vec3) -> Result<Vec3, InvalidValue> {
    if crate::error::all_finite(v) {
        return Ok(v);
    }
    for (name, x) in names.into_iter().zip(v) {
        check_finite(name, x)?;
    }
    Ok(v)
}

/// `angle` wrapped into (−π, π].
fn wrap(angle: f64) -> f64 {
    use core::f64::consts::{PI, TAU};
    if angle > PI {
        angle - TAU
    } else if angle <= -PI {
        angle + TAU
    } else {
        angle
    }
}

impl DeltaRobot {
    /// A robot with the parameters `params`.
    ///
    /// # Errors
    /// [`DeltaError::Invalid`] naming the first invalid parameter
    /// ([`DeltaParameters::validate`]).
    pub fn new(params: DeltaParameters) -> Result<Self, DeltaError> {
        params.validate()?;
        Ok(Self { params })
    }

    /// The built-in reference robot ([`DeltaParameters::reference`]).
    #[must_use]
    pub const fn reference() -> Self {
        // Valid by construction; the parameters' test proves it.
        Self {
            params: DeltaParameters::reference(),
        }
    }

    /// The parameters.
    #[must_use]
    pub const fn parameters(&self) -> &DeltaParameters {
        &self.params
    }

    /// Inverse kinematics: the joint angles θ1..θ3 \[rad\] in (−π, π] that put the plate
    /// centre at `position` \[m\], elbows out.
    ///
    /// Per arm this is eq. (2.1)–(2.4) of Bäckström (2014) in the arm's plane, with two
    /// corrections to the print: the cosine theorem (2.3) for the angle φ2 at the axis
    /// between the attachment and the elbow reads cos φ2 = (r1² + l1² − l2²)/(2 r1 l1)
    /// (the printed numerator l2² − l1² − r1² has the opposite sign, and the angle it gives
    /// breaks the closure |E_i − P_i| = r2); and φ1 of (2.2), the angle of the attachment
    /// below the outward horizontal, is taken with a four-quadrant arctangent, since the
    /// arccosine of (2.2) holds only below the axis. Then θ = φ1 − φ2 − β (2.4), elbow out.
    ///
    /// # Errors
    /// A component not finite, or [`DeltaError::Unreachable`] naming the first arm that
    /// cannot reach `position` and why.
    pub fn inverse_kinematics(&self, position: Vec3) -> Result<Vec3, DeltaError> {
        self.pose(position).map(|pose| self.joint_angles(&pose))
    }

    /// The joint angles θ_i \[rad\] of `pose` (the one arctangent per arm that the
    /// Jacobian and the dynamics do not need).
    pub(crate) fn joint_angles(&self, pose: &Pose) -> Vec3 {
        core::array::from_fn(|i| wrap(atan2(pose.sin_q[i], pose.cos_q[i]) - self.params.beta))
    }

    /// The pose at `position`: inverse kinematics plus what the Jacobian and the dynamics
    /// need (inlined: the pose is then built where its caller keeps it, not copied there).
    #[inline(always)]
    pub(crate) fn pose(&self, position: Vec3) -> Result<Pose, DeltaError> {
        let p = check_finite3(["x", "y", "z"], position)?;
        let DeltaParameters { r0, r1, r2, r3, .. } = self.params;
        let mut cos_q = [0.0; 3];
        let mut sin_q = [0.0; 3];
        let mut crank = [[0.0; 3]; 3];
        let mut tangent = [[0.0; 3]; 3];
        let mut link = [[0.0; 3]; 3];
        let mut lever = [0.0; 3];
        for (i, u) in ARM_DIRECTIONS.into_iter().enumerate() {
            // The attachment P_i in the arm's plane, from the axis: radial (outward), up,
            // and out of the plane.
            let radial = dot(p, u) + r3 - r0;
            let up = p[1];
            let across = u[0] * p[2] - u[2] * p[0];
            let unreachable = |reach| DeltaError::Unreachable {
                arm: i + 1,
                position: p,
                reach,
            };
            // l2: the lower arm projected into the plane (2.1).
            let l2_squared = r2 * r2 - across * across;
            if l2_squared <= 0.0 {
                return Err(unreachable(Reach::OutOfPlane {
                    offset: across.abs(),
                    limit: r2,
                }));
            }
            let l2 = sqrt(l2_squared);
            // l1: axis to attachment (2.1); the elbow is where the circles of radius r1
            // about the axis and l2 about the attachment meet.
            let l1 = sqrt(radial * radial + up * up);
            let along = (r1 * r1 + l1 * l1 - l2_squared) / (2.0 * l1);
            let height_squared = r1 * r1 - along * along;
            // Also catches l1 = 0 (NaN).
            if height_squared.is_nan() || height_squared <= 0.0 {
                return Err(unreachable(if l1 >= r1 + l2 {
                    Reach::TooFar {
                        distance: l1,
                        limit: r1 + l2,
                    }
                } else {
                    Reach::TooNear {
                        distance: l1,
                        limit: (r1 - l2).abs(),
                    }
                }));
            }
            let height = sqrt(height_squared);
            // Unit vector toward the attachment and its normal turned up and outward: the
            // elbow-out solution φ1 − φ2.
            let (dr, du) = (radial / l1, up / l1);
            let elbow_radial = along * dr - height * du;
            let elbow_up = along * du + height * dr;
            let (c, s) = (elbow_radial / r1, -elbow_up / r1);
            cos_q[i] = c;
            sin_q[i] = s;
            crank[i] = [elbow_radial * u[0], elbow_up, elbow_radial * u[2]];
            tangent[i] = [elbow_up * u[0], -elbow_radial, elbow_up * u[2]];
            let elbow = add(scale(r0, u), crank[i]);
            link[i] = sub(add(p, scale(r3, u)), elbow);
            lever[i] = dot(link[i], tangent[i]);
        }
        let cofactor = [
            cross(link[1], link[2]),
            cross(link[2], link[0]),
            cross(link[0], link[1]),
        ];
        Ok(Pose {
            position: p,
            cos_q,
            sin_q,
            crank,
            tangent,
            link,
            lever,
            det: dot(link[0], cofactor[0]),
            cofactor,
        })
    }

    /// Forward kinematics in closed form: the plate centre \[m\] for joint angles `theta`
    /// \[rad\], the intersection of the three spheres of radius r2 about the elbows shifted
    /// by −r3 u_i; of its two points the lower (the plate below the base).
    ///
    /// Where every arm's elbow is out ([`Conditioning::serial`] > 0) this is the inverse
    /// of [`Self::inverse_kinematics`].
    ///
    /// # Errors
    /// An angle not finite, or [`DeltaError::NoAssembly`] if the spheres do not meet.
    pub fn forward_kinematics(&self, theta: Vec3) -> Result<Vec3, DeltaError> {
        let theta = check_finite3(["theta1", "theta2", "theta3"], theta)?;
        let DeltaParameters {
            r0,
            r1,
            r2,
            r3,
            beta,
            ..
        } = self.params;
        let centre = |i: usize| {
            let u = ARM_DIRECTIONS[i];
            let q = theta[i] + beta;
            let (sq, cq) = sin_cos(q);
            let radial = r0 - r3 + r1 * cq;
            [radial * u[0], -r1 * sq, radial * u[2]]
        };
        let c1 = centre(0);
        let d2 = sub(centre(1), c1);
        let d3 = sub(centre(2), c1);
        let normal = cross(d2, d3);
        let nn = dot(normal, normal);
        // The circumcentre of the triangle c1, c2, c3, from c1.
        let circumcentre = scale(
            0.5 / nn,
            add(
                scale(dot(d2, d2), cross(d3, normal)),
                scale(dot(d3, d3), cross(normal, d2)),
            ),
        );
        let radius_squared = dot(circumcentre, circumcentre);
        let height_squared = r2 * r2 - radius_squared;
        // Also catches collinear centres (nn = 0: NaN) and a vertical circle.
        if height_squared.is_nan() || height_squared < 0.0 || normal[1] == 0.0 {
            return Err(DeltaError::NoAssembly {
                theta,
                circumradius: sqrt(radius_squared),
                limit: r2,
            });
        }
        // Down the normal: the lower of the two points.
        let down = if normal[1] > 0.0 { -1.0 } else { 1.0 };
        let offset = scale(down * sqrt(height_squared / nn), normal);
        Ok(add(add(c1, circumcentre), offset))
    }

    /// The conditioning of the pose at `position` (inverse kinematics, elbows out).
    ///
    /// # Errors
    /// As [`Self::inverse_kinematics`].
    pub fn conditioning(&self, position: Vec3) -> Result<Conditioning, DeltaError> {
        self.pose(position).map(|pose| self.conditioning_of(&pose))
    }

    /// The workspace check: `position` is reachable by every arm and at least
    /// `min_conditioning` (dimensionless, ≥ [`MIN_CONDITIONING`] is sensible) from the
    /// parallel singularity and from each arm's serial singularity, in the assembly mode
    /// of [`Self::forward_kinematics`]. Returns the conditioning.
    ///
    /// # Errors
    /// As [`Self::inverse_kinematics`], or [`DeltaError::Singular`] naming the worst
    /// singularity if it is closer than `min_conditioning` (or beyond it).
    pub fn check_workspace(
        &self,
        position: Vec3,
        min_conditioning: f64,
    ) -> Result<Conditioning, DeltaError> {
        self.check_pose(&self.pose(position)?, min_conditioning)
    }

    /// [`Self::check_workspace`] of a pose already computed.
    pub(crate) fn check_pose(
        &self,
        pose: &Pose,
        min_conditioning: f64,
    ) -> Result<Conditioning, DeltaError> {
        let conditioning = self.conditioning_of(pose);
        let (singularity, worst) = conditioning.worst();
        if worst < min_conditioning {
            return Err(DeltaError::Singular {
                position: pose.position,
                singularity,
                conditioning: worst,
                limit: min_conditioning,
            });
        }
        Ok(conditioning)
    }

    pub(crate) fn conditioning_of(&self, pose: &Pose) -> Conditioning {
        let DeltaParameters { r1, r2, .. } = self.params;
        let [v1, v2, v3] = pose.link;
        // The normal of the plane through the three sphere centres (as in the forward
        // kinematics): the returned solution lies below that plane, det has the sign of −n_y.
        let normal_y = cross(sub(v1, v2), sub(v1, v3))[1];
        let sign = if normal_y > 0.0 { -1.0 } else { 1.0 };
        Conditioning {
            parallel: sign * pose.det / (r2 * r2 * r2),
            serial: pose.lever.map(|b| b / (r1 * r2)),
        }
    }

    /// Checks that `pose` is at least [`MIN_CONDITIONING`] from every singularity (in
    /// either assembly mode).
    pub(crate) fn regular(&self, pose: &Pose) -> Result<(), DeltaError> {
        let conditioning = self.conditioning_of(pose);
        let (singularity, worst) = Conditioning {
            parallel: conditioning.parallel.abs(),
            ..conditioning
        }
        .worst();
        if worst < MIN_CONDITIONING {
            return Err(DeltaError::Singular {
                position: pose.position,
                singularity,
                conditioning: worst,
                limit: MIN_CONDITIONING,
            });
        }
        Ok(())
    }

    /// The Jacobian at `position`: plate velocity ↔ joint speeds. From the closure
    /// v_i · (ṗ − dE_i/dθ_i θ̇_i) = 0: A ṗ = B θ̇ with A's rows v_i = P_i − E_i and
    /// B = diag(v_i · dE_i/dθ_i).
    ///
    /// # Errors
    /// As [`Self::inverse_kinematics`], or [`DeltaError::Singular`] closer than
    /// [`MIN_CONDITIONING`] to a singularity.
    pub fn jacobian(&self, position: Vec3) -> Result<Jacobian, DeltaError> {
        let pose = self.pose(position)?;
        self.regular(&pose)?;
        let mut joint_from_plate = [[0.0; 3]; 3];
        let mut plate_from_joint = [[0.0; 3]; 3];
        for i in 0..3 {
            joint_from_plate[i] = scale(1.0 / pose.lever[i], pose.link[i]);
            for (row, &c) in plate_from_joint.iter_mut().zip(&pose.cofactor[i]) {
                row[i] = c * pose.lever[i] / pose.det;
            }
        }
        Ok(Jacobian {
            joint_from_plate,
            plate_from_joint,
        })
    }
}

/// The Jacobian of a pose ([`DeltaRobot::jacobian`]), both directions, row-major.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Jacobian {
    /// θ̇ = `joint_from_plate` · ṗ: row i is v_i / b_i \[rad/m\].
    pub joint_from_plate: [[f64; 3]; 3],
    /// ṗ = `plate_from_joint` · θ̇, the inverse: A⁻¹ B \[m/rad\].
    pub plate_from_joint: [[f64; 3]; 3],
}

impl Jacobian {
    /// Joint speeds θ̇ \[rad/s\] for the plate velocity `plate_velocity` \[m/s\].
    #[must_use]
    pub fn joint_speeds(&self, plate_velocity: Vec3) -> Vec3 {
        self.joint_from_plate.map(|row| dot(row, plate_velocity))
    }

    /// Plate velocity \[m/s\] for the joint speeds `joint_speeds` \[rad/s\].
    #[must_use]
    pub fn plate_velocity(&self, joint_speeds: Vec3) -> Vec3 {
        self.plate_from_joint.map(|row| dot(row, joint_speeds))
    }
}
