//! Helpers for running the real binary.
#![allow(dead_code)]

use std::path::PathBuf;
use std::process::{Command, Output, Stdio};
use std::time::{Duration, Instant};

pub fn bin() -> PathBuf {
    PathBuf::from(env!("CARGO_BIN_EXE_drivepref"))
}

pub fn run(args: &[&str]) -> Output {
    Command::new(bin())
        .args(args)
        .env("NO_COLOR", "1")
        .output()
        .expect("the binary runs")
}

/// A 4-answer oracle journal at `path` with a whole Likert phase rated by `persona:cautious`
/// (30 ratings, then `end`), with `extra` flags.
pub fn likert_oracle_journal(path: &std::path::Path, extra: &[&str]) {
    let p = path.display().to_string();
    let mut args = vec![
        "oracle",
        "--queries",
        "4",
        "--likert",
        "--teacher",
        "persona:cautious",
        "--session",
        &p,
    ];
    args.extend_from_slice(extra);
    let out = run(&args);
    assert!(out.status.success(), "{}", stderr(&out));
}

/// Rewrite a header as journal format 2 wrote it: the format, and the world as such a journal
/// names it (`road`, read as `road-6`; make the journal with `--preset road-6`).
pub fn as_format_2(o: &mut serde_json::Map<String, serde_json::Value>) {
    o.insert("format".into(), 2.into());
    if o["config"]["world"]["model"] == "road-6" {
        o["config"]["world"]["model"] = "road".into();
    }
}

pub fn stdout(o: &Output) -> String {
    String::from_utf8_lossy(&o.stdout).into_owned()
}

pub fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

/// A fresh temporary directory under the target dir.
pub fn temp_dir(name: &str) -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join(format!(
        "{name}-{}-{}",
        std::process::id(),
        std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.as_nanos())
            .unwrap_or(0)
    ));
    std::fs::create_dir_all(&dir).expect("temp dir");
    dir
}

/// The shipped config.toml with `from` replaced by `to`, written to a temp file.
pub fn config_with(from: &str, to: &str) -> PathBuf {
    let text = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/config.toml"))
        .expect("config.toml");
    assert!(text.contains(from), "config.toml has `{from}`");
    let dir = temp_dir("config");
    let path = dir.join("bad.toml");
    std::fs::write(&path, text.replacen(from, to, 1)).expect("write");
    path
}

/// The 1-based line of `needle` in the shipped config with the replacement applied.
pub fn line_of(path: &PathBuf, needle: &str) -> usize {
    let text = std::fs::read_to_string(path).expect("read");
    text.lines()
        .position(|l| l.contains(needle))
        .expect("needle")
        + 1
}

/// m after the last answer of a `drivepref oracle` run with `args` (its `final:` line).
pub fn final_m(args: &[&str]) -> f64 {
    let o = run(args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    let out = stdout(&o);
    let last = out.lines().last().expect("final line");
    last.split_whitespace()
        .find_map(|f| f.strip_prefix("m="))
        .and_then(|v| v.parse().ok())
        .unwrap_or_else(|| panic!("no m in `{last}`"))
}

/// The `key=value` numbers of the `final:` line of a `drivepref oracle` run with `args`.
pub fn final_fields(args: &[&str]) -> std::collections::HashMap<String, f64> {
    let o = run(args);
    assert!(o.status.success(), "{args:?}: {}", stderr(&o));
    let out = stdout(&o);
    let last = out.lines().last().expect("final line").to_string();
    assert!(last.starts_with("final:"), "{last}");
    last.split_whitespace()
        .filter_map(|f| {
            let (k, v) = f.split_once('=')?;
            Some((k.to_string(), v.parse().ok()?))
        })
        .collect()
}

/// One row of an experiment's `m.csv`: the figures after `query` answers of one run (NaN where
/// not measured: the relative rewards outside the checkpoints).
pub struct MRow {
    pub method: String,
    pub setting: String,
    pub seed: u64,
    pub query: usize,
    pub m: f64,
    pub rel: f64,
    pub rel_min: f64,
    pub rel_prior: f64,
}

/// `drivepref experiment` with `args` (`--out` is added, a fresh directory named after `name`);
/// the rows of its `m.csv`.
pub fn experiment_rows(name: &str, args: &[&str]) -> Vec<MRow> {
    let out = temp_dir(name).join("out");
    let mut all = vec![
        "experiment",
        "--quiet",
        "--out",
        out.to_str().expect("utf-8"),
    ];
    all.extend_from_slice(args);
    let o = run(&all);
    assert!(o.status.success(), "{all:?}: {}{}", stdout(&o), stderr(&o));
    let text = std::fs::read_to_string(out.join("m.csv")).expect("m.csv");
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().expect("header").split(',').collect();
    let col = |name: &str| {
        header
            .iter()
            .position(|h| *h == name)
            .unwrap_or_else(|| panic!("m.csv has no column {name}"))
    };
    let [method, setting, seed, query, m, rel, rel_min, rel_prior] = [
        "method",
        "setting",
        "seed",
        "query",
        "m",
        "rel",
        "rel_min",
        "rel_prior",
    ]
    .map(col);
    lines
        .map(|l| {
            let f: Vec<&str> = l.split(',').collect();
            let num = |i: usize| f[i].parse::<f64>().unwrap_or(f64::NAN);
            MRow {
                method: f[method].to_string(),
                setting: f[setting].to_string(),
                seed: f[seed].parse().expect("seed"),
                query: f[query].parse().expect("query"),
                m: num(m),
                rel: num(rel),
                rel_min: num(rel_min),
                rel_prior: num(rel_prior),
            }
        })
        .collect()
}

/// Run with a deadline: (exit code, stderr); None if it did not finish within 10 s.
pub fn run_within(args: &[&str]) -> Option<(Option<i32>, String)> {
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

/// What `draw` puts in a `w` × `h` terminal (ratatui's TestBackend).
pub fn rendered(w: u16, h: u16, draw: impl FnOnce(&mut ratatui::Frame)) -> ratatui::buffer::Buffer {
    let mut t = ratatui::Terminal::new(ratatui::backend::TestBackend::new(w, h)).expect("terminal");
    t.draw(draw).expect("draw");
    t.backend().buffer().clone()
}

/// A buffer's text, one line per row.
pub fn text_of(buf: &ratatui::buffer::Buffer) -> String {
    let area = buf.area;
    (0..area.height)
        .map(|y| {
            (0..area.width)
                .map(|x| buf[(x, y)].symbol())
                .collect::<String>()
        })
        .collect::<Vec<_>>()
        .join("\n")
}
