//! `squeal sensitivity`: sensitivity.csv (one row per mode and lever), the sensitivity.json
//! body, the ranked table as text and the data of the levers figure.

use serde_json::{json, Value};
use squeal_analysis::sensitivity::TOP_LEVERS;
use squeal_analysis::Sensitivities;

use crate::csv::{Cell, CsvTable};
use crate::error::CliError;
use crate::plot::sensitivity::Levers;
use crate::render::point::operating_point_json;

/// sensitivity.csv's columns.
pub const COLUMNS: [&str; 14] = [
    "mode",
    "re",
    "im",
    "freq_hz",
    "unstable",
    "rank",
    "parameter",
    "unit",
    "value",
    "d_re",
    "d_freq_hz",
    "p_d_re",
    "p_d_freq_hz",
    "not_differentiated",
];

/// Everything `squeal sensitivity` writes.
#[derive(Debug, Clone)]
pub struct SensitivityReport {
    pub table: CsvTable,
    pub json: Value,
    pub text: String,
    /// The levers figure of the least stable differentiated mode (`None`: no mode could be
    /// differentiated).
    pub figure: Option<Levers>,
}

/// The parameters without a derivative, for the header line: discrete selectors, and those with
/// an infinite slope at this point.
fn without(s: &Sensitivities) -> String {
    let mut parts = Vec::new();
    if !s.not_differentiable.is_empty() {
        parts.push(format!(
            "{} without: discrete selector",
            s.not_differentiable.join(", ")
        ));
    }
    if !s.not_differentiable_here.is_empty() {
        parts.push(format!(
            "{} without at these values: infinite slope",
            s.not_differentiable_here.join(", ")
        ));
    }
    if parts.is_empty() {
        String::new()
    } else {
        format!(" ({})", parts.join("; "))
    }
}

/// The report of `s`.
pub fn sensitivity_report(model: &str, s: &Sensitivities) -> Result<SensitivityReport, CliError> {
    let mut table = CsvTable::new(COLUMNS);
    let mut text = format!(
        "{model}: eigenvalue sensitivities at the primary operating point, {} mode{}, {} parameter{} with a derivative{}\n\
         levers ranked by |p·dRe λ/dp| (1/s): 1 % more of p moves Re λ by a hundredth of it\n",
        s.modes.len(),
        if s.modes.len() == 1 { "" } else { "s" },
        s.shifts.len(),
        if s.shifts.len() == 1 { "" } else { "s" },
        without(s)
    );
    let mut figure = None;
    for (j, m) in s.modes.iter().enumerate() {
        let e = &m.eigen;
        text.push_str(&format!(
            "\nmode {}: {:.3} Hz, Re λ = {:+.4e} 1/s{} (condition number {:.2e})\n",
            j + 1,
            e.freq_hz,
            e.re,
            if m.unstable { ", UNSTABLE" } else { "" },
            m.condition
        ));
        let base: Vec<Cell> = vec![
            (j + 1).into(),
            e.re.into(),
            e.im.into(),
            e.freq_hz.into(),
            m.unstable.into(),
        ];
        if let Some(why) = &m.not_differentiated {
            text.push_str(&format!("  not differentiated: {why}\n"));
            let mut row = base.clone();
            row.extend((0..8).map(|_| Cell::Empty));
            row.push(Cell::Text(why.clone()));
            table.push(row)?;
            continue;
        }
        text.push_str(&format!(
            "  {:>4}  {:<22} {:<12} {:>12} {:>13} {:>14} {:>13}\n",
            "rank", "parameter", "unit", "value", "dRe λ/dp", "dIm λ/dp (Hz)", "p·dRe λ/dp"
        ));
        for (r, l) in m.levers.iter().enumerate() {
            if r < TOP_LEVERS {
                text.push_str(&format!(
                    "  {:>4}  {:<22} {:<12} {:>12.5e} {:>13.4e} {:>14.4e} {:>+13.4e}\n",
                    r + 1,
                    l.name,
                    l.unit,
                    l.value,
                    l.d_re,
                    l.d_freq_hz,
                    l.p_d_re
                ));
            }
            let mut row = base.clone();
            row.extend([
                Cell::from(r + 1),
                Cell::Text(l.name.clone()),
                Cell::Text(l.unit.clone()),
                l.value.into(),
                l.d_re.into(),
                l.d_freq_hz.into(),
                l.p_d_re.into(),
                l.p_d_freq_hz.into(),
                Cell::Empty,
            ]);
            table.push(row)?;
        }
        if m.levers.len() > TOP_LEVERS {
            text.push_str(&format!(
                "  ... {} more in sensitivity.csv\n",
                m.levers.len() - TOP_LEVERS
            ));
        }
        if figure.is_none() && !m.levers.is_empty() {
            let top = m.top(TOP_LEVERS);
            figure = Some(Levers {
                title: format!(
                    "{model}: strongest levers of mode {} ({:.1} Hz, Re λ = {:+.3} 1/s)",
                    j + 1,
                    e.freq_hz,
                    e.re
                ),
                names: top
                    .iter()
                    .map(|l| {
                        if l.unit.is_empty() || l.unit == "-" {
                            l.name.clone()
                        } else {
                            format!("{} ({})", l.name, l.unit)
                        }
                    })
                    .collect(),
                per_percent: top.iter().map(|l| l.p_d_re / 100.0).collect(),
            });
        }
    }
    let json = json!({
        "operating_point": operating_point_json(&s.point),
        "method": s.method,
        "modes": serde_json::to_value(&s.modes).map_err(|e| CliError::output(e.to_string()))?,
        "not_differentiable": s.not_differentiable,
        "not_differentiable_here": s.not_differentiable_here,
        "operating_point_shift": {
            "unknowns": s.unknowns.iter().map(|(n, u)| json!({"name": n, "unit": u})).collect::<Vec<_>>(),
            "parameters": serde_json::to_value(&s.shifts).map_err(|e| CliError::output(e.to_string()))?,
        },
    });
    Ok(SensitivityReport {
        table,
        json,
        text,
        figure,
    })
}
