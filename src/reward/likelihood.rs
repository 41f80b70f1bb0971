//! Update functions f_φ(w): how one answer reweighs the posterior.

use serde::{Deserialize, Serialize};

/// The update function multiplied into p(w) after an answer I ∈ {+1, −1} to a query with feature
/// difference φ. Both are log-concave in w (Sec. IV).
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

    /// log f at y = I·wᵀφ.
    #[inline]
    pub fn log_f(self, y: f64) -> f64 {
        match self {
            UpdateRule::Hinge => y.min(0.0),
            UpdateRule::Logistic => log_logistic(y),
        }
    }

    /// f(y).
    #[inline]
    pub fn f(self, y: f64) -> f64 {
        match self {
            UpdateRule::Hinge => y.min(0.0).exp(),
            UpdateRule::Logistic => logistic(y),
        }
    }

    /// (1 − f(y), d(1 − f)/dy): the volume removed from a sample at y, and its slope.
    #[inline]
    pub fn removed(self, y: f64) -> (f64, f64) {
        match self {
            UpdateRule::Hinge => {
                if y < 0.0 {
                    let e = y.exp();
                    (1.0 - e, -e)
                } else {
                    (0.0, 0.0)
                }
            }
            UpdateRule::Logistic => {
                let s = logistic(y);
                (1.0 - s, -s * (1.0 - s))
            }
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

    #[test]
    fn removed_matches_f_and_its_slope() {
        for rule in [UpdateRule::Hinge, UpdateRule::Logistic] {
            for y in [-2.0, -0.3, 0.4, 1.5] {
                let (r, d) = rule.removed(y);
                assert!((r - (1.0 - rule.f(y))).abs() < 1e-12);
                let h = 1e-6;
                let fd = ((1.0 - rule.f(y + h)) - (1.0 - rule.f(y - h))) / (2.0 * h);
                assert!((d - fd).abs() < 1e-6, "{rule:?} {y}: {d} vs {fd}");
                assert!((rule.log_f(y) - rule.f(y).ln()).abs() < 1e-12);
            }
        }
    }
}
