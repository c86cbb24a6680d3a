//! `squeal models`: the compiled models as a table.

/// One row of the listing.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ModelSummary {
    pub name: &'static str,
    pub doc: &'static str,
    /// Number of second-order DOFs.
    pub n2: usize,
    /// Number of first-order states.
    pub n1: usize,
}

/// Name, DOF counts and description per model, aligned.
pub fn models_table(models: &[ModelSummary]) -> String {
    let w = models
        .iter()
        .map(|m| m.name.len())
        .max()
        .unwrap_or(4)
        .max(4);
    let mut s = format!(
        "{:<w$}  {:>5}  {:>5}  description\n",
        "name", "DOFs", "first"
    );
    for m in models {
        s.push_str(&format!(
            "{:<w$}  {:>5}  {:>5}  {}\n",
            m.name, m.n2, m.n1, m.doc
        ));
    }
    if models.is_empty() {
        s.push_str("(no models in this build)\n");
    }
    s
}
