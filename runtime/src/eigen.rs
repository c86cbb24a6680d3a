//! All eigenvalues of a real nonsymmetric matrix, and eigenvectors of selected eigenvalues.
//!
//! Algorithm (EISPACK `balanc` + `elmhes` + `hqr`, the eigenvalues-only path of EISPACK's `rg`;
//! Golub & Van Loan, *Matrix Computations*, 4th ed., §7.4 and Algs. 7.5.1–7.5.2):
//!
//! 1. Parlett–Reinsch balancing `B = D⁻¹ A D` ([`crate::balance`]);
//! 2. reduction to upper Hessenberg form `H = L B L⁻¹` by stabilized elementary similarity
//!    transformations (Gaussian elimination with partial pivoting, multipliers `|y| ≤ 1`;
//!    EISPACK `elmhes`, Martin & Wilkinson 1968): half the flops of the Householder reduction
//!    (G&VL Alg. 7.4.2), which the tests keep as a reference;
//! 3. Francis implicit double-shift QR steps on the active unreduced block `H[l..=e, l..=e]`:
//!    the shifts are the eigenvalues of the trailing 2 × 2 block, a bulge is chased by 3 × 3
//!    Householder reflectors; a subdiagonal entry is set to zero (deflation) when
//!    `|h_{k,k-1}| ≤ u (|h_{k-1,k-1}| + |h_{kk}|)` with `u` the unit roundoff. After 10, 20, …
//!    iterations without deflation an exceptional (ad hoc) shift breaks cycles; after
//!    [`MAX_ITER_PER_EIGENVALUE`] the solver returns [`EigenError::NoConvergence`] — it never hangs.
//!    Only eigenvalues are wanted, so every reflection is restricted to the active block
//!    (EISPACK `hqr`).
//!
//! The work is O(n³) flops (≈ 5n³/3 for the reduction, ≈ 10n³ for the QR iterations) and uses
//! only the buffers of [`EigenWorkspace`] (no allocation per call once the workspace has the
//! right size). The inner loops run over contiguous row slices of the row-major matrix.
//!
//! Eigenvectors ([`eigenvector`]) come from inverse iteration with complex arithmetic on the
//! original (unbalanced) matrix, `(A − σ I) v_{k+1} = v_k`, σ = λ perturbed by ~1e-10·‖A‖, with
//! a residual check `‖A v − λ v‖∞ ≤ tol · ‖A‖∞ ‖v‖∞`.

use crate::balance::balance;
use nalgebra::{Complex, DMatrix, DVector};

/// Iterations allowed for one eigenvalue (one or two deflations) before giving up.
pub const MAX_ITER_PER_EIGENVALUE: usize = 60;

/// Complex eigenvalue type.
pub type C64 = Complex<f64>;

/// Failure of the eigen solver.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum EigenError {
    /// The matrix has a NaN or infinite entry.
    #[error("matrix entry ({row}, {col}) is {value}: eigenvalues need finite entries")]
    NonFinite { row: usize, col: usize, value: f64 },
    /// The slice length is not n².
    #[error("matrix buffer has length {got}, expected {n}² = {}", n * n)]
    Shape { n: usize, got: usize },
    /// The QR iteration did not deflate within the iteration bound.
    #[error("Francis QR did not converge: {found} of {n} eigenvalues found after {iterations} iterations on the active block ending at row {row}")]
    NoConvergence {
        n: usize,
        found: usize,
        iterations: usize,
        row: usize,
    },
    /// Inverse iteration gave an eigenvector whose residual is too large (λ not an eigenvalue,
    /// or an ill-conditioned / defective eigenvalue).
    #[error("eigenvector of λ = {re:e} {im:+e}i: relative residual {residual:e} exceeds {tol:e}")]
    VectorResidual {
        re: f64,
        im: f64,
        residual: f64,
        tol: f64,
    },
}

/// Reusable buffers of the eigenvalue solver for matrices of one size. `Send + Sync`.
#[derive(Debug, Clone, Default)]
pub struct EigenWorkspace {
    n: usize,
    h: Vec<f64>,
    d: Vec<f64>,
    v: Vec<f64>,
    values: Vec<C64>,
    iterations: usize,
}

impl EigenWorkspace {
    /// Workspace for `n × n` matrices (it resizes itself if given another size).
    pub fn new(n: usize) -> Self {
        let mut ws = EigenWorkspace::default();
        ws.resize(n);
        ws
    }

    fn resize(&mut self, n: usize) {
        if self.n != n || self.h.len() != n * n {
            self.n = n;
            self.h = vec![0.0; n * n];
            self.d = vec![1.0; n];
            self.v = vec![0.0; 2 * n];
            self.values = Vec::with_capacity(n);
        }
    }

    /// All eigenvalues of the row-major `n × n` matrix `a` (balanced first). Complex conjugate
    /// pairs are adjacent, the one with positive imaginary part first; order otherwise follows
    /// deflation (bottom up). `a` is not modified.
    pub fn eigenvalues(&mut self, a: &[f64], n: usize) -> Result<&[C64], EigenError> {
        self.run(a, n, true)?;
        Ok(&self.values)
    }

    /// As [`Self::eigenvalues`] but without the balancing step (for tests of its benefit).
    pub fn eigenvalues_unbalanced(&mut self, a: &[f64], n: usize) -> Result<&[C64], EigenError> {
        self.run(a, n, false)?;
        Ok(&self.values)
    }

    /// Francis double-shift QR iterations of the last solve (diagnostics).
    pub fn iterations(&self) -> usize {
        self.iterations
    }

    /// The balancing scale `d` of the last solve (`B = D⁻¹ A D`).
    pub fn balance_scale(&self) -> &[f64] {
        &self.d
    }

    fn run(&mut self, a: &[f64], n: usize, do_balance: bool) -> Result<(), EigenError> {
        if a.len() != n * n {
            return Err(EigenError::Shape { n, got: a.len() });
        }
        if let Some(k) = a.iter().position(|x| !x.is_finite()) {
            return Err(EigenError::NonFinite {
                row: k / n,
                col: k % n,
                value: a[k],
            });
        }
        self.resize(n);
        self.h.copy_from_slice(a);
        self.values.clear();
        if do_balance {
            balance(&mut self.h, n, &mut self.d);
        } else {
            self.d.fill(1.0);
        }
        elmhes(&mut self.h, n, &mut self.v);
        self.iterations = hqr(&mut self.h, n, &mut self.values)?;
        if let Some(bad) = self
            .values
            .iter()
            .find(|z| !(z.re.is_finite() && z.im.is_finite()))
        {
            // Cannot happen for finite input short of overflow; report rather than return NaN.
            return Err(EigenError::NonFinite {
                row: 0,
                col: 0,
                value: if bad.re.is_finite() { bad.im } else { bad.re },
            });
        }
        Ok(())
    }
}

/// Convenience: eigenvalues of a row-major `n × n` matrix (allocates a workspace).
pub fn eigenvalues(a: &[f64], n: usize) -> Result<Vec<C64>, EigenError> {
    let mut ws = EigenWorkspace::new(n);
    ws.eigenvalues(a, n).map(<[C64]>::to_vec)
}

/// Householder reduction of the row-major `n × n` matrix `a` to upper Hessenberg form in place
/// (`H = Qᵀ A Q`, Golub & Van Loan Alg. 7.4.2); entries below the subdiagonal are set to 0.
/// `buf` is scratch of length ≥ 2n.
#[cfg(test)]
fn hessenberg(a: &mut [f64], n: usize, buf: &mut [f64]) {
    if n < 3 {
        return;
    }
    assert!(buf.len() >= 2 * n, "hessenberg: scratch length");
    for k in 0..n - 2 {
        let (v, w) = buf.split_at_mut(n);
        // x = a[k+1.., k]
        let mut scale = 0.0;
        for i in k + 1..n {
            scale += a[i * n + k].abs();
        }
        if scale == 0.0 {
            continue;
        }
        let mut sigma = 0.0;
        for i in k + 1..n {
            let xi = a[i * n + k] / scale;
            v[i] = xi;
            sigma += xi * xi;
        }
        let norm = sigma.sqrt();
        let alpha = if v[k + 1] >= 0.0 { -norm } else { norm };
        // v = x − α e1 (scaled); vᵀv = 2 (σ − α x1) ... computed directly
        v[k + 1] -= alpha;
        let vtv = sigma - 2.0 * alpha * (v[k + 1] + alpha) + alpha * alpha;
        if vtv == 0.0 {
            continue;
        }
        let beta = 2.0 / vtv;
        // Left: A[k+1.., j] -= β v (vᵀ A[k+1.., j]) for j ≥ k+1 (column k handled below),
        // accumulated row by row (contiguous in row-major storage): w = β Aᵀ v.
        w[k + 1..n].fill(0.0);
        for i in k + 1..n {
            let vi = v[i];
            for (wj, aij) in w[k + 1..n].iter_mut().zip(&a[i * n + k + 1..(i + 1) * n]) {
                *wj += vi * aij;
            }
        }
        for wj in w[k + 1..n].iter_mut() {
            *wj *= beta;
        }
        for i in k + 1..n {
            let vi = v[i];
            for (aij, wj) in a[i * n + k + 1..(i + 1) * n].iter_mut().zip(&w[k + 1..n]) {
                *aij -= wj * vi;
            }
        }
        // Right: A[i, k+1..] -= β (A[i, k+1..] v) vᵀ for all rows.
        for i in 0..n {
            let row = &mut a[i * n..(i + 1) * n];
            let mut s = 0.0;
            for j in k + 1..n {
                s += row[j] * v[j];
            }
            s *= beta;
            for j in k + 1..n {
                row[j] -= s * v[j];
            }
        }
        a[(k + 1) * n + k] = alpha * scale;
        for i in k + 2..n {
            a[i * n + k] = 0.0;
        }
    }
}

/// Reduction of the row-major `n × n` matrix `a` to upper Hessenberg form in place by stabilized
/// elementary similarity transformations (Gaussian elimination with partial pivoting, EISPACK
/// `elmhes`; Martin & Wilkinson, "Similarity reduction of a general matrix to Hessenberg form",
/// Numer. Math. 12 (1968), Handbook for Automatic Computation II/13):
/// for `m = 1 … n−2`, swap row and column `m` with the row `≥ m` of largest `|a_{i,m−1}|`
/// (a permutation similarity), then with the multipliers `y_i = a_{i,m−1} / a_{m,m−1}`
/// (`|y_i| ≤ 1`) form `A ← L A L⁻¹`, `L = I − y e_mᵀ`: row `i > m` loses `y_i` × row `m`, and
/// column `m` gains `Σ_i y_i` × column `i`. Entries below the subdiagonal are set to 0.
/// Half the flops of the Householder reduction (5n³/3 vs 10n³/3, Golub & Van Loan Alg. 7.4.2),
/// the reduction EISPACK's eigenvalue driver `rg` uses before `hqr`; the similarity is the
/// same up to rounding whichever way it is grouped (left and right multiplications commute),
/// so all row operations run first (contiguous axpys), then each row of the column update is
/// one contiguous dot product. `y` is scratch of length ≥ n.
pub(crate) fn elmhes(a: &mut [f64], n: usize, y: &mut [f64]) {
    if n < 3 {
        return;
    }
    assert!(a.len() == n * n && y.len() >= n, "elmhes: buffer length");
    for m in 1..n - 1 {
        // Pivot: the largest |a[i][m-1]| for i ≥ m.
        let mut piv = m;
        let mut x = a[m * n + m - 1];
        for i in m + 1..n {
            let v = a[i * n + m - 1];
            if v.abs() > x.abs() {
                x = v;
                piv = i;
            }
        }
        if x == 0.0 {
            continue;
        }
        if piv != m {
            // Rows piv and m (columns m−1.., the rest of both rows is zero), then columns.
            let (top, bot) = a.split_at_mut(piv * n);
            top[m * n + m - 1..(m + 1) * n].swap_with_slice(&mut bot[m - 1..n]);
            for row in a.chunks_exact_mut(n) {
                row.swap(piv, m);
            }
        }
        // Multipliers; column m−1 below the subdiagonal becomes zero.
        let mut any = false;
        for i in m + 1..n {
            let t = a[i * n + m - 1] / x;
            y[i] = t;
            a[i * n + m - 1] = 0.0;
            any |= t != 0.0;
        }
        if !any {
            continue;
        }
        // Left half: row i −= y_i · row m (columns m..).
        let (top, rest) = a.split_at_mut((m + 1) * n);
        let pivot_row = &top[m * n + m..(m + 1) * n];
        for (row, &yi) in rest.chunks_exact_mut(n).zip(&y[m + 1..n]) {
            if yi != 0.0 {
                for (aij, pj) in row[m..].iter_mut().zip(pivot_row) {
                    *aij -= yi * pj;
                }
            }
        }
        // Right half: column m += Σ_{i>m} y_i · column i, one dot product per row.
        let ys = &y[m + 1..n];
        for row in a.chunks_exact_mut(n) {
            let (head, tail) = row.split_at_mut(m + 1);
            head[m] += dot(tail, ys);
        }
    }
}

/// `Σ a_i b_i` with four partial sums (so the compiler can use packed SSE2 arithmetic).
#[inline]
fn dot(a: &[f64], b: &[f64]) -> f64 {
    let mut acc = [0.0f64; 4];
    let ca = a.chunks_exact(4);
    let cb = b.chunks_exact(4);
    let (ra, rb) = (ca.remainder(), cb.remainder());
    for (x, y) in ca.zip(cb) {
        for k in 0..4 {
            acc[k] += x[k] * y[k];
        }
    }
    let mut s = (acc[0] + acc[2]) + (acc[1] + acc[3]);
    for (x, y) in ra.iter().zip(rb) {
        s += x * y;
    }
    s
}

/// `|p| + |q| + |r|` range in which the bulge vector is used unscaled (`2^∓500`: its squared
/// norm neither overflows nor loses its largest component to underflow).
const SAFE_LO: f64 = 3.054936363499605e-151;
const SAFE_HI: f64 = 3.273390607896142e150;

/// Right (column) application of a 3 × 3 reflector `(x, y, z, q, r)` in EISPACK form to the
/// row segment `c = (c0, c1, c2)`: `p = x c0 + y c1 + z c2`, `c −= p (1, q, r)`; returns the
/// new `c0`.
#[inline(always)]
fn reflect3(c: &mut [f64], (x, y, z, q, r): (f64, f64, f64, f64, f64)) -> f64 {
    let pp = x * c[0] + y * c[1] + z * c[2];
    c[2] -= pp * r;
    c[1] -= pp * q;
    c[0] -= pp;
    c[0]
}

/// [`reflect3`] on columns `k..k+2` of every row of `rows` (whole rows of length `n`).
#[inline(always)]
fn col_reflect3(rows: &mut [f64], n: usize, k: usize, refl: (f64, f64, f64, f64, f64)) {
    for row in rows.chunks_exact_mut(n) {
        reflect3(&mut row[k..k + 3], refl);
    }
}

#[inline]
fn sign(a: f64, b: f64) -> f64 {
    if b >= 0.0 {
        a.abs()
    } else {
        -a.abs()
    }
}

/// Eigenvalues of the row-major upper Hessenberg matrix `h` (destroyed) by the Francis
/// implicit double-shift QR iteration (Golub & Van Loan Alg. 7.5.1–7.5.2, EISPACK `hqr`).
/// Returns the number of double-shift iterations.
///
/// Each bulge-chase step `k` applies one reflector `P_k = I − w uᵀ` (`u = (1, q, r)`,
/// `w = (x, y, z)`) from the left to rows `k..k+2` (columns `k..=e`) and from the right to
/// columns `k..k+2` (rows `l..=min(k+3, e)`), as EISPACK does. Differences that only change
/// rounding: the bulge column `(p, q, r)` is not divided by `|p| + |q| + |r|` unless that sum
/// lies outside `[2^−500, 2^500]` (the scaling only guards `p² + q² + r²` against overflow and
/// underflow), the five reflector coefficients come from the two reciprocals `1/s`, `1/(p+s)`
/// instead of five divisions, and the new bulge column is passed to the next step in registers.
pub(crate) fn hqr(h: &mut [f64], n: usize, out: &mut Vec<C64>) -> Result<usize, EigenError> {
    let eps = f64::EPSILON;
    let idx = |i: usize, j: usize| i * n + j;
    let mut anorm = 0.0;
    for i in 0..n {
        for j in i.saturating_sub(1)..n {
            anorm += h[idx(i, j)].abs();
        }
    }
    let mut t = 0.0; // accumulated exceptional shifts
    let mut its = 0usize;
    let mut total = 0usize;
    let mut nn = n as isize - 1;
    let (mut p, mut q, mut r);
    let (mut x, mut y, mut z, mut w);
    while nn >= 0 {
        let e = nn as usize;
        // Look for a single small subdiagonal element.
        let mut l = e;
        while l >= 1 {
            let mut s = h[idx(l - 1, l - 1)].abs() + h[idx(l, l)].abs();
            if s == 0.0 {
                s = anorm;
            }
            if h[idx(l, l - 1)].abs() <= eps * s {
                h[idx(l, l - 1)] = 0.0;
                break;
            }
            l -= 1;
        }
        x = h[idx(e, e)];
        if l == e {
            out.push(C64::new(x + t, 0.0));
            nn -= 1;
            its = 0;
            continue;
        }
        y = h[idx(e - 1, e - 1)];
        w = h[idx(e, e - 1)] * h[idx(e - 1, e)];
        if l + 1 == e {
            // 2 × 2 block: eigenvalues of [[y, h01], [h10, x]].
            p = 0.5 * (y - x);
            q = p * p + w;
            z = q.abs().sqrt();
            x += t;
            if q >= 0.0 {
                z = p + sign(z, p);
                let l1 = x + z;
                let l2 = if z != 0.0 { x - w / z } else { l1 };
                out.push(C64::new(l1, 0.0));
                out.push(C64::new(l2, 0.0));
            } else {
                out.push(C64::new(x + p, z));
                out.push(C64::new(x + p, -z));
            }
            nn -= 2;
            its = 0;
            continue;
        }
        if its >= MAX_ITER_PER_EIGENVALUE {
            return Err(EigenError::NoConvergence {
                n,
                found: out.len(),
                iterations: total,
                row: e,
            });
        }
        if its > 0 && its.is_multiple_of(10) {
            // Exceptional shift (EISPACK hqr).
            t += x;
            for i in 0..=e {
                h[idx(i, i)] -= x;
            }
            let s = h[idx(e, e - 1)].abs() + h[idx(e - 1, e - 2)].abs();
            x = 0.75 * s;
            y = x;
            w = -0.4375 * s * s;
        }
        its += 1;
        total += 1;
        // Look for two consecutive small subdiagonal elements; form the first column of
        // (H − σ1 I)(H − σ2 I) at row m.
        let mut m = e - 2;
        loop {
            z = h[idx(m, m)];
            r = x - z;
            let s0 = y - z;
            p = (r * s0 - w) / h[idx(m + 1, m)] + h[idx(m, m + 1)];
            q = h[idx(m + 1, m + 1)] - z - r - s0;
            r = h[idx(m + 2, m + 1)];
            let s = p.abs() + q.abs() + r.abs();
            p /= s;
            q /= s;
            r /= s;
            if m == l {
                break;
            }
            let u = h[idx(m, m - 1)].abs() * (q.abs() + r.abs());
            let v = p.abs() * (h[idx(m - 1, m - 1)].abs() + z.abs() + h[idx(m + 1, m + 1)].abs());
            if u <= eps * v {
                break;
            }
            m -= 1;
        }
        for i in m + 2..=e {
            h[idx(i, i - 2)] = 0.0;
            if i != m + 2 {
                h[idx(i, i - 3)] = 0.0;
            }
        }
        // Double QR step on rows l..=e and columns m..=e (bulge chase). `carry` holds the
        // bulge column h[k..k+3, k−1] as the previous step left it (in registers).
        let mut carry: Option<(f64, f64, f64)> = None;
        for k in m..e {
            let last = k == e - 1;
            // Unscaled Householder vector unless |p| + |q| + |r| is outside the range where
            // p² + q² + r² is safe from overflow and harmful underflow (EISPACK always divides
            // by it; skipping the three divisions shortens the step's dependency chain).
            let mut scale = 1.0;
            if k != m {
                (p, q, r) = match carry.take() {
                    Some(v) => v,
                    None => (
                        h[idx(k, k - 1)],
                        h[idx(k + 1, k - 1)],
                        if last { 0.0 } else { h[idx(k + 2, k - 1)] },
                    ),
                };
                let a = p.abs() + q.abs() + r.abs();
                if a == 0.0 {
                    continue;
                }
                if !(SAFE_LO..=SAFE_HI).contains(&a) {
                    p /= a;
                    q /= a;
                    r /= a;
                    scale = a;
                }
            }
            let s = sign((p * p + q * q + r * r).sqrt(), p);
            if s == 0.0 {
                carry = None;
                continue;
            }
            if k == m {
                if l != m {
                    h[idx(k, k - 1)] = -h[idx(k, k - 1)];
                }
            } else {
                h[idx(k, k - 1)] = -s * scale;
            }
            p += s;
            let (inv_s, inv_p) = (1.0 / s, 1.0 / p);
            x = p * inv_s;
            y = q * inv_s;
            z = r * inv_s;
            q *= inv_p;
            r *= inv_p;
            let (top, rest) = h.split_at_mut((k + 1) * n);
            let r0 = &mut top[k * n + k..k * n + e + 1];
            let len = r0.len();
            if last {
                // 2 × 2 reflector: rows e−1, e (columns e−1..=e), then columns e−1, e of rows
                // l..=e.
                let r1 = &mut rest[k..k + len];
                for j in 0..len {
                    let pp = r0[j] + q * r1[j];
                    r1[j] -= pp * y;
                    r0[j] -= pp * x;
                }
                for row in h[l * n..(e + 1) * n].chunks_exact_mut(n) {
                    let c = &mut row[k..k + 2];
                    let pp = x * c[0] + y * c[1];
                    c[1] -= pp * q;
                    c[0] -= pp;
                }
                continue;
            }
            // Row modification (rows k..k+2, columns k..=e), then column modification (columns
            // k..k+2) of rows k+1..=min(k+3, e) and of rows l..=k.
            let (mid, bot) = rest.split_at_mut(n);
            let r1 = &mut mid[k..k + len];
            let r2 = &mut bot[k..k + len];
            for j in 0..len {
                let pp = r0[j] + q * r1[j] + r * r2[j];
                r2[j] -= pp * z;
                r1[j] -= pp * y;
                r0[j] -= pp * x;
            }
            let refl = (x, y, z, q, r);
            // Rows k+1, k+2 (k+2 ≤ e) and k+3 if it is in the block; their new column-k
            // entries are the next step's bulge column.
            let crit = &mut h[(k + 1) * n..];
            let n1 = reflect3(&mut crit[k..k + 3], refl);
            let n2 = reflect3(&mut crit[n + k..n + k + 3], refl);
            let n3 = if k + 3 <= e {
                reflect3(&mut crit[2 * n + k..2 * n + k + 3], refl)
            } else {
                0.0
            };
            carry = Some((n1, n2, if k + 1 == e - 1 { 0.0 } else { n3 }));
            col_reflect3(&mut h[l * n..(k + 1) * n], n, k, refl);
        }
    }
    Ok(total)
}

/// Infinity norm (max row sum) of a row-major matrix.
fn norm_inf(a: &[f64], n: usize) -> f64 {
    (0..n)
        .map(|i| a[i * n..(i + 1) * n].iter().map(|x| x.abs()).sum::<f64>())
        .fold(0.0, f64::max)
}

/// Default relative residual accepted by [`eigenvector`].
pub const VECTOR_TOL: f64 = 1e-8;

/// An eigenvector of the row-major `n × n` matrix `a` for the (computed) eigenvalue `lambda`,
/// by inverse iteration with complex LU (nalgebra) on `A − σ I`, σ = λ + δ, δ = 1e-10·‖A‖∞
/// (an exact shift would make the matrix singular). Normalized to unit ∞-norm with the largest
/// component real positive. Returns the vector and its relative residual
/// `‖A v − λ v‖∞ / (‖A‖∞ ‖v‖∞)`, an error if the residual exceeds `tol`.
pub fn eigenvector(
    a: &[f64],
    n: usize,
    lambda: C64,
    tol: f64,
) -> Result<(DVector<C64>, f64), EigenError> {
    if a.len() != n * n {
        return Err(EigenError::Shape { n, got: a.len() });
    }
    if let Some(k) = a.iter().position(|x| !x.is_finite()) {
        return Err(EigenError::NonFinite {
            row: k / n,
            col: k % n,
            value: a[k],
        });
    }
    let anorm = norm_inf(a, n).max(f64::MIN_POSITIVE);
    let am = DMatrix::<C64>::from_fn(n, n, |i, j| C64::new(a[i * n + j], 0.0));
    let mut best: Option<(DVector<C64>, f64)> = None;
    // Two shift offsets: if the first is (numerically) singular or gives a poor vector, retry.
    for delta in [1e-10, 1e-7] {
        let sigma = lambda + C64::new(delta * anorm, delta * anorm * 0.5);
        let shifted = DMatrix::<C64>::from_fn(n, n, |i, j| {
            if i == j {
                am[(i, j)] - sigma
            } else {
                am[(i, j)]
            }
        });
        let lu = shifted.lu();
        // Start vector with all components excited, deterministic.
        let mut v = DVector::<C64>::from_fn(n, |i, _| C64::new(1.0, 0.1 * i as f64 / n as f64));
        let mut ok = true;
        for _ in 0..3 {
            match lu.solve(&v) {
                Some(y) => {
                    let m = y.iter().map(|c| c.norm()).fold(0.0, f64::max);
                    if !(m.is_finite() && m > 0.0) {
                        ok = false;
                        break;
                    }
                    v = y / C64::new(m, 0.0);
                }
                None => {
                    ok = false;
                    break;
                }
            }
        }
        if !ok {
            continue;
        }
        // Normalize: largest component real positive, unit modulus.
        let (imax, vmax) = v
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.norm().total_cmp(&b.1.norm()))
            .map(|(i, c)| (i, *c))
            .unwrap_or((0, C64::new(1.0, 0.0)));
        let _ = imax;
        v /= vmax;
        let res = (&am * &v - &v * lambda)
            .iter()
            .map(|c| c.norm())
            .fold(0.0, f64::max);
        let vn = v.iter().map(|c| c.norm()).fold(0.0, f64::max);
        let rel = res / (anorm * vn);
        if best.as_ref().is_none_or(|b| rel < b.1) {
            best = Some((v, rel));
        }
        if rel <= tol {
            break;
        }
    }
    match best {
        Some((v, rel)) if rel <= tol => Ok((v, rel)),
        Some((_, rel)) => Err(EigenError::VectorResidual {
            re: lambda.re,
            im: lambda.im,
            residual: rel,
            tol,
        }),
        None => Err(EigenError::VectorResidual {
            re: lambda.re,
            im: lambda.im,
            residual: f64::INFINITY,
            tol,
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn splitmix(state: &mut u64) -> f64 {
        *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = *state;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
    }

    /// Spectrum of `a` after the given reduction, sorted for comparison.
    fn spectrum(a: &[f64], n: usize, householder: bool) -> Vec<C64> {
        let mut h = a.to_vec();
        let mut d = vec![0.0; n];
        balance(&mut h, n, &mut d);
        let mut buf = vec![0.0; 2 * n];
        if householder {
            hessenberg(&mut h, n, &mut buf);
        } else {
            elmhes(&mut h, n, &mut buf);
        }
        for i in 2..n {
            for j in 0..i - 1 {
                assert_eq!(h[i * n + j], 0.0, "Hessenberg form at ({i}, {j})");
            }
        }
        let mut out = Vec::new();
        hqr(&mut h, n, &mut out).expect("converges");
        out.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
        out
    }

    #[test]
    fn elimination_and_householder_reductions_give_the_same_spectrum() {
        // Mixed-scale matrices with zeros (the state matrices are sparse) and dense ones.
        let mut s = 7u64;
        for case in 0..60 {
            let n = 3 + case % 20;
            let a: Vec<f64> = (0..n * n)
                .map(|_| {
                    if case % 2 == 0 && splitmix(&mut s) < 0.5 {
                        0.0
                    } else {
                        (splitmix(&mut s) - 0.5) * 10f64.powf(6.0 * splitmix(&mut s) - 2.0)
                    }
                })
                .collect();
            let (e, h) = (spectrum(&a, n, false), spectrum(&a, n, true));
            let scale = e.iter().map(|z| z.norm()).fold(1e-300, f64::max);
            for (x, y) in e.iter().zip(&h) {
                assert!(
                    (x - y).norm() <= 1e-10 * scale,
                    "case {case}, n = {n}: {x} vs {y}"
                );
            }
        }
    }
}
