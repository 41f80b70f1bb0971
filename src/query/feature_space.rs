//! The paper's thought experiment (Sec. VI, Fig. 4 right): "abstract queries that a simulation
//! could answer, consisting of only a feature difference φ as opposed to two feasible real
//! trajectories". Each method keeps its idea but chooses a unit-norm ψ directly (original
//! methods 2, 3 and 5: `active_phi`, `random_phi`, `sampled_phi_alt`).
//!
//! Departure: the original's φ-space methods score with its average-case objective; here they
//! share the acquisition of their trajectory counterparts (with `--preset paper`, the
//! worst-case volume removal of eq. 9), so the two panels of Fig. 4 differ only in the query
//! space.

use super::{Context, Query, QueryGenerator, SynthesisConfig};
use crate::optim::maximize_in_box;
use crate::reward::{Weights, norm};
use crate::rng::{Purpose, Stream};

/// A query that is only a feature difference: it has no query variables.
fn abstract_query(psi: Weights, objective: f64, generator: &str) -> Query {
    Query {
        vars: Vec::new(),
        psi,
        objective,
        generator: generator.to_string(),
    }
}

/// A uniformly random unit vector in R^dim (zero-padded).
pub fn random_unit(rng: &mut Stream, dim: usize) -> Weights {
    loop {
        let z: Weights = std::array::from_fn(|i| if i < dim { rng.normal() } else { 0.0 });
        let n = norm(&z);
        if n > 1e-12 {
            return z.map(|x| x / n);
        }
    }
}

fn unit(z: &[f64]) -> (Weights, f64) {
    let padded: Weights = std::array::from_fn(|i| z.get(i).copied().unwrap_or(0.0));
    let n = norm(&padded).max(1e-12);
    (padded.map(|x| x / n), n)
}

/// Active synthesis in feature space: maximise the acquisition over unit ψ, by L-BFGS on
/// ψ = z/‖z‖ from a random start, with the exact gradient (I − ψψᵀ)·∇ψ/‖z‖.
pub struct ActiveFeatures {
    cfg: SynthesisConfig,
}

impl ActiveFeatures {
    pub fn new(cfg: SynthesisConfig) -> Self {
        ActiveFeatures { cfg }
    }
}

impl QueryGenerator for ActiveFeatures {
    fn name(&self) -> &'static str {
        "active-phi"
    }

    fn generate(&mut self, ctx: &Context<'_>, rng: &mut Stream) -> Query {
        let dim = ctx.world.feature_count();
        let f = |z: &[f64]| {
            let (psi, n) = unit(z);
            let (v, g) = ctx.score(&psi);
            let along = crate::reward::dot(&g, &psi);
            let grad = (0..dim).map(|i| (g[i] - along * psi[i]) / n).collect();
            (v, grad)
        };
        let (lo, hi) = (vec![-2.0; dim], vec![2.0; dim]);
        let mut best: Option<(Weights, f64)> = None;
        for _ in 0..=self.cfg.restarts {
            let start = random_unit(rng, dim)[..dim].to_vec();
            let r = maximize_in_box(&f, &start, &lo, &hi, &self.cfg.optimizer);
            if best.as_ref().is_none_or(|(_, b)| r.value > *b) {
                best = Some((unit(&r.x).0, r.value));
            }
        }
        let (psi, v) = best.unwrap_or_else(|| (random_unit(rng, dim), 0.0));
        abstract_query(psi, v, self.name())
    }
}

/// The non-active baseline in feature space: a random unit ψ.
pub struct RandomFeatures;

impl QueryGenerator for RandomFeatures {
    fn name(&self) -> &'static str {
        "non-active-phi"
    }

    fn generate(&mut self, ctx: &Context<'_>, rng: &mut Stream) -> Query {
        let psi = random_unit(rng, ctx.world.feature_count());
        let v = ctx.value(&psi);
        abstract_query(psi, v, self.name())
    }
}

/// The non-synthesis baseline in feature space: the best of a fixed set of random unit ψ,
/// drawn once per run.
pub struct DiscreteFeatures {
    candidates: Vec<Weights>,
}

impl DiscreteFeatures {
    pub fn new(cfg: &SynthesisConfig, seed: u64, dim: usize) -> Self {
        let mut rng = Stream::new(seed, Purpose::Run, 1);
        DiscreteFeatures {
            candidates: (0..cfg.candidates.max(1))
                .map(|_| random_unit(&mut rng, dim))
                .collect(),
        }
    }
}

impl QueryGenerator for DiscreteFeatures {
    fn name(&self) -> &'static str {
        "non-synthesis-phi"
    }

    fn generate(&mut self, ctx: &Context<'_>, _rng: &mut Stream) -> Query {
        let mut best = (self.candidates[0], f64::NEG_INFINITY);
        for psi in &self.candidates {
            let v = ctx.score(psi).0;
            if v > best.1 {
                best = (*psi, v);
            }
        }
        abstract_query(best.0, best.1, self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reward::{Samples, UpdateRule};
    use crate::world::{Bounds, World};

    fn samples() -> Samples {
        let mut rng = Stream::new(3, Purpose::Run, 0);
        Samples {
            w: (0..400)
                .map(|_| {
                    std::array::from_fn(|i| match i {
                        0 => 0.8 * rng.normal(),
                        1..5 => 0.1 * rng.normal(),
                        _ => 0.0,
                    })
                })
                .collect(),
            params: Vec::new(),
            acceptance: 1.0,
        }
    }

    #[test]
    fn queries_are_unit_and_active_beats_random() {
        let (world, bounds, s) = (World::default(), Bounds::default(), samples());
        let ctx = Context {
            world: &world,
            bounds: &bounds,
            samples: &s,
            model: UpdateRule::Hinge.into(),
            acquisition: crate::query::Acquisition::Volume,
            answers: 1,
        };
        let mut rng = Stream::new(4, Purpose::Query, 0);
        let cfg = SynthesisConfig::default();
        let active = ActiveFeatures::new(cfg).generate(&ctx, &mut rng);
        let random = RandomFeatures.generate(&ctx, &mut rng);
        let discrete = DiscreteFeatures::new(&cfg, 1, 5).generate(&ctx, &mut rng);
        for q in [&active, &random, &discrete] {
            assert!((norm(&q.psi) - 1.0).abs() < 1e-9, "{q:?}");
            assert!(q.vars.is_empty());
        }
        assert!(active.objective > random.objective, "{active:?} {random:?}");
        assert!(active.objective >= discrete.objective - 1e-9);
    }
}
