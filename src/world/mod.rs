//! The paper's 2D driving world (Sadigh et al., RSS 2017, Sec. VI), generic over the scalar.
//!
//! Everything here is written once for any [`Scalar`]: plain `f64` for simulation and drawing,
//! and `num_dual` dual numbers when an optimiser needs exact derivatives. This module knows nothing
//! of posteriors, queries or terminals.

pub mod bounds;
pub mod car;
pub mod features;
pub mod query_vars;
pub mod road;
pub mod scenario;
pub mod scenario_file;
pub mod trajectory;

pub use bounds::Bounds;
pub use car::{CONTROL_DIM, Control, Dynamics, HORIZON, STATE_DIM, State};
pub use features::{FEATURE_DIM, FEATURE_NAMES, Features};
pub use query_vars::{QUERY_DIM, QueryVars};
pub use road::Road;
pub use scenario::Scenario;
pub use trajectory::Trajectory;

use num_dual::DualNum;

/// A number the world can be evaluated with: `f64`, or a dual number over `f64`.
pub trait Scalar: DualNum<Primitive = f64> + Copy {}
impl<T: DualNum<Primitive = f64> + Copy> Scalar for T {}

/// Lift a constant into the scalar type.
#[inline]
pub fn lift<T: Scalar>(x: f64) -> T {
    T::from(x)
}

/// The world: car dynamics and road. Both cars obey the same dynamics.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct World {
    pub dynamics: Dynamics,
    pub road: Road,
}

impl World {
    /// Φ(ξ) of the human car driving `human_controls` from `human_start` while the other car
    /// drives `other_controls` from `other_start` (eqs. 3–4: φ summed over the steps).
    pub fn trajectory_features<T: Scalar>(
        &self,
        human_start: &State<T>,
        human_controls: &[Control<T>; HORIZON],
        other_states: &[State<T>; HORIZON],
    ) -> Features<T> {
        let human_states = self.dynamics.rollout(human_start, human_controls);
        features::trajectory_features(&self.road, &human_states, other_states)
    }
}

/// The real part of a scalar (the value without derivatives).
#[inline]
pub fn value<T: Scalar>(x: T) -> f64 {
    num_dual::DualStruct::re(&x)
}
