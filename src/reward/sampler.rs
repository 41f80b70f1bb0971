//! Adaptive Metropolis (Haario, Saksman & Tamminen, 2001) for p(w), following the rules of the
//! original code's PyMC 2 `AdaptiveMetropolis` (Alg. 1, line 5):
//!
//! - a fresh chain per call, started at w = 0 (the mode of every eq. 14 update) with proposal
//!   covariance C0 = σ0²·I (σ0 = 0.1, i.e. PyMC's `cov_from_value(100)`);
//! - *greedy* until the end of burn-in: only accepted states feed the covariance estimate;
//!   afterwards every state does;
//! - after burn-in, every `adapt_interval` steps: C ← (2.4²/d)·Cov(recorded states) + ε·I,
//!   ε = 1e-5 (Gelman, Roberts & Gilks, 1996, scaling). Departure: PyMC's recursion also carries a
//!   −C0/(n−1) term of its start-up covariance; drivepref uses the plain empirical covariance;
//! - the unit-ball constraint by rejection (log-density −∞ outside);
//! - keep every `thin`-th state after `burn_in` until `samples` are kept.

use super::{Posterior, Samples, W_DIM, Weights};
use crate::rng::Stream;
use nalgebra::{Cholesky, SMatrix, SVector};

type Mat = SMatrix<f64, W_DIM, W_DIM>;
type Vect = SVector<f64, W_DIM>;

/// Sampler settings (checked by the config layer: all counts ≥ 1).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SamplerConfig {
    /// M, the number of samples kept.
    pub samples: usize,
    /// Steps discarded before the first kept sample (and the greedy period).
    pub burn_in: usize,
    /// Keep one state every `thin` steps.
    pub thin: usize,
    /// Steps between covariance adaptations.
    pub adapt_interval: usize,
    /// σ0 of the initial proposal N(0, σ0²·I).
    pub initial_sd: f64,
}

impl Default for SamplerConfig {
    /// The original simulation's settings (auto.py `sample(S=2000, T=10)`, burn 1000).
    fn default() -> Self {
        SamplerConfig {
            samples: 2000,
            burn_in: 1000,
            thin: 10,
            adapt_interval: 200,
            initial_sd: 0.1,
        }
    }
}

/// The adaptive Metropolis sampler.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdaptiveMetropolis {
    pub config: SamplerConfig,
}

/// Running sums for the empirical covariance of the recorded states.
struct Moments {
    n: f64,
    sum: Vect,
    outer: Mat,
}

impl Moments {
    fn push(&mut self, w: &Vect) {
        self.n += 1.0;
        self.sum += w;
        self.outer += w * w.transpose();
    }

    fn covariance(&self) -> Option<Mat> {
        if self.n < 2.0 {
            return None;
        }
        let mean = self.sum / self.n;
        Some((self.outer - mean * mean.transpose() * self.n) / (self.n - 1.0))
    }
}

const SCALE: f64 = 2.4 * 2.4 / W_DIM as f64;
const JITTER: f64 = 1e-5;

impl AdaptiveMetropolis {
    pub fn new(config: SamplerConfig) -> Self {
        AdaptiveMetropolis { config }
    }

    /// Draw `config.samples` samples of `posterior` from a fresh chain.
    pub fn sample(&self, posterior: &Posterior, rng: &mut Stream) -> Samples {
        let c = &self.config;
        let thin = c.thin.max(1);
        let interval = c.adapt_interval.max(1);
        let keep = c.samples.max(1);
        let total = c.burn_in + (keep - 1) * thin;

        let mut chol: Mat = Mat::identity() * c.initial_sd;
        let mut w = Vect::zeros();
        let mut logp = posterior.log_density(&to_weights(&w));
        let mut moments = Moments {
            n: 0.0,
            sum: Vect::zeros(),
            outer: Mat::zeros(),
        };
        let mut kept = Vec::with_capacity(keep);
        let mut accepted = 0usize;

        for i in 1..=total {
            let z = Vect::from_fn(|_, _| rng.normal());
            let proposal = w + chol * z;
            let cand = to_weights(&proposal);
            let mut accept = false;
            if proposal.norm_squared() < 1.0 {
                let logq = posterior.log_density(&cand);
                let u = rng.uniform();
                if u > 0.0 && u.ln() < logq - logp {
                    accept = true;
                }
                if accept {
                    w = proposal;
                    logp = logq;
                    accepted += 1;
                }
            }
            if accept || i > c.burn_in {
                moments.push(&w);
            }
            if i > c.burn_in
                && i % interval == 0
                && let Some(cov) = moments.covariance()
            {
                let adapted = cov * SCALE + Mat::identity() * JITTER;
                if let Some(l) = Cholesky::new(adapted) {
                    chol = l.l();
                }
            }
            if i >= c.burn_in && (i - c.burn_in).is_multiple_of(thin) {
                kept.push(to_weights(&w));
            }
        }
        Samples {
            w: kept,
            acceptance: accepted as f64 / total.max(1) as f64,
        }
    }
}

fn to_weights(v: &Vect) -> Weights {
    [v[0], v[1], v[2], v[3], v[4]]
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reward::{Answer, Comparison, UpdateRule, norm};
    use crate::rng::Purpose;

    fn run(p: &Posterior, seed: u64, samples: usize) -> Samples {
        let cfg = SamplerConfig {
            samples,
            ..SamplerConfig::default()
        };
        AdaptiveMetropolis::new(cfg).sample(p, &mut Stream::new(seed, Purpose::Sampler, 0))
    }

    #[test]
    fn uniform_ball_moments() {
        // Uniform on the 5-ball: E[w] = 0, E[w_i²] = 1/(d+2) = 1/7, E‖w‖² = 5/7.
        let s = run(&Posterior::prior(UpdateRule::Hinge), 1, 20_000);
        assert_eq!(s.len(), 20_000);
        assert!(s.w.iter().all(|w| norm(w) < 1.0));
        let m = s.mean();
        assert!(m.iter().all(|x| x.abs() < 0.03), "{m:?}");
        let sq = s.w.iter().map(|w| w[0] * w[0]).sum::<f64>() / s.len() as f64;
        assert!((sq - 1.0 / 7.0).abs() < 0.015, "{sq}");
        let r2 = s.w.iter().map(|w| norm(w).powi(2)).sum::<f64>() / s.len() as f64;
        assert!((r2 - 5.0 / 7.0).abs() < 0.03, "{r2}");
    }

    #[test]
    fn half_ball_mean() {
        // One decisive answer (φ = 1000·e1, A preferred) leaves the half ball w1 > 0, whose
        // marginal ∝ (1 − w1²)² gives E[w1] = (1/6)/(8/15) = 0.3125.
        for rule in [UpdateRule::Hinge, UpdateRule::Logistic] {
            let mut p = Posterior::prior(rule);
            p.add(Comparison {
                psi: [1000.0, 0.0, 0.0, 0.0, 0.0],
                answer: Answer::A,
            });
            let s = run(&p, 2, 20_000);
            let m = s.mean();
            assert!((m[0] - 0.3125).abs() < 0.02, "{rule:?} {m:?}");
            assert!(m[1..].iter().all(|x| x.abs() < 0.03), "{m:?}");
            assert!(s.w.iter().filter(|w| w[0] < 0.0).count() < s.len() / 100);
        }
    }

    #[test]
    fn same_seed_same_samples() {
        let p = Posterior::prior(UpdateRule::Hinge);
        assert_eq!(run(&p, 5, 100), run(&p, 5, 100));
        assert_ne!(run(&p, 5, 100), run(&p, 6, 100));
    }
}
