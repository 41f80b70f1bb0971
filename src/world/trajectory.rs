//! Plain (f64) trajectories, for drawing and for the Likert phase.

use super::{Control, HORIZON, State, World};

/// The states x₀ … x_T of one car.
#[derive(Clone, Debug, PartialEq)]
pub struct Trajectory {
    pub states: [State<f64>; HORIZON + 1],
}

impl Trajectory {
    /// Roll `controls` out from `start`.
    pub fn rollout(world: &World, start: &State<f64>, controls: &[Control<f64>; HORIZON]) -> Self {
        Trajectory {
            states: world.rollout(start, controls),
        }
    }

    /// Largest distance between the two trajectories' positions at equal times.
    pub fn max_distance(&self, other: &Trajectory) -> f64 {
        self.states
            .iter()
            .zip(&other.states)
            .map(|(a, b)| ((a[0] - b[0]).powi(2) + (a[1] - b[1]).powi(2)).sqrt())
            .fold(0.0, f64::max)
    }
}
