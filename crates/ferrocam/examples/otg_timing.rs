//! Per-case timings of the continuous time-optimal planners against `rsruckig`, for
//! `scripts/bench-otg-vs-ruckig.py` (which adds Ruckig C++ through its Python wheel).
//!
//! ```text
//! cargo run --release -p ferrocam --example otg_timing -- [--dofs D] cases N        # the N cases, one per line
//! cargo run --release -p ferrocam --example otg_timing -- [--dofs D] time N ROUNDS  # ns per case and planner
//! cargo run --release -p ferrocam --example otg_timing -- [--dofs D] count N WHICH  # for callgrind
//! ```
//!
//! With `--dofs 1` (the default) the cases are the first N of the one-axis oracle test's
//! seeded random set (`tests/common/otg_cases.rs`): kinematic axis J = G = 1, asymmetric
//! speed and acceleration limits, one jerk limit, any start within the limits; ferrocam's
//! planner is `ContinuousTrajectory::new`. With `--dofs 3` they are the first N 3-DoF
//! cases of the time-synchronisation oracle test (`tests/otg_multi.rs`, three such axes
//! each), ferrocam's planner is `plan_multi` with `Sync::Time` (as the benchmark
//! `multi/time_sync_3dof`) and rsruckig's `calculate` has 3 DoF and
//! `Synchronization::Time`.
//!
//! `cases` prints per line, for each axis in turn: v_max v_min a_max a_min j_max p0 v0 a0
//! pf vf; then the durations of ferrocam and rsruckig, all with the shortest round-trip
//! digits. `time` plans the N cases once with ferrocam, then once with rsruckig, and
//! prints per round one line `ferrocam` and one `rsruckig` with the N timings in ns (each
//! the time between two `Instant::now()` around one call, as Ruckig's
//! `calculation_duration`). `count` plans the N cases once with `ferrocam`, `rsruckig` or
//! `none` (only building the cases), so that the difference of two callgrind totals is the
//! planner's cost.

use std::hint::black_box;
use std::time::Instant;

use ferrocam::load::ConstantLoad;
use ferrocam::otg::{ContinuousTrajectory, Input, Mode, Sync, plan_multi};
use rsruckig::prelude::*;

#[path = "../tests/common/otg_cases.rs"]
mod otg_cases;

const USAGE: &str =
    "usage: otg_timing [--dofs 1|3] cases N | time N ROUNDS | count N ferrocam|rsruckig|none";

/// Prints the usage and exits with status 2.
fn usage() -> ! {
    eprintln!("{USAGE}");
    std::process::exit(2)
}

/// The inputs of case `c` as the `cases` mode prints them, shortest round-trip digits.
fn fields(c: &otg_cases::Case) -> String {
    let l = c.axis.limits();
    let (s, t) = (c.start, c.target);
    format!(
        "{:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?} {:?}",
        l.speed_max,
        l.speed_min,
        l.torque_max,
        l.torque_min,
        l.torque_rate_max,
        s.position,
        s.speed,
        s.torque,
        t.position,
        t.speed
    )
}

/// rsruckig's duration [s] for `input` (NaN if it rejects it).
fn rsruckig_duration<const N: usize>(
    otg: &mut Ruckig<N, ThrowErrorHandler>,
    input: &InputParameter<N>,
    traj: &mut Trajectory<N>,
) -> f64 {
    otg.calculate(black_box(input), traj)
        .map_or(f64::NAN, |_| traj.get_duration())
}

/// Runs mode `args[0]` on the `n` cases: `line(i)` the inputs of case `i`, `ferrocam(i)`
/// and `rsruckig(i)` the two planners' durations [s] for it.
fn drive(
    args: &[String],
    n: usize,
    line: impl Fn(usize) -> String,
    mut ferrocam: impl FnMut(usize) -> f64,
    mut rsruckig: impl FnMut(usize) -> f64,
) {
    let number = |i: usize| -> usize {
        args.get(i)
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| usage())
    };
    match args[0].as_str() {
        "cases" => {
            for i in 0..n {
                println!("{} {:?} {:?}", line(i), ferrocam(i), rsruckig(i));
            }
        }
        "time" => {
            let rounds = number(2);
            let (mut ours, mut theirs) = (vec![0u64; n], vec![0u64; n]);
            // One untimed pass first: page faults and cold caches of a fresh process.
            for i in 0..n {
                black_box(ferrocam(i));
                black_box(rsruckig(i));
            }
            for _ in 0..rounds {
                for (i, time) in ours.iter_mut().enumerate() {
                    let start = Instant::now();
                    black_box(ferrocam(black_box(i)));
                    *time = start.elapsed().as_nanos() as u64;
                }
                for (i, time) in theirs.iter_mut().enumerate() {
                    let start = Instant::now();
                    black_box(rsruckig(black_box(i)));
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
                Some("ferrocam") => (0..n).for_each(|i| sum += ferrocam(i)),
                Some("rsruckig") => (0..n).for_each(|i| sum += rsruckig(i)),
                Some("none") => {}
                _ => usage(),
            }
            println!("{sum}");
        }
        _ => usage(),
    }
}

fn main() {
    let mut args: Vec<String> = std::env::args().skip(1).collect();
    let mut dofs = 1;
    if args.first().map(String::as_str) == Some("--dofs") {
        dofs = args
            .get(1)
            .and_then(|s| s.parse().ok())
            .unwrap_or_else(|| usage());
        args.drain(..2);
    }
    let n: usize = args
        .get(1)
        .and_then(|s| s.parse().ok())
        .unwrap_or_else(|| usage());
    match dofs {
        1 => {
            let mut rng = otg_cases::Rng(0x005E_ED0F_0076);
            let set: Vec<_> = (0..n).map(|_| otg_cases::case(&mut rng)).collect();
            let inputs: Vec<_> = set.iter().map(otg_cases::ruckig_input).collect();
            let mut otg = Ruckig::<1, ThrowErrorHandler>::new(None, 1e-3);
            let mut traj = Trajectory::new(None);
            drive(
                &args,
                n,
                |i| fields(&set[i]),
                |i| {
                    let c = &set[i];
                    ContinuousTrajectory::new(
                        black_box(&c.axis),
                        black_box(&c.start),
                        black_box(&c.target),
                    )
                    .map_or(f64::NAN, |t| t.duration())
                },
                |i| rsruckig_duration(&mut otg, &inputs[i], &mut traj),
            );
        }
        3 => {
            let set = otg_cases::time_sync_cases(n);
            let axes: Vec<[Input<ConstantLoad>; 3]> = set
                .iter()
                .map(|c| c.each_ref().map(|c| otg_cases::input(c, Mode::Continuous)))
                .collect();
            let inputs: Vec<_> = set
                .iter()
                .map(|c| otg_cases::ruckig_input_dofs(c.each_ref(), Synchronization::Time))
                .collect();
            let mut otg = Ruckig::<3, ThrowErrorHandler>::new(None, 1e-3);
            let mut traj = Trajectory::new(None);
            drive(
                &args,
                n,
                |i| set[i].each_ref().map(fields).join(" "),
                |i| plan_multi(black_box(&axes[i]), Sync::Time).map_or(f64::NAN, |m| m.duration()),
                |i| rsruckig_duration(&mut otg, &inputs[i], &mut traj),
            );
        }
        _ => usage(),
    }
}
