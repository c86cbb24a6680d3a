//! Checks of the exact parameter derivatives of a compiled model against its own f64 code and
//! against central finite differences (runtime/src/jacobian/param_derivative.rs;
//! analysis/tests/every_model/param_derivative.rs and runtime/tests/param_derivative.rs use them):
//!
//! * [`check_values`] — with the parameters' own values, `forces_params` and
//!   `mass_matrix_params` give the bits of `forces` and `mass_matrix` in f64 (±0 aside); in
//!   `Dual64` real parts and state derivatives within rounding of `forces`' (num-dual divides by
//!   a dual through its reciprocal);
//! * [`check_fd`] — `Workspace::param_jacobian` (and `param_derivative`) against
//!   Richardson-extrapolated central differences of `Workspace::rhs` over each differentiable
//!   parameter;
//! * [`check_state_matrix_fd`] — `Workspace::state_matrix_param_derivative` against central
//!   differences of `A(s + δs·(p − p₀), p) u` (the state matrix along a moving state).
//!
//! The floor of the comparisons: entries are compared as the change per relative change of
//! the parameter, `p̃_k ∂/∂p_k` with `p̃_k = max(|p_k|, h_k)`; an entry below 1e-9 of its row's
//! largest such value is compared against that floor instead of itself, and the difference
//! quotients' round-off bound (`FdJacobian::roundoff`) is added. Relative error ≤ 1e-6 above it.

use crate::fd;
use crate::Rng;
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::num_dual::Dual64;
use squeal_runtime::{Model, ParamSet, Regime};

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// `forces_params` with the parameters' values equals `forces`; `mass_matrix_params` equals
/// `mass_matrix`.
pub fn check_values<M: Model>(p: &M::Params, s: &[f64], rng: &mut Rng) {
    let pv = p.values();
    assert_eq!(pv.len(), M::Params::info().len());
    for (v, i) in pv.iter().zip(M::Params::info()) {
        assert_eq!(Some(*v), p.get(i.name), "{}: values() order", M::NAME);
    }
    for regime in [Regime::Linearized, Regime::Nonlinear] {
        let (mut f, mut r) = (vec![0.0; M::N2], vec![0.0; M::N1]);
        let (mut fp, mut rp) = (vec![1.0; M::N2], vec![1.0; M::N1]);
        M::forces(p, regime, s, &mut f, &mut r);
        M::forces_params::<f64>(p, &pv, regime, s, &mut fp, &mut rp);
        // ±0 compare equal (a skipped zero product is +0, the product itself may be −0)
        let same = |a: &[f64], b: &[f64]| {
            a.iter()
                .zip(b)
                .all(|(x, y)| x == y || x.to_bits() == y.to_bits())
        };
        assert!(
            same(&f, &fp),
            "{} {regime:?}: forces {f:?} vs forces_params {fp:?}",
            M::NAME
        );
        assert!(
            same(&r, &rp),
            "{} {regime:?}: rates {r:?} vs {rp:?}",
            M::NAME
        );
        // dual numbers: the real parts are the same bits, state derivatives within rounding
        let j = (rng.uniform() * M::N_STATE as f64) as usize;
        let sd: Vec<Dual64> = s
            .iter()
            .enumerate()
            .map(|(k, &v)| Dual64::new(v, if k == j { 1.0 } else { 0.0 }))
            .collect();
        let pd: Vec<Dual64> = pv.iter().map(|&v| Dual64::from(v)).collect();
        let z = Dual64::from(0.0);
        let (mut fd, mut rd) = (vec![z; M::N2], vec![z; M::N1]);
        let (mut fdp, mut rdp) = (vec![z; M::N2], vec![z; M::N1]);
        M::forces(p, regime, &sd, &mut fd, &mut rd);
        M::forces_params(p, &pd, regime, &sd, &mut fdp, &mut rdp);
        for (a, b) in fd.iter().chain(&rd).zip(fdp.iter().chain(&rdp)) {
            // num-dual divides a dual by a dual through the reciprocal of the divisor's real
            // part, where f64 code divides: real parts within rounding
            assert!(
                (a.re - b.re).abs() <= 1e-13 * a.re.abs().max(b.re.abs()) + 1e-300,
                "{} {regime:?}: {} vs {}",
                M::NAME,
                a.re,
                b.re
            );
            assert!(
                (a.eps - b.eps).abs() <= 1e-12 * a.eps.abs().max(b.eps.abs()) + 1e-300,
                "{} {regime:?}: ∂/∂s[{j}] {} vs {}",
                M::NAME,
                a.eps,
                b.eps
            );
        }
    }
    let n2 = M::N2;
    let mut m = vec![0.0; n2 * n2];
    let mut mp = vec![1.0; n2 * n2];
    M::mass_matrix(p, &mut m);
    M::mass_matrix_params::<f64>(p, &pv, &mut mp);
    assert_eq!(bits(&m), bits(&mp), "{}: mass_matrix_params", M::NAME);
}

/// Finite-difference step of a parameter of value `v`.
pub fn step(v: f64) -> f64 {
    if v == 0.0 {
        1e-4
    } else {
        1e-4 * v.abs()
    }
}

/// `param_jacobian` (and `param_derivative`, column by column) against central differences of
/// `rhs` over the differentiable parameters. Returns (entries compared, largest relative error).
pub fn check_fd<M: Model>(p: &M::Params, s: &[f64], regime: Regime) -> (usize, f64) {
    let n = M::N_STATE;
    let ks = M::Params::differentiable();
    let nc = ks.len();
    let info = M::Params::info();
    let mut ws = Workspace::<M>::new(p.clone()).expect("valid masses");
    let mut exact = vec![0.0; n * nc];
    ws.param_jacobian(regime, s, &ks, &mut exact);
    // the single-parameter form gives the same column
    let mut col = vec![0.0; n];
    for (c, &k) in ks.iter().enumerate().step_by(7) {
        ws.param_derivative(regime, s, k, &mut col);
        for i in 0..n {
            assert_eq!(col[i], exact[i * nc + c], "{}", M::NAME);
        }
    }
    let x0: Vec<f64> = ks.iter().map(|&k| p.get(info[k].name).unwrap()).collect();
    let jfd = fd::jacobian(
        |x, out| {
            let mut q = p.clone();
            for (&k, &v) in ks.iter().zip(x) {
                *q.get_mut(info[k].name).unwrap() = v;
            }
            let mut w = Workspace::<M>::new(q).expect("valid masses");
            w.rhs(regime, s, out);
        },
        &x0,
        n,
        |_, v| step(v),
    );
    let scale: Vec<f64> = x0.iter().map(|&v| v.abs().max(step(v))).collect();
    let mut compared = 0;
    let mut worst: f64 = 0.0;
    for i in 0..n {
        let row_max = (0..nc)
            .map(|c| (exact[i * nc + c] * scale[c]).abs())
            .fold(0.0, f64::max);
        let floor = 1e-9 * row_max;
        for c in 0..nc {
            let (e, f) = (exact[i * nc + c] * scale[c], jfd.get(i, c) * scale[c]);
            let roundoff = jfd.roundoff(i, c) * scale[c];
            let err = (e - f).abs();
            assert!(
                err <= 1e-6 * e.abs().max(floor) + roundoff,
                "{} {regime:?}: p·∂f[{i}]/∂{} exact {e:e} vs FD {f:e} (floor {floor:e}, round-off {roundoff:e})",
                M::NAME,
                info[ks[c]].name
            );
            if e.abs() > floor && roundoff <= 1e-7 * e.abs() {
                compared += 1;
                worst = worst.max(err / e.abs());
            }
        }
    }
    (compared, worst)
}

/// `state_matrix_param_derivative` at `s` along random directions `u` and random state shifts
/// `δs` against central differences of `A(s + δs_k (p_k − p₀_k), p) u` over each differentiable
/// parameter (the shifts scaled to move each state component by about its own size per
/// relative change of the parameter). Returns (entries compared, largest relative error).
pub fn check_state_matrix_fd<M: Model>(
    p: &M::Params,
    s: &[f64],
    regime: Regime,
    rng: &mut Rng,
) -> (usize, f64) {
    let n = M::N_STATE;
    let ks = M::Params::differentiable();
    let nc = ks.len();
    let info = M::Params::info();
    let nu = 3;
    let us: Vec<f64> = (0..nu * n).map(|_| rng.range(-1.0, 1.0)).collect();
    let x0: Vec<f64> = ks.iter().map(|&k| p.get(info[k].name).unwrap()).collect();
    let scale: Vec<f64> = x0.iter().map(|&v| v.abs().max(step(v))).collect();
    let mut ds = vec![0.0; nc * n];
    for c in 0..nc {
        for i in 0..n {
            ds[c * n + i] = rng.range(-0.1, 0.1) * (s[i].abs() + 1e-3) / scale[c];
        }
    }
    let mut ws = Workspace::<M>::new(p.clone()).expect("valid masses");
    let mut exact = vec![0.0; nc * nu * n];
    ws.state_matrix_param_derivative(regime, s, &us, &ks, &ds, &mut exact);
    // rows: (direction j, component i); columns: parameters
    let rows = nu * n;
    let jfd = fd::jacobian(
        |x, out| {
            let mut q = p.clone();
            let mut st = s.to_vec();
            for (c, (&k, &v)) in ks.iter().zip(x).enumerate() {
                *q.get_mut(info[k].name).unwrap() = v;
                for i in 0..n {
                    st[i] += ds[c * n + i] * (v - x0[c]);
                }
            }
            let mut w = Workspace::<M>::new(q).expect("valid masses");
            let mut a = vec![0.0; n * n];
            w.jacobian(regime, &st, &mut a).expect("lengths");
            for j in 0..nu {
                for i in 0..n {
                    out[j * n + i] = (0..n).map(|l| a[i * n + l] * us[j * n + l]).sum();
                }
            }
        },
        &x0,
        rows,
        |_, v| step(v),
    );
    let mut compared = 0;
    let mut worst: f64 = 0.0;
    for r in 0..rows {
        let (j, i) = (r / n, r % n);
        let at = |c: usize| exact[(c * nu + j) * n + i] * scale[c];
        let row_max = (0..nc).map(|c| at(c).abs()).fold(0.0, f64::max);
        let floor = 1e-9 * row_max;
        for c in 0..nc {
            let (e, f) = (at(c), jfd.get(r, c) * scale[c]);
            let roundoff = jfd.roundoff(r, c) * scale[c];
            let err = (e - f).abs();
            assert!(
                err <= 1e-6 * e.abs().max(floor) + roundoff,
                "{} {regime:?}: p·d(A u_{j})[{i}]/d{} exact {e:e} vs FD {f:e} (floor {floor:e}, round-off {roundoff:e})",
                M::NAME,
                info[ks[c]].name
            );
            if e.abs() > floor && roundoff <= 1e-7 * e.abs() {
                compared += 1;
                worst = worst.max(err / e.abs());
            }
        }
    }
    (compared, worst)
}
