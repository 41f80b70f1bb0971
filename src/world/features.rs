//! The five features φ of the paper's world (Sec. VI), in the paper's order, and their sum Φ
//! (eq. 3).
//!
//! The original code stores them as [lanes, fences, heading, collision, speed]; drivepref uses the
//! paper's order w1..w5 = road boundary, lanes, speed, heading, collision everywhere.

use super::{HORIZON, Road, Scalar, State, lift};

/// Capacity of a feature (and weight) vector: the largest world's feature count (the road
/// world's 10). A world with fewer features leaves the rest at exactly 0.
pub const FEATURE_DIM: usize = 10;

/// Number of features d of the paper's world.
pub const PAPER_FEATURES: usize = 5;

/// A feature vector in the paper's order (zero-padded to the capacity).
pub type Features<T> = [T; FEATURE_DIM];

/// The paper's names of the features, in order.
pub const FEATURE_NAMES: [&str; PAPER_FEATURES] =
    ["road boundary", "lanes", "speed", "heading", "collision"];

/// Short names (for narrow screens and file keys).
pub const FEATURE_KEYS: [&str; PAPER_FEATURES] =
    ["road_boundary", "lanes", "speed", "heading", "collision"];

/// Desired speed of the speed feature (original `speed(1.)`; the paper's v_max).
pub const TARGET_SPEED: f64 = 1.0;
/// Collision ellipse: standard deviation along the other car's heading.
pub const COLLISION_SD_ALONG: f64 = 0.07;
/// Collision ellipse: standard deviation across the other car's heading.
pub const COLLISION_SD_ACROSS: f64 = 0.03;

/// φ(x_t) for the human state `h` with the other car at `r`, in the paper's order:
/// - f1 road boundary: Σ over the two fences of exp(−d²/2σ²);
/// - f2 lanes: Σ over the three lane centres of exp(−d²/2σ²);
/// - f3 speed: (v − v_max)²;
/// - f4 heading: θ_H · n = sin θ (the road points along +y);
/// - f5 collision: exp(−½(d_h²/0.07² + d_w²/0.03²)), d = r − h split along/across r's heading.
#[inline]
pub fn step_features<T: Scalar>(road: &Road, h: &State<T>, r: &State<T>) -> [T; PAPER_FEATURES] {
    let x = h[0];
    let boundary = road.gaussian(x, road.fences[0]) + road.gaussian(x, road.fences[1]);
    let lanes = road.gaussian(x, road.lane_centres[0])
        + road.gaussian(x, road.lane_centres[1])
        + road.gaussian(x, road.lane_centres[2]);
    let dv = h[3] - lift::<T>(TARGET_SPEED);
    let speed = dv * dv;
    let heading = h[2].sin();
    let (dx, dy) = (r[0] - h[0], r[1] - h[1]);
    let (sin_r, cos_r) = r[2].sin_cos();
    let along = dx * cos_r + dy * sin_r;
    let across = dy * cos_r - dx * sin_r;
    let collision = (along * along * (-0.5 / (COLLISION_SD_ALONG * COLLISION_SD_ALONG))
        + across * across * (-0.5 / (COLLISION_SD_ACROSS * COLLISION_SD_ACROSS)))
        .exp();
    [boundary, lanes, speed, heading, collision]
}

/// Φ = Σ_{t=1..T} φ(x_t): the plain sum over the post-control states (x0 excluded), as
/// `Feature.total` in the original code.
pub fn trajectory_features<T: Scalar>(
    road: &Road,
    human: &[State<T>],
    other: &[State<T>],
) -> [T; PAPER_FEATURES] {
    debug_assert_eq!(human.len(), HORIZON);
    let mut total = [lift::<T>(0.0); PAPER_FEATURES];
    for (h, r) in human.iter().zip(other) {
        let f = step_features(road, h, r);
        for (acc, v) in total.iter_mut().zip(f) {
            *acc += v;
        }
    }
    total
}

/// The dot product w · Φ (eq. 4).
#[inline]
pub fn reward<T: Scalar>(w: &[f64; FEATURE_DIM], phi: &Features<T>) -> T {
    let mut r = lift::<T>(0.0);
    for (wi, fi) in w.iter().zip(phi) {
        r += *fi * *wi;
    }
    r
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    fn close(a: f64, b: f64) -> bool {
        (a - b).abs() < 1e-12
    }

    #[test]
    fn features_by_hand_centre_lane() {
        let road = Road::default();
        // Human at the centre of the middle lane, heading up at v = 0.5; other car far away.
        let h = [0.0, 0.0, FRAC_PI_2, 0.5];
        let r = [0.13, 10.0, FRAC_PI_2, 0.5];
        let f = step_features(&road, &h, &r);
        let c2 = 1.0 / (2.0 * 0.0325f64.powi(2)); // ≈ 473.37
        assert!(close(f[0], 2.0 * (-c2 * 0.26f64.powi(2)).exp()));
        assert!(close(f[1], 1.0 + 2.0 * (-c2 * 0.13f64.powi(2)).exp()));
        assert!(close(f[2], 0.25));
        assert!(close(f[3], 1.0));
        assert!(f[4] < 1e-300);
    }

    #[test]
    fn features_by_hand_near_fence_and_other_car() {
        let road = Road::default();
        // Human at x = 0.2 heading 45°, v = 1.2; other car 0.05 ahead along its own heading (up),
        // 0.01 to the side.
        let h = [0.2, 0.0, FRAC_PI_2 / 2.0, 1.2];
        let r = [0.21, 0.05, FRAC_PI_2, 0.3];
        let f = step_features(&road, &h, &r);
        let c2 = 1.0 / (2.0 * 0.0325f64.powi(2));
        let g = |d: f64| (-c2 * d * d).exp();
        assert!(close(f[0], g(0.46) + g(0.06)));
        assert!(close(f[1], g(0.33) + g(0.2) + g(0.07)));
        assert!(close(f[2], 0.04));
        assert!(close(f[3], (FRAC_PI_2 / 2.0).sin()));
        // Along the other car's heading (+y): 0.05; across: −0.01 (dx = 0.01 to its right).
        let expected = (-0.5 * (0.05f64.powi(2) / 0.0049 + 0.01f64.powi(2) / 0.0009)).exp();
        assert!(close(f[4], expected), "{} vs {}", f[4], expected);
    }

    #[test]
    fn collision_ellipse_is_long_along_the_other_cars_heading() {
        let road = Road::default();
        let r = [0.0, 0.0, FRAC_PI_2, 0.5];
        let ahead = step_features(&road, &[0.0, 0.05, FRAC_PI_2, 0.5], &r)[4];
        let beside = step_features(&road, &[0.05, 0.0, FRAC_PI_2, 0.5], &r)[4];
        // exp(−½·0.05²/0.07²) ≈ 0.775 along; exp(−½·0.05²/0.03²) ≈ 0.249 across.
        assert!((ahead - (-0.5f64 * 0.0025 / 0.0049).exp()).abs() < 1e-12);
        assert!((beside - (-0.5f64 * 0.0025 / 0.0009).exp()).abs() < 1e-12);
        assert!(ahead > 3.0 * beside);
    }
}
