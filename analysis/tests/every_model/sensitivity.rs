//! Eigenvalue sensitivities (analysis/src/sensitivity.rs) against independent references:
//!
//! * every registered model: each `dλ/dp` equals finite differences of the recomputed
//!   eigenvalue — at `p ± h` the operating point by Newton from the unperturbed one (relative
//!   residual 1e-13, or twice what the residual's rounding allows), the state matrix there,
//!   all its eigenvalues, the one nearest λ — at [`SETS`] random parameter sets near the
//!   defaults (every differentiable parameter × a factor in [0.95, 1.05]), for the two least
//!   stable modes; relative error ≤ 1e-6 on every entry above the floor below.
//! * The difference quotient (`squeal_testkit::fd::jacobian_estimated`) is the Richardson
//!   tableau of central differences at the relative steps [`H0`], `H0/2`, … (at most
//!   [`LEVELS`]), each entry the tableau value of smallest estimated error together with that
//!   estimate. A parameter's column is refined until its entries above the floor have an
//!   estimated error of at most [`FD_SHARE`] of their tolerance, and tried again from larger
//!   steps where rounding stops it first, so the step and the order are chosen per parameter:
//!   the recomputed eigenvalues carry rounding noise, and near a coalescence of two modes
//!   their curvature is strong (on wheel_pair a single central-difference quotient errs by
//!   1.06e-6 at the relative step 2e-4 from rounding and by 1.6e-5 at 5e-4 from truncation),
//!   so no single step suits every entry. An entry is compared only where the quotient's own
//!   estimated error is at most [`FD_SHARE`] of the tolerance; the test reports per model how
//!   many entries it compared and skipped, above and below the floor, and fails if it skipped
//!   more than [`MAX_SKIPPED`] of those above the floor or compared fewer than `2 SETS` (a
//!   check that skips everything cannot fail).
//! * Parameters: every differentiable one at every set on the models of up to
//!   [`ALL_PARAMS_UP_TO`] states. On the larger ones (single_wheel_hydraulic and the
//!   `multi_stage*` models: 65 to 164 states, 105 to 197 parameters) each set checks the two
//!   strongest levers of its least stable mode and its twentieth of a seeded permutation of
//!   all the differentiable parameters, so that the [`SETS`] sets together check every
//!   parameter (asserted): each checked parameter costs at least four (typically five)
//!   operating points and eigen decompositions of the full state matrix, and all of them at every set would make the
//!   test minutes long. A parameter without a derivative at a set
//!   (`Sensitivities::not_differentiable_here`: `U_ring`, `U_inlet` = 0 of the hydraulic
//!   models) is not checked there. The sets run on as many threads as there are cores.
//! * `negative_damping`: the derivatives of its closed form (Eqs. 1–2, derived in
//!   docs/analyses-sensitivity.md) in every parameter;
//! * a double eigenvalue (negative_damping at critical damping: defective) and two identical
//!   decoupled oscillators (repeated, semi-simple) are reported as not differentiated, with the
//!   reason; a parameter with an infinite slope (`U_ring = 0`) is no lever and is named.
//!
//! The floor: an entry is compared as `p̃ dλ/dp` (`p̃ = max(|p|, h)`, the change per relative
//! change of p) and counts as above the floor when it exceeds both 1e-6 of the mode's largest
//! such entry and [`FLOOR`] `· |λ|`; below it the error must stay under 1e-6 of the floor
//! (absolute). The recomputed eigenvalues carry rounding noise (~1e-8 |λ| in a difference
//! quotient of relative step 2e-4 on multi_stage, ~1e-11 |λ| on single_wheel), so 1e-6
//! relative is resolvable only on entries above ~1e-2 |λ|; 5e-2 |λ| leaves a margin of five.

use squeal_analysis::operating_point::Engine;
use squeal_analysis::sensitivity::{at_root, REPEATED_GAP};
use squeal_analysis::{Lever, ModeSelection, Sensitivities, Study};
use squeal_models::{with_model, ModelVisitor, NegativeDamping, MODELS};
use squeal_runtime::eigen::{EigenWorkspace, C64};
use squeal_runtime::equilibrium::{
    EquilibriumError, EquilibriumSolver, NewtonOptions, OperatingPoint as Root,
};
use squeal_runtime::{Model, ParamSet, Regime};
use squeal_testkit::fd;
use squeal_testkit::Rng;

/// The floor on `p̃ dλ/dp` relative to `|λ|` (module docs).
const FLOOR: f64 = 5e-2;
/// Random parameter sets per model.
const SETS: usize = 20;
/// The first relative step of the tableau.
const H0: f64 = 1e-3;
/// At most this many steps in the tableau, `H0, H0/2, …`.
const LEVELS: usize = 5;
/// An entry is compared where the difference quotient's estimated error is at most this share
/// of the tolerance (1e-6 of the entry, or of the floor below it).
const FD_SHARE: f64 = 0.1;
/// The largest share of the entries above the floor that may be skipped for an inaccurate
/// difference quotient, per model.
const MAX_SKIPPED: f64 = 0.1;
/// Models with more states check a share of the parameters per set (module docs).
const ALL_PARAMS_UP_TO: usize = 40;

fn step(v: f64) -> f64 {
    if v == 0.0 {
        H0
    } else {
        H0 * v.abs()
    }
}

/// The defaults with every non-zero differentiable parameter × a factor in [0.95, 1.05), drawn
/// until valid.
fn near_defaults<P: ParamSet>(base: &P, rng: &mut Rng) -> P {
    loop {
        let mut p = base.clone();
        for k in P::differentiable() {
            let v = p.get_mut(P::info()[k].name).unwrap();
            if *v != 0.0 {
                *v *= rng.range(0.95, 1.05);
            }
        }
        if p.validate().is_ok() {
            return p;
        }
    }
}

/// The tightest relative residual asked of Newton.
const TIGHT: f64 = 1e-13;

/// The eigenvalues recomputed from scratch at changed parameters: the operating point by
/// Newton from the unperturbed one, the state matrix there, all its eigenvalues (balanced
/// Francis QR), the one nearest each unperturbed λ.
struct Recompute<M: Model> {
    solver: EquilibriumSolver<M>,
    eig: EigenWorkspace,
    a: Vec<f64>,
    /// Newton's tolerance: [`TIGHT`], or twice the smallest relative residual a solve could
    /// reach where the residual's rounding stays above it (~4e-13 on multi_stage, up to ~1e-10
    /// on the hydraulic models, whose pressure rows cancel terms of 300 psi).
    tol: f64,
}

impl<M: Model> Recompute<M> {
    fn new(p: &M::Params) -> Self {
        let n = M::N_STATE;
        Recompute {
            solver: EquilibriumSolver::<M>::from_params(p.clone()).unwrap(),
            eig: EigenWorkspace::new(n),
            a: vec![0.0; n * n],
            tol: TIGHT,
        }
    }

    /// The operating point at `p` by Newton from `guess` to [`Self::tol`] (raised once where
    /// it cannot be reached, and kept for the following solves). Where Newton from `guess`
    /// fails (on multi_stage_hydraulic at some sets it does for a change of P_net by 5e-4,
    /// where the library's continuation fails as well and its full search finds the point
    /// nearby), the library's primary point ([`Engine::primary`]), then Newton from it.
    fn root(&mut self, p: &M::Params, guess: &[f64], max_iter: usize) -> Root {
        self.solver.set_params(p.clone()).unwrap();
        if let Some(root) = self.newton(guess, max_iter) {
            return root;
        }
        // from the nominal state of `p` (`Model::initial_state`)
        let mut nominal = vec![0.0; M::N_STATE];
        M::initial_state(p, &mut nominal);
        if let Some(root) = self.newton(&nominal, 60) {
            return root;
        }
        let found = Engine::<M>::new(p.clone())
            .unwrap()
            .primary(Some(guess))
            .unwrap_or_else(|e| panic!("{}: {e}", M::NAME))
            .0;
        self.newton(&found.state, 60).unwrap_or(found)
    }

    fn newton(&mut self, guess: &[f64], max_iter: usize) -> Option<Root> {
        let opts = |tol| NewtonOptions {
            tol,
            max_iter,
            ..NewtonOptions::default()
        };
        loop {
            match self.solver.solve_from(guess, &opts(self.tol)) {
                Ok(root) => return Some(root),
                Err(EquilibriumError::NoConvergence { best_residual, .. })
                    if best_residual <= 1e-9 && best_residual >= self.tol =>
                {
                    self.tol = 2.0 * best_residual;
                }
                Err(_) => return None,
            }
        }
    }

    fn near(&mut self, p: &M::Params, guess: &[f64], lambdas: &[C64]) -> Vec<C64> {
        // a step of 1e-3 relative from the converged point: a few iterations
        let root = self.root(p, guess, 12);
        // Newton's last Jacobian gives the state matrix at its root
        self.solver
            .state_matrix(Regime::Linearized, &root.state, &mut self.a)
            .unwrap();
        let eigs = self.eig.eigenvalues(&self.a, M::N_STATE).unwrap();
        lambdas
            .iter()
            .map(|lambda| {
                *eigs
                    .iter()
                    .min_by(|a, b| (*a - lambda).norm().total_cmp(&(*b - lambda).norm()))
                    .unwrap()
            })
            .collect()
    }
}

/// A seeded permutation of `0..n` (Fisher–Yates).
fn permutation(n: usize, rng: &mut Rng) -> Vec<usize> {
    let mut v: Vec<usize> = (0..n).collect();
    for i in (1..n).rev() {
        let j = ((rng.uniform() * (i + 1) as f64) as usize).min(i);
        v.swap(i, j);
    }
    v
}

/// What the check of one model (or one of its parameter sets) found.
#[derive(Debug, Default)]
struct FdReport {
    /// Entries above the floor compared, and skipped for an inaccurate difference quotient.
    compared: usize,
    skipped: usize,
    /// Entries below the floor compared (absolute error against 1e-6 of the floor), skipped.
    compared_below: usize,
    skipped_below: usize,
    /// The largest relative error of an entry above the floor.
    worst: f64,
    /// The largest estimated relative error of a compared difference quotient above the floor.
    worst_fd: f64,
    /// Modes not differentiated (nearly defective or repeated).
    flagged: usize,
    /// Function evaluations of the difference quotients (operating point and eigenvalues).
    evaluations: usize,
    /// Per parameter (`ParamSet::info` order): checked at some set; without a derivative at
    /// some set (`Sensitivities::not_differentiable_here`).
    checked: Vec<bool>,
    no_derivative: Vec<bool>,
}

impl FdReport {
    fn merge(&mut self, o: FdReport) {
        self.compared += o.compared;
        self.skipped += o.skipped;
        self.compared_below += o.compared_below;
        self.skipped_below += o.skipped_below;
        self.worst = self.worst.max(o.worst);
        self.worst_fd = self.worst_fd.max(o.worst_fd);
        self.flagged += o.flagged;
        self.evaluations += o.evaluations;
        for (a, b) in self.checked.iter_mut().zip(o.checked) {
            *a |= b;
        }
        for (a, b) in self.no_derivative.iter_mut().zip(o.no_derivative) {
            *a |= b;
        }
    }
}

/// `dλ/dp` against the difference quotients at the parameter set `p`: every parameter with a
/// derivative (`share: None`), or on a large model the two strongest levers and `share`.
fn check_set<M: Model>(p: &M::Params, start: &[f64], share: Option<&[usize]>) -> FdReport {
    let info = M::Params::info();
    let mut r = FdReport {
        checked: vec![false; info.len()],
        no_derivative: vec![false; info.len()],
        ..FdReport::default()
    };
    let mut rec = Recompute::<M>::new(p);
    // the set's primary point (continued from the defaults' or by the library's search),
    // then to the tight tolerance
    let mut e = Engine::<M>::new(p.clone()).unwrap();
    let nominal = e.nominal().to_vec();
    let (found, _) = e
        .primary_from(&[start, &nominal])
        .unwrap_or_else(|err| panic!("{}: {err}", M::NAME));
    let root = rec.root(p, &found.state, 60);
    // the two least stable modes, or the one a one-DOF model has
    let k = e.eigenvalues(&root.state).unwrap().len().min(2);
    let sens: Sensitivities = at_root(&mut e, &root, ModeSelection::LeastStable(k))
        .unwrap_or_else(|err| panic!("{}: {err}", M::NAME));
    let index = |name: &str| info.iter().position(|i| i.name == name).unwrap();
    for n in &sens.not_differentiable_here {
        r.no_derivative[index(n)] = true;
    }
    let has = |k: usize| sens.shifts.iter().any(|s| s.name == info[k].name);
    let mut check: Vec<usize> = match share {
        None => M::Params::differentiable(),
        Some(share) => {
            // the two strongest levers of the least stable differentiated mode
            let mut c: Vec<usize> = sens
                .modes
                .iter()
                .find(|m| m.not_differentiated.is_none())
                .map(|m| m.levers.iter().take(2).map(|l| index(&l.name)).collect())
                .unwrap_or_default();
            for &k in share {
                if !c.contains(&k) {
                    c.push(k);
                }
            }
            c
        }
    };
    check.retain(|&k| has(k));
    for &k in &check {
        r.checked[k] = true;
    }
    let names: Vec<&str> = check.iter().map(|&k| info[k].name).collect();
    let x0: Vec<f64> = names.iter().map(|n| p.get(n).unwrap()).collect();
    let scale: Vec<f64> = x0.iter().map(|v| v.abs().max(step(*v))).collect();
    let modes: Vec<_> = sens
        .modes
        .iter()
        .filter(|m| m.not_differentiated.is_none())
        .collect();
    r.flagged = sens.modes.len() - modes.len();
    let lambdas: Vec<C64> = modes
        .iter()
        .map(|m| C64::new(m.eigen.re, m.eigen.im))
        .collect();
    // exact p̃ dλ/dp (rows 2j: Re λ_j, 2j + 1: Im λ_j) and each row's floor
    let part = |l: &Lever, row: usize| {
        if row % 2 == 1 {
            l.d_freq_hz * 2.0 * std::f64::consts::PI
        } else {
            l.d_re
        }
    };
    let rows = 2 * modes.len();
    let mut exact = vec![0.0; rows * names.len()];
    let mut floor = vec![0.0; rows];
    for (row, fl) in floor.iter_mut().enumerate() {
        let m = modes[row / 2];
        // the mode's largest lever of this part, over every parameter
        let top = m
            .levers
            .iter()
            .map(|l| (part(l, row) * l.value.abs().max(step(l.value))).abs())
            .fold(0.0, f64::max);
        *fl = (1e-6 * top).max(FLOOR * lambdas[row / 2].norm());
        for c in 0..names.len() {
            let l = m.levers.iter().find(|l| l.name == names[c]).unwrap();
            exact[row * names.len() + c] = part(l, row) * scale[c];
        }
    }
    let tol = |row: usize, c: usize| 1e-6 * exact[row * names.len() + c].abs().max(floor[row]);
    let mut evaluations = 0;
    let jfd = fd::jacobian_estimated(
        |x, out| {
            evaluations += 1;
            let mut q = p.clone();
            for (n, &v) in names.iter().zip(x) {
                *q.get_mut(n).unwrap() = v;
            }
            let zs = rec.near(&q, &root.state, &lambdas);
            for (j, z) in zs.iter().enumerate() {
                out[2 * j] = z.re;
                out[2 * j + 1] = z.im;
            }
        },
        &x0,
        rows,
        |_, v| step(v),
        LEVELS,
        // the entries above the floor decide how far a column is refined
        |row, c| {
            if exact[row * names.len() + c].abs() > floor[row] {
                FD_SHARE * tol(row, c) / scale[c]
            } else {
                f64::INFINITY
            }
        },
    );
    r.evaluations = evaluations;
    for row in 0..rows {
        let m = modes[row / 2];
        for c in 0..names.len() {
            let ex = exact[row * names.len() + c];
            let (fdv, fderr) = (jfd.get(row, c) * scale[c], jfd.error(row, c) * scale[c]);
            let above = ex.abs() > floor[row];
            if fderr > FD_SHARE * tol(row, c) {
                if above {
                    r.skipped += 1;
                } else {
                    r.skipped_below += 1;
                }
                continue;
            }
            let err = (ex - fdv).abs();
            assert!(
                err <= tol(row, c),
                "{}: mode {:.3} Hz, p·d{}λ/d{} = {ex:e}, FD {fdv:e} ± {fderr:e} (floor {:e})",
                M::NAME,
                m.eigen.freq_hz,
                ["Re", "Im"][row % 2],
                names[c],
                floor[row]
            );
            if above {
                r.compared += 1;
                r.worst = r.worst.max(err / ex.abs());
                r.worst_fd = r.worst_fd.max(fderr / ex.abs());
            } else {
                r.compared_below += 1;
            }
        }
    }
    r
}

struct FdCheck {
    seed: u64,
}

impl ModelVisitor for FdCheck {
    type Output = FdReport;
    fn visit<M: Model>(self) -> FdReport {
        let mut rng = Rng(self.seed);
        let base = Study::<M>::defaults().unwrap().params().clone();
        let mut e0 = Engine::<M>::new(base.clone()).unwrap();
        // the defaults' primary point, continued from the nominal state (the full search
        // costs seconds on the 160-state models)
        let nominal = e0.nominal().to_vec();
        let (p0, _) = e0.primary(Some(&nominal)).unwrap();
        let start = p0.state;
        let info = M::Params::info();
        let ks = M::Params::differentiable();
        let sets: Vec<M::Params> = (0..SETS).map(|_| near_defaults(&base, &mut rng)).collect();
        // on a large model, set s checks its share of a permutation of every parameter
        let perm: Vec<usize> = permutation(ks.len(), &mut Rng(self.seed + 1000))
            .into_iter()
            .map(|i| ks[i])
            .collect();
        let share = |s: usize| {
            (M::N_STATE > ALL_PARAMS_UP_TO)
                .then(|| &perm[s * ks.len() / SETS..(s + 1) * ks.len() / SETS])
        };
        // the sets in parallel (each is deterministic; the report does not depend on the order)
        let workers = std::thread::available_parallelism()
            .map_or(1, |n| n.get())
            .min(SETS);
        let parts: Vec<FdReport> = std::thread::scope(|sc| {
            let handles: Vec<_> = (0..workers)
                .map(|w| {
                    let (sets, start, share) = (&sets, &start, &share);
                    sc.spawn(move || {
                        (w..SETS)
                            .step_by(workers)
                            .map(|s| check_set::<M>(&sets[s], start, share(s)))
                            .collect::<Vec<_>>()
                    })
                })
                .collect();
            handles
                .into_iter()
                .flat_map(|h| h.join().unwrap_or_else(|e| std::panic::resume_unwind(e)))
                .collect()
        });
        let mut r = FdReport {
            checked: vec![false; info.len()],
            no_derivative: vec![false; info.len()],
            ..FdReport::default()
        };
        for part in parts {
            r.merge(part);
        }
        for &k in &ks {
            assert!(
                r.checked[k] || r.no_derivative[k],
                "{}: `{}` is never checked",
                M::NAME,
                info[k].name
            );
        }
        r
    }
}

#[test]
fn sensitivities_equal_finite_differences_of_the_eigenvalue_for_every_model() {
    for (k, (name, _)) in MODELS.iter().enumerate() {
        let r = with_model(
            name,
            FdCheck {
                seed: 300 + k as u64,
            },
        )
        .expect("registered model");
        let (checked, without) = (
            r.checked.iter().filter(|c| **c).count(),
            r.no_derivative.iter().filter(|c| **c).count(),
        );
        eprintln!(
            "{name}: above the floor {} dλ/dp entries compared, {} skipped (worst relative \
             error {:.2e}, of the difference quotient {:.2e}); below it {} compared, {} \
             skipped; {checked} parameters checked, {without} without a derivative at some \
             set; {} evaluations; {} modes not differentiated",
            r.compared,
            r.skipped,
            r.worst,
            r.worst_fd,
            r.compared_below,
            r.skipped_below,
            r.evaluations,
            r.flagged
        );
        assert!(
            r.compared >= 2 * SETS,
            "{name}: only {} compared",
            r.compared
        );
        assert!(
            r.skipped as f64 <= MAX_SKIPPED * (r.compared + r.skipped) as f64,
            "{name}: {} of {} entries above the floor skipped",
            r.skipped,
            r.compared + r.skipped
        );
        assert!(r.worst <= 1e-6, "{name}: {:e}", r.worst);
    }
}

/// Eq. 1 with Eq. 2's friction: `I θ̈ + c θ̇ + K θ = T₀`, `c = C_θ − 2 N μ_nd A_p P_net r_eff`,
/// `K = R_e² K_rod`, `r_eff = (2/3)(R_o³ − R_i³)/(R_o² − R_i²)`: `λ = −c/(2I) ± i ω_d`,
/// `ω_d = √(K/I − c²/(4I²))`. The derivatives (docs/analyses-sensitivity.md):
/// `dRe λ/dp = −(∂c/∂p)/(2I)` (and `c/(2I²)` for I), `dω_d/dp = (∂(K/I)/∂p − ∂(c²/(4I²))/∂p)/(2ω_d)`;
/// μ_0 and Ω_w only move the operating point θ* = T₀/K, and A does not depend on θ.
#[test]
fn negative_damping_sensitivities_are_the_closed_form_derivatives() {
    let mut rng = Rng(11);
    let base = Study::<NegativeDamping>::defaults()
        .unwrap()
        .params()
        .clone();
    for set in 0..SETS {
        let p = if set == 0 {
            base.clone()
        } else {
            near_defaults(&base, &mut rng)
        };
        let g = |n: &str| p.get(n).unwrap();
        let (i, c_t, k_rod, r_e) = (g("I_theta"), g("C_theta"), g("K_rod"), g("R_e"));
        let (n, a_p, r_o, r_i) = (g("N"), g("A_p"), g("R_o"), g("R_i"));
        let (mu_nd, p_net) = (g("mu_nd"), g("P_net"));
        let r_eff = 2.0 / 3.0 * (r_o.powi(3) - r_i.powi(3)) / (r_o.powi(2) - r_i.powi(2));
        // ∂r_eff/∂R_o, ∂r_eff/∂R_i
        let den = r_o.powi(2) - r_i.powi(2);
        let num = r_o.powi(3) - r_i.powi(3);
        let dreff_dro = 2.0 / 3.0 * (3.0 * r_o * r_o * den - num * 2.0 * r_o) / (den * den);
        let dreff_dri = 2.0 / 3.0 * (-3.0 * r_i * r_i * den + num * 2.0 * r_i) / (den * den);
        let neg = 2.0 * n * mu_nd * a_p * p_net * r_eff; // the negative damping
        let c = c_t - neg;
        let k = r_e * r_e * k_rod;
        let wd2 = k / i - c * c / (4.0 * i * i);
        assert!(wd2 > 0.0, "underdamped");
        let wd = wd2.sqrt();
        // (∂c/∂p, ∂K/∂p, ∂I/∂p)
        let partials = |name: &str| -> (f64, f64, f64) {
            match name {
                "I_theta" => (0.0, 0.0, 1.0),
                "C_theta" => (1.0, 0.0, 0.0),
                "K_rod" => (0.0, r_e * r_e, 0.0),
                "R_e" => (0.0, 2.0 * r_e * k_rod, 0.0),
                "N" => (-neg / n, 0.0, 0.0),
                "A_p" => (-neg / a_p, 0.0, 0.0),
                "mu_nd" => (-neg / mu_nd, 0.0, 0.0),
                "P_net" => (-neg / p_net, 0.0, 0.0),
                "R_o" => (-neg / r_eff * dreff_dro, 0.0, 0.0),
                "R_i" => (-neg / r_eff * dreff_dri, 0.0, 0.0),
                "mu_0" | "Omega_w" => (0.0, 0.0, 0.0),
                other => panic!("unexpected parameter {other}"),
            }
        };
        let s = Study::<NegativeDamping>::new(p.clone())
            .unwrap()
            .sensitivities(ModeSelection::default())
            .unwrap();
        assert_eq!(s.modes.len(), 1);
        let m = &s.modes[0];
        assert!((m.eigen.re + c / (2.0 * i)).abs() <= 1e-10 * wd);
        assert!((m.eigen.im - wd).abs() <= 1e-10 * wd);
        assert_eq!(
            m.levers.len(),
            <NegativeDamping as Model>::Params::info().len()
        );
        for l in &m.levers {
            let (dc, dk, di) = partials(&l.name);
            let d_re = -dc / (2.0 * i) + di * c / (2.0 * i * i);
            // d(K/I) = dK/I − K dI/I²; d(c²/4I²) = c dc/(2I²) − c² dI/(2I³)
            let d_wd2 = dk / i
                - k * di / (i * i)
                - (c * dc / (2.0 * i * i) - c * c * di / (2.0 * i.powi(3)));
            let d_wd = d_wd2 / (2.0 * wd);
            let scale = l.value.abs().max(1e-12);
            let tol = |x: f64| 1e-9 * x.abs() + 1e-12 * wd / scale;
            assert!(
                (l.d_re - d_re).abs() <= tol(d_re),
                "{}: dRe/dp {} vs closed form {d_re}",
                l.name,
                l.d_re
            );
            let d_hz = d_wd / (2.0 * std::f64::consts::PI);
            assert!(
                (l.d_freq_hz - d_hz).abs() <= tol(d_hz),
                "{}: dHz/dp {} vs closed form {d_hz}",
                l.name,
                l.d_freq_hz
            );
            assert_eq!(l.p_d_re, l.value * l.d_re);
        }
        // ranked by |p dRe/dp|
        for w in m.levers.windows(2) {
            assert!(w[0].p_d_re.abs() >= w[1].p_d_re.abs());
        }
    }
}

/// At critical damping (`c² = 4 I K`) negative_damping has a defective double eigenvalue: not
/// differentiated, with the reason.
#[test]
fn a_defective_eigenvalue_is_reported_not_differentiated() {
    let base = Study::<NegativeDamping>::defaults().unwrap();
    let p = base.params();
    let g = |n: &str| p.get(n).unwrap();
    let r_eff =
        2.0 / 3.0 * (g("R_o").powi(3) - g("R_i").powi(3)) / (g("R_o").powi(2) - g("R_i").powi(2));
    let neg = 2.0 * g("N") * g("mu_nd") * g("A_p") * g("P_net") * r_eff;
    let k = g("R_e").powi(2) * g("K_rod");
    let c_crit = 2.0 * (g("I_theta") * k).sqrt() + neg;
    let s = base
        .with(&[("C_theta".to_string(), c_crit)])
        .unwrap()
        .sensitivities(ModeSelection::LeastStable(1))
        .unwrap();
    let m = &s.modes[0];
    let why = m.not_differentiated.as_deref().expect("flagged");
    assert!(
        why.contains("nearly defective") || why.contains("nearly repeated"),
        "{why}"
    );
    assert!(m.levers.is_empty());
}

squeal_model_dsl::model! {
    /// Fixture: two identical decoupled oscillators (a repeated, semi-simple eigenvalue pair)
    /// and a third, distinct one.
    pub model Twins {
        name = "twins";
        params {
            /// mass
            m: "lb*s^2/in" = 1.0 (positive),
            /// spring
            k: "lb/in" = 1.0e4 (positive),
            /// damper
            c: "lb*s/in" = 2.0 (nonneg),
            /// third spring
            k3: "lb/in" = 3.0e4 (positive),
            /// load
            f: "lb" = 10.0 (finite),
        }
        dofs { a: translation, b: translation, d: translation }
        eq a { mass m; spring k; damper c; force f; }
        eq b { mass m; spring k; damper c; }
        eq d { mass m; spring k3; damper c; }
    }
}

#[test]
fn a_repeated_eigenvalue_is_reported_not_differentiated() {
    let s = Study::<Twins>::defaults()
        .unwrap()
        .sensitivities(ModeSelection::LeastStable(3))
        .unwrap();
    // least stable first: re = −c/2m for all three; the twins (ω = 100) and the third (ω ≈ 173)
    let twins: Vec<_> = s.modes.iter().filter(|m| m.eigen.im < 150.0).collect();
    assert_eq!(twins.len(), 2, "{:?}", s.modes);
    for m in twins {
        assert!(m.relative_gap < REPEATED_GAP);
        assert!(m
            .not_differentiated
            .as_deref()
            .unwrap()
            .contains("nearly repeated"));
        assert!(m.levers.is_empty());
    }
    let third = s.modes.iter().find(|m| m.eigen.im > 150.0).unwrap();
    assert!(third.not_differentiated.is_none());
    // λ = −c/2m + i √(k3/m − c²/4m²): dRe/dc = −1/2m, dRe/dk3 = 0, dω/dk3 = 1/(2 m ω)
    let l = |n: &str| third.levers.iter().find(|l| l.name == n).unwrap();
    assert!((l("c").d_re + 0.5).abs() < 1e-12);
    assert!(l("k3").d_re.abs() < 1e-12);
    let w = third.eigen.im;
    let want = 1.0 / (2.0 * w) / (2.0 * std::f64::consts::PI);
    assert!((l("k3").d_freq_hz - want).abs() < 1e-9 * want);
    // the load moves the operating point of `a` only: dx*/df = [1/k, 0, 0]
    let shift = s.shifts.iter().find(|p| p.name == "f").unwrap();
    assert!((shift.d[0] - 1e-4).abs() < 1e-16 && shift.d[1] == 0.0 && shift.d[2] == 0.0);
}

#[test]
fn mode_selection_defaults_to_the_unstable_modes_and_bounds_k() {
    let study = Study::<squeal_models::SingleWheel>::defaults().unwrap();
    let points = study.operating_points().unwrap();
    let eigs = &points[0].eigenvalues;
    let rho = squeal_analysis::stability::spectral_radius(eigs);
    let unstable = eigs.iter().filter(|e| e.is_unstable_in(rho)).count();
    let s = study.sensitivities(ModeSelection::default()).unwrap();
    assert_eq!(s.modes.len(), unstable.max(1));
    assert!(s.modes.iter().all(|m| m.unstable == (unstable > 0)));
    assert_eq!(s.not_differentiable, ["contact_mode"]);
    assert!(s.modes[0].levers.iter().all(|l| l.name != "contact_mode"));
    let n = points[0].eigenvalues.len();
    for bad in [0, n + 1] {
        let e = study
            .sensitivities(ModeSelection::LeastStable(bad))
            .unwrap_err();
        assert!(e.to_string().contains(&format!("modes `{bad}`")), "{e}");
    }
    let json = serde_json::to_value(&s).unwrap();
    assert!(json["modes"][0]["levers"][0]["p_d_re"].is_number());
}

/// single_wheel_hydraulic at its defaults: the describing-function resistances grow as U^0.75
/// with `U_ring` and `U_inlet`, both 0, where the slope is infinite. They are no levers and are
/// named; every other parameter's derivative is finite (no `0 · ∞` from a shared dual pass);
/// at `U_ring = U_inlet = 10` in/s both are levers again.
#[test]
fn a_parameter_with_an_infinite_slope_is_no_lever() {
    type M = squeal_models::SingleWheelHydraulic;
    let study = Study::<M>::defaults().unwrap();
    let s = study.sensitivities(ModeSelection::default()).unwrap();
    assert_eq!(s.not_differentiable_here, ["U_ring", "U_inlet"]);
    let n = <M as Model>::Params::differentiable().len();
    assert_eq!(s.shifts.len(), n - 2);
    for m in s.modes.iter().filter(|m| m.not_differentiated.is_none()) {
        assert_eq!(m.levers.len(), n - 2);
        assert!(m
            .levers
            .iter()
            .all(|l| l.d_re.is_finite() && l.d_freq_hz.is_finite() && !l.name.starts_with("U_")));
    }
    assert!(s.shifts.iter().all(|p| p.d.iter().all(|v| v.is_finite())));
    let s = study
        .with(&[("U_ring".into(), 10.0), ("U_inlet".into(), 10.0)])
        .unwrap()
        .sensitivities(ModeSelection::default())
        .unwrap();
    assert!(s.not_differentiable_here.is_empty());
    let m = s
        .modes
        .iter()
        .find(|m| m.not_differentiated.is_none())
        .unwrap();
    let l = m
        .levers
        .iter()
        .find(|l| l.name == "U_ring")
        .expect("a lever");
    assert!(l.d_re.is_finite() && l.d_re != 0.0, "{l:?}");
}
