//! The Fig. 4 stability boundary of single_wheel (P_net 100…3000 psi × mu_brk 0.1…0.7) traced
//! directly (`squeal boundary`: edge scans, the Hopf curve with l1, frequency and codimension-2
//! points, `Study::boundary`) beside the 100 × 100 map that locates it on a grid (`squeal map`,
//! `Study::map`, the CLI's default counting), both on the same rayon pools of 1 and 2 threads,
//! in one run so that their ratio is measured under the same load. Target: the boundary at most
//! 5 % of the map's time (docs/analyses-continuation.md).
//!
//! Run: `cargo bench --bench boundary -- --warm-up-time 1 --measurement-time 3`

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use squeal_analysis::{Axis, BoundaryOptions, ParamRange, Silent, Study};
use squeal_models::SingleWheel;

fn bench(c: &mut Criterion) {
    let sw = Study::<SingleWheel>::defaults().unwrap();
    let (xr, yr) = (
        ParamRange::new("P_net", 100.0, 3000.0),
        ParamRange::new("mu_brk", 0.1, 0.7),
    );
    let (xa, ya) = (
        Axis::linspace("P_net", 100.0, 3000.0, 100),
        Axis::linspace("mu_brk", 0.1, 0.7, 100),
    );
    let mut g = c.benchmark_group("fig4");
    g.sample_size(10);
    for threads in [1usize, 2] {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap();
        g.bench_function(format!("boundary_{threads}_threads"), |b| {
            b.iter(|| {
                pool.install(|| {
                    let bd = sw
                        .boundary(&xr, &yr, &BoundaryOptions::default(), &Silent)
                        .unwrap();
                    black_box(bd.curves.len())
                })
            })
        });
        g.bench_function(format!("map_100x100_{threads}_threads"), |b| {
            b.iter(|| {
                pool.install(|| {
                    let m = sw.map(&xa, &ya, &Silent).unwrap();
                    black_box(m.points.len())
                })
            })
        });
    }
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
