//! How far one linear reward of the road world's features carries a persona's taste to a
//! scenario it was not fitted in: for each built-in scenario in turn, the persona's best reward
//! over the other nine (`drivepref::teacher::best_reward`, its own noiseless judgement) is driven
//! in the one left out and its regret there (ceiling rating − rating) is printed, then the mean.
//! docs/results.md ("What one linear reward can say") quotes it.
//!
//! `cargo run --release --example best_reward_holdout -- [PERSONA ...]` (default: every
//! persona; about 2 minutes a persona on 2 cores).

use drivepref::teacher::{Persona, Taste, best_reward, ceiling, persona::DEFAULT_NOISE};

fn main() {
    let world = drivepref::elicit::EngineConfig::default().world;
    let bounds = world.bounds();
    let scenarios =
        drivepref::config::Config::scenarios_of(world.model, drivepref::session::FORMAT_VERSION);
    let settings = drivepref::query::SynthesisConfig::default().planner;
    let names: Vec<String> = std::env::args().skip(1).collect();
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
        let mut held_out = Vec::new();
        for k in 0..scenarios.len() {
            let others: Vec<_> = scenarios
                .iter()
                .enumerate()
                .filter(|(i, _)| *i != k)
                .map(|(_, s)| s.clone())
                .collect();
            let fitted = best_reward::best_reward(&world, &bounds, &others, &persona, &settings);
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
