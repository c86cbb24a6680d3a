//! `squeal cycles`: cycles.csv, the cycles.json body, the summary text and the data of the
//! limit-cycle diagram.

use serde_json::{json, Value};
use squeal_analysis::cycles::{CycleBranch, SpecialKind};
use squeal_analysis::ser::number_text;
use squeal_analysis::HopfPoint;

use crate::csv::{Cell, CsvTable};
use crate::error::CliError;
use crate::plot::cycle_diagram::{CycleDiagram, DiagramPoint};
use crate::plot::Axis;

/// The columns of cycles.csv after the parameter's.
pub const CYCLE_COLUMNS: [&str; 8] = [
    "period",
    "freq_hz",
    "amplitude",
    "max_multiplier",
    "stable",
    "signal_mean",
    "steps_per_period",
    "rim_separation",
];

fn stable_cell(s: Option<bool>) -> Cell {
    s.map_or(Cell::Empty, Cell::from)
}

/// cycles.csv: `<param>`, then [`CYCLE_COLUMNS`], one row per branch point in continuation
/// order; `stable` is 1, 0, or empty where the largest multiplier is within the tolerance of
/// the unit circle.
pub fn cycles_csv(b: &CycleBranch) -> CsvTable {
    let mut t = CsvTable::new(std::iter::once(b.param.as_str()).chain(CYCLE_COLUMNS));
    for p in &b.points {
        t.push(vec![
            p.value.into(),
            p.period.into(),
            p.freq_hz.into(),
            p.amplitude.into(),
            p.max_multiplier.into(),
            stable_cell(p.stable),
            p.signal_mean.into(),
            (p.steps_per_period as i64).into(),
            p.rim_separation.into(),
        ])
        .expect("row matches header");
    }
    t
}

/// The cycles.json body: the branch (points, special points, operating points, why it ended),
/// the parameter's unit, the counts and the Hopf point it started from.
pub fn cycles_json(
    b: &CycleBranch,
    unit: &str,
    hopf: Option<&HopfPoint>,
) -> Result<Value, CliError> {
    let mut j = serde_json::to_value(b)
        .map_err(|e| CliError::output(format!("cannot serialize the branch: {e}")))?;
    let (n, stable, unstable) = b.counts();
    j["param_unit"] = json!(unit);
    j["n_points"] = json!(n);
    j["n_stable"] = json!(stable);
    j["n_unstable"] = json!(unstable);
    j["hopf_point"] = match hopf {
        Some(h) => serde_json::to_value(h)
            .map_err(|e| CliError::output(format!("cannot serialize the Hopf point: {e}")))?,
        None => Value::Null,
    };
    Ok(j)
}

/// The data of the diagram: a Hopf start begins at amplitude 0 at the Hopf point.
pub fn diagram(model: &str, b: &CycleBranch, unit: &str) -> CycleDiagram {
    let mut points: Vec<DiagramPoint> = Vec::new();
    if b.start == "hopf" {
        if let Some(h) = b
            .special_points
            .iter()
            .find(|s| s.kind == SpecialKind::Hopf && s.after == 0)
        {
            points.push(DiagramPoint {
                value: h.point.value,
                amplitude: 0.0,
                freq_hz: h.point.freq_hz,
                stable: None,
            });
        }
    }
    points.extend(b.points.iter().map(|p| DiagramPoint {
        value: p.value,
        amplitude: p.amplitude,
        freq_hz: p.freq_hz,
        stable: p.stable,
    }));
    CycleDiagram {
        title: format!(
            "{model}: limit cycles over {} (amplitude of {})",
            b.param, b.signal
        ),
        param: Axis::new(b.param.clone(), unit),
        amplitude: Axis::new(format!("{} amplitude", b.signal), b.signal_unit.clone()),
        points,
        equilibria: b
            .operating_points
            .iter()
            .map(|e| (e.value, e.stable))
            .collect(),
        special: b
            .special_points
            .iter()
            .map(|s| {
                (
                    s.kind.name().to_string(),
                    s.point.value,
                    s.point.amplitude,
                    s.point.freq_hz,
                )
            })
            .collect(),
    }
}

/// The summary lines: the start, the counts, the special points, why the branch ended.
pub fn summary_text(model: &str, b: &CycleBranch, hopf: Option<&HopfPoint>) -> String {
    let (n, stable, unstable) = b.counts();
    let start = match hopf {
        Some(h) => format!(
            "from the Hopf point at {} = {} ({:.2} Hz, l1 = {:.3e}: {} onset)",
            b.param,
            number_text(h.value()),
            h.freq_hz,
            h.l1,
            h.onset.word()
        ),
        None => format!(
            "from a time history's limit cycle at {} = {}",
            b.param,
            number_text(b.start_value)
        ),
    };
    let mut s = format!(
        "{model}: limit cycles over {}={}:{} {start}: {n} points, {stable} stable, {unstable} \
         unstable",
        b.param,
        number_text(b.range.0),
        number_text(b.range.1)
    );
    for sp in &b.special_points {
        s.push_str(&format!(
            "\n  {} at {} = {} ({} amplitude {:.4} {}, {:.2} Hz)",
            sp.kind.name(),
            b.param,
            number_text(sp.point.value),
            b.signal,
            sp.point.amplitude,
            b.signal_unit,
            sp.point.freq_hz
        ));
    }
    s.push_str(&format!("\n  the branch ended: {}", b.stop));
    for note in &b.notes {
        s.push_str(&format!("\n  note: {note}"));
    }
    s
}
