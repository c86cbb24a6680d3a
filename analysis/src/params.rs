//! Resolving a model's parameter set, the one path every front end takes: the model's embedded
//! defaults, then an optional parameter file, then assignments `name = value` in order, then
//! the model's constraints ([`resolve_in`]).
//!
//! Files are read by the input rules of `squeal_input` (regular files of bounded size, one level
//! of tables flattened, `base` chains, keys checked before their values, the more specific key
//! winning whatever the order; docs/conventions.md "Parameter files"). In a composite, the
//! tables a file may use besides its instance tables are the model's grouping tables: the
//! tables of its embedded defaults (which keep those of its defaults file and its bases), so
//! `[aftt]` is an error suggesting `[aft]`. With a [`Catalog`] of every model's instance names
//! (the model registry has one), a table named after an instance of another model is rejected
//! as "a file for that model".
//!
//! Assignments are typed ([`Assignment`]: a name and a [`Value`], a number or a text such as a
//! named value): a front end reads its own syntax into them once (the CLI's `--set NAME=VALUE`,
//! Python's keyword values), and the name is checked before the value.

use std::path::Path;

use squeal_input::params::{apply, schema};
use squeal_input::{echo, load_file, load_text, ParamError, Schema, Target};
use squeal_runtime::{Model, ParamSet};

use crate::error::{fold_lines, Error, Message, Ref, Result};
use crate::msg;
use crate::ser::number_text;
use crate::suggest::did_you_mean;

pub use squeal_input::{Catalog, Value};

/// One parameter assignment `name = value`, as a front end gives it.
#[derive(Debug, Clone, PartialEq)]
pub struct Assignment {
    /// A parameter, a family (every element), or the plain name of per-instance parameters of a
    /// composite (every instance's copy).
    pub name: String,
    pub value: Value,
    /// How messages quote it ([`Assignment::cite`]).
    cite: Option<Message>,
}

impl Assignment {
    /// `name = value`.
    pub fn new(name: impl Into<String>, value: Value) -> Assignment {
        Assignment {
            name: name.into(),
            value,
            cite: None,
        }
    }

    /// `name = x`.
    pub fn number(name: impl Into<String>, x: f64) -> Assignment {
        Assignment::new(name, Value::Number(x))
    }

    /// `name = "text"` (a named value such as `partial`, or a number as text).
    pub fn named(name: impl Into<String>, text: impl Into<String>) -> Assignment {
        Assignment::new(name, Value::Named(text.into()))
    }

    /// The same, quoted as `cite` in messages (the text the user typed: ``--set `P_net = 800` ``).
    pub fn cited(mut self, cite: Message) -> Assignment {
        self.cite = Some(cite);
        self
    }

    /// How messages quote it: as given to [`Assignment::cited`], else ``set `NAME=VALUE` ``
    /// ([`Ref::Set`], the value as [`number_text`] writes a number).
    pub fn cite(&self) -> Message {
        if let Some(c) = &self.cite {
            return c.clone();
        }
        let value = match &self.value {
            Value::Number(x) => number_text(*x),
            Value::Named(t) => t.clone(),
        };
        msg![
            Ref::Set,
            format!(" `{}`", echo(&format!("{}={value}", self.name)))
        ]
    }
}

impl From<(String, f64)> for Assignment {
    fn from((name, x): (String, f64)) -> Assignment {
        Assignment::number(name, x)
    }
}

impl From<&(String, f64)> for Assignment {
    fn from((name, x): &(String, f64)) -> Assignment {
        Assignment::number(name.clone(), *x)
    }
}

/// Origin named in messages about a model's embedded default file.
pub fn embedded_origin(model: &str) -> String {
    format!("embedded defaults of model `{model}`")
}

/// A model's parameter set with the names of the tables its embedded defaults use.
struct Baseline<P> {
    params: P,
    /// The tables of the embedded defaults (the model's grouping tables).
    tables: Vec<String>,
}

fn load_baseline<P: ParamSet>(default_toml: Option<(&str, &str)>) -> Result<Baseline<P>> {
    let mut params = P::default();
    let mut tables = Vec::new();
    if let Some((text, origin)) = default_toml {
        let loaded = load_text(&schema::<P>(), text, origin, None, &Catalog::EMPTY)
            .map_err(|e| Error::input(fold_lines(&e.to_string())))?;
        apply(&mut params, &loaded.settings);
        tables = loaded.tables;
    }
    Ok(Baseline { params, tables })
}

/// The model's baseline parameter set: its embedded default file (`Model::default_toml`) on top
/// of the model text's defaults, not yet validated.
pub fn baseline<M: Model>() -> Result<M::Params> {
    let origin = embedded_origin(M::NAME);
    baseline_from::<M::Params>(M::default_toml().map(|t| (t, origin.as_str())))
}

/// `P::default()` with the TOML text `(text, origin)` applied on top, when given.
pub fn baseline_from<P: ParamSet>(default_toml: Option<(&str, &str)>) -> Result<P> {
    Ok(load_baseline::<P>(default_toml)?.params)
}

/// A parameter file's error as an input error citing [`Ref::Params`].
fn file_error(path: &Path, e: ParamError) -> Error {
    match e {
        ParamError::File(f) => Error::input(msg![
            Ref::Params,
            format!(" `{}`: {}", echo(&path.display().to_string()), f.reason())
        ]),
        e => Error::input(msg![
            Ref::Params,
            format!(": {}", fold_lines(&e.to_string()))
        ]),
    }
}

/// Apply the parameter file at `path` on top of `p` (not validated), read against `schema`.
fn apply_file_in<P: ParamSet>(
    p: &mut P,
    schema: &Schema,
    path: &Path,
    catalog: &Catalog,
) -> Result<()> {
    let loaded = load_file(schema, path, catalog).map_err(|e| file_error(path, e))?;
    apply(p, &loaded.settings);
    Ok(())
}

/// Apply the parameter file at `path` on top of `p` (not validated). Errors name the file and
/// line.
pub fn apply_file<P: ParamSet>(p: &mut P, path: &Path, catalog: &Catalog) -> Result<()> {
    apply_file_in(p, &schema::<P>(), path, catalog)
}

/// The hint after "no parameter `name`": the closest names, or where the list is.
fn unknown_hint(schema: &Schema, name: &str) -> Message {
    match did_you_mean(name, schema.names()) {
        Some(s) => msg![s],
        None => msg![" (", Ref::ParamList, " lists them)"],
    }
}

/// The hint after "no parameter `name`" of `P`: the closest names, or where the list is.
pub fn unknown_parameter_hint<P: ParamSet>(name: &str) -> Message {
    unknown_hint(&schema::<P>(), name)
}

/// What `name` sets in `schema`; `Err` names `input` when it sets nothing.
fn target_of(schema: &Schema, name: &str, input: Message) -> Result<Target> {
    schema.target(name).ok_or_else(|| {
        Error::input(
            input
                .then(msg![format!(
                    ": the model has no parameter `{}`",
                    echo(name)
                )])
                .then(unknown_hint(schema, name)),
        )
    })
}

/// The parameters `name` sets in `P` (a parameter, a family's elements, every instance's copy
/// of a per-instance parameter), in declaration order. `Err` names `input` when it sets none.
pub fn targets<P: ParamSet>(name: &str, input: Message) -> Result<Vec<&'static str>> {
    let t = target_of(&schema::<P>(), name, input)?;
    Ok(names_in::<P>(&t))
}

/// The parameters `name` sets in `P`, in declaration order, as [`targets`]; empty where it sets
/// none (for names already checked).
pub fn targets_or_none<P: ParamSet>(name: &str) -> Vec<&'static str> {
    schema::<P>()
        .target(name)
        .map_or_else(Vec::new, |t| names_in::<P>(&t))
}

fn names_in<P: ParamSet>(t: &Target) -> Vec<&'static str> {
    P::info()
        .iter()
        .map(|i| i.name)
        .filter(|n| t.names().any(|m| m == *n))
        .collect()
}

/// Set parameter `name` (a parameter, a family, or the plain name of a per-instance parameter
/// of a composite, which sets every instance's copy) to `value`. `Err` names `input` when the
/// model has no such parameter.
pub fn set_param<P: ParamSet>(p: &mut P, name: &str, value: f64, input: Message) -> Result<()> {
    if let Some(slot) = p.get_mut(name) {
        *slot = value;
        return Ok(());
    }
    for n in targets::<P>(name, input)? {
        if let Some(slot) = p.get_mut(n) {
            *slot = value;
        }
    }
    Ok(())
}

/// What the assignment `a` sets and to which number: the name checked first ("no parameter
/// …; did you mean …"), then the value for that parameter. Errors quote [`Assignment::cite`].
pub fn resolve_assignment(schema: &Schema, a: &Assignment) -> Result<(Target, f64)> {
    let target = target_of(schema, &a.name, a.cite())?;
    let x = schema
        .value(&a.name, &a.value)
        .map_err(|e| Error::input(a.cite().then(msg![format!(": {e}")])))?;
    Ok((target, x))
}

/// Apply assignments in order (later ones win).
pub fn apply_assignments<P: ParamSet>(p: &mut P, sets: &[Assignment]) -> Result<()> {
    let schema = schema::<P>();
    for a in sets {
        let (target, x) = resolve_assignment(&schema, a)?;
        for n in target.names() {
            if let Some(slot) = p.get_mut(n) {
                *slot = x;
            }
        }
    }
    Ok(())
}

/// Apply numeric overrides `(name, value)` in order (later ones win).
pub fn apply_overrides<P: ParamSet>(p: &mut P, sets: &[(String, f64)]) -> Result<()> {
    let sets: Vec<Assignment> = sets.iter().map(Assignment::from).collect();
    apply_assignments(p, &sets)
}

/// Check that `name` is a parameter of `P` (or a family, or the plain name of a per-instance
/// one); the error names `input` (e.g. a map axis) and suggests close names.
pub fn check_name<P: ParamSet>(name: &str, input: Ref) -> Result<()> {
    targets::<P>(name, msg![input]).map(|_| ())
}

/// The model's constraints ([`ParamSet::validate`], every violation listed) and finiteness.
pub fn validate<P: ParamSet>(p: &P) -> Result<()> {
    if let Err(v) = p.validate() {
        return Err(Error::input(format!(
            "invalid parameters: {}",
            v.join("; ")
        )));
    }
    for info in P::info() {
        if let Some(v) = p.get(info.name) {
            if !v.is_finite() {
                return Err(Error::input(format!(
                    "invalid parameters: `{}` = {v} is not finite",
                    info.name
                )));
            }
        }
    }
    Ok(())
}

/// Defaults text `(text, origin)` → optional file (read with `catalog`, and in a composite
/// with the defaults text's tables as its grouping tables) → assignments → [`validate`].
pub fn resolve_from<P: ParamSet>(
    default_toml: Option<(&str, &str)>,
    file: Option<&Path>,
    sets: &[Assignment],
    catalog: &Catalog,
) -> Result<P> {
    let Baseline { mut params, tables } = load_baseline::<P>(default_toml)?;
    if let Some(path) = file {
        let schema = schema::<P>().with_groups(Some(tables));
        apply_file_in(&mut params, &schema, path, catalog)?;
    }
    apply_assignments(&mut params, sets)?;
    validate(&params)?;
    Ok(params)
}

/// The parameter set of model `M`: embedded defaults → optional file → numeric overrides →
/// validation (no catalog of other models: [`resolve_in`]).
pub fn resolve<M: Model>(file: Option<&Path>, sets: &[(String, f64)]) -> Result<M::Params> {
    let sets: Vec<Assignment> = sets.iter().map(Assignment::from).collect();
    resolve_in::<M>(file, &sets, &Catalog::EMPTY)
}

/// The parameter set of model `M`: embedded defaults → optional file (read with `catalog`, every
/// model's instance names) → assignments → validation. The one path of every front end.
pub fn resolve_in<M: Model>(
    file: Option<&Path>,
    sets: &[Assignment],
    catalog: &Catalog,
) -> Result<M::Params> {
    let origin = embedded_origin(M::NAME);
    resolve_from::<M::Params>(
        M::default_toml().map(|t| (t, origin.as_str())),
        file,
        sets,
        catalog,
    )
}

/// All `(name, value)` pairs in declaration order.
pub fn values<P: ParamSet>(p: &P) -> Vec<(&'static str, f64)> {
    P::info()
        .iter()
        .map(|i| (i.name, p.get(i.name).unwrap_or(f64::NAN)))
        .collect()
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use serde::{Deserialize, Serialize};
    use squeal_runtime::{Constraint, ParamInfo};

    /// A hand-written parameter set standing in for a generated one.
    #[derive(Debug, Clone, Serialize, Deserialize)]
    #[serde(deny_unknown_fields, default)]
    #[allow(non_snake_case)]
    pub struct TestParams {
        pub P_net: f64,
        pub mu_brk: f64,
        pub K3: f64,
    }

    impl Default for TestParams {
        fn default() -> Self {
            TestParams {
                P_net: 300.0,
                mu_brk: 0.4,
                K3: 9.0e5,
            }
        }
    }

    static INFO: [ParamInfo; 3] = [
        ParamInfo {
            name: "P_net",
            unit: "psi",
            doc: "Net brake pressure.",
            default: 300.0,
            constraint: Constraint::NonNegative,
        },
        ParamInfo {
            name: "mu_brk",
            unit: "-",
            doc: "Brake friction coefficient.",
            default: 0.4,
            constraint: Constraint::NonNegative,
        },
        ParamInfo {
            name: "K3",
            unit: "psi/in^3",
            doc: "Cubic contact-stress coefficient.",
            default: 9.0e5,
            constraint: Constraint::Finite,
        },
    ];

    impl ParamSet for TestParams {
        fn info() -> &'static [ParamInfo] {
            &INFO
        }
        fn get(&self, name: &str) -> Option<f64> {
            match name {
                "P_net" => Some(self.P_net),
                "mu_brk" => Some(self.mu_brk),
                "K3" => Some(self.K3),
                _ => None,
            }
        }
        fn get_mut(&mut self, name: &str) -> Option<&mut f64> {
            match name {
                "P_net" => Some(&mut self.P_net),
                "mu_brk" => Some(&mut self.mu_brk),
                "K3" => Some(&mut self.K3),
                _ => None,
            }
        }
        fn validate(&self) -> std::result::Result<(), Vec<String>> {
            let mut v = Vec::new();
            if self.P_net < 0.0 {
                v.push(format!("P_net = {} must be ≥ 0", self.P_net));
            }
            if self.mu_brk < 0.0 {
                v.push(format!("mu_brk = {} must be ≥ 0", self.mu_brk));
            }
            if v.is_empty() {
                Ok(())
            } else {
                Err(v)
            }
        }
    }

    fn res(
        default_toml: Option<(&str, &str)>,
        file: Option<&Path>,
        sets: &[(String, f64)],
    ) -> Result<TestParams> {
        let sets: Vec<Assignment> = sets.iter().map(Assignment::from).collect();
        resolve_from(default_toml, file, &sets, &Catalog::EMPTY)
    }

    fn set(name: &str, value: f64) -> (String, f64) {
        (name.to_string(), value)
    }

    fn flags(r: Ref) -> String {
        match r {
            Ref::ParamList => "`squeal params`".into(),
            r => format!("--{}", r.name()),
        }
    }

    #[test]
    fn defaults_file_then_overrides() {
        let dir = std::env::temp_dir().join(format!("squeal-an-params-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("p.toml");
        std::fs::write(&f, "P_net = 1500.0\n[contact]\nK3 = 1e6\n").unwrap();
        let p: TestParams = res(None, Some(&f), &[set("K3", 2e6), set("K3", 3e6)]).unwrap();
        assert_eq!((p.P_net, p.mu_brk, p.K3), (1500.0, 0.4, 3e6));
        assert_eq!(values(&p)[0], ("P_net", 1500.0));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn errors_name_file_key_and_suggest() {
        let e = res(None, Some(Path::new("/no/such/file.toml")), &[]).unwrap_err();
        assert!(matches!(e, Error::Input(_)));
        assert!(
            e.render(&flags)
                .starts_with("--params `/no/such/file.toml`:"),
            "{e}"
        );
        let e = res(Some(("[contact]\nP_nett = 3\n", "p.toml")), None, &[])
            .unwrap_err()
            .to_string();
        assert!(e.starts_with("p.toml:2:") && e.contains("P_nett"), "{e}");
        assert!(e.contains("did you mean `P_net`"), "{e}");
        let e = res(None, None, &[set("mu_brake", 0.5)]).unwrap_err();
        assert_eq!(
            e.render(&flags),
            "--set `mu_brake=0.5`: the model has no parameter `mu_brake`; did you mean `mu_brk`?"
        );
        let e = res(None, None, &[set("zzzzzz", 0.5)]).unwrap_err();
        assert!(
            e.render(&flags).ends_with("(`squeal params` lists them)"),
            "{e}"
        );
        let e = res(None, None, &[set("P_net", -1.0), set("mu_brk", -2.0)]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "invalid parameters: P_net = -1 must be ≥ 0; mu_brk = -2 must be ≥ 0"
        );
        assert!(check_name::<TestParams>("P_net", Ref::X).is_ok());
        let e = check_name::<TestParams>("p_net", Ref::X).unwrap_err();
        assert_eq!(
            e.to_string(),
            "x: the model has no parameter `p_net`; did you mean `P_net`?"
        );
    }

    #[test]
    fn embedded_defaults_are_the_baseline() {
        let text = "[contact]\nK3 = 5e5\nmu_brk = 0.45\n";
        let origin = embedded_origin("test");
        let p: TestParams = res(Some((text, &origin)), None, &[]).unwrap();
        assert_eq!((p.P_net, p.mu_brk, p.K3), (300.0, 0.45, 5e5));
        let p: TestParams = res(Some((text, &origin)), None, &[set("mu_brk", 0.6)]).unwrap();
        assert_eq!((p.mu_brk, p.K3), (0.6, 5e5));
        let dir = std::env::temp_dir().join(format!("squeal-an-emb-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("p.toml");
        std::fs::write(&f, "P_net = 1500.0\n").unwrap();
        let p: TestParams = res(Some((text, &origin)), Some(&f), &[]).unwrap();
        assert_eq!(
            (p.P_net, p.mu_brk, p.K3),
            (1500.0, 0.45, 5e5),
            "file on top of embedded"
        );
        std::fs::remove_dir_all(&dir).unwrap();
        let e = res(Some(("K9 = 1\n", &origin)), None, &[]).unwrap_err();
        assert!(
            e.to_string().contains("embedded defaults of model `test`"),
            "{e}"
        );
    }

    #[test]
    fn typed_assignments_name_first_then_value() {
        let res =
            |sets: &[Assignment]| resolve_from::<TestParams>(None, None, sets, &Catalog::EMPTY);
        let p = res(&[Assignment::named("P_net", " 1500 ")]).unwrap();
        assert_eq!(p.P_net, 1500.0, "a number as text");
        // the name first: an unknown name with a value that is no number says "no parameter"
        let e = res(&[Assignment::named("contact_mode", "partial")]).unwrap_err();
        assert_eq!(
            e.render(&flags),
            "--set `contact_mode=partial`: the model has no parameter `contact_mode` (`squeal params` lists them)"
        );
        let e = res(&[Assignment::named("K3", "partial")]).unwrap_err();
        assert_eq!(
            e.to_string(),
            "set `K3=partial`: expected a number (`partial` is not a number, and `K3` has no named values)"
        );
        let e = res(&[Assignment::number("mu_brk", f64::INFINITY)]).unwrap_err();
        assert!(e.to_string().contains("must be a finite number"), "{e}");
        // a front end quotes the assignment its own way
        let a = Assignment::named("K3", "x").cited(msg![Ref::Set, ": `K3` = \"x\""]);
        let e = res(&[a]).unwrap_err();
        assert!(
            e.to_string()
                .starts_with("set: `K3` = \"x\": expected a number"),
            "{e}"
        );
        // a 1 MB name gives a short message
        let e = res(&[Assignment::number("k".repeat(1 << 20), 1.0)]).unwrap_err();
        assert!(e.to_string().len() < 300, "{}", e.to_string().len());
    }
}
