//! The road world's promises, checked through the real binary and its journals: synthesized
//! queries never show a car with negative speed, cars overlapping at the start, or a car outside
//! the drawn pane; and the planner reaches the best of 64 random starts (plan-check).

mod common;
use common::*;
use drivepref::world::geometry::footprints_overlap;
use drivepref::world::limits::PANE_HALF_WIDTH;
use drivepref::world::{QUERY_DIM, QueryVars, World};

#[test]
fn synthesized_queries_are_plausible_in_every_journal() {
    let dir = temp_dir("road-journals");
    let world = World::road();
    let mut checked = 0;
    for seed in 1..=10 {
        let path = dir.join(format!("s{seed}.jsonl"));
        let p = path.display().to_string();
        let s = seed.to_string();
        let o = run(&["oracle", "--queries", "30", "--seed", &s, "--session", &p]);
        assert!(o.status.success(), "{}", stderr(&o));
        let text = std::fs::read_to_string(&path).expect("journal");
        let header: serde_json::Value =
            serde_json::from_str(text.lines().next().expect("header")).expect("json");
        assert_eq!(header["config"]["world"]["model"], "road");
        for line in text.lines().skip(1) {
            let ev: serde_json::Value = serde_json::from_str(line).expect("json");
            if ev["type"] != "query" {
                continue;
            }
            let vars: Vec<f64> = ev["vars"]
                .as_array()
                .expect("vars")
                .iter()
                .map(|v| v.as_f64().expect("number"))
                .collect();
            let values: [f64; QUERY_DIM] = vars.as_slice().try_into().expect("38 variables");
            let q = QueryVars { values };
            let [other, a, b] = q.rollouts(&world);
            let index = &ev["index"];
            for (name, states) in [("other", &other), ("A", &a), ("B", &b)] {
                for s in states {
                    assert!(
                        s[3] >= 0.0,
                        "seed {seed} query {index}: {name} has speed {}",
                        s[3]
                    );
                    assert!(
                        s[0].abs() <= PANE_HALF_WIDTH,
                        "seed {seed} query {index}: {name} at x = {} outside the pane",
                        s[0]
                    );
                }
            }
            assert!(
                !footprints_overlap(&a[0], &other[0]),
                "seed {seed} query {index}: the cars overlap at the start"
            );
            checked += 1;
        }
    }
    assert_eq!(checked, 300);
}

fn plan_check_within(world: &str) -> f64 {
    let o = run(&["plan-check", "--world", world]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    let last = out.lines().last().expect("a line");
    assert!(
        last.starts_with(&format!("plan-check: world={world} pairs=200 ")),
        "{last}"
    );
    last.split_whitespace()
        .find_map(|f| f.strip_prefix("within="))
        .and_then(|v| v.parse().ok())
        .expect("within=")
}

#[test]
fn the_planner_reaches_the_best_of_64_random_starts() {
    for world in ["road", "paper"] {
        let within = plan_check_within(world);
        assert!(within >= 0.99, "{world}: within = {within}");
    }
}

#[test]
fn overlapping_footprints_by_hand() {
    let up = std::f64::consts::FRAC_PI_2;
    assert!(footprints_overlap(
        &[0.0, 0.0, up, 0.5],
        &[0.0, 0.1, up, 0.5]
    ));
    assert!(!footprints_overlap(
        &[0.0, 0.0, up, 0.5],
        &[0.0, 0.16, up, 0.5]
    ));
    assert!(!footprints_overlap(
        &[0.0, 0.0, up, 0.5],
        &[0.08, 0.0, up, 0.5]
    ));
    assert!(footprints_overlap(
        &[0.0, 0.0, up, 0.5],
        &[0.07, 0.0, up, 0.5]
    ));
}
