//! The claims of "Asking fewer questions", through the real binary, in the default `road` world
//! (ten features) with its default w_true, over seeds 1..10: the ideal teacher gets mean m ≥ 0.88,
//! mean relative reward ≥ 0.95 and mean r_prior ≥ 0.9 with no seed below 0.7 after 20 answers,
//! and no (seed, scenario) below 0.8 after 50; with 10 % of answers flipped, mean m ≥ 0.9 and the
//! same relative rewards after 50. The paper preset is far slower. Each claim is one `experiment`
//! run (seeds 1..10 in parallel; its run r is `oracle --seed r`).

mod common;
use common::*;

/// Per setting, the figures of runs 1–10 (seeds 1–10) after `answers` answers, read from the
/// `m.csv` of one `experiment` run (its runs are `oracle --seed 1` … `--seed 10`, in parallel,
/// against one relative-reward reference per arm).
struct Seeds {
    m: Vec<f64>,
    rel: Vec<f64>,
    rel_min: Vec<f64>,
    rel_prior: Vec<f64>,
}

/// `experiment --runs 10 --queries N --checkpoints C` with `extra`; the rows of its `m.csv`.
fn experiment(name: &str, extra: &[&str], queries: usize, checkpoints: &str) -> Vec<MRow> {
    let q = queries.to_string();
    let mut args = vec![
        "--runs",
        "10",
        "--queries",
        &q,
        "--checkpoints",
        checkpoints,
    ];
    args.extend_from_slice(extra);
    experiment_rows(name, &args)
}

/// The figures of `setting` after `answers` answers, seeds 1–10 in order.
fn over_seeds(rows: &[MRow], setting: &str, answers: usize) -> Seeds {
    let mut s = Seeds {
        m: Vec::new(),
        rel: Vec::new(),
        rel_min: Vec::new(),
        rel_prior: Vec::new(),
    };
    for seed in 1..=10u64 {
        let r = rows
            .iter()
            .find(|r| r.setting == setting && r.seed == seed && r.query == answers)
            .expect("a row per seed");
        // Every figure is measured at a checkpoint: NaN here would slip past `lowest`.
        assert!(
            [r.m, r.rel, r.rel_min, r.rel_prior]
                .iter()
                .all(|x| x.is_finite()),
            "{setting} seed {seed} after {answers}: a figure not measured"
        );
        s.m.push(r.m);
        s.rel.push(r.rel);
        s.rel_min.push(r.rel_min);
        s.rel_prior.push(r.rel_prior);
    }
    s
}

fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

fn lowest(v: &[f64]) -> f64 {
    v.iter().copied().fold(f64::INFINITY, f64::min)
}

#[test]
fn twenty_answers_are_enough_for_a_consistent_person() {
    let rows = experiment(
        "fewer-ideal",
        &["--presets", "default", "--methods", "plausible"],
        50,
        "20,50",
    );
    let s = over_seeds(&rows, "default", 20);
    assert!(mean(&s.m) >= 0.88, "ideal, 20 answers: m {:?}", s.m);
    assert!(mean(&s.rel) >= 0.95, "ideal, 20 answers: rel {:?}", s.rel);
    assert!(
        mean(&s.rel_prior) >= 0.9 && lowest(&s.rel_prior) >= 0.7,
        "ideal, 20 answers: rel_prior {:?}",
        s.rel_prior
    );
    let s = over_seeds(&rows, "default", 50);
    assert!(
        lowest(&s.rel_min) >= 0.8,
        "ideal, 50 answers: rel_min {:?}",
        s.rel_min
    );
    let paper = experiment(
        "fewer-paper",
        &["--presets", "paper", "--methods", "active"],
        20,
        "20",
    );
    let paper = over_seeds(&paper, "paper", 20);
    assert!(
        mean(&paper.m) < 0.5,
        "the paper's method is far slower: {:?}",
        paper.m
    );
}

#[test]
fn ten_percent_flipped_answers_do_not_derail_it() {
    let rows = experiment(
        "fewer-flip",
        &[
            "--presets",
            "default",
            "--methods",
            "plausible",
            "--teacher",
            "flip:0.1",
        ],
        50,
        "50",
    );
    let s = over_seeds(&rows, "default", 50);
    assert!(mean(&s.m) >= 0.9, "flip:0.1, 50 answers: m {:?}", s.m);
    assert!(
        mean(&s.rel) >= 0.95,
        "flip:0.1, 50 answers: rel {:?}",
        s.rel
    );
    assert!(
        lowest(&s.rel_min) >= 0.8,
        "flip:0.1, 50 answers: rel_min {:?}",
        s.rel_min
    );
}
