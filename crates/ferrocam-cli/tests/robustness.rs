//! Generated bad and extreme inputs for every command and file format (see
//! `common/fuzz.rs`): no panic, no abort, no hang, a result or one clear error, no NaN
//! reported with exit 0, no temporary left behind.
//!
//! The default run is sized for CI (a few dozen cases, seconds in a debug build). The long
//! campaign counts the outcomes per class over thousands of cases:
//!
//! ```sh
//! cargo build --release -p ferrocam-cli
//! FERROCAM_BIN=target/release/ferrocam FERROCAM_FUZZ_CASES=3000 \
//!     cargo test --release -p ferrocam-cli --test robustness -- --ignored --nocapture
//! ```

mod common;

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Duration;

use common::fuzz::{COMMANDS, case, judge};
use proptest::strategy::{Strategy, ValueTree};
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

/// The binary under test: `FERROCAM_BIN`, else the one cargo built for this test.
fn binary() -> PathBuf {
    std::env::var_os("FERROCAM_BIN").map_or_else(
        || PathBuf::from(env!("CARGO_BIN_EXE_ferrocam")),
        |p| std::fs::canonicalize(p).unwrap(),
    )
}

fn all_commands() -> Vec<usize> {
    (0..COMMANDS.len()).collect()
}

/// Wall time allowed per run: generous for a debug build on a shared machine; a release
/// build ends every case here in well under a second.
const LIMIT: Duration = Duration::from_secs(60);

#[test]
fn generated_inputs_end_in_a_result_or_a_clear_error() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("robustness-ci");
    let bin = binary();
    let config = Config {
        cases: 24,
        failure_persistence: None,
        // A fixed seed: the same cases on every run, so CI cannot flake on a new one.
        rng_algorithm: RngAlgorithm::ChaCha,
        ..Config::default()
    };
    let mut runner =
        TestRunner::new_with_rng(config, TestRng::deterministic_rng(RngAlgorithm::ChaCha));
    runner
        .run(&case(all_commands()), |c| {
            let verdict = judge(&bin, &dir, &c, LIMIT);
            proptest::prop_assert!(!verdict.is_defect(), "{verdict:?} for {:?}", c.args);
            Ok(())
        })
        .unwrap();
}

#[test]
#[ignore = "the long campaign; see the module docs for the command"]
fn campaign() {
    let cases: usize = std::env::var("FERROCAM_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(2000);
    let limit = Duration::from_secs(
        std::env::var("FERROCAM_FUZZ_LIMIT_S")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(10),
    );
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("robustness-campaign");
    let bin = binary();
    let mut runner = TestRunner::new_with_rng(
        Config::default(),
        TestRng::deterministic_rng(RngAlgorithm::ChaCha),
    );
    let strategy = case(all_commands());
    let mut counts: BTreeMap<(&str, &str), usize> = BTreeMap::new();
    let mut defects = Vec::new();
    for _ in 0..cases {
        let c = strategy.new_tree(&mut runner).unwrap().current();
        let verdict = judge(&bin, &dir, &c, limit);
        *counts
            .entry((c.args[0].as_str().to_owned().leak(), verdict.class()))
            .or_default() += 1;
        if verdict.is_defect() {
            defects.push(format!("{verdict:?} for {:?}", c.args));
        }
    }
    println!("{cases} cases with {}:", bin.display());
    for ((command, class), n) in &counts {
        println!("  {command:10} {class:20} {n}");
    }
    for d in defects.iter().take(40) {
        println!("DEFECT {d}");
    }
    assert!(defects.is_empty(), "{} defects", defects.len());
}
