//! `squeal simulate` (one time history): the simulate.json body, spectrum.csv, the summary
//! text and the data of the time-history and spectrum figures.

use serde_json::{json, Value};
use squeal_analysis::{Simulation, MIN_OSCILLATION_CYCLES};

use crate::csv::CsvTable;
use crate::error::{CliError, Names};
use crate::plot::spectrum::Spectrum;
use crate::plot::time_history::TimeHistory;
use crate::plot::Axis;
use crate::render::number;
use crate::render::point::named_values;

/// The simulate.json body (also `simulate --json`): the summary's fields (the library's
/// `SimSummary`) plus `spectrum_signal`, `method`, `dt`, `start`, `columns`, `initial_state`
/// and `warnings`.
pub fn summary_json(sim: &Simulation, names: &Names) -> Result<Value, CliError> {
    let mut j = serde_json::to_value(&sim.summary)
        .map_err(|e| CliError::output(format!("cannot serialize the summary: {e}")))?;
    j["spectrum_signal"] = json!(sim.spectrum.signal);
    j["method"] = json!(sim.method);
    j["dt"] = json!(sim.dt);
    j["start"] = serde_json::to_value(&sim.start)
        .map_err(|e| CliError::output(format!("cannot serialize the start: {e}")))?;
    j["columns"] = json!(sim.columns.iter().map(|c| &c.0).collect::<Vec<_>>());
    j["initial_state"] = named_values(&sim.initial_state);
    j["warnings"] = json!(sim
        .warnings
        .iter()
        .map(|w| names.message(w))
        .collect::<Vec<_>>());
    Ok(j)
}

/// The highest frequency of spectrum.csv (Hz): twice the highest natural frequency, at most the
/// Nyquist frequency.
pub fn spectrum_csv_limit(sim: &Simulation) -> f64 {
    let nyquist = sim.spectrum.freq_hz.last().copied().unwrap_or(0.0);
    let f = sim.summary.max_natural_freq_hz;
    if f.is_finite() {
        (2.0 * f).min(nyquist)
    } else {
        nyquist
    }
}

/// spectrum.csv: `freq_hz, amplitude` for the bins up to `f_max` Hz.
pub fn spectrum_csv(sim: &Simulation, f_max: f64) -> CsvTable {
    let mut t = CsvTable::new(["freq_hz", "amplitude"]);
    for (f, a) in sim.spectrum.freq_hz.iter().zip(&sim.spectrum.amplitude) {
        if *f > f_max {
            break;
        }
        t.push(vec![(*f).into(), (*a).into()])
            .expect("row matches header");
    }
    t
}

/// "RK4" or "Dormand–Prince 5(4)".
pub fn method_text(method: &str) -> &'static str {
    if method == "dopri" {
        "Dormand–Prince 5(4)"
    } else {
        "RK4"
    }
}

/// The time-history figure, if there are at least two plotted samples.
pub fn history_plot(model: &str, sim: &Simulation, dt: f64) -> Option<TimeHistory> {
    (sim.t.len() >= 2 && !sim.series.is_empty()).then(|| TimeHistory {
        title: format!(
            "{model}: time history ({}, dt = {} s){}",
            method_text(sim.method),
            number(dt),
            if sim.summary.stopped.is_some() {
                " — stopped: non-finite state"
            } else {
                ""
            }
        ),
        t: sim.t.clone(),
        series: sim.series.clone(),
    })
}

/// The spectrum figure up to max(4 × the dominant frequency, 500 Hz) (at most `f_max`), if at
/// least two bins lie below.
pub fn spectrum_plot(model: &str, sim: &Simulation, f_max: f64) -> Option<Spectrum> {
    let sm = &sim.summary;
    let f_plot = if sm.dominant_freq_hz.is_finite() {
        (4.0 * sm.dominant_freq_hz).max(500.0).min(f_max)
    } else {
        f_max
    };
    let n = sim.spectrum.freq_hz.partition_point(|f| *f <= f_plot);
    (n >= 2).then(|| Spectrum {
        title: format!(
            "{model}: spectrum of {} (Hann window, 0 – {:.3} s)",
            sim.spectrum.signal, sm.t_reached
        ),
        freq_hz: sim.spectrum.freq_hz[..n].to_vec(),
        amplitude: sim.spectrum.amplitude[..n].to_vec(),
        amplitude_label: Axis::new(
            format!("{} amplitude", sim.spectrum.signal),
            sim.spectrum.unit.clone(),
        )
        .label(),
        peak_hz: sm
            .dominant_freq_hz
            .is_finite()
            .then_some(sm.dominant_freq_hz),
    })
}

/// The summary printed on stdout. `contacts`: the model has contact patches
/// (`Model::min_contact_compression` is `Some`); only then are the contact law and the
/// separation times part of it.
pub fn summary_text(model: &str, sim: &Simulation, dt: f64, contacts: bool) -> String {
    let sm = &sim.summary;
    let unit = &sim.spectrum.unit;
    let lc = match &sm.limit_cycle {
        Some(c) => format!(
            "amplitude {:.4e} {unit} at {:.3} Hz about {:.6e} (settled at {:.3} s)",
            c.amplitude, c.freq_hz, c.mean, c.t_settled
        ),
        None => "none".to_string(),
    };
    let growth = match (&sm.growth_rate_reason, sm.growth_rate.is_finite()) {
        (_, true) if sm.decays_though_linearly_unstable => format!(
            "{:+.4} 1/s: the motion decays although the linearization grows — the nonlinear \
             terms hold it (e.g. Coulomb friction sticking at small amplitude)",
            sm.growth_rate
        ),
        (_, true) => format!("{:+.4} 1/s", sm.growth_rate),
        (Some(why), false) => why.clone(),
        (None, false) => "undefined".to_string(),
    };
    let freq = if sm.dominant_is_oscillation {
        format!("{:.3} Hz", sm.dominant_freq_hz)
    } else if sm.signal_measures_reason.is_some() {
        "undefined: the run diverged".to_string()
    } else if sm.dominant_freq_hz.is_finite() {
        format!(
            "none: the signal does not oscillate (its spectral peak, {:.3} Hz, is fewer than \
             {MIN_OSCILLATION_CYCLES} cycles in the record)",
            sm.dominant_freq_hz
        )
    } else {
        "undefined".to_string()
    };
    let amplitude = if sm.signal_amplitude.is_finite() {
        format!("{:.4e} {unit}", sm.signal_amplitude)
    } else if sm.signal_measures_reason.is_some() {
        "undefined: the run diverged".to_string()
    } else {
        "undefined".to_string()
    };
    let contact = if contacts {
        format!(
            "\n  contact law          {}\n  rim separation       {}\n  full separation      {}",
            if sm.compression_only {
                "compression only (the stress acts where the faces are pressed together)"
            } else {
                "full contact (the paper's: the whole annulus, tension where the rim separates)"
            },
            sm.rim_separation
                .map_or("none".to_string(), |t| format!("at t = {} s", number(t))),
            sm.full_separation.map_or("none".to_string(), |t| format!(
                "at t = {} s (no contact left)",
                number(t)
            )),
        )
    } else {
        String::new()
    };
    format!(
        "{model}: simulated {} s with {}, dt = {} s ({} steps, {} rows)\n  \
         growth rate          {growth} (linearized: {:+.4} 1/s)\n  \
         dominant frequency   {freq} (linearized: {:.3} Hz)\n  \
         {:<20} {amplitude}\n  \
         limit cycle          {lc}{contact}{}",
        number(sm.t_reached),
        method_text(sim.method),
        number(dt),
        sm.steps,
        sm.rows,
        sm.linear_growth_rate,
        sm.linear_freq_hz,
        format!("{} amplitude", sim.spectrum.signal),
        sm.stopped
            .as_ref()
            .map_or(String::new(), |m| format!("\n  STOPPED: {m}")),
    )
}
