//! `ferrocam otg CONFIG --axes` and multi-axis batch lines end to end: the example config in
//! every synchronisation, the CSV and plots, and bad axes named by index and key.

mod common;

use std::path::{Path, PathBuf};

use common::{fails, ferrocam, json_of};

fn example() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/axes.toml")
}

/// The reference axis (J = 0.1 kg·m², G = 33, 100 N·m/s, 0.5 N·m, 2 rad/s) as an axis entry
/// in TOML, with `extra` keys appended.
fn axis_toml(to: f64, extra: &str) -> String {
    format!(
        "[[axes]]\ninertia = 0.1\ngear = 33.0\nstart = {{ position = 0.0 }}\n\
         target = {{ position = {to} }}\n\
         limits = {{ torque_rate = 100.0, torque = 0.5, speed = 2.0 }}\n{extra}"
    )
}

#[test]
fn example_in_every_synchronisation() {
    let dir = common::scratch("otg_axes", "example", &[]);
    let config = example();
    let config = config.to_str().unwrap();
    let run = |sync: &str, out: &str| {
        json_of(&ferrocam(
            &dir,
            &[
                "otg", config, "--axes", "--sync", sync, "--json", "--out", out,
            ],
        ))
    };
    let time = run("time", "time");
    let phase = run("phase", "phase");
    let none = run("none", "none");
    let own: Vec<f64> = time["axis_durations_s"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(own.len(), 3);
    // Axis 0 is the SPEC §5 reference axis on 0.05 rad from rest: d/v + v/a + a/j.
    let reference = 0.05 / 2.0 + 2.0 / 165.0 + 165.0 / 33_000.0;
    assert!((own[0] - reference).abs() < 1e-9 * reference, "{own:?}");
    // From rest to rest nothing is blocked: time synchronisation takes the slowest axis's
    // own minimum, the straight line at least as long, each alone the same longest one.
    let slowest = own.iter().copied().fold(0.0, f64::max);
    let t = time["duration_s"].as_f64().unwrap();
    assert!((t - slowest).abs() < 1e-12 * slowest);
    assert!(phase["duration_s"].as_f64().unwrap() >= t);
    assert!((none["duration_s"].as_f64().unwrap() - slowest).abs() < 1e-12 * slowest);
    assert!(phase["max_line_deviation"].as_f64().unwrap() < 1e-12);
    assert!(time["max_line_deviation"].as_f64().unwrap() > 1e-3);
    for v in [&time, &phase, &none] {
        assert_eq!(v["ok"], true);
        assert!(v["max_violation"].as_f64().unwrap() < 1e-9);
        assert!(v["final_error"].as_f64().unwrap() < 1e-9);
    }
    // The CSV: a time column, then four per axis, one row per 0.4 ms sample and the end.
    let csv = std::fs::read_to_string(dir.join("time/otg_axes.csv")).unwrap();
    let header = csv.lines().next().unwrap();
    assert!(
        header.starts_with("t_s,axis0_torque_rate_nm_per_s"),
        "{header}"
    );
    assert!(header.ends_with("axis2_speed_rad_per_s"), "{header}");
    assert_eq!(header.split(',').count(), 1 + 3 * 4);
    let samples = time["samples"].as_u64().unwrap();
    assert_eq!(samples, (t / 4e-4).ceil() as u64);
    assert_eq!(csv.lines().count() as u64, 1 + samples + 1);
    let last: Vec<f64> = csv
        .lines()
        .last()
        .unwrap()
        .split(',')
        .map(|x| x.parse().unwrap())
        .collect();
    for (i, target) in [0.05, -0.04, 0.03].into_iter().enumerate() {
        assert!((last[1 + 4 * i + 2] - target).abs() < 1e-12, "{last:?}");
    }
    assert!(dir.join("time/otg_axes.svg").exists() && dir.join("time/otg_axes.png").exists());
    // The table names every axis.
    let out = ferrocam(&dir, &["otg", config, "--axes", "--out", "table"]);
    let text = String::from_utf8(out.stdout).unwrap();
    for needle in ["sync            time", "axis 0", "axis 2", "line deviation"] {
        assert!(text.contains(needle), "{text}");
    }
}

/// Phase synchronisation with a position-dependent load on one axis: the straight line
/// through the path-constrained core, at least as slow as each axis alone.
#[test]
fn phase_with_a_position_dependent_load() {
    let config = axis_toml(0.05, "").replace("torque_rate = 100.0, ", "")
        + &axis_toml(0.03, "[axes.load]\nkind = \"reference\"\n")
            .replace("torque_rate = 100.0, ", "");
    let dir = common::scratch("otg_axes", "line", &[("c.toml", &config)]);
    let v = json_of(&ferrocam(
        &dir,
        &[
            "otg", "c.toml", "--axes", "--sync", "phase", "--json", "--out", "o",
        ],
    ));
    assert_eq!(v["ok"], true, "{v}");
    let t = v["duration_s"].as_f64().unwrap();
    for own in v["axis_durations_s"].as_array().unwrap() {
        assert!(own.as_f64().unwrap() <= t * (1.0 + 1e-9), "{v}");
    }
    assert!(v["max_line_deviation"].as_f64().unwrap() < 1e-12, "{v}");
    assert!(v["max_violation"].as_f64().unwrap() < 1e-9, "{v}");
    assert!(v["final_error"].as_f64().unwrap() < 1e-9, "{v}");
    assert!(dir.join("o/otg_axes.csv").exists());
}

#[test]
fn sampled_mode_ends_on_one_sample() {
    let dir = common::scratch("otg_axes", "sampled", &[]);
    let config = example();
    let v = json_of(&ferrocam(
        &dir,
        &[
            "otg",
            config.to_str().unwrap(),
            "--axes",
            "--mode",
            "sampled",
            "--sample-time",
            "0.001",
            "--json",
            "--out",
            "s",
        ],
    ));
    let t = v["duration_s"].as_f64().unwrap();
    assert!((t / 1e-3 - (t / 1e-3).round()).abs() < 1e-9, "{t}");
    assert!(v["final_error"].as_f64().unwrap() < 1e-9);
}

#[test]
fn bad_axes_are_named() {
    let cases = [
        (
            axis_toml(0.05, "")
                + "[[axes]]\ninertia = 0.1\ngear = 33.0\nstart = { position = 0.0 }\nlimits = { torque = 0.5, speed = 2.0 }\n",
            "time",
            "axis 1: missing field `target`",
        ),
        (
            axis_toml(0.05, "")
                + &axis_toml(0.05, "").replace("speed = 2.0 }", "speed = 2.0, speed_min = 0.5 }"),
            "time",
            "axis 1: speed_min must be < 0",
        ),
        (
            axis_toml(0.05, "")
                + &axis_toml(0.05, "")
                    .replace("{ position = 0.0 }\n", "{ position = 0.0, speed = 3.0 }\n"),
            "time",
            "axis 1: start speed must be within",
        ),
        (
            axis_toml(0.05, "")
                + &axis_toml(0.05, "").replace("inertia = 0.1", "inertia = 0.1\ncolour = 3"),
            "time",
            "axis 1: unknown field `colour`",
        ),
        (
            axis_toml(0.05, "")
                .replace("{ position = 0.0 }\n", "{ position = 0.0, speed = 0.5 }\n")
                + &axis_toml(0.03, ""),
            "phase",
            "axis 1: start speed is 0, but phase synchronisation needs 0.3",
        ),
        (
            axis_toml(0.05, "") + &axis_toml(0.05, "[axes.load]\nkind = \"reference\"\n"),
            "time",
            "time synchronisation with a position-dependent load is not supported",
        ),
        (
            String::from("[axis]\nsample_time = 0.001\n"),
            "time",
            "needs at least one [[axes]] table",
        ),
    ];
    for (i, (config, sync, needle)) in cases.iter().enumerate() {
        let dir = common::scratch("otg_axes", &format!("bad{i}"), &[("c.toml", config)]);
        let err = fails(
            &dir,
            &["otg", "c.toml", "--axes", "--sync", sync, "--out", "o"],
        );
        assert!(err.contains("c.toml") && err.contains(needle), "{i}: {err}");
        assert!(!dir.join("o").exists(), "a failed run left output behind");
    }
}

/// Batch lines with `"axes"`: generated bad values on every axis and key, each answered
/// with an error that names the axis and the value, between good lines that still plan.
#[test]
fn batch_lines_name_the_axis_and_key() {
    let axis = |i: usize| {
        serde_json::json!({
            "start": {"position": 0.0, "speed": 0.0},
            "target": {"position": 0.02 * (i as f64 + 1.0), "speed": 0.0},
            "limits": {"torque_rate": 100.0, "torque": 0.5, "speed": 2.0},
            "inertia": 0.1,
            "gear": 33.0
        })
    };
    let good = serde_json::json!({"axes": [axis(0), axis(1), axis(2)], "sync": "time"});
    // (path in the axis entry, bad value, what the error names)
    let bad: [(&[&str], serde_json::Value, &str); 8] = [
        (&["inertia"], (-1.0).into(), "inertia must be >= 0"),
        (&["gear"], 0.0.into(), "gear must be > 0"),
        (&["limits", "speed"], (-2.0).into(), "speed_min must be < 0"),
        (
            &["limits", "torque"],
            (-0.5).into(),
            "torque_max must be > torque_min",
        ),
        (
            &["limits", "torque_rate"],
            0.0.into(),
            "torque_rate_min must be < 0",
        ),
        (
            &["start", "speed"],
            5.0.into(),
            "start speed must be within",
        ),
        (
            &["target", "speed"],
            5.0.into(),
            "target speed must be within",
        ),
        (&["start", "position"], "zero".into(), "invalid type"),
    ];
    let mut lines = vec![good.to_string()];
    let mut expect = vec![None];
    for (path, value, needle) in &bad {
        for i in 0..3 {
            let mut line = good.clone();
            let mut entry = &mut line["axes"][i];
            for key in &path[..path.len() - 1] {
                entry = &mut entry[*key];
            }
            entry[path[path.len() - 1]] = value.clone();
            lines.push(line.to_string());
            expect.push(Some(format!("axis {i}: ")).zip(Some(*needle)));
        }
    }
    // An axis without its target, too many axes, a phase line off the line, a good phase
    // line with a zero-length axis (it stays).
    let mut missing = good.clone();
    missing["axes"][2].as_object_mut().unwrap().remove("target");
    lines.push(missing.to_string());
    expect.push(Some(("axis 2: ".into(), "missing field `target`")));
    let nine: Vec<_> = (0..9).map(axis).collect();
    lines.push(serde_json::json!({"axes": nine}).to_string());
    expect.push(Some(("9 axes given".into(), "at most 8")));
    let mut off = good.clone();
    off["sync"] = "phase".into();
    off["axes"][1]["start"]["speed"] = 0.5.into();
    lines.push(off.to_string());
    expect.push(Some(("axis 1: ".into(), "phase synchronisation needs")));
    let mut stays = good.clone();
    stays["sync"] = "phase".into();
    stays["axes"][1]["target"]["position"] = 0.0.into();
    lines.push(stays.to_string());
    expect.push(None);
    let dir = common::scratch("otg_axes", "batch", &[("cases.jsonl", &lines.join("\n"))]);
    let out = ferrocam(&dir, &["otg", "--batch", "cases.jsonl"]);
    assert!(out.status.success());
    let results: Vec<serde_json::Value> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(results.len(), lines.len());
    for (n, (r, e)) in results.iter().zip(&expect).enumerate() {
        match e {
            None => {
                assert_eq!(r["ok"], true, "line {}: {r}", n + 1);
                assert_eq!(r["axis_durations_s"].as_array().unwrap().len(), 3);
                assert!(r["final_error"].as_f64().unwrap() < 1e-9);
            }
            Some((axis, needle)) => {
                assert_eq!(r["ok"], false, "line {}: {r}", n + 1);
                let error = r["error"].as_str().unwrap();
                let at = format!("cases.jsonl:{}: ", n + 1);
                assert!(
                    error.contains(&at) && error.contains(axis.as_str()) && error.contains(needle),
                    "line {}: {error}",
                    n + 1
                );
            }
        }
    }
}
