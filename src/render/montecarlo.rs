//! `squeal montecarlo`: samples.csv (one row per sample), histogram.csv (unstable frequencies
//! per family), drivers.csv (rank correlations), convergence.csv, the montecarlo.json body,
//! the summary text and the data of the histogram figure. Everything comes from the library's
//! [`MonteCarlo`]; this module only lays it out.

use serde_json::Value;
use squeal_analysis::montecarlo::{MonteCarlo, SAMPLE_COLUMNS};

use crate::csv::{Cell, CsvTable};
use crate::error::CliError;
use crate::plot::histogram::Histogram;

/// Everything `squeal montecarlo` writes.
#[derive(Debug, Clone)]
pub struct MonteCarloReport {
    pub samples: CsvTable,
    pub histogram: CsvTable,
    pub drivers: CsvTable,
    pub convergence: CsvTable,
    pub json: Value,
    pub text: String,
    /// The histogram figure (`None`: no sample has an unstable oscillatory mode).
    pub figure: Option<Histogram>,
}

/// `k / n` as `0.153 [0.133, 0.177]` (Wilson 95 %), or a dash without a verdict.
fn proportion(mc: &MonteCarlo) -> String {
    match &mc.propensity {
        Some(p) => format!(
            "{:.3} [{:.3}, {:.3}] ({} of {})",
            p.value, p.low, p.high, p.successes, p.trials
        ),
        None => "– (no sample has a stability verdict)".to_string(),
    }
}

/// The report of `mc`.
pub fn montecarlo_report(mc: &MonteCarlo) -> Result<MonteCarloReport, CliError> {
    let keys: Vec<&str> = mc.parameters.iter().map(|p| p.key.as_str()).collect();
    let mut header: Vec<String> = vec![SAMPLE_COLUMNS[0].to_string()];
    header.extend(keys.iter().map(|k| k.to_string()));
    header.extend(SAMPLE_COLUMNS[1..].iter().map(|c| c.to_string()));
    let mut samples = CsvTable::new(header);
    for r in &mc.rows {
        let mut row: Vec<Cell> = vec![Cell::Int(r.index as i64)];
        row.extend(r.values.iter().map(|&v| Cell::Num(v)));
        let dominant = r.dominant();
        row.extend([
            Cell::from(r.outcome.word()),
            Cell::from(r.max_real),
            Cell::from(r.max_real_freq_hz),
            Cell::from(dominant.map(|m| m.freq_hz)),
            dominant
                .and_then(|m| m.family)
                .map_or(Cell::Empty, Cell::from),
            Cell::from(r.unstable_modes.len()),
            r.outcome.reason().map_or(Cell::Empty, Cell::from),
        ]);
        samples.push(row)?;
    }

    let h = &mc.histogram;
    let mut hist_header = vec!["bin_low_hz".to_string(), "bin_high_hz".to_string()];
    hist_header.extend(h.families.iter().map(|(f, _)| f.clone()));
    let mut histogram = CsvTable::new(hist_header);
    for b in 0..h.edges_hz.len().saturating_sub(1) {
        let mut row = vec![Cell::Num(h.edges_hz[b]), Cell::Num(h.edges_hz[b + 1])];
        row.extend(h.families.iter().map(|(_, c)| Cell::Int(c[b] as i64)));
        histogram.push(row)?;
    }

    let mut drivers = CsvTable::new([
        "parameter",
        "distribution",
        "spearman_max_real",
        "spearman_unstable",
    ]);
    for (d, p) in mc.drivers.iter().zip(&mc.parameters) {
        drivers.push(vec![
            Cell::from(d.key.as_str()),
            Cell::from(p.distribution.as_str()),
            Cell::from(d.with_max_real),
            Cell::from(d.with_unstable),
        ])?;
    }

    let mut convergence = CsvTable::new(["samples", "propensity", "low", "high", "half_width"]);
    for c in &mc.convergence {
        convergence.push(vec![
            Cell::Int(c.samples as i64),
            Cell::from(c.propensity.map(|p| p.value)),
            Cell::from(c.propensity.map(|p| p.low)),
            Cell::from(c.propensity.map(|p| p.high)),
            Cell::from(Some(c.half_width)),
        ])?;
    }

    // the JSON carries everything but the per-sample rows, which are samples.csv, and the
    // model, which is the stamp's; the scattered parameters are `scattered`, beside the
    // stamp's `parameters` (every parameter's value, the distributions' centres)
    let mut json = serde_json::to_value(mc)
        .map_err(|e| CliError::output(format!("cannot serialise the Monte Carlo study: {e}")))?;
    if let Some(o) = json.as_object_mut() {
        o.remove("rows");
        o.remove("model");
        if let Some(p) = o.remove("parameters") {
            o.insert("scattered".to_string(), p);
        }
    }

    let c = &mc.counts;
    let mut text = format!(
        "{}: Monte Carlo over {} ({} sampler, seed {}), {} samples from index {}\n\
         squeal propensity (unstable / with a verdict, Wilson 95 %): {}\n\
         samples: {} stable, {} unstable, {} undetermined, {} without an operating point, {} \
         failed, {} outside the model's constraints\n",
        mc.model,
        mc.scatter,
        mc.sampler.word(),
        mc.seed,
        c.samples,
        mc.start,
        proportion(mc),
        c.stable,
        c.unstable,
        c.undetermined,
        c.no_operating_point,
        c.failed,
        c.invalid,
    );
    let mut ranked: Vec<_> = mc.drivers.iter().collect();
    ranked.sort_by(|a, b| {
        let m = |d: &&squeal_analysis::montecarlo::Driver| d.with_max_real.map_or(-1.0, f64::abs);
        m(b).total_cmp(&m(a))
    });
    if !ranked.is_empty() {
        text.push_str("drivers (Spearman rank correlation with max Re λ, with unstable):\n");
        for d in ranked {
            let f = |v: Option<f64>| v.map_or("–".to_string(), |v| format!("{v:+.3}"));
            text.push_str(&format!(
                "  {:<24} {:>7} {:>7}\n",
                d.key,
                f(d.with_max_real),
                f(d.with_unstable)
            ));
        }
    }
    let total: u64 = h.families.iter().flat_map(|(_, c)| c.iter()).sum();
    let figure = if total > 0 && h.edges_hz.len() > 1 {
        for (f, counts) in &h.families {
            let n: u64 = counts.iter().sum();
            if n > 0 {
                let mean = counts
                    .iter()
                    .enumerate()
                    .map(|(b, &k)| k as f64 * 0.5 * (h.edges_hz[b] + h.edges_hz[b + 1]))
                    .sum::<f64>()
                    / n as f64;
                text.push_str(&format!(
                    "unstable modes, {f}: {n}, mean frequency {mean:.1} Hz\n"
                ));
            }
        }
        Some(Histogram {
            title: format!(
                "{}: unstable modes over {} samples, propensity {}",
                mc.model,
                c.samples,
                proportion(mc)
            ),
            edges_hz: h.edges_hz.clone(),
            families: h.families.clone(),
        })
    } else {
        text.push_str("no sample has an unstable oscillatory mode\n");
        None
    };
    Ok(MonteCarloReport {
        samples,
        histogram,
        drivers,
        convergence,
        json,
        text,
        figure,
    })
}
