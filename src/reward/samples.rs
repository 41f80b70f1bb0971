//! A set of posterior samples w_1..w_M (eq. 12) and summaries of it.

use super::{W_DIM, Weights};

/// Posterior samples, with the sampler's acceptance rate.
#[derive(Clone, Debug, PartialEq)]
pub struct Samples {
    pub w: Vec<Weights>,
    /// Fraction of Metropolis proposals accepted.
    pub acceptance: f64,
}

impl Samples {
    /// E[w].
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
        let m = self.mean();
        let n = self.w.len().max(2) as f64 - 1.0;
        let mut v = [0.0; W_DIM];
        for w in &self.w {
            for i in 0..W_DIM {
                v[i] += (w[i] - m[i]).powi(2);
            }
        }
        v.map(|x| (x / n).sqrt())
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
