//! Inputs a tester would throw at every command (issue 13): each class gets a clear one-line
//! error (exit 2) or a correct result, within 10 s, and never a panic, an abort or a hang; a
//! tampered journal fails `replay --verify` with exit 1 and a line naming the first mismatch.

mod common;
use common::*;

/// The command finishes within 10 s with `code`, and its stderr is one line holding `needle`.
fn refused(args: &[&str], code: i32, needle: &str) {
    let (got, err) = run_within(args).unwrap_or_else(|| panic!("{args:?} hung past 10 s"));
    assert_eq!(got, Some(code), "{args:?}: {err}");
    assert_eq!(
        err.trim_end().lines().count(),
        1,
        "{args:?}: one line: {err}"
    );
    assert!(err.contains(needle), "{args:?}: `{needle}` in {err}");
}

/// A config file with `key = value` set in its `[section]`.
fn config(section: &str, key: &str, value: &str) -> String {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/config.toml"))
        .expect("config.toml");
    let mut out = String::new();
    let mut in_section = false;
    let mut done = false;
    for line in text.lines() {
        if line.starts_with('[') {
            in_section = line.trim() == format!("[{section}]");
        }
        if in_section && !done && line.split('=').next().map(str::trim) == Some(key) {
            out.push_str(&format!("{key} = {value}\n"));
            done = true;
        } else {
            out.push_str(line);
            out.push('\n');
        }
    }
    assert!(done, "config.toml has {section}.{key}");
    let path = temp_dir("hostile-config").join("c.toml");
    std::fs::write(&path, out).expect("write");
    path.display().to_string()
}

#[test]
fn out_of_range_settings_are_refused_with_file_line_and_key() {
    for (section, key, value) in [
        ("posterior", "samples", "9223372036854775807"),
        ("posterior", "samples", "99999999999999"),
        ("posterior", "burn_in", "99999999999999"),
        ("posterior", "thin", "99999999999999"),
        ("posterior", "tie_margin", "360"),
        ("synthesis", "candidates", "99999999999999"),
        ("world", "friction", "1e20"),
        ("world", "dt", "9.2e18"),
        ("world", "dt", "1e308"),
        ("world", "roughness", "\"cubed\""),
        ("world", "keep_on_road", "\"yes\""),
        ("world", "shape_signs", "\"yes\""),
        ("world", "keep_body_on_road", "1"),
        ("world", "clear_margin", "0.5"),
        ("world", "clear_margin", "-0.01"),
        ("world", "clear_ahead", "3"),
        ("world", "features_ahead", "-1"),
        ("world", "prior_signs", "[-1, 0, 0, 1, -1]"),
        ("world", "prior_signs", "[-1, 0, 0, 1, -1, 0, 0, 0, 0, 2]"),
        ("world", "prior_signs", "[\"-\"]"),
        ("oracle", "queries", "99999999999999"),
        ("oracle", "relative_every", "99999999999999"),
        ("oracle", "relative_every", "-1"),
    ] {
        let cfg = config(section, key, value);
        refused(
            &["oracle", "--config", &cfg, "--queries", "2"],
            2,
            &format!("{section}.{key}"),
        );
        refused(&["oracle", "--config", &cfg, "--queries", "2"], 2, ":");
    }
    // Flags: the same ranges, named by the flag.
    for q in ["18446744073709551615", "99999999999999"] {
        refused(&["oracle", "--queries", q], 2, "--queries");
        refused(
            &["experiment", "--queries", q, "--runs", "1"],
            2,
            "--queries",
        );
    }
    refused(&["experiment", "--runs", "1000000000"], 2, "--runs");
}

#[test]
fn huge_weights_are_normalised_not_lost() {
    let out = run(&[
        "oracle",
        "--preset",
        "paper",
        "--w-true",
        "1e300,0,0,1e300,0",
        "--queries",
        "3",
        "--json",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let last = stdout(&out).lines().last().unwrap_or("").to_string();
    let v: serde_json::Value = serde_json::from_str(&last).expect("json");
    let m = v["summary"]["m"].as_f64().expect("m");
    assert!(m != 0.0, "w_true survived normalisation: m = {m}");
}

#[test]
fn a_scenario_with_an_absurd_speed_is_refused() {
    let dir = temp_dir("hostile-scenario");
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/brake-ahead.toml"
    ))
    .expect("scenario");
    std::fs::write(
        dir.join("fast.toml"),
        text.replacen("speed = 0.7", "speed = 1e300", 1),
    )
    .expect("write");
    refused(
        &["run", "--scenarios", dir.to_str().expect("utf-8")],
        2,
        "human.speed",
    );
}

/// A scenario file where a directory of them is asked for: said so, not "Not a directory".
#[test]
fn a_scenario_file_for_the_scenario_directory_is_refused_by_name() {
    let file = concat!(env!("CARGO_MANIFEST_DIR"), "/scenarios/brake-ahead.toml");
    refused(
        &["run", "--scenarios", file],
        2,
        "is a file: --scenarios takes a directory",
    );
}

/// A 4-answer oracle journal with a Likert phase (all event kinds but undo), and one with an
/// undo.
fn journals(dir: &std::path::Path) -> (String, String) {
    let path = dir.join("j.jsonl");
    likert_oracle_journal(&path, &[]);
    let j = path.display().to_string();
    let verify = run(&["replay", "--verify", &j]);
    assert!(verify.status.success(), "{}", stdout(&verify));
    // An undo: a run session's events written by hand from this one (answer 4 undone).
    let text = std::fs::read_to_string(&j).expect("journal");
    let mut lines: Vec<String> = Vec::new();
    for l in text.lines() {
        lines.push(l.to_string());
        if l.contains(r#""type":"answer""#) && l.contains(r#""index":4"#) {
            lines.push(r#"{"type":"undo","index":4}"#.to_string());
            break;
        }
    }
    let u = dir.join("u.jsonl").display().to_string();
    std::fs::write(&u, lines.join("\n") + "\n").expect("write");
    let verify = run(&["replay", "--verify", &u]);
    assert!(verify.status.success(), "{}", stdout(&verify));
    (j, u)
}

/// `text` with `edit` applied to its lines, written to a new file.
fn edited(
    dir: &std::path::Path,
    name: &str,
    text: &str,
    edit: impl Fn(&mut Vec<String>),
) -> String {
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    edit(&mut lines);
    let path = dir.join(name);
    std::fs::write(&path, lines.join("\n") + "\n").expect("write");
    path.display().to_string()
}

fn index_of(lines: &[String], kind: &str, nth: usize) -> usize {
    lines
        .iter()
        .enumerate()
        .filter(|(_, l)| l.contains(&format!(r#""type":"{kind}""#)))
        .nth(nth)
        .map(|(i, _)| i)
        .unwrap_or_else(|| panic!("no {kind} #{nth}"))
}

fn set(line: &str, key: &str, value: serde_json::Value) -> String {
    let mut v: serde_json::Value = serde_json::from_str(line).expect("json");
    v[key] = value;
    v.to_string()
}

#[test]
fn tampered_journals_fail_verify_naming_the_first_mismatch() {
    let dir = temp_dir("hostile-journal");
    let (j, u) = journals(&dir);
    let text = std::fs::read_to_string(&j).expect("journal");
    let undo_text = std::fs::read_to_string(&u).expect("journal");
    type Edit = Box<dyn Fn(&mut Vec<String>)>;
    let cases: Vec<(&str, &str, Edit)> = vec![
        (
            "a query line deleted",
            "answer without a shown query",
            Box::new(|l| {
                let i = index_of(l, "query", 1);
                l.remove(i);
            }),
        ),
        (
            "indexes renumbered",
            "query 3 shown after 1 answers",
            Box::new(|l| {
                let i = index_of(l, "query", 1);
                l[i] = set(&l[i], "index", 3.into());
            }),
        ),
        (
            "an answer index gapped",
            "answer 5 after 1 answers",
            Box::new(|l| {
                let i = index_of(l, "answer", 1);
                l[i] = set(&l[i], "index", 5.into());
            }),
        ),
        (
            "an answer to a query never shown",
            "answer without a shown query",
            Box::new(|l| {
                let i = index_of(l, "answer", 1);
                let again = l[i].clone();
                l.insert(i + 1, again);
            }),
        ),
        (
            "a tampered probability",
            "answer 2: the probability differs",
            Box::new(|l| {
                let i = index_of(l, "answer", 1);
                l[i] = set(&l[i], "probability", 0.123.into());
            }),
        ),
        (
            "a tampered generator",
            "query 2: generator",
            Box::new(|l| {
                let i = index_of(l, "query", 1);
                l[i] = set(&l[i], "generator", "non-active".into());
            }),
        ),
        (
            "a tampered posterior mean",
            "answer 1: the posterior mean differs",
            Box::new(|l| {
                let i = index_of(l, "answer", 0);
                let mut v: serde_json::Value = serde_json::from_str(&l[i]).expect("json");
                v["posterior_mean"][0] = 0.5.into();
                l[i] = v.to_string();
            }),
        ),
        (
            "a question after the ratings began",
            "query 4 shown after 4 answers",
            Box::new(|l| {
                let q = l[index_of(l, "query", 3)].clone();
                let i = index_of(l, "likert", 0);
                l.insert(i, q);
            }),
        ),
        (
            "a rating's condition swapped",
            "Likert rating 1 is of",
            Box::new(|l| {
                let i = index_of(l, "likert", 0);
                let v: serde_json::Value = serde_json::from_str(&l[i]).expect("json");
                let other = if v["condition"] == "w*" { "w2" } else { "w*" };
                l[i] = set(&l[i], "condition", other.into());
            }),
        ),
    ];
    for rating in [0, 8, 255] {
        let path = edited(&dir, &format!("r{rating}.jsonl"), &text, |l| {
            let i = index_of(l, "likert", 2);
            l[i] = set(&l[i], "rating", rating.into());
        });
        let out = run(&["replay", "--verify", &path]);
        assert_eq!(
            out.status.code(),
            Some(1),
            "rating {rating}: {}",
            stdout(&out)
        );
        assert!(
            stdout(&out).contains(&format!(
                "Likert rating 3 is {rating}, outside the scale 1-7"
            )),
            "{}",
            stdout(&out)
        );
        // export refuses it too, rather than averaging it into the 1-7 scale.
        let export = run(&["export", &path]);
        assert_eq!(export.status.code(), Some(2), "{}", stdout(&export));
        assert!(stderr(&export).contains("outside the scale"));
    }
    for (what, needle, edit) in cases {
        let path = edited(&dir, "t.jsonl", &text, edit);
        let out = run(&["replay", "--verify", &path]);
        assert_eq!(out.status.code(), Some(1), "{what}: {}", stdout(&out));
        let first = stdout(&out).lines().next().unwrap_or("").to_string();
        assert!(first.starts_with("mismatch: "), "{what}: {first}");
        assert!(first.contains(needle), "{what}: `{needle}` in {first}");
    }
    // A header whose config is out of range is refused by every command that reads it.
    let path = edited(&dir, "h.jsonl", &text, |l| {
        let mut v: serde_json::Value = serde_json::from_str(&l[0]).expect("json");
        v["config"]["posterior"]["samples"] = 99_999_999_999_999u64.into();
        l[0] = v.to_string();
    });
    for args in [
        vec!["replay", "--verify", path.as_str()],
        vec!["export", path.as_str()],
        vec!["oracle", "--resume", path.as_str()],
    ] {
        refused(&args, 2, "posterior.samples");
    }
    // An undo that names an answer other than the last.
    let path = edited(&dir, "w.jsonl", &undo_text, |l| {
        let i = index_of(l, "undo", 0);
        l[i] = r#"{"type":"undo","index":2}"#.to_string();
    });
    let out = run(&["replay", "--verify", &path]);
    assert_eq!(out.status.code(), Some(1));
    assert!(
        stdout(&out).contains("undo of answer 2 with 4 given"),
        "{}",
        stdout(&out)
    );
}

#[test]
fn torn_lines_and_an_unterminated_header_lose_nothing() {
    let dir = temp_dir("hostile-torn");
    let (j, _) = journals(&dir);
    let text = std::fs::read_to_string(&j).expect("journal");
    // A torn last line that ends inside a multi-byte UTF-8 character (half of "é").
    let mut torn = text.as_bytes().to_vec();
    torn.extend_from_slice(b"{\"type\":\"phase\",\"phase\":\"caf\xc3");
    let tp = dir.join("torn.jsonl");
    std::fs::write(&tp, &torn).expect("write");
    let out = run(&["replay", "--verify", tp.to_str().expect("utf-8")]);
    assert!(out.status.success(), "{}{}", stdout(&out), stderr(&out));
    assert!(stderr(&out).contains("torn last line"), "{}", stderr(&out));
    // A header whole but without its newline: resume ends the line first, so the journal stays
    // readable and holds the whole run.
    let header = text.lines().next().expect("header");
    let hp = dir.join("header.jsonl");
    std::fs::write(&hp, header).expect("write");
    let hs = hp.to_str().expect("utf-8");
    let out = run(&["oracle", "--resume", hs]);
    assert!(out.status.success(), "{}", stderr(&out));
    let verify = run(&["replay", "--verify", hs]);
    assert!(
        verify.status.success(),
        "{}{}",
        stdout(&verify),
        stderr(&verify)
    );
    let resumed = std::fs::read_to_string(&hp).expect("journal");
    assert!(resumed.starts_with(&format!("{header}\n{{")), "{resumed}");
}

/// A format-2 journal (no `item`, no recorded scenarios) whose old resume began the ratings
/// again, or went back to the questions after `f`, still reads, verifies and exports: the
/// abandoned ratings are void. A recorded scenario out of range is refused like a file's.
#[test]
fn older_journals_read_and_recorded_scenarios_are_checked() {
    let dir = temp_dir("hostile-format2");
    // The road world of format 2 is today's `road-6`: a journal of it, rewritten as format 2.
    let j = dir.join("j.jsonl");
    likert_oracle_journal(&j, &["--preset", "road-6"]);
    let text = std::fs::read_to_string(&j).expect("journal");
    let old: Vec<String> = text
        .lines()
        .map(|l| {
            let mut v: serde_json::Value = serde_json::from_str(l).expect("json");
            if let Some(o) = v.as_object_mut() {
                o.remove("item");
                o.remove("scenarios");
                if o.get("type").and_then(|t| t.as_str()) == Some("header") {
                    as_format_2(o);
                }
            }
            v.to_string()
        })
        .collect();
    let phase = old
        .iter()
        .position(|l| l.contains(r#""type":"phase""#))
        .expect("phase");
    // The old resume's restart: the phase and two ratings, then the phase again and all of them.
    let mut restarted: Vec<String> = old[..phase + 3].to_vec();
    restarted.extend(old[phase..].iter().cloned());
    let path = dir.join("restarted.jsonl");
    std::fs::write(&path, restarted.join("\n") + "\n").expect("write");
    let p = path.to_str().expect("utf-8");
    let verify = run(&["replay", "--verify", p]);
    assert!(
        verify.status.success(),
        "{}{}",
        stdout(&verify),
        stderr(&verify)
    );
    let export = run(&["export", p, "--format", "json"]);
    let e: serde_json::Value = serde_json::from_str(&stdout(&export)).expect("json");
    let counted: u64 = e["likert"]
        .as_array()
        .expect("likert")
        .iter()
        .filter_map(|c| c["ratings"].as_u64())
        .sum();
    let rated = old
        .iter()
        .filter(|l| l.contains(r#""type":"likert""#))
        .count();
    assert_eq!(
        counted as usize, rated,
        "the restarted phase's ratings only"
    );

    // A recorded scenario with an absurd speed: refused, never planned.
    let path = edited(&dir, "s.jsonl", &text, |l| {
        let i = index_of(l, "phase", 0);
        let mut v: serde_json::Value = serde_json::from_str(&l[i]).expect("json");
        v["scenarios"][0]["scenario"]["human_start"][3] = 1e300.into();
        l[i] = v.to_string();
    });
    let (code, _) = run_within(&["replay", "--verify", &path]).expect("finishes");
    assert_eq!(code, Some(1));
    let out = run(&["replay", "--verify", &path]);
    assert!(stdout(&out).contains("human.speed"), "{}", stdout(&out));
    refused(&["export", &path], 2, "human.speed");
}
