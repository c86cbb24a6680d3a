//! Cost of eigenvalue sensitivities to every parameter (analysis/src/sensitivity.rs) against one
//! point — the full operating-point search, the primary point's state matrix and its
//! eigenvalues, what `squeal point` computes for the primary — for single_wheel and
//! multi_stage at their defaults (P_net = 300 psi, mu_brk = 0.4), in one run:
//!
//! * `one_point`: `Engine::find_all` + `primary_index` + `Engine::report` (state matrix and
//!   eigenvalues);
//! * `sensitivities`: `Study::sensitivities` with the default mode selection (every unstable
//!   mode, else the least stable one) — the same point, then left and right eigenvectors, the
//!   operating point's shift and the hyper-dual second derivatives for every differentiable
//!   parameter;
//! * `sensitivities_at_point`: the sensitivity step alone at a known root (`at_root`).
//!
//! Run: `cargo bench --bench sensitivity -- --warm-up-time 1 --measurement-time 3`

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use squeal_analysis::operating_point::{primary_index, Engine};
use squeal_analysis::sensitivity::{at_root, sensitivities};
use squeal_analysis::{ModeSelection, Study};
use squeal_models::{MultiStage, SingleWheel};
use squeal_runtime::Model;

fn bench_model<M: Model>(c: &mut Criterion, group: &str) {
    let p = Study::<M>::defaults()
        .expect("default parameters")
        .params()
        .clone();
    let mut engine = Engine::<M>::new(p.clone()).unwrap();
    let all = engine.find_all().unwrap();
    let root = all[primary_index::<M>(&all, engine.nominal()).unwrap()].clone();
    let mut g = c.benchmark_group(group);
    g.bench_function("one_point", |b| {
        b.iter(|| {
            let mut e = Engine::<M>::new(black_box(p.clone())).unwrap();
            let all = e.find_all().unwrap();
            let i = primary_index::<M>(&all, e.nominal()).unwrap();
            black_box(e.report(&all[i], true).unwrap().eigenvalues[0])
        })
    });
    g.bench_function("sensitivities", |b| {
        b.iter(|| {
            let s = sensitivities::<M>(black_box(&p), ModeSelection::default()).unwrap();
            black_box(s.modes[0].levers.len())
        })
    });
    g.bench_function("sensitivities_at_point", |b| {
        b.iter(|| {
            let s = at_root(&mut engine, black_box(&root), ModeSelection::default()).unwrap();
            black_box(s.modes[0].levers.len())
        })
    });
    g.finish();
}

fn bench(c: &mut Criterion) {
    bench_model::<SingleWheel>(c, "sensitivity_single_wheel");
    bench_model::<MultiStage>(c, "sensitivity_multi_stage");
}

criterion_group!(benches, bench);
criterion_main!(benches);
