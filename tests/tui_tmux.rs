//! The real binary in a real terminal (tmux): answer 3 queries, undo one, quit; check the screen
//! at each step, the exit code, that the terminal is back in normal mode, and the journal.

mod common;
use common::*;
use std::process::Command;
use std::time::{Duration, Instant};

fn tmux(args: &[&str]) -> String {
    let o = Command::new("tmux").args(args).output().expect("tmux runs");
    String::from_utf8_lossy(&o.stdout).into_owned()
}

fn capture(session: &str) -> String {
    tmux(&["capture-pane", "-p", "-t", session])
}

/// Wait until the pane shows `needle` (or fail with what it shows).
fn wait_for(session: &str, needle: &str) -> String {
    let start = Instant::now();
    loop {
        let screen = capture(session);
        if screen.contains(needle) {
            return screen;
        }
        if start.elapsed() > Duration::from_secs(20) {
            panic!("waited for `{needle}`; the screen shows:\n{screen}");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
}

/// Whether tmux is installed; says why the test is skipped when it is not.
fn has_tmux() -> bool {
    let present = Command::new("tmux").arg("-V").output().is_ok();
    if !present {
        eprintln!("skipped: tmux is not installed (.ci/run installs it)");
    }
    present
}

/// A detached 80x24 tmux session running `cmd`, killed when the guard drops.
fn start_80x24(session: &str, cmd: &str) -> KillOnDrop {
    tmux(&[
        "new-session",
        "-d",
        "-s",
        session,
        "-x",
        "80",
        "-y",
        "24",
        cmd,
    ]);
    KillOnDrop(session.to_string())
}

#[test]
fn answer_undo_and_quit_in_a_real_terminal() {
    if !has_tmux() {
        return;
    }
    let dir = temp_dir("tmux");
    let journal = dir.join("s.jsonl");
    let exit_file = dir.join("exit");
    let session = format!("drivepref-test-{}", std::process::id());
    let cmd = format!(
        "NO_COLOR=1 {} run --seed 5 --queries 10 --session {}; echo $? > {}; \
         printf 'SHELL-BACK\\n'; sleep 30",
        bin().display(),
        journal.display(),
        exit_file.display()
    );
    let guard = start_80x24(&session, &cmd);

    // The question is drawn as soon as it is ready; the answer keys join the footer once the
    // engine is idle (`App::footer_keys`), which may be a frame later.
    wait_for(&session, "query 1 of 10");
    let s = wait_for(&session, "a A better");
    assert!(s.contains("query 1 of 10"), "{s}");
    assert!(s.contains("+ A ") && s.contains("+ B "), "{s}");
    tmux(&["send-keys", "-t", &session, "a"]);
    wait_for(&session, "query 2 of 10");
    tmux(&["send-keys", "-t", &session, "b"]);
    wait_for(&session, "query 3 of 10");
    tmux(&["send-keys", "-t", &session, "a"]);
    wait_for(&session, "query 4 of 10");
    tmux(&["send-keys", "-t", &session, "u"]);
    wait_for(&session, "query 3 of 10");
    tmux(&["send-keys", "-t", &session, "q"]);
    wait_for(&session, "Quit drivepref?");
    tmux(&["send-keys", "-t", &session, "y"]);
    let after = wait_for(&session, "SHELL-BACK");
    assert!(!after.contains("query 3 of 10"), "the TUI is gone: {after}");
    assert!(after.contains("session saved in"), "{after}");
    let alt = tmux(&["display-message", "-p", "-t", &session, "#{alternate_on}"]);
    assert_eq!(alt.trim(), "0", "the terminal left the alternate screen");
    let code = std::fs::read_to_string(&exit_file).expect("exit code written");
    assert_eq!(code.trim(), "0");
    drop(guard);

    let text = std::fs::read_to_string(&journal).expect("journal");
    let kinds: Vec<String> = text
        .lines()
        .map(|l| {
            serde_json::from_str::<serde_json::Value>(l).expect("json")["type"]
                .as_str()
                .unwrap_or("")
                .to_string()
        })
        .collect();
    assert_eq!(kinds.iter().filter(|k| *k == "answer").count(), 3);
    assert_eq!(kinds.iter().filter(|k| *k == "undo").count(), 1);
    assert_eq!(kinds[0], "header");
}

struct KillOnDrop(String);

impl Drop for KillOnDrop {
    fn drop(&mut self) {
        let _ = Command::new("tmux")
            .args(["kill-session", "-t", &self.0])
            .output();
    }
}

/// At 60x20 only the too-small message is up: `a` and `b` do nothing; enlarged to 80x24, the
/// same query is on screen and the journal holds no answer.
#[test]
fn keys_do_nothing_on_a_too_small_terminal() {
    if !has_tmux() {
        return;
    }
    let dir = temp_dir("tmux-small");
    let journal = dir.join("s.jsonl");
    let session = format!("drivepref-small-{}", std::process::id());
    let cmd = format!(
        "NO_COLOR=1 {} run --seed 5 --queries 10 --session {}; sleep 30",
        bin().display(),
        journal.display()
    );
    let guard = start_80x24(&session, &cmd);
    // Whole frames: the footer's answer keys are its last row, drawn last.
    let before = wait_for(&session, "a A better");
    tmux(&["resize-window", "-t", &session, "-x", "60", "-y", "20"]);
    wait_for(&session, "too small");
    for key in ["a", "b", "a"] {
        tmux(&["send-keys", "-t", &session, key]);
    }
    std::thread::sleep(Duration::from_millis(500));
    tmux(&["resize-window", "-t", &session, "-x", "80", "-y", "24"]);
    let after = wait_for(&session, "a A better");
    assert_eq!(after, before, "the same query, as it was");
    let text = std::fs::read_to_string(&journal).expect("journal");
    assert!(
        !text.contains(r#""type":"answer""#),
        "no answer was recorded:\n{text}"
    );
    drop(guard);
}

/// The number N of "rating k of N" on screen.
fn items_on(screen: &str) -> usize {
    screen
        .split("rating 1 of ")
        .nth(1)
        .and_then(|rest| rest.split_whitespace().next()?.parse().ok())
        .unwrap_or_else(|| panic!("no `rating 1 of N` on:\n{screen}"))
}

/// The journal's events of `kind`, as JSON.
fn events_of(journal: &std::path::Path, kind: &str) -> Vec<serde_json::Value> {
    std::fs::read_to_string(journal)
        .expect("journal")
        .lines()
        .map(|l| serde_json::from_str::<serde_json::Value>(l).expect("json"))
        .filter(|v| v["type"] == kind)
        .collect()
}

/// Killed during the ratings after 2 of them, the session resumes at rating 3 with the two kept;
/// finished, the journal rates every item exactly once, export and the summary agree, `replay
/// --verify` passes, and an edited rating fails it. (Undo of a rating: tests/tui_snapshots.rs.)
#[test]
fn a_session_killed_during_the_ratings_resumes_at_the_next_item() {
    if !has_tmux() {
        return;
    }
    let dir = temp_dir("tmux-likert");
    let journal = dir.join("s.jsonl");
    let j = journal.display().to_string();
    let session = format!("drivepref-likert-{}", std::process::id());
    // exec: the pane's process is drivepref itself, to be killed below.
    let cmd = format!(
        "NO_COLOR=1 exec {} run --seed 5 --queries 6 --session {j}",
        bin().display()
    );
    let guard = start_80x24(&session, &cmd);
    wait_for(&session, "query 1 of 6");
    let pid = tmux(&["display-message", "-p", "-t", &session, "#{pane_pid}"]);
    tmux(&["send-keys", "-t", &session, "a"]);
    wait_for(&session, "query 2 of 6");
    tmux(&["send-keys", "-t", &session, "b"]);
    wait_for(&session, "query 3 of 6");
    // f asks first, then goes to the ratings after 2 of the 6 questions.
    tmux(&["send-keys", "-t", &session, "f"]);
    wait_for(&session, "Stop asking after 2 of 6 questions?");
    tmux(&["send-keys", "-t", &session, "y"]);
    let first = wait_for(&session, "rating 1 of ");
    let n = items_on(&first);
    tmux(&["send-keys", "-t", &session, "5"]);
    wait_for(&session, &format!("rating 2 of {n}"));
    tmux(&["send-keys", "-t", &session, "6"]);
    wait_for(&session, &format!("rating 3 of {n}"));
    // Every rating is in the journal before the next item is drawn: kill -9 loses nothing.
    let start = Instant::now();
    while events_of(&journal, "likert").len() < 2 {
        assert!(
            start.elapsed() < Duration::from_secs(10),
            "ratings journalled"
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    let killed = Command::new("sh")
        .args(["-c", &format!("kill -9 {}", pid.trim())])
        .status()
        .expect("sh runs");
    assert!(killed.success(), "kill -9 {pid}");
    drop(guard);

    let session2 = format!("drivepref-likert2-{}", std::process::id());
    let cmd = format!("NO_COLOR=1 {} resume {j}; sleep 30", bin().display());
    let guard = start_80x24(&session2, &cmd);
    wait_for(&session2, &format!("rating 3 of {n}"));
    // The whole frame: the footer, its last row, is drawn last.
    let resumed = wait_for(&session2, "1-7 rate");
    assert!(resumed.contains(&format!("rating 3 of {n}")), "{resumed}");
    assert!(resumed.contains("2 of"), "two ratings kept: {resumed}");
    for k in 3..=n {
        wait_for(&session2, &format!("rating {k} of {n}"));
        tmux(&["send-keys", "-t", &session2, &format!("{}", 1 + k % 7)]);
    }
    let summary = wait_for(&session2, "One-way ANOVA");
    tmux(&["send-keys", "-t", &session2, "q"]);
    wait_for(&session2, "Quit drivepref?");
    tmux(&["send-keys", "-t", &session2, "y"]);
    drop(guard);

    // No question after the ratings began; each item rated exactly once, in order.
    assert_eq!(events_of(&journal, "answer").len(), 2);
    assert!(events_of(&journal, "likert_undo").is_empty());
    let items: Vec<u64> = events_of(&journal, "likert")
        .iter()
        .filter_map(|e| e["item"].as_u64())
        .collect();
    assert_eq!(
        items,
        (1..=n as u64).collect::<Vec<_>>(),
        "every item once, in order"
    );
    // The summary's counts per condition are export's.
    let export = run(&["export", &j, "--format", "json"]);
    assert!(export.status.success(), "{}", stderr(&export));
    let export: serde_json::Value = serde_json::from_str(&stdout(&export)).expect("json");
    let mut total = 0;
    for c in export["likert"].as_array().expect("likert summary") {
        let label = match c["condition"].as_str() {
            Some("w*") => "w*  learned",
            Some("w1") => "w1  slight perturbation",
            _ => "w2  large perturbation",
        };
        let count = c["ratings"].as_u64().expect("count");
        total += count as usize;
        let line = summary
            .lines()
            .find(|l| l.contains(label))
            .unwrap_or_else(|| panic!("{label} in the summary:\n{summary}"));
        assert!(
            line.contains(&format!("(n={count})")),
            "{line} vs export {c}"
        );
        let mean = c["mean"].as_f64().expect("mean");
        assert!(line.contains(&format!("{mean:.2}")), "{line} vs export {c}");
    }
    assert_eq!(total, n);
    let verify = run(&["replay", "--verify", &j]);
    assert!(
        verify.status.success(),
        "{}{}",
        stdout(&verify),
        stderr(&verify)
    );
    // Edited: a rating's weights, or its rating off the scale, fail the check with exit 1.
    let text = std::fs::read_to_string(&journal).expect("journal");
    let lines: Vec<&str> = text.lines().collect();
    let at = lines
        .iter()
        .rposition(|l| l.contains(r#""type":"likert""#))
        .expect("a likert line");
    let edits: [fn(&mut serde_json::Value); 2] = [
        |v| v["rating"] = 9.into(),
        |v| {
            let w = v["weights"][0].as_f64().unwrap_or(0.0);
            v["weights"][0] = (w + 0.1).into();
        },
    ];
    for edit in edits {
        let mut edited: Vec<String> = lines.iter().map(|l| l.to_string()).collect();
        let line = &lines[at];
        let mut v: serde_json::Value = serde_json::from_str(line).expect("json");
        edit(&mut v);
        let new = v.to_string();
        assert_ne!(&new, line);
        edited[at] = new;
        let bad = dir.join("edited.jsonl");
        std::fs::write(&bad, edited.join("\n") + "\n").expect("write");
        let out = run(&["replay", "--verify", bad.to_str().expect("utf-8")]);
        assert_eq!(
            out.status.code(),
            Some(1),
            "{}{}",
            stdout(&out),
            stderr(&out)
        );
        assert!(stdout(&out).contains("mismatch:"), "{}", stdout(&out));
    }
}

/// q (then y) quits within seconds while the engine is busy synthesizing a query that would take
/// minutes: quitting never waits for the worker.
#[test]
fn quit_works_while_the_engine_is_busy() {
    if !has_tmux() {
        return;
    }
    let dir = temp_dir("tmux-busy");
    let journal = dir.join("s.jsonl");
    let cfg = config_with("restarts = ", "restarts = 1000 #");
    let text = std::fs::read_to_string(&cfg).expect("config");
    let slow = text.replacen("max_iters = ", "max_iters = 100000 #", 1);
    std::fs::write(&cfg, slow).expect("write");
    let done = dir.join("done");
    let session = format!("drivepref-busy-{}", std::process::id());
    let cmd = format!(
        "NO_COLOR=1 {} run --config {} --seed 5 --session {}; touch {}; sleep 30",
        bin().display(),
        cfg.display(),
        journal.display(),
        done.display()
    );
    let guard = start_80x24(&session, &cmd);
    wait_for(&session, "preparing the first query");
    std::thread::sleep(Duration::from_millis(300));
    tmux(&["send-keys", "-t", &session, "q"]);
    wait_for(&session, "Quit drivepref?");
    let asked = Instant::now();
    tmux(&["send-keys", "-t", &session, "y"]);
    while !done.exists() {
        assert!(
            asked.elapsed() < Duration::from_secs(10),
            "quit while busy took over 10 s:\n{}",
            capture(&session)
        );
        std::thread::sleep(Duration::from_millis(50));
    }
    drop(guard);
}

/// `s` then `f`: the finish dialog warns that nothing was learned; the journal of only a skip
/// exports nothing ("nothing was learned", exit 1). `u` after an answer says it was undone.
#[test]
fn finishing_after_only_a_skip_warns_and_exports_nothing() {
    if !has_tmux() {
        return;
    }
    let dir = temp_dir("tmux-skip");
    let journal = dir.join("s.jsonl");
    let session = format!("drivepref-skip-{}", std::process::id());
    let cmd = format!(
        "NO_COLOR=1 {} run --seed 5 --queries 10 --session {}; sleep 30",
        bin().display(),
        journal.display(),
    );
    let guard = start_80x24(&session, &cmd);
    wait_for(&session, "query 1 of 10");
    tmux(&["send-keys", "-t", &session, "s"]);
    wait_for(&session, "query 2 of 10");
    tmux(&["send-keys", "-t", &session, "f"]);
    let s = wait_for(&session, "Stop asking after 1 of 10 questions?");
    assert!(s.contains("is a skip, so nothing was"), "{s}");
    tmux(&["send-keys", "-t", &session, "n"]);
    // An answer, then undo: the screen confirms it.
    tmux(&["send-keys", "-t", &session, "a"]);
    wait_for(&session, "query 3 of 10");
    tmux(&["send-keys", "-t", &session, "u"]);
    let s = wait_for(&session, "Undone:");
    assert!(s.contains("query 2 of 10"), "{s}");
    tmux(&["send-keys", "-t", &session, "q"]);
    wait_for(&session, "Quit drivepref?");
    tmux(&["send-keys", "-t", &session, "y"]);
    std::thread::sleep(Duration::from_millis(500));
    drop(guard);
    let out = run(&["export", journal.to_str().expect("utf-8")]);
    assert_eq!(out.status.code(), Some(1), "{}", stderr(&out));
    assert!(
        stderr(&out).contains("nothing was learned"),
        "{}",
        stderr(&out)
    );
}
