//! End-to-end tests of `squeal cycles`: the branch of single_wheel without Coulomb friction
//! from its Hopf point (files, CSV columns, JSON keys, the fold), the start from a time history,
//! and bad input (flags, ranges, a parameter that selects a law, no Hopf point, the Hopf start
//! under regularized Coulomb friction).

use serde_json::Value;
use squeal_testkit::cli::{data_rows, read, scratch, text};
use squeal_testkit::squeal;

const COULOMB_OFF: [&str; 6] = ["--set", "mu_s=0", "--set", "mu_ph=0", "--set", "mu_r=0"];

#[test]
fn hopf_start_writes_the_branch_its_fold_and_the_diagram() {
    let root = scratch("hopf");
    let out = root.join("c");
    let mut args = vec!["cycles", "--param", "mu_brk=0.3:0.4", "--json"];
    args.extend(COULOMB_OFF);
    args.extend(["--out", out.to_str().unwrap()]);
    let o = squeal!(&args);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let j: Value = serde_json::from_slice(&o.stdout).unwrap();
    assert_eq!(j["model"], "single_wheel");
    assert_eq!(j["grid"]["start"], "hopf");
    assert_eq!(j["grid"]["param"]["name"], "mu_brk");
    let kinds: Vec<&str> = j["special_points"]
        .as_array()
        .unwrap()
        .iter()
        .map(|s| s["kind"].as_str().unwrap())
        .collect();
    assert_eq!(kinds, ["hopf", "fold"]);
    for f in ["cycles.csv", "cycles.json", "cycles.png", "cycles.svg"] {
        assert!(out.join(f).is_file(), "{f}");
    }
    let rows = data_rows(&read(&out.join("cycles.csv")));
    assert_eq!(
        rows[0],
        [
            "mu_brk",
            "period",
            "freq_hz",
            "amplitude",
            "max_multiplier",
            "stable",
            "signal_mean",
            "steps_per_period",
            "rim_separation"
        ]
    );
    assert!(rows[1..]
        .iter()
        .all(|r| ["0", "1", ""].contains(&r[5].as_str())));
    let last = rows.last().unwrap();
    assert_eq!((last[0].as_str(), last[5].as_str()), ("0.4", "1"));
    let amplitude: f64 = last[3].parse().unwrap();
    assert!((4900.0..5050.0).contains(&amplitude), "{amplitude}");
    let doc: Value = serde_json::from_str(&read(&out.join("cycles.json"))).unwrap();
    assert_eq!(doc["signal"], "F_rod");
    assert_eq!(doc["signal_unit"], "lb");
    assert!(doc["hopf_point"]["l1"].as_f64().unwrap() > 0.0);
    assert_eq!(doc["operating_points"].as_array().unwrap().len(), 41);
    assert_eq!(
        doc["points"].as_array().unwrap().len(),
        rows.len() - 1,
        "one CSV row per branch point"
    );
    let p0 = &doc["points"][0];
    for k in [
        "multipliers",
        "trivial_multiplier",
        "state",
        "stiffness",
        "condition",
    ] {
        assert!(!p0[k].is_null(), "{k}");
    }
    assert!(
        text(&o.stderr).contains("fold at mu_brk = 0.30"),
        "{}",
        text(&o.stderr)
    );
}

#[test]
fn regularized_friction_refuses_the_hopf_start_and_names_the_simulation_start() {
    let root = scratch("coulomb");
    let o = squeal!(
        &["cycles", "--param", "mu_brk=0.2:0.5", "--out", "c"],
        &root
    );
    assert_eq!(o.status.code(), Some(1), "{}", text(&o.stderr));
    let e = text(&o.stderr);
    assert!(e.contains("--start simulation"), "{e}");
    assert!(!root.join("c").exists(), "no output on failure");
    // the start from a time history: one fold, stable above it, the threshold cycle below
    let o = squeal!(
        &[
            "cycles",
            "--param",
            "mu_brk=0.3:0.42",
            "--start",
            "simulation",
            "--at",
            "0.42",
            "--max-points",
            "40",
            "--out",
            "c",
        ],
        &root
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    let s = text(&o.stdout);
    assert!(
        s.contains("from a time history's limit cycle at mu_brk = 0.42"),
        "{s}"
    );
    assert!(s.contains("fold at mu_brk = 0.38"), "{s}");
}

#[test]
fn bad_input_is_a_one_line_error() {
    let root = scratch("bad");
    let cases: [(&[&str], i32, &str); 7] = [
        (
            &["--param", "mu_brk=0.3:0.4:5"],
            2,
            "expected NAME=START:STOP",
        ),
        (&["--param", "mu_brkk=0.3:0.4"], 2, "did you mean"),
        (&["--param", "contact_mode=0:1"], 2, "selects a law"),
        (
            &["--param", "mu_brk=0.3:0.3"],
            2,
            "START and STOP must differ",
        ),
        (
            &["--start", "simulation"],
            2,
            "--start simulation needs --at",
        ),
        (&["--segments", "0"], 2, "--segments `0`"),
        (&["--param", "mu_brk=0.1:0.3"], 1, "no Hopf point"),
    ];
    for (args, code, needle) in cases {
        let mut a = vec!["cycles"];
        a.extend_from_slice(args);
        a.extend(COULOMB_OFF);
        let o = squeal!(&a, &root);
        let e = text(&o.stderr);
        assert_eq!(o.status.code(), Some(code), "{args:?}: {e}");
        assert!(e.contains(needle), "{args:?}: {e}");
        assert_eq!(e.lines().count(), 1, "{args:?}: {e}");
    }
    let o = squeal!(&["cycles", "--help"]);
    let h = text(&o.stdout);
    assert!(h.contains("Floquet") && h.contains("--start"), "{h}");
}
