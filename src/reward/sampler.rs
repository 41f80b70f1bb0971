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
//! - extension: log β and log δ join the state when the answer model learns them;
//! - keep every `thin`-th state after `burn_in` until `samples` are kept;
//! - extension: with `chains` > 1, that many independent chains (each its own burn-in, its own
//!   stream drawn from the caller's) share the samples and run in parallel; their kept states are
//!   concatenated in chain order, so the result does not depend on the threads.

use super::{Posterior, Samples, W_DIM, Weights};
use crate::rng::Stream;
use nalgebra::{Cholesky, SMatrix, SVector};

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
    /// Independent chains sharing the samples, run in parallel (1: the original's one chain).
    pub chains: usize,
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
            chains: 1,
        }
    }
}

/// The adaptive Metropolis sampler.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AdaptiveMetropolis {
    pub config: SamplerConfig,
}

/// Running sums for the empirical covariance of the recorded states.
struct Moments<const D: usize> {
    n: f64,
    sum: SVector<f64, D>,
    outer: SMatrix<f64, D, D>,
}

impl<const D: usize> Moments<D> {
    fn push(&mut self, x: &SVector<f64, D>) {
        self.n += 1.0;
        self.sum += x;
        self.outer += x * x.transpose();
    }

    fn covariance(&self) -> Option<SMatrix<f64, D, D>> {
        if self.n < 2.0 {
            return None;
        }
        let mean = self.sum / self.n;
        Some((self.outer - mean * mean.transpose() * self.n) / (self.n - 1.0))
    }
}

const JITTER: f64 = 1e-5;

impl AdaptiveMetropolis {
    pub fn new(config: SamplerConfig) -> Self {
        AdaptiveMetropolis { config }
    }

    /// Draw `config.samples` samples of `posterior` from a fresh chain. The state is w, plus
    /// log β and log δ when the answer model learns them (their samples go to `Samples::params`).
    pub fn sample(&self, posterior: &Posterior, rng: &mut Stream) -> Samples {
        let chains = self.config.chains.clamp(1, self.config.samples.max(1));
        if chains == 1 {
            return self.sample_chain(posterior, rng);
        }
        use rayon::prelude::*;
        let per = self.config.samples.div_ceil(chains);
        let one = AdaptiveMetropolis::new(SamplerConfig {
            samples: per,
            chains: 1,
            ..self.config
        });
        let mut streams: Vec<Stream> = (0..chains).map(|k| rng.child(k as u64)).collect();
        let parts: Vec<Samples> = streams
            .par_iter_mut()
            .map(|s| one.sample_chain(posterior, s))
            .collect();
        let acceptance = parts.iter().map(|p| p.acceptance).sum::<f64>() / chains as f64;
        let mut all = Samples {
            w: Vec::with_capacity(self.config.samples),
            params: Vec::new(),
            acceptance,
        };
        for p in parts {
            all.w.extend(p.w);
            all.params.extend(p.params);
        }
        all.w.truncate(self.config.samples);
        all.params.truncate(self.config.samples);
        all
    }

    /// One chain (see [`AdaptiveMetropolis::sample`]).
    fn sample_chain(&self, posterior: &Posterior, rng: &mut Stream) -> Samples {
        let m = posterior.model;
        let learned = usize::from(m.beta.is_learned()) + usize::from(m.delta.is_learned());
        match posterior.dim() + learned {
            ..=5 => self.sample_state::<5>(posterior, rng),
            6 => self.sample_state::<6>(posterior, rng),
            7 => self.sample_state::<7>(posterior, rng),
            8 => self.sample_state::<8>(posterior, rng),
            10 => self.sample_state::<10>(posterior, rng),
            11 => self.sample_state::<11>(posterior, rng),
            _ => self.sample_state::<{ W_DIM + 2 }>(posterior, rng),
        }
    }

    /// The chain over (w, [log β], [log δ]) with D = d + the number of learned parameters
    /// (d = the posterior's dimension: 5, 6 or 10).
    fn sample_state<const D: usize>(&self, posterior: &Posterior, rng: &mut Stream) -> Samples {
        let model = posterior.model;
        let dim = posterior.dim();
        let beta_at = model.beta.is_learned().then_some(dim);
        let delta_at = model
            .delta
            .is_learned()
            .then_some(dim + usize::from(beta_at.is_some()));
        let params = |x: &SVector<f64, D>| {
            (
                beta_at.map_or(model.beta.center(), |i| x[i].exp()),
                delta_at.map_or(model.delta.center(), |i| x[i].exp()),
            )
        };
        let log_prior = |x: &SVector<f64, D>| {
            beta_at.map_or(0.0, |i| model.beta.log_prior(x[i]))
                + delta_at.map_or(0.0, |i| model.delta.log_prior(x[i]))
        };
        let w_of = |x: &SVector<f64, D>| -> Weights {
            std::array::from_fn(|i| if i < dim { x[i] } else { 0.0 })
        };
        // Inside the part of the ball the prior's signs allow (0 when it requires none).
        let mut start = SVector::<f64, D>::zeros();
        for (i, &s) in posterior.signs().iter().enumerate().take(dim) {
            start[i] = 0.05 * f64::from(s);
        }
        for (at, p) in [(beta_at, model.beta), (delta_at, model.delta)] {
            if let Some(i) = at {
                start[i] = p.center().ln();
            }
        }
        let (states, acceptance) = self.chain::<D>(
            |x| {
                let (b, d) = params(x);
                posterior.log_density_with(&w_of(x), b, d) + log_prior(x)
            },
            start,
            rng,
        );
        Samples {
            w: states.iter().map(w_of).collect(),
            params: if D == dim {
                Vec::new()
            } else {
                states.iter().map(params).collect()
            },
            acceptance,
        }
    }

    /// One adaptive Metropolis chain over a D-dimensional state: the kept states and the
    /// acceptance rate. `log_density` is −∞ where the state is impossible (outside the ball).
    fn chain<const D: usize>(
        &self,
        log_density: impl Fn(&SVector<f64, D>) -> f64,
        start: SVector<f64, D>,
        rng: &mut Stream,
    ) -> (Vec<SVector<f64, D>>, f64) {
        let c = &self.config;
        let thin = c.thin.max(1);
        let interval = c.adapt_interval.max(1);
        let keep = c.samples.max(1);
        let total = c.burn_in + (keep - 1) * thin;
        let scale = 2.4 * 2.4 / D as f64;

        let mut chol = SMatrix::<f64, D, D>::identity() * c.initial_sd;
        let mut x = start;
        let mut logp = log_density(&x);
        let mut moments = Moments {
            n: 0.0,
            sum: SVector::zeros(),
            outer: SMatrix::zeros(),
        };
        let mut kept = Vec::with_capacity(keep);
        let mut accepted = 0usize;

        for i in 1..=total {
            let z = SVector::<f64, D>::from_fn(|_, _| rng.normal());
            let proposal = x + chol * z;
            let mut accept = false;
            let logq = log_density(&proposal);
            if logq > f64::NEG_INFINITY {
                let u = rng.uniform();
                if u > 0.0 && u.ln() < logq - logp {
                    accept = true;
                    x = proposal;
                    logp = logq;
                    accepted += 1;
                }
            }
            if accept || i > c.burn_in {
                moments.push(&x);
            }
            if i > c.burn_in
                && i % interval == 0
                && let Some(cov) = moments.covariance()
            {
                let adapted = cov * scale + SMatrix::<f64, D, D>::identity() * JITTER;
                if let Some(l) = Cholesky::new(adapted) {
                    chol = l.l();
                }
            }
            if i >= c.burn_in && (i - c.burn_in).is_multiple_of(thin) {
                kept.push(x);
            }
        }
        (kept, accepted as f64 / total.max(1) as f64)
    }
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
        let s = run(&Posterior::prior(UpdateRule::Hinge, 5), 1, 20_000);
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
            let mut p = Posterior::prior(rule, 5);
            p.add(Comparison {
                psi: [1000.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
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
    fn parallel_chains_share_the_samples_and_sample_the_same_posterior() {
        // The half ball of `half_ball_mean`, under a sign prior on w2 ≥ 0 as well: the quarter
        // ball w1 > 0, w2 ≥ 0, 10 dimensions; three chains must agree with one, and with
        // themselves run again.
        let mut signs = [0i8; W_DIM];
        signs[1] = 1;
        let mut p = Posterior::prior(UpdateRule::Logistic, 10).with_signs(signs);
        let mut psi = [0.0; W_DIM];
        psi[0] = 1000.0;
        p.add(Comparison {
            psi,
            answer: Answer::A,
        });
        let sample = |chains: usize| {
            let cfg = SamplerConfig {
                samples: 9_000,
                chains,
                ..SamplerConfig::default()
            };
            AdaptiveMetropolis::new(cfg).sample(&p, &mut Stream::new(3, Purpose::Sampler, 0))
        };
        let (one, three) = (sample(1), sample(3));
        assert_eq!(three.len(), 9_000);
        assert_eq!(three, sample(3), "the threads do not change the result");
        assert!(three.w.iter().all(|w| w[1] >= 0.0 && norm(w) < 1.0));
        let (m1, m3) = (one.mean(), three.mean());
        for i in 0..10 {
            assert!((m1[i] - m3[i]).abs() < 0.03, "{i}: {m1:?} {m3:?}");
        }
        assert!(m3[1] > 0.1 && m3[2].abs() < 0.03, "{m3:?}");
    }

    #[test]
    fn same_seed_same_samples() {
        let p = Posterior::prior(UpdateRule::Hinge, 5);
        assert_eq!(run(&p, 5, 100), run(&p, 5, 100));
        assert_ne!(run(&p, 5, 100), run(&p, 6, 100));
    }

    /// Answers drawn with rationality `beta_true` from w = (0.9, 0, 0, 0, 0) to random ψ.
    fn boltzmann_answers(model: crate::reward::AnswerModel, beta_true: f64) -> Posterior {
        let mut rng = Stream::new(9, Purpose::Teacher, 0);
        let mut p = Posterior::prior(model, 5);
        for _ in 0..300 {
            let psi: crate::reward::Weights =
                std::array::from_fn(|i| if i < 5 { 0.4 * rng.normal() } else { 0.0 });
            let y = 0.9 * psi[0];
            let answer = if rng.bernoulli(crate::reward::likelihood::logistic(beta_true * y)) {
                Answer::A
            } else {
                Answer::B
            };
            p.add(Comparison { psi, answer });
        }
        p
    }

    #[test]
    fn learned_rationality_follows_the_answers() {
        use crate::reward::{AnswerModel, Param};
        let model = AnswerModel {
            rule: UpdateRule::Logistic,
            beta: Param::Learned {
                median: 10.0,
                log_sd: 1.0,
            },
            delta: Param::Fixed(0.0),
            lapse: 0.0,
        };
        // Noisy answers (β = 2) pull β far below the prior median; sharp ones (β = 60) above it.
        let noisy = run(&boltzmann_answers(model, 2.0), 3, 2000);
        let sharp = run(&boltzmann_answers(model, 60.0), 3, 2000);
        let (b_noisy, _) = noisy.mean_params(&model);
        let (b_sharp, _) = sharp.mean_params(&model);
        assert_eq!(noisy.params.len(), noisy.len());
        assert!(b_noisy < 5.0, "{b_noisy}");
        assert!(b_sharp > 20.0, "{b_sharp}");
        // Either way the direction is found.
        assert!(noisy.mean()[0] > 0.3 && sharp.mean()[0] > 0.5);
    }
}
