//! A set of posterior samples w_1..w_M (eq. 12) and summaries of it.

use super::{AnswerModel, W_DIM, Weights};

/// Posterior samples, with the sampler's acceptance rate.
#[derive(Clone, Debug, PartialEq)]
pub struct Samples {
    pub w: Vec<Weights>,
    /// (β, δ) of each sample when the answer model learns them; empty when both are fixed.
    pub params: Vec<(f64, f64)>,
    /// Fraction of Metropolis proposals accepted.
    pub acceptance: f64,
}

impl Samples {
    /// (β, δ) of sample i: sampled, or the model's fixed values.
    #[inline]
    pub fn params_of(&self, i: usize, model: &AnswerModel) -> (f64, f64) {
        self.params
            .get(i)
            .copied()
            .unwrap_or((model.beta.center(), model.delta.center()))
    }

    /// Posterior means of β and δ.
    pub fn mean_params(&self, model: &AnswerModel) -> (f64, f64) {
        if self.params.is_empty() {
            return (model.beta.center(), model.delta.center());
        }
        let n = self.params.len() as f64;
        let (b, d) = self
            .params
            .iter()
            .fold((0.0, 0.0), |(b, d), p| (b + p.0, d + p.1));
        (b / n, d / n)
    }

    /// E\[w\].
    pub fn mean(&self) -> Weights {
        let n = self.w.len().max(1) as f64;
        let mut m = [0.0; W_DIM];
        for w in &self.w {
            for (a, b) in m.iter_mut().zip(w) {
                *a += b;
            }
        }
        m.map(|x| x / n)
    }

    /// Per-weight standard deviation.
    pub fn sd(&self) -> Weights {
        self.mean_and_sd().1
    }

    /// E\[w\] and the per-weight standard deviation, from one mean.
    pub fn mean_and_sd(&self) -> (Weights, Weights) {
        let m = self.mean();
        let n = self.w.len().max(2) as f64 - 1.0;
        let mut v = [0.0; W_DIM];
        for w in &self.w {
            for i in 0..W_DIM {
                v[i] += (w[i] - m[i]).powi(2);
            }
        }
        (m, v.map(|x| (x / n).sqrt()))
    }

    /// The mean of the normalised samples w/‖w‖ (the direction the posterior points to).
    pub fn mean_direction(&self) -> Weights {
        let mut m = [0.0; W_DIM];
        for w in &self.w {
            let n = super::norm(w);
            if n > 1e-10 {
                for i in 0..W_DIM {
                    m[i] += w[i] / n;
                }
            }
        }
        let n = super::norm(&m);
        if n > 0.0 { m.map(|x| x / n) } else { m }
    }

    pub fn len(&self) -> usize {
        self.w.len()
    }

    pub fn is_empty(&self) -> bool {
        self.w.is_empty()
    }
}
