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

    let s = wait_for(&session, "query 1 of 10");
    assert!(s.contains("+ A ") && s.contains("+ B "), "{s}");
    assert!(s.contains("a A better"), "footer: {s}");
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
    let before = wait_for(&session, "query 1 of 10");
    tmux(&["resize-window", "-t", &session, "-x", "60", "-y", "20"]);
    wait_for(&session, "too small");
    for key in ["a", "b", "a"] {
        tmux(&["send-keys", "-t", &session, key]);
    }
    std::thread::sleep(Duration::from_millis(500));
    tmux(&["resize-window", "-t", &session, "-x", "80", "-y", "24"]);
    let after = wait_for(&session, "query 1 of 10");
    assert_eq!(after, before, "the same query, as it was");
    let text = std::fs::read_to_string(&journal).expect("journal");
    assert!(
        !text.contains(r#""type":"answer""#),
        "no answer was recorded:\n{text}"
    );
    drop(guard);
}
