//! The external-teacher protocol, version 1: JSON Lines over the teacher's stdin and stdout.
//!
//! drivepref writes one JSON object per line; the teacher replies with one line per `query` and
//! per `likert` message, and none to `hello` or `end`:
//!
//! | message  | what it carries                                             | reply                   |
//! |----------|-------------------------------------------------------------|-------------------------|
//! | `hello`  | protocol, program, the world (road, car size, dt, horizon, features), queries, likert | none |
//! | `query`  | index, the scenario, and `a`, `b`: both cars' states at every step and the human controls | `{"answer": "A"}` (`A`, `B`, `equal` or `skip`) |
//! | `likert` | item, of, the scenario's name and description, one drive | `{"rating": 5}` (1 … 7) |
//! | `end`    | nothing more will be asked; stdin closes after it            | none (exit)             |
//!
//! A state is `{"x", "y", "heading", "speed"}` (heading in radians, π/2 along the road); a
//! control is `[steer, accel]`. Every message has `"protocol": 1` and `"type"`.

use crate::likert::LikertItem;
use crate::query::Query;
use crate::reward::Answer;
use crate::world::limits::PANE_HALF_WIDTH;
use crate::world::road::LANE_WIDTH;
use crate::world::road_features::{CAR_LENGTH, CAR_WIDTH};
use crate::world::{Control, HORIZON, Scenario, State, World};
use serde::Serialize;
use serde_json::{Value, json};

/// The protocol version spoken.
pub const PROTOCOL: u32 = 1;

/// One car's state as sent.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct CarState {
    pub x: f64,
    pub y: f64,
    pub heading: f64,
    pub speed: f64,
}

impl From<&State<f64>> for CarState {
    fn from(s: &State<f64>) -> Self {
        CarState {
            x: s[0],
            y: s[1],
            heading: s[2],
            speed: s[3],
        }
    }
}

/// One drive: both cars' states x₀ … x_T, and the human car's controls.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Drive {
    pub human: Vec<CarState>,
    pub other: Vec<CarState>,
    pub controls: Vec<Control<f64>>,
}

impl Drive {
    pub fn new(human: &[State<f64>], other: &[State<f64>], controls: &[Control<f64>]) -> Self {
        Drive {
            human: human.iter().map(CarState::from).collect(),
            other: other.iter().map(CarState::from).collect(),
            controls: controls.to_vec(),
        }
    }
}

/// The `hello` line.
pub fn hello(world: &World, queries: usize, likert: bool) -> Value {
    let road = &world.road;
    json!({
        "protocol": PROTOCOL,
        "type": "hello",
        "program": format!("drivepref {}", env!("CARGO_PKG_VERSION")),
        "world": {
            "model": world.model.name(),
            "dt": world.dynamics.dt,
            "friction": world.dynamics.friction,
            "horizon": HORIZON,
            "lane_centres": road.lane_centres,
            "lane_width": LANE_WIDTH,
            "road_edges": road.painted_edges(),
            "fences": road.fences,
            "pane_half_width": PANE_HALF_WIDTH,
            "car": {"length": CAR_LENGTH, "width": CAR_WIDTH},
            "features": world.feature_names(),
        },
        "queries": queries,
        "likert": likert,
    })
}

/// The `query` line for query number `index` (1-based). None for a query without trajectories
/// (a feature-space query).
pub fn query(world: &World, index: usize, query: &Query) -> Option<Value> {
    query.query_vars()?;
    let scenario: Scenario = query.scenario();
    let shown = query.trajectories(world);
    let a = Drive::new(&shown.a.states, &shown.other.states, &query.controls_a());
    let b = Drive::new(&shown.b.states, &shown.other.states, &query.controls_b());
    Some(json!({
        "protocol": PROTOCOL,
        "type": "query",
        "index": index,
        "scenario": scenario,
        "a": a,
        "b": b,
    }))
}

/// The `likert` line for item `number` (1-based) of `of`.
pub fn likert(number: usize, of: usize, item: &LikertItem) -> Value {
    let drive = Drive::new(&item.human.states, &item.other.states, &item.controls);
    json!({
        "protocol": PROTOCOL,
        "type": "likert",
        "item": number,
        "of": of,
        "scenario": {
            "name": item.scenario.name,
            "description": item.scenario.description,
            "start": item.scenario.scenario,
        },
        "drive": drive,
    })
}

/// The `end` line.
pub fn end() -> Value {
    json!({"protocol": PROTOCOL, "type": "end"})
}

/// What a reply line should have been, for the error message.
pub const ANSWER_SHAPE: &str = r#"{"answer": "A" | "B" | "equal" | "skip"}"#;
pub const RATING_SHAPE: &str = r#"{"rating": 1 … 7}"#;

/// Read an answer reply.
pub fn parse_answer(line: &str) -> Option<Answer> {
    let v: Value = serde_json::from_str(line).ok()?;
    match v.get("answer")?.as_str()?.to_ascii_lowercase().as_str() {
        "a" => Some(Answer::A),
        "b" => Some(Answer::B),
        "equal" => Some(Answer::Equal),
        "skip" => Some(Answer::Skip),
        _ => None,
    }
}

/// Read a rating reply (an integer 1 … 7).
pub fn parse_rating(line: &str) -> Option<u8> {
    let v: Value = serde_json::from_str(line).ok()?;
    v.get("rating")?
        .as_u64()
        .and_then(|r| u8::try_from(r).ok())
        .filter(|r| crate::likert::RATING_SCALE.contains(r))
}

/// `line` as quoted in an error message: at most 60 characters.
pub fn quoted(line: &str) -> String {
    let t = line.trim_end();
    let short: String = t.chars().take(60).collect();
    if short.len() < t.len() {
        format!("{short:?}…")
    } else {
        format!("{short:?}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn replies_are_read_strictly() {
        assert_eq!(parse_answer(r#"{"answer": "A"}"#), Some(Answer::A));
        assert_eq!(parse_answer(r#"{"answer":"b"}"#), Some(Answer::B));
        assert_eq!(parse_answer(r#"{"answer": "equal"}"#), Some(Answer::Equal));
        assert_eq!(parse_answer(r#"{"answer": "skip"}"#), Some(Answer::Skip));
        for bad in [
            "A",
            r#"{"answer": "C"}"#,
            r#"{"rating": 3}"#,
            "",
            "{",
            "null",
        ] {
            assert_eq!(parse_answer(bad), None, "{bad}");
        }
        assert_eq!(parse_rating(r#"{"rating": 7}"#), Some(7));
        for bad in [
            r#"{"rating": 9}"#,
            r#"{"rating": 0}"#,
            r#"{"rating": 3.5}"#,
            r#"{"rating": "3"}"#,
            r#"{"answer": "A"}"#,
        ] {
            assert_eq!(parse_rating(bad), None, "{bad}");
        }
        assert_eq!(quoted("garbage\n"), "\"garbage\"");
        assert!(quoted(&"x".repeat(100)).ends_with('…'));
    }

    #[test]
    fn a_query_carries_both_cars_at_every_step() {
        let world = World::road();
        let q = Query {
            vars: vec![0.1; crate::world::QUERY_DIM],
            psi: [0.0; crate::reward::W_DIM],
            objective: 0.0,
            generator: "test".into(),
        };
        let v = query(&world, 3, &q).expect("trajectories");
        assert_eq!(v["type"], "query");
        assert_eq!(v["index"], 3);
        for side in ["a", "b"] {
            assert_eq!(v[side]["human"].as_array().map(Vec::len), Some(HORIZON + 1));
            assert_eq!(v[side]["other"].as_array().map(Vec::len), Some(HORIZON + 1));
            assert_eq!(v[side]["controls"].as_array().map(Vec::len), Some(HORIZON));
            assert!(v[side]["human"][0]["heading"].is_number());
        }
        let h = hello(&world, 20, true);
        assert_eq!(h["world"]["features"].as_array().map(Vec::len), Some(10));
        assert_eq!(h["protocol"], PROTOCOL);
        let no_trajectories = Query {
            vars: Vec::new(),
            ..q
        };
        assert!(query(&world, 1, &no_trajectories).is_none());
    }
}
