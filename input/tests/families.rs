//! Parameter files and `--set` on the indexed families the model compiler generates
//! (docs/conventions.md "Parameter files"): a family set whole (`k = ...`, every instance's
//! copy), by element (`b.k[2] = ...`) or as an array of its exact length, per instance in an
//! instance table, and the errors for an array of the wrong length and for an array given to a
//! scalar parameter.
use squeal_input::params;
use squeal_runtime::{Model, ParamSet};

squeal_model_dsl::model! {
    component
    /// A chain of N masses with N − 1 links.
    pub model Links {
        name = "links";
        const N = 3;
        params {
            /// Link stiffness.
            k[i in 1..=N - 1]: "lb/in" = 10.0 (positive),
            /// Mass.
            m: "lb*s^2/in" = 2.0 (positive),
        }
        dofs { x[i in 1..=N]: translation }
        eq x[i in 1..=N] {
            mass m;
            spring k[i] to x[i + 1] if i < N;
        }
    }
    /// Two chains, the first with one link, each with its own links.
    pub model Pair {
        name = "pair";
        instance a = Links(N = 2);
        instance b = Links;
        own k;
    }
}

squeal_model_dsl::model! {
    /// One chain of two links.
    pub model Single {
        name = "single";
        params {
            /// Link stiffness.
            k[i in 1..=2]: "lb/in" = 10.0 (positive),
            /// Mass.
            m: "lb*s^2/in" = 2.0 (positive),
        }
        dofs { x[i in 1..=3]: translation }
        eq x[i in 1..=3] {
            mass m;
            spring k[i] to x[i + 1] if i < 3;
        }
    }
}

#[test]
fn family_params_set_whole_by_element_or_as_array() {
    // whole family (every instance's copy), one element, arrays of the exact length
    let mut p = <Pair as Model>::Params::default();
    assert_eq!(params::set_value(&mut p, "k", 3.0), 3);
    params::apply_set(&mut p, "b.k[2]=7").unwrap();
    assert_eq!((p.get("a.k[1]"), p.get("b.k[2]")), (Some(3.0), Some(7.0)));
    let q: <Pair as Model>::Params = params::load_toml("[b]\nk = [1, 2]\n", "t.toml").unwrap();
    assert_eq!(
        (q.get("a.k[1]"), q.get("b.k[1]"), q.get("b.k[2]")),
        (Some(10.0), Some(1.0), Some(2.0))
    );
    let e = params::load_toml::<<Pair as Model>::Params>("k = [1, 2]\n", "t.toml").unwrap_err();
    assert!(e.to_string().contains("the family has 1 elements"), "{e}");
    let s: <Single as Model>::Params =
        params::load_toml("k = [4, 5]\n\"k[1]\" = 6\n", "s.toml").unwrap_or_else(|e| panic!("{e}"));
    assert_eq!((s.get("k[1]"), s.get("k[2]")), (Some(6.0), Some(5.0)));
    let e = params::load_toml::<<Single as Model>::Params>("m = [1, 2]\n", "s.toml").unwrap_err();
    assert!(e.to_string().contains("not a family parameter"), "{e}");
}
