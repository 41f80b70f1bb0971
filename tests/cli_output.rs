//! Writing output through the real binary: a closed pipe (`| head -c0`) ends the program quietly
//! (exit 0 or 141, as Unix tools do) and a full disk (/dev/full) gives one error line and exit 1;
//! neither panics.

mod common;
use common::*;
use std::process::{Command, Stdio};

fn journal() -> std::path::PathBuf {
    let dir = temp_dir("output");
    let path = dir.join("s.jsonl");
    let o = run(&[
        "oracle",
        "--preset",
        "paper",
        "--queries",
        "3",
        "--session",
        path.to_str().expect("utf-8"),
    ]);
    assert!(o.status.success(), "{}", stderr(&o));
    path
}

fn commands(j: &str) -> Vec<Vec<String>> {
    [
        vec!["export", j],
        vec!["export", j, "--format", "json"],
        vec!["replay", "--text", j],
        vec!["replay", "--verify", j],
        vec!["oracle", "--preset", "paper", "--queries", "2"],
        vec!["plan-check", "--weights", "1"],
        vec!["drive", "--session", j, "--scenario", "open-road"],
        vec!["drive", "--session", j, "--scenario", "open-road", "--json"],
    ]
    .into_iter()
    .map(|c| c.into_iter().map(String::from).collect())
    .collect()
}

#[test]
fn a_closed_pipe_ends_quietly() {
    let j = journal();
    for args in commands(j.to_str().expect("utf-8")) {
        let mut child = Command::new(bin())
            .args(&args)
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .expect("spawn");
        drop(child.stdout.take()); // the reader goes away, as `| head -c0` does
        let out = child.wait_with_output().expect("wait");
        let err = String::from_utf8_lossy(&out.stderr);
        let code = out.status.code();
        assert!(
            matches!(code, Some(0) | Some(141)),
            "{args:?}: exit {code:?}, {err}"
        );
        assert!(err.is_empty(), "{args:?}: quiet, but said: {err}");
    }
}

#[test]
fn a_full_disk_is_one_error_line() {
    let Ok(full) = std::fs::OpenOptions::new().write(true).open("/dev/full") else {
        eprintln!("skipped: no /dev/full on this system");
        return;
    };
    let j = journal();
    for args in commands(j.to_str().expect("utf-8")) {
        let out = Command::new(bin())
            .args(&args)
            .stdout(full.try_clone().expect("dup"))
            .stderr(Stdio::piped())
            .output()
            .expect("run");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(1), "{args:?}: {err}");
        assert_eq!(err.lines().count(), 1, "{args:?}: {err}");
        assert!(err.contains("cannot write output"), "{args:?}: {err}");
    }
}

/// Every option that takes a value says its default in `--help`, in every subcommand.
#[test]
fn every_option_shows_its_default() {
    for sub in [
        "run",
        "resume",
        "oracle",
        "experiment",
        "replay",
        "export",
        "plan-check",
        "drive",
        "personas",
    ] {
        let out = run(&[sub, "--help"]);
        assert!(out.status.success(), "{sub}: {}", stderr(&out));
        let help = stdout(&out);
        let options: Vec<&str> = help
            .lines()
            .skip_while(|l| !l.starts_with("Options:"))
            .filter(|l| {
                let t = l.trim_start();
                (t.starts_with("--") || t.starts_with('-')) && t.contains(" <")
            })
            .collect();
        // replay's options are all flags (off unless given).
        assert!(
            sub == "replay" || sub == "personas" || !options.is_empty(),
            "{sub} has options:\n{help}"
        );
        for line in options {
            assert!(
                line.contains("default"),
                "`drivepref {sub} --help` gives no default:\n{line}"
            );
        }
    }
}
