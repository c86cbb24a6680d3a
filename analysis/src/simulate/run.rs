//! One time history: initial state, step-size warnings, the integration driving the
//! [`Recorder`], and the summary of the analysed signal.

use std::ops::ControlFlow;

use squeal_runtime::integrate::{dopri5, rk4, DopriOptions, IntegrateError, Rk4Options};
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::signal::EnvelopeTracker;
use squeal_runtime::{Model, Regime};

use crate::error::{Error, Message, Ref, Result};
use crate::msg;
use crate::progress::Progress;
use crate::simulate::columns::{default_columns, parse_columns, signal, Col};
use crate::simulate::recorder::{Cadence, Recorder, RowSink, MAX_SIGNAL_SAMPLES};
use crate::simulate::request::{Method, SimRequest};
use crate::simulate::result::{Series, Simulation};
use crate::simulate::signal::{analyse_signal, SignalSettings};
use crate::simulate::start::{initial_state, nonlinear_spectral_radius, Linearization};
use crate::state_names::state_names;

/// Warn when `dt` exceeds this fraction of the period `2π/ρ` of the highest natural frequency.
pub const DT_WARN_FRACTION: f64 = 1.0 / 20.0;
/// A second warning is issued when `dt·ρ_NL` exceeds this, ρ_NL the spectral radius of the
/// Jacobian of the *regularized* equations (Regime::Nonlinear) at the initial state: regularized
/// Coulomb terms tanh(v/eps) are stiff dampers (slope μ·|F|/eps) that the linearization with
/// C_eq = 0 does not see. RK4's stability interval on the negative real axis ends at ≈ 2.785.
pub const RK4_STIFF_LIMIT: f64 = 2.5;
/// The second warning blames regularized terms only when ρ_NL exceeds the linearization's
/// spectral radius by this factor; otherwise the stiffness is the model's own.
pub const REGULARIZED_STIFFNESS_RATIO: f64 = 1.5;

/// Fraction of RK4's stability bound [`RK4_STIFF_LIMIT`]`/ρ` that [`stable_rk4_step`] takes.
pub const STABLE_STEP_SAFETY: f64 = 0.8;

/// A fixed RK4 step for a run from `start` when the caller has none of its own: `dt_max` where
/// RK4 is stable with it at the initial state, otherwise the largest step of the 1-2-5 series at
/// or below [`STABLE_STEP_SAFETY`]` × `[`RK4_STIFF_LIMIT`]` / ρ`, ρ the larger spectral radius of
/// the Jacobians of the nonlinear and the linearized equations at the initial state (a stiff
/// structure such as multi_stage's 284 kHz tube modes needs 1e-6 s where single_wheel runs at
/// 1e-5 s). Returns the step and ρ; `None` when the initial state or its Jacobian cannot be
/// formed (the run itself then reports why).
pub fn stable_rk4_step<M: Model>(
    p: &M::Params,
    start: &crate::simulate::Start,
    dt_max: f64,
) -> Option<(f64, f64)> {
    let mut ignored = Vec::new();
    let (state, lin) = initial_state::<M>(p, start, &mut ignored).ok()?;
    let rho_nl = nonlinear_spectral_radius::<M>(p, &state)?;
    let rho = lin.map_or(rho_nl, |l| rho_nl.max(l.rho));
    if !(rho.is_finite() && rho > 0.0) || dt_max * rho <= RK4_STIFF_LIMIT {
        return Some((dt_max, rho));
    }
    Some((floor_125(STABLE_STEP_SAFETY * RK4_STIFF_LIMIT / rho), rho))
}

/// The largest of 1, 2, 5 × 10^k at or below `x` (> 0).
fn floor_125(x: f64) -> f64 {
    let e = 10f64.powi(x.log10().floor() as i32);
    // the mantissa; x just below a power of ten can round it up to 10
    let m = x / e;
    let n = if m >= 10.0 {
        10.0
    } else if m >= 5.0 {
        5.0
    } else if m >= 2.0 {
        2.0
    } else {
        1.0
    };
    n * e
}

/// The step-size warnings of an RK4 run from `state` (module docs of [`crate::simulate`]).
fn step_warnings<M: Model>(
    p: &M::Params,
    req: &SimRequest,
    lin: Option<&Linearization>,
    state: &[f64],
    warnings: &mut Vec<Message>,
) {
    if req.method != Method::Rk4 {
        return;
    }
    if let Some(l) = lin {
        let period = 2.0 * std::f64::consts::PI / l.rho;
        if req.dt > DT_WARN_FRACTION * period {
            warnings.push(msg![
                Ref::Dt,
                format!(
                    " {} s is more than 1/{} of the period {:.3e} s of the highest natural \
                     frequency ({:.1} Hz, |λ|max = {:.4e} 1/s) of the linearized system; RK4 is \
                     inaccurate there and unstable for dt·|λ| above ≈ 2.8 — use ",
                    req.dt,
                    (1.0 / DT_WARN_FRACTION).round(),
                    period,
                    l.rho / (2.0 * std::f64::consts::PI),
                    l.rho,
                ),
                Ref::Dt,
                format!(" ≤ {:.2e}", DT_WARN_FRACTION * period)
            ]);
        }
    }
    if let Some(rho) = nonlinear_spectral_radius::<M>(p, state) {
        // Stiffer than the linearization: regularized terms that it replaces. As stiff: the
        // model's own (negative_damping has no regularized term), so no regularization to widen.
        let regularized = lin.is_none_or(|l| rho > REGULARIZED_STIFFNESS_RATIO * l.rho);
        if req.dt * rho > RK4_STIFF_LIMIT && !regularized {
            warnings.push(msg![
                Ref::Dt,
                format!(
                    " {} s: dt·|λ|max = {:.2} for the Jacobian of the nonlinear equations at the \
                     initial state (|λ|max = {:.4e} 1/s); RK4 is stable only up to ≈ 2.8 — use ",
                    req.dt,
                    req.dt * rho,
                    rho,
                ),
                Ref::Dt,
                format!(" ≤ {:.2e} or ", RK4_STIFF_LIMIT / rho),
                Ref::Method,
                " dopri"
            ]);
        } else if req.dt * rho > RK4_STIFF_LIMIT {
            warnings.push(msg![
                Ref::Dt,
                format!(
                    " {} s: dt·|λ|max = {:.2} for the Jacobian of the regularized (nonlinear) \
                     equations at the initial state (|λ|max = {:.4e} 1/s, stiff regularized \
                     terms such as Coulomb friction tanh(v/eps)); RK4 is stable only up to ≈ 2.8 \
                     — use ",
                    req.dt,
                    req.dt * rho,
                    rho,
                ),
                Ref::Dt,
                format!(
                    " ≤ {:.2e}, a wider regularization, or ",
                    RK4_STIFF_LIMIT / rho
                ),
                Ref::Method,
                " dopri"
            ]);
        }
    }
}

/// Run one time history of model `M` with parameters `p`, streaming rows into `sink`. With
/// `keep_plot`, keep the plotted series (≤ [`crate::simulate::MAX_PLOT_POINTS`] points each).
/// A run stopped by a non-finite state is `Ok` with `summary.stopped` set (the rows written
/// stay valid).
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
    let before = warnings.len();
    step_warnings::<M>(p, req, lin.as_ref(), &state, &mut warnings);
    let step_too_long = warnings.len() > before;
    let cad = Cadence::new(req, lin.as_ref().map(|l| l.rho));
    let (sig, sig_name, sig_unit) = signal::<M>()?;
    let sig_dt = req.dt * cad.signal as f64;
    // Envelope about the operating-point value of the signal.
    let mut outs0 = vec![0.0; M::output_info().len()];
    let level = lin.as_ref().map(|l| match sig {
        Col::Output(j) => {
            M::outputs(p, Regime::Nonlinear, &l.state, &mut outs0);
            outs0[j]
        }
        Col::State(i) => l.state[i],
        Col::Deriv(_) => 0.0,
    });
    let tracker = level.and_then(|l| EnvelopeTracker::new(sig_dt, l).ok());
    let need_deriv =
        matches!(sig, Col::Deriv(_)) || cols.iter().any(|c| matches!(c.0, Col::Deriv(_)));
    let need_outputs =
        matches!(sig, Col::Output(_)) || cols.iter().any(|c| matches!(c.0, Col::Output(_)));
    let columns: Vec<(String, String)> = cols
        .iter()
        .map(|(_, n, u)| (n.clone(), u.clone()))
        .collect();
    // Plot: the analysed signal first, then up to six more columns (outputs and the DOFs or
    // states the model's `columns` name before the other DOFs). single_wheel declares seven
    // outputs: F_rod, five more, then the contact fraction.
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
    for w in &warnings {
        sink.warn(w);
    }
    sink.begin(&columns)?;
    let eval_err =
        |e: squeal_runtime::jacobian::EvalError| Error::input(format!("{}: {e}", M::NAME));
    let ws_rhs = if need_deriv {
        Some(Workspace::<M>::new(p.clone()).map_err(eval_err)?)
    } else {
        None
    };
    progress.begin("simulate", cad.steps);
    let mut rec = Recorder::<M> {
        params: p.clone(),
        ws: ws_rhs,
        cols: cols.iter().map(|c| c.0).collect(),
        outs: vec![0.0; M::output_info().len()],
        deriv: vec![0.0; M::N_STATE],
        row: vec![0.0; cols.len()],
        need_outputs,
        need_deriv,
        sink,
        cad,
        sig,
        signal: Vec::with_capacity((cad.steps / cad.signal + 2).min(MAX_SIGNAL_SAMPLES) as usize),
        tracker,
        keep_plot,
        plot_cols: plot_cols.clone(),
        plot_t: Vec::new(),
        plot_vals: vec![Vec::new(); plot_cols.len()],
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
    let mut ws = Workspace::<M>::new(p.clone()).map_err(eval_err)?;
    let dt = req.dt;
    let result = match req.method {
        Method::Rk4 => {
            let opts = Rk4Options {
                dt,
                duration: req.t_end,
                every: 1,
                regime: Regime::Nonlinear,
            };
            let steps = cad.steps;
            let mut k = 0u64;
            rk4(&mut ws, &mut state, 0.0, &opts, |t, s| {
                let last = k == steps;
                let uniform = (t - k as f64 * dt).abs() <= 1e-9 * dt;
                let r = rec.sample(k, t, s, uniform, last);
                k += 1;
                r
            })
            .map(|s| (s.steps, s.t))
        }
        Method::Dopri { rtol, atol } => {
            let mut opts = DopriOptions::new(req.t_end);
            opts.rtol = rtol;
            opts.atol = atol;
            let mut ws2 = Workspace::<M>::new(p.clone()).map_err(eval_err)?;
            let n = M::N_STATE;
            let (mut tp, mut sp, mut fp) = (0.0, vec![0.0; n], vec![0.0; n]);
            let mut f1 = vec![0.0; n];
            let mut si = vec![0.0; n];
            let mut k = 0u64;
            let steps = cad.steps;
            let mut first = true;
            dopri5(&mut ws, &mut state, 0.0, &opts, |t, s| {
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
            .map(|s| (s.steps, s.t))
        }
    };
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
        (Ok((steps, _)), None) => (steps, None),
        (Err(e @ IntegrateError::NonFinite { step, .. }), None) => {
            (step, Some(stop(e.to_string())))
        }
        (Err(e), None) => return Err(Error::analysis(format!("{}: {e}", M::NAME))),
    };
    rec.sink.finish()?;
    let peaks = rec.tracker.take().map(|t| t.into_peaks());
    let (mut summary, mut spec) = analyse_signal(
        &rec.signal,
        &SignalSettings {
            dt: sig_dt,
            level,
            fit_window: req.fit_window,
        },
        peaks,
    );
    spec.signal = sig_name;
    spec.unit = sig_unit;
    summary.rim_separation = rec.rim;
    summary.full_separation = rec.separated;
    summary.compression_only = M::compression_only(p);
    summary.stopped = stopped;
    summary.t_reached = rec.last_t;
    summary.steps = steps;
    summary.rows = rec.rows;
    summary.signal_dt = sig_dt;
    summary.signal_samples = rec.signal.len() as u64;
    if let Some(l) = &lin {
        summary.linear_growth_rate = l.lambda.re;
        summary.linear_freq_hz = l.lambda.im.abs() / (2.0 * std::f64::consts::PI);
        summary.max_natural_freq_hz = l.rho / (2.0 * std::f64::consts::PI);
        summary.linearly_unstable = Some(l.unstable);
    }
    summary.every = cad.every;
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
        method: req.method.name(),
        start: req.start.clone(),
        initial_state: state_names::<M>().into_iter().zip(s0).collect(),
    })
}

#[cfg(test)]
mod tests {
    use super::floor_125;

    #[test]
    fn steps_of_the_1_2_5_series() {
        for (x, want) in [
            (1.12e-6, 1e-6),
            (2.0e-6, 2e-6),
            (4.99e-5, 2e-5),
            (5.0e-5, 5e-5),
            (9.99e-4, 5e-4),
            (1.0, 1.0),
        ] {
            let got = floor_125(x);
            assert!(
                (got - want).abs() <= 1e-12 * want,
                "{x}: {got} against {want}"
            );
            assert!(got <= x * (1.0 + 1e-12));
        }
    }
}
