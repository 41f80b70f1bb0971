//! External teachers that misbehave (issue 22): every way a run ends stops the teacher's whole
//! process group; an early or second reply is a protocol error before anything is journalled
//! from it; a teacher that never reads, or writes without end, is bounded in time and memory;
//! the messages say what happened. The teacher is `tests/teachers/misbehave.sh` under `sh`
//! (dash where it is `/bin/sh`, which forks the command instead of replacing itself).

mod common;
use common::*;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const SCRIPT: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/teachers/misbehave.sh");
/// What the script answers to query n (1-based): A A B A A, repeating.
const PATTERN: [&str; 5] = ["A", "A", "B", "A", "A"];

fn teacher(dir: &Path, mode: &str, at: usize) -> String {
    format!("exec:sh {SCRIPT} {} {mode} {at}", dir.display())
}

/// How one run of the binary ended.
struct Ended {
    code: Option<i32>,
    stderr: String,
    elapsed: Duration,
    /// Peak resident memory of drivepref itself, KiB (wait4's ru_maxrss).
    max_rss_kib: i64,
}

/// Run the binary to its end (or kill it after `limit`), measuring its time and peak memory.
/// `signal_after`: send SIGINT once that long has passed.
fn run_measured(
    args: &[&str],
    dir: &Path,
    limit: Duration,
    signal_after: Option<Duration>,
) -> Ended {
    let out_path = dir.join("stdout");
    let err_path = dir.join("stderr");
    let child = Command::new(bin())
        .args(args)
        .env("NO_COLOR", "1")
        .stdin(Stdio::null())
        .stdout(std::fs::File::create(&out_path).expect("stdout file"))
        .stderr(std::fs::File::create(&err_path).expect("stderr file"))
        .spawn()
        .expect("spawn");
    let pid = child.id() as libc::pid_t;
    let start = Instant::now();
    let mut signalled = false;
    let (status, rss) = loop {
        let mut status = 0;
        // SAFETY: a zeroed rusage is a valid value for wait4 to fill.
        let mut usage: libc::rusage = unsafe { std::mem::zeroed() };
        // SAFETY: waits for our own child only, without blocking.
        let r = unsafe { libc::wait4(pid, &mut status, libc::WNOHANG, &mut usage) };
        if r == pid {
            break (status, usage.ru_maxrss);
        }
        if let Some(after) = signal_after
            && !signalled
            && start.elapsed() >= after
        {
            // SAFETY: a signal to our own child.
            unsafe { libc::kill(pid, libc::SIGINT) };
            signalled = true;
        }
        if start.elapsed() > limit {
            // SAFETY: a signal to our own child.
            unsafe { libc::kill(pid, libc::SIGKILL) };
        }
        std::thread::sleep(Duration::from_millis(10));
    };
    std::mem::forget(child);
    Ended {
        code: libc::WIFEXITED(status).then(|| libc::WEXITSTATUS(status)),
        stderr: std::fs::read_to_string(err_path).unwrap_or_default(),
        elapsed: start.elapsed(),
        max_rss_kib: rss,
    }
}

/// Processes of group `pgid` that are alive (not zombies).
fn alive_in_group(pgid: &str) -> Vec<String> {
    let mut alive = Vec::new();
    for entry in std::fs::read_dir("/proc").expect("/proc").flatten() {
        let Ok(stat) = std::fs::read_to_string(entry.path().join("stat")) else {
            continue;
        };
        // Fields after the command name, which is in parentheses.
        let Some((_, rest)) = stat.rsplit_once(") ") else {
            continue;
        };
        let fields: Vec<&str> = rest.split(' ').collect();
        if fields.len() > 2 && fields[2] == pgid && fields[0] != "Z" {
            alive.push(stat);
        }
    }
    alive
}

/// One second after drivepref ended, nothing of the teacher's group is left.
fn assert_group_gone(dir: &Path) {
    let pgid = std::fs::read_to_string(dir.join("pgid")).expect("the teacher started");
    std::thread::sleep(Duration::from_secs(1));
    let alive = alive_in_group(pgid.trim());
    assert!(alive.is_empty(), "teacher processes left: {alive:?}");
}

/// The answers journalled, in order.
fn journalled(journal: &Path) -> Vec<String> {
    std::fs::read_to_string(journal)
        .unwrap_or_default()
        .lines()
        .filter_map(|l| serde_json::from_str::<serde_json::Value>(l).ok())
        .filter(|v| v["type"] == "answer")
        .filter_map(|v| v["answer"].as_str().map(str::to_string))
        .collect()
}

fn oracle_args<'a>(
    teacher: &'a str,
    journal: &'a Path,
    queries: &'a str,
    extra: &[&'a str],
) -> Vec<&'a str> {
    // Active synthesis: its first query comes at once (the default method plans its library
    // of drives first), so the timings below measure the teacher's handling alone.
    let mut args = vec![
        "oracle",
        "--method",
        "synthesis",
        "--teacher",
        teacher,
        "--queries",
        queries,
        "--session",
        journal.to_str().expect("utf-8"),
    ];
    args.extend_from_slice(extra);
    args
}

/// The run fails with exit 2 and one line containing `said`; the group is gone; every answer
/// journalled is the teacher's reply to that very query.
fn fails_cleanly(mode: &str, at: usize, extra: &[&str], said: &str) -> Ended {
    let dir = temp_dir(&format!("exec-{mode}"));
    let t = teacher(&dir, mode, at);
    let journal = dir.join("s.jsonl");
    let args = oracle_args(&t, &journal, "6", extra);
    let end = run_measured(&args, &dir, Duration::from_secs(30), None);
    assert_eq!(end.code, Some(2), "{mode}: {}", end.stderr);
    assert_eq!(end.stderr.lines().count(), 1, "one line: {}", end.stderr);
    assert!(end.stderr.contains(said), "{mode}: {}", end.stderr);
    let answers = journalled(&journal);
    for (k, a) in answers.iter().enumerate() {
        assert_eq!(
            a,
            PATTERN[k % 5],
            "{mode}: answer {} shifted: {answers:?}",
            k + 1
        );
    }
    assert_group_gone(&dir);
    end
}

#[test]
fn a_hang_at_a_query_stops_the_whole_group() {
    let end = fails_cleanly(
        "hang",
        3,
        &["--teacher-timeout", "2"],
        "query 3: no reply within 2.0 s",
    );
    assert!(end.elapsed < Duration::from_secs(10), "{:?}", end.elapsed);
}

#[test]
fn a_hang_at_a_likert_item_stops_the_whole_group() {
    fails_cleanly(
        "hang",
        8,
        &["--teacher-timeout", "2", "--likert"],
        "Likert item 2: no reply within 2.0 s",
    );
}

#[test]
fn a_partial_line_is_not_a_reply() {
    fails_cleanly(
        "partial",
        2,
        &["--teacher-timeout", "2"],
        "query 2: no reply within 2.0 s",
    );
}

#[test]
fn a_teacher_that_ignores_end_is_stopped() {
    let dir = temp_dir("exec-ignore-end");
    let t = teacher(&dir, "ignore-end", 0);
    let journal = dir.join("s.jsonl");
    let end = run_measured(
        &oracle_args(&t, &journal, "4", &[]),
        &dir,
        Duration::from_secs(30),
        None,
    );
    assert_eq!(end.code, Some(0), "{}", end.stderr);
    assert_eq!(journalled(&journal), PATTERN[..4]);
    assert_group_gone(&dir);
}

#[test]
fn an_early_reply_is_a_protocol_error_and_nothing_is_journalled_from_it() {
    fails_cleanly(
        "early",
        0,
        &[],
        "query 1: received \"{\\\"answer\\\":\\\"B\\\"}\" before the request was sent",
    );
}

#[test]
fn a_second_reply_is_a_protocol_error_and_answers_do_not_shift() {
    let end = fails_cleanly("twice", 0, &[], "one reply per request");
    assert!(
        end.stderr.contains("right after the reply") || end.stderr.contains("before the request"),
        "{}",
        end.stderr
    );
}

#[test]
fn a_second_reply_to_the_last_query_fails_the_run_too() {
    // One query: its extra line is seen right behind the reply, or at the latest when `end` is
    // about to be sent.
    let dir = temp_dir("exec-twice-last");
    let t = teacher(&dir, "twice", 0);
    let journal = dir.join("s.jsonl");
    let end = run_measured(
        &oracle_args(&t, &journal, "1", &[]),
        &dir,
        Duration::from_secs(30),
        None,
    );
    assert_eq!(end.code, Some(2), "{}", end.stderr);
    assert!(
        end.stderr.contains("(one reply per request"),
        "{}",
        end.stderr
    );
    // Seen right behind the reply, nothing is journalled from it; seen only when `end` is about
    // to be sent, the reply to the query (A) is already journalled, as it should be: the extra
    // line (B) never is, so no answer shifts.
    let answers = journalled(&journal);
    assert!(
        answers.is_empty() || answers == ["A"],
        "{answers:?}: only the reply to query 1, never the extra line"
    );
    assert_group_gone(&dir);
}

#[test]
fn a_reply_that_is_not_utf8_says_so() {
    fails_cleanly("nonutf8", 2, &[], "query 2: a reply line that is not UTF-8");
}

#[test]
fn an_exit_is_reported_with_its_status_while_a_child_holds_the_pipe() {
    let end = fails_cleanly(
        "exit1",
        2,
        &["--teacher-timeout", "20"],
        "query 2: the teacher exited with status 1",
    );
    assert!(end.elapsed < Duration::from_secs(5), "{:?}", end.elapsed);
}

#[test]
fn a_reply_line_without_end_fails_at_once_in_bounded_memory() {
    let end = fails_cleanly(
        "huge",
        2,
        &["--teacher-timeout", "30"],
        "query 2: a reply line longer than 65536 bytes",
    );
    assert!(end.elapsed < Duration::from_secs(10), "{:?}", end.elapsed);
    assert!(
        end.max_rss_kib < 64 * 1024,
        "peak RSS {} KiB",
        end.max_rss_kib
    );
}

#[test]
fn a_teacher_that_never_reads_ends_within_the_timeout_in_bounded_memory() {
    let dir = temp_dir("exec-yes");
    let journal = dir.join("s.jsonl");
    let t = r#"exec:yes '{"answer": "A"}'"#;
    let args = oracle_args(t, &journal, "60", &["--teacher-timeout", "2"]);
    let end = run_measured(&args, &dir, Duration::from_secs(30), None);
    assert_eq!(end.code, Some(2), "{}", end.stderr);
    assert_eq!(end.stderr.lines().count(), 1, "{}", end.stderr);
    assert!(end.elapsed < Duration::from_secs(4), "{:?}", end.elapsed);
    assert!(
        end.max_rss_kib < 64 * 1024,
        "peak RSS {} KiB",
        end.max_rss_kib
    );
    assert!(journalled(&journal).is_empty());
}

#[test]
fn a_teacher_that_reads_nothing_and_says_nothing_times_out() {
    // `sleep` never reads: the requests fill the pipe, then a write would block for ever.
    let dir = temp_dir("exec-sleep");
    let journal = dir.join("s.jsonl");
    let args = oracle_args(
        "exec:sleep 1000",
        &journal,
        "60",
        &["--teacher-timeout", "1"],
    );
    let end = run_measured(&args, &dir, Duration::from_secs(30), None);
    assert_eq!(end.code, Some(2), "{}", end.stderr);
    assert!(
        end.stderr.contains("no reply within 1.0 s"),
        "{}",
        end.stderr
    );
    assert!(end.elapsed < Duration::from_secs(4), "{:?}", end.elapsed);
}

#[test]
fn ctrl_c_during_a_hang_stops_the_teacher() {
    let dir = temp_dir("exec-sigint");
    let t = teacher(&dir, "hang", 2);
    let journal = dir.join("s.jsonl");
    let args = oracle_args(&t, &journal, "6", &["--teacher-timeout", "60"]);
    let end = run_measured(
        &args,
        &dir,
        Duration::from_secs(30),
        Some(Duration::from_secs(2)),
    );
    assert_eq!(end.code, Some(130), "{}", end.stderr);
    assert!(end.elapsed < Duration::from_secs(5), "{:?}", end.elapsed);
    assert_eq!(journalled(&journal), PATTERN[..1]);
    assert_group_gone(&dir);
}

/// Each experiment run starts its own teacher, each writing its group to its own directory.
fn experiment_teacher(dir: &Path, mode: &str) -> String {
    let script = dir.join("per-run.sh");
    std::fs::write(
        &script,
        format!(
            "d=$(mktemp -d {}/run.XXXXXX)\nexec sh {SCRIPT} \"$d\" {mode} 3\n",
            dir.display()
        ),
    )
    .expect("script");
    format!("exec:sh {}", script.display())
}

fn experiment_groups_gone(dir: &Path) {
    std::thread::sleep(Duration::from_secs(1));
    let mut started = 0;
    for run in std::fs::read_dir(dir).expect("dir").flatten() {
        if let Ok(pgid) = std::fs::read_to_string(run.path().join("pgid")) {
            started += 1;
            let alive = alive_in_group(pgid.trim());
            assert!(alive.is_empty(), "teacher processes left: {alive:?}");
        }
    }
    assert!(started > 0, "no teacher started");
}

/// `experiment --runs 4 --jobs 2` whose every teacher hangs at its third request, with reply
/// timeout `timeout` (seconds) and, with `signal_after`, a Ctrl-C then; its directory.
fn hanging_experiment(
    name: &str,
    timeout: &str,
    signal_after: Option<Duration>,
) -> (Ended, PathBuf) {
    let dir = temp_dir(name);
    let t = experiment_teacher(&dir, "hang");
    let out = dir.join("results");
    let args = [
        "experiment",
        "--teacher",
        &t,
        "--methods",
        "active",
        "--runs",
        "4",
        "--jobs",
        "2",
        "--queries",
        "5",
        "--checkpoints",
        "5",
        "--teacher-timeout",
        timeout,
        "--quiet",
        "--out",
        out.to_str().expect("utf-8"),
    ];
    let end = run_measured(&args, &dir, Duration::from_secs(60), signal_after);
    (end, dir)
}

#[test]
fn an_experiment_whose_teachers_hang_leaves_none() {
    let (end, dir) = hanging_experiment("exec-experiment", "2", None);
    assert_eq!(end.code, Some(2), "{}", end.stderr);
    experiment_groups_gone(&dir);
}

#[test]
fn ctrl_c_stops_an_experiment_and_its_teachers() {
    let (end, dir) =
        hanging_experiment("exec-experiment-sigint", "60", Some(Duration::from_secs(3)));
    assert_eq!(end.code, Some(130), "{}", end.stderr);
    assert!(end.elapsed < Duration::from_secs(8), "{:?}", end.elapsed);
    experiment_groups_gone(&dir);
}

/// A teacher that exits at once closes its output a moment before its exit status is known: the
/// error names the status every time, not sometimes "closed its output" (seen in CI).
#[test]
fn a_teacher_that_exits_at_once_is_reported_with_its_status_every_time() {
    for i in 0..20 {
        let out = run(&["oracle", "--teacher", "exec:exit 1", "--queries", "3"]);
        assert_eq!(out.status.code(), Some(2), "{i}: {}", stderr(&out));
        let err = stderr(&out);
        assert!(
            err.contains("the teacher exited with status 1"),
            "run {i}: {err}"
        );
    }
}
