//! A simulated user driving the learning loop: the paper's simulation experiment, one run.

use crate::elicit::Elicitation;
use crate::query::Query;
use crate::relative::{RelativeReference, RelativeReward};
use crate::reward::{Answer, Weights};
use crate::rng::{Purpose, Stream};
use crate::session::{Event, SessionLog};
use crate::stats::{median, quantile};
use crate::teacher::Teacher;
use serde::Serialize;
use std::io;
use std::ops::ControlFlow;

/// What happened at one query.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct StepReport {
    /// 1-based query number.
    pub query: usize,
    /// m (eq. 18) after this answer.
    pub m: f64,
    pub answer: Answer,
    /// ψ of the query (clipped).
    #[serde(with = "crate::reward::wire")]
    pub psi: Weights,
    /// Milliseconds for this query: posterior sampling plus generation.
    pub ms: f64,
    /// The generator's objective value (its acquisition function) for this query.
    pub objective: f64,
    /// The expected information of this query before it was answered, in bits.
    pub information_bits: f64,
    /// The posterior predictive probability of the answer given, before it was added.
    pub answer_probability: f64,
    /// Relative reward of the posterior mean after this answer, every
    /// [`RELATIVE_EVERY`] queries and at the last (when the run measures it).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub relative_reward: Option<RelativeReward>,
}

/// Relative reward is measured after every this many answers, and after the last.
pub const RELATIVE_EVERY: usize = 10;

/// When a run measures relative reward: every [`RELATIVE_EVERY`] answers, after the last, and
/// after each answer count in `also_at` (an experiment's checkpoints).
#[derive(Clone, Copy, Debug)]
pub struct RelativeSchedule<'a> {
    pub reference: &'a RelativeReference,
    pub also_at: &'a [usize],
}

impl RelativeSchedule<'_> {
    fn due(&self, answers: usize, last: usize) -> bool {
        answers.is_multiple_of(RELATIVE_EVERY) || answers == last || self.also_at.contains(&answers)
    }
}

/// The figures of a whole run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    pub method: String,
    pub queries: usize,
    /// m after the last answer.
    pub m: f64,
    /// Mean and minimum over the scenarios of the relative reward after the last answer.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub relative_reward: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub relative_reward_min: Option<f64>,
    pub median_ms: f64,
    pub p95_ms: f64,
}

/// Ask `teacher` until `engine` holds `queries` answers. Each query and answer is recorded in
/// `log` (flushed) before `on_step` reports it. `already_shown` is a query the log holds unanswered
/// (a resumed session): when the engine regenerates it, it is not recorded twice.
///
/// `on_step` may return `ControlFlow::Break` to stop early (Ctrl-C in an experiment); the run
/// then ends without an `end` event, as an interrupted session does, and the summary covers the
/// answers given. With `relative`, the relative reward of the posterior mean is measured every
/// [`RELATIVE_EVERY`] answers and after the last.
#[allow(clippy::too_many_arguments)]
pub fn run(
    engine: &mut Elicitation,
    teacher: &Teacher,
    w_true: &Weights,
    queries: usize,
    log: &mut dyn SessionLog,
    already_shown: Option<&Query>,
    relative: Option<RelativeSchedule<'_>>,
    mut on_step: impl FnMut(&StepReport, &Elicitation) -> ControlFlow<()>,
) -> io::Result<Summary> {
    let mut times = Vec::with_capacity(queries);
    let mut last_relative: Option<RelativeReward> = None;
    let seed = engine.config().seed;
    let mut already_shown = already_shown.cloned();
    while engine.answers() < queries {
        let k = engine.answers();
        let query = engine.next_query().clone();
        let timing = engine.timing();
        log.record_shown(k + 1, &query, timing, &mut already_shown)?;
        let mut rng = Stream::new(seed, Purpose::Teacher, k as u64);
        let answer = teacher.answer(&engine.config().world, w_true, &query, &mut rng);
        let expected = engine.expect(&query);
        let information_bits = expected.information_bits;
        let answer_probability = expected.probability(answer);
        engine.answer(answer);
        let m = engine.alignment(w_true);
        log.record(&Event::Answer {
            index: k + 1,
            answer,
            response_ms: 0.0,
            posterior_mean: engine.samples().mean(),
            m: Some(m),
            probability: Some(answer_probability),
        })?;
        times.push(timing.total_ms());
        let n = k + 1;
        let relative_reward = relative
            .filter(|r| r.due(n, queries))
            .map(|r| r.reference.score(&engine.samples().mean()));
        if relative_reward.is_some() {
            last_relative.clone_from(&relative_reward);
        }
        let report = StepReport {
            query: k + 1,
            m,
            answer,
            psi: query.psi,
            ms: timing.total_ms(),
            objective: query.objective,
            information_bits,
            answer_probability,
            relative_reward,
        };
        if on_step(&report, engine).is_break() {
            return Ok(summarize(engine, w_true, &times, last_relative));
        }
    }
    log.record(&Event::End {
        answers: engine.answers(),
    })?;
    if last_relative.is_none() {
        // A resumed run that had nothing left to ask: measure the posterior as it stands.
        last_relative = relative.map(|r| r.reference.score(&engine.samples().mean()));
    }
    Ok(summarize(engine, w_true, &times, last_relative))
}

fn summarize(
    engine: &Elicitation,
    w_true: &Weights,
    times: &[f64],
    relative: Option<RelativeReward>,
) -> Summary {
    Summary {
        method: engine.config().method.name().to_string(),
        queries: engine.answers(),
        m: engine.alignment(w_true),
        relative_reward: relative.as_ref().map(|r| r.mean),
        relative_reward_min: relative.as_ref().map(|r| r.min),
        median_ms: median(times),
        p95_ms: quantile(times, 0.95),
    }
}
