//! The stability analyses of any compiled model, on the runtime (`squeal-runtime`): operating
//! points (paper Eq. 35), modal analysis of the linearization (Eqs. 39–42), stability maps and
//! one-parameter sweeps with continuation. Results are the plain [`crate::report`] types.
//!
//! # Operating points (Eq. 35)
//!
//! *All operating points* ([`Engine::find_all`]): Newton with the exact Jacobian and a line
//! search ([`squeal_runtime::equilibrium`]) from a multi-start set — the nominal state
//! (`Model::initial_state`, e.g. free rolling Ω_w = v/R_r) and, for every first-order state
//! z_k, [`STARTS_PER_STATE`] values evenly spaced over [`START_RANGE`] × its nominal value —
//! combined with deflation of the roots already found. Only points in the *physical range* are
//! kept: every first-order state between 0 and [`Z_RANGE_FACTOR`] × its nominal value (for the
//! wheel speed: slip S from −0.5 to 1, the wheel does not spin backwards). Each point carries
//! its residual, whether the contact is compressive over the whole annulus
//! (`Model::min_contact_compression ≥ 0`) and its eigenvalues.
//!
//! *Primary operating point* ([`primary_index`], ERRATA.md "Operating points"): compressive
//! contact everywhere first; then the smallest tilt — the generic stand-in for |b| is the sum of
//! |q_i| over the rotational DOFs, compared with a relative tolerance of 1e-6 (for the
//! single-wheel model the roots on the rising and falling branches of μ_grd have identical
//! q, so this ties and the next key decides); then the smallest relative deviation of the
//! first-order states from nominal (for the single-wheel model the smallest slip |S|).
//!
//! *No operating point*: a clear reason ([`no_operating_point`]). With the force rows balanced
//! at each value of the first-order states, the rate of each first-order state keeps one sign
//! over the whole physical range; for the single-wheel model this means the brake torque T
//! exceeds the largest drag torque the tire can give, W·max μ_grd·R_r: the wheel skids.
//!
//! # Maps and sweeps (continuation)
//!
//! At each grid point the primary operating point is found by continuation: Newton from the
//! previous point's state along the row ([`Engine::continue_from`]); it is accepted when it
//! converges, the contact is compressive and no first-order state moved by more than
//! [`CONTINUATION_JUMP`] × its nominal value (a larger jump means Newton left the branch, e.g.
//! across a fold). Otherwise — and at the first point of each row — the full multi-start search
//! runs and its primary is taken.
//!
//! `n_operating_points` of a map point counts the primary plus the further roots found by a
//! *rate scan* ([`Engine::others_near`]): with q held at the primary's value, the rate of each
//! first-order state is sampled over its physical range ([`SCAN_SAMPLES`] values); every sign
//! change other than the primary's own seeds a Newton run. This costs ≈ 41 residual
//! evaluations where there is no further root (a full multi-start + deflation search costs
//! ≈ 10× a map point), and finds the falling-branch root of μ_grd of the single-wheel model
//! where one exists — tests/paper_findings.rs checks that it counts the same points as the full
//! search over a map that has one-, two- and no-root regions. It can miss roots whose q differs
//! strongly from the primary's or pairs closer than one scan interval (near a fold).
//! `point`, `modes` and `sweep` always run the full search.
//! Every counted point gets its own eigenvalues; the map's `max_real`/`freq_hz` are those of
//! the primary point.
//!
//! # Modes
//!
//! Mode shapes come from inverse iteration on the state matrix (`eigen::eigenvector`). The raw
//! eigenvector mixes units (in, rad, rad/s); shapes are therefore normalized **per DOF kind**:
//! translations by the largest translation amplitude, rotations by the largest rotation
//! amplitude, first-order states by the largest of them ([`NORMALIZATION`]). Phases are relative
//! to the largest translation component (or the largest component of the first kind present).
//! The dominant DOFs of a mode are named by their share of the modal kinetic energy
//! `m_i |v_i|²` (unit-consistent: lb·in for translations and rotations alike; first-order
//! states carry none), those with at least 30 % of the largest share.

use squeal_runtime::eigen::{eigenvector, EigenWorkspace, C64, VECTOR_TOL};
use squeal_runtime::equilibrium::{
    first_order_starts, EquilibriumError, EquilibriumSolver, NewtonOptions,
    OperatingPoint as RtPoint, SearchOptions,
};
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::{DofKind, Model, ParamSet, Regime};

use crate::error::CliError;
use crate::progress::Progress;
use crate::report::{
    is_unstable, least_stable, Eigen, GridPoint, Mode, ModeFamily, ModesResult, OperatingPoint,
    PointSummary,
};
use crate::spec::RangeSpec;

/// Multi-start range of each first-order state, as fractions of its nominal value.
pub const START_RANGE: (f64, f64) = (0.05, 1.05);
/// Starting values per first-order state in the full search.
pub const STARTS_PER_STATE: usize = 11;
/// Physical range of each first-order state: between 0 and this multiple of its nominal value.
pub const Z_RANGE_FACTOR: f64 = 1.5;
/// Largest accepted change of a first-order state between neighbouring grid points, as a
/// fraction of its nominal value.
pub const CONTINUATION_JUMP: f64 = 0.1;
/// Samples per first-order state of the rate scan that counts further operating points at map
/// points ([`Engine::others_near`]).
pub const SCAN_SAMPLES: usize = 41;
/// How a map point is computed, recorded in the map's stamp.
pub const MAP_METHOD: &str = "primary operating point (compressive, smallest tilt, smallest first-order deviation) by Newton continuation with a secant predictor, along y for the first column and from it along x for every row, full multi-start + deflation search at the first point and where continuation fails; max_real/freq_hz of the primary point; n_operating_points = primary + roots seeded by a scan of the first-order rates at the primary's q";

/// How mode shapes are normalized (printed with every mode table).
pub const NORMALIZATION: &str = "amplitudes normalized per DOF kind (translations by the largest translation, rotations by the largest rotation, first-order states by the largest of them); phases relative to the largest translation";

/// Operating-point search and linearization for one model and a changing parameter set.
/// Holds every buffer, so a map worker reuses one engine for all its points.
pub struct Engine<M: Model> {
    solver: EquilibriumSolver<M>,
    eig: EigenWorkspace,
    a: Vec<f64>,
    nominal: Vec<f64>,
    starts: Vec<Vec<f64>>,
    xs: Vec<f64>,
    rs: Vec<f64>,
    seed: Vec<f64>,
    search: SearchOptions,
    newton: NewtonOptions,
    /// The start sets and `search.z_range` belong to an older parameter set.
    stale: bool,
}

fn eval_err(e: impl std::fmt::Display) -> CliError {
    CliError::analysis(e.to_string())
}

impl<M: Model> Engine<M> {
    /// Engine for the parameter set `p` (already validated).
    pub fn new(p: M::Params) -> Result<Self, CliError> {
        let solver = EquilibriumSolver::<M>::from_params(p).map_err(eval_err)?;
        let n = M::N_STATE;
        let mut e = Engine {
            solver,
            eig: EigenWorkspace::new(n),
            a: vec![0.0; n * n],
            nominal: vec![0.0; n],
            starts: Vec::new(),
            xs: vec![0.0; M::N2 + M::N1],
            rs: vec![0.0; M::N2 + M::N1],
            seed: vec![0.0; n],
            search: SearchOptions::default(),
            newton: NewtonOptions::default(),
            stale: true,
        };
        e.refresh();
        Ok(e)
    }

    /// Replace the parameter set, keeping the buffers.
    pub fn set_params(&mut self, p: M::Params) -> Result<(), CliError> {
        self.solver.set_params(p).map_err(eval_err)?;
        self.refresh();
        Ok(())
    }

    /// The parameter set in use.
    pub fn params(&self) -> &M::Params {
        self.solver.ws.params()
    }

    /// New parameters: the nominal state now (cheap), the start sets on first use (the
    /// continuation hot path never needs them).
    fn refresh(&mut self) {
        M::initial_state(self.solver.ws.params(), &mut self.nominal);
        self.stale = true;
    }

    fn ensure_starts(&mut self) {
        if !self.stale {
            return;
        }
        self.stale = false;
        let n2 = M::N2;
        let ranges: Vec<(f64, f64)> = (0..M::N1)
            .map(|k| {
                let z0 = self.nominal[2 * n2 + k];
                (START_RANGE.0 * z0, START_RANGE.1 * z0)
            })
            .collect();
        self.starts = first_order_starts::<M>(&self.nominal, &ranges, STARTS_PER_STATE);
        self.search.z_range = Some(
            (0..M::N1)
                .map(|k| z_range(self.nominal[2 * n2 + k]))
                .collect(),
        );
    }

    /// The nominal state (`Model::initial_state`).
    pub fn nominal(&self) -> &[f64] {
        &self.nominal
    }

    /// All operating points in the physical range (module docs); `Err` with the reason when
    /// there is none.
    pub fn find_all(&mut self) -> Result<Vec<RtPoint>, CliError> {
        self.ensure_starts();
        match self.solver.find_all(&self.starts, &self.search) {
            Ok(v) => {
                let v = dedup_states(v);
                if v.is_empty() {
                    Err(self.no_point_error(None))
                } else {
                    Ok(v)
                }
            }
            Err(e @ EquilibriumError::NoConvergence { .. }) => Err(self.no_point_error(Some(e))),
            Err(e) => Err(eval_err(e)),
        }
    }

    fn no_point_error(&mut self, e: Option<EquilibriumError>) -> CliError {
        let why = no_operating_point::<M>(self.solver.ws.params());
        let detail = e.map_or(String::new(), |e| format!(" ({e})"));
        CliError::analysis(format!("{}: no operating point: {why}{detail}", M::NAME))
    }

    /// Newton from `prev` (the neighbouring grid point's state); `Some` only when the result is
    /// acceptable as the primary operating point (module docs).
    pub fn continue_from(&mut self, prev: &[f64]) -> Option<RtPoint> {
        let p = self.solver.solve_from(prev, &self.newton).ok()?;
        if !p.compressive {
            return None;
        }
        let n2 = M::N2;
        for k in 0..M::N1 {
            let i = 2 * n2 + k;
            let z0 = self.nominal[i].abs().max(f64::MIN_POSITIVE);
            if (p.state[i] - prev[i]).abs() > CONTINUATION_JUMP * z0 {
                return None;
            }
            let (lo, hi) = z_range(self.nominal[i]);
            if p.state[i] < lo || p.state[i] > hi {
                return None;
            }
        }
        Some(p)
    }

    /// The primary operating point: by continuation from `prev` when given and acceptable,
    /// else by the full search. Also returns the full search's points when it ran.
    pub fn primary(
        &mut self,
        prev: Option<&[f64]>,
    ) -> Result<(RtPoint, Option<Vec<RtPoint>>), CliError> {
        self.primary_from(prev.as_slice())
    }

    /// As [`Self::primary`] with several continuation guesses tried in order (e.g. the secant
    /// predictor from the last two grid points, then the last point itself).
    pub fn primary_from(
        &mut self,
        guesses: &[&[f64]],
    ) -> Result<(RtPoint, Option<Vec<RtPoint>>), CliError> {
        for g in guesses {
            if let Some(p) = self.continue_from(g) {
                return Ok((p, None));
            }
        }
        let all = self.find_all()?;
        let i = primary_index::<M>(&all, &self.nominal).expect("non-empty");
        Ok((all[i].clone(), Some(all)))
    }

    /// Further operating points besides `primary` by the map's rate scan (module docs): with
    /// `q` held at the primary's value, the rate `G_k` of each first-order state is sampled at
    /// [`SCAN_SAMPLES`] values of `z_k` over its physical range; every sign change away from the
    /// primary's own seeds a Newton run from `(q, z_k at the interpolated zero)`. Converged,
    /// in-range, distinct roots are returned. No allocation when there is no sign change.
    pub fn others_near(&mut self, primary: &RtPoint) -> Vec<RtPoint> {
        let (n2, n1) = (M::N2, M::N1);
        let mut found: Vec<RtPoint> = Vec::new();
        for k in 0..n1 {
            let i = 2 * n2 + k;
            let (lo, hi) = z_range(self.nominal[i]);
            let (lo, hi) = if lo.is_finite() && hi.is_finite() {
                (lo, hi)
            } else {
                let z = primary.state[i].abs().max(1.0);
                (primary.state[i] - z, primary.state[i] + z)
            };
            self.xs[..n2].copy_from_slice(&primary.state[..n2]);
            self.xs[n2..].copy_from_slice(&primary.state[2 * n2..]);
            let zp = primary.state[i];
            let mut prev: Option<(f64, f64)> = None;
            for s in 0..SCAN_SAMPLES {
                let z = lo + (hi - lo) * s as f64 / (SCAN_SAMPLES - 1) as f64;
                self.xs[n2 + k] = z;
                if self
                    .solver
                    .ws
                    .residual(Regime::Linearized, &self.xs, &mut self.rs)
                    .is_err()
                {
                    break;
                }
                let g = self.rs[n2 + k];
                if let Some((z0, g0)) = prev {
                    let own = (z0..=z).contains(&zp);
                    if g.is_finite() && g0.is_finite() && (g0 < 0.0) != (g < 0.0) && !own {
                        let zr = z0 - g0 * (z - z0) / (g - g0);
                        self.seed.copy_from_slice(&primary.state);
                        self.seed[i] = zr;
                        if let Ok(p) = self.solver.solve_from(&self.seed, &self.newton) {
                            let zz = p.state[i];
                            let new = !same_state(&p.state, &primary.state)
                                && !found.iter().any(|q| same_state(&q.state, &p.state));
                            if new && zz >= lo && zz <= hi {
                                found.push(p);
                            }
                        }
                    }
                }
                prev = Some((z, g));
            }
        }
        found
    }

    /// All eigenvalues of the state matrix (Eq. 39) at `state`, one per conjugate pair
    /// (im ≥ 0), least stable first. No allocation besides the result.
    pub fn eigenvalues(&mut self, state: &[f64]) -> Result<Vec<Eigen>, CliError> {
        Ok(pairs_once(self.spectrum(state)?))
    }

    /// Build the state matrix (Eq. 39) at `state` into `self.a` and return all its
    /// eigenvalues (balanced Francis QR), the shared step of [`Self::eigenvalues`] and
    /// [`Self::max_real`].
    fn spectrum(&mut self, state: &[f64]) -> Result<&[C64], CliError> {
        let n = M::N_STATE;
        // Reuses Newton's last Jacobian when `state` is the point it just converged to.
        self.solver
            .state_matrix(Regime::Linearized, state, &mut self.a)
            .map_err(eval_err)?;
        self.eig
            .eigenvalues(&self.a, n)
            .map_err(|e| CliError::analysis(format!("{}: eigenvalues: {e}", M::NAME)))
    }

    /// Family (`in-phase` / `out-of-phase` / `localized`) of the eigenvalue `e` at `state` for a
    /// two-instance model (issue 5; `squeal_runtime::family`), `None` for other models or when
    /// its mode shape cannot be computed. Rebuilds the state matrix and one eigenvector.
    pub fn family_of(&mut self, state: &[f64], e: &Eigen) -> Option<&'static str> {
        let names: Vec<&str> = M::dofs().iter().map(|d| d.name).collect();
        let pre = squeal_runtime::family::instance_pair(&names)?;
        let n = M::N_STATE;
        self.solver
            .ws
            .jacobian(Regime::Linearized, state, &mut self.a)
            .ok()?;
        let (v, _) = eigenvector(&self.a, n, C64::new(e.re, e.im), VECTOR_TOL).ok()?;
        let info = squeal_runtime::family::classify(v.as_slice(), &names, pre, None).ok()?;
        Some(match info.family {
            squeal_runtime::family::Family::InPhase => "in-phase",
            squeal_runtime::family::Family::OutOfPhase => "out-of-phase",
            squeal_runtime::family::Family::Localized(_) => "localized",
        })
    }

    /// The largest real part and the frequency of that eigenvalue at `state` without building
    /// the eigenvalue list (the map's hot path).
    pub fn max_real(&mut self, state: &[f64]) -> Result<(f64, f64), CliError> {
        let best = self
            .spectrum(state)?
            .iter()
            .max_by(|a, b| a.re.total_cmp(&b.re).then(a.im.total_cmp(&b.im)))
            .copied()
            .unwrap_or(C64::new(f64::NAN, f64::NAN));
        Ok((best.re, best.im.abs() / (2.0 * std::f64::consts::PI)))
    }

    /// Report form of a runtime operating point: state by name, relative residual, eigenvalues,
    /// outputs, compressive flag.
    pub fn report_point(&mut self, p: &RtPoint, primary: bool) -> Result<OperatingPoint, CliError> {
        let eigenvalues = self.eigenvalues(&p.state)?;
        Ok(OperatingPoint {
            state: state_names::<M>(&p.state),
            residual: p.residual_rel,
            eigenvalues,
            outputs: outputs::<M>(self.solver.ws.params(), &p.state),
            compressive: p.compressive,
            min_contact_compression: p.min_contact_compression,
            primary,
        })
    }

    /// Modal analysis at `p`: every mode with its shape (normalized per DOF kind).
    pub fn modes(&mut self, p: &RtPoint, primary: bool) -> Result<ModesResult, CliError> {
        let point = self.report_point(p, primary)?;
        let n = M::N_STATE;
        // report_point left the state matrix of p in self.a.
        let mut mass = vec![0.0; M::N2];
        M::mass_diag(self.solver.ws.params(), &mut mass);
        let mut modes = Vec::new();
        for e in &point.eigenvalues {
            let lambda = C64::new(e.re, e.im);
            let (v, _res) = eigenvector(&self.a, n, lambda, VECTOR_TOL).map_err(|err| {
                CliError::analysis(format!(
                    "{}: mode shape of λ = {:.6e} {:+.6e}i: {err}",
                    M::NAME,
                    e.re,
                    e.im
                ))
            })?;
            let comps: Vec<C64> = (0..M::N2 + M::N1)
                .map(|i| if i < M::N2 { v[i] } else { v[M::N2 + i] })
                .collect();
            let energy: Vec<f64> = {
                let e: Vec<f64> = (0..M::N2 + M::N1)
                    .map(|i| {
                        if i < M::N2 {
                            mass[i] * comps[i].norm_sqr()
                        } else {
                            0.0
                        }
                    })
                    .collect();
                let total: f64 = e.iter().sum();
                e.iter()
                    .map(|v| if total > 0.0 { v / total } else { 0.0 })
                    .collect()
            };
            let names: Vec<&str> = M::dofs().iter().map(|d| d.name).collect();
            let family = squeal_runtime::family::instance_pair(&names).and_then(|pre| {
                let info = squeal_runtime::family::classify_mode::<M>(
                    self.solver.ws.params(),
                    &p.state,
                    v.as_slice(),
                    pre,
                    "F_rod",
                )
                .ok()?;
                Some(ModeFamily {
                    label: info.family.label(pre),
                    theta_phase_deg: info.theta_phase_deg,
                    lug_load: info.loads.as_ref().map(|l| l.lug),
                    lug_ratio: info.loads.as_ref().map(|l| l.lug_ratio),
                })
            });
            modes.push(Mode {
                eigen: *e,
                shape: normalize_per_kind::<M>(&comps),
                energy,
                family,
            });
        }
        Ok(ModesResult {
            dofs: M::dofs()
                .iter()
                .map(|d| (d.name.to_string(), d.unit.to_string()))
                .collect(),
            point,
            modes,
            normalization: NORMALIZATION.to_string(),
        })
    }
}

/// Physical range of a first-order state with nominal value `z0` (module docs).
fn z_range(z0: f64) -> (f64, f64) {
    if z0 == 0.0 {
        (f64::NEG_INFINITY, f64::INFINITY)
    } else {
        let b = Z_RANGE_FACTOR * z0;
        (b.min(0.0), b.max(0.0))
    }
}

/// Mode-shape components normalized per DOF kind, phase reference the largest translation (or
/// the largest component of the first kind present); `(re, im)` per DOF.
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

/// Eigenvalues with im ≥ 0 (one per conjugate pair), least stable first.
pub fn pairs_once(vals: &[C64]) -> Vec<Eigen> {
    let mut v: Vec<Eigen> = vals
        .iter()
        .filter(|z| z.im >= 0.0)
        .map(|z| Eigen::new(z.re, z.im))
        .collect();
    v.sort_by(|a, b| b.re.total_cmp(&a.re).then(b.im.total_cmp(&a.im)));
    v
}

fn same_state(a: &[f64], b: &[f64]) -> bool {
    a.iter()
        .zip(b)
        .all(|(x, y)| (x - y).abs() <= 1e-6 * x.abs().max(y.abs()).max(1e-9))
}

fn dedup_states(v: Vec<RtPoint>) -> Vec<RtPoint> {
    let mut out: Vec<RtPoint> = Vec::with_capacity(v.len());
    for p in v {
        if !out.iter().any(|q| same_state(&q.state, &p.state)) {
            out.push(p);
        }
    }
    out
}

/// Index of the primary operating point (module docs); `None` for an empty slice.
pub fn primary_index<M: Model>(points: &[RtPoint], nominal: &[f64]) -> Option<usize> {
    let n2 = M::N2;
    let tilt = |p: &RtPoint| -> f64 {
        M::dofs()
            .iter()
            .take(n2)
            .enumerate()
            .filter(|(_, d)| d.kind == DofKind::Rotation)
            .map(|(i, _)| p.state[i].abs())
            .sum()
    };
    let zdev = |p: &RtPoint| -> f64 {
        (0..M::N1)
            .map(|k| {
                let (z, z0) = (p.state[2 * n2 + k], nominal[2 * n2 + k]);
                (z - z0).abs() / z0.abs().max(1e-12)
            })
            .fold(0.0, f64::max)
    };
    let mut best: Option<usize> = None;
    for (i, p) in points.iter().enumerate() {
        let Some(b) = best else {
            best = Some(i);
            continue;
        };
        let q = &points[b];
        let (tp, tq) = (tilt(p), tilt(q));
        let better = if p.compressive != q.compressive {
            p.compressive
        } else if (tp - tq).abs() > 1e-6 * tp.max(tq) {
            tp < tq
        } else {
            zdev(p) < zdev(q)
        };
        if better {
            best = Some(i);
        }
    }
    best
}

/// State by name in state order: q, then `<name>_dot` for q̇, then the first-order states.
pub fn state_names<M: Model>(state: &[f64]) -> Vec<(String, f64)> {
    let (n2, dofs) = (M::N2, M::dofs());
    let mut v = Vec::with_capacity(state.len());
    for (i, d) in dofs.iter().take(n2).enumerate() {
        v.push((d.name.to_string(), state[i]));
    }
    for (i, d) in dofs.iter().take(n2).enumerate() {
        v.push((format!("{}_dot", d.name), state[n2 + i]));
    }
    for (k, d) in dofs.iter().skip(n2).enumerate() {
        v.push((d.name.to_string(), state[2 * n2 + k]));
    }
    v
}

/// The model's named outputs at `state` (Regime::Linearized, as at operating points).
pub fn outputs<M: Model>(p: &M::Params, state: &[f64]) -> Vec<(String, f64)> {
    let info = M::output_info();
    let mut out = vec![0.0; info.len()];
    M::outputs::<f64>(p, Regime::Linearized, state, &mut out);
    info.iter()
        .zip(out)
        .map(|(i, v)| (i.name.to_string(), v))
        .collect()
}

/// Solve the force rows `F(q, 0, z) = 0` for `q` with `z` fixed (Newton with the exact
/// Jacobian block ∂F/∂q); `x = [q, z]` is updated in place. True when converged.
fn balance_forces<M: Model>(ws: &mut Workspace<M>, x: &mut [f64]) -> bool {
    let (n2, m) = (M::N2, M::N2 + M::N1);
    let mut r = vec![0.0; m];
    let mut jac = vec![0.0; m * m];
    let mut kq = vec![0.0; n2 * n2];
    M::stiffness_matrix(ws.params(), &mut kq);
    for _ in 0..60 {
        if ws
            .residual_jacobian(Regime::Linearized, x, &mut r, &mut jac)
            .is_err()
        {
            return false;
        }
        let scale = (0..n2)
            .map(|i| (0..n2).map(|j| (kq[i * n2 + j] * x[j]).abs()).sum::<f64>())
            .fold(0.0, f64::max)
            .max(r[..n2].iter().fold(0.0, |a: f64, v| a.max(v.abs())))
            .max(1e-300);
        let rel = r[..n2].iter().fold(0.0, |a: f64, v| a.max(v.abs())) / scale;
        if !rel.is_finite() {
            return false;
        }
        if rel <= 1e-11 {
            return true;
        }
        // Dense Gaussian elimination with partial pivoting on the n2 × n2 block.
        let mut a: Vec<f64> = (0..n2)
            .flat_map(|i| jac[i * m..i * m + n2].to_vec())
            .collect();
        let mut b: Vec<f64> = r[..n2].iter().map(|v| -v).collect();
        for c in 0..n2 {
            let piv = (c..n2)
                .max_by(|&i, &j| a[i * n2 + c].abs().total_cmp(&a[j * n2 + c].abs()))
                .unwrap_or(c);
            if a[piv * n2 + c] == 0.0 {
                return false;
            }
            if piv != c {
                for j in 0..n2 {
                    a.swap(c * n2 + j, piv * n2 + j);
                }
                b.swap(c, piv);
            }
            for i in c + 1..n2 {
                let f = a[i * n2 + c] / a[c * n2 + c];
                for j in c..n2 {
                    a[i * n2 + j] -= f * a[c * n2 + j];
                }
                b[i] -= f * b[c];
            }
        }
        for c in (0..n2).rev() {
            let s: f64 = (c + 1..n2).map(|j| a[c * n2 + j] * b[j]).sum();
            b[c] = (b[c] - s) / a[c * n2 + c];
        }
        for i in 0..n2 {
            x[i] += b[i];
        }
    }
    false
}

/// Why there is no operating point: with the forces balanced at each value of the first-order
/// states over the physical range, does each rate keep one sign? For the single-wheel model
/// (outputs `T`, `F_drag`, parameter `R_r`) the reason is stated in terms of brake torque and
/// tire drag torque.
pub fn no_operating_point<M: Model>(p: &M::Params) -> String {
    let (n2, n1) = (M::N2, M::N1);
    if n1 == 0 {
        return "Newton did not converge from the nominal state".to_string();
    }
    let Ok(mut ws) = Workspace::<M>::new(p.clone()) else {
        return "the parameters cannot be evaluated".to_string();
    };
    let mut nominal = vec![0.0; M::N_STATE];
    M::initial_state(p, &mut nominal);
    let info = M::output_info();
    let idx = |name: &str| info.iter().position(|o| o.name == name);
    let (it, idrag) = (idx("T"), idx("F_drag"));
    let r_r = p.get("R_r");
    let mut reasons = Vec::new();
    for k in 0..n1 {
        let z0 = nominal[2 * n2 + k];
        let name = M::dofs()[n2 + k].name;
        let (lo, hi) = if z0 == 0.0 {
            (-1.0, 1.0)
        } else {
            let b = Z_RANGE_FACTOR * z0;
            (b.min(0.0), b.max(0.0))
        };
        let samples = 61;
        let mut x = vec![0.0; n2 + n1];
        x[..n2].copy_from_slice(&nominal[..n2]);
        for (j, v) in x[n2..].iter_mut().enumerate() {
            *v = nominal[2 * n2 + j];
        }
        let (mut rmin, mut rmax) = (f64::INFINITY, f64::NEG_INFINITY);
        let (mut tmin, mut dmax) = (f64::INFINITY, f64::NEG_INFINITY);
        let mut balanced = 0;
        let mut state = vec![0.0; M::N_STATE];
        let mut out = vec![0.0; info.len()];
        // Scan from the nominal value outwards so each force balance starts near the last.
        let mut zs: Vec<f64> = (0..samples)
            .map(|s| lo + (hi - lo) * s as f64 / (samples - 1) as f64)
            .collect();
        zs.sort_by(|a, b| (a - z0).abs().total_cmp(&(b - z0).abs()));
        for z in zs {
            x[n2 + k] = z;
            if !balance_forces::<M>(&mut ws, &mut x) {
                continue;
            }
            balanced += 1;
            squeal_runtime::jacobian::expand_unknowns::<M>(&x, &mut state);
            let (_, rate) = ws.forces(Regime::Linearized, &state);
            let g = rate[k];
            rmin = rmin.min(g);
            rmax = rmax.max(g);
            M::outputs::<f64>(p, Regime::Linearized, &state, &mut out);
            if let (Some(it), Some(id)) = (it, idrag) {
                tmin = tmin.min(out[it]);
                dmax = dmax.max(out[id]);
            }
        }
        if balanced == 0 {
            reasons.push(format!(
                "the force balance (Eq. 35 without the `{name}` row) has no solution near the nominal state"
            ));
            continue;
        }
        if rmax < 0.0 || rmin > 0.0 {
            let sign = if rmax < 0.0 { "negative" } else { "positive" };
            let mut s = format!(
                "with the forces balanced, the rate of `{name}` stays {sign} for every `{name}` in [{lo:.4}, {hi:.4}] (between {rmin:.4e} and {rmax:.4e} per second)"
            );
            if let (Some(_), Some(_), Some(rr)) = (it, idrag, r_r) {
                s.push_str(&format!(
                    ": brake torque T = {tmin:.4e} lb·in exceeds the largest tire drag torque F_drag·R_r = {:.4e} lb·in, what the tire can hold: the wheel skids",
                    dmax * rr
                ));
            }
            reasons.push(s);
        }
    }
    if reasons.is_empty() {
        "Newton found no root in the physical range from any start (the rates change sign, so a root may lie outside the start set)".to_string()
    } else {
        reasons.join("; ")
    }
}

/// All operating points at `p` (full search), primary marked, primary first.
pub fn operating_points<M: Model>(p: &M::Params) -> Result<Vec<OperatingPoint>, CliError> {
    let mut e = Engine::<M>::new(p.clone())?;
    let all = e.find_all()?;
    let ip = primary_index::<M>(&all, e.nominal()).expect("non-empty");
    let mut out = Vec::with_capacity(all.len());
    out.push(e.report_point(&all[ip], true)?);
    for (i, q) in all.iter().enumerate() {
        if i != ip {
            out.push(e.report_point(q, false)?);
        }
    }
    Ok(out)
}

/// Modes at the primary operating point (the issue's `modes` command); further operating
/// points follow when there are several.
pub fn modes<M: Model>(p: &M::Params) -> Result<Vec<ModesResult>, CliError> {
    let mut e = Engine::<M>::new(p.clone())?;
    let all = e.find_all()?;
    let ip = primary_index::<M>(&all, e.nominal()).expect("non-empty");
    let mut out = vec![e.modes(&all[ip], true)?];
    for (i, q) in all.iter().enumerate() {
        if i != ip {
            out.push(e.modes(q, false)?);
        }
    }
    Ok(out)
}

fn set_param<P: ParamSet>(p: &mut P, name: &str, v: f64) -> Result<(), CliError> {
    match squeal_runtime::params::set_value(p, name, v) {
        n if n > 0 => Ok(()),
        _ => Err(CliError::input(format!(
            "the model has no parameter `{name}`"
        ))),
    }
}

/// Per-worker state of a map or sweep: the engine (buffers) and the primary states of the last
/// two points of the current row, for the secant predictor `2 s₁ − s₀` of the continuation.
pub struct Worker<M: Model> {
    engine: Option<Engine<M>>,
    last: Vec<f64>,
    before: Vec<f64>,
    guess: Vec<f64>,
    /// How many of `last`, `before` hold states of the current row (0, 1 or 2).
    known: usize,
}

impl<M: Model> Default for Worker<M> {
    fn default() -> Self {
        let n = M::N_STATE;
        Worker {
            engine: None,
            last: vec![0.0; n],
            before: vec![0.0; n],
            guess: vec![0.0; n],
            known: 0,
        }
    }
}

impl<M: Model> Worker<M> {
    /// Start a row from `state` (the primary operating point of its first point), or from
    /// nothing (the next point runs the full search).
    pub fn seed(&mut self, state: Option<&[f64]>) {
        match state {
            Some(s) => {
                self.last.copy_from_slice(s);
                self.known = 1;
            }
            None => self.known = 0,
        }
    }
}

/// How much a map point computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Count {
    /// Primary only (the benchmark's hot path).
    PrimaryOnly,
    /// Primary plus the rate scan ([`Engine::others_near`]) — the CLI default.
    Reduced,
    /// Full multi-start search at every point.
    Full,
}

/// One grid point: parameters `p` with continuation from the worker's last state (`None` at a
/// row start). A point where there is no operating point is an empty [`GridPoint`].
pub fn grid_point<M: Model>(
    w: &mut Worker<M>,
    p: M::Params,
    continue_row: bool,
    count: Count,
) -> Result<GridPoint, CliError> {
    if let Err(v) = p.validate() {
        // A grid value outside a parameter's constraint is bad input, not a missing point.
        return Err(CliError::input(format!(
            "invalid parameters: {}",
            v.join("; ")
        )));
    }
    let engine = match &mut w.engine {
        Some(e) => {
            e.set_params(p)?;
            e
        }
        slot => slot.insert(Engine::<M>::new(p)?),
    };
    if !continue_row {
        w.known = 0;
    }
    if w.known == 2 {
        for ((g, a), b) in w.guess.iter_mut().zip(&w.last).zip(&w.before) {
            *g = 2.0 * a - b;
        }
    }
    let guesses: &[&[f64]] = match w.known {
        0 => &[],
        1 => &[&w.last],
        _ => &[&w.guess, &w.last],
    };
    let (primary, all) = match engine.primary_from(guesses) {
        Ok(v) => v,
        Err(e) if e.kind == crate::ErrorKind::Analysis => {
            w.known = 0;
            return Ok(GridPoint::default());
        }
        Err(e) => return Err(e),
    };
    let others: Vec<RtPoint> = match (count, all) {
        (Count::PrimaryOnly, _) => Vec::new(),
        (Count::Full, Some(all)) | (Count::Reduced, Some(all)) => all
            .into_iter()
            .filter(|q| !same_state(&q.state, &primary.state))
            .collect(),
        (Count::Full, None) => engine
            .find_all()
            .map(|v| {
                v.into_iter()
                    .filter(|q| !same_state(&q.state, &primary.state))
                    .collect()
            })
            .unwrap_or_default(),
        (Count::Reduced, None) => engine.others_near(&primary),
    };
    let mut points = Vec::with_capacity(1 + others.len());
    let eigenvalues = engine.eigenvalues(&primary.state)?;
    // The family of the most unstable mode (two-instance models only; one eigenvector at
    // unstable points).
    let family = if is_unstable(&eigenvalues) {
        least_stable(&eigenvalues).and_then(|i| engine.family_of(&primary.state, &eigenvalues[i]))
    } else {
        None
    };
    points.push(PointSummary {
        residual: primary.residual_rel,
        eigenvalues,
        primary: true,
        family,
    });
    for q in &others {
        points.push(PointSummary {
            residual: q.residual_rel,
            eigenvalues: engine.eigenvalues(&q.state)?,
            primary: false,
            family: None,
        });
    }
    std::mem::swap(&mut w.last, &mut w.before);
    w.last.copy_from_slice(&primary.state);
    w.known = (w.known + 1).min(2);
    Ok(GridPoint { points })
}

/// Stability map over `x × y` (row-major `k = iy·nx + ix`). The first column is computed first,
/// by continuation along `y` (the full search only at its first point and where continuation
/// fails); then the rows run in parallel, each by continuation along `x` from its first-column
/// point. Deterministic: every point's result depends only on its row's and column's
/// predecessors, never on the thread schedule.
pub fn map<M: Model>(
    base: &M::Params,
    x: &RangeSpec,
    y: &RangeSpec,
    count: Count,
    progress: &Progress,
) -> Result<Vec<GridPoint>, CliError> {
    let (xs, ys) = (x.values(), y.values());
    let point = |w: &mut Worker<M>, ix: usize, iy: usize, continuing: bool| {
        let mut p = base.clone();
        set_param(&mut p, &x.name, xs[ix])?;
        set_param(&mut p, &y.name, ys[iy])?;
        grid_point(w, p, continuing, count).map_err(|e| {
            CliError::new(
                e.kind,
                format!(
                    "grid point {}={}, {}={}: {}",
                    x.name, xs[ix], y.name, ys[iy], e.message
                ),
            )
        })
    };
    // first column, in order, continuing along y; keep each primary state as its row's seed
    let mut w = Worker::<M>::default();
    let mut first: Vec<(GridPoint, Option<Vec<f64>>)> = Vec::with_capacity(ys.len());
    for iy in 0..ys.len() {
        let g = point(&mut w, 0, iy, iy > 0)?;
        let seed = (w.known > 0 && !g.points.is_empty()).then(|| w.last.clone());
        first.push((g, seed));
    }
    crate::grid::map_rows_init(
        xs.len(),
        ys.len(),
        progress,
        Worker::<M>::default,
        |w, ix, iy| {
            if ix == 0 {
                let (g, seed) = &first[iy];
                w.seed(seed.as_deref());
                return Ok(g.clone());
            }
            point(w, ix, iy, true)
        },
    )
}

/// One-parameter sweep with continuation; every operating point found (full search where
/// continuation is not accepted, else the reduced count) with its eigenvalues.
pub fn sweep<M: Model>(
    base: &M::Params,
    param: &RangeSpec,
    progress: &Progress,
) -> Result<Vec<GridPoint>, CliError> {
    let vals = param.values();
    let mut w = Worker::<M>::default();
    let mut out = Vec::with_capacity(vals.len());
    for (i, v) in vals.iter().enumerate() {
        let mut p = base.clone();
        set_param(&mut p, &param.name, *v)?;
        let g = grid_point(&mut w, p, i > 0, Count::Full)
            .map_err(|e| CliError::new(e.kind, format!("{}={v}: {}", param.name, e.message)))?;
        out.push(g);
        progress.inc(1);
    }
    Ok(out)
}
