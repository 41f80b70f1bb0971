//! The acquisition functions: how much a query with feature difference ψ is expected to teach,
//! estimated on the posterior samples (eqs. 12–13), each with its exact gradient in ψ.
//! - volume removal (eq. 9), the paper's: min over the answers of E[1 − f_answer(w)];
//! - information gain (Bıyık et al. 2019, eq. 5): the mutual information I(answer; w) =
//!   H(E_w P(·|w)) − E_w H(P(·|w)), in bits.

use crate::reward::{Answer, AnswerModel, Samples, W_DIM, Weights, dot};
use serde::{Deserialize, Serialize};

/// Which acquisition function chooses queries.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Acquisition {
    /// Eq. 9, the paper's.
    #[default]
    Volume,
    /// Mutual information between the answer and w (and β, δ when learned).
    Information,
}

impl Acquisition {
    pub fn name(self) -> &'static str {
        match self {
            Acquisition::Volume => "volume",
            Acquisition::Information => "information",
        }
    }

    pub fn parse(s: &str) -> Option<Self> {
        match s {
            "volume" => Some(Acquisition::Volume),
            "information" => Some(Acquisition::Information),
            _ => None,
        }
    }

    /// Whether it can score queries under `rule`: information needs a probability of each
    /// answer, which the hinge (eq. 14) is not.
    pub fn fits(self, rule: crate::reward::UpdateRule) -> bool {
        !(self == Acquisition::Information && rule == crate::reward::UpdateRule::Hinge)
    }

    /// An acquisition by name, or the message every face reports for an unknown one.
    pub fn named(s: &str) -> Result<Self, String> {
        Self::parse(s).ok_or_else(|| {
            format!("unknown acquisition `{s}`: expected volume (eq. 9) or information")
        })
    }

    /// The message for an acquisition that does not [`fit`](Self::fits) the answer model.
    pub const MISFIT: &'static str =
        "information needs posterior.update = \"logistic\": the hinge is not a probability";

    /// The value at ψ and its gradient in ψ.
    pub fn evaluate(self, samples: &Samples, model: &AnswerModel, psi: &Weights) -> (f64, Weights) {
        match self {
            Acquisition::Volume => volume_removal(samples, model, psi),
            Acquisition::Information => information_gain(samples, model, psi),
        }
    }

    /// The value at ψ alone, bit for bit [`Acquisition::evaluate`]'s (for scoring many
    /// candidates, where no gradient is followed).
    pub fn value(self, samples: &Samples, model: &AnswerModel, psi: &Weights) -> f64 {
        match self {
            Acquisition::Volume => volume_removal(samples, model, psi).0,
            Acquisition::Information => information_gain_value(samples, model, psi),
        }
    }
}

/// min{ E[1 − f_A(w)], E[1 − f_B(w)] } over the samples (eq. 9 with the empirical
/// distribution of eq. 12, each expectation estimated as in eq. 13), and its gradient in ψ.
///
/// The first term is the volume an answer "A" removes, the second an answer "B". The paper's
/// mean; the original code's sum differs only by the factor M.
pub fn volume_removal(samples: &Samples, model: &AnswerModel, psi: &Weights) -> (f64, Weights) {
    let mut removed = [0.0; 2];
    let mut grad = [[0.0; W_DIM]; 2];
    for (i, w) in samples.w.iter().enumerate() {
        let (beta, delta) = samples.params_of(i, model);
        let y = dot(w, psi);
        for (k, answer) in [Answer::A, Answer::B].into_iter().enumerate() {
            let (p, dp) = model.prob_and_slope(answer, y, beta, delta);
            removed[k] += 1.0 - p;
            if dp != 0.0 {
                for j in 0..W_DIM {
                    grad[k][j] -= dp * w[j];
                }
            }
        }
    }
    let n = samples.w.len().max(1) as f64;
    let k = if removed[0] <= removed[1] { 0 } else { 1 };
    (removed[k] / n, grad[k].map(|g| g / n))
}

/// I(answer; w) in bits over the samples, and its gradient in ψ. With P_ai = P(a | w_i) and
/// p̄_a = mean_i P_ai: I = −Σ_a p̄_a log p̄_a + mean_i Σ_a P_ai log P_ai, and, since
/// Σ_a ∂P_ai = 0, ∂I/∂ψ = mean_i Σ_a (log P_ai − log p̄_a)·∂P_ai/∂y·w_i.
pub fn information_gain(samples: &Samples, model: &AnswerModel, psi: &Weights) -> (f64, Weights) {
    information::<true>(samples, model, psi)
}

/// [`information_gain`]'s value without its gradient: the same sums in the same order (one
/// function computes both), so the same bits.
pub fn information_gain_value(samples: &Samples, model: &AnswerModel, psi: &Weights) -> f64 {
    information::<false>(samples, model, psi).0
}

/// I(answer; w) in bits, and with `GRADIENT` its gradient in ψ (else zeros).
fn information<const GRADIENT: bool>(
    samples: &Samples,
    model: &AnswerModel,
    psi: &Weights,
) -> (f64, Weights) {
    let outcomes = model.outcomes();
    let mut p_bar = [0.0; 3];
    let mut slope_w = [[0.0; W_DIM]; 3];
    let mut neg_cond_entropy = 0.0;
    let mut grad_cond = [0.0; W_DIM];
    for (i, w) in samples.w.iter().enumerate() {
        let (beta, delta) = samples.params_of(i, model);
        let probs = model.probs_and_slopes(dot(w, psi), beta, delta);
        for (k, &(p, dp)) in probs[..outcomes.len()].iter().enumerate() {
            let lp = p.max(1e-300).ln();
            p_bar[k] += p;
            neg_cond_entropy += p * lp;
            if GRADIENT {
                for j in 0..W_DIM {
                    slope_w[k][j] += dp * w[j];
                    grad_cond[j] += dp * lp * w[j];
                }
            }
        }
    }
    let n = samples.w.len().max(1) as f64;
    let mut value = neg_cond_entropy / n;
    let mut grad = grad_cond.map(|g| g / n);
    for k in 0..outcomes.len() {
        let pb = p_bar[k] / n;
        let lpb = pb.max(1e-300).ln();
        value -= pb * lpb;
        if GRADIENT {
            for j in 0..W_DIM {
                grad[j] -= lpb * slope_w[k][j] / n;
            }
        }
    }
    let ln2 = std::f64::consts::LN_2;
    (value / ln2, grad.map(|g| g / ln2))
}

/// The model as a probability of each answer: the hinge (not normalised) is read as the
/// logistic model of the same β, as eq. 8 reads eq. 14's exponent.
fn probabilistic(model: &AnswerModel) -> AnswerModel {
    AnswerModel {
        rule: crate::reward::UpdateRule::Logistic,
        ..*model
    }
}

/// What the posterior expects of a query with feature difference ψ, in one pass over the
/// samples: the expected information of its answer in bits (the value of
/// [`information_gain`] for the model read as a probability), and the posterior predictive
/// P(answer) for A, B and "about equal" (0 when ties are not modelled).
pub fn expectation(samples: &Samples, model: &AnswerModel, psi: &Weights) -> (f64, [f64; 3]) {
    let m = probabilistic(model);
    let outcomes = m.outcomes().len();
    let mut p_bar = [0.0; 3];
    let mut neg_cond_entropy = 0.0;
    for (i, w) in samples.w.iter().enumerate() {
        let (beta, delta) = samples.params_of(i, &m);
        let probs = m.probs_and_slopes(dot(w, psi), beta, delta);
        for (k, &(p, _)) in probs[..outcomes].iter().enumerate() {
            p_bar[k] += p;
            neg_cond_entropy += p * p.max(1e-300).ln();
        }
    }
    let n = samples.w.len().max(1) as f64;
    let predictive = p_bar.map(|x| x / n);
    let mut value = neg_cond_entropy / n;
    for pb in &predictive[..outcomes] {
        value -= pb * pb.max(1e-300).ln();
    }
    (value / std::f64::consts::LN_2, predictive)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reward::{Param, UpdateRule};

    fn samples(w: &[Weights]) -> Samples {
        Samples {
            w: w.to_vec(),
            params: Vec::new(),
            acceptance: 1.0,
        }
    }

    fn models() -> Vec<AnswerModel> {
        vec![
            UpdateRule::Hinge.into(),
            UpdateRule::Logistic.into(),
            AnswerModel {
                rule: UpdateRule::Logistic,
                beta: Param::Fixed(4.0),
                delta: Param::Fixed(0.5),
                lapse: 0.05,
            },
        ]
    }

    fn check_gradient(acq: Acquisition, s: &Samples, m: &AnswerModel, psi: &Weights) {
        let (_, g) = acq.evaluate(s, m, psi);
        for i in 0..W_DIM {
            let h = 1e-6;
            let mut p = *psi;
            p[i] += h;
            let mut q = *psi;
            q[i] -= h;
            let fd = (acq.evaluate(s, m, &p).0 - acq.evaluate(s, m, &q).0) / (2.0 * h);
            assert!(
                (g[i] - fd).abs() < 1e-6,
                "{acq:?} {m:?} {i}: {} vs {fd}",
                g[i]
            );
        }
    }

    #[test]
    fn volume_by_hand_and_gradients() {
        let s = samples(&[
            [0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [-0.2, 0.1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        ]);
        let psi = [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        // y = 0.5, −0.2. A removes (1 − e^{−0.2}) from sample 2; B removes (1 − e^{−0.5}).
        let (v, _) = volume_removal(&s, &UpdateRule::Hinge.into(), &psi);
        assert!((v - (1.0 - (-0.2f64).exp()) / 2.0).abs() < 1e-15);
        let psi = [0.3, -0.4, 0.2, 0.1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        for m in models() {
            check_gradient(Acquisition::Volume, &s, &m, &psi);
            if m.rule == UpdateRule::Logistic {
                check_gradient(Acquisition::Information, &s, &m, &psi);
            }
        }
    }

    /// The value-only information gain is the full one's value, bit for bit (the plausible
    /// method's screening relies on it: its queries are those of journals written before).
    #[test]
    fn information_value_is_the_gradients_value_exactly() {
        let mut rng = crate::rng::Stream::new(3, crate::rng::Purpose::Query, 0);
        let w: Vec<Weights> = (0..64)
            .map(|_| std::array::from_fn(|_| rng.uniform_in(-0.5, 0.5)))
            .collect();
        let s = samples(&w);
        for m in models()
            .into_iter()
            .filter(|m| m.rule == UpdateRule::Logistic)
        {
            for _ in 0..20 {
                let psi: Weights = std::array::from_fn(|_| rng.uniform_in(-1.0, 1.0));
                let full = Acquisition::Information.evaluate(&s, &m, &psi).0;
                let value = Acquisition::Information.value(&s, &m, &psi);
                assert_eq!(full.to_bits(), value.to_bits(), "{m:?} {psi:?}");
                let volume = Acquisition::Volume.evaluate(&s, &m, &psi).0;
                assert_eq!(volume, Acquisition::Volume.value(&s, &m, &psi));
            }
        }
    }

    #[test]
    fn information_by_hand() {
        // Two samples that a strict, noiseless-looking model tells apart for sure: 1 bit.
        let m = AnswerModel {
            rule: UpdateRule::Logistic,
            beta: Param::Fixed(1e4),
            delta: Param::Fixed(0.0),
            lapse: 0.0,
        };
        let s = samples(&[
            [0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [-0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
        ]);
        let (v, _) = information_gain(&s, &m, &[1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert!((v - 1.0).abs() < 1e-9, "{v}");
        // A query orthogonal to both teaches nothing.
        let (v, _) = information_gain(&s, &m, &[0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        assert!(v.abs() < 1e-12, "{v}");
        // β = 1, one sample at y = 0.5 and one at −0.5: p = σ(±0.5), p̄ = 1/2, so
        // I = 1 − H₂(σ(0.5)) bits.
        let m1 = AnswerModel {
            beta: Param::Fixed(1.0),
            ..m
        };
        let (v, _) = information_gain(&s, &m1, &[1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        let p = 1.0 / (1.0 + (-0.5f64).exp());
        let h = -(p * p.log2() + (1.0 - p) * (1.0 - p).log2());
        assert!((v - (1.0 - h)).abs() < 1e-12, "{v} vs {}", 1.0 - h);
    }

    #[test]
    fn identical_trajectories_remove_nothing() {
        let s = samples(&[[0.5, 0.2, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]]);
        let hinge: AnswerModel = UpdateRule::Hinge.into();
        assert_eq!(
            volume_removal(&s, &hinge, &[0.0; crate::reward::W_DIM]).0,
            0.0
        );
        let m: AnswerModel = UpdateRule::Logistic.into();
        assert!(
            information_gain(&s, &m, &[0.0; crate::reward::W_DIM])
                .0
                .abs()
                < 1e-12
        );
    }
}
