//! One Likert rating as the journal records it, and the scale it is given on.

use crate::reward::Weights;
use serde::{Deserialize, Serialize};

/// One Likert rating.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LikertRecord {
    /// The item's 1-based position in the phase's (blinded) order; absent in journals written
    /// before undo of a rating existed.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub item: Option<usize>,
    /// Scenario name.
    pub scenario: String,
    /// `w*`, `w1` (slight perturbation) or `w2` (large perturbation).
    pub condition: String,
    /// The weights the trajectory was optimal for.
    #[serde(with = "crate::reward::wire")]
    pub weights: Weights,
    /// 1 (not at all like my preference) … 7 (exactly my preference).
    pub rating: u8,
    /// Time from showing to the key press (timing).
    pub response_ms: f64,
}

/// The Likert scale: 1 (not at all how I want a car to drive) … 7 (exactly).
pub const RATING_SCALE: std::ops::RangeInclusive<u8> = 1..=7;

impl LikertRecord {
    /// Whether this record can be the `number`-th (1-based) rating of its phase: a rating on the
    /// scale, naming that item if it names one. Else what is wrong.
    pub fn check_position(&self, number: usize) -> Result<(), String> {
        if !RATING_SCALE.contains(&self.rating) {
            return Err(format!(
                "Likert rating {number} is {}, outside the scale 1-7",
                self.rating
            ));
        }
        match self.item {
            Some(i) if i != number => Err(format!("Likert rating {number} names item {i}")),
            _ => Ok(()),
        }
    }
}
