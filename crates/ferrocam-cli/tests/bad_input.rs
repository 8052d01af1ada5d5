//! Bad input gets a clear error (exit code 1, stderr naming the file, key or line and the
//! value) and never a panic. Each test writes its files into its own scratch directory.

mod common;

use std::path::PathBuf;

use common::fails;

fn scratch(test: &str, files: &[(&str, &str)]) -> PathBuf {
    common::scratch("bad_input", test, files)
}

/// `config.toml` holding `toml` is rejected by `ferrocam check`, with every one of
/// `needles` in the message.
fn config_rejected(test: &str, toml: &str, needles: &[&str]) {
    config_with_files_rejected(test, toml, &[], needles);
}

fn config_with_files_rejected(test: &str, toml: &str, files: &[(&str, &str)], needles: &[&str]) {
    let mut all = vec![("config.toml", toml)];
    all.extend_from_slice(files);
    let dir = scratch(test, &all);
    let stderr = fails(&dir, &["check", "config.toml"]);
    for needle in needles {
        assert!(stderr.contains(needle), "`{needle}` missing in: {stderr}");
    }
}

#[test]
fn missing_config_file() {
    let dir = scratch("missing_config_file", &[]);
    let stderr = fails(&dir, &["check", "nowhere.toml"]);
    assert!(
        stderr.contains("cannot read config file nowhere.toml"),
        "{stderr}"
    );
}

#[test]
fn unknown_keys_are_named() {
    config_rejected(
        "unknown_top",
        "[cylce]\nt_ab = 1.0\n",
        &["config.toml", "cylce", "line 1"],
    );
    config_rejected(
        "unknown_cycle",
        "[cycle]\nt_ab = 0.1\ntab = 0.1\n",
        &["config.toml", "`tab`", "line 3"],
    );
    config_rejected(
        "unknown_axis",
        "[axis]\nrotor_inertia_kgm2 = 0.1\n",
        &["`rotor_inertia_kgm2`"],
    );
    config_rejected(
        "unknown_table_key",
        "[load]\nkind = \"table\"\npath = \"a.csv\"\npaht = \"b.csv\"\n",
        &["config.toml", "`paht`"],
    );
    config_rejected(
        "unknown_crank_key",
        "[load]\nkind = \"slider-crank\"\ncrank_raduis = 0.05\n",
        &["config.toml", "`crank_raduis`"],
    );
    config_rejected(
        "unknown_reference_key",
        "[load]\nkind = \"reference\"\ninertia = 0.05\n",
        &["config.toml", "`inertia`"],
    );
    config_rejected(
        "unknown_kind",
        "[load]\nkind = \"cam\"\n",
        &["config.toml", "`cam`", "table"],
    );
}

#[test]
fn times_must_be_positive_and_finite() {
    config_rejected(
        "t_ab_zero",
        "[cycle]\nt_ab = 0.0\n",
        &["config.toml", "[cycle]", "t_ab must be > 0 s, got 0"],
    );
    config_rejected(
        "t_ba_negative",
        "[cycle]\nt_ba = -0.05\n",
        &["[cycle]", "t_ba must be > 0 s, got -0.05"],
    );
    config_rejected(
        "t_b_nan",
        "[cycle]\nt_b = nan\n",
        &["[cycle]", "t_b", "NaN"],
    );
    config_rejected(
        "t_a_inf",
        "[cycle]\nt_a = inf\n",
        &["[cycle]", "t_a", "inf"],
    );
    config_rejected(
        "sample_time_zero",
        "[axis]\nsample_time = 0.0\n",
        &["[axis]", "sample_time must be > 0 s, got 0"],
    );
}

#[test]
fn stroke_must_be_positive() {
    config_rejected(
        "stroke_zero",
        "[cycle]\nstroke_deg = 0.0\n",
        &["config.toml", "[cycle]", "stroke_deg must be > 0°, got 0"],
    );
}

#[test]
fn inertia_must_be_positive_on_the_whole_stroke() {
    config_rejected(
        "rotor_zero",
        "[axis]\nrotor_inertia = 0.0\n",
        &["[axis]", "rotor_inertia must be > 0 kg·m², got 0"],
    );
    // `check` runs the simulator's stability check: stable in continuous time, not at 0.25 ms.
    config_rejected(
        "unstable_when_sampled",
        "[controller]\nspeed_gain = 50.0\n",
        &[
            "[controller] on [axis] and [load]",
            "unstable when sampled at t_s = 0.00025 s",
        ],
    );
    config_rejected(
        "constant_negative",
        "[load]\nkind = \"constant\"\ninertia = -0.01\n",
        &["[load]", "`inertia`", "-0.01"],
    );
    // J_l = 0.002 − 0.003 φ² is negative near both ends of the stroke.
    config_rejected(
        "polynomial_negative",
        "[load]\nkind = \"polynomial\"\ncoefficients = [0.002, 0.0, -0.003]\n",
        &[
            "[load]",
            "polynomial",
            "J_r + J_l > 0",
            "theta = 0.0000°",
            "J_l = -0.001",
            // J_r = 0.0032: the sum printed without its binary rounding noise.
            "J_r + J_l = 0.0022 kg·m²",
        ],
    );
}

const GOOD_ROWS: &str = "0,0.002\n60,0.004\n120,0.005\n180,0.002\n";

fn table_rejected(test: &str, csv: &str, needles: &[&str]) {
    config_with_files_rejected(
        test,
        "[load]\nkind = \"table\"\npath = \"j.csv\"\n",
        &[("j.csv", csv)],
        needles,
    );
}

#[test]
fn table_errors_name_the_file_and_line() {
    let header = "theta_deg,inertia_kgm2\n";
    table_rejected(
        "table_unsorted",
        &format!("{header}0,0.002\n90,0.004\n60,0.005\n180,0.002\n"),
        &["j.csv:4", "theta_deg 60 is below the previous row's 90"],
    );
    table_rejected(
        "table_duplicate",
        &format!("{header}0,0.002\n90,0.004\n90,0.005\n180,0.002\n"),
        &["j.csv:4", "duplicate theta_deg 90"],
    );
    table_rejected(
        "table_short",
        &format!("{header}0,0.002\n90,0.004\n180,0.002\n"),
        &["j.csv", "at least 4 rows, got 3"],
    );
    table_rejected(
        "table_nan",
        &format!("{header}0,0.002\n60,NaN\n120,0.005\n180,0.002\n"),
        &["j.csv:3", "inertia_kgm2 must be finite, got NaN"],
    );
    table_rejected(
        "table_text",
        &format!("{header}0,0.002\n60,abc\n120,0.005\n180,0.002\n"),
        &["j.csv:3", "inertia_kgm2 `abc` is not a number"],
    );
    table_rejected(
        "table_negative",
        &format!("{header}0,0.002\n60,0.004\n120,-0.001\n180,0.002\n"),
        &["j.csv:4", "inertia_kgm2 must be >= 0 kg·m², got -0.001"],
    );
    table_rejected(
        "table_no_inertia",
        &format!("theta_deg,load_torque_nm\n{GOOD_ROWS}"),
        &["j.csv:1", "missing column `inertia_kgm2`"],
    );
    table_rejected(
        "table_unknown_column",
        &format!("theta_deg,inertia_kgm2,mass\n{GOOD_ROWS}"),
        &["j.csv:1", "unknown column `mass`"],
    );
    table_rejected(
        "table_ragged",
        &format!("{header}0,0.002\n60\n120,0.005\n180,0.002\n"),
        &["j.csv:3", "expected 2 fields"],
    );
    table_rejected(
        "table_short_of_stroke",
        &format!("{header}0,0.002\n30,0.004\n60,0.005\n90,0.002\n"),
        &[
            "j.csv",
            "covers theta = 0.0000° to 90.0000°",
            "stroke_deg",
            "173.8000°",
        ],
    );
}

#[test]
fn missing_table_file() {
    config_rejected(
        "table_missing",
        "[load]\nkind = \"table\"\npath = \"gone.csv\"\n",
        &["config.toml", "cannot read load table", "gone.csv"],
    );
}
