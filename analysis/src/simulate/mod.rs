//! Time histories of the full nonlinear equations (paper Sec. IV.C), generic over every model
//! the DSL compiles, and ensembles of them.
//!
//! # What a run does
//! 1. Finds the primary operating point (Eq. 35, `Regime::Linearized`) and linearizes there
//!    (Eq. 39): eigenvalues, the most unstable mode, the spectral radius ρ = max |λ| (1/s)
//!    ([`start`]).
//! 2. Builds the initial state ([`Start`]): the operating point plus a perturbation of one DOF
//!    or rate, or plus the most unstable mode shape scaled to an amplitude, or a state given
//!    explicitly.
//! 3. Integrates `ṡ = f(s)` (Eq. 29 in first-order form) in `Regime::Nonlinear` — every Coulomb
//!    term `sgn(v)` regularized as `tanh(v/eps)` (docs/conventions.md, "Two regimes") — with
//!    fixed-step RK4 (the paper's method) or the adaptive Dormand–Prince 5(4) reference
//!    ([`Method`]).
//! 4. Streams the time history (decimated) to a [`RowSink`] while integrating, and keeps in
//!    memory only what the summary needs ([`recorder`], at the cadences of [`cadence`]): the
//!    analysed signal (the one the model declares, `analysis { signal = ...; }`, else the first
//!    state component) at a sample rate of [`SAMPLES_PER_PERIOD`] samples per period of the
//!    highest natural frequency (at most [`MAX_SIGNAL_SAMPLES`] samples), its envelope and at
//!    most [`MAX_PLOT_POINTS`] rows of a few plotted series.
//! 5. Post-processes the signal ([`analyse_signal`]): Hann-windowed spectrum and dominant
//!    frequency, growth rate fitted to the envelope, limit-cycle detection over the last half of
//!    the record, the amplitude at the end, the first time part of a contact annulus leaves
//!    contact (`Model::min_contact_compression < 0`, checked after every step, "rim
//!    separation": under the full-contact law the stress would be tensile there) and the first
//!    time a patch separates completely (`Model::min_peak_contact_compression ≤ 0`, "full
//!    separation").
//!
//! Units: time s, frequency Hz, growth rate 1/s, the signal in its own unit.
//!
//! # The time step
//! RK4 is stable for `dt·|λ| ≲ 2.8` and accurate for a small fraction of that ([`step`]). A
//! step the caller gives is warned about when `dt > DT_WARN_FRACTION · 2π/ρ`
//! ([`DT_WARN_FRACTION`] = 1/20), and when `dt` times the spectral radius of the regularized
//! equations' Jacobian exceeds [`RK4_STIFF_LIMIT`]. A caller without a step takes
//! [`choose_step`]'s, which meets both rules, or says plainly why it cannot meet the accuracy
//! rule within [`AUTO_STEP_BUDGET`] steps.
//!
//! # Non-finite states
//! When the state blows up (RK4 with a too-long step, or a diverging model), the integration
//! stops at the first non-finite state component — or at the first recorded column (an output
//! such as a contact force) that overflows while the state is still finite; every row written
//! so far stays valid, the summary says where it stopped and which quantity
//! ([`SimSummary::stopped`]), and it reports no signal measures: the record ends in the
//! blow-up, so its amplitude, spectrum and growth describe that, not the model
//! ([`SimSummary::signal_measures_reason`]).

pub mod cadence;
pub mod columns;
pub mod ensemble;
pub mod recorder;
pub mod request;
pub mod result;
pub mod run;
pub mod signal;
pub mod start;
pub mod step;

pub use cadence::{MAX_AUTO_ROWS, MAX_PLOT_POINTS, MAX_SIGNAL_SAMPLES, SAMPLES_PER_PERIOD};
pub use columns::{default_columns, valid_columns};
pub use ensemble::ensemble;
pub use recorder::{NullSink, RowSink};
pub use request::{
    Method, SimRequest, Start, StepChoice, DEFAULT_ATOL, DEFAULT_MODE_AMPLITUDE, DEFAULT_RTOL,
    MAX_STEPS,
};
pub use result::{
    Ensemble, EnsembleMember, LimitCycleInfo, Series, SimSummary, Simulation, SpectrumData,
    MIN_OSCILLATION_CYCLES, ROD_LOAD_SIGNAL,
};
pub use run::simulate;
pub use signal::{analyse_signal, auto_fit_window, SignalSettings};
pub use start::{
    initial_state, linearize, linearize_primary, mode_perturbation, primary_operating_point,
    Linearization, MODE_START_STATE_FRACTION,
};
pub use step::{
    choose_step, stable_rk4_step, AUTO_STEP_BUDGET, DEFAULT_DT, DT_WARN_FRACTION, RK4_STIFF_LIMIT,
    STABLE_STEP_SAFETY,
};
