//! The uniform numbers of a Monte Carlo study: `u(seed, index, dimension)` in (0, 1), a pure
//! function of its three arguments (no sequential state), so any range of sample indices —
//! a shard of a study — gives bit for bit the numbers the whole study gives there.
//!
//! * [`Sampler::Random`]: a counter-based generator — the three arguments mixed by the
//!   SplitMix64 finalizer (Steele, Lea & Flood, "Fast splittable pseudorandom number
//!   generators", OOPSLA 2014), the top 53 bits as the number.
//! * [`Sampler::Sobol`]: the Sobol' sequence with the Joe–Kuo direction numbers
//!   ([`super::joe_kuo`]), 32 bits per coordinate (indices below 2³²), randomized by Owen's
//!   nested uniform scrambling (A. B. Owen, "Randomly permuted (t,m,s)-nets and
//!   (t,s)-sequences", 1995): digit k of a coordinate is flipped by a random bit drawn from a
//!   hash of (seed, dimension, k, the k leading digits). The 21 digits below the 32 computed
//!   ones, which a full Owen scramble makes independent and uniform, are filled from a hash of
//!   (seed, dimension, the 32 digits). Scrambling keeps the net property: the first 2^m points
//!   of a dimension lie one in each interval [j/2^m, (j+1)/2^m), and the estimate is unbiased.
//!   The `sobol_burley` crate has this design but only f32 output (24 bits) and at most 2¹⁶
//!   points, too coarse for tails and large studies, hence this implementation.
//!
//! Every number is `(k + ½)/2⁵³` for an integer k < 2⁵³: never 0 or 1, so every inverse CDF is
//! finite.

use serde::Serialize;

use super::joe_kuo::DIRECTION_NUMBERS;

/// Dimensions the Sobol' sequence has (the van der Corput dimension plus the Joe–Kuo table).
pub const SOBOL_DIMENSIONS: usize = DIRECTION_NUMBERS.len() + 1;
/// Sobol' indices are below this (32 digits per coordinate).
pub const SOBOL_MAX_INDEX: u64 = 1 << 32;

/// How the uniform numbers of a study are drawn (module docs).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Default)]
#[serde(rename_all = "lowercase")]
pub enum Sampler {
    /// Counter-based pseudo-random numbers.
    #[default]
    Random,
    /// Owen-scrambled Sobol' points.
    Sobol,
}

impl Sampler {
    /// `random` or `sobol`.
    pub fn word(self) -> &'static str {
        match self {
            Sampler::Random => "random",
            Sampler::Sobol => "sobol",
        }
    }

    /// The sampler a word names (`random`, `sobol`).
    pub fn from_word(word: &str) -> Option<Sampler> {
        match word {
            "random" => Some(Sampler::Random),
            "sobol" => Some(Sampler::Sobol),
            _ => None,
        }
    }
}

/// The SplitMix64 finalizer: a bijection of u64 with full avalanche.
pub fn mix(mut z: u64) -> u64 {
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

const GAMMA: u64 = 0x9e37_79b9_7f4a_7c15;

/// A hash of `(a, b, c)` (each chained through [`mix`]).
fn hash3(a: u64, b: u64, c: u64) -> u64 {
    let h = mix(a.wrapping_add(GAMMA));
    let h = mix(h ^ b.wrapping_add(GAMMA.wrapping_mul(2)));
    mix(h ^ c.wrapping_add(GAMMA.wrapping_mul(3)))
}

/// `(k + ½)/2⁵³` from the top 53 bits of `bits`.
fn unit(bits: u64) -> f64 {
    ((bits >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
}

/// The counter-based pseudo-random number of `(seed, index, dimension)`.
pub fn random(seed: u64, index: u64, dimension: usize) -> f64 {
    unit(hash3(seed, index, dimension as u64))
}

/// The 32 direction numbers `v_k` (bit 31 − k set for the first) of Sobol' dimension `d`.
fn directions(d: usize) -> [u32; 32] {
    let mut v = [0u32; 32];
    if d == 0 {
        for (k, vk) in v.iter_mut().enumerate() {
            *vk = 1 << (31 - k);
        }
        return v;
    }
    let (s, a, m) = DIRECTION_NUMBERS[d - 1];
    let s = s as usize;
    for i in 0..s.min(32) {
        v[i] = m[i] << (31 - i);
    }
    for i in s..32 {
        v[i] = v[i - s] ^ (v[i - s] >> s);
        for k in 1..s {
            v[i] ^= ((a >> (s - 1 - k)) & 1) * v[i - k];
        }
    }
    v
}

/// The direction numbers of every Sobol' dimension, computed once.
fn table() -> &'static [[u32; 32]; SOBOL_DIMENSIONS] {
    static TABLE: std::sync::OnceLock<[[u32; 32]; SOBOL_DIMENSIONS]> = std::sync::OnceLock::new();
    TABLE.get_or_init(|| std::array::from_fn(directions))
}

/// The unscrambled Sobol' coordinate of `index` (< 2³²) in dimension `d`, as 32 digits.
pub fn sobol_bits(index: u64, d: usize) -> u32 {
    let v = &table()[d];
    let mut x = 0u32;
    let mut i = index as u32;
    let mut k = 0;
    while i != 0 {
        if i & 1 == 1 {
            x ^= v[k];
        }
        i >>= 1;
        k += 1;
    }
    x
}

/// Owen's nested uniform scramble of the 32 digits `x` for `(seed, d)` (module docs).
pub fn owen_scramble(x: u32, seed: u64, d: usize) -> u32 {
    let base = hash3(seed, d as u64, 0x005c_0b01);
    let mut out = x;
    for k in 0..32u32 {
        // the k leading digits of the original point, tagged by k
        let prefix = if k == 0 { 0 } else { u64::from(x >> (32 - k)) };
        let flip = (mix(base ^ (prefix << 6 | u64::from(k))) >> 63) as u32;
        out ^= flip << (31 - k);
    }
    out
}

/// The scrambled Sobol' number of `(seed, index, dimension)` (module docs); `index` < 2³²,
/// `dimension` < [`SOBOL_DIMENSIONS`].
pub fn sobol(seed: u64, index: u64, dimension: usize) -> f64 {
    let x = sobol_bits(index, dimension);
    let high = owen_scramble(x, seed, dimension);
    let low = hash3(seed ^ 0x0123_4567, dimension as u64, u64::from(x)) >> 43; // 21 digits
    let k = (u64::from(high) << 21) | low;
    (k as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
}

/// The number of `sampler` at `(seed, index, dimension)`.
pub fn uniform(sampler: Sampler, seed: u64, index: u64, dimension: usize) -> f64 {
    match sampler {
        Sampler::Random => random(seed, index, dimension),
        Sampler::Sobol => sobol(seed, index, dimension),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_first_points_are_the_published_ones() {
        // dimension 1 (van der Corput) and 2 (s = 1, a = 0, m = 1) in index order
        let f = |i, d| f64::from(sobol_bits(i, d)) / 2f64.powi(32);
        assert_eq!(
            (0..4).map(|i| f(i, 0)).collect::<Vec<_>>(),
            [0.0, 0.5, 0.25, 0.75]
        );
        assert_eq!(
            (0..4).map(|i| f(i, 1)).collect::<Vec<_>>(),
            [0.0, 0.5, 0.75, 0.25]
        );
        // dimension 3 (s = 2, a = 1, m = 1, 3): v_1 = 0.5, v_2 = 0.75, then
        // v_3 = v_1 ^ (v_1 >> 2) ^ v_2 = 0.1000 ^ 0.0010 ^ 0.1100 (binary) = 0.375
        assert_eq!([f(1, 2), f(2, 2), f(4, 2)], [0.5, 0.75, 0.375]);
    }

    /// Every dimension's first 2^m points, scrambled or not, lie one in each interval of width
    /// 2^-m, and dimensions 1–2 form a (0, m, 2)-net.
    #[test]
    fn scrambled_points_keep_the_net_property() {
        let m = 10;
        let n = 1u64 << m;
        for d in 0..SOBOL_DIMENSIONS {
            for seed in [None, Some(7u64)] {
                let mut seen = vec![false; n as usize];
                for i in 0..n {
                    let x = match seed {
                        None => sobol_bits(i, d),
                        Some(s) => owen_scramble(sobol_bits(i, d), s, d),
                    };
                    let j = (x >> (32 - m)) as usize;
                    assert!(!seen[j], "dimension {d}, seed {seed:?}: interval {j} twice");
                    seen[j] = true;
                }
            }
        }
        for split in 0..=m {
            let mut seen = std::collections::HashSet::new();
            for i in 0..n {
                let x = u64::from(owen_scramble(sobol_bits(i, 0), 3, 0)) >> (32 - split);
                let y = u64::from(owen_scramble(sobol_bits(i, 1), 3, 1)) >> (32 - (m - split));
                assert!(seen.insert((x, y)), "elementary box twice at split {split}");
            }
        }
    }

    #[test]
    fn numbers_are_pure_functions_inside_the_open_interval() {
        for s in [Sampler::Random, Sampler::Sobol] {
            for i in [0u64, 1, 17, 1 << 31] {
                for d in [0usize, 5, 63] {
                    let u = uniform(s, 42, i, d);
                    assert!(u > 0.0 && u < 1.0);
                    assert_eq!(u.to_bits(), uniform(s, 42, i, d).to_bits());
                }
            }
            assert_ne!(uniform(s, 1, 3, 0), uniform(s, 2, 3, 0), "the seed matters");
        }
        assert_eq!(Sampler::from_word("sobol"), Some(Sampler::Sobol));
        assert_eq!(Sampler::from_word("halton"), None);
    }
}
