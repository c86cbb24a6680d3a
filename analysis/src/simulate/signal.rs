//! Post-processing of the analysed signal of a time history: spectrum and dominant frequency,
//! envelope growth rate, limit cycle, amplitude at the end of the run.

use squeal_runtime::signal::{
    detect_limit_cycle, dominant_frequency, fit_growth_rate, spectrum, LimitCycleOptions,
    SignalError,
};

use crate::simulate::result::{LimitCycleInfo, SimSummary, SpectrumData};

/// The automatic growth-fit window ([`auto_fit_window`]) skips this fraction of the time
/// before its end (transients of the other modes).
pub const TRANSIENT_FRACTION: f64 = 0.2;
/// The growth fit of a growing record stops where the envelope first reaches this fraction of
/// its maximum (the small-amplitude, linear part of the growth).
pub const GROWTH_FIT_CEILING: f64 = 0.1;

/// Settings of the signal post-processing.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SignalSettings {
    /// Sample interval of the analysed signal (s).
    pub dt: f64,
    /// Equilibrium value of the signal (operating point), if known: the envelope is measured
    /// about it. `None`: about the record's centre line.
    pub level: Option<f64>,
    /// Explicit growth-fit window (s from the start), or automatic.
    pub fit_window: Option<(f64, f64)>,
}

/// Post-processing of the analysed signal `x` (samples `dt` apart, from t = 0):
///
/// * spectrum (Hann window, [`spectrum`]) of the whole record, dominant frequency (interpolated
///   peak, [`dominant_frequency`]) between two bins and the Nyquist frequency;
/// * envelope `|x − level|` (one peak per half period; about the record's centre line when
///   the motion does not cross `level` often enough), growth rate σ (1/s) by a least-squares
///   fit of `ln A = ln A0 + σ t` over `set.fit_window` or [`auto_fit_window`];
/// * limit cycle over the last half of the record ([`detect_limit_cycle`], 1 % tolerance,
///   ≥ 5 cycles): amplitude, frequency, mean;
/// * signal amplitude: half the peak-to-peak range over the final
///   max(10 % of the record, two periods of the dominant frequency).
///
/// `envelope`: precomputed envelope points (from an [`squeal_runtime::signal::EnvelopeTracker`] during the run), or
/// `None` to compute them here. Returns the summary fields and the spectrum (full band).
pub fn analyse_signal(
    x: &[f64],
    set: &SignalSettings,
    envelope: Option<Vec<(f64, f64)>>,
) -> (SimSummary, SpectrumData) {
    let mut sum = SimSummary::empty();
    let mut spec = SpectrumData::default();
    let n = x.len();
    if n < 8 {
        let why = format!("only {n} signal samples: no post-processing");
        sum.growth_rate_reason = Some(not_enough_cycles(&why));
        sum.notes.push(why);
        return (sum, spec);
    }
    let t_rec = (n - 1) as f64 * set.dt;
    match spectrum(x, set.dt) {
        Ok(s) => {
            let bw = s.bin_width_hz();
            let fmax = s.freq_hz.last().copied().unwrap_or(0.0);
            match dominant_frequency(&s, 2.0 * bw, fmax) {
                Ok(pk) => {
                    sum.dominant_freq_hz = pk.0;
                }
                Err(e) => sum.notes.push(format!("dominant frequency: {e}")),
            }
            spec.freq_hz = s.freq_hz;
            spec.amplitude = s.amplitude;
        }
        Err(e) => sum.notes.push(format!("spectrum: {e}")),
    }
    let mut env = match (envelope, set.level) {
        (Some(e), _) => e,
        (None, Some(l)) => squeal_runtime::signal::envelope_about(x, set.dt, l).unwrap_or_default(),
        (None, None) => Vec::new(),
    };
    if env.len() < 2 * squeal_runtime::signal::MIN_FIT_POINTS {
        // The motion does not cross the operating-point value (e.g. Coulomb friction holds the
        // system at a shifted position): measure the envelope about the record's centre line.
        if let Ok(e) = squeal_runtime::signal::envelope(x, set.dt) {
            if e.len() > env.len() {
                env = e;
                sum.notes
                    .push("envelope measured about the record's centre line".to_string());
            }
        }
    }
    let lc = detect_limit_cycle(x, set.dt, &LimitCycleOptions::default());
    match lc {
        Ok(Some(c)) => {
            sum.limit_cycle = Some(LimitCycleInfo {
                amplitude: c.amplitude,
                freq_hz: c.freq_hz,
                mean: c.mean,
                t_settled: c.t_settled,
            })
        }
        Ok(None) => {}
        Err(e) => sum.notes.push(format!("limit cycle: {e}")),
    }
    let (ta, tb) = match set.fit_window {
        Some(w) => w,
        None => auto_fit_window(&env, t_rec),
    };
    sum.growth_fit_window = Some((ta, tb));
    match fit_growth_rate(&env, ta, tb) {
        Ok(f) => {
            sum.growth_rate = f.rate_per_s;
            sum.growth_r_squared = f.r_squared;
        }
        Err(e) => {
            sum.growth_rate_reason = Some(match &e {
                SignalError::TooFewEnvelopePoints { got, .. } => not_enough_cycles(&format!(
                    "{got} envelope peak(s) in the fit window {ta:.4}–{tb:.4} s; a peak is half a \
                     cycle: lengthen the run or the fit window"
                )),
                other => format!("no growth-rate fit: {other}"),
            });
            sum.notes.push(format!("growth rate: {e}"));
        }
    }
    let period = if sum.dominant_freq_hz.is_finite() && sum.dominant_freq_hz > 0.0 {
        1.0 / sum.dominant_freq_hz
    } else {
        0.0
    };
    let tail = ((0.1 * n as f64) as usize)
        .max((2.0 * period / set.dt).ceil() as usize)
        .min((0.25 * n as f64) as usize)
        .clamp(2, n);
    let (lo, hi) = x[n - tail..]
        .iter()
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), &v| {
            (a.min(v), b.max(v))
        });
    sum.signal_amplitude = 0.5 * (hi - lo);
    (sum, spec)
}

/// The reason of an undefined growth rate when the record holds too few oscillations to fit one.
fn not_enough_cycles(detail: &str) -> String {
    format!(
        "not enough cycles to fit a growth rate (needs ≥ {} envelope peaks in the fit window; {detail})",
        squeal_runtime::signal::MIN_FIT_POINTS
    )
}

/// Automatic growth-fit window (s) over the envelope points `env` of a record of length
/// `t_rec` (s). A *growing* record (mean of the last three envelope points more than twice the
/// mean of the first three) is fitted from `TRANSIENT_FRACTION · t_b` to `t_b`, the first time
/// the envelope reaches [`GROWTH_FIT_CEILING`] of its maximum (if at least eight points lie
/// before it; else `t_b = t_rec`): the small-amplitude growth, before saturation. Otherwise the
/// window is `TRANSIENT_FRACTION · t_e .. t_e`, `t_e` the time of the last envelope point (the
/// oscillation may stop before the record ends, e.g. when Coulomb friction makes it stick).
pub fn auto_fit_window(env: &[(f64, f64)], t_rec: f64) -> (f64, f64) {
    let t_e = env.last().map_or(t_rec, |p| p.0);
    let whole = (TRANSIENT_FRACTION * t_e, t_e);
    if env.len() < 6 {
        return whole;
    }
    let head = env[..3].iter().map(|p| p.1).sum::<f64>() / 3.0;
    let tail = env[env.len() - 3..].iter().map(|p| p.1).sum::<f64>() / 3.0;
    if tail <= 2.0 * head {
        return whole;
    }
    let amax = env.iter().map(|p| p.1).fold(0.0, f64::max);
    match env.iter().position(|p| p.1 >= GROWTH_FIT_CEILING * amax) {
        Some(k) if k >= 8 => (TRANSIENT_FRACTION * env[k].0, env[k].0),
        _ => whole,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use squeal_runtime::signal::EnvelopeTracker;

    /// `level + A(t) sin(2π f t)` with `A = a0 e^{σt} / (1 + a0 (e^{σt} − 1)/a_lc)`: exponential
    /// growth at rate σ from a0, saturating at a_lc (logistic).
    fn logistic(n: usize, dt: f64, sigma: f64, a0: f64, a_lc: f64) -> Vec<f64> {
        (0..n)
            .map(|i| {
                let t = i as f64 * dt;
                let e = (sigma * t).exp();
                let a = a0 * e / (1.0 + a0 * (e - 1.0) / a_lc);
                1000.0 + a * (2.0 * std::f64::consts::PI * 200.0 * t).sin()
            })
            .collect()
    }

    #[test]
    fn growth_then_limit_cycle_is_recognised() {
        let dt = 5e-5;
        let x = logistic(60_000, dt, 15.0, 1e-4, 100.0);
        let set = SignalSettings {
            dt,
            level: Some(1000.0),
            fit_window: None,
        };
        let (s, spec) = analyse_signal(&x, &set, None);
        // Automatic window: the small-amplitude part (envelope below 10 % of its maximum).
        let (ta, tb) = s.growth_fit_window.unwrap();
        assert!(tb < 1.4 && ta < tb, "{ta} {tb}");
        assert!((s.growth_rate - 15.0).abs() < 0.15, "{}", s.growth_rate);
        let lc = s.limit_cycle.expect("limit cycle");
        assert!((lc.amplitude - 100.0).abs() < 0.5, "{lc:?}");
        assert!((lc.freq_hz - 200.0).abs() < 0.05, "{lc:?}");
        assert!((lc.mean - 1000.0).abs() < 0.5, "{lc:?}");
        assert!(
            (s.dominant_freq_hz - 200.0).abs() < 0.1,
            "{}",
            s.dominant_freq_hz
        );
        assert!((s.signal_amplitude - 100.0).abs() < 0.5);
        assert_eq!(spec.freq_hz.len(), spec.amplitude.len());
        // The same from a streaming tracker.
        let mut tr = EnvelopeTracker::new(dt, 1000.0).unwrap();
        for &v in &x {
            tr.push(v).unwrap();
        }
        let (s2, _) = analyse_signal(&x, &set, Some(tr.into_peaks()));
        assert_eq!(s2.growth_rate, s.growth_rate);
    }

    #[test]
    fn decaying_record_and_explicit_window() {
        let dt = 1e-4;
        let x: Vec<f64> = (0..5000)
            .map(|i| {
                let t = i as f64 * dt;
                (-8.0 * t).exp() * (2.0 * std::f64::consts::PI * 150.0 * t).cos()
            })
            .collect();
        let mut set = SignalSettings {
            dt,
            level: Some(0.0),
            fit_window: None,
        };
        let (s, _) = analyse_signal(&x, &set, None);
        assert!((s.growth_rate + 8.0).abs() < 0.01, "{}", s.growth_rate);
        assert!(s.limit_cycle.is_none());
        set.fit_window = Some((0.1, 0.2));
        let (s, _) = analyse_signal(&x, &set, None);
        assert_eq!(s.growth_fit_window, Some((0.1, 0.2)));
        assert!((s.growth_rate + 8.0).abs() < 0.01);
        // Too short a record: nothing, with a note, no panic.
        let (s, _) = analyse_signal(&x[..5], &set, None);
        assert!(s.growth_rate.is_nan() && !s.notes.is_empty());
        let why = s.growth_rate_reason.unwrap();
        assert!(
            why.starts_with("not enough cycles to fit a growth rate (needs ≥ 3"),
            "{why}"
        );
    }

    #[test]
    fn too_few_cycles_give_a_reason_not_a_nan() {
        // Regression: `simulate --t-end 0.01` printed "growth rate NaN 1/s": one cycle of 150 Hz
        let dt = 1e-5;
        let x: Vec<f64> = (0..700)
            .map(|i| (2.0 * std::f64::consts::PI * 150.0 * i as f64 * dt).sin())
            .collect();
        let set = SignalSettings {
            dt,
            level: Some(0.0),
            fit_window: None,
        };
        let (s, _) = analyse_signal(&x, &set, None);
        assert!(s.growth_rate.is_nan());
        let why = s.growth_rate_reason.clone().unwrap();
        assert!(why.starts_with("not enough cycles to fit a growth rate (needs ≥ 3 envelope peaks in the fit window; "), "{why}");
        let j = serde_json::to_value(&s).unwrap();
        assert!(j["growth_rate"].is_null());
        assert_eq!(j["growth_rate_reason"], why.as_str());
        // a fitted rate has no reason
        let x: Vec<f64> = (0..50_000)
            .map(|i| (2.0 * std::f64::consts::PI * 150.0 * i as f64 * dt).sin())
            .collect();
        let (s, _) = analyse_signal(&x, &set, None);
        assert!(s.growth_rate.is_finite() && s.growth_rate_reason.is_none());
        assert!(serde_json::to_value(&s).unwrap()["growth_rate_reason"].is_null());
    }
}
