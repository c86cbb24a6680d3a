//! `squeal simulate`: time histories of the full nonlinear equations (paper Sec. IV.C), generic
//! over every model the DSL compiles.
//!
//! # What a run does
//! 1. Finds the primary operating point (Eq. 35, [`Regime::Linearized`]) and linearizes there
//!    (Eq. 39): eigenvalues, the most unstable mode, the spectral radius ρ = max |λ| (1/s).
//! 2. Builds the initial state ([`Start`]): the operating point plus a perturbation of one DOF or
//!    rate, or plus the most unstable mode shape scaled to an amplitude, or a state read from a
//!    file.
//! 3. Integrates `ṡ = f(s)` (Eq. 29 in first-order form) in [`Regime::Nonlinear`] — every Coulomb
//!    term `sgn(v)` regularized as `tanh(v/eps)` (ERRATA.md) — with fixed-step RK4 (the paper's
//!    method) or the adaptive Dormand–Prince 5(4) reference ([`Method`]).
//! 4. Streams the time history (decimated) to a [`RowSink`] while integrating, and keeps in memory
//!    only what the summary needs: the analysed signal (the rod load `F_rod` when the model has
//!    one, else the first DOF) at a sample rate of [`SAMPLES_PER_PERIOD`] samples per period of
//!    the highest natural frequency (at most [`MAX_SIGNAL_SAMPLES`] samples), its envelope
//!    ([`EnvelopeTracker`]) and at most [`MAX_PLOT_POINTS`] rows of a few plotted series.
//! 5. Post-processes the signal ([`analyse_signal`]): Hann-windowed spectrum and dominant
//!    frequency, growth rate fitted to the envelope, limit-cycle detection over the last half of
//!    the record, rod-load amplitude, and the first time the contact would become tensile
//!    somewhere on the annulus (`Model::min_contact_compression < 0`, checked after every step,
//!    "rim separation").
//!
//! Units: time s, frequency Hz, growth rate 1/s, the signal in its own unit (F_rod in lb).
//!
//! # Step-size warning
//! RK4 is stable for `dt·|λ| ≲ 2.8` and accurate for a small fraction of that. A warning is issued
//! when `dt > DT_WARN_FRACTION · 2π/ρ` ([`DT_WARN_FRACTION`] = 1/20): the step is longer than
//! 1/20 of the period of the highest natural frequency ρ/2π of the linearized system.
//!
//! # Non-finite states
//! When the state blows up (RK4 with a too-long step, or a diverging model), the integration
//! stops at the first non-finite state component; every row written so far stays valid, the
//! summary describes the record up to the last finite state and says where it stopped
//! ([`SimSummary::stopped`]); the command then exits with status 1.

use std::io::Write;
use std::ops::ControlFlow;

use rayon::prelude::*;
use serde_json::{json, Value};
use squeal_runtime::eigen::{eigenvector, C64, VECTOR_TOL};
use squeal_runtime::integrate::{dopri5, rk4, DopriOptions, IntegrateError, Rk4Options};
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::modal::{Analyzer, Shapes};
use squeal_runtime::signal::{
    detect_limit_cycle, dominant_frequency, fit_growth_rate, spectrum, EnvelopeTracker,
    LimitCycleOptions,
};
use squeal_runtime::{DofKind, Model, ParamSet, Regime};

use crate::error::CliError;
use crate::output::{format_number, Stamp};
use crate::plot::Series;
use crate::progress::Progress;
use crate::report::{EnsembleMember, LimitCycleInfo, SimSummary, Simulation, SpectrumData};
use crate::spec::RangeSpec;

/// Largest number of time-history rows written when `--every` is not given: the decimation
/// `every = ⌈steps / MAX_AUTO_ROWS⌉`.
pub const MAX_AUTO_ROWS: u64 = 20_000;
/// Largest number of points per plotted series kept in memory.
pub const MAX_PLOT_POINTS: u64 = 20_000;
/// Warn when `dt` exceeds this fraction of the period `2π/ρ` of the highest natural frequency.
pub const DT_WARN_FRACTION: f64 = 1.0 / 20.0;
/// Samples of the analysed signal per period of the highest natural frequency ρ/2π (so its
/// Nyquist frequency is 10·ρ/2π and the envelope of every mode is resolved).
pub const SAMPLES_PER_PERIOD: f64 = 20.0;
/// Largest number of analysed-signal samples kept (16 MiB); longer runs sample more coarsely.
pub const MAX_SIGNAL_SAMPLES: u64 = 1 << 21;
/// The automatic growth-fit window ([`auto_fit_window`]) skips this fraction of the time
/// before its end (transients of the other modes).
pub const TRANSIENT_FRACTION: f64 = 0.2;
/// The growth fit of a growing record stops where the envelope first reaches this fraction of
/// its maximum (the small-amplitude, linear part of the growth).
pub const GROWTH_FIT_CEILING: f64 = 0.1;
/// A second warning is issued when `dt·ρ_NL` exceeds this, ρ_NL the spectral radius of the
/// Jacobian of the *regularized* equations (Regime::Nonlinear) at the initial state: the
/// tanh(v/eps) Coulomb terms are stiff dampers (slope μ·|F|/eps) that the linearization with
/// C_eq = 0 does not see. RK4's stability interval on the negative real axis ends at ≈ 2.785.
pub const RK4_STIFF_LIMIT: f64 = 2.5;
/// Mode amplitude used when no start is given (largest displacement component, in or rad).
pub const DEFAULT_MODE_AMPLITUDE: f64 = 1e-6;

/// Integration method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Fixed-step classical RK4 with step `dt` (the paper's method).
    Rk4,
    /// Adaptive Dormand–Prince 5(4) with relative / absolute tolerances; the time history is
    /// sampled every `dt` by cubic Hermite interpolation between accepted steps.
    Dopri { rtol: f64, atol: f64 },
}

impl Method {
    /// `"rk4"` or `"dopri"`.
    pub fn name(&self) -> &'static str {
        match self {
            Method::Rk4 => "rk4",
            Method::Dopri { .. } => "dopri",
        }
    }
}

/// Initial state of a run.
#[derive(Debug, Clone, PartialEq)]
pub enum Start {
    /// Operating point plus `size` added to one state component: a DOF (`theta_s`, in its unit),
    /// a rate (`theta_s_dot`, unit/s) or a first-order state (`omega_w`).
    Perturb { name: String, size: f64 },
    /// Operating point plus the most unstable mode (largest Re λ of the linearization), real
    /// part of its eigenvector scaled so that its largest displacement component is `amplitude`
    /// (in or rad) — rates and first-order states follow from the eigenvector.
    ModeAmplitude(f64),
    /// Explicit state components (name → value, names as for `Perturb`); components not given
    /// are taken from the operating point (or the model's nominal state if none is found).
    /// `origin` names the source for messages (e.g. the file).
    FromState {
        origin: String,
        values: Vec<(String, f64)>,
    },
}

/// Everything `simulate` needs besides the model and parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct SimRequest {
    /// Duration (s), > 0.
    pub t_end: f64,
    /// RK4 step; output interval of DOPRI (s), > 0.
    pub dt: f64,
    pub method: Method,
    pub start: Start,
    /// Time-history columns (state names, `<dof>_dot` rates, `<dof>_ddot` accelerations,
    /// `<state>_dot` first-order rates, model outputs); `None` = [`default_columns`].
    pub outputs: Option<Vec<String>>,
    /// Write every `every`-th step; `None` = automatic (≤ [`MAX_AUTO_ROWS`] rows).
    pub every: Option<u64>,
    /// Growth-fit window (s); `None` = automatic (see [`analyse_signal`]).
    pub fit_window: Option<(f64, f64)>,
    /// Run an ensemble over this parameter range instead of one time history.
    pub ensemble: Option<RangeSpec>,
}

impl SimRequest {
    /// A request with default start ([`DEFAULT_MODE_AMPLITUDE`]), RK4 and automatic settings.
    pub fn new(t_end: f64, dt: f64) -> SimRequest {
        SimRequest {
            t_end,
            dt,
            method: Method::Rk4,
            start: Start::ModeAmplitude(DEFAULT_MODE_AMPLITUDE),
            outputs: None,
            every: None,
            fit_window: None,
            ensemble: None,
        }
    }
}

/// Receiver of the time-history rows while the integration runs.
pub trait RowSink {
    /// Called once before the first row with the column names and units (without `t`).
    fn begin(&mut self, columns: &[(String, String)]) -> Result<(), CliError>;
    /// One row: time (s) and one value per column.
    fn row(&mut self, t: f64, values: &[f64]) -> Result<(), CliError>;
    /// Called once after the last row (flush).
    fn finish(&mut self) -> Result<(), CliError>;
    /// A warning about the run, issued before the integration starts (e.g. a time step too
    /// long for the highest natural frequency). Ignored by default.
    fn warn(&mut self, _message: &str) {}
}

/// A sink that discards the rows (ensembles, tests).
#[derive(Debug, Default, Clone, Copy)]
pub struct NullSink;

impl RowSink for NullSink {
    fn begin(&mut self, _: &[(String, String)]) -> Result<(), CliError> {
        Ok(())
    }
    fn row(&mut self, _: f64, _: &[f64]) -> Result<(), CliError> {
        Ok(())
    }
    fn finish(&mut self) -> Result<(), CliError> {
        Ok(())
    }
}

/// Streams rows as CSV (stamp comment lines, header `t,<columns>`, one line per row) to a
/// writer, in the format of [`crate::output::CsvTable`]. `what` names the file in messages.
pub struct CsvSink<W: Write> {
    w: W,
    stamp: Stamp,
    what: String,
    line: String,
    /// Print warnings to stderr as `warning: …` when they arrive.
    pub echo_warnings: bool,
}

impl<W: Write> CsvSink<W> {
    pub fn new(w: W, stamp: Stamp, what: impl Into<String>) -> Self {
        CsvSink {
            w,
            stamp,
            what: what.into(),
            line: String::new(),
            echo_warnings: false,
        }
    }
    fn err(&self, e: std::io::Error) -> CliError {
        CliError::output(format!("cannot write `{}`: {e}", self.what))
    }
}

impl<W: Write> RowSink for CsvSink<W> {
    fn begin(&mut self, columns: &[(String, String)]) -> Result<(), CliError> {
        let mut head = self.stamp.csv_comment_lines();
        head.push('t');
        for (name, _) in columns {
            head.push(',');
            head.push_str(name);
        }
        head.push('\n');
        self.w.write_all(head.as_bytes()).map_err(|e| self.err(e))
    }
    fn row(&mut self, t: f64, values: &[f64]) -> Result<(), CliError> {
        self.line.clear();
        self.line.push_str(&format_number(t));
        for v in values {
            self.line.push(',');
            self.line.push_str(&format_number(*v));
        }
        self.line.push('\n');
        let r = self.w.write_all(self.line.as_bytes());
        r.map_err(|e| self.err(e))
    }
    fn finish(&mut self) -> Result<(), CliError> {
        self.w.flush().map_err(|e| self.err(e))
    }
    fn warn(&mut self, message: &str) {
        if self.echo_warnings {
            eprintln!("warning: {message}");
        }
    }
}

/// Names of the state components in state order: DOFs, `<dof>_dot` rates, first-order states.
pub fn state_names<M: Model>() -> Vec<String> {
    let d = M::dofs();
    let n2 = M::N2;
    (0..M::N_STATE)
        .map(|i| {
            if i < n2 {
                d[i].name.to_string()
            } else if i < 2 * n2 {
                format!("{}_dot", d[i - n2].name)
            } else {
                d[i - n2].name.to_string()
            }
        })
        .collect()
}

fn state_units<M: Model>() -> Vec<String> {
    let d = M::dofs();
    let n2 = M::N2;
    (0..M::N_STATE)
        .map(|i| {
            if i < n2 {
                d[i].unit.to_string()
            } else if i < 2 * n2 {
                format!("{}/s", d[i - n2].unit)
            } else {
                d[i - n2].unit.to_string()
            }
        })
        .collect()
}

/// One column of the time history.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Col {
    /// State component i.
    State(usize),
    /// Model output j.
    Output(usize),
    /// Derivative of state component i (acceleration of a DOF, rate of a first-order state).
    Deriv(usize),
}

/// Quantities written when `--output` is not given: every DOF and first-order state, then
/// those of F_rod, F_n, T, M_b, F_drag, S the model has (all outputs if it has none of them).
pub fn default_columns<M: Model>() -> Vec<String> {
    let mut v: Vec<String> = M::dofs().iter().map(|d| d.name.to_string()).collect();
    let outs: Vec<&str> = M::output_info().iter().map(|o| o.name).collect();
    let wanted: Vec<&str> = ["F_rod", "F_n", "T", "M_b", "F_drag", "S"]
        .into_iter()
        .filter(|n| outs.contains(n))
        .collect();
    if wanted.is_empty() {
        v.extend(outs.iter().map(|s| s.to_string()));
    } else {
        v.extend(wanted.iter().map(|s| s.to_string()));
    }
    v
}

/// Every name `--output` accepts, for messages.
pub fn valid_columns<M: Model>() -> Vec<String> {
    let mut v = state_names::<M>();
    let d = M::dofs();
    for (i, dof) in d.iter().enumerate() {
        if dof.kind == DofKind::FirstOrder {
            v.push(format!("{}_dot", dof.name));
        } else if i < M::N2 {
            v.push(format!("{}_ddot", dof.name));
        }
    }
    v.extend(M::output_info().iter().map(|o| o.name.to_string()));
    v
}

fn parse_columns<M: Model>(names: &[String]) -> Result<Vec<(Col, String, String)>, CliError> {
    let sn = state_names::<M>();
    let su = state_units::<M>();
    let n2 = M::N2;
    let mut out = Vec::new();
    for name in names {
        let col = if let Some(i) = sn.iter().position(|s| s == name) {
            (Col::State(i), su[i].clone())
        } else if let Some(j) = M::output_info().iter().position(|o| o.name == name) {
            (Col::Output(j), M::output_info()[j].unit.to_string())
        } else if let Some(i) = name
            .strip_suffix("_ddot")
            .and_then(|b| M::dofs()[..n2].iter().position(|d| d.name == b))
        {
            (Col::Deriv(n2 + i), format!("{}/s^2", M::dofs()[i].unit))
        } else if let Some(k) = name
            .strip_suffix("_dot")
            .and_then(|b| M::dofs()[n2..].iter().position(|d| d.name == b))
        {
            (
                Col::Deriv(2 * n2 + k),
                format!("{}/s", M::dofs()[n2 + k].unit),
            )
        } else {
            return Err(CliError::input(format!(
                "--output `{name}`: model `{}` has no such quantity{} (valid: {})",
                M::NAME,
                crate::params::suggestion(
                    name,
                    &valid_columns::<M>()
                        .iter()
                        .map(String::as_str)
                        .collect::<Vec<_>>()
                ),
                valid_columns::<M>().join(", ")
            )));
        };
        if out.iter().any(|(c, _, _)| *c == col.0) {
            continue;
        }
        out.push((col.0, name.clone(), col.1));
    }
    if out.is_empty() {
        return Err(CliError::usage("--output: no quantity given"));
    }
    Ok(out)
}

/// The operating point and its linearization that a run starts from.
#[derive(Debug, Clone)]
pub struct Linearization {
    /// Full state of the primary operating point.
    pub state: Vec<f64>,
    /// Most unstable eigenvalue λ (largest real part; the conjugate with im ≥ 0), 1/s.
    pub lambda: C64,
    /// Spectral radius ρ = max |λ| (1/s).
    pub rho: f64,
    /// Whether some mode is unstable.
    pub unstable: bool,
    /// Row-major state matrix A (Eq. 39).
    pub a: Vec<f64>,
}

/// Primary operating point (Eq. 35) as every other command finds it
/// ([`crate::stability::Engine::primary`]: multi-start Newton with deflation over the physical
/// range, then the primary selection of ERRATA.md — compressive contact, smallest tilt,
/// smallest slip). Returns its full state.
pub fn primary_operating_point<M: Model>(p: &M::Params) -> Result<Vec<f64>, CliError> {
    let mut engine = crate::stability::Engine::<M>::new(p.clone())?;
    let (point, _) = engine.primary(None)?;
    Ok(point.state)
}

/// Linearize at `state` (Eq. 39, Regime::Linearized) and find the most unstable mode.
pub fn linearize<M: Model>(p: &M::Params, state: &[f64]) -> Result<Linearization, CliError> {
    let mut ws =
        Workspace::<M>::new(p.clone()).map_err(|e| CliError::input(format!("{}: {e}", M::NAME)))?;
    let mut an = Analyzer::<M>::new();
    let ma = an
        .analyze_state(&mut ws, state, Shapes::None)
        .map_err(|e| CliError::analysis(format!("{}: linearization: {e}", M::NAME)))?;
    let m = ma
        .most_unstable()
        .ok_or_else(|| CliError::analysis(format!("{}: model has no states", M::NAME)))?;
    Ok(Linearization {
        state: state.to_vec(),
        lambda: C64::new(m.re, m.im),
        rho: ma.spectral_radius,
        unstable: ma.is_unstable(),
        a: an.state_matrix().to_vec(),
    })
}

/// Spectral radius (1/s) of the Jacobian of the regularized equations (Regime::Nonlinear) at
/// `state`, or `None` if it cannot be computed.
pub fn nonlinear_spectral_radius<M: Model>(p: &M::Params, state: &[f64]) -> Option<f64> {
    let n = M::N_STATE;
    let mut ws = Workspace::<M>::new(p.clone()).ok()?;
    let mut a = vec![0.0; n * n];
    ws.jacobian(Regime::Nonlinear, state, &mut a).ok()?;
    let ev = squeal_runtime::eigen::eigenvalues(&a, n).ok()?;
    Some(ev.iter().map(|z| z.norm()).fold(0.0, f64::max))
}

/// Perturbation along the mode of eigenvalue `lambda` of the state matrix `a`: the real part of
/// the eigenvector rotated so its largest displacement component is real and positive, scaled
/// so that component equals `amplitude`. Length N_STATE.
pub fn mode_perturbation<M: Model>(
    a: &[f64],
    lambda: C64,
    amplitude: f64,
) -> Result<Vec<f64>, CliError> {
    let n = M::N_STATE;
    let (v, _) = eigenvector(a, n, lambda, VECTOR_TOL)
        .map_err(|e| CliError::analysis(format!("{}: mode shape: {e}", M::NAME)))?;
    let n2 = M::N2;
    // Largest displacement component (second-order DOFs; first-order states if there are none).
    let range = if n2 > 0 { 0..n2 } else { 0..n };
    let (imax, vmax) = range
        .map(|i| (i, v[i]))
        .max_by(|x, y| x.1.norm().total_cmp(&y.1.norm()))
        .ok_or_else(|| CliError::analysis("empty mode shape"))?;
    if vmax.norm() <= 0.0 || !vmax.norm().is_finite() {
        return Err(CliError::analysis(format!(
            "{}: the mode has no displacement component",
            M::NAME
        )));
    }
    let rot = vmax.conj() / vmax.norm();
    let scale = amplitude / vmax.norm();
    let mut d: Vec<f64> = v.iter().map(|c| (c * rot).re * scale).collect();
    d[imax] = amplitude;
    Ok(d)
}

fn unknown_state(origin: &str, name: &str, names: &[String]) -> CliError {
    CliError::input(format!(
        "{origin}: no state component `{name}`{} (valid: {})",
        crate::params::suggestion(name, &names.iter().map(String::as_str).collect::<Vec<_>>()),
        names.join(", ")
    ))
}

/// Index of state component `name`, or an input error listing the valid names.
pub fn state_index<M: Model>(origin: &str, name: &str) -> Result<usize, CliError> {
    let names = state_names::<M>();
    names
        .iter()
        .position(|n| n == name)
        .ok_or_else(|| unknown_state(origin, name, &names))
}

/// Check a request's settings (time, tolerances, every, fit window).
pub fn check_request(req: &SimRequest) -> Result<(), CliError> {
    crate::commands::check_time_args(req.t_end, req.dt)?;
    if let Method::Dopri { rtol, atol } = req.method {
        for (flag, v) in [("--rtol", rtol), ("--atol", atol)] {
            if !(v.is_finite() && v > 0.0) {
                return Err(CliError::usage(format!(
                    "{flag} `{v}`: expected a tolerance > 0"
                )));
            }
        }
    }
    if req.every == Some(0) {
        return Err(CliError::usage("--every `0`: expected a step count ≥ 1"));
    }
    match &req.start {
        Start::Perturb { name, size } if !size.is_finite() => {
            return Err(CliError::usage(format!(
                "--perturb `{name}={size}`: the size must be finite"
            )))
        }
        Start::ModeAmplitude(a) if !(a.is_finite() && *a > 0.0) => {
            return Err(CliError::usage(format!(
                "--mode-amplitude `{a}`: expected an amplitude > 0 (in or rad)"
            )))
        }
        _ => {}
    }
    if let Some((a, b)) = req.fit_window {
        if !(a.is_finite() && b.is_finite() && a >= 0.0 && b > a) {
            return Err(CliError::usage(format!(
                "--fit-window `{a}:{b}`: expected 0 ≤ T0 < T1 (s)"
            )));
        }
    }
    Ok(())
}

/// Initial state of the run and the linearization (if an operating point was found).
fn initial_state<M: Model>(
    p: &M::Params,
    start: &Start,
    warnings: &mut Vec<String>,
) -> Result<(Vec<f64>, Option<Linearization>), CliError> {
    let lin = match primary_operating_point::<M>(p) {
        Ok(s) => Some(linearize::<M>(p, &s)?),
        Err(e) => match start {
            Start::FromState { .. } => {
                warnings.push(format!(
                    "{}; no linearization (no dt check, envelope about the signal's centre)",
                    e.message
                ));
                None
            }
            _ => return Err(e),
        },
    };
    let mut s = match &lin {
        Some(l) => l.state.clone(),
        None => {
            let mut s = vec![0.0; M::N_STATE];
            M::initial_state(p, &mut s);
            s
        }
    };
    match start {
        Start::Perturb { name, size } => {
            let i = state_index::<M>(&format!("--perturb `{name}={size}`"), name)?;
            s[i] += size;
        }
        Start::ModeAmplitude(a) => {
            let l = lin.as_ref().expect("linearization exists for this start");
            let d = mode_perturbation::<M>(&l.a, l.lambda, *a)?;
            for (x, dx) in s.iter_mut().zip(&d) {
                *x += dx;
            }
        }
        Start::FromState { origin, values } => {
            for (name, v) in values {
                let i = state_index::<M>(origin, name)?;
                if !v.is_finite() {
                    return Err(CliError::input(format!(
                        "{origin}: `{name}` = {v} is not finite"
                    )));
                }
                s[i] = *v;
            }
        }
    }
    Ok((s, lin))
}

/// Cadences (in steps) of the CSV rows, the analysed signal and the plotted points.
#[derive(Debug, Clone, Copy)]
struct Cadence {
    steps: u64,
    every: u64,
    signal: u64,
    plot: u64,
}

fn cadence(req: &SimRequest, rho: Option<f64>) -> Cadence {
    let steps = (req.t_end / req.dt * (1.0 - 1e-12)).ceil().max(1.0) as u64;
    let every = req
        .every
        .unwrap_or_else(|| steps.div_ceil(MAX_AUTO_ROWS))
        .max(1);
    let mut signal = match rho {
        Some(r) if r > 0.0 => {
            let target = 2.0 * std::f64::consts::PI / r / SAMPLES_PER_PERIOD;
            ((target / req.dt).floor() as u64).max(1)
        }
        _ => 1,
    };
    signal = signal.max(steps.div_ceil(MAX_SIGNAL_SAMPLES));
    let plot = every.max(steps.div_ceil(MAX_PLOT_POINTS));
    Cadence {
        steps,
        every,
        signal,
        plot,
    }
}

/// Index of the analysed signal: `F_rod` if the model has it, else the first state component.
fn signal_source<M: Model>() -> (Col, String, String) {
    match M::output_info().iter().position(|o| o.name == "F_rod") {
        Some(j) => (
            Col::Output(j),
            "F_rod".into(),
            M::output_info()[j].unit.into(),
        ),
        None => (
            Col::State(0),
            state_names::<M>()[0].clone(),
            state_units::<M>()[0].clone(),
        ),
    }
}

struct Recorder<'a, M: Model> {
    params: M::Params,
    ws: Option<Workspace<M>>,
    cols: Vec<Col>,
    outs: Vec<f64>,
    deriv: Vec<f64>,
    row: Vec<f64>,
    need_outputs: bool,
    need_deriv: bool,
    sink: &'a mut dyn RowSink,
    cad: Cadence,
    sig: Col,
    signal: Vec<f64>,
    tracker: Option<EnvelopeTracker>,
    keep_plot: bool,
    plot_cols: Vec<usize>,
    plot_t: Vec<f64>,
    plot_vals: Vec<Vec<f64>>,
    rim: Option<f64>,
    rows: u64,
    error: Option<CliError>,
    progress: &'a Progress,
    reported: u64,
    last_t: f64,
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
    /// shortened last RK4 step). `last` marks the final sample.
    fn sample(&mut self, k: u64, t: f64, s: &[f64], uniform: bool, last: bool) -> ControlFlow<()> {
        if let Some(c) = M::min_contact_compression(&self.params, s) {
            if c < 0.0 && self.rim.is_none() {
                self.rim = Some(t);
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
        if self.need_deriv && (want_row || want_plot) {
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
        if k >= self.reported + 4096 || last {
            self.progress.inc(k - self.reported);
            self.reported = k;
        }
        ControlFlow::Continue(())
    }
}

/// Settings of the signal post-processing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SignalSettings {
    /// Sample interval of the analysed signal (s).
    pub dt: f64,
    /// Equilibrium value of the signal (operating point), if known: the envelope is measured
    /// about it. `None`: about the record's centre line.
    pub level: Option<f64>,
    /// Explicit growth-fit window (s from the start), or automatic.
    pub fit_window: Option<(f64, f64)>,
}

/// Post-processing of the analysed signal `x` (samples `dt` apart, from t = 0):
///
/// * spectrum (Hann window, [`spectrum`]) of the whole record, dominant frequency (interpolated
///   peak, [`dominant_frequency`]) between two bins and the Nyquist frequency;
/// * envelope `|x − level|` (one peak per half period; about the record's centre line when
///   the motion does not cross `level` often enough), growth rate σ (1/s) by a least-squares
///   fit of `ln A = ln A0 + σ t` over `set.fit_window` or [`auto_fit_window`];
/// * limit cycle over the last half of the record ([`detect_limit_cycle`], 1 % tolerance,
///   ≥ 5 cycles): amplitude, frequency, mean;
/// * rod-load amplitude: half the peak-to-peak range over the final
///   max(10 % of the record, two periods of the dominant frequency).
///
/// `envelope`: precomputed envelope points (from an [`EnvelopeTracker`] during the run), or
/// `None` to compute them here. Returns the summary fields and the spectrum (full band).
pub fn analyse_signal(
    x: &[f64],
    set: &SignalSettings,
    envelope: Option<Vec<(f64, f64)>>,
) -> (SimSummary, SpectrumData) {
    let mut sum = SimSummary::empty();
    let mut spec = SpectrumData::default();
    let n = x.len();
    if n < 8 {
        sum.notes
            .push(format!("only {n} signal samples: no post-processing"));
        return (sum, spec);
    }
    let t_rec = (n - 1) as f64 * set.dt;
    match spectrum(x, set.dt) {
        Ok(s) => {
            let bw = s.bin_width_hz();
            let fmax = s.freq_hz.last().copied().unwrap_or(0.0);
            match dominant_frequency(&s, 2.0 * bw, fmax) {
                Ok(pk) => {
                    sum.dominant_freq_hz = pk.0;
                }
                Err(e) => sum.notes.push(format!("dominant frequency: {e}")),
            }
            spec.freq_hz = s.freq_hz;
            spec.amplitude = s.amplitude;
        }
        Err(e) => sum.notes.push(format!("spectrum: {e}")),
    }
    let mut env = match (envelope, set.level) {
        (Some(e), _) => e,
        (None, Some(l)) => squeal_runtime::signal::envelope_about(x, set.dt, l).unwrap_or_default(),
        (None, None) => Vec::new(),
    };
    if env.len() < 2 * squeal_runtime::signal::MIN_FIT_POINTS {
        // The motion does not cross the operating-point value (e.g. Coulomb friction holds the
        // system at a shifted position): measure the envelope about the record's centre line.
        if let Ok(e) = squeal_runtime::signal::envelope(x, set.dt) {
            if e.len() > env.len() {
                env = e;
                sum.notes
                    .push("envelope measured about the record's centre line".to_string());
            }
        }
    }
    let lc = detect_limit_cycle(x, set.dt, &LimitCycleOptions::default());
    match lc {
        Ok(Some(c)) => {
            sum.limit_cycle = Some(LimitCycleInfo {
                amplitude: c.amplitude,
                freq_hz: c.freq_hz,
                mean: c.mean,
                t_settled: c.t_settled,
            })
        }
        Ok(None) => {}
        Err(e) => sum.notes.push(format!("limit cycle: {e}")),
    }
    let (ta, tb) = match set.fit_window {
        Some(w) => w,
        None => auto_fit_window(&env, t_rec),
    };
    sum.growth_fit_window = Some((ta, tb));
    match fit_growth_rate(&env, ta, tb) {
        Ok(f) => {
            sum.growth_rate = f.rate_per_s;
            sum.growth_r_squared = f.r_squared;
        }
        Err(e) => sum.notes.push(format!("growth rate: {e}")),
    }
    let period = if sum.dominant_freq_hz.is_finite() && sum.dominant_freq_hz > 0.0 {
        1.0 / sum.dominant_freq_hz
    } else {
        0.0
    };
    let tail = ((0.1 * n as f64) as usize)
        .max((2.0 * period / set.dt).ceil() as usize)
        .min((0.25 * n as f64) as usize)
        .clamp(2, n);
    let (lo, hi) = x[n - tail..]
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    sum.rod_load_amplitude = 0.5 * (hi - lo);
    (sum, spec)
}

/// Automatic growth-fit window (s) over the envelope points `env` of a record of length
/// `t_rec` (s). A *growing* record (mean of the last three envelope points more than twice the
/// mean of the first three) is fitted from `TRANSIENT_FRACTION · t_b` to `t_b`, the first time
/// the envelope reaches [`GROWTH_FIT_CEILING`] of its maximum (if at least eight points lie
/// before it; else `t_b = t_rec`): the small-amplitude growth, before saturation. Otherwise the
/// window is `TRANSIENT_FRACTION · t_e .. t_e`, `t_e` the time of the last envelope point (the
/// oscillation may stop before the record ends, e.g. when Coulomb friction makes it stick).
pub fn auto_fit_window(env: &[(f64, f64)], t_rec: f64) -> (f64, f64) {
    let t_e = env.last().map_or(t_rec, |p| p.0);
    let whole = (TRANSIENT_FRACTION * t_e, t_e);
    if env.len() < 6 {
        return whole;
    }
    let head = env[..3].iter().map(|p| p.1).sum::<f64>() / 3.0;
    let tail = env[env.len() - 3..].iter().map(|p| p.1).sum::<f64>() / 3.0;
    if tail <= 2.0 * head {
        return whole;
    }
    let amax = env.iter().map(|p| p.1).fold(0.0, f64::max);
    match env.iter().position(|p| p.1 >= GROWTH_FIT_CEILING * amax) {
        Some(k) if k >= 8 => (TRANSIENT_FRACTION * env[k].0, env[k].0),
        _ => whole,
    }
}

/// Run one simulation of model `M` with parameters `p`; stream rows into `sink`. With
/// `keep_plot`, keep the plotted series (≤ [`MAX_PLOT_POINTS`] points each).
pub fn simulate_one<M: Model>(
    p: &M::Params,
    req: &SimRequest,
    sink: &mut dyn RowSink,
    progress: &Progress,
    keep_plot: bool,
) -> Result<Simulation, CliError> {
    check_request(req)?;
    let mut warnings = Vec::new();
    let (mut state, lin) = initial_state::<M>(p, &req.start, &mut warnings)?;
    let s0 = state.clone();
    let names = req.outputs.clone().unwrap_or_else(default_columns::<M>);
    let cols = parse_columns::<M>(&names)?;
    if let (Some(l), Method::Rk4) = (&lin, req.method) {
        let period = 2.0 * std::f64::consts::PI / l.rho;
        if req.dt > DT_WARN_FRACTION * period {
            warnings.push(format!(
                "--dt {} s is more than 1/{} of the period {:.3e} s of the highest natural \
                 frequency ({:.1} Hz, |λ|max = {:.4e} 1/s) of the linearized system; RK4 is \
                 inaccurate there and unstable for dt·|λ| above ≈ 2.8 — use --dt ≤ {:.2e}",
                req.dt,
                (1.0 / DT_WARN_FRACTION).round(),
                period,
                l.rho / (2.0 * std::f64::consts::PI),
                l.rho,
                DT_WARN_FRACTION * period
            ));
        }
    }
    if req.method == Method::Rk4 {
        if let Some(rho) = nonlinear_spectral_radius::<M>(p, &state) {
            if req.dt * rho > RK4_STIFF_LIMIT {
                warnings.push(format!(
                    "--dt {} s: dt·|λ|max = {:.2} for the Jacobian of the regularized (nonlinear) \
                     equations at the initial state (|λ|max = {:.4e} 1/s, stiff Coulomb \
                     terms tanh(v/eps)); RK4 is stable only up to ≈ 2.8 — use --dt ≤ {:.2e}, a \
                     larger v_eps/w_eps, or --method dopri",
                    req.dt,
                    req.dt * rho,
                    rho,
                    RK4_STIFF_LIMIT / rho
                ));
            }
        }
    }
    let cad = cadence(req, lin.as_ref().map(|l| l.rho));
    let (sig, sig_name, sig_unit) = signal_source::<M>();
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
    let need_deriv = cols.iter().any(|c| matches!(c.0, Col::Deriv(_)));
    let need_outputs =
        matches!(sig, Col::Output(_)) || cols.iter().any(|c| matches!(c.0, Col::Output(_)));
    let columns: Vec<(String, String)> = cols
        .iter()
        .map(|(_, n, u)| (n.clone(), u.clone()))
        .collect();
    // Plot: the analysed signal first, then up to five more columns (outputs before DOFs).
    let mut plot_cols: Vec<usize> = Vec::new();
    if let Some(i) = cols.iter().position(|c| c.0 == sig) {
        plot_cols.push(i);
    }
    for pass in 0..2 {
        for (i, c) in cols.iter().enumerate() {
            let is_out = matches!(c.0, Col::Output(_));
            if (pass == 0) == is_out && !plot_cols.contains(&i) && plot_cols.len() < 6 {
                plot_cols.push(i);
            }
        }
    }
    for w in &warnings {
        sink.warn(w);
    }
    sink.begin(&columns)?;
    let ws_rhs = if need_deriv {
        Some(Workspace::<M>::new(p.clone()).map_err(|e| CliError::input(e.to_string()))?)
    } else {
        None
    };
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
        rows: 0,
        error: None,
        progress,
        reported: 0,
        last_t: 0.0,
    };
    let mut ws =
        Workspace::<M>::new(p.clone()).map_err(|e| CliError::input(format!("{}: {e}", M::NAME)))?;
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
            let mut ws2 = Workspace::<M>::new(p.clone())
                .map_err(|e| CliError::input(format!("{}: {e}", M::NAME)))?;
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
    let (steps, stopped) = match result {
        Ok((steps, _)) => (steps, None),
        Err(e @ IntegrateError::NonFinite { step, .. }) => (
            step,
            Some(format!(
                "integration stopped: {e}; the record ends at the last finite state"
            )),
        ),
        Err(e) => return Err(CliError::analysis(format!("{}: {e}", M::NAME))),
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
    let sn = state_names::<M>();
    Ok(Simulation {
        columns,
        t: rec.plot_t,
        series,
        spectrum: spec,
        summary,
        warnings,
        method: req.method.name().to_string(),
        start: start_json(&req.start),
        initial_state: sn.into_iter().zip(s0).collect(),
        ensemble: Vec::new(),
    })
}

fn start_json(s: &Start) -> Value {
    match s {
        Start::Perturb { name, size } => json!({"perturb": {"name": name, "size": size}}),
        Start::ModeAmplitude(a) => json!({"mode_amplitude": a}),
        Start::FromState { origin, .. } => json!({"from_state": origin}),
    }
}

/// Run the request: one time history into `sink`, or the ensemble when `req.ensemble` is set
/// (then `sink` is unused and [`Simulation::ensemble`] holds one member per value).
pub fn run<M: Model>(
    p: &M::Params,
    req: &SimRequest,
    sink: &mut dyn RowSink,
    progress: &Progress,
) -> Result<Simulation, CliError> {
    match &req.ensemble {
        None => simulate_one::<M>(p, req, sink, progress, true),
        Some(r) => {
            check_request(req)?;
            let members = ensemble::<M>(p, req, r, progress)?;
            Ok(Simulation {
                method: req.method.name().to_string(),
                start: start_json(&req.start),
                ensemble: members,
                ..Simulation::default()
            })
        }
    }
}

/// Ensemble: one run per value of `range` (parameter set to the value, validated), in parallel
/// on the rayon pool, no time histories. A failed member (no operating point, invalid
/// parameters, blow-up) is reported in its `error` field, not as a failure of the ensemble.
pub fn ensemble<M: Model>(
    p: &M::Params,
    req: &SimRequest,
    range: &RangeSpec,
    progress: &Progress,
) -> Result<Vec<EnsembleMember>, CliError> {
    if squeal_runtime::params::set_value(&mut p.clone(), &range.name, 0.0) == 0 {
        let names: Vec<&str> = M::Params::info().iter().map(|i| i.name).collect();
        return Err(CliError::input(format!(
            "--ensemble `{range}`: the model has no parameter `{}`{}",
            range.name,
            crate::params::suggestion(&range.name, &names)
        )));
    }
    let mut one = req.clone();
    one.ensemble = None;
    let hidden = Progress::hidden();
    let members = range
        .values()
        .into_par_iter()
        .map(|v| {
            let mut q = p.clone();
            squeal_runtime::params::set_value(&mut q, &range.name, v);
            let r = crate::params::validate(&q)
                .and_then(|_| simulate_one::<M>(&q, &one, &mut NullSink, &hidden, false));
            progress.inc(1);
            match r {
                Ok(sim) => EnsembleMember {
                    value: v,
                    error: sim.summary.stopped.clone(),
                    summary: Some(sim.summary),
                },
                Err(e) => EnsembleMember {
                    value: v,
                    summary: None,
                    error: Some(e.message),
                },
            }
        })
        .collect();
    Ok(members)
}

/// Data of the ensemble figure: rod-load and limit-cycle amplitude (top) and the envelope
/// growth rate next to the linearized Re λ (bottom) against the ensemble parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct EnsemblePlot {
    pub title: String,
    /// Label of the parameter axis, e.g. `P_net (psi)`.
    pub x_label: String,
    pub x: Vec<f64>,
    /// Rod-load amplitude at the end of each run (lb); NaN where undefined.
    pub rod_load_amplitude: Vec<f64>,
    /// Limit-cycle amplitude (lb); NaN where there is none.
    pub limit_cycle_amplitude: Vec<f64>,
    /// Envelope growth rate (1/s).
    pub growth_rate: Vec<f64>,
    /// Re λ of the most unstable eigenvalue (1/s).
    pub linear_growth_rate: Vec<f64>,
}

impl EnsemblePlot {
    pub fn from_members(title: &str, x_label: String, m: &[EnsembleMember]) -> EnsemblePlot {
        let get = |f: &dyn Fn(&SimSummary) -> f64| -> Vec<f64> {
            m.iter()
                .map(|e| e.summary.as_ref().map_or(f64::NAN, f))
                .collect()
        };
        EnsemblePlot {
            title: title.to_string(),
            x_label,
            x: m.iter().map(|e| e.value).collect(),
            rod_load_amplitude: get(&|s| s.rod_load_amplitude),
            limit_cycle_amplitude: get(&|s| s.limit_cycle.map_or(f64::NAN, |c| c.amplitude)),
            growth_rate: get(&|s| s.growth_rate),
            linear_growth_rate: get(&|s| s.linear_growth_rate),
        }
    }
}

static FONT: &[u8] = include_bytes!("../assets/DejaVuSans.ttf");
const FAMILY: &str = "squeal-ensemble-sans";

fn ensure_font() -> Result<(), String> {
    static REGISTERED: std::sync::OnceLock<Result<(), String>> = std::sync::OnceLock::new();
    REGISTERED
        .get_or_init(|| {
            plotters::style::register_font(FAMILY, plotters::style::FontStyle::Normal, FONT)
                .map_err(|_| "embedded font DejaVuSans.ttf is invalid".to_string())
        })
        .clone()
}

/// Ensemble figure (PNG or SVG by extension), 1100 × 800 px, two panels.
pub fn plot_ensemble(
    path: &std::path::Path,
    d: &EnsemblePlot,
) -> Result<(), crate::plot::PlotError> {
    use plotters::prelude::*;
    let perr = |m: String| crate::plot::PlotError {
        path: path.to_path_buf(),
        message: m,
    };
    if d.x.is_empty() {
        return Err(perr("an ensemble plot needs at least one member".into()));
    }
    ensure_font().map_err(perr)?;
    fn draw<DB: DrawingBackend>(
        root: DrawingArea<DB, plotters::coord::Shift>,
        d: &EnsemblePlot,
    ) -> Result<(), Box<dyn std::error::Error>>
    where
        DB::ErrorType: 'static,
    {
        root.fill(&WHITE)?;
        let (title, body) = root.split_vertically(40);
        title.draw(&Text::new(
            d.title.clone(),
            (20, 10),
            (FAMILY, 22).into_font(),
        ))?;
        let panels = body.split_evenly((2, 1));
        let (x0, x1) = crate::plot::finite_range(&d.x).unwrap_or((0.0, 1.0));
        let (x0, x1) = if x1 > x0 {
            (x0, x1)
        } else {
            (x0 - 0.5 * x0.abs().max(1.0), x1 + 0.5 * x1.abs().max(1.0))
        };
        type Panel<'a> = (&'a str, [(&'a str, &'a Vec<f64>, RGBColor); 2]);
        let sets: [Panel; 2] = [
            (
                "rod-load amplitude (lb)",
                [
                    (
                        "end-of-run amplitude",
                        &d.rod_load_amplitude,
                        RGBColor(31, 119, 180),
                    ),
                    (
                        "limit-cycle amplitude",
                        &d.limit_cycle_amplitude,
                        RGBColor(214, 39, 40),
                    ),
                ],
            ),
            (
                "growth rate (1/s)",
                [
                    ("envelope fit", &d.growth_rate, RGBColor(44, 160, 44)),
                    (
                        "linearized Re λ",
                        &d.linear_growth_rate,
                        RGBColor(148, 103, 189),
                    ),
                ],
            ),
        ];
        for (panel, (ylabel, series)) in panels.iter().zip(sets.iter()) {
            let all: Vec<f64> = series.iter().flat_map(|s| s.1.iter().copied()).collect();
            let (y0, y1) = crate::plot::finite_range(&all).unwrap_or((0.0, 1.0));
            let pad = if y1 > y0 {
                0.06 * (y1 - y0)
            } else {
                0.5 * y0.abs().max(1.0)
            };
            let mut chart = ChartBuilder::on(panel)
                .margin(12)
                .x_label_area_size(40)
                .y_label_area_size(85)
                .build_cartesian_2d(x0..x1, (y0 - pad)..(y1 + pad))?;
            chart
                .configure_mesh()
                .x_desc(d.x_label.clone())
                .y_desc(ylabel.to_string())
                .label_style((FAMILY, 13))
                .axis_desc_style((FAMILY, 15))
                .draw()?;
            for (name, ys, color) in series.iter() {
                let pts: Vec<(f64, f64)> =
                    d.x.iter()
                        .zip(ys.iter())
                        .filter(|(x, y)| x.is_finite() && y.is_finite())
                        .map(|(x, y)| (*x, *y))
                        .collect();
                let c = *color;
                chart
                    .draw_series(LineSeries::new(pts.clone(), c.stroke_width(2)))?
                    .label(*name)
                    .legend(move |(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], c));
                chart.draw_series(pts.iter().map(|p| Circle::new(*p, 3, c.filled())))?;
            }
            chart
                .configure_series_labels()
                .label_font((FAMILY, 13))
                .background_style(WHITE.mix(0.8))
                .border_style(BLACK)
                .draw()?;
        }
        root.present()?;
        Ok(())
    }
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let size = (1100, 800);
    let r = match ext.as_deref() {
        Some("png") => draw(BitMapBackend::new(path, size).into_drawing_area(), d),
        Some("svg") => draw(SVGBackend::new(path, size).into_drawing_area(), d),
        _ => return Err(perr("unsupported file type (expected .png or .svg)".into())),
    };
    r.map_err(|e| perr(e.to_string()))?;
    match std::fs::metadata(path) {
        Ok(m) if m.len() > 0 => Ok(()),
        _ => Err(perr("file was not written".into())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `level + A(t) sin(2π f t)` with `A = a0 e^{σt} / (1 + a0 (e^{σt} − 1)/a_lc)`: exponential
    /// growth at rate σ from a0, saturating at a_lc (logistic).
    fn logistic(n: usize, dt: f64, sigma: f64, a0: f64, a_lc: f64) -> Vec<f64> {
        (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                let e = (sigma * t).exp();
                let a = a0 * e / (1.0 + a0 * (e - 1.0) / a_lc);
                1000.0 + a * (2.0 * std::f64::consts::PI * 200.0 * t).sin()
            })
            .collect()
    }

    #[test]
    fn growth_then_limit_cycle_is_recognised() {
        let dt = 5e-5;
        let x = logistic(60_000, dt, 15.0, 1e-4, 100.0);
        let set = SignalSettings {
            dt,
            level: Some(1000.0),
            fit_window: None,
        };
        let (s, spec) = analyse_signal(&x, &set, None);
        // Automatic window: the small-amplitude part (envelope below 10 % of its maximum).
        let (ta, tb) = s.growth_fit_window.unwrap();
        assert!(tb < 1.4 && ta < tb, "{ta} {tb}");
        assert!((s.growth_rate - 15.0).abs() < 0.15, "{}", s.growth_rate);
        let lc = s.limit_cycle.expect("limit cycle");
        assert!((lc.amplitude - 100.0).abs() < 0.5, "{lc:?}");
        assert!((lc.freq_hz - 200.0).abs() < 0.05, "{lc:?}");
        assert!((lc.mean - 1000.0).abs() < 0.5, "{lc:?}");
        assert!(
            (s.dominant_freq_hz - 200.0).abs() < 0.1,
            "{}",
            s.dominant_freq_hz
        );
        assert!((s.rod_load_amplitude - 100.0).abs() < 0.5);
        assert_eq!(spec.freq_hz.len(), spec.amplitude.len());
        // The same from a streaming tracker.
        let mut tr = EnvelopeTracker::new(dt, 1000.0).unwrap();
        for &v in &x {
            tr.push(v).unwrap();
        }
        let (s2, _) = analyse_signal(&x, &set, Some(tr.into_peaks()));
        assert_eq!(s2.growth_rate, s.growth_rate);
    }

    #[test]
    fn decaying_record_and_explicit_window() {
        let dt = 1e-4;
        let x: Vec<f64> = (0..5000)
            .map(|i| {
                let t = i as f64 * dt;
                (-8.0 * t).exp() * (2.0 * std::f64::consts::PI * 150.0 * t).cos()
            })
            .collect();
        let mut set = SignalSettings {
            dt,
            level: Some(0.0),
            fit_window: None,
        };
        let (s, _) = analyse_signal(&x, &set, None);
        assert!((s.growth_rate + 8.0).abs() < 0.01, "{}", s.growth_rate);
        assert!(s.limit_cycle.is_none());
        set.fit_window = Some((0.1, 0.2));
        let (s, _) = analyse_signal(&x, &set, None);
        assert_eq!(s.growth_fit_window, Some((0.1, 0.2)));
        assert!((s.growth_rate + 8.0).abs() < 0.01);
        // Too short a record: nothing, with a note, no panic.
        let (s, _) = analyse_signal(&x[..5], &set, None);
        assert!(s.growth_rate.is_nan() && !s.notes.is_empty());
    }

    #[test]
    fn csv_sink_streams_the_stamp_header_and_rows() {
        let stamp = Stamp::new("m", [("a", 1.0)]);
        let mut buf = Vec::new();
        {
            let mut sink = CsvSink::new(&mut buf, stamp, "x.csv");
            sink.begin(&[("q".into(), "in".into()), ("F".into(), "lb".into())])
                .unwrap();
            sink.row(0.0, &[1.5, -2e-7]).unwrap();
            sink.row(1e-5, &[f64::NAN, 3.0]).unwrap();
            sink.finish().unwrap();
        }
        let text = String::from_utf8(buf).unwrap();
        let lines: Vec<&str> = text.lines().filter(|l| !l.starts_with('#')).collect();
        assert!(text.starts_with("# model: m\n"));
        assert_eq!(lines, ["t,q,F", "0,1.5,-2e-7", "1e-5,,3"]);
    }

    #[test]
    fn request_checks_name_the_flag() {
        let mut r = SimRequest::new(1.0, 1e-5);
        assert!(check_request(&r).is_ok());
        r.every = Some(0);
        assert!(check_request(&r).unwrap_err().message.contains("--every"));
        r.every = None;
        r.method = Method::Dopri {
            rtol: -1.0,
            atol: 1e-12,
        };
        assert!(check_request(&r).unwrap_err().message.contains("--rtol"));
        r.method = Method::Rk4;
        r.start = Start::ModeAmplitude(f64::NAN);
        assert!(check_request(&r)
            .unwrap_err()
            .message
            .contains("--mode-amplitude"));
        let r = SimRequest::new(f64::INFINITY, 1e-5);
        assert!(check_request(&r).unwrap_err().message.contains("--t-end"));
    }
}
