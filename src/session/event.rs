//! The journal's lines: a header, then one event per line.
//!
//! Fields named `*_ms` and `created` are timings; everything else is a deterministic function of
//! the header and the answers.

use crate::config::Config;
pub use crate::likert::{LikertRecord, RATING_SCALE};
use crate::query::Query;
use crate::reward::{Answer, Weights};
use serde::{Deserialize, Serialize};

/// The first line of a journal.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Header {
    /// Always `"header"`.
    #[serde(rename = "type")]
    pub kind: String,
    /// Journal format version.
    pub format: u32,
    /// The program that wrote it, e.g. `drivepref 0.1.0`.
    pub program: String,
    /// `run` (a person at the TUI) or `oracle` (a simulated teacher).
    pub mode: String,
    /// The full resolved configuration (the oracle section names method, teacher, w_true, seed).
    pub config: Config,
    /// The seed of every random stream.
    pub seed: u64,
    /// The random generator algorithm.
    pub rng: String,
    /// Number of queries the session was started for.
    pub queries: usize,
    /// Reference answers the posterior started from (`run --prior`), as (ψ, answer) pairs.
    #[serde(default, with = "crate::reward::wire::pairs")]
    pub reference: Vec<(Weights, Answer)>,
    /// UTC date-time the session started (a timing field).
    pub created: String,
}

/// One shown query, with everything needed to redraw and recheck it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct QueryRecord {
    /// 1-based query number (answers so far + 1).
    pub index: usize,
    #[serde(flatten)]
    pub query: Query,
    /// Posterior sampling time before this query (timing).
    pub sample_ms: f64,
    /// Generation time (timing).
    pub generate_ms: f64,
}

/// One line after the header.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(tag = "type", rename_all = "snake_case", deny_unknown_fields)]
pub enum Event {
    /// A query was shown.
    Query(QueryRecord),
    /// The shown query was answered; the posterior mean (and m, with a w_true) after it.
    Answer {
        index: usize,
        answer: Answer,
        /// Time from showing to the answer (timing).
        response_ms: f64,
        #[serde(with = "crate::reward::wire")]
        posterior_mean: Weights,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        m: Option<f64>,
        /// The posterior predictive probability of this answer before it was added.
        #[serde(default, skip_serializing_if = "Option::is_none")]
        probability: Option<f64>,
    },
    /// The last answer was taken back.
    Undo { index: usize },
    /// A Likert rating.
    Likert(LikertRecord),
    /// The last Likert rating (of item `item`, 1-based) was taken back; that item is rated again.
    LikertUndo { item: usize },
    /// The session moved to another phase: `likert` or `summary` (a session starts in the
    /// elicitation, which is never written). The `likert` phase records the scenarios its items
    /// are planned in, so a resume or a verify rebuilds the same items whatever `--scenarios`
    /// says.
    Phase {
        phase: String,
        #[serde(default, skip_serializing_if = "Option::is_none")]
        scenarios: Option<Vec<crate::world::scenario::NamedScenario>>,
    },
    /// The session ended normally.
    End { answers: usize },
}

impl Header {
    /// The header of a new session.
    pub fn new(
        mode: &str,
        config: &crate::config::ValidConfig,
        queries: usize,
        reference: &[crate::reward::Comparison],
    ) -> Self {
        Header {
            kind: "header".into(),
            format: super::FORMAT_VERSION,
            program: format!("drivepref {}", env!("CARGO_PKG_VERSION")),
            mode: mode.into(),
            config: config.raw.clone(),
            seed: config.engine.seed,
            rng: crate::rng::RNG_ALGORITHM.into(),
            queries,
            reference: reference.iter().map(|c| (c.psi, c.answer)).collect(),
            created: super::utc_now(),
        }
    }
}
