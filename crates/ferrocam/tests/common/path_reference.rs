//! An independent fine-grid phase-plane reference for path parameterisation, written apart
//! from the library's adaptive sweeps: on a uniform grid of n intervals, with the
//! constraints evaluated at the grid points and the midpoints once, the controllable bound
//! B is a classical RK4 integration of dx/ds = 2α(s, x) backward from rest at S, clamped at
//! every grid point to the maximum-velocity curve (brute force over a fine x-bisection of
//! the feasibility of each point, not the library's pairwise formula); the profile F is
//! RK4 of dx/ds = 2β(s, x) forward from rest at 0, clamped to B. The duration is
//! Σ 2h/(√x_i + √x_{i+1}), exact for x linear in s between the grid points.
#![allow(dead_code)]

use ferrocam::otg::path::{PathLimit, PathRow};

/// [α, β] at speed² x, and whether the rows with a = 0 allow x.
fn window<const K: usize>(rows: &[PathRow; K], limits: &[PathLimit; K], x: f64) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::NEG_INFINITY, f64::INFINITY);
    for (r, l) in rows.iter().zip(limits) {
        let v = r.b * x + r.c;
        if r.a == 0.0 {
            if v > l.torque.max || v < l.torque.min {
                return (1.0, -1.0);
            }
            continue;
        }
        let (u1, u2) = ((l.torque.min - v) / r.a, (l.torque.max - v) / r.a);
        lo = lo.max(u1.min(u2));
        hi = hi.min(u1.max(u2));
    }
    (lo, hi)
}

/// The largest feasible x at these rows by bisection on the feasibility of x (speed limits
/// in closed form), to 1e-15 relative.
fn ceiling<const K: usize>(rows: &[PathRow; K], limits: &[PathLimit; K]) -> f64 {
    let mut top = f64::INFINITY;
    for (r, l) in rows.iter().zip(limits) {
        if r.d != 0.0 {
            let v = if r.d > 0.0 {
                l.speed.max / r.d
            } else {
                l.speed.min / r.d
            };
            top = top.min(v * v);
        }
    }
    let feasible = |x: f64| {
        let (a, b) = window(rows, limits, x);
        a <= b
    };
    if feasible(top) {
        return top;
    }
    let mut hi = if top.is_finite() { top } else { 1.0 };
    while !top.is_finite() && feasible(hi) {
        hi *= 2.0;
    }
    let mut lo = 0.0;
    for _ in 0..200 {
        let mid = 0.5 * (lo + hi);
        if feasible(mid) {
            lo = mid
        } else {
            hi = mid
        }
        if hi - lo <= 1e-15 * hi {
            break;
        }
    }
    lo
}

/// The reference duration on `n` intervals of [0, `length`]; `rows(s)` the constraints.
pub fn duration<const K: usize>(
    rows: &impl Fn(f64) -> [PathRow; K],
    limits: &[PathLimit; K],
    length: f64,
    n: usize,
) -> f64 {
    let h = length / n as f64;
    // Rows at s = i h/2.
    let half: Vec<[PathRow; K]> = (0..=2 * n).map(|i| rows(i as f64 * 0.5 * h)).collect();
    // The curves' slopes taken at most on the maximum-velocity curve (above it the window
    // is empty), with the ceiling at the midpoints too.
    let top_half: Vec<f64> = half.iter().map(|r| ceiling(r, limits)).collect();
    let slope = |j: usize, x: f64, upper: bool| {
        let (a, b) = window(&half[j], limits, x.max(0.0).min(top_half[j]));
        2.0 * if upper { b } else { a }
    };
    // RK4 from grid point i to i + dir, rows at 2i, 2i + dir, 2i + 2 dir.
    let step = |i: usize, x: f64, forward: bool| {
        let (j0, j1, j2, dh) = if forward {
            (2 * i, 2 * i + 1, 2 * i + 2, h)
        } else {
            (2 * i, 2 * i - 1, 2 * i - 2, -h)
        };
        let k1 = slope(j0, x, forward);
        let k2 = slope(j1, x + 0.5 * dh * k1, forward);
        let k3 = slope(j1, x + 0.5 * dh * k2, forward);
        let k4 = slope(j2, x + dh * k3, forward);
        x + dh / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)
    };
    let mut bound = vec![0.0; n + 1];
    for i in (0..n).rev() {
        bound[i] = step(i + 1, bound[i + 1], false).min(top_half[2 * i]);
    }
    let mut x = vec![0.0; n + 1];
    for i in 0..n {
        x[i + 1] = step(i, x[i], true).min(bound[i + 1]).max(0.0);
    }
    (0..n)
        .map(|i| 2.0 * h / (x[i].sqrt() + x[i + 1].sqrt()))
        .sum()
}

/// Richardson extrapolation of [`duration`] on n and 2n intervals (the grid is O(h²)),
/// and the difference of the two grids as its error estimate.
pub fn extrapolated<const K: usize>(
    rows: &impl Fn(f64) -> [PathRow; K],
    limits: &[PathLimit; K],
    length: f64,
    n: usize,
) -> (f64, f64) {
    let coarse = duration(rows, limits, length, n);
    let fine = duration(rows, limits, length, 2 * n);
    (fine + (fine - coarse) / 3.0, (fine - coarse).abs())
}
