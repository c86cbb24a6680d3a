//! `squeal params`: a model's parameters as an aligned table or JSON.

use squeal_runtime::{Constraint, ParamInfo};

use crate::stamp::{finite_or_null, software_id};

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
    let defaults: Vec<String> = info
        .iter()
        .map(|i| crate::render::number(i.default))
        .collect();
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
                "default": finite_or_null(i.default),
                "unit": i.unit,
                "constraint": constraint_text(i.constraint),
                "doc": i.doc,
            })
        })
        .collect();
    serde_json::json!({ "model": model, "software": software_id(), "parameters": list })
}

/// A parameter file of every default of the parameters `info` of `model`'s text, for a model
/// without a defaults file (`squeal params MODEL --toml`): `model = "NAME"`, then one
/// `name = value  # unit, doc` line per parameter (values in shortest round-trip form, so the
/// file reproduces every default bit for bit), the per-instance ones of a composite model in
/// their instance's table (`[fore]`; `instances` are the model's instance prefixes).
pub fn params_toml(model: &str, info: &[ParamInfo], instances: &[&str]) -> String {
    let mut s = format!(
        "# The defaults of model `{model}` as its model text declares them (it has no \
         parameter file of its own).\nmodel = \"{model}\"\n"
    );
    let line = |s: &mut String, key: &str, i: &ParamInfo| {
        let doc = i.doc.split_whitespace().collect::<Vec<_>>().join(" ");
        s.push_str(&format!(
            "{} = {}   # {}{}{}\n",
            toml_key(key),
            squeal_analysis::ser::number_text(i.default),
            i.unit,
            if doc.is_empty() { "" } else { ", " },
            doc
        ));
    };
    let instance_of = |name: &str| {
        name.split_once('.')
            .filter(|(inst, _)| instances.contains(inst))
            .map(|(inst, key)| (inst.to_string(), key.to_string()))
    };
    for i in info.iter().filter(|i| instance_of(i.name).is_none()) {
        line(&mut s, i.name, i);
    }
    for inst in instances {
        s.push_str(&format!("\n[{inst}]\n"));
        for i in info {
            if let Some((_, key)) = instance_of(i.name).filter(|(x, _)| x == inst) {
                line(&mut s, &key, i);
            }
        }
    }
    s
}

/// `key` as a TOML key: bare if it may be (letters, digits, `_`, `-`), else quoted (`"K0[1]"`).
fn toml_key(key: &str) -> String {
    let bare = !key.is_empty()
        && key
            .bytes()
            .all(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b'-');
    if bare {
        key.to_string()
    } else {
        format!("\"{}\"", key.replace('\\', "\\\\").replace('"', "\\\""))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn listing() {
        use squeal_runtime::{Model, ParamSet};
        let info = <squeal_models::NegativeDamping as Model>::Params::info();
        let t = params_table("negative_damping", info);
        assert!(
            t.starts_with("parameters of negative_damping (12):\n"),
            "{t}"
        );
        // I_theta: "lb*in*s^2" = 15.5 (positive)
        let row = t.lines().nth(2).unwrap();
        assert!(
            row.starts_with("I_theta") && row.contains("lb*in*s^2") && row.contains("> 0"),
            "{row}"
        );
        let j = params_json("negative_damping", info);
        assert_eq!(j["parameters"][0]["default"], 15.5);
        assert_eq!(j["parameters"][1]["constraint"], "≥ 0");
        assert_eq!(j["parameters"].as_array().unwrap().len(), 12);
    }

    squeal_model_dsl::model! {
        /// an oscillator without a defaults file
        pub model Bare {
            name = "bare";
            params {
                /// mass
                m: "lb*s^2/in" = 0.2 (positive),
                /// spring, large enough for the exponent form
                k: "lb/in" = 8.0e300 (positive),
                /// damper
                c: "lb*s/in" = 0.1 (nonneg),
                /// lag time constant
                tau: "s" = 0.01 (positive),
            }
            dofs { q: translation }
            states { z: "in" }
            eq q { mass m; spring k; damper c; }
            eq z { rate (q - z) / tau; }
        }
    }

    /// `params --toml` of a model without a defaults file: the generated file names every
    /// parameter and reproduces every default exactly when loaded (over a set where all of them
    /// differ), for a fixture model and, as generated, for every registered one.
    #[test]
    fn generated_parameter_files_reproduce_the_defaults() {
        use squeal_runtime::{Model, ParamSet};
        fn round_trip<P: ParamSet>(model: &str) {
            let instances = squeal_input::params::instance_prefixes::<P>();
            let text = params_toml(model, P::info(), &instances);
            let mut p = P::default();
            for i in P::info() {
                *p.get_mut(i.name).unwrap() = 2.0 * i.default + 1.0;
            }
            squeal_input::params::apply_toml_text(&mut p, &text, "generated", None)
                .unwrap_or_else(|e| panic!("{model}: {e}\n{text}"));
            for i in P::info() {
                assert_eq!(
                    p.get(i.name).unwrap().to_bits(),
                    i.default.to_bits(),
                    "{model}: {}\n{text}",
                    i.name
                );
            }
        }
        assert!(Bare::default_toml().is_none());
        round_trip::<<Bare as Model>::Params>("bare");
        for (name, _) in squeal_registry::MODELS {
            registered_round_trip(name);
        }
        let info = <Bare as Model>::Params::info();
        let instances = squeal_input::params::instance_prefixes::<<Bare as Model>::Params>();
        let t = params_toml("bare", info, &instances);
        assert!(t.contains("model = \"bare\"\n"), "{t}");
        assert!(t.contains("\ntau = 0.01   # s, lag time constant\n"), "{t}");
        assert!(t.contains("\nk = 8e300   # lb/in"), "{t}");
        // and `squeal params --toml` prints it
        assert_eq!(
            crate::commands::params::toml_listing("bare", Bare::default_toml(), info, &instances),
            t
        );
        assert_eq!(toml_key("K0[1]"), "\"K0[1]\"");
    }

    /// The generated file of registered model `name`: every parameter in it, in its instance's
    /// table, with its default's bits, and loaded on top of the embedded defaults (through the
    /// registry, as `--params`) it gives the model text's defaults.
    fn registered_round_trip(name: &str) {
        let model = squeal_registry::open(name, None, &[]).unwrap().unwrap();
        let (info, instances) = (model.param_info(), model.instances());
        let text = params_toml(name, info, &instances);
        let table: toml::Table = text
            .parse()
            .unwrap_or_else(|e| panic!("{name}: {e}\n{text}"));
        for i in info {
            let (t, key) = match i.name.split_once('.') {
                Some((inst, key)) if instances.contains(&inst) => {
                    (table[inst].as_table().unwrap(), key)
                }
                _ => (&table, i.name),
            };
            let v = match &t[key] {
                toml::Value::Float(x) => *x,
                toml::Value::Integer(k) => *k as f64,
                v => panic!("{name}: {}: {v}", i.name),
            };
            assert_eq!(
                v.to_bits(),
                i.default.to_bits(),
                "{name}: {}\n{text}",
                i.name
            );
        }
        let path = std::env::temp_dir().join(format!(
            "squeal-params-toml-{}-{name}.toml",
            std::process::id()
        ));
        std::fs::write(&path, &text).unwrap();
        let loaded = squeal_registry::open(name, Some(&path), &[]).unwrap();
        std::fs::remove_file(&path).unwrap();
        let loaded = loaded.unwrap_or_else(|e| panic!("{name}: {e}\n{text}"));
        for (i, (n, v)) in info.iter().zip(loaded.parameter_values()) {
            assert_eq!(
                (n, v.to_bits()),
                (i.name, i.default.to_bits()),
                "{name}\n{text}"
            );
        }
    }
}
