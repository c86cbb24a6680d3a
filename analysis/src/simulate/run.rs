//! One time history: initial state, step-size warnings, the integration driving the
//! [`Recorder`], and the summary of the analysed signal.

use std::ops::ControlFlow;

use squeal_runtime::integrate::{dopri5, rk4, DopriOptions, IntegrateError, Rk4Options};
use squeal_runtime::jacobian::{EvalError, Workspace};
use squeal_runtime::signal::EnvelopeTracker;
use squeal_runtime::{Model, Regime};

use crate::error::{Error, Result};
use crate::progress::Progress;
use crate::simulate::cadence::{Cadence, MAX_SIGNAL_SAMPLES};
use crate::simulate::columns::{default_columns, parse_columns, signal, Col};
use crate::simulate::recorder::{Recorder, RowSink};
use crate::simulate::request::{Method, SimRequest};
use crate::simulate::result::{Series, SimSummary, Simulation};
use crate::simulate::signal::{analyse_signal, SignalSettings};
use crate::simulate::start::{initial_state, Linearization};
use crate::simulate::step::step_warnings;
use crate::state_names::state_names;

/// Run one time history of model `M` with parameters `p`, streaming rows into `sink`. With
/// `keep_plot`, keep the plotted series (≤ [`crate::simulate::MAX_PLOT_POINTS`] points each).
/// A run stopped by a non-finite state is `Ok` with `summary.stopped` set (the rows written
/// stay valid) and no signal measures ([`SimSummary::conclude`]).
pub fn simulate<M: Model>(
    p: &M::Params,
    req: &SimRequest,
    sink: &mut dyn RowSink,
    progress: &dyn Progress,
    keep_plot: bool,
) -> Result<Simulation> {
    req.check()?;
    let mut warnings = Vec::new();
    let names = req.outputs.clone().unwrap_or_else(default_columns::<M>);
    let cols = parse_columns::<M>(&names)?;
    let (mut state, lin) = initial_state::<M>(p, &req.start, &mut warnings)?;
    let s0 = state.clone();
    let step_too_long = step_warnings::<M>(p, req, lin.as_ref(), &state, &mut warnings);
    let cad = Cadence::new(req.t_end, req.dt, req.every, lin.as_ref().map(|l| l.rho));
    let (sig, sig_name, sig_unit) = signal::<M>()?;
    let level = lin.as_ref().map(|l| signal_level::<M>(p, sig, &l.state));
    let columns: Vec<(String, String)> = cols
        .iter()
        .map(|(_, n, u)| (n.clone(), u.clone()))
        .collect();
    for w in &warnings {
        sink.warn(w);
    }
    sink.begin(&columns)?;
    let need_deriv =
        matches!(sig, Col::Deriv(_)) || cols.iter().any(|c| matches!(c.0, Col::Deriv(_)));
    let plot_cols = plot_columns::<M>(&cols, sig);
    progress.begin("simulate", cad.steps);
    let mut rec = Recorder::<M> {
        params: p.clone(),
        ws: if need_deriv {
            Some(Workspace::<M>::new(p.clone()).map_err(eval_err::<M>)?)
        } else {
            None
        },
        cols: cols.iter().map(|c| c.0).collect(),
        outs: vec![0.0; M::output_info().len()],
        deriv: vec![0.0; M::N_STATE],
        row: vec![0.0; cols.len()],
        need_outputs: matches!(sig, Col::Output(_))
            || cols.iter().any(|c| matches!(c.0, Col::Output(_))),
        need_deriv,
        sink,
        cad,
        sig,
        signal: Vec::with_capacity((cad.steps / cad.signal + 2).min(MAX_SIGNAL_SAMPLES) as usize),
        tracker: level.and_then(|l| EnvelopeTracker::new(req.dt * cad.signal as f64, l).ok()),
        keep_plot,
        plot_t: Vec::new(),
        plot_vals: vec![Vec::new(); plot_cols.len()],
        plot_cols,
        rim: None,
        separated: None,
        rows: 0,
        names: cols.iter().map(|c| c.1.clone()).collect(),
        overflow: None,
        error: None,
        progress,
        reported: 0,
        last_t: 0.0,
    };
    let result = match req.method {
        Method::Rk4 => integrate_rk4::<M>(p, req, &mut state, &mut rec),
        Method::Dopri { rtol, atol } => {
            integrate_dopri::<M>(p, req, rtol, atol, &mut state, &mut rec)
        }
    }?;
    let summary = summarize(&mut rec, req, result, level, lin.as_ref(), step_too_long)?;
    let (mut summary, mut spec) = summary;
    spec.signal = sig_name.clone();
    spec.unit = sig_unit.clone();
    summary.compression_only = M::compression_only(p);
    summary.conclude(&sig_name, &sig_unit);
    let series = rec
        .plot_cols
        .iter()
        .zip(rec.plot_vals)
        .map(|(&i, values)| Series {
            name: columns[i].0.clone(),
            unit: columns[i].1.clone(),
            values,
        })
        .collect();
    Ok(Simulation {
        columns,
        t: rec.plot_t,
        series,
        spectrum: spec,
        summary,
        warnings,
        dt: req.dt,
        method: req.method.name(),
        start: req.start.clone(),
        initial_state: state_names::<M>().into_iter().zip(s0).collect(),
    })
}

fn eval_err<M: Model>(e: EvalError) -> Error {
    Error::input(format!("{}: {e}", M::NAME))
}

/// The operating-point value of the analysed signal `sig` at `state`: the envelope is measured
/// about it.
fn signal_level<M: Model>(p: &M::Params, sig: Col, state: &[f64]) -> f64 {
    match sig {
        Col::Output(j) => {
            let mut outs = vec![0.0; M::output_info().len()];
            M::outputs(p, Regime::Nonlinear, state, &mut outs);
            outs[j]
        }
        Col::State(i) => state[i],
        Col::Deriv(_) => 0.0,
    }
}

/// The plotted columns (indices into `cols`): the analysed signal first, then up to six more —
/// outputs and the DOFs or states the model's `columns` name before the other DOFs.
/// single_wheel declares seven outputs: F_rod, five more, then the contact fraction.
fn plot_columns<M: Model>(cols: &[(Col, String, String)], sig: Col) -> Vec<usize> {
    let declared = M::analysis().columns;
    let mut plot_cols: Vec<usize> = Vec::new();
    if let Some(i) = cols.iter().position(|c| c.0 == sig) {
        plot_cols.push(i);
    }
    for pass in 0..2 {
        for (i, c) in cols.iter().enumerate() {
            let first = matches!(c.0, Col::Output(_)) || declared.contains(&c.1.as_str());
            if (pass == 0) == first && !plot_cols.contains(&i) && plot_cols.len() < 7 {
                plot_cols.push(i);
            }
        }
    }
    plot_cols
}

/// What the integration returned: steps taken, or the integrator's error.
type Integrated = std::result::Result<u64, IntegrateError>;

/// Fixed-step RK4 from `state` over `req.t_end`, every step sampled by `rec`.
fn integrate_rk4<M: Model>(
    p: &M::Params,
    req: &SimRequest,
    state: &mut [f64],
    rec: &mut Recorder<'_, M>,
) -> Result<Integrated> {
    let mut ws = Workspace::<M>::new(p.clone()).map_err(eval_err::<M>)?;
    let (dt, steps) = (req.dt, rec.cad.steps);
    let opts = Rk4Options {
        dt,
        duration: req.t_end,
        every: 1,
        regime: Regime::Nonlinear,
    };
    let mut k = 0u64;
    Ok(rk4(&mut ws, state, 0.0, &opts, |t, s| {
        let last = k == steps;
        let uniform = (t - k as f64 * dt).abs() <= 1e-9 * dt;
        let r = rec.sample(k, t, s, uniform, last);
        k += 1;
        r
    })
    .map(|s| s.steps))
}

/// Adaptive Dormand–Prince 5(4) from `state` over `req.t_end`, sampled for `rec` every `req.dt`
/// by cubic Hermite interpolation between accepted steps.
fn integrate_dopri<M: Model>(
    p: &M::Params,
    req: &SimRequest,
    rtol: f64,
    atol: f64,
    state: &mut [f64],
    rec: &mut Recorder<'_, M>,
) -> Result<Integrated> {
    let mut ws = Workspace::<M>::new(p.clone()).map_err(eval_err::<M>)?;
    let mut opts = DopriOptions::new(req.t_end);
    opts.rtol = rtol;
    opts.atol = atol;
    let mut ws2 = Workspace::<M>::new(p.clone()).map_err(eval_err::<M>)?;
    let n = M::N_STATE;
    let (dt, steps) = (req.dt, rec.cad.steps);
    let (mut tp, mut sp, mut fp) = (0.0, vec![0.0; n], vec![0.0; n]);
    let mut f1 = vec![0.0; n];
    let mut si = vec![0.0; n];
    let mut k = 0u64;
    let mut first = true;
    Ok(dopri5(&mut ws, state, 0.0, &opts, |t, s| {
        ws2.rhs(Regime::Nonlinear, s, &mut f1);
        if first {
            first = false;
            tp = t;
            sp.copy_from_slice(s);
            fp.copy_from_slice(&f1);
            let r = rec.sample(0, 0.0, s, true, false);
            k = 1;
            return r;
        }
        // Uniform samples t_k = k·dt in (tp, t], cubic Hermite interpolation.
        let h = t - tp;
        while k <= steps {
            let tk = if k == steps { req.t_end } else { k as f64 * dt };
            if tk > t + 1e-12 * dt {
                break;
            }
            let th = ((tk - tp) / h).clamp(0.0, 1.0);
            let (h00, h10, h01, h11) = (
                (1.0 + 2.0 * th) * (1.0 - th) * (1.0 - th),
                th * (1.0 - th) * (1.0 - th),
                th * th * (3.0 - 2.0 * th),
                th * th * (th - 1.0),
            );
            for i in 0..n {
                si[i] = h00 * sp[i] + h10 * h * fp[i] + h01 * s[i] + h11 * h * f1[i];
            }
            let uniform = k < steps || (req.t_end - k as f64 * dt).abs() <= 1e-9 * dt;
            if rec.sample(k, tk, &si, uniform, k == steps).is_break() {
                return ControlFlow::Break(());
            }
            k += 1;
        }
        tp = t;
        sp.copy_from_slice(s);
        fp.copy_from_slice(&f1);
        ControlFlow::Continue(())
    })
    .map(|s| s.steps))
}

/// The summary of a finished integration: where and why it stopped, the analysed signal's
/// measures, the recorder's counts and the linearization's reference values (the signal's name
/// and the conclusions follow in [`SimSummary::conclude`]).
fn summarize<M: Model>(
    rec: &mut Recorder<'_, M>,
    req: &SimRequest,
    result: Integrated,
    level: Option<f64>,
    lin: Option<&Linearization>,
    step_too_long: bool,
) -> Result<(SimSummary, crate::simulate::SpectrumData)> {
    if let Some(e) = rec.error.take() {
        return Err(e);
    }
    let likely = if step_too_long {
        "; likely cause: the time step exceeds RK4's stability limit for the stiffest mode \
         (see the step-size warnings)"
    } else {
        ""
    };
    let stop = |what: String| {
        format!("integration stopped: {what}; the record ends at the last finite state{likely}")
    };
    let (steps, stopped) = match (result, rec.overflow.take()) {
        (_, Some((step, what))) => (step, Some(stop(what))),
        (Ok(steps), None) => (steps, None),
        (Err(e @ IntegrateError::NonFinite { step, .. }), None) => {
            (step, Some(stop(e.to_string())))
        }
        (Err(e), None) => return Err(Error::analysis(format!("{}: {e}", M::NAME))),
    };
    rec.sink.finish()?;
    let sig_dt = req.dt * rec.cad.signal as f64;
    let peaks = rec.tracker.take().map(|t| t.into_peaks());
    let settings = SignalSettings {
        dt: sig_dt,
        level,
        fit_window: req.fit_window,
    };
    let (mut summary, spec) = analyse_signal(&rec.signal, &settings, peaks);
    summary.rim_separation = rec.rim;
    summary.full_separation = rec.separated;
    summary.stopped = stopped;
    summary.t_reached = rec.last_t;
    summary.steps = steps;
    summary.rows = rec.rows;
    summary.every = rec.cad.every;
    summary.signal_dt = sig_dt;
    summary.signal_samples = rec.signal.len() as u64;
    if let Some(l) = lin {
        summary.linear_growth_rate = l.lambda.re;
        summary.linear_freq_hz = l.lambda.im.abs() / (2.0 * std::f64::consts::PI);
        summary.max_natural_freq_hz = l.rho / (2.0 * std::f64::consts::PI);
        summary.linearly_unstable = Some(l.unstable);
    }
    Ok((summary, spec))
}
