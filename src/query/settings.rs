//! The `[synthesis]` section of `config.toml`: the acquisition, and the L-BFGS limits of
//! synthesis and of the planner, with their ranges and checks.

use super::{Acquisition, SynthesisConfig};
use crate::optim;
use crate::range::Range;
use crate::reward::UpdateRule;
use crate::setting::{SettingError, within};
use serde::{Deserialize, Serialize};

/// L-BFGS iteration caps.
pub const ITERS: Range = Range::closed(1.0, 100_000.0);
/// The non-synthesis baseline's candidate set.
pub const CANDIDATES: Range = Range::closed(1.0, 100_000.0);
/// L-BFGS stopping tolerances.
pub const TOLERANCE: Range = Range::closed(0.0, 1.0);
/// Extra random restarts of active synthesis.
pub const MAX_RESTARTS: usize = 1000;

/// `[synthesis]` as written (unchecked).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SynthesisSection {
    pub acquisition: String,
    pub restarts: usize,
    pub max_iters: u64,
    pub tol_grad: f64,
    pub tol_cost: f64,
    pub planner_max_iters: u64,
    pub candidates: usize,
    /// Robust multi-start planning of synthesis starts (absent, i.e. false, in format-1
    /// journals).
    pub robust_starts: bool,
    /// The plausible library's bad drives include those the picture warns about (absent, i.e.
    /// false, before journal format 10). See [`SynthesisConfig::plausible_warned_bad`].
    pub plausible_warned_bad: bool,
}

impl Default for SynthesisSection {
    fn default() -> Self {
        let s = SynthesisConfig::default();
        SynthesisSection {
            // Measured best (docs/results.md): the paper's volume removal is one preset away.
            acquisition: Acquisition::Information.name().into(),
            restarts: s.restarts,
            max_iters: s.optimizer.max_iters,
            tol_grad: s.optimizer.tol_grad,
            tol_cost: s.optimizer.tol_cost,
            planner_max_iters: s.planner.max_iters,
            candidates: s.candidates,
            robust_starts: true,
            // Measured (docs/results.md, "Drives the picture warns about"): no question between
            // two warned drives, the personas' ratings unchanged.
            plausible_warned_bad: true,
        }
    }
}

impl SynthesisSection {
    /// The query generators' settings, every value in its range; the acquisition must fit the
    /// answer model's update `rule`.
    pub fn check(&self, rule: UpdateRule) -> Result<SynthesisConfig, SettingError> {
        let acquisition = Acquisition::named(&self.acquisition)
            .map_err(|m| SettingError::new("acquisition", m))?;
        if !acquisition.fits(rule) {
            return Err(SettingError::new("acquisition", Acquisition::MISFIT));
        }
        within("max_iters", self.max_iters as f64, ITERS)?;
        within("planner_max_iters", self.planner_max_iters as f64, ITERS)?;
        within("candidates", self.candidates as f64, CANDIDATES)?;
        if self.restarts > MAX_RESTARTS {
            return Err(SettingError::new(
                "restarts",
                format!("must be ≤ {MAX_RESTARTS}, got {}", self.restarts),
            ));
        }
        within("tol_grad", self.tol_grad, TOLERANCE)?;
        within("tol_cost", self.tol_cost, TOLERANCE)?;
        let optimizer = optim::Settings {
            max_iters: self.max_iters,
            tol_grad: self.tol_grad,
            tol_cost: self.tol_cost,
            ..optim::Settings::default()
        };
        Ok(SynthesisConfig {
            acquisition,
            restarts: self.restarts,
            optimizer,
            planner: optim::Settings {
                max_iters: self.planner_max_iters,
                ..optimizer
            },
            candidates: self.candidates,
            robust_starts: self.robust_starts,
            plausible_warned_bad: self.plausible_warned_bad,
        })
    }
}
