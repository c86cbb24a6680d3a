//! A 17-state model of the single-wheel model's size (8 second-order DOFs + 1 first-order
//! state) for benchmarks and size-dependent tests: a chain of 8 masses of mixed scales
//! (0.2 … 170) between two walls, springs `k · (1, 10, 144, 50, 5, 20, 2000, 25, 1)` from the
//! left wall to the right one with proportional dampers (`C = (c/k) K`), a cubic contact
//! `k3 (d0 − d3)³` between DOFs 0 and 3 with the applied force `f0` on DOF 0, a regularized
//! Coulomb term on DOF 2 and a first-order state driven by DOF 0 acting back on DOF 7.
//!
//! The patch `gap` gives the model its contact compression `d0 − d3` (both sides share the yaw
//! `d1`, so `b ≡ 0` and `a − R_o |b| = d0 − d3`); its integrals are outputs only — the cubic
//! contact force is `F_c`.
//!
//! Only `d1` is a rotation (the patch's yaw); the springs and dampers to it act at the lever arm
//! `L` = 1 in (the `stiffness`/`damping` blocks), so that their entries are a force per radian
//! and a moment per inch (model-dsl/README.md, "Units and dimensions") with the values of plain
//! springs between two translations.

squeal_model_dsl::model! {
    /// 17-state benchmark model
    pub model Chain8 {
        name = "chain8";
        params {
            /// base stiffness
            k: "lb/in" = 2.0e5 (positive),
            /// base damping
            c: "lb*s/in" = 15.0 (nonneg),
            /// cubic contact
            k3: "lb/in^3" = 9.0e5 (finite),
            /// applied force on DOF 0
            f0: "lb" = 6000.0 (finite),
            /// Coulomb force
            mu_n: "lb" = 50.0 (nonneg),
            /// regularization
            v_eps: "in/s" = 0.01 (positive),
            /// equivalent damper
            c_eq: "lb*s/in" = 5.0 (nonneg),
            /// state time constant
            tau: "s" = 0.05 (positive),
            /// state feedback
            g: "lb/in" = 100.0 (finite),
            /// lever arm of the springs and dampers at the yaw d1
            L: "in" = 1.0 (positive),
        }
        dofs {
            d0: translation,
            d1: rotation,
            d2: translation,
            d3: translation,
            d4: translation,
            d5: translation,
            d6: translation,
            d7: translation,
        }
        states { z: "in" }
        /// Cubic contact force between DOFs 0 and 3.
        let F_c: "lb" = k3 * (d0 - d3)^3;
        contact gap {
            stator = (d0, d1);
            rotor = (d3, d1);
            annulus = 1.0..2.0;
            stress = k3 * x^3 / L^2;
            friction = 0.0;
            normal = F_gap;
            moment = M_gap;
            torque = T_gap;
        }
        eq d0 { mass 0.2; spring k; damper c; force f0 - F_c; }
        eq d1 { mass 8.5; }
        stiffness (d0, d1) = [10.0 * k, -10.0 * k * L; -10.0 * k * L, 10.0 * k * L^2];
        damping (d0, d1) = [10.0 * c, -10.0 * c * L; -10.0 * c * L, 10.0 * c * L^2];
        stiffness (d1, d2) = [144.0 * k * L^2, -144.0 * k * L; -144.0 * k * L, 144.0 * k];
        damping (d1, d2) = [144.0 * c * L^2, -144.0 * c * L; -144.0 * c * L, 144.0 * c];
        eq d2 {
            mass 15.5;
            spring 50.0 * k to d3;
            damper 50.0 * c to d3;
            coulomb mu_n, eps = v_eps, equiv = c_eq;
        }
        eq d3 { mass 0.3; spring 5.0 * k to d4; damper 5.0 * c to d4; force F_c; }
        eq d4 { mass 10.0; spring 20.0 * k to d5; damper 20.0 * c to d5; }
        eq d5 { mass 2.0; spring 2000.0 * k to d6; damper 2000.0 * c to d6; }
        eq d6 { mass 170.0; spring 25.0 * k to d7; damper 25.0 * c to d7; }
        eq d7 { mass 0.45; spring k; damper c; force g * z; }
        eq z { rate (1000.0 * d0 - z) / tau; }
    }
}
