//! Contact patches: the two (translation, yaw) DOF pairs, parameter-only annulus radii, a
//! stress that expands to a non-zero polynomial in `x`, `xdot` with parameter-only
//! coefficients, friction, sliding speed, the three outputs, and the optional contact-law `mode`
//! parameter and contact-fraction output.

use super::pn;
use super::{Lower, Scope};
use crate::ast::{self, Name, Sp};
use crate::ir;
use crate::symbolic::stress::{stress_poly, AtomTable};

impl Lower<'_> {
    pub(super) fn contact(&self, c: &ast::ContactDecl) -> Option<ir::Contact> {
        let cx = self.cx;
        let missing = |key: &str, example: &str| {
            cx.error_spanned_by(
                &c.name,
                format!(
                    "contact `{}` has no `{key}`; add `{key} = {example};`",
                    pn(&c.name)
                ),
            );
        };
        let pair = |p: &Option<(Name, Name)>, side: &str| -> Option<(usize, usize)> {
            let Some((x, y)) = p else {
                missing(side, "(translation_dof, yaw_dof)");
                return None;
            };
            let a = self.second_order_dof(
                x,
                &format!("the {side} translation of contact `{}`", pn(&c.name)),
            );
            let b =
                self.second_order_dof(y, &format!("the {side} yaw of contact `{}`", pn(&c.name)));
            Some((a?, b?))
        };
        let stator = pair(&c.stator, "stator");
        let rotor = pair(&c.rotor, "rotor");
        let annulus = match &c.annulus {
            None => {
                missing("annulus", "R_i..R_o");
                None
            }
            Some((lo, hi)) => {
                let a = self.const_expr(lo, "the annulus inner radius");
                let b = self.const_expr(hi, "the annulus outer radius");
                a.zip(b)
            }
        };
        let stress = match &c.stress {
            None => {
                missing("stress", "K0 + K1 * x + K3 * x^3");
                None
            }
            Some(s) => self.expr(s, Scope::Stress),
        };
        let friction = match &c.friction {
            None => {
                missing("friction", "mu");
                None
            }
            Some(f) => self.expr(f, Scope::General),
        };
        let sliding = match &c.sliding {
            None => Some(None),
            Some((s, eps)) => {
                let s = self.expr(s, Scope::General);
                let e = match eps {
                    Some(e) => self.const_expr(e, "the sliding `eps`"),
                    None => {
                        cx.push(s.as_ref().map(|s| s.sp).unwrap_or(Sp::one(c.name.span())).error(
                            "`sliding = EXPR` needs `, eps = EXPR` (width of tanh(s/eps) replacing sgn(s) in time integration)",
                        ));
                        None
                    }
                };
                s.zip(e).map(Some)
            }
        };
        let mut outs = Vec::new();
        for (key, o, ex) in [
            ("normal", &c.normal, "F_n"),
            ("moment", &c.moment, "M_b"),
            ("torque", &c.torque, "T"),
        ] {
            match o {
                Some(o) => outs.push(o.clone()),
                None => missing(key, ex),
            }
        }
        let stress = stress?;
        // the stress must expand to a non-zero polynomial with parameter-only coefficients
        let mut atoms = AtomTable::default();
        match stress_poly(&stress, &mut atoms) {
            Err((sp, msg)) => {
                cx.push(sp.error(msg));
                return None;
            }
            Ok(p) if p.is_zero() => {
                cx.push(stress.sp.error(
                    "the stress polynomial is identically zero; expected a polynomial in `x` (and `xdot`) with at least one non-zero coefficient",
                ));
                return None;
            }
            Ok(_) => {}
        }
        let mode = match &c.mode {
            None => Some(None),
            Some(id) => self
                .parameter(id, &format!("the `mode` of contact `{}`", c.name))
                .map(Some),
        };
        let (r_in, r_out) = annulus?;
        Some(ir::Contact {
            name: c.name.clone(),
            docs: c.docs.clone(),
            stator: stator?,
            rotor: rotor?,
            r_in,
            r_out,
            stress,
            friction: friction?,
            sliding: sliding?,
            outs: outs.try_into().ok()?,
            mode: mode?,
            fraction: c.fraction.clone(),
        })
    }
}
