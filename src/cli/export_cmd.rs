//! `drivepref export PATH [--format toml|json]`: what a session learned.

use super::CliError;
use super::common::read_journal_reporting;
use clap::{Args, ValueEnum};
use drivepref::reward::Answer;
use drivepref::session::export::Export;
use std::path::PathBuf;

#[derive(Clone, Copy, Debug, ValueEnum)]
pub enum Format {
    Toml,
    Json,
}

#[derive(Args, Debug)]
pub struct ExportArgs {
    /// The session journal.
    path: PathBuf,
    /// Output format.
    #[arg(long, value_enum, default_value = "toml")]
    format: Format,
}

pub fn run(args: &ExportArgs) -> Result<i32, CliError> {
    let shown = args.path.display().to_string();
    let journal = read_journal_reporting(&args.path)?;
    // The whole of `replay --verify`: a journal it rejects is not exported (exit 2, its first
    // mismatch named), so nothing export counts is something verify rejects.
    let (mismatches, _, checked) = drivepref::session::verify::verify_reading(&shown, &journal)?;
    let s = match (mismatches.first(), checked) {
        (None, Some(s)) => s,
        (first, _) => {
            eprintln!(
                "error: {} (replay --verify rejects this journal; nothing exported)",
                first.map_or("the journal does not verify", String::as_str)
            );
            return Ok(2);
        }
    };
    // A skip is kept as a query but is not an answer: it leaves the posterior as it was.
    let answers = s.rebuilt.answers();
    let reference = journal
        .header
        .reference
        .iter()
        .filter(|(_, a)| *a != Answer::Skip)
        .count();
    if answers == 0 && reference == 0 {
        // The posterior is the prior: its mean is sampling noise, not a learned reward.
        eprintln!(
            "error: {shown}: the session holds no answers (skips are not answers), so nothing \
             was learned (no export)"
        );
        return Ok(1);
    }
    let export = Export::new(
        s.config.engine.world.model,
        answers,
        s.engine.samples(),
        &s.rebuilt.likert,
    );
    let text = match args.format {
        Format::Toml => {
            let body = toml::to_string(&export).map_err(|e| CliError::Io(e.to_string()))?;
            format!(
                "# drivepref export of {} (schema {}); weights in the paper's order.\n{body}",
                args.path.display(),
                drivepref::session::export::EXPORT_SCHEMA
            )
        }
        Format::Json => {
            serde_json::to_string_pretty(&export).map_err(|e| CliError::Io(e.to_string()))?
        }
    };
    super::out!("{}", text.trim_end())?;
    Ok(0)
}
