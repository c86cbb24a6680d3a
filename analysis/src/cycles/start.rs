//! Where a limit-cycle branch starts: at a Hopf point of the operating-point branch, with the
//! small orbit its critical mode predicts, or on a periodic orbit found otherwise (the settled
//! limit cycle of a time history).

use serde::Serialize;
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::{Model, Regime};

use crate::error::{Error, Ref, Result};
use crate::hopf::HopfPoint;
use crate::msg;
use crate::progress::Progress;
use crate::ser::number_text;
use crate::simulate::{RowSink, SimRequest, Start};
use crate::state_names::state_names;

/// A point on a periodic orbit and its period, at a parameter value.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct OrbitStart {
    pub value: f64,
    /// A state on the orbit (`N_STATE`).
    pub state: Vec<f64>,
    /// The period (s), an estimate the shooting refines.
    pub period: f64,
}

/// How a branch starts.
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CycleStart {
    /// At a Hopf point of the operating-point branch ([`crate::hopf`]; the point's first
    /// parameter is the continued one), with the orbit `x_e + a (q_re cos θ − q_im sin θ)` of
    /// the critical mode `q` scaled so that its largest displacement component (second-order
    /// DOFs; the states of a model without them) has the amplitude `a` (in or rad), as
    /// `simulate`'s mode start.
    Hopf { point: HopfPoint, amplitude: f64 },
    /// On a known orbit; the branch is followed from there toward the range's `stop`.
    Orbit(OrbitStart),
}

impl CycleStart {
    /// The parameter value the branch starts at.
    pub fn value(&self) -> f64 {
        match self {
            CycleStart::Hopf { point, .. } => point.value(),
            CycleStart::Orbit(o) => o.value,
        }
    }

    /// `"hopf"` or `"orbit"`.
    pub fn kind(&self) -> &'static str {
        match self {
            CycleStart::Hopf { .. } => "hopf",
            CycleStart::Orbit(_) => "orbit",
        }
    }
}

/// Largest relative residual `‖A v − iω v‖ / (‖A‖ ‖v‖)` of a Hopf eigenpair accepted.
pub const HOPF_EIGEN_TOL: f64 = 1e-6;

fn eigen_residual(a: &[f64], n: usize, omega: f64, re: &[f64], im: &[f64]) -> f64 {
    let anorm = (0..n)
        .map(|i| (0..n).map(|j| a[i * n + j].abs()).sum::<f64>())
        .fold(0.0f64, f64::max)
        .max(omega.abs());
    let vnorm = re.iter().chain(im).map(|x| x * x).sum::<f64>().sqrt();
    let mut r2 = 0.0;
    for i in 0..n {
        let av_re: f64 = (0..n).map(|j| a[i * n + j] * re[j]).sum();
        let av_im: f64 = (0..n).map(|j| a[i * n + j] * im[j]).sum();
        // A v − iω v with v = re + i im: (A re + ω im) + i (A im − ω re)
        r2 += (av_re + omega * im[i]).powi(2) + (av_im - omega * re[i]).powi(2);
    }
    r2.sqrt() / (anorm * vnorm).max(f64::MIN_POSITIVE)
}

/// The Hopf start's eigenvector as one of the Jacobian of the time-integrated equations
/// (`Regime::Nonlinear`, the cycles' equations) for `+iω`, rotated so that its largest
/// displacement component is real and positive and scaled to the amplitude `a`. An eigenvector
/// of `−iω` is conjugated. A Hopf point of the linearized equations (Sec. IV.B) that is none of
/// the time-integrated ones is refused with the rows in which the two Jacobians differ.
pub fn hopf_orbit_shape<M: Model>(
    p: &M::Params,
    h: &HopfPoint,
    name: &str,
    amplitude: f64,
) -> Result<(Vec<f64>, Vec<f64>)> {
    let n = M::N_STATE;
    if !(amplitude.is_finite() && amplitude > 0.0) {
        return Err(Error::request(msg![
            Ref::Amplitude,
            format!(" `{amplitude}`: expected an amplitude > 0 (in or rad)")
        ]));
    }
    let bad = h.state.len() != n || h.eigenvector_re.len() != n || h.eigenvector_im.len() != n;
    if bad || !(h.omega.is_finite() && h.omega > 0.0) {
        return Err(Error::request(format!(
            "{}: the Hopf start needs a state and an eigenvector of {n} components and ω > 0 \
             (got {}, {}, {} components, ω = {})",
            M::NAME,
            h.state.len(),
            h.eigenvector_re.len(),
            h.eigenvector_im.len(),
            h.omega
        )));
    }
    let mut ws = Workspace::<M>::new(p.clone()).map_err(|e| Error::analysis(e.to_string()))?;
    let mut a = vec![0.0; n * n];
    ws.jacobian(Regime::Nonlinear, &h.state, &mut a)
        .map_err(|e| Error::analysis(e.to_string()))?;
    let (re, mut im) = (h.eigenvector_re.clone(), h.eigenvector_im.clone());
    let plus = eigen_residual(&a, n, h.omega, &re, &im);
    let neg: Vec<f64> = im.iter().map(|x| -x).collect();
    let minus = eigen_residual(&a, n, h.omega, &re, &neg);
    if minus < plus {
        im = neg;
    }
    if plus.min(minus) > HOPF_EIGEN_TOL {
        let mut lin = vec![0.0; n * n];
        ws.jacobian(Regime::Linearized, &h.state, &mut lin)
            .map_err(|e| Error::analysis(e.to_string()))?;
        let r_lin = eigen_residual(&lin, n, h.omega, &re, &im).min(eigen_residual(
            &lin,
            n,
            h.omega,
            &re,
            &neg_of(&im),
        ));
        let at = format!(
            "{}: the Hopf point at {name} = {} (ω = {} rad/s, {:.4} Hz)",
            M::NAME,
            number_text(h.value()),
            number_text(h.omega),
            h.omega / (2.0 * std::f64::consts::PI)
        );
        if r_lin <= HOPF_EIGEN_TOL {
            let names = state_names::<M>();
            let scale = a.iter().chain(&lin).fold(0.0f64, |m, x| m.max(x.abs()));
            let mut rows: Vec<(usize, f64)> = (0..n)
                .map(|i| {
                    let d = (0..n)
                        .map(|j| (a[i * n + j] - lin[i * n + j]).abs())
                        .fold(0.0f64, f64::max);
                    (i, d)
                })
                .filter(|&(_, d)| d > 1e-9 * scale)
                .collect();
            rows.sort_by(|x, y| y.1.total_cmp(&x.1));
            let list: Vec<String> = rows
                .iter()
                .map(|&(i, d)| format!("{} ({d:.3e} 1/s)", names[i]))
                .collect();
            return Err(Error::analysis(msg![
                format!(
                    "{at} is one of the linearized equations (Sec. IV.B: Coulomb terms as \
                     their equivalent dampers) but not of the time-integrated ones, whose \
                     Jacobian there differs in the rows of {} (largest entry difference per \
                     row): regularized terms such as tanh(v/eps) are stiff dampers at rest, so \
                     no small cycle is born at this point — start from a time history's limit \
                     cycle instead (",
                    list.join(", ")
                ),
                Ref::CycleStart,
                " simulation), or remove the regularized terms"
            ]));
        }
        return Err(Error::analysis(format!(
            "{at} is not a Hopf point of the time-integrated equations: the relative residual \
             of its eigenpair is {:.3e} (tolerance {HOPF_EIGEN_TOL:e})",
            plus.min(minus)
        )));
    }
    // rotate: the largest displacement component real and positive, modulus `amplitude`
    let range = if M::N2 > 0 { 0..M::N2 } else { 0..n };
    let k = range
        .max_by(|&i, &j| re[i].hypot(im[i]).total_cmp(&re[j].hypot(im[j])))
        .expect("n ≥ 1");
    let modulus = re[k].hypot(im[k]);
    if !(modulus.is_finite() && modulus > 0.0) {
        return Err(Error::analysis(format!(
            "{}: the Hopf mode has no displacement component",
            M::NAME
        )));
    }
    // v · conj(v_k)/|v_k| · a/|v_k|
    let (cr, ci) = (re[k] / modulus, -im[k] / modulus);
    let f = amplitude / modulus;
    let vr: Vec<f64> = (0..n).map(|i| f * (re[i] * cr - im[i] * ci)).collect();
    let vi: Vec<f64> = (0..n).map(|i| f * (re[i] * ci + im[i] * cr)).collect();
    Ok((vr, vi))
}

fn neg_of(v: &[f64]) -> Vec<f64> {
    v.iter().map(|x| -x).collect()
}

/// Keeps the last row of a time history (its columns the state components).
struct LastRow {
    row: Vec<f64>,
}

impl RowSink for LastRow {
    fn begin(&mut self, _: &[(String, String)]) -> Result<()> {
        Ok(())
    }
    fn row(&mut self, _: f64, values: &[f64]) -> Result<()> {
        self.row.clear();
        self.row.extend_from_slice(values);
        Ok(())
    }
    fn finish(&mut self) -> Result<()> {
        Ok(())
    }
}

/// The settled limit cycle of a time history at `p` (`req` with its start and step; the
/// columns are set to the state): the last state and the period of the limit cycle
/// `simulate` detects in the model's signal. Fails, with the run's growth rate and amplitude,
/// when the run does not settle on one.
pub fn orbit_from_simulation<M: Model>(
    p: &M::Params,
    value: f64,
    req: &SimRequest,
    progress: &dyn Progress,
) -> Result<OrbitStart> {
    let mut req = req.clone();
    req.outputs = Some(state_names::<M>());
    let mut sink = LastRow { row: Vec::new() };
    let sim = crate::simulate::simulate::<M>(p, &req, &mut sink, progress, false)?;
    let s = &sim.summary;
    if let Some(why) = &s.stopped {
        return Err(Error::analysis(format!(
            "{}: the time history for the cycle start stopped early: {why}",
            M::NAME
        )));
    }
    let Some(lc) = s.limit_cycle else {
        let start = match &req.start {
            Start::ModeAmplitude(a) => format!(" from the mode amplitude {a}"),
            _ => String::new(),
        };
        return Err(Error::analysis(msg![
            format!(
                "{}: the time history of {} s{start} did not settle on a limit cycle (growth \
                 rate {:.4} 1/s, amplitude {:.4e} of `{}` at the end): no orbit to start from; \
                 a longer run (",
                M::NAME,
                number_text(req.t_end),
                s.growth_rate,
                s.signal_amplitude,
                sim.spectrum.signal
            ),
            Ref::TEnd,
            ") or a larger start (",
            Ref::Amplitude,
            ") may reach one"
        ]));
    };
    if sink.row.len() != M::N_STATE || !(lc.freq_hz.is_finite() && lc.freq_hz > 0.0) {
        return Err(Error::analysis(format!(
            "{}: the time history gave no final state or period",
            M::NAME
        )));
    }
    Ok(OrbitStart {
        value,
        state: sink.row,
        period: 1.0 / lc.freq_hz,
    })
}
