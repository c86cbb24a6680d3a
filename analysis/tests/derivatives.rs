//! The exact derivatives of the continuation ([`squeal_analysis::derivatives::Jets`]) against
//! Richardson-extrapolated central differences (`squeal_testkit::fd`) of the next lower
//! order: the Jacobian J of the residual R, the bilinear form B(a, b) as the derivative of J b
//! along a, the trilinear form C(a, b, c) as the derivative of B(b, c) along a, and the
//! parameter derivatives R_p, (J d)_p as derivatives in the parameter — on the single-wheel
//! model (contact, tire, Coulomb dampers) at random states near its operating point and on
//! the fixtures.

use squeal_analysis::derivatives::Jets;
use squeal_models::SingleWheel;
use squeal_runtime::{Model, ParamSet};
use squeal_testkit::fd::{self, relative_step};
use squeal_testkit::models::{HopfNormalForm, HopfNormalFormParams, TwoRoot};
use squeal_testkit::Rng;

/// `|exact − fd| ≤ rel · scale + roundoff` entry by entry, `scale` the largest |entry| of the
/// row in either.
fn assert_close(what: &str, exact: &[f64], jac: &fd::FdJacobian, rel: f64) {
    let (rows, cols) = (jac.rows, jac.cols);
    assert_eq!(exact.len(), rows * cols);
    for i in 0..rows {
        let scale = (0..cols)
            .map(|j| exact[i * cols + j].abs().max(jac.get(i, j).abs()))
            .fold(0.0, f64::max);
        for j in 0..cols {
            let (e, f) = (exact[i * cols + j], jac.get(i, j));
            assert!(
                (e - f).abs() <= rel * scale + jac.roundoff(i, j),
                "{what} ({i}, {j}): exact {e:e} vs finite differences {f:e} (row scale {scale:e})"
            );
        }
    }
}

/// A state near the operating point `s0`: displacements and rates moved by `scale` times a
/// random factor of their typical size.
fn near<M: Model>(s0: &[f64], rng: &mut Rng, scale: f64) -> Vec<f64> {
    s0.iter()
        .enumerate()
        .map(|(i, &v)| {
            let typical = if i < M::N2 {
                v.abs().max(1e-4)
            } else if i < 2 * M::N2 {
                0.1
            } else {
                v.abs().max(1.0)
            };
            v + scale * typical * rng.range(-1.0, 1.0)
        })
        .collect()
}

fn check_forms<M: Model>(p: M::Params, states: &[Vec<f64>], rng: &mut Rng) {
    let n = M::N_STATE;
    let mut jets = Jets::<M>::new(p).unwrap();
    for s in states {
        // J against differences of R
        let mut jac = vec![0.0; n * n];
        jets.jacobian(s, &mut jac);
        let mut j2 = jets_clone::<M>(&jets);
        let fdj = fd::jacobian(
            |x, out| j2.residual(x, out),
            s,
            n,
            relative_step(1e-5, 1e-4),
        );
        assert_close(&format!("{} J", M::NAME), &jac, &fdj, 1e-6);
        let dir = |rng: &mut Rng| -> Vec<f64> { near::<M>(&vec![0.0; n], rng, 1.0) };
        let (a, b, c) = (dir(rng), dir(rng), dir(rng));
        // B(a, b) against the derivative of J b along a
        let mut bab = vec![0.0; n];
        jets.bilinear(s, &a, &b, &mut bab);
        let mut j3 = jets_clone::<M>(&jets);
        let fdb = fd::jacobian(
            |t, out| {
                let x: Vec<f64> = s.iter().zip(&a).map(|(x, d)| x + t[0] * d).collect();
                j3.jac_times(&x, &b, out)
            },
            &[0.0],
            n,
            relative_step(1e-5, 1.0),
        );
        assert_close(&format!("{} B", M::NAME), &bab, &fdb, 1e-6);
        // the column form B(e_j, v) of jac_and_bilinear equals B and its J the Jacobian (to
        // rounding: the hyper-dual arithmetic orders some products differently)
        let (mut jj, mut h) = (vec![0.0; n * n], vec![0.0; n * n]);
        jets.jac_and_bilinear(s, &b, &mut jj, &mut h);
        for (x, y) in jj.iter().zip(&jac) {
            assert!((x - y).abs() <= 1e-14 * x.abs().max(y.abs()), "{x} vs {y}");
        }
        for j in (0..n).step_by(3) {
            let mut e = vec![0.0; n];
            e[j] = 1.0;
            let mut col = vec![0.0; n];
            jets.bilinear(s, &e, &b, &mut col);
            for i in 0..n {
                assert!((h[i * n + j] - col[i]).abs() <= 1e-12 * col[i].abs().max(1e-300));
            }
        }
        // C(a, b, c) against the derivative of B(b, c) along a
        let mut cabc = vec![0.0; n];
        jets.trilinear(s, &a, &b, &c, &mut cabc);
        let mut j4 = jets_clone::<M>(&jets);
        let fdc = fd::jacobian(
            |t, out| {
                let x: Vec<f64> = s.iter().zip(&a).map(|(x, d)| x + t[0] * d).collect();
                j4.bilinear(&x, &b, &c, out)
            },
            &[0.0],
            n,
            relative_step(1e-4, 1.0),
        );
        assert_close(&format!("{} C", M::NAME), &cabc, &fdc, 1e-5);
        // symmetry of the forms
        let mut bba = vec![0.0; n];
        jets.bilinear(s, &b, &a, &mut bba);
        let mut cbca = vec![0.0; n];
        jets.trilinear(s, &b, &c, &a, &mut cbca);
        for i in 0..n {
            assert!((bab[i] - bba[i]).abs() <= 1e-12 * bab[i].abs().max(1e-300));
            assert!((cabc[i] - cbca[i]).abs() <= 1e-12 * cabc[i].abs().max(1e-300));
        }
    }
}

fn jets_clone<M: Model>(j: &Jets<M>) -> Jets<M> {
    Jets::<M>::new(j.params().clone()).unwrap()
}

fn check_params<M: Model>(p: M::Params, s: &[f64], names: &[&str], rng: &mut Rng) {
    let n = M::N_STATE;
    let mut jets = Jets::<M>::new(p.clone()).unwrap();
    let d = near::<M>(&vec![0.0; n], rng, 1.0);
    for name in names {
        let v = squeal_analysis::derivatives::param_value(&p, name);
        let mut rp = vec![0.0; n];
        let mut jp = vec![vec![0.0; n]];
        let mut ep = vec![vec![0.0; n]];
        jets.param_derivatives(name, s, &[&d], &mut rp, &mut jp, &mut ep)
            .unwrap();
        let mut other = Jets::<M>::new(p.clone()).unwrap();
        let fd_r = fd::jacobian(
            |t, out| {
                other.set_param(name, t[0]).unwrap();
                other.residual(s, out);
            },
            &[v],
            n,
            relative_step(1e-5, 1e-3),
        );
        assert_close(&format!("{} R_{name}", M::NAME), &rp, &fd_r, 1e-6);
        let fd_j = fd::jacobian(
            |t, out| {
                other.set_param(name, t[0]).unwrap();
                other.jac_times(s, &d, out);
            },
            &[v],
            n,
            relative_step(1e-5, 1e-3),
        );
        assert_close(&format!("{} (J d)_{name}", M::NAME), &jp[0], &fd_j, 1e-6);
        let fd_e = fd::jacobian(
            |t, out| {
                other.set_param(name, t[0]).unwrap();
                other.mass_times(&d, out);
            },
            &[v],
            n,
            relative_step(1e-5, 1e-3),
        );
        assert_close(&format!("{} E_{name} d", M::NAME), &ep[0], &fd_e, 1e-6);
    }
}

#[test]
fn single_wheel_jets_equal_finite_differences() {
    let mut rng = Rng(7);
    let study = squeal_analysis::Study::<SingleWheel>::defaults().unwrap();
    let op = study.operating_points().unwrap().remove(0);
    let s0: Vec<f64> = op.state.iter().map(|(_, v)| *v).collect();
    let states: Vec<Vec<f64>> = (0..3)
        .map(|_| near::<SingleWheel>(&s0, &mut rng, 0.3))
        .collect();
    // with the equivalent Coulomb dampers on, so that those terms count too
    let mut p = study.params().clone();
    for (name, v) in [("C_eq_xs", 15.0), ("C_eq_theta", 400.0), ("C_eq_xr", 5.0)] {
        *p.get_mut(name).unwrap() = v;
    }
    check_forms::<SingleWheel>(p.clone(), &states, &mut rng);
    check_params::<SingleWheel>(
        p,
        &states[0],
        &["P_net", "mu_brk", "K3", "W", "m_s", "R_o"],
        &mut rng,
    );
}

#[test]
fn fixture_jets_equal_finite_differences() {
    let mut rng = Rng(11);
    let p = HopfNormalFormParams {
        f20: 0.7,
        g11: -0.4,
        c_w: 1.2,
        d_w: 0.5,
        ..Default::default()
    };
    let states: Vec<Vec<f64>> = (0..3)
        .map(|_| (0..3).map(|_| rng.range(-0.5, 0.5)).collect())
        .collect();
    check_forms::<HopfNormalForm>(p.clone(), &states, &mut rng);
    check_params::<HopfNormalForm>(p, &states[1], &["mu", "a", "omega"], &mut rng);
    let tp = <TwoRoot as Model>::Params::default();
    let mut s0 = vec![0.0; TwoRoot::N_STATE];
    TwoRoot::initial_state(&tp, &mut s0);
    let states: Vec<Vec<f64>> = (0..2)
        .map(|_| near::<TwoRoot>(&s0, &mut rng, 0.5))
        .collect();
    check_forms::<TwoRoot>(tp.clone(), &states, &mut rng);
    check_params::<TwoRoot>(tp, &states[0], &["P", "kap", "m1"], &mut rng);
    let _ = HopfNormalFormParams::info();
}
