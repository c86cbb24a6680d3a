//! Build-time checking of a model's defaults file ([`check_file`]) and resolution of a
//! composite model's defaults file ([`resolve`]), by the rules every parameter file follows
//! (`squeal_input::load`, docs/conventions.md "Parameter files"), against the names the model
//! text declares: the same reader, the same messages, as for a user's file at run time.
//!
//! A composite's file may name a `base = "other.toml"` (relative to its own directory, followed
//! first); a table named after an instance (`[fore]`) holds that instance's own parameters
//! (`own d_e;` → `fore.d_e`), a plain key naming a per-instance parameter (`d_e = 8.0` in
//! `[geometry]`) is the shared default of every instance's copy. The resolved values become the
//! composite's `Default` parameter values, and a self-contained TOML text of them (no `base`) is
//! what the generated `default_toml()` returns: the shared values under the grouping tables of
//! the files that set them (so the text keeps the model's grouping tables, which a parameter
//! file of the composite may use besides its instance tables), then one table per instance. A
//! plain model's file is embedded as it is, so it cannot name a `base`.

use std::fmt::Write as _;
use std::path::Path;

use squeal_input::{load_file, load_text, Catalog, ParamError, Schema};

use crate::ast::{public_name, ConstraintKw, ModelDecl, QUAL_SEP};
use crate::ctxt::Ctxt;

/// The model's name (`name = "…"`), empty if it declares none.
fn model_name(decl: &ModelDecl) -> String {
    decl.name.as_ref().map(|n| n.value()).unwrap_or_default()
}

/// A loader's error as the compiler reports it: "defaults file `PATH` line N: REASON".
fn message(e: &ParamError, shown: &str) -> String {
    if let ParamError::File(f) = e {
        return format!(
            "cannot read the defaults file `{}`: {} (paths are relative to the crate root, `base` paths to the file naming them)",
            f.path(),
            f.reason()
        );
    }
    let origin = e.origin().unwrap_or(shown);
    match e.line() {
        Some(l) => format!("defaults file `{origin}` line {l}: {}", e.reason()),
        None => format!("defaults file `{origin}`: {}", e.reason()),
    }
}

/// The relative path of `lit`, or an error if it is absolute.
fn relative(lit: &syn::LitStr, cx: &Ctxt) -> Option<String> {
    let rel = lit.value();
    if Path::new(&rel).is_absolute() {
        cx.error_spanned_by(
            lit,
            "the defaults path must be relative to the crate root (CARGO_MANIFEST_DIR), e.g. \"params/model.toml\"",
        );
        return None;
    }
    Some(rel)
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
    let rel = relative(lit, cx)?;
    let model = model_name(decl);
    let names: Vec<String> = decl
        .params
        .iter()
        .map(|p| public_name(&p.name.to_string()))
        .collect();
    let inst: Vec<&str> = instances.iter().map(String::as_str).collect();
    let schema = Schema::new(&model, names.iter().map(String::as_str)).with_instances(&inst);
    let path = dir.join(&rel);
    let loaded = match load_file(&schema, &path, &Catalog::EMPTY) {
        Ok(l) => l,
        Err(e) => {
            cx.error_spanned_by(lit, message(&e, &path.display().to_string()));
            return None;
        }
    };
    // the table each parameter's value last came from
    let mut table: Vec<Option<String>> = vec![None; names.len()];
    for s in &loaded.settings {
        let k = names
            .iter()
            .position(|n| *n == s.name)
            .expect("a setting names a parameter of the schema");
        let p = &mut decl.params[k];
        let ok = match p.constraint {
            ConstraintKw::Positive => s.value > 0.0,
            ConstraintKw::NonNeg => s.value >= 0.0,
            ConstraintKw::Finite => true,
        };
        if !ok {
            cx.error_spanned_by(
                lit,
                format!(
                    "defaults file `{rel}` (or its base): `{}` = {} violates the parameter's constraint ({})",
                    s.name,
                    s.value,
                    match p.constraint {
                        ConstraintKw::Positive => "positive",
                        ConstraintKw::NonNeg => "nonneg",
                        ConstraintKw::Finite => "finite",
                    }
                ),
            );
        }
        p.default = s.value;
        table[k].clone_from(&s.table);
    }
    if cx.has_errors() {
        return None;
    }
    let shown: Vec<String> = loaded
        .files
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
        "# Default parameters of model `{model}`, resolved at build time from\n# {source}:\n# shared parameters under the tables of the files that set them, then one table per\n# instance with its own parameters. Units: lb, in, s, rad.",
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
            squeal_input::literal::toml_float(p.default),
            p.unit.value(),
            p.docs.join(" ").replace('\n', " ")
        );
    };
    let of_instance = |p: &crate::ast::ParamDecl| {
        crate::ast::split_qualified(&p.name.to_string())
            .is_some_and(|(i, _)| instances.iter().any(|x| x == i))
    };
    let shared: Vec<usize> = (0..decl.params.len())
        .filter(|&k| !of_instance(&decl.params[k]))
        .collect();
    for &k in shared.iter().filter(|&&k| table[k].is_none()) {
        line(&mut text, &decl.params[k].name.to_string(), &decl.params[k]);
    }
    // every grouping table of the files, those whose keys are all per-instance too (empty
    // here): they are the tables a parameter file of this composite may use
    for t in &loaded.tables {
        let _ = writeln!(text, "\n[{t}]");
        for &k in shared.iter().filter(|&&k| table[k].as_ref() == Some(t)) {
            line(&mut text, &decl.params[k].name.to_string(), &decl.params[k]);
        }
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
    let files = loaded
        .files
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

/// Check the defaults TOML file of a plain model: it must exist and load (tables flattened one
/// level, keys unique, every key a declared parameter or family with a numeric value), and it
/// cannot name a `base` (the file is embedded as it is).
pub fn check_file(decl: &ModelDecl, dir: &Path, lit: &syn::LitStr, cx: &Ctxt) {
    let Some(rel) = relative(lit, cx) else {
        return;
    };
    let path = dir.join(&rel);
    let text = match squeal_input::read_text_file(&path, "defaults file") {
        Ok(t) => t,
        Err(e) => {
            cx.error_spanned_by(
                lit,
                format!(
                    "cannot read the defaults file `{}`: {} (the path is relative to the crate root)",
                    path.display(),
                    e.reason()
                ),
            );
            return;
        }
    };
    let model = model_name(decl);
    let names: Vec<String> = decl
        .params
        .iter()
        .map(|p| public_name(&p.name.to_string()))
        .collect();
    let schema = Schema::new(&model, names.iter().map(String::as_str));
    match load_text(&schema, &text, &rel, None, &Catalog::EMPTY) {
        Ok(_) => {}
        Err(ParamError::BadBase { line, .. }) => cx.error_spanned_by(
            lit,
            format!(
                "defaults file `{rel}` line {line}: a plain model's defaults file is embedded as it is, so it cannot name a `base` (copy the values, or compose the model)"
            ),
        ),
        Err(e) => cx.error_spanned_by(lit, message(&e, &rel)),
    }
}
