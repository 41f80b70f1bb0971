//! The 38 variables of a query (eq. 11): human start (4), other car's start (4), other car's
//! controls (5×2), human controls of A (5×2) and of B (5×2), in the original optimiser's order.

use super::{
    Bounds, CONTROL_DIM, Control, FEATURE_DIM, Features, HORIZON, STATE_DIM, Scalar, State, World,
    lift,
};

/// Number of query variables.
pub const QUERY_DIM: usize = 2 * STATE_DIM + 3 * HORIZON * CONTROL_DIM;

/// Offsets of the blocks inside the 38-vector.
pub const HUMAN_START: usize = 0;
pub const OTHER_START: usize = STATE_DIM;
pub const OTHER_CONTROLS: usize = 2 * STATE_DIM;
pub const CONTROLS_A: usize = OTHER_CONTROLS + HORIZON * CONTROL_DIM;
pub const CONTROLS_B: usize = CONTROLS_A + HORIZON * CONTROL_DIM;

/// The query variables, generic over the scalar.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct QueryVars<T> {
    pub values: [T; QUERY_DIM],
}

fn state_at<T: Copy>(v: &[T], at: usize) -> State<T> {
    [v[at], v[at + 1], v[at + 2], v[at + 3]]
}

fn controls_at<T: Copy>(v: &[T], at: usize) -> [Control<T>; HORIZON] {
    std::array::from_fn(|t| [v[at + 2 * t], v[at + 2 * t + 1]])
}

impl<T: Scalar> QueryVars<T> {
    pub fn human_start(&self) -> State<T> {
        state_at(&self.values, HUMAN_START)
    }
    pub fn other_start(&self) -> State<T> {
        state_at(&self.values, OTHER_START)
    }
    pub fn other_controls(&self) -> [Control<T>; HORIZON] {
        controls_at(&self.values, OTHER_CONTROLS)
    }
    pub fn controls_a(&self) -> [Control<T>; HORIZON] {
        controls_at(&self.values, CONTROLS_A)
    }
    pub fn controls_b(&self) -> [Control<T>; HORIZON] {
        controls_at(&self.values, CONTROLS_B)
    }

    /// The rollouts (x₀ … x_T) of the other car, A and B.
    pub fn rollouts(&self, world: &World) -> [[State<T>; HORIZON + 1]; 3] {
        let start = self.human_start();
        [
            world.rollout(&self.other_start(), &self.other_controls()),
            world.rollout(&start, &self.controls_a()),
            world.rollout(&start, &self.controls_b()),
        ]
    }

    /// (Φ(ξ_A), Φ(ξ_B)) over the shared scenario.
    pub fn features(&self, world: &World) -> (Features<T>, Features<T>) {
        features_of(world, &self.rollouts(world))
    }

    /// ψ = Φ(ξ_A) − Φ(ξ_B) (eq. 7), clipped to norm ≤ 1 (see [`clip_to_unit_ball`]).
    pub fn psi(&self, world: &World) -> Features<T> {
        psi_of(self.features(world))
    }

    /// ψ and the penalty of the world's limits ([`super::limits`]; 0 in the paper's world),
    /// from one rollout of each car.
    pub fn psi_and_penalty(&self, world: &World) -> (Features<T>, T) {
        let rollouts = self.rollouts(world);
        let psi = psi_of(features_of(world, &rollouts));
        let [other, a, b] = rollouts;
        let penalty = if world.model.is_road() {
            super::limits::penalty(&other, &a, &b)
        } else {
            lift::<T>(0.0)
        };
        (psi, penalty)
    }
}

/// (Φ(ξ_A), Φ(ξ_B)) of the rolled-out (other, A, B).
fn features_of<T: Scalar>(
    world: &World,
    [other, a, b]: &[[State<T>; HORIZON + 1]; 3],
) -> (Features<T>, Features<T>) {
    (world.features(a, other), world.features(b, other))
}

/// The clipped difference of (Φ(ξ_A), Φ(ξ_B)).
fn psi_of<T: Scalar>((a, b): (Features<T>, Features<T>)) -> Features<T> {
    clip_to_unit_ball(std::array::from_fn(|i| a[i] - b[i]))
}

/// ψ / max(1, ‖ψ‖), the original code's clipping of the feature difference (`World.ndf`).
pub fn clip_to_unit_ball<T: Scalar>(psi: Features<T>) -> Features<T> {
    let mut sq = lift::<T>(0.0);
    for p in &psi {
        sq += *p * *p;
    }
    if super::value(sq) > 1.0 {
        let norm = sq.sqrt();
        psi.map(|p| p / norm)
    } else {
        psi
    }
}

impl QueryVars<f64> {
    /// The shared scenario τ these variables hold: both starts and the other car's controls.
    pub fn scenario(&self) -> super::Scenario {
        super::Scenario {
            human_start: self.human_start(),
            other_start: self.other_start(),
            other_controls: self.other_controls(),
        }
    }

    /// Assemble from parts.
    pub fn from_parts(
        human_start: &State<f64>,
        other_start: &State<f64>,
        other_controls: &[Control<f64>; HORIZON],
        a: &[Control<f64>; HORIZON],
        b: &[Control<f64>; HORIZON],
    ) -> Self {
        let mut values = [0.0; QUERY_DIM];
        values[HUMAN_START..HUMAN_START + STATE_DIM].copy_from_slice(human_start);
        values[OTHER_START..OTHER_START + STATE_DIM].copy_from_slice(other_start);
        for t in 0..HORIZON {
            for c in 0..CONTROL_DIM {
                values[OTHER_CONTROLS + 2 * t + c] = other_controls[t][c];
                values[CONTROLS_A + 2 * t + c] = a[t][c];
                values[CONTROLS_B + 2 * t + c] = b[t][c];
            }
        }
        QueryVars { values }
    }

    /// The lower and upper bound of every variable.
    pub fn bounds(bounds: &Bounds) -> ([f64; QUERY_DIM], [f64; QUERY_DIM]) {
        let mut lo = [0.0; QUERY_DIM];
        let mut hi = [0.0; QUERY_DIM];
        lo[HUMAN_START..HUMAN_START + STATE_DIM].copy_from_slice(&bounds.start_lo);
        hi[HUMAN_START..HUMAN_START + STATE_DIM].copy_from_slice(&bounds.start_hi);
        lo[OTHER_START..OTHER_START + STATE_DIM].copy_from_slice(&bounds.other_start_lo);
        hi[OTHER_START..OTHER_START + STATE_DIM].copy_from_slice(&bounds.other_start_hi);
        for block in [OTHER_CONTROLS, CONTROLS_A, CONTROLS_B] {
            for t in 0..HORIZON {
                lo[block + 2 * t..block + 2 * t + 2].copy_from_slice(&bounds.control_lo);
                hi[block + 2 * t..block + 2 * t + 2].copy_from_slice(&bounds.control_hi);
            }
        }
        (lo, hi)
    }

    /// True when every variable lies inside its bound.
    pub fn within(&self, bounds: &Bounds) -> bool {
        let (lo, hi) = Self::bounds(bounds);
        self.values
            .iter()
            .zip(lo.iter().zip(&hi))
            .all(|(v, (l, h))| *v >= *l - 1e-12 && *v <= *h + 1e-12)
    }

    /// The unclipped feature difference Φ(ξ_A) − Φ(ξ_B).
    pub fn raw_difference(&self, world: &World) -> Features<f64> {
        let (a, b) = self.features(world);
        std::array::from_fn(|i| a[i] - b[i])
    }
}

/// Dimension check for the feature vector used across the crate.
const _: () = assert!(FEATURE_DIM == 10 && QUERY_DIM == 38);
