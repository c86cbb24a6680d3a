//! Time integration of the full nonlinear equations `ṡ = f(s)` (Eq. 29 in first-order form,
//! [`Regime::Nonlinear`]: Coulomb terms and sliding directions regularized by tanh).
//!
//! * [`rk4`]: the classical fixed-step 4th-order Runge–Kutta method the paper uses,
//!   `s_{n+1} = s_n + h/6 (k1 + 2k2 + 2k3 + k4)`, global error O(h⁴). No allocation per step.
//! * [`dopri5`]: adaptive Dormand–Prince 5(4) (Hairer, Nørsett & Wanner, *Solving ODEs I*,
//!   Sec. II.5) with the error norm `‖e_i / (atol + rtol·max(|s_i|, |s_i'|))‖_rms`, step control
//!   `h ← h · clamp(0.9 · err^(−1/5), 0.2, 5)`; used as the accuracy reference.
//!
//! Time in s. The observer receives `(t, state)` after every `every`-th step (and at t0) and may
//! stop the integration by returning `ControlFlow::Break(())`. A non-finite state stops the
//! integration with an error naming the time and the DOF.
//!
//! Bounds (no integration runs without end): RK4 takes `duration / dt` steps, refused above
//! [`MAX_FIXED_STEPS`]; DOPRI stops after `max_steps` accepted plus rejected steps
//! ([`IntegrateError::TooManySteps`]) and when a rejected step falls below `h_min` or below the
//! resolution of `t` ([`IntegrateError::StepTooSmall`]); both errors give the counts, the time
//! reached and the tolerances.

use crate::jacobian::Workspace;
use crate::model::{Model, Regime};
use std::ops::ControlFlow;

/// Failure of a time integration.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IntegrateError {
    /// Invalid step, end time or tolerance.
    #[error("invalid integration setting: {name} = {value} ({reason})")]
    Setting {
        name: &'static str,
        value: f64,
        reason: &'static str,
    },
    /// The state length differs from N_STATE.
    #[error("state has length {got}, expected {expected}")]
    Length { got: usize, expected: usize },
    /// The state became NaN/Inf.
    #[error("state became non-finite at t = {time} s (step {step}): {dof} = {value}")]
    NonFinite {
        time: f64,
        step: u64,
        dof: String,
        value: f64,
    },
    /// The adaptive step fell below the minimum (`h_min`, or the resolution of `t` itself, below
    /// which a step would not advance time).
    #[error("adaptive step size {h:e} s fell below the minimum {h_min:e} s at t = {time} s after {steps} accepted and {rejected} rejected steps (rtol {rtol:e}, atol {atol:e}): the solution is not smooth there, or too stiff for an explicit method")]
    StepTooSmall {
        time: f64,
        h: f64,
        h_min: f64,
        steps: u64,
        rejected: u64,
        rtol: f64,
        atol: f64,
    },
    /// The adaptive integrator used its step budget (`max_steps`, accepted + rejected).
    #[error("adaptive integration used its budget of {max_steps} steps ({steps} accepted, {rejected} rejected) and stopped at t = {time} s of {t_end} s; last step size {h:e} s (rtol {rtol:e}, atol {atol:e})")]
    TooManySteps {
        time: f64,
        t_end: f64,
        steps: u64,
        rejected: u64,
        max_steps: u64,
        h: f64,
        rtol: f64,
        atol: f64,
    },
}

/// Most steps [`rk4`] takes for one integration (`duration / dt`); more is refused before the
/// first step as an invalid `dt`.
pub const MAX_FIXED_STEPS: f64 = 1e15;

/// Summary of a finished integration.
#[derive(Debug, Clone, PartialEq)]
pub struct Summary {
    /// Steps taken (accepted steps for DOPRI).
    pub steps: u64,
    /// Rejected steps (DOPRI; 0 for RK4).
    pub rejected: u64,
    /// Time reached (s).
    pub t: f64,
    /// The observer stopped the integration.
    pub stopped: bool,
}

/// Name of state component `i` (the one naming of state components, `<dof>_dot` for rates).
pub use crate::model::state_name as state_component_name;

fn check_finite<M: Model>(s: &[f64], time: f64, step: u64) -> Result<(), IntegrateError> {
    // Sum first: one branch per step in the common case.
    if s.iter().sum::<f64>().is_finite() {
        return Ok(());
    }
    match s.iter().position(|v| !v.is_finite()) {
        Some(i) => Err(IntegrateError::NonFinite {
            time,
            step,
            dof: crate::model::state_name::<M>(i),
            value: s[i],
        }),
        // Finite components whose sum overflowed: not an error.
        None => Ok(()),
    }
}

fn positive(name: &'static str, v: f64) -> Result<(), IntegrateError> {
    if !v.is_finite() {
        Err(IntegrateError::Setting {
            name,
            value: v,
            reason: "must be finite",
        })
    } else if v <= 0.0 {
        Err(IntegrateError::Setting {
            name,
            value: v,
            reason: "must be > 0",
        })
    } else {
        Ok(())
    }
}

/// Settings of [`rk4`].
#[derive(Debug, Clone, PartialEq)]
pub struct Rk4Options {
    /// Step h (s), > 0.
    pub dt: f64,
    /// Duration t_end − t0 (s), > 0; the last step is shortened to end exactly there.
    pub duration: f64,
    /// Call the observer every `every` steps (≥ 1; 0 is taken as 1).
    pub every: u64,
    /// Regime of the right-hand side (Nonlinear for time histories).
    pub regime: Regime,
}

/// Reusable RK4 stage buffers.
#[derive(Debug, Clone)]
pub struct Rk4Buffers {
    k1: Vec<f64>,
    k2: Vec<f64>,
    k3: Vec<f64>,
    k4: Vec<f64>,
    tmp: Vec<f64>,
}

impl Rk4Buffers {
    pub fn new(n: usize) -> Self {
        Rk4Buffers {
            k1: vec![0.0; n],
            k2: vec![0.0; n],
            k3: vec![0.0; n],
            k4: vec![0.0; n],
            tmp: vec![0.0; n],
        }
    }

    /// One RK4 step of size `h` in place. No allocation.
    #[inline]
    pub fn step<M: Model>(&mut self, ws: &mut Workspace<M>, regime: Regime, s: &mut [f64], h: f64) {
        let Rk4Buffers {
            k1,
            k2,
            k3,
            k4,
            tmp,
        } = self;
        debug_assert_eq!(s.len(), M::N_STATE);
        // A compile-time length (the model's N_STATE) lets the compiler unroll and vectorize.
        let n = M::N_STATE;
        let s = &mut s[..n];
        let (k1, k2, k3, k4, tmp) = (
            &mut k1[..n],
            &mut k2[..n],
            &mut k3[..n],
            &mut k4[..n],
            &mut tmp[..n],
        );
        let h2 = 0.5 * h;
        ws.rhs(regime, s, k1);
        stage(tmp, s, h2, k1);
        ws.rhs(regime, tmp, k2);
        stage(tmp, s, h2, k2);
        ws.rhs(regime, tmp, k3);
        stage(tmp, s, h, k3);
        ws.rhs(regime, tmp, k4);
        combine(s, h / 6.0, k1, k2, k3, k4);
    }
}

/// RK4 stage state `out = s + a·k` (inlined and unrolled over the model's N_STATE). Pairs are
/// loaded before either is stored, so the compiler may use two-lane SIMD without knowing that
/// the slices do not alias.
#[inline]
fn stage(out: &mut [f64], s: &[f64], a: f64, k: &[f64]) {
    let mut o = out.chunks_exact_mut(2);
    let mut x = s.chunks_exact(2);
    let mut kk = k.chunks_exact(2);
    for ((o, x), k) in (&mut o).zip(&mut x).zip(&mut kk) {
        let (x0, x1, k0, k1) = (x[0], x[1], k[0], k[1]);
        o[0] = x0 + a * k0;
        o[1] = x1 + a * k1;
    }
    for ((o, &x), &k) in o
        .into_remainder()
        .iter_mut()
        .zip(x.remainder())
        .zip(kk.remainder())
    {
        *o = x + a * k;
    }
}

/// RK4 update `s += h/6 · (k1 + 2 k2 + 2 k3 + k4)` (`h6` = h/6), in pairs as [`stage`].
#[inline]
fn combine(s: &mut [f64], h6: f64, k1: &[f64], k2: &[f64], k3: &[f64], k4: &[f64]) {
    let n = s.len() / 2 * 2;
    let (k1, k2, k3, k4) = (
        &k1[..s.len()],
        &k2[..s.len()],
        &k3[..s.len()],
        &k4[..s.len()],
    );
    for i in (0..n).step_by(2) {
        let (a0, a1, b0, b1) = (k1[i], k1[i + 1], k2[i], k2[i + 1]);
        let (c0, c1, d0, d1) = (k3[i], k3[i + 1], k4[i], k4[i + 1]);
        let (x0, x1) = (s[i], s[i + 1]);
        s[i] = x0 + h6 * (a0 + 2.0 * (b0 + c0) + d0);
        s[i + 1] = x1 + h6 * (a1 + 2.0 * (b1 + c1) + d1);
    }
    for i in n..s.len() {
        s[i] += h6 * (k1[i] + 2.0 * (k2[i] + k3[i]) + k4[i]);
    }
}

/// Integrate `state` (in place) from `t0` over `opts.duration` with fixed-step RK4. The observer
/// sees `(t0, s0)` first, then the state after every `opts.every`-th step and after the last.
pub fn rk4<M: Model, F>(
    ws: &mut Workspace<M>,
    state: &mut [f64],
    t0: f64,
    opts: &Rk4Options,
    mut observer: F,
) -> Result<Summary, IntegrateError>
where
    F: FnMut(f64, &[f64]) -> ControlFlow<()>,
{
    positive("dt", opts.dt)?;
    positive("duration", opts.duration)?;
    if !t0.is_finite() {
        return Err(IntegrateError::Setting {
            name: "t0",
            value: t0,
            reason: "must be finite",
        });
    }
    if state.len() != M::N_STATE {
        return Err(IntegrateError::Length {
            got: state.len(),
            expected: M::N_STATE,
        });
    }
    check_finite::<M>(state, t0, 0)?;
    let ratio = opts.duration / opts.dt;
    if ratio > MAX_FIXED_STEPS {
        return Err(IntegrateError::Setting {
            name: "dt",
            value: opts.dt,
            reason: "more than MAX_FIXED_STEPS = 1e15 steps for the duration",
        });
    }
    // Number of steps: the last one shortened (never by more than one step's worth).
    let full = (ratio * (1.0 - 1e-12)).floor() as u64;
    let last = opts.duration - full as f64 * opts.dt;
    let nsteps = if last > 1e-12 * opts.dt {
        full + 1
    } else {
        full
    };
    let every = opts.every.max(1);
    let mut buf = Rk4Buffers::new(M::N_STATE);
    if observer(t0, state).is_break() {
        return Ok(Summary {
            steps: 0,
            rejected: 0,
            t: t0,
            stopped: true,
        });
    }
    for i in 1..=nsteps {
        let (h, t) = if i <= full {
            (opts.dt, t0 + i as f64 * opts.dt)
        } else {
            (last, t0 + opts.duration)
        };
        buf.step(ws, opts.regime, state, h);
        check_finite::<M>(state, t, i)?;
        if (i % every == 0 || i == nsteps) && observer(t, state).is_break() {
            return Ok(Summary {
                steps: i,
                rejected: 0,
                t,
                stopped: true,
            });
        }
    }
    Ok(Summary {
        steps: nsteps,
        rejected: 0,
        t: t0 + opts.duration,
        stopped: false,
    })
}

/// Settings of [`dopri5`].
#[derive(Debug, Clone, PartialEq)]
pub struct DopriOptions {
    /// Duration (s), > 0.
    pub duration: f64,
    /// Relative tolerance, > 0.
    pub rtol: f64,
    /// Absolute tolerance, > 0 (in state units).
    pub atol: f64,
    /// Initial step (s); `None` chooses one (Hairer's heuristic).
    pub h0: Option<f64>,
    /// Largest step (s).
    pub h_max: f64,
    /// Smallest step before failing (s).
    pub h_min: f64,
    /// Step budget.
    pub max_steps: u64,
    pub regime: Regime,
}

impl DopriOptions {
    /// Defaults for a duration: rtol 1e-8, atol 1e-10, h_max = duration, h_min = 1e-14·duration.
    pub fn new(duration: f64) -> Self {
        DopriOptions {
            duration,
            rtol: 1e-8,
            atol: 1e-10,
            h0: None,
            h_max: duration,
            h_min: 1e-14 * duration.abs(),
            max_steps: 10_000_000,
            regime: Regime::Nonlinear,
        }
    }
}

// Dormand–Prince 5(4) tableau (the system is autonomous, so the nodes c_i are not needed).
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;
// e = b(5th) − b(4th)
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

/// Weighted RMS norm of the error estimate `e` of a step from `y0` to `y1` (Hairer, Nørsett &
/// Wanner, II.4): component scales `atol + rtol · max(|y0_i|, |y1_i|)`.
fn err_norm(e: &[f64], y0: &[f64], y1: &[f64], opts: &DopriOptions) -> f64 {
    let n = e.len();
    let s: f64 = (0..n)
        .map(|i| {
            let sc = opts.atol + opts.rtol * y0[i].abs().max(y1[i].abs());
            (e[i] / sc).powi(2)
        })
        .sum();
    (s / n.max(1) as f64).sqrt()
}

/// The settings of [`dopri5`] are usable: positive, finite tolerances and step bounds.
fn check_dopri_options(opts: &DopriOptions) -> Result<(), IntegrateError> {
    positive("duration", opts.duration)?;
    positive("rtol", opts.rtol)?;
    positive("atol", opts.atol)?;
    positive("h_max", opts.h_max)?;
    if !(opts.h_min.is_finite() && opts.h_min >= 0.0) {
        return Err(IntegrateError::Setting {
            name: "h_min",
            value: opts.h_min,
            reason: "must be finite and ≥ 0",
        });
    }
    if let Some(h0) = opts.h0 {
        positive("h0", h0)?;
    }
    Ok(())
}

/// The first step of [`dopri5`] from `state` with slope `k0` (Hairer, Nørsett & Wanner, II.4,
/// the starting step size algorithm), unless `opts.h0` gives one; at most `h_max` and the
/// duration. `k1` and `tmp` are scratch.
fn initial_step<M: Model>(
    ws: &mut Workspace<M>,
    state: &[f64],
    k0: &[f64],
    k1: &mut [f64],
    tmp: &mut [f64],
    opts: &DopriOptions,
) -> f64 {
    let n = state.len();
    let h = match opts.h0 {
        Some(h0) => h0,
        None => {
            let zeros = vec![0.0; n];
            let d0 = err_norm(state, &zeros, &zeros, opts).max(1e-300);
            let d1 = err_norm(k0, &zeros, &zeros, opts).max(1e-300);
            let h0 = if d0 < 1e-5 || d1 < 1e-5 {
                1e-6
            } else {
                0.01 * d0 / d1
            };
            let h0 = h0.min(opts.duration);
            for i in 0..n {
                tmp[i] = state[i] + h0 * k0[i];
            }
            ws.rhs(opts.regime, tmp, k1);
            let diff: Vec<f64> = (0..n).map(|i| (k1[i] - k0[i]) / h0).collect();
            let d2 = err_norm(&diff, &zeros, &zeros, opts);
            let h1 = if d1.max(d2) <= 1e-15 {
                (h0 * 1e-3).max(1e-6)
            } else {
                (0.01 / d1.max(d2)).powf(0.2)
            };
            (100.0 * h0).min(h1)
        }
    };
    h.min(opts.h_max).min(opts.duration)
}

/// One Dormand–Prince 5(4) step of size `h` from `state` (slope `k[0]`): the stages into `k`,
/// the 5th-order solution into `y1` (its slope into `k[6]`, first-same-as-last) and the error
/// estimate `y1 − ŷ1` into `err`. `tmp` is scratch.
#[allow(clippy::too_many_arguments)]
fn dopri_stages<M: Model>(
    ws: &mut Workspace<M>,
    regime: Regime,
    state: &[f64],
    h: f64,
    k: &mut [Vec<f64>],
    tmp: &mut [f64],
    y1: &mut [f64],
    err: &mut [f64],
) {
    let n = state.len();
    let stage = |tmp: &mut [f64], k: &[Vec<f64>], coef: &[(usize, f64)]| {
        for i in 0..n {
            let mut s = state[i];
            for &(j, a) in coef {
                s += h * a * k[j][i];
            }
            tmp[i] = s;
        }
    };
    stage(tmp, k, &[(0, A21)]);
    ws.rhs(regime, tmp, &mut k[1]);
    stage(tmp, k, &[(0, A31), (1, A32)]);
    ws.rhs(regime, tmp, &mut k[2]);
    stage(tmp, k, &[(0, A41), (1, A42), (2, A43)]);
    ws.rhs(regime, tmp, &mut k[3]);
    stage(tmp, k, &[(0, A51), (1, A52), (2, A53), (3, A54)]);
    ws.rhs(regime, tmp, &mut k[4]);
    stage(tmp, k, &[(0, A61), (1, A62), (2, A63), (3, A64), (4, A65)]);
    ws.rhs(regime, tmp, &mut k[5]);
    stage(y1, k, &[(0, B1), (2, B3), (3, B4), (4, B5), (5, B6)]);
    ws.rhs(regime, y1, &mut k[6]);
    for i in 0..n {
        err[i] = h
            * (E1 * k[0][i]
                + E3 * k[2][i]
                + E4 * k[3][i]
                + E5 * k[4][i]
                + E6 * k[5][i]
                + E7 * k[6][i]);
    }
}

/// Integrate `state` (in place) from `t0` over `opts.duration` with adaptive Dormand–Prince
/// 5(4). The observer sees `(t0, s0)` and the state after every accepted step.
pub fn dopri5<M: Model, F>(
    ws: &mut Workspace<M>,
    state: &mut [f64],
    t0: f64,
    opts: &DopriOptions,
    mut observer: F,
) -> Result<Summary, IntegrateError>
where
    F: FnMut(f64, &[f64]) -> ControlFlow<()>,
{
    check_dopri_options(opts)?;
    let n = M::N_STATE;
    if state.len() != n {
        return Err(IntegrateError::Length {
            got: state.len(),
            expected: n,
        });
    }
    check_finite::<M>(state, t0, 0)?;
    let regime = opts.regime;
    let mut k: Vec<Vec<f64>> = (0..7).map(|_| vec![0.0; n]).collect();
    let mut y1 = vec![0.0; n];
    let mut tmp = vec![0.0; n];
    let t_end = t0 + opts.duration;
    ws.rhs(regime, state, &mut k[0]);
    let mut h = {
        let (k0, rest) = k.split_at_mut(1);
        initial_step(ws, state, &k0[0], &mut rest[0], &mut tmp, opts)
    };
    if observer(t0, state).is_break() {
        return Ok(Summary {
            steps: 0,
            rejected: 0,
            t: t0,
            stopped: true,
        });
    }
    let (mut t, mut steps, mut rejected) = (t0, 0u64, 0u64);
    let mut err_vec = vec![0.0; n];
    let too_small =
        |t: f64, h: f64, h_min: f64, steps: u64, rejected: u64| IntegrateError::StepTooSmall {
            time: t,
            h,
            h_min,
            steps,
            rejected,
            rtol: opts.rtol,
            atol: opts.atol,
        };
    while t < t_end {
        if steps + rejected >= opts.max_steps {
            return Err(IntegrateError::TooManySteps {
                time: t,
                t_end,
                steps,
                rejected,
                max_steps: opts.max_steps,
                h,
                rtol: opts.rtol,
                atol: opts.atol,
            });
        }
        let last = t + h >= t_end - 1e-14 * opts.duration;
        if last {
            h = t_end - t;
        }
        if h < opts.h_min && !last {
            return Err(too_small(t, h, opts.h_min, steps, rejected));
        }
        if !last && t + h <= t {
            // Below the resolution of t: the step would not advance time (h_min = 0 or
            // smaller than ulp(t)); without this the loop would spin until max_steps.
            let resolution = (t.abs() * f64::EPSILON).max(f64::MIN_POSITIVE);
            return Err(too_small(t, h, resolution, steps, rejected));
        }
        dopri_stages(
            ws,
            regime,
            state,
            h,
            &mut k,
            &mut tmp,
            &mut y1,
            &mut err_vec,
        );
        let err = err_norm(&err_vec, state, &y1, opts);
        if !err.is_finite() {
            // Possibly a too-large step into a non-finite region: shrink, and fail if we can't.
            rejected += 1;
            h *= 0.2;
            if h < opts.h_min.max(f64::MIN_POSITIVE) {
                check_finite::<M>(&y1, t + h, steps + 1)?;
                return Err(too_small(t, h, opts.h_min, steps, rejected));
            }
            continue;
        }
        let fac = (0.9 * err.max(1e-10).powf(-0.2)).clamp(0.2, 5.0);
        if err <= 1.0 {
            t = if last { t_end } else { t + h };
            steps += 1;
            state.copy_from_slice(&y1);
            check_finite::<M>(state, t, steps)?;
            let (k0, rest) = k.split_at_mut(1);
            k0[0].copy_from_slice(&rest[5]); // FSAL
            if observer(t, state).is_break() {
                return Ok(Summary {
                    steps,
                    rejected,
                    t,
                    stopped: true,
                });
            }
            h = (h * fac).min(opts.h_max);
        } else {
            rejected += 1;
            h *= fac.min(1.0);
        }
    }
    Ok(Summary {
        steps,
        rejected,
        t,
        stopped: false,
    })
}
