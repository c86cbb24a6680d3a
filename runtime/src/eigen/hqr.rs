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

/// Eigenvalues of the row-major upper Hessenberg matrix `h` (destroyed) by the Francis
/// implicit double-shift QR iteration (Golub & Van Loan Alg. 7.5.1–7.5.2, EISPACK `hqr`).
/// Returns the number of double-shift iterations; after `max_iter` iterations without a
/// deflation, [`EigenError::NoConvergence`].
///
/// Each bulge-chase step `k` applies one reflector `P_k = I − w uᵀ` (`u = (1, q, r)`,
/// `w = (x, y, z)`) from the left to rows `k..k+2` (columns `k..=e`) and from the right to
/// columns `k..k+2` (rows `l..=min(k+3, e)`), as EISPACK does. Differences that only change
/// rounding: the bulge column `(p, q, r)` is not divided by `|p| + |q| + |r|` unless that sum
/// lies outside `[2^−500, 2^500]` (the scaling only guards `p² + q² + r²` against overflow and
/// underflow), the five reflector coefficients come from the two reciprocals `1/s`, `1/(p+s)`
/// instead of five divisions, and the new bulge column is passed to the next step in registers.
pub(crate) fn hqr(
    h: &mut [f64],
    n: usize,
    out: &mut Vec<C64>,
    max_iter: usize,
) -> Result<usize, EigenError> {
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
        if its >= max_iter {
            return Err(EigenError::NoConvergence {
                n,
                found: out.len(),
                iterations: total,
                row: e,
                limit: max_iter,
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
