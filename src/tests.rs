//! The command line in process: each command end to end on the one-DOF negative_damping model
//! (fast, with a closed-form eigenvalue, paper Eqs. 1–2) and the checks that stop bad input
//! before any analysis runs, on single_wheel.

use std::path::PathBuf;

use clap::Parser;
use serde_json::Value;

use crate::main_with;

fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("squeal-cmd-test-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// Run `squeal ARGS -q` in process: (exit code, stdout).
fn run(args: &[&str]) -> (i32, String) {
    let all = ["squeal", "-q"]
        .into_iter()
        .chain(args.iter().copied())
        .map(std::ffi::OsString::from);
    let mut out = Vec::new();
    let code = main_with(all, &mut out);
    (code, String::from_utf8(out).unwrap())
}

/// The error of a failing command line, as `main` prints it (without `error: `).
fn error(args: &[&str]) -> (i32, String) {
    let cli =
        crate::cli::Cli::try_parse_from(std::iter::once("squeal").chain(args.iter().copied()))
            .unwrap();
    let e = crate::run(&cli, &mut Vec::new()).unwrap_err();
    (e.exit_code(), e.to_string())
}

fn data_lines(csv: &str) -> Vec<&str> {
    csv.lines().filter(|l| !l.starts_with('#')).collect()
}

/// Re λ of the negative-damping model (Eqs. 1–2, underdamped).
fn nd_growth(p_net: f64, mu_nd: f64, c_theta: f64) -> f64 {
    let (ro, ri): (f64, f64) = (9.5, 5.5);
    let r_eff = 2.0 / 3.0 * (ro.powi(3) - ri.powi(3)) / (ro.powi(2) - ri.powi(2));
    (-c_theta + 2.0 * 4.0 * mu_nd * 20.0 * p_net * r_eff) / (2.0 * 15.5)
}

#[test]
fn map_writes_csv_json_and_plots() {
    let root = scratch("map");
    let out = root.join("m");
    let (code, text) = run(&[
        "map",
        "--model",
        "negative_damping",
        "--x",
        "P_net=100:3000:12",
        "--y",
        "mu_nd=0:0.0015:9",
        "--set",
        "C_theta=900",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{text}");
    assert!(
        text.contains("108 grid points, 108 with an operating point"),
        "{text}"
    );
    assert!(
        text.contains(&format!("wrote 4 files to {}/", out.display())),
        "{text}"
    );
    let csv = std::fs::read_to_string(out.join("map.csv")).unwrap();
    // plain CSV, header first; the provenance is the stamp of map.json
    assert!(
        csv.starts_with("P_net,mu_nd,") && !csv.contains('#'),
        "{csv}"
    );
    let stamp: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("map.json")).unwrap()).unwrap();
    assert_eq!(stamp["model"], "negative_damping");
    assert_eq!(
        stamp["parameters"]["C_theta"], 900.0,
        "stamp has the --set value"
    );
    let rows = data_lines(&csv);
    assert_eq!(
        rows[0],
        "P_net,mu_nd,n_operating_points,max_real,freq_hz,damping_ratio,unstable,max_residual,family,failed"
    );
    assert_eq!(rows.len(), 1 + 108);
    for r in &rows[1..] {
        let f: Vec<f64> = r.split(',').take(4).map(|v| v.parse().unwrap()).collect();
        let expect = nd_growth(f[0], f[1], 900.0);
        assert!(
            (f[3] - expect).abs() < 1e-9 * (1.0 + expect.abs()),
            "{r}: {expect}"
        );
        assert_eq!(
            r.split(',').nth(6),
            Some(if expect > 1e-6 { "1" } else { "0" }),
            "{r}"
        );
    }
    let j: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("map.json")).unwrap()).unwrap();
    assert_eq!(j["model"], "negative_damping");
    assert_eq!(j["grid"]["x"]["count"], 12);
    assert_eq!(j["parameters"]["C_theta"], 900.0);
    assert_eq!(j["max_real"].as_array().unwrap().len(), 9);
    assert!(!j["stability_boundary"].as_array().unwrap().is_empty());
    for f in ["map.png", "map.svg", crate::output_dir::MARKER_FILE] {
        assert!(out.join(f).is_file(), "{f}");
    }
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn map_over_the_axes_the_model_declares() {
    // negative_damping declares P_net × mu_nd (not the single wheel's P_net × mu_brk).
    let root = scratch("declared");
    let out = root.join("m");
    let (code, text) = run(&[
        "--model",
        "negative_damping",
        "map",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{text}");
    assert!(
        text.contains("map of P_net=100:3000:59 × mu_nd=0:0.0015:31"),
        "{text}"
    );
    let csv = std::fs::read_to_string(out.join("map.csv")).unwrap();
    assert!(data_lines(&csv)[0].starts_with("P_net,mu_nd,"));
    assert_eq!(data_lines(&csv).len(), 1 + 59 * 31);
    // One axis given, the other the model's.
    let (code, text) = run(&[
        "map",
        "--model",
        "negative_damping",
        "--x",
        "C_theta=500:900:3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{text}");
    assert!(
        text.contains("C_theta=500:900:3 × mu_nd=0:0.0015:31"),
        "{text}"
    );
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn failed_map_leaves_no_output() {
    let root = scratch("mapfail");
    let out = root.join("m");
    // The last column has P_net < 0: invalid after the first points were computed.
    let (code, _) = run(&[
        "map",
        "--model",
        "negative_damping",
        "--x",
        "P_net=3000:-100:5",
        "--y",
        "mu_nd=0:0.001:3",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 2);
    assert_eq!(
        std::fs::read_dir(&root).unwrap().count(),
        0,
        "nothing left behind"
    );
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn input_and_usage_errors() {
    let cases: &[(&[&str], i32, &str)] = &[
        (
            &["map", "--x", "P_net=100:3000"],
            2,
            "--x `P_net=100:3000`: expected NAME=START:STOP:COUNT, got 2 fields after `=`",
        ),
        (
            &["map", "--x", "P_nt=1:2:3"],
            2,
            "--x `P_nt=1:2:3`: the model has no parameter `P_nt`; did you mean `P_net`?",
        ),
        (
            &["map", "--x", "P_net=1:2:3", "--y", "P_net=1:2:3"],
            2,
            "--x `P_net=1:2:3` and --y `P_net=1:2:3` sweep the same parameter; choose two different ones",
        ),
        (
            &["map", "--x", "P_net=1:2:2000", "--y", "mu_brk=1:2:2000"],
            2,
            "--x `P_net=1:2:2000` × --y `mu_brk=1:2:2000`: grid too large (at most 1000000 points)",
        ),
        (
            &["point", "--set", "mu_brk"],
            2,
            "--set `mu_brk`: expected name=value (no `=` found)",
        ),
        (
            &["point", "--set", "mu=0.3"],
            2,
            "--set `mu=0.3`: the model has no parameter `mu`",
        ),
        (
            &["point", "--set", "zzzzzz=1"],
            2,
            "(`squeal params` lists them)",
        ),
        (&["point", "--set", "P_net=-5"], 2, "invalid parameters: "),
        (
            &["point", "--params", "/nonexistent/p.toml"],
            2,
            "--params `/nonexistent/p.toml`",
        ),
        (
            &["simulate", "--dt", "0"],
            2,
            "--dt `0`: expected a time step > 0 (s)",
        ),
        (
            &["simulate", "--t-end", "1", "--dt", "2"],
            2,
            "--dt `2` is longer than --t-end `1`",
        ),
        (
            &["simulate", "--t-end", "1e9", "--dt", "1e-6"],
            2,
            "steps is more than the limit",
        ),
        (
            &["simulate", "--ensemble", "P_nett=1:2:3"],
            2,
            "--ensemble `P_nett=1:2:3`: the model has no parameter `P_nett`; did you mean `P_net`?",
        ),
        (
            &["sweep", "--param", "K3=1:2:0"],
            2,
            "COUNT must be an integer ≥ 1, got 0",
        ),
        (&["modes", "--count", "0"], 2, "--count `0`"),
        (
            &["point", "--model", "single_whel"],
            2,
            "--model `single_whel`: no such model; did you mean `single_wheel`? (available: single_wheel, negative_damping, wheel_pair, multi_stage, single_wheel_hydraulic, multi_stage_hydraulic, multi_stage_pair, multi_stage_hydraulic_line, pad_disc)",
        ),
        // Regression: `params --set P_nett=1` exited 0, ignoring the bad --set
        (
            &["params", "--set", "P_nett=1"],
            2,
            "--set `P_nett=1`: the model has no parameter `P_nett`; did you mean `P_net`?",
        ),
        (
            &["params", "--params", "/nonexistent/p.toml"],
            2,
            "--params `/nonexistent/p.toml`",
        ),
        // Regression: extreme values printed as 300-digit decimals
        (
            &["point", "--model", "negative_damping", "--set", "K_theta=1e300"],
            2,
            "--set `K_theta=1e300`: the model has no parameter `K_theta`",
        ),
        // Regression: unbounded work and output, refused with the estimate and the flag
        (
            &["sweep", "--param", "P_net=100:3000:150000"],
            2,
            "sweep over --param `P_net=100:3000:150000` would be about 3.6 GB (150000 values × 17 states), more than the limit of 2000 MB; raise it with --max-output-mb",
        ),
        (
            &["--max-output-mb", "1", "sweep", "--param", "P_net=100:3000:100"],
            2,
            "would be about 2.4 MB (100 values × 17 states), more than the limit of 1 MB",
        ),
        (
            &["simulate", "--t-end", "100", "--dt", "1e-6", "--every", "1"],
            2,
            "simulate: time_history.csv would be about 34.0 GB (100000001 rows × 17 columns; fewer with a larger --every or fewer --output columns), more than the limit of 2000 MB; raise it with --max-output-mb",
        ),
        (
            &["simulate", "--ensemble", "P_net=100:3000:1000000"],
            2,
            "--ensemble `P_net=100:3000:1000000` would take 5.000e10 integration steps (1000000 members × 50000 steps), more than the limit of 1e9; raise it with --max-steps",
        ),
        // Regression: `--jobs 100000` tried to spawn 100 000 threads
        (
            &["--jobs", "100000", "point"],
            2,
            "--jobs `100000`: expected a number of threads from 1 to 256",
        ),
        (
            &["params", "negative_dampin"],
            2,
            "did you mean `negative_damping`?",
        ),
    ];
    for (args, code, msg) in cases {
        let (c, e) = error(args);
        assert_eq!(c, *code, "{args:?}: {e}");
        assert!(e.contains(msg), "{args:?}: {e}");
        assert!(!e.contains('\n'));
    }
}

/// The input defects a hostile probe found, one case (or more) per class; each failed before
/// the fix as the comment says. All are input errors (exit code 2) found before any analysis
/// runs or any value of an axis is made.
#[test]
fn hostile_input_is_refused_with_one_short_line() {
    let root = scratch("hostile");
    let file = |name: &str, text: &str| {
        let p = root.join(name);
        std::fs::write(&p, text).unwrap();
        p.to_str().unwrap().to_string()
    };
    let unknown_table = file("aftt.toml", "model = \"wheel_pair\"\n[aftt]\nd_e = 7.0\n");
    let misspelt = file("foer.toml", "[foer]\nK_rod = 2e5\n");
    let middle = file("middle.toml", "[middle]\nK_rod = 2e5\n");
    let named = file("named.toml", "contact_mode = \"partial\"\n");
    let long_key = file("long.toml", &format!("{} = 1\n", "k".repeat(1 << 20)));
    let long_set = format!("{}=1", "k".repeat(1 << 20));
    let long_value = format!("P_net={}", "x".repeat(1 << 20));
    let long_axis = format!("{}=1:2:3", "k".repeat(1 << 20));
    let cases: Vec<(Vec<&str>, &str)> = vec![
        // 1. exited 101 "capacity overflow": every count is bounded before anything is made
        (
            vec!["map", "--x", "P_net=100:3000:18446744073709551615", "--y", "mu_brk=0.1:0.7:3"],
            "--x `P_net=100:3000:18446744073709551615`: too many values, 18446744073709551615 (at most 1000000)",
        ),
        (
            vec!["sweep", "--param", "P_net=1:2:18446744073709551615"],
            "--param `P_net=1:2:18446744073709551615`: too many values",
        ),
        (
            vec!["simulate", "--ensemble", "P_net=1:2:99999999999999999999999"],
            "--ensemble `P_net=1:2:18446744073709551615`: too many values",
        ),
        // 2. counts of 1e9 built an 8 GB axis before "grid too large"
        (
            vec!["map", "--x", "P_net=100:3000:1000000000", "--y", "mu_brk=0.1:0.7:1000000000"],
            "--x `P_net=100:3000:1000000000`: too many values, 1000000000 (at most 1000000)",
        ),
        (
            vec!["map", "--x", "P_net=100:3000:1000000", "--y", "mu_brk=0.1:0.7:1000000"],
            "grid too large (at most 1000000 points)",
        ),
        // 3. overlapping axes exited 0 with one axis without effect
        (
            vec!["map", "--model", "multi_stage", "--x", "K1[3]=1000:1e5:3", "--y", "K1=1000:1e5:2"],
            "--x `K1[3]=1000:100000:3` and --y `K1=1000:100000:2` both set `K1[3]`",
        ),
        (
            vec!["map", "--model", "wheel_pair", "--x", "fore.d_e=0:10:3", "--y", "d_e=6:10:2"],
            "--x `fore.d_e=0:10:3` and --y `d_e=6:10:2` both set `fore.d_e`",
        ),
        (
            vec!["map", "--x", "P_net=100:3000:3", "--y", "mu_brk=0.1:0.7:2", "--set", "P_net=500"],
            "--x `P_net=100:3000:3` and --set `P_net=500` both set `P_net`",
        ),
        (
            vec!["sweep", "--model", "wheel_pair", "--param", "d_e=6:10:3", "--set", "aft.d_e=7"],
            "--param `d_e=6:10:3` and --set `aft.d_e=7` both set `aft.d_e`",
        ),
        // 5. a mistyped table set every instance's copy
        (
            vec!["point", "--model", "wheel_pair", "--params", &unknown_table],
            "aftt.toml:2: unknown table `[aftt]`; did you mean `[aft]`?",
        ),
        (
            vec!["point", "--model", "multi_stage_pair", "--params", &misspelt],
            "foer.toml:1: unknown table `[foer]`; did you mean `[fore]`?",
        ),
        (
            vec!["point", "--model", "multi_stage_pair", "--params", &middle],
            "middle.toml:1: unknown table `[middle]` (model `multi_stage_pair` has the instance tables [fore], [aft] and the grouping tables [geometry],",
        ),
        // 6. said "value is not a number" of a parameter the model does not have
        (
            vec!["point", "--model", "negative_damping", "--set", "contact_mode=partial"],
            "--set `contact_mode=partial`: the model has no parameter `contact_mode`",
        ),
        (
            vec!["point", "--model", "wheel_pair", "--set", "aft.contact_mode=partial"],
            "--set `aft.contact_mode=partial`: the model has no parameter `aft.contact_mode`; did you mean `contact_mode`?",
        ),
        (
            vec!["point", "--model", "negative_damping", "--params", &named],
            "named.toml:1: unknown parameter `contact_mode`",
        ),
        (
            vec!["point", "--set", "K3=partial"],
            "--set `K3=partial`: expected a number (`partial` is not a number, and `K3` has no named values)",
        ),
        // 7. a 1 MB key gave a 1 MB line
        (vec!["point", "--params", &long_key], "unknown parameter `kkkk"),
        (vec!["point", "--set", &long_set], "the model has no parameter `kkkk"),
        (vec!["point", "--set", &long_value], "expected a number (`xxxx"),
        (vec!["map", "--x", &long_axis, "--y", "mu_brk=0.1:0.7:2"], "the model has no parameter `kkkk"),
    ];
    for (args, msg) in &cases {
        let (code, e) = error(args);
        let shown: Vec<String> = args
            .iter()
            .map(|a| squeal_input::echo(a).into_owned())
            .collect();
        assert_eq!(code, 2, "{shown:?}: {e}");
        assert!(e.contains(msg), "{shown:?}: {e}");
        assert!(!e.contains('\n'));
        assert!(e.chars().count() < 600, "{shown:?}: {} characters", e.len());
    }
    std::fs::remove_dir_all(&root).ok();
}

/// Defect class 4: `"K1[3]" = 12345.0` followed by `K1 = 9000.0` gave `K1[3] = 9000`. A
/// family's element and the family resolve the same way whatever their order (the element
/// wins; an instance's key wins over a shared one, docs/conventions.md "Parameter files").
#[test]
fn a_files_keys_apply_whatever_their_order() {
    let root = scratch("order");
    for (name, text) in [
        ("element_first.toml", "\"K1[3]\" = 12345.0\nK1 = 9000.0\n"),
        ("family_first.toml", "K1 = 9000.0\n\"K1[3]\" = 12345.0\n"),
        (
            "tables.toml",
            "[stack]\n\"K1[3]\" = 12345.0\n[contact]\nK1 = 9000.0\n",
        ),
    ] {
        let path = root.join(name);
        std::fs::write(&path, text).unwrap();
        let (code, json) = run(&[
            "point",
            "--model",
            "multi_stage",
            "--params",
            path.to_str().unwrap(),
            "--json",
        ]);
        assert_eq!(code, 0, "{name}: {json}");
        let j: Value = serde_json::from_str(&json).unwrap();
        assert_eq!(j["parameters"]["K1[3]"], 12345.0, "{name}");
        assert_eq!(j["parameters"]["K1[2]"], 9000.0, "{name}");
    }
    for (name, text) in [
        (
            "inst_first.toml",
            "model = \"wheel_pair\"\n[aft]\nd_e = 7.0\n[geometry]\nd_e = 9.0\n",
        ),
        (
            "shared_first.toml",
            "model = \"wheel_pair\"\nd_e = 9.0\n[aft]\nd_e = 7.0\n",
        ),
    ] {
        let path = root.join(name);
        std::fs::write(&path, text).unwrap();
        let (code, json) = run(&[
            "point",
            "--model",
            "wheel_pair",
            "--params",
            path.to_str().unwrap(),
            "--json",
        ]);
        assert_eq!(code, 0, "{name}: {json}");
        let j: Value = serde_json::from_str(&json).unwrap();
        assert_eq!(
            (&j["parameters"]["fore.d_e"], &j["parameters"]["aft.d_e"]),
            (&Value::from(9.0), &Value::from(7.0)),
            "{name}"
        );
    }
    std::fs::remove_dir_all(&root).ok();
}

#[test]
fn point_json_contract() {
    let (code, text) = run(&[
        "point",
        "--model",
        "negative_damping",
        "--json",
        "--set",
        "P_net=3000",
    ]);
    assert_eq!(code, 0);
    let j: Value = serde_json::from_str(&text).unwrap();
    assert_eq!(j["software"], crate::stamp::software_id());
    assert_eq!(j["parameters"]["P_net"], 3000.0);
    let op = &j["operating_points"][0];
    assert!(op["state"]["theta"].as_f64().unwrap() > 0.0);
    assert_eq!(op["stable"], false, "unstable at 3000 psi");
    assert_eq!(op["primary"], true);
    let e = &op["eigenvalues"][0];
    let expect = nd_growth(3000.0, 6.9e-4, 850.0);
    assert!((e["re"].as_f64().unwrap() - expect).abs() < 1e-9 * expect);
    assert!(e["im"].is_f64() && e["damping_ratio"].as_f64().unwrap() < 0.0);
    let (code, text) = run(&["point", "--model", "negative_damping"]);
    assert_eq!(code, 0);
    assert!(
        text.contains("negative_damping: 1 operating point") && text.contains("stable"),
        "{text}"
    );
}

#[test]
fn sweep_modes_simulate_outputs() {
    let root = scratch("others");
    let o = |n: &str| root.join(n).to_str().unwrap().to_string();
    let nd = ["--model", "negative_damping"];
    let with =
        |args: &[&str]| -> Vec<String> { args.iter().chain(&nd).map(|s| s.to_string()).collect() };
    let argv = with(&["sweep", "--param", "P_net=100:3000:15", "--out", &o("sw")]);
    let (code, _) = run(&argv.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(code, 0);
    let csv = std::fs::read_to_string(root.join("sw/sweep.csv")).unwrap();
    assert_eq!(data_lines(&csv).len(), 16);
    let ev = std::fs::read_to_string(root.join("sw/eigenvalues.csv")).unwrap();
    assert_eq!(data_lines(&ev).len(), 1 + 15, "one pair per value");
    assert!(root.join("sw/root_locus.png").is_file() && root.join("sw/root_locus.svg").is_file());

    let argv = with(&["modes", "--out", &o("md"), "--json"]);
    let (code, text) = run(&argv.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(code, 0);
    let j: Value = serde_json::from_str(&text).unwrap();
    let modes = j["operating_points"][0]["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 1, "the one oscillatory mode with im > 0");
    let shape = &modes[0]["shape"][0];
    assert!(
        (shape["amplitude"].as_f64().unwrap() - 1.0).abs() < 1e-12,
        "{shape}"
    );
    assert!(shape["phase_deg"].as_f64().unwrap().abs() < 1e-9, "{shape}");
    assert_eq!(modes[0]["dominant_dofs"][0], "theta");
    assert!(modes[0]["family"].is_null());
    assert!(root.join("md/mode_01.png").is_file());
    let mc = std::fs::read_to_string(root.join("md/modes.csv")).unwrap();
    assert!(data_lines(&mc)[0].ends_with("theta_amp,theta_phase_deg"));

    let argv = with(&[
        "simulate",
        "--t-end",
        "0.2",
        "--dt",
        "1e-4",
        "--set",
        "P_net=3000",
        "--json",
        "--out",
        &o("sim"),
    ]);
    let (code, text) = run(&argv.iter().map(String::as_str).collect::<Vec<_>>());
    assert_eq!(code, 0, "{text}");
    let j: Value = serde_json::from_str(&text).unwrap();
    for k in ["growth_rate", "dominant_freq_hz", "signal_amplitude"] {
        assert!(!j[k].is_null(), "{k}");
    }
    // negative_damping's declared signal is the torsion angle, not a rod load
    assert_eq!(j["signal"], "theta");
    assert!(j["rod_load_amplitude"].is_null());
    assert_eq!(
        j["spectrum_signal"], "theta",
        "the signal the model declares"
    );
    let expect = nd_growth(3000.0, 6.9e-4, 850.0);
    let g = j["growth_rate"].as_f64().unwrap();
    assert!(
        (g - expect).abs() < 0.05 * expect,
        "growth {g} vs Re λ {expect}"
    );
    assert!(j["rim_separation"].is_null() && j["stopped"].is_null());
    assert_eq!(j["grid"]["dt"], 1e-4);
    let th = std::fs::read_to_string(root.join("sim/time_history.csv")).unwrap();
    assert_eq!(data_lines(&th)[0], "t,theta,r_eff,K_theta,mu_brk,T");
    assert_eq!(data_lines(&th).len(), 1 + 2001);
    for f in [
        "time_history.png",
        "time_history.svg",
        "spectrum.png",
        "spectrum.svg",
        "spectrum.csv",
        "simulate.json",
    ] {
        assert!(root.join("sim").join(f).is_file(), "{f}");
    }
    std::fs::remove_dir_all(&root).unwrap();
}

#[test]
fn models_and_params_listing() {
    let (code, text) = run(&["models"]);
    assert_eq!(code, 0);
    for m in ["single_wheel", "negative_damping", "wheel_pair"] {
        assert!(text.contains(m), "{text}");
    }
    let (code, text) = run(&["params", "negative_damping"]);
    assert_eq!(code, 0);
    assert!(text.contains("mu_nd") && text.contains("s/rad"), "{text}");
    let (code, text) = run(&["params", "--toml", "--model", "negative_damping"]);
    assert_eq!(code, 0);
    assert_eq!(
        Some(text.as_str()),
        <squeal_models::NegativeDamping as squeal_runtime::Model>::default_toml()
    );
}

#[test]
fn main_with_exit_codes() {
    let args = |v: &[&str]| v.iter().map(std::ffi::OsString::from).collect::<Vec<_>>();
    let mut out = Vec::new();
    assert_eq!(main_with(args(&["squeal", "--help"]), &mut out), 0);
    assert!(String::from_utf8(out).unwrap().contains("Exit codes"));
    assert_eq!(
        main_with(args(&["squeal", "map", "--bogus"]), &mut Vec::new()),
        2
    );
    assert_eq!(
        main_with(
            args(&["squeal", "point", "--model", "nope"]),
            &mut Vec::new()
        ),
        2
    );
    let e =
        crate::error::from_clap(&crate::cli::Cli::try_parse_from(["squeal", "mapp"]).unwrap_err());
    assert!(
        e.to_string().starts_with("unrecognized subcommand 'mapp'"),
        "{e}"
    );
    assert!(!e.to_string().contains('\n'));
}

/// Regression: `simulate --t-end 0.01` printed "growth rate NaN 1/s" with exit 0; the default run
/// (linearly unstable, decaying: Coulomb stick at small amplitude) printed −71.5 1/s at "3 Hz"
/// without a word.
#[test]
fn simulate_summary_says_what_it_could_not_measure() {
    let root = scratch("summary");
    let o = |n: &str| root.join(n).to_str().unwrap().to_string();
    let (code, text) = run(&["simulate", "--t-end", "0.01", "--out", &o("short")]);
    assert_eq!(code, 0, "{text}");
    assert!(!text.contains("NaN"), "{text}");
    assert!(
        text.contains("growth rate          not enough cycles to fit a growth rate (needs ≥ 3"),
        "{text}"
    );
    let (code, text) = run(&["simulate", "--t-end", "0.01", "--out", &o("sj"), "--json"]);
    assert_eq!(code, 0);
    let j: Value = serde_json::from_str(&text).unwrap();
    assert!(j["growth_rate"].is_null());
    let why = j["growth_rate_reason"].as_str().unwrap();
    assert!(
        why.starts_with("not enough cycles to fit a growth rate"),
        "{why}"
    );

    let (code, text) = run(&["simulate", "--out", &o("default")]);
    assert_eq!(code, 0, "{text}");
    assert!(
        text.contains("the motion decays although the linearization grows")
            && text.contains("Coulomb friction sticking"),
        "{text}"
    );
    assert!(
        text.contains("dominant frequency   none: the signal does not oscillate"),
        "{text}"
    );
    let j: Value =
        serde_json::from_str(&std::fs::read_to_string(root.join("default/simulate.json")).unwrap())
            .unwrap();
    assert_eq!(j["decays_though_linearly_unstable"], true);
    assert_eq!(j["dominant_is_oscillation"], false);
    assert!(j["growth_rate_reason"].is_null() && j["growth_rate"].is_f64());
    std::fs::remove_dir_all(&root).ok();
}

/// Regression: `--ensemble m_s=-1:1:3` and `--ensemble W=100:200:2` exited 0 with invalid or
/// all-failed members.
#[test]
fn ensembles_of_invalid_or_failed_members_are_errors() {
    let root = scratch("ensemble");
    let o = |n: &str| root.join(n).to_str().unwrap().to_string();
    let (code, e) = error(&["simulate", "--ensemble", "m_s=-1:1:3", "--out", &o("e1")]);
    assert_eq!(code, 2, "{e}");
    assert!(
        e.starts_with("--ensemble `m_s=-1:1:3`: member m_s = -1: "),
        "{e}"
    );
    assert!(
        !root.join("e1").exists(),
        "nothing written for invalid input"
    );
    let args = [
        "simulate",
        "--ensemble",
        "W=100:200:2",
        "--t-end",
        "0.02",
        "--out",
        &o("e2"),
    ];
    let (code, e) = error(&args);
    assert_eq!(code, 1, "{e}");
    assert!(
        e.starts_with(
            "every member of the ensemble over W=100:200:2 failed or stopped; the first: "
        ),
        "{e}"
    );
    assert!(
        root.join("e2/ensemble.json").is_file(),
        "the summaries are kept"
    );
    std::fs::remove_dir_all(&root).ok();
}

/// Regression: `point --set m_s=1e-300` printed "— stable" beside λ = +264.8 1/s (the stability
/// tolerance scales with a spectral radius of 8e300); `1e300` likewise beside λ = 0.
#[test]
fn no_verdict_beside_eigenvalues_it_cannot_classify() {
    for m_s in ["m_s=1e-300", "m_s=1e300"] {
        let (code, text) = run(&["point", "--set", m_s]);
        assert_eq!(code, 0, "{text}");
        assert!(
            text.contains("— stability undetermined: ") && text.contains("<- not resolved"),
            "{m_s}: {text}"
        );
        assert!(!text.contains("— stable"), "{m_s}: {text}");
        let (_, json) = run(&["point", "--set", m_s, "--json"]);
        let j: Value = serde_json::from_str(&json).unwrap();
        let op = &j["operating_points"][0];
        assert!(op["stable"].is_null(), "{m_s}: {op}");
        assert!(op["stability_undetermined"]
            .as_str()
            .unwrap()
            .contains("below the resolution"));
    }
    let (_, json) = run(&["point", "--json"]);
    let j: Value = serde_json::from_str(&json).unwrap();
    assert!(j["operating_points"][0]["stability_undetermined"].is_null());
    assert!(j["operating_points"][0]["stable"].is_boolean());
}

/// Regression: a sweep or map point whose eigenvalues cannot be classified is counted as
/// undetermined, and its `unstable` cell is empty, not 0.
#[test]
fn maps_and_sweeps_count_undetermined_points() {
    let d = scratch("unclassified");
    let out = d.join("sw");
    let out = out.to_str().unwrap();
    let (code, text) = run(&["sweep", "--param", "m_s=1e-300:2e-300:2", "--out", out]);
    assert_eq!(code, 0, "{text}");
    assert!(text.contains("0 unstable, 2 undetermined"), "{text}");
    let csv = std::fs::read_to_string(d.join("sw/sweep.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv.lines().map(|l| l.split(',').collect()).collect();
    let col = rows[0].iter().position(|c| *c == "unstable").unwrap();
    assert!(rows[1..].iter().all(|r| r[col].is_empty()), "{csv}");
    let m = d.join("m");
    let (code, json) = run(&[
        "map",
        "--x",
        "m_s=1e-300:2e-300:2",
        "--y",
        "mu_brk=0.3:0.4:2",
        "--out",
        m.to_str().unwrap(),
        "--json",
    ]);
    assert_eq!(code, 0, "{json}");
    let j: Value = serde_json::from_str(&json).unwrap();
    assert_eq!(j["n_undetermined"], 4, "{j}");
    // a sensible sweep has none, and says nothing of them
    let (_, text) = run(&["sweep", "--param", "P_net=200:300:2", "--out", out]);
    assert!(!text.contains("undetermined"), "{text}");
    std::fs::remove_dir_all(&d).ok();
}

/// Regression: the bounds are documented in `--help`.
#[test]
fn help_documents_the_bounds() {
    let (code, text) = run(&["--help"]);
    assert_eq!(code, 0);
    for s in [
        "Bounds (every input that scales work, memory or disk)",
        "--jobs 1 to 256",
        "--max-output-mb <MB>",
        "--max-steps <N>",
        "regular files",
    ] {
        assert!(text.contains(s), "{s}: {text}");
    }
}

/// Regression: negative_damping's stiffness warning blamed regularized Coulomb terms tanh(v/eps)
/// that the model does not have.
#[test]
fn stiffness_warning_blames_only_terms_the_model_has() {
    let root = scratch("stiff");
    let out = root.join("s");
    let args = [
        "simulate",
        "--model",
        "negative_damping",
        "--dt",
        "5e-3",
        "--t-end",
        "0.3",
        "--json",
        "--out",
        out.to_str().unwrap(),
    ];
    let (code, text) = run(&args);
    assert_eq!(code, 0, "{text}");
    let j: Value = serde_json::from_str(&text).unwrap();
    let w: Vec<&str> = j["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .map(|w| w.as_str().unwrap())
        .collect();
    assert!(
        w.iter()
            .any(|w| w.contains("for the Jacobian of the nonlinear equations")),
        "{w:?}"
    );
    assert!(!w.iter().any(|w| w.contains("regulariz")), "{w:?}");
    std::fs::remove_dir_all(&root).ok();
}

/// Regression: `--set fore.d_e=7.5` and `map --x fore.d_e=…` were "must be an identifier" though
/// `params wheel_pair` lists `fore.d_e`; `map --model wheel_pair --x d_e=…` said there is no
/// `d_e`.
#[test]
fn instance_parameters_by_their_listed_and_plain_names() {
    let root = scratch("instance");
    let (code, json) = run(&[
        "point",
        "--model",
        "wheel_pair",
        "--set",
        "fore.d_e=7.5",
        "--json",
    ]);
    assert_eq!(code, 0, "{json}");
    let j: Value = serde_json::from_str(&json).unwrap();
    assert_eq!(j["parameters"]["fore.d_e"], 7.5);
    assert_ne!(j["parameters"]["aft.d_e"], 7.5);
    for x in ["fore.d_e=7:8:2", "d_e=7:8:2"] {
        let out = root.join(x.split('=').next().unwrap());
        let (code, text) = run(&[
            "map",
            "--model",
            "wheel_pair",
            "--x",
            x,
            "--y",
            "mu_brk=0.3:0.4:2",
            "--out",
            out.to_str().unwrap(),
        ]);
        assert_eq!(code, 0, "{x}: {text}");
    }
    let (code, e) = error(&["point", "--model", "wheel_pair", "--set", "fore.d_ee=1"]);
    assert_eq!(code, 2);
    assert!(
        e.contains("the model has no parameter `fore.d_ee`; did you mean ")
            && e.contains("`fore.d_e`"),
        "{e}"
    );
    std::fs::remove_dir_all(&root).ok();
}

/// Regression: `point --json` for wheel_pair lacked each mode's family, which `modes --json` has.
#[test]
fn point_json_carries_each_modes_family() {
    let (code, json) = run(&["point", "--model", "wheel_pair", "--json"]);
    assert_eq!(code, 0, "{json}");
    let j: Value = serde_json::from_str(&json).unwrap();
    let eigs = j["operating_points"][0]["eigenvalues"].as_array().unwrap();
    let families: Vec<&str> = eigs.iter().filter_map(|e| e["family"].as_str()).collect();
    assert!(
        families.contains(&"in-phase") && families.contains(&"out-of-phase"),
        "{families:?}"
    );
    assert!(eigs.iter().all(|e| e.get("family").is_some()));
    // a model without an instance pair: the key, null
    let (_, json) = run(&["point", "--model", "negative_damping", "--json"]);
    let j: Value = serde_json::from_str(&json).unwrap();
    assert!(j["operating_points"][0]["eigenvalues"][0]["family"].is_null());
}

/// Regression: `simulate --set K_rod=1e12` failed with "cannot draw plot `./.o.tmp-…`: F_n[3] is
/// not finite"; the error names the divergence: time, step, state and the likely cause.
#[test]
fn divergence_is_named_not_the_plot_or_a_temporary() {
    let root = scratch("diverge");
    let out = root.join("o");
    let (code, e) = error(&[
        "simulate",
        "--set",
        "K_rod=1e12",
        "--t-end",
        "0.05",
        // given: without --dt the run takes a step RK4 is stable with (and does not diverge)
        "--dt",
        "1e-5",
        "-q",
        "--out",
        out.to_str().unwrap(),
    ]);
    assert_eq!(code, 1, "{e}");
    assert!(
        e.starts_with("integration stopped: ")
            && e.contains(" became non-finite at t = ")
            && e.contains("(step ")
            && e.contains("likely cause: the time step exceeds RK4's stability limit"),
        "{e}"
    );
    assert!(!e.contains(".tmp-") && !e.contains("plot"), "{e}");
    std::fs::remove_dir_all(&root).ok();
}

/// `--max-output-mb` is validated and applied by every command that writes results: `0` is a
/// usage error, a bound below the estimate refuses with the estimate, before anything is written.
#[test]
fn every_command_applies_the_output_bound() {
    let root = scratch("bounds");
    let out = root.join("o");
    let out = out.to_str().unwrap();
    let nd = ["--model", "negative_damping"];
    let commands: Vec<Vec<&str>> = vec![
        vec![
            "map",
            "--x",
            "P_net=100:3000:5",
            "--y",
            "mu_nd=0:0.001:4",
            "--out",
            out,
        ],
        vec!["modes", "--out", out],
        vec!["point"],
        vec!["point", "--json"],
        vec!["sweep", "--param", "P_net=100:3000:5", "--out", out],
        vec!["simulate", "--t-end", "0.001", "--out", out],
        vec![
            "simulate",
            "--t-end",
            "0.001",
            "--ensemble",
            "P_net=100:3000:3",
            "--out",
            out,
        ],
    ];
    for c in &commands {
        fn with<'a>(c: &[&'a str], nd: [&'a str; 2], mb: &'a str) -> Vec<&'a str> {
            c.iter()
                .copied()
                .chain(nd)
                .chain(["--max-output-mb", mb])
                .collect()
        }
        let with = |mb: &'static str| with(c, nd, mb);
        let (code, e) = error(&with("0"));
        assert_eq!(code, 2, "{c:?}: {e}");
        assert_eq!(e, "--max-output-mb `0`: expected a number > 0", "{c:?}");
        let args = with("1e-6");
        let (code, e) = error(&args);
        assert_eq!(code, 2, "{c:?}: {e}");
        assert!(
            e.contains(" would be about ")
                && e.contains("more than the limit of 1e-6 MB; raise it with --max-output-mb"),
            "{c:?}: {e}"
        );
        assert!(!root.join("o").exists(), "{c:?} wrote its files");
        let (code, text) = run(&with("100"));
        assert_eq!(code, 0, "{c:?}: {text}");
        let _ = std::fs::remove_dir_all(root.join("o"));
    }
    // the bound of a map counts its memory: 1e6 points of multi_stage are about 3 GB
    let (code, e) = error(&[
        "map",
        "--model",
        "multi_stage",
        "--x",
        "P_net=100:3000:1000",
        "--y",
        "mu_brk=0.1:0.7:1000",
    ]);
    assert_eq!(code, 2, "{e}");
    assert!(
        e.contains("would be about 3.0 GB (1000000 grid points × 42 eigenvalues"),
        "{e}"
    );
    std::fs::remove_dir_all(&root).unwrap();
}

/// An undamped model (negative_damping without damping or friction slope): every mode is
/// marginal — labelled so, ζ never printed as −0.00000, no point unstable, no boundary drawn.
#[test]
fn undamped_modes_are_marginal_everywhere() {
    let root = scratch("undamped");
    let undamped = [
        "--model",
        "negative_damping",
        "--set",
        "C_theta=0",
        "--set",
        "mu_nd=0",
    ];
    let with = |args: &[&str]| -> Vec<String> {
        args.iter()
            .chain(undamped.iter())
            .map(|s| s.to_string())
            .collect()
    };
    let call = |args: &[&str]| {
        let a = with(args);
        run(&a.iter().map(String::as_str).collect::<Vec<_>>())
    };
    let modes = root.join("modes");
    let (code, text) = call(&["modes", "--out", modes.to_str().unwrap()]);
    assert_eq!(code, 0, "{text}");
    assert!(
        text.contains("marginal (Re λ within the stability tolerance of 0)"),
        "{text}"
    );
    assert!(
        !text.contains("decaying") && !text.contains("-0.00000"),
        "{text}"
    );
    let (code, text) = call(&["point"]);
    assert_eq!(code, 0, "{text}");
    assert!(
        text.contains("— stable") && text.contains("<- marginal"),
        "{text}"
    );
    assert!(
        !text.contains("-0.00000") && !text.contains("NaN"),
        "{text}"
    );
    let map = root.join("map");
    let (code, text) = call(&[
        "map",
        "--x",
        "P_net=100:3000:7",
        "--y",
        "R_e=8:14:5",
        "--out",
        map.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{text}");
    assert!(
        text.contains("35 with an operating point, 0 unstable"),
        "{text}"
    );
    let j: Value =
        serde_json::from_str(&std::fs::read_to_string(map.join("map.json")).unwrap()).unwrap();
    assert_eq!(j["stability_boundary"], serde_json::json!([]), "{j}");
    std::fs::remove_dir_all(&root).unwrap();
}

/// `map`, `sweep` and `--ensemble` over ±1e308 (the figure's padded range overflows) finish:
/// the figure is left out with a warning, the CSV and JSON files are written, exit code 0.
#[test]
fn a_figure_that_cannot_be_drawn_is_left_out() {
    let root = scratch("undrawable");
    let out = root.join("o");
    let out = out.to_str().unwrap();
    for (args, files) in [
        (
            vec![
                "map",
                "--x",
                "mu_nd=-1e308:1e308:3",
                "--y",
                "P_net=100:200:2",
            ],
            "wrote 2 files to",
        ),
        (
            vec!["sweep", "--param", "mu_nd=-1e308:1e308:3"],
            "wrote 3 files to",
        ),
        (
            vec![
                "simulate",
                "--t-end",
                "0.001",
                "--ensemble",
                "Omega_w=-1e308:1e308:3",
            ],
            "files to",
        ),
    ] {
        let all: Vec<&str> = args
            .iter()
            .copied()
            .chain(["--model", "negative_damping", "--out", out])
            .collect();
        let (code, text) = run(&all);
        assert!(text.contains(files), "{args:?}: {text}");
        assert!(!text.contains(".png") && !text.contains(".svg"), "{text}");
        assert!(code == 0 || args[0] == "simulate", "{args:?}: {text}");
        let _ = std::fs::remove_dir_all(root.join("o"));
    }
    std::fs::remove_dir_all(&root).unwrap();
}

/// A model without contacts (negative_damping) has no contact law to report; single_wheel's
/// summary names its law.
#[test]
fn the_contact_law_is_reported_only_for_models_with_contacts() {
    let root = scratch("contact-law");
    let out = root.join("s");
    let out = out.to_str().unwrap();
    let (code, text) = run(&[
        "simulate",
        "--model",
        "negative_damping",
        "--t-end",
        "0.001",
        "--out",
        out,
    ]);
    assert_eq!(code, 0, "{text}");
    assert!(
        !text.contains("contact law") && !text.contains("separation"),
        "{text}"
    );
    assert!(text.contains("dt = 1e-5 s"), "{text}");
    let (code, text) = run(&["simulate", "--t-end", "0.001", "--out", out]);
    assert_eq!(code, 0, "{text}");
    assert!(text.contains("contact law          full contact"), "{text}");
    std::fs::remove_dir_all(&root).unwrap();
}

/// Where no operating point exists the `unstable` cell is empty (as `max_real` is), not `0`
/// (which reads as stable).
#[test]
fn grid_points_without_an_operating_point_have_no_verdict() {
    let root = scratch("no-point-cells");
    let m = root.join("m");
    let (code, text) = run(&[
        "map",
        "--x",
        "P_net=0:300:2",
        "--y",
        "mu_brk=0.3:0.4:2",
        "--out",
        m.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{text}");
    let csv = std::fs::read_to_string(m.join("map.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv.lines().map(|l| l.split(',').collect()).collect();
    let col = rows[0].iter().position(|c| *c == "unstable").unwrap();
    for r in &rows[1..] {
        if r[0] == "0" {
            assert_eq!((r[2], r[col]), ("0", ""), "{csv}");
        } else {
            assert!(r[col] == "0" || r[col] == "1", "{csv}");
        }
    }
    let s = root.join("s");
    let (code, text) = run(&[
        "sweep",
        "--param",
        "P_net=0:300:2",
        "--out",
        s.to_str().unwrap(),
    ]);
    assert_eq!(code, 0, "{text}");
    let csv = std::fs::read_to_string(s.join("sweep.csv")).unwrap();
    let rows: Vec<Vec<&str>> = csv.lines().map(|l| l.split(',').collect()).collect();
    let col = rows[0].iter().position(|c| *c == "unstable").unwrap();
    assert_eq!((rows[1][0], rows[1][col]), ("0", ""), "{csv}");
    std::fs::remove_dir_all(&root).unwrap();
}

/// Where Newton converged, but only to roots outside the physical range, the reason says so —
/// not "best relative residual 0.00e0, tolerance 1e-10", which reads as a failure to converge.
#[test]
fn converged_roots_outside_the_range_are_named_as_such() {
    let (code, e) = error(&["point", "--set", "P_net=1e300"]);
    assert_eq!(code, 1, "{e}");
    assert!(
        e.contains("Newton iterations; every root they converged to lies outside the physical range of the first-order states"),
        "{e}"
    );
    assert!(!e.contains("best relative residual 0.00e0"), "{e}");
}

/// `squeal montecarlo` on negative_damping with mu_nd uniform across its crossing: the files
/// the command promises, their columns from the library, the propensity of the JSON summary
/// equal to the samples' verdicts, the figure, and the errors of a bad request.
#[test]
fn montecarlo_writes_samples_histogram_and_summary() {
    let root = scratch("montecarlo");
    let scatter = root.join("nd_scatter.toml");
    std::fs::write(
        &scatter,
        "model = \"negative_damping\"\n[scatter]\nmu_nd = { distribution = \"uniform\", min = 0.0, max = 0.0015 }\n",
    )
    .unwrap();
    let out = root.join("mc");
    let (s, o) = (scatter.to_str().unwrap(), out.to_str().unwrap());
    let args = [
        "montecarlo",
        "--model",
        "negative_damping",
        "--scatter",
        s,
        "--samples",
        "64",
        "--seed",
        "3",
        "--out",
        o,
    ];
    let (code, text) = run(&args);
    assert_eq!(code, 0, "{text}");
    assert!(text.contains("squeal propensity"), "{text}");
    for f in [
        "samples.csv",
        "histogram.csv",
        "drivers.csv",
        "convergence.csv",
        "montecarlo.json",
        "frequencies.png",
        "frequencies.svg",
    ] {
        assert!(out.join(f).is_file(), "{f} missing");
    }
    let csv = std::fs::read_to_string(out.join("samples.csv")).unwrap();
    let lines = data_lines(&csv);
    assert_eq!(
        lines[0],
        "index,mu_nd,outcome,max_real,max_real_freq_hz,dominant_freq_hz,dominant_family,n_unstable,reason"
    );
    assert_eq!(lines.len(), 65);
    let unstable = lines[1..]
        .iter()
        .filter(|l| l.split(',').nth(2) == Some("unstable"))
        .count();
    let j: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("montecarlo.json")).unwrap())
            .unwrap();
    assert_eq!(j["counts"]["samples"], 64);
    assert_eq!(j["counts"]["unstable"], unstable);
    assert_eq!(j["propensity"]["successes"], unstable);
    assert!(j.get("rows").is_none(), "the rows are samples.csv");
    // --json prints the same document
    let (code, printed) = run(&[&args[..], &["--json"]].concat());
    assert_eq!(code, 0);
    let p: Value = serde_json::from_str(&printed).unwrap();
    assert_eq!(p["propensity"], j["propensity"]);
    // a request out of range, an unknown sampler and a bad scatter file are one-line errors
    let (code, _) = run(&[&args[..5], &["--samples", "0"]].concat());
    assert_eq!(code, 2);
    let (code, _) = run(&[&args[..], &["--sampler", "halton"]].concat());
    assert_eq!(code, 2);
    std::fs::write(
        &scatter,
        "[scatter]\nmu_ndd = { distribution = \"uniform\", min = 0.0, max = 0.0015 }\n",
    )
    .unwrap();
    let (code, e) = error(&args);
    assert_ne!(code, 0);
    assert!(e.contains("mu_ndd") && e.contains("mu_nd"), "{e}");
    std::fs::remove_dir_all(&root).unwrap();
}
