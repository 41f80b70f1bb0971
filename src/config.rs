//! Configuration: `config.toml` (every knob, with the same defaults compiled in), checked into a
//! [`ValidConfig`] before use. Errors name the file, the line and the key.
//!
//! This module only composes: each layer owns its section, with its defaults, ranges and checks
//! ([`WorldSection`], [`PosteriorSection`], [`SynthesisSection`], [`OracleSection`],
//! [`TuiSection`]); here they are read from TOML, checked in order, and their errors located.
//! Presets and the defaults of older journal formats are written here too.
//!
//! ```
//! use drivepref::config::Config;
//! let cfg = Config::parse_text("my.toml", "[posterior]\nbeta = 30.0\n").unwrap();
//! let valid = cfg.validate("my.toml", "").unwrap();
//! assert_eq!(valid.engine.world.model.name(), "road");
//! let bad = Config::parse_text("my.toml", "[posterior]\nbeta = -1\n").unwrap();
//! let e = bad.validate("my.toml", "[posterior]\nbeta = -1\n").unwrap_err();
//! assert_eq!(e.to_string(), "my.toml:2: posterior.beta: must be in (0, 10000], got -1");
//! ```

use crate::elicit::EngineConfig;
use crate::input_error::{InputError, line_of_key};
use crate::query::{Acquisition, Method, QuerySpace};
use crate::setting::SettingError;
use crate::world::WorldModel;
use crate::world::road_features::Roughness;
use serde::{Deserialize, Serialize};
use std::path::Path;

pub use crate::query::settings::SynthesisSection;
pub use crate::reward::settings::PosteriorSection;
pub use crate::teacher::settings::{OracleConfig, OracleSection};
pub use crate::tui_settings::{PlotStyle, TuiConfig, TuiSection};
pub use crate::world::settings::{
    PAPER_W_TRUE, ROAD_W_TRUE, ROAD6_W_TRUE, WorldSection, default_w_true,
};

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

/// A checked configuration.
#[derive(Clone, Debug, PartialEq)]
pub struct ValidConfig {
    pub engine: EngineConfig,
    pub oracle: OracleConfig,
    pub tui: TuiConfig,
    /// The configuration it was checked from (as recorded in session files).
    pub raw: Config,
}

/// The named presets of `--preset`.
pub const PRESETS: [&str; 3] = ["default", "paper", "road-6"];

/// Where a setting's value came from, for its error: a key a flag set (`oracle.method` by
/// `--method`) is reported as the flag's; any other as the file's, at its line.
#[derive(Clone, Copy, Debug)]
pub struct Origin<'a> {
    /// The file (or `defaults`, `command line`).
    pub source: &'a str,
    /// Its text, to find a key's line (empty for the compiled-in defaults).
    pub text: &'a str,
    /// `(section.key, flag)` of every key a flag set.
    pub flags: &'a [(&'static str, &'static str)],
}

impl Origin<'_> {
    /// The error of `section`'s setting, located.
    pub fn locate(&self, section: &str, e: SettingError) -> InputError {
        let key = format!("{section}.{}", e.key);
        if let Some((_, flag)) = self.flags.iter().find(|(k, _)| *k == key) {
            return InputError::flag(flag, e.message);
        }
        let located = InputError::new(self.source, e.message).with_key(key);
        match line_of_key(self.text, section, e.key) {
            Some(line) => located.at_line(line),
            None => located,
        }
    }
}

impl Config {
    /// Set the learner's settings (answer model, acquisition, sampler) to those of a preset;
    /// everything else (world, oracle, TUI, synthesis limits) stays. Err names the presets.
    pub fn apply_preset(&mut self, name: &str) -> Result<(), String> {
        // The learner's settings a preset fixes: the world, the answer model, the sampler, the
        // acquisition and the planning of synthesis starts; how often `oracle` measures the
        // relative reward (the paper's world and road-6 every 10 answers, as they always did;
        // the road world after the last); and whether the plausible library counts the drives
        // the picture warns about as bad (from format 10; the paper's world and road-6 ask as
        // before, so their presets reproduce earlier releases with any method).
        let (model, posterior, acquisition, robust, method, relative_every, warned_bad) = match name
        {
            // The paper's exact method and world (Sec. IV–VI, and the original code's sampler
            // settings and single-start planning).
            "paper" => (
                WorldModel::Paper,
                PosteriorSection::paper(),
                Acquisition::Volume.name().into(),
                false,
                Method::Active,
                10,
                false,
            ),
            // drivepref's defaults: the road world and the best combination measured
            // (docs/results.md).
            "default" => (
                WorldModel::Road,
                PosteriorSection::default(),
                SynthesisSection::default().acquisition,
                true,
                Method::Plausible,
                0,
                true,
            ),
            // The defaults of journal formats 2–4: the six-feature road world, its unit-ball
            // prior and active synthesis (to compare against, and what old journals ran).
            "road-6" => (
                WorldModel::RoadSix,
                PosteriorSection {
                    chains: 1,
                    ..PosteriorSection::default()
                },
                SynthesisSection::default().acquisition,
                true,
                Method::Active,
                10,
                false,
            ),
            _ => {
                return Err(format!(
                    "unknown preset `{name}`: expected {}",
                    PRESETS.join(" or ")
                ));
            }
        };
        let world_changes = self.world.model != model.name();
        if world_changes {
            // w_true has one weight per feature of the world: the new world's default.
            self.oracle.w_true = crate::reward::wire::shown(&default_w_true(model)).to_vec();
            self.world.model = model.name().into();
        }
        if world_changes || model != WorldModel::Road {
            // Given prior signs have one per feature of their world; the paper's and road-6's
            // priors are theirs exactly.
            self.world.prior_signs.clear();
        }
        self.posterior = posterior;
        self.synthesis.acquisition = acquisition;
        self.synthesis.robust_starts = robust;
        self.synthesis.plausible_warned_bad = warned_bad;
        self.oracle.method = method.name().into();
        self.oracle.relative_every = relative_every;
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
        // Formats 2–4 drove the road world with six features: it is `road-6` now.
        if format < 5 && self.world.model == WorldModel::Road.name() {
            self.world.model = WorldModel::RoadSix.name().into();
        }
    }

    /// The compiled-in defaults of the program that wrote journal format `format`: what a key
    /// its header's config leaves out meant then. Format 1 (before the road world, git
    /// cacb60b^): the paper's world and w_true, single-start planning, the logistic model with
    /// β = 30 and a 10 % lapse. Formats 2–4: the road-6 w_true; formats ≤ 4: one chain; formats
    /// ≤ 5: the squared roughness, and planned drives kept off the other car only; formats ≤ 6: a
    /// prior of five signs, and the drive kept on the road by its centre; formats ≤ 7: the drive
    /// kept clear for its own second only; formats ≤ 9: a plausible library whose bad drives
    /// are those that touch or leave the road only.
    pub fn defaults_of_format(format: u32) -> Config {
        let mut cfg = Config::default();
        if format < 2 {
            cfg.world.model = WorldModel::Paper.name().into();
            cfg.posterior.beta = 30.0;
            cfg.posterior.lapse = 0.1;
            cfg.synthesis.robust_starts = false;
            cfg.oracle.w_true = crate::reward::wire::shown(&PAPER_W_TRUE).to_vec();
        } else if format < 5 {
            cfg.oracle.w_true = crate::reward::wire::shown(&ROAD6_W_TRUE).to_vec();
        }
        if format < 5 {
            // One chain per query until format 5 (no `chains` key).
            cfg.posterior.chains = 1;
        }
        if format < 6 {
            // The squared change until format 6 (no `roughness` key), and only contact a hard
            // limit of the drive planned for a reward (no `keep_on_road` key).
            cfg.world.roughness = Roughness::Squared.name().into();
            cfg.world.keep_on_road = false;
        }
        if format < 7 {
            // The five undisputed signs until format 7 (no `shape_signs` key), and the drive
            // kept on the road by its centre alone (no `keep_body_on_road` key).
            cfg.world.shape_signs = false;
            cfg.world.keep_body_on_road = false;
        }
        if format < 8 {
            // Clear for the drive's own second until format 8 (no `clear_ahead` key).
            cfg.world.clear_ahead = 0.0;
        }
        if format < 10 {
            // Bad drives of the plausible library touch or leave the road until format 10 (no
            // `plausible_warned_bad` key).
            cfg.synthesis.plausible_warned_bad = false;
        }
        cfg
    }

    /// The built-in scenarios a run of world `model` rates and measures in (the Likert phase,
    /// the relative reward, the planner's check), as the program that wrote journal format
    /// `format` had them. From format 9 the `road` world's `head-on-swerve` has its oncoming car
    /// hold its speed (accelerator 0.6 against friction), as the scenario says; before, and in
    /// the paper's world and `road-6` always (their presets reproduce earlier releases exactly),
    /// that car had zero controls and slowed under friction, 0.6 to 0.22 over the second.
    pub fn scenarios_of(
        model: WorldModel,
        format: u32,
    ) -> Vec<crate::world::scenario::NamedScenario> {
        let mut scenarios = crate::world::scenario_file::builtin_scenarios();
        if format < 9 || model != WorldModel::Road {
            for sc in &mut scenarios {
                if sc.name == "head-on-swerve" {
                    sc.scenario.other_controls = [[0.0, 0.0]; crate::world::HORIZON];
                }
            }
        }
        scenarios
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
        self.validate_from(&Origin {
            source,
            text,
            flags: &[],
        })
    }

    /// Check every value, section by section in the file's order; errors are located by
    /// `origin`.
    pub fn validate_from(&self, origin: &Origin<'_>) -> Result<ValidConfig, InputError> {
        let world = self.world.check().map_err(|e| origin.locate("world", e))?;
        let posterior = self
            .posterior
            .check()
            .map_err(|e| origin.locate("posterior", e))?;
        let synthesis = self
            .synthesis
            .check(posterior.model.rule)
            .map_err(|e| origin.locate("synthesis", e))?;
        let run = self
            .oracle
            .check(&world)
            .map_err(|e| origin.locate("oracle", e))?;
        let tui = self.tui.check().map_err(|e| origin.locate("tui", e))?;
        Ok(ValidConfig {
            engine: EngineConfig {
                bounds: world.bounds(),
                world,
                model: posterior.model,
                sampler: posterior.sampler,
                synthesis,
                method: run.method,
                space: QuerySpace::Trajectories,
                seed: run.seed,
                likert_visibility: crate::plot_frame::Visibility::default(),
            },
            oracle: run.oracle,
            tui,
            raw: self.clone(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reward::parse_weights;

    /// `head-on-swerve`'s oncoming car holds its speed in the `road` world from format 9; it
    /// coasts in earlier formats and, always, in the paper's world and `road-6`; the other nine
    /// scenarios are the files' in every case.
    #[test]
    fn the_head_on_car_holds_its_speed_in_the_road_world_from_format_9() {
        let accel = |model, format| {
            let all = Config::scenarios_of(model, format);
            assert_eq!(all.len(), 10);
            let files = crate::world::scenario_file::builtin_scenarios();
            for (a, b) in all.iter().zip(&files) {
                assert_eq!(a.name, b.name);
                if a.name != "head-on-swerve" {
                    assert_eq!(a, b);
                }
            }
            let h = all
                .iter()
                .find(|s| s.name == "head-on-swerve")
                .expect("head-on");
            h.scenario.other_controls.map(|u| u[1])
        };
        assert_eq!(accel(WorldModel::Road, 9), [0.6; 5]);
        assert_eq!(accel(WorldModel::Road, 8), [0.0; 5]);
        assert_eq!(accel(WorldModel::Paper, 9), [0.0; 5]);
        assert_eq!(accel(WorldModel::RoadSix, 9), [0.0; 5]);
    }

    /// Given prior signs are refused unless one per feature and each −1, 0 or 1; `--preset
    /// paper` and `road-6` clear them (their priors exactly), `default` keeps them.
    #[test]
    fn prior_signs_are_checked_and_presets_reproduce_their_priors() {
        let with = |signs: &[i8]| {
            let mut cfg = Config::default();
            cfg.world.prior_signs = signs.to_vec();
            cfg
        };
        let three = [-1, 0, 0, 1, -1, 0, 0, 0, 0, 0];
        for bad in [
            &[-1, 0, 0, 1, -1][..],
            &[-1, 0, 0, 1, -1, 0, 0, 0, 0, 2][..],
        ] {
            let err = with(bad).validate("c.toml", "").expect_err("refused");
            assert!(err.to_string().contains("world.prior_signs"), "{err}");
        }
        for (preset, kept) in [("default", true), ("paper", false), ("road-6", false)] {
            let mut cfg = with(&three);
            cfg.apply_preset(preset).expect("preset");
            assert_eq!(cfg.world.prior_signs.is_empty(), !kept, "{preset}");
            cfg.validate("c.toml", "").expect("valid");
        }
        // Unset, the key is not written: a journal's header reads as before it existed.
        let header = serde_json::to_string(&Config::default()).expect("json");
        assert!(!header.contains("prior_signs"), "{header}");
        assert!(
            serde_json::to_string(&with(&three))
                .expect("json")
                .contains("prior_signs")
        );
    }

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
                text.replace("method = \"plausible\"", "method = \"passive\""),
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
        assert_eq!(w, [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let w = parse_weights("0, 0, 0, 0, 0, -3").expect("ok");
        assert_eq!(w, [0.0, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0]);
        assert!(parse_weights("1,2,3").is_err());
        assert!(parse_weights("1,2,3,4,5,6,7,8,9,10,11").is_err());
        assert!(parse_weights("1,2,3,x,5").is_err());
        assert!(parse_weights("0,0,0,0,0").is_err());
        assert!((crate::reward::norm(&PAPER_W_TRUE) - 1.0).abs() < 1e-6);
    }
}
