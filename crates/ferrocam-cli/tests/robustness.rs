//! Generated bad and extreme inputs for every command and file format (see
//! `common/fuzz.rs`): no panic, no abort, no hang, a result or one clear error, no NaN
//! reported with exit 0, no temporary left behind.
//!
//! The default run is sized for CI (a few dozen cases, seconds in a debug build). The long
//! campaign counts the outcomes per class over thousands of cases:
//!
//! ```sh
//! cargo build --release -p ferrocam-cli
//! FERROCAM_BIN=target/release/ferrocam FERROCAM_FUZZ_CASES=20000 FERROCAM_FUZZ_MINUTES=9 \
//!     cargo test -p ferrocam-cli --test robustness campaign -- --ignored --nocapture
//! ```

mod common;

use std::collections::BTreeMap;
use std::path::PathBuf;
use std::time::Duration;

use common::fuzz::{COMMANDS, case, judge};
use proptest::strategy::{Strategy, ValueTree};
use proptest::test_runner::{Config, RngAlgorithm, TestRng, TestRunner};

/// The binary under test: `FERROCAM_BIN`, else the one cargo built for this test.
fn binary() -> PathBuf {
    std::env::var_os("FERROCAM_BIN").map_or_else(
        || PathBuf::from(env!("CARGO_BIN_EXE_ferrocam")),
        |p| std::fs::canonicalize(p).unwrap(),
    )
}

fn all_commands() -> Vec<usize> {
    (0..COMMANDS.len()).collect()
}

/// Wall time allowed per run: generous for a debug build on a shared machine; a release
/// build ends every case here in well under a second.
const LIMIT: Duration = Duration::from_secs(60);

#[test]
fn generated_inputs_end_in_a_result_or_a_clear_error() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("robustness-ci");
    let bin = binary();
    let config = Config {
        cases: 24,
        failure_persistence: None,
        // A fixed seed: the same cases on every run, so CI cannot flake on a new one.
        rng_algorithm: RngAlgorithm::ChaCha,
        ..Config::default()
    };
    let mut runner =
        TestRunner::new_with_rng(config, TestRng::deterministic_rng(RngAlgorithm::ChaCha));
    runner
        .run(&case(all_commands()), |c| {
            let verdict = judge(&bin, &dir, &c, LIMIT);
            proptest::prop_assert!(!verdict.is_defect(), "{verdict:?} for {:?}", c.args);
            Ok(())
        })
        .unwrap();
}

#[test]
#[ignore = "the long campaign; see the module docs for the command"]
fn campaign() {
    let cases: usize = std::env::var("FERROCAM_FUZZ_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(2000);
    let limit = Duration::from_secs(
        std::env::var("FERROCAM_FUZZ_LIMIT_S")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(10),
    );
    // A bound on the wall time of the campaign: it stops after this many minutes.
    let minutes: f64 = std::env::var("FERROCAM_FUZZ_MINUTES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(f64::INFINITY);
    // Per process, so that two campaigns (two binaries, two seeds) can run side by side.
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("robustness-campaign-{}", std::process::id()));
    let bin = binary();
    // Another seed draws other cases (the default is CI's fixed one).
    let rng = match std::env::var("FERROCAM_FUZZ_SEED")
        .ok()
        .and_then(|v| v.parse::<u64>().ok())
    {
        Some(seed) => {
            let mut bytes = [0_u8; 32];
            bytes[..8].copy_from_slice(&seed.to_le_bytes());
            TestRng::from_seed(RngAlgorithm::ChaCha, &bytes)
        }
        None => TestRng::deterministic_rng(RngAlgorithm::ChaCha),
    };
    let mut runner = TestRunner::new_with_rng(Config::default(), rng);
    let strategy = case(all_commands());
    let mut counts: BTreeMap<(&str, &str), usize> = BTreeMap::new();
    let mut defects = Vec::new();
    let mut slowest = (0.0, Vec::new());
    let defect_dir = dir.with_file_name(format!("robustness-defects-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&defect_dir);
    let campaign_start = std::time::Instant::now();
    let mut run = 0;
    while run < cases && campaign_start.elapsed().as_secs_f64() < 60.0 * minutes {
        run += 1;
        let c = strategy.new_tree(&mut runner).unwrap().current();
        let start = std::time::Instant::now();
        let verdict = judge(&bin, &dir, &c, limit);
        let seconds = start.elapsed().as_secs_f64();
        if seconds > slowest.0 {
            slowest = (seconds, c.args.clone());
        }
        *counts
            .entry((command_label(&c.args).leak(), verdict.class()))
            .or_default() += 1;
        if verdict.is_defect() {
            // Each defect's files and command line, to run it again by hand.
            let keep = defect_dir.join(defects.len().to_string());
            let _ = std::fs::create_dir_all(&keep);
            for (name, content) in &c.files {
                let _ = std::fs::write(keep.join(name), content);
            }
            let _ = std::fs::write(keep.join("args"), c.args.join(" ") + "\n");
            let config = String::from_utf8_lossy(&c.files[0].1).replace('\n', "; ");
            defects.push(format!(
                "{verdict:?} for {:?} with c.toml: {config}",
                c.args
            ));
        }
    }
    println!(
        "{run} cases in {:.0} s with {}:",
        campaign_start.elapsed().as_secs_f64(),
        bin.display()
    );
    for ((command, class), n) in &counts {
        println!("  {command:20} {class:20} {n}");
    }
    let mut classes: BTreeMap<&str, usize> = BTreeMap::new();
    for ((_, class), n) in &counts {
        *classes.entry(class).or_default() += n;
    }
    println!("per class: {classes:?}");
    println!("the defects' files: {}", defect_dir.display());
    println!("slowest run: {:.2} s for {:?}", slowest.0, slowest.1);
    for d in defects.iter().take(40) {
        println!("DEFECT {d}");
    }
    assert!(defects.is_empty(), "{} defects", defects.len());
}

/// The command a case runs, for the counts: `delta ik`, `otg --batch`, `simulate`.
fn command_label(args: &[String]) -> String {
    let mut label = args[0].clone();
    if matches!(label.as_str(), "delta" | "identify") {
        label = format!("{label} {}", args[1]);
    } else if label == "otg" {
        if let Some(mode) = args
            .iter()
            .find(|a| a.starts_with("--batch") || *a == "--stroke")
        {
            label = format!("otg {}", mode.split('=').next().unwrap_or(mode));
        }
    } else if label == "simulate" && args.iter().any(|a| a.starts_with("--excitation")) {
        label = "simulate --excitation".into();
    }
    label
}

/// Runs `args` in a fresh directory holding `files` and returns (verdict, stderr, stdout,
/// seconds).
fn run_case(
    test: &str,
    files: &[(&str, &str)],
    args: &[&str],
) -> (std::process::Output, f64, PathBuf) {
    let dir = common::scratch("robustness", test, files);
    let start = std::time::Instant::now();
    let out = common::ferrocam(&dir, args);
    (out, start.elapsed().as_secs_f64(), dir)
}

/// The inputs that panicked, aborted, hung or printed NaN before: each ends now in one
/// clear error, quickly, naming the figure and the limit.
/// The judge itself: a batch line refused with an error that quotes a non-finite figure
/// (here the `-inf` of an overflowing acceleration) is a clear answer, not a NaN reported
/// as a result, and the other line's result is still checked (it plans and ends at rest).
#[test]
fn a_refused_batch_line_may_quote_a_non_finite_figure() {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("robustness-judge");
    let lines = [
        r#"{"start": {"position": 0}, "target": {"position": 0.1}, "limits": {"torque_rate": 100, "torque": 0.5, "speed": 2}, "inertia": 1e300, "gear": 1e300, "sample_time": 0.001}"#,
        r#"{"start": {"position": 0}, "target": {"position": 0.1}, "limits": {"torque_rate": 1e308, "torque": 1e308, "speed": 2}, "inertia": 1e-300, "gear": 1e300, "sample_time": 0.001}"#,
    ];
    let case = common::fuzz::Case {
        args: vec!["otg".into(), "--batch=b.jsonl".into()],
        files: vec![("b.jsonl".into(), lines.join("\n").into_bytes())],
    };
    let verdict = judge(&binary(), &dir, &case, LIMIT);
    assert!(!verdict.is_defect(), "{verdict:?}");
    // The same run by hand (the judge leaves its files): what the judge had to accept.
    let out = std::process::Command::new(binary())
        .args(["otg", "--batch", "b.jsonl"])
        .current_dir(&dir)
        .output()
        .unwrap();
    let out = String::from_utf8(out.stdout).unwrap();
    let answers: Vec<serde_json::Value> = out
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(answers[0]["ok"], true, "{out}");
    assert_eq!(answers[1]["ok"], false, "{out}");
    assert!(
        answers[1]["error"].as_str().unwrap().contains("-inf "),
        "{out}"
    );
}

#[test]
fn the_known_bad_inputs_end_in_a_clear_error() {
    let cases: &[(&str, &str, &[&str], &str)] = &[
        (
            "huge_t_ab",
            "[cycle]\nt_ab = 1e308\n",
            &["online", "c.toml"],
            "t_ab must be <= 1e6 s, got 1e308",
        ),
        (
            "long_t_ab",
            "[cycle]\nt_ab = 1e5\n",
            &["online", "c.toml"],
            "more than the 1000000 a run may have",
        ),
        (
            "slowdown",
            "[estimation]\nslowdown = 1e6\n",
            &["online", "c.toml"],
            "slowdown must be <= 1e4, got 1000000",
        ),
        (
            "long_slowdown",
            "[estimation]\nslowdown = 1e4\n",
            &["online", "c.toml"],
            "more than the 1000000 a run may have",
        ),
        (
            "cycles",
            "",
            &["online", "--cycles", "4294967295"],
            "the run would take 5.154e12 samples",
        ),
        (
            "stiff",
            "[axis]\nstiffness = 1e12\n",
            &["online", "c.toml"],
            "needs 13406 RK4 sub-steps per sample",
        ),
        (
            "light_rotor",
            "[axis]\nrotor_inertia = 1e-12\n",
            &["simulate", "c.toml"],
            "rotor_inertia must be >= 1e-9 kg·m², got 1e-12",
        ),
        (
            "light_rotor_check",
            "[axis]\nrotor_inertia = 1e-8\n",
            &["check", "c.toml"],
            "fastest mode (stiffness k and damping b on 1/J_r + 1/J_l,min) at 3.999e7 rad/s",
        ),
        (
            "degree",
            "[optimize]\ndegree = 1000\n",
            &["check", "c.toml"],
            "[optimize] degree",
        ),
        (
            "forgetting",
            "[estimator]\nforgetting_factor = nan\n",
            &["check", "c.toml"],
            "forgetting_factor must be in (0, 1], got NaN",
        ),
        (
            "online_cycles",
            "[online]\ncycles = 0\n",
            &["check", "c.toml"],
            "[online] cycles must be >= 3",
        ),
        (
            "estimate_beyond",
            "",
            &["simulate", "--cycles", "1", "--estimate"],
            "--estimate: [simulation] estimation_cycle = 2 is not one of the 1 cycles",
        ),
        (
            "sim_cycles",
            "",
            &["simulate", "--cycles", "4294967295"],
            "more than the 1000000 a run may have",
        ),
        (
            // 2.7·10⁵ CSV rows took 17 s, 2·10⁶ (the old bound) minutes.
            "delta_fine_samples",
            "",
            &["delta", "cycle", "--sample-time", "1e-7"],
            "sample_time must be large enough for at most 100 000 samples of the move, got 1e-7",
        ),
        (
            // Derivatives per master degree overflowed to inf in cam.csv.
            "cam_master_range",
            "",
            &["cam", "--master-range", "1e-300"],
            "--master-range must be in [0.001, 1000000]°, got 1e-300",
        ),
        (
            "bad_flag",
            "",
            &["optimize", "--direction", "sideways"],
            "invalid value 'sideways'",
        ),
    ];
    for (test, config, args, needle) in cases {
        let mut args = args.to_vec();
        args.extend(["--out", "out"]);
        if args[0] == "check" {
            args.truncate(args.len() - 2);
        }
        let (out, seconds, dir) = run_case(test, &[("c.toml", config)], &args);
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{test}: {stderr}");
        let errors: Vec<&str> = stderr
            .lines()
            .filter(|l| l.starts_with("error: "))
            .collect();
        assert_eq!(errors.len(), 1, "{test}: {stderr}");
        assert!(
            errors[0].contains(needle),
            "{test}: `{needle}` missing in {stderr}"
        );
        // Refused before any work (a debug build on a shared machine: generous).
        assert!(seconds < 20.0, "{test}: {seconds} s");
        assert!(!dir.join("out").exists(), "{test}: output written");
    }
}

#[test]
fn a_fifo_is_refused_instead_of_read() {
    let dir = common::scratch("robustness", "fifo", &[]);
    let status = std::process::Command::new("mkfifo")
        .arg(dir.join("c.toml"))
        .status();
    if !status.is_ok_and(|s| s.success()) {
        eprintln!("skipped: no mkfifo here");
        return;
    }
    let stderr = common::fails(&dir, &["check", "c.toml"]);
    assert!(stderr.contains("not a regular file"), "{stderr}");
    // The other files a command reads: a batch file and a motor catalogue (both blocked
    // on the FIFO before).
    for args in [
        &["otg", "--batch", "c.toml"][..],
        &["size", "--catalog", "c.toml", "--out", "out"][..],
    ] {
        let stderr = common::fails(&dir, args);
        assert!(
            stderr.contains("c.toml: not a regular file"),
            "{args:?}: {stderr}"
        );
    }
}

#[test]
fn a_full_stdout_is_an_error_not_a_panic() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        eprintln!("skipped: no /dev/full here");
        return;
    };
    let dir = common::scratch("robustness", "full", &[]);
    let out = std::process::Command::new(env!("CARGO_BIN_EXE_ferrocam"))
        .args(["optimize", "--out", "out"])
        .current_dir(&dir)
        .stdout(full)
        .output()
        .unwrap();
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("error: cannot write to stdout") && !stderr.contains("panicked"),
        "{stderr}"
    );
}

#[test]
fn input_files_as_people_have_them() {
    // A load table with a byte-order mark and CRLF line ends reads like a plain one.
    let rows = "theta_deg,inertia_kgm2\n0,0.002\n60,0.004\n120,0.005\n180,0.002\n";
    let crlf = format!("\u{feff}{}", rows.replace('\n', "\r\n"));
    let config = "\u{feff}[load]\r\nkind = \"table\"\r\npath = \"j.csv\"\r\n";
    let (out, _, _) = run_case(
        "bom_crlf",
        &[("c.toml", config), ("j.csv", &crlf)],
        &["check", "c.toml"],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    // A duplicate column is refused, naming both.
    let dup =
        "theta_deg,inertia_kgm2,inertia_kgm2\n0,0.002,1\n60,0.004,1\n120,0.005,1\n180,0.002,1\n";
    let (out, _, _) = run_case(
        "dup_column",
        &[
            ("c.toml", "[load]\nkind = \"table\"\npath = \"j.csv\"\n"),
            ("j.csv", dup),
        ],
        &["check", "c.toml"],
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{stderr}");
    assert!(
        stderr.contains("j.csv:1: duplicate column `inertia_kgm2` (columns 2 and 3)"),
        "{stderr}"
    );
}

#[test]
fn what_a_command_ignores_is_said() {
    let config = "[online]\ncycles = 7\n[simulation]\ncycles = 2\n";
    let (out, _, _) = run_case(
        "ignored",
        &[("c.toml", config)],
        &[
            "optimize",
            "c.toml",
            "--direction",
            "forward",
            "--out",
            "out",
        ],
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains("note: c.toml: [online], [simulation] are ignored by `ferrocam optimize`"),
        "{stderr}"
    );
}

#[test]
fn simulate_warns_when_the_drive_saturates() {
    let (out, _, _) = run_case(
        "saturation",
        &[],
        &["simulate", "--cycles", "1", "--json", "--out", "out"],
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    // cheb5 backward needs about 63 N·m of the drive's 42 N·m.
    assert!(
        stderr.contains("warning: the drive saturated at its peak torque of 42 N·m in 41 samples of the backward B→A movement of cycle 1"),
        "{stderr}"
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["warnings"].as_array().map(Vec::len), Some(1), "{json}");
}

/// SIGTERM in the middle of writing the output removes the hidden temporaries and exits
/// with 130; nothing half-written appears.
#[cfg(unix)]
#[test]
fn an_interrupted_run_leaves_no_temporary() {
    let dir = common::scratch("robustness", "interrupt", &[]);
    for delay_ms in [200_u64, 600, 1200] {
        let _ = std::fs::remove_dir_all(dir.join("out"));
        let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_ferrocam"))
            .args(["simulate", "--cycles", "40", "--out", "out"])
            .current_dir(&dir)
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::piped())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(delay_ms));
        let _ = std::process::Command::new("kill")
            .args(["-TERM", &child.id().to_string()])
            .status();
        let status = child.wait().unwrap();
        let names: Vec<String> = std::fs::read_dir(dir.join("out"))
            .into_iter()
            .flatten()
            .flatten()
            .map(|e| e.file_name().to_string_lossy().into_owned())
            .collect();
        assert!(
            names.iter().all(|n| !n.contains(".tmp-")),
            "after {delay_ms} ms: {names:?}"
        );
        // Either it finished first (all three files) or it was interrupted (none; exit
        // 130 once the handler is installed, which takes milliseconds after the start).
        if status.success() {
            assert_eq!(names.len(), 3, "{names:?}");
        } else {
            assert!(names.is_empty(), "{status:?}: {names:?}");
            assert!(matches!(status.code(), Some(130) | None), "{status:?}");
        }
    }
}

#[test]
fn bode_warns_below_the_dpr_guideline() {
    // DPR scales with the amplitude: 5 N·m give 0.0567, 1 N·m a fifth of it.
    let (out, _, _) = run_case(
        "dpr",
        &[("c.toml", "[estimation]\namplitude = 1.0\n")],
        &["bode", "c.toml", "--json", "--out", "out"],
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success(), "{stderr}");
    assert!(
        stderr.contains("warning: the injection gives DPR = 0.0113"),
        "{stderr}"
    );
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["warnings"].as_array().map(Vec::len), Some(1), "{json}");
}

/// A friction map without a fast run (or a bin the fast run misses) leaves the fast cells
/// empty instead of writing NaN into `friction.csv`.
#[test]
fn a_friction_bin_without_fast_samples_has_empty_cells() {
    let mut trace = "t,position_rad,speed_rad_s,torque_nm\n".to_owned();
    for n in 0..2000 {
        let t = n as f64 * 2.5e-4;
        let p = 0.4 * t;
        trace.push_str(&format!("{t},{p},0.4,{}\n", 0.3 + 0.1 * (10.0 * p).sin()));
    }
    let (out, _, dir) = run_case(
        "friction_empty",
        &[("slow.csv", &trace)],
        &["identify", "friction", "slow.csv", "--out", "out"],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let csv = std::fs::read_to_string(dir.join("out/friction.csv")).unwrap();
    let row = csv.lines().nth(1).unwrap();
    assert!(row.ends_with(",,,0") && !csv.contains("NaN"), "{row}");
}

/// A delta motor of 13.5 rpm: the path integral split intervals of adjacent floats into
/// themselves until the stack overflowed (an abort); now a result or one clear error.
#[test]
fn a_slow_delta_motor_does_not_overflow_the_stack() {
    let robot = "[robot]\nr0 = 0.2\nr1 = 0.35\nr2 = 0.8\nr3 = 0.05\nbeta_deg = 0.0\nupper_inertia = 0.22\nupper_mass = 0.6\nupper_com = 0.15\nlower_mass = 0.17\nlower_inertia = 0.01922\nplate_mass = 0.4\npayload_mass = 0.5\ngear = 33.0\nmotor_peak_torque = 3.0\nmotor_torque_rate = 2000.0\nmotor_max_speed_rpm = 13.549799332664085\n";
    let (out, _, _) = run_case(
        "slow_delta",
        &[("c.toml", robot)],
        &["delta", "cycle", "c.toml", "--json", "--out", "out"],
    );
    let stderr = String::from_utf8_lossy(&out.stderr);
    match out.status.code() {
        Some(0) => {
            let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
            assert!(json["cycle_time_s"].as_f64().unwrap() > 0.0, "{json}");
        }
        Some(1) => assert_eq!(
            stderr.lines().filter(|l| l.starts_with("error: ")).count(),
            1
        ),
        other => panic!("{other:?}: {stderr}"),
    }
}
