//! Unrolled (what `model!` generates for families) against looped force code, on the same
//! equations: an 11-element heat stack (x[i], φ[i]) with 10 cubic contact interfaces, axial
//! and yaw springs, and an 11-node beam (y[i], s[i]) coupled to the stack — 44 DOFs and one
//! first-order state. `looped::forces` is a hand-written version of the generated force code
//! with `for` loops over the elements and the contact integrals of the cubic (paper Eqs. 11–13)
//! evaluated once per interface inside a loop; the bench first checks that both give the same
//! forces (to 1e-12 relative) at a random state.
//!
//! Measured: one force evaluation in f64 (the RK4 right-hand side) and in `Dual64` (one
//! directional pass of the exact Jacobian), and the whole 89 × 89 Jacobian through
//! `Workspace::jacobian` (generated code only).
//!
//! Run: `cargo bench -p squeal-model-dsl --bench families -- --warm-up-time 1 --measurement-time 3`
//!
//! Measured (one run each, 2-core machine shared with other jobs; medians):
//!
//! | elements (DOFs) | f64 unrolled | f64 looped | dual unrolled | dual looped | Jacobian |
//! |-----------------|--------------|------------|---------------|-------------|----------|
//! | 11 (44)         | 261 ns       | 659 ns     | 661 ns        | 760 ns      | 55 µs    |
//! | 41 (164)        | 1.09 µs      | 1.94 µs    | 2.95 µs       | 2.33 µs     | 1.32 ms  |
//! | 11 (44), rerun on main 562c779 | 103 ns | 211 ns | 188 ns  | 262 ns      | 23.8 µs  |
//!
//! (N = 41: `const N` of both versions set to 41.) Expansion size grows linearly, ≈ 20 KB per
//! element (218 KB at N = 11, 1.6 MB at N = 81); release build of a crate instantiating the
//! f64 and dual force code: 3.3 s at N = 11, 12.6 s at N = 41, 36 s at N = 81. So the
//! generated code stays unrolled: at the stack sizes of a real brake (≤ 11 elements) it is
//! 2.0–2.5× (f64) and 1.15–1.4× (dual) faster than loops; loops would pay on the Jacobian path only
//! from a few tens of elements per family, which no model here has.

use criterion::{black_box, criterion_group, criterion_main, Criterion};
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::num_dual::{Dual64, DualNum};
use squeal_runtime::{Model, Regime};

squeal_model_dsl::model! {
    /// Eleven-element heat stack on a beam (benchmark model).
    pub model Stack {
        name = "stack";
        const N = 11;
        params {
            K0: "psi" = 1.0, K1: "psi/in" = 900.0, K2: "psi/in^2" = 1200.0, K3: "psi/in^3" = 9.0e5,
            mu: "-" = 0.4, R_i: "in" = 5.5 (positive), R_o: "in" = 9.5 (positive),
            m_el: "lb*s^2/in" = 0.2 (positive), I_el: "lb*in*s^2" = 8.5 (positive),
            K_ax[i in 1..=N]: "lb/in" = 1.0e5, K_yaw: "lb*in/rad" = 1.0e6,
            EI: "lb*in^2" = 1.0e9, L: "in" = 4.0 (positive),
            m_t: "lb*s^2/in" = 0.5 (positive), I_t: "lb*in*s^2" = 2.0 (positive),
            c: "lb*s/in" = 10.0, w_eps: "rad/s" = 0.001 (positive), F_hyd: "lb" = 6000.0,
            c_r: "lb*in*s/rad" = 10.0, I_w: "lb*in*s^2" = 100.0 (positive),
        }
        dofs {
            x[i in 1..=N]: translation, init = 0.001 * i,
            phi[i in 1..=N]: rotation,
            y[i in 1..=N]: translation,
            s[i in 1..=N]: rotation,
        }
        states { omega: "rad/s", init = 40.0 }
        contact face[j in 1..=N - 1] {
            faces = (x[j], phi[j]), (x[j + 1], phi[j + 1]);
            annulus = R_i..R_o;
            stress = K0 + K1 * x + K2 * x^2 + K3 * x^3;
            friction = mu;
            sliding = omega, eps = w_eps;
            normal = F_n;
            moment = M_b;
            torque = T;
        }
        let T_tot: "lb*in" = sum(j in 1..=N - 1, face[j].T);
        eq x[i in 1..=N] {
            mass m_el;
            damper c;
            spring K_ax[i] to y[i];
            force F_hyd if i == 1;
            force face[i - 1].F_n if i > 1;
            force -face[i].F_n if i < N;
        }
        eq phi[i in 1..=N] {
            mass I_el;
            damper c_r;
            spring K_yaw to s[i];
            force face[i - 1].M_b if i > 1;
            force -face[i].M_b if i < N;
        }
        eq y[i in 1..=N] { mass m_t; damper c; }
        eq s[i in 1..=N] { mass I_t; damper c_r; }
        beam ground -- (y[1], s[1]) EI = EI, L = L;
        for k in 1..=N - 1 {
            beam (y[k], s[k]) -- (y[k + 1], s[k + 1]) EI = EI, L = L;
        }
        eq omega { rate -T_tot / I_w; }
    }
}

/// The same equations with loops over the elements.
mod looped {
    use super::*;

    pub const N: usize = 11;
    const N2: usize = 4 * N;

    /// Parameter-only constants, prepared once (as the generated `prepare` does).
    pub struct Prepared {
        a2: f64,
        a3: f64,
        a4: f64,
        a5: f64,
        a6: f64,
        k: [f64; 4],
        mu: f64,
        inv_eps: f64,
        kmat: Vec<(usize, usize, f64)>,
        c: f64,
        f_hyd: f64,
    }

    pub fn prepare(p: &<Stack as Model>::Params) -> Prepared {
        let area = |k: i32| std::f64::consts::PI * (p.R_o.powi(k) - p.R_i.powi(k));
        let mut kk = vec![0.0; N2 * N2];
        <Stack as Model>::stiffness_matrix(p, &mut kk);
        let kmat = (0..N2 * N2)
            .filter(|&ij| kk[ij] != 0.0)
            .map(|ij| (ij / N2, ij % N2, kk[ij]))
            .collect();
        Prepared {
            a2: area(2),
            a3: area(3),
            a4: area(4),
            a5: area(5),
            a6: area(6),
            k: [p.K0, p.K1, p.K2, p.K3],
            mu: p.mu,
            inv_eps: 1.0 / p.w_eps,
            kmat,
            c: p.c,
            f_hyd: p.F_hyd,
        }
    }

    /// `force` (44) and `rate` (1) as the generated `forces` computes them.
    pub fn forces<D: DualNum<Primitive = f64> + Copy>(
        c: &Prepared,
        state: &[D],
        force: &mut [D],
        rate: &mut [D],
    ) {
        let (q, v) = (&state[..N2], &state[N2..2 * N2]);
        let omega = state[2 * N2];
        for (i, f) in force.iter_mut().enumerate() {
            *f = -v[i] * c.c;
        }
        for &(i, j, k) in &c.kmat {
            force[i] -= q[j] * k;
        }
        force[0] += D::from(c.f_hyd);
        let [k0, k1, k2, k3] = c.k;
        let sgn = squeal_runtime::elementary::tanh_d::<D>(omega * c.inv_eps);
        let mut t_tot = D::from(0.0);
        for j in 0..N - 1 {
            let a = q[j] - q[j + 1];
            let b = q[N + j] - q[N + j + 1];
            let (a2, b2) = (a * a, b * b);
            let fn_ = D::from(k0 * c.a2)
                + a * (k1 * c.a2)
                + a2 * (k2 * c.a2)
                + b2 * (k2 * c.a4 / 4.0)
                + a2 * a * (k3 * c.a2)
                + a * b2 * (3.0 * k3 * c.a4 / 4.0);
            let mb = -(b * (k1 * c.a4 / 4.0)
                + a * b * (k2 * c.a4 / 2.0)
                + a2 * b * (3.0 * k3 * c.a4 / 4.0)
                + b2 * b * (k3 * c.a6 / 8.0));
            let tq = D::from(k0 * 2.0 * c.a3 / 3.0)
                + a * (k1 * 2.0 * c.a3 / 3.0)
                + a2 * (k2 * 2.0 * c.a3 / 3.0)
                + b2 * (k2 * c.a5 / 5.0)
                + a2 * a * (k3 * 2.0 * c.a3 / 3.0)
                + a * b2 * (3.0 * k3 * c.a5 / 5.0);
            force[j] -= fn_;
            force[j + 1] += fn_;
            force[N + j] -= mb;
            force[N + j + 1] += mb;
            t_tot += sgn * tq * c.mu;
        }
        rate[0] = -t_tot * (1.0 / 100.0);
    }
}

/// A deterministic state near the operating region (the test kit's PRNG, fixed seed).
fn state() -> Vec<f64> {
    let mut rng = squeal_testkit::Rng(7);
    let mut next = || rng.uniform() - 0.5;
    let n = Stack::N_STATE;
    let mut s = vec![0.0; n];
    for (i, v) in s.iter_mut().enumerate() {
        *v = if i < Stack::N2 {
            1e-3 * next()
        } else {
            1e-2 * next()
        };
    }
    s[n - 1] = 40.0 + next();
    s
}

fn bench(c: &mut Criterion) {
    let p = <Stack as Model>::Params::default();
    let s = state();
    let pc = Stack::prepare(&p);
    let lc = looped::prepare(&p);
    let (n2, n1) = (Stack::N2, Stack::N1);
    // the comparison is fair only if both compute the same forces
    let (mut f1, mut r1) = (vec![0.0; n2], vec![0.0; n1]);
    let (mut f2, mut r2) = (vec![0.0; n2], vec![0.0; n1]);
    Stack::forces_prepared(&p, &pc, Regime::Nonlinear, &s, &mut f1, &mut r1);
    looped::forces(&lc, &s, &mut f2, &mut r2);
    for (a, b) in f1.iter().chain(&r1).zip(f2.iter().chain(&r2)) {
        assert!(
            (a - b).abs() <= 1e-12 * a.abs().max(1.0),
            "generated {a} vs looped {b}"
        );
    }
    let mut g = c.benchmark_group("stack_44_dofs");
    g.bench_function("forces_f64_unrolled", |b| {
        b.iter(|| {
            Stack::forces_prepared(&p, &pc, Regime::Nonlinear, black_box(&s), &mut f1, &mut r1);
            black_box(f1[0])
        })
    });
    g.bench_function("forces_f64_looped", |b| {
        b.iter(|| {
            looped::forces(&lc, black_box(&s), &mut f2, &mut r2);
            black_box(f2[0])
        })
    });
    let sd: Vec<Dual64> = s
        .iter()
        .enumerate()
        .map(|(i, &x)| Dual64::new(x, if i == 3 { 1.0 } else { 0.0 }))
        .collect();
    let (mut fd, mut rd) = (vec![Dual64::from(0.0); n2], vec![Dual64::from(0.0); n1]);
    g.bench_function("forces_dual_unrolled", |b| {
        b.iter(|| {
            Stack::forces_prepared(&p, &pc, Regime::Nonlinear, black_box(&sd), &mut fd, &mut rd);
            black_box(fd[0])
        })
    });
    g.bench_function("forces_dual_looped", |b| {
        b.iter(|| {
            looped::forces(&lc, black_box(&sd), &mut fd, &mut rd);
            black_box(fd[0])
        })
    });
    let mut ws = Workspace::<Stack>::new(p.clone()).unwrap();
    let mut jac = vec![0.0; Stack::N_STATE * Stack::N_STATE];
    g.bench_function("jacobian_unrolled", |b| {
        b.iter(|| {
            ws.jacobian(Regime::Nonlinear, black_box(&s), &mut jac)
                .unwrap();
            black_box(jac[0])
        })
    });
    g.finish();
}

criterion_group!(benches, bench);
criterion_main!(benches);
