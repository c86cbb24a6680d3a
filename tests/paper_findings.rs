//! The qualitative findings of Liu, Gordon & Özbek (1998), Sec. IV.A–B and Fig. 4, reproduced
//! with the default parameter files (`models/params/*.toml`, embedded in the models) through the
//! analysis library (`squeal_analysis`), on coarse grids so the file runs in well under a second in a
//! release-like test profile. Every test states a property that a wrong model (missing coupling,
//! wrong sign, wrong contact integral) would violate.

use squeal_analysis::map::map;
use squeal_analysis::operating_point::{operating_points, Engine};
use squeal_analysis::stability::is_unstable;
use squeal_analysis::{Axis, Count, GridPoint, GridSummary, Silent};
use squeal_models::{NegativeDamping, SingleWheel};
use squeal_runtime::{Model, ParamSet, Regime};

type SwParams = <SingleWheel as Model>::Params;

/// The model's embedded default file on top of its DSL defaults, then `sets`, validated.
fn params<M: Model>(sets: &[(&str, f64)]) -> M::Params {
    let sets: Vec<(String, f64)> = sets.iter().map(|(n, v)| (n.to_string(), *v)).collect();
    squeal_analysis::params::resolve::<M>(None, &sets).expect("valid parameters")
}

/// `NAME=START:STOP:COUNT`.
fn axis(spec: &str) -> Axis {
    let (name, rest) = spec.split_once('=').unwrap();
    let f: Vec<&str> = rest.split(':').collect();
    Axis::linspace(
        name,
        f[0].parse().unwrap(),
        f[1].parse().unwrap(),
        f[2].parse().unwrap(),
    )
}

/// The single_wheel map over `x × y` on top of `p`.
fn sw_map(p: &SwParams, x: &str, y: &str, count: Count) -> Vec<GridPoint> {
    map::<SingleWheel>(p, &axis(x), &axis(y), count, &Silent)
        .unwrap()
        .points
}

/// A P_net × mu_brk map of single_wheel; `summary[iy][ix]`.
fn fig4(p: &SwParams, x: &str, y: &str) -> (Vec<f64>, Vec<f64>, Vec<Vec<GridSummary>>) {
    let (x, y) = (axis(x), axis(y));
    let pts = map::<SingleWheel>(p, &x, &y, Count::PrimaryOnly, &Silent)
        .unwrap()
        .points;
    let nx = x.len();
    let s: Vec<GridSummary> = pts.iter().map(|g| g.summary()).collect();
    for (k, g) in s.iter().enumerate() {
        assert_eq!(
            g.n_operating_points, 1,
            "grid point {k}: the default wheel load has exactly one operating point"
        );
        assert!(
            g.max_residual <= 1e-9,
            "grid point {k}: residual {}",
            g.max_residual
        );
    }
    (
        x.values,
        y.values,
        s.chunks(nx).map(|r| r.to_vec()).collect(),
    )
}

const X: &str = "P_net=100:3000:30";
const Y: &str = "mu_brk=0.1:0.7:13";

#[test]
fn instability_with_constant_friction_coefficient() {
    // mu_brk is a constant parameter (no negative slope against sliding speed), yet the map has
    // unstable points: mode coupling through the nonlinear contact and the brake rod.
    let (_, _, s) = fig4(&params::<SingleWheel>(&[]), X, Y);
    let n_unstable = s.iter().flatten().filter(|g| g.unstable).count();
    assert!(n_unstable >= 10, "only {n_unstable} unstable grid points");
    let best = s
        .iter()
        .flatten()
        .map(|g| g.max_real)
        .fold(f64::NEG_INFINITY, f64::max);
    assert!(best > 10.0, "largest growth rate {best} 1/s");
}

#[test]
fn critical_friction_rises_with_pressure_and_high_pressure_is_stable() {
    let (xs, ys, s) = fig4(&params::<SingleWheel>(&[]), "P_net=200:3000:29", Y);
    // Critical mu_brk at each pressure: the smallest grid mu with an unstable point (∞ if none).
    let crit: Vec<f64> = (0..xs.len())
        .map(|ix| {
            (0..ys.len())
                .find(|&iy| s[iy][ix].unstable)
                .map_or(f64::INFINITY, |iy| ys[iy])
        })
        .collect();
    for w in crit.windows(2) {
        assert!(w[1] >= w[0], "critical mu_brk falls with P_net: {crit:?}");
    }
    assert!(crit[0] <= 0.35, "unstable at low pressure: {crit:?}");
    assert!(
        crit[0] < crit[crit.len() - 1],
        "critical mu_brk does not rise: {crit:?}"
    );
    // Every point at P_net ≥ 1500 psi is stable over mu_brk 0.1…0.7.
    for (ix, &p) in xs.iter().enumerate().filter(|(_, &p)| p >= 1500.0) {
        for (iy, &mu) in ys.iter().enumerate() {
            assert!(
                !s[iy][ix].unstable && s[iy][ix].max_real < 0.0,
                "unstable at P_net = {p}, mu_brk = {mu}: max_real {}",
                s[iy][ix].max_real
            );
        }
    }
}

#[test]
fn stability_falls_with_friction_at_fixed_pressure() {
    for p_net in [200.0, 350.0, 500.0] {
        let (_, ys, s) = fig4(
            &params::<SingleWheel>(&[]),
            &format!("P_net={p_net}:{p_net}:1"),
            "mu_brk=0.1:0.7:25",
        );
        let mr: Vec<f64> = s.iter().map(|r| r[0].max_real).collect();
        for (k, w) in mr.windows(2).enumerate() {
            assert!(
                w[1] >= w[0] - 1e-9 * w[0].abs(),
                "P_net = {p_net}: max Re λ falls from {} to {} between mu_brk {} and {}",
                w[0],
                w[1],
                ys[k],
                ys[k + 1]
            );
        }
        assert!(mr[mr.len() - 1] > mr[0] + 5.0, "P_net = {p_net}: {mr:?}");
        assert!(
            s[s.len() - 1][0].unstable,
            "P_net = {p_net}: unstable at mu_brk 0.7"
        );
    }
}

#[test]
fn unstable_mode_frequency_band_and_trends() {
    let (xs, ys, s) = fig4(&params::<SingleWheel>(&[]), X, Y);
    let mut n = 0;
    for (iy, row) in s.iter().enumerate() {
        for (ix, g) in row.iter().enumerate() {
            if g.unstable {
                n += 1;
                assert!(
                    (140.0..=250.0).contains(&g.freq_hz),
                    "unstable mode at {} Hz (P_net {}, mu_brk {})",
                    g.freq_hz,
                    xs[ix],
                    ys[iy]
                );
            }
        }
    }
    assert!(n > 0);
    // The frequency moves with P_net (fixed mu_brk) and with mu_brk (fixed P_net).
    let f = |p: f64, mu: f64| {
        let (_, _, s) = fig4(
            &params::<SingleWheel>(&[("mu_brk", mu)]),
            &format!("P_net={p}:{p}:1"),
            &format!("mu_brk={mu}:{mu}:1"),
        );
        assert!(
            s[0][0].unstable,
            "P_net {p}, mu_brk {mu} should be unstable"
        );
        s[0][0].freq_hz
    };
    let (a, b) = (f(150.0, 0.6), f(450.0, 0.6));
    assert!(b - a > 10.0, "P_net 150 → 450 psi at mu 0.6: {a} → {b} Hz");
    let (c, d) = (f(300.0, 0.4), f(300.0, 0.7));
    assert!((d - c).abs() > 3.0, "mu 0.4 → 0.7 at 300 psi: {c} → {d} Hz");
}

#[test]
fn no_instability_without_contact_nonlinearity_or_rod_offset() {
    for (what, sets) in [
        ("K2 = K3 = 0", vec![("K2", 0.0), ("K3", 0.0)]),
        ("d_e = 0", vec![("d_e", 0.0)]),
    ] {
        let (xs, ys, s) = fig4(&params::<SingleWheel>(&sets), X, Y);
        for (iy, row) in s.iter().enumerate() {
            for (ix, g) in row.iter().enumerate() {
                assert!(
                    !g.unstable,
                    "{what}: unstable at P_net {}, mu_brk {}: max_real {}",
                    xs[ix], ys[iy], g.max_real
                );
            }
        }
    }
    // Control: the same grid with the defaults is unstable somewhere (the test can fail).
    let (_, _, s) = fig4(&params::<SingleWheel>(&[]), X, Y);
    assert!(s.iter().flatten().any(|g| g.unstable));
}

#[test]
fn negative_damping_model_pressure_trend_and_closed_form() {
    let mut prev: Option<(f64, f64)> = None;
    for k in 0..30 {
        let p_net = 100.0 + 100.0 * k as f64;
        let p = params::<NegativeDamping>(&[("P_net", p_net)]);
        let ops = operating_points::<NegativeDamping>(&p).unwrap();
        assert_eq!(ops.len(), 1);
        let e = ops[0].eigenvalues[0];
        let g = |n: &str| p.get(n).unwrap();
        let (ro, ri) = (g("R_o"), g("R_i"));
        let r_eff = 2.0 / 3.0 * (ro.powi(3) - ri.powi(3)) / (ro.powi(2) - ri.powi(2));
        let expect = (-g("C_theta") + 2.0 * g("N") * g("mu_nd") * g("A_p") * p_net * r_eff)
            / (2.0 * g("I_theta"));
        assert!(
            (e.re - expect).abs() <= 1e-9 * expect.abs().max(1.0) + 1e-9 * e.im.abs(),
            "P_net {p_net}: Re λ = {} expected {expect}",
            e.re
        );
        if let Some((re0, f0)) = prev {
            assert!(e.re > re0, "Re λ must rise with P_net");
            assert!(
                (e.freq_hz - f0).abs() < 0.01 * f0,
                "frequency stays ≈ constant"
            );
        }
        prev = Some((e.re, e.freq_hz));
    }
    // Less stable at higher pressure: stable at 100 psi, unstable at 3000 psi (default slope).
    let lo = operating_points::<NegativeDamping>(&params::<NegativeDamping>(&[("P_net", 100.0)]))
        .unwrap();
    let hi = operating_points::<NegativeDamping>(&params::<NegativeDamping>(&[("P_net", 3000.0)]))
        .unwrap();
    assert!(!is_unstable(&lo[0].eigenvalues) && is_unstable(&hi[0].eigenvalues));
}

#[test]
fn single_wheel_operating_point_satisfies_eq35() {
    let p = params::<SingleWheel>(&[]);
    let mut e = Engine::<SingleWheel>::new(p.clone()).unwrap();
    let all = e.find_all().unwrap();
    assert_eq!(all.len(), 1);
    let op = &all[0];
    assert!(op.compressive);
    // Independent check of Eq. 35: forces and Ω̇_w at the state, q̇ = 0.
    let (n2, n1) = (SingleWheel::N2, SingleWheel::N1);
    let mut f = vec![0.0; n2];
    let mut r = vec![0.0; n1];
    SingleWheel::forces::<f64>(&p, Regime::Linearized, &op.state, &mut f, &mut r);
    assert!(op.state[n2..2 * n2].iter().all(|v| *v == 0.0));
    let f_hyd = p.get("P_net").unwrap() * p.get("A_p").unwrap();
    // Force scale: the largest term of the balance (hydraulic load; brake torque for moments).
    let names: Vec<&str> = SingleWheel::output_info().iter().map(|o| o.name).collect();
    let mut out = vec![0.0; names.len()];
    SingleWheel::outputs::<f64>(&p, Regime::Linearized, &op.state, &mut out);
    let torque = out[names.iter().position(|n| *n == "T").unwrap()];
    let scale = f_hyd.max(torque.abs());
    let fmax = f.iter().fold(0.0f64, |a, v| a.max(v.abs()));
    assert!(fmax <= 1e-9 * scale, "max |F_i| = {fmax} lb, scale {scale}");
    // Ω̇_w row: I_w Ω̇_w = −T + F_drag R_r, relative to T.
    let iw = p.get("I_w").unwrap();
    assert!(
        (r[0] * iw).abs() <= 1e-9 * torque.abs(),
        "I_w Ω̇ = {}",
        r[0] * iw
    );
    assert!(op.residual_rel <= 1e-9);
    // T = F_drag R_r at the point (Eq. 35, last row).
    let drag = out[names.iter().position(|n| *n == "F_drag").unwrap()];
    let rr = p.get("R_r").unwrap();
    assert!((torque - drag * rr).abs() <= 1e-9 * torque.abs());
}

#[test]
fn lighter_wheel_load_has_a_second_unstable_operating_point() {
    // W = 12000 lb, P_net = 2000 psi, mu_brk = 0.5: T/(W R_r) ≈ 0.557 lies between μ_grd at
    // S = 1 (0.49) and its peak (0.75), so μ_grd(S) = T/(W R_r) has a root on the rising branch
    // (S ≈ 0.056) and one on the falling branch (S ≈ 0.57).
    let p = params::<SingleWheel>(&[("W", 12000.0), ("P_net", 2000.0), ("mu_brk", 0.5)]);
    let ops = operating_points::<SingleWheel>(&p).unwrap();
    assert_eq!(ops.len(), 2, "{ops:#?}");
    let slip =
        |o: &squeal_analysis::OperatingPoint| o.outputs.iter().find(|(n, _)| n == "S").unwrap().1;
    let (a, b) = (&ops[0], &ops[1]);
    assert!(a.primary && !b.primary);
    assert!(
        slip(a) < 0.1 && slip(b) > 0.3,
        "S = {}, {}",
        slip(a),
        slip(b)
    );
    assert!(
        !is_unstable(&a.eigenvalues),
        "primary stable: {:?}",
        a.eigenvalues[0]
    );
    let top = b.eigenvalues[0];
    assert!(
        top.re > 0.0 && top.im == 0.0,
        "falling branch: positive real eigenvalue, got {top:?}"
    );
    assert!(a.residual <= 1e-9 && b.residual <= 1e-9);
    // The map's reduced count finds the second point as well.
    let g = sw_map(&p, "P_net=2000:2000:1", "mu_brk=0.5:0.5:1", Count::Reduced);
    let s = g[0].summary();
    assert_eq!(s.n_operating_points, 2);
    assert!(!s.unstable, "the map reports the primary point's stability");
}

#[test]
fn reduced_count_of_the_map_matches_the_full_search() {
    let p = params::<SingleWheel>(&[("W", 12000.0)]);
    let (x, y) = ("P_net=200:3000:8", "mu_brk=0.1:0.7:7");
    let red = sw_map(&p, x, y, Count::Reduced);
    let full = sw_map(&p, x, y, Count::Full);
    let (mut twos, mut nones) = (0, 0);
    for (k, (a, b)) in red.iter().zip(&full).enumerate() {
        let (sa, sb) = (a.summary(), b.summary());
        assert_eq!(
            sa.n_operating_points, sb.n_operating_points,
            "grid point {k}"
        );
        if sa.n_operating_points > 0 {
            assert!((sa.max_real - sb.max_real).abs() <= 1e-6 * sb.max_real.abs().max(1.0));
        }
        twos += usize::from(sa.n_operating_points == 2);
        nones += usize::from(sa.n_operating_points == 0);
    }
    assert!(
        twos > 0 && nones > 0,
        "the grid covers one-, two- and no-root regions"
    );
}

#[test]
fn skidding_wheel_has_no_operating_point_and_says_why() {
    let p = params::<SingleWheel>(&[("W", 10000.0), ("P_net", 3000.0), ("mu_brk", 0.7)]);
    let e = operating_points::<SingleWheel>(&p).unwrap_err();
    assert!(
        matches!(e, squeal_analysis::Error::NoOperatingPoint(_)),
        "{e:?}"
    );
    let e = e.to_string();
    // The model's declared hint, with the values of both sides over the scanned states.
    assert!(e.contains("the wheel skids"), "{e}");
    assert!(
        e.contains("(T > F_drag * R_r at every balanced state: T ≥ ")
            && e.contains(", F_drag * R_r ≤ "),
        "{e}"
    );
    assert!(!e.contains('\n'));
}

#[test]
fn mode_shapes_name_the_unstable_mode() {
    let p = params::<SingleWheel>(&[("P_net", 300.0), ("mu_brk", 0.5)]);
    let sets = squeal_analysis::modes::modes::<SingleWheel>(&p).unwrap();
    let set = &sets[0];
    assert!(set.point.primary);
    let m = &set.modes[0];
    assert!(m.eigen.re > 0.0 && (140.0..=250.0).contains(&m.eigen.freq_hz));
    // Per-kind normalization: the largest translation and the largest rotation have modulus 1.
    let amp: Vec<f64> = m.shape.iter().map(|(a, b)| a.hypot(*b)).collect();
    let kinds: Vec<_> = SingleWheel::dofs().iter().map(|d| d.kind).collect();
    for kind in [
        squeal_runtime::DofKind::Translation,
        squeal_runtime::DofKind::Rotation,
    ] {
        let top = amp
            .iter()
            .zip(&kinds)
            .filter(|(_, k)| **k == kind)
            .map(|(a, _)| *a)
            .fold(0.0, f64::max);
        assert!((top - 1.0).abs() < 1e-12, "{kind:?}: {top}");
    }
    let dom = m.dominant_dofs(&set.dofs);
    assert!(!dom.is_empty());
}
