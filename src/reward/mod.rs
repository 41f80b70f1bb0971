//! The posterior over reward weights w (Sec. III): prior, answers, update rules, sampler, metric.

pub mod alignment;
pub mod answer_model;
pub mod likelihood;
pub mod posterior;
pub mod sampler;
pub mod samples;

pub use alignment::alignment;
pub use answer_model::{AnswerModel, Param};
pub use likelihood::UpdateRule;
pub use posterior::{Answer, Comparison, Posterior};
pub use sampler::{AdaptiveMetropolis, SamplerConfig};
pub use samples::Samples;

/// Dimension of w (one weight per feature).
pub const W_DIM: usize = crate::world::FEATURE_DIM;

/// A weight vector in the paper's feature order.
pub type Weights = [f64; W_DIM];

/// w · x.
#[inline]
pub fn dot(a: &Weights, b: &Weights) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2] + a[3] * b[3] + a[4] * b[4]
}

/// ‖w‖.
#[inline]
pub fn norm(a: &Weights) -> f64 {
    dot(a, a).sqrt()
}
