//! The box bounds of every query variable (original `World.bounds`).

use super::{CONTROL_DIM, STATE_DIM};
use std::f64::consts::PI;

/// Lower and upper bounds of states and controls.
#[derive(Clone, Debug, PartialEq)]
pub struct Bounds {
    /// Start states (both cars): x, y, θ, v.
    pub start_lo: [f64; STATE_DIM],
    pub start_hi: [f64; STATE_DIM],
    /// Controls: steering, acceleration.
    pub control_lo: [f64; CONTROL_DIM],
    pub control_hi: [f64; CONTROL_DIM],
}

impl Default for Bounds {
    /// px ∈ [−0.15, 0.15], py ∈ [−0.1, 0.2], θ ∈ [0.4π, 0.6π], v ∈ [0, 1];
    /// steer ∈ [−2, 2], accel ∈ [−1, 1].
    fn default() -> Self {
        Bounds {
            start_lo: [-0.15, -0.1, 0.4 * PI, 0.0],
            start_hi: [0.15, 0.2, 0.6 * PI, 1.0],
            control_lo: [-2.0, -1.0],
            control_hi: [2.0, 1.0],
        }
    }
}
