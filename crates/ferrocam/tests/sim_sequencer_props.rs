//! Property tests of the cycle sequencer over random cycle times: exactly one phase flag per
//! sample, phase lengths as the times say, x_est one contiguous interval that rises one
//! window before x_BA and falls in the rest in A, the reference continuous at the joins.

use ferrocam::machine::CycleTimes;
use ferrocam::profile::{Chebyshev, Direction, Phase};
use ferrocam::sim::{EstimationTiming, Sequencer};
use proptest::prelude::*;

const TS: f64 = 0.25e-3;

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]

    #[test]
    fn phases_and_estimation_interval(
        ab in 40u32..400, b in 60u32..400, ba in 40u32..400, a in 0u32..400,
        slowdown in 1u32..6, window in 10u32..60, error_samples in 0u64..300,
    ) {
        let window = window.min(b);
        let times = CycleTimes {
            stroke: 3.0,
            t_ab: f64::from(ab) * TS,
            t_b: f64::from(b) * TS,
            t_ba: f64::from(ba) * TS,
            t_a: f64::from(a) * TS,
        };
        let est = EstimationTiming {
            cycle: 2,
            slowdown: f64::from(slowdown),
            window,
            settle_tolerance: 1e-3,
            max_settle_samples: 10_000,
        };
        let mut seq = Sequencer::new(times, TS, Some(est)).unwrap();
        let (f, r) = (Chebyshev::cheb5(Direction::Forward), Chebyshev::cheb5(Direction::Backward));
        let mut ticks = Vec::new();
        // The caller reports a large error for the first `error_samples` samples of the rest
        // in A of cycle 2, then none.
        let mut in_rest_a = 0u64;
        let mut error = 0.0;
        while seq.upcoming_cycle() <= 3 {
            let t = seq.tick(&f, &r, error);
            if t.cycle == 2 && t.phase == Phase::RestA {
                in_rest_a += 1;
            }
            error = if t.cycle == 2 && t.phase == Phase::RestA && in_rest_a <= error_samples { 1.0 } else { 0.0 };
            ticks.push(t);
        }
        for t in &ticks {
            let fl = t.flags;
            prop_assert_eq!([fl.forward, fl.rest_b, fl.backward, fl.rest_a].iter().filter(|x| **x).count(), 1);
            prop_assert!(!fl.estimation || t.cycle == 2);
        }
        let count = |c: u32, p: Phase| ticks.iter().filter(|t| t.cycle == c && t.phase == p).count() as u32;
        for c in [1, 3] {
            prop_assert_eq!(count(c, Phase::Forward), ab);
            prop_assert_eq!(count(c, Phase::RestB), b);
            prop_assert_eq!(count(c, Phase::Backward), ba);
            prop_assert_eq!(count(c, Phase::RestA), a);
        }
        prop_assert_eq!(count(2, Phase::Backward), ba * slowdown);
        let est_idx: Vec<usize> = ticks.iter().enumerate().filter(|(_, t)| t.flags.estimation).map(|(i, _)| i).collect();
        prop_assert!(!est_idx.is_empty());
        prop_assert_eq!(est_idx.last().unwrap() - est_idx[0] + 1, est_idx.len());
        let first_ba = ticks.iter().position(|t| t.cycle == 2 && t.phase == Phase::Backward).unwrap();
        prop_assert_eq!(first_ba - est_idx[0], window as usize);
        // Falls after whole windows of the rest in A, the first clean one after the errors.
        let settle = est_idx.last().unwrap() - (first_ba + (ba * slowdown) as usize) + 1;
        prop_assert_eq!(settle % window as usize, 0);
        prop_assert!(settle as u64 > error_samples.saturating_sub(1));
        prop_assert!((settle as u64) <= error_samples + 2 * u64::from(window));
        // The full rest in A follows the fall of x_est (at least the sample at which it
        // fell, for t_A = 0).
        let after = ticks.iter().filter(|t| t.cycle == 2 && t.phase == Phase::RestA && !t.flags.estimation).count();
        prop_assert_eq!(after as u32, a.max(1));
        // The reference is continuous, also where phases join (cheb5 is at rest at its
        // ends): no step exceeds the peak speed (15/8) Δθ/T times t_s.
        let max_step = 1.875 * 3.0 / f64::from(ab.min(ba)) * (1.0 + 1e-9);
        for w in ticks.windows(2) {
            prop_assert!((w[1].setpoint.position - w[0].setpoint.position).abs() <= max_step, "{:?}", w);
        }
    }
}
