//! What a running time history keeps: the decimated rows it streams to a [`RowSink`], the
//! analysed signal at its own sample rate (with a streaming envelope), the plotted points, and
//! the first time the contact separates; at the cadences of [`crate::simulate::cadence`].

use std::ops::ControlFlow;

use squeal_runtime::jacobian::Workspace;
use squeal_runtime::signal::EnvelopeTracker;
use squeal_runtime::{Model, Regime};

use crate::error::{Error, Message, Result};
use crate::progress::Progress;
use crate::simulate::cadence::Cadence;
use crate::simulate::columns::Col;

/// Steps between two progress reports.
const REPORT_EVERY: u64 = 4096;

/// Receiver of the time-history rows while the integration runs.
pub trait RowSink {
    /// Called once before the first row with the column names and units (without `t`).
    fn begin(&mut self, columns: &[(String, String)]) -> Result<()>;
    /// One row: time (s) and one value per column.
    fn row(&mut self, t: f64, values: &[f64]) -> Result<()>;
    /// Called once after the last row (flush).
    fn finish(&mut self) -> Result<()>;
    /// A warning about the run, issued before the integration starts (e.g. a time step too
    /// long for the highest natural frequency). Ignored by default.
    fn warn(&mut self, _message: &Message) {}
}

/// A sink that discards the rows (ensembles, tests).
#[derive(Debug, Default, Clone, Copy)]
pub struct NullSink;

impl RowSink for NullSink {
    fn begin(&mut self, _: &[(String, String)]) -> Result<()> {
        Ok(())
    }
    fn row(&mut self, _: f64, _: &[f64]) -> Result<()> {
        Ok(())
    }
    fn finish(&mut self) -> Result<()> {
        Ok(())
    }
}

pub(crate) struct Recorder<'a, M: Model> {
    pub params: M::Params,
    /// For derivative columns.
    pub ws: Option<Workspace<M>>,
    pub cols: Vec<Col>,
    pub outs: Vec<f64>,
    pub deriv: Vec<f64>,
    pub row: Vec<f64>,
    pub need_outputs: bool,
    pub need_deriv: bool,
    pub sink: &'a mut dyn RowSink,
    pub cad: Cadence,
    pub sig: Col,
    pub signal: Vec<f64>,
    pub tracker: Option<EnvelopeTracker>,
    pub keep_plot: bool,
    pub plot_cols: Vec<usize>,
    pub plot_t: Vec<f64>,
    pub plot_vals: Vec<Vec<f64>>,
    pub rim: Option<f64>,
    /// First time a contact patch separated completely.
    pub separated: Option<f64>,
    pub rows: u64,
    /// Column names, for [`Self::overflow`].
    pub names: Vec<String>,
    /// A recorded column that became non-finite while the state was still finite (an output
    /// overflowing one step before the state does): where, as a sentence; the record stops.
    pub overflow: Option<(u64, String)>,
    pub error: Option<Error>,
    pub progress: &'a dyn Progress,
    pub reported: u64,
    pub last_t: f64,
}

impl<M: Model> Recorder<'_, M> {
    fn value(&self, c: Col, s: &[f64]) -> f64 {
        match c {
            Col::State(i) => s[i],
            Col::Output(j) => self.outs[j],
            Col::Deriv(i) => self.deriv[i],
        }
    }

    /// Sample number `k` (time `t = k·dt` for uniform samples; `uniform = false` for the
    /// shortened last RK4 step). `last` marks the final sample. `Break` stops the integration
    /// (a sink error or a cancel, kept in `self.error`).
    pub fn sample(
        &mut self,
        k: u64,
        t: f64,
        s: &[f64],
        uniform: bool,
        last: bool,
    ) -> ControlFlow<()> {
        if let Some(c) = M::min_contact_compression(&self.params, s) {
            if c < 0.0 && self.rim.is_none() {
                self.rim = Some(t);
            }
        }
        if self.separated.is_none() {
            if let Some(c) = M::min_peak_contact_compression(&self.params, s) {
                if c <= 0.0 {
                    self.separated = Some(t);
                }
            }
        }
        self.last_t = t;
        let want_sig = uniform && k.is_multiple_of(self.cad.signal);
        let want_row = k.is_multiple_of(self.cad.every) || last;
        let want_plot = self.keep_plot && (k.is_multiple_of(self.cad.plot) || last);
        if !(want_sig || want_row || want_plot) {
            return ControlFlow::Continue(());
        }
        if self.need_outputs {
            M::outputs(&self.params, Regime::Nonlinear, s, &mut self.outs);
        }
        let sig_deriv = want_sig && matches!(self.sig, Col::Deriv(_));
        if self.need_deriv && (want_row || want_plot || sig_deriv) {
            if let Some(ws) = self.ws.as_mut() {
                ws.rhs(Regime::Nonlinear, s, &mut self.deriv);
            }
        }
        if want_sig {
            let v = self.value(self.sig, s);
            if v.is_finite() {
                self.signal.push(v);
                if let Some(tr) = self.tracker.as_mut() {
                    let _ = tr.push(v);
                }
            }
        }
        if want_row || want_plot {
            for (r, &c) in self.row.iter_mut().zip(&self.cols) {
                *r = match c {
                    Col::State(i) => s[i],
                    Col::Output(j) => self.outs[j],
                    Col::Deriv(i) => self.deriv[i],
                };
            }
        }
        if want_row || want_plot {
            if let Some(c) = self.row.iter().position(|v| !v.is_finite()) {
                self.overflow = Some((
                    k,
                    format!(
                        "`{}` became non-finite at t = {t} s (step {k}) while the state was \
                         finite: {} = {}",
                        self.names[c], self.names[c], self.row[c]
                    ),
                ));
                return ControlFlow::Break(());
            }
        }
        if want_row {
            if let Err(e) = self.sink.row(t, &self.row) {
                self.error = Some(e);
                return ControlFlow::Break(());
            }
            self.rows += 1;
        }
        if want_plot {
            self.plot_t.push(t);
            for (v, &c) in self.plot_vals.iter_mut().zip(&self.plot_cols) {
                v.push(self.row[c]);
            }
        }
        if k >= self.reported + REPORT_EVERY || last {
            let flow = self.progress.advance(k - self.reported);
            self.reported = k;
            if flow.is_break() {
                self.error = Some(Error::Cancelled);
                return ControlFlow::Break(());
            }
        }
        ControlFlow::Continue(())
    }
}
