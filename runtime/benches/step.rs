//! Hot-path costs on a 17-state test model (8 second-order DOFs + 1 first-order state, the size
//! of the single-wheel model): one RHS evaluation, one RK4 step, the exact 17 × 17 Jacobian,
//! and the full "state matrix → eigenvalues" step of a stability-map grid point.
//!
//! Run: `CARGO_TARGET_DIR=… cargo bench -p squeal-runtime --bench step`

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use squeal_runtime::eigen::EigenWorkspace;
use squeal_runtime::equilibrium::{EquilibriumSolver, NewtonOptions};
use squeal_runtime::integrate::Rk4Buffers;
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::linearize::state_matrix_into;
use squeal_runtime::Regime;
use squeal_testkit::models::{Chain8, Chain8Params};

fn bench(c: &mut Criterion) {
    let p = Chain8Params::default();
    let mut solver = EquilibriumSolver::<Chain8>::from_params(p.clone()).unwrap();
    let op = solver.solve_nominal(&NewtonOptions::default()).unwrap();
    let mut ws = Workspace::<Chain8>::new(p).unwrap();
    let mut s = op.state.clone();
    s[8] = 0.1;
    let mut d = vec![0.0; 17];
    let mut g = c.benchmark_group("chain8_17_states");
    g.bench_function("rhs_f64", |b| {
        b.iter(|| {
            ws.rhs(Regime::Nonlinear, black_box(&s), &mut d);
            black_box(d[0])
        })
    });
    let mut buf = Rk4Buffers::new(17);
    let mut st = s.clone();
    g.bench_function("rk4_step", |b| {
        b.iter(|| {
            buf.step(&mut ws, Regime::Nonlinear, &mut st, black_box(1e-9));
            black_box(st[0])
        })
    });
    let mut jac = vec![0.0; 17 * 17];
    g.bench_function("jacobian_dual64_17_passes", |b| {
        b.iter(|| {
            ws.jacobian(Regime::Linearized, black_box(&op.state), &mut jac)
                .unwrap();
            black_box(jac[0])
        })
    });
    // State matrix (Eq. 39) and all its eigenvalues; the spectral radius from them.
    let mut eig = EigenWorkspace::new(17);
    let mut a = vec![0.0; 17 * 17];
    let mut spectrum = |ws: &mut Workspace<Chain8>, state: &[f64]| -> f64 {
        state_matrix_into(ws, state, &mut a).unwrap();
        eig.eigenvalues(&a, 17)
            .unwrap()
            .iter()
            .map(|z| z.norm())
            .fold(0.0, f64::max)
    };
    g.bench_function("state_matrix_and_eigenvalues", |b| {
        b.iter(|| black_box(spectrum(&mut ws, black_box(&op.state))))
    });
    g.bench_function("newton_warm_start_plus_modes", |b| {
        b.iter(|| {
            let o = solver
                .solve_from(black_box(&op.state), &NewtonOptions::default())
                .unwrap();
            black_box(spectrum(&mut ws, &o.state))
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
