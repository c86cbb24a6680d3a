//! `squeal` binary: connects the models and the numerical runtime to the command-line library.
//!
//! Everything user-facing lives in the `squeal` library (`src/lib.rs`); this file supplies the
//! [`Catalog`] of compiled models (the `squeal-models` registry) and turns the result into an
//! exit code (0 success, 1 analysis/output failure, 2 usage/input error).

use std::marker::PhantomData;
use std::path::Path;

use squeal::commands::{Analysis, Catalog, ModelSummary};
use squeal::progress::Progress;
use squeal::report::{GridPoint, ModesResult, OperatingPoint, Simulation};
use squeal::spec::{Assignment, RangeSpec};
use squeal::CliError;
use squeal_models::{with_model, ModelVisitor, MODELS};
use squeal_runtime::{Model, ParamInfo, ParamSet};

/// The models of `squeal-models`.
struct RuntimeCatalog;

struct Dims;
impl ModelVisitor for Dims {
    type Output = (usize, usize);
    fn visit<M: Model>(self) -> (usize, usize) {
        (M::N2, M::N1)
    }
}

struct Info;
impl ModelVisitor for Info {
    type Output = (&'static [ParamInfo], Option<&'static str>);
    fn visit<M: Model>(self) -> Self::Output {
        (M::Params::info(), M::default_toml())
    }
}

struct Open<'a> {
    file: Option<&'a Path>,
    sets: &'a [Assignment],
}
impl ModelVisitor for Open<'_> {
    type Output = Result<Box<dyn Analysis>, CliError>;
    fn visit<M: Model>(self) -> Self::Output {
        let origin = squeal::params::embedded_origin(M::NAME);
        let params = squeal::params::resolve_with_defaults::<M::Params>(
            M::default_toml().map(|t| (t, origin.as_str())),
            self.file,
            self.sets,
        )?;
        Ok(Box::new(RuntimeAnalysis::<M> {
            params,
            _model: PhantomData,
        }))
    }
}

fn unknown(model: &str) -> CliError {
    CliError::input(format!("--model `{model}`: no such model"))
}

impl Catalog for RuntimeCatalog {
    fn models(&self) -> Vec<ModelSummary> {
        MODELS
            .iter()
            .filter_map(|(name, doc)| {
                with_model(name, Dims).map(|(n2, n1)| ModelSummary {
                    name: name.to_string(),
                    doc: doc.to_string(),
                    n2,
                    n1,
                })
            })
            .collect()
    }
    fn param_info(&self, model: &str) -> &'static [ParamInfo] {
        with_model(model, Info).map_or(&[], |i| i.0)
    }
    fn default_toml(&self, model: &str) -> Option<&'static str> {
        with_model(model, Info).and_then(|i| i.1)
    }
    fn open(
        &self,
        model: &str,
        params_file: Option<&Path>,
        sets: &[Assignment],
    ) -> Result<Box<dyn Analysis>, CliError> {
        with_model(
            model,
            Open {
                file: params_file,
                sets,
            },
        )
        .unwrap_or_else(|| Err(unknown(model)))
    }
}

/// The analyses of model `M` with a resolved parameter set.
///
/// Integration point: the stability analyses come from `squeal::stability` (operating points,
/// modal analysis, maps and sweeps on the runtime, with continuation), the time integration from
/// `squeal::simulation`; both return the plain `squeal::report` types.
struct RuntimeAnalysis<M: Model> {
    params: M::Params,
    _model: PhantomData<M>,
}

impl<M: Model> Analysis for RuntimeAnalysis<M> {
    fn parameters(&self) -> Vec<(&'static str, f64)> {
        squeal::params::values(&self.params)
    }
    fn operating_points(&self) -> Result<Vec<OperatingPoint>, CliError> {
        squeal::stability::operating_points::<M>(&self.params)
    }
    fn map(
        &self,
        x: &RangeSpec,
        y: &RangeSpec,
        progress: &Progress,
    ) -> Result<Vec<GridPoint>, CliError> {
        squeal::stability::map::<M>(
            &self.params,
            x,
            y,
            squeal::stability::Count::Reduced,
            progress,
        )
    }
    fn sweep(&self, param: &RangeSpec, progress: &Progress) -> Result<Vec<GridPoint>, CliError> {
        squeal::stability::sweep::<M>(&self.params, param, progress)
    }
    fn map_method(&self) -> Option<String> {
        Some(squeal::stability::MAP_METHOD.to_string())
    }
    fn modes(&self) -> Result<Vec<ModesResult>, CliError> {
        squeal::stability::modes::<M>(&self.params)
    }
    fn simulate(
        &self,
        req: &squeal::simulation::SimRequest,
        sink: &mut dyn squeal::simulation::RowSink,
        progress: &Progress,
    ) -> Result<Simulation, CliError> {
        squeal::simulation::run::<M>(&self.params, req, sink, progress)
    }
}

fn main() {
    // A panic is a bug, never the user's fault: report it on one line, no backtrace dump.
    std::panic::set_hook(Box::new(|info| {
        eprintln!("error: internal error (please report): {info}");
    }));
    // SIGINT/SIGTERM/SIGHUP remove the partial output of the run before exiting.
    squeal::output::install_signal_cleanup();
    let code = squeal::main_with(std::env::args_os(), &RuntimeCatalog, &mut std::io::stdout());
    std::process::exit(code);
}
