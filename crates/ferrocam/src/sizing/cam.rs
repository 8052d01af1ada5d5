//! Cam tables of a whole point-to-point cycle over a virtual master, and the cycle as a
//! list of segments in the manner of VDI 2143 ("Bewegungsgesetze für Kurvengetriebe",
//! Verein Deutscher Ingenieure, 1980): per segment the law, the master and slave ranges and
//! the boundary values.
//!
//! The master runs linearly with time over one cycle: master position m ∈ [0, M] at
//! t = m/M · t_cycle (a virtual master of M = 360° per cycle by default). The slave is the
//! load-side position θ from A; its derivatives by the master are dθ/dm = θ̇ t_cycle/M and
//! d²θ/dm² = θ̈ (t_cycle/M)².

use alloc::vec::Vec;

use crate::InvalidValue;
use crate::error::check_positive;
use crate::profile::{Chebyshev, ClassicShape, MotionLaw, PtpCycle};

/// Most points of a cam table (checked before allocating).
pub const MAX_CAM_POINTS: usize = 1_000_000;

/// One row of a cam table.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CamPoint {
    /// Master position m (master units, e.g. °).
    pub master: f64,
    /// Slave position θ from A \[rad\].
    pub position: f64,
    /// dθ/dm [rad per master unit].
    pub velocity: f64,
    /// d²θ/dm² [rad per master unit²].
    pub acceleration: f64,
}

/// The cam table of `cycle` at `points` ≥ 2 master positions evenly spaced over
/// [0, `master_range`] (both ends included; they are the same state of the repeating
/// cycle).
///
/// ```
/// use ferrocam::profile::{Chebyshev, Direction, PtpCycle};
/// use ferrocam::sizing::cam_table;
/// let cycle = PtpCycle::new(Chebyshev::cheb5(Direction::Forward),
///     Chebyshev::cheb5(Direction::Backward), ferrocam::reference::cycle())?;
/// let table = cam_table(&cycle, 361, 360.0)?;
/// assert_eq!(table.len(), 361);
/// // t_AB = 73.75 ms of 300 ms: B is reached at 88.5° of the master.
/// assert!((table[89].position - ferrocam::reference::STROKE).abs() < 1e-12);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
///
/// # Errors
/// [`InvalidValue`] naming `points` (outside 2..=[`MAX_CAM_POINTS`]) or `master_range`
/// (not finite and > 0).
pub fn cam_table<F: MotionLaw, B: MotionLaw>(
    cycle: &PtpCycle<F, B>,
    points: usize,
    master_range: f64,
) -> Result<Vec<CamPoint>, InvalidValue> {
    if !(2..=MAX_CAM_POINTS).contains(&points) {
        return Err(InvalidValue::new(
            "points",
            "between 2 and 1000000",
            points as f64,
        ));
    }
    check_positive("master_range", "> 0", master_range)?;
    let period = cycle.times().period();
    let per_master = period / master_range;
    let step = master_range / (points - 1) as f64;
    Ok((0..points)
        .map(|i| {
            let master = if i + 1 == points {
                master_range
            } else {
                step * i as f64
            };
            let k = cycle.at(master * per_master).kinematics;
            CamPoint {
                master,
                position: k.position,
                velocity: k.velocity * per_master,
                acceleration: k.acceleration * per_master * per_master,
            }
        })
        .collect())
}

/// The law of one cam segment.
// A Chebyshev profile is fixed-size plain data (264 bytes); four segments per cycle.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SegmentLaw {
    /// A Chebyshev profile φ(x) = Σ p_i T_i(x) with x = 2(m − m_0)/(m_1 − m_0) − 1 and
    /// θ = θ_A + (Δθ/2)(φ + 1).
    Chebyshev(Chebyshev),
    /// A classic law over the segment.
    Classic(ClassicShape),
    /// Rest.
    Dwell,
}

/// One segment of the cycle over the master.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CamSegment {
    /// The law.
    pub law: SegmentLaw,
    /// Master range (start, end).
    pub master: (f64, f64),
    /// Slave position \[rad\] at start and end.
    pub slave: (f64, f64),
    /// dθ/dm at start and end [rad per master unit].
    pub velocity: (f64, f64),
    /// d²θ/dm² at start and end [rad per master unit²].
    pub acceleration: (f64, f64),
}

/// The four segments of `cycle` over [0, `master_range`]: A → B with `forward`, the dwell
/// in B, B → A with `backward`, the dwell in A (a dwell of zero length is left out).
/// Boundary values are the limits from inside each segment.
///
/// # Errors
/// [`InvalidValue`] naming `master_range` if it is not finite and > 0.
pub fn cam_segments<F: MotionLaw, B: MotionLaw>(
    cycle: &PtpCycle<F, B>,
    forward: SegmentLaw,
    backward: SegmentLaw,
    master_range: f64,
) -> Result<Vec<CamSegment>, InvalidValue> {
    check_positive("master_range", "> 0", master_range)?;
    let c = cycle.times();
    let per_master = c.period() / master_range;
    let edges = [
        0.0,
        c.t_ab,
        c.t_ab + c.t_b,
        c.t_ab + c.t_b + c.t_ba,
        c.period(),
    ];
    let laws = [forward, SegmentLaw::Dwell, backward, SegmentLaw::Dwell];
    let state = |movement: usize, t: f64| -> [f64; 3] {
        let k = match movement {
            0 => cycle.forward().at(t),
            2 => cycle.backward().at(t),
            1 => crate::profile::Kinematics::rest(c.stroke),
            _ => crate::profile::Kinematics::rest(0.0),
        };
        [
            k.position,
            k.velocity * per_master,
            k.acceleration * per_master * per_master,
        ]
    };
    let mut out = Vec::with_capacity(4);
    for (i, law) in laws.into_iter().enumerate() {
        let (t0, t1) = (edges[i], edges[i + 1]);
        if t1 <= t0 {
            continue;
        }
        let (a, b) = (state(i, 0.0), state(i, t1 - t0));
        out.push(CamSegment {
            law,
            master: (t0 / per_master, t1 / per_master),
            slave: (a[0], b[0]),
            velocity: (a[1], b[1]),
            acceleration: (a[2], b[2]),
        });
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::profile::Direction;

    fn cycle() -> PtpCycle<Chebyshev, Chebyshev> {
        PtpCycle::new(
            Chebyshev::new(Direction::Forward, &[-0.00136028, 0.01042414]).unwrap(),
            Chebyshev::new(Direction::Backward, &[-0.00136028, -0.01042414]).unwrap(),
            crate::reference::cycle(),
        )
        .unwrap()
    }

    #[test]
    fn table_interpolates_the_cycle() {
        // Linear interpolation between rows errs by at most h²/8 max|d²θ/dm²|.
        let c = cycle();
        let n = 3601;
        let table = cam_table(&c, n, 360.0).unwrap();
        let h = 360.0 / (n - 1) as f64;
        let max_acc = table
            .iter()
            .fold(0.0_f64, |m, p| m.max(p.acceleration.abs()));
        let bound = h * h / 8.0 * max_acc * 1.01;
        let period = c.times().period();
        let mut worst = 0.0_f64;
        for j in 0..20_000 {
            let m = 360.0 * (j as f64 + 0.37) / 20_000.0;
            let i = ((m / h) as usize).min(n - 2);
            let u = (m - table[i].master) / h;
            let interpolated = table[i].position * (1.0 - u) + table[i + 1].position * u;
            let exact = c.at(m / 360.0 * period).kinematics.position;
            worst = worst.max((interpolated - exact).abs());
        }
        assert!(worst <= bound, "{worst} > {bound}");
        // Derivatives by the master against central differences of the table itself.
        for i in (1..n - 1).step_by(97) {
            let fd = (table[i + 1].position - table[i - 1].position) / (2.0 * h);
            assert!((fd - table[i].velocity).abs() <= 1e-4 * (1.0 + table[i].velocity.abs()));
        }
    }

    #[test]
    fn bad_sizes_are_named() {
        let c = cycle();
        assert_eq!(cam_table(&c, 1, 360.0).unwrap_err().name, "points");
        assert_eq!(
            cam_table(&c, MAX_CAM_POINTS + 1, 360.0).unwrap_err().name,
            "points"
        );
        assert_eq!(cam_table(&c, 10, 0.0).unwrap_err().name, "master_range");
        assert!(cam_segments(&c, SegmentLaw::Dwell, SegmentLaw::Dwell, f64::NAN).is_err());
    }

    #[test]
    fn segments_join_continuously_and_cover_the_master() {
        let c = cycle();
        let f = SegmentLaw::Chebyshev(*c.forward().law());
        let b = SegmentLaw::Chebyshev(*c.backward().law());
        let segments = cam_segments(&c, f, b, 360.0).unwrap();
        assert_eq!(segments.len(), 4);
        assert_eq!(segments[0].master.0, 0.0);
        assert!((segments[3].master.1 - 360.0).abs() < 1e-12);
        for w in segments.windows(2) {
            assert!((w[0].master.1 - w[1].master.0).abs() < 1e-12);
            assert!((w[0].slave.1 - w[1].slave.0).abs() < 1e-12);
            assert!((w[0].velocity.1 - w[1].velocity.0).abs() < 1e-9);
            assert!((w[0].acceleration.1 - w[1].acceleration.0).abs() < 1e-9);
        }
    }
}
