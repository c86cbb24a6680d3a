//! Continuation of operating points and the traced stability boundary on the single-wheel
//! model, against independent references: the sweep's and the map's stability (grid
//! computations that share none of the continuation's code beyond the operating-point Newton),
//! the closed-form fold of the tire's magic formula, and RK4 time histories past the Hopf
//! points (the onset that l₁ predicts, and the size of the limit cycle).
//!
//! The RK4 runs use the Coulomb-free model (mu_s = mu_ph = mu_r = 0): the operating points,
//! eigenvalues and l₁ are those of the linearization's vector field, in which every Coulomb
//! term is its equivalent damper (0 by default, docs/conventions.md "Two regimes"), and time
//! integration regularizes those terms as tanh(v/eps) instead, a different vector field. With
//! them off the two coincide (the sliding direction's tanh is saturated at the wheel speed).

use squeal_analysis::{
    Axis, BoundaryOptions, ContinuationOptions, EndReason, HopfPoint, Onset, ParamRange, Silent,
    Study,
};
use squeal_models::SingleWheel;
use squeal_runtime::integrate::Rk4Buffers;
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::{Model, Regime};

fn study(sets: &[(&str, f64)]) -> Study<SingleWheel> {
    let sets: Vec<(String, f64)> = sets.iter().map(|(n, v)| (n.to_string(), *v)).collect();
    Study::<SingleWheel>::resolve(None, &sets).unwrap()
}

fn hopf_points(s: &Study<SingleWheel>, a: f64, b: f64) -> Vec<HopfPoint> {
    let br = s
        .continuation(
            &ParamRange::new("P_net", a, b),
            &ContinuationOptions::default(),
            &Silent,
        )
        .unwrap();
    assert_eq!(br.end.reason, EndReason::Stop, "{:?}", br.end);
    assert!(br.notes.is_empty(), "{:?}", br.notes);
    br.hopf_points().cloned().collect()
}

#[test]
fn hopf_points_lie_in_the_sweeps_sign_changes_of_max_re_lambda() {
    for mu in [0.18, 0.4, 0.7] {
        let s = study(&[("mu_brk", mu)]);
        let hopf = hopf_points(&s, 100.0, 3000.0);
        let axis = Axis::linspace("P_net", 100.0, 3000.0, 59);
        let sweep = s.sweep(&axis, &Silent).unwrap();
        let re: Vec<f64> = sweep.points.iter().map(|p| p.summary().max_real).collect();
        let changes: Vec<(f64, f64)> = (1..re.len())
            .filter(|&i| (re[i - 1] > 0.0) != (re[i] > 0.0))
            .map(|i| (axis.values[i - 1], axis.values[i]))
            .collect();
        assert_eq!(
            hopf.len(),
            changes.len(),
            "mu_brk = {mu}: Hopf points {:?}, sign changes {changes:?}",
            hopf.iter().map(HopfPoint::value).collect::<Vec<_>>()
        );
        for (h, (a, b)) in hopf.iter().zip(&changes) {
            assert!(
                (*a..=*b).contains(&h.value()),
                "mu_brk = {mu}: Hopf point at {} outside the sweep's interval [{a}, {b}]",
                h.value()
            );
            // the squeal band of the paper (140–250 Hz)
            assert!((140.0..=260.0).contains(&h.freq_hz), "{}", h.freq_hz);
        }
    }
}

/// RK4 (Regime::Nonlinear) from `start` at P_net = `p` for `t_end` s: the half range of state
/// component `k` over the last 50 ms.
fn amplitude(
    s: &Study<SingleWheel>,
    p: f64,
    start: &[f64],
    k: usize,
    t_end: f64,
) -> (f64, Vec<f64>) {
    let s = s.with(&[("P_net".into(), p)]).unwrap();
    let mut ws = Workspace::<SingleWheel>::new(s.params().clone()).unwrap();
    let mut b = Rk4Buffers::new(SingleWheel::N_STATE);
    let mut x = start.to_vec();
    let dt = 1e-5;
    let n = (t_end / dt).round() as usize;
    let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
    for i in 0..n {
        b.step(&mut ws, Regime::Nonlinear, &mut x, dt);
        if (i + 1) as f64 * dt > t_end - 0.05 {
            lo = lo.min(x[k]);
            hi = hi.max(x[k]);
        }
    }
    assert!(x.iter().all(|v| v.is_finite()));
    ((hi - lo) / 2.0, x)
}

/// The operating point plus `2 a Re(q)`: a point at amplitude `2a|q_k|` of the normal form's
/// cycle.
fn on_cycle(h: &HopfPoint, a: f64) -> Vec<f64> {
    h.state
        .iter()
        .zip(&h.eigenvector_re)
        .map(|(x, q)| x + 2.0 * a * q)
        .collect()
}

const THETA_S: usize = 2;

#[test]
fn a_soft_onset_grows_a_small_stable_cycle_of_the_predicted_size() {
    let s = study(&[
        ("mu_brk", 0.18),
        ("mu_s", 0.0),
        ("mu_ph", 0.0),
        ("mu_r", 0.0),
    ]);
    let h = hopf_points(&s, 100.0, 130.0).remove(0);
    assert_eq!(h.onset, Onset::Soft, "l1 = {}", h.l1);
    assert!(h.re_lambda_slope > 0.0, "unstable above the Hopf point");
    let qk = h.eigenvector_re[THETA_S].hypot(h.eigenvector_im[THETA_S]);
    for d in [3.0, 10.0] {
        let p = h.value() + d;
        let w = h.cycle_amplitude(p).expect("the cycle exists above");
        let predicted = 2.0 * w * qk;
        // from inside and from outside the cycle, onto the same small amplitude
        for start in [0.5 * w, 1.5 * w] {
            let (a, _) = amplitude(&s, p, &on_cycle(&h, start), THETA_S, 4.0);
            assert!(
                (a - predicted).abs() <= 0.15 * predicted,
                "P_net = {p}: RK4 amplitude {a:e} vs the normal form's {predicted:e}"
            );
        }
    }
    // below the Hopf point the operating point is stable: the same start decays at the rate
    // α = α'δ (e^{−α' · 3 · 2 s} ≈ 0.4)
    let w = h.cycle_amplitude(h.value() + 3.0).unwrap();
    let (a, _) = amplitude(&s, h.value() - 3.0, &on_cycle(&h, 0.5 * w), THETA_S, 2.0);
    assert!(a < 0.5 * (2.0 * 0.5 * w * qk), "{a:e}");
}

#[test]
fn a_hard_onset_jumps_to_a_large_cycle_with_hysteresis() {
    let s = study(&[
        ("mu_brk", 0.4),
        ("mu_s", 0.0),
        ("mu_ph", 0.0),
        ("mu_r", 0.0),
    ]);
    let h = hopf_points(&s, 300.0, 340.0).remove(0);
    assert_eq!(h.onset, Onset::Hard, "l1 = {}", h.l1);
    assert!(h.re_lambda_slope < 0.0, "unstable below the Hopf point");
    let qk = h.eigenvector_re[THETA_S].hypot(h.eigenvector_im[THETA_S]);
    // just past the Hopf point (unstable side): no small cycle, the motion grows far beyond
    // the normal form's amplitude scale √|α'δ/(ω l1)| and settles on a large cycle
    let below = h.value() - 3.0;
    let scale = 2.0 * qk * h.cycle_amplitude(h.value() + 3.0).unwrap();
    let (big, on_big) = amplitude(&s, below, &on_cycle(&h, 1e-2 * scale / qk), THETA_S, 3.0);
    assert!(
        big > 5.0 * scale,
        "RK4 amplitude {big:e} vs the scale {scale:e}"
    );
    // on the stable side the unstable cycle of the normal form separates decay from the jump:
    // a start inside it decays, one outside it reaches the large cycle
    let above = h.value() + 1.0;
    let w = h
        .cycle_amplitude(above)
        .expect("the unstable cycle exists above");
    let (inside, _) = amplitude(&s, above, &on_cycle(&h, 0.5 * w), THETA_S, 3.0);
    assert!(inside < 0.5 * (2.0 * 0.5 * w * qk), "{inside:e}");
    let (outside, _) = amplitude(&s, above, &on_cycle(&h, 2.0 * w), THETA_S, 3.0);
    assert!(
        outside > 0.5 * big,
        "{outside:e} vs the large cycle {big:e}"
    );
    // hysteresis: from the large cycle the motion stays there where the point is stable
    let (stays, _) = amplitude(&s, h.value() + 3.0, &on_big, THETA_S, 1.0);
    assert!(stays > 0.5 * big, "{stays:e}");
}

#[test]
fn the_skid_fold_is_at_the_peak_of_the_tire_friction() {
    // W falls: the rising- and falling-branch roots of mu_grd merge where mu_grd'(S) = 0:
    // C atan(B S) = π/2 (tire_E = 0), S* = tan(π/(2C))/B, and there T = W D R_r
    let s = study(&[]);
    let p = s.params();
    let br = s
        .continuation(
            &ParamRange::new("W", 45000.0, 300.0),
            &ContinuationOptions::default(),
            &Silent,
        )
        .unwrap();
    let folds: Vec<_> = br.folds().collect();
    assert_eq!(folds.len(), 1, "{:?} {:?}", br.special, br.notes);
    let f = folds[0];
    let omega = f.state[SingleWheel::N_STATE - 1];
    let slip = 1.0 - omega * p.R_r / p.v;
    let s_star = (std::f64::consts::PI / (2.0 * p.tire_C)).tan() / p.tire_B;
    assert!((slip - s_star).abs() <= 1e-9, "S = {slip} vs {s_star}");
    let at = s.with(&[("W".into(), f.value())]).unwrap();
    let out = squeal_analysis::operating_point::outputs::<SingleWheel>(at.params(), &f.state);
    let t = out.iter().find(|(n, _)| n == "T").unwrap().1;
    let ratio = t / (f.value() * p.R_r);
    assert!(
        (ratio - p.tire_D).abs() <= 1e-9 * p.tire_D,
        "T/(W R_r) = {ratio}"
    );
    // beyond the fold the branch runs on the falling side of mu_grd: a real positive
    // eigenvalue, until the wheel locks (Ω_w leaves its physical range)
    let after = &br.points[br.special[0].after + 2..];
    assert!(after.iter().all(|q| q.stable == Some(false)));
    assert_eq!(br.end.reason, EndReason::PhysicalRange, "{:?}", br.end);
}

#[test]
fn the_traced_boundary_lies_within_one_cell_of_the_maps() {
    let s = study(&[]);
    let (x, y) = (
        ParamRange::new("P_net", 100.0, 3000.0),
        ParamRange::new("mu_brk", 0.1, 0.7),
    );
    let b = s
        .boundary(&x, &y, &BoundaryOptions::default(), &Silent)
        .unwrap();
    assert!(b.notes.is_empty(), "{:?}", b.notes);
    assert_eq!(b.curves.len(), 1);
    let curve = &b.curves[0];
    assert_eq!(
        curve.end,
        squeal_analysis::CurveEnd::Edge,
        "{}",
        curve.message
    );
    let n = 100;
    let (xa, ya) = (
        Axis::linspace("P_net", 100.0, 3000.0, n),
        Axis::linspace("mu_brk", 0.1, 0.7, n),
    );
    let map = s.map(&xa, &ya, &Silent).unwrap();
    let re: Vec<f64> = map.summaries().iter().map(|s| s.max_real).collect();
    let (dx, dy) = (2900.0 / (n - 1) as f64, 0.6 / (n - 1) as f64);
    // grid cells: midpoints of the grid edges across which max Re λ changes sign
    let mut edges: Vec<(f64, f64)> = Vec::new();
    for iy in 0..n {
        for ix in 0..n {
            let v = re[iy * n + ix];
            if ix + 1 < n && (v > 0.0) != (re[iy * n + ix + 1] > 0.0) {
                edges.push((ix as f64 + 0.5, iy as f64));
            }
            if iy + 1 < n && (v > 0.0) != (re[(iy + 1) * n + ix] > 0.0) {
                edges.push((ix as f64, iy as f64 + 0.5));
            }
        }
    }
    assert!(edges.len() > 50, "the map has a boundary");
    let pts: Vec<(f64, f64)> = curve
        .points
        .iter()
        .map(|p| ((p.x - 100.0) / dx, (p.y - 0.1) / dy))
        .collect();
    let seg_dist = |(px, py): (f64, f64), (ax, ay): (f64, f64), (bx, by): (f64, f64)| {
        let (vx, vy) = (bx - ax, by - ay);
        let t =
            (((px - ax) * vx + (py - ay) * vy) / (vx * vx + vy * vy).max(1e-300)).clamp(0.0, 1.0);
        (px - ax - t * vx).hypot(py - ay - t * vy)
    };
    // every sign change of the map is within one cell of the traced curve …
    for &e in &edges {
        let d = pts
            .windows(2)
            .map(|w| seg_dist(e, w[0], w[1]))
            .fold(f64::INFINITY, f64::min);
        assert!(
            d <= 1.0,
            "map boundary at cell {e:?} is {d:.2} cells from the curve"
        );
    }
    // … and every traced point within one cell of a sign change
    for &p in &pts {
        let d = edges
            .iter()
            .map(|e| (e.0 - p.0).hypot(e.1 - p.1))
            .fold(f64::INFINITY, f64::min);
        assert!(
            d <= 1.0,
            "curve point {p:?} is {d:.2} cells from the map's boundary"
        );
    }
}
