//! The TUI's state and how messages change it (the Elm pattern: Model, Message, update).
//! Drawing is in `view.rs` and cannot change anything here.

use super::worker::{QueryView, Reply, Request};
use crate::config::PlotStyle;
use crate::likert::{Condition, LikertItem};
use crate::reward::Answer;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyEventKind, KeyModifiers};

/// The screen in front of the user.
#[derive(Clone, Debug, PartialEq)]
pub enum Screen {
    /// Answering A or B.
    Elicit,
    /// Rating trajectories 1–7; the index of the item shown.
    Likert(usize),
    /// Mean ratings and the ANOVA.
    Summary,
}

/// A window over the screen.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Overlay {
    None,
    Help,
    ConfirmQuit,
    /// `f` was pressed: stop asking and go to the ratings?
    ConfirmFinish,
}

/// Playback of the 5 steps: the step shown (0..=5) and whether it advances by itself.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Playback {
    pub step: usize,
    pub playing: bool,
}

/// Mean rating per condition and the one-way ANOVA of rating on condition.
#[derive(Clone, Debug, PartialEq)]
pub struct LikertSummary {
    pub means: Vec<(Condition, f64, usize)>,
    pub anova: Option<(f64, usize, usize, f64)>,
}

/// The model.
#[derive(Clone, Debug, PartialEq)]
pub struct App {
    pub screen: Screen,
    pub overlay: Overlay,
    pub query: Option<QueryView>,
    /// The engine is working on the next query.
    pub thinking: bool,
    pub playback: Playback,
    pub total: usize,
    pub plot: PlotStyle,
    pub color: bool,
    /// Where the journal is written (shown to the user).
    pub session_path: Option<String>,
    /// Seconds per step of the world (`world.dt`), for the time shown under the plots.
    pub step_seconds: f64,
    pub likert: Vec<LikertItem>,
    pub ratings: Vec<Option<u8>>,
    /// Perturbations left out of the ratings: their trajectory looked the same as w*'s.
    pub dropped: Vec<(String, Condition)>,
    pub summary: Option<LikertSummary>,
    /// A one-line message (errors, "nothing to undo").
    pub status: String,
    /// Suggest stopping once the next answer is expected to teach fewer bits than this.
    pub stop_below_bits: f64,
    /// The end of the session is recorded (on quitting from the summary).
    pub finished: bool,
    /// The terminal is smaller than the screens need: the too-small message is up, nothing else
    /// is visible, and every key but quit is ignored.
    pub too_small: bool,
    pub quit: bool,
    /// The world of the session, once the engine has said (names the features).
    pub world: Option<crate::world::WorldModel>,
    /// An undo of an answer was asked: the next query's arrival confirms it on screen.
    pub undoing: bool,
}

/// Something that happened.
#[derive(Clone, Debug, PartialEq)]
pub enum Message {
    Key(KeyEvent),
    Engine(Reply),
    /// Time passed (drives playback).
    Tick,
    /// The terminal is now this many columns by rows.
    Resize(u16, u16),
}

/// An answer the posterior gave less than this probability is flagged, with an offer to undo.
pub const SURPRISE_BELOW: f64 = 0.1;

/// The number of playback steps (one per control).
pub const STEPS: usize = crate::world::HORIZON;

impl App {
    pub fn new(total: usize, plot: PlotStyle, color: bool, session_path: Option<String>) -> Self {
        App {
            screen: Screen::Elicit,
            overlay: Overlay::None,
            query: None,
            thinking: true,
            playback: Playback {
                step: STEPS,
                playing: false,
            },
            total,
            plot,
            color,
            session_path,
            step_seconds: crate::world::car::Dynamics::default().dt,
            likert: Vec::new(),
            ratings: Vec::new(),
            dropped: Vec::new(),
            summary: None,
            status: String::new(),
            stop_below_bits: crate::config::TuiSection::default().stop_below_bits,
            too_small: false,
            finished: false,
            quit: false,
            undoing: false,
            world: None,
        }
    }

    /// Seconds per step of the world shown (config `world.dt`).
    pub fn with_step_seconds(mut self, dt: f64) -> Self {
        self.step_seconds = dt;
        self
    }

    /// The stopping threshold ε, in bits (config `tui.stop_below_bits`).
    pub fn with_stop_below(mut self, bits: f64) -> Self {
        self.stop_below_bits = bits;
        self
    }

    /// Whether the side panel suggests stopping: the best next query is expected to teach
    /// less than ε.
    pub fn suggests_stopping(&self) -> bool {
        self.query
            .as_ref()
            .is_some_and(|q| q.index > 1 && q.information_bits < self.stop_below_bits)
    }

    /// The previous answer, if the posterior found it very unlikely (p < 0.1): a possible slip.
    /// Only a strict answer (A or B) can contradict, and only once two answers came before it.
    pub fn surprising_answer(&self) -> Option<(Answer, f64)> {
        let q = self.query.as_ref()?;
        q.previous
            .filter(|(a, p)| matches!(a, Answer::A | Answer::B) && *p < SURPRISE_BELOW)
            .filter(|_| q.index >= 4)
    }

    /// Apply a message; returns the requests for the engine.
    pub fn update(&mut self, msg: Message) -> Vec<Request> {
        match msg {
            Message::Tick => {
                if self.playback.playing {
                    if self.playback.step >= STEPS {
                        self.playback.playing = false;
                    } else {
                        self.playback.step += 1;
                    }
                }
                Vec::new()
            }
            Message::Engine(reply) => self.on_reply(reply),
            Message::Resize(width, height) => {
                self.too_small = width < super::view::MIN_WIDTH || height < super::view::MIN_HEIGHT;
                Vec::new()
            }
            Message::Key(key) => {
                if key.kind != KeyEventKind::Press {
                    return Vec::new();
                }
                self.on_key(key)
            }
        }
    }

    fn on_reply(&mut self, reply: Reply) -> Vec<Request> {
        match reply {
            Reply::Query(q) => {
                self.thinking = false;
                if std::mem::take(&mut self.undoing) {
                    self.status = format!(
                        "Undone: your answer to query {} is taken back; answer it again.",
                        q.index
                    );
                }
                self.world = Some(q.world);
                self.query = Some(*q);
                self.playback = Playback {
                    step: STEPS,
                    playing: false,
                };
                self.screen = Screen::Elicit;
            }
            Reply::Likert(start) => {
                self.thinking = false;
                let start = *start;
                self.world = Some(start.world);
                self.ratings = (0..start.items.len())
                    .map(|i| start.given.get(i).copied())
                    .collect();
                self.likert = start.items;
                self.dropped = start.dropped;
                self.playback = Playback {
                    step: STEPS,
                    playing: false,
                };
                match self.ratings.iter().position(Option::is_none) {
                    Some(i) => self.screen = Screen::Likert(i),
                    None => {
                        // Every item is rated (a session stopped at its summary): the end is
                        // recorded on quitting.
                        self.summary = Some(self.summarize());
                        self.screen = Screen::Summary;
                    }
                }
            }
            Reply::Recorded => {}
            Reply::NothingToUndo => {
                self.thinking = false;
                self.undoing = false;
                self.status = "nothing to undo".into();
            }
            Reply::Failed(e) => {
                self.thinking = false;
                self.status = e;
            }
        }
        Vec::new()
    }

    fn on_key(&mut self, key: KeyEvent) -> Vec<Request> {
        if key.modifiers.contains(KeyModifiers::CONTROL) && key.code == KeyCode::Char('c') {
            // Ctrl-C quits at once: every answer is already in the journal.
            return self.quit_now();
        }
        if self.too_small {
            // Only the too-small message is on screen: a key must not answer a hidden question.
            if key.code == KeyCode::Char('q') {
                return self.quit_now();
            }
            return Vec::new();
        }
        match self.overlay {
            Overlay::Help => {
                if matches!(
                    key.code,
                    KeyCode::Char('?') | KeyCode::Esc | KeyCode::Char('q')
                ) {
                    self.overlay = Overlay::None;
                }
                return Vec::new();
            }
            Overlay::ConfirmQuit => {
                match key.code {
                    KeyCode::Char('y') | KeyCode::Char('q') | KeyCode::Enter => {
                        return self.quit_now();
                    }
                    KeyCode::Char('n') | KeyCode::Esc => self.overlay = Overlay::None,
                    _ => {}
                }
                return Vec::new();
            }
            Overlay::ConfirmFinish => {
                return match key.code {
                    KeyCode::Char('y') | KeyCode::Enter => {
                        self.overlay = Overlay::None;
                        self.ask(Request::StopAsking)
                    }
                    KeyCode::Char('n') | KeyCode::Esc | KeyCode::Char('q') => {
                        self.overlay = Overlay::None;
                        Vec::new()
                    }
                    _ => Vec::new(),
                };
            }
            Overlay::None => {}
        }
        match key.code {
            KeyCode::Char('?') => {
                self.overlay = Overlay::Help;
                return Vec::new();
            }
            KeyCode::Char('q') | KeyCode::Esc => {
                self.overlay = Overlay::ConfirmQuit;
                return Vec::new();
            }
            KeyCode::Char(' ') => {
                if self.playback.playing {
                    self.playback.playing = false;
                } else {
                    if self.playback.step >= STEPS {
                        self.playback.step = 0;
                    }
                    self.playback.playing = true;
                }
                return Vec::new();
            }
            KeyCode::Left => {
                self.playback.playing = false;
                self.playback.step = self.playback.step.saturating_sub(1);
                return Vec::new();
            }
            KeyCode::Right => {
                self.playback.playing = false;
                self.playback.step = (self.playback.step + 1).min(STEPS);
                return Vec::new();
            }
            _ => {}
        }
        match self.screen.clone() {
            Screen::Elicit => self.on_elicit_key(key.code),
            Screen::Likert(i) => self.on_likert_key(i, key.code),
            // The last rating can still be taken back from the summary.
            Screen::Summary if key.code == KeyCode::Char('u') => {
                self.undo_rating(self.likert.len())
            }
            Screen::Summary => Vec::new(),
        }
    }

    fn on_elicit_key(&mut self, code: KeyCode) -> Vec<Request> {
        // No query on screen (still preparing, or the engine failed): nothing to answer.
        if self.thinking || self.query.is_none() {
            return Vec::new();
        }
        let answer = match code {
            KeyCode::Char('a') | KeyCode::Char('A') => Answer::A,
            KeyCode::Char('b') | KeyCode::Char('B') => Answer::B,
            KeyCode::Char('=') => Answer::Equal,
            KeyCode::Char('s') => Answer::Skip,
            KeyCode::Char('f') => {
                if self.query.as_ref().is_some_and(|q| q.index > 1) {
                    // With only skips so far, the dialog warns that nothing was learned.
                    self.overlay = Overlay::ConfirmFinish;
                } else {
                    self.status = "answer at least one query first".into();
                }
                return Vec::new();
            }
            KeyCode::Char('u') => {
                let out = self.once_answered(Request::Undo, "nothing to undo");
                self.undoing = !out.is_empty();
                return out;
            }
            _ => return Vec::new(),
        };
        self.ask(Request::Answer {
            answer,
            response_ms: 0.0,
        })
    }

    /// Send `request` to the engine and wait for its reply.
    fn ask(&mut self, request: Request) -> Vec<Request> {
        self.thinking = true;
        self.status.clear();
        vec![request]
    }

    /// `request` if a query has been answered in this session, else the status `otherwise`.
    fn once_answered(&mut self, request: Request, otherwise: &str) -> Vec<Request> {
        if self.query.as_ref().is_some_and(|q| q.index > 1) {
            self.ask(request)
        } else {
            self.status = otherwise.into();
            Vec::new()
        }
    }

    fn on_likert_key(&mut self, i: usize, code: KeyCode) -> Vec<Request> {
        let KeyCode::Char(c) = code else {
            return Vec::new();
        };
        if c == 'u' {
            return self.undo_rating(i);
        }
        let Some(rating) = c
            .to_digit(10)
            .and_then(|d| u8::try_from(d).ok())
            .filter(|d| crate::likert::RATING_SCALE.contains(d))
        else {
            return Vec::new();
        };
        if let Some(slot) = self.ratings.get_mut(i) {
            *slot = Some(rating);
        }
        self.status.clear();
        let out = vec![Request::Rate {
            index: i,
            rating,
            response_ms: 0.0,
        }];
        if i + 1 < self.likert.len() {
            self.show_item(i + 1);
        } else {
            // The end is recorded on quitting, so that `u` can still take the last rating back.
            self.summary = Some(self.summarize());
            self.screen = Screen::Summary;
        }
        out
    }

    /// Quit; from the summary, record the end of the session first.
    fn quit_now(&mut self) -> Vec<Request> {
        self.quit = true;
        if self.screen == Screen::Summary && !self.finished {
            self.finished = true;
            return vec![Request::Finish];
        }
        Vec::new()
    }

    /// `u` on item `i`: take back the rating of item `i − 1` and show it again.
    fn undo_rating(&mut self, i: usize) -> Vec<Request> {
        if self.finished || i == 0 || self.ratings.get(i - 1).copied().flatten().is_none() {
            self.status = "no rating to undo".into();
            return Vec::new();
        }
        self.ratings[i - 1] = None;
        self.status = format!("Undone: the rating of item {i} is taken back; rate it again.");
        self.show_item(i - 1);
        vec![Request::UndoRating { index: i - 1 }]
    }

    fn show_item(&mut self, i: usize) {
        self.screen = Screen::Likert(i);
        self.playback = Playback {
            step: STEPS,
            playing: false,
        };
    }

    /// Mean rating per condition and the ANOVA of rating on condition.
    pub fn summarize(&self) -> LikertSummary {
        let rated: Vec<(Condition, u8)> = self
            .likert
            .iter()
            .zip(&self.ratings)
            .filter_map(|(item, r)| r.map(|r| (item.condition, r)))
            .collect();
        let stats = crate::likert::LikertStats::of(&rated);
        // LikertStats lists the conditions in the order of Condition::ALL.
        let means = Condition::ALL
            .iter()
            .zip(&stats.means)
            .map(|(&c, &(_, n, mean))| (c, mean, n))
            .collect();
        let anova = match (stats.f, stats.df, stats.p) {
            (Some(f), Some((d1, d2)), Some(p)) => Some((f, d1, d2, p)),
            _ => None,
        };
        LikertSummary { means, anova }
    }

    /// The keys that work on the current screen, for the footer.
    pub fn footer_keys(&self) -> Vec<(&'static str, &'static str)> {
        match self.overlay {
            Overlay::Help => return vec![("?/esc", "close help")],
            Overlay::ConfirmQuit => return vec![("y", "quit"), ("n", "stay")],
            Overlay::ConfirmFinish => {
                return vec![("y", "go to the ratings"), ("n", "keep asking")];
            }
            Overlay::None => {}
        }
        match self.screen {
            Screen::Elicit if self.thinking => {
                vec![
                    ("space", "play"),
                    ("<-/->", "step"),
                    ("?", "help"),
                    ("q", "quit"),
                ]
            }
            Screen::Elicit => vec![
                ("a", "A better"),
                ("b", "B better"),
                ("=", "equal"),
                ("s", "skip"),
                ("u", "undo"),
                ("space", "play"),
                ("?", "help"),
                ("q", "quit"),
            ],
            Screen::Likert(_) => vec![
                ("1-7", "rate"),
                ("u", "undo"),
                ("space", "play"),
                ("<-/->", "step"),
                ("?", "help"),
                ("q", "quit"),
            ],
            Screen::Summary => vec![("u", "undo last rating"), ("?", "help"), ("q", "quit")],
        }
    }
}
