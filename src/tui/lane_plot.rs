//! The lane plot: road edges, lane lines, the other car's path and the human car's path, drawn
//! in plain ASCII (any terminal, any log) or with braille dots (finer curves).

use crate::world::{Road, Trajectory};
use ratatui::buffer::Buffer;
use ratatui::layout::Rect;
use ratatui::style::{Color, Style};
use ratatui::symbols::Marker;
use ratatui::widgets::Widget;
use ratatui::widgets::canvas::{Canvas, Line as CanvasLine, Points};

/// Lateral extent shown: a little beyond the fences at ±0.26.
pub const X_RANGE: (f64, f64) = (-0.30, 0.30);

/// The y-range that fits every trajectory given, with a margin.
pub fn y_range(trajectories: &[&Trajectory]) -> (f64, f64) {
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for t in trajectories {
        for s in &t.states {
            lo = lo.min(s[1]);
            hi = hi.max(s[1]);
        }
    }
    if !lo.is_finite() {
        return (0.0, 1.0);
    }
    let span = (hi - lo).max(0.3);
    let mid = 0.5 * (hi + lo);
    (mid - 0.55 * span, mid + 0.55 * span)
}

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

struct Grid {
    w: usize,
    h: usize,
    cells: Vec<char>,
    x: (f64, f64),
    y: (f64, f64),
}

impl Grid {
    fn col(&self, x: f64) -> Option<usize> {
        let c = (x - self.x.0) / (self.x.1 - self.x.0) * self.w as f64;
        (c >= 0.0 && c < self.w as f64).then_some(c as usize)
    }
    fn row(&self, y: f64) -> Option<usize> {
        let r = (self.y.1 - y) / (self.y.1 - self.y.0) * self.h as f64;
        (r >= 0.0 && r < self.h as f64).then_some(r as usize)
    }
    fn put(&mut self, x: f64, y: f64, ch: char) {
        if let (Some(c), Some(r)) = (self.col(x), self.row(y)) {
            self.cells[r * self.w + c] = ch;
        }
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

fn trail(grid: &mut Grid, t: &Trajectory, step: usize, pick: impl Fn(f64, f64) -> char) {
    for k in 0..step.min(t.states.len() - 1) {
        let (a, b) = (t.states[k], t.states[k + 1]);
        let ch = pick(b[0] - a[0], b[1] - a[1]);
        for i in 0..=16 {
            let f = i as f64 / 16.0;
            grid.put(a[0] + f * (b[0] - a[0]), a[1] + f * (b[1] - a[1]), ch);
        }
    }
}

/// The plot as lines of plain ASCII.
pub fn ascii_lines(p: &LanePlot<'_>, width: u16, height: u16) -> Vec<String> {
    let (w, h) = (usize::from(width), usize::from(height));
    if w == 0 || h == 0 {
        return Vec::new();
    }
    let mut grid = Grid {
        w,
        h,
        cells: vec![' '; w * h],
        x: X_RANGE,
        y: p.y_range,
    };
    let dy = (grid.y.1 - grid.y.0) / h as f64;
    for r in 0..h {
        let y = grid.y.1 - (r as f64 + 0.5) * dy;
        if r % 2 == 0 {
            for x in p.road.lane_lines() {
                grid.put(x, y, ':');
            }
        }
        for x in p.road.painted_edges() {
            grid.put(x, y, '#');
        }
    }
    let (cw, ch) = ((X_RANGE.1 - X_RANGE.0) / w as f64, dy);
    trail(&mut grid, p.other, p.step, |_, _| '.');
    trail(&mut grid, p.human, p.step, |dx, dy| {
        path_char(dx, dy, cw, ch)
    });
    let step = p.step.min(p.human.states.len() - 1);
    for t in [p.other, p.human] {
        grid.put(t.states[0][0], t.states[0][1], '*');
    }
    let o = p.other.states[step];
    grid.put(o[0], o[1], 'r');
    let hs = p.human.states[step];
    grid.put(hs[0], hs[1], 'o');
    grid.cells
        .chunks(w)
        .map(|row| row.iter().collect())
        .collect()
}

impl Widget for LanePlot<'_> {
    fn render(self, area: Rect, buf: &mut Buffer) {
        if self.braille {
            self.render_braille(area, buf);
            return;
        }
        let lines = ascii_lines(&self, area.width, area.height);
        for (r, line) in lines.iter().enumerate() {
            for (c, ch) in line.chars().enumerate() {
                let style = if !self.color {
                    Style::default()
                } else {
                    match ch {
                        '#' => Style::default().fg(Color::DarkGray),
                        ':' => Style::default().fg(Color::DarkGray),
                        'o' | '|' | '/' | '\\' | '-' => Style::default().fg(Color::Yellow),
                        'r' | '.' => Style::default().fg(Color::Cyan),
                        _ => Style::default(),
                    }
                };
                buf[(area.x + c as u16, area.y + r as u16)]
                    .set_char(ch)
                    .set_style(style);
            }
        }
    }
}

impl LanePlot<'_> {
    fn render_braille(&self, area: Rect, buf: &mut Buffer) {
        let (y0, y1) = self.y_range;
        let color = |c: Color| if self.color { c } else { Color::Reset };
        let step = self.step.min(self.human.states.len() - 1);
        Canvas::default()
            .marker(Marker::Braille)
            .x_bounds([X_RANGE.0, X_RANGE.1])
            .y_bounds([y0, y1])
            .paint(|ctx| {
                for x in self.road.painted_edges() {
                    ctx.draw(&CanvasLine::new(x, y0, x, y1, color(Color::DarkGray)));
                }
                for x in self.road.lane_lines() {
                    let n = 24;
                    for i in (0..n).step_by(2) {
                        let a = y0 + (y1 - y0) * i as f64 / n as f64;
                        let b = y0 + (y1 - y0) * (i + 1) as f64 / n as f64;
                        ctx.draw(&CanvasLine::new(x, a, x, b, color(Color::DarkGray)));
                    }
                }
                for (t, c) in [(self.other, Color::Cyan), (self.human, Color::Yellow)] {
                    for k in 0..step {
                        let (a, b) = (t.states[k], t.states[k + 1]);
                        ctx.draw(&CanvasLine::new(a[0], a[1], b[0], b[1], color(c)));
                    }
                }
                ctx.layer();
                let o = self.other.states[step];
                let h = self.human.states[step];
                ctx.print(o[0], o[1], "r");
                ctx.print(h[0], h[1], "o");
                ctx.draw(&Points {
                    coords: &[
                        (self.other.states[0][0], self.other.states[0][1]),
                        (self.human.states[0][0], self.human.states[0][1]),
                    ],
                    color: color(Color::White),
                });
            })
            .render(area, buf);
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
            y_range: y_range(&[&human, &other]),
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
