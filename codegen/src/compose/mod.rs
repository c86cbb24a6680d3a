//! Sub-model composition: a model made of `include Component;` and `instance NAME = Component;`
//! items is flattened into a plain [`ModelDecl`] before checking, so the rest of the pipeline
//! (check, IR, emit) is the one of hand-written models. [`rename`] renames the component texts.
//!
//! Naming (see [`crate::ast::QUAL_SEP`]): an included component keeps its names (`x_s`,
//! `F_rod`); every DOF, state, `let`, contact and contact output of instance `fore` becomes
//! `fore.NAME` (internally `fore__NAME`). Component parameters are shared by all parts under
//! their own name, unless listed in `own P, ...;`, in which case each instance has `fore.P`,
//! `aft.P`; a DOF listed in `shared D, ...;` is one DOF `D` of the composite, used by every
//! instance whose component has it — the instances' own `eq D` are dropped and the composite
//! writes the equation (e.g. Eq. 28 with both rod loads).
//!
//! A component's `ports { .. }` are DOFs it reads but does not own; the composite connects every
//! port to one of its DOFs (`connect x_p = x_s;`, `connect h.x_p = b.x_s;`) or to `ground`; a
//! component's `eq PORT { force ..; }` lines act on that DOF, always with their reactions
//! ([`ports`]). `replace let` gives a part's `let` a new expression, `extend eq` adds lines to a
//! part's equation.
//!
//! A component may itself be a composite: its parts are flattened first, recursively
//! ([`flatten_model`]), and an inner port may connect to a port of the component, whose
//! equation then carries the inner forces on to the DOF the outer composite connects it to
//! (model-dsl/README.md, "Nested composition").

mod ports;
mod rename;

use crate::ast::{
    family_of, public_name, split_qualified, DofKindKw, EqDecl, Input, InstanceDecl, ModelDecl,
    Name, ParamDecl, Qty, QUAL_SEP,
};
use crate::check::dimensions::{describe_unit, same_unit};
use crate::ctxt::Ctxt;
use crate::unroll::{self, Families};
use proc_macro2::{Ident, Span};
use rename::{referenced_names, Renamer};
use std::collections::HashMap;

fn list(names: impl Iterator<Item = String>) -> String {
    let v: Vec<String> = names.collect();
    if v.is_empty() {
        "(none)".into()
    } else {
        v.join(", ")
    }
}

fn with_prefix_doc(docs: &[String], inst: &Ident) -> Vec<String> {
    let mut d = docs.to_vec();
    match d.first_mut() {
        Some(first) => *first = format!("{inst}: {first}"),
        None => d.push(format!("{inst}:")),
    }
    d
}

/// Whether the model uses composition (instances or includes).
pub fn is_composite(input: &Input) -> bool {
    !input.model.instances.is_empty() || !input.model.includes.is_empty()
}

/// One part of a composite: an included component or an instance, its text unrolled (and,
/// for a component that is itself a composite, flattened).
struct Part<'a> {
    /// `Some` for an instance (names prefixed), `None` for an include.
    inst: Option<&'a InstanceDecl>,
    /// The component's name where the part is written (for messages).
    component: &'a Ident,
    decl: ModelDecl,
    /// The `let`s its port equations apply, at any depth (names in `decl`).
    applied: Vec<String>,
}

impl Part<'_> {
    /// `fore: doc` for an instance, the doc itself for an include.
    fn docs(&self, docs: &[String]) -> Vec<String> {
        match self.inst {
            Some(i) => with_prefix_doc(docs, &i.name),
            None => docs.to_vec(),
        }
    }
    /// The prefix `fore__` of an instance, empty for an include.
    fn prefix(&self) -> String {
        self.inst
            .map(|i| format!("{}{QUAL_SEP}", i.name))
            .unwrap_or_default()
    }
}

/// A model text unrolled and, if it is a composite, flattened.
struct Flat {
    decl: ModelDecl,
    /// Every family its text names (its own and its parts'), by internal base name.
    fams: Families,
    /// The constants its text sees: its own and the visible ones of its includes.
    consts: Vec<(String, i64)>,
    /// The `let`s that port equations apply, at any depth (names in `decl`): what a composite
    /// including it may not apply a second time.
    applied: Vec<String>,
}

/// The components `name` resolves to in the input, each with its text.
fn supplied<'a>(input: &'a Input, name: &Ident) -> Vec<(&'a ModelDecl, String)> {
    input
        .components
        .iter()
        .enumerate()
        .filter(|(_, c)| c.ident == *name)
        .map(|(k, c)| {
            let text = input
                .component_tokens
                .get(k)
                .map(canonical)
                .unwrap_or_default();
            (c, text)
        })
        .collect()
}

/// A component text in a form that does not depend on the path its tokens took (through
/// which macros, with doc comments as `///` or as `#[doc = r"..."]`): token by token, string
/// literals by their value.
fn canonical(ts: &proc_macro2::TokenStream) -> String {
    use proc_macro2::{Delimiter, TokenTree};
    let mut out = String::new();
    for tt in ts.clone() {
        match tt {
            TokenTree::Group(g) => {
                let (open, close) = match g.delimiter() {
                    Delimiter::Parenthesis => ("(", ")"),
                    Delimiter::Brace => ("{", "}"),
                    Delimiter::Bracket => ("[", "]"),
                    Delimiter::None => ("", ""),
                };
                out.push_str(open);
                out.push_str(&canonical(&g.stream()));
                out.push_str(close);
            }
            TokenTree::Literal(l) => {
                let lit = syn::Lit::new(l.clone());
                match lit {
                    syn::Lit::Str(s) => out.push_str(&format!("{:?}", s.value())),
                    _ => out.push_str(&l.to_string()),
                }
            }
            TokenTree::Ident(i) => out.push_str(&i.to_string()),
            TokenTree::Punct(p) => out.push(p.as_char()),
        }
        out.push(' ');
    }
    out
}

/// The component `name` of the input, or an error (unknown, supplied twice with different
/// texts, or including itself through `stack`, the components being flattened).
fn component<'a>(
    input: &'a Input,
    name: &Ident,
    what: &str,
    stack: &[String],
    cx: &Ctxt,
) -> Option<&'a ModelDecl> {
    let found = supplied(input, name);
    // one component arriving twice with the same text (through two component macros that
    // both carry it) is one component
    if found.iter().any(|(_, t)| *t != found[0].1) {
        cx.error_spanned_by(
            name,
            format!(
                "component `{name}` is supplied twice with different texts (a `use` line names a component macro already in the chain, or an inline component has its name)",
            ),
        );
        return None;
    }
    let n = name.to_string();
    if stack.contains(&n) {
        let mut path: Vec<&str> = stack
            .iter()
            .skip_while(|s| **s != n)
            .map(String::as_str)
            .collect();
        path.push(&n);
        cx.error_spanned_by(
            name,
            format!(
                "component `{name}` includes itself ({}): a composition is a tree",
                path.join(" → ")
            ),
        );
        return None;
    }
    match found.first() {
        Some((c, _)) => Some(c),
        None => {
            cx.error_spanned_by(
                name,
                format!(
                    "unknown component `{name}` for {what}; components available here: {} (a component is supplied by its component macro, e.g. `crate::single_wheel::single_wheel_component! {{ pub model ... }}`, more of them by `use` lines at its start, e.g. `{{ use crate::hydraulics::hydraulics_component; pub model ... }}`, or inline as `component model Name {{ ... }}` before the model)",
                    list(input.components.iter().map(|c| c.ident.to_string()))
                ),
            );
            None
        }
    }
}

/// Flatten a composite model into a plain one, recording every composition error in `cx`
/// (unknown component or instance, a shared DOF or an `own` parameter no component has, a
/// qualified name that names nothing, an unconnected port, a `replace`/`extend` of nothing).
/// `None` after an error.
pub fn flatten(input: &Input, cx: &Ctxt) -> Option<ModelDecl> {
    flatten_model(input, &input.model, &[], &[], cx).map(|f| f.decl)
}

/// Unroll `m` with its constants overridden by `ovr`; a composite is flattened, its parts
/// (components, which may be composites themselves) first. `stack`: the components being
/// flattened around it (a component may not include itself). `None` after an error.
fn flatten_model(
    input: &Input,
    m: &ModelDecl,
    ovr: &[unroll::Override],
    stack: &[String],
    cx: &Ctxt,
) -> Option<Flat> {
    // this text's own errors and its parts' stop it; an independent sibling's do not
    let before = cx.count();
    let failed = || cx.count() > before;
    let consts = unroll::constants(m, ovr, cx);
    if m.instances.is_empty() && m.includes.is_empty() {
        let (decl, fams) = unroll::unroll(m, consts.clone(), &Families::default(), cx);
        // (a text that failed to unroll is incomplete: its port equations are not judged)
        if !failed() {
            ports::check_component_ports(&decl, cx);
        }
        let applied = ports::port_force_lets(&decl);
        return Some(Flat {
            decl,
            fams,
            consts,
            applied,
        });
    }
    // --- each part's component flattened with its own constant overrides; the composite's
    // text sees the parts' families (`x[3]`, `fore.x[3]`)
    let mut inner = stack.to_vec();
    inner.push(m.ident.to_string());
    let mut parts: Vec<Part> = Vec::new();
    let mut outer = Families::default();
    let sub = |c: &ModelDecl, overrides: &[(Ident, crate::ast::Expr)], cx: &Ctxt| {
        let o = unroll::overrides(overrides, &consts, cx);
        flatten_model(input, c, &o, &inner, cx)
    };
    // the composite's text also sees the constants of its includes (with their overrides),
    // unless it declares the name itself; one that two includes give different values is
    // not visible
    let mut scope = consts.clone();
    // (constant, which include gives it which value) of every visible one
    let mut given: Vec<(String, String)> = Vec::new();
    let mut ambiguous: Vec<String> = Vec::new();
    for inc in &m.includes {
        let Some(c) = component(input, &inc.component, "`include`", &inner, cx) else {
            continue;
        };
        let Some(f) = sub(c, &inc.overrides, cx) else {
            continue;
        };
        for (n, v) in f.consts {
            given.push((n.clone(), format!("`{}` gives {v}", inc.component)));
            match scope.iter().find(|(x, _)| *x == n) {
                None => scope.push((n, v)),
                Some(&(_, w)) if w != v && !consts.iter().any(|(x, _)| *x == n) => {
                    ambiguous.push(n)
                }
                Some(_) => {}
            }
        }
        outer.map.extend(f.fams.map);
        parts.push(Part {
            inst: None,
            component: &inc.component,
            decl: f.decl,
            applied: f.applied,
        });
    }
    for inst in &m.instances {
        if m.instances
            .iter()
            .take_while(|o| !std::ptr::eq(*o, inst))
            .any(|o| o.name == inst.name)
        {
            cx.error_spanned_by(
                &inst.name,
                format!("instance `{}` is declared twice", inst.name),
            );
            continue;
        }
        if inst.name.to_string().contains(QUAL_SEP) {
            cx.error_spanned_by(
                &inst.name,
                format!(
                    "`{QUAL_SEP}` is reserved for instance prefixes and may not appear in names"
                ),
            );
        }
        let what = format!("instance `{}`", inst.name);
        let Some(c) = component(input, &inst.component, &what, &inner, cx) else {
            continue;
        };
        let Some(f) = sub(c, &inst.overrides, cx) else {
            continue;
        };
        outer
            .map
            .extend(f.fams.prefixed(&inst.name.to_string()).map);
        parts.push(Part {
            inst: Some(inst),
            component: &inst.component,
            decl: f.decl,
            applied: f.applied,
        });
    }
    scope.retain(|(n, _)| !ambiguous.contains(n));
    let (m_flat, own_fams) = unroll::unroll(m, scope.clone(), &outer, cx);
    for r in referenced_names(&m_flat) {
        let n = r.to_string();
        if ambiguous.contains(&n) {
            let by: Vec<&str> = given
                .iter()
                .filter(|(x, _)| *x == n)
                .map(|(_, d)| d.as_str())
                .collect();
            cx.error_spanned_by(
                r,
                format!(
                    "constant `{n}` of the included components is ambiguous ({}); declare `const {n} = ..;` in this model",
                    by.join(", ")
                ),
            );
        }
    }
    if failed() {
        return None;
    }
    let m = &m_flat;
    // the composite's own port equations obey the rules of a component's
    ports::check_component_ports(m, cx);
    let mut applied: Vec<(String, String)> = Vec::new();
    for part in &parts {
        for l in &part.applied {
            applied.push((format!("{}{l}", part.prefix()), part.component.to_string()));
        }
    }
    ports::check_reapplied(m, &applied, cx);
    check_instances(m, &parts, cx);
    check_includes(m, &parts, cx);
    let connects = connections(m, &parts, cx);
    if failed() {
        return None;
    }
    let mut out = assemble(m, &parts, &connects, cx);
    replace_lets(m, &parts, &mut out, cx);
    extend_eqs(m, &mut out, cx);
    check_connected_dofs(m, &parts, &connects, &out, cx);
    let size = out.dofs.len()
        + out.states.len()
        + out.lets.len()
        + out.contacts.len()
        + out.eqs.iter().map(|e| e.lines.len()).sum::<usize>();
    if size > unroll::MAX_UNROLLED {
        cx.error_spanned_by(
            &m.ident,
            format!(
                "flattening `{}` produces more than {} declarations and equation lines",
                m.ident,
                unroll::MAX_UNROLLED
            ),
        );
    }
    if failed() {
        return None;
    }
    let mut fams = outer;
    fams.map.extend(own_fams.map);
    let mut all: Vec<String> = applied.into_iter().map(|(l, _)| l).collect();
    for l in ports::port_force_lets(&out) {
        if !all.contains(&l) {
            all.push(l);
        }
    }
    Some(Flat {
        decl: out,
        fams,
        consts: scope,
        applied: all,
    })
}

/// Check a component-only model's text on its own, as a composite including it would see it:
/// its ports stand for DOFs of unit mass, and it gets a command-line name if it has none (a
/// component's `name` is not used by the composites that include it). A component that is a
/// composite is flattened first (its parts come from the same input).
pub fn check_component(input: &Input, cx: &Ctxt) {
    let Some(Flat { decl: mut d, .. }) = flatten_model(input, &input.model, &[], &[], cx) else {
        return;
    };
    if cx.has_errors() {
        return;
    }
    for port in std::mem::take(&mut d.ports) {
        let at = port.name.span();
        let one = crate::ast::Expr {
            kind: crate::ast::ExprKind::Num(1.0),
            sp: crate::ast::Sp::one(at),
        };
        let mass = crate::ast::EqLine::Mass(Ident::new("mass", at), one);
        // a port's own equation (its force lines) gets the stand-in mass
        match d.eqs.iter_mut().find(|e| e.name == port.name) {
            Some(e) => {
                e.lines.push(mass);
                e.conds.push(None);
            }
            None => d.eqs.push(EqDecl {
                name: Name::plain(port.name.clone()),
                fam: None,
                lines: vec![mass],
                conds: vec![None],
            }),
        }
        d.dofs.push(port);
    }
    if d.name.is_none() {
        d.name = Some(syn::LitStr::new("component", d.ident.span()));
    }
    let _ = crate::check::lower(&d, cx);
}

/// The components `m` uses, at any depth, each once, in the order a composite needs them
/// (a component before the components that include it): what `m`'s component macro carries
/// besides `m`'s own text.
pub fn dependencies<'a>(input: &'a Input, m: &ModelDecl) -> Vec<&'a proc_macro2::TokenStream> {
    fn visit(input: &Input, m: &ModelDecl, seen: &mut Vec<String>, out: &mut Vec<usize>) {
        let names = m
            .includes
            .iter()
            .map(|i| &i.component)
            .chain(m.instances.iter().map(|i| &i.component));
        for n in names {
            let s = n.to_string();
            if seen.contains(&s) {
                continue;
            }
            seen.push(s);
            if let Some(k) = input.components.iter().position(|c| c.ident == *n) {
                visit(input, &input.components[k], seen, out);
                out.push(k);
            }
        }
    }
    let mut seen = vec![m.ident.to_string()];
    let mut out = Vec::new();
    visit(input, m, &mut seen, &mut out);
    out.into_iter()
        .filter_map(|k| input.component_tokens.get(k))
        .collect()
}

/// The instances' `shared` DOFs and `own` parameters must exist, and every qualified name of
/// the composite's text (`fore.F_rod`) must name something of the instance.
fn check_instances(m: &ModelDecl, parts: &[Part], cx: &Ctxt) {
    let insts: Vec<(&InstanceDecl, &ModelDecl)> = parts
        .iter()
        .filter_map(|p| p.inst.map(|i| (i, &p.decl)))
        .collect();
    for s in &m.shared {
        if m.shared
            .iter()
            .take_while(|o| !std::ptr::eq(*o, s))
            .any(|o| o == s)
        {
            cx.error_spanned_by(s, format!("`{s}` is listed twice in `shared`"));
            continue;
        }
        if insts
            .iter()
            .any(|(_, c)| c.dofs.iter().any(|d| d.name == *s))
        {
            continue;
        }
        let is_state = insts
            .iter()
            .any(|(_, c)| c.states.iter().any(|d| d.name == *s));
        let mut names: Vec<String> = Vec::new();
        for (_, c) in &insts {
            for d in &c.dofs {
                let n = public_name(family_of(&d.name.to_string()));
                if !names.contains(&n) {
                    names.push(n);
                }
            }
        }
        let dofs = list(names.into_iter());
        let is_family = insts
            .iter()
            .any(|(_, c)| c.dofs.iter().any(|d| *s == family_of(&d.name.to_string())));
        let msg = if is_family {
            format!("`{s}` is a DOF family; only single DOFs can be shared")
        } else if is_state {
            format!("`{s}` is a first-order state; only second-order DOFs can be shared")
        } else {
            format!("shared DOF `{s}` does not exist: no instance's component has a DOF `{s}`; their DOFs: {dofs}")
        };
        cx.error_spanned_by(s, msg);
    }
    for o in &m.own {
        if !insts.iter().any(|(_, c)| {
            c.params
                .iter()
                .any(|p| *o == family_of(&p.name.to_string()))
        }) {
            let mut names: Vec<String> = Vec::new();
            for (_, c) in &insts {
                for p in &c.params {
                    let n = public_name(family_of(&p.name.to_string()));
                    if !names.contains(&n) {
                        names.push(n);
                    }
                }
            }
            let hint = names
                .iter()
                .find(|n| {
                    n.eq_ignore_ascii_case(&o.to_string())
                        || crate::suggest::near(n, &o.to_string())
                })
                .map(|n| format!(" (did you mean `{n}`?)"))
                .unwrap_or_default();
            cx.error_spanned_by(
                o,
                format!(
                    "`own {o}`: no instance's component has a parameter `{o}` to override per instance{hint}; parameters: {}",
                    names.join(", ")
                ),
            );
        }
    }
    // qualified references in the composite's own text
    for r in referenced_names(m) {
        let s = r.to_string();
        let Some((inst, member)) = split_qualified(&s) else {
            continue;
        };
        let Some((_, c)) = insts.iter().find(|(i, _)| i.name == inst) else {
            if m.instances.iter().any(|i| i.name == inst) {
                continue; // its component is unknown: reported above
            }
            cx.error_spanned_by(
                r,
                format!(
                    "unknown instance `{inst}` in `{}`; the instances of this model are: {}",
                    public_name(&s),
                    list(m.instances.iter().map(|i| i.name.to_string()))
                ),
            );
            continue;
        };
        let is = |v: &mut dyn Iterator<Item = &Ident>| {
            let mut v = v;
            Iterator::any(&mut v, |x| *x == member)
        };
        let shared = m.shared.iter().any(|x| x == member);
        let own = m.own.iter().any(|x| *x == family_of(member));
        let ok_member = (is(&mut c.dofs.iter().map(|d| &d.name)) && !shared)
            || is(&mut c.states.iter().map(|d| &d.name))
            || is(&mut c.lets.iter().map(|d| &d.name))
            || c.contacts
                .iter()
                .any(|k| k.outputs().into_iter().flatten().any(|x| x == member))
            || (own && is(&mut c.params.iter().map(|p| &p.name)));
        if ok_member {
            continue;
        }
        let member_p = public_name(member);
        let msg = if shared {
            format!(
                "`{member_p}` is shared by the instances: write `{member_p}`, not `{inst}.{member_p}`"
            )
        } else if c.params.iter().any(|p| p.name == member) {
            format!("parameter `{member_p}` is shared by all instances: write `{member_p}` (declare `own {member_p};` to give each instance its own copy)")
        } else {
            format!(
                "instance `{inst}` (component `{}`) has no DOF, state, `let` or contact output `{member_p}`",
                c.ident
            )
        };
        cx.error_spanned_by(r, msg);
    }
}

/// Every name an included component declares (its parameters aside, which are shared by
/// name) must be new: not declared by another include or by the composite itself.
fn check_includes(m: &ModelDecl, parts: &[Part], cx: &Ctxt) {
    fn declared(d: &ModelDecl) -> Vec<String> {
        let mut v: Vec<String> = Vec::new();
        v.extend(d.dofs.iter().map(|x| x.name.to_string()));
        v.extend(d.states.iter().map(|x| x.name.to_string()));
        v.extend(d.lets.iter().map(|x| x.name.to_string()));
        for c in &d.contacts {
            v.push(c.name.to_string());
            v.extend(c.outputs().into_iter().flatten().map(|o| o.to_string()));
        }
        v
    }
    let mut seen: HashMap<String, &Ident> = HashMap::new();
    for p in parts.iter().filter(|p| p.inst.is_none()) {
        for n in declared(&p.decl) {
            if let Some(prev) = seen.insert(n.clone(), p.component) {
                cx.error_spanned_by(
                    p.component,
                    format!(
                        "`{}` is declared by both included components `{prev}` and `{}`",
                        public_name(&n),
                        p.component
                    ),
                );
            }
        }
    }
    let own: Vec<(String, &Ident)> = m
        .dofs
        .iter()
        .chain(&m.ports)
        .map(|x| &x.name)
        .chain(m.states.iter().map(|x| &x.name))
        .chain(m.lets.iter().map(|x| &x.name))
        .map(|i| (i.to_string(), i))
        .collect();
    for (n, id) in own {
        if let Some(c) = seen.get(&n) {
            cx.error_spanned_by(
                id,
                format!(
                    "`{}` is already declared by the included component `{c}`; use `replace let` to give an included `let` a new expression",
                    public_name(&n)
                ),
            );
        }
    }
}

/// `connect PORT = DOF`: per part, its port names mapped to the connected DOF (internal names).
/// Every port of every part must be connected exactly once, to a DOF of the same kind.
fn connections(m: &ModelDecl, parts: &[Part], cx: &Ctxt) -> Vec<HashMap<String, (String, Name)>> {
    let mut out: Vec<HashMap<String, (String, Name)>> = vec![HashMap::new(); parts.len()];
    for (port, dof) in &m.connects {
        let p = port.to_string();
        // the part whose port this is: `h__x_p` (instance h) or `x_p` (an include)
        let found: Vec<usize> = parts
            .iter()
            .enumerate()
            .filter(|(_, part)| {
                let pre = part.prefix();
                p.strip_prefix(&pre).is_some_and(|member| {
                    (pre.is_empty() || split_qualified(&p).is_some())
                        && part.decl.ports.iter().any(|x| x.name == member)
                })
            })
            .map(|(k, _)| k)
            .collect();
        match found.as_slice() {
            [k] => {
                let member = p[parts[*k].prefix().len()..].to_string();
                if out[*k].contains_key(&member) {
                    cx.error_spanned_by(
                        port,
                        format!("port `{}` is connected twice", public_name(&p)),
                    );
                    continue;
                }
                out[*k].insert(member, (dof.to_string(), dof.clone()));
            }
            [] => {
                let ports: Vec<String> = parts
                    .iter()
                    .flat_map(|part| {
                        let pre = part.prefix();
                        part.decl
                            .ports
                            .iter()
                            .map(move |x| public_name(&format!("{pre}{}", x.name)))
                    })
                    .collect();
                cx.error_spanned_by(
                    port,
                    format!(
                        "`{}` is not a port of an included component or instance; ports: {}",
                        public_name(&p),
                        list(ports.into_iter())
                    ),
                );
            }
            _ => cx.error_spanned_by(
                port,
                format!(
                    "port `{}` belongs to several included components; give one of them an instance name",
                    public_name(&p)
                ),
            ),
        }
    }
    for (k, part) in parts.iter().enumerate() {
        let missing: Vec<String> = part
            .decl
            .ports
            .iter()
            .map(|x| x.name.to_string())
            .filter(|x| !out[k].contains_key(x))
            .collect();
        if !missing.is_empty() {
            let pre = public_name(&part.prefix());
            let shown: Vec<String> = missing
                .iter()
                .map(|x| format!("`{pre}{}`", public_name(x)))
                .collect();
            // what the component applies through the missing ports, which a port left
            // unconnected would lose
            let mut forces: Vec<String> = Vec::new();
            for e in part
                .decl
                .eqs
                .iter()
                .filter(|e| missing.contains(&e.name.to_string()))
            {
                for l in &e.lines {
                    if let crate::ast::EqLine::Force(_, x) = l {
                        forces.push(format!(
                            "`{}` on `{pre}{}`",
                            x.text(),
                            public_name(&e.name.to_string())
                        ));
                    }
                }
            }
            let carried = if forces.is_empty() {
                String::new()
            } else {
                format!(" (`{}` applies {})", part.component, forces.join(" and "))
            };
            let ports_too = if m.ports.is_empty() { "" } else { " or port" };
            let first = format!("{pre}{}", public_name(&missing[0]));
            cx.error_spanned_by(
                part.component,
                format!(
                    "port{} {} of `{}` {} not connected{carried}: connect {} to the DOF{ports_too} of this model it stands for (`connect {first} = DOF;`), or to `ground` for a body fixed in that direction (`connect {first} = ground;`: the port reads 0 and the fixed frame takes the component's forces there) — a port cannot be left unconnected, so that no force is dropped without a line that says where it goes",
                    if missing.len() == 1 { "" } else { "s" },
                    shown.join(", "),
                    part.component,
                    if missing.len() == 1 { "is" } else { "are" },
                    if missing.len() == 1 { "it" } else { "each" },
                ),
            );
        }
    }
    out
}

/// The connected DOFs exist in the flattened model and have the port's kind.
fn check_connected_dofs(
    m: &ModelDecl,
    parts: &[Part],
    connects: &[HashMap<String, (String, Name)>],
    out: &ModelDecl,
    cx: &Ctxt,
) {
    let _ = m;
    for (part, map) in parts.iter().zip(connects) {
        for port in &part.decl.ports {
            let Some((target, at)) = map.get(&port.name.to_string()) else {
                continue;
            };
            if target == ports::GROUND {
                continue;
            }
            // a DOF, or a port of the composite itself (a component that includes a component
            // passes the inner one's port on to its own)
            match out.dofs.iter().chain(&out.ports).find(|d| d.name == *target) {
                Some(d) if d.kind != port.kind => cx.error_spanned_by(
                    at,
                    format!(
                        "port `{}` is a {} but `{}` is a {}",
                        public_name(&format!("{}{}", part.prefix(), port.name)),
                        kind(port.kind),
                        public_name(target),
                        kind(d.kind)
                    ),
                ),
                Some(_) => {}
                None => cx.error_spanned_by(
                    at,
                    format!(
                        "`{}` is not a second-order DOF of this model; a port connects to a DOF{}, or to `ground`: {}",
                        public_name(target),
                        if out.ports.is_empty() { "" } else { " or a port of this model" },
                        list(
                            out.dofs
                                .iter()
                                .chain(&out.ports)
                                .map(|d| public_name(&d.name.to_string()))
                        )
                    ),
                ),
            }
        }
    }
}

fn kind(k: DofKindKw) -> &'static str {
    match k {
        DofKindKw::Translation => "translation",
        DofKindKw::Rotation => "rotation",
    }
}

/// Build the flat model: each part's items renamed, then the composite's own.
fn assemble(
    m: &ModelDecl,
    parts: &[Part],
    connects: &[HashMap<String, (String, Name)>],
    cx: &Ctxt,
) -> ModelDecl {
    let ident_re = |i: &Ident| Ident::new(&i.to_string(), i.span().resolved_at(Span::call_site()));
    let mut out = ModelDecl::empty(m.docs.clone(), m.vis.clone(), ident_re(&m.ident));
    out.name = m.name.clone();
    out.defaults = m.defaults.clone();
    // the composite's own block; without one, an included component's (an instanced
    // component's block is dropped with its `name`)
    out.analysis = m.analysis.clone();
    out.composed = true;
    let is_own = |n: &Ident| m.own.iter().any(|o| *o == family_of(&n.to_string()));
    let is_shared = |n: &Ident| m.shared.iter().any(|o| o == n);
    let renamers: Vec<Renamer> = parts
        .iter()
        .zip(connects)
        .map(|(part, conn)| {
            let mut map = HashMap::new();
            let mut ground = Vec::new();
            for (port, (target, _)) in conn {
                if target == ports::GROUND {
                    ground.push(port.clone());
                } else {
                    map.insert(port.clone(), target.clone());
                }
            }
            if let Some(inst) = part.inst {
                let c = &part.decl;
                let q = |n: &Ident| format!("{}{QUAL_SEP}{n}", inst.name);
                for p in &c.params {
                    if is_own(&p.name) {
                        map.insert(p.name.to_string(), q(&p.name));
                    }
                }
                for d in &c.dofs {
                    if !is_shared(&d.name) {
                        map.insert(d.name.to_string(), q(&d.name));
                    }
                }
                for n in c
                    .states
                    .iter()
                    .map(|s| &s.name)
                    .chain(c.lets.iter().map(|l| &l.name))
                {
                    map.insert(n.to_string(), q(n));
                }
                for k in &c.contacts {
                    map.insert(k.name.to_string(), q(&k.name));
                    for o in k.outputs().into_iter().flatten() {
                        map.insert(o.to_string(), q(o));
                    }
                }
            }
            Renamer { map, ground }
        })
        .collect();
    let me = Renamer::identity();
    if out.analysis.is_none() {
        out.analysis = parts
            .iter()
            .zip(&renamers)
            .filter(|(p, _)| p.inst.is_none())
            .find_map(|(p, rn)| p.decl.analysis.as_ref().map(|a| rn.analysis(a)));
    }

    out.params = flat_params(parts, m, Some(cx));

    // checks: each part's, identical ones once
    let mut check_texts: Vec<String> = Vec::new();
    for (part, rn) in parts.iter().zip(&renamers) {
        for k in &part.decl.checks {
            let k = rn.check(k);
            let t = format!("{} {} {}", k.lhs.text(), k.op.as_str(), k.rhs.text());
            if !check_texts.contains(&t) {
                check_texts.push(t);
                out.checks.push(k);
            }
        }
    }
    out.checks.extend(m.checks.iter().map(|k| me.check(k)));

    // DOFs: each part's (shared ones left out), the composite's, then shared DOFs the
    // composite does not declare itself (kind and doc from the first component that has one)
    for (part, rn) in parts.iter().zip(&renamers) {
        for d in part.decl.dofs.iter().filter(|d| !is_shared(&d.name)) {
            let mut x = rn.dof(d);
            x.docs = part.docs(&d.docs);
            out.dofs.push(x);
        }
    }
    out.dofs.extend(m.dofs.iter().map(|d| me.dof(d)));
    out.ports.extend(m.ports.iter().map(|d| me.dof(d)));
    for s in &m.shared {
        if m.dofs.iter().any(|d| d.name == *s) {
            continue;
        }
        let users: Vec<String> = parts
            .iter()
            .filter(|p| p.decl.dofs.iter().any(|d| d.name == *s))
            .filter_map(|p| p.inst.map(|i| i.name.to_string()))
            .collect();
        let Some(d) = parts
            .iter()
            .filter(|p| p.inst.is_some())
            .find_map(|p| p.decl.dofs.iter().find(|d| d.name == *s))
        else {
            continue; // reported by check_instances
        };
        let mut x = me.dof(d);
        x.name = ident_re(s);
        let mut docs = d.docs.clone();
        docs.push(format!("(shared by {})", users.join(", ")));
        x.docs = docs;
        out.dofs.push(x);
    }

    // states
    for (part, rn) in parts.iter().zip(&renamers) {
        for s in &part.decl.states {
            let mut x = rn.state(s);
            x.docs = part.docs(&s.docs);
            out.states.push(x);
        }
    }
    out.states.extend(m.states.iter().map(|s| me.state(s)));

    // lets and contacts, in declaration order per part, then the composite's
    let push_quantities =
        |out: &mut ModelDecl, c: &ModelDecl, rn: &Renamer, part: Option<&Part>| {
            let docs = |d: &[String]| part.map_or_else(|| d.to_vec(), |p| p.docs(d));
            for q in &c.quantity_order {
                match *q {
                    Qty::Contact(i) => {
                        let mut k = rn.contact(&c.contacts[i]);
                        k.docs = docs(&c.contacts[i].docs);
                        out.quantity_order.push(Qty::Contact(out.contacts.len()));
                        out.contacts.push(k);
                    }
                    Qty::Let(i) => {
                        let mut l = rn.let_(&c.lets[i]);
                        l.docs = docs(&c.lets[i].docs);
                        out.quantity_order.push(Qty::Let(out.lets.len()));
                        out.lets.push(l);
                    }
                }
            }
        };
    for (part, rn) in parts.iter().zip(&renamers) {
        push_quantities(&mut out, &part.decl, rn, Some(part));
    }
    push_quantities(&mut out, m, &me, None);

    // equations (an instance's equation of a shared DOF is replaced by the composite's),
    // blocks and beams
    // a port's equation (force lines only, ports.rs) is added to the equation of the DOF the
    // port connects to, or dropped for a port connected to `ground`
    let mut port_lines: Vec<(String, EqDecl, &Name)> = Vec::new();
    for ((part, rn), conn) in parts.iter().zip(&renamers).zip(connects) {
        let c = &part.decl;
        out.eqs.extend(
            c.eqs
                .iter()
                .filter(|e| !(part.inst.is_some() && is_shared(&e.name)))
                .filter(|e| !ports::is_port_eq(c, &e.name))
                .map(|e| rn.eq(e)),
        );
        for e in c.eqs.iter().filter(|e| ports::is_port_eq(c, &e.name)) {
            if let Some((target, _)) = conn.get(&e.name.to_string()) {
                if target != ports::GROUND {
                    port_lines.push((target.clone(), rn.eq(e), &e.name));
                }
            }
        }
        out.blocks.extend(c.blocks.iter().map(|b| rn.block(b)));
        out.beams.extend(c.beams.iter().map(|b| rn.beam(b)));
    }
    out.eqs.extend(m.eqs.iter().map(|e| me.eq(e)));
    out.blocks.extend(m.blocks.iter().map(|b| me.block(b)));
    out.beams.extend(m.beams.iter().map(|b| me.beam(b)));
    for (target, e, at) in port_lines {
        match out.eqs.iter_mut().find(|x| x.name.head == target) {
            Some(x) => {
                x.conds.extend(e.lines.iter().map(|_| None));
                x.lines.extend(e.lines);
            }
            // a port of the composite: the forces become its port equation's, passed on to
            // the DOF a composite including it connects it to
            None if out.ports.iter().any(|p| p.name == target) => out.eqs.push(e),
            None => cx.error_spanned_by(
                at,
                format!(
                    "port `{}` is connected to `{}`, which has no equation for its forces",
                    public_name(&at.to_string()),
                    public_name(&target)
                ),
            ),
        }
    }
    out
}

/// `replace let NAME = EXPR;`: the part's `let` takes the composite's expression (the unit, if
/// written or if the expression is one name with a unit, must be the `let`'s).
fn replace_lets(m: &ModelDecl, parts: &[Part], out: &mut ModelDecl, cx: &Ctxt) {
    let own_lets = m.lets.len();
    let part_lets = out.lets.len() - own_lets;
    let me = Renamer::identity();
    let mut done: Vec<String> = Vec::new();
    for r in &m.replaces {
        let name = r.name.to_string();
        let shown = public_name(&name);
        if done.contains(&name) {
            cx.error_spanned_by(&r.name, format!("`let {shown}` is replaced twice"));
            continue;
        }
        done.push(name.clone());
        let Some(k) = out.lets[..part_lets].iter().position(|l| l.name == name) else {
            let why = if m.lets.iter().any(|l| l.name == name) {
                "it is this model's own `let`: change its expression there".to_string()
            } else {
                let names: Vec<String> = out.lets[..part_lets]
                    .iter()
                    .map(|l| public_name(family_of(&l.name.to_string())))
                    .fold(Vec::new(), |mut v, n| {
                        if !v.contains(&n) {
                            v.push(n);
                        }
                        v
                    });
                format!(
                    "no included component or instance has a `let {shown}`; their `let`s: {}",
                    list(names.into_iter())
                )
            };
            cx.error_spanned_by(&r.name, format!("`replace let {shown}`: {why}"));
            continue;
        };
        let unit = out.lets[k].unit.value();
        let given = r.unit.as_ref().map(|u| u.value()).or_else(|| {
            let crate::ast::ExprKind::Name(n) = &r.expr.kind else {
                return None;
            };
            let n = n.to_string();
            out.lets
                .iter()
                .find(|l| l.name == n)
                .map(|l| l.unit.value())
                .or_else(|| {
                    out.params
                        .iter()
                        .find(|p| p.name == n)
                        .map(|p| p.unit.value())
                })
                .or_else(|| {
                    out.states
                        .iter()
                        .find(|s| s.name == n)
                        .map(|s| s.unit.value())
                })
        });
        if let Some(g) = given {
            if !same_unit(&g, &unit) {
                cx.push(r.expr.sp.error(format!(
                    "`replace let {shown}`: the replacement has unit \"{g}\" ({}), `{shown}` has unit \"{unit}\" ({})",
                    describe_unit(&g),
                    describe_unit(&unit)
                )));
                continue;
            }
        }
        out.lets[k].expr = me.g(&r.expr);
        let _ = parts;
    }
}

/// `extend eq NAME { lines }`: the lines are added to the part's equation of `NAME`.
fn extend_eqs(m: &ModelDecl, out: &mut ModelDecl, cx: &Ctxt) {
    let own_eqs = m.eqs.len();
    let part_eqs = out.eqs.len() - own_eqs;
    let me = Renamer::identity();
    for e in &m.extends {
        let name = e.name.to_string();
        let shown = public_name(&name);
        let Some(k) = out.eqs[..part_eqs].iter().position(|x| x.name.head == name) else {
            let why = if m.eqs.iter().any(|x| x.name.head == name) {
                "it is this model's own equation: add the lines there"
            } else {
                "no included component or instance has this equation"
            };
            cx.error_spanned_by(&e.name, format!("`extend eq {shown}`: {why}"));
            continue;
        };
        let EqDecl { lines, .. } = me.eq(e);
        let target = &mut out.eqs[k];
        target.conds.extend(lines.iter().map(|_| None));
        target.lines.extend(lines);
    }
}

/// The parameters of the flattened model, in order: shared component parameters once (from the
/// first component declaring them), then each instance's own copies (`own P;` → `fore.P`), then
/// the composite's own. A shared parameter whose unit differs between components is an error
/// (recorded in `cx` when one is given).
fn flat_params(parts: &[Part], m: &ModelDecl, cx: Option<&Ctxt>) -> Vec<ParamDecl> {
    let is_own = |n: &Ident| m.own.iter().any(|o| *o == family_of(&n.to_string()));
    let re = |name: String, span: Span| Ident::new(&name, span.resolved_at(Span::call_site()));
    let mut out: Vec<ParamDecl> = Vec::new();
    // the component each shared parameter of `out` is taken from
    let mut origin: Vec<&Ident> = Vec::new();
    for part in parts {
        let c = &part.decl;
        for p in &c.params {
            if part.inst.is_some() && is_own(&p.name) {
                continue;
            }
            match out.iter().position(|x| x.name == p.name) {
                Some(k) if !same_unit(&out[k].unit.value(), &p.unit.value()) => {
                    if let Some(cx) = cx {
                        cx.error_spanned_by(
                            part.component,
                            format!(
                                "parameter `{}` has unit \"{}\" ({}) in `{}` but \"{}\" ({}) in `{}`: a parameter of several components is one parameter of the composite and needs one dimension",
                                public_name(&p.name.to_string()),
                                p.unit.value(),
                                describe_unit(&p.unit.value()),
                                part.component,
                                out[k].unit.value(),
                                describe_unit(&out[k].unit.value()),
                                origin[k]
                            ),
                        )
                    }
                }
                Some(_) => {}
                None => {
                    out.push(ParamDecl {
                        name: re(p.name.to_string(), p.name.span()),
                        ..p.clone()
                    });
                    origin.push(part.component);
                }
            }
        }
    }
    for part in parts {
        let Some(inst) = part.inst else { continue };
        for p in part.decl.params.iter().filter(|p| is_own(&p.name)) {
            out.push(ParamDecl {
                docs: with_prefix_doc(&p.docs, &inst.name),
                name: re(format!("{}{QUAL_SEP}{}", inst.name, p.name), p.name.span()),
                ..p.clone()
            });
        }
    }
    for p in &m.params {
        match out.iter().find(|x| x.name == p.name) {
            // a parameter of an included component the composite declares again
            Some(prev) => {
                if let Some(cx) = cx {
                    cx.error_spanned_by(
                        &p.name,
                        format!(
                            "parameter `{}` is already a parameter of a component (unit \"{}\"); the parts share it",
                            public_name(&p.name.to_string()),
                            prev.unit.value()
                        ),
                    );
                }
            }
            None => out.push(ParamDecl {
                name: re(p.name.to_string(), p.name.span()),
                ..p.clone()
            }),
        }
    }
    out
}

/// The parameter names (internal identifiers) the model of `input` has, as far as they can be
/// told without checking it: a plain model's own, or a composite's flattened parameters over
/// the components that exist, unrolled with their default constants (for the stub items of a
/// text with errors).
pub fn param_names(input: &Input) -> Vec<Ident> {
    let cx = Ctxt::new();
    let names = stub_params(input, &input.model, &mut Vec::new(), &cx)
        .into_iter()
        .map(|p| p.name)
        .collect();
    let _ = cx.check(); // the errors are reported by the compilation itself
    names
}

/// The parameters of `m` as [`param_names`] tells them, components that are composites
/// followed (each component once on the path `stack`).
fn stub_params(input: &Input, m: &ModelDecl, stack: &mut Vec<String>, cx: &Ctxt) -> Vec<ParamDecl> {
    let consts = unroll::constants(m, &[], cx);
    let own = unroll::unroll(m, consts, &Families::default(), cx).0;
    if m.includes.is_empty() && m.instances.is_empty() {
        return own.params;
    }
    stack.push(m.ident.to_string());
    let part = |name: &Ident, stack: &mut Vec<String>| {
        let c = input.components.iter().find(|c| c.ident == *name)?;
        if stack.contains(&c.ident.to_string()) {
            return None;
        }
        let mut decl = ModelDecl::empty(Vec::new(), syn::Visibility::Inherited, c.ident.clone());
        decl.params = stub_params(input, c, stack, cx);
        Some(decl)
    };
    let mut found: Vec<(Option<&InstanceDecl>, &Ident, ModelDecl)> = Vec::new();
    for inc in &m.includes {
        if let Some(d) = part(&inc.component, stack) {
            found.push((None, &inc.component, d));
        }
    }
    for inst in &m.instances {
        if let Some(d) = part(&inst.component, stack) {
            found.push((Some(inst), &inst.component, d));
        }
    }
    stack.pop();
    let parts: Vec<Part> = found
        .into_iter()
        .map(|(inst, component, decl)| Part {
            inst,
            component,
            decl,
            applied: Vec::new(),
        })
        .collect();
    flat_params(&parts, &own, None)
}
