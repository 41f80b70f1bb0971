//! The Likert phase per run, the unit a claim about it rests on: the w* items of one run share
//! one learned reward, so its scenarios are not independent; its runs are. Every interval and
//! test of the Likert phase in `summary.md` is over runs, and arms that differ only in method
//! are compared run by run (run r of every arm has the same seed, teacher and scenarios).

use super::LikertRun;
use crate::likert::Condition;
use crate::stats::{PairedTTest, mean_sd, paired_t_test, t_half_width};

/// One run's Likert phase in three numbers.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RunLikert {
    /// Mean rating of the w* items.
    pub learned: f64,
    /// Mean over the scenarios rated for both of (w*'s rating − w1's), None when no scenario
    /// has both (a w1 not visibly different is not rated).
    pub over_slight: Option<f64>,
    /// Mean over the w* items of (ceiling − rating): None for a teacher without a ceiling.
    pub regret: Option<f64>,
}

fn mean(values: &[f64]) -> Option<f64> {
    (!values.is_empty()).then(|| values.iter().sum::<f64>() / values.len() as f64)
}

impl RunLikert {
    pub fn of(run: &LikertRun) -> Option<RunLikert> {
        let rating = |condition: Condition, scenario: &str| {
            run.ratings
                .iter()
                .find(|r| r.condition == condition && r.scenario == scenario)
                .map(|r| f64::from(r.rating))
        };
        let learned: Vec<_> = run
            .ratings
            .iter()
            .filter(|r| r.condition == Condition::Learned)
            .collect();
        let ratings: Vec<f64> = learned.iter().map(|r| f64::from(r.rating)).collect();
        let over_slight: Vec<f64> = learned
            .iter()
            .filter_map(|r| Some(f64::from(r.rating) - rating(Condition::Slight, &r.scenario)?))
            .collect();
        let regret: Vec<f64> = learned
            .iter()
            .filter_map(|r| Some(f64::from(r.ceiling?) - f64::from(r.rating)))
            .collect();
        Some(RunLikert {
            learned: mean(&ratings)?,
            over_slight: mean(&over_slight),
            regret: mean(&regret),
        })
    }
}

/// "mean [lo, hi]": the mean of `values` and its 95 % t-based confidence interval ("mean" alone
/// with one value, "—" with none).
pub fn mean_with_interval(values: &[f64]) -> String {
    let Some(m) = mean(values) else {
        return "—".into();
    };
    let (_, sd) = mean_sd(values);
    match t_half_width(sd, values.len(), 0.95) {
        Some(h) => format!("{m:.2} [{:.2}, {:.2}]", m - h, m + h),
        None => format!("{m:.2}"),
    }
}

/// The paired comparison of two arms' runs on one of their numbers, over the run numbers both
/// finished with a value (a − b).
pub fn paired(
    a: &[(usize, RunLikert)],
    b: &[(usize, RunLikert)],
    value: impl Fn(&RunLikert) -> Option<f64>,
) -> Option<PairedTTest> {
    let (xs, ys): (Vec<f64>, Vec<f64>) = a
        .iter()
        .filter_map(|(run, x)| {
            let (_, y) = b.iter().find(|(r, _)| r == run)?;
            Some((value(x)?, value(y)?))
        })
        .unzip();
    paired_t_test(&xs, &ys)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::LikertRow;

    fn row(scenario: &str, condition: Condition, rating: u8, ceiling: Option<u8>) -> LikertRow {
        LikertRow {
            scenario: scenario.into(),
            condition,
            rating,
            broken: Vec::new(),
            own_broken: Vec::new(),
            ceiling,
        }
    }

    fn run(rows: Vec<LikertRow>) -> LikertRun {
        LikertRun {
            ratings: rows,
            rules_broken: 0,
            own_broken: 0,
            dropped: 0,
        }
    }

    #[test]
    fn a_run_by_hand() {
        let r = run(vec![
            row("a", Condition::Learned, 6, Some(7)),
            row("a", Condition::Slight, 4, Some(7)),
            row("b", Condition::Learned, 5, Some(5)),
            row("b", Condition::Large, 2, Some(5)),
        ]);
        let l = RunLikert::of(&r).unwrap();
        assert_eq!(l.learned, 5.5);
        // Only scenario a has a rated w1.
        assert_eq!(l.over_slight, Some(2.0));
        assert_eq!(l.regret, Some(0.5));
        let no_ceiling = run(vec![row("a", Condition::Learned, 3, None)]);
        assert_eq!(RunLikert::of(&no_ceiling).unwrap().regret, None);
        assert_eq!(RunLikert::of(&run(Vec::new())), None);
    }

    #[test]
    fn intervals_and_pairs_by_hand() {
        assert_eq!(mean_with_interval(&[]), "—");
        assert_eq!(mean_with_interval(&[0.5]), "0.50");
        // mean 2, sd 1, n 3: t_{0.975, 2} = 4.302653 → half width 2.484.
        assert_eq!(mean_with_interval(&[1.0, 2.0, 3.0]), "2.00 [-0.48, 4.48]");
        let l = |learned: f64| RunLikert {
            learned,
            over_slight: None,
            regret: Some(7.0 - learned),
        };
        let a = [(0, l(6.0)), (1, l(5.0)), (2, l(6.5))];
        // Run 2 of b did not finish: the pairs are runs 0 and 1.
        let b = [(0, l(5.0)), (1, l(4.5))];
        let t = paired(&a, &b, |x| Some(x.learned)).unwrap();
        assert_eq!((t.n, t.mean_diff), (2, 0.75));
        let r = paired(&a, &b, |x| x.regret).unwrap();
        assert_eq!(r.mean_diff, -0.75);
        assert!(paired(&a, &b, |x| x.over_slight).is_none());
    }
}
