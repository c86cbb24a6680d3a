//! Resolving a model's parameter set: the model's embedded defaults, then an optional parameter
//! file, then overrides `name = value` in order, then the model's constraints. The runtime's
//! loader ([`squeal_runtime::params`]) reads the files (regular files of bounded size only): one
//! level of tables is flattened, a top-level `base = "other.toml"` is followed, unknown keys are
//! rejected with the file and line. With a [`Catalog`] of every model's instance names (the
//! model registry has one), a table named after an instance of another model is rejected as
//! "a file for that model".

use std::path::Path;

use squeal_runtime::params::Catalog;
use squeal_runtime::{Model, ParamSet};

use crate::error::{fold_lines, Error, Message, Ref, Result};
use crate::msg;
use crate::ser::number_text;
use crate::suggest::did_you_mean;

/// Origin named in messages about a model's embedded default file.
pub fn embedded_origin(model: &str) -> String {
    format!("embedded defaults of model `{model}`")
}

/// The model's baseline parameter set: its embedded default file (`Model::default_toml`) on top
/// of the model text's defaults, not yet validated.
pub fn baseline<M: Model>() -> Result<M::Params> {
    let origin = embedded_origin(M::NAME);
    baseline_from::<M::Params>(M::default_toml().map(|t| (t, origin.as_str())))
}

/// `P::default()` with the TOML text `(text, origin)` applied on top, when given.
pub fn baseline_from<P: ParamSet>(default_toml: Option<(&str, &str)>) -> Result<P> {
    let mut p = P::default();
    if let Some((text, origin)) = default_toml {
        squeal_runtime::params::apply_toml_text(&mut p, text, origin, None)
            .map_err(|e| Error::input(fold_lines(&e.to_string())))?;
    }
    Ok(p)
}

/// Apply the parameter file at `path` on top of `p` (not validated). Errors name the file and
/// line.
pub fn apply_file<P: ParamSet>(p: &mut P, path: &Path, catalog: &Catalog) -> Result<()> {
    let text = squeal_runtime::params::read_text_file(path, "parameter file").map_err(|e| {
        Error::input(msg![
            Ref::Params,
            format!(" `{}`: {}", path.display(), e.reason())
        ])
    })?;
    let dir = match path.parent() {
        Some(d) if d.as_os_str().is_empty() => Path::new("."),
        Some(d) => d,
        None => Path::new("."),
    };
    let origin = path.display().to_string();
    squeal_runtime::params::apply_toml_text_in(p, &text, &origin, Some(dir), catalog).map_err(|e| {
        Error::input(msg![
            Ref::Params,
            format!(": {}", fold_lines(&e.to_string()))
        ])
    })
}

/// The hint after "no parameter `name`": the closest names, or where the list is.
pub fn unknown_parameter_hint<P: ParamSet>(name: &str) -> Message {
    let names: Vec<&str> = P::info().iter().map(|i| i.name).collect();
    match did_you_mean(name, &names) {
        Some(s) => msg![s],
        None => msg![" (", Ref::ParamList, " lists them)"],
    }
}

/// Set parameter `name` (a parameter, or the plain name of a per-instance parameter of a
/// composite, which sets every instance's copy) to `value`. `Err` names `input` when the model
/// has no such parameter.
pub fn set_param<P: ParamSet>(p: &mut P, name: &str, value: f64, input: Message) -> Result<()> {
    if squeal_runtime::params::set_value(p, name, value) > 0 {
        Ok(())
    } else {
        Err(Error::input(
            input
                .then(msg![format!(": the model has no parameter `{name}`")])
                .then(unknown_parameter_hint::<P>(name)),
        ))
    }
}

/// Apply overrides `(name, value)` in order (later ones win).
pub fn apply_overrides<P: ParamSet>(p: &mut P, sets: &[(String, f64)]) -> Result<()> {
    for (name, value) in sets {
        set_param(
            p,
            name,
            *value,
            msg![Ref::Set, format!(" `{name}={}`", number_text(*value))],
        )?;
    }
    Ok(())
}

/// Check that `name` is a parameter of `P` (or the plain name of a per-instance one); the error
/// names `input` (e.g. a map axis) and suggests close names.
pub fn check_name<P: ParamSet>(name: &str, input: Ref) -> Result<()> {
    let mut probe = P::default();
    set_param(&mut probe, name, 0.0, msg![input])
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

/// [`baseline_from`] → optional file (read with `catalog`) → overrides → [`validate`].
pub fn resolve_from<P: ParamSet>(
    default_toml: Option<(&str, &str)>,
    file: Option<&Path>,
    sets: &[(String, f64)],
    catalog: &Catalog,
) -> Result<P> {
    let mut p = baseline_from::<P>(default_toml)?;
    if let Some(path) = file {
        apply_file(&mut p, path, catalog)?;
    }
    apply_overrides(&mut p, sets)?;
    validate(&p)?;
    Ok(p)
}

/// The parameter set of model `M`: embedded defaults → optional file → overrides → validation
/// (no catalog of other models: [`resolve_in`]).
pub fn resolve<M: Model>(file: Option<&Path>, sets: &[(String, f64)]) -> Result<M::Params> {
    resolve_in::<M>(file, sets, &Catalog::EMPTY)
}

/// [`resolve`], the file read with `catalog` (every model's instance names).
pub fn resolve_in<M: Model>(
    file: Option<&Path>,
    sets: &[(String, f64)],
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
        resolve_from(default_toml, file, sets, &Catalog::EMPTY)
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
}
