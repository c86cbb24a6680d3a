//! "Did you mean": the rule of `squeal_input::suggest` (one edit-distance rule for every name
//! squeal looks up), over the compiler's names.

/// Whether `a` is within the "did you mean" edit distance of `b`.
pub fn near(a: &str, b: &str) -> bool {
    squeal_input::suggest::near(a, b)
}

/// The candidate nearest to `name` within the "did you mean" distance (ties in name order).
pub fn closest<'b>(name: &str, candidates: impl Iterator<Item = &'b String>) -> Option<&'b String> {
    let candidates: Vec<&'b String> = candidates.collect();
    let best = squeal_input::suggest::closest(name, candidates.iter().map(|c| c.as_str()))?;
    candidates.into_iter().find(|c| c.as_str() == best)
}
