//! Why a model has no operating point at a parameter set.
//!
//! With the force rows balanced at each value of a first-order state over its physical range
//! (Newton on `F(q, 0, z) = 0` for `q`, `z` fixed), the rate of that state must change sign
//! somewhere for Eq. 35 to have a root. When it keeps one sign over the whole range, that is the
//! reason; the model's declared hints (`analysis { hint LHS > RHS, "message"; }`,
//! `Model::hint_sides`) that hold at every balanced state say what it means physically (for the
//! single-wheel model: the brake torque exceeds what the tire can react — the wheel skids).

use squeal_runtime::jacobian::Workspace;
use squeal_runtime::{Hint, Model, Regime};

/// Samples per first-order state of the scan.
pub const DIAGNOSIS_SAMPLES: usize = 61;

/// Scan range of a first-order state without a physical range (nominal value 0, such as a fluid
/// velocity): `[−1, 1]` in its unit.
pub const UNBOUNDED_SCAN: (f64, f64) = (-1.0, 1.0);

/// One-line reason why `p` has no operating point (see the module docs); `ranges` is the
/// physical range of each first-order state (`crate::operating_point::z_range`; an
/// unbounded one is scanned over [`UNBOUNDED_SCAN`]).
pub fn no_operating_point<M: Model>(p: &M::Params, ranges: &[(f64, f64)]) -> String {
    let (n2, n1) = (M::N2, M::N1);
    if n1 == 0 {
        return "Newton did not converge from the nominal state".to_string();
    }
    let Ok(mut ws) = Workspace::<M>::new(p.clone()) else {
        return "the parameters cannot be evaluated".to_string();
    };
    let mut nominal = vec![0.0; M::N_STATE];
    M::initial_state(p, &mut nominal);
    let hints = M::analysis().hints;
    let mut reasons = Vec::new();
    // hints that held at every balanced state of every scan: the model's explanation even
    // where the rates change sign (e.g. `hint F_hyd <= 0` at P_net = 0)
    let mut everywhere: Vec<HintTally> = hints.iter().map(HintTally::new).collect();
    let mut balanced_anywhere = false;
    for k in 0..n1 {
        let z0 = nominal[2 * n2 + k];
        let name = M::dofs()[n2 + k].name;
        let (lo, hi) = match ranges.get(k) {
            Some(&(lo, hi)) if lo.is_finite() && hi.is_finite() => (lo, hi),
            _ => UNBOUNDED_SCAN,
        };
        let mut x = vec![0.0; n2 + n1];
        x[..n2].copy_from_slice(&nominal[..n2]);
        for (j, v) in x[n2..].iter_mut().enumerate() {
            *v = nominal[2 * n2 + j];
        }
        let (mut rmin, mut rmax) = (f64::INFINITY, f64::NEG_INFINITY);
        let mut balanced = 0;
        let mut state = vec![0.0; M::N_STATE];
        let mut sides = vec![0.0; 2 * hints.len()];
        let mut tally: Vec<HintTally> = hints.iter().map(HintTally::new).collect();
        // Scan from the nominal value outwards so each force balance starts near the last.
        let mut zs: Vec<f64> = (0..DIAGNOSIS_SAMPLES)
            .map(|s| lo + (hi - lo) * s as f64 / (DIAGNOSIS_SAMPLES - 1) as f64)
            .collect();
        zs.sort_by(|a, b| (a - z0).abs().total_cmp(&(b - z0).abs()));
        for z in zs {
            x[n2 + k] = z;
            if !balance_forces::<M>(&mut ws, &mut x) {
                continue;
            }
            balanced += 1;
            squeal_runtime::jacobian::expand_unknowns::<M>(&x, &mut state);
            let (_, rate) = ws.forces(Regime::Linearized, &state);
            let g = rate[k];
            rmin = rmin.min(g);
            rmax = rmax.max(g);
            M::hint_sides(p, Regime::Linearized, &state, &mut sides);
            for (t, s) in tally.iter_mut().zip(sides.chunks(2)) {
                t.add(s[0], s[1]);
            }
            for (t, s) in everywhere.iter_mut().zip(sides.chunks(2)) {
                t.add(s[0], s[1]);
            }
            balanced_anywhere = true;
        }
        if balanced == 0 {
            reasons.push(format!(
                "the force balance (Eq. 35 without the `{name}` row) has no solution near the nominal state"
            ));
            continue;
        }
        if rmax < 0.0 || rmin > 0.0 {
            let sign = if rmax < 0.0 { "negative" } else { "positive" };
            let held: Vec<String> = tally
                .iter()
                .filter(|t| t.held_throughout())
                .map(HintTally::describe)
                .collect();
            reasons.push(if held.is_empty() {
                format!(
                    "with the forces balanced, the rate of `{name}` stays {sign} for every `{name}` in [{lo:.4}, {hi:.4}] (between {rmin:.4e} and {rmax:.4e} per second)"
                )
            } else {
                // the model's own explanation first, the scan that shows it in brief
                format!(
                    "{}; the rate of `{name}` stays {sign} for `{name}` in [{lo:.4}, {hi:.4}]",
                    held.join("; ")
                )
            });
        }
    }
    let held: Vec<String> = everywhere
        .iter()
        .filter(|t| balanced_anywhere && t.held_throughout())
        .map(HintTally::describe)
        .collect();
    if reasons.is_empty() && !held.is_empty() {
        format!(
            "{}; Newton found no root in the physical range from any start",
            held.join("; ")
        )
    } else if reasons.is_empty() {
        "Newton found no root in the physical range from any start (the rates change sign, so a root may lie outside the start set)".to_string()
    } else {
        reasons.join("; ")
    }
}

/// A hint evaluated over the scanned states: whether it held at each, and the extreme sides.
struct HintTally<'a> {
    hint: &'a Hint,
    held: bool,
    seen: bool,
    /// The side values closest to violating the condition: for `lhs > rhs` the smallest lhs
    /// and the largest rhs (the bounds the condition held between).
    lhs: f64,
    rhs: f64,
}

impl<'a> HintTally<'a> {
    fn new(hint: &'a Hint) -> Self {
        let greater = hint.op.starts_with('>');
        HintTally {
            hint,
            held: true,
            seen: false,
            lhs: if greater {
                f64::INFINITY
            } else {
                f64::NEG_INFINITY
            },
            rhs: if greater {
                f64::NEG_INFINITY
            } else {
                f64::INFINITY
            },
        }
    }

    fn add(&mut self, lhs: f64, rhs: f64) {
        self.seen = true;
        self.held &= self.hint.holds(lhs, rhs);
        if self.hint.op.starts_with('>') {
            self.lhs = self.lhs.min(lhs);
            self.rhs = self.rhs.max(rhs);
        } else {
            self.lhs = self.lhs.max(lhs);
            self.rhs = self.rhs.min(rhs);
        }
    }

    fn held_throughout(&self) -> bool {
        self.seen && self.held
    }

    /// `message (lhs > rhs at every balanced state: lhs ≥ 1.2e5, rhs ≤ 1.1e5)`; a side that is
    /// a number in the model text gets no bound (`F_hyd <= 0 …: F_hyd ≤ 0.0000e0`).
    fn describe(&self) -> String {
        let h = self.hint;
        let (lb, rb) = if h.op.starts_with('>') {
            ("≥", "≤")
        } else {
            ("≤", "≥")
        };
        let bounds: Vec<String> = [(h.lhs, lb, self.lhs), (h.rhs, rb, self.rhs)]
            .into_iter()
            .filter(|(text, _, _)| text.trim().parse::<f64>().is_err())
            .map(|(text, bound, v)| format!("{text} {bound} {v:.4e}"))
            .collect();
        format!(
            "{} ({} {} {} at every balanced state: {})",
            h.message,
            h.lhs,
            h.op,
            h.rhs,
            bounds.join(", ")
        )
    }
}

/// Solve the force rows `F(q, 0, z) = 0` for `q` with `z` fixed (Newton with the exact
/// Jacobian block ∂F/∂q); `x = [q, z]` is updated in place. True when converged.
fn balance_forces<M: Model>(ws: &mut Workspace<M>, x: &mut [f64]) -> bool {
    let (n2, m) = (M::N2, M::N2 + M::N1);
    let mut r = vec![0.0; m];
    let mut jac = vec![0.0; m * m];
    let mut kq = vec![0.0; n2 * n2];
    M::stiffness_matrix(ws.params(), &mut kq);
    for _ in 0..60 {
        if ws
            .residual_jacobian(Regime::Linearized, x, &mut r, &mut jac)
            .is_err()
        {
            return false;
        }
        let scale = (0..n2)
            .map(|i| (0..n2).map(|j| (kq[i * n2 + j] * x[j]).abs()).sum::<f64>())
            .fold(0.0, f64::max)
            .max(r[..n2].iter().fold(0.0, |a: f64, v| a.max(v.abs())))
            .max(1e-300);
        let rel = r[..n2].iter().fold(0.0, |a: f64, v| a.max(v.abs())) / scale;
        if !rel.is_finite() {
            return false;
        }
        if rel <= 1e-11 {
            return true;
        }
        // Dense Gaussian elimination with partial pivoting on the n2 × n2 block.
        let mut a: Vec<f64> = (0..n2)
            .flat_map(|i| jac[i * m..i * m + n2].to_vec())
            .collect();
        let mut b: Vec<f64> = r[..n2].iter().map(|v| -v).collect();
        for c in 0..n2 {
            let piv = (c..n2)
                .max_by(|&i, &j| a[i * n2 + c].abs().total_cmp(&a[j * n2 + c].abs()))
                .unwrap_or(c);
            if a[piv * n2 + c] == 0.0 {
                return false;
            }
            if piv != c {
                for j in 0..n2 {
                    a.swap(c * n2 + j, piv * n2 + j);
                }
                b.swap(c, piv);
            }
            for i in c + 1..n2 {
                let f = a[i * n2 + c] / a[c * n2 + c];
                for j in c..n2 {
                    a[i * n2 + j] -= f * a[c * n2 + j];
                }
                b[i] -= f * b[c];
            }
        }
        for c in (0..n2).rev() {
            let s: f64 = (c + 1..n2).map(|j| a[c * n2 + j] * b[j]).sum();
            b[c] = (b[c] - s) / a[c * n2 + c];
        }
        for i in 0..n2 {
            x[i] += b[i];
        }
    }
    false
}
