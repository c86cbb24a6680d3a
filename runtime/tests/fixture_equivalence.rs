//! The DSL fixture models of squeal-testkit are the hand-written models of `common` (forces,
//! exact Jacobians, K, C, M, initial states, parameters, validation, contact compression).

mod common;

use squeal_runtime::num_dual::Dual64;
use squeal_runtime::{Model, ParamSet, Regime};
use squeal_testkit::{models, Rng};

fn rel_close(a: f64, b: f64, scale: f64) -> bool {
    (a - b).abs() <= 1e-13 * scale.max(a.abs()).max(b.abs()) || a == b
}

fn eval<M: Model>(p: &M::Params, regime: Regime, s: &[f64], j: usize) -> (Vec<f64>, Vec<f64>) {
    let sd: Vec<Dual64> = s
        .iter()
        .enumerate()
        .map(|(k, &v)| Dual64::new(v, if k == j { 1.0 } else { 0.0 }))
        .collect();
    let z = Dual64::from(0.0);
    let (mut f, mut r) = (vec![z; M::N2], vec![z; M::N1]);
    M::forces(p, regime, &sd, &mut f, &mut r);
    let mut fp = vec![z; M::N2 + M::N1];
    let (a, b) = fp.split_at_mut(M::N2);
    M::forces_prepared(p, &M::prepare(p), regime, &sd, a, b);
    let all: Vec<Dual64> = f.into_iter().chain(r).collect();
    for (x, y) in all.iter().zip(&fp) {
        let bits = |d: &Dual64| (d.re.to_bits(), d.eps.to_bits());
        assert_eq!(bits(x), bits(y), "{} prepared", M::NAME);
    }
    (
        all.iter().map(|d| d.re).collect(),
        all.iter().map(|d| d.eps).collect(),
    )
}

fn compare<A: Model, B: Model>(seed: u64, cases: usize) {
    assert_eq!((A::NAME, A::N2, A::N1), (B::NAME, B::N2, B::N1));
    assert_eq!(A::DOC, B::DOC);
    let (ia, ib) = (A::Params::info(), B::Params::info());
    assert_eq!(ia.len(), ib.len(), "{}", A::NAME);
    for (x, y) in ia.iter().zip(ib) {
        assert_eq!(
            (x.name, x.unit, x.doc, x.default, x.constraint),
            (y.name, y.unit, y.doc, y.default, y.constraint)
        );
    }
    for (x, y) in A::dofs().iter().zip(B::dofs()) {
        assert_eq!(
            (x.name, x.kind, x.unit),
            (y.name, y.kind, y.unit),
            "{}",
            A::NAME
        );
        if !x.doc.is_empty() {
            assert_eq!(x.doc, y.doc);
        }
    }
    let mut rng = Rng(seed);
    let n = A::N_STATE;
    let (n2, rows) = (A::N2, A::N2 + A::N1);
    let mut compared = 0;
    for case in 0..cases {
        // parameters: random, valid or not: validation must agree
        let (mut pa, mut pb) = (A::Params::default(), B::Params::default());
        for info in ia {
            let v = info.default * rng.range(-0.2, 2.0);
            *pa.get_mut(info.name).unwrap() = v;
            *pb.get_mut(info.name).unwrap() = v;
        }
        assert_eq!(pa.validate().is_ok(), pb.validate().is_ok(), "{pa:?}");
        // then the defaults, or each parameter scaled by 0.5 .. 2 (valid ones only)
        let (mut pa, mut pb) = (A::Params::default(), B::Params::default());
        if case > 0 {
            for info in ia {
                let v = info.default * rng.range(0.5, 2.0);
                *pa.get_mut(info.name).unwrap() = v;
                *pb.get_mut(info.name).unwrap() = v;
            }
        }
        assert_eq!(pa.validate().is_ok(), pb.validate().is_ok(), "{pa:?}");
        if pa.validate().is_err() {
            continue;
        }
        let mat = |f: fn(&A::Params, &mut [f64]), g: fn(&B::Params, &mut [f64]), len: usize| {
            let (mut x, mut y) = (vec![0.0; len], vec![0.0; len]);
            f(&pa, &mut x);
            g(&pb, &mut y);
            let scale = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for (u, v) in x.iter().zip(&y) {
                assert!(rel_close(*u, *v, scale), "{}: {x:?} vs {y:?}", A::NAME);
            }
        };
        mat(A::mass_diag, B::mass_diag, n2);
        mat(A::stiffness_matrix, B::stiffness_matrix, n2 * n2);
        mat(A::damping_matrix, B::damping_matrix, n2 * n2);
        mat(A::initial_state, B::initial_state, n);
        let mut s = vec![0.0; n];
        A::initial_state(&pa, &mut s);
        for v in s.iter_mut() {
            *v += rng.range(-1.0, 1.0) * 10f64.powf(rng.range(-4.0, 0.0));
        }
        assert_eq!(
            A::min_contact_compression(&pa, &s),
            B::min_contact_compression(&pb, &s),
            "{}",
            A::NAME
        );
        for regime in [Regime::Linearized, Regime::Nonlinear] {
            let mut row_scale = vec![0.0f64; rows];
            let mut ja = vec![0.0; rows * n];
            let mut jb = vec![0.0; rows * n];
            let mut fa0 = Vec::new();
            for j in 0..n {
                let (fa, da) = eval::<A>(&pa, regime, &s, j);
                let (fb, db) = eval::<B>(&pb, regime, &s, j);
                for i in 0..rows {
                    assert!(
                        rel_close(fa[i], fb[i], 0.0),
                        "{} {regime:?} F[{i}]: {} vs {}",
                        A::NAME,
                        fa[i],
                        fb[i]
                    );
                    ja[i * n + j] = da[i];
                    jb[i * n + j] = db[i];
                    row_scale[i] = row_scale[i].max(da[i].abs());
                }
                fa0 = fa;
            }
            for i in 0..rows {
                for j in 0..n {
                    let (x, y) = (ja[i * n + j], jb[i * n + j]);
                    assert!(
                        rel_close(x, y, row_scale[i]),
                        "{} {regime:?} dF[{i}]/ds[{j}]: {x} vs {y} (F {fa0:?})",
                        A::NAME
                    );
                    compared += 1;
                }
            }
        }
    }
    assert!(compared > 0);
    eprintln!("{}: {compared} Jacobian entries compared", A::NAME);
}

#[test]
fn chain() {
    compare::<common::Chain, models::Chain>(1, 200);
}

#[test]
fn two_root() {
    compare::<common::TwoRoot, models::TwoRoot>(2, 200);
    // the outputs
    let p = models::TwoRootParams::default();
    let s = [0.3, -0.2, 0.5, 0.1, 1.2];
    let mut a = [0.0];
    let mut b = [0.0];
    <common::TwoRoot as Model>::outputs(
        &common::TwoRootParams::default(),
        Regime::Nonlinear,
        &s,
        &mut a,
    );
    models::TwoRoot::outputs(&p, Regime::Nonlinear, &s, &mut b);
    assert_eq!(a, b);
    assert_eq!(
        common::TwoRoot::output_info(),
        models::TwoRoot::output_info()
    );
}

#[test]
fn lag() {
    compare::<common::Lag, models::Lag>(3, 200);
}

#[test]
fn duffing() {
    compare::<common::Duffing, models::Duffing>(4, 200);
}

#[test]
fn chain8() {
    compare::<common::Chain8, models::Chain8>(5, 200);
}
