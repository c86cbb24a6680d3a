//! Property tests of the model compiler (proptest, fixed seed, no failure files):
//!
//! * the closed-form annulus integrals of any stress polynomial in x, ẋ of degree ≤ 6 equal an
//!   independent quadrature of Eqs. 7, 9 and 10 (paper numbering; docs/errata.md for the sign of
//!   Eq. 10/12);
//! * random graphs of springs and dampers between DOFs and to ground, written as model texts and
//!   lowered by the checker, give K and C equal to the element-by-element assembly
//!   `Σ k (e_i − e_j)(e_i − e_j)ᵀ + Σ k e_i e_iᵀ` — in particular symmetric.
//!
//! Entry points used: `squeal_codegen::symbolic` (polynomials, `annulus::integrate`) and
//! `ast::ModelDecl` → `check::lower` → `ir::Model::{stiffness, damping}` (the lowering the unit
//! tests of `codegen/src/tests.rs` use).

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use squeal_codegen::ir::{Ref, TExpr, TKind};
use squeal_codegen::symbolic::annulus::integrate;
use squeal_codegen::symbolic::poly::{Atom, Coef, Poly};
use squeal_codegen::{ast, check, ctxt::Ctxt};
use std::f64::consts::PI;

fn config(cases: u32) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(0x5eed_1998),
        failure_persistence: None,
        ..Config::default()
    }
}

// ---------------------------------------------------------------------------------------------
// Annulus integrals against quadrature
// ---------------------------------------------------------------------------------------------

use squeal_testkit::quadrature::gauss_legendre;

/// `∫_{ri}^{ro} ∫_0^{2π} f(r, θ) dθ dr`: Gauss–Legendre with 16 nodes in r (exact for the
/// polynomials in r here, degree ≤ 9) and the trapezoidal rule with 32 nodes in θ (exact for
/// trigonometric polynomials of degree < 32; here ≤ 7).
fn quad(ri: f64, ro: f64, f: impl Fn(f64, f64) -> f64) -> f64 {
    let (half, mid) = (0.5 * (ro - ri), 0.5 * (ro + ri));
    let nt = 32;
    let mut s = 0.0;
    for (xr, wr) in gauss_legendre(16) {
        let r = half * xr + mid;
        let mut inner = 0.0;
        for k in 0..nt {
            inner += f(r, 2.0 * PI * k as f64 / nt as f64);
        }
        s += wr * inner * 2.0 * PI / nt as f64;
    }
    s * half
}

/// A stress polynomial: `(i, j, c)` terms c·x^i·ẋ^j with i + j ≤ 6.
fn stress_terms() -> impl Strategy<Value = Vec<(u32, u32, f64)>> {
    prop::collection::vec((0u32..=6, 0u32..=6, -2.0f64..2.0), 1..12).prop_map(|terms| {
        terms
            .into_iter()
            .map(|(i, j, c)| {
                if i + j > 6 {
                    (i % 4, j % 3, c)
                } else {
                    (i, j, c)
                }
            })
            .collect()
    })
}

proptest! {
    #![proptest_config(config(96))]

    #[test]
    fn annulus_integrals_equal_quadrature(
        terms in stress_terms(),
        ri in 0.5f64..6.0,
        width in 0.3f64..5.0,
        a in -1.0f64..1.0,
        b_rel in -1.0f64..1.0,
        ad in -1.0f64..1.0,
        bd_rel in -1.0f64..1.0,
    ) {
        let ro = ri + width;
        // r·b comparable to a, so that every term of the expansion matters
        let (b, bd) = (0.5 * b_rel / ro, 0.5 * bd_rel / ro);
        let mut stress = Poly::<2>::zero();
        let mut vals = Vec::new();
        for &(i, j, c) in &terms {
            stress.add_term([i, j], Coef::atom(Atom::Expr(vals.len())));
            vals.push(c);
        }
        let atom = |at: Atom| match at {
            Atom::Expr(i) => vals[i],
            Atom::Area(k) => PI * (ro.powi(k as i32) - ri.powi(k as i32)),
            Atom::Geo(_) => f64::NAN,
        };
        let f_hat = |r: f64, th: f64| {
            let (x, xd) = (a - r * th.sin() * b, ad - r * th.sin() * bd);
            terms.iter().map(|&(i, j, c)| c * x.powi(i as i32) * xd.powi(j as i32)).sum::<f64>()
        };
        let integ = integrate(&stress);
        let vars = [a, b, ad, bd];
        let scale = quad(ri, ro, |r, th| f_hat(r, th).abs() * r * r.max(1.0)).max(1e-300);
        for (what, sym, num) in [
            ("F_n (Eq. 7)", integ.normal.eval(&vars, &atom), quad(ri, ro, |r, th| f_hat(r, th) * r)),
            (
                "M_b (Eq. 10)",
                integ.moment.eval(&vars, &atom),
                quad(ri, ro, |r, th| f_hat(r, th) * r * r * th.sin()),
            ),
            ("T/(sgn μ) (Eq. 9)", integ.torque.eval(&vars, &atom), quad(ri, ro, |r, th| f_hat(r, th) * r * r)),
        ] {
            prop_assert!(
                (sym - num).abs() <= 1e-11 * scale,
                "{what}: closed form {sym} vs quadrature {num} (scale {scale}) for {terms:?}"
            );
        }
    }
}

// ---------------------------------------------------------------------------------------------
// Random spring/damper graphs: K and C
// ---------------------------------------------------------------------------------------------

#[derive(Clone, Debug)]
struct Element {
    /// DOF whose `eq` lists the element.
    from: usize,
    /// `None`: to ground; `Some(j)`: between `from` and `j ≠ from`.
    to: Option<usize>,
    damper: bool,
    value: f64,
}

#[derive(Clone, Debug)]
struct Graph {
    n: usize,
    rotation: Vec<bool>,
    elements: Vec<Element>,
}

fn graph() -> impl Strategy<Value = Graph> {
    (1usize..=6).prop_flat_map(|n| {
        let element = (
            0..n,
            prop::option::weighted(0.7, 0..n),
            any::<bool>(),
            0.1f64..1e6,
        )
            .prop_map(move |(from, to, damper, value)| Element {
                from,
                // a DOF has no element to itself: take the next DOF instead (none if n = 1)
                to: to.and_then(|j| {
                    if j != from {
                        Some(j)
                    } else if n > 1 {
                        Some((j + 1) % n)
                    } else {
                        None
                    }
                }),
                damper,
                value,
            });
        (
            prop::collection::vec(any::<bool>(), n),
            prop::collection::vec(element, 0..14),
        )
            .prop_map(move |(rotation, elements)| Graph {
                n,
                rotation,
                elements,
            })
    })
}

/// The model text of a graph: DOF q_i, mass m_i, element e's coefficient parameter p_e. The
/// DOFs are all of the kind of the first (`g.rotation[0]`), so that an element between two of
/// them is dimensionally consistent (model-dsl/README.md, "Units and dimensions").
fn model_text(g: &Graph) -> String {
    let rotation = g.rotation.first().copied().unwrap_or(false);
    let (mass, spring, damper) = if rotation {
        ("lb*in*s^2", "lb*in/rad", "lb*in*s/rad")
    } else {
        ("lb*s^2/in", "lb/in", "lb*s/in")
    };
    let mut params = String::new();
    for i in 0..g.n {
        params += &format!("/// Mass {i}.\nm{i}: \"{mass}\" = 1.0 (positive),\n");
    }
    for (e, el) in g.elements.iter().enumerate() {
        let unit = if el.damper { damper } else { spring };
        params += &format!(
            "/// Element {e}.\np{e}: \"{unit}\" = {:e} (positive),\n",
            el.value
        );
    }
    let dofs: Vec<String> = (0..g.n)
        .map(|i| {
            let kind = if rotation { "rotation" } else { "translation" };
            format!("/// DOF {i}.\nq{i}: {kind},")
        })
        .collect();
    let mut eqs = String::new();
    for i in 0..g.n {
        eqs += &format!("eq q{i} {{ mass m{i};");
        for (e, el) in g.elements.iter().enumerate().filter(|(_, el)| el.from == i) {
            let kw = if el.damper { "damper" } else { "spring" };
            match el.to {
                None => eqs += &format!(" {kw} p{e};"),
                Some(j) => eqs += &format!(" {kw} p{e} to q{j};"),
            }
        }
        eqs += " }\n";
    }
    format!(
        "/// Random spring-damper graph.\npub model G {{\nname = \"g\";\nparams {{\n{params}}}\ndofs {{\n{}\n}}\n{eqs}}}",
        dofs.join("\n")
    )
}

/// Value of a parameter-only IR expression, the parameters by declaration index.
fn eval(e: &TExpr, p: &[f64]) -> f64 {
    match &e.kind {
        TKind::Num(v) => *v,
        TKind::Ref(Ref::Param(i)) => p[*i],
        TKind::Neg(a) => -eval(a, p),
        TKind::Bin(op, a, b) => {
            let (x, y) = (eval(a, p), eval(b, p));
            match op {
                ast::BinOp::Add => x + y,
                ast::BinOp::Sub => x - y,
                ast::BinOp::Mul => x * y,
                ast::BinOp::Div => x / y,
                ast::BinOp::Rem => panic!("`%` is folded at compile time, never in the IR"),
            }
        }
        TKind::Pow(a, n) => eval(a, p).powi(*n),
        other => panic!("not a parameter-only element coefficient: {other:?}"),
    }
}

fn dense(m: &squeal_codegen::ir::Matrix, n: usize, p: &[f64]) -> Vec<f64> {
    let mut out = vec![0.0; n * n];
    for (&(i, j), terms) in &m.entries {
        for (negate, e) in terms {
            let v = eval(e, p);
            out[i * n + j] += if *negate { -v } else { v };
        }
    }
    out
}

proptest! {
    #![proptest_config(config(64))]

    #[test]
    fn spring_damper_graphs_give_symmetric_k_and_c(g in graph()) {
        let text = model_text(&g);
        let decl: ast::ModelDecl = syn::parse_str(&text)
            .unwrap_or_else(|e| panic!("generated model text does not parse: {e}\n{text}"));
        let cx = Ctxt::new();
        let model = check::lower(&decl, &cx);
        if let Err(e) = cx.check() {
            panic!("generated model text does not compile: {e}\n{text}");
        }
        let model = model.expect("no errors");
        // parameter values: m_i = 1, p_e = the element's value, by the IR's declaration order
        let values: Vec<f64> = model
            .params
            .iter()
            .map(|p| {
                let name = p.name.to_string();
                match name.strip_prefix('p') {
                    Some(e) => g.elements[e.parse::<usize>().unwrap()].value,
                    None => 1.0,
                }
            })
            .collect();
        let n = g.n;
        let (k, c) = (dense(&model.stiffness, n, &values), dense(&model.damping, n, &values));
        // element-by-element reference assembly
        let (mut k_ref, mut c_ref) = (vec![0.0; n * n], vec![0.0; n * n]);
        for el in &g.elements {
            let m = if el.damper { &mut c_ref } else { &mut k_ref };
            let i = el.from;
            m[i * n + i] += el.value;
            if let Some(j) = el.to {
                m[j * n + j] += el.value;
                m[i * n + j] -= el.value;
                m[j * n + i] -= el.value;
            }
        }
        for (what, got, want) in [("K", &k, &k_ref), ("C", &c, &c_ref)] {
            for i in 0..n {
                for j in 0..n {
                    prop_assert_eq!(got[i * n + j], got[j * n + i], "{} not symmetric at ({}, {})\n{}", what, i, j, text);
                    let tol = 1e-12 * want.iter().fold(0.0f64, |s, x| s.max(x.abs()));
                    prop_assert!(
                        (got[i * n + j] - want[i * n + j]).abs() <= tol,
                        "{what}[{i}][{j}] = {} but the elements give {}\n{text}",
                        got[i * n + j],
                        want[i * n + j]
                    );
                }
            }
            // diagonally dominant with a non-negative diagonal (positive semi-definite)
            for i in 0..n {
                let off: f64 = (0..n).filter(|&j| j != i).map(|j| got[i * n + j].abs()).sum();
                prop_assert!(got[i * n + i] >= off * (1.0 - 1e-12), "{what} row {i}\n{text}");
            }
        }
    }
}
