//! What a time history is asked for: duration and step, integrator, initial state, columns,
//! decimation and growth-fit window, and the checks of those values.

use std::str::FromStr;

use serde::ser::SerializeMap;

use crate::error::{Error, Message, Ref, Result};
use crate::msg;
use crate::simulate::cadence::Cadence;

/// Largest number of integration steps (`t_end / dt`) one time history accepts.
pub const MAX_STEPS: f64 = 1e8;
/// Mode amplitude of the default start (largest displacement component, in or rad).
pub const DEFAULT_MODE_AMPLITUDE: f64 = 1e-6;

/// Relative tolerance of [`Method::Dopri`] when none is given.
pub const DEFAULT_RTOL: f64 = 1e-9;
/// Absolute tolerance of [`Method::Dopri`] when none is given (state units: in, rad, in/s,
/// rad/s, …).
pub const DEFAULT_ATOL: f64 = 1e-13;

/// Integration method.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Method {
    /// Fixed-step classical RK4 with step `dt` (the paper's method).
    Rk4,
    /// Adaptive Dormand–Prince 5(4) with relative / absolute tolerances; the time history is
    /// sampled every `dt` by cubic Hermite interpolation between accepted steps.
    Dopri { rtol: f64, atol: f64 },
}

impl Method {
    /// `"rk4"` or `"dopri"`.
    pub fn name(&self) -> &'static str {
        match self {
            Method::Rk4 => "rk4",
            Method::Dopri { .. } => "dopri",
        }
    }

    /// The same method with the tolerances `rtol`, `atol` (DOPRI; RK4 has none).
    pub fn with_tolerances(self, rtol: f64, atol: f64) -> Method {
        match self {
            Method::Rk4 => Method::Rk4,
            Method::Dopri { .. } => Method::Dopri { rtol, atol },
        }
    }
}

impl FromStr for Method {
    type Err = Error;

    /// `rk4`, or `dopri` with [`DEFAULT_RTOL`] and [`DEFAULT_ATOL`] ([`Method::with_tolerances`]
    /// sets others); anything else is a request error naming [`Ref::Method`]. The one parser of
    /// the method name of every front end.
    fn from_str(s: &str) -> Result<Method> {
        match s {
            "rk4" => Ok(Method::Rk4),
            "dopri" => Ok(Method::Dopri {
                rtol: DEFAULT_RTOL,
                atol: DEFAULT_ATOL,
            }),
            m => Err(Error::request(msg![
                Ref::Method,
                format!(" `{m}`: expected rk4 or dopri")
            ])),
        }
    }
}

/// The step a run takes when its caller gives none, and why ([`crate::simulate::choose_step`]).
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct StepChoice {
    /// The step (s).
    pub dt: f64,
    /// It meets RK4's accuracy rule ([`crate::simulate::step`]) as far as it can be judged
    /// (without a linearization it cannot); `false` where that would take more than
    /// [`crate::simulate::AUTO_STEP_BUDGET`] steps.
    pub accurate: bool,
    /// Why this step, where it is not [`crate::simulate::DEFAULT_DT`] or not accurate: a note
    /// for the caller, and the run's warning when it is not accurate.
    pub note: Option<Message>,
}

/// Initial state of a run.
#[derive(Debug, Clone, PartialEq)]
pub enum Start {
    /// Operating point plus `size` added to one state component: a DOF (in its unit), a rate
    /// (`<dof>_dot`, unit/s) or a first-order state.
    Perturb { name: String, size: f64 },
    /// Operating point plus the most unstable mode (largest Re λ of the linearization), real
    /// part of its eigenvector scaled so that its largest displacement component is
    /// `amplitude` (in or rad) — rates and first-order states follow from the eigenvector.
    ModeAmplitude(f64),
    /// Explicit state components (name → value, names as for `Perturb`); components not given
    /// are taken from the operating point (or the model's nominal state if none is found).
    /// `origin` names the source in messages (e.g. the file).
    FromState {
        origin: String,
        values: Vec<(String, f64)>,
    },
}

impl serde::Serialize for Start {
    /// `{"perturb": {"name", "size"}}`, `{"mode_amplitude": A}` or `{"from_state": ORIGIN}`.
    fn serialize<S: serde::Serializer>(&self, s: S) -> std::result::Result<S::Ok, S::Error> {
        #[derive(serde::Serialize)]
        struct Perturb<'a> {
            name: &'a str,
            size: f64,
        }
        let mut m = s.serialize_map(Some(1))?;
        match self {
            Start::Perturb { name, size } => {
                m.serialize_entry("perturb", &Perturb { name, size: *size })?
            }
            Start::ModeAmplitude(a) => m.serialize_entry("mode_amplitude", a)?,
            Start::FromState { origin, .. } => m.serialize_entry("from_state", origin)?,
        }
        m.end()
    }
}

/// Everything a time history needs besides the model and parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct SimRequest {
    /// Duration (s), > 0.
    pub t_end: f64,
    /// RK4 step; output interval of DOPRI (s), > 0. A caller without one of its own takes
    /// [`crate::Study::choose_step`]'s ([`crate::simulate::choose_step`]), the one rule of
    /// every front end.
    pub dt: f64,
    /// How `dt` was chosen when the caller gave none ([`crate::simulate::choose_step`]);
    /// `None`: the caller's step. An automatic step's accuracy is stated by its note, not by a
    /// warning that asks for a different `dt`.
    pub auto_step: Option<StepChoice>,
    pub method: Method,
    pub start: Start,
    /// Time-history columns (state names, `<dof>_dot` rates, `<dof>_ddot` accelerations,
    /// `<state>_dot` first-order rates, model outputs); `None` = the model's default columns
    /// ([`crate::simulate::default_columns`]).
    pub outputs: Option<Vec<String>>,
    /// Write every `every`-th step; `None` = automatic (≤ [`crate::simulate::MAX_AUTO_ROWS`]
    /// rows).
    pub every: Option<u64>,
    /// Growth-fit window (s); `None` = automatic ([`crate::simulate::auto_fit_window`]).
    pub fit_window: Option<(f64, f64)>,
}

impl SimRequest {
    /// A request with the default start ([`DEFAULT_MODE_AMPLITUDE`]), RK4 and automatic
    /// settings.
    pub fn new(t_end: f64, dt: f64) -> SimRequest {
        SimRequest {
            t_end,
            dt,
            auto_step: None,
            method: Method::Rk4,
            start: Start::ModeAmplitude(DEFAULT_MODE_AMPLITUDE),
            outputs: None,
            every: None,
            fit_window: None,
        }
    }

    /// Integration steps of the run (RK4; for DOPRI the output samples), known before it runs.
    pub fn steps(&self) -> u64 {
        crate::simulate::cadence::steps(self.t_end, self.dt)
    }

    /// Rows of its time history (every `every`-th step, the start included), known before it
    /// runs: what a caller bounds the output size by.
    pub fn rows(&self) -> u64 {
        let c = Cadence::new(self.t_end, self.dt, self.every, None);
        c.steps / c.every + 1
    }

    /// Check the settings: times, step count, tolerances, decimation, start, fit window.
    pub fn check(&self) -> Result<()> {
        let (t_end, dt) = (self.t_end, self.dt);
        if !(t_end.is_finite() && t_end > 0.0) {
            return Err(Error::request(msg![
                Ref::TEnd,
                format!(" `{t_end}`: expected a time > 0 (s)")
            ]));
        }
        if !(dt.is_finite() && dt > 0.0) {
            return Err(Error::request(msg![
                Ref::Dt,
                format!(" `{dt}`: expected a time step > 0 (s)")
            ]));
        }
        if dt > t_end {
            return Err(Error::request(msg![
                Ref::Dt,
                format!(" `{dt}` is longer than "),
                Ref::TEnd,
                format!(" `{t_end}`")
            ]));
        }
        if t_end / dt > MAX_STEPS {
            return Err(Error::request(msg![
                Ref::TEnd,
                format!(" `{t_end}` / "),
                Ref::Dt,
                format!(
                    " `{dt}`: {:.3e} steps is more than the limit of {MAX_STEPS:e}",
                    t_end / dt
                )
            ]));
        }
        if let Method::Dopri { rtol, atol } = self.method {
            for (r, v) in [(Ref::Rtol, rtol), (Ref::Atol, atol)] {
                if !(v.is_finite() && v > 0.0) {
                    return Err(Error::request(msg![
                        r,
                        format!(" `{v}`: expected a tolerance > 0")
                    ]));
                }
            }
        }
        if self.every == Some(0) {
            return Err(Error::request(msg![
                Ref::Every,
                " `0`: expected a step count ≥ 1"
            ]));
        }
        match &self.start {
            Start::Perturb { name, size } if !size.is_finite() => {
                return Err(Error::request(msg![
                    Ref::Perturb,
                    format!(" `{name}={size}`: the size must be finite")
                ]))
            }
            Start::ModeAmplitude(a) if !(a.is_finite() && *a > 0.0) => {
                return Err(Error::request(msg![
                    Ref::ModeAmplitude,
                    format!(" `{a}`: expected an amplitude > 0 (in or rad)")
                ]))
            }
            _ => {}
        }
        if let Some((a, b)) = self.fit_window {
            if !(a.is_finite() && b.is_finite() && a >= 0.0 && b > a) {
                return Err(Error::request(msg![
                    Ref::FitWindow,
                    format!(" `{a}:{b}`: expected 0 ≤ T0 < T1 (s)")
                ]));
            }
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_method_is_parsed_once_for_every_front_end() {
        assert_eq!("rk4".parse::<Method>().unwrap(), Method::Rk4);
        assert_eq!(
            "dopri".parse::<Method>().unwrap(),
            Method::Dopri {
                rtol: DEFAULT_RTOL,
                atol: DEFAULT_ATOL
            }
        );
        assert_eq!(
            "dopri"
                .parse::<Method>()
                .unwrap()
                .with_tolerances(1e-6, 1e-9),
            Method::Dopri {
                rtol: 1e-6,
                atol: 1e-9
            }
        );
        assert_eq!(Method::Rk4.with_tolerances(1e-6, 1e-9), Method::Rk4);
        let e = "euler".parse::<Method>().unwrap_err();
        assert!(matches!(e, Error::Request(_)));
        assert_eq!(
            e.render(&|r| format!("--{}", r.name())),
            "--method `euler`: expected rk4 or dopri"
        );
    }

    #[test]
    fn checks_name_the_input() {
        let flag = |r: Ref| format!("--{}", r.name().replace('_', "-"));
        let mut r = SimRequest::new(1.0, 1e-5);
        assert!(r.check().is_ok());
        r.every = Some(0);
        assert!(r.check().unwrap_err().render(&flag).contains("--every"));
        r.every = None;
        r.method = Method::Dopri {
            rtol: -1.0,
            atol: 1e-12,
        };
        assert!(r.check().unwrap_err().render(&flag).contains("--rtol"));
        r.method = Method::Rk4;
        r.start = Start::ModeAmplitude(f64::NAN);
        assert!(r
            .check()
            .unwrap_err()
            .render(&flag)
            .contains("--mode-amplitude"));
        let e = SimRequest::new(f64::INFINITY, 1e-5).check().unwrap_err();
        assert!(matches!(e, Error::Request(_)));
        assert_eq!(e.to_string(), "t_end `inf`: expected a time > 0 (s)");
        let e = SimRequest::new(1.0, 2.0).check().unwrap_err();
        assert_eq!(e.render(&flag), "--dt `2` is longer than --t-end `1`");
        let e = SimRequest::new(1e9, 1e-6).check().unwrap_err();
        assert!(
            e.to_string().contains("steps is more than the limit"),
            "{e}"
        );
        let j = serde_json::to_value(Start::Perturb {
            name: "x".into(),
            size: 1.0,
        })
        .unwrap();
        assert_eq!(
            j,
            serde_json::json!({"perturb": {"name": "x", "size": 1.0}})
        );
    }
}
