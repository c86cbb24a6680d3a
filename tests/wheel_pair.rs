//! The fore-aft wheel pair: two single-wheel instances sharing the centre lug.
//!
//! * the dual-number Jacobian of `forces`/`rate` equals Richardson-extrapolated central
//!   differences (32 states, both regimes);
//! * with identical brakes every (non-degenerate) oscillatory mode is in-phase (θ_s phases equal,
//!   rod loads add on the lug) or out-of-phase (θ_s 180° apart, rod loads cancel, lug at rest);
//! * in an out-of-phase mode the lug is quiescent, so that family is the single-wheel model with
//!   a rigid lug (K_lug = 1e12): its eigenvalues match; with the lug made rigid in the pair as
//!   well, the pair's spectrum is the single wheel's, each eigenvalue twice;
//! * in an in-phase mode both rods load the lug equally, so that family is the single-wheel
//!   model with half the lug (m_lug/2, C_lug/2, K_lug/2) — including the lug-carrying in-phase
//!   mode (~390-430 Hz) that the compliant lug makes unstable at high pressure;
//! * the default wheel-pair map (8 × 7 over P_net 100…3000 psi × μ_brk 0.1…0.7): measured family
//!   statistics (printed), with the properties that hold asserted.

use num_dual::Dual64;
use squeal_analysis::family::classify_mode;
use squeal_analysis::stability::{pairs_once, spectral_radius};
use squeal_analysis::{Family, FamilyInfo};
use squeal_models::{SingleWheel, WheelPair};
use squeal_runtime::eigen::{eigenvalues, eigenvector, C64, VECTOR_TOL};
use squeal_runtime::equilibrium::{EquilibriumSolver, NewtonOptions, OperatingPoint};
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::linearize::state_matrix;
use squeal_runtime::{DofKind, Model, ParamSet, Regime};

type PairParams = <WheelPair as Model>::Params;
type SingleParams = <SingleWheel as Model>::Params;

const PRE: [&str; 2] = ["fore", "aft"];

fn op<M: Model>(p: &M::Params) -> OperatingPoint {
    let mut s = EquilibriumSolver::<M>::from_params(p.clone()).expect("valid parameters");
    s.solve_nominal(&NewtonOptions::default())
        .unwrap_or_else(|e| panic!("{}: no operating point: {e}", M::NAME))
}

/// The single-wheel parameter set of instance `inst` of a wheel-pair set.
fn single_of(p: &PairParams, inst: &str) -> SingleParams {
    let mut s = SingleParams::default();
    for info in SingleParams::info() {
        let v = p
            .get(info.name)
            .or_else(|| p.get(&format!("{inst}.{}", info.name)))
            .expect("every single-wheel parameter is shared or per-instance");
        *s.get_mut(info.name).unwrap() = v;
    }
    s
}

/// One mode of the pair (conjugate pairs once, im ≥ 0).
struct Mode {
    re: f64,
    im: f64,
    freq_hz: f64,
    /// `squeal_analysis::stability`'s verdict.
    unstable: bool,
    /// |v[y_lug]| relative to the largest DOF component of the eigenvector (0 without a shape).
    y_lug: f64,
}

/// Which modes get an eigenvector and a family.
#[derive(Clone, Copy, PartialEq)]
enum Shapes {
    All,
    Unstable,
}

/// Modes of the pair at `o` with the family (from the pair the model text declares) of each
/// oscillatory mode that gets a shape.
fn families(p: &PairParams, o: &OperatingPoint, shapes: Shapes) -> Vec<(Mode, Option<FamilyInfo>)> {
    let n = WheelPair::N_STATE;
    let mut ws = Workspace::<WheelPair>::new(p.clone()).unwrap();
    let a = state_matrix(&mut ws, &o.state).unwrap();
    let eigs = pairs_once(&eigenvalues(&a, n).unwrap());
    let rho = spectral_radius(&eigs);
    let i_lug = WheelPair::dofs()
        .iter()
        .position(|d| d.name == "y_lug")
        .unwrap();
    eigs.iter()
        .map(|e| {
            let mut m = Mode {
                re: e.re,
                im: e.im,
                freq_hz: e.freq_hz,
                unstable: e.is_unstable_in(rho),
                y_lug: 0.0,
            };
            if e.im <= 0.0 || (shapes == Shapes::Unstable && !m.unstable) {
                return (m, None);
            }
            let (v, _) = eigenvector(&a, n, C64::new(e.re, e.im), VECTOR_TOL).expect("eigenvector");
            let v: Vec<C64> = v.iter().copied().collect();
            let n2 = WheelPair::N2;
            let top = WheelPair::dofs()
                .iter()
                .enumerate()
                .map(|(i, d)| match d.kind {
                    DofKind::FirstOrder => v[n2 + i].norm(),
                    _ => v[i].norm(),
                })
                .fold(0.0, f64::max);
            m.y_lug = v[i_lug].norm() / top;
            let f = classify_mode::<WheelPair>(p, &o.state, &v)
                .expect("wheel_pair declares its pair")
                .expect("classify");
            (m, Some(f))
        })
        .collect()
}

/// `[force; rate]` of the pair.
fn rhs(p: &PairParams, regime: Regime, s: &[f64]) -> Vec<f64> {
    let (mut f, mut r) = (vec![0.0; WheelPair::N2], vec![0.0; WheelPair::N1]);
    WheelPair::forces(p, regime, s, &mut f, &mut r);
    f.extend(r);
    f
}

#[test]
fn dual_jacobian_matches_finite_differences() {
    let mut p = PairParams::default();
    *p.get_mut("aft.d_e").unwrap() = 7.0; // unequal brakes: no symmetry hides an error
    p.C_eq_xs = 3.0;
    p.C_eq_theta = 40.0;
    let o = op::<WheelPair>(&p);
    let n = WheelPair::N_STATE;
    let mut perturbed = o.state.clone();
    let mut rng = squeal_testkit::Rng(11);
    for (i, x) in perturbed.iter_mut().enumerate() {
        // small rates and displacements around the operating point (deterministic)
        let u = rng.uniform();
        *x += if i < 2 * WheelPair::N2 {
            1e-3 * (u - 0.5)
        } else {
            0.5 * (u - 0.5)
        };
    }
    for state in [&o.state, &perturbed] {
        for regime in [Regime::Linearized, Regime::Nonlinear] {
            let rows = WheelPair::N2 + WheelPair::N1;
            let (mut f, mut r) = (
                vec![Dual64::from(0.0); WheelPair::N2],
                vec![Dual64::from(0.0); WheelPair::N1],
            );
            for j in 0..n {
                let sd: Vec<Dual64> = state
                    .iter()
                    .enumerate()
                    .map(|(k, &v)| Dual64::new(v, if k == j { 1.0 } else { 0.0 }))
                    .collect();
                WheelPair::forces(&p, regime, &sd, &mut f, &mut r);
                let h = 1e-4
                    * state[j]
                        .abs()
                        .max(if j < WheelPair::N2 { 1e-3 } else { 1e-1 });
                let d = |h: f64| {
                    let (mut a, mut b) = (state.clone(), state.clone());
                    a[j] += h;
                    b[j] -= h;
                    let (fa, fb) = (rhs(&p, regime, &a), rhs(&p, regime, &b));
                    fa.iter()
                        .zip(&fb)
                        .map(|(x, y)| (x - y) / (2.0 * h))
                        .collect::<Vec<_>>()
                };
                let (d1, d2) = (d(h), d(h / 2.0));
                for i in 0..rows {
                    let fd = (4.0 * d2[i] - d1[i]) / 3.0;
                    let exact = if i < WheelPair::N2 {
                        f[i].eps
                    } else {
                        r[i - WheelPair::N2].eps
                    };
                    let scale = exact.abs().max(fd.abs()).max(1e-6);
                    assert!(
                        (exact - fd).abs() <= 1e-5 * scale,
                        "{regime:?} ∂row{i}/∂s{j} ({}): dual {exact:e} vs FD {fd:e}",
                        WheelPair::dofs()[j.min(WheelPair::N2 - 1)].name
                    );
                }
            }
        }
    }
}

/// Eigenvalue `m` is degenerate when another mode has (numerically) the same eigenvalue: the
/// eigenvectors of a double eigenvalue are any combination, so no family is defined.
fn degenerate(m: &Mode, all: &[(Mode, Option<FamilyInfo>)]) -> bool {
    let z = C64::new(m.re, m.im);
    all.iter()
        .filter(|(o, _)| (C64::new(o.re, o.im) - z).norm() <= 1e-6 * z.norm())
        .count()
        > 1
}

#[test]
fn identical_brakes_give_in_phase_and_out_of_phase_families() {
    let p = PairParams::default();
    let o = op::<WheelPair>(&p);
    let all = families(&p, &o, Shapes::All);
    let (mut n_in, mut n_out) = (0, 0);
    let mut text = String::new();
    for (m, f) in &all {
        let Some(f) = f else { continue };
        if degenerate(m, &all) {
            continue;
        }
        let l = f.loads.as_ref().unwrap();
        text += &format!(
            "{:7.1} Hz σ {:8.2}: {:12} Δθ {:7.2}°  lug/(|F_f|+|F_a|) {:.2e}  |y_lug| {:.1e}\n",
            m.freq_hz,
            m.re,
            f.family.label(PRE),
            f.phase_deg,
            l.ratio,
            m.y_lug
        );
        let ratio = f.phase_amplitude[0] / f.phase_amplitude[1];
        // (1e-2: nearly degenerate pairs, e.g. two 81.9 Hz modes 2e-4 apart, have less accurate vectors)
        assert!(
            (ratio - 1.0).abs() < 1e-2,
            "{text}equal θ_s amplitudes: {ratio}"
        );
        match f.family {
            Family::InPhase => {
                n_in += 1;
                assert!(f.phase_deg.abs() < 1.0, "{text}");
                assert!(l.ratio > 0.99, "{text}rod loads add on the lug");
            }
            Family::OutOfPhase => {
                n_out += 1;
                assert!(f.phase_deg.abs() > 179.0, "{text}");
                assert!(l.ratio < 1e-2, "{text}rod loads cancel on the lug");
                assert!(m.y_lug < 1e-3, "{text}the lug is quiescent");
            }
            Family::Localized(_) => panic!("{text}identical brakes: no localized mode"),
        }
    }
    println!("{text}");
    assert!(
        n_in >= 5 && n_out >= 5,
        "{text}both families: {n_in} in, {n_out} out"
    );
    // the default point squeals in the out-of-phase family, in the flight-test band 180–250 Hz
    let (m, f) = all
        .iter()
        .filter(|(m, _)| m.unstable && m.im > 0.0)
        .max_by(|a, b| a.0.re.total_cmp(&b.0.re))
        .expect("the default point is unstable");
    assert_eq!(f.as_ref().unwrap().family, Family::OutOfPhase, "{text}");
    assert!((180.0..250.0).contains(&m.freq_hz), "{}", m.freq_hz);
}

/// Eigenvalues of the single-wheel model (K_lug = 1e12) of instance `fore` of `p`, without the
/// rigid-lug mode itself.
fn rigid_single(p: &PairParams) -> Vec<C64> {
    let mut s = single_of(p, "fore");
    s.K_lug = 1e12;
    let o = op::<SingleWheel>(&s);
    let mut ws = Workspace::<SingleWheel>::new(s.clone()).unwrap();
    let a = state_matrix(&mut ws, &o.state).unwrap();
    let lug = (s.K_lug / s.m_lug).sqrt();
    eigenvalues(&a, SingleWheel::N_STATE)
        .unwrap()
        .into_iter()
        .filter(|z| z.im.abs() < 0.1 * lug)
        .collect()
}

fn nearest(z: C64, set: &[C64]) -> f64 {
    set.iter()
        .map(|w| (w - z).norm())
        .fold(f64::INFINITY, f64::min)
}

/// Every non-degenerate mode of `family` among `all` is an eigenvalue of `reference` to 1e-5
/// relative (`what` names the reference in the message); returns how many were compared.
fn assert_family_in(
    all: &[(Mode, Option<FamilyInfo>)],
    family: Family,
    reference: &[C64],
    what: &str,
) -> usize {
    let mut n = 0;
    for (m, f) in all {
        if !f.as_ref().is_some_and(|f| f.family == family) || degenerate(m, all) {
            continue;
        }
        let z = C64::new(m.re, m.im);
        let d = nearest(z, reference);
        assert!(d <= 1e-5 * z.norm(), "{family:?} {z} is {d:e} from {what}");
        n += 1;
    }
    n
}

#[test]
fn out_of_phase_family_is_the_single_wheel_with_a_rigid_lug() {
    // (a) compliant lug (the defaults): every out-of-phase mode is a rigid-lug single-wheel mode
    let p = PairParams::default();
    let single = rigid_single(&p);
    let o = op::<WheelPair>(&p);
    let all = families(&p, &o, Shapes::All);
    let n = assert_family_in(
        &all,
        Family::OutOfPhase,
        &single,
        "the rigid-lug single wheel",
    );
    assert!(n >= 5, "{n} out-of-phase modes");
    // ... and the in-phase modes are not (the compliant lug moves them)
    let moved = all
        .iter()
        .filter(|(m, f)| {
            f.as_ref().is_some_and(|f| f.family == Family::InPhase)
                && nearest(C64::new(m.re, m.im), &single) > 1e-3 * m.im
        })
        .count();
    assert!(
        moved >= 3,
        "{moved} in-phase modes moved by the compliant lug"
    );

    // (b) the lug rigid in the pair as well: the wheels decouple, each single-wheel eigenvalue
    // appears twice (once per family), plus the lug mode
    let mut q = p.clone();
    q.K_lug = 1e12;
    let o = op::<WheelPair>(&q);
    let mut ws = Workspace::<WheelPair>::new(q.clone()).unwrap();
    let a = state_matrix(&mut ws, &o.state).unwrap();
    let lug = (q.K_lug / q.m_lug).sqrt();
    let pair: Vec<C64> = eigenvalues(&a, WheelPair::N_STATE)
        .unwrap()
        .into_iter()
        .filter(|z| z.im.abs() < 0.1 * lug)
        .collect();
    assert_eq!(pair.len(), 2 * single.len(), "{pair:?}");
    for z in &single {
        let close = pair
            .iter()
            .filter(|w| (*w - z).norm() <= 1e-5 * z.norm().max(1.0))
            .count();
        assert_eq!(
            close, 2,
            "single-wheel eigenvalue {z} appears {close} times in the pair"
        );
    }
}

#[test]
fn default_map_families() {
    let p = PairParams::default();
    let (nx, ny) = (8, 7);
    let (mut unstable_pts, mut out_most, mut in_most, mut both) = (0, 0, 0, 0);
    let mut table = String::from("P_net  mu_brk  unstable modes (Hz / growth 1/s / family)\n");
    for j in 0..ny {
        for i in 0..nx {
            let mut q = p.clone();
            q.P_net = 100.0 + 2900.0 * i as f64 / (nx - 1) as f64;
            q.mu_brk = 0.1 + 0.6 * j as f64 / (ny - 1) as f64;
            let o = op::<WheelPair>(&q);
            let fs = families(&q, &o, Shapes::Unstable);
            let un: Vec<(&Mode, Family)> = fs
                .iter()
                .filter(|(m, _)| m.unstable && m.im > 0.0)
                .map(|(m, f)| (m, f.as_ref().unwrap().family))
                .collect();
            table += &format!(
                "{:5.0}  {:.2}   {}\n",
                q.P_net,
                q.mu_brk,
                un.iter()
                    .map(|(m, f)| format!("{:.0}/{:.1}/{}", m.freq_hz, m.re, f.label(PRE)))
                    .collect::<Vec<_>>()
                    .join("  ")
            );
            for (_, f) in &un {
                assert!(
                    matches!(f, Family::InPhase | Family::OutOfPhase),
                    "identical brakes: {f:?}"
                );
            }
            let Some((top, fam)) = un.iter().max_by(|a, b| a.0.re.total_cmp(&b.0.re)) else {
                continue;
            };
            let _ = top;
            unstable_pts += 1;
            match fam {
                Family::OutOfPhase => out_most += 1,
                _ => in_most += 1,
            }
            let fin: Vec<f64> = un
                .iter()
                .filter(|x| x.1 == Family::InPhase)
                .map(|x| x.0.freq_hz)
                .collect();
            let fout: Vec<f64> = un
                .iter()
                .filter(|x| x.1 == Family::OutOfPhase)
                .map(|x| x.0.freq_hz)
                .collect();
            if !fin.is_empty() && !fout.is_empty() {
                both += 1;
                // where both families squeal, the out-of-phase one dominates and the in-phase
                // one sits below it in frequency (flight tests: 140–160 vs 180–250 Hz)
                assert_eq!(*fam, Family::OutOfPhase, "{table}");
                let max_in = fin.iter().copied().fold(0.0, f64::max);
                let min_out = fout.iter().copied().fold(f64::INFINITY, f64::min);
                assert!(
                    max_in < min_out,
                    "{table}in-phase {max_in} Hz vs out-of-phase {min_out} Hz"
                );
            }
        }
    }
    println!("{table}");
    println!(
        "unstable points {unstable_pts}: most unstable out-of-phase {out_most}, in-phase {in_most}; both families unstable at {both}"
    );
    assert!(unstable_pts > 0 && out_most > 0 && in_most > 0, "{table}");
    assert!(both > 0, "{table}");
}

/// Eigenvalues of the single-wheel model of instance `fore` of `p` with half the lug
/// (m_lug/2, C_lug/2, K_lug/2): the lug equation of one wheel when both rods load it equally.
fn half_lug_single(p: &PairParams) -> Vec<C64> {
    let mut s = single_of(p, "fore");
    s.m_lug *= 0.5;
    s.C_lug *= 0.5;
    s.K_lug *= 0.5;
    let o = op::<SingleWheel>(&s);
    let mut ws = Workspace::<SingleWheel>::new(s.clone()).unwrap();
    let a = state_matrix(&mut ws, &o.state).unwrap();
    eigenvalues(&a, SingleWheel::N_STATE).unwrap()
}

#[test]
fn in_phase_family_is_the_single_wheel_with_half_the_lug() {
    // In an in-phase mode of identical brakes both rods load the lug equally (Eq. 28 with
    // F_rod,fore = F_rod,aft): each wheel sees m_lug/2, C_lug/2, K_lug/2. This explains the
    // measured high-pressure behaviour of the default map: the in-phase mode that carries the
    // lug (~390-430 Hz with the compliant lug of wheel_pair.toml) is unstable at
    // P_net = 1500-2200 psi in the half-lug single wheel just as in the pair.
    for (p_net, lug_mode_unstable) in [(300.0, false), (2171.0, true)] {
        let p = PairParams {
            P_net: p_net,
            mu_brk: 0.4,
            ..Default::default()
        };
        let single = half_lug_single(&p);
        let o = op::<WheelPair>(&p);
        let all = families(&p, &o, Shapes::All);
        let what = format!("the half-lug single wheel at P_net {p_net}");
        let n = assert_family_in(&all, Family::InPhase, &single, &what);
        assert!(n >= 5, "P_net {p_net}: {n} in-phase modes");
        let top = all
            .iter()
            .filter(|(m, _)| m.im > 0.0)
            .max_by(|a, b| a.0.re.total_cmp(&b.0.re))
            .unwrap();
        let top_is_lug_mode = top.0.unstable
            && top.0.freq_hz > 350.0
            && top.1.as_ref().is_some_and(|f| f.family == Family::InPhase);
        assert_eq!(
            top_is_lug_mode, lug_mode_unstable,
            "P_net {p_net}: most unstable mode {:.1} Hz, Re {:.3}",
            top.0.freq_hz, top.0.re
        );
    }
}
