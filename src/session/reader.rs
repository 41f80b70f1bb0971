//! Reading a journal back. A torn last line (the crash case) is reported and ignored; anything
//! else malformed is an error naming the file and line.

use super::{Event, FORMAT_VERSION, Header};
use crate::input_error::InputError;
use std::path::Path;

/// A journal read from disk.
#[derive(Clone, Debug, PartialEq)]
pub struct Journal {
    pub header: Header,
    /// The events with their 1-based line numbers.
    pub events: Vec<(usize, Event)>,
    /// The line number of a torn last line that was ignored, if any.
    pub torn_line: Option<usize>,
    /// Byte length of the valid part (header and whole events).
    pub valid_len: u64,
    /// The header is whole but its newline is missing (a crash right after writing it): an
    /// append must first end the line.
    pub header_unterminated: bool,
}

/// Read and check a journal.
pub fn read_journal(path: &Path) -> Result<Journal, InputError> {
    let shown = path.display().to_string();
    if path.is_dir() {
        return Err(InputError::new(
            &shown,
            "is a directory, not a session journal",
        ));
    }
    let bytes = crate::input_error::read_regular_file(path)?;
    parse_journal(&shown, &bytes)
}

/// Parse journal bytes; `source` names the file in errors.
pub fn parse_journal(source: &str, bytes: &[u8]) -> Result<Journal, InputError> {
    if bytes.is_empty() {
        return Err(InputError::new(source, "empty file: no session header").at_line(1));
    }
    let mut lines: Vec<(usize, &[u8], bool)> = Vec::new(); // (start offset, text, ends with \n)
    let mut start = 0;
    for (i, b) in bytes.iter().enumerate() {
        if *b == b'\n' {
            lines.push((start, &bytes[start..i], true));
            start = i + 1;
        }
    }
    if start < bytes.len() {
        lines.push((start, &bytes[start..], false));
    }
    let last = lines.len();
    let mut header: Option<Header> = None;
    let mut events = Vec::new();
    let mut torn_line = None;
    let mut valid_len = 0u64;
    let mut header_unterminated = false;
    for (n, (offset, raw, complete)) in lines.iter().enumerate() {
        let line_no = n + 1;
        let err = |msg: String| InputError::new(source, msg).at_line(line_no);
        // Every line is written with its newline in one write before it counts (and before
        // anything is printed about it): a last line without one was cut by a crash, wherever
        // the cut fell (inside a multi-byte UTF-8 character too).
        if header.is_some() && line_no == last && !*complete {
            torn_line = Some(line_no);
            continue;
        }
        let text = std::str::from_utf8(raw).map_err(|_| err("not UTF-8 text".into()))?;
        if text.trim().is_empty() {
            if line_no == 1 {
                return Err(err("empty first line: no session header".into()));
            }
            valid_len = (*offset + raw.len() + usize::from(*complete)) as u64;
            continue;
        }
        if header.is_none() {
            let value: serde_json::Value = serde_json::from_str(text).map_err(|e| {
                err(if *complete {
                    format!("not a session header: {e}")
                } else {
                    format!("truncated session header: {e}")
                })
            })?;
            if value.get("type").and_then(|t| t.as_str()) != Some("header") {
                return Err(err("the first line is not a session header".into()));
            }
            let format = value.get("format").and_then(|f| f.as_u64()).unwrap_or(0);
            if format > u64::from(FORMAT_VERSION) {
                return Err(err(format!(
                    "format version {format} is newer than this drivepref reads \
                     ({FORMAT_VERSION}); use a newer drivepref"
                )));
            }
            // A key the header's config leaves out means the default of the program that wrote
            // it, not today's.
            let mut value = value;
            let format = u32::try_from(format).unwrap_or(0);
            if let Some(cfg) = value.get_mut("config")
                && cfg.is_object()
                && let Ok(defaults) =
                    serde_json::to_value(crate::config::Config::defaults_of_format(format))
            {
                let given = std::mem::take(cfg);
                *cfg = defaults;
                merge_json(cfg, given);
            }
            let h: Header = serde_json::from_value(value)
                .map_err(|e| err(format!("bad session header: {e}")))?;
            header = Some(h);
            header_unterminated = !*complete;
        } else {
            match serde_json::from_str::<Event>(text) {
                Ok(ev) => events.push((line_no, ev)),
                Err(e) => return Err(err(format!("bad event: {e}"))),
            }
        }
        valid_len = (*offset + raw.len() + usize::from(*complete)) as u64;
    }
    let header = header.ok_or_else(|| InputError::new(source, "no session header").at_line(1))?;
    Ok(Journal {
        header,
        events,
        torn_line,
        valid_len,
        header_unterminated,
    })
}

/// Lay `over` onto `base`: objects key by key (recursively), anything else replaced.
fn merge_json(base: &mut serde_json::Value, over: serde_json::Value) {
    match (base, over) {
        (serde_json::Value::Object(b), serde_json::Value::Object(o)) => {
            for (k, v) in o {
                match b.get_mut(&k) {
                    Some(slot) => merge_json(slot, v),
                    None => {
                        b.insert(k, v);
                    }
                }
            }
        }
        (slot, v) => *slot = v,
    }
}
