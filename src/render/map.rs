//! Stability maps: map.csv, the map.json body and the data of the map figure.

use serde_json::{json, Value};
use squeal_analysis::{GridSummary, Map};

use crate::contour::verdict_boundary;
use crate::csv::{Cell, CsvTable};
use crate::plot::stability_map::StabilityMap;
use crate::plot::Axis;
use crate::stamp::finite_or_null;

/// The per-grid-point columns of map.csv and sweep.csv, after the axis columns. `failed` is 1
/// where the analysis of the point failed (the reason is in the JSON file's `failed_points`);
/// such a row has an empty `n_operating_points` and `unstable`.
pub const SUMMARY_COLUMNS: [&str; 8] = [
    "n_operating_points",
    "max_real",
    "freq_hz",
    "damping_ratio",
    "unstable",
    "max_residual",
    "family",
    "failed",
];

/// The library's verdict at a grid point: `Some(true)` unstable, `Some(false)` stable, `None`
/// where there is none (no operating point, eigenvalues too small to classify, or an analysis
/// that failed there).
pub fn grid_verdict(s: &GridSummary) -> Option<bool> {
    (s.n_operating_points > 0 && !s.undetermined && !s.failed).then_some(s.unstable)
}

/// The cells of [`SUMMARY_COLUMNS`] for one grid point.
pub fn summary_cells(s: &GridSummary) -> Vec<Cell> {
    vec![
        // unknown where the analysis failed (0 would say "no operating point")
        if s.failed {
            Cell::Empty
        } else {
            s.n_operating_points.into()
        },
        s.max_real.into(),
        s.freq_hz.into(),
        s.damping_ratio.into(),
        // empty where there is no verdict (no operating point, eigenvalues that cannot be
        // classified, or an analysis that failed): neither 0 nor 1 would be true
        grid_verdict(s).map_or(Cell::Empty, Cell::from),
        s.max_residual.into(),
        s.family.unwrap_or("").into(),
        s.failed.into(),
    ]
}

/// The `failed_points` entries of map.json: `{x, y, reason}` per failed grid point.
pub fn failed_points(m: &Map) -> Vec<Value> {
    m.failures()
        .into_iter()
        .map(|(x, y, reason)| json!({ "x": x, "y": y, "reason": reason }))
        .collect()
}

/// map.csv: columns `<x name>, <y name>`, then [`SUMMARY_COLUMNS`], one row per grid point, x
/// fastest.
pub fn map_csv(m: &Map) -> CsvTable {
    let mut t = CsvTable::new(
        [m.x.name.as_str(), m.y.name.as_str()]
            .into_iter()
            .chain(SUMMARY_COLUMNS),
    );
    let (xs, ys) = (&m.x.values, &m.y.values);
    for (k, s) in m.summaries().iter().enumerate() {
        let (ix, iy) = (k % xs.len(), k / xs.len());
        let mut row = vec![xs[ix].into(), ys[iy].into()];
        row.extend(summary_cells(s));
        t.push(row).expect("row matches header");
    }
    t
}

/// Data of the map figure; `unit` maps a parameter name to its unit.
pub fn map_plot(model: &str, m: &Map, unit: &dyn Fn(&str) -> String) -> StabilityMap {
    let s = m.summaries();
    StabilityMap {
        title: format!(
            "{model}: stability map, max Re λ over {} × {}",
            m.x.name, m.y.name
        ),
        x: Axis::new(m.x.name.clone(), unit(&m.x.name)),
        y: Axis::new(m.y.name.clone(), unit(&m.y.name)),
        xs: m.x.values.clone(),
        ys: m.y.values.clone(),
        max_real: s.iter().map(|s| s.max_real).collect(),
        unstable: s.iter().map(grid_verdict).collect(),
        freq_hz: s.iter().map(|s| s.freq_hz).collect(),
        family: if s.iter().any(|s| s.family.is_some()) {
            s.iter().map(|s| s.family).collect()
        } else {
            Vec::new()
        },
    }
}

/// The map.json body: axes with units, counts, max_real and freq_hz as rows (y outer), the
/// stability boundary `max Re λ = 0` as segments, and the grid points whose analysis failed
/// with the reason ([`failed_points`]).
pub fn map_json(pd: &StabilityMap, counts: (usize, usize, usize), failed: Vec<Value>) -> Value {
    let (total, found, unstable) = counts;
    let boundary = verdict_boundary(&pd.xs, &pd.ys, &pd.max_real, &pd.unstable);
    let nx = pd.xs.len();
    let rows = |v: &[f64]| -> Vec<Vec<Value>> {
        v.chunks(nx)
            .map(|r| r.iter().map(|&x| finite_or_null(x)).collect())
            .collect()
    };
    json!({
        "x": { "name": pd.x.name, "unit": pd.x.unit, "values": pd.xs },
        "y": { "name": pd.y.name, "unit": pd.y.unit, "values": pd.ys },
        "n_points": total,
        "n_with_operating_point": found,
        "n_unstable": unstable,
        "max_real": rows(&pd.max_real),
        "freq_hz": rows(&pd.freq_hz),
        "stability_boundary": boundary.iter().map(|s| json!([[s[0].0, s[0].1], [s[1].0, s[1].1]])).collect::<Vec<_>>(),
        "n_failed": failed.len(),
        "failed_points": failed,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use squeal_analysis::{Axis as Values, Eigen, GridPoint, PointSummary};

    fn gp(re: f64) -> GridPoint {
        GridPoint {
            points: vec![PointSummary {
                residual: 0.0,
                eigenvalues: vec![Eigen::new(re, 1000.0)],
                primary: true,
                family: None,
            }],
            failed: None,
        }
    }

    #[test]
    fn map_csv_rows_are_row_major_with_named_columns() {
        let x = Values::linspace("P_net", 100.0, 300.0, 3);
        let y = Values::linspace("mu_brk", 0.1, 0.2, 2);
        let points = (0..6)
            .map(|k| match k {
                4 => GridPoint::default(),
                5 => GridPoint::failed("eigenvalues: Francis QR did not converge"),
                _ => gp(k as f64 - 2.0),
            })
            .collect();
        let m = Map { x, y, points };
        let t = map_csv(&m);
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
                "family",
                "failed"
            ]
        );
        assert_eq!(t.rows.len(), 6);
        assert_eq!(t.rows[4][0], Cell::Num(200.0));
        assert_eq!(t.rows[4][1], Cell::Num(0.2));
        assert_eq!(t.rows[4][2], Cell::Int(0));
        // no operating point: no verdict, `unstable` empty as `max_real` is (not 0, "stable")
        assert_eq!(
            (&t.rows[4][6], &t.rows[4][9]),
            (&Cell::Empty, &Cell::Int(0))
        );
        assert_eq!(t.rows[0][6], Cell::Int(0));
        assert_eq!(t.rows[3][6], Cell::Int(1));
        assert_eq!(t.to_text().lines().nth(5).unwrap(), "200,0.2,0,,,,,,,0");
        // the failed point: no count, no verdict, marked
        assert_eq!((&t.rows[5][2], &t.rows[5][6]), (&Cell::Empty, &Cell::Empty));
        assert_eq!(t.rows[5][9], Cell::Int(1));
        assert_eq!(m.counts(), (6, 4, 1));
        let pd = map_plot("single_wheel", &m, &|n| {
            if n == "P_net" {
                "psi".into()
            } else {
                "-".into()
            }
        });
        assert_eq!(pd.max_real.len(), 6);
        assert!(pd.max_real[4].is_nan());
        assert_eq!(pd.x.label(), "P_net (psi)");
        let j = map_json(&pd, m.counts(), failed_points(&m));
        assert_eq!(j["max_real"].as_array().unwrap().len(), 2);
        assert!(j["max_real"][1][1].is_null());
        assert_eq!(j["n_failed"], 1);
        assert_eq!(
            j["failed_points"],
            json!([{"x": 300.0, "y": 0.2, "reason": "eigenvalues: Francis QR did not converge"}])
        );
    }
}
