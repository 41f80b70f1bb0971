//! The road: three lanes and two fences (road boundaries), as in the original code's `env1`.

use super::{Scalar, lift};

/// Width of one lane (original `Lane(p, q, w=0.13)`).
pub const LANE_WIDTH: f64 = 0.13;

/// The road geometry and the constants of its Gaussian features.
///
/// The road points along +y. Lane centres at x = 0, ±0.13 (`shifted(0), shifted(±1)`); fences at
/// x = ±0.26 (`shifted(±2)`); the painted road edge at ±0.195 (visual.py draws each lane ±w/2).
/// Feature width σ = 0.5·w/2 = 0.0325 (`Lane.gaussian(width=0.5)`).
#[derive(Clone, Debug, PartialEq)]
pub struct Road {
    pub lane_centres: [f64; 3],
    pub fences: [f64; 2],
    pub sigma: f64,
}

impl Default for Road {
    fn default() -> Self {
        Road {
            lane_centres: [-LANE_WIDTH, 0.0, LANE_WIDTH],
            fences: [-2.0 * LANE_WIDTH, 2.0 * LANE_WIDTH],
            sigma: 0.5 * LANE_WIDTH / 2.0,
        }
    }
}

impl Road {
    /// Painted road edges (for drawing only): the outer sides of the outer lanes.
    pub fn painted_edges(&self) -> [f64; 2] {
        [
            self.lane_centres[0] - LANE_WIDTH / 2.0,
            self.lane_centres[2] + LANE_WIDTH / 2.0,
        ]
    }

    /// Painted lane lines between lanes (for drawing only).
    pub fn lane_lines(&self) -> [f64; 2] {
        [
            (self.lane_centres[0] + self.lane_centres[1]) / 2.0,
            (self.lane_centres[1] + self.lane_centres[2]) / 2.0,
        ]
    }

    /// `exp(−(x − centre)² / (2σ²))`, the Gaussian of `Lane.gaussian`.
    #[inline]
    pub fn gaussian<T: Scalar>(&self, x: T, centre: f64) -> T {
        let d = x - lift::<T>(centre);
        (d * d * (-0.5 / (self.sigma * self.sigma))).exp()
    }

    /// The index of the lane whose centre is nearest to `x`.
    pub fn nearest_lane(&self, x: f64) -> usize {
        let mut best = 0;
        for (i, c) in self.lane_centres.iter().enumerate() {
            if (x - c).abs() < (x - self.lane_centres[best]).abs() {
                best = i;
            }
        }
        best
    }
}
