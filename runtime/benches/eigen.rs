//! Eigenvalues of a fixed 17 × 17 state matrix (8 second-order DOFs with stiffness 1e2…1e8 and
//! masses 0.2…300 in the mixed units of the single-wheel model, plus one first-order state):
//! the runtime's balanced Francis QR vs nalgebra `try_schur` (unbalanced, as nalgebra offers it);
//! and the runtime solver on the real single_wheel state matrix ([`SINGLE_WHEEL`]).
//!
//! Run: `CARGO_TARGET_DIR=… cargo bench -p squeal-runtime --bench eigen`

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use nalgebra::DMatrix;
use squeal_runtime::eigen::EigenWorkspace;
use squeal_testkit::Rng;

/// Row-major 17 × 17 matrix [[0, I, 0], [−M⁻¹K, −M⁻¹C, M⁻¹b], [g, h, −r]].
fn test_matrix() -> Vec<f64> {
    let (n2, n) = (8, 17);
    let mut rng = Rng(0x5eed);
    let mass = [0.2, 8.5, 15.5, 0.3, 10.0, 2.0, 170.0, 0.45];
    let mut a = vec![0.0; n * n];
    for i in 0..n2 {
        a[i * n + n2 + i] = 1.0;
        for j in 0..n2 {
            let kij = if i == j {
                10f64.powf(2.0 + 6.0 * rng.uniform())
            } else if rng.uniform() < 0.4 {
                (rng.uniform() - 0.5) * 10f64.powf(2.0 + 5.0 * rng.uniform())
            } else {
                0.0
            };
            let cij = if i == j {
                10.0 + 500.0 * rng.uniform()
            } else {
                0.0
            };
            a[(n2 + i) * n + j] = -kij / mass[i];
            a[(n2 + i) * n + n2 + j] = -cij / mass[i];
        }
        a[(n2 + i) * n + 16] = (rng.uniform() - 0.5) * 50.0 / mass[i];
        a[16 * n + i] = (rng.uniform() - 0.5) * 100.0;
        a[16 * n + n2 + i] = (rng.uniform() - 0.5) * 1.0;
    }
    a[16 * n + 16] = -30.0;
    a
}

/// The single_wheel state matrix (Eq. 39, row-major 17 × 17) at its default parameters’
/// primary operating point (P_net = 300 psi, mu_brk = 0.4), as `benches/point.rs` builds it.
#[rustfmt::skip]
const SINGLE_WHEEL: [f64; 289] = [
    0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 1e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0,
    0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 1e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0,
    0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 1e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0,
    0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 1e0, 0e0, 0e0, 0e0, 0e0, 0e0,
    0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 1e0, 0e0, 0e0, 0e0, 0e0,
    0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 1e0, 0e0, 0e0, 0e0,
    0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 1e0, 0e0, 0e0,
    0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 1e0, 0e0,
    -2.170233464832693e6, -1.5259709181401646e6, 0e0, 2.170233464832693e6, 1.5259709181401646e6, 0e0, 0e0, 0e0, -4e1, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0,
    -3.5905198073886226e4, -3.2860246215689136e6, 2.258823529411765e6, 3.5905198073886226e4, 1.5448481509806789e6, 1.8823529411764705e5, 0e0, -1.8823529411764705e5, 0e0, -3.764705882352941e1, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0,
    8.602531999830091e4, 1.301756943240058e6, -1.8580645161290322e6, -8.602531999830091e4, -6.30472658207032e4, -1.5483870967741936e5, 0e0, 1.5483870967741936e5, 0e0, 0e0, -5.483870967741935e1, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0,
    1.446822309888462e6, 1.0173139454267764e6, 0e0, -3.47801556432218e7, -1.0173139454267764e6, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, -2.3333333333333334e2, 0e0, 0e0, 0e0, 0e0, 0e0,
    3.051941836280329e4, 1.313120928333577e6, 0e0, -3.051941836280329e4, -1.513120928333577e6, 0e0, 1e5, 0e0, 0e0, 0e0, 0e0, 0e0, -3.8e1, 0e0, 5e0, 0e0, 0e0,
    0e0, 8e5, -1.2e6, 0e0, 0e0, -2.1575e6, 1.852e7, 1e5, 0e0, 0e0, 0e0, 0e0, 0e0, -3.3540064982285793e2, 0e0, 0e0, -6.400929657488485e3,
    0e0, 0e0, 0e0, 0e0, 5.88235294117647e3, 2.1788235294117648e5, -2.62e6, 0e0, 0e0, 0e0, 0e0, 0e0, 2.9411764705882354e-1, 0e0, -6.5e1, 0e0, 0e0,
    0e0, -3.5555555555555555e6, 5.333333333333334e6, 0e0, 0e0, 4.4444444444444444e5, 0e0, -1.1555555555555556e7, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, -1.3333333333333334e2, 0e0,
    -4.444641533245547e3, -3.2574420674029984e3, 0e0, 4.444641533245547e3, 3.2574420674029984e3, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, 0e0, -4.2611432972838216e1, 0e0, 0e0, -9.81475880814901e2,
];

fn bench(c: &mut Criterion) {
    let n = 17;
    let a = test_matrix();
    let m = DMatrix::from_row_slice(n, n, &a);
    let mut ws = EigenWorkspace::new(n);
    let mut g = c.benchmark_group("eigenvalues_17x17");
    g.bench_function("squeal_runtime_balanced_francis_qr", |b| {
        b.iter(|| {
            let v = ws.eigenvalues(black_box(&a), n).expect("converges");
            black_box(v[0])
        })
    });
    g.bench_function("squeal_runtime_unbalanced_francis_qr", |b| {
        b.iter(|| {
            let v = ws
                .eigenvalues_unbalanced(black_box(&a), n)
                .expect("converges");
            black_box(v[0])
        })
    });
    g.bench_function("nalgebra_try_schur", |b| {
        b.iter(|| {
            let s = black_box(m.clone())
                .try_schur(f64::EPSILON, 10_000)
                .expect("converges");
            black_box(s.complex_eigenvalues()[0])
        })
    });
    g.bench_function("single_wheel_balanced_francis_qr", |b| {
        b.iter(|| {
            let v = ws
                .eigenvalues(black_box(&SINGLE_WHEEL), n)
                .expect("converges");
            black_box(v[0])
        })
    });
    g.bench_function("single_wheel_unbalanced_francis_qr", |b| {
        b.iter(|| {
            let v = ws
                .eigenvalues_unbalanced(black_box(&SINGLE_WHEEL), n)
                .expect("converges");
            black_box(v[0])
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
