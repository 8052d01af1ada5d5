//! Per-case timings of the continuous time-optimal planner against `rsruckig`, for
//! `scripts/bench-otg-vs-ruckig.py` (which adds Ruckig C++ through its Python wheel).
//!
//! ```text
//! cargo run --release -p ferrocam --example otg_timing -- cases N        # the N cases, one per line
//! cargo run --release -p ferrocam --example otg_timing -- time N ROUNDS  # ns per case and planner
//! cargo run --release -p ferrocam --example otg_timing -- count N WHICH  # for callgrind
//! ```
//!
//! The cases are the first N of the oracle test's seeded random set
//! (`tests/common/otg_cases.rs`): kinematic axis J = G = 1, asymmetric speed and
//! acceleration limits, one jerk limit, any start within the limits.
//!
//! `cases` prints per line: v_max v_min a_max a_min j_max p0 v0 a0 pf vf, then the
//! durations of ferrocam and rsruckig, all with the shortest round-trip digits.
//! `time` plans the N cases once with ferrocam, then once with rsruckig, and prints per
//! round one line `ferrocam` and one `rsruckig` with the N timings in ns (each the time
//! between two `Instant::now()` around one call, as Ruckig's `calculation_duration`).
//! `count` plans the N cases once with `ferrocam`, `rsruckig` or `none` (only building
//! the cases), so that the difference of two callgrind totals is the planner's cost.

use std::hint::black_box;
use std::time::Instant;

use ferrocam::otg::ContinuousTrajectory;
use rsruckig::prelude::*;

#[path = "../tests/common/otg_cases.rs"]
mod otg_cases;

fn cases(n: usize) -> Vec<otg_cases::Case> {
    let mut rng = otg_cases::Rng(0x005E_ED0F_0076);
    (0..n).map(|_| otg_cases::case(&mut rng)).collect()
}

fn ferrocam_duration(c: &otg_cases::Case) -> f64 {
    ContinuousTrajectory::new(
        black_box(&c.axis),
        black_box(&c.start),
        black_box(&c.target),
    )
    .map_or(f64::NAN, |t| t.duration())
}

const USAGE: &str = "usage: otg_timing cases N | time N ROUNDS | count N ferrocam|rsruckig|none";

/// Prints the usage and exits with status 2.
fn usage() -> ! {
    eprintln!("{USAGE}");
    std::process::exit(2)
}

fn main() {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let number = |i: usize| -> usize {
        args.get(i)
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| usage())
    };
    let mode = args.first().map(String::as_str).unwrap_or("");
    let set = cases(number(1));
    let inputs: Vec<_> = set.iter().map(otg_cases::ruckig_input).collect();
    let mut otg = Ruckig::<1, ThrowErrorHandler>::new(None, 1e-3);
    let mut traj = Trajectory::new(None);
    match mode {
        "cases" => {
            for c in &set {
                let l = c.axis.limits();
                let (s, t) = (c.start, c.target);
                println!(
                    "{:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?}",
                    l.speed_max,
                    l.speed_min,
                    l.torque_max,
                    l.torque_min,
                    l.torque_rate_max,
                    s.position,
                    s.speed,
                    s.torque,
                    t.position,
                    t.speed,
                    ferrocam_duration(c),
                    otg_cases::ruckig_duration(c)
                );
            }
        }
        "time" => {
            let rounds = number(2);
            let (mut ours, mut theirs) = (vec![0u64; set.len()], vec![0u64; set.len()]);
            // One untimed pass first: page faults and cold caches of a fresh process.
            for (c, input) in set.iter().zip(&inputs) {
                black_box(ferrocam_duration(c));
                let _ = black_box(otg.calculate(input, &mut traj));
            }
            for _ in 0..rounds {
                for (c, time) in set.iter().zip(&mut ours) {
                    let start = Instant::now();
                    black_box(ferrocam_duration(c));
                    *time = start.elapsed().as_nanos() as u64;
                }
                for (input, time) in inputs.iter().zip(&mut theirs) {
                    let start = Instant::now();
                    let _ = black_box(otg.calculate(black_box(input), &mut traj));
                    *time = start.elapsed().as_nanos() as u64;
                }
                for (name, times) in [("ferrocam", &ours), ("rsruckig", &theirs)] {
                    let line: Vec<String> = times.iter().map(u64::to_string).collect();
                    println!("{name} {}", line.join(" "));
                }
            }
        }
        "count" => {
            let mut sum = 0.0;
            match args.get(2).map(String::as_str) {
                Some("ferrocam") => set.iter().for_each(|c| sum += ferrocam_duration(c)),
                Some("rsruckig") => {
                    for input in &inputs {
                        let _ = otg.calculate(black_box(input), &mut traj);
                        sum += traj.get_duration();
                    }
                }
                Some("none") => {}
                _ => usage(),
            }
            println!("{sum}");
        }
        _ => usage(),
    }
}
