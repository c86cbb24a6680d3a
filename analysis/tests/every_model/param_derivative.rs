//! Exact parameter derivatives (`Model::forces_params`, `Model::mass_matrix_params`,
//! `Workspace::param_derivative` / `param_jacobian` / `state_matrix_param_derivative`,
//! runtime/src/jacobian/param_derivative.rs) for every model of the registry, at random
//! parameter sets and states in both regimes, by the checks of `squeal_testkit::derivatives`
//! (values equal to `forces`' and `mass_matrix`'; ∂f/∂p and d(A u)/dp against central finite
//! differences, relative error ≤ 1e-6 above the floor documented there). The compression-only
//! contact law is checked at states inside the partial-contact region (chords cutting both
//! circles, the outer one only, either side of the centre), where the forces are smooth in the
//! parameters, the radii included.

use squeal_models::{with_model, ModelVisitor, SingleWheel, MODELS};
use squeal_runtime::cut_annulus::{Annulus, ContactState};
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::{Model, ParamSet, Regime};
use squeal_testkit::derivatives::{check_fd, check_state_matrix_fd, check_values};
use squeal_testkit::random::{random_params, random_state};
use squeal_testkit::Rng;

struct Check {
    seed: u64,
    sets: usize,
}

impl ModelVisitor for Check {
    /// (entries compared, largest relative error)
    type Output = (usize, f64);
    fn visit<M: Model>(self) -> (usize, f64) {
        let mut rng = Rng(self.seed);
        let (mut compared, mut worst) = (0, 0.0f64);
        for set in 0..self.sets {
            let p: M::Params = random_params(&mut rng);
            let s = random_state::<M>(&p, &mut rng);
            check_values::<M>(&p, &s, &mut rng);
            for regime in [Regime::Linearized, Regime::Nonlinear] {
                let (c, w) = check_fd::<M>(&p, &s, regime);
                compared += c;
                worst = worst.max(w);
            }
            // the state matrix's derivative takes a full Jacobian per difference: once per
            // model on the 80- and 160-state models
            if set == 0 || M::N_STATE <= 40 {
                let (c, w) = check_state_matrix_fd::<M>(&p, &s, Regime::Linearized, &mut rng);
                compared += c;
                worst = worst.max(w);
            }
        }
        (compared, worst)
    }
}

#[test]
fn parameter_derivatives_equal_finite_differences_for_every_model() {
    for (k, (name, _)) in MODELS.iter().enumerate() {
        // the 80-state models: fewer sets (each compares ~100 parameters × 80 rows)
        let sets = if name.contains("multi_stage") { 3 } else { 8 };
        let (compared, worst) = with_model(
            name,
            Check {
                seed: 7000 + k as u64,
                sets,
            },
        )
        .expect("registered model");
        eprintln!("{name}: {compared} ∂f/∂p entries compared, worst relative error {worst:e}");
        assert!(compared >= 50, "{name}: only {compared} entries compared");
        assert!(worst <= 1e-6, "{name}: {worst:e}");
    }
}

/// The compression-only contact law of single_wheel at states in partial contact: chords
/// `h = a/|b|` cutting both circles (|h| < R_i), the outer one only (R_i < |h| < R_o), either
/// side of the centre, both signs of b. The derivatives in every parameter (R_i and R_o
/// included: the cut moments in `DualAnnulus`) equal central differences, and the values are
/// those of `forces`.
#[test]
fn partial_contact_parameter_derivatives_equal_finite_differences() {
    let mut rng = Rng(77);
    let names: Vec<&str> = SingleWheel::dofs().iter().map(|d| d.name).collect();
    let at = |n: &str| names.iter().position(|d| *d == n).unwrap();
    let (xs, xr, ps, pr) = (at("x_s"), at("x_r"), at("phi_s"), at("phi_r"));
    let mut compared = 0;
    for case in 0..16 {
        let mut p: <SingleWheel as Model>::Params = random_params(&mut rng);
        *p.get_mut("contact_mode").unwrap() = 1.0;
        assert!(SingleWheel::compression_only(&p));
        let mut s = random_state::<SingleWheel>(&p, &mut rng);
        let (ri, ro) = (p.get("R_i").unwrap(), p.get("R_o").unwrap());
        let b = if case % 2 == 0 { 2e-3 } else { -2e-3 };
        let h = match case % 4 {
            0 | 1 => rng.range(0.1, 0.9) * ri,
            _ => ri + rng.range(0.1, 0.9) * (ro - ri),
        };
        let h = if case % 8 >= 4 { -h } else { h };
        s[ps] = s[pr] + b;
        s[xs] = s[xr] + h * b.abs();
        assert_eq!(
            Annulus::new(ri, ro).state(s[xs] - s[xr], s[ps] - s[pr]),
            ContactState::Partial
        );
        check_values::<SingleWheel>(&p, &s, &mut rng);
        for regime in [Regime::Linearized, Regime::Nonlinear] {
            let (c, worst) = check_fd::<SingleWheel>(&p, &s, regime);
            assert!(worst <= 1e-6);
            compared += c;
        }
        let (c, worst) = check_state_matrix_fd::<SingleWheel>(&p, &s, Regime::Linearized, &mut rng);
        assert!(worst <= 1e-6);
        compared += c;
    }
    assert!(compared > 1000, "{compared}");
}

/// The selector `contact_mode` is the one parameter of single_wheel without a derivative; asking
/// for it is refused with its name.
#[test]
fn a_discrete_selector_is_not_differentiable() {
    type P = <SingleWheel as Model>::Params;
    assert!(!P::is_differentiable("contact_mode"));
    assert!(P::is_differentiable("mu_brk"));
    let ks = P::differentiable();
    assert_eq!(ks.len(), P::info().len() - 1);
    let k = P::info()
        .iter()
        .position(|i| i.name == "contact_mode")
        .unwrap();
    assert!(!ks.contains(&k));
    let p = P::default();
    let mut s = vec![0.0; SingleWheel::N_STATE];
    SingleWheel::initial_state(&p, &mut s);
    let r = std::panic::catch_unwind(move || {
        let mut ws = Workspace::<SingleWheel>::new(p).unwrap();
        let mut out = vec![0.0; SingleWheel::N_STATE];
        ws.param_derivative(Regime::Linearized, &s, k, &mut out);
    });
    let msg = r.expect_err("refused");
    let msg = msg.downcast_ref::<String>().cloned().unwrap_or_default();
    assert!(
        msg.contains("`contact_mode`") && msg.contains("discrete selector"),
        "{msg}"
    );
}

squeal_model_dsl::model! {
    /// Fixture: a parameter exponent of sgnpow, a parameter-only sgnpow, a parameter-only let,
    /// a beam with consistent mass (non-diagonal M depending on the parameters) and a family.
    pub model SensFixture {
        name = "sens_fixture";
        params {
            /// loss exponent
            n_t: "-" = 1.75 (positive),
            /// loss coefficient
            K_t: "lb" = 3.0 (positive),
            /// reference speed of the loss (its exponent is a parameter, so the speed is scaled)
            v_ref: "in/s" = 1.0 (positive),
            /// preload base (F0 = sgnpow(P0, 1.5) is a force)
            P0: "lb^(2/3)" = -2.0 (finite),
            /// beam stiffness
            EI: "lb*in^2" = 2.0e5 (positive),
            /// beam length
            L: "in" = 4.0 (positive),
            /// beam mass per length
            rhoA: "lb*s^2/in^2" = 0.02 (positive),
            /// node masses
            m[i in 1..=2]: "lb*s^2/in" = [0.5, 0.7] (positive),
            /// node yaw inertias
            J[i in 1..=2]: "lb*in*s^2" = [0.0005, 0.0007] (positive),
            /// lag time constant
            tau: "s" = 0.05 (positive),
        }
        check n_t > 1.0, "sgnpow needs an exponent above 1";
        dofs { y[i in 1..=2]: translation, s[i in 1..=2]: rotation }
        states { w: "in", init = 0.1 }
        /// a parameter-only signed power
        let F0: "lb" = sgnpow(P0, 1.5) * L / L;
        beam ground -- (y[1], s[1]) EI = EI, L = L, mass = rhoA;
        beam (y[1], s[1]) -- (y[2], s[2]) EI = EI, L = L, mass = rhoA;
        eq y[i in 1..=2] { mass m[i]; force F0 - K_t * sgnpow(der(y[i]) / v_ref, n_t) if i == 1; force w * EI / L^3 if i == 2; }
        eq s[i in 1..=2] { mass J[i]; }
        eq w { rate (y[2] - w) / tau; }
    }
}

#[test]
fn fixture_parameter_derivatives_equal_finite_differences() {
    const { assert!(!SensFixture::MASS_DIAGONAL) };
    let (compared, worst) = Check { seed: 99, sets: 30 }.visit::<SensFixture>();
    assert!(compared > 200, "{compared}");
    assert!(worst <= 1e-6, "{worst:e}");
}
