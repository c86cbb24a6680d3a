//! `squeal._squeal`: the native half of the `squeal` Python package, a thin binding of
//! [`squeal_analysis`] for the models of the registry ([`squeal_registry::MODELS`]).
//!
//! One class, [`PyStudy`] (`squeal._squeal.Study`), holds a model with a resolved parameter set
//! as the registry opens it by name ([`squeal_registry::open`]: a `Box<dyn AnyStudy>`, so that
//! this crate compiles none of the analyses itself); each analysis method checks and converts
//! its arguments, runs the analysis without the GIL and interruptibly ([`run`]), and returns its
//! result as JSON text and named arrays ([`convert`]). The Python layer (`squeal/_model.py`) turns those into NumPy
//! arrays and result classes, so that this file changes only when the analysis API does. The
//! numbers are the analysis crate's, computed by the same code as the CLI's.

mod convert;
mod errors;
mod params;
mod run;

use std::path::PathBuf;
use std::time::Instant;

use pyo3::prelude::*;
use pyo3::types::PyDict;
use serde_json::{json, Value};
use squeal_analysis::cycles::request::{DEFAULT_HOPF_AMPLITUDE, DEFAULT_SIMULATION_AMPLITUDE};
use squeal_analysis::ser::number_text;
use squeal_analysis::suggest::did_you_mean;
use squeal_analysis::{
    msg, AnyStudy, Axis, BoundaryOptions, ContinuationOptions, Count, CycleRequest, CycleStart,
    Error, HopfPoint, Linspace, Message, Method, ModeSelection, MonteCarloRequest, ParamRange, Ref,
    RowSink, Sampler, Silent, SimRequest, Start, MAX_GRID_POINTS,
};
use squeal_registry::MODELS;
use squeal_runtime::{Constraint, DofKind};

use crate::convert::Arrays;
use crate::params::overrides;
use crate::run::Stop;

/// Largest number of values (rows × (1 + columns)) of a time history held in memory: 2²⁵
/// `f64`, 256 MiB.
pub const MAX_HISTORY_VALUES: usize = 1 << 25;

/// A model with a resolved, validated parameter set (`squeal.Model` wraps it).
#[pyclass(frozen, module = "squeal._squeal", name = "Study")]
struct PyStudy {
    inner: Box<dyn AnyStudy>,
}

/// An axis as Python receives it: `(name, values)`.
type NamedValues = (String, Vec<f64>);

/// A `dict` of named arrays (`bytearray`s), see [`convert`].
type Named<'py> = Bound<'py, PyDict>;

impl PyStudy {
    fn err(&self, py: Python<'_>, e: &Error) -> PyErr {
        errors::to_py(py, e, self.inner.model())
    }

    fn stop(&self, py: Python<'_>, s: Stop) -> PyErr {
        match s {
            Stop::Analysis(e) => self.err(py, &e),
            Stop::Python(e) => e,
        }
    }

    fn request(&self, py: Python<'_>, m: Message) -> PyErr {
        self.err(py, &Error::request(m))
    }

    /// The axis `arg` given as `input`: `(name, start, stop, count)` (linearly spaced, as the
    /// CLI's `NAME=START:STOP:COUNT`) or `(name, [values])`.
    fn axis(&self, py: Python<'_>, arg: &Bound<'_, PyAny>, input: Ref) -> PyResult<Axis> {
        if let Ok((name, start, stop, count)) = arg.extract::<(String, f64, f64, i64)>() {
            if count < 1 {
                return Err(self.request(
                    py,
                    msg![input, format!(": count `{count}` must be an integer ≥ 1")],
                ));
            }
            // the count bounded before the values are made
            return Linspace::new(name, start, stop, count as u64)
                .axis(input)
                .map_err(|e| self.err(py, &e));
        }
        match arg.extract::<(String, Vec<f64>)>() {
            Ok((name, values)) => Ok(Axis::new(name, values)),
            Err(_) => Err(self.request(
                py,
                msg![
                    input,
                    format!(
                        ": expected (name, start, stop, count) or (name, values), got {}",
                        arg.repr().map(|r| r.to_string()).unwrap_or_default()
                    )
                ],
            )),
        }
    }

    /// The interval `given` (`(name, start, stop)`), else the ends of the axis the model
    /// declares (`default`; `input` and `what` name them in the error). The caller checks it
    /// against the model's parameters.
    fn interval(
        &self,
        py: Python<'_>,
        given: Option<(String, f64, f64)>,
        default: Option<squeal_runtime::AxisDefault>,
        input: Ref,
        what: &str,
    ) -> PyResult<ParamRange> {
        let range = match (given, default) {
            (Some((name, start, stop)), _) => ParamRange::new(name, start, stop),
            (None, Some(d)) => ParamRange::new(d.name, d.start, d.stop),
            (None, None) => {
                return Err(self.request(
                    py,
                    msg![
                        input,
                        format!(
                            ": model `{}` declares no default {what}; give it as (name, start, \
                             stop)",
                            self.inner.model()
                        )
                    ],
                ))
            }
        };
        Ok(range)
    }

    /// `value` of the keyword argument `name`, else `default` (the library's); `Err` naming
    /// the argument unless it is from `lo` to `hi`.
    fn bounded<T: PartialOrd + Copy + std::fmt::Display>(
        &self,
        py: Python<'_>,
        name: &str,
        value: Option<T>,
        default: T,
        (lo, hi): (T, T),
    ) -> PyResult<T> {
        let v = value.unwrap_or(default);
        if v < lo || v > hi {
            return Err(errors::raise(
                py,
                "RequestError",
                format!("{name} `{v}`: expected an integer from {lo} to {hi}"),
            ));
        }
        Ok(v)
    }

    /// The simulation request of [`PyStudy::simulate`]'s arguments, checked; without `dt` the
    /// library's automatic step ([`squeal_analysis::Study::choose_step`], as the command line's).
    #[allow(clippy::too_many_arguments)]
    fn sim_request(
        &self,
        py: Python<'_>,
        t_end: f64,
        dt: Option<f64>,
        method: &str,
        rtol: f64,
        atol: f64,
        mode_amplitude: Option<f64>,
        perturb: Option<(String, f64)>,
        initial_state: Option<Vec<(String, f64)>>,
        outputs: Option<Vec<String>>,
        every: Option<u64>,
        fit_window: Option<(f64, f64)>,
    ) -> PyResult<SimRequest> {
        let mut req = SimRequest::new(t_end, dt.unwrap_or(squeal_analysis::simulate::DEFAULT_DT));
        req.method = method
            .parse::<Method>()
            .map_err(|e| self.err(py, &e))?
            .with_tolerances(rtol, atol);
        let starts = [
            mode_amplitude.is_some(),
            perturb.is_some(),
            initial_state.is_some(),
        ];
        if starts.iter().filter(|s| **s).count() > 1 {
            return Err(self.request(
                py,
                msg![
                    "give at most one of ",
                    Ref::ModeAmplitude,
                    ", ",
                    Ref::Perturb,
                    " and initial_state"
                ],
            ));
        }
        if let Some(a) = mode_amplitude {
            req.start = Start::ModeAmplitude(a);
        }
        if let Some((name, size)) = perturb {
            req.start = Start::Perturb { name, size };
        }
        if let Some(values) = initial_state {
            req.start = Start::FromState {
                origin: "initial_state".into(),
                values,
            };
        }
        req.outputs = outputs;
        req.every = every;
        req.fit_window = fit_window;
        if dt.is_none() {
            let r = py.detach(|| self.inner.choose_step(&mut req));
            r.map_err(|e| self.err(py, &e))?;
        }
        req.check().map_err(|e| self.err(py, &e))?;
        Ok(req)
    }
}

/// Collects a time history in memory (at most [`MAX_HISTORY_VALUES`] values).
#[derive(Default)]
struct Collect {
    columns: usize,
    t: Vec<f64>,
    values: Vec<f64>,
}

impl RowSink for Collect {
    fn begin(&mut self, columns: &[(String, String)]) -> squeal_analysis::Result<()> {
        self.columns = columns.len();
        Ok(())
    }
    fn row(&mut self, t: f64, values: &[f64]) -> squeal_analysis::Result<()> {
        if (self.t.len() + 1) * (self.columns + 1) > MAX_HISTORY_VALUES {
            return Err(Error::Output(msg![
                format!(
                    "the time history would hold more than {MAX_HISTORY_VALUES} values in memory \
                     (at t = {t} s); write fewer rows ("
                ),
                Ref::Every,
                ") or fewer columns (",
                Ref::Output,
                ")"
            ]));
        }
        self.t.push(t);
        self.values.extend_from_slice(values);
        Ok(())
    }
    fn finish(&mut self) -> squeal_analysis::Result<()> {
        Ok(())
    }
}

fn json_text(v: &Value) -> String {
    serde_json::to_string(v).expect("JSON values serialize")
}

fn constraint_name(c: Constraint) -> &'static str {
    match c {
        Constraint::Finite => "finite",
        Constraint::Positive => "positive",
        Constraint::NonNegative => "nonnegative",
    }
}

fn kind_name(k: DofKind) -> &'static str {
    match k {
        DofKind::Translation => "translation",
        DofKind::Rotation => "rotation",
        DofKind::FirstOrder => "first_order",
    }
}

/// The count of a map: `"primary"`, `"reduced"` (the CLI's) or `"full"`.
fn count(py: Python<'_>, s: &str) -> PyResult<Count> {
    match s {
        "primary" => Ok(Count::PrimaryOnly),
        "reduced" => Ok(Count::Reduced),
        "full" => Ok(Count::Full),
        c => Err(errors::raise(
            py,
            "RequestError",
            format!("count `{c}`: expected \"reduced\", \"primary\" or \"full\""),
        )),
    }
}

#[pymethods]
impl PyStudy {
    /// Model `model` with its embedded defaults, then the parameter file `params_file`, then
    /// the overrides `params` (`(name, value)` pairs, applied in order).
    #[new]
    #[pyo3(signature = (model, params, params_file=None))]
    fn new(
        py: Python<'_>,
        model: &str,
        params: Vec<(String, Bound<'_, PyAny>)>,
        params_file: Option<PathBuf>,
    ) -> PyResult<Self> {
        let params = if MODELS.iter().any(|(n, _)| *n == model) {
            overrides(py, params)?
        } else {
            Vec::new()
        };
        match squeal_registry::open(model, params_file.as_deref(), &params) {
            Some(Ok(inner)) => Ok(PyStudy { inner }),
            Some(Err(e)) => Err(errors::to_py(py, &e, model)),
            None => {
                let names: Vec<&str> = MODELS.iter().map(|(n, _)| *n).collect();
                Err(errors::raise(
                    py,
                    "InputError",
                    format!(
                        "model `{}`: no such model{} (available: {})",
                        squeal_input::echo(model),
                        did_you_mean(model, &names).unwrap_or_default(),
                        names.join(", ")
                    ),
                ))
            }
        }
    }

    /// The model's name.
    #[getter]
    fn model(&self) -> &'static str {
        self.inner.model()
    }

    /// The model's one-line description.
    #[getter]
    fn doc(&self) -> &'static str {
        self.inner.doc()
    }

    /// Every parameter: `(name, unit, doc, default, constraint, value)`, in declaration order.
    fn params(
        &self,
    ) -> Vec<(
        &'static str,
        &'static str,
        &'static str,
        f64,
        &'static str,
        f64,
    )> {
        self.inner
            .param_info()
            .iter()
            .zip(self.inner.parameter_values())
            .map(|(i, (_, v))| {
                (
                    i.name,
                    i.unit,
                    i.doc,
                    i.default,
                    constraint_name(i.constraint),
                    v,
                )
            })
            .collect()
    }

    /// The same model with the overrides `params` applied on top of this one's parameters.
    fn with_params(
        &self,
        py: Python<'_>,
        params: Vec<(String, Bound<'_, PyAny>)>,
    ) -> PyResult<Self> {
        let params = overrides(py, params)?;
        match self.inner.assign(&params) {
            Ok(inner) => Ok(PyStudy { inner }),
            Err(e) => Err(self.err(py, &e)),
        }
    }

    /// The DOFs and first-order states: `(name, unit, kind, doc)` in state order.
    fn dofs(&self) -> Vec<(&'static str, &'static str, &'static str, &'static str)> {
        self.inner
            .dofs()
            .iter()
            .map(|d| (d.name, d.unit, kind_name(d.kind), d.doc))
            .collect()
    }

    /// The model's named outputs: `(name, unit, doc)`.
    fn outputs(&self) -> Vec<(&'static str, &'static str, &'static str)> {
        self.inner
            .output_info()
            .iter()
            .map(|o| (o.name, o.unit, o.doc))
            .collect()
    }

    /// The map axes the model declares, `((x name, x values), (y name, y values))`, or `None`.
    fn default_map_axes(&self) -> Option<(NamedValues, NamedValues)> {
        self.inner
            .default_map_axes()
            .map(|[x, y]| ((x.name, x.values), (y.name, y.values)))
    }

    /// The sweep axis the model declares, `(name, values)`, or `None`.
    fn default_sweep_axis(&self) -> Option<NamedValues> {
        self.inner.default_sweep_axis().map(|a| (a.name, a.values))
    }

    /// The time-history columns written when none are asked for.
    fn default_columns(&self) -> Vec<String> {
        self.inner.default_columns()
    }

    /// Every name a time-history column may have.
    fn valid_columns(&self) -> Vec<String> {
        self.inner.valid_columns()
    }

    /// Name and unit of the signal a time history analyses.
    fn signal(&self, py: Python<'_>) -> PyResult<(String, String)> {
        self.inner.signal().map_err(|e| self.err(py, &e))
    }

    /// All operating points (JSON list), the primary first.
    fn operating_points(&self, py: Python<'_>) -> PyResult<String> {
        let r = py.detach(|| self.inner.operating_points());
        let points = r.map_err(|e| self.err(py, &e))?;
        Ok(convert::operating_points(&points))
    }

    /// The modes at the primary operating point, then at the further ones (JSON list).
    fn modes(&self, py: Python<'_>) -> PyResult<String> {
        let r = py.detach(|| self.inner.modes());
        let sets = r.map_err(|e| self.err(py, &e))?;
        Ok(convert::mode_sets(&sets))
    }

    /// Eigenvalue sensitivities of the primary operating point's modes, as `squeal
    /// sensitivity`: the `modes` least stable ones (default: every unstable mode, else the least
    /// stable one), as JSON ([`convert::sensitivities`]).
    #[pyo3(signature = (modes))]
    fn sensitivities(&self, py: Python<'_>, modes: Option<usize>) -> PyResult<String> {
        let selection = match modes {
            None => ModeSelection::default(),
            Some(0) => {
                return Err(errors::raise(
                    py,
                    "RequestError",
                    "modes `0`: expected a number of modes ≥ 1".to_string(),
                ))
            }
            Some(k) => ModeSelection::LeastStable(k),
        };
        let r = py.detach(|| self.inner.sensitivities(selection));
        let s = r.map_err(|e| self.err(py, &e))?;
        Ok(convert::sensitivities(&s))
    }

    /// Monte Carlo squeal propensity over the scatter file `scatter`, as `squeal montecarlo`:
    /// the study as JSON, the per-sample rows included (the library's serde shape).
    #[pyo3(signature = (scatter, samples, seed, sampler, threads, progress))]
    #[allow(clippy::too_many_arguments)]
    fn montecarlo(
        &self,
        py: Python<'_>,
        scatter: std::path::PathBuf,
        samples: u64,
        seed: u64,
        sampler: &str,
        threads: Option<usize>,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<String> {
        let Some(sampler) = Sampler::from_word(sampler) else {
            return Err(errors::raise(
                py,
                "RequestError",
                format!("sampler {sampler:?}: expected \"random\" or \"sobol\""),
            ));
        };
        let mut req = MonteCarloRequest::new(samples, seed);
        req.sampler = sampler;
        let pool = run::pool(py, threads)?;
        let mc = run::run(py, progress.as_ref(), pool.as_ref(), |p| {
            self.inner.montecarlo_file(&scatter, &req, p)
        })
        .map_err(|s| self.stop(py, s))?;
        Ok(json_text(&serde_json::to_value(&mc).map_err(|e| {
            errors::raise(
                py,
                "AnalysisError",
                format!("cannot serialise the study: {e}"),
            )
        })?))
    }

    /// Stability map over `x × y`: `(meta JSON, arrays)`.
    #[pyo3(signature = (x, y, count, threads, progress))]
    fn map<'py>(
        &self,
        py: Python<'py>,
        x: &Bound<'py, PyAny>,
        y: &Bound<'py, PyAny>,
        count: &str,
        threads: Option<usize>,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<(String, Named<'py>)> {
        let (x, y) = (self.axis(py, x, Ref::X)?, self.axis(py, y, Ref::Y)?);
        let count = crate::count(py, count)?;
        let pool = run::pool(py, threads)?;
        let map = run::run(py, progress.as_ref(), pool.as_ref(), |p| {
            self.inner.map(&x, &y, count, p)
        })
        .map_err(|s| self.stop(py, s))?;
        let a = Arrays::new(py);
        a.f64("x_values", map.x.values.iter().copied())?;
        a.f64("y_values", map.y.values.iter().copied())?;
        let labels = convert::summaries(&a, &map.summaries())?;
        let meta = json!({
            "x": map.x.name,
            "y": map.y.name,
            "counts": map.counts(),
            "family_labels": labels,
        });
        Ok((json_text(&meta), a.dict))
    }

    /// One-parameter sweep over `param`: `(meta JSON, arrays)`.
    #[pyo3(signature = (param, progress))]
    fn sweep<'py>(
        &self,
        py: Python<'py>,
        param: &Bound<'py, PyAny>,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<(String, Named<'py>)> {
        let axis = self.axis(py, param, Ref::Param)?;
        let sweep = run::run(py, progress.as_ref(), None, |p| self.inner.sweep(&axis, p))
            .map_err(|s| self.stop(py, s))?;
        let a = Arrays::new(py);
        a.f64("values", sweep.param.values.iter().copied())?;
        let summaries: Vec<_> = sweep.points.iter().map(|g| g.summary()).collect();
        let mut labels = convert::summaries(&a, &summaries)?;
        convert::grid_points(&a, &sweep.points, &mut labels)?;
        let meta = json!({
            "param": sweep.param.name,
            "counts": sweep.counts(),
            "family_labels": labels,
        });
        Ok((json_text(&meta), a.dict))
    }

    /// One time history: `(meta JSON, arrays)`.
    #[pyo3(signature = (t_end, dt, method, rtol, atol, mode_amplitude, perturb, initial_state, outputs, every, fit_window, progress))]
    #[allow(clippy::too_many_arguments)]
    fn simulate<'py>(
        &self,
        py: Python<'py>,
        t_end: f64,
        dt: Option<f64>,
        method: &str,
        rtol: f64,
        atol: f64,
        mode_amplitude: Option<f64>,
        perturb: Option<(String, f64)>,
        initial_state: Option<Vec<(String, f64)>>,
        outputs: Option<Vec<String>>,
        every: Option<u64>,
        fit_window: Option<(f64, f64)>,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<(String, Named<'py>)> {
        let req = self.sim_request(
            py,
            t_end,
            dt,
            method,
            rtol,
            atol,
            mode_amplitude,
            perturb,
            initial_state,
            outputs,
            every,
            fit_window,
        )?;
        let (sim, rows) = run::run(py, progress.as_ref(), None, |p| {
            let mut rows = Collect::default();
            let sim = self.inner.simulate(&req, &mut rows, p)?;
            Ok((sim, rows))
        })
        .map_err(|s| self.stop(py, s))?;
        let model = self.inner.model();
        let summary = serde_json::to_value(&sim.summary).expect("summaries serialize");
        let meta = json!({
            "columns": sim.columns,
            "summary": summary,
            "dt": sim.dt,
            "signal": [sim.spectrum.signal, sim.spectrum.unit],
            "method": sim.method,
            "start": sim.start,
            "initial_state": sim.initial_state,
            "warnings": sim.warnings.iter().map(|w| errors::render(w, model)).collect::<Vec<_>>(),
        });
        let a = Arrays::new(py);
        a.f64("t", rows.t)?;
        a.f64("values", rows.values)?;
        a.f64("spectrum_freq_hz", sim.spectrum.freq_hz)?;
        a.f64("spectrum_amplitude", sim.spectrum.amplitude)?;
        Ok((json_text(&meta), a.dict))
    }

    /// One time history (summary only) per value of `param`: JSON list of members.
    #[pyo3(signature = (param, t_end, dt, method, rtol, atol, mode_amplitude, perturb, initial_state, fit_window, threads, progress))]
    #[allow(clippy::too_many_arguments)]
    fn ensemble(
        &self,
        py: Python<'_>,
        param: &Bound<'_, PyAny>,
        t_end: f64,
        dt: Option<f64>,
        method: &str,
        rtol: f64,
        atol: f64,
        mode_amplitude: Option<f64>,
        perturb: Option<(String, f64)>,
        initial_state: Option<Vec<(String, f64)>>,
        fit_window: Option<(f64, f64)>,
        threads: Option<usize>,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<String> {
        let axis = self.axis(py, param, Ref::Ensemble)?;
        let req = self.sim_request(
            py,
            t_end,
            dt,
            method,
            rtol,
            atol,
            mode_amplitude,
            perturb,
            initial_state,
            None,
            None,
            fit_window,
        )?;
        let pool = run::pool(py, threads)?;
        let ens = run::run(py, progress.as_ref(), pool.as_ref(), |p| {
            self.inner.ensemble(&req, &axis, p)
        })
        .map_err(|s| self.stop(py, s))?;
        let j = serde_json::to_value(&ens).expect("ensembles serialize");
        Ok(json_text(&j))
    }
    /// The branch of operating points along `param` (`(name, start, stop)`, default: the ends
    /// of the declared sweep), as `squeal continue`: `(meta JSON, arrays)`; the meta's `body` is
    /// continuation.json's keys after the stamp.
    #[pyo3(signature = (param, output, max_points, resolution, progress))]
    fn continuation<'py>(
        &self,
        py: Python<'py>,
        param: Option<(String, f64, f64)>,
        output: Option<String>,
        max_points: Option<usize>,
        resolution: Option<usize>,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<(String, Named<'py>)> {
        let declared = self.inner.analysis_info().sweep;
        let range = self.interval(py, param, declared, Ref::Param, "sweep")?;
        self.inner
            .check_range(&range, Ref::Param)
            .map_err(|e| self.err(py, &e))?;
        let d = ContinuationOptions::default();
        let opts = ContinuationOptions {
            max_steps: self.bounded(
                py,
                "max_points",
                max_points,
                d.max_steps,
                (1, squeal_analysis::branch::MAX_STEPS),
            )?,
            resolution: self.bounded(
                py,
                "resolution",
                resolution,
                d.resolution,
                (1, squeal_analysis::branch::MAX_RESOLUTION),
            )?,
        };
        let (branch, (qname, qunit, qvalues)) = run::run(py, progress.as_ref(), None, |p| {
            // a misspelt quantity is refused before the work
            if let Some(q) = &output {
                self.inner.check_columns(std::slice::from_ref(q))?;
            }
            let branch = self.inner.continuation(&range, &opts, p)?;
            let quantity = self.inner.branch_quantity(&branch, output.as_deref())?;
            Ok((branch, quantity))
        })
        .map_err(|s| match s {
            Stop::Analysis(e) => {
                errors::to_py_renamed(py, &e, self.inner.model(), &[(Ref::Output, "output")])
            }
            Stop::Python(e) => e,
        })?;
        let unit = self.inner.unit_of(&range.name);
        let a = Arrays::new(py);
        convert::branch_points(&a, &branch, &qvalues)?;
        let meta = json!({
            "body": convert::continuation_body(&branch, &unit, (&qname, &qunit)),
            "unknowns": branch.unknowns,
            "max_points": opts.max_steps,
            "resolution": opts.resolution,
        });
        Ok((json_text(&meta), a.dict))
    }

    /// The stability boundary in the box `x × y` (each `(name, start, stop)`, default: the
    /// ends of the declared map axes), as `squeal boundary`: `(meta JSON, arrays)`; the meta's
    /// `body` is boundary.json's keys after the stamp.
    #[pyo3(signature = (x, y, max_points, resolution, edge_resolution, progress))]
    #[allow(clippy::too_many_arguments)]
    fn boundary<'py>(
        &self,
        py: Python<'py>,
        x: Option<(String, f64, f64)>,
        y: Option<(String, f64, f64)>,
        max_points: Option<usize>,
        resolution: Option<usize>,
        edge_resolution: Option<usize>,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<(String, Named<'py>)> {
        let declared = self.inner.analysis_info().map;
        let x = self.interval(py, x, declared.map(|a| a[0]), Ref::X, "map axes")?;
        let y = self.interval(py, y, declared.map(|a| a[1]), Ref::Y, "map axes")?;
        self.inner.check_box(&x, &y).map_err(|e| self.err(py, &e))?;
        let d = BoundaryOptions::default();
        let res = (1, squeal_analysis::branch::MAX_RESOLUTION);
        let opts = BoundaryOptions {
            max_points: self.bounded(
                py,
                "max_points",
                max_points,
                d.max_points,
                (1, squeal_analysis::boundary::MAX_POINTS),
            )?,
            curve_resolution: self.bounded(
                py,
                "resolution",
                resolution,
                d.curve_resolution,
                res,
            )?,
            edge_resolution: self.bounded(
                py,
                "edge_resolution",
                edge_resolution,
                d.edge_resolution,
                res,
            )?,
        };
        let b = run::run(py, progress.as_ref(), None, |p| {
            self.inner.boundary(&x, &y, &opts, p)
        })
        .map_err(|s| self.stop(py, s))?;
        let units = (self.inner.unit_of(&x.name), self.inner.unit_of(&y.name));
        let a = Arrays::new(py);
        let onset = convert::boundary_points(&a, &b)?;
        let meta = json!({
            "body": convert::boundary_body(&b, (&units.0, &units.1)),
            "onset": onset,
            "max_points": opts.max_points,
            "resolution": opts.curve_resolution,
            "edge_resolution": opts.edge_resolution,
        });
        Ok((json_text(&meta), a.dict))
    }

    /// The limit-cycle branch along `param` (`(name, start, stop)`, default: the declared
    /// sweep's range), as `squeal cycles`: its meta JSON, whose `body` is cycles.json's keys
    /// after the stamp.
    #[pyo3(signature = (param, start_from, hopf, at, amplitude, t_end, dt, segments, steps_per_period, max_steps_per_period, max_points, progress))]
    #[allow(clippy::too_many_arguments)]
    fn cycles(
        &self,
        py: Python<'_>,
        param: Option<(String, f64, f64)>,
        start_from: &str,
        hopf: usize,
        at: Option<f64>,
        amplitude: Option<f64>,
        t_end: Option<f64>,
        dt: Option<f64>,
        segments: Option<usize>,
        steps_per_period: Option<u64>,
        max_steps_per_period: Option<u64>,
        max_points: Option<usize>,
        progress: Option<Py<PyAny>>,
    ) -> PyResult<String> {
        let declared = self.inner.analysis_info().sweep;
        let range = self.interval(py, param, declared, Ref::Param, "sweep")?;
        let mut req = CycleRequest::new(&range.name, range.start, range.stop);
        req.segments = segments.unwrap_or(req.segments);
        req.min_steps_per_period = steps_per_period.unwrap_or(req.min_steps_per_period);
        req.max_steps_per_period = max_steps_per_period.unwrap_or(req.max_steps_per_period);
        req.max_points = max_points.unwrap_or(req.max_points);
        self.inner
            .check_cycles(&req)
            .map_err(|e| self.err(py, &e))?;
        let simulation = match start_from {
            "hopf" => false,
            "simulation" => true,
            s => {
                return Err(self.request(
                    py,
                    msg![
                        Ref::CycleStart,
                        format!(" `{s}`: expected \"hopf\" or \"simulation\"")
                    ],
                ))
            }
        };
        let bad = |m: String| errors::raise(py, "RequestError", m);
        let amplitude = amplitude.unwrap_or(if simulation {
            DEFAULT_SIMULATION_AMPLITUDE
        } else {
            DEFAULT_HOPF_AMPLITUDE
        });
        if !(amplitude.is_finite() && amplitude > 0.0) {
            return Err(bad(format!(
                "amplitude `{amplitude}`: expected an amplitude > 0 (in or rad)"
            )));
        }
        let sim = if simulation {
            let (Some(at), Some(t_end), Some(dt)) = (at, t_end, dt) else {
                return Err(bad(
                    "start_from=\"simulation\" needs at (the parameter value of the time history), \
                     t_end and dt (its duration and RK4 step, s)"
                        .into(),
                ));
            };
            let mut sim = SimRequest::new(t_end, dt);
            sim.start = Start::ModeAmplitude(amplitude);
            sim.check().map_err(|e| self.err(py, &e))?;
            Some((at, sim))
        } else {
            if let Some(name) = [("at", at), ("t_end", t_end), ("dt", dt)]
                .iter()
                .find_map(|(n, v)| v.map(|_| *n))
            {
                return Err(bad(format!(
                    "{name}: a setting of start_from=\"simulation\"'s time history; start_from=\"hopf\" \
                     starts at a Hopf point"
                )));
            }
            None
        };
        let name = range.name.clone();
        let model = self.inner.model();
        let (branch, hopf_point) = run::run(py, progress.as_ref(), None, |p| {
            let (start, h): (CycleStart, Option<HopfPoint>) = match &sim {
                Some((at, sim)) => {
                    let here = self.inner.with(&[(req.param.clone(), *at)])?;
                    let o = here.orbit_from_simulation(*at, sim, p)?;
                    (CycleStart::Orbit(o), None)
                }
                None => {
                    let branch =
                        self.inner
                            .continuation(&range, &ContinuationOptions::default(), p)?;
                    let hopfs: Vec<HopfPoint> = branch.hopf_points().cloned().collect();
                    if hopfs.is_empty() {
                        return Err(Error::analysis(format!(
                            "{model}: the operating points over {name} = {}..{} have no Hopf \
                             point (their branch: {}), so no cycle is born in the range; \
                             start_from=\"simulation\" with at=VALUE starts from a time history's \
                             limit cycle",
                            number_text(range.start),
                            number_text(range.stop),
                            branch.end.message
                        )));
                    }
                    if hopf == 0 || hopf > hopfs.len() {
                        let at: Vec<String> =
                            hopfs.iter().map(|h| number_text(h.value())).collect();
                        return Err(Error::request(format!(
                            "hopf `{hopf}`: the range has {} Hopf point(s), at {name} = {}",
                            hopfs.len(),
                            at.join(", ")
                        )));
                    }
                    let h = hopfs[hopf - 1].clone();
                    (
                        CycleStart::Hopf {
                            point: h.clone(),
                            amplitude,
                        },
                        Some(h),
                    )
                }
            };
            let branch = self.inner.cycles(&start, &req, p)?;
            Ok((branch, h))
        })
        .map_err(|s| self.stop(py, s))?;
        let unit = self.inner.unit_of(&range.name);
        let meta = json!({
            "body": convert::cycles_body(&branch, &unit, hopf_point.as_ref()),
            "request": {
                "start": start_from,
                "hopf": (!simulation).then_some(hopf),
                "at": at,
                "amplitude": amplitude,
                "t_end": t_end,
                "dt": dt,
                "segments": req.segments,
                "steps_per_period": req.min_steps_per_period,
                "max_steps_per_period": req.max_steps_per_period,
                "max_points": req.max_points,
            },
        });
        Ok(json_text(&meta))
    }
}

/// Every model: `(name, one-line description)`.
#[pyfunction]
fn models() -> Vec<(&'static str, &'static str)> {
    MODELS.to_vec()
}

/// The stability map of `study.map(x, y, count, threads)` computed `repeat` times in Rust
/// alone (no Python objects, no progress callback, no conversion of the result): the seconds
/// each took. The baseline of `python/bench/map_bench.py`.
#[pyfunction]
fn _bench_map(
    py: Python<'_>,
    study: &Bound<'_, PyStudy>,
    x: &Bound<'_, PyAny>,
    y: &Bound<'_, PyAny>,
    count: &str,
    threads: usize,
    repeat: usize,
) -> PyResult<Vec<f64>> {
    let study = study.get();
    let (x, y) = (study.axis(py, x, Ref::X)?, study.axis(py, y, Ref::Y)?);
    let count = crate::count(py, count)?;
    let pool = run::pool(py, Some(threads))?.expect("a pool of `threads`");
    let r = py.detach(|| {
        (0..repeat)
            .map(|_| {
                let t0 = Instant::now();
                let m = pool.install(|| study.inner.map(&x, &y, count, &Silent))?;
                let dt = t0.elapsed().as_secs_f64();
                std::hint::black_box(m.points.len());
                Ok(dt)
            })
            .collect::<squeal_analysis::Result<Vec<f64>>>()
    });
    r.map_err(|e| study.err(py, &e))
}

#[pymodule]
fn _squeal(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyStudy>()?;
    m.add_function(wrap_pyfunction!(models, m)?)?;
    m.add_function(wrap_pyfunction!(_bench_map, m)?)?;
    m.add("DEFAULT_MODEL", squeal_registry::DEFAULT_MODEL)?;
    m.add(
        "DEFAULT_MODE_AMPLITUDE",
        squeal_analysis::simulate::DEFAULT_MODE_AMPLITUDE,
    )?;
    m.add("MAX_GRID_POINTS", MAX_GRID_POINTS)?;
    m.add("MAX_HISTORY_VALUES", MAX_HISTORY_VALUES)?;
    m.add("VERSION", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
