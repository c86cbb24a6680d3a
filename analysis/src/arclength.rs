//! Pseudo-arclength continuation: the predictor–corrector engine of every curve the analyses
//! trace — branches of operating points in one parameter ([`crate::branch`]), Hopf and fold
//! curves in two ([`crate::boundary`]).
//!
//! A curve is the solution set of `G(u) = 0`, n equations in n + 1 unknowns ([`Curve`]). From
//! a point `u_k` with unit tangent `τ_k` (`DG(u_k) τ_k = 0`), a step of length `Δs` predicts
//! `u_k + Δs τ_k` and corrects by Newton's method on
//!
//! ```text
//! G(u) = 0,      ⟨τ_k, u − u_k⟩_w = Δs                (Keller's pseudo-arclength condition)
//! ```
//!
//! with the weighted inner product `⟨a, b⟩_w = Σ w_j a_j b_j`. The weights make the unknowns
//! comparable (inverse squares of their scales: a parameter in psi beside displacements in in);
//! a weight of 0 leaves an unknown out of the step length (a Hopf curve is measured in its two
//! parameters only). The tangent at the new point solves the bordered system
//! `[DG(u); (w∘τ_k)ᵀ] τ = [0; 1]` and is normalised, which keeps the orientation: the curve is
//! followed through folds in any of its unknowns (Keller 1977; Allgower & Georg, *Introduction
//! to Numerical Continuation Methods*, §2.2 and §6.1).
//!
//! Step control: the step grows by [`GROW`] after a corrector that converged within
//! [`FAST_ITERATIONS`], shrinks by [`SHRINK`] after one that needed more than
//! [`SLOW_ITERATIONS`], and is halved and retried after a failure, down to `ds_min`, where the
//! curve ends with the reason ([`StepError`]). With a bound on the turn of the tangent
//! ([`Steps::max_angle`]) the step also shortens where the curve bends (the step length from
//! the angle between consecutive tangents, Allgower & Georg §6.1). Convergence is judged by the
//! curve's own relative residual ([`Curve::rel_residual`]) against a tolerance.

use squeal_runtime::eigen::C64;

use crate::dense::Lu;
use crate::error::Result;

/// Step growth after a fast corrector.
pub const GROW: f64 = 1.5;
/// Step reduction after a slow corrector.
pub const SHRINK: f64 = 0.7;
/// A corrector converging within this many iterations lets the step grow.
pub const FAST_ITERATIONS: usize = 2;
/// A corrector needing more than this many iterations shrinks the step.
pub const SLOW_ITERATIONS: usize = 4;

/// Equations `G(u) = 0`: n equations in n + 1 unknowns (a curve), or in n (a point, solved
/// by [`newton`]).
pub trait Curve {
    /// The number of unknowns.
    fn unknowns(&self) -> usize;
    /// The number of equations n.
    fn equations(&self) -> usize;
    /// `G(u)` into `g` (length n) and `DG(u)` into `jac` (row-major n × unknowns). `Err` only
    /// for failures of the model's evaluation, never for a large residual.
    fn eval(&mut self, u: &[f64], g: &mut [f64], jac: &mut [f64]) -> Result<()>;
    /// The relative residual of `g` = G(u) with `jac` = DG(u): at most the tolerance means
    /// converged. Each equation is compared with the size of the terms that balance in it.
    fn rel_residual(&self, u: &[f64], g: &[f64], jac: &[f64]) -> f64;
}

/// Options of the corrector.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Corrector {
    /// Relative residual accepted ([`Curve::rel_residual`]).
    pub tol: f64,
    /// Newton iterations before the corrector gives up.
    pub max_iter: usize,
    /// Further iterations after convergence, each kept while it lowers the relative residual
    /// (located special points: the last digits of a quadratically converging Newton).
    pub polish: usize,
}

impl Default for Corrector {
    fn default() -> Self {
        Corrector {
            tol: 1e-10,
            max_iter: 10,
            polish: 0,
        }
    }
}

impl Corrector {
    /// The corrector of located special points: the default with two polishing iterations.
    pub fn polished() -> Corrector {
        Corrector {
            polish: 2,
            ..Corrector::default()
        }
    }
}

/// A converged point: the unknowns, `G` and `DG` there, Newton iterations used.
#[derive(Debug, Clone)]
pub struct Solved {
    pub u: Vec<f64>,
    pub g: Vec<f64>,
    pub jac: Vec<f64>,
    pub iterations: usize,
    pub rel_residual: f64,
}

/// Why a corrector failed.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// Newton iterations done.
    pub iterations: usize,
    /// Relative residual at the last iterate (NaN if it was not finite).
    pub rel_residual: f64,
    /// What happened.
    pub reason: &'static str,
}

impl std::fmt::Display for Failure {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "{} after {} Newton iteration(s), relative residual {:.2e}",
            self.reason, self.iterations, self.rel_residual
        )
    }
}

/// The square matrix `[jac; c]` ((n + 1)², row-major) of a bordered system.
fn bordered(jac: &[f64], c: &[f64], out: &mut Vec<f64>) {
    out.clear();
    out.extend_from_slice(jac);
    out.extend_from_slice(c);
}

/// Newton's method on `G(u) = 0`, `c·u = d` from `u0`: the corrector of every step (`c` the
/// weighted tangent for an arclength step, a unit vector to fix one unknown).
pub fn correct<C: Curve>(
    curve: &mut C,
    u0: &[f64],
    c: &[f64],
    d: f64,
    opts: &Corrector,
) -> Result<std::result::Result<Solved, Failure>> {
    assert_eq!(curve.unknowns(), curve.equations() + 1, "a curve");
    iterate(curve, u0, Some((c, d)), opts)
}

/// Newton's method on a square system `G(u) = 0` from `u0`.
pub fn newton<C: Curve>(
    curve: &mut C,
    u0: &[f64],
    opts: &Corrector,
) -> Result<std::result::Result<Solved, Failure>> {
    assert_eq!(curve.unknowns(), curve.equations(), "a square system");
    iterate(curve, u0, None, opts)
}

fn iterate<C: Curve>(
    curve: &mut C,
    u0: &[f64],
    constraint: Option<(&[f64], f64)>,
    opts: &Corrector,
) -> Result<std::result::Result<Solved, Failure>> {
    let m = curve.unknowns();
    let n = curve.equations();
    let mut u = u0.to_vec();
    let mut g = vec![0.0; n];
    let mut jac = vec![0.0; n * m];
    let mut a = Vec::with_capacity(m * m);
    let mut lu = Lu::default();
    let mut rhs = vec![0.0; m];
    let mut it = 0;
    let mut best: Option<Solved> = None;
    let mut polished = 0usize;
    loop {
        if u.iter().any(|v| !v.is_finite()) {
            return Ok(best.take().ok_or(Failure {
                iterations: it,
                rel_residual: f64::NAN,
                reason: "the iterate became non-finite",
            }));
        }
        curve.eval(&u, &mut g, &mut jac)?;
        let rel = curve.rel_residual(&u, &g, &jac);
        let (cres, cscale) = match constraint {
            Some((c, d)) => (
                c.iter().zip(&u).map(|(a, b)| a * b).sum::<f64>() - d,
                c.iter()
                    .zip(&u)
                    .map(|(a, b)| (a * b).abs())
                    .fold(d.abs(), f64::max)
                    .max(f64::MIN_POSITIVE),
            ),
            None => (0.0, 1.0),
        };
        if !rel.is_finite() {
            return Ok(best.take().ok_or(Failure {
                iterations: it,
                rel_residual: f64::NAN,
                reason: "the residual became non-finite",
            }));
        }
        let converged = rel <= opts.tol && cres.abs() <= 1e3 * f64::EPSILON * cscale;
        if converged {
            let better = best.as_ref().is_none_or(|b| rel < b.rel_residual);
            if better {
                best = Some(Solved {
                    u: u.clone(),
                    g: g.clone(),
                    jac: jac.clone(),
                    iterations: it,
                    rel_residual: rel,
                });
            }
            if !better || rel == 0.0 || polished >= opts.polish || it >= opts.max_iter {
                return Ok(Ok(best.take().expect("set above")));
            }
            polished += 1;
        } else if let Some(b) = best.take() {
            // a polishing iterate that lost convergence: the converged point stands
            return Ok(Ok(b));
        }
        if it >= opts.max_iter {
            return Ok(Err(Failure {
                iterations: it,
                rel_residual: rel,
                reason: "no convergence within the iteration limit",
            }));
        }
        match constraint {
            Some((c, _)) => bordered(&jac, c, &mut a),
            None => {
                a.clear();
                a.extend_from_slice(&jac);
            }
        }
        if !lu.refactor(&a, m) {
            return Ok(Err(Failure {
                iterations: it,
                rel_residual: rel,
                reason: "singular augmented Jacobian",
            }));
        }
        for (r, v) in rhs.iter_mut().zip(&g) {
            *r = -v;
        }
        if constraint.is_some() {
            rhs[n] = -cres;
        }
        lu.solve(&mut rhs);
        for (x, dx) in u.iter_mut().zip(&rhs) {
            *x += dx;
        }
        it += 1;
    }
}

/// The unit tangent (weighted norm) at a point with Jacobian `jac`, oriented along `prev`
/// (`⟨τ, prev⟩_w > 0`); `None` where the bordered matrix is singular.
pub fn tangent(jac: &[f64], prev: &[f64], w: &[f64]) -> Option<Vec<f64>> {
    let m = prev.len();
    let c: Vec<f64> = prev.iter().zip(w).map(|(t, w)| t * w).collect();
    let mut a = Vec::with_capacity(m * m);
    bordered(jac, &c, &mut a);
    let lu = Lu::factor(&a, m)?;
    let mut t = vec![0.0; m];
    t[m - 1] = 1.0;
    lu.solve(&mut t);
    let norm = wnorm(&t, w);
    if !(norm.is_finite() && norm > 0.0) {
        return None;
    }
    for v in &mut t {
        *v /= norm;
    }
    Some(t)
}

/// `‖a‖_w`.
pub fn wnorm(a: &[f64], w: &[f64]) -> f64 {
    a.iter().zip(w).map(|(x, w)| w * x * x).sum::<f64>().sqrt()
}

/// Options of a traced curve's steps.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Steps {
    /// First step length (weighted norm).
    pub ds0: f64,
    /// Largest step length.
    pub ds_max: f64,
    /// Smallest step length: a corrector failing at this length ends the curve.
    pub ds_min: f64,
    /// Largest angle (rad, weighted inner product) between the tangents of two consecutive
    /// points: the next step is at most the length expected to turn by it (the turn taken as
    /// proportional to the step; no less than half the step just taken), and a step that turns
    /// more than twice as much is taken again at half the length, so a curve gets its points
    /// where it bends. `f64::INFINITY`: no bound.
    pub max_angle: f64,
    pub corrector: Corrector,
}

/// Why a step could not be taken.
#[derive(Debug, Clone, PartialEq)]
pub struct StepError {
    /// The step length of the last try.
    pub ds: f64,
    /// The last corrector's failure (or the tangent's).
    pub failure: String,
}

impl std::fmt::Display for StepError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "the corrector failed at every step length down to {:.2e} ({})",
            self.ds, self.failure
        )
    }
}

/// A curve being traced: the current point, its tangent, the step length.
#[derive(Debug, Clone)]
pub struct Tracer {
    pub point: Solved,
    pub tangent: Vec<f64>,
    pub ds: f64,
    pub weights: Vec<f64>,
    pub steps: Steps,
}

impl Tracer {
    /// Start from the solved point `point` with tangent oriented along `direction`.
    pub fn new(
        point: Solved,
        direction: &[f64],
        weights: Vec<f64>,
        steps: Steps,
    ) -> std::result::Result<Tracer, StepError> {
        let tangent = tangent(&point.jac, direction, &weights).ok_or_else(|| StepError {
            ds: 0.0,
            failure: "the tangent is undefined at the start (singular bordered Jacobian)".into(),
        })?;
        Ok(Tracer {
            point,
            tangent,
            ds: steps.ds0,
            weights,
            steps,
        })
    }

    /// The point `Δs` along the tangent from the current point, corrected with the arclength
    /// condition (not accepted: the tracer does not move).
    pub fn try_step<C: Curve>(
        &self,
        curve: &mut C,
        ds: f64,
    ) -> Result<std::result::Result<Solved, Failure>> {
        let c: Vec<f64> = self
            .tangent
            .iter()
            .zip(&self.weights)
            .map(|(t, w)| t * w)
            .collect();
        let u0: Vec<f64> = self
            .point
            .u
            .iter()
            .zip(&self.tangent)
            .map(|(u, t)| u + ds * t)
            .collect();
        let d: f64 = c.iter().zip(&self.point.u).map(|(a, b)| a * b).sum::<f64>() + ds;
        correct(curve, &u0, &c, d, &self.steps.corrector)
    }

    /// One step of at most `limit` (the current step length otherwise), halving on failure;
    /// `Ok(Err)` when the corrector fails at `ds_min`. The accepted point becomes current, its
    /// tangent is computed and the step length adapted.
    pub fn step<C: Curve>(
        &mut self,
        curve: &mut C,
        limit: Option<f64>,
    ) -> Result<std::result::Result<(), StepError>> {
        let mut ds = self.ds.min(limit.unwrap_or(f64::INFINITY));
        loop {
            match self.try_step(curve, ds)? {
                Ok(p) => match tangent(&p.jac, &self.tangent, &self.weights) {
                    Some(t) => {
                        let cos: f64 = t
                            .iter()
                            .zip(&self.tangent)
                            .zip(&self.weights)
                            .map(|((a, b), w)| a * b * w)
                            .sum();
                        let angle = cos.clamp(-1.0, 1.0).acos();
                        if angle > 2.0 * self.steps.max_angle && ds * 0.5 >= self.steps.ds_min {
                            ds *= 0.5;
                            continue;
                        }
                        let it = p.iterations;
                        self.point = p;
                        self.tangent = t;
                        let next = if it <= FAST_ITERATIONS {
                            ds * GROW
                        } else if it > SLOW_ITERATIONS {
                            ds * SHRINK
                        } else {
                            ds
                        };
                        // the length expected to turn by max_angle (turn ∝ step)
                        let bend = if angle > 0.0 {
                            (ds * self.steps.max_angle / angle).max(0.5 * ds)
                        } else {
                            f64::INFINITY
                        };
                        self.ds = next.min(bend).clamp(self.steps.ds_min, self.steps.ds_max);
                        return Ok(Ok(()));
                    }
                    None if ds * 0.5 >= self.steps.ds_min => ds *= 0.5,
                    None => {
                        return Ok(Err(StepError {
                            ds,
                            failure: "the tangent is undefined (singular bordered Jacobian)".into(),
                        }))
                    }
                },
                Err(f) if ds * 0.5 >= self.steps.ds_min => {
                    let _ = f;
                    ds *= 0.5
                }
                Err(f) => {
                    return Ok(Err(StepError {
                        ds,
                        failure: f.to_string(),
                    }))
                }
            }
        }
    }

    /// The point of the curve where unknown `k` equals `target`, reached from the current point
    /// (predicted along the tangent, corrected with `u_k = target`). The tracer does not move.
    pub fn land<C: Curve>(
        &self,
        curve: &mut C,
        k: usize,
        target: f64,
    ) -> Result<std::result::Result<Solved, Failure>> {
        let m = self.point.u.len();
        let t = self.tangent[k];
        let s = if t != 0.0 {
            (target - self.point.u[k]) / t
        } else {
            0.0
        };
        let u0: Vec<f64> = self
            .point
            .u
            .iter()
            .zip(&self.tangent)
            .map(|(u, t)| u + s * t)
            .collect();
        let mut c = vec![0.0; m];
        c[k] = 1.0;
        correct(curve, &u0, &c, target, &self.steps.corrector)
    }

    /// A zero of the scalar `test` along the curve between the points at arclength `s0` and
    /// `s1` from the current point (values `f0`, `f1` of opposite signs; arclength measured
    /// along the current tangent): regula falsi (Illinois) on the step length, each iterate
    /// corrected with the arclength condition of the current tangent. Returns the point and the
    /// value of `test` there, after at most `max_iter` corrections or once `|f| ≤ ftol`;
    /// `None` if a corrector fails.
    #[allow(clippy::type_complexity)]
    pub fn locate<C: Curve>(
        &self,
        curve: &mut C,
        (s0, f0): (f64, f64),
        (s1, f1): (f64, f64),
        ftol: f64,
        max_iter: usize,
        test: &mut dyn FnMut(&mut C, &Solved) -> Result<f64>,
    ) -> Result<Option<(Solved, f64)>> {
        let (mut a, mut fa, mut b, mut fb) = (s0, f0, s1, f1);
        let width = (s1 - s0).abs();
        let mut side = 0i8;
        let mut best: Option<(Solved, f64)> = None;
        for _ in 0..max_iter {
            let s = (a * fb - b * fa) / (fb - fa);
            let s = if s.is_finite() { s } else { 0.5 * (a + b) };
            let Ok(p) = self.try_step(curve, s)? else {
                return Ok(best);
            };
            let f = test(curve, &p)?;
            let done = f.abs() <= ftol || (b - a).abs() <= 1e-12 * width;
            best = Some((p, f));
            if done || f == 0.0 {
                break;
            }
            if (f < 0.0) == (fa < 0.0) {
                a = s;
                fa = f;
                if side == -1 {
                    fb *= 0.5;
                }
                side = -1;
            } else {
                b = s;
                fb = f;
                if side == 1 {
                    fa *= 0.5;
                }
                side = 1;
            }
        }
        Ok(best)
    }

    /// The eigenvalue crossings within the step of arclength `ds1` from the current point to a
    /// point with eigenvalues `b` (`a` those of the current point): brackets
    /// `((s, λ), (s', λ'))`, arclengths from the current point, of the eigenvalues that `pairs`
    /// matches across an interval with a crossing. Across a whole step two eigenvalues may be
    /// swapped by the matching, hiding one crossing behind a false one; so when `pairs` sees a
    /// crossing or `count` (the eigenvalues on the unstable side; `None` when one lies on the
    /// axis within the stability tolerance, which a crossing at an end of the step explains)
    /// changes, the step is
    /// divided into `subs` sub-steps (`eigs` at each corrected point) and each sub-interval
    /// matched on its own, a sub-interval whose count changes without a matched crossing once
    /// more. The flag is true when a count changed without any crossing found (or a corrector
    /// failed inside the step, when the whole step's matching is used).
    #[allow(clippy::type_complexity, clippy::too_many_arguments)]
    pub fn crossings_within<C: Curve>(
        &self,
        curve: &mut C,
        ds1: f64,
        (a, b): (&[C64], &[C64]),
        subs: usize,
        eigs: &mut dyn FnMut(&mut C, &Solved) -> Result<Vec<C64>>,
        pairs: &dyn Fn(&[C64], &[C64]) -> Vec<(C64, C64)>,
        count: &dyn Fn(&[C64]) -> Option<usize>,
    ) -> Result<(Vec<((f64, C64), (f64, C64))>, bool)> {
        type Bracket = ((f64, C64), (f64, C64));
        let coarse: Vec<Bracket> = pairs(a, b)
            .into_iter()
            .map(|(x, y)| ((0.0, x), (ds1, y)))
            .collect();
        let differ =
            |x: &[C64], y: &[C64]| matches!((count(x), count(y)), (Some(i), Some(j)) if i != j);
        if coarse.is_empty() && !differ(a, b) {
            return Ok((Vec::new(), false));
        }
        // the sub-points of [s0, s1], its ends included
        let mut points = |curve: &mut C,
                          s0: f64,
                          s1: f64,
                          e0: &[C64],
                          e1: &[C64]|
         -> Result<Option<Vec<(f64, Vec<C64>)>>> {
            let mut v = vec![(s0, e0.to_vec())];
            for k in 1..subs {
                let s = s0 + (s1 - s0) * k as f64 / subs as f64;
                let Ok(p) = self.try_step(curve, s)? else {
                    return Ok(None);
                };
                v.push((s, eigs(curve, &p)?));
            }
            v.push((s1, e1.to_vec()));
            Ok(Some(v))
        };
        let Some(level1) = points(curve, 0.0, ds1, a, b)? else {
            return Ok((coarse, true));
        };
        let mut out: Vec<Bracket> = Vec::new();
        let mut unresolved = false;
        for w in level1.windows(2) {
            let ((s0, e0), (s1, e1)) = (&w[0], &w[1]);
            let found = pairs(e0, e1);
            if !found.is_empty() {
                out.extend(found.into_iter().map(|(x, y)| ((*s0, x), (*s1, y))));
                continue;
            }
            if !differ(e0, e1) {
                continue;
            }
            let Some(level2) = points(curve, *s0, *s1, e0, e1)? else {
                unresolved = true;
                continue;
            };
            let before = out.len();
            for v in level2.windows(2) {
                let ((t0, f0), (t1, f1)) = (&v[0], &v[1]);
                out.extend(pairs(f0, f1).into_iter().map(|(x, y)| ((*t0, x), (*t1, y))));
            }
            unresolved |= out.len() == before;
        }
        Ok((out, unresolved))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The unit circle `x² + y² − 1 = 0`, with a fold in x at (±1, 0) and in y at (0, ±1).
    struct Circle;
    impl Curve for Circle {
        fn unknowns(&self) -> usize {
            2
        }
        fn equations(&self) -> usize {
            1
        }
        fn eval(&mut self, u: &[f64], g: &mut [f64], jac: &mut [f64]) -> Result<()> {
            g[0] = u[0] * u[0] + u[1] * u[1] - 1.0;
            jac[0] = 2.0 * u[0];
            jac[1] = 2.0 * u[1];
            Ok(())
        }
        fn rel_residual(&self, u: &[f64], g: &[f64], _: &[f64]) -> f64 {
            g[0].abs() / (u[0] * u[0] + u[1] * u[1]).max(1.0)
        }
    }

    #[test]
    fn the_circle_is_traced_through_its_folds_and_closes() {
        let steps = Steps {
            ds0: 0.05,
            ds_max: 0.2,
            ds_min: 1e-6,
            max_angle: f64::INFINITY,
            corrector: Corrector::default(),
        };
        let mut c = Circle;
        let start = correct(&mut c, &[1.1, 0.0], &[0.0, 1.0], 0.0, &steps.corrector)
            .unwrap()
            .unwrap();
        assert!((start.u[0] - 1.0).abs() < 1e-12);
        let mut t = Tracer::new(start, &[0.0, 1.0], vec![1.0, 1.0], steps).unwrap();
        let mut length = 0.0;
        let mut x_sign_changes = 0;
        let mut prev = t.point.u.clone();
        for _ in 0..200 {
            let tx = t.tangent[0];
            t.step(&mut c, None).unwrap().unwrap();
            // (the start at the fold has tx = 0: no sign to change)
            if tx != 0.0 && (t.tangent[0] < 0.0) != (tx < 0.0) {
                x_sign_changes += 1;
            }
            length += ((t.point.u[0] - prev[0]).powi(2) + (t.point.u[1] - prev[1]).powi(2)).sqrt();
            prev = t.point.u.clone();
            assert!((t.point.u[0].hypot(t.point.u[1]) - 1.0).abs() < 1e-10);
            if length > 2.0 * std::f64::consts::PI {
                break;
            }
        }
        // once round: the x-tangent changes sign at the two folds in x
        assert!(length > 6.0 && length < 6.6, "{length}");
        assert_eq!(x_sign_changes, 2);
        // landing on y = 0.5 from the current point
        let p = t.land(&mut c, 1, 0.5).unwrap().unwrap();
        assert!((p.u[1] - 0.5).abs() < 1e-15 && (p.u[0].abs() - 0.75f64.sqrt()).abs() < 1e-10);
    }

    #[test]
    fn locate_finds_a_zero_of_a_test_function_along_the_curve() {
        let steps = Steps {
            ds0: 0.3,
            ds_max: 0.3,
            ds_min: 1e-6,
            max_angle: 0.1,
            corrector: Corrector::default(),
        };
        let mut c = Circle;
        let start = correct(&mut c, &[1.0, 0.0], &[0.0, 1.0], 0.0, &steps.corrector)
            .unwrap()
            .unwrap();
        let t = Tracer::new(start, &[0.0, 1.0], vec![1.0, 1.0], steps).unwrap();
        // x − y changes sign at (1/√2, 1/√2): y = 1/√2, the pseudo-arclength along the start's
        // tangent (0, 1) from (1, 0)
        let mut f = |_: &mut Circle, p: &Solved| Ok(p.u[0] - p.u[1]);
        let p1 = t.try_step(&mut c, 0.9).unwrap().unwrap();
        let f1 = p1.u[0] - p1.u[1];
        assert!(f1 < 0.0);
        let (p, v) = t
            .locate(&mut c, (0.0, 1.0), (0.9, f1), 1e-13, 30, &mut f)
            .unwrap()
            .unwrap();
        assert!(v.abs() <= 1e-13, "{v}");
        assert!((p.u[0] - 0.5f64.sqrt()).abs() < 1e-12);
    }

    /// Once round the unit circle from (1, 0): the turns of the tangent between points (rad).
    fn turns_once_round(steps: Steps) -> Vec<f64> {
        let mut c = Circle;
        let start = correct(&mut c, &[1.0, 0.0], &[0.0, 1.0], 0.0, &steps.corrector)
            .unwrap()
            .unwrap();
        let mut t = Tracer::new(start, &[0.0, 1.0], vec![1.0, 1.0], steps).unwrap();
        let mut turns: Vec<f64> = Vec::new();
        while turns.iter().sum::<f64>() < 2.0 * std::f64::consts::PI {
            let before = t.tangent.clone();
            t.step(&mut c, None).unwrap().unwrap();
            let cos = before[0] * t.tangent[0] + before[1] * t.tangent[1];
            turns.push(cos.clamp(-1.0, 1.0).acos());
            assert!((t.point.u[0].hypot(t.point.u[1]) - 1.0).abs() < 1e-10);
            assert!(turns.len() < 1000);
        }
        turns
    }

    #[test]
    fn steps_shorten_where_the_tangent_turns() {
        // on the unit circle a step of length ds turns the tangent by asin(ds): from steps of
        // 0.5 (a turn of 0.52, taken again at 0.25 and 0.125) and turns of at most 0.1 the
        // circle takes about 2π/0.1 ≈ 63 steps, without the bound about 2π/asin(0.5) = 12
        let mut steps = Steps {
            ds0: 0.5,
            ds_max: 0.5,
            ds_min: 1e-6,
            max_angle: 0.1,
            corrector: Corrector::default(),
        };
        let turns = turns_once_round(steps);
        assert!(turns.iter().all(|&a| a <= 0.2), "{turns:?}");
        assert!(
            turns[2..].iter().all(|&a| (a - 0.1).abs() < 1e-3),
            "{turns:?}"
        );
        assert!((60..=70).contains(&turns.len()), "{}", turns.len());
        steps.max_angle = f64::INFINITY;
        let free = turns_once_round(steps);
        assert!(free.len() < 25, "{}", free.len());
        assert!(free.iter().any(|&a| a > 0.3), "{free:?}");
    }
}
