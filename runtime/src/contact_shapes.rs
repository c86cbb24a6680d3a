//! The geometry of the pad-sector and line contacts of the model DSL (model-dsl/README.md,
//! "Pads, lines and points"): the moments ∬ r^w (r sinθ)^q (r cosθ)^p dA of an annular sector
//! and ∫ s^k ds of a segment in closed form, the part of a segment in compression, and the
//! extremes of the local compression over a sector or segment.
//!
//! The generated code multiplies these moments with the stress polynomial's coefficients
//! (codegen/src/symbolic/shapes.rs), so the contact integrals are exact. Every function is
//! generic over the num-dual scalar, so the parameter derivatives (in the radii, angles and
//! ends) and the state derivatives (through a moving end of a line in partial contact) come
//! out of the same code.

use num_dual::DualNum;
use std::f64::consts::PI;

/// `∫_{θ₁}^{θ₂} cos^p θ · sin^q θ dθ` in closed form, by the reduction formulas
///
/// ```text
/// (p+q) I(p, q) = [cos^{p−1} sin^{q+1}] + (p−1) I(p−2, q)        (p ≥ 2)
/// (p+q) I(p, q) = −[cos^{p+1} sin^{q−1}] + (q−1) I(p, q−2)       (q ≥ 2)
/// ```
///
/// down to `I(0,0) = θ₂ − θ₁`, `I(1,0) = [sin]`, `I(0,1) = −[cos]`, `I(1,1) = [sin²]/2` (`[f]` =
/// f(θ₂) − f(θ₁)).
pub fn trig_moment<D: DualNum<Primitive = f64> + Copy>(th1: D, th2: D, p: u32, q: u32) -> D {
    let (c1, s1, c2, s2) = (th1.cos(), th1.sin(), th2.cos(), th2.sin());
    let bracket = |pc: u32, qs: u32| -> D {
        c2.powi(pc as i32) * s2.powi(qs as i32) - c1.powi(pc as i32) * s1.powi(qs as i32)
    };
    fn go<D: DualNum<Primitive = f64> + Copy>(
        p: u32,
        q: u32,
        th: (D, D),
        bracket: &dyn Fn(u32, u32) -> D,
    ) -> D {
        match (p, q) {
            (0, 0) => th.1 - th.0,
            (1, 0) => bracket(0, 1),
            (0, 1) => -bracket(1, 0),
            (1, 1) => bracket(0, 2) * 0.5,
            _ if p >= 2 => {
                let n = (p + q) as f64;
                bracket(p - 1, q + 1) / n + go(p - 2, q, th, bracket) * ((p - 1) as f64 / n)
            }
            _ => {
                let n = (p + q) as f64;
                -bracket(p + 1, q - 1) / n + go(p, q - 2, th, bracket) * ((q - 1) as f64 / n)
            }
        }
    }
    go(p, q, (th1, th2), &bracket)
}

/// `∬ r^w · (r sinθ)^q · (r cosθ)^p dA` over the annular sector R_i ≤ r ≤ R_o,
/// θ₁ ≤ θ ≤ θ₂ (dA = r dr dθ): `(R_o^n − R_i^n)/n · I(p, q)` with n = p + q + w + 2.
pub fn sector_moment<D: DualNum<Primitive = f64> + Copy>(
    r_in: D,
    r_out: D,
    th1: D,
    th2: D,
    p: u32,
    q: u32,
    w: u32,
) -> D {
    let n = (p + q + w + 2) as i32;
    (r_out.powi(n) - r_in.powi(n)) / n as f64 * trig_moment(th1, th2, p, q)
}

/// `∫_{s₁}^{s₂} s^k ds = (s₂^{k+1} − s₁^{k+1})/(k+1)`.
pub fn segment_moment<D: DualNum<Primitive = f64> + Copy>(s1: D, s2: D, k: u32) -> D {
    let n = (k + 1) as i32;
    (s2.powi(n) - s1.powi(n)) / n as f64
}

/// How much of a line contact is in compression, x = a − b·s > 0.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SegmentState {
    /// Both ends (so the whole segment) in compression.
    Full,
    /// One end in compression: the segment is cut where x = 0.
    Partial,
    /// No point in compression (x ≤ 0 at both ends): every force is exactly 0.
    Separated,
}

/// The state of the segment s₁ ≤ s ≤ s₂ under x = a − b·s.
pub fn segment_state(s1: f64, s2: f64, a: f64, b: f64) -> SegmentState {
    let (x1, x2) = (a - b * s1, a - b * s2);
    match (x1 > 0.0, x2 > 0.0) {
        (true, true) => SegmentState::Full,
        (false, false) => SegmentState::Separated,
        _ => SegmentState::Partial,
    }
}

/// The compressed part `(lo, hi)` of a segment in [`SegmentState::Partial`]: the end in
/// tension is replaced by s* = a/b, where x = 0 (b ≠ 0 there, since the ends differ in sign).
pub fn compressed_segment<D: DualNum<Primitive = f64> + Copy>(s1: D, s2: D, a: D, b: D) -> (D, D) {
    let cut = a / b;
    if (a - b * s1).re() > 0.0 {
        (s1, cut)
    } else {
        (cut, s2)
    }
}

/// `(min, max)` of x = a − b·s over s₁ ≤ s ≤ s₂.
pub fn segment_extremes(s1: f64, s2: f64, a: f64, b: f64) -> (f64, f64) {
    let (x1, x2) = (a - b * s1, a - b * s2);
    (x1.min(x2), x1.max(x2))
}

/// `(min, max)` of x = a − b·r sinθ − c·r cosθ over the annular sector: b y + c X =
/// r ρ cos(θ − φ) (ρ = |(c, b)|, φ = atan2(b, c)) takes its extremes on the boundary, at the
/// four corners or on an arc at θ = φ or φ + π where those lie inside the sector.
pub fn sector_extremes(
    r_in: f64,
    r_out: f64,
    th1: f64,
    th2: f64,
    a: f64,
    b: f64,
    c: f64,
) -> (f64, f64) {
    let x = |r: f64, th: f64| a - b * r * th.sin() - c * r * th.cos();
    let mut lo = f64::INFINITY;
    let mut hi = f64::NEG_INFINITY;
    let mut see = |v: f64| {
        lo = lo.min(v);
        hi = hi.max(v);
    };
    for r in [r_in, r_out] {
        for th in [th1, th2] {
            see(x(r, th));
        }
    }
    let phi = b.atan2(c);
    for th in [phi, phi + PI] {
        if (th - th1).rem_euclid(2.0 * PI) <= th2 - th1 {
            for r in [r_in, r_out] {
                see(x(r, th));
            }
        }
    }
    (lo, hi)
}

#[cfg(test)]
mod tests {
    use super::*;
    use num_dual::Dual64;

    /// Composite Simpson's rule with `n` (even) intervals.
    fn simpson(a: f64, b: f64, n: usize, f: impl Fn(f64) -> f64) -> f64 {
        let h = (b - a) / n as f64;
        let mut s = f(a) + f(b);
        for i in 1..n {
            let w = if i % 2 == 1 { 4.0 } else { 2.0 };
            s += w * f(a + i as f64 * h);
        }
        s * h / 3.0
    }

    #[test]
    fn trig_moments_equal_quadrature() {
        for &(t1, t2) in &[
            (0.0, 1.0),
            (-0.7, 0.4),
            (2.0, 5.5),
            (-3.0, 3.0),
            (0.3, 0.31),
        ] {
            for p in 0..7u32 {
                for q in 0..7u32 {
                    let got = trig_moment(t1, t2, p, q);
                    // Simpson's rule extrapolated once (Richardson, error O(h⁶)): Simpson
                    // alone errs by 6e-12 on I(4, 2) over [−3, 3] at 2000 intervals
                    let f = |t: f64| t.cos().powi(p as i32) * t.sin().powi(q as i32);
                    let want = (16.0 * simpson(t1, t2, 4000, f) - simpson(t1, t2, 2000, f)) / 15.0;
                    assert!(
                        (got - want).abs() < 1e-12 * (t2 - t1),
                        "I({p},{q}) over [{t1},{t2}]: {got} vs {want}"
                    );
                }
            }
        }
    }

    #[test]
    fn sector_extremes_bound_a_grid() {
        for &(b, c) in &[(0.3, -0.2), (-1.0, 0.0), (0.0, 2.0), (0.5, 0.5)] {
            let (ri, ro, t1, t2) = (1.0, 2.0, -0.5, 2.5);
            let (lo, hi) = sector_extremes(ri, ro, t1, t2, 0.1, b, c);
            let (mut glo, mut ghi) = (f64::INFINITY, f64::NEG_INFINITY);
            for i in 0..=200 {
                for j in 0..=20 {
                    let th = t1 + (t2 - t1) * i as f64 / 200.0;
                    let r = ri + (ro - ri) * j as f64 / 20.0;
                    let v = 0.1 - b * r * th.sin() - c * r * th.cos();
                    glo = glo.min(v);
                    ghi = ghi.max(v);
                }
            }
            assert!(lo <= glo + 1e-15 && lo >= glo - 1e-3, "{lo} vs grid {glo}");
            assert!(hi >= ghi - 1e-15 && hi <= ghi + 1e-3, "{hi} vs grid {ghi}");
        }
    }

    #[test]
    fn the_moving_end_of_a_segment_has_the_derivative_of_a_over_b() {
        let a = Dual64::new(0.3, 1.0);
        let b = Dual64::from(0.5);
        assert_eq!(segment_state(-1.0, 1.0, 0.3, 0.5), SegmentState::Partial);
        let (lo, hi) = compressed_segment(Dual64::from(-1.0), Dual64::from(1.0), a, b);
        assert_eq!(lo.re, -1.0);
        assert!((hi.re - 0.6).abs() < 1e-15 && (hi.eps - 2.0).abs() < 1e-15);
        assert_eq!(segment_state(-1.0, 1.0, -0.6, 0.5), SegmentState::Separated);
        assert_eq!(segment_state(-1.0, 1.0, 0.6, 0.5), SegmentState::Full);
    }
}
