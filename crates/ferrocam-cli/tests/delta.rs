//! `ferrocam delta ik | fk | dynamics`: the numbers against the library, the `[robot]`
//! section, the example path, and bad input (named key, line, time and arm; never a
//! panic).

mod common;

use std::path::{Path, PathBuf};

use common::{fails, ferrocam};
use ferrocam::robot::delta::{DeltaParameters, DeltaRobot, PlateMotion};
use ferrocam_cli::config::Config;

fn scratch(test: &str, files: &[(&str, &str)]) -> PathBuf {
    common::scratch("delta", test, files)
}

fn examples_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

fn json(dir: &Path, args: &[&str]) -> serde_json::Value {
    let out = ferrocam(dir, args);
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{args:?}: {stderr}");
    serde_json::from_slice(&out.stdout).unwrap()
}

fn numbers(value: &serde_json::Value, keys: &[&str]) -> Vec<f64> {
    keys.iter().map(|k| value[k].as_f64().unwrap()).collect()
}

/// The reference robot's `[robot]` section as `examples/delta.toml` writes it, with
/// `replace` (key, value line) swapped in or `drop` left out.
fn robot_toml(replace: Option<(&str, &str)>, drop: Option<&str>) -> String {
    let text = std::fs::read_to_string(examples_dir().join("delta.toml")).unwrap();
    let mut out = String::new();
    for line in text.lines() {
        let key = line.split('=').next().unwrap_or("").trim();
        if Some(key) == drop {
            continue;
        }
        match replace {
            Some((k, v)) if k == key => out.push_str(v),
            _ => out.push_str(line),
        }
        out.push('\n');
    }
    out
}

#[test]
fn the_example_config_is_the_reference_robot() {
    let config = Config::from_file(&examples_dir().join("delta.toml")).unwrap();
    assert_eq!(config.delta_robot().unwrap(), DeltaRobot::reference());
    assert_eq!(
        Config::reference().delta_robot().unwrap(),
        DeltaRobot::reference()
    );
}

#[test]
fn ik_and_fk_invert_each_other_and_match_the_library() {
    let dir = scratch("ik_fk", &[("robot.toml", &robot_toml(None, None))]);
    let point = [0.12, -0.85, -0.07];
    let theta = DeltaRobot::reference().inverse_kinematics(point).unwrap();
    for config in [None, Some("robot.toml")] {
        let mut args = vec!["delta", "ik"];
        args.extend(config);
        args.extend(["0.12,-0.85,-0.07", "--json"]);
        let ik = json(&dir, &args);
        let angles = numbers(&ik, &["theta1_rad", "theta2_rad", "theta3_rad"]);
        // JSON numbers read back to within an ulp or so.
        for (a, t) in angles.iter().zip(theta) {
            assert!((a - t).abs() < 1e-15, "{angles:?} vs {theta:?}");
        }
        assert_eq!(ik["in_workspace"], true);
        assert!(ik["parallel_conditioning"].as_f64().unwrap() > 0.5);
        let text = format!("{:?},{:?},{:?}", angles[0], angles[1], angles[2]);
        let mut args = vec!["delta", "fk"];
        args.extend(config);
        args.extend([text.as_str(), "--json"]);
        let fk = json(&dir, &args);
        let back = numbers(&fk, &["x_m", "y_m", "z_m"]);
        for (b, p) in back.iter().zip(point) {
            assert!((b - p).abs() < 1e-12, "{back:?}");
        }
    }
    // The table too.
    let out = ferrocam(&dir, &["delta", "ik", "0.12,-0.85,-0.07"]);
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("in the workspace"), "{text}");
    // An elbow pointing in: the plate position is reported, with a warning.
    let out = ferrocam(&dir, &["delta", "fk", "--json", "-2.6,0.4,0.4"]);
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(out.status.success(), "{stderr}");
    assert!(stderr.contains("an elbow points in"), "{stderr}");
}

#[test]
fn unreachable_points_and_bad_values_are_named() {
    let dir = scratch("unreachable", &[]);
    let stderr = fails(&dir, &["delta", "ik", "0,-1.3,0"]);
    assert!(
        stderr.contains("arm 1 cannot reach the plate position (x, y, z) = (0, -1.3, 0) m"),
        "{stderr}"
    );
    let stderr = fails(&dir, &["delta", "ik", "0.9,-0.5,0.1"]);
    assert!(stderr.contains("cannot reach"), "{stderr}");
    let stderr = fails(&dir, &["delta", "ik", "0,nan,0"]);
    assert!(stderr.contains("y must be finite, got NaN"), "{stderr}");
    let stderr = fails(&dir, &["delta", "ik", "0,-0.8"]);
    assert!(stderr.contains("expected three numbers"), "{stderr}");
    let stderr = fails(&dir, &["delta", "ik", "0,-0.8,0", "--jsn"]);
    assert!(stderr.contains("unknown option `--jsn`"), "{stderr}");
    // Found by the robustness campaign: 1.8e308 rad made the motor angle inf and NaN.
    let stderr = fails(&dir, &["delta", "fk", "0.1,1.7976931348623157e308,0"]);
    assert!(
        stderr.contains("joint angle T2 = 179769313486231570000") && stderr.contains("±2π"),
        "{stderr}"
    );
    let stderr = fails(&dir, &["delta", "fk", "nowhere.toml", "0,0,0"]);
    assert!(
        stderr.contains("cannot read config file nowhere.toml"),
        "{stderr}"
    );
}

#[test]
fn robot_keys_missing_unknown_or_bad_are_named() {
    let cases: [(String, &[&str]); 5] = [
        (
            robot_toml(None, Some("r2")),
            &["robot.toml", "missing field `r2`"],
        ),
        (
            robot_toml(Some(("r2", "r2 = 0.8\nr4 = 0.1")), None),
            &["robot.toml", "unknown field `r4`"],
        ),
        (
            robot_toml(Some(("upper_mass", "upper_mass = nan")), None),
            &["robot.toml: [robot]", "upper_mass must be >= 0 kg, got NaN"],
        ),
        (
            robot_toml(Some(("beta_deg", "beta_deg = 200")), None),
            &["[robot]", "beta_deg must be in (-180, 180) °, got 200"],
        ),
        (
            robot_toml(
                Some(("motor_max_speed_rpm", "motor_max_speed_rpm = 0")),
                None,
            ),
            &["[robot]", "motor_max_speed_rpm must be > 0 rpm, got 0"],
        ),
    ];
    for (k, (toml, needles)) in cases.iter().enumerate() {
        let dir = scratch(&format!("keys{k}"), &[("robot.toml", toml)]);
        for args in [
            &["delta", "ik", "robot.toml", "0,-0.8,0"][..],
            &["check", "robot.toml"][..],
        ] {
            let stderr = fails(&dir, args);
            for needle in *needles {
                assert!(stderr.contains(needle), "`{needle}` missing in: {stderr}");
            }
        }
    }
}

/// The header and comment of `examples/delta-line.csv`.
const LINE_HEADER: &str = "\
# A straight line at constant acceleration: from rest at (-0.2, -0.8, 0.05) m, 20 m/s²
# along +x for 0.2 s (0.4 m, ending at 4 m/s), every 2 ms. Generated by
# `FERROCAM_REGENERATE_EXAMPLES=1 cargo test -p ferrocam-cli --test delta`.
t,x,y,z,vx,vy,vz,ax,ay,az
";

/// The rows of the example line: t, p, ṗ, p̈.
fn line_rows() -> Vec<[f64; 10]> {
    (0..=100)
        .map(|k| {
            let t = f64::from(k) / 500.0;
            [
                t,
                -0.2 + 10.0 * t * t,
                -0.8,
                0.05,
                20.0 * t,
                0.0,
                0.0,
                20.0,
                0.0,
                0.0,
            ]
        })
        .collect()
}

fn csv_text(rows: &[[f64; 10]]) -> String {
    let mut text = LINE_HEADER.to_owned();
    for row in rows {
        let fields: Vec<String> = row.iter().map(|v| format!("{v:?}")).collect();
        text.push_str(&fields.join(","));
        text.push('\n');
    }
    text
}

#[test]
fn the_example_path_is_the_line_it_describes() {
    let path = examples_dir().join("delta-line.csv");
    if std::env::var_os("FERROCAM_REGENERATE_EXAMPLES").is_some() {
        std::fs::write(&path, csv_text(&line_rows())).unwrap();
    }
    let text = std::fs::read_to_string(&path).unwrap();
    assert!(text.starts_with(LINE_HEADER));
    let rows: Vec<Vec<f64>> = text
        .lines()
        .filter(|l| !l.starts_with('#'))
        .skip(1)
        .map(|l| l.split(',').map(|v| v.parse().unwrap()).collect())
        .collect();
    let expected = line_rows();
    assert_eq!(rows.len(), expected.len());
    for (row, want) in rows.iter().zip(&expected) {
        assert_eq!(row.as_slice(), want.as_slice());
    }
}

#[test]
fn dynamics_writes_the_library_figures_and_reports_the_peaks() {
    let example = examples_dir().join("delta-line.csv");
    let dir = scratch("dynamics", &[]);
    let report = json(
        &dir,
        &[
            "delta",
            "dynamics",
            example.to_str().unwrap(),
            "--out",
            "out",
            "--json",
        ],
    );
    let text = std::fs::read_to_string(dir.join("out/dynamics.csv")).unwrap();
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some(
            "t,theta1,theta2,theta3,omega1,omega2,omega3,alpha1,alpha2,alpha3,torque1,torque2,torque3,motor_torque1,motor_torque2,motor_torque3"
        )
    );
    let robot = DeltaRobot::reference();
    let mut peak = [0.0f64; 3];
    let mut rows = 0;
    for (line, input) in lines.zip(line_rows()) {
        let v: Vec<f64> = line.split(',').map(|x| x.parse().unwrap()).collect();
        let j = robot
            .inverse_dynamics(&PlateMotion {
                position: [input[1], input[2], input[3]],
                velocity: [input[4], input[5], input[6]],
                acceleration: [input[7], input[8], input[9]],
            })
            .unwrap();
        let mut want = vec![input[0]];
        for part in [j.theta, j.omega, j.alpha, j.torque, j.motor_torque] {
            want.extend(part);
        }
        // The CSV carries 15 significant digits: a relative rounding of at most 5e-15.
        assert_eq!(v.len(), want.len());
        for (got, want) in v.iter().zip(&want) {
            assert!(
                (got - want).abs() <= 1e-14 * want.abs(),
                "CSV {got} vs library {want}"
            );
        }
        for (peak, torque) in peak.iter_mut().zip(j.motor_torque) {
            *peak = peak.max(torque.abs());
        }
        rows += 1;
    }
    assert_eq!(rows, 101);
    assert_eq!(report["rows"], 101);
    let reported: Vec<f64> = report["peak_motor_torque_nm"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_f64().unwrap())
        .collect();
    assert_eq!(reported, peak);
    assert_eq!(report["violations"].as_array().unwrap().len(), 0);
    assert_eq!(report["motor_max_speed_rpm"], 3000.0);
}

#[test]
fn dynamics_warns_where_the_motor_limits_are_exceeded() {
    // The example line with a weaker drive: 1800 rpm and 0.5 N·m.
    let toml = robot_toml(
        Some(("motor_max_speed_rpm", "motor_max_speed_rpm = 1800")),
        None,
    )
    .replace("motor_peak_torque = 3.0", "motor_peak_torque = 0.5");
    let dir = scratch(
        "limits",
        &[("weak.toml", &toml), ("line.csv", &csv_text(&line_rows()))],
    );
    let out = ferrocam(
        &dir,
        &["delta", "dynamics", "weak.toml", "line.csv", "--json"],
    );
    let stderr = String::from_utf8(out.stderr).unwrap();
    assert!(out.status.success(), "{stderr}");
    let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let violations = report["violations"].as_array().unwrap();
    let quantities: Vec<&str> = violations
        .iter()
        .map(|v| v["quantity"].as_str().unwrap())
        .collect();
    assert!(quantities.contains(&"motor_speed") && quantities.contains(&"motor_torque"));
    for v in violations {
        assert!(v["peak"].as_f64().unwrap() > v["limit"].as_f64().unwrap());
        let first = v["first_line"].as_u64().unwrap();
        // Comment lines 1-3, the header on line 4, row k on line 5 + k.
        let t = v["first_t_s"].as_f64().unwrap();
        assert!((t - (first - 5) as f64 / 500.0).abs() < 1e-12);
    }
    assert!(
        stderr.contains("warning: axis 2: motor speed exceeds the limit 1800 rpm"),
        "{stderr}"
    );
    assert!(stderr.contains("line.csv:"), "{stderr}");
    let table = ferrocam(&dir, &["delta", "dynamics", "weak.toml", "line.csv"]);
    assert!(
        String::from_utf8(table.stdout)
            .unwrap()
            .contains("exceeded")
    );
}

#[test]
fn bad_paths_name_the_file_line_and_time() {
    let good = csv_text(&line_rows());
    let spoil = |line: usize, text: &str| {
        let mut lines: Vec<String> = good.lines().map(str::to_owned).collect();
        lines[line - 1] = text.to_owned();
        lines.join("\n") + "\n"
    };
    let cases: Vec<(String, Vec<&str>)> = vec![
        (
            good.replace("t,x,y,z,vx", "t,x,y,z,vv"),
            vec!["path.csv: unknown column `vv`"],
        ),
        (
            good.replace("t,x,y,z,vx,vy,vz,ax,ay,az", "t,x,y,z,vx,vy,vz,ax,ay"),
            vec!["path.csv: missing column `az`"],
        ),
        (
            spoil(10, "0.01,-0.1999,-0.8,NaN,0.2,0,0,20,0,0"),
            vec!["path.csv:10: column `z` must be a finite number, got `NaN`"],
        ),
        (
            spoil(10, "0.01,-0.1999,-0.8,0.05,fast,0,0,20,0,0"),
            vec!["path.csv:10: column `vx`", "`fast`"],
        ),
        (
            spoil(10, "0.0,-0.1999,-0.8,0.05,0.2,0,0,20,0,0"),
            vec!["path.csv:10: t = 0 s is not after the previous row's 0.008 s"],
        ),
        (
            spoil(10, "0.01,-0.1999,-1.4,0.05,0.2,0,0,20,0,0"),
            vec!["path.csv:10: t = 0.01 s", "cannot reach", "arm"],
        ),
        (
            spoil(10, "0.01,-0.1999,-0.2,0.05,0.2,0,0,20,0,0"),
            vec!["path.csv:10: t = 0.01 s"],
        ),
        (
            spoil(10, "0.01,0.69,-0.72,0.03,0.2,0,0,20,0,0"),
            vec![
                "path.csv:10: t = 0.01 s",
                "the parallel singularity",
                "conditioning 0.0001",
            ],
        ),
        (
            LINE_HEADER.to_owned(),
            vec!["path.csv: the path has a header but no rows"],
        ),
    ];
    for (k, (text, needles)) in cases.iter().enumerate() {
        let dir = scratch(&format!("path{k}"), &[("path.csv", text)]);
        let stderr = fails(&dir, &["delta", "dynamics", "path.csv", "--out", "out"]);
        for needle in needles {
            assert!(
                stderr.contains(needle),
                "case {k}: `{needle}` missing in: {stderr}"
            );
        }
        assert!(!dir.join("out/dynamics.csv").exists());
    }
}

/// xorshift64*: reproducible random corruption.
struct Rng(u64);
impl Rng {
    fn next(&mut self) -> u64 {
        self.0 ^= self.0 >> 12;
        self.0 ^= self.0 << 25;
        self.0 ^= self.0 >> 27;
        self.0.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }
}

#[test]
fn random_bad_paths_and_points_fail_cleanly() {
    let tokens = [
        "NaN", "inf", "-inf", "", "x", "1e308", "-1e308", "5", "-5", "0.3", "1e-300",
    ];
    let rows = line_rows();
    let mut rng = Rng(0xDE17A);
    for k in 0..24 {
        let mut lines: Vec<String> = csv_text(&rows).lines().map(str::to_owned).collect();
        for _ in 0..1 + rng.next() % 3 {
            let line = 4 + (rng.next() % 101) as usize;
            let mut fields: Vec<String> = lines[line].split(',').map(str::to_owned).collect();
            let field = (rng.next() % 10) as usize;
            fields[field] = tokens[(rng.next() % tokens.len() as u64) as usize].to_owned();
            lines[line] = fields.join(",");
        }
        let dir = scratch(
            &format!("random{k}"),
            &[("path.csv", &(lines.join("\n") + "\n"))],
        );
        let out = ferrocam(&dir, &["delta", "dynamics", "path.csv", "--json"]);
        let stderr = String::from_utf8(out.stderr).unwrap();
        // Success (a harmless change) or a clean error naming the file and line.
        match out.status.code() {
            Some(0) => {
                let report: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
                assert_eq!(report["rows"], 101);
            }
            Some(1) => assert!(stderr.contains("path.csv:"), "{stderr}"),
            other => panic!("exit {other:?}: {stderr}"),
        }
        let point = format!(
            "{},{},{}",
            tokens[(rng.next() % 11) as usize],
            tokens[(rng.next() % 11) as usize],
            tokens[(rng.next() % 11) as usize]
        );
        let command = if k % 2 == 0 { "ik" } else { "fk" };
        let out = ferrocam(&dir, &["delta", command, &point]);
        assert!(matches!(out.status.code(), Some(0 | 1)), "{point}");
    }
}

#[test]
fn the_reference_parameters_are_what_the_docs_list() {
    // docs/delta-robot.md lists these; a change here must change the guide.
    let p = DeltaParameters::reference();
    assert_eq!(
        [p.r0, p.r1, p.r2, p.r3, p.beta],
        [0.2, 0.35, 0.8, 0.05, 0.0]
    );
    assert_eq!(
        [
            p.upper_inertia,
            p.upper_mass,
            p.upper_com,
            p.lower_mass,
            p.lower_inertia
        ],
        [0.22, 0.6, 0.15, 0.17, 0.01922]
    );
    assert_eq!([p.plate_mass, p.payload_mass, p.gear], [0.4, 0.5, 33.0]);
}

#[test]
fn move_reports_duration_binding_and_comparisons() {
    let dir = scratch("move", &[]);
    let v = json(
        &dir,
        &[
            "delta",
            "move",
            "--from",
            "-0.15,-0.75,0",
            "--to",
            "0.15,-0.75,0",
            "--worst-case",
            "--joint-line",
            "--out",
            "out",
            "--json",
        ],
    );
    let d = v["duration_s"].as_f64().unwrap();
    // The library's plan of the same line (tests/robot_delta_plan.rs: 0.1002082 s).
    assert!((d - 0.100_208_24).abs() < 1e-6, "{d}");
    assert!(v["worst_case_duration_s"].as_f64().unwrap() > d);
    assert!(v["joint_line_duration_s"].as_f64().unwrap() > d);
    let peaks: Vec<f64> = v["peak_motor_torque_nm"]
        .as_array()
        .unwrap()
        .iter()
        .map(|x| x.as_f64().unwrap())
        .collect();
    assert_eq!(peaks.len(), 3);
    assert!(peaks.iter().all(|&t| t <= 3.0 * (1.0 + 1e-9)) && peaks[0] > 2.99);
    let binding = v["binding"].as_array().unwrap();
    assert_eq!(binding[0]["motor"], 1);
    assert_eq!(binding[1]["limit"], "speed");
    let csv = std::fs::read_to_string(dir.join("out/move.csv")).unwrap();
    assert_eq!(
        csv.lines().count(),
        v["samples"].as_u64().unwrap() as usize + 1
    );
    assert!(dir.join("out/move.png").exists());
    let v = json(
        &dir,
        &[
            "delta",
            "move",
            "--from",
            "-0.15,-0.75,0",
            "--to",
            "0.15,-0.75,0",
            "--torque-rate-limit",
            "--out",
            "out2",
            "--json",
        ],
    );
    assert!(v["duration_s"].as_f64().unwrap() > d);
    assert!(v["worst_case_duration_s"].is_null());
}

#[test]
fn cycle_sweeps_the_payload_and_writes_the_feedforward() {
    let dir = scratch("cycle", &[]);
    let v = json(
        &dir,
        &[
            "delta",
            "cycle",
            "--payload-range",
            "0..2",
            "--points",
            "3",
            "--out",
            "out",
            "--json",
        ],
    );
    let t = v["cycle_time_s"].as_f64().unwrap();
    let sweep = v["sweep"].as_array().unwrap();
    assert_eq!(sweep.len(), 3);
    let times: Vec<f64> = sweep
        .iter()
        .map(|p| p["cycle_time_s"].as_f64().unwrap())
        .collect();
    assert!(
        times[0] < t && t < times[1] && times[1] < times[2],
        "{times:?} {t}"
    );
    let csv = std::fs::read_to_string(dir.join("out/cycle.csv")).unwrap();
    assert!(csv.starts_with("t,s,s_dot,s_ddot,x,y,z"));
    assert!(csv.lines().next().unwrap().contains("motor_torque3"));
    assert!(dir.join("out/cycle_payload.png").exists());
}

#[test]
fn bad_moves_and_configs_are_named() {
    let dir = scratch(
        "bad_move",
        &[
            (
                "weak.toml",
                &robot_toml(
                    Some(("motor_peak_torque", "motor_peak_torque = 0.02")),
                    None,
                ),
            ),
            ("gap.toml", &robot_toml(None, Some("gear"))),
            (
                "extra.toml",
                &format!("{}\nwheels = 4\n", robot_toml(None, None)),
            ),
        ],
    );
    let cases: [(&[&str], &str); 6] = [
        (
            &["delta", "move", "--from", "0,-1.3,0", "--to", "0,-0.8,0"],
            "the start point: arm 1 cannot reach",
        ),
        (
            &[
                "delta",
                "move",
                "--from",
                "0.55,-0.75,0",
                "--to",
                "0.55,-0.75,0.5",
            ],
            "arm 2 cannot reach",
        ),
        (
            &[
                "delta",
                "move",
                "weak.toml",
                "--from",
                "-0.15,-0.75,0",
                "--to",
                "0.15,-0.75,0",
            ],
            "motor 1 cannot hold the plate and payload at s = 0 m",
        ),
        (
            &[
                "delta",
                "move",
                "gap.toml",
                "--from",
                "-0.15,-0.75,0",
                "--to",
                "0.15,-0.75,0",
            ],
            "gear",
        ),
        (
            &[
                "delta",
                "move",
                "extra.toml",
                "--from",
                "-0.15,-0.75,0",
                "--to",
                "0.15,-0.75,0",
            ],
            "wheels",
        ),
        (
            &["delta", "move", "--from", "1,2", "--to", "0,-0.8,0"],
            "--from `1,2`: expected three numbers",
        ),
    ];
    for (args, message) in cases {
        let err = fails(&dir, args);
        assert!(err.contains(message), "{args:?}: {err}");
    }
    let err = fails(&dir, &["delta", "cycle", "--payload-range", "3..1"]);
    assert!(err.contains("--payload-range `3..1`"), "{err}");
}
