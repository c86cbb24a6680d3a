//! Hand-written `impl Model` test models, written the way generated code is (generic force code
//! over `D: DualNum<Primitive = f64> + Copy`, `x * c` rather than `c * x`, constants through
//! `D::from`), each with known analytic results.
#![allow(dead_code, clippy::needless_range_loop)]

use num_dual::DualNum;
use serde::{Deserialize, Serialize};
use squeal_runtime::{
    Constraint, DofInfo, DofKind, Model, OutputInfo, ParamInfo, ParamSet, Regime,
};

/// splitmix64 PRNG (deterministic tests).
pub struct Rng(pub u64);
impl Rng {
    pub fn next_u64(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }
    /// Uniform in [0, 1).
    pub fn uniform(&mut self) -> f64 {
        (self.next_u64() >> 11) as f64 / (1u64 << 53) as f64
    }
    /// Uniform in [a, b).
    pub fn range(&mut self, a: f64, b: f64) -> f64 {
        a + (b - a) * self.uniform()
    }
}

macro_rules! param_set {
    ($name:ident { $($field:ident : $unit:literal = $default:expr, $cons:ident, $doc:literal;)* }
     check |$s:ident| $check:block) => {
        #[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
        #[allow(non_snake_case)]
        pub struct $name { $(pub $field: f64,)* }
        impl Default for $name {
            fn default() -> Self { $name { $($field: $default,)* } }
        }
        impl ParamSet for $name {
            fn info() -> &'static [ParamInfo] {
                &[$(ParamInfo { name: stringify!($field), unit: $unit, doc: $doc,
                    default: $default, constraint: Constraint::$cons },)*]
            }
            fn get(&self, name: &str) -> Option<f64> {
                match name { $(stringify!($field) => Some(self.$field),)* _ => None }
            }
            fn get_mut(&mut self, name: &str) -> Option<&mut f64> {
                match name { $(stringify!($field) => Some(&mut self.$field),)* _ => None }
            }
            fn validate(&self) -> Result<(), Vec<String>> {
                let mut v = Vec::new();
                $(
                    let x = self.$field;
                    let ok = match Constraint::$cons {
                        Constraint::Finite => x.is_finite(),
                        Constraint::Positive => x.is_finite() && x > 0.0,
                        Constraint::NonNegative => x.is_finite() && x >= 0.0,
                    };
                    if !ok {
                        v.push(format!("{} = {} violates {:?}", stringify!($field), x, Constraint::$cons));
                    }
                )*
                let $s = self;
                let extra: Vec<String> = $check;
                v.extend(extra);
                if v.is_empty() { Ok(()) } else { Err(v) }
            }
        }
    };
}

// ---------------------------------------------------------------------------------------------
// 1. Damped chain of 3 equal masses between two walls, stiffness-proportional damping:
//    M = m I, K = k L, C = c L, L = tridiag(−1, 2, −1). Modal frequencies ω_j² = (k/m) μ_j with
//    μ_j = 4 sin²(jπ/8), j = 1..3, and λ² + (c/m) μ_j λ + (k/m) μ_j = 0. A constant force f0 on
//    mass 0 gives the operating point q = (K)⁻¹ f0 e0.
param_set!(ChainParams {
    m: "lb*s^2/in" = 0.5, Positive, "mass";
    k: "lb/in" = 2.0e5, Positive, "spring";
    c: "lb*s/in" = 20.0, NonNegative, "damper";
    f0: "lb" = 100.0, Finite, "force on mass 0";
} check |_p| { Vec::new() });

pub struct Chain;

static CHAIN_DOFS: [DofInfo; 3] = [
    DofInfo {
        name: "q0",
        kind: DofKind::Translation,
        unit: "in",
        doc: "mass 0",
    },
    DofInfo {
        name: "q1",
        kind: DofKind::Translation,
        unit: "in",
        doc: "mass 1",
    },
    DofInfo {
        name: "q2",
        kind: DofKind::Translation,
        unit: "in",
        doc: "mass 2",
    },
];

impl Chain {
    pub fn laplacian() -> [[f64; 3]; 3] {
        [[2.0, -1.0, 0.0], [-1.0, 2.0, -1.0], [0.0, -1.0, 2.0]]
    }
    /// The exact eigenvalues (6, complex pairs) for parameters `p`.
    pub fn exact_eigenvalues(p: &ChainParams) -> Vec<(f64, f64)> {
        let mut out = Vec::new();
        for j in 1..=3 {
            let mu = 4.0 * (j as f64 * std::f64::consts::PI / 8.0).sin().powi(2);
            let b = p.c / p.m * mu;
            let w2 = p.k / p.m * mu;
            let disc = b * b / 4.0 - w2;
            if disc < 0.0 {
                out.push((-b / 2.0, (-disc).sqrt()));
                out.push((-b / 2.0, -(-disc).sqrt()));
            } else {
                out.push((-b / 2.0 + disc.sqrt(), 0.0));
                out.push((-b / 2.0 - disc.sqrt(), 0.0));
            }
        }
        out
    }
}

impl Model for Chain {
    type Params = ChainParams;
    const NAME: &'static str = "chain";
    const DOC: &'static str = "3-mass damped chain";
    const N2: usize = 3;
    const N1: usize = 0;
    fn dofs() -> &'static [DofInfo] {
        &CHAIN_DOFS
    }
    fn output_info() -> &'static [OutputInfo] {
        &[]
    }
    fn default_toml() -> Option<&'static str> {
        None
    }
    fn initial_state(_p: &ChainParams, state: &mut [f64]) {
        state.fill(0.0);
    }
    fn mass_diag(p: &ChainParams, out: &mut [f64]) {
        out.fill(p.m);
    }
    fn stiffness_matrix(p: &ChainParams, out: &mut [f64]) {
        let l = Self::laplacian();
        for i in 0..3 {
            for j in 0..3 {
                out[i * 3 + j] = p.k * l[i][j];
            }
        }
    }
    fn damping_matrix(p: &ChainParams, out: &mut [f64]) {
        let l = Self::laplacian();
        for i in 0..3 {
            for j in 0..3 {
                out[i * 3 + j] = p.c * l[i][j];
            }
        }
    }
    fn forces<D: DualNum<Primitive = f64> + Copy>(
        p: &ChainParams,
        _regime: Regime,
        s: &[D],
        force: &mut [D],
        _rate: &mut [D],
    ) {
        let (q0, q1, q2, v0, v1, v2) = (s[0], s[1], s[2], s[3], s[4], s[5]);
        force[0] = -(q0 * 2.0 - q1) * p.k - (v0 * 2.0 - v1) * p.c + D::from(p.f0);
        force[1] = -(q1 * 2.0 - q0 - q2) * p.k - (v1 * 2.0 - v0 - v2) * p.c;
        force[2] = -(q2 * 2.0 - q1) * p.k - (v2 * 2.0 - v1) * p.c;
    }
    fn outputs<D: DualNum<Primitive = f64> + Copy>(
        _p: &ChainParams,
        _regime: Regime,
        _s: &[D],
        _out: &mut [D],
    ) {
    }
    fn min_contact_compression(_p: &ChainParams, _s: &[f64]) -> Option<f64> {
        None
    }
}

// ---------------------------------------------------------------------------------------------
// 2. Two second-order DOFs + one first-order state with two known operating points:
//      m0 q0'' = P − k0 q0 − c0 q0' − mu N sgn(q0')        (Coulomb term: tanh / C_eq)
//      m1 q1'' = −k1 q1 − c1 q1' + g q0 z
//      I  z'   = kap q0 − z (2 − z)
//    q0* = P/k0;  z* = 1 ± sqrt(1 − kap q0*)  (= 0.5 and 1.5 by default);  q1* = g q0* z*/k1.
//    Contact compression a − R |b| with a = d − q1: compressive only on the z = 0.5 branch.
param_set!(TwoRootParams {
    m0: "lb*s^2/in" = 1.0, Positive, "mass 0";
    m1: "lb*s^2/in" = 2.0, Positive, "mass 1";
    k0: "lb/in" = 1000.0, Positive, "spring 0";
    k1: "lb/in" = 500.0, Positive, "spring 1";
    c0: "lb*s/in" = 2.0, NonNegative, "damper 0";
    c1: "lb*s/in" = 3.0, NonNegative, "damper 1";
    P: "lb" = 750.0, Finite, "force on q0";
    g: "lb/in" = 400.0, Finite, "coupling";
    kap: "1/in" = 1.0, Finite, "state gain";
    I: "s" = 0.1, Positive, "state time constant";
    mu: "-" = 0.1, NonNegative, "Coulomb coefficient";
    N: "lb" = 10.0, NonNegative, "Coulomb normal load";
    v_eps: "in/s" = 0.01, Positive, "regularization";
    C_eq: "lb*s/in" = 4.0, NonNegative, "equivalent damper";
    d: "in" = 0.5, Finite, "contact gap";
    z0: "-" = 1.4, Finite, "initial z";
} check |p| {
    if p.kap * p.P / p.k0 > 1.0 { vec!["kap P/k0 > 1: no operating point".to_string()] } else { Vec::new() }
});

pub struct TwoRoot;

static TWOROOT_DOFS: [DofInfo; 3] = [
    DofInfo {
        name: "q0",
        kind: DofKind::Translation,
        unit: "in",
        doc: "",
    },
    DofInfo {
        name: "q1",
        kind: DofKind::Translation,
        unit: "in",
        doc: "",
    },
    DofInfo {
        name: "z",
        kind: DofKind::FirstOrder,
        unit: "-",
        doc: "",
    },
];

impl TwoRoot {
    /// The two exact operating points (full states), lower z first.
    pub fn exact_points(p: &TwoRootParams) -> [[f64; 5]; 2] {
        let q0 = p.P / p.k0;
        let r = (1.0 - p.kap * q0).sqrt();
        let mk = |z: f64| [q0, p.g * q0 * z / p.k1, 0.0, 0.0, z];
        [mk(1.0 - r), mk(1.0 + r)]
    }
}

impl Model for TwoRoot {
    type Params = TwoRootParams;
    const NAME: &'static str = "two_root";
    const DOC: &'static str = "two operating points";
    const N2: usize = 2;
    const N1: usize = 1;
    fn dofs() -> &'static [DofInfo] {
        &TWOROOT_DOFS
    }
    fn output_info() -> &'static [OutputInfo] {
        static O: [OutputInfo; 1] = [OutputInfo {
            name: "a",
            unit: "in",
            doc: "compression",
        }];
        &O
    }
    fn default_toml() -> Option<&'static str> {
        None
    }
    fn initial_state(p: &TwoRootParams, state: &mut [f64]) {
        state.fill(0.0);
        state[4] = p.z0;
    }
    fn mass_diag(p: &TwoRootParams, out: &mut [f64]) {
        out[0] = p.m0;
        out[1] = p.m1;
    }
    fn stiffness_matrix(p: &TwoRootParams, out: &mut [f64]) {
        out.copy_from_slice(&[p.k0, 0.0, 0.0, p.k1]);
    }
    fn damping_matrix(p: &TwoRootParams, out: &mut [f64]) {
        out.copy_from_slice(&[p.c0, 0.0, 0.0, p.c1]);
    }
    fn forces<D: DualNum<Primitive = f64> + Copy>(
        p: &TwoRootParams,
        regime: Regime,
        s: &[D],
        force: &mut [D],
        rate: &mut [D],
    ) {
        let (q0, q1, v0, v1, z) = (s[0], s[1], s[2], s[3], s[4]);
        let coulomb = match regime {
            Regime::Nonlinear => (v0 * (1.0 / p.v_eps)).tanh() * (p.mu * p.N),
            Regime::Linearized => v0 * p.C_eq,
        };
        force[0] = D::from(p.P) - q0 * p.k0 - v0 * p.c0 - coulomb;
        force[1] = -q1 * p.k1 - v1 * p.c1 + q0 * z * p.g;
        rate[0] = (q0 * p.kap - z * (D::from(2.0) - z)) * (1.0 / p.I);
    }
    fn outputs<D: DualNum<Primitive = f64> + Copy>(
        p: &TwoRootParams,
        _regime: Regime,
        s: &[D],
        out: &mut [D],
    ) {
        out[0] = D::from(p.d) - s[1];
    }
    fn min_contact_compression(p: &TwoRootParams, s: &[f64]) -> Option<f64> {
        Some(p.d - s[1])
    }
}

// ---------------------------------------------------------------------------------------------
// 3. Oscillator with a first-order lag state (block triangular, eigenvalues known exactly):
//      m q'' = −k q − c q'       ;  tau z' = q − z
//    λ = (−c ± sqrt(c² − 4 m k)) / 2m  and  λ = −1/tau.  c may be negative (an unstable linear
//    model for growth-rate tests).
param_set!(LagParams {
    m: "lb*s^2/in" = 0.2, Positive, "mass";
    k: "lb/in" = 8.0e4, Positive, "spring";
    c: "lb*s/in" = 1.0, Finite, "damper (may be negative)";
    tau: "s" = 0.01, Positive, "lag time constant";
} check |_p| { Vec::new() });

pub struct Lag;

static LAG_DOFS: [DofInfo; 2] = [
    DofInfo {
        name: "q",
        kind: DofKind::Translation,
        unit: "in",
        doc: "",
    },
    DofInfo {
        name: "z",
        kind: DofKind::FirstOrder,
        unit: "in",
        doc: "",
    },
];

impl Lag {
    pub fn exact_eigenvalues(p: &LagParams) -> [(f64, f64); 3] {
        let disc = p.c * p.c - 4.0 * p.m * p.k;
        assert!(disc < 0.0);
        let (re, im) = (-p.c / (2.0 * p.m), (-disc).sqrt() / (2.0 * p.m));
        [(re, im), (re, -im), (-1.0 / p.tau, 0.0)]
    }
}

impl Model for Lag {
    type Params = LagParams;
    const NAME: &'static str = "lag";
    const DOC: &'static str = "oscillator with a first-order lag";
    const N2: usize = 1;
    const N1: usize = 1;
    fn dofs() -> &'static [DofInfo] {
        &LAG_DOFS
    }
    fn output_info() -> &'static [OutputInfo] {
        &[]
    }
    fn default_toml() -> Option<&'static str> {
        None
    }
    fn initial_state(_p: &LagParams, state: &mut [f64]) {
        state.fill(0.0);
    }
    fn mass_diag(p: &LagParams, out: &mut [f64]) {
        out[0] = p.m;
    }
    fn stiffness_matrix(p: &LagParams, out: &mut [f64]) {
        out[0] = p.k;
    }
    fn damping_matrix(p: &LagParams, out: &mut [f64]) {
        out[0] = p.c;
    }
    fn forces<D: DualNum<Primitive = f64> + Copy>(
        p: &LagParams,
        _regime: Regime,
        s: &[D],
        force: &mut [D],
        rate: &mut [D],
    ) {
        force[0] = -s[0] * p.k - s[1] * p.c;
        rate[0] = (s[0] - s[2]) * (1.0 / p.tau);
    }
    fn outputs<D: DualNum<Primitive = f64> + Copy>(
        _p: &LagParams,
        _regime: Regime,
        _s: &[D],
        _out: &mut [D],
    ) {
    }
    fn min_contact_compression(_p: &LagParams, _s: &[f64]) -> Option<f64> {
        None
    }
}

// ---------------------------------------------------------------------------------------------
// 4. Forced Duffing oscillator with the phase as a first-order state (autonomous form):
//      m q'' = −c q' − k q − k3 q³ + f cos(w θ) ,   θ' = 1
param_set!(DuffingParams {
    m: "lb*s^2/in" = 1.0, Positive, "mass";
    c: "lb*s/in" = 0.3, NonNegative, "damper";
    k: "lb/in" = 40.0, Positive, "spring";
    k3: "lb/in^3" = 25.0, Finite, "cubic spring";
    f: "lb" = 8.0, Finite, "forcing amplitude";
    w: "rad/s" = 5.0, Finite, "forcing frequency";
} check |_p| { Vec::new() });

pub struct Duffing;

static DUFFING_DOFS: [DofInfo; 2] = [
    DofInfo {
        name: "q",
        kind: DofKind::Translation,
        unit: "in",
        doc: "",
    },
    DofInfo {
        name: "theta",
        kind: DofKind::FirstOrder,
        unit: "s",
        doc: "time/phase",
    },
];

impl Model for Duffing {
    type Params = DuffingParams;
    const NAME: &'static str = "duffing";
    const DOC: &'static str = "forced Duffing oscillator";
    const N2: usize = 1;
    const N1: usize = 1;
    fn dofs() -> &'static [DofInfo] {
        &DUFFING_DOFS
    }
    fn output_info() -> &'static [OutputInfo] {
        &[]
    }
    fn default_toml() -> Option<&'static str> {
        None
    }
    fn initial_state(_p: &DuffingParams, state: &mut [f64]) {
        state.fill(0.0);
        state[0] = 1.0;
    }
    fn mass_diag(p: &DuffingParams, out: &mut [f64]) {
        out[0] = p.m;
    }
    fn stiffness_matrix(p: &DuffingParams, out: &mut [f64]) {
        out[0] = p.k;
    }
    fn damping_matrix(p: &DuffingParams, out: &mut [f64]) {
        out[0] = p.c;
    }
    fn forces<D: DualNum<Primitive = f64> + Copy>(
        p: &DuffingParams,
        _regime: Regime,
        s: &[D],
        force: &mut [D],
        rate: &mut [D],
    ) {
        let q = s[0];
        force[0] = -s[1] * p.c - q * p.k - q * q * q * p.k3 + (s[2] * p.w).cos() * p.f;
        rate[0] = D::from(1.0);
    }
    fn outputs<D: DualNum<Primitive = f64> + Copy>(
        _p: &DuffingParams,
        _regime: Regime,
        _s: &[D],
        _out: &mut [D],
    ) {
    }
    fn min_contact_compression(_p: &DuffingParams, _s: &[f64]) -> Option<f64> {
        None
    }
}

/// Central finite-difference Jacobian of `f` (for verification).
pub fn fd_jacobian(f: &mut dyn FnMut(&[f64], &mut [f64]), x: &[f64], m: usize) -> Vec<f64> {
    let n = x.len();
    let mut jac = vec![0.0; m * n];
    let (mut fp, mut fm) = (vec![0.0; m], vec![0.0; m]);
    let mut xp = x.to_vec();
    for j in 0..n {
        let h = 1e-6 * x[j].abs().max(1.0);
        xp[j] = x[j] + h;
        f(&xp, &mut fp);
        xp[j] = x[j] - h;
        f(&xp, &mut fm);
        xp[j] = x[j];
        for i in 0..m {
            jac[i * n + j] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    jac
}

// ---------------------------------------------------------------------------------------------
// 5. A 17-state model of the single-wheel model's size (8 second-order DOFs + 1 first-order
//    state) for benchmarks and size-dependent tests: a chain of 8 masses with mixed-unit
//    stiffnesses, a cubic contact between DOFs 0 and 3, a regularized Coulomb term on DOF 2 and
//    a first-order state driven by DOF 0 acting back on DOF 7.
param_set!(Chain8Params {
    k: "lb/in" = 2.0e5, Positive, "base stiffness";
    c: "lb*s/in" = 15.0, NonNegative, "base damping";
    k3: "lb/in^3" = 9.0e5, Finite, "cubic contact";
    f0: "lb" = 6000.0, Finite, "applied force on DOF 0";
    mu_n: "lb" = 50.0, NonNegative, "Coulomb force";
    v_eps: "in/s" = 0.01, Positive, "regularization";
    c_eq: "lb*s/in" = 5.0, NonNegative, "equivalent damper";
    tau: "s" = 0.05, Positive, "state time constant";
    g: "lb" = 100.0, Finite, "state feedback";
} check |_p| { Vec::new() });

pub struct Chain8;

static CHAIN8_DOFS: [DofInfo; 9] = [
    DofInfo {
        name: "d0",
        kind: DofKind::Translation,
        unit: "in",
        doc: "",
    },
    DofInfo {
        name: "d1",
        kind: DofKind::Rotation,
        unit: "rad",
        doc: "",
    },
    DofInfo {
        name: "d2",
        kind: DofKind::Rotation,
        unit: "rad",
        doc: "",
    },
    DofInfo {
        name: "d3",
        kind: DofKind::Translation,
        unit: "in",
        doc: "",
    },
    DofInfo {
        name: "d4",
        kind: DofKind::Rotation,
        unit: "rad",
        doc: "",
    },
    DofInfo {
        name: "d5",
        kind: DofKind::Translation,
        unit: "in",
        doc: "",
    },
    DofInfo {
        name: "d6",
        kind: DofKind::Rotation,
        unit: "rad",
        doc: "",
    },
    DofInfo {
        name: "d7",
        kind: DofKind::Translation,
        unit: "in",
        doc: "",
    },
    DofInfo {
        name: "z",
        kind: DofKind::FirstOrder,
        unit: "rad/s",
        doc: "",
    },
];

/// Masses (lb·s²/in or lb·in·s²) and stiffness multipliers of Chain8 (mixed scales).
pub const CHAIN8_MASS: [f64; 8] = [0.2, 8.5, 15.5, 0.3, 10.0, 2.0, 170.0, 0.45];
pub const CHAIN8_KMUL: [f64; 9] = [1.0, 10.0, 144.0, 50.0, 5.0, 20.0, 2000.0, 25.0, 1.0];

impl Model for Chain8 {
    type Params = Chain8Params;
    const NAME: &'static str = "chain8";
    const DOC: &'static str = "17-state benchmark model";
    const N2: usize = 8;
    const N1: usize = 1;
    fn dofs() -> &'static [DofInfo] {
        &CHAIN8_DOFS
    }
    fn output_info() -> &'static [OutputInfo] {
        &[]
    }
    fn default_toml() -> Option<&'static str> {
        None
    }
    fn initial_state(_p: &Chain8Params, state: &mut [f64]) {
        state.fill(0.0);
    }
    fn mass_diag(_p: &Chain8Params, out: &mut [f64]) {
        out.copy_from_slice(&CHAIN8_MASS);
    }
    fn stiffness_matrix(p: &Chain8Params, out: &mut [f64]) {
        out.fill(0.0);
        // spring i connects DOF i−1 and i (ground at both ends: springs 0 and 8)
        for s in 0..9 {
            let ks = p.k * CHAIN8_KMUL[s];
            let (a, b) = (s.checked_sub(1), if s < 8 { Some(s) } else { None });
            for (i, si) in [(a, 1.0), (b, -1.0)] {
                for (j, sj) in [(a, 1.0), (b, -1.0)] {
                    if let (Some(i), Some(j)) = (i, j) {
                        out[i * 8 + j] += ks * si * sj;
                    }
                }
            }
        }
    }
    fn damping_matrix(p: &Chain8Params, out: &mut [f64]) {
        Self::stiffness_matrix(p, out);
        for v in out.iter_mut() {
            *v *= p.c / p.k;
        }
    }
    fn forces<D: DualNum<Primitive = f64> + Copy>(
        p: &Chain8Params,
        regime: Regime,
        s: &[D],
        force: &mut [D],
        rate: &mut [D],
    ) {
        let c_over_k = p.c / p.k;
        for f in force.iter_mut() {
            *f = D::from(0.0);
        }
        for sp in 0..9 {
            let ks = p.k * CHAIN8_KMUL[sp];
            let left = if sp > 0 { s[sp - 1] } else { D::from(0.0) };
            let right = if sp < 8 { s[sp] } else { D::from(0.0) };
            let vl = if sp > 0 { s[8 + sp - 1] } else { D::from(0.0) };
            let vr = if sp < 8 { s[8 + sp] } else { D::from(0.0) };
            // tension of spring sp (stretch = left − right)
            let t = (left - right) * ks + (vl - vr) * (ks * c_over_k);
            if sp > 0 {
                force[sp - 1] -= t;
            }
            if sp < 8 {
                force[sp] += t;
            }
        }
        let a = s[0] - s[3];
        let contact = a * a * a * p.k3;
        force[0] += D::from(p.f0) - contact;
        force[3] += contact;
        let coulomb = match regime {
            Regime::Nonlinear => (s[10] * (1.0 / p.v_eps)).tanh() * p.mu_n,
            Regime::Linearized => s[10] * p.c_eq,
        };
        force[2] -= coulomb;
        force[7] += s[16] * p.g;
        rate[0] = (s[0] * 1000.0 - s[16]) * (1.0 / p.tau);
    }
    fn outputs<D: DualNum<Primitive = f64> + Copy>(
        _p: &Chain8Params,
        _regime: Regime,
        _s: &[D],
        _out: &mut [D],
    ) {
    }
    fn min_contact_compression(_p: &Chain8Params, s: &[f64]) -> Option<f64> {
        Some(s[0] - s[3])
    }
}
