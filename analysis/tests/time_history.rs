//! Time histories as the library decides them for every front end: the automatic time step
//! (stable, and accurate where that costs at most `AUTO_STEP_BUDGET` steps, else a note that says
//! why not), the summary of a run that diverged (no signal measures), and the summary's naming of
//! the analysed signal.

use squeal_analysis::simulate::{
    linearize_primary, AUTO_STEP_BUDGET, DEFAULT_DT, DT_WARN_FRACTION, RK4_STIFF_LIMIT,
};
use squeal_analysis::{Method, NullSink, Ref, Silent, SimRequest, Study};
use squeal_models::{MultiStage, NegativeDamping, SingleWheel, WheelPair};
use squeal_runtime::Model;

fn flags(r: Ref) -> String {
    format!("--{}", r.name().replace('_', "-"))
}

/// The automatic step of `t_end` s for model `M`'s defaults.
fn auto<M: Model>(t_end: f64, method: Method) -> SimRequest {
    let study = Study::<M>::defaults().unwrap();
    let mut req = SimRequest::new(t_end, 1.0);
    req.method = method;
    study.choose_step(&mut req).unwrap();
    req
}

#[test]
fn the_automatic_step_is_the_default_where_that_meets_both_rules() {
    let req = auto::<SingleWheel>(0.5, Method::Rk4);
    let c = req.auto_step.as_ref().unwrap();
    assert_eq!(
        (req.dt, c.accurate, c.note.is_none()),
        (DEFAULT_DT, true, true)
    );
    // a run shorter than the default step takes one step
    assert_eq!(auto::<SingleWheel>(4e-6, Method::Rk4).dt, 4e-6);
    // DOPRI's dt is its output interval; its tolerances set the accuracy
    let dopri = "dopri".parse::<Method>().unwrap();
    assert_eq!(auto::<MultiStage>(0.5, dopri).dt, DEFAULT_DT);
}

/// multi_stage's tube modes (|λ|max = 1.79e6 1/s, 284 kHz): RK4 is stable at 1e-6 s but
/// accurate only at 1/20 of their period, 1.76e-7 s → 1e-7 s. Within the budget (t_end = 0.01 s,
/// 1e5 steps) the automatic step is that one; beyond it (0.5 s would take 5e6) the stable one,
/// with a note naming the inaccurate modes and the step that would resolve them.
#[test]
fn the_automatic_step_meets_the_accuracy_rule_where_the_budget_allows() {
    let lin = linearize_primary::<MultiStage>(&Default::default()).unwrap();
    let period = 2.0 * std::f64::consts::PI / lin.rho;
    let req = auto::<MultiStage>(0.01, Method::Rk4);
    let c = req.auto_step.clone().unwrap();
    assert!(c.accurate);
    assert!(req.dt <= DT_WARN_FRACTION * period && req.dt > 0.5 * DT_WARN_FRACTION * period);
    assert!(req.dt * lin.rho <= RK4_STIFF_LIMIT);
    assert_eq!(req.dt, 1e-7);
    let note = c.note.unwrap().render(&flags);
    assert!(
        note.starts_with("--dt not given: 0.0000001 s, within 1/20 of the period"),
        "{note}"
    );

    let req = auto::<MultiStage>(0.5, Method::Rk4);
    let c = req.auto_step.clone().unwrap();
    assert!(!c.accurate);
    assert_eq!(req.dt, 1e-6);
    assert!(req.dt * lin.rho <= RK4_STIFF_LIMIT);
    assert!(0.5 / 1e-7 > AUTO_STEP_BUDGET as f64);
    let note = c.note.unwrap().render(&flags);
    for part in [
        "--dt not given: 0.000001 s, the largest step of the 1-2-5 series RK4 is stable with",
        "would be 0.0000001 s and take 5.000e6 steps for --t-end 0.5 s, more than the 1e6",
        "the modes near 277264.5 Hz are integrated inaccurately",
        "give --dt ≤ 1.80e-7 to resolve them",
    ] {
        assert!(note.contains(part), "{part}\n{note}");
    }
}

/// The run states an automatic step's inaccuracy by its note; a step the caller gave gets the
/// warning that asks for a shorter one.
#[test]
fn an_automatic_step_is_never_blamed_on_a_dt_nobody_gave() {
    let study = Study::<MultiStage>::defaults().unwrap();
    let mut req = SimRequest::new(0.5, 1.0);
    study.choose_step(&mut req).unwrap();
    let note = req.auto_step.clone().unwrap().note.unwrap();
    // the same request over a short run (the note is the 0.5 s run's)
    req.t_end = 2e-4;
    let sim = study.simulate(&req, &mut NullSink, &Silent).unwrap();
    assert_eq!(sim.dt, 1e-6);
    assert_eq!(sim.warnings, vec![note]);
    let given = SimRequest::new(2e-4, 1e-6);
    let sim = study.simulate(&given, &mut NullSink, &Silent).unwrap();
    let w: Vec<String> = sim.warnings.iter().map(|w| w.render(&flags)).collect();
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].starts_with("--dt 0.000001 s is more than 1/20 of the period"),
        "{w:?}"
    );
    assert!(w[0].ends_with("use --dt ≤ 1.80e-7"), "{w:?}");
}

/// dt = 1 ms is far beyond RK4's stability for single_wheel (dt·|λ|max ≈ 77): the record ends
/// in the blow-up, and the summary reports no amplitude, frequency, growth or limit cycle of it.
#[test]
fn a_diverged_run_reports_no_signal_measures() {
    let study = Study::<SingleWheel>::defaults().unwrap();
    let sim = study
        .simulate(&SimRequest::new(1.0, 1e-3), &mut NullSink, &Silent)
        .unwrap();
    let s = &sim.summary;
    assert!(s.stopped.is_some());
    assert!(s.signal_amplitude.is_nan() && s.dominant_freq_hz.is_nan() && s.growth_rate.is_nan());
    assert!(s.limit_cycle.is_none() && !s.dominant_is_oscillation);
    let why = s.signal_measures_reason.as_deref().unwrap();
    assert!(why.starts_with("the run diverged"), "{why}");
    assert_eq!(s.growth_rate_reason.as_deref(), Some(why));
    let j = serde_json::to_value(s).unwrap();
    for k in [
        "signal_amplitude",
        "rod_load_amplitude",
        "dominant_freq_hz",
        "growth_rate",
        "limit_cycle",
    ] {
        assert!(j[k].is_null(), "{k}: {}", j[k]);
    }
    // the linearization's numbers are the model's, not the run's: they stay
    assert!(s.linear_freq_hz > 100.0 && s.max_natural_freq_hz.is_finite());
}

/// Every summary names its signal and unit; `rod_load_amplitude` is the rod load's amplitude and
/// only where the signal is one (negative_damping analyses the torsion angle `theta`).
#[test]
fn the_summary_names_the_signal_it_measures() {
    let run = |sim: squeal_analysis::Simulation| (serde_json::to_value(&sim.summary).unwrap(), sim);
    let req = SimRequest::new(0.02, 1e-5);
    let (j, sim) = run(Study::<NegativeDamping>::defaults()
        .unwrap()
        .simulate(&req, &mut NullSink, &Silent)
        .unwrap());
    let unit = NegativeDamping::dofs()
        .iter()
        .find(|d| d.name == "theta")
        .unwrap()
        .unit;
    assert_eq!(
        (j["signal"].as_str(), j["signal_unit"].as_str()),
        (Some("theta"), Some(unit))
    );
    assert_eq!(
        j["signal_amplitude"].as_f64(),
        Some(sim.summary.signal_amplitude)
    );
    assert!(j.get("rod_load_amplitude").is_none(), "{j}");
    for (j, name) in [
        (
            run(Study::<SingleWheel>::defaults()
                .unwrap()
                .simulate(&req, &mut NullSink, &Silent)
                .unwrap())
            .0,
            "F_rod",
        ),
        (
            run(Study::<WheelPair>::defaults()
                .unwrap()
                .simulate(&req, &mut NullSink, &Silent)
                .unwrap())
            .0,
            "fore.F_rod",
        ),
    ] {
        assert_eq!(
            (j["signal"].as_str(), j["signal_unit"].as_str()),
            (Some(name), Some("lb"))
        );
        assert!(j["signal_amplitude"].as_f64().unwrap() > 0.0, "{j}");
        assert_eq!(j["rod_load_amplitude"], j["signal_amplitude"]);
    }
}
