//! `ferrocam otg` end to end: the SPEC §5 cases, the CSV, a batch with bad lines.

mod common;

use std::path::{Path, PathBuf};
use std::process::Output;

use common::ferrocam;

fn scratch(test: &str) -> PathBuf {
    common::scratch("otg", test, &[])
}

fn json(out: &Output) -> serde_json::Value {
    common::json_of(out)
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
        // 1e9 rad at 2 rad/s would be 1.25e12 samples: refused before any allocation.
        (&["otg", "--to", "1e9"][..], "more than the 2000000 samples"),
        (
            &["otg", "--to", "1e9", "--mode", "continuous"][..],
            "more than the 2000000 samples",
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
    let t_ab = v["forward"]["time_optimal_s"].as_f64().unwrap();
    let worst = v["forward"]["worst_case_s"].as_f64().unwrap();
    // Worst case: J_max = J_r + 0.008867 kg·m² (SPEC §4), bang-bang at 42 N·m over 173.8°.
    let j_max = 0.0032 + 0.008867;
    let want = 2.0 * (173.8_f64.to_radians() * j_max / 42.0).sqrt();
    assert!((worst - want).abs() < 1e-4 * want, "{worst} vs {want}");
    assert!(t_ab < worst && t_ab > 0.5 * worst, "{t_ab} {worst}");
    // No gravity: time reversal makes both strokes equally fast.
    let t_ba = v["backward"]["time_optimal_s"].as_f64().unwrap();
    assert!((t_ba - t_ab).abs() < 1e-9);
    // SPEC §4: the cheb7 optimum at t_AB = 73.75 ms peaks at 21.113 N·m.
    let cheb7 = v["forward"]["cheb7_peak_torque_nm"].as_f64().unwrap();
    assert!((cheb7 - 21.113).abs() < 1e-3, "{cheb7}");
}

#[test]
fn jerk_limited_stroke_against_the_library() {
    use ferrocam::otg::VaryingJerkTrajectory;
    let dir = scratch("stroke-jerk");
    let v = json(&ferrocam(
        &dir,
        &["otg", "--stroke", "--torque-rate-limit", "21000", "--json"],
    ));
    let load = ferrocam::reference::load();
    let limits = ferrocam::reference::varying_jerk_limits();
    let lib = VaryingJerkTrajectory::new(&load, &limits, 0.0, load.stroke())
        .unwrap()
        .duration();
    let t_ab = v["forward"]["time_optimal_s"].as_f64().unwrap();
    // The same computation: equal up to the JSON round trip.
    assert!((t_ab - lib).abs() < 1e-12, "{t_ab} vs {lib}");
    // The worst-case plan's execution on the true model is reported.
    assert!(
        v["forward"]["worst_case_torque_rate_ratio"]
            .as_f64()
            .unwrap()
            > 0.0
    );
}

/// J(q) = 0.01·(2 + cos q) kg·m², T_l(q) = 1.5 sin q N·m as a 1° table (`theta_deg,
/// inertia_kgm2,load_torque_nm`).
fn pendulum_table(path: &Path) {
    let mut text = String::from("theta_deg,inertia_kgm2,load_torque_nm\n");
    for deg in -10..=100 {
        let q = f64::from(deg).to_radians();
        text += &format!("{deg},{},{}\n", 0.01 * (2.0 + q.cos()), 1.5 * q.sin());
    }
    std::fs::write(path, text).unwrap();
}

#[test]
fn config_load_for_the_single_case() {
    let dir = scratch("config-load");
    pendulum_table(&dir.join("pendulum.csv"));
    std::fs::write(
        dir.join("machine.toml"),
        "[cycle]\nstroke_deg = 90\n[axis]\npeak_torque = 10\n[load]\nkind = \"table\"\npath = \"pendulum.csv\"\n",
    )
    .unwrap();
    let v = json(&ferrocam(
        &dir,
        &[
            "otg",
            "machine.toml",
            "--to",
            "1",
            "--inertia",
            "0",
            "--speed-limit",
            "20",
            "--torque-rate-limit",
            "1000",
            "--json",
            "--out",
            "o",
        ],
    ));
    // tests/otg_varying.rs: the analytic pendulum takes 0.114824267 s; the spline of the 1°
    // table differs from it by ~1e-7 relative (natural end conditions), so 1e-5.
    let t = v["duration_s"].as_f64().unwrap();
    assert!((t - 0.114_824_267).abs() < 1e-5 * t, "{t}");
    assert!(v["max_violation"].as_f64().unwrap() <= 1e-9);
    assert!(v["final_error"].as_f64().unwrap() < 1e-9);
    assert!(dir.join("o/otg.csv").exists());
    // Without torque-rate limit: 0.103753028 s analytic (tests/otg_varying.rs), and the
    // trajectory on the config's 0.25 ms grid (`[axis] sample_time`) in the CSV and plots.
    let v = json(&ferrocam(
        &dir,
        &[
            "otg",
            "machine.toml",
            "--to",
            "1",
            "--inertia",
            "0",
            "--speed-limit",
            "20",
            "--json",
            "--out",
            "free",
        ],
    ));
    let t = v["duration_s"].as_f64().unwrap();
    assert!((t - 0.103_753_028).abs() < 1e-5 * t, "{t}");
    // ceil(0.103753 s / 0.25 ms) = 416 intervals.
    assert_eq!(v["samples"].as_u64(), Some(416));
    // Torques are ±10 N·m exactly; the speed stays below 20 rad/s (no cruise at 1 rad).
    assert!(v["max_violation"].as_f64().unwrap() <= 0.0);
    // The last sample is the goal at rest, holding T_l(1)/G (spline: the table's value).
    assert!(v["final_error"].as_f64().unwrap() < 1e-9);
    let csv = std::fs::read_to_string(dir.join("free/otg.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 417);
    assert!(dir.join("free/otg.svg").exists());
    // Sampled mode (jerk-limited, 0.4 ms samples): whole samples, ≥ the continuous
    // 0.114824 s and within one sample of it (ceil(0.114824 s / 0.4 ms) = 288 for the
    // analytic pendulum, tests/otg_varying_sampled.rs), at the goal at rest.
    let v = json(&ferrocam(
        &dir,
        &[
            "otg",
            "machine.toml",
            "--to",
            "1",
            "--inertia",
            "0",
            "--speed-limit",
            "20",
            "--torque-rate-limit",
            "1000",
            "--sample-time",
            "0.0004",
            "--mode",
            "sampled",
            "--json",
            "--out",
            "sampled",
        ],
    ));
    let t = v["duration_s"].as_f64().unwrap();
    assert!((0.114_82..0.114_83 + 4e-4).contains(&t), "{t}");
    assert_eq!(v["samples"].as_u64(), Some(288));
    assert!(v["max_violation"].as_f64().unwrap() <= 1e-9);
    assert!(v["final_error"].as_f64().unwrap() < 1e-9);
    let csv = std::fs::read_to_string(dir.join("sampled/otg.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 289);
    // Sampled without a torque-rate limit (1 ms samples): whole samples, at least the
    // no-jerk optimum 0.103753 s, and 105 samples as for the analytic pendulum
    // (tests/otg_varying_sampled.rs, `torque_rate_limits_up_to_none`), within the limits
    // and at the goal at rest.
    let v = json(&ferrocam(
        &dir,
        &[
            "otg",
            "machine.toml",
            "--to",
            "1",
            "--inertia",
            "0",
            "--speed-limit",
            "20",
            "--sample-time",
            "0.001",
            "--mode",
            "sampled",
            "--json",
            "--out",
            "sampled-free",
        ],
    ));
    let t = v["duration_s"].as_f64().unwrap();
    assert!(t >= 0.103_753_028, "{t}");
    assert_eq!(v["samples"].as_u64(), Some(105));
    assert!((t - 0.105).abs() < 1e-12, "{t}");
    assert!(v["max_violation"].as_f64().unwrap() <= 1e-9);
    assert!(v["final_error"].as_f64().unwrap() < 1e-9);
    let csv = std::fs::read_to_string(dir.join("sampled-free/otg.csv")).unwrap();
    assert_eq!(csv.lines().count(), 1 + 106);
    // Beyond the table (100°).
    let out = ferrocam(&dir, &["otg", "machine.toml", "--to", "2"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("machine.toml") && err.contains("leaves the load's domain"),
        "{err}"
    );
}

#[test]
fn batch_with_a_table_load() {
    let dir = scratch("batch-load");
    std::fs::create_dir_all(dir.join("tables")).unwrap();
    pendulum_table(&dir.join("tables/pendulum.csv"));
    let base =
        r#""limits": {"torque": 10, "speed": 20}, "inertia": 0, "gear": 1, "sample_time": 0.001"#;
    let table = r#""load": {"kind": "table", "path": "tables/pendulum.csv"}"#;
    let lines = [
        format!(r#"{{"start": {{"position": 0}}, "target": {{"position": 1}}, {base}, {table}}}"#),
        format!(
            r#"{{"start": {{"position": 0}}, "target": {{"position": 1}}, "limits": {{"torque_rate": 1000, "torque": 10, "speed": 20}}, "inertia": 0, "gear": 1, "sample_time": 0.001, {table}}}"#
        ),
        format!(r#"{{"start": {{"position": 0}}, "target": {{"position": 2}}, {base}, {table}}}"#),
        format!(
            r#"{{"start": {{"position": 0}}, "target": {{"position": 1}}, {base}, "load": {{"kind": "table", "path": "missing.csv"}}}}"#
        ),
        format!(
            r#"{{"start": {{"position": 0}}, "target": {{"position": 1}}, "limits": {{"torque": 1, "speed": 20}}, "inertia": 0, "gear": 1, "sample_time": 0.001, {table}}}"#
        ),
        format!(r#"{{"start": {{"position": 0}}, "target": {{"position": 1}}, {base}}}"#),
        format!(
            r#"{{"start": {{"position": 0}}, "target": {{"position": 1}}, {base}, "load": {{"kind": "constant", "inertia": 0.01}}}}"#
        ),
        format!(
            r#"{{"start": {{"position": 0}}, "target": {{"position": 1}}, "limits": {{"torque_rate": 1000, "torque": 10, "speed": 20}}, "inertia": 0, "gear": 1, "sample_time": 0.001, "mode": "sampled", {table}}}"#
        ),
        format!(
            r#"{{"start": {{"position": 0}}, "target": {{"position": 1}}, {base}, "mode": "sampled", {table}}}"#
        ),
    ];
    std::fs::write(dir.join("cases.jsonl"), lines.join("\n")).unwrap();
    // Run from elsewhere: the table path is relative to the batch file.
    let out = ferrocam(&dir.join("tables"), &["otg", "--batch", "../cases.jsonl"]);
    assert!(out.status.success());
    let r: Vec<serde_json::Value> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(r.len(), 9, "{r:?}");
    // Sampled at 1 ms: ceil(0.114824267 s / 1 ms) = 115 samples (tests/otg_varying_sampled.rs).
    assert_eq!(r[7]["samples"].as_u64(), Some(115), "{:?}", r[7]);
    assert!(r[7]["final_error"].as_f64().unwrap() < 1e-9);
    assert!(r[7]["max_violation"].as_f64().unwrap() <= 1e-9);
    // Sampled at 1 ms without a torque-rate limit: 105 samples as for the analytic
    // pendulum (tests/otg_varying_sampled.rs, `torque_rate_limits_up_to_none`).
    assert_eq!(r[8]["samples"].as_u64(), Some(105), "{:?}", r[8]);
    assert!(r[8]["final_error"].as_f64().unwrap() < 1e-9);
    assert!(r[8]["max_violation"].as_f64().unwrap() <= 1e-9);
    let t = r[0]["duration_s"].as_f64().unwrap();
    assert!((t - 0.103_753_028).abs() < 1e-5 * t, "{t}");
    let t = r[1]["duration_s"].as_f64().unwrap();
    assert!((t - 0.114_824_267).abs() < 1e-5 * t, "{t}");
    assert!(r[1]["final_error"].as_f64().unwrap() < 1e-9);
    for (i, needle) in [
        (2, "leaves the load's domain"),
        (3, "missing.csv"),
        (4, "holding torque"),
        // No load and no constant inertia: nothing to move.
        (5, "the total inertia is 0 kg·m²"),
    ] {
        assert_eq!(r[i]["ok"], false, "{i}");
        let error = r[i]["error"].as_str().unwrap();
        assert!(error.contains(needle), "{i}: {error}");
    }
    // Constant J = 0.01 kg·m², 10 N·m, 20 rad/s over 1 rad: accelerate to 20 rad/s in
    // 0.02 s (0.2 rad), cruise 0.6 rad in 0.03 s, brake 0.02 s: 0.07 s.
    let t = r[6]["duration_s"].as_f64().unwrap();
    assert!((t - 0.07).abs() < 1e-9, "{t}");
}

/// A continuous batch line is answered whatever its duration (only a trajectory file has a
/// size limit): 1e4 rad at 0.8 rad/s is a 12 500 s move, 12.5 million samples at 1 ms.
#[test]
fn batch_answers_a_long_continuous_move() {
    let dir = scratch("batch-long");
    let line = r#"{"start": {"position": 0}, "target": {"position": 10000}, "limits": {"torque_rate": 100, "torque": 0.5, "speed": 0.8}, "inertia": 0.1, "gear": 33, "sample_time": 0.001, "mode": "continuous"}"#;
    std::fs::write(dir.join("long.jsonl"), format!("\u{feff}{line}\r\n")).unwrap();
    let out = ferrocam(&dir, &["otg", "--batch", "long.jsonl"]);
    assert!(out.status.success());
    let r: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(r["ok"], true, "{r}");
    // All limits reached: T = d/v + v/a + a/j with a = 165 rad/s², j = 33 000 rad/s³.
    let want = 10_000.0 / 0.8 + 0.8 / 165.0 + 165.0 / 33_000.0;
    let t = r["duration_s"].as_f64().unwrap();
    assert!((t - want).abs() < 1e-9 * want, "{t} vs {want}");
    assert_eq!(r["samples"].as_u64(), Some(12_500_010));
    assert!(r["final_error"].as_f64().unwrap() < 1e-9);
}

/// A slow torque-rate limit against the vertical slider-crank (100 N·m/s, 42 N·m, 1 rad):
/// the varying planner's search stops at its work bound, and the line is answered with
/// ok = false and an error that names the bound and what to change, the next line planned.
#[test]
fn batch_answers_a_search_that_exhausts_its_work_bound() {
    let dir = scratch("batch-work");
    let slow = r#"{"start": {"position": 0, "velocity": 0}, "target": {"position": 1, "velocity": 0}, "limits": {"torque_rate": 100, "torque": 42, "speed": 2}, "inertia": 0.0032, "gear": 1, "sample_time": 0.0004, "mode": "sampled", "load": {"kind": "slider-crank", "gravity": [-9.81, 0]}}"#;
    let fine = r#"{"start": {"position": 0}, "target": {"position": 0.05}, "limits": {"torque_rate": 1000, "torque": 0.5, "speed": 2}, "inertia": 0.1, "gear": 33, "sample_time": 0.0004}"#;
    std::fs::write(dir.join("b.jsonl"), format!("{slow}\n{fine}\n")).unwrap();
    let out = ferrocam(&dir, &["otg", "--batch", "b.jsonl"]);
    let text = String::from_utf8(out.stdout).unwrap();
    let lines: Vec<serde_json::Value> = text
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines.len(), 2, "{text}");
    assert_eq!(lines[0]["ok"], false, "{}", lines[0]);
    let error = lines[0]["error"].as_str().unwrap();
    let bound = format!("{} load evaluations", ferrocam::otg::VARYING_WORK);
    assert!(error.starts_with("b.jsonl:1: "), "{error}");
    assert!(error.contains(&bound), "{error}");
    assert!(error.contains("raise the torque-rate limit"), "{error}");
    assert_eq!(lines[1]["ok"], true, "{}", lines[1]);
}

/// A load table may have zero inertia at points (a linkage at a dead centre); only the total
/// with the constant inertia must stay > 0, and where it does not the position is named.
#[test]
fn zero_load_inertia_in_a_table() {
    let dir = scratch("zero-inertia");
    let mut text = String::from("theta_deg,inertia_kgm2\n");
    for deg in 0..=100 {
        let q = f64::from(deg).to_radians();
        text += &format!("{deg},{}\n", 0.01 * (1.0 - q.cos()));
    }
    std::fs::write(dir.join("zero.csv"), text).unwrap();
    let config = "[cycle]\nstroke_deg = 90\n[axis]\npeak_torque = 10\n[load]\nkind = \"table\"\npath = \"zero.csv\"\n";
    std::fs::write(dir.join("zero.toml"), config).unwrap();
    // J_l(0) = 0: with the rotor (constant part 0.001 kg·m²) the move is planned.
    let v = json(&ferrocam(
        &dir,
        &[
            "otg",
            "zero.toml",
            "--to",
            "1",
            "--inertia",
            "0.001",
            "--json",
            "--out",
            "o",
        ],
    ));
    assert_eq!(v["ok"], true);
    assert!(v["final_error"].as_f64().unwrap() < 1e-9);
    // Without it the total inertia is 0 at the start: refused, naming the position.
    let out = ferrocam(&dir, &["otg", "zero.toml", "--to", "1", "--inertia", "0"]);
    assert!(!out.status.success());
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("zero.toml") && err.contains("at theta = 0 rad the total inertia"),
        "{err}"
    );
}
