//! Signal post-processing of time histories (paper Sec. IV.C: "response histories have been computed
//! to … evaluate stability of limit cycles … and determine response amplitudes").
//!
//! Everything here is a pure function of a uniformly sampled real signal `x[i] = x(i·dt)`, with the
//! sample interval `dt` in seconds and the samples in the unit of the quantity itself (in, rad, lb,
//! …); times are in s from the first sample, frequencies in Hz, growth rates in 1/s. Nothing here
//! knows about brake models, so the same routines serve any state or output of a time history.
//!
//! * [`spectrum`] / [`dominant_frequency`]: Hann-windowed one-sided amplitude spectrum and its
//!   interpolated peak (frequency accurate to a small fraction of a bin, amplitude corrected for
//!   scalloping).
//! * [`envelope`] / [`envelope_about`] / [`EnvelopeTracker`]: one peak of `|x − level|` per half
//!   period (batch, or streaming during a long integration with the same result).
//! * [`fit_growth_rate`]: least-squares `ln A = ln A0 + σ t` on an envelope (σ > 0 ⇒ growth).
//! * [`detect_limit_cycle`]: settled constant-amplitude oscillation at the end of a record.
//! * [`decimate`], [`mean`], [`envelope_level`]: small helpers.
//!
//! Bad input (too few samples, non-finite samples, non-positive `dt`, empty frequency band, …) gives
//! a [`SignalError`]; no function panics or returns NaN for finite input.
//!
//! No routine iterates to convergence: each makes a fixed number of passes over its input (the
//! FFT is O(n log n), the fits are closed-form least squares), so none can hang; the work is
//! bounded by the record length the caller passes.

use rustfft::{num_complex::Complex, FftPlanner};

/// Error of the signal post-processing routines; each message names the function and the
/// offending argument.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum SignalError {
    /// The record is shorter than the routine needs.
    #[error("{what}: need at least {min} samples, got {got}")]
    TooFewSamples {
        what: &'static str,
        got: usize,
        min: usize,
    },
    /// A sample is NaN or infinite.
    #[error("{what}: sample {index} is not finite ({value})")]
    NonFiniteSample {
        what: &'static str,
        index: usize,
        value: f64,
    },
    /// `dt` is zero, negative or not finite.
    #[error("{what}: sample interval dt must be positive and finite, got {dt} s")]
    InvalidSampleInterval { what: &'static str, dt: f64 },
    /// A scalar argument or option is out of its documented range.
    #[error("{what}: invalid `{name}` = {value}: {reason}")]
    InvalidParameter {
        what: &'static str,
        name: &'static str,
        value: f64,
        reason: &'static str,
    },
    /// The spectrum has no bin, or only zero amplitude, in the requested band.
    #[error("dominant_frequency: no spectral peak in [{f_min}, {f_max}] Hz: {reason}")]
    NoPeak {
        f_min: f64,
        f_max: f64,
        reason: &'static str,
    },
    /// An envelope point has a non-finite time or a non-positive / non-finite amplitude.
    #[error(
        "fit_growth_rate: envelope point {index} (t = {t} s, amplitude = {amplitude}) is invalid: \
         the time must be finite and the amplitude positive and finite"
    )]
    InvalidEnvelopePoint {
        index: usize,
        t: f64,
        amplitude: f64,
    },
    /// Too few envelope points in the fitting window.
    #[error(
        "fit_growth_rate: only {got} envelope points with distinct times in [{t_start}, {t_end}] s, \
         need at least {min}"
    )]
    TooFewEnvelopePoints {
        got: usize,
        min: usize,
        t_start: f64,
        t_end: f64,
    },
}

/// Minimum record length of [`spectrum`].
pub const MIN_SPECTRUM_SAMPLES: usize = 4;
/// Minimum record length of [`envelope`] / [`envelope_about`] (one interior sample).
pub const MIN_ENVELOPE_SAMPLES: usize = 3;
/// Minimum number of envelope points used by [`fit_growth_rate`].
pub const MIN_FIT_POINTS: usize = 3;
/// Minimum record length of [`detect_limit_cycle`].
pub const MIN_LIMIT_CYCLE_SAMPLES: usize = 16;
/// A limit-cycle amplitude at or below this fraction of `max |x|` over the analysed tail is treated
/// as round-off chatter of a signal at rest, not as an oscillation.
pub const TRIVIAL_RELATIVE_AMPLITUDE: f64 = 1e-9;

fn check_dt(what: &'static str, dt: f64) -> Result<(), SignalError> {
    if dt.is_finite() && dt > 0.0 {
        Ok(())
    } else {
        Err(SignalError::InvalidSampleInterval { what, dt })
    }
}

fn check_samples(what: &'static str, x: &[f64], min: usize) -> Result<(), SignalError> {
    if x.len() < min {
        return Err(SignalError::TooFewSamples {
            what,
            got: x.len(),
            min,
        });
    }
    if let Some((index, &value)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(SignalError::NonFiniteSample { what, index, value });
    }
    Ok(())
}

fn check_level(what: &'static str, level: f64) -> Result<(), SignalError> {
    if level.is_finite() {
        Ok(())
    } else {
        Err(SignalError::InvalidParameter {
            what,
            name: "level",
            value: level,
            reason: "the reference level must be finite",
        })
    }
}

/// Arithmetic mean of the samples (unit of `x`). Errors on an empty record or a non-finite sample.
pub fn mean(x: &[f64]) -> Result<f64, SignalError> {
    check_samples("mean", x, 1)?;
    Ok(x.iter().sum::<f64>() / x.len() as f64)
}

/// Keeps every `k`-th sample, starting with the first: `out[j] = x[j·k]`. The decimated record has
/// the sample interval `k·dt`. No anti-alias filtering is applied (use it on records that are
/// oversampled for the frequencies of interest, e.g. RK4 output with a stability-limited step).
/// `k = 1` returns a copy; `k = 0` is an error.
pub fn decimate<T: Clone>(x: &[T], k: usize) -> Result<Vec<T>, SignalError> {
    if k == 0 {
        return Err(SignalError::InvalidParameter {
            what: "decimate",
            name: "k",
            value: 0.0,
            reason: "the decimation factor must be at least 1",
        });
    }
    Ok(x.iter().step_by(k).cloned().collect())
}

// ---------------------------------------------------------------------------------------------
// Spectrum
// ---------------------------------------------------------------------------------------------

/// One-sided amplitude spectrum returned by [`spectrum`].
#[derive(Debug, Clone, PartialEq)]
pub struct Spectrum {
    /// Bin frequencies `k / (N dt)` in Hz, `k = 0 ..= N/2`.
    pub freq_hz: Vec<f64>,
    /// Amplitude of each bin in the unit of the signal: a sine of amplitude `A` exactly on a bin
    /// gives `A` there (between bins the raw value drops by up to 15 % — Hann scalloping —
    /// which [`dominant_frequency`] corrects).
    pub amplitude: Vec<f64>,
}

impl Spectrum {
    /// Bin spacing `1 / (N dt)` in Hz.
    pub fn bin_width_hz(&self) -> f64 {
        if self.freq_hz.len() >= 2 {
            self.freq_hz[1] - self.freq_hz[0]
        } else {
            0.0
        }
    }
}

/// One-sided amplitude spectrum of `x` (sample interval `dt` in s).
///
/// The mean is removed, the record is multiplied by the periodic Hann window
/// `w[n] = ½ (1 − cos(2π n / N))`, transformed with an FFT (`X_k = Σ x_n w_n e^{−2πi kn/N}`), and
/// scaled by the coherent gain of the window: `amplitude[k] = 2 |X_k| / Σ w` for `0 < k < N/2`,
/// `|X_k| / Σ w` for `k = 0` and (even `N`) `k = N/2`. Thus a sine `A sin(2π f t)` with `f` on a bin
/// gives `amplitude = A` at that bin. Frequencies are `k / (N dt)` Hz, `k = 0 ..= ⌊N/2⌋`.
///
/// Errors: fewer than [`MIN_SPECTRUM_SAMPLES`] samples, a non-finite sample, `dt` not positive.
pub fn spectrum(x: &[f64], dt: f64) -> Result<Spectrum, SignalError> {
    const WHAT: &str = "spectrum";
    check_dt(WHAT, dt)?;
    check_samples(WHAT, x, MIN_SPECTRUM_SAMPLES)?;
    let n = x.len();
    let m = x.iter().sum::<f64>() / n as f64;
    let two_pi_over_n = 2.0 * std::f64::consts::PI / n as f64;
    let mut buf: Vec<Complex<f64>> = x
        .iter()
        .enumerate()
        .map(|(i, &v)| {
            let w = 0.5 - 0.5 * (two_pi_over_n * i as f64).cos();
            Complex::new((v - m) * w, 0.0)
        })
        .collect();
    FftPlanner::<f64>::new()
        .plan_fft_forward(n)
        .process(&mut buf);
    // Sum of the periodic Hann window is exactly N/2.
    let coherent = n as f64 / 2.0;
    let half = n / 2;
    let df = 1.0 / (n as f64 * dt);
    let mut freq_hz = Vec::with_capacity(half + 1);
    let mut amplitude = Vec::with_capacity(half + 1);
    for (k, c) in buf.iter().take(half + 1).enumerate() {
        let one_sided = if k == 0 || (n.is_multiple_of(2) && k == half) {
            1.0
        } else {
            2.0
        };
        freq_hz.push(k as f64 * df);
        amplitude.push(one_sided * c.norm() / coherent);
    }
    Ok(Spectrum { freq_hz, amplitude })
}

/// Magnitude of the normalized Hann-window kernel at an offset of `delta` bins from the tone:
/// `|sinc(δ) / (1 − δ²)|` (1 at δ = 0, 0.8488 at δ = ½).
fn hann_kernel(delta: f64) -> f64 {
    let d = delta.abs();
    if d < 1e-12 {
        return 1.0;
    }
    let pd = std::f64::consts::PI * d;
    (pd.sin() / pd / (1.0 - d * d)).abs()
}

/// Dominant frequency (Hz) and amplitude (unit of the signal) of `spec` within the band
/// `f_min ..= f_max` Hz.
///
/// The largest bin `k` in the band is refined with the two-bin interpolation that is exact for a
/// single tone under the Hann window (Grandke 1983): with `α = a_{k±1} / a_k` the larger neighbour,
/// the tone lies `δ = ±(2α − 1)/(α + 1)` bins from `k` (clamped to `0 ≤ |δ| ≤ ½`); the returned
/// amplitude is `a_k / |W(δ)|`, `W` the Hann kernel, which removes the scalloping loss. For a
/// record of many cycles the frequency error is a tiny fraction of the bin width `1/(N dt)`.
/// Neighbours outside the band are used for the interpolation if they exist. A peak at the ends of
/// the spectrum (DC or Nyquist bin) is returned without interpolation.
///
/// Errors: `f_min`/`f_max` non-finite, `f_min < 0` or `f_min > f_max`, no bin in the band, or a
/// band of zero amplitude (e.g. a constant signal).
pub fn dominant_frequency(
    spec: &Spectrum,
    f_min: f64,
    f_max: f64,
) -> Result<(f64, f64), SignalError> {
    const WHAT: &str = "dominant_frequency";
    if !f_min.is_finite() || f_min < 0.0 {
        return Err(SignalError::InvalidParameter {
            what: WHAT,
            name: "f_min",
            value: f_min,
            reason: "must be finite and non-negative (Hz)",
        });
    }
    if !f_max.is_finite() || f_max < f_min {
        return Err(SignalError::InvalidParameter {
            what: WHAT,
            name: "f_max",
            value: f_max,
            reason: "must be finite and not below f_min (Hz)",
        });
    }
    if spec.freq_hz.len() != spec.amplitude.len() {
        return Err(SignalError::InvalidParameter {
            what: WHAT,
            name: "spec.amplitude.len()",
            value: spec.amplitude.len() as f64,
            reason: "must equal spec.freq_hz.len()",
        });
    }
    if let Some(&a) = spec.amplitude.iter().find(|a| !a.is_finite() || **a < 0.0) {
        return Err(SignalError::InvalidParameter {
            what: WHAT,
            name: "spec.amplitude",
            value: a,
            reason: "amplitudes must be finite and non-negative",
        });
    }
    let mut best: Option<usize> = None;
    for (k, &f) in spec.freq_hz.iter().enumerate() {
        if f >= f_min && f <= f_max && best.is_none_or(|b| spec.amplitude[k] > spec.amplitude[b]) {
            best = Some(k);
        }
    }
    let k = best.ok_or(SignalError::NoPeak {
        f_min,
        f_max,
        reason: "no spectral bin lies in the band",
    })?;
    let a = &spec.amplitude;
    if a[k] <= 0.0 {
        return Err(SignalError::NoPeak {
            f_min,
            f_max,
            reason: "the amplitude is zero throughout the band",
        });
    }
    if k == 0 || k + 1 >= a.len() {
        return Ok((spec.freq_hz[k], a[k]));
    }
    let (alpha, sign) = if a[k + 1] >= a[k - 1] {
        (a[k + 1] / a[k], 1.0)
    } else {
        (a[k - 1] / a[k], -1.0)
    };
    // alpha ≤ 1 unless a neighbour outside the band is larger; clamp to the bin half-width.
    let delta = sign * ((2.0 * alpha - 1.0) / (alpha + 1.0)).clamp(0.0, 0.5);
    let df = spec.freq_hz[k + 1] - spec.freq_hz[k];
    Ok((spec.freq_hz[k] + delta * df, a[k] / hann_kernel(delta)))
}

// ---------------------------------------------------------------------------------------------
// Envelope
// ---------------------------------------------------------------------------------------------

/// Parabolic refinement of a half-cycle extremum from its sample `y0` and neighbours `ym`, `yp`
/// (deviations from the level, signed); `s` = ±1 is the half-cycle's sign. Returns the offset in
/// samples (|δ| ≤ ½) and the refined |deviation|.
fn refine_peak(ym: f64, y0: f64, yp: f64, s: f64) -> (f64, f64) {
    let (ym, y0, yp) = (s * ym, s * y0, s * yp);
    let curvature = ym - 2.0 * y0 + yp;
    if curvature < 0.0 {
        let delta = (0.5 * (ym - yp) / curvature).clamp(-0.5, 0.5);
        let value = y0 - 0.25 * (ym - yp) * delta;
        (delta, value.max(y0))
    } else {
        (0.0, y0)
    }
}

#[inline]
fn half_cycle_sign(y: f64) -> bool {
    y >= 0.0
}

/// Amplitude envelope of `x` about its centre line: see [`envelope_about`], with
/// `level = envelope_level(x)` (the mean, corrected for growing or decaying records). A constant
/// offset in `x` therefore does not change the result.
///
/// Errors: fewer than [`MIN_ENVELOPE_SAMPLES`] samples, a non-finite sample, `dt` not positive.
pub fn envelope(x: &[f64], dt: f64) -> Result<Vec<(f64, f64)>, SignalError> {
    const WHAT: &str = "envelope";
    check_dt(WHAT, dt)?;
    check_samples(WHAT, x, MIN_ENVELOPE_SAMPLES)?;
    let level = level_unchecked(x);
    Ok(envelope_unchecked(x, dt, level))
}

/// Centre line (unit of `x`) about which [`envelope`] measures the peaks.
///
/// Starts from the mean `m` of `x` and corrects it once: with `v_j` the signed extrema of `x − m`
/// (one per half period, as in [`envelope_about`]), the level is `m + mean_j (v_j + v_{j+1}) / 2`,
/// the average midpoint of adjacent opposite peaks. The plain mean of a growing or decaying
/// oscillation is off its centre by up to ≈ A_max / (ω T) (A_max the largest amplitude, T the
/// record length), which would distort the small peaks of the record by that absolute amount;
/// the midpoint correction removes this to first order. With fewer than two peaks it is the mean.
/// For records spanning many decades of amplitude (growth from a tiny perturbation to a limit
/// cycle), prefer [`envelope_about`] with the known equilibrium value.
///
/// Errors: an empty record or a non-finite sample.
pub fn envelope_level(x: &[f64]) -> Result<f64, SignalError> {
    check_samples("envelope_level", x, 1)?;
    Ok(level_unchecked(x))
}

fn level_unchecked(x: &[f64]) -> f64 {
    let m = x.iter().sum::<f64>() / x.len() as f64;
    let peaks = signed_peaks(x, 1.0, m);
    if peaks.len() < 2 {
        return m;
    }
    let correction = peaks
        .windows(2)
        .map(|w| 0.5 * (w[0].1 + w[1].1))
        .sum::<f64>()
        / (peaks.len() - 1) as f64;
    m + correction
}

/// Amplitude envelope of `x` about a given reference `level` (unit of `x`): one point per half
/// period, `(t_p, |x(t_p) − level|)` with `t_p` in s from the first sample.
///
/// The record is split into half cycles at the sign changes of `y = x − level` (a sample with
/// `y ≥ 0` counts as positive). For each half cycle bounded by sign changes on both sides (the
/// partial first and last ones are dropped) the sample of largest `|y|` is located (first one on a
/// tie) and refined by a parabola through it and its two neighbours, which gives the extremum time
/// and value to well below one sample interval. Use this form (or [`EnvelopeTracker`], which gives
/// bit-identical points) when the equilibrium value is known, e.g. the operating point of a model.
///
/// Errors: fewer than [`MIN_ENVELOPE_SAMPLES`] samples, a non-finite sample or level, `dt` not
/// positive.
pub fn envelope_about(x: &[f64], dt: f64, level: f64) -> Result<Vec<(f64, f64)>, SignalError> {
    const WHAT: &str = "envelope_about";
    check_dt(WHAT, dt)?;
    check_level(WHAT, level)?;
    check_samples(WHAT, x, MIN_ENVELOPE_SAMPLES)?;
    Ok(envelope_unchecked(x, dt, level))
}

fn envelope_unchecked(x: &[f64], dt: f64, level: f64) -> Vec<(f64, f64)> {
    signed_peaks(x, dt, level)
        .into_iter()
        .map(|(t, v)| (t, v.abs()))
        .collect()
}

/// Extrema `(t, x(t) − level)` (signed) of the complete half cycles of `x − level`.
fn signed_peaks(x: &[f64], dt: f64, level: f64) -> Vec<(f64, f64)> {
    let y: Vec<f64> = x.iter().map(|&v| v - level).collect();
    let crossings: Vec<usize> = (1..y.len())
        .filter(|&j| half_cycle_sign(y[j]) != half_cycle_sign(y[j - 1]))
        .collect();
    let mut out = Vec::with_capacity(crossings.len().saturating_sub(1));
    for w in crossings.windows(2) {
        let (start, end) = (w[0], w[1]);
        let s = if half_cycle_sign(y[start]) { 1.0 } else { -1.0 };
        let mut best = start;
        for i in start + 1..end {
            if s * y[i] > s * y[best] {
                best = i;
            }
        }
        // start ≥ 1 and best < end ≤ len − 1, so both neighbours exist.
        let (delta, amp) = refine_peak(y[best - 1], y[best], y[best + 1], s);
        out.push(((best as f64 + delta) * dt, s * amp));
    }
    out
}

/// Candidate extremum of the current half cycle of an [`EnvelopeTracker`].
#[derive(Debug, Clone, Copy)]
struct Candidate {
    index: usize,
    prev: f64,
    value: f64,
    next: Option<f64>,
}

/// Streaming version of [`envelope_about`] for use during long integrations: push the samples one
/// at a time; the tracker keeps O(1) state besides the list of completed peaks and produces
/// exactly (bit for bit) the points `envelope_about(x, dt, level)` gives on the same samples.
///
/// ```
/// use squeal_runtime::signal::{envelope_about, EnvelopeTracker};
/// let dt = 1e-4;
/// let x: Vec<f64> = (0..2000).map(|i| 0.3 + (2.0 * std::f64::consts::PI * 180.0 * i as f64 * dt).sin()).collect();
/// let mut tracker = EnvelopeTracker::new(dt, 0.3).unwrap();
/// for &v in &x {
///     tracker.push(v).unwrap();
/// }
/// assert_eq!(tracker.peaks(), envelope_about(&x, dt, 0.3).unwrap().as_slice());
/// ```
#[derive(Debug, Clone)]
pub struct EnvelopeTracker {
    dt: f64,
    level: f64,
    /// Number of samples pushed so far.
    count: usize,
    /// Deviation of the previous sample from the level.
    prev: f64,
    /// Sign of the current half cycle (`None` before the first sample).
    sign: Option<bool>,
    /// `true` once the current half cycle started at a sign change (so it is complete when it ends).
    bounded: bool,
    candidate: Option<Candidate>,
    peaks: Vec<(f64, f64)>,
}

impl EnvelopeTracker {
    /// New tracker for samples `dt` seconds apart, measuring `|x − level|`. Times of the peaks are
    /// in s from the first pushed sample. Errors on a non-positive `dt` or non-finite `level`.
    pub fn new(dt: f64, level: f64) -> Result<Self, SignalError> {
        const WHAT: &str = "EnvelopeTracker::new";
        check_dt(WHAT, dt)?;
        check_level(WHAT, level)?;
        Ok(Self {
            dt,
            level,
            count: 0,
            prev: 0.0,
            sign: None,
            bounded: false,
            candidate: None,
            peaks: Vec::new(),
        })
    }

    /// Pushes the next sample. Returns the envelope point `(t, amplitude)` completed by this sample
    /// (the extremum of the half cycle that this sample's sign change closes), if any. A non-finite
    /// sample is rejected with an error and leaves the tracker unchanged.
    pub fn push(&mut self, x: f64) -> Result<Option<(f64, f64)>, SignalError> {
        if !x.is_finite() {
            return Err(SignalError::NonFiniteSample {
                what: "EnvelopeTracker::push",
                index: self.count,
                value: x,
            });
        }
        let y = x - self.level;
        let sign = half_cycle_sign(y);
        let n = self.count;
        let mut completed = None;
        match self.sign {
            Some(current) if current == sign => {
                let s = if sign { 1.0 } else { -1.0 };
                if let Some(c) = self.candidate.as_mut() {
                    if c.index + 1 == n && c.next.is_none() {
                        c.next = Some(y);
                    }
                    if s * y > s * c.value {
                        *c = Candidate {
                            index: n,
                            prev: self.prev,
                            value: y,
                            next: None,
                        };
                    }
                }
            }
            Some(current) => {
                // Sign change: the half cycle that just ended is complete if it began at one too.
                if self.bounded {
                    if let Some(c) = self.candidate {
                        let s = if current { 1.0 } else { -1.0 };
                        let next = c.next.unwrap_or(y);
                        let (delta, amp) = refine_peak(c.prev, c.value, next, s);
                        let point = ((c.index as f64 + delta) * self.dt, amp);
                        self.peaks.push(point);
                        completed = Some(point);
                    }
                }
                self.sign = Some(sign);
                self.bounded = true;
                self.candidate = Some(Candidate {
                    index: n,
                    prev: self.prev,
                    value: y,
                    next: None,
                });
            }
            None => {
                self.sign = Some(sign);
                self.candidate = None;
            }
        }
        self.prev = y;
        self.count += 1;
        Ok(completed)
    }

    /// Completed envelope points `(t, amplitude)` so far (t in s from the first sample).
    pub fn peaks(&self) -> &[(f64, f64)] {
        &self.peaks
    }

    /// Consumes the tracker and returns its envelope points.
    pub fn into_peaks(self) -> Vec<(f64, f64)> {
        self.peaks
    }

    /// Number of samples pushed so far.
    pub fn samples_seen(&self) -> usize {
        self.count
    }

    /// Sample interval (s) and reference level the tracker was created with.
    pub fn dt_and_level(&self) -> (f64, f64) {
        (self.dt, self.level)
    }
}

// ---------------------------------------------------------------------------------------------
// Growth-rate fit
// ---------------------------------------------------------------------------------------------

/// Result of [`fit_growth_rate`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GrowthFit {
    /// Exponential growth rate σ in 1/s (σ > 0: growing, σ < 0: decaying). For a mode
    /// `e^{λ t}` this is Re λ.
    pub rate_per_s: f64,
    /// Fitted amplitude at t = 0 (unit of the envelope), `A0 = e^{intercept}`.
    pub amplitude0: f64,
    /// Coefficient of determination of the fit of ln A (1 = perfect; 1 also for an exactly
    /// constant envelope, which the fit reproduces exactly). For a nearly constant envelope
    /// (σ ≈ 0) R² is small because there is no trend to explain; judge σ by its size then.
    pub r_squared: f64,
}

/// Least-squares fit of `ln A = ln A0 + σ t` to the envelope points `(t [s], A)` with
/// `t_start ≤ t ≤ t_end` (see [`envelope`]). Returns σ in 1/s, A0 and R² of the log-linear fit.
///
/// Errors: `t_start`/`t_end` non-finite or `t_start ≥ t_end`, an envelope point in the window with
/// a non-positive or non-finite amplitude (or any point with a non-finite time), fewer than
/// [`MIN_FIT_POINTS`] points in the window or all of them at one time.
pub fn fit_growth_rate(
    envelope: &[(f64, f64)],
    t_start: f64,
    t_end: f64,
) -> Result<GrowthFit, SignalError> {
    const WHAT: &str = "fit_growth_rate";
    if !t_start.is_finite() {
        return Err(SignalError::InvalidParameter {
            what: WHAT,
            name: "t_start",
            value: t_start,
            reason: "must be finite (s)",
        });
    }
    if !t_end.is_finite() || t_end <= t_start {
        return Err(SignalError::InvalidParameter {
            what: WHAT,
            name: "t_end",
            value: t_end,
            reason: "must be finite and greater than t_start (s)",
        });
    }
    let mut pts = Vec::new();
    for (index, &(t, a)) in envelope.iter().enumerate() {
        if !t.is_finite() {
            return Err(SignalError::InvalidEnvelopePoint {
                index,
                t,
                amplitude: a,
            });
        }
        if t < t_start || t > t_end {
            continue;
        }
        if !(a.is_finite() && a > 0.0) {
            return Err(SignalError::InvalidEnvelopePoint {
                index,
                t,
                amplitude: a,
            });
        }
        pts.push((t, a.ln()));
    }
    let too_few = SignalError::TooFewEnvelopePoints {
        got: pts.len(),
        min: MIN_FIT_POINTS,
        t_start,
        t_end,
    };
    if pts.len() < MIN_FIT_POINTS {
        return Err(too_few);
    }
    let n = pts.len() as f64;
    let t_mean = pts.iter().map(|p| p.0).sum::<f64>() / n;
    let l_mean = pts.iter().map(|p| p.1).sum::<f64>() / n;
    let (mut stt, mut stl, mut sll) = (0.0, 0.0, 0.0);
    for &(t, l) in &pts {
        let (dt, dl) = (t - t_mean, l - l_mean);
        stt += dt * dt;
        stl += dt * dl;
        sll += dl * dl;
    }
    if stt <= 0.0 {
        return Err(too_few);
    }
    let sigma = stl / stt;
    let intercept = l_mean - sigma * t_mean;
    let ss_res: f64 = pts
        .iter()
        .map(|&(t, l)| {
            let r = l - (intercept + sigma * t);
            r * r
        })
        .sum();
    let r_squared = if sll > 0.0 {
        (1.0 - ss_res / sll).max(0.0)
    } else {
        1.0
    };
    Ok(GrowthFit {
        rate_per_s: sigma,
        amplitude0: intercept.exp(),
        r_squared,
    })
}

// ---------------------------------------------------------------------------------------------
// Limit cycles
// ---------------------------------------------------------------------------------------------

/// Options of [`detect_limit_cycle`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitCycleOptions {
    /// Fraction of the record, at its end, that must show a constant envelope (0 < f ≤ 1).
    /// Default 0.5 (the last half).
    pub tail_fraction: f64,
    /// Relative tolerance on the envelope: every cycle amplitude in the tail must lie within
    /// `tolerance × amplitude` of their mean. Default 0.01 (1 %).
    pub tolerance: f64,
    /// Minimum number of full cycles in the tail. Default 5.
    pub min_cycles: usize,
    /// Absolute amplitude (unit of the signal) at or below which the oscillation counts as trivial
    /// (no limit cycle). Default 0.0 (only [`TRIVIAL_RELATIVE_AMPLITUDE`] applies).
    pub min_amplitude: f64,
}

impl Default for LimitCycleOptions {
    fn default() -> Self {
        Self {
            tail_fraction: 0.5,
            tolerance: 0.01,
            min_cycles: 5,
            min_amplitude: 0.0,
        }
    }
}

/// A settled periodic oscillation found by [`detect_limit_cycle`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LimitCycle {
    /// Amplitude in the unit of the signal: mean over the tail of the cycle amplitudes, each half
    /// the excursion between a positive and the adjacent negative peak (for a sine, its amplitude;
    /// for an asymmetric wave, half the peak-to-peak value).
    pub amplitude: f64,
    /// Fundamental frequency in Hz from the times of same-sign peaks over the tail.
    pub freq_hz: f64,
    /// Mean of the signal over the tail (unit of the signal): the centre of the oscillation.
    pub mean: f64,
    /// Time (s from the first sample) from which every cycle amplitude stays within the tolerance
    /// of `amplitude` up to the end of the record.
    pub t_settled: f64,
}

/// Detects a limit cycle at the end of the record `x` (sample interval `dt` in s).
///
/// The tail is the last `options.tail_fraction` of the record; its mean `m` is the centre. The
/// envelope about `m` ([`envelope_about`]) is formed over the whole record, and each pair of
/// adjacent (opposite-sign) peaks gives a cycle amplitude `a_j = (p_j + p_{j+1}) / 2`. A limit
/// cycle is reported when the tail holds at least `options.min_cycles` full cycles, every `a_j` in
/// the tail lies within `options.tolerance` (relative) of their mean `A`, and `A` exceeds both
/// `options.min_amplitude` and [`TRIVIAL_RELATIVE_AMPLITUDE`]` × max |x|` over the tail. Growing or
/// decaying records (envelope changing by more than the tolerance over the tail), records at rest
/// and records with too few cycles give `Ok(None)`. Note that a growth or decay slow enough to
/// change the envelope by less than the tolerance over the tail is indistinguishable from a
/// limit cycle here: lengthen the record or tighten the tolerance.
///
/// Errors: fewer than [`MIN_LIMIT_CYCLE_SAMPLES`] samples, a non-finite sample, `dt` not positive,
/// options out of range.
pub fn detect_limit_cycle(
    x: &[f64],
    dt: f64,
    options: &LimitCycleOptions,
) -> Result<Option<LimitCycle>, SignalError> {
    const WHAT: &str = "detect_limit_cycle";
    check_dt(WHAT, dt)?;
    check_samples(WHAT, x, MIN_LIMIT_CYCLE_SAMPLES)?;
    let o = options;
    if !(o.tail_fraction > 0.0 && o.tail_fraction <= 1.0) {
        return Err(SignalError::InvalidParameter {
            what: WHAT,
            name: "tail_fraction",
            value: o.tail_fraction,
            reason: "must lie in (0, 1]",
        });
    }
    if !(o.tolerance.is_finite() && o.tolerance > 0.0) {
        return Err(SignalError::InvalidParameter {
            what: WHAT,
            name: "tolerance",
            value: o.tolerance,
            reason: "must be positive and finite",
        });
    }
    if o.min_cycles == 0 {
        return Err(SignalError::InvalidParameter {
            what: WHAT,
            name: "min_cycles",
            value: 0.0,
            reason: "must be at least 1",
        });
    }
    if !(o.min_amplitude.is_finite() && o.min_amplitude >= 0.0) {
        return Err(SignalError::InvalidParameter {
            what: WHAT,
            name: "min_amplitude",
            value: o.min_amplitude,
            reason: "must be finite and non-negative",
        });
    }
    let n = x.len();
    let tail_len = ((n as f64 * o.tail_fraction).round() as usize).clamp(2, n);
    let tail_start = n - tail_len;
    let tail = &x[tail_start..];
    let m = tail.iter().sum::<f64>() / tail_len as f64;
    let t_tail = tail_start as f64 * dt;
    let peaks = envelope_unchecked(x, dt, m);
    // Cycle amplitudes of adjacent peak pairs, stamped with the time of the pair's first peak.
    let cycles: Vec<(f64, f64)> = peaks
        .windows(2)
        .map(|w| (w[0].0, 0.5 * (w[0].1 + w[1].1)))
        .collect();
    let first_tail = cycles.partition_point(|c| c.0 < t_tail);
    let tail_cycles = &cycles[first_tail..];
    // Peaks p_first_tail ..= p_last in the tail; full cycles = half cycles / 2.
    let tail_peaks = &peaks[first_tail..];
    if tail_peaks.len() < 2 * o.min_cycles + 1 || tail_cycles.is_empty() {
        return Ok(None);
    }
    let amplitude = tail_cycles.iter().map(|c| c.1).sum::<f64>() / tail_cycles.len() as f64;
    let scale = tail.iter().fold(0.0f64, |acc, v| acc.max(v.abs()));
    if amplitude <= o.min_amplitude || amplitude <= TRIVIAL_RELATIVE_AMPLITUDE * scale {
        return Ok(None);
    }
    let within = |a: f64| (a - amplitude).abs() <= o.tolerance * amplitude;
    if !tail_cycles.iter().all(|c| within(c.1)) {
        return Ok(None);
    }
    let mut settled = cycles.len() - 1;
    while settled > 0 && within(cycles[settled - 1].1) {
        settled -= 1;
    }
    // Frequency from an even number of half periods (same-sign peaks).
    let half_periods = (tail_peaks.len() - 1) & !1;
    let span = tail_peaks[half_periods].0 - tail_peaks[0].0;
    if span <= 0.0 {
        return Ok(None);
    }
    Ok(Some(LimitCycle {
        amplitude,
        freq_hz: (half_periods / 2) as f64 / span,
        mean: m,
        t_settled: cycles[settled].0,
    }))
}
