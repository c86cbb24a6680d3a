//! The `analysis { ... }` block and the comparisons of `check` and `hint`.

use super::expect_semi;
use super::expr::{parse_expr_what, parse_name, parse_signed_number};
use crate::ast::{AnalysisDecl, AxisDecl, CmpOp, HintDecl, PairDecl, Sp};
use syn::parse::ParseStream;
use syn::{Ident, LitStr, Token};

/// A comparison operator `<`, `<=`, `>` or `>=`.
pub(super) fn parse_cmp(input: ParseStream) -> syn::Result<CmpOp> {
    if input.peek(Token![<=]) {
        let _: Token![<=] = input.parse()?;
        Ok(CmpOp::Le)
    } else if input.peek(Token![>=]) {
        let _: Token![>=] = input.parse()?;
        Ok(CmpOp::Ge)
    } else if input.peek(Token![<]) {
        let _: Token![<] = input.parse()?;
        Ok(CmpOp::Lt)
    } else if input.peek(Token![>]) {
        let _: Token![>] = input.parse()?;
        Ok(CmpOp::Gt)
    } else {
        Err(input.error("expected a comparison `<`, `<=`, `>` or `>=`"))
    }
}

const ANALYSIS_KEYS: &str = "map, sweep, signal, columns, pair, hint";

/// `(NAME, START, STOP, COUNT)`.
fn parse_axis(input: ParseStream, key: &Ident) -> syn::Result<AxisDecl> {
    const MSG: &str =
        "expected an axis `(PARAMETER, START, STOP, COUNT)`, e.g. `(P_net, 100, 3000, 59)`";
    if !input.peek(syn::token::Paren) {
        return Err(input.error(format!("`{key}`: {MSG}")));
    }
    let content;
    let paren = syn::parenthesized!(content in input);
    let name = parse_name(&content).map_err(|e| syn::Error::new(e.span(), MSG))?;
    let mut nums = Vec::new();
    for what in ["START", "STOP"] {
        if !content.peek(Token![,]) {
            return Err(content.error(format!("expected `, {what}` in the axis: {MSG}")));
        }
        let _: Token![,] = content.parse()?;
        let (v, _) = parse_signed_number(&content)
            .map_err(|e| syn::Error::new(e.span(), format!("expected the number {what}: {MSG}")))?;
        nums.push(v);
    }
    if !content.peek(Token![,]) {
        return Err(content.error(format!("expected `, COUNT` in the axis: {MSG}")));
    }
    let _: Token![,] = content.parse()?;
    let lit: syn::LitInt = content.parse().map_err(|e| {
        syn::Error::new(
            e.span(),
            format!("expected the number of values COUNT as an integer literal: {MSG}"),
        )
    })?;
    let count: u64 = lit.base10_parse()?;
    if count == 0 {
        return Err(syn::Error::new(
            lit.span(),
            "an axis needs COUNT >= 1 values",
        ));
    }
    if !content.is_empty() {
        return Err(content.error(MSG));
    }
    Ok(AxisDecl {
        name,
        start: nums[0],
        stop: nums[1],
        count,
        span: Sp {
            lo: paren.span.open(),
            hi: paren.span.close(),
        },
    })
}

pub(super) fn parse_analysis(input: ParseStream, kw: Ident) -> syn::Result<AnalysisDecl> {
    let body;
    syn::braced!(body in input);
    let mut a = AnalysisDecl {
        kw,
        map: None,
        sweep: None,
        signal: None,
        columns: Vec::new(),
        pair: None,
        hints: Vec::new(),
    };
    let input = &body;
    while !input.is_empty() {
        let key: Ident = input.parse().map_err(|e| {
            syn::Error::new(
                e.span(),
                format!("expected an analysis item: {ANALYSIS_KEYS}"),
            )
        })?;
        let dup = || syn::Error::new(key.span(), format!("`{key}` given twice in `analysis`"));
        if key == "hint" {
            let lhs =
                parse_expr_what(input, "a condition, e.g. `hint T > F_drag * R_r, \"...\";`")?;
            let op = parse_cmp(input)?;
            let rhs = parse_expr_what(input, "the right-hand side of the comparison")?;
            if !input.peek(Token![,]) {
                return Err(input.error("expected `, \"message\"` after the condition of `hint`"));
            }
            let _: Token![,] = input.parse()?;
            let msg: LitStr = input.parse()?;
            expect_semi(input, "the hint message")?;
            a.hints.push(HintDecl {
                kw: key,
                lhs,
                op,
                rhs,
                msg,
            });
            continue;
        }
        if !input.peek(Token![=]) {
            return Err(input.error(format!("expected `=` after `{key}`")));
        }
        let _: Token![=] = input.parse()?;
        match key.to_string().as_str() {
            "map" => {
                let x = parse_axis(input, &key)?;
                if !input.peek(Token![,]) {
                    return Err(input.error(
                        "expected `, (NAME, START, STOP, COUNT)`: a map has an x and a y axis",
                    ));
                }
                let _: Token![,] = input.parse()?;
                let y = parse_axis(input, &key)?;
                if a.map.is_some() {
                    return Err(dup());
                }
                a.map = Some([x, y]);
            }
            "sweep" => {
                let x = parse_axis(input, &key)?;
                if a.sweep.is_some() {
                    return Err(dup());
                }
                a.sweep = Some(x);
            }
            "signal" => {
                let id = parse_name(input).map_err(|e| {
                    syn::Error::new(
                        e.span(),
                        "expected the name of an output or DOF, e.g. `signal = F_rod;`",
                    )
                })?;
                if a.signal.is_some() {
                    return Err(dup());
                }
                a.signal = Some(id);
            }
            "columns" => {
                if !a.columns.is_empty() {
                    return Err(dup());
                }
                loop {
                    a.columns.push(parse_name(input).map_err(|e| {
                        syn::Error::new(e.span(), "expected the name of an output or DOF")
                    })?);
                    if input.peek(Token![,]) {
                        let _: Token![,] = input.parse()?;
                        continue;
                    }
                    break;
                }
            }
            "pair" => {
                const MSG: &str =
                    "expected `pair = (INSTANCE_A, INSTANCE_B), phase = DOF, load = OUTPUT;`";
                if !input.peek(syn::token::Paren) {
                    return Err(input.error(MSG));
                }
                let content;
                syn::parenthesized!(content in input);
                let i0: Ident = content
                    .parse()
                    .map_err(|e| syn::Error::new(e.span(), MSG))?;
                let _: Token![,] = content
                    .parse()
                    .map_err(|e| syn::Error::new(e.span(), MSG))?;
                let i1: Ident = content
                    .parse()
                    .map_err(|e| syn::Error::new(e.span(), MSG))?;
                if !content.is_empty() {
                    return Err(content.error(MSG));
                }
                let (mut phase, mut load) = (None, None);
                while input.peek(Token![,]) {
                    let _: Token![,] = input.parse()?;
                    let k: Ident = input.parse()?;
                    let _: Token![=] = input.parse()?;
                    let v: Ident = input.parse()?;
                    let slot = match k.to_string().as_str() {
                        "phase" => &mut phase,
                        "load" => &mut load,
                        other => {
                            return Err(syn::Error::new(
                                k.span(),
                                format!(
                                    "unknown `pair` option `{other}`; expected `phase` or `load`"
                                ),
                            ))
                        }
                    };
                    if slot.is_some() {
                        return Err(syn::Error::new(k.span(), format!("`{k}` given twice")));
                    }
                    *slot = Some(v);
                }
                let Some(phase) = phase else {
                    return Err(syn::Error::new(key.span(), "`pair` needs `phase = DOF` (the DOF of each instance whose relative phase classifies a mode)"));
                };
                if a.pair.is_some() {
                    return Err(dup());
                }
                a.pair = Some(PairDecl {
                    kw: key.clone(),
                    instances: [i0, i1],
                    phase,
                    load,
                });
            }
            other => {
                return Err(syn::Error::new(
                    key.span(),
                    format!("unknown analysis item `{other}`; expected one of {ANALYSIS_KEYS}"),
                ))
            }
        }
        expect_semi(input, &format!("`{key} = ...`"))?;
    }
    Ok(a)
}
