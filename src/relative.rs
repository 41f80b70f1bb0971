//! Relative reward (Wilde & Alonso-Mora, CoRL 2022): how well the learned reward *drives*, judged
//! by the true one. For each test scenario, the trajectory planned for the estimate ŵ is scored
//! under w_true between the trajectory planned for w_true (1) and the one planned for −w_true (0):
//!
//! r = (R_true(ξ_ŵ) − R_true(ξ_worst)) / (R_true(ξ_true) − R_true(ξ_worst)).
//!
//! Every trajectory comes from the robust planner. m (eq. 18) measures the angle to w_true; r
//! measures the consequence, which is what a person riding in the car feels.

use crate::optim;
use crate::plan::{plan_robust, reward_of};
use crate::reward::Weights;
use crate::world::scenario::NamedScenario;
use crate::world::{Bounds, Control, HORIZON, World};
use serde::Serialize;

/// Relative reward of one estimate over the scenarios.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RelativeReward {
    /// r per scenario, in the scenarios' order.
    pub per_scenario: Vec<f64>,
    pub mean: f64,
    pub min: f64,
}

/// The true reward's best and worst trajectories per scenario, planned once per run.
#[derive(Clone, Debug)]
pub struct RelativeReference {
    world: World,
    bounds: Bounds,
    scenarios: Vec<NamedScenario>,
    w_true: Weights,
    settings: optim::Settings,
    /// (R_true(ξ_true), R_true(ξ_worst)) per scenario.
    ends: Vec<(f64, f64)>,
}

impl RelativeReference {
    pub fn new(
        world: &World,
        bounds: &Bounds,
        scenarios: &[NamedScenario],
        w_true: &Weights,
        settings: &optim::Settings,
    ) -> Self {
        let minus = w_true.map(|x| -x);
        let ends = scenarios
            .iter()
            .map(|sc| {
                let s = &sc.scenario;
                let best = plan_robust(world, bounds, s, w_true, None, settings);
                let worst = plan_robust(world, bounds, s, &minus, None, settings);
                (
                    reward_of(world, s, w_true, &best),
                    reward_of(world, s, w_true, &worst),
                )
            })
            .collect();
        RelativeReference {
            world: world.clone(),
            bounds: bounds.clone(),
            scenarios: scenarios.to_vec(),
            w_true: *w_true,
            settings: *settings,
            ends,
        }
    }

    /// r of the trajectories planned for `estimate` (a scenario where every trajectory is as
    /// good as any other counts as 1).
    pub fn score(&self, estimate: &Weights) -> RelativeReward {
        let per_scenario: Vec<f64> = (0..self.scenarios.len())
            .map(|i| {
                let s = &self.scenarios[i].scenario;
                let u = plan_robust(&self.world, &self.bounds, s, estimate, None, &self.settings);
                self.relative_at(i, &u)
            })
            .collect();
        let n = per_scenario.len().max(1) as f64;
        RelativeReward {
            mean: per_scenario.iter().sum::<f64>() / n,
            min: per_scenario.iter().copied().fold(f64::INFINITY, f64::min),
            per_scenario,
        }
    }
}

impl RelativeReference {
    /// r of the human controls `u` in scenario number `i`.
    fn relative_at(&self, i: usize, u: &[Control<f64>; HORIZON]) -> f64 {
        let (best, worst) = self.ends[i];
        let r = reward_of(&self.world, &self.scenarios[i].scenario, &self.w_true, u);
        let range = best - worst;
        if range.abs() < 1e-12 {
            1.0
        } else {
            (r - worst) / range
        }
    }

    /// The scenarios it measures in.
    pub fn scenarios(&self) -> &[NamedScenario] {
        &self.scenarios
    }

    /// r of the human controls `u` in the scenario named `name` (None if it is not one of the
    /// reference's scenarios): how the ideal teacher rates a Likert item.
    pub fn relative_of(&self, name: &str, u: &[Control<f64>; HORIZON]) -> Option<f64> {
        let i = self.scenarios.iter().position(|s| s.name == name)?;
        Some(self.relative_at(i, u))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::scenario_file::builtin_scenarios;

    #[test]
    fn the_truth_scores_one_and_its_opposite_zero() {
        let world = World::road();
        let w = crate::config::default_w_true(world.model);
        let n = crate::reward::norm(&w);
        let w = w.map(|x| x / n);
        let scenarios = builtin_scenarios();
        let settings = crate::query::SynthesisConfig::default().planner;
        let reference = RelativeReference::new(&world, &world.bounds(), &scenarios, &w, &settings);
        let truth = reference.score(&w);
        assert!(
            truth.per_scenario.iter().all(|r| (r - 1.0).abs() < 1e-9),
            "{truth:?}"
        );
        // A positive multiple plans the same trajectories.
        let half = reference.score(&w.map(|x| 0.5 * x));
        assert!(half.min > 0.99, "{half:?}");
        let opposite = reference.score(&w.map(|x| -x));
        assert!(
            opposite.per_scenario.iter().all(|r| r.abs() < 1e-9),
            "{opposite:?}"
        );
        assert_eq!(truth.per_scenario.len(), 10);
    }
}
