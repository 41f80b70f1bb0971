//! A persona's best reward: the weights, of the world's features and within the prior's signs,
//! whose drives the persona rates highest, found by a direct search over w. It separates what
//! the model cannot say of a taste from what the questions did not teach: a learned w* rated
//! below the persona's [`ceiling`](super::ceiling) by R can be blamed on learning only for the
//! part of R the best reward does not leave too.
//!
//! The objective is the persona's noiseless judgement of the drive the car drives for w
//! ([`crate::likert::optimal_trajectory`], as in the Likert phase) in every scenario: 1 where a
//! hard rule is broken, else 1 + 6·score, unrounded (the search needs a slope), averaged over the
//! scenarios. The search: [`STARTS`] directions drawn from the prior (seeded, the same in every
//! process) and the world's default reward, each judged; the [`POLISHED`] best are improved by a
//! (1+1) evolution strategy on the unit sphere (Rechenberg's one-fifth rule: the step grows by
//! [`GROW`] on a success and shrinks so that one success in five keeps it level), [`STEPS`]
//! proposals each, every proposal's signs folded into the prior's. A lower bound of the best:
//! the planner and the search are both local.

use super::ceiling::Ceiling;
use super::persona::Persona;
use super::seen::Seen;
use crate::optim;
use crate::reward::{W_DIM, Weights, fold_signs, norm, undisputed_direction_of};
use crate::rng::{Purpose, Stream};
use crate::world::scenario::NamedScenario;
use crate::world::{Bounds, World};
use rayon::prelude::*;

/// Prior directions judged as starts.
pub const STARTS: usize = 32;
/// Starts improved by the evolution strategy.
pub const POLISHED: usize = 4;
/// Proposals per polished start.
pub const STEPS: usize = 120;
/// The strategy's first step (a length on the unit sphere).
pub const FIRST_STEP: f64 = 0.3;
/// The step's growth on a success (and its shrink, GROW^(−1/4), on a failure).
pub const GROW: f64 = 1.5;

/// How long the search runs: [`STARTS`], [`POLISHED`] and [`STEPS`] by default.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Budget {
    pub starts: usize,
    pub polished: usize,
    pub steps: usize,
}

impl Default for Budget {
    fn default() -> Self {
        Budget {
            starts: STARTS,
            polished: POLISHED,
            steps: STEPS,
        }
    }
}

/// The best reward found for one persona.
#[derive(Clone, Debug, PartialEq)]
pub struct BestReward {
    /// Its weights (unit length, the prior's signs).
    pub w: Weights,
    /// The persona's noiseless rating of its drive in each scenario (rounded, as [`Ceiling`]'s).
    pub ratings: Vec<u8>,
    /// The objective: the mean unrounded rating.
    pub value: f64,
}

impl BestReward {
    /// Mean of the rounded ratings.
    pub fn mean_rating(&self) -> f64 {
        self.ratings.iter().map(|&r| f64::from(r)).sum::<f64>() / self.ratings.len().max(1) as f64
    }

    /// Mean over the scenarios of (ceiling rating − this reward's rating): the regret no
    /// reward of these features avoids (as far as the search found).
    pub fn regret(&self, ceilings: &[Ceiling]) -> f64 {
        let total: f64 = self
            .ratings
            .iter()
            .zip(ceilings)
            .map(|(&r, c)| f64::from(c.rating()) - f64::from(r))
            .sum();
        total / self.ratings.len().max(1) as f64
    }
}

/// The persona's noiseless judgement of w's drive in each scenario: (unrounded, rounded).
fn judge(
    world: &World,
    bounds: &Bounds,
    scenarios: &[NamedScenario],
    persona: &Persona,
    settings: &optim::Settings,
    w: &Weights,
) -> Vec<(f64, u8)> {
    scenarios
        .par_iter()
        .map(|s| {
            let (_, human) = crate::likert::optimal_trajectory(world, bounds, s, w, settings);
            let other = s.scenario.other_trajectory(world);
            let seen = Seen::watch(&world.road, &human.states, &other.states);
            let raw = persona.noiseless_rating(&seen);
            (raw, raw.round().clamp(1.0, 7.0) as u8)
        })
        .collect()
}

/// The persona's noiseless judgement of `w`'s drives in `scenarios` (a [`BestReward`] of `w`,
/// not searched).
pub fn judge_w(
    world: &World,
    bounds: &Bounds,
    scenarios: &[NamedScenario],
    persona: &Persona,
    settings: &optim::Settings,
    w: Weights,
) -> BestReward {
    let found = judge(world, bounds, scenarios, persona, settings, &w);
    let value = found.iter().map(|j| j.0).sum::<f64>() / found.len().max(1) as f64;
    BestReward {
        w,
        ratings: found.into_iter().map(|j| j.1).collect(),
        value,
    }
}

/// `w` scaled to unit length (None if it is zero).
fn unit(w: &Weights) -> Option<Weights> {
    let n = norm(w);
    (n > 0.0 && n.is_finite()).then(|| std::array::from_fn(|i| w[i] / n))
}

/// The persona's best reward over `scenarios` (deterministic: fixed seeds), with the default
/// [`Budget`].
pub fn best_reward(
    world: &World,
    bounds: &Bounds,
    scenarios: &[NamedScenario],
    persona: &Persona,
    settings: &optim::Settings,
) -> BestReward {
    best_reward_with(
        world,
        bounds,
        scenarios,
        persona,
        settings,
        Budget::default(),
    )
}

/// [`best_reward`] with another budget (a longer search checks that the default one has found
/// what there is to find).
pub fn best_reward_with(
    world: &World,
    bounds: &Bounds,
    scenarios: &[NamedScenario],
    persona: &Persona,
    settings: &optim::Settings,
    budget: Budget,
) -> BestReward {
    let signs = world.model.weight_signs();
    let dim = world.feature_count();
    let mut rng = Stream::new(0, Purpose::Planner, 3);
    // At least one start, so that there is always a best.
    let mut starts: Vec<Weights> = (0..budget.starts.max(1))
        .map(|_| undisputed_direction_of(world, &mut rng))
        .collect();
    if let Some(w) = unit(&crate::world::settings::default_w_true(world.model)) {
        starts.push(w);
    }
    let mut ranked: Vec<BestReward> = starts
        .into_iter()
        .map(|w| judge_w(world, bounds, scenarios, persona, settings, w))
        .collect();
    ranked.sort_by(|a, b| b.value.total_cmp(&a.value));
    let mut best = ranked[0].clone();
    for (k, start) in ranked.into_iter().take(budget.polished).enumerate() {
        let mut rng = Stream::new(0, Purpose::Planner, 4 + k as u64);
        let mut here = start;
        let mut step = FIRST_STEP;
        for _ in 0..budget.steps {
            let moved: Weights = std::array::from_fn(|i| {
                if i < dim.min(W_DIM) {
                    here.w[i] + step * rng.normal()
                } else {
                    0.0
                }
            });
            let Some(w) = unit(&fold_signs(&moved, &signs)) else {
                continue;
            };
            let proposal = judge_w(world, bounds, scenarios, persona, settings, w);
            if proposal.value > here.value {
                here = proposal;
                step *= GROW;
            } else {
                step *= GROW.powf(-0.25);
            }
            step = step.clamp(1e-3, 1.0);
        }
        if here.value > best.value {
            best = here;
        }
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::teacher::persona::{DEFAULT_NOISE, Taste};
    use crate::world::scenario_file::builtin_scenarios;

    /// The search returns a unit reward with the prior's signs, rated as judged, and no worse
    /// than the world's default reward (one of its starts).
    #[test]
    fn the_best_reward_beats_its_starts_and_keeps_the_signs() {
        let world = World::road();
        let bounds = world.bounds();
        let scenarios: Vec<_> = builtin_scenarios().into_iter().take(2).collect();
        let settings = crate::query::SynthesisConfig::default().planner;
        let persona = Persona {
            taste: Taste::RightLane,
            noise: DEFAULT_NOISE,
        };
        // A short search: the test checks what any budget guarantees, and the right lane.
        let budget = Budget {
            starts: 8,
            polished: 2,
            steps: 30,
        };
        let best = best_reward_with(&world, &bounds, &scenarios, &persona, &settings, budget);
        assert!((norm(&best.w) - 1.0).abs() < 1e-9);
        assert!(crate::reward::allowed_by(
            &world.model.weight_signs(),
            &best.w
        ));
        let default = unit(&crate::world::settings::default_w_true(world.model)).expect("unit");
        let baseline = judge_w(&world, &bounds, &scenarios, &persona, &settings, default);
        assert!(best.value >= baseline.value, "{best:?} below {baseline:?}");
        let again = judge_w(&world, &bounds, &scenarios, &persona, &settings, best.w);
        assert_eq!(again, best);
        // The right-hand lane is this persona's first wish: the best reward wants it more than
        // the left.
        assert!(best.w[7] > best.w[6], "{:?}", best.w);
    }
}
