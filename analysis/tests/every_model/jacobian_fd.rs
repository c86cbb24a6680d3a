//! For every model of the registry, the dual-number Jacobian of `forces`/`rate` (both regimes)
//! equals central finite differences (Richardson-extrapolated) at random states and randomly
//! perturbed parameter sets.
//!
//! The Jacobian is computed here directly with `num_dual::Dual64` directional passes over
//! `Model::forces`, one pass per state component.

use num_dual::Dual64;
use squeal_models::{with_model, ModelVisitor, MODELS};
use squeal_runtime::{Model, Regime};
use squeal_testkit::fd::{self, relative_step};
use squeal_testkit::random::{random_params, random_state};
use squeal_testkit::Rng;

/// `[force; rate]` at a state, f64.
fn rhs<M: Model>(p: &M::Params, regime: Regime, s: &[f64]) -> Vec<f64> {
    let mut f = vec![0.0; M::N2];
    let mut r = vec![0.0; M::N1];
    M::forces(p, regime, s, &mut f, &mut r);
    f.extend(r);
    f
}

/// Dual-number Jacobian, row-major (N2 + N1) × N_STATE.
fn jacobian_dual<M: Model>(p: &M::Params, regime: Regime, s: &[f64]) -> Vec<f64> {
    let (nr, nc) = (M::N2 + M::N1, M::N_STATE);
    let mut jac = vec![0.0; nr * nc];
    let mut f = vec![Dual64::from(0.0); M::N2];
    let mut r = vec![Dual64::from(0.0); M::N1];
    for j in 0..nc {
        let sd: Vec<Dual64> = s
            .iter()
            .enumerate()
            .map(|(k, &v)| Dual64::new(v, if k == j { 1.0 } else { 0.0 }))
            .collect();
        M::forces(p, regime, &sd, &mut f, &mut r);
        for (i, v) in f.iter().chain(r.iter()).enumerate() {
            jac[i * nc + j] = v.eps;
        }
    }
    jac
}

struct FdCheck {
    seed: u64,
    states: usize,
}

impl ModelVisitor for FdCheck {
    /// (entries compared, largest relative error)
    type Output = (usize, f64);
    fn visit<M: Model>(self) -> (usize, f64) {
        let mut rng = Rng(self.seed);
        let (nr, nc) = (M::N2 + M::N1, M::N_STATE);
        let mut compared = 0;
        let mut worst: f64 = 0.0;
        for _ in 0..self.states {
            let p: M::Params = random_params(&mut rng);
            let s = random_state::<M>(&p, &mut rng);
            for regime in [Regime::Linearized, Regime::Nonlinear] {
                let jd = jacobian_dual::<M>(&p, regime, &s);
                let row_max: Vec<f64> = (0..nr)
                    .map(|i| (0..nc).map(|j| jd[i * nc + j].abs()).fold(0.0, f64::max))
                    .collect();
                let jfd = fd::jacobian(
                    |x, out| out.copy_from_slice(&rhs::<M>(&p, regime, x)),
                    &s,
                    nr,
                    relative_step(1e-4, 1e-2),
                );
                for j in 0..nc {
                    for i in 0..nr {
                        let fd = jfd.get(i, j);
                        let dual = jd[i * nc + j];
                        // round-off of the difference quotients, and a floor relative to the row
                        let roundoff = jfd.roundoff(i, j);
                        let floor = 1e-10 * row_max[i];
                        let err = (dual - fd).abs();
                        assert!(
                            err <= 1e-6 * dual.abs() + roundoff + floor,
                            "{} {:?}: ∂F[{i}]/∂s[{j}] dual {dual:e} vs FD {fd:e} (state {s:?})",
                            M::NAME,
                            regime
                        );
                        // entries where round-off cannot hide an error: relative 1e-6 alone
                        if roundoff + floor <= 1e-7 * dual.abs() {
                            compared += 1;
                            worst = worst.max(err / dual.abs());
                        }
                    }
                }
            }
        }
        (compared, worst)
    }
}

#[test]
fn dual_jacobian_equals_finite_differences_for_every_model() {
    assert!(MODELS.len() >= 2);
    for (k, (name, _)) in MODELS.iter().enumerate() {
        let (compared, worst) = with_model(
            name,
            FdCheck {
                seed: 1000 + k as u64,
                states: 120,
            },
        )
        .expect("registered model");
        eprintln!("{name}: {compared} Jacobian entries compared, worst relative error {worst:e}");
        // every model has non-trivial Jacobian entries that are actually compared
        assert!(compared >= 120, "{name}: only {compared} entries compared");
        assert!(worst <= 1e-6);
    }
}

/// `Model::forces_prepared` (the Workspace's hot path, parameter-only constants computed once by
/// `Model::prepare`) gives the same bits as `Model::forces`, in f64 and in dual numbers.
struct PreparedCheck {
    seed: u64,
    states: usize,
}

impl ModelVisitor for PreparedCheck {
    /// number of prepared constants of the model
    type Output = usize;
    fn visit<M: Model>(self) -> usize {
        let mut rng = Rng(self.seed);
        let mut n_prepared = 0;
        for _ in 0..self.states {
            let p: M::Params = random_params(&mut rng);
            let c = M::prepare(&p);
            n_prepared = c.len();
            let s = random_state::<M>(&p, &mut rng);
            let j = (rng.uniform() * M::N_STATE as f64) as usize;
            let sd: Vec<Dual64> = s
                .iter()
                .enumerate()
                .map(|(k, &v)| Dual64::new(v, if k == j { 1.0 } else { 0.0 }))
                .collect();
            for regime in [Regime::Linearized, Regime::Nonlinear] {
                let (mut f, mut r) = (vec![0.0; M::N2], vec![0.0; M::N1]);
                let (mut fp, mut rp) = (vec![1.0; M::N2], vec![1.0; M::N1]);
                M::forces(&p, regime, &s, &mut f, &mut r);
                M::forces_prepared(&p, &c, regime, &s, &mut fp, &mut rp);
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(&f), bits(&fp), "{} {regime:?} forces", M::NAME);
                assert_eq!(bits(&r), bits(&rp), "{} {regime:?} rates", M::NAME);
                let z = Dual64::from(0.0);
                let (mut fd, mut rd) = (vec![z; M::N2], vec![z; M::N1]);
                let (mut fdp, mut rdp) = (vec![z; M::N2], vec![z; M::N1]);
                M::forces(&p, regime, &sd, &mut fd, &mut rd);
                M::forces_prepared(&p, &c, regime, &sd, &mut fdp, &mut rdp);
                let dbits = |v: &[Dual64]| {
                    v.iter()
                        .map(|x| (x.re.to_bits(), x.eps.to_bits()))
                        .collect::<Vec<_>>()
                };
                assert_eq!(
                    dbits(&fd),
                    dbits(&fdp),
                    "{} {regime:?} dual forces",
                    M::NAME
                );
                assert_eq!(dbits(&rd), dbits(&rdp), "{} {regime:?} dual rates", M::NAME);
            }
        }
        n_prepared
    }
}

#[test]
fn prepared_forces_equal_forces_bit_for_bit_for_every_model() {
    for (k, (name, _)) in MODELS.iter().enumerate() {
        let n = with_model(
            name,
            PreparedCheck {
                seed: 2000 + k as u64,
                states: 60,
            },
        )
        .expect("registered model");
        eprintln!("{name}: {n} prepared constants");
        // the contact models hoist their annulus coefficients (Eqs. 11-13) and K/C entries
        if name.contains("wheel") {
            assert!(n >= 20, "{name}: only {n} prepared constants");
        }
    }
}
