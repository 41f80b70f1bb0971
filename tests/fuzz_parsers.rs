//! A mutation fuzz of every parser a user's file reaches: config, scenario file, journal line
//! and export file. Valid inputs are mutated (bytes flipped, inserted, deleted; lines dropped,
//! doubled, swapped, cut; numbers swapped for extremes) and each mutant must be accepted or
//! refused with an error, never a panic. `cargo test` runs it for a few seconds; the long mode
//! runs as long as asked and prints what it did:
//!
//! ```sh
//! DRIVEPREF_FUZZ_SECS=600 cargo test --test fuzz_parsers -- --nocapture
//! ```
//!
//! A panicking input is written to `target/tmp/fuzz-crash-<parser>.bin` to reproduce it.

mod common;
use common::*;
use drivepref::config::Config;
use drivepref::session::export::Export;
use drivepref::session::reader::parse_journal;
use drivepref::session::rebuild::{header_config, rebuild};
use drivepref::world::scenario_file::parse_scenario;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::time::{Duration, Instant};

/// splitmix64: a small, portable generator for the mutations.
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9e37_79b9_7f4a_7c15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
        z ^ (z >> 31)
    }
    fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.next() % n as u64) as usize
        }
    }
}

const EXTREMES: [&str; 12] = [
    "0",
    "-1",
    "1e308",
    "-1e308",
    "NaN",
    "inf",
    "18446744073709551615",
    "9223372036854775807",
    "99999999999999",
    "1e-320",
    "\"x\"",
    "[]",
];

/// One mutant of `seed`.
fn mutate(seed: &[u8], rng: &mut Rng) -> Vec<u8> {
    let mut b = seed.to_vec();
    for _ in 0..1 + rng.below(4) {
        match rng.below(8) {
            0 if !b.is_empty() => {
                let i = rng.below(b.len());
                b[i] ^= 1 << rng.below(8);
            }
            1 => {
                let i = rng.below(b.len() + 1);
                b.insert(i, rng.next() as u8);
            }
            2 if !b.is_empty() => {
                let i = rng.below(b.len());
                let n = 1 + rng.below(16.min(b.len() - i));
                b.drain(i..i + n);
            }
            3..=5 => {
                // A line dropped, doubled, swapped with another, or cut short.
                let text = String::from_utf8_lossy(&b).into_owned();
                let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
                if lines.is_empty() {
                    continue;
                }
                let i = rng.below(lines.len());
                match rng.below(4) {
                    0 => {
                        lines.remove(i);
                    }
                    1 => {
                        let l = lines[i].clone();
                        lines.insert(i, l);
                    }
                    2 => {
                        let j = rng.below(lines.len());
                        lines.swap(i, j);
                    }
                    _ => {
                        let cut = rng.below(lines[i].len() + 1);
                        let mut end = cut;
                        while !lines[i].is_char_boundary(end) {
                            end -= 1;
                        }
                        lines[i].truncate(end);
                    }
                }
                b = (lines.join("\n") + "\n").into_bytes();
            }
            _ => {
                // A number replaced by an extreme value.
                let text = String::from_utf8_lossy(&b).into_owned();
                let starts: Vec<usize> = text
                    .char_indices()
                    .filter(|(i, c)| {
                        c.is_ascii_digit()
                            && (*i == 0 || !text.as_bytes()[i - 1].is_ascii_alphanumeric())
                    })
                    .map(|(i, _)| i)
                    .collect();
                if starts.is_empty() {
                    continue;
                }
                let s = starts[rng.below(starts.len())];
                let e = text[s..]
                    .find(|c: char| !(c.is_ascii_digit() || ".eE+-".contains(c)))
                    .map_or(text.len(), |n| s + n);
                let with = EXTREMES[rng.below(EXTREMES.len())];
                b = format!("{}{with}{}", &text[..s], &text[e..]).into_bytes();
            }
        }
    }
    b
}

/// Run `parse` on mutants of `seeds` for `budget`; a panic fails the test with its input saved.
fn fuzz(name: &str, seeds: &[Vec<u8>], budget: Duration, parse: impl Fn(&[u8])) -> usize {
    let mut rng = Rng(0x5eed ^ name.len() as u64);
    let start = Instant::now();
    let mut n = 0;
    while start.elapsed() < budget {
        let input = mutate(&seeds[rng.below(seeds.len())], &mut rng);
        if catch_unwind(AssertUnwindSafe(|| parse(&input))).is_err() {
            let path = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
                .join(format!("fuzz-crash-{name}.bin"));
            std::fs::write(&path, &input).expect("write crash input");
            panic!(
                "{name}: a mutant panicked; input saved in {}",
                path.display()
            );
        }
        n += 1;
    }
    n
}

#[test]
fn no_input_makes_a_parser_panic() {
    let secs: f64 = std::env::var("DRIVEPREF_FUZZ_SECS")
        .ok()
        .and_then(|s| s.parse().ok())
        .unwrap_or(8.0);
    let each = Duration::from_secs_f64(secs / 4.0);
    let root = env!("CARGO_MANIFEST_DIR");
    // Seeds: the shipped config and scenarios, a journal with every event kind, its exports.
    let config = std::fs::read(format!("{root}/config.toml")).expect("config");
    let scenarios: Vec<Vec<u8>> = std::fs::read_dir(format!("{root}/scenarios"))
        .expect("scenarios")
        .filter_map(|e| std::fs::read(e.ok()?.path()).ok())
        .collect();
    let dir = temp_dir("fuzz");
    let j = dir.join("j.jsonl");
    let js = j.to_str().expect("utf-8");
    let out = run(&[
        "oracle",
        "--queries",
        "3",
        "--likert",
        "--teacher",
        "persona:sporty",
        "--session",
        js,
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let journal = std::fs::read(&j).expect("journal");
    let exports: Vec<Vec<u8>> = ["toml", "json"]
        .iter()
        .map(|f| run(&["export", js, "--format", f]).stdout)
        .collect();

    let configs = fuzz("config", &[config], each, |b| {
        let text = String::from_utf8_lossy(b);
        if let Ok(cfg) = Config::parse_text("c.toml", &text) {
            let _ = cfg.validate("c.toml", &text);
        }
    });
    let scenario_count = fuzz("scenario", &scenarios, each, |b| {
        let _ = parse_scenario("s.toml", &String::from_utf8_lossy(b));
    });
    let journals = fuzz("journal", &[journal], each, |b| {
        if let Ok(j) = parse_journal("j.jsonl", b)
            && header_config("j.jsonl", &j.header).is_ok()
        {
            let _ = rebuild("j.jsonl", &j);
        }
    });
    let export_count = fuzz("export", &exports, each, |b| {
        let text = String::from_utf8_lossy(b);
        let parsed: Option<Export> = if text.trim_start().starts_with('{') {
            serde_json::from_str(&text).ok()
        } else {
            toml::from_str(&text).ok()
        };
        if let Some(e) = parsed {
            let _ = drivepref::reward::normalized(&e.w_true);
        }
    });
    println!(
        "fuzz: {configs} configs, {scenario_count} scenarios, {journals} journals, \
         {export_count} exports in {secs} s: no panic"
    );
    assert!(configs > 0 && scenario_count > 0 && journals > 0 && export_count > 0);
}
