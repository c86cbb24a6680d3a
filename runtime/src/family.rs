//! Mode families of a model made of two instances of one sub-model (the fore-aft wheel pair,
//! paper Sec. I.B): flight tests show an *in-phase* squeal mode (both brakes and axles move
//! together, the rod loads add up on the centre lug, 140–160 Hz) and an *out-of-phase* one (the
//! brakes move against each other, the rod loads cancel at the lug, 180–250 Hz).
//!
//! For a mode with complex state eigenvector `v` (from [`crate::eigen::eigenvector`]) the family
//! follows from the relative phase of the two instances' brake torsion `θ_s`:
//!
//! ```text
//! Δφ = arg(v[b.theta_s] / v[a.theta_s])  ∈ (−180°, 180°]
//! in-phase      |Δφ| < 90°        out-of-phase  |Δφ| ≥ 90°
//! ```
//!
//! unless one brake hardly moves (`min/max` of the two |θ_s| below [`LOCALIZED_RATIO`]): then the
//! mode is *localized* on the other instance. The rod loads are linear in the state at an
//! operating point, `F̂_rod,k = ∇F_rod,k · v` (gradients from dual numbers,
//! [`output_gradient`]), and the centre-lug load amplitude is `|F̂_rod,a + F̂_rod,b|` (Eq. 28's
//! load on the lug). Amplitudes are per unit mode amplitude: `v` scaled so that its largest
//! displacement component (second-order DOFs, each in its own unit, in or rad) has modulus 1.

use crate::eigen::C64;
use crate::model::{Model, Regime};
use num_dual::Dual64;

/// Below this ratio of the smaller to the larger |θ_s| the mode is localized on one instance.
pub const LOCALIZED_RATIO: f64 = 0.1;

/// Family of a mode of a two-instance model.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum Family {
    /// The two brakes' θ_s within ±90° of each other (rod loads add on the lug).
    InPhase,
    /// The two brakes' θ_s more than 90° apart (rod loads cancel on the lug).
    OutOfPhase,
    /// Only one instance takes part (index 0 = the first prefix, 1 = the second).
    Localized(usize),
}

impl Family {
    /// Label for tables and CSV: `in-phase`, `out-of-phase`, `PREFIX-only`.
    pub fn label(&self, prefixes: [&str; 2]) -> String {
        match self {
            Family::InPhase => "in-phase".into(),
            Family::OutOfPhase => "out-of-phase".into(),
            Family::Localized(k) => format!("{}-only", prefixes[*k]),
        }
    }
}

/// Classification of one mode.
#[derive(Debug, Clone, PartialEq)]
pub struct FamilyInfo {
    pub family: Family,
    /// Phase of the second instance's θ_s relative to the first's (deg, in (−180, 180]).
    pub theta_phase_deg: f64,
    /// |θ_s| of each instance per unit mode amplitude (rad).
    pub theta_amplitude: [f64; 2],
    /// Rod loads and the centre-lug load, when rod-load gradients were given.
    pub loads: Option<LugLoads>,
}

/// Rod and centre-lug load amplitudes of a mode (per unit mode amplitude).
#[derive(Debug, Clone, PartialEq)]
pub struct LugLoads {
    /// |F̂_rod| of each instance (lb).
    pub rod: [f64; 2],
    /// Phase of the second rod load relative to the first (deg, in (−180, 180]).
    pub rod_phase_deg: f64,
    /// |F̂_rod,a + F̂_rod,b| (lb): the load amplitude on the shared centre lug (Eq. 28).
    pub lug: f64,
    /// `lug / (|F̂_rod,a| + |F̂_rod,b|)` in [0, 1]: 1 when the rod loads add, 0 when they
    /// cancel (0 when both are zero).
    pub lug_ratio: f64,
}

/// Invalid input of a classification.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum FamilyError {
    #[error("the model has no DOF `{0}` (expected `PREFIX.theta_s` for each instance prefix)")]
    MissingDof(String),
    #[error("the model has no output `{0}`")]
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

/// The instance prefixes of a composite model's DOF names (`"fore.x_s"` → `"fore"`), in
/// first-appearance order; `Some([a, b])` when there are exactly two and both have a
/// `PREFIX.theta_s` DOF — the models [`classify`] applies to (e.g. `wheel_pair`).
pub fn instance_pair<'a>(dof_names: &[&'a str]) -> Option<[&'a str; 2]> {
    let mut pre: Vec<&'a str> = Vec::new();
    for n in dof_names {
        if let Some((p, _)) = n.split_once('.') {
            if !pre.contains(&p) {
                pre.push(p);
            }
        }
    }
    let has = |p: &str| dof_names.iter().any(|n| *n == format!("{p}.theta_s"));
    match pre[..] {
        [a, b] if has(a) && has(b) => Some([a, b]),
        _ => None,
    }
}

/// Classify the mode with state eigenvector `v` (length `2·n2 + n1`) of a model whose
/// `dof_names` (the `n2` second-order DOFs, then the `n1` first-order states, as
/// [`Model::dofs`]) contain `PREFIX.theta_s` for both `prefixes`. `rod_gradients`, if given,
/// are the gradients of the two instances' rod loads with respect to the state (length of `v`,
/// e.g. from [`output_gradient`]), giving the rod and centre-lug load amplitudes.
pub fn classify(
    v: &[C64],
    dof_names: &[&str],
    prefixes: [&str; 2],
    rod_gradients: Option<[&[f64]; 2]>,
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
    let theta = |pre: &str| -> Result<C64, FamilyError> {
        let name = format!("{pre}.theta_s");
        let i = dof_names[..n2]
            .iter()
            .position(|n| *n == name)
            .ok_or(FamilyError::MissingDof(name))?;
        Ok(v[i] / scale)
    };
    let (ta, tb) = (theta(prefixes[0])?, theta(prefixes[1])?);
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
    let loads = match rod_gradients {
        None => None,
        Some(g) => {
            let mut f = [C64::new(0.0, 0.0); 2];
            for (k, gk) in g.iter().enumerate() {
                if gk.len() != v.len() {
                    return Err(FamilyError::Length {
                        what: "a rod-load gradient",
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
            let rod = [f[0].norm(), f[1].norm()];
            let lug = (f[0] + f[1]).norm();
            let sum = rod[0] + rod[1];
            Some(LugLoads {
                rod,
                rod_phase_deg: rel_phase(f[0], f[1]),
                lug,
                lug_ratio: if sum > 0.0 { lug / sum } else { 0.0 },
            })
        }
    };
    Ok(FamilyInfo {
        family,
        theta_phase_deg: phase,
        theta_amplitude: amp,
        loads,
    })
}

/// Gradient of model output `name` with respect to the state at `state` (exact, one
/// dual-number pass per state component): the linearization `δF = ∇F · δs` used to turn a mode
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

/// [`classify`] for model `M` at operating point `state` (linearized regime), with the rod
/// loads taken from the outputs `PREFIX.{rod_output}` (e.g. `"F_rod"`).
pub fn classify_mode<M: Model>(
    p: &M::Params,
    state: &[f64],
    v: &[C64],
    prefixes: [&str; 2],
    rod_output: &str,
) -> Result<FamilyInfo, FamilyError> {
    let names: Vec<&str> = M::dofs().iter().map(|d| d.name).collect();
    let ga = output_gradient::<M>(
        p,
        Regime::Linearized,
        state,
        &format!("{}.{rod_output}", prefixes[0]),
    )?;
    let gb = output_gradient::<M>(
        p,
        Regime::Linearized,
        state,
        &format!("{}.{rod_output}", prefixes[1]),
    )?;
    classify(v, &names, prefixes, Some([&ga, &gb]))
}

#[cfg(test)]
mod tests {
    use super::*;

    const NAMES: &[&str] = &["a.theta_s", "a.y", "b.theta_s", "b.y", "lug", "a.w", "b.w"];

    /// A 5-DOF, 2-state vector with the given θ_s components (velocities λ·q, states 0).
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
            let f = classify(&v, NAMES, ["a", "b"], None).unwrap();
            assert_eq!(f.family, fam, "{tb}");
            assert!(
                (f.theta_phase_deg - ph).abs() < 1e-9,
                "{} vs {ph}",
                f.theta_phase_deg
            );
            assert!(f.loads.is_none());
        }
        // the larger instance is the one a localized mode lives on; scaling/rotating v changes
        // nothing
        let v: Vec<C64> = vector(C64::new(0.01, 0.0), one, one)
            .iter()
            .map(|z| z * C64::from_polar(3.0, 1.1))
            .collect();
        let f = classify(&v, NAMES, ["a", "b"], None).unwrap();
        assert_eq!(f.family, Family::Localized(1));
        assert_eq!(f.family.label(["fore", "aft"]), "aft-only");
        assert!((f.theta_amplitude[1] - 1.0).abs() < 1e-12);
        assert!((f.theta_amplitude[0] - 0.01).abs() < 1e-12);
    }

    #[test]
    fn rod_loads_add_in_phase_and_cancel_out_of_phase() {
        // F_rod,k = 100 θ_k − 10 lug (a linear load of the displacements only)
        let ga = [
            100.0, 0.0, 0.0, 0.0, -10.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        ];
        let gb = [
            0.0, 0.0, 100.0, 0.0, -10.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0,
        ];
        let one = C64::new(1.0, 0.0);
        let v = vector(one, one, C64::new(0.0, 0.0));
        let f = classify(&v, NAMES, ["a", "b"], Some([&ga, &gb])).unwrap();
        let l = f.loads.unwrap();
        assert_eq!(f.family, Family::InPhase);
        assert_eq!(l.rod, [100.0, 100.0]);
        assert!((l.lug - 200.0).abs() < 1e-12 && (l.lug_ratio - 1.0).abs() < 1e-12);
        let v = vector(one, -one, C64::new(0.0, 0.0));
        let f = classify(&v, NAMES, ["a", "b"], Some([&ga, &gb])).unwrap();
        let l = f.loads.unwrap();
        assert_eq!(f.family, Family::OutOfPhase);
        assert!(l.lug < 1e-12 && l.lug_ratio < 1e-14);
        assert!((l.rod_phase_deg.abs() - 180.0).abs() < 1e-9);
        // per unit mode amplitude: the largest displacement component is scaled to 1
        let v: Vec<C64> = vector(C64::new(0.5, 0.0), C64::new(0.5, 0.0), C64::new(2.0, 0.0))
            .iter()
            .map(|z| z * C64::new(0.0, 7.0))
            .collect();
        let f = classify(&v, NAMES, ["a", "b"], Some([&ga, &gb])).unwrap();
        let l = f.loads.unwrap();
        assert!((l.rod[0] - 25.0).abs() < 1e-12, "{:?}", l.rod);
        assert!((f.theta_amplitude[0] - 0.25).abs() < 1e-12);
    }

    #[test]
    fn instance_pairs_are_found_from_dof_names() {
        assert_eq!(instance_pair(NAMES), Some(["a", "b"]));
        assert_eq!(instance_pair(&["x_s", "theta_s", "y_lug"]), None);
        assert_eq!(instance_pair(&["a.theta_s", "b.x_s"]), None);
        assert_eq!(
            instance_pair(&["a.theta_s", "b.theta_s", "c.theta_s"]),
            None
        );
    }

    #[test]
    fn bad_input_is_an_error() {
        let one = C64::new(1.0, 0.0);
        let v = vector(one, one, one);
        assert_eq!(
            classify(&v, NAMES, ["a", "c"], None),
            Err(FamilyError::MissingDof("c.theta_s".into()))
        );
        assert!(matches!(
            classify(&v[..3], NAMES, ["a", "b"], None),
            Err(FamilyError::Length { .. })
        ));
        let g = [0.0; 3];
        assert!(matches!(
            classify(&v, NAMES, ["a", "b"], Some([&g, &g])),
            Err(FamilyError::Length { .. })
        ));
        let z = vec![C64::new(0.0, 0.0); v.len()];
        assert_eq!(
            classify(&z, NAMES, ["a", "b"], None),
            Err(FamilyError::ZeroMode)
        );
    }
}
