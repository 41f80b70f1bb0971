//! What the car drives for a reward, outside the learning loop (`drivepref drive`): the learned
//! (or a given) w planned in named scenarios by [`crate::likert::optimal_trajectory`] (the
//! Likert phase's planner, [`crate::plan::plan_drive`]), with Φ and w·Φ of each drive, and the
//! `drivepref-drive/1` document that carries them elsewhere (docs/reference.md, "`drive --json`").
//!
//! ```
//! use drivepref::drive::drive;
//! use drivepref::world::World;
//! use drivepref::world::scenario_file::builtin_scenarios;
//! let world = World::paper();
//! let w = drivepref::world::settings::PAPER_W_TRUE;
//! let settings = drivepref::query::SynthesisConfig::default().planner;
//! let d = drive(&world, &world.bounds(), &builtin_scenarios()[0], &w, &settings);
//! // R = w·Φ.
//! let r: f64 = w.iter().zip(&d.features).map(|(a, b)| a * b).sum();
//! assert!((r - d.reward).abs() < 1e-9);
//! ```

use crate::likert::optimal_trajectory;
use crate::optim;
use crate::reward::Weights;
use crate::teacher::protocol::Drive;
use crate::world::features::reward;
use crate::world::scenario::NamedScenario;
use crate::world::{Bounds, Control, Features, HORIZON, Trajectory, World};
use serde::Serialize;
use serde::ser::Serializer;

/// Schema name and version of the JSON document.
pub const DRIVE_SCHEMA: &str = "drivepref-drive/1";

/// One scenario driven for one w.
#[derive(Clone, Debug, PartialEq)]
pub struct Driven {
    pub scenario: NamedScenario,
    /// The human car's controls, and both cars' states x₀ … x_T.
    pub controls: [Control<f64>; HORIZON],
    pub human: Trajectory,
    pub other: Trajectory,
    /// Φ of the drive (the world's features, zero-padded) and R = w·Φ.
    pub features: Features<f64>,
    pub reward: f64,
}

/// Plan `w` in `scenario` as the Likert phase does, and measure the drive.
pub fn drive(
    world: &World,
    bounds: &Bounds,
    scenario: &NamedScenario,
    w: &Weights,
    settings: &optim::Settings,
) -> Driven {
    let (controls, human) = optimal_trajectory(world, bounds, scenario, w, settings);
    let other = scenario.scenario.other_trajectory(world);
    let features = world.features(&human.states, &other.states);
    Driven {
        scenario: scenario.clone(),
        controls,
        human,
        other,
        reward: reward(w, &features),
        features,
    }
}

/// `key → value` pairs written as a JSON object in their order.
#[derive(Clone, Debug, PartialEq)]
pub struct Named(pub Vec<(&'static str, f64)>);

impl Named {
    /// The first `feature_count` entries of `v`, under the world's feature keys.
    pub fn of(world: &World, v: &[f64]) -> Self {
        Named(
            world
                .feature_keys()
                .iter()
                .zip(v)
                .map(|(k, x)| (*k, *x))
                .collect(),
        )
    }
}

impl Serialize for Named {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.collect_map(self.0.iter().map(|(k, v)| (k, v)))
    }
}

/// The world a document's drives obey: enough to recompute every state (docs/reference.md, "What both worlds share").
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct WorldInfo {
    pub model: &'static str,
    pub dt: f64,
    pub friction: f64,
    pub horizon: usize,
    /// ε of the speed clamp (the road world only; the paper's cars may reverse).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub stop_smoothing: Option<f64>,
    /// The features' keys, in the weights' order, and their names.
    pub features: Vec<&'static str>,
    pub feature_names: Vec<&'static str>,
}

impl WorldInfo {
    pub fn of(world: &World) -> Self {
        WorldInfo {
            model: world.model.name(),
            dt: world.dynamics.dt,
            friction: world.dynamics.friction,
            horizon: HORIZON,
            stop_smoothing: world.stop_smoothing(),
            features: world.feature_keys().to_vec(),
            feature_names: world.feature_names().to_vec(),
        }
    }
}

/// One scenario of the document.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DriveEntry {
    pub name: String,
    pub description: String,
    /// `human`, `other`: states x₀ … x_T; `controls`: the human car's, one per step.
    #[serde(flatten)]
    pub drive: Drive,
    /// The other car's controls (the scenario's), one per step.
    pub other_controls: Vec<Control<f64>>,
    pub features: Named,
    pub reward: f64,
}

impl DriveEntry {
    pub fn of(world: &World, d: &Driven) -> Self {
        DriveEntry {
            name: d.scenario.name.clone(),
            description: d.scenario.description.clone(),
            drive: Drive::new(&d.human.states, &d.other.states, &d.controls),
            other_controls: d.scenario.scenario.other_controls.to_vec(),
            features: Named::of(world, &d.features),
            reward: d.reward,
        }
    }
}

/// The `drivepref-drive/1` document: the world, where the weights came from, the weights, and
/// every scenario driven.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct DriveDocument {
    pub schema: &'static str,
    pub world: WorldInfo,
    /// Where w came from: `{"session": PATH, "answers": N}` or `{"file": PATH}`.
    pub source: serde_json::Value,
    pub weights: Named,
    pub scenarios: Vec<DriveEntry>,
}

impl DriveDocument {
    pub fn new(world: &World, source: serde_json::Value, w: &Weights, drives: &[Driven]) -> Self {
        DriveDocument {
            schema: DRIVE_SCHEMA,
            world: WorldInfo::of(world),
            source,
            weights: Named::of(world, w),
            scenarios: drives.iter().map(|d| DriveEntry::of(world, d)).collect(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::scenario_file::builtin_scenarios;

    #[test]
    fn a_drive_is_the_likert_trajectory_and_its_reward() {
        let world = World::road();
        let bounds = world.bounds();
        let settings = crate::query::SynthesisConfig::default().planner;
        let sc = &builtin_scenarios()[0];
        let w = [-0.4, 0.2, 0.3, 0.1, -0.8, -0.1, 0.0, 0.0, 0.0, 0.0];
        let d = drive(&world, &bounds, sc, &w, &settings);
        let (u, t) = optimal_trajectory(&world, &bounds, sc, &w, &settings);
        assert_eq!((d.controls, &d.human), (u, &t));
        let r = crate::plan::reward_of(&world, &sc.scenario, &w, &u);
        assert!((d.reward - r).abs() < 1e-12);
        let doc = DriveDocument::new(&world, serde_json::json!({}), &w, &[d]);
        let text = serde_json::to_string(&doc).expect("serialises");
        // Weights in the world's order, not sorted.
        let at = |k: &str| text.find(&format!("\"{k}\":")).expect("key");
        assert!(at("road_boundary") < at("lanes") && at("lanes") < at("speed_deviation"));
        let v: serde_json::Value = serde_json::from_str(&text).expect("parses");
        assert_eq!(v["schema"], DRIVE_SCHEMA);
        assert_eq!(v["scenarios"][0]["human"].as_array().map(Vec::len), Some(6));
        assert_eq!(
            v["scenarios"][0]["controls"].as_array().map(Vec::len),
            Some(5)
        );
        assert!(v["scenarios"][0]["human"][0]["heading"].is_f64());
    }
}
