//! Progress reports and cancellation of long analyses (maps, sweeps, time histories,
//! ensembles), as a callback the caller implements: a front end draws a progress bar or checks
//! for an interrupt; [`Silent`] does neither.

use std::ops::ControlFlow;

/// Receives the progress of an analysis. Maps and ensembles call it from several worker
/// threads at once.
pub trait Progress: Sync {
    /// An analysis of `total` steps (grid points, members, integration steps) named `what`
    /// (`"map"`, `"sweep"`, `"simulate"`, `"ensemble"`) begins.
    fn begin(&self, what: &str, total: u64) {
        let _ = (what, total);
    }
    /// `steps` more steps are done. `Break` cancels the analysis, which then returns
    /// [`crate::Error::Cancelled`] (keep returning `Break` once cancelled: workers that are
    /// still running stop at their next report).
    fn advance(&self, steps: u64) -> ControlFlow<()> {
        let _ = steps;
        ControlFlow::Continue(())
    }
}

/// No progress reports, never cancels.
#[derive(Debug, Clone, Copy, Default)]
pub struct Silent;

impl Progress for Silent {}

/// `Err(Cancelled)` when the report asks to stop.
pub(crate) fn advance(p: &dyn Progress, steps: u64) -> crate::Result<()> {
    match p.advance(steps) {
        ControlFlow::Continue(()) => Ok(()),
        ControlFlow::Break(()) => Err(crate::Error::Cancelled),
    }
}
