//! The map's continuation (first column along y, then every row along x from it) tracks the
//! primary operating point that the full search picks at each point (the rule of
//! docs/conventions.md, "Operating points"), the result does not depend on the number of
//! threads, and a point whose analysis fails is marked while the rest are written.

use squeal_analysis::map::map;
use squeal_analysis::operating_point::{primary_index, Engine};
use squeal_analysis::{Axis, Count, Eigen, Silent};
use squeal_models::SingleWheel;
use squeal_runtime::{Model, ParamSet};
use squeal_testkit::cli::{data_rows, read, scratch, text};
use squeal_testkit::squeal;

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

/// `squeal map` over a mass that overflows the state matrix (`K/m_s` beyond f64) at one row:
/// the command succeeds, map.csv marks those rows `failed` with an empty count and verdict,
/// map.json gives each reason, the summary line counts them, and the other row is computed.
#[test]
fn map_writes_the_failed_points_marked_and_the_rest() {
    let dir = scratch("failed");
    let out = squeal!(
        &[
            "map",
            "--x",
            "P_net=100:3000:2",
            "--y",
            "m_s=1e-303:0.2:2",
            "--out",
            "m",
            "--json",
        ],
        &dir
    );
    assert!(out.status.success(), "{}", text(&out.stderr));
    let summary: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(summary["n_failed"], 2, "{summary}");
    assert_eq!(summary["n_with_operating_point"], 2, "{summary}");
    let rows = data_rows(&read(&dir.join("m/map.csv")));
    assert_eq!(rows[0].last().map(String::as_str), Some("failed"));
    let col = |name: &str| rows[0].iter().position(|c| c == name).unwrap();
    let (n, unstable, failed) = (col("n_operating_points"), col("unstable"), col("failed"));
    for r in &rows[1..3] {
        assert_eq!((&*r[n], &*r[unstable], &*r[failed]), ("", "", "1"), "{r:?}");
    }
    for r in &rows[3..] {
        assert_eq!((&*r[n], &*r[failed]), ("1", "0"), "{r:?}");
        assert!(r[unstable] == "0" || r[unstable] == "1", "{r:?}");
    }
    let j: serde_json::Value = serde_json::from_str(&read(&dir.join("m/map.json"))).unwrap();
    let failed_points = j["failed_points"].as_array().unwrap();
    assert_eq!(failed_points.len(), 2);
    assert_eq!(failed_points[0]["y"], 1e-303);
    let why = failed_points[0]["reason"].as_str().unwrap();
    assert!(why.contains("eigenvalues") && why.contains("inf"), "{why}");
}
