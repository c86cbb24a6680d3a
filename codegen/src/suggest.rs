//! "Did you mean": the edit distance between names and the closest candidate.

/// Levenshtein edit distance.
pub fn distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1];
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != *cb);
            cur.push(sub.min(prev[j + 1] + 1).min(cur[j] + 1));
        }
        prev = cur;
    }
    prev[b.len()]
}

/// Whether `a` is within the "did you mean" edit distance of `b`.
pub fn near(a: &str, b: &str) -> bool {
    distance(a, b) <= 1.max(b.len() / 3)
}

/// The candidate nearest to `name` within the "did you mean" distance.
pub fn closest<'b>(name: &str, candidates: impl Iterator<Item = &'b String>) -> Option<&'b String> {
    candidates
        .map(|c| (distance(name, c), c))
        .filter(|(d, c)| *d <= 1.max(c.len() / 3))
        .min_by_key(|(d, _)| *d)
        .map(|(_, c)| c)
}
