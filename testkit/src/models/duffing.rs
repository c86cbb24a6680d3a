//! Forced Duffing oscillator with the phase as a first-order state (autonomous form):
//! `m q̈ = −c q̇ − k q − k3 q³ + f cos(w θ)`, `θ̇ = 1` (θ is the time).

squeal_model_dsl::model! {
    /// forced Duffing oscillator
    pub model Duffing {
        name = "duffing";
        params {
            /// mass
            m: "lb*s^2/in" = 1.0 (positive),
            /// damper
            c: "lb*s/in" = 0.3 (nonneg),
            /// spring
            k: "lb/in" = 40.0 (positive),
            /// cubic spring
            k3: "lb/in^3" = 25.0 (finite),
            /// forcing amplitude
            f: "lb" = 8.0 (finite),
            /// forcing frequency
            w: "rad/s" = 5.0 (finite),
        }
        dofs { q: translation, init = 1.0 }
        states {
            /// time/phase
            theta: "s",
        }
        eq q { mass m; damper c; spring k; force -k3 * q^3 + f * cos(w * theta); }
        eq theta { rate 1.0; }
    }
}
