//! End-to-end tests of `squeal simulate` through the release/test binary: the JSON contract,
//! the output files, the limit cycle of the default single_wheel point, ensembles, and bad
//! input (non-positive / non-finite times, unknown DOFs and columns, bad state files, a state
//! that blows up).

use serde_json::Value;
use squeal_testkit::cli::{data_rows, read, scratch, text};
use squeal_testkit::squeal;

#[test]
fn json_summary_files_and_columns() {
    let root = scratch("basic");
    let out = root.join("sim");
    let o = squeal!(&[
        "simulate",
        "--t-end",
        "0.05",
        "--dt",
        "1e-5",
        "--json",
        "--every",
        "10",
        "--output",
        "theta_s,theta_s_dot,x_s_ddot,omega_w_dot,F_rod",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let j: Value = serde_json::from_slice(&o.stdout).unwrap();
    for k in ["growth_rate", "dominant_freq_hz", "rod_load_amplitude"] {
        assert!(j.get(k).is_some(), "{k}");
    }
    // the signal by name and unit; rod_load_amplitude is its amplitude (the signal is F_rod)
    assert_eq!(
        (j["signal"].as_str(), j["signal_unit"].as_str()),
        (Some("F_rod"), Some("lb"))
    );
    assert_eq!(j["signal_amplitude"], j["rod_load_amplitude"]);
    assert!(j["signal_amplitude"].as_f64().unwrap() > 0.0);
    assert!(j["dominant_is_oscillation"].is_boolean());
    assert!(j["decays_though_linearly_unstable"].is_boolean());
    assert!(j["limit_cycle"].is_null() || j["limit_cycle"].is_object());
    assert!(j["rim_separation"].is_null());
    assert!(j["stopped"].is_null());
    assert_eq!(j["grid"]["dt"], 1e-5);
    assert_eq!(j["grid"]["method"], "rk4");
    assert_eq!(j["start"]["mode_amplitude"], 1e-6);
    assert_eq!(j["steps"], 5000);
    let csv = read(&out.join("time_history.csv"));
    assert!(csv.starts_with("t,"), "plain CSV, header first");
    let rows = data_rows(&csv);
    assert_eq!(
        rows[0],
        [
            "t",
            "theta_s",
            "theta_s_dot",
            "x_s_ddot",
            "omega_w_dot",
            "F_rod"
        ]
    );
    assert_eq!(rows.len(), 1 + 501, "every 10th of 5000 steps plus t = 0");
    let last: Vec<f64> = rows[501].iter().map(|c| c.parse().unwrap()).collect();
    assert!((last[0] - 0.05).abs() < 1e-12);
    assert!(
        (last[5] - 1536.1).abs() < 1.0,
        "rod load near its operating value"
    );
    for f in [
        "spectrum.csv",
        "simulate.json",
        "time_history.png",
        "time_history.svg",
        "spectrum.png",
        "spectrum.svg",
    ] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let file: Value = serde_json::from_str(&read(&out.join("simulate.json"))).unwrap();
    assert_eq!(file["steps"], j["steps"]);
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn default_point_limit_cycle_from_a_large_mode_perturbation() {
    // Default parameters (Coulomb friction on): from the unstable mode at 1e-2 the motion settles
    // on a limit cycle of ≈ 3878 lb rod-load amplitude at ≈ 211.75 Hz (see tests/simulate.rs).
    let root = scratch("lc");
    let out = root.join("sim");
    let o = squeal!(&[
        "simulate",
        "--t-end",
        "0.4",
        "--mode-amplitude",
        "1e-2",
        "--json",
        "-q",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let j: Value = serde_json::from_slice(&o.stdout).unwrap();
    let lc = &j["limit_cycle"];
    let amp = lc["amplitude"].as_f64().unwrap();
    let f = lc["freq_hz"].as_f64().unwrap();
    assert!((amp - 3878.0).abs() < 0.02 * 3878.0, "{lc}");
    assert!((f - 211.75).abs() < 1.0, "{lc}");
    assert!(lc["mean"].as_f64().unwrap() > 1000.0);
    let dom = j["dominant_freq_hz"].as_f64().unwrap();
    assert!(
        (dom - f).abs() < 1.0,
        "spectrum peak {dom} at the limit cycle {f}"
    );
    assert!((j["rod_load_amplitude"].as_f64().unwrap() - amp).abs() < 0.01 * amp);
    assert!(j["rim_separation"].as_f64().unwrap() > 0.0);
    let spec = data_rows(&read(&out.join("spectrum.csv")));
    assert_eq!(spec[0], ["freq_hz", "amplitude"]);
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn perturbation_of_a_named_rate_and_dopri_method() {
    let root = scratch("perturb");
    for (method, extra) in [("rk4", vec![]), ("dopri", vec!["--rtol", "1e-8"])] {
        let out = root.join(method);
        let mut args = vec![
            "simulate",
            "--t-end",
            "0.02",
            "--perturb",
            "theta_s_dot=0.01",
            "--method",
            method,
            "--json",
            "-q",
            "--out",
            out.to_str().unwrap(),
        ];
        args.extend(extra);
        let o = squeal!(&args);
        assert!(o.status.success(), "{method}: {}", text(&o.stderr));
        let j: Value = serde_json::from_slice(&o.stdout).unwrap();
        assert_eq!(j["method"], method);
        assert_eq!(j["start"]["perturb"]["name"], "theta_s_dot");
        let rows = data_rows(&read(&out.join("time_history.csv")));
        // 2000 steps of 1e-5 s (DOPRI: sampled every dt) → 2001 rows.
        assert_eq!(rows.len(), 1 + 2001, "{method}");
    }
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn from_state_file() {
    let root = scratch("from");
    let f = root.join("s.json");
    std::fs::write(&f, r#"{"theta_s": 0.0029, "x_s_dot": 0.5}"#).unwrap();
    let out = root.join("sim");
    let o = squeal!(&[
        "simulate",
        "--t-end",
        "0.01",
        "--from-state",
        f.to_str().unwrap(),
        "--json",
        "-q",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let j: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j["initial_state"]["theta_s"], 0.0029);
    assert_eq!(j["initial_state"]["x_s_dot"], 0.5);
    // Bad files: unknown name, not a number, invalid JSON.
    for (body, msg) in [
        (r#"{"theta": 1}"#, "no state component `theta`"),
        (
            r#"{"theta_s": "x"}"#,
            "`theta_s` is \"x\", expected a number",
        ),
        ("{ nope", "invalid JSON at line 1"),
    ] {
        std::fs::write(&f, body).unwrap();
        let o = squeal!(&[
            "simulate",
            "--t-end",
            "0.01",
            "--from-state",
            f.to_str().unwrap(),
        ]);
        assert_eq!(o.status.code(), Some(2), "{body}");
        let e = text(&o.stderr);
        assert!(e.contains(msg) && e.contains("s.json"), "{body}: {e}");
    }
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn bad_times_unknown_dofs_and_columns_are_usage_errors() {
    let root = scratch("bad");
    let out = root.join("never");
    let o_s = out.to_str().unwrap();
    let cases: &[(&[&str], &str)] = &[
        (&["--dt", "0"], "--dt `0`: expected a time step > 0 (s)"),
        (
            &["--dt", "-1e-5"],
            "--dt `-0.00001`: expected a time step > 0",
        ),
        (&["--dt", "NaN"], "--dt `NaN`"),
        (&["--dt", "inf"], "--dt `inf`"),
        (&["--t-end", "0"], "--t-end `0`: expected a time > 0 (s)"),
        (&["--t-end", "-2"], "--t-end `-2`"),
        (&["--t-end", "nan"], "--t-end `NaN`"),
        (&["--t-end", "1", "--dt", "2"], "longer than --t-end"),
        (&["--perturb", "theta=1e-5"], "no state component `theta`"),
        (&["--perturb", "theta_s"], "--perturb `theta_s`"),
        (&["--perturb", "theta_s=inf"], "--perturb `theta_s=inf`"),
        (&["--mode-amplitude", "0"], "--mode-amplitude `0`"),
        (&["--output", "F_rodd"], "--output `F_rodd`"),
        (&["--every", "0"], "--every `0`"),
        (&["--method", "euler"], "euler"),
        (&["--method", "dopri", "--rtol", "0"], "--rtol `0`"),
        (&["--fit-window", "0.3:0.1"], "--fit-window"),
        (&["--ensemble", "P_nett=1:2:3"], "no parameter `P_nett`"),
    ];
    for (extra, msg) in cases {
        let mut args = vec!["simulate", "--out", o_s];
        args.extend_from_slice(extra);
        let o = squeal!(&args);
        let e = text(&o.stderr);
        assert_eq!(o.status.code(), Some(2), "{extra:?}: {e}");
        assert!(e.contains(msg), "{extra:?}: {e}");
        assert_eq!(e.lines().count(), 1, "{extra:?}: one-line error: {e}");
    }
    // The unknown-DOF message lists the valid names, rates included.
    let o = squeal!(&["simulate", "--perturb", "theta=1e-5", "--out", o_s]);
    let e = text(&o.stderr);
    for n in ["theta_s", "theta_s_dot", "omega_w", "y_lug_dot"] {
        assert!(e.contains(n), "{e}");
    }
    assert!(!out.exists(), "no output for a usage error");
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn blow_up_stops_cleanly_with_valid_partial_output() {
    // dt = 1 ms: dt·|λ|max ≈ 77 for the regularized equations, far beyond RK4's stability.
    let root = scratch("blow");
    let out = root.join("sim");
    let o = squeal!(&[
        "simulate",
        "--t-end",
        "1",
        "--dt",
        "1e-3",
        "-q",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(o.status.code(), Some(1));
    let e = text(&o.stderr);
    assert!(
        e.contains("warning: --dt 0.001 s is more than 1/20 of the period"),
        "{e}"
    );
    assert!(e.contains("RK4 is stable only up to"), "{e}");
    let last = e.lines().last().unwrap();
    assert!(
        last.starts_with("error: integration stopped: state became non-finite at t = ")
            && last.contains(" s (step ")
            && last.contains("partial results written to"),
        "{last}"
    );
    let j: Value = serde_json::from_str(&read(&out.join("simulate.json"))).unwrap();
    let stopped = j["stopped"].as_str().unwrap();
    assert!(stopped.contains("non-finite"), "{stopped}");
    // no measures of the blow-up (the amplitude was 1e46 lb), the reason instead
    for k in [
        "rod_load_amplitude",
        "signal_amplitude",
        "dominant_freq_hz",
        "growth_rate",
        "limit_cycle",
    ] {
        assert!(j[k].is_null(), "{k}: {}", j[k]);
    }
    assert_eq!(j["dominant_is_oscillation"], false);
    let why = j["signal_measures_reason"].as_str().unwrap();
    assert!(why.starts_with("the run diverged"), "{why}");
    let t_reached = j["t_reached"].as_f64().unwrap();
    assert!(t_reached > 0.0 && t_reached < 1.0);
    let rows = data_rows(&read(&out.join("time_history.csv")));
    assert!(rows.len() >= 3);
    for r in &rows[1..] {
        assert_eq!(r.len(), rows[0].len());
        for c in r {
            let v: f64 = c.parse().unwrap_or_else(|_| panic!("cell `{c}`"));
            assert!(v.is_finite());
        }
    }
    let t_last: f64 = rows.last().unwrap()[0].parse().unwrap();
    assert_eq!(t_last, t_reached);
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn dt_warning_on_stderr() {
    let root = scratch("warn");
    let o = squeal!(&[
        "simulate",
        "--t-end",
        "0.01",
        "--dt",
        "6e-5",
        "-q",
        "--out",
        root.join("s").to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let e = text(&o.stderr);
    assert!(
        e.contains("warning: --dt 0.00006 s is more than 1/20"),
        "{e}"
    );
    let o = squeal!(&[
        "simulate",
        "--t-end",
        "0.01",
        "--dt",
        "1e-5",
        "-q",
        "--out",
        root.join("s").to_str().unwrap(),
    ]);
    assert!(o.status.success());
    assert!(!text(&o.stderr).contains("warning"), "{}", text(&o.stderr));
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn ensemble_over_pressure() {
    let root = scratch("ens");
    let out = root.join("ens");
    let o = squeal!(&[
        "simulate",
        "--ensemble",
        "P_net=300:2000:3",
        "--t-end",
        "0.2",
        "--set",
        "mu_s=0",
        "--set",
        "mu_ph=0",
        "--set",
        "mu_r=0",
        "--json",
        "-q",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let j: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j["members"].as_array().unwrap().len(), 3);
    let rows = data_rows(&read(&out.join("ensemble.csv")));
    assert_eq!(rows[0][0], "P_net");
    assert_eq!(rows[0][1], "growth_rate");
    assert_eq!(rows.len(), 4);
    // Growth at 300 psi, decay at 2000 psi (the eigenvalue trend), each near its Re λ.
    let g: Vec<f64> = rows[1..].iter().map(|r| r[1].parse().unwrap()).collect();
    let lin: Vec<f64> = rows[1..].iter().map(|r| r[8].parse().unwrap()).collect();
    assert!(g[0] > 0.0 && g[2] < 0.0, "{g:?}");
    assert!((g[0] - lin[0]).abs() < 0.05 * lin[0].abs(), "{g:?} {lin:?}");
    for f in ["ensemble.json", "ensemble.png", "ensemble.svg"] {
        assert!(out.join(f).is_file(), "{f}");
    }
    std::fs::remove_dir_all(&root).unwrap();
}

/// Without --dt, a model too stiff for the default 1e-5 s (multi_stage's tube modes,
/// |λ|max ≈ 1.8e6 1/s) runs at the stable 1e-6 s and says so; a --dt given is kept, and the
/// default single_wheel run keeps 1e-5 s without a note.
#[test]
fn default_step_of_a_stiff_model_is_stable_and_named() {
    let root = scratch("stiff_step");
    let run = |name: &str, extra: &[&str]| {
        let out = root.join(name);
        let mut args = vec!["simulate", "--t-end", "0.002", "--json"];
        args.extend_from_slice(extra);
        args.extend_from_slice(&["--out", out.to_str().unwrap()]);
        squeal!(&args)
    };
    // multi_stage's tube modes: 1e-6 s is stable, 1e-7 s also accurate (2e4 steps here), and no
    // warning names a --dt nobody gave
    let o = run("auto", &["--model", "multi_stage"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let err = text(&o.stderr);
    assert!(
        err.contains("note: --dt not given: 0.0000001 s, within 1/20 of the period"),
        "{err}"
    );
    assert!(!err.contains("warning"), "{err}");
    let j: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j["grid"]["dt"], 1e-7);
    assert_eq!(j["dt"], 1e-7);
    assert!(j["stopped"].is_null());

    let o = run("given", &["--model", "multi_stage", "--dt", "5e-7"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let err = text(&o.stderr);
    assert!(!err.contains("--dt not given"), "{err}");
    assert!(
        err.contains("warning: --dt 0.0000005 s is more than 1/20"),
        "{err}"
    );
    let j: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j["grid"]["dt"], 5e-7);

    let o = run("plain", &[]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(!text(&o.stderr).contains("--dt not given"));
    let j: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j["grid"]["dt"], 1e-5);

    // a run shorter than the default step, without --dt: one step, not an error about --dt
    let short = root.join("short");
    let o = squeal!(&[
        "simulate",
        "--t-end",
        "4e-6",
        "--json",
        "--out",
        short.to_str().unwrap()
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let j: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j["grid"]["dt"], 4e-6);
    std::fs::remove_dir_all(&root).unwrap();
}
