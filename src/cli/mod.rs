//! Command-line parsing and the subcommands.

mod common;
mod drive_cmd;
mod experiment_cmd;
mod export_cmd;
mod oracle_cmd;
mod plan_check_cmd;
mod replay_cmd;
mod run_cmd;

use clap::{Parser, Subcommand};
use drivepref::input_error::InputError;

/// Learn how you want a car to drive, from your answers to "A or B?".
#[derive(Parser, Debug)]
#[command(name = "drivepref", version, about)]
struct Cli {
    #[command(subcommand)]
    command: Option<Command>,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// Teach drivepref how you want the car to drive (the interactive TUI; the default).
    #[command(
        mut_arg("seed", |a| a.help("Seed of every random draw (default: a random one, written to the journal)")),
        mut_arg("queries", |a| a.help("Number of questions before the ratings (default: 20, config tui.queries)")),
    )]
    Run(run_cmd::RunArgs),
    /// Continue an interrupted `run` session in the TUI.
    Resume(run_cmd::ResumeArgs),
    /// Run a simulated user headless (the paper's simulation experiment, one run).
    #[command(
        mut_arg("seed", |a| a.help("Seed of every random draw (default: 1, config oracle.seed)")),
        mut_arg("queries", |a| a.help("Number of queries; 0 measures the prior alone, before any answer (default: 200, config oracle.queries)")),
    )]
    Oracle(oracle_cmd::OracleArgs),
    /// The paper's simulation experiment: methods × runs × queries, with t-tests and plots.
    #[command(
        mut_arg("seed", |a| a.help("Seed of run 1 (default: 1, config oracle.seed)")),
        mut_arg("queries", |a| a.help("Queries per run (default: 200, config oracle.queries)")),
    )]
    Experiment(experiment_cmd::ExperimentArgs),
    /// Step through a recorded session, or verify it (`--verify`).
    Replay(replay_cmd::ReplayArgs),
    /// Print what a session learned (weights, answers, Likert results).
    Export(export_cmd::ExportArgs),
    /// Check the planner: how often it reaches the best of 64 random starts.
    #[command(
        mut_arg("seed", |a| a.help("Seed of the random weights and starts (default: 1, config oracle.seed)")),
        mut_arg("queries", |a| a.hide(true)),
    )]
    PlanCheck(plan_check_cmd::PlanCheckArgs),
    /// Drive a learned (or given) reward in a scenario: drawn, or as JSON.
    Drive(drive_cmd::DriveArgs),
    /// The built-in simulated people: one line per persona, its name and its rule.
    Personas(PersonasArgs),
}

/// Run the program; returns the exit code.
pub fn main() -> i32 {
    let cli = match Cli::try_parse() {
        Ok(c) => c,
        Err(e) => {
            let _ = e.print();
            return e.exit_code();
        }
    };
    let result = match cli.command {
        Some(Command::Run(args)) => run_cmd::run(&args),
        Some(Command::Resume(args)) => run_cmd::resume(&args),
        Some(Command::Oracle(args)) => oracle_cmd::run(&args),
        Some(Command::Experiment(args)) => experiment_cmd::run(&args),
        Some(Command::Replay(args)) => replay_cmd::run(&args),
        Some(Command::Export(args)) => export_cmd::run(&args),
        Some(Command::PlanCheck(args)) => plan_check_cmd::run(&args),
        Some(Command::Drive(args)) => drive_cmd::run(&args),
        Some(Command::Personas(args)) => personas(&args),
        None => run_cmd::run(&run_cmd::RunArgs::default()),
    };
    match result {
        Ok(code) => code,
        Err(CliError::ClosedPipe) => CliError::ClosedPipe.exit_code(),
        // The teacher died because Ctrl-C stopped it (the handler's thread may not have ended
        // the process yet): the run ends as the interrupt would have.
        Err(CliError::Teacher(_)) if drivepref::teacher::exec::interrupted() => {
            eprintln!("stopped by Ctrl-C");
            130
        }
        Err(e) => {
            eprintln!("error: {e}");
            e.exit_code()
        }
    }
}

/// A failure of a subcommand.
#[derive(Debug)]
pub enum CliError {
    /// Bad user input (exit code 2).
    Input(InputError),
    /// Could not write output or a file (exit code 1).
    Io(String),
    /// A simulated teacher failed to answer (exit code 2; the journal keeps every answer given).
    Teacher(String),
    /// Standard output was closed by its reader (`| head`): stop quietly, exit code 141 as a
    /// Unix tool killed by SIGPIPE.
    ClosedPipe,
}

/// An error writing standard output: a closed pipe ends quietly, anything else (a full disk) is
/// one error line and exit code 1.
pub fn output_error(e: std::io::Error) -> CliError {
    if e.kind() == std::io::ErrorKind::BrokenPipe {
        CliError::ClosedPipe
    } else {
        CliError::Io(format!("cannot write output: {e}"))
    }
}

/// Write one line to standard output and flush it, without the panic of `println!`.
pub fn write_line(args: std::fmt::Arguments<'_>) -> Result<(), CliError> {
    use std::io::Write;
    let mut out = std::io::stdout().lock();
    out.write_fmt(args)
        .and_then(|_| out.write_all(b"\n"))
        .and_then(|_| out.flush())
        .map_err(output_error)
}

/// `println!` that returns a `CliError` instead of panicking on a closed pipe or a full disk.
macro_rules! out {
    ($($arg:tt)*) => {
        $crate::cli::write_line(format_args!($($arg)*))
    };
}
pub(crate) use out;

/// `drivepref personas` flags.
#[derive(clap::Args, Debug)]
pub struct PersonasArgs {
    /// Also each persona's ceiling in every built-in scenario: the best rating any drive can
    /// get from it (a direct search over your car's controls, its judgement without noise),
    /// and its mean.
    #[arg(long)]
    ceiling: bool,
    /// With --ceiling, also each persona's best reward: the weights (of the world's features,
    /// with the prior's signs) whose drives it rates highest, by a direct search over w (about
    /// 35 s a persona on 2 cores); its ratings, their mean and the regret no reward of these
    /// features avoids.
    #[arg(long, requires = "ceiling")]
    best_reward: bool,
}

/// `drivepref personas`: `persona:NAME  RULE`, one line each; with `--ceiling`, a
/// `ceiling:` line per persona and scenario and one with each persona's mean.
fn personas(args: &PersonasArgs) -> Result<i32, CliError> {
    use drivepref::teacher::{Persona, Taste, ceiling, persona::DEFAULT_NOISE};
    for taste in Taste::ALL {
        out!("persona:{:<12} {}", taste.name(), taste.rule())?;
    }
    if !args.ceiling {
        return Ok(0);
    }
    let world = drivepref::elicit::EngineConfig::default().world;
    let bounds = world.bounds();
    let scenarios =
        drivepref::config::Config::scenarios_of(world.model, drivepref::session::FORMAT_VERSION);
    let settings = drivepref::query::SynthesisConfig::default().planner;
    for taste in Taste::ALL {
        let persona = Persona {
            taste,
            noise: DEFAULT_NOISE,
        };
        let found = ceiling::ceilings(&world, &bounds, &scenarios, &persona);
        for (s, c) in scenarios.iter().zip(&found) {
            out!(
                "ceiling: persona={} scenario={} rating={} score={:.3} legal={}",
                taste.name(),
                s.name,
                c.rating(),
                c.score,
                if c.legal { "yes" } else { "no" }
            )?;
        }
        let mean = found.iter().map(|c| f64::from(c.rating())).sum::<f64>() / found.len() as f64;
        let legal = found.iter().filter(|c| c.legal).count();
        out!(
            "ceiling: persona={} mean_rating={mean:.2} legal={legal}/{}",
            taste.name(),
            found.len()
        )?;
        if args.best_reward {
            let best = drivepref::teacher::best_reward::best_reward(
                &world, &bounds, &scenarios, &persona, &settings,
            );
            let ratings: Vec<String> = best.ratings.iter().map(u8::to_string).collect();
            let w: Vec<String> = best.w[..world.feature_count()]
                .iter()
                .map(|x| format!("{x:.3}"))
                .collect();
            out!(
                "best_reward: persona={} mean_rating={:.2} regret={:.2} ratings={} w={}",
                taste.name(),
                best.mean_rating(),
                best.regret(&found),
                ratings.join(","),
                w.join(",")
            )?;
        }
    }
    Ok(0)
}

impl CliError {
    fn exit_code(&self) -> i32 {
        match self {
            CliError::Input(_) | CliError::Teacher(_) => 2,
            CliError::ClosedPipe => 141,
            CliError::Io(_) => 1,
        }
    }
}

impl std::fmt::Display for CliError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CliError::Input(e) => write!(f, "{e}"),
            CliError::Io(e) | CliError::Teacher(e) => write!(f, "{e}"),
            CliError::ClosedPipe => write!(f, "standard output closed"),
        }
    }
}

impl From<InputError> for CliError {
    fn from(e: InputError) -> Self {
        CliError::Input(e)
    }
}
