//! What every CLI test file needs: a scratch directory and a run of the built binary.
// Each test file is its own crate and uses only some of these.
#![allow(dead_code)]

pub mod fuzz;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// A fresh directory `<suite>-<test>` under cargo's test tmpdir holding `files`
/// (name, content); unique per test so that the test binaries can run in parallel.
pub fn scratch(suite: &str, test: &str, files: &[(&str, &str)]) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("{suite}-{test}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for (name, content) in files {
        std::fs::write(dir.join(name), content).unwrap();
    }
    dir
}

/// Runs `ferrocam <args>` in `dir`.
pub fn ferrocam(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ferrocam"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

/// Runs `ferrocam <args>` in `dir` and returns stderr after checking the exit code is 1 (an
/// error, not a panic, which exits with 101).
pub fn fails(dir: &Path, args: &[&str]) -> String {
    let out = ferrocam(dir, args);
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(1), "stderr: {stderr}");
    assert!(!stderr.contains("panicked"), "{stderr}");
    stderr
}

/// The JSON object a successful run printed (the run's stderr shown if it failed).
pub fn json_of(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}
