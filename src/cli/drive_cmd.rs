//! `drivepref drive --weights FILE|--session J [--scenario NAME|FILE] [--json]`: what the car
//! drives for a learned (or given) reward, drawn as the Likert phase draws it, or as JSON.

use super::CliError;
use super::common::{EngineArgs, OracleOverrides, open_readonly, resolve, weights_arg};
use clap::{ArgGroup, Args};
use drivepref::drive::{DriveDocument, Driven, drive};
use drivepref::elicit::EngineConfig;
use drivepref::input_error::{InputError, ensure_regular_file, read_regular_text};
use drivepref::reward::Weights;
use drivepref::world::scenario::NamedScenario;
use drivepref::world::scenario_file::{builtin_scenarios, parse_scenario};
use serde_json::json;
use std::path::{Path, PathBuf};

#[derive(Args, Debug)]
#[command(group(ArgGroup::new("reward").required(true).args(["weights", "session"])))]
pub struct DriveArgs {
    /// The reward to drive: a file written by `drivepref export` (TOML or JSON), or
    /// comma-separated weights, as `oracle --w-true` takes them (default: none; this or --session).
    #[arg(long, value_name = "FILE", allow_hyphen_values = true)]
    weights: Option<String>,
    /// The reward a session learned: its posterior mean E[w] (the Likert phase's w*), driven in
    /// the session's world (default: none; this or --weights).
    #[arg(long, value_name = "J", conflicts_with_all = ["config", "preset"])]
    session: Option<PathBuf>,
    /// A built-in scenario by name (scenarios/*.toml) or a scenario file (default: every
    /// built-in scenario in turn).
    #[arg(long, value_name = "NAME|FILE")]
    scenario: Option<String>,
    /// One JSON document (schema drivepref-drive/1) instead of the drawings.
    #[arg(long)]
    json: bool,
    /// Width of each drawing, in columns
    #[arg(long, value_name = "COLS", default_value_t = 60,
          value_parser = clap::value_parser!(u16).range(30..=300))]
    width: u16,
    /// Height of each drawing, in rows
    #[arg(long, value_name = "ROWS", default_value_t = 20,
          value_parser = clap::value_parser!(u16).range(8..=200))]
    height: u16,
    /// Config file whose world --weights is driven in (default: the compiled-in defaults, the
    /// same as the shipped config.toml: the road world).
    #[arg(long, value_name = "FILE")]
    config: Option<PathBuf>,
    /// Settings by name, over the config file, for --weights: `default` or `paper` (the
    /// paper's world) (default: none, the config file's world).
    #[arg(long, value_name = "NAME")]
    preset: Option<String>,
}

/// The reward to drive, the world it is driven in, and where it came from.
struct Reward {
    engine: EngineConfig,
    w: Weights,
    /// For the JSON document.
    source: serde_json::Value,
    /// For the text's first line.
    said: String,
}

/// The reward of `--session` or `--weights`; None when the session learned nothing.
fn reward(args: &DriveArgs) -> Result<Option<Reward>, CliError> {
    if let Some(path) = &args.session {
        let s = open_readonly(path)?;
        if s.learned_nothing() {
            eprintln!(
                "error: {}: the session holds no answers, so nothing was learned (nothing to drive)",
                path.display()
            );
            return Ok(None);
        }
        let answers = s.engine.answers();
        return Ok(Some(Reward {
            w: s.engine.samples().mean(),
            engine: s.config.engine,
            source: json!({"session": path.display().to_string(), "answers": answers}),
            said: format!(
                "the reward learned by {} (E[w] after {answers} answers)",
                path.display()
            ),
        }));
    }
    let given = args.weights.as_deref().unwrap_or_default();
    if !given.contains(',') {
        // A file: one that is missing or not a regular file is named as such.
        ensure_regular_file(Path::new(given))?;
    }
    let engine_args = EngineArgs {
        config: args.config.clone(),
        preset: args.preset.clone(),
        ..EngineArgs::default()
    };
    let cfg = resolve(&engine_args, &OracleOverrides::default(), false)?;
    let model = cfg.engine.world.model.name();
    let v = weights_arg("--weights", given, model)?;
    let w = drivepref::reward::normalized(&v).map_err(|e| InputError::flag("--weights", e))?;
    let (source, said) = if given.contains(',') && !Path::new(given).is_file() {
        (json!({"given": given}), "the given weights".to_string())
    } else {
        (json!({"file": given}), format!("the weights of {given}"))
    };
    Ok(Some(Reward {
        engine: cfg.engine,
        w,
        source,
        said,
    }))
}

/// `--scenario` when it names a file rather than a built-in scenario: the file's scenario, read
/// and checked (None: no flag, or a built-in name).
fn scenario_file(arg: Option<&str>) -> Result<Option<NamedScenario>, InputError> {
    let Some(a) = arg else {
        return Ok(None);
    };
    let builtin = builtin_scenarios();
    if builtin.iter().any(|s| s.name == a) {
        return Ok(None);
    }
    let path = Path::new(a);
    if !path.exists() && !a.contains('/') && !a.ends_with(".toml") {
        let names: Vec<&str> = builtin.iter().map(|s| s.name.as_str()).collect();
        return Err(InputError::flag(
            "--scenario",
            format!(
                "no built-in scenario `{a}` and no such file; the built-in ones: {}",
                names.join(", ")
            ),
        ));
    }
    let text = read_regular_text(path)?;
    Ok(Some(parse_scenario(&path.display().to_string(), &text)?))
}

/// The scenarios to drive: `file`'s, else the built-in ones of world `model` (`arg`'s by name,
/// or every one).
fn scenarios(
    arg: Option<&str>,
    file: Option<NamedScenario>,
    model: drivepref::world::WorldModel,
) -> Vec<NamedScenario> {
    if let Some(f) = file {
        return vec![f];
    }
    let builtin =
        drivepref::config::Config::scenarios_of(model, drivepref::session::FORMAT_VERSION);
    match arg {
        Some(a) => builtin.into_iter().filter(|s| s.name == a).collect(),
        None => builtin,
    }
}

/// Words joined into lines of at most `width` columns (a longer word has a line of its own).
fn wrap(words: &[String], width: usize) -> Vec<String> {
    let mut lines: Vec<String> = Vec::new();
    let mut line = String::new();
    for w in words {
        if !line.is_empty() && line.chars().count() + 1 + w.chars().count() > width {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(w);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
}

fn split(text: &str) -> Vec<String> {
    text.split_whitespace().map(String::from).collect()
}

/// `key=value` of each of the world's features in `v`.
fn values(keys: &[&str], v: &[f64]) -> Vec<String> {
    keys.iter()
        .zip(v)
        .map(|(k, x)| format!("{k}={x:.3}"))
        .collect()
}

fn print_text(args: &DriveArgs, r: &Reward, drives: &[Driven]) -> Result<(), CliError> {
    let world = &r.engine.world;
    let width = usize::from(args.width);
    let keys = world.feature_keys();
    let head = split(&format!(
        "drivepref drive: {}, in the {} world.",
        r.said,
        world.model.name()
    ));
    for line in wrap(&head, width) {
        super::out!("{line}")?;
    }
    let mut weights = vec!["weights:".to_string()];
    weights.extend(values(keys, &r.w));
    for line in wrap(&weights, width) {
        super::out!("{line}")?;
    }
    for d in drives {
        super::out!("")?;
        super::out!("scenario: {}", d.scenario.name)?;
        for line in wrap(&split(&d.scenario.description), width) {
            super::out!("{line}")?;
        }
        let pane = drivepref::tui::text::drive_pane(d, world.dynamics.dt, args.width, args.height);
        for line in pane {
            super::out!("{line}")?;
        }
        let mut words = vec![format!("reward={:.3}", d.reward), "features:".to_string()];
        words.extend(values(keys, &d.features));
        for line in wrap(&words, width) {
            super::out!("{line}")?;
        }
    }
    Ok(())
}

pub fn run(args: &DriveArgs) -> Result<i32, CliError> {
    // The scenario is checked first: a bad file is reported before a session is sampled.
    let file = scenario_file(args.scenario.as_deref())?;
    let Some(r) = reward(args)? else {
        return Ok(1);
    };
    let cfg = &r.engine;
    // The built-in scenarios of the reward's world (the paper's keeps its day's).
    let scenarios = scenarios(args.scenario.as_deref(), file, cfg.world.model);
    let drives: Vec<Driven> = scenarios
        .iter()
        .map(|sc| drive(&cfg.world, &cfg.bounds, sc, &r.w, &cfg.synthesis.planner))
        .collect();
    if args.json {
        let doc = DriveDocument::new(&cfg.world, r.source.clone(), &r.w, &drives);
        let text = serde_json::to_string(&doc).map_err(|e| CliError::Io(e.to_string()))?;
        super::out!("{text}")?;
    } else {
        print_text(args, &r, &drives)?;
    }
    Ok(0)
}
