//! Expressions, names with subscripts, ranges and compile-time conditions.

use crate::ast::{
    BinOp, Binder, Cond, CondOp, Expr, ExprKind, Name, Range, Sp, Sub, SumExpr, QUAL_SEP,
};
use proc_macro2::Span;
use syn::parse::{Parse, ParseStream};
use syn::{Ident, Token};

/// Custom keywords of expressions.
mod kw {
    syn::custom_keyword!(step);
    syn::custom_keyword!(nonlinear);
    syn::custom_keyword!(linearized);
}

/// A name: `x_s`, `fore.x_s` (→ head `fore__x_s`, spanned at the instance name), optionally
/// with subscripts and members: `x[i + 1]`, `face[j].F_n`, `fore.face[2].F_n`.
pub fn parse_name(input: ParseStream) -> syn::Result<Name> {
    let id: Ident = input.parse()?;
    let mut sp = Sp::one(id.span());
    let mut head = id.clone();
    // `fore.x_s`, and `a.fore.x_s` for an instance of a composite that has instances
    while input.peek(Token![.]) && !input.peek(Token![..]) && input.peek2(Ident) {
        let _: Token![.] = input.parse()?;
        let member: Ident = input.parse()?;
        sp = sp.to(Sp::one(member.span()));
        head = Ident::new(&format!("{head}{QUAL_SEP}{member}"), id.span());
    }
    let mut subs = Vec::new();
    while input.peek(syn::token::Bracket) {
        let content;
        let br = syn::bracketed!(content in input);
        let e = parse_expr_what(&content, "an index expression, e.g. `x[i + 1]`")?;
        if !content.is_empty() {
            return Err(content.error("expected `]` after the index expression"));
        }
        sp = sp.to(Sp::one(br.span.close()));
        subs.push(Sub::Index(e));
        if input.peek(Token![.]) && !input.peek(Token![..]) && input.peek2(Ident) {
            let _: Token![.] = input.parse()?;
            let member: Ident = input.parse()?;
            sp = sp.to(Sp::one(member.span()));
            subs.push(Sub::Member(member));
        }
    }
    Ok(Name { head, subs, sp })
}

impl Parse for Expr {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        parse_bp(input, 0)
    }
}

/// Parse an expression, with a custom message when there is none.
pub fn parse_expr_what(input: ParseStream, what: &str) -> syn::Result<Expr> {
    if input.is_empty() || input.peek(Token![;]) || input.peek(Token![,]) {
        return Err(input.error(format!("expected {what}")));
    }
    parse_bp(input, 0)
}

fn parse_bp(input: ParseStream, min_bp: u8) -> syn::Result<Expr> {
    let mut lhs = parse_prefix(input)?;
    loop {
        let (op, lbp, rbp) = if input.peek(Token![+]) && !input.peek(Token![+=]) {
            (Some(BinOp::Add), 1, 2)
        } else if input.peek(Token![-]) && !input.peek(Token![->]) && !input.peek(Token![-=]) {
            (Some(BinOp::Sub), 1, 2)
        } else if input.peek(Token![*]) && !input.peek(Token![*=]) {
            (Some(BinOp::Mul), 3, 4)
        } else if input.peek(Token![/]) && !input.peek(Token![/=]) {
            (Some(BinOp::Div), 3, 4)
        } else if input.peek(Token![%]) && !input.peek(Token![%=]) {
            (Some(BinOp::Rem), 3, 4)
        } else if input.peek(Token![^]) && !input.peek(Token![^=]) {
            (None, 7, 6)
        } else {
            break;
        };
        if lbp < min_bp {
            break;
        }
        match op {
            Some(op) => {
                let _: proc_macro2::TokenTree = input.parse()?;
                if input.is_empty() || input.peek(Token![;]) || input.peek(Token![,]) {
                    return Err(input.error("expected an operand after the operator"));
                }
                let rhs = parse_bp(input, rbp)?;
                let sp = lhs.sp.to(rhs.sp);
                lhs = Expr {
                    kind: ExprKind::Bin(op, Box::new(lhs), Box::new(rhs)),
                    sp,
                };
            }
            None => {
                let caret: Token![^] = input.parse()?;
                let (n, hi) = parse_int_exponent(input, caret.span)?;
                let sp = Sp { lo: lhs.sp.lo, hi };
                lhs = Expr {
                    kind: ExprKind::Pow(Box::new(lhs), n),
                    sp,
                };
            }
        }
    }
    Ok(lhs)
}

fn parse_int_exponent(input: ParseStream, caret: Span) -> syn::Result<(i32, Span)> {
    const MSG: &str = "the exponent of `^` must be an integer literal, e.g. `x^2` or `r^(-1)`";
    let content;
    let (src, paren) = if input.peek(syn::token::Paren) {
        let _ = syn::parenthesized!(content in input);
        (&content, true)
    } else {
        (input, false)
    };
    let neg = if src.peek(Token![-]) {
        let _: Token![-] = src.parse()?;
        true
    } else {
        false
    };
    if !src.peek(syn::LitInt) {
        return Err(syn::Error::new(
            if src.is_empty() { caret } else { src.span() },
            MSG,
        ));
    }
    let lit: syn::LitInt = src.parse()?;
    let n: i32 = lit
        .base10_parse()
        .map_err(|_| syn::Error::new(lit.span(), MSG))?;
    if paren && !src.is_empty() {
        return Err(src.error(MSG));
    }
    Ok((if neg { -n } else { n }, lit.span()))
}

fn parse_prefix(input: ParseStream) -> syn::Result<Expr> {
    if input.peek(Token![-]) {
        let m: Token![-] = input.parse()?;
        let e = parse_bp(input, 5)?;
        let sp = Sp::one(m.span).to(e.sp);
        return Ok(Expr {
            kind: ExprKind::Neg(Box::new(e)),
            sp,
        });
    }
    if input.peek(syn::token::Paren) {
        let content;
        let paren = syn::parenthesized!(content in input);
        let mut e = parse_expr_what(&content, "an expression inside the parentheses")?;
        if !content.is_empty() {
            return Err(content.error("expected an operator or `)`"));
        }
        e.sp = Sp {
            lo: paren.span.open(),
            hi: paren.span.close(),
        };
        return Ok(e);
    }
    if input.peek(syn::LitFloat) || input.peek(syn::LitInt) {
        let (v, s) = parse_number(input)?;
        return Ok(Expr {
            kind: ExprKind::Num(v),
            sp: Sp::one(s),
        });
    }
    if input.peek(Ident) {
        if input.peek2(syn::token::Paren) {
            let f: Ident = input.parse()?;
            return parse_call(input, f);
        }
        let name = parse_name(input)?;
        let sp = name.sp;
        return Ok(Expr {
            kind: ExprKind::Name(name),
            sp,
        });
    }
    Err(input.error("expected an expression: a number, a name, a function call, `(` or `-`"))
}

/// `f(args)`, `der(dof)`, `sum(j in R, EXPR)` or `regime(nonlinear = E1, linearized = E2)`.
fn parse_call(input: ParseStream, f: Ident) -> syn::Result<Expr> {
    let content;
    let paren = syn::parenthesized!(content in input);
    let sp = Sp {
        lo: f.span(),
        hi: paren.span.close(),
    };
    if f == "der" {
        if !content.peek(Ident) {
            return Err(syn::Error::new(
                paren.span.open(),
                "`der` takes the name of a second-order DOF, e.g. `der(x_s)`",
            ));
        }
        let dof = parse_name(&content)?;
        if !content.is_empty() {
            return Err(content.error("`der` takes exactly one DOF name, e.g. `der(x_s)`"));
        }
        return Ok(Expr {
            kind: ExprKind::Der(dof),
            sp,
        });
    }
    if f == "sum" {
        const MSG: &str = "expected `sum(j in RANGE, EXPR)`, e.g. `sum(j in 1..=10, T[j])`";
        if !(content.peek(Ident) && content.peek2(Token![in])) {
            return Err(content.error(MSG));
        }
        let binder = parse_binder(&content)?;
        let cond = parse_cond_opt(&content)?;
        if !content.peek(Token![,]) {
            return Err(content.error(MSG));
        }
        let _: Token![,] = content.parse()?;
        let body = parse_expr_what(&content, "the summand, e.g. `sum(j in 1..=10, T[j])`")?;
        if !content.is_empty() {
            return Err(content.error("expected `)` after the summand"));
        }
        return Ok(Expr {
            kind: ExprKind::Sum(Box::new(SumExpr { binder, cond, body })),
            sp,
        });
    }
    if f == "regime" {
        const MSG: &str = "expected `regime(nonlinear = EXPR, linearized = EXPR)`";
        if !content.peek(kw::nonlinear) {
            return Err(content.error(MSG));
        }
        let _: kw::nonlinear = content.parse()?;
        let _: Token![=] = content
            .parse()
            .map_err(|e| syn::Error::new(e.span(), MSG))?;
        let a = parse_expr_what(&content, "the nonlinear expression")?;
        if !content.peek(Token![,]) {
            return Err(content.error(MSG));
        }
        let _: Token![,] = content.parse()?;
        if !content.peek(kw::linearized) {
            return Err(content.error(MSG));
        }
        let _: kw::linearized = content.parse()?;
        let _: Token![=] = content
            .parse()
            .map_err(|e| syn::Error::new(e.span(), MSG))?;
        let b = parse_expr_what(&content, "the linearized expression")?;
        if !content.is_empty() {
            return Err(content.error(MSG));
        }
        return Ok(Expr {
            kind: ExprKind::Regime(Box::new(a), Box::new(b)),
            sp,
        });
    }
    let mut args = Vec::new();
    while !content.is_empty() {
        args.push(parse_expr_what(&content, "a function argument")?);
        if content.is_empty() {
            break;
        }
        let _: Token![,] = content.parse().map_err(|e| {
            syn::Error::new(e.span(), "expected `,` or `)` after a function argument")
        })?;
    }
    Ok(Expr {
        kind: ExprKind::Call(f, args),
        sp,
    })
}

/// A numeric literal, optionally preceded by `-`. Returns the value and the literal's span.
pub fn parse_signed_number(input: ParseStream) -> syn::Result<(f64, Span)> {
    if input.peek(Token![-]) {
        let _: Token![-] = input.parse()?;
        let (v, s) = parse_number(input)?;
        return Ok((-v, s));
    }
    parse_number(input)
}

fn parse_number(input: ParseStream) -> syn::Result<(f64, Span)> {
    if input.peek(syn::LitFloat) {
        let l: syn::LitFloat = input.parse()?;
        if !l.suffix().is_empty() {
            return Err(syn::Error::new(
                l.span(),
                "numbers take no type suffix here",
            ));
        }
        let v: f64 = l.base10_parse()?;
        if !v.is_finite() {
            return Err(syn::Error::new(l.span(), "number out of the f64 range"));
        }
        Ok((v, l.span()))
    } else if input.peek(syn::LitInt) {
        let l: syn::LitInt = input.parse()?;
        if !l.suffix().is_empty() {
            return Err(syn::Error::new(
                l.span(),
                "numbers take no type suffix here",
            ));
        }
        let v: f64 = l
            .base10_digits()
            .parse()
            .map_err(|_| syn::Error::new(l.span(), "invalid number literal"))?;
        Ok((v, l.span()))
    } else {
        Err(input.error("expected a number"))
    }
}

/// `LO..=HI`, `LO..HI`, optionally followed by `step S`.
pub fn parse_range(input: ParseStream) -> syn::Result<Range> {
    const MSG: &str = "expected a range `LO..=HI` or `LO..HI` (optionally `step S`), e.g. `1..=N`";
    let lo = parse_expr_what(input, MSG)?;
    let inclusive = if input.peek(Token![..=]) {
        let _: Token![..=] = input.parse()?;
        true
    } else if input.peek(Token![..]) {
        let _: Token![..] = input.parse()?;
        false
    } else {
        return Err(input.error(MSG));
    };
    let hi = parse_expr_what(input, MSG)?;
    let mut sp = lo.sp.to(hi.sp);
    let step = if input.peek(kw::step) {
        let _: kw::step = input.parse()?;
        let s = parse_expr_what(input, "the step of the range, e.g. `2..=10 step 2`")?;
        sp = sp.to(s.sp);
        Some(s)
    } else {
        None
    };
    Ok(Range {
        lo,
        hi,
        inclusive,
        step,
        sp,
    })
}

/// `VAR in RANGE`.
pub fn parse_binder(input: ParseStream) -> syn::Result<Binder> {
    let var: Ident = input.parse()?;
    if !input.peek(Token![in]) {
        return Err(input.error(format!(
            "expected `in` after the index variable: `{var} in 1..=N`"
        )));
    }
    let _: Token![in] = input.parse()?;
    let range = parse_range(input)?;
    Ok(Binder { var, range })
}

/// An optional `if COND`.
pub fn parse_cond_opt(input: ParseStream) -> syn::Result<Option<Cond>> {
    if input.peek(Token![if]) {
        let _: Token![if] = input.parse()?;
        return Ok(Some(parse_cond(input)?));
    }
    Ok(None)
}

/// `a || b`, `a && b`, `!a`, `(a)`, `EXPR op EXPR` with `== != < <= > >=`.
pub fn parse_cond(input: ParseStream) -> syn::Result<Cond> {
    let mut lhs = parse_cond_and(input)?;
    while input.peek(Token![||]) {
        let _: Token![||] = input.parse()?;
        let rhs = parse_cond_and(input)?;
        lhs = Cond::Or(Box::new(lhs), Box::new(rhs));
    }
    Ok(lhs)
}

fn parse_cond_and(input: ParseStream) -> syn::Result<Cond> {
    let mut lhs = parse_cond_unary(input)?;
    while input.peek(Token![&&]) {
        let _: Token![&&] = input.parse()?;
        let rhs = parse_cond_unary(input)?;
        lhs = Cond::And(Box::new(lhs), Box::new(rhs));
    }
    Ok(lhs)
}

fn parse_cond_unary(input: ParseStream) -> syn::Result<Cond> {
    if input.peek(Token![!]) && !input.peek(Token![!=]) {
        let _: Token![!] = input.parse()?;
        return Ok(Cond::Not(Box::new(parse_cond_unary(input)?)));
    }
    if input.peek(syn::token::Paren) {
        // `(cond)` unless the group is the left operand of a comparison, e.g. `(i + 1) < N`
        let fork = input.fork();
        let content;
        syn::parenthesized!(content in fork);
        if let Ok(c) = parse_cond(&content) {
            if content.is_empty() && cond_op(&fork).is_none() {
                let content;
                syn::parenthesized!(content in input);
                let _ = parse_cond(&content)?;
                return Ok(c);
            }
        }
    }
    let a = parse_expr_what(input, "a condition, e.g. `if i < N`")?;
    let Some(op) = cond_op(input) else {
        return Err(input
            .error("expected a comparison `==`, `!=`, `<`, `<=`, `>` or `>=` in the condition"));
    };
    skip_cond_op(input, op)?;
    let b = parse_expr_what(input, "the right-hand side of the comparison")?;
    Ok(Cond::Cmp(Box::new(a), op, Box::new(b)))
}

fn cond_op(input: ParseStream) -> Option<CondOp> {
    if input.peek(Token![==]) {
        Some(CondOp::Eq)
    } else if input.peek(Token![!=]) {
        Some(CondOp::Ne)
    } else if input.peek(Token![<=]) {
        Some(CondOp::Le)
    } else if input.peek(Token![>=]) {
        Some(CondOp::Ge)
    } else if input.peek(Token![<]) {
        Some(CondOp::Lt)
    } else if input.peek(Token![>]) {
        Some(CondOp::Gt)
    } else {
        None
    }
}

fn skip_cond_op(input: ParseStream, op: CondOp) -> syn::Result<()> {
    match op {
        CondOp::Eq => input.parse::<Token![==]>().map(|_| ()),
        CondOp::Ne => input.parse::<Token![!=]>().map(|_| ()),
        CondOp::Le => input.parse::<Token![<=]>().map(|_| ()),
        CondOp::Ge => input.parse::<Token![>=]>().map(|_| ()),
        CondOp::Lt => input.parse::<Token![<]>().map(|_| ()),
        CondOp::Gt => input.parse::<Token![>]>().map(|_| ()),
    }
}
