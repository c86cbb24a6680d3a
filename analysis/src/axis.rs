//! Parameter axes of maps, sweeps and ensembles: a parameter name and its values ([`Axis`]),
//! and the linear axis a front end or a model describes before its values exist
//! ([`Linspace`], `NAME=START:STOP:COUNT`). Every count is checked against its bound
//! ([`MAX_GRID_POINTS`], for a map the product of both) before any value is made.

use std::fmt;

use serde::Serialize;
use squeal_runtime::{AxisDefault, ParamSet};

use crate::error::{Error, Ref, Result};
use crate::msg;
use crate::params::Assignment;
use crate::ser::number_text;
use squeal_input::params::schema;

/// Largest number of grid points a map, a sweep or an ensemble accepts (bounds the work and
/// memory one call can take; a map point keeps its eigenvalues).
pub const MAX_GRID_POINTS: usize = 1_000_000;

/// The values of one parameter along a map, sweep or ensemble axis, in the parameter's unit.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Axis {
    /// Parameter name (a parameter, a family — every element —, or the plain name of a
    /// per-instance parameter of a composite, which sets every instance's copy).
    pub name: String,
    pub values: Vec<f64>,
}

/// `count` linearly spaced values of parameter `name` from `start` to `stop` (inclusive), as
/// written `NAME=START:STOP:COUNT`: what a front end parses, what a model declares
/// ([`AxisDefault`]), what the stamp of a result records. [`Linspace::axis`] makes the values,
/// after checking the count.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Linspace {
    pub name: String,
    pub start: f64,
    pub stop: f64,
    /// As given (any `u64`): checked by [`Linspace::axis`], never trusted before.
    pub count: u64,
}

impl Linspace {
    pub fn new(name: impl Into<String>, start: f64, stop: f64, count: u64) -> Linspace {
        Linspace {
            name: name.into(),
            start,
            stop,
            count,
        }
    }

    /// The axis a model declares (`analysis { map = ...; sweep = ...; }`).
    pub fn from_default(d: &AxisDefault) -> Linspace {
        Linspace::new(d.name, d.start, d.stop, d.count as u64)
    }

    /// The axis given as `input`: its count checked ([`check_count`]), then its values
    /// ([`Axis::linspace`]).
    pub fn axis(&self, input: Ref) -> Result<Axis> {
        let n = check_count(self.count, input)?;
        Ok(Axis::linspace(self.name.clone(), self.start, self.stop, n))
    }
}

impl fmt::Display for Linspace {
    /// `NAME=START:STOP:COUNT`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(
            f,
            "{}={}:{}:{}",
            self.name,
            number_text(self.start),
            number_text(self.stop),
            self.count
        )
    }
}

/// A count of values given as `input`: from 1 to [`MAX_GRID_POINTS`].
pub fn check_count(count: u64, input: Ref) -> Result<usize> {
    if count == 0 {
        return Err(Error::request(msg![
            input,
            ": count `0` must be an integer ≥ 1"
        ]));
    }
    match usize::try_from(count) {
        Ok(n) if n <= MAX_GRID_POINTS => Ok(n),
        _ => Err(Error::request(msg![
            input,
            format!(": too many values, {count} (at most {MAX_GRID_POINTS})")
        ])),
    }
}

/// A map grid of `nx × ny` points: at most [`MAX_GRID_POINTS`].
pub fn check_grid(nx: u64, ny: u64) -> Result<()> {
    if nx
        .checked_mul(ny)
        .is_none_or(|n| n > MAX_GRID_POINTS as u64)
    {
        return Err(Error::request(msg![
            Ref::X,
            " × ",
            Ref::Y,
            format!(": grid too large (at most {MAX_GRID_POINTS} points)")
        ]));
    }
    Ok(())
}

/// The two axes of a map from their linear descriptions: each count and their product
/// checked, then the values made.
pub fn grid(x: &Linspace, y: &Linspace) -> Result<[Axis; 2]> {
    check_count(x.count, Ref::X)?;
    check_count(y.count, Ref::Y)?;
    check_grid(x.count, y.count)?;
    Ok([x.axis(Ref::X)?, y.axis(Ref::Y)?])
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
    /// `count == 0`. The count is the caller's to bound ([`Linspace::axis`] checks it).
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

    /// The parameters the axis given as `input` sets in `P`, after checking it: a known
    /// parameter, at least one value and at most [`MAX_GRID_POINTS`], every value finite.
    pub fn targets<P: ParamSet>(&self, input: Ref) -> Result<Vec<&'static str>> {
        let targets = crate::params::targets::<P>(&self.name, msg![input])?;
        if self.values.is_empty() {
            return Err(Error::request(msg![input, ": no values"]));
        }
        if let Some(v) = self.values.iter().find(|v| !v.is_finite()) {
            return Err(Error::request(msg![
                input,
                format!(
                    ": value {v} of `{}` is not finite",
                    squeal_input::echo(&self.name)
                )
            ]));
        }
        check_count(self.values.len() as u64, input)?;
        Ok(targets)
    }

    /// Check the axis given as `input` against parameter set `P` ([`Axis::targets`]).
    pub fn check<P: ParamSet>(&self, input: Ref) -> Result<()> {
        self.targets::<P>(input).map(|_| ())
    }
}

/// A parameter both lists set.
fn overlap<'a>(a: &[&'a str], b: &[&'a str]) -> Option<&'a str> {
    a.iter().find(|n| b.contains(n)).copied()
}

/// Check two axes of one grid (a map's `x` and `y`) against `P`: each valid ([`Axis::targets`]),
/// the grid bounded ([`check_grid`]), and no parameter set by both (an axis over `K1` and one
/// over `K1[3]`, or over `d_e` and `fore.d_e`, would leave one of them without effect).
pub fn check_pair<P: ParamSet>(x: &Axis, y: &Axis) -> Result<()> {
    check_grid(x.len() as u64, y.len() as u64)?;
    let tx = x.targets::<P>(Ref::X)?;
    let ty = y.targets::<P>(Ref::Y)?;
    if tx == ty {
        return Err(Error::request(msg![
            Ref::X,
            " and ",
            Ref::Y,
            " sweep the same parameter; choose two different ones"
        ]));
    }
    if let Some(p) = overlap(&tx, &ty) {
        return Err(Error::request(msg![
            Ref::X,
            " and ",
            Ref::Y,
            format!(
                " both set `{p}`, so one of them would have no effect there; choose axes over parameters that do not overlap"
            )
        ]));
    }
    Ok(())
}

/// Check axes (each with the input it is given as) against assignments applied before them (the
/// CLI's `--set`): an assignment to a parameter an axis sets would have no effect, since the
/// axis replaces the value at every point. Unknown names are left to the resolution that
/// applies the assignments.
pub fn check_against<P: ParamSet>(axes: &[(Ref, &Axis)], sets: &[Assignment]) -> Result<()> {
    let s = schema::<P>();
    for (input, axis) in axes {
        let Some(ta) = s.target(&axis.name) else {
            continue;
        };
        for a in sets {
            let Some(t) = s.target(&a.name) else {
                continue;
            };
            if let Some(p) = ta.overlap(&t) {
                return Err(Error::request(msg![*input, " and "].then(a.cite()).then(msg![
                    format!(
                        " both set `{p}`: the axis replaces that value at every point, so the assignment would have no effect; drop one of them"
                    )
                ])));
            }
        }
    }
    Ok(())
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
        assert_eq!(Linspace::from_default(&d).axis(Ref::Y).unwrap(), a);
        assert_eq!(Linspace::from_default(&d).to_string(), "mu_brk=0.1:0.7:7");
    }

    #[test]
    fn linspace_of_a_span_beyond_f64_is_finite() {
        // Regression: `map --x d_e=-1e308:1e308:3` reported the grid point d_e=NaN
        let a = Axis::linspace("d_e", -1e308, 1e308, 3);
        assert_eq!(a.values, [-1e308, 0.0, 1e308]);
        let a = Axis::linspace("d_e", f64::MAX, -f64::MAX, 5);
        assert!(a.values.iter().all(|v| v.is_finite()), "{:?}", a.values);
        assert!(a.values.windows(2).all(|w| w[1] < w[0]), "{:?}", a.values);
    }

    /// `map --x P_net=100:3000:18446744073709551615` panicked with "capacity overflow", and
    /// counts of 1e9 built an 8 GB axis before "grid too large": every count is checked, and a
    /// grid's product, before a value is made.
    #[test]
    fn counts_are_bounded_before_values_are_made() {
        let huge = Linspace::new("P_net", 100.0, 3000.0, u64::MAX);
        let e = huge.axis(Ref::X).unwrap_err();
        assert!(matches!(e, Error::Request(_)));
        assert_eq!(
            e.to_string(),
            "x: too many values, 18446744073709551615 (at most 1000000)"
        );
        let y = Linspace::new("mu_brk", 0.1, 0.7, 3);
        assert!(grid(&huge, &y).is_err());
        let big = Linspace::new("P_net", 100.0, 3000.0, 1_000_000_000);
        assert!(grid(&big, &y).unwrap_err().to_string().contains("too many"));
        let (a, b) = (
            Linspace::new("P_net", 1.0, 2.0, 2000),
            Linspace::new("mu_brk", 1.0, 2.0, 2000),
        );
        assert_eq!(
            grid(&a, &b).unwrap_err().to_string(),
            "x × y: grid too large (at most 1000000 points)"
        );
        assert!(check_grid(u64::MAX, u64::MAX).is_err(), "no overflow");
        assert!(Linspace::new("a", 0.0, 1.0, 0).axis(Ref::Param).is_err());
        assert_eq!(
            grid(&y, &Linspace::new("P_net", 1.0, 2.0, 5)).unwrap()[1].len(),
            5
        );
    }

    /// `map --model multi_stage --x K1[3]=… --y K1=…` and `--x fore.d_e=… --y d_e=…` exited 0
    /// with one axis without effect, and so did `--set P_net=… --x P_net=…`: axes whose
    /// parameters overlap, and an assignment to a parameter an axis sets, are refused naming
    /// both.
    #[test]
    fn overlapping_axes_and_assignments_are_refused() {
        use squeal_models::{MultiStage, WheelPair};
        use squeal_runtime::Model;
        type P<M> = <M as Model>::Params;
        let a = |n: &str| Axis::linspace(n, 1.0, 2.0, 2);
        let e = check_pair::<P<MultiStage>>(&a("K1[3]"), &a("K1")).unwrap_err();
        assert!(matches!(e, Error::Request(_)));
        assert!(e.to_string().starts_with("x and y both set `K1[3]`"), "{e}");
        let e = check_pair::<P<WheelPair>>(&a("fore.d_e"), &a("d_e")).unwrap_err();
        assert!(e.to_string().contains("both set `fore.d_e`"), "{e}");
        let e = check_pair::<P<WheelPair>>(&a("d_e"), &a("d_e")).unwrap_err();
        assert!(e.to_string().contains("sweep the same parameter"), "{e}");
        assert!(check_pair::<P<WheelPair>>(&a("fore.d_e"), &a("aft.d_e")).is_ok());
        assert!(check_pair::<P<MultiStage>>(&a("K1[3]"), &a("K1[4]")).is_ok());
        let axes = [(Ref::Param, &a("d_e"))];
        let e = check_against::<P<WheelPair>>(&axes, &[Assignment::number("aft.d_e", 7.0)])
            .unwrap_err();
        assert_eq!(
            e.to_string(),
            "param and set `aft.d_e=7` both set `aft.d_e`: the axis replaces that value at every point, so the assignment would have no effect; drop one of them"
        );
        assert!(check_against::<P<WheelPair>>(&axes, &[Assignment::number("P_net", 1.0)]).is_ok());
        assert!(check_against::<P<WheelPair>>(&axes, &[Assignment::number("nope", 1.0)]).is_ok());
    }
}
