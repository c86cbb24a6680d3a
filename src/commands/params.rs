//! `squeal params [MODEL]`: the model's parameters, or its default parameter file.

use std::io::Write;

use squeal_analysis::AnyStudy;

use crate::cli::ParamsArgs;
use crate::commands::write_out;
use crate::error::CliError;
use crate::render::params::{params_json, params_table, params_toml};
use crate::stamp::json_text;

/// `squeal params` for `model` (the positional MODEL or `--model`, resolved by `main`).
pub fn run(model: &dyn AnyStudy, args: &ParamsArgs, out: &mut dyn Write) -> Result<(), CliError> {
    write_out(out, &listing(model, args))
}

/// What `squeal params` prints for `model`.
fn listing(model: &dyn AnyStudy, args: &ParamsArgs) -> String {
    let (name, info) = (model.model(), model.param_info());
    if args.toml {
        // the model's defaults file, or, for a model without one, its text's defaults as one
        return toml_listing(name, model.default_toml(), info, &model.instances());
    }
    if args.json {
        json_text(&params_json(name, info))
    } else {
        params_table(name, info)
    }
}

/// `squeal params --toml` of model `name`: its defaults file `default_toml`, or for a model
/// without one its parameters' defaults as one ([`params_toml`]).
pub(crate) fn toml_listing(
    name: &str,
    default_toml: Option<&str>,
    info: &[squeal_runtime::ParamInfo],
    instances: &[&str],
) -> String {
    match default_toml {
        Some(text) => text.to_string(),
        None => params_toml(name, info, instances),
    }
}
