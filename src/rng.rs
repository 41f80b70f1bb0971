//! The one random-number generator of drivepref, portable across machines and crate versions.
//!
//! Every random draw goes through [`Stream`]: a xoshiro256++ generator (Blackman & Vigna, 2018,
//! `rand_xoshiro::Xoshiro256PlusPlus`) whose seed is derived from the run's seed, a purpose
//! ([`Purpose`]) and an index (the query number, or the number of answers). So the draws made for
//! query k depend only on `(seed, k)` and the answers before it: a session can be resumed or
//! replayed bit for bit, and the sampler's draws never shift the teacher's.
//!
//! Uniform and Gaussian variates are computed here from raw 64-bit outputs (not by `rand_distr`),
//! so their values cannot change with a dependency upgrade.
//!
//! ```
//! use drivepref::rng::{Purpose, Stream};
//! // A stream is named by (seed, purpose, index): the same name gives the same draws.
//! let (mut a, mut b) = (Stream::new(1, Purpose::Run, 0), Stream::new(1, Purpose::Run, 0));
//! assert_eq!(a.uniform(), b.uniform());
//! ```

use rand::{Rng, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// The name of the generator algorithm, as written in session files.
/// The seed of a run when none is given (`oracle.seed`).
pub const DEFAULT_SEED: u64 = 1;

pub const RNG_ALGORITHM: &str = "xoshiro256++ (seeded by splitmix64 of seed, purpose, index)";

/// What a stream of random numbers is used for; each purpose gets independent draws.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Purpose {
    /// Posterior sampling after `index` answers.
    Sampler = 1,
    /// Synthesis or selection of query number `index`.
    Query = 2,
    /// A simulated teacher's answer to query `index`.
    Teacher = 3,
    /// Once-per-run draws (e.g. the fixed candidate set of the non-synthesis baseline).
    Run = 4,
    /// The Likert phase (perturbations, blinded order).
    Likert = 5,
    /// The robust planner's fixed random starts, and the plan checks.
    Planner = 6,
}

/// One step of splitmix64 (Steele, Lea & Flood, 2014), used to mix seeds.
fn splitmix64(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// A portable random stream; see the module documentation.
#[derive(Clone, Debug)]
pub struct Stream {
    inner: Xoshiro256PlusPlus,
    spare_normal: Option<f64>,
}

impl Stream {
    /// The stream for `(seed, purpose, index)`.
    pub fn new(seed: u64, purpose: Purpose, index: u64) -> Self {
        let mut state = seed;
        let mut bytes = [0u8; 32];
        let mixed = [
            splitmix64(&mut state),
            splitmix64(&mut state) ^ (purpose as u64).wrapping_mul(0xD6E8_FEB8_6659_FD93),
            splitmix64(&mut state) ^ index.wrapping_mul(0xA076_1D64_78BD_642F),
            splitmix64(&mut state),
        ];
        let mut s2 = mixed[0] ^ mixed[1].rotate_left(17) ^ mixed[2].rotate_left(41);
        for (chunk, extra) in bytes.chunks_exact_mut(8).zip(mixed) {
            let word = splitmix64(&mut s2) ^ extra;
            chunk.copy_from_slice(&word.to_le_bytes());
        }
        Stream {
            inner: Xoshiro256PlusPlus::from_seed(bytes),
            spare_normal: None,
        }
    }

    /// A uniform draw in [0, 1) with 53 random bits.
    /// An independent stream for sub-task `index` (a parallel chain), seeded from this one.
    pub fn child(&mut self, index: u64) -> Stream {
        let seed = self.inner.next_u64();
        Stream::new(seed, Purpose::Sampler, index)
    }

    pub fn uniform(&mut self) -> f64 {
        (self.inner.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A uniform draw in [lo, hi).
    pub fn uniform_in(&mut self, lo: f64, hi: f64) -> f64 {
        lo + (hi - lo) * self.uniform()
    }

    /// A uniform index in 0..n (n > 0), by Lemire's multiply-shift (bias below 2⁻³²·n).
    pub fn index(&mut self, n: usize) -> usize {
        debug_assert!(n > 0);
        ((self.inner.next_u64() as u128 * n as u128) >> 64) as usize
    }

    /// A standard normal draw (Marsaglia's polar method).
    pub fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare_normal.take() {
            return z;
        }
        loop {
            let u = 2.0 * self.uniform() - 1.0;
            let v = 2.0 * self.uniform() - 1.0;
            let s = u * u + v * v;
            if s > 0.0 && s < 1.0 {
                let factor = (-2.0 * s.ln() / s).sqrt();
                self.spare_normal = Some(v * factor);
                return u * factor;
            }
        }
    }

    /// True with probability `p`.
    pub fn bernoulli(&mut self, p: f64) -> bool {
        self.uniform() < p
    }

    /// A Fisher–Yates shuffle.
    pub fn shuffle<T>(&mut self, items: &mut [T]) {
        for i in (1..items.len()).rev() {
            let j = self.index(i + 1);
            items.swap(i, j);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn streams_are_reproducible_and_independent() {
        let a: Vec<f64> = (0..4)
            .map(|_| Stream::new(7, Purpose::Query, 3).uniform())
            .collect();
        assert!(a.windows(2).all(|p| p[0] == p[1]));
        let mut x = Stream::new(7, Purpose::Query, 3);
        let mut y = Stream::new(7, Purpose::Query, 4);
        let mut z = Stream::new(7, Purpose::Sampler, 3);
        let (ux, uy, uz) = (x.uniform(), y.uniform(), z.uniform());
        assert!(ux != uy && ux != uz && uy != uz);
    }

    /// The first output of the (seed 1, Sampler, 0) stream on the machine it was written on.
    const PINNED_FIRST_DRAW: u64 = 0x7aed_e975_42ba_50ee;

    #[test]
    fn pinned_first_draws() {
        // Pins the generator: if this changes, old sessions no longer replay.
        let first = Stream::new(1, Purpose::Sampler, 0).inner.next_u64();
        assert_eq!(first, PINNED_FIRST_DRAW);
    }

    #[test]
    fn normal_moments() {
        let mut s = Stream::new(3, Purpose::Run, 0);
        let n = 200_000;
        let xs: Vec<f64> = (0..n).map(|_| s.normal()).collect();
        let mean = xs.iter().sum::<f64>() / n as f64;
        let var = xs.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / n as f64;
        assert!(mean.abs() < 0.01, "mean {mean}");
        assert!((var - 1.0).abs() < 0.02, "var {var}");
    }
}
