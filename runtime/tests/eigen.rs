//! Eigenvalue solver: against nalgebra `try_schur`, known spectra, balancing benefit,
//! eigenvectors, errors.

use nalgebra::{Complex, DMatrix};
use squeal_runtime::balance::balance;
use squeal_runtime::eigen::{eigenvalues, eigenvector, EigenError, EigenWorkspace, C64};
use squeal_testkit::Rng;

/// Greedy matching of two spectra: the largest distance of an eigenvalue of `a` to its nearest
/// unused eigenvalue of `b`.
fn spectrum_distance(a: &[C64], b: &[C64]) -> f64 {
    assert_eq!(a.len(), b.len());
    let mut used = vec![false; b.len()];
    let mut worst = 0.0f64;
    // Match the largest first (they are best determined).
    let mut order: Vec<usize> = (0..a.len()).collect();
    order.sort_by(|&i, &j| a[j].norm().total_cmp(&a[i].norm()));
    for i in order {
        let (mut best, mut bj) = (f64::INFINITY, 0);
        for (j, z) in b.iter().enumerate() {
            if !used[j] {
                let d = (a[i] - z).norm();
                if d < best {
                    best = d;
                    bj = j;
                }
            }
        }
        used[bj] = true;
        worst = worst.max(best);
    }
    worst
}

fn frob(a: &[f64]) -> f64 {
    a.iter().map(|x| x * x).sum::<f64>().sqrt()
}

fn nalgebra_eigs(a: &[f64], n: usize) -> Vec<C64> {
    let m = DMatrix::from_row_slice(n, n, a);
    let s = m
        .try_schur(f64::EPSILON, 100_000)
        .expect("nalgebra converges");
    s.complex_eigenvalues().iter().copied().collect()
}

/// Random matrix of one of three kinds with entries spanning 1e-2 … 1e8.
fn random_matrix(rng: &mut Rng, n: usize, kind: usize) -> Vec<f64> {
    let mut a = vec![0.0; n * n];
    match kind {
        // Entries of random magnitude 10^U(-2, 8), random sign, 30 % zeros.
        0 => {
            for x in a.iter_mut() {
                if rng.uniform() > 0.3 {
                    let s = if rng.uniform() < 0.5 { -1.0 } else { 1.0 };
                    *x = s * 10f64.powf(rng.range(-2.0, 8.0));
                }
            }
        }
        // D R D⁻¹ with D = diag(10^U(-2, 4)): badly scaled similarity of a benign matrix.
        1 => {
            let d: Vec<f64> = (0..n).map(|_| 10f64.powf(rng.range(-2.0, 4.0))).collect();
            for i in 0..n {
                for j in 0..n {
                    a[i * n + j] = d[i] * rng.range(-1.0, 1.0) / d[j];
                }
            }
        }
        // State-matrix structure [[0, I], [−M⁻¹K, −M⁻¹C]] with K 1e2…1e8, m 0.2…300.
        _ => {
            let n2 = n / 2;
            for i in 0..n2 {
                a[i * n + n2 + i] = 1.0;
                let m = 10f64.powf(rng.range(-0.7, 2.5));
                for j in 0..n2 {
                    let k = if i == j {
                        10f64.powf(rng.range(2.0, 8.0))
                    } else if rng.uniform() < 0.4 {
                        rng.range(-0.5, 0.5) * 10f64.powf(rng.range(2.0, 7.0))
                    } else {
                        0.0
                    };
                    let c = if i == j { rng.range(1.0, 500.0) } else { 0.0 };
                    a[(n2 + i) * n + j] = -k / m;
                    a[(n2 + i) * n + n2 + j] = -c / m;
                }
            }
            // An odd leftover row/column acts as a first-order state.
            if n % 2 == 1 {
                for j in 0..n {
                    a[(n - 1) * n + j] = rng.range(-10.0, 10.0);
                    a[j * n + n - 1] += rng.range(-1.0, 1.0);
                }
                a[(n - 1) * n + n - 1] = -rng.range(1.0, 50.0);
            }
        }
    }
    a
}

#[test]
fn matches_nalgebra_on_240_random_mixed_scale_matrices() {
    let mut rng = Rng(20260101);
    let mut ws = EigenWorkspace::new(1);
    let mut worst = 0.0f64;
    let mut max_its_per_n = 0.0f64;
    for case in 0..240 {
        let n = 1 + (rng.next_u64() % 40) as usize;
        let kind = case % 3;
        let a = random_matrix(&mut rng, n, kind);
        let ours: Vec<C64> = ws.eigenvalues(&a, n).expect("converges").to_vec();
        assert_eq!(ours.len(), n);
        max_its_per_n = max_its_per_n.max(ws.iterations() as f64 / n as f64);
        // Reference: nalgebra on the (exactly similar) balanced matrix, since nalgebra does not
        // balance and loses digits on the raw mixed-scale matrix.
        let mut b = a.clone();
        let mut d = vec![0.0; n];
        balance(&mut b, n, &mut d);
        let reference = nalgebra_eigs(&b, n);
        let scale = frob(&b);
        let dist = spectrum_distance(&ours, &reference) / scale;
        worst = worst.max(dist);
        assert!(
            dist < 1e-9,
            "case {case} (kind {kind}, n = {n}): relative spectrum distance {dist:e}"
        );
        // Invariants: trace = Σλ, conjugate pairs adjacent with im > 0 first.
        let trace: f64 = (0..n).map(|i| a[i * n + i]).sum();
        let sum: f64 = ours.iter().map(|z| z.re).sum();
        assert!((trace - sum).abs() <= 1e-9 * scale, "case {case}: trace");
        let mut i = 0;
        while i < n {
            if ours[i].im != 0.0 {
                assert!(
                    ours[i].im > 0.0 && ours[i + 1] == ours[i].conj(),
                    "case {case}: pair"
                );
                i += 2;
            } else {
                i += 1;
            }
        }
    }
    eprintln!("worst relative spectrum distance vs nalgebra: {worst:e}; max QR iterations per eigenvalue {max_its_per_n:.2}");
    assert!(
        max_its_per_n < 10.0,
        "QR iteration count {max_its_per_n} per eigenvalue"
    );
}

#[test]
fn companion_matrices_give_polynomial_roots() {
    // p(x) = Π (x − r_k) with known real and complex roots.
    let cases: Vec<Vec<C64>> = vec![
        vec![C64::new(1.0, 0.0), C64::new(2.0, 0.0), C64::new(3.0, 0.0)],
        vec![
            C64::new(-1.0, 2.0),
            C64::new(-1.0, -2.0),
            C64::new(0.5, 0.0),
            C64::new(4.0, 0.0),
        ],
        vec![
            C64::new(-10.0, 300.0),
            C64::new(-10.0, -300.0),
            C64::new(-2.0, 50.0),
            C64::new(-2.0, -50.0),
            C64::new(-1000.0, 0.0),
            C64::new(7.0, 0.0),
        ],
    ];
    for roots in cases {
        let n = roots.len();
        // coefficients of monic polynomial, c[k] multiplies x^k
        let mut c = vec![C64::new(1.0, 0.0)];
        for r in &roots {
            let mut next = vec![C64::new(0.0, 0.0); c.len() + 1];
            for (k, ck) in c.iter().enumerate() {
                next[k + 1] += ck;
                next[k] -= ck * r;
            }
            c = next;
        }
        // Companion: first row −c_{n-1} … −c_0, subdiagonal ones.
        let mut a = vec![0.0; n * n];
        for j in 0..n {
            assert!(c[n - 1 - j].im.abs() < 1e-6);
            a[j] = -c[n - 1 - j].re;
        }
        for i in 1..n {
            a[i * n + i - 1] = 1.0;
        }
        let ours = eigenvalues(&a, n).unwrap();
        for r in &roots {
            let best = ours
                .iter()
                .map(|z| (z - r).norm())
                .fold(f64::INFINITY, f64::min);
            assert!(best <= 1e-9 * r.norm().max(1.0), "root {r}: error {best:e}");
        }
    }
}

#[test]
fn repeated_and_zero_eigenvalues() {
    // Zero matrix, identity·3, a Jordan-like block, diag with repeated values, nilpotent.
    let n = 5;
    let zero = vec![0.0; n * n];
    let ev = eigenvalues(&zero, n).unwrap();
    assert!(ev.iter().all(|z| z.norm() == 0.0));

    let mut ident = vec![0.0; n * n];
    for i in 0..n {
        ident[i * n + i] = 3.0;
    }
    let ev = eigenvalues(&ident, n).unwrap();
    assert!(ev.iter().all(|z| (z - C64::new(3.0, 0.0)).norm() < 1e-14));

    // diag(2, 2, −1, 0, 0) rotated by a fixed orthogonal similarity (Householder reflector).
    let diag = [2.0, 2.0, -1.0, 0.0, 0.0];
    let v = [1.0, -2.0, 0.5, 3.0, 1.0];
    let vv: f64 = v.iter().map(|x| x * x).sum();
    let mut q = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            q[i * n + j] = f64::from(u8::from(i == j)) - 2.0 * v[i] * v[j] / vv;
        }
    }
    let mut a = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            a[i * n + j] = (0..n).map(|k| q[i * n + k] * diag[k] * q[j * n + k]).sum();
        }
    }
    let mut ev = eigenvalues(&a, n).unwrap();
    ev.sort_by(|a, b| a.re.total_cmp(&b.re));
    let expect = [-1.0, 0.0, 0.0, 2.0, 2.0];
    for (z, e) in ev.iter().zip(expect) {
        assert!((z.re - e).abs() < 1e-12 && z.im.abs() < 1e-12, "{z} vs {e}");
    }

    // 1×1 and 2×2 with a complex pair.
    assert_eq!(eigenvalues(&[-4.5], 1).unwrap(), vec![C64::new(-4.5, 0.0)]);
    let ev = eigenvalues(&[0.0, 1.0, -4.0, 0.0], 2).unwrap();
    assert!((ev[0] - C64::new(0.0, 2.0)).norm() < 1e-14);
    assert!((ev[1] - C64::new(0.0, -2.0)).norm() < 1e-14);
    // Empty matrix.
    assert!(eigenvalues(&[], 0).unwrap().is_empty());
}

#[test]
fn balancing_recovers_eigenvalues_of_a_badly_scaled_similarity() {
    // A = D T D⁻¹ with T upper triangular with known diagonal and D spanning 1e-6 … 1e6:
    // the eigenvalues are exactly T's diagonal.
    let n = 8;
    let mut rng = Rng(77);
    let diag: Vec<f64> = (0..n)
        .map(|i| (i as f64 + 1.0) * if i % 2 == 0 { 1.0 } else { -1.5 })
        .collect();
    let d: Vec<f64> = (0..n)
        .map(|i| 10f64.powf(-6.0 + 12.0 * i as f64 / (n - 1) as f64))
        .collect();
    let mut a = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            let t = if i == j {
                diag[i]
            } else if j > i {
                rng.range(-1.0, 1.0) * 10.0
            } else {
                rng.range(-1.0, 1.0) * 1e-3
            };
            a[i * n + j] = d[i] * t / d[j];
        }
    }
    // Small lower part makes eigenvalues approximately the diagonal; get exact reference from
    // nalgebra on the unscaled T.
    let mut t = vec![0.0; n * n];
    for i in 0..n {
        for j in 0..n {
            t[i * n + j] = a[i * n + j] * d[j] / d[i];
        }
    }
    let reference = nalgebra_eigs(&t, n);
    let mut ws = EigenWorkspace::new(n);
    let balanced = ws.eigenvalues(&a, n).unwrap().to_vec();
    let unbalanced = ws.eigenvalues_unbalanced(&a, n).unwrap().to_vec();
    let eb = spectrum_distance(&balanced, &reference);
    let eu = spectrum_distance(&unbalanced, &reference);
    eprintln!("balanced error {eb:e}, unbalanced error {eu:e}");
    assert!(eb < 1e-10, "balanced error {eb:e}");
    assert!(eu > 100.0 * eb, "balancing should help: {eu:e} vs {eb:e}");
}

#[test]
fn non_finite_input_and_bad_shape_are_errors() {
    let mut a = vec![1.0, 2.0, 3.0, 4.0];
    a[2] = f64::NAN;
    match eigenvalues(&a, 2) {
        Err(EigenError::NonFinite { row: 1, col: 0, .. }) => {}
        other => panic!("expected NonFinite, got {other:?}"),
    }
    a[2] = f64::INFINITY;
    assert!(eigenvalues(&a, 2).is_err());
    assert!(matches!(
        eigenvalues(&[1.0, 2.0, 3.0], 2),
        Err(EigenError::Shape { n: 2, got: 3 })
    ));
    let msg = eigenvalues(&[f64::NAN], 1).unwrap_err().to_string();
    assert!(msg.contains("(0, 0)"), "{msg}");
}

#[test]
fn eigenvectors_by_inverse_iteration_have_small_residuals() {
    let mut rng = Rng(99);
    for case in 0..30 {
        let n = 2 + (rng.next_u64() % 17) as usize;
        let a = random_matrix(&mut rng, n, 2 + (case % 2));
        let ev = eigenvalues(&a, n).unwrap();
        for lambda in ev.iter().take(4) {
            let (v, res) = eigenvector(&a, n, *lambda, 1e-8).expect("vector");
            assert!(res <= 1e-8);
            // Independent check of A v = λ v with nalgebra.
            let am = DMatrix::from_row_slice(n, n, &a).map(|x| Complex::new(x, 0.0));
            let r = &am * &v - &v * *lambda;
            let anorm = (0..n)
                .map(|i| (0..n).map(|j| a[i * n + j].abs()).sum::<f64>())
                .fold(0.0, f64::max);
            assert!(r.iter().all(|c| c.norm() <= 1e-8 * anorm), "case {case}");
            assert!((v.iter().map(|c| c.norm()).fold(0.0, f64::max) - 1.0).abs() < 1e-12);
        }
    }
    // A value that is not an eigenvalue fails the residual check.
    let a = [2.0, 0.0, 0.0, 3.0];
    assert!(matches!(
        eigenvector(&a, 2, C64::new(2.5, 0.0), 1e-8),
        Err(EigenError::VectorResidual { .. })
    ));
}

#[test]
fn cyclic_permutations_need_exceptional_shifts_and_converge() {
    // The cyclic shift has eigenvalues the n-th roots of unity; the standard Francis shift
    // stagnates on it, so this exercises the exceptional shifts.
    for n in [3usize, 4, 6, 9, 17] {
        let mut a = vec![0.0; n * n];
        for i in 0..n {
            a[((i + 1) % n) * n + i] = 1.0;
        }
        let mut ws = EigenWorkspace::new(n);
        let ev = ws.eigenvalues(&a, n).unwrap().to_vec();
        for k in 0..n {
            let root = C64::from_polar(1.0, 2.0 * std::f64::consts::PI * k as f64 / n as f64);
            let best = ev
                .iter()
                .map(|z| (z - root).norm())
                .fold(f64::INFINITY, f64::min);
            assert!(best < 1e-10, "n = {n}, root {root}: {best:e}");
        }
    }
}

/// A row-major matrix stored as `n N` then `row col value` lines (`#` comments) under
/// runtime/tests/data/.
fn data_matrix(file: &str) -> (Vec<f64>, usize) {
    let path = format!("{}/tests/data/{file}", env!("CARGO_MANIFEST_DIR"));
    let text = std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{path}: {e}"));
    let (mut a, mut n) = (Vec::new(), 0);
    for line in text.lines().filter(|l| !l.starts_with('#')) {
        let f: Vec<&str> = line.split_whitespace().collect();
        if f[0] == "n" {
            n = f[1].parse().unwrap();
            a = vec![0.0; n * n];
        } else {
            let (i, j): (usize, usize) = (f[0].parse().unwrap(), f[1].parse().unwrap());
            a[i * n + j] = f[2].parse().unwrap();
        }
    }
    (a, n)
}

/// The state matrix of `multi_stage_pair` at the map point where EISPACK's shift strategy did
/// not converge within 60 iterations on one block: LAPACK `dlahqr`'s converges within 30
/// without the fallback, to the spectrum nalgebra's Schur decomposition gives for the balanced
/// matrix (unbalanced, nalgebra's is off by 4e-3 at −85.7 + 19001i), with the trace preserved.
#[test]
fn close_pairs_of_a_two_brake_state_matrix_converge() {
    let (a, n) = data_matrix("multi_stage_pair_318psi.txt");
    assert_eq!(n, 160);
    let mut ws = EigenWorkspace::new(n)
        .with_max_iterations(30)
        .with_fallback(false);
    let ev = ws.eigenvalues(&a, n).expect("converges").to_vec();
    assert_eq!(ev.len(), n);
    let mut ws = EigenWorkspace::new(n);
    let ev_default = ws.eigenvalues(&a, n).unwrap().to_vec();
    assert!(!ws.fell_back());
    assert_eq!(ev, ev_default, "the bound does not change the result");
    let rho = ev.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let mut b = a.clone();
    balance(&mut b, n, &mut vec![0.0; n]);
    let d = spectrum_distance(&ev, &nalgebra_eigs(&b, n));
    assert!(d <= 1e-12 * rho, "distance to nalgebra {d:e}, ρ = {rho:e}");
    let trace: f64 = (0..n).map(|i| a[i * n + i]).sum();
    let sum: C64 = ev.iter().sum();
    assert!(
        (sum.re - trace).abs() <= 1e-12 * n as f64 * rho && sum.im.abs() <= 1e-12 * rho,
        "Σλ = {sum}, trace {trace:e}"
    );
}

/// Where the Francis iteration stops at its bound, nalgebra's Schur decomposition of the
/// balanced matrix takes over (the unbalanced solve of the same matrix needs more than 60
/// iterations on one block); without the fallback, or when it fails too, the error says what
/// each tried.
#[test]
fn fallback_takes_over_where_francis_qr_stops() {
    let (a, n) = data_matrix("multi_stage_pair_318psi.txt");
    let reference = EigenWorkspace::new(n).eigenvalues(&a, n).unwrap().to_vec();
    let rho = reference.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let mut ws = EigenWorkspace::new(n).with_max_iterations(60);
    let ev = ws.eigenvalues_unbalanced(&a, n).expect("fallback").to_vec();
    assert!(ws.fell_back());
    let d = spectrum_distance(&ev, &reference);
    assert!(d <= 1e-8 * rho, "fallback vs Francis QR: {d:e}");
    // conjugate pairs adjacent, the positive imaginary part first, as from the Francis path
    let mut k = 0;
    while k < n {
        if ev[k].im != 0.0 {
            assert!(
                ev[k].im > 0.0 && ev[k + 1] == ev[k].conj(),
                "{k}: {:?}",
                &ev[k..k + 2]
            );
            k += 2;
        } else {
            k += 1;
        }
    }
    let e = EigenWorkspace::new(n)
        .with_max_iterations(60)
        .with_fallback(false)
        .eigenvalues_unbalanced(&a, n)
        .unwrap_err();
    assert!(
        matches!(
            e,
            EigenError::NoConvergence {
                limit: 60,
                fallback: None,
                ..
            }
        ),
        "{e:?}"
    );
    assert!(!e.to_string().contains("nalgebra"), "{e}");
    let e = EigenWorkspace::new(n)
        .with_max_iterations(1)
        .eigenvalues(&a, n)
        .unwrap_err();
    assert!(
        matches!(
            e,
            EigenError::NoConvergence {
                limit: 1,
                fallback: Some(160),
                ..
            }
        ),
        "{e:?}"
    );
    assert!(
        e.to_string().ends_with(
            "; nalgebra's real Schur decomposition of the balanced matrix did not converge within 160 iterations either"
        ),
        "{e}"
    );
}
