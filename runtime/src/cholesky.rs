//! Dense Cholesky factorization `A = L Lᵀ` of a symmetric positive definite matrix, in place on
//! a row-major slice (Golub & Van Loan Alg. 4.2.1), and the solve with its factor: the constant
//! mass matrix M of a model with consistent-mass elements is factored once per parameter set
//! and M⁻¹ is applied through the factor. No allocation.

/// Factor the row-major `n × n` symmetric matrix `a` in place: afterwards its lower triangle
/// (diagonal included) holds `L` with `A = L Lᵀ`; the strict upper triangle is zeroed. Only the
/// lower triangle of the input is read. Returns the first row whose pivot is not finite and
/// positive (the matrix is not positive definite), with that pivot.
pub fn cholesky_factor(a: &mut [f64], n: usize) -> Result<(), (usize, f64)> {
    for j in 0..n {
        let row_j = &mut a[j * n..(j + 1) * n];
        // L_jk for k < j are final in row_j[..j]
        let mut d = row_j[j];
        for &l in &row_j[..j] {
            d -= l * l;
        }
        if !(d.is_finite() && d > 0.0) {
            return Err((j, d));
        }
        let ljj = d.sqrt();
        row_j[j] = ljj;
        for x in &mut row_j[j + 1..] {
            *x = 0.0;
        }
        // column j below the diagonal: L_ij = (A_ij − Σ_k L_ik L_jk) / L_jj
        let (upto, below) = a[..n * n].split_at_mut((j + 1) * n);
        let lj = &upto[j * n..j * n + j];
        for row_i in below.chunks_exact_mut(n) {
            let mut s = row_i[j];
            for (&lik, &ljk) in row_i[..j].iter().zip(lj) {
                s -= lik * ljk;
            }
            row_i[j] = s / ljj;
        }
    }
    Ok(())
}

/// Solve `L Lᵀ x = b` in place (`b` becomes `x`) with the factor from [`cholesky_factor`].
pub fn cholesky_solve(l: &[f64], n: usize, b: &mut [f64]) {
    // L y = b
    for i in 0..n {
        let row = &l[i * n..i * n + i];
        let mut s = b[i];
        for (&lik, &yk) in row.iter().zip(&b[..i]) {
            s -= lik * yk;
        }
        b[i] = s / l[i * n + i];
    }
    // Lᵀ x = y
    for i in (0..n).rev() {
        let mut s = b[i];
        for k in i + 1..n {
            s -= l[k * n + i] * b[k];
        }
        b[i] = s / l[i * n + i];
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn solves_a_symmetric_positive_definite_system() {
        // A = B Bᵀ + n I for a fixed B: SPD
        let n = 5;
        let b: Vec<f64> = (0..n * n)
            .map(|k| ((k * 7 + 3) % 11) as f64 - 5.0)
            .collect();
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            for j in 0..n {
                a[i * n + j] = (0..n).map(|k| b[i * n + k] * b[j * n + k]).sum::<f64>()
                    + if i == j { n as f64 } else { 0.0 };
            }
        }
        let x: Vec<f64> = (0..n).map(|i| 1.0 + i as f64 * 0.5).collect();
        let mut rhs: Vec<f64> = (0..n)
            .map(|i| (0..n).map(|j| a[i * n + j] * x[j]).sum())
            .collect();
        let mut l = a.clone();
        cholesky_factor(&mut l, n).unwrap();
        // L Lᵀ reproduces A
        for i in 0..n {
            for j in 0..n {
                let v: f64 = (0..n).map(|k| l[i * n + k] * l[j * n + k]).sum();
                assert!((v - a[i * n + j]).abs() < 1e-12 * a[i * n + i].abs());
            }
        }
        cholesky_solve(&l, n, &mut rhs);
        for (got, want) in rhs.iter().zip(&x) {
            assert!((got - want).abs() < 1e-12, "{got} vs {want}");
        }
    }

    #[test]
    fn rejects_an_indefinite_matrix_naming_the_row() {
        let mut a = vec![4.0, 2.0, 2.0, 1.0]; // singular: second pivot 0
        assert_eq!(cholesky_factor(&mut a, 2), Err((1, 0.0)));
        let mut a = vec![1.0, 0.0, 0.0, -1.0];
        assert_eq!(cholesky_factor(&mut a, 2), Err((1, -1.0)));
    }
}
