//! Rebuilding a session from its journal, and checking a journal against a recomputation.

use super::{Event, Header, Journal};
use crate::config::{Config, ValidConfig};
use crate::elicit::Elicitation;
use crate::input_error::InputError;
use crate::query::Query;
use crate::reward::{Answer, Comparison, Weights};

/// What the events of a journal amount to.
#[derive(Clone, Debug, PartialEq)]
pub struct Rebuilt {
    /// The answered queries, undos applied.
    pub history: Vec<(Query, Answer)>,
    /// A query shown but not answered at the end, if any.
    pub pending: Option<Query>,
    /// Likert ratings given.
    pub likert: Vec<super::LikertRecord>,
    /// True if an `end` event closes the journal.
    pub ended: bool,
}

/// The checked config of a journal's header.
pub fn header_config(source: &str, header: &Header) -> Result<ValidConfig, InputError> {
    let mut cfg: Config = header.config.clone();
    cfg.upgrade_from_format(header.format);
    cfg.oracle.seed = header.seed;
    cfg.validate(source, "")
        .map_err(|e| InputError::new(source, format!("header config: {e}")).at_line(1))
}

/// Every comparison a session's posterior holds: its reference, then its answers (what
/// `drivepref run --prior` starts from).
pub fn comparisons_of(header: &Header, rebuilt: &Rebuilt) -> Vec<Comparison> {
    let mut all = reference_of(header);
    all.extend(rebuilt.history.iter().map(|(q, answer)| Comparison {
        psi: q.psi,
        answer: *answer,
    }));
    all
}

/// The reference comparisons a session started from.
pub fn reference_of(header: &Header) -> Vec<Comparison> {
    header
        .reference
        .iter()
        .map(|(psi, answer)| Comparison {
            psi: *psi,
            answer: *answer,
        })
        .collect()
}

/// Fold the events into history; inconsistent sequences are errors naming the line.
pub fn rebuild(source: &str, journal: &Journal) -> Result<Rebuilt, InputError> {
    let mut r = Rebuilt {
        history: Vec::new(),
        pending: None,
        likert: Vec::new(),
        ended: false,
    };
    for (line, ev) in &journal.events {
        let err = |m: String| InputError::new(source, m).at_line(*line);
        match ev {
            Event::Query(q) => {
                if q.index != r.history.len() + 1 {
                    return Err(err(format!(
                        "query {} shown after {} answers",
                        q.index,
                        r.history.len()
                    )));
                }
                r.pending = Some(q.query.clone());
            }
            Event::Answer { index, answer, .. } => {
                let q = r
                    .pending
                    .take()
                    .ok_or_else(|| err("an answer without a shown query".into()))?;
                if *index != r.history.len() + 1 {
                    return Err(err(format!(
                        "answer {index} after {} answers",
                        r.history.len()
                    )));
                }
                r.history.push((q, *answer));
            }
            Event::Undo { index } => {
                if *index != r.history.len() || r.history.is_empty() {
                    return Err(err(format!(
                        "undo of answer {index} with {} given",
                        r.history.len()
                    )));
                }
                r.history.pop();
                r.pending = None;
            }
            Event::Likert(l) => r.likert.push(l.clone()),
            Event::Phase { .. } => {}
            Event::End { .. } => r.ended = true,
        }
    }
    Ok(r)
}

/// Relative closeness of two recorded numbers (JSON round-trips f64 exactly; the tolerance
/// only forgives a different libm).
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()))
}

fn close_all(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| close(*x, *y))
}

/// Recompute every query and posterior from the header's seed and the recorded answers.
/// Returns the mismatches (empty: verified) and the number of events checked.
pub fn verify(source: &str, journal: &Journal) -> Result<(Vec<String>, usize), InputError> {
    let cfg = header_config(source, &journal.header)?;
    let w_true: Weights = cfg.oracle.w_true;
    let mut engine = Elicitation::with_reference_and_history(
        cfg.engine.clone(),
        &reference_of(&journal.header),
        &[],
    );
    let mut mismatches = Vec::new();
    for (line, ev) in &journal.events {
        let at = |m: String| format!("{source}:{line}: {m}");
        match ev {
            Event::Query(rec) => {
                let q = engine.next_query();
                if !close_all(&q.vars, &rec.query.vars) {
                    mismatches.push(at(format!(
                        "query {}: the query variables differ",
                        rec.index
                    )));
                } else if !close_all(&q.psi, &rec.query.psi)
                    || !close(q.objective, rec.query.objective)
                {
                    mismatches.push(at(format!("query {}: ψ or objective differs", rec.index)));
                }
            }
            Event::Answer {
                index,
                answer,
                posterior_mean,
                m,
                ..
            } => {
                engine.answer(*answer);
                let mean = engine.samples().mean();
                if !close_all(&mean, posterior_mean) {
                    mismatches.push(at(format!("answer {index}: the posterior mean differs")));
                }
                if let Some(m) = m
                    && !close(engine.alignment(&w_true), *m)
                {
                    mismatches.push(at(format!("answer {index}: m differs")));
                }
            }
            Event::Undo { index } => {
                if engine.undo().is_none() {
                    mismatches.push(at(format!("undo {index}: nothing to undo")));
                }
            }
            Event::Likert(_) | Event::Phase { .. } | Event::End { .. } => {}
        }
    }
    Ok((mismatches, journal.events.len()))
}
