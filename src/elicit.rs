//! The learning loop of Alg. 1 as a value you step: sample, generate a query, take an answer,
//! update. Every face (TUI, headless oracle, replay, experiments) drives this one loop.
//!
//! ```
//! use drivepref::elicit::{Elicitation, EngineConfig};
//! use drivepref::reward::Answer;
//! // The paper's method in the paper's world: ask, answer, and the posterior moves.
//! let mut engine = Elicitation::new(EngineConfig::paper());
//! let query = engine.next_query().clone();
//! assert!(query.query_vars().is_some());
//! engine.answer(Answer::A);
//! assert_eq!(engine.answers(), 1);
//! assert!(engine.undo().is_some());
//! assert_eq!(engine.answers(), 0);
//! ```

use crate::plot_frame::Visibility;
use crate::query::{
    Context, Method, Query, QueryGenerator, QuerySpace, SynthesisConfig, make_generator,
};
use crate::reward::{
    AdaptiveMetropolis, Answer, AnswerModel, Comparison, Posterior, SamplerConfig, Samples,
    Weights, alignment,
};
use crate::rng::{Purpose, Stream};
use crate::world::{Bounds, World};
use std::time::Instant;

/// Everything the engine needs to know, already checked.
#[derive(Clone, Debug, PartialEq)]
pub struct EngineConfig {
    pub world: World,
    pub bounds: Bounds,
    /// How answers are modelled (the update rule, β, δ, lapse).
    pub model: AnswerModel,
    pub sampler: SamplerConfig,
    pub synthesis: SynthesisConfig,
    pub method: Method,
    /// Trajectory pairs (always, outside the experiment's `--abstract` thought experiment).
    pub space: QuerySpace,
    pub seed: u64,
    /// When a Likert perturbation counts as looking different (the journal's format decides
    /// for a recorded session: `session::rebuild::header_config`).
    pub likert_visibility: Visibility,
}

impl Default for EngineConfig {
    /// The compiled-in defaults of `config.toml` (drivepref's measured best), from each
    /// section's defaults. They are not user input; a test checks that they are what
    /// `config::Config::default()` validates to.
    fn default() -> Self {
        use crate::query::settings::SynthesisSection;
        use crate::reward::settings::PosteriorSection;
        use crate::world::settings::WorldSection;
        let world = WorldSection::default().check();
        let posterior = PosteriorSection::default().check();
        let (Ok(world), Ok(posterior)) = (world, posterior) else {
            unreachable!("the compiled-in defaults are valid (tested)")
        };
        let Ok(synthesis) = SynthesisSection::default().check(posterior.model.rule) else {
            unreachable!("the compiled-in defaults are valid (tested)")
        };
        EngineConfig {
            bounds: world.bounds(),
            world,
            model: posterior.model,
            sampler: posterior.sampler,
            synthesis,
            method: Method::Plausible,
            space: QuerySpace::Trajectories,
            seed: crate::rng::DEFAULT_SEED,
            likert_visibility: Visibility::default(),
        }
    }
}

impl EngineConfig {
    /// The paper's method with the original code's settings, in engine terms; a test checks that
    /// `--preset paper` yields exactly this.
    pub fn paper() -> Self {
        EngineConfig {
            world: World::default(),
            bounds: Bounds::default(),
            model: AnswerModel::PAPER,
            sampler: SamplerConfig::default(),
            synthesis: SynthesisConfig::default(),
            method: Method::Active,
            space: QuerySpace::Trajectories,
            seed: crate::rng::DEFAULT_SEED,
            likert_visibility: Visibility::default(),
        }
    }
}

/// How long the last steps took, in milliseconds.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Timing {
    /// Posterior sampling after the last answer (or of the prior).
    pub sample_ms: f64,
    /// Generation of the current query.
    pub generate_ms: f64,
}

impl Timing {
    /// Time per query: sampling plus generation.
    pub fn total_ms(&self) -> f64 {
        self.sample_ms + self.generate_ms
    }
}

/// What the posterior expects of a query.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Expectation {
    /// The expected information of its answer, in bits.
    pub information_bits: f64,
    /// The posterior predictive P(A), P(B), P(about equal).
    pub predictive: [f64; 3],
}

impl Expectation {
    /// The posterior predictive probability of `answer`; a skip is certain (1).
    pub fn probability(&self, answer: Answer) -> f64 {
        match answer {
            Answer::A => self.predictive[0],
            Answer::B => self.predictive[1],
            Answer::Equal => self.predictive[2],
            Answer::Skip => 1.0,
        }
    }
}

/// One elicitation: the posterior, its current samples, and the query on screen.
pub struct Elicitation {
    config: EngineConfig,
    sampler: AdaptiveMetropolis,
    generator: Box<dyn QueryGenerator>,
    posterior: Posterior,
    samples: Samples,
    asked: Vec<Query>,
    /// Comparisons taken from a reference session (the paper's jump start); never undone.
    reference: usize,
    pending: Option<Query>,
    timing: Timing,
}

impl Elicitation {
    /// A fresh elicitation: the prior and its samples.
    pub fn new(config: EngineConfig) -> Self {
        let mut e = Elicitation::new_unsampled(config);
        e.resample();
        e
    }

    /// Rebuild from recorded answers (resume, replay): each (query, answer)
    /// is added without re-synthesis; the samples are those of the last posterior.
    pub fn with_history(config: EngineConfig, history: &[(Query, Answer)]) -> Self {
        Elicitation::with_reference_and_history(config, &[], history)
    }

    /// Start from a reference posterior (the answers of another session, Sec. VII-A: "we
    /// jumpstart the weights w with a reference starting distribution"), then `history`.
    pub fn with_reference_and_history(
        config: EngineConfig,
        reference: &[Comparison],
        history: &[(Query, Answer)],
    ) -> Self {
        let mut e = Elicitation::new_unsampled(config);
        for c in reference {
            e.posterior.add(*c);
        }
        e.reference = reference.len();
        for (q, a) in history {
            e.posterior.add(Comparison {
                psi: q.psi,
                answer: *a,
            });
            e.asked.push(q.clone());
        }
        e.resample();
        e
    }

    fn new_unsampled(config: EngineConfig) -> Self {
        let generator = make_generator(
            config.method,
            config.space,
            &config.synthesis,
            &config.world,
            &config.bounds,
            config.seed,
        );
        Elicitation {
            sampler: AdaptiveMetropolis::new(config.sampler),
            posterior: Posterior::prior(config.model, config.world.feature_count())
                .with_signs(config.world.prior_signs()),
            config,
            generator,
            samples: Samples {
                w: Vec::new(),
                params: Vec::new(),
                acceptance: 0.0,
            },
            asked: Vec::new(),
            reference: 0,
            pending: None,
            timing: Timing::default(),
        }
    }

    /// Draw the samples of the current posterior (Alg. 1, line 5). The draws depend only on the
    /// seed and the number of answers.
    fn resample(&mut self) {
        let t = Instant::now();
        let mut rng = Stream::new(
            self.config.seed,
            Purpose::Sampler,
            self.posterior.len() as u64,
        );
        self.samples = self.sampler.sample(&self.posterior, &mut rng);
        self.timing.sample_ms = t.elapsed().as_secs_f64() * 1e3;
    }

    fn generate(&mut self) -> Query {
        let t = Instant::now();
        let ctx = Context {
            world: &self.config.world,
            bounds: &self.config.bounds,
            samples: &self.samples,
            model: self.config.model,
            acquisition: self.config.synthesis.acquisition,
            answers: self.posterior.len(),
        };
        let mut rng = Stream::new(
            self.config.seed,
            Purpose::Query,
            self.posterior.len() as u64,
        );
        let q = self.generator.generate(&ctx, &mut rng);
        self.timing.generate_ms = t.elapsed().as_secs_f64() * 1e3;
        q
    }

    /// The query to show now (Alg. 1, line 6), generated on first call after each answer. The
    /// draws depend only on the seed and the number of answers.
    pub fn next_query(&mut self) -> &Query {
        let q = match self.pending.take() {
            Some(q) => q,
            None => self.generate(),
        };
        self.pending.insert(q)
    }

    /// The query shown, if one has been generated and not yet answered.
    pub fn pending(&self) -> Option<&Query> {
        self.pending.as_ref()
    }

    /// Answer the pending query (Alg. 1, lines 7–10) and resample. Generates the query first
    /// if none is pending.
    pub fn answer(&mut self, answer: Answer) {
        let q = match self.pending.take() {
            Some(q) => q,
            None => self.generate(),
        };
        self.posterior.add(Comparison { psi: q.psi, answer });
        self.asked.push(q);
        self.resample();
    }

    /// Take back the last answer; the posterior and samples are recomputed, and the undone query
    /// becomes the next one again (it is regenerated identically).
    pub fn undo(&mut self) -> Option<(Query, Answer)> {
        if self.asked.is_empty() {
            return None;
        }
        let c = self.posterior.pop()?;
        let q = self.asked.pop()?;
        self.pending = None;
        self.resample();
        Some((q, c.answer))
    }

    pub fn samples(&self) -> &Samples {
        &self.samples
    }

    pub fn posterior(&self) -> &Posterior {
        &self.posterior
    }

    /// The answered queries, in order, with their answers.
    pub fn history(&self) -> impl Iterator<Item = (&Query, Answer)> {
        self.asked.iter().zip(
            self.posterior.comparisons()[self.reference..]
                .iter()
                .map(|c| c.answer),
        )
    }

    /// Number of answers given in this session (reference answers not counted).
    pub fn answers(&self) -> usize {
        self.asked.len()
    }

    pub fn timing(&self) -> Timing {
        self.timing
    }

    pub fn config(&self) -> &EngineConfig {
        &self.config
    }

    /// What the current samples expect of `query` (before it is answered): the stopping advice
    /// and the probability of each answer.
    pub fn expect(&self, query: &Query) -> Expectation {
        let (information_bits, predictive) =
            crate::query::expectation(&self.samples, &self.config.model, &query.psi);
        Expectation {
            information_bits,
            predictive,
        }
    }

    /// m (eq. 18) of the current samples against `w_true`.
    pub fn alignment(&self, w_true: &Weights) -> f64 {
        alignment(&self.samples.w, w_true)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_validate_and_the_paper_preset_is_paper() {
        let cfg = crate::config::Config::default()
            .validate("defaults", "")
            .expect("the compiled-in defaults are valid");
        assert_eq!(EngineConfig::default(), cfg.engine);
        let mut paper = crate::config::Config::default();
        paper.apply_preset("paper").expect("preset");
        let paper = paper.validate("defaults", "").expect("valid");
        assert_eq!(paper.engine, EngineConfig::paper());
    }

    /// The road world's prior knows seven signs (format 7), five without `shape_signs`; every
    /// posterior sample keeps them after answers that pull against them (a teacher who likes
    /// stopping and top speed both, straddling lane lines).
    #[test]
    fn the_posterior_keeps_the_prior_signs() {
        let road = crate::world::World::road();
        let seven = [-1, 1, 0, 1, -1, -1, 0, 0, -1, 1];
        assert_eq!(road.prior_signs()[..10], seven);
        let five = crate::world::World {
            shape_signs: false,
            ..road.clone()
        };
        assert_eq!(
            five.prior_signs()[..10],
            crate::world::road_features::WEIGHT_SIGNS
        );
        for model in [
            crate::world::WorldModel::Paper,
            crate::world::WorldModel::RoadSix,
        ] {
            let w = crate::world::World {
                model,
                ..road.clone()
            };
            assert!(w.prior_signs().iter().all(|&s| s == 0), "{model:?}");
        }
        let contrary =
            crate::reward::normalized(&[0.0, -0.6, 0.0, 0.0, 0.0, 0.8, 0.0, 0.0, 0.0, 0.0])
                .expect("unit");
        let mut e = Elicitation::new(EngineConfig {
            seed: 4,
            ..EngineConfig::default()
        });
        for _ in 0..6 {
            let q = e.next_query().clone();
            let a = if crate::reward::dot(&contrary, &q.psi) >= 0.0 {
                Answer::A
            } else {
                Answer::B
            };
            e.answer(a);
        }
        let signs = road.prior_signs();
        for w in &e.samples().w {
            assert!(crate::reward::allowed_by(&signs, w), "{w:?}");
        }
        let mean = e.samples().mean();
        assert!(mean[1] >= 0.0 && mean[5] <= 0.0, "{mean:?}");
    }

    /// `world.prior_signs` replaces the world's own signs: with road, heading and collision alone
    /// the posterior samples keep those three and leave the rest free (a sample of the wrong sign
    /// for the default's gap ≥ 0 appears), and the prior's draws (the plausible library's) keep
    /// them too.
    #[test]
    fn given_prior_signs_replace_the_worlds_own() {
        let three = [-1, 0, 0, 1, -1, 0, 0, 0, 0, 0];
        let mut cfg = crate::config::Config::default();
        cfg.world.prior_signs = three.to_vec();
        let engine = cfg.validate("test", "").expect("valid").engine;
        assert_eq!(engine.world.prior_signs()[..10], three);
        let mut rng = crate::rng::Stream::new(3, crate::rng::Purpose::Run, 1);
        let draws: Vec<_> = (0..200)
            .map(|_| crate::reward::prior_direction_of(&engine.world, &mut rng))
            .collect();
        let signs = engine.world.prior_signs();
        assert!(draws.iter().all(|w| crate::reward::allowed_by(&signs, w)));
        assert!(draws.iter().any(|w| w[9] < 0.0), "gap free to be negative");
        let e = Elicitation::new(EngineConfig { seed: 4, ..engine });
        for w in &e.samples().w {
            assert!(crate::reward::allowed_by(&signs, w), "{w:?}");
        }
        assert!(e.samples().w.iter().any(|w| w[9] < 0.0 || w[8] > 0.0));
    }
}
