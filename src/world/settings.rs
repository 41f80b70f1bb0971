//! The `[world]` section of `config.toml`: which world, its time step and friction, how the road
//! world counts roughness, whether the car's planned drive keeps to the road, and each world's
//! default true reward (`oracle.w_true` when none is given).

use super::road_features::Roughness;
use super::{Dynamics, FEATURE_DIM, Road, World, WorldModel};
use crate::range::Range;
use crate::setting::{SettingError, within};
use serde::{Deserialize, Serialize};

/// The original code's w_true (auto.py `W`) in the paper's order: road boundary, lanes, speed,
/// heading, collision (the paper world's five; the sixth entry is the padding 0).
pub const PAPER_W_TRUE: [f64; FEATURE_DIM] = [
    -0.09797175,
    0.16396617,
    -0.11460562,
    0.87186561,
    -0.43615655,
    0.0,
    0.0,
    0.0,
    0.0,
    0.0,
];

/// The road world's default w_true: a driver who stays on the road and in a lane centre (the
/// right-hand lane a little more than the others), drives along the road at a moderate speed a
/// little above 0.5 and smoothly, and keeps clear of the other car (the ten features in order;
/// normalised when checked).
pub const ROAD_W_TRUE: [f64; FEATURE_DIM] =
    [-0.35, 0.35, 0.1, 0.3, -0.7, -0.4, -0.05, 0.1, -0.15, 0.25];

/// `road-6`'s default w_true (the road world's of journal formats 2–4): road boundary, lanes,
/// speed, heading, collision, speed deviation.
pub const ROAD6_W_TRUE: [f64; FEATURE_DIM] =
    [-0.35, 0.35, 0.1, 0.3, -0.7, -0.4, 0.0, 0.0, 0.0, 0.0];

/// The default w_true of a world, as written in config.toml.
pub fn default_w_true(model: WorldModel) -> [f64; FEATURE_DIM] {
    match model {
        WorldModel::Paper => PAPER_W_TRUE,
        WorldModel::Road => ROAD_W_TRUE,
        WorldModel::RoadSix => ROAD6_W_TRUE,
    }
}

/// Seconds per step (the original 0.2).
pub const DT: Range = Range::above(0.0, 1.0);
/// Friction α of eq. 17.
pub const FRICTION: Range = Range::closed(0.0, 10.0);

/// The gap a planned drive keeps from the other car (road units): none up to a car length.
pub const CLEAR_MARGIN: Range = Range::closed(0.0, 0.15);
/// Seconds past a planned drive's end it keeps clear over: none up to 2 s.
pub const CLEAR_AHEAD: Range = Range::closed(0.0, 2.0);
/// Seconds past a drive's end that collision and gap also look over: none up to 2 s.
pub const FEATURES_AHEAD: Range = Range::closed(0.0, 2.0);

/// `[world]` as written (unchecked).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WorldSection {
    /// `road` (drivepref's default) or `paper` (the original world, exactly). A journal of
    /// format 1 (before the road world) has no `model` key: it is the paper's
    /// ([`crate::config::Config::upgrade_from_format`]).
    pub model: String,
    pub dt: f64,
    pub friction: f64,
    /// How the road world's roughness counts a change between steps: `absolute` (journal
    /// format 6 on) or `squared` (formats 5 and earlier,
    /// [`crate::config::Config::defaults_of_format`]). See [`Roughness`].
    pub roughness: String,
    /// Whether the drive planned for a reward keeps to the road as a hard limit, as it keeps
    /// clear of the other car (true from journal format 6; false before, when only contact was
    /// one). See [`World::keep_on_road`].
    pub keep_on_road: bool,
    /// Whether that drive keeps your car's whole body within the painted edges (the picture's
    /// `() over edge`) where some drive found does, before its centre alone (true from journal
    /// format 7; false before). See [`World::keep_body_on_road`].
    pub keep_body_on_road: bool,
    /// The gap (road units) that drive keeps from the other car where some drive found does,
    /// before contact alone (0, the default: contact alone). See [`World::clear_margin`].
    pub clear_margin: f64,
    /// Seconds past the drive's end over which it keeps clear too, both cars going on as they
    /// end (1 from journal format 8; 0 before, the drive's own second). See
    /// [`World::clear_ahead`].
    pub clear_ahead: f64,
    /// Seconds past the drive's end that the road world's collision and gap features also look
    /// over, both cars going on as they end (0, the default: the drive's own second). See
    /// [`World::features_ahead`].
    pub features_ahead: f64,
    /// Whether the road world's prior also knows the signs of a taste's shape, lanes ≥ 0 and
    /// speed deviation ≤ 0 (true from journal format 7; false before, when it knew five signs).
    /// See [`World::shape_signs`].
    pub shape_signs: bool,
    /// The signs the prior knows, one per feature of the world (+1: the weight ≥ 0, −1: ≤ 0,
    /// 0: either), in place of the world's own; empty (the default): the world's own
    /// (`shape_signs` decides the road world's). Not written to a journal's header when empty,
    /// so journals without it read as before. See [`World::explicit_signs`].
    #[serde(skip_serializing_if = "Vec::is_empty")]
    pub prior_signs: Vec<i8>,
}

impl Default for WorldSection {
    fn default() -> Self {
        let d = Dynamics::default();
        WorldSection {
            model: WorldModel::Road.name().into(),
            dt: d.dt,
            friction: d.friction,
            roughness: Roughness::default().name().into(),
            keep_on_road: true,
            keep_body_on_road: true,
            clear_margin: 0.0,
            clear_ahead: super::limits::CLEAR_AHEAD,
            features_ahead: 0.0,
            shape_signs: true,
            prior_signs: Vec::new(),
        }
    }
}

impl WorldSection {
    /// The world these settings describe, every value in its range.
    pub fn check(&self) -> Result<World, SettingError> {
        let model = WorldModel::parse(&self.model).ok_or_else(|| {
            SettingError::new(
                "model",
                format!(
                    "unknown world model `{}`: expected road or paper",
                    self.model
                ),
            )
        })?;
        within("dt", self.dt, DT)?;
        within("friction", self.friction, FRICTION)?;
        within("clear_margin", self.clear_margin, CLEAR_MARGIN)?;
        within("clear_ahead", self.clear_ahead, CLEAR_AHEAD)?;
        within("features_ahead", self.features_ahead, FEATURES_AHEAD)?;
        let roughness = Roughness::parse(&self.roughness).ok_or_else(|| {
            SettingError::new(
                "roughness",
                format!(
                    "unknown roughness `{}`: expected absolute or squared",
                    self.roughness
                ),
            )
        })?;
        let explicit_signs = self.checked_signs(model)?;
        Ok(World {
            model,
            dynamics: Dynamics {
                dt: self.dt,
                friction: self.friction,
            },
            road: Road::default(),
            roughness,
            keep_on_road: self.keep_on_road,
            keep_body_on_road: self.keep_body_on_road,
            clear_margin: self.clear_margin,
            clear_ahead: self.clear_ahead,
            features_ahead: self.features_ahead,
            shape_signs: self.shape_signs,
            explicit_signs,
        })
    }

    /// `prior_signs` as the prior's signs: one per feature of `model`, each −1, 0 or +1; None
    /// when empty.
    fn checked_signs(&self, model: WorldModel) -> Result<Option<[i8; FEATURE_DIM]>, SettingError> {
        if self.prior_signs.is_empty() {
            return Ok(None);
        }
        let n = model.feature_count();
        if self.prior_signs.len() != n {
            return Err(SettingError::new(
                "prior_signs",
                format!(
                    "{} signs for the {} world's {n} features: give one per feature, or none",
                    self.prior_signs.len(),
                    model.name()
                ),
            ));
        }
        if let Some(bad) = self.prior_signs.iter().find(|s| !(-1..=1).contains(*s)) {
            return Err(SettingError::new(
                "prior_signs",
                format!("{bad} is not a sign: expected -1 (<= 0), 0 (either) or 1 (>= 0)"),
            ));
        }
        let mut signs = [0; FEATURE_DIM];
        signs[..n].copy_from_slice(&self.prior_signs);
        Ok(Some(signs))
    }
}
