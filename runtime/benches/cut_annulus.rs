//! Contact-patch integrals of the default cubic stress F̂n = K0 + K1 x + K2 x² + K3 x³ (Eq. 3):
//! the full-contact closed forms (corrected Eqs. 11–13, as the generated code evaluates them, with
//! the parameter-only constants precomputed) against the compression-only form (the cut-annulus
//! moment table of `cut_annulus`, assembled with the y-expansion of the stress), per evaluation of
//! (F_n, M_b, T), over a batch of 64 states, in f64 (time integration) and Dual64 (Jacobians).
//!
//! Run: `cargo bench -p squeal-runtime --bench cut_annulus -- --warm-up-time 1 --measurement-time 3`

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use squeal_runtime::cut_annulus::{Annulus, ContactState};
use squeal_runtime::num_dual::{Dual64, DualNum};
use std::f64::consts::PI;

const K: [f64; 4] = [1.0, 900.0, 1200.0, 9.0e5];

/// The parameter-only constants of the full-contact forms.
struct Full {
    c: [f64; 12],
}

impl Full {
    fn new(ann: &Annulus) -> Full {
        let ak = |n: i32| PI * (ann.r_out.powi(n) - ann.r_in.powi(n));
        let (a2, a3, a4, a5, a6) = (ak(2), ak(3), ak(4), ak(5), ak(6));
        let [k0, k1, k2, k3] = K;
        Full {
            c: [
                k0 * a2,
                k1 * a2,
                k2 * a2,
                k3 * a2,
                0.25 * a4 * k2,
                0.75 * a4 * k3,
                -0.25 * a4 * k1,
                -0.5 * a4 * k2,
                -0.75 * a4 * k3,
                -0.125 * a6 * k3,
                2.0 / 3.0 * a3,
                0.2 * a5,
            ],
        }
    }
    /// Corrected Eqs. 11–13: F_n, M_b, T/μ.
    #[inline]
    fn eval<D: DualNum<Primitive = f64> + Copy>(&self, a: D, b: D) -> [D; 3] {
        let c = &self.c;
        let [k0, k1, k2, k3] = K;
        let (a2, b2) = (a * a, b * b);
        let f = a * c[1] + a2 * c[2] + a2 * a * c[3] + b2 * c[4] + b2 * a * c[5] + c[0];
        let m = b * c[6] + a * b * c[7] + a2 * b * c[8] + b2 * b * c[9];
        let t = (a * k1 + a2 * k2 + a2 * a * k3 + k0) * c[10] + b2 * (a * (3.0 * k3) + k2) * c[11];
        [f, m, t]
    }
}

/// Compression-only: F_n = Σ p_k Y_k, M_b = Σ p_k Y_{k+1}, T/μ = Σ p_k Z_k.
#[inline]
fn partial<D: DualNum<Primitive = f64> + Copy>(ann: &Annulus, full: &Full, a: D, b: D) -> [D; 3] {
    match ann.state(a.re(), b.re()) {
        ContactState::Full => full.eval(a, b),
        ContactState::Separated => [D::from(0.0); 3],
        ContactState::Partial => {
            let (y, z) = ann.partial_moments::<D, 5>(a, b);
            let [k0, k1, k2, k3] = K;
            let a2 = a * a;
            let p = [
                a * k1 + a2 * k2 + a2 * a * k3 + k0,
                -b * (a * (2.0 * k2) + a2 * (3.0 * k3) + k1),
                b * b * (a * (3.0 * k3) + k2),
                -(b * b * b) * k3,
            ];
            let zero = D::from(0.0);
            let (mut f, mut m, mut t) = (zero, zero, zero);
            for k in 0..4 {
                f += p[k] * y[k];
                m += p[k] * y[k + 1];
                t += p[k] * z[k];
            }
            [f, m, t]
        }
    }
}

fn bench(c: &mut Criterion) {
    let ann = Annulus::new(5.5, 9.5);
    let full = Full::new(&ann);
    let b = 2e-4;
    // 64 chord positions η = a/(|b| R_o) across partial contact (both disks cut and the outer
    // only, either sign of b), and 64 in full contact
    let states = |lo: f64, hi: f64| -> Vec<(f64, f64)> {
        (0..64)
            .map(|i| {
                let eta = lo + (hi - lo) * (i as f64 + 0.5) / 64.0;
                let bb = if i % 2 == 0 { b } else { -b };
                (eta * b * ann.r_out, bb)
            })
            .collect()
    };
    let part = states(-0.98, 0.98);
    let fullst = states(1.02, 3.0);
    assert!(part
        .iter()
        .all(|&(a, b)| ann.state(a, b) == ContactState::Partial));
    assert!(fullst
        .iter()
        .all(|&(a, b)| ann.state(a, b) == ContactState::Full));
    let mut g = c.benchmark_group("contact_patch_64_states");
    g.bench_function("full_closed_form_f64", |bch| {
        bch.iter(|| {
            let mut s = 0.0;
            for &(a, b) in black_box(&fullst) {
                let f = full.eval(a, b);
                s += f[0] + f[1] + f[2];
            }
            s
        })
    });
    g.bench_function("compression_only_in_full_contact_f64", |bch| {
        bch.iter(|| {
            let mut s = 0.0;
            for &(a, b) in black_box(&fullst) {
                let f = partial(&ann, &full, a, b);
                s += f[0] + f[1] + f[2];
            }
            s
        })
    });
    g.bench_function("compression_only_partial_f64", |bch| {
        bch.iter(|| {
            let mut s = 0.0;
            for &(a, b) in black_box(&part) {
                let f = partial(&ann, &full, a, b);
                s += f[0] + f[1] + f[2];
            }
            s
        })
    });
    g.bench_function("full_closed_form_dual64", |bch| {
        bch.iter(|| {
            let mut s = 0.0;
            for &(a, b) in black_box(&fullst) {
                let f = full.eval(Dual64::new(a, 1.0), Dual64::new(b, 0.5));
                s += f[0].eps + f[1].eps + f[2].eps;
            }
            s
        })
    });
    g.bench_function("compression_only_partial_dual64", |bch| {
        bch.iter(|| {
            let mut s = 0.0;
            for &(a, b) in black_box(&part) {
                let f = partial(&ann, &full, Dual64::new(a, 1.0), Dual64::new(b, 0.5));
                s += f[0].eps + f[1].eps + f[2].eps;
            }
            s
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
