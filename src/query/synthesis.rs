//! Active query synthesis (Sec. IV, eq. 11): maximise the acquisition (the paper's volume
//! removal, or information gain) over all 38 query variables (x⁰, u_R, u_H^A, u_H^B) by
//! bounded L-BFGS with exact gradients.

use super::{Context, Query, QueryGenerator, SynthesisConfig, random_query};
use crate::optim::maximize_in_box;
use crate::plan::{plan, plan_robust};
use crate::reward::{W_DIM, Weights};
use crate::rng::Stream;
use crate::world::limits::is_plausible;
use crate::world::query_vars::{CONTROLS_A, CONTROLS_B};
use crate::world::{CONTROL_DIM, HORIZON, QUERY_DIM, QueryVars, Scenario, World, value};
use nalgebra::{Const, U1};
use num_dual::DualSVec64;

type D = DualSVec64<QUERY_DIM>;

fn partials(x: &D) -> [f64; QUERY_DIM] {
    let g = x.eps.unwrap_generic(Const::<QUERY_DIM>, U1);
    std::array::from_fn(|i| g[i])
}

/// ψ(q) and its Jacobian ∂ψ/∂q (W_DIM × 38), exact by forward-mode dual numbers.
pub fn psi_and_jacobian(world: &World, q: &[f64]) -> (Weights, [[f64; QUERY_DIM]; W_DIM]) {
    let (psi, jac, _, _) = psi_penalty_and_gradients(world, q);
    (psi, jac)
}

/// ψ(q), ∂ψ/∂q, the world's limit penalty at q and its gradient, from one dual evaluation.
#[allow(clippy::type_complexity)]
pub fn psi_penalty_and_gradients(
    world: &World,
    q: &[f64],
) -> (Weights, [[f64; QUERY_DIM]; W_DIM], f64, [f64; QUERY_DIM]) {
    let vars = QueryVars::<D> {
        values: std::array::from_fn(|i| D::from_re(q[i]).derivative(i)),
    };
    let (psi, penalty) = vars.psi_and_penalty(world);
    (
        psi.map(value),
        psi.map(|p| partials(&p)),
        value(penalty),
        partials(&penalty),
    )
}

/// The synthesis objective (eq. 11, or information gain) at q, less the world's limit penalty
/// ([`crate::world::limits`]; none in the paper's world), and its gradient in q:
/// (∂obj/∂ψ)·(∂ψ/∂q) − ∂penalty/∂q.
pub fn objective_and_gradient(ctx: &Context<'_>, q: &[f64]) -> (f64, Vec<f64>) {
    let (psi, jac, penalty, dpenalty) = psi_penalty_and_gradients(ctx.world, q);
    let (v, g) = ctx.score(&psi);
    let grad = (0..QUERY_DIM)
        .map(|i| (0..W_DIM).map(|k| g[k] * jac[k][i]).sum::<f64>() - dpenalty[i])
        .collect();
    (v - penalty, grad)
}

/// What the two trajectories of a query start from before the first answer.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum FirstWeights {
    /// A standard normal draw in the world's dimension (drivepref's synthesis starts).
    StandardNormal,
    /// A sample of the prior, as the original's non-active baseline plans its first query.
    PriorSample,
}

/// A weight vector to start a trajectory from: a random posterior sample; before the first
/// answer, as `first` says.
pub fn start_weights(ctx: &Context<'_>, first: FirstWeights, rng: &mut Stream) -> Weights {
    let from_samples =
        !ctx.samples.is_empty() && (ctx.answers > 0 || first == FirstWeights::PriorSample);
    if from_samples {
        ctx.samples.w[rng.index(ctx.samples.len())]
    } else {
        let dim = ctx.world.feature_count();
        std::array::from_fn(|i| if i < dim { rng.normal() } else { 0.0 })
    }
}

/// The original initialisation: everything uniform in its box (in the road world, a plausible
/// scenario), then A and B each planned for its own plausible reward (steps 1–2 of `World.gen`);
/// by the robust planner when `cfg.robust_starts`, else from the drawn controls as the original.
pub fn initial_query(
    ctx: &Context<'_>,
    cfg: &SynthesisConfig,
    first: FirstWeights,
    rng: &mut Stream,
) -> QueryVars<f64> {
    let mut vars = random_query(ctx.world, ctx.bounds, rng, false);
    let scenario = Scenario {
        human_start: vars.human_start(),
        other_start: vars.other_start(),
        other_controls: vars.other_controls(),
    };
    for block in [CONTROLS_A, CONTROLS_B] {
        let w = start_weights(ctx, first, rng);
        let start = if block == CONTROLS_A {
            vars.controls_a()
        } else {
            vars.controls_b()
        };
        let u = if cfg.robust_starts {
            plan_robust(
                ctx.world,
                ctx.bounds,
                &scenario,
                &w,
                Some(&start),
                &cfg.planner,
            )
        } else {
            plan(ctx.world, ctx.bounds, &scenario, &w, &start, &cfg.planner)
        };
        for t in 0..HORIZON {
            for c in 0..CONTROL_DIM {
                vars.values[block + CONTROL_DIM * t + c] = u[t][c];
            }
        }
    }
    vars
}

/// The paper's method, with optional extra random restarts.
pub struct ActiveSynthesis {
    cfg: SynthesisConfig,
}

impl ActiveSynthesis {
    pub fn new(cfg: SynthesisConfig) -> Self {
        ActiveSynthesis { cfg }
    }

    /// Synthesise from one start; returns the optimised variables and objective (the
    /// acquisition less the limit penalty).
    pub fn synthesize_from(
        &self,
        ctx: &Context<'_>,
        start: &QueryVars<f64>,
    ) -> (QueryVars<f64>, f64) {
        let (lo, hi) = QueryVars::bounds(ctx.bounds);
        let f = |q: &[f64]| objective_and_gradient(ctx, q);
        let best = maximize_in_box(&f, &start.values, &lo, &hi, &self.cfg.optimizer);
        let mut values = [0.0; QUERY_DIM];
        values.copy_from_slice(&best.x);
        (QueryVars { values }, best.value)
    }
}

/// A query whose clipped ψ is shorter than this shows two (nearly) identical trajectories: it
/// teaches nothing, and ψ = 0 is a stationary point of information gain that L-BFGS cannot
/// leave. It happens once the posterior is narrow, when the two planned starts coincide.
pub const DEGENERATE_PSI: f64 = 1e-3;

/// Extra starts, from uniformly random query variables, when the synthesised query is degenerate
/// or (road world) breaks the world's limits.
pub const RESCUE_STARTS: usize = 4;

impl QueryGenerator for ActiveSynthesis {
    fn name(&self) -> &'static str {
        "active"
    }

    /// The original's start (and `restarts` more like it); if the best query is degenerate or
    /// implausible, up to [`RESCUE_STARTS`] starts from random variables (departure: the
    /// original code can return such a query); in the road world, a plausible query always.
    fn generate(&mut self, ctx: &Context<'_>, rng: &mut Stream) -> Query {
        let start = initial_query(ctx, &self.cfg, FirstWeights::StandardNormal, rng);
        let mut best = self.synthesize_from(ctx, &start);
        for _ in 0..self.cfg.restarts {
            let start = initial_query(ctx, &self.cfg, FirstWeights::StandardNormal, rng);
            let (vars, v) = self.synthesize_from(ctx, &start);
            if v > best.1 {
                best = (vars, v);
            }
        }
        // Kept exactly as the paper's method (and `--method synthesis`) has always been: the
        // `plausible` method is the one that asks only between drives a reward would choose.
        let usable = |vars: &QueryVars<f64>| {
            crate::reward::norm(&vars.psi(ctx.world)) >= DEGENERATE_PSI
                && is_plausible(ctx.world, vars)
        };
        if !usable(&best.0) {
            best = self.rescue(ctx, rng, &start, best, &usable);
        }
        Query::new(ctx.world, &best.0, best.1, self.name())
    }
}

impl ActiveSynthesis {
    /// Up to [`RESCUE_STARTS`] syntheses from random plausible variables: the first usable one
    /// (a difference shown, the limits met) wins. Failing that, `best` if it meets the limits,
    /// else a plausible start as drawn (`start`, or the first rescue start).
    fn rescue(
        &self,
        ctx: &Context<'_>,
        rng: &mut Stream,
        start: &QueryVars<f64>,
        best: (QueryVars<f64>, f64),
        usable: &dyn Fn(&QueryVars<f64>) -> bool,
    ) -> (QueryVars<f64>, f64) {
        let mut first_from = None;
        for _ in 0..RESCUE_STARTS {
            let from = random_query(ctx.world, ctx.bounds, rng, true);
            let (vars, v) = self.synthesize_from(ctx, &from);
            if usable(&vars) {
                return (vars, v);
            }
            first_from.get_or_insert(from);
        }
        if is_plausible(ctx.world, &best.0) {
            return best;
        }
        let vars = if is_plausible(ctx.world, start) {
            *start
        } else {
            first_from.unwrap_or(*start)
        };
        (vars, ctx.value(&vars.psi(ctx.world)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reward::{Samples, UpdateRule};
    use crate::rng::Purpose;

    use crate::query::random_vars;

    #[test]
    fn jacobian_matches_finite_differences() {
        for world in [World::paper(), World::road()] {
            jacobian_matches_finite_differences_in(&world);
        }
    }

    fn jacobian_matches_finite_differences_in(world: &World) {
        let bounds = world.bounds();
        let mut rng = Stream::new(11, Purpose::Run, 0);
        for _ in 0..3 {
            let q = random_vars(&bounds, &mut rng);
            let (psi, jac) = psi_and_jacobian(world, &q.values);
            let direct = q.psi(world);
            assert!((0..W_DIM).all(|k| (psi[k] - direct[k]).abs() < 1e-12));
            for i in 0..QUERY_DIM {
                let h = 1e-6;
                let mut p = q;
                p.values[i] += h;
                let mut m = q;
                m.values[i] -= h;
                let (pp, pm) = (p.psi(world), m.psi(world));
                for k in 0..W_DIM {
                    let fd = (pp[k] - pm[k]) / (2.0 * h);
                    assert!(
                        (jac[k][i] - fd).abs() < 1e-5 * (1.0 + fd.abs()),
                        "∂ψ{k}/∂q{i}: {} vs {fd}",
                        jac[k][i]
                    );
                }
            }
        }
    }

    #[test]
    fn objective_gradient_matches_finite_differences() {
        for world in [World::paper(), World::road()] {
            objective_gradient_matches_finite_differences_in(&world);
        }
    }

    fn objective_gradient_matches_finite_differences_in(world: &World) {
        let bounds = world.bounds();
        let dim = world.feature_count();
        let mut rng = Stream::new(12, Purpose::Run, 0);
        let samples = Samples {
            w: (0..300)
                .map(|_| std::array::from_fn(|i| if i < dim { 0.4 * rng.normal() } else { 0.0 }))
                .collect(),
            params: Vec::new(),
            acceptance: 1.0,
        };
        let ctx = Context {
            world,
            bounds: &bounds,
            samples: &samples,
            model: UpdateRule::Logistic.into(),
            acquisition: crate::query::Acquisition::Information,
            answers: 1,
        };
        // Three points: in the road world the first breaks a limit (the penalty is exercised).
        for _ in 0..3 {
            let q = random_vars(&bounds, &mut rng);
            objective_gradient_matches_at(&ctx, &q);
        }
    }

    fn objective_gradient_matches_at(ctx: &Context<'_>, q: &QueryVars<f64>) {
        let (_, g) = objective_and_gradient(ctx, &q.values);
        for i in 0..QUERY_DIM {
            let h = 1e-6;
            let mut p = q.values;
            p[i] += h;
            let mut m = q.values;
            m[i] -= h;
            let fd =
                (objective_and_gradient(ctx, &p).0 - objective_and_gradient(ctx, &m).0) / (2.0 * h);
            assert!(
                (g[i] - fd).abs() < 1e-6 * (1.0 + fd.abs()),
                "{i}: {} vs {fd}",
                g[i]
            );
        }
    }
}
