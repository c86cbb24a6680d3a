//! A model with an error, used by code that names its `Model` and `Params` types, a parameter
//! field and a composite of it: only the model's own error is reported (the fallback stub items
//! keep the code using it compiling, and the component macro of a failed component expands to
//! stubs of the composite).
use squeal_runtime::{Model, ParamSet};

squeal_model_dsl::model! {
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

fn main() {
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
