//! What a lane plot must make visible beyond the two paths, up to the step shown: the moment the
//! cars' footprints meet, the steps in which a car reverses or stands still, and a car beyond the
//! pane's sides. Measured from the states over the continuous motion (`world::geometry`), never
//! from the features, so the screen says what a person would see if the cars were real.

use crate::world::Trajectory;
use crate::world::geometry::{SUBSTEPS, footprints_overlap, motion};

/// Below this distance in one step (0.2 s), ending below [`STILL_SPEED`], a car counts as
/// standing still (road units; a car is 0.15 long).
pub const STILL_DISTANCE: f64 = 0.004;
/// A car moving slower than this at the end of a still step has stopped; a car starting from
/// rest also moves nothing in its first step (the Euler step moves it at its speed at t), but it
/// is pulling away, not stopped.
pub const STILL_SPEED: f64 = 0.02;

/// The first moment the two footprints overlap.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Contact {
    /// Midway between the two cars' centres at that moment.
    pub at: (f64, f64),
    /// Time in steps (fractional: the motion is followed between states).
    pub step: f64,
}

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
        CarHappenings { steps, leaves_pane }
    }

    pub fn reverses(&self) -> bool {
        self.steps.contains(&Motion::Reversing)
    }

    pub fn stands_still(&self) -> bool {
        self.steps.contains(&Motion::Still)
    }
}

/// Everything the plot marks, up to the step shown.
#[derive(Clone, Debug, PartialEq)]
pub struct Happenings {
    pub contact: Option<Contact>,
    pub human: CarHappenings,
    pub other: CarHappenings,
}

impl Happenings {
    /// Watch `human` and `other` from step 0 to `step`, in a pane spanning `x_range`.
    pub fn up_to(human: &Trajectory, other: &Trajectory, step: usize, x_range: (f64, f64)) -> Self {
        let last = step.min(human.states.len() - 1);
        let (hm, om) = (
            motion(&human.states[..=last]),
            motion(&other.states[..=last]),
        );
        let contact = hm
            .iter()
            .zip(&om)
            .position(|(h, o)| footprints_overlap(h, o))
            .map(|i| Contact {
                at: (0.5 * (hm[i][0] + om[i][0]), 0.5 * (hm[i][1] + om[i][1])),
                step: i as f64 / SUBSTEPS as f64,
            });
        Happenings {
            contact,
            human: CarHappenings::of(human, last, x_range),
            other: CarHappenings::of(other, last, x_range),
        }
    }

    /// A few words for the pane's note line: contact first, then leaving the pane, reversing,
    /// standing still (`dt`: seconds per step). Empty when none of these happens.
    pub fn note(&self, dt: f64) -> String {
        let mut words = Vec::new();
        if let Some(c) = self.contact {
            words.push(format!("X touch {:.1}s", c.step * dt));
        }
        if self.human.leaves_pane {
            words.push("<> off pane".to_string());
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
    use std::f64::consts::FRAC_PI_2;

    /// A car driving straight up the road from (x, y0), `per_step` road units per step (its
    /// speed state consistent with dt = 0.2).
    pub(crate) fn straight(x: f64, y0: f64, per_step: f64) -> Trajectory {
        Trajectory {
            states: std::array::from_fn(|k| {
                [x, y0 + per_step * k as f64, FRAC_PI_2, per_step / 0.2]
            }),
        }
    }

    #[test]
    fn contact_reversing_and_leaving_are_seen_when_they_happen() {
        let x_range = (-0.3, 0.3);
        // Same lane, the human car 0.3 behind and 0.11 per step faster: bumpers meet after 1.36
        // steps, first seen at the next of 8 samples per step, 1.375.
        let (h, o) = (straight(0.0, 0.0, 0.16), straight(0.0, 0.3, 0.05));
        assert_eq!(Happenings::up_to(&h, &o, 1, x_range).contact, None);
        let c = Happenings::up_to(&h, &o, 5, x_range)
            .contact
            .expect("they touch");
        assert!((c.step - 1.375).abs() < 1e-9, "{c:?}");
        assert!((c.at.1 - (0.22 + 0.36875) / 2.0).abs() < 1e-9, "{c:?}");
        // Backwards along the heading: reversing; not moving: still; beside: no contact.
        let back = straight(0.13, 0.5, -0.05);
        let still = straight(-0.13, 0.5, 0.0);
        let seen = Happenings::up_to(&back, &still, 5, x_range);
        assert_eq!(seen.contact, None);
        assert!(seen.human.reverses() && !seen.human.stands_still());
        assert!(seen.other.stands_still() && !seen.other.reverses());
        assert_eq!(seen.note(0.2), "~ reverses");
        let off = straight(0.35, 0.0, 0.1);
        let seen = Happenings::up_to(&off, &o, 5, x_range);
        assert!(seen.human.leaves_pane && !seen.other.leaves_pane);
        assert!(
            Happenings::up_to(&h, &o, 5, x_range)
                .note(0.2)
                .starts_with("X touch 0.")
        );
    }
}
