//! A 100 × 100 single_wheel stability map (P_net 100…3000 psi × mu_brk 0.1…0.7) as
//! `squeal map` computes it: primary operating point by continuation along each row, Jacobian
//! and all eigenvalues, on a rayon pool of 1 and of 2 threads; and the CLI's default mode, which
//! also counts further operating points by the rate scan (`Engine::others_near`). The same
//! 100 × 100 map of the 32-state wheel_pair model on 2 threads (issue 5 target: ≤ 1 s).
//!
//! Run: `CARGO_TARGET_DIR=… cargo bench --bench map -- --warm-up-time 1 --measurement-time 3`

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use squeal::progress::Progress;
use squeal::spec::parse_range;
use squeal::stability::{map, Count};
use squeal_models::{SingleWheel, WheelPair};
use squeal_runtime::Model;

fn bench(c: &mut Criterion) {
    let origin = squeal::params::embedded_origin(SingleWheel::NAME);
    let p: <SingleWheel as Model>::Params = squeal::params::resolve_with_defaults(
        SingleWheel::default_toml().map(|t| (t, origin.as_str())),
        None,
        &[],
    )
    .unwrap();
    let x = parse_range("--x", "P_net=100:3000:100").unwrap();
    let y = parse_range("--y", "mu_brk=0.1:0.7:100").unwrap();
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
                        let v = map::<SingleWheel>(&p, &x, &y, count, &Progress::hidden()).unwrap();
                        black_box(v.len())
                    })
                })
            });
        }
    }
    let origin = squeal::params::embedded_origin(WheelPair::NAME);
    let wp: <WheelPair as Model>::Params = squeal::params::resolve_with_defaults(
        WheelPair::default_toml().map(|t| (t, origin.as_str())),
        None,
        &[],
    )
    .unwrap();
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(2)
        .build()
        .unwrap();
    g.bench_function("wheel_pair_cli_default_2_threads", |b| {
        b.iter(|| {
            pool.install(|| {
                let v = map::<WheelPair>(&wp, &x, &y, Count::Reduced, &Progress::hidden()).unwrap();
                black_box(v.len())
            })
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
