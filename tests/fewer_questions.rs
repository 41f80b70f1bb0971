//! The claims of "Asking fewer questions", through the real binary, in the default `road` world
//! (ten features) with its default w_true, over seeds 1..10: the ideal teacher gets mean m ≥ 0.88,
//! mean relative reward ≥ 0.95 and mean r_prior ≥ 0.9 with no seed below 0.7 after 20 answers,
//! and no (seed, scenario) below 0.8 after 50; with 10 % of answers flipped, mean m ≥ 0.9 and the
//! same relative rewards after 50. The paper preset is far slower.

mod common;
use common::*;

struct Seeds {
    m: Vec<f64>,
    rel: Vec<f64>,
    rel_min: Vec<f64>,
    rel_prior: Vec<f64>,
}

fn over_seeds(extra: &[&str], queries: usize) -> Seeds {
    let q = queries.to_string();
    let mut s = Seeds {
        m: Vec::new(),
        rel: Vec::new(),
        rel_min: Vec::new(),
        rel_prior: Vec::new(),
    };
    for seed in 1..=10 {
        let seed = seed.to_string();
        let mut args = vec!["oracle", "--queries", &q, "--seed", &seed];
        args.extend_from_slice(extra);
        let f = final_fields(&args);
        s.m.push(f["m"]);
        s.rel.push(f["rel"]);
        s.rel_min.push(f["rel_min"]);
        s.rel_prior.push(f["rel_prior"]);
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
    let s = over_seeds(&[], 20);
    assert!(mean(&s.m) >= 0.88, "ideal, 20 answers: m {:?}", s.m);
    assert!(mean(&s.rel) >= 0.95, "ideal, 20 answers: rel {:?}", s.rel);
    assert!(
        mean(&s.rel_prior) >= 0.9 && lowest(&s.rel_prior) >= 0.7,
        "ideal, 20 answers: rel_prior {:?}",
        s.rel_prior
    );
    let s = over_seeds(&[], 50);
    assert!(
        lowest(&s.rel_min) >= 0.8,
        "ideal, 50 answers: rel_min {:?}",
        s.rel_min
    );
    let paper = over_seeds(&["--preset", "paper"], 20);
    assert!(
        mean(&paper.m) < 0.5,
        "the paper's method is far slower: {:?}",
        paper.m
    );
}

#[test]
fn ten_percent_flipped_answers_do_not_derail_it() {
    let s = over_seeds(&["--teacher", "flip:0.1"], 50);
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
