//! A simulated user driving the learning loop: the paper's simulation experiment, one run.
//!
//! ```
//! use drivepref::elicit::{Elicitation, EngineConfig};
//! use drivepref::oracle::{self, Run};
//! use drivepref::session::NullLog;
//! use drivepref::teacher::{Teacher, Teaching, TeachingPlan};
//! use drivepref::world::settings::PAPER_W_TRUE;
//! let mut engine = Elicitation::new(EngineConfig::paper());
//! let plan = TeachingPlan { queries: 3, likert: false, timeout: std::time::Duration::from_secs(1) };
//! let mut teacher = Teaching::start(&Teacher::Ideal, &engine.config().world, plan).unwrap();
//! let run = Run { w_true: &PAPER_W_TRUE, queries: 3, already_shown: None, relative: None };
//! let summary = oracle::run(&mut engine, &mut teacher, &mut NullLog, &run, |_, _| {
//!     std::ops::ControlFlow::Continue(())
//! })
//! .unwrap();
//! assert_eq!(summary.queries, 3);
//! assert!((-1.0..=1.0).contains(&summary.m));
//! ```

use crate::elicit::Elicitation;
use crate::likert::{Condition, LikertItem, LikertStats, build_items};
use crate::query::Query;
use crate::relative::{RelativeReference, RelativeReward};
use crate::reward::{Answer, Weights};
use crate::rng::{Purpose, Stream};
use crate::session::{Event, LikertRecord, SessionLog};
use crate::stats::{median, quantile};
use crate::teacher::{Rule, TeacherError, Teaching};
use crate::world::scenario::NamedScenario;
use serde::Serialize;
use std::io;
use std::ops::ControlFlow;

/// Why a run stopped before its end.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    #[error("cannot write the session journal: {0}")]
    Journal(#[from] io::Error),
    /// The teacher did not answer; every answer before it is in the journal.
    #[error("{0}")]
    Teacher(#[from] TeacherError),
    /// The journal's Likert ratings are not those of the items the session rebuilds.
    #[error("{0}")]
    Inconsistent(String),
}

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
    /// Relative reward of the posterior mean after this answer, when the run's
    /// [`RelativeSchedule`] says so (at the last answer, at least).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub relative_reward: Option<RelativeReward>,
    /// Both options touch the other car or leave the road (`world::geometry::touches_or_leaves`):
    /// a question between two bad drives. False for a query without trajectories.
    pub both_bad: bool,
    /// Both options are bad or carry a warning of the picture ([`BothBad::or_warned`]); not in
    /// `--json`'s lines (`experiment`'s summary reports it).
    #[serde(skip)]
    pub both_warned: bool,
}

/// When a run measures relative reward: after every `every` answers (none if 0), after the last,
/// and after each answer count in `also_at` (an experiment's checkpoints).
#[derive(Clone, Copy, Debug)]
pub struct RelativeSchedule<'a> {
    pub reference: &'a RelativeReference,
    pub every: usize,
    pub also_at: &'a [usize],
}

impl RelativeSchedule<'_> {
    fn due(&self, answers: usize, last: usize) -> bool {
        (self.every > 0 && answers.is_multiple_of(self.every))
            || answers == last
            || self.also_at.contains(&answers)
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
    /// Mean and minimum over the scenarios of the relative reward against the prior
    /// (`relative::RelativeReward::prior_mean`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub relative_reward_prior: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub relative_reward_prior_min: Option<f64>,
    /// Scenarios where the relative reward after the last answer is undefined (absent if none).
    #[serde(skip_serializing_if = "is_zero")]
    pub relative_undefined: usize,
    /// Median and 95th percentile of the milliseconds per query of the queries this run made
    /// (a resumed run's own, not the journal's); None (absent in text and JSON) when it made
    /// none, e.g. a resume inside the Likert phase.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub median_ms: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub p95_ms: Option<f64>,
    /// The posterior mean E\[w\] after the last answer (normalised), the learned w*.
    #[serde(with = "crate::reward::wire")]
    pub w_mean: Weights,
    /// The share of this run's queries whose both options touch the other car or leave the
    /// road (absent when it made none).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub both_bad: Option<f64>,
}

/// Whether both options of a query are bad drives (both false for a query without
/// trajectories).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct BothBad {
    /// Both touch the other car or leave the road (`world::geometry::touches_or_leaves`).
    pub bad: bool,
    /// Both do so or carry a warning of the picture (`world::geometry::warned`: the body over a
    /// painted edge, on course to touch within a second): as a person sees them.
    pub or_warned: bool,
}

/// Whether both options of `query` are bad drives, as the personas and as a person see them (the
/// query rolled out once).
pub fn both_bad(world: &crate::world::World, query: &Query) -> BothBad {
    use crate::world::geometry::badness;
    if query.query_vars().is_none() {
        return BothBad::default();
    }
    let t = query.trajectories(world);
    let a = badness(&world.road, &t.a.states, &t.other.states);
    let b = badness(&world.road, &t.b.states, &t.other.states);
    BothBad {
        bad: a.bad && b.bad,
        or_warned: a.bad_or_warned && b.bad_or_warned,
    }
}

/// One headless run, as [`run`] is asked to make it.
#[derive(Clone, Copy)]
pub struct Run<'a> {
    /// The hidden true weights m (eq. 18) is measured against.
    pub w_true: &'a Weights,
    /// Ask until the engine holds this many answers.
    pub queries: usize,
    /// A query the log holds unanswered (a resumed session): when the engine regenerates it,
    /// it is not recorded twice.
    pub already_shown: Option<&'a Query>,
    /// When to measure the relative reward of the posterior mean (None: never).
    pub relative: Option<RelativeSchedule<'a>>,
}

/// Ask `teacher` until `engine` holds `plan.queries` answers. Each query and answer is recorded
/// in `log` (flushed) before `on_step` reports it; the caller records the end ([`record_end`]),
/// after a Likert phase if there is one.
///
/// `on_step` may return `ControlFlow::Break` to stop early (Ctrl-C in an experiment); the run
/// then ends without an `end` event, as an interrupted session does, and the summary covers the
/// answers given. With `plan.relative`, the relative reward of the posterior mean is measured
/// as its schedule says.
pub fn run(
    engine: &mut Elicitation,
    teacher: &mut Teaching,
    log: &mut dyn SessionLog,
    plan: &Run<'_>,
    mut on_step: impl FnMut(&StepReport, &Elicitation) -> ControlFlow<()>,
) -> Result<Summary, RunError> {
    let Run {
        w_true,
        queries,
        already_shown,
        relative,
    } = *plan;
    let mut times = Vec::with_capacity(queries);
    let mut bad = 0usize;
    let mut last_relative: Option<RelativeReward> = None;
    let seed = engine.config().seed;
    let mut already_shown = already_shown.cloned();
    while engine.answers() < queries {
        let k = engine.answers();
        let query = engine.next_query().clone();
        let timing = engine.timing();
        log.record_shown(k + 1, &query, timing, &mut already_shown)?;
        let mut rng = Stream::new(seed, Purpose::Teacher, k as u64);
        let answer = teacher.answer(&engine.config().world, w_true, k + 1, &query, &mut rng)?;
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
        let BothBad {
            bad: both_bad,
            or_warned: both_warned,
        } = both_bad(&engine.config().world, &query);
        bad += usize::from(both_bad);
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
            both_bad,
            both_warned,
        };
        if on_step(&report, engine).is_break() {
            return Ok(summarize(engine, w_true, &times, bad, last_relative));
        }
    }
    if last_relative.is_none() {
        // A resumed run that had nothing left to ask: measure the posterior as it stands.
        last_relative = relative.map(|r| r.reference.score(&engine.samples().mean()));
    }
    Ok(summarize(engine, w_true, &times, bad, last_relative))
}

/// Record the end of the session.
pub fn record_end(log: &mut dyn SessionLog, engine: &Elicitation) -> io::Result<()> {
    log.record(&Event::End {
        answers: engine.answers(),
    })
}

/// The random stream of Likert rating number `i` (0-based): the teacher's, past any query's.
fn rating_stream(seed: u64, i: usize) -> Stream {
    Stream::new(seed, Purpose::Teacher, (1u64 << 32) + i as u64)
}

/// What a headless Likert phase found.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct LikertReport {
    #[serde(flatten)]
    pub stats: LikertStats,
    /// w* items whose trajectory breaks one of the teacher's hard rules.
    pub rules_broken: usize,
    /// w* items where the reward's own plan (`plan::plan_robust`, before `plan_drive` replaces
    /// a touching best) breaks one of the teacher's hard rules.
    pub own_broken: usize,
    /// For a persona: the mean over the w* items of (its ceiling rating in that scenario − the
    /// rating given) (`teacher::ceiling`); absent for any other teacher.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub regret: Option<f64>,
    /// Perturbations not shown: no visible difference from w*'s trajectory.
    pub dropped: usize,
    /// Every item with its rating, in the order rated.
    #[serde(skip)]
    pub rated: Vec<RatedItem>,
}

/// One rated Likert item.
#[derive(Clone, Debug, PartialEq)]
pub struct RatedItem {
    pub item: LikertItem,
    pub rating: u8,
    /// The teacher's hard rules its trajectory breaks.
    pub broken: Vec<Rule>,
    /// For a w* item: the hard rules the reward's own plan breaks (`plan::plan_robust`).
    pub own_broken: Vec<Rule>,
    /// For a persona: its ceiling rating in the item's scenario (`teacher::ceiling`).
    pub ceiling: Option<u8>,
}

impl LikertReport {
    /// `likert: n=30 w*=… w1=… w2=… F=… df=2,27 p=… rules_broken=0 own_broken=0`, then
    /// `regret=R` for a persona and `dropped=K` when K perturbations were not shown.
    pub fn line(&self) -> String {
        let dropped = if self.dropped > 0 {
            format!(" dropped={}", self.dropped)
        } else {
            String::new()
        };
        let regret = self
            .regret
            .map_or(String::new(), |r| format!(" regret={r:.2}"));
        format!(
            "likert: {} rules_broken={} own_broken={}{regret}{dropped}",
            self.stats.line(),
            self.rules_broken,
            self.own_broken
        )
    }
}

/// The Likert phase with `teacher` rating each item of `scenarios` for the learned w* = E\[w\]
/// (Sec. VII), every rating recorded in `log` before the next is asked. `resumed` is what a
/// resumed journal already holds of the phase: whether it began (its `phase` event is written)
/// and the ratings given, which must be the first items, in order, and are not asked again.
pub fn run_likert(
    engine: &Elicitation,
    teacher: &mut Teaching,
    scenarios: &[NamedScenario],
    reference: &RelativeReference,
    log: &mut dyn SessionLog,
    resumed: (bool, &[LikertRecord]),
    mut on_rating: impl FnMut(&RatedItem, usize, usize),
) -> Result<LikertReport, RunError> {
    let (begun, given) = resumed;
    let cfg = engine.config();
    let learned = engine.samples().mean();
    let plan = build_items(
        &cfg.world,
        &cfg.bounds,
        scenarios,
        &learned,
        cfg.seed,
        &cfg.synthesis.planner,
        cfg.likert_visibility,
    );
    plan.check_given(given).map_err(RunError::Inconsistent)?;
    let items = &plan.items;
    let ceilings: Option<Vec<(String, u8)>> = teacher.persona().map(|p| {
        let found =
            crate::teacher::ceiling::cached_ceilings(&cfg.world, &cfg.bounds, scenarios, &p);
        scenarios
            .iter()
            .zip(found)
            .map(|(s, c)| (s.name.clone(), c.rating()))
            .collect()
    });
    let judged = |teacher: &Teaching, item: &LikertItem, rating: u8| RatedItem {
        item: item.clone(),
        rating,
        broken: teacher.broken_rules(&cfg.world, item),
        own_broken: own_broken(engine, teacher, item),
        ceiling: ceilings.as_ref().and_then(|c| {
            c.iter()
                .find(|(name, _)| *name == item.scenario.name)
                .map(|(_, r)| *r)
        }),
    };
    let mut rated: Vec<RatedItem> = items
        .iter()
        .zip(given)
        .map(|(item, g)| judged(teacher, item, g.rating))
        .collect();
    if !begun {
        log.record(&Event::Phase {
            phase: "likert".into(),
            scenarios: Some(scenarios.to_vec()),
        })?;
    }
    for (i, item) in items.iter().enumerate().skip(given.len()) {
        let mut rng = rating_stream(cfg.seed, i);
        let rating = teacher.rate(&cfg.world, i + 1, items.len(), item, reference, &mut rng)?;
        log.record(&Event::Likert(item.record(i, rating, 0.0)))?;
        rated.push(judged(teacher, item, rating));
        on_rating(rated.last().expect("just pushed"), i + 1, items.len());
    }
    let rules_broken = rated
        .iter()
        .filter(|r| r.item.condition == Condition::Learned && !r.broken.is_empty())
        .count();
    let learned_items: Vec<&RatedItem> = rated
        .iter()
        .filter(|r| r.item.condition == Condition::Learned)
        .collect();
    let own_broken = learned_items
        .iter()
        .filter(|r| !r.own_broken.is_empty())
        .count();
    let regrets: Option<Vec<f64>> = learned_items
        .iter()
        .map(|r| r.ceiling.map(|c| f64::from(c) - f64::from(r.rating)))
        .collect();
    let regret = regrets
        .filter(|v| !v.is_empty())
        .map(|v| v.iter().sum::<f64>() / v.len() as f64);
    let pairs: Vec<(Condition, u8)> = rated.iter().map(|r| (r.item.condition, r.rating)).collect();
    Ok(LikertReport {
        stats: LikertStats::of(&pairs),
        rules_broken,
        own_broken,
        regret,
        dropped: plan.dropped.len(),
        rated,
    })
}

/// For a w* item, the hard rules the reward's own plan breaks: the robust planner's best for
/// the item's weights, before `plan::plan_drive` replaces a touching one (other items: none).
fn own_broken(engine: &Elicitation, teacher: &Teaching, item: &LikertItem) -> Vec<Rule> {
    let Some(own) = item
        .own_controls
        .filter(|_| item.condition == Condition::Learned)
    else {
        return Vec::new();
    };
    if own == item.controls {
        return teacher.broken_rules(&engine.config().world, item);
    }
    let world = &engine.config().world;
    let human = item.scenario.scenario.human_trajectory(world, &own);
    teacher.broken_rules_of(world, &human, &item.other)
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

fn summarize(
    engine: &Elicitation,
    w_true: &Weights,
    times: &[f64],
    both_bad: usize,
    relative: Option<RelativeReward>,
) -> Summary {
    Summary {
        method: engine.config().method.name().to_string(),
        queries: engine.answers(),
        m: engine.alignment(w_true),
        relative_reward: relative.as_ref().and_then(|r| r.mean),
        relative_reward_min: relative.as_ref().and_then(|r| r.min),
        relative_reward_prior: relative.as_ref().and_then(|r| r.prior_mean),
        relative_reward_prior_min: relative.as_ref().and_then(|r| r.prior_min),
        relative_undefined: relative.as_ref().map_or(0, |r| r.undefined),
        median_ms: (!times.is_empty()).then(|| median(times)),
        p95_ms: (!times.is_empty()).then(|| quantile(times, 0.95)),
        w_mean: {
            let w = engine.samples().mean();
            let n = crate::reward::norm(&w);
            if n > 0.0 { w.map(|x| x / n) } else { w }
        },
        both_bad: (!times.is_empty()).then(|| both_bad as f64 / times.len() as f64),
    }
}
