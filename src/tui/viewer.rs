//! The replay viewer: step through a recorded session's queries as they were shown, with the
//! answer and the posterior after it, then its Likert ratings, in the live screens' layout and
//! scale.

use super::lane_plot::y_range;
use super::view::{PlotPane, block, elicit_layout, likert_layout, screen_areas, weight_bar};
use crate::likert::{Condition, LikertItem};
use crate::reward::{Answer, Weights};
use crate::session::{Event, Journal};
use crate::world::scenario::NamedScenario;
use crate::world::{Bounds, Trajectory, World, WorldModel};
use ratatui::Frame;
use ratatui::crossterm::event::{self, Event as TermEvent, KeyCode, KeyEventKind, KeyModifiers};
use ratatui::text::Line;
use ratatui::widgets::{Paragraph, Wrap};
use std::io;

/// One Likert rating as recorded, its trajectory replanned for its weights.
#[derive(Clone, Debug, PartialEq)]
pub struct ReplayRating {
    pub item: LikertItem,
    pub rating: u8,
}

/// One answered query as recorded.
#[derive(Clone, Debug, PartialEq)]
pub struct ReplayStep {
    pub index: usize,
    pub other: Trajectory,
    pub a: Trajectory,
    pub b: Trajectory,
    pub psi: Weights,
    pub answer: Answer,
    pub mean_after: Weights,
    pub m_after: Option<f64>,
}

/// The viewer's model.
#[derive(Clone, Debug, PartialEq)]
pub struct ReplayView {
    /// The world the session was in.
    pub world: WorldModel,
    pub steps: Vec<ReplayStep>,
    /// The ratings kept (undone ones taken out), in the order given.
    pub ratings: Vec<ReplayRating>,
    /// Index into the queries, then the ratings.
    pub current: usize,
    /// The step shown (0 … T), and whether it plays: time as on the live screens.
    pub step: usize,
    pub playing: bool,
    /// Seconds per step of the session's world (`world.dt`).
    pub step_seconds: f64,
    pub title: String,
}

impl ReplayView {
    /// The answered queries of a journal (undone ones skipped, as in the posterior), and its
    /// Likert ratings, each trajectory planned again for the weights recorded, in the scenarios
    /// the phase recorded (older journals: the built-in ones of their format).
    pub fn from_journal(
        world: &World,
        bounds: &Bounds,
        planner: &crate::optim::Settings,
        journal: &Journal,
        title: String,
    ) -> Self {
        let mut steps: Vec<ReplayStep> = Vec::new();
        let mut shown = None;
        let mut scenarios: Option<Vec<NamedScenario>> = None;
        let mut ratings: Vec<ReplayRating> = Vec::new();
        for (_, ev) in &journal.events {
            match ev {
                Event::Query(q) => shown = Some(q.query.clone()),
                Event::Answer {
                    index,
                    answer,
                    posterior_mean,
                    m,
                    ..
                } => {
                    if let Some(q) = shown.take() {
                        let t = q.trajectories(world);
                        steps.push(ReplayStep {
                            index: *index,
                            other: t.other,
                            a: t.a,
                            b: t.b,
                            psi: q.psi,
                            answer: *answer,
                            mean_after: *posterior_mean,
                            m_after: *m,
                        });
                    }
                }
                Event::Undo { .. } => {
                    steps.pop();
                }
                Event::Phase {
                    scenarios: Some(sc),
                    ..
                } => scenarios = Some(sc.clone()),
                Event::Likert(rec) => {
                    let known = scenarios.get_or_insert_with(|| {
                        crate::config::Config::scenarios_of(world.model, journal.header.format)
                    });
                    let (Some(sc), Some(condition)) = (
                        known.iter().find(|s| s.name == rec.scenario),
                        Condition::parse(&rec.condition),
                    ) else {
                        continue;
                    };
                    // Planning is bounded by the header's (range-checked) iteration limits only
                    // for bounded weights: a weight such as 1e308 overflows every reward and the
                    // planner's line search need not end. `replay` refuses such a journal before
                    // it opens the viewer; the viewer itself never plans for one either.
                    if crate::session::rebuild::check_likert_weights(&rec.weights).is_err() {
                        continue;
                    }
                    let (controls, human) =
                        crate::likert::optimal_trajectory(world, bounds, sc, &rec.weights, planner);
                    ratings.push(ReplayRating {
                        item: LikertItem {
                            scenario: sc.clone(),
                            condition,
                            weights: rec.weights,
                            controls,
                            own_controls: None,
                            human,
                            other: sc.scenario.other_trajectory(world),
                        },
                        rating: rec.rating,
                    });
                }
                Event::LikertUndo { .. } => {
                    ratings.pop();
                }
                _ => {}
            }
        }
        ReplayView {
            world: world.model,
            steps,
            ratings,
            current: 0,
            step_seconds: world.dynamics.dt,
            title,
            step: crate::world::HORIZON,
            playing: false,
        }
    }

    /// Queries and ratings in all.
    pub fn len(&self) -> usize {
        self.steps.len() + self.ratings.len()
    }

    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Draw the query or rating shown (cannot change the model).
    pub fn draw(&self, frame: &mut Frame) {
        let Some([title, body, footer]) = screen_areas(frame) else {
            return;
        };
        frame.render_widget(
            Paragraph::new(" n/p next/previous   space play   <-/-> step in time   q quit"),
            footer,
        );
        if let Some(s) = self.steps.get(self.current) {
            self.draw_query(frame, title, body, s);
        } else if let Some(r) = self.ratings.get(self.current - self.steps.len()) {
            self.draw_rating(frame, title, body, r);
        } else {
            frame.render_widget(Paragraph::new("This session holds no answers yet."), body);
        }
    }

    fn pane<'a>(
        &self,
        title: &'a str,
        human: &'a Trajectory,
        other: &'a Trajectory,
        y_range: (f64, f64),
    ) -> PlotPane<'a> {
        PlotPane {
            title,
            human,
            other,
            y_range,
            step: self.step,
            playing: self.playing,
            braille: false,
            color: super::color_enabled(),
            step_seconds: self.step_seconds,
        }
    }

    fn draw_query(
        &self,
        frame: &mut Frame,
        title: ratatui::layout::Rect,
        body: ratatui::layout::Rect,
        s: &ReplayStep,
    ) {
        frame.render_widget(
            Paragraph::new(format!(
                " drivepref replay -- query {} of {}  ({})",
                s.index,
                self.steps.len(),
                self.title
            )),
            title,
        );
        let [pa, pb, side] = elicit_layout(body);
        let range = y_range(&[&s.a, &s.b]);
        for (name, human, pane, letter) in [("A", &s.a, pa, Answer::A), ("B", &s.b, pb, Answer::B)]
        {
            let chosen = if s.answer == letter {
                format!("{name} (chosen)")
            } else {
                name.to_string()
            };
            self.pane(&chosen, human, &s.other, range).draw(frame, pane);
        }
        let b = block("posterior after");
        let inner = b.inner(side);
        frame.render_widget(b, side);
        let mut lines = vec![
            Line::raw(format!("answer: {}", s.answer.letter())),
            Line::raw(""),
        ];
        let bar_w = if inner.width >= 34 { 15 } else { 9 };
        for (i, name) in self.world.feature_names().iter().enumerate() {
            let name: String = name.chars().take(10).collect();
            lines.push(Line::raw(format!(
                "{name:<10} {} {:+.2}",
                weight_bar(s.mean_after[i], 0.0, bar_w),
                s.mean_after[i]
            )));
        }
        if let Some(m) = s.m_after {
            lines.push(Line::raw(""));
            lines.push(Line::raw(format!("m = {m:.4}")));
        }
        frame.render_widget(Paragraph::new(lines), inner);
    }

    fn draw_rating(
        &self,
        frame: &mut Frame,
        title: ratatui::layout::Rect,
        body: ratatui::layout::Rect,
        r: &ReplayRating,
    ) {
        let k = self.current - self.steps.len() + 1;
        frame.render_widget(
            Paragraph::new(format!(
                " drivepref replay -- rating {k} of {}  ({})",
                self.ratings.len(),
                self.title
            )),
            title,
        );
        let [plot, side] = likert_layout(body);
        let items: Vec<LikertItem> = self.ratings.iter().map(|r| r.item.clone()).collect();
        let range = super::view::scenario_range(&items, &r.item.scenario.name);
        self.pane("how the car drove", &r.item.human, &r.item.other, range)
            .draw(frame, plot);
        let b = block("rated");
        let inner = b.inner(side);
        frame.render_widget(b, side);
        let label = match r.item.condition {
            Condition::Learned => "w*, the learned reward",
            Condition::Slight => "w1, a slight perturbation",
            Condition::Large => "w2, a large perturbation",
        };
        let lines = vec![
            Line::raw(format!("scenario: {}", r.item.scenario.name)),
            Line::raw(r.item.scenario.description.clone()),
            Line::raw(""),
            Line::raw(format!("trajectory of {label}")),
            Line::raw(format!("rated {} of 7", r.rating)),
        ];
        frame.render_widget(Paragraph::new(lines).wrap(Wrap { trim: false }), inner);
    }
}

impl ReplayView {
    /// Apply a key: `n`/`p` (or page down/up) the next or previous query or rating, shown whole;
    /// `<-`/`->` one step back or forward in time and `space` play, as on the live screens.
    /// Returns false on quit.
    pub fn on_key(&mut self, code: KeyCode, modifiers: KeyModifiers) -> bool {
        let last = crate::world::HORIZON;
        match code {
            KeyCode::Char('q') | KeyCode::Esc => return false,
            KeyCode::Char('c') if modifiers.contains(KeyModifiers::CONTROL) => return false,
            KeyCode::Char('p') | KeyCode::PageUp => {
                self.current = self.current.saturating_sub(1);
                (self.step, self.playing) = (last, false);
            }
            KeyCode::Char('n') | KeyCode::PageDown => {
                self.current = (self.current + 1).min(self.len().saturating_sub(1));
                (self.step, self.playing) = (last, false);
            }
            KeyCode::Left => (self.step, self.playing) = (self.step.saturating_sub(1), false),
            KeyCode::Right => (self.step, self.playing) = ((self.step + 1).min(last), false),
            KeyCode::Char(' ') => {
                if self.playing {
                    self.playing = false;
                } else {
                    if self.step >= last {
                        self.step = 0;
                    }
                    self.playing = true;
                }
            }
            _ => {}
        }
        true
    }

    /// One tick of playback (every 0.25 s while playing).
    pub fn tick(&mut self) {
        if self.playing {
            if self.step >= crate::world::HORIZON {
                self.playing = false;
            } else {
                self.step += 1;
            }
        }
    }
}

/// Run the viewer until `q`.
pub fn run(mut view: ReplayView) -> io::Result<()> {
    let mut terminal = ratatui::init();
    let result = (|| -> io::Result<()> {
        loop {
            terminal.draw(|f| view.draw(f))?;
            if !event::poll(std::time::Duration::from_millis(250))? {
                view.tick();
                continue;
            }
            if let TermEvent::Key(k) = event::read()? {
                if k.kind != KeyEventKind::Press {
                    continue;
                }
                if !view.on_key(k.code, k.modifiers) {
                    return Ok(());
                }
            }
        }
    })();
    ratatui::restore();
    result
}
