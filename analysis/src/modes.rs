//! Modes of the linearization at the operating points (paper Eqs. 39–42): eigenvalues, mode
//! shapes, the DOFs that dominate each mode, and — for a model with an instance pair — each
//! mode's family ([`crate::family`]). The one home of mode-shape normalization.
//!
//! Mode shapes come from inverse iteration on the state matrix ([`crate::mode_shape`]). The raw eigenvector mixes units (in, rad, rad/s);
//! shapes are therefore normalized **per DOF kind** ([`normalize_per_kind`]): translations by the
//! largest translation amplitude, rotations by the largest rotation amplitude, first-order
//! states by the largest of them. Phases are relative to the largest translation component (or
//! the largest component of the first kind present). The dominant DOFs of a mode are named by
//! their share of the modal kinetic energy `m_i |v_i|²` (unit-consistent: lb·in for
//! translations and rotations alike; first-order states carry none), those with at least
//! [`DOMINANT_FRACTION`] of the largest share.

use serde::Serialize;
use squeal_runtime::eigen::C64;
use squeal_runtime::{DofKind, Model};

use crate::error::Result;
use crate::family::{classify_mode, FamilyInfo};
use crate::mode_shape::mode_shape;
use crate::operating_point::{primary_index, Engine, OperatingPoint};
use crate::stability::Eigen;

/// How mode shapes are normalized (printed with every mode table).
pub const NORMALIZATION: &str = "amplitudes normalized per DOF kind (translations by the largest translation, rotations by the largest rotation, first-order states by the largest of them); phases relative to the largest translation";

/// A DOF dominates a mode when its kinetic-energy share is at least this fraction of the
/// largest share.
pub const DOMINANT_FRACTION: f64 = 0.3;

/// One mode: eigenvalue and eigenvector components per DOF.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Mode {
    pub eigen: Eigen,
    /// Normalized complex component `(re, im)` for each DOF of [`ModeSet::dofs`]
    /// ([`normalize_per_kind`]).
    pub shape: Vec<(f64, f64)>,
    /// Share of the mode's kinetic energy `m_i |v_i|² / Σ_j m_j |v_j|²` per DOF (0 for
    /// first-order states).
    pub energy: Vec<f64>,
    /// Family of the mode of a model with an instance pair, else `None`.
    pub family: Option<FamilyInfo>,
}

impl Mode {
    /// Amplitude and phase (degrees, in (−180, 180]) of each normalized component; `None` for a
    /// zero or non-finite shape.
    pub fn polar(&self) -> Option<(Vec<f64>, Vec<f64>)> {
        let s = &self.shape;
        if s.is_empty() || s.iter().any(|(a, b)| !a.is_finite() || !b.is_finite()) {
            return None;
        }
        let amp: Vec<f64> = s.iter().map(|(a, b)| a.hypot(*b)).collect();
        if amp.iter().all(|a| *a == 0.0) {
            return None;
        }
        let phase = s
            .iter()
            .map(|(a, b)| {
                let p = b.atan2(*a).to_degrees();
                if p <= -180.0 {
                    p + 360.0
                } else {
                    p
                }
            })
            .collect();
        Some((amp, phase))
    }

    /// Names of the dominant DOFs (module docs), largest share first.
    pub fn dominant_dofs(&self, dofs: &[(String, String)]) -> Vec<String> {
        let top = self.energy.iter().copied().fold(0.0, f64::max);
        let mut v: Vec<(f64, &str)> = dofs
            .iter()
            .zip(&self.energy)
            .filter(|(_, a)| **a >= DOMINANT_FRACTION * top && **a > 0.0)
            .map(|(d, a)| (*a, d.0.as_str()))
            .collect();
        v.sort_by(|a, b| b.0.total_cmp(&a.0));
        v.into_iter().map(|(_, n)| n.to_string()).collect()
    }
}

/// The modes at one operating point.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ModeSet {
    /// DOF names and units, in the order of [`Mode::shape`].
    pub dofs: Vec<(String, String)>,
    pub point: OperatingPoint,
    /// One per eigenvalue of [`OperatingPoint::eigenvalues`], in that order.
    pub modes: Vec<Mode>,
    /// How the shapes are normalized ([`NORMALIZATION`]).
    pub normalization: &'static str,
}

impl ModeSet {
    /// The oscillatory modes (im > 0), least stable first, at most `count`.
    pub fn selected(&self, count: usize) -> Vec<&Mode> {
        let mut m: Vec<&Mode> = self
            .modes
            .iter()
            .filter(|m| m.eigen.is_oscillatory())
            .collect();
        m.sort_by(|a, b| b.eigen.re.total_cmp(&a.eigen.re));
        m.truncate(count);
        m
    }
}

/// Mode-shape components normalized per DOF kind, phase reference the largest translation (or
/// the largest component of the first kind present); `(re, im)` per DOF of `M::dofs()`.
pub fn normalize_per_kind<M: Model>(comps: &[C64]) -> Vec<(f64, f64)> {
    let dofs = M::dofs();
    let kinds = [DofKind::Translation, DofKind::Rotation, DofKind::FirstOrder];
    let mut scale = [0.0f64; 3];
    let mut refc: Option<C64> = None;
    for (ki, kind) in kinds.iter().enumerate() {
        let best = dofs
            .iter()
            .zip(comps)
            .filter(|(d, _)| d.kind == *kind)
            .map(|(_, c)| *c)
            .max_by(|a, b| a.norm().total_cmp(&b.norm()));
        if let Some(c) = best {
            scale[ki] = c.norm();
            if refc.is_none() && c.norm() > 0.0 {
                refc = Some(c);
            }
        }
    }
    let rot = refc.map_or(C64::new(1.0, 0.0), |c| c.conj() / c.norm());
    dofs.iter()
        .zip(comps)
        .map(|(d, c)| {
            let ki = kinds.iter().position(|k| *k == d.kind).unwrap_or(0);
            if scale[ki] > 0.0 {
                let z = c * rot / scale[ki];
                (z.re, z.im)
            } else {
                (0.0, 0.0)
            }
        })
        .collect()
}

/// Modal analysis at `root`: every mode with its shape, energy shares and family.
fn mode_set<M: Model>(
    e: &mut Engine<M>,
    root: &squeal_runtime::equilibrium::OperatingPoint,
    primary: bool,
) -> Result<ModeSet> {
    let point = e.report(root, primary)?;
    let (n2, n1) = (M::N2, M::N1);
    // report() left the state matrix at the point in e.a.
    let mut mass = vec![0.0; n2];
    M::mass_diag(e.params(), &mut mass);
    // a non-diagonal M (consistent-mass beams): DOF i's kinetic share is Re(v̄_i (M v)_i), which
    // sums to v^H M v; a diagonal M keeps m_i |v_i|².
    let mut full_mass = Vec::new();
    if !M::MASS_DIAGONAL {
        full_mass = vec![0.0; n2 * n2];
        M::mass_matrix(e.params(), &mut full_mass);
    }
    let mut modes = Vec::with_capacity(point.eigenvalues.len());
    for ev in &point.eigenvalues {
        let lambda = C64::new(ev.re, ev.im);
        let v = mode_shape::<M>(&e.a, lambda)?;
        let comps: Vec<C64> = (0..n2 + n1)
            .map(|i| if i < n2 { v[i] } else { v[n2 + i] })
            .collect();
        let kinetic: Vec<f64> = (0..n2 + n1)
            .map(|i| {
                if i < n2 && M::MASS_DIAGONAL {
                    mass[i] * comps[i].norm_sqr()
                } else if i < n2 {
                    let mv: C64 = (0..n2).map(|j| comps[j] * full_mass[i * n2 + j]).sum();
                    (comps[i].conj() * mv).re
                } else {
                    0.0
                }
            })
            .collect();
        let total: f64 = kinetic.iter().sum();
        let energy = kinetic
            .iter()
            .map(|v| if total > 0.0 { v / total } else { 0.0 })
            .collect();
        let family = classify_mode::<M>(e.params(), &root.state, &v).and_then(|r| r.ok());
        modes.push(Mode {
            eigen: *ev,
            shape: normalize_per_kind::<M>(&comps),
            energy,
            family,
        });
    }
    Ok(ModeSet {
        dofs: M::dofs()
            .iter()
            .map(|d| (d.name.to_string(), d.unit.to_string()))
            .collect(),
        point,
        modes,
        normalization: NORMALIZATION,
    })
}

/// The modes at the primary operating point, then at the further operating points when there
/// are several.
pub fn modes<M: Model>(p: &M::Params) -> Result<Vec<ModeSet>> {
    let mut e = Engine::<M>::new(p.clone())?;
    let all = e.find_all()?;
    let ip = primary_index::<M>(&all, e.nominal()).expect("non-empty");
    let mut out = vec![mode_set(&mut e, &all[ip], true)?];
    for (i, q) in all.iter().enumerate() {
        if i != ip {
            out.push(mode_set(&mut e, q, false)?);
        }
    }
    Ok(out)
}
