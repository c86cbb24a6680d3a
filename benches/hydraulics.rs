//! Cost of the hydraulics (docs/hydraulics.md): single_wheel_hydraulic (30 states) beside
//! single_wheel (17 states), in one run, at the embedded defaults (P_net = 300 psi,
//! mu_brk = 0.4): one right-hand side (nonlinear regime), one full dual-number Jacobian
//! (linearized), one map point as the map computes it (operating point by continuation from the
//! neighbouring grid point's solution, Jacobian, all eigenvalues) and RK4 steps/s along a time
//! history (1000 steps of dt = 1e-5 s, the CLI's default step, from the operating point with θ_s
//! perturbed by 1e-4 rad; criterion prints steps/s as its throughput).
//!
//! Run: `CARGO_TARGET_DIR=… cargo bench --bench hydraulics -- --warm-up-time 1 --measurement-time 3`

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use squeal_analysis::operating_point::Engine;
use squeal_analysis::simulate::primary_operating_point;
use squeal_models::{SingleWheel, SingleWheelHydraulic};
use squeal_runtime::integrate::Rk4Buffers;
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::{Model, ParamSet, Regime};

fn bench_model<M: Model>(c: &mut Criterion) {
    let p = M::Params::default();
    let n = M::N_STATE;
    let mut engine = Engine::<M>::new(p.clone()).unwrap();
    let op = engine.find_all().unwrap()[0].state.clone();
    let mut ws = Workspace::<M>::new(p.clone()).unwrap();
    let mut ds = vec![0.0; n];
    let mut jac = vec![0.0; n * n];
    let mut g = c.benchmark_group(format!("{}_{n}_states", M::NAME));
    g.bench_function("rhs", |b| {
        b.iter(|| {
            ws.rhs(Regime::Nonlinear, black_box(&op), &mut ds);
            black_box(ds[0])
        })
    });
    g.bench_function("jacobian", |b| {
        b.iter(|| {
            ws.jacobian(Regime::Linearized, black_box(&op), &mut jac)
                .unwrap();
            black_box(jac[0])
        })
    });
    // the neighbouring grid point (P_net 50 psi lower) as the warm start, as benches/point.rs
    let mut q = p.clone();
    *q.get_mut("P_net").unwrap() -= 50.0;
    let prev = Engine::<M>::new(q).unwrap().find_all().unwrap()[0]
        .state
        .clone();
    g.bench_function("map_point_warm_start", |b| {
        b.iter(|| {
            let pt = engine.continue_from(black_box(&prev)).expect("converges");
            black_box(engine.max_real(&pt.state).unwrap())
        })
    });
    // start: the operating point with θ_s perturbed by 1e-4 rad (at the defaults the least
    // stable mode of the composite is a fluid mode without displacement, so a mode start
    // normalised by its displacement would not be a small perturbation)
    let mut st = primary_operating_point::<M>(&p).unwrap();
    let theta_s = M::dofs().iter().position(|d| d.name == "theta_s").unwrap();
    st[theta_s] += 1e-4;
    let mut buf = Rk4Buffers::new(n);
    g.throughput(Throughput::Elements(1000));
    g.bench_function("rk4_1000_steps", |b| {
        b.iter(|| {
            for _ in 0..1000 {
                buf.step(&mut ws, Regime::Nonlinear, &mut st, black_box(1e-5));
            }
            black_box(st[0])
        })
    });
    assert!(st.iter().all(|x| x.is_finite()), "{}: RK4 blew up", M::NAME);
    g.finish();
}

fn bench(c: &mut Criterion) {
    bench_model::<SingleWheel>(c);
    bench_model::<SingleWheelHydraulic>(c);
}

criterion_group!(benches, bench);
criterion_main!(benches);
