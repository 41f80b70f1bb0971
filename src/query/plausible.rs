//! Queries between plausible drives: both options are trajectories that some reward the
//! posterior still believes in would drive, and the pair is the one whose answer is worth the
//! most (the acquisition: information gain by default).
//!
//! Peers: Wilde, Kulić & Smith (IROS 2020, "Active preference learning using maximum regret")
//! ask between the optimal drives of two reward samples; APReL (Bıyık et al. 2022) keeps a set
//! of trajectories and picks queries from it. Here a **library** of drives is planned once per
//! run: [`SCENARIOS`] scenario starts drawn plausible (the other car on the road, the cars
//! apart), and in each the drive `plan::plan_quick` gives for each of [`PRIOR_REWARDS`] rewards
//! drawn from the prior; a drive within
//! `limits::SAME_DRIVE` of one kept is not kept. Two drives that both touch the other car or
//! leave the road (as a person sees it: footprints over the continuous motion), or that the
//! picture warns about (the body over a painted edge, on course to touch within a second:
//! `synthesis.plausible_warned_bad`, journal format 10 on), are never set against each other:
//! one option of every question is a drive a person could accept. For each query, every
//! posterior sample votes for its best drive in every scenario; the [`SHORTLIST`] most voted of a
//! scenario, and in the [`REFINED_SCENARIOS`] where the votes split most the drives of
//! [`REFINED_PER_SCENARIO`] posterior samples (planned from the drive each voted for), are the
//! candidates, and the best pair of a scenario by the acquisition is asked (A and B in random
//! order). The generator holds no state between queries beyond the library, which is a function
//! of the run's seed: a query depends only on the seed and the answers, as every other method's.

use super::{Context, Query, QueryGenerator, SynthesisConfig};
use crate::plan::plan_quick;
use crate::reward::{Weights, norm};
use crate::rng::{Purpose, Stream};
use crate::world::geometry::bad_drive;
use crate::world::limits::{SAME_DRIVE, answerable_states, human_states_plausible};
use crate::world::query_vars::clip_to_unit_ball;
use crate::world::{Control, HORIZON, QueryVars, Scenario, Trajectory, World};
use rayon::prelude::*;

/// Scenario starts in the library.
pub const SCENARIOS: usize = 48;
/// Rewards drawn from the prior, planned in every scenario of the library.
pub const PRIOR_REWARDS: usize = 16;
/// Most-voted drives of a scenario kept as candidates for a query.
pub const SHORTLIST: usize = 6;
/// Scenarios, those where the samples' votes split most evenly, in which posterior samples'
/// own drives are planned for each query.
pub const REFINED_SCENARIOS: usize = 4;
/// Posterior samples (drawn at random) whose drive is planned in each of those scenarios.
pub const REFINED_PER_SCENARIO: usize = 3;

/// Every `step`-th sample: the coarse posterior the candidates are screened with.
fn every(samples: &crate::reward::Samples, step: usize) -> crate::reward::Samples {
    crate::reward::Samples {
        w: samples.w.iter().step_by(step).copied().collect(),
        params: samples.params.iter().step_by(step).copied().collect(),
        acceptance: samples.acceptance,
    }
}

/// Samples of the posterior that screen the candidate pairs: every [`COARSE_STEP`]-th; the
/// [`RESCORED`] best pairs are then scored with all of them.
pub const COARSE_STEP: usize = 8;
pub const RESCORED: usize = 8;

/// How evenly the votes split: 1 − Σ p² (0 when every sample agrees).
fn split(votes: &[usize]) -> f64 {
    let n: usize = votes.iter().sum();
    if n == 0 {
        return 0.0;
    }
    1.0 - votes
        .iter()
        .map(|&v| (v as f64 / n as f64).powi(2))
        .sum::<f64>()
}

/// The drive of `w` in `entry`'s scenario by L-BFGS from `from` (one start, the planner's
/// settings).
fn refine(
    ctx: &Context<'_>,
    cfg: &SynthesisConfig,
    entry: &Entry,
    from: &Drive,
    w: &Weights,
) -> Option<Drive> {
    let scenario = &entry.scenario;
    let controls = crate::plan::plan(
        ctx.world,
        ctx.bounds,
        scenario,
        w,
        &from.controls,
        &cfg.planner,
    );
    let other = scenario.other_trajectory(ctx.world);
    Drive::of(ctx.world, cfg, scenario, &other, controls)
}

/// One drive of the library.
#[derive(Clone, Debug)]
struct Drive {
    controls: [Control<f64>; HORIZON],
    human: Trajectory,
    /// Φ of the drive (unclipped).
    phi: Weights,
    /// It touches the other car or leaves the road, or (with `synthesis.plausible_warned_bad`)
    /// the picture warns about it (`world::geometry::bad_drive`): never set against another such
    /// drive.
    bad: bool,
}

/// A scenario start and the plausible drives planned in it.
#[derive(Clone, Debug)]
struct Entry {
    scenario: Scenario,
    drives: Vec<Drive>,
}

/// The `plausible` method.
pub struct PlausibleDrives {
    cfg: SynthesisConfig,
    seed: u64,
    library: Option<Vec<Entry>>,
}

impl PlausibleDrives {
    pub fn new(cfg: SynthesisConfig, seed: u64) -> Self {
        PlausibleDrives {
            cfg,
            seed,
            library: None,
        }
    }

    /// The library, planned at the first query (deterministic: the run's seed alone).
    fn library(&mut self, ctx: &Context<'_>) -> &[Entry] {
        let cfg = self.cfg;
        let seed = self.seed;
        self.library
            .get_or_insert_with(|| build_library(ctx, &cfg, seed))
    }
}

/// The drive `w` gives in `scenario`.
fn drive_for(
    ctx: &Context<'_>,
    cfg: &SynthesisConfig,
    scenario: &Scenario,
    other: &Trajectory,
    w: &Weights,
) -> Option<Drive> {
    let controls = plan_quick(ctx.world, ctx.bounds, scenario, w, &cfg.planner);
    Drive::of(ctx.world, cfg, scenario, other, controls)
}

impl Drive {
    /// The drive of `controls`, if it meets the world's limits (your car in the drawn pane,
    /// `limits::HUMAN_LIMIT`; moving forward); bad as `cfg` counts it.
    fn of(
        world: &World,
        cfg: &SynthesisConfig,
        scenario: &Scenario,
        other: &Trajectory,
        controls: [Control<f64>; HORIZON],
    ) -> Option<Self> {
        let human = scenario.human_trajectory(world, &controls);
        human_states_plausible(world, &human.states).then(|| Drive {
            bad: bad_drive(
                &world.road,
                &human.states,
                &other.states,
                cfg.plausible_warned_bad,
            ),
            phi: world.features(&human.states, &other.states),
            controls,
            human,
        })
    }
}

fn build_library(ctx: &Context<'_>, cfg: &SynthesisConfig, seed: u64) -> Vec<Entry> {
    let mut rng = Stream::new(seed, Purpose::Run, 1);
    let jobs: Vec<(Scenario, Vec<Weights>)> = (0..SCENARIOS)
        .map(|_| {
            let scenario = super::random_query(ctx.world, ctx.bounds, &mut rng, false).scenario();
            let rewards = (0..PRIOR_REWARDS)
                .map(|_| crate::reward::prior_direction_of(ctx.world, &mut rng))
                .collect();
            (scenario, rewards)
        })
        .collect();
    jobs.into_par_iter()
        .map(|(scenario, rewards)| {
            let other = scenario.other_trajectory(ctx.world);
            let mut drives: Vec<Drive> = Vec::new();
            for w in &rewards {
                if let Some(d) = drive_for(ctx, cfg, &scenario, &other, w)
                    && drives
                        .iter()
                        .all(|e| e.human.max_distance(&d.human) >= SAME_DRIVE)
                {
                    drives.push(d);
                }
            }
            Entry { scenario, drives }
        })
        .collect()
}

/// The index of the drive `w` rewards most.
fn best_for(w: &Weights, drives: &[Drive]) -> Option<usize> {
    drives
        .iter()
        .enumerate()
        .map(|(i, d)| (i, crate::reward::dot(w, &d.phi)))
        .max_by(|a, b| a.1.total_cmp(&b.1))
        .map(|(i, _)| i)
}

/// The [`SHORTLIST`] drives of `entry` most voted for (`votes`, one per drive), most first.
fn shortlist<'e>(entry: &'e Entry, votes: &[usize]) -> Vec<&'e Drive> {
    let mut order: Vec<usize> = (0..entry.drives.len()).filter(|&i| votes[i] > 0).collect();
    order.sort_by_key(|&i| std::cmp::Reverse(votes[i]));
    order
        .iter()
        .take(SHORTLIST)
        .map(|&i| &entry.drives[i])
        .collect()
}

/// Every pair of `candidates` a person can be asked about in `entry`'s scenario, scored by the
/// acquisition over `screen`'s (coarse) samples.
fn screened_pairs(screen: &Context<'_>, entry: &Entry, candidates: &[&Drive]) -> Vec<Pick> {
    let paper = !screen.world.has_limits();
    let other = entry.scenario.other_trajectory(screen.world);
    let mut picks = Vec::new();
    for (i, x) in candidates.iter().enumerate() {
        for y in &candidates[i + 1..] {
            let psi = clip_to_unit_ball(std::array::from_fn(|k| x.phi[k] - y.phi[k]));
            // `limits::is_answerable` on the states at hand (A and B apart somewhere, not both
            // touching at once); the paper's world asks only that they differ.
            let answerable = if paper {
                x.human.max_distance(&y.human) >= SAME_DRIVE
            } else {
                answerable_states(&other.states, &x.human.states, &y.human.states)
            };
            if (x.bad && y.bad) || norm(&psi) < super::DEGENERATE_PSI || !answerable {
                continue;
            }
            picks.push(Pick {
                scenario: entry.scenario.clone(),
                a: x.controls,
                b: y.controls,
                psi,
                value: screen.value(&psi),
            });
        }
    }
    picks
}

/// A candidate query: scenario, A, B, acquisition value.
struct Pick {
    scenario: Scenario,
    a: [Control<f64>; HORIZON],
    b: [Control<f64>; HORIZON],
    psi: Weights,
    value: f64,
}

impl QueryGenerator for PlausibleDrives {
    fn name(&self) -> &'static str {
        "plausible"
    }

    fn generate(&mut self, ctx: &Context<'_>, rng: &mut Stream) -> Query {
        let cfg = self.cfg;
        let library = self.library(ctx);
        let coarse = every(ctx.samples, COARSE_STEP);
        let samples = &ctx.samples.w;
        // Every posterior sample votes for its best drive in every scenario.
        // (In parallel over the scenarios here and below: the results are collected in order,
        // so a query does not depend on the threads.)
        let votes: Vec<Vec<usize>> = library
            .par_iter()
            .map(|entry| {
                let mut votes = vec![0usize; entry.drives.len()];
                for w in samples {
                    if let Some(i) = best_for(w, &entry.drives) {
                        votes[i] += 1;
                    }
                }
                votes
            })
            .collect();
        // Where the samples disagree most, their own drives are planned, each from the drive it
        // voted for: the library's drives sharpened to the posterior.
        let mut by_split: Vec<usize> = (0..library.len()).collect();
        by_split.sort_by(|&x, &y| split(&votes[y]).total_cmp(&split(&votes[x])));
        let jobs: Vec<(usize, Weights)> = by_split
            .iter()
            .take(REFINED_SCENARIOS)
            .flat_map(|&s| {
                (0..REFINED_PER_SCENARIO)
                    .filter(|_| !samples.is_empty())
                    .map(move |_| s)
            })
            .map(|s| (s, samples[rng.index(samples.len())]))
            .collect();
        let refined: Vec<(usize, Drive)> = jobs
            .into_par_iter()
            .filter_map(|(s, w)| {
                let e = &library[s];
                let from = best_for(&w, &e.drives)?;
                refine(ctx, &cfg, e, &e.drives[from], &w).map(|d| (s, d))
            })
            .collect();
        let screen = Context {
            world: ctx.world,
            bounds: ctx.bounds,
            samples: &coarse,
            model: ctx.model,
            acquisition: ctx.acquisition,
            answers: ctx.answers,
        };
        let mut screened: Vec<Pick> = library
            .par_iter()
            .enumerate()
            .flat_map_iter(|(s, entry)| {
                let mut candidates = shortlist(entry, &votes[s]);
                candidates.extend(refined.iter().filter(|(rs, _)| *rs == s).map(|(_, d)| d));
                screened_pairs(&screen, entry, &candidates)
            })
            .collect();
        screened.sort_by(|x, y| y.value.total_cmp(&x.value));
        screened.truncate(RESCORED);
        let best = screened
            .into_iter()
            .map(|p| Pick {
                value: ctx.value(&p.psi),
                ..p
            })
            .max_by(|x, y| x.value.total_cmp(&y.value));
        let Some(pick) = best else {
            // No two plausible drives differ anywhere (a library without pairs): synthesize.
            return super::ActiveSynthesis::new(cfg).generate(ctx, rng);
        };
        let (a, b) = if rng.bernoulli(0.5) {
            (pick.a, pick.b)
        } else {
            (pick.b, pick.a)
        };
        let vars = QueryVars::from_parts(
            &pick.scenario.human_start,
            &pick.scenario.other_start,
            &pick.scenario.other_controls,
            &a,
            &b,
        );
        Query::new(ctx.world, &vars, pick.value, self.name())
    }
}

#[cfg(test)]
mod tests {
    use crate::elicit::{Elicitation, EngineConfig};
    use crate::oracle::both_bad;
    use crate::query::{Method, Query};
    use crate::reward::Answer;

    /// Ten questions of the method of `cfg`, answered B, A, A, B, …
    fn ten_questions(cfg: &EngineConfig) -> Vec<Query> {
        let mut e = Elicitation::new(cfg.clone());
        let mut asked = Vec::new();
        for k in 0..10 {
            let q = e.next_query().clone();
            asked.push(q.clone());
            e.answer(if k % 3 == 0 { Answer::B } else { Answer::A });
        }
        asked
    }

    /// How many of `asked` set two drives against each other that each touch, leave the road or
    /// carry a warning of the picture (with `warnings`), asserting A and B are never too alike.
    fn both_bad_count(cfg: &EngineConfig, asked: &[Query], warnings: bool) -> usize {
        asked
            .iter()
            .filter(|q| {
                assert_eq!(q.generator, "plausible");
                let t = q.trajectories(&cfg.world);
                assert!(t.a.max_distance(&t.b) >= crate::world::limits::SAME_DRIVE);
                let both = both_bad(&cfg.world, q);
                if warnings { both.or_warned } else { both.bad }
            })
            .count()
    }

    /// Ten questions of the default method: never two bad drives against each other, nor two
    /// the picture warns about, A and B always apart, and the same seed and answers give the same
    /// questions. Without `plausible_warned_bad` (journal format 9) the same seed does set two
    /// warned drives against each other.
    #[test]
    fn questions_are_between_plausible_drives_and_reproducible() {
        let cfg = EngineConfig {
            seed: 4,
            method: Method::Plausible,
            ..EngineConfig::default()
        };
        assert!(cfg.synthesis.plausible_warned_bad, "the default");
        let asked = ten_questions(&cfg);
        assert_eq!(both_bad_count(&cfg, &asked, true), 0);
        assert_eq!(asked, ten_questions(&cfg));
        let mut old = cfg.clone();
        old.synthesis.plausible_warned_bad = false;
        let asked = ten_questions(&old);
        assert_eq!(both_bad_count(&old, &asked, false), 0);
        assert!(
            both_bad_count(&old, &asked, true) > 0,
            "seed 4 has no warned pair to avoid"
        );
    }
}
