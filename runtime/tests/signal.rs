//! Tests of `squeal_runtime::signal` on synthetic signals with known answers.

use squeal_runtime::signal::*;
use squeal_testkit::Rng;
use std::f64::consts::PI;

/// `A e^{σt} sin(2π f t + φ) + offset` sampled at `t = i·dt`, `i = 0 .. n`.
fn damped_sine(a: f64, sigma: f64, f: f64, phi: f64, offset: f64, dt: f64, n: usize) -> Vec<f64> {
    (0..n)
        .map(|i| {
            let t = i as f64 * dt;
            a * (sigma * t).exp() * (2.0 * PI * f * t + phi).sin() + offset
        })
        .collect()
}

fn rel(a: f64, b: f64) -> f64 {
    ((a - b) / b).abs()
}

/// Growth rate and frequency recovered for σ < 0, σ = 0, σ > 0 over ≈ 300 cycles at 180 Hz.
#[test]
fn growth_rate_and_frequency_recovered() {
    let f = 180.0;
    for &dt in &[1e-5, 5e-5, 1e-4] {
        for &sigma in &[-3.0, 0.0, 3.0] {
            let n = (300.37 / f / dt) as usize;
            let x = damped_sine(0.02, sigma, f, 0.7, 1.5, dt, n);
            let env = envelope(&x, dt).unwrap();
            // ~600 half periods.
            assert!(env.len() > 590 && env.len() < 602, "{} points", env.len());
            let t_end = (n - 1) as f64 * dt;
            let fit = fit_growth_rate(&env, 0.0, t_end).unwrap();
            if sigma == 0.0 {
                assert!(
                    fit.rate_per_s.abs() < 0.005 * 3.0,
                    "dt {dt}: sigma {} for a steady sine",
                    fit.rate_per_s
                );
            } else {
                assert!(
                    rel(fit.rate_per_s, sigma) < 0.005,
                    "dt {dt}: sigma {} vs {sigma}",
                    fit.rate_per_s
                );
                // Measured ≈ 1e-6: guard the centre-line correction of `envelope`.
                assert!(rel(fit.rate_per_s, sigma) < 1e-4, "{}", fit.rate_per_s);
            }
            assert!(
                fit.r_squared > 0.999 || sigma == 0.0,
                "r² {}",
                fit.r_squared
            );
            assert!(rel(fit.amplitude0, 0.02) < 0.01, "A0 {}", fit.amplitude0);

            let spec = spectrum(&x, dt).unwrap();
            let (fd, _) = dominant_frequency(&spec, 10.0, 1000.0).unwrap();
            assert!(rel(fd, f) < 0.001, "dt {dt} sigma {sigma}: f {fd}");
            // Much finer than one bin (≈ 0.6 Hz) for the steady sine.
            if sigma == 0.0 {
                assert!((fd - f).abs() < 0.02 * spec.bin_width_hz(), "f {fd}");
            }
        }
    }
}

#[test]
fn spectrum_of_pure_sine_on_and_between_bins() {
    let dt = 1e-4;
    let n = 10_000; // bin width 1 Hz
                    // On a bin: the raw spectrum peak is the amplitude.
    let x = damped_sine(2.5, 0.0, 180.0, 0.3, -4.0, dt, n);
    let spec = spectrum(&x, dt).unwrap();
    assert_eq!(spec.freq_hz.len(), n / 2 + 1);
    assert_eq!(spec.amplitude.len(), n / 2 + 1);
    assert!((spec.bin_width_hz() - 1.0).abs() < 1e-12);
    let k = spec
        .amplitude
        .iter()
        .enumerate()
        .max_by(|a, b| a.1.total_cmp(b.1))
        .unwrap()
        .0;
    assert!((spec.freq_hz[k] - 180.0).abs() < 1e-9);
    assert!(rel(spec.amplitude[k], 2.5) < 0.02, "{}", spec.amplitude[k]);
    // The offset is removed: DC bin is tiny.
    assert!(spec.amplitude[0] < 1e-6, "DC {}", spec.amplitude[0]);

    // Between bins (worst case, half a bin off) with a little deterministic noise: the corrected
    // amplitude is within 2 % and the frequency within a small fraction of the bin.
    for &f in &[180.5, 180.25, 179.9, 1234.56] {
        let mut rng = Rng(42);
        let x: Vec<f64> = damped_sine(2.5, 0.0, f, 1.1, 0.0, dt, n)
            .into_iter()
            .map(|v| v + 0.01 * rng.range(-1.0, 1.0))
            .collect();
        let spec = spectrum(&x, dt).unwrap();
        let raw_max = spec.amplitude.iter().cloned().fold(0.0, f64::max);
        let (fd, amp) = dominant_frequency(&spec, 0.0, 5000.0).unwrap();
        assert!((fd - f).abs() < 0.01, "f {fd} vs {f}");
        assert!(rel(amp, 2.5) < 0.02, "amplitude {amp} (raw max {raw_max})");
        assert!(amp >= raw_max);
    }
}

#[test]
fn dominant_frequency_respects_band() {
    let dt = 1e-4;
    let n = 8192;
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 * dt;
            3.0 * (2.0 * PI * 100.0 * t).sin() + 0.5 * (2.0 * PI * 730.0 * t).sin()
        })
        .collect();
    let spec = spectrum(&x, dt).unwrap();
    let (f1, a1) = dominant_frequency(&spec, 0.0, 5000.0).unwrap();
    assert!(
        (f1 - 100.0).abs() < 0.05 && rel(a1, 3.0) < 0.02,
        "{f1} {a1}"
    );
    let (f2, a2) = dominant_frequency(&spec, 400.0, 1000.0).unwrap();
    assert!(
        (f2 - 730.0).abs() < 0.05 && rel(a2, 0.5) < 0.02,
        "{f2} {a2}"
    );
}

#[test]
fn envelope_independent_of_dc_offset() {
    let dt = 2e-5;
    let n = 50_000;
    let base = damped_sine(0.01, -2.0, 180.0, 0.2, 0.0, dt, n);
    let shifted: Vec<f64> = base.iter().map(|v| v + 250.0).collect();
    let e0 = envelope(&base, dt).unwrap();
    let e1 = envelope(&shifted, dt).unwrap();
    assert_eq!(e0.len(), e1.len());
    for (a, b) in e0.iter().zip(&e1) {
        assert!((a.0 - b.0).abs() < 1e-3 * dt, "t {} vs {}", a.0, b.0);
        assert!((a.1 - b.1).abs() < 1e-6 * a.1, "A {} vs {}", a.1, b.1);
    }
    // Peaks are half a period apart and follow the analytic envelope.
    for w in e0.windows(2) {
        assert!(((w[1].0 - w[0].0) - 0.5 / 180.0).abs() < 1e-3 / 180.0);
    }
    for &(t, a) in &e0 {
        // Peak of e^{σt} sin: amplitude factor ω/sqrt(ω²+σ²) ≈ 1 for σ ≪ ω.
        assert!(rel(a, 0.01 * (-2.0 * t).exp()) < 2e-3, "t {t}: {a}");
    }
}

#[test]
fn tracker_matches_batch_envelope() {
    let dt = 3e-5;
    let mut rng = Rng(7);
    let x: Vec<f64> = damped_sine(0.5, 1.5, 180.0, 2.0, 0.8, dt, 40_000)
        .into_iter()
        .map(|v| v + 1e-3 * rng.range(-1.0, 1.0))
        .collect();
    let level = envelope_level(&x).unwrap();
    assert!((level - 0.8).abs() < 1e-4, "level {level}");
    let batch = envelope_about(&x, dt, level).unwrap();
    assert_eq!(batch, envelope(&x, dt).unwrap());
    let mut tracker = EnvelopeTracker::new(dt, level).unwrap();
    let mut emitted = Vec::new();
    for &v in &x {
        if let Some(p) = tracker.push(v).unwrap() {
            emitted.push(p);
        }
    }
    assert_eq!(tracker.samples_seen(), x.len());
    assert!(batch.len() > 400);
    assert_eq!(tracker.peaks(), batch.as_slice());
    assert_eq!(emitted, batch);
    // Also on a coarsely sampled signal (few samples per half period) and one starting at a crossing.
    let coarse = damped_sine(1.0, 0.0, 180.0, 0.0, 0.0, 1e-3, 500);
    let mut t2 = EnvelopeTracker::new(1e-3, 0.0).unwrap();
    for &v in &coarse {
        t2.push(v).unwrap();
    }
    assert_eq!(t2.into_peaks(), envelope_about(&coarse, 1e-3, 0.0).unwrap());
}

/// Van der Pol oscillator `x'' − μω(1 − x²)x' + ω²x = 0`, integrated with RK4: limit cycle of
/// amplitude 2 + O(μ²) and angular frequency ω(1 − μ²/16 + O(μ⁴)).
fn van_der_pol(mu: f64, f: f64, dt: f64, n: usize, offset: f64) -> Vec<f64> {
    let w = 2.0 * PI * f;
    let rhs = |s: [f64; 2]| [s[1], mu * w * (1.0 - s[0] * s[0]) * s[1] - w * w * s[0]];
    let mut s = [0.05, 0.0];
    let mut out = Vec::with_capacity(n);
    for _ in 0..n {
        out.push(s[0] + offset);
        let k1 = rhs(s);
        let k2 = rhs([s[0] + 0.5 * dt * k1[0], s[1] + 0.5 * dt * k1[1]]);
        let k3 = rhs([s[0] + 0.5 * dt * k2[0], s[1] + 0.5 * dt * k2[1]]);
        let k4 = rhs([s[0] + dt * k3[0], s[1] + dt * k3[1]]);
        for j in 0..2 {
            s[j] += dt / 6.0 * (k1[j] + 2.0 * k2[j] + 2.0 * k3[j] + k4[j]);
        }
    }
    out
}

#[test]
fn van_der_pol_limit_cycle_detected() {
    let (mu, f, dt) = (0.1, 180.0, 1e-5);
    let n = (300.0 / f / dt) as usize;
    let x = van_der_pol(mu, f, dt, n, 3.0);
    let lc = detect_limit_cycle(&x, dt, &LimitCycleOptions::default())
        .unwrap()
        .expect("limit cycle");
    assert!(rel(lc.amplitude, 2.0) < 0.01, "amplitude {}", lc.amplitude);
    let f_lc = f * (1.0 - mu * mu / 16.0);
    assert!(rel(lc.freq_hz, f_lc) < 1e-3, "f {} vs {f_lc}", lc.freq_hz);
    assert!((lc.mean - 3.0).abs() < 0.01, "mean {}", lc.mean);
    // Growth from 0.05 at rate μω/2 ≈ 56.5 /s needs ≈ ln(40)/56.5 ≈ 0.065 s, then settles.
    assert!(
        lc.t_settled > 0.05 && lc.t_settled < 0.5 * n as f64 * dt,
        "{}",
        lc.t_settled
    );
    // The spectrum agrees on the frequency.
    let spec = spectrum(&x[n / 2..], dt).unwrap();
    let (fd, _) = dominant_frequency(&spec, 50.0, 500.0).unwrap();
    assert!(rel(fd, f_lc) < 1e-3, "spectral f {fd}");
    // The early, still growing part is not a limit cycle.
    let early = &x[..(0.06 / dt) as usize];
    assert_eq!(
        detect_limit_cycle(early, dt, &LimitCycleOptions::default()).unwrap(),
        None
    );
}

#[test]
fn saturating_envelope_detected_with_settling_time() {
    let (a_inf, tau, f, dt) = (0.4, 0.15, 180.0, 5e-5);
    let n = (2.0 / dt) as usize;
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let t = i as f64 * dt;
            -7.0 + a_inf * (1.0 - (-t / tau).exp()) * (2.0 * PI * f * t + 0.4).sin()
        })
        .collect();
    let lc = detect_limit_cycle(&x, dt, &LimitCycleOptions::default())
        .unwrap()
        .expect("limit cycle");
    assert!(
        rel(lc.amplitude, a_inf) < 0.002,
        "amplitude {}",
        lc.amplitude
    );
    assert!(rel(lc.freq_hz, f) < 1e-4, "f {}", lc.freq_hz);
    assert!((lc.mean + 7.0).abs() < 1e-3, "mean {}", lc.mean);
    // The reference is the tail mean amplitude A∞ (1 − d), d = (τ / 1 s)(e^{−1/τ} − e^{−2/τ}) the
    // mean deficit over the tail 1 s ..= 2 s; the envelope is within tol of it from
    // t = τ ln(1 / (tol + d)) on.
    let d = tau * ((-1.0 / tau).exp() - (-2.0 / tau).exp());
    let t_expected = tau * (1.0 / (0.01 + d)).ln();
    assert!(
        (lc.t_settled - t_expected).abs() < 2.0 / f,
        "t_settled {} vs {t_expected}",
        lc.t_settled
    );
    // A tighter tolerance settles later.
    let tight = LimitCycleOptions {
        tolerance: 2e-3,
        ..Default::default()
    };
    let lc2 = detect_limit_cycle(&x, dt, &tight)
        .unwrap()
        .expect("limit cycle");
    assert!(
        (lc2.t_settled - tau * (1.0 / (2e-3 + d)).ln()).abs() < 2.0 / f,
        "{}",
        lc2.t_settled
    );
    // min_amplitude above the amplitude rejects it.
    let big = LimitCycleOptions {
        min_amplitude: 1.0,
        ..Default::default()
    };
    assert_eq!(detect_limit_cycle(&x, dt, &big).unwrap(), None);
}

#[test]
fn growing_decaying_and_resting_records_are_not_limit_cycles() {
    let (f, dt) = (180.0, 5e-5);
    let n = (300.0 / f / dt) as usize;
    let opts = LimitCycleOptions::default();
    for &sigma in &[-3.0, -0.1, 0.1, 3.0] {
        let x = damped_sine(1.0, sigma, f, 0.0, 2.0, dt, n);
        assert_eq!(
            detect_limit_cycle(&x, dt, &opts).unwrap(),
            None,
            "sigma {sigma}"
        );
    }
    // A steady sine is one (sanity check of the same record generator).
    let x = damped_sine(1.0, 0.0, f, 0.0, 2.0, dt, n);
    let lc = detect_limit_cycle(&x, dt, &opts).unwrap().unwrap();
    assert!(rel(lc.amplitude, 1.0) < 1e-3 && rel(lc.freq_hz, f) < 1e-4);
    assert!(lc.t_settled < 2.0 / f);
    // Constant signal, and a constant with round-off chatter.
    assert_eq!(detect_limit_cycle(&vec![5.0; n], dt, &opts).unwrap(), None);
    let mut rng = Rng(3);
    let chatter: Vec<f64> = (0..n).map(|_| 5.0 + 1e-15 * rng.range(-1.0, 1.0)).collect();
    assert_eq!(detect_limit_cycle(&chatter, dt, &opts).unwrap(), None);
    // Too few cycles in the tail.
    let short = damped_sine(1.0, 0.0, f, 0.0, 0.0, dt, (6.0 / f / dt) as usize);
    assert_eq!(detect_limit_cycle(&short, dt, &opts).unwrap(), None);
}

#[test]
fn asymmetric_limit_cycle_uses_half_peak_to_peak() {
    // Fundamental plus second harmonic: positive and negative peaks differ, the cycle does not.
    let (f, dt) = (180.0, 2e-5);
    let n = (100.0 / f / dt) as usize;
    let x: Vec<f64> = (0..n)
        .map(|i| {
            let w = 2.0 * PI * f * i as f64 * dt;
            w.sin() + 0.3 * (2.0 * w).cos()
        })
        .collect();
    let lc = detect_limit_cycle(&x, dt, &LimitCycleOptions::default())
        .unwrap()
        .expect("limit cycle");
    let max = x.iter().cloned().fold(f64::MIN, f64::max);
    let min = x.iter().cloned().fold(f64::MAX, f64::min);
    assert!(
        rel(lc.amplitude, 0.5 * (max - min)) < 1e-3,
        "{}",
        lc.amplitude
    );
    assert!(rel(lc.freq_hz, f) < 1e-4);
}

#[test]
fn decimate_keeps_every_kth_sample() {
    let x: Vec<usize> = (0..10).collect();
    assert_eq!(decimate(&x, 3).unwrap(), vec![0, 3, 6, 9]);
    assert_eq!(decimate(&x, 1).unwrap(), x);
    assert_eq!(decimate(&x, 20).unwrap(), vec![0]);
    assert!(decimate(&x, 0).is_err());
    // Decimated record still gives the right frequency with the new dt.
    let dt = 1e-5;
    let y = damped_sine(1.0, 0.0, 180.0, 0.0, 0.0, dt, 200_000);
    let d = decimate(&y, 10).unwrap();
    let (fd, _) = dominant_frequency(&spectrum(&d, 10.0 * dt).unwrap(), 0.0, 1000.0).unwrap();
    assert!(rel(fd, 180.0) < 1e-4);
}

#[test]
fn bad_inputs_are_errors() {
    let good = damped_sine(1.0, 0.0, 180.0, 0.0, 0.0, 1e-4, 1000);
    let mut nan = good.clone();
    nan[17] = f64::NAN;
    let mut inf = good.clone();
    inf[3] = f64::INFINITY;

    // spectrum
    assert!(matches!(
        spectrum(&[], 1e-4),
        Err(SignalError::TooFewSamples { .. })
    ));
    assert!(matches!(
        spectrum(&[1.0, 2.0, 3.0], 1e-4),
        Err(SignalError::TooFewSamples { got: 3, .. })
    ));
    assert!(matches!(
        spectrum(&nan, 1e-4),
        Err(SignalError::NonFiniteSample { index: 17, .. })
    ));
    for dt in [0.0, -1e-4, f64::NAN, f64::INFINITY] {
        assert!(matches!(
            spectrum(&good, dt),
            Err(SignalError::InvalidSampleInterval { .. })
        ));
        assert!(envelope(&good, dt).is_err());
        assert!(detect_limit_cycle(&good, dt, &LimitCycleOptions::default()).is_err());
        assert!(EnvelopeTracker::new(dt, 0.0).is_err());
    }
    let msg = spectrum(&inf, 1e-4).unwrap_err().to_string();
    assert!(
        msg.contains("spectrum") && msg.contains("sample 3"),
        "{msg}"
    );

    // dominant_frequency
    let spec = spectrum(&good, 1e-4).unwrap();
    assert!(dominant_frequency(&spec, 500.0, 100.0).is_err());
    assert!(dominant_frequency(&spec, -1.0, 100.0).is_err());
    assert!(dominant_frequency(&spec, 0.0, f64::NAN).is_err());
    assert!(matches!(
        dominant_frequency(&spec, 1e6, 2e6),
        Err(SignalError::NoPeak { .. })
    ));
    let flat = spectrum(&[2.0; 64], 1e-4).unwrap();
    assert!(flat.amplitude.iter().all(|a| a.is_finite()));
    assert!(matches!(
        dominant_frequency(&flat, 0.0, 1e4),
        Err(SignalError::NoPeak { .. })
    ));

    // envelope
    assert!(envelope(&[1.0, 2.0], 1e-4).is_err());
    assert!(matches!(
        envelope(&nan, 1e-4),
        Err(SignalError::NonFiniteSample { index: 17, .. })
    ));
    assert!(envelope_about(&good, 1e-4, f64::NAN).is_err());
    assert_eq!(envelope(&[2.0; 100], 1e-4).unwrap(), vec![]);
    let mut tr = EnvelopeTracker::new(1e-4, 0.0).unwrap();
    tr.push(1.0).unwrap();
    assert!(matches!(
        tr.push(f64::NAN),
        Err(SignalError::NonFiniteSample { index: 1, .. })
    ));
    assert_eq!(tr.samples_seen(), 1);
    assert!(EnvelopeTracker::new(1e-4, f64::INFINITY).is_err());

    // fit_growth_rate
    let env = envelope(&good, 1e-4).unwrap();
    assert!(fit_growth_rate(&env, 0.1, 0.05).is_err());
    assert!(fit_growth_rate(&env, f64::NAN, 0.05).is_err());
    assert!(matches!(
        fit_growth_rate(&env, 0.0, 0.004),
        Err(SignalError::TooFewEnvelopePoints { .. })
    ));
    assert!(matches!(
        fit_growth_rate(&[(0.0, 1.0), (0.1, 0.0), (0.2, 1.0)], 0.0, 1.0),
        Err(SignalError::InvalidEnvelopePoint { index: 1, .. })
    ));
    assert!(fit_growth_rate(&[(0.0, 1.0), (0.1, -2.0), (0.2, 1.0)], 0.0, 1.0).is_err());
    assert!(fit_growth_rate(&[(0.5, 1.0), (0.5, 2.0), (0.5, 1.0)], 0.0, 1.0).is_err());
    // Points outside the window are ignored even if their amplitude is bad.
    let fit =
        fit_growth_rate(&[(0.0, -1.0), (1.0, 1.0), (2.0, 1.0), (3.0, 1.0)], 0.5, 3.0).unwrap();
    assert_eq!(fit.rate_per_s, 0.0);
    assert_eq!(fit.r_squared, 1.0);
    assert!((fit.amplitude0 - 1.0).abs() < 1e-15);

    // detect_limit_cycle options and lengths
    assert!(detect_limit_cycle(&good[..10], 1e-4, &LimitCycleOptions::default()).is_err());
    assert!(detect_limit_cycle(&inf, 1e-4, &LimitCycleOptions::default()).is_err());
    for bad in [
        LimitCycleOptions {
            tail_fraction: 0.0,
            ..Default::default()
        },
        LimitCycleOptions {
            tail_fraction: 1.5,
            ..Default::default()
        },
        LimitCycleOptions {
            tail_fraction: f64::NAN,
            ..Default::default()
        },
        LimitCycleOptions {
            tolerance: 0.0,
            ..Default::default()
        },
        LimitCycleOptions {
            tolerance: f64::INFINITY,
            ..Default::default()
        },
        LimitCycleOptions {
            min_cycles: 0,
            ..Default::default()
        },
        LimitCycleOptions {
            min_amplitude: -1.0,
            ..Default::default()
        },
    ] {
        assert!(
            matches!(
                detect_limit_cycle(&good, 1e-4, &bad),
                Err(SignalError::InvalidParameter { .. })
            ),
            "{bad:?}"
        );
    }
    assert!(mean(&[]).is_err());
}

#[test]
fn exact_growth_fit_on_exponential_points() {
    let pts: Vec<(f64, f64)> = (0..20)
        .map(|i| (0.01 * i as f64, 0.3 * (4.0 * 0.01 * i as f64).exp()))
        .collect();
    let fit = fit_growth_rate(&pts, 0.0, 1.0).unwrap();
    assert!((fit.rate_per_s - 4.0).abs() < 1e-10);
    assert!((fit.amplitude0 - 0.3).abs() < 1e-12);
    assert!(fit.r_squared > 1.0 - 1e-12);
    // Window selects a sub-range.
    let sub = fit_growth_rate(&pts, 0.05, 0.1).unwrap();
    assert!((sub.rate_per_s - 4.0).abs() < 1e-9);
}
