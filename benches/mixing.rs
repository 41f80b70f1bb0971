//! The sampler's mixing (issue 23: "state its mixing: effective sample size per query"): for
//! the defaults (ten weights, two chains) and `--preset paper` (five weights, one chain), the
//! posterior after 0, 10, 20, 50 and 200 answers of the ideal teacher to the preset's own
//! queries is sampled as a query samples it, and the effective sample size of each weight is
//! printed (`reward::mixing`, Geyer's initial monotone sequence, chains added): its minimum and
//! median over the weights, against the M samples kept. A `--bench`-style command:
//! `cargo bench --bench mixing`.

use drivepref::elicit::EngineConfig;
use drivepref::reward::AdaptiveMetropolis;
use drivepref::reward::mixing::weight_ess;
use drivepref::rng::{Purpose, Stream};

mod common;
use common::posterior_after;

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
            let posterior = posterior_after(&cfg, answers);
            let mut ess: Vec<f64> = Vec::new();
            let mut acceptance = 0.0;
            // Five draws of the same posterior, as five queries would make them.
            for k in 0..5u64 {
                let samples = AdaptiveMetropolis::new(cfg.sampler)
                    .sample(&posterior, &mut Stream::new(k + 1, Purpose::Sampler, 77));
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
