//! Files that are not regular files (a FIFO, a device) are refused at once with a clear error,
//! never opened: a FIFO would block every command that reads it forever.

mod common;
use common::*;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// Run with a deadline: (exit code, stderr); None if it did not finish within 10 s.
fn run_within(args: &[&str]) -> Option<(Option<i32>, String)> {
    let mut child = Command::new(bin())
        .args(args)
        .stdout(Stdio::null())
        .stderr(Stdio::piped())
        .spawn()
        .expect("spawn");
    let start = Instant::now();
    while start.elapsed() < Duration::from_secs(10) {
        if child.try_wait().expect("wait").is_some() {
            let out = child.wait_with_output().expect("output");
            return Some((
                out.status.code(),
                String::from_utf8_lossy(&out.stderr).into_owned(),
            ));
        }
        std::thread::sleep(Duration::from_millis(20));
    }
    let _ = child.kill();
    let _ = child.wait();
    None
}

#[test]
fn fifos_and_devices_are_refused() {
    let dir = temp_dir("fifo");
    let fifo = dir.join("f.toml");
    let made = Command::new("mkfifo").arg(&fifo).status();
    if !made.is_ok_and(|s| s.success()) {
        eprintln!("skipped: mkfifo is not available");
        return;
    }
    let f = fifo.to_str().expect("utf-8");
    for args in [
        vec!["oracle", "--config", f],
        vec!["export", f],
        vec!["replay", "--verify", f],
        vec!["replay", "--text", f],
        vec!["oracle", "--resume", f],
        vec!["export", "/dev/null"],
        vec!["experiment", "--config", "/dev/zero", "--runs", "1"],
    ] {
        let Some((code, err)) = run_within(&args) else {
            panic!("{args:?} did not finish within 10 s");
        };
        assert_eq!(code, Some(2), "{args:?}: {err}");
        assert!(err.contains("not a regular file"), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
    }
}
