//! One writer at a time: while `oracle --resume` continues a journal, a second resume of it is
//! refused (exit 2, "in use") in 20 of 20 rounds, and the journal stays valid with every answer
//! once.

mod common;
use common::*;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// An interrupted session: `oracle --preset paper --queries 30` killed after its first answers
/// (the lock is the journal's, whatever the world; the resume that holds it still has 28
/// queries and the relative reward's reference to go, over 0.5 s, before the second starts at
/// 150 ms).
fn interrupted(path: &std::path::Path) {
    let mut child = Command::new(bin())
        .args([
            "oracle",
            "--preset",
            "paper",
            "--queries",
            "30",
            "--session",
        ])
        .arg(path)
        .stdout(Stdio::null())
        .spawn()
        .expect("spawn");
    let start = Instant::now();
    loop {
        let text = std::fs::read_to_string(path).unwrap_or_default();
        if text.matches(r#""type":"answer""#).count() >= 2 {
            break;
        }
        assert!(start.elapsed() < Duration::from_secs(30), "no answers yet");
        std::thread::sleep(Duration::from_millis(5));
    }
    child.kill().expect("kill");
    let _ = child.wait();
}

#[test]
fn a_second_writer_is_refused_and_the_journal_stays_valid() {
    let dir = temp_dir("lock");
    // One interrupted session, copied for each of the 20 rounds.
    let original = dir.join("interrupted.jsonl");
    interrupted(&original);
    for round in 0..20 {
        let path = dir.join(format!("s{round}.jsonl"));
        std::fs::copy(&original, &path).expect("copy");
        let first = Command::new(bin())
            .args(["oracle", "--resume"])
            .arg(&path)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .expect("spawn");
        // The first holds the lock from before it reads the journal until it exits.
        std::thread::sleep(Duration::from_millis(150));
        let second = run(&["oracle", "--resume", path.to_str().expect("utf-8")]);
        let first = first.wait_with_output().expect("wait");
        assert!(
            first.status.success(),
            "{}",
            String::from_utf8_lossy(&first.stderr)
        );
        assert_eq!(
            second.status.code(),
            Some(2),
            "round {round}: {}",
            stderr(&second)
        );
        assert!(stderr(&second).contains("in use"), "{}", stderr(&second));
        let text = std::fs::read_to_string(&path).expect("journal");
        assert_eq!(
            text.matches(r#""type":"answer""#).count(),
            30,
            "round {round}"
        );
        assert_eq!(text.matches(r#""type":"end""#).count(), 1, "round {round}");
        let verify = run(&["replay", "--verify", path.to_str().expect("utf-8")]);
        assert!(verify.status.success(), "{}", stdout(&verify));
    }
}
