//! A scenario τ = (human start, other car's start, other car's controls) (Sec. II).

use super::{Control, HORIZON, State, Trajectory, World};
use serde::{Deserialize, Serialize};

/// The environment a query is set in: everything but the human car's controls.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Scenario {
    /// Human car start `[x, y, θ, v]`.
    pub human_start: State<f64>,
    /// Other car start `[x, y, θ, v]`.
    pub other_start: State<f64>,
    /// Other car controls, one `[steer, accel]` per step.
    pub other_controls: [Control<f64>; HORIZON],
}

impl Scenario {
    /// The other car's trajectory.
    pub fn other_trajectory(&self, world: &World) -> Trajectory {
        Trajectory::rollout(world, &self.other_start, &self.other_controls)
    }

    /// The human car's trajectory under `controls`.
    pub fn human_trajectory(
        &self,
        world: &World,
        controls: &[Control<f64>; HORIZON],
    ) -> Trajectory {
        Trajectory::rollout(world, &self.human_start, controls)
    }
}

/// A scenario with a name and a one-line description (the files in `scenarios/`; a journal
/// records the ones its Likert phase used).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct NamedScenario {
    pub name: String,
    pub description: String,
    pub scenario: Scenario,
}
