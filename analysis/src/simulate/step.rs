//! The time step of a time history: the rules RK4's step is judged by, the step a run takes
//! when its caller gives none ([`choose_step`], the one rule of every front end), and the
//! warnings about a step the caller gave.
//!
//! Two rules, both on spectral radii at the initial state:
//!
//! * **stability**: RK4 is stable for `dt·|λ| ≲ 2.785` on the negative real axis; a step with
//!   `dt·ρ > `[`RK4_STIFF_LIMIT`] is refused by the automatic choice and warned about otherwise,
//!   ρ the larger spectral radius of the Jacobians of the regularized (nonlinear) and the
//!   linearized equations;
//! * **accuracy**: RK4 follows a mode accurately when the step is a small fraction of its
//!   period; a step longer than [`DT_WARN_FRACTION`] of the period `2π/ρ` of the linearization's
//!   highest natural frequency is warned about.
//!
//! The automatic step is [`DEFAULT_DT`] where it meets both; else the largest step of the 1-2-5
//! series that does, unless meeting the accuracy rule would take more than
//! [`AUTO_STEP_BUDGET`] steps — then the stable step, with a note that says which modes are
//! integrated inaccurately and which `dt` would resolve them. (multi_stage's 284 kHz tube modes
//! need 1e-7 s for the accuracy rule: 5·10⁶ steps for the default 0.5 s, where 1e-6 s is stable
//! with 5·10⁵; the squeal band near 200 Hz still has 5000 steps per period.)

use squeal_runtime::Model;

use crate::error::{Message, Ref};
use crate::msg;
use crate::simulate::cadence::steps;
use crate::simulate::request::{Method, SimRequest, Start, StepChoice};
use crate::simulate::start::{initial_state, nonlinear_spectral_radius, Linearization};

/// The step (s) of a run whose caller gives none, where it meets both rules (single_wheel's
/// structure and squeal band), and the output interval of DOPRI without one.
pub const DEFAULT_DT: f64 = 1e-5;
/// Most steps an automatic step may take to meet the accuracy rule (about 10 s of RK4 for the
/// multi-stage brake); where the rule needs more, the automatic step is the stable one.
pub const AUTO_STEP_BUDGET: u64 = 1_000_000;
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

/// The spectral radii (1/s) at the initial state of a run from `start`: of the linearization
/// (`None` without an operating point) and of the nonlinear equations' Jacobian; `None` when
/// the initial state or its Jacobian cannot be formed (the run itself then reports why).
fn spectral_radii<M: Model>(p: &M::Params, start: &Start) -> Option<(Option<f64>, f64)> {
    let mut ignored = Vec::new();
    let (state, lin) = initial_state::<M>(p, start, &mut ignored).ok()?;
    let rho_nl = nonlinear_spectral_radius::<M>(p, &state)?;
    Some((lin.map(|l| l.rho), rho_nl))
}

/// A fixed RK4 step for a run from `start` when the caller has none of its own: `dt_max` where
/// RK4 is stable with it at the initial state, otherwise the largest step of the 1-2-5 series at
/// or below [`STABLE_STEP_SAFETY`]` × `[`RK4_STIFF_LIMIT`]` / ρ`, ρ the larger spectral radius of
/// the Jacobians of the nonlinear and the linearized equations at the initial state (a stiff
/// structure such as multi_stage's 284 kHz tube modes needs 1e-6 s where single_wheel runs at
/// 1e-5 s). Returns the step and ρ; `None` when the initial state or its Jacobian cannot be
/// formed (the run itself then reports why).
pub fn stable_rk4_step<M: Model>(p: &M::Params, start: &Start, dt_max: f64) -> Option<(f64, f64)> {
    let (rho_lin, rho_nl) = spectral_radii::<M>(p, start)?;
    let rho = rho_lin.map_or(rho_nl, |l| rho_nl.max(l));
    Some((stable_step(dt_max, rho), rho))
}

/// `dt_max`, or the 1-2-5 step within [`STABLE_STEP_SAFETY`] of RK4's bound where `dt_max`
/// exceeds [`RK4_STIFF_LIMIT`]`/rho`.
fn stable_step(dt_max: f64, rho: f64) -> f64 {
    if !(rho.is_finite() && rho > 0.0) || dt_max * rho <= RK4_STIFF_LIMIT {
        dt_max
    } else {
        floor_125(STABLE_STEP_SAFETY * RK4_STIFF_LIMIT / rho)
    }
}

/// The step of a run of `req` (its `dt` ignored) with parameters `p` when the caller gives
/// none (module docs): DOPRI samples every [`DEFAULT_DT`] (its tolerances set its accuracy);
/// RK4 takes the largest 1-2-5 step at or below [`DEFAULT_DT`] (and `t_end`) that is stable and
/// accurate at the initial state, or the stable one with a note where accuracy would take more
/// than [`AUTO_STEP_BUDGET`] steps.
pub fn choose_step<M: Model>(p: &M::Params, req: &SimRequest) -> StepChoice {
    let default = DEFAULT_DT.min(req.t_end);
    let chosen = |dt: f64, accurate: bool, note: Option<Message>| StepChoice { dt, accurate, note };
    if req.method != Method::Rk4 {
        return chosen(default, true, None);
    }
    let Some((rho_lin, rho_nl)) = spectral_radii::<M>(p, &req.start) else {
        return chosen(default, true, None);
    };
    let rho = rho_lin.map_or(rho_nl, |l| rho_nl.max(l));
    let stable = stable_step(default, rho);
    let stability_note = || {
        msg![
            Ref::Dt,
            format!(
                " not given: {stable} s instead of the default {DEFAULT_DT} s, which RK4 is \
                 unstable with here (|λ|max = {rho:.4e} 1/s at the initial state; the step is \
                 within {STABLE_STEP_SAFETY} of RK4's bound {RK4_STIFF_LIMIT}/|λ|max); give "
            ),
            Ref::Dt,
            " to choose"
        ]
    };
    let Some(rl) = rho_lin.filter(|r| r.is_finite() && *r > 0.0) else {
        return chosen(stable, true, (stable < default).then(stability_note));
    };
    let period = 2.0 * std::f64::consts::PI / rl;
    let f_hz = rl / (2.0 * std::f64::consts::PI);
    let accurate = floor_125(DT_WARN_FRACTION * period);
    if accurate >= stable {
        return chosen(stable, true, (stable < default).then(stability_note));
    }
    let n = steps(req.t_end, accurate);
    if n <= AUTO_STEP_BUDGET {
        let note = msg![
            Ref::Dt,
            format!(
                " not given: {accurate} s, within 1/{} of the period {period:.3e} s of the \
                 highest natural frequency ({f_hz:.1} Hz) of the linearized system, where RK4 is \
                 accurate (the default {DEFAULT_DT} s is not{}); give ",
                (1.0 / DT_WARN_FRACTION).round(),
                if stable < default { ", nor stable" } else { "" }
            ),
            Ref::Dt,
            " to choose"
        ];
        return chosen(accurate, true, Some(note));
    }
    let which = if stable < default {
        format!(
            "the largest step of the 1-2-5 series RK4 is stable with here (|λ|max = {rho:.4e} \
             1/s at the initial state, within {STABLE_STEP_SAFETY} of its bound \
             {RK4_STIFF_LIMIT}/|λ|max)"
        )
    } else {
        "the default".to_string()
    };
    let note = msg![
        Ref::Dt,
        format!(
            " not given: {stable} s, {which}. A step RK4 is accurate with — within 1/{} of the \
             period {period:.3e} s of the highest natural frequency ({f_hz:.1} Hz) of the \
             linearized system — would be {accurate} s and take {n:.3e} steps for ",
            (1.0 / DT_WARN_FRACTION).round(),
        ),
        Ref::TEnd,
        format!(
            " {} s, more than the {AUTO_STEP_BUDGET:.0e} an automatic step may take; so the \
             modes near {f_hz:.1} Hz are integrated inaccurately (RK4 damps them); give ",
            req.t_end,
        ),
        Ref::Dt,
        format!(" ≤ {:.2e} to resolve them", DT_WARN_FRACTION * period)
    ];
    chosen(stable, false, Some(note))
}

/// The largest of 1, 2, 5 × 10^k at or below `x` (> 0).
pub(crate) fn floor_125(x: f64) -> f64 {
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

/// The step-size warnings of an RK4 run of `req` from `state` (module docs) into `warnings`;
/// true when one says the step is too long. An automatic step ([`SimRequest::auto_step`]) gets
/// its note instead where it is not accurate, never a warning that asks for another `dt`.
pub(crate) fn step_warnings<M: Model>(
    p: &M::Params,
    req: &SimRequest,
    lin: Option<&Linearization>,
    state: &[f64],
    warnings: &mut Vec<Message>,
) -> bool {
    if req.method != Method::Rk4 {
        return false;
    }
    let mut too_long = false;
    match (&req.auto_step, lin) {
        (Some(c), _) => {
            if let (false, Some(n)) = (c.accurate, &c.note) {
                warnings.push(n.clone());
            }
        }
        (None, Some(l)) => {
            let period = 2.0 * std::f64::consts::PI / l.rho;
            if req.dt > DT_WARN_FRACTION * period {
                too_long = true;
                warnings.push(msg![
                    Ref::Dt,
                    format!(
                        " {} s is more than 1/{} of the period {:.3e} s of the highest natural \
                         frequency ({:.1} Hz, |λ|max = {:.4e} 1/s) of the linearized system; RK4 \
                         is inaccurate there and unstable for dt·|λ| above ≈ 2.8 — use ",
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
        (None, None) => {}
    }
    if let Some(rho) = nonlinear_spectral_radius::<M>(p, state) {
        if req.dt * rho > RK4_STIFF_LIMIT {
            too_long = true;
            warnings.push(stiffness_warning(req.dt, rho, lin));
        }
    }
    too_long
}

/// The warning of a step `dt` with `dt·rho > RK4_STIFF_LIMIT` for the nonlinear equations'
/// Jacobian: stiffer than the linearization means regularized terms that it replaces; as stiff,
/// the model's own (negative_damping has no regularized term), so no regularization to widen.
fn stiffness_warning(dt: f64, rho: f64, lin: Option<&Linearization>) -> Message {
    let regularized = lin.is_none_or(|l| rho > REGULARIZED_STIFFNESS_RATIO * l.rho);
    if !regularized {
        msg![
            Ref::Dt,
            format!(
                " {dt} s: dt·|λ|max = {:.2} for the Jacobian of the nonlinear equations at the \
                 initial state (|λ|max = {rho:.4e} 1/s); RK4 is stable only up to ≈ 2.8 — use ",
                dt * rho,
            ),
            Ref::Dt,
            format!(" ≤ {:.2e} or ", RK4_STIFF_LIMIT / rho),
            Ref::Method,
            " dopri"
        ]
    } else {
        msg![
            Ref::Dt,
            format!(
                " {dt} s: dt·|λ|max = {:.2} for the Jacobian of the regularized (nonlinear) \
                 equations at the initial state (|λ|max = {rho:.4e} 1/s, stiff regularized \
                 terms such as Coulomb friction tanh(v/eps)); RK4 is stable only up to ≈ 2.8 \
                 — use ",
                dt * rho,
            ),
            Ref::Dt,
            format!(
                " ≤ {:.2e}, a wider regularization, or ",
                RK4_STIFF_LIMIT / rho
            ),
            Ref::Method,
            " dopri"
        ]
    }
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
