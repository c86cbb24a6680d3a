//! The provenance stamp of every result (model, software, the complete parameter set, the
//! grid), and JSON documents carrying it.
//!
//! Every JSON document has the stamp's keys `model`, `software`, `parameters`, `grid` at the
//! top level next to the command's own keys (a key clash is an error); documents are
//! pretty-printed with keys in sorted order.

use serde::Serialize;
use serde_json::{Map, Value};

use crate::error::CliError;

/// The software identification written into every stamp: `"squeal <version>"`.
pub fn software_id() -> String {
    format!("squeal {}", env!("CARGO_PKG_VERSION"))
}

/// Provenance of a result: which model, which software, the complete parameter set used and the
/// grid (or sweep/time-integration settings) — everything needed to reproduce it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Stamp {
    /// Model name as on the command line, e.g. `"single_wheel"`.
    pub model: String,
    /// `"squeal <version>"`.
    pub software: String,
    /// Every parameter of the model with the value used (after `--params` and `--set`).
    /// Serialized as a JSON object (keys sorted).
    pub parameters: Map<String, Value>,
    /// Grid/sweep/integration settings; an empty object where there are none.
    pub grid: Value,
}

impl Stamp {
    /// Stamp for `model` with `parameters` as (name, value) pairs and an empty grid.
    pub fn new<'a>(model: &str, parameters: impl IntoIterator<Item = (&'a str, f64)>) -> Stamp {
        let parameters = parameters
            .into_iter()
            .map(|(k, v)| (k.to_string(), finite_or_null(v)))
            .collect();
        Stamp {
            model: model.to_string(),
            software: software_id(),
            parameters,
            grid: Value::Object(Map::new()),
        }
    }

    /// The same stamp with `grid` set.
    pub fn with_grid(mut self, grid: Value) -> Stamp {
        self.grid = grid;
        self
    }

    /// A JSON document: the stamp's keys plus the keys of `payload` (which must serialize to a
    /// JSON object and must not reuse a stamp key).
    pub fn document<T: Serialize>(&self, payload: &T) -> Result<Value, CliError> {
        let payload = serde_json::to_value(payload)
            .map_err(|e| CliError::output(format!("cannot serialize results: {e}")))?;
        let Value::Object(fields) = payload else {
            return Err(CliError::output(
                "results must serialize to a JSON object".to_string(),
            ));
        };
        let mut doc = match serde_json::to_value(self) {
            Ok(Value::Object(m)) => m,
            _ => unreachable!("Stamp serializes to an object"),
        };
        for (k, v) in fields {
            if doc.contains_key(&k) {
                return Err(CliError::output(format!(
                    "result key `{k}` collides with a stamp key"
                )));
            }
            doc.insert(k, v);
        }
        Ok(Value::Object(doc))
    }
}

/// `v` as a JSON number, or `null` if it is not finite (JSON has no NaN/inf).
pub fn finite_or_null(v: f64) -> Value {
    serde_json::Number::from_f64(v).map_or(Value::Null, Value::Number)
}

/// Pretty JSON text of `doc`, ending in a newline.
pub fn json_text(doc: &Value) -> String {
    let mut s = serde_json::to_string_pretty(doc).expect("serializing a JSON value cannot fail");
    s.push('\n');
    s
}

/// The stamp the tests of the output formats use.
#[cfg(test)]
pub(crate) fn test_stamp() -> Stamp {
    Stamp::new("single_wheel", [("P_net", 300.0), ("mu_brk", 0.4)])
        .with_grid(serde_json::json!({"x": {"name": "P_net"}}))
}

#[cfg(test)]
mod tests {
    use super::test_stamp as stamp;
    use super::*;

    #[test]
    fn json_document_has_stamp_and_payload_keys() {
        #[derive(Serialize)]
        struct P {
            operating_points: Vec<u32>,
            #[serde(serialize_with = "squeal_analysis::ser::ser_f64")]
            x: f64,
        }
        let doc = stamp()
            .document(&P {
                operating_points: vec![1, 2],
                x: f64::NAN,
            })
            .unwrap();
        assert_eq!(doc["model"], "single_wheel");
        assert_eq!(doc["software"], software_id());
        assert_eq!(doc["parameters"]["mu_brk"], 0.4);
        assert_eq!(doc["grid"]["x"]["name"], "P_net");
        assert_eq!(doc["operating_points"][1], 2);
        assert!(doc["x"].is_null());
        #[derive(Serialize)]
        struct Bad {
            model: u8,
        }
        assert!(stamp().document(&Bad { model: 1 }).is_err());
        assert!(stamp().document(&3).is_err());
    }
}
