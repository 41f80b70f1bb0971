//! The answer model: how likely each answer is given w, for the posterior (eq. 6) and for the
//! acquisition functions.
//!
//! With y = w·ψ (ψ = Φ(A) − Φ(B)), rationality β and tie margin δ ≥ 0:
//! - `hinge` (eq. 14, the paper's): f_A = min(1, e^{βy}), f_B = min(1, e^{−βy}). Not a
//!   probability; an "about equal" answer does not update it.
//! - `logistic` (eq. 8, Bradley–Terry), with the weak-preference extension of Bıyık et al.
//!   (2019, "Asking Easy Questions", eq. 3): P(A) = σ(βy − δ), P(B) = σ(−βy − δ),
//!   P(about equal) = 1 − P(A) − P(B) = (e^{2δ} − 1)·P(A)·P(B). δ = 0 is the strict model.
//!
//! A lapse rate ε (a departure from both papers) mixes in an answer at random:
//! P'(a) = ε/K + (1 − ε)·P(a), K = 2 strict, 3 with ties. It bounds what one contradictory
//! answer can do to the posterior, so a sharp β survives an inconsistent person.

use super::likelihood::{log_logistic, logistic};
use super::{Answer, UpdateRule};

/// A parameter of the answer model: fixed, or sampled jointly with w under a log-normal prior.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Param {
    Fixed(f64),
    /// log θ ~ N(ln median, log_sd²).
    Learned {
        median: f64,
        log_sd: f64,
    },
}

impl Param {
    pub fn is_learned(self) -> bool {
        matches!(self, Param::Learned { .. })
    }

    /// The value used before any sampling (the fixed value, or the prior median).
    pub fn center(self) -> f64 {
        match self {
            Param::Fixed(v) => v,
            Param::Learned { median, .. } => median,
        }
    }

    /// log prior density of s = log θ, up to a constant (0 when fixed).
    #[inline]
    pub fn log_prior(self, s: f64) -> f64 {
        match self {
            Param::Fixed(_) => 0.0,
            Param::Learned { median, log_sd } => {
                let z = (s - median.ln()) / log_sd;
                -0.5 * z * z
            }
        }
    }
}

/// How a person answers, as the learner models it.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AnswerModel {
    pub rule: UpdateRule,
    /// β, the rationality: the reward difference is scaled by it.
    pub beta: Param,
    /// δ ≥ 0, the tie margin (logistic only). `Fixed(0)`: "about equal" is not modelled.
    pub delta: Param,
    /// ε ∈ [0, 1): the chance of an answer at random.
    pub lapse: f64,
}

impl AnswerModel {
    /// The paper's model: eq. 14, β = 1, strict, no lapse.
    pub const PAPER: AnswerModel = AnswerModel {
        rule: UpdateRule::Hinge,
        beta: Param::Fixed(1.0),
        delta: Param::Fixed(0.0),
        lapse: 0.0,
    };

    /// Whether "about equal" is a modelled answer (and one an acquisition counts).
    pub fn ties(&self) -> bool {
        self.rule == UpdateRule::Logistic && self.delta != Param::Fixed(0.0)
    }

    /// The answers an acquisition function sums over.
    pub fn outcomes(&self) -> &'static [Answer] {
        if self.ties() {
            &[Answer::A, Answer::B, Answer::Equal]
        } else {
            &[Answer::A, Answer::B]
        }
    }

    fn k(&self) -> f64 {
        if self.ties() { 3.0 } else { 2.0 }
    }

    /// log P(answer | y = w·ψ, β, δ), up to a constant for the hinge. Skips, and ties under the
    /// hinge or with δ = 0, carry no information (0).
    #[inline]
    pub fn log_prob(&self, answer: Answer, y: f64, beta: f64, delta: f64) -> f64 {
        if self.lapse > 0.0 {
            // P ≥ ε/K > 0, so the plain logarithm is stable (and one exp cheaper than
            // log-sum-exp of the log-probabilities).
            return self.prob_and_slope(answer, y, beta, delta).0.ln();
        }
        let by = beta * y;
        match (self.rule, answer) {
            (_, Answer::Skip) => 0.0,
            (UpdateRule::Hinge, Answer::Equal) => 0.0,
            (UpdateRule::Hinge, Answer::A) => by.min(0.0),
            (UpdateRule::Hinge, Answer::B) => (-by).min(0.0),
            (UpdateRule::Logistic, Answer::A) => log_logistic(by - delta),
            (UpdateRule::Logistic, Answer::B) => log_logistic(-by - delta),
            // With δ = 0 ties are not modelled: "about equal" carries no information.
            (UpdateRule::Logistic, Answer::Equal) => {
                if delta <= 0.0 {
                    0.0
                } else {
                    (2.0 * delta).exp_m1().ln()
                        + log_logistic(by - delta)
                        + log_logistic(-by - delta)
                }
            }
        }
    }

    /// Σ_t log P(A | y_t) over sign-folded strict answers (P(B | φ) = P(A | −φ)): the
    /// sampler's inner loop, with the model's case chosen once per call. The same values as
    /// [`AnswerModel::log_prob`] term by term.
    #[inline]
    pub fn sum_log_prob_strict(&self, ys: impl Iterator<Item = f64>, beta: f64, delta: f64) -> f64 {
        match (self.rule, self.lapse > 0.0) {
            // Eq. 14 as the original computes it: Σ min(0, β·I_t·φ_t·w).
            (UpdateRule::Hinge, false) => ys.map(|y| (beta * y).min(0.0)).sum(),
            (UpdateRule::Logistic, false) => ys.map(|y| log_logistic(beta * y - delta)).sum(),
            (_, true) => {
                let (floor, keep) = (self.lapse / self.k(), 1.0 - self.lapse);
                ys.map(|y| (floor + keep * self.strict_fit(y, beta, delta)).ln())
                    .sum()
            }
        }
    }

    /// [`AnswerModel::sum_log_prob_strict`] of the values in `ys`, which it overwrites: the
    /// same terms summed in the same order (the same bits), computed in passes over the slice
    /// (probabilities, then their logarithms) that the processor overlaps better than one.
    pub fn sum_log_prob_strict_of(&self, ys: &mut [f64], beta: f64, delta: f64) -> f64 {
        if self.lapse <= 0.0 {
            return self.sum_log_prob_strict(ys.iter().copied(), beta, delta);
        }
        let (floor, keep) = (self.lapse / self.k(), 1.0 - self.lapse);
        for y in ys.iter_mut() {
            *y = self.strict_fit(*y, beta, delta);
        }
        ys.iter().map(|p| (floor + keep * p).ln()).sum()
    }

    /// The update's factor for a sign-folded strict answer at y = I·w·ψ, before the lapse:
    /// min(1, e^{βy}) for the hinge, σ(βy − δ) for the logistic rule.
    #[inline]
    fn strict_fit(&self, y: f64, beta: f64, delta: f64) -> f64 {
        let by = beta * y;
        match self.rule {
            UpdateRule::Hinge if by < 0.0 => by.exp(),
            UpdateRule::Hinge => 1.0,
            UpdateRule::Logistic => logistic(by - delta),
        }
    }

    /// Σ_t log P(about equal | y_t): 0 when ties are not modelled (the hinge, or δ = 0).
    #[inline]
    pub fn sum_log_prob_ties(&self, ys: impl Iterator<Item = f64>, beta: f64, delta: f64) -> f64 {
        if self.rule == UpdateRule::Hinge || delta <= 0.0 {
            return 0.0;
        }
        let c = (2.0 * delta).exp_m1();
        if self.lapse > 0.0 {
            let (floor, keep) = (self.lapse / self.k(), 1.0 - self.lapse);
            ys.map(|y| {
                let by = beta * y;
                let p = c * logistic(by - delta) * logistic(-by - delta);
                (floor + keep * p).ln()
            })
            .sum()
        } else {
            let log_c = c.ln();
            ys.map(|y| {
                let by = beta * y;
                log_c + log_logistic(by - delta) + log_logistic(-by - delta)
            })
            .sum()
        }
    }

    /// [`AnswerModel::prob_and_slope`] for A, B and "about equal" at once, sharing the two
    /// logistic terms a tie is made of.
    #[inline]
    pub fn probs_and_slopes(&self, y: f64, beta: f64, delta: f64) -> [(f64, f64); 3] {
        if self.rule != UpdateRule::Logistic || delta <= 0.0 {
            return [Answer::A, Answer::B, Answer::Equal]
                .map(|a| self.prob_and_slope(a, y, beta, delta));
        }
        let by = beta * y;
        let a = logistic(by - delta);
        let b = logistic(-by - delta);
        let tie = (2.0 * delta).exp_m1() * a * b;
        let raw = [
            (a, beta * a * (1.0 - a)),
            (b, -beta * b * (1.0 - b)),
            (tie, beta * tie * (b - a)),
        ];
        if self.lapse > 0.0 {
            let e = self.lapse;
            raw.map(|(p, dp)| (e / self.k() + (1.0 - e) * p, (1.0 - e) * dp))
        } else {
            raw
        }
    }

    /// P(answer | y) and dP/dy, for the acquisition functions (the hinge's f for the hinge).
    #[inline]
    pub fn prob_and_slope(&self, answer: Answer, y: f64, beta: f64, delta: f64) -> (f64, f64) {
        let by = beta * y;
        let (p, dp) = match (self.rule, answer) {
            (_, Answer::Skip) => return (1.0, 0.0),
            (UpdateRule::Hinge, Answer::Equal) => return (1.0, 0.0),
            (UpdateRule::Hinge, Answer::A) => {
                if by < 0.0 {
                    let e = by.exp();
                    (e, beta * e)
                } else {
                    (1.0, 0.0)
                }
            }
            (UpdateRule::Hinge, Answer::B) => {
                if by > 0.0 {
                    let e = (-by).exp();
                    (e, -beta * e)
                } else {
                    (1.0, 0.0)
                }
            }
            (UpdateRule::Logistic, Answer::A) => {
                let s = logistic(by - delta);
                (s, beta * s * (1.0 - s))
            }
            (UpdateRule::Logistic, Answer::B) => {
                let s = logistic(-by - delta);
                (s, -beta * s * (1.0 - s))
            }
            (UpdateRule::Logistic, Answer::Equal) if delta <= 0.0 => return (1.0, 0.0),
            (UpdateRule::Logistic, Answer::Equal) => {
                let a = logistic(by - delta);
                let b = logistic(-by - delta);
                let p = (2.0 * delta).exp_m1() * a * b;
                // d/dy of c·a·b = c·β·a·b·((1 − a) − (1 − b)) = β·p·(b − a).
                (p, beta * p * (b - a))
            }
        };
        if self.lapse > 0.0 {
            let e = self.lapse;
            (e / self.k() + (1.0 - e) * p, (1.0 - e) * dp)
        } else {
            (p, dp)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn models() -> Vec<AnswerModel> {
        let mut out = vec![AnswerModel::PAPER];
        for delta in [0.0, 0.7] {
            for lapse in [0.0, 0.1] {
                out.push(AnswerModel {
                    rule: UpdateRule::Logistic,
                    beta: Param::Fixed(3.0),
                    delta: Param::Fixed(delta),
                    lapse,
                });
            }
        }
        out
    }

    #[test]
    fn probabilities_sum_to_one_and_match_their_logs_and_slopes() {
        for m in models() {
            for y in [-1.3, -0.2, 0.0, 0.05, 0.9] {
                let (beta, delta) = (3.0, m.delta.center());
                if m.rule == UpdateRule::Logistic {
                    let total: f64 = m
                        .outcomes()
                        .iter()
                        .map(|a| m.prob_and_slope(*a, y, beta, delta).0)
                        .sum();
                    assert!((total - 1.0).abs() < 1e-12, "{m:?} {y}: {total}");
                }
                for &a in m.outcomes() {
                    if m.rule == UpdateRule::Hinge && y == 0.0 {
                        continue; // the hinge's kink
                    }
                    let (p, dp) = m.prob_and_slope(a, y, beta, delta);
                    let lp = m.log_prob(a, y, beta, delta);
                    assert!(
                        (lp - p.ln()).abs() < 1e-10,
                        "{m:?} {a:?} {y}: {lp} vs {}",
                        p.ln()
                    );
                    let h = 1e-6;
                    let fd = (m.prob_and_slope(a, y + h, beta, delta).0
                        - m.prob_and_slope(a, y - h, beta, delta).0)
                        / (2.0 * h);
                    assert!((dp - fd).abs() < 1e-6, "{m:?} {a:?} {y}: {dp} vs {fd}");
                }
            }
        }
    }

    #[test]
    fn the_batched_forms_match_the_per_answer_ones() {
        let ys = [-0.7, -0.05, 0.0, 0.2, 1.1];
        let mut all = models();
        all.push(AnswerModel {
            lapse: 0.1,
            ..AnswerModel::PAPER
        });
        for m in all {
            for (beta, delta) in [(3.0, m.delta.center()), (7.0, 0.4)] {
                let strict: f64 = ys
                    .iter()
                    .map(|y| m.log_prob(Answer::A, *y, beta, delta))
                    .sum();
                let sum = m.sum_log_prob_strict(ys.iter().copied(), beta, delta);
                assert!((sum - strict).abs() < 1e-12, "{m:?}: {sum} vs {strict}");
                let mut scratch = ys;
                let of = m.sum_log_prob_strict_of(&mut scratch, beta, delta);
                assert_eq!(of.to_bits(), sum.to_bits(), "{m:?}: {of} vs {sum}");
                let ties: f64 = ys
                    .iter()
                    .map(|y| m.log_prob(Answer::Equal, *y, beta, delta))
                    .sum();
                let sum = m.sum_log_prob_ties(ys.iter().copied(), beta, delta);
                assert!((sum - ties).abs() < 1e-12, "{m:?}: {sum} vs {ties}");
                for y in ys {
                    let each = [Answer::A, Answer::B, Answer::Equal]
                        .map(|a| m.prob_and_slope(a, y, beta, delta));
                    assert_eq!(m.probs_and_slopes(y, beta, delta), each, "{m:?} {y}");
                }
            }
        }
    }

    #[test]
    fn the_paper_model_is_eq_14() {
        let m = AnswerModel::PAPER;
        assert_eq!(m.log_prob(Answer::A, 0.3, 1.0, 0.0), 0.0);
        assert!((m.log_prob(Answer::A, -0.3, 1.0, 0.0) + 0.3).abs() < 1e-15);
        assert!((m.log_prob(Answer::B, 0.3, 1.0, 0.0) + 0.3).abs() < 1e-15);
        assert_eq!(m.log_prob(Answer::Skip, -5.0, 1.0, 0.0), 0.0);
        assert!(!m.ties());
    }

    #[test]
    fn ties_are_likely_near_zero_and_lapses_bound_a_contradiction() {
        let m = AnswerModel {
            rule: UpdateRule::Logistic,
            beta: Param::Fixed(10.0),
            delta: Param::Fixed(1.0),
            lapse: 0.0,
        };
        let near = m.prob_and_slope(Answer::Equal, 0.0, 10.0, 1.0).0;
        let far = m.prob_and_slope(Answer::Equal, 1.0, 10.0, 1.0).0;
        assert!(near > 0.4 && far < 0.01, "{near} {far}");
        let lapse = AnswerModel { lapse: 0.1, ..m };
        // A contradiction at y = 1 costs about 11 nats without a lapse, at most ln 30 with one.
        assert!(m.log_prob(Answer::B, 1.0, 10.0, 1.0) < -10.0);
        assert!(lapse.log_prob(Answer::B, 1.0, 10.0, 1.0) > -(30f64.ln()) - 1e-9);
    }

    #[test]
    fn log_normal_prior() {
        let p = Param::Learned {
            median: 10.0,
            log_sd: 0.5,
        };
        assert_eq!(p.log_prior(10f64.ln()), 0.0);
        assert!((p.log_prior(10f64.ln() + 0.5) + 0.5).abs() < 1e-12);
        assert_eq!(Param::Fixed(3.0).log_prior(7.0), 0.0);
    }
}
