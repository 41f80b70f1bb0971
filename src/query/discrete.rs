//! The non-synthesis baseline (Sec. VI): the best, by the same acquisition, of a fixed set
//! of random query pairs drawn once per run (original method 6, `sampled_traj_alt`, 50 pairs);
//! in the road world, each drawn until it meets the world's limits.

use super::{Context, Query, QueryGenerator, SynthesisConfig, random_query};
use crate::reward::Weights;
use crate::rng::{Purpose, Stream};
use crate::world::{Bounds, QueryVars, World};

pub struct NonSynthesis {
    candidates: Vec<(QueryVars<f64>, Weights)>,
}

impl NonSynthesis {
    /// Draw the candidate set from the run's seed.
    pub fn new(cfg: &SynthesisConfig, world: &World, bounds: &Bounds, seed: u64) -> Self {
        let mut rng = Stream::new(seed, Purpose::Run, 0);
        let candidates = (0..cfg.candidates.max(1))
            .map(|_| {
                let v = random_query(world, bounds, &mut rng, true);
                let psi = v.psi(world);
                (v, psi)
            })
            .collect();
        NonSynthesis { candidates }
    }
}

impl QueryGenerator for NonSynthesis {
    fn name(&self) -> &'static str {
        "non-synthesis"
    }

    fn generate(&mut self, ctx: &Context<'_>, _rng: &mut Stream) -> Query {
        let mut best = (0, f64::NEG_INFINITY);
        for (i, (_, psi)) in self.candidates.iter().enumerate() {
            let v = ctx.score(psi).0;
            if v > best.1 {
                best = (i, v);
            }
        }
        Query::new(ctx.world, &self.candidates[best.0].0, best.1, self.name())
    }
}
