//! The library's layers, as ARCHITECTURE.md draws them, checked over the code: every path
//! `crate::m` in a top-level module of `src/` (outside its `#[cfg(test)]` module and comments)
//! names a module of a lower layer, or of the same layer without a circle. The binary's
//! `src/cli/` and `src/main.rs` are the top face and may use anything.

use std::collections::{BTreeMap, BTreeSet};
use std::path::{Path, PathBuf};

/// The layers, lowest first. A module may use the modules of its own layer (if no circle forms)
/// and of every layer below.
const LAYERS: &[&[&str]] = &[
    // Leaf utilities.
    &["range", "input_error", "rng", "stats", "setting"],
    // The seam: dynamics, features, limits, scenarios.
    &["world"],
    // The posterior over w.
    &["reward"],
    &["optim"],
    &["plan", "plot_frame"],
    // Query generators.
    &["query"],
    // The loop (Alg. 1).
    &["elicit"],
    &["likert", "relative"],
    &["teacher"],
    // Settings composed; the journal records them.
    &["tui_settings", "config"],
    &["session"],
    &["oracle"],
    &["experiment", "drive", "plan_check"],
    // The terminal face.
    &["tui"],
];

fn layer_of(module: &str) -> Option<usize> {
    LAYERS.iter().position(|l| l.contains(&module))
}

/// The top-level modules a piece of source names through `crate::`, with their 1-based lines:
/// comments and everything from a line starting `#[cfg(test)]` on (the test module) are skipped.
fn crate_paths(source: &str) -> Vec<(String, usize)> {
    let mut found = Vec::new();
    for (i, line) in source.lines().enumerate() {
        if line.starts_with("#[cfg(test)]") {
            break;
        }
        let code = line.split("//").next().unwrap_or("");
        let mut rest = code;
        while let Some(at) = rest.find("crate::") {
            rest = &rest[at + "crate::".len()..];
            if let Some(group) = rest.strip_prefix('{') {
                // `use crate::{a::x, b};`
                let inner = group.split('}').next().unwrap_or("");
                for item in inner.split(',') {
                    let name = ident(item.trim());
                    if !name.is_empty() {
                        found.push((name, i + 1));
                    }
                }
            } else {
                let name = ident(rest);
                if !name.is_empty() {
                    found.push((name, i + 1));
                }
            }
        }
    }
    found
}

fn ident(s: &str) -> String {
    s.chars()
        .take_while(|c| c.is_ascii_alphanumeric() || *c == '_')
        .collect()
}

/// The top-level module a file of `src/` belongs to (None for the binary's files).
fn module_of(src: &Path, file: &Path) -> Option<String> {
    let rel = file.strip_prefix(src).ok()?;
    let first = rel.components().next()?.as_os_str().to_string_lossy();
    let name = first.trim_end_matches(".rs").to_string();
    (!matches!(name.as_str(), "cli" | "main" | "lib")).then_some(name)
}

fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = std::fs::read_dir(dir)
        .expect("src is readable")
        .map(|e| e.expect("entry").path())
        .collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// Every edge between two top-level modules, with one place it is written.
type Edges = BTreeMap<(String, String), String>;

fn edges_of(files: &[(String, String, String)]) -> Edges {
    let mut edges = Edges::new();
    for (module, shown, text) in files {
        for (target, line) in crate_paths(text) {
            if &target != module {
                edges
                    .entry((module.clone(), target))
                    .or_insert_with(|| format!("{shown}:{line}"));
            }
        }
    }
    edges
}

/// What breaks the layering: an unknown module, an upward arrow, or a circle.
fn violations(edges: &Edges) -> Vec<String> {
    let mut bad = Vec::new();
    for ((from, to), at) in edges {
        match (layer_of(from), layer_of(to)) {
            (Some(a), Some(b)) if b > a => bad.push(format!(
                "{at}: `{from}` (layer {a}) uses `{to}` (layer {b}), above it"
            )),
            (None, _) => bad.push(format!("{at}: `{from}` is in no layer of tests/layers.rs")),
            (_, None) => bad.push(format!("{at}: `{to}` is in no layer of tests/layers.rs")),
            _ => {}
        }
    }
    // A circle: some module reaches itself.
    let graph: BTreeMap<&str, BTreeSet<&str>> =
        edges.keys().fold(BTreeMap::new(), |mut g, (a, b)| {
            g.entry(a.as_str()).or_default().insert(b.as_str());
            g
        });
    for start in graph.keys() {
        let mut stack: Vec<Vec<&str>> = vec![vec![start]];
        let mut seen = BTreeSet::new();
        while let Some(path) = stack.pop() {
            let last = *path.last().expect("non-empty");
            for next in graph.get(last).into_iter().flatten() {
                if next == start {
                    let mut circle = path.clone();
                    circle.push(next);
                    bad.push(format!("circle: {}", circle.join(" -> ")));
                } else if seen.insert(*next) {
                    let mut p = path.clone();
                    p.push(next);
                    stack.push(p);
                }
            }
        }
    }
    bad.sort();
    bad.dedup();
    bad
}

#[test]
fn imports_run_downward_and_form_no_circle() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut paths = Vec::new();
    rust_files(&src, &mut paths);
    let files: Vec<(String, String, String)> = paths
        .iter()
        .filter_map(|p| {
            let module = module_of(&src, p)?;
            let text = std::fs::read_to_string(p).expect("readable");
            Some((module, p.display().to_string(), text))
        })
        .collect();
    assert!(files.len() > 50, "read {} files", files.len());
    let edges = edges_of(&files);
    assert!(edges.len() > 40, "found {} edges", edges.len());
    let bad = violations(&edges);
    assert!(bad.is_empty(), "layering broken:\n{}", bad.join("\n"));
}

#[test]
fn the_check_catches_an_upward_arrow_and_a_circle() {
    let file = |m: &str, text: &str| (m.to_string(), format!("src/{m}.rs"), text.to_string());
    // world (layer 1) using the TUI; config and session using each other.
    let files = [
        file("world", "use crate::tui::App;\n"),
        file("config", "use crate::{session::Header, reward};\n"),
        file("session", "fn f() { crate::config::Config::default(); }\n"),
        file(
            "reward",
            "// crate::tui in a comment\n#[cfg(test)]\nuse crate::tui;\n",
        ),
    ];
    let bad = violations(&edges_of(&files));
    assert!(
        bad.iter()
            .any(|b| b.contains("`world` (layer 1) uses `tui`")),
        "{bad:?}"
    );
    assert!(
        bad.iter()
            .any(|b| b.contains("`config` (layer 9) uses `session`")),
        "{bad:?}"
    );
    assert!(bad.iter().any(|b| b.starts_with("circle:")), "{bad:?}");
    assert!(!bad.iter().any(|b| b.contains("`reward`")), "{bad:?}");
}

/// Functions of `src/` longer than `limit` lines (from the `fn` line to its closing brace at
/// the same indentation), as `file:line name (n lines)`.
fn long_functions(file: &str, text: &str, limit: usize) -> Vec<String> {
    let lines: Vec<&str> = text.lines().collect();
    let mut long = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let body = line.trim_start();
        let indent = &line[..line.len() - body.len()];
        let signature = [
            "pub fn ",
            "fn ",
            "pub(crate) fn ",
            "pub const fn ",
            "const fn ",
        ]
        .iter()
        .find_map(|p| body.strip_prefix(p));
        let Some(rest) = signature else { continue };
        if body.ends_with(';') {
            continue;
        }
        let close = format!("{indent}}}");
        let Some(end) = lines[i..].iter().position(|l| *l == close) else {
            continue;
        };
        if end + 1 > limit {
            long.push(format!(
                "{file}:{} {} ({} lines)",
                i + 1,
                ident(rest),
                end + 1
            ));
        }
    }
    long
}

#[test]
fn no_function_is_over_120_lines() {
    let src = Path::new(env!("CARGO_MANIFEST_DIR")).join("src");
    let mut paths = Vec::new();
    rust_files(&src, &mut paths);
    let long: Vec<String> = paths
        .iter()
        .flat_map(|p| {
            let text = std::fs::read_to_string(p).expect("readable");
            long_functions(&p.display().to_string(), &text, 120)
        })
        .collect();
    assert!(long.is_empty(), "split these:\n{}", long.join("\n"));
    let sample = format!("fn short() {{\n{}}}\n", "    x();\n".repeat(130));
    assert_eq!(
        long_functions("t.rs", &sample, 120).len(),
        1,
        "the check counts"
    );
}
