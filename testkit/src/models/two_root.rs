//! Two second-order DOFs and one first-order state with two operating points in closed form:
//!
//! ```text
//! m0 q0'' = P − k0 q0 − c0 q0' − mu N sgn(q0')        (Coulomb term: tanh / C_eq)
//! m1 q1'' = −k1 q1 − c1 q1' + g q0 z
//! I  z'   = kap q0 − z (2 − z)
//! ```
//!
//! `q0* = P/k0`, `z* = 1 ± √(1 − kap q0*)` (0.5 and 1.5 by default), `q1* = g q0* z*/k1`. The
//! contact compression is the gap `a = d − q1`, compressive only on the `z* = 0.5` branch by
//! default.
//!
//! The equations are the DSL model [`TwoRootEquations`]. The DSL derives a model's contact
//! compression from its contact patches, whose two sides are DOFs; a gap against a parameter
//! (`d − q1`) is not a patch, so [`TwoRoot`] is [`TwoRootEquations`] with that one function,
//! `min_contact_compression`, added; everything else is passed through.

use squeal_runtime::num_dual::DualNum;
use squeal_runtime::{AnalysisInfo, DofInfo, Model, OutputInfo, Regime};

squeal_model_dsl::model! {
    /// two operating points
    pub model TwoRootEquations {
        name = "two_root";
        params {
            /// mass 0
            m0: "lb*s^2/in" = 1.0 (positive),
            /// mass 1
            m1: "lb*s^2/in" = 2.0 (positive),
            /// spring 0
            k0: "lb/in" = 1000.0 (positive),
            /// spring 1
            k1: "lb/in" = 500.0 (positive),
            /// damper 0
            c0: "lb*s/in" = 2.0 (nonneg),
            /// damper 1
            c1: "lb*s/in" = 3.0 (nonneg),
            /// force on q0
            P: "lb" = 750.0 (finite),
            /// coupling
            g: "lb/in" = 400.0 (finite),
            /// state gain
            kap: "1/in" = 1.0 (finite),
            /// state time constant
            I: "s" = 0.1 (positive),
            /// Coulomb coefficient
            mu: "-" = 0.1 (nonneg),
            /// Coulomb normal load
            N: "lb" = 10.0 (nonneg),
            /// regularization
            v_eps: "in/s" = 0.01 (positive),
            /// equivalent damper
            C_eq: "lb*s/in" = 4.0 (nonneg),
            /// contact gap
            d: "in" = 0.5 (finite),
            /// initial z
            z0: "-" = 1.4 (finite),
        }
        check kap * P / k0 <= 1.0, "kap P/k0 > 1: no operating point";
        dofs { q0: translation, q1: translation }
        states { z: "-", init = z0 }
        /// compression
        let a: "in" = d - q1;
        eq q0 { mass m0; spring k0; damper c0; coulomb mu * N, eps = v_eps, equiv = C_eq; force P; }
        eq q1 { mass m1; spring k1; damper c1; force g * q0 * z; }
        eq z { rate (kap * q0 - z * (2.0 - z)) / I; }
    }
}

/// The parameters of [`TwoRoot`].
pub type TwoRootParams = TwoRootEquationsParams;

/// [`TwoRootEquations`] with the contact compression `d − q1`.
pub struct TwoRoot;

impl TwoRoot {
    /// The two exact operating points (full states), lower z first.
    pub fn exact_points(p: &TwoRootParams) -> [[f64; 5]; 2] {
        let q0 = p.P / p.k0;
        let r = (1.0 - p.kap * q0).sqrt();
        let mk = |z: f64| [q0, p.g * q0 * z / p.k1, 0.0, 0.0, z];
        [mk(1.0 - r), mk(1.0 + r)]
    }
}

type E = TwoRootEquations;

impl Model for TwoRoot {
    type Params = TwoRootParams;
    const NAME: &'static str = E::NAME;
    const DOC: &'static str = E::DOC;
    const N2: usize = E::N2;
    const N1: usize = E::N1;
    fn dofs() -> &'static [DofInfo] {
        E::dofs()
    }
    fn output_info() -> &'static [OutputInfo] {
        E::output_info()
    }
    fn default_toml() -> Option<&'static str> {
        E::default_toml()
    }
    fn initial_state(p: &TwoRootParams, state: &mut [f64]) {
        E::initial_state(p, state)
    }
    fn mass_diag(p: &TwoRootParams, out: &mut [f64]) {
        E::mass_diag(p, out)
    }
    fn stiffness_matrix(p: &TwoRootParams, out: &mut [f64]) {
        E::stiffness_matrix(p, out)
    }
    fn damping_matrix(p: &TwoRootParams, out: &mut [f64]) {
        E::damping_matrix(p, out)
    }
    fn forces<D: DualNum<Primitive = f64> + Copy>(
        p: &TwoRootParams,
        regime: Regime,
        state: &[D],
        force: &mut [D],
        rate: &mut [D],
    ) {
        E::forces(p, regime, state, force, rate)
    }
    fn prepare(p: &TwoRootParams) -> Vec<f64> {
        E::prepare(p)
    }
    fn forces_prepared<D: DualNum<Primitive = f64> + Copy>(
        p: &TwoRootParams,
        prepared: &[f64],
        regime: Regime,
        state: &[D],
        force: &mut [D],
        rate: &mut [D],
    ) {
        E::forces_prepared(p, prepared, regime, state, force, rate)
    }
    fn forces_params<D: DualNum<Primitive = f64> + Copy>(
        p: &TwoRootParams,
        pv: &[D],
        regime: Regime,
        state: &[D],
        force: &mut [D],
        rate: &mut [D],
    ) {
        E::forces_params(p, pv, regime, state, force, rate)
    }
    fn mass_matrix_params<D: DualNum<Primitive = f64> + Copy>(
        p: &TwoRootParams,
        pv: &[D],
        out: &mut [D],
    ) {
        E::mass_matrix_params(p, pv, out)
    }
    fn outputs<D: DualNum<Primitive = f64> + Copy>(
        p: &TwoRootParams,
        regime: Regime,
        state: &[D],
        out: &mut [D],
    ) {
        E::outputs(p, regime, state, out)
    }
    fn analysis() -> &'static AnalysisInfo {
        E::analysis()
    }
    fn hint_sides(p: &TwoRootParams, regime: Regime, state: &[f64], out: &mut [f64]) {
        E::hint_sides(p, regime, state, out)
    }
    /// The gap `a = d − q1`.
    fn min_contact_compression(p: &TwoRootParams, state: &[f64]) -> Option<f64> {
        Some(p.d - state[1])
    }
}
