//! The one rule for the primary operating point (docs/conventions.md, "Operating points"):
//! compressive contact first, then the smallest tilt (rotational DOFs), then the smallest
//! relative deviation of the first-order states from nominal.

use squeal_analysis::operating_point::{operating_points, primary_index};
use squeal_models::SingleWheel;
use squeal_runtime::equilibrium::OperatingPoint as Root;
use squeal_runtime::{DofKind, Model, ParamSet};
use squeal_testkit::models::{TwoRoot, TwoRootParams};

fn close(a: &[(String, f64)], b: &[f64], tol: f64) -> bool {
    a.iter()
        .zip(b)
        .all(|((_, x), y)| (x - y).abs() <= tol * y.abs().max(1.0))
}

#[test]
fn primary_is_the_compressive_point() {
    // Newton from the nominal z0 = 1.4 reaches the z = 1.5 root first; only z = 0.5 is
    // compressive.
    let p = TwoRootParams::default();
    let exact = TwoRoot::exact_points(&p);
    let ops = operating_points::<TwoRoot>(&p).unwrap();
    assert_eq!(ops.len(), 2, "{ops:#?}");
    assert!(ops[0].primary && !ops[1].primary);
    assert!(ops[0].compressive && !ops[1].compressive);
    assert!(close(&ops[0].state, &exact[0], 1e-9), "{:?}", ops[0].state);
    assert!(close(&ops[1].state, &exact[1], 1e-9), "{:?}", ops[1].state);
}

#[test]
fn primary_without_contacts_is_the_smallest_first_order_deviation() {
    // Both points compressive (large gap), no rotational DOF (no tilt): the primary is the one
    // whose z is nearest z0 = 1.4 (both roots, 0.5 and 1.5, lie in the physical range
    // 0 ≤ z ≤ 1.5 z0).
    let p = TwoRootParams {
        d: 10.0,
        ..TwoRootParams::default()
    };
    let exact = TwoRoot::exact_points(&p);
    let ops = operating_points::<TwoRoot>(&p).unwrap();
    assert_eq!(ops.len(), 2);
    assert!(ops.iter().all(|o| o.compressive));
    assert!(
        close(&ops[0].state, &exact[1], 1e-9),
        "z = 1.5 is nearer z0 = 1.4"
    );
}

/// A root of `SingleWheel` with the rotational DOFs at `tilt`, the translations at `shift`, the
/// wheel speed at `z`.
fn root(tilt: f64, shift: f64, z: f64, compressive: bool) -> Root {
    let n2 = SingleWheel::N2;
    let mut state = vec![0.0; SingleWheel::N_STATE];
    for (i, d) in SingleWheel::dofs().iter().take(n2).enumerate() {
        state[i] = if d.kind == DofKind::Rotation {
            tilt
        } else {
            shift
        };
    }
    state[2 * n2] = z;
    Root {
        state,
        residual_force: 0.0,
        residual_rate: 0.0,
        residual_rel: 0.0,
        force_scale: 1.0,
        iterations: 1,
        start_index: 0,
        deflated: false,
        min_contact_compression: Some(if compressive { 1e-3 } else { -1e-3 }),
        compressive,
    }
}

#[test]
fn the_keys_are_compressive_then_tilt_then_first_order_deviation() {
    let p = <SingleWheel as Model>::Params::default();
    let mut nominal = vec![0.0; SingleWheel::N_STATE];
    SingleWheel::initial_state(&p, &mut nominal);
    let z0 = nominal[2 * SingleWheel::N2];
    assert!(z0 > 0.0 && p.get("R_r").is_some());
    // Smaller tilt wins over a smaller first-order deviation.
    let pts = [root(2e-3, 0.0, z0, true), root(1e-3, 0.05, 0.8 * z0, true)];
    assert_eq!(primary_index::<SingleWheel>(&pts, &nominal), Some(1));
    // Compressive wins over a smaller tilt.
    let pts = [root(1e-3, 0.0, z0, false), root(2e-3, 0.0, 0.8 * z0, true)];
    assert_eq!(primary_index::<SingleWheel>(&pts, &nominal), Some(1));
    // Equal tilt (within 1e-6 relative): the smaller first-order deviation wins, whatever
    // the translations.
    let pts = [
        root(1e-3, 0.0, 0.8 * z0, true),
        root(1e-3 * (1.0 + 1e-8), 0.05, 0.99 * z0, true),
    ];
    assert_eq!(primary_index::<SingleWheel>(&pts, &nominal), Some(1));
    assert_eq!(primary_index::<SingleWheel>(&[], &nominal), None);
}
