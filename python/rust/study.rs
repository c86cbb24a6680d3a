//! Opening a study of a model chosen by name at run time: the registry's visitor
//! (`squeal_models::with_model`) resolves the parameters of the model it finds and boxes its
//! [`Study`] as a [`Analyses`] (a [`squeal_analysis::AnyStudy`] with the analyses that trait
//! does not carry), so that one Python class serves every model.

use std::path::Path;

use squeal_analysis::cycles::orbit_from_simulation;
use squeal_analysis::{
    boundary, AnyStudy, Boundary, BoundaryOptions, Branch, ContinuationOptions, CycleBranch,
    CycleRequest, CycleStart, OrbitStart, ParamRange, Progress, Ref, Result, SimRequest, Study,
};
use squeal_models::{instance_catalog, with_model, ModelVisitor};
use squeal_runtime::params::{resolve_named_set, Catalog};
use squeal_runtime::{Model, ParamSet};

/// Resolves the parameters of the model the registry finds (embedded defaults, then the file,
/// then the overrides, as the CLI's `--params` / `--set`).
struct Open<'a> {
    file: Option<&'a Path>,
    sets: &'a [(String, f64)],
}

impl ModelVisitor for Open<'_> {
    type Output = Result<Box<dyn Analyses>>;
    fn visit<M: Model>(self) -> Self::Output {
        let catalog = instance_catalog();
        let catalog = Catalog { models: &catalog };
        Ok(Box::new(Study::<M>::resolve_in(
            self.file, self.sets, &catalog,
        )?))
    }
}

/// `name = value` as a number: a number as it is, a string through the parameter's named values
/// (`contact_mode = "partial"`), as the CLI's `--set name=value` takes it. `None` if the registry
/// has no model `model`; `Err` with a one-line message naming the parameter.
pub fn override_value(model: &str, name: &str, value: &str) -> Option<Result<f64, String>> {
    struct Named<'a>(&'a str, &'a str);
    impl ModelVisitor for Named<'_> {
        type Output = Result<f64, String>;
        fn visit<M: Model>(self) -> Self::Output {
            let Named(name, value) = self;
            let shown = format!("params: `{name}` = {value:?}");
            let resolved =
                resolve_named_set::<M::Params>(&format!("{name}={value}")).map_err(|e| {
                    // the runtime names the flag; here the argument is `params`
                    let e = e.to_string();
                    match e.split_once(": ") {
                        Some((_, why)) => format!("{shown}: {why}"),
                        None => format!("{shown}: {e}"),
                    }
                })?;
            let number = resolved.split_once('=').map_or(value, |(_, v)| v);
            number
                .trim()
                .parse::<f64>()
                .map_err(|_| format!("{shown}: expected a number"))
        }
    }
    with_model(model, Named(name, value))
}

/// The study of model `name`; `None` if the registry has no such model.
pub fn open(
    name: &str,
    file: Option<&Path>,
    sets: &[(String, f64)],
) -> Option<Result<Box<dyn Analyses>>> {
    with_model(name, Open { file, sets })
}

/// A quantity along a branch: `(name, unit, value per branch point)`
/// ([`Study::branch_quantity`]).
pub type Quantity = (String, String, Vec<f64>);

/// The analyses of a study that [`AnyStudy`] does not carry: the continuation of operating
/// points, the traced stability boundary and limit-cycle branches, with the checks that need
/// the model's parameter set. Implemented for every [`Study`], held by the Python class as a
/// `Box<dyn Analyses>`.
pub trait Analyses: AnyStudy {
    /// [`Study::with`], keeping these analyses.
    fn with_sets(&self, sets: &[(String, f64)]) -> Result<Box<dyn Analyses>>;
    /// The unit of parameter `name` (the plain name of a per-instance parameter included);
    /// empty if there is none.
    fn unit_of(&self, name: &str) -> String;
    /// [`ParamRange::check`] against the model's parameters, the range given as `input`.
    fn check_range(&self, range: &ParamRange, input: Ref) -> Result<()>;
    /// [`Study::continuation`] and [`Study::branch_quantity`] of `quantity` along it.
    fn continuation(
        &self,
        range: &ParamRange,
        opts: &ContinuationOptions,
        quantity: Option<&str>,
        progress: &dyn Progress,
    ) -> Result<(Branch, Quantity)>;
    /// [`boundary::check_box`] against the model's parameters.
    fn check_box(&self, x: &ParamRange, y: &ParamRange) -> Result<()>;
    /// [`Study::boundary`].
    fn boundary(
        &self,
        x: &ParamRange,
        y: &ParamRange,
        opts: &BoundaryOptions,
        progress: &dyn Progress,
    ) -> Result<Boundary>;
    /// [`CycleRequest::check_for`] against the model's parameters.
    fn check_cycles(&self, req: &CycleRequest) -> Result<()>;
    /// The settled limit cycle of the time history `sim` at `req.param = at`
    /// ([`orbit_from_simulation`]).
    fn orbit_from_simulation(
        &self,
        req: &CycleRequest,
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
}

impl<M: Model> Analyses for Study<M> {
    fn with_sets(&self, sets: &[(String, f64)]) -> Result<Box<dyn Analyses>> {
        Ok(Box::new(Study::with(self, sets)?))
    }

    fn unit_of(&self, name: &str) -> String {
        let info = <M::Params as ParamSet>::info();
        info.iter()
            .find(|i| i.name == name)
            .or_else(|| {
                info.iter()
                    .find(|i| i.name.split_once('.').is_some_and(|(_, n)| n == name))
            })
            .map_or(String::new(), |i| i.unit.to_string())
    }

    fn check_range(&self, range: &ParamRange, input: Ref) -> Result<()> {
        range.check::<M::Params>(input)
    }

    fn continuation(
        &self,
        range: &ParamRange,
        opts: &ContinuationOptions,
        quantity: Option<&str>,
        progress: &dyn Progress,
    ) -> Result<(Branch, Quantity)> {
        // a misspelt quantity is refused before the work
        if let Some(q) = quantity {
            squeal_analysis::simulate::columns::parse_columns::<M>(&[q.to_string()])?;
        }
        let branch = Study::continuation(self, range, opts, progress)?;
        let q = self.branch_quantity(&branch, quantity)?;
        Ok((branch, q))
    }

    fn check_box(&self, x: &ParamRange, y: &ParamRange) -> Result<()> {
        boundary::check_box::<M::Params>(x, y)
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

    fn check_cycles(&self, req: &CycleRequest) -> Result<()> {
        req.check_for::<M::Params>()
    }

    fn orbit_from_simulation(
        &self,
        req: &CycleRequest,
        at: f64,
        sim: &SimRequest,
        progress: &dyn Progress,
    ) -> Result<OrbitStart> {
        let here = self.with(&[(req.param.clone(), at)])?;
        orbit_from_simulation::<M>(here.params(), at, sim, progress)
    }

    fn cycles(
        &self,
        start: &CycleStart,
        req: &CycleRequest,
        progress: &dyn Progress,
    ) -> Result<CycleBranch> {
        Study::cycles(self, start, req, progress)
    }
}
