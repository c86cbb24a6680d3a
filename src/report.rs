//! Plain result types that the numerical layer hands to the CLI, and the tables, JSON bodies
//! and plot data derived from them. Nothing here computes physics: eigenvalues, residuals and
//! time histories come from the runtime; this module only summarizes and formats them.

use serde::Serialize;

use crate::output::{ser_f64, Cell, CsvTable};
use crate::plot;
use crate::spec::RangeSpec;

/// Relative tolerance for deciding instability: a real part counts as positive only above
/// `STABILITY_REL_TOL · max|λ|` (zero real parts come out as ±1e-12·ρ, DESIGN.md).
pub const STABILITY_REL_TOL: f64 = 1e-9;

/// One eigenvalue λ = re + i·im of the state matrix (Eq. 39).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Eigen {
    /// Real part (1/s); > 0 means growth.
    #[serde(serialize_with = "ser_f64")]
    pub re: f64,
    /// Imaginary part (rad/s).
    #[serde(serialize_with = "ser_f64")]
    pub im: f64,
    /// Frequency |im| / 2π (Hz).
    #[serde(serialize_with = "ser_f64")]
    pub freq_hz: f64,
    /// Damping ratio ζ = −re / |λ| (−); negative for unstable modes, NaN (null) for λ = 0.
    #[serde(serialize_with = "ser_f64")]
    pub damping_ratio: f64,
}

impl Eigen {
    /// From real part (1/s) and imaginary part (rad/s).
    pub fn new(re: f64, im: f64) -> Eigen {
        let mag = re.hypot(im);
        Eigen {
            re,
            im,
            freq_hz: im.abs() / (2.0 * std::f64::consts::PI),
            damping_ratio: if mag > 0.0 { -re / mag } else { f64::NAN },
        }
    }
    /// Whether this is (the upper member of) an oscillatory pair: im > 0.
    pub fn is_oscillatory(&self) -> bool {
        self.im > 0.0
    }
}

/// Index of the least stable eigenvalue (largest real part; among equal real parts the one
/// with im ≥ 0). `None` for an empty or all-NaN set.
pub fn least_stable(eigs: &[Eigen]) -> Option<usize> {
    eigs.iter()
        .enumerate()
        .filter(|(_, e)| e.re.is_finite())
        .max_by(|a, b| {
            a.1.re
                .total_cmp(&b.1.re)
                .then((a.1.im >= 0.0).cmp(&(b.1.im >= 0.0)))
        })
        .map(|(i, _)| i)
}

/// Whether any eigenvalue has a real part above the relative tolerance.
pub fn is_unstable(eigs: &[Eigen]) -> bool {
    let rho = eigs.iter().map(|e| e.re.hypot(e.im)).fold(0.0, f64::max);
    eigs.iter().any(|e| e.re > STABILITY_REL_TOL * rho)
}

/// One steady-state operating point (Eq. 35) with its linearization's eigenvalues.
#[derive(Debug, Clone, PartialEq)]
pub struct OperatingPoint {
    /// State values by name, in state order (`q`, `q̇` as `<name>_dot`, `z`).
    pub state: Vec<(String, f64)>,
    /// Residual norm of Eq. 35 at the solution.
    pub residual: f64,
    /// All eigenvalues of the state matrix.
    pub eigenvalues: Vec<Eigen>,
    /// Named derived quantities (F_rod, F_n, …) at the point, may be empty.
    pub outputs: Vec<(String, f64)>,
    /// Contact compressive over the whole annulus (or the model has no contact).
    pub compressive: bool,
    /// Smallest local compression `a − R_o|b|` over the contact patches (in); `None` without
    /// contacts.
    pub min_contact_compression: Option<f64>,
    /// The primary operating point (ERRATA.md: compressive, smallest |b|, smallest slip).
    pub primary: bool,
}

/// Summary of one grid point of a map or sweep: all operating points found there.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct GridPoint {
    /// Residual and eigenvalues of each operating point found (empty: none found).
    pub points: Vec<PointSummary>,
}

/// Residual and eigenvalues of one operating point (the state is not kept for maps).
#[derive(Debug, Clone, PartialEq)]
pub struct PointSummary {
    pub residual: f64,
    pub eigenvalues: Vec<Eigen>,
    /// The primary operating point of its grid point: `max_real`, `freq_hz`, `unstable` of a
    /// grid point are its values (all points' if none is marked).
    pub primary: bool,
    /// Family of the most unstable mode of a two-instance model (`in-phase`, `out-of-phase`,
    /// `localized`) at an unstable point; `None` otherwise.
    pub family: Option<&'static str>,
}

impl From<&OperatingPoint> for PointSummary {
    fn from(p: &OperatingPoint) -> Self {
        PointSummary {
            residual: p.residual,
            eigenvalues: p.eigenvalues.clone(),
            primary: p.primary,
            family: None,
        }
    }
}

/// The per-grid-point columns of map.csv / sweep.csv.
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
    /// (relative tolerance, [`is_unstable`]).
    pub unstable: bool,
    /// Largest Eq. 35 residual among the operating points.
    #[serde(serialize_with = "ser_f64")]
    pub max_residual: f64,
    /// Family of the most unstable mode for a fore/aft pair model (`in-phase`,
    /// `out-of-phase`, `localized`); empty when stable or for single-instance models.
    pub family: Option<&'static str>,
}

impl GridPoint {
    pub fn summary(&self) -> GridSummary {
        let mut best: Option<Eigen> = None;
        let mut unstable = false;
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
            unstable |= is_unstable(&p.eigenvalues);
        }
        GridSummary {
            n_operating_points: self.points.len(),
            max_real: best.map_or(f64::NAN, |e| e.re),
            freq_hz: best.map_or(f64::NAN, |e| e.freq_hz),
            damping_ratio: best.map_or(f64::NAN, |e| e.damping_ratio),
            unstable,
            max_residual,
            family: if unstable { family } else { None },
        }
    }
}

const SUMMARY_COLUMNS: [&str; 7] = [
    "n_operating_points",
    "max_real",
    "freq_hz",
    "damping_ratio",
    "unstable",
    "max_residual",
    "family",
];

fn summary_cells(s: &GridSummary) -> Vec<Cell> {
    vec![
        s.n_operating_points.into(),
        s.max_real.into(),
        s.freq_hz.into(),
        s.damping_ratio.into(),
        s.unstable.into(),
        s.max_residual.into(),
        s.family.unwrap_or("").into(),
    ]
}

/// A finished 2-D map: axes and the grid points in row-major order `k = iy * nx + ix`.
#[derive(Debug, Clone, PartialEq)]
pub struct MapResult {
    pub x: RangeSpec,
    pub y: RangeSpec,
    pub points: Vec<GridPoint>,
}

impl MapResult {
    /// map.csv: columns `<x name>, <y name>, n_operating_points, max_real, freq_hz,
    /// damping_ratio, unstable, max_residual`, one row per grid point, x fastest.
    pub fn csv(&self) -> CsvTable {
        let mut t = CsvTable::new(
            [self.x.name.as_str(), self.y.name.as_str()]
                .into_iter()
                .chain(SUMMARY_COLUMNS),
        );
        let xs = self.x.values();
        let ys = self.y.values();
        for (k, p) in self.points.iter().enumerate() {
            let (ix, iy) = (k % xs.len(), k / xs.len());
            let mut row = vec![xs[ix].into(), ys[iy].into()];
            row.extend(summary_cells(&p.summary()));
            t.push(row).expect("row matches header");
        }
        t
    }

    /// The `grid` object of the stamp.
    pub fn grid_json(&self) -> serde_json::Value {
        serde_json::json!({ "x": self.x.to_json(), "y": self.y.to_json() })
    }

    /// Data for [`plot::stability_map`]; `units` maps a parameter name to its unit.
    pub fn plot_data(&self, model: &str, units: &dyn Fn(&str) -> String) -> plot::StabilityMap {
        let s: Vec<GridSummary> = self.points.iter().map(GridPoint::summary).collect();
        plot::StabilityMap {
            title: format!(
                "{model}: stability map, max Re λ over {} × {}",
                self.x.name, self.y.name
            ),
            x: plot::Axis::new(self.x.name.clone(), units(&self.x.name)),
            y: plot::Axis::new(self.y.name.clone(), units(&self.y.name)),
            xs: self.x.values(),
            ys: self.y.values(),
            max_real: s.iter().map(|s| s.max_real).collect(),
            freq_hz: s.iter().map(|s| s.freq_hz).collect(),
            family: if s.iter().any(|s| s.family.is_some()) {
                s.iter().map(|s| s.family).collect()
            } else {
                Vec::new()
            },
        }
    }

    /// Counts for messages and map.json: (grid points, with an operating point, unstable).
    pub fn counts(&self) -> (usize, usize, usize) {
        let s: Vec<GridSummary> = self.points.iter().map(GridPoint::summary).collect();
        (
            s.len(),
            s.iter().filter(|s| s.n_operating_points > 0).count(),
            s.iter().filter(|s| s.unstable).count(),
        )
    }
}

/// A finished one-parameter sweep.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepResult {
    pub param: RangeSpec,
    pub points: Vec<GridPoint>,
}

impl SweepResult {
    /// sweep.csv: `<param>, n_operating_points, max_real, freq_hz, damping_ratio, unstable,
    /// max_residual`, one row per value.
    pub fn csv(&self) -> CsvTable {
        let mut t = CsvTable::new(std::iter::once(self.param.name.as_str()).chain(SUMMARY_COLUMNS));
        for (v, p) in self.param.values().iter().zip(&self.points) {
            let mut row = vec![(*v).into()];
            row.extend(summary_cells(&p.summary()));
            t.push(row).expect("row matches header");
        }
        t
    }

    /// eigenvalues.csv: one row per eigenvalue: `<param>, operating_point, re, im, freq_hz,
    /// damping_ratio` (operating_point indexes the points found at that value, from 0).
    pub fn eigen_csv(&self) -> CsvTable {
        let mut t = CsvTable::new([
            self.param.name.as_str(),
            "operating_point",
            "re",
            "im",
            "freq_hz",
            "damping_ratio",
        ]);
        for (v, p) in self.param.values().iter().zip(&self.points) {
            for (j, op) in p.points.iter().enumerate() {
                for e in &op.eigenvalues {
                    t.push(vec![
                        (*v).into(),
                        j.into(),
                        e.re.into(),
                        e.im.into(),
                        e.freq_hz.into(),
                        e.damping_ratio.into(),
                    ])
                    .expect("row matches header");
                }
            }
        }
        t
    }

    pub fn grid_json(&self) -> serde_json::Value {
        serde_json::json!({ "param": self.param.to_json() })
    }

    /// Data for [`plot::root_locus`]: every eigenvalue with im ≥ 0 of every operating point.
    pub fn plot_data(&self, model: &str, unit: &str, max_freq_hz: Option<f64>) -> plot::RootLocus {
        plot::RootLocus {
            title: format!("{model}: root locus over {}", self.param.name),
            param: plot::Axis::new(self.param.name.clone(), unit),
            values: self.param.values(),
            eigenvalues: self
                .points
                .iter()
                .map(|p| {
                    p.points
                        .iter()
                        .flat_map(|op| op.eigenvalues.iter())
                        .filter(|e| e.im >= 0.0)
                        .map(|e| (e.re, e.freq_hz))
                        .collect()
                })
                .collect(),
            max_freq_hz,
        }
    }
}

/// One mode: eigenvalue and eigenvector components per DOF.
#[derive(Debug, Clone, PartialEq)]
pub struct Mode {
    pub eigen: Eigen,
    /// Complex eigenvector component `(re, im)` for each DOF of [`ModesResult::dofs`].
    pub shape: Vec<(f64, f64)>,
    /// Share of the mode's kinetic energy `m_i |v_i|² / Σ_j m_j |v_j|²` per DOF (0 for
    /// first-order states), unit-consistent across translations and rotations; empty when
    /// unknown. Names the dominant DOFs.
    pub energy: Vec<f64>,
    /// Mode family of a model with two instances (fore/aft wheel pair), else `None`.
    pub family: Option<ModeFamily>,
}

/// In-phase / out-of-phase classification of a mode of a two-instance model (issue 5),
/// from `squeal_runtime::family`.
#[derive(Debug, Clone, PartialEq)]
pub struct ModeFamily {
    /// `in-phase`, `out-of-phase` or `PREFIX-only`.
    pub label: String,
    /// Phase of the second brake's θ_s relative to the first's (deg).
    pub theta_phase_deg: f64,
    /// Centre-lug load amplitude |F̂_rod,fore + F̂_rod,aft| per unit mode amplitude (lb), with
    /// the mode scaled so its largest displacement component is 1.
    pub lug_load: Option<f64>,
    /// `lug_load / (|F̂_rod,fore| + |F̂_rod,aft|)`: 1 when the rod loads add, 0 when they cancel.
    pub lug_ratio: Option<f64>,
}

/// Modes at one operating point.
#[derive(Debug, Clone, PartialEq)]
pub struct ModesResult {
    /// DOF names and units, in the order of [`Mode::shape`].
    pub dofs: Vec<(String, String)>,
    pub point: OperatingPoint,
    pub modes: Vec<Mode>,
    /// How the shapes are normalized (e.g. per DOF kind), printed with the table.
    pub normalization: String,
}

impl ModesResult {
    /// The oscillatory modes (im > 0), least stable first, at most `count`.
    pub fn selected(&self, count: usize) -> Vec<&Mode> {
        let mut m: Vec<&Mode> = self
            .modes
            .iter()
            .filter(|m| m.eigen.is_oscillatory())
            .collect();
        m.sort_by(|a, b| b.eigen.re.total_cmp(&a.eigen.re));
        m.truncate(count);
        m
    }
}

/// A finished time integration (`squeal simulate`), or an ensemble of them. The time history
/// itself was streamed to `time_history.csv` while integrating; only the plotted series
/// (decimated to at most `simulation::MAX_PLOT_POINTS` points) are kept here.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Simulation {
    /// Names and units of the time-history columns after `t`.
    pub columns: Vec<(String, String)>,
    /// Times (s) of the plotted points.
    pub t: Vec<f64>,
    /// Plotted series, each sampled at `t`; the analysed signal (rod load) first.
    pub series: Vec<plot::Series>,
    /// Spectrum of the analysed signal (normally the rod load F_rod).
    pub spectrum: SpectrumData,
    pub summary: SimSummary,
    /// Warnings for stderr (e.g. a time step too long for the highest natural frequency).
    pub warnings: Vec<String>,
    /// `"rk4"` or `"dopri"`.
    pub method: String,
    /// How the initial state was formed (JSON object for the summary).
    pub start: serde_json::Value,
    /// Initial state, name → value (DOFs, `<dof>_dot` rates, first-order states).
    pub initial_state: Vec<(String, f64)>,
    /// Ensemble members (empty for a single run).
    pub ensemble: Vec<EnsembleMember>,
}

/// Amplitude spectrum of one signal.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct SpectrumData {
    /// Name and unit of the analysed signal.
    pub signal: String,
    pub unit: String,
    /// Frequencies (Hz) of the bins.
    pub freq_hz: Vec<f64>,
    /// One-sided amplitude per bin (unit of the signal; Hann window, coherent-gain corrected).
    pub amplitude: Vec<f64>,
}

/// A settled periodic oscillation of the analysed signal.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct LimitCycleInfo {
    /// Amplitude (half peak-to-peak; lb for the rod load).
    #[serde(serialize_with = "ser_f64")]
    pub amplitude: f64,
    /// Fundamental frequency (Hz).
    #[serde(serialize_with = "ser_f64")]
    pub freq_hz: f64,
    /// Centre (mean over the last half of the record; lb for the rod load).
    #[serde(serialize_with = "ser_f64")]
    pub mean: f64,
    /// Time (s) from which every cycle amplitude stays within 1 % of `amplitude`.
    #[serde(serialize_with = "ser_f64")]
    pub t_settled: f64,
}

/// The `squeal simulate --json` summary (also `simulate.json`). Non-finite numbers are `null`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimSummary {
    /// Exponential growth rate σ of the analysed signal's envelope (1/s); < 0 decays.
    #[serde(serialize_with = "ser_f64")]
    pub growth_rate: f64,
    /// R² of the log-linear envelope fit (−).
    #[serde(serialize_with = "ser_f64")]
    pub growth_r_squared: f64,
    /// Window (s) of the envelope fit.
    pub growth_fit_window: Option<(f64, f64)>,
    /// Dominant frequency of the analysed signal's spectrum (Hz).
    #[serde(serialize_with = "ser_f64")]
    pub dominant_freq_hz: f64,
    /// Half the peak-to-peak range of the rod load over the final part of the run (lb); for a
    /// model without `F_rod`, of the analysed signal (`spectrum_signal`, its unit).
    #[serde(serialize_with = "ser_f64")]
    pub rod_load_amplitude: f64,
    /// The settled limit cycle, or `null`.
    pub limit_cycle: Option<LimitCycleInfo>,
    /// First time (s) at which the contact stress became tensile somewhere on the annulus
    /// (`min_contact_compression < 0`), or `null`.
    pub rim_separation: Option<f64>,
    /// Why the integration stopped early (non-finite state: time and DOF), or `null`.
    pub stopped: Option<String>,
    /// Time reached (s).
    #[serde(serialize_with = "ser_f64")]
    pub t_reached: f64,
    /// Integration steps taken (accepted steps for DOPRI).
    pub steps: u64,
    /// Rows written to time_history.csv.
    pub rows: u64,
    /// Decimation of the time history (every `every`-th step).
    pub every: u64,
    /// Sample interval of the analysed signal (s).
    #[serde(serialize_with = "ser_f64")]
    pub signal_dt: f64,
    /// Samples of the analysed signal used for the spectrum and envelope.
    pub signal_samples: u64,
    /// Re λ of the most unstable eigenvalue at the operating point (1/s).
    #[serde(serialize_with = "ser_f64")]
    pub linear_growth_rate: f64,
    /// |Im λ|/2π of that eigenvalue (Hz).
    #[serde(serialize_with = "ser_f64")]
    pub linear_freq_hz: f64,
    /// Highest natural frequency max|λ|/2π of the linearized system (Hz).
    #[serde(serialize_with = "ser_f64")]
    pub max_natural_freq_hz: f64,
    /// Whether the operating point is linearly unstable (`null` without one).
    pub linearly_unstable: Option<bool>,
    /// Post-processing steps that could not be done, and why.
    pub notes: Vec<String>,
}

impl SimSummary {
    /// A summary with every number undefined (NaN → null) and nothing detected.
    pub fn empty() -> SimSummary {
        SimSummary {
            growth_rate: f64::NAN,
            growth_r_squared: f64::NAN,
            growth_fit_window: None,
            dominant_freq_hz: f64::NAN,
            rod_load_amplitude: f64::NAN,
            limit_cycle: None,
            rim_separation: None,
            stopped: None,
            t_reached: f64::NAN,
            steps: 0,
            rows: 0,
            every: 0,
            signal_dt: f64::NAN,
            signal_samples: 0,
            linear_growth_rate: f64::NAN,
            linear_freq_hz: f64::NAN,
            max_natural_freq_hz: f64::NAN,
            linearly_unstable: None,
            notes: Vec::new(),
        }
    }
}

impl Default for SimSummary {
    fn default() -> Self {
        SimSummary::empty()
    }
}

/// One member of a `squeal simulate --ensemble` run.
#[derive(Debug, Clone, PartialEq)]
pub struct EnsembleMember {
    /// Value of the ensemble parameter.
    pub value: f64,
    /// Summary of the run (`None` if it could not start).
    pub summary: Option<SimSummary>,
    /// Why the run failed or stopped early.
    pub error: Option<String>,
}

impl Simulation {
    /// spectrum.csv: `freq_hz, amplitude` for the bins up to `f_max` Hz.
    pub fn spectrum_csv(&self, f_max: f64) -> CsvTable {
        let mut t = CsvTable::new(["freq_hz", "amplitude"]);
        for (f, a) in self.spectrum.freq_hz.iter().zip(&self.spectrum.amplitude) {
            if *f > f_max {
                break;
            }
            t.push(vec![(*f).into(), (*a).into()])
                .expect("row matches header");
        }
        t
    }

    /// ensemble.csv: the parameter, then growth rate (1/s), dominant frequency (Hz), rod-load
    /// amplitude (lb), limit-cycle amplitude / frequency / mean (empty when none), rim
    /// separation time (s, empty when none), linear Re λ (1/s) and frequency (Hz), error.
    pub fn ensemble_csv(&self, param: &str) -> CsvTable {
        let mut t = CsvTable::new([
            param,
            "growth_rate",
            "dominant_freq_hz",
            "rod_load_amplitude",
            "limit_cycle_amplitude",
            "limit_cycle_freq_hz",
            "limit_cycle_mean",
            "rim_separation",
            "linear_growth_rate",
            "linear_freq_hz",
            "error",
        ]);
        for m in &self.ensemble {
            let s = m.summary.clone().unwrap_or_default();
            let lc = s.limit_cycle;
            t.push(vec![
                m.value.into(),
                s.growth_rate.into(),
                s.dominant_freq_hz.into(),
                s.rod_load_amplitude.into(),
                lc.map(|c| c.amplitude).into(),
                lc.map(|c| c.freq_hz).into(),
                lc.map(|c| c.mean).into(),
                s.rim_separation.into(),
                s.linear_growth_rate.into(),
                s.linear_freq_hz.into(),
                m.error.as_deref().map_or(Cell::Empty, Cell::from),
            ])
            .expect("row matches header");
        }
        t
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spec::parse_range;

    #[test]
    fn eigen_derived_quantities() {
        let e = Eigen::new(-3.0, 4.0);
        assert!((e.freq_hz - 4.0 / (2.0 * std::f64::consts::PI)).abs() < 1e-15);
        assert!((e.damping_ratio - 0.6).abs() < 1e-15);
        assert!(Eigen::new(0.0, 0.0).damping_ratio.is_nan());
        let j = serde_json::to_value(Eigen::new(0.0, 0.0)).unwrap();
        assert!(j["damping_ratio"].is_null());
        assert_eq!(j["re"], 0.0);
    }

    #[test]
    fn stability_uses_relative_tolerance() {
        let big = Eigen::new(-10.0, 1e6);
        assert!(!is_unstable(&[big, Eigen::new(1e-7, 100.0)]));
        assert!(is_unstable(&[big, Eigen::new(1e-2, 100.0)]));
        assert_eq!(
            least_stable(&[
                Eigen::new(-1.0, 5.0),
                Eigen::new(2.0, -7.0),
                Eigen::new(2.0, 7.0)
            ]),
            Some(2)
        );
        assert_eq!(least_stable(&[]), None);
    }

    fn gp(eigs: &[(f64, f64)], residual: f64) -> PointSummary {
        PointSummary {
            residual,
            eigenvalues: eigs.iter().map(|&(r, i)| Eigen::new(r, i)).collect(),
            primary: false,
            family: None,
        }
    }

    #[test]
    fn grid_summary_uses_the_primary_point() {
        let mut a = gp(&[(-1.0, 1000.0)], 1e-12);
        a.primary = true;
        let g = GridPoint {
            points: vec![a, gp(&[(5.0, 0.0)], 1e-11)],
        };
        let s = g.summary();
        assert_eq!(
            (s.n_operating_points, s.max_real, s.unstable),
            (2, -1.0, false)
        );
        assert_eq!(s.max_residual, 1e-11, "residual over all points");
    }

    #[test]
    fn grid_summary_over_several_operating_points() {
        let g = GridPoint {
            points: vec![
                gp(&[(-1.0, 1000.0), (-1.0, -1000.0)], 1e-12),
                gp(&[(2.0, 1200.0)], 1e-10),
            ],
        };
        let s = g.summary();
        assert_eq!(s.n_operating_points, 2);
        assert_eq!(s.max_real, 2.0);
        assert!((s.freq_hz - 1200.0 / (2.0 * std::f64::consts::PI)).abs() < 1e-12);
        assert!(s.unstable);
        assert_eq!(s.max_residual, 1e-10);
        let empty = GridPoint::default().summary();
        assert_eq!(empty.n_operating_points, 0);
        assert!(empty.max_real.is_nan() && !empty.unstable);
    }

    #[test]
    fn map_csv_rows_are_row_major_with_named_columns() {
        let x = parse_range("--x", "P_net=100:300:3").unwrap();
        let y = parse_range("--y", "mu_brk=0.1:0.2:2").unwrap();
        let points = (0..6)
            .map(|k| GridPoint {
                points: if k == 4 {
                    vec![]
                } else {
                    vec![gp(&[(k as f64 - 2.0, 1000.0)], 0.0)]
                },
            })
            .collect();
        let m = MapResult { x, y, points };
        let t = m.csv();
        assert_eq!(
            t.header,
            [
                "P_net",
                "mu_brk",
                "n_operating_points",
                "max_real",
                "freq_hz",
                "damping_ratio",
                "unstable",
                "max_residual",
                "family"
            ]
        );
        assert_eq!(t.rows.len(), 6);
        assert_eq!(t.rows[4][0], Cell::Num(200.0));
        assert_eq!(t.rows[4][1], Cell::Num(0.2));
        assert_eq!(t.rows[4][2], Cell::Int(0));
        assert_eq!(m.counts(), (6, 5, 2));
        let pd = m.plot_data("single_wheel", &|n| {
            if n == "P_net" {
                "psi".into()
            } else {
                "-".into()
            }
        });
        assert_eq!(pd.max_real.len(), 6);
        assert!(pd.max_real[4].is_nan());
        assert_eq!(pd.x.label(), "P_net (psi)");
    }

    #[test]
    fn sweep_tables_and_locus() {
        let p = parse_range("--param", "K3=1:2:2").unwrap();
        let s = SweepResult {
            param: p,
            points: vec![
                GridPoint {
                    points: vec![gp(&[(-1.0, 10.0), (-1.0, -10.0), (-5.0, 0.0)], 0.0)],
                },
                GridPoint {
                    points: vec![gp(&[(1.0, 12.0), (1.0, -12.0)], 0.0)],
                },
            ],
        };
        assert_eq!(s.csv().rows.len(), 2);
        assert_eq!(s.eigen_csv().rows.len(), 5);
        let l = s.plot_data("m", "psi/in^3", None);
        assert_eq!(l.eigenvalues[0].len(), 2, "conjugates with im < 0 dropped");
    }
}
