//! Engine benchmarks, for the defaults and for `--preset paper`: one query (posterior sampling +
//! active synthesis) after 0 and after 200 answers, the sampler alone (steps per second at 0, 50
//! and 200 answers), synthesis alone, the planner, and the TUI's answer-to-next-query path. Run
//! with `cargo bench`.

use criterion::{Criterion, criterion_group, criterion_main};
use drivepref::config::default_w_true;
use drivepref::elicit::{Elicitation, EngineConfig};
use drivepref::plan::{plan, plan_robust};
use drivepref::query::{ActiveSynthesis, Context, QueryGenerator, random_vars};
use drivepref::reward::AdaptiveMetropolis;
use drivepref::rng::{Purpose, Stream};
use drivepref::world::Scenario;
use std::hint::black_box;

mod common;
use common::{elicitation_after, posterior_after};

/// The settings benchmarked: drivepref's defaults and the paper's.
fn presets() -> [(&'static str, EngineConfig); 2] {
    [
        ("default", EngineConfig::default()),
        ("paper", EngineConfig::paper()),
    ]
}

fn benches(c: &mut Criterion) {
    for (name, cfg) in presets() {
        engine_benches(c, name, &cfg);
    }
    planner(c, &EngineConfig::default());
    planner(c, &EngineConfig::paper());
}

fn engine_benches(c: &mut Criterion, name: &str, cfg: &EngineConfig) {
    let sampler = AdaptiveMetropolis::new(cfg.sampler);
    let steps = cfg.sampler.burn_in + cfg.sampler.samples.saturating_sub(1) * cfg.sampler.thin;
    let m = cfg.sampler.samples;
    for answers in [0usize, 50, 200] {
        let posterior = posterior_after(cfg, answers);
        let mut k = 0u64;
        // Throughput in Metropolis steps, so criterion also prints steps per second.
        let mut group = c.benchmark_group(format!("{name}/sampler"));
        group.throughput(criterion::Throughput::Elements(steps as u64));
        group.bench_function(format!("{answers}-answers ({steps} steps, M={m})"), |b| {
            b.iter(|| {
                k += 1;
                black_box(sampler.sample(&posterior, &mut Stream::new(1, Purpose::Sampler, k)))
            })
        });
        group.finish();
        if answers == 50 {
            continue;
        }
        let mut synthesis = ActiveSynthesis::new(cfg.synthesis);
        let samples = sampler.sample(&posterior, &mut Stream::new(1, Purpose::Sampler, 0));
        let ctx = Context {
            world: &cfg.world,
            bounds: &cfg.bounds,
            samples: &samples,
            model: cfg.model,
            acquisition: cfg.synthesis.acquisition,
            answers,
        };
        let mut k = 0u64;
        c.bench_function(&format!("{name}/synthesis/{answers}-answers"), |b| {
            b.iter(|| {
                k += 1;
                black_box(synthesis.generate(&ctx, &mut Stream::new(1, Purpose::Query, k)))
            })
        });
        let mut k = 0u64;
        c.bench_function(
            &format!("{name}/query/{answers}-answers (sample + synthesize)"),
            |b| {
                b.iter(|| {
                    k += 1;
                    let s = sampler.sample(&posterior, &mut Stream::new(2, Purpose::Sampler, k));
                    let ctx = Context {
                        world: &cfg.world,
                        bounds: &cfg.bounds,
                        samples: &s,
                        model: cfg.model,
                        acquisition: cfg.synthesis.acquisition,
                        answers,
                    };
                    black_box(synthesis.generate(&ctx, &mut Stream::new(2, Purpose::Query, k)))
                })
            },
        );
    }
}

fn planner(c: &mut Criterion, cfg: &EngineConfig) {
    let mut rng = Stream::new(3, Purpose::Run, 0);
    let v = random_vars(&cfg.bounds, &mut rng);
    let scenario = Scenario {
        human_start: v.human_start(),
        other_start: v.other_start(),
        other_controls: v.other_controls(),
    };
    let start = v.controls_a();
    let w = default_w_true(cfg.world.model);
    let world = cfg.world.model.name();
    c.bench_function(
        &format!("{world}/planner (10 controls, one w, one start)"),
        |b| {
            b.iter(|| {
                black_box(plan(
                    &cfg.world,
                    &cfg.bounds,
                    &scenario,
                    &w,
                    &start,
                    &cfg.synthesis.planner,
                ))
            })
        },
    );
    c.bench_function(
        &format!("{world}/robust planner (10 controls, one w)"),
        |b| {
            b.iter(|| {
                black_box(plan_robust(
                    &cfg.world,
                    &cfg.bounds,
                    &scenario,
                    &w,
                    Some(&start),
                    &cfg.synthesis.planner,
                ))
            })
        },
    );
}

criterion_group! {
    name = engine;
    config = Criterion::default().sample_size(30);
    targets = benches, tui_latency
}
criterion_main!(engine);

/// The TUI's path from an answer key to the next query on screen: the worker's handler for
/// `Request::Answer` (record, update, resample, generate, record), after 10 answers, for active
/// synthesis and the default method, `plausible` (its library already planned).
fn tui_latency(c: &mut Criterion) {
    use drivepref::query::Method;
    use drivepref::reward::Answer;
    use drivepref::tui::worker::{EngineTask, Request};
    for method in [Method::Active, Method::Plausible] {
        let cfg = EngineConfig {
            method,
            ..EngineConfig::default()
        };
        let e = elicitation_after(&cfg, 10);
        let history: Vec<_> = e.history().map(|(q, a)| (q.clone(), a)).collect();
        let name = match method {
            Method::Active => "tui/active/answer key to next query (after 10 answers)".to_string(),
            m => format!(
                "tui/{}/answer key to next query (after 10 answers)",
                m.name()
            ),
        };
        // One task for every iteration (the plausible library is planned once, as in a
        // session): before each timed answer, an untimed undo brings query 10 back.
        let mut t = EngineTask::new(
            Elicitation::with_history(cfg.clone(), &history),
            Box::new(drivepref::session::NullLog),
            20,
            Vec::new(),
            None,
        );
        t.handle(Request::Start);
        c.bench_function(&name, |b| {
            b.iter_custom(|iters| {
                let mut total = std::time::Duration::ZERO;
                for _ in 0..iters {
                    t.handle(Request::Undo);
                    let start = std::time::Instant::now();
                    black_box(t.handle(Request::Answer {
                        answer: Answer::A,
                        response_ms: 0.0,
                    }));
                    total += start.elapsed();
                }
                total
            })
        });
    }
}
