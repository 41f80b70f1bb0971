//! Issue 22, items 5–9: `export` and `replay --verify` read a journal the same way (13 edits of
//! the Likert phase each fail verify with exit 1 and export with exit 2; both agree on every
//! journal of the corpus), a session of skips exports nothing, a resumed run's timings are never
//! NaN, old formats read with the defaults of their day, recorded Likert weights are
//! range-checked, relative reward stays in [0, 1] or is undefined, and scenario controls, weight
//! files and export schemas are checked as strictly as config files.

mod common;
use common::*;
use std::path::Path;

/// The command finishes within 10 s with `code`, and its stderr is one line holding `needle`.
fn refused(args: &[&str], code: i32, needle: &str) {
    let (got, err) = run_within(args).unwrap_or_else(|| panic!("{args:?} hung past 10 s"));
    assert_eq!(got, Some(code), "{args:?}: {err}");
    assert_eq!(err.trim_end().lines().count(), 1, "{args:?}: {err}");
    assert!(err.contains(needle), "{args:?}: `{needle}` in {err}");
}

/// A 4-answer oracle journal with a whole Likert phase (30 ratings, then `end`).
fn likert_journal(dir: &Path) -> String {
    likert_journal_with(dir, &[])
}

/// The same in `road-6`, the road world of journal formats 2–4: what an older journal's `road`
/// is, so that it can be rewritten as one (`common::as_format_2`).
fn old_likert_journal(dir: &Path) -> String {
    likert_journal_with(dir, &["--preset", "road-6"])
}

fn likert_journal_with(dir: &Path, extra: &[&str]) -> String {
    let j = dir.join("base.jsonl");
    likert_oracle_journal(&j, extra);
    j.display().to_string()
}

fn lines_of(path: &str) -> Vec<String> {
    std::fs::read_to_string(path)
        .expect("journal")
        .lines()
        .map(str::to_string)
        .collect()
}

fn write(dir: &Path, name: &str, lines: &[String]) -> String {
    let path = dir.join(name);
    std::fs::write(&path, lines.join("\n") + "\n").expect("write");
    path.display().to_string()
}

fn kind(line: &str) -> String {
    let v: serde_json::Value = serde_json::from_str(line).expect("json");
    v["type"].as_str().unwrap_or("").to_string()
}

/// Positions of the lines of type `k`.
fn all_of(lines: &[String], k: &str) -> Vec<usize> {
    (0..lines.len()).filter(|&i| kind(&lines[i]) == k).collect()
}

fn first_of(lines: &[String], k: &str) -> usize {
    all_of(lines, k)[0]
}

fn edit(line: &str, f: impl FnOnce(&mut serde_json::Value)) -> String {
    let mut v: serde_json::Value = serde_json::from_str(line).expect("json");
    f(&mut v);
    v.to_string()
}

/// `replay --verify` and `export` exit codes, and verify's first line.
fn verdicts(path: &str) -> (Option<i32>, Option<i32>, String) {
    let v = run(&["replay", "--verify", path]);
    let e = run(&["export", path]);
    let first = stdout(&v).lines().next().unwrap_or("").to_string();
    (v.status.code(), e.status.code(), first)
}

type Edit = Box<dyn Fn(&mut Vec<String>)>;

/// The 13 edits of the Likert phase that `replay --verify` passed (issue 22, item 7).
fn likert_edits() -> Vec<(&'static str, Edit)> {
    vec![
        (
            "phase scenarios null",
            Box::new(|l| {
                let i = first_of(l, "phase");
                l[i] = edit(&l[i], |v| v["scenarios"] = serde_json::Value::Null);
            }),
        ),
        (
            "phase scenarios removed",
            Box::new(|l| {
                let i = first_of(l, "phase");
                l[i] = edit(&l[i], |v| {
                    v.as_object_mut().map(|o| o.remove("scenarios"));
                });
            }),
        ),
        (
            "phase scenarios null and a rating's condition changed",
            Box::new(|l| {
                let i = first_of(l, "phase");
                l[i] = edit(&l[i], |v| v["scenarios"] = serde_json::Value::Null);
                let r = first_of(l, "likert");
                l[r] = edit(&l[r], |v| {
                    let other = if v["condition"] == "w*" { "w2" } else { "w*" };
                    v["condition"] = other.into();
                });
            }),
        ),
        (
            "the last rating deleted, end kept",
            Box::new(|l| {
                let last = *all_of(l, "likert").last().expect("ratings");
                l.remove(last);
            }),
        ),
        (
            "every rating deleted, end kept",
            Box::new(|l| l.retain(|x| kind(x) != "likert")),
        ),
        (
            "a second end",
            Box::new(|l| {
                let end = l[first_of(l, "end")].clone();
                l.push(end);
            }),
        ),
        (
            "a summary phase after end",
            Box::new(|l| l.push(r#"{"type":"phase","phase":"summary"}"#.into())),
        ),
        (
            "end moved to after rating 10",
            Box::new(|l| {
                let end = l.remove(first_of(l, "end"));
                let tenth = all_of(l, "likert")[9];
                l.insert(tenth + 1, end);
            }),
        ),
        (
            "a likert_undo of rating 30 after end",
            Box::new(|l| l.push(r#"{"type":"likert_undo","item":30}"#.into())),
        ),
        (
            "a rating 31 after end",
            Box::new(|l| {
                let last = *all_of(l, "likert").last().expect("ratings");
                let extra = edit(&l[last], |v| v["item"] = 31.into());
                l.push(extra);
            }),
        ),
        (
            "an unknown condition w3",
            Box::new(|l| {
                let r = first_of(l, "likert");
                l[r] = edit(&l[r], |v| v["condition"] = "w3".into());
            }),
        ),
        (
            "the other car moved in the phase's scenarios",
            Box::new(|l| {
                let i = first_of(l, "phase");
                l[i] = edit(&l[i], |v| {
                    let x = v["scenarios"][0]["scenario"]["other_start"][0]
                        .as_f64()
                        .expect("x");
                    v["scenarios"][0]["scenario"]["other_start"][0] = (x + 0.05).into();
                });
            }),
        ),
        (
            "a second likert phase after rating 5",
            Box::new(|l| {
                let phase = l[first_of(l, "phase")].clone();
                let fifth = all_of(l, "likert")[4];
                l.insert(fifth + 1, phase);
            }),
        ),
    ]
}

/// Accepted by `export`: exit 0, or exit 1 saying nothing was learned (a journal without
/// answers); `replay --verify` accepts with exit 0.
fn export_accepts(path: &str) -> bool {
    let e = run(&["export", path]);
    match e.status.code() {
        Some(0) => true,
        Some(1) => stderr(&e).contains("nothing was learned"),
        _ => false,
    }
}

#[test]
fn likert_edits_fail_verify_and_export_and_the_corpus_agrees() {
    let dir = temp_dir("journal-checks");
    let base = old_likert_journal(&dir);
    let text = lines_of(&base);
    assert_eq!(verdicts(&base).0, Some(0));
    let edits = likert_edits();
    assert_eq!(edits.len(), 13);
    for (k, (what, apply)) in edits.iter().enumerate() {
        let mut l = text.clone();
        apply(&mut l);
        assert_ne!(l, text, "{what}: an edit");
        let path = write(&dir, &format!("edit-{k:02}.jsonl"), &l);
        let (v, e, first) = verdicts(&path);
        assert_eq!(v, Some(1), "{what}: verify: {first}");
        // The line is named: path:line: ...
        assert!(
            first.starts_with(&format!("mismatch: {path}:")),
            "{what}: {first}"
        );
        assert_eq!(e, Some(2), "{what}: export");
    }
    // A resume does not continue in moved scenarios: the journal cut inside its ratings.
    let mut moved = text.clone();
    edits[11].1(&mut moved);
    moved.truncate(all_of(&moved, "likert")[9]);
    let cut = write(&dir, "moved-cut.jsonl", &moved);
    let (code, err) = run_within(&["oracle", "--resume", &cut]).expect("finishes");
    assert_eq!(code, Some(2), "{err}");
    assert!(err.contains("scenarios"), "{err}");

    // More of the corpus: value tampering, a cut journal, the format-2 form, a header only.
    let mut mean = text.clone();
    let a = first_of(&mean, "answer");
    mean[a] = edit(&mean[a], |v| v["posterior_mean"][0] = 0.5.into());
    write(&dir, "mean.jsonl", &mean);
    write(&dir, "cut.jsonl", &text[..all_of(&text, "likert")[3]]);
    write(&dir, "header.jsonl", &text[..1]);
    let old: Vec<String> = text
        .iter()
        .map(|l| {
            edit(l, |v| {
                if let Some(o) = v.as_object_mut() {
                    o.remove("item");
                    o.remove("scenarios");
                    if o.get("type").and_then(|t| t.as_str()) == Some("header") {
                        as_format_2(o);
                    }
                }
            })
        })
        .collect();
    write(&dir, "format2.jsonl", &old);
    let mut w3 = old.clone();
    let r = first_of(&w3, "likert");
    w3[r] = edit(&w3[r], |v| v["condition"] = "w3".into());
    write(&dir, "format2-w3.jsonl", &w3);

    // Every journal of the corpus: verify and export both accept or both reject.
    let mut paths: Vec<_> = std::fs::read_dir(&dir)
        .expect("dir")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "jsonl"))
        .collect();
    paths.sort();
    assert!(paths.len() >= 20, "{paths:?}");
    for p in &paths {
        let p = p.to_str().expect("utf-8");
        let verified = run(&["replay", "--verify", p]).status.code() == Some(0);
        assert_eq!(
            verified,
            export_accepts(p),
            "{p}: verify and export disagree"
        );
    }
}

#[test]
fn a_session_of_skips_exports_nothing() {
    let dir = temp_dir("journal-skips");
    let teacher = dir.join("skip.sh");
    std::fs::write(
        &teacher,
        r#"read -r hello
while read -r line; do
  case "$line" in
    *'"type":"query"'*) echo '{"answer":"skip"}' ;;
    *) exit 0 ;;
  esac
done
"#,
    )
    .expect("write");
    let j = dir.join("skips.jsonl");
    let js = j.to_str().expect("utf-8");
    let t = format!("exec:sh {}", teacher.display());
    let out = run(&["oracle", "--queries", "5", "--teacher", &t, "--session", js]);
    assert!(out.status.success(), "{}", stderr(&out));
    let verify = run(&["replay", "--verify", js]);
    assert!(verify.status.success(), "{}", stdout(&verify));
    let export = run(&["export", js]);
    assert_eq!(export.status.code(), Some(1), "{}", stdout(&export));
    assert!(stdout(&export).is_empty(), "{}", stdout(&export));
    assert!(stderr(&export).contains("nothing was learned"));
    let text = run(&["replay", "--text", js]);
    assert!(
        stdout(&text).contains("0 answers (5 skipped)"),
        "{}",
        stdout(&text)
    );
}

#[test]
fn a_run_resumed_inside_the_likert_phase_prints_no_nan() {
    let dir = temp_dir("journal-resume-timings");
    let base = likert_journal(&dir);
    let text = lines_of(&base);
    let cut = &text[..all_of(&text, "likert")[20]];
    for json in [false, true] {
        let path = write(&dir, &format!("cut-{json}.jsonl"), cut);
        let mut args = vec!["oracle", "--resume", path.as_str()];
        if json {
            args.push("--json");
        }
        let out = run(&args);
        assert!(out.status.success(), "{}", stderr(&out));
        let o = stdout(&out);
        assert!(!o.contains("NaN") && !o.contains("null"), "{o}");
        // This run made no query: its timings are absent, in text and JSON alike.
        assert!(!o.contains("median_ms") && !o.contains("p95_ms"), "{o}");
        assert!(o.contains("rating ") || o.contains("likert_item"), "{o}");
    }
}

#[test]
fn a_format_1_header_with_an_empty_config_reads_as_its_day() {
    let dir = temp_dir("journal-format1");
    let base = likert_journal(&dir);
    let header = edit(&lines_of(&base)[0], |v| {
        v["format"] = 1.into();
        v["config"] = serde_json::json!({});
        v["queries"] = 3.into();
    });
    let path = write(&dir, "f1.jsonl", &[header]);
    let verify = run(&["replay", "--verify", &path]);
    assert!(
        verify.status.success(),
        "{}{}",
        stdout(&verify),
        stderr(&verify)
    );
    let out = run(&["oracle", "--resume", &path]);
    assert!(out.status.success(), "{}", stderr(&out));
    let verify = run(&["replay", "--verify", &path]);
    assert!(
        verify.status.success(),
        "{}{}",
        stdout(&verify),
        stderr(&verify)
    );
    // The paper world: 5 weights.
    let export = run(&["export", &path, "--format", "json"]);
    let e: serde_json::Value = serde_json::from_str(&stdout(&export)).expect("json");
    assert_eq!(e["w_true"].as_array().map(Vec::len), Some(5), "{e}");
}

#[test]
fn a_huge_recorded_likert_weight_is_refused_and_never_planned() {
    let dir = temp_dir("journal-huge-weight");
    let base = old_likert_journal(&dir);
    let text = lines_of(&base);
    let huge = |l: &str| edit(l, |v| v["weights"][0] = 1e308.into());
    let mut f3 = text.clone();
    let r = all_of(&f3, "likert")[2];
    f3[r] = huge(&f3[r]);
    let mut f2: Vec<String> = text
        .iter()
        .map(|l| {
            edit(l, |v| {
                if let Some(o) = v.as_object_mut() {
                    o.remove("item");
                    o.remove("scenarios");
                    if o.get("type").and_then(|t| t.as_str()) == Some("header") {
                        as_format_2(o);
                    }
                }
            })
        })
        .collect();
    f2[r] = huge(&f2[r]);
    for (name, lines) in [("f3.jsonl", f3), ("f2.jsonl", f2)] {
        let path = write(&dir, name, &lines);
        let (code, _) = run_within(&["replay", "--verify", &path]).expect("verify finishes");
        assert_eq!(code, Some(1), "{name}");
        refused(&["export", &path], 2, "outside [-1000, 1000]");
        // Not a terminal: the text form, which reads the journal as the viewer does.
        refused(&["replay", &path], 2, "outside [-1000, 1000]");
        // The viewer's model itself never plans for such a weight.
        let journal = drivepref::session::read_journal(Path::new(&path)).expect("reads");
        let (tx, rx) = std::sync::mpsc::channel();
        std::thread::spawn(move || {
            let cfg =
                drivepref::session::rebuild::header_config("j", &journal.header).expect("config");
            let view = drivepref::tui::viewer::ReplayView::from_journal(
                &cfg.engine.world,
                &cfg.engine.bounds,
                &cfg.engine.synthesis.planner,
                &journal,
                "j".into(),
            );
            let _ = tx.send(view.ratings.len());
        });
        let shown = rx
            .recv_timeout(std::time::Duration::from_secs(20))
            .unwrap_or_else(|_| panic!("{name}: the viewer planned past 20 s"));
        assert_eq!(
            shown,
            all_of(&lines_of(&path), "likert").len() - 1,
            "{name}"
        );
    }
}

#[test]
fn relative_reward_is_in_0_1_or_undefined() {
    let out = run(&[
        "oracle",
        "--queries",
        "10",
        "--w-true",
        "1,0,0,0,0,0,0,0,0,0",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let o = stdout(&out);
    let mut seen = 0;
    for field in o.split_whitespace() {
        for key in ["rel=", "rel_min="] {
            if let Some(v) = field.strip_prefix(key) {
                seen += 1;
                if v != "undefined" {
                    let r: f64 = v.parse().expect("a number");
                    assert!((0.0..=1.0).contains(&r), "{field} in {o}");
                }
            }
        }
    }
    assert!(seen >= 4, "{o}");
    let out = run(&[
        "oracle",
        "--queries",
        "10",
        "--w-true",
        "1,0,0,0,0,0,0,0,0,0",
        "--json",
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    for line in stdout(&out).lines() {
        let v: serde_json::Value = serde_json::from_str(line).expect("json");
        let s = if v["summary"].is_object() {
            &v["summary"]
        } else {
            &v
        };
        for key in ["relative_reward", "relative_reward_min"] {
            if let Some(r) = s[key].as_f64() {
                assert!((0.0..=1.0).contains(&r), "{key} {r} in {line}");
            }
        }
    }
}

#[test]
fn a_scenario_control_of_three_numbers_is_refused() {
    let dir = temp_dir("journal-scenario-control");
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/brake-ahead.toml"
    ))
    .expect("scenario");
    let bad = text.replacen("[[0.0, -1.0], ", "[[0.0, -1.0, 0.5], ", 1);
    assert_ne!(bad, text);
    let file = dir.join("three.toml");
    std::fs::write(&file, &bad).expect("write");
    let line = bad
        .lines()
        .position(|l| l.starts_with("controls"))
        .expect("controls")
        + 1;
    refused(
        &["run", "--scenarios", dir.to_str().expect("utf-8")],
        2,
        &format!("three.toml:{line}: other.controls: control 1 has 3 numbers"),
    );
}

#[test]
fn weight_files_name_themselves_and_their_schema_is_checked() {
    let dir = temp_dir("journal-weight-files");
    let write_file = |name: &str, body: &str| {
        let p = dir.join(name);
        std::fs::write(&p, body).expect("write");
        p.display().to_string()
    };
    let toml = |schema: &str, w: &str| {
        format!("schema = \"{schema}\"\nanswers = 3\nw_true = [{w}]\nweights = []\n")
    };
    for (name, w, needle) in [
        ("nan.toml", "nan, 0.0, 0.0, 0.0, 0.0, 0.0", "finite"),
        ("four.toml", "1.0, 0.0, 0.0, 0.0", "got 4"),
        ("zeros.toml", "0.0, 0.0, 0.0, 0.0, 0.0, 0.0", "all be zero"),
    ] {
        let p = write_file(name, &toml("drivepref-export/1", w));
        for cmd in ["oracle", "experiment"] {
            let (code, err) = run_within(&[cmd, "--queries", "2", "--w-true", &p])
                .unwrap_or_else(|| panic!("{cmd} {name} hung"));
            assert_eq!(code, Some(2), "{cmd} {name}: {err}");
            assert!(
                err.contains(&format!("{p}:3: w_true")),
                "{cmd} {name}: {err}"
            );
            assert!(err.contains(needle), "{cmd} {name}: {err}");
            assert!(!err.contains("command line"), "{cmd} {name}: {err}");
        }
    }
    // A 5-weight file in the road world names the file too.
    let p = write_file(
        "five.toml",
        &toml("drivepref-export/1", "1.0, 0.0, 0.0, 0.0, 0.0"),
    );
    refused(
        &["oracle", "--queries", "2", "--w-true", &p],
        2,
        &format!("{p}: w_true: needs 10"),
    );
    // An export of another schema.
    let p = write_file(
        "v2.toml",
        &toml("drivepref-export/2", "1.0, 0.0, 0.0, 0.0, 0.0, 0.0"),
    );
    for cmd in ["oracle", "experiment"] {
        refused(
            &[cmd, "--queries", "2", "--w-true", &p],
            2,
            &format!("{p}:1: schema: `drivepref-export/2` is not an export"),
        );
    }
    let p = write_file(
        "v2.json",
        r#"{"schema": "drivepref-export/2", "answers": 3, "w_true": [1, 0, 0, 0, 0, 0], "weights": []}"#,
    );
    refused(
        &["oracle", "--queries", "2", "--w-true", &p],
        2,
        "drivepref-export/2",
    );
}

/// A scenario's description is words, corrected between releases: a journal whose Likert
/// phase recorded an older description of a built-in scenario still verifies and exports (the
/// numbers planned in are what must match).
#[test]
fn an_older_description_of_a_built_in_scenario_still_verifies() {
    let dir = temp_dir("old-description");
    let base = likert_journal(&dir);
    let mut lines = lines_of(&base);
    let at = all_of(&lines, "phase")
        .into_iter()
        .find(|&i| lines[i].contains("\"scenarios\""))
        .expect("a likert phase with its scenarios");
    lines[at] = edit(&lines[at], |v| {
        for sc in v["scenarios"].as_array_mut().expect("scenarios") {
            if sc["name"] == "merge-into-your-lane" {
                sc["description"] =
                    "The car in the right lane merges into your lane just ahead of you.".into();
            }
        }
    });
    let older = write(&dir, "older.jsonl", &lines);
    let (verify, export, first) = verdicts(&older);
    assert_eq!((verify, export), (Some(0), Some(0)), "{first}");
}

/// The docs journal `docs/examples/s-format{old}.jsonl`, whose header has no `{section}.{key}`,
/// verifies as it was written; labelled format `old + 1` (whose default of `key` differs) it does
/// not, so the format decides; and naming the old `value` in that header verifies it again.
fn the_format_decides(old: u32, section: &str, key: &str, value: serde_json::Value) {
    let new = old + 1;
    let dir = temp_dir(&format!("journal-format{old}-{key}"));
    let text: Vec<String> = std::fs::read_to_string(format!("docs/examples/s-format{old}.jsonl"))
        .expect("docs journal")
        .lines()
        .map(str::to_string)
        .collect();
    assert!(
        text[0].contains(&format!("\"format\":{old}")),
        "{}",
        text[0]
    );
    assert!(!text[0].contains(key), "{}", text[0]);
    let as_written = write(&dir, &format!("f{old}.jsonl"), &text);
    let ok = run(&["replay", "--verify", &as_written]);
    assert!(ok.status.success(), "{}{}", stdout(&ok), stderr(&ok));
    let mut relabelled = text.clone();
    relabelled[0] = edit(&text[0], |v| v["format"] = new.into());
    let path = write(&dir, &format!("f{new}.jsonl"), &relabelled);
    let bad = run(&["replay", "--verify", &path]);
    assert!(!bad.status.success(), "{}", stdout(&bad));
    relabelled[0] = edit(&text[0], |v| {
        v["format"] = new.into();
        v["config"][section][key] = value.clone();
    });
    let path = write(&dir, &format!("f{new}-old-{key}.jsonl"), &relabelled);
    let ok = run(&["replay", "--verify", &path]);
    assert!(ok.status.success(), "{}{}", stdout(&ok), stderr(&ok));
}

/// A format 7 journal's Likert phase drove each reward clear for the drive's own second: it
/// verifies as it was written, and the same lines labelled format 8 (whose car keeps clear a
/// second past the end too) do not, until the header names `clear_ahead = 0`. The journal is
/// `oracle --queries 10 --likert` of format 7's last binary, its header without the two
/// clearance keys that binary had added (as format 7 wrote it before them).
#[test]
fn a_format_7_journal_verifies_with_the_clearance_of_its_day() {
    the_format_decides(7, "world", "clear_ahead", 0.0.into());
}

/// A format 9 journal's plausible library set drives the picture warns about against each other:
/// it verifies as it was written, and the same lines labelled format 10 (whose library counts
/// them bad) do not, until the header names `plausible_warned_bad = false`. The journal is
/// `oracle --seed 4 --queries 10 --likert` of format 9's last binary (8aa1eb4), whose ninth
/// question the format 10 library asks differently.
#[test]
fn a_format_9_journal_verifies_with_the_library_of_its_day() {
    the_format_decides(9, "synthesis", "plausible_warned_bad", false.into());
}

/// A format 8 oracle journal rated in the built-in scenarios of its day, where
/// `head-on-swerve`'s oncoming car coasted: it verifies and exports as it was written, and the
/// same lines labelled format 9 (whose oncoming car holds its speed) do not verify. The journal is
/// `oracle --seed 37 --teacher persona:brisk-left --queries 10 --likert` of format 8's last
/// binary (33f9271).
#[test]
fn a_format_8_journal_verifies_in_the_scenarios_of_its_day() {
    let dir = temp_dir("journal-format8-scenarios");
    let text = lines_of("docs/examples/s-format8.jsonl");
    assert!(text[0].contains("\"format\":8"), "{}", text[0]);
    let phase = all_of(&text, "phase")
        .into_iter()
        .find(|&i| text[i].contains("head-on-swerve"))
        .expect("a likert phase that records head-on-swerve");
    let v: serde_json::Value = serde_json::from_str(&text[phase]).expect("json");
    let head_on = v["scenarios"]
        .as_array()
        .expect("scenarios")
        .iter()
        .find(|sc| sc["name"] == "head-on-swerve")
        .expect("head-on-swerve");
    let accel = &head_on["scenario"]["other_controls"][0][1];
    assert_eq!(accel.as_f64(), Some(0.0), "it coasted: {head_on}");
    let as_written = write(&dir, "f8.jsonl", &text);
    let (verify, export, first) = verdicts(&as_written);
    assert_eq!((verify, export), (Some(0), Some(0)), "{first}");
    let mut relabelled = text.clone();
    relabelled[0] = edit(&text[0], |v| v["format"] = 9.into());
    let path = write(&dir, "f9.jsonl", &relabelled);
    let (verify, _, first) = verdicts(&path);
    assert_eq!(verify, Some(1), "{first}");
    assert!(first.contains("not the built-in ones"), "{first}");
    // Interrupted before its Likert phase, `oracle --resume` rates in its day's scenarios too.
    let cut = write(&dir, "cut.jsonl", &text[..phase]);
    let resumed = run(&["oracle", "--resume", &cut]);
    assert!(resumed.status.success(), "{}", stderr(&resumed));
    let (verify, export, first) = verdicts(&cut);
    assert_eq!((verify, export), (Some(0), Some(0)), "{first}");
}

/// A session whose collision and gap look a second ahead (`world.features_ahead = 1`) records
/// the key, and verifies as it asked; the same journal read with the drive's own second (the key
/// set to 0, or gone) does not: ψ is recomputed with the header's world.
#[test]
fn a_session_that_looks_ahead_verifies_as_it_asked() {
    let dir = temp_dir("journal-features-ahead");
    let cfg = dir.join("ahead.toml");
    std::fs::write(&cfg, "[world]\nfeatures_ahead = 1.0\n").expect("config");
    let journal = dir.join("s.jsonl");
    let out = run(&[
        "oracle",
        "--config",
        cfg.to_str().expect("utf-8"),
        "--queries",
        "3",
        "--session",
        journal.to_str().expect("utf-8"),
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let path = journal.to_str().expect("utf-8").to_string();
    let lines = lines_of(&path);
    assert!(lines[0].contains("\"features_ahead\":1.0"), "{}", lines[0]);
    let ok = run(&["replay", "--verify", &path]);
    assert!(ok.status.success(), "{}{}", stdout(&ok), stderr(&ok));
    let zero = |v: &mut serde_json::Value| v["config"]["world"]["features_ahead"] = 0.0.into();
    let gone = |v: &mut serde_json::Value| {
        if let Some(world) = v["config"]["world"].as_object_mut() {
            world.remove("features_ahead");
        }
    };
    type HeaderEdit<'a> = &'a dyn Fn(&mut serde_json::Value);
    let changes: [(&str, HeaderEdit); 2] = [("zero", &zero), ("gone", &gone)];
    for (name, change) in changes {
        let mut edited = lines.clone();
        edited[0] = edit(&lines[0], |v| change(v));
        let p = write(&dir, &format!("{name}.jsonl"), &edited);
        let bad = run(&["replay", "--verify", &p]);
        assert_eq!(bad.status.code(), Some(1), "{name}: {}", stdout(&bad));
    }
}

/// A format 6 journal's prior knew five signs: it verifies as it was written, and the same lines
/// labelled format 7 (whose prior also knows lanes ≥ 0 and speed deviation ≤ 0) do not, until
/// the header names `shape_signs = false`.
#[test]
fn a_format_6_journal_verifies_with_the_prior_of_its_day() {
    the_format_decides(6, "world", "shape_signs", false.into());
}

/// A format 5 journal drove the squared roughness: it verifies as it was written, and the same
/// lines labelled format 6 (whose default is the absolute change) do not, until the header names
/// `roughness = "squared"`.
#[test]
fn a_format_5_journal_verifies_with_the_roughness_of_its_day() {
    the_format_decides(5, "world", "roughness", "squared".into());
}
