//! `ferrocam size` and `ferrocam cam` end to end: JSON fields, catalogue ranking, cam table
//! format and read-back, and bad input naming file and key.

mod common;

use common::{fails, ferrocam, scratch};
use proptest::prelude::*;

const CATALOGUE: &str = include_str!("../../../examples/motors.toml");

fn json(dir: &std::path::Path, args: &[&str]) -> serde_json::Value {
    let out = ferrocam(dir, args);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn size_reports_cycle_gear_pareto_and_motors() {
    let dir = scratch("sizing", "size", &[("motors.toml", CATALOGUE)]);
    let v = json(
        &dir,
        &["size", "--catalog", "motors.toml", "--json", "--out", "out"],
    );
    let cycle = &v["cycle"];
    for key in [
        "rms_torque_nm",
        "peak_torque_nm",
        "peak_speed_rpm",
        "thermal_utilisation",
    ] {
        assert!(cycle[key].as_f64().unwrap() > 0.0, "{key}");
    }
    assert_eq!(cycle["passes"], true);
    // RMS over the cycle ≤ the movements' own (dwells hold no torque here).
    assert!(
        cycle["rms_torque_nm"].as_f64().unwrap() < cycle["forward"]["rms_nm"].as_f64().unwrap()
    );
    assert!(v["gear"]["optimal_ratio"].as_f64().unwrap() > 0.25);
    assert!(
        v["gear"]["rms_torque_nm"].as_f64().unwrap()
            <= v["gear"]["configured_rms_torque_nm"].as_f64().unwrap()
    );
    let pareto = v["pareto"].as_array().unwrap();
    assert!(pareto.len() > 40);
    for p in pareto {
        for key in ["movement_time_s", "rms_nm", "peak_nm"] {
            assert!(p[key].as_f64().unwrap() > 0.0);
        }
        assert!(p["feasible"].is_boolean());
    }
    let motors = v["motors"].as_array().unwrap();
    assert_eq!(motors.len(), 10);
    let smallest = &v["smallest_motor"];
    println!(
        "smallest passing: optimized {}, cheb5 {}, modified sine {}",
        smallest["optimized"], smallest["cheb5"], smallest["modified_sine"]
    );
    assert_eq!(smallest["optimized"], "servo-10");
    assert_eq!(smallest["cheb5"], "servo-56");
    for file in [
        "pareto.csv",
        "pareto.svg",
        "pareto.png",
        "operating_points.svg",
        "report.html",
    ] {
        assert!(dir.join("out").join(file).exists(), "{file}");
    }
}

#[test]
fn cam_table_has_units_precision_and_reads_back() {
    let config = "[units]\nslave = \"mm\"\nmm_per_deg = 0.5\ndecimals = 4\n";
    let dir = scratch("sizing", "cam", &[("c.toml", config)]);
    let v = json(
        &dir,
        &["cam", "c.toml", "--points", "721", "--json", "--out", "out"],
    );
    assert_eq!(v["unit"], "mm");
    let text = std::fs::read_to_string(dir.join("out/cam.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next().unwrap(),
        "master_deg,slave_mm,velocity_mm_per_master_deg,acceleration_mm_per_master_deg2"
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| {
            let cells: Vec<&str> = l.split(',').collect();
            assert_eq!(cells[1].split('.').nth(1).unwrap().len(), 4, "{l}");
            cells.iter().map(|c| c.parse().unwrap()).collect()
        })
        .collect();
    assert_eq!(rows.len(), 721);
    // The stroke 173.8° at 0.5 mm/° is 86.9 mm, reached in B.
    let top = rows.iter().map(|r| r[1]).fold(0.0, f64::max);
    assert!((top - 86.9).abs() < 1e-4, "{top}");
    assert_eq!(rows[0][1], 0.0);
    assert_eq!(rows[720][1], 0.0);
    let segments: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(dir.join("out/cam_segments.json")).unwrap())
            .unwrap();
    assert_eq!(segments["segments"].as_array().unwrap().len(), 4);

    let counts = "[units]\nslave = \"counts\"\ncounts_per_rev = 1048576\n";
    let dir = scratch("sizing", "cam-counts", &[("c.toml", counts)]);
    json(
        &dir,
        &["cam", "c.toml", "--points", "11", "--json", "--out", "out"],
    );
    let text = std::fs::read_to_string(dir.join("out/cam.csv")).unwrap();
    let row = text.lines().nth(3).unwrap();
    assert!(!row.split(',').nth(1).unwrap().contains('.'), "{row}");
}

#[test]
fn bad_cam_arguments_are_clear_errors() {
    let dir = scratch(
        "sizing",
        "cam-bad",
        &[
            ("mm.toml", "[units]\nslave = \"mm\"\n"),
            ("bad-unit.toml", "[units]\nslave = \"inch\"\n"),
        ],
    );
    assert!(fails(&dir, &["cam", "--points", "1"]).contains("--points must be at least 2"));
    assert!(fails(&dir, &["cam", "--master-range", "0"]).contains("--master-range"));
    let err = fails(&dir, &["cam", "mm.toml"]);
    assert!(
        err.contains("mm.toml") && err.contains("mm_per_deg"),
        "{err}"
    );
    // A unit clap does not know: a one-line usage error (exit code 1) naming it.
    let out = ferrocam(&dir, &["cam", "--units", "inch"]);
    assert_eq!(out.status.code(), Some(1));
    assert!(String::from_utf8_lossy(&out.stderr).contains("invalid value 'inch'"));
    let err = fails(&dir, &["cam", "bad-unit.toml"]);
    assert!(
        err.contains("bad-unit.toml") && err.contains("slave"),
        "{err}"
    );
    let err = fails(&dir, &["size", "--gear", "4..2"]);
    assert!(err.contains("--gear"), "{err}");
}

/// A config with one bad value in `[motor]` or `[gear]`.
fn bad_section() -> impl Strategy<Value = (String, &'static str)> {
    let keys = prop_oneof![
        Just(("motor", "rotor_inertia")),
        Just(("motor", "peak_torque")),
        Just(("motor", "rated_torque")),
        Just(("motor", "max_speed_rpm")),
        Just(("gear", "ratio")),
        Just(("gear", "efficiency")),
    ];
    let values = prop_oneof![
        Just("0.0".to_owned()),
        Just("-1.5".to_owned()),
        Just("nan".to_owned()),
        Just("inf".to_owned()),
        Just("\"fast\"".to_owned()),
        (-1e3f64..0.0).prop_map(|v| format!("{v:?}")),
    ];
    (keys, values).prop_map(|((section, key), value)| {
        let mut motor = vec![
            ("rotor_inertia", "0.0032".to_owned()),
            ("peak_torque", "42.0".to_owned()),
            ("rated_torque", "14.0".to_owned()),
            ("max_speed_rpm", "3000.0".to_owned()),
        ];
        let mut gear = vec![
            ("ratio", "2.0".to_owned()),
            ("efficiency", "0.9".to_owned()),
        ];
        let list = if section == "motor" {
            &mut motor
        } else {
            &mut gear
        };
        for entry in list.iter_mut() {
            if entry.0 == key {
                entry.1.clone_from(&value);
            }
        }
        let body = |items: &[(&str, String)]| {
            items
                .iter()
                .map(|(k, v)| format!("{k} = {v}\n"))
                .collect::<String>()
        };
        (
            format!("[motor]\n{}[gear]\n{}", body(&motor), body(&gear)),
            key,
        )
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]
    #[test]
    fn bad_motor_and_gear_keys_name_file_and_key((config, key) in bad_section()) {
        let dir = scratch("sizing", "bad-keys", &[("bad.toml", &config)]);
        let err = fails(&dir, &["size", "bad.toml", "--out", "out"]);
        prop_assert!(err.contains("bad.toml"), "{}", err);
        prop_assert!(err.contains(key), "{} lacks {}", err, key);
    }
}

#[test]
fn the_exported_cam_table_reproduces_the_cycle() {
    // The default table (3601 points, 0.1° of master, 6 decimals of a degree) read back and
    // interpolated linearly, against θ(t) of the same optimized cycle from the library:
    // the error is at most h²/8 max|d²θ/dm²| + 0.5e-6° (the rounding of the last digit).
    let dir = scratch("sizing", "cam-readback", &[]);
    json(&dir, &["cam", "--json", "--out", "out"]);
    let text = std::fs::read_to_string(dir.join("out/cam.csv")).unwrap();
    let rows: Vec<[f64; 4]> = text
        .lines()
        .skip(1)
        .map(|l| {
            let v: Vec<f64> = l.split(',').map(|c| c.parse().unwrap()).collect();
            [v[0], v[1], v[2], v[3]]
        })
        .collect();
    assert_eq!(rows.len(), 3601);
    let config = ferrocam_cli::config::Config::reference();
    let job = config.sizing().unwrap();
    let problem = ferrocam::sizing::CycleProblem::new(
        &job.load,
        &job.cycle,
        &job.motor,
        job.gear,
        job.load_torque,
    )
    .unwrap();
    let (laws, _, within) = ferrocam::sizing::optimized_cycle(
        &problem,
        &job.motor,
        job.degree,
        &ferrocam::optimize::OptimizeOptions::default(),
    )
    .unwrap();
    assert!(within);
    let cycle = ferrocam::profile::PtpCycle::new(laws[0], laws[1], job.cycle).unwrap();
    let h = 0.1;
    let max_acc = rows.iter().map(|r| r[3].abs()).fold(0.0, f64::max);
    let bound = h * h / 8.0 * max_acc + 0.5e-6;
    let mut worst = 0.0_f64;
    for j in 0..36_000 {
        let m = 0.01 * (f64::from(j) + 0.5);
        let i = ((m / h) as usize).min(rows.len() - 2);
        let u = (m - rows[i][0]) / h;
        let read = rows[i][1] * (1.0 - u) + rows[i + 1][1] * u;
        let exact = cycle
            .at(m / 360.0 * job.cycle.period())
            .kinematics
            .position
            .to_degrees();
        worst = worst.max((read - exact).abs());
    }
    println!("cam read-back: worst {worst:.3e}° against the bound {bound:.3e}°");
    assert!(worst <= bound, "{worst} > {bound}");
}

/// A config with one bad `[units]` entry, and the key its error must name.
fn bad_units() -> impl Strategy<Value = (String, &'static str)> {
    prop_oneof![
        (-1e3f64..=0.0).prop_map(|v| (
            format!("slave = \"mm\"\nmm_per_deg = {v:?}\n"),
            "mm_per_deg"
        )),
        (-1e6f64..=0.0).prop_map(|v| (
            format!("slave = \"counts\"\ncounts_per_rev = {v:?}\n"),
            "counts_per_rev"
        )),
        Just(("slave = \"mm\"\n".to_owned(), "mm_per_deg")),
        Just(("slave = \"counts\"\n".to_owned(), "counts_per_rev")),
        (13usize..1000).prop_map(|d| (format!("decimals = {d}\n"), "decimals")),
        "[a-z]{1,8}"
            .prop_filter("a known unit", |u| !["deg", "mm", "counts"]
                .contains(&u.as_str()))
            .prop_map(|u| (format!("slave = \"{u}\"\n"), "slave")),
    ]
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]
    #[test]
    fn bad_units_name_file_and_key((body, key) in bad_units()) {
        let config = format!("[units]\n{body}");
        let dir = scratch("sizing", "bad-units", &[("units.toml", &config)]);
        let err = fails(&dir, &["cam", "units.toml", "--points", "11", "--out", "out"]);
        prop_assert!(err.contains("units.toml"), "{}", err);
        prop_assert!(err.contains(key), "{} lacks {}", err, key);
    }
}

#[test]
fn bad_catalogues_name_file_entry_and_key() {
    let entry = |name: &str, rated: &str, extra: &str| {
        format!(
            "[[motor]]\nname = \"{name}\"\nrotor_inertia = 0.001\npeak_torque = 10.0\n\
             rated_torque = {rated}\nmax_speed_rpm = 3000.0\n{extra}"
        )
    };
    let negative = entry("a", "3.0", "") + &entry("b", "-3.0", "");
    let typo = entry("a", "3.0", "rated_torqe = 4.0\n");
    let curve = entry("a", "3.0", "curve = [[0.0, 10.0], [0.0, 8.0]]\n");
    let dir = scratch(
        "sizing",
        "bad-catalogue",
        &[
            ("neg.toml", &negative),
            ("typo.toml", &typo),
            ("curve.toml", &curve),
            ("empty.toml", ""),
        ],
    );
    let err = fails(&dir, &["size", "--catalog", "neg.toml", "--out", "o"]);
    assert!(
        err.contains("neg.toml")
            && err.contains("[[motor]] 2 (\"b\")")
            && err.contains("rated_torque"),
        "{err}"
    );
    let err = fails(&dir, &["size", "--catalog", "typo.toml", "--out", "o"]);
    assert!(
        err.contains("typo.toml") && err.contains("rated_torqe"),
        "{err}"
    );
    let err = fails(&dir, &["size", "--catalog", "curve.toml", "--out", "o"]);
    assert!(
        err.contains("curve.toml") && err.contains("curve") && err.contains("point 1"),
        "{err}"
    );
    let err = fails(&dir, &["size", "--catalog", "empty.toml", "--out", "o"]);
    assert!(err.contains("empty.toml"), "{err}");
    let err = fails(&dir, &["size", "--catalog", "missing.toml", "--out", "o"]);
    assert!(err.contains("missing.toml"), "{err}");
}
