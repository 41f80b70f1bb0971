//! Options shared by several subcommands, and their resolution into a checked config.

use clap::Args;
use drivepref::config::{Config, Origin, ValidConfig};
use drivepref::input_error::InputError;
use drivepref::reward::parse_weights;
use std::path::PathBuf;

/// Options that override the config file.
#[derive(Args, Debug, Default, Clone)]
pub struct EngineArgs {
    /// Config file (default: the compiled-in defaults, the same as the shipped config.toml).
    #[arg(long, value_name = "FILE")]
    pub config: Option<PathBuf>,
    /// Seed of every random draw.
    #[arg(long, value_name = "S")]
    pub seed: Option<u64>,
    /// Number of queries.
    #[arg(long, value_name = "N")]
    pub queries: Option<usize>,
    /// Learner settings by name, over the config file: `default` (drivepref's measured best),
    /// `paper` (the paper's world and exact method: eq. 14, volume removal, strict answers) or
    /// `road-6` (the six-feature road world and active synthesis of journal formats 2–4) (default:
    /// none, the config file's settings, which ship as `default`'s).
    #[arg(long, value_name = "NAME")]
    pub preset: Option<String>,
    /// Acquisition function, over the preset and the config file: `information` (mutual
    /// information, bits) or `volume` (the paper's volume removal, eq. 9) (default: the
    /// preset's or config's synthesis.acquisition, information).
    #[arg(long, value_name = "NAME")]
    pub acquisition: Option<String>,
}

/// The teacher's flags `oracle` and `experiment` share (each has its own `--teacher`: one
/// teacher, or a list of arms).
#[derive(Args, Debug, Default, Clone)]
pub struct TeacherArgs {
    /// After the queries (of each run, in an experiment), the Likert phase with the teacher
    /// rating each trajectory (an experiment's summary.md pools it per arm).
    #[arg(long)]
    pub likert: bool,
    /// Seconds to wait for each reply of an exec: teacher [default: 30].
    #[arg(long, value_name = "SECS")]
    pub teacher_timeout: Option<f64>,
    /// True weights, one per feature of the world, comma-separated (road: road boundary, lanes,
    /// speed, heading, collision, speed deviation, left lane, right lane, roughness, gap;
    /// road-6: the first six; paper: the first five), normalised; or a
    /// file written by `drivepref export` (default: config oracle.w_true, else the world's).
    #[arg(long, value_name = "W", allow_hyphen_values = true)]
    pub w_true: Option<String>,
}

/// Overrides of the oracle section.
#[derive(Debug, Default, Clone)]
pub struct OracleOverrides {
    pub method: Option<String>,
    pub teacher: Option<String>,
    pub teacher_args: TeacherArgs,
    /// `oracle --relative-every`.
    pub relative_every: Option<usize>,
}

/// Load the config (file or defaults) and check it, write the flags into it, and check the
/// result: an error in a key a flag set names the flag, any other the file's line. The flags
/// have no checks of their own: each rule is the owning section's.
pub fn resolve(
    args: &EngineArgs,
    oracle: &OracleOverrides,
    queries_into_tui: bool,
) -> Result<ValidConfig, InputError> {
    let (mut cfg, text, source) = match &args.config {
        Some(path) => {
            let (c, t) = Config::load(path)?;
            (c, t, path.display().to_string())
        }
        None => (Config::default(), String::new(), "defaults".to_string()),
    };
    // The file must be valid on its own, even where a flag overrides it: its errors name its
    // lines, and a broken file does not wait for the day the flag is dropped.
    cfg.validate(&source, &text)?;
    let mut flags: Vec<(&'static str, &'static str)> = Vec::new();
    if let Some(name) = &args.preset {
        cfg.apply_preset(name)
            .map_err(|e| InputError::flag("--preset", e))?;
    }
    if let Some(a) = &args.acquisition {
        cfg.synthesis.acquisition = a.clone();
        flags.push(("synthesis.acquisition", "--acquisition"));
    }
    if let Some(seed) = args.seed {
        cfg.oracle.seed = seed;
    }
    if let Some(q) = args.queries {
        if queries_into_tui {
            cfg.tui.queries = q;
            flags.push(("tui.queries", "--queries"));
        } else {
            cfg.oracle.queries = q;
            flags.push(("oracle.queries", "--queries"));
        }
    }
    if let Some(m) = &oracle.method {
        cfg.oracle.method = m.clone();
        flags.push(("oracle.method", "--method"));
    }
    if let Some(t) = &oracle.teacher {
        cfg.oracle.teacher = t.clone();
        flags.push(("oracle.teacher", "--teacher"));
    }
    let teacher = &oracle.teacher_args;
    if teacher.likert {
        cfg.oracle.likert = true;
    }
    if let Some(t) = teacher.teacher_timeout {
        cfg.oracle.teacher_timeout_s = t;
        flags.push(("oracle.teacher_timeout_s", "--teacher-timeout"));
    }
    if let Some(n) = oracle.relative_every {
        cfg.oracle.relative_every = n;
        flags.push(("oracle.relative_every", "--relative-every"));
    }
    if let Some(w) = &teacher.w_true {
        cfg.oracle.w_true = weights_arg("--w-true", w, &cfg.world.model)?;
        flags.push(("oracle.w_true", "--w-true"));
    }
    cfg.validate_from(&Origin {
        source: &source,
        text: &text,
        flags: &flags,
    })
}

/// Weights given to `flag` (`--w-true`, `drive --weights`): a file written by `drivepref export`
/// (TOML or JSON), or comma-separated numbers; normalised, as many as the world `model` (a
/// `world.model` name) has features.
pub fn weights_arg(flag: &str, given: &str, model: &str) -> Result<Vec<f64>, InputError> {
    let as_file = std::path::Path::new(given);
    // As many weights as given (5 or 6): the count is checked against the world.
    // Errors in a file name the file; errors in the flag's own numbers name the flag.
    let from_file = as_file.is_file();
    let (w, count) = if from_file {
        weights_from_export(as_file)?
    } else {
        parse_weights(given)
            .map(|v| (v, given.split(',').count()))
            .map_err(|e| InputError::flag(flag, e))?
    };
    let d = drivepref::world::WorldModel::parse(model).map_or(count, |m| m.feature_count());
    if count != d {
        let message = format!("needs {d} weights for world.model = \"{model}\", got {count}");
        return Err(if from_file {
            InputError::new(as_file.display().to_string(), message).with_key("w_true")
        } else {
            InputError::flag(flag, message)
        });
    }
    Ok(w[..count].to_vec())
}

/// A session journal opened to be continued.
pub struct Resumed {
    pub config: ValidConfig,
    pub engine: drivepref::elicit::Elicitation,
    pub writer: drivepref::session::JournalWriter,
    /// A query the journal shows as asked but not answered.
    pub pending: Option<drivepref::query::Query>,
    /// Likert ratings the journal holds (undone ones taken out).
    pub likert: Vec<drivepref::session::LikertRecord>,
    /// The Likert phase has begun, in these scenarios (None: an older journal's, unrecorded).
    pub likert_begun: bool,
    pub likert_scenarios: Option<Vec<drivepref::world::scenario::NamedScenario>>,
    /// The journal's format: an oracle run goes on rating in its day's built-in scenarios
    /// (`Config::scenarios_of`).
    pub format: u32,
}

/// Read a journal, rebuild its posterior, and reopen it for appending. `mode` is the mode the
/// journal must have been written in (`oracle` or `run`).
pub fn open_for_resume(path: &std::path::Path, mode: &str) -> Result<Resumed, InputError> {
    let shown = path.display().to_string();
    // A FIFO would block the open for writing below forever.
    drivepref::input_error::ensure_regular_file(path)?;
    // One writer at a time: the lock is taken before the journal is read.
    let mut writer = drivepref::session::JournalWriter::lock_existing(path)
        .map_err(|e| InputError::new(&shown, format!("cannot resume: {e}")))?;
    let opened = open_readonly(path)?;
    if opened.journal.header.mode != mode {
        return Err(InputError::new(
            &shown,
            format!(
                "was written by `drivepref {}`, not `{mode}`",
                opened.journal.header.mode
            ),
        )
        .at_line(1));
    }
    if opened.rebuilt.ended {
        return Err(InputError::new(
            &shown,
            "this session has ended; nothing to resume",
        ));
    }
    writer
        .cut_to(opened.journal.valid_len, opened.journal.header_unterminated)
        .map_err(|e| InputError::new(&shown, format!("cannot append: {e}")))?;
    Ok(Resumed {
        config: opened.config,
        engine: opened.engine,
        writer,
        pending: opened.rebuilt.pending,
        likert: opened.rebuilt.likert,
        likert_begun: opened.rebuilt.likert_begun,
        likert_scenarios: opened.rebuilt.likert_scenarios,
        format: opened.journal.header.format,
    })
}

/// `--w-true` given as a file written by `drivepref export` (TOML or JSON): the weights and how
/// many the file holds. Every error names the file (and the `w_true` line where it is known);
/// an export of another schema than this program writes is refused.
pub fn weights_from_export(
    path: &std::path::Path,
) -> Result<(drivepref::reward::Weights, usize), InputError> {
    use drivepref::session::export::{EXPORT_SCHEMA, Export};
    let shown = path.display().to_string();
    let text = drivepref::input_error::read_regular_text(path)?;
    let json = text.trim_start().starts_with('{');
    let export: Export = if json {
        serde_json::from_str(&text)
            .map_err(|e| InputError::new(&shown, e.to_string()).at_line(e.line()))?
    } else {
        toml::from_str(&text).map_err(|e| InputError::from_toml(&shown, &text, &e))?
    };
    // The line of a top-level key, in either form.
    let at = |key: &str, e: InputError| {
        let line = if json {
            let quoted = format!("\"{key}\"");
            text.lines()
                .position(|l| l.contains(&quoted))
                .map(|i| i + 1)
        } else {
            drivepref::input_error::line_of_key(&text, "", key)
        };
        let e = e.with_key(key);
        match line {
            Some(l) => e.at_line(l),
            None => e,
        }
    };
    if export.schema != EXPORT_SCHEMA {
        return Err(at(
            "schema",
            InputError::new(
                &shown,
                format!(
                    "`{}` is not an export this drivepref reads (expected `{EXPORT_SCHEMA}`)",
                    export.schema
                ),
            ),
        ));
    }
    drivepref::reward::normalized(&export.w_true)
        .map(|w| (w, export.w_true.len()))
        .map_err(|m| at("w_true", InputError::new(&shown, m)))
}

/// A journal read and rebuilt (not opened for writing).
pub struct Opened {
    pub config: ValidConfig,
    pub engine: drivepref::elicit::Elicitation,
    pub rebuilt: drivepref::session::rebuild::Rebuilt,
    pub journal: drivepref::session::Journal,
}

impl Opened {
    /// The session holds no answers (nor reference answers), skips not counted: its posterior
    /// is the prior, whose mean is sampling noise, not a learned reward.
    pub fn learned_nothing(&self) -> bool {
        let skip = drivepref::reward::Answer::Skip;
        self.rebuilt.answers() == 0
            && self
                .journal
                .header
                .reference
                .iter()
                .all(|(_, a)| *a == skip)
    }
}

/// Read a journal, saying on stderr if a torn last line was ignored.
pub fn read_journal_reporting(
    path: &std::path::Path,
) -> Result<drivepref::session::Journal, InputError> {
    let journal = drivepref::session::read_journal(path)?;
    if let Some(line) = journal.torn_line {
        eprintln!(
            "warning: {}:{line}: torn last line (an interrupted write) ignored",
            path.display()
        );
    }
    Ok(journal)
}

/// Every comparison a recorded session's posterior holds (for `run --prior`), read and checked
/// as `open_readonly` does, without sampling its posterior.
pub fn prior_comparisons(
    path: &std::path::Path,
) -> Result<Vec<drivepref::reward::Comparison>, InputError> {
    use drivepref::session::rebuild;
    let shown = path.display().to_string();
    let journal = read_journal_reporting(path)?;
    rebuild::header_config(&shown, &journal.header)?;
    let rebuilt = rebuild::rebuild(&shown, &journal)?;
    Ok(rebuild::comparisons_of(&journal.header, &rebuilt))
}

/// Create a new session journal; an existing one is an input error whose message ends with
/// `hint` (the journal is never overwritten).
pub fn create_journal(
    path: &std::path::Path,
    header: &drivepref::session::Header,
    hint: &str,
) -> Result<drivepref::session::JournalWriter, super::CliError> {
    drivepref::session::JournalWriter::create(path, header).map_err(|e| {
        if e.kind() == std::io::ErrorKind::AlreadyExists {
            super::CliError::Input(InputError::new(
                path.display().to_string(),
                format!("already exists; {hint}"),
            ))
        } else {
            super::CliError::Io(format!("cannot create {}: {e}", path.display()))
        }
    })
}

/// Read a journal and rebuild its final posterior.
pub fn open_readonly(path: &std::path::Path) -> Result<Opened, InputError> {
    use drivepref::session::rebuild;
    let shown = path.display().to_string();
    let journal = read_journal_reporting(path)?;
    let config = rebuild::header_config(&shown, &journal.header)?;
    let rebuilt = rebuild::rebuild(&shown, &journal)?;
    let engine = drivepref::elicit::Elicitation::with_reference_and_history(
        config.engine.clone(),
        &rebuild::reference_of(&journal.header),
        &rebuilt.history,
    );
    Ok(Opened {
        config,
        engine,
        rebuilt,
        journal,
    })
}
