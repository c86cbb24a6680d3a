//! Cost of the two contact laws (docs/contact.md), through the generated code.
//!
//! * `contact_patch_64_states`: the generated `forces_prepared` of a rotor–stator pair whose
//!   only force is single_wheel's contact patch (the cubic stress of Eq. 3 at its default
//!   coefficients, R_i..R_o = 5.5..9.5 in), per call, averaged over 64 states: the full law in
//!   full contact (the paper's closed forms, Eqs. 11–13), the compression-only law in full
//!   contact (the state test, then the same closed forms) and in partial contact (the cut-annulus
//!   moments), the full law at the partial-contact states; in f64 (time integration) and with
//!   Dual64 states (one directional derivative, as a Jacobian column).
//! * `single_wheel_contact_laws`: single_wheel's `forces_prepared` at a partial-contact state of
//!   the compression-only limit cycle under both laws, and RK4 at the paper's dt = 1e-6 s along
//!   each law's own limit cycle (0.3 s from the default `--mode-amplitude 1e-2` start; criterion
//!   prints steps/s as the throughput).
//!
//! Run: `cargo bench --bench contact -- --warm-up-time 1 --measurement-time 3`

use criterion::{black_box, criterion_group, criterion_main, Criterion, Throughput};
use squeal_analysis::simulate::{linearize, mode_perturbation, primary_operating_point};
use squeal_models::SingleWheel;
use squeal_runtime::cut_annulus::{Annulus, ContactState};
use squeal_runtime::integrate::Rk4Buffers;
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::num_dual::Dual64;
use squeal_runtime::{Model, ParamSet, Regime};

squeal_model_dsl::model! {
    /// A rotor–stator pair carrying single_wheel's contact patch and nothing else.
    pub model Patch {
        name = "patch";
        params {
            /// Inner radius.
            R_i: "in" = 5.5 (positive),
            /// Outer radius.
            R_o: "in" = 9.5 (positive),
            /// Stress at zero compression.
            K0: "psi" = 1.0,
            /// Linear stress coefficient.
            K1: "psi/in" = 900.0,
            /// Quadratic stress coefficient.
            K2: "psi/in^2" = 1200.0,
            /// Cubic stress coefficient.
            K3: "psi/in^3" = 9.0e5,
            /// Friction coefficient.
            mu: "-" = 0.4 (nonneg),
            /// Disc mass.
            m: "lb*s^2/in" = 0.2 (positive),
            /// Disc yaw inertia.
            I: "lb*in*s^2" = 8.0 (positive),
            /// Contact law: 0 full, 1 compression only.
            law: "-" = 0.0,
        }
        check R_i < R_o, "the annulus needs R_i < R_o";
        dofs {
            /// Stator translation.
            x_s: translation,
            /// Stator yaw.
            phi_s: rotation,
            /// Rotor translation.
            x_r: translation,
            /// Rotor yaw.
            phi_r: rotation,
        }
        /// The contact.
        contact stack {
            stator = (x_s, phi_s);
            rotor = (x_r, phi_r);
            annulus = R_i..R_o;
            stress = K0 + K1 * x + K2 * x^2 + K3 * x^3;
            friction = mu;
            normal = F_n;
            moment = M_b;
            torque = T;
            mode = law;
        }
        eq x_s { mass m; force -F_n; }
        eq phi_s { mass I; force M_b; }
        eq x_r { mass m; force F_n; }
        eq phi_r { mass I; force -M_b + T; }
    }
}

/// 64 states of the pair with the chord at η = a/(|b| R_o) evenly in (lo, hi), b of either
/// sign, and non-zero rates.
fn patch_states(lo: f64, hi: f64) -> Vec<[f64; 8]> {
    let (b, r_out) = (2e-4, 9.5);
    (0..64)
        .map(|i| {
            let eta = lo + (hi - lo) * (i as f64 + 0.5) / 64.0;
            let bb = if i % 2 == 0 { b } else { -b };
            let a = eta * b * r_out;
            [a, bb, 0.0, 0.0, 0.3, -0.01, 0.1, 0.02]
        })
        .collect()
}

fn patch_group(c: &mut Criterion) {
    let full_law = <Patch as Model>::Params::default();
    let mut partial_law = full_law.clone();
    *partial_law.get_mut("law").unwrap() = 1.0;
    let ann = Annulus::new(5.5, 9.5);
    let part = patch_states(-0.98, 0.98);
    let full = patch_states(1.02, 3.0);
    for (states, want) in [(&part, ContactState::Partial), (&full, ContactState::Full)] {
        assert!(states
            .iter()
            .all(|s| ann.state(s[0] - s[2], s[1] - s[3]) == want));
    }
    let mut g = c.benchmark_group("contact_patch_64_states");
    type Params = <Patch as Model>::Params;
    let cases: [(&str, &Params, &Vec<[f64; 8]>); 4] = [
        ("full_law_full_contact", &full_law, &full),
        ("partial_law_full_contact", &partial_law, &full),
        ("partial_law_partial_contact", &partial_law, &part),
        ("full_law_partial_state", &full_law, &part),
    ];
    for (name, p, states) in cases {
        let pre = Patch::prepare(p);
        let (mut f, mut r) = ([0.0; 4], [0.0; 0]);
        g.bench_function(format!("{name}_f64"), |bch| {
            bch.iter(|| {
                let mut s = 0.0;
                for st in black_box(states) {
                    Patch::forces_prepared(p, &pre, Regime::Nonlinear, st, &mut f, &mut r);
                    s += f[0] + f[1] + f[3];
                }
                s
            })
        });
        let dstates: Vec<[Dual64; 8]> = states
            .iter()
            .map(|st| std::array::from_fn(|j| Dual64::new(st[j], if j < 2 { 1.0 } else { 0.0 })))
            .collect();
        let (mut df, mut dr): ([Dual64; 4], [Dual64; 0]) = ([Dual64::from(0.0); 4], []);
        g.bench_function(format!("{name}_dual64"), |bch| {
            bch.iter(|| {
                let mut s = 0.0;
                for st in black_box(&dstates) {
                    Patch::forces_prepared(p, &pre, Regime::Nonlinear, st, &mut df, &mut dr);
                    s += df[0].eps + df[1].eps + df[3].eps;
                }
                s
            })
        });
    }
    g.finish();
}

/// The state after `t` s of RK4 (dt = 1e-6 s) from the default mode-amplitude-1e-2 start.
fn limit_cycle_state(p: &<SingleWheel as Model>::Params, t: f64) -> Vec<f64> {
    let op = primary_operating_point::<SingleWheel>(p).unwrap();
    let lin = linearize::<SingleWheel>(p, &op).unwrap();
    let d = mode_perturbation::<SingleWheel>(&lin.a, lin.lambda, 1e-2).unwrap();
    let mut s: Vec<f64> = op.iter().zip(&d).map(|(x, dx)| x + dx).collect();
    let mut ws = Workspace::<SingleWheel>::new(p.clone()).unwrap();
    let mut buf = Rk4Buffers::new(SingleWheel::N_STATE);
    for _ in 0..(t / 1e-6).round() as usize {
        buf.step(&mut ws, Regime::Nonlinear, &mut s, 1e-6);
    }
    assert!(s.iter().all(|x| x.is_finite()), "limit-cycle start blew up");
    s
}

fn single_wheel_group(c: &mut Criterion) {
    let full_law = <SingleWheel as Model>::Params::default();
    let mut partial_law = full_law.clone();
    *partial_law.get_mut("contact_mode").unwrap() = 1.0;
    let lc_full = limit_cycle_state(&full_law, 0.3);
    let lc_partial = limit_cycle_state(&partial_law, 0.3);
    // a partial-contact state of the compression-only limit cycle
    let mut st = lc_partial.clone();
    {
        let mut ws = Workspace::<SingleWheel>::new(partial_law.clone()).unwrap();
        let mut buf = Rk4Buffers::new(SingleWheel::N_STATE);
        // partial: the rim is open (a − R_o|b| < 0) but some of the annulus is compressed
        let partial = |s: &[f64]| {
            SingleWheel::min_contact_compression(&partial_law, s).unwrap() < 0.0
                && SingleWheel::min_peak_contact_compression(&partial_law, s).unwrap() > 0.0
        };
        let mut steps = 0;
        while !partial(&st) {
            buf.step(&mut ws, Regime::Nonlinear, &mut st, 1e-6);
            steps += 1;
            assert!(steps < 100_000, "no partial contact on the limit cycle");
        }
    }
    let mut g = c.benchmark_group("single_wheel_contact_laws");
    let (mut f, mut r) = (vec![0.0; SingleWheel::N2], vec![0.0; SingleWheel::N1]);
    for (name, p) in [("full_law", &full_law), ("partial_law", &partial_law)] {
        let pre = SingleWheel::prepare(p);
        g.bench_function(format!("forces_{name}_partial_state_f64"), |b| {
            b.iter(|| {
                SingleWheel::forces_prepared(
                    p,
                    &pre,
                    Regime::Nonlinear,
                    black_box(&st),
                    &mut f,
                    &mut r,
                );
                black_box(f[0])
            })
        });
    }
    g.throughput(Throughput::Elements(1000));
    for (name, p, s0) in [
        ("full_law", &full_law, &lc_full),
        ("partial_law", &partial_law, &lc_partial),
    ] {
        let mut ws = Workspace::<SingleWheel>::new(p.clone()).unwrap();
        let mut buf = Rk4Buffers::new(SingleWheel::N_STATE);
        let mut s = s0.clone();
        g.bench_function(format!("rk4_limit_cycle_{name}_1000_steps"), |b| {
            b.iter(|| {
                for _ in 0..1000 {
                    buf.step(&mut ws, Regime::Nonlinear, &mut s, black_box(1e-6));
                }
                black_box(s[0])
            })
        });
    }
    g.finish();
}

criterion_group!(benches, patch_group, single_wheel_group);
criterion_main!(benches);
