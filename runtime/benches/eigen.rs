//! Eigenvalues of a fixed 17 × 17 state matrix (8 second-order DOFs with stiffness 1e2…1e8 and
//! masses 0.2…300 in the mixed units of the single-wheel model, plus one first-order state):
//! the runtime's balanced Francis QR vs nalgebra `try_schur` (unbalanced, as nalgebra offers it).
//!
//! Run: `CARGO_TARGET_DIR=… cargo bench -p squeal-runtime --bench eigen`

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use nalgebra::DMatrix;
use squeal_runtime::eigen::EigenWorkspace;

fn splitmix(state: &mut u64) -> f64 {
    *state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    ((z ^ (z >> 31)) >> 11) as f64 / (1u64 << 53) as f64
}

/// Row-major 17 × 17 matrix [[0, I, 0], [−M⁻¹K, −M⁻¹C, M⁻¹b], [g, h, −r]].
fn test_matrix() -> Vec<f64> {
    let (n2, n) = (8, 17);
    let mut s = 0x5eed_u64;
    let mass = [0.2, 8.5, 15.5, 0.3, 10.0, 2.0, 170.0, 0.45];
    let mut a = vec![0.0; n * n];
    for i in 0..n2 {
        a[i * n + n2 + i] = 1.0;
        for j in 0..n2 {
            let kij = if i == j {
                10f64.powf(2.0 + 6.0 * splitmix(&mut s))
            } else if splitmix(&mut s) < 0.4 {
                (splitmix(&mut s) - 0.5) * 10f64.powf(2.0 + 5.0 * splitmix(&mut s))
            } else {
                0.0
            };
            let cij = if i == j {
                10.0 + 500.0 * splitmix(&mut s)
            } else {
                0.0
            };
            a[(n2 + i) * n + j] = -kij / mass[i];
            a[(n2 + i) * n + n2 + j] = -cij / mass[i];
        }
        a[(n2 + i) * n + 16] = (splitmix(&mut s) - 0.5) * 50.0 / mass[i];
        a[16 * n + i] = (splitmix(&mut s) - 0.5) * 100.0;
        a[16 * n + n2 + i] = (splitmix(&mut s) - 0.5) * 1.0;
    }
    a[16 * n + 16] = -30.0;
    a
}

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
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
