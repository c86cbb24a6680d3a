//! Finite-difference Jacobians, the reference the exact (dual-number) Jacobians are tested
//! against.
//!
//! Column `j` is the central difference `D(h) = (f(x + h e_j) − f(x − h e_j)) / 2h` at the steps
//! `h` and `h/2`, combined by one Richardson extrapolation `(4 D(h/2) − D(h)) / 3`, which cancels
//! the `h²` term of the truncation error (what remains is O(h⁴)). The step of each column comes
//! from a rule `step(j, x_j)`; [`relative_step`] is the usual `scale · max(|x_j|, floor)`.

/// A finite-difference Jacobian, row-major `rows × cols`, with what is needed to bound its
/// round-off.
#[derive(Debug, Clone)]
pub struct FdJacobian {
    pub rows: usize,
    pub cols: usize,
    /// Entries `∂f_i/∂x_j` at `i * cols + j`.
    pub values: Vec<f64>,
    /// The step `h` of each column.
    pub steps: Vec<f64>,
    /// `f(x)`.
    pub f0: Vec<f64>,
    /// For each column, the largest `|f_i|` over the two evaluations at `x ± h e_j`.
    pub magnitudes: Vec<f64>,
}

impl FdJacobian {
    /// Entry `∂f_i/∂x_j`.
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.values[i * self.cols + j]
    }

    /// A bound on the round-off in entry `(i, j)`: the difference quotient divides an error of a
    /// few ulps of the function values by the step (the factor 50 covers the ulps of the
    /// evaluations and the amplification 3 of the extrapolation, with room).
    pub fn roundoff(&self, i: usize, j: usize) -> f64 {
        50.0 * f64::EPSILON * self.magnitudes[j].max(self.f0[i].abs()) / self.steps[j]
    }
}

/// The step rule `h_j = scale · max(|x_j|, floor)`.
pub fn relative_step(scale: f64, floor: f64) -> impl Fn(usize, f64) -> f64 {
    move |_, x| scale * x.abs().max(floor)
}

/// The Jacobian of `f: ℝⁿ → ℝ^rows` at `x` by Richardson-extrapolated central differences, with
/// the step of column `j` from `step(j, x[j])`. `f` writes its `rows` values into its second
/// argument.
pub fn jacobian(
    mut f: impl FnMut(&[f64], &mut [f64]),
    x: &[f64],
    rows: usize,
    step: impl Fn(usize, f64) -> f64,
) -> FdJacobian {
    let cols = x.len();
    let mut out = FdJacobian {
        rows,
        cols,
        values: vec![0.0; rows * cols],
        steps: vec![0.0; cols],
        f0: vec![0.0; rows],
        magnitudes: vec![0.0; cols],
    };
    f(x, &mut out.f0);
    let (mut fp, mut fm) = (vec![0.0; rows], vec![0.0; rows]);
    let mut d1 = vec![0.0; rows];
    let mut xs = x.to_vec();
    for j in 0..cols {
        let h = step(j, x[j]);
        assert!(h > 0.0 && h.is_finite(), "step {h} of column {j}");
        out.steps[j] = h;
        for (k, hk) in [h, h / 2.0].into_iter().enumerate() {
            xs[j] = x[j] + hk;
            f(&xs, &mut fp);
            xs[j] = x[j] - hk;
            f(&xs, &mut fm);
            xs[j] = x[j];
            if k == 0 {
                out.magnitudes[j] = fp.iter().chain(&fm).fold(0.0, |m, v| m.max(v.abs()));
            }
            for i in 0..rows {
                let d = (fp[i] - fm[i]) / (2.0 * hk);
                if k == 0 {
                    d1[i] = d;
                } else {
                    out.values[i * cols + j] = (4.0 * d - d1[i]) / 3.0;
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_for_quartics_up_to_round_off() {
        // f = (x0^4 x1, sin x0 + x1^3): Richardson removes the h^2 term, the h^4 term of x0^4
        // has a zero fifth derivative.
        let x = [0.7, -1.3];
        let jac = jacobian(
            |x, out| {
                out[0] = x[0].powi(4) * x[1];
                out[1] = x[0].sin() + x[1].powi(3);
            },
            &x,
            2,
            relative_step(1e-3, 1.0),
        );
        let exact = [
            4.0 * x[0].powi(3) * x[1],
            x[0].powi(4),
            x[0].cos(),
            3.0 * x[1].powi(2),
        ];
        for (k, e) in exact.iter().enumerate() {
            let (i, j) = (k / 2, k % 2);
            let err = (jac.get(i, j) - e).abs();
            assert!(
                err <= 1e-11 + jac.roundoff(i, j),
                "({i},{j}): {} vs {e}",
                jac.get(i, j)
            );
        }
        assert_eq!(jac.steps, [1e-3, 1e-3 * 1.3]);
        assert!((jac.f0[1] - (x[0].sin() + x[1].powi(3))).abs() < 1e-15);
    }

    #[test]
    fn a_wrong_derivative_is_seen() {
        let jac = jacobian(
            |x, out| out[0] = x[0].exp(),
            &[1.0],
            1,
            relative_step(1e-4, 1.0),
        );
        assert!((jac.get(0, 0) - 1.0f64.exp()).abs() < 1e-10);
        assert!((jac.get(0, 0) - 1.0001 * 1.0f64.exp()).abs() > 1e-5);
    }
}
