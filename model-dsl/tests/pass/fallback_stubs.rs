//! The stub items a model text with errors expands to, beside its `compile_error!`s, compile and
//! serve the code that uses the model — so the model's own errors are the only ones rustc
//! reports (thiserror's `fallback`). `tests/ui/fallback_no_cascade.rs` checks the error of this
//! same text; here rustc compiles the same text's stubs and the same using code: the marker
//! `__failed_component` (what the component macro of a failed component passes) makes `model!`
//! emit exactly the stubs of the error path (`squeal_codegen::expand`), without the error.
//! The stub bodies are never meant to run, so the using code is compiled, not called.
use squeal_runtime::{Model, ParamSet};

squeal_model_dsl::model! {
    __failed_component
    /// Compile-fail case.
    pub model Broken {
        name = "broken";
        export broken_component;
        params {
            /// Stiffness.
            k: "lb/in" = 1.0 (positive),
            /// Mass.
            m: "lb*s^2/in" = 1.0 (positive),
        }
        dofs { q: translation }
        eq q { mass m; spring k; force unknown_force; }
    }
}

broken_component! {
    /// A pair of the broken model.
    pub model Pair {
        name = "pair";
        instance a = Broken;
        instance b = Broken;
        own k;
    }
}

fn n_state<M: Model>() -> usize {
    M::N_STATE
}

/// The using code of `tests/ui/fallback_no_cascade.rs`.
fn uses_the_stubs() {
    let p = BrokenParams {
        k: 2.0,
        ..Default::default()
    };
    let _ = p.validate();
    let mut s = vec![0.0; n_state::<Broken>()];
    Broken::initial_state(&p, &mut s);
    let q = PairParams::default();
    let _ = <Pair as Model>::Params::info().len() + q.validate().is_ok() as usize + p.m as usize;
}

#[test]
fn stubs_of_a_failed_model_serve_the_code_using_it() {
    let _compiled: fn() = uses_the_stubs;
    assert_eq!((Broken::NAME, Pair::NAME), ("broken", "pair"));
}
