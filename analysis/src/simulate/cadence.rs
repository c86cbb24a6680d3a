//! The cadences of a time history, in integration steps: of the rows written, of the analysed
//! signal's samples and of the plotted points, with the bounds that keep each finite.

/// Largest number of time-history rows written when no decimation is asked for: the
/// decimation `every = ⌈steps / MAX_AUTO_ROWS⌉`.
pub const MAX_AUTO_ROWS: u64 = 20_000;
/// Largest number of points per plotted series kept in memory.
pub const MAX_PLOT_POINTS: u64 = 20_000;
/// Samples of the analysed signal per period of the highest natural frequency ρ/2π (so its
/// Nyquist frequency is 10·ρ/2π and the envelope of every mode is resolved).
pub const SAMPLES_PER_PERIOD: f64 = 20.0;
/// Largest number of analysed-signal samples kept (16 MiB); longer runs sample more coarsely.
pub const MAX_SIGNAL_SAMPLES: u64 = 1 << 21;

/// Integration steps of a run of `t_end` s with step `dt` s (the last one shortened to end at
/// `t_end`; a remainder below 1e-12 of a step is rounding, not a step).
pub fn steps(t_end: f64, dt: f64) -> u64 {
    (t_end / dt * (1.0 - 1e-12)).ceil().max(1.0) as u64
}

/// Cadences (in steps) of the rows, the analysed signal and the plotted points.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Cadence {
    pub steps: u64,
    pub every: u64,
    pub signal: u64,
    pub plot: u64,
}

impl Cadence {
    /// For a run of `t_end` s with step `dt` s, the decimation `every` if given, and the
    /// spectral radius `rho` (1/s) of the linearization if known.
    pub fn new(t_end: f64, dt: f64, every: Option<u64>, rho: Option<f64>) -> Cadence {
        let steps = steps(t_end, dt);
        let every = every
            .unwrap_or_else(|| steps.div_ceil(MAX_AUTO_ROWS))
            .max(1);
        let mut signal = match rho {
            Some(r) if r > 0.0 => {
                let target = 2.0 * std::f64::consts::PI / r / SAMPLES_PER_PERIOD;
                ((target / dt).floor() as u64).max(1)
            }
            _ => 1,
        };
        signal = signal.max(steps.div_ceil(MAX_SIGNAL_SAMPLES));
        let plot = every.max(steps.div_ceil(MAX_PLOT_POINTS));
        Cadence {
            steps,
            every,
            signal,
            plot,
        }
    }
}
