//! The calibration search of the complete brake models (docs/hydraulics.md §9): does a
//! physically plausible parameter set make `multi_stage_hydraulic` (or `single_wheel_hydraulic`,
//! `multi_stage`) show the paper's primary squeal — an unstable mode led by the piston-housing
//! torsion θ_s at 140–250 Hz at low pressure (P_net ≤ 600 psi), less unstable as the pressure
//! rises, at a carbon–carbon friction coefficient μ_brk ≤ 0.45?
//!
//! ```text
//! cargo run --release --example calibrate -- probe MODEL [--params FILE] [--set NAME=VALUE]...
//! cargo run --release --example calibrate -- search MODEL --samples N --seed S [--only K] [--params FILE] [--set ..]
//! ```
//!
//! `probe` prints, at each operating point of the evaluation grid, every mode of 100–300 Hz
//! (growth rate, frequency, the DOF with the largest kinetic-energy share and θ_s's share) and
//! the least stable mode of all. `search` draws N parameter sets uniformly (log-uniformly for
//! stiffnesses and moduli) from the model's plausible box (`plausible_box` below; every range
//! with its source in the parameter file's comments), derives the dependent values (disc masses
//! and inertias from thickness and density, I_θ from the parts, the backing plate's tube node),
//! scores each by the largest growth rate of a θ_s-led 140–250 Hz mode over the low-pressure
//! grid, and prints the best sets with their score, the same mode at high pressure, and the
//! sets as `--set` arguments. Deterministic for a given seed (the test kit's PRNG). The
//! evaluation is the library's own: the primary operating point from Newton at the nominal
//! state (the full search where that fails), the state matrix of Eq. 39, its eigenvalues and
//! eigenvectors, the kinetic-energy shares with the model's mass matrix.

use rayon::prelude::*;
use squeal_analysis::Study;
use squeal_models::{ModelVisitor, MultiStage, MultiStageHydraulic, SingleWheelHydraulic};
use squeal_runtime::eigen::{eigenvalues, eigenvector, C64};
use squeal_runtime::equilibrium::{EquilibriumSolver, NewtonOptions};
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::linearize::state_matrix;
use squeal_runtime::{Model, ParamSet};
use squeal_testkit::Rng;
use std::path::PathBuf;

/// The primary-squeal band of the paper (Sec. I.B, flight tests: 140–160 Hz in phase, 180–250 Hz
/// out of phase).
const BAND: (f64, f64) = (140.0, 250.0);
/// Low-pressure evaluation grid (P_net, μ_brk): where the paper's squeal occurs.
const LOW: [(f64, f64); 8] = [
    (100.0, 0.3),
    (200.0, 0.3),
    (400.0, 0.3),
    (600.0, 0.3),
    (100.0, 0.45),
    (200.0, 0.45),
    (400.0, 0.45),
    (600.0, 0.45),
];
/// High-pressure points at which the squeal should have died out.
const HIGH: [(f64, f64); 2] = [(1000.0, 0.3), (1000.0, 0.45)];

/// One mode of an operating point.
#[derive(Clone, Debug)]
struct ModeInfo {
    re: f64,
    hz: f64,
    lead: String,
    theta_share: f64,
}

/// Modes of the primary operating point at (P_net, μ): those of 100–300 Hz with their shares,
/// and the largest growth rate of all. `None`: no compressive operating point.
fn modes_at<M: Model>(p: &M::Params) -> Option<(Vec<ModeInfo>, f64)> {
    let mut solver = EquilibriumSolver::<M>::from_params(p.clone()).ok()?;
    let point = match solver.solve_nominal(&NewtonOptions::default()) {
        Ok(op) if M::min_contact_compression(p, &op.state).is_none_or(|c| c >= 0.0) => op.state,
        _ => {
            let study = Study::<M>::new(p.clone()).ok()?;
            let pts = study.operating_points().ok()?;
            let pt = pts.into_iter().find(|o| o.primary)?;
            if !pt.compressive {
                return None;
            }
            pt.state.iter().map(|x| x.1).collect()
        }
    };
    let mut ws = Workspace::<M>::new(p.clone()).ok()?;
    let a = state_matrix(&mut ws, &point).ok()?;
    let n = M::N_STATE;
    let ev = eigenvalues(&a, n).ok()?;
    let max_re = ev.iter().map(|l| l.re).fold(f64::NEG_INFINITY, f64::max);
    let n2 = M::N2;
    let mut mass = vec![0.0; n2 * n2];
    M::mass_matrix(p, &mut mass);
    let dofs = M::dofs();
    let theta = dofs.iter().position(|d| d.name == "theta_s");
    let mut out = Vec::new();
    for l in ev.iter().filter(|l| l.im > 0.0) {
        let hz = l.im / (2.0 * std::f64::consts::PI);
        if !(100.0..=300.0).contains(&hz) {
            continue;
        }
        let Ok((v, _)) = eigenvector(&a, n, *l, 1e-6) else {
            continue;
        };
        let share: Vec<f64> = (0..n2)
            .map(|i| {
                let mv: C64 = (0..n2).map(|j| v[j] * mass[i * n2 + j]).sum();
                (v[i].conj() * mv).re
            })
            .collect();
        let total: f64 = share.iter().sum();
        let (lead, _) = share
            .iter()
            .enumerate()
            .max_by(|a, b| a.1.total_cmp(b.1))
            .unwrap();
        out.push(ModeInfo {
            re: l.re,
            hz,
            lead: dofs[lead].name.to_string(),
            theta_share: theta.map_or(0.0, |t| share[t] / total),
        });
    }
    Some((out, max_re))
}

/// The growth rate of the least stable θ_s-led mode of the band (NaN: none, or no operating
/// point).
fn theta_band_growth(modes: &[ModeInfo]) -> f64 {
    modes
        .iter()
        .filter(|m| m.hz >= BAND.0 && m.hz <= BAND.1 && m.lead == "theta_s")
        .map(|m| m.re)
        .fold(f64::NAN, f64::max)
}

fn with_point<P: ParamSet + Clone>(p: &P, p_net: f64, mu: f64) -> P {
    let mut q = p.clone();
    *q.get_mut("P_net").unwrap() = p_net;
    *q.get_mut("mu_brk").unwrap() = mu;
    q
}

/// The score of a set: the largest θ_s-led band growth over the low-pressure grid, that growth
/// at the high-pressure points, and the largest growth of any mode over the low grid.
fn score<M: Model>(p: &M::Params) -> (f64, f64, f64) {
    let (mut low, mut high, mut any) = (f64::NAN, f64::NAN, f64::NAN);
    for (pn, mu) in LOW {
        if let Some((m, max_re)) = modes_at::<M>(&with_point(p, pn, mu)) {
            low = low.max(theta_band_growth(&m));
            any = any.max(max_re);
        }
    }
    for (pn, mu) in HIGH {
        if let Some((m, _)) = modes_at::<M>(&with_point(p, pn, mu)) {
            high = high.max(theta_band_growth(&m));
        }
    }
    (low, high, any)
}

/// How a box parameter is drawn.
#[derive(Clone, Copy)]
enum Draw {
    Lin,
    Log,
}

/// The plausible box of a model: (parameter, low, high, law). Sources: the comments of
/// models/params/multi_stage.toml and models/params/single_wheel_hydraulic.toml.
fn plausible_box(model: &str) -> Vec<(&'static str, f64, f64, Draw)> {
    use Draw::*;
    let hydraulic = vec![
        ("B_e", 2.0e4, 2.0e5, Log),
        ("vol_cav", 1.0, 4.0, Lin),
        ("D_L", 0.19, 0.375, Lin),
        ("D_L0", 0.19, 0.5, Lin),
        ("c_ph", 1.0e-7, 2.0e-6, Log),
    ];
    let stack = vec![
        ("K1", 3.0e3, 3.0e4, Log),
        ("K2", 1.0e4, 1.0e6, Log),
        ("K3", 1.0e8, 5.0e9, Log),
        ("K_sp", 1.0e5, 4.0e6, Log),
        ("K_bk", 5.0e4, 1.0e6, Log),
        ("K_bp", 1.0e6, 1.0e8, Log),
        ("K_FPH", 1.0e6, 2.0e7, Log),
        ("K_FTP", 1.0e6, 2.0e7, Log),
        ("K_rod", 1.0e5, 5.0e5, Log),
        ("R_e", 9.0, 15.0, Lin),
        ("L_tt[1]", 1.0, 6.0, Lin),
        ("K_bx", 5.0e6, 3.0e7, Log),
        ("K_hx", 5.0e6, 1.0e8, Log),
        ("t_pp", 0.7, 1.0, Lin),
        ("t_sta", 1.0, 1.4, Lin),
        ("t_rot", 1.0, 1.5, Lin),
        ("t_bp", 0.7, 1.0, Lin),
        ("rho_c", 0.060, 0.065, Lin),
        ("C_theta", 200.0, 2000.0, Log),
    ];
    match model {
        "multi_stage" => stack,
        "multi_stage_hydraulic" => stack.into_iter().chain(hydraulic).collect(),
        "single_wheel_hydraulic" => {
            let mut b = hydraulic;
            b.extend([
                ("K1", 300.0, 3000.0, Log),
                ("K2", 100.0, 1.0e4, Log),
                ("K3", 1.0e5, 5.0e6, Log),
                ("K_phi_s", 5.0e5, 8.0e6, Log),
                ("K_rod", 1.0e5, 5.0e5, Log),
                ("R_e", 9.0, 15.0, Lin),
                ("d_e", 4.0, 12.0, Lin),
                ("C_theta", 200.0, 2000.0, Log),
            ]);
            b
        }
        _ => Vec::new(),
    }
}

/// Apply one drawn value, and the dependent ones once all are drawn (`finish`).
fn apply<P: ParamSet>(p: &mut P, name: &str, v: f64) {
    match p.get_mut(name) {
        Some(x) => *x = v,
        None => {
            // a family set as a whole (K1 sets every face)
            let mut k = 1;
            while let Some(x) = p.get_mut(&format!("{name}[{k}]")) {
                *x = v;
                k += 1;
            }
        }
    }
}

/// The values that follow from the drawn ones: carbon discs of the drawn thicknesses and
/// density (mass 0.065 A t / g, diametral inertia m ((R_o² + R_in²)/4 + t²/12)), I_θ as the sum
/// of the non-rotating parts' polar inertias, tube node 5 at the backing plate's centre, the
/// bushings' moment stiffness K_F l²/12 (l = 1.4 in), orifices as wide as their passages.
fn finish<P: ParamSet>(p: &mut P, rho_c: Option<f64>) {
    let g = |p: &P, k: &str| p.get(k);
    if let (Some(rho), Some(ro), Some(rsp), Some(ri), Some(rw)) =
        (rho_c, g(p, "R_o"), g(p, "R_sp"), g(p, "R_i"), g(p, "R_w"))
    {
        if g(p, "t_pp").is_some() {
            let pi = std::f64::consts::PI;
            let a_stat = pi * (ro * ro - rsp * rsp);
            let a_rot = pi * (rw * rw - ri * ri);
            let d = rho / 386.09;
            for (m, i, t, area, r1, r2) in [
                ("m_pp", "I_pp", "t_pp", a_stat, ro, rsp),
                ("m_sta", "I_sta", "t_sta", a_stat, ro, rsp),
                ("m_bp", "I_bp", "t_bp", a_stat, ro, rsp),
                ("m_rot", "I_rot", "t_rot", a_rot, rw, ri),
            ] {
                let t = g(p, t).unwrap();
                let mass = d * area * t;
                *p.get_mut(m).unwrap() = mass;
                *p.get_mut(i).unwrap() = mass * ((r1 * r1 + r2 * r2) / 4.0 + t * t / 12.0);
            }
        }
    }
    // no restrictor inserts: every orifice is its passage's bore
    if let (Some(dl), Some(dl0)) = (g(p, "D_L"), g(p, "D_L0")) {
        apply(p, "d_or", dl);
        apply(p, "d_in", dl0);
    }
    if let (Some(kf), Some(kt)) = (g(p, "K_FPH"), g(p, "K_FTP")) {
        *p.get_mut("K_MPH").unwrap() = kf * 1.4f64.powi(2) / 12.0;
        *p.get_mut("K_MTP").unwrap() = kt * 1.4f64.powi(2) / 12.0;
    }
    if let Some(t_pp) = g(p, "t_pp") {
        // tube node 5 at the backing plate's centre, I_θ from the parts (docs/multi_stage.md §3)
        let (m_pp, m_sta, m_bp) = (
            g(p, "m_pp").unwrap(),
            g(p, "m_sta").unwrap(),
            g(p, "m_bp").unwrap(),
        );
        let (t_sta, t_rot, t_bp) = (
            g(p, "t_sta").unwrap(),
            g(p, "t_rot").unwrap(),
            g(p, "t_bp").unwrap(),
        );
        let n_rot = 5.0;
        let m_spl = m_pp + (n_rot - 1.0) * m_sta;
        let s1 =
            (n_rot - 1.0) * (t_pp - t_sta / 2.0) + (t_rot + t_sta) * (n_rot - 1.0) * n_rot / 2.0;
        let c_spl = (m_pp * t_pp / 2.0 + m_sta * s1) / m_spl;
        let z_bp_4 = t_pp + n_rot * t_rot + (n_rot - 1.0) * t_sta + t_bp / 2.0 - c_spl;
        *p.get_mut("L_tt[4]").unwrap() = z_bp_4;
        let (ro, rsp) = (g(p, "R_o").unwrap(), g(p, "R_sp").unwrap());
        let l_tt: f64 = (1..=4).map(|k| g(p, &format!("L_tt[{k}]")).unwrap()).sum();
        let i_theta = (m_spl + m_bp) * (ro * ro + rsp * rsp) / 2.0
            + 2.0 * g(p, "I_tt[1]").unwrap()
            + g(p, "rhoA_tt").unwrap() * l_tt * 5.325f64.powi(2);
        *p.get_mut("I_theta").unwrap() = i_theta;
    }
}

struct Args {
    cmd: String,
    model: String,
    file: Option<PathBuf>,
    sets: Vec<(String, f64)>,
    samples: usize,
    seed: u64,
    keep: usize,
    only: Option<usize>,
}

fn parse_args() -> Result<Args, String> {
    let mut it = std::env::args().skip(1);
    let cmd = it
        .next()
        .ok_or("usage: calibrate probe|search MODEL [options]")?;
    let model = it.next().ok_or("missing MODEL")?;
    let mut a = Args {
        cmd,
        model,
        file: None,
        sets: Vec::new(),
        samples: 200,
        seed: 1,
        keep: 5,
        only: None,
    };
    while let Some(flag) = it.next() {
        let mut val = || it.next().ok_or(format!("{flag} needs a value"));
        match flag.as_str() {
            "--params" => a.file = Some(PathBuf::from(val()?)),
            "--set" => {
                let v = val()?;
                let (k, x) = v.split_once('=').ok_or(format!("--set {v}: NAME=VALUE"))?;
                let x: f64 = x.parse().map_err(|e| format!("--set {v}: {e}"))?;
                a.sets.push((k.to_string(), x));
            }
            "--samples" => a.samples = val()?.parse().map_err(|e| format!("--samples: {e}"))?,
            "--seed" => a.seed = val()?.parse().map_err(|e| format!("--seed: {e}"))?,
            "--keep" => a.keep = val()?.parse().map_err(|e| format!("--keep: {e}"))?,
            "--only" => a.only = Some(val()?.parse().map_err(|e| format!("--only: {e}"))?),
            other => return Err(format!("unknown option {other}")),
        }
    }
    if a.samples > 1_000_000 {
        return Err("--samples is at most 1000000".into());
    }
    Ok(a)
}

struct Run<'a>(&'a Args);

impl ModelVisitor for Run<'_> {
    type Output = Result<(), String>;
    fn visit<M: Model>(self) -> Self::Output {
        let a = self.0;
        let study = Study::<M>::resolve(a.file.as_deref(), &a.sets).map_err(|e| e.to_string())?;
        let base = study.params().clone();
        match a.cmd.as_str() {
            "probe" => {
                for (pn, mu) in LOW.iter().chain(HIGH.iter()) {
                    match modes_at::<M>(&with_point(&base, *pn, *mu)) {
                        None => {
                            println!("P_net {pn:6.0} mu {mu:.2}: no compressive operating point")
                        }
                        Some((modes, max_re)) => {
                            println!(
                                "P_net {pn:6.0} mu {mu:.2}: least stable of all {max_re:+8.2} 1/s; theta_s-led band {:+.2}",
                                theta_band_growth(&modes)
                            );
                            for m in &modes {
                                println!(
                                    "    {:7.1} Hz {:+8.2} 1/s  lead {:10} theta_s {:.2}",
                                    m.hz, m.re, m.lead, m.theta_share
                                );
                            }
                        }
                    }
                }
                Ok(())
            }
            "search" => {
                let bx = plausible_box(&a.model);
                if bx.is_empty() {
                    return Err(format!("no plausible box for {}", a.model));
                }
                let mut rng = Rng(a.seed);
                let draws: Vec<Vec<f64>> = (0..a.samples)
                    .map(|_| {
                        bx.iter()
                            .map(|&(_, lo, hi, law)| {
                                let u = rng.range(0.0, 1.0);
                                match law {
                                    Draw::Lin => lo + u * (hi - lo),
                                    Draw::Log => (lo.ln() + u * (hi.ln() - lo.ln())).exp(),
                                }
                            })
                            .collect()
                    })
                    .collect();
                #[allow(clippy::type_complexity)]
                let mut results: Vec<(usize, (f64, f64, f64), M::Params)> = draws
                    .par_iter()
                    .enumerate()
                    .filter(|(k, _)| a.only.is_none_or(|o| o == *k))
                    .filter_map(|(k, d)| {
                        let mut p = base.clone();
                        let mut rho_c = None;
                        for (&(name, ..), &v) in bx.iter().zip(d) {
                            if name == "rho_c" {
                                rho_c = Some(v);
                            } else {
                                apply(&mut p, name, v);
                            }
                        }
                        finish(&mut p, rho_c);
                        p.validate().ok()?;
                        Some((k, score::<M>(&p), p))
                    })
                    .collect();
                let valid = results.len();
                results.retain(|r| r.1 .0.is_finite());
                results.sort_by(|x, y| y.1 .0.total_cmp(&x.1 .0));
                let squealing = results.iter().filter(|r| r.1 .0 > 0.0).count();
                println!(
                    "{}: {} samples (seed {}), {valid} valid, {} with a theta_s-led band mode, {squealing} of them unstable at low pressure",
                    a.model,
                    a.samples,
                    a.seed,
                    results.len()
                );
                for (k, (low, high, any), p) in results.iter().take(a.keep) {
                    println!(
                        "sample {k}: theta_s-led band growth at low pressure {low:+.2} 1/s, at 1000 psi {high:+.2}, largest growth of any mode {any:+.2}"
                    );
                    // every value the draw changed, the derived ones included
                    let sets: Vec<String> = <M::Params as ParamSet>::info()
                        .iter()
                        .filter_map(|info| {
                            let (v, b) = (p.get(info.name)?, base.get(info.name)?);
                            (v != b).then(|| format!("--set {}={v}", info.name))
                        })
                        .collect();
                    println!("    {}", sets.join(" "));
                }
                Ok(())
            }
            other => Err(format!("unknown command {other} (probe, search)")),
        }
    }
}

fn main() {
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("calibrate: {e}");
            std::process::exit(2);
        }
    };
    // the models the box is written for
    let known = [
        MultiStage::NAME,
        MultiStageHydraulic::NAME,
        SingleWheelHydraulic::NAME,
    ];
    let r = squeal_models::with_model(&args.model, Run(&args)).unwrap_or_else(|| {
        Err(format!(
            "unknown model {} (calibrated: {known:?})",
            args.model
        ))
    });
    if let Err(e) = r {
        eprintln!("calibrate: {e}");
        std::process::exit(1);
    }
}
