//! What a lane plot must make visible beyond the two paths, up to the step shown: the moment the
//! cars' footprints meet, the steps in which a car reverses or stands still, and a car beyond the
//! pane's sides. Measured from the states over the continuous motion (`world::geometry`), never
//! from the features, so the screen says what a person would see if the cars were real.

use crate::world::geometry::{SUBSTEPS, corners, footprint_gap, footprints_overlap, motion};
use crate::world::{Road, State, Trajectory};

/// Below this distance in one step (0.2 s), ending below [`STILL_SPEED`], a car counts as
/// standing still (road units; a car is 0.15 long).
pub const STILL_DISTANCE: f64 = 0.004;
/// A car moving slower than this at the end of a still step has stopped; a car starting from
/// rest also moves nothing in its first step (the Euler step moves it at its speed at t), but it
/// is pulling away, not stopped.
pub const STILL_SPEED: f64 = 0.02;

/// Closer than this (road units) without touching is a near miss worth naming and drawing (a car
/// is 0.15 long, 0.075 wide; about one cell of an 80-column plot).
pub const NEAR_MISS: f64 = crate::world::limits::CLEAR_MARGIN;
/// How much nearer than at the start a near miss must come (road units): a gap at the start is
/// the scenario's, the same in A and B.
pub const START_GAP_SLACK: f64 = 0.005;
/// The road edge is worth drawing the body at (and naming) when the footprint comes this near.
pub const EDGE_NEAR: f64 = 0.04;
/// Nearer the edge than this (road units, a third of a cell of an 80-column plot), the body
/// rides on it: the note says "on edge".
pub const ON_EDGE: f64 = 0.01;
/// A car whose speed at the end is above this has not stopped, whatever it did before.
pub const STOPPED_SPEED: f64 = 0.05;
/// How far past the end of a drive (seconds) the picture looks for a touch, both cars going on
/// as they end (heading and speed held): what a person reads from two cars closing at the end
/// of the plot, which the drive's own 1 s does not contain.
pub const COAST_AHEAD: f64 = crate::world::geometry::LOOK_AHEAD;
/// Going on past a drive's end is followed every this many seconds.
pub use crate::world::geometry::COAST_STEP;

/// Both cars at one moment of the continuous motion.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Moment {
    pub human: State<f64>,
    pub other: State<f64>,
    /// Time in steps (fractional: the motion is followed between states).
    pub step: f64,
}

/// The first moment the two footprints overlap.
pub type Contact = Moment;

/// How one car moves in each step shown.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Motion {
    Forward,
    /// It moves backwards along its heading (or its speed is negative).
    Reversing,
    /// It moves less than [`STILL_DISTANCE`] and ends the step slower than [`STILL_SPEED`].
    Still,
}

/// What happens to one car up to the step shown.
#[derive(Clone, Debug, PartialEq)]
pub struct CarHappenings {
    /// The motion of each step 0 → 1, 1 → 2, … up to the step shown.
    pub steps: Vec<Motion>,
    /// Whether some state shown lies beyond the pane's sides (`x_range`).
    pub leaves_pane: bool,
    /// Speed at the start, at the step shown, and the mean over the states shown.
    pub speed: SpeedReadout,
}

/// The longest speed line with the mean, for speeds in [0, 1]:
/// `speed 0.00->0.00 mean 0.00 moderate`.
pub const LONG_SPEED_LINE: usize = 35;

/// What the speed readout under a plot says.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SpeedReadout {
    pub start: f64,
    pub end: f64,
    pub mean: f64,
}

impl SpeedReadout {
    /// Slow, moderate or fast, of the mean (top speed is 1: u₂ = 1 against friction 1).
    pub fn word(&self) -> &'static str {
        if self.mean < 0.3 {
            "slow"
        } else if self.mean <= 0.7 {
            "moderate"
        } else {
            "fast"
        }
    }

    /// `v 0.50->0.62 moderate`, or `speed 0.50->0.62 mean 0.55 moderate` in a pane of at least
    /// [`LONG_SPEED_LINE`] columns: whether the mean is shown depends on the width alone, so
    /// that A's and B's lines read alike.
    pub fn line(&self, width: usize) -> String {
        let short = format!("v {:.2}->{:.2} {}", self.start, self.end, self.word());
        let long = format!(
            "speed {:.2}->{:.2} mean {:.2} {}",
            self.start,
            self.end,
            self.mean,
            self.word()
        );
        // A negative speed (reversing) can make the long line longer still: short then.
        if width >= LONG_SPEED_LINE && long.chars().count() <= width {
            long
        } else {
            short
        }
    }
}

impl CarHappenings {
    fn of(t: &Trajectory, step: usize, x_range: (f64, f64)) -> Self {
        let shown = &t.states[..=step.min(t.states.len() - 1)];
        let steps = shown
            .windows(2)
            .map(|w| {
                let (dx, dy) = (w[1][0] - w[0][0], w[1][1] - w[0][1]);
                let along = dx * w[0][2].cos() + dy * w[0][2].sin();
                if (dx * dx + dy * dy).sqrt() < STILL_DISTANCE && w[1][3].abs() < STILL_SPEED {
                    Motion::Still
                } else if along < 0.0 || w[1][3] < 0.0 {
                    Motion::Reversing
                } else {
                    Motion::Forward
                }
            })
            .collect();
        let leaves_pane = shown.iter().any(|s| s[0] < x_range.0 || s[0] > x_range.1);
        let speed = SpeedReadout {
            start: shown[0][3],
            end: shown[shown.len() - 1][3],
            mean: shown.iter().map(|s| s[3]).sum::<f64>() / shown.len() as f64,
        };
        CarHappenings {
            steps,
            leaves_pane,
            speed,
        }
    }

    pub fn reverses(&self) -> bool {
        self.steps.contains(&Motion::Reversing)
    }

    /// It stood still in some step and is not moving at the end (above [`STOPPED_SPEED`] it has
    /// driven on, and "stops" would be false of what the plot shows last).
    pub fn stands_still(&self) -> bool {
        self.steps.contains(&Motion::Still) && self.speed.end.abs() <= STOPPED_SPEED
    }
}

/// Everything the plot marks, up to the step shown.
#[derive(Clone, Debug, PartialEq)]
pub struct Happenings {
    pub contact: Option<Contact>,
    /// The closest approach, when it is a near miss (nearer than [`NEAR_MISS`] without touching,
    /// and nearer than at the start).
    pub near_miss: Option<Moment>,
    /// Where your car's footprint comes nearest a painted edge (or farthest beyond it), when that
    /// is within [`EDGE_NEAR`] of it.
    pub edge: Option<State<f64>>,
    /// When the whole drive is shown without contact: the seconds after its end until the
    /// footprints would meet, both cars going on as they end, if within [`COAST_AHEAD`].
    pub touch_after: Option<f64>,
    pub human: CarHappenings,
    pub other: CarHappenings,
}

/// The first moment (seconds) within [`COAST_AHEAD`] at which two cars going on from `human`
/// and `other` with heading and speed held would touch, followed every [`COAST_STEP`].
pub fn touch_going_on(human: &State<f64>, other: &State<f64>) -> Option<f64> {
    let h = COAST_STEP;
    let n = (COAST_AHEAD / h).round() as usize;
    let at = crate::world::geometry::going_on;
    (1..=n)
        .map(|k| k as f64 * h)
        .find(|&t| footprints_overlap(&at(human, t), &at(other, t)))
}

/// The footprint's clearance from the painted edges: negative beyond them.
pub fn edge_clearance(road: &Road, s: &State<f64>) -> f64 {
    let [lo, hi] = road.painted_edges();
    corners(s)
        .iter()
        .map(|c| (c.0 - lo).min(hi - c.0))
        .fold(f64::INFINITY, f64::min)
}

impl Happenings {
    /// Watch `human` and `other` from step 0 to `step`, on `road`, in a pane spanning `x_range`.
    pub fn up_to(
        road: &Road,
        human: &Trajectory,
        other: &Trajectory,
        step: usize,
        x_range: (f64, f64),
    ) -> Self {
        let last = step.min(human.states.len() - 1);
        let (hm, om) = (
            motion(&human.states[..=last]),
            motion(&other.states[..=last]),
        );
        let moment = |i: usize| Moment {
            human: hm[i],
            other: om[i],
            step: i as f64 / SUBSTEPS as f64,
        };
        let contact = hm
            .iter()
            .zip(&om)
            .position(|(h, o)| footprints_overlap(h, o))
            .map(moment);
        let near_miss = if contact.is_some() {
            None
        } else {
            let start_gap = footprint_gap(&human.states[0], &other.states[0]);
            let (i, gap) = hm
                .iter()
                .zip(&om)
                .map(|(h, o)| footprint_gap(h, o))
                .enumerate()
                .fold(
                    (0, f64::INFINITY),
                    |best, (i, g)| {
                        if g < best.1 { (i, g) } else { best }
                    },
                );
            (gap < NEAR_MISS && gap < start_gap - START_GAP_SLACK).then(|| moment(i))
        };
        let edge = hm
            .iter()
            .map(|s| (edge_clearance(road, s), *s))
            .fold(None, |best: Option<(f64, State<f64>)>, (c, s)| match best {
                Some((b, _)) if b <= c => best,
                _ => Some((c, s)),
            })
            .filter(|(c, _)| *c < EDGE_NEAR)
            .map(|(_, s)| s);
        let whole = last + 1 == human.states.len();
        let touch_after = if whole && contact.is_none() {
            touch_going_on(&human.states[last], &other.states[last])
        } else {
            None
        };
        Happenings {
            contact,
            near_miss,
            edge,
            touch_after,
            human: CarHappenings::of(human, last, x_range),
            other: CarHappenings::of(other, last, x_range),
        }
    }

    /// A few words for the pane's note line: contact first, then leaving the pane, the road
    /// edge, reversing, standing still (`dt`: seconds per step). Empty when none of these
    /// happens.
    pub fn note(&self, road: &Road, dt: f64) -> String {
        let mut words = Vec::new();
        if let Some(c) = self.contact {
            words.push(format!("X touch {:.1}s", c.step * dt));
        } else if self.near_miss.is_some() {
            words.push("x near miss".to_string());
        }
        if let Some(t) = self.touch_after {
            words.push(format!("! touch +{t:.1}s"));
        }
        if self.human.leaves_pane {
            words.push("<> off pane".to_string());
        }
        if let Some(s) = self.edge {
            let [lo, hi] = road.painted_edges();
            if s[0] < lo || s[0] > hi {
                words.push("() off road".to_string());
            } else if edge_clearance(road, &s) < 0.0 {
                words.push("() over edge".to_string());
            } else if edge_clearance(road, &s) < ON_EDGE {
                words.push("() on edge".to_string());
            }
        }
        if self.human.reverses() {
            words.push("~ reverses".to_string());
        }
        if self.human.stands_still() {
            words.push("stops".to_string());
        }
        if self.other.reverses() {
            words.push("r reverses".to_string());
        }
        words.join(" ")
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use crate::world::HORIZON;
    use std::f64::consts::FRAC_PI_2;

    /// Whether a speed line shows the mean depends on the pane's width alone (A's and B's alike):
    /// every speed in [0, 1] fits [`LONG_SPEED_LINE`], and one column less shows none.
    #[test]
    fn the_speed_line_form_depends_on_the_width_alone() {
        for start in [0.0, 0.2, 0.98, 1.0] {
            for end in [0.0, 0.43, 1.0] {
                for mean in [0.1, 0.5, 0.97, 1.0] {
                    let s = SpeedReadout { start, end, mean };
                    let long = s.line(LONG_SPEED_LINE);
                    assert!(
                        long.starts_with("speed ") && long.contains(" mean "),
                        "{long}"
                    );
                    assert!(long.chars().count() <= LONG_SPEED_LINE, "{long}");
                    assert!(s.line(LONG_SPEED_LINE - 1).starts_with("v "));
                }
            }
        }
        let reversing = SpeedReadout {
            start: 0.5,
            end: -0.05,
            mean: 0.5,
        };
        assert!(reversing.line(LONG_SPEED_LINE).starts_with("v "));
        assert!(reversing.line(60).starts_with("speed "));
    }

    /// A car driving straight up the road from (x, y0), `per_step` road units per step (its
    /// speed state consistent with dt = 0.2).
    pub(crate) fn straight(x: f64, y0: f64, per_step: f64) -> Trajectory {
        Trajectory {
            states: std::array::from_fn(|k| {
                [x, y0 + per_step * k as f64, FRAC_PI_2, per_step / 0.2]
            }),
        }
    }

    /// A car driving straight *down* the road from (x, y0), `per_step` road units per step.
    pub(crate) fn oncoming(x: f64, y0: f64, per_step: f64) -> Trajectory {
        Trajectory {
            states: std::array::from_fn(|k| {
                [x, y0 - per_step * k as f64, 3.0 * FRAC_PI_2, per_step / 0.2]
            }),
        }
    }

    #[test]
    fn cars_closing_at_the_end_are_named_with_the_time_to_touch() {
        let road = Road::default();
        let x_range = (-0.3, 0.3);
        // Head-on in one lane: 0.4 apart (centres) at the end, closing at 0.1 + 0.3 per second;
        // the footprints (0.15 long) meet 0.625 s after the end.
        let (h, o) = (straight(0.0, 0.0, 0.02), oncoming(0.0, 0.8, 0.06));
        let seen = Happenings::up_to(&road, &h, &o, HORIZON, x_range);
        assert_eq!(seen.contact, None);
        let t = seen.touch_after.expect("on course to touch");
        assert!((0.6..=0.675).contains(&t), "{t}");
        let note = seen.note(&road, 0.2);
        assert!(note.contains(&format!("! touch +{t:.1}s")), "{note}");
        // The plausible library's `warned` reads the same warning (and none where it is absent).
        let warned = |h: &Trajectory, o: &Trajectory| {
            crate::world::geometry::warned(&road, &h.states, &o.states)
        };
        assert!(warned(&h, &o));
        // Only of the whole drive: a step before the end, the plot has not ended.
        assert_eq!(
            Happenings::up_to(&road, &h, &o, HORIZON - 1, x_range).touch_after,
            None
        );
        // Catching a slower car: 0.25 apart at the end, closing at 0.25 per second: 0.4 s (the
        // exact meeting falls on a step, so rounding may put it one step later).
        let (h, o) = (straight(0.0, 0.0, 0.1), straight(0.0, 0.5, 0.05));
        let t = Happenings::up_to(&road, &h, &o, HORIZON, x_range)
            .touch_after
            .expect("catching up");
        assert!((0.375..=0.43).contains(&t), "{t}");
        assert!(warned(&h, &o));
        // Beside, or too far to meet within a second, or already touching: nothing to add.
        let (h, o) = (straight(0.0, 0.0, 0.1), straight(0.13, 0.0, 0.1));
        assert_eq!(
            Happenings::up_to(&road, &h, &o, HORIZON, x_range).touch_after,
            None
        );
        let (h, o) = (straight(0.0, 0.0, 0.02), oncoming(0.0, 3.0, 0.06));
        assert_eq!(
            Happenings::up_to(&road, &h, &o, HORIZON, x_range).touch_after,
            None
        );
        assert!(!warned(&h, &o));
        let (h, o) = (straight(0.0, 0.0, 0.16), straight(0.0, 0.3, 0.05));
        let seen = Happenings::up_to(&road, &h, &o, HORIZON, x_range);
        assert!(seen.contact.is_some() && seen.touch_after.is_none());
    }

    #[test]
    fn contact_reversing_and_leaving_are_seen_when_they_happen() {
        let x_range = (-0.3, 0.3);
        // Same lane, the human car 0.3 behind and 0.11 per step faster: bumpers meet after 1.36
        // steps, first seen at the next of 8 samples per step, 1.375.
        let (h, o) = (straight(0.0, 0.0, 0.16), straight(0.0, 0.3, 0.05));
        assert_eq!(
            Happenings::up_to(&Road::default(), &h, &o, 1, x_range).contact,
            None
        );
        let c = Happenings::up_to(&Road::default(), &h, &o, 5, x_range)
            .contact
            .expect("they touch");
        assert!((c.step - 1.375).abs() < 1e-9, "{c:?}");
        // The moment is where each car is then: yours at 0.22, the other at 0.36875.
        assert!((c.human[1] - 0.22).abs() < 1e-9, "{c:?}");
        assert!((c.other[1] - 0.36875).abs() < 1e-9, "{c:?}");
        // Backwards along the heading: reversing; not moving: still; beside: no contact.
        let back = straight(0.13, 0.5, -0.05);
        let still = straight(-0.13, 0.5, 0.0);
        let seen = Happenings::up_to(&Road::default(), &back, &still, 5, x_range);
        assert_eq!(seen.contact, None);
        assert!(seen.human.reverses() && !seen.human.stands_still());
        assert!(seen.other.stands_still() && !seen.other.reverses());
        assert_eq!(seen.note(&Road::default(), 0.2), "~ reverses");
        let off = straight(0.35, 0.0, 0.1);
        let seen = Happenings::up_to(&Road::default(), &off, &o, 5, x_range);
        assert!(seen.human.leaves_pane && !seen.other.leaves_pane);
        assert!(
            Happenings::up_to(&Road::default(), &h, &o, 5, x_range)
                .note(&Road::default(), 0.2)
                .starts_with("X touch 0.")
        );
    }
}
