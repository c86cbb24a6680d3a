//! Results of a limit-cycle branch: its points, its special points, the operating-point branch
//! beside it, and why it ended.

use serde::Serialize;

use crate::cycles::floquet::Multiplier;
use crate::ser::ser_f64;

/// One periodic orbit of the branch.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CyclePoint {
    /// Value of the continuation parameter.
    #[serde(serialize_with = "ser_f64")]
    pub value: f64,
    /// Period (s).
    #[serde(serialize_with = "ser_f64")]
    pub period: f64,
    /// Frequency 1/period (Hz).
    #[serde(serialize_with = "ser_f64")]
    pub freq_hz: f64,
    /// Half the peak-to-peak range of the analysed signal over the orbit (its unit).
    #[serde(serialize_with = "ser_f64")]
    pub amplitude: f64,
    /// Largest, smallest and mean value of the signal over the orbit.
    #[serde(serialize_with = "ser_f64")]
    pub signal_max: f64,
    #[serde(serialize_with = "ser_f64")]
    pub signal_min: f64,
    #[serde(serialize_with = "ser_f64")]
    pub signal_mean: f64,
    /// Largest |μ| of the nontrivial Floquet multipliers.
    #[serde(serialize_with = "ser_f64")]
    pub max_multiplier: f64,
    /// Orbitally stable (`true`), unstable (`false`) or within the tolerance of the unit circle
    /// (`null`, [`crate::cycles::floquet::FLOQUET_TOL`]).
    pub stable: Option<bool>,
    /// The trivial multiplier (≈ 1; its distance from 1 is the discretization's).
    pub trivial_multiplier: Multiplier,
    /// The nontrivial multipliers, largest |μ| first.
    pub multipliers: Vec<Multiplier>,
    /// RK4 steps per period of the shooting.
    pub steps_per_period: u64,
    /// Stiffness along the orbit (1/s): what sets the step ([`crate::cycles::orbit`]).
    #[serde(serialize_with = "ser_f64")]
    pub stiffness: f64,
    /// Newton iterations of the corrector.
    pub newton_iterations: usize,
    /// 1-norm condition number of the scaled Newton matrix.
    #[serde(serialize_with = "ser_f64")]
    pub condition: f64,
    /// Periodicity defect of one integrated period, `max_i |φ_T(x0)_i − x0_i| / σ_i` (σ the
    /// component's range over the orbit).
    #[serde(serialize_with = "ser_f64")]
    pub defect: f64,
    /// Part of a contact annulus separates during the cycle.
    pub rim_separation: bool,
    /// A contact patch separates completely during the cycle.
    pub full_separation: bool,
    /// The orbit's state at t = 0 (on the phase condition's section), by name.
    pub state: Vec<(String, f64)>,
}

/// What kind of special point.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum SpecialKind {
    /// The branch's start or end on an equilibrium (amplitude → 0).
    Hopf,
    /// The parameter turns back (a real multiplier through +1).
    Fold,
    /// A real multiplier through −1.
    PeriodDoubling,
    /// A complex pair of multipliers through the unit circle.
    NeimarkSacker,
    /// A real multiplier through +1 without the parameter turning back.
    BranchPoint,
}

impl SpecialKind {
    /// The name in tables and JSON.
    pub fn name(self) -> &'static str {
        match self {
            SpecialKind::Hopf => "hopf",
            SpecialKind::Fold => "fold",
            SpecialKind::PeriodDoubling => "period_doubling",
            SpecialKind::NeimarkSacker => "neimark_sacker",
            SpecialKind::BranchPoint => "branch_point",
        }
    }
}

/// A located bifurcation of the branch.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpecialPoint {
    pub kind: SpecialKind,
    /// The cycle there (for a Hopf point: amplitude 0, the period 2π/ω).
    pub point: CyclePoint,
    /// Index of the branch point after which it lies.
    pub after: usize,
    /// How it was located (bisection steps and the interval left).
    pub located: String,
}

/// One operating point beside the branch (the primary operating point at a parameter value).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct EquilibriumPoint {
    #[serde(serialize_with = "ser_f64")]
    pub value: f64,
    /// The analysed signal at the operating point.
    #[serde(serialize_with = "ser_f64")]
    pub signal: f64,
    /// Stable in the equations the cycles solve (`Regime::Nonlinear`: the regularized Coulomb
    /// terms act as their tanh slopes); `null` when undetermined.
    pub stable: Option<bool>,
    /// Stable in the linearization of Sec. IV.B (`Regime::Linearized`, the maps' and sweeps'
    /// verdict).
    pub linearized_stable: Option<bool>,
}

/// A limit-cycle branch.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CycleBranch {
    /// The continuation parameter and the range it was followed in.
    pub param: String,
    pub range: (f64, f64),
    /// Name and unit of the analysed signal.
    pub signal: String,
    pub signal_unit: String,
    /// How the branch started (`hopf` or `orbit`) and at which parameter value.
    pub start: String,
    #[serde(serialize_with = "ser_f64")]
    pub start_value: f64,
    /// Shooting segments.
    pub segments: usize,
    /// The branch points in continuation order.
    pub points: Vec<CyclePoint>,
    pub special_points: Vec<SpecialPoint>,
    /// The primary operating point along the range.
    pub operating_points: Vec<EquilibriumPoint>,
    /// Why the continuation ended.
    pub stop: String,
    /// Remarks (steps refused and retried, stiffness).
    pub notes: Vec<String>,
}

impl CycleBranch {
    /// (points, stable, unstable).
    pub fn counts(&self) -> (usize, usize, usize) {
        let stable = self
            .points
            .iter()
            .filter(|p| p.stable == Some(true))
            .count();
        let unstable = self
            .points
            .iter()
            .filter(|p| p.stable == Some(false))
            .count();
        (self.points.len(), stable, unstable)
    }
}
