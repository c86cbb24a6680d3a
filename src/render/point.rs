//! Operating points (`squeal point`, and the point of each `squeal modes` set) as text and JSON.

use serde_json::{json, Value};
use squeal_analysis::stability::{least_stable, spectral_radius, verdict, Verdict};
use squeal_analysis::OperatingPoint;

use crate::stamp::finite_or_null;

/// JSON object of `(name, value)` pairs, non-finite values `null`.
pub fn named_values(v: &[(String, f64)]) -> Value {
    Value::Object(
        v.iter()
            .map(|(k, x)| (k.clone(), finite_or_null(*x)))
            .collect(),
    )
}

/// JSON body of one operating point: `state` (name → value), `residual`, `stable` (`null` with
/// the reason in `stability_undetermined` when the eigenvalues cannot be classified),
/// `max_real`, `eigenvalues` (re, im, freq_hz, damping_ratio), `outputs`, `primary`,
/// `compressive`, `min_contact_compression`, `compression_only`, `partial_contact`.
pub fn operating_point_json(p: &OperatingPoint) -> Value {
    let v = verdict(&p.eigenvalues);
    json!({
        "state": named_values(&p.state),
        "residual": finite_or_null(p.residual),
        "stable": v.stable(),
        "stability_undetermined": v.reason(),
        "max_real": finite_or_null(least_stable(&p.eigenvalues).map_or(f64::NAN, |i| p.eigenvalues[i].re)),
        "eigenvalues": serde_json::to_value(&p.eigenvalues).expect("eigenvalues serialize"),
        "outputs": named_values(&p.outputs),
        "primary": p.primary,
        "compressive": p.compressive,
        "min_contact_compression": p.min_contact_compression.map_or(Value::Null, finite_or_null),
        "compression_only": p.compression_only,
        "partial_contact": p.partial_contact(),
    })
}

/// Human-readable listing of operating points and their eigenvalues (one per conjugate pair,
/// least stable first).
pub fn operating_points_text(model: &str, points: &[OperatingPoint]) -> String {
    let mut s = format!(
        "{model}: {} operating point{}\n",
        points.len(),
        if points.len() == 1 { "" } else { "s" }
    );
    for (k, p) in points.iter().enumerate() {
        s.push_str(&format!(
            "\noperating point {}{} — {} (relative residual {:.3e}; contact {})\n  state:\n",
            k + 1,
            if p.primary { " (primary)" } else { "" },
            match verdict(&p.eigenvalues) {
                Verdict::Stable => "stable".to_string(),
                Verdict::Unstable => "UNSTABLE".to_string(),
                Verdict::Undetermined(why) => format!("stability undetermined: {why}"),
            },
            p.residual,
            match p.min_contact_compression {
                None => "none".to_string(),
                Some(c) if p.compressive => format!("compressive everywhere, min a − R_o|b| = {c:.4e} in"),
                Some(c) if p.compression_only => format!("PARTIAL (compression-only law): min a − R_o|b| = {c:.4e} in, the rim has separated; forces from the part in contact, linearized with the moving contact boundary"),
                Some(c) => format!("NOT compressive everywhere: min a − R_o|b| = {c:.4e} in (the rim would separate)"),
            }
        ));
        for (n, v) in &p.state {
            s.push_str(&format!("    {n:<12} {v:>14.6e}\n"));
        }
        if !p.outputs.is_empty() {
            s.push_str("  derived:\n");
            for (n, v) in &p.outputs {
                s.push_str(&format!("    {n:<12} {v:>14.6e}\n"));
            }
        }
        let mut eigs: Vec<_> = p.eigenvalues.iter().filter(|e| e.im >= 0.0).collect();
        eigs.sort_by(|a, b| b.re.total_cmp(&a.re));
        s.push_str("  eigenvalues (one per conjugate pair, least stable first):\n");
        s.push_str(&format!(
            "    {:>14} {:>14} {:>11} {:>10}\n",
            "re (1/s)", "im (rad/s)", "freq (Hz)", "damping"
        ));
        let rho = spectral_radius(&p.eigenvalues);
        for e in eigs {
            s.push_str(&format!(
                "    {:>14.6e} {:>14.6e} {:>11.3} {:>10.5}{}\n",
                e.re,
                e.im,
                e.freq_hz,
                e.damping_ratio,
                if !e.is_resolved_in(rho) {
                    "  <- not resolved"
                } else if e.is_unstable_in(rho) {
                    "  <- unstable"
                } else {
                    ""
                }
            ));
        }
    }
    s
}
