//! Export of what a session learned, in a documented schema (docs/reference.md, "Export schema").

use super::LikertRecord;
use crate::reward::{Samples, Weights, norm};
use crate::world::WorldModel;
use serde::{Deserialize, Serialize};

/// Schema name and version of an export.
pub const EXPORT_SCHEMA: &str = "drivepref-export/1";

/// Mean and spread of one weight.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct WeightSummary {
    pub feature: String,
    pub mean: f64,
    pub sd: f64,
}

/// Mean rating of one Likert condition.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct LikertSummary {
    pub condition: String,
    pub ratings: usize,
    pub mean: f64,
}

/// The export document.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Export {
    pub schema: String,
    /// Answers the posterior holds: A, B or equal (skips and reference answers excluded).
    pub answers: usize,
    /// E\[w\] normalised to unit length, in the paper's order: usable as `--w-true FILE` or as
    /// `[oracle] w_true` in a config.
    pub w_true: Vec<f64>,
    /// Per feature, in the paper's order: posterior mean and standard deviation of w.
    pub weights: Vec<WeightSummary>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub likert: Vec<LikertSummary>,
}

impl Export {
    pub fn new(
        world: WorldModel,
        answers: usize,
        samples: &Samples,
        likert: &[LikertRecord],
    ) -> Self {
        let mean = samples.mean();
        let sd = samples.sd();
        let n = norm(&mean);
        let unit: Weights = if n > 0.0 { mean.map(|x| x / n) } else { mean };
        let weights = (0..world.feature_count())
            .map(|i| WeightSummary {
                feature: world.feature_keys()[i].to_string(),
                mean: mean[i],
                sd: sd[i],
            })
            .collect();
        let mut conditions: Vec<String> = likert.iter().map(|l| l.condition.clone()).collect();
        conditions.sort();
        conditions.dedup();
        let likert = conditions
            .into_iter()
            .map(|c| {
                let r: Vec<f64> = likert
                    .iter()
                    .filter(|l| l.condition == c)
                    .map(|l| f64::from(l.rating))
                    .collect();
                LikertSummary {
                    condition: c,
                    ratings: r.len(),
                    mean: r.iter().sum::<f64>() / r.len().max(1) as f64,
                }
            })
            .collect();
        Export {
            schema: EXPORT_SCHEMA.to_string(),
            answers,
            w_true: unit[..world.feature_count()].to_vec(),
            weights,
            likert,
        }
    }
}
