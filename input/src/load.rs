//! Parameter files: TOML text (with spans, for file:line in every message) read against a
//! [`Schema`] into the parameter values it sets, in the order they apply ([`Loaded`]).
//!
//! The rules (docs/conventions.md, "Parameter files"):
//! * Tables (`[geometry]`, `[contact]`, …) are for readability and are flattened one level:
//!   every key must be unique across the whole file, and each key names a parameter, a family
//!   (`K1 = 9000.0` sets every element, `K1 = [..]` one value per element) or, in a composite,
//!   the shared name of per-instance parameters (`d_e` sets `fore.d_e` and `aft.d_e`). Values
//!   are integers or floats in the parameter's unit, or one of its named values
//!   (`contact_mode = "partial"`). The key is checked before its value.
//! * In a composite, a table named after an instance (`[aft]`) holds that instance's own
//!   parameters by their plain names (`[aft] d_e = 7.5` sets `aft.d_e`, as the dotted key
//!   `aft.d_e = 7.5` does). Any other table must be one of the model's grouping tables (the
//!   tables of its defaults file and that file's bases, [`Schema::with_groups`]): `[aftt]` is
//!   an error that suggests `[aft]`, not a group of shared values.
//! * Where two keys of a file set the same parameter, the more specific wins whatever their
//!   order in the file ([`crate::schema::Rank`]): an instance's key over a shared one, then an
//!   element (`"K1[3]"`) over its family (`K1`). A file's keys apply after its `base`'s.
//! * A top-level `base = "other.toml"` loads that file first (path relative to the directory of
//!   the file naming it), up to [`MAX_BASE_DEPTH`] levels.
//! * A top-level `model = "NAME"` says which model a file is for: the first `model` key along
//!   the `base` chain must name the schema's model; below a file that names its model, a base
//!   may be another model's (`wheel_pair.toml` builds on `single_wheel.toml`). Given a
//!   [`Catalog`] of the other models, a table named after an instance this model does not have
//!   (`[fore]` for `single_wheel`) is rejected as "a file for that model".
//! * Values are plain `name = value` lines and `[table]` headers: an inline table
//!   (`k = {v = 1}`) is rejected, and so is a table named after a parameter (`[P_net]`). A float
//!   literal that does not survive conversion to `f64` (`1e-400`, `1e400`) is rejected rather
//!   than silently changed.
//!
//! Every file (the one named and each `base`) is read through [`read_text_file`] (regular files
//! of at most 16 MiB). Parsing is O(n log n) in the file length (line numbers come from one
//! index of line starts).

use std::collections::{HashMap, HashSet};
use std::path::{Path, PathBuf};

use crate::echo::echo;
use crate::error::{known_tables, ParamError, SNIPPET_CHARS};
use crate::file::read_text_file;
use crate::literal::check_float_literal;
use crate::schema::{choice_list, Rank, Schema};
use crate::suggest::closest;

/// The top-level key naming the model a parameter file is for (`model = "single_wheel"`).
pub const MODEL_KEY: &str = "model";

/// The top-level key naming the file a parameter file builds on (`base = "single_wheel.toml"`).
pub const BASE_KEY: &str = "base";

/// Maximum nesting of `base = "…"` files (a deeper chain is reported as a probable cycle).
pub const MAX_BASE_DEPTH: usize = 8;

/// What a loader knows beyond the parameter set it loads: the instance names of every model
/// (`(model, instances)`, e.g. `("wheel_pair", &["fore", "aft"])`), so that a table named after an
/// instance of another model (`[fore]` in a file loaded for `single_wheel`) is rejected with "is
/// this file for wheel_pair?" instead of being flattened into shared values.
/// [`Catalog::EMPTY`] knows no other model (such tables are then plain tables).
#[derive(Debug, Clone, Copy, Default)]
pub struct Catalog<'a> {
    pub models: &'a [(&'a str, &'a [&'a str])],
}

impl Catalog<'_> {
    /// A catalog of no models.
    pub const EMPTY: Catalog<'static> = Catalog { models: &[] };
}

/// One parameter value a file sets.
#[derive(Debug, Clone, PartialEq)]
pub struct Setting {
    /// The parameter's public name (`fore.K1[3]`).
    pub name: String,
    pub value: f64,
    /// The grouping table of the key that set it (`geometry`); `None` for a top-level key or
    /// one of an instance table.
    pub table: Option<String>,
}

/// What a parameter file (with its `base` chain) sets.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct Loaded {
    /// The values in the order they apply: a base's before the file naming it, and within a
    /// file from the least specific key to the most (module docs). Applying them in order gives
    /// the same set whatever the order of the keys in each file.
    pub settings: Vec<Setting>,
    /// The grouping tables the files use (not instance tables), in order of first appearance.
    pub tables: Vec<String>,
    /// The files read: the one named, then its bases in order.
    pub files: Vec<PathBuf>,
}

/// Load the parameter file `path` (read by [`read_text_file`], its `base` chain followed).
pub fn load_file(schema: &Schema, path: &Path, catalog: &Catalog) -> Result<Loaded, ParamError> {
    let mut out = Loaded::default();
    let mut tables = HashSet::new();
    let mut cx = Cx {
        schema,
        catalog,
        out: &mut out,
        tables: &mut tables,
    };
    cx.file(path, &Chain::TOP)?;
    Ok(out)
}

/// Load the parameter text `text` (from `origin`, used in messages). `dir` resolves a `base`
/// key; with `None` a `base` key is an error.
pub fn load_text(
    schema: &Schema,
    text: &str,
    origin: &str,
    dir: Option<&Path>,
    catalog: &Catalog,
) -> Result<Loaded, ParamError> {
    let mut out = Loaded::default();
    let mut tables = HashSet::new();
    let mut cx = Cx {
        schema,
        catalog,
        out: &mut out,
        tables: &mut tables,
    };
    cx.text(text, origin, dir, &Chain::TOP)?;
    Ok(out)
}

/// Where a file sits in its `base` chain.
struct Chain {
    /// 0 for the file named by the caller, n for its n-th `base`.
    depth: usize,
    /// A file above this one in the chain names its model (then a `model` key here is not
    /// checked: a composite's file may build on a component's file).
    model_named: bool,
}

impl Chain {
    const TOP: Chain = Chain {
        depth: 0,
        model_named: false,
    };
}

struct Cx<'c, 's> {
    schema: &'c Schema<'s>,
    catalog: &'c Catalog<'c>,
    out: &'c mut Loaded,
    tables: &'c mut HashSet<String>,
}

/// A TOML parser message on one line: toml_edit's messages may span several.
pub(crate) fn one_line(message: &str) -> String {
    message
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join("; ")
}

/// Byte offsets of the line starts of a text, for 1-based line numbers of byte offsets in
/// O(log n) each (a scan per key made loading quadratic in the file length).
pub(crate) struct LineIndex {
    starts: Vec<usize>,
}

impl LineIndex {
    pub(crate) fn new(text: &str) -> Self {
        let mut starts = vec![0];
        starts.extend(
            text.bytes()
                .enumerate()
                .filter(|&(_, b)| b == b'\n')
                .map(|(i, _)| i + 1),
        );
        LineIndex { starts }
    }

    /// 1-based line of byte offset `pos` (the number of line starts at or before it).
    pub(crate) fn line(&self, pos: usize) -> usize {
        self.starts.partition_point(|&s| s <= pos)
    }

    /// The text of 1-based line `line`, trimmed and quoted through [`echo`] (at most
    /// [`SNIPPET_CHARS`] characters).
    pub(crate) fn snippet(&self, text: &str, line: usize) -> String {
        let start = self
            .starts
            .get(line.wrapping_sub(1))
            .copied()
            .unwrap_or(text.len());
        let end = self.starts.get(line).map_or(text.len(), |&s| s - 1);
        let l = text.get(start..end.max(start)).unwrap_or("").trim();
        debug_assert!(echo(l).chars().count() <= SNIPPET_CHARS);
        echo(l).into_owned()
    }
}

/// The source text of a value (its span in `text`), trimmed.
fn literal<'t>(text: &'t str, item: &toml_edit::Item) -> Option<&'t str> {
    item.span().and_then(|s| text.get(s)).map(str::trim)
}

/// One key of a file, flattened: its name (qualified by its instance table), the instance table
/// it is in, the value and its line.
struct Entry<'d> {
    key: String,
    instance: Option<&'d str>,
    /// The grouping table the key is in.
    table: Option<&'d str>,
    item: &'d toml_edit::Item,
    line: usize,
}

impl Cx<'_, '_> {
    fn file(&mut self, path: &Path, chain: &Chain) -> Result<(), ParamError> {
        let origin = path.display().to_string();
        if chain.depth > MAX_BASE_DEPTH {
            return Err(ParamError::BaseTooDeep {
                origin,
                max: MAX_BASE_DEPTH,
            });
        }
        let text = read_text_file(path, "parameter file")?;
        self.out.files.push(path.to_path_buf());
        let dir = match path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        self.text(&text, &origin, Some(&dir), chain)
    }

    fn text(
        &mut self,
        text: &str,
        origin: &str,
        dir: Option<&Path>,
        chain: &Chain,
    ) -> Result<(), ParamError> {
        let schema = self.schema;
        let lines = LineIndex::new(text);
        let doc = toml_edit::ImDocument::parse(text).map_err(|e| {
            let line = e.span().map(|s| lines.line(s.start)).unwrap_or(1);
            ParamError::Syntax {
                origin: origin.to_string(),
                line,
                message: one_line(e.message()),
                source_line: lines.snippet(text, line),
            }
        })?;
        let root = doc.as_table();
        let key_line = |key: &toml_edit::Key, item: &toml_edit::Item| {
            key.span()
                .or_else(|| item.span())
                .map(|s| lines.line(s.start))
                .unwrap_or(0)
        };

        // The model the file is for: the first `model` key along the chain must name the
        // schema's model.
        let mut model_named = chain.model_named;
        if let Some((key, item)) = root.get_key_value(MODEL_KEY) {
            let line = key_line(key, item);
            let found = item.as_str().ok_or_else(|| ParamError::BadModel {
                origin: origin.to_string(),
                line,
                reason: format!("expected a model name string, found {}", item.type_name()),
            })?;
            if !model_named && !schema.model().is_empty() && found != schema.model() {
                return Err(ParamError::WrongModel {
                    origin: origin.to_string(),
                    line,
                    found: found.to_string(),
                    expected: schema.model().to_string(),
                    via_base: chain.depth > 0,
                });
            }
            model_named = true;
        }

        // base first, so that this file's keys override it.
        if let Some((key, item)) = root.get_key_value(BASE_KEY) {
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
                bad("no directory to resolve it against (a text that is not a file, such as a model's embedded defaults, cannot name a base)")
            })?;
            let base_chain = Chain {
                depth: chain.depth + 1,
                model_named,
            };
            self.file(&dir.join(file), &base_chain)
                .map_err(|e| match e {
                    // The base file itself is unreadable: name the key that referenced it.
                    ParamError::File(source) => ParamError::BaseFile {
                        origin: origin.to_string(),
                        line,
                        source,
                    },
                    other => other,
                })?;
        }

        // A table (header, dotted key or inline) named after a parameter: `[P_net]`,
        // `P_net.v = 1`, `P_net = {v = 1}`.
        let parameter_as_table = |name: &str, table: &dyn toml_edit::TableLike, line: usize| {
            let mut values = table
                .iter()
                .filter(|(_, v)| v.is_integer() || v.is_float())
                .map(|(_, v)| literal(text, v).unwrap_or("VALUE"));
            let example = match (values.next(), values.next(), table.len()) {
                (Some(v), None, 1) => v.to_string(),
                _ => "VALUE".to_string(),
            };
            ParamError::ParameterAsTable {
                key: name.to_string(),
                origin: origin.to_string(),
                line,
                example,
            }
        };
        let check_table = |name: &str, item: &toml_edit::Item, line: usize| {
            let Some(table) = item.as_table_like() else {
                return Ok(());
            };
            if schema.is_parameter(name) {
                return Err(parameter_as_table(name, table, line));
            }
            if item.is_inline_table() {
                return Err(ParamError::InlineTable {
                    key: name.to_string(),
                    origin: origin.to_string(),
                    line,
                });
            }
            Ok(())
        };
        let no_control = |k: &str, line: usize| {
            if k.chars().any(char::is_control) {
                Err(ParamError::ControlInKey {
                    key: k.escape_debug().to_string(),
                    origin: origin.to_string(),
                    line,
                })
            } else {
                Ok(())
            }
        };

        // (key, value, line) flattened one level, with duplicate detection; keys of an
        // instance table are qualified (`[aft] d_e` -> `aft.d_e`).
        let mut seen: HashMap<String, usize> = HashMap::new();
        let mut entries: Vec<Entry> = Vec::new();
        fn push<'d>(
            e: Entry<'d>,
            entries: &mut Vec<Entry<'d>>,
            seen: &mut HashMap<String, usize>,
            origin: &str,
        ) -> Result<(), ParamError> {
            if let Some(&first_line) = seen.get(&e.key) {
                return Err(ParamError::DuplicateKey {
                    key: e.key,
                    origin: origin.to_string(),
                    line: e.line,
                    first_line,
                });
            }
            seen.insert(e.key.clone(), e.line);
            entries.push(e);
            Ok(())
        }
        for (k, item) in root.iter() {
            let (key, _) = root.get_key_value(k).expect("key from iteration");
            let line = key_line(key, item);
            if k == BASE_KEY || k == MODEL_KEY {
                continue;
            }
            no_control(k, line)?;
            check_table(k, item, line)?;
            let Some(table) = item.as_table_like() else {
                push(
                    Entry {
                        key: k.to_string(),
                        instance: None,
                        table: None,
                        item,
                        line,
                    },
                    &mut entries,
                    &mut seen,
                    origin,
                )?;
                continue;
            };
            let instance = schema.is_instance(k).then_some(k);
            if instance.is_none() {
                self.grouping_table(k, origin, line)?;
            }
            for (k2, item2) in table.iter() {
                let (key2, _) = table.get_key_value(k2).expect("key from iteration");
                let line2 = key_line(key2, item2);
                no_control(k2, line2)?;
                let qualified = format!("{k}.{k2}");
                if item2.is_table_like() {
                    check_table(k2, item2, line2)?;
                    check_table(&qualified, item2, line2)?;
                    return Err(ParamError::NestedTable {
                        key: qualified,
                        origin: origin.to_string(),
                        line: line2,
                    });
                }
                if k2 == BASE_KEY {
                    return Err(ParamError::BadBase {
                        origin: origin.to_string(),
                        line: line2,
                        reason: format!("`base` must be at the top level, not in [{}]", echo(k)),
                    });
                }
                if k2 == MODEL_KEY {
                    return Err(ParamError::BadModel {
                        origin: origin.to_string(),
                        line: line2,
                        reason: format!(
                            "`{MODEL_KEY}` must be at the top level, not in [{}]",
                            echo(k)
                        ),
                    });
                }
                let key = if instance.is_some() {
                    qualified
                } else {
                    k2.to_string()
                };
                push(
                    Entry {
                        key,
                        instance,
                        table: if instance.is_some() { None } else { Some(k) },
                        item: item2,
                        line: line2,
                    },
                    &mut entries,
                    &mut seen,
                    origin,
                )?;
            }
        }

        // Every key checked in file order (its name, then its value), then applied from the
        // least specific to the most (a stable sort keeps equally specific keys, which never
        // overlap, in file order).
        let mut resolved: Vec<(Rank, Vec<crate::load::Setting>)> = Vec::new();
        for e in &entries {
            resolved.push(self.entry(e, text, origin)?);
        }
        resolved.sort_by_key(|(rank, _)| *rank);
        self.out
            .settings
            .extend(resolved.into_iter().flat_map(|(_, s)| s));
        Ok(())
    }

    /// A table that is not one of this model's instances: another model's instance table
    /// (catalog), or in a composite one of the model's grouping tables.
    fn grouping_table(&mut self, k: &str, origin: &str, line: usize) -> Result<(), ParamError> {
        let schema = self.schema;
        if let Some((model, _)) = self
            .catalog
            .models
            .iter()
            .find(|(m, inst)| *m != schema.model() && inst.contains(&k))
        {
            return Err(ParamError::ForeignInstance {
                table: k.to_string(),
                model: model.to_string(),
                this_model: schema.model().to_string(),
                origin: origin.to_string(),
                line,
            });
        }
        if let Some(groups) = schema.groups() {
            if !schema.instances().is_empty() && !groups.iter().any(|g| g == k) {
                let known: Vec<&str> = schema
                    .instances()
                    .iter()
                    .copied()
                    .chain(groups.iter().map(String::as_str))
                    .collect();
                let suggestion = closest(k, known)
                    .map(|c| format!("; did you mean `[{c}]`?"))
                    .unwrap_or_default();
                return Err(ParamError::UnknownTable {
                    table: k.to_string(),
                    known: known_tables(schema.model(), schema.instances(), groups),
                    suggestion,
                    origin: origin.to_string(),
                    line,
                });
            }
        }
        if self.tables.insert(k.to_string()) {
            self.out.tables.push(k.to_string());
        }
        Ok(())
    }

    /// One key: its name checked against the schema, then its value; the values it sets.
    fn entry(
        &self,
        e: &Entry,
        text: &str,
        origin: &str,
    ) -> Result<(Rank, Vec<Setting>), ParamError> {
        let schema = self.schema;
        let (k, item, line) = (&e.key, e.item, e.line);
        let Some(target) = schema.target(k) else {
            let instance = e.instance.or_else(|| {
                k.split_once('.')
                    .map(|(pre, _)| pre)
                    .filter(|pre| schema.is_instance(pre))
            });
            if let Some(pre) = instance {
                let member = &k[pre.len() + 1..];
                let mut allowed: Vec<&str> = Vec::new();
                for n in schema.names() {
                    if let Some(m) = n.strip_prefix(pre).and_then(|r| r.strip_prefix('.')) {
                        let m = m.split_once('[').map_or(m, |(f, _)| f);
                        if !allowed.contains(&m) {
                            allowed.push(m);
                        }
                    }
                }
                let reason = if schema.target(member).is_some() {
                    format!(
                        "`{}` is shared by all instances (set it outside the instance tables)",
                        echo(member)
                    )
                } else {
                    format!("the model has no parameter `{}`", echo(member))
                };
                return Err(ParamError::NotPerInstance {
                    key: member.to_string(),
                    instance: pre.to_string(),
                    origin: origin.to_string(),
                    line,
                    reason: format!(
                        "{reason}; per-instance parameters: {}",
                        if allowed.is_empty() {
                            "(none)".to_string()
                        } else {
                            allowed.join(", ")
                        }
                    ),
                });
            }
            return Err(ParamError::UnknownKey {
                suggestion: schema.suggestion(k),
                key: k.clone(),
                origin: origin.to_string(),
                line,
            });
        };
        let rank = target.rank;
        if let Some(array) = item.as_array() {
            let bad = |reason: String| ParamError::BadArray {
                key: k.clone(),
                origin: origin.to_string(),
                line,
                reason,
            };
            if !target.is_family() {
                return Err(bad(
                    "an array sets the elements of a family; this is not a family parameter".into(),
                ));
            }
            let mut values = Vec::with_capacity(array.len());
            for v in array.iter() {
                let x = match (v.as_integer(), v.as_float()) {
                    (Some(i), _) => i as f64,
                    (None, Some(f)) => f,
                    _ => return Err(bad(format!("expected numbers, found {}", v.type_name()))),
                };
                if let Some(lit) = v.span().and_then(|s| text.get(s)).map(str::trim) {
                    if let Err(problem) = check_float_literal(lit, x) {
                        return Err(bad(format!("`{}` {problem}", echo(lit))));
                    }
                }
                if !x.is_finite() {
                    return Err(bad(format!("{x} is not finite")));
                }
                values.push(x);
            }
            let mut out = Vec::new();
            for g in &target.groups {
                if g.len() != values.len() {
                    return Err(bad(format!(
                        "the family has {} elements ({} … {}), but the array has {} values",
                        g.len(),
                        g[0],
                        g[g.len() - 1],
                        values.len()
                    )));
                }
                out.extend(g.iter().zip(&values).map(|(n, x)| Setting {
                    name: n.clone(),
                    value: *x,
                    table: e.table.map(str::to_string),
                }));
            }
            return Ok((rank, out));
        }
        let named = schema.named_values_of(&target);
        let value = match (item.as_integer(), item.as_float(), item.as_str()) {
            (Some(i), _, _) => i as f64,
            (None, Some(f), _) => f,
            (None, None, Some(name)) if !named.is_empty() => {
                match named.iter().find(|(n, _)| *n == name) {
                    Some(&(_, v)) => v,
                    None => {
                        return Err(ParamError::NotANamedValue {
                            key: k.clone(),
                            origin: origin.to_string(),
                            line,
                            value: name.to_string(),
                            choices: choice_list(named),
                        })
                    }
                }
            }
            _ => {
                return Err(ParamError::NotANumber {
                    key: k.clone(),
                    origin: origin.to_string(),
                    line,
                    found: item.type_name().to_string(),
                })
            }
        };
        if let Some(lit) = literal(text, item).filter(|_| item.as_str().is_none()) {
            if let Err(problem) = check_float_literal(lit, value) {
                return Err(ParamError::OutOfRange {
                    key: k.clone(),
                    origin: origin.to_string(),
                    line,
                    literal: lit.to_string(),
                    problem,
                });
            }
        }
        if !value.is_finite() {
            return Err(ParamError::NonFinite {
                key: k.clone(),
                origin: origin.to_string(),
                line,
                value,
            });
        }
        let out = target
            .names()
            .map(|n| Setting {
                name: n.to_string(),
                value,
                table: e.table.map(str::to_string),
            })
            .collect();
        Ok((rank, out))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    const MODES: &[(&str, f64)] = &[("full", 0.0), ("partial", 1.0)];

    /// A composite: shared `k`, family `K[1..3]`, per-instance `d` and family `L[1..2]` of
    /// instances `a`, `b`, named values of `mode`; grouping tables `geometry`, `lug`.
    fn pair() -> Schema<'static> {
        Schema::new(
            "pair",
            [
                "k", "K[1]", "K[2]", "K[3]", "mode", "a.d", "b.d", "a.L[1]", "a.L[2]", "b.L[1]",
                "b.L[2]",
            ],
        )
        .with_instances(&["a", "b"])
        .with_named_values(|n| if n == "mode" { MODES } else { &[] })
        .with_groups(Some(vec!["geometry".into(), "lug".into()]))
    }

    fn values(schema: &Schema, text: &str) -> Result<BTreeMap<String, f64>, ParamError> {
        let l = load_text(schema, text, "p.toml", None, &Catalog::EMPTY)?;
        Ok(l.settings.into_iter().map(|s| (s.name, s.value)).collect())
    }

    #[test]
    fn an_element_wins_over_its_family_whatever_the_order() {
        let s = pair();
        for text in [
            "\"K[2]\" = 5.0\nK = 9.0\n",
            "K = 9.0\n\"K[2]\" = 5.0\n",
            "[geometry]\n\"K[2]\" = 5.0\n[lug]\nK = 9.0\n",
            "[lug]\nK = [9.0, 9.0, 9.0]\n[geometry]\n\"K[2]\" = 5.0\n",
        ] {
            let v = values(&s, text).unwrap();
            assert_eq!(
                (v["K[1]"], v["K[2]"], v["K[3]"]),
                (9.0, 5.0, 9.0),
                "{text:?}"
            );
        }
        // an instance's key over a shared one, whatever the order; then element over family
        for text in [
            "[a]\nL = 2.0\n[geometry]\n\"L[2]\" = 7.0\nd = 1.0\n",
            "\"L[2]\" = 7.0\nd = 1.0\n[a]\nL = 2.0\n",
        ] {
            let v = values(&s, text).unwrap();
            assert_eq!(
                (v["a.L[1]"], v["a.L[2]"], v["b.L[2]"], v["a.d"], v["b.d"]),
                (2.0, 2.0, 7.0, 1.0, 1.0),
                "{text:?}"
            );
        }
        let v = values(&s, "[a]\n\"L[2]\" = 3.0\nL = 2.0\n").unwrap();
        assert_eq!((v["a.L[1]"], v["a.L[2]"]), (2.0, 3.0));
    }

    #[test]
    fn a_table_of_a_composite_is_an_instance_or_a_grouping_table() {
        let s = pair();
        let e = values(&s, "[aa]\nd = 7.0\n").unwrap_err();
        assert!(
            matches!(&e, ParamError::UnknownTable { table, line: 1, suggestion, .. }
                if table == "aa" && suggestion == "; did you mean `[a]`?"),
            "{e:?}"
        );
        assert_eq!(
            e.to_string(),
            "p.toml:1: unknown table `[aa]`; did you mean `[a]`? (model `pair` has the instance tables [a], [b] and the grouping tables [geometry], [lug]; docs/conventions.md, \"Parameter files\")"
        );
        let e = values(&s, "k = 1.0\ngeometr.k = 2.0\n").unwrap_err();
        assert!(
            e.to_string()
                .contains("unknown table `[geometr]`; did you mean `[geometry]`?"),
            "dotted keys are tables: {e}"
        );
        let e = values(&s, "[middle]\nk = 1.0\n").unwrap_err();
        assert!(
            matches!(&e, ParamError::UnknownTable { suggestion, .. } if suggestion.is_empty()),
            "{e:?}"
        );
        // a table named after a parameter is that error first
        assert!(matches!(
            values(&s, "[d]\nx = 1.0\n"),
            Err(ParamError::ParameterAsTable { .. })
        ));
        assert!(values(&s, "[lug]\nk = 2.0\n[b]\nd = 1.0\n").is_ok());
        // without declared groups (a hand-written set) any other table groups shared keys
        let lax = pair().with_groups(None);
        assert_eq!(values(&lax, "[middle]\nk = 1.0\n").unwrap()["k"], 1.0);
        // a plain model takes any table
        let plain = Schema::new("", ["k"]).with_groups(Some(Vec::new()));
        assert_eq!(values(&plain, "[any]\nk = 1.0\n").unwrap()["k"], 1.0);
        // the tables a file uses, in order of first appearance
        let l = load_text(
            &lax,
            "[lug]\nk = 1.0\n[a]\nd = 2.0\n[x]\nmode = 1\n",
            "p",
            None,
            &Catalog::EMPTY,
        )
        .unwrap();
        assert_eq!(l.tables, ["lug", "x"]);
        assert_eq!(l.settings[0].table.as_deref(), Some("lug"));
    }

    #[test]
    fn a_key_is_checked_before_its_value() {
        let s = pair();
        // no such parameter: said so, whatever the value
        for text in [
            "contact_mode = \"partial\"\n",
            "zz = [1, 2]\n",
            "zz = true\n",
        ] {
            let e = values(&s, text).unwrap_err();
            assert!(
                matches!(e, ParamError::UnknownKey { .. }),
                "{text:?}: {e:?}"
            );
        }
        let e = values(&s, "[a]\nmode = \"partial\"\n").unwrap_err();
        assert!(
            e.to_string()
                .contains("`mode` cannot be set for instance `a`: `mode` is shared"),
            "{e}"
        );
        // then the value
        assert_eq!(values(&s, "mode = \"partial\"\n").unwrap()["mode"], 1.0);
        assert!(matches!(
            values(&s, "mode = \"half\"\n"),
            Err(ParamError::NotANamedValue { .. })
        ));
        assert!(matches!(
            values(&s, "k = \"partial\"\n"),
            Err(ParamError::NotANumber { .. })
        ));
        // an array sets a family only (a per-instance scalar is no family)
        assert!(matches!(
            values(&s, "d = [1.0]\n"),
            Err(ParamError::BadArray { .. })
        ));
        let e = values(&s, "L = [1.0]\n").unwrap_err();
        assert!(
            e.to_string().contains(
                "the family has 2 elements (a.L[1] … a.L[2]), but the array has 1 values"
            ),
            "{e}"
        );
        // errors come in file order
        let e = values(&s, "[a]\nzz = 1\n[geometry]\nyy = 2\n").unwrap_err();
        assert!(
            matches!(e, ParamError::NotPerInstance { line: 2, .. }),
            "{e:?}"
        );
    }

    #[test]
    fn messages_quote_at_most_80_characters_of_a_key() {
        let s = pair();
        let key = "k".repeat(1 << 20);
        for text in [
            format!("{key} = 1\n"),
            format!("[{key}]\nk = 1\n"),
            format!("\"{key}\" = \"x\"\n"),
            format!("model = \"{key}\"\n"),
            format!("k = 1\nk{key} = = 2\n"),
        ] {
            let e = values(&s, &text).unwrap_err().to_string();
            assert!(
                e.chars().count() < 400,
                "{} characters: {}",
                e.len(),
                &e[..200]
            );
        }
    }
}
