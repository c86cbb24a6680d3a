//! A 100 × 100 single_wheel stability map (P_net 100…3000 psi × mu_brk 0.1…0.7) as
//! `squeal map` computes it: primary operating point by continuation along each row, Jacobian
//! and all eigenvalues, on a rayon pool of 1 and of 2 threads; and the CLI's default mode, which
//! also counts further operating points by the rate scan (`Engine::others_near`). The same
//! 100 × 100 map of the 32-state wheel_pair model on 2 threads (target: ≤ 1 s). Through
//! the analysis library (`squeal_analysis::Study::map_counting`), as the CLI calls it.
//!
//! Run: `CARGO_TARGET_DIR=… cargo bench --bench map -- --warm-up-time 1 --measurement-time 3`

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use squeal_analysis::{Axis, Count, Silent, Study};
use squeal_models::{SingleWheel, WheelPair};

fn bench(c: &mut Criterion) {
    let sw = Study::<SingleWheel>::defaults().unwrap();
    let x = Axis::linspace("P_net", 100.0, 3000.0, 100);
    let y = Axis::linspace("mu_brk", 0.1, 0.7, 100);
    let mut g = c.benchmark_group("map_100x100");
    g.sample_size(10);
    for threads in [1usize, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        for (name, count) in [
            ("primary", Count::PrimaryOnly),
            ("cli_default", Count::Reduced),
        ] {
            g.bench_function(format!("{name}_{threads}_threads"), |b| {
                b.iter(|| {
                    pool.install(|| {
                        let m = sw.map_counting(&x, &y, count, &Silent).unwrap();
                        black_box(m.points.len())
                    })
                })
            });
        }
    }
    let wp = Study::<WheelPair>::defaults().unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    g.bench_function("wheel_pair_cli_default_2_threads", |b| {
        b.iter(|| {
            pool.install(|| {
                let m = wp.map_counting(&x, &y, Count::Reduced, &Silent).unwrap();
                black_box(m.points.len())
            })
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
