//! Maps and sweeps go on past a point whose analysis fails: the point is marked failed with the
//! reason — distinct from a point without an operating point — and every other point is
//! computed as it would be alone.

use squeal_analysis::{Axis, Silent, Study};
use squeal_testkit::models::{Chain, ChainParams};

/// At `m = 1e-305` the chain's operating point exists (the force balance has no mass in it) but
/// its state matrix overflows (`k / m = 2e310`), so the eigenvalues cannot be computed.
const OVERFLOWING_MASS: f64 = 1e-305;

fn least_stable_exact(p: &ChainParams) -> f64 {
    Chain::exact_eigenvalues(p)
        .iter()
        .map(|e| e.0)
        .fold(f64::NEG_INFINITY, f64::max)
}

#[test]
fn a_sweep_marks_the_failed_value_and_computes_the_others() {
    let study = Study::<Chain>::defaults().unwrap();
    let axis = Axis::new("m", vec![0.25, OVERFLOWING_MASS, 0.5]);
    let sweep = study.sweep(&axis, &Silent).unwrap();
    let s: Vec<_> = sweep.points.iter().map(|g| g.summary()).collect();
    assert!(s[1].failed && !s[0].failed && !s[2].failed);
    assert!(!s[1].unstable && !s[1].undetermined && s[1].max_real.is_nan());
    let why = sweep.points[1].failed.as_deref().unwrap();
    assert!(why.contains("eigenvalues") && why.contains("inf"), "{why}");
    assert_eq!(sweep.failures(), vec![(OVERFLOWING_MASS, why)]);
    assert_eq!(
        sweep.counts(),
        (3, 2, 0),
        "the failed value has no operating point counted"
    );
    for (k, m) in [(0, 0.25), (2, 0.5)] {
        let p = ChainParams {
            m,
            ..ChainParams::default()
        };
        let want = least_stable_exact(&p);
        assert!(
            (s[k].max_real - want).abs() <= 1e-9 * want.abs(),
            "m = {m}: {} vs {want}",
            s[k].max_real
        );
    }
}

#[test]
fn a_map_marks_the_failed_point_and_continues_its_row() {
    let study = Study::<Chain>::defaults().unwrap();
    let x = Axis::new("k", vec![1e5, 2e5, 4e5]);
    let y = Axis::new("m", vec![0.5, OVERFLOWING_MASS]);
    let map = study.map(&x, &y, &Silent).unwrap();
    let s = map.summaries();
    // the whole second row fails, the first is exact
    assert!(s[..3]
        .iter()
        .all(|s| !s.failed && s.n_operating_points == 1));
    assert!(s[3..].iter().all(|s| s.failed && s.n_operating_points == 0));
    let f = map.failures();
    assert_eq!(f.len(), 3);
    assert_eq!((f[0].0, f[0].1), (1e5, OVERFLOWING_MASS));
    assert_eq!(map.counts(), (6, 3, 0));
    for (i, k) in [1e5, 2e5, 4e5].into_iter().enumerate() {
        let want = least_stable_exact(&ChainParams {
            k,
            m: 0.5,
            ..ChainParams::default()
        });
        assert!((s[i].max_real - want).abs() <= 1e-9 * want.abs());
    }
}
