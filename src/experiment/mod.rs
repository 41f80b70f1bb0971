//! The paper's simulation experiment (Sec. VI): every arm (a setting, a teacher, a method and a
//! query space) is run from `runs` seeds for `queries` answers, in parallel, through the same
//! [`oracle::run`] loop as `drivepref oracle`; m is kept after every answer.
//!
//! The faces: [`report`] writes `m.csv` and `summary.md`, [`plots`] the two SVG figures. The
//! command line (progress bar, Ctrl-C) lives in the binary.
//!
//! ```
//! // Run r of every arm uses the seed S + r - 1: arms are paired by run.
//! assert!(drivepref::experiment::RUNS.contains(10.0));
//! assert!(!drivepref::experiment::RUNS.contains(0.0));
//! ```

pub mod curves;
pub mod likert_runs;
pub mod plots;
pub mod report;

use crate::elicit::{Elicitation, EngineConfig};
use crate::likert::Condition;
use crate::oracle;
use crate::query::{Method, QuerySpace};
use crate::relative::RelativeReference;
use crate::reward::Weights;
use crate::session::NullLog;
use crate::teacher::{Rule, Teacher, Teaching, TeachingPlan};
use rayon::prelude::*;
use std::ops::ControlFlow;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::time::{Duration, Instant};

/// Runs per arm of an experiment (`--runs`).
pub const RUNS: crate::range::Range = crate::range::Range::closed(1.0, 100_000.0);

/// One arm of the experiment: what is compared.
#[derive(Clone, Debug, PartialEq)]
pub struct Arm {
    /// The name of the settings (a preset or the config file), as given on the command line.
    pub setting: String,
    pub teacher: Teacher,
    /// The engine settings; its `method`, `space` and `seed` are set per arm and run.
    pub engine: EngineConfig,
    /// The hidden true weights of this arm's world (normalised).
    pub w_true: Weights,
}

impl Arm {
    pub fn method(&self) -> Method {
        self.engine.method
    }

    pub fn space(&self) -> QuerySpace {
        self.engine.space
    }

    /// The method's name, with `-phi` for the feature-space variant.
    pub fn method_label(&self) -> String {
        match self.space() {
            QuerySpace::Trajectories => self.method().name().to_string(),
            QuerySpace::Features => format!("{}-phi", self.method().name()),
        }
    }

    /// Arms in the same group differ only in method and query space: they are compared.
    pub fn group(&self) -> (String, String) {
        (self.setting.clone(), self.teacher.to_string())
    }
}

/// The whole experiment.
#[derive(Clone, Debug, PartialEq)]
pub struct Plan {
    pub arms: Vec<Arm>,
    /// Runs per arm; run r (0-based) uses seed `seed + r` in every arm, so runs pair across arms
    /// and each one is the same as `drivepref oracle --seed <seed + r>`.
    pub runs: usize,
    pub queries: usize,
    pub seed: u64,
    /// Answer counts at which relative reward is measured besides the last.
    pub checkpoints: Vec<usize>,
    /// Run the Likert phase after each run's last answer, the teacher rating.
    pub likert: bool,
    /// How long to wait for each reply of an external teacher.
    pub teacher_timeout: Duration,
}

impl Plan {
    /// The seed of run `run`.
    pub fn run_seed(&self, run: usize) -> u64 {
        self.seed.wrapping_add(run as u64)
    }

    pub fn total_runs(&self) -> usize {
        self.arms.len() * self.runs
    }

    /// The distinct (setting, teacher) groups, in sorted order.
    pub fn groups(&self) -> Vec<(String, String)> {
        let set: std::collections::BTreeSet<_> = self.arms.iter().map(Arm::group).collect();
        set.into_iter().collect()
    }

    /// Whether the arms form more than one group (labels then name setting and teacher).
    pub fn is_grouped(&self) -> bool {
        self.arms.iter().any(|a| a.group() != self.arms[0].group())
    }
}

/// What one finished run produced.
#[derive(Clone, Debug, PartialEq)]
pub struct RunResult {
    /// Index into `Plan::arms`.
    pub arm: usize,
    /// 0-based run number.
    pub run: usize,
    pub seed: u64,
    /// m after answers 1..=queries.
    pub m: Vec<f64>,
    /// Relative reward (mean, min over the scenarios) after answers 1..=queries, where measured
    /// (the checkpoints and the last).
    pub relative: Vec<Option<(f64, f64)>>,
    /// Relative reward against the prior (mean, min over the scenarios), where measured.
    pub relative_prior: Vec<Option<(f64, f64)>>,
    /// Milliseconds per query (sampling plus generation).
    pub ms: Vec<f64>,
    /// Answers that differ from the ideal teacher's (sign of w_true·ψ); ties and skips count.
    pub disagreements: usize,
    /// Queries whose both options touch the other car or leave the road.
    pub both_bad: usize,
    /// Queries whose both options do so or carry a warning of the picture
    /// (`oracle::BothBad::or_warned`).
    pub both_warned: usize,
    /// Samples of the prior (before any answer) and of the final posterior.
    pub prior: Vec<Weights>,
    pub posterior: Vec<Weights>,
    /// The Likert phase after the last answer (with `Plan::likert`).
    pub likert: Option<LikertRun>,
}

/// The ratings of one run's Likert phase.
#[derive(Clone, Debug, PartialEq)]
pub struct LikertRun {
    /// Every rating, in the order rated.
    pub ratings: Vec<LikertRow>,
    /// w* items whose trajectory breaks one of the teacher's hard rules.
    pub rules_broken: usize,
    /// w* items whose reward's own plan breaks one (`oracle::LikertReport::own_broken`).
    pub own_broken: usize,
    /// Perturbations not shown: no visible difference from w*'s trajectory.
    pub dropped: usize,
}

/// One rating of a run's Likert phase.
#[derive(Clone, Debug, PartialEq)]
pub struct LikertRow {
    pub scenario: String,
    pub condition: Condition,
    pub rating: u8,
    /// The teacher's hard rules the item's trajectory breaks.
    pub broken: Vec<Rule>,
    /// For a w* item, those the reward's own plan breaks.
    pub own_broken: Vec<Rule>,
    /// For a persona, its ceiling rating in the scenario.
    pub ceiling: Option<u8>,
}

/// The finished runs, in (arm, run) order, and whether the experiment was stopped early.
#[derive(Clone, Debug)]
pub struct Outcome {
    pub results: Vec<RunResult>,
    pub cancelled: bool,
    pub wall: Duration,
    /// Threads the runs were spread over.
    pub threads: usize,
    /// The first teacher failure, which stopped the experiment.
    pub failure: Option<String>,
}

/// Progress, reported after every answer of every run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Progress {
    pub queries_done: usize,
    pub runs_done: usize,
}

/// Run every arm `plan.runs` times on the current rayon pool. `cancel` is polled after every
/// answer: once set, unfinished runs are dropped and the finished ones returned.
pub fn run_plan(plan: &Plan, cancel: &AtomicBool, progress: &(dyn Fn(Progress) + Sync)) -> Outcome {
    let start = Instant::now();
    // The true reward's best and worst trajectories, once per distinct world, w_true and
    // planner (before any run): arms that differ only in method or teacher share theirs (a
    // reference is a deterministic function of those).
    let same = |a: &Arm, b: &Arm| {
        a.engine.world == b.engine.world
            && a.engine.bounds == b.engine.bounds
            && a.w_true == b.w_true
            && a.engine.synthesis.planner == b.engine.synthesis.planner
    };
    // `slot[arm]`: the reference it uses, in `distinct` (the first arm of each kind).
    let mut distinct: Vec<usize> = Vec::new();
    let slot: Vec<usize> = (0..plan.arms.len())
        .map(|i| {
            distinct
                .iter()
                .position(|&d| same(&plan.arms[d], &plan.arms[i]))
                .unwrap_or_else(|| {
                    distinct.push(i);
                    distinct.len() - 1
                })
        })
        .collect();
    let computed: Vec<RelativeReference> = distinct
        .par_iter()
        .map(|&i| {
            let a = &plan.arms[i];
            RelativeReference::new(
                &a.engine.world,
                &a.engine.bounds,
                &crate::config::Config::scenarios_of(
                    a.engine.world.model,
                    crate::session::FORMAT_VERSION,
                ),
                &a.w_true,
                &a.engine.synthesis.planner,
            )
        })
        .collect();
    let queries_done = AtomicUsize::new(0);
    let runs_done = AtomicUsize::new(0);
    let failure: std::sync::Mutex<Option<String>> = std::sync::Mutex::new(None);
    // Run-major order: an early stop leaves every arm with about the same number of runs.
    let jobs: Vec<(usize, usize)> = (0..plan.runs)
        .flat_map(|run| (0..plan.arms.len()).map(move |arm| (arm, run)))
        .collect();
    let mut results: Vec<RunResult> = jobs
        .par_iter()
        .with_max_len(1)
        .filter_map(|&(arm, run)| {
            if cancel.load(Ordering::Relaxed) {
                return None;
            }
            let r = run_one(plan, arm, run, &computed[slot[arm]], cancel, &|| {
                let q = queries_done.fetch_add(1, Ordering::Relaxed) + 1;
                progress(Progress {
                    queries_done: q,
                    runs_done: runs_done.load(Ordering::Relaxed),
                });
            });
            let r = match r {
                Ok(r) => r?,
                // A run that fails once the experiment is stopping (Ctrl-C stops the external
                // teachers too) is dropped like a cancelled one; the first failure is the cause.
                Err(_) if cancel.load(Ordering::Relaxed) => return None,
                Err(e) => {
                    cancel.store(true, Ordering::Relaxed);
                    let mut f = failure.lock().unwrap_or_else(|p| p.into_inner());
                    f.get_or_insert(format!(
                        "run {} (seed {}): {e}",
                        run + 1,
                        plan.run_seed(run)
                    ));
                    return None;
                }
            };
            let n = runs_done.fetch_add(1, Ordering::Relaxed) + 1;
            progress(Progress {
                queries_done: queries_done.load(Ordering::Relaxed),
                runs_done: n,
            });
            Some(r)
        })
        .collect();
    results.sort_by_key(|r| (r.arm, r.run));
    Outcome {
        results,
        cancelled: cancel.load(Ordering::Relaxed),
        wall: start.elapsed(),
        threads: rayon::current_num_threads(),
        failure: failure.into_inner().unwrap_or_else(|p| p.into_inner()),
    }
}

/// The Likert phase of a finished run, the teacher rating.
fn likert_run(
    engine: &Elicitation,
    teaching: &mut Teaching,
    reference: &RelativeReference,
) -> Result<LikertRun, oracle::RunError> {
    let report = oracle::run_likert(
        engine,
        teaching,
        reference.scenarios(),
        reference,
        &mut NullLog,
        (false, &[]),
        |_, _, _| {},
    )?;
    Ok(LikertRun {
        ratings: report
            .rated
            .iter()
            .map(|r| LikertRow {
                scenario: r.item.scenario.name.clone(),
                condition: r.item.condition,
                rating: r.rating,
                broken: r.broken.clone(),
                own_broken: r.own_broken.clone(),
                ceiling: r.ceiling,
            })
            .collect(),
        rules_broken: report.rules_broken,
        own_broken: report.own_broken,
        dropped: report.dropped,
    })
}

/// One run of one arm; None if cancelled before it finished.
fn run_one(
    plan: &Plan,
    arm: usize,
    run: usize,
    reference: &RelativeReference,
    cancel: &AtomicBool,
    on_answer: &dyn Fn(),
) -> Result<Option<RunResult>, oracle::RunError> {
    let a = &plan.arms[arm];
    let seed = plan.run_seed(run);
    let mut teaching = Teaching::start(
        &a.teacher,
        &a.engine.world,
        TeachingPlan {
            queries: plan.queries,
            likert: plan.likert,
            timeout: plan.teacher_timeout,
        },
    )?;
    let mut engine = Elicitation::new(EngineConfig {
        seed,
        ..a.engine.clone()
    });
    let prior = engine.samples().w.clone();
    let mut m = Vec::with_capacity(plan.queries);
    let mut ms = Vec::with_capacity(plan.queries);
    let mut relative = Vec::with_capacity(plan.queries);
    let mut relative_prior = Vec::with_capacity(plan.queries);
    let mut disagreements = 0usize;
    let mut both_bad = 0usize;
    let mut both_warned = 0usize;
    let spec = oracle::Run {
        w_true: &a.w_true,
        queries: plan.queries,
        already_shown: None,
        // At the checkpoints and the last answer only: each measurement plans every scenario
        // three times (robust planner), which would double a 200-run experiment's time.
        relative: Some(oracle::RelativeSchedule {
            reference,
            every: 0,
            also_at: &plan.checkpoints,
        }),
    };
    let summary = oracle::run(
        &mut engine,
        &mut teaching,
        &mut NullLog,
        &spec,
        |step: &oracle::StepReport, _| {
            m.push(step.m);
            ms.push(step.ms);
            // Undefined in every scenario: not measured, as far as the curves go.
            relative.push(
                step.relative_reward
                    .as_ref()
                    .and_then(|r| Some((r.mean?, r.min?))),
            );
            relative_prior.push(
                step.relative_reward
                    .as_ref()
                    .and_then(|r| Some((r.prior_mean?, r.prior_min?))),
            );
            let ideal = crate::teacher::ideal_answer(&a.w_true, &step.psi);
            disagreements += usize::from(step.answer != ideal);
            both_bad += usize::from(step.both_bad);
            both_warned += usize::from(step.both_warned);
            on_answer();
            if cancel.load(Ordering::Relaxed) {
                ControlFlow::Break(())
            } else {
                ControlFlow::Continue(())
            }
        },
    )?;
    if summary.queries != plan.queries {
        return Ok(None);
    }
    let likert = if plan.likert {
        Some(likert_run(&engine, &mut teaching, reference)?)
    } else {
        None
    };
    teaching.finish()?;
    Ok(Some(RunResult {
        arm,
        run,
        seed,
        m,
        relative,
        relative_prior,
        ms,
        disagreements,
        both_bad,
        both_warned,
        prior,
        posterior: engine.samples().w.clone(),
        likert,
    }))
}

/// Arms of one group for tests: setting "test", the ideal teacher, the paper's w_true, one arm
/// per method on `engine`.
#[cfg(test)]
pub(crate) fn test_arms(methods: &[Method], engine: &EngineConfig) -> Vec<Arm> {
    methods
        .iter()
        .map(|&method| Arm {
            setting: "test".into(),
            teacher: Teacher::Ideal,
            engine: EngineConfig {
                method,
                ..engine.clone()
            },
            w_true: crate::config::PAPER_W_TRUE,
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::config::PAPER_W_TRUE;

    fn tiny_plan() -> Plan {
        let mut engine = EngineConfig::paper();
        engine.sampler.samples = 200;
        engine.sampler.burn_in = 200;
        let arms = test_arms(&[Method::Active, Method::NonActive], &engine);
        Plan {
            arms,
            runs: 2,
            queries: 4,
            seed: 5,
            checkpoints: Vec::new(),
            likert: false,
            teacher_timeout: Duration::from_secs(5),
        }
    }

    #[test]
    fn runs_match_the_oracle_and_pair_by_seed() {
        let plan = tiny_plan();
        let out = run_plan(&plan, &AtomicBool::new(false), &|_| {});
        assert!(!out.cancelled);
        assert_eq!(out.results.len(), 4);
        let keys: Vec<_> = out.results.iter().map(|r| (r.arm, r.run, r.seed)).collect();
        assert_eq!(keys, [(0, 0, 5), (0, 1, 6), (1, 0, 5), (1, 1, 6)]);
        // The same run through the oracle loop directly gives the same curve.
        let mut e = Elicitation::new(EngineConfig {
            seed: 6,
            ..plan.arms[1].engine.clone()
        });
        let mut m = Vec::new();
        let plan_of_teacher = TeachingPlan {
            queries: 4,
            likert: false,
            timeout: Duration::from_secs(5),
        };
        let mut teaching =
            Teaching::start(&Teacher::Ideal, &e.config().world, plan_of_teacher).unwrap();
        let run = oracle::Run {
            w_true: &PAPER_W_TRUE,
            queries: 4,
            already_shown: None,
            relative: None,
        };
        oracle::run(&mut e, &mut teaching, &mut NullLog, &run, |s, _| {
            m.push(s.m);
            ControlFlow::Continue(())
        })
        .unwrap();
        assert_eq!(out.results[3].m, m);
    }

    #[test]
    fn cancel_keeps_only_finished_runs() {
        let plan = tiny_plan();
        let cancel = AtomicBool::new(false);
        let out = run_plan(&plan, &cancel, &|p| {
            if p.runs_done >= 1 {
                cancel.store(true, Ordering::Relaxed);
            }
        });
        assert!(out.cancelled);
        assert!(!out.results.is_empty() && out.results.len() < 4);
        assert!(out.results.iter().all(|r| r.m.len() == 4));
    }
}
