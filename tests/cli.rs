//! End-to-end tests of the `squeal` binary: output contracts of `point --json` and `map`, the
//! no-argument default map, and bad input (one-line error naming the parameter / file / line,
//! non-zero exit, no output files left behind).

use squeal_testkit::cli::{data_lines, scratch};
use squeal_testkit::squeal;
use std::path::Path;

#[test]
fn point_json_has_the_contract_keys() {
    let d = scratch("point");
    let o = squeal!(
        &[
            "point",
            "--json",
            "--set",
            "P_net=300",
            "--set",
            "mu_brk=0.5",
        ],
        &d,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let j: serde_json::Value = serde_json::from_slice(&o.stdout).expect("stdout is JSON");
    assert_eq!(j["model"], "single_wheel");
    assert_eq!(j["parameters"]["P_net"], 300.0);
    let ops = j["operating_points"].as_array().unwrap();
    assert_eq!(ops.len(), 1);
    let op = &ops[0];
    assert!(op["state"]["omega_w"].as_f64().unwrap() > 0.0);
    assert!(op["state"]["x_s"].is_f64());
    assert!(op["residual"].as_f64().unwrap() <= 1e-9);
    assert_eq!(op["primary"], true);
    assert_eq!(op["compressive"], true);
    let eigs = op["eigenvalues"].as_array().unwrap();
    assert_eq!(
        eigs.len(),
        9,
        "8 oscillatory pairs shown once + 1 real eigenvalue"
    );
    for e in eigs {
        for k in ["re", "im", "freq_hz", "damping_ratio"] {
            assert!(e[k].is_f64(), "{k} in {e}");
        }
    }
    assert_eq!(
        op["stable"], false,
        "P_net 300 psi, mu_brk 0.5 is in the unstable region"
    );
    let f = eigs[0]["freq_hz"].as_f64().unwrap();
    assert!((140.0..=250.0).contains(&f), "least stable mode at {f} Hz");
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn map_writes_the_contract_columns() {
    let d = scratch("map");
    let o = squeal!(
        &[
            "map",
            "--x",
            "P_net=100:3000:5",
            "--y",
            "mu_brk=0.1:0.7:4",
            "--out",
            "fig4",
            "-q",
        ],
        &d,
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let csv = std::fs::read_to_string(d.join("fig4/map.csv")).unwrap();
    assert!(
        csv.starts_with("P_net,mu_brk,"),
        "plain CSV, header first: {csv}"
    );
    let rows = data_lines(&csv);
    let header: Vec<&str> = rows[0].split(',').collect();
    for c in [
        "P_net",
        "mu_brk",
        "max_real",
        "freq_hz",
        "n_operating_points",
        "max_residual",
    ] {
        assert!(header.contains(&c), "column {c} in {header:?}");
    }
    assert_eq!(rows.len(), 1 + 20);
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let first: Vec<&str> = rows[1].split(',').collect();
    assert_eq!((first[col("P_net")], first[col("mu_brk")]), ("100", "0.1"));
    assert_eq!(first[col("n_operating_points")], "1");
    // (100 psi, 0.7) is in the unstable corner of Fig. 4, (3000 psi, 0.7) is stable.
    let tl: Vec<&str> = rows[1 + 15].split(',').collect();
    let tr: Vec<&str> = rows[20].split(',').collect();
    assert!(tl[col("max_real")].parse::<f64>().unwrap() > 0.0);
    assert!(tr[col("max_real")].parse::<f64>().unwrap() < 0.0);
    for f in ["map.json", "map.png", "map.svg"] {
        assert!(d.join("fig4").join(f).is_file(), "{f}");
    }
    std::fs::remove_dir_all(&d).unwrap();
}

#[test]
fn no_arguments_runs_the_default_map() {
    let d = scratch("default");
    let o = squeal!(&[], &d);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    assert!(out.contains("squeal-out/map"), "{out}");
    for f in ["map.csv", "map.png", "map.svg", "map.json"] {
        assert!(d.join("squeal-out/map").join(f).is_file(), "{f}");
    }
    let csv = std::fs::read_to_string(d.join("squeal-out/map/map.csv")).unwrap();
    assert_eq!(data_lines(&csv).len(), 1 + 59 * 49);
    std::fs::remove_dir_all(&d).unwrap();
}

/// Run a failing map; check exit code, a single `error:` line with every `needle`, and that
/// nothing was written.
fn fails(d: &Path, args: &[&str], needles: &[&str]) {
    let mut all: Vec<&str> = vec!["map"];
    for (flag, default) in [("--x", "P_net=100:3000:3"), ("--y", "mu_brk=0.1:0.7:3")] {
        if !args.contains(&flag) {
            all.extend_from_slice(&[flag, default]);
        }
    }
    all.extend_from_slice(args);
    all.extend_from_slice(&["--out", "out"]);
    let o = squeal!(&all, d);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{args:?}: {err}");
    assert_eq!(err.lines().count(), 1, "{args:?}: one line: {err}");
    assert!(err.starts_with("error: "), "{err}");
    for n in needles {
        assert!(err.contains(n), "{args:?}: `{n}` in {err}");
    }
    assert!(o.stdout.is_empty());
    assert!(!d.join("out").exists(), "{args:?}: no output directory");
    let left: Vec<_> = std::fs::read_dir(d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().to_string())
        .filter(|n| !n.ends_with(".toml"))
        .collect();
    assert!(left.is_empty(), "{args:?}: left behind {left:?}");
}

#[test]
fn bad_input_is_one_line_nonzero_and_leaves_nothing() {
    let d = scratch("bad");
    std::fs::write(d.join("broken.toml"), "[contact]\nK3 = = 1\n").unwrap();
    std::fs::write(d.join("unknown.toml"), "[contact]\nK1 = 900.0\nK9 = 1.0\n").unwrap();
    fails(&d, &["--params", "broken.toml"], &["broken.toml:2"]);
    fails(&d, &["--params", "unknown.toml"], &["unknown.toml:3", "K9"]);
    fails(&d, &["--params", "missing.toml"], &["missing.toml"]);
    fails(&d, &["--set", "K9=1"], &["K9"]);
    fails(&d, &["--set", "P_net=abc"], &["P_net", "abc"]);
    fails(&d, &["--set", "m_s=0"], &["m_s"]);
    fails(&d, &["--set", "m_s=-0.2"], &["m_s"]);
    fails(&d, &["--set", "I_theta=0"], &["I_theta"]);
    fails(&d, &["--set", "K_rod=0"], &["K_rod"]);
    fails(&d, &["--set", "R_i=10"], &["R_i", "R_o"]);
    fails(&d, &["--set", "R_i=9.5"], &["R_i", "R_o"]);
    fails(&d, &["--set", "P_net=-5"], &["P_net"]);
    fails(&d, &["--x", "P_net=100:3000:0"], &["COUNT", "P_net"]);
    fails(&d, &["--y", "mu_brk=0.1:0.7:0"], &["COUNT", "mu_brk"]);
    fails(&d, &["--x", "P_nett=100:3000:3"], &["P_nett", "P_net"]);
    fails(&d, &["--x", "P_net=-100:3000:3"], &["P_net=-100", "P_net"]);
    // point takes the same checks.
    let o = squeal!(&["point", "--set", "R_i=12"], &d);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("R_i"));
    std::fs::remove_dir_all(&d).unwrap();
}

/// Regression: `--set P_net=0` gave only the generic Newton failure; the model's hint says why.
#[test]
fn zero_brake_pressure_says_why_there_is_no_operating_point() {
    let d = scratch("no-pressure");
    let o = squeal!(&["point", "--set", "P_net=0"], &d);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert_eq!(err.lines().count(), 1, "{err}");
    assert!(err.contains("no brake pressure"), "{err}");
    assert!(!err.contains("the wheel skids"), "{err}");
    // the hint with a constant side reads as an inequality, not as a bound on `0`
    assert!(
        err.contains("(F_hyd <= 0 at every balanced state: F_hyd ≤ 0.0000e0)"),
        "{err}"
    );
}

#[test]
fn skidding_wheel_is_an_analysis_error_with_a_reason() {
    let d = scratch("skid");
    let o = squeal!(
        &[
            "point",
            "--set",
            "W=10000",
            "--set",
            "P_net=3000",
            "--set",
            "mu_brk=0.7",
        ],
        &d,
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert_eq!(err.lines().count(), 1);
    assert!(err.contains("the wheel skids"), "{err}");
    assert!(
        err.contains("(T > F_drag * R_r at every balanced state: T ≥ "),
        "{err}"
    );
    // Regression: the skid message was one line of ~600 characters
    assert!(
        err.chars().count() < 400,
        "{} chars: {err}",
        err.chars().count()
    );
    assert!(
        err.contains(" starts, ") && err.contains(" Newton iterations"),
        "what was tried: {err}"
    );
    std::fs::remove_dir_all(&d).unwrap();
}

/// Regression: `squeal point >&-` exited 0 with its output lost; a closed stdout is an error.
#[test]
fn closed_stdout_is_an_error() {
    let o = std::process::Command::new("sh")
        .args(["-c", "exec \"$0\" point >&-", env!("CARGO_BIN_EXE_squeal")])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.starts_with("error: cannot write to stdout: "), "{e}");
    let o = std::process::Command::new("sh")
        .args([
            "-c",
            "exec \"$0\" point >/dev/full",
            env!("CARGO_BIN_EXE_squeal"),
        ])
        .output()
        .unwrap();
    assert_eq!(o.status.code(), Some(1));
}

/// A `/dev/null` the caller opened read-write (`1<>/dev/null`, Python's
/// `subprocess.run(..., stdout=subprocess.DEVNULL)`) is an open stdout: the run succeeds and
/// writes its files, as with `>/dev/null`.
#[test]
fn stdout_on_a_read_write_dev_null_is_open() {
    let d = scratch("devnull");
    for redirect in ["1<>/dev/null", ">/dev/null"] {
        let out = d.join(format!("m{}", redirect.len()));
        let script = format!(
            "exec \"$0\" map --model negative_damping --x P_net=100:3000:3 --y mu_nd=0:0.001:2 -q --out \"$1\" {redirect}"
        );
        let o = std::process::Command::new("sh")
            .arg("-c")
            .arg(&script)
            .arg(env!("CARGO_BIN_EXE_squeal"))
            .arg(&out)
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{redirect}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        assert!(
            out.join("map.csv").is_file(),
            "{redirect}: no files written"
        );
    }
    // the same through a descriptor opened read-write by the caller itself
    let null = std::fs::OpenOptions::new()
        .read(true)
        .write(true)
        .open("/dev/null")
        .unwrap();
    let o = std::process::Command::new(env!("CARGO_BIN_EXE_squeal"))
        .args(["point", "--model", "negative_damping"])
        .stdout(null)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::remove_dir_all(&d).unwrap();
}

/// Concurrent runs into one `--out`: each either writes the results or refuses at once because
/// another squeal run holds the target — never "`map.svg` was changed since squeal wrote it" or
/// "Directory not empty", never a leftover copy.
#[test]
fn concurrent_runs_into_one_out_succeed_or_refuse_plainly() {
    let d = scratch("concurrent");
    let children: Vec<_> = (0..12)
        .map(|_| {
            std::process::Command::new(env!("CARGO_BIN_EXE_squeal"))
                .args([
                    "map",
                    "--model",
                    "negative_damping",
                    "--x",
                    "P_net=100:3000:4",
                    "--y",
                    "mu_nd=0:0.001:3",
                    "-q",
                    "--out",
                    "m",
                ])
                .current_dir(&d)
                .stdout(std::process::Stdio::null())
                .stderr(std::process::Stdio::piped())
                .spawn()
                .unwrap()
        })
        .collect();
    let mut ok = 0;
    for c in children {
        let o = c.wait_with_output().unwrap();
        let err = String::from_utf8_lossy(&o.stderr);
        if o.status.success() {
            ok += 1;
        } else {
            assert!(
                err.starts_with("error: --out `m`: another squeal run (process ")
                    && err
                        .contains(") is writing it; wait for it to finish or choose another --out"),
                "{err}"
            );
        }
    }
    assert!(ok >= 1);
    let mut left: Vec<String> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    left.sort();
    assert_eq!(left, ["m"], "leftovers beside the output");
    assert!(d.join("m/map.csv").is_file());
    // and a rerun replaces it
    let o = squeal!(
        &["map", "--model", "negative_damping", "-q", "--out", "m"],
        &d
    );
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::remove_dir_all(&d).unwrap();
}

/// `map --out d`, `chmod a-w d`, `map --out d`: the second run refuses before moving anything,
/// so the previous results stay in `d` and no hidden copy is left for a later cleanup. Permissions
/// do not stop root, so as root this test has nothing to check (the refusal itself is tested
/// with a simulated failure in src/output_dir.rs).
#[cfg(unix)]
#[test]
fn a_write_protected_out_is_refused_and_kept() {
    use std::os::unix::fs::PermissionsExt;
    // SAFETY: geteuid has no preconditions.
    if unsafe { libc::geteuid() } == 0 {
        eprintln!("skipped: running as root, whom a write-protected directory does not stop");
        return;
    }
    let d = scratch("protected");
    let args = ["map", "--model", "negative_damping", "-q", "--out", "d"];
    let o = squeal!(&args, &d);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let before = std::fs::read(d.join("d/map.csv")).unwrap();
    std::fs::set_permissions(d.join("d"), std::fs::Permissions::from_mode(0o555)).unwrap();
    let o = squeal!(&args, &d);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(1), "{err}");
    assert!(
        err.contains("squeal may not delete the previous output's files there"),
        "{err}"
    );
    assert_eq!(std::fs::read(d.join("d/map.csv")).unwrap(), before);
    let names: Vec<String> = std::fs::read_dir(&d)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    assert_eq!(names, ["d"], "no hidden copy");
    std::fs::set_permissions(d.join("d"), std::fs::Permissions::from_mode(0o755)).unwrap();
    std::fs::remove_dir_all(&d).unwrap();
}
