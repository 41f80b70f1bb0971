//! Relative reward (Wilde & Alonso-Mora, CoRL 2022): how well the learned reward *drives*, judged
//! by the true one. For each test scenario, the trajectory planned for the estimate ŵ is scored
//! under w_true between the trajectory planned for w_true (1) and the one planned for −w_true (0):
//!
//! r = (R_true(ξ_ŵ) − R_true(ξ_worst)) / (R_true(ξ_true) − R_true(ξ_worst)).
//!
//! Every trajectory comes from the robust planner. m (eq. 18) measures the angle to w_true; r
//! measures the consequence, which is what a person riding in the car feels.
//!
//! ```no_run
//! use drivepref::relative::RelativeReference;
//! use drivepref::world::World;
//! use drivepref::world::scenario_file::builtin_scenarios;
//! let world = World::road();
//! let w = drivepref::reward::normalized(&drivepref::world::settings::ROAD_W_TRUE).unwrap();
//! let settings = drivepref::query::SynthesisConfig::default().planner;
//! let reference = RelativeReference::new(&world, &world.bounds(), &builtin_scenarios(), &w, &settings);
//! // The truth scores 1 against itself.
//! assert!(reference.score(&w).mean.is_some_and(|r| r > 0.999));
//! ```

use crate::optim;
use crate::plan::{plan_quick, plan_robust, reward_of};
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
/// rounding (`tolerance`) is that end.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct RelativeReward {
    /// r per scenario, in the scenarios' order (None: undefined there).
    pub per_scenario: Vec<Option<f64>>,
    /// Mean and minimum over the scenarios where r is defined (None: it is defined in none).
    pub mean: Option<f64>,
    pub min: Option<f64>,
    /// Scenarios where r is undefined.
    pub undefined: usize,
    /// Mean and minimum over the scenarios of the relative reward against the prior,
    /// r_prior = (R_true(ξ_ŵ) − R̄) / (R_true(ξ_true) − R̄), R̄ the mean of R_true over the
    /// trajectories planned for [`PRIOR_DRAWS`] fixed draws from the prior: 0 is no better than
    /// knowing nothing, 1 as good as the truth, below 0 worse than a guess. Undefined in a
    /// scenario where ξ_ŵ scores above ξ_true beyond rounding, or ξ_true no better than R̄.
    pub prior_mean: Option<f64>,
    pub prior_min: Option<f64>,
}

/// Draws from the prior whose planned trajectories set r_prior's zero (fixed: the same in every
/// run, whatever its seed).
pub const PRIOR_DRAWS: usize = 32;

/// R̄ per scenario: the mean of R_true over the plans for [`PRIOR_DRAWS`] fixed unit directions
/// drawn uniformly (the prior is uniform on the ball; a plan depends on w's direction only), in
/// the road world with the signs no driver disputes
/// ([`crate::reward::undisputed_direction_of`]): a fixed zero, which `world.shape_signs` does
/// not move, so r_prior compares across journal formats 5–7.
/// Planned by `plan::plan_quick` (five starts), in parallel: the robust planner for all 320
/// would add a second to every run; a reward drawn at random is not worth its many starts.
fn prior_means(
    world: &World,
    bounds: &Bounds,
    scenarios: &[NamedScenario],
    w_true: &Weights,
    settings: &optim::Settings,
) -> Vec<f64> {
    use rayon::prelude::*;
    let mut rng = crate::rng::Stream::new(0, crate::rng::Purpose::Planner, 7);
    let draws: Vec<Weights> = (0..PRIOR_DRAWS)
        .map(|_| crate::reward::undisputed_direction_of(world, &mut rng))
        .collect();
    scenarios
        .par_iter()
        .map(|sc| {
            let s = &sc.scenario;
            // Planned in parallel, summed in order: a parallel float sum's rounding would
            // depend on how the work was split.
            let rewards: Vec<f64> = draws
                .par_iter()
                .map(|w| reward_of(world, s, w_true, &plan_quick(world, bounds, s, w, settings)))
                .collect();
            rewards.iter().sum::<f64>() / draws.len() as f64
        })
        .collect()
}

/// Mean and minimum of `values` (None for both when there are none).
fn mean_and_min(values: &[f64]) -> (Option<f64>, Option<f64>) {
    if values.is_empty() {
        return (None, None);
    }
    (
        Some(values.iter().sum::<f64>() / values.len() as f64),
        Some(values.iter().copied().fold(f64::INFINITY, f64::min)),
    )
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
    /// R̄ per scenario: the mean of R_true over the trajectories planned for the prior draws.
    prior_means: Vec<f64>,
}

impl RelativeReference {
    pub fn new(
        world: &World,
        bounds: &Bounds,
        scenarios: &[NamedScenario],
        w_true: &Weights,
        settings: &optim::Settings,
    ) -> Self {
        use rayon::prelude::*;
        let minus = w_true.map(|x| -x);
        // In parallel over the scenarios: each plan is deterministic, so the ends do not depend
        // on the threads.
        let ends = scenarios
            .par_iter()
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
        let prior_means = prior_means(world, bounds, scenarios, w_true, settings);
        RelativeReference {
            prior_means,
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
        use rayon::prelude::*;
        // One robust plan per scenario, in parallel (deterministic: the same on any threads).
        let plans: Vec<[Control<f64>; HORIZON]> = self
            .scenarios
            .par_iter()
            .map(|sc| {
                plan_robust(
                    &self.world,
                    &self.bounds,
                    &sc.scenario,
                    estimate,
                    None,
                    &self.settings,
                )
            })
            .collect();
        let per_scenario: Vec<Option<f64>> = plans
            .iter()
            .enumerate()
            .map(|(i, u)| self.defined_at(i, u))
            .collect();
        let prior: Vec<f64> = plans
            .iter()
            .enumerate()
            .filter_map(|(i, u)| self.against_prior(i, u))
            .collect();
        let (prior_mean, prior_min) = mean_and_min(&prior);
        let defined: Vec<f64> = per_scenario.iter().flatten().copied().collect();
        let (mean, min) = mean_and_min(&defined);
        RelativeReward {
            prior_mean,
            prior_min,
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
    /// r_prior of the human controls `u` in scenario number `i` ([`RelativeReward`]).
    fn against_prior(&self, i: usize, u: &[Control<f64>; HORIZON]) -> Option<f64> {
        let (best, _) = self.ends[i];
        let zero = self.prior_means[i];
        let r = reward_of(&self.world, &self.scenarios[i].scenario, &self.w_true, u);
        let tol = tolerance(best, zero);
        if best - zero <= tol || r > best + tol {
            return None;
        }
        Some(((r - zero) / (best - zero)).min(1.0))
    }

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
        // Against the prior: the truth 1, its opposite worse than a guess, and a reward from
        // the prior about as good as the prior's average (the metric is not saturated).
        assert!(
            truth.prior_mean.is_some_and(|r| (r - 1.0).abs() < 1e-9),
            "{truth:?}"
        );
        assert!(opposite.prior_mean.is_some_and(|r| r < 0.0), "{opposite:?}");
        let mut rng = crate::rng::Stream::new(5, crate::rng::Purpose::Run, 0);
        let guesses: Vec<f64> = (0..8)
            .filter_map(|_| {
                let g = crate::reward::undisputed_direction_of(&world, &mut rng);
                reference.score(&g).prior_mean
            })
            .collect();
        let mean = guesses.iter().sum::<f64>() / guesses.len() as f64;
        assert!(mean.abs() < 0.5, "{guesses:?}");
    }
}
