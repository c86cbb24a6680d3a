//! Coupled elements outside the `eq` blocks: explicit `stiffness` / `damping` blocks (n×n,
//! parameter-only entries) and Euler–Bernoulli `beam` elements, assembled into K and C.

use super::pn;
use super::Lower;
use crate::assemble;
use crate::ir::{Matrix, TKind};

impl Lower<'_> {
    /// Add every `stiffness (..) = [..]` / `damping (..) = [..]` block.
    pub(super) fn blocks(&self, stiffness: &mut Matrix, damping: &mut Matrix) {
        let cx = self.cx;
        for b in &self.decl.blocks {
            let idx: Vec<Option<usize>> = b
                .dofs
                .iter()
                .map(|x| self.second_order_dof(x, &format!("a `{}` block", b.kw)))
                .collect();
            let n = b.dofs.len();
            for (a, x) in b.dofs.iter().enumerate() {
                if b.dofs[..a].iter().any(|y| y == x) {
                    cx.error_spanned_by(
                        x,
                        format!("DOF `{x_p}` appears twice in the block", x_p = pn(&x)),
                    );
                }
            }
            if n == 0 {
                cx.push(b.bracket.error("a block needs at least one DOF"));
                continue;
            }
            if b.rows.len() != n || b.rows.iter().any(|r| r.len() != n) {
                let shape = b
                    .rows
                    .iter()
                    .map(|r| r.len().to_string())
                    .collect::<Vec<_>>()
                    .join(", ");
                cx.push(b.bracket.error(format!(
                    "the block over {n} DOFs needs a {n}×{n} matrix (rows separated by `;`), got {} row(s) of length {shape}",
                    b.rows.len()
                )));
                continue;
            }
            let m = if b.is_stiffness {
                &mut *stiffness
            } else {
                &mut *damping
            };
            for (r, row) in b.rows.iter().enumerate() {
                for (c, e) in row.iter().enumerate() {
                    let what = if b.is_stiffness {
                        "a stiffness-block entry"
                    } else {
                        "a damping-block entry"
                    };
                    if let (Some(t), Some(i), Some(j)) = (self.const_expr(e, what), idx[r], idx[c])
                    {
                        if !matches!(t.kind, TKind::Num(v) if v == 0.0) {
                            m.add(i, j, false, t);
                        }
                    }
                }
            }
        }
    }

    /// Add every Euler–Bernoulli `beam` element (Appendix B torque tube and axle) to K, its
    /// `damping = β` as β·K_e to C and its `mass = ρA` as the consistent mass matrix to
    /// `beam_mass` (the non-diagonal part of M).
    pub(super) fn beams(
        &self,
        stiffness: &mut Matrix,
        damping: &mut Matrix,
        beam_mass: &mut Matrix,
    ) {
        for b in &self.decl.beams {
            let ei = self.const_expr(&b.ei, "a beam `EI`");
            let len = self.const_expr(&b.len, "a beam `L`");
            let rho_a = b.mass.as_ref().map(|e| self.const_expr(e, "a beam `mass`"));
            let beta = b
                .damping
                .as_ref()
                .map(|e| self.const_expr(e, "a beam `damping`"));
            let mut idx: Vec<Option<usize>> = Vec::new();
            let mut ok = true;
            for end in &b.ends {
                match end {
                    None => idx.extend([None, None]),
                    Some((y, s)) => {
                        let a = self.second_order_dof(y, "a beam end deflection");
                        let c = self.second_order_dof(s, "a beam end slope");
                        ok &= a.is_some() && c.is_some();
                        idx.extend([a, c]);
                    }
                }
            }
            let (Some(ei), Some(len), Some(rho_a), Some(beta)) = (
                ei,
                len,
                rho_a.map_or(Some(None), |e| e.map(Some)),
                beta.map_or(Some(None), |e| e.map(Some)),
            ) else {
                continue;
            };
            if !ok {
                continue;
            }
            assemble::beam(stiffness, &idx, &ei, &len);
            if let Some(beta) = beta {
                assemble::beam(damping, &idx, &assemble::beam_ei_times(&beta, &ei), &len);
            }
            if let Some(rho_a) = rho_a {
                assemble::beam_mass(beam_mass, &idx, &rho_a, &len);
            }
        }
    }
}
