//! How far one linear reward of the road world's features carries a persona's taste to a
//! scenario it was not fitted in: for each built-in scenario in turn, the persona's best reward
//! over the other nine (`drivepref::teacher::best_reward`, its own noiseless judgement) is driven
//! in the one left out and its regret there (ceiling rating − rating) is printed, then the mean.
//! Before that, the best reward over all ten is put through the Likert phase's perturbations
//! (`likert::build_items`, seeds 1–10) and the persona's noiseless mean rating of its w*, w1 and
//! w2 drives is printed: how far above its slightest visible nudge the best reward itself is rated.
//! docs/results.md ("What one linear reward can say") quotes both.
//!
//! `cargo run --release --example best_reward_holdout -- [--perturbed-only | --held-out-only]
//! [--longer] [--held-out SCENARIO] [--with-random N] [PERSONA ...]` (default: every persona,
//! every scenario held out in turn; 6–10 minutes a persona on 2 cores, 50 s with
//! `--perturbed-only`, 30 s a fold with `--held-out`, about 100 s with `--with-random 16`). Each `held_out:` line names the reward fitted without the scenario (`w=`), so
//! `drivepref drive --weights W --scenario SCENARIO` shows what it drives there.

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

/// The best reward over all the scenarios, put through the Likert phase's perturbations (seeds
/// 1–10): the `perturbed:` line.
fn perturbed(
    world: &drivepref::world::World,
    bounds: &drivepref::world::Bounds,
    scenarios: &[drivepref::world::scenario::NamedScenario],
    persona: &Persona,
    settings: &drivepref::optim::Settings,
    budget: best_reward::Budget,
    ceilings: &[ceiling::Ceiling],
) {
    let best = best_reward::best_reward_with(world, bounds, scenarios, persona, settings, budget);
    let best_possible = ceilings
        .iter()
        .map(ceiling::Ceiling::unrounded_rating)
        .sum::<f64>()
        / ceilings.len().max(1) as f64;
    println!(
        "in_sample: persona={} regret={:.2} unrounded={:.2}",
        persona.taste.name(),
        best.regret(ceilings),
        best_possible - best.value
    );
    // Mean ratings per condition, and w* − w1 over the scenarios where both were shown (as
    // an experiment's summary pairs them).
    let mut sums = [0.0; 3];
    let mut counts = [0usize; 3];
    let (mut paired, mut pairs) = (0.0, 0usize);
    for seed in 1..=10 {
        let plan = build_items(
            world,
            bounds,
            scenarios,
            &best.w,
            seed,
            settings,
            Visibility::default(),
        );
        for item in &plan.items {
            let k = Condition::ALL
                .iter()
                .position(|&c| c == item.condition)
                .unwrap_or(0);
            sums[k] += rating(world, persona, item);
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
                paired += rating(world, persona, learned) - rating(world, persona, item);
                pairs += 1;
            }
        }
    }
    let mean = |k: usize| sums[k] / counts[k].max(1) as f64;
    println!(
        "perturbed: persona={} best={:.2} w1={:.2} w2={:.2} best-w1={:.2} (over {pairs} pairs)",
        persona.taste.name(),
        mean(0),
        mean(1),
        mean(2),
        paired / pairs.max(1) as f64
    );
}

/// Take `flag` and the argument after it out of `args`: that argument (empty if it is missing).
fn take_value(args: &mut Vec<String>, flag: &str) -> Option<String> {
    let i = args.iter().position(|a| a == flag)?;
    args.remove(i);
    Some(if i < args.len() {
        args.remove(i)
    } else {
        String::new()
    })
}

/// `n` random scenario starts, drawn as the plausible library draws its own (seeded apart from
/// any run's).
fn random_scenarios(
    world: &drivepref::world::World,
    bounds: &drivepref::world::Bounds,
    n: usize,
) -> Vec<drivepref::world::scenario::NamedScenario> {
    let mut rng = drivepref::rng::Stream::new(0, drivepref::rng::Purpose::Run, 7);
    (0..n)
        .map(|i| drivepref::world::scenario::NamedScenario {
            name: format!("random-{i}"),
            description: String::new(),
            scenario: drivepref::query::random_query(world, bounds, &mut rng, false).scenario(),
        })
        .collect()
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
    // `--held-out SCENARIO`: that fold alone (the perturbations are skipped).
    let only_fold = take_value(&mut names, "--held-out");
    if let Some(fold) = &only_fold
        && !scenarios.iter().any(|s| &s.name == fold)
    {
        eprintln!("best_reward_holdout: no built-in scenario {fold:?}");
        std::process::exit(2);
    }
    // `--with-random N`: each fold is fitted over N random scenario starts too (drawn as the
    // plausible library draws its starts), so that a term the other nine scenarios never call
    // on is still seen: what a richer training set carries to the held-out scenario.
    let random_starts = match take_value(&mut names, "--with-random").map(|n| n.parse::<usize>()) {
        Some(Ok(n)) => random_scenarios(&world, &bounds, n),
        Some(Err(_)) => {
            eprintln!("best_reward_holdout: --with-random takes a number of scenarios");
            std::process::exit(2);
        }
        None => Vec::new(),
    };
    let held_out_only = names.iter().any(|n| n == "--held-out-only");
    names.retain(|n| n != "--perturbed-only" && n != "--longer" && n != "--held-out-only");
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
        if only_fold.is_none() && !held_out_only {
            perturbed(
                &world, &bounds, &scenarios, &persona, &settings, budget, &ceilings,
            );
        }
        if perturbed_only {
            continue;
        }
        let mut held_out = Vec::new();
        for k in 0..scenarios.len() {
            if only_fold.as_ref().is_some_and(|f| f != &scenarios[k].name) {
                continue;
            }
            let others: Vec<_> = scenarios
                .iter()
                .enumerate()
                .filter(|(i, _)| *i != k)
                .map(|(_, s)| s.clone())
                .chain(random_starts.iter().cloned())
                .collect();
            let fitted = best_reward::best_reward_with(
                &world, &bounds, &others, &persona, &settings, budget,
            );
            let left_out = std::slice::from_ref(&scenarios[k]);
            let judged =
                best_reward::judge_w(&world, &bounds, left_out, &persona, &settings, fitted.w);
            let regret = judged.regret(&ceilings[k..=k]);
            // The same without rounding either rating: a rounded regret of 1 may be 0.1.
            let unrounded = ceilings[k].unrounded_rating() - judged.value;
            let w: Vec<String> = fitted.w.iter().map(|x| format!("{x:.3}")).collect();
            println!(
                "held_out: persona={} scenario={} regret={regret:.0} unrounded={unrounded:.2} w={}",
                taste.name(),
                scenarios[k].name,
                w.join(",")
            );
            held_out.push((regret, unrounded));
        }
        let n = held_out.len().max(1) as f64;
        let mean = held_out.iter().map(|h| h.0).sum::<f64>() / n;
        let mean_unrounded = held_out.iter().map(|h| h.1).sum::<f64>() / n;
        println!(
            "held_out: persona={} mean_regret={mean:.2} unrounded={mean_unrounded:.2}",
            taste.name()
        );
    }
}
