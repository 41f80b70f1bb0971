//! The `drivepref oracle` command line, run as a user runs it.

mod common;
use common::*;

/// Drop the timing fields of an oracle's text output.
fn without_timings(s: &str) -> String {
    s.lines()
        .map(|l| {
            l.split_whitespace()
                .filter(|w| !w.contains("ms="))
                .collect::<Vec<_>>()
                .join(" ")
        })
        .collect::<Vec<_>>()
        .join("\n")
}

#[test]
fn prints_one_line_per_query_and_the_final_line() {
    let o = run(&["oracle", "--queries", "6", "--seed", "3"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 7, "{out}");
    for (k, l) in lines[..6].iter().enumerate() {
        assert!(l.starts_with(&format!("query {:>3}  m=", k + 1)), "{l}");
        assert!(l.contains("answer=A") || l.contains("answer=B"), "{l}");
    }
    let last = lines[6];
    let fields: Vec<&str> = last.split(' ').collect();
    assert_eq!(fields[0], "final:");
    assert_eq!(fields[1], "method=plausible");
    assert_eq!(fields[2], "queries=6");
    for (f, key) in fields[3..].iter().zip([
        "m=",
        "rel=",
        "rel_min=",
        "rel_prior=",
        "rel_prior_min=",
        "both_bad=",
        "median_ms=",
        "p95_ms=",
    ]) {
        let v = f.strip_prefix(key).expect(key);
        assert!(v.parse::<f64>().is_ok(), "{last}");
    }
    assert_eq!(fields.len(), 11, "{last}");
    assert!(fields[8].starts_with("both_bad=0."), "{last}");
    // The road world measures the relative reward after the last answer only.
    assert_eq!(measured_at(&out), vec![5], "{out}");
}

/// The query lines (0-based) of an oracle run's text output that carry the relative reward.
fn measured_at(out: &str) -> Vec<usize> {
    out.lines()
        .take_while(|l| l.starts_with("query"))
        .enumerate()
        .filter(|(_, l)| l.contains(" rel="))
        .map(|(k, _)| k)
        .collect()
}

#[test]
fn relative_every_measures_the_curve_and_the_paper_preset_every_10() {
    for (args, expected) in [
        (
            &["oracle", "--queries", "6", "--relative-every", "2"][..],
            vec![1, 3, 5],
        ),
        (
            &["oracle", "--queries", "12", "--preset", "paper"][..],
            vec![9, 11],
        ),
    ] {
        let o = run(args);
        assert!(o.status.success(), "{}", stderr(&o));
        let out = stdout(&o);
        assert_eq!(measured_at(&out), expected, "{out}");
    }
}

#[test]
fn same_seed_same_output_other_seed_other_output() {
    let args = [
        "oracle",
        "--queries",
        "8",
        "--seed",
        "11",
        "--method",
        "non-active",
    ];
    let a = without_timings(&stdout(&run(&args)));
    let b = without_timings(&stdout(&run(&args)));
    assert_eq!(a, b);
    let c = without_timings(&stdout(&run(&[
        "oracle",
        "--queries",
        "8",
        "--seed",
        "12",
        "--method",
        "non-active",
    ])));
    assert_ne!(a, c);
}

#[test]
fn json_lines_with_a_summary() {
    let o = run(&[
        "oracle",
        "--queries",
        "4",
        "--json",
        "--method",
        "non-synthesis",
        "--teacher",
        "flip:0.2",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let rows: Vec<serde_json::Value> = stdout(&o)
        .lines()
        .map(|l| serde_json::from_str(l).expect("json line"))
        .collect();
    assert_eq!(rows.len(), 5);
    for (k, r) in rows[..4].iter().enumerate() {
        assert_eq!(r["query"], k + 1);
        assert!(r["m"].is_f64() && r["ms"].is_f64());
        assert!(r["answer"] == "A" || r["answer"] == "B");
        // The road world's ten features (trailing exact zeros left out, never fewer than 5).
        let n = r["psi"].as_array().map_or(0, Vec::len);
        assert!((5..=10).contains(&n), "{r}");
    }
    assert!(
        rows[3]["relative_reward"].is_f64(),
        "measured after the last answer"
    );
    let s = &rows[4]["summary"];
    assert_eq!(s["method"], "non-synthesis");
    assert_eq!(s["queries"], 4);
    assert!(s["m"].is_f64() && s["median_ms"].is_f64() && s["p95_ms"].is_f64());
}

/// `--queries 0`: no question, the prior alone measured (what it drives before any answer); an
/// experiment refuses it.
#[test]
fn zero_queries_measure_the_prior_alone() {
    let o = run(&["oracle", "--queries", "0", "--seed", "3"]);
    assert!(o.status.success(), "{}", stderr(&o));
    let out = stdout(&o);
    let lines: Vec<&str> = out.lines().collect();
    assert_eq!(lines.len(), 1, "{out}");
    let fields: Vec<&str> = lines[0].split(' ').collect();
    assert_eq!(
        &fields[..3],
        ["final:", "method=plausible", "queries=0"],
        "{out}"
    );
    let keys: Vec<&str> = fields[3..]
        .iter()
        .map(|f| f.split('=').next().unwrap_or(""))
        .collect();
    // No query: no time per query and no share of bad questions.
    assert_eq!(
        keys,
        ["m", "rel", "rel_min", "rel_prior", "rel_prior_min"],
        "{out}"
    );
    let prior: f64 = fields[6]
        .strip_prefix("rel_prior=")
        .and_then(|v| v.parse().ok())
        .expect("rel_prior");
    // The prior's signs already drive better than the mean prior draw (docs/results.md).
    assert!(prior > 0.2 && prior < 0.95, "{out}");
    let e = run(&["experiment", "--queries", "0", "--runs", "1"]);
    assert_input_error(&e, &["--queries", "at least 1 query"]);
}

fn assert_input_error(o: &std::process::Output, parts: &[&str]) {
    assert_eq!(o.status.code(), Some(2), "stderr: {}", stderr(o));
    let err = stderr(o);
    assert_eq!(err.trim().lines().count(), 1, "one message: {err}");
    for p in parts {
        assert!(err.contains(p), "`{p}` in: {err}");
    }
    assert!(!err.contains("panicked"), "{err}");
    assert!(stdout(o).is_empty(), "no output on bad input");
}

#[test]
fn config_with_an_unknown_key() {
    let path = config_with("thin = 5", "thin = 5\nthinning = 4");
    let line = line_of(&path, "thinning");
    let o = run(&["oracle", "--config", path.to_str().expect("utf-8")]);
    assert_input_error(
        &o,
        &[
            path.to_str().expect("utf-8"),
            &format!(":{line}:"),
            "posterior.thinning",
        ],
    );
}

#[test]
fn config_with_a_wrong_type() {
    let path = config_with("dt = 0.2", "dt = \"fast\"");
    let line = line_of(&path, "dt = ");
    let o = run(&["oracle", "--config", path.to_str().expect("utf-8")]);
    assert_input_error(
        &o,
        &[
            path.to_str().expect("utf-8"),
            &format!(":{line}:"),
            "world.dt",
        ],
    );
}

#[test]
fn config_with_a_negative_sample_count() {
    let path = config_with("samples = 1000", "samples = -5");
    let line = line_of(&path, "samples = -5");
    let o = run(&["oracle", "--config", path.to_str().expect("utf-8")]);
    assert_input_error(
        &o,
        &[
            path.to_str().expect("utf-8"),
            &format!(":{line}:"),
            "posterior.samples",
        ],
    );
}

#[test]
fn config_with_an_out_of_range_value() {
    let path = config_with("thin = 5", "thin = 0");
    let line = line_of(&path, "thin = 0");
    let o = run(&["oracle", "--config", path.to_str().expect("utf-8")]);
    assert_input_error(
        &o,
        &[
            &format!(":{line}:"),
            "posterior.thin",
            "must be in [1, 1000], got 0",
        ],
    );
}

#[test]
fn missing_config_file() {
    let o = run(&["oracle", "--config", "/nonexistent/drivepref.toml"]);
    assert_input_error(&o, &["/nonexistent/drivepref.toml", "cannot read"]);
}

#[test]
fn malformed_w_true_and_teacher() {
    for (flag, value, says) in [
        ("--w-true", "1,2,3", "expected 10"),
        (
            "--w-true",
            "1,2,3,4,5",
            "needs 10 weights for world.model = \"road\"",
        ),
        ("--w-true", "0,0,x,0,1", "`x` is not a number"),
        ("--w-true", "0,0,0,0,0", "all be zero"),
        ("--teacher", "flip:1.5", "outside [0, 1]"),
        ("--teacher", "grumpy", "unknown teacher"),
        ("--teacher", "boltzmann:", "not a number"),
        ("--method", "passive", "unknown method"),
    ] {
        let o = run(&["oracle", flag, value]);
        assert_input_error(&o, &["command line", flag, says]);
    }
}

#[test]
fn negative_w_true_is_a_value_not_a_flag() {
    let o = run(&[
        "oracle",
        "--queries",
        "2",
        "--w-true",
        "-1,0,0,1,0,0,0,0,0,0",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    let o = run(&[
        "oracle",
        "--queries",
        "2",
        "--preset",
        "paper",
        "--w-true",
        "-1,0,0,1,0",
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
}

#[test]
fn answer_model_settings_that_do_not_fit_are_refused_with_line_and_key() {
    for (from, to, needle, key) in [
        (
            "lapse = 0.05",
            "lapse = 1.0",
            "lapse = 1.0",
            "posterior.lapse",
        ),
        (
            "update = \"logistic\"",
            "update = \"hinge\"",
            "tie_margin = 1.0",
            "posterior.tie_margin",
        ),
        (
            "acquisition = \"information\"",
            "acquisition = \"entropy\"",
            "acquisition = \"entropy\"",
            "synthesis.acquisition",
        ),
        (
            "stop_below_bits = 0.05",
            "stop_below_bits = -1.0",
            "stop_below_bits",
            "tui.stop_below_bits",
        ),
    ] {
        let path = config_with(from, to);
        let line = line_of(&path, needle);
        let o = run(&["oracle", "--config", path.to_str().expect("utf-8")]);
        assert_input_error(&o, &[&format!(":{line}:"), key]);
    }
    let o = run(&["oracle", "--preset", "fastest"]);
    assert_input_error(&o, &["--preset", "default or paper"]);
}

#[test]
fn acquisition_flag() {
    let o = run(&[
        "oracle",
        "--queries",
        "3",
        "--acquisition",
        "volume",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let o = run(&[
        "oracle",
        "--preset",
        "paper",
        "--acquisition",
        "information",
    ]);
    assert_input_error(&o, &["--acquisition", "logistic"]);
    let o = run(&["oracle", "--acquisition", "regret"]);
    assert_input_error(&o, &["--acquisition", "volume (eq. 9) or information"]);
}

#[test]
fn resume_refuses_flags_that_would_change_the_run() {
    let dir = temp_dir("resume-flags");
    let path = dir.join("s.jsonl");
    let p = path.to_str().expect("utf-8");
    for flags in [
        &["--seed", "3"][..],
        &["--teacher", "flip:0.1"],
        &["--queries", "5"],
        &["--method", "non-active"],
        &["--config", "/nonexistent"],
        &["--preset", "paper"],
        &["--likert"],
    ] {
        let mut args = vec!["oracle", "--resume", p];
        args.extend_from_slice(flags);
        let o = run(&args);
        assert_eq!(o.status.code(), Some(2), "{flags:?}");
        assert!(
            stderr(&o).contains("cannot be used with"),
            "{flags:?}: {}",
            stderr(&o)
        );
    }
}

/// `--method plausible`: never a question between two drives that both touch the other car or
/// leave the road (`both_bad=0.000`), where active synthesis asks some; `synthesis` names the
/// active method.
#[test]
fn the_plausible_method_asks_no_question_between_two_bad_drives() {
    let plausible = final_fields(&["oracle", "--queries", "12", "--method", "plausible"]);
    assert_eq!(plausible["both_bad"], 0.0);
    let out = run(&["oracle", "--queries", "3", "--method", "synthesis"]);
    assert!(out.status.success(), "{}", stderr(&out));
    assert!(stdout(&out).contains("method=active"), "{}", stdout(&out));
    let bad = run(&["oracle", "--method", "clever"]);
    assert_eq!(bad.status.code(), Some(2));
    assert!(stderr(&bad).contains("expected plausible, active (or synthesis)"));
}
