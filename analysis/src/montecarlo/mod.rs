//! Monte Carlo squeal propensity (docs/montecarlo.md): the study's parameters scattered as a
//! scatter file says ([`squeal_input::scatter`]), and for every sample the primary operating
//! point (Eq. 35, the rule of [`crate::operating_point::primary_index`]), its eigenvalues
//! (Eq. 39) and the stability [`Verdict`]; then the fraction of samples that squeal with its
//! Wilson interval, the unstable frequencies per mode family, the rank correlations that say
//! which scatter drives squeal, and the convergence of the estimate.
//!
//! Sample `i` is a pure function of `(seed, i)` ([`sequence`]): its uniform numbers, then the
//! Gaussian copula of the correlated parameters (`z = L·Φ⁻¹(u)`, `u' = Φ(z)`), then each
//! entry's inverse CDF ([`quantile::Transform`]). Each sample's analysis starts from nothing
//! (a fresh engine, the full operating-point search), so a study split into index ranges
//! ([`MonteCarloRequest::start`]) gives bit for bit the rows of the whole, and
//! [`MonteCarlo::merge`] of the shards gives its results.

pub mod joe_kuo;
pub mod quantile;
pub mod sequence;
pub mod statistics;

use rayon::prelude::*;
use serde::Serialize;
use squeal_input::scatter::{Scatter, ScatterEntry};
use squeal_runtime::{Model, ParamSet};

use crate::error::{Error, Result};
use crate::operating_point::{check_constants, Engine};
use crate::params::validate;
use crate::progress::{advance, Progress};
use crate::ser::ser_f64;
use crate::stability::{classify, least_stable, verdict, Growth, Verdict};

pub use quantile::{normal_cdf, normal_quantile, normal_sf, Transform};
pub use sequence::{Sampler, SOBOL_DIMENSIONS, SOBOL_MAX_INDEX};
pub use statistics::{Proportion, MAX_BINS};

/// Most samples of one study (or shard).
pub const MAX_SAMPLES: u64 = 1 << 18;

/// How the samples are analysed (recorded with the results).
pub const MONTECARLO_METHOD: &str = "per sample: the scattered values applied to the study's parameters and validated; the primary operating point by the full multi-start + deflation search (compressive, smallest tilt, smallest first-order deviation); its eigenvalues and the stability verdict (relative tolerance 1e-9 of the spectral radius); the unstable oscillatory modes' frequencies and, for a model with an instance pair, their families";

/// What a Monte Carlo study computes.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct MonteCarloRequest {
    /// Samples to analyse (1 ..= [`MAX_SAMPLES`]).
    pub samples: u64,
    /// The seed of the uniform numbers.
    pub seed: u64,
    pub sampler: Sampler,
    /// Index of the first sample (a shard of a larger study starts past 0).
    pub start: u64,
}

impl MonteCarloRequest {
    /// `samples` samples from index 0, pseudo-random numbers of `seed`.
    pub fn new(samples: u64, seed: u64) -> MonteCarloRequest {
        MonteCarloRequest {
            samples,
            seed,
            sampler: Sampler::Random,
            start: 0,
        }
    }

    /// The sample count within [1, [`MAX_SAMPLES`]]; Sobol' indices below 2³².
    pub fn check(&self) -> Result<()> {
        if self.samples == 0 || self.samples > MAX_SAMPLES {
            return Err(Error::request(format!(
                "samples: {} is outside 1..={MAX_SAMPLES} (the most samples of one study; split a larger one into shards with a start index)",
                self.samples
            )));
        }
        if self.sampler == Sampler::Sobol
            && self
                .start
                .checked_add(self.samples)
                .is_none_or(|e| e > SOBOL_MAX_INDEX)
        {
            return Err(Error::request(format!(
                "samples: the Sobol' sequence has indices below 2^32 = {SOBOL_MAX_INDEX}; start {} + samples {} exceeds them",
                self.start, self.samples
            )));
        }
        if self.start.checked_add(self.samples).is_none() {
            return Err(Error::request("samples: start + samples overflows"));
        }
        Ok(())
    }
}

/// The sampling design of a scatter file: each entry's inverse CDF and the copula.
#[derive(Debug, Clone)]
pub struct Design {
    transforms: Vec<Transform>,
    copula: Option<(Vec<usize>, Vec<f64>)>,
    sampler: Sampler,
    seed: u64,
}

impl Design {
    /// The design of `scatter` for `sampler` and `seed`; `Err` where a truncation keeps too
    /// little probability ([`quantile::MIN_TRUNCATED_MASS`]) or the entries outnumber the
    /// Sobol' dimensions.
    pub fn new(scatter: &Scatter, sampler: Sampler, seed: u64) -> Result<Design> {
        if sampler == Sampler::Sobol && scatter.entries.len() > SOBOL_DIMENSIONS {
            return Err(Error::input(format!(
                "{}: {} scattered parameters, more than the {SOBOL_DIMENSIONS} dimensions of the Sobol' sequence",
                scatter.origin,
                scatter.entries.len()
            )));
        }
        let transforms = scatter
            .entries
            .iter()
            .map(|e| {
                Transform::of(e).map_err(|why| {
                    Error::input(format!(
                        "{}:{}: parameter `{}`: {why}",
                        scatter.origin, e.line, e.key
                    ))
                })
            })
            .collect::<Result<Vec<_>>>()?;
        Ok(Design {
            transforms,
            copula: scatter
                .copula
                .as_ref()
                .map(|c| (c.members.clone(), c.factor.clone())),
            sampler,
            seed,
        })
    }

    /// The scattered values of sample `index`, one per entry (module docs).
    pub fn values(&self, index: u64) -> Vec<f64> {
        let mut u: Vec<f64> = (0..self.transforms.len())
            .map(|d| sequence::uniform(self.sampler, self.seed, index, d))
            .collect();
        if let Some((members, l)) = &self.copula {
            let m = members.len();
            let z: Vec<f64> = members.iter().map(|&i| normal_quantile(u[i])).collect();
            for (r, &i) in members.iter().enumerate() {
                let zr: f64 = (0..=r).map(|k| l[r * m + k] * z[k]).sum();
                // u' = Φ(z'), from the side where it is accurate
                u[i] = if zr > 0.0 {
                    1.0 - normal_sf(zr)
                } else {
                    normal_cdf(zr)
                };
                u[i] = u[i].clamp(f64::MIN_POSITIVE, 1.0 - f64::EPSILON / 2.0);
            }
        }
        self.transforms
            .iter()
            .zip(&u)
            .map(|(t, &u)| t.value(u))
            .collect()
    }
}

/// What became of one sample.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case", tag = "outcome", content = "reason")]
pub enum Outcome {
    Stable,
    Unstable,
    /// No verdict: eigenvalues below the resolution ([`Verdict::Undetermined`]).
    Undetermined(String),
    /// No operating point in the physical range (what that means is the model's: a skid).
    NoOperatingPoint(String),
    /// The analysis failed (a solver that did not converge).
    Failed(String),
    /// The sampled values break a constraint of the model (its `check` clauses).
    Invalid(String),
}

impl Outcome {
    /// `stable`, `unstable`, `undetermined`, `no_operating_point`, `failed`, `invalid`.
    pub fn word(&self) -> &'static str {
        match self {
            Outcome::Stable => "stable",
            Outcome::Unstable => "unstable",
            Outcome::Undetermined(_) => "undetermined",
            Outcome::NoOperatingPoint(_) => "no_operating_point",
            Outcome::Failed(_) => "failed",
            Outcome::Invalid(_) => "invalid",
        }
    }

    /// The reason of an outcome without a verdict.
    pub fn reason(&self) -> Option<&str> {
        match self {
            Outcome::Undetermined(r)
            | Outcome::NoOperatingPoint(r)
            | Outcome::Failed(r)
            | Outcome::Invalid(r) => Some(r),
            _ => None,
        }
    }
}

/// One unstable oscillatory mode of a sample.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct UnstableMode {
    #[serde(serialize_with = "ser_f64")]
    pub re: f64,
    #[serde(serialize_with = "ser_f64")]
    pub freq_hz: f64,
    /// `in-phase`, `out-of-phase`, `localized` (models with an instance pair), else `None`.
    pub family: Option<&'static str>,
}

/// The columns of a table of samples (a front end's samples.csv), in order: `index`, then one
/// column per scattered parameter (named by its key in the scatter file, inserted after
/// `index`), then these: the outcome word ([`Outcome::word`]), max Re λ (1/s) and its frequency
/// (Hz), the dominant unstable mode's frequency (Hz) and family, the number of unstable
/// oscillatory modes, and the reason of an outcome without a verdict.
pub const SAMPLE_COLUMNS: [&str; 8] = [
    "index",
    "outcome",
    "max_real",
    "max_real_freq_hz",
    "dominant_freq_hz",
    "dominant_family",
    "n_unstable",
    "reason",
];

/// One sample (a row of the CSV).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SampleRow {
    pub index: u64,
    /// The scattered values, one per entry of the scatter file.
    pub values: Vec<f64>,
    #[serde(flatten)]
    pub outcome: Outcome,
    /// Largest real part of the primary operating point's eigenvalues (1/s).
    pub max_real: Option<f64>,
    /// Frequency of that eigenvalue (Hz).
    pub max_real_freq_hz: Option<f64>,
    /// The growing oscillatory modes, most unstable first.
    pub unstable_modes: Vec<UnstableMode>,
}

impl SampleRow {
    /// The most unstable oscillatory mode, if the sample squeals.
    pub fn dominant(&self) -> Option<&UnstableMode> {
        self.unstable_modes.first()
    }
}

/// How many samples ended how.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Serialize)]
pub struct Counts {
    pub samples: u64,
    pub stable: u64,
    pub unstable: u64,
    pub undetermined: u64,
    pub no_operating_point: u64,
    pub failed: u64,
    pub invalid: u64,
}

/// A scattered parameter as the results describe it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Scattered {
    /// The key of the scatter file.
    pub key: String,
    /// The parameters it sets.
    pub targets: Vec<String>,
    /// The distribution ([`ScatterEntry::describe`]).
    pub distribution: String,
}

/// The histogram of unstable frequencies: common bins, counts per family.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FrequencyHistogram {
    /// Bin edges (Hz), at most [`MAX_BINS`] bins.
    pub edges_hz: Vec<f64>,
    /// `(family, counts)`: `in-phase`, `out-of-phase`, `localized` for a model with an
    /// instance pair, else one `all`. Every unstable oscillatory mode of every sample counts.
    pub families: Vec<(String, Vec<u64>)>,
}

/// How strongly one scattered parameter drives squeal.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Driver {
    pub key: String,
    /// Spearman correlation with max Re λ over the samples with a verdict.
    pub with_max_real: Option<f64>,
    /// Spearman correlation with the unstable indicator (1 unstable, 0 stable).
    pub with_unstable: Option<f64>,
}

/// The propensity after the first `samples` rows.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct ConvergencePoint {
    pub samples: u64,
    pub propensity: Option<Proportion>,
    #[serde(serialize_with = "ser_f64")]
    pub half_width: f64,
}

/// A finished Monte Carlo study.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MonteCarlo {
    pub model: &'static str,
    /// The scatter file.
    pub scatter: String,
    pub parameters: Vec<Scattered>,
    pub sampler: Sampler,
    pub seed: u64,
    /// The first sample's index.
    pub start: u64,
    pub counts: Counts,
    /// Squeal propensity: unstable / (stable + unstable), with its Wilson 95 % interval;
    /// `None` when no sample has a verdict.
    pub propensity: Option<Proportion>,
    pub rows: Vec<SampleRow>,
    pub histogram: FrequencyHistogram,
    /// One per scattered parameter, in file order.
    pub drivers: Vec<Driver>,
    /// After ⌈N/8⌉, ⌈N/4⌉, ⌈N/2⌉ and N samples.
    pub convergence: Vec<ConvergencePoint>,
    pub method: &'static str,
}

/// The analysis of one sample's parameters.
fn evaluate<M: Model>(p: M::Params) -> (Outcome, Option<(f64, f64)>, Vec<UnstableMode>) {
    let invalid = |e: Error| (Outcome::Invalid(e.to_string()), None, Vec::new());
    if let Err(e) = validate(&p).and_then(|_| check_constants::<M>(&p)) {
        return invalid(e);
    }
    let mut engine = match Engine::<M>::new(p) {
        Ok(e) => e,
        Err(e @ Error::Input(_)) => return invalid(e),
        Err(e) => return (Outcome::Failed(e.to_string()), None, Vec::new()),
    };
    let root = match engine.primary_by_search() {
        Ok((root, _)) => root,
        Err(Error::NoOperatingPoint(m)) => {
            return (Outcome::NoOperatingPoint(m.to_string()), None, Vec::new())
        }
        Err(e) => return (Outcome::Failed(e.to_string()), None, Vec::new()),
    };
    let eigs = match engine.eigenvalues(&root.state) {
        Ok(v) => v,
        Err(e) => return (Outcome::Failed(e.to_string()), None, Vec::new()),
    };
    let top = least_stable(&eigs).map(|i| (eigs[i].re, eigs[i].freq_hz));
    let outcome = match verdict(&eigs) {
        Verdict::Stable => Outcome::Stable,
        Verdict::Unstable => Outcome::Unstable,
        Verdict::Undetermined(why) => Outcome::Undetermined(why),
    };
    let classes = classify(&eigs);
    let mut modes = Vec::new();
    for (e, g) in eigs.iter().zip(&classes) {
        if *g == Growth::Growing && e.is_oscillatory() {
            let family = crate::family::grid_family(&mut engine, &root.state, e);
            modes.push(UnstableMode {
                re: e.re,
                freq_hz: e.freq_hz,
                family,
            });
        }
    }
    modes.sort_by(|a, b| b.re.total_cmp(&a.re));
    (outcome, top, modes)
}

/// The Monte Carlo study of model `M` on top of `base` (module docs).
pub fn montecarlo<M: Model>(
    base: &M::Params,
    scatter: &Scatter,
    req: &MonteCarloRequest,
    progress: &dyn Progress,
) -> Result<MonteCarlo> {
    req.check()?;
    let design = Design::new(scatter, req.sampler, req.seed)?;
    progress.begin("montecarlo", req.samples);
    let rows: Vec<SampleRow> = (req.start..req.start + req.samples)
        .into_par_iter()
        .map(|index| {
            let values = design.values(index);
            let mut p = base.clone();
            for (e, &x) in scatter.entries.iter().zip(&values) {
                for t in &e.targets {
                    if let Some(slot) = p.get_mut(t) {
                        *slot = x;
                    }
                }
            }
            let (outcome, top, unstable_modes) = evaluate::<M>(p);
            advance(progress, 1)?;
            Ok(SampleRow {
                index,
                values,
                outcome,
                max_real: top.map(|t| t.0),
                max_real_freq_hz: top.map(|t| t.1),
                unstable_modes,
            })
        })
        .collect::<Result<Vec<_>>>()?;
    Ok(aggregate::<M>(scatter, req.sampler, req.seed, rows))
}

fn scattered(scatter: &Scatter) -> Vec<Scattered> {
    scatter
        .entries
        .iter()
        .map(|e: &ScatterEntry| Scattered {
            key: e.key.clone(),
            targets: e.targets.clone(),
            distribution: e.describe(),
        })
        .collect()
}

fn counts(rows: &[SampleRow]) -> Counts {
    let mut c = Counts {
        samples: rows.len() as u64,
        ..Counts::default()
    };
    for r in rows {
        match r.outcome {
            Outcome::Stable => c.stable += 1,
            Outcome::Unstable => c.unstable += 1,
            Outcome::Undetermined(_) => c.undetermined += 1,
            Outcome::NoOperatingPoint(_) => c.no_operating_point += 1,
            Outcome::Failed(_) => c.failed += 1,
            Outcome::Invalid(_) => c.invalid += 1,
        }
    }
    c
}

/// The results of `rows` (in index order): a pure function of them, so that shards merge.
fn aggregate<M: Model>(
    scatter: &Scatter,
    sampler: Sampler,
    seed: u64,
    rows: Vec<SampleRow>,
) -> MonteCarlo {
    let parameters = scattered(scatter);
    MonteCarlo::from_rows(
        M::NAME,
        M::analysis().pair.is_some(),
        scatter.origin.clone(),
        parameters,
        sampler,
        seed,
        rows,
    )
}

impl MonteCarlo {
    /// The results of the rows `rows` (index order, contiguous) of a study.
    fn from_rows(
        model: &'static str,
        paired: bool,
        scatter: String,
        parameters: Vec<Scattered>,
        sampler: Sampler,
        seed: u64,
        rows: Vec<SampleRow>,
    ) -> MonteCarlo {
        let c = counts(&rows);
        let propensity = Proportion::wilson(c.unstable, c.stable + c.unstable);
        // histogram of every unstable oscillatory mode, per family
        let all: Vec<f64> = rows
            .iter()
            .flat_map(|r| r.unstable_modes.iter().map(|m| m.freq_hz))
            .collect();
        let edges = statistics::bin_edges(&all);
        let labels: Vec<&str> = if paired {
            vec!["in-phase", "out-of-phase", "localized"]
        } else {
            vec!["all"]
        };
        let families = labels
            .iter()
            .map(|&l| {
                let v: Vec<f64> = rows
                    .iter()
                    .flat_map(|r| r.unstable_modes.iter())
                    .filter(|m| !paired || m.family == Some(l))
                    .map(|m| m.freq_hz)
                    .collect();
                (l.to_string(), statistics::bin_counts(&edges, &v))
            })
            .collect();
        // rank correlations over the samples with a verdict
        let decided: Vec<&SampleRow> = rows
            .iter()
            .filter(|r| matches!(r.outcome, Outcome::Stable | Outcome::Unstable))
            .collect();
        let y: Vec<f64> = decided
            .iter()
            .map(|r| r.max_real.unwrap_or(f64::NAN))
            .collect();
        let ind: Vec<f64> = decided
            .iter()
            .map(|r| f64::from(u8::from(r.outcome == Outcome::Unstable)))
            .collect();
        let drivers = parameters
            .iter()
            .enumerate()
            .map(|(k, p)| {
                let x: Vec<f64> = decided.iter().map(|r| r.values[k]).collect();
                Driver {
                    key: p.key.clone(),
                    with_max_real: statistics::spearman(&x, &y),
                    with_unstable: statistics::spearman(&x, &ind),
                }
            })
            .collect();
        let n = rows.len() as u64;
        let mut marks: Vec<u64> = [8, 4, 2, 1].iter().map(|d| n.div_ceil(*d)).collect();
        marks.dedup();
        let convergence = marks
            .into_iter()
            .map(|m| {
                let c = counts(&rows[..m as usize]);
                let p = Proportion::wilson(c.unstable, c.stable + c.unstable);
                ConvergencePoint {
                    samples: m,
                    propensity: p,
                    half_width: p.map_or(f64::NAN, |p| p.half_width()),
                }
            })
            .collect();
        MonteCarlo {
            model,
            scatter,
            parameters,
            sampler,
            seed,
            start: rows.first().map_or(0, |r| r.index),
            counts: c,
            propensity,
            rows,
            histogram: FrequencyHistogram {
                edges_hz: edges,
                families,
            },
            drivers,
            convergence,
            method: MONTECARLO_METHOD,
        }
    }

    /// The results of a study run in shards: `parts` in order, each starting where the one
    /// before ends, of one model, scatter, sampler and seed. The result equals that of the
    /// study run whole.
    pub fn merge(parts: &[MonteCarlo]) -> Result<MonteCarlo> {
        let Some(first) = parts.first() else {
            return Err(Error::request("merge: no parts"));
        };
        let mut rows = Vec::new();
        let mut next = first.start;
        for p in parts {
            if (p.model, &p.scatter, &p.parameters, p.sampler, p.seed)
                != (
                    first.model,
                    &first.scatter,
                    &first.parameters,
                    first.sampler,
                    first.seed,
                )
            {
                return Err(Error::request(
                    "merge: the parts differ in model, scatter, sampler or seed",
                ));
            }
            if p.start != next {
                return Err(Error::request(format!(
                    "merge: a part starts at sample {} where {next} was expected",
                    p.start
                )));
            }
            next = p.start + p.rows.len() as u64;
            rows.extend(p.rows.iter().cloned());
        }
        let paired = first.histogram.families.len() > 1;
        Ok(MonteCarlo::from_rows(
            first.model,
            paired,
            first.scatter.clone(),
            first.parameters.clone(),
            first.sampler,
            first.seed,
            rows,
        ))
    }
}

/// The scatter file `path` read for the study parameters `p`, its truncations checked
/// ([`Design::new`]); errors name the file, the line and the parameter.
pub fn load_scatter<P: ParamSet>(p: &P, path: &std::path::Path) -> Result<Scatter> {
    let s =
        squeal_input::scatter::load_scatter(p, path).map_err(|e| Error::input(e.to_string()))?;
    Design::new(&s, Sampler::Random, 0)?;
    Ok(s)
}

/// The scatter text `text` (from `origin`) read for the study parameters `p`, as
/// [`load_scatter`].
pub fn scatter_from_text<P: ParamSet>(p: &P, text: &str, origin: &str) -> Result<Scatter> {
    let s = squeal_input::scatter::scatter_from_text(p, text, origin)
        .map_err(|e| Error::input(e.to_string()))?;
    Design::new(&s, Sampler::Random, 0)?;
    Ok(s)
}
