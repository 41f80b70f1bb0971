//! The paper's simulation result (Sec. VI, H1), reproduced through the real binary:
//! for seeds 1..5, active synthesis reaches a mean m ≥ 0.85 after 200 answers (the original
//! code: 0.856) and the non-active baseline stays at least 0.10 lower (the original: 0.697).

mod common;
use common::*;

fn final_m_of(method: &str, seed: u64) -> f64 {
    final_m(&[
        "oracle",
        "--preset",
        "paper",
        "--method",
        method,
        "--seed",
        &seed.to_string(),
    ])
}

#[test]
fn active_beats_non_active_as_in_the_paper() {
    let seeds = 1..=5u64;
    let active: Vec<f64> = seeds.clone().map(|s| final_m_of("active", s)).collect();
    let non_active: Vec<f64> = seeds.map(|s| final_m_of("non-active", s)).collect();
    let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
    let (a, n) = (mean(&active), mean(&non_active));
    eprintln!("active {active:?} mean {a:.4}; non-active {non_active:?} mean {n:.4}");
    assert!(a >= 0.85, "active mean m {a:.4} < 0.85: {active:?}");
    assert!(
        a - n >= 0.10,
        "active {a:.4} vs non-active {n:.4}: gap < 0.10"
    );
}
