//! Snapshots of the real app state, driven by key events, drawn into ratatui's TestBackend.

mod common;
use common::{rendered, text_of};
use drivepref::config::PlotStyle;
use drivepref::elicit::{Elicitation, EngineConfig};
use drivepref::reward::Answer;
use drivepref::session::NullLog;
use drivepref::tui::app::{App, Message, Screen};
use drivepref::tui::view::draw;
use drivepref::tui::worker::{EngineTask, Reply, Request};
use drivepref::world::scenario_file::builtin_scenarios;
use ratatui::crossterm::event::{KeyCode, KeyEvent, KeyEventKind, KeyEventState, KeyModifiers};

/// The app and its engine, stepped synchronously (the worker thread's own handler).
struct Harness {
    app: App,
    task: EngineTask,
}

impl Harness {
    fn new(total: usize) -> Self {
        let cfg = EngineConfig {
            seed: 7,
            ..EngineConfig::default()
        };
        let task = EngineTask::new(
            Elicitation::new(cfg),
            Box::new(NullLog),
            total,
            builtin_scenarios(),
            None,
        );
        let app = App::new(
            total,
            PlotStyle::Ascii,
            false,
            Some("sessions/demo.jsonl".into()),
        );
        let mut h = Harness { app, task };
        h.send(vec![Request::Start]);
        h
    }

    fn send(&mut self, requests: Vec<Request>) {
        for r in requests {
            let reply = match self.task.handle(r) {
                // Timings are not part of a snapshot.
                Reply::Query(mut q) => {
                    q.synth_ms = 0.0;
                    Reply::Query(q)
                }
                other => other,
            };
            let more = self.app.update(Message::Engine(reply));
            assert!(more.is_empty());
        }
    }

    fn key(&mut self, code: KeyCode) {
        let ev = KeyEvent {
            code,
            modifiers: KeyModifiers::NONE,
            kind: KeyEventKind::Press,
            state: KeyEventState::NONE,
        };
        let requests = self.app.update(Message::Key(ev));
        self.send(requests);
    }

    fn screen(&self, w: u16, h: u16) -> String {
        text_of(&rendered(w, h, |f| draw(&self.app, f)))
    }
}

#[test]
fn elicitation_screen() {
    let mut h = Harness::new(20);
    h.key(KeyCode::Char('a'));
    let second = h.app.query.clone();
    h.key(KeyCode::Char('b'));
    assert_eq!(h.app.query.as_ref().map(|q| q.index), Some(3));
    for (w, ht) in [(80, 24), (120, 40)] {
        let s = h.screen(w, ht);
        assert!(s.is_ascii(), "the ASCII screen holds only ASCII");
        assert!(s.contains("query 3 of 20"));
        insta::assert_snapshot!(format!("elicitation_{w}x{ht}"), s);
    }
    // Undo goes back to query 2, identical to the one shown before.
    h.key(KeyCode::Char('u'));
    let query_of = |v: &Option<drivepref::tui::worker::QueryView>| {
        v.as_ref().map(|q| (q.index, q.query.clone()))
    };
    assert_eq!(query_of(&h.app.query), query_of(&second));
    assert!(h.screen(80, 24).contains("query 2 of 20"));
}

#[test]
fn playback_steps_through_time() {
    let mut h = Harness::new(20);
    h.key(KeyCode::Left);
    h.key(KeyCode::Left);
    assert_eq!(h.app.playback.step, 3);
    assert!(h.screen(80, 24).contains("t=0.6s"));
    h.key(KeyCode::Char(' '));
    assert!(h.app.playback.playing);
    for _ in 0..5 {
        h.app.update(Message::Tick);
    }
    assert_eq!(h.app.playback.step, 5);
}

#[test]
fn help_overlay() {
    let mut h = Harness::new(20);
    h.key(KeyCode::Char('?'));
    for (w, ht) in [(80, 24), (120, 40)] {
        insta::assert_snapshot!(format!("help_{w}x{ht}"), h.screen(w, ht));
    }
    // Keys other than closing do nothing while help is open.
    h.key(KeyCode::Char('a'));
    assert_eq!(h.app.query.as_ref().map(|q| q.index), Some(1));
    h.key(KeyCode::Esc);
    assert!(h.screen(80, 24).contains("query 1 of 20"));
}

#[test]
fn likert_and_summary_screens() {
    let mut h = Harness::new(2);
    h.key(KeyCode::Char('a'));
    h.key(KeyCode::Char('b'));
    assert_eq!(h.app.screen, Screen::Likert(0));
    for (w, ht) in [(80, 24), (120, 40)] {
        insta::assert_snapshot!(format!("likert_{w}x{ht}"), h.screen(w, ht));
    }
    // 30 items less the perturbations that look the same as w*'s (the summary names them).
    let n = h.app.likert.len();
    assert_eq!(n + h.app.dropped.len(), 30);
    // u takes back the last rating: the item is shown again, unrated.
    h.key(KeyCode::Char('u'));
    assert!(h.screen(80, 24).contains("no rating to undo"));
    h.key(KeyCode::Char('4'));
    assert_eq!(h.app.screen, Screen::Likert(1));
    h.key(KeyCode::Char('u'));
    assert_eq!(h.app.screen, Screen::Likert(0));
    assert_eq!(h.app.ratings[0], None);
    // Rate the learned trajectories 7, the slight perturbations 5, the large ones 2..3.
    for i in 0..n {
        let rating = match h.app.likert[i].condition {
            drivepref::likert::Condition::Learned => '7',
            drivepref::likert::Condition::Slight => '5',
            drivepref::likert::Condition::Large => {
                if i % 2 == 0 {
                    '2'
                } else {
                    '3'
                }
            }
        };
        h.key(KeyCode::Char('9')); // not a rating: ignored
        assert_eq!(h.app.screen, Screen::Likert(i));
        h.key(KeyCode::Char(rating));
    }
    assert_eq!(h.app.screen, Screen::Summary);
    // The last rating can be taken back from the summary, and given again.
    h.key(KeyCode::Char('u'));
    assert_eq!(h.app.screen, Screen::Likert(n - 1));
    assert_eq!(h.app.ratings[n - 1], None);
    let last = match h.app.likert[n - 1].condition {
        drivepref::likert::Condition::Learned => '7',
        drivepref::likert::Condition::Slight => '5',
        drivepref::likert::Condition::Large => {
            if (n - 1).is_multiple_of(2) {
                '2'
            } else {
                '3'
            }
        }
    };
    h.key(KeyCode::Char(last));
    assert_eq!(h.app.screen, Screen::Summary);
    let s = h.screen(80, 24);
    assert!(s.contains(&format!("F(2, {})", n - 3)), "{s}");
    for (w, ht) in [(80, 24), (120, 40)] {
        insta::assert_snapshot!(format!("summary_{w}x{ht}"), h.screen(w, ht));
    }
    // A perturbation left out (it looked the same as w*'s) is named in the summary.
    h.app.dropped = vec![(
        "open-road".to_string(),
        drivepref::likert::Condition::Slight,
    )];
    let s = h.screen(120, 40);
    assert!(
        s.contains("1 perturbation(s) not shown: no visible difference from w*'s trajectory"),
        "{s}"
    );
    assert!(h.screen(120, 40).contains("(open-road w1)"));
}

#[test]
fn too_small_says_how_large() {
    let h = Harness::new(20);
    let s = h.screen(60, 20);
    assert!(s.contains("at least 80x24"), "{s}");
    assert!(s.contains("60x20"), "{s}");
}

#[test]
fn keys_do_nothing_while_the_terminal_is_too_small() {
    let mut h = Harness::new(20);
    let before = h.screen(80, 24);
    h.app.update(Message::Resize(60, 20));
    for code in [
        KeyCode::Char('a'),
        KeyCode::Char('b'),
        KeyCode::Char('='),
        KeyCode::Char('s'),
    ] {
        h.key(code);
    }
    assert!(h.task.engine.answers() == 0 && !h.app.quit);
    // Enlarged again: the same query is on screen, unanswered; then a key answers it.
    h.app.update(Message::Resize(80, 24));
    assert_eq!(h.screen(80, 24), before);
    h.key(KeyCode::Char('a'));
    assert_eq!(h.task.engine.answers(), 1);
    // q quits at once from the too-small message (no confirmation it could not show).
    h.app.update(Message::Resize(60, 20));
    h.key(KeyCode::Char('q'));
    assert!(h.app.quit);
}

#[test]
fn quit_asks_first_and_keys_act_on_press_only() {
    let mut h = Harness::new(20);
    let release = KeyEvent {
        code: KeyCode::Char('a'),
        modifiers: KeyModifiers::NONE,
        kind: KeyEventKind::Release,
        state: KeyEventState::NONE,
    };
    assert!(h.app.update(Message::Key(release)).is_empty());
    h.key(KeyCode::Char('q'));
    assert!(!h.app.quit);
    assert!(h.screen(80, 24).contains("Quit drivepref?"));
    h.key(KeyCode::Char('n'));
    assert!(!h.app.quit);
    h.key(KeyCode::Char('q'));
    h.key(KeyCode::Char('y'));
    assert!(h.app.quit);
}

/// The side panel's text, unwrapped: the last pane of every row, joined, whitespace collapsed.
fn side_text(screen: &str) -> String {
    let text: Vec<&str> = screen
        .lines()
        .filter_map(|row| {
            row.rsplit_once("||")
                .map(|(_, side)| side.trim_end_matches('|'))
        })
        .collect();
    text.join(" ")
        .split_whitespace()
        .collect::<Vec<_>>()
        .join(" ")
}

#[test]
fn about_equal_and_skip_are_answers_and_surprises_are_flagged() {
    let mut h = Harness::new(20);
    h.key(KeyCode::Char('='));
    h.key(KeyCode::Char('s'));
    assert_eq!(h.app.query.as_ref().map(|q| q.index), Some(3));
    let answers: Vec<Answer> = h.task.engine.history().map(|(_, a)| a).collect();
    assert_eq!(answers, [Answer::Equal, Answer::Skip]);
    // The previous answer comes back with how likely the posterior found it.
    let (answer, p) = h
        .app
        .query
        .as_ref()
        .and_then(|q| q.previous)
        .expect("previous answer");
    assert_eq!((answer, p), (Answer::Skip, 1.0));
    h.key(KeyCode::Char('a'));
    let (_, p) = h
        .app
        .query
        .as_ref()
        .and_then(|q| q.previous)
        .expect("previous");
    assert!(p > 0.0 && p < 1.0, "{p}");
    assert!(!h.screen(80, 24).contains("contradicts"));
    // An answer the posterior gave p < 0.1 is flagged with an offer to undo.
    if let Some(q) = h.app.query.as_mut() {
        q.previous = Some((Answer::B, 0.04));
    }
    let s = side_text(&h.screen(120, 40));
    assert!(
        s.contains(
            "Your last answer (B) contradicts the others (p = 0.04). A slip? Press u to undo it."
        ),
        "{s}"
    );
    // "About equal" is a weak statement, not a contradiction.
    if let Some(q) = h.app.query.as_mut() {
        q.previous = Some((Answer::Equal, 0.04));
    }
    assert!(h.app.surprising_answer().is_none());
    assert!(!side_text(&h.screen(120, 40)).contains("contradicts"));
}

#[test]
fn stopping_advice_and_finishing_early() {
    let mut h = Harness::new(20);
    h.key(KeyCode::Char('a'));
    let bits = h
        .app
        .query
        .as_ref()
        .map(|q| q.information_bits)
        .expect("query");
    assert!(bits > 0.0 && bits <= 1.0 + 1e-9, "{bits}");
    assert!(side_text(&h.screen(80, 24)).contains(&format!("worth {bits:.2} bits")));
    assert!(!h.app.suggests_stopping());
    // Below ε the side panel suggests stopping, and f goes to the ratings.
    h.app.stop_below_bits = 10.0;
    assert!(h.app.suggests_stopping());
    assert!(
        side_text(&h.screen(120, 40)).contains(
            "You can stop: the next answer would teach under 10 bits. Press f to finish."
        )
    );
    // f asks first: n keeps asking, y goes to the ratings.
    h.key(KeyCode::Char('f'));
    assert!(
        h.screen(80, 24)
            .contains("Stop asking after 1 of 20 questions?")
    );
    h.key(KeyCode::Char('n'));
    assert_eq!(h.app.screen, Screen::Elicit);
    assert_eq!(h.task.engine.answers(), 1);
    h.key(KeyCode::Char('f'));
    h.key(KeyCode::Char('y'));
    assert!(
        matches!(h.app.screen, Screen::Likert(0)),
        "{:?}",
        h.app.screen
    );
}

/// Cell styles of a screen: the foreground colour of every cell holding `ch`.
fn colours_of(app: &App, w: u16, h: u16, ch: &str) -> Vec<ratatui::style::Color> {
    let buf = rendered(w, h, |f| draw(app, f));
    let mut out = Vec::new();
    for y in 0..h {
        for x in 0..w {
            if buf[(x, y)].symbol() == ch {
                out.push(buf[(x, y)].fg);
            }
        }
    }
    out
}

/// A query in the paper's world, where cars can reverse and leave the road: in A your car runs
/// into the slow car ahead and then brakes into reverse; in B it turns right off the road and
/// out of the plot.
fn motion_and_contact_query(h: &mut Harness) {
    use drivepref::tui::picture::Happenings;
    use drivepref::world::{Trajectory, World};
    use std::f64::consts::FRAC_PI_2;
    let world = World::paper();
    let other = Trajectory::rollout(&world, &[0.0, 0.35, FRAC_PI_2, 0.1], &[[0.0, 0.0]; 5]);
    let a = Trajectory::rollout(
        &world,
        &[0.0, 0.0, FRAC_PI_2, 1.0],
        &[
            [0.0, 1.0],
            [0.0, 1.0],
            [0.0, -4.0],
            [0.0, -4.0],
            [0.0, -4.0],
        ],
    );
    let b = Trajectory::rollout(&world, &[0.13, 0.0, FRAC_PI_2 - 0.6, 1.0], &[[0.0, 1.0]; 5]);
    let range = drivepref::tui::lane_plot::X_RANGE;
    let seen_a = Happenings::up_to(&drivepref::world::Road::default(), &a, &other, 5, range);
    assert!(seen_a.contact.is_some() && seen_a.human.reverses());
    let seen_b = Happenings::up_to(&drivepref::world::Road::default(), &b, &other, 5, range);
    assert!(seen_b.contact.is_none() && seen_b.human.leaves_pane && !seen_b.human.reverses());
    let q = h.app.query.as_mut().expect("a query on screen");
    q.other = other;
    q.a = a;
    q.b = b;
}

#[test]
fn motion_contact_and_leaving_are_drawn() {
    for (plot, plot_name) in [(PlotStyle::Ascii, "ascii"), (PlotStyle::Braille, "braille")] {
        for color in [false, true] {
            let mut h = Harness::new(20);
            h.app.plot = plot;
            h.app.color = color;
            motion_and_contact_query(&mut h);
            for (w, ht) in [(80, 24), (120, 40)] {
                let s = h.screen(w, ht);
                let (pane_a, pane_b): (String, String) = s
                    .lines()
                    .map(|row| {
                        let cells: Vec<char> = row.chars().collect();
                        let half = (usize::from(w) - if w >= 110 { 36 } else { 28 }) / 2;
                        (
                            cells[..half].iter().collect::<String>() + "\n",
                            cells[half..2 * half].iter().collect::<String>() + "\n",
                        )
                    })
                    .unzip();
                let tag = format!("{plot_name} {w}x{ht} color={color}");
                // A: the contact marker and its note, the reversing steps; both starts apart.
                assert!(
                    pane_a.contains('X') && pane_a.contains("X touch"),
                    "{tag}\n{s}"
                );
                assert!(pane_a.contains("~ reverses"), "{tag}\n{s}");
                assert!(pane_a.contains('*') && pane_a.contains('+'), "{tag}\n{s}");
                // B: an arrow on the plot's right side where the car leaves it.
                assert!(
                    pane_b.contains('>') && pane_b.contains("<> off pane"),
                    "{tag}\n{s}"
                );
                assert!(!pane_b.contains("X touch"), "{tag}\n{s}");
                // The plain-words line names the contact first.
                let side = side_text(&s);
                assert!(
                    side.contains("A vs B: A touches the other car; B leaves the road; A reverses"),
                    "{tag}\n{side}"
                );
                if plot == PlotStyle::Ascii {
                    assert!(pane_a.contains('~'), "{tag}\n{s}");
                    assert!(s.is_ascii(), "{tag}");
                }
                if plot == PlotStyle::Braille && !color {
                    // Without colour the other car's path and the road stay ASCII, apart from
                    // the braille path of your car.
                    assert!(pane_a.contains('.') && pane_a.contains('#'), "{tag}\n{s}");
                    assert!(s.chars().any(|c| ('\u{2801}'..='\u{28ff}').contains(&c)));
                }
                if color {
                    let red = colours_of(&h.app, w, ht, "X");
                    assert!(red.contains(&ratatui::style::Color::Red), "{tag}");
                }
                let name = format!(
                    "motion_{plot_name}_{}_{w}x{ht}",
                    if color { "color" } else { "no_color" }
                );
                insta::assert_snapshot!(name, s);
            }
        }
    }
}

/// A rating taken back with `u` is journalled (`likert_undo`), the item is rated again, and the
/// journal reads back with one rating per item, which `replay --verify`'s checks accept.
#[test]
fn an_undone_rating_is_journalled_and_read_back() {
    use drivepref::session::{
        Header, JournalWriter, read_journal, rebuild::rebuild, verify::verify,
    };
    let dir = std::path::PathBuf::from(env!("CARGO_TARGET_TMPDIR"))
        .join(format!("undo-rating-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("dir");
    let path = dir.join("s.jsonl");
    let _ = std::fs::remove_file(&path);
    let cfg = drivepref::config::Config {
        oracle: drivepref::config::OracleSection {
            seed: 7,
            ..Default::default()
        },
        ..Default::default()
    }
    .validate("defaults", "")
    .expect("config");
    let header = Header::new("run", &cfg, 2, &[]);
    let writer = JournalWriter::create(&path, &header).expect("journal");
    let task = EngineTask::new(
        Elicitation::new(cfg.engine.clone()),
        Box::new(writer),
        2,
        builtin_scenarios(),
        None,
    );
    let app = App::new(2, PlotStyle::Ascii, false, None);
    let mut h = Harness { app, task };
    h.send(vec![Request::Start]);
    h.key(KeyCode::Char('a'));
    h.key(KeyCode::Char('b'));
    assert_eq!(h.app.screen, Screen::Likert(0));
    h.key(KeyCode::Char('5'));
    h.key(KeyCode::Char('6'));
    h.key(KeyCode::Char('u'));
    assert_eq!(h.app.screen, Screen::Likert(1));
    h.key(KeyCode::Char('2'));
    let journal = read_journal(&path).expect("reads back");
    let rebuilt = rebuild("s.jsonl", &journal).expect("rebuilds");
    let ratings: Vec<u8> = rebuilt.likert.iter().map(|r| r.rating).collect();
    assert_eq!(ratings, [5, 2]);
    let text = std::fs::read_to_string(&path).expect("journal");
    assert_eq!(
        text.matches(r#""type":"likert_undo","item":2"#).count(),
        1,
        "{text}"
    );
    let (mismatches, _) = verify("s.jsonl", &journal).expect("verifies");
    assert!(mismatches.is_empty(), "{mismatches:?}");
}

/// A resumed Likert phase opens at the first unrated item; with every item rated (a session
/// stopped just before its summary) it shows the summary and records the end.
#[test]
fn a_resumed_likert_phase_opens_where_it_stopped() {
    use drivepref::tui::worker::LikertStart;
    let mut h = Harness::new(2);
    h.key(KeyCode::Char('a'));
    h.key(KeyCode::Char('b'));
    let items = h.app.likert.clone();
    let n = items.len();
    let start = |given: Vec<u8>| {
        Reply::Likert(Box::new(LikertStart {
            world: drivepref::world::WorldModel::Road,
            items: items.clone(),
            given,
            dropped: Vec::new(),
        }))
    };
    let mut app = App::new(2, PlotStyle::Ascii, false, None);
    assert!(app.update(Message::Engine(start(vec![5, 6]))).is_empty());
    assert_eq!(app.screen, Screen::Likert(2));
    assert_eq!(app.ratings[..3], [Some(5), Some(6), None]);
    // All rated: the summary, the end recorded on quitting (u could still take one back).
    let mut app = App::new(2, PlotStyle::Ascii, false, None);
    assert!(app.update(Message::Engine(start(vec![4; n]))).is_empty());
    assert_eq!(app.screen, Screen::Summary);
    let quit = KeyEvent {
        code: KeyCode::Char('c'),
        modifiers: KeyModifiers::CONTROL,
        kind: KeyEventKind::Press,
        state: KeyEventState::NONE,
    };
    assert_eq!(app.update(Message::Key(quit)), [Request::Finish]);
    assert!(app.quit && app.finished);
}

/// With no query on screen (preparing, or after a failure) an answer key does nothing, and the
/// engine refuses an answer it has no query for: the journal never holds an answer without it.
#[test]
fn no_answer_without_a_query() {
    let mut app = App::new(20, PlotStyle::Ascii, false, None);
    app.thinking = false;
    let a = KeyEvent {
        code: KeyCode::Char('a'),
        modifiers: KeyModifiers::NONE,
        kind: KeyEventKind::Press,
        state: KeyEventState::NONE,
    };
    assert!(app.update(Message::Key(a)).is_empty());
    let mut task = EngineTask::new(
        Elicitation::new(EngineConfig::default()),
        Box::new(NullLog),
        20,
        builtin_scenarios(),
        None,
    );
    let reply = task.handle(Request::Answer {
        answer: Answer::A,
        response_ms: 0.0,
    });
    assert!(matches!(reply, Reply::Failed(_)), "{reply:?}");
    assert_eq!(task.engine.answers(), 0);
}

/// The two option panes of an elicitation screen `s` of width `w`.
fn panes(s: &str, w: u16) -> (String, String) {
    s.lines()
        .map(|row| {
            let cells: Vec<char> = row.chars().collect();
            let half = (usize::from(w) - if w >= 110 { 36 } else { 28 }) / 2;
            (
                cells[..half].iter().collect::<String>() + "\n",
                cells[half..2 * half].iter().collect::<String>() + "\n",
            )
        })
        .unzip()
}

/// Put a road-world query on screen: both cars from their starts under constant controls.
fn road_query(
    h: &mut Harness,
    other: ([f64; 4], [f64; 2]),
    a: ([f64; 4], [f64; 2]),
    b: ([f64; 4], [f64; 2]),
) {
    use drivepref::world::{Trajectory, World};
    let world = World::road();
    let roll = |(x, u): ([f64; 4], [f64; 2])| Trajectory::rollout(&world, &x, &[u; 5]);
    let q = h.app.query.as_mut().expect("a query on screen");
    q.other = roll(other);
    q.a = roll(a);
    q.b = roll(b);
}

/// The three cases of issue 20: the other car passes behind your path, the cars touch, and your
/// body crosses the edge while its centre does not. In each, at every size, renderer and colour
/// setting: the time marks on both paths, the speed readout, the body, and the plain words.
#[test]
fn the_picture_shows_time_speed_and_the_body() {
    use std::f64::consts::FRAC_PI_2 as UP;
    type Setup = fn(&mut Harness);
    let cases: [(&str, Setup); 3] = [
        ("passes_behind", |h| {
            // You drive up the middle lane at 0.8; the other car starts just behind you on the
            // left and steers hard right: it crosses your path behind you.
            road_query(
                h,
                ([-0.13, -0.1, UP, 0.6], [-2.0, 0.6]),
                ([0.0, 0.0, UP, 0.8], [0.0, 0.8]),
                ([0.13, 0.0, UP, 0.5], [0.0, 0.5]),
            )
        }),
        ("touch", |h| {
            // A runs into the slower car ahead in its lane; B keeps to the right-hand lane.
            road_query(
                h,
                ([0.0, 0.5, UP, 0.3], [0.0, 0.3]),
                ([0.0, 0.0, UP, 1.0], [0.0, 1.0]),
                ([0.13, 0.0, UP, 0.5], [0.0, 0.5]),
            )
        }),
        ("body_over_edge", |h| {
            // A's centre keeps 0.02 inside the right edge (0.195): its body is over it.
            road_query(
                h,
                ([-0.13, 0.5, UP, 0.5], [0.0, 0.5]),
                ([0.175, 0.0, UP, 0.5], [0.0, 0.5]),
                ([0.13, 0.0, UP, 0.5], [0.0, 0.5]),
            )
        }),
    ];
    for (case, setup) in cases {
        for (plot, plot_name) in [(PlotStyle::Ascii, "ascii"), (PlotStyle::Braille, "braille")] {
            for color in [false, true] {
                let mut h = Harness::new(20);
                h.app.plot = plot;
                h.app.color = color;
                setup(&mut h);
                for (w, ht) in [(80, 24), (120, 40)] {
                    let s = h.screen(w, ht);
                    let (pane_a, pane_b) = panes(&s, w);
                    let side = side_text(&s);
                    let tag = format!("{case} {plot_name} {w}x{ht} color={color}");
                    // Time: the steps 1..4 of both cars (your path's digits and the other's).
                    for k in ['1', '2', '3', '4'] {
                        let marks = pane_b.chars().filter(|&c| c == k).count();
                        assert!(marks >= 1, "{tag}: step {k}\n{s}");
                    }
                    // The body: both sides of your car at its start and now.
                    assert!(pane_a.contains('(') && pane_a.contains(')'), "{tag}\n{s}");
                    match case {
                        "passes_behind" => {
                            assert!(
                                pane_a.contains("v 0.80->0.80 fast")
                                    || pane_a.contains("speed 0.80->0.80 mean 0.80 fast"),
                                "{tag}\n{s}"
                            );
                            assert!(
                                !pane_a.contains('X') && !pane_a.contains("touch"),
                                "{tag}\n{s}"
                            );
                            assert!(
                                !side.contains("A touches") && !side.contains("both touch"),
                                "{tag}\n{side}"
                            );
                        }
                        "touch" => {
                            assert!(pane_a.contains('X') && pane_a.contains('x'), "{tag}\n{s}");
                            assert!(pane_a.contains("X touch 0."), "{tag}\n{s}");
                            assert!(pane_a.contains("fast"), "{tag}\n{s}");
                            assert!(
                                side.contains("A vs B: A touches the other car"),
                                "{tag}\n{side}"
                            );
                            // X is where your car is then: between your start and now.
                            let row_of = |p: &str, c: char| p.lines().position(|l| l.contains(c));
                            assert!(row_of(&pane_a, 'X') < row_of(&pane_a, '*'), "{tag}\n{s}");
                        }
                        _ => {
                            assert!(pane_a.contains("() over edge"), "{tag}\n{s}");
                            assert!(!pane_b.contains("edge"), "{tag}\n{s}");
                            assert!(side.contains("A crosses the road edge"), "{tag}\n{side}");
                            // The body's right side is drawn on or beyond the edge's column.
                            if plot == PlotStyle::Ascii {
                                let edge_col =
                                    pane_b.lines().find_map(|l| l.rfind('#')).expect("an edge");
                                let body_col = pane_a
                                    .lines()
                                    .filter_map(|l| l.rfind(')'))
                                    .max()
                                    .expect("a body");
                                assert!(body_col >= edge_col, "{tag}\n{s}");
                            }
                        }
                    }
                    if plot == PlotStyle::Ascii {
                        assert!(s.is_ascii(), "{tag}");
                    }
                    let name = format!(
                        "picture_{case}_{plot_name}_{}_{w}x{ht}",
                        if color { "color" } else { "no_color" }
                    );
                    insta::assert_snapshot!(name, s);
                }
            }
        }
    }
}

/// One vertical scale for every question: the same speed covers the same rows; and `stops` is
/// never said of a car still moving at the end.
#[test]
fn one_scale_for_the_session_and_stops_means_stopped() {
    use std::f64::consts::FRAC_PI_2 as UP;
    let rows_covered = |start_y: f64, speed: f64| {
        let mut h = Harness::new(20);
        road_query(
            &mut h,
            ([-0.13, 0.6, UP, 0.5], [0.0, 0.5]),
            ([0.0, start_y, UP, speed], [0.0, speed]),
            ([0.13, start_y, UP, 0.3], [0.0, 0.3]),
        );
        let (pane_a, _) = panes(&h.screen(80, 24), 80);
        let rows: Vec<usize> = pane_a
            .lines()
            .enumerate()
            .filter(|(_, l)| l.starts_with('|') && !l.contains("o you"))
            .filter(|(_, l)| l.contains('*') || l.contains('o'))
            .map(|(i, _)| i)
            .collect();
        rows.last().copied().unwrap_or(0) - rows.first().copied().unwrap_or(0)
    };
    // Two questions with different starts and the same speed: the same rows.
    assert_eq!(rows_covered(-0.1, 0.6), rows_covered(0.2, 0.6));
    // Faster covers more rows; a question with a different other car does not change that.
    assert!(rows_covered(0.0, 0.9) > rows_covered(0.0, 0.4));
    // A car that stands still and then drives off at 0.3 has not stopped.
    use drivepref::world::{Trajectory, World};
    let world = World::road();
    let mut h = Harness::new(20);
    let restart = Trajectory::rollout(
        &world,
        &[0.0, 0.0, UP, 0.0],
        &[[0.0, 0.0], [0.0, 0.0], [0.0, 1.0], [0.0, 1.0], [0.0, 1.0]],
    );
    assert!(restart.states[5][3] > 0.05);
    let q = h.app.query.as_mut().expect("a query");
    q.a = restart;
    q.b = Trajectory::rollout(&world, &[0.13, 0.0, UP, 0.0], &[[0.0, 0.0]; 5]);
    q.other = Trajectory::rollout(&world, &[-0.13, 0.6, UP, 0.5], &[[0.0, 0.5]; 5]);
    let s = h.screen(80, 24);
    let (pane_a, pane_b) = panes(&s, 80);
    assert!(!pane_a.contains("stops"), "{s}");
    assert!(pane_b.contains("stops"), "{s}");
    let side = side_text(&s);
    assert!(
        side.contains("B stops") && !side.contains("A stops"),
        "{side}"
    );
}
