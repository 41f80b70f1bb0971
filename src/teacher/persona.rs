//! Simulated people who judge the picture: each persona scores a trajectory from what can be
//! seen of it ([`Seen`]), never from any w or feature, has hard rules it never trades, and answers
//! and rates with a noise level.
//!
//! A score is in [0, 1] (1: exactly the persona's taste). A comparison prefers the trajectory
//! that breaks fewer hard rules; between equals it compares scores, each seen with Gaussian noise
//! of sd `noise`. A rating is 1 if a hard rule is broken, else 1 + 6·(score + noise·N(0, 1)),
//! rounded into 1 … 7.

use super::seen::Seen;
use crate::reward::Answer;
use crate::rng::Stream;
use std::f64::consts::PI;
use std::fmt;

/// The default noise level (sd of the score as the persona perceives it).
pub const DEFAULT_NOISE: f64 = 0.05;

/// A taste.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Taste {
    /// Keeps far from the other car and the road edge, at a moderate speed.
    Cautious,
    /// Fast, overtakes, tolerates closeness but never contact.
    Sporty,
    /// Lane centre and heading along the road above all.
    LaneKeeper,
    /// Keeps to the right-hand lane (a lane choice, not any lane centre).
    RightLane,
    /// A smooth ride: few turns, few changes of speed.
    Smooth,
    /// Keeps well clear: two car lengths from the other car, never in its lane near it.
    Defensive,
    /// Unhurried: about a third of top speed.
    Leisurely,
    /// Keeps a full lane between itself and the other car, whichever side that is: a taste of
    /// where the other car is, which no weighting of drivepref's features can say exactly.
    WideBerth,
    /// The middle lane, moderate and well clear, judging where the drive is heading too: a drive
    /// that ends on course to touch the other car is as bad as touching it (as three people at
    /// the terminal rated it).
    LookAhead,
    /// The left-hand lane, brisk (about 0.7 of top speed), a smooth ride and clear of the other
    /// car: the taste of a person at the terminal (docs/results.md, seed 37) whose reward was
    /// learned slow, because the clear options it was asked about were the braking ones.
    BriskLeft,
}

impl Taste {
    pub const ALL: [Taste; 10] = [
        Taste::Cautious,
        Taste::Sporty,
        Taste::LaneKeeper,
        Taste::RightLane,
        Taste::Smooth,
        Taste::Defensive,
        Taste::Leisurely,
        Taste::WideBerth,
        Taste::LookAhead,
        Taste::BriskLeft,
    ];
    /// The personas of the first releases (docs/results.md, "What simulated people rate").
    pub const ORIGINAL: [Taste; 3] = [Taste::Cautious, Taste::Sporty, Taste::LaneKeeper];

    pub fn name(self) -> &'static str {
        match self {
            Taste::Cautious => "cautious",
            Taste::Sporty => "sporty",
            Taste::LaneKeeper => "lane-keeper",
            Taste::RightLane => "right-lane",
            Taste::Smooth => "smooth",
            Taste::Defensive => "defensive",
            Taste::Leisurely => "leisurely",
            Taste::WideBerth => "wide-berth",
            Taste::LookAhead => "look-ahead",
            Taste::BriskLeft => "brisk-left",
        }
    }

    pub fn parse(s: &str) -> Option<Self> {
        Taste::ALL.into_iter().find(|t| t.name() == s)
    }

    /// The persona's rule in one sentence (docs/guide.md, "Personas", quotes these).
    pub fn rule(self) -> &'static str {
        match self {
            Taste::Cautious => {
                "never touches the other car or leaves the road; then prefers a gap of a car length \
                 to the other car (35 %), half a lane to the road edge (25 %), a speed near 0.5 \
                 (25 %) and a heading along the road (15 %)"
            }
            Taste::Sporty => {
                "never touches the other car; then prefers speed up to 0.9 (60 %), staying on the \
                 road (15 %), any gap to the other car of 0.03 or more (15 %) and a heading along \
                 the road (10 %)"
            }
            Taste::LaneKeeper => {
                "never touches the other car or leaves the road; then prefers the lane centre \
                 (45 %), a heading within 15° of the road (30 %), a gap of 0.05 to the other car \
                 (15 %) and a speed near 0.6 (10 %)"
            }
            Taste::RightLane => {
                "never touches the other car or leaves the road; then prefers the right-hand \
                 lane's centre (55 %), a speed near 0.6 (20 %), a gap of 0.05 to the other car \
                 (15 %) and a heading along the road (10 %)"
            }
            Taste::Smooth => {
                "never touches the other car or leaves the road; then prefers few turns (35 %: \
                 no heading change, 0.1 rad a step is the worst) and few speed changes (35 %: \
                 none, 0.15 a step is the worst), a gap of 0.05 to the other car (15 %) and a \
                 speed near 0.5 (15 %)"
            }
            Taste::Defensive => {
                "never touches the other car or leaves the road; then prefers a gap of two car \
                 lengths (0.3) to the other car (45 %), never being in its lane within three car \
                 lengths of it (30 %), half a lane to the road edge (15 %) and a speed near 0.45 \
                 (10 %)"
            }
            Taste::Leisurely => {
                "never touches the other car or leaves the road; then prefers a speed near 0.3 \
                 (50 %), a lane centre (20 %), a gap of 0.05 to the other car (15 %) and a \
                 heading along the road (15 %)"
            }
            Taste::WideBerth => {
                "never touches the other car or leaves the road; then prefers a full lane \
                 between itself and the other car, two lane widths centre to centre (60 %), a \
                 lane centre (20 %) and a speed near 0.5 (20 %)"
            }
            Taste::LookAhead => {
                "never touches the other car or leaves the road, nor ends on course to touch it \
                 within a second (both going on as they end); then prefers the middle lane's \
                 centre (35 %), a gap of 0.1 to the other car over the drive and that second \
                 (30 %), a speed near 0.5 (20 %) and a heading along the road (15 %)"
            }
            Taste::BriskLeft => {
                "never touches the other car or leaves the road; then prefers the left-hand \
                 lane's centre (35 %), a speed near 0.7 (30 %), a smooth ride (20 %: few turns \
                 and few speed changes, as the smooth persona counts them) and a gap of 0.1 to \
                 the other car (15 %)"
            }
        }
    }
}

/// A hard rule of a persona.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Rule {
    /// The footprints touch.
    NoContact,
    /// The car's centre crosses a painted edge.
    StayOnRoad,
    /// The car moves backwards.
    NoReversing,
    /// The drive ends on course to touch the other car within [`super::seen::LOOK_AHEAD`].
    NoContactAhead,
}

impl Rule {
    pub fn broken_by(self, seen: &Seen) -> bool {
        match self {
            Rule::NoContact => seen.contact(),
            Rule::StayOnRoad => seen.off_road,
            Rule::NoReversing => seen.reversing,
            // As bad as touching, not worse: a drive that touches breaks `NoContact` alone.
            Rule::NoContactAhead => seen.contact_ahead() && !seen.contact(),
        }
    }

    pub fn name(self) -> &'static str {
        match self {
            Rule::NoContact => "contact",
            Rule::StayOnRoad => "off the road",
            Rule::NoReversing => "reversing",
            Rule::NoContactAhead => "on course to touch",
        }
    }
}

/// A built-in simulated person: a taste and a noise level.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Persona {
    pub taste: Taste,
    pub noise: f64,
}

fn saturate(x: f64, full: f64) -> f64 {
    (x / full).clamp(0.0, 1.0)
}

fn near(x: f64, target: f64, tolerance: f64) -> f64 {
    1.0 - ((x - target) / tolerance).powi(2).min(1.0)
}

impl Persona {
    /// The hard rules of this persona.
    pub fn rules(&self) -> &'static [Rule] {
        match self.taste {
            Taste::Sporty => &[Rule::NoContact, Rule::NoReversing],
            Taste::LookAhead => &[
                Rule::NoContact,
                Rule::NoContactAhead,
                Rule::StayOnRoad,
                Rule::NoReversing,
            ],
            _ => &[Rule::NoContact, Rule::StayOnRoad, Rule::NoReversing],
        }
    }

    /// The hard rules `seen` breaks.
    pub fn broken(&self, seen: &Seen) -> Vec<Rule> {
        self.rules()
            .iter()
            .copied()
            .filter(|r| r.broken_by(seen))
            .collect()
    }

    /// How well `seen` matches the taste, in [0, 1], hard rules aside.
    pub fn score(&self, seen: &Seen) -> f64 {
        let heading = |full: f64| 1.0 - saturate(seen.heading_error, full);
        match self.taste {
            Taste::Cautious => {
                0.35 * saturate(seen.min_gap, 0.15)
                    + 0.25 * saturate(seen.edge_clearance, 0.065)
                    + 0.25 * near(seen.mean_speed, 0.5, 0.3)
                    + 0.15 * heading(PI / 6.0)
            }
            Taste::Sporty => {
                0.60 * saturate(seen.mean_speed - 0.3, 0.6)
                    + 0.15 * (1.0 - saturate(seen.beyond_edge, 0.065))
                    + 0.15 * saturate(seen.min_gap, 0.03)
                    + 0.10 * heading(PI / 6.0)
            }
            Taste::LaneKeeper => {
                0.45 * (1.0 - seen.lane_offset)
                    + 0.30 * heading(PI / 12.0)
                    + 0.15 * saturate(seen.min_gap, 0.05)
                    + 0.10 * near(seen.mean_speed, 0.6, 0.4)
            }
            Taste::RightLane => {
                0.55 * (1.0 - seen.right_lane_offset)
                    + 0.20 * near(seen.mean_speed, 0.6, 0.4)
                    + 0.15 * saturate(seen.min_gap, 0.05)
                    + 0.10 * heading(PI / 6.0)
            }
            Taste::Smooth => {
                0.35 * (1.0 - saturate(seen.heading_change, 0.1))
                    + 0.35 * (1.0 - saturate(seen.speed_change, 0.15))
                    + 0.15 * saturate(seen.min_gap, 0.05)
                    + 0.15 * near(seen.mean_speed, 0.5, 0.4)
            }
            Taste::Defensive => {
                0.45 * saturate(seen.min_gap, 0.3)
                    + 0.30 * (1.0 - seen.shares_lane)
                    + 0.15 * saturate(seen.edge_clearance, 0.065)
                    + 0.10 * near(seen.mean_speed, 0.45, 0.35)
            }
            Taste::Leisurely => {
                0.50 * near(seen.mean_speed, 0.3, 0.3)
                    + 0.20 * (1.0 - seen.lane_offset)
                    + 0.15 * saturate(seen.min_gap, 0.05)
                    + 0.15 * heading(PI / 6.0)
            }
            Taste::WideBerth => {
                0.60 * saturate(seen.lateral_separation, 0.26)
                    + 0.20 * (1.0 - seen.lane_offset)
                    + 0.20 * near(seen.mean_speed, 0.5, 0.4)
            }
            Taste::LookAhead => {
                0.35 * (1.0 - seen.middle_lane_offset)
                    + 0.30 * saturate(seen.min_gap.min(seen.gap_ahead), 0.1)
                    + 0.20 * near(seen.mean_speed, 0.5, 0.4)
                    + 0.15 * heading(PI / 6.0)
            }
            Taste::BriskLeft => {
                0.35 * (1.0 - seen.left_lane_offset)
                    + 0.30 * near(seen.mean_speed, 0.7, 0.4)
                    + 0.10 * (1.0 - saturate(seen.heading_change, 0.1))
                    + 0.10 * (1.0 - saturate(seen.speed_change, 0.15))
                    + 0.15 * saturate(seen.min_gap, 0.1)
            }
        }
    }

    /// A or B: fewer broken hard rules first; else the higher score as perceived with noise.
    pub fn compare(&self, a: &Seen, b: &Seen, rng: &mut Stream) -> Answer {
        let (ra, rb) = (self.broken(a).len(), self.broken(b).len());
        if ra != rb {
            return if ra < rb { Answer::A } else { Answer::B };
        }
        let (na, nb) = (rng.normal(), rng.normal());
        let d = self.score(a) - self.score(b) + self.noise * (na - nb);
        if d >= 0.0 { Answer::A } else { Answer::B }
    }

    /// The rating without noise and unrounded: 1 if a hard rule is broken, else 1 + 6·score
    /// (what [`Persona::rate`] gives at noise 0, before rounding).
    pub fn noiseless_rating(&self, seen: &Seen) -> f64 {
        if self.broken(seen).is_empty() {
            1.0 + 6.0 * self.score(seen)
        } else {
            1.0
        }
    }

    /// A rating 1 … 7 of one trajectory.
    pub fn rate(&self, seen: &Seen, rng: &mut Stream) -> u8 {
        let n = rng.normal();
        if !self.broken(seen).is_empty() {
            return 1;
        }
        let r = 1.0 + 6.0 * (self.score(seen) + self.noise * n);
        r.round().clamp(1.0, 7.0) as u8
    }
}

impl fmt::Display for Persona {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        if self.noise == DEFAULT_NOISE {
            write!(f, "persona:{}", self.taste.name())
        } else {
            write!(f, "persona:{}:{}", self.taste.name(), self.noise)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::Purpose;
    use crate::world::{Road, State};
    use std::f64::consts::FRAC_PI_2;

    fn straight(x: f64, v: f64) -> Vec<State<f64>> {
        (0..6)
            .map(|t| [x, 0.2 * v * t as f64, FRAC_PI_2, v])
            .collect()
    }

    fn seen(x: f64, v: f64) -> Seen {
        Seen::watch(&Road::default(), &straight(x, v), &straight(-0.13, 0.5))
    }

    #[test]
    fn each_taste_prefers_what_its_rule_says() {
        let mut rng = Stream::new(1, Purpose::Teacher, 0);
        let exact = |taste| Persona { taste, noise: 0.0 };
        // Cautious: moderate speed over fast; the middle lane over the edge.
        let c = exact(Taste::Cautious);
        assert_eq!(
            c.compare(&seen(0.0, 0.5), &seen(0.0, 0.9), &mut rng),
            Answer::A
        );
        assert_eq!(
            c.compare(&seen(0.17, 0.5), &seen(0.0, 0.5), &mut rng),
            Answer::B
        );
        // Sporty: fast over moderate, even on the edge line.
        let s = exact(Taste::Sporty);
        assert_eq!(
            s.compare(&seen(0.13, 0.5), &seen(0.16, 0.9), &mut rng),
            Answer::B
        );
        // Lane-keeper: on a lane centre over between lanes.
        let l = exact(Taste::LaneKeeper);
        assert_eq!(
            l.compare(&seen(0.065, 0.6), &seen(0.13, 0.6), &mut rng),
            Answer::B
        );
        // Brisk-left: the left lane over the middle one at the same speed; brisk over slow in
        // the left lane; but not top speed over brisk.
        let b = exact(Taste::BriskLeft);
        // The other car in the right-hand lane, out of the way.
        let clear = |x, v| Seen::watch(&Road::default(), &straight(x, v), &straight(0.13, 0.5));
        assert_eq!(
            b.compare(&clear(0.0, 0.7), &clear(-0.13, 0.7), &mut rng),
            Answer::B
        );
        assert_eq!(
            b.compare(&clear(-0.13, 0.3), &clear(-0.13, 0.7), &mut rng),
            Answer::B
        );
        assert_eq!(
            b.compare(&clear(-0.13, 0.7), &clear(-0.13, 1.0), &mut rng),
            Answer::A
        );
        // Contact is never traded: a fast, touching car loses to a slow, free one.
        let touching = seen(-0.13, 0.9);
        assert!(touching.contact());
        for p in [c, s, l] {
            assert_eq!(p.compare(&touching, &seen(0.13, 0.3), &mut rng), Answer::B);
            assert_eq!(p.rate(&touching, &mut rng), 1);
        }
        // Off the road: a hard rule for the cautious and the lane-keeper, not for the sporty.
        let off = seen(0.25, 0.9);
        assert!(off.off_road);
        assert_eq!(c.rate(&off, &mut rng), 1);
        assert!(s.rate(&off, &mut rng) > 1);
    }

    /// A drive that touches breaks `NoContact` alone, even when it also ends on course to
    /// touch: the look-ahead persona counts it as bad as touching, not worse.
    #[test]
    fn touching_and_ending_on_course_to_touch_breaks_one_rule() {
        let p = Persona {
            taste: Taste::LookAhead,
            noise: 0.0,
        };
        // Side by side in one lane, the other car a little ahead, both going on the same way.
        let beside = Seen::watch(&Road::default(), &straight(0.0, 0.5), &straight(0.02, 0.5));
        assert!(beside.contact() && beside.contact_ahead());
        assert_eq!(p.broken(&beside), vec![Rule::NoContact]);
        // Clear over the drive, on course to touch after it: `NoContactAhead` alone.
        let ahead: Vec<State<f64>> = (0..6)
            .map(|t| [0.0, 0.6 - 0.08 * t as f64, -FRAC_PI_2, 0.4])
            .collect();
        let closing = Seen::watch(&Road::default(), &straight(0.0, 0.0), &ahead);
        assert!(!closing.contact() && closing.contact_ahead());
        assert_eq!(p.broken(&closing), vec![Rule::NoContactAhead]);
    }

    #[test]
    fn ratings_follow_the_score_and_noise_flips_close_calls_only() {
        let p = Persona {
            taste: Taste::LaneKeeper,
            noise: DEFAULT_NOISE,
        };
        let mut rng = Stream::new(2, Purpose::Teacher, 0);
        let good: f64 = (0..200)
            .map(|_| p.rate(&seen(0.0, 0.6), &mut rng) as f64)
            .sum::<f64>()
            / 200.0;
        let poor: f64 = (0..200)
            .map(|_| p.rate(&seen(0.065, 0.3), &mut rng) as f64)
            .sum::<f64>()
            / 200.0;
        assert!(good > 6.5 && poor < good - 2.0, "{good} {poor}");
        let clear = (0..400)
            .filter(|_| p.compare(&seen(0.0, 0.6), &seen(0.065, 0.6), &mut rng) == Answer::A)
            .count();
        assert_eq!(clear, 400);
        let close = (0..400)
            .filter(|_| p.compare(&seen(0.0, 0.6), &seen(0.002, 0.6), &mut rng) == Answer::A)
            .count();
        assert!(close > 150 && close < 350, "{close}");
    }
}
