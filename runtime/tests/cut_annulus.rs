//! Compression-only contact (runtime/src/cut_annulus.rs, docs/contact.md): the closed-form moments
//! of the compressed part of the annulus, assembled into F_n, M_b and T for random stress
//! polynomials in x and ẋ, against an independent 2-D adaptive quadrature of the compression-only
//! stress; dual-number derivatives against central differences; continuity across the contact
//! boundaries; the contact fraction; full separation.
//!
//! The reference is the testkit's adaptive quadrature in polar coordinates
//! (testkit/src/quadrature.rs), which knows nothing of caps, mirrors or chords; its own accuracy
//! is checked here against the paper's closed forms.

use squeal_runtime::cut_annulus::{Annulus, ContactState};
use squeal_runtime::num_dual::{Dual2_64, Dual64, DualNum};
use squeal_testkit::quadrature::{gauss_legendre, CutAnnulusQuadrature};
use squeal_testkit::Rng;
use std::f64::consts::PI;

/// Table length: stress degree ≤ N − 2 (M_b needs the moment of y^{deg+1}).
const N: usize = 8;

/// ±1 with equal probability.
fn sign(rng: &mut Rng) -> f64 {
    if rng.uniform() < 0.5 {
        -1.0
    } else {
        1.0
    }
}

// ---------------------------------------------------------------------------------------------
// stress polynomials and the assembly of F_n, M_b, T from the moment table

/// A contact stress F̂n(x, ẋ) = Σ c · x^i ẋ^j.
#[derive(Clone, Debug)]
struct Stress {
    terms: Vec<(u32, u32, f64)>,
}

impl Stress {
    fn eval(&self, x: f64, xd: f64) -> f64 {
        self.terms
            .iter()
            .map(|&(i, j, c)| c * x.powi(i as i32) * xd.powi(j as i32))
            .sum()
    }
    /// Σ |c| xm^i xdm^j: the size of the terms that the integrals add up.
    fn abs_scale(&self, xm: f64, xdm: f64) -> f64 {
        self.terms
            .iter()
            .map(|&(i, j, c)| c.abs() * xm.powi(i as i32) * xdm.powi(j as i32))
            .sum()
    }
    /// A random dense polynomial of total degree ≤ `deg` (with ẋ terms if asked), coefficients
    /// scaled so that each term is O(1) at x ~ `xs`, ẋ ~ `xds`.
    fn random(rng: &mut Rng, deg: u32, velocity: bool, xs: f64, xds: f64) -> Stress {
        let mut terms = Vec::new();
        for i in 0..=deg {
            for j in 0..=(deg - i) {
                if j > 0 && !velocity {
                    continue;
                }
                let c = rng.range(-1.0, 1.0) / (xs.powi(i as i32) * xds.powi(j as i32));
                terms.push((i, j, c));
            }
        }
        Stress { terms }
    }
    /// The coefficients p_k of F̂n(a − b y, ȧ − ḃ y) = Σ_k p_k y^k.
    fn y_coefficients<D: DualNum<Primitive = f64> + Copy>(
        &self,
        a: D,
        b: D,
        ad: D,
        bd: D,
    ) -> [D; N] {
        let zero = D::from(0.0);
        let mut out = [zero; N];
        let lin = |c0: D, c1: D| {
            let mut p = [zero; N];
            p[0] = c0;
            p[1] = -c1;
            p
        };
        let (x, xd) = (lin(a, b), lin(ad, bd));
        for &(i, j, c) in &self.terms {
            assert!(
                ((i + j) as usize) < N - 1,
                "stress degree exceeds the table"
            );
            let mut p = [zero; N];
            p[0] = D::from(c);
            for _ in 0..i {
                p = mul(&p, &x);
            }
            for _ in 0..j {
                p = mul(&p, &xd);
            }
            for k in 0..N {
                out[k] += p[k];
            }
        }
        out
    }
}

/// Product of two polynomials in y, truncated to degree < N (never reached by the callers).
fn mul<D: DualNum<Primitive = f64> + Copy>(p: &[D; N], q: &[D; N]) -> [D; N] {
    let mut r = [D::from(0.0); N];
    for i in 0..N {
        for j in 0..N - i {
            r[i + j] += p[i] * q[j];
        }
    }
    r
}

/// F_n = ∬ F̂n dA, M_b = ∬ F̂n y dA, T/μ = ∬ F̂n r dA over the compressed region.
fn forces<D: DualNum<Primitive = f64> + Copy>(
    ann: &Annulus,
    st: &Stress,
    [a, b, ad, bd]: [D; 4],
) -> ([D; 3], ContactState) {
    let m = ann.moments::<D, N>(a, b);
    let p = st.y_coefficients(a, b, ad, bd);
    let zero = D::from(0.0);
    let (mut f, mut mb, mut t) = (zero, zero, zero);
    for (k, pk) in p.iter().take(N - 1).enumerate() {
        f += *pk * m.area[k];
        mb += *pk * m.area[k + 1];
        t += *pk * m.radial[k];
    }
    ([f, mb, t], m.state)
}

fn forces_f64(ann: &Annulus, st: &Stress, v: [f64; 4]) -> [f64; 3] {
    forces(ann, st, v).0
}

/// Full-contact scales of F_n, M_b, T: Σ|c| (|a| + |b|R_o)^i (|ȧ| + |ḃ|R_o)^j × area (× R_o).
fn scales(ann: &Annulus, st: &Stress, [a, b, ad, bd]: [f64; 4]) -> [f64; 3] {
    let s = st.abs_scale(
        a.abs() + b.abs() * ann.r_out,
        ad.abs() + bd.abs() * ann.r_out,
    );
    let f = s * ann.area();
    [f, f * ann.r_out, f * ann.r_out]
}

// ---------------------------------------------------------------------------------------------
// the independent reference: adaptive quadrature of the compression-only stress

/// The testkit's independent adaptive quadrature (testkit/src/quadrature.rs) on an [`Annulus`].
struct Reference(CutAnnulusQuadrature);

impl Reference {
    fn new() -> Reference {
        Reference(CutAnnulusQuadrature::new())
    }

    fn integrate<const K: usize>(
        &self,
        ann: &Annulus,
        a: f64,
        b: f64,
        g: &dyn Fn(f64, f64) -> [f64; K],
        tol: [f64; K],
    ) -> [f64; K] {
        self.0.integrate((ann.r_in, ann.r_out), a, b, g, tol)
    }

    /// F_n, M_b, T/μ of the compression-only stress.
    fn forces(&self, ann: &Annulus, st: &Stress, [a, b, ad, bd]: [f64; 4]) -> [f64; 3] {
        let g = |r: f64, s: f64| {
            let y = r * s;
            let p = st.eval(a - b * y, ad - bd * y);
            [p * r, p * r * y, p * r * r]
        };
        let sc = scales(ann, st, [a, b, ad, bd]);
        self.integrate(ann, a, b, &g, sc.map(|v| 1e-15 * v))
    }
}

/// The corrected Eqs. 11–13 (docs/errata.md) for F̂n = K0 + K1 x + K2 x² + K3 x³ over the whole
/// annulus: F_n, M_b, T/μ.
fn eq11_13(ann: &Annulus, k: [f64; 4], a: f64, b: f64) -> [f64; 3] {
    let ak = |n: i32| PI * (ann.r_out.powi(n) - ann.r_in.powi(n));
    let (a2, a3, a4, a5, a6) = (ak(2), ak(3), ak(4), ak(5), ak(6));
    let [k0, k1, k2, k3] = k;
    let fn_ = k0 * a2
        + k1 * a2 * a
        + a2 * a * a * (k2 + k3 * a)
        + 0.25 * a4 * b * b * (k2 + 3.0 * k3 * a);
    let mb = -a4 * b * (0.25 * k1 + 0.5 * k2 * a)
        - 0.75 * k3 * a4 * a * a * b
        - 0.125 * k3 * a6 * b * b * b;
    let t = 2.0 / 3.0 * a3 * (k0 + k1 * a)
        + 2.0 / 3.0 * a3 * a * a * (k2 + k3 * a)
        + 0.2 * a5 * b * b * (k2 + 3.0 * k3 * a);
    [fn_, mb, t]
}

fn cubic(k: [f64; 4]) -> Stress {
    Stress {
        terms: (0..4).map(|i| (i as u32, 0, k[i])).collect(),
    }
}

/// A random annulus, yaw difference b and chord position η = a/(|b| R_o) of the given kind,
/// rates, and a random stress of degree ≤ 5.
struct Case {
    ann: Annulus,
    v: [f64; 4],
    stress: Stress,
}

#[derive(Clone, Copy, Debug)]
enum Kind {
    Full,
    Separated,
    BothCut,
    OuterOnly,
    NearOuter,
    NearInner,
    Special,
}

fn random_case(rng: &mut Rng, kind: Kind, i: usize) -> Case {
    let ro = rng.range(2.0, 12.0);
    let ri = if i.is_multiple_of(11) {
        0.0
    } else {
        ro * rng.range(0.1, 0.85)
    };
    let ann = Annulus::new(ri, ro);
    let rho = ri / ro;
    let b = sign(rng) * 10f64.powf(rng.range(-5.0, -1.0));
    let eta = match kind {
        Kind::Full => rng.range(1.0, 2.0),
        Kind::Separated => -rng.range(1.0, 2.0),
        Kind::BothCut => rng.range(-rho, rho),
        Kind::OuterOnly => sign(rng) * rng.range(rho, 1.0),
        Kind::NearOuter => sign(rng) * (1.0 - 10f64.powf(rng.range(-10.0, -2.0))),
        Kind::NearInner => sign(rng) * rho * (1.0 + sign(rng) * 10f64.powf(rng.range(-10.0, -2.0))),
        Kind::Special => [0.0, 1.0, -1.0, rho, -rho][i % 5],
    };
    let a = eta * b.abs() * ro;
    let xs = b.abs() * ro;
    let ad = rng.range(-1.0, 1.0) * xs * 300.0;
    let bd = rng.range(-1.0, 1.0) * b.abs() * 300.0;
    let deg = (i % 6) as u32;
    let stress = Stress::random(rng, deg, !i.is_multiple_of(3), xs, 300.0 * xs);
    Case {
        ann,
        v: [a, b, ad, bd],
        stress,
    }
}

fn assert_close(what: &str, got: f64, want: f64, scale: f64, rel: f64, abs: f64) -> f64 {
    let err = (got - want).abs();
    let tol = (rel * want.abs()).max(abs * scale);
    assert!(
        err <= tol,
        "{what}: got {got:e}, want {want:e} (error {err:e}, scale {scale:e})"
    );
    err / scale
}

// ---------------------------------------------------------------------------------------------

#[test]
fn reference_quadrature_reproduces_the_closed_forms() {
    // full contact: the paper's corrected Eqs. 11–13; the reference must be good to ~1e-14
    let q = Reference::new();
    let mut rng = Rng(0x1998_0011);
    for _ in 0..30 {
        let ro = rng.range(2.0, 12.0);
        let ann = Annulus::new(ro * rng.range(0.0, 0.9), ro);
        let b = sign(&mut rng) * 10f64.powf(rng.range(-5.0, -1.0));
        let a = b.abs() * ro * rng.range(1.0, 3.0);
        let x = a + b.abs() * ro;
        let k = [
            1.0,
            1.0 / x,
            rng.range(-1.0, 1.0) / x / x,
            rng.range(0.0, 1.0) / x.powi(3),
        ];
        let want = eq11_13(&ann, k, a, b);
        let got = q.forces(&ann, &cubic(k), [a, b, 0.0, 0.0]);
        let sc = scales(&ann, &cubic(k), [a, b, 0.0, 0.0]);
        for i in 0..3 {
            assert_close(
                "reference vs Eqs. 11-13",
                got[i],
                want[i],
                sc[i],
                0.0,
                1e-14,
            );
        }
    }
    // half contact (a = 0) of a constant stress: area/2, ∬_{y<0} y dA = −(2/3)(R_o³ − R_i³),
    // ∬_{half} r dA = (π/3)(R_o³ − R_i³)
    let ann = Annulus::new(5.5, 9.5);
    let cube = 9.5f64.powi(3) - 5.5f64.powi(3);
    let got = q.forces(&ann, &cubic([1.0, 0.0, 0.0, 0.0]), [0.0, 1e-3, 0.0, 0.0]);
    let want = [0.5 * ann.area(), -2.0 / 3.0 * cube, PI / 3.0 * cube];
    for i in 0..3 {
        assert!((got[i] - want[i]).abs() < 1e-14 * want[i].abs(), "{i}");
    }
}

#[test]
fn forces_match_adaptive_quadrature() {
    let q = Reference::new();
    let mut rng = Rng(0x5eed_c0de);
    let kinds = [
        (Kind::Full, 40),
        (Kind::Separated, 40),
        (Kind::BothCut, 120),
        (Kind::OuterOnly, 120),
        (Kind::NearOuter, 60),
        (Kind::NearInner, 60),
        (Kind::Special, 20),
    ];
    let mut counts = [0usize; 3];
    let mut worst = [0.0f64; 3];
    let mut worst_rel = [0.0f64; 3];
    let mut n = 0;
    for (kind, count) in kinds {
        for i in 0..count {
            let c = random_case(&mut rng, kind, i);
            let (got, state) = forces(&c.ann, &c.stress, c.v);
            let want = q.forces(&c.ann, &c.stress, c.v);
            let sc = scales(&c.ann, &c.stress, c.v);
            counts[state as usize] += 1;
            for k in 0..3 {
                let what = format!("{kind:?} #{i} {state:?} {:?} [{k}]", c.v);
                let e = assert_close(&what, got[k], want[k], sc[k], 1e-10, 1e-12);
                worst[k] = worst[k].max(e);
                if want[k].abs() > 1e-3 * sc[k] {
                    worst_rel[k] = worst_rel[k].max((got[k] - want[k]).abs() / want[k].abs());
                }
            }
            if state == ContactState::Separated {
                assert_eq!(got, [0.0; 3]);
            }
            n += 1;
        }
    }
    assert!(n >= 200);
    // every regime is exercised (Full, Partial, Separated)
    assert!(counts.iter().all(|&c| c >= 40), "states {counts:?}");
    eprintln!(
        "{n} points, states [full, partial, separated] {counts:?}; worst error / full-contact \
         scale: F_n {:.1e}, M_b {:.1e}, T {:.1e}; worst relative error where |value| > 1e-3 \
         scale: {:.1e}, {:.1e}, {:.1e}",
        worst[0], worst[1], worst[2], worst_rel[0], worst_rel[1], worst_rel[2]
    );
}

/// The cap {y > c} of the disk of radius R (c ≥ R/2), by a 1-D quadrature that is accurate
/// relative to the (small) result: y = R − t, t = δv² (δ = R − c, exact), so the half-chord
/// w = v√(δ(2R − δv²)) carries no cancellation; the r-weight is the chord integral
/// G(y) = ∫_{−w}^{w} √(y² + z²) dz by Gauss–Legendre in z/w. Returns (∬ y^k dA, ∬ y^k r dA).
fn disk_cap_reference(r: f64, c: f64) -> ([f64; N], [f64; N]) {
    let gl = gauss_legendre(40);
    let delta = r - c;
    let (mut cy, mut cz) = ([0.0; N], [0.0; N]);
    for &(x, wx) in &gl {
        let v = 0.5 * (x + 1.0);
        let t = delta * v * v;
        let y = r - t;
        let w = v * (delta * (2.0 * r - t)).sqrt();
        let g: f64 = gl
            .iter()
            .map(|&(z, wz)| wz * (y * y + w * w * z * z).sqrt())
            .sum::<f64>()
            * w;
        let dy = 0.5 * wx * 2.0 * delta * v; // dt = 2δv dv, dv = dx/2
        let mut yk = 1.0;
        for k in 0..N {
            cy[k] += yk * 2.0 * w * dy;
            cz[k] += yk * g * dy;
            yk *= y;
        }
    }
    (cy, cz)
}

#[test]
fn table_entries_are_relatively_accurate_down_to_small_caps() {
    let ann = Annulus::new(5.5, 9.5);
    let b = 1e-3f64;
    // On the separation side (a < 0, b > 0) the compressed region is the cap y < −c itself:
    // Y_k = (−1)^k Cy_k, Z_k = (−1)^k Cz_k, each checked relative to itself, from the chord at
    // R_i to 1e-12 of R_o from the rim.
    let mut worst = 0.0f64;
    for e in 0..=24 {
        let d = (1.0 - ann.r_in / ann.r_out) * 10f64.powf(-(e as f64) / 2.0);
        let a = -(1.0 - d) * b * ann.r_out;
        let m = ann.moments::<f64, N>(a, b);
        let c = -(a / b); // the chord exactly as the module forms it
        let (cy, cz) = disk_cap_reference(ann.r_out, c);
        for k in 0..N {
            let sign = if k % 2 == 0 { 1.0 } else { -1.0 };
            for (got, want) in [(m.area[k], sign * cy[k]), (m.radial[k], sign * cz[k])] {
                let rel = (got - want).abs() / want.abs();
                worst = worst.max(rel);
                assert!(
                    rel < 1e-13,
                    "k = {k}, d = {d:e}: {got:e} vs {want:e} ({rel:e})"
                );
            }
        }
    }
    eprintln!("cap table entries down to 1e-12 R_o from the rim: worst relative error {worst:.1e}");
    // Everywhere else (both disks cut, near full contact, other sign of b) against the 2-D
    // reference, to 1e-15 of R_o^k × area.
    let q = Reference::new();
    for bb in [1e-3f64, -2e-4] {
        for e in 0..=20 {
            let d = 10f64.powf(-(e as f64) / 2.0);
            for eta in [1.0 - d, -(1.0 - d), 1.0 - 2.0 * d, -(1.0 - 2.0 * d)] {
                let a = eta * bb.abs() * ann.r_out;
                let m = ann.moments::<f64, N>(a, bb);
                let g = |r: f64, s: f64| {
                    let y = r * s;
                    let mut v = [0.0; 2 * N];
                    let mut yk = r;
                    for k in 0..N {
                        v[k] = yk;
                        v[N + k] = yk * r;
                        yk *= y;
                    }
                    v
                };
                let mut big = [0.0; 2 * N];
                for k in 0..N {
                    big[k] = ann.r_out.powi(k as i32) * ann.area();
                    big[N + k] = big[k] * ann.r_out;
                }
                let want = q.integrate(&ann, a, bb, &g, big.map(|v| 1e-16 * v));
                for k in 0..N {
                    for (j, got) in [(k, m.area[k]), (N + k, m.radial[k])] {
                        let err = (got - want[j]).abs();
                        assert!(
                            err < 1e-15 * big[j],
                            "k = {k}, b = {bb}, a = {a:e}: {err:e}"
                        );
                    }
                }
            }
        }
    }
}

#[test]
fn full_contact_is_the_closed_form() {
    // In full contact the table is the whole annulus: assembled, it gives the corrected
    // Eqs. 11–13 to rounding; and the partial-contact branch converges to it as the chord leaves
    // the rim (δ^{3/2} with a non-zero stress at the chord).
    let mut rng = Rng(0x0011_0013);
    for _ in 0..50 {
        let ro = rng.range(2.0, 12.0);
        let ann = Annulus::new(ro * rng.range(0.0, 0.9), ro);
        let b = sign(&mut rng) * 10f64.powf(rng.range(-5.0, -1.0));
        let x = b.abs() * ro;
        let k = [
            rng.range(0.0, 1.0),
            rng.range(-1.0, 1.0) / x,
            rng.range(-1.0, 1.0) / x / x,
            rng.range(-1.0, 1.0) / x.powi(3),
        ];
        let st = cubic(k);
        // (at η = 1 to rounding the state may be either; the forms agree there)
        for eta in [1.0, 1.0 + 1e-12, 1.3, 7.0] {
            let a = eta * x;
            let (got, state) = forces(&ann, &st, [a, b, 0.0, 0.0]);
            assert!(state == ContactState::Full || eta == 1.0);
            let want = eq11_13(&ann, k, a, b);
            let sc = scales(&ann, &st, [a, b, 0.0, 0.0]);
            for i in 0..3 {
                assert_close(
                    "full contact vs Eqs. 11-13",
                    got[i],
                    want[i],
                    sc[i],
                    0.0,
                    1e-14,
                );
            }
        }
        let full = eq11_13(&ann, k, x, b);
        let sc = scales(&ann, &st, [x, b, 0.0, 0.0]);
        for e in [4, 6, 8, 10, 12] {
            let d = 10f64.powi(-e);
            let (got, state) = forces(&ann, &st, [(1.0 - d) * x, b, 0.0, 0.0]);
            assert_eq!(state, ContactState::Partial);
            for i in 0..3 {
                let bound = 10.0 * d.powf(1.5) + 3.0 * d + 1e-14;
                assert_close("partial → full", got[i], full[i], sc[i], 0.0, bound);
            }
        }
    }
}

#[test]
fn full_separation_is_exactly_zero_and_never_nan() {
    let ann = Annulus::new(5.5, 9.5);
    let st = cubic([1.0, 900.0, 1200.0, 9e5]);
    let sep: [(f64, f64); 5] = [
        (-1e-3, 0.0),
        (0.0, 0.0),
        (-9.5e-4, 1e-4),
        (-9.5e-4, -1e-4),
        (-1e-300, 1e-310),
    ];
    let m = ann.moments::<Dual64, N>(Dual64::new(f64::NEG_INFINITY, 1.0), Dual64::new(1.0, 1.0));
    assert_eq!(m.state, ContactState::Separated);
    assert!(m
        .area
        .iter()
        .chain(m.radial.iter())
        .all(|v| (v.re, v.eps) == (0.0, 0.0)));
    for (a, b) in sep {
        assert_eq!(ann.state(a, b), ContactState::Separated, "{a} {b}");
        let d = |v: f64, e: f64| Dual64::new(v, e);
        let (f, _) = forces(&ann, &st, [d(a, 1.0), d(b, 1.0), d(1.0, 1.0), d(1.0, 1.0)]);
        for v in f {
            assert_eq!((v.re, v.eps), (0.0, 0.0), "{a} {b}");
        }
        let m = ann.moments::<f64, N>(a, b);
        assert_eq!(m.fraction(&ann), 0.0);
    }
    // the other limits: b = 0 or tiny with a > 0 is full contact, finite
    for (a, b) in [(1e-3, 0.0), (1e-3, -0.0), (1e-3, 1e-300), (1e-300, 1e-310)] {
        assert_eq!(ann.state(a, b), ContactState::Full);
        let (f, _) = forces(&ann, &st, [a, b, 0.0, 0.0]);
        assert!(f.iter().all(|v| v.is_finite()));
        assert_eq!(ann.moments::<f64, N>(a, b).fraction(&ann), 1.0);
    }
    // the chord through the centre (c = 0), with and without an inner radius, values and
    // derivatives finite; half the annulus in contact
    for ann in [Annulus::new(5.5, 9.5), Annulus::new(0.0, 9.5)] {
        let one = |v: f64| Dual2_64::new(v, 1.0, 0.0);
        let m = ann.moments::<Dual2_64, N>(one(0.0), one(1e-3));
        assert_eq!(m.state, ContactState::Partial);
        for v in m.area.iter().chain(m.radial.iter()) {
            assert!(
                v.re.is_finite() && v.v1.is_finite() && v.v2.is_finite(),
                "{v:?}"
            );
        }
        assert!((m.fraction(&ann).re - 0.5).abs() < 1e-15);
    }
}

#[test]
fn contact_fraction_in_unit_interval_and_integrals_non_negative() {
    // a stress that is non-negative in compression: Σ K_i x^i (K_i ≥ 0) + Σ C_j ẋ^{2j} x (C_j ≥ 0)
    let mut rng = Rng(0xfac7_0001);
    let mut n_partial = 0;
    for i in 0..600 {
        let kind = [
            Kind::Full,
            Kind::Separated,
            Kind::BothCut,
            Kind::OuterOnly,
            Kind::NearOuter,
            Kind::NearInner,
            Kind::Special,
        ][i % 7];
        let c = random_case(&mut rng, kind, i);
        let xs = c.v[1].abs() * c.ann.r_out;
        let xds = 300.0 * xs;
        let mut terms: Vec<(u32, u32, f64)> = (0..4)
            .map(|k| (k, 0, rng.range(0.0, 1.0) / xs.powi(k as i32)))
            .collect();
        terms.push((1, 2, rng.range(0.0, 1.0) / (xs * xds * xds)));
        let st = Stress { terms };
        let m = c.ann.moments::<f64, N>(c.v[0], c.v[1]);
        let phi = m.fraction(&c.ann);
        assert!((0.0..=1.0).contains(&phi), "fraction {phi} at {:?}", c.v);
        match m.state {
            ContactState::Full => assert_eq!(phi, 1.0),
            ContactState::Separated => assert_eq!(phi, 0.0),
            ContactState::Partial => n_partial += 1,
        }
        let (f, _) = forces(&c.ann, &st, c.v);
        assert!(
            f[0] >= 0.0 && f[2] >= 0.0,
            "F_n {:e}, T {:e} at {:?}",
            f[0],
            f[2],
            c.v
        );
        // T ≥ R_i F_n and T ≤ R_o F_n (r between the radii on the contact)
        assert!(
            f[2] >= c.ann.r_in * f[0] * (1.0 - 1e-13) && f[2] <= c.ann.r_out * f[0] * (1.0 + 1e-13)
        );
    }
    assert!(n_partial > 300);
}

#[test]
fn mirror_symmetry() {
    // (a, b, ȧ, ḃ) → (a, −b, ȧ, −ḃ) is the reflection y → −y: F_n and T keep, M_b flips
    let mut rng = Rng(0x0123_4567);
    for i in 0..200 {
        let kind = [
            Kind::BothCut,
            Kind::OuterOnly,
            Kind::NearOuter,
            Kind::NearInner,
        ][i % 4];
        let c = random_case(&mut rng, kind, i);
        let [a, b, ad, bd] = c.v;
        let f1 = forces_f64(&c.ann, &c.stress, c.v);
        let f2 = forces_f64(&c.ann, &c.stress, [a, -b, ad, -bd]);
        let sc = scales(&c.ann, &c.stress, c.v);
        for (k, sign) in [(0, 1.0), (1, -1.0), (2, 1.0)] {
            assert!(
                (f1[k] - sign * f2[k]).abs() <= 1e-15 * sc[k],
                "{k}: {f1:?} {f2:?}"
            );
        }
    }
}

/// F_n, M_b, T and their derivatives along `dir` in (a, b, ȧ, ḃ) from a Dual64.
fn forces_dual(ann: &Annulus, st: &Stress, v: [f64; 4], dir: [f64; 4]) -> ([f64; 3], [f64; 3]) {
    let d: [Dual64; 4] = std::array::from_fn(|i| Dual64::new(v[i], dir[i]));
    let (f, _) = forces(ann, st, d);
    (f.map(|x| x.re), f.map(|x| x.eps))
}

/// Central difference along `dir` with step `h`, Richardson-extrapolated (error O(h⁴)).
fn central_difference(ann: &Annulus, st: &Stress, v: [f64; 4], dir: [f64; 4], h: f64) -> [f64; 3] {
    let at = |t: f64| forces_f64(ann, st, std::array::from_fn(|i| v[i] + t * dir[i]));
    let cd = |h: f64| {
        let (p, m) = (at(h), at(-h));
        [0, 1, 2].map(|k| (p[k] - m[k]) / (2.0 * h))
    };
    let (c1, c2) = (cd(h), cd(0.5 * h));
    [0, 1, 2].map(|k| (4.0 * c2[k] - c1[k]) / 3.0)
}

/// Distance in η = a/(|b| R_o) to the nearest place where the moments are not smooth.
fn boundary_distance(ann: &Annulus, v: [f64; 4]) -> f64 {
    let eta = v[0] / (v[1].abs() * ann.r_out);
    let rho = ann.r_in / ann.r_out;
    [1.0, -1.0, rho, -rho]
        .iter()
        .map(|e| (eta - e).abs())
        .fold(f64::INFINITY, f64::min)
}

#[test]
fn dual_derivatives_match_central_differences_in_partial_contact() {
    let mut rng = Rng(0xd1ff_0001);
    let mut checked = 0;
    let mut worst = 0.0f64;
    let mut i = 0;
    while checked < 150 {
        let kind = [Kind::BothCut, Kind::OuterOnly][i % 2];
        let c = random_case(&mut rng, kind, i);
        i += 1;
        if c.ann.state(c.v[0], c.v[1]) != ContactState::Partial
            || boundary_distance(&c.ann, c.v) < 0.02
        {
            continue;
        }
        checked += 1;
        let sc = scales(&c.ann, &c.stress, c.v);
        // unit steps in each variable, scaled to its size: x ~ |b| R_o, yaw ~ |b|, rates likewise
        let [a, b, ad, bd] = c.v;
        let units = [
            b.abs() * c.ann.r_out,
            b.abs(),
            ad.abs() + bd.abs() * c.ann.r_out,
            bd.abs(),
        ];
        let _ = a;
        for var in 0..4 {
            let mut dir = [0.0; 4];
            dir[var] = units[var];
            let (_, dual) = forces_dual(&c.ann, &c.stress, c.v, dir);
            let fd = central_difference(&c.ann, &c.stress, c.v, dir, 1e-3);
            for k in 0..3 {
                let err = (dual[k] - fd[k]).abs() / sc[k];
                worst = worst.max(err);
                assert!(
                    err < 1e-9,
                    "var {var}, output {k} at {:?}: dual {:e}, fd {:e}",
                    c.v,
                    dual[k],
                    fd[k]
                );
            }
        }
        // second derivatives (Dual2) in a against central differences of the first (Dual64)
        let d2: [Dual2_64; 4] = std::array::from_fn(|j| {
            Dual2_64::new(c.v[j], if j == 0 { units[0] } else { 0.0 }, 0.0)
        });
        let (f2, _) = forces(&c.ann, &c.stress, d2);
        let da = [units[0], 0.0, 0.0, 0.0];
        let cd = |h: f64| {
            let (_, dp) = forces_dual(&c.ann, &c.stress, [a + h * units[0], b, ad, bd], da);
            let (_, dm) = forces_dual(&c.ann, &c.stress, [a - h * units[0], b, ad, bd], da);
            [0, 1, 2].map(|k| (dp[k] - dm[k]) / (2.0 * h))
        };
        let (c1, c2) = (cd(1e-3), cd(5e-4));
        for k in 0..3 {
            let fd = (4.0 * c2[k] - c1[k]) / 3.0;
            let err = (f2[k].v2 - fd).abs() / sc[k];
            assert!(
                err < 1e-6,
                "second derivative, output {k} at {:?}: {:e} vs {fd:e}",
                c.v,
                f2[k].v2
            );
        }
    }
    eprintln!(
        "{checked} partial-contact points: worst |dual − central difference| / scale {worst:.1e}"
    );
}

/// Values and η-derivatives (η = a/(|b| R_o) at fixed b, ȧ, ḃ) at η, for D = Dual64 / Dual2_64.
fn along_eta(ann: &Annulus, st: &Stress, v: [f64; 4], eta: f64) -> ([f64; 3], [f64; 3], [f64; 3]) {
    let unit = v[1].abs() * ann.r_out;
    let d: [Dual2_64; 4] = std::array::from_fn(|i| {
        if i == 0 {
            Dual2_64::new(eta * unit, unit, 0.0)
        } else {
            Dual2_64::new(v[i], 0.0, 0.0)
        }
    });
    let (f, _) = forces(ann, st, d);
    (f.map(|x| x.re), f.map(|x| x.v1), f.map(|x| x.v2))
}

#[test]
fn forces_are_c1_across_every_contact_boundary() {
    // At each place where the moments change form — full/partial (η = 1), partial/separated
    // (η = −1), the inner circle (η = ±R_i/R_o), the chord through the centre (η = 0) and the
    // switch to the small-cap series — the values and first derivatives from the two sides agree:
    // value jumps are what the slope explains, derivative jumps shrink like √ε.
    let mut rng = Rng(0xc1c1_0001);
    for i in 0..40 {
        let c = random_case(&mut rng, Kind::BothCut, i + 1);
        let rho = c.ann.r_in / c.ann.r_out;
        let switch = 1.0 / (1.0f64 + 1.0 / 16.0).sqrt(); // t = w/c = 1/4 on the outer circle
        let sc = scales(&c.ann, &c.stress, c.v);
        for eta_b in [
            1.0,
            -1.0,
            rho,
            -rho,
            0.0,
            switch,
            -switch,
            rho * switch,
            -rho * switch,
        ] {
            if eta_b.abs() == rho * switch && rho == 0.0 {
                continue;
            }
            for e in [4, 6, 8, 10] {
                let eps = 10f64.powi(-e);
                let (fp, dp, _) = along_eta(&c.ann, &c.stress, c.v, eta_b + eps);
                let (fm, dm, _) = along_eta(&c.ann, &c.stress, c.v, eta_b - eps);
                for k in 0..3 {
                    let slope = dp[k].abs() + dm[k].abs();
                    assert!(
                        (fp[k] - fm[k]).abs() <= 2.0 * eps * slope + 1e-14 * sc[k],
                        "value jump at η = {eta_b} ± {eps:e}, output {k}"
                    );
                    let bound = 20.0 * eps.sqrt() / (1.0 - rho * rho) * sc[k] + 1e-11 * sc[k];
                    assert!(
                        (dp[k] - dm[k]).abs() <= bound,
                        "derivative jump at η = {eta_b} ± {eps:e}, output {k}: {:e} vs {:e}",
                        dp[k],
                        dm[k]
                    );
                }
            }
        }
    }
}

#[test]
fn order_of_continuity_at_the_rim() {
    // The stress at the chord decides the order: with F̂n(0) = K0 ≠ 0 the partial-contact force
    // differs from the full-contact one by ∝ δ^{3/2}, so the second derivative grows like δ^{−1/2}
    // (C¹, not C²); with F̂n(0) = 0 the difference is ∝ δ^{5/2} and the forces are C².
    let ann = Annulus::new(5.5, 9.5);
    let v = [0.0, 2e-4, 0.0, 0.0];
    let x = 2e-4 * 9.5;
    let with_k0 = cubic([1.0, 900.0, 1200.0, 9e5]);
    let without = cubic([0.0, 1.0 / x, 1.0 / x / x, 1.0 / x.powi(3)]);
    let (_, _, full_k0) = along_eta(&ann, &with_k0, v, 1.0 + 1e-12);
    let (_, _, full_0) = along_eta(&ann, &without, v, 1.0 + 1e-12);
    let mut prev = 0.0;
    for e in [4, 6, 8, 10] {
        let d = 10f64.powi(-e);
        let (_, _, p_k0) = along_eta(&ann, &with_k0, v, 1.0 - d);
        let (_, _, p_0) = along_eta(&ann, &without, v, 1.0 - d);
        let jump_k0 = (p_k0[0] - full_k0[0]).abs();
        let jump_0 = (p_0[0] - full_0[0]).abs() / full_0[0].abs();
        // the jump in F_n'' is K0 × d(chord length)/dη ∝ d^{−1/2}: ×10 per factor 100 in d
        if prev > 0.0 {
            let ratio = jump_k0 / prev;
            assert!((ratio - 10.0).abs() < 0.5, "d = {d:e}: ratio {ratio}");
        }
        prev = jump_k0;
        // without K0 the second derivative is continuous: jump → 0 like d^{1/2}
        assert!(
            jump_0 < 3.0 * d.sqrt(),
            "d = {d:e}: relative jump {jump_0:e}"
        );
    }
}

#[test]
fn compressed_fraction_equals_the_table_s() {
    // Annulus::compressed_fraction (cap areas only) is the table's Y_0 / area, with derivatives
    let mut rng = Rng(0xf4ac_0002);
    for i in 0..300 {
        let kind = [
            Kind::Full,
            Kind::Separated,
            Kind::BothCut,
            Kind::OuterOnly,
            Kind::NearOuter,
            Kind::NearInner,
            Kind::Special,
        ][i % 7];
        let c = random_case(&mut rng, kind, i);
        let (a, b) = (Dual64::new(c.v[0], 1.0), Dual64::new(c.v[1], 0.3));
        let f = c.ann.compressed_fraction(a, b);
        let t = c.ann.moments::<Dual64, N>(a, b).fraction(&c.ann);
        assert!((f.re - t.re).abs() <= 1e-15, "{:?}: {f:?} vs {t:?}", c.v);
        let scale = t.eps.abs().max(1.0 / c.v[1].abs() / c.ann.r_out);
        assert!(
            (f.eps - t.eps).abs() <= 1e-12 * scale,
            "{:?}: {f:?} vs {t:?}",
            c.v
        );
        assert!((0.0..=1.0).contains(&f.re));
    }
}
