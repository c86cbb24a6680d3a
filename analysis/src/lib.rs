//! The analyses of squeal as a library, generic over any model the DSL compiles
//! ([`squeal_runtime::Model`]): operating points (paper Eq. 35), eigenvalues and modes of the
//! linearization (Eqs. 39–42) with mode families, stability maps and one-parameter sweeps
//! (Fig. 4), time histories of the nonlinear equations (Sec. IV.C) and ensembles of them, and
//! limit-cycle branches of those equations with their stability ([`cycles`]).
//!
//! A [`Study`] is a model with a resolved parameter set; every analysis is one method call that
//! returns plain result types (serde-serializable). What the analyses need to know about a model
//! beyond its equations — the default map axes, the signal a time history analyses, the default
//! time-history columns, the two instances whose mode families to classify, what it means when
//! there is no operating point — comes from the model text's `analysis { ... }` block
//! ([`squeal_runtime::AnalysisInfo`]). Long analyses report progress to, and can be cancelled by,
//! a [`Progress`] callback; errors are one [`Error`] enum whose messages name the inputs
//! symbolically ([`Ref`]) so that every front end cites them its own way. A front end that picks
//! the model at run time and cannot be generic holds a `Box<dyn` [`AnyStudy`]`>`.
//!
//! # Example
//!
//! A small stability map of the single-wheel model over its declared axes and a short time
//! history at one point:
//!
//! ```
//! use squeal_analysis::{Axis, NullSink, SimRequest, Silent, Start, Study};
//! use squeal_models::SingleWheel;
//!
//! # fn main() -> squeal_analysis::Result<()> {
//! // The model's embedded defaults, one override (no parameter file).
//! let study = Study::<SingleWheel>::resolve(None, &[("K3".to_string(), 9.0e5)])?;
//!
//! // 4 × 3 map over P_net × mu_brk (the model's declared axes are P_net × mu_brk as well).
//! let x = Axis::linspace("P_net", 100.0, 3000.0, 4);
//! let y = Axis::linspace("mu_brk", 0.1, 0.7, 3);
//! let map = study.map(&x, &y, &Silent)?;
//! let (points, with_operating_point, unstable) = map.counts();
//! assert_eq!((points, with_operating_point), (12, 12));
//! assert!(unstable > 0, "mu_brk = 0.7 at low pressure squeals");
//! let s = map.summaries()[8]; // (P_net = 100, mu_brk = 0.7)
//! assert!(s.unstable && (140.0..=250.0).contains(&s.freq_hz));
//!
//! // 20 ms of RK4 from the operating point plus the most unstable mode shape (1e-3 in or rad).
//! let unstable_point = study.with(&[("mu_brk".to_string(), 0.7), ("P_net".to_string(), 100.0)])?;
//! let mut req = SimRequest::new(0.02, 1e-5);
//! req.start = Start::ModeAmplitude(1e-3);
//! let sim = unstable_point.simulate(&req, &mut NullSink, &Silent)?;
//! assert_eq!(sim.summary.signal, "F_rod"); // the signal single_wheel declares
//! assert_eq!(sim.summary.linearly_unstable, Some(true));
//! assert!(sim.summary.signal_amplitude > 0.0);
//! # Ok(())
//! # }
//! ```

pub mod arclength;
pub mod axis;
pub mod boundary;
pub mod branch;
pub mod cycles;
pub mod dense;
pub mod derivatives;
pub mod diagnosis;
pub mod dynamic;
pub mod error;
pub mod family;
pub mod fold;
pub mod grid_continuation;
pub mod grid_point;
pub mod hopf;
pub mod lyapunov;
pub mod map;
pub mod mode_shape;
pub mod modes;
pub mod montecarlo;
pub mod operating_point;
pub mod params;
pub mod point_report;
pub mod progress;
pub mod sensitivity;
pub mod ser;
pub mod simulate;
pub mod stability;
pub mod state_names;
pub mod suggest;
pub mod sweep;

use std::path::Path;

use squeal_runtime::Model;

pub use axis::{Axis, Linspace, MAX_GRID_POINTS};
pub use boundary::{
    Boundary, BoundaryCurve, BoundaryOptions, Codim2Kind, Codim2Point, CurveEnd, CurvePoint, Edge,
    EdgeCrossing,
};
pub use branch::{
    Branch, BranchEnd, BranchPoint, ContinuationOptions, EndReason, ParamRange, Special,
    SpecialPoint,
};
pub use cycles::{CycleBranch, CycleRequest, CycleStart, OrbitStart};
pub use dynamic::{AnyStudy, Quantity};
pub use error::{Error, Message, Part, Ref, Result};
pub use family::{Family, FamilyInfo, SharedLoad};
pub use fold::FoldPoint;
pub use grid_continuation::Count;
pub use grid_point::{GridPoint, GridSummary, PointSummary};
pub use hopf::{HopfPoint, Onset};
pub use map::{Map, MAP_METHOD};
pub use modes::{Mode, ModeSet};
pub use montecarlo::{MonteCarlo, MonteCarloRequest, Outcome, SampleRow, Sampler, MAX_SAMPLES};
pub use operating_point::OperatingPoint;
pub use params::{Assignment, Catalog, Value};
pub use point_report::PointReport;
pub use progress::{Progress, Silent};
pub use sensitivity::{Lever, ModeSelection, ModeSensitivity, PointShift, Sensitivities};
pub use simulate::{
    Ensemble, EnsembleMember, Method, NullSink, RowSink, SimRequest, SimSummary, Simulation, Start,
    StepChoice, MIN_OSCILLATION_CYCLES,
};
pub use squeal_input::scatter::Scatter;
pub use stability::{Eigen, Growth, Verdict, STABILITY_TOL};
pub use sweep::Sweep;

/// A model `M` with a resolved, validated parameter set: the entry point of every analysis.
#[derive(Debug, Clone)]
pub struct Study<M: Model> {
    params: M::Params,
}

impl<M: Model> Study<M> {
    /// A study of the parameter set `params`, checked against the model's constraints and for
    /// finite parameter-only constants ([`operating_point::check_constants`]).
    pub fn new(params: M::Params) -> Result<Self> {
        params::validate(&params)?;
        operating_point::check_constants::<M>(&params)?;
        Ok(Study { params })
    }

    /// The model's embedded defaults (`Model::default_toml` on top of the model text's).
    pub fn defaults() -> Result<Self> {
        Self::new(params::baseline::<M>()?)
    }

    /// The embedded defaults, then the parameter file `file` if given, then the numeric
    /// overrides `(name, value)` in order (see [`params`]; [`Study::resolve_in`] takes any
    /// [`Assignment`]); checked as [`Study::new`] checks.
    pub fn resolve(file: Option<&Path>, sets: &[(String, f64)]) -> Result<Self> {
        Self::new(params::resolve::<M>(file, sets)?)
    }

    /// The embedded defaults, then the parameter file `file` if given (read with a `catalog` of
    /// every model's instance names, so that a file for another composite model is recognized
    /// as such; the model registry has one), then the assignments in order, then the model's
    /// constraints: the one path of every front end ([`params::resolve_in`]).
    pub fn resolve_in(file: Option<&Path>, sets: &[Assignment], catalog: &Catalog) -> Result<Self> {
        Self::new(params::resolve_in::<M>(file, sets, catalog)?)
    }

    /// This study's parameters with the numeric overrides `(name, value)` applied.
    pub fn with(&self, sets: &[(String, f64)]) -> Result<Self> {
        let mut p = self.params.clone();
        params::apply_overrides(&mut p, sets)?;
        Self::new(p)
    }

    /// This study's parameters with the assignments applied in order.
    pub fn assign(&self, sets: &[Assignment]) -> Result<Self> {
        let mut p = self.params.clone();
        params::apply_assignments(&mut p, sets)?;
        Self::new(p)
    }

    /// The parameter set.
    pub fn params(&self) -> &M::Params {
        &self.params
    }

    /// Every parameter with its value, in declaration order.
    pub fn parameter_values(&self) -> Vec<(&'static str, f64)> {
        params::values(&self.params)
    }

    /// The map axes the model declares (`analysis { map = ...; }`).
    pub fn default_map_axes() -> Option<[Axis; 2]> {
        M::analysis().map.map(|a| a.map(|d| Axis::from_default(&d)))
    }

    /// The sweep axis the model declares (`analysis { sweep = ...; }`).
    pub fn default_sweep_axis() -> Option<Axis> {
        M::analysis().sweep.map(|d| Axis::from_default(&d))
    }

    /// All operating points in the physical range, the primary first
    /// ([`operating_point::primary_index`]), with eigenvalues.
    pub fn operating_points(&self) -> Result<Vec<OperatingPoint>> {
        operating_point::operating_points::<M>(&self.params)
    }

    /// Modes at the primary operating point, then at the further ones.
    pub fn modes(&self) -> Result<Vec<ModeSet>> {
        modes::modes::<M>(&self.params)
    }

    /// Eigenvalue sensitivities of the primary operating point's modes `modes` (by default
    /// every unstable mode, else the least stable one) in every differentiable parameter,
    /// including the operating point's own shift ([`sensitivity`]).
    pub fn sensitivities(&self, modes: ModeSelection) -> Result<Sensitivities> {
        sensitivity::sensitivities::<M>(&self.params, modes)
    }

    /// Stability map over `x × y` counting further operating points by the rate scan
    /// ([`Count::Reduced`]).
    pub fn map(&self, x: &Axis, y: &Axis, progress: &dyn Progress) -> Result<Map> {
        self.map_counting(x, y, Count::Reduced, progress)
    }

    /// Stability map over `x × y`, each point computing as much as `count` says.
    pub fn map_counting(
        &self,
        x: &Axis,
        y: &Axis,
        count: Count,
        progress: &dyn Progress,
    ) -> Result<Map> {
        map::map::<M>(&self.params, x, y, count, progress)
    }

    /// One-parameter sweep over `param`.
    pub fn sweep(&self, param: &Axis, progress: &dyn Progress) -> Result<Sweep> {
        sweep::sweep::<M>(&self.params, param, progress)
    }

    /// Give `req` the time step of a caller without one of its own
    /// ([`simulate::choose_step`], the rule of every front end): `req.dt` and `req.auto_step`
    /// are set, the rest of `req` is as the run will use it. Errors are those of
    /// [`SimRequest::check`].
    pub fn choose_step(&self, req: &mut SimRequest) -> Result<()> {
        if req.t_end.is_finite() && req.t_end > 0.0 {
            req.dt = simulate::DEFAULT_DT.min(req.t_end);
        }
        req.check()?;
        let c = simulate::choose_step::<M>(&self.params, req);
        req.dt = c.dt;
        req.auto_step = Some(c);
        req.check()
    }

    /// The branch of operating points from the primary one at `range.start` to `range.stop`,
    /// with its folds and Hopf points ([`branch`]).
    pub fn continuation(
        &self,
        range: &ParamRange,
        opts: &ContinuationOptions,
        progress: &dyn Progress,
    ) -> Result<Branch> {
        branch::continuation::<M>(&self.params, range, opts, progress)
    }

    /// The quantity `name` (an output, DOF or state; the model's signal when `None`) along a
    /// branch of this study: `(name, unit, values)` ([`branch::branch_quantity`]).
    pub fn branch_quantity(
        &self,
        branch: &Branch,
        name: Option<&str>,
    ) -> Result<(String, String, Vec<f64>)> {
        branch::branch_quantity::<M>(&self.params, branch, name)
    }

    /// The stability boundary in the box `x × y` traced directly: the Hopf curves from the
    /// crossings of its edges, with l₁, frequency and codimension-2 points ([`boundary`]).
    pub fn boundary(
        &self,
        x: &ParamRange,
        y: &ParamRange,
        opts: &BoundaryOptions,
        progress: &dyn Progress,
    ) -> Result<Boundary> {
        boundary::boundary::<M>(&self.params, x, y, opts, progress)
    }

    /// One time history, its rows streamed into `sink`.
    pub fn simulate(
        &self,
        req: &SimRequest,
        sink: &mut dyn RowSink,
        progress: &dyn Progress,
    ) -> Result<Simulation> {
        simulate::simulate::<M>(&self.params, req, sink, progress, true)
    }

    /// The limit-cycle branch from `start` over `req`'s parameter range ([`cycles`]).
    pub fn cycles(
        &self,
        start: &CycleStart,
        req: &CycleRequest,
        progress: &dyn Progress,
    ) -> Result<CycleBranch> {
        cycles::branch::<M>(&self.params, start, req, progress)
    }

    /// The scatter file `path` read for this study's parameters (their values are the default
    /// means and medians); errors name the file, the line and the parameter
    /// ([`squeal_input::scatter`], docs/montecarlo.md).
    pub fn load_scatter(&self, path: &Path) -> Result<Scatter> {
        montecarlo::load_scatter(&self.params, path)
    }

    /// The scatter text `text` (from `origin`, named in messages) read for this study.
    pub fn scatter_from_text(&self, text: &str, origin: &str) -> Result<Scatter> {
        montecarlo::scatter_from_text(&self.params, text, origin)
    }

    /// Monte Carlo squeal propensity over the scatter `scatter` ([`montecarlo`]).
    pub fn montecarlo(
        &self,
        scatter: &Scatter,
        req: &MonteCarloRequest,
        progress: &dyn Progress,
    ) -> Result<MonteCarlo> {
        montecarlo::montecarlo::<M>(&self.params, scatter, req, progress)
    }

    /// [`Study::montecarlo`] over the scatter file `path` (the one call of a front end).
    pub fn montecarlo_file(
        &self,
        path: &Path,
        req: &MonteCarloRequest,
        progress: &dyn Progress,
    ) -> Result<MonteCarlo> {
        self.montecarlo(&self.load_scatter(path)?, req, progress)
    }

    /// One time history (summary only) per value of `over`.
    pub fn ensemble(
        &self,
        req: &SimRequest,
        over: &Axis,
        progress: &dyn Progress,
    ) -> Result<Ensemble> {
        simulate::ensemble::<M>(&self.params, req, over, progress)
    }
}
