//! Elementary functions of dual numbers for the generated force code.
//!
//! The nonlinear right-hand side of the squeal models evaluates a handful of transcendental
//! functions per call: `tanh` for each regularized Coulomb term and contact sliding direction
//! (docs/conventions.md, "Two regimes": `sgn(v) ≈ tanh(v/ε)`), and `sin`/`atan` in the tire–runway magic formula (paper
//! Eq. 19). The values come from the standard library (the system libm, which selects FMA code
//! at run time where the CPU has it — measured faster in the force code than inline polynomial
//! versions compiled for baseline x86-64). The derivatives come from closed forms:
//!
//! For a dual number `u = x + ε` of num-dual with `f_k = f^{(k)}(x)`,
//! `f(x + ε) = f_0 + f_1 ε + f_2 ε²/2 + f_3 ε³/6`, which is exact for any dual type of derivative
//! order `NDERIV ≤ 3` (`ε^k = 0` for `k > NDERIV`). For `f64` (`NDERIV = 0`) only `f_0` is
//! computed; a type of higher order falls back to num-dual's own method. This replaces
//! num-dual's `tanh` of a dual number — a `sinh`, a `cosh` and a division, and NaN derivatives
//! once `cosh` overflows (|x| ≳ 710) — by one `tanh` and three multiplications.

use num_dual::DualNum;

/// `f(u)` for a dual number `u = x + ε` from the value and derivatives of `f` at `x`
/// (Taylor expansion in the infinitesimal part; see the [module documentation](self)).
/// `derivs(x, f0)` returns `(f1, f2, f3)`; only the orders the type carries are used.
#[inline(always)]
fn lift<D, F>(u: D, f0: f64, derivs: F) -> D
where
    D: DualNum<Primitive = f64> + Copy,
    F: FnOnce() -> (f64, f64, f64),
{
    if D::NDERIV == 0 {
        return D::from(f0);
    }
    let x = u.re();
    let e = u - D::from(x);
    let (f1, f2, f3) = derivs();
    let mut r = D::from(f0) + e * f1;
    if D::NDERIV >= 2 {
        let e2 = e * e;
        r += e2 * (0.5 * f2);
        if D::NDERIV >= 3 {
            r += e2 * e * (f3 / 6.0);
        }
    }
    r
}

/// `tanh u` of a dual number (saturated to ±1 for |u| > 20): tanh' = 1 − t², tanh'' = −2t(1 − t²), tanh''' = (6t² − 2)(1 − t²).
#[inline]
pub fn tanh_d<D: DualNum<Primitive = f64> + Copy>(u: D) -> D {
    if D::NDERIV > 3 {
        return u.tanh();
    }
    let x = u.re();
    // |x| > 20: tanh = ±1 to f64 precision, derivative 4e^{−2|x|} < 2e−17 (dropped); no libm call
    if x > 20.0 {
        return D::from(1.0);
    }
    if x < -20.0 {
        return D::from(-1.0);
    }
    let t = x.tanh();
    lift(u, t, || {
        let s = 1.0 - t * t;
        (s, -2.0 * t * s, (6.0 * t * t - 2.0) * s)
    })
}

/// `atan u` of a dual number: atan' = 1/(1 + x²), atan'' = −2x/(1 + x²)²,
/// atan''' = (6x² − 2)/(1 + x²)³.
#[inline]
pub fn atan_d<D: DualNum<Primitive = f64> + Copy>(u: D) -> D {
    if D::NDERIV > 3 {
        return u.atan();
    }
    let x = u.re();
    lift(u, x.atan(), || {
        let w = 1.0 / (1.0 + x * x);
        (w, -2.0 * x * w * w, (6.0 * x * x - 2.0) * w * w * w)
    })
}

/// `sin u` of a dual number: sin' = cos, sin'' = −sin, sin''' = −cos.
#[inline]
pub fn sin_d<D: DualNum<Primitive = f64> + Copy>(u: D) -> D {
    if D::NDERIV > 3 {
        return u.sin();
    }
    if D::NDERIV == 0 {
        return D::from(u.re().sin());
    }
    let (s, c) = u.re().sin_cos();
    lift(u, s, || (c, -s, -c))
}

/// `cos u` of a dual number: cos' = −sin, cos'' = −cos, cos''' = sin.
#[inline]
pub fn cos_d<D: DualNum<Primitive = f64> + Copy>(u: D) -> D {
    if D::NDERIV > 3 {
        return u.cos();
    }
    if D::NDERIV == 0 {
        return D::from(u.re().cos());
    }
    let (s, c) = u.re().sin_cos();
    lift(u, c, || (-s, -c, s))
}

/// `exp u` of a dual number: every derivative is `e^x`.
#[inline]
pub fn exp_d<D: DualNum<Primitive = f64> + Copy>(u: D) -> D {
    if D::NDERIV > 3 {
        return u.exp();
    }
    let e = u.re().exp();
    lift(u, e, || (e, e, e))
}

/// `a^e` for `a ≥ 0`. Where `4e` is an integer of magnitude ≤ 64 (the turbulent loss's 1.75 and
/// its derivatives' 0.75, −0.25, −1.25; every half-integer) it is `a^⌊e⌋` by repeated
/// multiplication times `√a`, `a^¼ = √√a` or both — two correctly rounded square roots and a
/// few products, a few units in the last place from `powf` and several times cheaper; any other
/// `e` goes through `powf`. The exponent is a constant of the model text, so after inlining the
/// choice is made at compile time.
#[inline(always)]
fn abs_pow(a: f64, e: f64) -> f64 {
    let k4 = 4.0 * e;
    if k4 != k4.round() || k4.abs() > 64.0 {
        return a.powf(e);
    }
    let k4 = k4 as i32;
    let (q, rem) = (k4.div_euclid(4), k4.rem_euclid(4));
    let whole = a.powi(q);
    match rem {
        0 => whole,
        1 => whole * a.sqrt().sqrt(),
        2 => whole * a.sqrt(),
        _ => {
            let s = a.sqrt();
            whole * (s * s.sqrt())
        }
    }
}

/// The signed power `sgn(u)·|u|^p` of a dual number (`p > 1`: e.g. the turbulent line loss
/// `Δp ∝ V^1.75` with its sign). First derivative `p|x|^(p−1)`, exactly 0 at `x = 0`; second
/// `p(p−1)·sgn(x)|x|^(p−2)` and third `p(p−1)(p−2)|x|^(p−3)`, which at exactly `x = 0` are 0
/// where the power `p − k` is positive and diverge otherwise (then taken as 0: the Jacobians
/// use the first derivative only). Types of derivative order above 3 go through num-dual's
/// `powf`, which is not finite at 0.
#[inline]
pub fn sgnpow_d<D: DualNum<Primitive = f64> + Copy>(u: D, p: f64) -> D {
    if D::NDERIV > 3 {
        return u * (u * u).powf(0.5 * (p - 1.0));
    }
    let x = u.re();
    let ax = x.abs();
    let sg = if x < 0.0 { -1.0 } else { 1.0 };
    // |x|^(p − k), 0 at x = 0 (also where it diverges, see above)
    let pw = |k: f64| if ax == 0.0 { 0.0 } else { abs_pow(ax, p - k) };
    lift(u, sg * abs_pow(ax, p), || {
        (
            p * pw(1.0),
            p * (p - 1.0) * sg * pw(2.0),
            p * (p - 1.0) * (p - 2.0) * pw(3.0),
        )
    })
}

/// The signed power `sgn(u)·|u|^p` with an exponent `p` that is itself a dual number (the
/// parameter derivatives of `Model::forces_params`): the derivatives in `u` and `p` alike come
/// from `sgn(u)·exp(p ln|u|)` in the `D` arithmetic (`∂/∂p = sgn(u)|u|^p ln|u|`); the value is
/// [`sgnpow_d`]'s, bit for bit. At `u = 0` the value and every first derivative are 0 (`p > 1`),
/// and so is the result.
#[inline]
pub fn sgnpow_dp<D: DualNum<Primitive = f64> + Copy>(u: D, p: D) -> D {
    let x = u.re();
    if x == 0.0 {
        return D::from(0.0);
    }
    let au = if x < 0.0 { -u } else { u };
    let r = (p * au.ln()).exp();
    let r = if x < 0.0 { -r } else { r };
    r - D::from(r.re()) + sgnpow_d::<f64>(x, p.re())
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::{Dual2_64, Dual64, HyperDual64};
    use squeal_testkit::Rng;

    /// Deterministic uniform samples in [lo, hi).
    fn samples(lo: f64, hi: f64, n: usize, seed: u64) -> Vec<f64> {
        let mut rng = Rng(seed);
        (0..n).map(|_| rng.range(lo, hi)).collect()
    }

    #[test]
    fn values_are_the_standard_library_s() {
        for &x in &samples(-30.0, 30.0, 2000, 3) {
            assert_eq!(atan_d(x), x.atan());
            assert_eq!(sin_d(x), x.sin());
            assert_eq!(cos_d(x), x.cos());
            assert_eq!(exp_d(x), x.exp());
            if x.abs() <= 20.0 {
                assert_eq!(tanh_d(x), x.tanh());
            } else {
                assert_eq!(tanh_d(x), x.signum());
                assert!((x.tanh() - x.signum()).abs() < 1e-16);
            }
        }
        assert!(tanh_d(f64::NAN).is_nan() && atan_d(f64::NAN).is_nan());
    }

    #[test]
    fn saturated_tanh_has_a_finite_zero_derivative() {
        for x in [25.0, 800.0, -800.0, 1e300] {
            let t = tanh_d(Dual64::new(x, 1.0));
            assert_eq!((t.re, t.eps), (x.signum(), 0.0));
        }
    }

    #[test]
    fn dual_lifts_match_num_dual_to_second_order() {
        for &x in &samples(-3.0, 3.0, 200, 5) {
            let d = Dual64::new(x, 1.0);
            let h = HyperDual64::new(x, 1.0, 1.0, 0.0);
            let d2 = Dual2_64::new(x, 1.0, 0.0);
            type Case = (
                &'static str,
                Dual64,
                Dual64,
                HyperDual64,
                HyperDual64,
                Dual2_64,
                Dual2_64,
            );
            let cases: [Case; 5] = [
                (
                    "tanh",
                    tanh_d(d),
                    d.tanh(),
                    tanh_d(h),
                    h.tanh(),
                    tanh_d(d2),
                    d2.tanh(),
                ),
                (
                    "atan",
                    atan_d(d),
                    d.atan(),
                    atan_d(h),
                    h.atan(),
                    atan_d(d2),
                    d2.atan(),
                ),
                (
                    "sin",
                    sin_d(d),
                    d.sin(),
                    sin_d(h),
                    h.sin(),
                    sin_d(d2),
                    d2.sin(),
                ),
                (
                    "cos",
                    cos_d(d),
                    d.cos(),
                    cos_d(h),
                    h.cos(),
                    cos_d(d2),
                    d2.cos(),
                ),
                (
                    "exp",
                    exp_d(d),
                    d.exp(),
                    exp_d(h),
                    h.exp(),
                    exp_d(d2),
                    d2.exp(),
                ),
            ];
            for (name, a, b, ha, hb, sa, sb) in cases {
                let close = |p: f64, q: f64| (p - q).abs() <= 1e-14 * (1.0 + q.abs());
                assert!(close(a.re, b.re) && close(a.eps, b.eps), "{name}' at {x}");
                assert!(
                    close(ha.eps1, hb.eps1)
                        && close(ha.eps2, hb.eps2)
                        && close(ha.eps1eps2, hb.eps1eps2),
                    "{name}'' (hyper-dual) at {x}"
                );
                assert!(
                    close(sa.v1, sb.v1) && close(sa.v2, sb.v2),
                    "{name}'' (dual2) at {x}"
                );
            }
        }
    }

    #[test]
    fn quarter_integer_powers_match_powf() {
        // the square-root path (4e integer) and the powf path (others), over 12 decades
        let quarters = [1.75, 0.75, -0.25, -1.25, 1.5, 2.5, 3.0, 1.25];
        for &e in quarters.iter().chain(&[2.0 / 3.0, 1.3]) {
            for &l in &samples(-6.0, 6.0, 500, 11) {
                let a = 10f64.powf(l);
                let (got, want) = (abs_pow(a, e), a.powf(e));
                assert!(
                    (got - want).abs() <= 4e-15 * want,
                    "{a}^{e}: {got} against powf's {want}"
                );
            }
            assert_eq!(abs_pow(0.0, e.abs()), 0.0, "0^{e}");
        }
    }

    #[test]
    fn signed_power_value_and_derivatives() {
        for &p in &[1.75, 1.5, 2.2] {
            for &x in &samples(-3.0, 3.0, 200, 13) {
                let d = sgnpow_d(Dual64::new(x, 1.0), p);
                let h = sgnpow_d(HyperDual64::new(x, 1.0, 1.0, 0.0), p);
                let (ax, sg) = (x.abs(), x.signum());
                let close = |a: f64, b: f64| (a - b).abs() <= 1e-14 * (1.0 + b.abs());
                assert!(close(sgnpow_d(x, p), sg * ax.powf(p)), "sgnpow({x}, {p})");
                assert!(close(d.eps, p * ax.powf(p - 1.0)), "sgnpow'({x}, {p})");
                let f2 = p * (p - 1.0) * sg * ax.powf(p - 2.0);
                assert!(close(h.eps1eps2, f2), "sgnpow''({x}, {p})");
            }
            // at 0: value and slope exactly 0 (the linearisation sees no loss there)
            let d = sgnpow_d(Dual64::new(0.0, 1.0), p);
            assert_eq!((d.re, d.eps), (0.0, 0.0));
        }
    }
}
