//! Drawing. `draw` takes the model by shared reference: it cannot change state.

use super::app::{App, Overlay, Screen};
use super::explain::describe_difference;
use super::lane_plot::{LanePlot, X_RANGE, y_range};
use super::picture::{Happenings, SpeedReadout};
use crate::likert::Condition;
use crate::world::Road;
use ratatui::Frame;
use ratatui::layout::{Constraint, Layout, Rect};
use ratatui::style::{Modifier, Style};
use ratatui::symbols::border;
use ratatui::text::{Line, Span};
use ratatui::widgets::{Block, Borders, Clear, Paragraph, Wrap};

/// The smallest terminal drivepref draws in.
pub const MIN_WIDTH: u16 = 80;
pub const MIN_HEIGHT: u16 = 24;

fn bold(app: &App) -> Style {
    if app.color {
        Style::default().add_modifier(Modifier::BOLD)
    } else {
        Style::default()
    }
}

/// The title line, body and footer of every screen; below the minimum size, draws how large the
/// terminal must be instead and returns None.
pub fn screen_areas(frame: &mut Frame) -> Option<[Rect; 3]> {
    let area = frame.area();
    if area.width < MIN_WIDTH || area.height < MIN_HEIGHT {
        let msg = format!(
            "The terminal is too small: drivepref needs at least {MIN_WIDTH}x{MIN_HEIGHT}, \
             this one is {}x{}. Enlarge the window (q quits; your answers are saved).",
            area.width, area.height
        );
        frame.render_widget(Paragraph::new(msg).wrap(Wrap { trim: true }), area);
        return None;
    }
    Some(
        Layout::vertical([
            Constraint::Length(1),
            Constraint::Min(10),
            Constraint::Length(1),
        ])
        .areas(area),
    )
}

/// Draw the whole screen.
pub fn draw(app: &App, frame: &mut Frame) {
    let area = frame.area();
    let Some([title, body, footer]) = screen_areas(frame) else {
        return;
    };
    frame.render_widget(Paragraph::new(title_line(app)).style(bold(app)), title);
    match &app.screen {
        Screen::Elicit => draw_elicit(app, frame, body),
        Screen::Likert(i) => draw_likert(app, frame, body, *i),
        Screen::Summary => draw_summary(app, frame, body),
    }
    frame.render_widget(Paragraph::new(footer_line(app)), footer);
    match app.overlay {
        Overlay::Help => draw_help(frame, area),
        Overlay::ConfirmQuit => draw_confirm(app, frame, area),
        Overlay::ConfirmFinish => draw_confirm_finish(app, frame, area),
        Overlay::None => {}
    }
}

fn title_line(app: &App) -> String {
    let what = match &app.screen {
        Screen::Elicit => match &app.query {
            Some(q) => format!("query {} of {}", q.index, app.total),
            None => "preparing the first query".to_string(),
        },
        Screen::Likert(i) => format!("rating {} of {}", i + 1, app.likert.len()),
        Screen::Summary => "summary".to_string(),
    };
    format!(" drivepref -- {what}")
}

fn footer_line(app: &App) -> Line<'static> {
    let mut spans = Vec::new();
    for (k, what) in app.footer_keys() {
        spans.push(Span::styled(format!(" {k}"), bold(app)));
        spans.push(Span::raw(format!(" {what} ")));
    }
    Line::from(spans)
}

/// Borders drawn with plain ASCII, so every screen works on any terminal and in a log.
pub const ASCII_BORDER: border::Set = border::Set {
    top_left: "+",
    top_right: "+",
    bottom_left: "+",
    bottom_right: "+",
    vertical_left: "|",
    vertical_right: "|",
    horizontal_top: "-",
    horizontal_bottom: "-",
};

/// A bordered pane with a title, in ASCII.
pub fn block(title: &str) -> Block<'static> {
    Block::default()
        .borders(Borders::ALL)
        .border_set(ASCII_BORDER)
        .title(format!(" {title} "))
}

/// The elicitation screen's panes: A, B and the side panel (the replay viewer's too).
pub fn elicit_layout(area: Rect) -> [Rect; 3] {
    let side_w = if area.width >= 110 { 36 } else { 28 };
    Layout::horizontal([
        Constraint::Fill(1),
        Constraint::Fill(1),
        Constraint::Length(side_w),
    ])
    .areas(area)
}

/// The Likert screen's panes: the plot and the side panel (the replay viewer's too).
pub fn likert_layout(area: Rect) -> [Rect; 2] {
    Layout::horizontal([Constraint::Fill(1), Constraint::Fill(1)]).areas(area)
}

/// One bordered lane plot with its legend and note lines: what every screen draws a
/// trajectory with.
pub struct PlotPane<'a> {
    pub title: &'a str,
    pub human: &'a crate::world::Trajectory,
    pub other: &'a crate::world::Trajectory,
    pub y_range: (f64, f64),
    pub step: usize,
    pub playing: bool,
    pub braille: bool,
    pub color: bool,
    pub step_seconds: f64,
}

impl PlotPane<'_> {
    /// The pane as `app` shows it (its playback, renderer and colour).
    fn of<'a>(
        app: &App,
        title: &'a str,
        human: &'a crate::world::Trajectory,
        other: &'a crate::world::Trajectory,
        y_range: (f64, f64),
    ) -> PlotPane<'a> {
        PlotPane {
            title,
            human,
            other,
            y_range,
            step: app.playback.step,
            playing: app.playback.playing,
            braille: app.plot == crate::config::PlotStyle::Braille,
            color: app.color,
            step_seconds: app.step_seconds,
        }
    }

    pub fn draw(&self, frame: &mut Frame, pane: Rect) {
        let b = block(self.title);
        let inner = b.inner(pane);
        frame.render_widget(b, pane);
        let [plot, legend, speed, note] = Layout::vertical([
            Constraint::Min(3),
            Constraint::Length(1),
            Constraint::Length(1),
            Constraint::Length(1),
        ])
        .areas(inner);
        let road = Road::default();
        frame.render_widget(
            LanePlot {
                road: &road,
                human: self.human,
                other: self.other,
                step: self.step,
                y_range: self.y_range,
                braille: self.braille,
                color: self.color,
            },
            plot,
        );
        let t = self.step as f64 * self.step_seconds;
        let state = if self.playing { ">" } else { " " };
        let seen = Happenings::up_to(&road, self.human, self.other, self.step, X_RANGE);
        frame.render_widget(
            Paragraph::new(legend_line(
                &seen.other.speed,
                state,
                t,
                usize::from(legend.width),
            )),
            legend,
        );
        frame.render_widget(
            Paragraph::new(seen.human.speed.line(usize::from(speed.width))),
            speed,
        );
        let style = if self.color {
            Style::default().add_modifier(Modifier::BOLD)
        } else {
            Style::default()
        };
        frame.render_widget(
            Paragraph::new(seen.note(&road, self.step_seconds)).style(style),
            note,
        );
    }
}

/// `o you r other v 0.60->0.22  t=1.0s`: the key, the other car's speed at the start and at the
/// step shown (an oncoming car that slows, a car ahead that brakes), and the time; without the
/// speed where `width` is too narrow for it.
fn legend_line(other: &SpeedReadout, state: &str, t: f64, width: usize) -> String {
    let long = format!(
        "o you r other v {:.2}->{:.2} {state}t={t:.1}s",
        other.start, other.end
    );
    if long.chars().count() <= width {
        long
    } else {
        format!("o you r other {state}t={t:.1}s")
    }
}

fn draw_elicit(app: &App, frame: &mut Frame, area: Rect) {
    let [a_area, b_area, side] = elicit_layout(area);
    match &app.query {
        Some(q) => {
            let range = y_range(&[&q.a, &q.b]);
            for (title, human, pane) in [("A", &q.a, a_area), ("B", &q.b, b_area)] {
                PlotPane::of(app, title, human, &q.other, range).draw(frame, pane);
            }
        }
        None => {
            for (title, pane) in [("A", a_area), ("B", b_area)] {
                frame.render_widget(Paragraph::new("synthesizing...").block(block(title)), pane);
            }
        }
    }
    draw_side(app, frame, side);
}

/// The y-range of a Likert item: one scale for every item of its scenario, so its items
/// compare at a glance.
pub fn scenario_range(items: &[crate::likert::LikertItem], scenario: &str) -> (f64, f64) {
    let same: Vec<&crate::world::Trajectory> = items
        .iter()
        .filter(|it| it.scenario.name == scenario)
        .map(|it| &it.human)
        .collect();
    y_range(&same)
}

/// A signed bar of a weight in [−1, 1]: centre `|`, mean `=`, spread `.`.
pub fn weight_bar(mean: f64, sd: f64, width: usize) -> String {
    let half = (width / 2) as f64;
    let pos = |v: f64| (half + half * v.clamp(-1.0, 1.0)).round() as usize;
    let (m, lo, hi) = (pos(mean), pos(mean - sd), pos(mean + sd));
    let centre = width / 2;
    (0..width)
        .map(|i| {
            let filled = (i >= m.min(centre) && i <= m.max(centre)) && i != centre;
            if i == centre {
                '|'
            } else if filled {
                '='
            } else if i >= lo && i <= hi {
                '.'
            } else {
                '-'
            }
        })
        .collect()
}

fn draw_side(app: &App, frame: &mut Frame, area: Rect) {
    let b = block("your reward so far");
    let inner = b.inner(area);
    frame.render_widget(b, area);
    let bar_w = if inner.width >= 34 { 15 } else { 9 };
    let mut lines: Vec<Line> = Vec::new();
    // What just happened first: with ten weights below, the panel's foot may be cut off.
    if !app.status.is_empty() {
        lines.push(Line::raw(app.status.clone()));
        lines.push(Line::raw(""));
    }
    if let Some(q) = &app.query {
        for (i, name) in q.world.feature_names().iter().enumerate() {
            let name: String = name.chars().take(10).collect();
            lines.push(Line::raw(format!(
                "{name:<10} {} {:+.2}",
                weight_bar(q.mean[i], q.sd[i], bar_w),
                q.mean[i]
            )));
        }
        lines.push(Line::raw("(= mean, . spread)"));
        lines.push(Line::raw(""));
        lines.push(Line::raw(format!(
            "A vs B: {}",
            describe_difference(&Road::default(), &q.a, &q.b, &q.other)
        )));
        lines.push(Line::raw(""));
    }
    if app.thinking {
        lines.push(Line::styled(
            "thinking: synthesizing the next query...",
            bold(app),
        ));
    } else if let Some(q) = &app.query {
        lines.push(Line::raw(format!(
            "query ready ({:.0} ms), worth {:.2} bits",
            q.synth_ms, q.information_bits
        )));
        lines.push(Line::raw(format!(
            "A skip (s) counts as one of the {} questions.",
            app.total
        )));
        if app.suggests_stopping() {
            lines.push(Line::styled(
                format!(
                    "You can stop: the next answer would teach under {} bits. Press f to finish.",
                    app.stop_below_bits
                ),
                bold(app),
            ));
        }
        if let Some((answer, p)) = app.surprising_answer() {
            lines.push(Line::styled(
                format!(
                    "Your last answer ({}) contradicts the others (p = {p:.2}). A slip? Press u to undo it.",
                    answer.letter()
                ),
                bold(app),
            ));
        }
    }
    frame.render_widget(Paragraph::new(lines).wrap(Wrap { trim: false }), inner);
}

fn draw_likert(app: &App, frame: &mut Frame, area: Rect, i: usize) {
    let Some(item) = app.likert.get(i) else {
        return;
    };
    let [plot_area, side] = likert_layout(area);
    let range = scenario_range(&app.likert, &item.scenario.name);
    PlotPane::of(app, "how the car drives", &item.human, &item.other, range).draw(frame, plot_area);
    let b = block("rate it");
    let inner = b.inner(side);
    frame.render_widget(b, side);
    let mut lines = vec![
        Line::styled(format!("scenario: {}", item.scenario.name), bold(app)),
        Line::raw(item.scenario.description.clone()),
        Line::raw(""),
        Line::raw("How closely does this drive the way you want a car to drive?"),
        Line::raw(""),
        Line::raw("1 = not at all ... 7 = exactly"),
        Line::raw(""),
    ];
    let scale: String = crate::likert::RATING_SCALE
        .map(|k| {
            if app.ratings.get(i).copied().flatten() == Some(k) {
                format!("[{k}]")
            } else {
                format!(" {k} ")
            }
        })
        .collect();
    lines.push(Line::raw(scale));
    lines.push(Line::raw(""));
    lines.push(Line::raw(format!(
        "{} of {} rated. The order is random, and which reward drove each trajectory is hidden \
         until the end. u takes back the last rating.",
        app.ratings.iter().filter(|r| r.is_some()).count(),
        app.likert.len()
    )));
    if !app.status.is_empty() {
        lines.push(Line::raw(app.status.clone()));
    }
    frame.render_widget(Paragraph::new(lines).wrap(Wrap { trim: false }), inner);
}

fn draw_summary(app: &App, frame: &mut Frame, area: Rect) {
    let b = block("how you rated the learned reward");
    let inner = b.inner(area);
    frame.render_widget(b, area);
    let computed;
    let summary = match &app.summary {
        Some(s) => s,
        None => {
            computed = app.summarize();
            &computed
        }
    };
    let bar_w = usize::from(inner.width.saturating_sub(40)).clamp(7, 49);
    let mut lines = vec![Line::raw("Mean rating (1-7) per condition:"), Line::raw("")];
    for (c, mean, n) in &summary.means {
        let filled = if mean.is_finite() {
            ((mean / 7.0) * bar_w as f64).round() as usize
        } else {
            0
        };
        let bar: String = "#".repeat(filled.min(bar_w)) + &".".repeat(bar_w - filled.min(bar_w));
        let label = match c {
            Condition::Learned => "w*  learned",
            Condition::Slight => "w1  slight perturbation",
            Condition::Large => "w2  large perturbation",
        };
        let mean_txt = if mean.is_finite() {
            format!("{mean:.2}")
        } else {
            "-".into()
        };
        lines.push(Line::raw(format!("{label:<24} {bar} {mean_txt} (n={n})")));
    }
    lines.push(Line::raw(""));
    lines.push(Line::raw(match summary.anova {
        Some((f, d1, d2, p)) => {
            // Four decimals, as a reader quotes a p-value; below them "p < 0.0001", not a
            // p of exactly 0.
            let p = if p < 1e-4 {
                "p < 0.0001".to_string()
            } else {
                format!("p = {p:.4}")
            };
            format!("One-way ANOVA of rating on condition: F({d1}, {d2}) = {f:.2}, {p}")
        }
        None => "One-way ANOVA: not enough ratings.".to_string(),
    }));
    lines.push(Line::raw(""));
    // The blinding lifted: which items the learned reward drove, and the reward itself.
    let learned: Vec<String> = app
        .likert
        .iter()
        .enumerate()
        .filter(|(_, it)| it.condition == Condition::Learned)
        .map(|(i, _)| (i + 1).to_string())
        .collect();
    if let Some(w) = app
        .likert
        .iter()
        .find(|it| it.condition == Condition::Learned)
    {
        lines.push(Line::raw(format!(
            "The learned reward w* drove items {}.",
            learned.join(", ")
        )));
        let names = app.world.unwrap_or_default().feature_names();
        let weights: Vec<String> = names
            .iter()
            .zip(w.weights.iter())
            .map(|(n, x)| format!("{n} {x:+.2}"))
            .collect();
        lines.push(Line::raw(format!("w*: {}", weights.join(", "))));
        lines.push(Line::raw(""));
    }
    if !app.dropped.is_empty() {
        let which: Vec<String> = app
            .dropped
            .iter()
            .map(|(sc, c)| format!("{sc} {}", c.name()))
            .collect();
        lines.push(Line::raw(format!(
            "{} perturbation(s) not shown: no visible difference from w*'s trajectory ({}).",
            app.dropped.len(),
            which.join(", ")
        )));
        lines.push(Line::raw(""));
    }
    if !app.finished {
        lines.push(Line::raw(
            "u takes back the last rating; q ends the session.",
        ));
        lines.push(Line::raw(""));
    }
    if let Some(p) = &app.session_path {
        lines.push(Line::raw(format!("Everything is saved in {p}.")));
        lines.push(Line::raw(format!(
            "`drivepref export {p}` prints the learned weights."
        )));
    }
    frame.render_widget(Paragraph::new(lines).wrap(Wrap { trim: false }), inner);
}

fn centered(area: Rect, w: u16, h: u16) -> Rect {
    let w = w.min(area.width);
    let h = h.min(area.height);
    Rect {
        x: area.x + (area.width - w) / 2,
        y: area.y + (area.height - h) / 2,
        width: w,
        height: h,
    }
}

/// Every key, for the help overlay.
pub const HELP: [(&str, &str); 13] = [
    ("a", "A is better"),
    ("b", "B is better"),
    ("=", "A and B are about equal"),
    ("s", "skip (counts as a question)"),
    ("u", "undo the last answer/rating"),
    ("f", "finish asking (asks first)"),
    ("1-7", "rate a trajectory (ratings)"),
    ("space", "play / pause the 5 steps"),
    ("<- ->", "step back / forward in time"),
    ("?", "show / hide this help"),
    ("q, esc", "quit (asks; nothing is lost)"),
    ("ctrl-c", "quit at once (nothing lost)"),
    ("y / n", "confirm / cancel"),
];

/// What the lane plots draw, for the help overlay (docs/guide.md, "The elicitation screen", lists the same).
pub const PLOT_LEGEND: [&str; 11] = [
    "# road edge   : lane line   . the other car's path",
    "o your car now, r the other; * your start, + its start",
    "1 2 3 4  both cars at 0.2 0.4 0.6 0.8 s (same digit, same",
    "         instant); | / \\ - your path; ~ a step backwards",
    "( )  the sides of a car's body: at the start, now, nearest",
    "     the edge, and where the cars come closest",
    "X your car where the cars first touch; x the other car then",
    "< > ^ v  a car beyond a side, the top or the bottom",
    "One vertical scale for all plots (top speed ~3/4). r other v: its speed.",
    "Notes: touch 0.6s (contact), near miss, ! touch +0.4s (0.4 s after the end,",
    "if both go on as they end), on / over edge, off road, reverses, stops.",
];

fn draw_help(frame: &mut Frame, area: Rect) {
    // The keys in two columns, so that the whole legend fits an 80x24 terminal.
    let key_rows = HELP.len().div_ceil(2);
    let r = centered(area, 78, (key_rows + PLOT_LEGEND.len()) as u16 + 5);
    frame.render_widget(Clear, r);
    let mut lines = vec![Line::raw(
        "Which of the two trajectories, A or B, drives more the way you want a car to drive?",
    )];
    lines.extend(PLOT_LEGEND.iter().map(|l| Line::raw(*l)));
    lines.push(Line::raw(""));
    let key = |i: usize| {
        HELP.get(i)
            .map(|(k, what)| format!("{k:<7} {what}"))
            .unwrap_or_default()
    };
    for row in 0..key_rows {
        let (left, right) = (key(row), key(row + key_rows));
        let left: String = left.chars().take(37).collect();
        let right: String = right.chars().take(37).collect();
        lines.push(Line::raw(format!("{left:<38}{right}")));
    }
    frame.render_widget(Paragraph::new(lines).block(block("help")), r);
}

fn draw_confirm_finish(app: &App, frame: &mut Frame, area: Rect) {
    let r = centered(area, 56, 9);
    frame.render_widget(Clear, r);
    let asked = app.query.as_ref().map_or(0, |q| q.index - 1);
    let informative = app.query.as_ref().map_or(0, |q| q.informative);
    let mut lines = vec![Line::raw(format!(
        "Stop asking after {asked} of {} questions?",
        app.total
    ))];
    if informative == 0 {
        lines.push(Line::styled(
            "Warning: every answer so far is a skip, so nothing was learned: the ratings \
             would judge a reward drawn from the prior.",
            bold(app),
        ));
    } else {
        lines.push(Line::raw("The ratings of the learned reward come next."));
    }
    lines.push(Line::raw("y goes to the ratings, n keeps asking."));
    frame.render_widget(
        Paragraph::new(lines)
            .wrap(Wrap { trim: false })
            .block(block("finish")),
        r,
    );
}

fn draw_confirm(app: &App, frame: &mut Frame, area: Rect) {
    let r = centered(area, 56, 6);
    frame.render_widget(Clear, r);
    let saved = match &app.session_path {
        Some(p) => format!("Every answer is saved in {p}."),
        None => "Every answer so far is kept.".to_string(),
    };
    let lines = vec![
        Line::raw("Quit drivepref?"),
        Line::raw(saved),
        Line::raw("y quits, n goes back."),
    ];
    frame.render_widget(
        Paragraph::new(lines)
            .wrap(Wrap { trim: false })
            .block(block("quit")),
        r,
    );
}
