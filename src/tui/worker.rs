//! The engine side of the TUI: an [`EngineTask`] that answers [`Request`]s with [`Reply`]s,
//! run on its own thread by [`Worker`] so the screen never freezes, or called inline by tests.

use crate::elicit::Elicitation;
use crate::likert::{Condition, LikertItem, build_items};
use crate::query::Query;
use crate::reward::{Answer, Weights};
use crate::session::{Event, LikertRecord, SessionLog};
use crate::world::scenario::NamedScenario;
use crate::world::{Trajectory, WorldModel};
use std::sync::mpsc::{Receiver, Sender, channel};
use std::thread::JoinHandle;

/// A query ready to be shown, with what the screen needs.
#[derive(Clone, Debug, PartialEq)]
pub struct QueryView {
    /// 1-based query number.
    pub index: usize,
    /// Answers before this query that teach something (a skip does not).
    pub informative: usize,
    /// The world the query is set in (names the features).
    pub world: WorldModel,
    pub query: Query,
    pub other: Trajectory,
    pub a: Trajectory,
    pub b: Trajectory,
    /// Posterior mean and spread of each weight, before this query's answer.
    pub mean: Weights,
    pub sd: Weights,
    /// Sampling + synthesis time of this query, ms.
    pub synth_ms: f64,
    /// The expected information of an answer to this query, bits (the stopping advice).
    pub information_bits: f64,
    /// The previous answer and how likely the posterior found it before it was added (None
    /// after an undo, or for the first query).
    pub previous: Option<(Answer, f64)>,
}

/// What the screen asks of the engine.
#[derive(Clone, Debug, PartialEq)]
pub enum Request {
    /// Show the first (or next) query.
    Start,
    Answer {
        answer: Answer,
        response_ms: f64,
    },
    Undo,
    /// Stop asking: go to the Likert phase with the answers given.
    StopAsking,
    /// Record a Likert rating of item `index`.
    Rate {
        index: usize,
        rating: u8,
        response_ms: f64,
    },
    /// Take back the rating of item `index` (the last one rated).
    UndoRating {
        index: usize,
    },
    /// The summary is on screen: record the end of the session.
    Finish,
}

/// What the engine says back.
#[derive(Clone, Debug, PartialEq)]
pub enum Reply {
    Query(Box<QueryView>),
    /// All answers given: the Likert phase begins (or resumes).
    Likert(Box<LikertStart>),
    Recorded,
    /// Nothing to undo.
    NothingToUndo,
    /// Writing the journal failed: nothing more can be kept.
    Failed(String),
}

/// The Likert phase as the screen gets it.
#[derive(Clone, Debug, PartialEq)]
pub struct LikertStart {
    /// The world the items are driven in (names the features).
    pub world: WorldModel,
    /// The items, in blinded order.
    pub items: Vec<LikertItem>,
    /// The ratings already given (a resumed session): the first items', in order.
    pub given: Vec<u8>,
    /// Perturbations not shown: no visible difference from w*'s trajectory.
    pub dropped: Vec<(String, Condition)>,
}

/// The engine, the journal and the session's plan.
pub struct EngineTask {
    pub engine: Elicitation,
    pub log: Box<dyn SessionLog + Send>,
    pub total: usize,
    pub scenarios: Vec<NamedScenario>,
    likert: Vec<LikertItem>,
    /// The query the journal holds unanswered (a resumed session): not recorded twice.
    already_shown: Option<Query>,
    /// The journal records the start of the Likert phase (a resumed session), and these
    /// ratings of it.
    likert_begun: bool,
    given: Vec<LikertRecord>,
}

impl EngineTask {
    pub fn new(
        engine: Elicitation,
        log: Box<dyn SessionLog + Send>,
        total: usize,
        scenarios: Vec<NamedScenario>,
        already_shown: Option<Query>,
    ) -> Self {
        EngineTask {
            engine,
            log,
            total,
            scenarios,
            likert: Vec::new(),
            already_shown,
            likert_begun: false,
            given: Vec::new(),
        }
    }

    /// A session whose journal has begun the Likert phase in `scenarios` and holds the ratings
    /// `given`: no more queries, and the phase resumes at the first unrated item.
    pub fn resuming_likert(
        mut self,
        scenarios: Option<Vec<NamedScenario>>,
        given: Vec<LikertRecord>,
    ) -> Self {
        self.total = self.engine.answers();
        if let Some(s) = scenarios {
            self.scenarios = s;
        }
        self.likert_begun = true;
        self.given = given;
        self
    }

    fn record(&mut self, e: &Event) -> Result<(), Reply> {
        self.log.record(e).map_err(journal_failed)
    }

    /// The next query, or the Likert items once every answer is in.
    fn next(&mut self, previous: Option<(Answer, f64)>) -> Result<Reply, Reply> {
        if self.engine.answers() >= self.total {
            if !self.likert_begun {
                self.record(&Event::Phase {
                    phase: "likert".into(),
                    scenarios: Some(self.scenarios.clone()),
                })?;
                self.likert_begun = true;
            }
            let cfg = self.engine.config();
            let learned = self.engine.samples().mean();
            let plan = build_items(
                &cfg.world,
                &cfg.bounds,
                &self.scenarios,
                &learned,
                cfg.seed,
                &cfg.synthesis.planner,
                cfg.likert_visibility,
            );
            plan.check_given(&self.given)
                .map_err(|e| Reply::Failed(format!("cannot resume the ratings: {e}")))?;
            self.likert = plan.items.clone();
            return Ok(Reply::Likert(Box::new(LikertStart {
                world: self.engine.config().world.model,
                items: plan.items,
                given: self.given.iter().map(|r| r.rating).collect(),
                dropped: plan.dropped,
            })));
        }
        let index = self.engine.answers() + 1;
        let (mean, sd) = self.engine.samples().mean_and_sd();
        let query = self.engine.next_query().clone();
        let timing = self.engine.timing();
        self.log
            .record_shown(index, &query, timing, &mut self.already_shown)
            .map_err(journal_failed)?;
        let information_bits = self.engine.expect(&query).information_bits;
        let shown = query.trajectories(&self.engine.config().world);
        let informative = self
            .engine
            .history()
            .filter(|(_, a)| *a != crate::reward::Answer::Skip)
            .count();
        Ok(Reply::Query(Box::new(QueryView {
            index,
            informative,
            world: self.engine.config().world.model,
            other: shown.other,
            a: shown.a,
            b: shown.b,
            query,
            mean,
            sd,
            synth_ms: timing.total_ms(),
            information_bits,
            previous,
        })))
    }

    /// Handle one request.
    pub fn handle(&mut self, request: Request) -> Reply {
        let result = match request {
            Request::Start => self.next(None),
            Request::Answer {
                answer,
                response_ms,
            } if self.engine.pending().is_some() => {
                let index = self.engine.answers() + 1;
                let probability = self
                    .engine
                    .pending()
                    .map(|q| self.engine.expect(q).probability(answer));
                self.engine.answer(answer);
                let mean = self.engine.samples().mean();
                self.record(&Event::Answer {
                    index,
                    answer,
                    response_ms,
                    posterior_mean: mean,
                    m: None,
                    probability,
                })
                .and_then(|_| self.next(probability.map(|p| (answer, p))))
            }
            // An answer with no query shown (the Likert phase, or a failed start) is refused:
            // the journal must never hold an answer without its query.
            Request::Answer { .. } => Ok(Reply::Failed("no query to answer".into())),
            Request::Undo => {
                let index = self.engine.answers();
                if self.engine.undo().is_none() {
                    return Reply::NothingToUndo;
                }
                self.record(&Event::Undo { index })
                    .and_then(|_| self.next(None))
            }
            Request::StopAsking => {
                self.total = self.engine.answers().max(1);
                self.next(None)
            }
            Request::Rate {
                index,
                rating,
                response_ms,
            } => match self.likert.get(index) {
                Some(item) => {
                    let rec = item.record(index, rating, response_ms);
                    self.record(&Event::Likert(rec)).map(|_| Reply::Recorded)
                }
                None => Ok(Reply::Recorded),
            },
            Request::UndoRating { index } => self
                .record(&Event::LikertUndo { item: index + 1 })
                .map(|_| Reply::Recorded),
            Request::Finish => self
                .record(&Event::Phase {
                    phase: "summary".into(),
                    scenarios: None,
                })
                .and_then(|_| {
                    self.record(&Event::End {
                        answers: self.engine.answers(),
                    })
                })
                .map(|_| Reply::Recorded),
        };
        result.unwrap_or_else(|e| e)
    }
}

fn journal_failed(err: std::io::Error) -> Reply {
    Reply::Failed(format!("cannot write the session journal: {err}"))
}

/// An [`EngineTask`] on its own thread.
pub struct Worker {
    pub requests: Sender<Request>,
    pub replies: Receiver<Reply>,
    handle: Option<JoinHandle<()>>,
    /// Closed when the worker's thread ends.
    finished: Receiver<()>,
}

/// How long quitting waits for a request in progress (a journal line takes milliseconds; a
/// query being synthesized may take much longer and is not waited for).
pub const SHUTDOWN_WAIT: std::time::Duration = std::time::Duration::from_secs(2);

impl Worker {
    pub fn spawn(mut task: EngineTask) -> Self {
        let (req_tx, req_rx) = channel::<Request>();
        let (rep_tx, rep_rx) = channel::<Reply>();
        let (done_tx, done_rx) = channel::<()>();
        let handle = std::thread::spawn(move || {
            for r in req_rx {
                if rep_tx.send(task.handle(r)).is_err() {
                    break;
                }
            }
            drop(done_tx);
        });
        Worker {
            requests: req_tx,
            replies: rep_rx,
            handle: Some(handle),
            finished: done_rx,
        }
    }

    /// Stop taking requests; wait up to [`SHUTDOWN_WAIT`] for the one in progress (a journal
    /// line is then complete). A worker still busy after that (a long synthesis) is left to the
    /// process's exit: every answer is already journalled, and a line cut mid-write is a torn
    /// last line, which reading tolerates. So quitting never hangs.
    pub fn shutdown(mut self) {
        let (dead, _) = channel();
        self.requests = dead;
        let ended = matches!(
            self.finished.recv_timeout(SHUTDOWN_WAIT),
            Err(std::sync::mpsc::RecvTimeoutError::Disconnected)
        );
        if let Some(h) = self.handle.take()
            && ended
        {
            let _ = h.join();
        }
    }
}
