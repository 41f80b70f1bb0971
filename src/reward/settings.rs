//! The `[posterior]` section of `config.toml`: the answer model (update rule, β, δ, lapse) and
//! the adaptive Metropolis sampler, with their ranges and checks.

use super::{AnswerModel, Param, SamplerConfig, UpdateRule};
use crate::range::Range;
use crate::setting::{SettingError, within};
use serde::{Deserialize, Serialize};

/// Rationality β (the road world's 70; the paper's 1).
pub const BETA: Range = Range::above(0.0, 10_000.0);
/// Log-sd of a learned β's or δ's log-normal prior.
pub const LOG_SD: Range = Range::above(0.0, 10.0);
/// |w·ψ| ≤ 2 for unit w and clipped ψ: a larger margin makes every answer a tie.
pub const TIE_MARGIN: Range = Range::closed(0.0, 2.0);
pub const SAMPLES: Range = Range::closed(1.0, 100_000.0);
pub const BURN_IN: Range = Range::closed(0.0, 1_000_000.0);
pub const THIN: Range = Range::closed(1.0, 1_000.0);
pub const ADAPT_INTERVAL: Range = Range::closed(1.0, 1_000_000.0);
pub const INITIAL_SD: Range = Range::above(0.0, 10.0);
/// Independent chains per query, run in parallel (1: the original's single chain).
pub const CHAINS: Range = Range::closed(1.0, 64.0);
/// burn_in + samples × thin per query (the paper's 21,000).
pub const MAX_SAMPLER_STEPS: f64 = 10_000_000.0;

/// `[posterior]` as written (unchecked).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PosteriorSection {
    pub update: String,
    pub beta: f64,
    pub learn_beta: bool,
    pub beta_log_sd: f64,
    pub tie_margin: f64,
    pub learn_tie_margin: bool,
    pub tie_margin_log_sd: f64,
    pub lapse: f64,
    pub samples: usize,
    pub burn_in: usize,
    pub thin: usize,
    pub adapt_interval: usize,
    pub initial_sd: f64,
    /// Independent chains per query, run in parallel; the samples are split between them. A
    /// journal of format ≤ 4 (no key) ran 1.
    pub chains: usize,
}

impl Default for PosteriorSection {
    /// drivepref's defaults, the best combination measured (docs/results.md, "Asking fewer
    /// questions"): the logistic model (eq. 8) with β = 70, ties with δ = 1, a 5 % lapse
    /// (re-measured in the road world), and a shorter chain (M = 1000, thin 5, burn-in 500),
    /// which information gain needs no more than, split over two chains on the two cores.
    fn default() -> Self {
        PosteriorSection {
            update: UpdateRule::Logistic.name().into(),
            beta: 70.0,
            learn_beta: false,
            beta_log_sd: 1.0,
            tie_margin: 1.0,
            learn_tie_margin: false,
            tie_margin_log_sd: 1.0,
            lapse: 0.05,
            samples: 1000,
            burn_in: 500,
            thin: 5,
            chains: 2,
            ..PosteriorSection::paper()
        }
    }
}

/// The checked `[posterior]`: what the posterior is built from.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PosteriorSettings {
    pub model: AnswerModel,
    pub sampler: SamplerConfig,
}

impl PosteriorSection {
    /// The paper's: eq. 14, β = 1, strict answers, no lapse, M = 2000, thin 10, burn-in 1000.
    pub fn paper() -> Self {
        let s = SamplerConfig::default();
        PosteriorSection {
            update: UpdateRule::Hinge.name().into(),
            beta: 1.0,
            learn_beta: false,
            beta_log_sd: 1.0,
            tie_margin: 0.0,
            learn_tie_margin: false,
            tie_margin_log_sd: 1.0,
            lapse: 0.0,
            samples: s.samples,
            burn_in: s.burn_in,
            thin: s.thin,
            adapt_interval: s.adapt_interval,
            initial_sd: s.initial_sd,
            chains: s.chains,
        }
    }

    /// The answer model and sampler these settings describe, every value in its range.
    pub fn check(&self) -> Result<PosteriorSettings, SettingError> {
        Ok(PosteriorSettings {
            model: self.answer_model()?,
            sampler: self.sampler()?,
        })
    }

    fn answer_model(&self) -> Result<AnswerModel, SettingError> {
        let rule = UpdateRule::parse(&self.update).ok_or_else(|| {
            SettingError::new(
                "update",
                format!(
                    "unknown update `{}`: expected hinge (eq. 14) or logistic (eq. 8)",
                    self.update
                ),
            )
        })?;
        within("beta", self.beta, BETA)?;
        within("beta_log_sd", self.beta_log_sd, LOG_SD)?;
        within("tie_margin_log_sd", self.tie_margin_log_sd, LOG_SD)?;
        within("tie_margin", self.tie_margin, TIE_MARGIN)?;
        if self.learn_tie_margin && self.tie_margin <= 0.0 {
            return Err(SettingError::new(
                "tie_margin",
                "must be > 0 when learn_tie_margin = true (it is the prior median)",
            ));
        }
        if !(self.lapse.is_finite() && (0.0..1.0).contains(&self.lapse)) {
            return Err(SettingError::new(
                "lapse",
                format!("must be in [0, 1), got {}", self.lapse),
            ));
        }
        if rule == UpdateRule::Hinge && (self.tie_margin > 0.0 || self.learn_tie_margin) {
            return Err(SettingError::new(
                "tie_margin",
                "needs update = \"logistic\": the hinge (eq. 14) has no tie model",
            ));
        }
        let param = |value: f64, learn: bool, log_sd: f64| {
            if learn {
                Param::Learned {
                    median: value,
                    log_sd,
                }
            } else {
                Param::Fixed(value)
            }
        };
        Ok(AnswerModel {
            rule,
            beta: param(self.beta, self.learn_beta, self.beta_log_sd),
            delta: param(
                self.tie_margin,
                self.learn_tie_margin,
                self.tie_margin_log_sd,
            ),
            lapse: self.lapse,
        })
    }

    fn sampler(&self) -> Result<SamplerConfig, SettingError> {
        within("samples", self.samples as f64, SAMPLES)?;
        within("burn_in", self.burn_in as f64, BURN_IN)?;
        within("thin", self.thin as f64, THIN)?;
        within("adapt_interval", self.adapt_interval as f64, ADAPT_INTERVAL)?;
        within("initial_sd", self.initial_sd, INITIAL_SD)?;
        within("chains", self.chains as f64, CHAINS)?;
        let steps = self.burn_in as f64 + self.samples as f64 * self.thin as f64;
        if steps > MAX_SAMPLER_STEPS {
            return Err(SettingError::new(
                "samples",
                format!(
                    "burn_in + samples × thin is {steps} sampler steps per query, more than {MAX_SAMPLER_STEPS}"
                ),
            ));
        }
        Ok(SamplerConfig {
            samples: self.samples,
            burn_in: self.burn_in,
            thin: self.thin,
            adapt_interval: self.adapt_interval,
            initial_sd: self.initial_sd,
            chains: self.chains,
        })
    }
}
