//! `ferrocam estimate` end to end: a trace in the format `ferrocam simulate` writes, the
//! JSON summary and the files; and every kind of bad trace, rejected with the row or value.
//!
//! The traces are synthetic: the exact two-mass response of eq. (2)/(15) to the injected
//! torque while θ sweeps the stroke from B to A like the slowed estimation movement, so the
//! expected result is known without a simulator.

use std::f64::consts::PI;
use std::fmt::Write as _;
mod common;

use std::path::{Path, PathBuf};

use common::ferrocam;

use ferrocam::freq::modulus;
use ferrocam::load::Load;
use ferrocam::reference;

const HEADER: &str = "t,theta_ref,theta,theta_load,speed,torque,torque_inj,x_ab,x_b,x_ba,x_a,x_est";

/// A trace at `frequency` [Hz] with amplitude `amplitude` [N·m]: 200 rows at rest in B,
/// then x_est rises one window N before a 2300-sample movement B → A (θ = Δθ(1 + cos πs)/2),
/// then 200 rows at rest in A with x_est low.
fn synthetic_trace(frequency: f64, amplitude: f64) -> Vec<String> {
    let axis = reference::axis();
    let load = reference::load();
    let omega = 2.0 * PI * frequency;
    let window = (1.0 / (frequency * axis.sample_time)).round() as usize;
    let (rest, movement) = (200, 2300);
    let start = rest - window;
    let mut rows = Vec::new();
    for n in 0..rest + movement + rest {
        let s = (n.saturating_sub(rest) as f64 / movement as f64).min(1.0);
        let theta = reference::STROKE * 0.5 * (1.0 + (PI * s).cos());
        let estimating = n >= start && n < rest + movement;
        let t = n as f64 * axis.sample_time;
        let injection = if estimating {
            amplitude * (omega * (n - start) as f64 * axis.sample_time).sin()
        } else {
            0.0
        };
        let m = modulus(
            axis.rotor_inertia,
            load.inertia(theta).0,
            axis.stiffness,
            axis.damping,
            omega,
        );
        let phase = [n < rest, n >= rest + movement];
        let mut row = String::new();
        let _ = write!(
            row,
            "{t},{theta},{theta},{theta},{},{injection},{injection},0,{},{},{},{}",
            m * injection,
            u8::from(phase[0]),
            u8::from(!phase[0] && !phase[1]),
            u8::from(phase[1]),
            u8::from(estimating)
        );
        rows.push(row);
    }
    rows
}

fn write_trace(dir: &Path, name: &str, header: &str, rows: &[String]) {
    let mut text = format!("{header}\n");
    for r in rows {
        text.push_str(r);
        text.push('\n');
    }
    std::fs::write(dir.join(name), text).unwrap();
}

fn scratch(test: &str) -> PathBuf {
    common::scratch("estimate", test, &[])
}

fn succeeds(dir: &Path, args: &[&str]) -> serde_json::Value {
    let out = ferrocam(dir, args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    serde_json::from_slice(&out.stdout).unwrap()
}

/// Exit code 1 (an error, not a panic) and every needle in stderr.
fn fails(dir: &Path, args: &[&str], needles: &[&str]) {
    let out = ferrocam(dir, args);
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(1), "stderr: {stderr}");
    for needle in needles {
        assert!(stderr.contains(needle), "`{needle}` missing in: {stderr}");
    }
}

#[test]
fn estimates_a_simulate_trace() {
    let dir = scratch("good");
    write_trace(&dir, "trace.csv", HEADER, &synthetic_trace(80.0, 5.0));
    let json = succeeds(&dir, &["estimate", "trace.csv", "--json", "--out", "out"]);
    assert_eq!(json["coefficients"].as_array().unwrap().len(), 6);
    assert_eq!(json["phi_domain"], serde_json::json!([-1.0, 1.0]));
    assert_eq!(json["window"], 50);
    assert_eq!(json["intervals"], 1);
    assert!(json["samples_used"].as_u64().unwrap() > 2000, "{json}");
    // Exact response, no noise: the RLS floor of the degree-5 fit (~0.025, see the library
    // test `estimate_two_mass`).
    let eps = json["rms_error_vs_reference"].as_f64().unwrap();
    assert!(eps < 0.028, "{json}");
    for file in [
        "estimates.csv",
        "fit.csv",
        "estimate_time.svg",
        "estimate_time.png",
        "estimate_theta.svg",
        "estimate_theta.png",
    ] {
        assert!(dir.join("out").join(file).is_file(), "{file}");
    }
    // Before the window is full there is no estimate: empty cells, not NaN.
    let estimates = std::fs::read_to_string(dir.join("out/estimates.csv")).unwrap();
    assert!(!estimates.contains("NaN"));
    assert!(
        estimates.lines().nth(1).unwrap().ends_with(",,,,,,0,0,0"),
        "{estimates}"
    );
    // The human table names the same figure.
    let out = ferrocam(&dir, &["estimate", "trace.csv", "--out", "out"]);
    let table = String::from_utf8(out.stdout).unwrap();
    assert!(table.contains(&format!("{eps:.4}")), "{table}");
}

/// The real pipeline: `ferrocam simulate --estimate` writes the trace, `ferrocam estimate`
/// reads it; the result is the library's (test `estimate_two_mass`: ε ≈ 0.026).
#[test]
fn estimates_what_simulate_writes() {
    let dir = scratch("pipeline");
    let out = ferrocam(&dir, &["simulate", "--estimate", "--out", "sim"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let json = succeeds(
        &dir,
        &["estimate", "sim/trace.csv", "--json", "--out", "est"],
    );
    let eps = json["rms_error_vs_reference"].as_f64().unwrap();
    assert!(eps <= 0.028, "{json}");
}

#[test]
fn switches_roots_at_160_hz() {
    let dir = scratch("switching");
    write_trace(&dir, "trace.csv", HEADER, &synthetic_trace(160.0, 2.5));
    let json = succeeds(
        &dir,
        &[
            "estimate",
            "trace.csv",
            "--frequency",
            "160",
            "--json",
            "--out",
            "out",
        ],
    );
    assert_eq!(json["window"], 25);
    let eps = json["rms_error_vs_reference"].as_f64().unwrap();
    assert!(eps < 0.03, "{json}");
}

#[test]
fn takes_any_column_names_by_flag() {
    let dir = scratch("columns");
    // Only the four signals, renamed; no x_est column: the whole trace is one interval.
    let rows: Vec<String> = synthetic_trace(80.0, 5.0)
        .iter()
        .skip(150)
        .take(2350)
        .map(|r| {
            let v: Vec<&str> = r.split(',').collect();
            format!("{},{},{},{}", v[0], v[2], v[4], v[5])
        })
        .collect();
    write_trace(&dir, "plc.csv", "time_s,pos,vel,trq", &rows);
    let json = succeeds(
        &dir,
        &[
            "estimate",
            "plc.csv",
            "--time-column",
            "time_s",
            "--position-column",
            "pos",
            "--speed-column",
            "vel",
            "--torque-column",
            "trq",
            "--json",
            "--out",
            "out",
        ],
    );
    assert!(
        json["rms_error_vs_reference"].as_f64().unwrap() < 0.03,
        "{json}"
    );
}

/// Replaces the row at 0-based data index `row` (file line row + 2).
fn with_row(rows: &[String], row: usize, f: impl Fn(&str) -> String) -> Vec<String> {
    let mut rows = rows.to_vec();
    rows[row] = f(&rows[row]);
    rows
}

fn field(row: &str, index: usize, value: &str) -> String {
    let mut v: Vec<&str> = row.split(',').collect();
    v[index] = value;
    v.join(",")
}

#[test]
fn bad_traces_name_the_row_and_value() {
    let dir = scratch("bad");
    let good = synthetic_trace(80.0, 5.0);
    let case = |name: &str, header: &str, rows: &[String], needles: &[&str]| {
        write_trace(&dir, name, header, rows);
        fails(&dir, &["estimate", name, "--out", "out"], needles);
    };
    // A gap: row 1000 missing, so file line 1001 follows line 1000 by two steps.
    let mut gap = good.clone();
    gap.remove(999);
    case(
        "gap.csv",
        HEADER,
        &gap,
        &["gap.csv:1001: time step", "expected the sample time"],
    );
    // Time going back: data row 500 (file line 502) gets row 498's time.
    let earlier = good[498].split(',').next().unwrap().to_owned();
    let back = with_row(&good, 500, |r| field(r, 0, &earlier));
    case(
        "back.csv",
        HEADER,
        &back,
        &["back.csv:502: time", "is not after"],
    );
    // A NaN and a non-number.
    case(
        "nan.csv",
        HEADER,
        &with_row(&good, 9, |r| field(r, 4, "NaN")),
        &["nan.csv:11: column `speed` is NaN"],
    );
    case(
        "text.csv",
        HEADER,
        &with_row(&good, 9, |r| field(r, 5, "abc")),
        &["text.csv:11: column `torque` is not a number: `abc`"],
    );
    case(
        "xest.csv",
        HEADER,
        &with_row(&good, 9, |r| field(r, 11, "2")),
        &["xest.csv:11: column `x_est` must be 0 or 1, got 2"],
    );
    // A missing column, named with the flag that sets it.
    let no_torque: Vec<String> = good
        .iter()
        .map(|r| {
            let v: Vec<&str> = r.split(',').collect();
            format!("{},{},{}", v[0], v[2], v[4])
        })
        .collect();
    case(
        "cols.csv",
        "t,theta,speed",
        &no_torque,
        &[
            "no column `torque_nm` or `torque` (--torque-column)",
            "the header has: t, theta, speed",
        ],
    );
    // Too short for two windows.
    case(
        "short.csv",
        HEADER,
        &good[..120],
        &["no estimate", "N = 50"],
    );
    case("empty.csv", HEADER, &[], &["no rows"]);
    fails(
        &dir,
        &["estimate", "nowhere.csv"],
        &["cannot read trace nowhere.csv"],
    );
    // A frequency whose window is not whole.
    write_trace(&dir, "trace.csv", HEADER, &good);
    fails(
        &dir,
        &["estimate", "trace.csv", "--frequency", "75", "--out", "out"],
        &["--frequency 75", "75 Hz", "must be an integer"],
    );
    // No output is left behind by a failed run.
    assert!(!dir.join("out").exists());
}

/// The fit comes out as a config and a load table that the other commands read as they
/// are.
#[test]
fn the_fit_is_a_config_and_a_load_table() {
    let dir = scratch("fit_outputs");
    write_trace(&dir, "trace.csv", HEADER, &synthetic_trace(80.0, 5.0));
    succeeds(&dir, &["estimate", "trace.csv", "--json", "--out", "out"]);
    let json = succeeds(
        &dir,
        &[
            "optimize",
            "out/fit.toml",
            "--direction",
            "forward",
            "--json",
            "--out",
            "o",
        ],
    );
    // Optimized on a fit 2.5 % from the reference load: close to its cheb7 optimum
    // (13.398 N·m) — the fit is not the load, so not to the last digit.
    let rms = json["forward"]["rms_after"].as_f64().unwrap();
    assert!((rms - 13.398).abs() < 0.3, "{json}");
    let fit_toml = std::fs::read_to_string(dir.join("out/fit.toml")).unwrap();
    assert!(fit_toml.contains("kind = \"polynomial\""), "{fit_toml}");
    std::fs::write(
        dir.join("table.toml"),
        "[load]\nkind = \"table\"\npath = \"out/fit_load.csv\"\n",
    )
    .unwrap();
    let out = ferrocam(&dir, &["check", "table.toml"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// A trace recorded without the torque injection gives moduli that mean nothing: the fit
/// goes negative, and the run refuses it instead of writing it.
#[test]
fn a_trace_without_injection_is_refused() {
    let dir = scratch("no_injection");
    let rows: Vec<String> = synthetic_trace(80.0, 5.0)
        .iter()
        .map(|r| {
            // The speed without the injected response, the torque of a slow movement.
            let v: Vec<&str> = r.split(',').collect();
            let t: f64 = v[0].parse().unwrap();
            format!(
                "{},{},{},{}",
                v[0],
                v[2],
                0.01 * (7.0 * t).sin(),
                0.3 + 0.05 * (3.0 * t).cos()
            )
        })
        .collect();
    write_trace(
        &dir,
        "silent.csv",
        "t_s,theta_rad,speed_rad_s,torque_nm",
        &rows,
    );
    fails(
        &dir,
        &["estimate", "silent.csv", "--out", "out"],
        &["silent.csv: the estimate is not usable", "nothing written"],
    );
    assert!(!dir.join("out").exists());
    // A trace in degrees given as radians leaves the stroke, named with its line.
    let degrees: Vec<String> = synthetic_trace(80.0, 5.0)
        .iter()
        .map(|r| {
            let v: Vec<&str> = r.split(',').collect();
            let theta: f64 = v[2].parse().unwrap();
            format!("{},{},{},{}", v[0], theta.to_degrees(), v[4], v[5])
        })
        .collect();
    write_trace(
        &dir,
        "deg.csv",
        "t_s,theta_rad,speed_rad_s,torque_nm",
        &degrees,
    );
    fails(
        &dir,
        &["estimate", "deg.csv", "--out", "out"],
        &["deg.csv:2: position `theta_rad` = 173.8 rad is outside the stroke"],
    );
    // Named `theta_deg`, the same numbers are read in degrees and estimate fine.
    write_trace(
        &dir,
        "deg.csv",
        "t_s,theta_deg,speed_rad_s,torque_nm",
        &degrees,
    );
    let json = succeeds(&dir, &["estimate", "deg.csv", "--json", "--out", "out"]);
    assert!(
        json["rms_error_vs_reference"].as_f64().unwrap() < 0.03,
        "{json}"
    );
}

/// Against a configured load without inertia there is no ε: the JSON says null, the
/// table says why, and no "inf %" warning appears.
#[test]
fn no_error_figure_against_a_load_without_inertia() {
    let dir = scratch("zero_load");
    write_trace(&dir, "trace.csv", HEADER, &synthetic_trace(80.0, 5.0));
    std::fs::write(
        dir.join("z.toml"),
        "[load]\nkind = \"constant\"\ninertia = 0.0\n",
    )
    .unwrap();
    let json = succeeds(
        &dir,
        &[
            "estimate",
            "trace.csv",
            "--config",
            "z.toml",
            "--json",
            "--out",
            "out",
        ],
    );
    assert!(json["rms_error_vs_reference"].is_null(), "{json}");
    assert_eq!(json["warnings"], serde_json::json!([]), "{json}");
}
