//! The posterior over reward weights w (Sec. III): prior, answers, update rules, sampler, metric.

pub mod alignment;
pub mod answer_model;
pub mod likelihood;
pub mod posterior;
pub mod sampler;
pub mod samples;
pub mod wire;

pub use alignment::alignment;
pub use answer_model::{AnswerModel, Param};
pub use likelihood::UpdateRule;
pub use posterior::{Answer, Comparison, Posterior};
pub use sampler::{AdaptiveMetropolis, SamplerConfig};
pub use samples::Samples;

/// Capacity of w (one weight per feature of the largest world). A world with d < W_DIM features
/// keeps the weights past d at exactly 0.
pub const W_DIM: usize = crate::world::FEATURE_DIM;

/// A weight vector in the paper's feature order (zero-padded past the world's features).
pub type Weights = [f64; W_DIM];

/// w · x.
#[inline]
pub fn dot(a: &Weights, b: &Weights) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] + a[4] * b[4] + a[5] * b[5]
}

/// ‖w‖.
#[inline]
pub fn norm(a: &Weights) -> f64 {
    dot(a, a).sqrt()
}

/// A reward direction drawn from the prior: uniform on the unit sphere of the first `dim`
/// features (the prior is uniform on the ball; a plan depends on w's direction only).
pub fn prior_direction(dim: usize, rng: &mut crate::rng::Stream) -> Weights {
    let w: Weights = std::array::from_fn(|i| if i < dim { rng.normal() } else { 0.0 });
    let n = norm(&w).max(1e-12);
    w.map(|x| x / n)
}
