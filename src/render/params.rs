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
                "default": finite_or_null(i.default),
                "unit": i.unit,
                "constraint": constraint_text(i.constraint),
                "doc": i.doc,
            })
        })
        .collect();
    serde_json::json!({ "model": model, "software": software_id(), "parameters": list })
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
}
