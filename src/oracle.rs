//! A simulated user driving the learning loop: the paper's simulation experiment, one run.

use crate::elicit::Elicitation;
use crate::query::Query;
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
    pub psi: Weights,
    /// Milliseconds for this query: posterior sampling plus generation.
    pub ms: f64,
    /// The generator's objective value (its acquisition function) for this query.
    pub objective: f64,
    /// The expected information of this query before it was answered, in bits.
    pub information_bits: f64,
    /// The posterior predictive probability of the answer given, before it was added.
    pub answer_probability: f64,
}

/// The figures of a whole run.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Summary {
    pub method: String,
    pub queries: usize,
    /// m after the last answer.
    pub m: f64,
    pub median_ms: f64,
    pub p95_ms: f64,
}

/// Ask `teacher` until `engine` holds `queries` answers. Each query and answer is recorded in
/// `log` (flushed) before `on_step` reports it. `already_shown` is a query the log holds unanswered
/// (a resumed session): when the engine regenerates it, it is not recorded twice.
///
/// `on_step` may return `ControlFlow::Break` to stop early (Ctrl-C in an experiment); the run
/// then ends without an `end` event, as an interrupted session does, and the summary covers the
/// answers given.
pub fn run(
    engine: &mut Elicitation,
    teacher: &Teacher,
    w_true: &Weights,
    queries: usize,
    log: &mut dyn SessionLog,
    already_shown: Option<&Query>,
    mut on_step: impl FnMut(&StepReport, &Elicitation) -> ControlFlow<()>,
) -> io::Result<Summary> {
    let mut times = Vec::with_capacity(queries);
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
        let report = StepReport {
            query: k + 1,
            m,
            answer,
            psi: query.psi,
            ms: timing.total_ms(),
            objective: query.objective,
            information_bits,
            answer_probability,
        };
        if on_step(&report, engine).is_break() {
            return Ok(summarize(engine, w_true, &times));
        }
    }
    log.record(&Event::End {
        answers: engine.answers(),
    })?;
    Ok(summarize(engine, w_true, &times))
}

fn summarize(engine: &Elicitation, w_true: &Weights, times: &[f64]) -> Summary {
    Summary {
        method: engine.config().method.name().to_string(),
        queries: engine.answers(),
        m: engine.alignment(w_true),
        median_ms: median(times),
        p95_ms: quantile(times, 0.95),
    }
}
