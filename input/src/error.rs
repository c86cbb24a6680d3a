//! [`ParamError`]: an invalid parameter file, `NAME=VALUE` assignment or parameter set, as one
//! line naming the parameter, the file and the line. Every piece of input a message quotes goes
//! through [`echo`] (at most [`ECHO_CHARS`] characters, control characters escaped).

use crate::assign::AssignSyntax;
use crate::echo::{echo, ECHO_CHARS};
use crate::file::FileError;
use crate::literal::LiteralRange;

/// Longest source line quoted by [`ParamError::Syntax`] (characters).
pub const SNIPPET_CHARS: usize = ECHO_CHARS;

/// An invalid parameter file, `--set` argument or parameter set. `Display` is one line naming the
/// parameter, the file (`origin`) and the line where it applies.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParamError {
    /// The text is not valid TOML (including a float literal too large for `f64`, which the
    /// TOML parser rejects as "invalid floating-point number"). `source_line` is the offending
    /// line (at most [`SNIPPET_CHARS`] characters), so the message names the key.
    #[error("{}:{line}: TOML syntax error: {message}{}", echo(.origin), in_line(.source_line))]
    Syntax {
        origin: String,
        line: usize,
        message: String,
        source_line: String,
    },
    /// A key that is not a parameter of the model.
    #[error("{}:{line}: unknown parameter `{}` for model parameters{suggestion}", echo(.origin), echo(.key))]
    UnknownKey {
        key: String,
        origin: String,
        line: usize,
        /// `"; did you mean `x`?"` or empty.
        suggestion: String,
    },
    /// A key in an instance table (`[aft]`) that is not a per-instance parameter.
    /// `reason` says why and lists the instance's own parameters.
    #[error("{}:{line}: `{}` cannot be set for instance `{instance}`: {reason}", echo(.origin), echo(.key))]
    NotPerInstance {
        key: String,
        instance: String,
        origin: String,
        line: usize,
        reason: String,
    },
    /// A (quoted) key with a control character such as a newline.
    #[error("{}:{line}: key `{}` contains a control character", echo(.origin), echo(.key))]
    ControlInKey {
        /// The key with its control characters escaped.
        key: String,
        origin: String,
        line: usize,
    },
    /// A key given twice in one file (tables are flattened, so keys must be unique across them).
    #[error("{}:{line}: parameter `{}` is given twice (first at line {first_line}); keys must be unique across tables", echo(.origin), echo(.key))]
    DuplicateKey {
        key: String,
        origin: String,
        line: usize,
        first_line: usize,
    },
    /// A value that is not an integer or a float.
    #[error("{}:{line}: parameter `{}` must be a number, found {found}", echo(.origin), echo(.key))]
    NotANumber {
        key: String,
        origin: String,
        line: usize,
        found: String,
    },
    /// An array value that does not fit the family it sets (`K_sp = [..]`).
    #[error("{}:{line}: parameter `{}`: {reason}", echo(.origin), echo(.key))]
    BadArray {
        key: String,
        origin: String,
        line: usize,
        reason: String,
    },
    /// A string value that is not one of the parameter's named values.
    #[error(
        "{}:{line}: parameter `{}` = \"{}\": expected a number or one of {choices}", echo(.origin), echo(.key), echo(.value)
    )]
    NotANamedValue {
        key: String,
        origin: String,
        line: usize,
        value: String,
        choices: String,
    },
    /// A value that is NaN or infinite.
    #[error("{}:{line}: parameter `{}` must be finite, found {value}", echo(.origin), echo(.key))]
    NonFinite {
        key: String,
        origin: String,
        line: usize,
        value: f64,
    },
    /// A table nested inside a table (only one level is flattened).
    #[error("{}:{line}: table `{}` is nested more than one level deep; parameters live at the top level or in one level of tables", echo(.origin), echo(.key))]
    NestedTable {
        key: String,
        origin: String,
        line: usize,
    },
    /// `base` is not a string, appears inside a table, or is used where no file path is known.
    #[error("{}:{line}: invalid `base`: {reason}", echo(.origin))]
    BadBase {
        origin: String,
        line: usize,
        reason: String,
    },
    /// `model` is not a string or not at the top level.
    #[error("{}:{line}: invalid `model`: {reason}", echo(.origin))]
    BadModel {
        origin: String,
        line: usize,
        reason: String,
    },
    /// The first `model = "…"` along the `base` chain names another model.
    #[error("{}:{line}: this file is for model `{}`, not `{expected}`{}", echo(.origin), echo(.found), if *.via_base {
        format!(" (reached through `base` from files that name no model; if they are meant for `{expected}`, add `model = \"{expected}\"` to the file you named)")
    } else {
        String::new()
    })]
    WrongModel {
        origin: String,
        line: usize,
        found: String,
        expected: String,
        /// Found in a `base` file, not in the file the caller named.
        via_base: bool,
    },
    /// A table named after an instance of another model (`[fore]` for a model without `fore`).
    #[error("{}:{line}: `[{table}]` is an instance table of model `{model}`, and {} has no instance `{table}`: is this file for {model}?", echo(.origin), if .this_model.is_empty() { "this model".to_string() } else { format!("`{}`", .this_model) })]
    ForeignInstance {
        table: String,
        model: String,
        this_model: String,
        origin: String,
        line: usize,
    },
    /// In a composite, a table that is neither an instance table nor one of the model's
    /// grouping tables (its keys would set every instance's copy: `[aftt] d_e` both `d_e`).
    #[error("{}:{line}: unknown table `[{}]`{suggestion} ({known}; docs/conventions.md, \"Parameter files\")", echo(.origin), echo(.table))]
    UnknownTable {
        table: String,
        /// What the model has: "model `pair` has the instance tables `[a]`, `[b]` and the
        /// grouping tables `[geometry]`, `[lug]`" ([`known_tables`]).
        known: String,
        /// The suggestion, such as "; did you mean" and the table `aft` in brackets, or empty.
        suggestion: String,
        origin: String,
        line: usize,
    },
    /// The chain of `base` files is longer than [`crate::MAX_BASE_DEPTH`] (probably a cycle).
    #[error("{}: `base` files nested more than {max} levels deep (cycle?)", echo(.origin))]
    BaseTooDeep { origin: String, max: usize },
    /// The parameter file itself could not be read ([`crate::file::read_text_file`]).
    #[error(transparent)]
    File(#[from] FileError),
    /// The file named by a `base` key (at `origin:line`) could not be read.
    #[error("{}:{line}: cannot load `base` file: {source}", echo(.origin))]
    BaseFile {
        origin: String,
        line: usize,
        source: FileError,
    },
    /// An inline table (`k = {v = 1}`): parameter files hold `name = value` lines and `[table]`
    /// headers only.
    #[error("{}:{line}: `{}` is an inline table; parameter files take `name = value` lines, grouped under `[table]` headers if you like", echo(.origin), echo(.key))]
    InlineTable {
        key: String,
        origin: String,
        line: usize,
    },
    /// A table (`[P_net]`, `P_net = {…}`, `P_net.v = …`) named after a parameter.
    #[error("{}:{line}: `{key}` is a parameter, not a table: write `{key} = {}`", echo(.origin), echo(.example), key = echo(.key))]
    ParameterAsTable {
        key: String,
        origin: String,
        line: usize,
        /// The table's only number, if it has exactly one, else `VALUE`.
        example: String,
    },
    /// A float literal that overflows or underflows `f64` ([`crate::check_float_literal`]).
    #[error("{}:{line}: parameter `{}` = {} {problem}", echo(.origin), echo(.key), echo(.literal))]
    OutOfRange {
        key: String,
        origin: String,
        line: usize,
        literal: String,
        problem: LiteralRange,
    },
    /// A malformed `name=value` argument.
    #[error("--set `{}`: {reason}", echo(.arg))]
    SetSyntax { arg: String, reason: AssignSyntax },
    /// `name=value` with an unknown name.
    #[error("--set `{}`: the model has no parameter `{}`{suggestion}", echo(.arg), echo(.name))]
    SetUnknown {
        arg: String,
        name: String,
        suggestion: String,
    },
    /// `name=value` whose value is text that is not a number (and the parameter has no named
    /// values).
    #[error("--set `{}`: expected a number (`{}` is not a number, and `{}` has no named values)", echo(.arg), echo(.value), echo(.name))]
    SetNotANumber {
        arg: String,
        name: String,
        value: String,
    },
    /// `name=value` whose value is neither a number nor one of the parameter's named values.
    #[error(
        "--set `{}`: value `{}` of parameter `{}` is not a number or one of {choices}", echo(.arg), echo(.value), echo(.name)
    )]
    SetNotANamedValue {
        arg: String,
        name: String,
        value: String,
        choices: String,
    },
    /// `name=value` whose value is NaN or infinite.
    #[error("--set `{}`: parameter `{}` must be finite", echo(.arg), echo(.name))]
    SetNonFinite { arg: String, name: String },
    /// `name=value` whose value overflows or underflows `f64` ([`crate::check_float_literal`]).
    #[error("--set `{}`: value `{}` of parameter `{}` {problem}", echo(.arg), echo(.value), echo(.name))]
    SetOutOfRange {
        arg: String,
        name: String,
        value: String,
        problem: LiteralRange,
    },
    /// The loaded set violates the model's constraints (`ParamSet::validate`).
    #[error("{}: invalid parameters: {}", echo(.origin), .violations.join("; "))]
    Invalid {
        origin: String,
        violations: Vec<String>,
    },
}

fn in_line(source_line: &str) -> String {
    if source_line.is_empty() {
        String::new()
    } else {
        format!(" (in `{source_line}`)")
    }
}

/// "model `MODEL` has the instance tables `[a]`, `[b]` and the grouping tables `[g]`, `[h]`", for
/// [`ParamError::UnknownTable`].
pub fn known_tables(model: &str, instances: &[&str], groups: &[String]) -> String {
    let instances: Vec<String> = instances.iter().map(|s| s.to_string()).collect();
    format!(
        "model `{model}` has the instance tables {} and the grouping tables {}",
        bracketed(&instances),
        bracketed(groups)
    )
}

/// `[a], [b]`, or `(none)`.
fn bracketed(names: &[String]) -> String {
    if names.is_empty() {
        return "(none)".to_string();
    }
    let v: Vec<String> = names.iter().map(|n| format!("[{n}]")).collect();
    v.join(", ")
}

impl ParamError {
    /// The file (or `--set`) the error is in, as messages name it.
    pub fn origin(&self) -> Option<&str> {
        use ParamError::*;
        match self {
            Syntax { origin, .. }
            | UnknownKey { origin, .. }
            | NotPerInstance { origin, .. }
            | ControlInKey { origin, .. }
            | DuplicateKey { origin, .. }
            | NotANumber { origin, .. }
            | BadArray { origin, .. }
            | NotANamedValue { origin, .. }
            | NonFinite { origin, .. }
            | NestedTable { origin, .. }
            | BadBase { origin, .. }
            | BadModel { origin, .. }
            | WrongModel { origin, .. }
            | ForeignInstance { origin, .. }
            | UnknownTable { origin, .. }
            | BaseTooDeep { origin, .. }
            | BaseFile { origin, .. }
            | InlineTable { origin, .. }
            | ParameterAsTable { origin, .. }
            | OutOfRange { origin, .. }
            | Invalid { origin, .. } => Some(origin),
            File(f) => Some(f.path()),
            SetSyntax { .. }
            | SetUnknown { .. }
            | SetNotANumber { .. }
            | SetNotANamedValue { .. }
            | SetNonFinite { .. }
            | SetOutOfRange { .. } => None,
        }
    }

    /// The (1-based) line of the file the error is at, where it has one.
    pub fn line(&self) -> Option<usize> {
        use ParamError::*;
        match self {
            Syntax { line, .. }
            | UnknownKey { line, .. }
            | NotPerInstance { line, .. }
            | ControlInKey { line, .. }
            | DuplicateKey { line, .. }
            | NotANumber { line, .. }
            | BadArray { line, .. }
            | NotANamedValue { line, .. }
            | NonFinite { line, .. }
            | NestedTable { line, .. }
            | BadBase { line, .. }
            | BadModel { line, .. }
            | WrongModel { line, .. }
            | ForeignInstance { line, .. }
            | UnknownTable { line, .. }
            | BaseFile { line, .. }
            | InlineTable { line, .. }
            | ParameterAsTable { line, .. }
            | OutOfRange { line, .. } => Some(*line),
            _ => None,
        }
    }

    /// The message without its leading `ORIGIN:LINE: ` (or `ORIGIN: `), for a caller that
    /// names the place its own way (the model compiler: "`params/x.toml` line 3: …").
    pub fn reason(&self) -> String {
        let full = self.to_string();
        let Some(origin) = self.origin() else {
            return full;
        };
        let origin = echo(origin);
        let rest = full.strip_prefix(origin.as_ref()).unwrap_or(&full);
        let rest = match self.line() {
            Some(l) => rest.strip_prefix(&format!(":{l}")).unwrap_or(rest),
            None => rest,
        };
        rest.strip_prefix(": ").unwrap_or(rest).to_string()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reason_drops_the_place() {
        let e = ParamError::UnknownKey {
            key: "kk".into(),
            origin: "p.toml".into(),
            line: 3,
            suggestion: String::new(),
        };
        assert_eq!(
            e.to_string(),
            "p.toml:3: unknown parameter `kk` for model parameters"
        );
        assert_eq!(e.reason(), "unknown parameter `kk` for model parameters");
        assert_eq!((e.origin(), e.line()), (Some("p.toml"), Some(3)));
        let e = ParamError::BaseTooDeep {
            origin: "c.toml".into(),
            max: crate::MAX_BASE_DEPTH,
        };
        assert_eq!(
            e.reason(),
            "`base` files nested more than 8 levels deep (cycle?)"
        );
        // a 1 MB key gives a short line
        let e = ParamError::UnknownKey {
            key: "k".repeat(1 << 20),
            origin: "p.toml".into(),
            line: 1,
            suggestion: String::new(),
        };
        assert!(e.to_string().len() < 200, "{}", e.to_string().len());
    }
}
