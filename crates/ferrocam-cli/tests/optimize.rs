//! `ferrocam optimize` end to end: the JSON record, the cam table against the one-mass
//! model, the output files, and bad settings.

mod common;

use std::path::{Path, PathBuf};
use std::process::Output;

use common::ferrocam;

use ferrocam::load::Load;

fn scratch(test: &str) -> PathBuf {
    common::scratch("optimize", test, &[])
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

const FIELDS: [&str; 9] = [
    "coefficients",
    "degree",
    "free_coefficients",
    "iterations",
    "peak_after",
    "peak_before",
    "rms_after",
    "rms_before",
    "solve_time_s",
];

#[test]
fn json_has_exactly_the_documented_fields_and_the_spec_figures() {
    let dir = scratch("json");
    let out = ferrocam(&dir, &["optimize", "--json", "--out", "out"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let value: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let top: Vec<&String> = value.as_object().unwrap().keys().collect();
    // The movements and the warnings (cheb5's backward peak exceeds the drive's 42 N·m).
    assert_eq!(top, ["backward", "forward", "warnings"]);
    assert_eq!(
        value["warnings"].as_array().map(Vec::len),
        Some(1),
        "{value}"
    );
    for movement in ["forward", "backward"] {
        let record = value[movement].as_object().unwrap();
        let mut keys: Vec<&str> = record.keys().map(String::as_str).collect();
        keys.sort_unstable();
        assert_eq!(keys, FIELDS, "{movement}");
        assert_eq!(record["degree"], 7);
        assert_eq!(record["coefficients"].as_array().unwrap().len(), 8);
    }
    let f = &value["forward"];
    let num = |v: &serde_json::Value| v.as_f64().unwrap();
    // SPEC §4 gives the torques to 3 decimals (±5e-4 N·m) and p6, p7 to 8 (±5e-9).
    assert!((num(&f["rms_before"]) - 21.299).abs() < 5e-4);
    assert!((num(&f["peak_before"]) - 38.099).abs() < 5e-4);
    assert!((num(&f["rms_after"]) - 13.398).abs() < 5e-4);
    assert!((num(&f["peak_after"]) - 21.113).abs() < 5e-4);
    let free = f["free_coefficients"].as_array().unwrap();
    assert!((num(&free[0]) + 0.00136028).abs() < 5e-9);
    assert!((num(&free[1]) - 0.01042414).abs() < 5e-9);
    // Without load torque the backward optimum is the forward one mirrored (SPEC §2).
    let back = value["backward"]["free_coefficients"].as_array().unwrap();
    assert!((num(&back[0]) - num(&free[0])).abs() < 1e-9);
    assert!((num(&back[1]) + num(&free[1])).abs() < 1e-9);
    for file in [
        "cam_forward.csv",
        "cam_backward.csv",
        "optimize_forward.svg",
        "optimize_forward.png",
        "optimize_backward.svg",
        "optimize_backward.png",
    ] {
        assert!(dir.join("out").join(file).is_file(), "{file}");
    }
}

#[test]
fn one_direction_gives_one_record() {
    let dir = scratch("one_direction");
    let out = ferrocam(
        &dir,
        &[
            "optimize",
            "--direction",
            "backward",
            "--json",
            "--degree",
            "6",
        ],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let value: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let keys: Vec<&String> = value.as_object().unwrap().keys().collect();
    assert_eq!(keys, ["backward", "warnings"]);
    assert_eq!(
        value["backward"]["free_coefficients"]
            .as_array()
            .unwrap()
            .len(),
        1
    );
    assert!(dir.join("ferrocam-out/cam_backward.csv").is_file());
    assert!(!dir.join("ferrocam-out/cam_forward.csv").exists());
}

/// The cam table is the optimized forward movement at t_s = 0.25 ms, and its torque column
/// is the one-mass model T = (J_r + J_l) θ̈ + ½ J_l' θ̇² (eq. 9) of its own θ, θ̇, θ̈.
#[test]
fn the_cam_table_obeys_the_one_mass_model() {
    let dir = scratch("cam");
    let out = ferrocam(&dir, &["optimize", "--direction", "forward", "--out", "."]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = std::fs::read_to_string(dir.join("cam_forward.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("t_s,theta_rad,omega_rad_s,alpha_rad_s2,torque_nm")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    // 73.75 ms / 0.25 ms = 295 steps, both ends included.
    assert_eq!(rows.len(), 296);
    let load = ferrocam::reference::load();
    let last = &rows[295];
    assert!((last[0] - 0.07375).abs() < 1e-15);
    assert!((last[1] - ferrocam::reference::STROKE).abs() < 1e-12);
    let mut sum_sq = 0.0;
    for (k, row) in rows.iter().enumerate() {
        assert!((row[0] - k as f64 * 0.25e-3).abs() < 1e-15);
        let (j, dj) = load.inertia(row[1]);
        let model = (0.0032 + j) * row[3] + 0.5 * dj * row[2] * row[2];
        // The library evaluates J through a Chebyshev fit accurate to ~1e-13 relative;
        // torques are ~20 N·m, so 1e-9 N·m leaves room for rounding only.
        assert!(
            (row[4] - model).abs() < 1e-9,
            "row {k}: {} vs {model}",
            row[4]
        );
        if k > 0 {
            assert!(row[1] >= rows[k - 1][1], "θ decreases at row {k}");
        }
        let weight = if k == 0 || k == 295 { 0.5 } else { 1.0 };
        sum_sq += weight * row[4] * row[4];
    }
    // Trapezoidal RMS over the table: the torque is smooth and periodic-like with zero
    // ends, so 295 intervals give T_RMS to far better than the 3 decimals of SPEC §4.
    let rms = (sum_sq / 295.0).sqrt();
    assert!((rms - 13.398).abs() < 5e-4, "{rms}");
}

#[test]
fn degree_below_five_is_rejected() {
    let dir = scratch("degree");
    let out = ferrocam(&dir, &["optimize", "--degree", "4"]);
    assert_eq!(out.status.code(), Some(1));
    let err = stderr(&out);
    assert!(
        err.contains("--degree") && err.contains("between 5 and") && err.contains("got 4"),
        "{err}"
    );
    std::fs::write(dir.join("c.toml"), "[optimize]\ndegree = 3\n").unwrap();
    let out = ferrocam(&dir, &["optimize", "c.toml"]);
    assert_eq!(out.status.code(), Some(1));
    let err = stderr(&out);
    assert!(
        err.contains("c.toml: [optimize] degree") && err.contains("got 3"),
        "{err}"
    );
    std::fs::write(dir.join("d.toml"), "[optimize]\ndirection = \"sideways\"\n").unwrap();
    let err = stderr(&ferrocam(&dir, &["optimize", "d.toml"]));
    assert!(err.contains("d.toml") && err.contains("sideways"), "{err}");
    assert!(!dir.join("ferrocam-out").exists());
}

#[test]
fn a_failing_run_leaves_no_file() {
    let dir = scratch("atomic");
    // Invalid input: nothing is created, not even the directory.
    std::fs::write(dir.join("bad.toml"), "[cycle]\nt_ab = -1.0\n").unwrap();
    let out = ferrocam(&dir, &["optimize", "bad.toml", "--out", "out"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(!dir.join("out").exists());
    // A directory in the way of the last file: the run fails naming it, and none of the
    // other files appears either, nor any temporary.
    std::fs::create_dir_all(dir.join("out/optimize_backward.png")).unwrap();
    let out = ferrocam(&dir, &["optimize", "--out", "out"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stderr(&out).contains("optimize_backward.png"),
        "{}",
        stderr(&out)
    );
    let left: Vec<_> = std::fs::read_dir(dir.join("out"))
        .unwrap()
        .map(|e| e.unwrap().file_name())
        .collect();
    assert_eq!(left, ["optimize_backward.png"]);
}

/// The example table (the reference sampled every 1°) gives the reference optimum: the
/// spline's error (≤ 2e-7 kg·m², tests/examples.rs) moves T_RMS by far less than 1e-3 N·m.
#[test]
fn the_table_example_gives_the_reference_optimum() {
    let dir = scratch("table_example");
    let config = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/table.toml");
    let config = config.to_str().unwrap();
    let out = ferrocam(
        &dir,
        &["optimize", config, "--direction", "forward", "--json"],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let value: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rms_after = value["forward"]["rms_after"].as_f64().unwrap();
    assert!((rms_after - 13.398).abs() < 1e-3, "{rms_after}");
}
