//! The contract between generated models and the numerical layer.
//!
//! A model is a set of second-order degrees of freedom `q` (translations in in, rotations in rad)
//! with a constant diagonal mass matrix, plus first-order states `z` (wheel speed, pressures, ...).
//! The state vector is laid out as
//!
//! ```text
//! state = [ q_0 .. q_{n2-1},  q̇_0 .. q̇_{n2-1},  z_0 .. z_{n1-1} ]      (length 2·n2 + n1)
//! ```
//!
//! and the equations of motion (paper Eq. 29) are
//!
//! ```text
//! M q̈ = F(q, q̇, z)        F = −C q̇ − K q + F_nonlinear(q, q̇, z)
//! ż   = G(q, q̇, z)
//! ```
//!
//! Generated code (model-dsl → codegen) implements [`Model`]; everything numerical is written once
//! against this trait, generic over any model the DSL compiles.

use num_dual::DualNum;

/// Which meaning the model's Coulomb and sliding-direction terms take (DESIGN.md, ERRATA.md).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Regime {
    /// Time integration of the full nonlinear equations: `sgn(v)` is regularized as
    /// `tanh(v / eps)` for every Coulomb term and for the sliding direction of contact torques.
    Nonlinear,
    /// Linearization (paper Sec. IV.B): every Coulomb term is replaced by its equivalent viscous
    /// damper `C_eq · v`, and the sliding direction of every contact patch is taken as `+1`.
    /// Operating points (Eq. 35) and state matrices (Eq. 39) use this regime.
    Linearized,
}

/// Kind of a degree of freedom or state.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum DofKind {
    /// Second-order translational DOF (in), with a mass (lb·s²/in).
    Translation,
    /// Second-order rotational DOF (rad), with an inertia (lb·in·s²).
    Rotation,
    /// First-order state (e.g. Ω_w in rad/s, a hydraulic pressure in psi).
    FirstOrder,
}

/// Static description of one degree of freedom or first-order state.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct DofInfo {
    /// ASCII name as in the model text, e.g. `"x_s"`, `"omega_w"`.
    pub name: &'static str,
    pub kind: DofKind,
    /// Unit of the DOF value, e.g. `"in"`, `"rad"`, `"rad/s"`.
    pub unit: &'static str,
    /// One-line description from the model text's doc comment.
    pub doc: &'static str,
}

/// Static description of one named derived quantity (a `let` of the model text or a contact
/// patch output such as F_n, M_b, T, F_rod, S, F_drag).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct OutputInfo {
    pub name: &'static str,
    pub unit: &'static str,
    pub doc: &'static str,
}

/// Static description of one model parameter.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ParamInfo {
    pub name: &'static str,
    /// Unit as written in the model text, e.g. `"lb/in"`, `"psi"`, `"-"`.
    pub unit: &'static str,
    pub doc: &'static str,
    /// Default value from the model text.
    pub default: f64,
    /// Constraint declared in the model text.
    pub constraint: Constraint,
}

/// Sign constraint on a parameter, checked by [`ParamSet::validate`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Constraint {
    /// Any finite value.
    Finite,
    /// Strictly positive (masses, inertias, most stiffnesses, radii).
    Positive,
    /// Zero or positive (damping, pressure, friction coefficients).
    NonNegative,
}

/// A parameter set generated from the model text: a plain serde struct with one `f64` field per
/// parameter, `Default` = the model text's defaults.
pub trait ParamSet:
    Clone
    + std::fmt::Debug
    + Default
    + Send
    + Sync
    + serde::Serialize
    + serde::de::DeserializeOwned
    + 'static
{
    /// All parameters in declaration order.
    fn info() -> &'static [ParamInfo];
    /// Value of the parameter called `name`, or `None` if the model has no such parameter.
    fn get(&self, name: &str) -> Option<f64>;
    /// Mutable access to the parameter called `name`, or `None` if there is none.
    fn get_mut(&mut self, name: &str) -> Option<&mut f64>;
    /// Check every declared constraint (sign constraints and the model's `check` clauses).
    /// Returns all violations, each naming the parameter(s) concerned.
    fn validate(&self) -> Result<(), Vec<String>>;
}

/// A compiled brake model. Implemented by the code that `model!` generates.
///
/// All force code is generic over num-dual scalars so that exact Jacobians come from dual
/// numbers; `D = f64` is the plain evaluation.
pub trait Model: Send + Sync + 'static {
    type Params: ParamSet;

    /// Model name as used on the command line, e.g. `"single_wheel"`.
    const NAME: &'static str;
    /// One-line description.
    const DOC: &'static str;
    /// Number of second-order DOFs `n2`.
    const N2: usize;
    /// Number of first-order states `n1`.
    const N1: usize;
    /// State length `2·n2 + n1`.
    const N_STATE: usize = 2 * Self::N2 + Self::N1;

    /// The `n2` second-order DOFs followed by the `n1` first-order states, in state order.
    fn dofs() -> &'static [DofInfo];

    /// The named derived quantities, in the order [`Model::outputs`] writes them.
    fn output_info() -> &'static [OutputInfo];

    /// The embedded default parameter file (TOML text), if the model text names one.
    fn default_toml() -> Option<&'static str>;

    /// Nominal state: each DOF and first-order state from its `init = EXPR` clause in the model
    /// text (0 where none is given), all rates q̇ zero. The starting guess of operating-point
    /// searches (e.g. Ω_w = v / R_r for free rolling) and the default start of time histories.
    fn initial_state(p: &Self::Params, state: &mut [f64]);

    /// Diagonal of the mass matrix M (length n2): masses in lb·s²/in, inertias in lb·in·s².
    fn mass_diag(p: &Self::Params, out: &mut [f64]);

    /// Constant linear stiffness matrix K assembled from the model's springs and stiffness
    /// blocks, row-major n2 × n2 (the `[K]` of Eq. 29; contact stiffness is not included).
    fn stiffness_matrix(p: &Self::Params, out: &mut [f64]);

    /// Constant linear viscous damping matrix C, row-major n2 × n2 (the `[C]` of Eq. 29).
    fn damping_matrix(p: &Self::Params, out: &mut [f64]);

    /// Generalized forces and first-order rates at a state.
    ///
    /// `force` (length n2) receives `F = −C q̇ − K q + F_nonlinear` for each second-order DOF;
    /// `rate` (length n1) receives `ż` for each first-order state. `state` has length `N_STATE`.
    fn forces<D: DualNum<Primitive = f64> + Copy>(
        p: &Self::Params,
        regime: Regime,
        state: &[D],
        force: &mut [D],
        rate: &mut [D],
    );

    /// The parameter-only constants of the force code (contact coefficients of Eqs. 11–13,
    /// entries of K and C, parameter-only `let`s), computed once per parameter set for
    /// [`Model::forces_prepared`]. Empty by default (a model without such constants).
    fn prepare(p: &Self::Params) -> Vec<f64> {
        let _ = p;
        Vec::new()
    }

    /// [`Model::forces`] with the parameter-only constants read from `prepared`, which must be
    /// `Self::prepare(p)` of the same `p` (the generated code panics on a wrong length; values
    /// from another parameter set give that set's constants). Results equal `forces` bit for
    /// bit. [`crate::jacobian::Workspace`] keeps `prepared` in step with its parameters.
    fn forces_prepared<D: DualNum<Primitive = f64> + Copy>(
        p: &Self::Params,
        prepared: &[f64],
        regime: Regime,
        state: &[D],
        force: &mut [D],
        rate: &mut [D],
    ) {
        let _ = prepared;
        Self::forces(p, regime, state, force, rate)
    }

    /// Named derived quantities at a state (length `output_info().len()`).
    fn outputs<D: DualNum<Primitive = f64> + Copy>(
        p: &Self::Params,
        regime: Regime,
        state: &[D],
        out: &mut [D],
    );

    /// Minimum over the model's contact patches of the contact stress's local compression
    /// `a − R_o·|b|` at the most-separated point of the annulus (in); negative means the rim would
    /// separate (ERRATA.md "contact law applied as written"). `None` for a model without contacts.
    fn min_contact_compression(p: &Self::Params, state: &[f64]) -> Option<f64>;
}
