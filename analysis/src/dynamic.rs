//! [`Study`] behind a trait object, for front ends that choose the model at run time and cannot
//! be generic (a Python class): [`AnyStudy`] is implemented for every `Study<M>`, and the model
//! registry's visitor (`squeal_models::with_model`) boxes the one named.
//!
//! Every method forwards to the generic one; the results are the same types.

use squeal_runtime::{AnalysisInfo, DofInfo, Model, OutputInfo, ParamInfo, ParamSet};

use crate::simulate::columns::{default_columns, signal, valid_columns};
use crate::{
    Assignment, Axis, Count, Ensemble, Map, ModeSet, OperatingPoint, Progress, Result, RowSink,
    SimRequest, Simulation, Study, Sweep,
};

/// A study of a model chosen at run time (see the module docs).
pub trait AnyStudy: Send + Sync {
    /// The model's name (`Model::NAME`).
    fn model(&self) -> &'static str;
    /// Its parameters: names, units, docs, defaults, constraints.
    fn param_info(&self) -> &'static [ParamInfo];
    /// Its DOFs and first-order states.
    fn dofs(&self) -> &'static [DofInfo];
    /// Its named outputs.
    fn output_info(&self) -> &'static [OutputInfo];
    /// What it declares for the analyses (default axes, signal, columns, pair, hints).
    fn analysis_info(&self) -> &'static AnalysisInfo;
    /// Every parameter with its value, in declaration order.
    fn parameter_values(&self) -> Vec<(&'static str, f64)>;
    /// The same model with the overrides `(name, value)` applied.
    fn with(&self, sets: &[(String, f64)]) -> Result<Box<dyn AnyStudy>>;
    /// The same model with the assignments applied ([`Study::assign`]).
    fn assign(&self, sets: &[Assignment]) -> Result<Box<dyn AnyStudy>>;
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
    /// [`Study::operating_points`].
    fn operating_points(&self) -> Result<Vec<OperatingPoint>>;
    /// [`Study::modes`].
    fn modes(&self) -> Result<Vec<ModeSet>>;
    /// [`Study::map_counting`].
    fn map(&self, x: &Axis, y: &Axis, count: Count, progress: &dyn Progress) -> Result<Map>;
    /// [`Study::sweep`].
    fn sweep(&self, param: &Axis, progress: &dyn Progress) -> Result<Sweep>;
    /// [`Study::choose_step`].
    fn choose_step(&self, req: &mut SimRequest) -> Result<()>;
    /// [`Study::simulate`].
    fn simulate(
        &self,
        req: &SimRequest,
        sink: &mut dyn RowSink,
        progress: &dyn Progress,
    ) -> Result<Simulation>;
    /// [`Study::ensemble`].
    fn ensemble(&self, req: &SimRequest, over: &Axis, progress: &dyn Progress) -> Result<Ensemble>;
}

impl<M: Model> AnyStudy for Study<M> {
    fn model(&self) -> &'static str {
        M::NAME
    }
    fn param_info(&self) -> &'static [ParamInfo] {
        M::Params::info()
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
    fn parameter_values(&self) -> Vec<(&'static str, f64)> {
        Study::parameter_values(self)
    }
    fn with(&self, sets: &[(String, f64)]) -> Result<Box<dyn AnyStudy>> {
        Ok(Box::new(Study::with(self, sets)?))
    }
    fn assign(&self, sets: &[Assignment]) -> Result<Box<dyn AnyStudy>> {
        Ok(Box::new(Study::assign(self, sets)?))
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
    fn operating_points(&self) -> Result<Vec<OperatingPoint>> {
        Study::operating_points(self)
    }
    fn modes(&self) -> Result<Vec<ModeSet>> {
        Study::modes(self)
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
}
