//! Contact patches, equations, coupled blocks and beam elements.

use super::expr::{parse_cond_opt, parse_expr_what, parse_name};
use super::{expect_semi, kw, parse_family};
use crate::ast::{
    BeamDecl, Binder, BlockDecl, ContactDecl, CoulombLine, EqDecl, EqLine, Expr, Name, Sp,
};
use syn::parse::ParseStream;
use syn::{Ident, Token};

/// One face of a contact: `(translation, tilt, ..)` with 1 to 3 members, or a single name
/// without parentheses; `ground` is the fixed frame (`None`).
fn parse_face(input: ParseStream, key: &Ident) -> syn::Result<Vec<Option<Name>>> {
    let member = |input: ParseStream| -> syn::Result<Option<Name>> {
        if input.peek(syn::Ident) && input.fork().parse::<Ident>()? == "ground" {
            let _: Ident = input.parse()?;
            return Ok(None);
        }
        parse_name(input).map(Some)
    };
    if !input.peek(syn::token::Paren) {
        if input.peek(syn::Ident) {
            return Ok(vec![member(input)?]);
        }
        return Err(input.error(format!(
            "expected `{key} = (translation_dof, yaw_dof);` (a point contact: `(translation_dof)`)"
        )));
    }
    let content;
    syn::parenthesized!(content in input);
    let mut v = vec![member(&content)?];
    while content.peek(Token![,]) {
        let _: Token![,] = content.parse()?;
        if content.is_empty() {
            break;
        }
        if v.len() == 3 {
            return Err(content
                .error("a face has at most three DOFs: `(translation_dof, tilt_dof, tilt_dof)`"));
        }
        v.push(member(&content)?);
    }
    if !content.is_empty() {
        return Err(content.error("expected `,` or `)` after a DOF of the face"));
    }
    Ok(v)
}

/// `LO..HI` of a contact's extent.
fn parse_range(input: ParseStream, what: &str, example: &str) -> syn::Result<(Expr, Expr)> {
    let lo = parse_expr_what(input, &format!("the lower bound of {what}: `{example}`"))?;
    if !input.peek(Token![..]) || input.peek(Token![..=]) {
        return Err(input.error(format!(
            "expected `..` between the bounds of {what}: `{example}`"
        )));
    }
    let _: Token![..] = input.parse()?;
    let hi = parse_expr_what(input, &format!("the upper bound of {what}: `{example}`"))?;
    Ok((lo, hi))
}

const CONTACT_KEYS: &str = "faces, stator, rotor, annulus, sector, line, point, stress, law, friction, sliding, normal, moment, moments, torque, friction_force, mode, fraction";

pub(super) fn parse_contact(input: ParseStream, docs: Vec<String>) -> syn::Result<ContactDecl> {
    let name: Ident = input.parse()?;
    let fam = parse_family(input)?;
    let body;
    syn::braced!(body in input);
    let mut c = ContactDecl {
        docs,
        name,
        fam,
        stator: None,
        rotor: None,
        annulus: None,
        sector: None,
        line: None,
        point: None,
        stress: None,
        law: None,
        friction: None,
        sliding: None,
        normal: None,
        moment: None,
        torque: None,
        mode: None,
        fraction: None,
        moment2: None,
        friction_force: None,
    };
    let input = &body;
    while !input.is_empty() {
        let key: Ident = input.parse()?;
        if key == "point" && input.peek(Token![;]) {
            if c.point.is_some() {
                return Err(syn::Error::new(
                    key.span(),
                    "`point` given twice in contact",
                ));
            }
            c.point = Some(key);
            let _: Token![;] = input.parse()?;
            continue;
        }
        if !input.peek(Token![=]) {
            return Err(input.error(format!("expected `=` after `{key}`")));
        }
        let _: Token![=] = input.parse()?;
        let dup = || syn::Error::new(key.span(), format!("`{key}` given twice in contact"));
        match key.to_string().as_str() {
            "faces" => {
                let first = parse_face(input, &key)?;
                if !input.peek(Token![,]) {
                    return Err(input.error(
                        "expected `, (translation_dof, yaw_dof)`: `faces = (x_a, phi_a), (x_b, phi_b);`",
                    ));
                }
                let _: Token![,] = input.parse()?;
                let second = parse_face(input, &key)?;
                if c.stator.is_some() || c.rotor.is_some() {
                    return Err(syn::Error::new(
                        key.span(),
                        "`faces` gives both faces: write either `faces = .., ..;` or `stator = ..; rotor = ..;`",
                    ));
                }
                c.stator = Some(first);
                c.rotor = Some(second);
            }
            "stator" | "rotor" => {
                let pair = parse_face(input, &key)?;
                let slot = if key == "stator" {
                    &mut c.stator
                } else {
                    &mut c.rotor
                };
                if slot.is_some() {
                    return Err(dup());
                }
                *slot = Some(pair);
            }
            "annulus" => {
                let lo = parse_expr_what(input, "the inner radius: `annulus = R_i..R_o;`")?;
                if !input.peek(Token![..]) || input.peek(Token![..=]) {
                    return Err(input.error(
                        "expected `..` between the inner and outer radius: `annulus = R_i..R_o;`",
                    ));
                }
                let _: Token![..] = input.parse()?;
                let hi = parse_expr_what(input, "the outer radius: `annulus = R_i..R_o;`")?;
                if c.annulus.is_some() {
                    return Err(dup());
                }
                c.annulus = Some((lo, hi));
            }
            "sector" => {
                let example = "sector = R_i..R_o, theta_1..theta_2;";
                let (ri, ro) = parse_range(input, "the sector's radii", example)?;
                if !input.peek(Token![,]) {
                    return Err(
                        input.error(format!("expected `,` and the sector's angles: `{example}`"))
                    );
                }
                let _: Token![,] = input.parse()?;
                let (t1, t2) = parse_range(input, "the sector's angles", example)?;
                if c.sector.is_some() {
                    return Err(dup());
                }
                c.sector = Some((ri, ro, t1, t2));
            }
            "line" => {
                let r = parse_range(input, "the line", "line = s_1..s_2;")?;
                if c.line.is_some() {
                    return Err(dup());
                }
                c.line = Some(r);
            }
            "law" => {
                let e = parse_expr_what(
                    input,
                    "a force law polynomial in `x` (and `xdot`), e.g. `law = N_0 + k_c * x;`",
                )?;
                if c.law.is_some() {
                    return Err(dup());
                }
                c.law = Some(e);
            }
            "moments" => {
                let example = "moments = (M_1, M_2);";
                if !input.peek(syn::token::Paren) {
                    return Err(input.error(format!(
                        "expected the two moments' output names: `{example}`"
                    )));
                }
                let content;
                syn::parenthesized!(content in input);
                let m1: Ident = content.parse()?;
                let _: Token![,] = content.parse().map_err(|e| {
                    syn::Error::new(e.span(), format!("expected two names: `{example}`"))
                })?;
                let m2: Ident = content.parse()?;
                if !content.is_empty() {
                    return Err(content.error(format!("expected two names: `{example}`")));
                }
                if c.moment2.is_some() {
                    return Err(dup());
                }
                if c.moment.is_some() {
                    return Err(syn::Error::new(
                        key.span(),
                        "`moments` gives both tilt moments: write either `moment = M;` (annulus, line) or `moments = (M_1, M_2);` (sector)",
                    ));
                }
                c.moment = Some(m1);
                c.moment2 = Some(m2);
            }
            "stress" => {
                let e = parse_expr_what(
                    input,
                    "a stress polynomial in `x` (and `xdot`), e.g. `stress = K0 + K1 * x + K3 * x^3;`",
                )?;
                if c.stress.is_some() {
                    return Err(dup());
                }
                c.stress = Some(e);
            }
            "friction" => {
                let e = parse_expr_what(input, "a friction coefficient expression")?;
                if c.friction.is_some() {
                    return Err(dup());
                }
                c.friction = Some(e);
            }
            "sliding" => {
                let e = parse_expr_what(input, "the sliding speed expression")?;
                let mut eps = None;
                if input.peek(Token![,]) {
                    let _: Token![,] = input.parse()?;
                    if !input.peek(kw::eps) {
                        return Err(input.error("expected `eps = EXPR` after `sliding = EXPR,`"));
                    }
                    let _: kw::eps = input.parse()?;
                    let _: Token![=] = input.parse()?;
                    eps = Some(parse_expr_what(input, "the regularization width")?);
                }
                if c.sliding.is_some() {
                    return Err(dup());
                }
                c.sliding = Some((e, eps));
            }
            "mode" => {
                let id: Ident = input.parse().map_err(|e| {
                    syn::Error::new(
                        e.span(),
                        "expected the parameter that selects the contact law, e.g. `mode = contact;` (0 = full contact, 1 = compression-only)",
                    )
                })?;
                if c.mode.is_some() {
                    return Err(dup());
                }
                c.mode = Some(id);
            }
            "normal" | "moment" | "torque" | "fraction" | "friction_force" => {
                let id: Ident = input.parse().map_err(|e| {
                    syn::Error::new(
                        e.span(),
                        format!("expected the output name, e.g. `{key} = F_n;`"),
                    )
                })?;
                let slot = match key.to_string().as_str() {
                    "normal" => &mut c.normal,
                    "moment" => &mut c.moment,
                    "fraction" => &mut c.fraction,
                    "friction_force" => &mut c.friction_force,
                    _ => &mut c.torque,
                };
                if slot.is_some() {
                    return Err(dup());
                }
                *slot = Some(id);
            }
            other => {
                return Err(syn::Error::new(
                    key.span(),
                    format!("unknown contact key `{other}`; expected one of {CONTACT_KEYS}"),
                ))
            }
        }
        expect_semi(input, &format!("`{key} = ...`"))?;
    }
    Ok(c)
}

fn parse_to(input: ParseStream) -> syn::Result<Option<Name>> {
    if input.peek(kw::to) {
        let _: kw::to = input.parse()?;
        let other = parse_name(input)?;
        return Ok(Some(other));
    }
    Ok(None)
}

pub(super) fn parse_eq(input: ParseStream) -> syn::Result<EqDecl> {
    let (name, fam) = parse_eq_name(input)?;
    let body;
    syn::braced!(body in input);
    let input = &body;
    let mut lines = Vec::new();
    let mut conds = Vec::new();
    while !input.is_empty() {
        let kw: Ident = input.parse()?;
        let line = match kw.to_string().as_str() {
            "mass" => EqLine::Mass(kw.clone(), parse_expr_what(input, "a mass or inertia")?),
            "damper" | "spring" => {
                let e = parse_expr_what(input, "a coefficient")?;
                let to = parse_to(input)?;
                if kw == "damper" {
                    EqLine::Damper(kw.clone(), e, to)
                } else {
                    EqLine::Spring(kw.clone(), e, to)
                }
            }
            "coulomb" => {
                let force = parse_expr_what(input, "the Coulomb friction force magnitude")?;
                let (mut rate, mut eps, mut equiv) = (None, None, None);
                while input.peek(Token![,]) {
                    let _: Token![,] = input.parse()?;
                    let key: Ident = input.parse()?;
                    let _: Token![=] = input.parse()?;
                    let e = parse_expr_what(input, &format!("an expression for `{key}`"))?;
                    let slot = match key.to_string().as_str() {
                        "rate" => &mut rate,
                        "eps" => &mut eps,
                        "equiv" => &mut equiv,
                        other => {
                            return Err(syn::Error::new(
                                key.span(),
                                format!("unknown coulomb option `{other}`; expected `rate`, `eps` or `equiv`"),
                            ))
                        }
                    };
                    if slot.is_some() {
                        return Err(syn::Error::new(key.span(), format!("`{key}` given twice")));
                    }
                    *slot = Some(e);
                }
                EqLine::Coulomb(Box::new(CoulombLine {
                    kw: kw.clone(),
                    force,
                    rate,
                    eps,
                    equiv,
                }))
            }
            "force" => EqLine::Force(kw.clone(), parse_expr_what(input, "a force expression")?),
            "rate" => EqLine::Rate(kw.clone(), parse_expr_what(input, "a rate expression")?),
            other => {
                return Err(syn::Error::new(
                    kw.span(),
                    format!("unknown equation line `{other}`; expected mass, damper, spring, coulomb, force (second-order DOF) or rate (first-order state)"),
                ))
            }
        };
        conds.push(parse_cond_opt(input)?);
        expect_semi(input, &format!("the `{kw}` line"))?;
        lines.push(line);
    }
    Ok(EqDecl {
        name,
        fam,
        lines,
        conds,
    })
}

/// `NAME`, `NAME[INDEX]` (one element) or `NAME[i in RANGE]` (a family of equations).
fn parse_eq_name(input: ParseStream) -> syn::Result<(Name, Option<Binder>)> {
    if input.peek(Ident) && input.peek2(syn::token::Bracket) {
        let fork = input.fork();
        let _: Ident = fork.parse()?;
        let content;
        syn::bracketed!(content in fork);
        if content.peek(Ident) && content.peek2(Token![in]) {
            let head: Ident = input.parse()?;
            let fam = parse_family(input)?;
            return Ok((Name::plain(head), fam));
        }
    }
    Ok((parse_name(input)?, None))
}

pub(super) fn parse_block(input: ParseStream, kw: Ident) -> syn::Result<BlockDecl> {
    let is_stiffness = kw == "stiffness";
    if !input.peek(syn::token::Paren) {
        return Err(input.error(format!("expected `{kw} (dof_a, dof_b, ...) = [..; ..];`")));
    }
    let content;
    syn::parenthesized!(content in input);
    let names = content.parse_terminated(parse_name, Token![,])?;
    let dofs: Vec<Name> = names.into_iter().collect();
    let _: Token![=] = input.parse()?;
    if !input.peek(syn::token::Bracket) {
        return Err(input.error("expected a matrix `[a, b; c, d]`"));
    }
    let inner;
    let br = syn::bracketed!(inner in input);
    let mut rows = vec![Vec::new()];
    while !inner.is_empty() {
        rows.last_mut()
            .expect("rows is never empty")
            .push(parse_expr_what(&inner, "a matrix entry")?);
        if inner.is_empty() {
            break;
        }
        if inner.peek(Token![,]) {
            let _: Token![,] = inner.parse()?;
        } else if inner.peek(Token![;]) {
            let _: Token![;] = inner.parse()?;
            rows.push(Vec::new());
        } else {
            return Err(inner.error("expected `,` between entries or `;` between rows"));
        }
    }
    let cond = parse_cond_opt(input)?;
    expect_semi(input, "the matrix")?;
    Ok(BlockDecl {
        kw,
        is_stiffness,
        dofs,
        rows,
        bracket: Sp {
            lo: br.span.open(),
            hi: br.span.close(),
        },
        cond,
    })
}

fn parse_beam_end(input: ParseStream) -> syn::Result<Option<(Name, Name)>> {
    if input.peek(Ident) {
        let g: Ident = input.parse()?;
        if g == "ground" {
            return Ok(None);
        }
        return Err(syn::Error::new(
            g.span(),
            "expected a beam end `(deflection_dof, slope_dof)` or `ground`",
        ));
    }
    if !input.peek(syn::token::Paren) {
        return Err(input.error("expected a beam end `(deflection_dof, slope_dof)` or `ground`"));
    }
    let content;
    syn::parenthesized!(content in input);
    let a = parse_name(&content)?;
    let _: Token![,] = content.parse()?;
    let b = parse_name(&content)?;
    if !content.is_empty() {
        return Err(content.error("expected exactly two DOFs: `(deflection_dof, slope_dof)`"));
    }
    Ok(Some((a, b)))
}

pub(super) fn parse_beam(input: ParseStream, kw: Ident) -> syn::Result<BeamDecl> {
    let e1 = parse_beam_end(input)?;
    if !(input.peek(Token![-]) && input.peek2(Token![-])) {
        return Err(input.error("expected `--` between the two beam ends"));
    }
    let _: Token![-] = input.parse()?;
    let _: Token![-] = input.parse()?;
    let e2 = parse_beam_end(input)?;
    let (mut ei, mut len, mut mass, mut damping) = (None, None, None, None);
    loop {
        let key: Ident = input.parse().map_err(|e| {
            syn::Error::new(
                e.span(),
                "expected `EI = EXPR`, `L = EXPR`, `mass = EXPR` or `damping = EXPR`",
            )
        })?;
        let _: Token![=] = input.parse()?;
        let e = parse_expr_what(input, &format!("an expression for `{key}`"))?;
        let slot = match key.to_string().as_str() {
            "EI" => &mut ei,
            "L" => &mut len,
            "mass" => &mut mass,
            "damping" => &mut damping,
            other => {
                return Err(syn::Error::new(
                    key.span(),
                    format!("unknown beam property `{other}`; expected `EI` (lb*in^2), `L` (in), `mass` (mass per length, lb*s^2/in^2) or `damping` (stiffness-proportional, s)"),
                ))
            }
        };
        if slot.is_some() {
            return Err(syn::Error::new(key.span(), format!("`{key}` given twice")));
        }
        *slot = Some(e);
        if input.peek(Token![,]) {
            let _: Token![,] = input.parse()?;
            continue;
        }
        break;
    }
    let cond = parse_cond_opt(input)?;
    expect_semi(input, "the beam element")?;
    if e1.is_none() && e2.is_none() {
        return Err(syn::Error::new(
            kw.span(),
            "a beam needs at least one end on DOFs, not `ground -- ground`",
        ));
    }
    let (Some(ei), Some(len)) = (ei, len) else {
        return Err(syn::Error::new(
            kw.span(),
            "a beam needs both `EI = EXPR` and `L = EXPR`",
        ));
    };
    Ok(BeamDecl {
        kw,
        ends: [e1, e2],
        ei,
        len,
        mass,
        damping,
        cond,
    })
}
