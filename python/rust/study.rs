//! Opening a study of a model chosen by name at run time: the registry's visitor
//! (`squeal_models::with_model`) resolves the parameters of the model it finds and boxes its
//! [`Study`] as a [`Analyses`] (a [`squeal_analysis::AnyStudy`] with the analyses that trait
//! does not carry), so that one Python class serves every model. Parameter values come as
//! Python gives them ([`assignment`]): typed, resolved by the same library call as the CLI's
//! `--params` / `--set` (`Study::resolve_in`), names checked before values.

use std::path::Path;

use squeal_analysis::cycles::orbit_from_simulation;
use squeal_analysis::{
    boundary, msg, AnyStudy, Assignment, Boundary, BoundaryOptions, Branch, Catalog,
    ContinuationOptions, CycleBranch, CycleRequest, CycleStart, OrbitStart, ParamRange, Progress,
    Ref, Result, SimRequest, Study, Value,
};
use squeal_input::echo;
use squeal_models::{instance_catalog, with_model, ModelVisitor};
use squeal_runtime::{Model, ParamSet};

/// Resolves the parameters of the model the registry finds (embedded defaults, then the file,
/// then the assignments, as the CLI's `--params` / `--set`).
struct Open<'a> {
    file: Option<&'a Path>,
    sets: &'a [Assignment],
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

/// The Python parameter `name = value` as an assignment: a number as it is, a string as a
/// named value (`contact_mode = "partial"`) or a number in text, as the CLI's `--set` takes
/// them. Messages quote a number as the CLI does (``params `P_net=1` ``, the keyword argument
/// for the flag) and a string as Python wrote it (``params: `contact_mode` = "partal"``).
pub fn assignment(name: String, value: Value) -> Assignment {
    match value {
        Value::Number(x) => Assignment::number(name, x),
        Value::Named(text) => {
            let cite = msg![
                Ref::Set,
                format!(": `{}` = {:?}", echo(&name), echo(&text).as_ref())
            ];
            Assignment::named(name, text).cited(cite)
        }
    }
}

/// The study of model `name`; `None` if the registry has no such model.
pub fn open(
    name: &str,
    file: Option<&Path>,
    sets: &[Assignment],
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
    /// [`Study::assign`], keeping these analyses.
    fn with_sets(&self, sets: &[Assignment]) -> Result<Box<dyn Analyses>>;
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
    fn with_sets(&self, sets: &[Assignment]) -> Result<Box<dyn Analyses>> {
        Ok(Box::new(Study::assign(self, sets)?))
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
