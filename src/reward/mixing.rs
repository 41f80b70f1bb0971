//! How well the sampler mixes: the effective sample size of its draws, by Geyer's initial
//! monotone sequence estimator (Geyer, "Practical Markov chain Monte Carlo", Statistical
//! Science 1992): n / τ, τ = −1 + 2 Σ_m P_m with P_m = ρ_{2m} + ρ_{2m+1} the sums of adjacent
//! autocorrelations, summed while positive and made non-increasing. Independent chains add
//! their sizes.
//!
//! ```
//! use drivepref::reward::mixing::effective_sample_size;
//! // A chain that never moves is worth nothing; one that steps slowly, far less than its length.
//! assert_eq!(effective_sample_size(&[0.3; 100]), 0.0);
//! let slow: Vec<f64> = (0..1000).map(|i| ((i / 50) % 2) as f64).collect();
//! assert!(effective_sample_size(&slow) < 100.0);
//! ```

use super::Samples;

/// Effective sample size of one chain's draws (0 for fewer than 4 draws or a chain that never
/// moves).
pub fn effective_sample_size(chain: &[f64]) -> f64 {
    let n = chain.len();
    // A chain that never moves (its mean would not be exact, nor its variance 0).
    if n < 4 || chain.iter().all(|&x| x == chain[0]) {
        return 0.0;
    }
    let mean = chain.iter().sum::<f64>() / n as f64;
    let centred: Vec<f64> = chain.iter().map(|x| x - mean).collect();
    let autocovariance = |k: usize| {
        centred[..n - k]
            .iter()
            .zip(&centred[k..])
            .map(|(a, b)| a * b)
            .sum::<f64>()
            / n as f64
    };
    let var = autocovariance(0);
    if var <= 0.0 {
        return 0.0;
    }
    let mut tau = -1.0;
    let mut last = f64::INFINITY;
    let mut m = 0;
    while 2 * m + 1 < n {
        let pair = (autocovariance(2 * m) + autocovariance(2 * m + 1)) / var;
        if pair <= 0.0 {
            break;
        }
        let pair = pair.min(last);
        tau += 2.0 * pair;
        last = pair;
        m += 1;
    }
    n as f64 / tau.max(1e-12)
}

/// Effective sample size of weight `i` over `chains` independent chains whose draws `samples`
/// holds one after the other, as `AdaptiveMetropolis::sample` concatenates them (each chain
/// ⌈M / chains⌉ draws, the last the rest). Each chain is centred on its own mean, so chains
/// that settle in different places are not caught here (a between-chain check, R̂, would).
pub fn weight_ess(samples: &Samples, chains: usize, i: usize) -> f64 {
    let values: Vec<f64> = samples.w.iter().map(|w| w[i]).collect();
    let per = values.len().div_ceil(chains.max(1)).max(1);
    values.chunks(per).map(effective_sample_size).sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::rng::{Purpose, Stream};

    fn ar1(rho: f64, n: usize, seed: u64) -> Vec<f64> {
        let mut rng = Stream::new(seed, Purpose::Sampler, 0);
        let mut x = 0.0;
        (0..n)
            .map(|_| {
                x = rho * x + (1.0 - rho * rho).sqrt() * rng.normal();
                x
            })
            .collect()
    }

    #[test]
    fn autoregressive_chains_have_their_known_size() {
        // AR(1) with coefficient ρ: τ = (1 + ρ)/(1 − ρ).
        for (rho, seed) in [(0.0, 1), (0.5, 2), (0.9, 3)] {
            let n = 40_000;
            let expected = n as f64 * (1.0 - rho) / (1.0 + rho);
            let ess = effective_sample_size(&ar1(rho, n, seed));
            assert!(
                (ess / expected - 1.0).abs() < 0.15,
                "rho {rho}: {ess} against {expected}"
            );
        }
        assert_eq!(effective_sample_size(&[1.0; 100]), 0.0);
    }

    #[test]
    fn chains_add_their_sizes() {
        let a = ar1(0.5, 2000, 4);
        let b = ar1(0.5, 2000, 5);
        let w: Vec<crate::reward::Weights> = a
            .iter()
            .chain(&b)
            .map(|&x| std::array::from_fn(|i| if i == 0 { x } else { 0.0 }))
            .collect();
        let samples = Samples {
            w,
            params: Vec::new(),
            acceptance: 0.3,
        };
        let two = weight_ess(&samples, 2, 0);
        let sum = effective_sample_size(&a) + effective_sample_size(&b);
        assert!((two - sum).abs() < 1e-9, "{two} {sum}");
    }
}
