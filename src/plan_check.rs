//! How often the planner reaches the best trajectory: the robust planner ([`plan_robust`])
//! against the best of 64 uniformly random L-BFGS starts, for random unit weights in every test
//! scenario (`drivepref plan-check`).
//!
//! ```no_run
//! use drivepref::plan_check::plan_check;
//! use drivepref::world::World;
//! use drivepref::world::scenario_file::builtin_scenarios;
//! let world = World::road();
//! let settings = drivepref::query::SynthesisConfig::default().planner;
//! let check = plan_check(&world, &world.bounds(), &builtin_scenarios(), 2, 1, &settings);
//! assert_eq!(check.pairs, 20);
//! ```

use crate::optim;
use crate::plan::{plan, plan_robust, reward_of};
use crate::query::feature_space::random_unit;
use crate::rng::{Purpose, Stream};
use crate::stats::{median, quantile};
use crate::world::scenario::NamedScenario;
use crate::world::{Bounds, Control, HORIZON, World};
use serde::Serialize;
use std::time::Instant;

/// Random starts of the reference optimum.
pub const REFERENCE_STARTS: usize = 64;
/// L-BFGS iteration cap of each reference start (run to convergence).
pub const REFERENCE_ITERS: u64 = 200;
/// A plan is "within" when its reward is at most this fraction of R(best) − R(worst) below
/// R(best).
pub const TOLERANCE: f64 = 1e-3;

/// The figures of one check.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct PlanCheck {
    pub world: String,
    pub pairs: usize,
    /// Share of (scenario, w) pairs where the robust planner is within tolerance of the best of
    /// [`REFERENCE_STARTS`] random starts.
    pub within: f64,
    /// The same for one L-BFGS run from zero controls (the old Likert planner).
    pub zero_start_within: f64,
    /// Share of pairs where the robust planner beat the reference by more than the tolerance.
    pub better: f64,
    /// Largest shortfall below the reference, as a fraction of R(best) − R(worst).
    pub worst_gap: f64,
    /// Wall time of one robust plan, ms.
    pub median_ms: f64,
    pub p95_ms: f64,
}

/// Check the planner on `weights` random unit w (seeded by `seed`) in every scenario.
pub fn plan_check(
    world: &World,
    bounds: &Bounds,
    scenarios: &[NamedScenario],
    weights: usize,
    seed: u64,
    settings: &optim::Settings,
) -> PlanCheck {
    let mut rng = Stream::new(seed, Purpose::Planner, 1);
    let reference_settings = optim::Settings {
        max_iters: REFERENCE_ITERS,
        ..*settings
    };
    let (mut within, mut zero_within, mut better, mut pairs) = (0usize, 0usize, 0usize, 0usize);
    let mut worst_gap = 0.0f64;
    let mut times = Vec::new();
    for _ in 0..weights {
        // A reward of the world's prior (the signs no driver disputes: what the planner is asked
        // to drive), and its opposite (relative reward's worst drive).
        let w = crate::reward::fold_signs(
            &random_unit(&mut rng, world.feature_count()),
            &world.model.weight_signs(),
        );
        let minus_w = w.map(|x| -x);
        for sc in scenarios {
            let s = &sc.scenario;
            let t = Instant::now();
            let robust = plan_robust(world, bounds, s, &w, None, settings);
            times.push(t.elapsed().as_secs_f64() * 1e3);
            let r = reward_of(world, s, &w, &robust);
            let zero = reward_of(
                world,
                s,
                &w,
                &plan(world, bounds, s, &w, &[[0.0; 2]; HORIZON], settings),
            );
            let mut best = f64::NEG_INFINITY;
            for _ in 0..REFERENCE_STARTS {
                let start: [Control<f64>; HORIZON] = std::array::from_fn(|_| {
                    std::array::from_fn(|c| {
                        rng.uniform_in(bounds.control_lo[c], bounds.control_hi[c])
                    })
                });
                let u = plan(world, bounds, s, &w, &start, &reference_settings);
                best = best.max(reward_of(world, s, &w, &u));
            }
            let worst = reward_of(
                world,
                s,
                &w,
                &plan_robust(world, bounds, s, &minus_w, None, settings),
            );
            let range = (best - worst).max(1e-12);
            let gap = (best - r) / range;
            pairs += 1;
            within += usize::from(gap <= TOLERANCE);
            zero_within += usize::from((best - zero) / range <= TOLERANCE);
            better += usize::from(gap < -TOLERANCE);
            worst_gap = worst_gap.max(gap);
        }
    }
    let share = |n: usize| n as f64 / pairs.max(1) as f64;
    PlanCheck {
        world: world.model.name().to_string(),
        pairs,
        within: share(within),
        zero_start_within: share(zero_within),
        better: share(better),
        worst_gap,
        median_ms: median(&times),
        p95_ms: quantile(&times, 0.95),
    }
}
