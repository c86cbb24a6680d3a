//! End-to-end: `squeal map --model wheel_pair` marks the mode family of the most unstable mode
//! (map.csv column `family`), `squeal modes --model wheel_pair` shows both families with their
//! centre-lug loads, and `--set` of a per-instance parameter sets both brakes.

use squeal_testkit::cli::scratch;
use squeal_testkit::squeal;

#[test]
fn map_marks_the_family_of_the_most_unstable_mode() {
    let d = scratch("map");
    // Low pressure, high friction: the out-of-phase ~166 Hz mode is the most unstable one
    // (tests/wheel_pair.rs); high pressure, stable.
    let o = squeal!(
        &[
            "map",
            "--model",
            "wheel_pair",
            "--x",
            "P_net=100:1000:2",
            "--y",
            "mu_brk=0.6:0.7:2",
            "--out",
            "out",
        ],
        &d,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(d.join("out/map.csv")).unwrap();
    let mut lines = csv.lines().filter(|l| !l.starts_with('#'));
    let header: Vec<&str> = lines.next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let (ip, iu, ifam) = (col("P_net"), col("unstable"), col("family"));
    let rows: Vec<Vec<String>> = lines
        .map(|l| l.split(',').map(str::to_string).collect())
        .collect();
    assert_eq!(rows.len(), 4);
    for r in &rows {
        let p: f64 = r[ip].parse().unwrap();
        if p == 100.0 {
            assert_eq!(r[iu], "1", "{r:?}");
            assert_eq!(r[ifam], "out-of-phase", "{r:?}");
        } else {
            assert_eq!(r[iu], "0", "{r:?}");
            assert_eq!(r[ifam], "", "stable points carry no family: {r:?}");
        }
    }
}

#[test]
fn modes_show_both_families_with_lug_loads() {
    let d = scratch("modes");
    let o = squeal!(
        &[
            "modes",
            "--model",
            "wheel_pair",
            "--json",
            "--set",
            "d_e=8.0",
            "--out",
            "out",
        ],
        &d,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let modes = v["operating_points"][0]["modes"].as_array().unwrap();
    let mut seen = (false, false);
    for m in modes {
        let f = &m["family"];
        let ratio = f["lug_ratio"].as_f64().unwrap();
        match f["family"].as_str().unwrap() {
            "in-phase" => {
                seen.0 = true;
                assert!(ratio > 0.9, "in-phase rod loads add on the lug: {m}");
            }
            "out-of-phase" => {
                seen.1 = true;
                assert!(
                    ratio < 1e-2,
                    "out-of-phase rod loads cancel on the lug: {m}"
                );
            }
            other => panic!("identical brakes give no {other} modes: {m}"),
        }
    }
    assert!(seen.0 && seen.1, "both families present");
}

#[test]
fn per_instance_parameter_set_reaches_both_brakes() {
    let d = scratch("set");
    let o = squeal!(
        &["point", "--model", "wheel_pair", "--json", "--set", "d_e=0"],
        &d,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let v: serde_json::Value = serde_json::from_slice(&o.stdout).unwrap();
    let params = &v["parameters"];
    assert_eq!(params["fore.d_e"].as_f64(), Some(0.0), "{params}");
    assert_eq!(params["aft.d_e"].as_f64(), Some(0.0), "{params}");
}
