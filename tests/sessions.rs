//! Sessions through the real binary: SIGKILL at random moments then resume, determinism,
//! verification, export, and bad journal files.

mod common;
use common::*;
use std::io::{BufRead, BufReader};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

fn events(path: &std::path::Path) -> Vec<serde_json::Value> {
    std::fs::read_to_string(path)
        .expect("journal")
        .lines()
        .filter(|l| l.ends_with('}'))
        .map(|l| serde_json::from_str(l).expect("json line"))
        .collect()
}

fn answers(path: &std::path::Path) -> Vec<(u64, String)> {
    events(path)
        .iter()
        .filter(|e| e["type"] == "answer")
        .map(|e| {
            (
                e["index"].as_u64().unwrap_or(0),
                e["answer"].as_str().unwrap_or("").to_string(),
            )
        })
        .collect()
}

#[test]
fn sigkill_at_random_moments_then_resume_loses_nothing() {
    let dir = temp_dir("kill");
    // A fixed pseudo-random sequence of moments: ms after the first answer is in the journal
    // (the default method plans its library and the relative reward its reference first, so a
    // moment counted from the journal's creation would kill before any answer), which lands the
    // kills from the first answer to past the middle of a 25-question session.
    // Rounds alternate the default world and method with `--preset paper` (one journal code
    // path, two speeds of query: 12 and 15 ms, a 0.5 s and a 0.1 s start).
    let queries = 25u64;
    let mut state = 0x2545_F491_4F6C_DD1Du64;
    for round in 0..12 {
        state ^= state << 13;
        state ^= state >> 7;
        state ^= state << 17;
        let delay = Duration::from_millis(state % 180);
        let path = dir.join(format!("s{round}.jsonl"));
        let preset = if round % 2 == 0 { "default" } else { "paper" };
        let mut child = Command::new(bin())
            .args([
                "oracle",
                "--preset",
                preset,
                "--queries",
                &queries.to_string(),
                "--seed",
                &round.to_string(),
                "--session",
            ])
            .arg(&path)
            .stdout(Stdio::piped())
            .spawn()
            .expect("spawn");
        let start = Instant::now();
        while !std::fs::read_to_string(&path)
            .unwrap_or_default()
            .contains(r#""type":"answer""#)
            && start.elapsed() < Duration::from_secs(30)
        {
            std::thread::sleep(Duration::from_millis(1));
        }
        std::thread::sleep(delay);
        let _ = child.kill(); // SIGKILL
        let _ = child.wait();
        let printed: Vec<(u64, String)> = BufReader::new(child.stdout.take().expect("stdout"))
            .lines()
            .map_while(Result::ok)
            .filter(|l| l.starts_with("query"))
            .map(|l| {
                let f: Vec<&str> = l.split_whitespace().collect();
                let k = f[1].parse().unwrap_or(0);
                let a = f
                    .iter()
                    .find_map(|x| x.strip_prefix("answer="))
                    .unwrap_or("")
                    .to_string();
                (k, a)
            })
            .collect();
        let before = answers(&path);
        eprintln!(
            "round {round}: killed after {:?}, {} answers in the journal",
            delay,
            before.len()
        );
        for p in &printed {
            assert!(
                before.contains(p),
                "round {round}: printed {p:?} is in the journal"
            );
        }
        let o = run(&["oracle", "--resume", path.to_str().expect("utf-8")]);
        assert!(!before.is_empty(), "round {round}: killed after an answer");
        if before.len() < queries as usize || !events(&path).iter().any(|e| e["type"] == "end") {
            assert!(o.status.success(), "round {round}: resume: {}", stderr(&o));
        }
        let after = answers(&path);
        let indices: Vec<u64> = after.iter().map(|(k, _)| *k).collect();
        assert_eq!(
            indices,
            (1..=queries).collect::<Vec<u64>>(),
            "round {round}: every answer once"
        );
        assert_eq!(
            &after[..before.len()],
            &before[..],
            "round {round}: answers kept"
        );
        let v = run(&["replay", path.to_str().expect("utf-8"), "--verify"]);
        assert_eq!(
            v.status.code(),
            Some(0),
            "round {round}: {}{}",
            stdout(&v),
            stderr(&v)
        );
        assert!(stdout(&v).starts_with("verified: "), "{}", stdout(&v));
    }
}

/// The journal without its timing fields.
fn without_timings(path: &std::path::Path) -> Vec<serde_json::Value> {
    events(path)
        .into_iter()
        .map(|mut e| {
            if let Some(o) = e.as_object_mut() {
                for k in ["sample_ms", "generate_ms", "response_ms", "created"] {
                    o.remove(k);
                }
            }
            e
        })
        .collect()
}

#[test]
fn same_seed_same_journal_and_an_edited_answer_fails_verification() {
    let dir = temp_dir("determinism");
    let (a, b) = (dir.join("a.jsonl"), dir.join("b.jsonl"));
    for p in [&a, &b] {
        let o = run(&[
            "oracle",
            "--queries",
            "12",
            "--seed",
            "9",
            "--teacher",
            "flip:0.2",
            "--session",
            p.to_str().expect("utf-8"),
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
    }
    assert_eq!(without_timings(&a), without_timings(&b));
    for p in [&a, &b] {
        let v = run(&["replay", p.to_str().expect("utf-8"), "--verify"]);
        assert_eq!(v.status.code(), Some(0), "{}", stdout(&v));
        assert_eq!(
            stdout(&v).trim(),
            format!("verified: {} events", events(p).len() - 1)
        );
    }
    // Flip the answer of query 5.
    let text = std::fs::read_to_string(&a).expect("read");
    let edited: Vec<String> = text
        .lines()
        .map(|l| {
            if l.contains("\"type\":\"answer\",\"index\":5,") {
                if l.contains("\"answer\":\"A\"") {
                    l.replace("\"answer\":\"A\"", "\"answer\":\"B\"")
                } else {
                    l.replace("\"answer\":\"B\"", "\"answer\":\"A\"")
                }
            } else {
                l.to_string()
            }
        })
        .collect();
    assert_ne!(edited.join("\n") + "\n", text);
    std::fs::write(&a, edited.join("\n") + "\n").expect("write");
    let v = run(&["replay", a.to_str().expect("utf-8"), "--verify"]);
    assert_eq!(v.status.code(), Some(1));
    assert!(stdout(&v).contains("mismatch:"), "{}", stdout(&v));
}

#[test]
fn export_of_a_replayed_session_matches_the_live_posterior() {
    let dir = temp_dir("export");
    let p = dir.join("s.jsonl");
    let o = run(&[
        "oracle",
        "--queries",
        "15",
        "--seed",
        "4",
        "--session",
        p.to_str().expect("utf-8"),
    ]);
    assert!(o.status.success());
    let live = events(&p)
        .into_iter()
        .rfind(|e| e["type"] == "answer")
        .expect("an answer")["posterior_mean"]
        .clone();
    let e = run(&["export", p.to_str().expect("utf-8"), "--format", "json"]);
    assert!(e.status.success(), "{}", stderr(&e));
    let doc: serde_json::Value = serde_json::from_str(&stdout(&e)).expect("json export");
    assert_eq!(doc["schema"], "drivepref-export/1");
    assert_eq!(doc["answers"], 15);
    let means: Vec<f64> = doc["weights"]
        .as_array()
        .expect("weights")
        .iter()
        .map(|w| w["mean"].as_f64().unwrap_or(f64::NAN))
        .collect();
    let live: Vec<f64> = live
        .as_array()
        .expect("mean")
        .iter()
        .map(|v| v.as_f64().unwrap_or(f64::NAN))
        .collect();
    assert_eq!(means, live);
    // The TOML form feeds back as --w-true.
    let t = run(&["export", p.to_str().expect("utf-8")]);
    let toml_path = dir.join("w.toml");
    std::fs::write(&toml_path, stdout(&t)).expect("write");
    let o = run(&[
        "oracle",
        "--queries",
        "2",
        "--w-true",
        toml_path.to_str().expect("utf-8"),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
}

fn good_journal(dir: &std::path::Path) -> (std::path::PathBuf, String) {
    let p = dir.join("good.jsonl");
    let o = run(&[
        "oracle",
        "--queries",
        "3",
        "--session",
        p.to_str().expect("utf-8"),
    ]);
    assert!(o.status.success());
    let text = std::fs::read_to_string(&p).expect("read");
    (p, text)
}

#[test]
fn bad_journal_files_are_refused_with_path_and_line() {
    let dir = temp_dir("bad");
    let (_, text) = good_journal(&dir);
    let lines: Vec<&str> = text.lines().collect();
    let header = lines[0];
    let cases: Vec<(&str, String, Option<usize>, &str)> = vec![
        (
            "truncated",
            header[..header.len() / 2].to_string(),
            Some(1),
            "truncated session header",
        ),
        (
            "garbage",
            format!(
                "{}\n{}\nthis is not json\n{}\n",
                lines[0], lines[1], lines[2]
            ),
            Some(3),
            "bad event",
        ),
        (
            "unknown",
            format!("{}\n{{\"type\":\"teleport\",\"index\":1}}\n", lines[0]),
            Some(2),
            "unknown variant",
        ),
        (
            "future",
            {
                let current = format!("\"format\":{}", drivepref::session::FORMAT_VERSION);
                assert!(header.contains(&current), "{header}");
                format!("{}\n", header.replacen(&current, "\"format\":99", 1))
            },
            Some(1),
            "newer",
        ),
        ("empty", String::new(), Some(1), "empty file"),
    ];
    for (name, content, line, says) in cases {
        let p = dir.join(format!("{name}.jsonl"));
        std::fs::write(&p, &content).expect("write");
        for args in [
            vec!["replay", "--verify"],
            vec!["export"],
            vec!["oracle", "--resume"],
        ] {
            let mut a = args.clone();
            let ps = p.to_str().expect("utf-8");
            if a[0] == "oracle" {
                a.push(ps)
            } else {
                a.insert(1, ps)
            }
            let o = run(&a);
            assert_eq!(o.status.code(), Some(2), "{name} {args:?}: {}", stderr(&o));
            let err = stderr(&o);
            let want = match line {
                Some(l) => format!("{ps}:{l}:"),
                None => ps.to_string(),
            };
            assert!(err.contains(&want), "{name}: `{want}` in {err}");
            assert!(err.contains(says), "{name}: `{says}` in {err}");
            assert!(!err.contains("panicked"));
        }
    }
    let o = run(&["replay", dir.to_str().expect("utf-8"), "--verify"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(stderr(&o).contains("is a directory"), "{}", stderr(&o));
}

#[test]
fn a_torn_last_line_is_reported_and_ignored() {
    let dir = temp_dir("torn");
    let (p, text) = good_journal(&dir);
    let cut = &text[..text.len() - 10]; // cut inside the `end` line
    std::fs::write(&p, cut).expect("write");
    let v = run(&["replay", p.to_str().expect("utf-8"), "--verify"]);
    assert_eq!(v.status.code(), Some(0), "{}", stderr(&v));
    assert!(stderr(&v).contains("torn last line"), "{}", stderr(&v));
    // The session had not ended, so it can be resumed (and then ends).
    let o = run(&["oracle", "--resume", p.to_str().expect("utf-8")]);
    assert!(o.status.success(), "{}", stderr(&o));
    assert_eq!(answers(&p).len(), 3);
    assert!(events(&p).last().is_some_and(|e| e["type"] == "end"));
}

#[test]
fn about_equal_answers_are_journalled_replayed_and_verified() {
    let dir = temp_dir("ties");
    let path = dir.join("ties.jsonl");
    let p = path.to_str().expect("utf-8");
    let o = run(&[
        "oracle",
        "--teacher",
        "boltzmann:200:0.05",
        "--queries",
        "25",
        "--session",
        p,
    ]);
    assert_eq!(o.status.code(), Some(0), "{}", stderr(&o));
    let given = answers(&path);
    assert!(
        given.iter().any(|(_, a)| a == "equal"),
        "the teacher ties below 0.05: {given:?}"
    );
    // Every answer carries the probability the posterior gave it.
    let probabilities: Vec<f64> = events(&path)
        .iter()
        .filter(|e| e["type"] == "answer")
        .filter_map(|e| e["probability"].as_f64())
        .collect();
    assert_eq!(probabilities.len(), 25);
    assert!(probabilities.iter().all(|p| (0.0..=1.0).contains(p)));
    let v = run(&["replay", p, "--verify"]);
    assert_eq!(v.status.code(), Some(0), "{}{}", stdout(&v), stderr(&v));
    let e = run(&["export", p, "--format", "json"]);
    assert_eq!(e.status.code(), Some(0), "{}", stderr(&e));
    assert!(stdout(&e).contains("\"answers\": 25"), "{}", stdout(&e));
}
