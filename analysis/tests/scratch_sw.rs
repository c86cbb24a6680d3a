use squeal_analysis::operating_point::Engine;
use squeal_analysis::{CycleRequest, CycleStart, HopfStart, Silent, Study};
use squeal_models::SingleWheel;
use squeal_runtime::eigen::{eigenvector, C64, VECTOR_TOL};
use squeal_runtime::{Model, ParamSet};

fn max_osc(
    e: &mut Engine<SingleWheel>,
    p: &<SingleWheel as Model>::Params,
) -> (f64, f64, Vec<f64>) {
    e.set_params(p.clone()).unwrap();
    let (root, _) = e.primary(None).unwrap();
    let eig = e.eigenvalues(&root.state).unwrap();
    let top = eig
        .iter()
        .filter(|x| x.im > 0.0)
        .max_by(|a, b| a.re.total_cmp(&b.re))
        .unwrap();
    (top.re, top.im, root.state)
}

pub fn hopf(
    base: &<SingleWheel as Model>::Params,
    name: &str,
    mut a: f64,
    mut b: f64,
) -> HopfStart {
    let mut e = Engine::<SingleWheel>::new(base.clone()).unwrap();
    let at = |v: f64| {
        let mut p = base.clone();
        *p.get_mut(name).unwrap() = v;
        p
    };
    let (ra, _, _) = max_osc(&mut e, &at(a));
    for _ in 0..60 {
        let m = 0.5 * (a + b);
        let (rm, _, _) = max_osc(&mut e, &at(m));
        if (rm > 0.0) == (ra > 0.0) {
            a = m
        } else {
            b = m
        }
    }
    let v = 0.5 * (a + b);
    let (re, im, state) = max_osc(&mut e, &at(v));
    eprintln!("hopf at {name}={v}: re {re} im {im}");
    let n = SingleWheel::N_STATE;
    let mut ws = squeal_runtime::jacobian::Workspace::<SingleWheel>::new(at(v)).unwrap();
    let mut jac = vec![0.0; n * n];
    ws.jacobian(squeal_runtime::Regime::Linearized, &state, &mut jac)
        .unwrap();
    let (vec, _) = eigenvector(&jac, n, C64::new(re, im), VECTOR_TOL).unwrap();
    HopfStart {
        value: v,
        state,
        omega: im,
        eigenvector_re: vec.iter().map(|c| c.re).collect(),
        eigenvector_im: vec.iter().map(|c| c.im).collect(),
    }
}

#[test]
fn scratch() {
    let mut p = squeal_analysis::params::baseline::<SingleWheel>().unwrap();
    p.mu_s = 0.0;
    p.mu_ph = 0.0;
    p.mu_r = 0.0;
    let h = hopf(&p, "mu_brk", 0.3, 0.45);
    let study = Study::<SingleWheel>::new(p.clone()).unwrap();
    let mut req = CycleRequest::new("mu_brk", 0.3, 0.7);
    req.max_points = 60;
    let t = std::time::Instant::now();
    let b = study.cycles(
        &CycleStart::Hopf {
            point: h,
            amplitude: 1e-6,
        },
        &req,
        &Silent,
    );
    eprintln!("time {:?}", t.elapsed());
    let b = b.unwrap();
    for c in &b.points {
        eprintln!("mu {:.6} T {:.6e} f {:.4} A {:.4} maxmu {:.6} stable {:?} N {} rho {:.3e} it {} cond {:.2e} defect {:.2e} rim {}", c.value, c.period, c.freq_hz, c.amplitude, c.max_multiplier, c.stable, c.steps_per_period, c.stiffness, c.newton_iterations, c.condition, c.defect, c.rim_separation);
    }
    eprintln!("stop: {}", b.stop);
    for s in &b.special_points {
        eprintln!(
            "special {:?} at {} A {}",
            s.kind, s.point.value, s.point.amplitude
        );
    }
    eprintln!("notes {:?}", b.notes);
}

#[test]
fn scratch_coulomb() {
    let p = squeal_analysis::params::baseline::<SingleWheel>().unwrap();
    let h = hopf(&p, "mu_brk", 0.3, 0.45);
    let study = Study::<SingleWheel>::new(p.clone()).unwrap();
    let mut req = CycleRequest::new("mu_brk", 0.4, 0.2);
    req.max_points = 80;
    if let Ok(n) = std::env::var("CYC_N") {
        req.min_steps_per_period = n.parse().unwrap();
    }
    if let Ok(n) = std::env::var("CYC_M") {
        req.segments = n.parse().unwrap();
    }
    let b = study.cycles(
        &CycleStart::Hopf {
            point: h,
            amplitude: 1e-6,
        },
        &req,
        &Silent,
    );
    eprintln!("hopf start: {:?}", b.as_ref().err().map(|e| e.to_string()));
    let mut sr = squeal_analysis::SimRequest::new(0.5, 1e-6);
    sr.start = squeal_analysis::Start::ModeAmplitude(1e-2);
    let t = std::time::Instant::now();
    let o = squeal_analysis::cycles::orbit_from_simulation::<SingleWheel>(&p, 0.4, &sr, &Silent)
        .unwrap();
    eprintln!("sim {:?} period {}", t.elapsed(), o.period);
    let t = std::time::Instant::now();
    let b = study.cycles(&CycleStart::Orbit(o), &req, &Silent);
    eprintln!("time {:?}", t.elapsed());
    let b = b.unwrap();
    for c in &b.points {
        eprintln!("mu {:.6} T {:.6e} f {:.4} A {:.4} maxmu {:.6} stable {:?} N {} rho {:.3e} it {} cond {:.2e} defect {:.2e} rim {}", c.value, c.period, c.freq_hz, c.amplitude, c.max_multiplier, c.stable, c.steps_per_period, c.stiffness, c.newton_iterations, c.condition, c.defect, c.rim_separation);
    }
    eprintln!("stop: {}", b.stop);
    for s in &b.special_points {
        eprintln!(
            "special {:?} at {} A {}",
            s.kind, s.point.value, s.point.amplitude
        );
    }
    eprintln!("notes {:?}", b.notes);
    for e in &b.operating_points {
        eprintln!(
            "eq {} stable {:?} lin {:?}",
            e.value, e.stable, e.linearized_stable
        );
    }
}
