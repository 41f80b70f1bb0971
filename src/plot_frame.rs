//! The frame every lane plot is drawn in: the lateral extent, the session's one vertical scale,
//! and the cell a point falls in on a grid of `cols` × `rows`. The TUI draws with it
//! (`tui::lane_plot`), and the Likert phase asks it whether two drives would be drawn alike
//! (`likert::Visibility::Cells`); nothing here knows a terminal.
//!
//! ```
//! use drivepref::plot_frame::{Visibility, col};
//! assert_eq!(Visibility::for_format(3), Visibility::Distance);
//! assert_eq!(Visibility::for_format(4), Visibility::Cells);
//! assert!(col(0.0, 40).is_some());
//! ```

use crate::world::{HORIZON, Trajectory};

/// Lateral extent shown: a little beyond the fences at ±0.26.
pub const X_RANGE: (f64, f64) = (-0.30, 0.30);

/// The vertical extent of every plot of a session (road units): the top speed 1 for the 1 s
/// shown, a car length and margins. One scale for every question and rating, so the same speed
/// covers the same rows everywhere; a car beyond the top or bottom is an arrow on that edge.
pub const Y_SPAN: f64 = 1.35;
/// How far below your car's start the plot begins.
pub const Y_BELOW_START: f64 = 0.12;

/// The plot area of a Likert item on the smallest screen (80×24): two drives that fall in the
/// same cells here look the same to the person rating them. A test of the TUI checks these are
/// the rating screen's.
pub const LIKERT_REFERENCE_GRID: (usize, usize) = (38, 17);

/// The y-range of a plot of your car's trajectories `humans` (the same start, or starts of one
/// scenario): [`Y_SPAN`] tall, from [`Y_BELOW_START`] below the lowest start.
pub fn y_range(humans: &[&Trajectory]) -> (f64, f64) {
    let lo = humans
        .iter()
        .map(|t| t.states[0][1])
        .fold(f64::INFINITY, f64::min);
    if !lo.is_finite() {
        return (0.0, Y_SPAN);
    }
    (lo - Y_BELOW_START, lo - Y_BELOW_START + Y_SPAN)
}

/// The column of `x` on a grid `cols` wide spanning [`X_RANGE`], if inside.
pub fn col(x: f64, cols: usize) -> Option<usize> {
    let c = (x - X_RANGE.0) / (X_RANGE.1 - X_RANGE.0) * cols as f64;
    (c >= 0.0 && c < cols as f64).then_some(c as usize)
}

/// The row of `y` on a grid `rows` tall spanning `y_range` (row 0 at the top), if inside.
pub fn row(y: f64, y_range: (f64, f64), rows: usize) -> Option<usize> {
    let r = (y_range.1 - y) / (y_range.1 - y_range.0) * rows as f64;
    (r >= 0.0 && r < rows as f64).then_some(r as usize)
}

/// The cells of your car at steps 1 … T (where the plot puts the step marks and the car): None
/// for a state outside the plot.
pub fn state_cells(
    t: &Trajectory,
    y_range: (f64, f64),
    (cols, rows): (usize, usize),
) -> [Option<(usize, usize)>; HORIZON] {
    std::array::from_fn(|k| {
        let s = t.states[k + 1];
        col(s[0], cols).zip(row(s[1], y_range, rows))
    })
}

/// When a perturbed item counts as looking different from the scenario's other items.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Visibility {
    /// Its trajectory comes [`crate::likert::VISIBLE_DISTANCE`] from w*'s somewhere (journal formats 1–3).
    Distance,
    /// That, and at some step your car is drawn in another cell of the smallest rating screen
    /// ([`LIKERT_REFERENCE_GRID`]) than in every item of its scenario so far
    /// (w*'s, and for w2 also w1's): no two items of a scenario look the same (format 4 on).
    #[default]
    Cells,
}

impl Visibility {
    /// The rule the Likert phase of a journal of `format` was built with.
    pub fn for_format(format: u32) -> Self {
        if format < 4 {
            Visibility::Distance
        } else {
            Visibility::Cells
        }
    }
}
