//! Parameter files: flattening, errors with file:line, base files, --set, to_toml round trip.

use squeal_input::params::{
    apply_set, apply_toml_file, apply_toml_text_in, check_float_literal, load_toml, load_toml_file,
    read_text_file, to_toml, validated, Catalog, FileError, LiteralRange, ParamError,
    MAX_BASE_DEPTH, MAX_FILE_BYTES,
};
use squeal_runtime::ParamSet as _;
use squeal_testkit::models::{ChainParams, TwoRootParams};
use std::path::PathBuf;

fn tmpdir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("squeal-input-params-{tag}-{}", std::process::id()));
    std::fs::create_dir_all(&d).unwrap();
    d
}

#[test]
fn tables_are_flattened_and_integers_accepted() {
    let text = "# comment\nm = 2\n[springs]\nk = 3.5e5  # lb/in\n[other]\nc = 1.5\n";
    let p: ChainParams = load_toml(text, "chain.toml").unwrap();
    assert_eq!(p.m, 2.0);
    assert_eq!(p.k, 3.5e5);
    assert_eq!(p.c, 1.5);
    assert_eq!(
        p.f0,
        ChainParams::default().f0,
        "untouched key keeps its default"
    );
    // Dotted keys are tables too.
    let p: ChainParams = load_toml("s.k = 7.0\n", "x.toml").unwrap();
    assert_eq!(p.k, 7.0);
}

#[test]
fn unknown_key_names_key_file_line_and_suggests() {
    let text = "m = 1.0\n[springs]\nkk = 3.0\n";
    let e = load_toml::<ChainParams>(text, "chain.toml").unwrap_err();
    match &e {
        ParamError::UnknownKey {
            key,
            origin,
            line,
            suggestion,
        } => {
            assert_eq!(key, "kk");
            assert_eq!(origin, "chain.toml");
            assert_eq!(*line, 3);
            assert!(suggestion.contains("`k`"), "{suggestion}");
        }
        other => panic!("{other:?}"),
    }
    let msg = e.to_string();
    assert!(
        msg.starts_with("chain.toml:3:") && msg.contains("kk"),
        "{msg}"
    );
    assert!(!msg.contains('\n'));
    // Far from everything: no suggestion.
    let e = load_toml::<ChainParams>("zzzzzzzz = 1\n", "f.toml").unwrap_err();
    assert!(!e.to_string().contains("did you mean"), "{e}");
}

#[test]
fn duplicates_non_numbers_nesting_and_syntax_are_errors() {
    let e = load_toml::<ChainParams>("[a]\nk = 1.0\n[b]\nk = 2.0\n", "d.toml").unwrap_err();
    assert!(
        matches!(e, ParamError::DuplicateKey { ref key, line: 4, first_line: 2, .. } if key == "k"),
        "{e:?}"
    );
    let e = load_toml::<ChainParams>("[a]\nk = \"stiff\"\n", "s.toml").unwrap_err();
    assert!(matches!(e, ParamError::NotANumber { line: 2, .. }), "{e:?}");
    assert!(
        e.to_string().contains("`k` must be a number, found string"),
        "{e}"
    );
    let e = load_toml::<ChainParams>("k = true\n", "s.toml").unwrap_err();
    assert!(matches!(e, ParamError::NotANumber { line: 1, .. }), "{e:?}");
    let e = load_toml::<ChainParams>("k = nan\n", "s.toml").unwrap_err();
    assert!(matches!(e, ParamError::NonFinite { line: 1, .. }), "{e:?}");
    let e = load_toml::<ChainParams>("[a]\n[a.b]\nk = 1\n", "n.toml").unwrap_err();
    assert!(matches!(e, ParamError::NestedTable { .. }), "{e:?}");
    let e = load_toml::<ChainParams>("m = 1.0\nk = = 2\n", "syn.toml").unwrap_err();
    assert!(matches!(e, ParamError::Syntax { line: 2, .. }), "{e:?}");
    assert!(e.to_string().starts_with("syn.toml:2:"), "{e}");
    // base in text without a file.
    let e = load_toml::<ChainParams>("base = \"x.toml\"\n", "t.toml").unwrap_err();
    assert!(matches!(e, ParamError::BadBase { line: 1, .. }), "{e:?}");
}

#[test]
fn validation_runs_after_loading() {
    let e = load_toml::<ChainParams>("m = -1.0\n", "v.toml").unwrap_err();
    match e {
        ParamError::Invalid { origin, violations } => {
            assert_eq!(origin, "v.toml");
            assert!(violations[0].contains('m'));
        }
        other => panic!("{other:?}"),
    }
    // Model check clause.
    let e = load_toml::<TwoRootParams>("kap = 5.0\n", "v.toml").unwrap_err();
    assert!(e.to_string().contains("no operating point"), "{e}");
}

#[test]
fn base_files_load_first_and_are_overridden() {
    let dir = tmpdir("base");
    std::fs::create_dir_all(dir.join("sub")).unwrap();
    std::fs::write(dir.join("root.toml"), "[s]\nk = 10.0\nm = 3.0\n").unwrap();
    std::fs::write(
        dir.join("sub/mid.toml"),
        "base = \"../root.toml\"\nc = 5.0\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("sub/top.toml"),
        "base = \"mid.toml\"\n[x]\nk = 20.0\n",
    )
    .unwrap();
    let p: ChainParams = load_toml_file(dir.join("sub/top.toml")).unwrap();
    assert_eq!((p.k, p.m, p.c), (20.0, 3.0, 5.0));
    // Errors in a base file name the base file.
    std::fs::write(dir.join("bad.toml"), "\n\nbogus = 1\n").unwrap();
    std::fs::write(dir.join("usesbad.toml"), "base = \"bad.toml\"\n").unwrap();
    let e = load_toml_file::<ChainParams>(dir.join("usesbad.toml")).unwrap_err();
    assert!(
        matches!(&e, ParamError::UnknownKey { origin, line: 3, .. } if origin.ends_with("bad.toml")),
        "{e:?}"
    );
    // Cycles are bounded.
    std::fs::write(dir.join("cyc.toml"), "base = \"cyc.toml\"\n").unwrap();
    let e = load_toml_file::<ChainParams>(dir.join("cyc.toml")).unwrap_err();
    assert!(
        matches!(e, ParamError::BaseTooDeep { max, .. } if max == MAX_BASE_DEPTH),
        "{e:?}"
    );
    // Missing file.
    let e = load_toml_file::<ChainParams>(dir.join("nope.toml")).unwrap_err();
    assert!(matches!(e, ParamError::File(FileError::Io { .. })), "{e:?}");
    assert!(
        e.to_string()
            .contains("nope.toml: cannot read parameter file:"),
        "{e}"
    );
    // base must be a string and top level.
    std::fs::write(dir.join("b1.toml"), "base = 3\n").unwrap();
    assert!(matches!(
        load_toml_file::<ChainParams>(dir.join("b1.toml")),
        Err(ParamError::BadBase { .. })
    ));
    std::fs::write(dir.join("b2.toml"), "[t]\nbase = \"root.toml\"\n").unwrap();
    assert!(matches!(
        load_toml_file::<ChainParams>(dir.join("b2.toml")),
        Err(ParamError::BadBase { line: 2, .. })
    ));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn set_overrides_and_errors() {
    let mut p = ChainParams::default();
    apply_set(&mut p, "k=1.5e3").unwrap();
    apply_set(&mut p, " c = 7 ").unwrap();
    assert_eq!((p.k, p.c), (1.5e3, 7.0));
    let e = apply_set(&mut p, "kk=1").unwrap_err();
    assert!(matches!(&e, ParamError::SetUnknown { suggestion, .. } if suggestion.contains("`k`")));
    assert!(e.to_string().contains("did you mean `k`"), "{e}");
    assert!(matches!(
        apply_set(&mut p, "k"),
        Err(ParamError::SetSyntax { .. })
    ));
    assert!(matches!(
        apply_set(&mut p, "=3"),
        Err(ParamError::SetSyntax { .. })
    ));
    assert!(matches!(
        apply_set(&mut p, "k=abc"),
        Err(ParamError::SetNotANumber { .. })
    ));
    assert!(matches!(
        apply_set(&mut p, "k=inf"),
        Err(ParamError::SetNonFinite { .. })
    ));
    assert!(matches!(
        apply_set(&mut p, "k=NaN"),
        Err(ParamError::SetNonFinite { .. })
    ));
    assert_eq!(p.k, 1.5e3, "failed sets leave the value");
    apply_set(&mut p, "m=-2").unwrap();
    assert!(matches!(
        validated(p, "--set"),
        Err(ParamError::Invalid { .. })
    ));
}

#[test]
fn to_toml_round_trips() {
    let p = TwoRootParams {
        P: 123.456789012345,
        v_eps: 1e-7,
        g: -3.0,
        d: 0.1 + 0.2,
        ..TwoRootParams::default()
    };
    let text = to_toml(&p);
    assert!(text.contains("P = 123.456789012345  # lb"), "{text}");
    let q: TwoRootParams = load_toml(&text, "stamp.toml").unwrap();
    assert_eq!(p, q);
}

/// A parameter set that accepts every name (to read the real parameter files of the models
/// crate without their generated types).
#[derive(Debug, Clone, Default, serde::Serialize, serde::Deserialize)]
struct AnyParams(std::collections::BTreeMap<String, f64>);

impl squeal_runtime::ParamSet for AnyParams {
    fn info() -> &'static [squeal_runtime::ParamInfo] {
        &[]
    }
    fn get(&self, name: &str) -> Option<f64> {
        self.0.get(name).copied()
    }
    fn get_mut(&mut self, name: &str) -> Option<&mut f64> {
        Some(self.0.entry(name.to_string()).or_insert(f64::NAN))
    }
    fn validate(&self) -> Result<(), Vec<String>> {
        Ok(())
    }
}

#[test]
fn the_shipped_parameter_files_load_and_wheel_pair_follows_its_base() {
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../models/params");
    let single: AnyParams = load_toml_file(dir.join("single_wheel.toml")).unwrap();
    assert_eq!(single.get("K_lug"), Some(5.0e6));
    assert_eq!(single.get("R_o"), Some(9.5));
    assert!(single.0.len() > 40, "{} keys", single.0.len());
    let pair: AnyParams = load_toml_file(dir.join("wheel_pair.toml")).unwrap();
    assert_eq!(
        pair.get("K_lug"),
        Some(8.0e5),
        "overridden by wheel_pair.toml"
    );
    assert_eq!(pair.get("R_o"), Some(9.5), "inherited from the base file");
    assert!(!pair.0.contains_key("base"));
    let nd: AnyParams = load_toml_file(dir.join("negative_damping.toml")).unwrap();
    assert_eq!(nd.get("N"), Some(4.0), "integer value");
    // Each says which model it is for.
    for model in ["single_wheel", "wheel_pair", "negative_damping"] {
        let text = read_text_file(&dir.join(format!("{model}.toml")), "parameter file").unwrap();
        let line = format!("model = \"{model}\"");
        assert!(
            text.lines().any(|l| l.starts_with(&line)),
            "{model}.toml lacks `{line}`"
        );
    }
}

/// A composite parameter set as the DSL generates for `instance a = …; instance b = …; own d;`:
/// one shared `k`, per-instance `a.d` and `b.d`.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
struct PairParams {
    k: f64,
    a_d: f64,
    b_d: f64,
}

impl Default for PairParams {
    fn default() -> Self {
        PairParams {
            k: 1.0,
            a_d: 8.0,
            b_d: 8.0,
        }
    }
}

const PAIR_INFO: &[squeal_runtime::ParamInfo] = &[
    squeal_runtime::ParamInfo {
        name: "k",
        unit: "lb/in",
        doc: "shared stiffness",
        default: 1.0,
        constraint: squeal_runtime::Constraint::Positive,
    },
    squeal_runtime::ParamInfo {
        name: "a.d",
        unit: "in",
        doc: "a: offset",
        default: 8.0,
        constraint: squeal_runtime::Constraint::Finite,
    },
    squeal_runtime::ParamInfo {
        name: "b.d",
        unit: "in",
        doc: "b: offset",
        default: 8.0,
        constraint: squeal_runtime::Constraint::Finite,
    },
];

impl squeal_runtime::ParamSet for PairParams {
    const MODEL: &'static str = "pair";
    fn instances() -> &'static [&'static str] {
        &["a", "b"]
    }
    fn info() -> &'static [squeal_runtime::ParamInfo] {
        PAIR_INFO
    }
    fn get(&self, name: &str) -> Option<f64> {
        match name {
            "k" => Some(self.k),
            "a.d" => Some(self.a_d),
            "b.d" => Some(self.b_d),
            _ => None,
        }
    }
    fn get_mut(&mut self, name: &str) -> Option<&mut f64> {
        match name {
            "k" => Some(&mut self.k),
            "a.d" => Some(&mut self.a_d),
            "b.d" => Some(&mut self.b_d),
            _ => None,
        }
    }
    fn validate(&self) -> Result<(), Vec<String>> {
        Ok(())
    }
}

#[test]
fn instance_tables_and_shared_defaults_of_per_instance_parameters() {
    use squeal_input::params::{apply_toml_text, instance_prefixes, set_value};
    assert_eq!(instance_prefixes::<PairParams>(), ["a", "b"]);
    // the instance table wins over the shared value, whatever their order in the file
    let p: PairParams =
        load_toml("[b]\nd = 7.0\n[geometry]\nd = 9.0\nk = 2.0\n", "p.toml").unwrap();
    assert_eq!((p.k, p.a_d, p.b_d), (2.0, 9.0, 7.0));
    // dotted keys are the same as a table
    let p: PairParams = load_toml("a.d = 6.5\n", "p.toml").unwrap();
    assert_eq!((p.a_d, p.b_d), (6.5, 8.0));
    // a base's instance values are overridden by a shared value of the file naming it
    let dir = tmpdir("pair");
    std::fs::write(dir.join("base.toml"), "[a]\nd = 1.0\n").unwrap();
    std::fs::write(dir.join("top.toml"), "base = \"base.toml\"\nd = 3.0\n").unwrap();
    let p: PairParams = load_toml_file(dir.join("top.toml")).unwrap();
    assert_eq!((p.a_d, p.b_d), (3.0, 3.0));
    // errors: a shared parameter in an instance table, an unknown one, a duplicate
    let e = load_toml::<PairParams>("[a]\nk = 2.0\n", "p.toml").unwrap_err();
    assert!(
        matches!(&e, ParamError::NotPerInstance { key, instance, line: 2, reason, .. }
            if key == "k" && instance == "a" && reason.ends_with("per-instance parameters: d")),
        "{e:?}"
    );
    assert!(e.to_string().contains("shared by all instances"), "{e}");
    let e = load_toml::<PairParams>("[b]\nzz = 2.0\n", "p.toml").unwrap_err();
    assert!(e.to_string().contains("no parameter `zz`"), "{e}");
    // TOML itself forbids `a.d` twice (dotted key and table)
    let e = load_toml::<PairParams>("a.d = 1.0\n[a]\nd = 2.0\n", "p.toml").unwrap_err();
    assert!(matches!(e, ParamError::Syntax { .. }), "{e:?}");
    let e = load_toml::<PairParams>("[x]\nd = 1.0\n[y]\nd = 2.0\n", "p.toml").unwrap_err();
    assert!(matches!(e, ParamError::DuplicateKey { .. }), "{e:?}");
    let e = load_toml::<PairParams>("[c]\nd = 2.0\n[x]\nq = 1\n", "p.toml").unwrap_err();
    assert!(
        matches!(&e, ParamError::UnknownKey { key, line: 4, .. } if key == "q"),
        "plain table `[c]` is flattened (d = shared), q unknown: {e:?}"
    );
    // --set: shared name sets both copies, a qualified one a single copy
    let mut p = PairParams::default();
    apply_set(&mut p, "d=5").unwrap();
    assert_eq!((p.a_d, p.b_d), (5.0, 5.0));
    apply_set(&mut p, "b.d=4").unwrap();
    assert_eq!((p.a_d, p.b_d), (5.0, 4.0));
    assert!(matches!(
        apply_set(&mut p, "c.d=4"),
        Err(ParamError::SetUnknown { .. })
    ));
    assert_eq!(set_value(&mut p, "k", 3.0), 1);
    assert_eq!(set_value(&mut p, "d", 2.0), 2);
    assert_eq!(set_value(&mut p, "nope", 2.0), 0);
    // the stamp (flat, `a.d = …` dotted keys) reads back
    let q: PairParams = load_toml(&to_toml(&p), "stamp.toml").unwrap();
    assert_eq!(p, q);
    let mut r = PairParams::default();
    apply_toml_text(&mut r, "[a]\nd = 0.5\n", "t", None).unwrap();
    assert_eq!(r.a_d, 0.5);
}

// ---------------------------------------------------------------------------------------------
// Regressions found by a hostile-input probe (each failed on the loader before the fix).
// ---------------------------------------------------------------------------------------------

/// `P_net = {v = 1}` set `v` and left `P_net` at its default: inline tables are rejected, and a
/// table named after a parameter says how to write the value.
#[test]
fn inline_tables_and_tables_named_after_a_parameter_are_rejected() {
    let e = load_toml::<ChainParams>("m = 1.0\nk = { v = 1 }\n", "i.toml").unwrap_err();
    assert!(
        matches!(&e, ParamError::ParameterAsTable { key, line: 2, example, .. }
            if key == "k" && example == "1"),
        "{e:?}"
    );
    assert_eq!(
        e.to_string(),
        "i.toml:2: `k` is a parameter, not a table: write `k = 1`"
    );
    for text in ["[k]\nv = 2.5\n", "k.v = 2.5\n", "[s]\nk = { v = 2.5 }\n"] {
        let e = load_toml::<ChainParams>(text, "i.toml").unwrap_err();
        assert!(
            matches!(&e, ParamError::ParameterAsTable { key, example, .. }
                if key == "k" && example == "2.5"),
            "{text:?}: {e:?}"
        );
    }
    let e = load_toml::<ChainParams>("[k]\nv = 1\nw = 2\n", "i.toml").unwrap_err();
    assert!(e.to_string().ends_with("write `k = VALUE`"), "{e}");
    // An inline table under any other name is not a parameter group either.
    for text in ["s = { k = 7.0 }\n", "[s]\nt = { k = 7.0 }\n"] {
        let e = load_toml::<ChainParams>(text, "i.toml").unwrap_err();
        assert!(
            matches!(e, ParamError::InlineTable { .. }),
            "{text:?}: {e:?}"
        );
        assert!(e.to_string().contains("is an inline table"), "{e}");
    }
    // For a composite, the shared name of per-instance parameters is a parameter too; an
    // instance table is not.
    let e = load_toml::<PairParams>("[d]\nx = 1.0\n", "p.toml").unwrap_err();
    assert!(matches!(e, ParamError::ParameterAsTable { .. }), "{e:?}");
    let e = load_toml::<PairParams>("a = { d = 1.0 }\n", "p.toml").unwrap_err();
    assert!(matches!(e, ParamError::InlineTable { .. }), "{e:?}");
    assert_eq!(
        load_toml::<PairParams>("[a]\nd = 1.0\n", "p.toml")
            .unwrap()
            .a_d,
        1.0
    );
}

/// `P_net = 1e-400` became 0 without a word: literals that overflow or underflow are rejected
/// (file, line, key, literal).
#[test]
fn literals_that_overflow_or_underflow_are_rejected() {
    for (lit, problem) in [
        ("1e-400", LiteralRange::Underflow),
        ("-2.5e-330", LiteralRange::Underflow),
        ("1e-310", LiteralRange::Underflow),
    ] {
        let text = format!("m = 2.0\n[springs]\nk = {lit}\n");
        let e = load_toml::<ChainParams>(&text, "r.toml").unwrap_err();
        assert!(
            matches!(&e, ParamError::OutOfRange { key, line: 3, literal, problem: p, .. }
                if key == "k" && literal == lit && *p == problem),
            "{lit}: {e:?}"
        );
        let msg = e.to_string();
        assert!(
            msg.starts_with(&format!("r.toml:3: parameter `k` = {lit} ")),
            "{msg}"
        );
        let mut p = ChainParams::default();
        let e = apply_set(&mut p, &format!("k={lit}")).unwrap_err();
        assert!(
            matches!(&e, ParamError::SetOutOfRange { problem: p, .. } if *p == problem),
            "{lit}: {e:?}"
        );
        assert_eq!(
            p.k,
            ChainParams::default().k,
            "a rejected --set leaves the value"
        );
    }
    // The TOML parser refuses some float literals beyond f64 itself (a syntax error whose
    // message quotes the line, so it names the key) and parses others to ±inf (caught here).
    for lit in ["1e400", "-1_0e308"] {
        let text = format!("m = 2.0\n[springs]\nk = {lit}  # big\n");
        let e = load_toml::<ChainParams>(&text, "r.toml").unwrap_err();
        match &e {
            ParamError::Syntax { line: 3, .. } => assert!(
                e.to_string().ends_with(&format!("(in `k = {lit}  # big`)")),
                "{e}"
            ),
            ParamError::OutOfRange {
                key,
                line: 3,
                problem: LiteralRange::Overflow,
                ..
            } => assert_eq!(key, "k"),
            other => panic!("{lit}: {other:?}"),
        }
        let mut p = ChainParams::default();
        let e = apply_set(&mut p, &format!("k={lit}")).unwrap_err();
        assert!(
            matches!(
                &e,
                ParamError::SetOutOfRange {
                    problem: LiteralRange::Overflow,
                    ..
                }
            ) || matches!(&e, ParamError::SetNotANumber { .. }),
            "{lit}: {e:?}"
        );
    }
    let mut p = ChainParams::default();
    let e = apply_set(&mut p, "k=1e400").unwrap_err();
    assert!(
        matches!(
            &e,
            ParamError::SetOutOfRange {
                problem: LiteralRange::Overflow,
                ..
            }
        ),
        "{e:?}"
    );
    assert!(e.to_string().contains("overflows a 64-bit float"), "{e}");
    // Exact zeros, tiny normal numbers and `inf`/`nan` literals are not range problems (the
    // latter are rejected as non-finite).
    for ok in ["0.0", "-0.0", "0e-400", "0.000e5", "2.3e-308", "1.7e308"] {
        let p: ChainParams = load_toml(&format!("f0 = {ok}\n"), "r.toml").unwrap();
        assert_eq!(p.f0, ok.parse::<f64>().unwrap(), "{ok}");
    }
    let e = load_toml::<ChainParams>("k = inf\n", "r.toml").unwrap_err();
    assert!(matches!(e, ParamError::NonFinite { .. }), "{e:?}");
    assert_eq!(check_float_literal("inf", f64::INFINITY), Ok(()));
    assert_eq!(check_float_literal("1e-5", 1e-5), Ok(()));
}

/// A missing `base` file did not name the file and line that referenced it.
#[test]
fn an_unreadable_base_names_the_referencing_file_and_line() {
    let dir = tmpdir("basefile");
    std::fs::write(
        dir.join("top.toml"),
        "# top\nbase = \"gone.toml\"\nm = 1.0\n",
    )
    .unwrap();
    let e = load_toml_file::<ChainParams>(dir.join("top.toml")).unwrap_err();
    match &e {
        ParamError::BaseFile {
            origin,
            line,
            source: FileError::Io { path, .. },
        } => {
            assert!(origin.ends_with("top.toml"), "{origin}");
            assert_eq!(*line, 2);
            assert!(path.ends_with("gone.toml"), "{path}");
        }
        other => panic!("{other:?}"),
    }
    let msg = e.to_string();
    assert!(
        msg.contains("top.toml:2: cannot load `base` file: "),
        "{msg}"
    );
    assert!(
        msg.contains("gone.toml: cannot read parameter file"),
        "{msg}"
    );
    assert!(!msg.contains('\n'));
    // `base = "/dev/zero"` is refused before it is read.
    #[cfg(unix)]
    {
        std::fs::write(dir.join("zero.toml"), "base = \"/dev/zero\"\n").unwrap();
        let e = load_toml_file::<ChainParams>(dir.join("zero.toml")).unwrap_err();
        assert!(
            matches!(
                &e,
                ParamError::BaseFile {
                    line: 1,
                    source: FileError::NotRegular { .. },
                    ..
                }
            ),
            "{e:?}"
        );
        assert!(e.to_string().contains("character device"), "{e}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// `--params /dev/zero`, `/dev/urandom` and a directory read until memory ran out (or failed
/// late); a FIFO blocked forever. Non-regular files are refused from their metadata, before
/// they are opened.
#[cfg(unix)]
#[test]
fn non_regular_files_are_refused_before_reading() {
    use std::path::Path;
    let dir = tmpdir("special");
    let fifo = dir.join("fifo.toml");
    let status = std::process::Command::new("mkfifo")
        .arg(&fifo)
        .status()
        .expect("mkfifo runs");
    assert!(status.success());
    for (path, kind) in [
        (Path::new("/dev/zero"), "character device"),
        (Path::new("/dev/urandom"), "character device"),
        (fifo.as_path(), "FIFO (named pipe)"),
        (dir.as_path(), "directory"),
    ] {
        // With a FIFO and no writer, opening it for reading would block this test forever.
        let e = read_text_file(path, "state file").unwrap_err();
        assert!(
            matches!(&e, FileError::NotRegular { kind: k, what, .. } if *k == kind && what == "state file"),
            "{}: {e:?}",
            path.display()
        );
        assert_eq!(
            e.to_string(),
            format!(
                "{}: cannot read state file: it is a {kind}, not a regular file",
                path.display()
            )
        );
        let e = load_toml_file::<ChainParams>(path).unwrap_err();
        assert!(
            matches!(e, ParamError::File(FileError::NotRegular { .. })),
            "{e:?}"
        );
    }
    std::fs::remove_dir_all(&dir).ok();
}

/// Every file read is size-limited ([`MAX_FILE_BYTES`]); the size check uses the metadata, so the
/// (sparse) oversized file is never read.
#[test]
fn files_over_the_size_limit_are_refused() {
    let dir = tmpdir("large");
    let big = dir.join("big.toml");
    let f = std::fs::File::create(&big).unwrap();
    f.set_len(MAX_FILE_BYTES + 1).unwrap();
    drop(f);
    let e = read_text_file(&big, "parameter file").unwrap_err();
    assert!(
        matches!(e, FileError::TooLarge { size, limit, .. } if size == MAX_FILE_BYTES + 1 && limit == MAX_FILE_BYTES),
        "{e:?}"
    );
    assert!(
        e.to_string()
            .ends_with("more than the limit of 16777216 bytes (16 MiB)"),
        "{e}"
    );
    std::fs::write(dir.join("top.toml"), "base = \"big.toml\"\n").unwrap();
    let e = load_toml_file::<ChainParams>(dir.join("top.toml")).unwrap_err();
    assert!(
        matches!(
            e,
            ParamError::BaseFile {
                source: FileError::TooLarge { .. },
                ..
            }
        ),
        "{e:?}"
    );
    // Not UTF-8.
    std::fs::write(dir.join("bin.toml"), b"m = 1\n\xff\xfe").unwrap();
    let e = read_text_file(&dir.join("bin.toml"), "parameter file").unwrap_err();
    assert!(matches!(e, FileError::NotUtf8 { offset: 6, .. }), "{e:?}");
    std::fs::remove_dir_all(&dir).ok();
}

/// A 3 MB file of 200 k lines took more than a minute: the line of every key was found by
/// scanning the text from its start (quadratic). With the line index it parses in about a second
/// in the test profile (toml_edit's own parse is most of it); with the old scan this test ran
/// for minutes (~3·10¹¹ byte comparisons). The duplicate on the last line is found after the
/// line of every other key has been looked up, and its line number is still right.
#[test]
fn a_file_of_200k_lines_parses() {
    let mut text = String::with_capacity(4 << 20);
    for i in 0..100_000 {
        text.push_str(&format!("[table_{i}]\nkey_{i} = {i}.5\n"));
    }
    text.push_str("key_0 = 1\n");
    assert!(text.len() > 3_000_000);
    let e = load_toml::<AnyParams>(&text, "long.toml").unwrap_err();
    assert!(
        matches!(
            e,
            ParamError::DuplicateKey {
                line: 200_001,
                first_line: 2,
                ..
            }
        ),
        "{e:?}"
    );
}

/// `point --model single_wheel --params wheel_pair.toml` was accepted: a file may say which model
/// it is for, and the first `model` key along its `base` chain must name the model loaded.
#[test]
fn a_file_for_another_model_is_rejected() {
    let e = load_toml::<PairParams>(
        "# for the pair?\nmodel = \"single\"\n[a]\nd = 1\n",
        "p.toml",
    )
    .unwrap_err();
    assert!(
        matches!(&e, ParamError::WrongModel { line: 2, found, expected, via_base: false, .. }
            if found == "single" && expected == "pair"),
        "{e:?}"
    );
    assert_eq!(
        e.to_string(),
        "p.toml:2: this file is for model `single`, not `pair`"
    );
    let p: PairParams = load_toml("model = \"pair\"\n[a]\nd = 1\n", "p.toml").unwrap();
    assert_eq!(p.a_d, 1.0);
    // A hand-written set without a model name takes any file.
    let p: AnyParams = load_toml("model = \"anything\"\nk = 2\n", "c.toml").unwrap();
    assert_eq!(p.get("k"), Some(2.0));
    for (text, line) in [("model = 3\n", 1), ("k = 1\n[x]\nmodel = \"pair\"\n", 3)] {
        let e = load_toml::<PairParams>(text, "p.toml").unwrap_err();
        assert!(
            matches!(e, ParamError::BadModel { line: l, .. } if l == line),
            "{text:?}: {e:?}"
        );
    }

    // A file that names its model may build on another model's file (a composite on its
    // component's); a file that names none inherits the model of its base.
    let dir = tmpdir("model");
    std::fs::write(dir.join("single.toml"), "model = \"single\"\nk = 2.0\n").unwrap();
    std::fs::write(
        dir.join("pair.toml"),
        "model = \"pair\"\nbase = \"single.toml\"\n[b]\nd = 3.0\n",
    )
    .unwrap();
    std::fs::write(dir.join("mine.toml"), "base = \"single.toml\"\n").unwrap();
    std::fs::write(
        dir.join("mine_pair.toml"),
        "base = \"pair.toml\"\nd = 4.0\n",
    )
    .unwrap();
    let p: PairParams = load_toml_file(dir.join("pair.toml")).unwrap();
    assert_eq!((p.k, p.a_d, p.b_d), (2.0, 8.0, 3.0));
    let p: PairParams = load_toml_file(dir.join("mine_pair.toml")).unwrap();
    assert_eq!(
        (p.k, p.a_d, p.b_d),
        (2.0, 4.0, 4.0),
        "a file's shared value over its base's"
    );
    let e = load_toml_file::<PairParams>(dir.join("mine.toml")).unwrap_err();
    assert!(
        matches!(&e, ParamError::WrongModel { origin, line: 1, via_base: true, .. }
            if origin.ends_with("single.toml")),
        "{e:?}"
    );
    assert!(
        e.to_string()
            .contains("add `model = \"pair\"` to the file you named"),
        "{e}"
    );
    // The same through apply_toml_file on top of an existing set.
    let mut p = PairParams::default();
    apply_toml_file(&mut p, dir.join("pair.toml"), &Catalog::EMPTY).unwrap();
    assert_eq!(p.b_d, 3.0);
    std::fs::remove_dir_all(&dir).ok();

    // The stamp names the model and reads back.
    let text = to_toml(&PairParams::default());
    assert!(text.starts_with("model = \"pair\"\n"), "{text}");
    assert_eq!(
        load_toml::<PairParams>(&text, "stamp.toml").unwrap(),
        PairParams::default()
    );
}

/// A file written for a composite (instance tables `[a]`, `[b]`) and loaded for a plain model
/// had its instance tables flattened into shared values: with the catalog of models, a table
/// named after another model's instance is rejected.
#[test]
fn another_models_instance_tables_are_rejected() {
    let catalog = Catalog {
        models: &[("chain", &[][..]), ("pair", &["a", "b"][..])],
    };
    // a hand-written set without a model name (generated sets name their model)
    let mut p = AnyParams::default();
    let e = apply_toml_text_in(&mut p, "m = 1.0\n[b]\nk = 1.0\n", "c.toml", None, &catalog)
        .unwrap_err();
    assert!(
        matches!(&e, ParamError::ForeignInstance { table, model, line: 2, .. }
            if table == "b" && model == "pair"),
        "{e:?}"
    );
    assert_eq!(
        e.to_string(),
        "c.toml:2: `[b]` is an instance table of model `pair`, and this model has no instance `b`: is this file for pair?"
    );
    // dotted keys are tables too
    let e = apply_toml_text_in(&mut p, "a.k = 1.0\n", "c.toml", None, &catalog).unwrap_err();
    assert!(matches!(e, ParamError::ForeignInstance { .. }), "{e:?}");
    // the composite itself takes them; other tables stay plain groups
    let mut q = PairParams::default();
    apply_toml_text_in(
        &mut q,
        "[a]\nd = 1.0\n[lug]\nk = 3.0\n",
        "p.toml",
        None,
        &catalog,
    )
    .unwrap();
    assert_eq!((q.a_d, q.k), (1.0, 3.0));
    apply_toml_text_in(&mut p, "[springs]\nk = 5.0\n", "c.toml", None, &catalog).unwrap();
    assert_eq!(p.get("k"), Some(5.0));
}

/// Found by the fuzzer (fuzz/corpus/params_file/syntax.toml): toml_edit's syntax messages may
/// span lines ("invalid string\nexpected `\"`, `'`"), and a quoted key may hold a newline;
/// every error is one line.
#[test]
fn errors_are_one_line_whatever_the_text() {
    for text in [
        "P_net = = 1\n",
        "k = \"abc\n",
        "\"a\\nb\" = 1\n",
        "[s]\n\"x\\ty\" = 2\n",
    ] {
        let e = load_toml::<ChainParams>(text, "f.toml").unwrap_err();
        let msg = e.to_string();
        assert!(
            !msg.contains('\n') && msg.starts_with("f.toml:"),
            "{text:?}: {msg:?}"
        );
    }
    let e = load_toml::<ChainParams>("\"a\\nb\" = 1\n", "f.toml").unwrap_err();
    assert_eq!(
        e.to_string(),
        "f.toml:1: key `a\\nb` contains a control character"
    );
}

#[test]
fn errors_are_send_and_sync() {
    fn check<T: Send + Sync>() {}
    check::<ParamError>();
    check::<squeal_input::Loaded>();
}
