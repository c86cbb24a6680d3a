//! Results of time histories and ensembles.

use serde::Serialize;

use crate::axis::Axis;
use crate::error::Message;
use crate::ser::ser_f64;
use crate::simulate::request::Start;

/// A finished time integration. The time history itself went to the row sink while
/// integrating; only the plotted series (decimated to at most
/// [`crate::simulate::MAX_PLOT_POINTS`] points) are kept here.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Simulation {
    /// Names and units of the time-history columns after `t`.
    pub columns: Vec<(String, String)>,
    /// Times (s) of the plotted points.
    pub t: Vec<f64>,
    /// Plotted series, each sampled at `t`; the analysed signal first when it is a column.
    pub series: Vec<Series>,
    /// Spectrum of the analysed signal.
    pub spectrum: SpectrumData,
    pub summary: SimSummary,
    /// Warnings about the run (e.g. a time step too long for the highest natural frequency).
    pub warnings: Vec<Message>,
    /// The time step (s) the run took: the request's, or the automatic one
    /// ([`crate::simulate::choose_step`]).
    pub dt: f64,
    /// `"rk4"` or `"dopri"`.
    pub method: &'static str,
    /// How the initial state was formed.
    pub start: Start,
    /// Initial state, name → value (DOFs, `<dof>_dot` rates, first-order states).
    pub initial_state: Vec<(String, f64)>,
}

/// One recorded quantity over time.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Series {
    pub name: String,
    pub unit: String,
    pub values: Vec<f64>,
}

/// Amplitude spectrum of the analysed signal.
#[derive(Debug, Clone, PartialEq, Default, Serialize)]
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
    /// Amplitude (half peak-to-peak, the signal's unit).
    #[serde(serialize_with = "ser_f64")]
    pub amplitude: f64,
    /// Fundamental frequency (Hz).
    #[serde(serialize_with = "ser_f64")]
    pub freq_hz: f64,
    /// Centre (mean over the last half of the record).
    #[serde(serialize_with = "ser_f64")]
    pub mean: f64,
    /// Time (s) from which every cycle amplitude stays within 1 % of `amplitude`.
    #[serde(serialize_with = "ser_f64")]
    pub t_settled: f64,
}

/// The analysed signal whose amplitude keeps the JSON key `rod_load_amplitude` besides
/// `signal_amplitude` ([`SimSummary::rod_load_amplitude`]): the brake-rod load of the paper's
/// models (`F_rod`, or an instance's `<instance>.F_rod` in a composite), the signal that key
/// has always held.
pub const ROD_LOAD_SIGNAL: &str = "F_rod";

/// Whether the signal `name` is a brake-rod load ([`ROD_LOAD_SIGNAL`], possibly an instance's).
fn is_rod_load(name: &str) -> bool {
    name.rsplit('.').next() == Some(ROD_LOAD_SIGNAL)
}

/// Summary of one time history. Non-finite numbers serialize as `null`.
///
/// The signal measures — growth rate, dominant frequency, amplitude, limit cycle — describe the
/// analysed signal (the one the model declares, [`SimSummary::signal`]). A run that diverged
/// (the integration stopped at a non-finite state, [`SimSummary::stopped`]) has none: its
/// record ends in the blow-up, whose size and spectrum say nothing about the model, so they are
/// undefined (`null`) with [`SimSummary::signal_measures_reason`].
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct SimSummary {
    /// Name of the analysed signal (`analysis { signal = ...; }` of the model text, else its
    /// first state component).
    pub signal: String,
    /// Its unit.
    pub signal_unit: String,
    /// Exponential growth rate σ of the analysed signal's envelope (1/s); < 0 decays.
    #[serde(serialize_with = "ser_f64")]
    pub growth_rate: f64,
    /// R² of the log-linear envelope fit (−).
    #[serde(serialize_with = "ser_f64")]
    pub growth_r_squared: f64,
    /// Window (s) of the envelope fit.
    pub growth_fit_window: Option<(f64, f64)>,
    /// Why `growth_rate` is undefined (`null`), e.g. "not enough cycles to fit a growth rate
    /// (needs ≥ 3 envelope peaks …)"; `null` when it is defined.
    pub growth_rate_reason: Option<String>,
    /// Dominant frequency of the analysed signal's spectrum (Hz).
    #[serde(serialize_with = "ser_f64")]
    pub dominant_freq_hz: f64,
    /// Whether the dominant frequency is that of an oscillation: at least
    /// [`MIN_OSCILLATION_CYCLES`] of its cycles fit in the record. A signal that only drifts or
    /// decays puts its spectral peak into the lowest bins, which is no squeal frequency.
    pub dominant_is_oscillation: bool,
    /// Half the peak-to-peak range of the analysed signal over the final part of the run (in
    /// [`SimSummary::signal_unit`]).
    #[serde(serialize_with = "ser_f64")]
    pub signal_amplitude: f64,
    /// `signal_amplitude` again where the signal is a brake-rod load ([`ROD_LOAD_SIGNAL`]: the
    /// JSON key `rod_load_amplitude` of the paper's models, kept for compatibility); absent
    /// from the JSON of a model that analyses another signal.
    #[serde(
        skip_serializing_if = "Option::is_none",
        serialize_with = "ser_opt_f64"
    )]
    pub rod_load_amplitude: Option<f64>,
    /// The settled limit cycle, or `null`.
    pub limit_cycle: Option<LimitCycleInfo>,
    /// Why the signal measures (growth rate, dominant frequency, amplitude, limit cycle) are
    /// undefined, e.g. a run that diverged; `null` when they were measured.
    pub signal_measures_reason: Option<String>,
    /// First time (s) at which part of a contact annulus left contact, the rim separating
    /// (`min_contact_compression < 0`), or `null`. Under the full-contact law the stress is
    /// tensile there; under the compression-only law that part carries no stress.
    pub rim_separation: Option<f64>,
    /// First time (s) at which a contact patch separated completely — no point of it compressed
    /// (`min_peak_contact_compression ≤ 0`) — or `null`.
    pub full_separation: Option<f64>,
    /// Whether the run used the compression-only contact law (`Model::compression_only`:
    /// a contact `mode` parameter set to `partial`, docs/contact.md).
    pub compression_only: bool,
    /// Why the integration stopped early (non-finite state: time and DOF), or `null`.
    pub stopped: Option<String>,
    /// Time reached (s).
    #[serde(serialize_with = "ser_f64")]
    pub t_reached: f64,
    /// Integration steps taken (accepted steps for DOPRI).
    pub steps: u64,
    /// Rows written to the sink.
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
    /// Whether the run decays although its operating point is linearly unstable: the nonlinear
    /// terms the linearization replaces hold the motion (for Coulomb friction: sticking at small
    /// amplitude, where the equivalent viscous damper of the linearization does not apply).
    pub decays_though_linearly_unstable: bool,
    /// Post-processing steps that could not be done, and why.
    pub notes: Vec<String>,
}

/// [`crate::ser::ser_f64`] of an optional number (`Some(NaN)` → `null`).
fn ser_opt_f64<S: serde::Serializer>(v: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
    match v {
        Some(x) => ser_f64(x, s),
        None => s.serialize_none(),
    }
}

/// A dominant frequency with fewer of its cycles than this in the record is not an oscillation.
pub const MIN_OSCILLATION_CYCLES: f64 = 3.0;

impl SimSummary {
    /// A summary with every number undefined (NaN → null) and nothing detected.
    pub fn empty() -> SimSummary {
        SimSummary {
            signal: String::new(),
            signal_unit: String::new(),
            growth_rate: f64::NAN,
            growth_r_squared: f64::NAN,
            growth_fit_window: None,
            growth_rate_reason: None,
            dominant_freq_hz: f64::NAN,
            dominant_is_oscillation: false,
            signal_amplitude: f64::NAN,
            rod_load_amplitude: None,
            limit_cycle: None,
            signal_measures_reason: None,
            rim_separation: None,
            full_separation: None,
            compression_only: false,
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
            decays_though_linearly_unstable: false,
            notes: Vec::new(),
        }
    }

    /// Complete the summary of a finished run once its measures, `stopped`, `t_reached` and
    /// the linearization's fields are in: name the signal, drop the signal measures of a run
    /// that diverged (with the reason), and decide [`Self::dominant_is_oscillation`],
    /// [`Self::decays_though_linearly_unstable`] and [`Self::rod_load_amplitude`].
    pub fn conclude(&mut self, signal: &str, unit: &str) {
        self.signal = signal.to_string();
        self.signal_unit = unit.to_string();
        if self.stopped.is_some() {
            let reason = format!(
                "the run diverged: the integration stopped at a non-finite value after t = {} s, \
                 so the record ends in the blow-up and its growth, frequency and amplitude \
                 describe that, not the model",
                self.t_reached
            );
            self.growth_rate = f64::NAN;
            self.growth_r_squared = f64::NAN;
            self.growth_rate_reason = Some(reason.clone());
            self.dominant_freq_hz = f64::NAN;
            self.signal_amplitude = f64::NAN;
            self.limit_cycle = None;
            self.signal_measures_reason = Some(reason);
        }
        self.dominant_is_oscillation = self.dominant_freq_hz.is_finite()
            && self.dominant_freq_hz * self.t_reached >= MIN_OSCILLATION_CYCLES;
        self.decays_though_linearly_unstable =
            self.linearly_unstable == Some(true) && self.growth_rate < 0.0;
        self.rod_load_amplitude = is_rod_load(signal).then_some(self.signal_amplitude);
    }
}

impl Default for SimSummary {
    fn default() -> Self {
        SimSummary::empty()
    }
}

/// An ensemble of time histories over one parameter.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Ensemble {
    pub param: Axis,
    /// One per value of `param`, in order.
    pub members: Vec<EnsembleMember>,
}

/// One member of an ensemble.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EnsembleMember {
    /// Value of the ensemble parameter.
    pub value: f64,
    /// Summary of the run (`None` if it could not start).
    pub summary: Option<SimSummary>,
    /// Why the run failed or stopped early.
    pub error: Option<String>,
}
