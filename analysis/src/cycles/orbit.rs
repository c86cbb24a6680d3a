//! One period of a periodic orbit, integrated in f64 with the shooting's own RK4 steps, and what
//! is measured on it: the amplitude of the analysed signal, the range of every state component
//! (the scales of the shooting system), the stiffness along the orbit (which sets the RK4 step),
//! the periodicity defect, and whether the contact separates during the cycle.

use squeal_runtime::integrate::Rk4Buffers;
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::{Model, Regime};

use crate::error::{Error, Result};
use crate::simulate::columns::Col;

/// Samples per period at which the spectral radius of the Jacobian is computed exactly; its
/// largest diagonal entry is taken at every step and where a rate passes zero as well.
pub const SPECTRAL_SAMPLES: usize = 32;

/// What one period of an orbit measures.
#[derive(Debug, Clone, PartialEq)]
pub struct OrbitMeasure {
    /// The analysed signal's largest and smallest value over the period (parabolic
    /// interpolation through the extreme sample and its neighbours).
    pub signal_max: f64,
    pub signal_min: f64,
    /// Mean of the signal over the period (trapezoidal rule on the RK4 steps).
    pub signal_mean: f64,
    /// Smallest and largest value of every state component at the RK4 steps.
    pub min: Vec<f64>,
    pub max: Vec<f64>,
    /// Mean of every state component over the period.
    pub mean: Vec<f64>,
    /// Stiffness along the orbit (1/s): the largest of the spectral radius of the Jacobian of
    /// the regularized equations at [`SPECTRAL_SAMPLES`] points, its largest diagonal entry in
    /// magnitude at every step, and that entry where a rate `q̇_i` passes zero (interpolated
    /// between the steps). A regularized Coulomb term `F_c tanh(v/ε)` is a damper of slope
    /// `F_c/ε` at `v = 0`, on the diagonal, for a time `~ε/|v̇|` that can be shorter than a step.
    pub stiffness: f64,
    /// The state after one period (`φ_T(x0)`).
    pub end: Vec<f64>,
    /// Part of a contact annulus separated during the period (`min_contact_compression < 0`).
    pub rim_separation: bool,
    /// A contact patch separated completely during the period
    /// (`min_peak_contact_compression ≤ 0`).
    pub full_separation: bool,
}

impl OrbitMeasure {
    /// Half the peak-to-peak range of the signal.
    pub fn amplitude(&self) -> f64 {
        0.5 * (self.signal_max - self.signal_min)
    }

    /// Half the range of state component `i`.
    pub fn half_range(&self, i: usize) -> f64 {
        0.5 * (self.max[i] - self.min[i])
    }
}

/// The value of the signal `sig` at `state` (`out`, `ds` scratch of the outputs and the
/// right-hand side).
pub(crate) fn signal_value<M: Model>(
    ws: &mut Workspace<M>,
    sig: Col,
    state: &[f64],
    out: &mut [f64],
    ds: &mut [f64],
) -> f64 {
    match sig {
        Col::State(i) => state[i],
        Col::Output(j) => {
            M::outputs::<f64>(ws.params(), Regime::Nonlinear, state, out);
            out[j]
        }
        Col::Deriv(i) => {
            ws.rhs(Regime::Nonlinear, state, ds);
            ds[i]
        }
    }
}

/// Extreme of a periodic sample sequence through a parabola at the extreme sample `k` and its
/// two neighbours (indices modulo the period).
fn refined(y: &[f64], k: usize, sign: f64) -> f64 {
    let n = y.len();
    let (a, b, c) = (y[(k + n - 1) % n], y[k], y[(k + 1) % n]);
    let curv = sign * (2.0 * b - a - c);
    if curv > 0.0 {
        b + sign * (c - a) * (c - a) / (8.0 * curv)
    } else {
        b
    }
}

/// Integrate one period from `x0` in `steps` RK4 steps of `h` (Regime::Nonlinear) and measure it
/// (module docs). Fails on a non-finite state, naming the step.
pub fn measure<M: Model>(
    ws: &mut Workspace<M>,
    x0: &[f64],
    h: f64,
    steps: u64,
    sig: Col,
) -> Result<OrbitMeasure> {
    let n = M::N_STATE;
    let mut s = x0.to_vec();
    let mut buf = Rk4Buffers::new(n);
    let mut out = vec![0.0; M::output_info().len()];
    let mut ds = vec![0.0; n];
    let mut jac = vec![0.0; n * n];
    let mut eig = squeal_runtime::eigen::EigenWorkspace::new(n);
    let (mut min, mut max) = (x0.to_vec(), x0.to_vec());
    let mut sum = vec![0.0; n];
    let mut signal = Vec::with_capacity(steps as usize);
    let mut stiffness = 0.0f64;
    let (mut rim, mut full) = (false, false);
    let every = (steps / SPECTRAL_SAMPLES as u64).max(1);
    let n2 = M::N2;
    let mut before = vec![0.0; n];
    let mut crossing = vec![0.0; n];
    let diagonal = |jac: &[f64]| (0..n).map(|i| jac[i * n + i].abs()).fold(0.0f64, f64::max);
    for k in 0..steps {
        // the sample at step k (t = k h), before the step
        signal.push(signal_value(ws, sig, &s, &mut out, &mut ds));
        for i in 0..n {
            min[i] = min[i].min(s[i]);
            max[i] = max[i].max(s[i]);
            sum[i] += s[i];
        }
        if M::min_contact_compression(ws.params(), &s).is_some_and(|c| c < 0.0) {
            rim = true;
        }
        if M::min_peak_contact_compression(ws.params(), &s).is_some_and(|c| c <= 0.0) {
            full = true;
        }
        let jac_err = |e: squeal_runtime::jacobian::EvalError| {
            Error::analysis(format!("{}: Jacobian on the orbit: {e}", M::NAME))
        };
        ws.jacobian(Regime::Nonlinear, &s, &mut jac)
            .map_err(jac_err)?;
        stiffness = stiffness.max(diagonal(&jac));
        if k % every == 0 {
            if let Ok(v) = eig.eigenvalues(&jac, n) {
                stiffness = v.iter().map(|z| z.norm()).fold(stiffness, f64::max);
            }
        }
        before.copy_from_slice(&s);
        buf.step(ws, Regime::Nonlinear, &mut s, h);
        for i in n2..2 * n2 {
            let (a, b) = (before[i], s[i]);
            if (a < 0.0) != (b < 0.0) && a != b {
                let th = a / (a - b);
                for (c, (x, y)) in crossing.iter_mut().zip(before.iter().zip(&s)) {
                    *c = x + th * (y - x);
                }
                ws.jacobian(Regime::Nonlinear, &crossing, &mut jac)
                    .map_err(jac_err)?;
                stiffness = stiffness.max(diagonal(&jac));
            }
        }
        if let Some(i) = s.iter().position(|v| !v.is_finite()) {
            return Err(Error::analysis(format!(
                "{}: the orbit became non-finite at step {} of {steps} (`{}` = {})",
                M::NAME,
                k + 1,
                squeal_runtime::integrate::state_component_name::<M>(i),
                s[i]
            )));
        }
    }
    let (kmax, kmin) = extreme_indices(&signal);
    let count = steps as f64;
    Ok(OrbitMeasure {
        signal_max: refined(&signal, kmax, 1.0),
        signal_min: refined(&signal, kmin, -1.0),
        // the samples at t = 0 .. (N-1) h of a periodic function: the trapezoidal rule
        signal_mean: signal.iter().sum::<f64>() / count,
        mean: sum.iter().map(|v| v / count).collect(),
        min,
        max,
        stiffness,
        end: s,
        rim_separation: rim,
        full_separation: full,
    })
}

/// Indices of the largest and the smallest sample.
fn extreme_indices(y: &[f64]) -> (usize, usize) {
    let (mut imax, mut imin) = (0, 0);
    for (k, &v) in y.iter().enumerate() {
        if v > y[imax] {
            imax = k;
        }
        if v < y[imin] {
            imin = k;
        }
    }
    (imax, imin)
}

/// The states at the `m` segment starts `t = i T/m` of the orbit through `x0`, `steps_per_segment`
/// RK4 steps of `h` apart (row after row, length `m · N_STATE`).
pub fn segment_starts<M: Model>(
    ws: &mut Workspace<M>,
    x0: &[f64],
    h: f64,
    m: usize,
    steps_per_segment: u64,
) -> Result<Vec<f64>> {
    let n = M::N_STATE;
    let mut s = x0.to_vec();
    let mut buf = Rk4Buffers::new(n);
    let mut out = Vec::with_capacity(m * n);
    for _ in 0..m {
        out.extend_from_slice(&s);
        for _ in 0..steps_per_segment {
            buf.step(ws, Regime::Nonlinear, &mut s, h);
        }
        if let Some(i) = s.iter().position(|v| !v.is_finite()) {
            return Err(Error::analysis(format!(
                "{}: the start orbit became non-finite (`{}`)",
                M::NAME,
                squeal_runtime::integrate::state_component_name::<M>(i)
            )));
        }
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parabolic_refinement_finds_the_peak_between_samples() {
        // cos sampled 64 times per period, phase-shifted so that no sample is at the peak
        let n = 64;
        let y: Vec<f64> = (0..n)
            .map(|k| 3.0 * (2.0 * std::f64::consts::PI * (k as f64 + 0.37) / n as f64).cos())
            .collect();
        let (kmax, kmin) = extreme_indices(&y);
        let (hi, lo) = (refined(&y, kmax, 1.0), refined(&y, kmin, -1.0));
        assert!(y[kmax] < 3.0 - 1e-3, "no sample at the peak");
        assert!(
            (hi - 3.0).abs() < 1e-5 && (lo + 3.0).abs() < 1e-5,
            "{hi} {lo}"
        );
        // a flat sequence: the sample itself
        assert_eq!(refined(&[1.0, 1.0, 1.0], 1, 1.0), 1.0);
    }
}
