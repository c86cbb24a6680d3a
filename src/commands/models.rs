//! `squeal models`: every model of the registry.

use std::io::Write;

use squeal_registry::MODELS;

use crate::commands::{model, write_out};
use crate::error::CliError;
use crate::render::models::{models_table, ModelSummary};

/// The listing of every model (each opened with its embedded defaults, as `--model NAME`).
pub fn summaries() -> Result<Vec<ModelSummary>, CliError> {
    MODELS
        .iter()
        .map(|(name, _)| {
            let m = model(name)?;
            Ok(ModelSummary {
                name: m.model(),
                doc: m.doc(),
                n2: m.n2(),
                n1: m.n1(),
            })
        })
        .collect()
}

/// `squeal models`.
pub fn run(out: &mut dyn Write) -> Result<(), CliError> {
    write_out(out, &models_table(&summaries()?))
}
