//! The non-active baseline (Sec. VI, "Conditions"): a uniformly random scenario, with A and B each
//! optimal for its own posterior sample (the prior's before the first answer); no acquisition is
//! optimised.

use super::synthesis::{FirstWeights, initial_query};
use super::{Context, Query, QueryGenerator, SynthesisConfig};
use crate::rng::Stream;

pub struct NonActive {
    cfg: SynthesisConfig,
}

impl NonActive {
    pub fn new(cfg: SynthesisConfig) -> Self {
        NonActive { cfg }
    }
}

impl QueryGenerator for NonActive {
    fn name(&self) -> &'static str {
        "non-active"
    }

    fn generate(&mut self, ctx: &Context<'_>, rng: &mut Stream) -> Query {
        // Before the first answer, A and B are planned for prior samples (the original's
        // `gen(samples, dumb=True)` is given the prior's samples then).
        let vars = initial_query(ctx, &self.cfg, FirstWeights::PriorSample, rng);
        let psi = vars.psi(ctx.world);
        let objective = ctx.value(&psi);
        Query::new(ctx.world, &vars, objective, self.name())
    }
}
