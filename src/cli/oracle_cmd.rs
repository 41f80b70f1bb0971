//! `drivepref oracle`: a simulated user answers every query, headless.

use super::CliError;
use super::common::{EngineArgs, OracleOverrides, resolve};
use clap::Args;
use drivepref::elicit::Elicitation;
use drivepref::oracle;
use serde_json::json;
use std::io::Write;

#[derive(Args, Debug)]
pub struct OracleArgs {
    /// Query generator: active, non-active or non-synthesis.
    #[arg(long, value_name = "METHOD")]
    method: Option<String>,
    /// Simulated user: ideal, flip:P or boltzmann:B.
    #[arg(long, value_name = "TEACHER")]
    teacher: Option<String>,
    /// True weights a,b,c,d,e (road boundary, lanes, speed, heading, collision); normalised.
    #[arg(long, value_name = "W", allow_hyphen_values = true)]
    w_true: Option<String>,
    /// One JSON object per line instead of text.
    #[arg(long)]
    json: bool,
    #[command(flatten)]
    engine: EngineArgs,
}

pub fn run(args: &OracleArgs) -> Result<i32, CliError> {
    let overrides = OracleOverrides {
        method: args.method.clone(),
        teacher: args.teacher.clone(),
        w_true: args.w_true.clone(),
    };
    let cfg = resolve(&args.engine, &overrides, false)?;
    let mut engine = Elicitation::new(cfg.engine.clone());
    let stdout = std::io::stdout();
    let mut out = stdout.lock();
    let mut write_error: Option<std::io::Error> = None;
    let json = args.json;
    let summary = oracle::run(
        &mut engine,
        &cfg.oracle.teacher,
        &cfg.oracle.w_true,
        cfg.oracle.queries,
        |step, _| {
            if write_error.is_some() {
                return;
            }
            let r = if json {
                writeln!(
                    out,
                    "{}",
                    json!({"query": step.query, "m": step.m, "answer": step.answer.letter(),
                           "psi": step.psi, "ms": step.ms, "objective": step.objective})
                )
            } else {
                writeln!(
                    out,
                    "query {:>3}  m={:.4}  answer={}  ms={:.1}",
                    step.query,
                    step.m,
                    step.answer.letter(),
                    step.ms
                )
            };
            if let Err(e) = r.and_then(|_| out.flush()) {
                write_error = Some(e);
            }
        },
    );
    if let Some(e) = write_error {
        return Err(CliError::Io(format!("cannot write output: {e}")));
    }
    let r = if json {
        writeln!(out, "{}", json!({"summary": summary}))
    } else {
        writeln!(
            out,
            "final: method={} queries={} m={:.4} median_ms={:.1} p95_ms={:.1}",
            summary.method, summary.queries, summary.m, summary.median_ms, summary.p95_ms
        )
    };
    r.map_err(|e| CliError::Io(format!("cannot write output: {e}")))?;
    Ok(0)
}
