//! Limit cycles of single_wheel: with the Coulomb friction off, the branch from the Hopf point
//! that the operating-point continuation finds, its amplitude near the Hopf point against the
//! first Lyapunov coefficient, and its stable cycle against a long RK4 run's steady state; the
//! same under the compression-only contact law; with the default (regularized) Coulomb friction
//! the refusal of the Hopf start and the branch from a time history's limit cycle.

use squeal_analysis::cycles::{orbit_from_simulation, CycleBranch, SpecialKind};
use squeal_analysis::{
    ContinuationOptions, CycleRequest, CycleStart, HopfPoint, NullSink, ParamRange, Silent,
    SimRequest, Start, Study,
};
use squeal_models::SingleWheel;
use squeal_runtime::num_dual::Dual64;
use squeal_runtime::{Model, Regime};

type Params = <SingleWheel as Model>::Params;

fn coulomb_free(partial: bool) -> Params {
    let mut p = squeal_analysis::params::baseline::<SingleWheel>().unwrap();
    p.mu_s = 0.0;
    p.mu_ph = 0.0;
    p.mu_r = 0.0;
    if partial {
        p.contact_mode = 1.0;
    }
    p
}

/// The Hopf point in mu_brk between 0.3 and 0.45 (P_net = 300 psi).
fn hopf(p: &Params) -> HopfPoint {
    let br = Study::<SingleWheel>::new(p.clone())
        .unwrap()
        .continuation(
            &ParamRange::new("mu_brk", 0.3, 0.45),
            &ContinuationOptions::default(),
            &Silent,
        )
        .unwrap();
    let h: Vec<&HopfPoint> = br.hopf_points().collect();
    assert_eq!(h.len(), 1, "{:?}", br.special);
    h[0].clone()
}

/// The branch from the Hopf point over mu_brk 0.3..0.4.
fn branch(p: &Params, h: &HopfPoint) -> CycleBranch {
    let mut req = CycleRequest::new("mu_brk", 0.3, 0.4);
    req.max_points = 80;
    Study::<SingleWheel>::new(p.clone())
        .unwrap()
        .cycles(
            &CycleStart::Hopf {
                point: h.clone(),
                amplitude: 1e-6,
            },
            &req,
            &Silent,
        )
        .unwrap()
}

/// Amplitude (half peak-to-peak of F_rod) and frequency of a long RK4 run's limit cycle at
/// mu_brk = 0.4.
fn long_run(p: &Params, t_end: f64, amplitude: f64) -> (f64, f64) {
    let mut q = p.clone();
    q.mu_brk = 0.4;
    let mut req = SimRequest::new(t_end, 1e-5);
    req.start = Start::ModeAmplitude(amplitude);
    let sim = Study::<SingleWheel>::new(q)
        .unwrap()
        .simulate(&req, &mut NullSink, &Silent)
        .unwrap();
    let lc = sim
        .summary
        .limit_cycle
        .expect("the run settles on a limit cycle");
    (lc.amplitude, lc.freq_hz)
}

/// `|∇F_rod · q|` at the Hopf point, exactly (dual numbers): the rod load's amplitude per unit
/// normal-form amplitude `2|w|`.
fn rod_load_per_mode(p: &Params, h: &HopfPoint) -> f64 {
    let j = SingleWheel::output_info()
        .iter()
        .position(|o| o.name == "F_rod")
        .unwrap();
    let directional = |v: &[f64]| {
        let s: Vec<Dual64> = h
            .state
            .iter()
            .zip(v)
            .map(|(&x, &d)| Dual64::new(x, d))
            .collect();
        let mut out = vec![Dual64::from(0.0); SingleWheel::output_info().len()];
        SingleWheel::outputs(p, Regime::Nonlinear, &s, &mut out);
        out[j].eps
    };
    directional(&h.eigenvector_re).hypot(directional(&h.eigenvector_im))
}

fn check_stable_end_against_the_long_run(b: &CycleBranch, run: (f64, f64)) {
    let end = b.points.last().unwrap();
    assert_eq!(end.value, 0.4, "{}", b.stop);
    assert_eq!(end.stable, Some(true), "{end:?}");
    let (amplitude, freq) = run;
    assert!(
        (end.amplitude - amplitude).abs() <= 0.01 * amplitude,
        "F_rod amplitude {} vs the long run's {amplitude}",
        end.amplitude
    );
    assert!(
        (end.freq_hz - freq).abs() <= 0.01 * freq,
        "frequency {} vs the long run's {freq}",
        end.freq_hz
    );
}

#[test]
fn coulomb_free_branch_is_subcritical_and_its_stable_cycle_is_the_long_runs() {
    let p = coulomb_free(false);
    let h = hopf(&p);
    assert!(h.l1 > 0.0, "subcritical: l1 = {}", h.l1);
    let b = branch(&p, &h);
    // born unstable below the Hopf point, turning stable at a fold, stable at 0.4
    let folds: Vec<_> = b
        .special_points
        .iter()
        .filter(|s| s.kind == SpecialKind::Fold)
        .collect();
    assert_eq!(folds.len(), 1, "{:?}", b.special_points);
    let fold = &folds[0].point;
    assert!(fold.value < h.value() && fold.value > 0.3, "{}", fold.value);
    let before = &b.points[..=folds[0].after];
    assert!(before
        .iter()
        .all(|c| c.stable != Some(true) && c.value <= h.value()));
    assert!(before.iter().filter(|c| c.stable == Some(false)).count() > before.len() / 2);
    assert!(b.points[folds[0].after + 1..]
        .iter()
        .all(|c| c.stable != Some(false)));
    check_stable_end_against_the_long_run(&b, long_run(&p, 3.0, 1e-6));
    // near the Hopf point the rod load grows as the normal form of l1 predicts:
    // 2 |w(mu_brk)| |∇F_rod · q|. Closer than 1e-7 the RK4 map's own Hopf point, 1e-10 beside
    // the exact one (its discretization error), shows; beyond 1e-4 the next order of the
    // distance (the ratio is 0.98 at 1e-2)
    let per_mode = rod_load_per_mode(&p, &h);
    let near: Vec<_> = b
        .points
        .iter()
        .filter(|c| (1e-7..=1e-4).contains(&(h.value() - c.value)))
        .collect();
    assert!(near.len() >= 4, "{} points near the Hopf point", near.len());
    for c in near {
        let predicted = 2.0 * h.cycle_amplitude(c.value).unwrap() * per_mode;
        assert!(
            (c.amplitude - predicted).abs() <= 1e-3 * predicted,
            "mu_brk = {}: F_rod amplitude {} vs {predicted} from l1",
            c.value,
            c.amplitude
        );
    }
}

/// The state after one period `T` from `x0` by Dormand–Prince 5(4) at a tight tolerance (an
/// integrator independent of the shooting's RK4 map), and the largest displacement range on
/// the way.
fn dopri_period(p: &Params, x0: &[f64], period: f64) -> (Vec<f64>, f64) {
    use squeal_runtime::integrate::{dopri5, DopriOptions};
    let mut ws = squeal_runtime::jacobian::Workspace::<SingleWheel>::new(p.clone()).unwrap();
    let mut s = x0.to_vec();
    let n2 = SingleWheel::N2;
    let (mut lo, mut hi) = (x0[..n2].to_vec(), x0[..n2].to_vec());
    let opts = DopriOptions {
        rtol: 1e-11,
        atol: 1e-14,
        ..DopriOptions::new(period)
    };
    dopri5(&mut ws, &mut s, 0.0, &opts, |_, x| {
        for i in 0..n2 {
            lo[i] = lo[i].min(x[i]);
            hi[i] = hi[i].max(x[i]);
        }
        std::ops::ControlFlow::Continue(())
    })
    .unwrap();
    let range = (0..n2).map(|i| hi[i] - lo[i]).fold(0.0, f64::max);
    (s, range)
}

#[test]
fn compression_only_contact_along_the_branch() {
    // Under the compression-only law the branch from the same Hopf point separates at the rim
    // along its larger cycles and, unlike the full law's, has no fold in 0.3..0.4: every cycle
    // past the Hopf point's neighbourhood is unstable. Its orbits are orbits of the
    // compression-only equations: one period of an independent integrator (Dormand–Prince at
    // rtol 1e-11) returns to the start.
    let p = coulomb_free(true);
    let h = hopf(&p);
    let b = branch(&p, &h);
    assert!(
        b.stop.starts_with("reached the end of the range"),
        "{}",
        b.stop
    );
    assert!(b.special_points.iter().all(|s| s.kind != SpecialKind::Fold));
    let separated: Vec<_> = b.points.iter().filter(|c| c.rim_separation).collect();
    assert!(separated.len() >= 3, "{} points separate", separated.len());
    assert!(separated.iter().all(|c| c.stable == Some(false)));
    for c in [separated[0], *separated.last().unwrap()] {
        let x0: Vec<f64> = c.state.iter().map(|(_, v)| *v).collect();
        let mut at = p.clone();
        at.mu_brk = c.value;
        let (end, range) = dopri_period(&at, &x0, c.period);
        let gap = (0..SingleWheel::N2)
            .map(|i| (end[i] - x0[i]).abs())
            .fold(0.0, f64::max);
        assert!(
            gap <= 1e-4 * range,
            "mu_brk = {}: one period misses the start by {gap:e} of a range {range:e}",
            c.value
        );
    }
    // the full law's branch over the same range has its fold
    let full = branch(&coulomb_free(false), &hopf(&coulomb_free(false)));
    assert!(full
        .special_points
        .iter()
        .any(|s| s.kind == SpecialKind::Fold));
}

#[test]
fn regularized_coulomb_friction_has_no_cycle_at_the_hopf_point_and_a_fold_of_cycles() {
    let p = squeal_analysis::params::baseline::<SingleWheel>().unwrap();
    let study = Study::<SingleWheel>::new(p.clone()).unwrap();
    let mut req = CycleRequest::new("mu_brk", 0.2, 0.4);
    req.max_points = 40;
    let h = hopf(&p);
    let e = study
        .cycles(
            &CycleStart::Hopf {
                point: h,
                amplitude: 1e-6,
            },
            &req,
            &Silent,
        )
        .unwrap_err()
        .to_string();
    assert!(e.contains("not of the time-integrated ones"), "{e}");
    assert!(e.contains("x_s_dot"), "{e}");
    // from the limit cycle a time history reaches at 0.4: stable there, a fold below, the
    // unstable threshold cycle back to 0.4
    let mut sim = SimRequest::new(0.5, 1e-5);
    sim.start = Start::ModeAmplitude(1e-2);
    let mut at = p.clone();
    at.mu_brk = 0.4;
    let o = orbit_from_simulation::<SingleWheel>(&at, 0.4, &sim, &Silent).unwrap();
    let b = study.cycles(&CycleStart::Orbit(o), &req, &Silent).unwrap();
    let folds: Vec<_> = b
        .special_points
        .iter()
        .filter(|s| s.kind == SpecialKind::Fold)
        .collect();
    assert_eq!(folds.len(), 1, "{:?}", b.special_points);
    assert!(b.points.iter().all(|c| c.value >= 0.3));
    // in branch order: the threshold cycle's end at 0.4, the fold, the start at 0.4
    let (threshold, start) = (&b.points[0], b.points.last().unwrap());
    assert_eq!(
        (threshold.value, threshold.stable),
        (0.4, Some(false)),
        "{}",
        b.stop
    );
    assert_eq!((start.value, start.stable), (0.4, Some(true)), "{}", b.stop);
    assert!(threshold.amplitude < folds[0].point.amplitude);
    assert!(folds[0].point.amplitude < start.amplitude);
    check_stable_end_against_the_long_run(&b, long_run(&p, 0.5, 1e-2));
    // the stiffness set the steps: more than the accuracy's 256 per period
    assert!(
        start.steps_per_period > 256 && start.stiffness > 1e5,
        "{start:?}"
    );
}
