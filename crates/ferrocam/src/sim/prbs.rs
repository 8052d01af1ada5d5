//! The pseudo-random binary sequence of eq. (3.1) of Bäckström (2014) (reference in
//! [`crate::identify`]): a maximal-length sequence from a linear feedback shift register,
//! made exactly zero-mean over its period and held for a number of samples.
//!
//! A register of n bits with primitive feedback taps runs through all 2ⁿ − 1 non-zero
//! states before it repeats; its output bit then has 2ⁿ⁻¹ ones and 2ⁿ⁻¹ − 1 zeros per
//! period. Mapped to ±1 the mean is 1/(2ⁿ − 1); [`Prbs`] subtracts it, so the sequence is
//! zero-mean over each period. Real-time block: fixed state, no allocation.

use crate::error::InvalidValue;

/// Fewest register bits.
pub const MIN_PRBS_BITS: u32 = 2;
/// Most register bits (a period of 2²⁰ − 1 ≈ 10⁶ bits).
pub const MAX_PRBS_BITS: u32 = 20;

/// Feedback taps (1-based bit positions) of a maximal-length Fibonacci register of n bits,
/// n = 2..=20 (primitive trinomials and pentanomials; each proven maximal by the test
/// below, which runs every register through its whole period).
const TAPS: [&[u32]; 19] = [
    &[2, 1],
    &[3, 2],
    &[4, 3],
    &[5, 3],
    &[6, 5],
    &[7, 6],
    &[8, 6, 5, 4],
    &[9, 5],
    &[10, 7],
    &[11, 9],
    &[12, 6, 4, 1],
    &[13, 4, 3, 1],
    &[14, 5, 3, 1],
    &[15, 14],
    &[16, 15, 13, 4],
    &[17, 14],
    &[18, 11],
    &[19, 6, 2, 1],
    &[20, 17],
];

/// A zero-mean maximal-length binary sequence held for `hold` samples per bit.
#[derive(Debug, Clone, PartialEq)]
pub struct Prbs {
    register: u32,
    taps: u32,
    bits: u32,
    hold: u32,
    held: u32,
    value: f64,
    mean: f64,
}

impl Prbs {
    /// A register of `bits` bits (2..=20) started in state `seed` (its low `bits` bits; an
    /// all-zero state is replaced by 1), each bit held for `hold` ≥ 1 samples.
    ///
    /// # Errors
    /// [`InvalidValue`] naming `bits` or `hold`.
    pub fn new(bits: u32, hold: u32, seed: u32) -> Result<Self, InvalidValue> {
        if !(MIN_PRBS_BITS..=MAX_PRBS_BITS).contains(&bits) {
            return Err(InvalidValue::new("bits", "2..=20", f64::from(bits)));
        }
        if hold == 0 {
            return Err(InvalidValue::new("hold", ">= 1 sample", 0.0));
        }
        // Tap t (the register's n-th bit is its output end) reads bit n − t of a register
        // that shifts right and takes the feedback in at bit n − 1.
        let taps = TAPS[(bits - MIN_PRBS_BITS) as usize]
            .iter()
            .fold(0, |mask, &t| mask | 1 << (bits - t));
        let mask = (1u32 << bits) - 1;
        let register = match seed & mask {
            0 => 1,
            s => s,
        };
        let period = f64::from(mask);
        Ok(Self {
            register,
            taps,
            bits,
            hold,
            held: 0,
            value: 0.0,
            mean: 1.0 / period,
        })
    }

    /// Bits per period, 2ⁿ − 1.
    #[must_use]
    pub fn period_bits(&self) -> u32 {
        (1u32 << self.bits) - 1
    }

    /// Samples per period, (2ⁿ − 1) · hold.
    #[must_use]
    pub fn period_samples(&self) -> u64 {
        u64::from(self.period_bits()) * u64::from(self.hold)
    }

    /// The next sample: ±1 minus the period mean 1/(2ⁿ − 1), a new bit every `hold` samples.
    pub fn next_sample(&mut self) -> f64 {
        if self.held == 0 {
            let out = self.register & 1;
            let feedback = (self.register & self.taps).count_ones() & 1;
            self.register = (self.register >> 1) | (feedback << (self.bits - 1));
            self.value = if out == 1 { 1.0 } else { -1.0 } - self.mean;
        }
        self.held = (self.held + 1) % self.hold;
        self.value
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every register has the full period 2ⁿ − 1 (brute force over the whole period), and
    /// the sequence is zero-mean with the two-valued autocorrelation of an m-sequence.
    #[test]
    fn every_register_is_maximal_and_zero_mean() {
        for bits in MIN_PRBS_BITS..=MAX_PRBS_BITS {
            let mut p = Prbs::new(bits, 1, 1).unwrap();
            let start = p.register;
            let period = p.period_bits();
            let mut sum = 0.0;
            for i in 1..=period {
                sum += p.next_sample();
                if i < period {
                    assert_ne!(p.register, start, "{bits} bits: period {i} < {period}");
                }
            }
            assert_eq!(p.register, start, "{bits} bits");
            assert!(
                sum.abs() < 1e-9 * f64::from(period),
                "{bits} bits: sum {sum}"
            );
        }
        // Autocorrelation of the ±1 sequence: L at lag 0, −1 at every other lag.
        let mut p = Prbs::new(7, 1, 5).unwrap();
        let s: Vec<f64> = (0..127).map(|_| p.next_sample() + p.mean).collect();
        for lag in 0..127 {
            let r: f64 = (0..127).map(|i| s[i] * s[(i + lag) % 127]).sum();
            assert_eq!(r, if lag == 0 { 127.0 } else { -1.0 }, "lag {lag}");
        }
    }

    #[test]
    fn holds_each_bit_and_rejects_bad_settings() {
        let mut p = Prbs::new(5, 3, 9).unwrap();
        let s: Vec<f64> = (0..31 * 3).map(|_| p.next_sample()).collect();
        for chunk in s.chunks(3) {
            assert!(chunk[0] == chunk[1] && chunk[1] == chunk[2]);
        }
        assert_eq!(p.period_samples(), 93);
        assert_eq!(Prbs::new(1, 1, 1).unwrap_err().name, "bits");
        assert_eq!(Prbs::new(21, 1, 1).unwrap_err().name, "bits");
        assert_eq!(Prbs::new(8, 0, 1).unwrap_err().name, "hold");
        // A zero seed is not the stuck all-zero state.
        assert_eq!(Prbs::new(8, 1, 256).unwrap().register, 1);
    }
}
