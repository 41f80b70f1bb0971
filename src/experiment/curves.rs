//! m per arm and query over the finished runs: the numbers behind every table and figure.

use super::{Outcome, Plan, RunResult};
use crate::stats::{PairedTTest, mean_sd, paired_t_test};

/// The curve of one arm: mean and sd of m over its runs after each answer.
#[derive(Clone, Debug, PartialEq)]
pub struct Curve {
    pub arm: usize,
    /// Finished runs behind the curve.
    pub runs: usize,
    /// mean[q-1], sd[q-1]: m after answer q.
    pub mean: Vec<f64>,
    pub sd: Vec<f64>,
    /// Relative reward after answer q where every run measured it: (mean over runs of the
    /// scenarios' mean, sd of it, smallest scenario value in any run).
    pub relative: Vec<Option<(f64, f64, f64)>>,
    /// The same of the relative reward against the prior.
    pub relative_prior: Vec<Option<(f64, f64, f64)>>,
}

/// The results of one arm.
pub fn runs_of(outcome: &Outcome, arm: usize) -> impl Iterator<Item = &RunResult> {
    outcome.results.iter().filter(move |r| r.arm == arm)
}

/// m after answer `query` (1-based) in each finished run of `arm`.
pub fn m_at(outcome: &Outcome, arm: usize, query: usize) -> Vec<f64> {
    runs_of(outcome, arm)
        .filter_map(|r| r.m.get(query.checked_sub(1)?).copied())
        .collect()
}

/// The curve of every arm (arms without a finished run have empty curves).
pub fn curves(plan: &Plan, outcome: &Outcome) -> Vec<Curve> {
    (0..plan.arms.len())
        .map(|arm| {
            let of_arm: Vec<&RunResult> = runs_of(outcome, arm).collect();
            let runs = of_arm.len();
            let (mean, sd) = (0..plan.queries)
                .map(|q| {
                    let at: Vec<f64> = of_arm.iter().filter_map(|r| r.m.get(q).copied()).collect();
                    mean_sd(&at)
                })
                .unzip();
            Curve {
                arm,
                runs,
                mean,
                sd,
                relative: pooled(plan.queries, &of_arm, |r| &r.relative),
                relative_prior: pooled(plan.queries, &of_arm, |r| &r.relative_prior),
            }
        })
        .collect()
}

/// A relative reward pooled over runs after each answer: (mean, sd) of the runs' means and the
/// minimum of their minima, where every run measured it.
fn pooled(
    queries: usize,
    runs: &[&RunResult],
    of: impl Fn(&RunResult) -> &Vec<Option<(f64, f64)>>,
) -> Vec<Option<(f64, f64, f64)>> {
    (0..queries)
        .map(|q| {
            let at: Option<Vec<(f64, f64)>> = runs
                .iter()
                .map(|r| of(r).get(q).copied().flatten())
                .collect();
            let at = at.filter(|a| !a.is_empty())?;
            let means: Vec<f64> = at.iter().map(|p| p.0).collect();
            let (m, sd) = mean_sd(&means);
            Some((m, sd, at.iter().map(|p| p.1).fold(f64::INFINITY, f64::min)))
        })
        .collect()
}

/// The paired t-test of arm `a` against arm `b` over every (run, query) pair both finished, as
/// the paper reports its H1 and H2 (10 runs × 200 queries: t(1999)). None without two pairs.
pub fn compare_all_queries(outcome: &Outcome, a: usize, b: usize) -> Option<PairedTTest> {
    let (xs, ys) = pairs(outcome, a, b, None);
    paired_t_test(&xs, &ys)
}

/// The paired t-test over runs of m after answer `query` alone.
pub fn compare_at(outcome: &Outcome, a: usize, b: usize, query: usize) -> Option<PairedTTest> {
    let at = query.checked_sub(1)?;
    paired_over_runs(outcome, a, b, |r| r.m.get(at).copied())
}

/// The paired t-test of `value` (a − b) over the runs both arms finished with one.
pub fn paired_over_runs(
    outcome: &Outcome,
    a: usize,
    b: usize,
    value: impl Fn(&RunResult) -> Option<f64>,
) -> Option<PairedTTest> {
    let (xs, ys): (Vec<f64>, Vec<f64>) = runs_of(outcome, a)
        .filter_map(|ra| {
            let rb = runs_of(outcome, b).find(|r| r.run == ra.run)?;
            Some((value(ra)?, value(rb)?))
        })
        .unzip();
    paired_t_test(&xs, &ys)
}

fn pairs(outcome: &Outcome, a: usize, b: usize, query: Option<usize>) -> (Vec<f64>, Vec<f64>) {
    let mut xs = Vec::new();
    let mut ys = Vec::new();
    for ra in runs_of(outcome, a) {
        let Some(rb) = runs_of(outcome, b).find(|r| r.run == ra.run) else {
            continue;
        };
        let n = ra.m.len().min(rb.m.len());
        let range = match query {
            Some(q) if q >= 1 && q <= n => q - 1..q,
            Some(_) => 0..0,
            None => 0..n,
        };
        xs.extend_from_slice(&ra.m[range.clone()]);
        ys.extend_from_slice(&rb.m[range]);
    }
    (xs, ys)
}
