//! End-to-end tests of `squeal continue` and `squeal boundary`: the files, their columns and
//! keys, the numbers they carry against the library, the defaults from the model's declared
//! axes, and bad input (one line, exit code 2, nothing written).

use std::path::Path;

use squeal_testkit::cli::{data_rows, read, scratch, text};
use squeal_testkit::squeal;

#[test]
fn continue_writes_the_branch_and_its_hopf_point() {
    let d = scratch("continue");
    let o = squeal!(
        &[
            "continue",
            "--param",
            "P_net=100:3000",
            "--set",
            "mu_brk=0.4",
            "--out",
            "c",
        ],
        &d,
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    assert!(out.contains("Hopf point at P_net=319.58"), "{out}");
    assert!(out.contains("hard onset"), "{out}");
    for f in [
        "continuation.csv",
        "continuation.json",
        "continuation.png",
        "continuation.svg",
    ] {
        assert!(d.join("c").join(f).is_file(), "{f}");
    }
    let rows = data_rows(&read(&d.join("c/continuation.csv")));
    let header = &rows[0];
    for c in [
        "P_net",
        "x_s",
        "omega_w",
        "F_rod",
        "max_real",
        "freq_hz",
        "stability",
        "n_unstable",
    ] {
        assert!(header.iter().any(|h| h == c), "{c} in {header:?}");
    }
    let col = |n: &str| header.iter().position(|h| h == n).unwrap();
    assert_eq!(rows[1][col("P_net")], "100");
    assert_eq!(rows.last().unwrap()[col("P_net")], "3000");
    assert_eq!(rows[1][col("stability")], "unstable");
    assert_eq!(rows.last().unwrap()[col("stability")], "stable");
    let j: serde_json::Value = serde_json::from_str(&read(&d.join("c/continuation.json"))).unwrap();
    assert_eq!(j["model"], "single_wheel");
    assert_eq!(j["parameters"]["mu_brk"], 0.4);
    assert_eq!(j["grid"]["param"]["name"], "P_net");
    assert_eq!(j["end"]["reason"], "stop");
    let sp = j["special_points"].as_array().unwrap();
    assert_eq!(sp.len(), 1);
    assert_eq!(sp[0]["kind"], "hopf");
    assert_eq!(sp[0]["onset"], "hard");
    let v = sp[0]["value"].as_f64().unwrap();
    assert!((319.0..320.0).contains(&v), "{v}");
    let f = sp[0]["freq_hz"].as_f64().unwrap();
    assert!((140.0..=250.0).contains(&f), "{f}");
    assert!(sp[0]["l1"].as_f64().unwrap() > 0.0);
    assert!(sp[0]["state"]["omega_w"].as_f64().unwrap() > 0.0);
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn continue_defaults_to_the_declared_sweep_and_prints_json() {
    let d = scratch("continue-default");
    let o = squeal!(
        &["continue", "--model", "negative_damping", "--json", "-q"],
        &d
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).expect("stdout is JSON");
    assert_eq!(j["grid"]["param"]["name"], "P_net");
    assert_eq!(j["grid"]["param"]["start"], 100.0);
    assert_eq!(j["grid"]["param"]["stop"], 3000.0);
    // Eq. 1: the pair crosses where 2 N mu_nd A_p P_net r_eff = C_theta; the model is linear
    let sp = &j["special_points"][0];
    assert_eq!(sp["kind"], "hopf");
    assert_eq!(sp["onset"], "degenerate");
    let r_eff = 2.0 / 3.0 * (9.5f64.powi(3) - 5.5f64.powi(3)) / (9.5f64.powi(2) - 5.5f64.powi(2));
    let p_h = 850.0 / (2.0 * 4.0 * 6.9e-4 * 20.0 * r_eff);
    let v = sp["value"].as_f64().unwrap();
    assert!((v - p_h).abs() <= 1e-8 * p_h, "{v} vs {p_h}");
    assert!(d.join("squeal-out/continue/continuation.csv").is_file());
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn boundary_over_a_finished_map() {
    let d = scratch("boundary");
    let o = squeal!(
        &[
            "map",
            "--x",
            "P_net=100:700:13",
            "--y",
            "mu_brk=0.1:0.7:13",
            "--out",
            "m",
            "-q",
        ],
        &d,
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    let o = squeal!(
        &[
            "boundary",
            "--x",
            "P_net=100:700",
            "--y",
            "mu_brk=0.1:0.7",
            "--map-from",
            "m",
            "--out",
            "b",
        ],
        &d,
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    assert!(out.contains("2 edge crossing(s), 1 Hopf curve(s)"), "{out}");
    assert!(out.contains("GH (GeneralizedHopf)"), "{out}");
    for f in [
        "boundary.csv",
        "boundary.json",
        "boundary.png",
        "boundary.svg",
    ] {
        assert!(d.join("b").join(f).is_file(), "{f}");
    }
    let rows = data_rows(&read(&d.join("b/boundary.csv")));
    assert_eq!(
        rows[0],
        ["curve", "P_net", "mu_brk", "freq_hz", "omega", "l1", "onset"]
    );
    assert!(rows.len() > 20);
    let onsets: Vec<&str> = rows[1..].iter().map(|r| r[6].as_str()).collect();
    assert!(onsets.contains(&"soft") && onsets.contains(&"hard"));
    let j: serde_json::Value = serde_json::from_str(&read(&d.join("b/boundary.json"))).unwrap();
    assert_eq!(j["x"]["unit"], "psi");
    assert_eq!(j["edge_crossings"].as_array().unwrap().len(), 2);
    assert_eq!(j["curves"][0]["end"], "edge");
    assert_eq!(j["codim2_points"][0]["label"], "GH");
    assert_eq!(j["map_from"], "m");
    std::fs::remove_dir_all(&d).unwrap();
}

/// A failing command: exit code 2, one `error:` line with every needle, nothing written.
fn fails(d: &Path, args: &[&str], needles: &[&str]) {
    let mut all = args.to_vec();
    all.extend_from_slice(&["--out", "out"]);
    let o = squeal!(&all, d);
    let err = text(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.lines().count(), 1, "{args:?}: one line: {err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: `{n}` in {err}");
    }
    assert!(!d.join("out").exists(), "{args:?}: no output directory");
}

#[test]
fn bad_continuation_input_is_one_line_and_leaves_nothing() {
    let d = scratch("continue-bad");
    fails(
        &d,
        &["continue", "--param", "P_net=100:3000:5"],
        &["--param `P_net=100:3000:5`", "NAME=START:STOP"],
    );
    fails(
        &d,
        &["continue", "--param", "P_net=100:100"],
        &["must differ"],
    );
    fails(
        &d,
        &["continue", "--param", "P_nett=100:300"],
        &["P_nett", "P_net"],
    );
    fails(
        &d,
        &["continue", "--param", "contact_mode=0:1"],
        &["contact_mode", "discrete selector"],
    );
    fails(&d, &["continue", "--param", "P_net=-10:300"], &["P_net"]);
    fails(
        &d,
        &["continue", "--output", "F_rodd"],
        &["--output", "F_rodd", "F_rod"],
    );
    fails(&d, &["continue", "--max-points", "0"], &["--max-points"]);
    fails(
        &d,
        &["boundary", "--x", "P_net=100:300", "--y", "P_net=1:2"],
        &["--x", "--y", "same parameter"],
    );
    fails(
        &d,
        &["boundary", "--map-from", "nowhere"],
        &["--map-from `nowhere`"],
    );
    // a map over other parameters
    std::fs::create_dir(d.join("m")).unwrap();
    std::fs::write(d.join("m/map.csv"), "K3,mu_brk,max_real\n1,2,3\n").unwrap();
    fails(
        &d,
        &["boundary", "--map-from", "m"],
        &[
            "--map-from `m`",
            "over K3 × mu_brk, not over P_net × mu_brk",
        ],
    );
    std::fs::remove_dir_all(&d).unwrap();
}
