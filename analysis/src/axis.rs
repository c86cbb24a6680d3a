//! Parameter axes of maps, sweeps and ensembles: a parameter name and its values.

use serde::Serialize;
use squeal_runtime::{AxisDefault, ParamSet};

use crate::error::{Error, Ref, Result};
use crate::msg;

/// Largest number of grid points a map, a sweep or an ensemble accepts (bounds the work and
/// memory one call can take; a map point keeps its eigenvalues).
pub const MAX_GRID_POINTS: usize = 1_000_000;

/// The values of one parameter along a map, sweep or ensemble axis, in the parameter's unit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Axis {
    /// Parameter name (a parameter, or the plain name of a per-instance parameter of a composite,
    /// which sets every instance's copy).
    pub name: String,
    pub values: Vec<f64>,
}

impl Axis {
    pub fn new(name: impl Into<String>, values: Vec<f64>) -> Axis {
        Axis {
            name: name.into(),
            values,
        }
    }

    /// `count` linearly spaced values from `start` to `stop`: `start + i·(stop − start)/(count − 1)`
    /// for `i = 0..count`, the last one exactly `stop`; `[start]` when `count == 1`; empty when
    /// `count == 0`.
    pub fn linspace(name: impl Into<String>, start: f64, stop: f64, count: usize) -> Axis {
        let values = match count {
            0 => Vec::new(),
            1 => vec![start],
            _ => {
                let n = (count - 1) as f64;
                (0..count)
                    .map(|i| {
                        if i == count - 1 {
                            stop
                        } else if (stop - start).is_finite() {
                            start + (stop - start) * (i as f64 / n)
                        } else {
                            // the span overflows (e.g. -1e308..1e308): interpolate without it
                            let t = i as f64 / n;
                            start * (1.0 - t) + stop * t
                        }
                    })
                    .collect()
            }
        };
        Axis::new(name, values)
    }

    /// The axis a model declares (`analysis { map = ...; sweep = ...; }`).
    pub fn from_default(d: &AxisDefault) -> Axis {
        Axis::linspace(d.name, d.start, d.stop, d.count)
    }

    pub fn len(&self) -> usize {
        self.values.len()
    }

    pub fn is_empty(&self) -> bool {
        self.values.is_empty()
    }

    /// Check the axis given as `input` against parameter set `P`: a known parameter, at least one
    /// value, every value finite, at most [`MAX_GRID_POINTS`] values.
    pub fn check<P: ParamSet>(&self, input: Ref) -> Result<()> {
        crate::params::check_name::<P>(&self.name, input)?;
        if self.values.is_empty() {
            return Err(Error::request(msg![input, ": no values"]));
        }
        if let Some(v) = self.values.iter().find(|v| !v.is_finite()) {
            return Err(Error::request(msg![
                input,
                format!(": value {v} of `{}` is not finite", self.name)
            ]));
        }
        if self.values.len() > MAX_GRID_POINTS {
            return Err(Error::request(msg![
                input,
                format!(": too many values (at most {MAX_GRID_POINTS})")
            ]));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn linspace_ends_exactly_and_handles_short_axes() {
        let a = Axis::linspace("P_net", 100.0, 3000.0, 30);
        assert_eq!(a.len(), 30);
        assert_eq!((a.values[0], a.values[29]), (100.0, 3000.0));
        assert!((a.values[1] - 200.0).abs() < 1e-12);
        assert_eq!(Axis::linspace("a", 5.0, 9.0, 1).values, [5.0]);
        assert_eq!(Axis::linspace("a", 3.0, 1.0, 3).values, [3.0, 2.0, 1.0]);
        assert!(Axis::linspace("a", 3.0, 1.0, 0).is_empty());
        let d = AxisDefault {
            name: "mu_brk",
            start: 0.1,
            stop: 0.7,
            count: 7,
        };
        let a = Axis::from_default(&d);
        for (v, e) in a.values.iter().zip([0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7]) {
            assert!((v - e).abs() < 1e-15, "{v} vs {e}");
        }
    }

    #[test]
    fn linspace_of_a_span_beyond_f64_is_finite() {
        // issue 9: `map --x d_e=-1e308:1e308:3` reported the grid point d_e=NaN
        let a = Axis::linspace("d_e", -1e308, 1e308, 3);
        assert_eq!(a.values, [-1e308, 0.0, 1e308]);
        let a = Axis::linspace("d_e", f64::MAX, -f64::MAX, 5);
        assert!(a.values.iter().all(|v| v.is_finite()), "{:?}", a.values);
        assert!(a.values.windows(2).all(|w| w[1] < w[0]), "{:?}", a.values);
    }
}
