//! Files that are not regular files (a FIFO, a device) are refused at once with a clear error,
//! never opened: a FIFO would block every command that reads it forever.

mod common;
use common::*;
use std::process::Command;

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
