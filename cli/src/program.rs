//! The `awe` program as a function: [`run`] parses the arguments, runs the
//! subcommand, prints its results on stdout and its diagnostics on stderr,
//! and returns the exit status. The `awe` binary (`main.rs`) and the Python
//! package's `awe` console script both call it, so that the two give the
//! same output, files and exit codes. All logic lives in the `planner`
//! library and the output modules of this crate.

use crate::args::{check_finite, check_finite_text, format_time, CliError, EvalArgs, Loaded, ParamArgs, RecordArgs};
use crate::cap::{CapArgs, PlanCapArgs};
use crate::files::ReportError;
use crate::{compare as compare_out, scale as scale_out, study as study_out};
use clap::{CommandFactory, Parser, Subcommand};
use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use planner::compare::{self, CompareOptions};
use planner::evaluation::{self, Evaluation, SigmaMode, Subject};
use planner::forecast::{FitError, ForecastModel};
use planner::names::NameError;
use planner::record::RecordError;
use planner::report::RunError;
use planner::scale::{self, ScaleOptions};
use planner::solve::PlannerKind;
use planner::{study, Objective, Sensor};
use std::ffi::OsString;
use std::io::Write;
use std::path::PathBuf;
use thiserror::Error;

#[derive(Parser)]
#[command(name = "awe", version, about = "Altitude control of buoyant airborne wind energy turbines")]
struct Cli {
    /// No diagnostics on stderr (progress, "wrote ...", timing); results and
    /// errors still show.
    #[arg(long, short, global = true)]
    quiet: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
enum Command {
    /// The full study: nine sensor x objective scenarios, the UCB sweep, the baselines.
    Study {
        #[command(flatten)]
        record: RecordArgs,
        #[command(flatten)]
        params: ParamArgs,
        /// Output directory for study.json, study.csv, the figures and report.html.
        #[arg(long, default_value = "out/study")]
        out: PathBuf,
        /// Print the report (study.json's content) on stdout instead of the table,
        /// and an error as `{"error": {"kind", "message"}}` too.
        #[arg(long)]
        json: bool,
        /// UCB alpha sweep, start:stop:step (inclusive).
        #[arg(long, default_value = "0.50:0.99:0.01")]
        alphas: String,
        /// Threads of computation, 1 to 16 (1 runs the three sensors' runs
        /// one after another, as a worker of a sweep does; more run them side
        /// by side, a thread with no sensor to take helping another's). The
        /// results do not depend on it.
        #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u8).range(1..=planner::sim::MAX_THREADS as i64))]
        threads: u8,
        /// A study of several forecasts (METHOD.md 13.4), comma-separated
        /// among persistence, shear and gpkf: each model's study, the
        /// comparison of the best strategies, the two findings (with
        /// persistence and gpkf), the forecast skill; study.json then holds
        /// them all, skill.csv and forecasts.svg are added.
        #[arg(long, value_delimiter = ',', conflicts_with_all = ["forecast", "fitted"])]
        forecasts: Vec<ForecastModel>,
        #[command(flatten)]
        eval: EvalArgs,
        #[command(flatten)]
        cap: CapArgs,
    },
    /// One scenario or baseline over the record, with its per-interval trajectory.
    Run {
        #[command(flatten)]
        record: RecordArgs,
        #[command(flatten)]
        params: ParamArgs,
        /// Sensor configuration: single, multiple or remote.
        #[arg(long, required_unless_present = "baseline")]
        sensor: Option<Sensor>,
        /// Objective: expected-energy, ucb or probability-of-improvement.
        #[arg(long, required_unless_present = "baseline")]
        objective: Option<String>,
        /// UCB quantile level in (0, 1].
        #[arg(long)]
        alpha: Option<f64>,
        /// A baseline instead of a controller: omniscient, fixed-best, fixed-worst,
        /// fixed-trained-best or fixed-trained-worst (the last two need --train-days).
        #[arg(long, conflicts_with_all = ["sensor", "objective", "alpha"])]
        baseline: Option<String>,
        /// Per-interval CSV over the evaluated part:
        /// k,time,altitude_m,move_km,wind_m_s,p1_kw,p2_kw,p3_kw,net_kw (under an
        /// export limit also cap_kw, empty for none, and p1_curtailed_kw).
        #[arg(long, value_name = "FILE.csv")]
        trajectory: Option<PathBuf>,
        #[command(flatten)]
        eval: EvalArgs,
        #[command(flatten)]
        cap: PlanCapArgs,
    },
    /// DP against the convex planners over one season: power, agreement, objective gap, solve time.
    Compare {
        #[command(flatten)]
        record: RecordArgs,
        #[command(flatten)]
        params: ParamArgs,
        /// Output directory for compare.json.
        #[arg(long, default_value = "out/compare")]
        out: PathBuf,
        /// Print the report (compare.json's content) on stdout instead of the table,
        /// and an error as `{"error": {"kind", "message"}}` too.
        #[arg(long)]
        json: bool,
        /// One sensor configuration (default: all three).
        #[arg(long)]
        sensor: Option<Sensor>,
        /// Objective: expected-energy, ucb or probability-of-improvement.
        #[arg(long, default_value = "expected-energy")]
        objective: String,
        /// UCB quantile level in (0, 1].
        #[arg(long)]
        alpha: Option<f64>,
        /// Planners to compare, comma-separated (dp is always solved as the reference).
        #[arg(long, value_delimiter = ',', default_value = "dp,flow,continuous")]
        planners: Vec<PlannerKind>,
        #[command(flatten)]
        eval: EvalArgs,
        #[command(flatten)]
        cap: PlanCapArgs,
    },
    /// Per-epoch solve time of each planner as the gates get finer and the horizon longer.
    Scale {
        #[command(flatten)]
        record: RecordArgs,
        #[command(flatten)]
        params: ParamArgs,
        /// Output directory for scale.csv, scale.json and scale.svg.
        #[arg(long, default_value = "out/scale")]
        out: PathBuf,
        /// Print the report (scale.json's content) on stdout instead of the table,
        /// and an error as `{"error": {"kind", "message"}}` too.
        #[arg(long)]
        json: bool,
        /// Epochs sampled over the season per point.
        #[arg(long, default_value_t = 30)]
        epochs: usize,
    },
    /// Fits the shear or gpkf forecast (METHOD.md 13) on the record and prints its values as TOML.
    Fit {
        #[command(flatten)]
        record: RecordArgs,
        #[command(flatten)]
        params: ParamArgs,
        /// The model to fit: shear (13.1) or gpkf (13.2).
        #[arg(long)]
        forecast: ForecastModel,
        /// Fit on the first D days only (the training part of `awe run
        /// --train-days D`) [the whole record].
        #[arg(long, value_name = "D")]
        train_days: Option<f64>,
        /// Sigma mode, which chooses the fitting data as the runs do: full
        /// (the whole record), train or online (the training part)
        /// [full without --train-days, train with it].
        #[arg(long)]
        sigma: Option<SigmaMode>,
        /// Print the values as JSON instead of TOML, and an error as
        /// `{"error": {"kind", "message"}}` too.
        #[arg(long)]
        json: bool,
    },
    /// Writes a synthetic coastal profiler season (wide CSV).
    Synth {
        /// Random seed (the embedded default record is seed 2014).
        #[arg(long, default_value_t = 2014)]
        seed: u64,
        /// Output file.
        #[arg(long)]
        out: PathBuf,
    },
    /// Prints a shell completion script on stdout (e.g. `awe completions bash > /etc/bash_completion.d/awe`).
    Completions {
        /// The shell: bash, zsh, fish, elvish or powershell.
        shell: clap_complete::Shell,
    },
    /// Prints the manual page (roff) on stdout (e.g. `awe man > awe.1; man ./awe.1`).
    Man,
}

/// Runs the `awe` program on `args` (the program's name first, as
/// `std::env::args_os` gives them) and returns its exit status: 0 on
/// success, 1 when the subcommand failed (`error: ...` on stderr; with
/// `--json` also `{"error": {"kind", "message"}}` on stdout), 2 for a usage
/// error and clap's 0 for `--help` and `--version`. Both standard streams
/// are flushed before it returns, so that a caller that is not a Rust
/// `main` (the Python console script) loses no output.
pub fn run<I, T>(args: I) -> u8
where
    I: IntoIterator<Item = T>,
    T: Into<OsString> + Clone,
{
    let args: Vec<OsString> = args.into_iter().map(Into::into).collect();
    let code = match Cli::try_parse_from(&args) {
        Ok(cli) => {
            let json = cli.command.prints_json();
            match dispatch(cli.command, Say { quiet: cli.quiet }) {
                Ok(()) => 0,
                Err(e) => {
                    eprintln!("error: {e}");
                    if json {
                        print_json_error(e.kind(), &e.to_string());
                    }
                    1
                }
            }
        }
        Err(e) => {
            // What clap's own `exit` does, returning instead of exiting:
            // help and version on stdout, a usage error on stderr.
            let _ = e.print();
            if e.use_stderr() && asks_for_json(&args) {
                let text = e.render().to_string();
                let first = text.lines().next().unwrap_or_default();
                print_json_error("usage", first.strip_prefix("error: ").unwrap_or(first));
            }
            u8::try_from(e.exit_code()).unwrap_or(1)
        }
    };
    let _ = std::io::stdout().flush();
    let _ = std::io::stderr().flush();
    code
}

/// Whether the arguments ask for `--json` (before any `--`): a usage error
/// is then also printed as JSON, although the arguments did not parse.
fn asks_for_json(args: &[OsString]) -> bool {
    args.iter().skip(1).take_while(|a| *a != "--").any(|a| a == "--json")
}

/// The error object of `--json` on stdout: `{"error": {"kind", "message"}}`
/// on one line.
fn print_json_error(kind: &str, message: &str) {
    let value = serde_json::json!({ "error": { "kind": kind, "message": message } });
    println!("{value}");
}

/// Where diagnostics go: stderr, unless `--quiet`. Results go to stdout.
#[derive(Clone, Copy)]
struct Say {
    quiet: bool,
}

impl Say {
    /// A diagnostic line on stderr.
    fn note(self, line: &str) {
        if !self.quiet {
            eprintln!("{line}");
        }
    }

    /// "wrote FILE, FILE" on stderr.
    fn wrote(self, files: &[PathBuf]) {
        self.note(&format!("wrote {}", files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>().join(", ")));
    }

    /// A progress bar of `total` steps on stderr; drawn only on a terminal
    /// and without `--quiet`.
    fn progress(self, total: usize, what: &'static str) -> ProgressBar {
        let target = if self.quiet { ProgressDrawTarget::hidden() } else { ProgressDrawTarget::stderr() };
        let bar = ProgressBar::with_draw_target(Some(total as u64), target);
        bar.set_style(ProgressStyle::with_template("{msg} [{bar:40}] {percent}% ({elapsed})").expect("valid template"));
        bar.set_message(what);
        bar
    }
}

/// Reads the record, telling stderr what reading did (fills, resampling):
/// a warning about the data, shown even with `--quiet`.
fn load(record: &RecordArgs, params: &planner::Params) -> Result<Loaded, Error> {
    let loaded = record.load(Some(params))?;
    if let Some(n) = &loaded.note {
        eprintln!("{n}");
    }
    Ok(loaded)
}

/// The validated parameters of the flags and the config file.
fn params_of(params: &ParamArgs) -> Result<planner::Params, Error> {
    Ok(params.params()?)
}

/// `awe study --forecasts`: the study of several forecasts, printed and written.
fn study_of_forecasts(
    loaded: &Loaded,
    input: &study::StudyInput,
    forecasts: &[ForecastModel],
    threads: u8,
    json: bool,
    out: &std::path::Path,
    say: Say,
) -> Result<(), Error> {
    let epochs = input.evaluation.prepare(&loaded.record, input.params)?.test.intervals().saturating_sub(1);
    let bar = say.progress(3 * epochs * forecasts.len(), "study");
    let execution = study::Execution { threads: threads.into(), tick: &|| bar.inc(1) };
    let report = study::run_forecasts(input, forecasts, &execution)?;
    bar.finish_and_clear();
    let table = crate::forecasts::table(&report);
    finite("study report", &report)?;
    finite_text("study table", &table)?;
    finite_text("study.csv", &crate::forecasts::csv(&report))?;
    finite_text("skill.csv", &crate::forecasts::skill_csv(&report))?;
    let first = report.studies.first().expect("one study per forecast");
    let extras = study_out::Extras::new(loaded, first);
    let files = crate::forecasts::write(&report, &extras, out)?;
    if json {
        print!("{}", crate::forecasts::json(&report));
    } else {
        print!("{table}");
    }
    say.wrote(&files);
    say.note(&format!("study wall time: {:.2} s", report.wall_time_s));
    Ok(())
}

/// The evaluation options of the flags, with the `--fitted` file's values.
fn evaluation_of(eval: &EvalArgs) -> Result<Evaluation, Error> {
    let fitted = eval.fitted()?;
    Ok(eval.evaluation(fitted)?)
}

/// Parameters for the subcommands that run every planner themselves.
fn params_for_all_planners(params: &ParamArgs) -> Result<planner::Params, Error> {
    if params.planner != PlannerKind::Dp {
        return Err(Error::Usage("compare and scale run every planner: choose them with --planners, not --planner"));
    }
    params_of(params)
}

/// The last line of defence: a report or a text about to be printed or
/// written must not carry a non-finite number.
fn finite<T: serde::Serialize + ?Sized>(what: &str, value: &T) -> Result<(), Error> {
    Ok(check_finite(what, value)?)
}

fn finite_text(what: &str, text: &str) -> Result<(), Error> {
    Ok(check_finite_text(what, text)?)
}

/// Why a subcommand failed, printed as `error: ...`; each keeps its source.
#[derive(Debug, Error)]
pub enum Error {
    /// Reading the record or the parameters, or the last-line output check.
    #[error(transparent)]
    Cli(#[from] CliError),
    /// The study, run, comparison or scaling could not run.
    #[error(transparent)]
    Run(#[from] RunError),
    /// An unknown sensor, objective or baseline name.
    #[error(transparent)]
    Name(#[from] NameError),
    /// A report file could not be written.
    #[error(transparent)]
    Report(#[from] ReportError),
    /// The synthetic record could not be written (`awe synth`).
    #[error(transparent)]
    Synth(#[from] RecordError),
    /// Writing to stdout failed (`awe man`).
    #[error("writing to stdout: {0}")]
    Stdout(#[from] std::io::Error),
    /// Options that do not go together.
    #[error("{0}")]
    Usage(&'static str),
}

/// Every kind [`Error::kind`] (and a usage error of the argument parser)
/// gives in `--json` output.
pub const ERROR_KINDS: [&str; 11] = [
    "usage",
    "record",
    "parameter",
    "config_file",
    "power_table",
    "export_limit",
    "option",
    "limit",
    "solver",
    "non_finite",
    "output",
];

impl Error {
    /// The error's kind in `--json` output, one of [`ERROR_KINDS`].
    pub fn kind(&self) -> &'static str {
        match self {
            Error::Cli(CliError::Record(_)) => "record",
            Error::Cli(CliError::Config(_))
            | Error::Run(RunError::Config(_))
            | Error::Run(RunError::Fit(FitError::Config(_))) => "parameter",
            // A record on which the forecast cannot be fitted.
            Error::Run(RunError::Fit(_)) => "record",
            Error::Cli(CliError::ConfigFile(_)) => "config_file",
            Error::Cli(CliError::PowerTable(_)) => "power_table",
            Error::Cli(CliError::NonFinite { .. }) => "non_finite",
            Error::Run(RunError::Option { .. }) | Error::Name(_) => "option",
            Error::Run(RunError::Limit { .. }) => "limit",
            Error::Run(RunError::ExportLimit { .. }) => "export_limit",
            // The program runs in no cancellation scope: a `Cancelled` (a
            // solver's error) cannot happen here.
            Error::Run(RunError::Solve(_)) => "solver",
            Error::Report(_) | Error::Synth(_) | Error::Stdout(_) => "output",
            Error::Usage(_) => "usage",
        }
    }
}

impl Command {
    /// Whether the subcommand prints its report as JSON (`--json`).
    fn prints_json(&self) -> bool {
        match self {
            Command::Study { json, .. }
            | Command::Compare { json, .. }
            | Command::Scale { json, .. }
            | Command::Fit { json, .. } => *json,
            Command::Run { .. } | Command::Synth { .. } | Command::Completions { .. } | Command::Man => false,
        }
    }
}

fn dispatch(command: Command, say: Say) -> Result<(), Error> {
    match command {
        Command::Study { record, params, out, json, alphas, threads, forecasts, eval, cap } => {
            let p = params_of(&params)?;
            let eval = evaluation_of(&eval)?;
            let loaded = load(&record, &p)?;
            let alphas = study::parse_alphas(&alphas)?;
            let limit = cap.limit(&loaded.record)?;
            // Under an export limit every run is flown twice (cap-aware and -blind).
            let ways = if limit.is_none() { 1 } else { 2 };
            let input = study::StudyInput::new(&loaded.record, &p, &alphas)
                .with_sha256(loaded.sha256.clone())
                .with_planner(params.planner)
                .with_export_limit(limit);
            if !forecasts.is_empty() {
                // A study of several forecasts refuses an export limit itself.
                let input = input.with_evaluation(eval);
                return study_of_forecasts(&loaded, &input, &forecasts, threads, json, &out, say);
            }
            let setup = eval.prepare(&loaded.record, &p)?;
            let epochs = setup.test.intervals().saturating_sub(1);
            if let Some(line) = crate::fit::summary(&setup.fitted) {
                say.note(&line);
            }
            // Fitted once: the study's runs take the values made here.
            let input = input.with_evaluation(Evaluation { fitted_given: Some(setup.fitted), ..eval });
            let bar = say.progress(ways * 3 * epochs, "study");
            let execution = study::Execution { threads: threads.into(), tick: &|| bar.inc(1) };
            let report = study::run(&input, &execution)?;
            bar.finish_and_clear();
            let table = study_out::table(&report);
            finite("study report", &report)?;
            finite_text("study table", &table)?;
            finite_text("study.csv", &study_out::csv(&report))?;
            let extras = study_out::Extras::new(&loaded, &report);
            let files = study_out::write(&report, &extras, &out)?;
            if json {
                print!("{}", study_out::json(&report));
            } else {
                print!("{table}");
            }
            say.wrote(&files);
            say.note(&format!("study wall time: {:.2} s", report.wall_time_s));
            Ok(())
        }
        Command::Run { record, params, sensor, objective, alpha, baseline, trajectory, eval, cap } => {
            let p = params_of(&params)?;
            let eval = evaluation_of(&eval)?;
            let rec = load(&record, &p)?.record;
            let subject = match baseline.as_deref() {
                Some(b) => Subject::baseline(b)?,
                None => Subject::Controller {
                    sensor: sensor.expect("clap requires --sensor"),
                    objective: Objective::parse(objective.as_deref().expect("clap requires --objective"), alpha)?,
                    planner: params.planner,
                },
            };
            let setup = eval.prepare(&rec, &p)?.with_export_limit(cap.limit.limit(&rec)?, cap.cap_blind)?;
            if let Some(line) = crate::fit::summary(&setup.fitted) {
                say.note(&line);
            }
            let bar = say.progress(setup.test.intervals().saturating_sub(1), "run");
            let out = evaluation::run_prepared(&setup, subject, &|| bar.inc(1))?;
            bar.finish_and_clear();
            let (label, t, m) = (&out.label, &out.trajectory, &out.metrics);
            finite("metrics", m)?;
            finite("interval", &out.ci95)?;
            let ci = out.ci95.map_or(String::new(), |[lo, hi]| format!(" [95 % {lo:.4}, {hi:.4}]"));
            let part = if out.first > 0 {
                format!(" over the test part ({} intervals from interval {})", t.gates.len(), out.first)
            } else {
                String::new()
            };
            let cut = m.p1_curtailed_kw.map_or(String::new(), |c| format!(", curtailed {c:.4}"));
            let line = format!(
                "{label}: mean net power {:.4} kW{ci} (p1 {:.4}, p2 {:.4}, p3 {:.4}{cut}), ratio {}, travel {:.2} km, {} moves{part}",
                m.mean_power_kw, m.p1_kw, m.p2_kw, m.p3_kw, study_out::ratio(m.ratio), m.travel_km, m.moves
            );
            let limit = setup.test_limit();
            let csv = trajectory.as_ref().map(|_| {
                let mut s = String::from("k,time,altitude_m,move_km,wind_m_s,p1_kw,p2_kw,p3_kw,net_kw");
                s.push_str(if t.curtailed.is_some() { ",cap_kw,p1_curtailed_kw\n" } else { "\n" });
                for (k, (&g, pw)) in t.gates.iter().zip(&t.power).enumerate() {
                    s.push_str(&format!(
                        "{k},{},{},{},{},{},{},{},{}",
                        format_time(rec.times_s[out.first + k]),
                        out.heights_m[g],
                        t.moves_km[k],
                        t.wind[k],
                        pw.p1,
                        pw.p2,
                        pw.p3,
                        pw.net()
                    ));
                    if let Some(cut) = &t.curtailed {
                        // No cap: an empty field (the file carries no infinity).
                        let c = limit.at(k);
                        let c = if c.is_finite() { c.to_string() } else { String::new() };
                        s.push_str(&format!(",{c},{}", cut[k]));
                    }
                    s.push('\n');
                }
                s
            });
            if let (Some(path), Some(csv)) = (&trajectory, &csv) {
                finite_text(&format!("trajectory {}", path.display()), csv)?;
            }
            println!("{line}");
            if let (Some(path), Some(s)) = (trajectory, csv) {
                crate::files::write_file(&path, s.as_bytes())?;
                say.wrote(&[path]);
            }
            Ok(())
        }
        Command::Compare { record, params, out, json, sensor, objective, alpha, planners, eval, cap } => {
            let p = params_for_all_planners(&params)?;
            let eval = evaluation_of(&eval)?;
            let rec = load(&record, &p)?.record;
            let options = CompareOptions {
                objective: Objective::parse(&objective, alpha)?,
                sensors: sensor.map_or(Sensor::ALL.to_vec(), |s| vec![s]),
                planners,
            };
            let report = compare::compare_capped(&rec, &p, &options, &eval, &cap.limit.limit(&rec)?, cap.cap_blind)?;
            let table = compare_out::table(&report);
            finite("compare report", &report)?;
            finite_text("compare table", &table)?;
            let file = compare_out::write(&report, &out)?;
            if json {
                print!("{}", compare_out::json(&report));
            } else {
                print!("{table}");
            }
            say.wrote(&[file]);
            Ok(())
        }
        Command::Scale { record, params, out, json, epochs } => {
            let p = params_for_all_planners(&params)?;
            let rec = load(&record, &p)?.record;
            let options = ScaleOptions { epochs, ..ScaleOptions::default() };
            let report = scale::scale(&rec, &p, &options)?;
            let table = scale_out::table(&report);
            finite("scale report", &report)?;
            finite_text("scale table", &table)?;
            let files = scale_out::write(&report, &out)?;
            if json {
                print!("{}", scale_out::json(&report));
            } else {
                print!("{table}");
            }
            say.wrote(&files);
            Ok(())
        }
        Command::Fit { record, params, forecast, train_days, sigma, json } => {
            if !forecast.is_fitted() {
                return Err(Error::Usage("awe fit fits --forecast shear or gpkf (persistence and memory fit nothing)"));
            }
            let p = params_of(&params)?;
            let eval = Evaluation { train_days, sigma, forecast, bootstrap: 0, ..Evaluation::default() };
            eval.validate()?;
            let rec = load(&record, &p)?.record;
            let fitted = eval.fit_forecast(&rec, &p)?;
            finite("fitted values", &fitted)?;
            let data = match (eval.sigma_mode(), train_days) {
                (SigmaMode::Full, _) | (_, None) => "the whole record".to_string(),
                (_, Some(d)) => format!("the training part (the first {} days)", planner::num::Num(d)),
            };
            print!("{}", if json { crate::fit::json(&fitted) } else { crate::fit::toml(&fitted, &data) });
            Ok(())
        }
        Command::Synth { seed, out } => {
            let r = planner::record::synth::generate(seed);
            r.write_wide_csv(&out)?;
            say.note(&format!(
                "wrote {} ({} intervals, {} gates, seed {seed})",
                out.display(),
                r.intervals(),
                r.gates()
            ));
            Ok(())
        }
        Command::Completions { shell } => {
            clap_complete::generate(shell, &mut Cli::command(), "awe", &mut std::io::stdout());
            Ok(())
        }
        Command::Man => {
            clap_mangen::Man::new(Cli::command()).render(&mut std::io::stdout())?;
            Ok(())
        }
    }
}
