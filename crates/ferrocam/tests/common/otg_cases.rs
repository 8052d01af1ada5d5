//! Seeded random time-optimal cases (kinematic axis J = G = 1) and the rsruckig oracle,
//! shared by the oracle tests and the benchmarks.
#![allow(dead_code)]

use ferrocam::load::ConstantLoad;
use ferrocam::otg::{AxisState, Bounds, Input, Limits, Mode, OtgAxis, OtgLimits, OtgTarget};
use rsruckig::prelude::*;

/// xorshift64*: reproducible cases without an extra dependency.
pub struct Rng(pub u64);
impl Rng {
    pub fn next(&mut self) -> f64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        (x.wrapping_mul(0x2545_F491_4F6C_DD1D) >> 11) as f64 / (1u64 << 53) as f64
    }
    pub fn uniform(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.next()
    }
}

/// One random kinematic case: asymmetric speed and acceleration limits, symmetric jerk
/// (Ruckig has one jerk limit), any start within the limits, target speed within them.
pub struct Case {
    pub axis: OtgAxis,
    pub start: AxisState,
    pub target: OtgTarget,
}

pub fn case(rng: &mut Rng) -> Case {
    let j = rng.uniform(1.0, 10.0);
    let limits = OtgLimits {
        torque_rate_min: -j,
        torque_rate_max: j,
        torque_min: -rng.uniform(0.5, 5.0),
        torque_max: rng.uniform(0.5, 5.0),
        speed_min: -rng.uniform(0.5, 5.0),
        speed_max: rng.uniform(0.5, 5.0),
    };
    let axis = OtgAxis::new(1.0, 1.0, 0.0, limits, 1e-3).unwrap();
    let start = AxisState {
        position: rng.uniform(-3.0, 3.0),
        speed: rng.uniform(limits.speed_min, limits.speed_max),
        torque: rng.uniform(limits.torque_min, limits.torque_max),
    };
    let target = OtgTarget {
        position: rng.uniform(-3.0, 3.0),
        speed: if rng.next() < 0.3 {
            0.0
        } else {
            rng.uniform(limits.speed_min, limits.speed_max)
        },
    };
    Case {
        axis,
        start,
        target,
    }
}

/// The front door's input for case `c` in `mode`: a constant load of J = 1 kg·m² without
/// load torque, G = 1, the limits of `c.axis`.
pub fn input(c: &Case, mode: Mode) -> Input<ConstantLoad> {
    let l = c.axis.limits();
    Input {
        load: ConstantLoad::new(1.0).unwrap(),
        inertia: 0.0,
        gear: 1.0,
        start: c.start,
        target: c.target,
        limits: Limits {
            torque_rate: Some(Bounds {
                min: l.torque_rate_min,
                max: l.torque_rate_max,
            }),
            torque: Bounds {
                min: l.torque_min,
                max: l.torque_max,
            },
            speed: Bounds {
                min: l.speed_min,
                max: l.speed_max,
            },
        },
        mode,
    }
}

/// Whether the start of `c` must cross a speed limit: even the fastest return to zero
/// acceleration (eq. 2.39) ends beyond it.
pub fn must_cross(c: &Case) -> bool {
    brake_excursion(c, 0.0) > 0.0
}

/// Largest speed excursion [rad/s] beyond the limits the brake pre-phase of `c` makes
/// with sample time `h` (0 for the continuous mode): the continuous brake peaks a²/(2 j)
/// past the start speed; on the sample grid the samples follow that curve until the one in
/// which the acceleration is clipped at its limit, which gains at most h·|a|/2 more.
/// 0 when the start need not cross a limit.
pub fn brake_excursion(c: &Case, h: f64) -> f64 {
    let l = c.axis.limits();
    let (v, a) = (c.start.speed, c.start.torque);
    let over = if a > 0.0 {
        v + a * a / (2.0 * -l.torque_rate_min) - l.speed_max
    } else {
        l.speed_min - (v - a * a / (2.0 * l.torque_rate_max))
    };
    if over > 0.0 {
        over + h * a.abs() / 2.0
    } else {
        0.0
    }
}

/// The speed [rad/s] beyond which the start of `c` must pass a speed limit on the grid
/// of `h` [s] although it need not in continuous time, `None` if it need not (or is a
/// brake start). Worked out independently of the library: the acceleration rising as fast
/// as the grid allows (jerk min(j, (a_max − a)/h) held per sample) is at every instant the
/// highest any admissible trajectory can have, so its speed where the acceleration
/// crosses zero bounds every trajectory's from below; mirrored for a > 0.
pub fn grid_crossing(c: &Case, h: f64) -> Option<f64> {
    let l = c.axis.limits();
    if must_cross(c) {
        return None;
    }
    // In the frame where the acceleration is negative.
    let (s, a_max, j_up, v_lo) = if c.start.torque < 0.0 {
        (1.0, l.torque_max, l.torque_rate_max, l.speed_min)
    } else {
        (-1.0, -l.torque_min, -l.torque_rate_min, -l.speed_max)
    };
    let (mut v, mut a) = (s * c.start.speed, s * c.start.torque);
    let lowest = loop {
        let j = j_up.min((a_max - a) / h);
        if a >= 0.0 {
            break v;
        }
        if a + j * h >= 0.0 {
            break v - a * a / (2.0 * j);
        }
        v += h * a + h * h * j / 2.0;
        a += h * j;
    };
    // The slack of the library's limit checks: 1e-9 of the larger speed limit.
    let slack = 1e-9 * l.speed_max.abs().max(l.speed_min.abs());
    (lowest < v_lo - slack).then_some(s * lowest)
}

/// The case that starts where the brake pre-phase of a sampled trajectory of `c` (sample
/// time `h`) ends: at the first sample whose speed is within the limits and need not
/// cross them, in continuous time or on the grid. Its index and the case (the original
/// one and index 0 if `c` needs no brake).
pub fn after_brake(c: &Case, samples: &[ferrocam::otg::Sample], h: f64) -> (usize, Case) {
    let l = c.axis.limits();
    for (i, s) in samples.iter().enumerate() {
        let rest = Case {
            axis: c.axis,
            start: AxisState {
                position: s.position,
                speed: s.speed,
                // A sample held on the torque limit may lie beyond it by rounding (1e-15).
                torque: s.torque.clamp(l.torque_min, l.torque_max),
            },
            target: c.target,
        };
        if s.speed <= l.speed_max
            && s.speed >= l.speed_min
            && !must_cross(&rest)
            && grid_crossing(&rest, h).is_none()
        {
            return (i, rest);
        }
    }
    panic!("the sampled trajectory never returns within the speed limits")
}

/// Ruckig's input for the cases `cases` as one move of `N` DoF (axis `i` the case
/// `cases[i]`) with synchronisation `sync`.
pub fn ruckig_input_dofs<const N: usize>(
    cases: [&Case; N],
    sync: Synchronization,
) -> InputParameter<N> {
    let mut input = InputParameter::new(None);
    input.synchronization = sync;
    let (mut vmin, mut amin) = ([0.0; N], [0.0; N]);
    for (i, c) in cases.iter().enumerate() {
        let l = c.axis.limits();
        input.current_position[i] = c.start.position;
        input.current_velocity[i] = c.start.speed;
        // Ruckig's acceleration is G τ / J = τ here.
        input.current_acceleration[i] = c.start.torque;
        input.target_position[i] = c.target.position;
        input.target_velocity[i] = c.target.speed;
        input.target_acceleration[i] = 0.0;
        input.max_velocity[i] = l.speed_max;
        input.max_acceleration[i] = l.torque_max;
        input.max_jerk[i] = l.torque_rate_max;
        vmin[i] = l.speed_min;
        amin[i] = l.torque_min;
    }
    input.min_velocity = Some(DataArrayOrVec::Stack(vmin));
    input.min_acceleration = Some(DataArrayOrVec::Stack(amin));
    input
}

/// Ruckig's input for case `c`.
pub fn ruckig_input(c: &Case) -> InputParameter<1> {
    ruckig_input_dofs([c], Synchronization::Time)
}

/// The first `n` 3-DoF cases of the time-synchronisation oracle test's seeded set
/// (`tests/otg_multi.rs`): three consecutive cases of the generator each.
pub fn time_sync_cases(n: usize) -> Vec<[Case; 3]> {
    let mut rng = Rng(0x3D0F_5EED_0001);
    (0..n)
        .map(|_| [case(&mut rng), case(&mut rng), case(&mut rng)])
        .collect()
}

/// Ruckig's time-optimal duration for case `c`.
pub fn ruckig_duration(c: &Case) -> f64 {
    let mut otg = Ruckig::<1, ThrowErrorHandler>::new(None, c.axis.sample_time());
    let input = ruckig_input(c);
    let mut traj = Trajectory::new(None);
    let result = otg
        .calculate(&input, &mut traj)
        .expect("ruckig rejects the case");
    assert_eq!(result, RuckigResult::Working);
    traj.get_duration()
}
