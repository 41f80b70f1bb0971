//! Simulated people who judge the picture, through the real binary: after 20 answers in the road
//! world, the first three personas rate the learned reward's trajectories above the
//! perturbations' (the paper's Sec. VII result), and each one's learned reward, driven by
//! `plan_drive`, keeps its hard rules in every scenario; the whole cast is listed and runs as arms. (docs/results.md's table holds the 10-run figures.)

mod common;
use common::*;

#[test]
fn personas_rate_the_learned_reward_best() {
    let dir = temp_dir("personas");
    let out = run(&[
        "experiment",
        "--presets",
        "default",
        "--teacher",
        "persona:cautious,persona:sporty,persona:lane-keeper",
        "--methods",
        "active",
        // Five runs: with three, the lane-keeper's ANOVA p was 0.005 in format 6 and 0.05 in
        // format 7, whose perturbed drives also keep the body on the road (so they are rated
        // higher); the ten runs of docs/results.md give p < 1e-11.
        "--runs",
        "5",
        "--queries",
        "20",
        "--checkpoints",
        "20",
        "--likert",
        "--quiet",
        "--out",
        dir.to_str().expect("utf-8"),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let summary = std::fs::read_to_string(dir.join("summary.md")).expect("summary.md");
    let csv = std::fs::read_to_string(dir.join("likert.csv")).expect("likert.csv");
    for persona in ["cautious", "sporty", "lane-keeper"] {
        let teacher = format!("persona:{persona}");
        let ratings = |condition: &str| -> Vec<f64> {
            csv.lines()
                .filter(|l| l.contains(&format!(",{teacher},")))
                .filter(|l| l.split(',').nth(6) == Some(condition))
                .filter_map(|l| l.split(',').nth(7)?.parse().ok())
                .collect()
        };
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len().max(1) as f64;
        let (learned, slight, large) = (ratings("w*"), ratings("w1"), ratings("w2"));
        assert_eq!(learned.len(), 50, "{persona}: 5 runs × 10 scenarios");
        assert!(
            mean(&learned) > mean(&slight) && mean(&learned) > mean(&large),
            "{persona}: w* {} w1 {} w2 {}",
            mean(&learned),
            mean(&slight),
            mean(&large)
        );
        let likert = summary
            .split("## Likert phase")
            .nth(1)
            .expect("a Likert section");
        let row = likert
            .lines()
            .find(|l| l.starts_with("| active") && l.contains(&teacher))
            .expect("a Likert row");
        let header: Vec<&str> = likert
            .lines()
            .find(|l| l.starts_with("| arm"))
            .expect("the Likert table's header")
            .split('|')
            .map(str::trim)
            .collect();
        let column = |name: &str| {
            header
                .iter()
                .position(|h| *h == name)
                .unwrap_or_else(|| panic!("a column {name}: {header:?}"))
        };
        let cells: Vec<&str> = row.split('|').map(str::trim).collect();
        let p: f64 = cells[column("p")]
            .trim_start_matches("< ")
            .parse()
            .expect("p");
        assert!(p < 0.01, "{persona}: {row}");
        assert!(
            cells[column("w* breaking a hard rule")].starts_with("0 of 50"),
            "{persona}: {row}"
        );
        // w* − w1 over the runs: a mean and its interval.
        let over: Vec<f64> = cells[column("w* − w1")]
            .split(|c: char| c == '[' || c == ']' || c == ',' || c.is_whitespace())
            .filter_map(|x| x.parse().ok())
            .collect();
        assert!(
            over.len() == 3 && over[1] <= over[0] && over[0] <= over[2],
            "{persona}: {row}"
        );
    }
}

/// `drivepref personas`: one line per persona, its name (a teacher `oracle` takes) and its rule;
/// `experiment --teacher personas` runs each as an arm.
#[test]
fn the_cast_is_listed_and_runs_as_arms() {
    let out = run(&["personas"]);
    assert!(out.status.success(), "{}", stderr(&out));
    let text = stdout(&out);
    let names: Vec<&str> = text
        .lines()
        .map(|l| l.split_whitespace().next().unwrap_or(""))
        .collect();
    assert!(names.len() >= 8, "{text}");
    for (name, line) in names.iter().zip(text.lines()) {
        assert!(name.starts_with("persona:"), "{line}");
        assert!(line.contains("never touches the other car"), "{line}");
        let o = run(&["oracle", "--queries", "2", "--teacher", name]);
        assert!(o.status.success(), "{name}: {}", stderr(&o));
    }
    let dir = temp_dir("cast");
    let out = run(&[
        "experiment",
        "--presets",
        "default",
        "--teacher",
        "personas",
        "--methods",
        "active",
        "--runs",
        "1",
        "--queries",
        "2",
        "--checkpoints",
        "2",
        "--quiet",
        "--out",
        dir.to_str().expect("utf-8"),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let summary = std::fs::read_to_string(dir.join("summary.md")).expect("summary.md");
    for name in &names {
        assert!(
            summary.contains(&format!("| default | {name} | active |")),
            "{name}"
        );
    }
}

/// `--best-reward` searches beside the ceilings it is measured against: alone it is refused,
/// with the flag it needs named, and nothing is printed to stdout.
#[test]
fn the_best_reward_needs_the_ceilings() {
    let out = run(&["personas", "--best-reward"]);
    assert_eq!(out.status.code(), Some(2), "{}", stderr(&out));
    assert!(stderr(&out).contains("--ceiling"), "{}", stderr(&out));
    assert!(stdout(&out).is_empty(), "{}", stdout(&out));
}
