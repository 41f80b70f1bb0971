//! `drivepref replay PATH [--verify]`: look at a recorded session, or check it.

use super::CliError;
use super::common::read_journal_reporting;
use clap::Args;
use drivepref::session::{rebuild, verify};
use std::path::PathBuf;

#[derive(Args, Debug)]
pub struct ReplayArgs {
    /// The session journal.
    path: PathBuf,
    /// Recompute every query and posterior from the header's seed and the recorded answers and
    /// check them against the journal; exit 1 on a mismatch.
    #[arg(long)]
    verify: bool,
    /// Print the session as text instead of opening the viewer.
    #[arg(long)]
    text: bool,
}

pub fn run(args: &ReplayArgs) -> Result<i32, CliError> {
    let shown = args.path.display().to_string();
    let journal = read_journal_reporting(&args.path)?;
    if args.verify {
        let (mismatches, n) = verify::verify(&shown, &journal)?;
        for m in &mismatches {
            super::out!("mismatch: {m}")?;
        }
        if mismatches.is_empty() {
            super::out!("verified: {n} events")?;
            return Ok(0);
        }
        return Ok(1);
    }
    let rebuilt = rebuild::rebuild(&shown, &journal)?;
    if args.text || !super::run_cmd::stdout_is_terminal() {
        let n = rebuild::header_config(&shown, &journal.header)?
            .engine
            .world
            .feature_count();
        print_text(&journal, &rebuilt, n)?;
        return Ok(0);
    }
    super::run_cmd::replay_viewer(&shown, &journal, &rebuilt)
}

/// The session as lines of text; `n` is the number of features of its world.
fn print_text(
    journal: &drivepref::session::Journal,
    r: &rebuild::Rebuilt,
    n: usize,
) -> Result<(), CliError> {
    let h = &journal.header;
    // A skip is not an answer; the skips are named when there are any.
    let skipped = r.history.len() - r.answers();
    let skips = if skipped > 0 {
        format!(" ({skipped} skipped)")
    } else {
        String::new()
    };
    super::out!(
        "{} session, {} answers{skips}, seed {}, method {}, started {}",
        h.mode,
        r.answers(),
        h.seed,
        h.config.oracle.method,
        h.created
    )?;
    let vector = |v: &[f64]| -> String {
        let parts: Vec<String> = v.iter().take(n).map(|x| format!("{x:+.3}")).collect();
        parts.join(", ")
    };
    for (k, ((q, a), mean)) in r.history.iter().zip(&r.means).enumerate() {
        super::out!(
            "query {:>3}  answer={}  psi=[{}]  mean_after=[{}]",
            k + 1,
            a.letter(),
            vector(&q.psi),
            vector(mean)
        )?;
    }
    for l in &r.likert {
        super::out!(
            "likert  {}  {}  rating={}",
            l.scenario,
            l.condition,
            l.rating
        )?;
    }
    Ok(())
}
