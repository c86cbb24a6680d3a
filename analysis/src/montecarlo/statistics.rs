//! The statistics of a Monte Carlo study: a proportion with its Wilson score interval, the
//! Spearman rank correlation, and histogram bins.

use serde::Serialize;

use crate::ser::ser_f64;

/// z of the two-sided 95 % interval, Φ⁻¹(0.975).
pub const Z95: f64 = 1.959_963_984_540_054;

/// Most bins of a frequency histogram.
pub const MAX_BINS: usize = 60;

/// A proportion `k / n` with its Wilson score 95 % interval (E. B. Wilson, "Probable
/// inference, the law of succession, and statistical inference", JASA 22, 1927): the set of p
/// whose normal-approximation test does not reject k/n, which stays inside [0, 1] and is not
/// empty at k = 0 or k = n.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Proportion {
    pub successes: u64,
    pub trials: u64,
    #[serde(serialize_with = "ser_f64")]
    pub value: f64,
    #[serde(serialize_with = "ser_f64")]
    pub low: f64,
    #[serde(serialize_with = "ser_f64")]
    pub high: f64,
}

impl Proportion {
    /// `k / n` with its interval; `None` for `n = 0`.
    pub fn wilson(k: u64, n: u64) -> Option<Proportion> {
        if n == 0 {
            return None;
        }
        let nf = n as f64;
        let p = k as f64 / nf;
        let z2 = Z95 * Z95;
        let denom = 1.0 + z2 / nf;
        let center = (p + z2 / (2.0 * nf)) / denom;
        let half = Z95 * (p * (1.0 - p) / nf + z2 / (4.0 * nf * nf)).sqrt() / denom;
        Some(Proportion {
            successes: k,
            trials: n,
            value: p,
            low: (center - half).max(0.0),
            high: (center + half).min(1.0),
        })
    }

    /// Half the interval's width.
    pub fn half_width(&self) -> f64 {
        0.5 * (self.high - self.low)
    }

    /// Whether `p` lies in the interval.
    pub fn contains(&self, p: f64) -> bool {
        self.low <= p && p <= self.high
    }
}

/// Ranks 1..n of `x` with ties given their average rank.
pub fn ranks(x: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..x.len()).collect();
    order.sort_by(|&a, &b| x[a].total_cmp(&x[b]));
    let mut r = vec![0.0; x.len()];
    let mut i = 0;
    while i < order.len() {
        let mut j = i;
        while j + 1 < order.len() && x[order[j + 1]] == x[order[i]] {
            j += 1;
        }
        let avg = (i + j) as f64 / 2.0 + 1.0;
        for &k in &order[i..=j] {
            r[k] = avg;
        }
        i = j + 1;
    }
    r
}

/// Pearson correlation of `x` and `y`; `None` for fewer than 3 pairs or a constant one.
pub fn pearson(x: &[f64], y: &[f64]) -> Option<f64> {
    let n = x.len();
    if n < 3 || y.len() != n {
        return None;
    }
    let mx = x.iter().sum::<f64>() / n as f64;
    let my = y.iter().sum::<f64>() / n as f64;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in x.iter().zip(y) {
        let (dx, dy) = (a - mx, b - my);
        sxy += dx * dy;
        sxx += dx * dx;
        syy += dy * dy;
    }
    if sxx <= 0.0 || syy <= 0.0 {
        return None;
    }
    Some((sxy / (sxx * syy).sqrt()).clamp(-1.0, 1.0))
}

/// Spearman's rank correlation (Pearson on average ranks); `None` as [`pearson`].
pub fn spearman(x: &[f64], y: &[f64]) -> Option<f64> {
    pearson(&ranks(x), &ranks(y))
}

/// Bin edges for `values`: about 2 n^⅓ bins (Rice's rule), at most [`MAX_BINS`], the width
/// rounded up to 1, 2 or 5 × 10^k and the edges at multiples of it. Empty for no values.
pub fn bin_edges(values: &[f64]) -> Vec<f64> {
    let finite: Vec<f64> = values.iter().copied().filter(|v| v.is_finite()).collect();
    if finite.is_empty() {
        return Vec::new();
    }
    let lo = finite.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = finite.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let target = ((2.0 * (finite.len() as f64).cbrt()).ceil() as usize).clamp(1, MAX_BINS - 1);
    let span = hi - lo;
    let raw = if span > 0.0 {
        span / target as f64
    } else {
        (lo.abs() * 0.01).max(1e-3)
    };
    let width = nice_up(raw);
    let start = (lo / width).floor() * width;
    let mut n = ((hi - start) / width).floor() as usize + 1;
    n = n.clamp(1, MAX_BINS);
    (0..=n).map(|k| start + k as f64 * width).collect()
}

/// The smallest of 1, 2, 5 × 10^k at least `x` (> 0).
fn nice_up(x: f64) -> f64 {
    let p = 10f64.powf(x.log10().floor());
    for m in [1.0, 2.0, 5.0, 10.0] {
        if m * p >= x * (1.0 - 1e-12) {
            return m * p;
        }
    }
    10.0 * p
}

/// Counts of `values` in the bins of `edges` (the last bin closed on the right).
pub fn bin_counts(edges: &[f64], values: &[f64]) -> Vec<u64> {
    let n = edges.len().saturating_sub(1);
    let mut c = vec![0u64; n];
    if n == 0 {
        return c;
    }
    let width = edges[1] - edges[0];
    for &v in values.iter().filter(|v| v.is_finite()) {
        let k = (((v - edges[0]) / width).floor().max(0.0) as usize).min(n - 1);
        c[k] += 1;
    }
    c
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_interval_matches_the_closed_form() {
        // k = 0 of 10: [0, z²/(n + z²)]
        let p = Proportion::wilson(0, 10).unwrap();
        assert_eq!(p.low, 0.0);
        assert!((p.high - Z95 * Z95 / (10.0 + Z95 * Z95)).abs() < 1e-15);
        // 50 of 100: centre 0.5, half-width z √(1/4n + z²/4n²)/(1 + z²/n) = 0.096168…
        let p = Proportion::wilson(50, 100).unwrap();
        assert!((p.low + p.high - 1.0).abs() < 1e-15);
        assert!(
            (p.half_width() - 0.096_168_469_634_004_4).abs() < 1e-15,
            "{}",
            p.half_width()
        );
        assert!(Proportion::wilson(0, 0).is_none());
        // the interval shrinks as 1/√n
        let a = Proportion::wilson(250, 1000).unwrap().half_width();
        let b = Proportion::wilson(1000, 4000).unwrap().half_width();
        assert!((a / b - 2.0).abs() < 0.01, "{a} {b}");
    }

    #[test]
    fn spearman_of_monotone_and_tied_data() {
        let x = [1.0, 2.0, 3.0, 4.0, 5.0];
        let y: Vec<f64> = x.iter().map(|v: &f64| v.powi(3)).collect();
        assert_eq!(spearman(&x, &y), Some(1.0));
        let z: Vec<f64> = x.iter().map(|v| -v.exp()).collect();
        assert_eq!(spearman(&x, &z), Some(-1.0));
        assert_eq!(ranks(&[3.0, 1.0, 3.0, 2.0]), [3.5, 1.0, 3.5, 2.0]);
        assert_eq!(spearman(&x, &[1.0; 5]), None);
        // a known value: ρ = 1 − 6 Σd²/(n(n² − 1)) without ties, d = (0, 0, 1, −1, 0) → 0.9
        let w = [1.0, 2.0, 4.0, 3.0, 5.0];
        assert!((spearman(&x, &w).unwrap() - 0.9).abs() < 1e-15);
    }

    #[test]
    fn bins_cover_the_values_with_a_bounded_count() {
        let v: Vec<f64> = (0..1000).map(|k| 140.0 + 0.11 * k as f64).collect();
        let e = bin_edges(&v);
        assert!(e.len() - 1 <= MAX_BINS && e.len() >= 2);
        assert!(e[0] <= 140.0 && *e.last().unwrap() >= v[999]);
        let c = bin_counts(&e, &v);
        assert_eq!(c.iter().sum::<u64>(), 1000);
        let w = e[1] - e[0];
        assert!([1.0, 2.0, 5.0, 10.0].contains(&(w / 10f64.powf(w.log10().floor()))));
        assert_eq!(bin_counts(&bin_edges(&[150.0]), &[150.0]), [1]);
        assert!(bin_edges(&[]).is_empty());
    }
}
