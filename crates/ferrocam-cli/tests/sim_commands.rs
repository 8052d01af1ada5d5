//! `ferrocam simulate` and `ferrocam bode`: outputs, JSON fields, and bad input (exit code 1
//! with a message naming the config and the rule, never a panic).

mod common;

use std::path::{Path, PathBuf};

use common::{fails, ferrocam};

fn scratch(test: &str, files: &[(&str, &str)]) -> PathBuf {
    common::scratch("sim_commands", test, files)
}

fn succeeds(dir: &Path, args: &[&str]) -> String {
    let out = ferrocam(dir, args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "stderr: {stderr}");
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn bode_json_reproduces_the_reference_figures() {
    let dir = scratch("bode_json", &[]);
    let stdout = succeeds(&dir, &["bode", "--json", "--out", "out"]);
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    // SPEC §4 figures with the brief's tolerances.
    let bw = v["bandwidth_hz"].as_f64().unwrap();
    assert!((bw - 3.71).abs() <= 0.05, "{bw}");
    let dpr = v["dpr"].as_f64().unwrap();
    assert!((dpr - 0.057).abs() <= 0.003, "{dpr}");
    let candidates = v["candidates"].as_array().unwrap();
    let c80 = candidates
        .iter()
        .find(|c| c["window"] == 50)
        .expect("N = 50");
    assert!((c80["frequency_hz"].as_f64().unwrap() - 80.0).abs() < 1e-9);
    assert!((c80["g3_gain"].as_f64().unwrap() - 0.091).abs() <= 0.003);
    assert_eq!(c80["crosses_switching"], false);
    let c160 = candidates.iter().find(|c| c["window"] == 25).unwrap();
    assert_eq!(c160["crosses_switching"], true);
    assert!(c80["amplitude_for_dpr"].as_f64().unwrap() > 0.0);
    for file in ["bode.csv", "bode.svg", "bode.png"] {
        assert!(dir.join("out").join(file).exists(), "{file}");
    }
}

#[test]
fn simulate_writes_the_trace_and_reports_movements() {
    let dir = scratch("simulate", &[]);
    let stdout = succeeds(&dir, &["simulate", "--estimate", "--json", "--out", "out"]);
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let moves = v["movements"].as_array().unwrap();
    assert_eq!(moves.len(), 6);
    // Cycle 1 forward: cheb5 on the two-mass plant, within 3 % of the one-mass 21.299 N·m
    // (SPEC §4); cycle 2 backward is the slowed estimation movement (575 ms).
    let rms = moves[0]["rms_torque"].as_f64().unwrap();
    assert!((rms - 21.299).abs() < 0.03 * 21.299, "{rms}");
    assert!((moves[3]["duration_s"].as_f64().unwrap() - 0.575).abs() < 1e-9);
    assert_eq!(moves[1]["max_torque"].as_f64().unwrap(), 42.0);
    let csv = std::fs::read_to_string(dir.join("out/trace.csv")).unwrap();
    let mut lines = csv.lines();
    assert_eq!(
        lines.next().unwrap(),
        "t_s,theta_ref_rad,theta_rad,theta_load_rad,speed_rad_s,torque_nm,torque_inj_nm,x_ab,x_b,x_ba,x_a,x_est"
    );
    assert_eq!(lines.count(), v["samples"].as_u64().unwrap() as usize);
    assert!(csv.lines().any(|l| l.ends_with(",1")), "x_est never set");
    for file in ["trace.svg", "trace.png"] {
        assert!(dir.join("out").join(file).exists(), "{file}");
    }
}

/// SPEC §4: the cheb7 forward optimum needs 13.398 N·m RMS on the one-mass model; on the
/// two-mass plant under the controller it stays within 3 % and no longer saturates
/// backward.
#[test]
fn simulate_with_optimized_profiles() {
    let dir = scratch("simulate_optimized", &[]);
    let stdout = succeeds(
        &dir,
        &[
            "simulate",
            "--profile",
            "optimized",
            "--cycles",
            "1",
            "--json",
            "--out",
            "out",
        ],
    );
    let v: serde_json::Value = serde_json::from_str(&stdout).unwrap();
    let moves = v["movements"].as_array().unwrap();
    let rms = moves[0]["rms_torque"].as_f64().unwrap();
    assert!((rms - 13.398).abs() < 0.03 * 13.398, "{rms}");
    assert_eq!(moves[1]["saturated_samples"], 0);
}

#[test]
fn bad_simulation_input_is_named() {
    let cases: &[(&str, &str, &[&str], &[&str])] = &[
        (
            "unstable",
            "[controller]\nposition_gain = 100.0\nspeed_gain = 0.5\nintegral_gain = 100.0\n",
            &["simulate"],
            &["config.toml", "unstable"],
        ),
        (
            // Stable in continuous time, unstable sampled at 0.25 ms (limit 25.6).
            "unstable_sampled",
            "[controller]\nspeed_gain = 50.0\n",
            &["simulate"],
            &[
                "config.toml",
                "K_ps = 50",
                "unstable when sampled at t_s = 0.00025 s",
            ],
        ),
        (
            "window",
            "[estimation]\nfrequency = 70.0\n",
            &["simulate", "--estimate"],
            &["config.toml", "70 Hz", "must be an integer"],
        ),
        (
            "window_bode",
            "[estimation]\nfrequency = 70.0\n",
            &["bode"],
            &["config.toml", "[estimation]", "must be an integer"],
        ),
        (
            "lead",
            "[cycle]\nt_b = 0.01\n",
            &["simulate", "--estimate"],
            &["config.toml", "does not fit into the rest in B"],
        ),
        (
            "slowdown",
            "[estimation]\nslowdown = 0.5\n",
            &["bode"],
            &["config.toml", "slowdown must be >= 1, got 0.5"],
        ),
        (
            "negative_stiffness",
            "[axis]\nstiffness = -1.0\n",
            &["simulate"],
            &["config.toml", "[axis]", "stiffness must be > 0"],
        ),
        (
            "negative_gain",
            "[controller]\nspeed_gain = -1.1\n",
            &["bode"],
            &["config.toml", "[controller]", "speed_gain must be > 0"],
        ),
        (
            "unknown_key",
            "[simulation]\nplnat = \"one-mass\"\n",
            &["simulate"],
            &["config.toml", "`plnat`"],
        ),
        (
            "coarse_sampling",
            "[axis]\nsample_time = 0.006\n",
            &["simulate"],
            &[
                "config.toml",
                "t_ba must be >= 10 × sample_time s, got 0.0575",
            ],
        ),
        (
            "too_many_cycles",
            "",
            &["simulate", "--cycles", "100000000"],
            &[
                "config.toml",
                "the run would take 1.2e11 samples, more than the 1000000",
                "use fewer cycles",
            ],
        ),
        (
            "zero_cycles",
            "[simulation]\ncycles = 0\n",
            &["simulate"],
            &[
                "config.toml",
                "[simulation] cycles or --cycles) must be >= 1, got 0",
            ],
        ),
        (
            "noise",
            "[simulation]\ntorque_noise = -0.1\n",
            &["simulate", "--noise"],
            &["config.toml", "[simulation]", "torque_noise must be >= 0"],
        ),
    ];
    for (test, toml, args, needles) in cases {
        let dir = scratch(test, &[("config.toml", toml)]);
        let mut all = args.to_vec();
        all.extend(["config.toml", "--out", "out"]);
        let stderr = fails(&dir, &all);
        for needle in *needles {
            assert!(
                stderr.contains(needle),
                "{test}: `{needle}` missing in: {stderr}"
            );
        }
    }
}
