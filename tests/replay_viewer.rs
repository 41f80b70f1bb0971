//! `drivepref replay`: the viewer draws a recorded session in the live screens' layout and scale,
//! its Likert ratings too; `--text` prints the posterior mean after each answer; `export` of a
//! session without answers says nothing was learned.

mod common;
use common::*;
use drivepref::session::read_journal;
use drivepref::session::rebuild::{header_config, rebuild};
use drivepref::tui::viewer::ReplayView;

fn screen(view: &ReplayView, w: u16, h: u16) -> String {
    text_of(&rendered(w, h, |f| view.draw(f)))
}

#[test]
fn the_viewer_shows_queries_and_ratings_as_they_were_shown() {
    let dir = temp_dir("replay-viewer");
    let j = dir.join("s.jsonl");
    let js = j.to_str().expect("utf-8");
    let out = run(&[
        "oracle",
        "--queries",
        "3",
        "--likert",
        "--teacher",
        "persona:cautious",
        "--session",
        js,
    ]);
    assert!(out.status.success(), "{}", stderr(&out));
    let journal = read_journal(&j).expect("journal");
    let cfg = header_config(js, &journal.header).expect("config");
    let mut view = ReplayView::from_journal(
        &cfg.engine.world,
        &cfg.engine.bounds,
        &cfg.engine.synthesis.planner,
        &journal,
        "s.jsonl".into(),
    );
    let rebuilt = rebuild(js, &journal).expect("rebuilt");
    assert_eq!(view.steps.len(), 3);
    assert_eq!(view.ratings.len(), rebuilt.likert.len());
    assert!(!view.ratings.is_empty());
    let q = screen(&view, 80, 24);
    assert!(
        q.contains("query 1 of 3") && q.contains("posterior after"),
        "{q}"
    );
    // The live screen's panes: the legend and the note line under each plot.
    assert_eq!(q.matches("o you r other").count(), 2, "{q}");
    // Time steps as on the live screens: <- goes back a step, space plays from the start.
    use ratatui::crossterm::event::{KeyCode, KeyModifiers};
    assert!(q.contains("t=1.0s"), "{q}");
    assert!(view.on_key(KeyCode::Left, KeyModifiers::NONE));
    assert!(screen(&view, 80, 24).contains("t=0.8s"));
    assert!(view.on_key(KeyCode::Right, KeyModifiers::NONE));
    assert!(view.on_key(KeyCode::Char(' '), KeyModifiers::NONE));
    assert_eq!((view.step, view.playing), (0, true));
    view.tick();
    assert!(screen(&view, 80, 24).contains("t=0.2s"));
    // n and p go through the queries, each shown whole.
    assert!(view.on_key(KeyCode::Char('n'), KeyModifiers::NONE));
    assert_eq!((view.current, view.step), (1, 5));
    assert!(screen(&view, 80, 24).contains("query 2 of 3"));
    assert!(view.on_key(KeyCode::Char('p'), KeyModifiers::NONE));
    assert!(!view.on_key(KeyCode::Char('q'), KeyModifiers::NONE));
    // Each rating, replanned for its recorded weights, in the Likert screen's layout.
    view.current = 3;
    let r = screen(&view, 80, 24);
    let first = &rebuilt.likert[0];
    assert!(
        r.contains(&format!("rating 1 of {}", view.ratings.len())),
        "{r}"
    );
    assert!(r.contains(&format!("scenario: {}", first.scenario)), "{r}");
    assert!(r.contains(&format!("rated {} of 7", first.rating)), "{r}");
    assert_eq!(view.ratings[0].item.weights, first.weights);
    // The same scenario's items share one vertical scale, as on the live screen.
    let live = drivepref::tui::view::scenario_range(
        &view
            .ratings
            .iter()
            .map(|r| r.item.clone())
            .collect::<Vec<_>>(),
        &first.scenario,
    );
    // The frame is your car's (`plot_frame::y_range` takes your car's drives, whatever the other
    // car does): the items of one scenario share its start, so each is drawn as if alone.
    let alone = drivepref::tui::lane_plot::y_range(&[&view.ratings[0].item.human]);
    assert!((live.0 - alone.0).abs() < 1e-12 && (live.1 - alone.1).abs() < 1e-12);

    // --text: the posterior mean after each answer, as the journal recorded it.
    let text = stdout(&run(&["replay", "--text", js]));
    let lines: Vec<&str> = text.lines().filter(|l| l.starts_with("query")).collect();
    assert_eq!(lines.len(), 3, "{text}");
    let m = rebuilt.means[2];
    let expected: Vec<String> = m
        .iter()
        .take(cfg.engine.world.feature_count())
        .map(|x| format!("{x:+.3}"))
        .collect();
    assert!(
        lines[2].ends_with(&format!("mean_after=[{}]", expected.join(", "))),
        "{}",
        lines[2]
    );

    // export of a session that holds no answers: nothing learned, exit 1, nothing on stdout.
    let text = std::fs::read_to_string(&j).expect("journal");
    let empty = dir.join("empty.jsonl");
    std::fs::write(
        &empty,
        text.lines().next().expect("header").to_string() + "\n",
    )
    .expect("write");
    let out = run(&["export", empty.to_str().expect("utf-8")]);
    assert_eq!(out.status.code(), Some(1));
    assert!(stdout(&out).is_empty());
    assert!(
        stderr(&out).contains("nothing was learned"),
        "{}",
        stderr(&out)
    );
}
