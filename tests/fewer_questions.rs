//! The claims of "Asking fewer questions", through the real binary: with the defaults, the ideal
//! teacher gets m ≥ 0.90 after 20 answers (the paper's method: ≈ 0.34), and 10 % flipped answers
//! still give m ≥ 0.85 after 50 answers, over seeds 1..10; the paper preset is slower.

mod common;
use common::*;

fn mean_over_seeds(extra: &[&str], queries: usize) -> (f64, Vec<f64>) {
    let q = queries.to_string();
    let ms: Vec<f64> = (1..=10)
        .map(|seed| {
            let s = seed.to_string();
            let mut args = vec!["oracle", "--queries", &q, "--seed", &s];
            args.extend_from_slice(extra);
            final_m(&args)
        })
        .collect();
    (ms.iter().sum::<f64>() / ms.len() as f64, ms)
}

#[test]
fn twenty_answers_are_enough_for_a_consistent_person() {
    let (m, per_seed) = mean_over_seeds(&[], 20);
    assert!(
        m >= 0.90,
        "default, ideal, 20 answers: mean m = {m:.4} ({per_seed:?})"
    );
    let (paper, _) = mean_over_seeds(&["--preset", "paper"], 20);
    assert!(paper < 0.5, "the paper's method is far slower: {paper:.4}");
}

#[test]
fn ten_percent_flipped_answers_do_not_derail_it() {
    let (m, per_seed) = mean_over_seeds(&["--teacher", "flip:0.1"], 50);
    assert!(
        m >= 0.85,
        "default, flip:0.1, 50 answers: mean m = {m:.4} ({per_seed:?})"
    );
}
