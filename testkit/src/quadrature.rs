//! An independent reference for the compression-only contact: 2-D adaptive quadrature over
//! the part of an annulus R_i ≤ r ≤ R_o where the local compression x = a − b r sinθ is
//! positive. It knows nothing of caps, mirrors or chords (runtime/src/cut_annulus.rs): for each
//! θ the radial integral runs over the part of [R_i, R_o] with x > 0 (an interval, found from
//! the sign of b sinθ), with Gauss–Legendre exact for the polynomial integrand; the θ integral
//! is adaptive Gauss–Legendre (16 nodes, interval against its halves, bisection), split where
//! the line x = 0 meets the circles r = R_i, R_o (where the θ-integrand has a kink), in the
//! variable u with sinθ = ±sin u so that nodes near sinθ = 0 keep full relative precision.
//! Its own accuracy is checked against the paper's closed forms in runtime/tests/cut_annulus.rs.

use std::f64::consts::PI;

/// Gauss–Legendre nodes and weights on [-1, 1] (Newton on P_n).
pub fn gauss_legendre(n: usize) -> Vec<(f64, f64)> {
    let mut out = Vec::with_capacity(n);
    for i in 0..n {
        let mut x = (PI * (i as f64 + 0.75) / (n as f64 + 0.5)).cos();
        let mut dp = 0.0;
        for _ in 0..100 {
            let (mut p0, mut p1) = (1.0, x);
            for k in 2..=n {
                let p2 = ((2 * k - 1) as f64 * x * p1 - (k - 1) as f64 * p0) / k as f64;
                p0 = p1;
                p1 = p2;
            }
            dp = n as f64 * (x * p1 - p0) / (x * x - 1.0);
            let dx = p1 / dp;
            x -= dx;
            if dx.abs() < 1e-16 {
                break;
            }
        }
        out.push((x, 2.0 / ((1.0 - x * x) * dp * dp)));
    }
    out
}

pub struct CutAnnulusQuadrature {
    /// θ rule (adaptive).
    theta: Vec<(f64, f64)>,
    /// radial rule: exact for polynomials of degree ≤ 2·12 − 1 in r.
    radial: Vec<(f64, f64)>,
}

impl Default for CutAnnulusQuadrature {
    fn default() -> Self {
        Self::new()
    }
}

impl CutAnnulusQuadrature {
    /// 16-node adaptive rule in θ, 12-node radial rule.
    pub fn new() -> CutAnnulusQuadrature {
        CutAnnulusQuadrature {
            theta: gauss_legendre(16),
            radial: gauss_legendre(12),
        }
    }

    /// ∫ g(r, sinθ) dr over {R_i ≤ r ≤ R_o, a − b r sinθ > 0}, g a vector of polynomials in r.
    fn ray<const K: usize>(
        &self,
        ann: (f64, f64),
        a: f64,
        b: f64,
        s: f64,
        g: &dyn Fn(f64, f64) -> [f64; K],
    ) -> [f64; K] {
        let bs = b * s;
        let (mut lo, mut hi) = (ann.0, ann.1);
        if bs > 0.0 {
            hi = hi.min(a / bs);
        } else if bs < 0.0 {
            lo = lo.max(a / bs);
        } else if a <= 0.0 {
            hi = lo;
        }
        let mut out = [0.0; K];
        if hi <= lo {
            return out;
        }
        let (hw, mid) = (0.5 * (hi - lo), 0.5 * (hi + lo));
        for &(x, w) in &self.radial {
            let v = g(mid + hw * x, s);
            for k in 0..K {
                out[k] += w * hw * v[k];
            }
        }
        out
    }

    fn rule<const K: usize>(&self, f: &dyn Fn(f64) -> [f64; K], lo: f64, hi: f64) -> [f64; K] {
        let (hw, mid) = (0.5 * (hi - lo), 0.5 * (hi + lo));
        let mut out = [0.0; K];
        for &(x, w) in &self.theta {
            let v = f(mid + hw * x);
            for k in 0..K {
                out[k] += w * hw * v[k];
            }
        }
        out
    }

    #[allow(clippy::too_many_arguments)]
    fn adapt<const K: usize>(
        &self,
        f: &dyn Fn(f64) -> [f64; K],
        lo: f64,
        hi: f64,
        whole: [f64; K],
        tol: &[f64; K],
        depth: u32,
        evals: &mut usize,
    ) -> [f64; K] {
        let mid = 0.5 * (lo + hi);
        let (l, r) = (self.rule(f, lo, mid), self.rule(f, mid, hi));
        *evals += 2;
        let mut out = [0.0; K];
        let mut ok = true;
        for k in 0..K {
            out[k] = l[k] + r[k];
            let floor = 4e-16 * (l[k].abs() + r[k].abs());
            ok &= (out[k] - whole[k]).abs() <= tol[k].max(floor);
        }
        if ok {
            return out;
        }
        assert!(
            depth < 40 && *evals < 1_000_000,
            "reference quadrature did not converge on [{lo}, {hi}]: {out:?} vs {whole:?}, tol {tol:?}"
        );
        let half = tol.map(|t| 0.5 * t);
        let l = self.adapt(f, lo, mid, l, &half, depth + 1, evals);
        let r = self.adapt(f, mid, hi, r, &half, depth + 1, evals);
        let mut out = [0.0; K];
        for k in 0..K {
            out[k] = l[k] + r[k];
        }
        out
    }

    /// ∬_{x>0} g dA over the annulus `ann = (R_i, R_o)` where x = a − b r sinθ > 0; `g(r, sinθ)`
    /// returns r·(integrand), polynomials in r of degree ≤ 23 (the radial rule is exact for
    /// them); `tol`: absolute tolerances on the whole integrals. Panics if the θ rule does not
    /// converge within 40 bisections or 10⁶ evaluations.
    pub fn integrate<const K: usize>(
        &self,
        ann: (f64, f64),
        a: f64,
        b: f64,
        g: &dyn Fn(f64, f64) -> [f64; K],
        tol: [f64; K],
    ) -> [f64; K] {
        // The integrand depends on θ only through s = sinθ, so ∫₀^{2π} dθ = ∫₀^{π/2} du over
        // s = ±sin u, each sign twice (θ = u, π − u and π + u, 2π − u). In u the nodes near s = 0
        // carry full relative precision (θ near π would not). Split where the line
        // a − b r s = 0 meets the circles r = R_i, R_o: s = a/(b r), u = asin|s|.
        let mut cuts = vec![0.0, 0.5 * PI];
        for r in [ann.0, ann.1] {
            if r > 0.0 && b != 0.0 {
                let q = a / (b * r);
                if q.abs() < 1.0 {
                    cuts.push(q.abs().asin());
                }
            }
        }
        cuts.sort_by(f64::total_cmp);
        cuts.dedup();
        let f = |u: f64| {
            let s = u.sin();
            let (p, m) = (self.ray(ann, a, b, s, g), self.ray(ann, a, b, -s, g));
            let mut v = [0.0; K];
            for k in 0..K {
                v[k] = 2.0 * (p[k] + m[k]);
            }
            v
        };
        let mut total = [0.0; K];
        let mut evals = 0;
        for w in cuts.windows(2) {
            if w[1] <= w[0] {
                continue;
            }
            let frac = (w[1] - w[0]) / (0.5 * PI);
            let piece_tol = tol.map(|t| t * frac);
            let whole = self.rule(&f, w[0], w[1]);
            let v = self.adapt(&f, w[0], w[1], whole, &piece_tol, 0, &mut evals);
            for k in 0..K {
                total[k] += v[k];
            }
        }
        total
    }
}
