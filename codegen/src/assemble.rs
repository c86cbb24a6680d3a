//! Assembly of the constant matrices K and C (paper Eq. 29) from the declared linear elements.
//!
//! A matrix is kept sparse: each structurally non-zero entry is a signed sum of parameter-only
//! expressions, so the emitted code touches only those entries.

use crate::ast::BinOp;
use crate::ir::{TExpr, TKind, Ty};
use std::collections::BTreeMap;

/// Sparse symbolic matrix: `(row, col) -> Σ ±expr`.
#[derive(Clone, Debug, Default)]
pub struct Matrix {
    pub entries: BTreeMap<(usize, usize), Vec<(bool, TExpr)>>,
}

impl Matrix {
    /// Add `+e` (or `−e` if `negate`) to entry `(i, j)`.
    pub fn add(&mut self, i: usize, j: usize, negate: bool, e: TExpr) {
        self.entries.entry((i, j)).or_default().push((negate, e));
    }

    /// An element from DOF `i` to ground: `M_ii += e`.
    pub fn add_ground(&mut self, i: usize, e: TExpr) {
        self.add(i, i, false, e);
    }

    /// An element between DOFs `i` and `j` (force ∝ q_i − q_j on i and q_j − q_i on j):
    /// `M_ii += e, M_jj += e, M_ij −= e, M_ji −= e`.
    pub fn add_between(&mut self, i: usize, j: usize, e: TExpr) {
        self.add(i, i, false, e.clone());
        self.add(j, j, false, e.clone());
        self.add(i, j, true, e.clone());
        self.add(j, i, true, e);
    }

    /// Non-zero entries of row `i`, in column order.
    pub fn row(&self, i: usize) -> impl Iterator<Item = (usize, &Vec<(bool, TExpr)>)> {
        self.entries
            .range((i, 0)..(i + 1, 0))
            .map(|((_, j), v)| (*j, v))
    }
}

fn bin(op: BinOp, a: TExpr, b: TExpr) -> TExpr {
    let sp = a.sp.to(b.sp);
    TExpr {
        kind: TKind::Bin(op, Box::new(a), Box::new(b)),
        ty: Ty::Const,
        sp,
    }
}

/// `c · EI / L^p` as a parameter-only expression.
fn beam_coef(c: f64, p: i32, ei: &TExpr, len: &TExpr) -> TExpr {
    let sp = ei.sp;
    let lp = if p == 1 {
        len.clone()
    } else {
        TExpr {
            kind: TKind::Pow(Box::new(len.clone()), p),
            ty: Ty::Const,
            sp: len.sp,
        }
    };
    bin(
        BinOp::Mul,
        TExpr::num(c, sp),
        bin(BinOp::Div, ei.clone(), lp),
    )
}

/// Add the Euler–Bernoulli beam stiffness over the DOFs `[y1, s1, y2, s2]` (`None` = clamped):
///
/// ```text
///           ⎡ 12    6L   −12    6L  ⎤
/// EI / L³ · ⎢ 6L   4L²   −6L   2L²  ⎥      z from end 1 to end 2, slope s = dy/dz
///           ⎢−12   −6L    12   −6L  ⎥
///           ⎣ 6L   2L²   −6L   4L²  ⎦
/// ```
pub fn add_beam(k: &mut Matrix, idx: &[Option<usize>], ei: &TExpr, len: &TExpr) {
    // entries as (coefficient, power of L in the denominator)
    const E: [[(f64, i32); 4]; 4] = [
        [(12.0, 3), (6.0, 2), (-12.0, 3), (6.0, 2)],
        [(6.0, 2), (4.0, 1), (-6.0, 2), (2.0, 1)],
        [(-12.0, 3), (-6.0, 2), (12.0, 3), (-6.0, 2)],
        [(6.0, 2), (2.0, 1), (-6.0, 2), (4.0, 1)],
    ];
    for (r, row) in E.iter().enumerate() {
        for (c, &(coef, p)) in row.iter().enumerate() {
            if let (Some(i), Some(j)) = (idx[r], idx[c]) {
                k.add(i, j, coef < 0.0, beam_coef(coef.abs(), p, ei, len));
            }
        }
    }
}
