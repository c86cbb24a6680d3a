//! Monte Carlo squeal propensity (docs/montecarlo.md): the closed-form propensity of the
//! negative-damping model (paper Eqs. 1–2), reproducibility across shards, the moments and
//! correlations of the sampled distributions, the shipped scatter files, the paper's Fig. 2 on the
//! wheel pair (both squeal families in their flight-test bands), and the errors of scatter files
//! (file, line, parameter).

use std::path::PathBuf;

use squeal_analysis::montecarlo::{Design, Sampler};
use squeal_analysis::{MonteCarlo, MonteCarloRequest, Outcome, Silent, Study};
use squeal_models::{MultiStage, NegativeDamping, SingleWheel, WheelPair};

fn params_dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../models/params")
}

fn study_nd() -> Study<NegativeDamping> {
    Study::<NegativeDamping>::defaults().unwrap()
}

/// The mu_nd at which the one-DOF model's eigenvalue crosses: Re λ = (−C_θ + 2 N μ_nd A_p
/// P_net r_eff)/(2 I_θ) (Eqs. 1–2), r_eff = (2/3)(R_o³ − R_i³)/(R_o² − R_i²).
fn critical_mu_nd(s: &Study<NegativeDamping>) -> f64 {
    let v = |n: &str| s.parameter_values().iter().find(|p| p.0 == n).unwrap().1;
    let (ro, ri) = (v("R_o"), v("R_i"));
    let r_eff = 2.0 / 3.0 * (ro.powi(3) - ri.powi(3)) / (ro * ro - ri * ri);
    v("C_theta") / (2.0 * v("N") * v("A_p") * v("P_net") * r_eff)
}

const ND_SCATTER: &str = "model = \"negative_damping\"\n[scatter]\nmu_nd = { distribution = \"uniform\", min = 0.0, max = 0.0015 }\n";

/// mu_nd uniform on [0, 0.0015] across the crossing μ*: the propensity is (0.0015 − μ*)/0.0015
/// (0.5387 at the defaults), which the Wilson interval must hold; every sample's max Re λ is the
/// closed form; and max Re λ is monotone in mu_nd (Spearman 1).
#[test]
fn negative_damping_propensity_is_the_fraction_of_the_interval() {
    let s = study_nd();
    let scatter = s.scatter_from_text(ND_SCATTER, "nd.toml").unwrap();
    let mu_star = critical_mu_nd(&s);
    let exact = (0.0015 - mu_star) / 0.0015;
    for sampler in [Sampler::Random, Sampler::Sobol] {
        let mut req = MonteCarloRequest::new(400, 11);
        req.sampler = sampler;
        let mc = s.montecarlo(&scatter, &req, &Silent).unwrap();
        assert_eq!(mc.counts.samples, 400);
        assert_eq!(
            mc.counts.stable + mc.counts.unstable,
            400,
            "{:?}",
            mc.counts
        );
        let p = mc.propensity.unwrap();
        assert!(p.contains(exact), "{sampler:?}: {exact} outside {p:?}");
        // every row: unstable exactly when mu_nd > μ*, max Re λ the closed form
        let v = |n: &str| s.parameter_values().iter().find(|p| p.0 == n).unwrap().1;
        for r in &mc.rows {
            let mu = r.values[0];
            let re = (-v("C_theta") + v("C_theta") * mu / mu_star) / (2.0 * v("I_theta"));
            assert_eq!(r.outcome == Outcome::Unstable, mu > mu_star, "{r:?}");
            let got = r.max_real.unwrap();
            assert!((got - re).abs() < 1e-6 * re.abs().max(1.0), "{got} vs {re}");
            if r.outcome == Outcome::Unstable {
                let d = r.dominant().unwrap();
                assert!(d.freq_hz > 0.0 && d.family.is_none());
            }
        }
        let d = &mc.drivers[0];
        assert_eq!(d.with_max_real, Some(1.0));
        assert!(d.with_unstable.unwrap() > 0.8);
        // the convergence record: N/8 … N with half-widths shrinking about as 1/√N
        let n: Vec<u64> = mc.convergence.iter().map(|c| c.samples).collect();
        assert_eq!(n, [50, 100, 200, 400]);
        let (h0, h3) = (mc.convergence[0].half_width, mc.convergence[3].half_width);
        assert!(h0 / h3 > 2.0 && h0 / h3 < 4.0, "{h0} {h3}");
        // the histogram holds every unstable mode (one per unstable sample here)
        let total: u64 = mc.histogram.families.iter().flat_map(|f| f.1.iter()).sum();
        assert_eq!(total, mc.counts.unstable);
        assert_eq!(mc.histogram.families[0].0, "all");
    }
}

/// Samples 0..100 are samples 0..50 followed by 50..100, bit for bit, and so are the results of
/// the merged shards.
#[test]
fn shards_reproduce_the_whole_study_bit_for_bit() {
    let s = study_nd();
    let text = "[scatter]\nmu_nd = { distribution = \"normal\", mean = 7e-4, sd = 1e-4 }\nP_net = { distribution = \"lognormal\", cv = 0.1 }\nC_theta = { distribution = \"truncated_normal\", sd = 80.0, min = 600.0 }\n[[correlation]]\nbetween = [\"mu_nd\", \"P_net\"]\nrho = 0.6\n";
    let scatter = s.scatter_from_text(text, "shards.toml").unwrap();
    for sampler in [Sampler::Random, Sampler::Sobol] {
        let req = |start, samples| MonteCarloRequest {
            samples,
            seed: 5,
            sampler,
            start,
        };
        let whole = s.montecarlo(&scatter, &req(0, 100), &Silent).unwrap();
        let a = s.montecarlo(&scatter, &req(0, 50), &Silent).unwrap();
        let b = s.montecarlo(&scatter, &req(50, 50), &Silent).unwrap();
        let bits = |m: &MonteCarlo| -> Vec<Vec<u64>> {
            m.rows
                .iter()
                .map(|r| {
                    r.values
                        .iter()
                        .chain(r.max_real.iter())
                        .map(|v| v.to_bits())
                        .collect()
                })
                .collect()
        };
        let mut joined = bits(&a);
        joined.extend(bits(&b));
        assert_eq!(bits(&whole), joined);
        let merged = MonteCarlo::merge(&[a.clone(), b.clone()]).unwrap();
        assert_eq!(merged, whole);
        assert_eq!(
            serde_json::to_string(&merged).unwrap(),
            serde_json::to_string(&whole).unwrap()
        );
        assert!(MonteCarlo::merge(&[b, a]).is_err(), "out of order");
    }
}

/// Sample moments of each distribution converge to the closed forms within a few standard
/// errors (seeded), and the copula reproduces the requested normal-score correlation.
#[test]
fn sampled_moments_and_correlations_match_the_distributions() {
    let s = study_nd();
    let text = "[scatter]\n\
        mu_nd = { distribution = \"normal\", mean = 7e-4, sd = 1e-4 }\n\
        P_net = { distribution = \"uniform\", min = 500.0, max = 1500.0 }\n\
        K_rod = { distribution = \"lognormal\", median = 2e5, sigma_log = 0.2 }\n\
        C_theta = { distribution = \"truncated_normal\", mean = 850.0, sd = 100.0, min = 800.0, max = 1000.0 }\n\
        I_theta = { distribution = \"lognormal\", cv = 0.3 }\n\
        [[correlation]]\nbetween = [\"mu_nd\", \"K_rod\"]\nrho = 0.7\n";
    let scatter = s.scatter_from_text(text, "moments.toml").unwrap();
    let n = 20_000u64;
    for sampler in [Sampler::Random, Sampler::Sobol] {
        let d = Design::new(&scatter, sampler, 99).unwrap();
        let xs: Vec<Vec<f64>> = (0..n).map(|i| d.values(i)).collect();
        let col = |k: usize| xs.iter().map(|x| x[k]).collect::<Vec<f64>>();
        let mean = |v: &[f64]| v.iter().sum::<f64>() / v.len() as f64;
        let var = |v: &[f64]| {
            let m = mean(v);
            v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (v.len() - 1) as f64
        };
        // (column, exact mean, exact sd)
        let phi = |x: f64| (-0.5 * x * x).exp() / (2.0 * std::f64::consts::PI).sqrt();
        let cdf = squeal_analysis::montecarlo::normal_cdf;
        let (a, b) = (-0.5, 1.5);
        let z = cdf(b) - cdf(a);
        let tn_mean = 850.0 + 100.0 * (phi(a) - phi(b)) / z;
        let tn_var = 1e4 * (1.0 + (a * phi(a) - b * phi(b)) / z - ((phi(a) - phi(b)) / z).powi(2));
        let ln_mean = 2e5 * (0.02f64).exp();
        let ln_var = (0.04f64.exp() - 1.0) * 2e5f64.powi(2) * 0.04f64.exp();
        let cases = [
            (0, 7e-4, 1e-4),
            (1, 1000.0, 1000.0 / 12f64.sqrt()),
            (2, ln_mean, ln_var.sqrt()),
            (3, tn_mean, tn_var.sqrt()),
        ];
        for (k, m, sd) in cases {
            let v = col(k);
            let se = sd / (n as f64).sqrt();
            assert!(
                (mean(&v) - m).abs() < 4.0 * se,
                "{sampler:?} column {k}: mean {} vs {m}",
                mean(&v)
            );
            // the variance's standard error ≈ sd² √(2/(n−1)) (normal-like; 6 of them for margin)
            let vse = sd * sd * (2.0 / (n - 1) as f64).sqrt() * 3.0;
            assert!(
                (var(&v) - sd * sd).abs() < 4.0 * vse,
                "{sampler:?} column {k}: var {} vs {}",
                var(&v),
                sd * sd
            );
        }
        // lognormal from cv: the sample cv is the requested one (I_theta = 15.5 median)
        let v = col(4);
        let cv = var(&v).sqrt() / mean(&v);
        assert!((cv - 0.3).abs() < 0.02, "cv {cv}");
        // the normal scores of mu_nd and ln K_rod correlate at 0.7 (se ≈ (1 − ρ²)/√n)
        let z1: Vec<f64> = col(0).iter().map(|x| (x - 7e-4) / 1e-4).collect();
        let z2: Vec<f64> = col(2).iter().map(|x| (x / 2e5).ln() / 0.2).collect();
        let r = z1.iter().zip(&z2).map(|(a, b)| a * b).sum::<f64>() / n as f64;
        assert!((r - 0.7).abs() < 4.0 * 0.51 / (n as f64).sqrt(), "ρ = {r}");
        // uncorrelated columns stay so
        let z3: Vec<f64> = col(1).iter().map(|x| (x - 1000.0) / 288.675).collect();
        let r13 = z1.iter().zip(&z3).map(|(a, b)| a * b).sum::<f64>() / n as f64;
        assert!(r13.abs() < 4.0 / (n as f64).sqrt(), "ρ13 = {r13}");
    }
}

/// The shipped scatter files parse for their models and run a small study: a propensity, and for
/// the pair, family labels on the unstable modes.
#[test]
fn the_shipped_scatter_files_run() {
    let s = Study::<SingleWheel>::defaults().unwrap();
    let sc = s
        .load_scatter(&params_dir().join("single_wheel_scatter.toml"))
        .unwrap();
    assert_eq!(sc.entries.len(), 7);
    assert!(sc.copula.is_some());
    let mc = s
        .montecarlo(&sc, &MonteCarloRequest::new(16, 1), &Silent)
        .unwrap();
    assert_eq!(mc.counts.samples, 16);
    assert!(mc.propensity.is_some(), "{:?}", mc.counts);
    assert_eq!(mc.drivers.len(), 7);
    let s = Study::<WheelPair>::defaults().unwrap();
    let sc = s
        .load_scatter(&params_dir().join("wheel_pair_scatter.toml"))
        .unwrap();
    assert_eq!(sc.entries.len(), 8);
    let i = sc.entries.iter().position(|e| e.key == "fore.d_e").unwrap();
    assert_eq!(sc.entries[i].targets, ["fore.d_e"]);
    let mut req = MonteCarloRequest::new(8, 2);
    req.sampler = Sampler::Sobol;
    let mc = s.montecarlo(&sc, &req, &Silent).unwrap();
    assert_eq!(mc.counts.samples, 8);
    let fams: Vec<&str> = mc.histogram.families.iter().map(|f| f.0.as_str()).collect();
    assert_eq!(fams, ["in-phase", "out-of-phase", "localized"]);
    for r in mc.rows.iter().filter(|r| r.outcome == Outcome::Unstable) {
        assert!(r.unstable_modes.iter().all(|m| m.family.is_some()), "{r:?}");
    }
}

fn err_nd(text: &str) -> String {
    study_nd()
        .scatter_from_text(text, "sc.toml")
        .unwrap_err()
        .to_string()
}

/// Every error names the file, the line and the parameter.
#[test]
fn scatter_errors_name_file_line_and_parameter() {
    let cases: &[(&str, &str)] = &[
        (
            "[scatter]\nmu_nd = { distribution = \"uniform\", min = 0.0, max = 1.0 }\nC_thta = { distribution = \"normal\", sd = 1.0 }\n",
            "sc.toml:3: parameter `C_thta`: not a parameter of model `negative_damping`; did you mean one of `C_theta`, `I_theta`?",
        ),
        (
            "[scatter]\nmu_nd = { distribution = \"gaussian\", sd = 1.0 }\n",
            "sc.toml:2: parameter `mu_nd`: unknown distribution `gaussian`; the kinds are normal, truncated_normal, uniform, lognormal",
        ),
        (
            "[scatter]\n\nmu_nd = { distribution = \"normal\", sd = -1.0 }\n",
            "sc.toml:3: parameter `mu_nd`: `sd` must be positive, found -1",
        ),
        (
            "[scatter]\nmu_nd = { distribution = \"uniform\", min = 2.0, max = 1.0 }\n",
            "sc.toml:2: parameter `mu_nd`: `min` = 2 must be less than `max` = 1",
        ),
        (
            "[scatter]\nK_rod = { distribution = \"normal\", cv = 0.1 }\n",
            "sc.toml:2: parameter `K_rod`: the parameter is declared positive, but a normal distribution without `min` takes every value: give `min` > 0 (truncated_normal) or use a lognormal; samples are never clamped",
        ),
        (
            "[scatter]\nC_theta = { distribution = \"uniform\", min = -1.0, max = 1.0 }\n",
            "sc.toml:2: parameter `C_theta`: the parameter is declared non-negative, but its values reach down to `min` = -1: give `min` ≥ 0 (truncated_normal) or use a lognormal; samples are never clamped",
        ),
        (
            "[scatter]\nmu_nd = { distribution = \"normal\", sd = 1e-4, sdd = 2 }\n",
            "sc.toml:2: parameter `mu_nd`: unknown key `sdd`; did you mean `sd`? in a distribution (keys: distribution, mean, median, sd, cv, sigma_log, min, max)",
        ),
        (
            "[scatter]\nmu_nd = { distribution = \"normal\", sd = 1e-4 }\nP_net = { distribution = \"lognormal\", cv = 0.1 }\nC_theta = { distribution = \"lognormal\", cv = 0.1 }\n[[correlation]]\nbetween = [\"mu_nd\", \"P_net\"]\nrho = 0.9\n[[correlation]]\nbetween = [\"mu_nd\", \"C_theta\"]\nrho = 0.9\n[[correlation]]\nbetween = [\"P_net\", \"C_theta\"]\nrho = -0.9\n",
            "sc.toml:12: parameter `C_theta`: the correlations among `mu_nd`, `P_net`, `C_theta` do not form a positive-definite matrix",
        ),
        (
            "[scatter]\nmu_nd = { distribution = \"normal\", sd = 1e-4 }\n[[correlation]]\nbetween = [\"mu_nd\", \"P_nt\"]\nrho = 0.5\n",
            "sc.toml:4: parameter `P_nt`: a correlation names a key that `[scatter]` does not have",
        ),
        (
            "model = \"single_wheel\"\n[scatter]\nmu_nd = { distribution = \"normal\", sd = 1e-4 }\n",
            "sc.toml:1: this scatter file is for model `single_wheel`, not `negative_damping`",
        ),
        (
            "[scatter]\nmu_nd = { distribution = \"normal\", mean = 0.0, sd = 1e-4, min = 1.0 }\n",
            "sc.toml:2: parameter `mu_nd`: the bounds [1, inf] keep a probability of",
        ),
        (
            "[scatter]\nmu_nd = { distribution = \"normal\", sd = 1e-4 }\n\"mu_nd\" = 3\n",
            "sc.toml:3: TOML syntax error",
        ),
    ];
    for (text, want) in cases {
        let e = err_nd(text);
        assert!(e.starts_with(want), "got  {e}\nwant {want}");
    }
    // sizes are bounded
    let mut big = String::from("[scatter]\n");
    for k in 0..70 {
        big.push_str(&format!("\"x{k}\" = 1\n"));
    }
    assert!(
        err_nd(&big).contains("not a parameter"),
        "the first key is checked first"
    );
    let e = study_nd()
        .montecarlo(
            &study_nd().scatter_from_text(ND_SCATTER, "nd.toml").unwrap(),
            &MonteCarloRequest::new(squeal_analysis::MAX_SAMPLES + 1, 0),
            &Silent,
        )
        .unwrap_err()
        .to_string();
    assert!(e.contains("outside 1..=262144"), "{e}");
    // a family with differing elements needs an explicit median; an element is its own
    // parameter, scattered by one key only
    let ms = Study::<MultiStage>::defaults().unwrap();
    let e = ms
        .scatter_from_text(
            "[scatter]\nL_tt = { distribution = \"lognormal\", cv = 0.1 }\n",
            "ms.toml",
        )
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("ms.toml:2: parameter `L_tt`: the 4 parameters it sets have different values in the study; give `median`"),
        "{e}"
    );
    let e = ms
        .scatter_from_text(
            "[scatter]\n\"L_tt[2]\" = { distribution = \"lognormal\", cv = 0.1 }\nL_tt = { distribution = \"lognormal\", median = 3.0, cv = 0.1 }\n",
            "ms.toml",
        )
        .unwrap_err()
        .to_string();
    assert!(
        e.starts_with("ms.toml:3: parameter `L_tt`: `L_tt[2]` is scattered twice: by `L_tt[2]` (line 2) and by `L_tt`"),
        "{e}"
    );
    let sc = ms
        .scatter_from_text(
            "[scatter]\nL_tt = { distribution = \"lognormal\", median = 3.0, cv = 0.01 }\n",
            "ms.toml",
        )
        .unwrap();
    assert_eq!(
        sc.entries[0].targets,
        ["L_tt[1]", "L_tt[2]", "L_tt[3]", "L_tt[4]"]
    );
}

/// The paper's Fig. 2 on the wheel pair (docs/montecarlo.md, "The paper's Fig. 2 on the wheel
/// pair"): with the shipped wheel_pair_fig2.toml and its scatter, 256 Sobol' samples give both
/// squeal families of the flight tests in their bands — in-phase at 140–160 Hz, out-of-phase at
/// 180–250 Hz — not overlapping, the out-of-phase family predominant, the in-phase one at
/// the lightest pressures and the friction level the strongest driver.
#[test]
fn wheel_pair_fig2_gives_both_families_in_their_bands() {
    let params = params_dir().join("wheel_pair_fig2.toml");
    let s = Study::<WheelPair>::resolve(Some(params.as_path()), &[]).unwrap();
    let mut req = MonteCarloRequest::new(256, 1);
    req.sampler = Sampler::Sobol;
    let mc = s
        .montecarlo_file(
            &params_dir().join("wheel_pair_fig2_scatter.toml"),
            &req,
            &Silent,
        )
        .unwrap();
    assert_eq!(
        mc.counts.stable + mc.counts.unstable,
        256,
        "{:?}",
        mc.counts
    );
    // every unstable mode's frequency, per family
    let modes = |fam: &str| -> Vec<f64> {
        let mut f: Vec<f64> = mc
            .rows
            .iter()
            .flat_map(|r| r.unstable_modes.iter())
            .filter(|m| m.family == Some(fam))
            .map(|m| m.freq_hz)
            .collect();
        f.sort_by(f64::total_cmp);
        f
    };
    let (inp, outp) = (modes("in-phase"), modes("out-of-phase"));
    assert!(modes("localized").is_empty(), "{:?}", modes("localized"));
    let share = |f: &[f64], lo: f64, hi: f64| {
        f.iter().filter(|&&x| (lo..=hi).contains(&x)).count() as f64 / f.len() as f64
    };
    println!(
        "propensity {:?}: {} in-phase modes at {:.1}-{:.1} Hz, {} out-of-phase at {:.1}-{:.1} Hz",
        mc.propensity,
        inp.len(),
        inp.first().unwrap_or(&f64::NAN),
        inp.last().unwrap_or(&f64::NAN),
        outp.len(),
        outp.first().unwrap_or(&f64::NAN),
        outp.last().unwrap_or(&f64::NAN)
    );
    // both families occur, the out-of-phase one predominant
    assert!(inp.len() >= 10, "in-phase modes: {inp:?}");
    assert!(
        outp.len() >= 4 * inp.len(),
        "{} vs {}",
        outp.len(),
        inp.len()
    );
    // each family in its flight-test band, none far outside, and the families apart
    assert!(share(&inp, 140.0, 160.0) >= 0.85, "in-phase {inp:?}");
    assert!(share(&outp, 180.0, 250.0) >= 0.9, "out-of-phase {outp:?}");
    assert!(
        inp[0] > 130.0 && inp[inp.len() - 1] < 170.0,
        "in-phase {inp:?}"
    );
    assert!(
        outp[0] > 165.0 && outp[outp.len() - 1] < 275.0,
        "out-of-phase {outp:?}"
    );
    assert!(
        inp[inp.len() - 1] < outp[0],
        "the families overlap: {inp:?} {outp:?}"
    );
    // the in-phase family squeals at lighter pressures than the out-of-phase one
    let k = mc.parameters.iter().position(|p| p.key == "P_net").unwrap();
    let median_p = |fam: &str| {
        let mut p: Vec<f64> = mc
            .rows
            .iter()
            .filter(|r| r.dominant().and_then(|m| m.family) == Some(fam))
            .map(|r| r.values[k])
            .collect();
        p.sort_by(f64::total_cmp);
        p[p.len() / 2]
    };
    let (p_in, p_out) = (median_p("in-phase"), median_p("out-of-phase"));
    assert!(p_in < 120.0 && p_out > 2.0 * p_in, "{p_in} {p_out}");
    // the friction level drives squeal more than any manufacturing scatter
    let d = |key: &str| {
        let d = mc.drivers.iter().find(|d| d.key == key).unwrap();
        d.with_max_real.unwrap()
    };
    assert!(d("mu_brk") > 0.3, "{:?}", mc.drivers);
    for key in [
        "K1",
        "K3",
        "C_theta",
        "fore.K_rod",
        "aft.K_rod",
        "fore.d_e",
        "aft.d_e",
    ] {
        assert!(d(key).abs() < d("mu_brk"), "{key}: {:?}", mc.drivers);
    }
}
