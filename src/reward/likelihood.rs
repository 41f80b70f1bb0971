//! The two update rules of the paper, and numerically stable logistic helpers. How a rule
//! turns into a probability of each answer (with β, ties and a lapse) is `answer_model.rs`.

use serde::{Deserialize, Serialize};

/// The update function multiplied into p(w) after an answer I ∈ {+1, −1} to a query with feature
/// difference φ. Both are log-concave in w (Sec. IV); a lapse (`AnswerModel::lapse`) gives that
/// up to bound what one contradictory answer can do.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum UpdateRule {
    /// Eq. 14, the paper's choice: f_φ(w) = min(1, exp(I·wᵀφ)). Its mode is always at w = 0.
    Hinge,
    /// Eq. 8, the Bayesian (Bradley–Terry) update: f_φ(w) = 1 / (1 + exp(−I·wᵀφ)).
    Logistic,
}

impl UpdateRule {
    pub fn name(self) -> &'static str {
        match self {
            UpdateRule::Hinge => "hinge",
            UpdateRule::Logistic => "logistic",
        }
    }

    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "hinge" | "eq14" => Some(UpdateRule::Hinge),
            "logistic" | "eq8" | "bradley-terry" => Some(UpdateRule::Logistic),
            _ => None,
        }
    }
}

/// σ(y) = 1 / (1 + e^{−y}), without overflow.
#[inline]
pub fn logistic(y: f64) -> f64 {
    if y >= 0.0 {
        1.0 / (1.0 + (-y).exp())
    } else {
        let e = y.exp();
        e / (1.0 + e)
    }
}

/// log σ(y) = −log(1 + e^{−y}), numerically stable for large |y|.
#[inline]
pub fn log_logistic(y: f64) -> f64 {
    if y >= 0.0 {
        -(-y).exp().ln_1p()
    } else {
        y - y.exp().ln_1p()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stable_helpers() {
        assert!((log_logistic(0.0) + std::f64::consts::LN_2).abs() < 1e-15);
        assert!((log_logistic(-800.0) + 800.0).abs() < 1e-9);
        assert!(log_logistic(800.0).abs() < 1e-300);
        assert!((logistic(-800.0)).abs() < 1e-300 && logistic(800.0) == 1.0);
    }
}
