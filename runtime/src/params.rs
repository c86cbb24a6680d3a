//! Loading, overriding, validating and writing parameter sets of any [`ParamSet`].
//!
//! Parameter files are TOML. Tables (`[geometry]`, `[contact]`, …) are for readability only and are
//! flattened one level: every key must be unique across the whole file, and each key names one
//! model parameter. Values are integers or floats in the unit the model text declares (see
//! [`ParamInfo::unit`]). A top-level `base = "other.toml"` key loads that file first (path
//! relative to the directory of the file that names it) and then applies this file's keys on top;
//! base files may themselves have a base, up to [`MAX_BASE_DEPTH`] levels.
//!
//! Composite models (two instances of one sub-model, e.g. `wheel_pair`) name per-instance
//! parameters `INSTANCE.NAME` (`fore.d_e`, `aft.d_e`). A table named after an instance (`[aft]`)
//! holds that instance's parameters by their plain names (`[aft] d_e = 7.5` sets `aft.d_e`; the
//! TOML dotted key `aft.d_e = 7.5` is the same thing). A plain name that is not a parameter but
//! has per-instance copies (`d_e`) is the shared default and sets every copy. Within one file
//! the plain keys are applied first and the instance tables after them, so `[aft]` overrides a
//! shared value whatever the order in the file; a file's keys come after its `base`'s.
//!
//! Every error names the parameter, the file and the line ([`ParamError`]).

use crate::model::{ParamInfo, ParamSet};
use std::collections::HashMap;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Maximum nesting of `base = "…"` files (a deeper chain is reported as a probable cycle).
pub const MAX_BASE_DEPTH: usize = 8;

/// An invalid parameter file, `--set` argument or parameter set. `Display` is one line naming the
/// parameter, the file (`origin`) and the line where it applies.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParamError {
    /// The text is not valid TOML.
    #[error("{origin}:{line}: TOML syntax error: {message}")]
    Syntax {
        origin: String,
        line: usize,
        message: String,
    },
    /// A key that is not a parameter of the model.
    #[error("{origin}:{line}: unknown parameter `{key}` for model parameters{suggestion}")]
    UnknownKey {
        key: String,
        origin: String,
        line: usize,
        /// `"; did you mean `x`?"` or empty.
        suggestion: String,
    },
    /// A key in an instance table (`[aft]`) that is not a per-instance parameter.
    /// `reason` says why and lists the instance's own parameters.
    #[error("{origin}:{line}: `{key}` cannot be set for instance `{instance}`: {reason}")]
    NotPerInstance {
        key: String,
        instance: String,
        origin: String,
        line: usize,
        reason: String,
    },
    /// A key given twice in one file (tables are flattened, so keys must be unique across them).
    #[error("{origin}:{line}: parameter `{key}` is given twice (first at line {first_line}); keys must be unique across tables")]
    DuplicateKey {
        key: String,
        origin: String,
        line: usize,
        first_line: usize,
    },
    /// A value that is not an integer or a float.
    #[error("{origin}:{line}: parameter `{key}` must be a number, found {found}")]
    NotANumber {
        key: String,
        origin: String,
        line: usize,
        found: String,
    },
    /// A value that is NaN or infinite.
    #[error("{origin}:{line}: parameter `{key}` must be finite, found {value}")]
    NonFinite {
        key: String,
        origin: String,
        line: usize,
        value: f64,
    },
    /// A table nested inside a table (only one level is flattened).
    #[error("{origin}:{line}: table `{key}` is nested more than one level deep; parameters live at the top level or in one level of tables")]
    NestedTable {
        key: String,
        origin: String,
        line: usize,
    },
    /// `base` is not a string, appears inside a table, or is used where no file path is known.
    #[error("{origin}:{line}: invalid `base`: {reason}")]
    BadBase {
        origin: String,
        line: usize,
        reason: String,
    },
    /// The chain of `base` files is longer than [`MAX_BASE_DEPTH`] (probably a cycle).
    #[error("{origin}: `base` files nested more than {max} levels deep (cycle?)")]
    BaseTooDeep { origin: String, max: usize },
    /// A file that could not be read.
    #[error("{path}: cannot read parameter file: {message}")]
    Io { path: String, message: String },
    /// A `name=value` argument without `=`.
    #[error("--set `{arg}`: expected NAME=VALUE")]
    SetSyntax { arg: String },
    /// `name=value` with an unknown name.
    #[error("--set `{arg}`: unknown parameter `{name}`{suggestion}")]
    SetUnknown {
        arg: String,
        name: String,
        suggestion: String,
    },
    /// `name=value` whose value does not parse as a number.
    #[error("--set `{arg}`: value `{value}` of parameter `{name}` is not a number")]
    SetNotANumber {
        arg: String,
        name: String,
        value: String,
    },
    /// `name=value` whose value is NaN or infinite.
    #[error("--set `{arg}`: parameter `{name}` must be finite")]
    SetNonFinite { arg: String, name: String },
    /// The loaded set violates the model's constraints ([`ParamSet::validate`]).
    #[error("{origin}: invalid parameters: {}", .violations.join("; "))]
    Invalid {
        origin: String,
        violations: Vec<String>,
    },
}

/// 1-based line of byte offset `pos` in `text`.
fn line_of(text: &str, pos: usize) -> usize {
    let pos = pos.min(text.len());
    text.as_bytes()[..pos]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
        + 1
}

/// Levenshtein edit distance (ASCII-insensitive to case).
fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.to_ascii_lowercase().chars().collect();
    let b: Vec<char> = b.to_ascii_lowercase().chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for (i, ca) in a.iter().enumerate() {
        cur[0] = i + 1;
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

/// The parameter name closest to `name` (edit distance ≤ max(2, len/3)), if any.
pub fn closest_name(name: &str, info: &[ParamInfo]) -> Option<&'static str> {
    let limit = (name.chars().count() / 3).max(2);
    info.iter()
        .map(|i| (edit_distance(name, i.name), i.name))
        .filter(|(d, _)| *d <= limit)
        .min_by_key(|(d, _)| *d)
        .map(|(_, n)| n)
}

/// Instance prefixes of a composite parameter set (`["fore", "aft"]` for names `fore.d_e`,
/// `aft.d_e`), in first-appearance order; empty for a plain model.
pub fn instance_prefixes<P: ParamSet>() -> Vec<&'static str> {
    let mut out: Vec<&'static str> = Vec::new();
    for i in P::info() {
        if let Some((pre, _)) = i.name.split_once('.') {
            if !out.contains(&pre) {
                out.push(pre);
            }
        }
    }
    out
}

/// Set parameter `name` to `value`: the parameter itself, or — for a name with per-instance
/// copies in a composite (`d_e` with `fore.d_e`, `aft.d_e`) — every copy. Returns the number of
/// values set (0: no such parameter).
pub fn set_value<P: ParamSet>(p: &mut P, name: &str, value: f64) -> usize {
    if let Some(slot) = p.get_mut(name) {
        *slot = value;
        return 1;
    }
    let mut n = 0;
    for pre in instance_prefixes::<P>() {
        if let Some(slot) = p.get_mut(&format!("{pre}.{name}")) {
            *slot = value;
            n += 1;
        }
    }
    n
}

fn suggestion<P: ParamSet>(name: &str) -> String {
    match closest_name(name, P::info()) {
        Some(n) => format!("; did you mean `{n}`?"),
        None => String::new(),
    }
}

/// Parse `text` (from `origin`, used in messages) and apply its keys on top of `P::default()`,
/// then validate. A `base` key is an error here (no directory is known): use
/// [`load_toml_file`].
pub fn load_toml<P: ParamSet>(text: &str, origin: &str) -> Result<P, ParamError> {
    let mut p = P::default();
    apply_toml(&mut p, text, origin, None, 0)?;
    validated(p, origin)
}

/// Load a parameter file, following its `base = "…"` chain (bounded by [`MAX_BASE_DEPTH`]),
/// starting from `P::default()`, then validate.
pub fn load_toml_file<P: ParamSet>(path: impl AsRef<Path>) -> Result<P, ParamError> {
    let path = path.as_ref();
    let mut p = P::default();
    apply_file(&mut p, path, 0)?;
    validated(p, &path.display().to_string())
}

/// Apply the keys of `text` on top of an existing set without validating (for layering several
/// files, or a model's embedded defaults plus a user file). `dir` resolves a `base` key; with
/// `None` a `base` key is an error.
pub fn apply_toml_text<P: ParamSet>(
    p: &mut P,
    text: &str,
    origin: &str,
    dir: Option<&Path>,
) -> Result<(), ParamError> {
    apply_toml(p, text, origin, dir, 0)
}

/// Run [`ParamSet::validate`] and turn violations into [`ParamError::Invalid`].
pub fn validated<P: ParamSet>(p: P, origin: &str) -> Result<P, ParamError> {
    match p.validate() {
        Ok(()) => Ok(p),
        Err(violations) => Err(ParamError::Invalid {
            origin: origin.to_string(),
            violations,
        }),
    }
}

fn apply_file<P: ParamSet>(p: &mut P, path: &Path, depth: usize) -> Result<(), ParamError> {
    let origin = path.display().to_string();
    if depth > MAX_BASE_DEPTH {
        return Err(ParamError::BaseTooDeep {
            origin,
            max: MAX_BASE_DEPTH,
        });
    }
    let text = std::fs::read_to_string(path).map_err(|e| ParamError::Io {
        path: origin.clone(),
        message: e.to_string(),
    })?;
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    apply_toml(p, &text, &origin, Some(&dir), depth)
}

fn apply_toml<P: ParamSet>(
    p: &mut P,
    text: &str,
    origin: &str,
    dir: Option<&Path>,
    depth: usize,
) -> Result<(), ParamError> {
    let doc = toml_edit::ImDocument::parse(text).map_err(|e| ParamError::Syntax {
        origin: origin.to_string(),
        line: e.span().map(|s| line_of(text, s.start)).unwrap_or(1),
        message: e.message().trim().to_string(),
    })?;
    let root = doc.as_table();
    let key_line = |key: &toml_edit::Key, item: &toml_edit::Item| {
        key.span()
            .or_else(|| item.span())
            .map(|s| line_of(text, s.start))
            .unwrap_or(0)
    };

    // base first, so that this file's keys override it.
    if let Some((key, item)) = root.get_key_value("base") {
        let line = key_line(key, item);
        let bad = |reason: &str| ParamError::BadBase {
            origin: origin.to_string(),
            line,
            reason: reason.to_string(),
        };
        let file = item
            .as_str()
            .ok_or_else(|| bad("expected a file name string"))?;
        let dir = dir.ok_or_else(|| {
            bad("no directory to resolve it against (load the text with load_toml_file)")
        })?;
        let base_path: PathBuf = dir.join(file);
        apply_file(p, &base_path, depth + 1)?;
    }

    let instances = instance_prefixes::<P>();
    // (key, value, line) flattened one level, with duplicate detection; keys of an instance
    // table are qualified (`[aft] d_e` -> `aft.d_e`).
    let mut seen: HashMap<String, usize> = HashMap::new();
    let mut entries: Vec<(String, toml_edit::Item, usize)> = Vec::new();
    let mut push = |k: &str, item: &toml_edit::Item, line: usize| -> Result<(), ParamError> {
        if let Some(&first_line) = seen.get(k) {
            return Err(ParamError::DuplicateKey {
                key: k.to_string(),
                origin: origin.to_string(),
                line,
                first_line,
            });
        }
        seen.insert(k.to_string(), line);
        entries.push((k.to_string(), item.clone(), line));
        Ok(())
    };
    for (k, item) in root.iter() {
        let (key, _) = root.get_key_value(k).expect("key from iteration");
        let line = key_line(key, item);
        if k == "base" {
            continue;
        }
        if let Some(table) = item.as_table_like() {
            for (k2, item2) in table.iter() {
                let (key2, _) = table.get_key_value(k2).expect("key from iteration");
                let line2 = key_line(key2, item2);
                if item2.is_table_like() {
                    return Err(ParamError::NestedTable {
                        key: format!("{k}.{k2}"),
                        origin: origin.to_string(),
                        line: line2,
                    });
                }
                if k2 == "base" {
                    return Err(ParamError::BadBase {
                        origin: origin.to_string(),
                        line: line2,
                        reason: format!("`base` must be at the top level, not in [{k}]"),
                    });
                }
                if instances.contains(&k) {
                    push(&format!("{k}.{k2}"), item2, line2)?;
                } else {
                    push(k2, item2, line2)?;
                }
            }
        } else {
            push(k, item, line)?;
        }
    }

    // plain keys (shared values) first, then instance-qualified keys
    entries.sort_by_key(|(k, _, _)| {
        k.split_once('.')
            .is_some_and(|(pre, _)| instances.contains(&pre))
    });
    for (k, item, line) in entries {
        let value = match (item.as_integer(), item.as_float()) {
            (Some(i), _) => i as f64,
            (None, Some(f)) => f,
            _ => {
                return Err(ParamError::NotANumber {
                    key: k,
                    origin: origin.to_string(),
                    line,
                    found: item.type_name().to_string(),
                })
            }
        };
        if !value.is_finite() {
            return Err(ParamError::NonFinite {
                key: k,
                origin: origin.to_string(),
                line,
                value,
            });
        }
        if set_value(p, &k, value) > 0 {
            continue;
        }
        if let Some((pre, member)) = k.split_once('.') {
            if instances.contains(&pre) {
                let allowed: Vec<&str> = P::info()
                    .iter()
                    .filter_map(|i| i.name.strip_prefix(pre)?.strip_prefix('.'))
                    .collect();
                let reason = if p.get(member).is_some() {
                    format!("`{member}` is shared by all instances (set it outside the instance tables)")
                } else {
                    format!("the model has no parameter `{member}`")
                };
                return Err(ParamError::NotPerInstance {
                    key: member.to_string(),
                    instance: pre.to_string(),
                    origin: origin.to_string(),
                    line,
                    reason: format!("{reason}; per-instance parameters: {}", allowed.join(", ")),
                });
            }
        }
        return Err(ParamError::UnknownKey {
            suggestion: suggestion::<P>(&k),
            key: k,
            origin: origin.to_string(),
            line,
        });
    }
    Ok(())
}

/// Apply one `name=value` override (command-line `--set`); a shared name of per-instance
/// parameters (`d_e` in a composite) sets every instance's copy ([`set_value`]), `aft.d_e=7.5`
/// one. Does not validate: call
/// [`validated`] after applying all overrides.
pub fn apply_set<P: ParamSet>(p: &mut P, arg: &str) -> Result<(), ParamError> {
    let Some((name, value)) = arg.split_once('=') else {
        return Err(ParamError::SetSyntax {
            arg: arg.to_string(),
        });
    };
    let (name, value) = (name.trim(), value.trim());
    if name.is_empty() {
        return Err(ParamError::SetSyntax {
            arg: arg.to_string(),
        });
    }
    let parsed: f64 = value.parse().map_err(|_| ParamError::SetNotANumber {
        arg: arg.to_string(),
        name: name.to_string(),
        value: value.to_string(),
    })?;
    if !parsed.is_finite() {
        return Err(ParamError::SetNonFinite {
            arg: arg.to_string(),
            name: name.to_string(),
        });
    }
    if set_value(p, name, parsed) == 0 {
        return Err(ParamError::SetUnknown {
            arg: arg.to_string(),
            name: name.to_string(),
            suggestion: suggestion::<P>(name),
        });
    }
    Ok(())
}

/// Format an `f64` so that TOML reads it back as the same float (always with `.` or an
/// exponent so it is never taken for an integer).
fn toml_float(x: f64) -> String {
    if x.is_nan() {
        return "nan".into();
    }
    if x.is_infinite() {
        return if x > 0.0 { "inf".into() } else { "-inf".into() };
    }
    let s = format!("{x:?}");
    if s.contains(['.', 'e', 'E']) {
        s
    } else {
        format!("{s}.0")
    }
}

/// The full parameter set as a flat TOML document (`name = value  # unit, doc`), in declaration
/// order, for stamping outputs. [`load_toml`] reads it back to the same values.
pub fn to_toml<P: ParamSet>(p: &P) -> String {
    let mut out = String::new();
    for info in P::info() {
        let v = p.get(info.name).unwrap_or(f64::NAN);
        let _ = writeln!(
            out,
            "{} = {}  # {}, {}",
            info.name,
            toml_float(v),
            info.unit,
            info.doc.replace('\n', " ")
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn distance_and_lines() {
        assert_eq!(edit_distance("K_rod", "K_rod"), 0);
        assert_eq!(edit_distance("K_rd", "K_rod"), 1);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(line_of("a\nb\nc", 2), 2);
        assert_eq!(line_of("a\nb\nc", 0), 1);
        assert_eq!(toml_float(1.0), "1.0");
        assert_eq!(toml_float(1e-5), "1e-5");
        assert_eq!(toml_float(-3.5), "-3.5");
    }
}
