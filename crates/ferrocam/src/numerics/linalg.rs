//! Small dense linear algebra on fixed-size arrays (no allocation): products, the Cholesky
//! inverse of a symmetric positive definite matrix and the matrix exponential.
//!
//! Identification, whose regressions are dynamic in size, uses a linear-algebra crate;
//! these are for the real-time blocks and the small problems of the optimizer and the
//! stability checks.

/// The n×n identity.
#[must_use]
pub fn identity<const N: usize>() -> [[f64; N]; N] {
    let mut m = [[0.0; N]; N];
    for (i, row) in m.iter_mut().enumerate() {
        row[i] = 1.0;
    }
    m
}

/// The product a·b.
#[must_use]
pub fn mat_mul<const N: usize>(a: &[[f64; N]; N], b: &[[f64; N]; N]) -> [[f64; N]; N] {
    let mut c = [[0.0; N]; N];
    for (ci, ai) in c.iter_mut().zip(a) {
        for (j, cij) in ci.iter_mut().enumerate() {
            *cij = ai.iter().zip(b).map(|(aik, bk)| aik * bk[j]).sum();
        }
    }
    c
}

/// The inverse of the symmetric positive definite leading `n`×`n` block of `a` (`n` ≤ N)
/// by Cholesky factorisation a = L Lᵀ, or `None` if that block is not numerically positive
/// definite (a pivot ≤ 1e-14 of its diagonal entry, or NaN). Entries outside the block are 0.
///
/// ```
/// use ferrocam::numerics::cholesky_inverse;
/// let a = [[4.0, 2.0], [2.0, 3.0]];
/// let inv = cholesky_inverse(&a, 2).unwrap();
/// assert!((inv[0][0] - 0.375).abs() < 1e-15 && (inv[0][1] + 0.25).abs() < 1e-15);
/// assert!(cholesky_inverse(&[[1.0, 2.0], [2.0, 1.0]], 2).is_none());
/// ```
// Dense triangular solves read best with explicit indices.
#[allow(clippy::needless_range_loop)]
#[must_use]
pub fn cholesky_inverse<const N: usize>(a: &[[f64; N]; N], n: usize) -> Option<[[f64; N]; N]> {
    let n = n.min(N);
    let mut l = [[0.0; N]; N];
    for i in 0..n {
        for j in 0..=i {
            let sum: f64 = (0..j).map(|k| l[i][k] * l[j][k]).sum();
            if i == j {
                let d = a[i][i] - sum;
                if d.is_nan() || d <= 1e-14 * a[i][i] {
                    return None;
                }
                l[i][i] = crate::math::sqrt(d);
            } else {
                l[i][j] = (a[i][j] - sum) / l[j][j];
            }
        }
    }
    // Columns of a⁻¹ from L Lᵀ x = e_c.
    let mut inv = [[0.0; N]; N];
    for c in 0..n {
        let mut z = [0.0; N];
        for i in 0..n {
            let e = if i == c { 1.0 } else { 0.0 };
            z[i] = (e - (0..i).map(|k| l[i][k] * z[k]).sum::<f64>()) / l[i][i];
        }
        for i in (0..n).rev() {
            z[i] = (z[i] - (i + 1..n).map(|k| l[k][i] * z[k]).sum::<f64>()) / l[i][i];
        }
        for i in 0..n {
            inv[i][c] = z[i];
        }
    }
    Some(inv)
}

/// e^(m t) by scaling and squaring: m t halved until its ∞-norm is ≤ 1/2 (at most 60
/// times), a degree-16 Taylor polynomial (truncation below 1e-20 relative), squared back.
#[must_use]
pub fn expm<const N: usize>(m: &[[f64; N]; N], t: f64) -> [[f64; N]; N] {
    let norm = m
        .iter()
        .map(|row| row.iter().map(|v| v.abs()).sum::<f64>())
        .fold(0.0, f64::max);
    let mut squarings = 0;
    let mut scale = t;
    while norm * scale.abs() > 0.5 && squarings < 60 {
        scale *= 0.5;
        squarings += 1;
    }
    let x = m.map(|row| row.map(|v| v * scale));
    let mut result = identity::<N>();
    let mut term = identity::<N>();
    for n in 1..=16 {
        term = mat_mul(&term, &x).map(|row| row.map(|v| v / f64::from(n)));
        for (r, t) in result.iter_mut().zip(&term) {
            for (rij, tij) in r.iter_mut().zip(t) {
                *rij += tij;
            }
        }
    }
    for _ in 0..squarings {
        result = mat_mul(&result, &result);
    }
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The inverse of a random-ish SPD matrix times the matrix is the identity.
    #[test]
    fn cholesky_inverse_of_spd() {
        // a = bᵀ b + I for a fixed b.
        let b = [
            [1.0, 2.0, 0.5, -1.0],
            [0.0, 1.5, -2.0, 0.3],
            [2.0, -0.7, 1.0, 0.0],
            [0.1, 0.2, 0.3, 0.4],
        ];
        let mut a = identity::<4>();
        for i in 0..4 {
            for j in 0..4 {
                a[i][j] += (0..4).map(|k| b[k][i] * b[k][j]).sum::<f64>();
            }
        }
        let inv = cholesky_inverse(&a, 4).unwrap();
        let p = mat_mul(&a, &inv);
        for i in 0..4 {
            for j in 0..4 {
                let want = if i == j { 1.0 } else { 0.0 };
                assert!((p[i][j] - want).abs() < 1e-13, "{p:?}");
            }
        }
        // Only the leading 2×2 block: the rest stays 0.
        let inv2 = cholesky_inverse(&a, 2).unwrap();
        assert_eq!(inv2[3][3], 0.0);
        let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
        assert!((inv2[0][0] - a[1][1] / det).abs() < 1e-14);
        // Not positive definite, or NaN.
        assert!(cholesky_inverse(&[[0.0, 0.0], [0.0, 1.0]], 2).is_none());
        assert!(cholesky_inverse(&[[f64::NAN, 0.0], [0.0, 1.0]], 2).is_none());
    }

    /// e^(A t) against closed forms: a rotation generator and a nilpotent (double integrator).
    #[test]
    fn matrix_exponential_closed_forms() {
        let w = 7.0;
        let rot = expm(&[[0.0, -w], [w, 0.0]], 0.3);
        let (c, s) = ((w * 0.3f64).cos(), (w * 0.3f64).sin());
        let want = [[c, -s], [s, c]];
        for i in 0..2 {
            for j in 0..2 {
                assert!((rot[i][j] - want[i][j]).abs() < 1e-14, "{rot:?}");
            }
        }
        // [[0, 1], [0, 0]]: e^(A t) = [[1, t], [0, 1]] exactly.
        assert_eq!(
            expm(&[[0.0, 1.0], [0.0, 0.0]], 2.5),
            [[1.0, 2.5], [0.0, 1.0]]
        );
        // A diagonal matrix with a large entry (many squarings).
        let d = expm(&[[-50.0, 0.0], [0.0, 3.0]], 1.0);
        assert!((d[0][0] / (-50.0f64).exp() - 1.0).abs() < 1e-12);
        assert!((d[1][1] / 3.0f64.exp() - 1.0).abs() < 1e-13);
    }
}
