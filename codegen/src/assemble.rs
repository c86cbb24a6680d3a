//! Assembly of the constant matrices K and C (paper Eq. 29) from the declared linear elements:
//! springs and dampers to ground or between two DOFs, and Euler–Bernoulli beam elements, each
//! added to the sparse [`Matrix`] of the IR.

use crate::ast::BinOp;
use crate::ir::{Matrix, TExpr, TKind, Ty};

/// An element from DOF `i` to ground: `M_ii += e`.
pub fn ground(m: &mut Matrix, i: usize, e: TExpr) {
    m.add(i, i, false, e);
}

/// An element between DOFs `i` and `j` (force ∝ q_i − q_j on i and q_j − q_i on j):
/// `M_ii += e, M_jj += e, M_ij −= e, M_ji −= e`.
pub fn between(m: &mut Matrix, i: usize, j: usize, e: TExpr) {
    m.add(i, i, false, e.clone());
    m.add(j, j, false, e.clone());
    m.add(i, j, true, e.clone());
    m.add(j, i, true, e);
}

fn bin(op: BinOp, a: TExpr, b: TExpr) -> TExpr {
    let sp = a.sp.to(b.sp);
    TExpr {
        kind: TKind::Bin(op, Box::new(a), Box::new(b)),
        ty: Ty::Const,
        sp,
    }
}

/// `L^p` (p ≥ 1) as a parameter-only expression.
fn len_pow(len: &TExpr, p: i32) -> TExpr {
    if p == 1 {
        len.clone()
    } else {
        TExpr {
            kind: TKind::Pow(Box::new(len.clone()), p),
            ty: Ty::Const,
            sp: len.sp,
        }
    }
}

/// `c · EI / L^p` as a parameter-only expression.
fn beam_coef(c: f64, p: i32, ei: &TExpr, len: &TExpr) -> TExpr {
    let sp = ei.sp;
    bin(
        BinOp::Mul,
        TExpr::num(c, sp),
        bin(BinOp::Div, ei.clone(), len_pow(len, p)),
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
///
/// The same element's stiffness-proportional damping `β·K_e` is this with `EI` replaced by `β·EI`
/// ([`beam_ei_times`]).
pub fn beam(k: &mut Matrix, idx: &[Option<usize>], ei: &TExpr, len: &TExpr) {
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

/// `β · EI`, the "EI" of a beam's stiffness-proportional damping matrix `β·K_e`.
pub fn beam_ei_times(beta: &TExpr, ei: &TExpr) -> TExpr {
    bin(BinOp::Mul, beta.clone(), ei.clone())
}

/// Add the consistent (Hermite-cubic) mass matrix of a uniform Euler–Bernoulli beam element of
/// mass per length `rho_a` over the DOFs `[y1, s1, y2, s2]` (`None` = clamped):
///
/// ```text
///             ⎡ 156    22L    54   −13L ⎤
/// ρA·L/420 ·  ⎢ 22L    4L²   13L   −3L² ⎥      (∫ ρA N_i N_j dz with the shape functions of
///             ⎢  54    13L   156   −22L ⎥       the stiffness matrix of [`beam`])
///             ⎣−13L   −3L²  −22L    4L² ⎦
/// ```
pub fn beam_mass(m: &mut Matrix, idx: &[Option<usize>], rho_a: &TExpr, len: &TExpr) {
    // entries as (coefficient, power of L)
    const E: [[(f64, i32); 4]; 4] = [
        [(156.0, 1), (22.0, 2), (54.0, 1), (-13.0, 2)],
        [(22.0, 2), (4.0, 3), (13.0, 2), (-3.0, 3)],
        [(54.0, 1), (13.0, 2), (156.0, 1), (-22.0, 2)],
        [(-13.0, 2), (-3.0, 3), (-22.0, 2), (4.0, 3)],
    ];
    for (r, row) in E.iter().enumerate() {
        for (c, &(coef, p)) in row.iter().enumerate() {
            if let (Some(i), Some(j)) = (idx[r], idx[c]) {
                // c/420 · ρA · L^p
                let e = bin(
                    BinOp::Mul,
                    TExpr::num(coef.abs() / 420.0, rho_a.sp),
                    bin(BinOp::Mul, rho_a.clone(), len_pow(len, p)),
                );
                m.add(i, j, coef < 0.0, e);
            }
        }
    }
}
