//! The `[oracle]` section of `config.toml`: a simulated teacher's run (the query method, the
//! teacher, the hidden w_true, the number of queries, the seed, the Likert phase, an external
//! teacher's reply timeout), with its checks.

use super::Teacher;
use crate::query::Method;
use crate::range::Range;
use crate::reward::{Weights, normalized};
use crate::setting::{ORACLE_QUERIES, SettingError, within};
use crate::world::World;
use crate::world::settings::default_w_true;
use serde::{Deserialize, Serialize};
use std::time::Duration;

/// Seconds an external teacher may take for one reply.
pub const TEACHER_TIMEOUT_S: Range = Range::above(0.0, 86_400.0);

/// An external teacher's reply timeout in seconds, checked: the message every face reports.
pub fn teacher_timeout(seconds: f64) -> Result<Duration, String> {
    if TEACHER_TIMEOUT_S.contains(seconds) {
        Ok(Duration::from_secs_f64(seconds))
    } else {
        Err(format!(
            "{seconds} is not a number of seconds in {TEACHER_TIMEOUT_S}"
        ))
    }
}

/// `[oracle]` as written (unchecked).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct OracleSection {
    pub method: String,
    pub teacher: String,
    pub w_true: Vec<f64>,
    pub queries: usize,
    pub seed: u64,
    /// Run the Likert phase after the queries, the teacher rating each trajectory.
    pub likert: bool,
    /// Seconds to wait for each reply of an external (`exec:`) teacher.
    pub teacher_timeout_s: f64,
    /// `drivepref oracle` measures the relative reward after every this many answers as well
    /// as after the last (0: after the last only). Each measurement plans the estimate in every
    /// built-in scenario (about 70 ms in the road world), so a curve costs time: the road
    /// world's default is 0; `--preset paper` and `road-6` measure every 10, as before.
    pub relative_every: usize,
}

impl Default for OracleSection {
    fn default() -> Self {
        OracleSection {
            method: Method::Plausible.name().into(),
            teacher: "ideal".into(),
            w_true: crate::reward::wire::shown(&default_w_true(crate::world::WorldModel::Road))
                .to_vec(),
            queries: 200,
            seed: crate::rng::DEFAULT_SEED,
            likert: false,
            teacher_timeout_s: 30.0,
            relative_every: 0,
        }
    }
}

/// Settings of a headless oracle run.
#[derive(Clone, Debug, PartialEq)]
pub struct OracleConfig {
    pub teacher: Teacher,
    pub w_true: Weights,
    pub queries: usize,
    pub likert: bool,
    pub teacher_timeout: Duration,
    /// See [`OracleSection::relative_every`].
    pub relative_every: usize,
}

/// The checked `[oracle]`: the run's settings, and the method and seed the engine takes.
#[derive(Clone, Debug, PartialEq)]
pub struct OracleSettings {
    pub method: Method,
    pub seed: u64,
    pub oracle: OracleConfig,
}

impl OracleSection {
    /// The run these settings describe in `world`: w_true has one weight per feature.
    pub fn check(&self, world: &World) -> Result<OracleSettings, SettingError> {
        let method = Method::named(&self.method).map_err(|m| SettingError::new("method", m))?;
        let teacher = Teacher::parse(&self.teacher).map_err(|m| SettingError::new("teacher", m))?;
        let teacher_timeout = teacher_timeout(self.teacher_timeout_s)
            .map_err(|m| SettingError::new("teacher_timeout_s", m))?;
        let w_true = normalized(&self.w_true).map_err(|m| SettingError::new("w_true", m))?;
        let d = world.feature_count();
        if self.w_true.len() != d {
            return Err(SettingError::new(
                "w_true",
                format!(
                    "needs {d} weights for world.model = \"{}\" ({}), got {}",
                    world.model.name(),
                    world.feature_names().join(", "),
                    self.w_true.len()
                ),
            ));
        }
        within("queries", self.queries as f64, ORACLE_QUERIES)?;
        within("relative_every", self.relative_every as f64, ORACLE_QUERIES)?;
        Ok(OracleSettings {
            method,
            seed: self.seed,
            oracle: OracleConfig {
                teacher,
                w_true,
                queries: self.queries,
                likert: self.likert,
                teacher_timeout,
                relative_every: self.relative_every,
            },
        })
    }
}
