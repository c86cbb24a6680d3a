//! Cost of the pieces of one single_wheel map point (default parameters, P_net = 300 psi,
//! mu_brk = 0.4): one right-hand-side evaluation, one full 17 × 17 dual-number Jacobian, the
//! eigenvalues of the state matrix, and one map point as the map computes it (operating point by
//! continuation from a neighbouring solution + Jacobian + all eigenvalues).
//!
//! Run: `CARGO_TARGET_DIR=… cargo bench --bench point -- --warm-up-time 1 --measurement-time 3`

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use squeal_analysis::operating_point::Engine;
use squeal_analysis::Study;
use squeal_models::SingleWheel;
use squeal_runtime::eigen::EigenWorkspace;
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::{Model, ParamSet, Regime};

fn defaults() -> <SingleWheel as Model>::Params {
    Study::<SingleWheel>::defaults()
        .expect("default parameters")
        .params()
        .clone()
}

fn bench(c: &mut Criterion) {
    let p = defaults();
    let n = SingleWheel::N_STATE;
    let mut engine = Engine::<SingleWheel>::new(p.clone()).unwrap();
    let all = engine.find_all().unwrap();
    let op = all[0].clone();
    let mut ws = Workspace::<SingleWheel>::new(p.clone()).unwrap();
    let mut ds = vec![0.0; n];
    let mut jac = vec![0.0; n * n];
    let mut g = c.benchmark_group("single_wheel");
    g.bench_function("rhs", |b| {
        b.iter(|| {
            ws.rhs(Regime::Nonlinear, black_box(&op.state), &mut ds);
            black_box(ds[0])
        })
    });
    g.bench_function("jacobian_17x17", |b| {
        b.iter(|| {
            ws.jacobian(Regime::Linearized, black_box(&op.state), &mut jac)
                .unwrap();
            black_box(jac[0])
        })
    });
    let mut eig = EigenWorkspace::new(n);
    g.bench_function("eigenvalues_17x17", |b| {
        b.iter(|| black_box(eig.eigenvalues(black_box(&jac), n).unwrap()[0]))
    });
    // A neighbouring grid point's solution (P_net one 50 psi step lower) as the warm start.
    let mut q = p.clone();
    *q.get_mut("P_net").unwrap() -= 50.0;
    let mut e2 = Engine::<SingleWheel>::new(q).unwrap();
    let prev = e2.find_all().unwrap()[0].state.clone();
    g.bench_function("map_point_warm_start", |b| {
        b.iter(|| {
            let pt = engine.continue_from(black_box(&prev)).expect("converges");
            black_box(engine.max_real(&pt.state).unwrap())
        })
    });
    g.bench_function("map_point_warm_start_with_set_params", |b| {
        b.iter(|| {
            engine.set_params(p.clone()).unwrap();
            let pt = engine.continue_from(black_box(&prev)).expect("converges");
            black_box(engine.max_real(&pt.state).unwrap())
        })
    });
    g.bench_function("full_search", |b| {
        b.iter(|| black_box(engine.find_all().unwrap().len()))
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
