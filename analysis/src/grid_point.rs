//! Result of one point of a map or sweep: the operating points found there with their
//! eigenvalues, or why the analysis failed there, and the summary a map shows of them.

use serde::Serialize;

use crate::ser::ser_f64;
use crate::stability::{least_stable, verdict, Eigen, Verdict};

/// All operating points found at one grid point (empty: none), or why the analysis failed
/// there.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
pub struct GridPoint {
    pub points: Vec<PointSummary>,
    /// Why the analysis of the point failed (a solver that did not converge, a non-finite
    /// evaluation), `None` when it ran. A failed point has no `points`, and it is neither
    /// "no operating point" nor stable: its verdict is unknown.
    pub failed: Option<String>,
}

/// Residual and eigenvalues of one operating point of a grid point (the state is not kept).
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct PointSummary {
    /// Relative residual of Eq. 35.
    #[serde(serialize_with = "ser_f64")]
    pub residual: f64,
    /// One per conjugate pair, least stable first.
    pub eigenvalues: Vec<Eigen>,
    /// The primary operating point of its grid point: `max_real`, `freq_hz`, `unstable` of a
    /// grid point are its values (all points' if none is marked).
    pub primary: bool,
    /// Family of the most unstable mode of a model that declares an instance pair
    /// (`in-phase`, `out-of-phase`, `localized`) at an unstable point; `None` otherwise.
    pub family: Option<&'static str>,
}

/// The per-grid-point summary (the columns of map.csv / sweep.csv).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct GridSummary {
    pub n_operating_points: usize,
    /// Largest real part over the eigenvalues of the primary operating point (of all points
    /// when none is marked primary) (1/s); NaN if none.
    #[serde(serialize_with = "ser_f64")]
    pub max_real: f64,
    /// Frequency of the eigenvalue attaining `max_real` (Hz).
    #[serde(serialize_with = "ser_f64")]
    pub freq_hz: f64,
    /// Damping ratio of that eigenvalue (−).
    #[serde(serialize_with = "ser_f64")]
    pub damping_ratio: f64,
    /// Whether the primary operating point (any point when none is marked) is unstable
    /// ([`crate::stability::verdict`]).
    pub unstable: bool,
    /// Whether, without an unstable point, some point's eigenvalues cannot be classified
    /// ([`Verdict::Undetermined`]): neither "stable" nor "unstable" may be reported.
    pub undetermined: bool,
    /// Largest Eq. 35 residual among the operating points.
    #[serde(serialize_with = "ser_f64")]
    pub max_residual: f64,
    /// Family of the most unstable mode (models with an instance pair); `None` when stable.
    pub family: Option<&'static str>,
    /// The analysis failed at the point ([`GridPoint::failed`] has the reason): no count, no
    /// eigenvalue and no verdict (`unstable` and `undetermined` false).
    pub failed: bool,
}

impl GridPoint {
    /// A point whose analysis failed for `reason`.
    pub fn failed(reason: impl Into<String>) -> GridPoint {
        GridPoint {
            points: Vec::new(),
            failed: Some(reason.into()),
        }
    }

    /// The per-point summary (the columns of map.csv / sweep.csv).
    pub fn summary(&self) -> GridSummary {
        let mut best: Option<Eigen> = None;
        let mut unstable = false;
        let mut undetermined = false;
        let mut max_residual = f64::NAN;
        let mut family = None;
        let any_primary = self.points.iter().any(|p| p.primary);
        for p in &self.points {
            max_residual = if max_residual.is_nan() {
                p.residual
            } else {
                max_residual.max(p.residual)
            };
            if any_primary && !p.primary {
                continue;
            }
            if let Some(i) = least_stable(&p.eigenvalues) {
                let e = p.eigenvalues[i];
                if best.is_none_or(|b| e.re > b.re) {
                    best = Some(e);
                    family = p.family;
                }
            }
            match verdict(&p.eigenvalues) {
                Verdict::Unstable => unstable = true,
                Verdict::Undetermined(_) => undetermined = true,
                Verdict::Stable => {}
            }
        }
        GridSummary {
            n_operating_points: self.points.len(),
            max_real: best.map_or(f64::NAN, |e| e.re),
            freq_hz: best.map_or(f64::NAN, |e| e.freq_hz),
            damping_ratio: best.map_or(f64::NAN, |e| e.damping_ratio),
            unstable,
            undetermined: undetermined && !unstable,
            max_residual,
            family: if unstable { family } else { None },
            failed: self.failed.is_some(),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn gp(eigs: &[(f64, f64)], residual: f64) -> PointSummary {
        PointSummary {
            residual,
            eigenvalues: eigs.iter().map(|&(r, i)| Eigen::new(r, i)).collect(),
            primary: false,
            family: None,
        }
    }

    #[test]
    fn summary_uses_the_primary_point() {
        let mut a = gp(&[(-1.0, 1000.0)], 1e-12);
        a.primary = true;
        let g = GridPoint {
            points: vec![a, gp(&[(5.0, 0.0)], 1e-11)],
            failed: None,
        };
        let s = g.summary();
        assert_eq!(
            (s.n_operating_points, s.max_real, s.unstable),
            (2, -1.0, false)
        );
        assert_eq!(s.max_residual, 1e-11, "residual over all points");
    }

    #[test]
    fn summary_over_several_operating_points() {
        let g = GridPoint {
            points: vec![
                gp(&[(-1.0, 1000.0), (-1.0, -1000.0)], 1e-12),
                gp(&[(2.0, 1200.0)], 1e-10),
            ],
            failed: None,
        };
        let s = g.summary();
        assert_eq!(s.n_operating_points, 2);
        assert_eq!(s.max_real, 2.0);
        assert!((s.freq_hz - 1200.0 / (2.0 * std::f64::consts::PI)).abs() < 1e-12);
        assert!(s.unstable);
        assert_eq!(s.max_residual, 1e-10);
        let empty = GridPoint::default().summary();
        assert_eq!(empty.n_operating_points, 0);
        assert!(empty.max_real.is_nan() && !empty.unstable && !empty.undetermined);
        assert!(!empty.failed);
    }

    #[test]
    fn unclassifiable_eigenvalues_leave_a_grid_point_undetermined() {
        // Regression: λ = +264.8 beside ρ = 8e300 is neither stable nor unstable
        let hidden = gp(&[(264.8, 0.0), (-8e300, 0.0)], 1e-12);
        let s = GridPoint {
            points: vec![hidden.clone()],
            failed: None,
        }
        .summary();
        assert!(s.undetermined && !s.unstable);
        // an unstable point decides the grid point
        let s = GridPoint {
            points: vec![hidden, gp(&[(2.0, 1200.0)], 1e-10)],
            failed: None,
        }
        .summary();
        assert!(s.unstable && !s.undetermined);
    }

    #[test]
    fn a_failed_point_has_no_verdict() {
        let s = GridPoint::failed("eigenvalues: Francis QR did not converge").summary();
        assert!(s.failed && !s.unstable && !s.undetermined);
        assert_eq!(s.n_operating_points, 0);
        assert!(s.max_real.is_nan() && s.freq_hz.is_nan() && s.max_residual.is_nan());
        assert!(
            !GridPoint::default().summary().failed,
            "no operating point is not a failure"
        );
    }
}
