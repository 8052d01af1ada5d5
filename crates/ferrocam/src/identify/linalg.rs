//! The dense linear algebra identification needs, on [`faer`]: column scaling, Householder
//! QR in place, and triangular inverses of the small R factors.

use alloc::vec::Vec;
use faer::dyn_stack::{MemBuffer, MemStack};
use faer::linalg::qr::no_pivoting::factor::{self, QrParams};
use faer::{Mat, MatMut, Par, Spec};

/// Scales every column of `m` in `columns` to unit 2-norm in place and returns the factors
/// s_j = 1/‖col_j‖ (0 for a zero column, which stays zero). Applied to R of a QR, this is
/// the R of the column-scaled matrix (its columns have the norms of the matrix's).
pub fn scale_columns(m: &mut Mat<f64>, columns: core::ops::Range<usize>) -> Vec<f64> {
    columns
        .map(|j| {
            let col = m.col_as_slice_mut(j);
            let norm = crate::math::sqrt(col.iter().map(|v| v * v).sum());
            let s = if norm > 0.0 { 1.0 / norm } else { 0.0 };
            col.iter_mut().for_each(|v| *v *= s);
            s
        })
        .collect()
}

/// The most rows per block of [`stacked_factor`], which cuts its rows into the fewest
/// blocks of equal length within it: the block under its R (at most 829 × 61 for an order-30
/// model, 404 KB) stays within a core's 512 KB L2 cache through every pass of the
/// factorization. For the whole order-30 regression of 20 000 samples on one thread, with
/// [`PANEL`] (callgrind, its cache simulated as 512 KB): 103.4 M instructions and 0.18 M
/// cache misses at 768 rows, 100.5 M and 0.56 M at 1024, 105.2 M and 1.80 M at 8192.
const BLOCK_ROWS: usize = 768;

/// The columns per panel of faer's blocked Householder QR: each panel is factored column
/// by column (faer's unblocked kernel, asked for by a blocking threshold above any size),
/// and the columns right of it are updated with one block reflector of the panel (matrix
/// products). Faer's default instead splits every panel in halves down to single columns
/// and forms the block reflector's triangular factor at each level. On the order-30
/// regression (61 columns, two threads, blocks of 8192 rows) panels of 12 executed 108.4 M
/// instructions against 131.0 M with faer's defaults; panels of 8: 109.4 M, 16: 116.2 M,
/// 32: 144.0 M, all 61 columns: 211.6 M.
const PANEL: usize = 12;

/// The least rows × columns² for which [`triangular_factor`] splits the rows over two
/// threads. Starting and joining a thread took 54–90 µs (fastest and median of 2000, the
/// machine loaded) on a 2-core AMD EPYC VM, a third to a half of the whole one-thread fit
/// of an order-1 model on 20 000 samples there (3 columns, 180 000; 0.16 ms, 1.3 M
/// instructions), which stays on one thread; order 2 (5 columns, 500 000; 2.6 M
/// instructions over the two threads) is split.
#[cfg(feature = "std")]
const SPLIT_WORK: usize = 250_000;

/// The R factor (cols × cols, upper triangular) of the `rows` × cols matrix whose column
/// c holds `columns[c].0[columns[c].1 + r]` in row r.
///
/// With the `std` feature, on two or more cores and for at least [`SPLIT_WORK`], a
/// tall-skinny QR: each half of the rows gets its R in its own thread ([`stacked_factor`]),
/// and the R of the two stacked, [R₁; R₂], is the R of all rows (up to the signs of its
/// rows) — Householder reflections throughout, as stable as one QR of the whole matrix.
/// Otherwise, and if the thread cannot be started, [`stacked_factor`] of all rows.
pub fn triangular_factor(rows: usize, columns: &[(&[f64], usize)]) -> Mat<f64> {
    #[cfg(feature = "std")]
    if rows.saturating_mul(columns.len() * columns.len()) >= SPLIT_WORK
        && cores() >= 2
        && let Some(r) = two_halves(rows, columns)
    {
        return r;
    }
    stacked_factor(0..rows, columns)
}

/// The cores this process may use, asked once: the question reads the scheduler's and the
/// control group's limits, which took as long as starting a thread.
#[cfg(feature = "std")]
fn cores() -> usize {
    static CORES: std::sync::OnceLock<usize> = std::sync::OnceLock::new();
    *CORES.get_or_init(|| std::thread::available_parallelism().map_or(1, usize::from))
}

/// The two-thread branch of [`triangular_factor`]; `None` if the thread cannot be started.
#[cfg(feature = "std")]
fn two_halves(rows: usize, columns: &[(&[f64], usize)]) -> Option<Mat<f64>> {
    let cols = columns.len();
    let half = rows / 2;
    let (first, second) = std::thread::scope(|scope| {
        let other = std::thread::Builder::new()
            .spawn_scoped(scope, || stacked_factor(0..half, columns))
            .ok()?;
        let second = stacked_factor(half..rows, columns);
        // `stacked_factor` does not panic; were it to, the panic is passed on, not hidden.
        let first = other
            .join()
            .unwrap_or_else(|payload| std::panic::resume_unwind(payload));
        Some((first, second))
    })?;
    let mut stacked = Mat::<f64>::from_fn(2 * cols, cols, |i, j| {
        if i < cols {
            first[(i, j)]
        } else {
            second[(i - cols, j)]
        }
    });
    qr_in_place(&mut stacked);
    Some(upper_triangle(&stacked, cols))
}

/// The R factor of the rows `range` of the matrix of [`triangular_factor`], by QR of one
/// block of rows at a time stacked under the R so far (R of [R; B] is the R of all rows so
/// far): the tall matrix is never formed, and the memory stays bounded.
fn stacked_factor(range: core::ops::Range<usize>, columns: &[(&[f64], usize)]) -> Mat<f64> {
    let cols = columns.len();
    let rows = range.len();
    let block_rows = rows.div_ceil(rows.div_ceil(BLOCK_ROWS).max(1));
    let height = cols + block_rows;
    let mut work = Mat::<f64>::zeros(height, cols);
    let mut qr = Householder::new(height, cols);
    let mut start = range.start;
    while start < range.end {
        let len = block_rows.min(range.end - start);
        for (c, &(signal, offset)) in columns.iter().enumerate() {
            let col = work.col_as_slice_mut(c);
            // Below R: the block; the Householder vectors the last step left are cleared.
            col[c + 1..cols].fill(0.0);
            col[cols..cols + len].copy_from_slice(&signal[offset + start..offset + start + len]);
        }
        qr.factor(work.as_mut().subrows_mut(0, cols + len));
        start += len;
    }
    upper_triangle(&work, cols)
}

/// The upper triangle of the leading `n`×`n` block of `m`, zeros below.
fn upper_triangle(m: &Mat<f64>, n: usize) -> Mat<f64> {
    Mat::<f64>::from_fn(n, n, |i, j| if i <= j { m[(i, j)] } else { 0.0 })
}

/// Householder QR of `m` in place (blocked, sequential): afterwards the upper triangle of
/// its first min(rows, cols) rows holds R; Q is not kept. For small matrices.
pub fn qr_in_place(m: &mut Mat<f64>) {
    let (rows, cols) = m.shape();
    Householder::new(rows, cols).factor(m.as_mut());
}

/// faer's blocked Householder QR (panels of [`PANEL`] columns, sequential) for matrices of
/// at most `rows` × `cols`, its coefficient and scratch memory kept between factorizations.
struct Householder {
    q_coeff: Mat<f64>,
    buffer: MemBuffer,
}

impl Householder {
    fn new(rows: usize, cols: usize) -> Self {
        let block = PANEL.min(rows.min(cols)).max(1);
        Self {
            q_coeff: Mat::zeros(block, rows.min(cols)),
            buffer: MemBuffer::new(factor::qr_in_place_scratch::<f64>(
                rows,
                cols,
                block,
                Par::Seq,
                Self::params(),
            )),
        }
    }

    /// Every panel factored column by column, whatever its size (see [`PANEL`]).
    fn params() -> Spec<QrParams, f64> {
        let mut params = Spec::<QrParams, f64>::default();
        params.blocking_threshold = usize::MAX;
        params
    }

    /// Householder QR of `m` (at most the shape given to [`Householder::new`]) in place:
    /// afterwards the upper triangle of its first min(rows, cols) rows holds R.
    fn factor(&mut self, m: MatMut<'_, f64>) {
        let size = m.nrows().min(m.ncols());
        factor::qr_in_place(
            m,
            self.q_coeff.as_mut().subcols_mut(0, size),
            Par::Seq,
            MemStack::new(&mut self.buffer),
            Self::params(),
        );
    }
}

/// The reciprocal condition estimate min|R_ii| / max|R_ii| of the leading `n`×`n` upper
/// triangle of `r`, and the index of the smallest diagonal entry.
pub fn diagonal_rcond(r: &Mat<f64>, n: usize) -> (f64, usize) {
    let diag = (0..n).map(|i| r[(i, i)].abs());
    let (mut lo, mut at, mut hi) = (f64::INFINITY, 0, 0.0_f64);
    for (i, d) in diag.enumerate() {
        if d < lo || d.is_nan() {
            lo = d;
            at = i;
        }
        hi = hi.max(d);
    }
    let rcond = if hi > 0.0 { lo / hi } else { 0.0 };
    (if rcond.is_nan() { 0.0 } else { rcond }, at)
}

/// The inverse of the upper triangle of the leading `n`×`n` block of `r` (row-major,
/// n×n), by back substitution; the caller has checked the diagonal.
pub fn upper_inverse(r: &Mat<f64>, n: usize) -> Vec<f64> {
    let mut inv = alloc::vec![0.0; n * n];
    for c in 0..n {
        // Solve R x = e_c; x_i = 0 for i > c.
        for i in (0..=c).rev() {
            let e = if i == c { 1.0 } else { 0.0 };
            let sum: f64 = (i + 1..=c).map(|k| r[(i, k)] * inv[k * n + c]).sum();
            inv[i * n + c] = (e - sum) / r[(i, i)];
        }
    }
    inv
}

/// R⁻¹ R⁻ᵀ for the row-major upper-triangular inverse `inv` (n×n), row-major.
pub fn gram_of_inverse(inv: &[f64], n: usize) -> Vec<f64> {
    let mut out = alloc::vec![0.0; n * n];
    for i in 0..n {
        for j in i..n {
            // (R⁻¹ R⁻ᵀ)_ij = Σ_k R⁻¹_ik R⁻¹_jk, non-zero for k ≥ max(i, j) = j.
            let v: f64 = (j..n).map(|k| inv[i * n + k] * inv[j * n + k]).sum();
            out[i * n + j] = v;
            out[j * n + i] = v;
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn qr_gives_r_with_rtr_equal_ata() {
        let a = Mat::<f64>::from_fn(7, 3, |i, j| {
            ((i * 3 + j) as f64).sin() + (i == j) as u8 as f64
        });
        let mut m = a.clone();
        qr_in_place(&mut m);
        for i in 0..3 {
            for j in 0..3 {
                let ata: f64 = (0..7).map(|k| a[(k, i)] * a[(k, j)]).sum();
                let rtr: f64 = (0..=i.min(j)).map(|k| m[(k, i)] * m[(k, j)]).sum();
                assert!((ata - rtr).abs() < 1e-13, "{i} {j}");
            }
        }
        // (RᵀR)⁻¹ = R⁻¹R⁻ᵀ: times AᵀA is the identity.
        let inv = upper_inverse(&m, 3);
        let g = gram_of_inverse(&inv, 3);
        for i in 0..3 {
            for j in 0..3 {
                let p: f64 = (0..3)
                    .map(|k| g[i * 3 + k] * (0..7).map(|r| a[(r, k)] * a[(r, j)]).sum::<f64>())
                    .sum();
                assert!((p - f64::from(u8::from(i == j))).abs() < 1e-12);
            }
        }
        let (rcond, _) = diagonal_rcond(&m, 3);
        assert!(rcond > 0.0 && rcond <= 1.0);
        // From the shifted signals (1200 rows: two blocks of 600, one thread): the same RᵀR.
        let y: Vec<f64> = (0..1203).map(|k| (k as f64 * 0.37).sin()).collect();
        let u: Vec<f64> = (0..1203).map(|k| (k as f64 * 0.11).cos()).collect();
        let r = triangular_factor(1200, &[(&y, 2), (&y, 1), (&u, 0)]);
        let col = |c: usize, i: usize| [y[i + 2], y[i + 1], u[i]][c];
        for i in 0..3 {
            for j in 0..3 {
                let ata: f64 = (0..1200).map(|k| col(i, k) * col(j, k)).sum();
                let rtr: f64 = (0..3).map(|k| r[(k, i)] * r[(k, j)]).sum();
                assert!((ata - rtr).abs() < 1e-10 * ata.abs().max(1.0), "{i} {j}");
            }
        }
    }

    /// The two-thread QR (halves of 9000 rows, each 12 blocks) gives the RᵀR of all rows,
    /// and the R of the one-thread QR up to the signs of its rows.
    #[cfg(feature = "std")]
    #[test]
    fn two_halves_give_the_r_of_all_rows() {
        let rows = 18_000;
        // A sine and a little of an irregular sequence, so that no shift of y is a
        // combination of the others (three shifts of a pure sine would be).
        let y: Vec<f64> = (0..rows + 3)
            .map(|k| (k as f64 * 0.37).sin() + 0.1 * ((k * k) as f64 * 0.618_034).fract())
            .collect();
        let u: Vec<f64> = (0..rows + 3)
            .map(|k| (k as f64 * 0.11).cos() + 0.5)
            .collect();
        let columns = [
            (&y[..], 2),
            (&y[..], 1),
            (&u[..], 1),
            (&u[..], 0),
            (&y[..], 3),
        ];
        let r = two_halves(rows, &columns).expect("a second thread");
        let one = stacked_factor(0..rows, &columns);
        let n = columns.len();
        let col = |c: usize, i: usize| columns[c].0[columns[c].1 + i];
        for i in 0..n {
            assert!(r[(i, i)].abs() > 1.0, "rank-deficient R at {i}");
            let sign = (r[(i, i)] * one[(i, i)]).signum();
            for j in 0..n {
                if j < i {
                    assert!(r[(i, j)] == 0.0, "{i} {j} below the diagonal");
                }
                assert!((r[(i, j)] - sign * one[(i, j)]).abs() < 1e-10 * one[(i, i)].abs());
                let ata: f64 = (0..rows).map(|k| col(i, k) * col(j, k)).sum();
                let rtr: f64 = (0..n).map(|k| r[(k, i)] * r[(k, j)]).sum();
                assert!((ata - rtr).abs() < 1e-10 * ata.abs().max(1.0), "{i} {j}");
            }
        }
    }
}
