//! `squeal simulate --ensemble`: ensemble.csv, the ensemble.json body and the data of the
//! ensemble figure.

use serde_json::{json, Value};
use squeal_analysis::{Ensemble, SimSummary};

use crate::csv::{Cell, CsvTable};
use crate::plot::ensemble::EnsemblePlot;
use crate::plot::Axis;

/// ensemble.csv: the parameter, then growth rate (1/s), dominant frequency (Hz), signal
/// amplitude (column `rod_load_amplitude`), limit-cycle amplitude / frequency / mean (empty
/// when none), rim separation time (s, empty when none), linear Re λ (1/s) and frequency (Hz),
/// error.
pub fn ensemble_csv(e: &Ensemble) -> CsvTable {
    let mut t = CsvTable::new([
        e.param.name.as_str(),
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
    for m in &e.members {
        let s = m.summary.clone().unwrap_or_default();
        let lc = s.limit_cycle;
        t.push(vec![
            m.value.into(),
            s.growth_rate.into(),
            s.dominant_freq_hz.into(),
            s.signal_amplitude.into(),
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

/// (members that failed or stopped, members with a limit cycle).
pub fn ensemble_counts(e: &Ensemble) -> (usize, usize) {
    let failed = e.members.iter().filter(|m| m.error.is_some()).count();
    let with_lc = e
        .members
        .iter()
        .filter(|m| m.summary.as_ref().is_some_and(|s| s.limit_cycle.is_some()))
        .count();
    (failed, with_lc)
}

/// The ensemble.json body: the parameter with its unit and values, every member, the counts.
pub fn ensemble_json(e: &Ensemble, unit: &str) -> Value {
    let (failed, with_lc) = ensemble_counts(e);
    json!({
        "param": { "name": e.param.name, "unit": unit, "values": e.param.values },
        "members": e.members.iter().map(|m| json!({ "value": m.value, "summary": m.summary, "error": m.error })).collect::<Vec<_>>(),
        "n_failed": failed,
        "n_limit_cycle": with_lc,
    })
}

/// Data of the ensemble figure; `signal` is the analysed signal's name and unit.
pub fn ensemble_plot(model: &str, e: &Ensemble, unit: &str, signal: &Axis) -> EnsemblePlot {
    let get = |f: &dyn Fn(&SimSummary) -> f64| -> Vec<f64> {
        e.members
            .iter()
            .map(|m| m.summary.as_ref().map_or(f64::NAN, f))
            .collect()
    };
    EnsemblePlot {
        title: format!("{model}: ensemble over {}", e.param.name),
        x_label: Axis::new(e.param.name.clone(), unit).label(),
        amplitude_label: Axis::new(format!("{} amplitude", signal.name), signal.unit.clone())
            .label(),
        x: e.members.iter().map(|m| m.value).collect(),
        amplitude: get(&|s| s.signal_amplitude),
        limit_cycle_amplitude: get(&|s| s.limit_cycle.map_or(f64::NAN, |c| c.amplitude)),
        growth_rate: get(&|s| s.growth_rate),
        linear_growth_rate: get(&|s| s.linear_growth_rate),
    }
}
