//! Appending events: each line is written, flushed and fsynced before the program goes on, so a
//! crash loses at most the line being written.

use super::{Event, Header, QueryRecord};
use crate::elicit::Timing;
use crate::query::Query;
use serde::Serialize;
use std::fs::{File, OpenOptions};
use std::io::{self, Write};
use std::path::Path;

/// Somewhere events go. The engine's faces write through this, so a session without a file
/// (tests, experiments) uses [`NullLog`].
pub trait SessionLog {
    fn record(&mut self, event: &Event) -> io::Result<()>;

    /// Record that `query` is shown as query `index`, unless it is `already_shown`: the query
    /// a resumed journal holds unanswered, which the engine regenerates identically. That one
    /// is used up either way, so it is never recorded twice.
    fn record_shown(
        &mut self,
        index: usize,
        query: &Query,
        timing: Timing,
        already_shown: &mut Option<Query>,
    ) -> io::Result<()> {
        if already_shown.take().as_ref() == Some(query) {
            return Ok(());
        }
        self.record(&Event::Query(QueryRecord {
            index,
            query: query.clone(),
            sample_ms: timing.sample_ms,
            generate_ms: timing.generate_ms,
        }))
    }
}

/// A log that keeps nothing.
pub struct NullLog;

impl SessionLog for NullLog {
    fn record(&mut self, _event: &Event) -> io::Result<()> {
        Ok(())
    }
}

/// An exclusive advisory lock (flock) on `file`, held until it is closed; WouldBlock if another
/// process holds it.
fn lock(file: &File) -> io::Result<()> {
    match file.try_lock() {
        Ok(()) => Ok(()),
        Err(std::fs::TryLockError::WouldBlock) => Err(io::Error::new(
            io::ErrorKind::WouldBlock,
            "in use by another drivepref process (it holds the journal's lock)",
        )),
        Err(std::fs::TryLockError::Error(e)) => Err(e),
    }
}

/// A JSON Lines journal file, locked against other writers while it is open.
pub struct JournalWriter {
    file: File,
}

impl JournalWriter {
    /// Create a new journal (refusing to overwrite one) and write its header. The header is
    /// written to a temporary file that is then hard-linked into place: the journal either does
    /// not exist or starts with a whole header.
    pub fn create(path: &Path, header: &Header) -> io::Result<Self> {
        let dir = path.parent().filter(|d| !d.as_os_str().is_empty());
        if let Some(dir) = dir {
            std::fs::create_dir_all(dir)?;
        }
        if path.exists() {
            return Err(io::Error::new(
                io::ErrorKind::AlreadyExists,
                "journal exists",
            ));
        }
        let mut tmp_name = path.file_name().unwrap_or_default().to_os_string();
        tmp_name.push(format!(".{}.tmp", std::process::id()));
        let tmp = path.with_file_name(tmp_name);
        let file = OpenOptions::new().write(true).create_new(true).open(&tmp)?;
        // The lock is on the file itself, so it holds under `path` once linked.
        lock(&file)?;
        let mut w = JournalWriter { file };
        let written = w.append(header).and_then(|_| {
            // A hard link fails if `path` appeared meanwhile, unlike a rename.
            std::fs::hard_link(&tmp, path)
        });
        let _ = std::fs::remove_file(&tmp);
        written?;
        if let Some(dir) = dir
            && let Ok(d) = File::open(dir)
        {
            let _ = d.sync_all();
        }
        Ok(w)
    }

    /// Open an existing journal to append to (resume), holding its lock: one writer at a time.
    /// Take it *before* reading the journal, so that what is read is what is continued; then
    /// [`JournalWriter::cut_to`] its valid length. A journal another process holds is
    /// `ErrorKind::WouldBlock`.
    pub fn lock_existing(path: &Path) -> io::Result<Self> {
        // Append mode writes at the end whatever the length, so cutting first is safe.
        let file = OpenOptions::new().append(true).open(path)?;
        lock(&file)?;
        Ok(JournalWriter { file })
    }

    /// Cut a torn last line off: keep the first `valid_len` bytes; `end_line` ends a last line
    /// whose newline is missing (a whole header cut just before it), so that the next event
    /// starts on a line of its own.
    pub fn cut_to(&mut self, valid_len: u64, end_line: bool) -> io::Result<()> {
        self.file.set_len(valid_len)?;
        if end_line {
            self.file.write_all(b"\n")?;
        }
        self.file.sync_all()
    }

    fn append<T: Serialize>(&mut self, value: &T) -> io::Result<()> {
        let mut line = serde_json::to_vec(value).map_err(io::Error::other)?;
        line.push(b'\n');
        self.file.write_all(&line)?;
        self.file.flush()?;
        self.file.sync_data()
    }
}

impl SessionLog for JournalWriter {
    fn record(&mut self, event: &Event) -> io::Result<()> {
        self.append(event)
    }
}
