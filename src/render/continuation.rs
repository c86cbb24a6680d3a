//! Continuation of operating points: continuation.csv, the continuation.json body, the summary
//! text and the data of the branch figure.

use serde_json::{json, Value};
use squeal_analysis::{Branch, Special};

use crate::csv::{Cell, CsvTable};
use crate::plot::branch::{BranchPlot, Mark};
use crate::plot::Axis;
use crate::stamp::finite_or_null;

/// The columns of continuation.csv after the parameter, the unknowns and the plotted quantity.
pub const POINT_COLUMNS: [&str; 6] = [
    "max_real",
    "freq_hz",
    "stability",
    "n_unstable",
    "compressive",
    "residual",
];

/// continuation.csv: `<param>`, the operating point's unknowns by name (DOFs, first-order
/// states), the plotted quantity `quantity` when it is not one of them, then [`POINT_COLUMNS`];
/// one row per branch point, in branch order.
pub fn continuation_csv(b: &Branch, quantity: &str, values: &[f64]) -> CsvTable {
    let extra = !b.unknowns.iter().any(|u| u == quantity);
    let mut header: Vec<&str> = vec![b.param.name.as_str()];
    header.extend(b.unknowns.iter().map(String::as_str));
    if extra {
        header.push(quantity);
    }
    header.extend(POINT_COLUMNS);
    let mut t = CsvTable::new(header);
    for (p, q) in b.points.iter().zip(values) {
        let mut row: Vec<Cell> = vec![p.value.into()];
        row.extend(p.x.iter().map(|v| Cell::from(*v)));
        if extra {
            row.push((*q).into());
        }
        row.extend([
            p.max_real.into(),
            p.freq_hz.into(),
            p.stability_word().into(),
            p.n_unstable.into(),
            p.compressive.into(),
            p.residual.into(),
        ]);
        t.push(row).expect("row matches header");
    }
    t
}

/// One special point as JSON: `kind`, `param`, `value`, `after` (the branch point before it),
/// for a Hopf point `freq_hz`, `omega`, `l1`, `onset`, `re_lambda_slope`, the state and the
/// eigenvector; for a fold the state and the null vector.
pub fn special_json(param: &str, s: &squeal_analysis::SpecialPoint) -> Value {
    match &s.point {
        Special::Hopf(h) => json!({
            "kind": "hopf",
            "param": param,
            "value": finite_or_null(h.value()),
            "after": s.after,
            "freq_hz": finite_or_null(h.freq_hz),
            "omega": finite_or_null(h.omega),
            "l1": finite_or_null(h.l1),
            "onset": h.onset.word(),
            "re_lambda_slope": finite_or_null(h.re_lambda_slope),
            "residual": finite_or_null(h.residual),
            "params": h.params.iter().map(|(n, v)| json!({ "name": n, "value": v }))
                .collect::<Vec<_>>(),
            "state": named(&h.state_names, &h.state),
            "eigenvector": h.eigenvector_re.iter().zip(&h.eigenvector_im)
                .map(|(a, b)| json!([a, b])).collect::<Vec<_>>(),
        }),
        Special::Fold(f) => json!({
            "kind": "fold",
            "param": param,
            "value": finite_or_null(f.value()),
            "after": s.after,
            "residual": finite_or_null(f.residual),
            "state": named(&f.state_names, &f.state),
            "null_vector": f.null_vector,
        }),
    }
}

fn named(names: &[String], values: &[f64]) -> Value {
    Value::Object(
        names
            .iter()
            .zip(values)
            .map(|(n, v)| (n.clone(), finite_or_null(*v)))
            .collect(),
    )
}

/// The continuation.json body: the parameter with its unit and interval, the end of the
/// branch, the counts, the special points and the notes.
pub fn continuation_json(b: &Branch, unit: &str, quantity: (&str, &str)) -> Value {
    let (n_stable, n_unstable) = (
        b.points.iter().filter(|p| p.stable == Some(true)).count(),
        b.points.iter().filter(|p| p.stable == Some(false)).count(),
    );
    json!({
        "param": { "name": b.param.name, "unit": unit, "start": b.param.start,
                   "stop": b.param.stop },
        "quantity": { "name": quantity.0, "unit": quantity.1 },
        "n_points": b.points.len(),
        "n_stable": n_stable,
        "n_unstable": n_unstable,
        "end": { "reason": b.end.reason, "message": b.end.message },
        "special_points": b.special.iter().map(|s| special_json(&b.param.name, s))
            .collect::<Vec<_>>(),
        "notes": b.notes,
    })
}

/// The summary lines: what was continued and where it ended, then one line per special point.
pub fn summary(model: &str, b: &Branch, unit: &str) -> String {
    let u = if unit.is_empty() || unit == "-" {
        String::new()
    } else {
        format!(" {unit}")
    };
    let mut s = format!(
        "{model}: continuation of {} from {} to {}: {} points; {}",
        b.param.name,
        crate::csv::format_number(b.param.start),
        crate::csv::format_number(b.param.stop),
        b.points.len(),
        b.end.message
    );
    if b.special.is_empty() {
        s.push_str("\n  no fold or Hopf point on the branch");
    }
    for sp in &b.special {
        match &sp.point {
            Special::Hopf(h) => s.push_str(&format!(
                "\n  Hopf point at {}={:.6}{u}: {:.3} Hz, l1 = {:.4e} ({} onset{})",
                b.param.name,
                h.value(),
                h.freq_hz,
                h.l1,
                h.onset.word(),
                match h.onset {
                    squeal_analysis::Onset::Soft => ": supercritical, a small stable cycle",
                    squeal_analysis::Onset::Hard => ": subcritical, a jump with hysteresis",
                    squeal_analysis::Onset::Degenerate => ": l1 = 0, not decided at this order",
                }
            )),
            Special::Fold(f) => s.push_str(&format!(
                "\n  fold at {}={:.6}{u}: the branch turns back (two operating points merge)",
                b.param.name,
                f.value()
            )),
        }
    }
    for n in &b.notes {
        s.push_str(&format!("\n  note: {n}"));
    }
    s
}

/// Data of the branch figure: the quantity and max Re λ against the parameter, stable and
/// unstable segments, the special points.
pub fn branch_plot(
    model: &str,
    b: &Branch,
    unit: &str,
    quantity: (&str, &str),
    values: &[f64],
) -> BranchPlot {
    let marks = b
        .special
        .iter()
        .filter_map(|sp| {
            // the special point's quantity: interpolated between its neighbours
            let i = sp.after;
            let (a, c) = (b.points.get(i)?, b.points.get(i + 1).or(b.points.get(i))?);
            let (qa, qc) = (values[i], values[(i + 1).min(values.len() - 1)]);
            let v = sp.point.value();
            let t = if c.value != a.value {
                ((v - a.value) / (c.value - a.value)).clamp(0.0, 1.0)
            } else {
                0.0
            };
            Some(match &sp.point {
                Special::Hopf(h) => Mark {
                    value: v,
                    quantity: qa + t * (qc - qa),
                    label: format!("H {:.1} Hz, l1 {:+.2e}", h.freq_hz, h.l1),
                    kind: match h.onset {
                        squeal_analysis::Onset::Soft => crate::plot::branch::MarkKind::HopfSoft,
                        squeal_analysis::Onset::Hard => crate::plot::branch::MarkKind::HopfHard,
                        squeal_analysis::Onset::Degenerate => {
                            crate::plot::branch::MarkKind::HopfDegenerate
                        }
                    },
                },
                Special::Fold(_) => Mark {
                    value: v,
                    quantity: qa + t * (qc - qa),
                    label: "fold".into(),
                    kind: crate::plot::branch::MarkKind::Fold,
                },
            })
        })
        .collect();
    BranchPlot {
        title: format!("{model}: operating points along {}", b.param.name),
        param: Axis::new(b.param.name.clone(), unit),
        quantity: Axis::new(quantity.0, quantity.1),
        values: b.points.iter().map(|p| p.value).collect(),
        quantity_values: values.to_vec(),
        max_real: b.points.iter().map(|p| p.max_real).collect(),
        stable: b.points.iter().map(|p| p.stable).collect(),
        marks,
    }
}
