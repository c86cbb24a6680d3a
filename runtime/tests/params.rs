//! Parameter files: flattening, errors with file:line, base files, --set, to_toml round trip.

mod common;

use common::{ChainParams, TwoRootParams};
use squeal_runtime::params::{
    apply_set, load_toml, load_toml_file, to_toml, validated, ParamError, MAX_BASE_DEPTH,
};
use squeal_runtime::ParamSet as _;
use std::path::PathBuf;

fn tmpdir(tag: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!(
        "squeal-runtime-params-{tag}-{}",
        std::process::id()
    ));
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
    // Inline tables are tables too.
    let p: ChainParams = load_toml("s = { k = 7.0 }\n", "x.toml").unwrap();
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
    assert!(matches!(e, ParamError::Io { .. }), "{e:?}");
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
    use squeal_runtime::params::{apply_toml_text, instance_prefixes, set_value};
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
