//! The paper's convergence metric m (eq. 18).

use super::{Weights, dot, norm};

/// m = E[ w·w_true / (‖w‖‖w_true‖) ] over the samples, skipping samples with ‖w‖ ≤ 1e-10
/// (as the original code does). Returns 0 when no sample qualifies.
pub fn alignment(samples: &[Weights], w_true: &Weights) -> f64 {
    let nt = norm(w_true);
    if nt <= 0.0 {
        return 0.0;
    }
    let (sum, n) = samples
        .iter()
        .filter_map(|w| {
            let nw = norm(w);
            (nw > 1e-10).then(|| dot(w, w_true) / (nw * nt))
        })
        .fold((0.0, 0usize), |(s, n), c| (s + c, n + 1));
    if n == 0 { 0.0 } else { sum / n as f64 }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn by_hand() {
        let t = [0.0, 0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let s = [
            [0.0, 0.0, 0.0, 0.5, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.3, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.0; crate::reward::W_DIM],
            [0.0, 0.0, 0.0, -0.1, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 0.3, 0.3, 0.0, 0.0, 0.0, 0.0, 0.0],
        ];
        // cosines 1, 0, (skipped), −1, 1/√2.
        let expected = (1.0 + 0.0 - 1.0 + 0.5f64.sqrt()) / 4.0;
        assert!((alignment(&s, &t) - expected).abs() < 1e-15);
    }
}
