//! Speed of ARX identification (targets: LS of order 30 on 20 000 samples ≤ 10 ms; the
//! whole plan of Bäckström (2014) §3.2 — LS of orders 1–4 and 30, IV of orders 1–3 with
//! order-30 instruments, every model validated on two sets of 20 000 — ≤ 100 ms).
//!
//! `cargo bench -p ferrocam --bench identify`; `scripts/identify-vs-numpy.sh` runs it
//! beside `numpy.linalg.lstsq` on the same regression (`scripts/lstsq_numpy.py` builds the
//! same data with the same generator).

use divan::{Bencher, black_box};
use ferrocam::identify::arx::{IoData, instrument, instrumental_variables, least_squares};
use ferrocam::identify::validate::validate;

fn main() {
    divan::main();
}

const N: usize = 20_000;
const H: f64 = 1e-4;

/// 64-bit LCG (Knuth's MMIX constants), the generator `scripts/lstsq_numpy.py` repeats.
struct Lcg(u64);

impl Lcg {
    fn next(&mut self) -> u64 {
        self.0 = self
            .0
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        self.0
    }
    /// Uniform in [−0.5, 0.5) from the top 53 bits.
    fn uniform(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64 - 0.5
    }
}

/// The order-2 model of eq. (4.10) driven by ±1 bits held 10 samples, with uniform
/// equation noise of 0.01.
fn data(seed: u64) -> (Vec<f64>, Vec<f64>) {
    let mut rng = Lcg(seed);
    let mut u = vec![0.0; N];
    let mut bit = 1.0;
    for (k, v) in u.iter_mut().enumerate() {
        if k % 10 == 0 {
            bit = if rng.next() >> 63 == 1 { 1.0 } else { -1.0 };
        }
        *v = bit;
    }
    let mut y = vec![0.0; N];
    for k in 1..N - 1 {
        y[k + 1] = 1.4453 * y[k] - 0.4596 * y[k - 1] + 0.1915 * u[k] - 0.1770 * u[k - 1]
            + 0.01 * rng.uniform();
    }
    (u, y)
}

#[divan::bench(sample_count = 30)]
fn least_squares_order_30(bencher: Bencher) {
    let (u, y) = data(1);
    let io = IoData::new(&u, &y).unwrap();
    bencher.bench_local(|| least_squares(black_box(&io), 30, H).unwrap());
}

#[divan::bench(sample_count = 10)]
fn thesis_plan(bencher: Bencher) {
    let sets: Vec<(Vec<f64>, Vec<f64>)> = (1..=4).map(data).collect();
    let io: Vec<IoData> = sets
        .iter()
        .map(|(u, y)| IoData::new(u, y).unwrap())
        .collect();
    bencher.bench_local(|| {
        let mut models = Vec::new();
        for order in [1, 2, 3, 4, 30] {
            models.push(least_squares(&io[0], order, H).unwrap().model);
        }
        let z = instrument(&models[4], &io[1]).unwrap();
        for order in [1, 2, 3] {
            models.push(instrumental_variables(&io[1], &z, order, H).unwrap().model);
        }
        for check in &io[2..] {
            for m in &models {
                black_box(validate(m, check).unwrap());
            }
        }
        for m in &models {
            black_box(m.transfer_function().d2c().ok());
        }
    });
}
