//! The non-active baseline (Sec. VI, "Conditions"): a uniformly random scenario, with A and B each
//! optimal for its own posterior sample; no acquisition is optimised.

use super::synthesis::initial_query;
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
        let vars = initial_query(ctx, &self.cfg, rng);
        let psi = vars.psi(ctx.world);
        let objective = ctx.score(&psi).0;
        Query::new(ctx.world, &vars, objective, self.name())
    }
}
