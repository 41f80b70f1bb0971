//! Checking a journal against a recomputation: its structure as [`read_checked`] reads it,
//! then every recorded value that is a function of the header and the answers.

use super::rebuild::{Checked, close, close_all, header_config, read_checked, reference_of};
use super::{Event, Journal, LikertRecord, QueryRecord};
use crate::elicit::Elicitation;
use crate::input_error::InputError;
use crate::likert::LikertPlan;
use crate::reward::{Answer, Weights};

/// Check a journal: its structure as [`read_checked`] reads it (every answer follows the query
/// it answers, indexes are consecutive, an undo names the last answer or rating, ratings are on
/// the 1–7 scale and come after the Likert phase begins, nothing is asked after it, nothing
/// follows `end`, the phase's scenarios, conditions and weights, every item rated before
/// `end`), then every recorded value that is a
/// function of the header and the answers: each query, posterior mean and m, and each Likert
/// item's scenario, condition and weights, replanned from the scenarios the phase recorded.
/// Returns the mismatches (empty: verified; a structural fault is the only one reported) and the
/// number of events checked.
pub fn verify(source: &str, journal: &Journal) -> Result<(Vec<String>, usize), InputError> {
    verify_reading(source, journal).map(|(m, n, _)| (m, n))
}

/// [`verify`], and the journal as [`read_checked`] read it when its structure holds: what
/// `export` exports, so that nothing it counts is something verify rejects.
pub fn verify_reading(
    source: &str,
    journal: &Journal,
) -> Result<(Vec<String>, usize, Option<Checked>), InputError> {
    let cfg = header_config(source, &journal.header)?;
    let checked = match read_checked(source, journal) {
        Ok(c) => c,
        Err(e) => return Ok((vec![e.to_string()], journal.events.len(), None)),
    };
    let mut recompute = Recompute {
        engine: Elicitation::with_reference_and_history(
            cfg.engine.clone(),
            &reference_of(&journal.header),
            &[],
        ),
        w_true: cfg.oracle.w_true,
        likert: None,
        rated: 0,
    };
    let mut mismatches = Vec::new();
    for (line, ev) in &journal.events {
        let at = |m: String| format!("{source}:{line}: {m}");
        if let Err(m) = recompute.enter(ev) {
            mismatches.push(at(m));
            break;
        }
        mismatches.extend(recompute.event(ev, &checked).into_iter().map(at));
    }
    Ok((mismatches, journal.events.len(), Some(checked)))
}

/// The session recomputed from its header, event by event, beside the journal.
struct Recompute {
    /// The posterior, fed the journal's answers and undos.
    engine: Elicitation,
    /// The true weights m is measured against.
    w_true: Weights,
    /// The Likert phase: its items (None before it begins; Some(None) in a journal that
    /// predates recorded scenarios).
    likert: Option<Option<LikertPlan>>,
    /// How many of the phase's items are rated.
    rated: usize,
}

impl Recompute {
    /// Before event `ev`: a query, answer or undo is an error after a Likert phase with recorded
    /// scenarios began; after a format-2 phase, it voids the phase.
    fn enter(&mut self, ev: &Event) -> Result<(), String> {
        let asked = matches!(
            ev,
            Event::Query(_) | Event::Answer { .. } | Event::Undo { .. }
        );
        match &self.likert {
            // A format-2 journal (no recorded scenarios) may go back to the questions after the
            // ratings began (its resume after `f` did); the abandoned ratings are void, as in
            // `rebuild`.
            Some(None) if asked => {
                self.likert = None;
                self.rated = 0;
            }
            Some(Some(_)) if asked => {
                return Err("a query or answer after the Likert phase began".into());
            }
            _ => {}
        }
        Ok(())
    }

    /// Recompute event `ev`: where its recorded values differ (unprefixed messages).
    fn event(&mut self, ev: &Event, checked: &Checked) -> Vec<String> {
        match ev {
            Event::Query(rec) => self.query(rec).into_iter().collect(),
            Event::Answer {
                index,
                answer,
                posterior_mean,
                m,
                probability,
                ..
            } => self.answer(*index, *answer, posterior_mean, *m, *probability),
            Event::Undo { index } => match self.engine.undo() {
                None => vec![format!("undo {index}: nothing to undo")],
                Some(_) => Vec::new(),
            },
            // A format-2 journal's resume began its ratings again from the first item.
            Event::Phase {
                phase,
                scenarios: None,
            } if phase == "likert" && self.likert.is_some() => {
                self.rated = 0;
                Vec::new()
            }
            // The items `read_checked` rebuilt from the final posterior, which is this one: no
            // answer follows a phase that records its scenarios.
            Event::Phase { phase, scenarios } if phase == "likert" && self.likert.is_none() => {
                self.likert = Some(scenarios.as_ref().and(checked.likert_plan.clone()));
                Vec::new()
            }
            Event::Likert(rec) => self.rating(rec).into_iter().collect(),
            Event::LikertUndo { .. } => {
                self.rated = self.rated.saturating_sub(1);
                Vec::new()
            }
            Event::Phase { .. } | Event::End { .. } => Vec::new(),
        }
    }

    /// The next query, recomputed: its variables, then ψ and objective, then generator.
    fn query(&mut self, rec: &QueryRecord) -> Option<String> {
        let q = self.engine.next_query();
        if !close_all(&q.vars, &rec.query.vars) {
            Some(format!("query {}: the query variables differ", rec.index))
        } else if !close_all(&q.psi, &rec.query.psi) || !close(q.objective, rec.query.objective) {
            Some(format!("query {}: ψ or objective differs", rec.index))
        } else if q.generator != rec.query.generator {
            Some(format!(
                "query {}: generator `{}`, recomputed `{}`",
                rec.index, rec.query.generator, q.generator
            ))
        } else {
            None
        }
    }

    /// The answer given: the posterior mean, m and the answer's probability after it.
    fn answer(
        &mut self,
        index: usize,
        answer: Answer,
        posterior_mean: &Weights,
        m: Option<f64>,
        probability: Option<f64>,
    ) -> Vec<String> {
        let engine = &mut self.engine;
        let expected = engine
            .pending()
            .cloned()
            .map(|q| engine.expect(&q).probability(answer));
        engine.answer(answer);
        let mean = engine.samples().mean();
        let mut mismatches = Vec::new();
        if !close_all(&mean, posterior_mean) {
            mismatches.push(format!("answer {index}: the posterior mean differs"));
        }
        if let Some(m) = m
            && !close(engine.alignment(&self.w_true), m)
        {
            mismatches.push(format!("answer {index}: m differs"));
        }
        if let (Some(p), Some(e)) = (probability, expected)
            && !close(p, e)
        {
            mismatches.push(format!("answer {index}: the probability differs"));
        }
        mismatches
    }

    /// A Likert rating, checked against the phase's item in its place when the phase's items
    /// are known.
    fn rating(&mut self, rec: &LikertRecord) -> Option<String> {
        let rated = self.rated;
        self.rated += 1;
        let Some(Some(plan)) = &self.likert else {
            return None;
        };
        match plan.items.get(rated) {
            Some(item) => item.check_record(rated, rec),
            None => Err(format!(
                "Likert rating {} for {} items",
                rated + 1,
                plan.items.len()
            )),
        }
        .err()
    }
}
