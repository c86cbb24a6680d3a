//! Where a time history starts: the primary operating point and its linearization (the most
//! unstable mode, the spectral radius that sets the sampling and the step-size warning), and
//! the initial state built from the request's [`Start`].

use squeal_runtime::eigen::C64;
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::{Model, Regime};

use crate::error::{Error, Message, Ref, Result};
use crate::mode_shape::mode_shape;
use crate::msg;
use crate::operating_point::Engine;
use crate::ser::number_text;
use crate::simulate::request::Start;
use crate::stability::{is_unstable, least_stable, spectral_radius};
use crate::state_names::{state_components, state_index};

/// The operating point and its linearization that a run starts from.
#[derive(Debug, Clone)]
pub struct Linearization {
    /// Full state of the primary operating point.
    pub state: Vec<f64>,
    /// Most unstable eigenvalue λ (largest real part; the conjugate with im ≥ 0), 1/s.
    pub lambda: C64,
    /// The eigenvalue whose mode a mode start excites: the least stable oscillatory one
    /// (im > 0) where there is one, else [`Self::lambda`]. A time history looks for an
    /// oscillation, and the least stable mode can be a real one that barely moves the structure
    /// (a hydraulic ring's circulation, which moves only the passage flows: scaled by its
    /// largest displacement it would start with flows of 10¹⁰ in/s).
    pub start_lambda: C64,
    /// Spectral radius ρ = max |λ| (1/s).
    pub rho: f64,
    /// Whether some mode is unstable ([`crate::stability::is_unstable`]).
    pub unstable: bool,
    /// Row-major state matrix A (Eq. 39).
    pub a: Vec<f64>,
}

/// The primary operating point ([`crate::operating_point::primary_index`]) and its
/// linearization.
pub fn linearize_primary<M: Model>(p: &M::Params) -> Result<Linearization> {
    let mut engine = Engine::<M>::new(p.clone())?;
    let (point, _) = engine.primary_by_search()?;
    linearize_with(&mut engine, &point.state)
}

/// The full state of the primary operating point.
pub fn primary_operating_point<M: Model>(p: &M::Params) -> Result<Vec<f64>> {
    let mut engine = Engine::<M>::new(p.clone())?;
    let (point, _) = engine.primary_by_search()?;
    Ok(point.state)
}

/// Linearize at `state` (Eq. 39, Regime::Linearized) and find the most unstable mode.
pub fn linearize<M: Model>(p: &M::Params, state: &[f64]) -> Result<Linearization> {
    let mut engine = Engine::<M>::new(p.clone())?;
    linearize_with(&mut engine, state)
}

fn linearize_with<M: Model>(engine: &mut Engine<M>, state: &[f64]) -> Result<Linearization> {
    let eigs = engine
        .eigenvalues(state)
        .map_err(|e| e.context(format!("{}: linearization", M::NAME)))?;
    let top = least_stable(&eigs)
        .map(|i| eigs[i])
        .ok_or_else(|| Error::analysis(format!("{}: model has no states", M::NAME)))?;
    let oscillatory: Vec<_> = eigs.iter().copied().filter(|e| e.im > 0.0).collect();
    let start = least_stable(&oscillatory).map_or(top, |i| oscillatory[i]);
    Ok(Linearization {
        state: state.to_vec(),
        lambda: C64::new(top.re, top.im),
        start_lambda: C64::new(start.re, start.im),
        rho: spectral_radius(&eigs),
        unstable: is_unstable(&eigs),
        a: engine.a.clone(),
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
pub fn mode_perturbation<M: Model>(a: &[f64], lambda: C64, amplitude: f64) -> Result<Vec<f64>> {
    let n = M::N_STATE;
    let v = mode_shape::<M>(a, lambda)?;
    let n2 = M::N2;
    // Largest displacement component (second-order DOFs; first-order states if there are none).
    let range = if n2 > 0 { 0..n2 } else { 0..n };
    let (imax, vmax) = range
        .map(|i| (i, v[i]))
        .max_by(|x, y| x.1.norm().total_cmp(&y.1.norm()))
        .ok_or_else(|| Error::analysis("empty mode shape"))?;
    if vmax.norm() <= 0.0 || !vmax.norm().is_finite() {
        return Err(Error::analysis(format!(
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

/// Largest move of a first-order state in a mode start, relative to its nominal value
/// (`Model::initial_state`; states of nominal value 0, such as fluid velocities, have no scale
/// and follow the others).
pub const MODE_START_STATE_FRACTION: f64 = 0.01;

/// Scale the mode start `d` down, keeping its shape, where it would move a first-order state of
/// nonzero nominal value by more than [`MODE_START_STATE_FRACTION`] of that value. A mode's
/// scale comes from its largest displacement ([`mode_perturbation`]); a mode of the first-order
/// states that barely moves the structure (a fluid mode of a hydraulic ring: pressures
/// alternating from piston to piston) would otherwise start with pressures of 10¹³ psi. Returns
/// the warning when it scaled.
fn bound_mode_start<M: Model>(d: &mut [f64], nominal: &[f64], amplitude: f64) -> Option<Message> {
    let first = 2 * M::N2;
    let (i, factor) = (first..M::N_STATE)
        .filter(|&i| nominal[i] != 0.0 && d[i] != 0.0)
        .map(|i| (i, MODE_START_STATE_FRACTION * nominal[i].abs() / d[i].abs()))
        .min_by(|a, b| a.1.total_cmp(&b.1))?;
    if factor >= 1.0 {
        return None;
    }
    let moved = d[i].abs();
    for x in d.iter_mut() {
        *x *= factor;
    }
    let comps = state_components::<M>();
    let (name, unit) = &comps[i];
    let disp = (0..M::N2)
        .max_by(|&a, &b| d[a].abs().total_cmp(&d[b].abs()))
        .map(|k| {
            format!(
                "; its largest displacement is now `{}` = {:.3e} {}",
                comps[k].0,
                d[k].abs(),
                comps[k].1
            )
        })
        .unwrap_or_default();
    Some(msg![
        Ref::ModeAmplitude,
        format!(
            " `{}`: the mode would move `{name}` by {:.3e} {unit} from its nominal {} {unit}; \
             scaled by {:.3e} so that no first-order state moves more than {} % of its nominal \
             value{disp} (--perturb or --from-state start elsewhere)",
            number_text(amplitude),
            moved,
            number_text(nominal[i]),
            factor,
            MODE_START_STATE_FRACTION * 100.0,
        )
    ])
}

/// The origin of a [`Start`]'s state names in messages.
fn origin(start: &Start) -> Message {
    match start {
        Start::Perturb { name, size } => msg![Ref::Perturb, format!(" `{name}={size}`")],
        Start::FromState { origin, .. } => msg![origin.as_str()],
        Start::ModeAmplitude(a) => msg![Ref::ModeAmplitude, format!(" `{a}`")],
    }
}

/// Check that every state name of `start` is one of model `M`'s and every value finite.
pub fn check_start<M: Model>(start: &Start) -> Result<()> {
    match start {
        Start::Perturb { name, .. } => state_index::<M>(origin(start), name).map(|_| ()),
        Start::FromState {
            origin: from,
            values,
        } => {
            for (name, v) in values {
                state_index::<M>(origin(start), name)?;
                if !v.is_finite() {
                    return Err(Error::input(format!(
                        "{from}: `{name}` = {v} is not finite"
                    )));
                }
            }
            Ok(())
        }
        Start::ModeAmplitude(_) => Ok(()),
    }
}

/// Initial state of the run and the linearization (if an operating point was found; without
/// one only a [`Start::FromState`] can run, with a warning).
pub fn initial_state<M: Model>(
    p: &M::Params,
    start: &Start,
    warnings: &mut Vec<Message>,
) -> Result<(Vec<f64>, Option<Linearization>)> {
    check_start::<M>(start)?;
    let lin = match linearize_primary::<M>(p) {
        Ok(l) => Some(l),
        Err(e @ (Error::NoOperatingPoint(_) | Error::Analysis(_))) => match start {
            Start::FromState { .. } => {
                warnings.push(e.message().then(msg![
                    "; no linearization (no dt check, envelope about the signal's centre)"
                ]));
                None
            }
            _ => return Err(e),
        },
        Err(e) => return Err(e),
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
            s[state_index::<M>(origin(start), name)?] += size;
        }
        Start::ModeAmplitude(a) => {
            let l = lin.as_ref().expect("linearization exists for this start");
            let mut d = mode_perturbation::<M>(&l.a, l.start_lambda, *a)?;
            let mut nominal = vec![0.0; M::N_STATE];
            M::initial_state(p, &mut nominal);
            if let Some(w) = bound_mode_start::<M>(&mut d, &nominal, *a) {
                warnings.push(w);
            }
            for (x, dx) in s.iter_mut().zip(&d) {
                *x += dx;
            }
        }
        Start::FromState { values, .. } => {
            for (name, v) in values {
                s[state_index::<M>(origin(start), name)?] = *v;
            }
        }
    }
    Ok((s, lin))
}
