//! A setting's check, as the layer that owns it writes it: the key it names (within its
//! section) and what is wrong. [`crate::config`] adds the file, the line and the section.
//!
//! Each layer owns its section of `config.toml`: [`crate::world::settings`],
//! [`crate::reward::settings`], [`crate::query::settings`], [`crate::teacher::settings`] and
//! [`crate::tui_settings`] hold the section's keys, defaults, ranges and checks, and turn it into
//! the checked value their code uses.
//!
//! ```
//! use drivepref::range::Range;
//! use drivepref::setting::within;
//! assert!(within("beta", 70.0, Range::above(0.0, 10_000.0)).is_ok());
//! let e = within("beta", -1.0, Range::above(0.0, 10_000.0)).unwrap_err();
//! assert_eq!((e.key, e.message.as_str()), ("beta", "must be in (0, 10000], got -1"));
//! ```

use crate::range::Range;

/// A setting that failed its check: its key within the section, and the message.
#[derive(Clone, Debug, PartialEq)]
pub struct SettingError {
    pub key: &'static str,
    pub message: String,
}

impl SettingError {
    pub fn new(key: &'static str, message: impl Into<String>) -> Self {
        SettingError {
            key,
            message: message.into(),
        }
    }
}

/// `v` is inside `range`, or the error every numeric setting reports: "must be in R, got v".
pub fn within(key: &'static str, v: f64, range: Range) -> Result<(), SettingError> {
    if range.contains(v) {
        Ok(())
    } else {
        Err(SettingError::new(
            key,
            format!("must be in {range}, got {v}"),
        ))
    }
}

/// Queries of a session (`tui.queries`) and of each run of an experiment.
pub const QUERIES: Range = Range::closed(1.0, 100_000.0);
/// Queries of an `oracle` run (`oracle.queries`, `--queries`): 0 measures the prior alone, what
/// the learner drives before any answer.
pub const ORACLE_QUERIES: Range = Range::closed(0.0, 100_000.0);
