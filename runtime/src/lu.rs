//! Dense LU factorization with partial pivoting, in place on a row-major slice (Golub & Van Loan
//! Alg. 3.4.1), for the small Newton systems of the operating-point solver. No allocation.

/// Factor the row-major `n × n` matrix `a` in place (`P A = L U`, unit-lower `L` below the
/// diagonal), writing the row permutation to `piv`. Returns `false` if a pivot is zero or not
/// finite (singular to working precision).
pub fn lu_factor(a: &mut [f64], n: usize, piv: &mut [usize]) -> bool {
    let mut amax = 0.0f64;
    for x in a.iter() {
        amax = amax.max(x.abs());
    }
    for k in 0..n {
        let mut p = k;
        let mut best = a[k * n + k].abs();
        for i in k + 1..n {
            let v = a[i * n + k].abs();
            if v > best {
                best = v;
                p = i;
            }
        }
        piv[k] = p;
        if !(best.is_finite() && best > amax * f64::EPSILON * 1e-3 && best > 0.0) {
            return false;
        }
        // rows 0..=k above, rows k+1.. below: the pivot row and the updated rows as separate
        // slices, so the row updates are contiguous loops without bounds checks
        let (top, below) = a[..n * n].split_at_mut((k + 1) * n);
        let row_k = &mut top[k * n..];
        if p != k {
            row_k.swap_with_slice(&mut below[(p - k - 1) * n..(p - k) * n]);
        }
        let inv = 1.0 / row_k[k];
        let pivot_tail = &row_k[k + 1..];
        for row in below.chunks_exact_mut(n) {
            let f = row[k] * inv;
            row[k] = f;
            if f != 0.0 {
                for (x, &u) in row[k + 1..].iter_mut().zip(pivot_tail) {
                    *x -= f * u;
                }
            }
        }
    }
    true
}

/// Solve `A x = b` with the factors of [`lu_factor`]; `b` is overwritten by `x`.
pub fn lu_solve(lu: &[f64], n: usize, piv: &[usize], b: &mut [f64]) {
    for (k, &p) in piv.iter().enumerate().take(n) {
        b.swap(k, p);
    }
    for i in 0..n {
        let mut s = b[i];
        for j in 0..i {
            s -= lu[i * n + j] * b[j];
        }
        b[i] = s;
    }
    for i in (0..n).rev() {
        let mut s = b[i];
        for j in i + 1..n {
            s -= lu[i * n + j] * b[j];
        }
        b[i] = s / lu[i * n + i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_pivoting_system() {
        let mut a = [0.0, 2.0, 1.0, 1.0, 1.0, 0.0, 3.0, 0.0, 1.0];
        let orig = a;
        let mut piv = [0; 3];
        assert!(lu_factor(&mut a, 3, &mut piv));
        let x = [1.0, -2.0, 3.0];
        let mut b = [0.0; 3];
        for i in 0..3 {
            for j in 0..3 {
                b[i] += orig[i * 3 + j] * x[j];
            }
        }
        lu_solve(&a, 3, &piv, &mut b);
        for i in 0..3 {
            assert!((b[i] - x[i]).abs() < 1e-14);
        }
        let mut s = [1.0, 2.0, 2.0, 4.0];
        assert!(!lu_factor(&mut s, 2, &mut [0; 2]));
    }
}
