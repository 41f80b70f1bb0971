//! The planner: the human controls that maximise w·Φ in a given scenario (used by the non-active
//! baseline, by the start of active synthesis, and by the Likert phase).

use crate::optim::{self, maximize_in_box};
use crate::reward::Weights;
use crate::world::features::reward;
use crate::world::{Bounds, CONTROL_DIM, Control, HORIZON, Scenario, World, lift, value};
use nalgebra::{Const, U1};
use num_dual::DualSVec64;

const N: usize = HORIZON * CONTROL_DIM;
type D = DualSVec64<N>;

/// R = w·Φ of the human driving `controls` (flattened, 10 values) in `scenario`, and ∂R/∂controls,
/// exact by forward-mode dual numbers.
pub fn reward_and_gradient(
    world: &World,
    scenario: &Scenario,
    w: &Weights,
    controls: &[f64],
) -> (f64, Vec<f64>) {
    let other = world
        .dynamics
        .rollout(&scenario.other_start, &scenario.other_controls)
        .map(|s| s.map(lift::<D>));
    let start = scenario.human_start.map(lift::<D>);
    let u: [Control<D>; HORIZON] = std::array::from_fn(|t| {
        std::array::from_fn(|c| {
            let i = CONTROL_DIM * t + c;
            D::from_re(controls[i]).derivative(i)
        })
    });
    let phi = world.trajectory_features(&start, &u, &other);
    let r = reward(w, &phi);
    (
        value(r),
        r.eps.unwrap_generic(Const::<N>, U1).as_slice().to_vec(),
    )
}

/// w·Φ in f64.
pub fn reward_of(
    world: &World,
    scenario: &Scenario,
    w: &Weights,
    u: &[Control<f64>; HORIZON],
) -> f64 {
    let other = world
        .dynamics
        .rollout(&scenario.other_start, &scenario.other_controls);
    reward(
        w,
        &world.trajectory_features(&scenario.human_start, u, &other),
    )
}

/// The controls maximising w·Φ in `scenario`, by bounded L-BFGS from `start`.
pub fn plan(
    world: &World,
    bounds: &Bounds,
    scenario: &Scenario,
    w: &Weights,
    start: &[Control<f64>; HORIZON],
    settings: &optim::Settings,
) -> [Control<f64>; HORIZON] {
    let lo: Vec<f64> = (0..N).map(|i| bounds.control_lo[i % CONTROL_DIM]).collect();
    let hi: Vec<f64> = (0..N).map(|i| bounds.control_hi[i % CONTROL_DIM]).collect();
    let x0: Vec<f64> = start.iter().flatten().copied().collect();
    let f = |u: &[f64]| reward_and_gradient(world, scenario, w, u);
    let best = maximize_in_box(&f, &x0, &lo, &hi, settings);
    std::array::from_fn(|t| [best.x[2 * t], best.x[2 * t + 1]])
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::FRAC_PI_2;

    fn scenario() -> Scenario {
        Scenario {
            human_start: [0.02, 0.0, FRAC_PI_2 + 0.1, 0.5],
            other_start: [0.1, 0.2, FRAC_PI_2, 0.4],
            other_controls: [
                [0.3, -0.2],
                [0.1, 0.5],
                [-0.4, 0.0],
                [0.0, 1.0],
                [0.2, -1.0],
            ],
        }
    }

    #[test]
    fn gradient_matches_finite_differences() {
        let world = World::default();
        let w = [-0.1, 0.16, -0.11, 0.87, -0.44];
        let u: Vec<f64> = (0..N).map(|i| 0.3 * ((i as f64) * 1.7).sin()).collect();
        let (r, g) = reward_and_gradient(&world, &scenario(), &w, &u);
        let flat = |u: &[f64]| -> [Control<f64>; HORIZON] {
            std::array::from_fn(|t| [u[2 * t], u[2 * t + 1]])
        };
        assert!((r - reward_of(&world, &scenario(), &w, &flat(&u))).abs() < 1e-12);
        for i in 0..N {
            let h = 1e-6;
            let mut p = u.clone();
            p[i] += h;
            let mut m = u.clone();
            m[i] -= h;
            let fd = (reward_of(&world, &scenario(), &w, &flat(&p))
                - reward_of(&world, &scenario(), &w, &flat(&m)))
                / (2.0 * h);
            assert!(
                (g[i] - fd).abs() < 1e-6 * (1.0 + fd.abs()),
                "{i}: {} vs {fd}",
                g[i]
            );
        }
    }

    #[test]
    fn planned_controls_beat_the_start_and_stay_in_bounds() {
        let world = World::default();
        let bounds = Bounds::default();
        let w = [-0.1, 0.16, -0.11, 0.87, -0.44];
        let start = [[1.5, -0.5]; HORIZON];
        let u = plan(
            &world,
            &bounds,
            &scenario(),
            &w,
            &start,
            &optim::Settings::default(),
        );
        assert!(
            reward_of(&world, &scenario(), &w, &u) > reward_of(&world, &scenario(), &w, &start)
        );
        assert!(u.iter().all(|c| c[0].abs() <= 2.0 && c[1].abs() <= 1.0));
        // A reward for speed only accelerates to the top of the box.
        let fast = plan(
            &world,
            &bounds,
            &scenario(),
            &[0.0, 0.0, -1.0, 0.0, 0.0],
            &start,
            &optim::Settings::default(),
        );
        assert!(fast.iter().all(|c| c[1] > 0.99), "{fast:?}");
    }
}
