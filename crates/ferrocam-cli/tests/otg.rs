//! `ferrocam otg` end to end: the SPEC §5 cases, the CSV, a batch with bad lines.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn scratch(test: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!("otg-{test}"));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn ferrocam(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ferrocam"))
        .args(args)
        .current_dir(dir)
        .output()
        .unwrap()
}

fn json(out: &Output) -> serde_json::Value {
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn spec_5_cases_and_files() {
    let dir = scratch("spec");
    // SPEC §5: 0.05 rad in 106 samples (42.4 ms); continuous 42.12121 ms.
    let v = json(&ferrocam(
        &dir,
        &["otg", "--to", "0.05", "--json", "--out", "a"],
    ));
    assert_eq!(v["samples"], 106);
    assert!((v["duration_s"].as_f64().unwrap() - 0.0424).abs() < 1e-12);
    assert!(v["max_violation"].as_f64().unwrap() < 1e-9);
    let csv = std::fs::read_to_string(dir.join("a/otg.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 107);
    assert!(dir.join("a/otg.svg").exists() && dir.join("a/otg.png").exists());
    let v = json(&ferrocam(
        &dir,
        &[
            "otg",
            "--to",
            "0.05",
            "--mode",
            "continuous",
            "--json",
            "--out",
            "b",
        ],
    ));
    // 1e-9 relative: SPEC's closed form d/v + v/a + a/j.
    let t = 0.05 / 2.0 + 2.0 / 165.0 + 165.0 / 33_000.0;
    assert!((v["duration_s"].as_f64().unwrap() - t).abs() < 1e-9 * t);
}

#[test]
fn batch_goes_on_after_bad_lines() {
    let dir = scratch("batch");
    let lines = [
        r#"{"start": {"position": 0, "velocity": 0, "torque": 0}, "target": {"position": 0.03, "velocity": 0}, "limits": {"torque_rate": 100, "torque": 0.5, "speed": 2}, "inertia": 0.1, "gear": 33, "sample_time": 0.0004, "mode": "sampled"}"#,
        "not json",
        r#"{"start": {"position": 0, "velocity": 3}, "target": {"position": 0.1}, "limits": {"torque_rate": 100, "torque": 0.5, "speed": 2}, "inertia": 0.1, "gear": 33, "sample_time": 0.0004}"#,
        r#"{"start": {"position": 0}, "target": {"position": 0.1}, "limits": {"torque_rate": 100, "torque": 0.5, "speed": 2, "speed_min": 1}, "inertia": 0.1, "gear": 33, "sample_time": 0.0004}"#,
        r#"{"start": {"position": 0}, "target": {"position": 0.1, "velocity": 1}, "limits": {"torque_rate": 100, "torque": 0.5, "speed": 2, "speed_min": -1}, "inertia": 0.1, "gear": 33, "sample_time": 0.0004, "mode": "continuous"}"#,
    ];
    std::fs::write(dir.join("cases.jsonl"), lines.join("\n")).unwrap();
    let out = ferrocam(&dir, &["otg", "--batch", "cases.jsonl"]);
    assert!(out.status.success());
    let results: Vec<serde_json::Value> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(results.len(), 5);
    assert_eq!(results[0]["ok"], true);
    assert_eq!(results[0]["samples"], 82);
    for (i, needle) in [
        (1, "cases.jsonl:2:"),
        (2, "start speed"),
        (3, "speed_min must be < 0"),
    ] {
        assert_eq!(results[i]["ok"], false);
        let error = results[i]["error"].as_str().unwrap();
        assert!(error.contains(needle), "{error}");
    }
    assert_eq!(results[4]["ok"], true);
    assert!(results[4]["final_error"].as_f64().unwrap() < 1e-9);
}

#[test]
fn bad_flags_name_the_value() {
    let dir = scratch("bad");
    for (args, needle) in [
        (
            &["otg", "--to", "0.1", "--sample-time", "-1"][..],
            "sample_time must be > 0 s",
        ),
        (
            &["otg", "--to", "0.1", "--from-speed", "2.5"][..],
            "start speed must be within",
        ),
        (
            &["otg", "--to", "0.1", "--to-speed", "-3"][..],
            "target speed must be within",
        ),
        (
            &["otg", "--to", "NaN"][..],
            "target position must be finite",
        ),
    ] {
        let out = ferrocam(&dir, args);
        assert!(!out.status.success());
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains(needle), "{args:?}: {err}");
    }
}

#[test]
fn stroke_of_the_reference_mechanism() {
    let dir = scratch("stroke");
    let v = json(&ferrocam(&dir, &["otg", "--stroke", "--json"]));
    let t_ab = v["t_ab_s"].as_f64().unwrap();
    let worst = v["t_ab_worst_case_s"].as_f64().unwrap();
    // Worst case: J_max = J_r + 0.008867 kg·m² (SPEC §4), bang-bang at 42 N·m over 173.8°.
    let j_max = 0.0032 + 0.008867;
    let want = 2.0 * (173.8_f64.to_radians() * j_max / 42.0).sqrt();
    assert!((worst - want).abs() < 1e-4 * want, "{worst} vs {want}");
    assert!(t_ab < worst && t_ab > 0.5 * worst, "{t_ab} {worst}");
    // No gravity: time reversal makes both strokes equally fast.
    assert!((v["t_ba_s"].as_f64().unwrap() - t_ab).abs() < 1e-9);
}
