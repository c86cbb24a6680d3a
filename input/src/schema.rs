//! What the input rules know of a parameter set ([`Schema`]): the public names of its
//! parameters in declaration order (`P_net`, `K1[3]`, `fore.d_e`), the instances of a composite
//! (`fore`, `aft`), the grouping tables its parameter files may use, and the named values of
//! parameters (`contact_mode`: `full` = 0, `partial` = 1). [`Schema::target`] says which
//! parameters a name sets, [`Schema::value`] what a typed value is for a parameter.
//!
//! A name sets, in declaration order:
//! * the parameter of that name (`P_net`, `K1[3]`, `fore.d_e`);
//! * else every element of the family of that name (`K1` → `K1[1]`, `K1[2]`, …);
//! * else, in a composite, every instance's copy of it (`d_e` → `fore.d_e`, `aft.d_e`;
//!   `L_tt` → `fore.L_tt[1]`, …, `aft.L_tt[1]`, …).
//!
//! Where two names set the same parameter, the more specific one wins whatever the order they
//! are given in a file ([`Rank`]): an instance's name (`aft.d_e`, `[aft] d_e`) over a shared
//! one (`d_e`), and then an element (`K1[3]`) over its family (`K1`).

use std::collections::HashMap;

use crate::assign::Value;
use crate::echo::echo;
use crate::literal::{parse_number, LiteralRange, NumberError};
use crate::suggest::did_you_mean;

/// How specific a name is, for the order in which a file's keys apply (less specific first, so
/// the more specific wins). Ordered by `instance`, then `element`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Rank {
    /// The name is one instance's (`aft.d_e`), not shared by every instance (`d_e`).
    pub instance: bool,
    /// The name is one parameter (`K1[3]`, `P_net`), not a whole family (`K1`).
    pub element: bool,
}

/// The parameters a name sets ([`Schema::target`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Target {
    /// One group per copy the name sets: the parameter itself, or the elements of a family in
    /// order; for a shared name in a composite, one such group per instance.
    pub groups: Vec<Vec<String>>,
    pub rank: Rank,
}

impl Target {
    /// Every parameter set, in order.
    pub fn names(&self) -> impl Iterator<Item = &str> {
        self.groups.iter().flatten().map(String::as_str)
    }

    /// A parameter both `self` and `other` set, if any.
    pub fn overlap(&self, other: &Target) -> Option<&str> {
        self.names().find(|n| other.names().any(|m| m == *n))
    }

    /// Whether the name is a family (a value per element is an array).
    pub fn is_family(&self) -> bool {
        !self.rank.element
    }
}

/// Why a value is not one for a parameter ([`Schema::value`]). `Display` is the reason, to
/// follow the place of the value (`--set `K3=x`: `, `p.toml:3: `).
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ValueError {
    /// Text that is neither a number nor (the parameter has none) a named value.
    #[error("expected a number (`{}` is not a number, and `{}` has no named values)", echo(.value), echo(.name))]
    NotANumber { name: String, value: String },
    /// Text that is neither a number nor one of the parameter's named values.
    #[error("value `{}` of parameter `{}` is not a number or one of {choices}", echo(.value), echo(.name))]
    NotANamedValue {
        name: String,
        value: String,
        /// `full (= 0), partial (= 1)`.
        choices: String,
    },
    /// NaN or an infinity.
    #[error("value `{}` of parameter `{}` must be a finite number", echo(.value), echo(.name))]
    NonFinite { name: String, value: String },
    /// A literal that overflows or underflows `f64`.
    #[error("value `{}` of parameter `{}` {problem}", echo(.value), echo(.name))]
    OutOfRange {
        name: String,
        value: String,
        problem: LiteralRange,
    },
}

/// The names of a parameter set and what the input rules need to know about them (see the
/// module docs).
#[derive(Debug, Clone)]
pub struct Schema<'a> {
    model: &'a str,
    names: Vec<&'a str>,
    /// Position of each name in `names`.
    index: HashMap<&'a str, usize>,
    instances: Vec<&'a str>,
    groups: Option<Vec<String>>,
    named: Vec<&'a [(&'a str, f64)]>,
    open: bool,
}

impl<'a> Schema<'a> {
    /// The parameters `names` (public names, declaration order) of model `model` (empty: a set
    /// that names no model). Instances are the prefixes of the names (`fore` of `fore.d_e`) until
    /// [`Schema::with_instances`] says otherwise; no named values; no grouping tables declared
    /// (every table that is not an instance's groups shared keys).
    pub fn new(model: &'a str, names: impl IntoIterator<Item = &'a str>) -> Schema<'a> {
        let names: Vec<&str> = names.into_iter().collect();
        let mut instances: Vec<&str> = Vec::new();
        for n in &names {
            if let Some((pre, _)) = n.split_once('.') {
                if !instances.contains(&pre) {
                    instances.push(pre);
                }
            }
        }
        Schema {
            model,
            named: vec![&[]; names.len()],
            index: names.iter().enumerate().map(|(i, n)| (*n, i)).collect(),
            names,
            instances,
            groups: None,
            open: false,
        }
    }

    /// A set that declares no names and takes every key as a parameter of its own (a map of
    /// names to values).
    pub fn open(model: &'a str) -> Schema<'a> {
        Schema {
            open: true,
            ..Schema::new(model, [])
        }
    }

    /// The instances of a composite (`["fore", "aft"]`); empty keeps the names' prefixes.
    pub fn with_instances(mut self, instances: &[&'a str]) -> Schema<'a> {
        if !instances.is_empty() {
            self.instances = instances.to_vec();
        }
        self
    }

    /// The grouping tables a parameter file of a composite may use besides its instance tables
    /// (the tables of the model's defaults file and its bases); `None`: any table.
    pub fn with_groups(mut self, groups: Option<Vec<String>>) -> Schema<'a> {
        self.groups = groups;
        self
    }

    /// The named values of each parameter (`named(name)`, empty for most).
    pub fn with_named_values(mut self, named: impl Fn(&str) -> &'a [(&'a str, f64)]) -> Schema<'a> {
        self.named = self.names.iter().map(|n| named(n)).collect();
        self
    }

    /// The model these are the parameters of (empty: none named).
    pub fn model(&self) -> &'a str {
        self.model
    }

    /// The parameters' public names in declaration order.
    pub fn names(&self) -> &[&'a str] {
        &self.names
    }

    /// The instances of a composite (empty for a plain model).
    pub fn instances(&self) -> &[&'a str] {
        &self.instances
    }

    /// The grouping tables declared ([`Schema::with_groups`]).
    pub fn groups(&self) -> Option<&[String]> {
        self.groups.as_deref()
    }

    /// Whether `name` is an instance of a composite.
    pub fn is_instance(&self, name: &str) -> bool {
        self.instances.contains(&name)
    }

    fn index(&self, name: &str) -> Option<usize> {
        self.index.get(name).copied()
    }

    /// The parameter `n` itself, or the elements of family `n`; the flag says it is a family.
    fn one(&self, n: &str) -> (Vec<String>, bool) {
        if self.index(n).is_some() || (self.open && !n.is_empty()) {
            return (vec![n.to_string()], false);
        }
        let elements: Vec<String> = self
            .names
            .iter()
            .filter(|i| i.strip_prefix(n).is_some_and(|r| r.starts_with('[')))
            .map(|i| i.to_string())
            .collect();
        (elements, true)
    }

    /// The parameters `name` sets (module docs), `None` if it sets none.
    pub fn target(&self, name: &str) -> Option<Target> {
        let (own, family) = self.one(name);
        if !own.is_empty() {
            let instance = name
                .split_once('.')
                .is_some_and(|(pre, _)| self.is_instance(pre));
            return Some(Target {
                groups: vec![own],
                rank: Rank {
                    instance,
                    element: !family,
                },
            });
        }
        let mut groups = Vec::new();
        let mut is_family = false;
        for pre in &self.instances {
            let (g, f) = self.one(&format!("{pre}.{name}"));
            if !g.is_empty() {
                groups.push(g);
                is_family = f;
            }
        }
        (!groups.is_empty()).then_some(Target {
            groups,
            rank: Rank {
                instance: false,
                element: !is_family,
            },
        })
    }

    /// Whether `name` is a parameter or family, or the member name of per-instance parameters
    /// (`d_e` for `fore.d_e`): a table of that name is a mistake for a value.
    pub fn is_parameter(&self, name: &str) -> bool {
        (!self.open && self.target(name).is_some())
            || self.index(name).is_some()
            || self
                .names
                .iter()
                .any(|i| i.split_once('.').is_some_and(|(_, member)| member == name))
    }

    /// The named values `name` accepts (for a shared name of per-instance copies, those of its
    /// first copy; for a family, those of its first element).
    pub fn named_values(&self, name: &str) -> &'a [(&'a str, f64)] {
        match self.target(name) {
            Some(t) => self.named_values_of(&t),
            None => &[],
        }
    }

    /// The named values of what `target` sets (those of its first parameter that has any).
    pub fn named_values_of(&self, target: &Target) -> &'a [(&'a str, f64)] {
        let found = target
            .names()
            .filter_map(|n| self.index(n))
            .map(|i| self.named[i])
            .find(|v| !v.is_empty());
        found.unwrap_or(&[])
    }

    /// `value` as a number for parameter `name`: a number as it is (finite), a text through the
    /// parameter's named values, else as a decimal number ([`parse_number`]).
    pub fn value(&self, name: &str, value: &Value) -> Result<f64, ValueError> {
        let text = match value {
            Value::Number(x) if x.is_finite() => return Ok(*x),
            Value::Number(x) => {
                return Err(ValueError::NonFinite {
                    name: name.to_string(),
                    value: x.to_string(),
                })
            }
            Value::Named(t) => t.trim(),
        };
        let named = self.named_values(name);
        if let Some(&(_, v)) = named.iter().find(|(n, _)| *n == text) {
            return Ok(v);
        }
        let (name, value) = (name.to_string(), text.to_string());
        parse_number(text).map_err(|e| match e {
            NumberError::NotANumber if named.is_empty() => ValueError::NotANumber { name, value },
            NumberError::NotANumber => ValueError::NotANamedValue {
                name,
                value,
                choices: choice_list(named),
            },
            NumberError::NonFinite => ValueError::NonFinite { name, value },
            NumberError::Range(problem) => ValueError::OutOfRange {
                name,
                value,
                problem,
            },
        })
    }

    /// `"; did you mean `x`?"` for a name that is no parameter, or empty.
    pub fn suggestion(&self, name: &str) -> String {
        did_you_mean(name, self.names.iter().copied()).unwrap_or_default()
    }
}

/// `full (= 0), partial (= 1)`: a parameter's named values, for messages.
pub fn choice_list(values: &[(&str, f64)]) -> String {
    let names: Vec<String> = values.iter().map(|(n, v)| format!("{n} (= {v})")).collect();
    names.join(", ")
}

#[cfg(test)]
mod tests {
    use super::*;

    const MODES: &[(&str, f64)] = &[("full", 0.0), ("partial", 1.0)];

    fn pair() -> Schema<'static> {
        Schema::new(
            "pair",
            [
                "k", "K[1]", "K[2]", "a.d", "b.d", "a.L[1]", "a.L[2]", "b.L[1]", "b.L[2]", "mode",
            ],
        )
        .with_named_values(|n| if n == "mode" { MODES } else { &[] })
    }

    #[test]
    fn names_set_parameters_families_and_instance_copies() {
        let s = pair();
        assert_eq!(s.instances(), ["a", "b"]);
        let t = |n: &str| s.target(n).map(|t| (t.groups, t.rank));
        let r = |instance, element| Rank { instance, element };
        assert_eq!(t("k"), Some((vec![vec!["k".into()]], r(false, true))));
        assert_eq!(
            t("K"),
            Some((vec![vec!["K[1]".into(), "K[2]".into()]], r(false, false)))
        );
        assert_eq!(
            t("d"),
            Some((vec![vec!["a.d".into()], vec!["b.d".into()]], r(false, true)))
        );
        assert_eq!(t("b.d"), Some((vec![vec!["b.d".into()]], r(true, true))));
        let l = s.target("L").unwrap();
        assert_eq!((l.groups.len(), l.rank), (2, r(false, false)));
        assert_eq!(s.target("a.L").unwrap().rank, r(true, false));
        assert_eq!(s.target("L[2]").unwrap().rank, r(false, true));
        assert_eq!(t("zz"), None);
        assert!(
            r(false, true) < r(true, false),
            "an instance's name over an element"
        );
        assert!(s.is_parameter("d") && s.is_parameter("K") && !s.is_parameter("a"));
        let (x, y) = (s.target("K").unwrap(), s.target("K[2]").unwrap());
        assert_eq!(x.overlap(&y), Some("K[2]"));
        assert_eq!(s.target("k").unwrap().overlap(&y), None);
    }

    #[test]
    fn values_numbers_and_named_values() {
        let s = pair();
        assert_eq!(s.value("mode", &Value::Named("partial".into())), Ok(1.0));
        assert_eq!(s.value("k", &Value::Named(" 2.5 ".into())), Ok(2.5));
        assert_eq!(s.value("k", &Value::Number(3.0)), Ok(3.0));
        let e = s.value("k", &Value::Named("partial".into())).unwrap_err();
        assert_eq!(
            e.to_string(),
            "expected a number (`partial` is not a number, and `k` has no named values)"
        );
        let e = s.value("mode", &Value::Named("half".into())).unwrap_err();
        assert_eq!(
            e.to_string(),
            "value `half` of parameter `mode` is not a number or one of full (= 0), partial (= 1)"
        );
        assert!(matches!(
            s.value("k", &Value::Named("inf".into())),
            Err(ValueError::NonFinite { .. })
        ));
        assert!(matches!(
            s.value("k", &Value::Number(f64::NAN)),
            Err(ValueError::NonFinite { .. })
        ));
        assert!(matches!(
            s.value("k", &Value::Named("1e-400".into())),
            Err(ValueError::OutOfRange {
                problem: LiteralRange::Underflow,
                ..
            })
        ));
        assert_eq!(s.suggestion("kk"), "; did you mean `k`?");
    }

    #[test]
    fn an_open_schema_takes_every_key() {
        let s = Schema::open("");
        assert_eq!(
            s.target("key_7").map(|t| t.groups),
            Some(vec![vec!["key_7".to_string()]])
        );
        assert!(!s.is_parameter("table"));
    }
}
