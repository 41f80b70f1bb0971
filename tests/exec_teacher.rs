//! External teachers (`--teacher exec:CMD`) through the real binary: the example teacher end to
//! end with a Likert phase; and teachers that reply garbage, reply late, exit mid-run or rate 9,
//! each giving exit 2 and one line, and a resume that continues without losing an answer.

mod common;
use common::*;
use std::path::{Path, PathBuf};
use std::process::Command;

fn has_python() -> bool {
    Command::new("python3")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success())
}

/// A shell teacher in `dir`: answers A and rates 4, but the first time it runs (no `MARK` file)
/// it misbehaves as `first_time` says once `after` queries (or ratings) are answered.
fn shell_teacher(dir: &Path, first_time: &str, after: usize) -> String {
    let script = format!(
        r#"cd "{dir}"
read -r hello
n=0
while read -r line; do
  case "$line" in
    *'"type":"query"'*|*'"type":"likert"'*)
      n=$((n+1))
      if [ ! -e MARK ] && [ $n -gt {after} ]; then touch MARK; {first_time}; fi
      case "$line" in
        *'"type":"query"'*) echo '{{"answer":"A"}}' ;;
        *) echo '{{"rating":4}}' ;;
      esac ;;
    *) exit 0 ;;
  esac
done
"#,
        dir = dir.display()
    );
    let path = dir.join("teacher.sh");
    std::fs::write(&path, script).expect("write teacher");
    format!("exec:sh {}", path.display())
}

fn answers(journal: &Path) -> Vec<String> {
    std::fs::read_to_string(journal)
        .expect("journal")
        .lines()
        .filter(|l| l.contains(r#""type":"answer""#) || l.contains(r#""type":"likert""#))
        .map(|l| {
            // Without the timing field, every other field is a function of the answers.
            let mut v: serde_json::Value = serde_json::from_str(l).expect("json");
            v.as_object_mut().map(|o| o.remove("response_ms"));
            v.to_string()
        })
        .collect()
}

fn oracle(teacher: &str, journal: &Path, extra: &[&str]) -> std::process::Output {
    let mut args = vec![
        "oracle",
        "--teacher",
        teacher,
        "--queries",
        "6",
        "--session",
        journal.to_str().expect("utf-8"),
    ];
    args.extend_from_slice(extra);
    run(&args)
}

/// The failure is one line naming `what`, exit 2; the answers given are kept, and a resume
/// finishes the session with them as the first answers.
fn fails_then_resumes(first_time: &str, after: usize, extra: &[&str], what: &str, said: &str) {
    let dir = temp_dir("exec-teacher");
    let teacher = shell_teacher(&dir, first_time, after);
    let journal: PathBuf = dir.join("s.jsonl");
    let out = oracle(&teacher, &journal, extra);
    let err = stderr(&out);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert_eq!(err.lines().count(), 1, "one line: {err}");
    assert!(err.contains(what) && err.contains(said), "{err}");
    let before = answers(&journal);
    let resumed = run(&["oracle", "--resume", journal.to_str().expect("utf-8")]);
    assert!(resumed.status.success(), "{}", stderr(&resumed));
    let after_resume = answers(&journal);
    assert_eq!(after_resume[..before.len()], before[..], "answers kept");
    let verify = run(&["replay", "--verify", journal.to_str().expect("utf-8")]);
    assert!(verify.status.success(), "{}", stderr(&verify));
    // With --likert, the last line counts the items rated (perturbations that look the same as
    // w*'s are not shown).
    let likert_items = String::from_utf8_lossy(&resumed.stdout)
        .lines()
        .find_map(|l| l.strip_prefix("likert: n="))
        .and_then(|rest| rest.split(' ').next()?.parse::<usize>().ok());
    assert_eq!(likert_items.is_some(), extra.contains(&"--likert"));
    let expected = 6 + likert_items.unwrap_or(0);
    assert_eq!(after_resume.len(), expected, "every answer and rating once");
}

#[test]
fn a_teacher_that_replies_garbage() {
    fails_then_resumes(
        "echo garbage; continue",
        2,
        &[],
        "query 3",
        "received \"garbage\"",
    );
}

#[test]
fn a_teacher_that_replies_late() {
    fails_then_resumes(
        "sleep 3",
        1,
        &["--teacher-timeout", "0.5"],
        "query 2",
        "no reply within 0.5 s",
    );
}

#[test]
fn a_teacher_that_exits_mid_run() {
    fails_then_resumes("exit 3", 3, &[], "query 4", "exited");
}

#[test]
fn a_teacher_that_rates_nine() {
    fails_then_resumes(
        "echo '{\"rating\":9}'; continue",
        8,
        &["--likert"],
        "Likert item 3",
        "expected {\"rating\": 1 … 7}",
    );
}

#[test]
fn a_command_that_cannot_start_is_one_line() {
    let dir = temp_dir("exec-missing");
    let out = oracle("exec:", &dir.join("s.jsonl"), &[]);
    assert_eq!(out.status.code(), Some(2));
    assert!(stderr(&out).contains("needs a command"), "{}", stderr(&out));
}

#[test]
fn the_example_teacher_end_to_end_with_a_likert_phase() {
    if !has_python() {
        eprintln!("skipped: python3 is not installed (.ci/run installs it)");
        return;
    }
    let dir = temp_dir("exec-example");
    let journal = dir.join("s.jsonl");
    let example = concat!(env!("CARGO_MANIFEST_DIR"), "/examples/teacher.py");
    let teacher = format!("exec:python3 {example}");
    let out = run(&[
        "oracle",
        "--teacher",
        &teacher,
        "--queries",
        "10",
        "--likert",
        "--session",
        journal.to_str().expect("utf-8"),
    ]);
    let text = stdout(&out);
    assert!(out.status.success(), "{}", stderr(&out));
    let last = text.lines().last().unwrap_or("");
    assert!(
        last.starts_with("likert: n=30 ") && last.contains("rules_broken="),
        "{last}"
    );
    let verify = run(&["replay", "--verify", journal.to_str().expect("utf-8")]);
    assert!(verify.status.success(), "{}", stderr(&verify));
    assert_eq!(answers(&journal).len(), 10 + 30);
}
