//! Contacts: the shape (annulus, sector, line or point) with its parameter-only extent, the
//! two faces (a normal translation and the tilts the shape has, DOFs of the right kind or
//! `ground`), a stress or force law that expands to a non-zero polynomial in `x`, `xdot` with
//! parameter-only coefficients, friction, sliding speed, the outputs the shape has, and the
//! optional contact-law `mode` parameter and contact-fraction output.

use super::pn;
use super::{Lower, Scope};
use crate::ast::{self, BinOp, CmpOp, DofKindKw, Expr, Name, Sp};
use crate::ir::{self, TExpr, TKind};
use crate::symbolic::stress::{stress_poly, AtomTable};

/// The value of an expression of numbers only (`pi / 3`, `-0.5`), `None` otherwise.
fn number_value(e: &TExpr) -> Option<f64> {
    Some(match &e.kind {
        TKind::Num(v) => *v,
        TKind::Neg(a) => -number_value(a)?,
        TKind::Pow(a, n) => number_value(a)?.powi(*n),
        TKind::Bin(op, a, b) => {
            let (a, b) = (number_value(a)?, number_value(b)?);
            match op {
                BinOp::Add => a + b,
                BinOp::Sub => a - b,
                BinOp::Mul => a * b,
                BinOp::Div => a / b,
                BinOp::Rem => return None,
            }
        }
        _ => return None,
    })
}

/// What a shape is called in messages, and its keys.
struct ShapeInfo {
    what: &'static str,
    /// Members of a face: the normal translation and this many tilts.
    tilts: usize,
    face_example: &'static str,
}

impl Lower<'_> {
    /// `lo < hi` for the extent `what` of contact `name`: a compile error if both are numbers
    /// and it fails, a condition of `validate()` otherwise.
    fn extent_order(&self, name: &str, lo: (&TExpr, &Expr), hi: (&TExpr, &Expr), what: &str) {
        if let (Some(a), Some(b)) = (number_value(lo.0), number_value(hi.0)) {
            if a >= b {
                let show = |e: &Expr, v: f64| {
                    let t = e.text();
                    if t == v.to_string() {
                        t
                    } else {
                        format!("{t} = {v}")
                    }
                };
                self.cx.push(lo.0.sp.to(hi.0.sp).error(format!(
                    "{what} of contact `{name}` is empty: {} is not below {}; write the lower bound first",
                    show(lo.1, a),
                    show(hi.1, b)
                )));
            }
            return;
        }
        let mut params = Vec::new();
        lo.0.params(&mut params);
        hi.0.params(&mut params);
        self.implicit_checks.borrow_mut().push(ir::Check {
            lhs: lo.0.clone(),
            op: CmpOp::Lt,
            rhs: hi.0.clone(),
            msg: format!("{what} of contact `{name}` must not be empty"),
            text: format!("{} < {}", lo.1.text(), hi.1.text()),
            params,
        });
    }

    /// One face: a translation DOF and `tilts` rotation DOFs, each a DOF or `ground`.
    fn face(
        &self,
        c: &ast::ContactDecl,
        face: &[Option<Name>],
        side: &str,
        info: &ShapeInfo,
    ) -> Option<ir::Face> {
        let cname = pn(&c.name);
        let span = face
            .iter()
            .flatten()
            .next()
            .map(|n| n.sp)
            .unwrap_or(Sp::one(c.name.span()));
        if face.len() != 1 + info.tilts {
            self.cx.push(span.error(format!(
                "the {side} face of {} `{cname}` has {} DOF{}, but {} needs {}: `{}`",
                info.what,
                face.len(),
                if face.len() == 1 { "" } else { "s" },
                info.what,
                1 + info.tilts,
                info.face_example
            )));
            return None;
        }
        let mut ok = true;
        let mut member = |k: usize, n: &Option<Name>| -> Option<usize> {
            let n = n.as_ref()?;
            let (role, want) = if k == 0 {
                ("translation", DofKindKw::Translation)
            } else if info.tilts == 1 {
                ("tilt", DofKindKw::Rotation)
            } else if k == 1 {
                ("first tilt", DofKindKw::Rotation)
            } else {
                ("second tilt", DofKindKw::Rotation)
            };
            let i = self.second_order_dof(n, &format!("the {side} {role} of contact `{cname}`"));
            let Some(i) = i else {
                ok = false;
                return None;
            };
            let kind = self.decl.dofs[i].kind;
            if !matches!(
                (kind, want),
                (DofKindKw::Translation, DofKindKw::Translation)
                    | (DofKindKw::Rotation, DofKindKw::Rotation)
            ) {
                let (is, needs) = match want {
                    DofKindKw::Translation => {
                        ("a rotation", "a translation DOF (the normal approach)")
                    }
                    DofKindKw::Rotation => ("a translation", "a rotation DOF"),
                };
                self.cx.push(n.sp.error(format!(
                    "`{}` is {is}, but the {side} {role} of contact `{cname}` must be {needs}: `{}`",
                    pn(n),
                    info.face_example
                )));
                ok = false;
                return None;
            }
            Some(i)
        };
        let normal = member(0, &face[0]);
        let tilts: Vec<Option<usize>> = face[1..]
            .iter()
            .enumerate()
            .map(|(k, n)| member(k + 1, n))
            .collect();
        ok.then_some(ir::Face { normal, tilts })
    }

    pub(super) fn contact(&self, c: &ast::ContactDecl) -> Option<ir::Contact> {
        let cx = self.cx;
        let cname = pn(&c.name);
        let missing = |key: &str, example: &str| {
            cx.error_spanned_by(
                &c.name,
                format!("contact `{cname}` has no `{key}`; add `{key} = {example};`"),
            );
        };
        // the shape: exactly one of annulus, sector, line, point
        let given: Vec<(&str, Sp)> = [
            ("annulus", c.annulus.as_ref().map(|(a, _)| a.sp)),
            ("sector", c.sector.as_ref().map(|(a, ..)| a.sp)),
            ("line", c.line.as_ref().map(|(a, _)| a.sp)),
            ("point", c.point.as_ref().map(|p| Sp::one(p.span()))),
        ]
        .into_iter()
        .filter_map(|(k, s)| s.map(|s| (k, s)))
        .collect();
        if given.len() > 1 {
            cx.push(given[1].1.error(format!(
                "contact `{cname}` is given two shapes, `{}` and `{}`: a contact is one of `annulus = R_i..R_o;`, `sector = R_i..R_o, theta_1..theta_2;`, `line = s_1..s_2;` or `point;`",
                given[0].0, given[1].0
            )));
            return None;
        }
        let kind = given.first().map(|g| g.0).unwrap_or("annulus");
        let info = match kind {
            "annulus" => ShapeInfo {
                what: "an annulus",
                tilts: 1,
                face_example: "(translation_dof, yaw_dof)",
            },
            "sector" => ShapeInfo {
                what: "a sector",
                tilts: 2,
                face_example: "(translation_dof, tilt_dof, tilt_dof)",
            },
            "line" => ShapeInfo {
                what: "a line",
                tilts: 1,
                face_example: "(translation_dof, tilt_dof)",
            },
            _ => ShapeInfo {
                what: "a point",
                tilts: 0,
                face_example: "(translation_dof)",
            },
        };
        let area = matches!(kind, "annulus" | "sector");
        let faces = {
            let mut out = Vec::new();
            for (p, side) in [(&c.stator, "stator"), (&c.rotor, "rotor")] {
                match p {
                    None => {
                        missing(side, info.face_example);
                        out.push(None);
                    }
                    Some(f) => out.push(self.face(c, f, side, &info)),
                }
            }
            out
        };
        let ext = |e: &Expr, what: &str| self.const_expr(e, what);
        let shape = match kind {
            "annulus" => match &c.annulus {
                None => {
                    missing("annulus", "R_i..R_o");
                    None
                }
                Some((lo, hi)) => {
                    let a = ext(lo, "the annulus inner radius");
                    let b = ext(hi, "the annulus outer radius");
                    a.zip(b)
                        .map(|(r_in, r_out)| ir::Shape::Annulus { r_in, r_out })
                }
            },
            "sector" => {
                let (ri, ro, t1, t2) = c.sector.as_ref().expect("the sector's shape");
                let v = [
                    ext(ri, "the sector's inner radius"),
                    ext(ro, "the sector's outer radius"),
                    ext(t1, "the sector's first angle"),
                    ext(t2, "the sector's second angle"),
                ];
                match v {
                    [Some(r_in), Some(r_out), Some(th1), Some(th2)] => {
                        self.extent_order(
                            &cname,
                            (&r_in, ri),
                            (&r_out, ro),
                            "the sector's radial extent",
                        );
                        self.extent_order(
                            &cname,
                            (&th1, t1),
                            (&th2, t2),
                            "the sector's angular extent",
                        );
                        Some(ir::Shape::Sector {
                            r_in,
                            r_out,
                            th1,
                            th2,
                        })
                    }
                    _ => None,
                }
            }
            "line" => {
                let (lo, hi) = c.line.as_ref().expect("the line's shape");
                let a = ext(lo, "the line's first end");
                let b = ext(hi, "the line's second end");
                match a.zip(b) {
                    Some((s1, s2)) => {
                        self.extent_order(&cname, (&s1, lo), (&s2, hi), "the line");
                        Some(ir::Shape::Line { s1, s2 })
                    }
                    None => None,
                }
            }
            _ => Some(ir::Shape::Point),
        };
        // the stress (area contacts) or force law (line, point)
        let other = if area { &c.law } else { &c.stress };
        if let Some(o) = other {
            cx.push(o.sp.error(if area {
                format!("{} `{cname}` has a `stress` (a pressure), not a force `law`: write `stress = ..;`", info.what)
            } else {
                format!("{} `{cname}` has a force `law` (a force{}), not a `stress`: write `law = ..;`", info.what, if kind == "line" { " per length" } else { "" })
            }));
        }
        let stress_src = if area { &c.stress } else { &c.law };
        let stress = match stress_src {
            None => {
                if other.is_none() {
                    if area {
                        missing("stress", "K0 + K1 * x + K3 * x^3");
                    } else {
                        missing("law", "N_0 + k_c * x");
                    }
                }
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
        // the outputs each shape has: (key, example, required)
        let outs = c.outputs();
        let keys = [
            "normal",
            "moment",
            "torque",
            "fraction",
            "moments",
            "friction_force",
        ];
        let has: [bool; 6] = match kind {
            "annulus" => [true, true, true, true, false, false],
            "sector" => [true, true, true, false, true, false],
            "line" => [true, true, false, true, false, true],
            _ => [true, false, false, true, false, true],
        };
        let required: [bool; 6] = match kind {
            "annulus" => [true, true, true, false, false, false],
            "sector" => [true, true, true, false, true, false],
            _ => [true, false, false, false, false, false],
        };
        let mut outs_ok = true;
        for k in 0..6 {
            match (outs[k], has[k], required[k]) {
                (Some(o), false, _) => {
                    outs_ok = false;
                    let msg = match (kind, k) {
                        ("sector", 3) => "a sector has no `fraction`: its contact law is full contact over the whole sector (model-dsl/README.md, \"Pads, lines and points\")".to_string(),
                        (_, 4) => format!("{} has one tilt moment: write `moment = {o};`", info.what),
                        _ => format!(
                            "{} has no `{}` output; its outputs are {}",
                            info.what,
                            keys[k],
                            (0..6)
                                .filter(|&j| has[j])
                                .map(|j| format!("`{}`", keys[j]))
                                .collect::<Vec<_>>()
                                .join(", ")
                        ),
                    };
                    cx.error_spanned_by(o, msg);
                }
                (None, _, true)
                    if !(kind == "sector" && (k == 1 || (k == 4 && c.moment.is_some()))) =>
                {
                    outs_ok = false;
                    match k {
                        0 => missing("normal", "F_n"),
                        1 => missing("moment", "M_b"),
                        2 => missing("torque", "T"),
                        _ => missing("moments", "(M_1, M_2)"),
                    }
                }
                _ => {}
            }
        }
        if let (true, Some(m), None) = (kind == "sector", &c.moment, &c.moment2) {
            outs_ok = false;
            cx.error_spanned_by(
                m,
                "a sector has two tilt moments: write `moments = (M_1, M_2);` (conjugate to its first and second tilt)",
            );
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
                cx.push(stress.sp.error(format!(
                    "the {} polynomial is identically zero; expected a polynomial in `x` (and `xdot`) with at least one non-zero coefficient",
                    if area { "stress" } else { "force law" }
                )));
                return None;
            }
            Ok(_) => {}
        }
        let mode = match &c.mode {
            None => Some(None),
            Some(id) if kind == "sector" => {
                cx.error_spanned_by(
                    id,
                    format!("a sector has no `mode`: its integrals are full contact over the whole sector; the compression-only law is implemented for `annulus`, `line` and `point` contacts (model-dsl/README.md, \"Pads, lines and points\"); remove `mode = {id};`"),
                );
                None
            }
            Some(id) => self
                .parameter(id, &format!("the `mode` of contact `{}`", c.name))
                .map(Some),
        };
        let [f0, f1]: [Option<ir::Face>; 2] = faces.try_into().ok()?;
        if !outs_ok {
            return None;
        }
        Some(ir::Contact {
            name: c.name.clone(),
            docs: c.docs.clone(),
            shape: shape?,
            faces: [f0?, f1?],
            stress,
            friction: friction?,
            sliding: sliding?,
            outs: outs.map(|o| o.clone()),
            mode: mode?,
        })
    }
}
