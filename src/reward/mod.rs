//! The posterior over reward weights w (Sec. III): prior, answers, update rules, sampler, metric.
//!
//! ```
//! use drivepref::reward::{normalized, parse_weights};
//! let w = parse_weights("0, 0, 0, 2, 0").unwrap();
//! assert_eq!(w[..6], [0.0, 0.0, 0.0, 1.0, 0.0, 0.0]);
//! assert!(normalized(&[0.0; 5]).is_err());
//! ```

pub mod alignment;
pub mod answer_model;
pub mod likelihood;
pub mod mixing;
pub mod posterior;
pub mod sampler;
pub mod samples;
pub mod settings;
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
    // Left to right, as with six: a world's padding zeros add exactly 0.
    a[0] * b[0]
        + a[1] * b[1]
        + a[2] * b[2]
        + a[3] * b[3]
        + a[4] * b[4]
        + a[5] * b[5]
        + a[6] * b[6]
        + a[7] * b[7]
        + a[8] * b[8]
        + a[9] * b[9]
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

/// Whether `w` has every sign `signs` requires (+1: ≥ 0, −1: ≤ 0, 0: either).
#[inline]
pub fn allowed_by(signs: &[i8; W_DIM], w: &Weights) -> bool {
    signs
        .iter()
        .zip(w)
        .all(|(&s, &x)| s == 0 || f64::from(s) * x >= 0.0)
}

/// A reward direction drawn from `world`'s prior: [`prior_direction`] in its feature count, each
/// entry of a sign its [`crate::world::World::prior_signs`] forbid flipped (uniform on the part
/// of the sphere the signs allow; the same draws as [`prior_direction`] where none are
/// required). The plausible method's library draws its rewards so.
pub fn prior_direction_of(world: &crate::world::World, rng: &mut crate::rng::Stream) -> Weights {
    // Folding is per entry: where the prior's signs include the undisputed ones (every prior but
    // one `world.prior_signs` gives), this is the draw `undisputed_direction_of` folded again.
    fold_signs(
        &prior_direction(world.feature_count(), rng),
        &world.prior_signs(),
    )
}

/// A reward direction drawn with the signs no driver disputes alone
/// ([`crate::world::WorldModel::weight_signs`], the road world's prior of journal formats 5–6):
/// the fixed references that must not move with a setting of the prior, relative reward's R̄
/// and the personas' ceiling search starts.
pub fn undisputed_direction_of(
    world: &crate::world::World,
    rng: &mut crate::rng::Stream,
) -> Weights {
    fold_signs(
        &prior_direction(world.feature_count(), rng),
        &world.model.weight_signs(),
    )
}

/// `w` with each entry of a sign `signs` forbids flipped (a draw from a symmetric distribution
/// becomes a draw from its part the signs allow).
pub fn fold_signs(w: &Weights, signs: &[i8; W_DIM]) -> Weights {
    std::array::from_fn(|i| {
        if signs[i] != 0 && f64::from(signs[i]) * w[i] < 0.0 {
            -w[i]
        } else {
            w[i]
        }
    })
}

/// Parse `--w-true`-style text: 10 (road world), 6 (road-6) or 5 (paper world) comma-separated
/// numbers, not all zero; normalised. The count is checked against the world when the config is
/// checked.
pub fn parse_weights(s: &str) -> Result<Weights, String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if !(5..=W_DIM).contains(&parts.len()) {
        return Err(format!(
            "expected 10 comma-separated numbers (road boundary, lanes, speed, heading, \
             collision, speed deviation, left lane, right lane, roughness, gap; the first 6 in \
             road-6, the first 5 in the paper world), got {}",
            parts.len()
        ));
    }
    let mut w = Vec::with_capacity(parts.len());
    for p in &parts {
        w.push(
            p.parse::<f64>()
                .ok()
                .filter(|x| x.is_finite())
                .ok_or_else(|| format!("`{p}` is not a number"))?,
        );
    }
    normalized(&w)
}

/// 5 … 10 finite weights, not all zero, scaled to unit norm.
pub fn normalized(w: &[f64]) -> Result<Weights, String> {
    let arr: Weights = wire::from_slice(w).map_err(|_| {
        format!(
            "needs 10 weights (6 in road-6, 5 in the paper world), got {}",
            w.len()
        )
    })?;
    if arr.iter().any(|x| !x.is_finite()) {
        return Err("weights must be finite numbers".into());
    }
    // Scaled by the largest entry first, so that [1e300, 0, 0, 1e300, 0] is not lost to an
    // overflowing norm.
    let largest = arr.iter().fold(0.0f64, |m, x| m.max(x.abs()));
    if largest == 0.0 {
        return Err("weights must not all be zero".into());
    }
    let scaled = arr.map(|x| x / largest);
    let n = norm(&scaled);
    Ok(scaled.map(|x| x / n))
}
