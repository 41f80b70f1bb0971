//! `drivepref drive` through the real binary: a session from `oracle` and a weights file from
//! `export`, in text and JSON; the JSON states recomputed from the dynamics of docs/reference.md
//! ("drivepref drive"), not from the code.

mod common;
use common::*;
use serde_json::Value;
use std::path::{Path, PathBuf};

const BUILTIN: [&str; 10] = [
    "brake-ahead",
    "cut-in-from-left",
    "drift-to-edge",
    "head-on-swerve",
    "merge-into-your-lane",
    "open-road",
    "overtake-slow-car",
    "side-by-side",
    "start-off-centre",
    "weaving-neighbour",
];

fn s(p: &Path) -> &str {
    p.to_str().expect("utf-8 path")
}

/// A session journal of `drivepref oracle` with `extra` arguments.
fn session(name: &str, extra: &[&str]) -> PathBuf {
    let path = temp_dir(name).join("s.jsonl");
    let mut args = vec!["oracle", "--session", s(&path)];
    args.extend_from_slice(extra);
    let o = run(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    path
}

fn drive_json(args: &[&str]) -> Value {
    let mut all = vec!["drive", "--json"];
    all.extend_from_slice(args);
    let o = run(&all);
    assert!(o.status.success(), "{all:?}: {}", stderr(&o));
    let out = stdout(&o);
    assert_eq!(out.lines().count(), 1, "one JSON document on one line");
    serde_json::from_str(&out).expect("JSON")
}

fn num(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

fn state(v: &Value) -> [f64; 4] {
    ["x", "y", "heading", "speed"].map(|k| num(&v[k]))
}

fn pairs(v: &Value) -> Vec<[f64; 2]> {
    v.as_array()
        .expect("controls")
        .iter()
        .map(|u| [num(&u[0]), num(&u[1])])
        .collect()
}

/// docs/reference.md, "What both worlds share": one explicit Euler step from the old state,
/// x' = x + dt·v·cos θ, y' = y + dt·v·sin θ, θ' = θ + dt·v·steer, v̂ = v + dt·(accel − friction·v),
/// then v' = (v̂ + √(v̂² + ε²))/2 in the road world (ε = world.stop_smoothing), v' = v̂ in the
/// paper world.
fn readme_step(world: &Value, s: [f64; 4], u: [f64; 2]) -> [f64; 4] {
    let (dt, friction) = (num(&world["dt"]), num(&world["friction"]));
    let [x, y, th, v] = s;
    let v_hat = v + dt * (u[1] - friction * v);
    let v_next = match world["model"].as_str() {
        Some("road") => {
            let eps = num(&world["stop_smoothing"]);
            (v_hat + (v_hat * v_hat + eps * eps).sqrt()) / 2.0
        }
        Some("paper") => v_hat,
        other => panic!("unknown world {other:?}"),
    };
    [
        x + dt * v * th.cos(),
        y + dt * v * th.sin(),
        th + dt * v * u[0],
        v_next,
    ]
}

/// Every scenario's states follow docs/reference.md's dynamics from their first, both cars; the reward is
/// w·Φ over the listed features; the features and weights are the world's.
fn check_document(doc: &Value, scenarios: &[&str]) {
    assert_eq!(doc["schema"], "drivepref-drive/1");
    let world = &doc["world"];
    let horizon = world["horizon"].as_u64().expect("horizon") as usize;
    assert_eq!(horizon, 5);
    let keys: Vec<&str> = world["features"]
        .as_array()
        .expect("features")
        .iter()
        .map(|k| k.as_str().expect("key"))
        .collect();
    // (serde_json's map sorts its keys: the order is checked on the text in the unit tests.)
    let mut sorted = keys.clone();
    sorted.sort_unstable();
    let weights = doc["weights"].as_object().expect("weights");
    assert_eq!(
        weights.keys().map(String::as_str).collect::<Vec<_>>(),
        sorted
    );
    let got: Vec<&str> = doc["scenarios"]
        .as_array()
        .expect("scenarios")
        .iter()
        .map(|e| e["name"].as_str().expect("name"))
        .collect();
    assert_eq!(got, scenarios);
    let mut checked = 0;
    for e in doc["scenarios"].as_array().expect("scenarios") {
        let name = e["name"].as_str().expect("name");
        assert!(!e["description"].as_str().expect("description").is_empty());
        for (car, controls) in [("human", "controls"), ("other", "other_controls")] {
            let states: Vec<[f64; 4]> = e[car]
                .as_array()
                .expect("states")
                .iter()
                .map(state)
                .collect();
            let u = pairs(&e[controls]);
            assert_eq!(
                (states.len(), u.len()),
                (horizon + 1, horizon),
                "{name} {car}"
            );
            for k in 0..horizon {
                let want = readme_step(world, states[k], u[k]);
                for (i, (a, b)) in states[k + 1].iter().zip(want).enumerate() {
                    assert!(
                        (a - b).abs() <= 1e-12 * (1.0 + b.abs()),
                        "{name} {car} step {}: component {i} is {a}, docs/reference.md's dynamics give {b}",
                        k + 1
                    );
                    checked += 1;
                }
            }
        }
        let features = e["features"].as_object().expect("features");
        assert_eq!(
            features.keys().map(String::as_str).collect::<Vec<_>>(),
            sorted
        );
        let r: f64 = keys
            .iter()
            .map(|k| num(&weights[*k]) * num(&features[*k]))
            .sum();
        let reward = num(&e["reward"]);
        assert!(
            (r - reward).abs() < 1e-9,
            "{name}: w·Φ = {r}, reward {reward}"
        );
    }
    assert_eq!(checked, scenarios.len() * 2 * horizon * 4);
}

fn check_text(out: &str, scenarios: &[&str], width: usize) {
    assert!(!out.contains('\x1b'), "no escape codes:\n{out}");
    assert!(out.is_ascii(), "plain ASCII:\n{out}");
    for line in out.lines() {
        // Only a single word longer than the width (a long path) may overflow.
        assert!(
            line.chars().count() <= width || !line.contains(' '),
            "wider than {width}: `{line}`"
        );
    }
    let shown: Vec<&str> = out
        .lines()
        .filter_map(|l| l.strip_prefix("scenario: "))
        .collect();
    assert_eq!(shown, scenarios);
    assert_eq!(out.matches("reward=").count(), scenarios.len(), "{out}");
    assert_eq!(out.lines().filter(|l| l.starts_with("weights:")).count(), 1);
    // The drawing: the pane's border with the scenario's name, both cars at the end, the legend.
    for name in scenarios {
        assert!(
            out.contains(&format!("+ {name} -")),
            "{name}'s pane:\n{out}"
        );
    }
    assert_eq!(out.matches("o you r other").count(), scenarios.len());
    assert!(out.contains('*') && out.contains('+') && out.contains('#'));
}

#[test]
fn a_session_from_oracle_drives_in_text_and_json() {
    let j = session("drive-session", &["--queries", "10"]);
    let o = run(&["drive", "--session", s(&j)]);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = stdout(&o);
    check_text(&text, &BUILTIN, 60);
    assert!(text.contains("E[w] after 10 answers"), "{text}");
    let doc = drive_json(&["--session", s(&j)]);
    check_document(&doc, &BUILTIN);
    assert_eq!(doc["world"]["model"], "road");
    assert_eq!(doc["source"]["answers"], 10);

    // The file `export` writes, TOML and JSON: the same reward, normalised, so every drive's
    // reward is the session's divided by ‖E[w]‖ (the planner's optimum; ties may pick another
    // trajectory of equal reward).
    let norm = doc["weights"]
        .as_object()
        .expect("weights")
        .values()
        .map(|v| num(v).powi(2))
        .sum::<f64>()
        .sqrt();
    for format in ["toml", "json"] {
        let e = run(&["export", s(&j), "--format", format]);
        assert!(e.status.success(), "{}", stderr(&e));
        let file = j.with_file_name(format!("me.{format}"));
        std::fs::write(&file, e.stdout).expect("write");
        let from_file = drive_json(&["--weights", s(&file)]);
        check_document(&from_file, &BUILTIN);
        assert_eq!(from_file["source"]["file"], s(&file));
        for (a, b) in doc["scenarios"]
            .as_array()
            .expect("scenarios")
            .iter()
            .zip(from_file["scenarios"].as_array().expect("scenarios"))
        {
            let (ra, rb) = (num(&a["reward"]) / norm, num(&b["reward"]));
            // The planner's iterations stop at its tolerance, which a scaled reward moves (by
            // up to 8e-4 of the reward in the ten-feature world, overtake-slow-car).
            assert!(
                (ra - rb).abs() < 2e-3 * ra.abs().max(1.0),
                "{}: {ra} vs {rb}",
                a["name"]
            );
        }
        let o = run(&[
            "drive",
            "--weights",
            s(&file),
            "--scenario",
            "open-road",
            "--width",
            "72",
        ]);
        assert!(o.status.success(), "{}", stderr(&o));
        check_text(&stdout(&o), &["open-road"], 72);
    }
}

#[test]
fn the_paper_world_and_weights_on_the_command_line() {
    let j = session("drive-paper", &["--preset", "paper", "--queries", "3"]);
    let doc = drive_json(&["--session", s(&j), "--scenario", "overtake-slow-car"]);
    assert_eq!(doc["world"]["model"], "paper");
    assert!(doc["world"].get("stop_smoothing").is_none());
    check_document(&doc, &["overtake-slow-car"]);
    let doc = drive_json(&["--weights=-0.4,0.2,0.3,0.1,-0.8", "--preset", "paper"]);
    assert_eq!(doc["weights"].as_object().map(|w| w.len()), Some(5));
    check_document(&doc, &BUILTIN);
}

#[test]
fn a_scenario_file_is_driven_and_its_errors_name_file_line_and_key() {
    let dir = temp_dir("drive-scenario");
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/scenarios/brake-ahead.toml"
    ))
    .expect("scenario");
    let mine = text.replace("name = \"brake-ahead\"", "name = \"my-brake\"");
    assert_ne!(mine, text);
    let good = dir.join("mine.toml");
    std::fs::write(&good, &mine).expect("write");
    let w = "--weights=-0.4,0.2,0.3,0.1,-0.8,-0.1,0,0.1,-0.1,0.2";
    let doc = drive_json(&[w, "--scenario", s(&good)]);
    check_document(&doc, &["my-brake"]);

    let bad = dir.join("bad.toml");
    let line = mine
        .lines()
        .position(|l| l.starts_with("speed"))
        .expect("a speed line")
        + 1;
    let broken: Vec<String> = mine
        .lines()
        .enumerate()
        .map(|(i, l)| {
            if i + 1 == line {
                "speed = 99".to_string()
            } else {
                l.to_string()
            }
        })
        .collect();
    std::fs::write(&bad, broken.join("\n")).expect("write");
    let o = run(&["drive", w, "--scenario", s(&bad)]);
    let err = stderr(&o);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains(&format!("{}:{line}: ", s(&bad))), "{err}");
    assert!(err.contains("speed"), "{err}");
    assert!(!err.contains("panicked"), "{err}");
}

#[test]
fn what_cannot_be_driven_is_refused() {
    let dir = temp_dir("drive-errors");
    let j = session("drive-empty", &["--queries", "1"]);
    // A session of its header only: nothing was learned.
    let text = std::fs::read_to_string(&j).expect("journal");
    let header_only = dir.join("empty.jsonl");
    std::fs::write(
        &header_only,
        format!("{}\n", text.lines().next().expect("header")),
    )
    .expect("write");
    let o = run(&["drive", "--session", s(&header_only)]);
    assert_eq!(o.status.code(), Some(1), "{}", stderr(&o));
    assert!(stderr(&o).contains("nothing was learned"), "{}", stderr(&o));
    assert!(stdout(&o).is_empty());

    let missing = dir.join("missing.toml");
    let garbage = dir.join("garbage.toml");
    std::fs::write(&garbage, "w_true = [1, 2\n").expect("write");
    let cases: Vec<(Vec<&str>, &str)> = vec![
        (vec!["--weights", s(&missing)], "missing.toml"),
        (vec!["--weights", s(&garbage)], "garbage.toml:"),
        (vec!["--weights", s(&dir)], "directory"),
        (vec!["--weights", s(&j)], "s.jsonl"),
        (vec!["--session", s(&garbage)], "garbage.toml:1"),
        (vec!["--session", s(&missing)], "missing.toml"),
        (vec!["--weights", "1,2,3"], "expected 10"),
        (
            vec!["--session", s(&j), "--scenario", "no-such"],
            "brake-ahead",
        ),
        (
            vec!["--session", s(&j), "--weights", "1,0,0,0,0,0"],
            "cannot be used",
        ),
        (vec![], "required"),
        (
            vec!["--session", s(&j), "--preset", "paper"],
            "cannot be used",
        ),
        (vec!["--session", s(&j), "--width", "3"], "--width"),
    ];
    for (args, says) in cases {
        let mut all = vec!["drive"];
        all.extend_from_slice(&args);
        let o = run(&all);
        let err = stderr(&o);
        assert_eq!(o.status.code(), Some(2), "{all:?}: {err}");
        assert!(err.contains(says), "{all:?} should say `{says}`: {err}");
        assert!(!err.contains("panicked"), "{all:?}: {err}");
        assert!(stdout(&o).is_empty(), "{all:?}");
    }
}
