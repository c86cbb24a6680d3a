//! One grid point of a map or sweep by continuation: the primary operating point from the
//! previous points of the row (Newton from the secant predictor `2 s₁ − s₀`, then from the last
//! point, [`crate::operating_point::Engine::continue_from`]), the full search at a row start and
//! where continuation fails, and what else the point counts ([`Count`]).

use squeal_runtime::equilibrium::OperatingPoint as Root;
use squeal_runtime::{Model, ParamSet};

use crate::error::{Error, Result};
use crate::grid_point::{GridPoint, PointSummary};
use crate::operating_point::{same_state, Engine};
use crate::stability::{is_unstable, least_stable};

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
    /// (else the full search runs). A point without an operating point (or whose analysis
    /// fails) is an empty [`GridPoint`]; parameters outside the model's constraints are an
    /// input error.
    pub fn point(&mut self, p: M::Params, continue_row: bool, count: Count) -> Result<GridPoint> {
        if let Err(v) = p.validate() {
            // A grid value outside a parameter's constraint is bad input, not a missing point.
            return Err(Error::input(format!(
                "invalid parameters: {}",
                v.join("; ")
            )));
        }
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
            Err(Error::NoOperatingPoint(_) | Error::Analysis(_)) => {
                self.known = 0;
                return Ok(GridPoint::default());
            }
            Err(e) => return Err(e),
        };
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
            (Count::Reduced, None) => engine.others_near(&primary),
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
        std::mem::swap(&mut self.last, &mut self.before);
        self.last.copy_from_slice(&primary.state);
        self.known = (self.known + 1).min(2);
        Ok(GridPoint { points })
    }
}
