//! Stage 1 of the eigenvalue solver: Parlett–Reinsch balancing of a real square matrix (EISPACK
//! `balanc`, LAPACK `dgebal` with `job = 'S'`, no permutations).
//!
//! Finds a diagonal `D = diag(d_i)`, `d_i` powers of 2 (so no rounding error is introduced), such
//! that in `B = D⁻¹ A D` the off-diagonal 1-norms of row i and column i are nearly equal. `B` has
//! the same eigenvalues as `A`, but a much smaller norm when `A` mixes units (stiffness 1e2…1e8
//! in lb/in and lb·in/rad next to 1): backward-stable eigenvalue solvers then deliver errors
//! relative to ‖B‖ instead of ‖A‖ (docs/conventions.md, "Numerical conventions").
//!
//! An eigenvector `y` of `B` gives the eigenvector `x = D y` of `A`.

/// Maximum number of balancing sweeps (each sweep scales every row/column at most once; the
/// iteration converges in a handful of sweeps — this bound only guarantees termination).
pub const MAX_SWEEPS: usize = 200;

const RADIX: f64 = 2.0;

/// Balance the row-major `n × n` matrix `a` in place (`a ← D⁻¹ A D`) and write `d` (length n).
/// Returns the number of sweeps used (at most [`MAX_SWEEPS`]). Rows/columns whose off-diagonal
/// part is zero are left unscaled (`d_i = 1`).
///
/// # Panics
/// If `a.len() != n²` or `d.len() != n` (a programming error, not a data error).
pub fn balance(a: &mut [f64], n: usize, d: &mut [f64]) -> usize {
    balance_bounded(a, n, d, MAX_SWEEPS).sweeps
}

/// What [`balance_bounded`] did.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Balancing {
    /// Sweeps used.
    pub sweeps: usize,
    /// The last sweep changed no scale (`false`: the sweep bound stopped it). Either way `a` is
    /// an exact similarity transform of the input (powers of 2), so the eigenvalues are those of
    /// the input; an unconverged balancing is only less effective, never wrong.
    pub converged: bool,
}

/// [`balance`] with at most `max_sweeps` sweeps; says whether it converged.
///
/// # Panics
/// If `a.len() != n²` or `d.len() != n` (a programming error, not a data error).
pub fn balance_bounded(a: &mut [f64], n: usize, d: &mut [f64], max_sweeps: usize) -> Balancing {
    assert_eq!(a.len(), n * n, "balance: matrix length");
    assert_eq!(d.len(), n, "balance: scale length");
    d.fill(1.0);
    let sqrdx = RADIX * RADIX;
    let mut sweeps = 0;
    while sweeps < max_sweeps {
        sweeps += 1;
        let mut converged = true;
        for i in 0..n {
            let mut c = 0.0;
            let mut r = 0.0;
            for j in 0..n {
                if j != i {
                    c += a[j * n + i].abs();
                    r += a[i * n + j].abs();
                }
            }
            if c == 0.0 || r == 0.0 || !c.is_finite() || !r.is_finite() {
                continue;
            }
            let s = c + r;
            let mut f = 1.0;
            let mut g = r / RADIX;
            // Bounded (±1000 octaves) so that no input can make it loop.
            let mut guard = 0;
            while c < g && guard < 1000 {
                f *= RADIX;
                c *= sqrdx;
                guard += 1;
            }
            g = r * RADIX;
            while c > g && guard < 2000 {
                f /= RADIX;
                c /= sqrdx;
                guard += 1;
            }
            if (c + r) / f < 0.95 * s {
                converged = false;
                let ginv = 1.0 / f;
                d[i] *= f;
                for j in 0..n {
                    a[i * n + j] *= ginv;
                }
                for j in 0..n {
                    a[j * n + i] *= f;
                }
            }
        }
        if converged {
            return Balancing {
                sweeps,
                converged: true,
            };
        }
    }
    Balancing {
        sweeps,
        converged: false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn balances_a_badly_scaled_matrix_exactly_by_powers_of_two() {
        // A = D0 B D0⁻¹ with D0 = diag(1, 1e6, 1e-6).
        let b = [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 10.0];
        let d0 = [1.0, 1e6, 1e-6];
        let mut a = [0.0; 9];
        for i in 0..3 {
            for j in 0..3 {
                a[i * 3 + j] = d0[i] * b[i * 3 + j] / d0[j];
            }
        }
        let orig = a;
        let mut d = [0.0; 3];
        balance(&mut a, 3, &mut d);
        let norm = |m: &[f64]| m.iter().fold(0.0f64, |s, x| s.max(x.abs()));
        assert!(norm(&a) < 100.0, "balanced norm {}", norm(&a));
        assert!(norm(&orig) > 1e6);
        for i in 0..3 {
            assert_eq!(d[i].log2().fract(), 0.0, "power of two");
            for j in 0..3 {
                // exact similarity: a = D⁻¹ orig D
                assert_eq!(a[i * 3 + j], orig[i * 3 + j] / d[i] * d[j]);
            }
        }
    }
}
