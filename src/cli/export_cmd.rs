//! `drivepref export PATH [--format toml|json]`: what a session learned.

use super::CliError;
use super::common::open_readonly;
use clap::{Args, ValueEnum};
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
    let s = open_readonly(&args.path)?;
    if s.learned_nothing() {
        eprintln!(
            "error: {}: the session holds no answers, so nothing was learned (no export)",
            args.path.display()
        );
        return Ok(1);
    }
    let export = Export::new(
        s.config.engine.world.model,
        s.engine.answers(),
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
