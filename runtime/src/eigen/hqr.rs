//! Stage 3 of the eigenvalue solver: eigenvalues of an upper Hessenberg matrix by the Francis
//! implicit double-shift QR iteration (EISPACK `hqr`), bounded by a number of iterations
//! without a deflation ([`super::MAX_ITER_PER_EIGENVALUE`] by default).

use super::{EigenError, C64};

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

/// Row `l ≤ e` where the active block ending at row `e` starts: the largest `k ≤ e` whose
/// subdiagonal `h[k][k−1]` is negligible (set to 0), or 0. The test is LAPACK `dlahqr`'s: an
/// entry at most `smlnum` (`safmin · n / ulp`) is negligible; otherwise it must be at most
/// `ulp · (|h[k−1][k−1]| + |h[k][k]|)` (with the neighbouring subdiagonals added when both
/// diagonal entries are 0) and pass the Ahues–Tisseur refinement (LAPACK Working Note 122,
/// 1997), which compares the product of the two off-diagonal entries of the 2 × 2 block with
/// the separation of its diagonal — a subdiagonal that is small only beside a large diagonal
/// but couples two nearly equal diagonal entries is kept.
#[inline]
fn block_start(h: &mut [f64], n: usize, e: usize, ulp: f64, smlnum: f64) -> usize {
    let idx = |i: usize, j: usize| i * n + j;
    let mut k = e;
    while k >= 1 {
        let hk = h[idx(k, k - 1)].abs();
        if hk <= smlnum {
            break;
        }
        let (a, d) = (h[idx(k - 1, k - 1)], h[idx(k, k)]);
        let mut tst = a.abs() + d.abs();
        if tst == 0.0 {
            if k >= 2 {
                tst += h[idx(k - 1, k - 2)].abs();
            }
            if k < e {
                tst += h[idx(k + 1, k)].abs();
            }
        }
        if hk <= ulp * tst {
            let up = h[idx(k - 1, k)].abs();
            let (ab, ba) = (hk.max(up), hk.min(up));
            let (aa, bb) = (d.abs().max((a - d).abs()), d.abs().min((a - d).abs()));
            let s = aa + ab;
            if ba * (ab / s) <= smlnum.max(ulp * (bb * (aa / s))) {
                break;
            }
        }
        k -= 1;
    }
    if k >= 1 {
        h[idx(k, k - 1)] = 0.0;
    }
    k
}

/// Iterations since the last deflation after which the shifts are exceptional (LAPACK
/// `dlahqr`'s `KEXSH`): after every `KEXSH`-th an ad hoc shift from the top of the active
/// block, after every `2 KEXSH`-th one from its bottom.
const KEXSH: usize = 10;

/// The two shifts `(σ1, σ2)` of a double-shift step on the active block `l..=e` after `its`
/// iterations without a deflation, as `(re1, im1, re2, im2)` (LAPACK `dlahqr`).
///
/// Ordinarily the eigenvalues of the trailing 2 × 2 block (Francis' double shift); when they are
/// real, both shifts are the one closer to `h[e][e]` (a repeated real shift converges where two
/// different real shifts can cycle). After every [`KEXSH`]-th iteration the ad hoc shifts are
/// the eigenvalues of `[[h + 0.75 s, −0.4375 s], [s, h + 0.75 s]]` with `h`, `s` from the top of
/// the block (`h[l][l]`, `|h[l+1][l]| + |h[l+2][l+1]|`), after every `2 KEXSH`-th from its
/// bottom (`h[e][e]`, `|h[e][e−1]| + |h[e−1][e−2]|`): a pair near the block's scale that breaks
/// the cycles of the ordinary shift (the cyclic permutation matrix is one).
#[inline]
fn shifts(h: &[f64], n: usize, l: usize, e: usize, its: usize) -> (f64, f64, f64, f64) {
    let idx = |i: usize, j: usize| i * n + j;
    let (h11, h12, h21, h22) = if its.is_multiple_of(2 * KEXSH) {
        let s = h[idx(e, e - 1)].abs() + h[idx(e - 1, e - 2)].abs();
        let d = 0.75 * s + h[idx(e, e)];
        (d, -0.4375 * s, s, d)
    } else if its.is_multiple_of(KEXSH) {
        let s = h[idx(l + 1, l)].abs() + h[idx(l + 2, l + 1)].abs();
        let d = 0.75 * s + h[idx(l, l)];
        (d, -0.4375 * s, s, d)
    } else {
        (
            h[idx(e - 1, e - 1)],
            h[idx(e - 1, e)],
            h[idx(e, e - 1)],
            h[idx(e, e)],
        )
    };
    let s = h11.abs() + h12.abs() + h21.abs() + h22.abs();
    if s == 0.0 {
        return (0.0, 0.0, 0.0, 0.0);
    }
    let (h11, h12, h21, h22) = (h11 / s, h12 / s, h21 / s, h22 / s);
    let tr = 0.5 * (h11 + h22);
    let det = (h11 - tr) * (h22 - tr) - h12 * h21;
    let rtdisc = det.abs().sqrt();
    if det >= 0.0 {
        (tr * s, rtdisc * s, tr * s, -rtdisc * s)
    } else {
        let (r1, r2) = (tr + rtdisc, tr - rtdisc);
        let r = if (r1 - h22).abs() <= (r2 - h22).abs() {
            r1
        } else {
            r2
        };
        (r * s, 0.0, r * s, 0.0)
    }
}

/// Eigenvalues of the row-major upper Hessenberg matrix `h` (destroyed) by the Francis
/// implicit double-shift QR iteration (Golub & Van Loan Alg. 7.5.1–7.5.2) with LAPACK
/// `dlahqr`'s deflation test ([`block_start`]), shifts ([`shifts`]) and choice of the starting
/// row ([`bulge_start`]), the bulge chased by [`chase`]. Returns the number of double-shift
/// iterations; after `max_iter` iterations without a deflation, [`EigenError::NoConvergence`].
pub(crate) fn hqr(
    h: &mut [f64],
    n: usize,
    out: &mut Vec<C64>,
    max_iter: usize,
) -> Result<usize, EigenError> {
    let ulp = f64::EPSILON;
    let smlnum = f64::MIN_POSITIVE * (n as f64 / ulp);
    let idx = |i: usize, j: usize| i * n + j;
    let mut its = 0usize; // iterations since the last deflation
    let mut total = 0usize;
    let mut nn = n as isize - 1;
    while nn >= 0 {
        let e = nn as usize;
        let l = block_start(h, n, e, ulp, smlnum);
        if l == e {
            out.push(C64::new(h[idx(e, e)], 0.0));
            nn -= 1;
            its = 0;
            continue;
        }
        if l + 1 == e {
            let (l1, l2) = block2(h, n, e);
            out.push(l1);
            out.push(l2);
            nn -= 2;
            its = 0;
            continue;
        }
        if its >= max_iter {
            return Err(EigenError::NoConvergence {
                n,
                found: out.len(),
                iterations: total,
                row: e,
                limit: max_iter,
                fallback: None,
            });
        }
        its += 1;
        total += 1;
        let (m, pqr) = bulge_start(h, n, l, e, shifts(h, n, l, e, its), ulp);
        chase(h, n, l, m, e, pqr);
    }
    Ok(total)
}

/// The eigenvalues of the trailing 2 × 2 block `[[y, h01], [h10, x]]` ending at row `e`
/// (EISPACK `hqr`'s formulas: the real pair without cancellation, a complex pair with the
/// positive imaginary part first).
#[inline(always)]
fn block2(h: &[f64], n: usize, e: usize) -> (C64, C64) {
    let idx = |i: usize, j: usize| i * n + j;
    let (x, y) = (h[idx(e, e)], h[idx(e - 1, e - 1)]);
    let w = h[idx(e, e - 1)] * h[idx(e - 1, e)];
    let p = 0.5 * (y - x);
    let q = p * p + w;
    let z = q.abs().sqrt();
    if q >= 0.0 {
        let z = p + sign(z, p);
        let l1 = x + z;
        let l2 = if z != 0.0 { x - w / z } else { l1 };
        (C64::new(l1, 0.0), C64::new(l2, 0.0))
    } else {
        (C64::new(x + p, z), C64::new(x + p, -z))
    }
}

/// The row `m` (`l ≤ m ≤ e − 2`) where a double-shift step with shifts `(re1, im1, re2, im2)`
/// starts, and the first column `(p, q, r)` of `(H − σ1 I)(H − σ2 I)` there, scaled to unit
/// 1-norm: the lowest row where two consecutive subdiagonals are small enough that starting
/// the bulge there leaves `h[m][m−1]` negligible (LAPACK `dlahqr`), else `l`. The entries below
/// the subdiagonal that the last step left in rows `m+2..=e` are zeroed.
#[inline(always)]
fn bulge_start(
    h: &mut [f64],
    n: usize,
    l: usize,
    e: usize,
    (rt1r, rt1i, rt2r, rt2i): (f64, f64, f64, f64),
    ulp: f64,
) -> (usize, (f64, f64, f64)) {
    let idx = |i: usize, j: usize| i * n + j;
    let mut m = e - 2;
    let pqr = loop {
        let hmm = h[idx(m, m)];
        let h21 = h[idx(m + 1, m)];
        let s = (hmm - rt2r).abs() + rt2i.abs() + h21.abs();
        let h21s = h21 / s;
        let p = h21s * h[idx(m, m + 1)] + (hmm - rt1r) * ((hmm - rt2r) / s) - rt1i * (rt2i / s);
        let q = h21s * (hmm + h[idx(m + 1, m + 1)] - rt1r - rt2r);
        let r = h21s * h[idx(m + 2, m + 1)];
        let s = p.abs() + q.abs() + r.abs();
        let (p, q, r) = (p / s, q / s, r / s);
        if m == l {
            break (p, q, r);
        }
        let u = h[idx(m, m - 1)].abs() * (q.abs() + r.abs());
        let v = p.abs() * (h[idx(m - 1, m - 1)].abs() + hmm.abs() + h[idx(m + 1, m + 1)].abs());
        if u <= ulp * v {
            break (p, q, r);
        }
        m -= 1;
    };
    for i in m + 2..=e {
        h[idx(i, i - 2)] = 0.0;
        if i != m + 2 {
            h[idx(i, i - 3)] = 0.0;
        }
    }
    (m, pqr)
}

/// One double-shift QR step on the active block `l..=e` from row `m` with the first bulge
/// column `(p, q, r)` ([`bulge_start`]): the bulge chased down to row `e`.
///
/// Each bulge-chase step `k` applies one reflector `P_k = I − w uᵀ` (`u = (1, q, r)`,
/// `w = (x, y, z)`) from the left to rows `k..k+2` (columns `k..=e`) and from the right to
/// columns `k..k+2` (rows `l..=min(k+3, e)`), as EISPACK `hqr` does. Differences that only change
/// rounding: the bulge column `(p, q, r)` is not divided by `|p| + |q| + |r|` unless that sum
/// lies outside `[2^−500, 2^500]` (the scaling only guards `p² + q² + r²` against overflow and
/// underflow), the five reflector coefficients come from the two reciprocals `1/s`, `1/(p+s)`
/// instead of five divisions, and the new bulge column is passed to the next step in registers.
#[inline(always)]
fn chase(h: &mut [f64], n: usize, l: usize, m: usize, e: usize, (p, q, r): (f64, f64, f64)) {
    let idx = |i: usize, j: usize| i * n + j;
    let (mut p, mut q, mut r) = (p, q, r);
    let (mut x, mut y, mut z);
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
        p += s;
        let (inv_s, inv_p) = (1.0 / s, 1.0 / p);
        x = p * inv_s;
        y = q * inv_s;
        z = r * inv_s;
        q *= inv_p;
        r *= inv_p;
        if k != m {
            h[idx(k, k - 1)] = -s * scale;
        } else if l != m {
            // The reflector applied to the one nonzero entry of column m − 1 (as LAPACK
            // does, rather than negating it: exact when q and r underflow).
            h[idx(k, k - 1)] *= 1.0 - x;
        }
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
