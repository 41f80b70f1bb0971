//! Rebuilding a session from its journal, and checking a journal against a recomputation.

use super::{Event, Header, Journal};
use crate::config::{Config, ValidConfig};
use crate::elicit::Elicitation;
use crate::input_error::InputError;
use crate::query::Query;
use crate::reward::{Answer, Comparison, Weights};
use crate::world::scenario::NamedScenario;

/// What the events of a journal amount to.
#[derive(Clone, Debug, PartialEq)]
pub struct Rebuilt {
    /// The answered queries, undos applied.
    pub history: Vec<(Query, Answer)>,
    /// The posterior mean recorded after each answer of `history`.
    pub means: Vec<Weights>,
    /// A query shown but not answered at the end, if any.
    pub pending: Option<Query>,
    /// Likert ratings given, undone ones taken out: the first items', in order.
    pub likert: Vec<super::LikertRecord>,
    /// The Likert phase has begun (its `phase` event is written).
    pub likert_begun: bool,
    /// The scenarios the Likert phase recorded (None: not begun, or an older journal).
    pub likert_scenarios: Option<Vec<NamedScenario>>,
    /// True if an `end` event closes the journal.
    pub ended: bool,
}

/// The checked config of a journal's header.
pub fn header_config(source: &str, header: &Header) -> Result<ValidConfig, InputError> {
    let mut cfg: Config = header.config.clone();
    cfg.upgrade_from_format(header.format);
    cfg.oracle.seed = header.seed;
    let mut valid = cfg
        .validate(source, "")
        .map_err(|e| InputError::new(source, format!("header config: {e}")).at_line(1))?;
    valid.engine.likert_visibility = crate::likert::Visibility::for_format(header.format);
    Ok(valid)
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
        means: Vec::new(),
        pending: None,
        likert: Vec::new(),
        likert_begun: false,
        likert_scenarios: None,
        ended: false,
    };
    for (line, ev) in &journal.events {
        let err = |m: String| InputError::new(source, m).at_line(*line);
        match ev {
            Event::Query(q) => {
                if r.likert_begun && r.likert_scenarios.is_none() {
                    // A format-2 journal: its resume could go back to the questions after `f`
                    // and begin the ratings again; the ratings of the abandoned phase are void.
                    r.likert_begun = false;
                    r.likert.clear();
                }
                if q.index != r.history.len() + 1 {
                    return Err(err(format!(
                        "query {} shown after {} answers",
                        q.index,
                        r.history.len()
                    )));
                }
                r.pending = Some(q.query.clone());
            }
            Event::Answer {
                index,
                answer,
                posterior_mean,
                ..
            } => {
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
                r.means.push(*posterior_mean);
            }
            Event::Undo { index } => {
                if *index != r.history.len() || r.history.is_empty() {
                    return Err(err(format!(
                        "undo of answer {index} with {} given",
                        r.history.len()
                    )));
                }
                r.history.pop();
                r.means.pop();
                r.pending = None;
            }
            Event::Likert(l) => {
                let number = r.likert.len() + 1;
                if !r.likert_begun {
                    return Err(err("a Likert rating before the Likert phase".into()));
                }
                l.check_position(number).map_err(err)?;
                r.likert.push(l.clone());
            }
            Event::LikertUndo { item } => {
                if *item != r.likert.len() || r.likert.is_empty() {
                    return Err(err(format!(
                        "undo of Likert rating {item} with {} given",
                        r.likert.len()
                    )));
                }
                r.likert.pop();
            }
            Event::Phase { phase, scenarios } => {
                if let Some(recorded) = scenarios {
                    for sc in recorded {
                        crate::world::scenario_file::check_scenario(sc).map_err(|m| {
                            err(format!("the Likert phase's scenario `{}`: {m}", sc.name))
                        })?;
                    }
                }
                if phase == "likert" && r.likert_begun && r.likert_scenarios.is_none() {
                    // A format-2 journal's resume began the ratings again from the first item.
                    r.likert.clear();
                }
                if phase == "likert" && !r.likert_begun {
                    r.likert_begun = true;
                    r.likert_scenarios = scenarios.clone();
                }
            }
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

/// Check a journal: its structure (every answer follows the query it answers, indexes are
/// consecutive, an undo names the last answer or rating, ratings are on the 1–7 scale and come
/// after the Likert phase begins, nothing is asked after it), then every recorded value that is a
/// function of the header and the answers: each query, posterior mean and m, and each Likert
/// item's scenario, condition and weights, replanned from the scenarios the phase recorded.
/// Returns the mismatches (empty: verified; a structural fault is the only one reported) and the
/// number of events checked.
pub fn verify(source: &str, journal: &Journal) -> Result<(Vec<String>, usize), InputError> {
    let cfg = header_config(source, &journal.header)?;
    if let Err(e) = rebuild(source, journal) {
        return Ok((vec![e.to_string()], journal.events.len()));
    }
    let w_true: Weights = cfg.oracle.w_true;
    let mut engine = Elicitation::with_reference_and_history(
        cfg.engine.clone(),
        &reference_of(&journal.header),
        &[],
    );
    let mut mismatches = Vec::new();
    // The Likert phase: its items (None before it begins, or in a journal that predates
    // recorded scenarios) and how many of them are rated.
    let mut likert: Option<Option<crate::likert::LikertPlan>> = None;
    let mut rated = 0usize;
    for (line, ev) in &journal.events {
        let at = |m: String| format!("{source}:{line}: {m}");
        let asked = matches!(
            ev,
            Event::Query(_) | Event::Answer { .. } | Event::Undo { .. }
        );
        match &likert {
            // A format-2 journal (no recorded scenarios) may go back to the questions after the
            // ratings began (its resume after `f` did); the abandoned ratings are void, as in
            // `rebuild`.
            Some(None) if asked => {
                likert = None;
                rated = 0;
            }
            Some(Some(_)) if asked => {
                mismatches.push(at("a query or answer after the Likert phase began".into()));
                break;
            }
            _ => {}
        }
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
                } else if q.generator != rec.query.generator {
                    mismatches.push(at(format!(
                        "query {}: generator `{}`, recomputed `{}`",
                        rec.index, rec.query.generator, q.generator
                    )));
                }
            }
            Event::Answer {
                index,
                answer,
                posterior_mean,
                m,
                probability,
                ..
            } => {
                let expected = engine
                    .pending()
                    .cloned()
                    .map(|q| engine.expect(&q).probability(*answer));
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
                if let (Some(p), Some(e)) = (probability, expected)
                    && !close(*p, e)
                {
                    mismatches.push(at(format!("answer {index}: the probability differs")));
                }
            }
            Event::Undo { index } => {
                if engine.undo().is_none() {
                    mismatches.push(at(format!("undo {index}: nothing to undo")));
                }
            }
            // A format-2 journal's resume began its ratings again from the first item.
            Event::Phase {
                phase,
                scenarios: None,
            } if phase == "likert" && likert.is_some() => {
                rated = 0;
            }
            Event::Phase { phase, scenarios } if phase == "likert" && likert.is_none() => {
                likert = Some(scenarios.as_ref().map(|sc| {
                    let c = engine.config();
                    crate::likert::build_items(
                        &c.world,
                        &c.bounds,
                        sc,
                        &engine.samples().mean(),
                        c.seed,
                        &c.synthesis.planner,
                        c.likert_visibility,
                    )
                }));
            }
            Event::Likert(rec) => {
                if let Some(Some(plan)) = &likert {
                    let checked = match plan.items.get(rated) {
                        Some(item) => item.check_record(rated, rec),
                        None => Err(format!(
                            "Likert rating {} for {} items",
                            rated + 1,
                            plan.items.len()
                        )),
                    };
                    if let Err(e) = checked {
                        mismatches.push(at(e));
                    }
                }
                rated += 1;
            }
            Event::LikertUndo { .. } => rated = rated.saturating_sub(1),
            Event::Phase { .. } | Event::End { .. } => {}
        }
    }
    Ok((mismatches, journal.events.len()))
}
