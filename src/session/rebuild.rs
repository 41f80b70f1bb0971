//! Rebuilding a session from its journal: the events folded into the answered queries, the
//! posterior means and the Likert ratings, every inconsistent sequence an error naming its line.

use super::{Event, Header, Journal, LikertRecord, QueryRecord};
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
    let mut r = Rebuilt::empty();
    let format = journal.header.format;
    // An oracle run rates in the built-in scenarios of its format (`oracle --likert`, and the
    // experiment's reference); a TUI session in those or in `run --scenarios DIR`'s, which the header does not
    // record (they are range-checked below).
    // (A world this program does not know is the header's error, reported by `header_config`.)
    let model = crate::world::WorldModel::parse(&journal.header.config.world.model);
    let run_scenarios = model
        .filter(|_| journal.header.mode == "oracle")
        .map(|m| crate::config::Config::scenarios_of(m, format));
    let run_scenarios = run_scenarios.as_deref();
    for (line, ev) in &journal.events {
        let err = |m: String| InputError::new(source, m).at_line(*line);
        if let Some(end) = r.end_line {
            // Nothing follows the end: neither `oracle --resume` nor `resume` continues an
            // ended session, and the TUI records its summary before its end.
            return Err(err(format!(
                "an event after the session's end (line {end})"
            )));
        }
        match ev {
            Event::Query(q) => r.fold_query(q),
            Event::Answer {
                index,
                answer,
                posterior_mean,
                ..
            } => r.fold_answer(*index, *answer, posterior_mean),
            Event::Undo { index } => r.fold_undo(*index),
            Event::Likert(l) => r.fold_likert(l, *line, run_scenarios),
            Event::LikertUndo { item } => r.fold_likert_undo(*item),
            Event::Phase { phase, scenarios } => {
                r.fold_phase(phase, scenarios.as_deref(), format, run_scenarios)
            }
            Event::End { answers } => r.fold_end(*answers, *line),
        }
        .map_err(err)?;
    }
    Ok(r)
}

/// Folding one event into a [`Rebuilt`]: each `fold_*` applies an event of its kind, or says
/// why the event cannot follow the ones before it.
impl Rebuilt {
    /// Nothing rebuilt yet: the state before the first event.
    fn empty() -> Self {
        Rebuilt {
            history: Vec::new(),
            means: Vec::new(),
            pending: None,
            likert: Vec::new(),
            likert_begun: false,
            likert_scenarios: None,
            ended: false,
            likert_lines: Vec::new(),
            end_line: None,
        }
    }

    /// The ratings of a phase that records its scenarios are its last events: its resume never
    /// goes back to the questions.
    fn after_ratings(&self) -> bool {
        self.likert_begun && self.likert_scenarios.is_some()
    }

    /// A format-2 journal's resume began the ratings again: the ratings given so far are void.
    fn void_ratings(&mut self) {
        self.likert.clear();
        self.likert_lines.clear();
    }

    /// A query shown: it is the next one, and no Likert phase with recorded scenarios began.
    fn fold_query(&mut self, q: &QueryRecord) -> Result<(), String> {
        let after_ratings = self.after_ratings();
        if self.likert_begun && self.likert_scenarios.is_none() {
            // A format-2 journal: its resume could go back to the questions after `f` and begin
            // the ratings again; the ratings of the abandoned phase are void.
            self.likert_begun = false;
            self.void_ratings();
        }
        if q.index != self.history.len() + 1 {
            return Err(format!(
                "query {} shown after {} answers",
                q.index,
                self.history.len()
            ));
        }
        if after_ratings {
            return Err(format!(
                "query {} shown after the Likert phase began",
                q.index
            ));
        }
        self.pending = Some(q.query.clone());
        Ok(())
    }

    /// An answer to the shown query, the next one in order.
    fn fold_answer(
        &mut self,
        index: usize,
        answer: Answer,
        posterior_mean: &Weights,
    ) -> Result<(), String> {
        if self.after_ratings() {
            return Err(format!("answer {index} after the Likert phase began"));
        }
        let q = self
            .pending
            .take()
            .ok_or_else(|| String::from("an answer without a shown query"))?;
        if index != self.history.len() + 1 {
            return Err(format!(
                "answer {index} after {} answers",
                self.history.len()
            ));
        }
        self.history.push((q, answer));
        self.means.push(*posterior_mean);
        Ok(())
    }

    /// An undo of the last answer.
    fn fold_undo(&mut self, index: usize) -> Result<(), String> {
        if self.after_ratings() {
            return Err(format!(
                "undo of answer {index} after the Likert phase began"
            ));
        }
        if index != self.history.len() || self.history.is_empty() {
            return Err(format!(
                "undo of answer {index} with {} given",
                self.history.len()
            ));
        }
        self.history.pop();
        self.means.pop();
        self.pending = None;
        Ok(())
    }

    /// A Likert rating at `line`: in the phase, in order, of a known condition, in one of the
    /// phase's scenarios (or the run's, `run_scenarios`) and with weights drivepref writes.
    fn fold_likert(
        &mut self,
        l: &LikertRecord,
        line: usize,
        run_scenarios: Option<&[NamedScenario]>,
    ) -> Result<(), String> {
        let number = self.likert.len() + 1;
        if !self.likert_begun {
            return Err("a Likert rating before the Likert phase".into());
        }
        l.check_position(number)?;
        if crate::likert::Condition::parse(&l.condition).is_none() {
            return Err(format!(
                "Likert rating {number} has condition `{}`, not w*, w1 or w2",
                l.condition
            ));
        }
        let known = self.likert_scenarios.as_deref().or(run_scenarios);
        if let Some(known) = known
            && !known.iter().any(|s| s.name == l.scenario)
        {
            return Err(format!(
                "Likert rating {number} is in scenario `{}`, not one of the phase's",
                l.scenario
            ));
        }
        check_likert_weights(&l.weights).map_err(|m| format!("Likert rating {number}: {m}"))?;
        self.likert.push(l.clone());
        self.likert_lines.push(line);
        Ok(())
    }

    /// An undo of the last Likert rating.
    fn fold_likert_undo(&mut self, item: usize) -> Result<(), String> {
        if item != self.likert.len() || self.likert.is_empty() {
            return Err(format!(
                "undo of Likert rating {item} with {} given",
                self.likert.len()
            ));
        }
        self.likert.pop();
        self.likert_lines.pop();
        Ok(())
    }

    /// A phase event: checked by [`check_phase`], then the Likert phase begins (or, in a
    /// format-2 journal, begins again).
    fn fold_phase(
        &mut self,
        phase: &str,
        scenarios: Option<&[NamedScenario]>,
        format: u32,
        run_scenarios: Option<&[NamedScenario]>,
    ) -> Result<(), String> {
        check_phase(phase, scenarios, format, self.likert_begun, run_scenarios)?;
        if phase == "likert" && self.likert_begun && self.likert_scenarios.is_none() {
            // A format-2 journal's resume began the ratings again from the first item.
            self.void_ratings();
        }
        if phase == "likert" && !self.likert_begun {
            self.likert_begun = true;
            self.likert_scenarios = scenarios.map(<[NamedScenario]>::to_vec);
        }
        Ok(())
    }

    /// The end: it counts the answers the journal holds.
    fn fold_end(&mut self, answers: usize, line: usize) -> Result<(), String> {
        if answers != self.history.len() {
            return Err(format!(
                "the end counts {answers} answers, the journal holds {}",
                self.history.len()
            ));
        }
        self.ended = true;
        self.end_line = Some(line);
        Ok(())
    }
}

/// Whether a phase event may follow: a known phase; scenarios recorded by the `likert` phase
/// alone, always from format 3 on, and in range; one `likert` phase from format 3 on
/// (`likert_begun`: one began before); an oracle run's recorded scenarios the built-in ones.
fn check_phase(
    phase: &str,
    scenarios: Option<&[NamedScenario]>,
    format: u32,
    likert_begun: bool,
    run_scenarios: Option<&[NamedScenario]>,
) -> Result<(), String> {
    if !["likert", "summary"].contains(&phase) {
        return Err(format!("phase `{phase}`: expected likert or summary"));
    }
    if phase != "likert" && scenarios.is_some() {
        return Err(format!("the `{phase}` phase records scenarios"));
    }
    if phase == "likert" && format >= 3 {
        if scenarios.is_none() {
            return Err(format!(
                "the `likert` phase records no scenarios (format {format} journals record the \
                 scenarios its items are planned in)"
            ));
        }
        if likert_begun {
            return Err("a second `likert` phase".into());
        }
    }
    if let Some(recorded) = scenarios {
        for sc in recorded {
            crate::world::scenario_file::check_scenario(sc)
                .map_err(|m| format!("the Likert phase's scenario `{}`: {m}", sc.name))?;
        }
    }
    if let (Some(recorded), Some(run)) = (scenarios, run_scenarios)
        && !same_scenarios(recorded, run)
    {
        return Err(
            "the Likert phase's scenarios are not the built-in ones an oracle run rates in".into(),
        );
    }
    Ok(())
}

/// A journal read as `export` and `replay --verify` both read it: its header's config, its
/// events folded by [`rebuild`], the posterior they hold and, when its Likert phase recorded
/// its scenarios, the phase's items rebuilt and every rating checked against them (the items,
/// in order; all of them when the session ended). What `export` counts is what this accepts.
pub struct Checked {
    /// The checked config of the journal's header.
    pub config: ValidConfig,
    /// The journal's events folded by [`rebuild`].
    pub rebuilt: Rebuilt,
    /// The posterior the reference and the answers hold.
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
        check_ratings(source, &rebuilt, plan)?;
    }
    Ok(Checked {
        config,
        rebuilt,
        engine,
        likert_plan,
    })
}

/// Every rating of `rebuilt` is of the item of `plan` in its place, and an ended session rated
/// every item.
fn check_ratings(
    source: &str,
    rebuilt: &Rebuilt,
    plan: &crate::likert::LikertPlan,
) -> Result<(), InputError> {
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
    Ok(())
}

/// Whether recorded scenarios are `expected` (names, and every number within [`close`]'s
/// tolerance).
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
pub(super) fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs()))
}

/// Whether two recorded vectors have the same length and every entry [`close`].
pub(super) fn close_all(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| close(*x, *y))
}
