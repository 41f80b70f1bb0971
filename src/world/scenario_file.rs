//! The TOML format of a named scenario, and the compiled-in set from `scenarios/`.
//!
//! ```toml
//! name = "merge-into-your-lane"
//! description = "The car on your right merges into your lane just ahead of you."
//!
//! [human]          # your car at t = 0
//! x = 0.0          # lateral position (lane centres at -0.13, 0, 0.13)
//! y = 0.0          # position along the road
//! heading_deg = 90 # 90 = straight along the road
//! speed = 0.5
//!
//! [other]          # the other car at t = 0, and its 5 controls [steer, accel]
//! x = 0.13
//! y = 0.15
//! heading_deg = 90
//! speed = 0.5
//! controls = [[-1.0, 0.0], [-1.0, 0.0], [0.5, 0.0], [0.5, 0.0], [0.0, 0.0]]
//! ```

use super::{Bounds, Control, HORIZON, Scenario, State, scenario::NamedScenario};
use crate::input_error::{InputError, line_of_key};
use crate::range::Range;
use serde::Deserialize;
use std::path::Path;

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ScenarioFile {
    name: String,
    description: String,
    human: CarStart,
    other: OtherCar,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct CarStart {
    x: f64,
    y: f64,
    heading_deg: f64,
    speed: f64,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct OtherCar {
    x: f64,
    y: f64,
    heading_deg: f64,
    speed: f64,
    /// Read as lists of any length and checked: `[f64; 2]` took the first two numbers of a
    /// longer list and dropped the rest.
    controls: Vec<Vec<f64>>,
}

fn start_state(c: &CarStart) -> State<f64> {
    [c.x, c.y, c.heading_deg.to_radians(), c.speed]
}

/// The range of each start value a scenario may hold: inside the drawn pane (x ∈ [−0.3, 0.3]),
/// and speeds the planner can work with (a speed of 1e300 never finished planning).
pub const START_X: Range = Range::closed(-0.3, 0.3);
pub const START_Y: Range = Range::closed(-2.0, 2.0);
pub const HEADING_DEG: Range = Range::closed(-360.0, 360.0);
pub const START_SPEED: Range = Range::closed(0.0, 3.0);

/// Check a scenario that did not come from a file (the scenarios a journal's Likert phase
/// records): the same ranges as a file's, and the control box. Else what is wrong.
pub fn check_scenario(s: &NamedScenario) -> Result<(), String> {
    let sc = &s.scenario;
    for (car, st) in [("human", &sc.human_start), ("other", &sc.other_start)] {
        let heading_deg = st[2].to_degrees();
        for (key, v, range) in [
            ("x", st[0], START_X),
            ("y", st[1], START_Y),
            ("heading_deg", heading_deg, HEADING_DEG),
            ("speed", st[3], START_SPEED),
        ] {
            if !range.contains(v) {
                return Err(format!("{car}.{key} must be a number in {range}, got {v}"));
            }
        }
    }
    controls_in_box(&sc.other_controls).map_err(|m| format!("other.controls {m}"))
}

/// Every control inside the control box (steer ∈ [−2, 2], accel ∈ [−1, 1]); else which is not.
fn controls_in_box(controls: &[Control<f64>]) -> Result<(), String> {
    let bounds = Bounds::default();
    for (t, u) in controls.iter().enumerate() {
        for c in 0..2 {
            if !(u[c] >= bounds.control_lo[c] && u[c] <= bounds.control_hi[c]) {
                return Err(format!(
                    "step {}: {} {} outside [{}, {}]",
                    t + 1,
                    ["steer", "accel"][c],
                    u[c],
                    bounds.control_lo[c],
                    bounds.control_hi[c]
                ));
            }
        }
    }
    Ok(())
}

/// Parse one scenario file's text; `source` names it in errors.
pub fn parse_scenario(source: &str, text: &str) -> Result<NamedScenario, InputError> {
    let file: ScenarioFile =
        toml::from_str(text).map_err(|e| InputError::from_toml(source, text, &e))?;
    let err = |section: &str, key: &str, msg: String| {
        let mut e = InputError::new(source, msg).with_key(if section.is_empty() {
            key.to_string()
        } else {
            format!("{section}.{key}")
        });
        if let Some(line) = line_of_key(text, section, key) {
            e = e.at_line(line);
        }
        e
    };
    if file.name.trim().is_empty() {
        return Err(err("", "name", "must not be empty".into()));
    }
    for (section, car) in [
        ("human", &file.human),
        (
            "other",
            &CarStart {
                x: file.other.x,
                y: file.other.y,
                heading_deg: file.other.heading_deg,
                speed: file.other.speed,
            },
        ),
    ] {
        for (key, v) in [
            ("x", car.x),
            ("y", car.y),
            ("heading_deg", car.heading_deg),
            ("speed", car.speed),
        ] {
            // A range a person can see and the planner can work in: the drawn pane is
            // x ∈ [−0.3, 0.3]; a speed of 1e300 never finished planning.
            let range = match key {
                "x" => START_X,
                "y" => START_Y,
                "heading_deg" => HEADING_DEG,
                _ => START_SPEED,
            };
            if !range.contains(v) {
                return Err(err(
                    section,
                    key,
                    format!("must be a number in {range}, got {v}"),
                ));
            }
        }
    }
    if file.other.controls.len() != HORIZON {
        return Err(err(
            "other",
            "controls",
            format!(
                "needs exactly {HORIZON} [steer, accel] pairs, got {}",
                file.other.controls.len()
            ),
        ));
    }
    let mut pairs: Vec<[f64; 2]> = Vec::with_capacity(HORIZON);
    for (t, c) in file.other.controls.iter().enumerate() {
        match c.as_slice() {
            [steer, accel] => pairs.push([*steer, *accel]),
            _ => {
                return Err(err(
                    "other",
                    "controls",
                    format!(
                        "control {} has {} numbers; each is one [steer, accel] pair",
                        t + 1,
                        c.len()
                    ),
                ));
            }
        }
    }
    controls_in_box(&pairs).map_err(|m| err("other", "controls", m))?;
    let other_controls: [Control<f64>; HORIZON] = std::array::from_fn(|t| pairs[t]);
    Ok(NamedScenario {
        name: file.name,
        description: file.description,
        scenario: Scenario {
            human_start: start_state(&file.human),
            other_start: [
                file.other.x,
                file.other.y,
                file.other.heading_deg.to_radians(),
                file.other.speed,
            ],
            other_controls,
        },
    })
}

/// The scenarios shipped in `scenarios/`, compiled into the binary.
pub const BUILTIN_SCENARIO_FILES: [(&str, &str); 10] = [
    (
        "brake-ahead.toml",
        include_str!("../../scenarios/brake-ahead.toml"),
    ),
    (
        "cut-in-from-left.toml",
        include_str!("../../scenarios/cut-in-from-left.toml"),
    ),
    (
        "drift-to-edge.toml",
        include_str!("../../scenarios/drift-to-edge.toml"),
    ),
    (
        "head-on-swerve.toml",
        include_str!("../../scenarios/head-on-swerve.toml"),
    ),
    (
        "merge-into-your-lane.toml",
        include_str!("../../scenarios/merge-into-your-lane.toml"),
    ),
    (
        "open-road.toml",
        include_str!("../../scenarios/open-road.toml"),
    ),
    (
        "overtake-slow-car.toml",
        include_str!("../../scenarios/overtake-slow-car.toml"),
    ),
    (
        "side-by-side.toml",
        include_str!("../../scenarios/side-by-side.toml"),
    ),
    (
        "start-off-centre.toml",
        include_str!("../../scenarios/start-off-centre.toml"),
    ),
    (
        "weaving-neighbour.toml",
        include_str!("../../scenarios/weaving-neighbour.toml"),
    ),
];

/// The compiled-in scenario set.
pub fn builtin_scenarios() -> Vec<NamedScenario> {
    BUILTIN_SCENARIO_FILES
        .iter()
        .map(|(file, text)| {
            parse_scenario(&format!("scenarios/{file}"), text)
                .unwrap_or_else(|e| panic!("built-in scenario is invalid: {e}"))
        })
        .collect()
}

/// Every `*.toml` in `dir`, in file-name order.
pub fn load_scenario_dir(dir: &Path) -> Result<Vec<NamedScenario>, InputError> {
    let shown = dir.display().to_string();
    if dir.is_file() {
        return Err(InputError::new(
            &shown,
            "is a file: --scenarios takes a directory of *.toml scenario files",
        ));
    }
    let entries =
        std::fs::read_dir(dir).map_err(|e| InputError::new(&shown, format!("cannot read: {e}")))?;
    let mut paths: Vec<_> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|x| x == "toml"))
        .collect();
    paths.sort();
    if paths.is_empty() {
        return Err(InputError::new(&shown, "holds no *.toml scenario files"));
    }
    paths
        .iter()
        .map(|p| {
            let name = p.display().to_string();
            let text = crate::input_error::read_regular_text(p)?;
            parse_scenario(&name, &text)
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_shipped_file_parses_and_is_compiled_in() {
        let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("scenarios");
        let from_disk = load_scenario_dir(&dir).expect("scenarios/ parses");
        assert_eq!(from_disk.len(), 10);
        assert_eq!(from_disk, builtin_scenarios());
        let mut names: Vec<_> = from_disk.iter().map(|s| s.name.clone()).collect();
        names.dedup();
        assert_eq!(names.len(), 10, "names are unique");
        assert!(from_disk.iter().all(|s| !s.description.is_empty()));
    }

    #[test]
    fn bad_scenarios_name_line_and_key() {
        let good = BUILTIN_SCENARIO_FILES[0].1;
        let unknown = good.replace("[human]", "[human]\nwheels = 4");
        let e = parse_scenario("s.toml", &unknown).unwrap_err();
        assert_eq!(e.key.as_deref(), Some("human.wheels"), "{e}");
        assert!(e.line.is_some());
        let few = "name = \"n\"\ndescription = \"d\"\n[human]\nx = 0\ny = 0\nheading_deg = 90\n\
                   speed = 0.5\n[other]\nx = 0\ny = 0\nheading_deg = 90\nspeed = 0.5\n\
                   controls = [[0, 0]]\n";
        let e = parse_scenario("s.toml", &few.replace("x = 0\n", "x = 0.0\n")).unwrap_err();
        assert_eq!(e.key.as_deref(), Some("other.controls"));
        assert_eq!(e.line, Some(13));
    }
}

#[cfg(test)]
mod feasibility {
    use super::builtin_scenarios;
    use crate::plan::plan_robust;
    use crate::teacher::Seen;
    use crate::world::World;

    /// A test scenario in which only an emergency manoeuvre avoids the other car tests nothing
    /// about taste: in every built-in scenario a careful reward (stay on the road, keep clear)
    /// drives on the road and at least 0.03 (a fifth of a car length) clear of the other car in
    /// the road world, and on the road without contact in the paper's.
    #[test]
    fn every_builtin_scenario_can_be_driven_without_contact() {
        for world in [World::road(), World::paper()] {
            let careful = if world.model.is_road() {
                [-0.4, 0.2, 0.0, 0.1, -1.0, -0.1, 0.0, 0.0, 0.0, 0.0]
            } else {
                [-0.4, 0.2, 0.0, 0.1, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0]
            };
            let settings = crate::query::SynthesisConfig::default().planner;
            let mut tight = Vec::new();
            for sc in builtin_scenarios() {
                let s = &sc.scenario;
                let u = plan_robust(&world, &world.bounds(), s, &careful, None, &settings);
                let human = s.human_trajectory(&world, &u);
                let other = s.other_trajectory(&world);
                let seen = Seen::watch(&world.road, &human.states, &other.states);
                // The paper's world has no contact feature to keep a margin by; contact-free there.
                let margin = if world.model.is_road() { 0.03 } else { 1e-9 };
                if seen.min_gap < margin || seen.off_road {
                    tight.push(format!("{}: {seen:?}", sc.name));
                }
            }
            assert!(tight.is_empty(), "{} world: {tight:#?}", world.model.name());
        }
    }
}
