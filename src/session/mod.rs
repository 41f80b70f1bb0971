//! Sessions that lose nothing: the JSON Lines journal (append + flush + fsync per event),
//! reading it back (a torn last line is tolerated), rebuilding and verifying, and export.
//!
//! ```
//! use drivepref::session::reader::parse_journal;
//! // A journal without its header line is refused, naming the file and the line.
//! let e = parse_journal("s.jsonl", b"{\"type\":\"end\"}\n").unwrap_err();
//! assert!(e.to_string().starts_with("s.jsonl:1"), "{e}");
//! ```

pub mod event;
pub mod export;
pub mod reader;
pub mod rebuild;
pub mod verify;
pub mod writer;

pub use event::{Event, Header, LikertRecord, QueryRecord, RATING_SCALE};
pub use reader::{Journal, read_journal};
pub use writer::{JournalWriter, NullLog, SessionLog};

/// The journal format version this program writes and reads.
///
/// 2: the header's config names the world (`world.model`) and the planner
/// (`synthesis.robust_starts`); vectors have one entry per feature of the world. A format-1
/// journal is read as the paper's world with single-start planning.
/// 3: a `likert` event names its `item`, a rating can be taken back (`likert_undo`), and the
/// `likert` phase event records its `scenarios`. Formats 1 and 2 are read as before.
/// 4: the Likert phase's perturbations differ from the scenario's other items in the cells
/// they are drawn in (`likert::Visibility::Cells`); formats 1–3 are replanned by distance alone.
/// 5: the road world has ten features; a format 2–4 journal's `road` is read as `road-6` (its
/// first six, computed exactly as then).
/// 6: the road world's roughness counts the absolute change between steps
/// (`world.roughness = "absolute"`), and the drive planned for a reward keeps to the road as a
/// hard limit (`world.keep_on_road`); a format 5 journal is read with the squared change and
/// contact alone, as it drove.
/// 7: the road world's prior also knows lanes ≥ 0 and speed deviation ≤ 0
/// (`world.shape_signs`), and the drive planned for a reward keeps your car's whole body on the
/// road where it can (`world.keep_body_on_road`); a format 6 journal is read with the five signs
/// and the centre alone, as it drove.
/// 8: the drive planned for a reward keeps clear of the other car for a second past its end too,
/// both cars going on as they end, where some drive does (`world.clear_ahead`); a format 7
/// journal is read with the drive's own second, as it drove.
/// 9: `head-on-swerve`'s oncoming car holds its speed (its accelerator against friction), as the
/// scenario says; a format 8 oracle journal rates in the built-in scenarios of its day, where
/// that car coasted (`config::Config::scenarios_of`).
/// 10: the plausible library also counts as bad a drive the picture warns about (your car's body
/// beyond a painted edge, or ending on course to touch within a second), so no question sets two
/// such drives against each other (`synthesis.plausible_warned_bad`); a format 9 journal is read
/// with contact and the centre alone, as it asked.
pub const FORMAT_VERSION: u32 = 10;

/// Now as an ISO 8601 UTC date-time, e.g. `2026-12-13T07:55:02Z`.
pub fn utc_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    utc_from_unix(secs)
}

/// ISO 8601 UTC date-time of a Unix time (days-from-civil inverse, Hinnant's algorithm).
pub fn utc_from_unix(secs: u64) -> String {
    let days = (secs / 86_400) as i64;
    let rem = secs % 86_400;
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let y = yoe + era * 400;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = if m <= 2 { y + 1 } else { y };
    format!(
        "{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z",
        rem / 3600,
        (rem % 3600) / 60,
        rem % 60
    )
}

#[cfg(test)]
mod tests {
    #[test]
    fn utc_by_hand() {
        assert_eq!(super::utc_from_unix(0), "1970-01-01T00:00:00Z");
        assert_eq!(super::utc_from_unix(1_798_000_000), "2026-12-23T04:26:40Z");
        assert_eq!(super::utc_from_unix(951_782_400), "2000-02-29T00:00:00Z");
    }
}
