//! Syntax tree of the model text and its syn-based parser.
//!
//! Every name keeps its [`Ident`] (and so its span); every expression node keeps the span range
//! [`Sp`] of the tokens it was parsed from, so later passes can point at the offending text.

use proc_macro2::{Span, TokenStream};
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

/// Separator of an instance prefix in internal identifiers: the model text's `fore.x_s` is the
/// identifier `fore__x_s` inside the compiler and `"fore.x_s"` in every public name (DOF,
/// output and parameter names, TOML keys, `--set`). Plain names may not contain it.
pub const QUAL_SEP: &str = "__";

/// A name, optionally qualified by an instance: `x_s` or `fore.x_s` (→ identifier `fore__x_s`,
/// spanned at the instance name).
pub fn parse_name(input: ParseStream) -> syn::Result<Ident> {
    let id: Ident = input.parse()?;
    if input.peek(Token![.]) && !input.peek(Token![..]) && input.peek2(Ident) {
        let _: Token![.] = input.parse()?;
        let member: Ident = input.parse()?;
        return Ok(Ident::new(&format!("{id}{QUAL_SEP}{member}"), id.span()));
    }
    Ok(id)
}

/// The public spelling of an internal name (`fore__x_s` → `fore.x_s`).
pub fn public_name(name: &str) -> String {
    name.replace(QUAL_SEP, ".")
}

/// `(instance, member)` of a qualified internal name.
pub fn split_qualified(name: &str) -> Option<(&str, &str)> {
    name.split_once(QUAL_SEP)
}

/// A span range (first token .. last token) of a piece of model text.
#[derive(Clone, Copy, Debug)]
pub struct Sp {
    pub lo: Span,
    pub hi: Span,
}

impl Sp {
    /// The range of one token.
    pub fn one(s: Span) -> Sp {
        Sp { lo: s, hi: s }
    }
    /// The range from `self` to `other`.
    pub fn to(self, other: Sp) -> Sp {
        Sp {
            lo: self.lo,
            hi: other.hi,
        }
    }
    /// A `syn::Error` underlining the whole range.
    pub fn error(&self, msg: impl std::fmt::Display) -> syn::Error {
        let mut ts = TokenStream::new();
        ts.extend([
            proc_macro2::TokenTree::Ident(Ident::new("lo", self.lo)),
            proc_macro2::TokenTree::Ident(Ident::new("hi", self.hi)),
        ]);
        syn::Error::new_spanned(ts, msg)
    }
}

/// Binary arithmetic operator.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BinOp {
    Add,
    Sub,
    Mul,
    Div,
}

/// An expression of the model text.
#[derive(Clone, Debug)]
pub struct Expr {
    pub kind: ExprKind,
    pub sp: Sp,
}

/// The kinds of expression nodes.
#[derive(Clone, Debug)]
pub enum ExprKind {
    /// A numeric literal.
    Num(f64),
    /// A name: parameter, DOF, state, `let`, contact output, or `x`/`xdot` inside a stress.
    Name(Ident),
    /// `der(dof)`: the velocity of a second-order DOF.
    Der(Ident),
    /// `f(args)` for one of the built-in functions.
    Call(Ident, Vec<Expr>),
    /// Unary minus.
    Neg(Box<Expr>),
    /// `a op b`.
    Bin(BinOp, Box<Expr>, Box<Expr>),
    /// `a ^ n` with an integer literal exponent.
    Pow(Box<Expr>, i32),
}

impl Expr {
    /// Every name the expression refers to (including the argument of `der`).
    pub fn names<'a>(&'a self, out: &mut Vec<&'a Ident>) {
        match &self.kind {
            ExprKind::Num(_) => {}
            ExprKind::Name(i) | ExprKind::Der(i) => out.push(i),
            ExprKind::Call(_, args) => args.iter().for_each(|a| a.names(out)),
            ExprKind::Neg(a) | ExprKind::Pow(a, _) => a.names(out),
            ExprKind::Bin(_, a, b) => {
                a.names(out);
                b.names(out);
            }
        }
    }
}

impl Expr {
    /// Plain-text rendering for messages and generated descriptions (`F_drag * R_r`,
    /// public names: `fore.F_rod`).
    pub fn text(&self) -> String {
        fn paren(e: &Expr) -> String {
            match e.kind {
                ExprKind::Bin(..) | ExprKind::Neg(_) => format!("({})", e.text()),
                _ => e.text(),
            }
        }
        match &self.kind {
            ExprKind::Num(v) => format!("{v}"),
            ExprKind::Name(i) => public_name(&i.to_string()),
            ExprKind::Der(i) => format!("der({})", public_name(&i.to_string())),
            ExprKind::Call(f, a) => format!(
                "{f}({})",
                a.iter().map(Expr::text).collect::<Vec<_>>().join(", ")
            ),
            ExprKind::Neg(a) => format!("-{}", paren(a)),
            ExprKind::Bin(op, a, b) => {
                let o = match op {
                    BinOp::Add => "+",
                    BinOp::Sub => "-",
                    BinOp::Mul => "*",
                    BinOp::Div => "/",
                };
                format!("{} {o} {}", paren(a), paren(b))
            }
            ExprKind::Pow(a, n) => format!("{}^{n}", paren(a)),
        }
    }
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
        let id: Ident = parse_name(input)?;
        if input.peek(syn::token::Paren) {
            let content;
            let paren = syn::parenthesized!(content in input);
            let sp = Sp {
                lo: id.span(),
                hi: paren.span.close(),
            };
            if id == "der" {
                if !content.peek(Ident) {
                    return Err(syn::Error::new(
                        paren.span.open(),
                        "`der` takes the name of a second-order DOF, e.g. `der(x_s)`",
                    ));
                }
                let dof: Ident = parse_name(&content)?;
                if !content.is_empty() {
                    return Err(content.error("`der` takes exactly one DOF name, e.g. `der(x_s)`"));
                }
                return Ok(Expr {
                    kind: ExprKind::Der(dof),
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
            return Ok(Expr {
                kind: ExprKind::Call(id, args),
                sp,
            });
        }
        let sp = Sp::one(id.span());
        return Ok(Expr {
            kind: ExprKind::Name(id),
            sp,
        });
    }
    Err(input.error("expected an expression: a number, a name, a function call, `(` or `-`"))
}

/// A numeric literal, optionally preceded by `-`. Returns the value and the literal's span.
pub fn parse_signed_number(input: ParseStream) -> syn::Result<(f64, Span)> {
    if input.peek(Token![-]) {
        let m: Token![-] = input.parse()?;
        let (v, s) = parse_number(input)?;
        let _ = m;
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

/// Sign constraint of a parameter.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ConstraintKw {
    Finite,
    Positive,
    NonNeg,
}

/// `/// doc  NAME: "unit" = value (constraint)`
#[derive(Clone, Debug)]
pub struct ParamDecl {
    pub docs: Vec<String>,
    pub name: Ident,
    pub unit: LitStr,
    pub default: f64,
    pub default_span: Span,
    pub constraint: ConstraintKw,
}

/// Kind of a second-order DOF.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DofKindKw {
    Translation,
    Rotation,
}

/// `/// doc  NAME: translation|rotation [, init = EXPR]`
#[derive(Clone, Debug)]
pub struct DofDecl {
    pub docs: Vec<String>,
    pub name: Ident,
    pub kind: DofKindKw,
    pub init: Option<Expr>,
}

/// `/// doc  NAME: "unit" [, init = EXPR]`
#[derive(Clone, Debug)]
pub struct StateDecl {
    pub docs: Vec<String>,
    pub name: Ident,
    pub unit: LitStr,
    pub init: Option<Expr>,
}

/// `let NAME: "unit" = EXPR;`
#[derive(Clone, Debug)]
pub struct LetDecl {
    pub docs: Vec<String>,
    pub name: Ident,
    pub unit: LitStr,
    pub expr: Expr,
}

/// Comparison of a `check` clause.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CmpOp {
    Lt,
    Le,
    Gt,
    Ge,
}

impl CmpOp {
    pub fn as_str(self) -> &'static str {
        match self {
            CmpOp::Lt => "<",
            CmpOp::Le => "<=",
            CmpOp::Gt => ">",
            CmpOp::Ge => ">=",
        }
    }
}

/// `check EXPR < EXPR, "message";`
#[derive(Clone, Debug)]
pub struct CheckDecl {
    pub lhs: Expr,
    pub op: CmpOp,
    pub rhs: Expr,
    pub msg: LitStr,
    pub kw: Ident,
}

/// `contact NAME { ... }`
#[derive(Clone, Debug)]
pub struct ContactDecl {
    pub docs: Vec<String>,
    pub name: Ident,
    pub stator: Option<(Ident, Ident)>,
    pub rotor: Option<(Ident, Ident)>,
    pub annulus: Option<(Expr, Expr)>,
    pub stress: Option<Expr>,
    pub friction: Option<Expr>,
    pub sliding: Option<(Expr, Option<Expr>)>,
    pub normal: Option<Ident>,
    pub moment: Option<Ident>,
    pub torque: Option<Ident>,
}

/// One line of an `eq` block.
#[derive(Clone, Debug)]
pub enum EqLine {
    Mass(Ident, Expr),
    Damper(Ident, Expr, Option<Ident>),
    Spring(Ident, Expr, Option<Ident>),
    Coulomb {
        kw: Ident,
        force: Expr,
        rate: Option<Expr>,
        eps: Option<Expr>,
        equiv: Option<Expr>,
    },
    Force(Ident, Expr),
    Rate(Ident, Expr),
}

/// `eq NAME { lines }`
#[derive(Clone, Debug)]
pub struct EqDecl {
    pub name: Ident,
    pub lines: Vec<EqLine>,
}

/// `stiffness (a, b) = [..; ..];` or `damping (..) = [..];`
#[derive(Clone, Debug)]
pub struct BlockDecl {
    pub kw: Ident,
    pub is_stiffness: bool,
    pub dofs: Vec<Ident>,
    pub rows: Vec<Vec<Expr>>,
    pub bracket: Sp,
}

/// `beam (y1, s1) -- (y2, s2) EI = EXPR, L = EXPR;` — an Euler–Bernoulli beam element from
/// end 1 to end 2 (z runs from end 1 to end 2, slope s = dy/dz); either end may be `ground`.
#[derive(Clone, Debug)]
pub struct BeamDecl {
    pub kw: Ident,
    /// (deflection DOF, slope DOF) of each end; `None` = clamped to ground.
    pub ends: [Option<(Ident, Ident)>; 2],
    pub ei: Expr,
    pub len: Expr,
}

/// `/// doc  instance NAME = Component;` — one instance of a component model.
#[derive(Clone, Debug)]
pub struct InstanceDecl {
    pub docs: Vec<String>,
    pub name: Ident,
    pub component: Ident,
}

/// A named quantity in declaration order: `let` number `i` or contact number `i`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Qty {
    Let(usize),
    Contact(usize),
}

/// The whole `model` item.
#[derive(Clone, Debug)]
pub struct ModelDecl {
    pub docs: Vec<String>,
    pub vis: syn::Visibility,
    pub ident: Ident,
    pub name: Option<LitStr>,
    pub defaults: Option<LitStr>,
    pub params: Vec<ParamDecl>,
    pub checks: Vec<CheckDecl>,
    pub dofs: Vec<DofDecl>,
    pub states: Vec<StateDecl>,
    pub lets: Vec<LetDecl>,
    pub contacts: Vec<ContactDecl>,
    /// Declaration order of lets and contacts.
    pub quantity_order: Vec<Qty>,
    pub eqs: Vec<EqDecl>,
    pub blocks: Vec<BlockDecl>,
    pub beams: Vec<BeamDecl>,
    /// `export MACRO;`: the model text is also emitted as the component macro `MACRO!`.
    pub export: Option<Ident>,
    /// `instance NAME = Component;` items (composition).
    pub instances: Vec<InstanceDecl>,
    /// `shared DOF, ...;`: DOFs of the instances merged into one DOF of this model.
    pub shared: Vec<Ident>,
    /// `own PARAM, ...;`: component parameters each instance has its own copy of.
    pub own: Vec<Ident>,
    /// `analysis { ... }`: what the analyses use of this model by default.
    pub analysis: Option<AnalysisDecl>,
    /// Produced by flattening a composite ([`crate::compose`]): qualified names are legal.
    pub composed: bool,
}

/// A default grid axis `(NAME, START, STOP, COUNT)` of an `analysis` block.
#[derive(Clone, Debug)]
pub struct AxisDecl {
    pub name: Ident,
    pub start: f64,
    pub stop: f64,
    pub count: u64,
    /// The whole `( ... )` group.
    pub span: Sp,
}

/// `pair = (a, b), phase = DOF, load = OUTPUT;` of an `analysis` block.
#[derive(Clone, Debug)]
pub struct PairDecl {
    pub kw: Ident,
    pub instances: [Ident; 2],
    pub phase: Ident,
    pub load: Option<Ident>,
}

/// `hint LHS > RHS, "message";` of an `analysis` block.
#[derive(Clone, Debug)]
pub struct HintDecl {
    pub kw: Ident,
    pub lhs: Expr,
    pub op: CmpOp,
    pub rhs: Expr,
    pub msg: LitStr,
}

/// `analysis { map = ..; sweep = ..; signal = ..; columns = ..; pair = ..; hint ..; }`: what
/// the analyses use of this model by default (nothing outside the model text names a
/// quantity of the model).
#[derive(Clone, Debug)]
pub struct AnalysisDecl {
    pub kw: Ident,
    /// Default stability-map axes (x, y).
    pub map: Option<[AxisDecl; 2]>,
    /// Default one-parameter sweep.
    pub sweep: Option<AxisDecl>,
    /// The signal a time history analyses (spectrum, growth rate, limit cycle).
    pub signal: Option<Ident>,
    /// Default time-history output columns (after the states).
    pub columns: Vec<Ident>,
    pub pair: Option<PairDecl>,
    pub hints: Vec<HintDecl>,
}

/// The input of `model!`: components available for instancing, then the model to compile.
#[derive(Clone, Debug)]
pub struct Input {
    /// `component <model item>` entries (inline, or supplied by a component macro).
    pub components: Vec<ModelDecl>,
    pub model: ModelDecl,
    /// The tokens of the model item itself (what `export` re-emits).
    pub model_tokens: TokenStream,
}

impl Parse for Input {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let mut components = Vec::new();
        while input.peek(kw::component) {
            let _: kw::component = input.parse()?;
            components.push(parse_model_item(input)?);
        }
        let fork = input.fork();
        let model = parse_model_item(input)?;
        if !input.is_empty() {
            return Err(input.error("expected one `model` item only"));
        }
        let model_tokens: TokenStream = fork.parse()?;
        Ok(Input {
            components,
            model,
            model_tokens,
        })
    }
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

impl Parse for ModelDecl {
    fn parse(input: ParseStream) -> syn::Result<Self> {
        let m = parse_model_item(input)?;
        if !input.is_empty() {
            return Err(input.error("expected one `model` item only"));
        }
        Ok(m)
    }
}

/// One `[docs] [pub] model Name { ... }` item.
pub fn parse_model_item(input: ParseStream) -> syn::Result<ModelDecl> {
    {
        let docs = parse_docs(input)?;
        let vis: syn::Visibility = input.parse()?;
        if !input.peek(kw::model) {
            return Err(input.error("expected `model Name { ... }` (optionally `pub model`)"));
        }
        let _: kw::model = input.parse()?;
        let ident: Ident = input.parse()?;
        let body;
        syn::braced!(body in input);
        let mut m = ModelDecl {
            docs,
            vis,
            ident,
            name: None,
            defaults: None,
            params: Vec::new(),
            checks: Vec::new(),
            dofs: Vec::new(),
            states: Vec::new(),
            lets: Vec::new(),
            contacts: Vec::new(),
            quantity_order: Vec::new(),
            eqs: Vec::new(),
            blocks: Vec::new(),
            beams: Vec::new(),
            export: None,
            instances: Vec::new(),
            shared: Vec::new(),
            own: Vec::new(),
            analysis: None,
            composed: false,
        };
        let input = &body;
        while !input.is_empty() {
            let docs = parse_docs(input)?;
            if input.peek(Token![let]) {
                let _: Token![let] = input.parse()?;
                let name: Ident = input.parse()?;
                let unit = parse_unit(input, &name, "let", "\"lb\" = EXPR")?;
                let _: Token![=] = input.parse()?;
                let expr = parse_expr_what(input, &format!("an expression for `{name}`"))?;
                expect_semi(input, "the `let` expression")?;
                m.quantity_order.push(Qty::Let(m.lets.len()));
                m.lets.push(LetDecl {
                    docs,
                    name,
                    unit,
                    expr,
                });
                continue;
            }
            let kw: Ident = input.parse().map_err(|e| {
                syn::Error::new(
                    e.span(),
                    "expected a model item: name, defaults, params, check, dofs, states, let, contact, eq, stiffness, damping, beam, instance, shared, own, export or analysis",
                )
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
                    let op = parse_cmp(input)?;
                    let rhs = parse_expr_what(input, "the right-hand side of the comparison")?;
                    if !input.peek(Token![,]) {
                        return Err(input.error(
                            "expected `, \"message\"` after the condition of `check`",
                        ));
                    }
                    let _: Token![,] = input.parse()?;
                    let msg: LitStr = input.parse()?;
                    expect_semi(input, "the check message")?;
                    m.checks.push(CheckDecl {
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
                        let docs = parse_docs(&content)?;
                        let name: Ident = content.parse()?;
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
                        let init = parse_init(&content)?;
                        m.dofs.push(DofDecl {
                            docs,
                            name,
                            kind,
                            init,
                        });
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
                        let unit = parse_unit(&content, &name, "state", "\"rad/s\"")?;
                        let init = parse_init(&content)?;
                        m.states.push(StateDecl {
                            docs,
                            name,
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
                    let c = parse_contact(input, docs)?;
                    m.quantity_order.push(Qty::Contact(m.contacts.len()));
                    m.contacts.push(c);
                }
                "eq" => m.eqs.push(parse_eq(input)?),
                "stiffness" | "damping" => m.blocks.push(parse_block(input, kw)?),
                "beam" => m.beams.push(parse_beam(input, kw)?),
                "export" => {
                    let mac: Ident = input.parse().map_err(|e| {
                        syn::Error::new(e.span(), "expected the component macro name, e.g. `export single_wheel_component;`")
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
                        syn::Error::new(e.span(), "expected the component model's name, e.g. `instance fore = SingleWheel;`")
                    })?;
                    expect_semi(input, "the instance")?;
                    m.instances.push(InstanceDecl {
                        docs,
                        name,
                        component,
                    });
                }
                "analysis" => {
                    if m.analysis.is_some() {
                        return Err(syn::Error::new(kw.span(), "`analysis` given twice"));
                    }
                    m.analysis = Some(parse_analysis(input, kw)?);
                }
                "shared" => m.shared.extend(parse_ident_list(input, "the name of a DOF of the instances")?),
                "own" => m.own.extend(parse_ident_list(input, "the name of a component parameter")?),
                other => {
                    return Err(syn::Error::new(
                        kw.span(),
                        format!("unknown model item `{other}`; expected one of name, defaults, params, check, dofs, states, let, contact, eq, stiffness, damping, beam, instance, shared, own, export, analysis"),
                    ))
                }
            }
        }
        Ok(m)
    }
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
    let (default, default_span) = parse_signed_number(input).map_err(|e| {
        syn::Error::new(
            e.span(),
            format!("expected a numeric default value for `{name}`, e.g. `9.5` or `-3.7e7`"),
        )
    })?;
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
        unit,
        default,
        default_span,
        constraint,
    })
}

fn parse_dof_pair(input: ParseStream, key: &Ident) -> syn::Result<(Ident, Ident)> {
    if !input.peek(syn::token::Paren) {
        return Err(input.error(format!("expected `{key} = (translation_dof, yaw_dof);`")));
    }
    let content;
    syn::parenthesized!(content in input);
    let a: Ident = parse_name(&content)?;
    let _: Token![,] = content.parse()?;
    let b: Ident = parse_name(&content)?;
    if !content.is_empty() {
        return Err(content.error("expected exactly two DOFs: `(translation_dof, yaw_dof)`"));
    }
    Ok((a, b))
}

const CONTACT_KEYS: &str =
    "stator, rotor, annulus, stress, friction, sliding, normal, moment, torque";

fn parse_contact(input: ParseStream, docs: Vec<String>) -> syn::Result<ContactDecl> {
    let name: Ident = input.parse()?;
    let body;
    syn::braced!(body in input);
    let mut c = ContactDecl {
        docs,
        name,
        stator: None,
        rotor: None,
        annulus: None,
        stress: None,
        friction: None,
        sliding: None,
        normal: None,
        moment: None,
        torque: None,
    };
    let input = &body;
    while !input.is_empty() {
        let key: Ident = input.parse()?;
        if !input.peek(Token![=]) {
            return Err(input.error(format!("expected `=` after `{key}`")));
        }
        let _: Token![=] = input.parse()?;
        let dup = || syn::Error::new(key.span(), format!("`{key}` given twice in contact"));
        match key.to_string().as_str() {
            "stator" | "rotor" => {
                let pair = parse_dof_pair(input, &key)?;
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
            "normal" | "moment" | "torque" => {
                let id: Ident = input.parse().map_err(|e| {
                    syn::Error::new(
                        e.span(),
                        format!("expected the output name, e.g. `{key} = F_n;`"),
                    )
                })?;
                let slot = match key.to_string().as_str() {
                    "normal" => &mut c.normal,
                    "moment" => &mut c.moment,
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

fn parse_to(input: ParseStream) -> syn::Result<Option<Ident>> {
    if input.peek(kw::to) {
        let _: kw::to = input.parse()?;
        let other: Ident = parse_name(input)?;
        return Ok(Some(other));
    }
    Ok(None)
}

fn parse_eq(input: ParseStream) -> syn::Result<EqDecl> {
    let name: Ident = parse_name(input)?;
    let body;
    syn::braced!(body in input);
    let input = &body;
    let mut lines = Vec::new();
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
                EqLine::Coulomb {
                    kw: kw.clone(),
                    force,
                    rate,
                    eps,
                    equiv,
                }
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
        expect_semi(input, &format!("the `{kw}` line"))?;
        lines.push(line);
    }
    Ok(EqDecl { name, lines })
}

fn parse_block(input: ParseStream, kw: Ident) -> syn::Result<BlockDecl> {
    let is_stiffness = kw == "stiffness";
    if !input.peek(syn::token::Paren) {
        return Err(input.error(format!("expected `{kw} (dof_a, dof_b, ...) = [..; ..];`")));
    }
    let content;
    syn::parenthesized!(content in input);
    let names = content.parse_terminated(parse_name, Token![,])?;
    let dofs: Vec<Ident> = names.into_iter().collect();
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
    })
}

fn parse_beam_end(input: ParseStream) -> syn::Result<Option<(Ident, Ident)>> {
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
    let a: Ident = parse_name(&content)?;
    let _: Token![,] = content.parse()?;
    let b: Ident = parse_name(&content)?;
    if !content.is_empty() {
        return Err(content.error("expected exactly two DOFs: `(deflection_dof, slope_dof)`"));
    }
    Ok(Some((a, b)))
}

fn parse_beam(input: ParseStream, kw: Ident) -> syn::Result<BeamDecl> {
    let e1 = parse_beam_end(input)?;
    if !(input.peek(Token![-]) && input.peek2(Token![-])) {
        return Err(input.error("expected `--` between the two beam ends"));
    }
    let _: Token![-] = input.parse()?;
    let _: Token![-] = input.parse()?;
    let e2 = parse_beam_end(input)?;
    let (mut ei, mut len) = (None, None);
    loop {
        let key: Ident = input
            .parse()
            .map_err(|e| syn::Error::new(e.span(), "expected `EI = EXPR` or `L = EXPR`"))?;
        let _: Token![=] = input.parse()?;
        let e = parse_expr_what(input, &format!("an expression for `{key}`"))?;
        let slot = match key.to_string().as_str() {
            "EI" => &mut ei,
            "L" => &mut len,
            other => {
                return Err(syn::Error::new(
                    key.span(),
                    format!("unknown beam property `{other}`; expected `EI` (lb*in^2) or `L` (in)"),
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
    })
}

/// A comparison operator `<`, `<=`, `>` or `>=`.
fn parse_cmp(input: ParseStream) -> syn::Result<CmpOp> {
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

fn parse_analysis(input: ParseStream, kw: Ident) -> syn::Result<AnalysisDecl> {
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
