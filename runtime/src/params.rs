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
//! Values are plain `name = value` lines and `[table]` headers: an inline table (`k = {v = 1}`)
//! is rejected, and so is a table named after a parameter (`[P_net]`). A float literal that does
//! not survive conversion to `f64` — it overflows to infinity, or its non-zero digits underflow to
//! zero or to a subnormal number (`1e-400`) — is rejected rather than silently changed.
//!
//! A top-level `model = "NAME"` says which model a file is for: the first `model` key along the
//! `base` chain (the file itself, else its base, …) must name the model being loaded
//! ([`ParamSet::MODEL`]; hand-written sets with an empty name accept any). Below a file that
//! names its model, a base may be another model's file (`wheel_pair.toml` builds on
//! `single_wheel.toml`). Given a [`Catalog`] of the other models, a table named after an
//! instance that this model does not have (`[fore]` for `single_wheel`) is rejected too.
//!
//! Every file (the one named and each `base`) is read through [`read_text_file`]: at most
//! [`MAX_FILE_BYTES`], and only regular files (a FIFO, a device such as `/dev/zero` or a
//! directory is refused before it is opened for reading, so nothing blocks or reads without end).
//! Parsing is O(n log n) in the file length (line numbers come from one index of line starts).
//!
//! Every error names the parameter, the file and the line ([`ParamError`]).

use crate::model::{ParamInfo, ParamSet};
use std::collections::HashMap;
use std::fmt::Write as _;
use std::io::Read as _;
use std::path::{Path, PathBuf};

/// The top-level key naming the model a parameter file is for (`model = "single_wheel"`).
pub const MODEL_KEY: &str = "model";

/// Maximum nesting of `base = "…"` files (a deeper chain is reported as a probable cycle).
pub const MAX_BASE_DEPTH: usize = 8;

/// Largest file [`read_text_file`] reads: 16 MiB (a parameter file is a few kB; a state file a
/// few hundred bytes per DOF).
pub const MAX_FILE_BYTES: u64 = 16 << 20;

/// A file that [`read_text_file`] refused or could not read. `Display` is one line naming the
/// file, what it was read as, and the reason.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FileError {
    /// The operating system could not stat, open or read the file.
    #[error("{path}: cannot read {what}: {message}")]
    Io {
        path: String,
        what: String,
        message: String,
    },
    /// A directory, FIFO, socket or device (refused before opening: reading it could block or
    /// never end).
    #[error("{path}: cannot read {what}: it is a {kind}, not a regular file")]
    NotRegular {
        path: String,
        what: String,
        kind: &'static str,
    },
    /// Larger than the limit ([`MAX_FILE_BYTES`]). `size` is the size found (at least
    /// `limit + 1` if the file grew while it was read).
    #[error("{path}: cannot read {what}: it has {size} bytes, more than the limit of {limit} bytes ({} MiB)", limit >> 20)]
    TooLarge {
        path: String,
        what: String,
        size: u64,
        limit: u64,
    },
    /// Not valid UTF-8.
    #[error("{path}: cannot read {what}: not UTF-8 text (invalid byte at offset {offset})")]
    NotUtf8 {
        path: String,
        what: String,
        offset: usize,
    },
}

impl FileError {
    /// The file's path as shown in the message.
    pub fn path(&self) -> &str {
        match self {
            FileError::Io { path, .. }
            | FileError::NotRegular { path, .. }
            | FileError::TooLarge { path, .. }
            | FileError::NotUtf8 { path, .. } => path,
        }
    }

    /// The message without its leading `PATH: ` (for a caller that names the file itself, e.g.
    /// ``--params `p.toml`: cannot read parameter file: …``).
    pub fn reason(&self) -> String {
        let full = self.to_string();
        full.strip_prefix(self.path())
            .and_then(|r| r.strip_prefix(": "))
            .map_or(full.clone(), str::to_string)
    }
}

/// The kind of a non-regular file, for messages.
fn file_kind(t: std::fs::FileType) -> &'static str {
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt as _;
        if t.is_fifo() {
            return "FIFO (named pipe)";
        }
        if t.is_char_device() {
            return "character device";
        }
        if t.is_block_device() {
            return "block device";
        }
        if t.is_socket() {
            return "socket";
        }
    }
    if t.is_dir() {
        "directory"
    } else {
        "special file"
    }
}

/// Read the UTF-8 text file `path` (`what` names it in messages: "parameter file", "state
/// file"), refusing anything but a regular file and anything larger than [`MAX_FILE_BYTES`].
/// The file type and size are checked from the path's metadata before the file is opened, so a
/// FIFO never blocks and `/dev/zero` is never read; the read itself is capped as well, in case
/// the file grows or is swapped in between.
pub fn read_text_file(path: &Path, what: &str) -> Result<String, FileError> {
    read_text_file_limited(path, what, MAX_FILE_BYTES)
}

fn read_text_file_limited(path: &Path, what: &str, limit: u64) -> Result<String, FileError> {
    let shown = || path.display().to_string();
    let io = |e: std::io::Error| FileError::Io {
        path: shown(),
        what: what.to_string(),
        message: e.to_string(),
    };
    let check = |meta: &std::fs::Metadata| {
        if !meta.is_file() {
            return Err(FileError::NotRegular {
                path: shown(),
                what: what.to_string(),
                kind: file_kind(meta.file_type()),
            });
        }
        if meta.len() > limit {
            return Err(FileError::TooLarge {
                path: shown(),
                what: what.to_string(),
                size: meta.len(),
                limit,
            });
        }
        Ok(())
    };
    check(&std::fs::metadata(path).map_err(io)?)?;
    let file = std::fs::File::open(path).map_err(io)?;
    check(&file.metadata().map_err(io)?)?;
    let mut bytes = Vec::new();
    file.take(limit + 1).read_to_end(&mut bytes).map_err(io)?;
    if bytes.len() as u64 > limit {
        return Err(FileError::TooLarge {
            path: shown(),
            what: what.to_string(),
            size: bytes.len() as u64,
            limit,
        });
    }
    String::from_utf8(bytes).map_err(|e| FileError::NotUtf8 {
        path: shown(),
        what: what.to_string(),
        offset: e.utf8_error().valid_up_to(),
    })
}

/// Why a number literal does not survive conversion to `f64` ([`check_float_literal`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, thiserror::Error)]
pub enum LiteralRange {
    /// The literal's magnitude exceeds `f64::MAX` (it parsed as ±infinity).
    #[error("overflows a 64-bit float (largest magnitude 1.8e308)")]
    Overflow,
    /// Non-zero digits that parsed as zero or as a subnormal number (below 2.2e-308, where
    /// precision is lost).
    #[error("underflows a 64-bit float (smallest normal magnitude 2.2e-308)")]
    Underflow,
}

/// Check that the decimal literal `literal` was not changed beyond rounding when it parsed to
/// `value`: an infinite `value` from a literal that is not `inf` is an overflow, a zero or
/// subnormal `value` from a literal with a non-zero digit before its exponent an underflow.
/// NaN and `inf` literals pass (callers reject non-finite values separately).
pub fn check_float_literal(literal: &str, value: f64) -> Result<(), LiteralRange> {
    let lower = literal.trim().to_ascii_lowercase();
    if value.is_infinite() && !lower.contains("inf") {
        return Err(LiteralRange::Overflow);
    }
    if value == 0.0 || value.is_subnormal() {
        let mantissa = lower.split('e').next().unwrap_or("");
        if mantissa.bytes().any(|b| (b'1'..=b'9').contains(&b)) {
            return Err(LiteralRange::Underflow);
        }
    }
    Ok(())
}

/// An invalid parameter file, `--set` argument or parameter set. `Display` is one line naming the
/// parameter, the file (`origin`) and the line where it applies.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ParamError {
    /// The text is not valid TOML (including a float literal too large for `f64`, which the
    /// TOML parser rejects as "invalid floating-point number"). `source_line` is the offending
    /// line (at most [`SNIPPET_CHARS`] characters), so the message names the key.
    #[error("{origin}:{line}: TOML syntax error: {message}{}", in_line(.source_line))]
    Syntax {
        origin: String,
        line: usize,
        message: String,
        source_line: String,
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
    /// A (quoted) key with a control character such as a newline.
    #[error("{origin}:{line}: key `{key}` contains a control character")]
    ControlInKey {
        /// The key with its control characters escaped.
        key: String,
        origin: String,
        line: usize,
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
    /// An array value that does not fit the family it sets (`K_sp = [..]`).
    #[error("{origin}:{line}: parameter `{key}`: {reason}")]
    BadArray {
        key: String,
        origin: String,
        line: usize,
        reason: String,
    },
    /// A string value that is not one of the parameter's named values.
    #[error(
        "{origin}:{line}: parameter `{key}` = \"{value}\": expected a number or one of {choices}"
    )]
    NotANamedValue {
        key: String,
        origin: String,
        line: usize,
        value: String,
        choices: String,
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
    /// `model` is not a string or not at the top level.
    #[error("{origin}:{line}: invalid `model`: {reason}")]
    BadModel {
        origin: String,
        line: usize,
        reason: String,
    },
    /// The first `model = "…"` along the `base` chain names another model.
    #[error("{origin}:{line}: this file is for model `{found}`, not `{expected}`{}", if *.via_base {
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
    #[error("{origin}:{line}: `[{table}]` is an instance table of model `{model}`, and {} has no instance `{table}`: is this file for {model}?", if .this_model.is_empty() { "this model".to_string() } else { format!("`{}`", .this_model) })]
    ForeignInstance {
        table: String,
        model: String,
        this_model: String,
        origin: String,
        line: usize,
    },
    /// The chain of `base` files is longer than [`MAX_BASE_DEPTH`] (probably a cycle).
    #[error("{origin}: `base` files nested more than {max} levels deep (cycle?)")]
    BaseTooDeep { origin: String, max: usize },
    /// The parameter file itself could not be read ([`read_text_file`]).
    #[error(transparent)]
    File(#[from] FileError),
    /// The file named by a `base` key (at `origin:line`) could not be read.
    #[error("{origin}:{line}: cannot load `base` file: {source}")]
    BaseFile {
        origin: String,
        line: usize,
        source: FileError,
    },
    /// An inline table (`k = {v = 1}`): parameter files hold `name = value` lines and `[table]`
    /// headers only.
    #[error("{origin}:{line}: `{key}` is an inline table; parameter files take `name = value` lines, grouped under `[table]` headers if you like")]
    InlineTable {
        key: String,
        origin: String,
        line: usize,
    },
    /// A table (`[P_net]`, `P_net = {…}`, `P_net.v = …`) named after a parameter.
    #[error("{origin}:{line}: `{key}` is a parameter, not a table: write `{key} = {example}`")]
    ParameterAsTable {
        key: String,
        origin: String,
        line: usize,
        /// The table's only number, if it has exactly one, else `VALUE`.
        example: String,
    },
    /// A float literal that overflows or underflows `f64` ([`check_float_literal`]).
    #[error("{origin}:{line}: parameter `{key}` = {literal} {problem}")]
    OutOfRange {
        key: String,
        origin: String,
        line: usize,
        literal: String,
        problem: LiteralRange,
    },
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
    /// `name=value` whose value is neither a number nor one of the parameter's named values.
    #[error(
        "--set `{arg}`: value `{value}` of parameter `{name}` is not a number or one of {choices}"
    )]
    SetNotANamedValue {
        arg: String,
        name: String,
        value: String,
        choices: String,
    },
    /// `name=value` whose value is NaN or infinite.
    #[error("--set `{arg}`: parameter `{name}` must be finite")]
    SetNonFinite { arg: String, name: String },
    /// `name=value` whose value overflows or underflows `f64` ([`check_float_literal`]).
    #[error("--set `{arg}`: value `{value}` of parameter `{name}` {problem}")]
    SetOutOfRange {
        arg: String,
        name: String,
        value: String,
        problem: LiteralRange,
    },
    /// The loaded set violates the model's constraints ([`ParamSet::validate`]).
    #[error("{origin}: invalid parameters: {}", .violations.join("; "))]
    Invalid {
        origin: String,
        violations: Vec<String>,
    },
}

/// Longest source line quoted by [`ParamError::Syntax`] (characters).
pub const SNIPPET_CHARS: usize = 80;

fn in_line(source_line: &str) -> String {
    if source_line.is_empty() {
        String::new()
    } else {
        format!(" (in `{source_line}`)")
    }
}

/// Byte offsets of the line starts of a text, for 1-based line numbers of byte offsets in
/// O(log n) each (a scan per key made loading quadratic in the file length).
struct LineIndex {
    starts: Vec<usize>,
}

impl LineIndex {
    fn new(text: &str) -> Self {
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
    fn line(&self, pos: usize) -> usize {
        self.starts.partition_point(|&s| s <= pos)
    }

    /// The text of 1-based line `line`, trimmed and cut to [`SNIPPET_CHARS`] characters.
    fn snippet(&self, text: &str, line: usize) -> String {
        let start = self
            .starts
            .get(line.wrapping_sub(1))
            .copied()
            .unwrap_or(text.len());
        let end = self.starts.get(line).map_or(text.len(), |&s| s - 1);
        let l = text.get(start..end.max(start)).unwrap_or("").trim();
        match l.char_indices().nth(SNIPPET_CHARS) {
            Some((cut, _)) => format!("{}…", &l[..cut]),
            None => l.to_string(),
        }
    }
}

/// Levenshtein edit distance (ASCII-insensitive to case), for "did you mean" suggestions.
pub fn edit_distance(a: &str, b: &str) -> usize {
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

/// Instance prefixes of a composite parameter set: [`ParamSet::instances`], or for a
/// hand-written set that declares none, the prefixes of its names (`["fore", "aft"]` for names
/// `fore.d_e`, `aft.d_e`) in first-appearance order; empty for a plain model.
pub fn instance_prefixes<P: ParamSet>() -> Vec<&'static str> {
    if !P::instances().is_empty() {
        return P::instances().to_vec();
    }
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

/// The parameters `name` sets, in declaration order: the parameter itself; every element of a
/// family (`K_sp` → `K_sp[1]`, `K_sp[2]`, …); or, for a name with per-instance copies in a
/// composite, every copy (`d_e` → `fore.d_e`, `aft.d_e`; `K_sp` → `fore.K_sp[1]`, …). Each
/// group holds one family (or one parameter); empty: no such parameter.
pub fn targets<P: ParamSet>(name: &str) -> Vec<Vec<&'static str>> {
    let info = P::info();
    let one = |n: &str| -> Vec<&'static str> {
        if let Some(i) = info.iter().find(|i| i.name == n) {
            return vec![i.name];
        }
        info.iter()
            .filter(|i| i.name.strip_prefix(n).is_some_and(|r| r.starts_with('[')))
            .map(|i| i.name)
            .collect()
    };
    let own = one(name);
    if !own.is_empty() {
        return vec![own];
    }
    instance_prefixes::<P>()
        .iter()
        .map(|pre| one(&format!("{pre}.{name}")))
        .filter(|g| !g.is_empty())
        .collect()
}

/// Set parameter `name` to `value`: the parameter itself, every element of a family, or — for
/// a name with per-instance copies in a composite (`d_e` with `fore.d_e`, `aft.d_e`) — every
/// copy ([`targets`]). Returns the number of values set (0: no such parameter).
pub fn set_value<P: ParamSet>(p: &mut P, name: &str, value: f64) -> usize {
    if let Some(slot) = p.get_mut(name) {
        *slot = value;
        return 1;
    }
    let mut n = 0;
    for t in targets::<P>(name).into_iter().flatten() {
        if let Some(slot) = p.get_mut(t) {
            *slot = value;
            n += 1;
        }
    }
    n
}

/// The named values parameter `name` accepts ([`ParamSet::named_values`]; for a shared name of
/// per-instance copies, those of its first copy).
fn named_values_of<P: ParamSet>(name: &str) -> &'static [(&'static str, f64)] {
    let v = P::named_values(name);
    if !v.is_empty() {
        return v;
    }
    instance_prefixes::<P>()
        .into_iter()
        .map(|pre| P::named_values(&format!("{pre}.{name}")))
        .find(|v| !v.is_empty())
        .unwrap_or(&[])
}

/// `NAME=VALUE` with VALUE one of the named values of parameter NAME
/// ([`ParamSet::named_values`]) as `NAME=<number>`; any other argument unchanged (numbers and
/// syntax are checked by whoever parses it). `Err` when NAME has named values and VALUE is
/// neither one of them nor a number.
pub fn resolve_named_set<P: ParamSet>(arg: &str) -> Result<String, ParamError> {
    let Some((name, value)) = arg.split_once('=') else {
        return Ok(arg.to_string());
    };
    let (name, value) = (name.trim(), value.trim());
    let named = named_values_of::<P>(name);
    if named.is_empty() {
        return Ok(arg.to_string());
    }
    match named.iter().find(|(n, _)| *n == value) {
        Some(&(_, v)) => Ok(format!("{name}={v:?}")),
        None if value.parse::<f64>().is_ok() => Ok(arg.to_string()),
        None => Err(ParamError::SetNotANamedValue {
            arg: arg.to_string(),
            name: name.to_string(),
            value: value.to_string(),
            choices: choice_list(named),
        }),
    }
}

/// `full, partial` — the names of a named-value list, for messages.
fn choice_list(values: &[(&str, f64)]) -> String {
    let names: Vec<String> = values.iter().map(|(n, v)| format!("{n} (= {v})")).collect();
    names.join(", ")
}

fn suggestion<P: ParamSet>(name: &str) -> String {
    match closest_name(name, P::info()) {
        Some(n) => format!("; did you mean `{n}`?"),
        None => String::new(),
    }
}

/// What a parameter-file loader knows beyond the parameter set it loads: the instance names of
/// every model (`(model, instances)`, e.g. `("wheel_pair", &["fore", "aft"])`), so that a table
/// named after an instance of another model (`[fore]` in a file loaded for `single_wheel`) is
/// rejected with "is this file for wheel_pair?" instead of being flattened into shared values.
/// [`Catalog::EMPTY`] knows no other model (such tables are then plain tables).
#[derive(Debug, Clone, Copy, Default)]
pub struct Catalog<'a> {
    pub models: &'a [(&'a str, &'a [&'a str])],
}

impl Catalog<'_> {
    /// A catalog of no models.
    pub const EMPTY: Catalog<'static> = Catalog { models: &[] };
}

/// Parse `text` (from `origin`, used in messages) and apply its keys on top of `P::default()`,
/// then validate. A `base` key is an error here (no directory is known): use
/// [`load_toml_file`].
pub fn load_toml<P: ParamSet>(text: &str, origin: &str) -> Result<P, ParamError> {
    let mut p = P::default();
    apply_toml(&mut p, text, origin, None, &Chain::top(&Catalog::EMPTY))?;
    validated(p, origin)
}

/// Load a parameter file, following its `base = "…"` chain (bounded by [`MAX_BASE_DEPTH`]),
/// starting from `P::default()`, then validate.
pub fn load_toml_file<P: ParamSet>(path: impl AsRef<Path>) -> Result<P, ParamError> {
    let path = path.as_ref();
    let mut p = P::default();
    apply_file(&mut p, path, &Chain::top(&Catalog::EMPTY))?;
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
    apply_file(p, path.as_ref(), &Chain::top(catalog))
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
    apply_toml(p, text, origin, dir, &Chain::top(catalog))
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

/// Where a file sits in its `base` chain.
struct Chain<'c, 'a> {
    /// 0 for the file named by the caller, n for its n-th `base`.
    depth: usize,
    /// A file above this one in the chain names its model (then a `model` key here is not
    /// checked: a composite's file may build on a component's file).
    model_named: bool,
    catalog: &'c Catalog<'a>,
}

impl<'c, 'a> Chain<'c, 'a> {
    fn top(catalog: &'c Catalog<'a>) -> Self {
        Chain {
            depth: 0,
            model_named: false,
            catalog,
        }
    }
}

fn apply_file<P: ParamSet>(p: &mut P, path: &Path, chain: &Chain) -> Result<(), ParamError> {
    let origin = path.display().to_string();
    if chain.depth > MAX_BASE_DEPTH {
        return Err(ParamError::BaseTooDeep {
            origin,
            max: MAX_BASE_DEPTH,
        });
    }
    let text = read_text_file(path, "parameter file")?;
    let dir = path.parent().map(Path::to_path_buf).unwrap_or_default();
    apply_toml(p, &text, &origin, Some(&dir), chain)
}

/// Is `name` a parameter of `P`, or the shared name of per-instance parameters (`d_e` for
/// `fore.d_e`)?
fn is_parameter<P: ParamSet>(name: &str) -> bool {
    !targets::<P>(name).is_empty()
        || P::info().iter().any(|i| {
            i.name
                .split_once('.')
                .is_some_and(|(_, member)| member == name)
        })
}

/// The source text of a value (its span in `text`), trimmed.
fn literal<'t>(text: &'t str, item: &toml_edit::Item) -> Option<&'t str> {
    item.span().and_then(|s| text.get(s)).map(str::trim)
}

fn apply_toml<P: ParamSet>(
    p: &mut P,
    text: &str,
    origin: &str,
    dir: Option<&Path>,
    chain: &Chain,
) -> Result<(), ParamError> {
    let lines = LineIndex::new(text);
    let doc = toml_edit::ImDocument::parse(text).map_err(|e| {
        let line = e.span().map(|s| lines.line(s.start)).unwrap_or(1);
        ParamError::Syntax {
            origin: origin.to_string(),
            line,
            // one line: toml_edit's messages may span several
            message: e
                .message()
                .lines()
                .map(str::trim)
                .filter(|l| !l.is_empty())
                .collect::<Vec<_>>()
                .join("; "),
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

    // The model the file is for: the first `model` key along the chain must name `P::MODEL`.
    let mut model_named = chain.model_named;
    if let Some((key, item)) = root.get_key_value(MODEL_KEY) {
        let line = key_line(key, item);
        let found = item.as_str().ok_or_else(|| ParamError::BadModel {
            origin: origin.to_string(),
            line,
            reason: format!("expected a model name string, found {}", item.type_name()),
        })?;
        if !model_named && !P::MODEL.is_empty() && found != P::MODEL {
            return Err(ParamError::WrongModel {
                origin: origin.to_string(),
                line,
                found: found.to_string(),
                expected: P::MODEL.to_string(),
                via_base: chain.depth > 0,
            });
        }
        model_named = true;
    }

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
        let base_chain = Chain {
            depth: chain.depth + 1,
            model_named,
            catalog: chain.catalog,
        };
        apply_file(p, &base_path, &base_chain).map_err(|e| match e {
            // The base file itself is unreadable: name the key that referenced it.
            ParamError::File(source) => ParamError::BaseFile {
                origin: origin.to_string(),
                line,
                source,
            },
            other => other,
        })?;
    }

    // A table (header, dotted key or inline) named after a parameter: `[P_net]`, `P_net.v = 1`,
    // `P_net = {v = 1}`.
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
        if is_parameter::<P>(name) {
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
    let instances = instance_prefixes::<P>();
    // (key, value, line) flattened one level, with duplicate detection; keys of an instance
    // table are qualified (`[aft] d_e` -> `aft.d_e`).
    let mut seen: HashMap<String, usize> = HashMap::new();
    let mut entries: Vec<(String, &toml_edit::Item, usize)> = Vec::new();
    let mut push = |k: String, item, line: usize| -> Result<(), ParamError> {
        if let Some(&first_line) = seen.get(&k) {
            return Err(ParamError::DuplicateKey {
                key: k,
                origin: origin.to_string(),
                line,
                first_line,
            });
        }
        seen.insert(k.clone(), line);
        entries.push((k, item, line));
        Ok(())
    };
    for (k, item) in root.iter() {
        let (key, _) = root.get_key_value(k).expect("key from iteration");
        let line = key_line(key, item);
        if k == "base" || k == MODEL_KEY {
            continue;
        }
        no_control(k, line)?;
        check_table(k, item, line)?;
        if item.is_table() && !instances.contains(&k) {
            if let Some((model, _)) = chain
                .catalog
                .models
                .iter()
                .find(|(m, inst)| *m != P::MODEL && inst.contains(&k))
            {
                return Err(ParamError::ForeignInstance {
                    table: k.to_string(),
                    model: model.to_string(),
                    this_model: P::MODEL.to_string(),
                    origin: origin.to_string(),
                    line,
                });
            }
        }
        let Some(table) = item.as_table_like() else {
            push(k.to_string(), item, line)?;
            continue;
        };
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
            if k2 == "base" {
                return Err(ParamError::BadBase {
                    origin: origin.to_string(),
                    line: line2,
                    reason: format!("`base` must be at the top level, not in [{k}]"),
                });
            }
            if k2 == MODEL_KEY {
                return Err(ParamError::BadModel {
                    origin: origin.to_string(),
                    line: line2,
                    reason: format!("`{MODEL_KEY}` must be at the top level, not in [{k}]"),
                });
            }
            if instances.contains(&k) {
                push(qualified, item2, line2)?;
            } else {
                push(k2.to_string(), item2, line2)?;
            }
        }
    }

    // plain keys (shared values) first, then instance-qualified keys
    entries.sort_by_key(|(k, _, _)| {
        k.split_once('.')
            .is_some_and(|(pre, _)| instances.contains(&pre))
    });
    for (k, item, line) in entries {
        if let Some(array) = item.as_array() {
            set_array(p, &k, array, text, origin, line)?;
            continue;
        }
        let named = named_values_of::<P>(&k);
        let value = match (item.as_integer(), item.as_float(), item.as_str()) {
            (Some(i), _, _) => i as f64,
            (None, Some(f), _) => f,
            (None, None, Some(name)) if !named.is_empty() => {
                match named.iter().find(|(n, _)| *n == name) {
                    Some(&(_, v)) => v,
                    None => {
                        return Err(ParamError::NotANamedValue {
                            key: k,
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
                    key: k,
                    origin: origin.to_string(),
                    line,
                    found: item.type_name().to_string(),
                })
            }
        };
        if let Some(lit) = literal(text, item).filter(|_| item.as_str().is_none()) {
            if let Err(problem) = check_float_literal(lit, value) {
                return Err(ParamError::OutOfRange {
                    key: k,
                    origin: origin.to_string(),
                    line,
                    literal: lit.to_string(),
                    problem,
                });
            }
        }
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

/// `K_sp = [v1, v2, …]`: one value per element of the family `K_sp` (of each instance's copy
/// of it in a composite); the array has exactly the family's length.
fn set_array<P: ParamSet>(
    p: &mut P,
    key: &str,
    array: &toml_edit::Array,
    text: &str,
    origin: &str,
    line: usize,
) -> Result<(), ParamError> {
    let bad = |reason: String| ParamError::BadArray {
        key: key.to_string(),
        origin: origin.to_string(),
        line,
        reason,
    };
    let groups = targets::<P>(key);
    if groups.is_empty() || groups.iter().all(|g| g.len() == 1 && g[0] == key) {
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
                return Err(bad(format!("`{lit}` {problem}")));
            }
        }
        if !x.is_finite() {
            return Err(bad(format!("{x} is not finite")));
        }
        values.push(x);
    }
    for g in &groups {
        if g.len() != values.len() {
            return Err(bad(format!(
                "the family has {} elements ({} … {}), the array {} values",
                g.len(),
                g[0],
                g[g.len() - 1],
                values.len()
            )));
        }
        for (t, x) in g.iter().zip(&values) {
            if let Some(slot) = p.get_mut(t) {
                *slot = *x;
            }
        }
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
    let named = named_values_of::<P>(name);
    if let Some(&(_, v)) = named.iter().find(|(n, _)| *n == value) {
        if set_value(p, name, v) > 0 {
            return Ok(());
        }
    }
    let parsed: f64 = value.parse().map_err(|_| {
        if named.is_empty() {
            ParamError::SetNotANumber {
                arg: arg.to_string(),
                name: name.to_string(),
                value: value.to_string(),
            }
        } else {
            ParamError::SetNotANamedValue {
                arg: arg.to_string(),
                name: name.to_string(),
                value: value.to_string(),
                choices: choice_list(named),
            }
        }
    })?;
    check_float_literal(value, parsed).map_err(|problem| ParamError::SetOutOfRange {
        arg: arg.to_string(),
        name: name.to_string(),
        value: value.to_string(),
        problem,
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

/// The full parameter set as a flat TOML document (`model = "NAME"` if the set names its model,
/// then `name = value  # unit, doc` in declaration order), for stamping outputs. [`load_toml`] reads it back to the same values.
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
        let lines = LineIndex::new("a\nb\nc\n");
        assert_eq!(lines.line(0), 1);
        assert_eq!(lines.line(1), 1, "the newline ends line 1");
        assert_eq!(lines.line(2), 2);
        assert_eq!(lines.line(6), 4, "end of text after the last newline");
        assert_eq!(lines.line(99), 4);
        assert_eq!(toml_float(1.0), "1.0");
        assert_eq!(toml_float(1e-5), "1e-5");
        assert_eq!(toml_float(-3.5), "-3.5");
    }
}
