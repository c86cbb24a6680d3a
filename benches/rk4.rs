//! RK4 throughput on single_wheel (17 states), single-threaded, default parameters in the
//! nonlinear regime (Coulomb terms regularized), from a state on the limit cycle: one full RK4
//! step (4 right-hand sides), one right-hand side, the generated `forces` alone, the generated
//! `outputs` (what `simulate` evaluates per recorded sample), and `min_contact_compression`
//! (evaluated every step for the rim-separation flag), and the bare libm calls of one `forces`.
//! Steps per second = 1 / time(rk4_step) at that one state, whose Coulomb rates are all small
//! (two unsaturated tanh per right-hand side: the worst case). `rk4_limit_cycle_1000_steps`
//! integrates along the limit cycle itself at the paper's dt = 1e-6 s (criterion prints steps/s
//! as its throughput): the rate a time-history run actually sees.
//!
//! Run: `CARGO_TARGET_DIR=… cargo bench --bench rk4 -- --warm-up-time 1 --measurement-time 3`

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use squeal_analysis::simulate::{linearize, mode_perturbation, primary_operating_point};
use squeal_models::SingleWheel;
use squeal_runtime::integrate::Rk4Buffers;
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::{Model, Regime};

fn bench(c: &mut Criterion) {
    let p = <SingleWheel as Model>::Params::default();
    let op = primary_operating_point::<SingleWheel>(&p).unwrap();
    let lin = linearize::<SingleWheel>(&p, &op).unwrap();
    let d = mode_perturbation::<SingleWheel>(&lin.a, lin.lambda, 1e-2).unwrap();
    let s0: Vec<f64> = op.iter().zip(&d).map(|(x, dx)| x + dx).collect();
    let mut ws = Workspace::<SingleWheel>::new(p.clone()).unwrap();
    let n = SingleWheel::N_STATE;
    let mut g = c.benchmark_group("single_wheel_17_states");
    let mut buf = Rk4Buffers::new(n);
    let mut st = s0.clone();
    // A tiny step keeps the state on the limit cycle over millions of iterations.
    g.bench_function("rk4_step", |b| {
        b.iter(|| {
            buf.step(&mut ws, Regime::Nonlinear, &mut st, black_box(1e-12));
            black_box(st[0])
        })
    });
    // Onto the limit cycle: 0.3 s from the 1e-2 mode start (the rod load has saturated by then).
    let mut lc = s0.clone();
    for _ in 0..300_000 {
        buf.step(&mut ws, Regime::Nonlinear, &mut lc, 1e-6);
    }
    assert!(
        lc.iter().all(|x| x.is_finite()),
        "limit-cycle start blew up"
    );
    g.throughput(Throughput::Elements(1000));
    g.bench_function("rk4_limit_cycle_1000_steps", |b| {
        b.iter(|| {
            for _ in 0..1000 {
                buf.step(&mut ws, Regime::Nonlinear, &mut lc, black_box(1e-6));
            }
            black_box(lc[0])
        })
    });
    g.throughput(Throughput::Elements(1));
    let mut ds = vec![0.0; n];
    g.bench_function("rhs", |b| {
        b.iter(|| {
            ws.rhs(Regime::Nonlinear, black_box(&s0), &mut ds);
            black_box(ds[0])
        })
    });
    let (mut f, mut r) = (vec![0.0; SingleWheel::N2], vec![0.0; SingleWheel::N1]);
    g.bench_function("forces_f64", |b| {
        b.iter(|| {
            SingleWheel::forces(&p, Regime::Nonlinear, black_box(&s0), &mut f, &mut r);
            black_box(f[0])
        })
    });
    let mut o = vec![0.0; SingleWheel::output_info().len()];
    g.bench_function("outputs_f64", |b| {
        b.iter(|| {
            SingleWheel::outputs(&p, Regime::Nonlinear, black_box(&s0), &mut o);
            black_box(o[0])
        })
    });
    g.bench_function("min_contact_compression", |b| {
        b.iter(|| black_box(SingleWheel::min_contact_compression(&p, black_box(&s0))))
    });
    // The transcendental functions one single_wheel `forces` call evaluates in the nonlinear
    // regime when no tanh argument is saturated: three Coulomb tanh, two atan and one sin of
    // the tire magic formula (the sliding-direction tanh is saturated and skipped).
    let u = [0.3f64, -0.7, 1.1, 0.05];
    g.bench_function("libm_3tanh_2atan_1sin", |b| {
        b.iter(|| {
            let u = black_box(u);
            let s = u[0].tanh() + u[1].tanh() + u[2].tanh();
            let a = (u[3] * 10.0).atan();
            let m = (1.65 * (u[3] * 10.0 - u[0] * (u[3] * 10.0 - a)).atan()).sin();
            black_box(s + m)
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
