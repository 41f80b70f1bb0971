//! Screens as plain text, for output that is not a terminal (`drivepref drive`): a widget drawn
//! into ratatui's `TestBackend`, its cells read back without styles or escape codes.

use super::view::PlotPane;
use crate::drive::Driven;
use crate::world::HORIZON;
use ratatui::Frame;
use ratatui::backend::TestBackend;
use ratatui::buffer::Buffer;

/// A buffer's text, one line per row, trailing blanks trimmed.
pub fn buffer_lines(buf: &Buffer) -> Vec<String> {
    let area = buf.area;
    (area.y..area.y + area.height)
        .map(|y| {
            let row: String = (area.x..area.x + area.width)
                .map(|x| buf[(x, y)].symbol())
                .collect();
            row.trim_end().to_string()
        })
        .collect()
}

/// What `draw` puts on a `width` × `height` screen, as text lines.
pub fn render_lines(width: u16, height: u16, draw: impl FnOnce(&mut Frame)) -> Vec<String> {
    // The test backend cannot fail (its error type is uninhabited).
    let mut terminal =
        ratatui::Terminal::new(TestBackend::new(width, height)).unwrap_or_else(|e| match e {});
    terminal.draw(draw).unwrap_or_else(|e| match e {});
    buffer_lines(terminal.backend().buffer())
}

/// One drive drawn as the Likert phase draws an item: the bordered lane plot of the whole drive
/// (both paths to the last step, the legend and the note line), in ASCII, without colour.
pub fn drive_pane(d: &Driven, step_seconds: f64, width: u16, height: u16) -> Vec<String> {
    let pane = PlotPane {
        title: &d.scenario.name,
        human: &d.human,
        other: &d.other,
        y_range: super::lane_plot::y_range(&[&d.human, &d.other]),
        step: HORIZON,
        playing: false,
        braille: false,
        color: false,
        step_seconds,
    };
    render_lines(width, height, |f| pane.draw(f, f.area()))
}
