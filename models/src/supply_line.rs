//! The brake supply line (hose) between the metering valve and the inlet fitting of the piston
//! housing, as a component: a uniform line of N_s lumped segments, each with the fluid's
//! inertance, the laminar and unsteady (Zielke) wall friction of models/src/hydraulics.rs, and
//! the compliance of its fluid and wall at its downstream node (half a segment's at the brake end). The valve end is held at P_net;
//! the outlet node is the brake's inlet node. A composite with the hydraulics replaces the
//! hydraulics' inlet pressure `p_0` by the outlet node's pressure and the flow `Q_out` this
//! component delivers by the brake's inlet flow `Q_0` (models/src/multi_stage_hydraulic_line.rs).
//! Equations, default values and the check against the transmission-line solution:
//! docs/hydraulics.md §3.
//!
//! States: `p_s[1..=N_s]` (psi; node j at the downstream end of segment j), `V_s[1..=N_s]`
//! (in/s; segment j, valve → brake positive), `zs[1..=N_s N_w]` (in/s; segment (m − 1) / N_w + 1,
//! term (m − 1) % N_w + 1).

squeal_model_dsl::model! {
    /// Brake supply line: N_s lumped segments of a hose from the valve (held at P_net) to the brake inlet.
    component pub model SupplyLine {
        export supply_line_component;

        /// Lumped segments of the line.
        const N_s = 4 (>= 1);
        /// Terms of the unsteady-friction exponential sum (as models/src/hydraulics.rs): fixed by
        /// the five weights and rates `zk_m`, `zk_n`.
        const N_w = 5 (== 5);

        params {
            /// Supply pressure held at the valve (net of the piston return springs).
            P_net: "psi" = 300.0 (nonneg),
            /// Fluid density.
            rho_f: "lb*s^2/in^4" = 9.357e-5 (positive),
            /// Fluid kinematic viscosity.
            nu_f: "in^2/s" = 0.0171 (positive),
            /// Laminar friction constant, f = C_lam / N_R.
            C_lam: "-" = 64.0 (nonneg),
            /// Scale of the unsteady laminar friction: 1 = Zielke's, 0 = quasi-steady.
            C_zk: "-" = 1.0 (nonneg),
            /// Weights m_k of the exponential sum for Zielke's weighting function.
            zk_m[k in 1..=N_w]: "-" = [1.051, 2.358, 9.021, 29.47, 79.55] (positive),
            /// Rates n_k of the exponential sum.
            zk_n[k in 1..=N_w]: "-" = [26.65, 100.0, 669.1, 6497.0, 57990.0] (positive),
            /// Length of the supply line from the valve to the brake inlet.
            L_hose: "in" = 60.0 (positive),
            /// Bore of the supply line.
            D_hose: "in" = 0.3125 (positive),
            /// Effective bulk modulus of the line: fluid and the compliance of the hose wall.
            B_hose: "psi" = 5.0e4 (positive),
        }

        states {
            /// Pressure at the downstream node of segment j (node N_s is the brake inlet).
            p_s[j in 1..=N_s]: "psi", init = P_net,
            /// Fluid velocity in segment j (valve → brake positive).
            V_s[j in 1..=N_s]: "in/s", init = 0.0,
            /// Unsteady-friction states of the segments.
            zs[m in 1..=N_s * N_w]: "in/s", init = 0.0,
        }

        /// Bore area of the line.
        let A_s: "in^2" = pi * D_hose^2 / 4;
        /// Length of one segment.
        let dl_s: "in" = L_hose / N_s;
        /// Compliance of one interior node, A dl / B_hose (the brake-end node has half).
        let C_s: "in^5/lb" = A_s * dl_s / B_hose;
        /// Laminar resistance of one segment, C_lam ρ ν dl / (2 D²).
        let R_s: "psi*s/in" = C_lam * rho_f * nu_f * dl_s / (2 * D_hose^2);
        /// Unsteady-friction coefficient of one segment, C_zk · 16 ρ ν dl / D².
        let R_us: "psi*s/in" = C_zk * 16 * rho_f * nu_f * dl_s / D_hose^2;
        /// Decay rate of unsteady-friction term k, n_k ν / R².
        let beta_s[k in 1..=N_w]: "1/s" = 4 * zk_n[k] * nu_f / D_hose^2;
        /// Flow the line delivers at its outlet (a composite replaces it by the brake's inlet flow).
        let Q_out: "in^3/s" = 0;
        /// Flow through the valve.
        let Q_valve: "in^3/s" = A_s * V_s[1];
        /// Unsteady friction of segment j (Zielke): R_us Σ_k (z_k + m_k V).
        let dp_us[j in 1..=N_s]: "psi" = R_us * sum(k in 1..=N_w, zs[(j - 1) * N_w + k] + zk_m[k] * V_s[j]);

        // segment j: ρ dl V̇_j = p_{j−1} − p_j − R_s V_j − Δp_u,j   (p_0 = P_net at the valve)
        eq V_s[j in 1..=N_s] {
            rate (P_net - p_s[j] - R_s * V_s[j] - dp_us[j]) / (rho_f * dl_s) if j == 1;
            rate (p_s[j - 1] - p_s[j] - R_s * V_s[j] - dp_us[j]) / (rho_f * dl_s) if j > 1;
        }
        // node j: C_s ṗ_j = A (V_j − V_{j+1}); the last node, at the brake end, holds half a
        // segment's fluid (C_s / 2: the staggered grid, second order in dl; the valve end's half
        // is in the source) and delivers Q_out
        eq p_s[j in 1..=N_s] {
            rate A_s * (V_s[j] - V_s[j + 1]) / C_s if j < N_s;
            rate 2 * (A_s * V_s[j] - Q_out) / C_s if j == N_s;
        }
        // Zielke's convolution per segment: ż_k = −β_k (z_k + m_k V)
        eq zs[m in 1..=N_s * N_w] {
            rate -beta_s[(m - 1) % N_w + 1] * (zs[m] + zk_m[(m - 1) % N_w + 1] * V_s[(m - 1) / N_w + 1]);
        }
    }
}

/// The lumped line against the transmission-line solution (docs/hydraulics.md §3): the flow a
/// pressure oscillation at the valve drives into the line with its brake end blocked, Q/p, from
/// the model's own state matrix, equals tanh(Γ L)/Z_c of the uniform line whose series
/// impedance per length is Womersley's laminar one, ρ s / (A (1 − 2J₁(κ)/(κ J₀(κ)))), and whose
/// shunt admittance per length is A s / B_hose — closer the more segments, to the second order
/// of the segment length down to the floor of the friction fit (4 and 16 segments: 2.6·10⁻³
/// and 1.7·10⁻³ relative up to 0.7 of the quarter-wave frequency). Here, not in tests/, because the component macro is crate-private.
#[cfg(test)]
mod line_test {
    use squeal_runtime::jacobian::Workspace;
    use squeal_runtime::linearize::state_matrix;
    use squeal_runtime::{Model, ParamSet};
    use squeal_testkit::line::{blocked_line_admittance, womersley_impedance, Cx};

    super::supply_line_component! {
        /// The supply line alone, its outlet blocked (N_s = 4 segments).
        pub model Line4 {
            name = "line4";
            include SupplyLine;
        }
    }
    super::supply_line_component! {
        /// The supply line alone, its outlet blocked (N_s = 16 segments).
        pub model Line16 {
            name = "line16";
            include SupplyLine(N_s = 16);
        }
    }

    /// Q/p at the valve at s = iω from the state matrix A: the valve pressure drives the first
    /// segment's velocity, V̇₁ += p/(ρ dl), and Q = A_s V₁ + s C_s/2 p (the valve end's half
    /// cell), so Q/p = A_s e₁ᵀ (sI − A)⁻¹ e₁/(ρ dl) + s C_s/2.
    /// State order p_s[1..=N_s], V_s[1..=N_s], then N_s · N_w friction states (N_w = 5).
    fn admittance<M: Model>(w: f64) -> Cx {
        assert_eq!(M::N2, 0);
        let p = M::Params::default();
        let mut s = vec![0.0; M::N_STATE];
        M::initial_state(&p, &mut s);
        let mut ws = Workspace::<M>::new(p.clone()).unwrap();
        let a = state_matrix(&mut ws, &s).unwrap();
        let n = M::N_STATE;
        let n_s = n / 7;
        let iv = n_s; // V_s[1]
        let g = |k: &str| p.get(k).unwrap();
        let (d, len, rho) = (g("D_hose"), g("L_hose"), g("rho_f"));
        let area = std::f64::consts::PI * d * d / 4.0;
        let dl = len / n_s as f64;
        // (sI − A) x = e_iv / (ρ dl), complex Gaussian elimination with partial pivoting
        let mut m: Vec<Vec<Cx>> = (0..n)
            .map(|i| {
                let mut row: Vec<Cx> = (0..n).map(|j| Cx::real(-a[i * n + j])).collect();
                row[i] = row[i] + Cx::new(0.0, w);
                row.push(Cx::real(if i == iv { 1.0 / (rho * dl) } else { 0.0 }));
                row
            })
            .collect();
        for c in 0..n {
            let piv = (c..n)
                .max_by(|&x, &y| m[x][c].norm().total_cmp(&m[y][c].norm()))
                .unwrap();
            m.swap(c, piv);
            let pivot_row = m[c].clone();
            for row in m.iter_mut().skip(c + 1) {
                let f = row[c] / pivot_row[c];
                for (x, t) in row.iter_mut().zip(&pivot_row).skip(c) {
                    *x = *x - f * *t;
                }
            }
        }
        let mut x = vec![Cx::real(0.0); n];
        for r in (0..n).rev() {
            let mut acc = m[r][n];
            for k in r + 1..n {
                acc = acc - m[r][k] * x[k];
            }
            x[r] = acc / m[r][r];
        }
        // the flow into the line at the valve: through segment 1 and into the valve end's half
        // cell (A dl / (2 B_hose), whose pressure the valve holds)
        Cx::real(area) * x[iv] + Cx::new(0.0, w * area * dl / (2.0 * g("B_hose")))
    }

    /// The exact line of the same parameters.
    fn exact(w: f64) -> Cx {
        let p = <Line4 as Model>::Params::default();
        let g = |k: &str| p.get(k).unwrap();
        let (d, len, rho, nu, b) = (g("D_hose"), g("L_hose"), g("rho_f"), g("nu_f"), g("B_hose"));
        let area = std::f64::consts::PI * d * d / 4.0;
        let s = Cx::new(0.0, w);
        let z = Cx::real(rho / area) * womersley_impedance(s, d / 2.0, nu);
        let y = Cx::real(area / b) * s;
        blocked_line_admittance(z, y, len)
    }

    #[test]
    fn lumped_line_converges_to_the_transmission_line() {
        let p = <Line4 as Model>::Params::default();
        let c = (p.get("B_hose").unwrap() / p.get("rho_f").unwrap()).sqrt();
        let f_quarter = c / (4.0 * p.get("L_hose").unwrap());
        let (mut worst, mut low) = ([0.0f64; 2], [0.0f64; 2]);
        for frac in [0.1, 0.3, 0.5, 0.7] {
            let w = 2.0 * std::f64::consts::PI * frac * f_quarter;
            let want = exact(w);
            let e4 = (admittance::<Line4>(w) - want).norm() / want.norm();
            let e16 = (admittance::<Line16>(w) - want).norm() / want.norm();
            eprintln!(
                "{:.1} Hz ({frac} of the quarter-wave {f_quarter:.1} Hz): |Q/p| exact {:.4e}, relative error 4 segments {e4:.2e}, 16 segments {e16:.2e}",
                frac * f_quarter,
                want.norm()
            );
            worst[0] = worst[0].max(e4);
            worst[1] = worst[1].max(e16);
            if frac == 0.1 {
                low = [e4, e16];
            }
        }
        // the lumping error falls as dl² (4.3× from 4 to 16 segments at 0.1 of the quarter-wave
        // frequency, where it dominates); above, both meet the floor of the five-term fit of
        // Zielke's weighting function (a few per cent of the friction, ~2e-3 of |Q/p|)
        assert!(low[1] < low[0] / 3.5, "second-order convergence: {low:?}");
        assert!(worst[0] < 5e-3 && worst[1] < 3e-3, "{worst:?}");
    }
}
