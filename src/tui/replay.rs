//! The replay viewer: step through a recorded session's queries as they were shown, with the
//! answer and the posterior after it.

use super::lane_plot::{LanePlot, y_range};
use super::view::{block, screen_areas, weight_bar};
use crate::reward::{Answer, Weights};
use crate::session::{Event, Journal};
use crate::world::{Road, Trajectory, World, WorldModel};
use ratatui::Frame;
use ratatui::crossterm::event::{self, Event as TermEvent, KeyCode, KeyEventKind, KeyModifiers};
use ratatui::layout::{Constraint, Layout};
use ratatui::text::Line;
use ratatui::widgets::Paragraph;
use std::io;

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
    pub current: usize,
    pub title: String,
}

impl ReplayView {
    /// The answered queries of a journal (undone ones skipped, as in the posterior).
    pub fn from_journal(world: &World, journal: &Journal, title: String) -> Self {
        let mut steps: Vec<ReplayStep> = Vec::new();
        let mut shown = None;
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
                _ => {}
            }
        }
        ReplayView {
            world: world.model,
            steps,
            current: 0,
            title,
        }
    }

    /// Draw the step shown (cannot change the model).
    pub fn draw(&self, frame: &mut Frame) {
        let Some([title, body, footer]) = screen_areas(frame) else {
            return;
        };
        let Some(s) = self.steps.get(self.current) else {
            frame.render_widget(Paragraph::new("This session holds no answers yet."), body);
            return;
        };
        frame.render_widget(
            Paragraph::new(format!(
                " drivepref replay -- query {} of {}  ({})",
                s.index,
                self.steps.len(),
                self.title
            )),
            title,
        );
        let [pa, pb, side] = Layout::horizontal([
            Constraint::Fill(1),
            Constraint::Fill(1),
            Constraint::Length(28),
        ])
        .areas(body);
        let road = Road::default();
        let range = y_range(&[&s.a, &s.b, &s.other]);
        for (name, human, pane, letter) in [("A", &s.a, pa, Answer::A), ("B", &s.b, pb, Answer::B)]
        {
            let chosen = if s.answer == letter { " (chosen)" } else { "" };
            let b = block(&format!("{name}{chosen}"));
            let inner = b.inner(pane);
            frame.render_widget(b, pane);
            frame.render_widget(
                LanePlot {
                    road: &road,
                    human,
                    other: &s.other,
                    step: 5,
                    y_range: range,
                    braille: false,
                    color: false,
                },
                inner,
            );
        }
        let b = block("posterior after");
        let inner = b.inner(side);
        frame.render_widget(b, side);
        let mut lines = vec![
            Line::raw(format!("answer: {}", s.answer.letter())),
            Line::raw(""),
        ];
        for (i, name) in self.world.feature_names().iter().enumerate() {
            let name: String = name.chars().take(10).collect();
            lines.push(Line::raw(format!(
                "{name:<10} {} {:+.2}",
                weight_bar(s.mean_after[i], 0.0, 9),
                s.mean_after[i]
            )));
        }
        if let Some(m) = s.m_after {
            lines.push(Line::raw(""));
            lines.push(Line::raw(format!("m = {m:.4}")));
        }
        frame.render_widget(Paragraph::new(lines), inner);
        frame.render_widget(
            Paragraph::new(" <-/-> previous/next query   q quit"),
            footer,
        );
    }
}

/// Run the viewer until `q`.
pub fn run(mut view: ReplayView) -> io::Result<()> {
    let mut terminal = ratatui::init();
    let result = (|| -> io::Result<()> {
        loop {
            terminal.draw(|f| view.draw(f))?;
            if let TermEvent::Key(k) = event::read()? {
                if k.kind != KeyEventKind::Press {
                    continue;
                }
                match k.code {
                    KeyCode::Char('q') | KeyCode::Esc => return Ok(()),
                    KeyCode::Char('c') if k.modifiers.contains(KeyModifiers::CONTROL) => {
                        return Ok(());
                    }
                    KeyCode::Left => view.current = view.current.saturating_sub(1),
                    KeyCode::Right => {
                        view.current = (view.current + 1).min(view.steps.len().saturating_sub(1))
                    }
                    _ => {}
                }
            }
        }
    })();
    ratatui::restore();
    result
}
