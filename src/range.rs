//! The range of a value a file or flag may hold (config settings, scenario starts): checked
//! before anything runs, and written the same way in every error message.
//!
//! ```
//! use drivepref::range::Range;
//! let dt = Range::above(0.0, 1.0);
//! assert!(dt.contains(0.2) && !dt.contains(0.0) && !dt.contains(f64::NAN));
//! assert_eq!(dt.to_string(), "(0, 1]");
//! ```

/// A range of values: `[lo, hi]`, or `(lo, hi]` when `open_below`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Range {
    pub lo: f64,
    pub hi: f64,
    pub open_below: bool,
}

impl Range {
    pub const fn closed(lo: f64, hi: f64) -> Self {
        Range {
            lo,
            hi,
            open_below: false,
        }
    }
    pub const fn above(lo: f64, hi: f64) -> Self {
        Range {
            lo,
            hi,
            open_below: true,
        }
    }
    /// Whether `v` is a finite number inside.
    pub fn contains(&self, v: f64) -> bool {
        v.is_finite()
            && v <= self.hi
            && (if self.open_below {
                v > self.lo
            } else {
                v >= self.lo
            })
    }
}

impl std::fmt::Display for Range {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let open = if self.open_below { "(" } else { "[" };
        write!(f, "{open}{}, {}]", self.lo, self.hi)
    }
}
