//! Random parameter sets and states of any compiled model, around its defaults and its nominal
//! state: what the tests of exact derivatives (Jacobians, parameter derivatives) sample.

use crate::Rng;
use squeal_runtime::{Constraint, DofKind, Model, ParamInfo, ParamSet};

/// Every parameter of the defaults perturbed randomly (keeping the declared constraints): a
/// non-zero default by a factor in [0.8, 1.2), a zero default to a value in [−0.1, 0.1) (any
/// sign allowed) or [0, 1) (sign-constrained). A parameter with named values (a contact law)
/// keeps its default, the full law: at random states the compression-only law's boundary may
/// lie within a difference step, where its second derivative is unbounded (its derivatives are
/// checked away from the boundary in tests/contact_modes.rs and analysis/tests/every_model/param_derivative.rs).
/// Drawn again until `validate` accepts the set.
pub fn random_params<P: ParamSet>(rng: &mut Rng) -> P {
    loop {
        let mut p = P::default();
        for info in P::info() {
            let ParamInfo { name, default, .. } = *info;
            let v = p.get_mut(name).expect("every info entry is gettable");
            *v = if !P::named_values(name).is_empty() {
                default
            } else if default == 0.0 {
                match info.constraint {
                    Constraint::Finite => rng.range(-0.1, 0.1),
                    _ => rng.range(0.0, 1.0),
                }
            } else {
                default * rng.range(0.8, 1.2)
            };
        }
        if p.validate().is_ok() {
            return p;
        }
    }
}

/// A random state around the model's nominal state. A first-order state that rests at 0 (a
/// fluid velocity of the hydraulics) is, in every other state drawn, as large as in a limit
/// cycle (±100 in its unit), where its nonlinear losses dominate the row, and small (±0.1)
/// otherwise, near the kink of V|V| at 0.
pub fn random_state<M: Model>(p: &M::Params, rng: &mut Rng) -> Vec<f64> {
    let mut s = vec![0.0; M::N_STATE];
    M::initial_state(p, &mut s);
    let wide = rng.uniform() < 0.5;
    for (i, d) in M::dofs().iter().enumerate() {
        match d.kind {
            DofKind::Translation => {
                s[i] += rng.range(-0.01, 0.05);
                s[M::N2 + i] += rng.range(-2.0, 2.0);
            }
            DofKind::Rotation => {
                s[i] += rng.range(-2e-3, 2e-3);
                s[M::N2 + i] += rng.range(-0.5, 0.5);
            }
            DofKind::FirstOrder => {
                let k = 2 * M::N2 + (i - M::N2);
                let scale = if wide && s[k] == 0.0 { 1e3 } else { 1.0 };
                s[k] += rng.range(-0.1, 0.1) * scale * (s[k].abs() + 1.0);
            }
        }
    }
    s
}
