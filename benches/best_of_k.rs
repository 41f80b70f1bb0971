//! Best of three against "A or B?" (issue 19): would asking "which of these three drives is
//! best" teach more per drive a person looks at than a pair? A `--bench`-style command that
//! prints figures: `cargo bench --bench best_of_k`.
//!
//! For every query of ten ideal-teacher sessions (seeds 1–10, 20 answers, the default world and
//! method), at the posterior of that moment: in the query's scenario, the candidates are the
//! query's A and B and the drives `plan::plan_quick` gives for [`SAMPLE_DRIVES`] posterior
//! samples (kept if in the drawn pane and apart from every kept one by `limits::SAME_DRIVE`).
//! Over those candidates it finds the pair and the triple of the most expected information
//! about w (mutual information between the answer and w, in bits, estimated with the
//! posterior's samples), with at most one drive in either that touches the other car or leaves
//! the road (the plausible method's rule).
//!
//! The answer model for K options is the softmax (Luce) choice, the first choice of
//! Plackett–Luce: P(i | w) = ε/K + (1 − ε)·exp(β w·Φ_i) / Σ_j exp(β w·Φ_j), with the default
//! β and lapse ε; for K = 2 it is the pairwise logistic the learner uses. "About equal" is left
//! out of both (it would add the same third outcome to each), and Φ is unclipped in both.
//!
//! Reading the figures: a triple shows 1.5 times the drives of a pair. If a person's time per
//! question grows with the drives shown (d each) plus a fixed decision time c, a triple takes
//! (3d + c)/(2d + c) of a pair's time, between 1 and 1.5: it pays only if its information is
//! more than that many times the pair's.

use drivepref::config::default_w_true;
use drivepref::elicit::{Elicitation, EngineConfig};
use drivepref::plan::plan_quick;
use drivepref::reward::{Answer, Weights, dot};
use drivepref::rng::{Purpose, Stream};
use drivepref::world::geometry::touches_or_leaves;
use drivepref::world::limits::{SAME_DRIVE, human_states_plausible};
use drivepref::world::{Control, HORIZON, Scenario, Trajectory, World};

/// Posterior samples whose drives join the query's A and B as candidates.
const SAMPLE_DRIVES: usize = 10;
const SEEDS: u64 = 10;
const ANSWERS: usize = 20;

/// A candidate drive: its trajectory, features and whether it touches or leaves the road.
struct Candidate {
    human: Trajectory,
    phi: Weights,
    bad: bool,
}

fn candidate(
    world: &World,
    scenario: &Scenario,
    other: &Trajectory,
    controls: &[Control<f64>; HORIZON],
) -> Option<Candidate> {
    let human = scenario.human_trajectory(world, controls);
    human_states_plausible(world, &human.states).then(|| Candidate {
        bad: touches_or_leaves(&world.road, &human.states, &other.states),
        phi: world.features(&human.states, &other.states),
        human,
    })
}

/// Entropy in bits of a distribution.
fn entropy(p: &[f64]) -> f64 {
    -p.iter()
        .filter(|&&x| x > 0.0)
        .map(|&x| x * x.log2())
        .sum::<f64>()
}

/// Expected information (bits) of asking for the best of `set`, under softmax choice with
/// rationality `beta` and lapse `lapse`, estimated with the samples `w`.
fn information(set: &[&Candidate], w: &[Weights], beta: f64, lapse: f64) -> f64 {
    let k = set.len();
    let mut mean = vec![0.0; k];
    let mut conditional = 0.0;
    let mut p = vec![0.0; k];
    for s in w {
        let r: Vec<f64> = set.iter().map(|c| beta * dot(s, &c.phi)).collect();
        let top = r.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let z: f64 = r.iter().map(|x| (x - top).exp()).sum();
        for i in 0..k {
            p[i] = lapse / k as f64 + (1.0 - lapse) * (r[i] - top).exp() / z;
            mean[i] += p[i] / w.len() as f64;
        }
        conditional += entropy(&p) / w.len() as f64;
    }
    entropy(&mean) - conditional
}

fn main() {
    // `cargo bench` passes `--bench`; nothing else is taken.
    let cfg = EngineConfig::default();
    let world = cfg.world.clone();
    let w_true = drivepref::reward::normalized(&default_w_true(world.model)).unwrap_or_default();
    let beta = cfg.model.beta.center();
    let lapse = cfg.model.lapse;
    println!(
        "best of 3 against pairs: {SEEDS} ideal sessions x {ANSWERS} answers, method {}, beta {beta}, lapse {lapse}",
        cfg.method.name()
    );
    println!("answers  queries  candidates  pair_bits  triple_bits  ratio");
    let mut rows: Vec<(usize, f64, f64, usize)> = Vec::new();
    for seed in 1..=SEEDS {
        let mut e = Elicitation::new(EngineConfig {
            seed,
            ..cfg.clone()
        });
        let mut rng = Stream::new(seed, Purpose::Run, 99);
        for k in 0..ANSWERS {
            let query = e.next_query().clone();
            let Some(vars) = query.query_vars() else {
                continue;
            };
            let scenario = Scenario {
                human_start: vars.human_start(),
                other_start: vars.other_start(),
                other_controls: vars.other_controls(),
            };
            let other = scenario.other_trajectory(&world);
            let samples = &e.samples().w;
            let mut drives: Vec<[Control<f64>; HORIZON]> =
                vec![vars.controls_a(), vars.controls_b()];
            for _ in 0..SAMPLE_DRIVES {
                let w = samples[rng.index(samples.len())];
                drives.push(plan_quick(
                    &world,
                    &cfg.bounds,
                    &scenario,
                    &w,
                    &cfg.synthesis.planner,
                ));
            }
            let mut kept: Vec<Candidate> = Vec::new();
            for u in &drives {
                if let Some(c) = candidate(&world, &scenario, &other, u)
                    && kept
                        .iter()
                        .all(|d| d.human.max_distance(&c.human) >= SAME_DRIVE)
                {
                    kept.push(c);
                }
            }
            let screen: Vec<Weights> = samples.iter().step_by(2).copied().collect();
            let n = kept.len();
            let mut pair = 0.0f64;
            let mut triple = 0.0f64;
            for i in 0..n {
                for j in i + 1..n {
                    let bad = usize::from(kept[i].bad) + usize::from(kept[j].bad);
                    if bad <= 1 {
                        pair = pair.max(information(&[&kept[i], &kept[j]], &screen, beta, lapse));
                    }
                    for l in j + 1..n {
                        if bad + usize::from(kept[l].bad) <= 1 {
                            let set = [&kept[i], &kept[j], &kept[l]];
                            triple = triple.max(information(&set, &screen, beta, lapse));
                        }
                    }
                }
            }
            if n >= 3 {
                rows.push((k, pair, triple, n));
            }
            let answer = if dot(&w_true, &query.psi) >= 0.0 {
                Answer::A
            } else {
                Answer::B
            };
            e.answer(answer);
        }
    }
    for (from, to) in [(0usize, 5usize), (5, 10), (10, 20), (0, 20)] {
        let part: Vec<&(usize, f64, f64, usize)> =
            rows.iter().filter(|r| r.0 >= from && r.0 < to).collect();
        if part.is_empty() {
            continue;
        }
        let n = part.len() as f64;
        let pair = part.iter().map(|r| r.1).sum::<f64>() / n;
        let triple = part.iter().map(|r| r.2).sum::<f64>() / n;
        let cands = part.iter().map(|r| r.3 as f64).sum::<f64>() / n;
        println!(
            "{:>2}-{:<2}    {:>5}    {:>8.1}    {:>7.3}    {:>9.3}    {:>5.2}",
            from + 1,
            to,
            part.len(),
            cands,
            pair,
            triple,
            triple / pair
        );
    }
    println!(
        "bits per drive shown (1-20): pair {:.3}, triple {:.3}",
        rows.iter().map(|r| r.1).sum::<f64>() / rows.len().max(1) as f64 / 2.0,
        rows.iter().map(|r| r.2).sum::<f64>() / rows.len().max(1) as f64 / 3.0
    );
}
