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
    /// The line of each rating of `likert`.
    pub likert_lines: Vec<usize>,
    /// The line of the `end` event, if any.
    pub end_line: Option<usize>,
}

/// The largest magnitude of a recorded Likert weight. A rating's weights are w* (inside the
/// unit ball) or w* plus noise of sd at most 4‖w*‖ (the noise doubled twice): a few units at
/// most. Beyond this bound a weight is not one drivepref wrote, and planning for it (1e308
/// overflows every reward) need not finish.
pub const LIKERT_WEIGHT_MAX: f64 = 1000.0;

/// Whether recorded Likert weights are finite and within [`LIKERT_WEIGHT_MAX`]; else what is
/// wrong. The replay viewer plans only for weights that pass.
pub fn check_likert_weights(w: &Weights) -> Result<(), String> {
    match w
        .iter()
        .find(|x| !(x.is_finite() && x.abs() <= LIKERT_WEIGHT_MAX))
    {
        Some(x) => Err(format!(
            "weight {x} is outside [-{LIKERT_WEIGHT_MAX}, {LIKERT_WEIGHT_MAX}]"
        )),
        None => Ok(()),
    }
}

impl Rebuilt {
    /// The answers of `history`: A, B or equal. A skip is kept as a query but is not an answer
    /// (it leaves the posterior as it was).
    pub fn answers(&self) -> usize {
        self.history
            .iter()
            .filter(|(_, a)| *a != Answer::Skip)
            .count()
    }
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
        likert_lines: Vec::new(),
        end_line: None,
    };
    let format = journal.header.format;
    // An oracle run rates in the built-in scenarios (`oracle --likert`, and the experiment's
    // reference); a TUI session in those or in `run --scenarios DIR`'s, which the header does not
    // record (they are range-checked below).
    let run_scenarios =
        (journal.header.mode == "oracle").then(crate::world::scenario_file::builtin_scenarios);
    for (line, ev) in &journal.events {
        let err = |m: String| InputError::new(source, m).at_line(*line);
        if let Some(end) = r.end_line {
            // Nothing follows the end: neither `oracle --resume` nor `resume` continues an
            // ended session, and the TUI records its summary before its end.
            return Err(err(format!(
                "an event after the session's end (line {end})"
            )));
        }
        // The ratings of a phase that records its scenarios are its last events: its resume
        // never goes back to the questions.
        let after_ratings = r.likert_begun && r.likert_scenarios.is_some();
        match ev {
            Event::Query(q) => {
                if r.likert_begun && r.likert_scenarios.is_none() {
                    // A format-2 journal: its resume could go back to the questions after `f`
                    // and begin the ratings again; the ratings of the abandoned phase are void.
                    r.likert_begun = false;
                    r.likert.clear();
                    r.likert_lines.clear();
                }
                if q.index != r.history.len() + 1 {
                    return Err(err(format!(
                        "query {} shown after {} answers",
                        q.index,
                        r.history.len()
                    )));
                }
                if after_ratings {
                    return Err(err(format!(
                        "query {} shown after the Likert phase began",
                        q.index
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
                if after_ratings {
                    return Err(err(format!("answer {index} after the Likert phase began")));
                }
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
                if after_ratings {
                    return Err(err(format!(
                        "undo of answer {index} after the Likert phase began"
                    )));
                }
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
                if crate::likert::Condition::parse(&l.condition).is_none() {
                    return Err(err(format!(
                        "Likert rating {number} has condition `{}`, not w*, w1 or w2",
                        l.condition
                    )));
                }
                let known = r.likert_scenarios.as_ref().or(run_scenarios.as_ref());
                if let Some(known) = known
                    && !known.iter().any(|s| s.name == l.scenario)
                {
                    return Err(err(format!(
                        "Likert rating {number} is in scenario `{}`, not one of the phase's",
                        l.scenario
                    )));
                }
                check_likert_weights(&l.weights)
                    .map_err(|m| err(format!("Likert rating {number}: {m}")))?;
                r.likert.push(l.clone());
                r.likert_lines.push(*line);
            }
            Event::LikertUndo { item } => {
                if *item != r.likert.len() || r.likert.is_empty() {
                    return Err(err(format!(
                        "undo of Likert rating {item} with {} given",
                        r.likert.len()
                    )));
                }
                r.likert.pop();
                r.likert_lines.pop();
            }
            Event::Phase { phase, scenarios } => {
                if !["likert", "summary"].contains(&phase.as_str()) {
                    return Err(err(format!("phase `{phase}`: expected likert or summary")));
                }
                if phase != "likert" && scenarios.is_some() {
                    return Err(err(format!("the `{phase}` phase records scenarios")));
                }
                if phase == "likert" && format >= 3 {
                    if scenarios.is_none() {
                        return Err(err(format!(
                            "the `likert` phase records no scenarios (format {format} \
                             journals record the scenarios its items are planned in)"
                        )));
                    }
                    if r.likert_begun {
                        return Err(err("a second `likert` phase".into()));
                    }
                }
                if let Some(recorded) = scenarios {
                    for sc in recorded {
                        crate::world::scenario_file::check_scenario(sc).map_err(|m| {
                            err(format!("the Likert phase's scenario `{}`: {m}", sc.name))
                        })?;
                    }
                }
                if let (Some(recorded), Some(run)) = (scenarios, &run_scenarios)
                    && !same_scenarios(recorded, run)
                {
                    return Err(err(
                        "the Likert phase's scenarios are not the built-in ones an oracle run \
                         rates in"
                            .into(),
                    ));
                }
                if phase == "likert" && r.likert_begun && r.likert_scenarios.is_none() {
                    // A format-2 journal's resume began the ratings again from the first item.
                    r.likert.clear();
                    r.likert_lines.clear();
                }
                if phase == "likert" && !r.likert_begun {
                    r.likert_begun = true;
                    r.likert_scenarios = scenarios.clone();
                }
            }
            Event::End { answers } => {
                if *answers != r.history.len() {
                    return Err(err(format!(
                        "the end counts {answers} answers, the journal holds {}",
                        r.history.len()
                    )));
                }
                r.ended = true;
                r.end_line = Some(*line);
            }
        }
    }
    Ok(r)
}

/// A journal read as `export` and `replay --verify` both read it: its header's config, its
/// events folded by [`rebuild`], the posterior they hold and, when its Likert phase recorded
/// its scenarios, the phase's items rebuilt and every rating checked against them (the items,
/// in order; all of them when the session ended). What `export` counts is what this accepts.
pub struct Checked {
    pub config: ValidConfig,
    pub rebuilt: Rebuilt,
    pub engine: Elicitation,
    /// The Likert phase's items (None: not begun, or a journal that predates recorded
    /// scenarios).
    pub likert_plan: Option<crate::likert::LikertPlan>,
}

/// Read a journal as export and verify do ([`Checked`]); the first fault is an error naming the
/// line.
pub fn read_checked(source: &str, journal: &Journal) -> Result<Checked, InputError> {
    let config = header_config(source, &journal.header)?;
    let rebuilt = rebuild(source, journal)?;
    let engine = Elicitation::with_reference_and_history(
        config.engine.clone(),
        &reference_of(&journal.header),
        &rebuilt.history,
    );
    let likert_plan = rebuilt.likert_scenarios.as_ref().map(|sc| {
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
    });
    if let Some(plan) = &likert_plan {
        let n = plan.items.len();
        for (i, (rec, line)) in rebuilt.likert.iter().zip(&rebuilt.likert_lines).enumerate() {
            match plan.items.get(i) {
                Some(item) => item.check_record(i, rec),
                None => Err(format!("Likert rating {} for {n} items", i + 1)),
            }
            .map_err(|m| InputError::new(source, m).at_line(*line))?;
        }
        if let Some(end) = rebuilt.end_line
            && rebuilt.likert.len() < n
        {
            return Err(InputError::new(
                source,
                format!(
                    "the session ends with {} of its {n} Likert items rated",
                    rebuilt.likert.len()
                ),
            )
            .at_line(end));
        }
    }
    Ok(Checked {
        config,
        rebuilt,
        engine,
        likert_plan,
    })
}

/// Whether recorded scenarios are `expected` (names, descriptions, and every number within
/// [`close`]'s tolerance).
fn same_scenarios(recorded: &[NamedScenario], expected: &[NamedScenario]) -> bool {
    let numbers = |s: &NamedScenario| -> Vec<f64> {
        let sc = &s.scenario;
        let mut v: Vec<f64> = sc.human_start.to_vec();
        v.extend(sc.other_start);
        v.extend(sc.other_controls.iter().flatten());
        v
    };
    // Names and numbers, not descriptions: a description is words about the scenario, and
    // words are corrected between releases (the merge and weaving ones were), while what is
    // planned in it is the numbers.
    recorded.len() == expected.len()
        && recorded
            .iter()
            .zip(expected)
            .all(|(a, b)| a.name == b.name && close_all(&numbers(a), &numbers(b)))
}

/// Relative closeness of two recorded numbers (JSON round-trips f64 exactly; the tolerance
/// only forgives a different libm).
fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()))
}

fn close_all(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| close(*x, *y))
}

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
            // The items `read_checked` rebuilt from the final posterior, which is this one: no
            // answer follows a phase that records its scenarios.
            Event::Phase { phase, scenarios } if phase == "likert" && likert.is_none() => {
                likert = Some(scenarios.as_ref().and(checked.likert_plan.clone()));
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
    Ok((mismatches, journal.events.len(), Some(checked)))
}
