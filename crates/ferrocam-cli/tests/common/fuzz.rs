//! A generator of bad and extreme inputs for every command and file format, and the judge
//! of what a run did with one.
//!
//! A [`Case`] is a command line and the files it reads (config TOML, load table CSV,
//! trace CSV), built by [`case`] from the tables below. A command is added by one entry
//! in [`COMMANDS`] (its name, the flags it takes with the kind of value each has, and
//! whether it reads a trace); a config key by one entry in [`KEYS`].
//!
//! [`judge`] runs a case in a fresh directory and sorts the outcome into a [`Verdict`]:
//! a result (exit 0, no NaN printed, valid JSON with `--json`) or a clear error (exit 1,
//! exactly one `error:` line) is fine; a panic, an abort or another signal, a run past the
//! time limit, another exit code, an unclear error, a NaN or infinity reported with exit 0,
//! or a temporary file left in the output directory is a defect.

use std::fmt::Write as _;
use std::io::Read as _;
use std::path::Path;
use std::process::{Command as Process, Stdio};
use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::sample::select;

/// The kind of value a config key or a flag takes.
#[derive(Debug, Clone, Copy)]
pub enum Kind {
    /// A real number.
    Float,
    /// A whole number (cycles, degrees, counts).
    Int,
    /// `true`/`false`.
    Bool,
    /// One of the names (the generator adds a wrong one).
    Choice(&'static [&'static str]),
    /// An array of reals.
    Floats,
    /// A flag without value.
    Switch,
    /// `F@CYCLE`.
    MassChange,
}

/// A command under test.
pub struct CommandSpec {
    /// The subcommand.
    pub name: &'static str,
    /// Whether it takes a config file as its first argument (else `--config`).
    pub config_positional: bool,
    /// Whether it reads a trace (`estimate TRACE`).
    pub trace: bool,
    /// Its flags and their values.
    pub flags: &'static [(&'static str, Kind)],
}

/// Every command the generator drives (`otg` is added by its owner the same way).
pub const COMMANDS: &[CommandSpec] = &[
    CommandSpec {
        name: "check",
        config_positional: true,
        trace: false,
        flags: &[],
    },
    CommandSpec {
        name: "optimize",
        config_positional: true,
        trace: false,
        flags: &[
            ("--degree", Kind::Int),
            (
                "--direction",
                Kind::Choice(&["forward", "backward", "both"]),
            ),
            ("--json", Kind::Switch),
        ],
    },
    CommandSpec {
        name: "simulate",
        config_positional: true,
        trace: false,
        flags: &[
            ("--cycles", Kind::Int),
            ("--profile", Kind::Choice(&["cheb5", "optimized"])),
            ("--noise", Kind::Switch),
            ("--estimate", Kind::Switch),
            ("--json", Kind::Switch),
        ],
    },
    CommandSpec {
        name: "online",
        config_positional: true,
        trace: false,
        flags: &[
            ("--cycles", Kind::Int),
            ("--degree", Kind::Int),
            ("--mass-change", Kind::MassChange),
            ("--json", Kind::Switch),
        ],
    },
    CommandSpec {
        name: "estimate",
        config_positional: false,
        trace: true,
        flags: &[("--frequency", Kind::Float), ("--json", Kind::Switch)],
    },
    CommandSpec {
        name: "bode",
        config_positional: true,
        trace: false,
        flags: &[("--json", Kind::Switch)],
    },
];

/// Config keys the generator sets: (section, key, kind).
pub const KEYS: &[(&str, &str, Kind)] = &[
    ("cycle", "stroke_deg", Kind::Float),
    ("cycle", "t_ab", Kind::Float),
    ("cycle", "t_b", Kind::Float),
    ("cycle", "t_ba", Kind::Float),
    ("cycle", "t_a", Kind::Float),
    ("axis", "rotor_inertia", Kind::Float),
    ("axis", "peak_torque", Kind::Float),
    ("axis", "sample_time", Kind::Float),
    ("axis", "stiffness", Kind::Float),
    ("axis", "damping", Kind::Float),
    ("optimize", "degree", Kind::Int),
    (
        "optimize",
        "direction",
        Kind::Choice(&["forward", "backward", "both"]),
    ),
    ("optimize", "include_load_torque", Kind::Bool),
    ("controller", "position_gain", Kind::Float),
    ("controller", "speed_gain", Kind::Float),
    ("controller", "integral_gain", Kind::Float),
    ("estimation", "frequency", Kind::Float),
    ("estimation", "amplitude", Kind::Float),
    ("estimation", "slowdown", Kind::Float),
    (
        "simulation",
        "plant",
        Kind::Choice(&["two-mass", "one-mass"]),
    ),
    ("simulation", "cycles", Kind::Int),
    ("simulation", "feedforward", Kind::Bool),
    ("simulation", "estimation_cycle", Kind::Int),
    ("simulation", "settle_tolerance", Kind::Float),
    ("simulation", "max_settle_time", Kind::Float),
    ("simulation", "noise", Kind::Bool),
    ("simulation", "encoder_counts", Kind::Int),
    ("simulation", "torque_noise", Kind::Float),
    ("simulation", "seed", Kind::Int),
    ("estimator", "degree", Kind::Int),
    (
        "estimator",
        "selection",
        Kind::Choice(&["auto", "lower", "switching"]),
    ),
    ("estimator", "threshold_factor", Kind::Float),
    ("estimator", "start_on_upper", Kind::Bool),
    ("estimator", "forgetting_factor", Kind::Float),
    ("estimator", "initial_variance", Kind::Float),
    ("online", "cycles", Kind::Int),
    ("online", "degree", Kind::Int),
    ("online", "noise", Kind::Bool),
    ("online", "mass_change", Kind::Float),
    ("online", "mass_change_cycle", Kind::Int),
    (
        "online",
        "mass_change_phase",
        Kind::Choice(&["forward", "rest-b", "backward", "rest-a"]),
    ),
    ("online", "mass_change_offset", Kind::Float),
    ("online", "rms_rise", Kind::Float),
    ("online", "every", Kind::Int),
];

/// Reals that break arithmetic: zero, signs, tiny and huge magnitudes, NaN and infinities,
/// and the reference values scaled by a random factor.
fn extreme_float() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => select(vec![
            0.0,
            -0.0,
            -1.0,
            1e-300,
            1e-12,
            1e-7,
            1e6,
            1e12,
            1e300,
            f64::MAX,
            -1e300,
            f64::NAN,
            f64::INFINITY,
            f64::NEG_INFINITY,
        ]),
        2 => -10.0..10.0_f64,
        2 => (-12..12_i32, 1.0..10.0_f64).prop_map(|(e, m)| m * 10f64.powi(e)),
    ]
}

/// Whole numbers around the edges (kept small or refused-large so that valid runs stay
/// short in a debug build).
fn extreme_int() -> impl Strategy<Value = i64> {
    select(vec![
        -1,
        0,
        1,
        2,
        3,
        4,
        5,
        7,
        9,
        16,
        31,
        32,
        1000,
        4_294_967_295,
        4_294_967_296,
        i64::MAX,
    ])
}

fn toml_float(v: f64) -> String {
    if v.is_nan() {
        "nan".into()
    } else if v.is_infinite() {
        if v > 0.0 { "inf".into() } else { "-inf".into() }
    } else {
        format!("{v:?}")
    }
}

/// A TOML value of `kind`, sometimes of the wrong type.
fn toml_value(kind: Kind) -> BoxedStrategy<String> {
    let wrong = select(vec!["\"text\"", "true", "[]", "{}", "-1"]).prop_map(str::to_owned);
    let right: BoxedStrategy<String> = match kind {
        Kind::Float => extreme_float().prop_map(toml_float).boxed(),
        Kind::Int => extreme_int().prop_map(|i| i.to_string()).boxed(),
        Kind::Bool => any::<bool>().prop_map(|b| b.to_string()).boxed(),
        Kind::Choice(names) => select(names.to_vec())
            .prop_map(|n| format!("\"{n}\""))
            .boxed(),
        Kind::Floats => proptest::collection::vec(extreme_float(), 0..20)
            .prop_map(|v| {
                format!(
                    "[{}]",
                    v.into_iter().map(toml_float).collect::<Vec<_>>().join(", ")
                )
            })
            .boxed(),
        Kind::Switch | Kind::MassChange => Just(String::new()).boxed(),
    };
    prop_oneof![9 => right, 1 => wrong].boxed()
}

/// A flag's value on the command line.
fn flag_value(kind: Kind) -> BoxedStrategy<Option<String>> {
    match kind {
        Kind::Switch => Just(None).boxed(),
        Kind::Float => extreme_float().prop_map(|v| Some(format!("{v}"))).boxed(),
        Kind::Int => extreme_int().prop_map(|v| Some(v.to_string())).boxed(),
        Kind::Choice(names) => prop_oneof![9 => select(names.to_vec()).prop_map(str::to_owned), 1 => Just("sideways".to_owned())]
            .prop_map(Some)
            .boxed(),
        Kind::MassChange => (extreme_float(), extreme_int())
            .prop_map(|(f, c)| Some(format!("{f}@{c}")))
            .boxed(),
        Kind::Bool | Kind::Floats => Just(Some("x".to_owned())).boxed(),
    }
}

/// A load table: a few rows of a smooth load, then mutations — a byte-order mark, CRLF
/// line ends, a duplicate or unknown column, a NaN, a huge or negative value, unsorted or
/// duplicate angles, too few rows, degrees that do not cover the stroke, binary garbage.
fn load_table() -> impl Strategy<Value = Vec<u8>> {
    (
        4..400_usize,
        any::<bool>(),
        any::<bool>(),
        select(vec![
            "none", "bom", "dup", "unknown", "nan", "huge", "negative", "unsorted", "repeat",
            "short", "garbage", "empty", "torque",
        ]),
        0.0..200.0_f64,
    )
        .prop_map(|(rows, bom, crlf, mutation, span)| {
            let mut header = "theta_deg,inertia_kgm2".to_owned();
            if mutation == "dup" {
                header.push_str(",inertia_kgm2");
            } else if mutation == "unknown" {
                header.push_str(",mass");
            } else if mutation == "torque" {
                header.push_str(",load_torque_nm");
            }
            let mut text = String::new();
            if bom || mutation == "bom" {
                text.push('\u{feff}');
            }
            text.push_str(&header);
            text.push('\n');
            let rows = if mutation == "short" { 3 } else { rows };
            let end = if span < 20.0 { span } else { 180.0 };
            for i in 0..rows {
                let theta = end * i as f64 / (rows - 1).max(1) as f64;
                let mut inertia = 0.004 + 0.002 * theta.to_radians().sin();
                match mutation {
                    "nan" if i == rows / 2 => inertia = f64::NAN,
                    "huge" if i == rows / 2 => inertia = 1e300,
                    "negative" if i == rows / 2 => inertia = -0.001,
                    _ => {}
                }
                let theta = match mutation {
                    "unsorted" if i == rows / 2 => theta - 50.0,
                    "repeat" if i == rows / 2 => end * (i - 1) as f64 / (rows - 1).max(1) as f64,
                    _ => theta,
                };
                let _ = write!(text, "{theta},{inertia}");
                if matches!(mutation, "dup" | "unknown" | "torque") {
                    let _ = write!(text, ",{}", theta.to_radians().cos());
                }
                text.push('\n');
            }
            let mut bytes = if crlf {
                text.replace('\n', "\r\n").into_bytes()
            } else {
                text.into_bytes()
            };
            if mutation == "garbage" {
                bytes = vec![0xff, 0xfe, 0x00, b',', 0x80, b'\n', 0x00];
            } else if mutation == "empty" {
                bytes.clear();
            }
            bytes
        })
}

/// The `[load]` section: every kind, with extreme parameters.
fn load_section() -> BoxedStrategy<String> {
    prop_oneof![
        Just("[load]\nkind = \"reference\"\n".to_owned()),
        Just("[load]\nkind = \"table\"\npath = \"j.csv\"\n".to_owned()),
        toml_value(Kind::Floats)
            .prop_map(|c| format!("[load]\nkind = \"polynomial\"\ncoefficients = {c}\n")),
        (toml_value(Kind::Float), toml_value(Kind::Float)).prop_map(|(j, t)| format!(
            "[load]\nkind = \"constant\"\ninertia = {j}\ntorque = {t}\n"
        )),
        (
            select(vec![
                "crank_radius",
                "rod_length",
                "rod_com",
                "rod_mass",
                "rod_inertia",
                "sledge_mass",
                "crank_inertia",
                "offset"
            ]),
            toml_value(Kind::Float)
        )
            .prop_map(|(k, v)| format!("[load]\nkind = \"slider-crank\"\n{k} = {v}\n")),
        Just("[load]\nkind = \"slider-crank\"\ngravity = [-9.81, 0.0]\n".to_owned()),
    ]
    .boxed()
}

/// A config: a few keys set to extreme values and perhaps a load, sometimes with a
/// byte-order mark or CRLF line ends.
fn config_text() -> impl Strategy<Value = Vec<u8>> {
    (
        proptest::collection::vec(
            (0..KEYS.len()).prop_flat_map(|i| toml_value(KEYS[i].2).prop_map(move |v| (i, v))),
            1..3,
        ),
        proptest::option::of(load_section()),
        any::<bool>(),
        any::<bool>(),
    )
        .prop_map(|(keys, load, bom, crlf)| {
            let mut sections: Vec<(&str, String)> = Vec::new();
            for (i, value) in keys {
                let (section, key, _) = KEYS[i];
                let line = format!("{key} = {value}\n");
                match sections
                    .iter_mut()
                    .find(|(s, text)| *s == section && !text.contains(&format!("{key} =")))
                {
                    Some((_, text)) => text.push_str(&line),
                    None => sections.push((section, line)),
                }
            }
            let mut text = String::new();
            if bom {
                text.push('\u{feff}');
            }
            for (section, body) in sections {
                let _ = write!(text, "[{section}]\n{body}");
            }
            if let Some(load) = load {
                text.push_str(&load);
            }
            if crlf {
                text = text.replace('\n', "\r\n");
            }
            text.into_bytes()
        })
}

/// A recorded trace of the reference axis at rest in B, an 80 Hz estimation movement
/// B → A and rest in A (the modulus of the two-mass model gives the speed), then
/// mutations: no injection, positions in degrees, a gap, a NaN, duplicate columns, a
/// byte-order mark, CRLF, new or old column names.
fn trace() -> impl Strategy<Value = Vec<u8>> {
    (
        select(vec![
            "none", "silent", "degrees", "gap", "nan", "dup", "huge", "short", "outside",
        ]),
        any::<bool>(),
        any::<bool>(),
        any::<bool>(),
    )
        .prop_map(|(mutation, bom, crlf, old_names)| {
            use ferrocam::load::Load as _;
            let axis = ferrocam::reference::axis();
            let load = ferrocam::reference::load();
            let stroke = ferrocam::reference::STROKE;
            let omega = 2.0 * std::f64::consts::PI * 80.0;
            let (rest, movement): (usize, usize) =
                (100, if mutation == "short" { 60 } else { 1200 });
            let mut text = String::new();
            if bom {
                text.push('\u{feff}');
            }
            text.push_str(if old_names {
                "t,theta,speed,torque,x_est"
            } else if mutation == "degrees" {
                "t_s,theta_deg,speed_rad_s,torque_nm,x_est"
            } else {
                "t_s,theta_rad,speed_rad_s,torque_nm,x_est"
            });
            if mutation == "dup" {
                text.push_str(",torque_nm");
            }
            text.push('\n');
            for n in 0..rest + movement + rest {
                if mutation == "gap" && n == rest {
                    continue;
                }
                let s = (n.saturating_sub(rest) as f64 / movement as f64).min(1.0);
                let mut theta = stroke * 0.5 * (1.0 + (std::f64::consts::PI * s).cos());
                let estimating = n + 50 >= rest && n < rest + movement;
                let amplitude = if mutation == "silent" { 0.0 } else { 5.0 };
                let injection = if estimating {
                    amplitude * (omega * n as f64 * axis.sample_time).sin()
                } else {
                    0.0
                };
                let m = ferrocam::freq::modulus(
                    axis.rotor_inertia,
                    load.inertia(theta).0,
                    axis.stiffness,
                    axis.damping,
                    omega,
                );
                let mut speed = m * injection;
                if mutation == "nan" && n == rest + 10 {
                    speed = f64::NAN;
                }
                if mutation == "huge" && n == rest + 10 {
                    speed = 1e300;
                }
                if mutation == "degrees" || mutation == "outside" {
                    theta = theta.to_degrees();
                }
                let _ = write!(
                    text,
                    "{},{theta},{speed},{injection},{}",
                    n as f64 * axis.sample_time,
                    u8::from(estimating)
                );
                if mutation == "dup" {
                    text.push_str(",0");
                }
                text.push('\n');
            }
            if crlf {
                text = text.replace('\n', "\r\n");
            }
            text.into_bytes()
        })
}

/// One run to judge: the command line (in a fresh directory) and the files it reads.
#[derive(Debug, Clone)]
pub struct Case {
    /// Arguments after `ferrocam`.
    pub args: Vec<String>,
    /// (name, content) of the files written into the directory first.
    pub files: Vec<(String, Vec<u8>)>,
}

/// Cases for `commands` (indices into [`COMMANDS`]).
pub fn case(commands: Vec<usize>) -> impl Strategy<Value = Case> {
    (
        select(commands),
        config_text(),
        load_table(),
        trace(),
        any::<bool>(),
        proptest::collection::vec((any::<prop::sample::Index>(), any::<u64>()), 0..3),
    )
        .prop_flat_map(|(c, config, table, trace, with_config, picks)| {
            let spec = &COMMANDS[c];
            let flags: Vec<BoxedStrategy<(usize, Option<String>)>> = picks
                .iter()
                .filter(|_| !spec.flags.is_empty())
                .map(|(index, _)| {
                    let f = index.index(spec.flags.len());
                    flag_value(spec.flags[f].1)
                        .prop_map(move |v| (f, v))
                        .boxed()
                })
                .collect();
            (Just((c, config, table, trace, with_config)), flags)
        })
        .prop_map(|((c, config, table, trace, with_config), flags)| {
            let spec = &COMMANDS[c];
            let mut args = vec![spec.name.to_owned()];
            if spec.trace {
                args.push("trace.csv".into());
            }
            if with_config {
                if !spec.config_positional {
                    args.push("--config".into());
                }
                args.push("c.toml".into());
            }
            let mut seen = Vec::new();
            for (f, value) in flags {
                // Each flag once (clap refuses repeats, which says nothing new), its value
                // attached so that a negative number is not read as a flag.
                if seen.contains(&f) {
                    continue;
                }
                seen.push(f);
                let flag = spec.flags[f].0;
                args.push(value.map_or_else(|| flag.to_owned(), |v| format!("{flag}={v}")));
            }
            if spec.name != "check" {
                args.extend(["--out".to_owned(), "out".to_owned()]);
            }
            Case {
                args,
                files: vec![
                    ("c.toml".into(), config),
                    ("j.csv".into(), table),
                    ("trace.csv".into(), trace),
                ],
            }
        })
}

/// What a run did with a case.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Verdict {
    /// Exit 0 with a clean result.
    Result,
    /// Exit 1 with one clear `error:` line.
    Error,
    /// A panic (exit 101).
    Panic(String),
    /// Killed by a signal (an abort on allocation, a crash).
    Signal(String),
    /// Still running at the time limit.
    Hang,
    /// An exit code other than 0, 1, 101.
    Exit(i32),
    /// Exit 1 without exactly one `error:` line.
    UnclearError(String),
    /// Exit 0 with NaN, infinity or invalid JSON in the output.
    WrongResult(String),
    /// A hidden temporary left in the output directory.
    Leftover(String),
}

impl Verdict {
    /// Whether this is a defect.
    pub fn is_defect(&self) -> bool {
        !matches!(self, Self::Result | Self::Error)
    }

    /// The class name for counts.
    pub fn class(&self) -> &'static str {
        match self {
            Self::Result => "result",
            Self::Error => "clear error",
            Self::Panic(_) => "panic",
            Self::Signal(_) => "abort/signal",
            Self::Hang => "hang",
            Self::Exit(_) => "other exit code",
            Self::UnclearError(_) => "unclear error",
            Self::WrongResult(_) => "NaN/invalid result",
            Self::Leftover(_) => "temporary left",
        }
    }
}

/// Runs `case` with `binary` in `dir` (emptied first), killing it after `limit`.
pub fn judge(binary: &Path, dir: &Path, case: &Case, limit: Duration) -> Verdict {
    let _ = std::fs::remove_dir_all(dir);
    std::fs::create_dir_all(dir).unwrap();
    for (name, content) in &case.files {
        std::fs::write(dir.join(name), content).unwrap();
    }
    let mut child = Process::new(binary)
        .args(&case.args)
        .current_dir(dir)
        .env_remove("RUST_BACKTRACE")
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let (mut out, mut err) = (child.stdout.take().unwrap(), child.stderr.take().unwrap());
    let reader = std::thread::spawn(move || {
        let mut o = String::new();
        let _ = out.read_to_string(&mut o);
        o
    });
    let err_reader = std::thread::spawn(move || {
        let mut e = String::new();
        let _ = err.read_to_string(&mut e);
        e
    });
    let start = Instant::now();
    let status = loop {
        if let Some(status) = child.try_wait().unwrap() {
            break Some(status);
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            break None;
        }
        std::thread::sleep(Duration::from_millis(5));
    };
    let (stdout, stderr) = (reader.join().unwrap(), err_reader.join().unwrap());
    let Some(status) = status else {
        return Verdict::Hang;
    };
    let leftover = std::fs::read_dir(dir.join("out"))
        .into_iter()
        .flatten()
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .find(|n| n.contains(".tmp-"));
    if let Some(name) = leftover {
        return Verdict::Leftover(name);
    }
    let Some(code) = status.code() else {
        return Verdict::Signal(format!("{status:?} {}", last_lines(&stderr)));
    };
    match code {
        0 => {
            let bad_number = ["NaN", "inf "].iter().find(|w| stdout.contains(*w));
            if let Some(w) = bad_number {
                return Verdict::WrongResult(format!("`{w}` in: {}", last_lines(&stdout)));
            }
            if case.args.iter().any(|a| a == "--json") {
                for line in stdout.lines() {
                    let Ok(value) = serde_json::from_str::<serde_json::Value>(line) else {
                        return Verdict::WrongResult(format!("not JSON: {line}"));
                    };
                    if let Some(key) = null_figure(&value) {
                        return Verdict::WrongResult(format!("`{key}` is null (NaN) in: {line}"));
                    }
                }
            }
            Verdict::Result
        }
        1 => {
            let errors = stderr.lines().filter(|l| l.starts_with("error: ")).count();
            if errors == 1 && !stderr.contains("panicked") {
                Verdict::Error
            } else {
                Verdict::UnclearError(last_lines(&stderr))
            }
        }
        101 => Verdict::Panic(last_lines(&stderr)),
        other => Verdict::Exit(other),
    }
}

/// Fields that are null when there is nothing to report (no optimized cycle, no change,
/// an estimation without a fit); any other null is a NaN serde_json could not write.
const OPTIONAL_FIELDS: &[&str] = &[
    "optimized_cycle",
    "online_vs_cycle1",
    "online_over_offline_rms",
    "estimate",
    "solve_time_s",
    "applied_from",
    "mass_change",
    "estimation_cycle",
    "online_vs_cheb5",
    "offline_vs_cheb5",
    "normalized_rms_error",
    "rms_error_vs_reference",
];

/// The first key whose value is null without being optional.
fn null_figure(value: &serde_json::Value) -> Option<String> {
    match value {
        serde_json::Value::Object(map) => map.iter().find_map(|(key, v)| {
            if v.is_null() {
                (!OPTIONAL_FIELDS.contains(&key.as_str())).then(|| key.clone())
            } else {
                null_figure(v)
            }
        }),
        serde_json::Value::Array(items) => items.iter().find_map(|v| {
            if v.is_null() {
                Some("an array element".to_owned())
            } else {
                null_figure(v)
            }
        }),
        _ => None,
    }
}

fn last_lines(text: &str) -> String {
    let lines: Vec<&str> = text.lines().collect();
    lines[lines.len().saturating_sub(3)..].join(" | ")
}
