//! Mode families of a model made of two instances of one sub-model, as the model declares them
//! (`analysis { pair = (A, B), phase = DOF, load = OUTPUT; }`, [`squeal_runtime::PairRoles`]).
//!
//! For the fore-aft wheel pair (paper Sec. I.B) flight tests show an *in-phase* squeal mode (both
//! brakes and axles move together, the rod loads add up on the centre lug, 140–160 Hz) and an
//! *out-of-phase* one (the brakes move against each other, the rod loads cancel at the lug,
//! 180–250 Hz); the model text names the brake torsion as the phase DOF and the rod load as the
//! load.
//!
//! For a mode with complex state eigenvector `v` the family follows from the relative phase of
//! the two instances' phase DOF:
//!
//! ```text
//! Δφ = arg(v[B.phase] / v[A.phase])  ∈ (−180°, 180°]
//! in-phase      |Δφ| < 90°        out-of-phase  |Δφ| ≥ 90°
//! ```
//!
//! unless one instance hardly moves (`min/max` of the two |v[·.phase]| below
//! [`LOCALIZED_RATIO`]): then the mode is *localized* on the other. The loads are linear in the
//! state at an operating point, `F̂_k = ∇F_k · v` (gradients from dual numbers,
//! [`output_gradient`]), and the load on what the instances share is `|F̂_A + F̂_B|`.
//! Amplitudes are per unit mode amplitude: `v` scaled so that its largest displacement component
//! (second-order DOFs, each in its own unit, in or rad) has modulus 1.

use serde::Serialize;
use squeal_runtime::eigen::C64;
use squeal_runtime::num_dual::Dual64;
use squeal_runtime::{Model, PairRoles, Regime};

use crate::mode_shape::mode_shape;
use crate::operating_point::Engine;
use crate::stability::Eigen;

/// Below this ratio of the smaller to the larger phase-DOF amplitude the mode is localized on
/// one instance.
pub const LOCALIZED_RATIO: f64 = 0.1;

/// Family of a mode of a two-instance model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize)]
pub enum Family {
    /// The two instances' phase DOFs within ±90° of each other (the loads add).
    InPhase,
    /// The two phase DOFs more than 90° apart (the loads cancel).
    OutOfPhase,
    /// Only one instance takes part (index 0 = the first instance, 1 = the second).
    Localized(usize),
}

impl Family {
    /// Label of a mode: `in-phase`, `out-of-phase`, `INSTANCE-only`.
    pub fn label(&self, instances: [&str; 2]) -> String {
        match self {
            Family::InPhase => "in-phase".into(),
            Family::OutOfPhase => "out-of-phase".into(),
            Family::Localized(k) => format!("{}-only", instances[*k]),
        }
    }

    /// Label of a map point: `in-phase`, `out-of-phase`, `localized`.
    pub fn grid_label(&self) -> &'static str {
        match self {
            Family::InPhase => "in-phase",
            Family::OutOfPhase => "out-of-phase",
            Family::Localized(_) => "localized",
        }
    }
}

/// Classification of one mode.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct FamilyInfo {
    pub family: Family,
    /// [`Family::label`] with the model's instance names.
    pub label: String,
    /// Name of the phase DOF (without the instance prefix), as the model declares it.
    pub phase_dof: &'static str,
    /// Phase of the second instance's phase DOF relative to the first's (deg, in (−180, 180]).
    pub phase_deg: f64,
    /// |v[phase DOF]| of each instance per unit mode amplitude (its unit).
    pub phase_amplitude: [f64; 2],
    /// The instances' loads and the shared load, when the model declares a load.
    pub loads: Option<SharedLoad>,
}

/// Load amplitudes of a mode (per unit mode amplitude).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SharedLoad {
    /// The load's name (without the instance prefix) and unit, as the model declares them.
    pub name: &'static str,
    pub unit: &'static str,
    /// |F̂| of each instance (the load's unit).
    pub each: [f64; 2],
    /// Phase of the second load relative to the first (deg, in (−180, 180]).
    pub phase_deg: f64,
    /// |F̂_A + F̂_B|: the load amplitude on what the instances share (for the wheel pair, the
    /// centre lug, Eq. 28).
    pub shared: f64,
    /// `shared / (|F̂_A| + |F̂_B|)` in [0, 1]: 1 when the loads add, 0 when they cancel (0 when
    /// both are zero).
    pub ratio: f64,
}

/// Invalid input of a classification.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FamilyError {
    #[error("the model has no DOF `{0}` (the phase DOF of an instance of its declared pair)")]
    MissingDof(String),
    #[error("the model has no output `{0}` (the load of an instance of its declared pair)")]
    MissingOutput(String),
    #[error("{what} has length {got}, expected {expected}")]
    Length {
        what: &'static str,
        got: usize,
        expected: usize,
    },
    #[error("the eigenvector has no non-zero finite displacement component")]
    ZeroMode,
}

fn wrap_deg(x: f64) -> f64 {
    let mut d = x.to_degrees();
    if d <= -180.0 {
        d += 360.0;
    }
    if d > 180.0 {
        d -= 360.0;
    }
    d
}

/// Phase of `b` relative to `a` (deg, (−180, 180]); 0 if either is zero.
fn rel_phase(a: C64, b: C64) -> f64 {
    if a.norm() == 0.0 || b.norm() == 0.0 {
        0.0
    } else {
        wrap_deg((b / a).arg())
    }
}

/// Classify the mode with state eigenvector `v` (length `2·n2 + n1`) of a model whose
/// `dof_names` (the `n2` second-order DOFs, then the `n1` first-order states, as
/// [`Model::dofs`]) contain `INSTANCE.phase` for both instances of `roles`. `load_gradients`,
/// if given, are the gradients of the two instances' loads with respect to the state (length of
/// `v`, e.g. from [`output_gradient`]).
/// `load_unit` is the unit of the loads (for [`SharedLoad::unit`]).
pub fn classify(
    v: &[C64],
    dof_names: &[&str],
    roles: &PairRoles,
    load_gradients: Option<([&[f64]; 2], &'static str)>,
) -> Result<FamilyInfo, FamilyError> {
    // n_state = 2 n2 + n1 and names = n2 + n1  =>  n2 = n_state − names
    let n2 = v
        .len()
        .checked_sub(dof_names.len())
        .filter(|n2| *n2 <= dof_names.len())
        .ok_or(FamilyError::Length {
            what: "the eigenvector",
            got: v.len(),
            expected: 2 * dof_names.len(),
        })?;
    let scale = v[..n2]
        .iter()
        .filter(|z| z.re.is_finite() && z.im.is_finite())
        .map(|z| z.norm())
        .fold(0.0, f64::max);
    if scale == 0.0 {
        return Err(FamilyError::ZeroMode);
    }
    let component = |inst: &str| -> Result<C64, FamilyError> {
        let name = format!("{inst}.{}", roles.phase);
        let i = dof_names[..n2]
            .iter()
            .position(|n| *n == name)
            .ok_or(FamilyError::MissingDof(name))?;
        Ok(v[i] / scale)
    };
    let (ta, tb) = (
        component(roles.instances[0])?,
        component(roles.instances[1])?,
    );
    let amp = [ta.norm(), tb.norm()];
    let phase = rel_phase(ta, tb);
    let (lo, hi) = (amp[0].min(amp[1]), amp[0].max(amp[1]));
    let family = if hi == 0.0 || lo < LOCALIZED_RATIO * hi {
        Family::Localized(usize::from(amp[1] > amp[0]))
    } else if phase.abs() < 90.0 {
        Family::InPhase
    } else {
        Family::OutOfPhase
    };
    let loads = match load_gradients {
        None => None,
        Some((g, unit)) => {
            let mut f = [C64::new(0.0, 0.0); 2];
            for (k, gk) in g.iter().enumerate() {
                if gk.len() != v.len() {
                    return Err(FamilyError::Length {
                        what: "a load gradient",
                        got: gk.len(),
                        expected: v.len(),
                    });
                }
                f[k] = gk
                    .iter()
                    .zip(v)
                    .map(|(g, z)| z * *g)
                    .fold(C64::new(0.0, 0.0), |s, x| s + x)
                    / scale;
            }
            let each = [f[0].norm(), f[1].norm()];
            let shared = (f[0] + f[1]).norm();
            let sum = each[0] + each[1];
            Some(SharedLoad {
                name: roles.load.unwrap_or(""),
                unit,
                each,
                phase_deg: rel_phase(f[0], f[1]),
                shared,
                ratio: if sum > 0.0 { shared / sum } else { 0.0 },
            })
        }
    };
    Ok(FamilyInfo {
        family,
        label: family.label(roles.instances),
        phase_dof: roles.phase,
        phase_deg: phase,
        phase_amplitude: amp,
        loads,
    })
}

/// Gradient of model output `name` with respect to the state at `state` (exact, one
/// dual-number pass per state component): the linearization `δF = ∇F · δs` that turns a mode
/// shape into load amplitudes.
pub fn output_gradient<M: Model>(
    p: &M::Params,
    regime: Regime,
    state: &[f64],
    name: &str,
) -> Result<Vec<f64>, FamilyError> {
    let n = M::N_STATE;
    if state.len() != n {
        return Err(FamilyError::Length {
            what: "the state",
            got: state.len(),
            expected: n,
        });
    }
    let k = M::output_info()
        .iter()
        .position(|o| o.name == name)
        .ok_or_else(|| FamilyError::MissingOutput(name.to_string()))?;
    let mut out = vec![Dual64::from(0.0); M::output_info().len()];
    let mut s: Vec<Dual64> = state.iter().map(|&x| Dual64::from(x)).collect();
    let mut g = vec![0.0; n];
    for j in 0..n {
        s[j].eps = 1.0;
        M::outputs(p, regime, &s, &mut out);
        g[j] = out[k].eps;
        s[j].eps = 0.0;
    }
    Ok(g)
}

/// The family of the mode with eigenvector `v` at operating point `state` (linearized regime)
/// of model `M`, with the loads of its declared load output; `None` when the model declares no
/// instance pair.
pub fn classify_mode<M: Model>(
    p: &M::Params,
    state: &[f64],
    v: &[C64],
) -> Option<Result<FamilyInfo, FamilyError>> {
    let roles = M::analysis().pair.as_ref()?;
    let names: Vec<&str> = M::dofs().iter().map(|d| d.name).collect();
    let run = || {
        let gradients = match roles.load {
            None => None,
            Some(load) => {
                let first = format!("{}.{load}", roles.instances[0]);
                let unit = M::output_info()
                    .iter()
                    .find(|o| o.name == first)
                    .map_or("", |o| o.unit);
                let g = |inst: &str| {
                    output_gradient::<M>(p, Regime::Linearized, state, &format!("{inst}.{load}"))
                };
                Some(([g(roles.instances[0])?, g(roles.instances[1])?], unit))
            }
        };
        classify(
            v,
            &names,
            roles,
            gradients
                .as_ref()
                .map(|([a, b], unit)| ([a.as_slice(), b.as_slice()], *unit)),
        )
    };
    Some(run())
}

/// The map's family label of eigenvalue `e` at `state` ([`Family::grid_label`]); `None` for a
/// model without an instance pair or when the mode shape cannot be computed. Rebuilds the
/// state matrix and one eigenvector.
pub(crate) fn grid_family<M: Model>(
    engine: &mut Engine<M>,
    state: &[f64],
    e: &Eigen,
) -> Option<&'static str> {
    let roles = M::analysis().pair.as_ref()?;
    let names: Vec<&str> = M::dofs().iter().map(|d| d.name).collect();
    engine
        .solver
        .ws
        .jacobian(Regime::Linearized, state, &mut engine.a)
        .ok()?;
    let v = mode_shape::<M>(&engine.a, C64::new(e.re, e.im)).ok()?;
    let info = classify(&v, &names, roles, None).ok()?;
    Some(info.family.grid_label())
}

#[cfg(test)]
mod tests {
    use super::*;

    const NAMES: &[&str] = &["a.theta_s", "a.y", "b.theta_s", "b.y", "lug", "a.w", "b.w"];
    const ROLES: PairRoles = PairRoles {
        instances: ["a", "b"],
        phase: "theta_s",
        load: Some("F_rod"),
    };

    /// A 5-DOF, 2-state vector with the given phase-DOF components (velocities λ·q, states 0).
    fn vector(ta: C64, tb: C64, other: C64) -> Vec<C64> {
        let lambda = C64::new(-1.0, 1000.0);
        let q = [ta, other, tb, other, C64::new(0.0, 0.0)];
        let mut v: Vec<C64> = q.to_vec();
        v.extend(q.iter().map(|x| x * lambda));
        v.extend([C64::new(0.0, 0.0); 2]);
        v
    }

    #[test]
    fn phases_give_the_family() {
        let one = C64::new(1.0, 0.0);
        let cases = [
            (
                C64::from_polar(1.0, 0.3),
                Family::InPhase,
                0.3f64.to_degrees(),
            ),
            (
                C64::from_polar(0.8, 1.5),
                Family::InPhase,
                1.5f64.to_degrees(),
            ),
            (
                C64::from_polar(1.0, 3.0),
                Family::OutOfPhase,
                3.0f64.to_degrees(),
            ),
            (
                C64::from_polar(0.5, -2.0),
                Family::OutOfPhase,
                -2.0f64.to_degrees(),
            ),
            (C64::new(-1.0, 0.0), Family::OutOfPhase, 180.0),
            (C64::new(0.05, 0.0), Family::Localized(0), 0.0),
        ];
        for (tb, fam, ph) in cases {
            let v = vector(one, tb, C64::new(0.2, 0.1));
            let f = classify(&v, NAMES, &ROLES, None).unwrap();
            assert_eq!(f.family, fam, "{tb}");
            assert!((f.phase_deg - ph).abs() < 1e-9, "{} vs {ph}", f.phase_deg);
            assert!(f.loads.is_none());
        }
        // the larger instance is the one a localized mode lives on; scaling/rotating v changes
        // nothing
        let v: Vec<C64> = vector(C64::new(0.01, 0.0), one, one)
            .iter()
            .map(|z| z * C64::from_polar(3.0, 1.1))
            .collect();
        let f = classify(&v, NAMES, &ROLES, None).unwrap();
        assert_eq!(f.family, Family::Localized(1));
        assert_eq!(f.label, "b-only");
        assert_eq!(f.family.label(["fore", "aft"]), "aft-only");
        assert_eq!(f.family.grid_label(), "localized");
        assert!((f.phase_amplitude[1] - 1.0).abs() < 1e-12);
        assert!((f.phase_amplitude[0] - 0.01).abs() < 1e-12);
    }

    #[test]
    fn loads_add_in_phase_and_cancel_out_of_phase() {
        // F_k = 100 θ_k − 10 lug (a linear load of the displacements only)
        let ga = [
            100.0, 0.0, 0.0, 0.0, -10.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        ];
        let gb = [
            0.0, 0.0, 100.0, 0.0, -10.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        ];
        let one = C64::new(1.0, 0.0);
        let v = vector(one, one, C64::new(0.0, 0.0));
        let f = classify(&v, NAMES, &ROLES, Some(([&ga, &gb], "lb"))).unwrap();
        let l = f.loads.unwrap();
        assert_eq!(f.family, Family::InPhase);
        assert_eq!(l.each, [100.0, 100.0]);
        assert!((l.shared - 200.0).abs() < 1e-12 && (l.ratio - 1.0).abs() < 1e-12);
        let v = vector(one, -one, C64::new(0.0, 0.0));
        let f = classify(&v, NAMES, &ROLES, Some(([&ga, &gb], "lb"))).unwrap();
        let l = f.loads.unwrap();
        assert_eq!(f.family, Family::OutOfPhase);
        assert!(l.shared < 1e-12 && l.ratio < 1e-14);
        assert!((l.phase_deg.abs() - 180.0).abs() < 1e-9);
        // per unit mode amplitude: the largest displacement component is scaled to 1
        let v: Vec<C64> = vector(C64::new(0.5, 0.0), C64::new(0.5, 0.0), C64::new(2.0, 0.0))
            .iter()
            .map(|z| z * C64::new(0.0, 7.0))
            .collect();
        let f = classify(&v, NAMES, &ROLES, Some(([&ga, &gb], "lb"))).unwrap();
        let l = f.loads.unwrap();
        assert!((l.each[0] - 25.0).abs() < 1e-12, "{:?}", l.each);
        assert!((f.phase_amplitude[0] - 0.25).abs() < 1e-12);
    }

    #[test]
    fn bad_input_is_an_error() {
        let one = C64::new(1.0, 0.0);
        let v = vector(one, one, one);
        let other = PairRoles {
            instances: ["a", "c"],
            ..ROLES
        };
        assert_eq!(
            classify(&v, NAMES, &other, None),
            Err(FamilyError::MissingDof("c.theta_s".into()))
        );
        assert!(matches!(
            classify(&v[..3], NAMES, &ROLES, None),
            Err(FamilyError::Length { .. })
        ));
        let g = [0.0; 3];
        assert!(matches!(
            classify(&v, NAMES, &ROLES, Some(([&g, &g], "lb"))),
            Err(FamilyError::Length { .. })
        ));
        let z = vec![C64::new(0.0, 0.0); v.len()];
        assert_eq!(
            classify(&z, NAMES, &ROLES, None),
            Err(FamilyError::ZeroMode)
        );
    }
}
