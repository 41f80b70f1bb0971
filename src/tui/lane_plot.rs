//! The lane plot: road edges, lane lines, the other car's path and the human car's path, drawn
//! in plain ASCII (any terminal, any log) or with braille dots (finer curves). Both show what
//! the motion does ([`super::picture`]): the cars' starts apart (`*` yours, `+` the other's), a
//! reversing step as `~`, the first contact of the footprints as `X`, and a car beyond the pane's
//! sides as `<` / `>` on its edge.

use super::picture::{CarHappenings, Happenings, Motion};
use crate::world::geometry::corners;
use crate::world::{Road, State, Trajectory};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Modifier, Style};
use ratatui::symbols::Marker;
use ratatui::widgets::Widget;
use ratatui::widgets::canvas::{Canvas, Line as CanvasLine};

pub use crate::plot_frame::{X_RANGE, Y_BELOW_START, Y_SPAN, y_range};

/// A lane plot of one option.
#[derive(Clone, Debug)]
pub struct LanePlot<'a> {
    pub road: &'a Road,
    pub human: &'a Trajectory,
    pub other: &'a Trajectory,
    /// Steps shown (0..=5): paths are drawn up to this step, cars at it.
    pub step: usize,
    pub y_range: (f64, f64),
    pub braille: bool,
    pub color: bool,
}

/// Whose mark a cell holds (its colour).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Ink {
    Blank,
    Road,
    Human,
    Other,
    Contact,
}

/// The glyphs of the plot (docs/guide.md, "The elicitation screen", and the help overlay list them).
pub mod glyph {
    pub const HUMAN: char = 'o';
    pub const OTHER: char = 'r';
    pub const HUMAN_START: char = '*';
    pub const OTHER_START: char = '+';
    pub const OTHER_PATH: char = '.';
    pub const REVERSING: char = '~';
    pub const CONTACT: char = 'X';
    pub const OFF_LEFT: char = '<';
    pub const OFF_RIGHT: char = '>';
    pub const OFF_TOP: char = '^';
    pub const OFF_BOTTOM: char = 'v';
    /// The other car where it is at the moment of contact (or of the near miss).
    pub const OTHER_THEN: char = 'x';
    /// The two sides of a car's footprint, where its body is drawn.
    pub const BODY_LEFT: char = '(';
    pub const BODY_RIGHT: char = ')';
    /// Step k (at k·dt seconds) on both cars' paths: `1`, `2`, … .
    pub fn step(k: usize) -> char {
        char::from_digit(k as u32 % 10, 10).unwrap_or('?')
    }
    pub const EDGE: char = '#';
    pub const LANE_LINE: char = ':';
}

struct Grid {
    w: usize,
    h: usize,
    cells: Vec<(char, Ink)>,
    x: (f64, f64),
    y: (f64, f64),
}

impl Grid {
    fn new(w: usize, h: usize, y: (f64, f64)) -> Self {
        Grid {
            w,
            h,
            cells: vec![(' ', Ink::Blank); w * h],
            x: X_RANGE,
            y,
        }
    }
    fn col(&self, x: f64) -> Option<usize> {
        crate::plot_frame::col(x, self.w)
    }
    fn row(&self, y: f64) -> Option<usize> {
        crate::plot_frame::row(y, self.y, self.h)
    }
    fn put(&mut self, x: f64, y: f64, ch: char, ink: Ink) {
        if let (Some(c), Some(r)) = (self.col(x), self.row(y)) {
            self.cells[r * self.w + c] = (ch, ink);
        }
    }
    /// Put `ch` at (x, y); a point beyond the pane's sides puts an arrow at its side instead,
    /// one beyond its top or bottom an arrow on that edge.
    fn put_or_arrow(&mut self, x: f64, y: f64, ch: char, ink: Ink) {
        let inside_x = x.clamp(self.x.0, self.x.1 - 1e-9 * (self.x.1 - self.x.0));
        let inside_y = y.clamp(self.y.0 + 1e-9, self.y.1 - 1e-9 * (self.y.1 - self.y.0));
        if y >= self.y.1 {
            self.put(inside_x, inside_y, glyph::OFF_TOP, ink);
        } else if y < self.y.0 {
            self.put(inside_x, inside_y, glyph::OFF_BOTTOM, ink);
        } else if x < self.x.0 {
            self.put(self.x.0, y, glyph::OFF_LEFT, ink);
        } else if x >= self.x.1 {
            self.put(inside_x, y, glyph::OFF_RIGHT, ink);
        } else {
            self.put(x, y, ch, ink);
        }
    }
    /// The body of a car at `s`: its footprint's sides as `(` and `)` on the row of its centre,
    /// where they fall in other cells than the centre's.
    fn put_body(&mut self, s: &State<f64>, ink: Ink) {
        let xs = corners(s).map(|c| c.0);
        let lo = xs.iter().copied().fold(f64::INFINITY, f64::min);
        let hi = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
        let (Some(centre), Some(_)) = (self.col(s[0]), self.row(s[1])) else {
            return;
        };
        if self.col(lo).is_some_and(|c| c != centre) {
            self.put(lo, s[1], glyph::BODY_LEFT, ink);
        }
        if self.col(hi).is_some_and(|c| c != centre) {
            self.put(hi, s[1], glyph::BODY_RIGHT, ink);
        }
    }
    fn lines(&self) -> Vec<String> {
        self.cells
            .chunks(self.w)
            .map(|row| row.iter().map(|(c, _)| c).collect())
            .collect()
    }
}

/// The path character for a move of (dx, dy) in world units, in a cell of (cw, ch).
fn path_char(dx: f64, dy: f64, cw: f64, ch: f64) -> char {
    let (cx, cy) = (dx / cw, dy / ch);
    if cx.abs() <= 0.5 * cy.abs() {
        '|'
    } else if cy.abs() <= 0.5 * cx.abs() {
        '-'
    } else if (cx > 0.0) == (cy > 0.0) {
        '/'
    } else {
        '\\'
    }
}

/// The path of `t` up to `step`; a reversing step is drawn with [`glyph::REVERSING`], and a
/// stretch beyond the pane's sides as arrows on its edge.
fn trail(
    grid: &mut Grid,
    t: &Trajectory,
    seen: &CarHappenings,
    ink: Ink,
    pick: impl Fn(f64, f64) -> char,
) {
    for (k, how) in seen.steps.iter().enumerate() {
        let (a, b) = (t.states[k], t.states[k + 1]);
        let ch = match how {
            Motion::Reversing => glyph::REVERSING,
            _ => pick(b[0] - a[0], b[1] - a[1]),
        };
        for i in 0..=16 {
            let f = i as f64 / 16.0;
            grid.put_or_arrow(a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), ch, ink);
        }
    }
}

/// Which layers the character grid holds: all of them (ASCII), or only what braille dots
/// cannot tell apart without colour.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Layers {
    /// Road, both paths and every mark.
    All,
    /// Road, the other car's path and every mark; the human path is braille.
    AllButHumanPath,
    /// The marks only (cars, starts, contact, arrows); paths and road are braille in colour.
    MarksOnly,
}

fn grid(p: &LanePlot<'_>, w: usize, h: usize, layers: Layers) -> Grid {
    let mut grid = Grid::new(w, h, p.y_range);
    let dy = (grid.y.1 - grid.y.0) / h as f64;
    let seen = Happenings::up_to(p.road, p.human, p.other, p.step, X_RANGE);
    if layers != Layers::MarksOnly {
        for r in 0..h {
            let y = grid.y.1 - (r as f64 + 0.5) * dy;
            if r % 2 == 0 {
                for x in p.road.lane_lines() {
                    grid.put(x, y, glyph::LANE_LINE, Ink::Road);
                }
            }
            for x in p.road.painted_edges() {
                grid.put(x, y, glyph::EDGE, Ink::Road);
            }
        }
        trail(&mut grid, p.other, &seen.other, Ink::Other, |_, _| {
            glyph::OTHER_PATH
        });
    }
    if layers == Layers::All {
        let (cw, ch) = ((X_RANGE.1 - X_RANGE.0) / w as f64, dy);
        trail(&mut grid, p.human, &seen.human, Ink::Human, |dx, dy| {
            path_char(dx, dy, cw, ch)
        });
    }
    let step = p.step.min(p.human.states.len() - 1);
    // The same instants on both paths: step k where each car is at k·dt.
    for k in 1..step {
        for (t, ink) in [(p.other, Ink::Other), (p.human, Ink::Human)] {
            let s = t.states[k];
            grid.put_or_arrow(s[0], s[1], glyph::step(k), ink);
        }
    }
    let (o0, h0) = (p.other.states[0], p.human.states[0]);
    let (o, hs) = (p.other.states[step], p.human.states[step]);
    // The bodies where they matter: at the start, now, and where the footprint nears the edge.
    for (s, ink) in [
        (o0, Ink::Other),
        (h0, Ink::Human),
        (o, Ink::Other),
        (hs, Ink::Human),
    ] {
        grid.put_body(&s, ink);
    }
    if let Some(e) = seen.edge {
        grid.put_body(&e, Ink::Contact);
    }
    // Contact (or a near miss): your car's body where it is then, and the other car where it is
    // then, x; X at your car's centre at the moment of contact, drawn last.
    let then = seen.contact.or(seen.near_miss);
    if let Some(m) = then {
        grid.put_body(&m.human, Ink::Contact);
        grid.put_or_arrow(m.other[0], m.other[1], glyph::OTHER_THEN, Ink::Contact);
    }
    grid.put_or_arrow(o0[0], o0[1], glyph::OTHER_START, Ink::Other);
    grid.put_or_arrow(h0[0], h0[1], glyph::HUMAN_START, Ink::Human);
    grid.put_or_arrow(o[0], o[1], glyph::OTHER, Ink::Other);
    grid.put_or_arrow(hs[0], hs[1], glyph::HUMAN, Ink::Human);
    if let Some(c) = seen.contact {
        grid.put_or_arrow(c.human[0], c.human[1], glyph::CONTACT, Ink::Contact);
    }
    grid
}

/// The plot as lines of plain ASCII.
pub fn ascii_lines(p: &LanePlot<'_>, width: u16, height: u16) -> Vec<String> {
    let (w, h) = (usize::from(width), usize::from(height));
    if w == 0 || h == 0 {
        return Vec::new();
    }
    grid(p, w, h, Layers::All).lines()
}

fn style(ink: Ink, color: bool) -> Style {
    if !color {
        return Style::default();
    }
    match ink {
        Ink::Blank => Style::default(),
        Ink::Road => Style::default().fg(Color::DarkGray),
        Ink::Human => Style::default().fg(Color::Yellow),
        Ink::Other => Style::default().fg(Color::Cyan),
        Ink::Contact => Style::default().fg(Color::Red).add_modifier(Modifier::BOLD),
    }
}

/// Write the grid's non-blank cells over `buf`: always the marks, and the road and the other
/// path only where nothing is drawn yet (so braille paths show through).
fn overlay(grid: &Grid, area: Rect, buf: &mut Buffer, color: bool) {
    for (i, (ch, ink)) in grid.cells.iter().enumerate() {
        if *ink == Ink::Blank {
            continue;
        }
        let (c, r) = ((i % grid.w) as u16, (i / grid.w) as u16);
        let cell = &mut buf[(area.x + c, area.y + r)];
        let is_mark = !matches!(ch, &glyph::EDGE | &glyph::LANE_LINE | &glyph::OTHER_PATH);
        let empty = matches!(cell.symbol(), " " | "\u{2800}");
        if is_mark || empty {
            cell.set_char(*ch).set_style(style(*ink, color));
        }
    }
}

impl Widget for LanePlot<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        let (w, h) = (usize::from(area.width), usize::from(area.height));
        if w == 0 || h == 0 {
            return;
        }
        if self.braille {
            self.render_braille(area, buf);
            return;
        }
        let grid = grid(&self, w, h, Layers::All);
        for (i, (ch, ink)) in grid.cells.iter().enumerate() {
            let (c, r) = ((i % w) as u16, (i / w) as u16);
            buf[(area.x + c, area.y + r)]
                .set_char(*ch)
                .set_style(style(*ink, self.color));
        }
    }
}

impl LanePlot<'_> {
    /// Braille dots for the paths (and, in colour, the road); the marks, and without colour the
    /// road and the other car's path, as ASCII over them, so the two cars stay apart without
    /// colour.
    fn render_braille(&self, area: Rect, buf: &mut Buffer) {
        let (y0, y1) = self.y_range;
        let step = self.step.min(self.human.states.len() - 1);
        let color = self.color;
        Canvas::default()
            .marker(Marker::Braille)
            .x_bounds([X_RANGE.0, X_RANGE.1])
            .y_bounds([y0, y1])
            .paint(|ctx| {
                if color {
                    for x in self.road.painted_edges() {
                        ctx.draw(&CanvasLine::new(x, y0, x, y1, Color::DarkGray));
                    }
                    for x in self.road.lane_lines() {
                        let n = 24;
                        for i in (0..n).step_by(2) {
                            let a = y0 + (y1 - y0) * i as f64 / n as f64;
                            let b = y0 + (y1 - y0) * (i + 1) as f64 / n as f64;
                            ctx.draw(&CanvasLine::new(x, a, x, b, Color::DarkGray));
                        }
                    }
                    for k in 0..step {
                        let (a, b) = (self.other.states[k], self.other.states[k + 1]);
                        ctx.draw(&CanvasLine::new(a[0], a[1], b[0], b[1], Color::Cyan));
                    }
                }
                let ink = if color { Color::Yellow } else { Color::Reset };
                for k in 0..step {
                    let (a, b) = (self.human.states[k], self.human.states[k + 1]);
                    ctx.draw(&CanvasLine::new(a[0], a[1], b[0], b[1], ink));
                }
            })
            .render(area, buf);
        let layers = if color {
            Layers::MarksOnly
        } else {
            Layers::AllButHumanPath
        };
        let grid = grid(
            self,
            usize::from(area.width),
            usize::from(area.height),
            layers,
        );
        overlay(&grid, area, buf, color);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::World;

    #[test]
    fn ascii_plot_of_a_car_driving_straight_up() {
        let world = World::default();
        let road = Road::default();
        let human = Trajectory::rollout(
            &world,
            &[0.0, 0.0, std::f64::consts::FRAC_PI_2, 1.0],
            &[[0.0, 1.0]; 5],
        );
        let other = Trajectory::rollout(
            &world,
            &[0.13, 0.1, std::f64::consts::FRAC_PI_2, 0.3],
            &[[0.0, 0.0]; 5],
        );
        let p = LanePlot {
            road: &road,
            human: &human,
            other: &other,
            step: 5,
            y_range: y_range(&[&human]),
            braille: false,
            color: false,
        };
        let lines = ascii_lines(&p, 21, 12);
        assert_eq!(lines.len(), 12);
        assert!(
            lines
                .iter()
                .all(|l| l.chars().count() == 21 && l.is_ascii())
        );
        let text = lines.join("\n");
        // Both edges on every row; one o (the human car) above its start *, in the middle column.
        assert!(lines.iter().all(|l| l.matches('#').count() == 2), "{text}");
        let row_of = |ch: char| lines.iter().position(|l| l.contains(ch));
        assert!(
            row_of('o') < lines.iter().rposition(|l| l.contains('*')),
            "{text}"
        );
        assert_eq!(
            lines.iter().map(|l| l.matches('o').count()).sum::<usize>(),
            1
        );
        let col_o = lines.iter().find_map(|l| l.find('o')).unwrap_or(0);
        assert_eq!(col_o, 10, "{text}");
        assert!(text.contains('r') && text.contains('|'));
    }
}
