//! `ferrocam demo` and `ferrocam online` end to end: the printed tables against the JSON of
//! the same run, the report, and bad input. The figures themselves are tested against
//! their targets in the library (`crates/ferrocam/tests/online_loop.rs`).

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

use common::ferrocam;

fn scratch(test: &str) -> PathBuf {
    common::scratch("online", test, &[])
}

fn stdout(out: &Output) -> String {
    String::from_utf8_lossy(&out.stdout).into_owned()
}

fn stderr(out: &Output) -> String {
    String::from_utf8_lossy(&out.stderr).into_owned()
}

/// As the table prints a fraction: one decimal, true minus sign.
fn percent(v: f64) -> String {
    format!("{:+.1} %", (1000.0 * v).round() / 10.0).replace('-', "−")
}

#[test]
fn demo_prints_table_1_and_the_mass_change_and_writes_the_report() {
    let dir = scratch("demo");
    let out = ferrocam(&dir, &["demo"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    for needle in [
        "Table 1 — optimized cycle 3 vs cycle 1",
        "published on-line",
        "−35.2 %",
        "Mass change — sledge mass +20.0 % in cycle 4, rest in B",
        "re-estimated in cycle 5; optimized cycle 6",
        "noise preset on",
        "wrote ferrocam-out/report.html",
    ] {
        assert!(text.contains(needle), "`{needle}` missing in:\n{text}");
    }
    let html = std::fs::read_to_string(dir.join("ferrocam-out/report.html")).unwrap();
    assert_eq!(html.matches("<svg").count(), 4, "four figures");
    assert!(!html.contains("<script") && !html.contains("src="));
    for needle in [
        "Table 1",
        "Mass change",
        "Estimated vs true load inertia",
        "p7",
    ] {
        assert!(html.contains(needle), "`{needle}` missing in the report");
    }
    // The demo is `online` on the reference: the same tables, computed in that run; the
    // JSON of an `online` run carries the same figures as the demo's table.
    let json = ferrocam(&dir, &["online", "--json", "--out", "o"]);
    assert!(json.status.success(), "{}", stderr(&json));
    let v: serde_json::Value = serde_json::from_slice(&json.stdout).unwrap();
    let red = |k: &str, m: &str, f: &str| v[k][m][f].as_f64().unwrap();
    let row = format!(
        "  T_RMS  {:>8}  {:>8}  {:>8}  {:>8}",
        percent(red("online_vs_cycle1", "forward", "rms_reduction")),
        percent(red("online_vs_cycle1", "backward", "rms_reduction")),
        percent(red("offline_vs_cycle1", "forward", "rms_reduction")),
        percent(red("offline_vs_cycle1", "backward", "rms_reduction")),
    );
    assert!(text.contains(&row), "`{row}` missing in:\n{text}");
    // A good fit (ε ≈ 2.6 %) raises no fit warning; cheb5's backward movement saturates
    // the drive in cycle 1, and that is said, on stderr and in the JSON.
    let warned = stderr(&out);
    assert!(!warned.contains("off the plant's load"), "{warned}");
    assert!(
        warned.contains("warning: the drive saturated at its peak torque of 42 N·m")
            && warned.contains("backward B→A movement of cycle 1"),
        "{warned}"
    );
    assert!(
        v["warnings"][0]
            .as_str()
            .is_some_and(|w| w.contains("saturated")),
        "{v}"
    );
}

/// An estimate the estimator's two-mass conversion cannot get right (a one-mass plant) is
/// applied, as the loop has no truth to compare with, but the run warns with its ε.
#[test]
fn a_fit_far_from_the_plant_is_warned_about() {
    let dir = scratch("one_mass_warning");
    std::fs::write(dir.join("om.toml"), "[simulation]\nplant = \"one-mass\"\n").unwrap();
    let out = ferrocam(
        &dir,
        &["online", "om.toml", "--cycles", "3", "--mass-change", "0@1"],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let err = stderr(&out);
    assert!(
        err.contains("warning: the inertia estimated in cycle 2 is 34.")
            && err.contains("the plant is one-mass"),
        "{err}"
    );
}

#[test]
fn json_has_the_documented_fields() {
    let dir = scratch("json");
    let out = ferrocam(&dir, &["online", "--json", "--out", "out"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let cycles = v["cycles"].as_array().unwrap();
    assert_eq!(cycles.len(), 6);
    for (i, c) in cycles.iter().enumerate() {
        assert_eq!(c["index"].as_u64(), Some(i as u64 + 1));
        for m in ["forward", "backward"] {
            assert!(c[m]["rms"].as_f64().unwrap() > 0.0);
            assert!(c[m]["peak"].as_f64().unwrap() >= c[m]["rms"].as_f64().unwrap());
            let free = c[m]["free_coefficients"].as_array().unwrap().len();
            assert_eq!(free, if i < 2 { 0 } else { 2 }, "cycle {}", i + 1);
        }
    }
    for k in ["online_vs_cycle1", "offline_vs_cycle1"] {
        for m in ["forward", "backward"] {
            for f in ["rms_reduction", "peak_reduction"] {
                let r = v[k][m][f].as_f64().unwrap();
                assert!((-1.0..0.0).contains(&r), "{k}.{m}.{f} = {r}");
            }
        }
    }
    let eps = v["estimate"]["normalized_rms_error"].as_f64().unwrap();
    assert!(eps > 0.0 && eps < 0.1, "{eps}");
    let solve = v["solve_time_s"].as_f64().unwrap();
    assert!(solve > 0.0, "{solve}");
    assert_eq!(v["mass_change"]["optimized_cycle"].as_u64(), Some(6));
    assert_eq!(v["updates"].as_array().unwrap().len(), 2);
    assert!(dir.join("out/report.html").exists());
}

#[test]
fn no_mass_change_and_a_table_load() {
    let dir = scratch("plain");
    let out = ferrocam(&dir, &["online", "--cycles", "3", "--mass-change", "0@1"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(text.contains("Table 1 — optimized cycle 3") && !text.contains("Mass change"));
    // A table load has no sledge: the whole load is scaled.
    let examples = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples/table.toml");
    let out = ferrocam(
        &dir,
        &[
            "online",
            examples.to_str().unwrap(),
            "--mass-change",
            "0.1@3",
            "--cycles",
            "6",
        ],
    );
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    assert!(text.contains("load inertia +10.0 % in cycle 3"), "{text}");
    assert!(
        !text.contains("published on-line"),
        "the published figures only beside the reference"
    );
    // The change hits cycle 3, the first optimized one: no clean Table 1 cycle. Its
    // backward movement already carries the new load and becomes the baseline; the forward
    // movement of cycle 4 shows the rise, cycle 5 estimates, cycle 6 runs the new optimum.
    assert!(text.contains("Table 1 — no optimized cycle"), "{text}");
    assert!(text.contains("T_RMS of A→B in cycle 4 rose"), "{text}");
    assert!(text.contains("optimized cycle 6 vs cheb5"), "{text}");
}

#[test]
fn bad_input_is_named() {
    let dir = scratch("bad");
    let cases: [(&[&str], &str); 5] = [
        (&["online", "--mass-change", "0.2"], "expected F@CYCLE"),
        (
            &["online", "--mass-change", "big@4"],
            "F in F@CYCLE must be a number",
        ),
        (&["online", "--mass-change=-1.5@4"], "must be > -1"),
        (&["online", "--cycles", "2"], "--cycles must be >= 3"),
        (&["online", "--mass-change", "0.2@9"], "cycle 1 to 6"),
    ];
    for (args, says) in cases {
        let out = ferrocam(&dir, args);
        assert!(!out.status.success(), "{args:?} succeeded");
        assert!(stderr(&out).contains(says), "{args:?}: {}", stderr(&out));
    }
    for (toml, says) in [
        ("[online]\ndegree = 4\n", "[online] degree"),
        ("[online]\nevery = 1\n", "key `every` must be 0"),
        ("[online]\nrms_rise = -0.5\n", "key `rms_rise` must be >= 0"),
        ("[online]\nspeed = 3\n", "unknown field `speed`"),
        ("[online]\ncycles = 2\n", "[online] cycles must be >= 3"),
        (
            "[simulation]\nestimation_cycle = 1\n",
            "estimation_cycle must be >= 2",
        ),
        (
            "[online]\nmass_change_phase = \"middle\"\n",
            "unknown variant `middle`",
        ),
    ] {
        std::fs::write(dir.join("c.toml"), toml).unwrap();
        let out = ferrocam(&dir, &["online", "c.toml"]);
        assert_eq!(out.status.code(), Some(1), "{toml}");
        let err = stderr(&out);
        assert!(
            err.contains("c.toml") && err.contains(says),
            "{toml}: {err}"
        );
    }
    assert_eq!(
        std::fs::read_dir(&dir).unwrap().count(),
        1,
        "only c.toml: no output"
    );
}

/// Renders the demo's report with headless Chromium (`scripts/render-report.sh`): no
/// console error, a PNG. Skips, saying so, where Chromium is not installed.
#[test]
fn the_report_renders_in_headless_chromium() {
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("../../scripts/render-report.sh");
    let dir = scratch("render");
    let out = ferrocam(&dir, &["demo"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let render = Command::new("sh")
        .arg(&script)
        .arg("ferrocam-out/report.html")
        .arg("report.png")
        .current_dir(&dir)
        .output()
        .unwrap();
    if render.status.code() == Some(77) {
        // CI installs Chromium and sets this, so there the test cannot skip.
        assert!(
            std::env::var_os("FERROCAM_REQUIRE_CHROMIUM").is_none(),
            "FERROCAM_REQUIRE_CHROMIUM is set but: {}",
            stderr(&render).trim()
        );
        eprintln!("skipped: {}", stderr(&render).trim());
        return;
    }
    assert!(render.status.success(), "{}", stderr(&render));
    let png = std::fs::read(dir.join("report.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
}

/// The optimized profiles take `[optimize] degree` unless `[online] degree` or `--degree`
/// says otherwise.
#[test]
fn online_takes_the_degree_of_optimize() {
    let dir = scratch("degree");
    std::fs::write(dir.join("d.toml"), "[optimize]\ndegree = 9\n").unwrap();
    let args = [
        "online",
        "d.toml",
        "--cycles",
        "3",
        "--mass-change",
        "0@1",
        "--json",
    ];
    let degree_of_cycle_3 = |extra: &[&str]| {
        let mut all = args.to_vec();
        all.extend_from_slice(extra);
        all.extend(["--out", "o"]);
        let out = ferrocam(&dir, &all);
        assert!(out.status.success(), "{}", stderr(&out));
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        // cheb_n has n − 5 free coefficients.
        v["cycles"][2]["forward"]["free_coefficients"]
            .as_array()
            .unwrap()
            .len()
            + 5
    };
    assert_eq!(degree_of_cycle_3(&[]), 9);
    assert_eq!(degree_of_cycle_3(&["--degree", "6"]), 6);
}
