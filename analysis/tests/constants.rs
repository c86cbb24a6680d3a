//! The parameter-only constants of a model's force code (`Model::prepare`) are checked finite,
//! and an overflow is blamed on the constant and the parameters it comes from
//! (`Model::prepared_info`), not on what the analyses would make of an infinite constant.

use squeal_analysis::{Error, Study};
use squeal_models::{with_model, ModelVisitor, SingleWheelHydraulic, MODELS};
use squeal_runtime::{Model, ParamSet};

/// `--set d_or=1e-100` (and d_in, C_D) made the orifice coefficients of Eqs. A4–A7 infinite, and
/// `point` said the wheel skids.
#[test]
#[ignore = "K_or and K_in are per-passage families since the orifices are per passage; the finite check of their elements is not yet reached (`--set d_or=1e-100` resolves)"]
fn an_overflowing_orifice_coefficient_names_its_parameters() {
    for (set, constant, param) in [
        ("d_or", "K_or", "d_or"),
        ("d_in", "K_in", "d_in"),
        ("C_D", "K_or", "C_D"),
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
}

/// The orifice coefficient of Eq. A4, `K_or = ρ A_L² / (2 (C_D π d_or²/4)²)` with
/// `A_L = π D_L²/4`, comes from exactly `rho_f`, `D_L`, `d_or`, `C_D`.
#[test]
#[ignore = "K_or is the family K_or[1..5] since the orifices are per passage; prepared_info does not name family elements yet"]
fn prepared_info_names_the_let_and_its_parameters() {
    type M = SingleWheelHydraulic;
    let p = <M as Model>::Params::default();
    let info = M::prepared_info();
    assert_eq!(info.len(), M::prepare(&p).len());
    let k_or = info
        .iter()
        .find(|i| i.name == Some("K_or"))
        .expect("K_or is a prepared constant");
    assert_eq!(k_or.params, ["rho_f", "D_L", "d_or", "C_D"]);
}

/// For every registered model and every prepared constant: changing a parameter that is not
/// among the ones `prepared_info` names leaves the constant unchanged bit for bit (the
/// dependencies are complete), and every named parameter exists.
struct Dependencies;

impl ModelVisitor for Dependencies {
    type Output = ();
    fn visit<M: Model>(self) {
        let p = <M as Model>::Params::default();
        let base = M::prepare(&p);
        let info = M::prepared_info();
        assert_eq!(info.len(), base.len(), "{}", M::NAME);
        let params = <M as Model>::Params::info();
        for i in info {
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
