//! Property test of the parameter-file rules (proptest, fixed seed, no failure files): any
//! accepted parameter file of a composite (shared keys, families and their elements, instance
//! tables, grouping tables, dotted keys) and any permutation of its keys give the same
//! parameter set (`squeal_input::load`: keys apply from the least specific to the most, not in
//! file order).

use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};
use squeal_input::{load_text, Catalog, Schema};
use std::collections::BTreeMap;

fn config(cases: u32) -> Config {
    Config {
        cases,
        rng_seed: RngSeed::Fixed(0x5eed_1998),
        failure_persistence: None,
        ..Config::default()
    }
}

/// The composite: shared `k` and family `K[1..3]`; per-instance `d` and family `L[1..2]` of
/// instances `a` and `b`; grouping tables `geometry` and `lug`.
fn schema() -> Schema<'static> {
    Schema::new(
        "pair",
        [
            "k", "K[1]", "K[2]", "K[3]", "a.d", "b.d", "a.L[1]", "a.L[2]", "b.L[1]", "b.L[2]",
        ],
    )
    .with_instances(&["a", "b"])
    .with_groups(Some(vec!["geometry".into(), "lug".into()]))
}

/// The names a key may have outside the instance tables (each at most once in a file), and
/// inside one.
const SHARED_KEYS: &[&str] = &["k", "K", "K[1]", "K[2]", "K[3]", "d", "L", "L[1]", "L[2]"];
const INSTANCE_KEYS: &[&str] = &["d", "L", "L[1]", "L[2]"];
const TABLES: &[&str] = &["geometry", "lug"];

/// One key of a file: where it is (`None`: top level; a grouping table; an instance), its
/// name and its value.
#[derive(Debug, Clone)]
struct Key {
    table: Option<&'static str>,
    name: &'static str,
    value: f64,
}

fn quoted(name: &str) -> String {
    if name.contains('[') {
        format!("\"{name}\"")
    } else {
        name.to_string()
    }
}

/// An accepted file's keys: distinct shared keys, each at the top level or in a grouping table,
/// and distinct keys per instance table.
fn keys() -> impl Strategy<Value = Vec<Key>> {
    let shared = prop::sample::subsequence(SHARED_KEYS.to_vec(), 0..=SHARED_KEYS.len())
        .prop_flat_map(|names| {
            let n = names.len();
            (
                Just(names),
                prop::collection::vec((0usize..=TABLES.len(), -1e3f64..1e3), n),
            )
        })
        .prop_map(|(names, places)| {
            names
                .into_iter()
                .zip(places)
                .map(|(name, (t, value))| Key {
                    table: t.checked_sub(1).map(|i| TABLES[i]),
                    name,
                    value,
                })
                .collect::<Vec<_>>()
        });
    let instance = |inst: &'static str| {
        prop::sample::subsequence(INSTANCE_KEYS.to_vec(), 0..=INSTANCE_KEYS.len()).prop_flat_map(
            move |names| {
                let n = names.len();
                prop::collection::vec(-1e3f64..1e3, n).prop_map(move |vals| {
                    names
                        .iter()
                        .zip(vals)
                        .map(|(name, value)| Key {
                            table: Some(inst),
                            name,
                            value,
                        })
                        .collect::<Vec<_>>()
                })
            },
        )
    };
    (shared, instance("a"), instance("b")).prop_map(|(mut s, a, b)| {
        s.extend(a);
        s.extend(b);
        s
    })
}

/// The keys as `[table]` sections: top-level keys first, then one header per table, in the
/// order given.
fn with_headers(keys: &[Key]) -> String {
    let mut text = String::new();
    for k in keys.iter().filter(|k| k.table.is_none()) {
        text.push_str(&format!("{} = {:?}\n", quoted(k.name), k.value));
    }
    let mut tables: Vec<&str> = Vec::new();
    for k in keys {
        if let Some(t) = k.table {
            if !tables.contains(&t) {
                tables.push(t);
            }
        }
    }
    for t in tables {
        text.push_str(&format!("[{t}]\n"));
        for k in keys.iter().filter(|k| k.table == Some(t)) {
            text.push_str(&format!("{} = {:?}\n", quoted(k.name), k.value));
        }
    }
    text
}

/// The keys as dotted keys, one per line in the order given (`lug.k = 1.0`, `a."L[2]" = 2.0`).
fn dotted(keys: &[Key]) -> String {
    keys.iter()
        .map(|k| match k.table {
            Some(t) => format!("{t}.{} = {:?}\n", quoted(k.name), k.value),
            None => format!("{} = {:?}\n", quoted(k.name), k.value),
        })
        .collect()
}

fn parameter_set(text: &str) -> BTreeMap<String, u64> {
    let loaded = load_text(&schema(), text, "p.toml", None, &Catalog::EMPTY)
        .unwrap_or_else(|e| panic!("an accepted file is refused: {e}\n{text}"));
    let mut set = BTreeMap::new();
    for s in loaded.settings {
        set.insert(s.name, s.value.to_bits());
    }
    set
}

proptest! {
    #![proptest_config(config(512))]

    #[test]
    fn any_permutation_of_a_files_keys_gives_the_same_set(
        (keys, shuffled) in keys().prop_flat_map(|k| (Just(k.clone()), Just(k).prop_shuffle()))
    ) {
        let reference = parameter_set(&with_headers(&keys));
        prop_assert_eq!(&parameter_set(&with_headers(&shuffled)), &reference);
        prop_assert_eq!(&parameter_set(&dotted(&shuffled)), &reference);
        prop_assert_eq!(&parameter_set(&dotted(&keys)), &reference);
    }
}

/// The rule the property rests on, on one file with every class of key: shared family, shared
/// element, instance family, instance element of the same parameters.
#[test]
fn the_most_specific_key_wins() {
    let text = "[a]\n\"L[1]\" = 4.0\nL = 3.0\n[geometry]\n\"L[1]\" = 2.0\nL = 1.0\n";
    let set = parameter_set(text);
    let v = |n: &str| f64::from_bits(set[n]);
    assert_eq!(
        (v("a.L[1]"), v("a.L[2]"), v("b.L[1]"), v("b.L[2]")),
        (4.0, 3.0, 2.0, 1.0)
    );
}
