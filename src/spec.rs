//! Parsing of the command-line value syntaxes:
//!
//! * grid axes `NAME=START:STOP:COUNT` (`--x`, `--y`, `--param`): COUNT ≥ 1 linearly spaced
//!   values from START to STOP inclusive; COUNT = 1 means START only;
//! * continuation intervals `NAME=START:STOP` (`continue --param`, `boundary --x`/`--y`);
//! * parameter overrides `name=value` (`--set`, `--perturb`);
//! * the state file of `simulate --from-state`: a JSON object `{"name": value, ...}`.
//!
//! Errors quote the flag and the offending text and say what was expected, e.g.
//! ``--x `P_net=100:3000`: expected NAME=START:STOP:COUNT, got 2 fields after `=` ``.

use std::fmt;

use squeal_analysis::ser::number_text;
use squeal_analysis::Axis;
use squeal_runtime::AxisDefault;

/// A malformed command-line value. Its `Display` is the complete one-line message.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct SpecError {
    /// The flag the value was given to, e.g. `"--x"`.
    pub flag: String,
    /// The offending text exactly as given.
    pub text: String,
    /// What was expected instead.
    pub expected: String,
}

impl fmt::Display for SpecError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{} `{}`: {}", self.flag, self.text, self.expected)
    }
}

impl std::error::Error for SpecError {}

fn err(flag: &str, text: &str, expected: impl Into<String>) -> SpecError {
    SpecError {
        flag: flag.to_string(),
        text: text.to_string(),
        expected: expected.into(),
    }
}

/// One swept axis: `count` linearly spaced values of parameter `name` from `start` to `stop`.
#[derive(Debug, Clone, PartialEq)]
pub struct RangeSpec {
    pub name: String,
    pub start: f64,
    pub stop: f64,
    pub count: usize,
}

impl RangeSpec {
    /// The axis of the analyses: `count` values from `start` to `stop`.
    pub fn to_axis(&self) -> Axis {
        Axis::linspace(self.name.clone(), self.start, self.stop, self.count)
    }

    /// The range of an axis a model declares.
    pub fn from_default(d: &AxisDefault) -> RangeSpec {
        RangeSpec {
            name: d.name.to_string(),
            start: d.start,
            stop: d.stop,
            count: d.count,
        }
    }

    /// JSON description used in output stamps: `{"name", "start", "stop", "count"}`.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::json!({
            "name": self.name,
            "start": self.start,
            "stop": self.stop,
            "count": self.count,
        })
    }
}

impl fmt::Display for RangeSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}={}:{}:{}",
            self.name,
            number_text(self.start),
            number_text(self.stop),
            self.count
        )
    }
}

/// One `--set name=value` override.
#[derive(Debug, Clone, PartialEq)]
pub struct Assignment {
    pub name: String,
    pub value: f64,
}

/// Whether `s` is an identifier: a letter or `_`, then letters, digits and `_`.
fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// A parameter name as `squeal params` lists them: identifiers joined by `.` (a per-instance
/// parameter `fore.d_e`), each optionally indexed `[N]` (`K_sp[2]`). Whether the model has it is
/// checked later, with "did you mean".
fn is_parameter_name(name: &str) -> bool {
    name.split('.').all(|seg| match seg.split_once('[') {
        None => is_identifier(seg),
        Some((id, idx)) => {
            is_identifier(id)
                && idx
                    .strip_suffix(']')
                    .is_some_and(|n| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()))
        }
    })
}

fn check_name(flag: &str, text: &str, name: &str) -> Result<(), SpecError> {
    if is_parameter_name(name) {
        Ok(())
    } else if name.is_empty() {
        Err(err(flag, text, "missing parameter NAME before `=`"))
    } else {
        Err(err(
            flag,
            text,
            format!(
                "parameter NAME `{name}` must be a parameter name (letters, digits, `_`; `.` \
                 between an instance and its parameter, e.g. `fore.d_e`)"
            ),
        ))
    }
}

fn parse_number(flag: &str, text: &str, what: &str, s: &str) -> Result<f64, SpecError> {
    let t = s.trim();
    match t.parse::<f64>() {
        // `1e-400` parses as 0: refused like in parameter files, not silently changed
        Ok(v) if v.is_finite() => match squeal_runtime::params::check_float_literal(t, v) {
            Ok(()) => Ok(v),
            Err(problem) => Err(err(flag, text, format!("{what} `{t}` {problem}"))),
        },
        Ok(_) => Err(err(
            flag,
            text,
            format!("{what} `{t}` must be a finite number"),
        )),
        Err(_) => Err(err(flag, text, format!("{what} `{t}` is not a number"))),
    }
}

fn split_name<'a>(
    flag: &str,
    text: &'a str,
    expected: &str,
) -> Result<(&'a str, &'a str), SpecError> {
    let (name, rest) = text
        .split_once('=')
        .ok_or_else(|| err(flag, text, format!("expected {expected} (no `=` found)")))?;
    let name = name.trim();
    check_name(flag, text, name)?;
    Ok((name, rest))
}

/// Parse `NAME=START:STOP:COUNT` given to `flag` (used in messages).
pub fn parse_range(flag: &str, text: &str) -> Result<RangeSpec, SpecError> {
    const EXPECTED: &str = "NAME=START:STOP:COUNT";
    let (name, rest) = split_name(flag, text, EXPECTED)?;
    let fields: Vec<&str> = rest.split(':').collect();
    if fields.len() != 3 {
        return Err(err(
            flag,
            text,
            format!(
                "expected {EXPECTED}, got {} field{} after `=`",
                fields.len(),
                if fields.len() == 1 { "" } else { "s" }
            ),
        ));
    }
    let start = parse_number(flag, text, "START", fields[0])?;
    let stop = parse_number(flag, text, "STOP", fields[1])?;
    let c = fields[2].trim();
    let count: usize = c
        .parse()
        .map_err(|_| err(flag, text, format!("COUNT `{c}` must be an integer ≥ 1")))?;
    if count == 0 {
        return Err(err(flag, text, "COUNT must be an integer ≥ 1, got 0"));
    }
    Ok(RangeSpec {
        name: name.to_string(),
        start,
        stop,
        count,
    })
}

/// One continuation interval: parameter `name` from `start` to `stop`.
#[derive(Debug, Clone, PartialEq)]
pub struct IntervalSpec {
    pub name: String,
    pub start: f64,
    pub stop: f64,
}

impl IntervalSpec {
    /// The interval of the analyses.
    pub fn to_range(&self) -> squeal_analysis::ParamRange {
        squeal_analysis::ParamRange::new(self.name.clone(), self.start, self.stop)
    }

    /// The interval of an axis a model declares (its ends).
    pub fn from_default(d: &AxisDefault) -> IntervalSpec {
        IntervalSpec {
            name: d.name.to_string(),
            start: d.start,
            stop: d.stop,
        }
    }

    /// JSON description used in output stamps: `{"name", "start", "stop"}`.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::json!({ "name": self.name, "start": self.start, "stop": self.stop })
    }
}

impl fmt::Display for IntervalSpec {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}={}:{}",
            self.name,
            number_text(self.start),
            number_text(self.stop)
        )
    }
}

/// Parse `NAME=START:STOP` given to `flag` (used in messages); START and STOP must differ.
pub fn parse_interval(flag: &str, text: &str) -> Result<IntervalSpec, SpecError> {
    const EXPECTED: &str = "NAME=START:STOP";
    let (name, rest) = split_name(flag, text, EXPECTED)?;
    let fields: Vec<&str> = rest.split(':').collect();
    if fields.len() != 2 {
        return Err(err(
            flag,
            text,
            format!(
                "expected {EXPECTED}, got {} field{} after `=`",
                fields.len(),
                if fields.len() == 1 { "" } else { "s" }
            ),
        ));
    }
    let start = parse_number(flag, text, "START", fields[0])?;
    let stop = parse_number(flag, text, "STOP", fields[1])?;
    if start == stop {
        return Err(err(flag, text, "START and STOP must differ"));
    }
    Ok(IntervalSpec {
        name: name.to_string(),
        start,
        stop,
    })
}

/// Parse `name=value` given to `flag` (used in messages).
pub fn parse_assignment(flag: &str, text: &str) -> Result<Assignment, SpecError> {
    let (name, rest) = split_name(flag, text, "name=value")?;
    if rest.trim().is_empty() {
        return Err(err(flag, text, "expected name=value, the value is missing"));
    }
    let value = parse_number(flag, text, "value", rest)?;
    Ok(Assignment {
        name: name.to_string(),
        value,
    })
}

/// Parse the text of a `--from-state` file (`origin` names it in messages): a JSON object of
/// state components `{"name": value, ...}`, sorted by name. The message of an error is one line.
pub fn parse_state(origin: &str, text: &str) -> Result<Vec<(String, f64)>, String> {
    let v: serde_json::Value = serde_json::from_str(text).map_err(|e| {
        format!(
            "{origin}: invalid JSON at line {}, column {}: {e}",
            e.line(),
            e.column()
        )
    })?;
    let serde_json::Value::Object(map) = v else {
        return Err(format!(
            "{origin}: expected a JSON object {{\"name\": value, ...}}"
        ));
    };
    let mut values = Vec::new();
    for (k, x) in map {
        let x = x
            .as_f64()
            .ok_or_else(|| format!("{origin}: `{k}` is {x}, expected a number"))?;
        values.push((k, x));
    }
    Ok(values)
}

/// Parse every `--set` value, in order (later ones win when applied in order).
pub fn parse_assignments(flag: &str, texts: &[String]) -> Result<Vec<Assignment>, SpecError> {
    texts.iter().map(|t| parse_assignment(flag, t)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_ranges() {
        let r = parse_range("--x", "P_net=100:3000:30").unwrap();
        assert_eq!(r.name, "P_net");
        assert_eq!((r.start, r.stop, r.count), (100.0, 3000.0, 30));
        let v = r.to_axis().values;
        assert_eq!(v.len(), 30);
        assert_eq!(v[0], 100.0);
        assert_eq!(v[29], 3000.0);
        assert!((v[1] - 200.0).abs() < 1e-12);
        let r = parse_range("--y", " mu_brk = 0.1 : 7e-1 : 7 ").unwrap();
        assert_eq!(r.name, "mu_brk");
        for (a, b) in r
            .to_axis()
            .values
            .iter()
            .zip([0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7])
        {
            assert!((a - b).abs() < 1e-15, "{a} vs {b}");
        }
    }

    #[test]
    fn count_one_is_start_only_and_descending_ranges_work() {
        assert_eq!(
            parse_range("--param", "K3=5:9:1").unwrap().to_axis().values,
            vec![5.0]
        );
        assert_eq!(
            parse_range("--param", "a=3:1:3").unwrap().to_axis().values,
            vec![3.0, 2.0, 1.0]
        );
    }

    #[test]
    fn range_errors_quote_text_and_expectation() {
        let e = parse_range("--x", "P_net=100:3000").unwrap_err();
        assert_eq!(
            e.to_string(),
            "--x `P_net=100:3000`: expected NAME=START:STOP:COUNT, got 2 fields after `=`"
        );
        let e = parse_range("--x", "100:3000:5").unwrap_err();
        assert!(e.to_string().contains("no `=` found"), "{e}");
        let e = parse_range("--x", "P=1:2:0").unwrap_err();
        assert!(
            e.to_string().contains("COUNT must be an integer ≥ 1"),
            "{e}"
        );
        let e = parse_range("--x", "P=1:2:2.5").unwrap_err();
        assert!(e.to_string().contains("COUNT `2.5`"), "{e}");
        let e = parse_range("--x", "P=1:inf:3").unwrap_err();
        assert!(e.to_string().contains("STOP `inf` must be a finite"), "{e}");
        let e = parse_range("--x", "P=abc:2:3").unwrap_err();
        assert!(e.to_string().contains("START `abc` is not a number"), "{e}");
        let e = parse_range("--x", "=1:2:3").unwrap_err();
        assert!(e.to_string().contains("missing parameter NAME"), "{e}");
        let e = parse_range("--x", "1P=1:2:3").unwrap_err();
        assert!(e.to_string().contains("must be a parameter name"), "{e}");
        for ok in ["aft.d_e=1:2:3", "K_sp[2]=1:2:3", "fore.face[3].F_n=1:2:3"] {
            assert!(parse_range("--x", ok).is_ok(), "{ok}");
        }
        for bad in [
            "K_sp[]=1:2:3",
            "K_sp[a]=1:2:3",
            "K_sp[2=1:2:3",
            "a..b=1:2:3",
            ".a=1:2:3",
        ] {
            assert!(parse_range("--x", bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn parses_intervals() {
        let r = parse_interval("--param", "P_net=100:3000").unwrap();
        assert_eq!((r.name.as_str(), r.start, r.stop), ("P_net", 100.0, 3000.0));
        assert_eq!(r.to_string(), "P_net=100:3000");
        let r = parse_interval("--x", " mu_brk = 0.7 : 1e-1 ").unwrap();
        assert_eq!((r.start, r.stop), (0.7, 0.1));
        let e = parse_interval("--param", "P_net=100:3000:5").unwrap_err();
        assert_eq!(
            e.to_string(),
            "--param `P_net=100:3000:5`: expected NAME=START:STOP, got 3 fields after `=`"
        );
        let e = parse_interval("--param", "P_net=1:1").unwrap_err();
        assert!(e.to_string().contains("must differ"), "{e}");
        let e = parse_interval("--param", "P_net=a:1").unwrap_err();
        assert!(e.to_string().contains("START `a` is not a number"), "{e}");
        assert!(parse_interval("--param", "100:3000").is_err());
        assert_eq!(
            parse_interval("--x", "aft.d_e=5:8").unwrap().name,
            "aft.d_e"
        );
    }

    #[test]
    fn parses_assignments() {
        let a = parse_assignment("--set", "K3=9.5e5").unwrap();
        assert_eq!(
            a,
            Assignment {
                name: "K3".into(),
                value: 9.5e5
            }
        );
        assert!(parse_assignment("--set", "K3")
            .unwrap_err()
            .to_string()
            .contains("expected name=value"));
        assert!(parse_assignment("--set", "K3=")
            .unwrap_err()
            .to_string()
            .contains("value is missing"));
        assert_eq!(
            parse_assignment("--set", "K3=x").unwrap_err().to_string(),
            "--set `K3=x`: value `x` is not a number"
        );
        assert!(parse_assignment("--set", "K3=NaN").is_err());
        let all = parse_assignments("--set", &["a=1".into(), "a=2".into()]).unwrap();
        assert_eq!(all.len(), 2);
    }

    #[test]
    fn instance_and_indexed_names_are_names() {
        // issue 9: `--set fore.d_e=7.5` was "must be an identifier" though `params` lists it
        assert_eq!(
            parse_assignment("--set", "fore.d_e=7.5").unwrap().name,
            "fore.d_e"
        );
        assert_eq!(
            parse_range("--x", "fore.d_e=5:8:3").unwrap().name,
            "fore.d_e"
        );
        assert_eq!(
            parse_assignment("--set", "K_sp[2]=1").unwrap().name,
            "K_sp[2]"
        );
        for bad in [
            "fore.=1", ".d_e=1", "a..b=1", "K[]=1", "K[x]=1", "K[2=1", "1a.b=1",
        ] {
            let e = parse_assignment("--set", bad).unwrap_err().to_string();
            assert!(e.contains("must be a parameter name"), "{bad}: {e}");
        }
    }

    #[test]
    fn underflowing_and_overflowing_literals_are_refused() {
        // issue 9: `P_net = 1e-400` became 0 without a word; the same on the command line
        let e = parse_assignment("--set", "P_net=1e-400")
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("--set `P_net=1e-400`") && e.contains("1e-400"),
            "{e}"
        );
        let e = parse_range("--x", "P_net=1e-400:1:3")
            .unwrap_err()
            .to_string();
        assert!(e.contains("START `1e-400`"), "{e}");
        assert!(parse_assignment("--set", "P_net=1e308").is_ok());
        assert!(parse_assignment("--set", "P_net=0").is_ok());
        assert!(parse_assignment("--set", "P_net=0e-400").is_ok());
    }

    #[test]
    fn state_files_are_objects_of_numbers() {
        let v = parse_state("f", r#"{"x_s": 1e-3, "v_s": -2}"#).unwrap();
        assert_eq!(v, [("v_s".to_string(), -2.0), ("x_s".to_string(), 1e-3)]);
        let e = parse_state("f", "[1, 2]").unwrap_err();
        assert!(e.contains("expected a JSON object"), "{e}");
        let e = parse_state("f", r#"{"x_s": "1"}"#).unwrap_err();
        assert!(e.contains("`x_s` is \"1\", expected a number"), "{e}");
        let e = parse_state("f", "{\n\"x_s\": 1e400}").unwrap_err();
        assert!(
            e.starts_with("f: invalid JSON at line 2") && !e.contains('\n'),
            "{e}"
        );
    }
}
