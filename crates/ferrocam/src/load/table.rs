use alloc::vec::Vec;

use super::{Load, LoadError, TableRowProblem};

/// One row of a load table: motor angle from position A \[rad\], load inertia reflected to
/// the motor [kg·m²] and, optionally, load torque [N·m].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TablePoint {
    /// Motor angle from position A \[rad\].
    pub theta: f64,
    /// J_l [kg·m²].
    pub inertia: f64,
    /// T_l [N·m], if the table has that column.
    pub torque: Option<f64>,
}

/// A load given as a table θ → J_l (and optionally T_l), e.g. exported from CAD or a
/// multibody tool, interpolated by cubic splines with not-a-knot ends: C² in θ, so dJ_l/dθ
/// is continuous and the torque of eq. (9) has no jumps, and accurate to O(h⁴) up to the
/// ends (natural ends would force J'' = 0 there).
#[derive(Debug, Clone, PartialEq)]
pub struct TableLoad {
    theta: Vec<f64>,
    inertia: Spline,
    torque: Option<Spline>,
}

impl TableLoad {
    /// Builds the splines. Rows must be sorted by strictly increasing θ, at least 4, all
    /// finite, with J_l > 0; either every row has a torque or none has.
    ///
    /// # Errors
    /// [`LoadError::TooFewRows`], or [`LoadError::TableRow`] naming the 1-based row.
    pub fn new(points: &[TablePoint]) -> Result<Self, LoadError> {
        if points.len() < 4 {
            return Err(LoadError::TooFewRows { rows: points.len() });
        }
        let has_torque = points[0].torque.is_some();
        for (i, p) in points.iter().enumerate() {
            let row = |reason| LoadError::TableRow { row: i + 1, reason };
            let not_finite = |column, value| row(TableRowProblem::NotFinite { column, value });
            if !p.theta.is_finite() {
                return Err(not_finite("theta", p.theta));
            }
            if !p.inertia.is_finite() {
                return Err(not_finite("inertia", p.inertia));
            }
            match p.torque {
                Some(t) if !t.is_finite() => return Err(not_finite("load torque", t)),
                Some(_) if !has_torque => return Err(not_finite("load torque", f64::NAN)),
                None if has_torque => return Err(not_finite("load torque", f64::NAN)),
                _ => {}
            }
            if p.inertia < 0.0 {
                return Err(row(TableRowProblem::NegativeInertia { value: p.inertia }));
            }
            if i > 0 {
                let previous = points[i - 1].theta;
                if p.theta == previous {
                    return Err(row(TableRowProblem::Duplicate { theta: p.theta }));
                }
                if p.theta < previous {
                    return Err(row(TableRowProblem::Unsorted {
                        theta: p.theta,
                        previous,
                    }));
                }
            }
        }
        let theta: Vec<f64> = points.iter().map(|p| p.theta).collect();
        let inertia = Spline::not_a_knot(&theta, points.iter().map(|p| p.inertia).collect());
        let torque = has_torque.then(|| {
            Spline::not_a_knot(
                &theta,
                points.iter().map(|p| p.torque.unwrap_or(0.0)).collect(),
            )
        });
        Ok(Self {
            theta,
            inertia,
            torque,
        })
    }

    /// Whether the table has a load-torque column.
    #[must_use]
    pub fn has_torque(&self) -> bool {
        self.torque.is_some()
    }

    /// Index of the interval [θ_k, θ_k+1] holding `theta` (clamped to the ends).
    fn interval(&self, theta: f64) -> usize {
        let last = self.theta.len() - 2;
        self.theta
            .partition_point(|&t| t <= theta)
            .saturating_sub(1)
            .min(last)
    }
}

impl Load for TableLoad {
    fn inertia(&self, theta: f64) -> (f64, f64) {
        self.inertia.eval(&self.theta, self.interval(theta), theta)
    }
    fn torque(&self, theta: f64) -> f64 {
        self.torque
            .as_ref()
            .map_or(0.0, |s| s.eval(&self.theta, self.interval(theta), theta).0)
    }
    /// One search of the interval for both splines.
    fn inertia_and_torque(&self, theta: f64) -> (f64, f64, f64) {
        let k = self.interval(theta);
        let (j, dj) = self.inertia.eval(&self.theta, k, theta);
        let t = self
            .torque
            .as_ref()
            .map_or(0.0, |s| s.eval(&self.theta, k, theta).0);
        (j, dj, t)
    }
    fn domain(&self) -> Option<(f64, f64)> {
        Some((self.theta[0], self.theta[self.theta.len() - 1]))
    }
}

/// Values and second derivatives of a not-a-knot cubic spline on shared knots.
#[derive(Debug, Clone, PartialEq)]
struct Spline {
    y: Vec<f64>,
    second: Vec<f64>,
}

impl Spline {
    /// Not-a-knot end conditions (the third derivative is continuous at the second and the
    /// last but one knot, so the first two and the last two intervals are one cubic each):
    /// no assumption about the ends, where a mechanism's J'' is generally not zero. The
    /// continuity equations for the interior second derivatives M_1..M_{n−2}, with M_0 and
    /// M_{n−1} eliminated by those conditions, are tridiagonal and solved by the Thomas
    /// algorithm (diagonally dominant for any knot spacing).
    fn not_a_knot(x: &[f64], y: Vec<f64>) -> Self {
        let n = x.len();
        let last = n - 2; // the last interior knot
        let h = |i: usize| x[i + 1] - x[i];
        // Row i: sub[i] M_{i−1} + diag[i] M_i + sup[i] M_{i+1} = rhs[i], i = 1..=last.
        let (mut sub, mut diag, mut sup, mut rhs) = (
            alloc::vec![0.0; n],
            alloc::vec![0.0; n],
            alloc::vec![0.0; n],
            alloc::vec![0.0; n],
        );
        for i in 1..=last {
            let (h0, h1) = (h(i - 1), h(i));
            sub[i] = h0 / 6.0;
            diag[i] = (h0 + h1) / 3.0;
            sup[i] = h1 / 6.0;
            rhs[i] = (y[i + 1] - y[i]) / h1 - (y[i] - y[i - 1]) / h0;
        }
        // M_0 = ((h_0 + h_1) M_1 − h_0 M_2) / h_1 folded into row 1, and the mirror image
        // M_{n−1} = ((h_a + h_b) M_last − h_b M_{last−1}) / h_a (h_a, h_b the last two
        // intervals) into row `last`.
        let (h0, h1) = (h(0), h(1));
        diag[1] = (h0 + h1) * (h0 + 2.0 * h1) / (6.0 * h1);
        sup[1] = (h1 * h1 - h0 * h0) / (6.0 * h1);
        let (ha, hb) = (h(last - 1), h(last));
        diag[last] = (ha + hb) * (2.0 * ha + hb) / (6.0 * ha);
        sub[last] = (ha * ha - hb * hb) / (6.0 * ha);
        for i in 2..=last {
            let w = sub[i] / diag[i - 1];
            diag[i] -= w * sup[i - 1];
            rhs[i] -= w * rhs[i - 1];
        }
        let mut second = alloc::vec![0.0; n];
        second[last] = rhs[last] / diag[last];
        for i in (1..last).rev() {
            second[i] = (rhs[i] - sup[i] * second[i + 1]) / diag[i];
        }
        second[0] = ((h0 + h1) * second[1] - h0 * second[2]) / h1;
        second[n - 1] = ((ha + hb) * second[last] - hb * second[last - 1]) / ha;
        Self { y, second }
    }

    /// Value and slope on interval `k` at `t` (extrapolates the end cubic outside).
    fn eval(&self, x: &[f64], k: usize, t: f64) -> (f64, f64) {
        let h = x[k + 1] - x[k];
        let a = (x[k + 1] - t) / h;
        let b = (t - x[k]) / h;
        let (m0, m1) = (self.second[k], self.second[k + 1]);
        let (y0, y1) = (self.y[k], self.y[k + 1]);
        let value = a * y0 + b * y1 + ((a * a * a - a) * m0 + (b * b * b - b) * m1) * h * h / 6.0;
        let slope = (y1 - y0) / h + ((1.0 - 3.0 * a * a) * m0 + (3.0 * b * b - 1.0) * m1) * h / 6.0;
        (value, slope)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn rows(f: impl Fn(f64) -> f64, n: usize, x1: f64) -> Vec<TablePoint> {
        (0..n)
            .map(|i| {
                let theta = x1 * i as f64 / (n - 1) as f64;
                TablePoint {
                    theta,
                    inertia: f(theta),
                    torque: None,
                }
            })
            .collect()
    }

    #[test]
    fn reproduces_a_smooth_function_and_its_slope() {
        let f = |t: f64| 2.0 + crate::math::sin(t);
        let table = TableLoad::new(&rows(f, 200, 3.0)).unwrap();
        for i in 0..=100 {
            let t = 0.2 + 2.6 * i as f64 / 100.0;
            let (j, dj) = table.inertia(t);
            assert!((j - f(t)).abs() < 1e-7, "value at {t}");
            assert!((dj - crate::math::cos(t)).abs() < 1e-5, "slope at {t}");
        }
        assert_eq!(table.domain(), Some((0.0, 3.0)));
    }

    #[test]
    fn is_exact_on_the_knots_and_linear_data() {
        let table = TableLoad::new(&rows(|t| 1.0 + 0.5 * t, 5, 4.0)).unwrap();
        for t in [0.0, 0.3, 1.0, 2.5, 4.0] {
            let (j, dj) = table.inertia(t);
            assert!((j - (1.0 + 0.5 * t)).abs() < 1e-14);
            assert!((dj - 0.5).abs() < 1e-14);
        }
    }

    /// Not-a-knot ends reproduce any cubic exactly, ends included and on uneven knots (a
    /// natural spline would bend it to J'' = 0 at the ends); 4 rows are one cubic.
    #[test]
    fn reproduces_a_cubic_up_to_the_ends() {
        let f = |t: f64| 2.0 + t - 0.3 * t * t + 0.05 * t * t * t;
        let df = |t: f64| 1.0 - 0.6 * t + 0.15 * t * t;
        for knots in [
            &[0.0, 0.4, 1.5, 2.0][..],
            &[0.0, 0.1, 0.5, 0.7, 1.6, 2.4, 3.0],
        ] {
            let points: Vec<TablePoint> = knots
                .iter()
                .map(|&theta| TablePoint {
                    theta,
                    inertia: f(theta),
                    torque: None,
                })
                .collect();
            let table = TableLoad::new(&points).unwrap();
            let end = knots[knots.len() - 1];
            for i in 0..=60 {
                let t = end * f64::from(i) / 60.0;
                let (j, dj) = table.inertia(t);
                // Rounding of the O(1) solve: a few ulp of the values.
                assert!((j - f(t)).abs() < 1e-13, "value at {t} on {knots:?}");
                assert!((dj - df(t)).abs() < 1e-12, "slope at {t} on {knots:?}");
            }
        }
    }

    /// The combined evaluation is the separate ones, with and without a torque column.
    #[test]
    fn inertia_and_torque_is_inertia_then_torque() {
        let plain = TableLoad::new(&rows(|t| 2.0 + crate::math::sin(t), 40, 3.0)).unwrap();
        let mut with_torque = rows(|t| 2.0 + crate::math::sin(t), 40, 3.0);
        for p in &mut with_torque {
            p.torque = Some(crate::math::cos(3.0 * p.theta));
        }
        let with_torque = TableLoad::new(&with_torque).unwrap();
        for table in [&plain, &with_torque] {
            for i in -10..=310 {
                crate::load::assert_combined_is_separate(table, f64::from(i) * 0.01);
            }
        }
    }

    #[test]
    fn rejects_bad_rows() {
        let good = rows(|t| 1.0 + t, 6, 1.0);
        let mut unsorted = good.clone();
        unsorted.swap(2, 3);
        assert!(matches!(
            TableLoad::new(&unsorted),
            Err(LoadError::TableRow {
                row: 4,
                reason: TableRowProblem::Unsorted { .. }
            })
        ));
        let mut dup = good.clone();
        dup[3].theta = dup[2].theta;
        assert!(matches!(
            TableLoad::new(&dup),
            Err(LoadError::TableRow {
                row: 4,
                reason: TableRowProblem::Duplicate { .. }
            })
        ));
        let mut nan = good.clone();
        nan[1].inertia = f64::NAN;
        assert!(matches!(
            TableLoad::new(&nan),
            Err(LoadError::TableRow { row: 2, .. })
        ));
        let mut neg = good.clone();
        neg[5].inertia = -1.0;
        assert!(matches!(
            TableLoad::new(&neg),
            Err(LoadError::TableRow {
                row: 6,
                reason: TableRowProblem::NegativeInertia { .. }
            })
        ));
        assert_eq!(
            TableLoad::new(&good[..3]),
            Err(LoadError::TooFewRows { rows: 3 })
        );
    }
}
