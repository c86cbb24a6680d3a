//! The map's continuation (first column along y, then every row along x from it) tracks the
//! primary operating point that the full search picks at each point (the rule of
//! docs/conventions.md, "Operating points"), and the result does not depend on the number of
//! threads.

use squeal_analysis::map::map;
use squeal_analysis::operating_point::{primary_index, Engine};
use squeal_analysis::{Axis, Count, Eigen, Silent};
use squeal_models::SingleWheel;
use squeal_runtime::{Model, ParamSet};

type Params = <SingleWheel as Model>::Params;

fn max_real(eigs: &[Eigen]) -> f64 {
    eigs.iter().map(|e| e.re).fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn map_continuation_tracks_the_full_search_primary() {
    let base = Params::default();
    let x = Axis::linspace("P_net", 100.0, 3000.0, 12);
    let y = Axis::linspace("mu_brk", 0.1, 0.7, 9);
    let grid = map::<SingleWheel>(&base, &x, &y, Count::Reduced, &Silent)
        .unwrap()
        .points;
    let (xs, ys) = (&x.values, &y.values);
    let mut compared = 0;
    for (iy, &mu) in ys.iter().enumerate() {
        for (ix, &p_net) in xs.iter().enumerate() {
            let g = &grid[iy * xs.len() + ix];
            let mut p = base.clone();
            *p.get_mut("P_net").unwrap() = p_net;
            *p.get_mut("mu_brk").unwrap() = mu;
            let mut e = Engine::<SingleWheel>::new(p).unwrap();
            let Ok(all) = e.find_all() else {
                assert!(
                    g.points.is_empty(),
                    "P_net {p_net}, mu {mu}: map found a point"
                );
                continue;
            };
            let i = primary_index::<SingleWheel>(&all, e.nominal()).unwrap();
            let full = max_real(&e.eigenvalues(&all[i].state).unwrap());
            let prim = g
                .points
                .iter()
                .find(|q| q.primary)
                .expect("a primary point");
            let cont = max_real(&prim.eigenvalues);
            assert!(
                (cont - full).abs() <= 1e-7 * (1.0 + full.abs()),
                "P_net {p_net}, mu {mu}: continuation max Re {cont} vs full search {full}"
            );
            compared += 1;
        }
    }
    assert!(compared >= 100, "{compared} points compared");
}

#[test]
fn map_is_independent_of_the_thread_count() {
    let base = Params::default();
    let x = Axis::linspace("P_net", 100.0, 3000.0, 20);
    let y = Axis::linspace("mu_brk", 0.1, 0.7, 15);
    let run = |threads: usize| {
        rayon::ThreadPoolBuilder::new()
            .num_threads(threads)
            .build()
            .unwrap()
            .install(|| map::<SingleWheel>(&base, &x, &y, Count::Reduced, &Silent))
            .unwrap()
    };
    assert_eq!(run(1), run(2));
}
