//! `squeal models`: every model of the registry.

use std::io::Write;

use squeal_models::{with_model, ModelVisitor, MODELS};
use squeal_runtime::Model;

use crate::commands::write_out;
use crate::error::CliError;
use crate::render::models::{models_table, ModelSummary};

struct Summary;

impl ModelVisitor for Summary {
    type Output = ModelSummary;
    fn visit<M: Model>(self) -> ModelSummary {
        ModelSummary {
            name: M::NAME,
            doc: M::DOC,
            n2: M::N2,
            n1: M::N1,
        }
    }
}

/// The listing of every model.
pub fn summaries() -> Vec<ModelSummary> {
    MODELS
        .iter()
        .filter_map(|(name, _)| with_model(name, Summary))
        .collect()
}

/// `squeal models`.
pub fn run(out: &mut dyn Write) -> Result<(), CliError> {
    write_out(out, &models_table(&summaries()))
}
