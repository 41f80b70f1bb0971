//! Point-mass car with heading: the dynamics of eq. 17.

use super::{Scalar, lift};

/// State dimension: (x, y, θ, v).
pub const STATE_DIM: usize = 4;
/// Control dimension: (u1 steering, u2 acceleration).
pub const CONTROL_DIM: usize = 2;
/// Steps per trajectory, each with its own control (original code: `World(5, ...)`).
pub const HORIZON: usize = 5;

/// ε of the road world's smooth speed clamp (road units per second): a stopped car creeps at
/// ε/2 = 0.005 at most.
pub const STOP_SMOOTHING: f64 = 0.01;

/// A car state `[x, y, θ, v]`.
pub type State<T> = [T; STATE_DIM];
/// A control `[u1 steering, u2 acceleration]`.
pub type Control<T> = [T; CONTROL_DIM];

/// Eq. 17 integrated by one explicit Euler step per control:
/// `[ẋ ẏ θ̇ v̇] = [v cos θ, v sin θ, v·u1, u2 − α·v]`.
///
/// Defaults from the original code (`CarDynamics(dt=0.2, friction=1.)`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Dynamics {
    /// Euler time step in seconds.
    pub dt: f64,
    /// Friction coefficient α.
    pub friction: f64,
}

impl Default for Dynamics {
    fn default() -> Self {
        Dynamics {
            dt: 0.2,
            friction: 1.0,
        }
    }
}

impl Dynamics {
    /// One Euler step of eq. 17.
    #[inline]
    pub fn step<T: Scalar>(&self, x: &State<T>, u: &Control<T>) -> State<T> {
        let [px, py, theta, v] = *x;
        let (sin, cos) = theta.sin_cos();
        let dt: T = lift(self.dt);
        [
            px + dt * v * cos,
            py + dt * v * sin,
            theta + dt * v * u[0],
            v + dt * (u[1] - v * self.friction),
        ]
    }

    /// One step of the road world: eq. 17, then the speed kept ≥ 0 by the smooth clamp
    /// v ← (v + √(v² + ε²))/2, ε = [`STOP_SMOOTHING`] (so a car brakes to a stop, never reverses;
    /// the gradient stays exact and nonzero). Departure from the paper, whose cars reverse.
    #[inline]
    pub fn step_forward<T: Scalar>(&self, x: &State<T>, u: &Control<T>) -> State<T> {
        let mut next = self.step(x, u);
        let v = next[3];
        next[3] = (v + (v * v + lift::<T>(STOP_SMOOTHING * STOP_SMOOTHING)).sqrt()) * 0.5;
        next
    }

    /// The states x₁ … x_T reached by applying `controls` from `x0` (x0 itself excluded).
    pub fn rollout<T: Scalar>(
        &self,
        x0: &State<T>,
        controls: &[Control<T>; HORIZON],
    ) -> [State<T>; HORIZON] {
        let mut states = [*x0; HORIZON];
        let mut x = *x0;
        for (slot, u) in states.iter_mut().zip(controls) {
            x = self.step(&x, u);
            *slot = x;
        }
        states
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn euler_step_by_hand() {
        let d = Dynamics::default();
        // Heading straight up (θ = π/2) at v = 0.5, steering 1, accelerating 1.
        let x = [0.0, 0.0, std::f64::consts::FRAC_PI_2, 0.5];
        let next = d.step(&x, &[1.0, 1.0]);
        // x += 0.2·0.5·cos(π/2) = 0; y += 0.2·0.5 = 0.1; θ += 0.2·0.5·1 = 0.1;
        // v += 0.2·(1 − 0.5) = 0.1.
        assert!(next[0].abs() < 1e-15);
        assert!((next[1] - 0.1).abs() < 1e-15);
        assert!((next[2] - (std::f64::consts::FRAC_PI_2 + 0.1)).abs() < 1e-15);
        assert!((next[3] - 0.6).abs() < 1e-15);
    }

    #[test]
    fn forward_step_never_reverses() {
        let d = Dynamics::default();
        let mut x = [0.0, 0.0, std::f64::consts::FRAC_PI_2, 0.3];
        let mut y_last = 0.0;
        for _ in 0..20 {
            x = d.step_forward(&x, &[0.0, -1.0]);
            assert!(x[3] > 0.0 && x[3] < 0.31);
            assert!(x[1] >= y_last);
            y_last = x[1];
        }
        // Away from a stop it is Euler's step within 1e-4.
        let plain: State<f64> = d.step(&[0.0, 0.0, 1.0, 0.6], &[0.5, 0.2]);
        let fwd: State<f64> = d.step_forward(&[0.0, 0.0, 1.0, 0.6], &[0.5, 0.2]);
        assert!((plain[3] - fwd[3]).abs() < 1e-4);
    }

    #[test]
    fn rollout_with_heading_zero() {
        let d = Dynamics::default();
        // θ = 0, v = 1, no controls: friction halves nothing but decays v by 0.8 per step.
        let states = d.rollout(&[0.0, 0.0, 0.0, 1.0], &[[0.0, 0.0]; HORIZON]);
        // v_t = 0.8^t; x_t = Σ_{k<t} 0.2·0.8^k.
        let mut x = 0.0;
        for (t, s) in states.iter().enumerate() {
            x += 0.2 * 0.8f64.powi(t as i32);
            assert!((s[0] - x).abs() < 1e-12);
            assert!((s[3] - 0.8f64.powi(t as i32 + 1)).abs() < 1e-12);
            assert_eq!(s[1], 0.0);
        }
    }
}
