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
    /// from the continuous motion, speed features for slow / moderate / fast, lane choice,
    /// roughness and the gap kept, and a plausible other car (drivepref's default; ten features).
    Road,
    /// The road world as journal formats 2–4 drove it: the same dynamics, limits and scenarios,
    /// its first six features only. Old journals replay in it; `world.model = "road-6"` picks it.
    #[serde(rename = "road-6")]
    RoadSix,
}

impl WorldModel {
    pub const ALL: [WorldModel; 3] = [WorldModel::Paper, WorldModel::Road, WorldModel::RoadSix];

    pub fn name(self) -> &'static str {
        match self {
            WorldModel::Paper => "paper",
            WorldModel::Road => "road",
            WorldModel::RoadSix => "road-6",
        }
    }

    /// Whether this is a road world (`road` or `road-6`): its dynamics, limits and scenarios.
    pub fn is_road(self) -> bool {
        matches!(self, WorldModel::Road | WorldModel::RoadSix)
    }

    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|m| m.name() == s)
    }

    /// Number of features (and weights): 5 (paper), 10 (road) or 6 (road-6).
    pub fn feature_count(self) -> usize {
        self.feature_names().len()
    }

    /// The features' names, in order.
    pub fn feature_names(self) -> &'static [&'static str] {
        match self {
            WorldModel::Paper => &super::features::FEATURE_NAMES,
            WorldModel::Road => &super::road_features::ROAD_FEATURE_NAMES,
            WorldModel::RoadSix => {
                &super::road_features::ROAD_FEATURE_NAMES[..super::road_features::ROAD6_FEATURES]
            }
        }
    }

    /// The sign each weight must have under the world's prior (+1: ≥ 0, −1: ≤ 0, 0: either):
    /// the road world's [`super::road_features::WEIGHT_SIGNS`]; none in `paper` and `road-6`,
    /// whose prior is the paper's unit ball.
    pub fn weight_signs(self) -> [i8; super::FEATURE_DIM] {
        match self {
            WorldModel::Road => super::pad_signs(&super::road_features::WEIGHT_SIGNS),
            WorldModel::Paper | WorldModel::RoadSix => [0; super::FEATURE_DIM],
        }
    }

    /// The features' short names (file keys).
    pub fn feature_keys(self) -> &'static [&'static str] {
        match self {
            WorldModel::Paper => &super::features::FEATURE_KEYS,
            WorldModel::Road => &super::road_features::ROAD_FEATURE_KEYS,
            WorldModel::RoadSix => {
                &super::road_features::ROAD_FEATURE_KEYS[..super::road_features::ROAD6_FEATURES]
            }
        }
    }
}
