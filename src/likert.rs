//! The Likert phase of the usability study (Sec. VII): for each test scenario, the human car's
//! trajectory optimal for the learned w* = E[w] and for two perturbations, rated 1–7 blind.

use crate::optim;
use crate::plan::plan_robust;
use crate::reward::{Weights, norm};
use crate::rng::{Purpose, Stream};
use crate::world::scenario::NamedScenario;
use crate::world::{Bounds, Control, HORIZON, Trajectory, World};

/// The three conditions of the study.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Condition {
    /// w* = E[w], the learned weights.
    Learned,
    /// w1 = w* + N(0, (0.1‖w*‖)²): a slight perturbation.
    Slight,
    /// w2 = w* + N(0, ‖w*‖²): a large perturbation.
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
    pub human: Trajectory,
    pub other: Trajectory,
}

/// Smallest largest-distance (road units) between a perturbed trajectory and the learned one
/// for the difference to count as visible (a car is 0.15 long; a lane 0.13 wide).
pub const VISIBLE_DISTANCE: f64 = 0.03;
/// Perturbations tried per scenario before taking the most different one.
pub const MAX_DRAWS: usize = 30;

/// The trajectory optimal for `w` in `scenario`, by the robust planner (many starts, the best
/// kept): a learned reward is only as good as the trajectory it produces.
pub fn optimal_trajectory(
    world: &World,
    bounds: &Bounds,
    scenario: &NamedScenario,
    w: &Weights,
    settings: &optim::Settings,
) -> ([Control<f64>; HORIZON], Trajectory) {
    let u = plan_robust(world, bounds, &scenario.scenario, w, None, settings);
    (u, scenario.scenario.human_trajectory(world, &u))
}

/// The items of the phase in a blinded random order: per scenario, w* and two perturbations
/// resampled until their trajectory differs visibly from w*'s (as the paper does), at most
/// [`MAX_DRAWS`] times.
pub fn build_items(
    world: &World,
    bounds: &Bounds,
    scenarios: &[NamedScenario],
    learned: &Weights,
    seed: u64,
    settings: &optim::Settings,
) -> Vec<LikertItem> {
    let mut rng = Stream::new(seed, Purpose::Likert, 0);
    let scale = norm(learned).max(1e-6);
    let dim = world.feature_count();
    let mut items = Vec::new();
    for sc in scenarios {
        let other = sc.scenario.other_trajectory(world);
        let (controls, base) = optimal_trajectory(world, bounds, sc, learned, settings);
        items.push(LikertItem {
            scenario: sc.clone(),
            condition: Condition::Learned,
            weights: *learned,
            controls,
            human: base.clone(),
            other: other.clone(),
        });
        for cond in [Condition::Slight, Condition::Large] {
            let mut best: Option<(f64, Weights, [Control<f64>; HORIZON], Trajectory)> = None;
            let sd = cond.noise_scale() * scale;
            for _ in 0..MAX_DRAWS {
                let w: Weights = std::array::from_fn(|i| {
                    if i < dim {
                        learned[i] + sd * rng.normal()
                    } else {
                        0.0
                    }
                });
                let (u, t) = optimal_trajectory(world, bounds, sc, &w, settings);
                let d = t.max_distance(&base);
                if best.as_ref().is_none_or(|(bd, ..)| d > *bd) {
                    best = Some((d, w, u, t));
                }
                if d >= VISIBLE_DISTANCE {
                    break;
                }
            }
            if let Some((_, w, controls, t)) = best {
                items.push(LikertItem {
                    scenario: sc.clone(),
                    condition: cond,
                    weights: w,
                    controls,
                    human: t,
                    other: other.clone(),
                });
            }
        }
    }
    rng.shuffle(&mut items);
    items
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
        let items = build_items(
            &world,
            &Bounds::default(),
            &scenarios,
            &w,
            4,
            &optim::Settings::default(),
        );
        assert_eq!(items.len(), 3 * scenarios.len());
        for sc in &scenarios {
            for c in Condition::ALL {
                assert_eq!(
                    items
                        .iter()
                        .filter(|i| i.scenario.name == sc.name && i.condition == c)
                        .count(),
                    1
                );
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
        // The large perturbation moves the car visibly in most scenarios.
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
            let items = build_items(&world, &world.bounds(), &scenarios, &w, 7, &settings);
            for sc in &scenarios {
                let reward = |c: Condition| {
                    let item = items
                        .iter()
                        .find(|i| i.scenario.name == sc.name && i.condition == c)
                        .expect("item");
                    crate::world::features::reward(
                        &w,
                        &world.features(&item.human.states, &item.other.states),
                    )
                };
                let best = reward(Condition::Learned);
                for c in [Condition::Slight, Condition::Large] {
                    assert!(
                        best >= reward(c) - 1e-9,
                        "{} world, {}: w* {best} < {} {}",
                        world.model.name(),
                        sc.name,
                        c.name(),
                        reward(c)
                    );
                }
            }
        }
    }
}
