//! Parsing of the command-line value syntaxes, once, into the analyses' types:
//!
//! * grid axes `NAME=START:STOP:COUNT` (`--x`, `--y`, `--param`, `--ensemble`) into a
//!   [`Linspace`]: COUNT ≥ 1 linearly spaced values from START to STOP inclusive; COUNT = 1 means
//!   START only. The count is any integer as typed (a count beyond `u64` is `u64::MAX`); its
//!   bound is the analyses' to check, before any value is made (`squeal_analysis::axis`);
//! * parameter assignments `NAME=VALUE` (`--set`) into an [`Assignment`]: a number, or a text
//!   such as a named value (`contact_mode=partial`), which the analyses check against the
//!   parameter after its name;
//! * number assignments `NAME=SIZE` (`--perturb`);
//! * continuation intervals `NAME=START:STOP` (`continue --param`, `cycles --param`,
//!   `boundary --x`/`--y`) into an [`IntervalSpec`];
//! * the state file of `simulate --from-state`: a JSON object `{"name": value, ...}`.
//!
//! Errors quote the flag and the offending text (at most 80 characters of it, `squeal_input::echo`)
//! and say what was expected, e.g.
//! ``--x `P_net=100:3000`: expected NAME=START:STOP:COUNT, got 2 fields after `=` ``.

use std::fmt;

use squeal_analysis::ser::number_text;
use squeal_analysis::{msg, Assignment, Linspace, Ref};
use squeal_input::assign::{parse_assignment, split_name, AssignSyntax};
use squeal_input::{echo, parse_number, NumberError};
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
        write!(f, "{} `{}`: {}", self.flag, echo(&self.text), self.expected)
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

/// The name before `=` of `text` given to `flag`, whose syntax is `expected`.
fn name_of<'t>(flag: &str, text: &'t str, expected: &str) -> Result<(&'t str, &'t str), SpecError> {
    split_name(text).map_err(|e| match e {
        AssignSyntax::NoEquals => err(flag, text, format!("expected {expected} (no `=` found)")),
        e => err(flag, text, e.to_string()),
    })
}

fn number(flag: &str, text: &str, what: &str, s: &str) -> Result<f64, SpecError> {
    let t = s.trim();
    parse_number(t).map_err(|e| {
        let t = echo(t);
        match e {
            NumberError::NotANumber => err(flag, text, format!("{what} `{t}` is not a number")),
            NumberError::NonFinite => {
                err(flag, text, format!("{what} `{t}` must be a finite number"))
            }
            // `1e-400` parses as 0: refused like in parameter files, not silently changed
            NumberError::Range(problem) => err(flag, text, format!("{what} `{t}` {problem}")),
        }
    })
}

/// Parse `NAME=START:STOP:COUNT` given to `flag` (used in messages).
pub fn parse_range(flag: &str, text: &str) -> Result<Linspace, SpecError> {
    const EXPECTED: &str = "NAME=START:STOP:COUNT";
    let (name, rest) = name_of(flag, text, EXPECTED)?;
    let fields: Vec<&str> = rest.splitn(4, ':').collect();
    if fields.len() != 3 {
        let n = rest.split(':').count();
        return Err(err(
            flag,
            text,
            format!(
                "expected {EXPECTED}, got {n} field{} after `=`",
                if n == 1 { "" } else { "s" }
            ),
        ));
    }
    let start = number(flag, text, "START", fields[0])?;
    let stop = number(flag, text, "STOP", fields[1])?;
    let c = fields[2].trim();
    let count: u64 = match c.parse() {
        Ok(n) => n,
        // an integer beyond u64: as many values as can be asked, refused by the bound
        Err(_) if !c.is_empty() && c.bytes().all(|b| b.is_ascii_digit()) => u64::MAX,
        Err(_) => {
            return Err(err(
                flag,
                text,
                format!("COUNT `{}` must be an integer ≥ 1", echo(c)),
            ))
        }
    };
    if count == 0 {
        return Err(err(flag, text, "COUNT must be an integer ≥ 1, got 0"));
    }
    Ok(Linspace::new(name, start, stop, count))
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
    let (name, rest) = name_of(flag, text, EXPECTED)?;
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
    let start = number(flag, text, "START", fields[0])?;
    let stop = number(flag, text, "STOP", fields[1])?;
    if start == stop {
        return Err(err(flag, text, "START and STOP must differ"));
    }
    Ok(IntervalSpec {
        name: name.to_string(),
        start,
        stop,
    })
}

/// Parse one `--set NAME=VALUE`: the name's syntax here, the name and the value against the
/// model later, by the analyses (messages quote the text as typed).
pub fn parse_set(text: &str) -> Result<Assignment, SpecError> {
    let (name, value) = parse_assignment(text).map_err(|e| err("--set", text, e.to_string()))?;
    Ok(Assignment::new(name, value).cited(msg![Ref::Set, format!(" `{}`", echo(text))]))
}

/// Parse every `--set` value, in order (later ones win when applied in order).
pub fn parse_sets(texts: &[String]) -> Result<Vec<Assignment>, SpecError> {
    texts.iter().map(|t| parse_set(t)).collect()
}

/// Parse `NAME=NUMBER` given to `flag` (`--perturb`).
pub fn parse_number_assignment(flag: &str, text: &str) -> Result<(String, f64), SpecError> {
    let (name, rest) = name_of(flag, text, "name=value")?;
    if rest.trim().is_empty() {
        return Err(err(flag, text, "expected name=value, the value is missing"));
    }
    let value = number(flag, text, "value", rest)?;
    Ok((name.to_string(), value))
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
        let x = x.as_f64().ok_or_else(|| {
            format!(
                "{origin}: `{}` is {}, expected a number",
                echo(&k),
                echo(&x.to_string())
            )
        })?;
        values.push((k, x));
    }
    Ok(values)
}

#[cfg(test)]
mod tests {
    use super::*;
    use squeal_analysis::Value;

    fn values(r: &Linspace) -> Vec<f64> {
        r.axis(Ref::X).unwrap().values
    }

    #[test]
    fn parses_ranges() {
        let r = parse_range("--x", "P_net=100:3000:30").unwrap();
        assert_eq!(r.name, "P_net");
        assert_eq!((r.start, r.stop, r.count), (100.0, 3000.0, 30));
        let v = values(&r);
        assert_eq!(v.len(), 30);
        assert_eq!(v[0], 100.0);
        assert_eq!(v[29], 3000.0);
        assert!((v[1] - 200.0).abs() < 1e-12);
        let r = parse_range("--y", " mu_brk = 0.1 : 7e-1 : 7 ").unwrap();
        assert_eq!(r.name, "mu_brk");
        for (a, b) in values(&r).iter().zip([0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7]) {
            assert!((a - b).abs() < 1e-15, "{a} vs {b}");
        }
        assert_eq!(r.to_string(), "mu_brk=0.1:0.7:7");
    }

    #[test]
    fn count_one_is_start_only_and_descending_ranges_work() {
        assert_eq!(
            values(&parse_range("--param", "K3=5:9:1").unwrap()),
            vec![5.0]
        );
        assert_eq!(
            values(&parse_range("--param", "a=3:1:3").unwrap()),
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

    /// A count is parsed as typed, however large (beyond u64: u64::MAX); its bound is checked
    /// by the analyses before any value is made (`squeal_analysis::axis`).
    #[test]
    fn counts_parse_without_allocating() {
        let r = parse_range("--x", "P_net=100:3000:18446744073709551615").unwrap();
        assert_eq!(r.count, u64::MAX);
        let r = parse_range("--x", "P_net=100:3000:99999999999999999999999").unwrap();
        assert_eq!(r.count, u64::MAX);
        assert!(r
            .axis(Ref::X)
            .unwrap_err()
            .to_string()
            .contains("too many values"));
    }

    #[test]
    fn parses_sets_into_typed_values() {
        let a = parse_set("K3=9.5e5").unwrap();
        assert_eq!((a.name.as_str(), &a.value), ("K3", &Value::Number(9.5e5)));
        assert_eq!(a.cite().to_string(), "set `K3=9.5e5`");
        let a = parse_set("contact_mode = partial").unwrap();
        assert_eq!(a.value, Value::Named("partial".into()));
        assert_eq!(a.cite().to_string(), "set `contact_mode = partial`");
        // not numbers, judged with the parameter (after its name) by the analyses
        for v in ["x", "NaN", "1e-400"] {
            assert_eq!(
                parse_set(&format!("K3={v}")).unwrap().value,
                Value::Named(v.into())
            );
        }
        assert!(parse_set("K3")
            .unwrap_err()
            .to_string()
            .contains("expected name=value"));
        assert!(parse_set("K3=")
            .unwrap_err()
            .to_string()
            .contains("value is missing"));
        let all = parse_sets(&["a=1".into(), "a=2".into()]).unwrap();
        assert_eq!(all.len(), 2);
        // a number assignment (`--perturb`) takes numbers only
        assert_eq!(
            parse_number_assignment("--perturb", "x_s=1e-3").unwrap(),
            ("x_s".to_string(), 1e-3)
        );
        assert_eq!(
            parse_number_assignment("--perturb", "x_s=x")
                .unwrap_err()
                .to_string(),
            "--perturb `x_s=x`: value `x` is not a number"
        );
        let e = parse_number_assignment("--perturb", "x_s=1e-400")
            .unwrap_err()
            .to_string();
        assert!(e.contains("1e-400") && e.contains("underflows"), "{e}");
    }

    #[test]
    fn instance_and_indexed_names_are_names() {
        // Regression: `--set fore.d_e=7.5` was "must be an identifier" though `params` lists it
        assert_eq!(parse_set("fore.d_e=7.5").unwrap().name, "fore.d_e");
        assert_eq!(
            parse_range("--x", "fore.d_e=5:8:3").unwrap().name,
            "fore.d_e"
        );
        assert_eq!(parse_set("K_sp[2]=1").unwrap().name, "K_sp[2]");
        for bad in [
            "fore.=1", ".d_e=1", "a..b=1", "K[]=1", "K[x]=1", "K[2=1", "1a.b=1",
        ] {
            let e = parse_set(bad).unwrap_err().to_string();
            assert!(e.contains("must be a parameter name"), "{bad}: {e}");
        }
    }

    #[test]
    fn underflowing_and_overflowing_literals_are_refused() {
        // Regression: `P_net = 1e-400` became 0 without a word; the same on the command line
        let e = parse_range("--x", "P_net=1e-400:1:3")
            .unwrap_err()
            .to_string();
        assert!(e.contains("START `1e-400`"), "{e}");
        assert_eq!(
            parse_set("P_net=1e308").unwrap().value,
            Value::Number(1e308)
        );
        assert_eq!(parse_set("P_net=0e-400").unwrap().value, Value::Number(0.0));
    }

    /// A 1 MB argument gave a 1 MB message: the text is quoted through `echo`.
    #[test]
    fn messages_quote_at_most_80_characters_of_the_input() {
        let long = format!("P_net=1:2:{}", "x".repeat(1 << 20));
        let e = parse_range("--x", &long).unwrap_err().to_string();
        assert!(e.len() < 300, "{}", e.len());
        let e = parse_set(&"y".repeat(1 << 20)).unwrap_err().to_string();
        assert!(e.len() < 300, "{}", e.len());
        let e = parse_state("f", &format!("{{\"{}\": \"1\"}}", "k".repeat(1 << 20))).unwrap_err();
        assert!(e.len() < 300, "{}", e.len());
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
