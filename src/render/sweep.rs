//! One-parameter sweeps: sweep.csv, eigenvalues.csv, the sweep.json body and the data of the
//! root-locus figure.

use serde_json::{json, Value};
use squeal_analysis::stability::classify;
use squeal_analysis::Sweep;

use crate::csv::CsvTable;
use crate::plot::root_locus::RootLocus;
use crate::plot::Axis;
use crate::render::map::{summary_cells, SUMMARY_COLUMNS};
use crate::stamp::finite_or_null;

/// sweep.csv: `<param>`, then the map's summary columns, one row per value.
pub fn sweep_csv(s: &Sweep) -> CsvTable {
    let mut t = CsvTable::new(std::iter::once(s.param.name.as_str()).chain(SUMMARY_COLUMNS));
    for (v, p) in s.param.values.iter().zip(&s.points) {
        let mut row = vec![(*v).into()];
        row.extend(summary_cells(&p.summary()));
        t.push(row).expect("row matches header");
    }
    t
}

/// eigenvalues.csv: one row per eigenvalue: `<param>, operating_point, re, im, freq_hz,
/// damping_ratio` (operating_point indexes the points found at that value, from 0).
pub fn eigen_csv(s: &Sweep) -> CsvTable {
    let mut t = CsvTable::new([
        s.param.name.as_str(),
        "operating_point",
        "re",
        "im",
        "freq_hz",
        "damping_ratio",
    ]);
    for (v, p) in s.param.values.iter().zip(&s.points) {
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

/// The sweep.json body: the parameter with its unit and values, per value the summary and every
/// operating point's residual and eigenvalues, and the values whose analysis failed with the
/// reason (`failed_points`: `{value, reason}`).
pub fn sweep_json(s: &Sweep, unit: &str) -> Value {
    let failed: Vec<Value> = s
        .failures()
        .into_iter()
        .map(|(value, reason)| json!({ "value": value, "reason": reason }))
        .collect();
    json!({
        "param": { "name": s.param.name, "unit": unit, "values": s.param.values },
        "n_failed": failed.len(),
        "failed_points": failed,
        "points": s.points.iter().map(|p| json!({
            "summary": p.summary(),
            "operating_points": p.points.iter().map(|op| json!({
                "residual": finite_or_null(op.residual),
                "eigenvalues": op.eigenvalues,
            })).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
    })
}

/// Data of the root-locus figure: every eigenvalue with im ≥ 0 of every operating point, with
/// its class in its point's set ([`classify`]).
pub fn locus_plot(model: &str, s: &Sweep, unit: &str, max_freq_hz: Option<f64>) -> RootLocus {
    RootLocus {
        title: format!("{model}: root locus over {}", s.param.name),
        param: Axis::new(s.param.name.clone(), unit),
        values: s.param.values.clone(),
        eigenvalues: s
            .points
            .iter()
            .map(|p| {
                p.points
                    .iter()
                    .flat_map(|op| op.eigenvalues.iter().zip(classify(&op.eigenvalues)))
                    .filter(|(e, _)| e.im >= 0.0)
                    .map(|(e, g)| (e.re, e.freq_hz, g))
                    .collect()
            })
            .collect(),
        max_freq_hz,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use squeal_analysis::{Axis as Values, Eigen, GridPoint, PointSummary};

    fn gp(eigs: &[(f64, f64)]) -> GridPoint {
        GridPoint {
            points: vec![PointSummary {
                residual: 0.0,
                eigenvalues: eigs.iter().map(|&(r, i)| Eigen::new(r, i)).collect(),
                primary: true,
                family: None,
            }],
            failed: None,
        }
    }

    #[test]
    fn sweep_tables_and_locus() {
        let s = Sweep {
            param: Values::linspace("K3", 1.0, 3.0, 3),
            points: vec![
                gp(&[(-1.0, 10.0), (-1.0, -10.0), (-5.0, 0.0)]),
                gp(&[(1.0, 12.0), (1.0, -12.0)]),
                GridPoint::failed("no convergence"),
            ],
        };
        let t = sweep_csv(&s);
        assert_eq!(t.rows.len(), 3);
        assert_eq!(t.header.last().map(String::as_str), Some("failed"));
        assert_eq!(t.rows[2].last(), Some(&crate::csv::Cell::Int(1)));
        assert_eq!(eigen_csv(&s).rows.len(), 5);
        let j = sweep_json(&s, "psi/in^3");
        assert_eq!(j["n_failed"], 1);
        assert_eq!(j["failed_points"][0]["reason"], "no convergence");
        assert_eq!(j["points"][2]["summary"]["failed"], true);
        let l = locus_plot("m", &s, "psi/in^3", None);
        assert_eq!(l.eigenvalues[0].len(), 2, "conjugates with im < 0 dropped");
        // the library's classes: growing at +1 1/s, decaying at -1 1/s
        assert_eq!(l.eigenvalues[1][0].2, squeal_analysis::Growth::Growing);
        assert_eq!(l.eigenvalues[0][0].2, squeal_analysis::Growth::Decaying);
        assert_eq!(
            sweep_json(&s, "psi/in^3")["points"][1]["summary"]["unstable"],
            true
        );
    }
}
