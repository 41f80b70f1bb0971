//! No two items of a scenario look the same (issue 20): every persona, seeds 1..10, 20 answers;
//! each scenario's items (w*, w1, w2) drawn as the rating screen draws them at 80×24, compared
//! cell by cell over the plot. Also: the reference grid the Likert phase compares with is the
//! rating screen's plot area.

mod common;
use common::{rendered, text_of};
use drivepref::elicit::{Elicitation, EngineConfig};
use drivepref::likert::{LikertItem, Visibility, build_items};
use drivepref::plot_frame::{LIKERT_REFERENCE_GRID, y_range};
use drivepref::session::NullLog;
use drivepref::teacher::{Persona, Taste, Teacher, Teaching, TeachingPlan};
use drivepref::tui::view::PlotPane;
use drivepref::world::scenario_file::builtin_scenarios;
use std::time::Duration;

/// The plot area (inside the border, above the three text lines) of `item`'s pane at 80×24.
fn drawn(item: &LikertItem, range: (f64, f64)) -> String {
    let pane = PlotPane {
        title: "how the car drives",
        human: &item.human,
        other: &item.other,
        y_range: range,
        step: 5,
        playing: false,
        braille: false,
        color: false,
        step_seconds: 0.2,
    };
    let text = text_of(&rendered(40, 22, |f| pane.draw(f, f.area())));
    let rows: Vec<&str> = text.lines().collect();
    let (cols, plot_rows) = LIKERT_REFERENCE_GRID;
    assert_eq!(rows.len(), plot_rows + 5, "the pane is the rating screen's");
    rows[1..=plot_rows]
        .iter()
        .map(|r| r.chars().skip(1).take(cols).collect::<String>() + "\n")
        .collect()
}

#[test]
fn the_reference_grid_is_the_rating_screens_plot() {
    use drivepref::tui::view::likert_layout;
    use ratatui::layout::Rect;
    let [plot, _] = likert_layout(Rect::new(0, 1, 80, 22));
    assert_eq!((plot.width, plot.height), (40, 22));
    assert_eq!(LIKERT_REFERENCE_GRID, (38, 17));
}

#[test]
fn no_two_items_of_a_scenario_are_drawn_alike() {
    let scenarios = builtin_scenarios();
    let failures: Vec<String> = std::thread::scope(|scope| {
        let handles: Vec<_> = Taste::ORIGINAL
            .into_iter()
            .map(|taste| {
                let scenarios = &scenarios;
                scope.spawn(move || {
                    let mut failures = Vec::new();
                    for seed in 1..=10u64 {
                        let mut engine = Elicitation::new(EngineConfig {
                            seed,
                            ..EngineConfig::default()
                        });
                        let teacher = Teacher::Persona(Persona {
                            taste,
                            noise: drivepref::teacher::persona::DEFAULT_NOISE,
                        });
                        let plan = TeachingPlan {
                            queries: 20,
                            likert: true,
                            timeout: Duration::from_secs(5),
                        };
                        let cfg = engine.config().clone();
                        let mut teaching =
                            Teaching::start(&teacher, &cfg.world, plan).expect("persona");
                        let w_true = [0.0; drivepref::reward::W_DIM];
                        drivepref::oracle::run(
                            &mut engine,
                            &mut teaching,
                            &mut NullLog,
                            &drivepref::oracle::Run {
                                w_true: &w_true,
                                queries: 20,
                                already_shown: None,
                                relative: None,
                            },
                            |_, _| std::ops::ControlFlow::Continue(()),
                        )
                        .expect("a run");
                        let items = build_items(
                            &cfg.world,
                            &cfg.bounds,
                            scenarios,
                            &engine.samples().mean(),
                            seed,
                            &cfg.synthesis.planner,
                            Visibility::Cells,
                        )
                        .items;
                        for sc in scenarios {
                            let of: Vec<&LikertItem> = items
                                .iter()
                                .filter(|i| i.scenario.name == sc.name)
                                .collect();
                            let humans: Vec<_> = of.iter().map(|i| &i.human).collect();
                            let range = y_range(&humans);
                            let pictures: Vec<String> =
                                of.iter().map(|i| drawn(i, range)).collect();
                            for i in 0..of.len() {
                                for j in i + 1..of.len() {
                                    if pictures[i] == pictures[j] {
                                        failures.push(format!(
                                            "{} seed {seed} {}: {} and {} drawn alike\n{}",
                                            taste.name(),
                                            sc.name,
                                            of[i].condition.name(),
                                            of[j].condition.name(),
                                            pictures[i]
                                        ));
                                    }
                                }
                            }
                        }
                    }
                    failures
                })
            })
            .collect();
        handles
            .into_iter()
            .flat_map(|h| h.join().expect("no panic"))
            .collect()
    });
    assert!(failures.is_empty(), "{}", failures.join("\n"));
}
