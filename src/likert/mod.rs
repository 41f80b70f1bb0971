//! The Likert phase of the usability study (Sec. VII): for each test scenario, the human car's
//! trajectory optimal for the learned w* = E\[w\] and for two perturbations, rated 1–7 blind.
//!
//! ```
//! use drivepref::likert::{Condition, RATING_SCALE};
//! assert_eq!(RATING_SCALE, 1..=7);
//! assert_eq!(Condition::parse("w*"), Some(Condition::Learned));
//! ```

pub mod record;
pub use crate::plot_frame::Visibility;
pub use record::{LikertRecord, RATING_SCALE};

use crate::optim;
use crate::plan::plan_drive;
use crate::reward::{Weights, norm};
use crate::rng::{Purpose, Stream};
use crate::world::scenario::NamedScenario;
use crate::world::{Bounds, Control, HORIZON, Trajectory, World};

/// The three conditions of the study.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Condition {
    /// w* = E\[w\], the learned weights.
    Learned,
    /// w1 = w* + N(0, (0.1‖w*‖)²), the noise doubled until visible: a slight perturbation.
    Slight,
    /// w2 = w* + N(0, ‖w*‖²), the noise doubled until visible: a large perturbation.
    Large,
}

impl Condition {
    pub const ALL: [Condition; 3] = [Condition::Learned, Condition::Slight, Condition::Large];

    pub fn name(self) -> &'static str {
        match self {
            Condition::Learned => "w*",
            Condition::Slight => "w1",
            Condition::Large => "w2",
        }
    }

    /// Standard deviation of the perturbation, as a multiple of ‖w*‖.
    pub fn noise_scale(self) -> f64 {
        match self {
            Condition::Learned => 0.0,
            Condition::Slight => 0.1,
            Condition::Large => 1.0,
        }
    }
}

/// One trajectory to rate.
#[derive(Clone, Debug, PartialEq)]
pub struct LikertItem {
    pub scenario: NamedScenario,
    pub condition: Condition,
    pub weights: Weights,
    /// The human car's controls (optimal for `weights`) and the trajectory they give.
    pub controls: [Control<f64>; HORIZON],
    /// For w*'s item, the reward's own best controls (`plan::plan_drive_and_own`), which
    /// `controls` replaced if they touched the other car; None for the perturbations and for
    /// items rebuilt without planning.
    pub own_controls: Option<[Control<f64>; HORIZON]>,
    pub human: Trajectory,
    pub other: Trajectory,
}

/// Smallest largest-distance (road units) between a perturbed trajectory and the learned one
/// for the difference to count as visible (a car is 0.15 long; a lane 0.13 wide).
pub const VISIBLE_DISTANCE: f64 = 0.03;
/// Perturbations tried per scenario and condition before the item is dropped.
pub const MAX_DRAWS: usize = 30;
/// Draws at one noise level: after each [`DRAWS_PER_LEVEL`] draws without a visible difference
/// the standard deviation doubles (×1, ×2, ×4), so a slight perturbation is the slightest that
/// can be seen. The paper's σ = 0.1‖w*‖ alone almost never moves the road world's robust plan
/// visibly (measured: every w1 item of a 2-answer session stayed within 0.03).
pub const DRAWS_PER_LEVEL: usize = 10;

impl Visibility {
    /// Whether `t` looks different from `base` (w*'s) and from every one of `shown`.
    fn distinct(self, t: &Trajectory, base: &Trajectory, shown: &[&Trajectory]) -> bool {
        if t.max_distance(base) < VISIBLE_DISTANCE {
            return false;
        }
        match self {
            Visibility::Distance => true,
            Visibility::Cells => {
                let range = crate::plot_frame::y_range(&[base]);
                let grid = crate::plot_frame::LIKERT_REFERENCE_GRID;
                let cells = crate::plot_frame::state_cells(t, range, grid);
                shown
                    .iter()
                    .all(|s| crate::plot_frame::state_cells(s, range, grid) != cells)
            }
        }
    }
}

/// The trajectory the car drives for `w` in `scenario` ([`plan_drive`]: the robust planner,
/// many starts and the best kept, contact a hard limit in the road world): a learned reward is
/// only as good as the trajectory it produces.
pub fn optimal_trajectory(
    world: &World,
    bounds: &Bounds,
    scenario: &NamedScenario,
    w: &Weights,
    settings: &optim::Settings,
) -> ([Control<f64>; HORIZON], Trajectory) {
    let u = plan_drive(world, bounds, &scenario.scenario, w, settings);
    (u, scenario.scenario.human_trajectory(world, &u))
}

/// The items of one Likert phase, and the perturbations left out.
#[derive(Clone, Debug, PartialEq)]
pub struct LikertPlan {
    /// In blinded random order.
    pub items: Vec<LikertItem>,
    /// (scenario, condition) of each perturbation whose trajectory stayed within
    /// [`VISIBLE_DISTANCE`] of w*'s in all [`MAX_DRAWS`] draws: it would look the same as w*'s,
    /// so it is not shown (the summary says how many).
    pub dropped: Vec<(String, Condition)>,
}

/// The items of the phase in a blinded random order: per scenario, w* and two perturbations
/// resampled until their trajectory differs visibly from w*'s (as the paper does), with the
/// noise doubled every [`DRAWS_PER_LEVEL`] draws, at most [`MAX_DRAWS`] times; a perturbation
/// that never does is dropped.
pub fn build_items(
    world: &World,
    bounds: &Bounds,
    scenarios: &[NamedScenario],
    learned: &Weights,
    seed: u64,
    settings: &optim::Settings,
    visibility: Visibility,
) -> LikertPlan {
    let mut rng = Stream::new(seed, Purpose::Likert, 0);
    let scale = norm(learned).max(1e-6);
    let dim = world.feature_count();
    let mut items = Vec::new();
    let mut dropped = Vec::new();
    for sc in scenarios {
        let other = sc.scenario.other_trajectory(world);
        let (controls, own) =
            crate::plan::plan_drive_and_own(world, bounds, &sc.scenario, learned, settings);
        let base = sc.scenario.human_trajectory(world, &controls);
        items.push(LikertItem {
            scenario: sc.clone(),
            condition: Condition::Learned,
            weights: *learned,
            controls,
            own_controls: Some(own),
            human: base.clone(),
            other: other.clone(),
        });
        let mut shown: Vec<Trajectory> = vec![base.clone()];
        for cond in [Condition::Slight, Condition::Large] {
            let mut visible = None;
            for draw in 0..MAX_DRAWS {
                let sd = cond.noise_scale() * scale * f64::from(1u32 << (draw / DRAWS_PER_LEVEL));
                let w: Weights = std::array::from_fn(|i| {
                    if i < dim {
                        learned[i] + sd * rng.normal()
                    } else {
                        0.0
                    }
                });
                let (u, t) = optimal_trajectory(world, bounds, sc, &w, settings);
                let others: Vec<&Trajectory> = shown.iter().collect();
                if visibility.distinct(&t, &base, &others) {
                    visible = Some((w, u, t));
                    break;
                }
            }
            match visible {
                Some((w, controls, t)) => {
                    shown.push(t.clone());
                    items.push(LikertItem {
                        scenario: sc.clone(),
                        condition: cond,
                        weights: w,
                        controls,
                        own_controls: None,
                        human: t,
                        other: other.clone(),
                    })
                }
                None => dropped.push((sc.name.clone(), cond)),
            }
        }
    }
    rng.shuffle(&mut items);
    LikertPlan { items, dropped }
}

impl LikertItem {
    /// The journal's record of rating this item, the `index`-th (0-based) of its phase.
    pub fn record(&self, index: usize, rating: u8, response_ms: f64) -> LikertRecord {
        LikertRecord {
            item: Some(index + 1),
            scenario: self.scenario.name.clone(),
            condition: self.condition.name().into(),
            weights: self.weights,
            rating,
            response_ms,
        }
    }

    /// Whether `rec` is a rating of this item as the `index`-th (0-based) of its phase: the same
    /// position, scenario, condition and weights, and a rating on the scale. Else what differs.
    pub fn check_record(&self, index: usize, rec: &LikertRecord) -> Result<(), String> {
        let number = index + 1;
        rec.check_position(number)?;
        if rec.scenario != self.scenario.name || rec.condition != self.condition.name() {
            return Err(format!(
                "Likert rating {number} is of {} {}, but item {number} is {} {}",
                rec.scenario,
                rec.condition,
                self.scenario.name,
                self.condition.name()
            ));
        }
        let close = rec
            .weights
            .iter()
            .zip(&self.weights)
            .all(|(a, b)| (a - b).abs() <= 1e-9 * (1.0 + a.abs().max(b.abs())));
        if !close {
            return Err(format!(
                "Likert rating {number} ({} {}): the weights differ",
                rec.scenario, rec.condition
            ));
        }
        Ok(())
    }
}

impl LikertPlan {
    /// Check the ratings a journal already holds against these items: they rate the first
    /// items, in order (an undone rating is gone from `given`).
    pub fn check_given(&self, given: &[LikertRecord]) -> Result<(), String> {
        if given.len() > self.items.len() {
            return Err(format!(
                "{} Likert ratings for {} items",
                given.len(),
                self.items.len()
            ));
        }
        for (i, (item, rec)) in self.items.iter().zip(given).enumerate() {
            item.check_record(i, rec)
                .map_err(|e| format!("{e} (not the item this session rebuilds)"))?;
        }
        Ok(())
    }
}

impl Condition {
    /// The condition named `w*`, `w1` or `w2`.
    pub fn parse(name: &str) -> Option<Self> {
        Condition::ALL.into_iter().find(|c| c.name() == name)
    }
}

/// The paper's summary of a Likert phase (Sec. VII): mean rating per condition and the one-way
/// ANOVA of rating on condition.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct LikertStats {
    /// Ratings in all.
    pub n: usize,
    /// (condition, number of ratings, mean rating), in the order w*, w1, w2.
    pub means: Vec<(String, usize, f64)>,
    /// F, its degrees of freedom and p; None when undefined (one condition, or no spread).
    pub f: Option<f64>,
    pub df: Option<(usize, usize)>,
    pub p: Option<f64>,
}

impl LikertStats {
    /// Summarize (condition, rating) pairs.
    pub fn of(ratings: &[(Condition, u8)]) -> Self {
        let groups: Vec<Vec<f64>> = Condition::ALL
            .iter()
            .map(|c| {
                ratings
                    .iter()
                    .filter(|(rc, _)| rc == c)
                    .map(|&(_, r)| f64::from(r))
                    .collect()
            })
            .collect();
        let means = Condition::ALL
            .iter()
            .zip(&groups)
            .map(|(c, g)| {
                let mean = crate::stats::mean_sd(g).0;
                (c.name().to_string(), g.len(), mean)
            })
            .collect();
        let anova = crate::stats::one_way_anova(&groups);
        LikertStats {
            n: ratings.len(),
            means,
            f: anova.map(|a| a.0),
            df: anova.map(|a| (a.1, a.2)),
            p: anova.map(|a| a.3),
        }
    }

    /// The mean rating of `condition` (NaN if it has none).
    pub fn mean(&self, condition: Condition) -> f64 {
        self.means
            .iter()
            .find(|(c, ..)| c == condition.name())
            .map_or(f64::NAN, |m| m.2)
    }

    /// `n=30 w*=6.10 w1=5.20 w2=3.00 F=41.2 df=2,27 p=3.1e-9`.
    pub fn line(&self) -> String {
        let means: Vec<String> = self
            .means
            .iter()
            .map(|(c, _, m)| format!("{c}={m:.2}"))
            .collect();
        let test = match (self.f, self.df, self.p) {
            (Some(f), Some((d1, d2)), Some(p)) => format!("F={f:.1} df={d1},{d2} p={p:.1e}"),
            _ => "F=- df=- p=-".to_string(),
        };
        format!("n={} {} {test}", self.n, means.join(" "))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::world::scenario_file::builtin_scenarios;

    #[test]
    fn items_cover_every_scenario_and_condition_in_shuffled_order() {
        let world = World::default();
        let scenarios = builtin_scenarios();
        let w = crate::config::PAPER_W_TRUE;
        let plan = build_items(
            &world,
            &Bounds::default(),
            &scenarios,
            &w,
            4,
            &optim::Settings::default(),
            Visibility::Cells,
        );
        let items = &plan.items;
        assert_eq!(items.len() + plan.dropped.len(), 3 * scenarios.len());
        for sc in &scenarios {
            for c in Condition::ALL {
                let shown = items
                    .iter()
                    .filter(|i| i.scenario.name == sc.name && i.condition == c)
                    .count();
                let dropped = plan
                    .dropped
                    .iter()
                    .filter(|(n, dc)| *n == sc.name && *dc == c)
                    .count();
                assert_eq!(shown + dropped, 1, "{} {}", sc.name, c.name());
                assert!(c != Condition::Learned || shown == 1);
            }
        }
        let first_three: Vec<_> = items
            .iter()
            .take(3)
            .map(|i| (&i.scenario.name, i.condition))
            .collect();
        let sorted = first_three.iter().all(|(n, _)| *n == first_three[0].0);
        assert!(
            !sorted || items[0].condition != Condition::Learned,
            "order is shuffled"
        );
        // Every perturbation shown differs visibly from w*'s trajectory; the large one is shown
        // in most scenarios.
        for i in items.iter().filter(|i| i.condition != Condition::Learned) {
            let base = items
                .iter()
                .find(|b| b.scenario.name == i.scenario.name && b.condition == Condition::Learned)
                .expect("w* item");
            assert!(base.human.max_distance(&i.human) >= VISIBLE_DISTANCE);
        }
        let visible = items
            .iter()
            .filter(|i| i.condition == Condition::Large)
            .filter(|i| {
                let base = items
                    .iter()
                    .find(|b| {
                        b.scenario.name == i.scenario.name && b.condition == Condition::Learned
                    })
                    .map(|b| b.human.max_distance(&i.human))
                    .unwrap_or(0.0);
                base >= VISIBLE_DISTANCE
            })
            .count();
        assert!(visible >= 7, "{visible} of 10");
    }

    #[test]
    fn stats_by_hand() {
        // Ratings 7, 6, 5 for w*; 4, 5, 3 for w1; 1, 2, 3 for w2: means 6, 4, 2, grand mean 4;
        // SSB = 3·(4 + 0 + 4) = 24, SSW = 2 + 2 + 2 = 6, F = (24/2)/(6/6) = 12 with df 2, 6.
        let r = [
            (Condition::Learned, 7),
            (Condition::Learned, 6),
            (Condition::Learned, 5),
            (Condition::Slight, 4),
            (Condition::Slight, 5),
            (Condition::Slight, 3),
            (Condition::Large, 1),
            (Condition::Large, 2),
            (Condition::Large, 3),
        ];
        let s = LikertStats::of(&r);
        assert_eq!(s.n, 9);
        assert_eq!(s.mean(Condition::Learned), 6.0);
        assert_eq!(s.mean(Condition::Large), 2.0);
        assert!((s.f.expect("F") - 12.0).abs() < 1e-12);
        assert_eq!(s.df, Some((2, 6)));
        // Upper tail of F(2, 6) at 12: (1 + 2·12/6)^(−3) = 5^(−3) = 0.008.
        assert!((s.p.expect("p") - 0.008).abs() < 1e-9);
        assert_eq!(
            s.line(),
            "n=9 w*=6.00 w1=4.00 w2=2.00 F=12.0 df=2,6 p=8.0e-3"
        );
        let one = LikertStats::of(&r[..3]);
        assert!(one.f.is_none() && one.line().ends_with("F=- df=- p=-"));
    }

    #[test]
    fn the_truth_drives_best_in_every_scenario() {
        // The Likert phase with the ideal teacher's w_true as w*: in each of the 10 scenarios,
        // w*'s trajectory has the highest true reward of the three conditions.
        for world in [World::road(), World::paper()] {
            let w = crate::config::default_w_true(world.model);
            let n = norm(&w);
            let w = w.map(|x| x / n);
            let scenarios = builtin_scenarios();
            let settings = crate::query::SynthesisConfig::default().planner;
            let items = build_items(
                &world,
                &world.bounds(),
                &scenarios,
                &w,
                7,
                &settings,
                Visibility::Cells,
            )
            .items;
            for sc in &scenarios {
                let reward = |c: Condition| {
                    let item = items
                        .iter()
                        .find(|i| i.scenario.name == sc.name && i.condition == c)?;
                    Some(crate::world::features::reward(
                        &w,
                        &world.features(&item.human.states, &item.other.states),
                    ))
                };
                let best = reward(Condition::Learned).expect("w* is always shown");
                for c in [Condition::Slight, Condition::Large] {
                    // A perturbation that never differed visibly is not shown.
                    let Some(r) = reward(c) else { continue };
                    assert!(
                        best >= r - 1e-9,
                        "{} world, {}: w* {best} < {} {r}",
                        world.model.name(),
                        sc.name,
                        c.name(),
                    );
                }
            }
        }
    }
}
