//! The unnormalised posterior p(w) ∝ Uniform(unit ball) · Π_t f_{φ_t}(w) (eqs. 6, 8, 14).

use super::{UpdateRule, Weights, dot};
use serde::{Deserialize, Serialize};

/// The person's answer to "A or B?".
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum Answer {
    A,
    B,
}

impl Answer {
    /// I_t: +1 if A is preferred, −1 if B.
    pub fn sign(self) -> f64 {
        match self {
            Answer::A => 1.0,
            Answer::B => -1.0,
        }
    }

    pub fn letter(self) -> &'static str {
        match self {
            Answer::A => "A",
            Answer::B => "B",
        }
    }
}

/// One answered query: the feature difference φ = Φ(A) − Φ(B) and the answer.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct Comparison {
    pub psi: Weights,
    pub answer: Answer,
}

/// The posterior over w: a uniform prior on the open unit ball times one update per answer.
#[derive(Clone, Debug, PartialEq)]
pub struct Posterior {
    pub rule: UpdateRule,
    comparisons: Vec<Comparison>,
    /// I_t·φ_t, kept contiguous for the sampler's inner loop.
    signed: Vec<Weights>,
}

impl Posterior {
    /// The prior: uniform on the unit ball.
    pub fn prior(rule: UpdateRule) -> Self {
        Posterior {
            rule,
            comparisons: Vec::new(),
            signed: Vec::new(),
        }
    }

    /// p(w) ← p(w) · f_φ(w) (Alg. 1, line 10).
    pub fn add(&mut self, c: Comparison) {
        let s = c.answer.sign();
        self.signed.push(c.psi.map(|p| s * p));
        self.comparisons.push(c);
    }

    /// Remove the last answer (undo).
    pub fn pop(&mut self) -> Option<Comparison> {
        self.signed.pop();
        self.comparisons.pop()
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

    /// log p(w) up to a constant; −∞ outside the open unit ball.
    #[inline]
    pub fn log_density(&self, w: &Weights) -> f64 {
        if dot(w, w) >= 1.0 {
            return f64::NEG_INFINITY;
        }
        let rule = self.rule;
        self.signed.iter().map(|a| rule.log_f(dot(a, w))).sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn density_by_hand() {
        let mut p = Posterior::prior(UpdateRule::Hinge);
        let psi = [0.5, 0.0, 0.0, 0.0, 0.0];
        p.add(Comparison {
            psi,
            answer: Answer::A,
        });
        // A preferred: w·φ < 0 is penalised by exp(w·φ).
        assert_eq!(p.log_density(&[0.4, 0.0, 0.0, 0.0, 0.0]), 0.0);
        assert!((p.log_density(&[-0.4, 0.0, 0.0, 0.0, 0.0]) + 0.2).abs() < 1e-15);
        assert_eq!(p.log_density(&[1.0, 0.0, 0.0, 0.0, 0.0]), f64::NEG_INFINITY);
        p.pop();
        assert!(p.is_empty());
        assert_eq!(p.log_density(&[-0.4, 0.0, 0.0, 0.0, 0.0]), 0.0);
    }
}
