//! Build-time checking of a model's defaults file ([`check_file`]) and resolution of a
//! composite model's defaults file ([`resolve`]).
//!
//! The file may name a `base = "other.toml"` (relative to its own directory, followed first,
//! up to [`MAX_DEPTH`] levels); its tables are flattened one level, except a table named after an
//! instance (`[fore]`), whose keys are that instance's own parameters (`own d_e;` → `fore.d_e`).
//! A plain key naming a per-instance parameter (`d_e = 8.0` in `[geometry]`) is the shared default
//! and sets every instance's copy; within one file the plain keys are applied before the
//! instance tables, and a file's keys after its base's. The resolved values become the
//! composite's `Default` parameter values, and a self-contained TOML text of them (no `base`)
//! is what the generated `default_toml()` returns.

use crate::ast::{family_of, public_name, ConstraintKw, ModelDecl, ParamDecl, QUAL_SEP};
use crate::ctxt::Ctxt;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Maximum nesting of `base` files.
pub const MAX_DEPTH: usize = 8;

/// Line (1-based) of the first line assigning `key` at or after line `from`.
fn key_line_from(text: &str, key: &str, from: usize) -> usize {
    text.lines()
        .enumerate()
        .skip(from.saturating_sub(1))
        .find(|(_, l)| {
            let t = l.trim_start();
            let quoted = format!("\"{key}\"");
            t.strip_prefix(key)
                .or_else(|| t.strip_prefix(&quoted))
                .is_some_and(|r| r.trim_start().starts_with('='))
        })
        .map(|(i, _)| i + 1)
        .unwrap_or(0)
}

/// The parameters a defaults-file key names, by public name: the parameter `key` itself
/// (`K_sp[2]`, `fore.d_e`), or every element of the family `key` (`K_sp`, `fore.K_sp`) in
/// declaration order. The flag says whether `key` names a family.
fn key_targets<'d>(params: &'d [ParamDecl], key: &str) -> (Vec<&'d ParamDecl>, bool) {
    let name = |p: &ParamDecl| p.name.to_string();
    if let Some(p) = params.iter().find(|p| public_name(&name(p)) == key) {
        return (vec![p], false);
    }
    let fam: Vec<&ParamDecl> = params
        .iter()
        .filter(|p| {
            let n = name(p);
            family_of(&n) != n && public_name(family_of(&n)) == key
        })
        .collect();
    (fam, true)
}

/// The values a key gives its `n` targets: one number for all, or (a family) an array of
/// exactly `n` numbers.
fn key_values(value: &toml::Value, n: usize, family: bool) -> Result<Vec<f64>, String> {
    let num = |v: &toml::Value| match v {
        toml::Value::Float(f) if f.is_finite() => Ok(*f),
        toml::Value::Integer(i) => Ok(*i as f64),
        toml::Value::Float(_) => Err("must be finite".to_string()),
        _ => Err("must be a number".to_string()),
    };
    match value {
        toml::Value::Array(a) if family => {
            if a.len() != n {
                return Err(format!(
                    "has {n} elements, but the array has {} values",
                    a.len()
                ));
            }
            a.iter().map(num).collect()
        }
        toml::Value::Array(_) => {
            Err("must be a number (an array sets the elements of a family)".to_string())
        }
        v => Ok(vec![num(v)?; n]),
    }
}

/// The public names of the parameters and families, for "declares:" lists.
fn param_list(params: &[ParamDecl]) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for p in params {
        let n = p.name.to_string();
        let f = public_name(family_of(&n));
        if !out.contains(&f) {
            out.push(f);
        }
    }
    out
}

/// Line of the `[table]` header.
fn table_line(text: &str, table: &str) -> usize {
    let h = format!("[{table}]");
    text.lines()
        .position(|l| l.trim_start().starts_with(&h))
        .map(|i| i + 1)
        .unwrap_or(1)
}

struct Resolver<'a> {
    decl: &'a ModelDecl,
    instances: &'a [String],
    cx: &'a Ctxt,
    lit: &'a syn::LitStr,
    files: Vec<PathBuf>,
    /// (internal parameter name, value) in application order.
    values: Vec<(String, f64)>,
}

impl Resolver<'_> {
    fn err(&self, msg: String) {
        self.cx.error_spanned_by(self.lit, msg);
    }

    fn file(&mut self, path: &Path, depth: usize) {
        let shown = path.display().to_string();
        if depth > MAX_DEPTH {
            self.err(format!(
                "defaults file `{shown}`: `base` files nested more than {MAX_DEPTH} levels deep (cycle?)"
            ));
            return;
        }
        let text = match std::fs::read_to_string(path) {
            Ok(t) => t,
            Err(e) => {
                self.err(format!("cannot read the defaults file `{shown}`: {e} (paths are relative to the crate root, `base` paths to the file naming them)"));
                return;
            }
        };
        self.files.push(path.to_path_buf());
        let table: toml::Table = match text.parse() {
            Ok(t) => t,
            Err(e) => {
                self.err(format!("defaults file `{shown}` is not valid TOML: {e}"));
                return;
            }
        };
        if let Some(b) = table.get("base") {
            match b.as_str() {
                Some(f) => {
                    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
                    self.file(&dir.join(f), depth + 1);
                }
                None => self.err(format!(
                    "`{shown}` line {}: `base` must be a file name string",
                    key_line_from(&text, "base", 1)
                )),
            }
        }
        // `model = "NAME"` names the model a file is for: checked in the top file; a `base`
        // file may be a component's (a composite layers its components' defaults)
        if let Some(v) = table.get(crate::MODEL_KEY) {
            let want = self
                .decl
                .name
                .as_ref()
                .map(|n| n.value())
                .unwrap_or_default();
            match v.as_str() {
                Some(n) if depth > 0 || n == want => {}
                Some(n) => self.err(format!(
                    "`{shown}` line {}: the file is for model `{n}`, not `{want}`",
                    key_line_from(&text, crate::MODEL_KEY, 1)
                )),
                None => self.err(format!(
                    "`{shown}` line {}: `{}` must be a model name string",
                    key_line_from(&text, crate::MODEL_KEY, 1),
                    crate::MODEL_KEY
                )),
            }
        }
        // plain keys first, then instance tables
        let mut plain: Vec<(String, &toml::Value, usize, Option<&str>)> = Vec::new();
        let mut inst: Vec<(String, &toml::Value, usize, &str)> = Vec::new();
        for (k, v) in &table {
            if k == "base" || k == crate::MODEL_KEY {
                continue;
            }
            match v {
                toml::Value::Table(t) => {
                    let start = table_line(&text, k);
                    for (k2, v2) in t {
                        let line = key_line_from(&text, k2, start);
                        if self.instances.iter().any(|i| i == k) {
                            inst.push((k2.clone(), v2, line, k.as_str()));
                        } else {
                            plain.push((k2.clone(), v2, line, Some(k.as_str())));
                        }
                    }
                }
                other => plain.push((k.clone(), other, key_line_from(&text, k, 1), None)),
            }
        }
        let mut seen: Vec<String> = Vec::new();
        for (key, value, line, table) in plain {
            let place = match table {
                Some(t) => format!("`{shown}` line {line}, table [{t}]"),
                None => format!("`{shown}` line {line}"),
            };
            // the parameter or family itself, or every instance's copy of it
            let params = &self.decl.params;
            let (own, mut family) = key_targets(params, &key);
            let mut groups = vec![own];
            if groups[0].is_empty() {
                groups.clear();
                for i in self.instances {
                    let (t, f) = key_targets(params, &format!("{i}.{key}"));
                    if !t.is_empty() {
                        groups.push(t);
                        family = f;
                    }
                }
            }
            if groups.is_empty() {
                self.err(format!(
                    "unknown parameter `{key}` in the defaults file {place}; model `{}` has no parameter `{key}`",
                    self.decl.ident
                ));
                continue;
            }
            if seen.contains(&key) {
                self.err(format!(
                    "key `{key}` appears twice in {place}; keys must be unique across tables"
                ));
                continue;
            }
            seen.push(key.clone());
            for g in groups {
                match key_values(value, g.len(), family) {
                    Ok(xs) => self
                        .values
                        .extend(g.iter().zip(xs).map(|(p, x)| (p.name.to_string(), x))),
                    Err(why) => {
                        self.err(format!("parameter `{key}` in {place} {why}"));
                        break;
                    }
                }
            }
        }
        for (key, value, line, i) in inst {
            let place = format!("`{shown}` line {line}, table [{i}]");
            let params = &self.decl.params;
            let (g, family) = key_targets(params, &format!("{i}.{key}"));
            if g.is_empty() {
                let mut own: Vec<String> = Vec::new();
                for p in params {
                    let n = p.name.to_string();
                    if let Some(m) = n.strip_prefix(&format!("{i}{QUAL_SEP}")) {
                        let m = public_name(family_of(m));
                        if !own.contains(&m) {
                            own.push(m);
                        }
                    }
                }
                let why = if !key_targets(params, &key).0.is_empty() {
                    format!("`{key}` is shared by all instances (set it outside the instance tables, or declare `own {key};` in the model text)")
                } else {
                    format!("the model has no parameter `{key}`")
                };
                self.err(format!(
                    "{place}: `{key}` cannot be set for instance `{i}`: {why}; per-instance parameters: {}",
                    if own.is_empty() { "(none)".to_string() } else { own.join(", ") }
                ));
                continue;
            }
            let name = format!("{i}.{key}");
            if seen.contains(&name) {
                self.err(format!("key `{key}` appears twice in {place}"));
                continue;
            }
            seen.push(name);
            match key_values(value, g.len(), family) {
                Ok(xs) => self
                    .values
                    .extend(g.iter().zip(xs).map(|(p, x)| (p.name.to_string(), x))),
                Err(why) => self.err(format!("parameter `{key}` in {place} {why}")),
            }
        }
    }
}

fn toml_float(x: f64) -> String {
    let s = format!("{x:?}");
    if s.contains(['.', 'e', 'E']) {
        s
    } else {
        format!("{s}.0")
    }
}

/// Resolve the defaults file `lit` (relative to `dir`) of the flattened composite `decl`,
/// write the values into its parameter defaults, and return the self-contained TOML text and
/// the files read. Errors (file, line, key) go to `cx`.
pub fn resolve(
    decl: &mut ModelDecl,
    instances: &[String],
    dir: &Path,
    lit: &syn::LitStr,
    cx: &Ctxt,
) -> Option<(String, Vec<String>)> {
    let rel = lit.value();
    if Path::new(&rel).is_absolute() {
        cx.error_spanned_by(
            lit,
            "the defaults path must be relative to the crate root (CARGO_MANIFEST_DIR), e.g. \"params/model.toml\"",
        );
        return None;
    }
    let mut r = Resolver {
        decl,
        instances,
        cx,
        lit,
        files: Vec::new(),
        values: Vec::new(),
    };
    r.file(&dir.join(&rel), 0);
    let (values, files) = (r.values, r.files);
    if cx.has_errors() {
        return None;
    }
    for (name, x) in &values {
        let p = decl
            .params
            .iter_mut()
            .find(|p| p.name == name.as_str())
            .expect("resolved to a parameter");
        let ok = match p.constraint {
            ConstraintKw::Positive => *x > 0.0,
            ConstraintKw::NonNeg => *x >= 0.0,
            ConstraintKw::Finite => true,
        };
        if !ok {
            cx.error_spanned_by(
                lit,
                format!(
                    "defaults file `{rel}` (or its base): `{}` = {x} violates the parameter's constraint ({})",
                    public_name(name),
                    match p.constraint {
                        ConstraintKw::Positive => "positive",
                        ConstraintKw::NonNeg => "nonneg",
                        ConstraintKw::Finite => "finite",
                    }
                ),
            );
        }
        p.default = *x;
    }
    let shown: Vec<String> = files
        .iter()
        .map(|f| f.strip_prefix(dir).unwrap_or(f).display().to_string())
        .collect();
    let mut text = String::new();
    let source = match shown.split_first() {
        Some((top, [])) => top.clone(),
        Some((top, bases)) => format!("{top} (base: {})", bases.join(" <- ")),
        None => rel.clone(),
    };
    let _ = writeln!(
        text,
        "# Default parameters of model `{}`, resolved at build time from\n# {source}:\n# shared parameters, then one table per instance with its own parameters. Units: lb, in, s, rad.",
        decl.name.as_ref().map(|n| n.value()).unwrap_or_default(),
    );
    let line = |text: &mut String, key: &str, p: &crate::ast::ParamDecl| {
        // a family element's public name (`K_sp[2]`) is a quoted TOML key
        let key = public_name(key);
        let key = if key.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'_') {
            key
        } else {
            format!("\"{key}\"")
        };
        let _ = writeln!(
            text,
            "{key} = {}  # {}, {}",
            toml_float(p.default),
            p.unit.value(),
            p.docs.join(" ").replace('\n', " ")
        );
    };
    let of_instance = |p: &&ParamDecl| {
        crate::ast::split_qualified(&p.name.to_string())
            .is_some_and(|(i, _)| instances.iter().any(|x| x == i))
    };
    for p in decl.params.iter().filter(|p| !of_instance(p)) {
        line(&mut text, &p.name.to_string(), p);
    }
    for i in instances {
        let pre = format!("{i}{QUAL_SEP}");
        let own: Vec<_> = decl
            .params
            .iter()
            .filter(|p| p.name.to_string().starts_with(&pre))
            .collect();
        if own.is_empty() {
            continue;
        }
        let _ = writeln!(text, "\n[{i}]");
        for p in own {
            let n = p.name.to_string();
            line(&mut text, &n[pre.len()..], p);
        }
    }
    let files = files
        .iter()
        .map(|f| {
            std::fs::canonicalize(f)
                .unwrap_or_else(|_| f.clone())
                .display()
                .to_string()
        })
        .collect();
    Some((text, files))
}

/// Check the defaults TOML file: it must exist and parse, and every key (tables flattened one
/// level, keys unique) must be a declared parameter with a numeric value.
pub fn check_file(decl: &ModelDecl, dir: &Path, lit: &syn::LitStr, cx: &Ctxt) {
    let rel = lit.value();
    if Path::new(&rel).is_absolute() {
        cx.error_spanned_by(
            lit,
            "the defaults path must be relative to the crate root (CARGO_MANIFEST_DIR), e.g. \"params/model.toml\"",
        );
        return;
    }
    let path = dir.join(&rel);
    let text = match std::fs::read_to_string(&path) {
        Ok(t) => t,
        Err(e) => {
            cx.error_spanned_by(
                lit,
                format!("cannot read the defaults file `{}`: {e} (the path is relative to the crate root)", path.display()),
            );
            return;
        }
    };
    let table: toml::Table = match text.parse() {
        Ok(t) => t,
        Err(e) => {
            cx.error_spanned_by(lit, format!("defaults file `{rel}` is not valid TOML: {e}"));
            return;
        }
    };
    let mut seen: Vec<String> = Vec::new();
    let mut check_key = |key: &str, value: &toml::Value, table: Option<&str>| {
        let line = match key_line_from(&text, key, 1) {
            0 => "?".to_string(),
            l => format!("line {l}"),
        };
        let place = match table {
            Some(t) => format!("`{rel}` {line}, table [{t}]"),
            None => format!("`{rel}` {line}"),
        };
        if seen.iter().any(|s| s == key) {
            cx.error_spanned_by(
                lit,
                format!("key `{key}` appears twice in {place}; keys must be unique across tables"),
            );
            return;
        }
        seen.push(key.to_string());
        let (targets, family) = key_targets(&decl.params, key);
        if targets.is_empty() {
            let known = param_list(&decl.params);
            let hint = known
                .iter()
                .filter(|k| k.eq_ignore_ascii_case(key))
                .map(|k| format!(" (did you mean `{k}`?)"))
                .next()
                .unwrap_or_default();
            cx.error_spanned_by(
                lit,
                format!("unknown parameter `{key}` in the defaults file {place}{hint}; model `{}` declares: {}", decl.ident, known.join(", ")),
            );
            return;
        }
        if let Err(why) = key_values(value, targets.len(), family) {
            cx.error_spanned_by(lit, format!("parameter `{key}` in {place} {why}"));
        }
    };
    for (k, v) in &table {
        if k == crate::MODEL_KEY {
            let want = decl.name.as_ref().map(|n| n.value()).unwrap_or_default();
            let line = key_line_from(&text, k, 1);
            match v.as_str() {
                Some(n) if n == want => {}
                Some(n) => cx.error_spanned_by(
                    lit,
                    format!("defaults file `{rel}` line {line} is for model `{n}`, not `{want}`"),
                ),
                None => cx.error_spanned_by(
                    lit,
                    format!(
                        "`{}` in `{rel}` line {line} must be a model name string",
                        crate::MODEL_KEY
                    ),
                ),
            }
            continue;
        }
        match v {
            toml::Value::Table(t) => {
                for (k2, v2) in t {
                    check_key(k2, v2, Some(k));
                }
            }
            other => check_key(k, other, None),
        }
    }
}
