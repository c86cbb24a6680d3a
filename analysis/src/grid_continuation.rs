//! The continuation of maps and sweeps: each grid point's primary operating point from the
//! previous points of its row, the full search where that is not accepted, and what else a point
//! counts ([`Count`]).
//!
//! Along a row, Newton starts from the secant predictor `2 s₁ − s₀` of the last two points, then
//! from the last point itself ([`Engine::continue_from`]). A result is accepted when Newton
//! converges, the contact is compressive and no first-order state moved by more than
//! [`CONTINUATION_JUMP`] × its nominal value (a larger jump means Newton left the branch, e.g.
//! across a fold) unless it ended within that distance of its nominal value (the model's
//! `init` at these parameters, e.g. a cavity pressure equal to P_net); states of nominal value 0
//! are not checked. Otherwise — and at the start of a row — the full search runs
//! ([`Engine::primary_by_search`]). [`Engine::others_near`] counts further roots cheaply (the map's rate
//! scan).
//!
//! A point whose analysis fails (an eigenvalue solve that does not converge, a non-finite
//! evaluation) is a *failed* [`GridPoint`] with the reason, distinct from a point without an
//! operating point; the map or sweep goes on.

use squeal_runtime::equilibrium::OperatingPoint as Root;
use squeal_runtime::{Model, ParamSet, Regime};

use crate::error::{Error, Result};
use crate::grid_point::{GridPoint, PointSummary};
use crate::operating_point::{check_constants, same_state, z_range, Engine};
use crate::stability::{is_unstable, least_stable};

/// Largest accepted change of a first-order state between neighbouring grid points, as a
/// fraction of its nominal value.
pub const CONTINUATION_JUMP: f64 = 0.1;
/// Samples per first-order state of the rate scan that counts further operating points at map
/// points ([`Engine::others_near`]).
pub const SCAN_SAMPLES: usize = 41;

/// How much a map point computes.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Count {
    /// The primary operating point only (the fastest map).
    PrimaryOnly,
    /// The primary plus the further roots of the rate scan
    /// ([`Engine::others_near`]) — the default of maps.
    Reduced,
    /// The full multi-start search at every point (sweeps).
    Full,
}

/// Per-worker state of a map or sweep: the engine (buffers) and the primary states of the last
/// two points of the current row, for the secant predictor `2 s₁ − s₀`.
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

    /// The primary state of the last point evaluated in the current row, if any.
    pub fn last_state(&self) -> Option<&[f64]> {
        (self.known > 0).then_some(&self.last[..])
    }

    /// Evaluate the grid point with parameters `p`, continuing the row when `continue_row`
    /// (else the full search runs). A point without an operating point is an empty
    /// [`GridPoint`]; one whose analysis fails is a failed one ([`GridPoint::failed`]) and the
    /// row goes on; parameters outside the model's constraints are an input error.
    pub fn point(&mut self, p: M::Params, continue_row: bool, count: Count) -> Result<GridPoint> {
        if let Err(v) = p.validate() {
            // A grid value outside a parameter's constraint is bad input, not a missing point.
            return Err(Error::input(format!(
                "invalid parameters: {}",
                v.join("; ")
            )));
        }
        // so are grid values whose parameter-only constants overflow
        check_constants::<M>(&p)?;
        let engine = match &mut self.engine {
            Some(e) => {
                e.set_params(p)?;
                e
            }
            slot => slot.insert(Engine::<M>::new(p)?),
        };
        if !continue_row {
            self.known = 0;
        }
        if self.known == 2 {
            for ((g, a), b) in self.guess.iter_mut().zip(&self.last).zip(&self.before) {
                *g = 2.0 * a - b;
            }
        }
        let guesses: &[&[f64]] = match self.known {
            0 => &[],
            1 => &[&self.last],
            _ => &[&self.guess, &self.last],
        };
        let (primary, all) = match engine.primary_from(guesses) {
            Ok(v) => v,
            Err(Error::NoOperatingPoint(_)) => {
                self.known = 0;
                return Ok(GridPoint::default());
            }
            Err(Error::Analysis(m)) => {
                self.known = 0;
                return Ok(GridPoint::failed(m.to_string()));
            }
            Err(e) => return Err(e),
        };
        // The root is sound whatever its linearization gives: the row continues from it.
        std::mem::swap(&mut self.last, &mut self.before);
        self.last.copy_from_slice(&primary.state);
        self.known = (self.known + 1).min(2);
        match summarize(engine, &primary, all, count) {
            Ok(points) => Ok(GridPoint {
                points,
                failed: None,
            }),
            Err(Error::Analysis(m)) => Ok(GridPoint::failed(m.to_string())),
            Err(e) => Err(e),
        }
    }
}

/// The operating points of a grid point with their eigenvalues: `primary` first, then the
/// further roots `count` asks for (`all`: the full search's roots when it ran).
fn summarize<M: Model>(
    engine: &mut Engine<M>,
    primary: &Root,
    all: Option<Vec<Root>>,
    count: Count,
) -> Result<Vec<PointSummary>> {
    let others: Vec<Root> = match (count, all) {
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
        (Count::Reduced, None) => engine.others_near(primary),
    };
    let mut points = Vec::with_capacity(1 + others.len());
    let eigenvalues = engine.eigenvalues(&primary.state)?;
    // The family of the most unstable mode (models with an instance pair only; one
    // eigenvector at unstable points).
    let family = if is_unstable(&eigenvalues) {
        least_stable(&eigenvalues)
            .and_then(|i| crate::family::grid_family(engine, &primary.state, &eigenvalues[i]))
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
    Ok(points)
}

/// Continuation and the rate scan of maps and sweeps (module docs).
impl<M: Model> Engine<M> {
    /// Newton from `prev` (the neighbouring grid point's state); `Some` only when the result is
    /// acceptable as the primary operating point (module docs).
    pub fn continue_from(&mut self, prev: &[f64]) -> Option<Root> {
        let p = self.solver.solve_from(prev, &self.newton).ok()?;
        if !p.compressive {
            return None;
        }
        let n2 = M::N2;
        for k in 0..M::N1 {
            let i = 2 * n2 + k;
            // A state whose nominal value is 0 (a fluid velocity) has no scale to measure a
            // jump by, as it has no physical range. A root within the jump of the nominal value
            // at these parameters is the branch the model declares (a cavity pressure
            // `init = P_net` that follows P_net from one grid point to the next).
            let z0 = self.nominal[i].abs();
            let jumped = (p.state[i] - prev[i]).abs() > CONTINUATION_JUMP * z0;
            let at_nominal = (p.state[i] - self.nominal[i]).abs() <= CONTINUATION_JUMP * z0;
            if z0 > 0.0 && jumped && !at_nominal {
                return None;
            }
            let (lo, hi) = z_range(self.nominal[i]);
            if p.state[i] < lo || p.state[i] > hi {
                return None;
            }
        }
        Some(p)
    }

    /// The primary operating point: by continuation from `prev` when given and acceptable, else
    /// by the full search ([`Self::primary_by_search`]), whose points it also returns.
    pub fn primary(&mut self, prev: Option<&[f64]>) -> Result<(Root, Option<Vec<Root>>)> {
        self.primary_from(prev.as_slice())
    }

    /// The primary operating point by continuation from the first acceptable of `guesses`
    /// (e.g. the secant predictor from the last two grid points, then the last point itself),
    /// else by the full search, whose points it also returns.
    pub fn primary_from(&mut self, guesses: &[&[f64]]) -> Result<(Root, Option<Vec<Root>>)> {
        for g in guesses {
            if let Some(p) = self.continue_from(g) {
                return Ok((p, None));
            }
        }
        let (primary, all) = self.primary_by_search()?;
        Ok((primary, Some(all)))
    }

    /// Further operating points besides `primary` by the map's rate scan: with `q` held at the
    /// primary's value, the rate `G_k` of each first-order state is sampled at [`SCAN_SAMPLES`]
    /// values of `z_k` over its physical range; every sign change away from the primary's own
    /// seeds a Newton run from `(q, z_k at the interpolated zero)`. Converged, in-range,
    /// distinct roots are returned. No allocation when there is no sign change.
    ///
    /// This costs ≈ 41 residual evaluations where there is no further root (a full search with
    /// multi-start and deflation costs ≈ 10× a map point), and finds the falling-branch root of μ_grd of
    /// the single-wheel model where one exists (tests/paper_findings.rs checks that it counts
    /// the same points as the full search over a map with one-, two- and no-root regions). It
    /// can miss roots whose q differs strongly from the primary's, or pairs closer than one scan
    /// interval (near a fold).
    pub fn others_near(&mut self, primary: &Root) -> Vec<Root> {
        let (n2, n1) = (M::N2, M::N1);
        let mut found: Vec<Root> = Vec::new();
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
}
