//! `drivepref oracle`: a simulated user answers every query, headless.

use super::CliError;
use super::common::{EngineArgs, OracleOverrides, create_journal, open_for_resume, resolve};
use clap::Args;
use drivepref::elicit::Elicitation;
use drivepref::oracle::{self, RelativeSchedule, StepReport};
use drivepref::relative::RelativeReference;
use drivepref::session::{Header, NullLog, SessionLog};
use drivepref::world::scenario_file::builtin_scenarios;
use serde_json::json;
use std::io::Write;
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct OracleArgs {
    /// Query generator: active, non-active or non-synthesis.
    #[arg(long, value_name = "METHOD")]
    method: Option<String>,
    /// Simulated user: ideal, flip:P or boltzmann:B.
    #[arg(long, value_name = "TEACHER")]
    teacher: Option<String>,
    /// True weights a,b,c,d,e (road boundary, lanes, speed, heading, collision), normalised; or
    /// a file written by `drivepref export`.
    #[arg(long, value_name = "W", allow_hyphen_values = true)]
    w_true: Option<String>,
    /// One JSON object per line instead of text.
    #[arg(long)]
    json: bool,
    /// Write the session journal here (a new file).
    #[arg(long, value_name = "PATH", conflicts_with = "resume")]
    session: Option<PathBuf>,
    /// Continue the interrupted session in this journal (its header gives every setting).
    #[arg(long, value_name = "PATH")]
    resume: Option<PathBuf>,
    #[command(flatten)]
    engine: EngineArgs,
}

fn print_step(out: &mut impl Write, json: bool, step: &StepReport) -> std::io::Result<()> {
    if json {
        let mut line = json!({"query": step.query, "m": step.m, "answer": step.answer.letter(),
               "psi": drivepref::reward::wire::shown(&step.psi), "ms": step.ms,
               "objective": step.objective,
               "information_bits": step.information_bits,
               "answer_probability": step.answer_probability});
        if let Some(r) = &step.relative_reward {
            line["relative_reward"] = json!(r.mean);
            line["relative_reward_min"] = json!(r.min);
        }
        writeln!(out, "{line}")?;
    } else {
        let relative = step
            .relative_reward
            .as_ref()
            .map(|r| format!("  rel={:.3} rel_min={:.3}", r.mean, r.min))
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

pub fn run(args: &OracleArgs) -> Result<i32, CliError> {
    let io_err = |what: &str, e: std::io::Error| CliError::Io(format!("{what}: {e}"));
    let (cfg, mut engine, mut log, pending): (_, _, Box<dyn SessionLog>, _) =
        if let Some(path) = &args.resume {
            let r = open_for_resume(path, "oracle")?;
            (r.config, r.engine, Box::new(r.writer), r.pending)
        } else {
            let overrides = OracleOverrides {
                method: args.method.clone(),
                teacher: args.teacher.clone(),
                w_true: args.w_true.clone(),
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
            (cfg, engine, log, None)
        };
    let relative = {
        let e = engine.config();
        RelativeReference::new(
            &e.world,
            &e.bounds,
            &builtin_scenarios(),
            &cfg.oracle.w_true,
            &e.synthesis.planner,
        )
    };
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let mut write_error: Option<std::io::Error> = None;
    let json = args.json;
    let summary = oracle::run(
        &mut engine,
        &cfg.oracle.teacher,
        &cfg.oracle.w_true,
        cfg.oracle.queries,
        log.as_mut(),
        pending.as_ref(),
        Some(RelativeSchedule {
            reference: &relative,
            also_at: &[],
        }),
        |step, _| {
            if write_error.is_none() {
                write_error = print_step(&mut out, json, step).err();
            }
            std::ops::ControlFlow::Continue(())
        },
    )
    .map_err(|e| io_err("cannot write the session journal", e))?;
    if let Some(e) = write_error {
        return Err(io_err("cannot write output", e));
    }
    let r = if json {
        writeln!(out, "{}", json!({"summary": summary}))
    } else {
        let relative = match (summary.relative_reward, summary.relative_reward_min) {
            (Some(mean), Some(min)) => format!(" rel={mean:.3} rel_min={min:.3}"),
            _ => String::new(),
        };
        writeln!(
            out,
            "final: method={} queries={} m={:.4}{relative} median_ms={:.1} p95_ms={:.1}",
            summary.method, summary.queries, summary.m, summary.median_ms, summary.p95_ms
        )
    };
    r.map_err(|e| io_err("cannot write output", e))?;
    Ok(0)
}
