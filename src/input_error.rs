//! Errors in what a user gave us (files and flags), reported with the file, line and key.
//!
//! ```
//! use drivepref::input_error::InputError;
//! let e = InputError::new("c.toml", "must be in (0, 1], got 5").at_line(3).with_key("world.dt");
//! assert_eq!(e.to_string(), "c.toml:3: world.dt: must be in (0, 1], got 5");
//! ```

use std::fmt;

/// A problem with user input: a config file, a scenario file, a session journal or a flag.
///
/// Displayed as `path:line: key: message`, with the parts that are known.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct InputError {
    /// The file, or `command line` for a flag.
    pub source: String,
    /// 1-based line number, when known.
    pub line: Option<usize>,
    /// The key (e.g. `posterior.samples`) or flag (e.g. `--w-true`), when known.
    pub key: Option<String>,
    pub message: String,
}

impl InputError {
    pub fn new(source: impl Into<String>, message: impl Into<String>) -> Self {
        InputError {
            source: source.into(),
            line: None,
            key: None,
            message: message.into(),
        }
    }

    pub fn at_line(mut self, line: usize) -> Self {
        self.line = Some(line);
        self
    }

    pub fn with_key(mut self, key: impl Into<String>) -> Self {
        self.key = Some(key.into());
        self
    }

    /// An error in a command-line flag.
    pub fn flag(flag: &str, message: impl Into<String>) -> Self {
        InputError::new("command line", message).with_key(flag)
    }

    /// Convert a TOML error into one naming the line and the key it was found at.
    pub fn from_toml(source: &str, text: &str, err: &toml::de::Error) -> Self {
        let mut message = err.message().trim().replace('\n', " ");
        // TOML reads a bare word that starts like `true` or `false` as a misspelt boolean
        // (`speed = fast`: "invalid boolean, expected `false`"), which says nothing of the word.
        if message.starts_with("invalid boolean") {
            message.push_str(
                " (a bare word is read as true or false: write a number, true, false or a \
                 \"quoted string\")",
            );
        }
        let mut out = InputError::new(source, message);
        if let Some(span) = err.span() {
            let line = line_of_offset(text, span.start);
            out = out.at_line(line);
            if let Some(key) = key_at_line(text, line) {
                out = out.with_key(key);
            }
        }
        out
    }
}

impl fmt::Display for InputError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}", self.source)?;
        if let Some(line) = self.line {
            write!(f, ":{line}")?;
        }
        if let Some(key) = &self.key {
            write!(f, ": {key}")?;
        }
        write!(f, ": {}", self.message)
    }
}

impl std::error::Error for InputError {}

/// Refuse anything but a regular file before opening it: a FIFO would block the open forever,
/// a device or directory is not a file drivepref wrote.
pub fn ensure_regular_file(path: &std::path::Path) -> Result<(), InputError> {
    let shown = path.display().to_string();
    let meta = std::fs::metadata(path)
        .map_err(|e| InputError::new(&shown, format!("cannot read: {e}")))?;
    if meta.is_dir() {
        Err(InputError::new(&shown, "is a directory, not a file"))
    } else if !meta.is_file() {
        Err(InputError::new(
            &shown,
            "is not a regular file (a FIFO, device or socket); give a file",
        ))
    } else {
        Ok(())
    }
}

/// The bytes of a regular file (see [`ensure_regular_file`]).
pub fn read_regular_file(path: &std::path::Path) -> Result<Vec<u8>, InputError> {
    ensure_regular_file(path)?;
    std::fs::read(path)
        .map_err(|e| InputError::new(path.display().to_string(), format!("cannot read: {e}")))
}

/// The text of a regular file (see [`ensure_regular_file`]).
pub fn read_regular_text(path: &std::path::Path) -> Result<String, InputError> {
    let bytes = read_regular_file(path)?;
    String::from_utf8(bytes).map_err(|e| {
        InputError::new(
            path.display().to_string(),
            format!("cannot read: not UTF-8 text ({e})"),
        )
    })
}

/// 1-based line of a byte offset.
pub fn line_of_offset(text: &str, offset: usize) -> usize {
    let end = offset.min(text.len());
    text.as_bytes()[..end]
        .iter()
        .filter(|b| **b == b'\n')
        .count()
        + 1
}

/// The dotted key (`section.key`) defined on a 1-based line of a TOML text, if any.
pub fn key_at_line(text: &str, line: usize) -> Option<String> {
    let mut section = String::new();
    for (i, raw) in text.lines().enumerate() {
        let l = raw.trim();
        if let Some(header) = l.strip_prefix('[') {
            section = header.trim_end_matches(']').trim().to_string();
        }
        if i + 1 == line {
            if l.starts_with('[') {
                return Some(section);
            }
            let key = l.split('=').next()?.trim().trim_matches('"');
            if key.is_empty() || key.starts_with('#') {
                return None;
            }
            return Some(if section.is_empty() {
                key.to_string()
            } else {
                format!("{section}.{key}")
            });
        }
    }
    None
}

/// The 1-based line where `key` is set inside `[section]` (empty section: top level).
pub fn line_of_key(text: &str, section: &str, key: &str) -> Option<usize> {
    let mut current = String::new();
    for (i, raw) in text.lines().enumerate() {
        let l = raw.trim();
        if let Some(header) = l.strip_prefix('[') {
            current = header.trim_end_matches(']').trim().to_string();
            continue;
        }
        if current == section
            && let Some((k, _)) = l.split_once('=')
            && k.trim().trim_matches('"') == key
        {
            return Some(i + 1);
        }
    }
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_and_lines() {
        let text = "# c\ntop = 1\n[posterior]\nsamples = -3\n\n[synthesis]\nrestarts = 2\n";
        assert_eq!(key_at_line(text, 2).as_deref(), Some("top"));
        assert_eq!(key_at_line(text, 4).as_deref(), Some("posterior.samples"));
        assert_eq!(key_at_line(text, 1), None);
        assert_eq!(line_of_key(text, "synthesis", "restarts"), Some(7));
        assert_eq!(line_of_key(text, "posterior", "restarts"), None);
        assert_eq!(line_of_offset(text, 0), 1);
        assert_eq!(line_of_offset(text, text.find("samples").unwrap()), 4);
    }

    /// A bare word is explained, whatever the value of the key should be.
    #[test]
    fn a_bare_word_is_explained() {
        #[derive(Debug, serde::Deserialize)]
        #[allow(dead_code)]
        struct Section {
            speed: f64,
        }
        let text = "# a scenario\nspeed = fast\n";
        let err = toml::from_str::<Section>(text).expect_err("a bare word");
        let e = InputError::from_toml("s.toml", text, &err).to_string();
        assert!(e.starts_with("s.toml:2: speed: invalid boolean"), "{e}");
        assert!(
            e.contains("write a number, true, false or a \"quoted string\""),
            "{e}"
        );
    }

    #[test]
    fn display() {
        let e = InputError::new("c.toml", "bad").at_line(3).with_key("a.b");
        assert_eq!(e.to_string(), "c.toml:3: a.b: bad");
        assert_eq!(
            InputError::flag("--seed", "x").to_string(),
            "command line: --seed: x"
        );
    }
}
