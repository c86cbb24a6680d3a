//! Continuation of operating points in one parameter: the branch of the primary operating point
//! from START to STOP, with its stability, and the special points on it — folds, where the
//! branch turns back (an operating point is born or dies), and Hopf points, where a complex
//! pair of eigenvalues crosses the imaginary axis (squeal starts or stops), each with its
//! first Lyapunov coefficient (soft or hard onset).
//!
//! # Method
//!
//! The branch is the curve `r(x, p) = 0` (Eq. 35 in the unknowns `x = [q, z]` and the parameter
//! p), traced by pseudo-arclength continuation ([`crate::arclength`]) from the primary operating
//! point at START ([`crate::operating_point`]). The step length is measured in scaled
//! unknowns: the parameter by the length of the range, each `x_j` by how much it would change
//! over the whole range at the start's rate `|dx_j/dp|·|STOP − START|` (at least 10⁻³ of its
//! value), grown to the largest change seen so far — so every unknown counts by its own
//! variation whatever its unit. The parameter moves by at most `|STOP − START| / resolution`
//! per step ([`ContinuationOptions::resolution`]). The branch ends when it reaches STOP, when it
//! turns back to START, when a first-order state leaves its physical range (between 0 and 1.5
//! times its nominal value, docs/conventions.md), after [`ContinuationOptions::max_steps`]
//! steps, or when the corrector fails at every step length ([`EndReason`]).
//!
//! At every point the eigenvalues of the state matrix (Eq. 39) give the stability
//! ([`crate::stability::verdict`]). A **fold** is where the parameter component of the tangent
//! changes sign between two points; a **Hopf point** where a complex eigenvalue, matched to
//! the nearest one of the previous point, changes the sign of its real part (beyond the
//! stability tolerance on at least one side: eigenvalues that stay on the axis, as in an
//! undamped model, are not crossings). Each is bracketed on the branch by regula falsi on its test
//! function (the tangent's parameter component, the real part of the matched eigenvalue), then
//! located by Newton's method on its augmented system ([`crate::fold`], [`crate::hopf`]) to the
//! relative residual 10⁻¹⁰. A crossing whose system does not converge, or converges outside
//! its bracket, is named in [`Branch::notes`], never reported as a point.
//!
//! Two crossings within one step (a pair that crosses and recrosses) are not seen; the step
//! bound keeps them at least `|STOP − START| / resolution` apart.

use serde::Serialize;
use squeal_runtime::eigen::{EigenWorkspace, C64};
use squeal_runtime::equilibrium::residual_scales;
use squeal_runtime::jacobian::expand_unknowns;
use squeal_runtime::{Model, ParamSet};

use crate::arclength::{newton, tangent, Corrector, Curve, Solved, Steps, Tracer};
use crate::derivatives::{eval_err, Jets, REGIME};
use crate::error::{Error, Ref, Result};
use crate::fold::{FoldPoint, FoldSystem};
use crate::hopf::{hopf_point, solve_hopf, Guess, HopfPoint};
use crate::msg;
use crate::operating_point::{z_range, Engine};
use crate::params::set_param;
use crate::progress::{advance, Progress};
use crate::ser::{number_text, ser_f64};
use crate::stability::{least_stable, pairs_once, spectral_radius, verdict, STABILITY_TOL};

/// Sub-steps in which a crossing eigenvalue is followed before it is located.
pub const SUB_STEPS: usize = 4;
/// Default bound on the number of continuation steps.
pub const DEFAULT_MAX_STEPS: usize = 2000;
/// Largest bound on the number of steps a request may set.
pub const MAX_STEPS: usize = 100_000;
/// Default resolution: the parameter moves by at most 1/50 of its range per step.
pub const DEFAULT_RESOLUTION: usize = 50;
/// Largest resolution a request may set.
pub const MAX_RESOLUTION: usize = 10_000;

/// A parameter and the interval it is continued over.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ParamRange {
    pub name: String,
    #[serde(serialize_with = "ser_f64")]
    pub start: f64,
    #[serde(serialize_with = "ser_f64")]
    pub stop: f64,
}

impl ParamRange {
    pub fn new(name: impl Into<String>, start: f64, stop: f64) -> ParamRange {
        ParamRange {
            name: name.into(),
            start,
            stop,
        }
    }

    /// `(min, max)` of the interval.
    pub fn bounds(&self) -> (f64, f64) {
        (self.start.min(self.stop), self.start.max(self.stop))
    }

    /// The interval's length.
    pub fn length(&self) -> f64 {
        (self.stop - self.start).abs()
    }

    /// Check the range given as `input` against parameter set `P`: a known parameter, finite
    /// and distinct ends.
    pub fn check<P: ParamSet>(&self, input: Ref) -> Result<()> {
        crate::params::check_name::<P>(&self.name, input)?;
        let discrete = !P::named_values(&self.name).is_empty()
            || crate::params::targets_or_none::<P>(&self.name)
                .iter()
                .any(|t| !P::named_values(t).is_empty());
        if discrete {
            return Err(Error::request(msg![
                input,
                format!(
                    ": `{}` is a discrete selector (it takes named values): it cannot be \
                     continued; set it with --set and continue another parameter",
                    self.name
                )
            ]));
        }
        for (what, v) in [("START", self.start), ("STOP", self.stop)] {
            if !v.is_finite() {
                return Err(Error::request(msg![
                    input,
                    format!(": {what} {v} of `{}` is not finite", self.name)
                ]));
            }
        }
        if self.start == self.stop || !(self.length().is_finite()) {
            return Err(Error::request(msg![
                input,
                format!(
                    ": START and STOP of `{}` must differ by a finite amount (got {} and {})",
                    self.name,
                    number_text(self.start),
                    number_text(self.stop)
                )
            ]));
        }
        Ok(())
    }
}

/// Bounds of a continuation's work.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ContinuationOptions {
    /// The branch ends after this many steps (1 to [`MAX_STEPS`]).
    pub max_steps: usize,
    /// The parameter moves by at most `|STOP − START| / resolution` per step (1 to
    /// [`MAX_RESOLUTION`]).
    pub resolution: usize,
}

impl Default for ContinuationOptions {
    fn default() -> Self {
        ContinuationOptions {
            max_steps: DEFAULT_MAX_STEPS,
            resolution: DEFAULT_RESOLUTION,
        }
    }
}

impl ContinuationOptions {
    pub fn check(&self) -> Result<()> {
        if !(1..=MAX_STEPS).contains(&self.max_steps) {
            return Err(Error::request(format!(
                "max_steps {} must be from 1 to {MAX_STEPS}",
                self.max_steps
            )));
        }
        if !(1..=MAX_RESOLUTION).contains(&self.resolution) {
            return Err(Error::request(format!(
                "resolution {} must be from 1 to {MAX_RESOLUTION}",
                self.resolution
            )));
        }
        Ok(())
    }
}

/// One point of a branch.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BranchPoint {
    /// The parameter's value.
    #[serde(serialize_with = "ser_f64")]
    pub value: f64,
    /// The operating point's unknowns `[q, z]`, named by [`Branch::unknowns`].
    pub x: Vec<f64>,
    /// Largest real part of the eigenvalues of the state matrix (1/s).
    #[serde(serialize_with = "ser_f64")]
    pub max_real: f64,
    /// Frequency of the least stable eigenvalue (Hz).
    #[serde(serialize_with = "ser_f64")]
    pub freq_hz: f64,
    /// `Some(true)` stable, `Some(false)` unstable, `None` undetermined
    /// ([`crate::stability::Verdict`]).
    pub stable: Option<bool>,
    /// Eigenvalues with a real part above the stability tolerance (each of a pair counted).
    pub n_unstable: usize,
    /// The contact is compressive everywhere (or the model has none).
    pub compressive: bool,
    /// Relative residual of Eq. 35 at the point.
    #[serde(serialize_with = "ser_f64")]
    pub residual: f64,
}

impl BranchPoint {
    /// `stable`, `unstable` or `undetermined`.
    pub fn stability_word(&self) -> &'static str {
        match self.stable {
            Some(true) => "stable",
            Some(false) => "unstable",
            None => "undetermined",
        }
    }
}

/// A special point of a branch.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "lowercase")]
pub enum Special {
    Fold(FoldPoint),
    Hopf(HopfPoint),
}

impl Special {
    /// `fold` or `hopf`.
    pub fn kind(&self) -> &'static str {
        match self {
            Special::Fold(_) => "fold",
            Special::Hopf(_) => "hopf",
        }
    }
    /// The continued parameter's value at the point.
    pub fn value(&self) -> f64 {
        match self {
            Special::Fold(f) => f.value(),
            Special::Hopf(h) => h.value(),
        }
    }
}

/// A special point and where it lies on the branch.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SpecialPoint {
    /// Index of the branch point before it (it lies between points `after` and `after + 1`).
    pub after: usize,
    #[serde(flatten)]
    pub point: Special,
}

/// Why a branch ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum EndReason {
    /// It reached STOP.
    Stop,
    /// It turned back (a fold) and reached START.
    Start,
    /// A first-order state left its physical range.
    PhysicalRange,
    /// The step bound was reached.
    MaxSteps,
    /// The corrector failed at every step length.
    Corrector,
}

/// The end of a branch: the reason and a one-line explanation.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BranchEnd {
    pub reason: EndReason,
    pub message: String,
}

/// A branch of operating points in one parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Branch {
    pub param: ParamRange,
    /// Names of the operating point's unknowns `[q, z]` (DOFs, then first-order states).
    pub unknowns: Vec<String>,
    pub points: Vec<BranchPoint>,
    /// Folds and Hopf points in the order met along the branch.
    pub special: Vec<SpecialPoint>,
    pub end: BranchEnd,
    /// Crossings seen but not located (module docs), one line each.
    pub notes: Vec<String>,
}

impl Branch {
    /// The Hopf points, in branch order.
    pub fn hopf_points(&self) -> impl Iterator<Item = &HopfPoint> {
        self.special.iter().filter_map(|s| match &s.point {
            Special::Hopf(h) => Some(h),
            _ => None,
        })
    }
    /// The folds, in branch order.
    pub fn folds(&self) -> impl Iterator<Item = &FoldPoint> {
        self.special.iter().filter_map(|s| match &s.point {
            Special::Fold(f) => Some(f),
            _ => None,
        })
    }
}

/// The quantity `name` — a model output, DOF or first-order state
/// ([`crate::simulate::columns::resolve`]), the model's declared signal when `None` — at every
/// point of `branch`, on top of `base`: `(name, unit, values)`. Rates and accelerations are 0
/// at operating points.
pub fn branch_quantity<M: Model>(
    base: &M::Params,
    branch: &Branch,
    name: Option<&str>,
) -> Result<(String, String, Vec<f64>)> {
    use crate::simulate::columns::{parse_columns, signal, Col};
    let (col, name, unit) = match name {
        Some(n) => parse_columns::<M>(&[n.to_string()])?.remove(0),
        None => signal::<M>()?,
    };
    let mut p = base.clone();
    let mut s = vec![0.0; M::N_STATE];
    let mut values = Vec::with_capacity(branch.points.len());
    for bp in &branch.points {
        set_param(&mut p, &branch.param.name, bp.value, msg![Ref::Param])?;
        expand_unknowns::<M>(&bp.x, &mut s);
        values.push(match col {
            Col::State(i) => s[i],
            Col::Deriv(_) => 0.0,
            Col::Output(j) => crate::operating_point::outputs::<M>(&p, &s)[j].1,
        });
    }
    Ok((name, unit, values))
}

/// Names of the operating-point unknowns `[q, z]`.
pub fn unknown_names<M: Model>() -> Vec<String> {
    M::dofs().iter().map(|d| d.name.to_string()).collect()
}

/// The branch of operating points `r(x, p) = 0` as a [`Curve`] in `u = [x, p]`.
pub(crate) struct EquilibriumCurve<M: Model> {
    pub jets: Jets<M>,
    pub name: String,
    k: Vec<f64>,
    s: Vec<f64>,
    rp: Vec<f64>,
    jr: Vec<f64>,
    r: Vec<f64>,
    scales: Vec<f64>,
}

impl<M: Model> EquilibriumCurve<M> {
    pub fn new(jets: Jets<M>, name: &str) -> Self {
        let (n, n2, m) = (M::N_STATE, M::N2, M::N2 + M::N1);
        EquilibriumCurve {
            jets,
            name: name.to_string(),
            k: vec![0.0; n2 * n2],
            s: vec![0.0; n],
            rp: vec![0.0; n],
            jr: vec![0.0; m * m],
            r: vec![0.0; m],
            scales: vec![0.0; m],
        }
    }

    /// Set the parameter to `p` when it differs.
    pub fn at(&mut self, p: f64) -> Result<()> {
        if self.jets.param(&self.name) != p {
            self.jets.set_param(&self.name, p)?;
        }
        Ok(())
    }
}

impl<M: Model> Curve for EquilibriumCurve<M> {
    fn unknowns(&self) -> usize {
        M::N2 + M::N1 + 1
    }
    fn equations(&self) -> usize {
        M::N2 + M::N1
    }
    fn eval(&mut self, u: &[f64], g: &mut [f64], jac: &mut [f64]) -> Result<()> {
        let (n2, m) = (M::N2, M::N2 + M::N1);
        self.at(u[m])?;
        self.jets
            .ws
            .residual_jacobian(REGIME, &u[..m], &mut self.r, &mut self.jr)
            .map_err(eval_err)?;
        expand_unknowns::<M>(&u[..m], &mut self.s);
        let s = self.s.clone();
        let name = self.name.clone();
        self.jets
            .param_derivatives(&name, &s, &[], &mut self.rp, &mut [], &mut [])?;
        g.copy_from_slice(&self.r);
        for i in 0..m {
            jac[i * (m + 1)..i * (m + 1) + m].copy_from_slice(&self.jr[i * m..(i + 1) * m]);
            jac[i * (m + 1) + m] = self.rp[n2 + i];
        }
        M::stiffness_matrix(self.jets.params(), &mut self.k);
        residual_scales::<M>(&self.k, &u[..m], &self.r, &self.jr, &mut self.scales);
        Ok(())
    }
    fn rel_residual(&self, _u: &[f64], g: &[f64], _jac: &[f64]) -> f64 {
        g.iter()
            .zip(&self.scales)
            .map(|(r, s)| if *r == 0.0 { 0.0 } else { r.abs() / s })
            .fold(0.0, f64::max)
    }
}

/// The eigenvalues of the state matrix at a point of the curve (its parameters set), and the
/// point's summary.
struct Spectrum {
    values: Vec<C64>,
}

fn spectrum<M: Model>(
    curve: &mut EquilibriumCurve<M>,
    eig: &mut EigenWorkspace,
    p: &Solved,
) -> Result<(Spectrum, BranchPoint)> {
    let (n, m) = (M::N_STATE, M::N2 + M::N1);
    curve.at(p.u[m])?;
    let mut s = vec![0.0; n];
    expand_unknowns::<M>(&p.u[..m], &mut s);
    let mut jr = vec![0.0; m * m];
    for i in 0..m {
        jr[i * m..(i + 1) * m].copy_from_slice(&p.jac[i * (m + 1)..i * (m + 1) + m]);
    }
    let mut a = vec![0.0; n * n];
    curve
        .jets
        .ws
        .jacobian_from_residual(REGIME, &s, &jr, &mut a)
        .map_err(eval_err)?;
    let values = eig
        .eigenvalues(&a, n)
        .map_err(|e| Error::analysis(format!("{}: eigenvalues: {e}", M::NAME)))?
        .to_vec();
    let eigs = pairs_once(&values);
    let rho = spectral_radius(&eigs);
    let best = least_stable(&eigs).map(|i| eigs[i]);
    let mcc = M::min_contact_compression(curve.jets.params(), &s);
    let point = BranchPoint {
        value: p.u[m],
        x: p.u[..m].to_vec(),
        max_real: best.map_or(f64::NAN, |e| e.re),
        freq_hz: best.map_or(f64::NAN, |e| e.freq_hz),
        stable: verdict(&eigs).stable(),
        n_unstable: values.iter().filter(|z| z.re > STABILITY_TOL * rho).count(),
        compressive: mcc.is_none_or(|c| c >= 0.0),
        residual: p.rel_residual,
    };
    Ok((Spectrum { values }, point))
}

/// Complex eigenvalues of `b` whose nearest complex eigenvalue of `a` lies on the other side of
/// the imaginary axis, at least one of the two beyond the stability tolerance (a point of the
/// branch may land on the crossing; eigenvalues on the axis at both ends, as of an undamped
/// model, do not cross): `(λ_a, λ_b)` pairs.
pub(crate) fn complex_crossings(a: &[C64], b: &[C64]) -> Vec<(C64, C64)> {
    let rho = a.iter().chain(b).map(|z| z.norm()).fold(0.0, f64::max);
    let tol = STABILITY_TOL * rho;
    let class = |z: &C64| {
        if z.re > tol {
            1
        } else if z.re < -tol {
            -1
        } else {
            0
        }
    };
    let upper = |v: &[C64]| -> Vec<C64> { v.iter().filter(|z| z.im > tol).copied().collect() };
    let (ua, ub) = (upper(a), upper(b));
    let mut used = vec![false; ua.len()];
    let mut out = Vec::new();
    for zb in &ub {
        let best = ua
            .iter()
            .enumerate()
            .filter(|(i, _)| !used[*i])
            .min_by(|x, y| (*x.1 - zb).norm().total_cmp(&(*y.1 - zb).norm()));
        if let Some((i, za)) = best {
            used[i] = true;
            let resolved = class(za) != 0 || class(zb) != 0;
            if resolved && za.re * zb.re < 0.0 {
                out.push((*za, *zb));
            }
        }
    }
    out
}

/// The number of complex pairs (upper members) with a real part above the stability
/// tolerance; `None` when one lies on the axis within it.
pub(crate) fn unstable_pairs(values: &[C64]) -> Option<usize> {
    let rho = values.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let tol = STABILITY_TOL * rho;
    let upper = values.iter().filter(|z| z.im > tol);
    if upper.clone().any(|z| z.re.abs() <= tol) {
        return None;
    }
    Some(upper.filter(|z| z.re > tol).count())
}

/// The complex eigenvalue of `values` nearest `target`.
fn nearest(values: &[C64], target: C64) -> Option<C64> {
    values
        .iter()
        .filter(|z| z.im > 0.0)
        .min_by(|a, b| (*a - target).norm().total_cmp(&(*b - target).norm()))
        .copied()
}

/// The continuation of the module docs, on top of `base`.
pub fn continuation<M: Model>(
    base: &M::Params,
    range: &ParamRange,
    opts: &ContinuationOptions,
    progress: &dyn Progress,
) -> Result<Branch> {
    range.check::<M::Params>(Ref::Param)?;
    opts.check()?;
    let name = range.name.as_str();
    let (lo, hi) = range.bounds();
    for v in [range.start, range.stop] {
        let mut p = base.clone();
        set_param(&mut p, name, v, msg![Ref::Param])?;
        crate::params::validate(&p).map_err(|e| e.context(format!("{name}={}", number_text(v))))?;
    }
    let mut p0 = base.clone();
    set_param(&mut p0, name, range.start, msg![Ref::Param])?;
    let start_state = {
        let mut e = Engine::<M>::new(p0.clone())?;
        let (root, _) = e
            .primary(None)
            .map_err(|e| e.context(format!("{name}={} (START)", number_text(range.start))))?;
        root.state
    };
    let (n2, m) = (M::N2, M::N2 + M::N1);
    let mut x0 = vec![0.0; m];
    squeal_runtime::jacobian::reduce_state::<M>(&start_state, &mut x0);
    let mut curve = EquilibriumCurve::new(Jets::<M>::new(p0)?, name);
    let corrector = Corrector::default();
    let mut u0 = x0.clone();
    u0.push(range.start);
    // the start as a solved point of the curve, then its parameter tangent dx/dp
    let mut e0 = vec![0.0; m + 1];
    e0[m] = 1.0;
    let start =
        crate::arclength::correct(&mut curve, &u0, &e0, range.start, &corrector)?.map_err(|f| {
            Error::analysis(format!(
                "{}: the operating point at {name}={} does not solve the branch equations: {f}",
                M::NAME,
                number_text(range.start)
            ))
        })?;
    let dir = range.stop - range.start;
    let len = range.length();
    let dxdp = parameter_tangent(&start.jac, m).ok_or_else(|| {
        Error::analysis(format!(
            "{}: the operating point at {name}={} is a fold (singular Jacobian): start the \
             continuation beside it",
            M::NAME,
            number_text(range.start)
        ))
    })?;
    let mut sigma: Vec<f64> = (0..m)
        .map(|j| {
            let s = (dxdp[j] * len).abs().max(1e-3 * x0[j].abs());
            if s > 0.0 && s.is_finite() {
                s
            } else {
                1.0
            }
        })
        .collect();
    let weights = |sigma: &[f64]| -> Vec<f64> {
        sigma
            .iter()
            .map(|s| 1.0 / (s * s))
            .chain(std::iter::once(1.0 / (len * len)))
            .collect()
    };
    let mut direction: Vec<f64> = dxdp.iter().map(|d| d * dir.signum()).collect();
    direction.push(dir.signum());
    let ds_max = 2.0 * ((m + 1) as f64).sqrt() / opts.resolution as f64;
    let steps = Steps {
        ds0: 0.25 * ds_max,
        ds_max,
        ds_min: 1e-7 * ds_max,
        max_angle: f64::INFINITY,
        corrector,
    };
    let dp_max = len / opts.resolution as f64;
    let mut tracer = Tracer::new(start, &direction, weights(&sigma), steps).map_err(|e| {
        Error::analysis(format!(
            "{}: continuation cannot start at {name}={}: {e}",
            M::NAME,
            number_text(range.start)
        ))
    })?;
    let mut eig = EigenWorkspace::new(M::N_STATE);
    let (spec0, point0) = spectrum(&mut curve, &mut eig, &tracer.point)?;
    let mut points = vec![point0];
    let mut spectra = spec0;
    let mut special: Vec<SpecialPoint> = Vec::new();
    let mut notes: Vec<String> = Vec::new();
    progress.begin("continuation", 1000);
    let mut done_units = 0u64;
    let _ = n2;
    let end = loop {
        if points.len() > opts.max_steps {
            break BranchEnd {
                reason: EndReason::MaxSteps,
                message: format!(
                    "the step bound ({} steps) was reached at {name}={}",
                    opts.max_steps,
                    number_text(tracer.point.u[m])
                ),
            };
        }
        let prev = tracer.clone();
        let tp = tracer.tangent[m];
        let limit = if tp != 0.0 {
            dp_max / tp.abs()
        } else {
            f64::INFINITY
        };
        // the end of the range within the next step: land on it
        let ds_try = tracer.ds.min(limit);
        let p_pred = tracer.point.u[m] + ds_try * tp;
        let mut ended: Option<EndReason> = None;
        let landed = if p_pred > hi || p_pred < lo {
            let target = if p_pred > hi { hi } else { lo };
            match tracer.land(&mut curve, m, target)? {
                Ok(p) => {
                    ended = Some(if target == range.stop {
                        EndReason::Stop
                    } else {
                        EndReason::Start
                    });
                    tracer.point = p;
                    true
                }
                Err(_) => false,
            }
        } else {
            false
        };
        if !landed {
            if let Err(e) = tracer.step(&mut curve, Some(limit))? {
                break BranchEnd {
                    reason: EndReason::Corrector,
                    message: format!(
                        "the branch ends at {name}={}: {e}",
                        number_text(tracer.point.u[m])
                    ),
                };
            }
        } else if let Some(t) = tangent(&tracer.point.jac, &prev.tangent, &tracer.weights) {
            tracer.tangent = t;
        }
        let (spec, point) = spectrum(&mut curve, &mut eig, &tracer.point)?;
        // special points in (prev, current]
        let after = points.len() - 1;
        let ds1: f64 = prev
            .tangent
            .iter()
            .zip(&prev.weights)
            .zip(tracer.point.u.iter().zip(&prev.point.u))
            .map(|((t, w), (b, a))| t * w * (b - a))
            .sum();
        if (tracer.tangent[m] < 0.0) != (prev.tangent[m] < 0.0) {
            match locate_fold(&mut curve, &prev, ds1, tracer.tangent[m])? {
                Ok(f) => special.push(SpecialPoint {
                    after,
                    point: Special::Fold(f),
                }),
                Err(why) => notes.push(format!(
                    "the branch turns back between {name}={} and {} but the fold was not \
                     located: {why}",
                    number_text(prev.point.u[m]),
                    number_text(tracer.point.u[m])
                )),
            }
        }
        let mut eigs = |c: &mut EquilibriumCurve<M>, p: &Solved| -> Result<Vec<C64>> {
            Ok(spectrum(c, &mut eig, p)?.0.values)
        };
        let (brackets, unresolved) = prev.crossings_within(
            &mut curve,
            ds1,
            (&spectra.values, &spec.values),
            SUB_STEPS,
            &mut eigs,
            &complex_crossings,
            &unstable_pairs,
        )?;
        if unresolved {
            notes.push(format!(
                "the number of unstable complex pairs changes between {name}={} and {} but the \
                 crossing eigenvalue could not be followed",
                number_text(prev.point.u[m]),
                number_text(tracer.point.u[m])
            ));
        }
        for bracket in brackets {
            let lb = bracket.1 .1;
            match locate_hopf(&mut curve, &mut eig, &prev, bracket)? {
                Some(Ok(h)) => {
                    let dup = special.iter().any(|s| match &s.point {
                        Special::Hopf(o) => {
                            (o.value() - h.value()).abs() <= 1e-9 * len
                                && (o.omega - h.omega).abs() <= 1e-6 * h.omega
                        }
                        _ => false,
                    });
                    if !dup {
                        special.push(SpecialPoint {
                            after,
                            point: Special::Hopf(h),
                        });
                    }
                }
                Some(Err(why)) => notes.push(format!(
                    "a complex pair at {:.4} Hz crosses the imaginary axis between {name}={} and \
                     {} but the Hopf point was not located: {why}",
                    lb.im / (2.0 * std::f64::consts::PI),
                    number_text(prev.point.u[m]),
                    number_text(tracer.point.u[m])
                )),
                None => {}
            }
        }
        points.push(point);
        spectra = spec;
        // the scales grow with the variation seen
        let mut grown = false;
        for j in 0..m {
            let d = (tracer.point.u[j] - x0[j]).abs();
            if d > 2.0 * sigma[j] {
                sigma[j] = d;
                grown = true;
            }
        }
        if grown {
            tracer.weights = weights(&sigma);
            let nrm = crate::arclength::wnorm(&tracer.tangent, &tracer.weights);
            for t in &mut tracer.tangent {
                *t /= nrm;
            }
        }
        let frac = ((tracer.point.u[m] - range.start) / dir).clamp(0.0, 1.0);
        let units = (frac * 1000.0) as u64;
        if units > done_units {
            advance(progress, units - done_units)?;
            done_units = units;
        }
        if let Some(reason) = ended {
            let pv = number_text(tracer.point.u[m]);
            break BranchEnd {
                reason,
                message: match reason {
                    EndReason::Stop => format!("the branch reached STOP, {name}={pv}"),
                    _ => format!("the branch turned back and reached START, {name}={pv}"),
                },
            };
        }
        if let Some(z) = out_of_range::<M>(curve.jets.params(), &tracer.point.u[..m]) {
            break BranchEnd {
                reason: EndReason::PhysicalRange,
                message: format!(
                    "the first-order state `{z}` leaves its physical range at {name}={}",
                    number_text(tracer.point.u[m])
                ),
            };
        }
    };
    Ok(Branch {
        param: range.clone(),
        unknowns: unknown_names::<M>(),
        points,
        special,
        end,
        notes,
    })
}

/// `dx/dp = −r_x⁻¹ r_p` from the curve Jacobian `[r_x | r_p]` (m × (m + 1)).
pub(crate) fn parameter_tangent(jac: &[f64], m: usize) -> Option<Vec<f64>> {
    let mut jr = vec![0.0; m * m];
    let mut rhs = vec![0.0; m];
    for i in 0..m {
        jr[i * m..(i + 1) * m].copy_from_slice(&jac[i * (m + 1)..i * (m + 1) + m]);
        rhs[i] = -jac[i * (m + 1) + m];
    }
    let lu = crate::dense::Lu::factor(&jr, m)?;
    lu.solve(&mut rhs);
    rhs.iter().all(|v| v.is_finite()).then_some(rhs)
}

/// The first first-order state of `x = [q, z]` outside its physical range at `p`.
fn out_of_range<M: Model>(p: &M::Params, x: &[f64]) -> Option<&'static str> {
    let n2 = M::N2;
    let mut nominal = vec![0.0; M::N_STATE];
    M::initial_state(p, &mut nominal);
    (0..M::N1).find_map(|k| {
        let (lo, hi) = z_range(nominal[2 * n2 + k]);
        let z = x[n2 + k];
        (z < lo || z > hi).then(|| M::dofs()[n2 + k].name)
    })
}

/// Locate the fold between the tracer state `prev` and the point at arclength `ds1` whose
/// tangent has parameter component `tp1`.
fn locate_fold<M: Model>(
    curve: &mut EquilibriumCurve<M>,
    prev: &Tracer,
    ds1: f64,
    tp1: f64,
) -> Result<std::result::Result<FoldPoint, String>> {
    let m = M::N2 + M::N1;
    let w = prev.weights.clone();
    let t0 = prev.tangent.clone();
    let mut test = |_: &mut EquilibriumCurve<M>, p: &Solved| -> Result<f64> {
        Ok(tangent(&p.jac, &t0, &w).map_or(f64::NAN, |t| t[m]))
    };
    let Some((p, _)) = prev.locate(curve, (0.0, prev.tangent[m]), (ds1, tp1), 0.0, 8, &mut test)?
    else {
        return Ok(Err(
            "the branch could not be corrected inside the bracket".into()
        ));
    };
    let t = tangent(&p.jac, &prev.tangent, &prev.weights).unwrap_or_else(|| prev.tangent.clone());
    let v0: Vec<f64> = t[..m].to_vec();
    let nn: f64 = v0.iter().map(|v| v * v).sum();
    if !(nn > 0.0 && nn.is_finite()) {
        return Ok(Err("no null-vector guess".into()));
    }
    let c: Vec<f64> = v0.iter().map(|v| v / nn).collect();
    let jets = Jets::<M>::new(curve.jets.params().clone())?;
    let mut sys = FoldSystem::new(jets, vec![curve.name.clone()], c);
    let mut u = p.u.clone();
    u.extend_from_slice(&v0);
    let Ok(sol) = newton(&mut sys, &u, &Corrector::polished())? else {
        return Ok(Err("the fold system did not converge".into()));
    };
    let (a, b) = (prev.point.u[m], p.u[m]);
    let span = (b - a).abs().max(1e-12 * a.abs().max(1.0));
    if (sol.u[m] - p.u[m]).abs() > 10.0 * span + 1e-9 * p.u[m].abs() {
        return Ok(Err(format!(
            "the fold system converged far from the bracket ({})",
            number_text(sol.u[m])
        )));
    }
    Ok(Ok(sys.point(&sol)))
}

/// Locate the Hopf point of the crossing bracketed by `(s_a, λ_a)` and `(s_b, λ_b)`
/// (arclengths from the tracer state `prev`, [`Tracer::crossings_within`]): regula falsi on the
/// real part of the eigenvalue, then the Hopf system solved from there. `Ok(None)` is not
/// returned by the present rules (every bracket is a crossing) but kept for brackets a caller
/// finds to be none.
fn locate_hopf<M: Model>(
    curve: &mut EquilibriumCurve<M>,
    eig: &mut EigenWorkspace,
    prev: &Tracer,
    ((sa, za), (sb, zb)): ((f64, C64), (f64, C64)),
) -> Result<Option<std::result::Result<HopfPoint, String>>> {
    let m = M::N2 + M::N1;
    let mut last = za;
    let mut test = |c: &mut EquilibriumCurve<M>, p: &Solved| -> Result<f64> {
        let (spec, _) = spectrum(c, eig, p)?;
        let s: f64 =
            p.u.iter()
                .zip(&prev.point.u)
                .zip(prev.tangent.iter().zip(&prev.weights))
                .map(|((b, a), (t, w))| t * w * (b - a))
                .sum();
        let t = ((s - sa) / (sb - sa)).clamp(0.0, 1.0);
        let target = za + (zb - za) * t;
        match nearest(&spec.values, target) {
            Some(z) => {
                last = z;
                Ok(z.re)
            }
            None => Ok(f64::NAN),
        }
    };
    let ftol = 1e-8 * za.norm().max(zb.norm());
    let Some((p, _)) = prev.locate(curve, (sa, za.re), (sb, zb.re), ftol, 8, &mut test)? else {
        return Ok(Some(Err(
            "the branch could not be corrected inside the bracket".into(),
        )));
    };
    let omega = last.im;
    curve.at(p.u[m])?;
    let jets = Jets::<M>::new(curve.jets.params().clone())?;
    let guess = Guess {
        x: p.u[..m].to_vec(),
        params: vec![p.u[m]],
        omega,
    };
    let (sol, mut sys) = solve_hopf(jets, &curve.name, &guess, &Corrector::polished())?;
    let Some(sol) = sol else {
        return Ok(Some(Err("the Hopf system did not converge".into())));
    };
    let l = sys.layout();
    let (a, b) = (prev.point.u[m], p.u[m]);
    let span = (b - a).abs().max(1e-12 * a.abs().max(1.0));
    if (sol.u[m] - p.u[m]).abs() > 10.0 * span + 1e-9 * p.u[m].abs()
        || (sol.u[l.omega()] - omega).abs() > 0.1 * omega
    {
        return Ok(Some(Err(format!(
            "the Hopf system converged away from the crossing ({}, ω = {:.4e} rad/s)",
            number_text(sol.u[m]),
            sol.u[l.omega()]
        ))));
    }
    let name = curve.name.clone();
    Ok(Some(Ok(hopf_point(&mut sys, &sol, &name)?)))
}
