//! `drivepref run` (the default) and `drivepref resume`: the interactive TUI.

use super::CliError;
use super::common::{
    EngineArgs, OracleOverrides, create_journal, open_for_resume, prior_comparisons, resolve,
};
use clap::Args;
use drivepref::config::PlotStyle;
use drivepref::elicit::Elicitation;
use drivepref::input_error::InputError;
use drivepref::session::{Header, rebuild};
use drivepref::tui::{self, app::App, worker::EngineTask};
use drivepref::world::scenario::NamedScenario;
use drivepref::world::scenario_file::load_scenario_dir;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};

#[derive(Args, Debug, Default)]
pub struct RunArgs {
    /// Lane-plot renderer: ascii or braille (default: ascii, config tui.plot).
    #[arg(long, value_name = "STYLE")]
    plot: Option<String>,
    /// Write the session journal here (default: sessions/<UTC date-time>.jsonl).
    #[arg(long, value_name = "PATH")]
    session: Option<PathBuf>,
    /// Start from the answers of a reference session (a journal) (default: none, the prior).
    #[arg(long, value_name = "PATH")]
    prior: Option<PathBuf>,
    /// Use the scenarios in this directory for the Likert phase (default: the built-in 10).
    #[arg(long, value_name = "DIR")]
    scenarios: Option<PathBuf>,
    #[command(flatten)]
    engine: EngineArgs,
}

#[derive(Args, Debug)]
pub struct ResumeArgs {
    /// The journal of the interrupted session.
    path: PathBuf,
    /// Lane-plot renderer: ascii or braille (default: the journal's tui.plot).
    #[arg(long, value_name = "STYLE")]
    plot: Option<String>,
    /// Use the scenarios in this directory for the Likert phase (default: the ones the
    /// journal records once the ratings have begun, else the built-in 10).
    #[arg(long, value_name = "DIR")]
    scenarios: Option<PathBuf>,
}

pub fn stdout_is_terminal() -> bool {
    std::io::stdout().is_terminal()
}

/// `--scenarios DIR`'s, else the built-in ones a session of `model` in journal format `format`
/// rates in (`Config::scenarios_of`).
fn scenarios(
    dir: &Option<PathBuf>,
    model: drivepref::world::WorldModel,
    format: u32,
) -> Result<Vec<NamedScenario>, InputError> {
    match dir {
        Some(d) => load_scenario_dir(d),
        None => Ok(drivepref::config::Config::scenarios_of(model, format)),
    }
}

fn plot_style(flag: &Option<String>, default: PlotStyle) -> Result<PlotStyle, InputError> {
    match flag {
        Some(s) => PlotStyle::parse(s).ok_or_else(|| {
            InputError::flag(
                "--plot",
                format!("unknown plot `{s}`: expected ascii or braille"),
            )
        }),
        None => Ok(default),
    }
}

fn require_terminal() -> Result<(), CliError> {
    if std::io::stdin().is_terminal() && stdout_is_terminal() {
        Ok(())
    } else {
        Err(CliError::Input(InputError::new(
            "terminal",
            "drivepref run needs an interactive terminal; for a headless run use `drivepref oracle`",
        )))
    }
}

fn default_session_path() -> PathBuf {
    let stamp = drivepref::session::utc_now().replace(':', "-");
    Path::new("sessions").join(format!("{stamp}.jsonl"))
}

pub fn run(args: &RunArgs) -> Result<i32, CliError> {
    let mut engine_args = args.engine.clone();
    if engine_args.seed.is_none() {
        engine_args.seed = Some(rand::random::<u64>() >> 12);
    }
    let cfg = resolve(&engine_args, &OracleOverrides::default(), true)?;
    let plot = plot_style(&args.plot, cfg.tui.plot)?;
    let scenarios = scenarios(
        &args.scenarios,
        cfg.engine.world.model,
        drivepref::session::FORMAT_VERSION,
    )?;
    let reference = match &args.prior {
        Some(p) => prior_comparisons(p)?,
        None => Vec::new(),
    };
    require_terminal()?;
    let path = args.session.clone().unwrap_or_else(default_session_path);
    let header = Header::new("run", &cfg, cfg.tui.queries, &reference);
    let writer = create_journal(&path, &header, "`drivepref resume` continues it")?;
    let engine = Elicitation::with_reference_and_history(cfg.engine.clone(), &reference, &[]);
    let task = EngineTask::new(engine, Box::new(writer), cfg.tui.queries, scenarios, None);
    interact(task, &cfg, plot, &path)
}

/// Run the TUI over `task` until the person quits; the journal at `path` keeps everything.
fn interact(
    task: EngineTask,
    cfg: &drivepref::config::ValidConfig,
    plot: PlotStyle,
    path: &Path,
) -> Result<i32, CliError> {
    let app = App::new(
        task.total,
        plot,
        tui::color_enabled(),
        Some(path.display().to_string()),
    )
    .with_stop_below(cfg.tui.stop_below_bits)
    .with_step_seconds(cfg.engine.world.dynamics.dt);
    tui::run(task, app).map_err(|e| CliError::Io(format!("terminal: {e}")))?;
    eprintln!("session saved in {}", path.display());
    Ok(0)
}

pub fn resume(args: &ResumeArgs) -> Result<i32, CliError> {
    let from_dir = args
        .scenarios
        .as_deref()
        .map(load_scenario_dir)
        .transpose()?;
    require_terminal()?;
    let r = open_for_resume(&args.path, "run")?;
    // Without --scenarios, the built-in ones of the journal's own format.
    let scenarios = match from_dir {
        Some(s) => s,
        None => drivepref::config::Config::scenarios_of(r.config.engine.world.model, r.format),
    };
    let plot = plot_style(&args.plot, r.config.tui.plot)?;
    let total = r.config.tui.queries;
    let mut task = EngineTask::new(r.engine, Box::new(r.writer), total, scenarios, r.pending);
    if r.likert_begun {
        // The ratings resume at the first unrated item, in the scenarios the journal recorded.
        if args.scenarios.is_some() && r.likert_scenarios.is_some() {
            return Err(CliError::Input(InputError::flag(
                "--scenarios",
                "this session's ratings have begun in the scenarios its journal records; \
                 resume it without --scenarios",
            )));
        }
        task = task.resuming_likert(r.likert_scenarios, r.likert);
    }
    interact(task, &r.config, plot, &args.path)
}

/// The replay viewer: ←/→ step through the answered queries.
pub fn replay_viewer(
    source: &str,
    journal: &drivepref::session::Journal,
    _rebuilt: &rebuild::Rebuilt,
) -> Result<i32, CliError> {
    let cfg = rebuild::header_config(source, &journal.header)?;
    let view = drivepref::tui::viewer::ReplayView::from_journal(
        &cfg.engine.world,
        &cfg.engine.bounds,
        &cfg.engine.synthesis.planner,
        journal,
        source.to_string(),
    );
    drivepref::tui::viewer::run(view).map_err(|e| CliError::Io(format!("terminal: {e}")))?;
    Ok(0)
}
