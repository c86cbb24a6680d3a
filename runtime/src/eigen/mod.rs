//! All eigenvalues of a real nonsymmetric matrix, and eigenvectors of selected eigenvalues.
//!
//! Algorithm (EISPACK `balanc` + `elmhes`, then the Francis iteration with LAPACK `dlahqr`'s
//! shift and deflation strategy; Golub & Van Loan, *Matrix Computations*, 4th ed., §7.4 and
//! Algs. 7.5.1–7.5.2):
//!
//! 1. Parlett–Reinsch balancing `B = D⁻¹ A D` ([`mod@balance`]);
//! 2. reduction to upper Hessenberg form `H = L B L⁻¹` by stabilized elementary similarity
//!    transformations (Gaussian elimination with partial pivoting, multipliers `|y| ≤ 1`;
//!    EISPACK `elmhes`, Martin & Wilkinson 1968): half the flops of the Householder reduction
//!    (G&VL Alg. 7.4.2), which the tests keep as a reference;
//! 3. Francis implicit double-shift QR steps on the active unreduced block `H[l..=e, l..=e]`,
//!    a bulge chased by 3 × 3 Householder reflectors restricted to the block (only eigenvalues
//!    are wanted, as in EISPACK `hqr`). As in LAPACK `dlahqr`: a subdiagonal entry is negligible
//!    when `|h_{k,k-1}| ≤ u (|h_{k-1,k-1}| + |h_{kk}|)` (`u` the unit roundoff) and the
//!    Ahues–Tisseur refinement of that test holds; the shifts are the eigenvalues of the
//!    trailing 2 × 2 block, or the one closer to `h_ee` twice when they are real; after every
//!    10th iteration without a deflation an exceptional (ad hoc) shift from the top of the
//!    block, after every 20th one from its bottom; the bulge starts at the lowest row where two
//!    consecutive subdiagonals are small. After [`MAX_ITER_PER_EIGENVALUE`] iterations without
//!    a deflation (or [`EigenWorkspace::with_max_iterations`]) the iteration stops;
//! 4. where it stopped, the fallback: nalgebra's real Schur decomposition of the balanced matrix
//!    (a different shift strategy and deflation test, bounded too), unless turned off
//!    ([`EigenWorkspace::with_fallback`]). When that does not converge either the solve returns
//!    [`EigenError::NoConvergence`], naming what each tried — it never hangs.
//!
//! The state matrix of `multi_stage_pair` at one point of a map (two identical brakes, so nearly
//! every eigenvalue is a close pair; runtime/tests/data/multi_stage_pair_318psi.txt) needed
//! more than 60 iterations on one block with EISPACK's shifts (exceptional shift from the bottom
//! after every 10, the diagonal shifted by it); with `dlahqr`'s at most 15.
//!
//! The work is O(n³) flops (≈ 5n³/3 for the reduction, ≈ 10n³ for the QR iterations) and uses
//! only the buffers of [`EigenWorkspace`] (no allocation per call once the workspace has the
//! right size; the fallback allocates). The inner loops run over contiguous row slices of the
//! row-major matrix.
//!
//! Eigenvectors ([`eigenvector()`]) come from inverse iteration with complex arithmetic on the
//! original (unbalanced) matrix, `(A − σ I) v_{k+1} = v_k`, σ = λ perturbed by ~1e-10·‖A‖, with
//! a residual check `‖A v − λ v‖∞ ≤ tol · ‖A‖∞ ‖v‖∞`.
//!
//! One file per stage: `balance.rs` (1), `hessenberg.rs` (2), `hqr.rs` (3) and `eigenvector.rs`
//! (inverse iteration); this file holds the workspace, the drivers, the fallback (4) and the
//! errors.

pub mod balance;
mod eigenvector;
mod hessenberg;
mod hqr;

pub use eigenvector::{eigenvector, VECTOR_TOL};

use balance::balance;
use hessenberg::elmhes;
use hqr::hqr;
use nalgebra::{Complex, DMatrix};

/// Iterations allowed without a deflation (one or two eigenvalues) before the Francis QR
/// iteration gives up (the default of [`EigenWorkspace::with_max_iterations`]). LAPACK `dlahqr`
/// allows 30 · max(10, n); this is that bound for n ≤ 10. A block that has not deflated after
/// 30 exceptional shifts is stuck in practice, and the fallback (nalgebra's real Schur
/// decomposition, [`EigenWorkspace::with_fallback`]) is the better use of the time. The state
/// matrices of the analyses need at most ≈ 15 (runtime/tests/eigen.rs).
pub const MAX_ITER_PER_EIGENVALUE: usize = 300;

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
    /// The QR iteration did not deflate within the iteration bound (and the fallback, when it
    /// ran, did not converge either).
    #[error("Francis QR did not converge: {found} of {n} eigenvalues found in {iterations} double-shift iterations; the active block ending at row {row} did not deflate within {limit} iterations (exceptional shifts after every 10){}", fallback_text(*.fallback))]
    NoConvergence {
        n: usize,
        found: usize,
        /// Double-shift iterations of the whole solve.
        iterations: usize,
        row: usize,
        /// The bound: iterations allowed without a deflation.
        limit: usize,
        /// The iteration bound of the fallback (nalgebra's real Schur decomposition of the
        /// balanced matrix) when it ran and did not converge either; `None` when it did not run.
        fallback: Option<usize>,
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

fn fallback_text(fallback: Option<usize>) -> String {
    match fallback {
        Some(b) => format!(
            "; nalgebra's real Schur decomposition of the balanced matrix did not converge within {b} iterations either"
        ),
        None => String::new(),
    }
}

/// Reusable buffers of the eigenvalue solver for matrices of one size. `Send + Sync`.
#[derive(Debug, Clone)]
pub struct EigenWorkspace {
    n: usize,
    h: Vec<f64>,
    d: Vec<f64>,
    v: Vec<f64>,
    values: Vec<C64>,
    iterations: usize,
    max_iter: usize,
    fallback: bool,
    fell_back: bool,
}

impl Default for EigenWorkspace {
    fn default() -> Self {
        EigenWorkspace {
            n: 0,
            h: Vec::new(),
            d: Vec::new(),
            v: Vec::new(),
            values: Vec::new(),
            iterations: 0,
            max_iter: MAX_ITER_PER_EIGENVALUE,
            fallback: true,
            fell_back: false,
        }
    }
}

impl EigenWorkspace {
    /// Workspace for `n × n` matrices (it resizes itself if given another size).
    pub fn new(n: usize) -> Self {
        let mut ws = EigenWorkspace::default();
        ws.resize(n);
        ws
    }

    /// The same workspace with another bound on the QR iterations without a deflation
    /// (default [`MAX_ITER_PER_EIGENVALUE`]); past it a solve returns
    /// [`EigenError::NoConvergence`].
    pub fn with_max_iterations(mut self, per_eigenvalue: usize) -> Self {
        self.max_iter = per_eigenvalue;
        self
    }

    /// The bound on the QR iterations without a deflation.
    pub fn max_iterations(&self) -> usize {
        self.max_iter
    }

    /// The same workspace with the fallback on or off (on by default): where the Francis QR
    /// iteration reaches its bound, nalgebra's real Schur decomposition of the balanced matrix,
    /// with at most `max_iterations · n` iterations in all.
    pub fn with_fallback(mut self, on: bool) -> Self {
        self.fallback = on;
        self
    }

    /// The last solve's eigenvalues came from the fallback (diagnostics).
    pub fn fell_back(&self) -> bool {
        self.fell_back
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
        self.fell_back = false;
        self.iterations = match hqr(&mut self.h, n, &mut self.values, self.max_iter) {
            Ok(its) => its,
            Err(EigenError::NoConvergence {
                n,
                found,
                iterations,
                row,
                limit,
                ..
            }) => {
                let bound = limit * n;
                // A bound of 0 would be no bound for nalgebra (it never hangs here).
                let schur = (self.fallback && bound > 0)
                    .then(|| {
                        self.h.copy_from_slice(a);
                        if do_balance {
                            balance(&mut self.h, n, &mut self.d);
                        }
                        DMatrix::from_row_slice(n, n, &self.h).try_schur(f64::EPSILON, bound)
                    })
                    .flatten();
                let Some(schur) = schur else {
                    return Err(EigenError::NoConvergence {
                        n,
                        found,
                        iterations,
                        row,
                        limit,
                        fallback: (self.fallback && bound > 0).then_some(bound),
                    });
                };
                self.values.clear();
                self.values.extend(schur.complex_eigenvalues().iter());
                self.fell_back = true;
                iterations
            }
            Err(e) => return Err(e),
        };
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
