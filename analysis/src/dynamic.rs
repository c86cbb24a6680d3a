//! [`Study`] behind a trait object, for front ends that choose the model at run time and are
//! not generic over it (the command line's `--model NAME`, the Python class): [`AnyStudy`] is
//! implemented for every `Study<M>`, and the model registry (the `squeal-registry` crate, the
//! one place that names every model type) boxes the one named. A front end holding a
//! `Box<dyn AnyStudy>` compiles none of the analyses itself: they are instantiated once per
//! model, where the registry coerces its `Study<M>` to the trait object.
//!
//! Every method forwards to the generic one; the results are the same types. Besides the
//! analyses the trait carries what a front end needs to know about the model (its sizes,
//! parameters, declarations) and the checks of a request against the model's parameters that
//! the generic API takes as a type parameter.

use std::path::Path;

use squeal_runtime::{AnalysisInfo, DofInfo, Model, OutputInfo, ParamInfo, ParamSet};

use crate::cycles::{CycleBranch, CycleRequest, CycleStart, OrbitStart};
use crate::simulate::columns::{default_columns, parse_columns, signal, valid_columns};
use crate::{
    Assignment, Axis, Boundary, BoundaryOptions, Branch, ContinuationOptions, Count, Ensemble, Map,
    ModeSelection, ModeSet, MonteCarlo, MonteCarloRequest, OperatingPoint, ParamRange, Progress,
    Ref, Result, RowSink, Sensitivities, SimRequest, Simulation, Start, Study, Sweep,
};

/// A quantity along a branch of operating points: `(name, unit, value per branch point)`
/// ([`Study::branch_quantity`]).
pub type Quantity = (String, String, Vec<f64>);

/// A study of a model chosen at run time (see the module docs).
pub trait AnyStudy: Send + Sync {
    // ---- The model: what it declares, independent of the parameter values ----

    /// The model's name (`Model::NAME`).
    fn model(&self) -> &'static str;
    /// Its one-line description (`Model::DOC`).
    fn doc(&self) -> &'static str;
    /// Number of DOFs (`Model::N2`).
    fn n2(&self) -> usize;
    /// Number of first-order states (`Model::N1`).
    fn n1(&self) -> usize;
    /// Length of the state vector, `2 N2 + N1` (`Model::N_STATE`).
    fn n_state(&self) -> usize;
    /// Its parameters: names, units, docs, defaults, constraints.
    fn param_info(&self) -> &'static [ParamInfo];
    /// The instance prefixes of a composite model's parameters (`["fore", "aft"]`), empty for
    /// a plain model (`squeal_input::params::instance_prefixes`).
    fn instances(&self) -> Vec<&'static str>;
    /// The unit of parameter `name`, a per-instance parameter also by its plain name (`d_e`
    /// for `fore.d_e`); empty if there is no such parameter.
    fn unit_of(&self, name: &str) -> String;
    /// The model's embedded defaults file (`Model::default_toml`), `None` for a model without
    /// one.
    fn default_toml(&self) -> Option<&'static str>;
    /// Its DOFs and first-order states.
    fn dofs(&self) -> &'static [DofInfo];
    /// Its named outputs.
    fn output_info(&self) -> &'static [OutputInfo];
    /// What it declares for the analyses (default axes, signal, columns, pair, hints).
    fn analysis_info(&self) -> &'static AnalysisInfo;
    /// [`Study::default_map_axes`].
    fn default_map_axes(&self) -> Option<[Axis; 2]>;
    /// [`Study::default_sweep_axis`].
    fn default_sweep_axis(&self) -> Option<Axis>;
    /// The time-history columns recorded when none are asked for ([`default_columns`]).
    fn default_columns(&self) -> Vec<String>;
    /// Every name a time-history column may have ([`valid_columns`]).
    fn valid_columns(&self) -> Vec<String>;
    /// Name and unit of the signal a time history analyses ([`signal`]).
    fn signal(&self) -> Result<(String, String)>;

    // ---- Checks of a request against the model's parameters, before any work ----

    /// [`Axis::check`]: the axis given as `input` is valid for the model's parameters.
    fn check_axis(&self, axis: &Axis, input: Ref) -> Result<()>;
    /// [`crate::axis::check_against`]: no axis sets a parameter the assignments `sets` set.
    fn check_against(&self, axes: &[(Ref, &Axis)], sets: &[Assignment]) -> Result<()>;
    /// [`ParamRange::check`]: the range given as `input` names a parameter that can be
    /// continued.
    fn check_range(&self, range: &ParamRange, input: Ref) -> Result<()>;
    /// [`crate::boundary::check_box`]: the box of a stability boundary.
    fn check_box(&self, x: &ParamRange, y: &ParamRange) -> Result<()>;
    /// [`CycleRequest::check_for`]: the request of a limit-cycle branch.
    fn check_cycles(&self, req: &CycleRequest) -> Result<()>;
    /// [`parse_columns`]: every name is a time-history column of the model.
    fn check_columns(&self, names: &[String]) -> Result<()>;

    // ---- The parameter set ----

    /// Every parameter with its value, in declaration order.
    fn parameter_values(&self) -> Vec<(&'static str, f64)>;
    /// The same model with the overrides `(name, value)` applied ([`Study::with`]).
    fn with(&self, sets: &[(String, f64)]) -> Result<Box<dyn AnyStudy>>;
    /// The same model with the assignments applied ([`Study::assign`]).
    fn assign(&self, sets: &[Assignment]) -> Result<Box<dyn AnyStudy>>;
    /// Whether the model has contact patches: `Model::min_contact_compression` at the nominal
    /// initial state of these parameters is not `None`.
    fn has_contacts(&self) -> bool;

    // ---- The analyses ----

    /// [`Study::operating_points`].
    fn operating_points(&self) -> Result<Vec<OperatingPoint>>;
    /// [`Study::modes`].
    fn modes(&self) -> Result<Vec<ModeSet>>;
    /// [`Study::sensitivities`].
    fn sensitivities(&self, modes: ModeSelection) -> Result<Sensitivities>;
    /// [`Study::map_counting`].
    fn map(&self, x: &Axis, y: &Axis, count: Count, progress: &dyn Progress) -> Result<Map>;
    /// [`Study::sweep`].
    fn sweep(&self, param: &Axis, progress: &dyn Progress) -> Result<Sweep>;
    /// [`Study::choose_step`].
    fn choose_step(&self, req: &mut SimRequest) -> Result<()>;
    /// [`crate::simulate::stable_rk4_step`] at these parameters: a stable fixed RK4 step at
    /// most `dt_max` for a run from `start`, with the spectral radius it follows from.
    fn stable_rk4_step(&self, start: &Start, dt_max: f64) -> Option<(f64, f64)>;
    /// [`Study::simulate`].
    fn simulate(
        &self,
        req: &SimRequest,
        sink: &mut dyn RowSink,
        progress: &dyn Progress,
    ) -> Result<Simulation>;
    /// [`Study::ensemble`].
    fn ensemble(&self, req: &SimRequest, over: &Axis, progress: &dyn Progress) -> Result<Ensemble>;
    /// [`Study::continuation`].
    fn continuation(
        &self,
        range: &ParamRange,
        opts: &ContinuationOptions,
        progress: &dyn Progress,
    ) -> Result<Branch>;
    /// [`Study::branch_quantity`]: the quantity `name` (the model's signal when `None`) along
    /// `branch`.
    fn branch_quantity(&self, branch: &Branch, name: Option<&str>) -> Result<Quantity>;
    /// [`Study::boundary`].
    fn boundary(
        &self,
        x: &ParamRange,
        y: &ParamRange,
        opts: &BoundaryOptions,
        progress: &dyn Progress,
    ) -> Result<Boundary>;
    /// The settled limit cycle of the time history `sim` at these parameters, reported at the
    /// branch parameter's value `at` ([`crate::cycles::orbit_from_simulation`]).
    fn orbit_from_simulation(
        &self,
        at: f64,
        sim: &SimRequest,
        progress: &dyn Progress,
    ) -> Result<OrbitStart>;
    /// [`Study::cycles`].
    fn cycles(
        &self,
        start: &CycleStart,
        req: &CycleRequest,
        progress: &dyn Progress,
    ) -> Result<CycleBranch>;
    /// [`Study::montecarlo_file`]: the Monte Carlo study over the scatter file `path`.
    fn montecarlo_file(
        &self,
        path: &Path,
        req: &MonteCarloRequest,
        progress: &dyn Progress,
    ) -> Result<MonteCarlo>;
}

impl<M: Model> AnyStudy for Study<M> {
    fn model(&self) -> &'static str {
        M::NAME
    }
    fn doc(&self) -> &'static str {
        M::DOC
    }
    fn n2(&self) -> usize {
        M::N2
    }
    fn n1(&self) -> usize {
        M::N1
    }
    fn n_state(&self) -> usize {
        M::N_STATE
    }
    fn param_info(&self) -> &'static [ParamInfo] {
        M::Params::info()
    }
    fn instances(&self) -> Vec<&'static str> {
        squeal_input::params::instance_prefixes::<M::Params>()
    }
    fn unit_of(&self, name: &str) -> String {
        let info = M::Params::info();
        info.iter()
            .find(|i| i.name == name)
            .or_else(|| {
                info.iter()
                    .find(|i| i.name.split_once('.').is_some_and(|(_, n)| n == name))
            })
            .map_or(String::new(), |i| i.unit.to_string())
    }
    fn default_toml(&self) -> Option<&'static str> {
        M::default_toml()
    }
    fn dofs(&self) -> &'static [DofInfo] {
        M::dofs()
    }
    fn output_info(&self) -> &'static [OutputInfo] {
        M::output_info()
    }
    fn analysis_info(&self) -> &'static AnalysisInfo {
        M::analysis()
    }
    fn default_map_axes(&self) -> Option<[Axis; 2]> {
        Study::<M>::default_map_axes()
    }
    fn default_sweep_axis(&self) -> Option<Axis> {
        Study::<M>::default_sweep_axis()
    }
    fn default_columns(&self) -> Vec<String> {
        default_columns::<M>()
    }
    fn valid_columns(&self) -> Vec<String> {
        valid_columns::<M>()
    }
    fn signal(&self) -> Result<(String, String)> {
        signal::<M>().map(|(_, name, unit)| (name, unit))
    }

    fn check_axis(&self, axis: &Axis, input: Ref) -> Result<()> {
        axis.check::<M::Params>(input)
    }
    fn check_against(&self, axes: &[(Ref, &Axis)], sets: &[Assignment]) -> Result<()> {
        crate::axis::check_against::<M::Params>(axes, sets)
    }
    fn check_range(&self, range: &ParamRange, input: Ref) -> Result<()> {
        range.check::<M::Params>(input)
    }
    fn check_box(&self, x: &ParamRange, y: &ParamRange) -> Result<()> {
        crate::boundary::check_box::<M::Params>(x, y)
    }
    fn check_cycles(&self, req: &CycleRequest) -> Result<()> {
        req.check_for::<M::Params>()
    }
    fn check_columns(&self, names: &[String]) -> Result<()> {
        parse_columns::<M>(names).map(|_| ())
    }

    fn parameter_values(&self) -> Vec<(&'static str, f64)> {
        Study::parameter_values(self)
    }
    fn with(&self, sets: &[(String, f64)]) -> Result<Box<dyn AnyStudy>> {
        Ok(Box::new(Study::with(self, sets)?))
    }
    fn assign(&self, sets: &[Assignment]) -> Result<Box<dyn AnyStudy>> {
        Ok(Box::new(Study::assign(self, sets)?))
    }
    fn has_contacts(&self) -> bool {
        let mut s = vec![0.0; M::N_STATE];
        M::initial_state(self.params(), &mut s);
        M::min_contact_compression(self.params(), &s).is_some()
    }

    fn operating_points(&self) -> Result<Vec<OperatingPoint>> {
        Study::operating_points(self)
    }
    fn modes(&self) -> Result<Vec<ModeSet>> {
        Study::modes(self)
    }
    fn sensitivities(&self, modes: ModeSelection) -> Result<Sensitivities> {
        Study::sensitivities(self, modes)
    }
    fn map(&self, x: &Axis, y: &Axis, count: Count, progress: &dyn Progress) -> Result<Map> {
        Study::map_counting(self, x, y, count, progress)
    }
    fn sweep(&self, param: &Axis, progress: &dyn Progress) -> Result<Sweep> {
        Study::sweep(self, param, progress)
    }
    fn choose_step(&self, req: &mut SimRequest) -> Result<()> {
        Study::choose_step(self, req)
    }
    fn stable_rk4_step(&self, start: &Start, dt_max: f64) -> Option<(f64, f64)> {
        crate::simulate::stable_rk4_step::<M>(self.params(), start, dt_max)
    }
    fn simulate(
        &self,
        req: &SimRequest,
        sink: &mut dyn RowSink,
        progress: &dyn Progress,
    ) -> Result<Simulation> {
        Study::simulate(self, req, sink, progress)
    }
    fn ensemble(&self, req: &SimRequest, over: &Axis, progress: &dyn Progress) -> Result<Ensemble> {
        Study::ensemble(self, req, over, progress)
    }
    fn continuation(
        &self,
        range: &ParamRange,
        opts: &ContinuationOptions,
        progress: &dyn Progress,
    ) -> Result<Branch> {
        Study::continuation(self, range, opts, progress)
    }
    fn branch_quantity(&self, branch: &Branch, name: Option<&str>) -> Result<Quantity> {
        Study::branch_quantity(self, branch, name)
    }
    fn boundary(
        &self,
        x: &ParamRange,
        y: &ParamRange,
        opts: &BoundaryOptions,
        progress: &dyn Progress,
    ) -> Result<Boundary> {
        Study::boundary(self, x, y, opts, progress)
    }
    fn orbit_from_simulation(
        &self,
        at: f64,
        sim: &SimRequest,
        progress: &dyn Progress,
    ) -> Result<OrbitStart> {
        crate::cycles::orbit_from_simulation::<M>(self.params(), at, sim, progress)
    }
    fn cycles(
        &self,
        start: &CycleStart,
        req: &CycleRequest,
        progress: &dyn Progress,
    ) -> Result<CycleBranch> {
        Study::cycles(self, start, req, progress)
    }
    fn montecarlo_file(
        &self,
        path: &Path,
        req: &MonteCarloRequest,
        progress: &dyn Progress,
    ) -> Result<MonteCarlo> {
        Study::montecarlo_file(self, path, req, progress)
    }
}
