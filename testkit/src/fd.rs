//! Finite-difference Jacobians, the reference the exact (dual-number) Jacobians are tested
//! against.
//!
//! Column `j` is the central difference `D(h) = (f(x + h e_j) − f(x − h e_j)) / 2h` at the steps
//! `h`, `h/2`, … combined by Richardson extrapolation: `T_{k,0} = D(h/2^k)`,
//! `T_{k,m} = (4^m T_{k,m−1} − T_{k−1,m−1}) / (4^m − 1)` cancels the `h², …, h^{2m}` terms of the
//! truncation error (what remains is O(h^{2m+2})). The step of each column comes from a rule
//! `step(j, x_j)`; [`relative_step`] is the usual `scale · max(|x_j|, floor)`.
//!
//! * [`jacobian`] — one extrapolation of `D(h)` and `D(h/2)`, `T_{1,1} = (4 D(h/2) − D(h)) / 3`
//!   (O(h⁴)), with a bound on its round-off ([`FdJacobian::roundoff`]): four evaluations per
//!   column, for functions whose values are exact to a few ulps;
//! * [`jacobian_estimated`] — the tableau, refined per column level by level until its entries'
//!   estimated errors meet a target, each entry the tableau value with the smallest estimated
//!   error and that estimate (Ridders' method: the error of `T_{k,m}` is estimated as the
//!   larger of its differences from `T_{k,m−1}` and `T_{k−1,m−1}`, the two values it is
//!   extrapolated from), for functions with rounding noise well above an ulp or a strong
//!   curvature, where no single step is right for every entry (an eigenvalue recomputed from
//!   scratch near another one).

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

/// The central differences of every column at the steps `h/2^k`, `k = 0 … levels − 1`.
struct Differences {
    /// `d[j][k][i]`: row `i`, column `j`, step `h_j/2^k`.
    d: Vec<Vec<Vec<f64>>>,
    /// The step `h_j` of each column.
    steps: Vec<f64>,
    /// `f(x)`.
    f0: Vec<f64>,
    /// Per column, the largest `|f_i|` of the two evaluations at `x ± h_j e_j`.
    magnitudes: Vec<f64>,
}

fn differences(
    mut f: impl FnMut(&[f64], &mut [f64]),
    x: &[f64],
    rows: usize,
    step: impl Fn(usize, f64) -> f64,
    levels: usize,
) -> Differences {
    let cols = x.len();
    let mut f0 = vec![0.0; rows];
    f(x, &mut f0);
    let (mut steps, mut magnitudes) = (vec![0.0; cols], vec![0.0; cols]);
    let (mut fp, mut fm) = (vec![0.0; rows], vec![0.0; rows]);
    let mut xs = x.to_vec();
    let mut d = Vec::with_capacity(cols);
    for j in 0..cols {
        let h = step(j, x[j]);
        assert!(h > 0.0 && h.is_finite(), "step {h} of column {j}");
        steps[j] = h;
        let mut col = Vec::with_capacity(levels);
        let mut hk = h;
        for k in 0..levels {
            xs[j] = x[j] + hk;
            f(&xs, &mut fp);
            xs[j] = x[j] - hk;
            f(&xs, &mut fm);
            xs[j] = x[j];
            if k == 0 {
                magnitudes[j] = fp.iter().chain(&fm).fold(0.0f64, |m, v| m.max(v.abs()));
            }
            col.push((0..rows).map(|i| (fp[i] - fm[i]) / (2.0 * hk)).collect());
            hk /= 2.0;
        }
        d.push(col);
    }
    Differences {
        d,
        steps,
        f0,
        magnitudes,
    }
}

/// The Jacobian of `f: ℝⁿ → ℝ^rows` at `x` by Richardson-extrapolated central differences, with
/// the step of column `j` from `step(j, x[j])`. `f` writes its `rows` values into its second
/// argument.
pub fn jacobian(
    f: impl FnMut(&[f64], &mut [f64]),
    x: &[f64],
    rows: usize,
    step: impl Fn(usize, f64) -> f64,
) -> FdJacobian {
    let cols = x.len();
    let Differences {
        d,
        steps,
        f0,
        magnitudes,
    } = differences(f, x, rows, step, 2);
    let mut values = vec![0.0; rows * cols];
    for (j, col) in d.iter().enumerate() {
        for i in 0..rows {
            values[i * cols + j] = (4.0 * col[1][i] - col[0][i]) / 3.0;
        }
    }
    FdJacobian {
        rows,
        cols,
        values,
        steps,
        f0,
        magnitudes,
    }
}

/// A finite-difference Jacobian with an estimate of each entry's own error
/// ([`jacobian_estimated`]), row-major `rows × cols`.
#[derive(Debug, Clone)]
pub struct FdEstimate {
    pub rows: usize,
    pub cols: usize,
    /// Entries `∂f_i/∂x_j` at `i * cols + j`.
    pub values: Vec<f64>,
    /// The estimated absolute error of each entry (truncation and rounding alike: both make
    /// the tableau's neighbouring values differ). With noisy values it is the error's size,
    /// not a bound: use it with a margin.
    pub errors: Vec<f64>,
    /// The first step `h` of each column; the tableau's steps are `h, h/2, …` (and `4h, 2h, …`,
    /// `16h, 8h, …` where the column is tried again from larger steps).
    pub steps: Vec<f64>,
    /// The levels evaluated per column, tries from larger steps included (two evaluations
    /// each).
    pub levels: Vec<usize>,
    /// For each entry, the `(h_k, m)` of the tableau value it is: extrapolated `m` times from
    /// the differences at the steps `2^m h_k, …, 2 h_k, h_k`.
    pub chosen: Vec<(f64, usize)>,
}

impl FdEstimate {
    /// Entry `∂f_i/∂x_j`.
    pub fn get(&self, i: usize, j: usize) -> f64 {
        self.values[i * self.cols + j]
    }

    /// The estimated error of entry `(i, j)`.
    pub fn error(&self, i: usize, j: usize) -> f64 {
        self.errors[i * self.cols + j]
    }
}

/// How many times [`jacobian_estimated`] tries a column again from a first step 4 times larger
/// where rounding keeps entries from their targets.
pub const LARGER_STEPS: usize = 2;

/// The Jacobian of `f: ℝⁿ → ℝ^rows` at `x` from the Richardson tableau of central differences at
/// `h, h/2, …` (`h = step(j, x[j])`), each entry with an estimate of its error (module docs;
/// Ridders' method). Column `j` is refined level by level, two evaluations per level, until
/// every entry's estimated error is at most `target(i, j)` or `levels` levels are done
/// (`levels ≥ 2`; a target of 0 asks for the whole tableau at the first step, one of ∞ leaves
/// the column's depth to the other entries): the steps are chosen per column, as small and as many as its entries
/// need. Each entry is the tableau value of smallest estimated error; its search stops at the
/// level whose highest-order value moved by more than twice that error from the previous
/// level's (rounding has taken over), so that a chance agreement of noisy values at small steps
/// is not taken for accuracy. Where an entry misses its target so, the column is tried again
/// from a first step 4 times larger (at most [`LARGER_STEPS`] times; rounding in a quotient
/// falls as the step grows, and the extrapolation removes the larger truncation), each entry
/// keeping the estimate of smallest error.
pub fn jacobian_estimated(
    mut f: impl FnMut(&[f64], &mut [f64]),
    x: &[f64],
    rows: usize,
    step: impl Fn(usize, f64) -> f64,
    levels: usize,
    target: impl Fn(usize, usize) -> f64,
) -> FdEstimate {
    assert!(
        levels >= 2,
        "a tableau of {levels} levels has no extrapolation"
    );
    let cols = x.len();
    let n = rows * cols;
    let mut out = FdEstimate {
        rows,
        cols,
        values: vec![0.0; n],
        errors: vec![f64::INFINITY; n],
        steps: vec![0.0; cols],
        levels: vec![0; cols],
        chosen: vec![(0.0, 0); n],
    };
    let (mut fp, mut fm) = (vec![0.0; rows], vec![0.0; rows]);
    let mut xs = x.to_vec();
    for j in 0..cols {
        let h = step(j, x[j]);
        assert!(h > 0.0 && h.is_finite(), "step {h} of column {j}");
        out.steps[j] = h;
        for attempt in 0..=LARGER_STEPS {
            // per row: the tableau's last row, whether its search has stopped, and the best
            // error of this attempt
            let mut prev: Vec<Vec<f64>> = vec![Vec::new(); rows];
            let mut done = vec![false; rows];
            let mut best = vec![f64::INFINITY; rows];
            let mut hk = h * 4f64.powi(attempt as i32);
            for k in 0..levels {
                xs[j] = x[j] + hk;
                f(&xs, &mut fp);
                xs[j] = x[j] - hk;
                f(&xs, &mut fm);
                xs[j] = x[j];
                out.levels[j] += 1;
                for i in 0..rows {
                    let d = (fp[i] - fm[i]) / (2.0 * hk);
                    if k == 0 {
                        prev[i] = vec![d];
                        continue;
                    }
                    if done[i] {
                        continue;
                    }
                    let e = i * cols + j;
                    let mut cur = vec![d];
                    let mut four = 1.0;
                    for m in 1..=k {
                        four *= 4.0;
                        let t = (four * cur[m - 1] - prev[i][m - 1]) / (four - 1.0);
                        let err = (t - cur[m - 1]).abs().max((t - prev[i][m - 1]).abs());
                        best[i] = best[i].min(err);
                        if err < out.errors[e] {
                            out.values[e] = t;
                            out.errors[e] = err;
                            out.chosen[e] = (hk, m);
                        }
                        cur.push(t);
                    }
                    if (cur[k] - prev[i][k - 1]).abs() > 2.0 * best[i] {
                        done[i] = true;
                    }
                    prev[i] = cur;
                }
                hk /= 2.0;
                if k >= 1 && (0..rows).all(|i| done[i] || out.errors[i * cols + j] <= target(i, j))
                {
                    break;
                }
            }
            let rounded = (0..rows).any(|i| {
                let t = target(i, j);
                done[i] && t > 0.0 && out.errors[i * cols + j] > t
            });
            if !rounded {
                break;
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
    fn jacobian_is_the_first_extrapolation_of_the_tableau() {
        let f = |x: &[f64], out: &mut [f64]| {
            out[0] = (3.0 * x[0]).sin() * x[1];
            out[1] = x[1].exp() / x[0];
        };
        let x = [0.4, 1.7];
        let a = jacobian(f, &x, 2, relative_step(1e-2, 1.0));
        let b = jacobian_estimated(f, &x, 2, relative_step(1e-2, 1.0), 2, |_, _| 0.0);
        assert_eq!(a.values, b.values);
        assert_eq!(a.steps, b.steps);
        let steps = [b.steps[0], b.steps[1], b.steps[0], b.steps[1]];
        assert!(b
            .chosen
            .iter()
            .zip(&steps)
            .all(|(c, h)| c.1 == 1 && c.0 == h / 2.0));
    }

    /// Near a pole (`1/(x − a)` at a distance 0.05 from `a`, first step 2e-2) the truncation of
    /// the first extrapolation is large; the tableau goes to smaller steps and higher orders,
    /// and its error estimate bounds the true error.
    #[test]
    fn the_estimate_bounds_the_error_near_a_pole() {
        let (a, x0) = (1.0f64, 1.05f64);
        let exact = -1.0 / (x0 - a).powi(2);
        let f = |x: &[f64], out: &mut [f64]| out[0] = 1.0 / (x[0] - a);
        let once = jacobian(f, &[x0], 1, |_, _| 2e-2);
        let est = jacobian_estimated(f, &[x0], 1, |_, _| 2e-2, 6, |_, _| 0.0);
        let (once_err, err) = (
            (once.get(0, 0) - exact).abs(),
            (est.get(0, 0) - exact).abs(),
        );
        assert!(once_err > 1e-3 * exact.abs(), "{once_err:e}");
        assert!(err <= est.error(0, 0), "{err:e} > {:e}", est.error(0, 0));
        assert!(
            est.error(0, 0) < 1e-7 * exact.abs(),
            "{:e}",
            est.error(0, 0)
        );
        assert!(est.chosen[0].1 >= 2, "{:?}", est.chosen);
        assert!(est.chosen[0].0 < 2e-2, "{:?}", est.chosen);
    }

    /// A column stops at the level whose estimate meets its target: a smooth function needs
    /// three levels for 1e-9 (at a first step of 1e-2), the pole of the test above all six.
    #[test]
    fn columns_stop_at_their_targets() {
        let f = |x: &[f64], out: &mut [f64]| out[0] = x[0].exp() + 1.0 / (x[1] - 1.0);
        let mut calls = 0;
        let est = jacobian_estimated(
            |x, out| {
                calls += 1;
                f(x, out)
            },
            &[0.3, 1.05],
            1,
            |_, _| 2e-2,
            6,
            |_, _| 1e-9,
        );
        assert_eq!(est.levels, [3, 6]);
        assert_eq!(calls, 2 * (3 + 6));
        assert!(est.error(0, 0) <= 1e-9);
        assert!((est.get(0, 0) - 0.3f64.exp()).abs() <= est.error(0, 0));
    }

    /// Noise of 1e-9 relative: from a first step of 1e-4 the quotients are noisy to ~1e-5 and
    /// the tableau cannot meet a target of 1e-6; from 4e-4 and 1.6e-3 it can, and does.
    #[test]
    fn rounding_sends_a_column_to_larger_steps() {
        let mut rng = crate::Rng(9);
        let mut noisy = |x: &[f64], out: &mut [f64]| {
            out[0] = x[0].sin() * (1.0 + 1e-9 * (2.0 * rng.uniform() - 1.0));
        };
        let x0 = 0.7f64;
        let est = jacobian_estimated(&mut noisy, &[x0], 1, |_, _| 1e-4, 6, |_, _| 1e-6);
        let err = (est.get(0, 0) - x0.cos()).abs();
        assert!(est.chosen[0].0 > 1e-4, "{:?}", est.chosen);
        assert!(est.error(0, 0) <= 1e-6, "{:e}", est.error(0, 0));
        // with noise the estimate is the error's size, not a bound (a chance agreement of two
        // noisy values makes it smaller): within a factor of 2 here
        assert!(
            err <= 2.0 * est.error(0, 0),
            "{err:e} vs {:e}",
            est.error(0, 0)
        );
    }

    /// With noise of 1e-10 relative on the values (a recomputed eigenvalue's), the error
    /// estimate covers the rounding the small steps bring.
    #[test]
    fn the_estimate_covers_rounding_noise() {
        let mut rng = crate::Rng(5);
        let mut noisy = |x: &[f64], out: &mut [f64]| {
            out[0] = x[0].exp() * (1.0 + 1e-10 * (2.0 * rng.uniform() - 1.0));
        };
        let x0 = 0.3f64;
        let est = jacobian_estimated(&mut noisy, &[x0], 1, |_, _| 1e-3, 8, |_, _| 0.0);
        let err = (est.get(0, 0) - x0.exp()).abs();
        assert!(err <= est.error(0, 0), "{err:e} > {:e}", est.error(0, 0));
        // noise / step ~ 1e-7 at the first step, more at smaller ones: the estimate says so
        assert!(est.error(0, 0) > 1e-9, "{:e}", est.error(0, 0));
        assert!(est.error(0, 0) < 1e-5, "{:e}", est.error(0, 0));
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
