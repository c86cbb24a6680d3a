//! The standard normal distribution (CDF, survival function, quantile) and the inverse-CDF
//! transform of every scatter distribution, truncation included ([`Transform`]).
//!
//! Φ(x) = ½ erfc(−x/√2) with `erfc` from `libm` (the FreeBSD/musl implementation, error below
//! 1 ulp), so Φ is accurate relative to its value deep into the lower tail and the survival
//! function Q(x) = ½ erfc(x/√2) into the upper one.
//!
//! The quantile Φ⁻¹(p) is P. J. Acklam's rational approximation (relative error 1.15e-9) refined
//! by one step of Halley's method on Φ(x) − p (the error is cubed: ≈ 1e-16 relative). For
//! p > ½ it is −Φ⁻¹(1 − p), where 1 − p is exact (Sterbenz), so the two tails are computed
//! alike.

use squeal_input::scatter::{Distribution, ScatterEntry};

/// √(2π).
const SQRT_2PI: f64 = 2.506_628_274_631_000_7;

/// Φ(x), the standard normal CDF.
pub fn normal_cdf(x: f64) -> f64 {
    0.5 * libm::erfc(-x / std::f64::consts::SQRT_2)
}

/// Q(x) = 1 − Φ(x), the standard normal survival function (accurate for large x).
pub fn normal_sf(x: f64) -> f64 {
    0.5 * libm::erfc(x / std::f64::consts::SQRT_2)
}

/// φ(x), the standard normal density.
pub fn normal_pdf(x: f64) -> f64 {
    (-0.5 * x * x).exp() / SQRT_2PI
}

/// Φ⁻¹(p) for p in (0, 1) (module docs); −∞ at 0, +∞ at 1, NaN outside [0, 1].
pub fn normal_quantile(p: f64) -> f64 {
    if p.is_nan() || !(0.0..=1.0).contains(&p) {
        return f64::NAN;
    }
    if p == 0.0 {
        return f64::NEG_INFINITY;
    }
    if p == 1.0 {
        return f64::INFINITY;
    }
    if p > 0.5 {
        return -lower_quantile(1.0 - p);
    }
    lower_quantile(p)
}

/// Φ⁻¹(p) for p in (0, ½].
fn lower_quantile(p: f64) -> f64 {
    // Acklam's coefficients.
    const A: [f64; 6] = [
        -3.969_683_028_665_376e1,
        2.209_460_984_245_205e2,
        -2.759_285_104_469_687e2,
        1.383_577_518_672_69e2,
        -3.066_479_806_614_716e1,
        2.506_628_277_459_239,
    ];
    const B: [f64; 5] = [
        -5.447_609_879_822_406e1,
        1.615_858_368_580_409e2,
        -1.556_989_798_598_866e2,
        6.680_131_188_771_972e1,
        -1.328_068_155_288_572e1,
    ];
    const C: [f64; 6] = [
        -7.784_894_002_430_293e-3,
        -3.223_964_580_411_365e-1,
        -2.400_758_277_161_838,
        -2.549_732_539_343_734,
        4.374_664_141_464_968,
        2.938_163_982_698_783,
    ];
    const D: [f64; 4] = [
        7.784_695_709_041_462e-3,
        3.224_671_290_700_398e-1,
        2.445_134_137_142_996,
        3.754_408_661_907_416,
    ];
    const P_LOW: f64 = 0.02425;
    let x = if p < P_LOW {
        let q = (-2.0 * p.ln()).sqrt();
        (((((C[0] * q + C[1]) * q + C[2]) * q + C[3]) * q + C[4]) * q + C[5])
            / ((((D[0] * q + D[1]) * q + D[2]) * q + D[3]) * q + 1.0)
    } else {
        let q = p - 0.5;
        let r = q * q;
        (((((A[0] * r + A[1]) * r + A[2]) * r + A[3]) * r + A[4]) * r + A[5]) * q
            / (((((B[0] * r + B[1]) * r + B[2]) * r + B[3]) * r + B[4]) * r + 1.0)
    };
    // One Halley step on Φ(x) − p: u = (Φ(x) − p)/φ(x), x ← x − u/(1 + x u/2).
    let e = normal_cdf(x) - p;
    let u = e * SQRT_2PI * (0.5 * x * x).exp();
    let refined = x - u / (1.0 + 0.5 * x * u);
    if refined.is_finite() {
        refined
    } else {
        x
    }
}

/// Smallest probability a truncation interval may keep: below it the conditional
/// distribution's quantiles are not computed to double precision.
pub const MIN_TRUNCATED_MASS: f64 = 1e-12;

/// The inverse CDF of one scatter entry: `u` in (0, 1) → the parameter value.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Transform {
    /// `a + u (b − a)`.
    Uniform { a: f64, b: f64 },
    /// `mean + sd · z`, z the standard normal truncated to [α, β]; `log` applies `exp` to the
    /// result (a lognormal: ln x normal with mean ln(median)).
    Normal {
        mean: f64,
        sd: f64,
        alpha: f64,
        beta: f64,
        /// Φ(α), Φ(β) (lower side) or Q(α), Q(β) (upper side, α > 0).
        fa: f64,
        fb: f64,
        upper: bool,
        log: bool,
        /// The bounds of the value (the truncation interval; rounding is kept inside it).
        lo: f64,
        hi: f64,
    },
}

impl Transform {
    /// The transform of `e`; `Err` with the reason when its truncation interval keeps less than
    /// [`MIN_TRUNCATED_MASS`] of the distribution.
    pub fn of(e: &ScatterEntry) -> Result<Transform, String> {
        let (mean, sd, log, lo, hi) = match e.distribution {
            Distribution::Uniform { min, max } => return Ok(Transform::Uniform { a: min, b: max }),
            Distribution::Normal { mean, sd } => (mean, sd, false, e.min, e.max),
            Distribution::LogNormal { median, sigma_log } => {
                (median.ln(), sigma_log, true, e.min, e.max)
            }
        };
        // in the normal variable: ln of the bounds of a lognormal (a bound ≤ 0 is none)
        let to_normal = |x: f64| {
            if !log {
                x
            } else if x <= 0.0 {
                f64::NEG_INFINITY
            } else {
                x.ln()
            }
        };
        let alpha = (to_normal(lo) - mean) / sd;
        let beta = (to_normal(hi) - mean) / sd;
        let upper = alpha > 0.0;
        let (fa, fb) = if upper {
            (normal_sf(alpha), normal_sf(beta))
        } else {
            (normal_cdf(alpha), normal_cdf(beta))
        };
        let mass = (fb - fa).abs();
        if mass.is_nan() || mass < MIN_TRUNCATED_MASS {
            return Err(format!(
                "the bounds [{lo}, {hi}] keep a probability of {mass:.3e} of the {} distribution (less than {MIN_TRUNCATED_MASS:e}): the bounds lie too far in its tail",
                e.kind
            ));
        }
        Ok(Transform::Normal {
            mean,
            sd,
            alpha,
            beta,
            fa,
            fb,
            upper,
            log,
            lo: if log { lo.max(0.0) } else { lo },
            hi,
        })
    }

    /// The value at probability `u` in (0, 1).
    pub fn value(&self, u: f64) -> f64 {
        match *self {
            Transform::Uniform { a, b } => (a + u * (b - a)).clamp(a, b),
            Transform::Normal {
                mean,
                sd,
                alpha,
                beta,
                fa,
                fb,
                upper,
                log,
                lo,
                hi,
            } => {
                let z = if alpha == f64::NEG_INFINITY && beta == f64::INFINITY {
                    normal_quantile(u)
                } else if upper {
                    // Q(z) = Q(α) − u (Q(α) − Q(β)), in the upper tail where Q is accurate
                    -normal_quantile(fa - u * (fa - fb))
                } else {
                    normal_quantile(fa + u * (fb - fa))
                };
                let x = mean + sd * z.clamp(alpha, beta);
                let x = if log { x.exp() } else { x };
                // the exact value lies in [lo, hi]; keep its rounding there
                x.clamp(lo, hi)
            }
        }
    }

    /// The CDF of the (truncated) distribution at `x` (for tests and checks).
    pub fn cdf(&self, x: f64) -> f64 {
        match *self {
            Transform::Uniform { a, b } => ((x - a) / (b - a)).clamp(0.0, 1.0),
            Transform::Normal {
                mean,
                sd,
                fa,
                fb,
                upper,
                log,
                ..
            } => {
                let y = if log {
                    if x <= 0.0 {
                        return 0.0;
                    }
                    x.ln()
                } else {
                    x
                };
                let z = (y - mean) / sd;
                let f = if upper {
                    (fa - normal_sf(z)) / (fa - fb)
                } else {
                    (normal_cdf(z) - fa) / (fb - fa)
                };
                f.clamp(0.0, 1.0)
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use squeal_input::scatter::ScatterEntry;

    fn rel(a: f64, b: f64) -> f64 {
        ((a - b) / b).abs()
    }

    #[test]
    fn normal_quantile_known_values_and_round_trip() {
        // Φ⁻¹ to 16 digits (tables of the normal distribution)
        for (p, x) in [
            (0.975, 1.959_963_984_540_054),
            (0.025, -1.959_963_984_540_054),
            (0.95, 1.644_853_626_951_472_2),
            (0.9, 1.281_551_565_544_600_5),
            (0.001, -3.090_232_306_167_813_5),
            (1e-10, -6.361_340_902_404_056),
            (0.841_344_746_068_542_9, 1.0),
        ] {
            assert!(
                rel(normal_quantile(p), x) < 2e-15,
                "Φ⁻¹({p}) = {} vs {x}",
                normal_quantile(p)
            );
        }
        assert_eq!(normal_quantile(0.5), 0.0);
        assert_eq!(normal_quantile(0.0), f64::NEG_INFINITY);
        assert!(normal_quantile(1.5).is_nan());
        // Φ(Φ⁻¹(p)) = p relative to p: x to a few ε relative gives Φ(x) to ≈ x²·ε relative
        // (d ln Φ / d ln x = x φ(x)/Φ(x) ≈ x² in the lower tail)
        for k in 1..300 {
            let p = 10f64.powf(-(k as f64));
            let x = normal_quantile(p);
            let tol = 4.0 * f64::EPSILON * (1.0 + x * x);
            assert!(
                rel(normal_cdf(x), p) < tol,
                "p = {p}: {}",
                rel(normal_cdf(x), p)
            );
        }
        for k in 1..1000 {
            let p = k as f64 / 1000.0;
            let x = normal_quantile(p);
            assert!(
                (normal_cdf(x) - p).abs() < 2e-16 * p.max(1.0 - p) + 1e-17,
                "p = {p}"
            );
            // symmetric (1 − p is itself rounded: a few ε)
            assert!(
                (x + normal_quantile(1.0 - p)).abs() <= 8.0 * f64::EPSILON * x.abs().max(1.0),
                "at {p}"
            );
        }
    }

    fn entry(distribution: Distribution, min: f64, max: f64) -> ScatterEntry {
        ScatterEntry {
            key: "x".into(),
            targets: vec!["x".into()],
            line: 1,
            kind: "normal",
            distribution,
            min,
            max,
        }
    }

    /// Each inverse CDF against its closed-form CDF: F(F⁻¹(u)) = u.
    #[test]
    fn inverse_cdfs_invert_the_closed_forms() {
        let inf = f64::INFINITY;
        let us: Vec<f64> = (1..200)
            .map(|k| k as f64 / 200.0)
            .chain([1e-12, 1.0 - 1e-12])
            .collect();
        let cases = [
            entry(
                Distribution::Normal {
                    mean: 0.4,
                    sd: 0.05,
                },
                -inf,
                inf,
            ),
            entry(
                Distribution::Normal {
                    mean: 0.4,
                    sd: 0.05,
                },
                0.3,
                0.45,
            ),
            // upper-tail truncation (α = 4): Q is used
            entry(Distribution::Normal { mean: 0.0, sd: 1.0 }, 4.0, 6.0),
            entry(
                Distribution::Uniform {
                    min: -2.0,
                    max: 3.0,
                },
                -2.0,
                3.0,
            ),
            entry(
                Distribution::LogNormal {
                    median: 2e5,
                    sigma_log: 0.1,
                },
                -inf,
                inf,
            ),
            entry(
                Distribution::LogNormal {
                    median: 2e5,
                    sigma_log: 0.1,
                },
                1.9e5,
                2.3e5,
            ),
        ];
        for e in &cases {
            let t = Transform::of(e).unwrap();
            for &u in &us {
                let x = t.value(u);
                assert!(x >= e.min && x <= e.max, "{e:?}: {x}");
                let f = t.cdf(x);
                // relative to u in the tails, plus the rounding of x itself (ε|x|·F'(x))
                let tol = 1e-12 * u.min(1.0 - u) + 1e-14;
                assert!((f - u).abs() < tol, "{e:?}: F({x}) = {f} vs {u}");
            }
        }
        // closed forms: the uniform's quantile; the lognormal's median and its quartiles
        let t = Transform::of(&cases[3]).unwrap();
        assert_eq!(t.value(0.25), -0.75);
        let t = Transform::of(&cases[4]).unwrap();
        assert!(rel(t.value(0.5), 2e5) < 1e-15);
        assert!(
            rel(
                t.value(0.75),
                2e5 * (0.1 * 0.674_489_750_196_081_7f64).exp()
            ) < 1e-14
        );
        // a truncation far in the tail keeps too little probability
        let far = entry(Distribution::Normal { mean: 0.0, sd: 1.0 }, 9.0, 10.0);
        assert!(Transform::of(&far).unwrap_err().contains("probability of"));
    }
}
