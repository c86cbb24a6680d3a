//! The syn-based parser of the model text into the [`crate::ast`] tree:
//!
//! * this module — the `model!` input, model items, parameters, DOFs, states, `let`s,
//!   constants, `for` blocks and instances;
//! * [`expr`] — expressions, names with subscripts, ranges and conditions;
//! * [`items`] — contact patches, equations, coupled blocks and beam elements;
//! * [`analysis`] — the `analysis { ... }` block.

mod analysis;
pub mod expr;
mod items;

use crate::ast::{
    Binder, CondOp, ConstDecl, ConstraintKw, DofDecl, DofKindKw, Expr, ForDecl, IncludeDecl, Input,
    InstanceDecl, LetDecl, ModelDecl, ParamDecl, Qty, ReplaceDecl, StateDecl,
};
use expr::{parse_binder, parse_cond_opt, parse_expr_what, parse_name, parse_signed_number};
use proc_macro2::TokenStream;
use syn::parse::{Parse, ParseStream};
use syn::{Attribute, Ident, LitStr, Token};

/// Custom keywords of the DSL that must be recognised by peeking.
pub mod kw {
    syn::custom_keyword!(model);
    syn::custom_keyword!(init);
    syn::custom_keyword!(to);
    syn::custom_keyword!(rate);
    syn::custom_keyword!(eps);
    syn::custom_keyword!(equiv);
    syn::custom_keyword!(component);
}

const MODEL_ITEMS: &str = "name, defaults, const, params, check, dofs, states, ports, let, contact, eq, stiffness, damping, beam, for, instance, include, shared, own, connect, replace, extend, export, analysis";

impl Parse for Input {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let mut components = Vec::new();
        let mut component_tokens: Vec<TokenStream> = Vec::new();
        loop {
            if input.peek(Token![use]) {
                return Err(input.error(USE_OUTSIDE_COMPONENT_MACRO));
            }
            // doc comments may come before `component` (they are the model item's)
            let ahead = input.fork();
            Attribute::parse_outer(&ahead)?;
            if !ahead.peek(kw::component) {
                break;
            }
            let start = input.cursor();
            let docs = parse_docs(input)?;
            let after_docs = input.cursor();
            let _: kw::component = input.parse()?;
            let after_kw = input.cursor();
            let mut m = parse_model_item(input)?;
            if !docs.is_empty() {
                m.docs.splice(0..0, docs);
            }
            components.push(m);
            // the item's tokens without the `component` keyword (the component macro adds it)
            let mut tokens = tokens_between(start, after_docs);
            tokens.extend(tokens_between(after_kw, input.cursor()));
            component_tokens.push(tokens);
        }
        if input.is_empty() {
            // `component model Name { .. }` and nothing after it: a component-only model
            if let (Some(model), Some(model_tokens)) = (components.pop(), component_tokens.pop()) {
                return Ok(Input {
                    components,
                    component_tokens,
                    model,
                    model_tokens,
                    component_only: true,
                });
            }
        }
        let fork = input.fork();
        let model = parse_model_item(input)?;
        if input.peek(Token![use]) {
            return Err(input.error(USE_OUTSIDE_COMPONENT_MACRO));
        }
        if !input.is_empty() {
            return Err(input.error("expected one `model` item only"));
        }
        let model_tokens: TokenStream = fork.parse()?;
        // a model with ports reads DOFs it does not own: with `export`, it is a component
        let component_only = !model.ports.is_empty() && model.export.is_some();
        Ok(Input {
            components,
            component_tokens,
            model,
            model_tokens,
            component_only,
        })
    }
}

/// The message for a `use` line where no component macro forwards it.
const USE_OUTSIDE_COMPONENT_MACRO: &str = "`use path::other_component;` belongs at the start of a component macro's input, which forwards the components to `model!`: `crate::single_wheel::single_wheel_component! { use crate::hydraulics::hydraulics_component; pub model ... }`";

/// The token trees from cursor `start` up to (not including) `end` at the same level.
fn tokens_between(start: syn::buffer::Cursor, end: syn::buffer::Cursor) -> TokenStream {
    let mut out = TokenStream::new();
    let mut c = start;
    while c != end {
        let Some((tt, next)) = c.token_tree() else {
            break;
        };
        out.extend([tt]);
        c = next;
    }
    out
}

impl Parse for ModelDecl {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let m = parse_model_item(input)?;
        if !input.is_empty() {
            return Err(input.error("expected one `model` item only"));
        }
        Ok(m)
    }
}

/// Doc comments (`///`) collected from outer attributes; any other attribute is an error.
pub fn parse_docs(input: ParseStream) -> syn::Result<Vec<String>> {
    let attrs = Attribute::parse_outer(input)?;
    let mut docs = Vec::new();
    for a in attrs {
        if a.path().is_ident("doc") {
            if let syn::Meta::NameValue(nv) = &a.meta {
                if let syn::Expr::Lit(syn::ExprLit {
                    lit: syn::Lit::Str(s),
                    ..
                }) = &nv.value
                {
                    docs.push(s.value().trim().to_string());
                    continue;
                }
            }
        }
        return Err(syn::Error::new_spanned(
            &a,
            "only doc comments (`/// ...`) are allowed on model items",
        ));
    }
    Ok(docs)
}

fn parse_ident_list(input: ParseStream, what: &str) -> syn::Result<Vec<Ident>> {
    let mut out = Vec::new();
    loop {
        let id: Ident = input
            .parse()
            .map_err(|e| syn::Error::new(e.span(), format!("expected {what}")))?;
        out.push(id);
        if input.peek(Token![,]) {
            let _: Token![,] = input.parse()?;
            continue;
        }
        break;
    }
    expect_semi(input, "the list")?;
    Ok(out)
}

fn expect_semi(input: ParseStream, after: &str) -> syn::Result<()> {
    if input.peek(Token![;]) {
        let _: Token![;] = input.parse()?;
        Ok(())
    } else {
        Err(input.error(format!("expected `;` after {after}")))
    }
}

fn parse_unit(input: ParseStream, name: &Ident, what: &str, example: &str) -> syn::Result<LitStr> {
    if !input.peek(Token![:]) {
        return Err(syn::Error::new(
            name.span(),
            format!("{what} `{name}` has no unit; write `{name}: {example}`"),
        ));
    }
    let _: Token![:] = input.parse()?;
    if !input.peek(LitStr) {
        return Err(input.error(format!(
            "expected the unit of `{name}` as a string literal, e.g. `{name}: {example}`"
        )));
    }
    input.parse()
}

/// An optional family binder after a declared name: `x[i in 1..=N]`.
fn parse_family(input: ParseStream) -> syn::Result<Option<Binder>> {
    if !input.peek(syn::token::Bracket) {
        return Ok(None);
    }
    let content;
    syn::bracketed!(content in input);
    if !(content.peek(Ident) && content.peek2(Token![in])) {
        return Err(content.error(
            "a declaration takes a family range, e.g. `x[i in 1..=N]` (subscripts like `x[3]` refer to elements)",
        ));
    }
    let b = parse_binder(&content)?;
    if !content.is_empty() {
        return Err(content.error("expected `]` after the family range"));
    }
    Ok(Some(b))
}

/// One `[docs] [pub] model Name { ... }` item.
pub fn parse_model_item(input: ParseStream) -> syn::Result<ModelDecl> {
    let docs = parse_docs(input)?;
    let vis: syn::Visibility = input.parse()?;
    if !input.peek(kw::model) {
        return Err(input.error("expected `model Name { ... }` (optionally `pub model`)"));
    }
    let _: kw::model = input.parse()?;
    let ident: Ident = input.parse()?;
    // `model OneStage = MultiStage(N_rot = 1) { ... }`: the component's text, included
    let reuse = if input.peek(Token![=]) {
        let eq: Token![=] = input.parse()?;
        let component: Ident = input.parse().map_err(|e| {
            syn::Error::new(
                e.span(),
                "expected the component model's name: `model OneStage = MultiStage(N_rot = 1) { ... }`",
            )
        })?;
        let overrides = parse_overrides(input)?;
        Some(IncludeDecl {
            kw: Ident::new("include", eq.span),
            component,
            overrides,
        })
    } else {
        None
    };
    let body;
    syn::braced!(body in input);
    let mut m = ModelDecl::empty(docs, vis, ident);
    m.includes.extend(reuse);
    parse_items(&body, &mut m)?;
    Ok(m)
}

/// The items of a model body (or of a `for` block) into `m`.
fn parse_items(input: ParseStream, m: &mut ModelDecl) -> syn::Result<()> {
    while !input.is_empty() {
        let docs = parse_docs(input)?;
        if input.peek(Token![let]) {
            let _: Token![let] = input.parse()?;
            let name: Ident = input.parse()?;
            let fam = parse_family(input)?;
            let unit = parse_unit(input, &name, "let", "\"lb\" = EXPR")?;
            let _: Token![=] = input.parse()?;
            let expr = parse_expr_what(input, &format!("an expression for `{name}`"))?;
            expect_semi(input, "the `let` expression")?;
            m.quantity_order.push(Qty::Let(m.lets.len()));
            m.lets.push(LetDecl {
                docs,
                name,
                fam,
                unit,
                expr,
            });
            continue;
        }
        if input.peek(Token![const]) {
            let _: Token![const] = input.parse()?;
            let name: Ident = input.parse()?;
            if !input.peek(Token![=]) {
                return Err(input.error(format!(
                    "expected `= INTEGER` after the constant's name: `const {name} = 5;`"
                )));
            }
            let _: Token![=] = input.parse()?;
            let (expr, bounds) = parse_const_value(input)?;
            expect_semi(input, "the constant")?;
            m.consts.push(ConstDecl { name, expr, bounds });
            continue;
        }
        if input.peek(Token![for]) {
            let f: Token![for] = input.parse()?;
            let binder = parse_binder(input)?;
            let cond = parse_cond_opt(input)?;
            if !input.peek(syn::token::Brace) {
                return Err(input.error("expected `{ items }` after the `for` range"));
            }
            let body;
            syn::braced!(body in input);
            let kw = Ident::new("for", f.span);
            let mut inner = ModelDecl::empty(Vec::new(), syn::Visibility::Inherited, kw.clone());
            parse_items(&body, &mut inner)?;
            m.fors.push(ForDecl {
                kw,
                binder,
                cond,
                body: Box::new(inner),
            });
            continue;
        }
        let kw: Ident = input.parse().map_err(|e| {
            syn::Error::new(e.span(), format!("expected a model item: {MODEL_ITEMS}"))
        })?;
        match kw.to_string().as_str() {
            "name" | "defaults" => {
                let _: Token![=] = input.parse()?;
                let s: LitStr = input.parse()?;
                expect_semi(input, "the string")?;
                let slot = if kw == "name" {
                    &mut m.name
                } else {
                    &mut m.defaults
                };
                if slot.is_some() {
                    return Err(syn::Error::new(kw.span(), format!("`{kw}` given twice")));
                }
                *slot = Some(s);
            }
            "params" => {
                let content;
                syn::braced!(content in input);
                while !content.is_empty() {
                    m.params.push(parse_param(&content)?);
                    if content.is_empty() {
                        break;
                    }
                    let _: Token![,] = content.parse().map_err(|e| {
                        syn::Error::new(e.span(), "expected `,` after the parameter")
                    })?;
                }
            }
            "check" => {
                let lhs = parse_expr_what(input, "a condition, e.g. `check R_i < R_o, \"...\";`")?;
                let op = analysis::parse_cmp(input)?;
                let rhs = parse_expr_what(input, "the right-hand side of the comparison")?;
                if !input.peek(Token![,]) {
                    return Err(
                        input.error("expected `, \"message\"` after the condition of `check`")
                    );
                }
                let _: Token![,] = input.parse()?;
                let msg: LitStr = input.parse()?;
                expect_semi(input, "the check message")?;
                m.checks.push(crate::ast::CheckDecl {
                    lhs,
                    op,
                    rhs,
                    msg,
                    kw,
                });
            }
            "dofs" => {
                let content;
                syn::braced!(content in input);
                while !content.is_empty() {
                    m.dofs.push(parse_dof(&content)?);
                    if content.is_empty() {
                        break;
                    }
                    let _: Token![,] = content.parse()?;
                }
            }
            "states" => {
                let content;
                syn::braced!(content in input);
                while !content.is_empty() {
                    let docs = parse_docs(&content)?;
                    let name: Ident = content.parse()?;
                    let fam = parse_family(&content)?;
                    let unit = parse_unit(&content, &name, "state", "\"rad/s\"")?;
                    let init = parse_init(&content)?;
                    m.states.push(StateDecl {
                        docs,
                        name,
                        fam,
                        unit,
                        init,
                    });
                    if content.is_empty() {
                        break;
                    }
                    let _: Token![,] = content.parse()?;
                }
            }
            "contact" => {
                let c = items::parse_contact(input, docs)?;
                m.quantity_order.push(Qty::Contact(m.contacts.len()));
                m.contacts.push(c);
            }
            "eq" => m.eqs.push(items::parse_eq(input)?),
            "stiffness" | "damping" => m.blocks.push(items::parse_block(input, kw)?),
            "beam" => m.beams.push(items::parse_beam(input, kw)?),
            "export" => {
                let mac: Ident = input.parse().map_err(|e| {
                    syn::Error::new(
                        e.span(),
                        "expected the component macro name, e.g. `export single_wheel_component;`",
                    )
                })?;
                expect_semi(input, "the macro name")?;
                if m.export.is_some() {
                    return Err(syn::Error::new(kw.span(), "`export` given twice"));
                }
                m.export = Some(mac);
            }
            "instance" => {
                let name: Ident = input.parse()?;
                if !input.peek(Token![=]) {
                    return Err(input.error(format!(
                        "expected `= Component` after the instance name: `instance {name} = Component;`"
                    )));
                }
                let _: Token![=] = input.parse()?;
                let component: Ident = input.parse().map_err(|e| {
                    syn::Error::new(
                        e.span(),
                        "expected the component model's name, e.g. `instance fore = SingleWheel;`",
                    )
                })?;
                let overrides = parse_overrides(input)?;
                expect_semi(input, "the instance")?;
                m.instances.push(InstanceDecl {
                    docs,
                    name,
                    component,
                    overrides,
                });
            }
            "include" => {
                let component: Ident = input.parse().map_err(|e| {
                    syn::Error::new(
                        e.span(),
                        "expected the component model's name, e.g. `include SingleWheel;`",
                    )
                })?;
                let overrides = parse_overrides(input)?;
                expect_semi(input, "the include")?;
                m.includes.push(IncludeDecl {
                    kw,
                    component,
                    overrides,
                });
            }
            "ports" => {
                let content;
                syn::braced!(content in input);
                while !content.is_empty() {
                    m.ports.push(parse_dof(&content)?);
                    if content.is_empty() {
                        break;
                    }
                    let _: Token![,] = content.parse()?;
                }
            }
            "connect" => {
                loop {
                    let port = parse_name(input)?;
                    if !input.peek(Token![=]) {
                        return Err(input.error(
                            "expected `= DOF` after the port: `connect x_p = x_s, phi_p = phi_s;`",
                        ));
                    }
                    let _: Token![=] = input.parse()?;
                    let dof = parse_name(input)?;
                    m.connects.push((port, dof));
                    if input.peek(Token![,]) {
                        let _: Token![,] = input.parse()?;
                        continue;
                    }
                    break;
                }
                expect_semi(input, "the connections")?;
            }
            "replace" => {
                if !input.peek(Token![let]) {
                    return Err(input.error("expected `replace let NAME = EXPR;`"));
                }
                let _: Token![let] = input.parse()?;
                let name = parse_name(input)?;
                let unit = if input.peek(Token![:]) {
                    let _: Token![:] = input.parse()?;
                    Some(input.parse::<LitStr>()?)
                } else {
                    None
                };
                if !input.peek(Token![=]) {
                    return Err(input.error("expected `= EXPR`: `replace let NAME = EXPR;`"));
                }
                let _: Token![=] = input.parse()?;
                let expr = parse_expr_what(input, "the replacement expression")?;
                expect_semi(input, "the replacement")?;
                m.replaces.push(ReplaceDecl {
                    kw,
                    name,
                    unit,
                    expr,
                });
            }
            "extend" => {
                let eq: Ident = input.parse()?;
                if eq != "eq" {
                    return Err(syn::Error::new(
                        eq.span(),
                        "expected `extend eq NAME { lines }`",
                    ));
                }
                m.extends.push(items::parse_eq(input)?);
            }
            "analysis" => {
                if m.analysis.is_some() {
                    return Err(syn::Error::new(kw.span(), "`analysis` given twice"));
                }
                m.analysis = Some(analysis::parse_analysis(input, kw)?);
            }
            "shared" => m.shared.extend(parse_ident_list(
                input,
                "the name of a DOF of the instances",
            )?),
            "own" => m.own.extend(parse_ident_list(
                input,
                "the name of a component parameter",
            )?),
            other => {
                return Err(syn::Error::new(
                    kw.span(),
                    format!("unknown model item `{other}`; expected one of {MODEL_ITEMS}"),
                ))
            }
        }
    }
    Ok(())
}

/// The value of a `const` and its optional range: `6`, `2 * N + 1`, `6 (>= 2)`,
/// `5 (>= 1, <= N_max)`. The range is the last parenthesized group before the `;` when it
/// starts with a comparison (so `2 * (N + 1)` stays an expression).
fn parse_const_value(input: ParseStream) -> syn::Result<(Expr, Vec<(CondOp, Expr)>)> {
    use proc_macro2::{Delimiter, TokenTree};
    use syn::parse::Parser;
    let mut toks: Vec<TokenTree> = Vec::new();
    let mut c = input.cursor();
    while let Some((tt, next)) = c.token_tree() {
        if matches!(&tt, TokenTree::Punct(p) if p.as_char() == ';') {
            break;
        }
        toks.push(tt);
        c = next;
    }
    let is_range = |t: &TokenTree| match t {
        TokenTree::Group(g) if g.delimiter() == Delimiter::Parenthesis => matches!(
            g.stream().into_iter().next(),
            Some(TokenTree::Punct(p)) if matches!(p.as_char(), '<' | '>' | '=')
        ),
        _ => false,
    };
    let range = toks.last().filter(|t| is_range(t)).cloned();
    let n_expr = toks.len() - usize::from(range.is_some());
    for _ in 0..toks.len() {
        let _: TokenTree = input.parse()?;
    }
    let value: TokenStream = toks[..n_expr].iter().cloned().collect();
    let at = toks.first().map_or(input.span(), TokenTree::span);
    let expr = (|s: ParseStream| {
        let e = if s.is_empty() {
            Err(syn::Error::new(
                at,
                "expected an integer constant expression, e.g. `2 * N + 1`",
            ))
        } else {
            parse_expr_what(s, "an integer constant expression, e.g. `2 * N + 1`")
        }?;
        if !s.is_empty() {
            return Err(s.error(
                "expected `;` after the constant (a range is written last: `const N = 6 (>= 2);`)",
            ));
        }
        Ok(e)
    })
    .parse2(value)?;
    let mut bounds = Vec::new();
    if let Some(TokenTree::Group(g)) = range {
        let parse_bounds = |s: ParseStream| {
            while !s.is_empty() {
                let op = if s.peek(Token![>=]) {
                    let _: Token![>=] = s.parse()?;
                    CondOp::Ge
                } else if s.peek(Token![<=]) {
                    let _: Token![<=] = s.parse()?;
                    CondOp::Le
                } else if s.peek(Token![==]) {
                    let _: Token![==] = s.parse()?;
                    CondOp::Eq
                } else if s.peek(Token![>]) {
                    let _: Token![>] = s.parse()?;
                    CondOp::Gt
                } else if s.peek(Token![<]) {
                    let _: Token![<] = s.parse()?;
                    CondOp::Lt
                } else {
                    return Err(s.error(
                        "expected a bound of the constant's range: `>= 2`, `<= 12`, `> 0`, `< 100` or `== 5`, e.g. `const N = 6 (>= 2, <= 12);`",
                    ));
                };
                let e = parse_expr_what(s, "the bound, an integer constant expression")?;
                bounds.push((op, e));
                if s.is_empty() {
                    break;
                }
                let _: Token![,] = s.parse()?;
            }
            Ok(())
        };
        parse_bounds.parse2(g.stream())?;
    }
    Ok((expr, bounds))
}

/// Optional constant overrides `(N = EXPR, M = EXPR)` after a component name.
fn parse_overrides(input: ParseStream) -> syn::Result<Vec<(Ident, Expr)>> {
    let mut out = Vec::new();
    if !input.peek(syn::token::Paren) {
        return Ok(out);
    }
    let content;
    syn::parenthesized!(content in input);
    while !content.is_empty() {
        let name: Ident = content.parse()?;
        if !content.peek(Token![=]) {
            return Err(content.error(format!(
                "expected `{name} = INTEGER`: a constant override of the component"
            )));
        }
        let _: Token![=] = content.parse()?;
        let e = parse_expr_what(&content, "an integer constant expression")?;
        out.push((name, e));
        if content.is_empty() {
            break;
        }
        let _: Token![,] = content.parse()?;
    }
    Ok(out)
}

fn parse_dof(content: ParseStream) -> syn::Result<DofDecl> {
    let docs = parse_docs(content)?;
    let name: Ident = content.parse()?;
    let fam = parse_family(content)?;
    if !content.peek(Token![:]) {
        return Err(syn::Error::new(
            name.span(),
            format!("DOF `{name}` needs a kind; write `{name}: translation` or `{name}: rotation`"),
        ));
    }
    let _: Token![:] = content.parse()?;
    let k: Ident = content.parse()?;
    let kind = match k.to_string().as_str() {
        "translation" => DofKindKw::Translation,
        "rotation" => DofKindKw::Rotation,
        _ => {
            return Err(syn::Error::new(
                k.span(),
                format!("unknown DOF kind `{k}`; expected `translation` or `rotation` (first-order states go in `states {{ ... }}`)"),
            ))
        }
    };
    let init = parse_init(content)?;
    Ok(DofDecl {
        docs,
        name,
        fam,
        kind,
        init,
    })
}

fn parse_init(input: ParseStream) -> syn::Result<Option<Expr>> {
    if input.peek(Token![,]) && input.peek2(kw::init) {
        let _: Token![,] = input.parse()?;
        let _: kw::init = input.parse()?;
        let _: Token![=] = input.parse()?;
        return Ok(Some(parse_expr_what(input, "an initial value")?));
    }
    Ok(None)
}

fn parse_param(input: ParseStream) -> syn::Result<ParamDecl> {
    let docs = parse_docs(input)?;
    let name: Ident = input.parse()?;
    let fam = parse_family(input)?;
    if !input.peek(Token![:]) {
        let value = if input.peek(Token![=]) {
            let f = input.fork();
            let _: Token![=] = f.parse()?;
            parse_signed_number(&f)
                .map(|(v, _)| format!("{v:?}"))
                .unwrap_or_else(|_| "1.0".into())
        } else {
            "1.0".into()
        };
        return Err(syn::Error::new(
            name.span(),
            format!("parameter `{name}` has no unit; write `{name}: \"<unit>\" = {value}` (e.g. \"psi/in\", or \"-\" if dimensionless)"),
        ));
    }
    let _: Token![:] = input.parse()?;
    if !input.peek(LitStr) {
        return Err(input.error(format!(
            "expected the unit of parameter `{name}` as a string literal, e.g. `{name}: \"lb/in\" = 1.0`"
        )));
    }
    let unit: LitStr = input.parse()?;
    if !input.peek(Token![=]) {
        return Err(input.error(format!(
            "expected `= <default value>` after the unit of `{name}`"
        )));
    }
    let _: Token![=] = input.parse()?;
    let number = |input: ParseStream| {
        parse_signed_number(input).map_err(|e| {
            syn::Error::new(
                e.span(),
                format!("expected a numeric default value for `{name}`, e.g. `9.5` or `-3.7e7`"),
            )
        })
    };
    let (mut default, mut default_span, mut defaults) = (0.0, name.span(), None);
    if input.peek(syn::token::Bracket) {
        // one default per element of a family
        let content;
        let br = syn::bracketed!(content in input);
        let mut vals = Vec::new();
        while !content.is_empty() {
            vals.push(number(&content)?);
            if content.is_empty() {
                break;
            }
            let _: Token![,] = content.parse()?;
        }
        if fam.is_none() {
            return Err(syn::Error::new(
                br.span.open(),
                format!("a list of defaults needs a family: `{name}[i in 1..=N]: ... = [..]`"),
            ));
        }
        if let Some(&(v, s)) = vals.first() {
            (default, default_span) = (v, s);
        }
        defaults = Some(vals);
    } else {
        (default, default_span) = number(input)?;
    }
    let mut constraint = ConstraintKw::Finite;
    if input.peek(syn::token::Paren) {
        let content;
        syn::parenthesized!(content in input);
        let c: Ident = content.parse()?;
        constraint = match c.to_string().as_str() {
            "positive" => ConstraintKw::Positive,
            "nonneg" => ConstraintKw::NonNeg,
            "finite" => ConstraintKw::Finite,
            _ => {
                return Err(syn::Error::new(
                    c.span(),
                    format!("unknown constraint `{c}`; expected `positive`, `nonneg` or `finite`"),
                ))
            }
        };
        if !content.is_empty() {
            return Err(content.error("expected one constraint"));
        }
    }
    Ok(ParamDecl {
        docs,
        name,
        fam,
        unit,
        default,
        default_span,
        defaults,
        constraint,
    })
}
