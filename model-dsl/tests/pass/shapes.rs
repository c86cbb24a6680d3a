//! Pad-sector, line and point contacts (model-dsl/README.md, "Pads, lines and points"): the
//! generated forces and moments against Gauss–Legendre quadrature of the stress (or force law)
//! over the sector and along the line at random states, the compression-only law of the line
//! and the point, the dual-number Jacobians against finite differences, the prepared and
//! parameter-derivative code against the plain code, and the extremes of the compression.
use squeal_runtime::num_dual::Dual64;
use squeal_runtime::{Model, ParamSet, Regime};
use squeal_testkit::quadrature::gauss_legendre;
use squeal_testkit::{fd, Rng};

squeal_model_dsl::model! {
    /// A pad with pitch and roll on a disc whose face translates and tilts about one axis.
    pub model Pad {
        name = "pad_sector";
        params {
            R_i: "in" = 3.0 (positive),
            R_o: "in" = 5.0 (positive),
            /// Angular extent of the pad.
            th_1: "rad" = 0.3,
            th_2: "rad" = 1.4,
            K0: "psi" = 10.0,
            K1: "lb/in^3" = 2.0e4,
            K2: "lb/in^4" = 3.0e5,
            K3: "lb/in^5" = 1.0e7,
            C1: "psi*s/in" = 4.0,
            C11: "lb*s/in^4" = 2.0e3,
            mu: "-" = 0.4 (nonneg),
            Om: "rad/s" = 50.0,
            w_eps: "rad/s" = 0.5 (positive),
            m: "lb*s^2/in" = 0.01 (positive),
            J: "lb*in*s^2" = 0.02 (positive),
            k: "lb/in" = 1.0e4 (positive),
            k_r: "lb*in/rad" = 1.0e4 (positive),
        }
        dofs {
            z_p: translation,
            a_p: rotation,
            b_p: rotation,
            w: translation,
            g: rotation,
        }
        contact pad {
            faces = (z_p, a_p, b_p), (w, g, ground);
            sector = R_i..R_o, th_1..th_2;
            stress = K0 + K1 * x + K2 * x^2 + K3 * x^3 + C1 * xdot + C11 * x * xdot;
            friction = mu;
            sliding = Om - der(b_p), eps = w_eps;
            normal = F_n;
            moments = (M_1, M_2);
            torque = T;
        }
        eq z_p { mass m; spring k; force -F_n; }
        eq a_p { mass J; spring k_r; force M_1; }
        eq b_p { mass J; spring k_r; force M_2; }
        eq w { mass m; spring k; force F_n; }
        eq g { mass J; spring k_r; force -M_1 + T; }
    }
}

squeal_model_dsl::model! {
    /// A tilting shoe on a rail (line contact) and a follower on a track (point contact),
    /// both compression-only under `contact_mode = 1`, with friction along the track.
    pub model Shoe {
        name = "shoe_line_point";
        params {
            s_1: "in" = -1.5,
            s_2: "in" = 2.0,
            k0: "lb/in" = 5.0,
            k1: "lb/in^2" = 4.0e4,
            k3: "lb/in^4" = 2.0e7,
            c1: "lb*s/in^2" = 3.0,
            N0: "lb" = 2.0,
            k_c: "lb/in" = 3.0e4,
            k_c2: "lb/in^2" = 1.0e6,
            c_c: "lb*s/in" = 5.0,
            mu: "-" = 0.35 (nonneg),
            mu_p: "-" = 0.5 (nonneg),
            V: "in/s" = 10.0,
            v_eps: "in/s" = 0.1 (positive),
            contact_mode: "-" = 0.0,
            m: "lb*s^2/in" = 0.01 (positive),
            J: "lb*in*s^2" = 0.02 (positive),
            k: "lb/in" = 1.0e4 (positive),
            k_r: "lb*in/rad" = 1.0e4 (positive),
        }
        dofs {
            y: translation,
            phi: rotation,
            u: translation,
            z: translation,
            v: translation,
        }
        contact shoe {
            faces = (y, phi), (ground, ground);
            line = s_1..s_2;
            law = k0 + k1 * x + k3 * x^3 + c1 * xdot;
            friction = mu;
            sliding = V - der(u), eps = v_eps;
            normal = N_l;
            moment = M_l;
            friction_force = F_l;
            mode = contact_mode;
            fraction = f_l;
        }
        contact tip {
            point;
            faces = (z), (v);
            law = N0 + k_c * x + k_c2 * x^2 + c_c * xdot;
            friction = mu_p;
            sliding = V - der(u), eps = v_eps;
            normal = N_p;
            friction_force = F_p;
            mode = contact_mode;
            fraction = f_p;
        }
        eq y { mass m; spring k; force -N_l; }
        eq phi { mass J; spring k_r; force M_l; }
        eq u { mass m; spring k; force F_l + F_p; }
        eq z { mass m; spring k; force -N_p; }
        eq v { mass m; spring k; force N_p; }
    }
}

fn output<M: Model>(p: &M::Params, s: &[f64], name: &str) -> f64 {
    let info = M::output_info();
    let i = info
        .iter()
        .position(|o| o.name == name)
        .unwrap_or_else(|| panic!("no output {name}"));
    let mut out = vec![0.0; info.len()];
    M::outputs(p, Regime::Nonlinear, s, &mut out);
    out[i]
}

/// The dual-number Jacobian of the forces (row-major n2 × N_STATE).
fn dual_jacobian<M: Model>(p: &M::Params, s: &[f64]) -> Vec<f64> {
    let (n2, ns) = (M::N2, M::N_STATE);
    let mut jac = vec![0.0; n2 * ns];
    for j in 0..ns {
        let st: Vec<Dual64> = s
            .iter()
            .enumerate()
            .map(|(k, &v)| Dual64::new(v, if k == j { 1.0 } else { 0.0 }))
            .collect();
        let mut f = vec![Dual64::from(0.0); n2];
        M::forces(p, Regime::Nonlinear, &st, &mut f, &mut []);
        for i in 0..n2 {
            jac[i * ns + j] = f[i].eps;
        }
    }
    jac
}

/// Dual numbers against Richardson-extrapolated central differences (testkit::fd); returns the
/// worst error relative to the row's largest entry.
fn check_jacobian<M: Model>(p: &M::Params, s: &[f64], step: f64) -> f64 {
    let (n2, ns) = (M::N2, M::N_STATE);
    let jac = dual_jacobian::<M>(p, s);
    let num = fd::jacobian(
        |x, out| M::forces(p, Regime::Nonlinear, x, out, &mut []),
        s,
        n2,
        |_, _| step,
    );
    let mut worst = 0.0f64;
    for i in 0..n2 {
        let row = (0..ns).fold(0.0f64, |m, j| m.max(jac[i * ns + j].abs()));
        for j in 0..ns {
            let err = (jac[i * ns + j] - num.get(i, j)).abs() / row.max(1e-300);
            worst = worst.max(err);
            assert!(
                err < 1e-6,
                "∂F[{i}]/∂s[{j}] at {s:?}: dual {:e}, fd {:e}",
                jac[i * ns + j],
                num.get(i, j)
            );
        }
    }
    worst
}

/// `forces_prepared` and `forces_params` (parameters as dual values) give the bits of `forces`.
fn check_variants<M: Model>(p: &M::Params, s: &[f64]) {
    let n2 = M::N2;
    let mut f = vec![0.0; n2];
    M::forces(p, Regime::Nonlinear, s, &mut f, &mut []);
    let mut fp = vec![0.0; n2];
    M::forces_prepared(p, &M::prepare(p), Regime::Nonlinear, s, &mut fp, &mut []);
    assert_eq!(f, fp, "forces_prepared differs from forces");
    let pv: Vec<f64> = (0..M::Params::info().len())
        .map(|i| p.get(M::Params::info()[i].name).unwrap())
        .collect();
    let mut fq = vec![0.0; n2];
    M::forces_params(p, &pv, Regime::Nonlinear, s, &mut fq, &mut []);
    for i in 0..n2 {
        assert!(
            (f[i] - fq[i]).abs() <= 1e-12 * f[i].abs().max(1e-9),
            "forces_params[{i}] {} vs forces {}",
            fq[i],
            f[i]
        );
    }
}

fn random_pad(rng: &mut Rng) -> PadParams {
    let mut p = PadParams::default();
    p.R_i = rng.range(0.5, 3.0);
    p.R_o = p.R_i + rng.range(0.5, 3.0);
    p.th_1 = rng.range(-3.0, 3.0);
    p.th_2 = p.th_1 + rng.range(0.1, 3.0);
    p.K0 = rng.range(-20.0, 20.0);
    p.K1 = rng.range(1e4, 3e4);
    p.K2 = rng.range(-3e5, 3e5);
    p.K3 = rng.range(1e6, 1e7);
    p.C1 = rng.range(-5.0, 5.0);
    p.C11 = rng.range(-3e3, 3e3);
    p
}

#[test]
fn sector_forces_and_moments_equal_quadrature_of_the_stress() {
    let mut rng = Rng(0x5ec7_0001);
    let gl = gauss_legendre(40);
    let (mut worst, mut worst_j) = (0.0f64, 0.0f64);
    for _ in 0..60 {
        let p = random_pad(&mut rng);
        assert!(p.validate().is_ok());
        let s: Vec<f64> = (0..10)
            .map(|k| match k {
                0 | 3 => rng.range(-2e-3, 2e-3),
                1 | 2 | 4 => rng.range(-3e-4, 3e-4),
                _ => rng.range(-0.5, 0.5),
            })
            .collect();
        // x = a − b r sinθ − c r cosθ: a = z_p − w, b = a_p − g, c = b_p (the disc's second
        // tilt is ground)
        let (a, b, c) = (s[0] - s[3], s[1] - s[4], s[2]);
        let (ad, bd, cd) = (s[5] - s[8], s[6] - s[9], s[7]);
        let law = |x: f64, xd: f64| {
            p.K0 + p.K1 * x + p.K2 * x * x + p.K3 * x * x * x + p.C1 * xd + p.C11 * x * xd
        };
        let mut q = [0.0; 4];
        let mut scale = 0.0;
        let (hr, ht) = (0.5 * (p.R_o - p.R_i), 0.5 * (p.th_2 - p.th_1));
        for &(xr, wr) in &gl {
            let r = hr * xr + 0.5 * (p.R_o + p.R_i);
            for &(xt, wt) in &gl {
                let th = ht * xt + 0.5 * (p.th_1 + p.th_2);
                let (y, xx) = (r * th.sin(), r * th.cos());
                let f = law(a - b * y - c * xx, ad - bd * y - cd * xx);
                let w = wr * wt * hr * ht * r;
                q[0] += w * f;
                q[1] += w * f * y;
                q[2] += w * f * xx;
                q[3] += w * f * r;
                scale += w * f.abs() * r.max(1.0);
            }
        }
        let sgn = ((p.Om - s[7]) / p.w_eps).tanh();
        let got = [
            output::<Pad>(&p, &s, "F_n"),
            output::<Pad>(&p, &s, "M_1"),
            output::<Pad>(&p, &s, "M_2"),
            output::<Pad>(&p, &s, "T") / (sgn * p.mu),
        ];
        for k in 0..4 {
            let err = (got[k] - q[k]).abs() / scale;
            worst = worst.max(err);
            assert!(
                err < 1e-12,
                "output {k}: {} vs quadrature {} ({p:?})",
                got[k],
                q[k]
            );
        }
        // the forces apply them beside the springs: −F_n on z_p, F_n on w
        let mut f = [0.0; 5];
        Pad::forces(&p, Regime::Nonlinear, &s, &mut f, &mut []);
        assert!((f[0] - (-p.k * s[0] - got[0])).abs() <= 1e-12 * got[0].abs().max(1.0));
        assert!((f[3] - (-p.k * s[3] + got[0])).abs() <= 1e-12 * got[0].abs().max(1.0));
        check_variants::<Pad>(&p, &s);
        worst_j = worst_j.max(check_jacobian::<Pad>(&p, &s, 1e-6));
        // the least and greatest compression over the sector bound a grid of it
        let lo = Pad::min_contact_compression(&p, &s).unwrap();
        let hi = Pad::min_peak_contact_compression(&p, &s).unwrap();
        for i in 0..=20 {
            for j in 0..=4 {
                let th = p.th_1 + (p.th_2 - p.th_1) * i as f64 / 20.0;
                let r = p.R_i + (p.R_o - p.R_i) * j as f64 / 4.0;
                let x = a - b * r * th.sin() - c * r * th.cos();
                assert!(lo <= x + 1e-15 && x <= hi + 1e-15);
            }
        }
    }
    eprintln!("sector: worst error against quadrature {worst:.1e} of the scale ∬|F̂| max(r,1) dA; Jacobian against fd {worst_j:.1e} of the row");
}

/// The line's law integrated by Gauss–Legendre over [lo, hi] (the compressed part, found from
/// the law's own zero of x = a − b s).
fn line_quadrature(p: &ShoeParams, s: &[f64], compression_only: bool) -> (f64, f64, f64, f64) {
    let (a, b, ad, bd) = (s[0], s[1], s[5], s[6]);
    let (mut lo, mut hi) = (p.s_1, p.s_2);
    if compression_only {
        // x > 0 ⇔ b s < a
        if b > 0.0 {
            hi = hi.min(a / b);
        } else if b < 0.0 {
            lo = lo.max(a / b);
        } else if a <= 0.0 {
            hi = lo;
        }
    }
    let frac = ((hi - lo) / (p.s_2 - p.s_1)).max(0.0);
    if hi <= lo {
        return (0.0, 0.0, 0.0, frac);
    }
    let gl = gauss_legendre(30);
    let (mut n, mut m, mut scale) = (0.0, 0.0, 0.0);
    for &(x, w) in &gl {
        let sv = 0.5 * (hi - lo) * x + 0.5 * (hi + lo);
        let xl = a - b * sv;
        let f = p.k0 + p.k1 * xl + p.k3 * xl.powi(3) + p.c1 * (ad - bd * sv);
        let w = w * 0.5 * (hi - lo);
        n += w * f;
        m += w * f * sv;
        scale += w * f.abs() * sv.abs().max(1.0);
    }
    (n, m, scale, frac)
}

fn random_shoe_state(rng: &mut Rng, p: &ShoeParams) -> Vec<f64> {
    // the line: a chord through the segment most of the time (partial), sometimes all
    // compressed or all open
    let b = rng.range(-2e-3, 2e-3);
    let s_star = rng.range(p.s_1 - 1.0, p.s_2 + 1.0);
    let a = b * s_star;
    let mut s = vec![0.0; 10];
    s[0] = a;
    s[1] = b;
    s[2] = rng.range(-1e-3, 1e-3);
    s[3] = rng.range(-2e-3, 2e-3);
    s[4] = rng.range(-2e-3, 2e-3);
    for v in s.iter_mut().skip(5) {
        *v = rng.range(-0.3, 0.3);
    }
    s
}

#[test]
fn line_and_point_forces_equal_quadrature_under_both_laws() {
    let mut rng = Rng(0x5ec7_0002);
    let (mut worst, mut worst_j) = (0.0f64, 0.0f64);
    let mut partial = 0;
    for trial in 0..240 {
        let p = ShoeParams {
            contact_mode: (trial % 2) as f64,
            k0: rng.range(-10.0, 10.0),
            c1: rng.range(-5.0, 5.0),
            N0: rng.range(-5.0, 5.0),
            ..Default::default()
        };
        let s = random_shoe_state(&mut rng, &p);
        let co = p.contact_mode != 0.0;
        let (n, m, scale, frac) = line_quadrature(&p, &s, co);
        if frac > 0.0 && frac < 1.0 {
            partial += 1;
        }
        let got_n = output::<Shoe>(&p, &s, "N_l");
        let got_m = output::<Shoe>(&p, &s, "M_l");
        let sc = scale.max(1e-6);
        for (g, w) in [(got_n, n), (got_m, m)] {
            let err = (g - w).abs() / sc;
            worst = worst.max(err);
            assert!(
                err < 1e-12,
                "line {g} vs quadrature {w} at {s:?} (mode {})",
                p.contact_mode
            );
        }
        // the fraction is geometric, under either law
        let (_, _, _, f_geo) = line_quadrature(&p, &s, true);
        assert!((output::<Shoe>(&p, &s, "f_l") - f_geo).abs() < 1e-14);
        let sgn = ((p.V - s[7]) / p.v_eps).tanh();
        let f_l = output::<Shoe>(&p, &s, "F_l");
        assert!((f_l - sgn * p.mu * got_n).abs() <= 1e-15 * got_n.abs().max(1.0));
        // the point: the law at x = z − v, nothing where x ≤ 0 under the compression-only law
        let (x, xd) = (s[3] - s[4], s[8] - s[9]);
        let law = p.N0 + p.k_c * x + p.k_c2 * x * x + p.c_c * xd;
        let want = if co && x <= 0.0 { 0.0 } else { law };
        let got = output::<Shoe>(&p, &s, "N_p");
        assert!(
            (got - want).abs() <= 1e-13 * law.abs().max(1.0),
            "point {got} vs {want}"
        );
        assert_eq!(
            output::<Shoe>(&p, &s, "f_p"),
            if x > 0.0 { 1.0 } else { 0.0 }
        );
        let f_p = output::<Shoe>(&p, &s, "F_p");
        assert!((f_p - sgn * p.mu_p * got).abs() <= 1e-15 * got.abs().max(1.0));
        check_variants::<Shoe>(&p, &s);
        // Jacobians, with steps small against the distance to the line's ends and the
        // point's contact
        let (a, b) = (s[0], s[1]);
        let dist = [p.s_1, p.s_2]
            .iter()
            .map(|&e| (a - b * e).abs())
            .fold(x.abs(), f64::min);
        if dist > 1e-5 {
            worst_j = worst_j.max(check_jacobian::<Shoe>(&p, &s, 1e-3 * dist.min(1e-4)));
        }
    }
    assert!(partial > 60, "{partial} partial-contact states");
    eprintln!("line: worst error against quadrature {worst:.1e} of the scale ∫|f| max(|s|,1) ds ({partial} partial); Jacobian against fd {worst_j:.1e} of the row");
}

#[test]
fn shapes_declare_their_outputs_with_units() {
    let units: Vec<(&str, &str)> = Pad::output_info()
        .iter()
        .map(|o| (o.name, o.unit))
        .collect();
    assert_eq!(
        units,
        [
            ("F_n", "lb"),
            ("M_1", "lb*in"),
            ("M_2", "lb*in"),
            ("T", "lb*in")
        ]
    );
    let units: Vec<(&str, &str)> = Shoe::output_info()
        .iter()
        .map(|o| (o.name, o.unit))
        .collect();
    assert_eq!(
        units,
        [
            ("N_l", "lb"),
            ("M_l", "lb*in"),
            ("F_l", "lb"),
            ("f_l", "-"),
            ("N_p", "lb"),
            ("F_p", "lb"),
            ("f_p", "-")
        ]
    );
}

#[test]
fn empty_extents_are_validation_errors_naming_the_contact() {
    let mut p = PadParams::default();
    p.th_2 = p.th_1;
    let e = p.validate().unwrap_err().join("; ");
    assert!(e.contains("angular extent of contact `pad`"), "{e}");
    let p = ShoeParams {
        s_1: 3.0,
        ..Default::default()
    };
    let e = p.validate().unwrap_err().join("; ");
    assert!(e.contains("the line of contact `shoe`"), "{e}");
}
