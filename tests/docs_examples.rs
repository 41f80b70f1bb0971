//! Every example in README.md, CONTRIBUTING.md and docs/*.md is run and its shown output checked
//! (issue 21). The convention (CONTRIBUTING.md, "Examples in the documentation"):
//!
//! - A fenced block whose first line starts with `$ drivepref` or `drivepref` is an example.
//! - `$ CMD` lines are commands (a line ending in `\` continues on the next); the lines after a
//!   command, up to the next `$ ` line, are its shown output. Each shown line must be a line of
//!   the command's stdout + stderr, in order (lines may be left out between them); `…` in a shown
//!   line matches any text, and a line that is only `…` marks lines left out.
//! - A block whose first line is `drivepref …` (no `$`) is a list of commands without shown output.
//! - A command exits 0 unless its line ends in `# exit N`.
//! - The fence's info string may say `interactive` (listed, never run: the TUI), `long` (run only
//!   with `DRIVEPREF_DOCS_LONG=1`, as `scripts/check-docs-long` does) and `python3` (skipped, with
//!   a message, when python3 is missing).
//! - `DRIVEPREF_DOCS_FILTER=TEXT` runs only the blocks whose place (`docs/results.md:120`) or
//!   first command contains TEXT.
//!
//! Each block runs in a fresh directory holding symlinks to the crate root's `config.toml`,
//! `docs/`, `examples/` and `scenarios/`, so relative paths (`examples/teacher.py`,
//! `docs/examples/…`) work and what a command writes stays there; `drivepref` on the PATH is the
//! binary under test.

use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const ROOT: &str = env!("CARGO_MANIFEST_DIR");
const BIN: &str = env!("CARGO_BIN_EXE_drivepref");

/// One command of an example and what the documentation shows it printing.
#[derive(Clone, Debug, PartialEq)]
struct Step {
    command: String,
    exit: i32,
    shown: Vec<String>,
}

/// One example block.
#[derive(Clone, Debug, PartialEq)]
struct Block {
    /// `file:line` of the opening fence.
    at: String,
    interactive: bool,
    long: bool,
    python3: bool,
    steps: Vec<Step>,
}

/// The fenced blocks of a Markdown text: (line of the opening fence, info string, lines).
fn fenced_blocks(text: &str) -> Vec<(usize, String, Vec<String>)> {
    let mut out = Vec::new();
    let mut open: Option<(usize, String, Vec<String>)> = None;
    for (i, line) in text.lines().enumerate() {
        let trimmed = line.trim_start();
        match open.take() {
            None => {
                if let Some(info) = trimmed.strip_prefix("```") {
                    open = Some((i + 1, info.trim().to_string(), Vec::new()));
                }
            }
            Some((at, info, mut lines)) => {
                if trimmed.trim_end() == "```" {
                    out.push((at, info, lines));
                } else {
                    lines.push(line.to_string());
                    open = Some((at, info, lines));
                }
            }
        }
    }
    out
}

/// The expected exit code of a command line: `# exit N` at its end, else 0.
fn expected_exit(command: &str) -> i32 {
    command
        .rsplit_once("# exit ")
        .and_then(|(_, n)| n.trim().parse().ok())
        .unwrap_or(0)
}

/// Joins a command's continuation lines (`\` at the end) starting at `lines[*i]`.
fn take_command(first: &str, lines: &[String], i: &mut usize) -> String {
    let mut command = first.to_string();
    // The backslash and newline stay: `sh` reads them as one line.
    while command.trim_end().ends_with('\\') && *i < lines.len() {
        command = format!("{command}\n{}", lines[*i]);
        *i += 1;
    }
    command
}

/// The example in a fenced block, if it is one.
fn parse_block(at: String, info: &str, lines: &[String]) -> Option<Block> {
    let first = lines.first()?;
    if !(first.starts_with("$ drivepref") || first.starts_with("drivepref")) {
        return None;
    }
    let flags: Vec<&str> = info.split([' ', ',']).collect();
    let mut steps: Vec<Step> = Vec::new();
    let mut i = 0;
    let prompted = first.starts_with("$ ");
    while i < lines.len() {
        let line = &lines[i];
        i += 1;
        if prompted {
            if let Some(cmd) = line.strip_prefix("$ ") {
                let command = take_command(cmd, lines, &mut i);
                let exit = expected_exit(&command);
                steps.push(Step {
                    command,
                    exit,
                    shown: Vec::new(),
                });
            } else if let Some(step) = steps.last_mut() {
                step.shown.push(line.trim_end().to_string());
            }
        } else if !line.trim().is_empty() && !line.trim_start().starts_with('#') {
            let command = take_command(line, lines, &mut i);
            let exit = expected_exit(&command);
            steps.push(Step {
                command,
                exit,
                shown: Vec::new(),
            });
        }
    }
    Some(Block {
        at,
        interactive: flags.contains(&"interactive"),
        long: flags.contains(&"long"),
        python3: flags.contains(&"python3"),
        steps,
    })
}

/// Whether `actual` matches `shown`, where each `…` in `shown` matches any text.
fn line_matches(shown: &str, actual: &str) -> bool {
    let parts: Vec<&str> = shown.split('…').collect();
    if parts.len() == 1 {
        return shown == actual;
    }
    let (first, last) = (parts[0], parts[parts.len() - 1]);
    if !actual.starts_with(first) {
        return false;
    }
    let mut rest = &actual[first.len()..];
    for part in &parts[1..parts.len() - 1] {
        match rest.find(part) {
            Some(k) => rest = &rest[k + part.len()..],
            None => return false,
        }
    }
    rest.len() >= last.len() && rest.ends_with(last)
}

/// Checks that every shown line (blank lines and lone `…` aside) is a line of `actual`, in
/// order. Returns the first shown line that is not.
fn check_output(shown: &[String], actual: &str) -> Result<(), String> {
    let lines: Vec<&str> = actual.lines().map(str::trim_end).collect();
    let mut at = 0;
    for s in shown {
        let s = s.trim_end();
        if s.trim().is_empty() || s.trim() == "…" {
            continue;
        }
        match lines[at..].iter().position(|a| line_matches(s, a)) {
            Some(k) => at += k + 1,
            None => return Err(s.to_string()),
        }
    }
    Ok(())
}

/// Every example of the documentation, in file order.
fn examples() -> Vec<Block> {
    let mut files = vec![
        PathBuf::from(ROOT).join("README.md"),
        PathBuf::from(ROOT).join("CONTRIBUTING.md"),
    ];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(Path::new(ROOT).join("docs"))
        .map(|d| {
            d.filter_map(|e| e.ok().map(|e| e.path()))
                .filter(|p| p.extension().is_some_and(|x| x == "md"))
                .collect()
        })
        .unwrap_or_default();
    docs.sort();
    files.extend(docs);
    let mut out = Vec::new();
    for file in files {
        let Ok(text) = std::fs::read_to_string(&file) else {
            continue;
        };
        let name = file
            .strip_prefix(ROOT)
            .unwrap_or(&file)
            .display()
            .to_string();
        for (line, info, lines) in fenced_blocks(&text) {
            if let Some(b) = parse_block(format!("{name}:{line}"), &info, &lines) {
                out.push(b);
            }
        }
    }
    out
}

/// What an example may read from the crate root; nothing else is linked, so that an example
/// never writes into a checkout's own `sessions/` or `results/`.
const LINKED: [&str; 4] = ["config.toml", "docs", "examples", "scenarios"];

/// A fresh directory with a symlink to each of [`LINKED`] in the crate root.
fn scratch(n: usize) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("drivepref-docs-{}-{n}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("scratch dir");
    for name in LINKED {
        std::os::unix::fs::symlink(Path::new(ROOT).join(name), dir.join(name)).expect("symlink");
    }
    dir
}

/// Runs `command` with `sh -c` in `dir`; its exit code and stdout + stderr.
fn run(dir: &Path, command: &str, limit: Duration) -> (i32, String) {
    let bin_dir = Path::new(BIN).parent().expect("binary dir");
    let path = format!(
        "{}:{}",
        bin_dir.display(),
        std::env::var("PATH").unwrap_or_default()
    );
    let out_path = dir.join(".docs-example-output");
    let out = std::fs::File::create(&out_path).expect("output file");
    let mut child = Command::new("sh")
        .arg("-c")
        .arg(command)
        .current_dir(dir)
        .env("PATH", path)
        .env("NO_COLOR", "1")
        .stdin(Stdio::null())
        .stdout(out.try_clone().expect("output file"))
        .stderr(out)
        .spawn()
        .expect("sh");
    let start = Instant::now();
    let code = loop {
        if let Some(status) = child.try_wait().expect("wait") {
            break status.code().unwrap_or(-1);
        }
        if start.elapsed() > limit {
            let _ = child.kill();
            let _ = child.wait();
            break -2;
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let text = String::from_utf8_lossy(&std::fs::read(&out_path).unwrap_or_default()).into_owned();
    (code, text)
}

fn has_python3() -> bool {
    Command::new("python3")
        .arg("--version")
        .output()
        .is_ok_and(|o| o.status.success())
}

#[test]
fn every_example_in_the_docs_runs_and_prints_what_it_shows() {
    let long = std::env::var("DRIVEPREF_DOCS_LONG").is_ok_and(|v| v == "1");
    // `DRIVEPREF_DOCS_FILTER=TEXT`: only the blocks whose place (`docs/results.md:120`) or first
    // command contains TEXT.
    let filter = std::env::var("DRIVEPREF_DOCS_FILTER").unwrap_or_default();
    let blocks = examples();
    assert!(
        blocks.len() >= 10,
        "only {} example blocks found",
        blocks.len()
    );
    let (mut ran, mut commands, mut interactive, mut skipped_long) = (0, 0, Vec::new(), 0);
    let mut failures = Vec::new();
    let python = has_python3();
    let start = Instant::now();
    for (n, block) in blocks.iter().enumerate() {
        let first = block.steps.first().map_or("", |s| s.command.as_str());
        if !(block.at.contains(&filter) || first.contains(&filter)) {
            continue;
        }
        if block.interactive {
            interactive.push(block.at.clone());
            continue;
        }
        if block.long && !long {
            skipped_long += 1;
            continue;
        }
        if block.python3 && !python {
            eprintln!("{}: skipped, python3 is missing", block.at);
            continue;
        }
        ran += 1;
        let dir = scratch(n);
        let limit = Duration::from_secs(if block.long { 3600 } else { 300 });
        for step in &block.steps {
            commands += 1;
            let t = Instant::now();
            let (code, output) = run(&dir, &step.command, limit);
            eprintln!(
                "{}: {:.1} s: {}",
                block.at,
                t.elapsed().as_secs_f64(),
                step.command.lines().next().unwrap_or("")
            );
            if code != step.exit {
                failures.push(format!(
                    "{}: `{}` exited {code}, the docs say {}\n{output}",
                    block.at, step.command, step.exit
                ));
                break;
            }
            if let Err(line) = check_output(&step.shown, &output) {
                failures.push(format!(
                    "{}: `{}` did not print the shown line\n  {line}\nit printed:\n{output}",
                    block.at, step.command
                ));
                break;
            }
        }
        let _ = std::fs::remove_dir_all(&dir);
    }
    eprintln!(
        "docs examples: {ran} blocks run ({commands} commands) in {:.1} s; {} interactive, listed, \
         not run: {}; {skipped_long} long{}",
        start.elapsed().as_secs_f64(),
        interactive.len(),
        interactive.join(", "),
        if long {
            " (run)"
        } else {
            " not run (scripts/check-docs-long runs them)"
        }
    );
    assert!(failures.is_empty(), "{}", failures.join("\n\n"));
}

/// GitHub's anchor of a heading: lower case, punctuation dropped, spaces as hyphens.
fn anchor(heading: &str) -> String {
    heading
        .trim()
        .to_lowercase()
        .chars()
        .filter_map(|c| match c {
            ' ' => Some('-'),
            c if c.is_alphanumeric() || c == '-' || c == '_' => Some(c),
            _ => None,
        })
        .collect()
}

/// The anchors of a Markdown file's headings (outside code blocks).
fn anchors(text: &str) -> Vec<String> {
    let mut fenced = false;
    let mut out = Vec::new();
    for line in text.lines() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
        } else if !fenced && line.starts_with('#') {
            out.push(anchor(line.trim_start_matches('#')));
        }
    }
    out
}

#[test]
fn links_between_the_docs_point_at_files_and_headings_that_exist() {
    let mut files = vec!["README.md".to_string(), "CONTRIBUTING.md".to_string()];
    for e in std::fs::read_dir(Path::new(ROOT).join("docs"))
        .expect("docs/")
        .flatten()
    {
        let name = e.file_name().to_string_lossy().into_owned();
        if name.ends_with(".md") {
            files.push(format!("docs/{name}"));
        }
    }
    let mut bad = Vec::new();
    for file in &files {
        let text = std::fs::read_to_string(Path::new(ROOT).join(file)).expect("doc");
        let base = Path::new(file).parent().unwrap_or(Path::new(""));
        let mut rest = text.as_str();
        while let Some(k) = rest.find("](") {
            rest = &rest[k + 2..];
            let Some(end) = rest.find(')') else { break };
            let target = &rest[..end];
            if target.contains("://") || target.starts_with("mailto:") {
                continue;
            }
            let (path, frag) = target.split_once('#').unwrap_or((target, ""));
            let resolved = if path.is_empty() {
                PathBuf::from(file)
            } else {
                base.join(path)
            };
            let full = Path::new(ROOT).join(&resolved);
            if !full.exists() {
                bad.push(format!("{file}: link to a missing file: {target}"));
                continue;
            }
            if !frag.is_empty() {
                let body = std::fs::read_to_string(&full).unwrap_or_default();
                if !anchors(&body).iter().any(|a| a == frag) {
                    bad.push(format!("{file}: link to a missing heading: {target}"));
                }
            }
        }
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
}

#[test]
fn readme_stays_short() {
    let text = std::fs::read_to_string(Path::new(ROOT).join("README.md")).expect("README");
    let n = text.lines().count();
    assert!(n <= 250, "README.md has {n} lines; the limit is 250");
}

// The checker itself must be able to fail.

#[test]
fn a_shown_line_that_was_not_printed_fails() {
    let actual = "query   1  m=0.5\nfinal: m=0.9 median_ms=12.3\n";
    let ok = |shown: &[&str]| {
        check_output(
            &shown.iter().map(|s| s.to_string()).collect::<Vec<_>>(),
            actual,
        )
    };
    assert_eq!(ok(&["final: m=0.9 median_ms=…"]), Ok(()));
    assert_eq!(ok(&["…", "query   1  m=0.5", "", "final: …"]), Ok(()));
    assert_eq!(
        ok(&["final: m=0.8 median_ms=…"]).unwrap_err(),
        "final: m=0.8 median_ms=…"
    );
    // Out of order fails; a part of a line is not the line.
    assert!(ok(&["final: m=0.9 median_ms=12.3", "query   1  m=0.5"]).is_err());
    assert!(ok(&["final: m=0.9"]).is_err());
    assert!(line_matches("a…c…e", "abcde"));
    assert!(!line_matches("a…c…e", "abde"));
    assert!(!line_matches("ab…ba", "aba"));
}

#[test]
fn blocks_are_read_as_documented() {
    let text = "text\n```console\n$ drivepref oracle --queries 2 \\\n  --seed 3\nline one\n\n$ drivepref x # exit 2\nerror: y\n```\n```sh interactive\ndrivepref run\n# a comment\ndrivepref run --seed 7\n```\n```text\nnot drivepref\n```\n";
    let blocks: Vec<Block> = fenced_blocks(text)
        .into_iter()
        .filter_map(|(at, info, lines)| parse_block(format!("t:{at}"), &info, &lines))
        .collect();
    assert_eq!(blocks.len(), 2);
    assert_eq!(blocks[0].at, "t:2");
    assert_eq!(blocks[0].steps.len(), 2);
    assert_eq!(
        blocks[0].steps[0].command,
        "drivepref oracle --queries 2 \\\n  --seed 3"
    );
    assert_eq!(blocks[0].steps[0].shown, ["line one", ""]);
    assert_eq!(blocks[0].steps[1].exit, 2);
    assert!(blocks[1].interactive && !blocks[1].long);
    assert_eq!(blocks[1].steps.len(), 2);
    assert!(
        blocks[1]
            .steps
            .iter()
            .all(|s| s.shown.is_empty() && s.exit == 0)
    );
}
