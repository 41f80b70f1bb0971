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
///
/// r is in [0, 1] where it is defined. It is undefined in a scenario where the reference does
/// not bracket the estimate's trajectory: the planners are local, so the trajectory planned for
/// w_true need not be the best one under w_true (nor the one for −w_true the worst), and an
/// estimate's plan can score above ξ_true or below ξ_worst (`--w-true 1,0,0,0,0,0` printed
/// r = 6722: its ξ_true scored 2e-6, barely above ξ_worst, the estimate's 0.16). A ratio against
/// such a reference measures the planner, not the estimate, so it is not reported; nor is it
/// where ξ_true and ξ_worst score the same (no scale). A reward past an end by no more than
/// rounding ([`tolerance`]) is that end.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RelativeReward {
    /// r per scenario, in the scenarios' order (None: undefined there).
    pub per_scenario: Vec<Option<f64>>,
    /// Mean and minimum over the scenarios where r is defined (None: it is defined in none).
    pub mean: Option<f64>,
    pub min: Option<f64>,
    /// Scenarios where r is undefined.
    pub undefined: usize,
}

/// How far apart two rewards may be and still be the same, up to rounding.
fn tolerance(best: f64, worst: f64) -> f64 {
    1e-9 * (1.0 + best.abs().max(worst.abs()))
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

    /// r of the trajectories planned for `estimate`, where it is defined ([`RelativeReward`]).
    pub fn score(&self, estimate: &Weights) -> RelativeReward {
        let per_scenario: Vec<Option<f64>> = (0..self.scenarios.len())
            .map(|i| {
                let s = &self.scenarios[i].scenario;
                let u = plan_robust(&self.world, &self.bounds, s, estimate, None, &self.settings);
                self.defined_at(i, &u)
            })
            .collect();
        let defined: Vec<f64> = per_scenario.iter().flatten().copied().collect();
        let (mean, min) = if defined.is_empty() {
            (None, None)
        } else {
            (
                Some(defined.iter().sum::<f64>() / defined.len() as f64),
                Some(defined.iter().copied().fold(f64::INFINITY, f64::min)),
            )
        };
        RelativeReward {
            mean,
            min,
            undefined: per_scenario.len() - defined.len(),
            per_scenario,
        }
    }

    /// r of the human controls `u` in scenario number `i`, in [0, 1]; None where the reference
    /// does not bracket it or has no scale ([`RelativeReward`]).
    fn defined_at(&self, i: usize, u: &[Control<f64>; HORIZON]) -> Option<f64> {
        let (best, worst) = self.ends[i];
        let r = reward_of(&self.world, &self.scenarios[i].scenario, &self.w_true, u);
        let tol = tolerance(best, worst);
        if best - worst <= tol || r > best + tol || r < worst - tol {
            return None;
        }
        // Within rounding of an end: that end (r is then 1 or 0 up to 1e-9 of the range).
        Some(((r - worst) / (best - worst)).clamp(0.0, 1.0))
    }
}

impl RelativeReference {
    /// r of the human controls `u` in scenario number `i`, unchecked (a scenario where every
    /// trajectory is as good as any other counts as 1): the ideal teacher's Likert rating,
    /// 1 + 6r with r clamped to [0, 1].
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
            truth
                .per_scenario
                .iter()
                .all(|r| r.is_some_and(|r| (r - 1.0).abs() < 1e-9)),
            "{truth:?}"
        );
        // A positive multiple plans the same trajectories.
        let half = reference.score(&w.map(|x| 0.5 * x));
        assert!(half.min.is_some_and(|m| m > 0.99), "{half:?}");
        let opposite = reference.score(&w.map(|x| -x));
        assert!(
            opposite
                .per_scenario
                .iter()
                .all(|r| r.is_some_and(|r| r.abs() < 1e-9)),
            "{opposite:?}"
        );
        assert_eq!(truth.per_scenario.len(), 10);
    }
}
