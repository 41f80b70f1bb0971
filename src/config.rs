//! Configuration: `config.toml` (every knob, with the same defaults compiled in), checked into a
//! [`ValidConfig`] before use. Errors name the file, the line and the key.

use crate::elicit::EngineConfig;
use crate::input_error::{InputError, line_of_key};
use crate::optim;
use crate::query::{Acquisition, Method, SynthesisConfig};
use crate::reward::{AnswerModel, Param, SamplerConfig, UpdateRule, Weights, norm};
use crate::teacher::Teacher;
use crate::world::{Dynamics, Road, World, WorldModel};
use serde::{Deserialize, Serialize};
use std::path::Path;

/// The original code's w_true (auto.py `W`) in the paper's order: road boundary, lanes, speed,
/// heading, collision (the paper world's five; the sixth entry is the padding 0).
pub const PAPER_W_TRUE: Weights = [
    -0.09797175,
    0.16396617,
    -0.11460562,
    0.87186561,
    -0.43615655,
    0.0,
];

/// The road world's default w_true: a driver who stays on the road and in a lane centre, drives
/// along the road at a moderate speed a little above 0.5, and keeps clear of the other car
/// (road boundary, lanes, speed, heading, collision, speed deviation; normalised when checked).
pub const ROAD_W_TRUE: Weights = [-0.35, 0.35, 0.1, 0.3, -0.7, -0.4];

/// The default w_true of a world, as written in config.toml.
pub fn default_w_true(model: WorldModel) -> Weights {
    match model {
        WorldModel::Paper => PAPER_W_TRUE,
        WorldModel::Road => ROAD_W_TRUE,
    }
}

/// The whole configuration as written in a file (unchecked).
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct Config {
    pub world: WorldSection,
    pub posterior: PosteriorSection,
    pub synthesis: SynthesisSection,
    pub oracle: OracleSection,
    pub tui: TuiSection,
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct WorldSection {
    /// `road` (drivepref's default) or `paper` (the original world, exactly). A journal of
    /// format 1 (before the road world) has no `model` key: it is the paper's
    /// ([`Config::upgrade_from_format`]).
    pub model: String,
    pub dt: f64,
    pub friction: f64,
}

impl Default for WorldSection {
    fn default() -> Self {
        let d = Dynamics::default();
        WorldSection {
            model: WorldModel::Road.name().into(),
            dt: d.dt,
            friction: d.friction,
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct PosteriorSection {
    pub update: String,
    pub beta: f64,
    pub learn_beta: bool,
    pub beta_log_sd: f64,
    pub tie_margin: f64,
    pub learn_tie_margin: bool,
    pub tie_margin_log_sd: f64,
    pub lapse: f64,
    pub samples: usize,
    pub burn_in: usize,
    pub thin: usize,
    pub adapt_interval: usize,
    pub initial_sd: f64,
}

impl Default for PosteriorSection {
    /// drivepref's defaults, the best combination measured (README, "Asking fewer questions"):
    /// the logistic model (eq. 8) with β = 70, ties with δ = 1, a 5 % lapse (re-measured in the road
    /// world; README, "Asking fewer questions"), and a shorter
    /// chain (M = 1000, thin 5, burn-in 500), which information gain needs no more than.
    fn default() -> Self {
        PosteriorSection {
            update: UpdateRule::Logistic.name().into(),
            beta: 70.0,
            learn_beta: false,
            beta_log_sd: 1.0,
            tie_margin: 1.0,
            learn_tie_margin: false,
            tie_margin_log_sd: 1.0,
            lapse: 0.05,
            samples: 1000,
            burn_in: 500,
            thin: 5,
            ..PosteriorSection::paper()
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct SynthesisSection {
    pub acquisition: String,
    pub restarts: usize,
    pub max_iters: u64,
    pub tol_grad: f64,
    pub tol_cost: f64,
    pub planner_max_iters: u64,
    pub candidates: usize,
    /// Robust multi-start planning of synthesis starts (absent, i.e. false, in format-1
    /// journals).
    pub robust_starts: bool,
}

impl Default for SynthesisSection {
    fn default() -> Self {
        let s = SynthesisConfig::default();
        SynthesisSection {
            // Measured best (README): the paper's volume removal is one preset away.
            acquisition: Acquisition::Information.name().into(),
            restarts: s.restarts,
            max_iters: s.optimizer.max_iters,
            tol_grad: s.optimizer.tol_grad,
            tol_cost: s.optimizer.tol_cost,
            planner_max_iters: s.planner.max_iters,
            candidates: s.candidates,
            robust_starts: true,
        }
    }
}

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
}

impl Default for OracleSection {
    fn default() -> Self {
        OracleSection {
            method: Method::Active.name().into(),
            teacher: "ideal".into(),
            w_true: crate::reward::wire::shown(&default_w_true(WorldModel::Road)).to_vec(),
            queries: 200,
            seed: 1,
            likert: false,
            teacher_timeout_s: 30.0,
        }
    }
}

#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, default)]
pub struct TuiSection {
    pub queries: usize,
    pub plot: String,
    pub stop_below_bits: f64,
}

impl Default for TuiSection {
    fn default() -> Self {
        TuiSection {
            queries: 20,
            plot: "ascii".into(),
            stop_below_bits: 0.05,
        }
    }
}

/// How the TUI draws lane plots.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum PlotStyle {
    Ascii,
    Braille,
}

impl PlotStyle {
    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "ascii" => Some(PlotStyle::Ascii),
            "braille" => Some(PlotStyle::Braille),
            _ => None,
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
    pub teacher_timeout: std::time::Duration,
}

/// Settings of the interactive TUI.
#[derive(Clone, Debug, PartialEq)]
pub struct TuiConfig {
    pub queries: usize,
    pub plot: PlotStyle,
    /// Suggest stopping once the best next query is expected to teach less than this (bits).
    pub stop_below_bits: f64,
}

/// A checked configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct ValidConfig {
    pub engine: EngineConfig,
    pub oracle: OracleConfig,
    pub tui: TuiConfig,
    /// The configuration it was checked from (as recorded in session files).
    pub raw: Config,
}

/// Parse `--w-true`-style text: 5 (paper world) or 6 (road world) comma-separated numbers, not
/// all zero; normalised. The count is checked against the world when the config is validated.
pub fn parse_weights(s: &str) -> Result<Weights, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if !(5..=6).contains(&parts.len()) {
        return Err(format!(
            "expected 6 comma-separated numbers (road boundary, lanes, speed, heading, collision, \
             speed deviation; 5 without the last in the paper world), got {}",
            parts.len()
        ));
    }
    let mut w = Vec::with_capacity(parts.len());
    for p in &parts {
        w.push(
            p.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| format!("`{p}` is not a number"))?,
        );
    }
    normalized(&w)
}

/// Five or six finite weights, not all zero, scaled to unit norm.
pub fn normalized(w: &[f64]) -> Result<Weights, String> {
    let arr: Weights = crate::reward::wire::from_slice(w)
        .map_err(|_| format!("needs 6 weights (5 in the paper world), got {}", w.len()))?;
    if arr.iter().any(|x| !x.is_finite()) {
        return Err("weights must be finite numbers".into());
    }
    // Scaled by the largest entry first, so that [1e300, 0, 0, 1e300, 0] is not lost to an
    // overflowing norm.
    let largest = arr.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if largest == 0.0 {
        return Err("weights must not all be zero".into());
    }
    let scaled = arr.map(|x| x / largest);
    let n = norm(&scaled);
    Ok(scaled.map(|x| x / n))
}

pub use crate::range::Range;

/// The range of every numeric setting: each keeps a run finite and finishing (a dt of 9e18 or a
/// friction of 1e20 made the planner's line search loop; 10^14 samples aborted on allocation).
/// README's "Configuration" lists them.
pub mod ranges {
    use super::Range;
    /// Seconds per step (the original 0.2).
    pub const DT: Range = Range::above(0.0, 1.0);
    pub const FRICTION: Range = Range::closed(0.0, 10.0);
    /// Rationality β (the road world's 70; the paper's 1).
    pub const BETA: Range = Range::above(0.0, 10_000.0);
    pub const LOG_SD: Range = Range::above(0.0, 10.0);
    /// |w·ψ| ≤ 2 for unit w and clipped ψ: a larger margin makes every answer a tie.
    pub const TIE_MARGIN: Range = Range::closed(0.0, 2.0);
    pub const SAMPLES: Range = Range::closed(1.0, 100_000.0);
    pub const BURN_IN: Range = Range::closed(0.0, 1_000_000.0);
    pub const THIN: Range = Range::closed(1.0, 1_000.0);
    pub const ADAPT_INTERVAL: Range = Range::closed(1.0, 1_000_000.0);
    pub const INITIAL_SD: Range = Range::above(0.0, 10.0);
    /// burn_in + samples × thin per query (the paper's 21,000).
    pub const MAX_SAMPLER_STEPS: f64 = 10_000_000.0;
    pub const ITERS: Range = Range::closed(1.0, 100_000.0);
    pub const CANDIDATES: Range = Range::closed(1.0, 100_000.0);
    pub const TOLERANCE: Range = Range::closed(0.0, 1.0);
    /// Queries of a run or a session.
    pub const QUERIES: Range = Range::closed(1.0, 100_000.0);
    /// The information of one answer is at most log2(3) bits.
    pub const STOP_BELOW_BITS: Range = Range::closed(0.0, 2.0);
    /// Runs per arm of an experiment.
    pub const RUNS: Range = Range::closed(1.0, 100_000.0);
}

/// The named presets of `--preset`.
pub const PRESETS: [&str; 2] = ["default", "paper"];

impl PosteriorSection {
    /// The paper's: eq. 14, β = 1, strict answers, no lapse, M = 2000, thin 10, burn-in 1000.
    pub fn paper() -> Self {
        let s = SamplerConfig::default();
        PosteriorSection {
            update: UpdateRule::Hinge.name().into(),
            beta: 1.0,
            learn_beta: false,
            beta_log_sd: 1.0,
            tie_margin: 0.0,
            learn_tie_margin: false,
            tie_margin_log_sd: 1.0,
            lapse: 0.0,
            samples: s.samples,
            burn_in: s.burn_in,
            thin: s.thin,
            adapt_interval: s.adapt_interval,
            initial_sd: s.initial_sd,
        }
    }
}

impl Config {
    /// Set the learner's settings (answer model, acquisition, sampler) to those of a preset;
    /// everything else (world, oracle, TUI, synthesis limits) stays. Err names the presets.
    pub fn apply_preset(&mut self, name: &str) -> Result<(), String> {
        // The learner's settings a preset fixes: the world, the answer model, the sampler, the
        // acquisition and the planning of synthesis starts.
        let (model, posterior, acquisition, robust, method) = match name {
            // The paper's exact method and world (Sec. IV–VI, and the original code's sampler
            // settings and single-start planning).
            "paper" => (
                WorldModel::Paper,
                PosteriorSection::paper(),
                Acquisition::Volume.name().into(),
                false,
                Method::Active,
            ),
            // drivepref's defaults: the road world and the best combination measured (README).
            "default" => (
                WorldModel::Road,
                PosteriorSection::default(),
                SynthesisSection::default().acquisition,
                true,
                Method::Active,
            ),
            _ => {
                return Err(format!(
                    "unknown preset `{name}`: expected {}",
                    PRESETS.join(" or ")
                ));
            }
        };
        if self.world.model != model.name() {
            // w_true has one weight per feature of the world: the new world's default.
            self.oracle.w_true = crate::reward::wire::shown(&default_w_true(model)).to_vec();
            self.world.model = model.name().into();
        }
        self.posterior = posterior;
        self.synthesis.acquisition = acquisition;
        self.synthesis.robust_starts = robust;
        self.oracle.method = method.name().into();
        Ok(())
    }

    /// A journal header's config as the program that wrote it meant it: format 1 predates the
    /// road world and the robust planner (its config has neither key; it ran the paper's world
    /// with single-start planning).
    pub fn upgrade_from_format(&mut self, format: u32) {
        if format < 2 {
            self.world.model = WorldModel::Paper.name().into();
            self.synthesis.robust_starts = false;
        }
    }

    /// The compiled-in defaults of the program that wrote journal format `format`: what a key
    /// its header's config leaves out meant then. Format 1 (before the road world, git
    /// cacb60b^): the paper's world and w_true, single-start planning, the logistic model with
    /// β = 30 and a 10 % lapse. Formats 2 and 3: today's.
    pub fn defaults_of_format(format: u32) -> Config {
        let mut cfg = Config::default();
        if format < 2 {
            cfg.world.model = WorldModel::Paper.name().into();
            cfg.posterior.beta = 30.0;
            cfg.posterior.lapse = 0.1;
            cfg.synthesis.robust_starts = false;
            cfg.oracle.w_true = crate::reward::wire::shown(&PAPER_W_TRUE).to_vec();
        }
        cfg
    }

    /// Read and parse a config file (not yet checked).
    pub fn load(path: &Path) -> Result<(Config, String), InputError> {
        let shown = path.display().to_string();
        let text = crate::input_error::read_regular_text(path)?;
        let cfg = Config::parse_text(&shown, &text)?;
        Ok((cfg, text))
    }

    /// Parse config text (not yet checked); `source` names it in errors.
    pub fn parse_text(source: &str, text: &str) -> Result<Config, InputError> {
        toml::from_str(text).map_err(|e| InputError::from_toml(source, text, &e))
    }

    /// Check every value. `source` and `text` locate errors (text may be empty for defaults).
    pub fn validate(&self, source: &str, text: &str) -> Result<ValidConfig, InputError> {
        let err = |section: &str, key: &str, msg: String| {
            let mut e = InputError::new(source, msg).with_key(format!("{section}.{key}"));
            if let Some(line) = line_of_key(text, section, key) {
                e = e.at_line(line);
            }
            e
        };
        // Every number has a range a run can finish in (README, "Configuration"); the lower
        // end is open for `(lo` and closed for `[lo`.
        let within = |section: &str, key: &str, v: f64, range: Range| {
            if range.contains(v) {
                Ok(())
            } else {
                Err(err(section, key, format!("must be in {range}, got {v}")))
            }
        };
        let w = &self.world;
        let world_model = WorldModel::parse(&w.model).ok_or_else(|| {
            err(
                "world",
                "model",
                format!("unknown world model `{}`: expected road or paper", w.model),
            )
        })?;
        within("world", "dt", w.dt, ranges::DT)?;
        within("world", "friction", w.friction, ranges::FRICTION)?;
        let p = &self.posterior;
        let rule = UpdateRule::parse(&p.update).ok_or_else(|| {
            err(
                "posterior",
                "update",
                format!(
                    "unknown update `{}`: expected hinge (eq. 14) or logistic (eq. 8)",
                    p.update
                ),
            )
        })?;
        within("posterior", "beta", p.beta, ranges::BETA)?;
        within("posterior", "beta_log_sd", p.beta_log_sd, ranges::LOG_SD)?;
        within(
            "posterior",
            "tie_margin_log_sd",
            p.tie_margin_log_sd,
            ranges::LOG_SD,
        )?;
        within("posterior", "tie_margin", p.tie_margin, ranges::TIE_MARGIN)?;
        if p.learn_tie_margin && p.tie_margin <= 0.0 {
            return Err(err(
                "posterior",
                "tie_margin",
                "must be > 0 when learn_tie_margin = true (it is the prior median)".into(),
            ));
        }
        if !(p.lapse.is_finite() && (0.0..1.0).contains(&p.lapse)) {
            return Err(err(
                "posterior",
                "lapse",
                format!("must be in [0, 1), got {}", p.lapse),
            ));
        }
        if rule == UpdateRule::Hinge && (p.tie_margin > 0.0 || p.learn_tie_margin) {
            return Err(err(
                "posterior",
                "tie_margin",
                "needs update = \"logistic\": the hinge (eq. 14) has no tie model".into(),
            ));
        }
        let param = |value: f64, learn: bool, log_sd: f64| {
            if learn {
                Param::Learned {
                    median: value,
                    log_sd,
                }
            } else {
                Param::Fixed(value)
            }
        };
        let model = AnswerModel {
            rule,
            beta: param(p.beta, p.learn_beta, p.beta_log_sd),
            delta: param(p.tie_margin, p.learn_tie_margin, p.tie_margin_log_sd),
            lapse: p.lapse,
        };
        within("posterior", "samples", p.samples as f64, ranges::SAMPLES)?;
        within("posterior", "burn_in", p.burn_in as f64, ranges::BURN_IN)?;
        within("posterior", "thin", p.thin as f64, ranges::THIN)?;
        within(
            "posterior",
            "adapt_interval",
            p.adapt_interval as f64,
            ranges::ADAPT_INTERVAL,
        )?;
        within("posterior", "initial_sd", p.initial_sd, ranges::INITIAL_SD)?;
        let steps = p.burn_in as f64 + p.samples as f64 * p.thin as f64;
        if steps > ranges::MAX_SAMPLER_STEPS {
            return Err(err(
                "posterior",
                "samples",
                format!(
                    "burn_in + samples × thin is {steps} sampler steps per query, more than {}",
                    ranges::MAX_SAMPLER_STEPS
                ),
            ));
        }
        let s = &self.synthesis;
        let acquisition = Acquisition::parse(&s.acquisition).ok_or_else(|| {
            err(
                "synthesis",
                "acquisition",
                format!(
                    "unknown acquisition `{}`: expected volume (eq. 9) or information",
                    s.acquisition
                ),
            )
        })?;
        if !acquisition.fits(rule) {
            return Err(err(
                "synthesis",
                "acquisition",
                "information needs posterior.update = \"logistic\": the hinge is not a probability"
                    .into(),
            ));
        }
        within("synthesis", "max_iters", s.max_iters as f64, ranges::ITERS)?;
        within(
            "synthesis",
            "planner_max_iters",
            s.planner_max_iters as f64,
            ranges::ITERS,
        )?;
        within(
            "synthesis",
            "candidates",
            s.candidates as f64,
            ranges::CANDIDATES,
        )?;
        if s.restarts > 1000 {
            return Err(err(
                "synthesis",
                "restarts",
                format!("must be ≤ 1000, got {}", s.restarts),
            ));
        }
        within("synthesis", "tol_grad", s.tol_grad, ranges::TOLERANCE)?;
        within("synthesis", "tol_cost", s.tol_cost, ranges::TOLERANCE)?;
        let o = &self.oracle;
        let method = Method::parse(&o.method).ok_or_else(|| {
            err(
                "oracle",
                "method",
                format!(
                    "unknown method `{}`: expected plausible, active (or synthesis), non-active or non-synthesis",
                    o.method
                ),
            )
        })?;
        let teacher = Teacher::parse(&o.teacher).map_err(|m| err("oracle", "teacher", m))?;
        if !(o.teacher_timeout_s > 0.0 && o.teacher_timeout_s <= 86_400.0) {
            return Err(err(
                "oracle",
                "teacher_timeout_s",
                format!(
                    "{} is not a number of seconds in (0, 86400]",
                    o.teacher_timeout_s
                ),
            ));
        }
        let w_true = normalized(&o.w_true).map_err(|m| err("oracle", "w_true", m))?;
        let world = World {
            model: world_model,
            dynamics: Dynamics {
                dt: w.dt,
                friction: w.friction,
            },
            road: Road::default(),
        };
        let d = world.feature_count();
        if o.w_true.len() != d {
            return Err(err(
                "oracle",
                "w_true",
                format!(
                    "needs {d} weights for world.model = \"{}\" ({}), got {}",
                    world_model.name(),
                    world.feature_names().join(", "),
                    o.w_true.len()
                ),
            ));
        }
        within("oracle", "queries", o.queries as f64, ranges::QUERIES)?;
        let t = &self.tui;
        within("tui", "queries", t.queries as f64, ranges::QUERIES)?;
        within(
            "tui",
            "stop_below_bits",
            t.stop_below_bits,
            ranges::STOP_BELOW_BITS,
        )?;
        let plot = PlotStyle::parse(&t.plot).ok_or_else(|| {
            err(
                "tui",
                "plot",
                format!("unknown plot `{}`: expected ascii or braille", t.plot),
            )
        })?;
        let optimizer = optim::Settings {
            max_iters: s.max_iters,
            tol_grad: s.tol_grad,
            tol_cost: s.tol_cost,
            ..optim::Settings::default()
        };
        Ok(ValidConfig {
            engine: EngineConfig {
                bounds: world.bounds(),
                world,
                model,
                sampler: SamplerConfig {
                    samples: p.samples,
                    burn_in: p.burn_in,
                    thin: p.thin,
                    adapt_interval: p.adapt_interval,
                    initial_sd: p.initial_sd,
                },
                synthesis: SynthesisConfig {
                    acquisition,
                    restarts: s.restarts,
                    optimizer,
                    planner: optim::Settings {
                        max_iters: s.planner_max_iters,
                        ..optimizer
                    },
                    candidates: s.candidates,
                    robust_starts: s.robust_starts,
                },
                method,
                space: crate::query::QuerySpace::Trajectories,
                seed: o.seed,
                likert_visibility: crate::likert::Visibility::default(),
            },
            oracle: OracleConfig {
                teacher,
                w_true,
                queries: o.queries,
                likert: o.likert,
                teacher_timeout: std::time::Duration::from_secs_f64(o.teacher_timeout_s),
            },
            tui: TuiConfig {
                queries: t.queries,
                plot,
                stop_below_bits: t.stop_below_bits,
            },
            raw: self.clone(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn shipped() -> (Config, String) {
        Config::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("config.toml")).expect("loads")
    }

    #[test]
    fn shipped_file_equals_compiled_defaults() {
        let (cfg, text) = shipped();
        assert_eq!(cfg, Config::default());
        let v = cfg.validate("config.toml", &text).expect("valid");
        assert_eq!(v.engine, EngineConfig::default());
        // Every knob of the file is documented by a comment above or beside it.
        for (i, line) in text.lines().enumerate() {
            let l = line.trim();
            if l.contains('=') && !l.starts_with('#') {
                let prev = text.lines().nth(i.wrapping_sub(1)).unwrap_or("");
                assert!(
                    l.contains('#') || prev.trim().starts_with('#'),
                    "undocumented: {l}"
                );
            }
        }
    }

    #[test]
    fn errors_name_line_and_key() {
        let (_, text) = shipped();
        let cases = [
            (
                text.replace("thin = 5", "thin = 5\nthinn = 3"),
                "posterior.thinn",
            ),
            (
                text.replace("samples = 1000", "samples = \"many\""),
                "posterior.samples",
            ),
            (
                text.replace("samples = 1000", "samples = -5"),
                "posterior.samples",
            ),
            (
                text.replace("samples = 1000", "samples = 0"),
                "posterior.samples",
            ),
            (
                text.replace("method = \"active\"", "method = \"passive\""),
                "oracle.method",
            ),
        ];
        for (bad, key) in cases {
            let result = toml::from_str::<Config>(&bad)
                .map_err(|e| InputError::from_toml("c.toml", &bad, &e))
                .and_then(|c| c.validate("c.toml", &bad));
            let e = result.expect_err(key);
            assert_eq!(e.key.as_deref(), Some(key), "{e}");
            let line = e.line.expect("line");
            assert!(
                bad.lines()
                    .nth(line - 1)
                    .unwrap_or("")
                    .contains(key.rsplit('.').next().unwrap_or("")),
                "{e}"
            );
        }
    }

    #[test]
    fn weights_parse_and_normalise() {
        let w = parse_weights("0, 0, 0, 2, 0").expect("ok");
        assert_eq!(w, [0.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
        let w = parse_weights("0, 0, 0, 0, 0, -3").expect("ok");
        assert_eq!(w, [0.0, 0.0, 0.0, 0.0, 0.0, -1.0]);
        assert!(parse_weights("1,2,3").is_err());
        assert!(parse_weights("1,2,3,4,5,6,7").is_err());
        assert!(parse_weights("1,2,3,x,5").is_err());
        assert!(parse_weights("0,0,0,0,0").is_err());
        assert!((norm(&PAPER_W_TRUE) - 1.0).abs() < 1e-6);
    }
}
