//! The input rules applied to the runtime's parameter sets ([`ParamSet`], which the code the
//! model DSL generates implements): loading a set from a parameter file or text
//! ([`load_toml_file`], [`apply_toml_file`], …), one `NAME=VALUE` text ([`apply_set`]), the
//! constraints ([`validated`]) and the flat stamp of a set that reads back bit for bit
//! ([`to_toml`]). The rules themselves are [`crate::load`]'s and [`crate::Schema`]'s; this
//! module only connects them to `ParamSet` ([`schema`], [`apply`]).
//!
//! A hand-written set that declares no parameters (`ParamSet::info` empty) takes every key as a
//! parameter of its own ([`Schema::open`]; its `get_mut` decides).

use std::fmt::Write as _;
use std::path::Path;

use squeal_runtime::ParamSet;

use crate::assign::parse_assignment;
use crate::literal::toml_float;
use crate::load::{load_file, load_text, Setting};
use crate::schema::{Schema, ValueError};

pub use crate::error::{ParamError, SNIPPET_CHARS};
pub use crate::file::{read_text_file, FileError, MAX_FILE_BYTES};
pub use crate::literal::{check_float_literal, LiteralRange};
pub use crate::load::{Catalog, MAX_BASE_DEPTH, MODEL_KEY};
pub use crate::suggest::edit_distance;

/// The schema of `P`: its parameters' names, instances and named values (no grouping tables
/// declared: a model's are the tables of its defaults file, which `squeal-analysis` adds).
pub fn schema<P: ParamSet>() -> Schema<'static> {
    if P::info().is_empty() {
        return Schema::open(P::MODEL);
    }
    Schema::new(P::MODEL, P::info().iter().map(|i| i.name))
        .with_instances(P::instances())
        .with_named_values(P::named_values)
}

/// Apply `settings` in order (each names a parameter of `P`, as [`schema`] resolves them).
pub fn apply<P: ParamSet>(p: &mut P, settings: &[Setting]) {
    for s in settings {
        if let Some(slot) = p.get_mut(&s.name) {
            *slot = s.value;
        }
    }
}

/// Parse `text` (from `origin`, used in messages) and apply its keys on top of `P::default()`,
/// then validate. A `base` key is an error here (no directory is known): use
/// [`load_toml_file`].
pub fn load_toml<P: ParamSet>(text: &str, origin: &str) -> Result<P, ParamError> {
    let mut p = P::default();
    apply_toml_text(&mut p, text, origin, None)?;
    validated(p, origin)
}

/// Load a parameter file, following its `base = "…"` chain (bounded by [`MAX_BASE_DEPTH`]),
/// starting from `P::default()`, then validate.
pub fn load_toml_file<P: ParamSet>(path: impl AsRef<Path>) -> Result<P, ParamError> {
    let path = path.as_ref();
    let mut p = P::default();
    apply_toml_file(&mut p, path, &Catalog::EMPTY)?;
    validated(p, &path.display().to_string())
}

/// Apply the keys of the parameter file `path` (read by [`read_text_file`], its `base` chain
/// followed) on top of an existing set without validating; `catalog` names the other models'
/// instance tables ([`Catalog`]).
pub fn apply_toml_file<P: ParamSet>(
    p: &mut P,
    path: impl AsRef<Path>,
    catalog: &Catalog,
) -> Result<(), ParamError> {
    let loaded = load_file(&schema::<P>(), path.as_ref(), catalog)?;
    apply(p, &loaded.settings);
    Ok(())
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
    apply_toml_text_in(p, text, origin, dir, &Catalog::EMPTY)
}

/// [`apply_toml_text`] knowing the other models' instance tables ([`Catalog`]).
pub fn apply_toml_text_in<P: ParamSet>(
    p: &mut P,
    text: &str,
    origin: &str,
    dir: Option<&Path>,
    catalog: &Catalog,
) -> Result<(), ParamError> {
    let loaded = load_text(&schema::<P>(), text, origin, dir, catalog)?;
    apply(p, &loaded.settings);
    Ok(())
}

/// Apply one `NAME=VALUE` text (as `--set` takes it, [`parse_assignment`]): the name is checked
/// first, then the value (a number, or one of the parameter's named values); a shared name of
/// per-instance parameters (`d_e` in a composite) sets every instance's copy, `aft.d_e=7.5`
/// one. Does not validate: call [`validated`] after applying all overrides.
pub fn apply_set<P: ParamSet>(p: &mut P, arg: &str) -> Result<(), ParamError> {
    let (name, value) = parse_assignment(arg).map_err(|reason| ParamError::SetSyntax {
        arg: arg.to_string(),
        reason,
    })?;
    let s = schema::<P>();
    let Some(target) = s.target(&name) else {
        return Err(ParamError::SetUnknown {
            arg: arg.to_string(),
            suggestion: s.suggestion(&name),
            name,
        });
    };
    let arg = arg.to_string();
    let x = s.value(&name, &value).map_err(|e| match e {
        ValueError::NotANumber { name, value } => ParamError::SetNotANumber { arg, name, value },
        ValueError::NotANamedValue {
            name,
            value,
            choices,
        } => ParamError::SetNotANamedValue {
            arg,
            name,
            value,
            choices,
        },
        ValueError::NonFinite { name, .. } => ParamError::SetNonFinite { arg, name },
        ValueError::OutOfRange {
            name,
            value,
            problem,
        } => ParamError::SetOutOfRange {
            arg,
            name,
            value,
            problem,
        },
    })?;
    for n in target.names() {
        if let Some(slot) = p.get_mut(n) {
            *slot = x;
        }
    }
    Ok(())
}

/// Set parameter `name` to `value`: the parameter itself, every element of a family, or — for
/// a name with per-instance copies in a composite (`d_e` with `fore.d_e`, `aft.d_e`) — every
/// copy ([`Schema::target`]). Returns the number of values set (0: no such parameter).
pub fn set_value<P: ParamSet>(p: &mut P, name: &str, value: f64) -> usize {
    if let Some(slot) = p.get_mut(name) {
        *slot = value;
        return 1;
    }
    let Some(target) = schema::<P>().target(name) else {
        return 0;
    };
    let mut n = 0;
    for t in target.names() {
        if let Some(slot) = p.get_mut(t) {
            *slot = value;
            n += 1;
        }
    }
    n
}

/// Instance prefixes of a composite parameter set: `ParamSet::instances`, or for a
/// hand-written set that declares none, the prefixes of its names (`["fore", "aft"]` for names
/// `fore.d_e`, `aft.d_e`) in first-appearance order; empty for a plain model.
pub fn instance_prefixes<P: ParamSet>() -> Vec<&'static str> {
    schema::<P>().instances().to_vec()
}

/// Run `ParamSet::validate` and turn violations into [`ParamError::Invalid`].
pub fn validated<P: ParamSet>(p: P, origin: &str) -> Result<P, ParamError> {
    match p.validate() {
        Ok(()) => Ok(p),
        Err(violations) => Err(ParamError::Invalid {
            origin: origin.to_string(),
            violations,
        }),
    }
}

/// A parameter name as a TOML key: its `.`-separated segments bare where TOML allows
/// (`fore.d_e`), quoted otherwise (`fore."K1[3]"`).
fn toml_key(name: &str) -> String {
    let bare = |s: &str| {
        !s.is_empty()
            && s.bytes()
                .all(|b| b.is_ascii_alphanumeric() || b == b'_' || b == b'-')
    };
    name.split('.')
        .map(|seg| {
            if bare(seg) {
                seg.to_string()
            } else {
                format!("\"{}\"", seg.escape_debug())
            }
        })
        .collect::<Vec<_>>()
        .join(".")
}

/// The full parameter set as a flat TOML document (`model = "NAME"` if the set names its model,
/// then `name = value  # unit, doc` in declaration order), for stamping outputs. [`load_toml`]
/// reads it back to the same values.
pub fn to_toml<P: ParamSet>(p: &P) -> String {
    let mut out = String::new();
    if !P::MODEL.is_empty() {
        let _ = writeln!(out, "{MODEL_KEY} = \"{}\"", P::MODEL);
    }
    for info in P::info() {
        let v = p.get(info.name).unwrap_or(f64::NAN);
        let _ = writeln!(
            out,
            "{} = {}  # {}, {}",
            toml_key(info.name),
            toml_float(v),
            info.unit,
            info.doc.replace(['\n', '\r'], " ")
        );
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_are_quoted_where_toml_needs_it() {
        assert_eq!(toml_key("P_net"), "P_net");
        assert_eq!(toml_key("fore.d_e"), "fore.d_e");
        assert_eq!(toml_key("K1[3]"), "\"K1[3]\"");
        assert_eq!(toml_key("fore.L_tt[2]"), "fore.\"L_tt[2]\"");
    }
}
