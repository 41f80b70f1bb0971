//! The box bounds of every query variable (original `World.bounds`; the road world's own).

use super::{CONTROL_DIM, STATE_DIM};
use std::f64::consts::PI;

/// Lower and upper bounds of states and controls.
#[derive(Clone, Debug, PartialEq)]
pub struct Bounds {
    /// The human car's start: x, y, θ, v.
    pub start_lo: [f64; STATE_DIM],
    pub start_hi: [f64; STATE_DIM],
    /// The other car's start: x, y, θ, v.
    pub other_start_lo: [f64; STATE_DIM],
    pub other_start_hi: [f64; STATE_DIM],
    /// Controls (both cars): steering, acceleration.
    pub control_lo: [f64; CONTROL_DIM],
    pub control_hi: [f64; CONTROL_DIM],
}

impl Default for Bounds {
    /// The paper's, for both cars: px ∈ [−0.15, 0.15], py ∈ [−0.1, 0.2], θ ∈ [0.4π, 0.6π],
    /// v ∈ [0, 1]; steer ∈ [−2, 2], accel ∈ [−1, 1].
    fn default() -> Self {
        let (lo, hi) = ([-0.15, -0.1, 0.4 * PI, 0.0], [0.15, 0.2, 0.6 * PI, 1.0]);
        Bounds {
            start_lo: lo,
            start_hi: hi,
            other_start_lo: lo,
            other_start_hi: hi,
            control_lo: [-2.0, -1.0],
            control_hi: [2.0, 1.0],
        }
    }
}

impl Bounds {
    /// The road world's: both cars start between the outer lane centres (x ∈ [−0.13, 0.13]),
    /// within 9° of the road's direction (θ ∈ [0.45π, 0.55π]), at v ∈ [0, 1]; the other car
    /// anywhere from 0.4 behind to 0.7 ahead (y ∈ [−0.4, 0.7]) so that it can lead, follow or
    /// drive beside; the human at y ∈ [−0.1, 0.2] as in the paper. The paper's control box.
    /// What a box cannot say (the other car stays on the road, the cars start apart, every car
    /// stays in the drawn pane) is in [`super::limits`].
    pub fn road() -> Self {
        Bounds {
            start_lo: [-0.13, -0.1, 0.45 * PI, 0.0],
            start_hi: [0.13, 0.2, 0.55 * PI, 1.0],
            other_start_lo: [-0.13, -0.4, 0.45 * PI, 0.0],
            other_start_hi: [0.13, 0.7, 0.55 * PI, 1.0],
            ..Bounds::default()
        }
    }
}
