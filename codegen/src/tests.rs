//! Parser / IR / emission unit tests on token text.

use crate::{ast, check, ctxt::Ctxt, expand_in, ir};
use proc_macro2::TokenStream;
use quote::quote;
use std::path::{Path, PathBuf};

fn models_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../models")
}

/// The token body of the `model! { ... }` invocation in a models/src file.
fn model_tokens(file: &str) -> TokenStream {
    let text = std::fs::read_to_string(models_dir().join("src").join(file)).expect("model file");
    let f: syn::File = syn::parse_file(&text).expect("model file parses");
    for it in f.items {
        if let syn::Item::Macro(m) = it {
            return m.mac.tokens;
        }
    }
    panic!("no model! invocation in {file}");
}

fn lower(ts: TokenStream) -> Result<ir::Model, Vec<String>> {
    let decl: ast::ModelDecl = syn::parse2(ts).map_err(|e| vec![e.to_string()])?;
    let cx = Ctxt::new();
    let m = check::lower(&decl, &cx);
    cx.check()
        .map_err(|e| e.into_iter().map(|e| e.to_string()).collect::<Vec<_>>())?;
    Ok(m.expect("no errors"))
}

fn errors(ts: TokenStream) -> Vec<String> {
    match expand_in(ts, None) {
        Ok(_) => Vec::new(),
        Err(e) => e.into_iter().map(|e| e.to_string()).collect(),
    }
}

#[test]
fn paper_models_expand() {
    for (file, n2, n1) in [("single_wheel.rs", 8, 1), ("negative_damping.rs", 1, 0)] {
        let ts = model_tokens(file);
        let m = lower(ts.clone()).unwrap_or_else(|e| panic!("{file}: {e:?}"));
        assert_eq!((m.n2(), m.n1()), (n2, n1), "{file}");
        let out = expand_in(ts, Some(&models_dir())).unwrap_or_else(|e| panic!("{file}: {e}"));
        let text = out.to_string();
        if let Some(dir) = std::env::var_os("SQUEAL_DUMP_EXPANSION") {
            std::fs::write(Path::new(&dir).join(format!("{file}.expanded")), &text).unwrap();
        }
        assert!(text.contains("impl :: squeal_runtime :: Model for"));
        if n1 == 1 {
            // each annulus constant A_k is emitted once per function that evaluates the contact
            for (from, to) in [
                ("fn forces <", "fn prepare"),
                ("fn prepare", "fn forces_prepared"),
                ("fn forces_prepared", "fn outputs"),
            ] {
                let body = section(&text, from, to);
                for k in 2..=6 {
                    let needle = format!("let __A{k}_0 : f64");
                    assert_eq!(body.matches(&needle).count(), 1, "A{k} in {from}");
                }
                assert!(!body.contains("__A7_0"), "a cubic needs A2..A6 only");
            }
            // the prepared force code reads the contact coefficients instead of computing them
            let prepared = section(&text, "fn forces_prepared", "fn outputs");
            assert!(
                prepared.contains("__pc ["),
                "forces_prepared reads prepared constants"
            );
            assert!(!section(&text, "fn forces <", "fn prepare").contains("__pc"));
        }
        syn::parse_file(&text).expect("generated code is valid Rust syntax");
    }
}

/// A small valid model to mutate in the tests below.
fn base(extra: TokenStream) -> TokenStream {
    quote! {
        /// Test model.
        pub model T {
            name = "t";
            params {
                /// Stiffness.
                k: "lb/in" = 2.0 (positive),
                /// Mass.
                m: "lb*s^2/in" = 1.0 (positive),
                /// Offset.
                d: "in" = -0.5,
            }
            dofs { q: translation, r: translation }
            #extra
        }
    }
}

#[test]
fn parser_keeps_docs_units_constraints_and_negative_defaults() {
    let decl: ast::ModelDecl = syn::parse2(base(quote! {
        eq q { mass m; spring k; }
        eq r { mass m; spring k to q; }
    }))
    .unwrap();
    assert_eq!(decl.docs, ["Test model."]);
    assert_eq!(decl.params.len(), 3);
    assert_eq!(decl.params[0].unit.value(), "lb/in");
    assert_eq!(decl.params[0].constraint, ast::ConstraintKw::Positive);
    assert_eq!(decl.params[2].default, -0.5);
    assert_eq!(decl.params[2].constraint, ast::ConstraintKw::Finite);
    assert_eq!(decl.params[1].docs, ["Mass."]);
    assert_eq!(decl.eqs.len(), 2);
}

#[test]
fn expression_precedence_and_powers() {
    // -a^2 = -(a^2); a - b - c = (a - b) - c; a * b ^ 2 = a * (b^2)
    let e: ast::Expr = syn::parse2(quote!(-k ^ 2 - m - d * k ^ 2 / m)).unwrap();
    let text = format!("{:?}", e.kind);
    assert!(text.starts_with("Bin(Sub, Expr { kind: Bin(Sub, Expr { kind: Neg(Expr { kind: Pow("));
    let m = lower(base(quote! {
        let a: "lb" = -k^2 * d / k - k * d - d * k^2 / k;
        eq q { mass m; force a; }
        eq r { mass m; }
    }))
    .unwrap();
    assert_eq!(m.lets[0].expr.ty, ir::Ty::Const);
    assert!(syn::parse2::<ast::Expr>(quote!(k ^ 1.5)).is_err());
    assert!(syn::parse2::<ast::Expr>(quote!(k * )).is_err());
    assert!(syn::parse2::<ast::Expr>(quote!(k ^ (-2))).is_ok());
}

#[test]
fn types_follow_state_dependence() {
    let m = lower(base(quote! {
        let a: "lb" = k * d;
        let b: "lb" = a * q / d;
        let c: "lb" = a + m * der(r) * der(r) / d;
        eq q { mass m; force b + c; }
        eq r { mass m; }
    }))
    .unwrap();
    let tys: Vec<_> = m.lets.iter().map(|l| l.expr.ty).collect();
    assert_eq!(tys, [ir::Ty::Const, ir::Ty::Dyn, ir::Ty::Dyn]);
    let names: Vec<_> = m.outputs.iter().map(|o| o.name.clone()).collect();
    assert_eq!(names, ["a", "b", "c"]);
}

#[test]
fn lets_are_evaluated_in_dependency_order() {
    let m = lower(base(quote! {
        let late: "lb" = early * 2.0;
        let early: "lb" = k * q;
        eq q { mass m; force late; }
        eq r { mass m; }
    }))
    .unwrap();
    assert_eq!(m.order, [ir::Quantity::Let(1), ir::Quantity::Let(0)]);
    // outputs stay in declaration order
    assert_eq!(m.outputs[0].name, "late");
}

#[test]
fn elements_assemble_into_k_and_c() {
    let m = lower(base(quote! {
        eq q { mass m; spring k; damper 3.0 to r; }
        eq r { mass m; spring k to q; }
        stiffness (q, r) = [1.0, k; k, 0.0];
    }))
    .unwrap();
    let k: Vec<_> = m
        .stiffness
        .entries
        .iter()
        .map(|(ij, v)| (*ij, v.len()))
        .collect();
    // q–ground k, q–r spring k (4 entries), block: (0,0) 1.0, (0,1) d, (1,0) d, (1,1) zero skipped
    assert_eq!(k, [((0, 0), 3), ((0, 1), 2), ((1, 0), 2), ((1, 1), 1)]);
    let c: Vec<_> = m.damping.entries.keys().copied().collect();
    assert_eq!(c, [(0, 0), (0, 1), (1, 0), (1, 1)]);
    assert!(
        m.damping.entries[&(0, 1)][0].0,
        "off-diagonal of an element is negated"
    );
}

#[test]
fn all_errors_are_reported_together() {
    let errs = errors(base(quote! {
        eq q { mass m * q; spring k; }
        eq z { mass m; }
        eq r { mass m; force unknown_thing; }
    }));
    assert_eq!(errs.len(), 4, "{errs:?}");
    assert!(errs[0].contains("a mass must depend on parameters only"));
    assert!(errs
        .iter()
        .any(|e| e.contains("unknown DOF `z`; expected one of q, r")));
    assert!(errs
        .iter()
        .any(|e| e.contains("unknown name `unknown_thing`")));
}

#[test]
fn block_shape_and_coulomb_options_are_checked() {
    let errs = errors(base(quote! {
        eq q { mass m; coulomb k, eps = 0.1; }
        eq r { mass m; }
        stiffness (q, r) = [k, k; k];
    }));
    assert!(
        errs.iter().any(|e| e.contains("needs `equiv = EXPR`")),
        "{errs:?}"
    );
    assert!(
        errs.iter().any(|e| e.contains("needs a 2×2 matrix")),
        "{errs:?}"
    );
}

#[test]
fn generated_forces_have_no_allocation_and_only_nonzero_entries() {
    let out = expand_in(
        base(quote! {
            eq q { mass m; spring k; }
            eq r { mass m; force k * q; }
        }),
        None,
    )
    .unwrap()
    .to_string();
    for (from, to) in [
        ("fn forces <", "fn prepare"),
        ("fn forces_prepared", "fn outputs"),
    ] {
        let forces = section(&out, from, to);
        assert!(
            !forces.contains("vec !") && !forces.contains("Vec"),
            "no allocation in {from}"
        );
        assert!(!forces.contains("for "), "no loops in {from}");
        // K has the one ground spring only: force[1] has no stiffness term
        assert!(forces.contains("__K_0_0"));
        assert!(!forces.contains("__K_1_1"));
        assert!(!forces.contains("__C_"));
    }
}

/// The generated text from the first `from` to the next `to`.
fn section<'t>(text: &'t str, from: &str, to: &str) -> &'t str {
    let start = text
        .find(from)
        .unwrap_or_else(|| panic!("`{from}` not generated"));
    let rest = &text[start..];
    let end = rest[from.len()..]
        .find(to)
        .map_or(rest.len(), |e| e + from.len());
    &rest[..end]
}

#[test]
fn defaults_file_keys_are_checked() {
    let dir = std::env::temp_dir().join(format!("squeal-codegen-test-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("params")).unwrap();
    std::fs::write(
        dir.join("params/t.toml"),
        "[a]\nk = 1.0\nm = 2\n\n[b]\nd = -1.0\nK_typo = 3.0\n",
    )
    .unwrap();
    let model = |file: &str| {
        let lit = syn::LitStr::new(file, proc_macro2::Span::call_site());
        quote! {
            /// Test model.
            pub model T {
                name = "t";
                defaults = #lit;
                params { k: "lb/in" = 2.0, m: "lb*s^2/in" = 1.0 (positive), d: "in" = -0.5 }
                dofs { q: translation }
                eq q { mass m; spring k; force k * d; }
            }
        }
    };
    let err = expand_in(model("params/t.toml"), Some(&dir))
        .unwrap_err()
        .to_string();
    assert!(err.contains("unknown parameter `K_typo`"), "{err}");
    assert!(err.contains("line 7"), "{err}");
    let err = expand_in(model("params/missing.toml"), Some(&dir))
        .unwrap_err()
        .to_string();
    assert!(err.contains("cannot read the defaults file"), "{err}");
    std::fs::write(dir.join("params/ok.toml"), "k = 1.0\n[x]\nm = 2.0\nd = 0\n").unwrap();
    let out = expand_in(model("params/ok.toml"), Some(&dir))
        .unwrap()
        .to_string();
    assert!(out.contains("include_str"));
    std::fs::write(dir.join("params/dup.toml"), "[x]\nm = 2.0\n[y]\nm = 3.0\n").unwrap();
    let err = expand_in(model("params/dup.toml"), Some(&dir))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("line 4: parameter `m` is given twice"),
        "{err}"
    );
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn cantilever_beam_reproduces_the_axle_block() {
    // the single-wheel axle block K11 = 12EI/L³, K12 = −6EI/L², K22 = 4EI/L (z outboard,
    // clamped inboard) from a beam element
    let m = lower(base(quote! {
        eq q { mass m; }
        eq r { mass m; }
        beam ground -- (q, r) EI = k * 1.0e9, L = 18.0;
    }))
    .unwrap();
    let keys: Vec<_> = m.stiffness.entries.keys().copied().collect();
    assert_eq!(keys, [(0, 0), (0, 1), (1, 0), (1, 1)]);
    let negs: Vec<bool> = m.stiffness.entries.values().map(|v| v[0].0).collect();
    assert_eq!(negs, [false, true, true, false]);
    let errs = errors(base(quote! {
        eq q { mass m; }
        eq r { mass m; }
        beam (q, r) -- ground EI = k * q, L = 18.0;
    }));
    assert!(
        errs.iter()
            .any(|e| e.contains("a beam `EI` must depend on parameters only")),
        "{errs:?}"
    );
    let errs = errors(base(quote! {
        eq q { mass m; }
        eq r { mass m; }
        beam (q, r) - ground EI = k, L = 1.0;
    }));
    assert!(errs.iter().any(|e| e.contains("expected `--`")), "{errs:?}");
}

/// A two-DOF component and a pair of it (inline, as the component macro would supply it).
fn pair(defaults: Option<&str>, extra: TokenStream) -> TokenStream {
    let defaults = defaults.map(|d| {
        let lit = syn::LitStr::new(d, proc_macro2::Span::call_site());
        quote!(defaults = #lit;)
    });
    quote! {
        component
        /// Wheel.
        pub model Wheel {
            name = "wheel";
            params {
                /// Mass.
                m: "lb*s^2/in" = 1.0 (positive),
                /// Rod stiffness.
                k: "lb/in" = 10.0 (positive),
                /// Lever ratio.
                d: "-" = 8.0,
            }
            check m * k > 0.0, "m k > 0";
            dofs { y: translation, lug: translation }
            /// Rod load.
            let F: "lb" = k * (y - d * lug);
            eq y { mass m; force -F; }
            eq lug { mass m; force F; }
        }
        /// Pair.
        pub model Pair {
            name = "pair";
            #defaults
            instance fore = Wheel;
            instance aft = Wheel;
            shared lug;
            own d;
            #extra
        }
    }
}

#[test]
fn composition_flattens_with_prefixed_names_and_one_shared_dof() {
    let input: ast::Input = syn::parse2(pair(
        None,
        quote!(eq lug { mass 2.0 * m; force fore.F + aft.F; }),
    ))
    .unwrap();
    let cx = Ctxt::new();
    let flat = crate::compose::flatten(&input, &cx).expect("flattens");
    assert!(!cx.has_errors());
    let names = |v: Vec<&proc_macro2::Ident>| {
        v.iter()
            .map(|i| ast::public_name(&i.to_string()))
            .collect::<Vec<_>>()
    };
    assert_eq!(
        names(flat.dofs.iter().map(|d| &d.name).collect()),
        ["fore.y", "aft.y", "lug"]
    );
    assert_eq!(
        names(flat.params.iter().map(|d| &d.name).collect()),
        ["m", "k", "fore.d", "aft.d"]
    );
    assert_eq!(
        names(flat.lets.iter().map(|d| &d.name).collect()),
        ["fore.F", "aft.F"]
    );
    // the instances' `eq lug` are replaced by the composite's; the check is kept once (it
    // names shared parameters only)
    assert_eq!(flat.eqs.len(), 3);
    assert_eq!(flat.checks.len(), 1);
    let m = check::lower(&flat, &cx).expect("lowers");
    cx.check().unwrap();
    assert_eq!(m.outputs[1].name, "aft.F");
    let text = crate::emit::Emitter::new(&m).items().to_string();
    assert!(text.contains("\"fore.d\""), "public parameter name");
    assert!(text.contains("rename = \"aft.d\""), "serde name");
    syn::parse_file(&text).expect("valid Rust");
}

#[test]
fn composite_defaults_follow_base_and_instance_tables() {
    let dir = std::env::temp_dir().join(format!("squeal-codegen-pair-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("params")).unwrap();
    let w = |f: &str, t: &str| std::fs::write(dir.join("params").join(f), t).unwrap();
    w(
        "wheel.toml",
        "[geometry]\nd = 6.0\nk = 12.0\n[mass]\nm = 2.0\n",
    );
    w(
        "pair.toml",
        "base = \"wheel.toml\"\n[aft]\nd = 5.0\n[rod]\nk = 11.0\n",
    );
    w("bad.toml", "base = \"wheel.toml\"\n[aft]\nk = 5.0\n");
    w("loop.toml", "base = \"loop.toml\"\n");
    let eq = quote!(eq lug { mass m; force fore.F + aft.F; });
    let out = expand_in(pair(Some("params/pair.toml"), eq.clone()), Some(&dir))
        .unwrap()
        .to_string();
    // defaults: k from pair.toml over its base, d shared from the base, aft.d from [aft]
    for needle in ["k : 11f64", "m : 2f64", "fore__d : 6f64", "aft__d : 5f64"] {
        assert!(out.contains(needle), "{needle}");
    }
    assert!(out.contains("[aft]\\nd = 5.0"), "resolved text: {out}");
    assert!(
        !out.contains("base ="),
        "the embedded text is self-contained"
    );
    assert!(
        out.matches("include_str").count() == 2,
        "both files tracked"
    );
    let err = expand_in(pair(Some("params/bad.toml"), eq.clone()), Some(&dir))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("bad.toml` line 3: `k` cannot be set for instance `aft`"),
        "{err}"
    );
    let err = expand_in(pair(Some("params/loop.toml"), eq), Some(&dir))
        .unwrap_err()
        .to_string();
    assert!(err.contains("nested more than"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn wheel_pair_is_two_single_wheels_and_a_lug() {
    // the real texts: single_wheel.rs exports its model, wheel_pair.rs composes it
    let mut ts = quote!(component);
    ts.extend(model_tokens("single_wheel.rs"));
    let text = std::fs::read_to_string(models_dir().join("src/wheel_pair.rs")).unwrap();
    let f: syn::File = syn::parse_file(&text).unwrap();
    let syn::Item::Macro(mac) = &f.items[0] else {
        panic!("wheel_pair.rs starts with the component macro call")
    };
    ts.extend(mac.mac.tokens.clone());
    let input: ast::Input = syn::parse2(ts.clone()).unwrap();
    let cx = Ctxt::new();
    let flat = crate::compose::flatten(&input, &cx).unwrap();
    let m = check::lower(&flat, &cx).unwrap();
    cx.check().unwrap();
    assert_eq!((m.n2(), m.n1()), (15, 2));
    assert_eq!(m.params.len(), 59);
    let out = expand_in(ts, Some(&models_dir())).expect("expands with its defaults file");
    if let Some(dir) = std::env::var_os("SQUEAL_DUMP_EXPANSION") {
        std::fs::write(
            Path::new(&dir).join("wheel_pair.rs.expanded"),
            out.to_string(),
        )
        .unwrap();
    }
}

#[test]
fn analysis_block_lowers_axes_signal_columns_and_hints() {
    let m = lower(base(quote! {
        let F: "lb" = k * q;
        eq q { mass m; spring k; }
        eq r { mass m; }
        analysis {
            map = (k, 1, 10, 10), (d, -1.5, 0.5, 3);
            sweep = (m, 0.5, 2, 4);
            signal = F;
            columns = F, r;
            hint F > k * d, "the force exceeds its limit";
        }
    }))
    .expect("valid");
    let a = &m.analysis;
    let [x, y] = a.map.as_ref().expect("map");
    assert_eq!(
        (x.name.as_str(), x.start, x.stop, x.count),
        ("k", 1.0, 10.0, 10)
    );
    assert_eq!(
        (y.name.as_str(), y.start, y.stop, y.count),
        ("d", -1.5, 0.5, 3)
    );
    assert_eq!(a.sweep.as_ref().map(|s| s.name.as_str()), Some("m"));
    assert_eq!(a.signal.as_deref(), Some("F"));
    assert_eq!(a.columns, ["F", "r"]);
    assert_eq!(a.hints.len(), 1);
    assert_eq!(
        (a.hints[0].lhs_text.as_str(), a.hints[0].rhs_text.as_str()),
        ("F", "k * d")
    );
    // a model without the block declares nothing
    let plain = lower(base(quote! { eq q { mass m; } eq r { mass m; } })).unwrap();
    assert!(plain.analysis.map.is_none() && plain.analysis.columns.is_empty());
}

#[test]
fn analysis_block_errors_name_the_token() {
    let errs = errors(base(quote! {
        eq q { mass m; }
        eq r { mass m; }
        analysis {
            map = (q, 1, 10, 10), (k, -1, 2, 3);
            sweep = (kk, 0, 1, 2);
            signal = m;
            columns = r, r, nothing;
        }
    }));
    let has = |s: &str| errs.iter().any(|e| e.contains(s));
    assert!(
        has("`q` is a second-order DOF; a grid axis runs over a parameter"),
        "{errs:?}"
    );
    assert!(
        has("the axis of `k` runs from -1 to 2, outside the parameter's own constraint"),
        "{errs:?}"
    );
    assert!(has("unknown name `kk` (did you mean `k`?)"), "{errs:?}");
    assert!(has("the signal `m` is a parameter"), "{errs:?}");
    assert!(has("column `r` is listed twice"), "{errs:?}");
    assert!(has("unknown name `nothing`"), "{errs:?}");
    for (text, msg) in [
        (
            quote!(analysis { map = (k, 1, 2, 0), (d, 0, 1, 2); }),
            "an axis needs COUNT >= 1 values",
        ),
        (
            quote!(analysis { map = (k, 1, 2, 3); }),
            "a map has an x and a y axis",
        ),
        (
            quote!(analysis { sweep = (k, 1, 2); }),
            "expected `, COUNT` in the axis",
        ),
        (
            quote!(analysis { signal = k; signal = m; }),
            "`signal` given twice in `analysis`",
        ),
        (
            quote!(analysis { colour = k; }),
            "unknown analysis item `colour`",
        ),
        (
            quote!(analysis { pair = (a, b); }),
            "`pair` needs `phase = DOF`",
        ),
    ] {
        let errs = errors(base(quote! { eq q { mass m; } eq r { mass m; } #text }));
        assert!(errs.iter().any(|e| e.contains(msg)), "{msg}: {errs:?}");
    }
}

#[test]
fn composite_analysis_names_instances_and_checks_pair_roles() {
    let eq = quote!(eq lug { mass 2.0 * m; force fore.F + aft.F; });
    let ok = pair(
        None,
        quote!(#eq analysis { signal = fore.F; columns = aft.F, lug; pair = (fore, aft), phase = y, load = F; }),
    );
    let out = expand_in(ok, None).expect("valid composite");
    let text = out.to_string();
    assert!(
        text.contains("signal : :: core :: option :: Option :: Some (\"fore.F\")"),
        "{text}"
    );
    assert!(
        text.contains("instances : [\"fore\" , \"aft\"]"),
        "pair roles"
    );
    assert!(
        text.contains("& [\"fore\" , \"aft\"]"),
        "ParamSet::instances"
    );
    for (extra, msg) in [
        (
            quote!(analysis { pair = (fore, aft), phase = lug; }),
            "`pair`: `fore.lug` is not a DOF of this model",
        ),
        (
            quote!(analysis { pair = (fore, aft), phase = y, load = G; }),
            "`pair`: `fore.G` is not an output of this model",
        ),
        (
            quote!(analysis { pair = (fore, fore), phase = y; }),
            "`pair` needs two different instances",
        ),
        (
            quote!(analysis { signal = rear.F; }),
            "unknown instance `rear`",
        ),
    ] {
        let errs = errors(pair(None, quote!(#eq #extra)));
        assert!(errs.iter().any(|e| e.contains(msg)), "{msg}: {errs:?}");
    }
}

#[test]
fn a_failing_model_expands_to_its_errors_and_stub_items() {
    // a semantic error: the stub has the declared parameter fields
    let out = crate::expand(base(quote! {
        eq q { mass m; force nothing; }
        eq r { mass m; }
    }))
    .to_string();
    assert!(out.contains("compile_error"), "{out}");
    assert!(out.contains("unknown name `nothing`"), "{out}");
    for needle in [
        "struct T ;",
        "struct TParams { pub k : f64 , pub m : f64 , pub d : f64 , }",
        "impl :: squeal_runtime :: ParamSet for TParams",
        "impl :: squeal_runtime :: Model for T",
    ] {
        assert!(out.contains(needle), "{needle}: {out}");
    }
    syn::parse_file(&out).expect("errors and stubs are valid Rust syntax");
    // a syntax error: the model's name is still found, the stub has no fields
    let out = crate::expand(quote! {
        pub model Bad { name = "bad"; params { k = 1.0 } }
    })
    .to_string();
    assert!(out.contains("has no unit"), "{out}");
    assert!(out.contains("pub struct BadParams { }"), "{out}");
    syn::parse_file(&out).expect("valid Rust syntax");
    // an exported component's macro expands to the composite's stubs, without its errors
    let out = crate::expand(quote! {
        pub model Bad { name = "bad"; export bad_component; dofs { q: translation } }
    })
    .to_string();
    assert!(out.contains("macro_rules ! bad_component"), "{out}");
    assert!(out.contains("__failed_component"), "{out}");
    let out = crate::expand(quote! {
        __failed_component pub model Pair { name = "pair"; instance a = Bad; }
    })
    .to_string();
    assert!(!out.contains("compile_error"), "{out}");
    assert!(
        out.contains("impl :: squeal_runtime :: Model for Pair"),
        "{out}"
    );
}

/// A chain of `N` masses written with families: constants, a parameter family with per-element
/// defaults, a DOF family with index-dependent `init`, `let` and contact families, an equation
/// family with conditional lines, a `for` block of beams, a strided sum, `pi`.
fn chain(n: i64) -> TokenStream {
    let n = proc_macro2::Literal::i64_unsuffixed(n);
    quote! {
        /// Chain.
        pub model Chain {
            name = "chain";
            const N = #n;
            const M = N - 1;
            params {
                /// Spring stiffness per link.
                k[i in 1..=M]: "lb/in" = 2.0 (positive),
                /// Per-element defaults.
                c[i in 1..=2]: "lb*s/in" = [0.5, 0.25],
                /// Mass.
                m: "lb*s^2/in" = 1.0 (positive),
                /// Radii.
                r_i: "in" = 1.0 (positive),
                r_o: "in" = 2.0 (positive),
            }
            dofs {
                /// Axial displacement.
                x[i in 1..=N]: translation, init = 0.1 * i,
                /// Yaw.
                phi[i in 1..=N]: rotation,
            }
            /// Link force.
            let F[j in 1..=M]: "lb" = k[j] * (x[j] - x[j + 1]);
            /// Every other link.
            let F_even: "lb" = sum(j in 2..=M step 2, F[j]);
            /// Angle.
            let theta[j in 1..=N]: "rad" = 2 * pi * (j - 1) / N;
            contact face[j in 1..=M] {
                faces = (x[j], phi[j]), (x[j + 1], phi[j + 1]);
                annulus = r_i..r_o;
                stress = k[j] / r_i^2 * x + k[j] / r_i^4 * x^3;
                friction = 0.3;
                normal = F_n;
                moment = M_b;
                torque = T;
            }
            /// Total torque.
            let T_tot: "lb*in" = sum(j in 1..=M, face[j].T);
            eq x[i in 1..=N] {
                mass m;
                spring k[i] to x[i + 1] if i < N;
                force F_even if i == 1;
                force face[i - 1].F_n if i > 1;
                force -face[i].F_n if i < N && i % 1 == 0;
            }
            eq phi[i in 1..=N] { mass m * r_i * r_o; }
            for l in 1..=M if l != 2 {
                beam (x[l], phi[l]) -- (x[l + 1], phi[l + 1]) EI = 1.0e6, L = 10.0 + l;
            }
            analysis {
                signal = face[1].F_n;
                columns = x[N], F[1];
                sweep = (k[1], 1, 3, 3);
            }
        }
    }
}

#[test]
fn families_unroll_into_flat_declarations_with_public_names() {
    let m = lower_unrolled(chain(4)).unwrap_or_else(|e| panic!("{e:?}"));
    let pubs = |v: Vec<String>| v;
    let dofs: Vec<String> = m
        .dofs
        .iter()
        .map(|d| ast::public_name(&d.name.to_string()))
        .collect();
    assert_eq!(
        pubs(dofs),
        ["x[1]", "x[2]", "x[3]", "x[4]", "phi[1]", "phi[2]", "phi[3]", "phi[4]"]
    );
    let params: Vec<String> = m
        .params
        .iter()
        .map(|p| ast::public_name(&p.name.to_string()))
        .collect();
    assert_eq!(
        params,
        ["k[1]", "k[2]", "k[3]", "c[1]", "c[2]", "m", "r_i", "r_o"]
    );
    assert_eq!((m.params[3].default, m.params[4].default), (0.5, 0.25));
    let outs: Vec<&str> = m.outputs.iter().map(|o| o.name.as_str()).collect();
    assert_eq!(
        outs,
        [
            "F[1]",
            "F[2]",
            "F[3]",
            "F_even",
            "theta[1]",
            "theta[2]",
            "theta[3]",
            "theta[4]",
            "face[1].F_n",
            "face[1].M_b",
            "face[1].T",
            "face[2].F_n",
            "face[2].M_b",
            "face[2].T",
            "face[3].F_n",
            "face[3].M_b",
            "face[3].T",
            "T_tot"
        ]
    );
    // spring k[i] to x[i+1] for i < N: 3 springs (4 entries each) on the x block; beams for
    // links 1 and 3 (link 2 excluded by the `for` condition) on (x, phi)
    assert!(m.stiffness.entries.contains_key(&(0, 1)));
    assert!(m.stiffness.entries.contains_key(&(2, 3)));
    assert!(!m.stiffness.entries.contains_key(&(0, 2)));
    assert!(
        m.stiffness.entries.contains_key(&(0, 4)),
        "beam x[1]–phi[1]"
    );
    assert!(
        !m.stiffness.entries.contains_key(&(1, 6)),
        "no beam on link 2"
    );
    assert!(
        m.stiffness.entries.contains_key(&(2, 7)),
        "beam x[3]–phi[4]"
    );
    // the forces: x[1] has F_even and -face[1].F_n, x[4] only face[3].F_n
    assert_eq!(m.forces[0].len(), 2);
    assert_eq!(m.forces[3].len(), 1);
    assert_eq!(m.forces[1].len(), 2);
    // init = 0.1 * i as numbers; theta[j] = 2 pi (j - 1) / N
    let init = m.dofs[2].init.as_ref().expect("init");
    assert!(matches!(init.kind, ir::TKind::Bin(..)));
    assert_eq!(m.analysis.signal.as_deref(), Some("face[1].F_n"));
    assert_eq!(m.analysis.columns, ["x[4]", "F[1]"]);
    assert_eq!(
        m.analysis.sweep.as_ref().map(|a| a.name.as_str()),
        Some("k[1]")
    );
    let text = expand_in(chain(4), None).unwrap().to_string();
    assert!(
        text.contains("rename = \"k[2]\""),
        "serde name of a family element"
    );
    assert!(text.contains("\"face[2].T\""));
    syn::parse_file(&text).expect("valid Rust");
    // the same text with another size
    let m = lower_unrolled(chain(11)).unwrap();
    assert_eq!((m.n2(), m.contacts.len(), m.params.len()), (22, 10, 15));
}

/// Unroll and lower a plain model text.
fn lower_unrolled(ts: TokenStream) -> Result<ir::Model, Vec<String>> {
    let decl: ast::ModelDecl = syn::parse2(ts).map_err(|e| vec![e.to_string()])?;
    let cx = Ctxt::new();
    let consts = crate::unroll::constants(&decl, &[], &cx);
    let (flat, _) = crate::unroll::unroll(&decl, consts, &Default::default(), &cx);
    let m = if cx.has_errors() {
        None
    } else {
        check::lower(&flat, &cx)
    };
    cx.check()
        .map_err(|e| e.into_iter().map(|e| e.to_string()).collect::<Vec<_>>())?;
    Ok(m.expect("no errors"))
}

#[test]
fn family_errors_name_the_token() {
    let case = |extra: TokenStream| {
        errors(quote! {
            /// Test model.
            pub model T {
                name = "t";
                const N = 3;
                params { k[i in 1..=N]: "lb/in" = 2.0, m: "lb*s^2/in" = 1.0, c: "-" = 1.0 }
                dofs { x[i in 1..=N]: translation, q: translation }
                eq q { mass m; }
                #extra
            }
        })
    };
    let has = |errs: &[String], s: &str| errs.iter().any(|e| e.contains(s));
    for (extra, msg) in [
        (
            quote!(eq x[i in 1..=N] { mass m; spring k[i] to x[i + 1]; }),
            "index 4 is out of range for `x[1..=3]`",
        ),
        (
            quote!(eq x[i in 1..=N] { mass m; force k[i] * x; }),
            "`x` is a DOF family (x[1..=3]), not a single value",
        ),
        (
            quote!(eq x[i in 1..=N] { mass m; force m[i]; }),
            "`m` is a parameter, not a family",
        ),
        (
            quote!(eq x[i in 1..=c] { mass m; }),
            "a range bound must be a compile-time integer: `c` is a parameter",
        ),
        (
            quote!(eq x[i in 1..=N] { mass m; } for j in 3..=2 { beam ground -- (x[j], q) EI = 1, L = 1; }),
            "empty range `3..=2`",
        ),
        (
            quote!(eq x[i in 1..=N] { mass m; } for j in 1..=2 { beam ground -- (x[1], q) EI = 1, L = 1; }),
            "index variable `j` is not used in the `for` block",
        ),
        (
            quote!(eq x[i in 1..=N] { mass m; force sum(i in 1..=N, k[i]); }),
            "index variable `i` shadows an enclosing index variable `i`",
        ),
        (
            quote!(eq x[i in 1..=N] { mass m; force sum(j in 1..=N, k[1]); }),
            "index variable `j` is not used in the summand",
        ),
        (
            quote!(eq x[i in 1..=N] { mass m; } const M = N / 2 + 0.5;),
            "must be an integer, found `0.5`",
        ),
        (
            quote!(eq x[i in 1..=N] { mass m; force 1.0 if i % 0 == 1; }),
            "division by zero",
        ),
        (
            quote!(eq x[i in 0..=N] { mass m; }),
            "index 0 is out of range for `x[1..=3]`",
        ),
        (
            quote!(eq x[i in 1..=N] { mass m; } eq x[2] { mass m; }),
            "second `eq x[2]`",
        ),
        (
            quote!(eq x { mass m; }),
            "`x` is a DOF family (x[1..=3]), not a single value",
        ),
    ] {
        let errs = case(extra);
        assert!(has(&errs, msg), "{msg}: {errs:?}");
    }
    // a declaration named like a family, a constant named like a parameter
    let errs = errors(quote! {
        pub model T {
            name = "t";
            const m = 2;
            params { m: "lb*s^2/in" = 1.0 }
            dofs { x[i in 1..=2]: translation, x: rotation }
            eq x[i in 1..=2] { mass m; }
        }
    });
    assert!(
        has(&errs, "`m` is declared as a constant and as a parameter"),
        "{errs:?}"
    );
    assert!(has(&errs, "duplicate name `x`"), "{errs:?}");
}

/// A stack component of `N` masses and a pair of it with a constant override.
fn stack_pair(defaults: Option<&str>, extra: TokenStream) -> TokenStream {
    let defaults = defaults.map(|d| {
        let lit = syn::LitStr::new(d, proc_macro2::Span::call_site());
        quote!(defaults = #lit;)
    });
    quote! {
        component
        /// Stack.
        pub model Stack {
            name = "stack";
            const N = 3;
            params {
                /// Link stiffness.
                K[i in 1..=N - 1]: "lb/in" = 10.0 (positive),
                /// Mass.
                m: "lb*s^2/in" = 1.0 (positive),
            }
            dofs { x[i in 1..=N]: translation }
            /// Link load.
            let F[j in 1..=N - 1]: "lb" = K[j] * (x[j] - x[j + 1]);
            eq x[i in 1..=N] {
                mass m;
                force -F[i] if i < N;
                force F[i - 1] if i > 1;
            }
        }
        /// Two stacks, the first one shorter.
        pub model Pair {
            name = "pair";
            #defaults
            const N_a = 2;
            instance a = Stack(N = N_a);
            instance b = Stack;
            own K;
            #extra
        }
    }
}

#[test]
fn composition_of_families_with_constant_overrides() {
    let input: ast::Input = syn::parse2(stack_pair(
        None,
        quote!(analysis { signal = a.F[1]; columns = b.x[3]; }),
    ))
    .unwrap();
    let cx = Ctxt::new();
    let flat = crate::compose::flatten(&input, &cx);
    cx.check().unwrap();
    let flat = flat.unwrap();
    let names = |v: Vec<&proc_macro2::Ident>| {
        v.iter()
            .map(|i| ast::public_name(&i.to_string()))
            .collect::<Vec<_>>()
    };
    assert_eq!(
        names(flat.dofs.iter().map(|d| &d.name).collect()),
        ["a.x[1]", "a.x[2]", "b.x[1]", "b.x[2]", "b.x[3]"]
    );
    assert_eq!(
        names(flat.params.iter().map(|d| &d.name).collect()),
        ["m", "a.K[1]", "b.K[1]", "b.K[2]"]
    );
    let cx = Ctxt::new();
    let m = check::lower(&flat, &cx);
    cx.check().unwrap();
    let m = m.unwrap();
    assert_eq!(m.analysis.signal.as_deref(), Some("a.F[1]"));
    assert_eq!(m.params[3].default, 10.0);
    for (extra, msg) in [
        (
            quote!(analysis { signal = a.F[2]; }),
            "index 2 is out of range for `a.F[1]`",
        ),
        (
            quote!(analysis { signal = b.x; }),
            "`b.x` is a DOF family (b.x[1..=3])",
        ),
    ] {
        let errs = errors(stack_pair(None, extra));
        assert!(errs.iter().any(|e| e.contains(msg)), "{msg}: {errs:?}");
    }
    let errs = errors(quote! {
        component pub model S { name = "s"; const N = 2; params { m: "-" = 1.0 } dofs { x[i in 1..=N]: translation } eq x[i in 1..=N] { mass m; } }
        pub model P { name = "p"; instance a = S(M = 1, N = 0); }
    });
    assert!(
        errs.iter()
            .any(|e| e.contains("component `S` has no constant `M` to override; its constants: N")),
        "{errs:?}"
    );
    assert!(
        errs.iter().any(|e| e.contains("empty range `1..=0`")),
        "{errs:?}"
    );
}

#[test]
fn defaults_files_set_families_whole_by_element_and_per_instance() {
    let dir = std::env::temp_dir().join(format!("squeal-codegen-fam-{}", std::process::id()));
    std::fs::create_dir_all(dir.join("params")).unwrap();
    let w = |f: &str, t: &str| std::fs::write(dir.join("params").join(f), t).unwrap();
    w("pair.toml", "m = 2.0\nK = 7.0\n[b]\nK = [1.0, 2.0]\n");
    w("elem.toml", "\"K[1]\" = 3.0\n[b]\n\"K[2]\" = 4.0\n");
    w("short.toml", "[b]\nK = [1.0]\n");
    let out = expand_in(stack_pair(Some("params/pair.toml"), quote!()), Some(&dir))
        .unwrap()
        .to_string();
    for needle in [
        "a__K__1 : 7f64",
        "b__K__1 : 1f64",
        "b__K__2 : 2f64",
        "m : 2f64",
    ] {
        assert!(out.contains(needle), "{needle}: {out}");
    }
    assert!(
        out.contains("\\\"K[2]\\\" = 2.0"),
        "quoted element key in the resolved text"
    );
    let out = expand_in(stack_pair(Some("params/elem.toml"), quote!()), Some(&dir))
        .unwrap()
        .to_string();
    for needle in ["a__K__1 : 3f64", "b__K__1 : 3f64", "b__K__2 : 4f64"] {
        assert!(out.contains(needle), "{needle}: {out}");
    }
    let err = expand_in(stack_pair(Some("params/short.toml"), quote!()), Some(&dir))
        .unwrap_err()
        .to_string();
    assert!(
        err.contains("short.toml` line 2: parameter `b.K`: the family has 2 elements")
            && err.contains("but the array has 1 values"),
        "{err}"
    );
    // a plain model's defaults file: whole family, element, array
    w(
        "chain.toml",
        "k = 3.0\n\"k[2]\" = 4.0\nm = 1.5\nr_i = 1\nr_o = 2\n",
    );
    w("chain_bad.toml", "k = [1.0, 2.0]\nkk = 1\n");
    let with_defaults = |file: &str| {
        let lit = syn::LitStr::new(file, proc_macro2::Span::call_site());
        let mut ts = chain(4).into_iter().collect::<Vec<_>>();
        // insert `defaults = "...";` after `name = "chain";`
        let body = ts.pop().expect("the model body");
        let proc_macro2::TokenTree::Group(g) = body else {
            panic!("model body")
        };
        let mut inner: TokenStream = quote!(defaults = #lit;);
        inner.extend(g.stream());
        ts.push(proc_macro2::TokenTree::Group(proc_macro2::Group::new(
            g.delimiter(),
            inner,
        )));
        ts.into_iter().collect::<TokenStream>()
    };
    expand_in(with_defaults("params/chain.toml"), Some(&dir)).expect("valid family keys");
    let err = expand_in(with_defaults("params/chain_bad.toml"), Some(&dir))
        .unwrap_err()
        .to_string();
    assert!(err.contains("defaults file `params/chain_bad.toml` line 1: parameter `k`: the family has 3 elements (k[1] … k[3]), but the array has 2 values"), "{err}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn component_only_model_emits_its_macro_and_no_model() {
    let text = quote! {
        /// A component with a port.
        component pub model Push {
            export push_component;
            ports { x_p: translation }
            params { /** Gain. */ g: "lb/in" = 2.0 (positive), /** Lag. */ tau: "s" = 1.0 (positive), }
            states { /** Level. */ q: "lb" }
            /// Force.
            let F: "lb" = q;
            eq q { rate g * der(x_p) - q / tau; }
        }
    };
    let out = expand_in(text.clone(), None)
        .expect("a valid component")
        .to_string();
    assert!(out.contains("macro_rules ! push_component"), "{out}");
    assert!(
        !out.contains("impl :: squeal_runtime :: Model"),
        "no model items: {out}"
    );
    assert!(!out.contains("struct Push"), "no model struct: {out}");
    // the macro forwards `use` lines: it takes them first, and `@ [..]` from the macro before
    assert!(out.contains("(@ [$ ($ done : tt) *] use"), "{out}");
    // the text the macro carries is the model item without the `component` keyword
    assert!(
        out.contains("component # [doc = r\" A component with a port.\"] pub model Push"),
        "{out}"
    );
    assert!(!out.contains("component component"), "{out}");
    // the same text with ports and `export` but no `component` keyword is a component, too
    let plain: TokenStream = text
        .to_string()
        .replacen("component pub", "pub", 1)
        .parse()
        .unwrap();
    let out = expand_in(plain, None).expect("valid").to_string();
    assert!(!out.contains("impl :: squeal_runtime :: Model"), "{out}");
    // its errors are reported where it is written (the port stands for a DOF)
    let bad: TokenStream = text
        .to_string()
        .replacen("der (x_p)", "der (x_q)", 1)
        .parse()
        .unwrap();
    let errs = errors(bad);
    assert!(errs.iter().any(|e| e.contains("x_q")), "{errs:?}");
    // the stubs of a failed component-only text are its macro only
    let out = crate::expand(
        text.to_string()
            .replacen("der (x_p)", "der (x_q)", 1)
            .parse()
            .unwrap(),
    )
    .to_string();
    assert!(
        out.contains("__failed_component") && !out.contains("struct Push"),
        "{out}"
    );
}

#[test]
fn included_constants_are_visible_unless_two_includes_differ() {
    let comps = |nb: i64| {
        let nb = proc_macro2::Literal::i64_unsuffixed(nb);
        quote! {
            component pub model A {
                const N = 2;
                params { /** Mass. */ m: "lb*s^2/in" = 1.0 (positive), }
                dofs { /** Axial. */ x: translation }
                eq x { mass m; }
            }
            component pub model B {
                const N = #nb;
                params { /** Mass. */ m: "lb*s^2/in" = 1.0 (positive), }
                dofs { /** Axial. */ y: translation }
                eq y { mass m; }
            }
        }
    };
    let composite = quote! {
        pub model C {
            name = "c";
            include A;
            include B;
            check m * N < 10.0, "small";
        }
    };
    let mut same = comps(2);
    same.extend(composite.clone());
    assert_eq!(errors(same), Vec::<String>::new());
    let mut differ = comps(3);
    differ.extend(composite);
    let errs = errors(differ);
    assert!(
        errs.len() == 1
            && errs[0]
                .contains("`N` of the included components is ambiguous (`A` gives 2, `B` gives 3)"),
        "{errs:?}"
    );
}

#[test]
fn a_failed_component_in_a_use_chain_expands_to_the_composite_stubs() {
    // what `model!` gets from a failed component's macro in the middle or at the start of a
    // chain: the `@ [..]` list of the macros before it and `use` lines it did not forward
    for input in [
        quote!(__failed_component @ [component pub model A { name = "a"; }] pub model C { name = "c"; }),
        quote!(__failed_component use crate::b::b_component; use x::y; pub model C { name = "c"; }),
    ] {
        let out = crate::expand(input).to_string();
        assert!(out.contains("struct C"), "{out}");
        assert!(
            !out.contains("compile_error"),
            "reported where the component is: {out}"
        );
    }
}

#[test]
fn ports_of_instances_connect_with_their_prefix() {
    let ts = quote! {
        component pub model Plate {
            params { /** Mass. */ m: "lb*s^2/in" = 1.0 (positive), }
            dofs { /** Axial. */ x: translation }
            /// Load.
            let F: "lb" = 0.0;
            eq x { mass m; force F; }
        }
        component pub model Push {
            ports { /** Axial. */ x_p: translation }
            params { /** Gain. */ g: "lb/in" = 2.0 (positive), /** Lag. */ tau: "s" = 1.0 (positive), }
            states { /** Level. */ q: "lb" }
            /// Force.
            let F_q: "lb" = q;
            eq q { rate g * der(x_p) - q / tau; }
        }
        pub model C {
            name = "c";
            include Plate;
            instance a = Push;
            instance b = Push;
            own g;
            connect a.x_p = x, b.x_p = x;
            replace let F = a.F_q + b.F_q;
        }
    };
    let input: ast::Input = syn::parse2(ts.clone()).unwrap();
    let cx = Ctxt::new();
    let flat = crate::compose::flatten(&input, &cx).unwrap();
    let m = check::lower(&flat, &cx).unwrap();
    cx.check().unwrap();
    let states: Vec<String> = flat
        .states
        .iter()
        .map(|s| ast::public_name(&s.name.to_string()))
        .collect();
    assert_eq!(states, ["a.q", "b.q"]);
    assert_eq!((m.n2(), m.n1()), (1, 2));
    let lets: Vec<String> = flat
        .lets
        .iter()
        .map(|l| format!("{} = {}", l.name, l.expr.text()))
        .collect();
    assert!(lets.contains(&"F = a.F_q + b.F_q".to_string()), "{lets:?}");
    // an unconnected port of an instance is named with its prefix
    let text = ts.to_string().replacen(", b . x_p = x", "", 1);
    let errs = errors(text.parse().unwrap());
    assert!(
        errs.len() == 1
            && errs[0]
                .contains("port `b.x_p` of `Push` is not connected: connect it to the DOF of this model it stands for (`connect b.x_p = DOF;`), or to `ground`"),
        "{errs:?}"
    );
}

/// Parameter-only `let`s of families: a family over a family of parameters (`e[i]` from `a`
/// and `d[i]`), a scalar `let` of one element (`g` from `d[2]`), and a family whose elements
/// have one value (`h[i] = 2a`).
fn prepared_family() -> TokenStream {
    quote! {
        /// Prepared family.
        pub model Pf {
            name = "pf";
            params {
                /// Stiffness scale.
                a: "lb/in^3" = 2.0 (positive),
                /// Diameter ratios.
                d[i in 1..=3]: "1" = [0.5, 0.25, 0.125] (positive),
                /// Mass.
                m: "lb*s^2/in" = 1.0 (positive),
            }
            dofs {
                /// Displacement.
                x[i in 1..=3]: translation,
            }
            /// Cubic stiffness of mass i.
            let e[i in 1..=3]: "lb/in^3" = a / (d[i] * d[i]);
            /// Of the second diameter only.
            let g: "lb/in^3" = 4 * d[2] * a;
            /// Index-free element value.
            let h[i in 1..=2]: "lb/in^3" = 2 * a;
            eq x[i in 1..=3] {
                mass m;
                force -e[i] * x[i]^3;
                force -g * x[i]^3 if i == 2;
                force -h[i] * x[i]^3 if i < 3;
            }
        }
    }
}

/// Every element of an indexed parameter-only `let` is a prepared constant named after the
/// element (`e[2]`), with exactly the parameters of that element (`d[2]`, not the family), and
/// `prepared_info` lists one entry per value of `prepare`.
#[test]
fn prepared_info_names_every_element_of_a_let_family() {
    let m = lower_unrolled(prepared_family()).unwrap_or_else(|e| panic!("{e:?}"));
    let pe = crate::emit::Emitter::prepared(&m);
    let _ = pe.forces_body();
    let slots = pe.take_slots();
    let named: Vec<(String, Vec<String>)> = slots
        .iter()
        .filter_map(|s| {
            let params = s
                .params
                .iter()
                .map(|&i| ast::public_name(&m.params[i].name.to_string()))
                .collect();
            Some((s.name.clone()?, params))
        })
        .collect();
    let want = |n: &str, ps: &[&str]| (n.to_string(), ps.iter().map(|p| p.to_string()).collect());
    for w in [
        want("e[1]", &["a", "d[1]"]),
        want("e[2]", &["a", "d[2]"]),
        want("e[3]", &["a", "d[3]"]),
        want("g", &["a", "d[2]"]),
        want("h[1]", &["a"]),
    ] {
        assert_eq!(
            named.iter().filter(|n| **n == w).count(),
            1,
            "{w:?} in {named:?}"
        );
    }
    // h[2] has h[1]'s value: one constant, checked once, under the first element's name
    assert!(!named.iter().any(|n| n.0 == "h[2]"), "{named:?}");
    // the emitted prepared_info: one entry per prepared value, the family element by name
    let text = expand_in(prepared_family(), None).unwrap().to_string();
    let info = section(&text, "fn prepared_info", "fn forces_prepared");
    assert_eq!(
        info.matches("PreparedInfo {").count(),
        slots.len(),
        "{info}"
    );
    assert!(
        info.contains("Some (\"e[2]\") , params : & [\"a\" , \"d[2]\"]"),
        "{info}"
    );
    let n = slots.len();
    assert!(
        section(&text, "fn forces_prepared", "fn outputs").contains(&format!("& [f64 ; {n}usize]")),
        "forces_prepared reads the {n} values of prepare"
    );
}

#[test]
fn merged_parameters_and_replaced_lets_compare_dimensions_not_strings() {
    let text = |unit: &str, replace_unit: &str| {
        let (u, r) = (
            syn::LitStr::new(unit, proc_macro2::Span::call_site()),
            syn::LitStr::new(replace_unit, proc_macro2::Span::call_site()),
        );
        quote! {
            component pub model Plate {
                params { /** Pressure. */ P: "psi" = 1.0, /** Area. */ A: "in^2" = 1.0, /** Mass. */ m: "lb*s^2/in" = 1.0 (positive), }
                dofs { /** Axial. */ x: translation }
                /// Load.
                let F: "lb" = P * A;
                /// Applied pressure.
                let P_app: "psi" = P;
                eq x { mass m; force F; }
            }
            component pub model Other {
                params { /** Pressure. */ P: #u = 1.0, /** Mass. */ m2: "lb*s^2/in" = 1.0 (positive), }
                dofs { /** Axial. */ y: translation }
                eq y { mass m2; }
            }
            pub model C {
                name = "c";
                include Plate;
                include Other;
                replace let P_app: #r = 2.0 * P;
            }
        }
    };
    assert_eq!(errors(text("lb/in^2", "lb/in^2")), Vec::<String>::new());
    let errs = errors(text("lb", "psi"));
    assert!(
        errs.iter().any(|e| e.contains(
            "parameter `P` has unit \"lb\" (lb) in `Other` but \"psi\" (lb/in^2) in `Plate`"
        )),
        "{errs:?}"
    );
    let errs = errors(text("psi", "lb*in"));
    assert!(
        errs.iter().any(|e| e.contains(
            "the replacement has unit \"lb*in\" (lb*in), `P_app` has unit \"psi\" (lb/in^2)"
        )),
        "{errs:?}"
    );
}

/// The shipped hydraulics component (models/src/hydraulics.rs) included by a host with one
/// translation DOF and no rotation: the yaw ports and the housing are on `ground`.
fn hydraulic_host(overrides: TokenStream) -> TokenStream {
    let hyd = model_tokens("hydraulics.rs");
    quote! {
        #hyd
        /// A plate on a spring, pushed by the pistons.
        pub model Host {
            name = "host";
            include Hydraulics #overrides;
            params {
                /// Plate mass.
                m: "lb*s^2/in" = 0.1 (positive),
                /// Plate stiffness.
                k: "lb/in" = 1.0e6 (positive),
            }
            dofs { /// Plate axial.
                x: translation }
            eq x { mass m; spring k; }
            connect x_p = x, phi_p = ground, x_h = ground, phi_h = ground;
        }
    }
}

#[test]
fn hydraulics_constant_ranges_are_checked_at_the_override() {
    // N_p = 2 is the smallest ring: it compiles
    let ok = expand_in(hydraulic_host(quote! { (N_p = 2) }), None);
    assert!(ok.is_ok(), "{:?}", ok.err().map(|e| e.to_string()));
    // N_p = 1 is one error, at the override, with the range; none inside hydraulics.rs
    let e = errors(hydraulic_host(quote! { (N_p = 1) }));
    assert_eq!(e.len(), 1, "{e:?}");
    assert!(e[0].contains("`N_p = 1` is outside the range"), "{e:?}");
    assert!(e[0].contains("N_p >= 2"), "{e:?}");
    // N_w is fixed by the five weights of Zielke's sum
    let e = errors(hydraulic_host(quote! { (N_w = 4) }));
    assert_eq!(e.len(), 1, "{e:?}");
    assert!(e[0].contains("N_w == 5"), "{e:?}");
}

/// Nested composition in the flattened tree: a name two instance levels deep (`a.fore.x`), a
/// component's spring to a port on `ground` (a spring to ground), and an exported composite
/// (its macro carries the texts of the components it uses).
#[test]
fn nested_instances_ground_springs_and_exported_composites() {
    let ts = quote! {
        component pub model Leaf {
            ports { /** Base. */ x_b: translation }
            params {
                /// Mass.
                m: "lb*s^2/in" = 1.0 (positive),
                /// Stiffness.
                k: "lb/in" = 10.0 (positive),
            }
            dofs { /** Body. */ x: translation }
            eq x { mass m; spring k to x_b; }
        }
        component pub model Branch {
            ports { /** Base. */ x_r: translation }
            instance fore = Leaf;
            instance aft = Leaf;
            connect fore.x_b = x_r, aft.x_b = ground;
        }
        pub model Tree {
            name = "tree";
            export tree_component;
            instance a = Branch;
            params { /** Root mass. */ m_r: "lb*s^2/in" = 2.0 (positive) }
            dofs { /** Root. */ r: translation }
            eq r { mass m_r; }
            connect a.x_r = r;
            /// The fore leaf's deflection.
            let d: "in" = a.fore.x - r;
        }
    };
    let input: ast::Input = syn::parse2(ts.clone()).unwrap();
    let cx = Ctxt::new();
    let flat = crate::compose::flatten(&input, &cx).unwrap();
    let m = check::lower(&flat, &cx).unwrap();
    cx.check().unwrap();
    let dofs: Vec<String> = flat
        .dofs
        .iter()
        .map(|d| ast::public_name(&d.name.to_string()))
        .collect();
    assert_eq!(dofs, ["a.fore.x", "a.aft.x", "r"]);
    assert_eq!(m.n2(), 3);
    let lets: Vec<String> = flat
        .lets
        .iter()
        .map(|l| {
            format!(
                "{} = {}",
                ast::public_name(&l.name.to_string()),
                l.expr.text()
            )
        })
        .collect();
    assert_eq!(lets, ["d = a.fore.x - r"]);
    // the fore leaf's spring couples it to the root, the aft leaf's (on a grounded port) goes
    // to ground
    let eqs: Vec<String> = flat
        .eqs
        .iter()
        .map(|e| {
            let lines: Vec<String> = e
                .lines
                .iter()
                .map(|l| match l {
                    ast::EqLine::Spring(_, x, to) => format!(
                        "spring {} to {}",
                        x.text(),
                        to.as_ref()
                            .map_or("ground".into(), |t| ast::public_name(&t.to_string()))
                    ),
                    ast::EqLine::Mass(_, x) => format!("mass {}", x.text()),
                    _ => "other".into(),
                })
                .collect();
            format!(
                "{}: {}",
                ast::public_name(&e.name.to_string()),
                lines.join("; ")
            )
        })
        .collect();
    assert_eq!(
        eqs,
        [
            "a.fore.x: mass m; spring k to r",
            "a.aft.x: mass m; spring k to ground",
            "r: mass m_r"
        ]
    );
    // the exported composite's macro carries Leaf and Branch before Tree
    let out = expand_in(ts, None).unwrap().to_string();
    let mac = &out[out
        .find("macro_rules ! tree_component")
        .expect("macro emitted")..];
    let (leaf, branch, tree) = (
        mac.find("model Leaf").unwrap(),
        mac.find("model Branch").unwrap(),
        mac.find("model Tree").unwrap(),
    );
    assert!(leaf < branch && branch < tree);
}
