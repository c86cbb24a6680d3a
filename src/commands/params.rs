//! `squeal params [MODEL]`: the model's parameters, or its default parameter file.

use std::io::Write;

use squeal_runtime::{Model, ParamSet};

use crate::cli::ParamsArgs;
use crate::commands::write_out;
use crate::error::CliError;
use crate::render::params::{params_json, params_table};
use crate::stamp::json_text;

/// `squeal params` for model `M` (the positional MODEL or `--model`, resolved by `main`).
pub fn run<M: Model>(args: &ParamsArgs, out: &mut dyn Write) -> Result<(), CliError> {
    if args.toml {
        let text = M::default_toml().ok_or_else(|| {
            CliError::input(format!("model `{}` has no default parameter file", M::NAME))
        })?;
        return write_out(out, text);
    }
    let info = M::Params::info();
    if args.json {
        write_out(out, &json_text(&params_json(M::NAME, info)))
    } else {
        write_out(out, &params_table(M::NAME, info))
    }
}
