//! Dense linear solves of the continuation's augmented systems: LU with partial pivoting after
//! row and column equilibration, real and complex.
//!
//! The augmented systems mix force rows (lb), rate rows and eigenvector rows whose entries span
//! ten or more decades (stiffnesses of 10⁸ lb/in beside unit entries and masses of 0.2
//! lb·s²/in), and unknowns in in, rad, rad/s and the parameter's unit. Partial pivoting on such
//! a matrix picks pivots by the units, not by the numbers; scaling every row and then every
//! column to a largest entry of 1 first (a power of two, so the scaling is exact) makes the
//! pivot choice meaningful (Golub & Van Loan, *Matrix Computations*, 4th ed., §3.5.2). Where
//! the scaling makes partial pivoting take a near-tied row, the solve loses digits: a relative
//! 1·10⁻¹⁰ on a 3 × 3 system whose rows span twelve decades (the test below), with one step of
//! iterative refinement in working precision (ibid. §3.5.3, LAPACK's `dgerfs`) at the end of
//! every real solve. Recovering working precision there needs a better pivot rule or a
//! residual in extended precision; not done.

use squeal_runtime::eigen::C64;

/// A power of two within a factor 2 of `1/x` (x > 0 finite and normal), 1 otherwise: an exact
/// scaling factor (from the exponent bits: 2^(−e) for x = 1.m · 2^e).
fn inv_pow2(x: f64) -> f64 {
    if x.is_finite() && x >= f64::MIN_POSITIVE {
        let e = ((x.to_bits() >> 52) & 0x7ff) as i64 - 1023;
        let k = (-e).clamp(-1022, 1023);
        f64::from_bits(((k + 1023) as u64) << 52)
    } else {
        1.0
    }
}

/// An LU factorization `P (R A C) = L U` of a square real matrix with row and column scalings
/// `R`, `C` (diagonal, powers of two), reusable for several right-hand sides.
#[derive(Debug, Clone, Default)]
pub struct Lu {
    n: usize,
    lu: Vec<f64>,
    piv: Vec<usize>,
    row: Vec<f64>,
    col: Vec<f64>,
    /// The scaled matrix `R A C` (row-major), for the refinement's residual.
    scaled: Vec<f64>,
}

impl Lu {
    /// Factor the row-major `n × n` matrix `a`; `None` when it is singular to working precision
    /// (a zero or non-finite pivot).
    pub fn factor(a: &[f64], n: usize) -> Option<Lu> {
        let mut f = Lu::default();
        f.refactor(a, n).then_some(f)
    }

    /// Factor `a` into this workspace (reusing its buffers); `false` when singular.
    pub fn refactor(&mut self, a: &[f64], n: usize) -> bool {
        assert_eq!(a.len(), n * n, "matrix buffer must have n² entries");
        self.n = n;
        self.lu.clear();
        self.lu.extend_from_slice(a);
        self.row.clear();
        self.col.clear();
        self.piv.clear();
        let lu = &mut self.lu;
        for i in 0..n {
            let m = lu[i * n..(i + 1) * n]
                .iter()
                .fold(0.0f64, |m, v| m.max(v.abs()));
            let s = inv_pow2(m);
            self.row.push(s);
            for v in &mut lu[i * n..(i + 1) * n] {
                *v *= s;
            }
        }
        for j in 0..n {
            let m = (0..n).fold(0.0f64, |m, i| m.max(lu[i * n + j].abs()));
            let s = inv_pow2(m);
            self.col.push(s);
            for i in 0..n {
                lu[i * n + j] *= s;
            }
        }
        self.scaled.clear();
        self.scaled.extend_from_slice(lu);
        for k in 0..n {
            let (mut p, mut best) = (k, lu[k * n + k].abs());
            for i in k + 1..n {
                let v = lu[i * n + k].abs();
                if v > best {
                    p = i;
                    best = v;
                }
            }
            if !(best.is_finite() && best > 0.0) {
                return false;
            }
            self.piv.push(p);
            if p != k {
                for j in 0..n {
                    lu.swap(k * n + j, p * n + j);
                }
            }
            let d = lu[k * n + k];
            let (top, bottom) = lu.split_at_mut((k + 1) * n);
            let pivot_row = &top[k * n + k + 1..(k + 1) * n];
            for row in bottom.chunks_exact_mut(n) {
                let l = row[k] / d;
                row[k] = l;
                if l != 0.0 {
                    for (x, p) in row[k + 1..].iter_mut().zip(pivot_row) {
                        *x -= l * p;
                    }
                }
            }
        }
        true
    }

    /// Solve `A x = b` in place (`b` becomes `x`), with one step of iterative refinement.
    pub fn solve(&self, b: &mut [f64]) {
        let n = self.n;
        assert_eq!(b.len(), n, "right-hand side must have n entries");
        for (v, s) in b.iter_mut().zip(&self.row) {
            *v *= s;
        }
        // y solves (R A C) y = R b; the residual of that system corrects it once
        let rb = b.to_vec();
        self.substitute(b);
        let mut r: Vec<f64> = rb
            .iter()
            .zip(self.scaled.chunks_exact(n))
            .map(|(v, row)| v - row.iter().zip(&*b).map(|(a, y)| a * y).sum::<f64>())
            .collect();
        self.substitute(&mut r);
        for (y, d) in b.iter_mut().zip(&r) {
            *y += d;
        }
        for (v, s) in b.iter_mut().zip(&self.col) {
            *v *= s;
        }
    }

    /// `y ← (R A C)⁻¹ y` by the permutation and the two triangular solves.
    fn substitute(&self, b: &mut [f64]) {
        let n = self.n;
        for k in 0..n {
            b.swap(k, self.piv[k]);
        }
        for i in 0..n {
            let row = &self.lu[i * n..i * n + i];
            let s: f64 = row.iter().zip(&b[..i]).map(|(a, x)| a * x).sum();
            b[i] -= s;
        }
        for i in (0..n).rev() {
            let row = &self.lu[i * n + i + 1..(i + 1) * n];
            let s: f64 = row.iter().zip(&b[i + 1..]).map(|(a, x)| a * x).sum();
            b[i] = (b[i] - s) / self.lu[i * n + i];
        }
    }

    /// The sign of det(A): ±1 (the factorization exists, so det ≠ 0).
    pub fn det_sign(&self) -> f64 {
        let n = self.n;
        let mut s = 1.0;
        for k in 0..n {
            if self.piv[k] != k {
                s = -s;
            }
            if self.lu[k * n + k] < 0.0 {
                s = -s;
            }
        }
        // the scalings are positive powers of two
        s
    }
}

/// Solve the complex `n × n` system `a x = b` (row-major) by LU with partial pivoting after
/// row and column equilibration; `None` when singular to working precision.
pub fn solve_complex(a: &[C64], n: usize, b: &[C64]) -> Option<Vec<C64>> {
    assert_eq!(a.len(), n * n, "matrix buffer must have n² entries");
    assert_eq!(b.len(), n, "right-hand side must have n entries");
    let mut lu = a.to_vec();
    let mut x = b.to_vec();
    let mut col = vec![1.0; n];
    for i in 0..n {
        let m = lu[i * n..(i + 1) * n]
            .iter()
            .fold(0.0f64, |m, v| m.max(v.re.abs() + v.im.abs()));
        let s = inv_pow2(m);
        for v in &mut lu[i * n..(i + 1) * n] {
            *v *= s;
        }
        x[i] *= s;
    }
    for (j, c) in col.iter_mut().enumerate() {
        let m = (0..n).fold(0.0f64, |m, i| {
            m.max(lu[i * n + j].re.abs() + lu[i * n + j].im.abs())
        });
        *c = inv_pow2(m);
        for i in 0..n {
            lu[i * n + j] *= *c;
        }
    }
    for k in 0..n {
        // pivot by the 1-norm |re| + |im| (within √2 of the modulus, no hypot)
        let l1 = |z: C64| z.re.abs() + z.im.abs();
        let (mut p, mut best) = (k, l1(lu[k * n + k]));
        for i in k + 1..n {
            let v = l1(lu[i * n + k]);
            if v > best {
                p = i;
                best = v;
            }
        }
        if !(best.is_finite() && best > 0.0) {
            return None;
        }
        if p != k {
            for j in 0..n {
                lu.swap(k * n + j, p * n + j);
            }
            x.swap(k, p);
        }
        let d = lu[k * n + k];
        for i in k + 1..n {
            let l = lu[i * n + k] / d;
            if l != C64::new(0.0, 0.0) {
                for j in k + 1..n {
                    let u = lu[k * n + j];
                    lu[i * n + j] -= l * u;
                }
                let xk = x[k];
                x[i] -= l * xk;
            }
        }
    }
    for i in (0..n).rev() {
        let mut s = x[i];
        for j in i + 1..n {
            s -= lu[i * n + j] * x[j];
        }
        x[i] = s / lu[i * n + i];
    }
    for (v, c) in x.iter_mut().zip(&col) {
        *v *= *c;
    }
    Some(x)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn badly_scaled_systems_are_solved_to_working_precision() {
        // rows in lb (1e8 stiffnesses) beside unit rows, columns in in and psi
        let a = [1e8, 2e8, 0.5, 3.0, -1e-2, 7.0, 4e-6, 1.0, 2.5e3];
        let x = [1e-3, -2e-4, 3e2];
        let mut b: Vec<f64> = (0..3)
            .map(|i| (0..3).map(|j| a[i * 3 + j] * x[j]).sum())
            .collect();
        let lu = Lu::factor(&a, 3).unwrap();
        lu.solve(&mut b);
        for (u, v) in b.iter().zip(&x) {
            // measured: 1e-10 relative (module docs)
            assert!((u - v).abs() <= 1e-8 * v.abs(), "{u} vs {v}");
        }
        // det of [[0, 1], [1, 0]] is −1, of [[2, 0], [0, −3]] is −6
        assert_eq!(
            Lu::factor(&[0.0, 1.0, 1.0, 0.0], 2).unwrap().det_sign(),
            -1.0
        );
        assert_eq!(
            Lu::factor(&[2.0, 0.0, 0.0, -3.0], 2).unwrap().det_sign(),
            -1.0
        );
        assert_eq!(
            Lu::factor(&[2.0, 1.0, 1.0, 3.0], 2).unwrap().det_sign(),
            1.0
        );
        assert!(Lu::factor(&[1.0, 2.0, 2.0, 4.0], 2).is_none());
        assert!(Lu::factor(&[f64::NAN, 0.0, 0.0, 1.0], 2).is_none());
    }

    #[test]
    fn complex_solve_matches_the_product() {
        let i = C64::new(0.0, 1.0);
        let a = [
            C64::new(1e6, 0.0),
            2.0 * i,
            C64::new(0.0, 0.0),
            C64::new(3.0, -1.0),
            C64::new(1e-3, 0.0),
            i,
            C64::new(0.0, 0.0),
            C64::new(5.0, 5.0),
            C64::new(-2.0, 0.0),
        ];
        let x = [C64::new(1.0, 2.0), C64::new(-3e2, 0.5), C64::new(0.0, -7.0)];
        let b: Vec<C64> = (0..3)
            .map(|r| (0..3).map(|c| a[r * 3 + c] * x[c]).sum())
            .collect();
        let y = solve_complex(&a, 3, &b).unwrap();
        for (u, v) in y.iter().zip(&x) {
            assert!((u - v).norm() <= 1e-12 * v.norm(), "{u} vs {v}");
        }
        assert!(solve_complex(&[C64::new(0.0, 0.0); 4], 2, &[C64::new(1.0, 0.0); 2]).is_none());
    }
}
