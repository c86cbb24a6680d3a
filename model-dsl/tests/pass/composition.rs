//! Composition: two instances of an inline component sharing one DOF, with a per-instance
//! parameter; names, parameter defaults and forces of the flattened model.
use squeal_runtime::{Model, ParamSet, Regime};

squeal_model_dsl::model! {
    component
    /// A wheel on a rod to a lug.
    pub model Wheel {
        name = "wheel";
        params {
            /// Mass.
            m: "lb*s^2/in" = 2.0 (positive),
            /// Rod stiffness.
            k: "lb/in" = 10.0 (positive),
            /// Lug stiffness.
            k_lug: "lb/in" = 100.0 (positive),
            /// Time constant of the speed.
            tau: "s" = 1.0 (positive),
        }
        check m / tau^2 < k, "m < k";
        dofs { /** Wheel. */ y: translation, /** Lug. */ lug: translation }
        states { /** Speed. */ w: "rad/s", init = k / m * tau }
        /// Rod load.
        let F: "lb" = k * (y - lug);
        eq y { mass m; force -F; }
        eq lug { mass m; spring k_lug; force F; }
        eq w { rate -w / tau; }
    }
    /// Two wheels on one lug.
    pub model Pair {
        name = "pair";
        instance a = Wheel;
        instance b = Wheel;
        shared lug;
        own k;
        eq lug { mass 3.0 * m; spring k_lug; force a.F + b.F; }
    }
}

#[test]
fn composite_model_compiles_and_runs() {
    let names: Vec<&str> = Pair::dofs().iter().map(|d| d.name).collect();
    assert_eq!(names, ["a.y", "b.y", "lug", "a.w", "b.w"]);
    let params: Vec<&str> = <Pair as Model>::Params::info()
        .iter()
        .map(|i| i.name)
        .collect();
    assert_eq!(params, ["m", "k_lug", "tau", "a.k", "b.k"]);
    let outs: Vec<&str> = Pair::output_info().iter().map(|o| o.name).collect();
    assert_eq!(outs, ["a.F", "b.F"]);
    let mut p = <Pair as Model>::Params::default();
    *p.get_mut("b.k").unwrap() = 20.0;
    let mut m = [0.0; 3];
    Pair::mass_diag(&p, &mut m);
    assert_eq!(m, [2.0, 2.0, 6.0]);
    let s = [1.0, 2.0, 0.5, 0.0, 0.0, 0.0, 3.0, 4.0];
    let (mut f, mut r) = ([0.0; 3], [0.0; 2]);
    Pair::forces(&p, Regime::Linearized, &s, &mut f, &mut r);
    assert_eq!(
        f,
        [
            -10.0 * 0.5,
            -20.0 * 1.5,
            10.0 * 0.5 + 20.0 * 1.5 - 100.0 * 0.5
        ]
    );
    assert_eq!(r, [-3.0, -4.0]);
    let mut x = [0.0; 8];
    Pair::initial_state(&p, &mut x);
    assert_eq!((x[6], x[7]), (5.0, 10.0));
    // the component's check, once per instance that owns a parameter of it
    p.m = 25.0;
    let errs = p.validate().unwrap_err();
    assert_eq!(errs.len(), 2, "{errs:?}");
    assert!(errs[1].contains("b.k = 20"), "{errs:?}");
}
