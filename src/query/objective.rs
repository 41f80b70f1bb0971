//! The volume-removal objective (eqs. 9, 12, 13), its value and its gradient in ψ.

use crate::reward::{UpdateRule, W_DIM, Weights, dot};

/// min{ E[1 − f_ψ(w)], E[1 − f_−ψ(w)] } over the samples (eq. 9 with the empirical
/// distribution of eq. 12, each expectation estimated as in eq. 13), and its gradient in ψ.
///
/// The first term is the volume an answer "A" removes, the second an answer "B". The paper's
/// mean; the original code's sum differs only by the factor M.
pub fn volume_removal(samples: &[Weights], rule: UpdateRule, psi: &Weights) -> (f64, Weights) {
    let mut removed_a = 0.0;
    let mut removed_b = 0.0;
    let mut grad_a = [0.0; W_DIM];
    let mut grad_b = [0.0; W_DIM];
    for w in samples {
        let y = dot(w, psi);
        let (ra, da) = rule.removed(y);
        let (rb, db) = rule.removed(-y);
        removed_a += ra;
        removed_b += rb;
        if da != 0.0 || db != 0.0 {
            for i in 0..W_DIM {
                grad_a[i] += da * w[i];
                grad_b[i] -= db * w[i];
            }
        }
    }
    let n = samples.len().max(1) as f64;
    if removed_a <= removed_b {
        (removed_a / n, grad_a.map(|g| g / n))
    } else {
        (removed_b / n, grad_b.map(|g| g / n))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn by_hand_and_gradient() {
        let samples = [[0.5, 0.0, 0.0, 0.0, 0.0], [-0.2, 0.1, 0.0, 0.0, 0.0]];
        let psi = [1.0, 0.0, 0.0, 0.0, 0.0];
        // y = 0.5, −0.2. A removes (1 − e^{−0.2}) from sample 2; B removes (1 − e^{−0.5}).
        let (v, _) = volume_removal(&samples, UpdateRule::Hinge, &psi);
        assert!((v - (1.0 - (-0.2f64).exp()) / 2.0).abs() < 1e-15);
        let psi = [0.3, -0.4, 0.2, 0.1, 0.0];
        for rule in [UpdateRule::Hinge, UpdateRule::Logistic] {
            let (_, g) = volume_removal(&samples, rule, &psi);
            for i in 0..W_DIM {
                let h = 1e-6;
                let mut p = psi;
                p[i] += h;
                let mut m = psi;
                m[i] -= h;
                let fd = (volume_removal(&samples, rule, &p).0
                    - volume_removal(&samples, rule, &m).0)
                    / (2.0 * h);
                assert!((g[i] - fd).abs() < 1e-7, "{rule:?} {i}: {} vs {fd}", g[i]);
            }
        }
    }

    #[test]
    fn identical_trajectories_remove_nothing() {
        let samples = [[0.5, 0.2, 0.0, 0.0, 0.0]];
        assert_eq!(
            volume_removal(&samples, UpdateRule::Hinge, &[0.0; 5]).0,
            0.0
        );
    }
}
