//! `drivepref oracle`: a simulated user answers every query, headless.

use super::CliError;
use super::common::{
    EngineArgs, OracleOverrides, TeacherArgs, create_journal, open_for_resume, resolve,
};
use clap::Args;
use drivepref::config::ValidConfig;
use drivepref::elicit::Elicitation;
use drivepref::input_error::InputError;
use drivepref::oracle::RunError;
use drivepref::oracle::{self, LikertReport, RelativeSchedule, StepReport, Summary};
use drivepref::query::Query;
use drivepref::relative::RelativeReference;
use drivepref::session::{Header, LikertRecord, NullLog, SessionLog};
use drivepref::teacher::{Teaching, TeachingPlan};
use drivepref::world::scenario::NamedScenario;
use serde_json::json;
use std::io::Write;
use std::path::{Path, PathBuf};

#[derive(Args, Debug)]
pub struct OracleArgs {
    /// Query generator: plausible, active (also called synthesis), non-active or
    /// non-synthesis (default: the preset's, else config oracle.method, which ships as
    /// plausible; `--preset paper` and `road-6` use active).
    #[arg(long, value_name = "METHOD")]
    method: Option<String>,
    /// Simulated user: ideal, flip:P, boltzmann:B[:T], persona:NAME[:NOISE] (`drivepref
    /// personas` lists the names) or exec:CMD (a program speaking the JSON Lines protocol) [default: ideal].
    #[arg(long, value_name = "TEACHER")]
    teacher: Option<String>,
    #[command(flatten)]
    teacher_args: TeacherArgs,
    /// Measure the relative reward (`rel`, `rel_prior`) after every N answers as well as after
    /// the last (0: the last only; each measurement plans the estimate in every scenario)
    /// (default: config oracle.relative_every, which ships as 0; `--preset paper` and `road-6`
    /// use 10).
    #[arg(long, value_name = "N")]
    relative_every: Option<usize>,
    /// One JSON object per line instead of text.
    #[arg(long)]
    json: bool,
    /// Write the session journal here (a new file) (default: none, nothing is written).
    #[arg(long, value_name = "PATH", conflicts_with = "resume")]
    session: Option<PathBuf>,
    /// Continue the interrupted session in this journal (its header gives every setting, so
    /// flags that would change the run are refused with it) (default: none, a new run).
    #[arg(
        long,
        value_name = "PATH",
        conflicts_with_all = [
            "method", "teacher", "w_true", "likert", "teacher_timeout",
            "config", "seed", "queries", "preset", "acquisition",
        ]
    )]
    resume: Option<PathBuf>,
    #[command(flatten)]
    engine: EngineArgs,
}

/// A teacher that failed is bad input (exit 2), the journal keeping every answer before it; a
/// journal that cannot be written is an I/O failure (exit 1).
fn run_error(e: RunError) -> CliError {
    match e {
        RunError::Journal(e) => CliError::Io(format!("cannot write the session journal: {e}")),
        RunError::Teacher(e) => CliError::Teacher(e.to_string()),
        RunError::Inconsistent(m) => CliError::Input(InputError::new("journal", m)),
    }
}

fn print_rating(
    out: &mut impl Write,
    json: bool,
    rated: &oracle::RatedItem,
    number: usize,
    of: usize,
) -> std::io::Result<()> {
    let broken: Vec<&str> = rated.broken.iter().map(|r| r.name()).collect();
    let item = &rated.item;
    if json {
        let line = json!({"likert_item": number, "of": of, "scenario": item.scenario.name,
            "condition": item.condition.name(), "rating": rated.rating, "broken": broken});
        writeln!(out, "{line}")?;
    } else {
        writeln!(
            out,
            "rating {number:>2}/{of}  {:<22} {:<2}  rating={}{}",
            item.scenario.name,
            item.condition.name(),
            rated.rating,
            if broken.is_empty() {
                String::new()
            } else {
                format!("  broken={}", broken.join(","))
            }
        )?;
    }
    out.flush()
}

/// `rel=0.999 rel_min=0.998`, `rel=undefined rel_min=undefined` where it is defined in no
/// scenario, and ` rel_undefined=K` when it is undefined in K of them.
fn relative_text(mean: Option<f64>, min: Option<f64>, undefined: usize) -> String {
    let shown = |v: Option<f64>| v.map_or("undefined".to_string(), |v| format!("{v:.3}"));
    let mut text = format!("rel={} rel_min={}", shown(mean), shown(min));
    if undefined > 0 {
        text.push_str(&format!(" rel_undefined={undefined}"));
    }
    text
}

fn print_step(out: &mut impl Write, json: bool, step: &StepReport) -> std::io::Result<()> {
    if json {
        let mut line = json!({"query": step.query, "m": step.m, "answer": step.answer.letter(),
               "psi": drivepref::reward::wire::shown(&step.psi), "ms": step.ms,
               "objective": step.objective,
               "information_bits": step.information_bits,
               "answer_probability": step.answer_probability});
        if let Some(r) = &step.relative_reward {
            // null where it is undefined in every scenario.
            line["relative_reward"] = json!(r.mean);
            line["relative_reward_min"] = json!(r.min);
            if r.undefined > 0 {
                line["relative_undefined"] = json!(r.undefined);
            }
        }
        writeln!(out, "{line}")?;
    } else {
        let relative = step
            .relative_reward
            .as_ref()
            .map(|r| format!("  {}", relative_text(r.mean, r.min, r.undefined)))
            .unwrap_or_default();
        writeln!(
            out,
            "query {:>3}  m={:.4}  answer={}  info={:.3}b  ms={:.1}{relative}",
            step.query,
            step.m,
            step.answer.letter(),
            step.information_bits,
            step.ms
        )?;
    }
    out.flush()
}

/// An oracle run at its start: a resumed journal's state, or a new run's.
struct RunStart {
    cfg: ValidConfig,
    engine: Elicitation,
    log: Box<dyn SessionLog>,
    /// A query the resumed journal shows as asked but not answered.
    pending: Option<Query>,
    /// The resumed journal's Likert phase has begun.
    likert_begun: bool,
    /// The scenarios the resumed journal's Likert phase recorded (None: none, or unrecorded).
    likert_scenarios: Option<Vec<NamedScenario>>,
    /// The Likert ratings the resumed journal holds.
    rated: Vec<LikertRecord>,
    /// The journal format the run is written in (a resumed journal's own).
    format: u32,
}

pub fn run(args: &OracleArgs) -> Result<i32, CliError> {
    let mut run = match &args.resume {
        Some(path) => {
            let mut r = resume(path)?;
            if let Some(n) = args.relative_every {
                // What is measured, not what is asked: a resumed run may measure differently.
                r.cfg.oracle.relative_every = n;
            }
            r
        }
        None => start_new(args)?,
    };
    let mut teaching = start_teaching(&run.cfg, &run.engine)?;
    // A resumed journal of an older format rates and measures in its day's scenarios.
    let scenarios = drivepref::config::Config::scenarios_of(run.cfg.engine.world.model, run.format);
    let relative = {
        let e = run.engine.config();
        RelativeReference::new(
            &e.world,
            &e.bounds,
            &scenarios,
            &run.cfg.oracle.w_true,
            &e.synthesis.planner,
        )
    };
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let summary = ask_queries(&mut out, args.json, &mut run, &mut teaching, &relative)?;
    let likert = if run.cfg.oracle.likert {
        Some(rate_likert(
            &mut out,
            args.json,
            &mut run,
            &mut teaching,
            &scenarios,
            &relative,
        )?)
    } else {
        None
    };
    teaching
        .finish()
        .map_err(|e| CliError::Teacher(e.to_string()))?;
    oracle::record_end(run.log.as_mut(), &run.engine).map_err(|e| run_error(e.into()))?;
    print_final(&mut out, args.json, &summary, likert.as_ref()).map_err(super::output_error)?;
    Ok(0)
}

/// The interrupted session of the journal at `path`, reopened for appending.
fn resume(path: &Path) -> Result<RunStart, CliError> {
    let r = open_for_resume(path, "oracle")?;
    Ok(RunStart {
        cfg: r.config,
        engine: r.engine,
        log: Box::new(r.writer),
        pending: r.pending,
        likert_begun: r.likert_begun,
        likert_scenarios: r.likert_scenarios,
        rated: r.likert,
        format: r.format,
    })
}

/// A new run of the flags' settings, its journal created when `--session` names one.
fn start_new(args: &OracleArgs) -> Result<RunStart, CliError> {
    let overrides = OracleOverrides {
        method: args.method.clone(),
        teacher: args.teacher.clone(),
        teacher_args: args.teacher_args.clone(),
        relative_every: args.relative_every,
    };
    let cfg = resolve(&args.engine, &overrides, false)?;
    let engine = Elicitation::new(cfg.engine.clone());
    let log: Box<dyn SessionLog> = match &args.session {
        Some(path) => {
            let header = Header::new("oracle", &cfg, cfg.oracle.queries, &[]);
            Box::new(create_journal(
                path,
                &header,
                "use --resume to continue it, or choose another path",
            )?)
        }
        None => Box::new(NullLog),
    };
    Ok(RunStart {
        cfg,
        engine,
        log,
        pending: None,
        likert_begun: false,
        likert_scenarios: None,
        rated: Vec::new(),
        format: drivepref::session::FORMAT_VERSION,
    })
}

/// The configured teacher, started: one that judges trajectories needs trajectory queries, and
/// an external one is stopped by SIGINT and SIGTERM.
fn start_teaching(cfg: &ValidConfig, engine: &Elicitation) -> Result<Teaching, CliError> {
    let teacher = &cfg.oracle.teacher;
    if teacher.needs_trajectories()
        && engine.config().space != drivepref::query::QuerySpace::Trajectories
    {
        return Err(CliError::Input(InputError::flag(
            "--teacher",
            format!("`{teacher}` judges trajectories; feature-space queries have none"),
        )));
    }
    if matches!(teacher, drivepref::teacher::Teacher::Exec(_)) {
        // An external teacher runs in a process group of its own, out of the terminal's reach:
        // SIGINT and SIGTERM stop it here, then end the run as the signal would have.
        let _ = ctrlc::set_handler(|| {
            drivepref::teacher::exec::stop_all_interrupted();
            std::process::exit(130);
        });
    }
    Teaching::start(
        teacher,
        &engine.config().world,
        TeachingPlan {
            queries: cfg.oracle.queries,
            likert: cfg.oracle.likert,
            timeout: cfg.oracle.teacher_timeout,
        },
    )
    .map_err(|e| CliError::Teacher(e.to_string()))
}

/// The queries, each answered by the teacher and printed as it is answered.
fn ask_queries(
    out: &mut impl Write,
    json: bool,
    run: &mut RunStart,
    teaching: &mut Teaching,
    relative: &RelativeReference,
) -> Result<Summary, CliError> {
    let mut write_error: Option<std::io::Error> = None;
    let spec = oracle::Run {
        w_true: &run.cfg.oracle.w_true,
        queries: run.cfg.oracle.queries,
        already_shown: run.pending.as_ref(),
        relative: Some(RelativeSchedule {
            reference: relative,
            every: run.cfg.oracle.relative_every,
            also_at: &[],
        }),
    };
    let summary = oracle::run(
        &mut run.engine,
        teaching,
        run.log.as_mut(),
        &spec,
        |step, _| {
            if write_error.is_none() {
                write_error = print_step(&mut *out, json, step).err();
            }
            std::ops::ControlFlow::Continue(())
        },
    )
    .map_err(run_error)?;
    match write_error {
        Some(e) => Err(super::output_error(e)),
        None => Ok(summary),
    }
}

/// The Likert phase (continued where a resumed journal left it), each rating printed as it is
/// given; its items are planned in the phase's recorded scenarios, else in `scenarios`.
fn rate_likert(
    out: &mut impl Write,
    json: bool,
    run: &mut RunStart,
    teaching: &mut Teaching,
    scenarios: &[NamedScenario],
    relative: &RelativeReference,
) -> Result<LikertReport, CliError> {
    let mut write_error: Option<std::io::Error> = None;
    let report = oracle::run_likert(
        &run.engine,
        teaching,
        run.likert_scenarios.as_deref().unwrap_or(scenarios),
        relative,
        run.log.as_mut(),
        (run.likert_begun, &run.rated),
        |r, number, of| {
            if write_error.is_none() {
                write_error = print_rating(&mut *out, json, r, number, of).err();
            }
        },
    )
    .map_err(run_error)?;
    match write_error {
        Some(e) => Err(super::output_error(e)),
        None => Ok(report),
    }
}

/// The run's last lines: the summary (and the Likert report), as one JSON object or as text.
fn print_final(
    out: &mut impl Write,
    json: bool,
    summary: &Summary,
    likert: Option<&LikertReport>,
) -> std::io::Result<()> {
    if json {
        let mut line = json!({"summary": summary});
        if let Some(l) = likert {
            line["likert"] = json!(l);
        }
        return writeln!(out, "{line}");
    }
    let relative = if summary.relative_reward.is_some() || summary.relative_undefined > 0 {
        let shown = |v: Option<f64>| v.map_or("undefined".to_string(), |v| format!("{v:.3}"));
        format!(
            " {} rel_prior={} rel_prior_min={}",
            relative_text(
                summary.relative_reward,
                summary.relative_reward_min,
                summary.relative_undefined
            ),
            shown(summary.relative_reward_prior),
            shown(summary.relative_reward_prior_min)
        )
    } else {
        String::new()
    };
    // A run that made no query (a resume inside the Likert phase) has no timings to show.
    let timings = match (summary.median_ms, summary.p95_ms) {
        (Some(median), Some(p95)) => format!(" median_ms={median:.1} p95_ms={p95:.1}"),
        _ => String::new(),
    };
    let both_bad = summary
        .both_bad
        .map_or(String::new(), |b| format!(" both_bad={b:.3}"));
    writeln!(
        out,
        "final: method={} queries={} m={:.4}{relative}{both_bad}{timings}",
        summary.method, summary.queries, summary.m
    )?;
    match likert {
        Some(l) => writeln!(out, "{}", l.line()),
        None => Ok(()),
    }
}
