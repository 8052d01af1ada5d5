//! The pick-and-place cycle: up, across, down and back along the same gate, corners
//! blended so that the plate need not stop, each way a time-optimal move; and its cycle
//! time against the payload.

use alloc::vec::Vec;

use super::kinematics::DeltaRobot;
use super::params::DeltaParameters;
use super::path::BlendedPath;
use super::plan::{DeltaMove, MoveOptions, PlanError, WORST_CASE_POINTS, check_path_at, plan_move};
use crate::error::{InvalidValue, check_finite, check_positive};
use crate::numerics::vec3::{Vec3, add, scale};

/// The gate of a pick-and-place cycle: from `start` up by `up`, across by `across` along
/// the horizontal unit direction `direction`, down by `down` \[m\]; corners blended over
/// `blend` \[m\] ([`BlendedPath`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Gate {
    /// The pick point \[m\].
    pub start: Vec3,
    /// Rise \[m\], > 0.
    pub up: f64,
    /// Horizontal travel \[m\], > 0.
    pub across: f64,
    /// Descent \[m\], > 0.
    pub down: f64,
    /// Horizontal direction of travel (normalised here), y = 0.
    pub direction: Vec3,
    /// Blend distance at the two corners \[m\].
    pub blend: f64,
}

impl Gate {
    /// The standard cycle: 25 mm up, 305 mm across, 25 mm down, centred on x = 0 at
    /// y = −0.85 m along +x, corners blended over 20 mm.
    #[must_use]
    pub const fn standard() -> Self {
        Self {
            start: [-0.1525, -0.85, 0.0],
            up: 0.025,
            across: 0.305,
            down: 0.025,
            direction: [1.0, 0.0, 0.0],
            blend: 0.020,
        }
    }

    /// The waypoints pick, top of pick, top of place, place.
    ///
    /// # Errors
    /// [`InvalidValue`] naming a length that is not > 0, or a direction that is not
    /// horizontal and non-zero.
    pub fn waypoints(&self) -> Result<[Vec3; 4], InvalidValue> {
        check_positive("up", "> 0 m", self.up)?;
        check_positive("across", "> 0 m", self.across)?;
        check_positive("down", "> 0 m", self.down)?;
        check_finite("direction y", self.direction[1])?;
        if self.direction[1] != 0.0 {
            return Err(InvalidValue::new(
                "direction y",
                "0 (horizontal)",
                self.direction[1],
            ));
        }
        let n = crate::math::hypot(self.direction[0], self.direction[2]);
        check_positive("direction length", "> 0", n)?;
        let d = scale(1.0 / n, self.direction);
        let top = add(self.start, [0.0, self.up, 0.0]);
        let across = add(top, scale(self.across, d));
        Ok([self.start, top, across, add(across, [0.0, -self.down, 0.0])])
    }

    /// The path there (pick to place) and back.
    ///
    /// # Errors
    /// As [`Self::waypoints`] and [`BlendedPath::new`].
    pub fn paths(&self) -> Result<(BlendedPath, BlendedPath), InvalidValue> {
        let w = self.waypoints()?;
        let back = [w[3], w[2], w[1], w[0]];
        Ok((
            BlendedPath::new(&w, self.blend)?,
            BlendedPath::new(&back, self.blend)?,
        ))
    }
}

/// One cycle: the move there and the move back.
#[derive(Debug, Clone)]
pub struct Cycle {
    /// Pick to place.
    pub there: DeltaMove<BlendedPath>,
    /// Place to pick.
    pub back: DeltaMove<BlendedPath>,
}

impl Cycle {
    /// The cycle time \[s\]: there and back.
    #[must_use]
    pub fn cycle_time(&self) -> f64 {
        self.there.duration() + self.back.duration()
    }
}

/// The cycle of `robot` over `gate`.
///
/// # Errors
/// As [`plan_move`] for either way.
pub fn plan_cycle(
    robot: &DeltaRobot,
    gate: &Gate,
    options: &MoveOptions,
) -> Result<Cycle, PlanError> {
    let (there, back) = gate.paths()?;
    Ok(Cycle {
        there: plan_move(robot, &there, options)?,
        back: plan_move(robot, &back, options)?,
    })
}

/// `robot` carrying `payload` \[kg\].
fn with_payload(robot: &DeltaRobot, payload: f64) -> Result<DeltaRobot, PlanError> {
    DeltaRobot::new(DeltaParameters {
        payload_mass: payload,
        ..*robot.parameters()
    })
    .map_err(|e| match e {
        super::DeltaError::Invalid(v) => PlanError::Invalid(v),
        other => PlanError::EndPoint {
            which: "start",
            error: other,
        },
    })
}

/// Bisection steps of [`max_payload`].
const PAYLOAD_STEPS: usize = 60;

/// The largest payload \[kg\] the motors can still hold at rest everywhere on the gate
/// (holding torque below the peak torque at 1025 points, the check of
/// [`check_path`](super::check_path) on a finer grid), to 1e-9 relative, found by
/// bisection.
///
/// # Errors
/// As [`check_path`](super::check_path) for a failure other than holding (the gate leaves the workspace),
/// or [`PlanError::NotHoldable`] if not even the plate without payload can be held.
pub fn max_payload(
    robot: &DeltaRobot,
    gate: &Gate,
    options: &MoveOptions,
) -> Result<f64, PlanError> {
    let (there, _) = gate.paths()?;
    let with = |m: f64| -> Result<bool, PlanError> {
        let robot = with_payload(robot, m)?;
        match check_path_at(&robot, &there, options.min_conditioning, WORST_CASE_POINTS) {
            Ok(()) => Ok(true),
            Err(PlanError::NotHoldable { .. }) => Ok(false),
            Err(e) => Err(e),
        }
    };
    if !with(0.0)? {
        return check_path_at(
            &with_payload(robot, 0.0)?,
            &there,
            options.min_conditioning,
            WORST_CASE_POINTS,
        )
        .map(|()| 0.0);
    }
    let (mut lo, mut hi) = (0.0, 1.0);
    while with(hi)? {
        lo = hi;
        hi *= 2.0;
        if hi > 1e9 {
            return Err(
                InvalidValue::new("payload the motors hold", "finite (< 1e9 kg)", hi).into(),
            );
        }
    }
    for _ in 0..PAYLOAD_STEPS {
        let mid = 0.5 * (lo + hi);
        if with(mid)? {
            lo = mid;
        } else {
            hi = mid;
        }
        if hi - lo <= 1e-9 * hi {
            break;
        }
    }
    Ok(lo)
}

/// A point of the cycle time against the payload.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PayloadPoint {
    /// Payload \[kg\].
    pub payload: f64,
    /// Cycle time \[s\].
    pub cycle_time: f64,
    /// There and back \[s\].
    pub there: f64,
    /// Back \[s\].
    pub back: f64,
}

/// Most payloads of one sweep.
pub const MAX_PAYLOAD_POINTS: usize = 1000;

/// The cycle time at each payload of `payloads` \[kg\] (others as `robot`).
///
/// # Errors
/// As [`plan_cycle`]; [`InvalidValue`] for a negative payload or more than
/// [`MAX_PAYLOAD_POINTS`].
pub fn cycle_times(
    robot: &DeltaRobot,
    gate: &Gate,
    options: &MoveOptions,
    payloads: &[f64],
) -> Result<Vec<PayloadPoint>, PlanError> {
    if payloads.len() > MAX_PAYLOAD_POINTS {
        return Err(
            InvalidValue::new("payload points", "at most 1000", payloads.len() as f64).into(),
        );
    }
    payloads
        .iter()
        .map(|&payload| {
            crate::error::check_non_negative("payload", ">= 0 kg", payload)?;
            let robot = with_payload(robot, payload)?;
            let c = plan_cycle(&robot, gate, options)?;
            Ok(PayloadPoint {
                payload,
                cycle_time: c.cycle_time(),
                there: c.there.duration(),
                back: c.back.duration(),
            })
        })
        .collect()
}
