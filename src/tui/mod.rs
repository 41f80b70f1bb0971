//! The interactive terminal face: A/B queries as lane plots, a live posterior, the Likert phase.
//!
//! `app` is the model and its update, `view` draws it (and cannot change it), `lane_plot` is the
//! plot widget, `worker` runs the engine on its own thread so the screen stays live. Nothing
//! below it knows a terminal exists (the binary only checks that there is one before starting).
//!
//! ```
//! use drivepref::tui_settings::{PlotStyle, TuiSection};
//! // What the TUI is given: the checked `[tui]` section.
//! let tui = TuiSection::default().check().unwrap();
//! assert_eq!((tui.queries, tui.plot), (20, PlotStyle::Ascii));
//! ```

pub mod app;
pub mod explain;
pub mod lane_plot;
pub mod picture;
pub mod text;
pub mod view;
pub mod viewer;
pub mod worker;

use app::{App, Message};
use ratatui::crossterm::event::{self, Event as TermEvent};
use std::io;
use std::time::{Duration, Instant};
use worker::{EngineTask, Reply, Request, Worker};

/// Whether colour is wanted: not when `NO_COLOR` is set to anything non-empty.
pub fn color_enabled() -> bool {
    std::env::var_os("NO_COLOR").is_none_or(|v| v.is_empty())
}

/// Run the TUI until the user quits. The terminal is restored on return and on panic.
pub fn run(task: EngineTask, app: App) -> io::Result<()> {
    let mut terminal = ratatui::init();
    let result = event_loop(&mut terminal, task, app);
    ratatui::restore();
    result
}

fn stamp(request: Request, shown_at: Instant) -> Request {
    let ms = shown_at.elapsed().as_secs_f64() * 1e3;
    match request {
        Request::Answer { answer, .. } => Request::Answer {
            answer,
            response_ms: ms,
        },
        Request::Rate { index, rating, .. } => Request::Rate {
            index,
            rating,
            response_ms: ms,
        },
        other => other,
    }
}

fn event_loop(
    terminal: &mut ratatui::DefaultTerminal,
    task: EngineTask,
    mut app: App,
) -> io::Result<()> {
    let worker = Worker::spawn(task);
    let send = |r: Request| {
        worker
            .requests
            .send(r)
            .map_err(|_| io::Error::other("engine stopped"))
    };
    send(Request::Start)?;
    let mut shown_at = Instant::now();
    let mut last_tick = Instant::now();
    let tick = Duration::from_millis(400);
    let mut dirty = true;
    let size = terminal.size()?;
    app.update(Message::Resize(size.width, size.height));
    while !app.quit {
        while let Ok(reply) = worker.replies.try_recv() {
            if matches!(reply, Reply::Query(_) | Reply::Likert(_)) {
                shown_at = Instant::now();
            }
            // A reply can ask for more (a resumed session whose ratings are all given records
            // its end).
            for r in app.update(Message::Engine(reply)) {
                send(r)?;
            }
            dirty = true;
        }
        if dirty {
            terminal.draw(|f| view::draw(&app, f))?;
            dirty = false;
        }
        if event::poll(Duration::from_millis(10))? {
            match event::read()? {
                TermEvent::Key(key) => {
                    let before_screen = app.screen.clone();
                    for r in app.update(Message::Key(key)) {
                        send(stamp(r, shown_at))?;
                    }
                    if app.screen != before_screen {
                        shown_at = Instant::now();
                    }
                    dirty = true;
                }
                TermEvent::Resize(width, height) => {
                    app.update(Message::Resize(width, height));
                    dirty = true;
                }
                _ => {}
            }
        }
        if last_tick.elapsed() >= tick {
            last_tick = Instant::now();
            if app.playback.playing {
                app.update(Message::Tick);
                dirty = true;
            }
        }
    }
    worker.shutdown();
    Ok(())
}
