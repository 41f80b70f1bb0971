//! Options shared by several subcommands, and their resolution into a checked config.

use clap::Args;
use drivepref::config::{Config, ValidConfig, parse_weights};
use drivepref::input_error::InputError;
use drivepref::query::Method;
use drivepref::teacher::Teacher;
use std::path::PathBuf;

/// Options that override the config file.
#[derive(Args, Debug, Default, Clone)]
pub struct EngineArgs {
    /// Config file (default: the compiled-in defaults, the same as the shipped config.toml).
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Seed of every random draw.
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
    /// Number of queries.
    #[arg(long, value_name = "N")]
    pub queries: Option<usize>,
}

/// Overrides of the oracle section, checked one flag at a time.
#[derive(Debug, Default, Clone)]
pub struct OracleOverrides {
    pub method: Option<String>,
    pub teacher: Option<String>,
    pub w_true: Option<String>,
}

/// Load the config (file or defaults), apply flag overrides, and check the result.
pub fn resolve(
    args: &EngineArgs,
    oracle: &OracleOverrides,
    queries_into_tui: bool,
) -> Result<ValidConfig, InputError> {
    let (mut cfg, text, source) = match &args.config {
        Some(path) => {
            let (c, t) = Config::load(path)?;
            (c, t, path.display().to_string())
        }
        None => (Config::default(), String::new(), "defaults".to_string()),
    };
    // The file must be valid on its own: its errors name its lines.
    cfg.validate(&source, &text)?;
    if let Some(seed) = args.seed {
        cfg.oracle.seed = seed;
    }
    if let Some(q) = args.queries {
        if q == 0 {
            return Err(InputError::flag("--queries", "must be ≥ 1"));
        }
        if queries_into_tui {
            cfg.tui.queries = q;
        } else {
            cfg.oracle.queries = q;
        }
    }
    if let Some(m) = &oracle.method {
        Method::parse(m).ok_or_else(|| {
            InputError::flag(
                "--method",
                format!("unknown method `{m}`: expected active, non-active or non-synthesis"),
            )
        })?;
        cfg.oracle.method = m.clone();
    }
    if let Some(t) = &oracle.teacher {
        Teacher::parse(t).map_err(|e| InputError::flag("--teacher", e))?;
        cfg.oracle.teacher = t.clone();
    }
    if let Some(w) = &oracle.w_true {
        let w = parse_weights(w).map_err(|e| InputError::flag("--w-true", e))?;
        cfg.oracle.w_true = w.to_vec();
    }
    cfg.validate("command line", "")
}
