//! The unnormalised posterior p(w) ∝ Uniform(unit ball) · Π_t f_{φ_t}(w) (eqs. 6, 8, 14).

use super::{AnswerModel, UpdateRule, Weights, dot};
use serde::{Deserialize, Serialize};

thread_local! {
    /// w·ψ_t of every strict answer, for [`Posterior::log_density_with`] (one per thread: the
    /// chains run in parallel).
    static SCRATCH: std::cell::RefCell<Vec<f64>> = const { std::cell::RefCell::new(Vec::new()) };
}

/// The person's answer to "A or B?".
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Answer {
    A,
    B,
    /// "About equal": a weak preference (Bıyık et al. 2019).
    #[serde(rename = "equal")]
    Equal,
    /// No answer: the query is logged, the posterior does not change.
    #[serde(rename = "skip")]
    Skip,
}

impl Answer {
    /// I_t: +1 if A is preferred, −1 if B, 0 otherwise.
    pub fn sign(self) -> f64 {
        match self {
            Answer::A => 1.0,
            Answer::B => -1.0,
            Answer::Equal | Answer::Skip => 0.0,
        }
    }

    /// As printed and journalled: `A`, `B`, `equal`, `skip`.
    pub fn letter(self) -> &'static str {
        match self {
            Answer::A => "A",
            Answer::B => "B",
            Answer::Equal => "equal",
            Answer::Skip => "skip",
        }
    }

    /// The other strict answer (A ↔ B); ties and skips stay.
    pub fn flipped(self) -> Self {
        match self {
            Answer::A => Answer::B,
            Answer::B => Answer::A,
            other => other,
        }
    }
}

/// One answered query: the feature difference φ = Φ(A) − Φ(B) and the answer.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Comparison {
    #[serde(with = "super::wire")]
    pub psi: Weights,
    pub answer: Answer,
}

/// The posterior over w: a uniform prior on the open unit ball times one update per answer
/// (and, when the model learns them, priors on log β and log δ).
#[derive(Clone, Debug, PartialEq)]
pub struct Posterior {
    pub model: AnswerModel,
    /// d, the number of weights (the world's features); the prior is the unit ball of R^d.
    dim: usize,
    /// The sign each weight must have (+1: ≥ 0, −1: ≤ 0, 0: either): the prior is the part of
    /// the ball these allow (the road world's [`crate::world::road_features::WEIGHT_SIGNS`]).
    signs: [i8; super::W_DIM],
    comparisons: Vec<Comparison>,
    /// I_t·φ_t of each strict answer (P(B | φ) = P(A | −φ)), kept contiguous for the
    /// sampler's inner loop.
    strict: Vec<Weights>,
    /// φ_t of each "about equal" answer.
    ties: Vec<Weights>,
}

impl From<UpdateRule> for AnswerModel {
    /// The update rule alone: β = 1, strict answers, no lapse.
    fn from(rule: UpdateRule) -> Self {
        AnswerModel {
            rule,
            ..AnswerModel::PAPER
        }
    }
}

impl Posterior {
    /// The prior: uniform on the unit ball of R^dim (dim = the world's feature count, ≤ W_DIM).
    pub fn prior(model: impl Into<AnswerModel>, dim: usize) -> Self {
        Posterior {
            model: model.into(),
            dim: dim.clamp(1, super::W_DIM),
            signs: [0; super::W_DIM],
            comparisons: Vec::new(),
            strict: Vec::new(),
            ties: Vec::new(),
        }
    }

    /// The same prior restricted to the weights with the given signs (+1: ≥ 0, −1: ≤ 0).
    pub fn with_signs(mut self, signs: [i8; super::W_DIM]) -> Self {
        self.signs = signs;
        self
    }

    /// The signs the prior requires (all 0: the whole ball).
    pub fn signs(&self) -> &[i8; super::W_DIM] {
        &self.signs
    }

    /// p(w) ← p(w) · f_φ(w) (Alg. 1, line 10). A skip is kept (it counts as a query) but does
    /// not change the density.
    pub fn add(&mut self, c: Comparison) {
        match c.answer {
            Answer::A | Answer::B => {
                let s = c.answer.sign();
                self.strict.push(c.psi.map(|p| s * p));
            }
            Answer::Equal => self.ties.push(c.psi),
            Answer::Skip => {}
        }
        self.comparisons.push(c);
    }

    /// Remove the last answer (undo).
    pub fn pop(&mut self) -> Option<Comparison> {
        let c = self.comparisons.pop()?;
        match c.answer {
            Answer::A | Answer::B => {
                self.strict.pop();
            }
            Answer::Equal => {
                self.ties.pop();
            }
            Answer::Skip => {}
        }
        Some(c)
    }

    /// d, the number of weights sampled.
    pub fn dim(&self) -> usize {
        self.dim
    }

    pub fn comparisons(&self) -> &[Comparison] {
        &self.comparisons
    }

    pub fn len(&self) -> usize {
        self.comparisons.len()
    }

    pub fn is_empty(&self) -> bool {
        self.comparisons.is_empty()
    }

    /// log p(w) up to a constant at the model's fixed (or prior-median) β and δ; −∞ outside the
    /// open unit ball.
    #[inline]
    pub fn log_density(&self, w: &Weights) -> f64 {
        self.log_density_with(w, self.model.beta.center(), self.model.delta.center())
    }

    /// log p(w | β, δ) up to a constant (the priors of β and δ not included).
    #[inline]
    pub fn log_density_with(&self, w: &Weights, beta: f64, delta: f64) -> f64 {
        if dot(w, w) >= 1.0 || !super::allowed_by(&self.signs, w) {
            return f64::NEG_INFINITY;
        }
        let m = self.model;
        // The products in a pass of their own, then the terms (`sum_log_prob_strict_of`): the
        // same values in the same order as one pass, in a scratch buffer per thread. Measured:
        // a 200-query default run's median per query 10.1 -> 7.5 ms, the outputs identical.
        let strict = SCRATCH.with(|scratch| {
            let mut ys = scratch.borrow_mut();
            ys.clear();
            ys.extend(self.strict.iter().map(|a| dot(a, w)));
            m.sum_log_prob_strict_of(&mut ys, beta, delta)
        });
        strict + m.sum_log_prob_ties(self.ties.iter().map(|t| dot(t, w)), beta, delta)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn density_by_hand() {
        let mut p = Posterior::prior(UpdateRule::Hinge, 5);
        let psi = [0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        p.add(Comparison {
            psi,
            answer: Answer::A,
        });
        // A preferred: w·φ < 0 is penalised by exp(w·φ).
        assert_eq!(
            p.log_density(&[0.4, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
            0.0
        );
        assert!(
            (p.log_density(&[-0.4, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]) + 0.2).abs()
                < 1e-15
        );
        assert_eq!(
            p.log_density(&[1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
            f64::NEG_INFINITY
        );
        p.pop();
        assert!(p.is_empty());
        assert_eq!(
            p.log_density(&[-0.4, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]),
            0.0
        );
    }
}
