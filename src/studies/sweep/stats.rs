//! The statistics of a sweep's aggregates, each one definition:
//!
//! - **percentile** `p` of `n` sorted values: linear interpolation between order statistics at
//!   rank `h = (n - 1) p / 100` (Hyndman & Fan's type 7, numpy's default);
//! - **bootstrap interval** of a statistic: the 2.5th and 97.5th percentiles (as above) of the
//!   statistic over `B` resamples with replacement (the percentile method; Efron & Tibshirani
//!   1993, ch. 13), the resample indices from a ChaCha8 stream seeded by the sweep's seed and
//!   the quantity's name, so the interval is reproducible;
//! - **Wilson score interval** of a share `k / n` at 95 % (`z = 1.959964`): `(p + z^2/2n +- z
//!   sqrt(p(1-p)/n + z^2/4n^2)) / (1 + z^2/n)`, which stays inside [0, 1] and is sound at `k = 0`
//!   or `k = n` (Wilson 1927);
//! - **Spearman's rank correlation**: Pearson's correlation of the ranks, ties given their mean
//!   rank.

use rand::Rng;

/// The 97.5 % quantile of the standard normal distribution.
pub(crate) const Z95: f64 = 1.959_963_984_540_054;

/// Percentile `p` (0..=100) of `sorted` (ascending; `+inf` allowed); `None` when empty.
pub fn percentile(sorted: &[f64], p: f64) -> Option<f64> {
    let n = sorted.len();
    if n == 0 {
        return None;
    }
    let h = (n - 1) as f64 * p / 100.0;
    let (lo, frac) = (h.floor() as usize, h - h.floor());
    let hi = (lo + 1).min(n - 1);
    let (a, b) = (sorted[lo], sorted[hi]);
    Some(if frac == 0.0 || a == b { a } else { a + frac * (b - a) })
}

/// `values` sorted ascending (NaN left out).
pub(crate) fn sorted(values: impl IntoIterator<Item = f64>) -> Vec<f64> {
    let mut v: Vec<f64> = values.into_iter().filter(|x| !x.is_nan()).collect();
    v.sort_by(f64::total_cmp);
    v
}

/// The mean.
pub fn mean(v: &[f64]) -> f64 {
    v.iter().sum::<f64>() / v.len() as f64
}

/// The median.
pub fn median(v: &[f64]) -> f64 {
    percentile(&sorted(v.iter().copied()), 50.0).unwrap_or(f64::NAN)
}

/// The 95 % bootstrap percentile interval of `stat` over `values` with `b` resamples drawn from
/// the stream `(seed, name)`; `None` when `values` is empty.
pub fn bootstrap(values: &[f64], stat: fn(&[f64]) -> f64, b: usize, seed: u64, name: &str) -> Option<(f64, f64)> {
    let n = values.len();
    if n == 0 {
        return None;
    }
    let mut rng = crate::base::rng::stream(seed, &format!("bootstrap:{name}"));
    let mut buf = vec![0.0; n];
    let mut stats = Vec::with_capacity(b);
    for _ in 0..b {
        for x in buf.iter_mut() {
            *x = values[rng.gen_range(0..n)];
        }
        stats.push(stat(&buf));
    }
    let s = sorted(stats);
    Some((percentile(&s, 2.5)?, percentile(&s, 97.5)?))
}

/// The 95 % Wilson score interval of `k` successes in `n` trials; `None` when `n = 0`.
pub(crate) fn wilson(k: usize, n: usize) -> Option<(f64, f64)> {
    if n == 0 {
        return None;
    }
    let (n, p, z2) = (n as f64, k as f64 / n as f64, Z95 * Z95);
    let centre = p + z2 / (2.0 * n);
    let half = Z95 * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    let d = 1.0 + z2 / n;
    Some((((centre - half) / d).max(0.0), ((centre + half) / d).min(1.0)))
}

/// Ranks 1..=n of `v` (ties: the mean of their ranks; `+inf` ranks last).
pub(crate) fn ranks(v: &[f64]) -> Vec<f64> {
    let mut idx: Vec<usize> = (0..v.len()).collect();
    idx.sort_by(|&a, &b| v[a].total_cmp(&v[b]));
    let mut r = vec![0.0; v.len()];
    let mut i = 0;
    while i < idx.len() {
        let mut j = i;
        while j + 1 < idx.len() && v[idx[j + 1]] == v[idx[i]] {
            j += 1;
        }
        let rank = (i + j) as f64 / 2.0 + 1.0;
        for &k in &idx[i..=j] {
            r[k] = rank;
        }
        i = j + 1;
    }
    r
}

/// Spearman's rank correlation of `x` and `y` (equal lengths, no NaN); `None` when either is
/// constant or shorter than 3.
pub(crate) fn spearman(x: &[f64], y: &[f64]) -> Option<f64> {
    if x.len() != y.len() || x.len() < 3 {
        return None;
    }
    let (rx, ry) = (ranks(x), ranks(y));
    let (mx, my) = (mean(&rx), mean(&ry));
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in rx.iter().zip(&ry) {
        sxy += (a - mx) * (b - my);
        sxx += (a - mx) * (a - mx);
        syy += (b - my) * (b - my);
    }
    (sxx > 0.0 && syy > 0.0).then(|| sxy / (sxx * syy).sqrt())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percentiles_type_7() {
        // numpy.percentile([1, 2, 3, 4], [0, 5, 50, 95, 100]) = [1, 1.15, 2.5, 3.85, 4]
        let v = [1.0, 2.0, 3.0, 4.0];
        for (p, want) in [(0.0, 1.0), (5.0, 1.15), (50.0, 2.5), (95.0, 3.85), (100.0, 4.0)] {
            assert!((percentile(&v, p).unwrap() - want).abs() < 1e-12, "{p}");
        }
        assert_eq!(percentile(&[1.0, f64::INFINITY], 100.0), Some(f64::INFINITY));
        assert_eq!(percentile(&[1.0, f64::INFINITY, f64::INFINITY], 75.0), Some(f64::INFINITY));
        assert_eq!(percentile(&[], 50.0), None);
    }

    #[test]
    fn wilson_known_values() {
        // 8 of 10: (0.4902, 0.9433) (Newcombe 1998, Table I, method 3)
        let (lo, hi) = wilson(8, 10).unwrap();
        assert!((lo - 0.4902).abs() < 1e-4 && (hi - 0.9433).abs() < 1e-4, "{lo} {hi}");
        let (lo, hi) = wilson(0, 20).unwrap();
        assert!(lo == 0.0 && (hi - 0.1611).abs() < 1e-4, "{lo} {hi}");
    }

    #[test]
    fn ranks_and_spearman() {
        assert_eq!(ranks(&[10.0, 20.0, 20.0, 5.0]), vec![2.0, 3.5, 3.5, 1.0]);
        let x = [1.0, 2.0, 3.0, 4.0, 5.0];
        assert_eq!(spearman(&x, &[1.0, 4.0, 9.0, 16.0, f64::INFINITY]), Some(1.0));
        assert_eq!(spearman(&x, &[5.0, 4.0, 3.0, 2.0, 1.0]), Some(-1.0));
        assert_eq!(spearman(&x, &[1.0; 5]), None);
    }

    #[test]
    fn bootstrap_of_a_mean_matches_the_normal_interval() {
        // 4000 values spread uniformly in [0, 1): the mean's interval is about
        // mean +- 1.96 sd / sqrt(n) (sd = 1/sqrt(12))
        let v: Vec<f64> = (0..4000).map(|i| ((i * 7919) % 4000) as f64 / 4000.0).collect();
        let (lo, hi) = bootstrap(&v, mean, 2000, 1, "t").unwrap();
        let half = Z95 / 12f64.sqrt() / (4000f64).sqrt();
        let m = mean(&v);
        assert!((lo - (m - half)).abs() < 0.15 * half && (hi - (m + half)).abs() < 0.15 * half, "{lo} {hi} {m} {half}");
        assert_eq!(bootstrap(&v, mean, 2000, 1, "t"), Some((lo, hi)), "reproducible");
    }
}
