//! Box-bounded maximisation by L-BFGS (Nocedal, 1980; Liu & Nocedal, 1989) through argmin.
//!
//! argmin's L-BFGS is unconstrained, while the original code uses scipy's L-BFGS-B. Departure:
//! the bounds are kept by the change of variables q = c + h·sin(z) (c the centre, h the half-width
//! of each box), so every z maps inside the box and a bound is a stationary point in z. The
//! gradient is carried through exactly: ∂f/∂z = ∂f/∂q · h·cos(z).
//!
//! The problem caches the last evaluation (argmin asks for cost and gradient separately) and
//! remembers the best point seen, so a line-search failure still returns the best point.
//!
//! ```
//! // The settings every L-BFGS run of drivepref takes; the planner's cap is 50 iterations.
//! let planner = drivepref::query::SynthesisConfig::default().planner;
//! assert_eq!(planner.max_iters, 50);
//! assert!(planner.tol_grad > 0.0);
//! ```

use argmin::core::{CostFunction, Error, Executor, Gradient};
use argmin::solver::linesearch::MoreThuenteLineSearch;
use argmin::solver::quasinewton::LBFGS;
use std::cell::RefCell;

/// Stopping rules of one maximisation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Settings {
    /// Iteration cap.
    pub max_iters: u64,
    /// Stop when the gradient norm (in z) falls below this.
    pub tol_grad: f64,
    /// Stop when the objective changes by less than this between iterations.
    pub tol_cost: f64,
    /// L-BFGS memory.
    pub memory: usize,
}

impl Default for Settings {
    /// scipy's defaults where they translate (m = 10, pgtol = 1e-5); the cost tolerance is the
    /// absolute form of factr = 1e7 on the mean-scaled objective.
    fn default() -> Self {
        Settings {
            max_iters: 100,
            tol_grad: 1e-5,
            tol_cost: 1e-9,
            memory: 10,
        }
    }
}

/// The result of a maximisation.
#[derive(Clone, Debug, PartialEq)]
pub struct Maximum {
    /// The best point found (inside the box).
    pub x: Vec<f64>,
    /// The objective there.
    pub value: f64,
    /// Number of objective evaluations.
    pub evaluations: usize,
}

struct Memo {
    last_z: Vec<f64>,
    last: Option<(f64, Vec<f64>)>,
    best: Option<(f64, Vec<f64>)>,
    evaluations: usize,
}

struct BoxProblem<'a, F> {
    f: &'a F,
    centre: Vec<f64>,
    half: Vec<f64>,
    memo: RefCell<Memo>,
}

impl<F: Fn(&[f64]) -> (f64, Vec<f64>)> BoxProblem<'_, F> {
    fn to_box(&self, z: &[f64]) -> Vec<f64> {
        z.iter()
            .zip(self.centre.iter().zip(&self.half))
            .map(|(z, (c, h))| c + h * z.sin())
            .collect()
    }

    /// (−f, −∂f/∂z) at z, from the cache when z was the last point asked for.
    fn evaluate(&self, z: &[f64]) -> (f64, Vec<f64>) {
        let mut memo = self.memo.borrow_mut();
        if let Some(hit) = memo.last.as_ref().filter(|_| memo.last_z == z) {
            return hit.clone();
        }
        let q = self.to_box(z);
        let (value, grad_q) = (self.f)(&q);
        memo.evaluations += 1;
        let value = if value.is_finite() {
            value
        } else {
            f64::NEG_INFINITY
        };
        let grad_z: Vec<f64> = grad_q
            .iter()
            .zip(z.iter().zip(&self.half))
            .map(|(g, (z, h))| {
                let d = -g * h * z.cos();
                if d.is_finite() { d } else { 0.0 }
            })
            .collect();
        if memo.best.as_ref().is_none_or(|(b, _)| value > *b) {
            memo.best = Some((value, q));
        }
        let out = (-value, grad_z);
        memo.last_z = z.to_vec();
        memo.last = Some(out.clone());
        out
    }
}

/// Maximise `f` (value and gradient) over the box `[lo, hi]` from `start`.
///
/// `start` is clamped into the box. Never fails: on a solver error the best point evaluated so
/// far is returned (at worst `start`).
pub fn maximize_in_box<F>(f: &F, start: &[f64], lo: &[f64], hi: &[f64], s: &Settings) -> Maximum
where
    F: Fn(&[f64]) -> (f64, Vec<f64>),
{
    let centre: Vec<f64> = lo.iter().zip(hi).map(|(l, h)| 0.5 * (l + h)).collect();
    let half: Vec<f64> = lo.iter().zip(hi).map(|(l, h)| 0.5 * (h - l)).collect();
    let z0: Vec<f64> = start
        .iter()
        .zip(centre.iter().zip(&half))
        .map(|(x, (c, h))| {
            if *h > 0.0 {
                ((x - c) / h).clamp(-1.0, 1.0).asin()
            } else {
                0.0
            }
        })
        .collect();
    let problem = BoxProblem {
        f,
        centre,
        half,
        memo: RefCell::new(Memo {
            last_z: Vec::new(),
            last: None,
            best: None,
            evaluations: 0,
        }),
    };
    // Evaluate the start so that `best` is never empty.
    problem.evaluate(&z0);
    let solver = LBFGS::new(MoreThuenteLineSearch::new(), s.memory.max(1))
        .with_tolerance_grad(s.tol_grad.max(0.0))
        .and_then(|l| l.with_tolerance_cost(s.tol_cost.max(0.0)));
    if let Ok(solver) = solver {
        let executor =
            Executor::new(&problem, solver).configure(|st| st.param(z0).max_iters(s.max_iters));
        // A line-search failure is not fatal: the memo holds the best point.
        let _ = executor.run();
    }
    let memo = problem.memo.into_inner();
    let (value, x) = memo.best.unwrap_or((f64::NEG_INFINITY, start.to_vec()));
    Maximum {
        x,
        value,
        evaluations: memo.evaluations,
    }
}

impl<F: Fn(&[f64]) -> (f64, Vec<f64>)> CostFunction for &BoxProblem<'_, F> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, z: &Vec<f64>) -> Result<f64, Error> {
        Ok(self.evaluate(z).0)
    }
}

impl<F: Fn(&[f64]) -> (f64, Vec<f64>)> Gradient for &BoxProblem<'_, F> {
    type Param = Vec<f64>;
    type Gradient = Vec<f64>;
    fn gradient(&self, z: &Vec<f64>) -> Result<Vec<f64>, Error> {
        Ok(self.evaluate(z).1)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_interior_and_bound_maxima() {
        // f = −(x − 0.3)² − (y − 5)²; box [−1, 1]²: the maximum is at (0.3, 1).
        let f = |q: &[f64]| {
            let v = -(q[0] - 0.3).powi(2) - (q[1] - 5.0).powi(2);
            (v, vec![-2.0 * (q[0] - 0.3), -2.0 * (q[1] - 5.0)])
        };
        let m = maximize_in_box(
            &f,
            &[-0.9, 0.0],
            &[-1.0, -1.0],
            &[1.0, 1.0],
            &Settings::default(),
        );
        assert!((m.x[0] - 0.3).abs() < 1e-4, "{:?}", m.x);
        assert!((m.x[1] - 1.0).abs() < 1e-4, "{:?}", m.x);
        assert!(m.evaluations > 1);
    }

    #[test]
    fn survives_a_non_finite_objective() {
        let f = |q: &[f64]| (if q[0] > 0.5 { f64::NAN } else { q[0] }, vec![1.0]);
        let m = maximize_in_box(&f, &[0.0], &[-1.0], &[1.0], &Settings::default());
        assert!(m.value.is_finite() && m.value <= 0.5);
    }
}
