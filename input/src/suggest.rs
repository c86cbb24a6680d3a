//! "Did you mean …?" for names that are not found, by one rule everywhere (parameter files,
//! tables, `--set`, axes, models, outputs, the model compiler's names): a candidate is suggested
//! when its edit distance from the name ([`edit_distance`]: insertions, deletions,
//! substitutions and swaps of neighbours, ASCII case ignored) is at most max(1, ⌊len/3⌋) of the
//! candidate's length, and less than the longer of the two lengths (one letter is not "meant" by
//! any other one letter). The closest come first, ties in name order.

use crate::echo::echo;

/// Edit distance with adjacent transpositions (optimal string alignment: an insertion, a
/// deletion, a substitution or a swap of two neighbours is one edit, so `F_rdo` is one edit from
/// `F_rod`), ASCII case ignored (`p_net` is 0 from `P_net`).
pub fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.to_ascii_lowercase().chars().collect();
    let b: Vec<char> = b.to_ascii_lowercase().chars().collect();
    // rows i - 2, i - 1 and i of the table
    let mut older: Vec<usize> = vec![0; b.len() + 1];
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    let mut cur = vec![0; b.len() + 1];
    for i in 0..a.len() {
        cur[0] = i + 1;
        for j in 0..b.len() {
            let sub = prev[j] + usize::from(a[i] != b[j]);
            let mut d = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
            if i > 0 && j > 0 && a[i] == b[j - 1] && a[i - 1] == b[j] {
                d = d.min(older[j - 1] + 1);
            }
            cur[j + 1] = d;
        }
        std::mem::swap(&mut older, &mut prev);
        std::mem::swap(&mut prev, &mut cur);
    }
    prev[b.len()]
}

/// Whether `candidate` is close enough to `name` to be suggested for it (the rule of the module
/// docs).
pub fn near(name: &str, candidate: &str) -> bool {
    distance_if_near(name, candidate).is_some()
}

fn distance_if_near(name: &str, candidate: &str) -> Option<usize> {
    // the distance is at least the difference of the lengths: a name much longer or shorter
    // than the candidate is not near it, without the quadratic distance
    let len = candidate.chars().count();
    let name_len = name.chars().count();
    let limit = 1.max(len / 3);
    if name_len.abs_diff(len) > limit {
        return None;
    }
    let d = edit_distance(name, candidate);
    (d <= limit && d < len.max(name_len)).then_some(d)
}

/// The candidates near `name`, closest first (ties in name order).
pub fn ranked<'c, I>(name: &str, candidates: I) -> Vec<&'c str>
where
    I: IntoIterator<Item = &'c str>,
{
    let mut scored: Vec<(usize, &str)> = candidates
        .into_iter()
        .filter_map(|c| distance_if_near(name, c).map(|d| (d, c)))
        .collect();
    scored.sort();
    scored.dedup();
    scored.into_iter().map(|(_, c)| c).collect()
}

/// The candidate nearest to `name`, if any is near.
pub fn closest<'c, I>(name: &str, candidates: I) -> Option<&'c str>
where
    I: IntoIterator<Item = &'c str>,
{
    ranked(name, candidates).into_iter().next()
}

/// `"; did you mean `a`?"` or `"; did you mean one of `a`, `b`, `c`?"` (at most three, closest
/// first), each candidate quoted through [`echo`]; `None` if no candidate is near `name`.
pub fn did_you_mean<'c, I>(name: &str, candidates: I) -> Option<String>
where
    I: IntoIterator<Item = &'c str>,
{
    let best: Vec<String> = ranked(name, candidates)
        .into_iter()
        .take(3)
        .map(|c| format!("`{}`", echo(c)))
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
    fn distance() {
        assert_eq!(edit_distance("K_rod", "K_rod"), 0);
        assert_eq!(edit_distance("K_rd", "K_rod"), 1);
        assert_eq!(edit_distance("kitten", "sitting"), 3);
        assert_eq!(edit_distance("p_net", "P_net"), 0);
        assert_eq!(edit_distance("F_rdo", "F_rod"), 1, "a swap of neighbours");
        assert_eq!(edit_distance("foer", "fore"), 1);
        assert_eq!(edit_distance("ab", "ba"), 1);
        assert_eq!(edit_distance("", "abc"), 3);
    }

    #[test]
    fn closest_names_first() {
        let names = ["P_net", "mu_brk", "K3", "K2"];
        assert_eq!(
            did_you_mean("p_net", names).as_deref(),
            Some("; did you mean `P_net`?")
        );
        assert_eq!(
            did_you_mean("mu_brake", names).as_deref(),
            Some("; did you mean `mu_brk`?")
        );
        assert_eq!(
            did_you_mean("K4", names).as_deref(),
            Some("; did you mean one of `K2`, `K3`?")
        );
        assert_eq!(did_you_mean("zzzzzz", names), None);
        assert_eq!(closest("aftt", ["fore", "aft"]), Some("aft"));
        assert_eq!(closest("foer", ["fore", "aft"]), Some("fore"));
        assert_eq!(closest("middle", ["fore", "aft"]), None);
        assert_eq!(closest("F_rdo", ["F_rod", "F_n"]), Some("F_rod"));
        assert_eq!(closest("kk", ["k", "m"]), Some("k"));
        // two edits from a one-letter name is not near it
        assert_eq!(closest("c_q", ["q", "m"]), None);
        // one letter is not meant by another, but by itself in another case
        assert_eq!(closest("x", ["k"]), None);
        assert_eq!(closest("M", ["m"]), Some("m"));
        // a very long name is near nothing, and costs no quadratic distance
        let long = "x".repeat(1 << 20);
        assert_eq!(closest(&long, ["P_net"]), None);
    }
}
