//! Parameter values as front ends give them: [`Value`] (a number, or a text such as a named
//! value `partial`), and the command-line text `NAME=VALUE` read once into a name and a
//! [`Value`] ([`parse_assignment`]). Whether the name is a parameter and the value one for it is
//! [`crate::Schema`]'s to say, the name first.

use crate::echo::echo;
use crate::literal::parse_number;

/// A parameter value as given.
#[derive(Debug, Clone, PartialEq)]
pub enum Value {
    /// A number, in the parameter's unit.
    Number(f64),
    /// Text: one of the parameter's named values (`partial`), else read as a decimal number
    /// (`"1500"` from Python) — or an error naming the parameter ([`crate::Schema::value`]).
    Named(String),
}

impl From<f64> for Value {
    fn from(x: f64) -> Value {
        Value::Number(x)
    }
}

/// Why `NAME=VALUE` text is malformed ([`parse_assignment`]). `Display` says what was expected.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum AssignSyntax {
    #[error("expected name=value (no `=` found)")]
    NoEquals,
    #[error("missing parameter NAME before `=`")]
    MissingName,
    #[error("parameter NAME `{}` must be a parameter name (letters, digits, `_`; `.` between an instance and its parameter, e.g. `fore.d_e`)", echo(.0))]
    BadName(String),
    #[error("expected name=value, the value is missing")]
    MissingValue,
}

/// Whether `s` is an identifier: an ASCII letter or `_`, then letters, digits and `_`.
fn is_identifier(s: &str) -> bool {
    let mut chars = s.chars();
    matches!(chars.next(), Some(c) if c.is_ascii_alphabetic() || c == '_')
        && chars.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// A parameter name as `squeal params` lists them: identifiers joined by `.` (a per-instance
/// parameter `fore.d_e`), each optionally indexed `[N]` (`K_sp[2]`). Whether a model has it is
/// [`crate::Schema::target`]'s to say.
pub fn is_parameter_name(name: &str) -> bool {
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

/// The parameter name before the first `=` of `text` (trimmed), checked for its syntax
/// ([`is_parameter_name`]), and the text after it.
pub fn split_name(text: &str) -> Result<(&str, &str), AssignSyntax> {
    let (name, rest) = text.split_once('=').ok_or(AssignSyntax::NoEquals)?;
    let name = name.trim();
    if name.is_empty() {
        return Err(AssignSyntax::MissingName);
    }
    if !is_parameter_name(name) {
        return Err(AssignSyntax::BadName(name.to_string()));
    }
    Ok((name, rest))
}

/// `NAME=VALUE` (spaces around either allowed) as the name and its value: a VALUE that reads
/// as a finite number ([`parse_number`]) is a [`Value::Number`], any other a [`Value::Named`]
/// (checked against the parameter, after its name, by [`crate::Schema::value`]).
pub fn parse_assignment(text: &str) -> Result<(String, Value), AssignSyntax> {
    let (name, rest) = split_name(text)?;
    let value = rest.trim();
    if value.is_empty() {
        return Err(AssignSyntax::MissingValue);
    }
    let value = match parse_number(value) {
        Ok(x) => Value::Number(x),
        Err(_) => Value::Named(value.to_string()),
    };
    Ok((name.to_string(), value))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn assignments_parse_once_into_name_and_value() {
        assert_eq!(
            parse_assignment(" K3 = 9.5e5 "),
            Ok(("K3".into(), Value::Number(9.5e5)))
        );
        assert_eq!(
            parse_assignment("contact_mode=partial"),
            Ok(("contact_mode".into(), Value::Named("partial".into())))
        );
        // not numbers: left for the parameter to judge, after its name
        for v in ["inf", "1e-400", "1.2.3"] {
            assert_eq!(
                parse_assignment(&format!("k={v}")),
                Ok(("k".into(), Value::Named(v.into())))
            );
        }
        assert_eq!(parse_assignment("k"), Err(AssignSyntax::NoEquals));
        assert_eq!(parse_assignment("=3"), Err(AssignSyntax::MissingName));
        assert_eq!(parse_assignment("k= "), Err(AssignSyntax::MissingValue));
        assert!(matches!(
            parse_assignment("1a=3"),
            Err(AssignSyntax::BadName(_))
        ));
        for ok in ["fore.d_e", "K_sp[2]", "fore.face[3].F_n"] {
            assert!(is_parameter_name(ok), "{ok}");
        }
        for bad in ["K_sp[]", "K_sp[a]", "K_sp[2", "a..b", ".a", "fore.", "1a.b"] {
            assert!(!is_parameter_name(bad), "{bad}");
        }
    }
}
