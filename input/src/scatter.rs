//! Scatter files: the manufacturing and operating scatter of a Monte Carlo study
//! (docs/montecarlo.md) — for each scattered parameter a probability distribution, and
//! optionally the rank correlations between them (a Gaussian copula) — read against a model's
//! parameter set into a checked [`Scatter`].
//!
//! ```toml
//! model = "single_wheel"          # optional: the model the file is for (checked)
//!
//! [scatter]
//! mu_brk = { distribution = "truncated_normal", sd = 0.05, min = 0.2, max = 0.7 }
//! P_net = { distribution = "uniform", min = 300.0, max = 1500.0 }
//! "K_sp[2]" = { distribution = "lognormal", cv = 0.10 }
//! fore.d_e = { distribution = "normal", cv = 0.02 }   # an instance's own parameter
//!
//! [[correlation]]
//! between = ["mu_brk", "P_net"]
//! rho = -0.3
//! ```
//!
//! The rules, each broken rule an error naming the file, the line and the parameter:
//! * A key of `[scatter]` names what it scatters as a parameter file's key does
//!   ([`Schema::target`]): a parameter (`P_net`, `K_sp[2]`, `fore.d_e`), a family (`K_sp`: every
//!   element) or, in a composite, the shared name of per-instance parameters (`d_e`: every
//!   instance's copy). One draw sets every parameter a key names (they move together); a
//!   parameter may be scattered by one key only. A discrete selector (a parameter with named
//!   values) cannot be scattered.
//! * `distribution` is `normal` (`mean`, which defaults to the parameter's value in the study,
//!   and `sd` or `cv` = sd/|mean|), `truncated_normal` (the same with `min` and/or `max`),
//!   `uniform` (`min`, `max`) or `lognormal` (`median`, defaulting to the parameter's value, and
//!   `sigma_log` — the standard deviation of ln x — or `cv`, the distribution's own coefficient
//!   of variation, σ = √ln(1 + cv²)). `normal` and `lognormal` take optional bounds `min`/`max`
//!   (truncation: the distribution conditioned on the interval). Where a key sets several
//!   parameters whose values differ, `mean`/`median` must be given.
//! * The distribution's support must lie inside the parameter's declared constraint: a
//!   `positive` parameter needs a lognormal, or a lower bound `min > 0`; a `nonneg` one
//!   `min ≥ 0`. A sample is never clamped.
//! * `[[correlation]]` tables take `between = [A, B]` (two keys of `[scatter]`) and `rho` in
//!   (−1, 1): the correlation of the two parameters' normal scores (the Gaussian copula). The
//!   correlation matrix of every correlated parameter must be positive definite (checked by its
//!   Cholesky factorization, [`Copula::factor`]); otherwise the error names the parameters.
//! * Sizes are bounded: at most [`MAX_SCATTER_ENTRIES`] keys and [`MAX_CORRELATIONS`]
//!   correlations; the file itself is read by [`read_text_file`] (at most 16 MiB).

use std::path::Path;

use squeal_runtime::{Constraint, ParamSet};

use crate::echo::echo;
use crate::file::{read_text_file, FileError};
use crate::literal::check_float_literal;
use crate::load::{LineIndex, MODEL_KEY};
use crate::params::schema;
use crate::schema::Schema;
use crate::suggest::did_you_mean;

/// Most keys of a `[scatter]` table (dimensions of a study's sample).
pub const MAX_SCATTER_ENTRIES: usize = 64;
/// Most `[[correlation]]` entries.
pub const MAX_CORRELATIONS: usize = 256;
/// The table of distributions.
pub const SCATTER_KEY: &str = "scatter";
/// The array of correlation tables.
pub const CORRELATION_KEY: &str = "correlation";
/// Smallest pivot of the correlation matrix's Cholesky factorization accepted as positive
/// definite (a smaller one makes a parameter a near-exact function of the others).
pub const MIN_PIVOT: f64 = 1e-10;

/// The distribution kinds, as the file names them.
pub const KINDS: &[&str] = &["normal", "truncated_normal", "uniform", "lognormal"];

/// A distribution of one scattered parameter (before truncation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Distribution {
    /// Normal with mean and standard deviation (> 0).
    Normal { mean: f64, sd: f64 },
    /// Uniform on [min, max] (min < max).
    Uniform { min: f64, max: f64 },
    /// ln x normal with mean ln(median) and standard deviation `sigma_log` (> 0).
    LogNormal { median: f64, sigma_log: f64 },
}

/// One key of `[scatter]`: what it sets and how it is distributed.
#[derive(Debug, Clone, PartialEq)]
pub struct ScatterEntry {
    /// The key as written (`K_sp[2]`, `fore.d_e`, `d_e`).
    pub key: String,
    /// The parameters it sets, in declaration order (one draw sets them all).
    pub targets: Vec<String>,
    /// The line of the key.
    pub line: usize,
    /// The kind as written (one of [`KINDS`]).
    pub kind: &'static str,
    pub distribution: Distribution,
    /// Truncation bounds (−∞, +∞ where absent; a uniform's are its own).
    pub min: f64,
    pub max: f64,
}

impl ScatterEntry {
    /// One line describing the distribution (`normal(mean=0.4, sd=0.05) on [0.2, 0.7]`).
    pub fn describe(&self) -> String {
        let core = match self.distribution {
            Distribution::Normal { mean, sd } => format!("normal(mean={mean}, sd={sd})"),
            Distribution::Uniform { min, max } => return format!("uniform({min}, {max})"),
            Distribution::LogNormal { median, sigma_log } => {
                format!("lognormal(median={median}, sigma_log={sigma_log})")
            }
        };
        if self.min.is_finite() || self.max.is_finite() {
            format!("{core} truncated to [{}, {}]", self.min, self.max)
        } else {
            core
        }
    }
}

/// One `[[correlation]]`: the normal-score correlation `rho` of entries `a` and `b`
/// (indices into [`Scatter::entries`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Correlation {
    pub a: usize,
    pub b: usize,
    pub rho: f64,
    pub line: usize,
}

/// The Gaussian copula of the correlated entries: their correlation matrix's Cholesky factor.
#[derive(Debug, Clone, PartialEq)]
pub struct Copula {
    /// The correlated entries (indices into [`Scatter::entries`]), in file order.
    pub members: Vec<usize>,
    /// Lower-triangular `L` with `L Lᵀ = C`, row-major `m × m` (`m = members.len()`).
    pub factor: Vec<f64>,
}

/// A checked scatter file.
#[derive(Debug, Clone, PartialEq)]
pub struct Scatter {
    /// The file as messages name it.
    pub origin: String,
    pub entries: Vec<ScatterEntry>,
    pub correlations: Vec<Correlation>,
    /// `None` without correlations.
    pub copula: Option<Copula>,
}

/// An invalid scatter file. `Display` is one line naming the file, the line and (where there is
/// one) the parameter.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScatterError {
    /// The file could not be read ([`read_text_file`]).
    #[error(transparent)]
    File(#[from] FileError),
    /// Not valid TOML.
    #[error("{}:{line}: TOML syntax error: {message}", echo(.origin))]
    Syntax {
        origin: String,
        line: usize,
        message: String,
    },
    /// A rule of the module docs broken at `line`, about `parameter` where there is one.
    #[error("{}:{line}: {}{reason}", echo(.origin), parameter_prefix(.parameter))]
    Invalid {
        origin: String,
        line: usize,
        parameter: Option<String>,
        reason: String,
    },
}

fn parameter_prefix(p: &Option<String>) -> String {
    p.as_ref()
        .map(|p| format!("parameter `{}`: ", echo(p)))
        .unwrap_or_default()
}

impl ScatterError {
    /// The line of the file the error is at (`None` for an unreadable file).
    pub fn line(&self) -> Option<usize> {
        match self {
            ScatterError::File(_) => None,
            ScatterError::Syntax { line, .. } | ScatterError::Invalid { line, .. } => Some(*line),
        }
    }

    /// The parameter the error is about, where there is one.
    pub fn parameter(&self) -> Option<&str> {
        match self {
            ScatterError::Invalid { parameter, .. } => parameter.as_deref(),
            _ => None,
        }
    }
}

/// Read the scatter file `path` for the study parameters `p` (their values are the default
/// means and medians).
pub fn load_scatter<P: ParamSet>(p: &P, path: &Path) -> Result<Scatter, ScatterError> {
    let text = read_text_file(path, "scatter file")?;
    scatter_from_text(p, &text, &path.display().to_string())
}

/// Read scatter text `text` (from `origin`, named in messages) for the study parameters `p`.
pub fn scatter_from_text<P: ParamSet>(
    p: &P,
    text: &str,
    origin: &str,
) -> Result<Scatter, ScatterError> {
    let schema = schema::<P>();
    let info = |name: &str| -> Option<(f64, Constraint)> {
        let c = P::info()
            .iter()
            .find(|i| i.name == name)
            .map_or(Constraint::Finite, |i| i.constraint);
        p.get(name).map(|v| (v, c))
    };
    Parser {
        text,
        origin,
        lines: LineIndex::new(text),
        schema: &schema,
        info: &info,
    }
    .parse()
}

struct Parser<'a> {
    text: &'a str,
    origin: &'a str,
    lines: LineIndex,
    schema: &'a Schema<'a>,
    info: &'a dyn Fn(&str) -> Option<(f64, Constraint)>,
}

type Res<T> = Result<T, ScatterError>;

/// The keys a distribution table may hold.
const SPEC_KEYS: &[&str] = &[
    "distribution",
    "mean",
    "median",
    "sd",
    "cv",
    "sigma_log",
    "min",
    "max",
];

impl Parser<'_> {
    fn err(&self, line: usize, parameter: Option<&str>, reason: impl Into<String>) -> ScatterError {
        ScatterError::Invalid {
            origin: self.origin.to_string(),
            line,
            parameter: parameter.map(str::to_string),
            reason: reason.into(),
        }
    }

    fn line_of(&self, key: Option<&toml_edit::Key>, item: Option<&toml_edit::Item>) -> usize {
        key.and_then(|k| k.span())
            .or_else(|| item.and_then(|i| i.span()))
            .map_or(1, |s| self.lines.line(s.start))
    }

    fn parse(&self) -> Res<Scatter> {
        let doc = toml_edit::ImDocument::parse(self.text).map_err(|e| {
            let line = e.span().map_or(1, |s| self.lines.line(s.start));
            ScatterError::Syntax {
                origin: self.origin.to_string(),
                line,
                message: crate::load::one_line(e.message()),
            }
        })?;
        let root = doc.as_table();
        let mut scatter_item = None;
        let mut correlation_item = None;
        for (k, _) in root.iter() {
            let (key, item) = root.get_key_value(k).expect("key from iteration");
            let line = self.line_of(Some(key), Some(item));
            match k {
                MODEL_KEY => {
                    let found = item.as_str().ok_or_else(|| {
                        self.err(line, None, "`model` must be a model name string")
                    })?;
                    let expected = self.schema.model();
                    if !expected.is_empty() && found != expected {
                        return Err(self.err(
                            line,
                            None,
                            format!(
                                "this scatter file is for model `{}`, not `{expected}`",
                                echo(found)
                            ),
                        ));
                    }
                }
                SCATTER_KEY => scatter_item = Some((item, line)),
                CORRELATION_KEY => correlation_item = Some((item, line)),
                other => {
                    let hint = did_you_mean(other, [MODEL_KEY, SCATTER_KEY, CORRELATION_KEY])
                        .unwrap_or_default();
                    let as_param = if self.schema.target(other).is_some() {
                        " (distributions go in the `[scatter]` table)"
                    } else {
                        ""
                    };
                    return Err(self.err(
                        line,
                        None,
                        format!(
                            "unknown key `{}`{hint}{as_param}; a scatter file holds `model`, `[scatter]` and `[[correlation]]` (docs/montecarlo.md)",
                            echo(other)
                        ),
                    ));
                }
            }
        }
        let Some((scatter, line)) = scatter_item else {
            return Err(self.err(
                1,
                None,
                "no `[scatter]` table: nothing is scattered (docs/montecarlo.md)",
            ));
        };
        let entries = self.entries(scatter, line)?;
        let correlations = match correlation_item {
            Some((item, line)) => self.correlations(item, line, &entries)?,
            None => Vec::new(),
        };
        let copula = self.copula(&entries, &correlations)?;
        Ok(Scatter {
            origin: self.origin.to_string(),
            entries,
            correlations,
            copula,
        })
    }

    /// The keys of `[scatter]`, an instance's table (`fore.d_e = {…}`) flattened one level.
    fn entries(&self, item: &toml_edit::Item, line: usize) -> Res<Vec<ScatterEntry>> {
        let table = item
            .as_table_like()
            .ok_or_else(|| self.err(line, None, "`scatter` must be a table of distributions"))?;
        let mut raw: Vec<(String, &toml_edit::Item, usize)> = Vec::new();
        for (k, _) in table.iter() {
            let (key, it) = table.get_key_value(k).expect("key from iteration");
            let l = self.line_of(Some(key), Some(it));
            let is_spec = it
                .as_table_like()
                .is_some_and(|t| t.contains_key("distribution"));
            match it.as_table_like() {
                Some(sub) if !is_spec && self.schema.is_instance(k) => {
                    for (m, _) in sub.iter() {
                        let (mk, mi) = sub.get_key_value(m).expect("key from iteration");
                        raw.push((format!("{k}.{m}"), mi, self.line_of(Some(mk), Some(mi))));
                    }
                }
                _ => raw.push((k.to_string(), it, l)),
            }
        }
        if raw.is_empty() {
            return Err(self.err(line, None, "`[scatter]` is empty: nothing is scattered"));
        }
        let mut out: Vec<ScatterEntry> = Vec::with_capacity(raw.len());
        for (k, (key, it, l)) in raw.into_iter().enumerate() {
            if k == MAX_SCATTER_ENTRIES {
                return Err(self.err(
                    l,
                    Some(&key),
                    format!("more than {MAX_SCATTER_ENTRIES} scattered parameters (the limit)"),
                ));
            }
            let e = self.entry(&key, it, l)?;
            for prev in &out {
                if let Some(t) = e.targets.iter().find(|t| prev.targets.contains(t)) {
                    return Err(self.err(
                        l,
                        Some(&key),
                        format!(
                            "`{t}` is scattered twice: by `{}` (line {}) and by `{}`",
                            echo(&prev.key),
                            prev.line,
                            echo(&key)
                        ),
                    ));
                }
            }
            out.push(e);
        }
        Ok(out)
    }

    fn number(&self, key: &str, spec_key: &str, item: &toml_edit::Item, line: usize) -> Res<f64> {
        let x = match (item.as_integer(), item.as_float()) {
            (Some(i), _) => i as f64,
            (None, Some(f)) => f,
            _ => {
                return Err(self.err(
                    line,
                    Some(key),
                    format!("`{spec_key}` must be a number, found {}", item.type_name()),
                ))
            }
        };
        if let Some(lit) = item
            .span()
            .and_then(|s| self.text.get(s))
            .map(str::trim)
            .filter(|_| item.as_float().is_some())
        {
            if let Err(problem) = check_float_literal(lit, x) {
                return Err(self.err(
                    line,
                    Some(key),
                    format!("`{spec_key}` = {} {problem}", echo(lit)),
                ));
            }
        }
        if !x.is_finite() {
            return Err(self.err(
                line,
                Some(key),
                format!("`{spec_key}` must be finite, found {x}"),
            ));
        }
        Ok(x)
    }

    /// One distribution: the key checked first (does it name parameters?), then the table.
    fn entry(&self, key: &str, item: &toml_edit::Item, line: usize) -> Res<ScatterEntry> {
        let Some(target) = self.schema.target(key) else {
            return Err(self.err(
                line,
                Some(key),
                format!(
                    "not a parameter of {}{}",
                    model_name(self.schema.model()),
                    self.schema.suggestion(key)
                ),
            ));
        };
        let targets: Vec<String> = target.names().map(str::to_string).collect();
        let named = self.schema.named_values_of(&target);
        if !named.is_empty() {
            return Err(self.err(
                line,
                Some(key),
                "a discrete selector (it takes named values) cannot be scattered",
            ));
        }
        let Some(spec) = item.as_table_like() else {
            return Err(self.err(
                line,
                Some(key),
                format!(
                    "expected a distribution table such as `{{ distribution = \"normal\", cv = 0.05 }}`, found {}",
                    item.type_name()
                ),
            ));
        };
        // the values the targets have in the study, and their constraints
        let info: Vec<(f64, Constraint)> = targets
            .iter()
            .map(|t| (self.info)(t).unwrap_or((f64::NAN, Constraint::Finite)))
            .collect();
        let mut values: Vec<(&str, f64, usize)> = Vec::new();
        let mut kind: Option<(&'static str, usize)> = None;
        for (k, _) in spec.iter() {
            let (sk, si) = spec.get_key_value(k).expect("key from iteration");
            let l = self.line_of(Some(sk), Some(si));
            if k == "distribution" {
                let name = si.as_str().ok_or_else(|| {
                    self.err(
                        l,
                        Some(key),
                        "`distribution` must be a string such as \"normal\"",
                    )
                })?;
                let found = KINDS.iter().find(|n| **n == name).ok_or_else(|| {
                    self.err(
                        l,
                        Some(key),
                        format!(
                            "unknown distribution `{}`{}; the kinds are {}",
                            echo(name),
                            did_you_mean(name, KINDS.iter().copied()).unwrap_or_default(),
                            KINDS.join(", ")
                        ),
                    )
                })?;
                kind = Some((found, l));
                continue;
            }
            let Some(&sk_static) = SPEC_KEYS.iter().find(|n| **n == k) else {
                return Err(self.err(
                    l,
                    Some(key),
                    format!(
                        "unknown key `{}`{} in a distribution (keys: {})",
                        echo(k),
                        did_you_mean(k, SPEC_KEYS.iter().copied()).unwrap_or_default(),
                        SPEC_KEYS.join(", ")
                    ),
                ));
            };
            values.push((sk_static, self.number(key, k, si, l)?, l));
        }
        let Some((kind, kind_line)) = kind else {
            return Err(self.err(
                line,
                Some(key),
                format!("no `distribution` (one of {})", KINDS.join(", ")),
            ));
        };
        let get = |n: &str| values.iter().find(|(k, _, _)| *k == n).map(|v| (v.1, v.2));
        let allowed: &[&str] = match kind {
            "normal" | "truncated_normal" => &["mean", "sd", "cv", "min", "max"],
            "uniform" => &["min", "max"],
            _ => &["median", "sigma_log", "cv", "min", "max"],
        };
        if let Some((k, _, l)) = values.iter().find(|(k, _, _)| !allowed.contains(k)) {
            return Err(self.err(
                *l,
                Some(key),
                format!(
                    "`{k}` is not a parameter of a {kind} distribution (it takes {})",
                    allowed.join(", ")
                ),
            ));
        }
        let reference = |what: &str| -> Res<f64> {
            let v0 = info[0].0;
            if info.iter().any(|(v, _)| v.to_bits() != v0.to_bits()) {
                return Err(self.err(
                    line,
                    Some(key),
                    format!(
                        "the {} parameters it sets have different values in the study; give `{what}` or scatter each one",
                        targets.len()
                    ),
                ));
            }
            Ok(v0)
        };
        let one_of = |a: &str, b: &str| -> Res<(&'static str, f64, usize)> {
            match (get(a), get(b)) {
                (Some(_), Some((_, l))) => {
                    Err(self.err(l, Some(key), format!("give `{a}` or `{b}`, not both")))
                }
                (Some((x, l)), None) => Ok((leak(a), x, l)),
                (None, Some((x, l))) => Ok((leak(b), x, l)),
                (None, None) => Err(self.err(
                    kind_line,
                    Some(key),
                    format!("a {kind} distribution needs `{a}` or `{b}`"),
                )),
            }
        };
        let positive = |what: &str, x: f64, l: usize| -> Res<()> {
            if x > 0.0 {
                Ok(())
            } else {
                Err(self.err(
                    l,
                    Some(key),
                    format!("`{what}` must be positive, found {x}"),
                ))
            }
        };
        let (mut min, mut max) = (f64::NEG_INFINITY, f64::INFINITY);
        if let Some((x, _)) = get("min") {
            min = x;
        }
        if let Some((x, _)) = get("max") {
            max = x;
        }
        if min >= max {
            let l = get("max").map_or(line, |v| v.1);
            return Err(self.err(
                l,
                Some(key),
                format!("`min` = {min} must be less than `max` = {max}"),
            ));
        }
        let distribution = match kind {
            "normal" | "truncated_normal" => {
                if kind == "truncated_normal" && get("min").is_none() && get("max").is_none() {
                    return Err(self.err(
                        kind_line,
                        Some(key),
                        "a truncated_normal distribution needs `min` and/or `max`",
                    ));
                }
                let mean = match get("mean") {
                    Some((m, _)) => m,
                    None => reference("mean")?,
                };
                let (which, x, l) = one_of("sd", "cv")?;
                positive(which, x, l)?;
                let sd = if which == "cv" {
                    if mean == 0.0 {
                        return Err(self.err(
                            l,
                            Some(key),
                            "`cv` (sd/|mean|) needs a non-zero mean: give `sd`",
                        ));
                    }
                    x * mean.abs()
                } else {
                    x
                };
                Distribution::Normal { mean, sd }
            }
            "uniform" => {
                let (Some(_), Some(_)) = (get("min"), get("max")) else {
                    return Err(self.err(
                        kind_line,
                        Some(key),
                        "a uniform distribution needs `min` and `max`",
                    ));
                };
                Distribution::Uniform { min, max }
            }
            _ => {
                let (median, ml) = match get("median") {
                    Some(m) => m,
                    None => (reference("median")?, line),
                };
                if median <= 0.0 {
                    return Err(self.err(
                        ml,
                        Some(key),
                        format!(
                            "a lognormal distribution needs a positive median, found {median}{}",
                            if get("median").is_none() {
                                " (the parameter's value in the study)"
                            } else {
                                ""
                            }
                        ),
                    ));
                }
                let (which, x, l) = one_of("sigma_log", "cv")?;
                positive(which, x, l)?;
                let sigma_log = if which == "cv" {
                    x.mul_add(x, 1.0).ln().sqrt()
                } else {
                    x
                };
                if max <= 0.0 {
                    return Err(self.err(
                        get("max").map_or(line, |v| v.1),
                        Some(key),
                        format!(
                            "`max` = {max} leaves no value of a lognormal distribution (its values are positive)"
                        ),
                    ));
                }
                Distribution::LogNormal { median, sigma_log }
            }
        };
        // the support must lie inside each target's declared constraint
        let lowest = match distribution {
            Distribution::LogNormal { .. } => Lowest::AbovePositiveZero,
            _ if min.is_finite() => Lowest::At(min),
            _ => Lowest::Unbounded,
        };
        for (t, (_, c)) in targets.iter().zip(&info) {
            let ok = match (c, lowest) {
                (Constraint::Finite, _) | (_, Lowest::AbovePositiveZero) => true,
                (Constraint::Positive, Lowest::At(m)) => m > 0.0,
                (Constraint::NonNegative, Lowest::At(m)) => m >= 0.0,
                (_, Lowest::Unbounded) => false,
            };
            if !ok {
                let (word, bound) = match c {
                    Constraint::Positive => ("positive", "> 0"),
                    _ => ("non-negative", "≥ 0"),
                };
                let reach = match lowest {
                    Lowest::At(m) => format!("its values reach down to `min` = {m}"),
                    _ => format!("a {kind} distribution without `min` takes every value"),
                };
                let t_note = if targets.len() > 1 || t != key {
                    format!(" (`{t}`)")
                } else {
                    String::new()
                };
                return Err(self.err(
                    get("min").map_or(kind_line, |v| v.1),
                    Some(key),
                    format!(
                        "the parameter{t_note} is declared {word}, but {reach}: give `min` {bound} (truncated_normal) or use a lognormal; samples are never clamped"
                    ),
                ));
            }
        }
        Ok(ScatterEntry {
            key: key.to_string(),
            targets,
            line,
            kind,
            distribution,
            min,
            max,
        })
    }

    fn correlations(
        &self,
        item: &toml_edit::Item,
        line: usize,
        entries: &[ScatterEntry],
    ) -> Res<Vec<Correlation>> {
        let not_array = || {
            self.err(
                line,
                None,
                "`correlation` must be an array of tables: `[[correlation]]` with `between = [A, B]` and `rho`",
            )
        };
        // (table, line of the table)
        let mut tables: Vec<(&dyn toml_edit::TableLike, usize)> = Vec::new();
        if let Some(a) = item.as_array_of_tables() {
            for t in a.iter() {
                let l = t
                    .iter()
                    .next()
                    .and_then(|(k, _)| t.get_key_value(k))
                    .map_or(line, |(k, i)| self.line_of(Some(k), Some(i)));
                tables.push((t, l));
            }
        } else if let Some(a) = item.as_array() {
            for v in a.iter() {
                let t = v.as_inline_table().ok_or_else(not_array)?;
                let l = v.span().map_or(line, |s| self.lines.line(s.start));
                tables.push((t, l));
            }
        } else {
            return Err(not_array());
        }
        let mut out: Vec<Correlation> = Vec::new();
        for (n, (t, l)) in tables.into_iter().enumerate() {
            if n == MAX_CORRELATIONS {
                return Err(self.err(
                    l,
                    None,
                    format!("more than {MAX_CORRELATIONS} correlations (the limit)"),
                ));
            }
            let mut between: Option<(usize, usize)> = None;
            let mut rho: Option<f64> = None;
            for (k, _) in t.iter() {
                let (kk, ki) = t.get_key_value(k).expect("key from iteration");
                let kl = self.line_of(Some(kk), Some(ki));
                match k {
                    "between" => {
                        let names: Option<Vec<&str>> = ki
                            .as_array()
                            .map(|a| a.iter().map(|v| v.as_str()).collect::<Option<Vec<_>>>())
                            .unwrap_or(None);
                        let names = names.filter(|v| v.len() == 2).ok_or_else(|| {
                            self.err(
                                kl,
                                None,
                                "`between` must name two scattered parameters: `between = [\"A\", \"B\"]`",
                            )
                        })?;
                        let index = |name: &str| {
                            entries.iter().position(|e| e.key == name).ok_or_else(|| {
                                self.err(
                                    kl,
                                    Some(name),
                                    format!(
                                        "a correlation names a key that `[scatter]` does not have{}",
                                        did_you_mean(name, entries.iter().map(|e| e.key.as_str()))
                                            .unwrap_or_default()
                                    ),
                                )
                            })
                        };
                        let (a, b) = (index(names[0])?, index(names[1])?);
                        if a == b {
                            return Err(self.err(
                                kl,
                                Some(names[0]),
                                "a parameter is not correlated with itself (its correlation is 1)",
                            ));
                        }
                        between = Some((a.min(b), a.max(b)));
                    }
                    "rho" => {
                        let x = self.number("rho", "rho", ki, kl).map_err(|_| {
                            self.err(kl, None, "`rho` must be a finite number in (-1, 1)")
                        })?;
                        if !(x > -1.0 && x < 1.0) {
                            return Err(self.err(
                                kl,
                                None,
                                format!("`rho` = {x} must lie strictly between -1 and 1"),
                            ));
                        }
                        rho = Some(x);
                    }
                    other => {
                        return Err(self.err(
                            kl,
                            None,
                            format!(
                                "unknown key `{}`{} in a correlation (keys: between, rho)",
                                echo(other),
                                did_you_mean(other, ["between", "rho"]).unwrap_or_default()
                            ),
                        ))
                    }
                }
            }
            let (Some((a, b)), Some(rho)) = (between, rho) else {
                return Err(self.err(l, None, "a correlation needs `between` and `rho`"));
            };
            if let Some(prev) = out.iter().find(|c| (c.a, c.b) == (a, b)) {
                return Err(self.err(
                    l,
                    Some(&entries[b].key),
                    format!(
                        "its correlation with `{}` is given twice (first at line {})",
                        echo(&entries[a].key),
                        prev.line
                    ),
                ));
            }
            out.push(Correlation { a, b, rho, line: l });
        }
        Ok(out)
    }

    /// The Cholesky factor of the correlated entries' correlation matrix.
    fn copula(&self, entries: &[ScatterEntry], corr: &[Correlation]) -> Res<Option<Copula>> {
        if corr.is_empty() {
            return Ok(None);
        }
        let members: Vec<usize> = (0..entries.len())
            .filter(|i| corr.iter().any(|c| c.a == *i || c.b == *i))
            .collect();
        let m = members.len();
        let pos = |i: usize| members.iter().position(|&x| x == i).expect("member");
        let mut c = vec![0.0; m * m];
        for k in 0..m {
            c[k * m + k] = 1.0;
        }
        for r in corr {
            let (i, j) = (pos(r.a), pos(r.b));
            c[i * m + j] = r.rho;
            c[j * m + i] = r.rho;
        }
        let mut l = vec![0.0; m * m];
        for j in 0..m {
            let mut d = c[j * m + j];
            for k in 0..j {
                d -= l[j * m + k] * l[j * m + k];
            }
            if d.is_nan() || d < MIN_PIVOT {
                let line = corr
                    .iter()
                    .filter(|r| pos(r.a) <= j && pos(r.b) <= j)
                    .map(|r| r.line)
                    .max()
                    .unwrap_or(1);
                let names: Vec<String> = members[..=j]
                    .iter()
                    .map(|&i| format!("`{}`", echo(&entries[i].key)))
                    .collect();
                return Err(self.err(
                    line,
                    Some(&entries[members[j]].key),
                    format!(
                        "the correlations among {} do not form a positive-definite matrix (Cholesky pivot {d:.3e} at this parameter): they contradict each other",
                        names.join(", ")
                    ),
                ));
            }
            let djj = d.sqrt();
            l[j * m + j] = djj;
            for i in j + 1..m {
                let mut s = c[i * m + j];
                for k in 0..j {
                    s -= l[i * m + k] * l[j * m + k];
                }
                l[i * m + j] = s / djj;
            }
        }
        Ok(Some(Copula { members, factor: l }))
    }
}

#[derive(Debug, Clone, Copy)]
enum Lowest {
    /// A lognormal: every value positive.
    AbovePositiveZero,
    /// The smallest value is `min`.
    At(f64),
    /// No lower bound.
    Unbounded,
}

fn model_name(model: &str) -> String {
    if model.is_empty() {
        "the model".to_string()
    } else {
        format!("model `{model}`")
    }
}

/// The static name of a spec key (the keys are few and fixed).
fn leak(name: &str) -> &'static str {
    SPEC_KEYS
        .iter()
        .copied()
        .find(|k| *k == name)
        .unwrap_or("value")
}
