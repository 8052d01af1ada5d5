//! A generator of bad and extreme inputs for every command and file format, and the judge
//! of what a run did with one.
//!
//! A [`Case`] is a command line and the files it reads (config TOML with every section, load
//! table CSV, estimation trace CSV, `otg --batch` JSON lines with loads and tables, delta
//! plate path CSV, identification traces, motor catalogue), built by [`case`] from the
//! tables below. A command is added by one entry in [`COMMANDS`] (its words, how it takes
//! the config, its positional arguments, its required and other flags with the kind of
//! value each has); a config key by one entry in [`KEYS`].
//!
//! [`judge`] runs a case in a fresh directory and sorts the outcome into a [`Verdict`]:
//! a result (exit 0, no NaN printed or written to a CSV file, valid JSON with `--json` and
//! `--batch`, every batch line answered, an `otg` move that reaches its target within its
//! limits) or a clear error (exit 1, exactly one `error:` line) is fine; a panic, an abort
//! or another signal, a run past the time limit, another exit code, an unclear error, a
//! wrong result with exit 0, or a temporary file left in the output directory is a defect.

use std::fmt::Write as _;
use std::io::Read as _;
use std::path::Path;
use std::process::{Command as Process, Stdio};
use std::time::{Duration, Instant};

use proptest::prelude::*;
use proptest::sample::select;

/// The kind of value a config key, a flag or a positional argument takes.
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
    /// `X,Y,Z`: a plate position \[m\] or joint angles \[rad\], sometimes malformed.
    Triple,
    /// `A..B`, sometimes malformed.
    Range,
    /// A list of whole numbers `1,2,3`, sometimes malformed.
    Ints,
    /// The name of one of the case's files (sometimes a missing file, a directory or a
    /// file of another format).
    File(&'static str),
}

/// How a command takes its config file.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum ConfigArg {
    /// As its first argument.
    Positional,
    /// With `--config`.
    Flag,
    /// Not at all.
    None,
}

/// A command under test.
pub struct CommandSpec {
    /// The subcommand and its fixed arguments (`["delta", "ik"]`, `["otg", "--batch",
    /// "b.jsonl"]`).
    pub name: &'static [&'static str],
    /// How it takes a config file (given in half the cases).
    pub config: ConfigArg,
    /// Its positional arguments after the config.
    pub positional: &'static [Kind],
    /// Flags it needs: each given in 19 of 20 cases.
    pub required: &'static [(&'static str, Kind)],
    /// Its other flags and their values: none to three of them per case.
    pub flags: &'static [(&'static str, Kind)],
    /// Whether it writes files (takes `--out`).
    pub out: bool,
}

const NO_KINDS: &[Kind] = &[];
const NO_FLAGS: &[(&str, Kind)] = &[];

/// The flags that describe one `otg` case (with or without a config).
const OTG_CASE_FLAGS: &[(&str, Kind)] = &[
    ("--to", Kind::Float),
    ("--from", Kind::Float),
    ("--from-deg", Kind::Float),
    ("--from-speed", Kind::Float),
    ("--from-torque", Kind::Float),
    ("--to-speed", Kind::Float),
    ("--inertia", Kind::Float),
    ("--gear", Kind::Float),
    ("--load-torque", Kind::Float),
    ("--torque-rate-limit", Kind::Float),
    ("--torque-limit", Kind::Float),
    ("--speed-limit", Kind::Float),
    ("--sample-time", Kind::Float),
    ("--mode", Kind::Choice(&["sampled", "continuous"])),
    ("--json", Kind::Switch),
    ("--stroke", Kind::Switch),
];

/// The column-name flags of the identification commands, with names the trace has and one
/// it lacks.
const ID_COLUMNS: Kind = Kind::Choice(&["t", "u", "y", "position_rad", "speed_rad_s", "torque_nm"]);

/// Every command the generator drives: every subcommand of `ferrocam --help`, `otg` in
/// each of its modes (flags, config, `--stroke`, `--batch`).
pub const COMMANDS: &[CommandSpec] = &[
    CommandSpec {
        name: &["check"],
        config: ConfigArg::Positional,
        positional: NO_KINDS,
        required: NO_FLAGS,
        flags: NO_FLAGS,
        out: false,
    },
    CommandSpec {
        name: &["optimize"],
        config: ConfigArg::Positional,
        positional: NO_KINDS,
        required: NO_FLAGS,
        flags: &[
            ("--degree", Kind::Int),
            (
                "--direction",
                Kind::Choice(&["forward", "backward", "both"]),
            ),
            ("--json", Kind::Switch),
        ],
        out: true,
    },
    CommandSpec {
        name: &["simulate"],
        config: ConfigArg::Positional,
        positional: NO_KINDS,
        required: NO_FLAGS,
        flags: &[
            ("--cycles", Kind::Int),
            ("--profile", Kind::Choice(&["cheb5", "optimized"])),
            ("--noise", Kind::Switch),
            ("--estimate", Kind::Switch),
            ("--json", Kind::Switch),
        ],
        out: true,
    },
    CommandSpec {
        name: &["simulate"],
        config: ConfigArg::Positional,
        positional: NO_KINDS,
        required: &[(
            "--excitation",
            Kind::Choice(&["prbs", "sine", "constant-speed"]),
        )],
        flags: &[
            ("--duration", Kind::Float),
            ("--centre-deg", Kind::Float),
            ("--torque-amplitude", Kind::Float),
            ("--hold", Kind::Int),
            ("--register-bits", Kind::Int),
            ("--prbs-seed", Kind::Int),
            ("--position-gain", Kind::Float),
            ("--speed-gain", Kind::Float),
            ("--amplitude", Kind::Float),
            ("--frequency", Kind::Float),
            ("--speed", Kind::Float),
            ("--noise", Kind::Switch),
            ("--json", Kind::Switch),
        ],
        out: true,
    },
    CommandSpec {
        name: &["online"],
        config: ConfigArg::Positional,
        positional: NO_KINDS,
        required: NO_FLAGS,
        flags: &[
            ("--cycles", Kind::Int),
            ("--degree", Kind::Int),
            ("--mass-change", Kind::MassChange),
            ("--json", Kind::Switch),
        ],
        out: true,
    },
    CommandSpec {
        name: &["estimate"],
        config: ConfigArg::Flag,
        positional: &[Kind::File("trace.csv")],
        required: NO_FLAGS,
        flags: &[
            ("--frequency", Kind::Float),
            ("--json", Kind::Switch),
            (
                "--position-column",
                Kind::Choice(&["theta_rad", "theta_deg", "theta", "x_est"]),
            ),
            ("--estimating-column", Kind::Choice(&["x_est", "t_s"])),
        ],
        out: true,
    },
    CommandSpec {
        name: &["bode"],
        config: ConfigArg::Positional,
        positional: NO_KINDS,
        required: NO_FLAGS,
        flags: &[("--json", Kind::Switch)],
        out: true,
    },
    CommandSpec {
        name: &["demo"],
        config: ConfigArg::None,
        positional: NO_KINDS,
        required: NO_FLAGS,
        flags: &[("--json", Kind::Switch)],
        out: true,
    },
    CommandSpec {
        name: &["otg"],
        config: ConfigArg::Positional,
        positional: NO_KINDS,
        required: &[("--to-deg", Kind::Float)],
        flags: OTG_CASE_FLAGS,
        out: true,
    },
    CommandSpec {
        name: &["otg", "--stroke"],
        config: ConfigArg::Positional,
        positional: NO_KINDS,
        required: NO_FLAGS,
        flags: &[
            ("--torque-rate-limit", Kind::Float),
            ("--torque-limit", Kind::Float),
            ("--speed-limit", Kind::Float),
            ("--json", Kind::Switch),
            ("--mode", Kind::Choice(&["sampled", "continuous"])),
        ],
        out: false,
    },
    CommandSpec {
        name: &["otg"],
        config: ConfigArg::None,
        positional: NO_KINDS,
        required: &[("--batch", Kind::File("b.jsonl"))],
        flags: &[("--to", Kind::Float), ("--json", Kind::Switch)],
        out: false,
    },
    CommandSpec {
        name: &["delta", "ik"],
        config: ConfigArg::Positional,
        positional: &[Kind::Triple],
        required: NO_FLAGS,
        flags: &[("--json", Kind::Switch)],
        out: false,
    },
    CommandSpec {
        name: &["delta", "fk"],
        config: ConfigArg::Positional,
        positional: &[Kind::Triple],
        required: NO_FLAGS,
        flags: &[("--json", Kind::Switch)],
        out: false,
    },
    CommandSpec {
        name: &["delta", "dynamics"],
        config: ConfigArg::Positional,
        positional: &[Kind::File("path.csv")],
        required: NO_FLAGS,
        flags: &[
            ("--min-conditioning", Kind::Float),
            ("--json", Kind::Switch),
        ],
        out: true,
    },
    CommandSpec {
        name: &["delta", "move"],
        config: ConfigArg::Positional,
        positional: NO_KINDS,
        required: &[("--from", Kind::Triple), ("--to", Kind::Triple)],
        flags: &[
            ("--torque-rate-limit", Kind::Switch),
            ("--worst-case", Kind::Switch),
            ("--joint-line", Kind::Switch),
            ("--sample-time", Kind::Float),
            ("--json", Kind::Switch),
        ],
        out: true,
    },
    CommandSpec {
        name: &["delta", "cycle"],
        config: ConfigArg::Positional,
        positional: NO_KINDS,
        required: NO_FLAGS,
        flags: &[
            ("--payload-range", Kind::Range),
            ("--points", Kind::Int),
            ("--torque-rate-limit", Kind::Switch),
            ("--sample-time", Kind::Float),
            ("--json", Kind::Switch),
        ],
        out: true,
    },
    CommandSpec {
        name: &["size"],
        config: ConfigArg::Positional,
        positional: NO_KINDS,
        required: NO_FLAGS,
        flags: &[
            ("--catalog", Kind::File("motors.toml")),
            ("--gear", Kind::Range),
            ("--json", Kind::Switch),
        ],
        out: true,
    },
    CommandSpec {
        name: &["cam"],
        config: ConfigArg::Positional,
        positional: NO_KINDS,
        required: NO_FLAGS,
        flags: &[
            ("--points", Kind::Int),
            ("--master-range", Kind::Float),
            ("--units", Kind::Choice(&["deg", "mm", "counts"])),
            ("--json", Kind::Switch),
        ],
        out: true,
    },
    CommandSpec {
        name: &["identify", "arx"],
        config: ConfigArg::None,
        positional: &[Kind::File("id.csv")],
        required: NO_FLAGS,
        flags: &[
            ("--orders", Kind::Ints),
            ("--iv", Kind::File("id2.csv")),
            ("--iv-orders", Kind::Ints),
            ("--instrument-order", Kind::Int),
            ("--validate", Kind::File("id2.csv")),
            ("--input-column", ID_COLUMNS),
            ("--output-column", ID_COLUMNS),
            ("--json", Kind::Switch),
        ],
        out: true,
    },
    CommandSpec {
        name: &["identify", "pendulum"],
        config: ConfigArg::None,
        positional: NO_KINDS,
        required: &[
            ("--total-time", Kind::Float),
            ("--count", Kind::Float),
            ("--mass", Kind::Float),
            ("--com", Kind::Float),
        ],
        flags: &[("--gravity", Kind::Float), ("--json", Kind::Switch)],
        out: false,
    },
    CommandSpec {
        name: &["identify", "oscillation"],
        config: ConfigArg::None,
        positional: &[Kind::File("id.csv")],
        required: &[("--amplitude", Kind::Float), ("--frequency", Kind::Float)],
        flags: &[
            ("--alpha", Kind::Float),
            ("--skip", Kind::Float),
            ("--torque-column", ID_COLUMNS),
            ("--json", Kind::Switch),
        ],
        out: false,
    },
    CommandSpec {
        name: &["identify", "friction"],
        config: ConfigArg::None,
        positional: &[Kind::File("id.csv"), Kind::File("id2.csv")],
        required: NO_FLAGS,
        flags: &[
            ("--bin-deg", Kind::Float),
            ("--speed-tolerance", Kind::Float),
            ("--inertia", Kind::Float),
            ("--speed-column", ID_COLUMNS),
            ("--json", Kind::Switch),
        ],
        out: true,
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
    ("friction", "coulomb", Kind::Float),
    ("friction", "ripple", Kind::Float),
    ("friction", "ripple_period_deg", Kind::Float),
    ("friction", "ripple_phase_deg", Kind::Float),
    ("friction", "viscous", Kind::Float),
    ("friction", "smoothing_speed", Kind::Float),
    ("gear", "ratio", Kind::Float),
    ("gear", "efficiency", Kind::Float),
    ("units", "slave", Kind::Choice(&["deg", "mm", "counts"])),
    ("units", "mm_per_deg", Kind::Float),
    ("units", "counts_per_rev", Kind::Float),
    ("units", "decimals", Kind::Int),
];

/// The sections whose keys are all required once the section is there, written out in
/// full with the reference values: (section, key = value lines).
const FULL_SECTIONS: &[(&str, &[(&str, &str)])] = &[
    (
        "robot",
        &[
            ("r0", "0.2"),
            ("r1", "0.35"),
            ("r2", "0.8"),
            ("r3", "0.05"),
            ("beta_deg", "0.0"),
            ("upper_inertia", "0.22"),
            ("upper_mass", "0.6"),
            ("upper_com", "0.15"),
            ("lower_mass", "0.17"),
            ("lower_inertia", "0.01922"),
            ("plate_mass", "0.4"),
            ("payload_mass", "0.5"),
            ("gear", "33.0"),
            ("motor_peak_torque", "3.0"),
            ("motor_torque_rate", "2000.0"),
            ("motor_max_speed_rpm", "3000.0"),
        ],
    ),
    (
        "motor",
        &[
            ("rotor_inertia", "0.0014"),
            ("peak_torque", "24.0"),
            ("rated_torque", "7.0"),
            ("max_speed_rpm", "4500"),
            ("curve", "[[0, 24.0], [2500, 24.0], [4500, 14.0]]"),
        ],
    ),
];

/// A full section of [`FULL_SECTIONS`] with one key set to an extreme value, dropped, or
/// none changed.
fn full_section() -> BoxedStrategy<String> {
    (
        0..FULL_SECTIONS.len(),
        any::<prop::sample::Index>(),
        0..3_u8,
        toml_value(Kind::Float),
    )
        .prop_map(|(s, key, how, value)| {
            let (name, keys) = FULL_SECTIONS[s];
            let k = key.index(keys.len());
            let mut text = format!("[{name}]\n");
            for (i, (key, reference)) in keys.iter().enumerate() {
                match how {
                    0 if i == k => {}
                    1 if i == k => {
                        let _ = writeln!(text, "{key} = {value}");
                    }
                    _ => {
                        let _ = writeln!(text, "{key} = {reference}");
                    }
                }
            }
            text
        })
        .boxed()
}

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
        Kind::Switch
        | Kind::MassChange
        | Kind::Triple
        | Kind::Range
        | Kind::Ints
        | Kind::File(_) => Just(String::new()).boxed(),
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
        Kind::Triple => prop_oneof![
            6 => (-0.4..0.4_f64, -1.2..-0.5_f64, -0.4..0.4_f64)
                .prop_map(|(x, y, z)| Some(format!("{x},{y},{z}"))),
            2 => (-3.2..3.2_f64, -3.2..3.2_f64, -3.2..3.2_f64)
                .prop_map(|(a, b, c)| Some(format!("{a},{b},{c}"))),
            2 => (extreme_float(), extreme_float(), extreme_float())
                .prop_map(|(a, b, c)| Some(format!("{a},{b},{c}"))),
            1 => select(vec!["0,-0.8", "a,b,c", "0,-0.8,0,1", "", ",,"])
                .prop_map(|v| Some(v.to_owned())),
        ]
        .boxed(),
        Kind::Range => prop_oneof![
            6 => (extreme_float(), extreme_float()).prop_map(|(a, b)| Some(format!("{a}..{b}"))),
            3 => (0.0..20.0_f64, 0.0..20.0_f64).prop_map(|(a, b)| Some(format!("{a}..{b}"))),
            1 => select(vec!["5", "..", "1..", "a..b", "3..1"]).prop_map(|v| Some(v.to_owned())),
        ]
        .boxed(),
        Kind::Ints => proptest::collection::vec(extreme_int(), 0..4)
            .prop_map(|v| {
                Some(
                    v.iter()
                        .map(ToString::to_string)
                        .collect::<Vec<_>>()
                        .join(","),
                )
            })
            .boxed(),
        Kind::File(name) => prop_oneof![
            12 => Just(name.to_owned()),
            1 => Just("missing.csv".to_owned()),
            1 => Just(".".to_owned()),
            1 => Just("c.toml".to_owned()),
            1 => Just("j.csv".to_owned()),
        ]
        .prop_map(Some)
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
        proptest::option::of(full_section()),
        any::<bool>(),
        any::<bool>(),
    )
        .prop_map(|(keys, load, full, bom, crlf)| {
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
            if let Some(full) = full {
                text.push_str(&full);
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

/// `text` with the byte-order mark and line ends people's files have.
fn finish_text(text: String, bom: bool, crlf: bool) -> Vec<u8> {
    let text = if bom { format!("\u{feff}{text}") } else { text };
    if crlf {
        text.replace('\n', "\r\n").into_bytes()
    } else {
        text.into_bytes()
    }
}

/// A JSON number that is a real, an extreme, or not a number at all.
fn json_number() -> impl Strategy<Value = String> {
    prop_oneof![
        8 => extreme_float().prop_map(|v| if v.is_finite() { format!("{v:e}") } else { "1e999".into() }),
        1 => select(vec!["null", "\"1\"", "true", "[]"]).prop_map(str::to_owned),
    ]
}

/// The JSON of one batch case: a valid constant-load move with some fields set to extreme
/// values or left out, sometimes with a load (every kind, tables from `j.csv`), an unknown
/// field, or not JSON at all.
fn batch_line() -> impl Strategy<Value = String> {
    let fields: Vec<(&'static str, &'static str)> = vec![
        ("start.position", "0"),
        ("start.velocity", "0"),
        ("start.torque", ""),
        ("target.position", "1"),
        ("target.velocity", "0"),
        ("limits.torque_rate", "100"),
        ("limits.torque", "0.5"),
        ("limits.speed", "2"),
        ("limits.torque_min", ""),
        ("limits.speed_min", ""),
        ("limits.torque_rate_min", ""),
        ("inertia", "0.1"),
        ("gear", "33"),
        ("load_torque", ""),
        ("sample_time", "0.0004"),
    ];
    let n = fields.len();
    (
        proptest::collection::vec((0..n, json_number()), 0..4),
        select(vec!["", "sampled", "continuous", "other"]),
        select(vec![
            "none",
            "none",
            "none",
            "{\"kind\": \"table\", \"path\": \"j.csv\"}",
            "{\"kind\": \"reference\"}",
            "{\"kind\": \"constant\", \"inertia\": 0.004, \"torque\": 3}",
            "{\"kind\": \"polynomial\", \"coefficients\": [0.004, 0.001]}",
            "{\"kind\": \"slider-crank\", \"gravity\": [-9.81, 0]}",
            "{\"kind\": \"table\", \"path\": \"missing.csv\"}",
        ]),
        select(vec![
            "",
            "",
            "",
            "",
            "",
            "garbage",
            "unknown",
            "truncated",
            "empty",
        ]),
    )
        .prop_map(move |(set, mode, load, mutation)| {
            let mut values: Vec<(&str, String)> =
                fields.iter().map(|(k, v)| (*k, (*v).to_owned())).collect();
            for (i, v) in set {
                values[i].1 = v;
            }
            if load != "none" {
                // A load gives its own torque and inertia scale: a torque limit of 42 N·m
                // and the rotor inertia are what a config has.
                values[6].1 = "42".into();
                values[11].1 = "0.0032".into();
                values[12].1 = "1".into();
            }
            let group = |prefix: &str| {
                values
                    .iter()
                    .filter_map(|(k, v)| {
                        let key = k.strip_prefix(prefix)?;
                        (!v.is_empty()).then(|| format!("\"{key}\": {v}"))
                    })
                    .collect::<Vec<_>>()
                    .join(", ")
            };
            let mut parts = vec![
                format!("\"start\": {{{}}}", group("start.")),
                format!("\"target\": {{{}}}", group("target.")),
                format!("\"limits\": {{{}}}", group("limits.")),
            ];
            for (k, v) in &values {
                if !k.contains('.') && !v.is_empty() {
                    parts.push(format!("\"{k}\": {v}"));
                }
            }
            if !mode.is_empty() {
                parts.push(format!("\"mode\": \"{mode}\""));
            }
            if load != "none" {
                parts.push(format!("\"load\": {load}"));
            }
            if mutation == "unknown" {
                parts.push("\"jerk\": 5".into());
            }
            let line = format!("{{{}}}", parts.join(", "));
            match mutation {
                "garbage" => "{not json".to_owned(),
                "truncated" => line[..line.len() / 2].to_owned(),
                "empty" => String::new(),
                _ => line,
            }
        })
}

/// A batch file of one to six lines.
fn batch() -> impl Strategy<Value = Vec<u8>> {
    (
        proptest::collection::vec(batch_line(), 1..6),
        any::<bool>(),
        any::<bool>(),
    )
        .prop_map(|(lines, bom, crlf)| finish_text(lines.join("\n") + "\n", bom, crlf))
}

/// A plate path of the delta robot: a straight line at constant acceleration in the
/// workspace, then mutations: out of the workspace, NaN, time not increasing, one row, a
/// missing or duplicate column, a huge acceleration, comments, garbage.
fn delta_path() -> impl Strategy<Value = Vec<u8>> {
    (
        2..300_usize,
        select(vec![
            "none", "none", "outside", "nan", "time", "one", "missing", "dup", "huge", "comment",
            "garbage", "singular",
        ]),
        any::<bool>(),
        any::<bool>(),
    )
        .prop_map(|(rows, mutation, bom, crlf)| {
            let mut text = "t,x,y,z,vx,vy,vz,ax,ay,az".to_owned();
            if mutation == "dup" {
                text.push_str(",az");
            }
            if mutation == "missing" {
                text = "t,x,y,z,vx,vy,vz,ax,ay".into();
            }
            text.push('\n');
            if mutation == "comment" {
                text.push_str("# a comment\n");
            }
            let rows = if mutation == "one" { 1 } else { rows };
            let a = if mutation == "huge" { 1e12 } else { 20.0 };
            for i in 0..rows {
                let mut t = 0.2 * i as f64 / rows as f64;
                if mutation == "time" && i == rows / 2 {
                    t = 0.0;
                }
                let mut x = -0.2 + 0.5 * a * t * t;
                let y = match mutation {
                    "outside" => -1.3,
                    "singular" => -1.149_999_9,
                    _ => -0.8,
                };
                if mutation == "nan" && i == rows / 2 {
                    x = f64::NAN;
                }
                let _ = write!(text, "{t},{x},{y},0.05,{},0,0,{a},0,0", a * t);
                if mutation == "dup" {
                    text.push_str(",0");
                }
                text.push('\n');
            }
            if mutation == "garbage" {
                return vec![b't', b',', 0xff, 0x00, b'\n', 0x80];
            }
            finish_text(text, bom, crlf)
        })
}

/// An identification trace with the columns every `identify` command reads by default
/// (`t,u,y,position_rad,speed_rad_s,torque_nm`): a PRBS input through a first-order
/// system, a sinusoidal oscillation of a 0.012 kg·m² axis, or a constant-speed run with
/// Coulomb friction and ripple; then mutations: NaN, a huge value, a duplicate or missing
/// column, an uneven time step, a time that goes back, a silent input, a speed of zero or
/// reversing, too few rows, garbage, empty.
fn id_trace() -> impl Strategy<Value = Vec<u8>> {
    (
        select(vec!["prbs", "sine", "constant-speed"]),
        10..3000_usize,
        select(vec![
            "none", "none", "none", "nan", "huge", "dup", "missing", "uneven", "back", "silent",
            "still", "reverse", "short", "garbage", "empty",
        ]),
        any::<u64>(),
        any::<bool>(),
        any::<bool>(),
    )
        .prop_map(|(design, rows, mutation, seed, bom, crlf)| {
            let h = 2.5e-4;
            let (f, amplitude, inertia, speed) = (5.0, 0.038, 0.012, 0.4);
            let w = 2.0 * std::f64::consts::PI * f;
            let mut state = seed | 1;
            let mut prbs = || {
                state ^= state << 13;
                state ^= state >> 7;
                state ^= state << 17;
                if state & 1 == 0 { 1.0 } else { -1.0 }
            };
            let mut text = "t,u,y,position_rad,speed_rad_s,torque_nm".to_owned();
            match mutation {
                "dup" => text.push_str(",u"),
                "missing" => text = "t,u,position_rad,speed_rad_s".into(),
                _ => {}
            }
            text.push('\n');
            let rows = if mutation == "short" { 3 } else { rows };
            let mut y = 0.0;
            for n in 0..rows {
                let mut t = n as f64 * h;
                if mutation == "uneven" && n > rows / 2 {
                    t += 0.3 * h;
                }
                if mutation == "back" && n == rows / 2 {
                    t -= 10.0 * h;
                }
                let mut u = if mutation == "silent" { 0.0 } else { prbs() };
                let (position, v, torque) = match design {
                    "prbs" => (0.01 * y, y, u),
                    "sine" => {
                        let s = (w * t).sin();
                        (
                            amplitude * s,
                            amplitude * w * (w * t).cos(),
                            -inertia * amplitude * w * w * s,
                        )
                    }
                    _ => {
                        let v = match mutation {
                            "still" => 0.0,
                            "reverse" if n > rows / 2 => -speed,
                            _ => speed,
                        };
                        let p = v * t;
                        (p, v, 0.3 + 0.1 * (10.0 * p).sin())
                    }
                };
                let mut torque = torque;
                if mutation == "nan" && n == rows / 2 {
                    torque = f64::NAN;
                }
                if mutation == "huge" && n == rows / 2 {
                    u = 1e300;
                }
                let _ = write!(text, "{t},{u},{y},{position},{v},{torque}");
                if mutation == "dup" {
                    text.push_str(",0");
                }
                text.push('\n');
                y = 0.95 * y + 0.05 * u;
            }
            match mutation {
                "garbage" => vec![0xef, 0xbb, 0xbf, b't', 0xff, b'\n', 0x00],
                "empty" => Vec::new(),
                _ => finish_text(text, bom, crlf),
            }
        })
}

/// A motor catalogue: one to four motors, one key set to an extreme value or left out,
/// sometimes no motor at all or a duplicate name.
fn catalogue() -> impl Strategy<Value = Vec<u8>> {
    (
        1..4_usize,
        select(vec![
            "none", "none", "rotor_inertia", "peak_torque", "rated_torque", "max_speed_rpm",
            "drop", "empty", "curve", "dup",
        ]),
        toml_value(Kind::Float),
    )
        .prop_map(|(motors, mutation, value)| {
            if mutation == "empty" {
                return b"# no motor\n".to_vec();
            }
            let mut text = String::new();
            for m in 0..motors {
                let name = if mutation == "dup" { 0 } else { m };
                let _ = write!(
                    text,
                    "[[motor]]\nname = \"m{name}\"\nrotor_inertia = {}\npeak_torque = {}\nrated_torque = {}\nmax_speed_rpm = {}\n",
                    0.0008 * (m + 1) as f64,
                    15.0 * (m + 1) as f64,
                    4.5 * (m + 1) as f64,
                    4500
                );
                if m == 0 {
                    match mutation {
                        "curve" => {
                            let _ = writeln!(text, "curve = [[0, {value}], [2500, 1.0]]");
                        }
                        "drop" => text = text.replace("rated_torque = 4.5\n", ""),
                        "none" | "dup" => {}
                        key => {
                            let line = text
                                .lines()
                                .find(|l| l.starts_with(&format!("{key} =")))
                                .unwrap_or_default()
                                .to_owned();
                            text = text.replacen(&line, &format!("{key} = {value}"), 1);
                        }
                    }
                }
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

/// The files every case's directory holds: (name, content).
fn files() -> impl Strategy<Value = Vec<(String, Vec<u8>)>> {
    (
        (config_text(), load_table(), trace()),
        (batch(), delta_path(), id_trace(), id_trace(), catalogue()),
    )
        .prop_map(|((config, table, trace), (batch, path, id, id2, motors))| {
            [
                ("c.toml", config),
                ("j.csv", table),
                ("trace.csv", trace),
                ("b.jsonl", batch),
                ("path.csv", path),
                ("id.csv", id),
                ("id2.csv", id2),
                ("motors.toml", motors),
            ]
            .into_iter()
            .map(|(name, content)| (name.to_owned(), content))
            .collect()
        })
}

/// Cases for `commands` (indices into [`COMMANDS`]).
pub fn case(commands: Vec<usize>) -> impl Strategy<Value = Case> {
    (
        select(commands),
        files(),
        any::<bool>(),
        proptest::collection::vec(any::<prop::sample::Index>(), 0..4),
        proptest::collection::vec(0..20_u8, 4),
    )
        .prop_flat_map(|(c, files, with_config, picks, keep)| {
            let spec = &COMMANDS[c];
            let value = |(name, kind): (&'static str, Kind)| {
                flag_value(kind).prop_map(move |v| (name, v)).boxed()
            };
            let mut flags: Vec<BoxedStrategy<(&'static str, Option<String>)>> = spec
                .required
                .iter()
                .zip(&keep)
                .filter(|(_, keep)| **keep > 0)
                .map(|(flag, _)| value(*flag))
                .collect();
            if !spec.flags.is_empty() {
                flags.extend(
                    picks
                        .iter()
                        .map(|i| value(spec.flags[i.index(spec.flags.len())])),
                );
            }
            let positional: Vec<BoxedStrategy<Option<String>>> =
                spec.positional.iter().map(|k| flag_value(*k)).collect();
            (Just((c, files, with_config)), flags, positional)
        })
        .prop_map(|((c, files, with_config), flags, positional)| {
            let spec = &COMMANDS[c];
            let mut args: Vec<String> = spec.name.iter().map(|s| (*s).to_owned()).collect();
            if with_config && spec.config != ConfigArg::None {
                if spec.config == ConfigArg::Flag {
                    args.push("--config".into());
                }
                args.push("c.toml".into());
            }
            args.extend(positional.into_iter().flatten());
            let mut seen = Vec::new();
            for (flag, value) in flags {
                // Each flag once (clap refuses repeats, which says nothing new), its value
                // attached so that a negative number is not read as a flag.
                if seen.contains(&flag) {
                    continue;
                }
                seen.push(flag);
                args.push(value.map_or_else(|| flag.to_owned(), |v| format!("{flag}={v}")));
            }
            if spec.out {
                args.extend(["--out".to_owned(), "out".to_owned()]);
            }
            Case { args, files }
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
        0 => result_defect(case, dir, &stdout).unwrap_or(Verdict::Result),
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

/// What is wrong with the output of a run that exited 0, if anything: NaN or infinity
/// printed or written to a CSV file, invalid JSON, a null figure, an `otg` move that does
/// not reach its target or breaks its limits, a batch line answered wrongly or not at all.
fn result_defect(case: &Case, dir: &Path, stdout: &str) -> Option<Verdict> {
    // A batch line answered with an error may quote the input it refuses ("got NaN"):
    // only results are searched for non-finite numbers.
    let refused = |line: &str| {
        serde_json::from_str::<serde_json::Value>(line).is_ok_and(|v| v["ok"] == false)
    };
    let bad_number = ["NaN", "inf "].iter().find(|w| {
        stdout
            .lines()
            .any(|line| line.contains(*w) && !refused(line))
    });
    if let Some(w) = bad_number {
        return Some(Verdict::WrongResult(format!(
            "`{w}` in: {}",
            last_lines(stdout)
        )));
    }
    for entry in std::fs::read_dir(dir.join("out"))
        .into_iter()
        .flatten()
        .flatten()
    {
        let name = entry.file_name().to_string_lossy().into_owned();
        if !name.ends_with(".csv") {
            continue;
        }
        let text = std::fs::read_to_string(entry.path()).unwrap_or_default();
        if let Some(line) = text.lines().skip(1).find(|l| {
            l.split(',')
                .any(|v| v.parse::<f64>().is_ok_and(|v| !v.is_finite()))
        }) {
            return Some(Verdict::WrongResult(format!("{name}: {line}")));
        }
    }
    // The batch file (the generator attaches the value: `--batch=NAME`).
    let file = case.args.iter().find_map(|a| a.strip_prefix("--batch="));
    let batch = file.is_some();
    let file = file.unwrap_or_default();
    if !(batch || case.args.iter().any(|a| a == "--json")) {
        return None;
    }
    // One JSON object per line, or one object over several lines.
    let lines: Vec<&str> = if serde_json::from_str::<serde_json::Value>(stdout).is_ok() {
        vec![stdout.trim()]
    } else {
        stdout.lines().collect()
    };
    for line in &lines {
        let Ok(value) = serde_json::from_str::<serde_json::Value>(line) else {
            return Some(Verdict::WrongResult(format!("not JSON: {line}")));
        };
        if value["ok"] == false {
            if !value["error"]
                .as_str()
                .is_some_and(|e| e.starts_with(&format!("{file}:")))
            {
                return Some(Verdict::WrongResult(format!(
                    "a batch error without its line: {line}"
                )));
            }
            continue;
        }
        if let Some(key) = null_figure(&value) {
            return Some(Verdict::WrongResult(format!(
                "`{key}` is null (NaN) in: {line}"
            )));
        }
    }
    if case.args[0] != "otg" {
        return None;
    }
    if batch {
        let cases: Vec<String> = case
            .files
            .iter()
            .filter(|(name, _)| name == file)
            .flat_map(|(_, content)| {
                String::from_utf8_lossy(content)
                    .lines()
                    .map(|l| l.trim_start_matches('\u{feff}').trim().to_owned())
                    .filter(|l| !l.is_empty())
                    .collect::<Vec<_>>()
            })
            .collect();
        if cases.len() != lines.len() {
            return Some(Verdict::WrongResult(format!(
                "{} batch lines answered by {} lines",
                cases.len(),
                lines.len()
            )));
        }
        for (input, line) in cases.iter().zip(&lines) {
            let input: serde_json::Value = serde_json::from_str(input).unwrap_or_default();
            let at_rest = input["start"]["velocity"].as_f64().unwrap_or(0.0) == 0.0
                && input["start"]["torque"].is_null()
                && input["target"]["velocity"].as_f64().unwrap_or(0.0) == 0.0;
            if let Some(v) = otg_defect(line, scale(&input.to_string()), at_rest) {
                return Some(v);
            }
        }
        return None;
    }
    let at_rest = !case.args.iter().any(|a| {
        ["--from-speed", "--from-torque", "--to-speed"]
            .iter()
            .any(|f| a.starts_with(f))
    });
    lines
        .first()
        .and_then(|line| otg_defect(line, scale(&case.args.join(" ")), at_rest))
}

/// The largest magnitude among the numbers in `text`, at least 1: the scale of an `otg`
/// case's positions, speeds and torques.
fn scale(text: &str) -> f64 {
    text.split(|c: char| !(c.is_ascii_alphanumeric() || "+-.".contains(c)))
        .filter_map(|w| w.parse::<f64>().ok())
        .filter(|v| v.is_finite())
        .fold(1.0, |m, v| m.max(v.abs()))
}

/// An `otg` result (`{"ok": true, "final_error": …, "max_violation": …}`) that does not end
/// at its target within 1e-6 of the case's scale, or (from rest, where no brake phase is
/// needed) breaks a limit by more than 1e-6 of it.
fn otg_defect(line: &str, scale: f64, at_rest: bool) -> Option<Verdict> {
    let value: serde_json::Value = serde_json::from_str(line).ok()?;
    if value["ok"] == false || value.get("final_error").is_none() {
        return None;
    }
    let error = value["final_error"].as_f64().unwrap_or(f64::NAN);
    let violation = value["max_violation"].as_f64().unwrap_or(f64::NAN);
    if error.is_nan() || error > 1e-6 * scale {
        return Some(Verdict::WrongResult(format!(
            "final error {error} (scale {scale}): {line}"
        )));
    }
    if at_rest && (violation.is_nan() || violation > 1e-6) {
        return Some(Verdict::WrongResult(format!(
            "limit violation {violation}: {line}"
        )));
    }
    None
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
    // Comparisons that do not exist for every move or data set (`otg --stroke`, `delta
    // move`, `identify`), and a limit that is not set.
    "worst_case_s",
    "shorter_percent",
    "worst_case_torque_ratio",
    "worst_case_torque_rate_ratio",
    "worst_case_speed_ratio",
    "torque_rate_limit_nm_per_s",
    "worst_case_duration_s",
    "joint_line_duration_s",
    "joint_line_max_deviation_mm",
    "simulation_fit_percent",
    "dc_gain",
    "continuous_error",
    "offline_changed",
    "fast_speed",
    "samples",
    // `size`: a law without a Chebyshev degree, and no catalogue to pick a motor from.
    "degree",
    "cheb5",
    "modified_sine",
    "optimized",
    // `identify friction` without `--inertia`; a batch line's fields of the other outcome.
    "load_table",
    "error",
    "planner",
    "duration_s",
    "max_violation",
    "final_error",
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
