//! The parameter-only constants of a model's force code (`Model::prepare`) are checked finite,
//! and an overflow is blamed on the constant and the parameters it comes from
//! (`Model::prepared_info`), not on what the analyses would make of an infinite constant.

use squeal_analysis::{Error, Study};
use squeal_models::{with_model, ModelVisitor, SingleWheelHydraulic, MODELS};
use squeal_runtime::{Model, ParamSet};

/// `--set d_or=1e-100` (and d_in, C_D) makes the orifice coefficients of Eqs. A4–A7 infinite;
/// the error names the first element of the family `K_or[i]` (`K_in[k]`) and the parameters it
/// comes from, not what the analyses would make of it (`point` would say the wheel skids).
#[test]
fn an_overflowing_orifice_coefficient_names_its_parameters() {
    for (set, constant, param) in [
        ("d_or", "K_or[1]", "d_or[1]"),
        ("d_in", "K_in[1]", "d_in[1]"),
        ("C_D", "K_or[1]", "C_D"),
    ] {
        let v = if set == "C_D" { 1e-300 } else { 1e-100 };
        let e = Study::<SingleWheelHydraulic>::resolve(None, &[(set.to_string(), v)]).unwrap_err();
        let text = e.to_string();
        assert!(matches!(e, Error::Input(_)), "{set}: {e:?}");
        assert!(
            text.contains(&format!("`{constant}`")) && text.contains(&format!("`{param}`")),
            "{set}: {text}"
        );
        assert!(text.contains(" is inf"), "{text}");
        assert!(!text.contains("skid"), "{text}");
        // the same values on a map axis are bad input too, not a missing point
        let study = Study::<SingleWheelHydraulic>::defaults().unwrap();
        let x = squeal_analysis::Axis::new(set, vec![0.25, v]);
        let y = squeal_analysis::Axis::new("mu_brk", vec![0.3]);
        let e = study.map(&x, &y, &squeal_analysis::Silent).unwrap_err();
        assert!(matches!(e, Error::Input(_)), "{set}: {e:?}");
    }
    // one element alone: the error names that element and its own orifice
    let e = Study::<SingleWheelHydraulic>::resolve(None, &[("d_or[3]".to_string(), 1e-100)])
        .unwrap_err();
    let text = e.to_string();
    assert!(matches!(e, Error::Input(_)), "{e:?}");
    assert!(
        text.contains("`K_or[3]`") && text.contains("`d_or[3]`") && !text.contains("`d_or[1]`"),
        "{text}"
    );
}

/// The orifice coefficient of Eq. A4 of passage i, `K_or[i] = ρ A_L² / (2 (C_D π d_or[i]²/4)²)`
/// with `A_L = π D_L²/4`, comes from exactly `rho_f`, `D_L`, `d_or[i]`, `C_D` (the parameters in
/// declaration order); every element of the family is a prepared constant of its own, and so is
/// every element of the inlet family `K_in[k]` of Eqs. A6, A7.
#[test]
fn prepared_info_names_the_let_and_its_parameters() {
    type M = SingleWheelHydraulic;
    let p = <M as Model>::Params::default();
    let info = M::prepared_info();
    assert_eq!(info.len(), M::prepare(&p).len());
    let find = |name: &str| {
        let mut it = info.iter().filter(|i| i.name == Some(name));
        let found = it
            .next()
            .unwrap_or_else(|| panic!("{name} is a prepared constant"));
        assert!(it.next().is_none(), "{name} names one prepared constant");
        found
    };
    // N_p = 6 pistons: passages 1 … 5 between them, inlet passages 1 and 2
    for i in 1..=5 {
        let d = format!("d_or[{i}]");
        assert_eq!(
            find(&format!("K_or[{i}]")).params,
            ["rho_f", "D_L", d.as_str(), "C_D"]
        );
    }
    for k in 1..=2 {
        let d = format!("d_in[{k}]");
        assert_eq!(
            find(&format!("K_in[{k}]")).params,
            ["rho_f", "D_L0", d.as_str(), "C_D"]
        );
    }
    assert!(info
        .iter()
        .all(|i| i.name != Some("K_or") && i.name != Some("K_or[6]")));
}

/// For every registered model and every prepared constant: changing a parameter that is not
/// among the ones `prepared_info` names leaves the constant unchanged bit for bit (the
/// dependencies are complete), every named parameter exists, and no two constants have one
/// name (each element of a `let` family is named on its own, `K_or[2]`).
struct Dependencies;

impl ModelVisitor for Dependencies {
    type Output = ();
    fn visit<M: Model>(self) {
        let p = <M as Model>::Params::default();
        let base = M::prepare(&p);
        let info = M::prepared_info();
        assert_eq!(info.len(), base.len(), "{}", M::NAME);
        let params = <M as Model>::Params::info();
        for (k, i) in info.iter().enumerate() {
            if let Some(n) = i.name {
                let twin = info[..k].iter().any(|j| j.name == Some(n));
                assert!(!twin, "{}: two prepared constants named {n}", M::NAME);
            }
            for n in i.params {
                assert!(params.iter().any(|q| q.name == *n), "{}: {n}", M::NAME);
            }
        }
        for q in params {
            let mut pq = p.clone();
            let v = pq.get_mut(q.name).unwrap();
            // a change within every constraint (a zero becomes 0.5, which all allow)
            *v = if *v != 0.0 { *v * 1.25 } else { 0.5 };
            let moved = M::prepare(&pq);
            for (k, (a, b)) in base.iter().zip(&moved).enumerate() {
                if a.to_bits() != b.to_bits() {
                    assert!(
                        info[k].params.contains(&q.name),
                        "{}: prepared constant {k} ({:?}) changes with `{}`, which it does not name ({:?})",
                        M::NAME,
                        info[k].name,
                        q.name,
                        info[k].params
                    );
                }
            }
        }
    }
}

#[test]
fn prepared_info_lists_every_parameter_a_constant_depends_on() {
    for (name, _) in MODELS {
        with_model(name, Dependencies).unwrap();
    }
}
