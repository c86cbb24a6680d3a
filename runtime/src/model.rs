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

/// Which meaning the model's Coulomb and sliding-direction terms take (docs/conventions.md,
/// "Two regimes").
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

/// Where one parameter-only constant of the force code ([`Model::prepare`]) comes from.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct PreparedInfo {
    /// The `let` of the model text whose value it is (e.g. an orifice coefficient), `None` for
    /// an unnamed sub-expression (an entry of K or C, a contact coefficient, a reciprocal).
    pub name: Option<&'static str>,
    /// The parameters it is computed from (through parameter-only `let`s), in declaration
    /// order.
    pub params: &'static [&'static str],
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

/// A default grid axis a model declares for its analyses: `count` values from `start` to `stop`
/// (inclusive, linearly spaced) of the parameter `name`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AxisDefault {
    pub name: &'static str,
    pub start: f64,
    pub stop: f64,
    pub count: usize,
}

/// Two-instance mode families a composite declares (`pair = (fore, aft), phase = theta_s,
/// load = F_rod;`): the relative phase of `PREFIX.phase` of the two instances classifies a mode
/// as in-phase or out-of-phase, and the sum of `PREFIX.load` of both is the load on what they
/// share.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PairRoles {
    pub instances: [&'static str; 2],
    pub phase: &'static str,
    pub load: Option<&'static str>,
}

/// A diagnostic a model declares (`hint LHS > RHS, "message";`) for when no operating point
/// exists: the analyses evaluate both sides ([`Model::hint_sides`]) over the states they scanned
/// and print `message` with the values when the condition held throughout.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hint {
    /// Source text of the left-hand side, e.g. `"T"`.
    pub lhs: &'static str,
    /// `"<"`, `"<="`, `">"` or `">="`.
    pub op: &'static str,
    /// Source text of the right-hand side, e.g. `"F_drag * R_r"`.
    pub rhs: &'static str,
    pub message: &'static str,
}

impl Hint {
    /// Whether `lhs op rhs` holds.
    pub fn holds(&self, lhs: f64, rhs: f64) -> bool {
        match self.op {
            "<" => lhs < rhs,
            "<=" => lhs <= rhs,
            ">" => lhs > rhs,
            ">=" => lhs >= rhs,
            _ => false,
        }
    }
}

/// What the analyses use of a model by default: its `analysis { ... }` block. Every field is
/// optional; the analyses fall back to model-agnostic choices where a model declares nothing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AnalysisInfo {
    /// Default stability-map axes `[x, y]`.
    pub map: Option<[AxisDefault; 2]>,
    /// Default one-parameter sweep.
    pub sweep: Option<AxisDefault>,
    /// The quantity a time history analyses (spectrum, growth rate, limit cycle): an output,
    /// DOF or state name.
    pub signal: Option<&'static str>,
    /// Default time-history output columns after the states (output, DOF or state names).
    pub columns: &'static [&'static str],
    /// Two-instance mode families.
    pub pair: Option<PairRoles>,
    /// No-operating-point diagnostics, in declaration order.
    pub hints: &'static [Hint],
}

impl AnalysisInfo {
    /// A model that declares nothing.
    pub const NONE: AnalysisInfo = AnalysisInfo {
        map: None,
        sweep: None,
        signal: None,
        columns: &[],
        pair: None,
        hints: &[],
    };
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
    /// Name of the model these parameters belong to (`Model::NAME`; empty for hand-written
    /// parameter sets). A parameter file may name it (`model = "..."`).
    const MODEL: &'static str = "";
    /// Instance names of a composite model (`["fore", "aft"]`), whose tables a parameter file
    /// may contain; empty for a plain model.
    fn instances() -> &'static [&'static str] {
        &[]
    }
    /// Named values a parameter accepts besides numbers (`--set contact=partial`, or
    /// `contact = "partial"` in a parameter file): `(name, value)` pairs, empty for most
    /// parameters. A contact patch's `mode` parameter has `full` = 0 and `partial` = 1.
    fn named_values(name: &str) -> &'static [(&'static str, f64)] {
        let _ = name;
        &[]
    }
    /// Whether the parameter called `name` has a derivative: every parameter is a continuous
    /// quantity except a discrete selector, one with named values ([`ParamSet::named_values`],
    /// a contact patch's `mode`), which chooses a branch of the model and is read from the
    /// `f64` parameters only ([`Model::forces_params`]).
    fn is_differentiable(name: &str) -> bool {
        Self::named_values(name).is_empty()
    }
    /// The indices (in [`ParamSet::info`] order) of the parameters that have a derivative
    /// ([`ParamSet::is_differentiable`]).
    fn differentiable() -> Vec<usize> {
        Self::info()
            .iter()
            .enumerate()
            .filter(|(_, i)| Self::is_differentiable(i.name))
            .map(|(k, _)| k)
            .collect()
    }
    /// Every parameter's value in [`ParamSet::info`] order: the `pv` of
    /// [`Model::forces_params`].
    fn values(&self) -> Vec<f64> {
        Self::info()
            .iter()
            .map(|i| {
                self.get(i.name)
                    .unwrap_or_else(|| panic!("ParamSet::info lists `{}`, get has none", i.name))
            })
            .collect()
    }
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

    /// Whether M is diagonal. `false` when the model has consistent-mass elements (`beam ...
    /// mass = ρA`): M is then a constant symmetric matrix, [`Model::mass_matrix`], and the
    /// runtime applies M⁻¹ through its Cholesky factor instead of `1 / mass_diag`.
    const MASS_DIAGONAL: bool = true;

    /// The whole constant mass matrix M, row-major n2 × n2 (the `[M]` of Eq. 29); its diagonal
    /// is [`Model::mass_diag`]. The default is `diag(mass_diag)`, right for every model with
    /// `MASS_DIAGONAL = true`.
    fn mass_matrix(p: &Self::Params, out: &mut [f64]) {
        let n = Self::N2;
        assert_eq!(out.len(), n * n, "matrix buffer must have n2*n2 entries");
        let mut d = vec![0.0; n];
        Self::mass_diag(p, &mut d);
        out.fill(0.0);
        for (i, di) in d.into_iter().enumerate() {
            out[i * n + i] = di;
        }
    }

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

    /// Where each value of [`Model::prepare`] comes from, in its order: the `let` of the model
    /// text whose value it is, if any, and the parameters it is computed from. Empty by default.
    fn prepared_info() -> &'static [PreparedInfo] {
        &[]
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

    /// [`Model::forces`] with every parameter as a dual number: parameter `k` (in
    /// [`ParamSet::info`] order) is read as `pv[k]` (length `info().len()`), so that the
    /// infinitesimal parts of `pv` give the derivatives of `force` and `rate` in the
    /// parameters — through the K and C entries, the `let`s, the Coulomb terms and the contact
    /// integrals (full and partial, radii included). A discrete selector (a contact's `mode`,
    /// [`ParamSet::is_differentiable`] false) is read from `p` and has no derivative. With `pv`
    /// the values of `p` ([`ParamSet::values`]) and `D = f64` the results equal `forces` (the
    /// same operations in the same order). `state` may carry infinitesimal parts as well
    /// (mixed state–parameter derivatives with hyper-dual numbers). Generated by `model!`
    /// (codegen/src/emit/param_derivatives.rs).
    fn forces_params<D: DualNum<Primitive = f64> + Copy>(
        p: &Self::Params,
        pv: &[D],
        regime: Regime,
        state: &[D],
        force: &mut [D],
        rate: &mut [D],
    );

    /// The whole mass matrix M ([`Model::mass_matrix`], row-major n2 × n2) with parameter `k`
    /// read as `pv[k]`: its infinitesimal parts are ∂M/∂p. Generated by `model!`.
    fn mass_matrix_params<D: DualNum<Primitive = f64> + Copy>(
        p: &Self::Params,
        pv: &[D],
        out: &mut [D],
    );

    /// Named derived quantities at a state (length `output_info().len()`).
    fn outputs<D: DualNum<Primitive = f64> + Copy>(
        p: &Self::Params,
        regime: Regime,
        state: &[D],
        out: &mut [D],
    );

    /// What the analyses use of this model by default (its `analysis { ... }` block).
    fn analysis() -> &'static AnalysisInfo {
        &AnalysisInfo::NONE
    }

    /// Both sides of every [`AnalysisInfo::hints`] condition at a state: `out[2k]` = left,
    /// `out[2k + 1]` = right side of hint `k` (length `2 · hints.len()`).
    fn hint_sides(p: &Self::Params, regime: Regime, state: &[f64], out: &mut [f64]) {
        let _ = (p, regime, state, out);
    }

    /// Minimum over the model's contact patches of the contact stress's local compression
    /// `a − R_o·|b|` at the most-separated point of the annulus (in); negative means the rim would
    /// separate (docs/conventions.md, "The contact law is applied as written"). `None` for a model
    /// without contacts.
    fn min_contact_compression(p: &Self::Params, state: &[f64]) -> Option<f64>;

    /// Minimum over the model's contact patches of the largest local compression on the
    /// annulus, `a + R_o·|b|` (in): zero or negative means a patch has separated completely — no
    /// point of it is compressed (docs/contact.md). `None` for a model without contacts.
    fn min_peak_contact_compression(p: &Self::Params, state: &[f64]) -> Option<f64> {
        let _ = (p, state);
        None
    }

    /// Whether any contact patch applies the compression-only law with these parameters (its
    /// `mode` parameter is 1, docs/contact.md): the stress acts only where the faces are
    /// pressed together, and where the rim separates the forces come from the part of the
    /// annulus still in contact. `false` for the full-contact law (the paper's, the default).
    fn compression_only(p: &Self::Params) -> bool {
        let _ = p;
        false
    }

    /// `p` with every contact patch on the full-contact law (its `mode` parameter 0); `p`
    /// itself for a model without a `mode`. Operating-point searches under the compression-only
    /// law start from this law's points ([`crate::equilibrium::EquilibriumSolver::find_all`]).
    fn full_contact(p: &Self::Params) -> Self::Params {
        p.clone()
    }
}

/// Name and unit of state component `i` of model `M` (state layout in the module docs): the DOF
/// name for `q`, `<dof>_dot` (unit/s) for the rates `q̇`, the state's name for `z`. The one
/// naming of state components, in the runtime's messages and in every result of the analyses
/// (`?` for an index past the state).
pub fn state_component<M: Model>(i: usize) -> (String, String) {
    let (n2, dofs) = (M::N2, M::dofs());
    let dof = |k: usize| dofs.get(k).map_or(("?", ""), |d| (d.name, d.unit));
    if i < n2 {
        let (name, unit) = dof(i);
        (name.to_string(), unit.to_string())
    } else if i < 2 * n2 {
        let (name, unit) = dof(i - n2);
        (format!("{name}_dot"), format!("{unit}/s"))
    } else {
        let (name, unit) = dof(i - n2);
        (name.to_string(), unit.to_string())
    }
}

/// Name of state component `i` ([`state_component`]).
pub fn state_name<M: Model>(i: usize) -> String {
    state_component::<M>(i).0
}
