//! `drivepref experiment` end to end through the real binary: every output file, the t-test
//! recomputed from m.csv by hand, the SVGs parsed, Ctrl-C, and bad flags.

mod common;

use common::{run, stderr, stdout, temp_dir};
use std::collections::BTreeMap;
use std::path::Path;

/// `drivepref experiment ARGS --quiet --out OUT`.
fn experiment_into(out: &Path, args: &[&str]) -> std::process::Output {
    let mut all = vec!["experiment"];
    all.extend_from_slice(args);
    all.extend_from_slice(&["--quiet", "--out", out.to_str().expect("utf-8")]);
    run(&all)
}

/// (method, run) → m per query, read back from m.csv.
fn read_csv(path: &Path) -> BTreeMap<(String, usize), Vec<f64>> {
    let text = std::fs::read_to_string(path).expect("m.csv");
    let mut lines = text.lines();
    assert_eq!(
        lines.next(),
        Some("method,run,seed,query,m,setting,teacher,space,rel,rel_min,rel_prior,rel_prior_min")
    );
    let mut out: BTreeMap<(String, usize), Vec<f64>> = BTreeMap::new();
    for line in lines {
        let f: Vec<&str> = line.split(',').collect();
        assert_eq!(f.len(), 12, "{line}");
        let run: usize = f[1].parse().expect("run");
        let seed: u64 = f[2].parse().expect("seed");
        assert_eq!(
            seed,
            10 + run as u64 - 1,
            "run r uses seed S + r - 1: {line}"
        );
        let query: usize = f[3].parse().expect("query");
        let m: f64 = f[4].parse().expect("m");
        assert!((-1.0..=1.0).contains(&m));
        // Relative reward where measured: every 10th answer and the checkpoints (5 here).
        let measured = query.is_multiple_of(10) || query == 5;
        assert_eq!(!f[8].is_empty(), measured, "{line}");
        if measured {
            let (rel, min): (f64, f64) = (f[8].parse().expect("rel"), f[9].parse().expect("min"));
            assert!(min <= rel + 1e-12 && rel <= 1.0 + 1e-6, "{line}");
            // Against the prior: defined in the built-in scenarios, at most 1 (the truth).
            let (prior, prior_min): (f64, f64) = (
                f[10].parse().expect("rel_prior"),
                f[11].parse().expect("min"),
            );
            assert!(prior_min <= prior + 1e-12 && prior <= 1.0 + 1e-6, "{line}");
        } else {
            assert!(f[10].is_empty() && f[11].is_empty(), "{line}");
        }
        let v = out.entry((f[0].to_string(), run)).or_default();
        assert_eq!(query, v.len() + 1, "queries in order: {line}");
        v.push(m);
    }
    out
}

fn svg_texts(path: &Path) -> (Vec<String>, usize) {
    let text = std::fs::read_to_string(path).expect("svg");
    let doc = roxmltree::Document::parse(&text).expect("valid XML");
    assert_eq!(doc.root_element().tag_name().name(), "svg");
    let texts = doc
        .descendants()
        .filter(|n| n.tag_name().name() == "text")
        .filter_map(|n| n.text().map(|t| t.trim().to_string()))
        .collect();
    let lines = doc
        .descendants()
        .filter(|n| n.tag_name().name() == "polyline")
        .count();
    (texts, lines)
}

#[test]
fn tiny_experiment_writes_every_file_and_its_t_test_is_right() {
    let dir = temp_dir("experiment");
    let out = dir.join("results");
    let o = experiment_into(
        &out,
        &[
            "--methods",
            "active,non-active",
            "--runs",
            "2",
            "--queries",
            "10",
            "--seed",
            "10",
            "--checkpoints",
            "5",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    for f in ["m.csv", "summary.md", "convergence.svg", "weights.svg"] {
        assert!(stdout(&o).contains(&format!("wrote {}", out.join(f).display())));
    }

    // m.csv: 2 methods × 2 runs × 10 queries.
    let m = read_csv(&out.join("m.csv"));
    let keys: Vec<_> = m.keys().cloned().collect();
    let want: Vec<(String, usize)> = ["active", "non-active"]
        .iter()
        .flat_map(|meth| (1..=2).map(move |r| (meth.to_string(), r)))
        .collect();
    assert_eq!(keys, want);
    assert!(m.values().all(|v| v.len() == 10));

    // The paired t-test of summary.md, recomputed by hand from m.csv over (run, query) pairs.
    let d: Vec<f64> = (1..=2)
        .flat_map(|r| {
            let a = &m[&("active".to_string(), r)];
            let b = &m[&("non-active".to_string(), r)];
            a.iter().zip(b).map(|(x, y)| x - y).collect::<Vec<_>>()
        })
        .collect();
    let n = d.len() as f64;
    let mean = d.iter().sum::<f64>() / n;
    let sd = (d.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    let t = mean / (sd / n.sqrt());
    let summary = std::fs::read_to_string(out.join("summary.md")).expect("summary.md");
    let row = summary
        .lines()
        .find(|l| l.starts_with("| active vs non-active |"))
        .unwrap_or_else(|| panic!("t-test row in\n{summary}"));
    let cells: Vec<&str> = row.split('|').map(str::trim).collect();
    assert_eq!(cells[2], "20", "{row}");
    let printed_t: f64 = cells[4]
        .strip_prefix("t(19) = ")
        .unwrap_or_else(|| panic!("t(19) in {row}"))
        .parse()
        .expect("t");
    // m.csv keeps 6 decimals, so allow for its rounding.
    assert!(
        (printed_t - t).abs() < 1e-3 * t.abs().max(1.0),
        "{printed_t} vs {t}"
    );
    let printed_mean: f64 = cells[3].parse().expect("mean Δm");
    assert!(
        (printed_mean - mean).abs() < 1e-4,
        "{printed_mean} vs {mean}"
    );
    assert!(summary.contains("Bonferroni"));
    assert!(
        summary.contains("| 5 | 10 |"),
        "checkpoints 5 and the last:\n{summary}"
    );
    assert!(summary.contains("the machine has"));
    assert!(summary.contains("| paper | ideal | active | 2 | 0.0 % |"));
    // The 95 % confidence interval of m after 10 answers over the 2 runs, by hand from m.csv:
    // mean ± t_{0.975, 1}·sd/√2, t_{0.975, 1} = tan(0.475π) = 12.7062 (Cauchy).
    let last: Vec<f64> = (1..=2).map(|r| m[&("active".to_string(), r)][9]).collect();
    let mean10 = (last[0] + last[1]) / 2.0;
    let sd10 = ((last[0] - mean10).powi(2) + (last[1] - mean10).powi(2)).sqrt();
    let h = (0.475 * std::f64::consts::PI).tan() * sd10 / 2f64.sqrt();
    let cell = format!(
        "{mean10:.3} ± {sd10:.3} [{:.3}, {:.3}]",
        mean10 - h,
        mean10 + h
    );
    let active_row = summary
        .lines()
        .find(|l| l.starts_with("| paper | ideal | active | 2 |"))
        .expect("the active row");
    assert!(active_row.contains(&cell), "{cell} in {active_row}");
    assert!(
        summary.contains("## Relative reward after 5 and 10 answers"),
        "{summary}"
    );

    // The figures: valid SVG, axes labelled, one line and one legend entry per method.
    let (texts, lines) = svg_texts(&out.join("convergence.svg"));
    for want in [
        "queries answered",
        "m (eq. 18)",
        "active (2 runs)",
        "non-active (2 runs)",
        "m after 10 queries",
        "relative reward",
    ] {
        assert!(texts.iter().any(|t| t == want), "{want} in {texts:?}");
    }
    assert!(lines >= 2, "{lines} polylines");
    let (texts, _) = svg_texts(&out.join("weights.svg"));
    for want in [
        "road boundary",
        "lanes",
        "speed",
        "heading",
        "collision",
        "w_true",
        "before (prior)",
        "after",
        "density",
    ] {
        assert!(texts.iter().any(|t| t == want), "{want} in {texts:?}");
    }
}

#[test]
fn abstract_queries_add_feature_space_arms() {
    let out = temp_dir("experiment-abstract").join("r");
    let o = experiment_into(
        &out,
        &[
            "--methods",
            "active,non-synthesis",
            "--runs",
            "1",
            "--queries",
            "5",
            "--abstract",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let csv = std::fs::read_to_string(out.join("m.csv")).expect("m.csv");
    let space = |l: &str| l.split(',').nth(7).unwrap_or("").to_string();
    assert_eq!(csv.lines().filter(|l| space(l) == "features").count(), 10);
    assert_eq!(
        csv.lines().filter(|l| space(l) == "trajectories").count(),
        10
    );
    let (texts, _) = svg_texts(&out.join("convergence.svg"));
    assert!(texts.iter().any(|t| t == "active-phi"), "{texts:?}");
    assert!(texts.iter().any(|t| t.contains("lighter: feature-space")));
}

#[test]
fn ctrl_c_keeps_the_finished_runs() {
    let out = temp_dir("experiment-ctrlc").join("r");
    let child = std::process::Command::new(common::bin())
        .args([
            "experiment",
            "--methods",
            "active",
            "--runs",
            "40",
            "--queries",
            "60",
            "--jobs",
            "1",
            "--quiet",
            "--out",
            out.to_str().expect("utf-8"),
        ])
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("spawn");
    // Let a few runs finish (each takes a fraction of a second on an idle machine, the 40 about
    // 12 s; 2.5 s was too short on a machine busy with other tests), then interrupt.
    std::thread::sleep(std::time::Duration::from_millis(5000));
    let status = std::process::Command::new("kill")
        .args(["-INT", &child.id().to_string()])
        .status()
        .expect("kill");
    assert!(status.success());
    let o = child.wait_with_output().expect("wait");
    assert_eq!(o.status.code(), Some(130), "{}", stderr(&o));
    let m = std::fs::read_to_string(out.join("m.csv")).expect("m.csv");
    let rows = m.lines().count() - 1;
    assert!(
        rows > 0 && rows.is_multiple_of(60),
        "whole runs only: {rows} rows"
    );
    assert!(rows < 40 * 60, "it stopped early");
    let summary = std::fs::read_to_string(out.join("summary.md")).expect("summary.md");
    assert!(summary.contains("Stopped early"), "{summary}");
}

#[test]
fn bad_flags_are_exit_2() {
    for (args, needle) in [
        (vec!["--methods", "active,best"], "--methods"),
        (vec!["--runs", "0"], "--runs"),
        (vec!["--teacher", "flip:3"], "--teacher"),
        (vec!["--checkpoints", "10,x"], "--checkpoints"),
        (vec!["--jobs", "10000"], "per core"),
        (vec!["--teacher", "persona:brave"], "unknown persona"),
    ] {
        let mut all = vec!["experiment", "--quiet", "--out", "/nonexistent/never"];
        all.extend(args);
        let o = run(&all);
        assert_eq!(o.status.code(), Some(2), "{all:?}: {}", stderr(&o));
        assert!(stderr(&o).contains(needle), "{all:?}: {}", stderr(&o));
    }
}

#[test]
fn presets_and_teachers_form_groups() {
    let out = temp_dir("experiment-groups").join("r");
    let o = experiment_into(
        &out,
        &[
            "--methods",
            "active",
            "--presets",
            "default,paper",
            "--teacher",
            "ideal,flip:0.2",
            "--runs",
            "1",
            "--queries",
            "5",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let csv = std::fs::read_to_string(out.join("m.csv")).expect("m.csv");
    for group in [
        ",default,ideal,",
        ",default,flip:0.2,",
        ",paper,ideal,",
        ",paper,flip:0.2,",
    ] {
        assert_eq!(
            csv.lines().filter(|l| l.contains(group)).count(),
            5,
            "{group}"
        );
    }
    let summary = std::fs::read_to_string(out.join("summary.md")).expect("summary.md");
    assert!(
        summary.contains("| default | flip:0.2 | active | 1 |"),
        "{summary}"
    );
    assert!(summary.contains("worst fall after 5"), "{summary}");
    let bad = run(&["experiment", "--presets", "fastest", "--quiet"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(
        stderr(&bad).contains("neither a preset"),
        "{}",
        stderr(&bad)
    );
}

/// `summary.md` counts, per arm, the questions between two bad drives as the personas see them
/// and as a person sees them (bad, or with the picture's warning): in the road world the
/// plausible method asks neither, active synthesis some, and every bad pair is a warned pair too.
/// (`--preset paper`, the experiment's default, asks as releases before journal format 10 did.)
#[test]
fn the_summary_counts_questions_between_bad_and_warned_drives() {
    let dir = temp_dir("experiment-warned");
    let out = dir.join("results");
    let o = experiment_into(
        &out,
        &[
            "--presets",
            "default",
            "--methods",
            "active,plausible",
            "--runs",
            "2",
            "--queries",
            "10",
            "--checkpoints",
            "5",
        ],
    );
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let summary = std::fs::read_to_string(out.join("summary.md")).expect("summary.md");
    assert!(
        summary.contains("| arm | both bad | both bad or warned |"),
        "{summary}"
    );
    let shares = |arm: &str| -> (f64, f64) {
        let line = summary
            .lines()
            .find(|l| l.starts_with(&format!("| {arm} |")) && l.matches('|').count() == 4)
            .unwrap_or_else(|| panic!("no row for {arm}: {summary}"));
        let cells: Vec<f64> = line
            .split('|')
            .filter_map(|c| c.trim().parse().ok())
            .collect();
        (cells[0], cells[1])
    };
    assert_eq!(shares("plausible"), (0.0, 0.0));
    let (bad, warned) = shares("active");
    assert!(warned > 0.0 && warned >= bad, "active: {bad} {warned}");
}
