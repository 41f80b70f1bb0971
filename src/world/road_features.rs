//! The `road` world's features: what a person sees, in natural units (docs/reference.md, "The `road` world").
//!
//! Ten features; the first five keep the paper's order and names, the sixth lets a reward prefer
//! a moderate speed, the seventh and eighth a lane (left, right; the middle is "lanes" without
//! them), the ninth a smooth ride and the tenth a distance kept from the other car beyond
//! contact. Journals of format ≤ 4 drove the first six only (`road-6`, [`ROAD6_FEATURES`]),
//! computed exactly as here. Each is a mean over the trajectory (collision and gap: a soft
//! minimum), so a value reads the same whatever the horizon. Time steps t = 1..T are the states after each control; collision also looks at the
//! motion *between* states, from x₀ on.
//!
//! 1. road boundary: mean of s·softplus((|x| + W/2 − E)/s) / LANE_WIDTH over both sides, the
//!    car's outer side beyond the painted edge E = 0.195, in lane widths, smoothed over s = 0.01.
//!    It grows without bound off the road and is never less off the road than on the edge.
//! 2. lanes: mean of Σ_lanes exp(−(x − c)²/2σ²), σ = 0.0325 (the paper's lane Gaussian).
//! 3. speed: mean v (road units per second; 1 is the top speed, u₂ = 1 against friction 1).
//! 4. heading: −mean (1 − sin θ) / (1 − cos 30°): 0 along the road, −1 when 30° off on average.
//! 5. collision: exp(−q*/2), q* a soft minimum over the steps of the closest approach within each
//!    step, q = (along/A)² + (across/C)², measured in the other car's frame; q = 1 is contact of
//!    two L × W footprints (L = 0.15, W = 0.075), passing through gives q* = 0, i.e. 1. The soft minimum
//!    (`q* ≤ min q_t`) can fall below 0: the feature can exceed 1, up to 5^(1/8) ≈ 1.223 (6^(1/8) ≈ 1.251 with `world.features_ahead`). A and C
//!    are the distances at which the footprints touch: L and W when the cars are aligned, more
//!    when the human car is turned (see [`closest_approach`]). With a positive
//!    `world.features_ahead` the soft minimum also takes that many seconds after the end, both
//!    cars going on as they end (gap too; [`trajectory_features`]).
//! 6. speed deviation: mean ((v − 0.5)/0.5)²: 0 at a moderate 0.5, 1 stopped or at top speed.
//! 7. left lane: mean exp(−(x − c_left)²/2σ²), c_left = −0.13, the left-hand lane's term of
//!    "lanes": 1 driving the left lane's centre all along, 0 elsewhere.
//! 8. right lane: the same for the right-hand lane, c_right = +0.13 (the road points along +y,
//!    so +x is the right-hand side). The middle lane is lanes − left lane − right lane.
//! 9. roughness: mean over the steps t = 1..T of (Δθ_t / 0.2)² + (Δv_t / 0.2)², Δ the change from
//!    x_{t−1} to x_t: 0 straight on at a steady speed, 1 turning 0.2 rad (11.5°) or changing speed
//!    by 0.2 every 0.2 s step (half the most the controls can do at top speed).
//! 10. gap: the smallest gap between the two footprints over the motion, in units of two car
//!     lengths, saturating: tanh(g*/(2L)) (0 touching, 0.46 one car length, 0.76 two, 1 far).
//!     g* is a soft minimum (temperature 0.005 road units) over the steps of the gap g_t at each step's closest approach (the point of [`closest_approach`]):
//!     with (a, c) that point in the other car's frame scaled by (A, C), g_t = √(ĝ_a² + ĝ_c²),
//!     ĝ_a = A·r(√(a² + 10⁻⁸) − 1), ĝ_c = C·r(√(c² + 10⁻⁸) − 1), r(z) = 0.02·softplus(z/0.02): the
//!     box distance between the footprints, 0 when they touch: "keep well clear" rather than
//!     "don't touch".

use super::{HORIZON, Road, Scalar, State, lift, value};

/// Number of features of the road world.
pub const ROAD_FEATURES: usize = 10;

/// Number of features of the road world of journal formats 2–4 (`road-6`): the first six.
pub const ROAD6_FEATURES: usize = 6;

/// Feature names, in order.
pub const ROAD_FEATURE_NAMES: [&str; ROAD_FEATURES] = [
    "road boundary",
    "lanes",
    "speed",
    "heading",
    "collision",
    "speed deviation",
    "left lane",
    "right lane",
    "roughness",
    "gap",
];

/// Short names (file keys).
pub const ROAD_FEATURE_KEYS: [&str; ROAD_FEATURES] = [
    "road_boundary",
    "lanes",
    "speed",
    "heading",
    "collision",
    "speed_deviation",
    "left_lane",
    "right_lane",
    "roughness",
    "gap",
];

/// The sign of each weight that no driver disputes, the road world's prior
/// ([`crate::reward::Posterior::with_signs`]): nobody wants to be beyond the road edge (≤ 0),
/// to drive across the road rather than along it (heading ≥ 0), contact (≤ 0), a rough ride
/// (≤ 0) or a smaller gap to the other car (≥ 0). 0: either sign (lanes, speeds, lane choice).
pub const WEIGHT_SIGNS: [i8; ROAD_FEATURES] = [-1, 0, 0, 1, -1, 0, 0, 0, -1, 1];

/// Two more signs the road world's prior knows from journal format 7 (`world.shape_signs`), of
/// a taste's shape rather than its content: lanes ≥ 0 (nobody prefers straddling a lane line to
/// a lane's centre; *which* lane stays free: left and right lane) and speed deviation ≤ 0 (a
/// liking of speed has one peak: with the speed weight it lies at 0.5 + w_speed / (8·|w_dev|),
/// so slow, moderate and fast tastes are all allowed, but not one that likes stopping and top
/// speed both more than the middle). Measured on the personas, seeds 1–20: mean regret
/// 0.38 → 0.31 (docs/results.md).
pub const SHAPE_SIGNS: [i8; ROAD_FEATURES] = [0, 1, 0, 0, 0, -1, 0, 0, 0, 0];

/// Car length (road units): the original's sprite length (visual.py `CAR_SCALE`).
pub const CAR_LENGTH: f64 = 0.15;
/// Car width: not defined by the paper; half the length (drivepref's choice, drawn the same).
pub const CAR_WIDTH: f64 = 0.075;
/// Smoothing scale of the road-edge softplus.
pub const EDGE_SMOOTHING: f64 = 0.01;
/// The moderate speed of the speed-deviation feature (half the top speed).
pub const MODERATE_SPEED: f64 = 0.5;
/// Heading angle that costs 1 on average (30°).
pub const HEADING_UNIT_RAD: f64 = std::f64::consts::PI / 6.0;
/// Temperature of the soft minimum over the steps' closest approaches (in q units).
pub const COLLISION_SOFTMIN: f64 = 0.25;
/// The heading change (radians per step) and the speed change (per step) that cost 1 in
/// roughness.
pub const ROUGH_HEADING: f64 = 0.2;
pub const ROUGH_SPEED: f64 = 0.2;
/// The ε of roughness's smoothed absolute change ρ(z) = √(z² + ε²) − ε, in the units of z
/// (z = Δθ/0.2 or Δv/0.2: ε is 0.01 rad, or 0.01 of speed, per step).
pub const ROUGH_SMOOTHING: f64 = 0.05;

/// How roughness (feature 9) counts a change between steps: `world.roughness` in config.toml.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Roughness {
    /// Journal format 6 on: the smoothed absolute change ρ(z) = √(z² + ε²) − ε, ε =
    /// [`ROUGH_SMOOTHING`]. Two turns of 0.1 rad cost what one of 0.2 rad does: the ride is as
    /// rough as the turning and braking it adds up to, however it is spread over the steps, and
    /// small corrections count. Measured (docs/results.md, "Roughness as the turning added up"):
    /// with the squared change, a simulated rider who counts turns and speed changes was rated
    /// 0.70 below its best possible; with this, 0.19 (seeds 1–10, 20 answers).
    #[default]
    Absolute,
    /// Journal formats 5 and earlier: the squared change z², which barely sees small
    /// corrections (a tenth of the unit costs a hundredth) and weighs one sharp turn far above
    /// the same turning spread out.
    Squared,
}

impl Roughness {
    pub const ALL: [Roughness; 2] = [Roughness::Absolute, Roughness::Squared];

    pub fn name(self) -> &'static str {
        match self {
            Roughness::Absolute => "absolute",
            Roughness::Squared => "squared",
        }
    }

    pub fn parse(s: &str) -> Option<Self> {
        Self::ALL.into_iter().find(|r| r.name() == s)
    }

    /// The cost of one step's change z (in the feature's units).
    #[inline]
    fn cost<T: Scalar>(self, z: T) -> T {
        match self {
            Roughness::Absolute => {
                (z * z + lift::<T>(ROUGH_SMOOTHING * ROUGH_SMOOTHING)).sqrt()
                    - lift::<T>(ROUGH_SMOOTHING)
            }
            Roughness::Squared => z * z,
        }
    }
}

/// Temperature of the soft minimum over the steps' gaps (road units).
pub const GAP_SOFTMIN: f64 = 0.005;
/// Smoothing of the gap's ramp r(z), in units of the touching distance.
pub const GAP_RAMP: f64 = 0.02;
/// The gap feature's unit, in car lengths (it saturates beyond).
pub const GAP_UNIT: f64 = 2.0;

/// log(1 + eˣ), stable for either sign.
#[inline]
pub fn softplus<T: Scalar>(x: T) -> T {
    if value(x) > 0.0 {
        x + (-x).exp().ln_1p()
    } else {
        x.exp().ln_1p()
    }
}

/// How far the car's outer side is beyond the painted edges, smoothed, in road units.
#[inline]
pub fn beyond_edge<T: Scalar>(road: &Road, x: T) -> T {
    let [lo, hi] = road.painted_edges();
    let half = lift::<T>(CAR_WIDTH / 2.0);
    let s = EDGE_SMOOTHING;
    let right = softplus((x + half - lift::<T>(hi)) * (1.0 / s)) * s;
    let left = softplus((lift::<T>(lo) - x + half) * (1.0 / s)) * s;
    right + left
}

/// q of the closest approach of the two cars during one step, both moving linearly from their
/// states at t to those at t + 1, in the other car's frame at t (semi-axes L along, W across).
pub fn closest_approach<T: Scalar>(
    h0: &State<T>,
    h1: &State<T>,
    o0: &State<T>,
    o1: &State<T>,
) -> T {
    closest_point(h0, h1, o0, o1).q()
}

/// The point of a step's closest approach in the other car's frame, scaled by the distances at
/// which the footprints touch: (a, c) = (along / A, across / C), contact at a² + c² = 1.
#[derive(Clone, Copy, Debug)]
pub struct Approach<T> {
    pub a: T,
    pub c: T,
    /// 1/A and 1/C (road units⁻¹).
    pub inv_a: T,
    pub inv_c: T,
}

impl<T: Scalar> Approach<T> {
    /// q = a² + c² (1: the footprints touch).
    pub fn q(&self) -> T {
        self.a * self.a + self.c * self.c
    }

    /// The gap g between the footprints at this point (road units; 0 when they touch): the box
    /// distance with a smooth ramp (the road world's feature 10).
    pub fn gap(&self) -> T {
        let eps = lift::<T>(1e-8);
        let ramp = |z: T| softplus(z * (1.0 / GAP_RAMP)) * GAP_RAMP;
        let ga = ramp((self.a * self.a + eps).sqrt() - lift::<T>(1.0)) / self.inv_a;
        let gc = ramp((self.c * self.c + eps).sqrt() - lift::<T>(1.0)) / self.inv_c;
        (ga * ga + gc * gc).sqrt()
    }
}

/// The closest approach of one step (see [`closest_approach`]).
pub fn closest_point<T: Scalar>(
    h0: &State<T>,
    h1: &State<T>,
    o0: &State<T>,
    o1: &State<T>,
) -> Approach<T> {
    let (sin, cos) = o0[2].sin_cos();
    // The footprints touch when the centres are (along, across) = (A, C) apart: the other car's
    // half-length (half-width) plus the human car's half-extent along (across) the other car,
    // which grows as the human car turns by Δ (mean over the step). A = L and C = W when aligned.
    let (hl, hw) = (CAR_LENGTH / 2.0, CAR_WIDTH / 2.0);
    let smooth_abs = |x: T| (x * x + lift::<T>(1e-8)).sqrt();
    let delta = (h0[2] + h1[2] - o0[2] - o1[2]) * 0.5;
    let (sd, cd) = delta.sin_cos();
    let (sd, cd) = (smooth_abs(sd), smooth_abs(cd));
    let inv_a = (cd * hl + sd * hw + hl).recip();
    let inv_c = (sd * hl + cd * hw + hw).recip();
    let frame = |h: &State<T>, o: &State<T>| {
        let (dx, dy) = (o[0] - h[0], o[1] - h[1]);
        ((dx * cos + dy * sin) * inv_a, (dy * cos - dx * sin) * inv_c)
    };
    let (a0, c0) = frame(h0, o0);
    let (a1, c1) = frame(h1, o1);
    let (da, dc) = (a1 - a0, c1 - c0);
    let len2 = da * da + dc * dc;
    let s = if value(len2) < 1e-18 {
        lift::<T>(0.0)
    } else {
        let s = -(a0 * da + c0 * dc) / len2;
        if value(s) <= 0.0 {
            lift::<T>(0.0)
        } else if value(s) >= 1.0 {
            lift::<T>(1.0)
        } else {
            s
        }
    };
    Approach {
        a: a0 + da * s,
        c: c0 + dc * s,
        inv_a,
        inv_c,
    }
}

/// Soft minimum q_k − τ·ln Σ exp(−(q_t − q_k)/τ), k the smallest (exact and smooth).
pub fn soft_min<T: Scalar>(q: &[T], tau: f64) -> T {
    let k = (0..q.len())
        .min_by(|&i, &j| value(q[i]).total_cmp(&value(q[j])))
        .unwrap_or(0);
    let mut sum = lift::<T>(0.0);
    for qt in q {
        sum += ((q[k] - *qt) * (1.0 / tau)).exp();
    }
    q[k] - sum.ln() * tau
}

/// Where a car at `s` is `t` seconds later going on as it is, heading and speed held (for dual
/// numbers too; [`super::geometry::going_on`] is this in f64).
pub fn going_on<T: Scalar>(s: &State<T>, t: f64) -> State<T> {
    let (sin, cos) = s[2].sin_cos();
    [s[0] + s[3] * cos * t, s[1] + s[3] * sin * t, s[2], s[3]]
}

/// The closest approach of each step and, with `ahead` > 0 seconds, of the stretch after the
/// end, both cars going on as they end ([`going_on`]): the first `n` entries of the array.
fn approaches<T: Scalar>(
    human: &[State<T>; HORIZON + 1],
    other: &[State<T>; HORIZON + 1],
    ahead: f64,
) -> ([Approach<T>; HORIZON + 1], usize) {
    let mut out = [closest_point(&human[0], &human[1], &other[0], &other[1]); HORIZON + 1];
    for t in 1..HORIZON {
        out[t] = closest_point(&human[t], &human[t + 1], &other[t], &other[t + 1]);
    }
    if ahead > 0.0 {
        let (h, o) = (&human[HORIZON], &other[HORIZON]);
        out[HORIZON] = closest_point(h, &going_on(h, ahead), o, &going_on(o, ahead));
        (out, HORIZON + 1)
    } else {
        (out, HORIZON)
    }
}

/// q* over the drive's steps alone (the soft minimum of the collision feature without
/// `world.features_ahead`'s stretch; 1: the footprints touch): how the planner's clearance
/// pushes a drive out of contact, where the footprint gap is flat (`crate::plan::plan_drive`;
/// the seconds after the end are `world.clear_ahead`'s, kept by the footprint gap).
pub fn drive_closest_approach<T: Scalar>(
    human: &[State<T>; HORIZON + 1],
    other: &[State<T>; HORIZON + 1],
) -> T {
    let (approach, n) = approaches(human, other, 0.0);
    let q: [T; HORIZON] = std::array::from_fn(|t| approach[t].q());
    soft_min(&q[..n], COLLISION_SOFTMIN)
}

/// Φ of the human trajectory `human` (x₀ … x_T) beside the other car's `other` (x₀ … x_T): all
/// ten features (a `road-6` world reads the first six). With `ahead` > 0 seconds
/// (`world.features_ahead`), collision and gap also look at the `ahead` seconds after the end,
/// both cars going on as they end ([`going_on`]): one more straight stretch of motion for the
/// soft minima, the motion that the picture's `! touch +…s` and `world.clear_ahead` follow.
pub fn trajectory_features<T: Scalar>(
    road: &Road,
    roughness: Roughness,
    ahead: f64,
    human: &[State<T>; HORIZON + 1],
    other: &[State<T>; HORIZON + 1],
) -> [T; ROAD_FEATURES] {
    let zero = lift::<T>(0.0);
    let (mut edge, mut lanes, mut speed, mut heading, mut deviation) =
        (zero, zero, zero, zero, zero);
    let (mut left, mut right, mut rough) = (zero, zero, zero);
    let inv_sigma2 = -0.5 / (road.sigma * road.sigma);
    let last_lane = road.lane_centres.len() - 1;
    for (t, h) in human.iter().enumerate().skip(1) {
        let x = h[0];
        edge += beyond_edge(road, x);
        for (i, c) in road.lane_centres.into_iter().enumerate() {
            let d = x - lift::<T>(c);
            let g = (d * d * inv_sigma2).exp();
            lanes += g;
            if i == 0 {
                left += g;
            } else if i == last_lane {
                right += g;
            }
        }
        speed += h[3];
        heading += lift::<T>(1.0) - h[2].sin();
        let dv = (h[3] - lift::<T>(MODERATE_SPEED)) * (1.0 / MODERATE_SPEED);
        deviation += dv * dv;
        let prev = &human[t - 1];
        let turn = (h[2] - prev[2]) * (1.0 / ROUGH_HEADING);
        let brake = (h[3] - prev[3]) * (1.0 / ROUGH_SPEED);
        rough += roughness.cost(turn) + roughness.cost(brake);
    }
    let (approach, n) = approaches(human, other, ahead);
    let approach = &approach[..n];
    let q: [T; HORIZON + 1] = std::array::from_fn(|t| approach.get(t).map_or(zero, |p| p.q()));
    let collision = (soft_min(&q[..n], COLLISION_SOFTMIN) * -0.5).exp();
    let gaps: [T; HORIZON + 1] = std::array::from_fn(|t| approach.get(t).map_or(zero, |p| p.gap()));
    let gap = (soft_min(&gaps[..n], GAP_SOFTMIN) * (1.0 / (GAP_UNIT * CAR_LENGTH))).tanh();
    let n = 1.0 / HORIZON as f64;
    [
        edge * (n / super::road::LANE_WIDTH),
        lanes * n,
        speed * n,
        heading * (-n / (1.0 - HEADING_UNIT_RAD.cos())),
        collision,
        deviation * n,
        left * n,
        right * n,
        rough * n,
        gap,
    ]
}

/// Where the collision feature stands among the road world's features (the fifth).
pub const COLLISION_FEATURE: usize = 4;

/// q*, the collision feature's soft minimum of the closest approach q (1: the footprints
/// touch), from the feature φ₅ = exp(−q*/2) itself: q* = −2 ln φ₅ (over the steps, and the
/// stretch after the end with `world.features_ahead`).
pub fn soft_closest_approach<T: Scalar>(phi: &[T; ROAD_FEATURES]) -> T {
    phi[COLLISION_FEATURE].ln() * -2.0
}

/// Smallest distance between the two cars' centres over the continuous motion (for checks and
/// teachers; straight-line motion between states).
pub fn min_centre_distance(human: &[State<f64>], other: &[State<f64>]) -> f64 {
    let mut best = f64::INFINITY;
    for t in 0..human.len().min(other.len()).saturating_sub(1) {
        let d0 = [other[t][0] - human[t][0], other[t][1] - human[t][1]];
        let d1 = [
            other[t + 1][0] - human[t + 1][0],
            other[t + 1][1] - human[t + 1][1],
        ];
        let dd = [d1[0] - d0[0], d1[1] - d0[1]];
        let len2 = dd[0] * dd[0] + dd[1] * dd[1];
        let s = if len2 < 1e-18 {
            0.0
        } else {
            (-(d0[0] * dd[0] + d0[1] * dd[1]) / len2).clamp(0.0, 1.0)
        };
        let p = [d0[0] + s * dd[0], d0[1] + s * dd[1]];
        best = best.min((p[0] * p[0] + p[1] * p[1]).sqrt());
    }
    best
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    fn straight(x: f64, y0: f64, v: f64) -> [State<f64>; HORIZON + 1] {
        std::array::from_fn(|t| [x, y0 + 0.2 * v * t as f64, FRAC_PI_2, v])
    }

    #[test]
    fn road_edge_grows_beyond_the_edge_and_never_falls_off_it() {
        let road = Road::default();
        let mut last = 0.0;
        for i in 0..200 {
            let x = i as f64 * 0.005;
            let b = beyond_edge(&road, x);
            assert!(b >= last - 1e-15, "not monotone at {x}");
            last = b;
        }
        // Far beyond: about the distance itself.
        let far = beyond_edge(&road, 0.6);
        assert!((far - (0.6 + CAR_WIDTH / 2.0 - 0.195)).abs() < 1e-6);
        // Symmetric.
        assert!((beyond_edge(&road, -0.3f64) - beyond_edge(&road, 0.3f64)).abs() < 1e-12);
    }

    #[test]
    fn collision_sees_passing_through_between_states() {
        let road = Road::default();
        // The human drives fast up the middle lane; the other car sits still just ahead, so that
        // no sampled state is near it but the motion passes through it.
        let human: [State<f64>; HORIZON + 1] =
            std::array::from_fn(|t| [0.0, 0.4 * t as f64, FRAC_PI_2, 2.0]);
        let other = [[0.0, 0.6, FRAC_PI_2, 0.0]; HORIZON + 1];
        let f = trajectory_features(&road, Roughness::Absolute, 0.0, &human, &other);
        assert!(f[4] > 0.9, "{}", f[4]);
        // Beside it in the next lane, the same motion is far from contact.
        let beside: [State<f64>; HORIZON + 1] =
            std::array::from_fn(|t| [0.13, 0.4 * t as f64, FRAC_PI_2, 2.0]);
        let g = trajectory_features(&road, Roughness::Absolute, 0.0, &beside, &other);
        assert!(g[4] < 0.3, "{}", g[4]);
        assert!(min_centre_distance(&human, &other) < 1e-9);
        assert!((min_centre_distance(&beside, &other) - 0.13).abs() < 1e-9);
    }

    #[test]
    fn looking_ahead_sees_an_end_on_course_to_touch() {
        // Your car stops in the lane of an oncoming car that ends 0.4 ahead at speed 0.4: clear
        // over the drive, on course to touch within the second after it.
        let road = Road::default();
        let human = straight(0.0, 0.0, 0.0);
        let other: [State<f64>; HORIZON + 1] =
            std::array::from_fn(|t| [0.0, 0.4 + 0.08 * (HORIZON - t) as f64, -FRAC_PI_2, 0.4]);
        let own = trajectory_features(&road, Roughness::Absolute, 0.0, &human, &other);
        let ahead = trajectory_features(&road, Roughness::Absolute, 1.0, &human, &other);
        assert!(own[4] < 0.05, "clear over the drive: {}", own[4]);
        assert!(
            ahead[4] > 0.99,
            "passing through within the second: {}",
            ahead[4]
        );
        assert!(ahead[9] < 0.01 && own[9] > 0.5, "{} {}", ahead[9], own[9]);
        // The other features do not look ahead.
        for i in [0, 1, 2, 3, 5, 6, 7, 8] {
            assert_eq!(own[i], ahead[i]);
        }
        // The planner's q* of the drive alone is the collision feature's without the stretch.
        let q = drive_closest_approach(&human, &other);
        assert!((q - soft_closest_approach(&own)).abs() < 1e-9, "{q}");
    }

    #[test]
    fn features_by_hand_on_a_lane_centre() {
        let road = Road::default();
        let h = straight(0.0, 0.0, 0.5);
        let o = straight(0.13, 5.0, 0.5);
        let f = trajectory_features(&road, Roughness::Absolute, 0.0, &h, &o);
        let c2 = 1.0 / (2.0 * 0.0325f64.powi(2));
        assert!((f[1] - (1.0 + 2.0 * (-c2 * 0.13f64.powi(2)).exp())).abs() < 1e-12);
        assert!((f[2] - 0.5).abs() < 1e-12);
        assert!(f[3].abs() < 1e-12);
        assert!(f[4] < 1e-6);
        assert!(f[5].abs() < 1e-12);
        // Car side 0.1575 from the centre, 0.0375 inside the edge: a small smoothed value.
        let s = EDGE_SMOOTHING;
        let inside = s * (1.0f64 + (-(0.195 - 0.0375) / s).exp()).ln();
        assert!(f[0] > 0.0 && f[0] < 2.0 * inside / 0.13 + 1e-3);
        // Speed deviation: stopped or at top speed costs 1.
        let stopped = trajectory_features(
            &road,
            Roughness::Absolute,
            0.0,
            &straight(0.0, 0.0, 0.0),
            &o,
        );
        assert!((stopped[5] - 1.0).abs() < 1e-12);
    }

    /// Roughness by hand: one turn of 0.2 rad costs about 1/5 either way; the same turning in
    /// two steps of 0.1 costs about as much counted absolutely and half as much squared.
    #[test]
    fn roughness_adds_up_the_turning_when_absolute() {
        let road = Road::default();
        let o = straight(0.13, 5.0, 0.5);
        let turning = |turns: &[f64]| {
            let mut h = straight(0.0, 0.0, 0.5);
            let mut theta = FRAC_PI_2;
            for (t, s) in h.iter_mut().enumerate().skip(1) {
                theta += turns.get(t - 1).copied().unwrap_or(0.0);
                s[2] = theta;
            }
            h
        };
        let rough = |r: Roughness, turns: &[f64]| {
            trajectory_features(&road, r, 0.0, &turning(turns), &o)[8]
        };
        let e = ROUGH_SMOOTHING;
        let one = ((1.0f64 + e * e).sqrt() - e) / 5.0;
        assert!((rough(Roughness::Absolute, &[0.2]) - one).abs() < 1e-12);
        assert!((rough(Roughness::Squared, &[0.2]) - 0.2).abs() < 1e-12);
        let two_abs = rough(Roughness::Absolute, &[0.1, 0.1]);
        assert!((two_abs - 2.0 * ((0.25f64 + e * e).sqrt() - e) / 5.0).abs() < 1e-12);
        assert!(two_abs > 0.9 * one, "{two_abs} against {one}");
        assert!((rough(Roughness::Squared, &[0.1, 0.1]) - 0.1).abs() < 1e-12);
        // Straight on at a steady speed: nothing.
        assert!(rough(Roughness::Absolute, &[]).abs() < 1e-15);
        assert_eq!(Roughness::parse("absolute"), Some(Roughness::Absolute));
        assert_eq!(Roughness::parse("squared"), Some(Roughness::Squared));
        assert_eq!(Roughness::parse("L2"), None);
    }
}
