//! "Did you mean …?" for names that are not found: the closest known names by edit distance
//! (the runtime's [`squeal_runtime::params::edit_distance`], case-insensitive).

use squeal_runtime::params::edit_distance;

/// `"; did you mean `a`?"` or `"; did you mean one of `a`, `b`?"` for the (at most three)
/// candidates within an edit distance of max(2, len/3) of `name`, closest first; `None` if there
/// is none.
pub fn did_you_mean(name: &str, candidates: &[&str]) -> Option<String> {
    let mut scored: Vec<(usize, &str)> = candidates
        .iter()
        .map(|c| (edit_distance(name, c), *c))
        .filter(|(d, c)| *d <= 2.max(c.len() / 3))
        .collect();
    scored.sort();
    let best: Vec<String> = scored
        .iter()
        .take(3)
        .map(|(_, c)| format!("`{c}`"))
        .collect();
    match best.len() {
        0 => None,
        1 => Some(format!("; did you mean {}?", best[0])),
        _ => Some(format!("; did you mean one of {}?", best.join(", "))),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn closest_names_first() {
        let names = ["P_net", "mu_brk", "K3", "K2"];
        assert_eq!(
            did_you_mean("p_net", &names).as_deref(),
            Some("; did you mean `P_net`?")
        );
        assert_eq!(
            did_you_mean("mu_brake", &names).as_deref(),
            Some("; did you mean `mu_brk`?")
        );
        assert_eq!(
            did_you_mean("K4", &names).as_deref(),
            Some("; did you mean one of `K2`, `K3`?")
        );
        assert_eq!(did_you_mean("zzzzzz", &names), None);
    }
}
