//! Cost of the pieces of one multi_stage map point (embedded defaults, P_net = 300 psi,
//! μ_brk = 0.4; 40 second-order DOFs + Ω_w, 81 states), in one run: one
//! right-hand-side evaluation (with M⁻¹ through the Cholesky factor), one full 81 × 81
//! dual-number Jacobian, the operating point (Newton from a neighbouring grid point's solution,
//! as the map continues along a row), the eigenvalues of the state matrix (the runtime's
//! balance + Hessenberg + shifted QR, and nalgebra's real Schur form of the same matrix), and one
//! map point (operating point + state matrix + eigenvalues + least-stable selection).
//! faer's eigenvalues of the same matrix are measured beside the same map point in
//! `bench-eigen/` (outside the workspace, so that faer is no dependency of it).
//!
//! Run: `cargo bench --bench multi_stage -- --warm-up-time 1 --measurement-time 3`

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use squeal_analysis::operating_point::Engine;
use squeal_analysis::Study;
use squeal_models::MultiStage;
use squeal_runtime::eigen::EigenWorkspace;
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::{Model, ParamSet, Regime};

fn bench(c: &mut Criterion) {
    let p = Study::<MultiStage>::defaults()
        .expect("default parameters")
        .params()
        .clone();
    let n = MultiStage::N_STATE;
    let mut engine = Engine::<MultiStage>::new(p.clone()).unwrap();
    let op = engine.find_all().unwrap()[0].clone();
    let mut ws = Workspace::<MultiStage>::new(p.clone()).unwrap();
    let mut ds = vec![0.0; n];
    let mut jac = vec![0.0; n * n];
    // A neighbouring grid point's solution (P_net one 25 psi step lower) as the warm start.
    let mut q = p.clone();
    *q.get_mut("P_net").unwrap() -= 25.0;
    let prev = Engine::<MultiStage>::new(q).unwrap().find_all().unwrap()[0]
        .state
        .clone();

    let mut g = c.benchmark_group("multi_stage");
    g.bench_function("rhs", |b| {
        b.iter(|| {
            ws.rhs(Regime::Nonlinear, black_box(&op.state), &mut ds);
            black_box(ds[0])
        })
    });
    g.bench_function("jacobian_81x81", |b| {
        b.iter(|| {
            ws.jacobian(Regime::Linearized, black_box(&op.state), &mut jac)
                .unwrap();
            black_box(jac[0])
        })
    });
    g.bench_function("operating_point_warm_start", |b| {
        b.iter(|| black_box(engine.continue_from(black_box(&prev)).expect("converges")))
    });
    let mut eig = EigenWorkspace::new(n);
    g.bench_function("eigenvalues_81x81", |b| {
        b.iter(|| black_box(eig.eigenvalues(black_box(&jac), n).unwrap()[0]))
    });
    g.bench_function("eigenvalues_81x81_nalgebra", |b| {
        b.iter(|| {
            let m = nalgebra::DMatrix::from_row_slice(n, n, black_box(&jac));
            black_box(m.complex_eigenvalues()[0])
        })
    });
    g.bench_function("map_point_warm_start", |b| {
        b.iter(|| {
            let pt = engine.continue_from(black_box(&prev)).expect("converges");
            black_box(engine.max_real(&pt.state).unwrap())
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
