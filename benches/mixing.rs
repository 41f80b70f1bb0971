//! The sampler's mixing (issue 23: "state its mixing: effective sample size per query"): for
//! the defaults (ten weights, two chains) and `--preset paper` (five weights, one chain), the
//! posterior after 0, 10, 20, 50 and 200 answers of the ideal teacher to the preset's own
//! queries is sampled as a query samples it, and the effective sample size of each weight is
//! printed (`reward::mixing`, Geyer's initial monotone sequence, chains added): its minimum and
//! median over the weights, against the M samples kept. A `--bench`-style command:
//! `cargo bench --bench mixing`.

use drivepref::config::default_w_true;
use drivepref::elicit::{Elicitation, EngineConfig};
use drivepref::oracle;
use drivepref::reward::AdaptiveMetropolis;
use drivepref::reward::mixing::weight_ess;
use drivepref::rng::{Purpose, Stream};
use drivepref::teacher::{Teacher, Teaching, TeachingPlan};

fn main() {
    println!(
        "preset   answers  M     chains  acceptance  ess_min  ess_median  (per weight, per query)"
    );
    for (name, cfg) in [
        ("default", EngineConfig::default()),
        ("paper", EngineConfig::paper()),
    ] {
        let dim = cfg.world.feature_count();
        for answers in [0usize, 10, 20, 50, 200] {
            let mut e = Elicitation::new(cfg.clone());
            if answers > 0 {
                let mut teacher = Teaching::start(
                    &Teacher::Ideal,
                    &cfg.world,
                    TeachingPlan {
                        queries: answers,
                        likert: false,
                        timeout: std::time::Duration::from_secs(30),
                    },
                )
                .expect("in-process teacher");
                let _ = oracle::run(
                    &mut e,
                    &mut teacher,
                    &mut drivepref::session::NullLog,
                    &oracle::Run {
                        w_true: &default_w_true(cfg.world.model),
                        queries: answers,
                        already_shown: None,
                        relative: None,
                    },
                    |_, _| std::ops::ControlFlow::Continue(()),
                );
            }
            let mut ess: Vec<f64> = Vec::new();
            let mut acceptance = 0.0;
            // Five draws of the same posterior, as five queries would make them.
            for k in 0..5u64 {
                let samples = AdaptiveMetropolis::new(cfg.sampler)
                    .sample(e.posterior(), &mut Stream::new(k + 1, Purpose::Sampler, 77));
                acceptance += samples.acceptance / 5.0;
                let per: Vec<f64> = (0..dim)
                    .map(|i| weight_ess(&samples, cfg.sampler.chains, i))
                    .collect();
                ess.extend(per);
            }
            let min = ess.iter().copied().fold(f64::INFINITY, f64::min);
            let median = drivepref::stats::median(&ess);
            println!(
                "{name:<8} {answers:>7}  {:<5} {:>6}  {acceptance:>10.2}  {min:>7.0}  {median:>10.0}",
                cfg.sampler.samples, cfg.sampler.chains
            );
        }
    }
}
