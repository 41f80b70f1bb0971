//! How far one linear reward of the road world's features carries a persona's taste to a
//! scenario it was not fitted in: for each built-in scenario in turn, the persona's best reward
//! over the other nine (`drivepref::teacher::best_reward`, its own noiseless judgement) is driven
//! in the one left out and its regret there (ceiling rating − rating) is printed, then the mean.
//! Before that, the best reward over all ten is put through the Likert phase's perturbations
//! (`likert::build_items`, seeds 1–10) and the persona's noiseless mean rating of its w*, w1 and
//! w2 drives is printed: how far above its slightest visible nudge the best reward itself is rated.
//! docs/results.md ("What one linear reward can say") quotes both.
//!
//! `cargo run --release --example best_reward_holdout -- [--perturbed-only] [--longer] [PERSONA ...]`
//! (default: every persona; about 6 minutes a persona on 2 cores, 50 s with `--perturbed-only`).

use drivepref::likert::{Condition, Visibility, build_items};
use drivepref::teacher::{Persona, Seen, Taste, best_reward, ceiling, persona::DEFAULT_NOISE};

/// The persona's noiseless rating of a trajectory (its rating rule with noise 0).
fn rating(
    world: &drivepref::world::World,
    persona: &Persona,
    item: &drivepref::likert::LikertItem,
) -> f64 {
    let seen = Seen::watch(&world.road, &item.human.states, &item.other.states);
    persona.noiseless_rating(&seen).round().clamp(1.0, 7.0)
}

fn main() {
    let world = drivepref::elicit::EngineConfig::default().world;
    let bounds = world.bounds();
    let scenarios =
        drivepref::config::Config::scenarios_of(world.model, drivepref::session::FORMAT_VERSION);
    let settings = drivepref::query::SynthesisConfig::default().planner;
    let mut names: Vec<String> = std::env::args().skip(1).collect();
    let perturbed_only = names.iter().any(|n| n == "--perturbed-only");
    // `--longer`: twice the default search budget everywhere, to check that the figures are
    // the search's limit rather than its budget's.
    let longer = names.iter().any(|n| n == "--longer");
    names.retain(|n| n != "--perturbed-only" && n != "--longer");
    let budget = if longer {
        let d = best_reward::Budget::default();
        best_reward::Budget {
            starts: 2 * d.starts,
            polished: 2 * d.polished,
            steps: 2 * d.steps,
        }
    } else {
        best_reward::Budget::default()
    };
    if let Some(unknown) = names.iter().find(|n| Taste::parse(n).is_none()) {
        eprintln!("best_reward_holdout: no persona {unknown:?} (`drivepref personas` lists them)");
        std::process::exit(2);
    }
    let chosen = Taste::ALL
        .into_iter()
        .filter(|t| names.is_empty() || names.iter().any(|n| n == t.name()));
    for taste in chosen {
        let persona = Persona {
            taste,
            noise: DEFAULT_NOISE,
        };
        let ceilings = ceiling::ceilings(&world, &bounds, &scenarios, &persona);
        let best =
            best_reward::best_reward_with(&world, &bounds, &scenarios, &persona, &settings, budget);
        // Mean ratings per condition, and w* − w1 over the scenarios where both were shown (as
        // an experiment's summary pairs them).
        let mut sums = [0.0; 3];
        let mut counts = [0usize; 3];
        let (mut paired, mut pairs) = (0.0, 0usize);
        for seed in 1..=10 {
            let plan = build_items(
                &world,
                &bounds,
                &scenarios,
                &best.w,
                seed,
                &settings,
                Visibility::default(),
            );
            for item in &plan.items {
                let k = Condition::ALL
                    .iter()
                    .position(|&c| c == item.condition)
                    .unwrap_or(0);
                sums[k] += rating(&world, &persona, item);
                counts[k] += 1;
            }
            for item in plan
                .items
                .iter()
                .filter(|i| i.condition == Condition::Slight)
            {
                let learned = plan.items.iter().find(|i| {
                    i.condition == Condition::Learned && i.scenario.name == item.scenario.name
                });
                if let Some(learned) = learned {
                    paired += rating(&world, &persona, learned) - rating(&world, &persona, item);
                    pairs += 1;
                }
            }
        }
        let mean = |k: usize| sums[k] / counts[k].max(1) as f64;
        println!(
            "perturbed: persona={} best={:.2} w1={:.2} w2={:.2} best-w1={:.2} (over {pairs} pairs)",
            taste.name(),
            mean(0),
            mean(1),
            mean(2),
            paired / pairs.max(1) as f64
        );
        if perturbed_only {
            continue;
        }
        let mut held_out = Vec::new();
        for k in 0..scenarios.len() {
            let others: Vec<_> = scenarios
                .iter()
                .enumerate()
                .filter(|(i, _)| *i != k)
                .map(|(_, s)| s.clone())
                .collect();
            let fitted = best_reward::best_reward_with(
                &world, &bounds, &others, &persona, &settings, budget,
            );
            let left_out = std::slice::from_ref(&scenarios[k]);
            let judged =
                best_reward::judge_w(&world, &bounds, left_out, &persona, &settings, fitted.w);
            let regret = judged.regret(&ceilings[k..=k]);
            println!(
                "held_out: persona={} scenario={} regret={regret:.0}",
                taste.name(),
                scenarios[k].name
            );
            held_out.push(regret);
        }
        let mean = held_out.iter().sum::<f64>() / held_out.len() as f64;
        println!("held_out: persona={} mean_regret={mean:.2}", taste.name());
    }
}
