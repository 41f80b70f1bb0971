//! The footprint gap of `geometry`, differentiable: what the planner's clear margin bounds
//! (`crate::plan::plan_drive`, `world.clear_margin`).
//!
//! [`geometry::footprint_gap`] is a plain `f64` measure for judging and drawing; this is the same
//! number over the same sampled motion ([`geometry::motion`]: [`geometry::SUBSTEPS`] straight-line
//! samples a step), generic over dual numbers so that L-BFGS gets its exact gradient. The gap is
//! the shortest corner-to-edge distance between the two rectangles, 0 where they overlap (there
//! it is flat: the planner pushes out of contact by the collision feature's q first).

use super::geometry::{COAST_STEP, HALF_DIAGONAL, SUBSTEPS, footprints_overlap};
use super::road_features::{CAR_LENGTH, CAR_WIDTH};
use super::{HORIZON, Road, Scalar, State, lift, value};

/// The four corners of a footprint (as [`super::geometry::corners`]).
fn corners<T: Scalar>(s: &State<T>) -> [(T, T); 4] {
    let (sin, cos) = s[2].sin_cos();
    let (hl, hw) = (CAR_LENGTH / 2.0, CAR_WIDTH / 2.0);
    [(hl, hw), (hl, -hw), (-hl, -hw), (-hl, hw)]
        .map(|(l, w)| (s[0] + cos * l - sin * w, s[1] + sin * l + cos * w))
}

fn point_segment_distance<T: Scalar>(p: (T, T), a: (T, T), b: (T, T)) -> T {
    let (dx, dy) = (b.0 - a.0, b.1 - a.1);
    let len2 = dx * dx + dy * dy;
    let s = if value(len2) < 1e-18 {
        lift::<T>(0.0)
    } else {
        let s = ((p.0 - a.0) * dx + (p.1 - a.1) * dy) / len2;
        if value(s) < 0.0 {
            lift::<T>(0.0)
        } else if value(s) > 1.0 {
            lift::<T>(1.0)
        } else {
            s
        }
    };
    let (ex, ey) = (p.0 - a.0 - dx * s, p.1 - a.1 - dy * s);
    // The distance is never 0 here: the footprints are apart.
    (ex * ex + ey * ey).sqrt()
}

/// The distance between two footprints (0 when they touch or overlap). The closest corner and
/// edge are found in `f64`; only their distance is taken in `T` (the same value and derivative).
pub fn footprint_gap<T: Scalar>(a: &State<T>, b: &State<T>) -> T {
    let (av, bv) = (a.map(value), b.map(value));
    if footprints_overlap(&av, &bv) {
        return lift::<T>(0.0);
    }
    let (ca, cb) = (corners(&av), corners(&bv));
    let mut best = (f64::INFINITY, false, 0, 0);
    for (swap, (from, to)) in [(false, (&ca, &cb)), (true, (&cb, &ca))] {
        for (p, &corner) in from.iter().enumerate() {
            for i in 0..4 {
                let d = point_segment_distance(corner, to[i], to[(i + 1) % 4]);
                if d < best.0 {
                    best = (d, swap, p, i);
                }
            }
        }
    }
    let (_, swap, p, i) = best;
    let (from, to) = if swap { (b, a) } else { (a, b) };
    let (cf, ct) = (corners(from), corners(to));
    point_segment_distance(cf[p], ct[i], ct[(i + 1) % 4])
}

fn interpolate<T: Scalar>(a: &State<T>, b: &State<T>, s: f64) -> State<T> {
    std::array::from_fn(|i| a[i] + (b[i] - a[i]) * s)
}

/// One sample of a motion through x₀ … x_T: a fraction of step t, or seconds past the end going on
/// as it ends.
#[derive(Clone, Copy, Debug)]
enum Sample {
    Step(usize, f64),
    After(f64),
}

impl Sample {
    fn of<T: Scalar>(self, x: &[State<T>; HORIZON + 1]) -> State<T> {
        match self {
            Sample::Step(t, s) => interpolate(&x[t], &x[t + 1], s),
            Sample::After(secs) => {
                let e = &x[HORIZON];
                [
                    e[0] + e[3] * e[2].cos() * secs,
                    e[1] + e[3] * e[2].sin() * secs,
                    e[2],
                    e[3],
                ]
            }
        }
    }
}

/// The samples of a motion, as [`super::geometry::motion`] takes them (ending at x_T), then every
/// [`COAST_STEP`] up to `ahead` seconds past the end ([`super::geometry::going_on`]).
fn samples(ahead: f64) -> impl Iterator<Item = Sample> {
    let after = (ahead / COAST_STEP).round() as usize;
    (0..HORIZON)
        .flat_map(|t| (0..SUBSTEPS).map(move |k| Sample::Step(t, k as f64 / SUBSTEPS as f64)))
        .chain(std::iter::once(Sample::Step(HORIZON - 1, 1.0)))
        .chain((1..=after).map(|k| Sample::After(k as f64 * COAST_STEP)))
}

/// The sample of the two motions where `measure` (in `f64`) is least, then `measure` there in `T`:
/// the least value over the samples and its derivative.
fn least_over_motion<T: Scalar>(
    human: &[State<T>; HORIZON + 1],
    other: &[State<T>; HORIZON + 1],
    ahead: f64,
    measure: impl Fn(&State<T>, &State<T>) -> T,
    measure_f64: impl Fn(&State<f64>, &State<f64>) -> f64,
    at_least: impl Fn(&State<f64>, &State<f64>) -> f64,
) -> T {
    let (hv, ov) = (human.map(|s| s.map(value)), other.map(|s| s.map(value)));
    let samples: Vec<Sample> = samples(ahead).collect();
    let at: Vec<(State<f64>, State<f64>)> =
        samples.iter().map(|p| (p.of(&hv), p.of(&ov))).collect();
    let least = super::geometry::least_by_bound(
        at.len(),
        |i| at_least(&at[i].0, &at[i].1),
        |i| measure_f64(&at[i].0, &at[i].1),
    )
    .map_or(Sample::Step(0, 0.0), |(i, _)| samples[i]);
    measure(&least.of(human), &least.of(other))
}

/// The smallest footprint gap of the two cars over their motions, sampled as
/// [`super::geometry::min_gap`] samples them (equal to it in value), and over `ahead` seconds
/// past the end with both going on as they end.
pub fn min_gap<T: Scalar>(
    human: &[State<T>; HORIZON + 1],
    other: &[State<T>; HORIZON + 1],
    ahead: f64,
) -> T {
    least_over_motion(
        human,
        other,
        ahead,
        footprint_gap,
        super::geometry::footprint_gap,
        super::geometry::footprint_gap_at_least,
    )
}

/// How far your car reaches beyond the painted road edges over its motion (road units; < 0: that
/// far inside), sampled as [`min_gap`] samples it: its footprint's corners when `body`
/// (as [`super::geometry::beyond_painted_edge`] reads them), else its centre.
pub fn beyond_edges<T: Scalar>(road: &Road, human: &[State<T>; HORIZON + 1], body: bool) -> T {
    let [lo, hi] = road.painted_edges();
    let inside = move |s: &State<T>, _: &State<T>| -> T {
        let xs: [T; 4] = if body {
            corners(s).map(|c| c.0)
        } else {
            [s[0]; 4]
        };
        let mut most = lift::<T>(f64::NEG_INFINITY);
        for x in xs {
            for beyond in [x - lift::<T>(hi), lift::<T>(lo) - x] {
                if value(beyond) > value(most) {
                    most = beyond;
                }
            }
        }
        -most
    };
    let inside_f64 = |s: &State<f64>, _: &State<f64>| {
        let xs: [f64; 4] = if body {
            super::geometry::corners(s).map(|c| c.0)
        } else {
            [s[0]; 4]
        };
        -xs.iter()
            .map(|&x| (x - hi).max(lo - x))
            .fold(f64::NEG_INFINITY, f64::max)
    };
    // The body's corners lie within a half-diagonal of its centre.
    let reach = if body { HALF_DIAGONAL } else { 0.0 };
    let at_least = |s: &State<f64>, _: &State<f64>| (hi - s[0]).min(s[0] - lo) - reach;
    -least_over_motion(human, human, 0.0, inside, inside_f64, at_least)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::geometry;
    use num_dual::Dual64;
    use std::f64::consts::FRAC_PI_2;

    fn drive(x0: f64, dx: f64, heading: f64) -> [State<f64>; HORIZON + 1] {
        std::array::from_fn(|t| [x0 + dx * t as f64, 0.05 * t as f64, heading, 0.25])
    }

    /// The same number as `geometry::min_gap` over the same samples, turned cars included.
    #[test]
    fn equals_the_plain_measure() {
        let other = drive(0.0, 0.0, FRAC_PI_2);
        for (x0, dx, heading) in [(-0.2, 0.01, FRAC_PI_2 + 0.4), (0.15, -0.01, FRAC_PI_2)] {
            let human = drive(x0, dx, heading);
            let plain = geometry::min_gap(&human, &other);
            let here = min_gap(&human, &other, 0.0);
            assert!((plain - here).abs() < 1e-12, "{plain} {here}");
            assert!(plain > 0.0);
        }
        let overlapping = drive(0.01, 0.0, FRAC_PI_2);
        assert_eq!(min_gap(&overlapping, &other, 0.0), 0.0);
        // Going on: a car ahead in your lane, slower, is met after the end.
        let ahead: [State<f64>; HORIZON + 1] =
            std::array::from_fn(|t| [0.0, 0.4 + 0.02 * t as f64, FRAC_PI_2, 0.1]);
        let behind: [State<f64>; HORIZON + 1] =
            std::array::from_fn(|t| [0.0, 0.06 * t as f64, FRAC_PI_2, 0.3]);
        assert!(min_gap(&behind, &ahead, 0.0) > 0.0);
        assert_eq!(min_gap(&behind, &ahead, 1.0), 0.0);
    }

    /// Its derivative in your car's lateral position is the finite difference's.
    #[test]
    fn gradient_matches_finite_differences() {
        let other = drive(0.0, 0.0, FRAC_PI_2);
        let gap_at = |x: Dual64| {
            let human: [State<Dual64>; HORIZON + 1] = std::array::from_fn(|t| {
                [
                    x + 0.01 * t as f64,
                    Dual64::from(0.05 * t as f64),
                    Dual64::from(FRAC_PI_2 + 0.3),
                    Dual64::from(0.25),
                ]
            });
            min_gap(&human, &other.map(|s| s.map(Dual64::from)), 1.0)
        };
        let x = -0.17;
        let exact = gap_at(Dual64::from(x).derivative()).eps;
        let h = 1e-6;
        let fd = (gap_at(Dual64::from(x + h)).re - gap_at(Dual64::from(x - h)).re) / (2.0 * h);
        assert!(exact.abs() > 0.1, "{exact}");
        assert!((exact - fd).abs() < 1e-5, "{exact} {fd}");
    }
}
