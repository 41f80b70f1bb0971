//! `drivepref experiment`: the paper's simulation experiment (Sec. VI) as one command: arms ×
//! runs × queries in parallel, with a progress bar, Ctrl-C that keeps the finished runs, and the
//! tables and figures written to a directory.

use super::CliError;
use super::common::{EngineArgs, OracleOverrides, TeacherArgs, resolve};
use clap::Args;
use drivepref::config::ValidConfig;
use drivepref::experiment::{self, Arm, Outcome, Plan, Progress, curves, plots, report};
use drivepref::input_error::InputError;
use drivepref::query::{Method, QuerySpace};
use drivepref::teacher::Teacher;
use indicatif::{ProgressBar, ProgressStyle};
use std::path::{Path, PathBuf};
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

#[derive(Args, Debug)]
pub struct ExperimentArgs {
    /// Methods to compare, comma-separated: active (also called synthesis), plausible,
    /// non-active, non-synthesis.
    #[arg(
        long,
        value_name = "LIST",
        default_value = "active,non-active,non-synthesis"
    )]
    methods: String,
    /// Runs per method (run r uses seed S + r - 1 in every arm).
    #[arg(long, value_name = "N", default_value_t = 10)]
    runs: usize,
    /// Simulated users, comma-separated: ideal, flip:P, boltzmann:B[:T], persona:NAME[:NOISE]
    /// (`drivepref personas` lists the names), personas (every built-in persona, one arm each; `drivepref personas` lists them); or one exec:CMD (the rest of the text is the command) [default: the config's, ideal].
    #[arg(long, value_name = "LIST")]
    teacher: Option<String>,
    #[command(flatten)]
    teacher_args: TeacherArgs,
    /// Output directory (default: results/<UTC date-time>/).
    #[arg(long, value_name = "DIR")]
    out: Option<PathBuf>,
    /// Also run every method with abstract queries: a unit feature difference chosen directly
    /// (the paper's thought experiment, Fig. 4 right).
    #[arg(long = "abstract")]
    abstract_queries: bool,
    /// Queries at which summary.md reports m, comma-separated (the last query is always added).
    #[arg(long, value_name = "LIST", default_value = "25,50,100")]
    checkpoints: String,
    /// Worker threads (default: one per core; at most 4 per core).
    #[arg(long, value_name = "N")]
    jobs: Option<usize>,
    /// Settings to compare, comma-separated: preset names (default, paper) or config files.
    /// Each is a group of arms. Without it, the --config/--preset settings alone, and without
    /// those the paper's (`--preset paper`): the experiment reproduces Sec. VI by default.
    #[arg(long, value_name = "LIST")]
    presets: Option<String>,
    /// No progress bar.
    #[arg(long)]
    quiet: bool,
    #[command(flatten)]
    engine: EngineArgs,
}

/// Worker threads allowed per core (`--jobs`).
const MAX_JOBS_PER_CORE: usize = 4;

fn parse_list<T>(
    flag: &'static str,
    text: &str,
    parse: impl Fn(&str) -> Result<T, String>,
) -> Result<Vec<T>, InputError> {
    let items: Vec<T> = text
        .split(',')
        .map(str::trim)
        .filter(|s| !s.is_empty())
        .map(&parse)
        .collect::<Result<_, _>>()
        .map_err(|e| InputError::flag(flag, e))?;
    if items.is_empty() {
        return Err(InputError::flag(flag, "needs at least one value"));
    }
    Ok(items)
}

/// The settings to compare, each with its name.
fn settings(args: &ExperimentArgs) -> Result<Vec<(String, ValidConfig)>, InputError> {
    let overrides = OracleOverrides {
        teacher_args: args.teacher_args.clone(),
        ..OracleOverrides::default()
    };
    let Some(list) = &args.presets else {
        // The experiment reproduces the paper: with no settings named, it runs the paper's.
        let mut engine = args.engine.clone();
        if engine.preset.is_none() && engine.config.is_none() {
            engine.preset = Some("paper".into());
        }
        let cfg = resolve(&engine, &overrides, false)?;
        let name = match (&engine.preset, &engine.config) {
            (Some(p), _) => p.clone(),
            (None, Some(p)) => p.display().to_string(),
            (None, None) => "paper".to_string(),
        };
        return Ok(vec![(name, cfg)]);
    };
    let items = parse_list("--presets", list, |s| Ok(s.to_string()))?;
    items
        .into_iter()
        .map(|item| {
            let engine = if drivepref::config::PRESETS.contains(&item.as_str()) {
                EngineArgs {
                    preset: Some(item.clone()),
                    ..args.engine.clone()
                }
            } else {
                let path = PathBuf::from(&item);
                if !path.is_file() {
                    return Err(InputError::flag(
                        "--presets",
                        format!(
                            "`{item}` is neither a preset ({}) nor a config file",
                            drivepref::config::PRESETS.join(", ")
                        ),
                    ));
                }
                EngineArgs {
                    config: Some(path),
                    preset: None,
                    ..args.engine.clone()
                }
            };
            let cfg = resolve(&engine, &overrides, false)?;
            let name = Path::new(&item)
                .file_stem()
                .map(|s| s.to_string_lossy().into_owned())
                .unwrap_or(item);
            Ok((name, cfg))
        })
        .collect()
}

/// Turn the arguments into the plan: settings × teachers × methods (× query spaces).
fn plan(args: &ExperimentArgs) -> Result<Plan, InputError> {
    let range = experiment::RUNS;
    if !range.contains(args.runs as f64) {
        return Err(InputError::flag(
            "--runs",
            format!("must be in {range}, got {}", args.runs),
        ));
    }
    if args.jobs == Some(0) {
        return Err(InputError::flag("--jobs", "must be ≥ 1"));
    }
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get());
    if let Some(j) = args.jobs.filter(|&j| j > MAX_JOBS_PER_CORE * cores) {
        return Err(InputError::flag(
            "--jobs",
            format!(
                "{j} is more than {} ({MAX_JOBS_PER_CORE} per core on these {cores} cores); \
                 the runs are CPU-bound, so more threads only wait",
                MAX_JOBS_PER_CORE * cores
            ),
        ));
    }
    let checkpoints = parse_list("--checkpoints", &args.checkpoints, |c| {
        c.parse::<usize>()
            .ok()
            .filter(|&q| q >= 1)
            .ok_or_else(|| format!("`{c}` is not a query number ≥ 1"))
    })?;
    let methods = parse_list("--methods", &args.methods, Method::named)?;
    let settings = settings(args)?;
    let first = &settings[0].1;
    let teachers = match &args.teacher {
        Some(t) if t.trim_start().starts_with("exec:") => {
            vec![Teacher::parse(t.trim_start()).map_err(|e| InputError::flag("--teacher", e))?]
        }
        // `personas`: every built-in persona, one arm each.
        Some(t) => parse_list("--teacher", t, |one| {
            if one == "personas" {
                Ok(drivepref::teacher::Taste::ALL
                    .map(|taste| {
                        Teacher::Persona(drivepref::teacher::Persona {
                            taste,
                            noise: drivepref::teacher::persona::DEFAULT_NOISE,
                        })
                    })
                    .to_vec())
            } else {
                Teacher::parse(one).map(|t| vec![t])
            }
        })?
        .into_iter()
        .flatten()
        .collect(),
        None => vec![first.oracle.teacher.clone()],
    };
    if let Some(t) = teachers.iter().find(|t| t.needs_trajectories())
        && args.abstract_queries
    {
        return Err(InputError::flag(
            "--abstract",
            format!("`{t}` judges trajectories; abstract queries have none"),
        ));
    }
    let spaces: &[QuerySpace] = if args.abstract_queries {
        &[QuerySpace::Trajectories, QuerySpace::Features]
    } else {
        &[QuerySpace::Trajectories]
    };
    let mut arms = Vec::new();
    for (name, cfg) in &settings {
        for teacher in &teachers {
            for &space in spaces {
                for &method in &methods {
                    arms.push(Arm {
                        setting: name.clone(),
                        teacher: teacher.clone(),
                        engine: drivepref::elicit::EngineConfig {
                            method,
                            space,
                            ..cfg.engine.clone()
                        },
                        w_true: cfg.oracle.w_true,
                    });
                }
            }
        }
    }
    if first.oracle.queries == 0 {
        // `oracle --queries 0` measures the prior alone; an experiment's curves need answers.
        return Err(InputError::flag(
            "--queries",
            format!(
                "an experiment needs at least 1 query (`drivepref oracle --queries 0` measures \
                 the prior alone); must be in {}",
                drivepref::setting::QUERIES
            ),
        ));
    }
    Ok(Plan {
        arms,
        runs: args.runs,
        queries: first.oracle.queries,
        seed: first.engine.seed,
        checkpoints,
        likert: first.oracle.likert,
        teacher_timeout: first.oracle.teacher_timeout,
    })
}

fn progress_bar(plan: &Plan, quiet: bool) -> ProgressBar {
    if quiet {
        return ProgressBar::hidden();
    }
    let total = (plan.total_runs() * plan.queries) as u64;
    let bar = ProgressBar::new(total);
    let style = ProgressStyle::with_template(
        "{elapsed_precise} [{bar:30}] {msg}, {percent}% of queries, ETA {eta}",
    )
    .map(|s| s.progress_chars("=> "))
    .unwrap_or_else(|_| ProgressStyle::default_bar());
    bar.set_style(style);
    bar.set_message(format!("runs 0/{}", plan.total_runs()));
    bar
}

fn write_file(path: &Path, contents: &[u8]) -> Result<(), CliError> {
    std::fs::write(path, contents)
        .map_err(|e| CliError::Io(format!("cannot write {}: {e}", path.display())))
}

/// Write every output of the experiment into `dir` (which exists); returns the files written.
fn write_outputs(
    dir: &Path,
    plan: &Plan,
    outcome: &Outcome,
    curves: &[curves::Curve],
    meta: &report::Meta,
) -> Result<Vec<PathBuf>, CliError> {
    let mut csv = Vec::new();
    report::write_csv(plan, outcome, &mut csv)
        .map_err(|e| CliError::Io(format!("cannot format m.csv: {e}")))?;
    let summary = report::summary(plan, outcome, curves, &plan.checkpoints, meta);
    let convergence =
        plots::convergence_svg(plan, curves).map_err(|e| CliError::Io(e.to_string()))?;
    let weights = plots::weights_svg(plan, outcome).map_err(|e| CliError::Io(e.to_string()))?;
    let mut files = vec![
        ("m.csv", csv),
        ("summary.md", summary.into_bytes()),
        ("convergence.svg", convergence.into_bytes()),
        ("weights.svg", weights.into_bytes()),
    ];
    if plan.likert {
        let mut likert = Vec::new();
        report::write_likert_csv(plan, outcome, &mut likert)
            .map_err(|e| CliError::Io(format!("cannot format likert.csv: {e}")))?;
        files.push(("likert.csv", likert));
    }
    let mut written = Vec::new();
    for (name, bytes) in files {
        let path = dir.join(name);
        write_file(&path, &bytes)?;
        written.push(path);
    }
    Ok(written)
}

pub fn run(args: &ExperimentArgs) -> Result<i32, CliError> {
    let plan = plan(args)?;
    let started = drivepref::session::utc_now();
    let stamp = started.replace(':', "-");
    let dir = args
        .out
        .clone()
        .unwrap_or_else(|| PathBuf::from("results").join(stamp));
    // Fail on an unwritable directory now, not after minutes of work.
    std::fs::create_dir_all(&dir)
        .map_err(|e| CliError::Io(format!("cannot create {}: {e}", dir.display())))?;
    let cancel = Arc::new(AtomicBool::new(false));
    {
        let cancel = Arc::clone(&cancel);
        // A second handler cannot be installed in one process; without one, Ctrl-C kills.
        // External teachers run in process groups of their own, out of the terminal's reach:
        // they are stopped here, and the runs talking to them are dropped as cancelled.
        let _ = ctrlc::set_handler(move || {
            cancel.store(true, Ordering::Relaxed);
            drivepref::teacher::exec::stop_all_interrupted();
        });
    }
    let mut pool = rayon::ThreadPoolBuilder::new();
    if let Some(j) = args.jobs {
        pool = pool.num_threads(j);
    }
    let pool = pool
        .build()
        .map_err(|e| CliError::Io(format!("cannot start worker threads: {e}")))?;
    let bar = progress_bar(&plan, args.quiet);
    let total_runs = plan.total_runs();
    let outcome = pool.install(|| {
        experiment::run_plan(&plan, &cancel, &|p: Progress| {
            bar.set_position(p.queries_done as u64);
            bar.set_message(format!("runs {}/{total_runs}", p.runs_done));
        })
    });
    bar.finish_and_clear();
    if let Some(failure) = &outcome.failure {
        return Err(CliError::Teacher(failure.clone()));
    }
    let cores = std::thread::available_parallelism()
        .map(|n| n.get())
        .unwrap_or(1);
    let meta = report::Meta {
        command: std::env::args().collect::<Vec<_>>().join(" "),
        started,
        cores,
    };
    if outcome.results.is_empty() {
        eprintln!("stopped before any run finished; nothing written");
        return Ok(130);
    }
    let curves = curves::curves(&plan, &outcome);
    let written = write_outputs(&dir, &plan, &outcome, &curves, &meta)?;
    for c in &curves {
        let name = plots::label(&plan, c.arm);
        match c.mean.last().filter(|m| m.is_finite()) {
            Some(last) => {
                super::out!("{name:<40} runs={:<3} m@{}={last:.4}", c.runs, plan.queries)?
            }
            None => super::out!("{name:<40} runs=0   (no run finished)")?,
        }
    }
    super::out!(
        "wall {:.1} s on {} threads; {} of {} runs",
        outcome.wall.as_secs_f64(),
        outcome.threads,
        outcome.results.len(),
        total_runs
    )?;
    for p in &written {
        super::out!("wrote {}", p.display())?;
    }
    if outcome.cancelled {
        eprintln!("stopped by Ctrl-C: the finished runs are written");
        return Ok(130);
    }
    Ok(0)
}
