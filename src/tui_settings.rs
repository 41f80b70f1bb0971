//! The `[tui]` section of `config.toml`: an interactive session's length, its lane-plot
//! renderer and when to suggest stopping. Plain settings, no terminal code: the TUI reads the
//! checked [`TuiConfig`].
//!
//! ```
//! use drivepref::tui_settings::TuiSection;
//! let bad = TuiSection { plot: "sixel".into(), ..TuiSection::default() };
//! assert_eq!(bad.check().unwrap_err().key, "plot");
//! ```

use crate::range::Range;
use crate::setting::{QUERIES, SettingError, within};
use serde::{Deserialize, Serialize};

/// The information of one answer is at most log2(3) bits.
pub const STOP_BELOW_BITS: Range = Range::closed(0.0, 2.0);

/// `[tui]` as written (unchecked).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TuiSection {
    pub queries: usize,
    pub plot: String,
    pub stop_below_bits: f64,
}

impl Default for TuiSection {
    fn default() -> Self {
        TuiSection {
            queries: 20,
            plot: "ascii".into(),
            stop_below_bits: 0.05,
        }
    }
}

/// How the TUI draws lane plots.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PlotStyle {
    Ascii,
    Braille,
}

impl PlotStyle {
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "ascii" => Some(PlotStyle::Ascii),
            "braille" => Some(PlotStyle::Braille),
            _ => None,
        }
    }
}

/// Settings of the interactive TUI.
#[derive(Clone, Debug, PartialEq)]
pub struct TuiConfig {
    pub queries: usize,
    pub plot: PlotStyle,
    /// Suggest stopping once the best next query is expected to teach less than this (bits).
    pub stop_below_bits: f64,
}

impl TuiSection {
    /// The session settings, every value in its range.
    pub fn check(&self) -> Result<TuiConfig, SettingError> {
        within("queries", self.queries as f64, QUERIES)?;
        within("stop_below_bits", self.stop_below_bits, STOP_BELOW_BITS)?;
        let plot = PlotStyle::parse(&self.plot).ok_or_else(|| {
            SettingError::new(
                "plot",
                format!("unknown plot `{}`: expected ascii or braille", self.plot),
            )
        })?;
        Ok(TuiConfig {
            queries: self.queries,
            plot,
            stop_below_bits: self.stop_below_bits,
        })
    }
}
