//! Moments of the part of a friction annulus that is still in compression (compression-only
//! contact, the alternative to the paper's full-contact assumption; docs/contact.md).
//!
//! The local relative displacement and velocity of a contact patch (paper Eqs. 5–6) are, with
//! `y = r sinθ`,
//!
//! ```text
//! x = a − b·y,      ẋ = ȧ − ḃ·y,      a = x_stator − x_rotor,  b = φ_stator − φ_rotor,
//! ```
//!
//! polynomials in `y` alone. A stress polynomial F̂n(x, ẋ) (Eq. 3) is therefore a polynomial
//! `Σ_k p_k y^k` whose coefficients `p_k` are polynomials in (a, b, ȧ, ḃ), and with the stress
//! acting only where `x > 0` the patch integrals are
//!
//! ```text
//! F_n   = Σ_k p_k Y_k,     Y_k = ∬_{x>0} y^k dA          (Eq. 7 over the compressed region)
//! M_b   = Σ_k p_k Y_{k+1}                                (Eq. 10, sign of Eq. 12, docs/errata.md)
//! T/μ   = Σ_k p_k Z_k,     Z_k = ∬_{x>0} y^k r dA        (Eq. 9 without sgn·μ_brk)
//! ```
//!
//! over the annulus `R_i ≤ r ≤ R_o` cut by the chord `y = a/b`. This module returns the table of
//! `Y_k` and `Z_k` ([`CutMoments`]) in closed form, generic over num-dual scalars so that the
//! derivatives (the contact boundary moving with the state) come out of the dual arithmetic.
//!
//! # Geometry
//!
//! With `s = sign b` and `y' = s·y` the compressed region is `{y' < h}`, `h = a/|b|`:
//!
//! * `h ≥ R_o` (equivalently `|b|·R_o ≤ a`): the whole annulus — [`ContactState::Full`];
//! * `h ≤ −R_o`, or `b = 0` with `a ≤ 0`: nothing — [`ContactState::Separated`] (all moments 0);
//! * otherwise [`ContactState::Partial`]. With `c = |h|` the *cap* `{y' > c}` is the smaller
//!   side of the chord, and `Y_k = s^k (Y_k^full − C_k)` for `h ≥ 0`, `Y_k = (−s)^k C_k` for
//!   `h < 0`, where `C_k` is the annulus cap moment (the same for `Z`). The annulus cap is the cap
//!   of the outer disk minus, when `c < R_i`, the cap of the inner disk.
//!
//! # Cap of a disk of radius R beyond the chord at distance c (0 ≤ c < R)
//!
//! With `w = √(R² − c²)` (half the chord) and the half-angle `β = atan2(w, c)`:
//!
//! ```text
//! Cy_0 = R²(β − sinβ cosβ) = R²β − c·w                       (cap area)
//! Cy_1 = (2/3) w³
//! Cy_k = [(k−1) R² Cy_{k−2} + 2 c^{k−1} w³] / (k+2)           (k ≥ 2)
//! ```
//!
//! (`Cy_k = 2∫_c^R y^k √(R²−y²) dy`; the recurrence is integration by parts of
//! `d/dy[y^{k−1}(R²−y²)^{3/2}]`, and all its terms are positive). For the r-weighted moments, in
//! polar coordinates the cap is `α < θ < π − α` (`sin α = c/R`), `c/sinθ < r < R`, so
//! `∫ r^{k+2} dr = (R^{k+3} − c^{k+3}/sin^{k+3}θ)/(k+3)` and the θ-integrals are `∫ sin^k θ` and
//! `∫ csc³θ dθ = [−½ cscθ cotθ + ½ ln tan(θ/2)]`. Eliminating `∫ sin^k` with the `Cy_k` gives
//!
//! ```text
//! Cz_k = [(k+2) R Cy_k + c^{k+1} E] / (k+3),     E = R w − c² ln((R + w)/c) ≥ 0.
//! ```
//!
//! For the annulus cap with both disks cut (`c < R_i`) the logarithms combine:
//! `E_o − E_i = R_o w_o − R_i w_i − c² ln((R_o + w_o)/(R_i + w_i))`, finite at `c = 0`.
//!
//! # Accuracy
//!
//! Every term above is non-negative. The two places where closed forms cancel for a small cap
//! (`β → 0`, the chord near the rim) use series instead: the cap area as `R²(x − sin x)/2` with
//! `x = 2β`, and `E = c²(t√(1+t²) − asinh t) = c² Σ e_n t^{2n+1}`, `t = w/c`, both for `t < 1/4`.
//! The table entries are thereby accurate to a few units of rounding relative to themselves, and
//! `0 ≤ Y_0 ≤ π(R_o² − R_i²)`, so the contact fraction lies in [0, 1]. The forces assembled from
//! the table in the `y` basis lose relative accuracy near full separation when the stress vanishes
//! at the chord (the `p_k y^k` cancel over the cap), but their error stays a few units of rounding
//! times the full-contact scale, shrinking with the cap.
//!
//! # Smoothness
//!
//! Each `Y_k`, `Z_k` is C¹ in `h` (hence in a, b for b ≠ 0): its derivative is the chord integral
//! of `y^k` (or `y^k r`), which vanishes as the chord leaves a circle. The forces are C¹ across
//! the full/partial and partial/separated boundaries and across `|h| = R_i`; where the stress at
//! the chord `F̂n(0, ẋ)` is non-zero (e.g. K0 ≠ 0) the difference from the neighbouring form is
//! `∝ δ^{3/2}` (δ the distance of the chord from the circle), so the second derivative grows like
//! `δ^{−1/2}`. A stress vanishing like `x^m` at the chord gives `δ^{m+3/2}`, i.e. C^{m+1}.

use num_dual::DualNum;
use std::f64::consts::PI;

/// Where the plane `x = 0` lies relative to the annulus.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum ContactState {
    /// Compressed everywhere (`|b|·R_o ≤ a`): the full-contact closed forms apply unchanged.
    Full,
    /// The chord `y = a/b` cuts the annulus.
    Partial,
    /// No compression anywhere: every moment, force and torque is exactly zero.
    Separated,
}

/// The friction annulus `r_in ≤ r ≤ r_out` of a contact patch.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Annulus {
    pub r_in: f64,
    pub r_out: f64,
}

/// Moments of the compressed part of the annulus: `area[k] = ∬_{x>0} y^k dA`,
/// `radial[k] = ∬_{x>0} y^k r dA`, `k = 0 .. N−1`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CutMoments<D, const N: usize> {
    pub state: ContactState,
    pub area: [D; N],
    pub radial: [D; N],
}

/// The moments of the cut region (`cut_table`) and, if asked for, their derivatives
/// in the chord `h = a/|b|`.
struct CutTable<D, const N: usize> {
    area: [D; N],
    radial: [D; N],
    d_area: [D; N],
    d_radial: [D; N],
}

/// Per-k constants of a table of length `N`.
struct Consts<const N: usize> {
    /// `(k−1)/(k+2)` and `2/(k+2)`: the recurrence for `Cy_k`.
    cy_prev: [f64; N],
    cy_new: [f64; N],
    /// `(k+2)/(k+3)` and `1/(k+3)`: `Cz_k` from `Cy_k`.
    cz_cy: [f64; N],
    cz_e: [f64; N],
    /// `∫₀^{2π} sin^k θ dθ / (k+2)` and `/(k+3)`: the whole annulus (0 for odd k).
    full_y: [f64; N],
    full_z: [f64; N],
}

const fn consts<const N: usize>() -> Consts<N> {
    let mut c = Consts {
        cy_prev: [0.0; N],
        cy_new: [0.0; N],
        cz_cy: [0.0; N],
        cz_e: [0.0; N],
        full_y: [0.0; N],
        full_z: [0.0; N],
    };
    let mut sin_k = 2.0 * PI; // ∫ sin^k over the circle, even k: 2π (k−1)!!/k!!
    let mut k = 0;
    while k < N {
        let (k2, k3) = ((k + 2) as f64, (k + 3) as f64);
        c.cy_prev[k] = (k as f64 - 1.0) / k2;
        c.cy_new[k] = 2.0 / k2;
        c.cz_cy[k] = k2 / k3;
        c.cz_e[k] = 1.0 / k3;
        if k % 2 == 0 {
            c.full_y[k] = sin_k / k2;
            c.full_z[k] = sin_k / k3;
            sin_k *= (k + 1) as f64 / (k + 2) as f64;
        }
        k += 1;
    }
    c
}

/// Coefficients of `t√(1+t²) − asinh t = Σ_{n≥1} e_n t^{2n+1}`, `e_n = 2·C(−½, n−1)/(2n+1)`
/// (term-by-term integral of `2t²(1+t²)^{−½}`); 13 terms reach rounding for t < 1/4.
const E_SERIES: [f64; 13] = {
    let mut e = [0.0; 13];
    let mut binom = 1.0; // C(−1/2, m)
    let mut m = 0;
    while m < 13 {
        e[m] = 2.0 * binom / (2 * m + 3) as f64;
        binom *= -((2 * m + 1) as f64) / ((2 * m + 2) as f64);
        m += 1;
    }
    e
};

/// Coefficients of `x − sin x = Σ_{n≥1} (−1)^{n+1} x^{2n+1}/(2n+1)!`; 9 terms reach rounding for
/// x < 1/2.
const X_MINUS_SIN_SERIES: [f64; 9] = {
    let mut c = [0.0; 9];
    let mut f = 6.0; // (2n+1)!
    let mut n = 1;
    while n <= 9 {
        c[n - 1] = if n % 2 == 1 { 1.0 / f } else { -1.0 / f };
        f *= ((2 * n + 2) * (2 * n + 3)) as f64;
        n += 1;
    }
    c
};

/// Below this `t = w/c` (half-angle ≈ 14°) the cap area and `E` use their series.
const SMALL_CAP: f64 = 0.25;

/// `Σ coef[n] · u^{n}` (Horner) for a dual `u`.
#[inline(always)]
fn horner<D: DualNum<Primitive = f64> + Copy>(coef: &[f64], u: D) -> D {
    let mut acc = D::from(coef[coef.len() - 1]);
    for &cf in coef[..coef.len() - 1].iter().rev() {
        acc = acc * u + cf;
    }
    acc
}

/// The cap `{y > c}` of a disk of radius `r` (0 ≤ c < r): the half-chord `w`, `t = w/c` when
/// `w < c` (computed as `w · inv_c`, `inv_c = 1/c`), and the y-moments `Cy_k`. See the module
/// documentation.
#[inline(always)]
fn disk_cap<D: DualNum<Primitive = f64> + Copy, const N: usize>(
    r: D,
    c: D,
    inv_c: D,
) -> (D, Option<D>, [D; N]) {
    let k = const { &consts::<N>() };
    let w = ((-c + r) * (c + r)).sqrt();
    // β = atan2(w, c), from an atan of an argument ≤ 1 (w > 0 for c < r; num-dual's atan2
    // divides by c, which fails at c = 0)
    let t = (c.re() > w.re()).then(|| w * inv_c);
    let area = match t {
        Some(t) if t.re() < SMALL_CAP => {
            // small cap: R²(β − sinβ cosβ) = R²(x − sin x)/2, x = 2β
            let x = t.atan() * 2.0;
            let x2 = x * x;
            x2 * x * horner(&X_MINUS_SIN_SERIES, x2) * (r * r * 0.5)
        }
        Some(t) => t.atan() * (r * r) - c * w,
        None => (-(c / w).atan() + 0.5 * PI) * (r * r) - c * w,
    };
    let mut cy = [D::from(0.0); N];
    if N > 0 {
        cy[0] = area;
    }
    if N > 1 {
        let w3 = w * w * w;
        cy[1] = w3 * (2.0 / 3.0);
        let r2 = r * r;
        // Cy_k = [(k−1) R² Cy_{k−2} + 2 c^{k−1} w³]/(k+2), with c^{k−1} carried along
        let mut cw3 = c * w3;
        for j in 2..N {
            cy[j] = cy[j - 2] * (r2 * k.cy_prev[j]) + cw3 * k.cy_new[j];
            cw3 *= c;
        }
    }
    (w, t, cy)
}

/// The chord `h = a/|b|` as a dual number whose real part is exactly the f64 quotient that
/// [`Annulus::state`] classifies (a dual division may round the real part differently).
#[inline(always)]
fn chord<D: DualNum<Primitive = f64> + Copy>(a: D, b: D) -> D {
    let q = a / if b.re() < 0.0 { -b } else { b };
    q - q.re() + a.re() / b.re().abs()
}

impl Annulus {
    /// The annulus `r_in ≤ r ≤ r_out`. The moments assume `0 ≤ r_in < r_out` (finite), which
    /// the models' parameter checks guarantee (`check R_i < R_o`).
    pub fn new(r_in: f64, r_out: f64) -> Annulus {
        Annulus { r_in, r_out }
    }

    /// Area π(R_o² − R_i²).
    pub fn area(&self) -> f64 {
        PI * (self.r_out * self.r_out - self.r_in * self.r_in)
    }

    /// Which part of the annulus is compressed at relative displacement `a` and yaw `b`
    /// (see the module documentation; `b = 0` is full contact for `a > 0`, else separation).
    /// A NaN input gives `Partial` (and NaN moments).
    #[inline]
    pub fn state(&self, a: f64, b: f64) -> ContactState {
        if b == 0.0 {
            return if a > 0.0 {
                ContactState::Full
            } else {
                ContactState::Separated
            };
        }
        let h = a / b.abs();
        if h >= self.r_out {
            ContactState::Full
        } else if h <= -self.r_out {
            ContactState::Separated
        } else {
            ContactState::Partial
        }
    }

    /// Moments of the whole annulus: `Y_k = ∫₀^{2π} sin^k θ dθ · (R_o^{k+2} − R_i^{k+2})/(k+2)`,
    /// `Z_k = ∫₀^{2π} sin^k θ dθ · (R_o^{k+3} − R_i^{k+3})/(k+3)` (zero for odd k).
    #[inline]
    pub fn full_moments<const N: usize>(&self) -> ([f64; N], [f64; N]) {
        full_moments::<f64, N>(self.r_in, self.r_out)
    }

    /// The table of moments `∬_{x>0} y^k dA` and `∬_{x>0} y^k r dA` (`k < N`) at `(a, b)`, in
    /// every state: the whole annulus in full contact, zeros in separation, the cut region in
    /// partial contact.
    pub fn moments<D: DualNum<Primitive = f64> + Copy, const N: usize>(
        &self,
        a: D,
        b: D,
    ) -> CutMoments<D, N> {
        let state = self.state(a.re(), b.re());
        match state {
            ContactState::Full => {
                let (y, z) = self.full_moments::<N>();
                CutMoments {
                    state,
                    area: y.map(D::from),
                    radial: z.map(D::from),
                }
            }
            ContactState::Separated => CutMoments {
                state,
                area: [D::from(0.0); N],
                radial: [D::from(0.0); N],
            },
            ContactState::Partial => {
                let (area, radial) = self.partial_moments::<D, N>(a, b);
                CutMoments {
                    state,
                    area,
                    radial,
                }
            }
        }
    }

    /// The moments of the cut region; requires [`Annulus::state`]`(a.re(), b.re()) == Partial`
    /// (elsewhere the result is meaningless: use [`Annulus::moments`]).
    ///
    /// `f64` and first-order dual numbers (`Dual64`, gradients) evaluate the table in f64 and,
    /// for a dual, its derivative in the chord `h` in closed form (`cut_table`),
    /// lifted as `Y_k(h₀) + Y_k'(h₀)·(h − h₀)` — exact for first derivatives. Types of higher
    /// derivative order run the same formulas in their own arithmetic.
    #[inline]
    pub fn partial_moments<D: DualNum<Primitive = f64> + Copy, const N: usize>(
        &self,
        a: D,
        b: D,
    ) -> ([D; N], [D; N]) {
        let (ri, ro) = (self.r_in, self.r_out);
        if D::NDERIV == 0 {
            let t = cut_table::<f64, N>(ri, ro, a.re(), b.re(), false);
            return (t.area.map(D::from), t.radial.map(D::from));
        }
        if D::NDERIV == 1 {
            let t = cut_table::<f64, N>(ri, ro, a.re(), b.re(), true);
            // the infinitesimal part of h = a/|b|
            let q = a / if b.re() < 0.0 { -b } else { b };
            let dh = q - D::from(q.re());
            let lift =
                |v: [f64; N], d: [f64; N]| -> [D; N] { std::array::from_fn(|k| dh * d[k] + v[k]) };
            return (lift(t.area, t.d_area), lift(t.radial, t.d_radial));
        }
        let t = cut_table::<D, N>(D::from(ri), D::from(ro), a, b, false);
        (t.area, t.radial)
    }
}

/// Moments of the whole annulus `ri ≤ r ≤ ro` ([`Annulus::full_moments`]) in `D` arithmetic.
#[inline(always)]
fn full_moments<D: DualNum<Primitive = f64> + Copy, const N: usize>(
    ri: D,
    ro: D,
) -> ([D; N], [D; N]) {
    let k = const { &consts::<N>() };
    let (ro2, ri2) = (ro * ro, ri * ri);
    let (mut po, mut pi) = (ro2, ri2); // R^{k+2}
    let mut y = [D::from(0.0); N];
    let mut z = [D::from(0.0); N];
    for j in (0..N).step_by(2) {
        y[j] = (po - pi) * k.full_y[j];
        z[j] = (po * ro - pi * ri) * k.full_z[j];
        po *= ro2;
        pi *= ri2;
    }
    (y, z)
}

/// The moments of the cut region of the annulus `ri ≤ r ≤ ro` in `D` arithmetic (any
/// derivative order, the radii `D` values too) and, with `deriv`, their derivatives in the
/// chord `h = a/|b|` (zeros without). `h ≥ 0` subtracts the cap (`c = h`), `h < 0` is the
/// mirrored cap (`c = −h`).
#[inline(always)]
fn cut_table<D: DualNum<Primitive = f64> + Copy, const N: usize>(
    ri: D,
    ro: D,
    a: D,
    b: D,
    deriv: bool,
) -> CutTable<D, N> {
    let neg_b = b.re() < 0.0;
    let h = chord(a, b);
    // the cap {y' > c} is the smaller side; `lower`: the compressed region is the cap itself
    let lower = h.re() < 0.0;
    let c = if lower { -h } else { h };
    let CutTable {
        mut area,
        mut radial,
        d_area: mut da,
        d_radial: mut dr,
    } = cap_moments::<D, N>(ri, ro, c, deriv);
    // y = s·y' (s = sign b); on the cap side y' = −y'' for h < 0
    let odd_sign = if neg_b != lower { -1.0 } else { 1.0 };
    if lower {
        // Y_k = (−s)^k C_k(−h): dY_k/dh = −(−s)^k C_k'
        for k in 0..N {
            if k % 2 == 1 {
                area[k] *= odd_sign;
                radial[k] *= odd_sign;
                da[k] *= -odd_sign;
                dr[k] *= -odd_sign;
            } else {
                da[k] = -da[k];
                dr[k] = -dr[k];
            }
        }
    } else {
        // Y_k = s^k (Y_k^full − C_k(h)): dY_k/dh = −s^k C_k'
        let (fy, fz) = full_moments::<D, N>(ri, ro);
        for k in 0..N {
            if k % 2 == 0 {
                area[k] = -area[k] + fy[k];
                radial[k] = -radial[k] + fz[k];
                da[k] = -da[k];
                dr[k] = -dr[k];
            } else {
                // full odd moments vanish
                area[k] *= -odd_sign;
                radial[k] *= -odd_sign;
                da[k] *= -odd_sign;
                dr[k] *= -odd_sign;
            }
        }
    }
    CutTable {
        area,
        radial,
        d_area: da,
        d_radial: dr,
    }
}

/// Moments of the annulus cap `{y > c}`, `0 ≤ c < R_o`: the outer disk's cap minus, for
/// `c < R_i`, the inner disk's; with `deriv` also their derivatives in `c`.
///
/// The derivative of a cap moment in `c` is minus its integrand integrated along the chord
/// (`|x| < w` at `y = c`, inside the annulus): `dCy_k/dc = −2 c^k (w_o − w_i)` and
/// `dCz_k/dc = −c^k ∫ √(x² + c²) dx = −c^k (R_o w_o − R_i w_i + c² L)`, with the logarithm of
/// E, `L = ln((R_o + w_o)/(R_i + w_i))` (`w_i = 0`, `R_i + w_i → c` for the outer circle
/// alone).
#[inline(always)]
fn cap_moments<D: DualNum<Primitive = f64> + Copy, const N: usize>(
    ri: D,
    ro: D,
    c: D,
    deriv: bool,
) -> CutTable<D, N> {
    let k = const { &consts::<N>() };
    let zero = D::from(0.0);
    // 1/c, shared by t = w/c of both disks and the logarithm (unused when c = 0)
    let inv_c = if c.re() > 0.0 { c.recip() } else { c };
    let (wo, to, mut cy) = disk_cap::<D, N>(ro, c, inv_c);
    // R_o Cy_k^o − R_i Cy_k^i
    let mut weighted = cy.map(|v| v * ro);
    // E, and for the derivative w_i and the chord integral R_o w_o − R_i w_i + c² L
    let (e, wi, chord_r) = if c.re() < ri.re() {
        let (wi, _, cyi) = disk_cap::<D, N>(ri, c, inv_c);
        for j in 0..N {
            cy[j] -= cyi[j];
            weighted[j] -= cyi[j] * ri;
        }
        let rw = wo * ro - wi * ri;
        let c2l = c * c * ((wo + ro) / (wi + ri)).ln();
        (rw - c2l, wi, rw + c2l)
    } else if c.re() == 0.0 {
        // only with r_in = 0: c² ln(·/c) → 0 (value and two derivatives)
        (wo * ro, zero, wo * ro)
    } else {
        let c2l = || c * c * ((wo + ro) * inv_c).ln();
        match to {
            Some(t) if t.re() < SMALL_CAP => {
                let t2 = t * t;
                let e = c * c * t2 * t * horner(&E_SERIES, t2);
                (e, zero, if deriv { wo * ro + c2l() } else { zero })
            }
            _ => {
                let c2l = c2l();
                (wo * ro - c2l, zero, wo * ro + c2l)
            }
        }
    };
    // Cz_k = [(k+2)(R_o Cy_k^o − R_i Cy_k^i) + c^{k+1} E]/(k+3)
    let mut cz = [zero; N];
    let mut ce = c * e;
    for j in 0..N {
        cz[j] = weighted[j] * k.cz_cy[j] + ce * k.cz_e[j];
        ce *= c;
    }
    let (mut dcy, mut dcz) = ([zero; N], [zero; N]);
    if deriv {
        let (chord_y, mut ck) = ((wo - wi) * -2.0, D::from(1.0));
        for j in 0..N {
            dcy[j] = chord_y * ck;
            dcz[j] = -chord_r * ck;
            ck *= c;
        }
    }
    CutTable {
        area: cy,
        radial: cz,
        d_area: dcy,
        d_radial: dcz,
    }
}

/// In partial contact: the area of the annulus cap `{y' > c}` beyond the chord and whether the
/// compressed region is the cap itself (`h < 0`) or the rest of the annulus.
#[inline(always)]
fn compressed_cap<D: DualNum<Primitive = f64> + Copy>(ri: D, ro: D, a: D, b: D) -> (D, bool) {
    let h = chord(a, b);
    let lower = h.re() < 0.0;
    let c = if lower { -h } else { h };
    let inv_c = if c.re() > 0.0 { c.recip() } else { c };
    let (_, _, [mut cap]) = disk_cap::<D, 1>(ro, c, inv_c);
    if c.re() < ri.re() {
        let (_, _, [inner]) = disk_cap::<D, 1>(ri, c, inv_c);
        cap -= inner;
    }
    (cap, lower)
}

impl Annulus {
    /// Fraction of the annulus area in compression (x > 0), in [0, 1], in every state: 1 in
    /// full contact, 0 in separation, the cut region's share in partial contact (only the cap
    /// areas are computed).
    #[inline]
    pub fn compressed_fraction<D: DualNum<Primitive = f64> + Copy>(&self, a: D, b: D) -> D {
        match self.state(a.re(), b.re()) {
            ContactState::Full => D::from(1.0),
            ContactState::Separated => D::from(0.0),
            ContactState::Partial => {
                let (cap, lower) = compressed_cap(D::from(self.r_in), D::from(self.r_out), a, b);
                let total = self.area();
                if lower {
                    cap / total
                } else {
                    (-cap + total) / total
                }
            }
        }
    }
}

/// A friction annulus whose radii are dual numbers: the moments and the contact fraction with
/// their derivatives in the radii as well as in `a` and `b` (parameter derivatives,
/// `Model::forces_params`). The values are [`Annulus`]'s of the radii's real parts, bit for
/// bit; the derivatives come from the `D` arithmetic of the same closed forms.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DualAnnulus<D> {
    pub r_in: D,
    pub r_out: D,
}

impl<D: DualNum<Primitive = f64> + Copy> DualAnnulus<D> {
    /// The annulus `r_in ≤ r ≤ r_out` (see [`Annulus::new`]).
    pub fn new(r_in: D, r_out: D) -> Self {
        DualAnnulus { r_in, r_out }
    }

    /// The annulus of the radii's real parts.
    pub fn re(&self) -> Annulus {
        Annulus::new(self.r_in.re(), self.r_out.re())
    }

    /// Area π(R_o² − R_i²).
    pub fn area(&self) -> D {
        (self.r_out * self.r_out - self.r_in * self.r_in) * PI
    }

    /// [`Annulus::state`] of the radii's real parts.
    #[inline]
    pub fn state(&self, a: f64, b: f64) -> ContactState {
        self.re().state(a, b)
    }

    /// [`Annulus::full_moments`] with the radii's derivatives.
    pub fn full_moments<const N: usize>(&self) -> ([D; N], [D; N]) {
        full_moments::<D, N>(self.r_in, self.r_out)
    }

    /// [`Annulus::partial_moments`] with the radii's derivatives; requires
    /// [`DualAnnulus::state`]`(a.re(), b.re()) == Partial`. Evaluated in `D` arithmetic for
    /// every derivative order.
    #[inline]
    pub fn partial_moments<const N: usize>(&self, a: D, b: D) -> ([D; N], [D; N]) {
        let t = cut_table::<D, N>(self.r_in, self.r_out, a, b, false);
        (t.area, t.radial)
    }

    /// [`Annulus::compressed_fraction`] with the radii's derivatives.
    #[inline]
    pub fn compressed_fraction(&self, a: D, b: D) -> D {
        match self.state(a.re(), b.re()) {
            ContactState::Full => D::from(1.0),
            ContactState::Separated => D::from(0.0),
            ContactState::Partial => {
                let (cap, lower) = compressed_cap(self.r_in, self.r_out, a, b);
                let total = self.area();
                if lower {
                    cap / total
                } else {
                    (-cap + total) / total
                }
            }
        }
    }
}

impl<D: DualNum<Primitive = f64> + Copy, const N: usize> CutMoments<D, N> {
    /// Fraction of the annulus area in compression, in [0, 1].
    pub fn fraction(&self, annulus: &Annulus) -> D {
        if N == 0 {
            return D::from(0.0);
        }
        self.area[0] / annulus.area()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn series_coefficients() {
        assert_eq!(E_SERIES[0], 2.0 / 3.0);
        assert_eq!(E_SERIES[1], -1.0 / 5.0);
        assert!((E_SERIES[2] - 3.0 / 28.0).abs() < 1e-17);
        assert!((E_SERIES[3] + 5.0 / 72.0).abs() < 1e-17);
        assert_eq!(X_MINUS_SIN_SERIES[0], 1.0 / 6.0);
        assert_eq!(X_MINUS_SIN_SERIES[1], -1.0 / 120.0);
        assert_eq!(X_MINUS_SIN_SERIES[2], 1.0 / 5040.0);
        // the series reach rounding at the switch (their first omitted term is negligible) ...
        let (t, x) = (SMALL_CAP, 2.0 * SMALL_CAP.atan());
        let next_e = 2.0 * 0.15498101711273193 / 29.0; // |e_14| = 2·C(26,13)/4^13/29
        assert!(next_e * t.powi(29) < 1e-17 * E_SERIES[0] * t.powi(3));
        let mut next_x = 1.0; // 1/21!
        for i in 1..=21 {
            next_x /= i as f64;
        }
        assert!(next_x * x.powi(21) < 1e-17 * x.powi(3) / 6.0);
        // ... and agree with the closed forms there, to the closed forms' own cancellation error
        // (a few ε relative to t, against a value ≈ (2/3)t³)
        for &t in &[0.25f64, 0.2, 0.1] {
            let direct = t * (1.0 + t * t).sqrt() - t.asinh();
            let series = t * t * t * horner(&E_SERIES, t * t);
            assert!((direct - series).abs() < 8e-16 * t, "E at t = {t}");
            let x = 2.0 * t.atan();
            let direct = x - x.sin();
            let series = x * x * x * horner(&X_MINUS_SIN_SERIES, x * x);
            assert!((direct - series).abs() < 8e-16 * x, "x − sin x at x = {x}");
        }
    }

    /// The first-order fast path — the f64 table lifted with the closed-form chord derivatives
    /// — against the same formulas in Dual64 arithmetic, over chords cutting both circles, the
    /// outer one only, either side of the centre, both signs of b, small caps (series) and an
    /// annulus reaching the centre.
    #[test]
    fn lifted_chord_derivatives_equal_the_dual_arithmetic() {
        use num_dual::Dual64;
        for ann in [Annulus::new(5.5, 9.5), Annulus::new(0.0, 2.0)] {
            for i in 0..400 {
                let eta = -0.999_999 + 1.999_998 * (i as f64 + 0.5) / 400.0;
                let eta = if i == 7 { 0.999_999_999 } else { eta };
                let b: f64 = if i % 2 == 0 { 3e-4 } else { -3e-4 };
                let a = eta * b.abs() * ann.r_out;
                assert_eq!(ann.state(a, b), ContactState::Partial);
                let (ad, bd) = (Dual64::new(a, 0.7), Dual64::new(b, -1.3));
                let (y, z) = ann.partial_moments::<Dual64, 7>(ad, bd);
                let (ri, ro) = (Dual64::from(ann.r_in), Dual64::from(ann.r_out));
                let g = cut_table::<Dual64, 7>(ri, ro, ad, bd, false);
                let (yg, zg) = (g.area, g.radial);
                for k in 0..7 {
                    for (u, v) in [(y[k], yg[k]), (z[k], zg[k])] {
                        // num-dual rounds some real parts differently (e.g. a division as a
                        // product with the reciprocal)
                        assert!((u.re - v.re).abs() <= 1e-14 * v.re.abs().max(1e-300));
                        let scale = ann.r_out.powi(k as i32 + 2) / (b.abs() * ann.r_out);
                        assert!(
                            (u.eps - v.eps).abs() <= 1e-13 * scale,
                            "k = {k}, eta = {eta}: {} vs {}",
                            u.eps,
                            v.eps
                        );
                    }
                }
            }
        }
    }
}
