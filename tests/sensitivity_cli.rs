//! End to end: `squeal sensitivity` writes sensitivity.csv (one row per mode and parameter),
//! sensitivity.json (with the stamp) and the levers figure into its output directory, prints
//! the ranked table (or the JSON document with `--json`), and refuses a bad `--modes` with one
//! line naming the flag and leaving nothing behind.

use squeal_testkit::cli::{data_rows, read, scratch, text};
use squeal_testkit::squeal;

#[test]
fn sensitivity_writes_the_table_json_and_figure() {
    let d = scratch("sensitivity");
    let o = squeal!(&["sensitivity", "--modes", "2", "--set", "mu_brk=0.5"], &d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    assert!(
        out.contains("single_wheel: eigenvalue sensitivities"),
        "{out}"
    );
    assert!(out.contains("mode 1:") && out.contains("mode 2:"), "{out}");
    assert!(out.contains("p·dRe λ/dp"), "{out}");
    assert!(out.contains("contact_mode without"), "{out}");
    let dir = d.join("squeal-out/sensitivity");
    for f in [
        "sensitivity.csv",
        "sensitivity.json",
        "sensitivity.png",
        "sensitivity.svg",
    ] {
        assert!(dir.join(f).is_file(), "{f} missing: {out}");
    }
    let rows = data_rows(&read(&dir.join("sensitivity.csv")));
    assert_eq!(
        rows[0],
        [
            "mode",
            "re",
            "im",
            "freq_hz",
            "unstable",
            "rank",
            "parameter",
            "unit",
            "value",
            "d_re",
            "d_freq_hz",
            "p_d_re",
            "p_d_freq_hz",
            "not_differentiated"
        ]
    );
    // single_wheel: 56 parameters, contact_mode without a derivative: 55 levers per mode
    assert_eq!(rows.len(), 1 + 2 * 55);
    assert_eq!(rows[1][0], "1");
    assert_eq!(rows[1][5], "1");
    // ranked by |p dRe/dp| within the mode
    let p_d_re: Vec<f64> = rows[1..56].iter().map(|r| r[11].parse().unwrap()).collect();
    assert!(p_d_re.windows(2).all(|w| w[0].abs() >= w[1].abs()));
    let j: serde_json::Value = serde_json::from_str(&read(&dir.join("sensitivity.json"))).unwrap();
    assert_eq!(j["model"], "single_wheel");
    assert_eq!(j["parameters"]["mu_brk"], 0.5);
    let modes = j["modes"].as_array().unwrap();
    assert_eq!(modes.len(), 2);
    let lever = &modes[0]["levers"][0];
    for k in [
        "name",
        "unit",
        "value",
        "d_re",
        "d_freq_hz",
        "p_d_re",
        "p_d_freq_hz",
    ] {
        assert!(!lever[k].is_null(), "{k} in {lever}");
    }
    assert_eq!(
        lever["p_d_re"].as_f64().unwrap(),
        rows[1][11].parse::<f64>().unwrap()
    );
    assert_eq!(j["not_differentiable"][0], "contact_mode");
    assert_eq!(j["not_differentiable_here"], serde_json::json!([]));
    let shift = &j["operating_point_shift"];
    assert_eq!(shift["unknowns"].as_array().unwrap().len(), 9);
    assert_eq!(shift["parameters"].as_array().unwrap().len(), 55);
    assert!(read(&dir.join("sensitivity.svg")).contains(lever["name"].as_str().unwrap()));

    // --json: the same document on stdout
    let o = squeal!(&["sensitivity", "--json", "--out", "j"], &d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).expect("stdout is JSON");
    assert!(j["modes"][0]["eigen"]["freq_hz"].is_f64());
    assert!(d.join("j/sensitivity.csv").is_file());
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn bad_modes_is_one_line_and_leaves_nothing() {
    let d = scratch("sensitivity-bad");
    for (k, needle) in [
        ("0", "--modes `0`"),
        ("99", "--modes `99`: expected 1 to 9"),
    ] {
        let o = squeal!(&["sensitivity", "--modes", k], &d);
        assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
        let err = text(&o.stderr);
        assert_eq!(err.trim().lines().count(), 1, "{err}");
        assert!(err.contains(needle), "{err}");
    }
    assert!(!d.join("squeal-out/sensitivity").exists());
    std::fs::remove_dir_all(&d).unwrap();
}

/// single_wheel_hydraulic at its defaults (`U_ring = U_inlet = 0`: the describing-function
/// resistances grow as U^0.75, an infinite slope): the two amplitudes are named as without a
/// derivative at these values, every other parameter is a lever.
#[test]
fn a_parameter_with_an_infinite_slope_is_named_not_a_lever() {
    let d = scratch("sensitivity-slope");
    let o = squeal!(
        &[
            "sensitivity",
            "--model",
            "single_wheel_hydraulic",
            "--json",
            "--out",
            "s"
        ],
        &d
    );
    assert!(o.status.success(), "{}", text(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).expect("stdout is JSON");
    assert_eq!(
        j["not_differentiable_here"],
        serde_json::json!(["U_ring", "U_inlet"])
    );
    let levers = j["modes"][0]["levers"].as_array().unwrap();
    assert!(levers
        .iter()
        .all(|l| l["d_re"].is_f64() && l["name"] != "U_ring"));
    let shifts = j["operating_point_shift"]["parameters"].as_array().unwrap();
    assert_eq!(levers.len(), shifts.len());
    let o = squeal!(&["sensitivity", "--model", "single_wheel_hydraulic"], &d);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let out = text(&o.stdout);
    assert!(
        out.contains("U_ring, U_inlet without at these values: infinite slope"),
        "{out}"
    );
    std::fs::remove_dir_all(&d).unwrap();
}
