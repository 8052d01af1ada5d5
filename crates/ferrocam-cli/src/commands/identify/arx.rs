//! `ferrocam identify arx EST.csv [--orders 1,2,3,4,30] [--iv INSTR.csv] [--iv-orders 1,2,3]
//! [--instrument-order 30] [--validate V.csv ...] [--time-column t] [--input-column u]
//! [--output-column y] [--out DIR] [--json]`.

use std::fmt::Write as _;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use ferrocam::identify::arx::{
    ArxEstimate, IoData, Method, instrument, instrumental_variables, least_squares,
};
use ferrocam::identify::validate::{LAGS, Validation, validate};
use ferrocam::numerics::Complex;
use ferrocam_cli::columns::{Column, Columns, read_columns};
use ferrocam_cli::output::{OutDir, print};
use ferrocam_cli::plot::{Figure, Panel};
use serde::Serialize;

/// Arguments of `ferrocam identify arx`.
#[derive(clap::Args)]
pub struct Args {
    /// Estimation data (CSV with a header): the LS models, and the instrument model, are
    /// estimated on it.
    pub estimation: PathBuf,
    /// Orders of the least-squares models.
    #[arg(long, value_delimiter = ',', default_value = "1,2,3,4,30")]
    pub orders: Vec<usize>,
    /// Second data set for instrumental variables: the instrument model (LS of
    /// `--instrument-order` on the estimation data) is simulated on its input, and the IV
    /// models are estimated on it.
    #[arg(long, value_name = "INSTR.csv")]
    pub iv: Option<PathBuf>,
    /// Orders of the instrumental-variable models.
    #[arg(long, value_delimiter = ',', default_value = "1,2,3")]
    pub iv_orders: Vec<usize>,
    /// Order of the LS model that generates the instruments.
    #[arg(long, default_value_t = 30)]
    pub instrument_order: usize,
    /// Validation data sets (any number).
    #[arg(long, value_name = "V.csv", num_args = 1..)]
    pub validate: Vec<PathBuf>,
    /// Name of the time column [s] (uniform step).
    #[arg(long, value_name = "NAME", default_value = "t")]
    pub time_column: String,
    /// Name of the input column u.
    #[arg(long, value_name = "NAME", default_value = "u")]
    pub input_column: String,
    /// Name of the output column y.
    #[arg(long, value_name = "NAME", default_value = "y")]
    pub output_column: String,
    /// Directory for the output files, created if needed.
    #[arg(long, value_name = "DIR", default_value = "ferrocam-out")]
    pub out: PathBuf,
    /// Print one JSON object instead of the tables.
    #[arg(long)]
    pub json: bool,
}

/// Samples of each step response.
const STEP_SAMPLES: usize = 200;

/// One data file, read.
struct DataSet {
    path: PathBuf,
    columns: Columns,
}

impl DataSet {
    fn io(&self) -> Result<IoData<'_>> {
        IoData::new(&self.columns.values[0], &self.columns.values[1])
            .with_context(|| self.path.display().to_string())
    }
}

fn read(path: &Path, args: &Args) -> Result<DataSet> {
    let columns = read_columns(
        path,
        Some(Column::new(&args.time_column, "--time-column")),
        &[
            Column::new(&args.input_column, "--input-column"),
            Column::new(&args.output_column, "--output-column"),
        ],
    )?;
    if columns.sample_time.is_none() {
        bail!("{}: one row gives no sample time", path.display());
    }
    Ok(DataSet {
        path: path.to_path_buf(),
        columns,
    })
}

#[derive(Serialize)]
struct ContinuousJson {
    poles: Vec<[f64; 2]>,
    zeros: Vec<[f64; 2]>,
    dc_gain: Option<f64>,
    numerator: Vec<f64>,
    denominator: Vec<f64>,
}

#[derive(Serialize)]
struct ValidationJson {
    file: String,
    residual_sigma: f64,
    autocorrelation: Vec<f64>,
    cross_correlation: Vec<f64>,
    bound_95: f64,
    bound_99: f64,
    cross_bound_95: f64,
    cross_bound_99: f64,
    cross_correlation_outside_95: usize,
    cross_statistic: f64,
    cross_threshold_95: f64,
    rejected: bool,
    simulation_fit_percent: Option<f64>,
}

#[derive(Serialize)]
struct ModelJson {
    method: &'static str,
    order: usize,
    a: Vec<f64>,
    b: Vec<f64>,
    estimation_file: String,
    residual_sigma: f64,
    covariance_max: f64,
    standard_errors: Vec<f64>,
    discrete_poles: Vec<[f64; 2]>,
    continuous: Option<ContinuousJson>,
    continuous_error: Option<String>,
    validation: Vec<ValidationJson>,
}

#[derive(Serialize)]
struct Report {
    sample_time: f64,
    lags: usize,
    models: Vec<ModelJson>,
}

fn pairs(v: &[Complex]) -> Vec<[f64; 2]> {
    v.iter().map(|c| [c.re, c.im]).collect()
}

/// A model, its name, the file it came from and its validations.
struct Fitted {
    name: String,
    estimate: ArxEstimate,
    source: String,
    validations: Vec<Validation>,
}

/// Runs the identification and writes the tables, CSV and plots.
pub fn run(args: &Args) -> Result<()> {
    let est = read(&args.estimation, args)?;
    let h = est.columns.sample_time.unwrap_or(f64::NAN);
    let instr = args.iv.as_deref().map(|p| read(p, args)).transpose()?;
    let checks: Vec<DataSet> = args
        .validate
        .iter()
        .map(|p| read(p, args))
        .collect::<Result<_>>()?;
    for d in instr.iter().chain(&checks) {
        let other = d.columns.sample_time.unwrap_or(f64::NAN);
        if (other - h).abs() > 0.01 * h {
            bail!(
                "{}: sample time {other} s differs from the estimation data's {h} s ({})",
                d.path.display(),
                args.estimation.display()
            );
        }
    }
    let est_io = est.io()?;
    let est_name = args.estimation.display().to_string();
    let mut fitted = Vec::new();
    for &order in &args.orders {
        let estimate = least_squares(&est_io, order, h)
            .with_context(|| format!("{est_name}: least squares of order {order}"))?;
        fitted.push(Fitted {
            name: format!("ls{order}"),
            estimate,
            source: est_name.clone(),
            validations: Vec::new(),
        });
    }
    if let Some(instr) = &instr {
        let instr_name = instr.path.display().to_string();
        let instrument_model = match fitted
            .iter()
            .find(|f| f.estimate.model.order() == args.instrument_order)
        {
            Some(f) => f.estimate.model.clone(),
            None => {
                least_squares(&est_io, args.instrument_order, h)
                    .with_context(|| {
                        format!(
                            "{est_name}: the instrument model (least squares of order {})",
                            args.instrument_order
                        )
                    })?
                    .model
            }
        };
        let instr_io = instr.io()?;
        let z = instrument(&instrument_model, &instr_io).with_context(|| {
            format!(
                "{instr_name}: the instruments (order-{} model of {est_name})",
                args.instrument_order
            )
        })?;
        for &order in &args.iv_orders {
            let estimate = instrumental_variables(&instr_io, &z, order, h).with_context(|| {
                format!("{instr_name}: instrumental variables of order {order}")
            })?;
            fitted.push(Fitted {
                name: format!("iv{order}"),
                estimate,
                source: instr_name.clone(),
                validations: Vec::new(),
            });
        }
    }
    for check in &checks {
        let io = check.io()?;
        for f in &mut fitted {
            f.validations.push(
                validate(&f.estimate.model, &io)
                    .with_context(|| format!("{}: validating {}", check.path.display(), f.name))?,
            );
        }
    }
    let models: Vec<ModelJson> = fitted
        .iter()
        .map(|f| model_json(f, &checks))
        .collect::<Result<_>>()?;

    let out = OutDir::create(&args.out)?;
    write_files(&out, &fitted, &checks, h)?;
    out.commit()?;
    let report = Report {
        sample_time: h,
        lags: LAGS,
        models,
    };
    if args.json {
        return print(&format!("{}\n", serde_json::to_string(&report)?));
    }
    print(&table(&report, &checks, &args.out)?)
}

fn model_json(f: &Fitted, checks: &[DataSet]) -> Result<ModelJson> {
    let model = &f.estimate.model;
    let tf = model.transfer_function();
    let discrete_poles = pairs(&tf.poles()?);
    let (continuous, continuous_error) = match tf.d2c() {
        Ok(g) => (
            Some(ContinuousJson {
                poles: pairs(&g.poles()?),
                zeros: pairs(&g.zeros()?),
                dc_gain: g.dc_gain(),
                numerator: g.numerator().to_vec(),
                denominator: g.denominator().to_vec(),
            }),
            None,
        ),
        Err(e) => (None, Some(e.to_string())),
    };
    Ok(ModelJson {
        method: f.estimate.method.short_name(),
        order: model.order(),
        a: model.a().to_vec(),
        b: model.b().to_vec(),
        estimation_file: f.source.clone(),
        residual_sigma: f.estimate.residual_sigma,
        covariance_max: f.estimate.covariance_max(),
        standard_errors: f.estimate.standard_errors(),
        discrete_poles,
        continuous,
        continuous_error,
        validation: f
            .validations
            .iter()
            .zip(checks)
            .map(|(v, d)| ValidationJson {
                file: d.path.display().to_string(),
                residual_sigma: v.residual_sigma,
                autocorrelation: v.autocorrelation.clone(),
                cross_correlation: v.cross_correlation.clone(),
                bound_95: v.bound_95,
                bound_99: v.bound_99,
                cross_bound_95: v.cross_bound_95,
                cross_bound_99: v.cross_bound_99,
                cross_correlation_outside_95: v.cross_outside_95(),
                cross_statistic: v.cross_statistic,
                cross_threshold_95: v.cross_threshold_95,
                rejected: v.cross_rejected(),
                simulation_fit_percent: v.simulation_fit,
            })
            .collect(),
    })
}

/// correlations-K.csv/svg/png per validation set, simulated-K.csv, step_responses.csv/svg/png.
fn write_files(out: &OutDir, fitted: &[Fitted], checks: &[DataSet], h: f64) -> Result<()> {
    let names: Vec<&str> = fitted.iter().map(|f| f.name.as_str()).collect();
    let step: Vec<Vec<f64>> = fitted
        .iter()
        .map(|f| f.estimate.model.step_response(STEP_SAMPLES))
        .collect();
    let mut header = vec!["k".to_owned(), "t".to_owned()];
    header.extend(names.iter().map(|n| (*n).to_owned()));
    let header_refs: Vec<&str> = header.iter().map(String::as_str).collect();
    let rows = (0..STEP_SAMPLES).map(|k| {
        let mut row = vec![k as f64, k as f64 * h];
        row.extend(step.iter().map(|s| s[k]));
        row
    });
    out.write_csv("step_responses.csv", &header_refs, rows)?;
    let mut panel = Panel::new("step response y");
    for (name, s) in names.iter().zip(&step) {
        panel = panel.line(
            *name,
            s.iter().enumerate().map(|(k, v)| (k as f64 * h * 1e3, *v)),
        );
    }
    Figure::new(
        "Step responses of the models (unit input step at t = 0)",
        "time t [ms]",
    )
    .panel(panel)
    .save(out, "step_responses")?;

    for (i, check) in checks.iter().enumerate() {
        let k = i + 1;
        let label = check.path.display().to_string();
        let mut header = vec!["lag".to_owned()];
        for n in &names {
            header.push(format!("{n}_autocorrelation"));
            header.push(format!("{n}_cross_correlation"));
        }
        let header_refs: Vec<&str> = header.iter().map(String::as_str).collect();
        let rows = (0..=LAGS).map(|lag| {
            let mut row = vec![lag as f64];
            for f in fitted {
                let v = &f.validations[i];
                row.push(v.autocorrelation[lag]);
                row.push(v.cross_correlation[lag]);
            }
            row
        });
        out.write_csv(&format!("correlations-{k}.csv"), &header_refs, rows)?;
        let lags = || (0..=LAGS).map(|l| l as f64);
        let bound = |b: f64| lags().map(move |l| (l, b)).collect::<Vec<_>>();
        let first = &fitted[0].validations[i];
        let mut auto = Panel::new("autocorrelation r_ε");
        let mut cross = Panel::new("cross-correlation r_εu");
        for f in fitted {
            let v = &f.validations[i];
            auto = auto.line(
                f.name.as_str(),
                lags().zip(v.autocorrelation.iter().copied()),
            );
            cross = cross.line(
                f.name.as_str(),
                lags().zip(v.cross_correlation.iter().copied()),
            );
        }
        auto = auto
            .line("±95 % (white)", bound(first.bound_95))
            .line("", bound(-first.bound_95))
            .line("±99 % (white)", bound(first.bound_99))
            .line("", bound(-first.bound_99));
        // The cross bound depends on each model's residual colour; the widest is drawn.
        let (c95, c99) = fitted
            .iter()
            .map(|f| &f.validations[i])
            .fold((0.0f64, 0.0f64), |(a, b), v| {
                (a.max(v.cross_bound_95), b.max(v.cross_bound_99))
            });
        cross = cross
            .line("±95 % (widest)", bound(c95))
            .line("", bound(-c95))
            .line("±99 % (widest)", bound(c99))
            .line("", bound(-c99));
        Figure::new(
            format!("Residual correlations on {label}"),
            "lag τ [samples]",
        )
        .panel(auto)
        .panel(cross)
        .save(out, &format!("correlations-{k}"))?;

        let y = &check.columns.values[1];
        let t = &check.columns.time;
        let mut header = vec!["t".to_owned(), "y".to_owned()];
        header.extend(names.iter().map(|n| (*n).to_owned()));
        let header_refs: Vec<&str> = header.iter().map(String::as_str).collect();
        let rows = (0..y.len()).map(|s| {
            let mut row = vec![t[s], y[s]];
            row.extend(fitted.iter().map(|f| f.validations[i].simulated[s]));
            row
        });
        out.write_csv(&format!("simulated-{k}.csv"), &header_refs, rows)?;
    }
    Ok(())
}

fn table(report: &Report, checks: &[DataSet], out: &Path) -> Result<String> {
    let mut s = String::new();
    writeln!(
        s,
        "ARX identification, sample time {} s",
        report.sample_time
    )?;
    writeln!(
        s,
        "  model  estimated on            σ (est.)     max cov     continuous poles [1/s]            DC gain"
    )?;
    for m in &report.models {
        let poles = match &m.continuous {
            Some(c) => c
                .poles
                .iter()
                .map(|p| {
                    if p[1] == 0.0 {
                        format!("{:.4e}", p[0])
                    } else {
                        format!("{:.4e}{:+.4e}j", p[0], p[1])
                    }
                })
                .collect::<Vec<_>>()
                .join(", "),
            None => format!("(none: {})", m.continuous_error.as_deref().unwrap_or("")),
        };
        let dc = m
            .continuous
            .as_ref()
            .and_then(|c| c.dc_gain)
            .map_or_else(|| "inf".to_owned(), |g| format!("{g:.5e}"));
        let name = format!("{}{}", m.method, m.order);
        writeln!(
            s,
            "  {name:6} {:22} {:.5e}  {:.4e}  {poles}  {dc}",
            m.estimation_file, m.residual_sigma, m.covariance_max
        )?;
    }
    for m in report.models.iter().filter(|m| m.order <= 4) {
        writeln!(
            s,
            "  {}{}: a = {:?}, b = {:?}",
            m.method,
            m.order,
            m.a.iter()
                .map(|v| (v * 1e6).round() / 1e6)
                .collect::<Vec<_>>(),
            m.b.iter()
                .map(|v| (v * 1e6).round() / 1e6)
                .collect::<Vec<_>>()
        )?;
    }
    for (i, check) in checks.iter().enumerate() {
        writeln!(
            s,
            "validation on {} (lags 0..{LAGS}; white-noise bounds ±{:.4} (95 %), ±{:.4} (99 %)):",
            check.path.display(),
            report.models[0].validation[i].bound_95,
            report.models[0].validation[i].bound_99
        )?;
        writeln!(
            s,
            "  model  residual σ    auto > 95 %  cross > 95 %  cross statistic (95 % at {:.1})  simulation fit  verdict",
            report.models[0].validation[i].cross_threshold_95
        )?;
        for m in &report.models {
            let v = &m.validation[i];
            let auto = v.autocorrelation[1..]
                .iter()
                .filter(|r| r.abs() > v.bound_95)
                .count();
            writeln!(
                s,
                "  {:6} {:.5e}  {auto:11}  {:12}  {:31.1}  {:>13}  {}",
                format!("{}{}", m.method, m.order),
                v.residual_sigma,
                v.cross_correlation_outside_95,
                v.cross_statistic,
                v.simulation_fit_percent
                    .map_or_else(|| "diverged".to_owned(), |f| format!("{f:.2} %")),
                if v.rejected { "rejected" } else { "accepted" }
            )?;
        }
    }
    if !checks.is_empty() {
        writeln!(
            s,
            "order selection (cross-correlation test on every validation set):"
        )?;
        for method in [Method::LeastSquares, Method::InstrumentalVariables] {
            let name = method.short_name();
            let of: Vec<&ModelJson> = report.models.iter().filter(|m| m.method == name).collect();
            if of.is_empty() {
                continue;
            }
            let accepted: Vec<String> = of
                .iter()
                .filter(|m| m.validation.iter().all(|v| !v.rejected))
                .map(|m| format!("{name}{}", m.order))
                .collect();
            let rejected: Vec<String> = of
                .iter()
                .filter(|m| m.validation.iter().any(|v| v.rejected))
                .map(|m| format!("{name}{}", m.order))
                .collect();
            writeln!(
                s,
                "  {name}: rejected {}; accepted {}{}",
                if rejected.is_empty() {
                    "none".to_owned()
                } else {
                    rejected.join(", ")
                },
                if accepted.is_empty() {
                    "none".to_owned()
                } else {
                    accepted.join(", ")
                },
                accepted
                    .first()
                    .map_or_else(String::new, |a| format!(" (lowest accepted: {a})"))
            )?;
        }
    }
    writeln!(
        s,
        "  wrote step_responses.csv/svg/png{} to {}",
        if checks.is_empty() {
            ""
        } else {
            ", correlations-K.csv/svg/png and simulated-K.csv per validation set"
        },
        out.display()
    )?;
    Ok(s)
}
