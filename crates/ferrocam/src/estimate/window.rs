//! Fixed-size sample history and a windowed running sum that cannot drift.

use core::ops::{Add, Sub};

/// The last `len` values pushed (`len ≤ W`), in a ring buffer of fixed size `W`.
#[derive(Debug, Clone)]
pub(crate) struct History<T, const W: usize> {
    values: [T; W],
    len: usize,
    next: usize,
    zero: T,
}

impl<T: Copy, const W: usize> History<T, W> {
    /// A history of `len` values, all `zero`; `1 ≤ len ≤ W` is checked by the caller.
    pub(crate) fn new(len: usize, zero: T) -> Self {
        debug_assert!(len >= 1 && len <= W);
        Self {
            values: [zero; W],
            len,
            next: 0,
            zero,
        }
    }

    /// Forgets everything (all values back to `zero`).
    pub(crate) fn clear(&mut self) {
        self.values[..self.len].fill(self.zero);
        self.next = 0;
    }

    /// Stores `value` and returns the one pushed `len` calls ago (`zero` at first).
    #[inline]
    pub(crate) fn push(&mut self, value: T) -> T {
        let old = core::mem::replace(&mut self.values[self.next], value);
        self.next += 1;
        if self.next == self.len {
            self.next = 0;
        }
        old
    }

    /// Position of the next push in the ring, `0..len`: the sample count modulo `len`.
    #[inline]
    pub(crate) fn phase(&self) -> usize {
        self.next
    }

    /// The value pushed `age` pushes ago (0 = the latest), `age < len`.
    #[inline]
    pub(crate) fn get(&self, age: usize) -> T {
        debug_assert!(age < self.len);
        let back = age + 1;
        let index = if back <= self.next {
            self.next - back
        } else {
            self.next + self.len - back
        };
        self.values[index]
    }
}

/// Sum of the last `len` terms pushed, updated recursively in O(1) per term and re-summed
/// from scratch once every `len` terms.
///
/// A plain recursive sum `s(n) = s(n−1) + x(n) − x(n−len)` keeps every rounding error it
/// ever made; over an unbounded run they add up. Here a second accumulator sums the terms
/// of the current block of `len` pushes from zero; when the block is complete it holds
/// exactly the window, computed afresh, and replaces the recursive sum. So the sum after
/// any push carries the rounding of at most `len` fresh additions and `len − 1`
/// recursive updates — a bound that does not grow with run time — and the state after a
/// block boundary depends on the last `len` terms only. A NaN term therefore spoils the sum
/// for at most `2·len` pushes, after which it heals by itself.
#[derive(Debug, Clone)]
pub(crate) struct WindowSum<T, const W: usize> {
    terms: History<T, W>,
    running: T,
    block: T,
    pushed: usize,
}

impl<T, const W: usize> WindowSum<T, W>
where
    T: Copy + Add<Output = T> + Sub<Output = T>,
{
    /// An empty window of `len` terms whose additive identity is `zero`;
    /// `1 ≤ len ≤ W` is checked by the caller.
    pub(crate) fn new(len: usize, zero: T) -> Self {
        Self {
            terms: History::new(len, zero),
            running: zero,
            block: zero,
            pushed: 0,
        }
    }

    /// Forgets all terms.
    pub(crate) fn clear(&mut self) {
        self.terms.clear();
        self.running = self.terms.zero;
        self.block = self.terms.zero;
        self.pushed = 0;
    }

    /// Adds `term`, drops the one pushed `len` calls ago and returns the window's sum.
    #[inline]
    pub(crate) fn push(&mut self, term: T) -> T {
        let old = self.terms.push(term);
        self.running = self.running + term - old;
        self.block = self.block + term;
        if self.terms.phase() == 0 {
            // The block of `len` terms just completed is exactly the window.
            self.running = self.block;
            self.block = self.terms.zero;
        }
        self.pushed = self.pushed.saturating_add(1);
        self.running
    }

    /// The window's current sum.
    #[inline]
    pub(crate) fn sum(&self) -> T {
        self.running
    }

    /// Whether `len` terms have been pushed since the start or the last [`clear`](Self::clear).
    #[inline]
    pub(crate) fn is_full(&self) -> bool {
        self.pushed >= self.terms.len
    }

    /// Terms pushed since the start or the last clear (saturating).
    #[inline]
    pub(crate) fn pushed(&self) -> usize {
        self.pushed
    }

    /// Position of the next push in the block, `0..len`.
    #[inline]
    pub(crate) fn phase(&self) -> usize {
        self.terms.phase()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn history_returns_the_value_len_pushes_ago() {
        let mut h = History::<f64, 8>::new(3, 0.0);
        let out: [f64; 6] = core::array::from_fn(|i| h.push(i as f64 + 1.0));
        assert_eq!(out, [0.0, 0.0, 0.0, 1.0, 2.0, 3.0]);
        assert_eq!([h.get(0), h.get(1), h.get(2)], [6.0, 5.0, 4.0]);
        h.clear();
        assert_eq!(h.push(9.0), 0.0);
    }

    #[test]
    fn window_sum_matches_a_direct_sum_and_heals_after_nan() {
        let len = 7;
        let mut w = WindowSum::<f64, 16>::new(len, 0.0);
        let x = |i: usize| ((i * 37) % 11) as f64 - 5.0;
        for i in 0..100 {
            let s = w.push(x(i));
            let direct: f64 = (i.saturating_sub(len - 1)..=i).map(x).sum();
            // Small integers: every sum is exact in f64.
            assert_eq!(s, direct, "after {} terms", i + 1);
            assert_eq!(w.is_full(), i + 1 >= len);
        }
        w.push(f64::NAN);
        assert!(w.sum().is_nan());
        // The NaN leaves the window after `len` pushes and the recursive sum after the
        // next block boundary: within 2·len pushes the sum is exact again.
        for i in 0..2 * len {
            w.push(x(i));
        }
        let direct: f64 = (len..2 * len).map(x).sum();
        assert_eq!(w.sum(), direct);
    }
}
