//! "Did you mean …?" for names that are not found: the closest known names by the one rule of
//! `squeal_input::suggest` (edit distance, ASCII case ignored).

/// `"; did you mean `a`?"` or `"; did you mean one of `a`, `b`?"` for the (at most three)
/// candidates near `name` (`squeal_input::suggest`), closest first; `None` if there is none.
pub fn did_you_mean(name: &str, candidates: &[&str]) -> Option<String> {
    squeal_input::suggest::did_you_mean(name, candidates.iter().copied())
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
            did_you_mean("K4", &names).as_deref(),
            Some("; did you mean one of `K2`, `K3`?")
        );
        assert_eq!(did_you_mean("zzzzzz", &names), None);
    }
}
