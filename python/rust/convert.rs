//! Results for Python: small structured results as JSON text (serde_json writes every `f64` in
//! its shortest round-trip form and Python's `json` parses it back to the same `float`, so the
//! values arrive bit for bit; non-finite numbers arrive as `null`), bulk numbers (grids, time
//! histories, spectra) as `bytearray`s of native-endian `f64`/`i64`/`u8` that the Python layer
//! views as NumPy arrays without parsing.

use pyo3::prelude::*;
use pyo3::types::{PyByteArray, PyDict};
use serde::Serialize;
use serde_json::{json, Value};
use squeal_analysis::{
    Boundary, Branch, Codim2Kind, CycleBranch, EdgeCrossing, GridPoint, GridSummary, HopfPoint,
    ModeSensitivity, ModeSet, Onset, OperatingPoint, PointReport, PointShift, Sensitivities,
    Special, SpecialPoint,
};

/// A Python `dict` of named arrays.
pub struct Arrays<'py> {
    pub dict: Bound<'py, PyDict>,
}

impl<'py> Arrays<'py> {
    pub fn new(py: Python<'py>) -> Self {
        Arrays {
            dict: PyDict::new(py),
        }
    }

    fn bytes(&self, name: &str, bytes: &[u8]) -> PyResult<()> {
        let py = self.dict.py();
        self.dict.set_item(name, PyByteArray::new(py, bytes))
    }

    /// `values` as `float64`.
    pub fn f64(&self, name: &str, values: impl IntoIterator<Item = f64>) -> PyResult<()> {
        let b: Vec<u8> = values.into_iter().flat_map(f64::to_ne_bytes).collect();
        self.bytes(name, &b)
    }

    /// `values` as `int64`.
    pub fn i64(&self, name: &str, values: impl IntoIterator<Item = i64>) -> PyResult<()> {
        let b: Vec<u8> = values.into_iter().flat_map(i64::to_ne_bytes).collect();
        self.bytes(name, &b)
    }

    /// `values` as `uint8` (booleans and small codes).
    pub fn u8(&self, name: &str, values: impl IntoIterator<Item = u8>) -> PyResult<()> {
        let b: Vec<u8> = values.into_iter().collect();
        self.bytes(name, &b)
    }
}

/// The per-point summaries of a map or sweep (map.csv's columns after the axes). `family` is a
/// code per point (0: none, k: `family_labels[k − 1]`).
pub fn summaries(a: &Arrays<'_>, s: &[GridSummary]) -> PyResult<Vec<&'static str>> {
    a.i64(
        "n_operating_points",
        s.iter().map(|s| s.n_operating_points as i64),
    )?;
    a.f64("max_real", s.iter().map(|s| s.max_real))?;
    a.f64("freq_hz", s.iter().map(|s| s.freq_hz))?;
    a.f64("damping_ratio", s.iter().map(|s| s.damping_ratio))?;
    a.u8("unstable", s.iter().map(|s| s.unstable as u8))?;
    a.f64("max_residual", s.iter().map(|s| s.max_residual))?;
    let mut labels = Vec::new();
    let codes: Vec<u8> = s
        .iter()
        .map(|s| family_code(&mut labels, s.family))
        .collect();
    a.u8("family", codes)?;
    Ok(labels)
}

/// 0 for no family, else 1 + the index of `family` in `labels` (appended when new).
fn family_code(labels: &mut Vec<&'static str>, family: Option<&'static str>) -> u8 {
    let Some(f) = family else { return 0 };
    let k = labels.iter().position(|l| *l == f).unwrap_or_else(|| {
        labels.push(f);
        labels.len() - 1
    });
    // A model's families are a handful of labels (`in-phase`, `out-of-phase`, `localized`).
    u8::try_from(k + 1).expect("fewer than 255 family labels")
}

/// Every operating point of every grid point, flattened: per operating point its grid index,
/// residual, primary flag and family code (into `labels`, extended), and per eigenvalue its
/// operating point (the flat index) and `re, im, freq_hz, damping_ratio`.
pub fn grid_points(
    a: &Arrays<'_>,
    points: &[GridPoint],
    labels: &mut Vec<&'static str>,
) -> PyResult<()> {
    let ops = || {
        points
            .iter()
            .enumerate()
            .flat_map(|(i, g)| g.points.iter().map(move |p| (i, p)))
    };
    a.i64("op_index", ops().map(|(i, _)| i as i64))?;
    a.f64("op_residual", ops().map(|(_, p)| p.residual))?;
    a.u8("op_primary", ops().map(|(_, p)| p.primary as u8))?;
    let codes: Vec<u8> = ops().map(|(_, p)| family_code(labels, p.family)).collect();
    a.u8("op_family", codes)?;
    let eigs = || {
        ops()
            .enumerate()
            .flat_map(|(k, (_, p))| p.eigenvalues.iter().map(move |e| (k, e)))
    };
    a.i64("eig_op", eigs().map(|(k, _)| k as i64))?;
    a.f64("eig_re", eigs().map(|(_, e)| e.re))?;
    a.f64("eig_im", eigs().map(|(_, e)| e.im))?;
    a.f64("eig_freq_hz", eigs().map(|(_, e)| e.freq_hz))?;
    a.f64("eig_damping_ratio", eigs().map(|(_, e)| e.damping_ratio))
}

/// The operating points as a JSON list of the library's [`PointReport`] (the objects of
/// `squeal point --json`: `state` and `outputs` name → value, `stable` null with the reason in
/// `stability_undetermined` when the eigenvalues cannot be classified, `partial_contact` under
/// the compression-only law). Serialized directly, so `state` keeps the state order.
pub fn operating_points(points: &[OperatingPoint]) -> String {
    let reports: Vec<PointReport> = points.iter().map(PointReport::from).collect();
    serde_json::to_string(&reports).expect("operating point reports serialize")
}

/// Eigenvalue sensitivities: `point` (the primary operating point's [`PointReport`]), then the
/// library's `modes` (each with `eigen`, `unstable`, `condition`, `relative_gap`,
/// `not_differentiated` and its ranked `levers`), `unknowns`, `shifts` (`dx*/dp` per
/// differentiable parameter), `not_differentiable` and `method`, serialized directly.
#[derive(Serialize)]
struct SensitivitiesJson<'a> {
    point: PointReport,
    modes: &'a [ModeSensitivity],
    unknowns: &'a [(String, String)],
    shifts: &'a [PointShift],
    not_differentiable: &'a [String],
    method: &'a str,
}

/// The sensitivities as JSON ([`SensitivitiesJson`]).
pub fn sensitivities(s: &Sensitivities) -> String {
    let j = SensitivitiesJson {
        point: PointReport::from(&s.point),
        modes: &s.modes,
        unknowns: &s.unknowns,
        shifts: &s.shifts,
        not_differentiable: &s.not_differentiable,
        method: s.method,
    };
    serde_json::to_string(&j).expect("sensitivities serialize")
}

/// The modes at one operating point: `dofs`, `point` (its [`PointReport`]), `modes` (each with
/// amplitude and phase per DOF and its dominant DOFs) and `normalization`.
#[derive(Serialize)]
struct ModeSetJson<'a> {
    dofs: &'a [(String, String)],
    point: PointReport,
    modes: Vec<Value>,
    normalization: &'a str,
}

/// The mode sets as a JSON list ([`ModeSetJson`]), the point's `state` in state order.
pub fn mode_sets(sets: &[ModeSet]) -> String {
    let out: Vec<ModeSetJson<'_>> = sets.iter().map(mode_set).collect();
    serde_json::to_string(&out).expect("mode sets serialize")
}

fn mode_set(s: &ModeSet) -> ModeSetJson<'_> {
    let modes: Vec<Value> = s
        .modes
        .iter()
        .map(|m| {
            let mut j = serde_json::to_value(m).expect("modes serialize");
            let (amp, phase) = m.polar().unzip();
            j["amplitude"] = json!(amp);
            j["phase_deg"] = json!(phase);
            j["dominant_dofs"] = json!(m.dominant_dofs(&s.dofs));
            if let Some(f) = &m.family {
                // `in-phase`, `out-of-phase`, `localized` (the map's labels) rather than serde's
                // enum encoding; `label` names the instance of a localized mode.
                j["family"]["family"] = json!(f.family.grid_label());
            }
            j
        })
        .collect();
    ModeSetJson {
        dofs: &s.dofs,
        point: PointReport::from(&s.point),
        modes,
        normalization: s.normalization,
    }
}

/// One special point of an operating-point branch, as the CLI's continuation.json writes it:
/// `kind`, `param`, `value`, `after` (the branch point before it), for a Hopf point
/// `freq_hz`, `omega`, `l1`, `onset`, `re_lambda_slope`, `residual`, the parameters, the state
/// and the eigenvector (`[re, im]` pairs); for a fold `residual`, the state and the null vector.
pub fn special_point(param: &str, s: &SpecialPoint) -> Value {
    match &s.point {
        Special::Hopf(h) => json!({
            "kind": "hopf",
            "param": param,
            "value": h.value(),
            "after": s.after,
            "freq_hz": h.freq_hz,
            "omega": h.omega,
            "l1": h.l1,
            "onset": h.onset.word(),
            "re_lambda_slope": h.re_lambda_slope,
            "residual": h.residual,
            "params": h.params.iter().map(|(n, v)| json!({ "name": n, "value": v }))
                .collect::<Vec<_>>(),
            "state": named(&h.state_names, &h.state),
            "eigenvector": h.eigenvector_re.iter().zip(&h.eigenvector_im)
                .map(|(a, b)| json!([a, b])).collect::<Vec<_>>(),
        }),
        Special::Fold(f) => json!({
            "kind": "fold",
            "param": param,
            "value": f.value(),
            "after": s.after,
            "residual": f.residual,
            "state": named(&f.state_names, &f.state),
            "null_vector": f.null_vector,
        }),
    }
}

/// `{name: value}` in the order of `names`.
fn named(names: &[String], values: &[f64]) -> Value {
    Value::Object(
        names
            .iter()
            .zip(values)
            .map(|(n, v)| (n.clone(), json!(v)))
            .collect(),
    )
}

/// The keys of the CLI's continuation.json after its stamp: the parameter with its unit and
/// interval, the plotted quantity, the counts, the end of the branch, the special points and
/// the notes. (serde_json writes a non-finite number as `null`, as the CLI does.)
pub fn continuation_body(b: &Branch, unit: &str, quantity: (&str, &str)) -> Value {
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
        "special_points": b.special.iter().map(|s| special_point(&b.param.name, s))
            .collect::<Vec<_>>(),
        "notes": b.notes,
    })
}

/// `Some(true)` as 1, `Some(false)` as 0, `None` (undetermined) as NaN.
fn tri(s: Option<bool>) -> f64 {
    s.map_or(f64::NAN, |s| f64::from(u8::from(s)))
}

/// The rows of continuation.csv as arrays: `values` (the parameter), `x` (the unknowns, row
/// by row), `quantity`, `max_real`, `freq_hz`, `stable` (1, 0, NaN: undetermined),
/// `n_unstable`, `compressive`, `residual`.
pub fn branch_points(a: &Arrays<'_>, b: &Branch, quantity: &[f64]) -> PyResult<()> {
    let p = &b.points;
    a.f64("values", p.iter().map(|p| p.value))?;
    a.f64("x", p.iter().flat_map(|p| p.x.iter().copied()))?;
    a.f64("quantity", quantity.iter().copied())?;
    a.f64("max_real", p.iter().map(|p| p.max_real))?;
    a.f64("freq_hz", p.iter().map(|p| p.freq_hz))?;
    a.f64("stable", p.iter().map(|p| tri(p.stable)))?;
    a.i64("n_unstable", p.iter().map(|p| p.n_unstable as i64))?;
    a.u8("compressive", p.iter().map(|p| u8::from(p.compressive)))?;
    a.f64("residual", p.iter().map(|p| p.residual))
}

/// Short name of a codimension-2 kind: GH, DH, ZH, BT (the CLI's `label`).
fn codim2_label(k: Codim2Kind) -> &'static str {
    match k {
        Codim2Kind::GeneralizedHopf => "GH",
        Codim2Kind::DoubleHopf => "DH",
        Codim2Kind::FoldHopf => "ZH",
        Codim2Kind::BogdanovTakens => "BT",
    }
}

/// The (x, y) of an edge crossing's Hopf point.
fn crossing_xy(b: &Boundary, c: &EdgeCrossing) -> (f64, f64) {
    let get = |name: &str| {
        c.hopf
            .params
            .iter()
            .find(|(n, _)| n == name)
            .map_or(f64::NAN, |(_, v)| *v)
    };
    (get(&b.x.name), get(&b.y.name))
}

/// The keys of the CLI's boundary.json after its stamp: the box with units, the edge
/// crossings, the curves (without their points: [`boundary_points`] has them), the
/// codimension-2 points, the notes and `map_from` (the map the CLI draws under the curves;
/// `null` here, where nothing is drawn).
pub fn boundary_body(b: &Boundary, units: (&str, &str)) -> Value {
    json!({
        "x": { "name": b.x.name, "unit": units.0, "start": b.x.start, "stop": b.x.stop },
        "y": { "name": b.y.name, "unit": units.1, "start": b.y.start, "stop": b.y.stop },
        "edge_crossings": b.edge_crossings.iter().map(|c| {
            let (x, y) = crossing_xy(b, c);
            json!({
                "edge": c.edge,
                "x": x,
                "y": y,
                "freq_hz": c.hopf.freq_hz,
                "l1": c.hopf.l1,
                "onset": c.hopf.onset.word(),
                "found_by_trace": c.found_by_trace,
            })
        }).collect::<Vec<_>>(),
        "curves": b.curves.iter().map(|c| json!({
            "start_crossing": c.start,
            "end_crossing": c.end_crossing,
            "n_points": c.points.len(),
            "end": c.end,
            "message": c.message,
            "n_soft": c.points.iter().filter(|p| p.onset == Onset::Soft).count(),
            "n_hard": c.points.iter().filter(|p| p.onset == Onset::Hard).count(),
        })).collect::<Vec<_>>(),
        "codim2_points": b.codim2.iter().map(|c| json!({
            "kind": c.kind,
            "label": codim2_label(c.kind),
            "curve": c.curve,
            "x": c.x,
            "y": c.y,
            "freq_hz": c.freq_hz,
            "second_freq_hz": c.second_freq_hz,
        })).collect::<Vec<_>>(),
        "notes": b.notes,
        "map_from": Value::Null,
    })
}

/// The rows of boundary.csv as arrays: `curve` (index of the traced curve), `x`, `y`,
/// `freq_hz`, `omega`, `l1`; the onset words are returned (`soft`, `hard`, `degenerate`).
pub fn boundary_points(a: &Arrays<'_>, b: &Boundary) -> PyResult<Vec<&'static str>> {
    let rows = || {
        b.curves
            .iter()
            .enumerate()
            .flat_map(|(i, c)| c.points.iter().map(move |p| (i, p)))
    };
    a.i64("curve", rows().map(|(i, _)| i as i64))?;
    a.f64("x", rows().map(|(_, p)| p.x))?;
    a.f64("y", rows().map(|(_, p)| p.y))?;
    a.f64("freq_hz", rows().map(|(_, p)| p.freq_hz))?;
    a.f64("omega", rows().map(|(_, p)| p.omega))?;
    a.f64("l1", rows().map(|(_, p)| p.l1))?;
    Ok(rows().map(|(_, p)| p.onset.word()).collect())
}

/// The keys of the CLI's cycles.json after its stamp: the branch (points, special points,
/// operating points, why it ended), the parameter's unit, the counts and the Hopf point it
/// started from (`null` for a start from a time history).
pub fn cycles_body(b: &CycleBranch, unit: &str, hopf: Option<&HopfPoint>) -> Value {
    let mut j = serde_json::to_value(b).expect("cycle branches serialize");
    let (n, stable, unstable) = b.counts();
    j["param_unit"] = json!(unit);
    j["n_points"] = json!(n);
    j["n_stable"] = json!(stable);
    j["n_unstable"] = json!(unstable);
    j["hopf_point"] = match hopf {
        Some(h) => serde_json::to_value(h).expect("Hopf points serialize"),
        None => Value::Null,
    };
    j
}
