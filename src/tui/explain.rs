//! The plain-words line under the plots: how A and B differ, as a person watching them would say
//! it. Measured from the drawn motion (`teacher::seen`, `picture`), not from ψ: what is striking
//! in the picture (contact, near contact, leaving the road, reversing, stopping) comes first, and
//! a difference too small to see on the plot is never claimed.

use super::lane_plot::X_RANGE;
use super::picture::{EDGE_NEAR, Happenings};
use crate::teacher::seen::Seen;
use crate::world::{HORIZON, Road, Trajectory};

/// The smallest differences a person can see on an 80-column plot (about one cell).
const GAP_VISIBLE: f64 = 0.03;
const SPEED_VISIBLE: f64 = 0.05;
/// In half-lane widths (0.065): 0.4 is 0.026, about one column.
const LANE_VISIBLE: f64 = 0.4;
const EDGE_VISIBLE: f64 = 0.03;
const HEADING_VISIBLE: f64 = 0.1;

/// What one option shows.
struct Look {
    seen: Seen,
    still: bool,
    /// It comes nearer the other car than `picture::NEAR_MISS` and nearer than where both
    /// started: the moment the plot draws your car's body at (`picture::Happenings`).
    near_miss: bool,
    /// No contact, but the cars would touch soon after the end if both went on
    /// (`picture::Happenings::touch_after`).
    touch_after: bool,
}

impl Look {
    fn of(road: &Road, human: &Trajectory, other: &Trajectory) -> Self {
        let seen = Seen::watch(road, &human.states, &other.states);
        let happenings = Happenings::up_to(road, human, other, HORIZON, X_RANGE);
        Look {
            seen,
            still: happenings.human.stands_still(),
            near_miss: happenings.near_miss.is_some(),
            touch_after: happenings.touch_after.is_some(),
        }
    }
}

/// "A …", "B …" or "Both …" for an event that happens in `a`, `b`, both or neither.
fn event(a: bool, b: bool, what: &str, both: &str) -> Option<String> {
    match (a, b) {
        (true, true) => Some(format!("both {both}")),
        (true, false) => Some(format!("A {what}")),
        (false, true) => Some(format!("B {what}")),
        (false, false) => None,
    }
}

/// Plain words for how A and B differ: the striking events first, then visible differences,
/// largest (relative to what can be seen) first, up to three phrases (two differences) in all.
pub fn describe_difference(
    road: &Road,
    a: &Trajectory,
    b: &Trajectory,
    other: &Trajectory,
) -> String {
    let (la, lb) = (Look::of(road, a, other), Look::of(road, b, other));
    let (sa, sb) = (la.seen, lb.seen);
    let mut parts: Vec<String> = [
        event(
            sa.contact(),
            sb.contact(),
            "touches the other car",
            "touch the other car",
        ),
        event(
            la.near_miss,
            lb.near_miss,
            "nearly touches the other car",
            "nearly touch the other car",
        ),
        event(
            la.touch_after,
            lb.touch_after,
            "ends heading into the other car",
            "end heading into the other car",
        ),
        event(
            sa.off_road,
            sb.off_road,
            "leaves the road",
            "leave the road",
        ),
        event(
            !sa.off_road && sa.beyond_edge > 0.0,
            !sb.off_road && sb.beyond_edge > 0.0,
            "crosses the road edge",
            "cross the road edge",
        ),
        event(sa.reversing, sb.reversing, "reverses", "reverse"),
        event(la.still, lb.still, "stops", "stop"),
    ]
    .into_iter()
    .flatten()
    .collect();
    // (how many times the visible threshold, phrase when A has more, phrase when B has more)
    let mut differences: Vec<(f64, String)> = Vec::new();
    let mut compare = |da: f64, db: f64, visible: f64, more: &str| {
        let d = da - db;
        if d.abs() >= visible {
            let who = if d > 0.0 { "A" } else { "B" };
            differences.push((d.abs() / visible, format!("{who} {more}")));
        }
    };
    if !sa.contact() && !sb.contact() {
        compare(
            sa.min_gap.min(0.3),
            sb.min_gap.min(0.3),
            GAP_VISIBLE,
            "keeps farther from the other car",
        );
    }
    compare(sa.mean_speed, sb.mean_speed, SPEED_VISIBLE, "drives faster");
    compare(
        -sa.lane_offset,
        -sb.lane_offset,
        LANE_VISIBLE,
        "keeps nearer a lane centre",
    );
    if sa.edge_clearance.min(sb.edge_clearance) < EDGE_NEAR {
        compare(
            sa.edge_clearance,
            sb.edge_clearance,
            EDGE_VISIBLE,
            "keeps farther from the road edge",
        );
    }
    compare(
        -sa.heading_error,
        -sb.heading_error,
        HEADING_VISIBLE,
        "points more along the road",
    );
    differences.sort_by(|x, y| y.0.total_cmp(&x.0));
    // Events crowd out differences: at most three phrases unless more events happen.
    let room = 3usize.saturating_sub(parts.len()).min(2);
    parts.extend(differences.into_iter().take(room).map(|(_, p)| p));
    if parts.is_empty() {
        return "A and B look almost the same.".to_string();
    }
    let mut text = parts.join("; ");
    if let Some(first) = text.get(..1) {
        text = first.to_uppercase() + &text[1..];
    }
    text + "."
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::tui::picture::tests::{oncoming, straight};
    use std::f64::consts::FRAC_PI_2;

    #[test]
    fn contact_is_named_first_and_invisible_differences_never() {
        let road = Road::default();
        let other = straight(0.0, 0.3, 0.05);
        // A runs into the other car from behind; B keeps its lane beside it, a little faster.
        let a = straight(0.0, 0.0, 0.16);
        let b = straight(0.13, 0.0, 0.1);
        let text = describe_difference(&road, &a, &b, &other);
        assert!(text.starts_with("A touches the other car"), "{text}");
        // Two cars 0.005 apart in the same lane at the same speed: nothing visible to claim.
        let c = straight(0.005, 0.0, 0.1);
        let d = straight(0.0, 0.0, 0.1);
        let far = straight(-0.13, 0.6, 0.1);
        assert_eq!(
            describe_difference(&road, &c, &d, &far),
            "A and B look almost the same."
        );
        // Standing still against driving on: B stops, A drives faster; no "moderate" claim.
        let still = straight(0.0, 0.0, 0.0);
        let text = describe_difference(&road, &d, &still, &far);
        assert_eq!(text, "B stops; A drives faster.", "{text}");
        // Off the road is named, whoever does it.
        let off = straight(0.25, 0.0, 0.1);
        let text = describe_difference(&road, &d, &off, &far);
        assert!(text.starts_with("B leaves the road"), "{text}");
    }

    #[test]
    fn a_drive_that_ends_heading_into_the_other_car_is_named() {
        let road = Road::default();
        // An oncoming car in your lane: A crawls on in it (0.4 apart at the end, closing at 0.4
        // per second), B keeps the same pace in the next lane.
        let (a, b) = (straight(0.0, 0.0, 0.02), straight(0.13, 0.0, 0.02));
        let text = describe_difference(&road, &a, &b, &oncoming(0.0, 0.8, 0.06));
        assert!(
            text.starts_with("A ends heading into the other car"),
            "{text}"
        );
        assert!(!text.contains("touches"), "{text}");
    }

    #[test]
    fn pulling_away_and_a_close_start_are_not_events() {
        let road = Road::default();
        // From rest: the first Euler step moves nothing, but the car is pulling away.
        let pulling: Trajectory = Trajectory {
            states: std::array::from_fn(|k| {
                let k = k as f64;
                [0.0, 0.05 * k * (k - 1.0) / 2.0, FRAC_PI_2, 0.25 * k]
            }),
        };
        let far = straight(-0.13, 0.8, 0.1);
        let text = describe_difference(&road, &pulling, &straight(0.0, 0.0, 0.1), &far);
        assert!(!text.contains("stops"), "{text}");
        // Both start 0.02 behind the other car; B falls back: no near miss is named for it.
        let ahead = straight(0.0, 0.17, 0.1);
        let falls_back = straight(0.0, 0.0, 0.05);
        let closes_in = straight(0.0, 0.0, 0.103);
        let text = describe_difference(&road, &closes_in, &falls_back, &ahead);
        assert!(text.starts_with("A nearly touches the other car"), "{text}");
        assert!(!text.contains("B nearly"), "{text}");
    }
}
