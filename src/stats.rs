//! Small statistics helpers.
//!
//! ```
//! use drivepref::stats::{mean_sd, median};
//! assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
//! assert_eq!(mean_sd(&[1.0, 3.0]).0, 2.0);
//! ```

/// The q-quantile (0 ≤ q ≤ 1) by linear interpolation between order statistics; NaN if empty.
pub fn quantile(values: &[f64], q: f64) -> f64 {
    if values.is_empty() {
        return f64::NAN;
    }
    let mut v = values.to_vec();
    v.sort_by(f64::total_cmp);
    let pos = q.clamp(0.0, 1.0) * (v.len() - 1) as f64;
    let (lo, hi) = (pos.floor() as usize, pos.ceil() as usize);
    v[lo] + (v[hi] - v[lo]) * (pos - lo as f64)
}

/// The median.
pub fn median(values: &[f64]) -> f64 {
    quantile(values, 0.5)
}

/// Mean and sample standard deviation; (NaN, NaN) if empty, sd 0 for one value.
pub fn mean_sd(values: &[f64]) -> (f64, f64) {
    if values.is_empty() {
        return (f64::NAN, f64::NAN);
    }
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    if values.len() < 2 {
        return (mean, 0.0);
    }
    let var = values.iter().map(|x| (x - mean).powi(2)).sum::<f64>() / (n - 1.0);
    (mean, var.sqrt())
}

/// Half the width of the two-sided t-based confidence interval for a mean of `n` values with
/// sample sd `sd`: t_{(1+level)/2, n−1} · sd / √n. None with fewer than two values.
pub fn t_half_width(sd: f64, n: usize, level: f64) -> Option<f64> {
    use statrs::distribution::{ContinuousCDF, StudentsT};
    if n < 2 || !(0.0..1.0).contains(&level) {
        return None;
    }
    let t = StudentsT::new(0.0, 1.0, (n - 1) as f64)
        .ok()?
        .inverse_cdf(0.5 + level / 2.0);
    Some(t * sd / (n as f64).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn confidence_intervals_by_hand() {
        // t quantiles from tables: t_{0.975, 9} = 2.262157, t_{0.975, 2} = 4.302653,
        // t_{0.975, 199} = 1.971957.
        let h = t_half_width(2.0, 10, 0.95).expect("defined");
        assert!((h - 2.262157 * 2.0 / 10f64.sqrt()).abs() < 1e-5, "{h}");
        let h = t_half_width(1.0, 3, 0.95).expect("defined");
        assert!((h - 4.302653 / 3f64.sqrt()).abs() < 1e-5, "{h}");
        let h = t_half_width(0.07, 200, 0.95).expect("defined");
        assert!((h - 1.971957 * 0.07 / 200f64.sqrt()).abs() < 1e-6, "{h}");
        // 1, 2, 3: mean 2, sd 1, n 3: 2 ± 4.302653/√3 = 2 ± 2.484138.
        let (mean, sd) = mean_sd(&[1.0, 2.0, 3.0]);
        let h = t_half_width(sd, 3, 0.95).expect("defined");
        let (lo, hi) = (mean - h, mean + h);
        assert!(
            (lo + 0.484138).abs() < 1e-5 && (hi - 4.484138).abs() < 1e-5,
            "{lo} {hi}"
        );
        assert!(t_half_width(1.0, 1, 0.95).is_none());
    }

    #[test]
    fn by_hand() {
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), 2.5);
        assert!((quantile(&[1.0, 2.0, 3.0, 4.0, 5.0], 0.95) - 4.8).abs() < 1e-12);
        let (m, s) = mean_sd(&[2.0, 4.0, 4.0, 4.0, 5.0, 5.0, 7.0, 9.0]);
        assert_eq!(m, 5.0);
        assert!((s - (32.0f64 / 7.0).sqrt()).abs() < 1e-12);
        assert!(median(&[]).is_nan());
    }
}

/// One-way ANOVA of `groups`: (F, degrees of freedom between, within, p-value).
/// None when it is undefined (fewer than two groups, or no within-group freedom).
pub fn one_way_anova(groups: &[Vec<f64>]) -> Option<(f64, usize, usize, f64)> {
    use statrs::distribution::{ContinuousCDF, FisherSnedecor};
    let groups: Vec<&Vec<f64>> = groups.iter().filter(|g| !g.is_empty()).collect();
    let k = groups.len();
    let n: usize = groups.iter().map(|g| g.len()).sum();
    if k < 2 || n <= k {
        return None;
    }
    let grand = groups.iter().flat_map(|g| g.iter()).sum::<f64>() / n as f64;
    let mut between = 0.0;
    let mut within = 0.0;
    for g in &groups {
        let m = g.iter().sum::<f64>() / g.len() as f64;
        between += g.len() as f64 * (m - grand).powi(2);
        within += g.iter().map(|x| (x - m).powi(2)).sum::<f64>();
    }
    let (df1, df2) = (k - 1, n - k);
    let f = if within == 0.0 {
        if between == 0.0 { 0.0 } else { f64::INFINITY }
    } else {
        (between / df1 as f64) / (within / df2 as f64)
    };
    let p = if f.is_infinite() {
        0.0
    } else {
        // The survival function keeps a far tail's magnitude (1 − cdf rounds it to 0).
        FisherSnedecor::new(df1 as f64, df2 as f64)
            .map(|d| d.sf(f))
            .unwrap_or(f64::NAN)
    };
    Some((f, df1, df2, p))
}

/// A paired (dependent-samples) t-test: the statistic, its degrees of freedom and the two-sided
/// p-value, with the mean and sd of the differences.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct PairedTTest {
    pub n: usize,
    pub mean_diff: f64,
    pub sd_diff: f64,
    pub t: f64,
    pub df: usize,
    pub p: f64,
}

/// The paired t-test of `a` against `b` (d = a − b): t = d̄ / (s_d / √n) with n − 1 degrees of
/// freedom, p = 2·P(T > |t|) by Student's t survival function (accurate far in the tail).
/// None with fewer than two pairs or unequal lengths. All differences equal: t = ±∞ (p = 0),
/// or 0 (p = 1) when they are all zero.
pub fn paired_t_test(a: &[f64], b: &[f64]) -> Option<PairedTTest> {
    use statrs::distribution::{ContinuousCDF, StudentsT};
    if a.len() != b.len() || a.len() < 2 {
        return None;
    }
    let d: Vec<f64> = a.iter().zip(b).map(|(x, y)| x - y).collect();
    let (mean_diff, sd_diff) = mean_sd(&d);
    let n = d.len();
    let df = n - 1;
    let t = if sd_diff == 0.0 {
        if mean_diff == 0.0 {
            0.0
        } else {
            mean_diff.signum() * f64::INFINITY
        }
    } else {
        mean_diff / (sd_diff / (n as f64).sqrt())
    };
    let p = if t.is_infinite() {
        0.0
    } else {
        StudentsT::new(0.0, 1.0, df as f64)
            .map(|dist| (2.0 * dist.sf(t.abs())).min(1.0))
            .unwrap_or(f64::NAN)
    };
    Some(PairedTTest {
        n,
        mean_diff,
        sd_diff,
        t,
        df,
        p,
    })
}

#[cfg(test)]
mod ttest_tests {
    use super::*;

    #[test]
    fn paired_t_by_hand() {
        // d = (1, 2, 3): d̄ = 2, s_d = 1, t = 2/(1/√3) = 2√3, df = 2. For 2 degrees of freedom
        // P(|T| > t) = 1 − t/√(2 + t²) = 1 − 2√3/√14.
        let a = [2.0, 4.0, 6.0];
        let b = [1.0, 2.0, 3.0];
        let r = paired_t_test(&a, &b).expect("defined");
        assert_eq!((r.n, r.df), (3, 2));
        assert!((r.mean_diff - 2.0).abs() < 1e-12 && (r.sd_diff - 1.0).abs() < 1e-12);
        assert!((r.t - 2.0 * 3f64.sqrt()).abs() < 1e-12, "{}", r.t);
        let p = 1.0 - 2.0 * 3f64.sqrt() / 14f64.sqrt();
        assert!((r.p - p).abs() < 1e-9, "{} vs {p}", r.p);
        // Swapping the samples flips t, not p.
        let s = paired_t_test(&b, &a).expect("defined");
        assert!((s.t + r.t).abs() < 1e-12 && (s.p - r.p).abs() < 1e-12);
        // df = 1 is Cauchy: d = (1, 3): d̄ = 2, s_d = √2, t = 2; p = 1 − (2/π)·atan 2.
        let r = paired_t_test(&[1.0, 3.0], &[0.0, 0.0]).expect("defined");
        assert!((r.t - 2.0).abs() < 1e-12);
        let p = 1.0 - 2.0 / std::f64::consts::PI * 2f64.atan();
        assert!((r.p - p).abs() < 1e-9, "{} vs {p}", r.p);
        // A far tail keeps its magnitude instead of rounding to 0.
        // d̄ ≈ 0.0134, s_d = 0.02 → t ≈ 30 with 1999 df: p ≈ 1e-160.
        let x: Vec<f64> = (0..2000)
            .map(|i| 0.0134 + 0.01 * ((i % 7) as f64 - 3.0))
            .collect();
        let r = paired_t_test(&x, &vec![0.0; 2000]).expect("defined");
        assert!(r.p > 0.0 && r.p < 1e-100, "{}", r.p);
        assert!(paired_t_test(&[1.0], &[0.0]).is_none());
        assert!(paired_t_test(&[1.0, 2.0], &[0.0]).is_none());
        assert_eq!(
            paired_t_test(&[1.0, 2.0], &[1.0, 2.0]).map(|r| r.p),
            Some(1.0)
        );
    }
}

#[cfg(test)]
mod anova_tests {
    use super::*;

    #[test]
    fn anova_by_hand() {
        // Groups {1,2,3}, {4,5,6}, {7,8,9}: means 2, 5, 8, grand mean 5; SSB = 3·(9+0+9) = 54,
        // SSW = 2+2+2 = 6; F = (54/2)/(6/6) = 27. For df1 = 2 the upper tail of F(2, df2) is
        // (1 + df1·F/df2)^(−df2/2) = (1 + 9)^(−3) = 0.001.
        let g = vec![
            vec![1.0, 2.0, 3.0],
            vec![4.0, 5.0, 6.0],
            vec![7.0, 8.0, 9.0],
        ];
        let (f, d1, d2, p) = one_way_anova(&g).expect("defined");
        assert!((f - 27.0).abs() < 1e-12);
        assert_eq!((d1, d2), (2, 6));
        assert!((p - 0.001).abs() < 1e-9, "{p}");
        assert!(one_way_anova(&[vec![1.0]]).is_none());
        // A far tail keeps its magnitude: 100 ratings per group, means 6, 5, 3, sd ≈ 1.
        let g: Vec<Vec<f64>> = [6.0, 5.0, 3.0]
            .iter()
            .map(|m| (0..100).map(|i| m + ((i % 3) as f64 - 1.0)).collect())
            .collect();
        let (f, _, _, p) = one_way_anova(&g).expect("defined");
        assert!(f > 100.0 && p > 0.0 && p < 1e-30, "F={f} p={p}");
    }
}
