//! Resolving a model's parameter set from defaults, `--params FILE.toml` and `--set name=value`,
//! generic over the runtime's [`ParamSet`] trait (implemented by every generated model).
//!
//! Order: the model's defaults, then the file (keys it omits keep their defaults; unknown keys
//! are rejected by the generated struct's deserializer), then each `--set` in order. Finally the
//! model's constraints are checked ([`ParamSet::validate`]); all violations are reported.

use std::path::Path;

use squeal_runtime::{Constraint, ParamInfo, ParamSet};

use crate::error::CliError;
use crate::spec::Assignment;

/// Read a parameter file on top of the model defaults, with the runtime's loader
/// ([`squeal_runtime::params`]): one level of tables (`[geometry]`, …) is flattened, a top-level
/// `base = "other.toml"` is followed, unknown keys are rejected. Not validated here (that
/// happens after `--set`, in [`resolve`]). Errors name the file and line (input error, exit 2).
pub fn load_params_file<P: ParamSet>(path: &Path) -> Result<P, CliError> {
    load_params_file_over(P::default(), path)
}

/// As [`load_params_file`] but on top of `base` (e.g. the model's embedded default file).
pub fn load_params_file_over<P: ParamSet>(base: P, path: &Path) -> Result<P, CliError> {
    let text = squeal_runtime::params::read_text_file(path, "parameter file")
        .map_err(|e| CliError::input(format!("--params `{}`: {}", path.display(), e.reason())))?;
    let mut p = base;
    let dir = path.parent().map(|d| {
        if d.as_os_str().is_empty() {
            Path::new(".")
        } else {
            d
        }
    });
    let catalog = squeal_models::instance_catalog();
    let catalog = squeal_runtime::params::Catalog { models: &catalog };
    squeal_runtime::params::apply_toml_text_in(
        &mut p,
        &text,
        &path.display().to_string(),
        dir,
        &catalog,
    )
    .map_err(|e| CliError::input(format!("--params: {e}")))?;
    Ok(p)
}

/// Parse parameter TOML text (from `origin`, for messages) on top of the model defaults.
pub fn parse_params_toml<P: ParamSet>(text: &str, origin: &str) -> Result<P, String> {
    let mut p = P::default();
    squeal_runtime::params::apply_toml_text(&mut p, text, origin, None)
        .map_err(|e| crate::error::fold_lines(&e.to_string()))?;
    Ok(p)
}

/// Apply `--set` overrides in order. An unknown name is an input error that suggests the
/// closest parameter names.
pub fn apply_overrides<P: ParamSet>(params: &mut P, sets: &[Assignment]) -> Result<(), CliError> {
    for a in sets {
        // `set_value` also sets every instance's copy of a per-instance parameter of a
        // composed model (`d_e` sets `fore.d_e` and `aft.d_e`).
        match squeal_runtime::params::set_value(params, &a.name, a.value) {
            n if n > 0 => {}
            _ => {
                let names: Vec<&str> = P::info().iter().map(|i| i.name).collect();
                return Err(CliError::input(format!(
                    "--set `{}={}`: the model has no parameter `{}`{}",
                    a.name,
                    a.value,
                    a.name,
                    suggestion(&a.name, &names)
                )));
            }
        }
    }
    Ok(())
}

/// Check that `name` is a parameter of `P` (for `--x`, `--y`, `--param`); `flag` for messages.
pub fn check_param_name<P: ParamSet>(flag: &str, name: &str) -> Result<(), CliError> {
    let known = P::info()
        .iter()
        .any(|i| i.name == name || i.name.split_once('.').is_some_and(|(_, rest)| rest == name));
    if known {
        Ok(())
    } else {
        let names: Vec<&str> = P::info().iter().map(|i| i.name).collect();
        Err(CliError::input(format!(
            "{flag}: the model has no parameter `{name}`{}",
            suggestion(name, &names)
        )))
    }
}

/// `P::default()` → optional file → overrides → validation (for parameter sets without an
/// embedded default file; models use [`resolve_with_defaults`]).
pub fn resolve<P: ParamSet>(file: Option<&Path>, sets: &[Assignment]) -> Result<P, CliError> {
    resolve_with_defaults(None, file, sets)
}

/// Origin named in messages about a model's embedded default file.
pub fn embedded_origin(model: &str) -> String {
    format!("embedded defaults of model `{model}`")
}

/// The baseline parameter set: the model's embedded default file `(text, origin)` (from
/// `Model::default_toml()`, loaded by the runtime's TOML loader on top of `P::default()`) when
/// there is one, else `P::default()`. Not validated here.
pub fn baseline<P: ParamSet>(default_toml: Option<(&str, &str)>) -> Result<P, CliError> {
    let mut p = P::default();
    if let Some((text, origin)) = default_toml {
        squeal_runtime::params::apply_toml_text(&mut p, text, origin, None)
            .map_err(|e| CliError::input(crate::error::fold_lines(&e.to_string())))?;
    }
    Ok(p)
}

/// Baseline ([`baseline`]) → optional `--params` file → `--set` overrides in order →
/// validation.
pub fn resolve_with_defaults<P: ParamSet>(
    default_toml: Option<(&str, &str)>,
    file: Option<&Path>,
    sets: &[Assignment],
) -> Result<P, CliError> {
    let base = baseline::<P>(default_toml)?;
    let mut p = match file {
        Some(path) => load_params_file_over::<P>(base, path)?,
        None => base,
    };
    apply_overrides(&mut p, sets)?;
    validate(&p)?;
    Ok(p)
}

/// Run the model's constraint checks; every violation is listed in one message.
pub fn validate<P: ParamSet>(p: &P) -> Result<(), CliError> {
    if let Err(v) = p.validate() {
        return Err(CliError::input(format!(
            "invalid parameters: {}",
            v.join("; ")
        )));
    }
    for info in P::info() {
        if let Some(v) = p.get(info.name) {
            if !v.is_finite() {
                return Err(CliError::input(format!(
                    "invalid parameters: `{}` = {v} is not finite",
                    info.name
                )));
            }
        }
    }
    Ok(())
}

/// All (name, value) pairs in declaration order, for the output stamp.
pub fn values<P: ParamSet>(p: &P) -> Vec<(&'static str, f64)> {
    P::info()
        .iter()
        .map(|i| (i.name, p.get(i.name).unwrap_or(f64::NAN)))
        .collect()
}

/// `"; did you mean `a` or `b`?"` for names within a small edit distance, else `""`.
pub fn suggestion(name: &str, candidates: &[&str]) -> String {
    let lname = name.to_ascii_lowercase();
    let mut scored: Vec<(usize, &str)> = candidates
        .iter()
        .map(|c| (edit_distance(&lname, &c.to_ascii_lowercase()), *c))
        .filter(|(d, c)| *d <= 2.max(c.len() / 3))
        .collect();
    scored.sort();
    let best: Vec<String> = scored
        .iter()
        .take(3)
        .map(|(_, c)| format!("`{c}`"))
        .collect();
    match best.len() {
        0 => " (`squeal params` lists them)".to_string(),
        1 => format!("; did you mean {}?", best[0]),
        _ => format!("; did you mean one of {}?", best.join(", ")),
    }
}

fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.iter().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            cur[j + 1] = (prev[j] + usize::from(ca != cb))
                .min(prev[j + 1] + 1)
                .min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

/// Text of a constraint for listings.
pub fn constraint_text(c: Constraint) -> &'static str {
    match c {
        Constraint::Finite => "finite",
        Constraint::Positive => "> 0",
        Constraint::NonNegative => "≥ 0",
    }
}

/// The `squeal params` table: name, default, unit, constraint, description; aligned columns.
pub fn params_table(model: &str, info: &[ParamInfo]) -> String {
    let w_name = info.iter().map(|i| i.name.len()).max().unwrap_or(4).max(4);
    let defaults: Vec<String> = info.iter().map(|i| format!("{}", i.default)).collect();
    let w_def = defaults.iter().map(|d| d.len()).max().unwrap_or(7).max(7);
    let w_unit = info
        .iter()
        .map(|i| i.unit.chars().count())
        .max()
        .unwrap_or(4)
        .max(4);
    let mut s = format!("parameters of {model} ({}):\n", info.len());
    s.push_str(&format!(
        "{:<w_name$}  {:>w_def$}  {:<w_unit$}  {:<6}  {}\n",
        "name", "default", "unit", "range", "description"
    ));
    for (i, d) in info.iter().zip(&defaults) {
        s.push_str(&format!(
            "{:<w_name$}  {:>w_def$}  {:<w_unit$}  {:<6}  {}\n",
            i.name,
            d,
            i.unit,
            constraint_text(i.constraint),
            i.doc
        ));
    }
    s
}

/// The `squeal params --json` document body: `{"model", "parameters": [{name, default, unit,
/// constraint, doc}]}`.
pub fn params_json(model: &str, info: &[ParamInfo]) -> serde_json::Value {
    let list: Vec<serde_json::Value> = info
        .iter()
        .map(|i| {
            serde_json::json!({
                "name": i.name,
                "default": crate::output::finite_or_null(i.default),
                "unit": i.unit,
                "constraint": constraint_text(i.constraint),
                "doc": i.doc,
            })
        })
        .collect();
    serde_json::json!({ "model": model, "software": crate::output::software_id(), "parameters": list })
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;
    use serde::{Deserialize, Serialize};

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
        fn validate(&self) -> Result<(), Vec<String>> {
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

    fn set(name: &str, value: f64) -> Assignment {
        Assignment {
            name: name.into(),
            value,
        }
    }

    #[test]
    fn defaults_file_then_overrides() {
        let dir = std::env::temp_dir().join(format!("squeal-params-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("p.toml");
        std::fs::write(&f, "P_net = 1500.0\n[contact]\nK3 = 1e6\n").unwrap();
        let p: TestParams = resolve(Some(&f), &[set("K3", 2e6), set("K3", 3e6)]).unwrap();
        assert_eq!((p.P_net, p.mu_brk, p.K3), (1500.0, 0.4, 3e6));
        assert_eq!(values(&p)[0], ("P_net", 1500.0));
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn errors_name_file_key_and_suggest() {
        let e = resolve::<TestParams>(Some(Path::new("/no/such/file.toml")), &[]).unwrap_err();
        assert_eq!(e.exit_code(), 2);
        assert!(
            e.message.starts_with("--params `/no/such/file.toml`:"),
            "{e}"
        );
        let e = parse_params_toml::<TestParams>("[contact]\nP_nett = 3\n", "p.toml").unwrap_err();
        assert!(e.starts_with("p.toml:2:") && e.contains("P_nett"), "{e}");
        assert!(e.contains("did you mean `P_net`"), "{e}");
        let p: TestParams = parse_params_toml("[contact]\nP_net = 7\n", "p.toml").unwrap();
        assert_eq!((p.P_net, p.mu_brk), (7.0, 0.4));
        let e = resolve::<TestParams>(None, &[set("mu_brake", 0.5)]).unwrap_err();
        assert_eq!(
            e.message,
            "--set `mu_brake=0.5`: the model has no parameter `mu_brake`; did you mean `mu_brk`?"
        );
        let e = resolve::<TestParams>(None, &[set("zzzzzz", 0.5)]).unwrap_err();
        assert!(e.message.ends_with("(`squeal params` lists them)"), "{e}");
        let e =
            resolve::<TestParams>(None, &[set("P_net", -1.0), set("mu_brk", -2.0)]).unwrap_err();
        assert_eq!(
            e.message,
            "invalid parameters: P_net = -1 must be ≥ 0; mu_brk = -2 must be ≥ 0"
        );
        assert!(check_param_name::<TestParams>("--x", "P_net").is_ok());
        let e = check_param_name::<TestParams>("--x", "p_net").unwrap_err();
        assert!(e.message.contains("did you mean `P_net`"), "{e}");
    }

    #[test]
    fn embedded_defaults_are_the_baseline() {
        let text = "[contact]\nK3 = 5e5\nmu_brk = 0.45\n";
        let origin = embedded_origin("test");
        let p: TestParams = resolve_with_defaults(Some((text, &origin)), None, &[]).unwrap();
        assert_eq!((p.P_net, p.mu_brk, p.K3), (300.0, 0.45, 5e5));
        let p: TestParams =
            resolve_with_defaults(Some((text, &origin)), None, &[set("mu_brk", 0.6)]).unwrap();
        assert_eq!((p.mu_brk, p.K3), (0.6, 5e5));
        let dir = std::env::temp_dir().join(format!("squeal-params-emb-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let f = dir.join("p.toml");
        std::fs::write(&f, "P_net = 1500.0\n").unwrap();
        let p: TestParams = resolve_with_defaults(Some((text, &origin)), Some(&f), &[]).unwrap();
        assert_eq!(
            (p.P_net, p.mu_brk, p.K3),
            (1500.0, 0.45, 5e5),
            "file on top of embedded"
        );
        std::fs::remove_dir_all(&dir).unwrap();
        let e = resolve_with_defaults::<TestParams>(Some(("K9 = 1\n", &origin)), None, &[])
            .unwrap_err();
        assert!(
            e.message.contains("embedded defaults of model `test`"),
            "{e}"
        );
    }

    #[test]
    fn listing() {
        let t = params_table("test", &INFO);
        assert!(t.contains("P_net"));
        assert!(t.lines().nth(2).unwrap().contains("psi"));
        assert!(t.contains("Cubic contact-stress coefficient."));
        let j = params_json("test", &INFO);
        assert_eq!(j["parameters"][2]["unit"], "psi/in^3");
        assert_eq!(j["parameters"][0]["constraint"], "≥ 0");
    }
}
