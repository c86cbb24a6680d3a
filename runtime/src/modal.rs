//! Modal analysis of the linearized system `Δṡ = A Δs` (paper Eqs. 39–42).
//!
//! Each eigenvalue `λ = σ + iω` of `A` (1/s) is a mode with
//!
//! ```text
//! f = |ω| / 2π   (Hz)        ζ = −σ / |λ|   (–)        growth rate = σ   (1/s)
//! ```
//!
//! Conjugate pairs are reported once (ω ≥ 0); real eigenvalues are modes with f = 0. A mode is
//! unstable when `σ > tol · ρ`, `ρ = max_k |λ_k|` the spectral radius and `tol` =
//! [`STABILITY_TOL`] by default: the QR algorithm is backward stable, so a zero real part comes
//! out as ±O(ε·ρ) and must not be read as growth (DESIGN.md, "Numerics notes").
//!
//! Mode shapes come from the eigenvector `v` of `A`: for second-order DOF i the displacement
//! component `v_i`, for first-order state k the component `v_{2 n2 + k}`; each is reported as
//! amplitude normalized by the largest one (max 1) and phase in degrees relative to it. The
//! amplitudes compare values in the DOFs' own units (in, rad, rad/s) as the paper's mode-shape
//! plots do.

use crate::eigen::{eigenvector, EigenError, EigenWorkspace, C64, VECTOR_TOL};
use crate::equilibrium::OperatingPoint;
use crate::jacobian::{EvalError, Workspace};
use crate::linearize::state_matrix_into;
use crate::model::{DofKind, Model};

/// Default relative stability tolerance (see module docs).
pub const STABILITY_TOL: f64 = 1e-9;

/// Amplitudes at or above this fraction of the largest make a DOF "dominant".
pub const DOMINANT_FRACTION: f64 = 0.3;

/// One mode (eigenvalue, or conjugate pair shown once with im ≥ 0).
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    /// Real part σ (1/s).
    pub re: f64,
    /// Imaginary part ω ≥ 0 (rad/s).
    pub im: f64,
    /// |ω|/2π (Hz).
    pub freq_hz: f64,
    /// −σ/|λ| (–); 1 for a decaying real eigenvalue, −1 for a growing one, 0 for λ = 0.
    pub damping_ratio: f64,
    /// σ (1/s).
    pub growth_rate: f64,
    /// `σ > tol · ρ`.
    pub unstable: bool,
    /// Mode shape, if requested.
    pub shape: Option<ModeShape>,
}

/// Mode shape of one mode.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeShape {
    /// One entry per `Model::dofs()` (second-order DOFs, then first-order states).
    pub dofs: Vec<DofShape>,
    /// Names of the dominant DOFs (amplitude ≥ [`DOMINANT_FRACTION`]), largest first.
    pub dominant: Vec<&'static str>,
    /// Relative residual of the eigenvector, `‖A v − λ v‖∞ / (‖A‖∞ ‖v‖∞)`.
    pub residual: f64,
}

/// Participation of one DOF in a mode.
#[derive(Debug, Clone, PartialEq)]
pub struct DofShape {
    pub name: &'static str,
    pub unit: &'static str,
    /// Normalized amplitude in [0, 1].
    pub amplitude: f64,
    /// Phase relative to the largest component (deg, in (−180, 180]).
    pub phase_deg: f64,
}

/// Eigen-analysis of a state matrix.
#[derive(Debug, Clone, PartialEq)]
pub struct ModalAnalysis {
    /// Modes sorted by frequency, then by real part (descending).
    pub modes: Vec<Mode>,
    /// Spectral radius ρ = max |λ| (1/s).
    pub spectral_radius: f64,
    /// The stability tolerance used (relative to ρ).
    pub tol: f64,
}

impl ModalAnalysis {
    /// True when some mode has `σ > tol · ρ`.
    pub fn is_unstable(&self) -> bool {
        self.modes.iter().any(|m| m.unstable)
    }

    /// The mode with the largest real part (`None` for a 0 × 0 matrix).
    pub fn most_unstable(&self) -> Option<&Mode> {
        self.modes
            .iter()
            .max_by(|a, b| a.re.total_cmp(&b.re).then(b.im.total_cmp(&a.im)))
    }

    /// Unstable modes, largest growth rate first.
    pub fn unstable_modes(&self) -> Vec<&Mode> {
        let mut v: Vec<&Mode> = self.modes.iter().filter(|m| m.unstable).collect();
        v.sort_by(|a, b| b.re.total_cmp(&a.re));
        v
    }
}

/// Failure of a modal analysis.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ModalError {
    #[error(transparent)]
    Eval(#[from] EvalError),
    #[error(transparent)]
    Eigen(#[from] EigenError),
}

/// Which modes get mode shapes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Shapes {
    /// Eigenvalues only (the sweep hot path).
    None,
    /// Only unstable modes.
    Unstable,
    /// Every mode.
    All,
}

/// Modes from eigenvalues (no shapes): pairs shown once (im ≥ 0), sorted by frequency, then by
/// real part descending.
pub fn modes_from_eigenvalues(values: &[C64], tol: f64) -> ModalAnalysis {
    let rho = values.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let mut modes: Vec<Mode> = values
        .iter()
        .filter(|z| z.im >= 0.0)
        .map(|z| {
            let mag = z.norm();
            Mode {
                re: z.re,
                im: z.im,
                freq_hz: z.im.abs() / (2.0 * std::f64::consts::PI),
                damping_ratio: if mag > 0.0 { -z.re / mag } else { 0.0 },
                growth_rate: z.re,
                unstable: z.re > tol * rho,
                shape: None,
            }
        })
        .collect();
    modes.sort_by(|a, b| a.im.total_cmp(&b.im).then(b.re.total_cmp(&a.re)));
    ModalAnalysis {
        modes,
        spectral_radius: rho,
        tol,
    }
}

/// Mode shape of eigenvalue `lambda` of the row-major state matrix `a` of model `M`.
pub fn mode_shape<M: Model>(a: &[f64], lambda: C64) -> Result<ModeShape, EigenError> {
    let n = M::N_STATE;
    let (v, residual) = eigenvector(a, n, lambda, VECTOR_TOL)?;
    let n2 = M::N2;
    let dofs = M::dofs();
    let comps: Vec<C64> = dofs
        .iter()
        .enumerate()
        .map(|(i, d)| match d.kind {
            DofKind::FirstOrder => v[n2 + i],
            _ => v[i],
        })
        .collect();
    let (imax, vmax) = comps
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.norm().total_cmp(&b.1.norm()))
        .map(|(i, c)| (i, *c))
        .unwrap_or((0, C64::new(1.0, 0.0)));
    let amax = vmax.norm();
    let mut shape: Vec<DofShape> = dofs
        .iter()
        .zip(&comps)
        .map(|(d, c)| {
            let (amp, ph) = if amax > 0.0 {
                let rel = c / vmax;
                (rel.norm(), rel.arg().to_degrees())
            } else {
                (0.0, 0.0)
            };
            DofShape {
                name: d.name,
                unit: d.unit,
                amplitude: amp,
                phase_deg: if ph <= -180.0 { ph + 360.0 } else { ph },
            }
        })
        .collect();
    if amax > 0.0 {
        shape[imax].amplitude = 1.0;
        shape[imax].phase_deg = 0.0;
    }
    let mut dom: Vec<&DofShape> = shape
        .iter()
        .filter(|d| d.amplitude >= DOMINANT_FRACTION)
        .collect();
    dom.sort_by(|a, b| b.amplitude.total_cmp(&a.amplitude));
    let dominant = dom.iter().map(|d| d.name).collect();
    Ok(ModeShape {
        dofs: shape,
        dominant,
        residual,
    })
}

/// Reusable modal analyzer: state-matrix and eigen buffers for model `M`.
pub struct Analyzer<M: Model> {
    a: Vec<f64>,
    eig: EigenWorkspace,
    /// Stability tolerance relative to the spectral radius.
    pub tol: f64,
    _m: std::marker::PhantomData<fn() -> M>,
}

impl<M: Model> Clone for Analyzer<M> {
    fn clone(&self) -> Self {
        Analyzer {
            a: self.a.clone(),
            eig: self.eig.clone(),
            tol: self.tol,
            _m: std::marker::PhantomData,
        }
    }
}

impl<M: Model> std::fmt::Debug for Analyzer<M> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Analyzer")
            .field("model", &M::NAME)
            .field("tol", &self.tol)
            .finish_non_exhaustive()
    }
}

impl<M: Model> Default for Analyzer<M> {
    fn default() -> Self {
        Self::new()
    }
}

impl<M: Model> Analyzer<M> {
    pub fn new() -> Self {
        Analyzer {
            a: vec![0.0; M::N_STATE * M::N_STATE],
            eig: EigenWorkspace::new(M::N_STATE),
            tol: STABILITY_TOL,
            _m: std::marker::PhantomData,
        }
    }

    /// Linearize at `state` (Eq. 39), solve the eigenvalues, and add the requested shapes.
    pub fn analyze_state(
        &mut self,
        ws: &mut Workspace<M>,
        state: &[f64],
        shapes: Shapes,
    ) -> Result<ModalAnalysis, ModalError> {
        let n = M::N_STATE;
        state_matrix_into(ws, state, &mut self.a)?;
        let values = self.eig.eigenvalues(&self.a, n)?;
        let mut ma = modes_from_eigenvalues(values, self.tol);
        for m in ma.modes.iter_mut() {
            let want = match shapes {
                Shapes::None => false,
                Shapes::Unstable => m.unstable,
                Shapes::All => true,
            };
            if want {
                m.shape = Some(mode_shape::<M>(&self.a, C64::new(m.re, m.im))?);
            }
        }
        Ok(ma)
    }

    /// The state matrix of the last analysis (row-major).
    pub fn state_matrix(&self) -> &[f64] {
        &self.a
    }
}

/// Modal analysis at an operating point: linearize (Eq. 39) + eigenvalues (+ shapes).
pub fn analyze<M: Model>(
    p: &M::Params,
    op: &OperatingPoint,
    shapes: Shapes,
) -> Result<ModalAnalysis, ModalError> {
    let mut ws = Workspace::<M>::new(p.clone())?;
    Analyzer::<M>::new().analyze_state(&mut ws, &op.state, shapes)
}
