//! A persona's ceiling in a scenario: the best rating any drive of your car can get from it,
//! found by a direct search over the controls with the persona's own judgement, without noise.
//! A rating means something only beside what was possible: a persona whose hard rules no drive
//! of a scenario keeps cannot rate anything there above 1.
//!
//! The search: the robust planner's starts ([`crate::plan::robust_starts`]: zero controls, the
//! manoeuvre grid, fixed random ones), [`RANDOM_STARTS`] more drawn uniformly in the control
//! box and the drives planned for [`PLANNED_STARTS`] fixed prior rewards, each judged; the [`POLISHED`] best are polished by a compass search (each control moved
//! by a step in turn, the step halved when no move helps, from a quarter of the box down to
//! [`FINEST_STEP`] of it). Drives are compared as the persona compares them: fewer broken hard
//! rules first, then the higher score.

use super::persona::Persona;
use super::seen::Seen;
use crate::rng::{Purpose, Stream};
use crate::world::scenario::NamedScenario;
use crate::world::{Bounds, CONTROL_DIM, Control, HORIZON, Trajectory, World};

/// Uniform random starts beyond the planner's.
pub const RANDOM_STARTS: usize = 192;
/// Drives planned (`plan::plan_quick`) for fixed reward directions drawn from the prior, also
/// judged as starts: optima of smooth rewards, which random controls rarely come near.
pub const PLANNED_STARTS: usize = 16;
/// Starts polished by the compass search.
pub const POLISHED: usize = 6;
/// The compass search stops when its step is this fraction of the control box.
pub const FINEST_STEP: f64 = 1.0 / 512.0;

/// The best drive found for one persona in one scenario.
#[derive(Clone, Debug, PartialEq)]
pub struct Ceiling {
    /// Its controls.
    pub controls: [Control<f64>; HORIZON],
    /// The persona's score of it, in [0, 1].
    pub score: f64,
    /// The hard rules it breaks (none when `legal`).
    pub broken: usize,
    /// Some drive keeps every hard rule of the persona.
    pub legal: bool,
}

impl Ceiling {
    /// The rating the persona gives the best drive without noise: 1 when it breaks a hard rule,
    /// else 1 + 6·score rounded into 1 … 7 (the persona's rating rule with noise 0).
    pub fn rating(&self) -> u8 {
        self.unrounded_rating().round().clamp(1.0, 7.0) as u8
    }

    /// [`Ceiling::rating`] before rounding: 1 when it breaks a hard rule, else 1 + 6·score.
    pub fn unrounded_rating(&self) -> f64 {
        if self.legal {
            1.0 + 6.0 * self.score
        } else {
            1.0
        }
    }
}

/// (broken rules, score) of `controls`: smaller first entry, then larger second, is better.
fn judge(
    world: &World,
    scenario: &NamedScenario,
    other: &Trajectory,
    persona: &Persona,
    controls: &[Control<f64>; HORIZON],
) -> (usize, f64) {
    let human = scenario.scenario.human_trajectory(world, controls);
    let seen = Seen::watch(&world.road, &human.states, &other.states);
    (persona.broken(&seen).len(), persona.score(&seen))
}

/// A drive's controls and its judgement.
type Judged = ([Control<f64>; HORIZON], (usize, f64));

fn better(a: (usize, f64), b: (usize, f64)) -> bool {
    a.0 < b.0 || (a.0 == b.0 && a.1 > b.1)
}

/// The persona's best drive in `scenario` (deterministic: fixed seeds). A lower bound of the
/// true best: a test checks that no drive the planner finds for the default reward is rated
/// higher, nor scores more than 0.01 above it.
pub fn ceiling(
    world: &World,
    bounds: &Bounds,
    scenario: &NamedScenario,
    persona: &Persona,
) -> Ceiling {
    let other = scenario.scenario.other_trajectory(world);
    let judged = |u: &[Control<f64>; HORIZON]| judge(world, scenario, &other, persona, u);
    let mut starts = crate::plan::robust_starts(bounds, None);
    let mut rng = Stream::new(0, Purpose::Planner, 2);
    for _ in 0..RANDOM_STARTS {
        starts.push(std::array::from_fn(|_| {
            std::array::from_fn(|c| rng.uniform_in(bounds.control_lo[c], bounds.control_hi[c]))
        }));
    }
    let settings = crate::query::SynthesisConfig::default().planner;
    for _ in 0..PLANNED_STARTS {
        let w = crate::reward::undisputed_direction_of(world, &mut rng);
        starts.push(crate::plan::plan_quick(
            world,
            bounds,
            &scenario.scenario,
            &w,
            &settings,
        ));
    }
    let mut scored: Vec<Judged> = starts.into_iter().map(|u| (u, judged(&u))).collect();
    scored.sort_by(|x, y| x.1.0.cmp(&y.1.0).then(y.1.1.total_cmp(&x.1.1)));
    let mut best = scored[0];
    for (start, value) in scored.into_iter().take(POLISHED) {
        let polished = compass(bounds, start, value, &judged);
        if better(polished.1, best.1) {
            best = polished;
        }
    }
    Ceiling {
        controls: best.0,
        score: best.1.1,
        broken: best.1.0,
        legal: best.1.0 == 0,
    }
}

/// The persona's ceiling in each of `scenarios`, in their order (in parallel).
pub fn ceilings(
    world: &World,
    bounds: &Bounds,
    scenarios: &[NamedScenario],
    persona: &Persona,
) -> Vec<Ceiling> {
    use rayon::prelude::*;
    scenarios
        .par_iter()
        .map(|s| ceiling(world, bounds, s, persona))
        .collect()
}

/// [`ceilings`], each (persona, world, scenarios) searched once per process: an experiment's
/// runs share their persona's ceilings.
pub fn cached_ceilings(
    world: &World,
    bounds: &Bounds,
    scenarios: &[NamedScenario],
    persona: &Persona,
) -> Vec<Ceiling> {
    use std::collections::HashMap;
    use std::sync::{Mutex, OnceLock};
    static CACHE: OnceLock<Mutex<HashMap<String, Vec<Ceiling>>>> = OnceLock::new();
    // The persona's taste (its noise plays no part), the world and every scenario's numbers.
    let key = format!("{:?}|{world:?}|{bounds:?}|{scenarios:?}", persona.taste);
    let cache = CACHE.get_or_init(|| Mutex::new(HashMap::new()));
    if let Some(found) = cache.lock().ok().and_then(|c| c.get(&key).cloned()) {
        return found;
    }
    let found = ceilings(world, bounds, scenarios, persona);
    if let Ok(mut c) = cache.lock() {
        c.insert(key, found.clone());
    }
    found
}

/// Compass search from `u`: each control in turn moved by ± its step, the first move that helps
/// kept; the steps halved when none does.
fn compass(
    bounds: &Bounds,
    mut u: [Control<f64>; HORIZON],
    mut value: (usize, f64),
    judged: &impl Fn(&[Control<f64>; HORIZON]) -> (usize, f64),
) -> Judged {
    let width: [f64; CONTROL_DIM] =
        std::array::from_fn(|c| bounds.control_hi[c] - bounds.control_lo[c]);
    let mut fraction = 0.25;
    while fraction >= FINEST_STEP {
        let mut moved = false;
        for t in 0..HORIZON {
            for c in 0..CONTROL_DIM {
                for sign in [1.0, -1.0] {
                    let mut v = u;
                    v[t][c] = (u[t][c] + sign * fraction * width[c])
                        .clamp(bounds.control_lo[c], bounds.control_hi[c]);
                    if v[t][c] == u[t][c] {
                        continue;
                    }
                    let j = judged(&v);
                    if better(j, value) {
                        u = v;
                        value = j;
                        moved = true;
                        break;
                    }
                }
            }
        }
        if !moved {
            fraction /= 2.0;
        }
    }
    (u, value)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::teacher::persona::{DEFAULT_NOISE, Taste};
    use crate::world::scenario_file::builtin_scenarios;

    /// The ceiling is at least as good as any drive the planner's starts give, and it is legal
    /// where the planner finds a legal drive.
    #[test]
    fn the_ceiling_beats_every_start() {
        let world = World::road();
        let bounds = world.bounds();
        let scenario = &builtin_scenarios()[0];
        let other = scenario.scenario.other_trajectory(&world);
        for taste in [Taste::Cautious, Taste::Smooth] {
            let persona = Persona {
                taste,
                noise: DEFAULT_NOISE,
            };
            let c = ceiling(&world, &bounds, scenario, &persona);
            for u in crate::plan::robust_starts(&bounds, None) {
                let j = judge(&world, scenario, &other, &persona, &u);
                assert!(
                    !better(j, (c.broken, c.score)),
                    "{taste:?}: {j:?} beats {c:?}"
                );
            }
            assert_eq!(
                judge(&world, scenario, &other, &persona, &c.controls),
                (c.broken, c.score)
            );
            assert!(c.legal && (1..=7).contains(&c.rating()));
        }
    }

    /// No drive the planner finds for a sensible reward beats a persona's ceiling, in any
    /// built-in scenario: the search is not beaten by the planner's own optimum.
    #[test]
    fn no_planned_drive_beats_the_ceiling() {
        let world = World::road();
        let bounds = world.bounds();
        let scenarios = builtin_scenarios();
        let settings = crate::query::SynthesisConfig::default().planner;
        let w = crate::reward::normalized(&crate::world::settings::ROAD_W_TRUE).expect("unit");
        let drives: Vec<_> = scenarios
            .iter()
            .map(|s| crate::plan::plan_drive(&world, &bounds, &s.scenario, &w, &settings))
            .collect();
        for taste in [Taste::Cautious, Taste::LaneKeeper, Taste::Smooth] {
            let persona = Persona {
                taste,
                noise: DEFAULT_NOISE,
            };
            let found = ceilings(&world, &bounds, &scenarios, &persona);
            for ((s, c), u) in scenarios.iter().zip(&found).zip(&drives) {
                let other = s.scenario.other_trajectory(&world);
                let planned = judge(&world, s, &other, &persona, u);
                let planned_rating = Ceiling {
                    controls: *u,
                    score: planned.1,
                    broken: planned.0,
                    legal: planned.0 == 0,
                }
                .rating();
                assert!(
                    planned.0 >= c.broken
                        && planned_rating <= c.rating()
                        && (planned.0 > c.broken || planned.1 <= c.score + 0.01),
                    "{taste:?} in {}: the planner's {planned:?} beats the ceiling {c:?}",
                    s.name
                );
            }
        }
    }
}
