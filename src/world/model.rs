//! Which world a session drives in: the paper's original world, or the `road` world whose features
//! mean what a person sees. One seam, two implementations: [`super::World`] dispatches on this.

use serde::{Deserialize, Serialize};

/// The world model (`world.model` in config.toml).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum WorldModel {
    /// The original code's world exactly (Sec. VI): Euler dynamics that may reverse, Gaussian
    /// features summed over 5 states. `--preset paper` and every fidelity figure use it.
    #[default]
    Paper,
    /// Cars that never reverse, a road edge that costs more the further beyond it, collision
    /// from the continuous motion, speed features for slow / moderate / fast, and a plausible
    /// other car (drivepref's default).
    Road,
}

impl WorldModel {
    pub const ALL: [WorldModel; 2] = [WorldModel::Paper, WorldModel::Road];

    pub fn name(self) -> &'static str {
        match self {
            WorldModel::Paper => "paper",
            WorldModel::Road => "road",
        }
    }

    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == s)
    }

    /// Number of features (and weights): 5 (paper) or 6 (road).
    pub fn feature_count(self) -> usize {
        self.feature_names().len()
    }

    /// The features' names, in order.
    pub fn feature_names(self) -> &'static [&'static str] {
        match self {
            WorldModel::Paper => &super::features::FEATURE_NAMES,
            WorldModel::Road => &super::road_features::ROAD_FEATURE_NAMES,
        }
    }

    /// The features' short names (file keys).
    pub fn feature_keys(self) -> &'static [&'static str] {
        match self {
            WorldModel::Paper => &super::features::FEATURE_KEYS,
            WorldModel::Road => &super::road_features::ROAD_FEATURE_KEYS,
        }
    }
}
