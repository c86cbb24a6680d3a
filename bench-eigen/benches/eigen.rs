//! multi_stage (embedded defaults, P_net = 300 psi, μ_brk = 0.4; 81 states): one map point
//! (Newton from a neighbouring grid point's solution + state matrix + eigenvalues + least-stable
//! selection) against the eigenvalue-only solve of the same 81 × 81 state matrix by the runtime,
//! nalgebra (real Schur) and faer (single-threaded), in one run (the map point is
//! to cost ≤ 1.2× the faster of nalgebra and faer). README.md says how to run it.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use faer::complex_native::c64;
use squeal_analysis::operating_point::Engine;
use squeal_analysis::Study;
use squeal_models::MultiStage;
use squeal_runtime::eigen::EigenWorkspace;
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::{Model, ParamSet, Regime};

fn bench(c: &mut Criterion) {
    faer::set_global_parallelism(faer::Parallelism::None);
    let p = Study::<MultiStage>::defaults()
        .expect("default parameters")
        .params()
        .clone();
    let n = MultiStage::N_STATE;
    let mut engine = Engine::<MultiStage>::new(p.clone()).unwrap();
    let op = engine.find_all().unwrap()[0].clone();
    let mut ws = Workspace::<MultiStage>::new(p.clone()).unwrap();
    let mut a = vec![0.0; n * n];
    ws.jacobian(Regime::Linearized, &op.state, &mut a).unwrap();
    let mut q = p.clone();
    *q.get_mut("P_net").unwrap() -= 25.0;
    let prev = Engine::<MultiStage>::new(q).unwrap().find_all().unwrap()[0]
        .state
        .clone();

    // the three solvers agree on the least stable eigenvalue
    let mut eig = EigenWorkspace::new(n);
    let top =
        |v: &mut dyn Iterator<Item = (f64, f64)>| v.max_by(|x, y| x.0.total_cmp(&y.0)).unwrap();
    let r = top(&mut eig
        .eigenvalues(&a, n)
        .unwrap()
        .iter()
        .map(|z| (z.re, z.im.abs())));
    let na = top(&mut nalgebra::DMatrix::from_row_slice(n, n, &a)
        .complex_eigenvalues()
        .iter()
        .map(|z| (z.re, z.im.abs())));
    let fa = top(&mut faer::Mat::<f64>::from_fn(n, n, |i, j| a[i * n + j])
        .eigenvalues::<c64>()
        .iter()
        .map(|z| (z.re, z.im.abs())));
    println!("least stable eigenvalue: runtime {r:?}, nalgebra {na:?}, faer {fa:?}");

    let mut g = c.benchmark_group("multi_stage_eigen");
    g.bench_function("map_point_warm_start", |b| {
        b.iter(|| {
            let pt = engine.continue_from(black_box(&prev)).expect("converges");
            black_box(engine.max_real(&pt.state).unwrap())
        })
    });
    g.bench_function("eigenvalues_runtime", |b| {
        b.iter(|| black_box(eig.eigenvalues(black_box(&a), n).unwrap()[0]))
    });
    g.bench_function("eigenvalues_nalgebra", |b| {
        b.iter(|| {
            let m = nalgebra::DMatrix::from_row_slice(n, n, black_box(&a));
            black_box(m.complex_eigenvalues()[0])
        })
    });
    g.bench_function("eigenvalues_faer", |b| {
        b.iter(|| {
            let m = faer::Mat::<f64>::from_fn(n, n, |i, j| black_box(&a)[i * n + j]);
            black_box(m.eigenvalues::<c64>()[0])
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
