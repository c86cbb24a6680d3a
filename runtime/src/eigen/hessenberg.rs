//! Stage 2 of the eigenvalue solver: reduction to upper Hessenberg form by stabilized
//! elementary similarity transformations (EISPACK `elmhes`), and the Householder reduction
//! (Golub & Van Loan Alg. 7.4.2) the tests keep as a reference.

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

#[cfg(test)]
mod tests {
    use super::super::balance::balance;
    use super::super::hqr::hqr;
    use super::super::C64;
    use super::*;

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
        hqr(&mut h, n, &mut out, super::super::MAX_ITER_PER_EIGENVALUE).expect("converges");
        out.sort_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)));
        out
    }

    #[test]
    fn elimination_and_householder_reductions_give_the_same_spectrum() {
        // Mixed-scale matrices with zeros (the state matrices are sparse) and dense ones.
        let mut s = squeal_testkit::Rng(7);
        for case in 0..60 {
            let n = 3 + case % 20;
            let a: Vec<f64> = (0..n * n)
                .map(|_| {
                    if case % 2 == 0 && s.uniform() < 0.5 {
                        0.0
                    } else {
                        (s.uniform() - 0.5) * 10f64.powf(6.0 * s.uniform() - 2.0)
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
