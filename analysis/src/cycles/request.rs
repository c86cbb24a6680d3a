//! What a limit-cycle branch is asked for: the parameter range, the discretization (segments,
//! RK4 steps per period), the continuation's step and point bounds, and the checks of those
//! values. Every input that scales work is bounded.

use serde::Serialize;
use squeal_runtime::ParamSet;

use crate::error::{Error, Ref, Result};
use crate::msg;

/// Largest number of points one branch computes ([`CycleRequest::max_points`]).
pub const MAX_CYCLE_POINTS: usize = 10_000;
/// Largest number of shooting segments ([`CycleRequest::segments`]).
pub const MAX_SEGMENTS: usize = 64;
/// Largest number of RK4 steps per period ([`CycleRequest::max_steps_per_period`]).
pub const MAX_STEPS_PER_PERIOD: u64 = 2_000_000;
/// Fewest RK4 steps per period the accuracy bound may ask for.
pub const MIN_STEPS_PER_PERIOD: u64 = 16;

/// Default shooting segments.
pub const DEFAULT_SEGMENTS: usize = 4;
/// Default fewest RK4 steps per period (accuracy: RK4's phase error per period is about
/// (2π/N)⁴/120 relative, 2.5e-9 at 256 steps).
pub const DEFAULT_STEPS_PER_PERIOD: u64 = 256;
/// Default largest number of branch points.
pub const DEFAULT_MAX_POINTS: usize = 200;
/// Default most RK4 steps per period.
pub const DEFAULT_MAX_STEPS_PER_PERIOD: u64 = 200_000;
/// Default amplitude of the Hopf start (largest displacement component, in or rad), as
/// `simulate`'s mode start measures it.
pub const DEFAULT_HOPF_AMPLITUDE: f64 = 1e-6;
/// Default mode amplitude of the time history of a start from a simulation (in or rad): large
/// enough to leave the sticking that regularized Coulomb friction holds small motion in
/// (docs/conventions.md, "Two regimes").
pub const DEFAULT_SIMULATION_AMPLITUDE: f64 = 1e-2;

/// How a limit-cycle branch is computed (module docs of [`crate::cycles`]).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CycleRequest {
    /// The continuation parameter (a parameter, or the plain name of a per-instance parameter
    /// of a composite, which sets every copy).
    pub param: String,
    /// The branch is followed while the parameter stays in `[min(start, stop), max(start,
    /// stop)]`; its last point is put on the bound it leaves by.
    pub start: f64,
    pub stop: f64,
    /// Shooting segments m (1 = single shooting), 1 to [`MAX_SEGMENTS`].
    pub segments: usize,
    /// Fewest RK4 steps per period (accuracy); more are taken where RK4's stability asks for
    /// them (stiffness, module docs).
    pub min_steps_per_period: u64,
    /// Most RK4 steps per period; a cycle that needs more is refused with the stiffness that
    /// asks for them.
    pub max_steps_per_period: u64,
    /// Most branch points, 1 to [`MAX_CYCLE_POINTS`].
    pub max_points: usize,
}

impl CycleRequest {
    /// A request over `param` from `start` to `stop` with the default discretization and
    /// bounds.
    pub fn new(param: impl Into<String>, start: f64, stop: f64) -> CycleRequest {
        CycleRequest {
            param: param.into(),
            start,
            stop,
            segments: DEFAULT_SEGMENTS,
            min_steps_per_period: DEFAULT_STEPS_PER_PERIOD,
            max_steps_per_period: DEFAULT_MAX_STEPS_PER_PERIOD,
            max_points: DEFAULT_MAX_POINTS,
        }
    }

    /// `(lo, hi)` of the parameter range.
    pub fn range(&self) -> (f64, f64) {
        (self.start.min(self.stop), self.start.max(self.stop))
    }

    /// [`Self::check`], and that the parameter is one of `P` (with "did you mean") that can be
    /// continued: not one that selects a law by named values (a contact `mode`).
    pub fn check_for<P: ParamSet>(&self) -> Result<()> {
        self.check()?;
        crate::params::check_name::<P>(&self.param, Ref::Param)?;
        // a law selector (named values, a contact `mode`) has no derivative, whether the name
        // is the parameter's own or that of its per-instance copies
        let targets: Vec<&str> = crate::params::targets_or_none::<P>(&self.param);
        if let Some(t) = targets.iter().find(|t| !P::is_differentiable(t)) {
            let names: Vec<&str> = P::named_values(t).iter().map(|(n, _)| *n).collect();
            return Err(Error::request(msg![
                Ref::Param,
                format!(
                    " `{}`: a parameter with named values ({}) selects a law and cannot be \
                     continued",
                    self.param,
                    names.join(", ")
                )
            ]));
        }
        Ok(())
    }

    /// Check the values (not the parameter name, which needs the model: [`Self::check_for`]).
    pub fn check(&self) -> Result<()> {
        let (a, b) = (self.start, self.stop);
        if !(a.is_finite() && b.is_finite()) || a == b || !(b - a).is_finite() {
            return Err(Error::request(msg![
                Ref::Param,
                format!(
                    " `{}={a}:{b}`: expected a range START:STOP of two different finite values",
                    self.param
                )
            ]));
        }
        if !(1..=MAX_SEGMENTS).contains(&self.segments) {
            return Err(Error::request(msg![
                Ref::Segments,
                format!(" `{}`: expected 1 to {MAX_SEGMENTS}", self.segments)
            ]));
        }
        let (lo, hi) = (self.min_steps_per_period, self.max_steps_per_period);
        if !(MIN_STEPS_PER_PERIOD..=MAX_STEPS_PER_PERIOD).contains(&lo) {
            return Err(Error::request(msg![
                Ref::StepsPerPeriod,
                format!(" `{lo}`: expected {MIN_STEPS_PER_PERIOD} to {MAX_STEPS_PER_PERIOD}")
            ]));
        }
        if !(lo..=MAX_STEPS_PER_PERIOD).contains(&hi) {
            return Err(Error::request(msg![
                Ref::MaxStepsPerPeriod,
                format!(" `{hi}`: expected {lo} (the fewest steps) to {MAX_STEPS_PER_PERIOD}")
            ]));
        }
        if !(1..=MAX_CYCLE_POINTS).contains(&self.max_points) {
            return Err(Error::request(msg![
                Ref::MaxPoints,
                format!(" `{}`: expected 1 to {MAX_CYCLE_POINTS}", self.max_points)
            ]));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn checks_name_the_input() {
        let flag = |r: Ref| format!("--{}", r.name().replace('_', "-"));
        assert!(CycleRequest::new("mu", 0.0, 1.0).check().is_ok());
        let e = CycleRequest::new("mu", 1.0, 1.0).check().unwrap_err();
        assert!(e.render(&flag).starts_with("--param `mu=1:1`"), "{e}");
        let mut r = CycleRequest::new("mu", 0.0, 1.0);
        r.segments = 0;
        assert!(r.check().unwrap_err().render(&flag).contains("--segments"));
        r.segments = 2;
        r.min_steps_per_period = 4;
        assert!(r
            .check()
            .unwrap_err()
            .render(&flag)
            .contains("--steps-per-period"));
        r.min_steps_per_period = 1000;
        r.max_steps_per_period = 500;
        assert!(r
            .check()
            .unwrap_err()
            .render(&flag)
            .contains("--max-steps-per-period"));
        r.max_steps_per_period = 1000;
        r.max_points = MAX_CYCLE_POINTS + 1;
        assert!(r
            .check()
            .unwrap_err()
            .render(&flag)
            .contains("--max-points"));
        assert_eq!(CycleRequest::new("p", 3.0, -1.0).range(), (-1.0, 3.0));
    }
}
