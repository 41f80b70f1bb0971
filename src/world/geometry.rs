//! What can be seen of the cars: their footprints (L × W rectangles) over the continuous motion.
//!
//! Between two states a car moves in a straight line (the Euler step of eq. 17 moves the position
//! along the heading at t), so the motion is sampled by linear interpolation of the states. These
//! are plain `f64` measures for judging and drawing, not features: nothing here is optimised.

use super::road_features::{CAR_LENGTH, CAR_WIDTH};
use super::{Road, State};

/// Samples per step when a motion is followed between states.
pub const SUBSTEPS: usize = 8;

/// A footprint: its four corners and the unit normals of its edges (one `sin_cos`).
struct Footprint {
    corners: [(f64, f64); 4],
    normals: [(f64, f64); 2],
}

impl Footprint {
    fn at(s: &State<f64>) -> Self {
        let (sin, cos) = s[2].sin_cos();
        let (hl, hw) = (CAR_LENGTH / 2.0, CAR_WIDTH / 2.0);
        Footprint {
            corners: [(hl, hw), (hl, -hw), (-hl, -hw), (-hl, hw)]
                .map(|(l, w)| (s[0] + l * cos - w * sin, s[1] + l * sin + w * cos)),
            normals: [(cos, sin), (-sin, cos)],
        }
    }

    /// Whether two footprints overlap (separating-axis test on the four edge normals).
    fn overlaps(&self, other: &Footprint) -> bool {
        for axis in self.normals.iter().chain(&other.normals) {
            let project = |c: &[(f64, f64); 4]| {
                c.iter()
                    .map(|q| q.0 * axis.0 + q.1 * axis.1)
                    .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), p| {
                        (lo.min(p), hi.max(p))
                    })
            };
            let ((a0, a1), (b0, b1)) = (project(&self.corners), project(&other.corners));
            if a1 < b0 || b1 < a0 {
                return false;
            }
        }
        true
    }
}

/// The four corners of a car's footprint at state `s` (centre `s[0], s[1]`, heading `s[2]`).
pub fn corners(s: &State<f64>) -> [(f64, f64); 4] {
    Footprint::at(s).corners
}

/// Whether two footprints overlap (separating-axis test on the four edge normals).
pub fn footprints_overlap(a: &State<f64>, b: &State<f64>) -> bool {
    // Their circumscribed circles apart, they cannot.
    footprint_gap_at_least(a, b) <= 0.0 && Footprint::at(a).overlaps(&Footprint::at(b))
}

/// The squared distance from `p` to the segment from `a` to `b`.
fn point_segment_distance2(p: (f64, f64), a: (f64, f64), b: (f64, f64)) -> f64 {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    let s = if len2 < 1e-18 {
        0.0
    } else {
        (((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2).clamp(0.0, 1.0)
    };
    (p.0 - a.0 - s * dx).powi(2) + (p.1 - a.1 - s * dy).powi(2)
}

/// The distance between two footprints: 0 when they touch or overlap, else the shortest distance
/// between the rectangles (for convex shapes apart, a corner of one to an edge of the other).
pub fn footprint_gap(a: &State<f64>, b: &State<f64>) -> f64 {
    let (fa, fb) = (Footprint::at(a), Footprint::at(b));
    if footprint_gap_at_least(a, b) <= 0.0 && fa.overlaps(&fb) {
        return 0.0;
    }
    let (ca, cb) = (&fa.corners, &fb.corners);
    let mut best = f64::INFINITY;
    for (from, to) in [(ca, cb), (cb, ca)] {
        for &p in from {
            for i in 0..4 {
                best = best.min(point_segment_distance2(p, to[i], to[(i + 1) % 4]));
            }
        }
    }
    // The square root of the least square is the least distance (the root is monotone).
    best.sqrt()
}

/// Half the diagonal of a footprint: every point of a car's footprint lies within this of its
/// centre (rounded up: √(0.15² + 0.075²) / 2 = 0.0838525…).
pub const HALF_DIAGONAL: f64 = 0.083853;
const _: () =
    assert!(4.0 * HALF_DIAGONAL * HALF_DIAGONAL >= CAR_LENGTH * CAR_LENGTH + CAR_WIDTH * CAR_WIDTH);

/// A lower bound on [`footprint_gap`], cheap: the centres' distance less two half-diagonals (each
/// footprint lies within that circle around its centre). A minimum over samples skips a sample
/// whose bound is no less than the least gap so far: the same minimum, at the same sample.
pub fn footprint_gap_at_least(a: &State<f64>, b: &State<f64>) -> f64 {
    (a[0] - b[0]).hypot(a[1] - b[1]) - 2.0 * HALF_DIAGONAL
}

/// The least of `measure(i)` over the samples `0..n` and the first sample where it is least, as a
/// plain scan finds them (None if no sample is less than ∞; NaN is never least), visiting the
/// samples in the order of `bound(i)`, a lower bound on `measure(i)`, and stopping where the bound
/// passes the least found: a few exact measures where most samples are far apart.
pub fn least_by_bound(
    n: usize,
    bound: impl Fn(usize) -> f64,
    measure: impl Fn(usize) -> f64,
) -> Option<(usize, f64)> {
    // A NaN bound says nothing: visited first.
    let mut order: Vec<(f64, usize)> = (0..n)
        .map(|i| (bound(i), i))
        .map(|(b, i)| (if b.is_nan() { f64::NEG_INFINITY } else { b }, i))
        .collect();
    order.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.cmp(&b.1)));
    let mut least: Option<(usize, f64)> = None;
    for (b, i) in order {
        let so_far = least.map_or(f64::INFINITY, |l| l.1);
        if b > so_far {
            break;
        }
        let m = measure(i);
        let better = match least {
            None => m < f64::INFINITY,
            Some((j, l)) => m < l || (m == l && i < j),
        };
        if better {
            least = Some((i, m));
        }
    }
    least
}

/// Going on past a drive's end is followed every this many seconds (a car at top speed moves a
/// sixth of its length): the picture's `! touch +…s` and the planner's `world.clear_ahead`.
pub const COAST_STEP: f64 = 0.025;

/// Where a car at `s` is `t` seconds later going on as it is, heading and speed held.
pub fn going_on(s: &State<f64>, t: f64) -> State<f64> {
    super::road_features::going_on(s, t)
}

/// The smallest footprint gap of two cars going on from `human` and `other` as they are (heading
/// and speed held) over the next `ahead` seconds, followed every [`COAST_STEP`] (∞ for 0 s).
pub fn min_gap_going_on(human: &State<f64>, other: &State<f64>, ahead: f64) -> f64 {
    let n = (ahead / COAST_STEP).round() as usize;
    let at = |k: usize| {
        let t = (k + 1) as f64 * COAST_STEP;
        (going_on(human, t), going_on(other, t))
    };
    least_by_bound(
        n,
        |k| {
            let (h, o) = at(k);
            footprint_gap_at_least(&h, &o)
        },
        |k| {
            let (h, o) = at(k);
            footprint_gap(&h, &o)
        },
    )
    .map_or(f64::INFINITY, |(_, g)| g)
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
    let n = human.len().min(other.len());
    least_by_bound(
        n,
        |i| footprint_gap_at_least(&human[i], &other[i]),
        |i| footprint_gap(&human[i], &other[i]),
    )
    .map_or(f64::INFINITY, |(_, least)| least)
}

/// Whether a drive is bad whatever the taste, as the personas see it: over the continuous
/// motion, the footprints touch, or your car's centre crosses a painted road edge.
pub fn touches_or_leaves(road: &Road, human: &[State<f64>], other: &[State<f64>]) -> bool {
    bad_drive(road, human, other, false)
}

/// [`touches_or_leaves`], or (with `warnings`) [`warned`]: a drive bad as a person sees it, the
/// motions sampled once.
pub fn bad_drive(road: &Road, human: &[State<f64>], other: &[State<f64>], warnings: bool) -> bool {
    let hm = motion(human);
    touches_or_leaves_along(road, &hm, &motion(other))
        || (warnings && warned_along(road, &hm, human, other))
}

/// A drive's badness both ways, the motions sampled once.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Badness {
    /// [`touches_or_leaves`]: bad as the personas see it.
    pub bad: bool,
    /// Bad, or [`warned`]: bad as a person sees it.
    pub bad_or_warned: bool,
}

/// [`Badness`] of a drive: what [`touches_or_leaves`] and [`bad_drive`] with warnings say.
pub fn badness(road: &Road, human: &[State<f64>], other: &[State<f64>]) -> Badness {
    let hm = motion(human);
    let bad = touches_or_leaves_along(road, &hm, &motion(other));
    Badness {
        bad,
        bad_or_warned: bad || warned_along(road, &hm, human, other),
    }
}

/// [`touches_or_leaves`] over the motions `hm` and `om` (of [`motion`]).
fn touches_or_leaves_along(road: &Road, hm: &[State<f64>], om: &[State<f64>]) -> bool {
    let [lo, hi] = road.painted_edges();
    hm.iter().any(|s| s[0] < lo || s[0] > hi) || min_gap_along(hm, om) <= 0.0
}

/// How far past a drive's end a person looks (seconds): the picture's `! touch +…s`, the
/// personas' `teacher::Seen::gap_ahead` and [`warned`] look as far. Three people at the terminal
/// rated a drive clear for its second but on course to touch the oncoming car 1–2 of 7
/// (docs/results.md, "Three people at the terminal").
pub const LOOK_AHEAD: f64 = 1.0;

/// Whether the picture warns about a drive (meant for one that [`touches_or_leaves`] passes; on a
/// touching drive the picture shows the touch instead): over the continuous motion your car's
/// body reaches beyond a painted edge (`() over edge`), or the drive ends on course to touch the
/// other car within [`LOOK_AHEAD`], both going on as they end (`! touch +…s`). A person sees such
/// a drive as bad too.
pub fn warned(road: &Road, human: &[State<f64>], other: &[State<f64>]) -> bool {
    warned_along(road, &motion(human), human, other)
}

/// [`warned`], with `hm` the motion of `human` (of [`motion`]): some sample of it has the body
/// beyond a painted edge, or the drives end on course to touch.
fn warned_along(
    road: &Road,
    hm: &[State<f64>],
    human: &[State<f64>],
    other: &[State<f64>],
) -> bool {
    hm.iter().any(|s| beyond_painted_edge(road, s) > 0.0) || ends_on_course_to_touch(human, other)
}

/// The two drives end on course to touch within [`LOOK_AHEAD`], both going on as they end.
fn ends_on_course_to_touch(human: &[State<f64>], other: &[State<f64>]) -> bool {
    match (human.last(), other.last()) {
        (Some(h), Some(o)) => min_gap_going_on(h, o, LOOK_AHEAD) <= 0.0,
        _ => false,
    }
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

    /// The bound never exceeds the gap, so the skipping minimum is the plain one, at random poses
    /// from touching to far apart.
    #[test]
    fn the_cheap_bound_is_a_lower_bound_and_skipping_keeps_the_minimum() {
        let mut rng = crate::rng::Stream::new(7, crate::rng::Purpose::Planner, 0);
        let mut pose = |spread: f64| -> State<f64> {
            [
                rng.uniform_in(-spread, spread),
                rng.uniform_in(-spread, spread),
                rng.uniform_in(-3.2, 3.2),
                0.5,
            ]
        };
        for spread in [0.1, 0.3, 1.0] {
            let (a, b): (Vec<_>, Vec<_>) = (0..200).map(|_| (pose(spread), pose(spread))).unzip();
            for (x, y) in a.iter().zip(&b) {
                assert!(footprint_gap_at_least(x, y) <= footprint_gap(x, y) + 1e-12);
            }
            let plain = a
                .iter()
                .zip(&b)
                .map(|(x, y)| footprint_gap(x, y))
                .fold(f64::INFINITY, f64::min);
            assert_eq!(min_gap_along(&a, &b), plain);
            // The first sample where it is least, as the plain scan finds it, ties included.
            let gaps: Vec<f64> = a.iter().zip(&b).map(|(x, y)| footprint_gap(x, y)).collect();
            let first = gaps.iter().position(|&g| g == plain);
            let found = least_by_bound(
                gaps.len(),
                |i| footprint_gap_at_least(&a[i], &b[i]),
                |i| gaps[i],
            );
            assert_eq!(found.map(|f| f.0), first);
            let ties = [3.0, 1.0, 2.0, 1.0, f64::NAN];
            assert_eq!(
                least_by_bound(5, |i| ties[i] - 1.0, |i| ties[i]),
                Some((1, 1.0))
            );
            assert_eq!(least_by_bound(2, |_| f64::NAN, |_| f64::INFINITY), None);
            // A NaN bound is no bound: its sample is still measured.
            let bounds = [0.0, f64::NAN];
            assert_eq!(
                least_by_bound(2, |i| bounds[i], |i| [5.0, 1.0][i]),
                Some((1, 1.0))
            );
        }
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

    /// The picture's two warnings by hand, on drives `touches_or_leaves` passes: a body over the
    /// edge with the centre on the road, and an end on course to touch a stopped car ahead.
    #[test]
    fn warned_by_hand() {
        let road = Road::default();
        let far = [[0.0, 2.0, UP, 0.0], [0.0, 2.0, UP, 0.0]];
        let middle = [[0.0, 0.0, UP, 0.5], [0.0, 0.05, UP, 0.5]];
        assert!(!touches_or_leaves(&road, &middle, &far) && !warned(&road, &middle, &far));
        // The centre stays within 0.195, the side (half a width, 0.0375, out) crosses it.
        let over = [[0.15, 0.0, UP, 0.5], [0.17, 0.05, UP, 0.5]];
        assert!(!touches_or_leaves(&road, &over, &far) && warned(&road, &over, &far));
        let inside = [[0.14, 0.0, UP, 0.5], [0.15, 0.05, UP, 0.5]];
        assert!(!warned(&road, &inside, &far));
        // A car stopped 0.30 ahead at the end (a gap of 0.15): at 0.5 it closes that in 0.3 s.
        let stopped = [[0.0, 0.35, UP, 0.0], [0.0, 0.35, UP, 0.0]];
        assert!(!touches_or_leaves(&road, &middle, &stopped) && warned(&road, &middle, &stopped));
        // 0.80 ahead at the end (a gap of 0.65) is beyond the 0.5 it travels in the second.
        let distant = [[0.0, 0.85, UP, 0.0], [0.0, 0.85, UP, 0.0]];
        assert!(!warned(&road, &middle, &distant));
    }
}
