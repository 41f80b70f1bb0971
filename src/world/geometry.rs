//! What can be seen of the cars: their footprints (L × W rectangles) over the continuous motion.
//!
//! Between two states a car moves in a straight line (the Euler step of eq. 17 moves the position
//! along the heading at t), so the motion is sampled by linear interpolation of the states. These
//! are plain `f64` measures for judging and drawing, not features: nothing here is optimised.

use super::road_features::{CAR_LENGTH, CAR_WIDTH};
use super::{Road, State};

/// Samples per step when a motion is followed between states.
pub const SUBSTEPS: usize = 8;

/// The four corners of a car's footprint at state `s` (centre `s[0], s[1]`, heading `s[2]`).
pub fn corners(s: &State<f64>) -> [(f64, f64); 4] {
    let (sin, cos) = s[2].sin_cos();
    let (hl, hw) = (CAR_LENGTH / 2.0, CAR_WIDTH / 2.0);
    [(hl, hw), (hl, -hw), (-hl, -hw), (-hl, hw)]
        .map(|(l, w)| (s[0] + l * cos - w * sin, s[1] + l * sin + w * cos))
}

/// Whether two footprints overlap (separating-axis test on the four edge normals).
pub fn footprints_overlap(a: &State<f64>, b: &State<f64>) -> bool {
    let (ca, cb) = (corners(a), corners(b));
    for s in [a, b] {
        let (sin, cos) = s[2].sin_cos();
        for axis in [(cos, sin), (-sin, cos)] {
            let project = |c: &[(f64, f64); 4]| {
                c.iter()
                    .map(|q| q.0 * axis.0 + q.1 * axis.1)
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                        (lo.min(p), hi.max(p))
                    })
            };
            let ((a0, a1), (b0, b1)) = (project(&ca), project(&cb));
            if a1 < b0 || b1 < a0 {
                return false;
            }
        }
    }
    true
}

fn point_segment_distance(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    let s = if len2 < 1e-18 {
        0.0
    } else {
        (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2).clamp(0.0, 1.0)
    };
    ((p.0 - a.0 - s * dx).powi(2) + (p.1 - a.1 - s * dy).powi(2)).sqrt()
}

/// The distance between two footprints: 0 when they touch or overlap, else the shortest distance
/// between the rectangles (for convex shapes apart, a corner of one to an edge of the other).
pub fn footprint_gap(a: &State<f64>, b: &State<f64>) -> f64 {
    if footprints_overlap(a, b) {
        return 0.0;
    }
    let (ca, cb) = (corners(a), corners(b));
    let mut best = f64::INFINITY;
    for (from, to) in [(&ca, &cb), (&cb, &ca)] {
        for &p in from {
            for i in 0..4 {
                best = best.min(point_segment_distance(p, to[i], to[(i + 1) % 4]));
            }
        }
    }
    best
}

/// Going on past a drive's end is followed every this many seconds (a car at top speed moves a
/// sixth of its length): the picture's `! touch +…s` and the planner's `world.clear_ahead`.
pub const COAST_STEP: f64 = 0.025;

/// Where a car at `s` is `t` seconds later going on as it is, heading and speed held.
pub fn going_on(s: &State<f64>, t: f64) -> State<f64> {
    [
        s[0] + s[3] * s[2].cos() * t,
        s[1] + s[3] * s[2].sin() * t,
        s[2],
        s[3],
    ]
}

/// The state a fraction `s` ∈ [0, 1] of the way from `a` to `b`.
pub fn interpolate(a: &State<f64>, b: &State<f64>, s: f64) -> State<f64> {
    std::array::from_fn(|i| a[i] + s * (b[i] - a[i]))
}

/// The motion through `states`, [`SUBSTEPS`] samples per step, ending at the last state.
pub fn motion(states: &[State<f64>]) -> Vec<State<f64>> {
    let mut out = Vec::with_capacity(states.len().saturating_sub(1) * SUBSTEPS + 1);
    for w in states.windows(2) {
        for k in 0..SUBSTEPS {
            out.push(interpolate(&w[0], &w[1], k as f64 / SUBSTEPS as f64));
        }
    }
    out.extend(states.last().copied());
    out
}

/// The smallest footprint gap of two cars over their motions (0: they touch).
pub fn min_gap(human: &[State<f64>], other: &[State<f64>]) -> f64 {
    min_gap_along(&motion(human), &motion(other))
}

/// The smallest footprint gap of two motions already sampled by [`motion`].
pub fn min_gap_along(human: &[State<f64>], other: &[State<f64>]) -> f64 {
    human
        .iter()
        .zip(other)
        .map(|(h, o)| footprint_gap(h, o))
        .fold(f64::INFINITY, f64::min)
}

/// Whether a drive is bad whatever the taste, as the personas see it: over the continuous
/// motion, the footprints touch, or your car's centre crosses a painted road edge.
pub fn touches_or_leaves(road: &Road, human: &[State<f64>], other: &[State<f64>]) -> bool {
    let [lo, hi] = road.painted_edges();
    let (hm, om) = (motion(human), motion(other));
    hm.iter().any(|s| s[0] < lo || s[0] > hi) || min_gap_along(&hm, &om) <= 0.0
}

/// How far the footprint at `s` reaches beyond the painted road edges (0 if it is on the road).
pub fn beyond_painted_edge(road: &Road, s: &State<f64>) -> f64 {
    let [lo, hi] = road.painted_edges();
    corners(s)
        .iter()
        .map(|c| (c.0 - hi).max(lo - c.0))
        .fold(0.0, f64::max)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    const UP: f64 = FRAC_PI_2;

    #[test]
    fn overlap_and_gap_by_hand() {
        // Nose to tail: a car length apart centre to centre is touching; a little more is a gap.
        let a = [0.0, 0.0, UP, 0.5];
        assert!(footprints_overlap(&a, &[0.0, 0.1, UP, 0.5]));
        assert_eq!(footprint_gap(&a, &[0.0, 0.1, UP, 0.5]), 0.0);
        assert!((footprint_gap(&a, &[0.0, 0.2, UP, 0.5]) - 0.05).abs() < 1e-12);
        // Side by side: widths 0.075, centres 0.13 apart leave 0.055.
        assert!((footprint_gap(&a, &[0.13, 0.0, UP, 0.5]) - 0.055).abs() < 1e-12);
        assert!(footprints_overlap(&a, &[0.07, 0.0, UP, 0.5]));
        assert!(!footprints_overlap(&a, &[0.08, 0.0, UP, 0.5]));
        // A crossing car (perpendicular) in front: its side at y = 0.0375 + 0.1.
        let across = [0.0, 0.075 + 0.0375 + 0.1, 0.0, 0.5];
        assert!((footprint_gap(&a, &across) - 0.1).abs() < 1e-12);
    }

    #[test]
    fn contact_between_states_is_seen() {
        // Two cars swap lanes through each other within one step: at both states they are apart,
        // half-way they overlap.
        let h = [[-0.13, 0.0, UP, 0.5], [0.13, 0.0, UP, 0.5]];
        let o = [[0.13, 0.0, UP, 0.5], [-0.13, 0.0, UP, 0.5]];
        assert!(footprint_gap(&h[0], &o[0]) > 0.1 && footprint_gap(&h[1], &o[1]) > 0.1);
        assert_eq!(min_gap(&h, &o), 0.0);
        assert_eq!(motion(&h).len(), SUBSTEPS + 1);
    }

    #[test]
    fn beyond_the_edge_by_hand() {
        let road = Road::default();
        assert_eq!(beyond_painted_edge(&road, &[0.0, 0.0, UP, 0.5]), 0.0);
        // Centre on the edge line: half the width is beyond it.
        let on_edge = beyond_painted_edge(&road, &[0.195, 0.0, UP, 0.5]);
        assert!((on_edge - 0.0375).abs() < 1e-12, "{on_edge}");
        let left = beyond_painted_edge(&road, &[-0.3, 0.0, UP, 0.5]);
        assert!((left - (0.3 + 0.0375 - 0.195)).abs() < 1e-12, "{left}");
    }
}
