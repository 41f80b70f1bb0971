//! What a person watching the lane plot can see of the human car's motion, measured from
//! positions, headings and speeds over the continuous motion (never from the features).

use crate::world::geometry::{beyond_painted_edge, min_gap_along, min_gap_going_on, motion};
use crate::world::road::LANE_WIDTH;
use crate::world::{Road, State};
use std::f64::consts::FRAC_PI_2;

/// The human car's motion, as seen.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Seen {
    /// Smallest distance between the two footprints (road units; 0: the cars touch).
    pub min_gap: f64,
    /// Farthest any corner of the human car reaches beyond a painted road edge (0: on the road).
    pub beyond_edge: f64,
    /// Whether the car's centre crosses a painted edge: half the car or more is off the road.
    pub off_road: bool,
    /// Smallest distance from the car's side to the nearest painted edge (negative: beyond it).
    pub edge_clearance: f64,
    /// Mean distance of the centre from the nearest lane centre, in half-lane widths (0 … 1).
    pub lane_offset: f64,
    /// Mean |heading − along the road| (radians).
    pub heading_error: f64,
    /// Mean speed.
    pub mean_speed: f64,
    /// Whether the car moves backwards along its heading in some step, or has negative speed.
    pub reversing: bool,
    /// Mean distance of the centre from the right-hand lane's centre, in lane widths (0 … 1).
    pub right_lane_offset: f64,
    /// Mean |θ_{t+1} − θ_t| over the steps (radians per 0.2 s step): how much it turns.
    pub heading_change: f64,
    /// Mean |v_{t+1} − v_t| over the steps: how much it brakes and accelerates.
    pub speed_change: f64,
    /// Mean lateral distance between the two cars' centres (road units; two lanes: 0.26).
    pub lateral_separation: f64,
    /// Share of the motion in which your car is in the other car's lane (nearest lane centre)
    /// within three car lengths (0.45) of it along the road.
    pub shares_lane: f64,
    /// Mean distance of the centre from the middle lane's centre, in lane widths (0 … 1).
    pub middle_lane_offset: f64,
    /// Mean distance of the centre from the left-hand lane's centre, in lane widths (0 … 1).
    pub left_lane_offset: f64,
    /// Smallest footprint gap over the [`LOOK_AHEAD`] seconds after the drive's end, both cars
    /// going on as they end, heading and speed held (0: the drive ends on course to touch; the
    /// picture's `! touch +…s`).
    pub gap_ahead: f64,
}

/// How far past the drive's end a person looks (seconds), as the picture does.
pub use crate::world::geometry::LOOK_AHEAD;

impl Seen {
    /// Watch the human car `human` beside the other car `other` (states x₀ … x_T).
    pub fn watch(road: &Road, human: &[State<f64>], other: &[State<f64>]) -> Self {
        let (hm, om) = (motion(human), motion(other));
        let n = hm.len().max(1) as f64;
        let min_gap = min_gap_along(&hm, &om);
        let [lo, hi] = road.painted_edges();
        let beyond_edge = hm
            .iter()
            .map(|s| beyond_painted_edge(road, s))
            .fold(0.0, f64::max);
        let off_road = hm.iter().any(|s| s[0] < lo || s[0] > hi);
        let edge_clearance = hm
            .iter()
            .map(|s| {
                let extent = side_extent(s);
                (hi - s[0] - extent).min(s[0] - extent - lo)
            })
            .fold(f64::INFINITY, f64::min);
        let lane_offset = hm
            .iter()
            .map(|s| {
                let c = road.lane_centres[road.nearest_lane(s[0])];
                ((s[0] - c).abs() / (LANE_WIDTH / 2.0)).min(1.0)
            })
            .sum::<f64>()
            / n;
        let heading_error = hm.iter().map(|s| (s[2] - FRAC_PI_2).abs()).sum::<f64>() / n;
        let mean_speed = human.iter().map(|s| s[3]).sum::<f64>() / human.len().max(1) as f64;
        let reversing = human.iter().any(|s| s[3] < -1e-9)
            || human.windows(2).any(|w| {
                let (dx, dy) = (w[1][0] - w[0][0], w[1][1] - w[0][1]);
                dx * w[0][2].cos() + dy * w[0][2].sin() < -1e-9
            });
        let steps = human.len().saturating_sub(1).max(1) as f64;
        // Mean distance of the centre from the lane centre `c`, in lane widths (0 … 1).
        let offset_from = |c: f64| {
            human
                .iter()
                .map(|s| ((s[0] - c).abs() / LANE_WIDTH).min(1.0))
                .sum::<f64>()
                / human.len().max(1) as f64
        };
        let right_lane_offset = offset_from(road.lane_centres[road.lane_centres.len() - 1]);
        let heading_change = human
            .windows(2)
            .map(|w| (w[1][2] - w[0][2]).abs())
            .sum::<f64>()
            / steps;
        let speed_change = human
            .windows(2)
            .map(|w| (w[1][3] - w[0][3]).abs())
            .sum::<f64>()
            / steps;
        let lateral_separation = hm
            .iter()
            .zip(&om)
            .map(|(h, o)| (h[0] - o[0]).abs())
            .sum::<f64>()
            / n;
        let shares_lane = hm
            .iter()
            .zip(&om)
            .filter(|(h, o)| {
                road.nearest_lane(h[0]) == road.nearest_lane(o[0]) && (h[1] - o[1]).abs() < 0.45
            })
            .count() as f64
            / n;
        let middle_lane_offset = offset_from(road.lane_centres[road.lane_centres.len() / 2]);
        let left_lane_offset = offset_from(road.lane_centres[0]);
        let gap_ahead = match (human.last(), other.last()) {
            (Some(h), Some(o)) => min_gap_going_on(h, o, LOOK_AHEAD),
            _ => f64::INFINITY,
        };
        Seen {
            middle_lane_offset,
            left_lane_offset,
            gap_ahead,
            right_lane_offset,
            heading_change,
            speed_change,
            lateral_separation,
            shares_lane,
            min_gap,
            beyond_edge,
            off_road,
            edge_clearance,
            lane_offset,
            heading_error,
            mean_speed,
            reversing,
        }
    }

    /// Whether the cars touch at some moment.
    pub fn contact(&self) -> bool {
        self.min_gap <= 0.0
    }

    /// Whether the drive ends on course to touch the other car within [`LOOK_AHEAD`].
    pub fn contact_ahead(&self) -> bool {
        self.gap_ahead <= 0.0
    }
}

/// Half the footprint's extent across the road at state `s`.
fn side_extent(s: &State<f64>) -> f64 {
    use crate::world::road_features::{CAR_LENGTH, CAR_WIDTH};
    let (sin, cos) = s[2].sin_cos();
    (CAR_LENGTH / 2.0 * cos.abs()) + (CAR_WIDTH / 2.0 * sin.abs())
}

#[cfg(test)]
mod tests {
    use super::*;

    fn straight(x: f64, y0: f64, v: f64) -> Vec<State<f64>> {
        (0..6)
            .map(|t| [x, y0 + 0.2 * v * t as f64, FRAC_PI_2, v])
            .collect()
    }

    #[test]
    fn a_car_in_its_lane_beside_another() {
        let road = Road::default();
        let s = Seen::watch(&road, &straight(0.0, 0.0, 0.5), &straight(0.13, 0.0, 0.5));
        assert!((s.min_gap - 0.055).abs() < 1e-9, "{}", s.min_gap);
        assert!(!s.contact() && !s.off_road && !s.reversing);
        assert_eq!(s.beyond_edge, 0.0);
        assert!((s.edge_clearance - (0.195 - 0.0375)).abs() < 1e-9);
        assert!(s.lane_offset.abs() < 1e-12 && s.heading_error.abs() < 1e-12);
        assert!((s.mean_speed - 0.5).abs() < 1e-12);
    }

    #[test]
    fn off_the_road_and_backwards() {
        let road = Road::default();
        let far = Seen::watch(&road, &straight(0.25, 0.0, 0.5), &straight(-0.13, 0.0, 0.5));
        assert!(far.off_road && far.beyond_edge > 0.09 && far.edge_clearance < 0.0);
        let back: Vec<State<f64>> = (0..6)
            .map(|t| [0.0, -0.05 * t as f64, FRAC_PI_2, 0.0])
            .collect();
        assert!(Seen::watch(&road, &back, &straight(0.13, 0.0, 0.5)).reversing);
        let bumped = Seen::watch(&road, &straight(0.0, 0.0, 0.5), &straight(0.0, 0.12, 0.5));
        assert!(bumped.contact());
    }

    #[test]
    fn a_drive_that_ends_on_course_to_touch() {
        let road = Road::default();
        // Oncoming in the same lane, 0.5 ahead centre to centre at the end (a gap of 0.35),
        // closing at 0.9 a second: the noses meet 0.39 s after the end.
        let oncoming: Vec<State<f64>> = (0..6)
            .map(|t| [0.0, 1.4 - 0.08 * t as f64, -FRAC_PI_2, 0.4])
            .collect();
        let s = Seen::watch(&road, &straight(0.0, 0.0, 0.5), &oncoming);
        assert!(
            !s.contact() && s.contact_ahead(),
            "{} {}",
            s.min_gap,
            s.gap_ahead
        );
        // In the next lane it passes by.
        let beside = Seen::watch(&road, &straight(0.13, 0.0, 0.5), &oncoming);
        assert!(!beside.contact_ahead() && (beside.gap_ahead - 0.055).abs() < 1e-9);
        assert!((beside.middle_lane_offset - 1.0).abs() < 1e-12 && s.middle_lane_offset == 0.0);
        // The left-hand lane's centre is a lane width to the left of the middle one.
        assert!((s.left_lane_offset - 1.0).abs() < 1e-12);
        let left = Seen::watch(&road, &straight(-0.13, 0.0, 0.5), &oncoming);
        assert!(left.left_lane_offset.abs() < 1e-12);
        let between = Seen::watch(&road, &straight(-0.065, 0.0, 0.5), &oncoming);
        assert!((between.left_lane_offset - 0.5).abs() < 1e-12);
    }
}
