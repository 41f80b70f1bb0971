//! The paper's simulation result (Sec. VI, H1), reproduced through the real binary (one
//! `experiment`):
//! for seeds 1..5, active synthesis reaches a mean m ≥ 0.85 after 200 answers (the original
//! code: 0.856) and the non-active baseline stays at least 0.10 lower (the original: 0.697).

mod common;
use common::*;

#[test]
fn active_beats_non_active_as_in_the_paper() {
    // One experiment: runs 1–5 of each method are `oracle --preset paper --method M --seed r`,
    // run in parallel.
    let rows = experiment_rows(
        "fidelity",
        &[
            "--presets",
            "paper",
            "--methods",
            "active,non-active",
            "--runs",
            "5",
            "--queries",
            "200",
            "--checkpoints",
            "200",
        ],
    );
    let after_200 = |method: &str| -> Vec<f64> {
        (1..=5u64)
            .map(|seed| {
                rows.iter()
                    .find(|r| r.method == method && r.seed == seed && r.query == 200)
                    .map(|r| r.m)
                    .expect("a row per seed")
            })
            .collect()
    };
    let (active, non_active) = (after_200("active"), after_200("non-active"));
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let (a, n) = (mean(&active), mean(&non_active));
    eprintln!("active {active:?} mean {a:.4}; non-active {non_active:?} mean {n:.4}");
    assert!(a >= 0.85, "active mean m {a:.4} < 0.85: {active:?}");
    assert!(
        a - n >= 0.10,
        "active {a:.4} vs non-active {n:.4}: gap < 0.10"
    );
}
