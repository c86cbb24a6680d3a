//! The command-line definition (clap derive).
//!
//! `squeal` with no subcommand runs the default stability map ([`Command::Map`] with
//! [`MapArgs::default`]) over the axes the model declares (for `single_wheel` paper Fig. 4).
//!
//! Grid and override values are taken as text here and parsed by [`crate::spec`] in the
//! handlers, so malformed values get squeal's own one-line messages naming the flag. Flags whose
//! default depends on the model (`--x`, `--y`, `--param`) are optional here and filled from the
//! model's `analysis { ... }` block by the handlers.

use std::path::PathBuf;

use clap::builder::TypedValueParser as _;
use clap::{Args, Parser, Subcommand};

pub use squeal_registry::DEFAULT_MODEL;
/// Parent of the default output directories: `squeal-out/<command>/`, relative to the cwd.
pub const DEFAULT_OUT_ROOT: &str = "squeal-out";
/// Default end time of `squeal simulate` (s).
pub const DEFAULT_T_END: f64 = 0.5;
/// Default step of `squeal simulate` (s) where it meets RK4's rules (the library's,
/// [`squeal_analysis::simulate::choose_step`]).
pub const DEFAULT_DT: f64 = squeal_analysis::simulate::DEFAULT_DT;

const AFTER_HELP: &str = "\
Units are the paper's: lb, in, s, rad (pressure psi, mass lb·s²/in, inertia lb·in·s²);
`squeal params MODEL` lists every parameter with its unit.

Examples:
  squeal                                   default map of single_wheel (Fig. 4) into squeal-out/map/
  squeal params single_wheel               parameters, defaults, units and docs
  squeal point --set P_net=1500 --json     operating points and eigenvalues as JSON
  squeal map --x P_net=100:3000:30 --y mu_brk=0.1:0.7:25 --out fig4
  squeal sweep --param K3=1e5:2e6:40 --set mu_brk=0.5
  squeal sensitivity --modes 2             which parameters move the two least stable modes
  squeal simulate --set P_net=800 --t-end 1 --dt 1e-5 --json
  squeal simulate --set contact_mode=partial --t-end 0.5 --mode-amplitude 1e-2
                                           compression-only contact (docs/contact.md)
  squeal continue --param P_net=100:3000 --set mu_brk=0.4
                                           operating points along P_net, Hopf points and l1
  squeal boundary --x P_net=100:3000 --y mu_brk=0.1:0.7 --map-from squeal-out/map
                                           the stability boundary traced over a finished map
  squeal cycles --param mu_brk=0.3:0.4 --set mu_s=0 --set mu_ph=0 --set mu_r=0
                                           limit cycles from the Hopf point (bifurcation diagram)

Bounds (every input that scales work, memory or disk): --jobs 1 to 256; map grids and --ensemble
at most 1000000 values; a time history at most 1e8 steps; simulations and ensembles at most
--max-steps steps in all (default 1e9); estimated output (time_history.csv, a sweep's results) at
most --max-output-mb (default 2000 MB); parameter and state files at most 16 MiB, regular files
only, `base` chains at most 8 deep. A refusal prints the estimate and the flag that raises it.

Exit codes: 0 success, 1 analysis or output failure, 2 usage or input error.
CSV files are plain (header row first); the provenance (model, software, parameters, grid) is in
the JSON file written beside each (map.json, sweep.json, modes.json, simulate.json, ensemble.json,
continuation.json, boundary.json, cycles.json, sensitivity.json).";

/// squeal — aircraft brake-squeal analysis (Liu, Gordon & Özbek, J. Aircraft 1998).
///
/// Finds steady-state operating points of a brake model, linearizes, computes eigenvalues and
/// mode shapes, maps stability over parameter grids and integrates the nonlinear equations in
/// time. Without a subcommand it runs the stability map over the axes the model declares (for
/// single_wheel paper Fig. 4, P_net × mu_brk) and prints where the files are.
#[derive(Debug, Clone, Parser)]
#[command(name = "squeal", version, after_help = AFTER_HELP, propagate_version = true)]
pub struct Cli {
    #[command(flatten)]
    pub global: GlobalArgs,
    #[command(subcommand)]
    pub command: Option<Command>,
}

/// Options accepted by every command, before or after the subcommand name. Given on both
/// sides, `--set` values accumulate (those before the subcommand first) and the other options
/// after the subcommand win ([`Cli::effective_global`]).
#[derive(Debug, Clone, Default, Args)]
#[command(next_help_heading = "Common options")]
pub struct GlobalArgs {
    /// Model to analyse; `squeal models` lists them [default: single_wheel]
    #[arg(long, value_name = "NAME")]
    pub model: Option<String>,

    /// TOML file of parameter values replacing the model's defaults (unknown keys are errors;
    /// parameters it omits keep their defaults)
    #[arg(long, value_name = "FILE.toml")]
    pub params: Option<PathBuf>,

    /// Override one parameter, in its own unit (see `squeal params`), e.g. `--set P_net=1500`
    /// (psi); repeatable, applied after --params, later ones win. A contact-law parameter
    /// (single_wheel: `contact_mode`) takes `full` (0, the paper's: the whole annulus) or
    /// `partial` (1, compression only: the part of the annulus still in contact)
    #[arg(long = "set", value_name = "NAME=VALUE")]
    pub set: Vec<String>,

    /// Worker threads for maps and sweeps, 1 to 256 [default: all cores]
    #[arg(long, value_name = "N")]
    pub jobs: Option<usize>,

    /// Refuse a run whose estimated output files or in-memory results exceed MB megabytes; the
    /// estimate is printed with the refusal [default: 2000]
    #[arg(long, value_name = "MB")]
    pub max_output_mb: Option<f64>,

    /// Refuse a simulation or ensemble of more than N integration steps in all (members ×
    /// t_end/dt) [default: 1e9; one time history is at most 1e8 steps]
    #[arg(long, value_name = "N")]
    pub max_steps: Option<f64>,

    /// No progress bar and no informational messages on stderr
    #[arg(short, long)]
    pub quiet: bool,
}

impl GlobalArgs {
    /// `self` (options before the subcommand) combined with `later` (after it).
    pub fn merged(&self, later: &GlobalArgs) -> GlobalArgs {
        GlobalArgs {
            model: later.model.clone().or_else(|| self.model.clone()),
            params: later.params.clone().or_else(|| self.params.clone()),
            set: self.set.iter().chain(&later.set).cloned().collect(),
            jobs: later.jobs.or(self.jobs),
            max_output_mb: later.max_output_mb.or(self.max_output_mb),
            max_steps: later.max_steps.or(self.max_steps),
            quiet: self.quiet || later.quiet,
        }
    }

    /// The model name, `single_wheel` when `--model` was not given.
    pub fn model_name(&self) -> &str {
        self.model.as_deref().unwrap_or(DEFAULT_MODEL)
    }
}

impl Cli {
    /// The common options in force for the command: those before the subcommand merged with
    /// those after it.
    pub fn effective_global(&self) -> GlobalArgs {
        match &self.command {
            None | Some(Command::Models) => self.global.clone(),
            Some(c) => self.global.merged(c.common()),
        }
    }
}

#[derive(Debug, Clone, Subcommand)]
pub enum Command {
    /// List the available models
    Models,
    /// List a model's parameters: name, default value, unit and description
    Params(ParamsArgs),
    /// Steady-state operating points (Eq. 35) and their eigenvalues (Eq. 39)
    Point(PointArgs),
    /// Eigenvalues and mode shapes at the operating point(s), with mode-shape plots
    Modes(ModesArgs),
    /// Stability map over a 2-D parameter grid (paper Fig. 4): CSV, JSON and plots
    Map(MapArgs),
    /// One-parameter sweep of the eigenvalues (root locus): CSV, JSON and plots
    Sweep(SweepArgs),
    /// Integrate the nonlinear equations of motion in time (RK4): growth rate, dominant
    /// frequency, amplitude and limit cycle of the signal the model declares; CSV, JSON and
    /// plots
    Simulate(SimulateArgs),
    /// Continue the operating point along one parameter: its stability, folds (an operating
    /// point is born or dies) and Hopf points (squeal starts) with the first Lyapunov
    /// coefficient (soft or hard onset); CSV, JSON and plots
    Continue(ContinueArgs),
    /// Trace the stability boundary (Hopf curves) in a box of two parameters directly, with the
    /// onset (soft/hard), frequency and codimension-2 points along it; CSV, JSON and plots
    Boundary(BoundaryArgs),
    /// Limit cycles of the nonlinear equations along one parameter (bifurcation diagram): the
    /// branch from a Hopf point or from a time history's limit cycle, its amplitude, frequency
    /// and Floquet stability, folds and period doublings; CSV, JSON and plots
    Cycles(CyclesArgs),
    /// Eigenvalue sensitivities: dλ/dp of the least stable modes in every parameter (the
    /// operating point's shift included), ranked by p·dRe λ/dp; CSV, JSON and a bar chart
    Sensitivity(SensitivityArgs),
    /// Squeal propensity under scatter (Monte Carlo): the fraction of sampled parameter sets
    /// that are unstable with its interval, the unstable frequencies per mode family and the
    /// parameters that drive squeal; CSV, JSON and a histogram
    Montecarlo(MonteCarloArgs),
}

#[derive(Debug, Clone, Default, Args)]
pub struct ParamsArgs {
    /// Model whose parameters to list (overrides --model)
    #[arg(id = "model_positional", value_name = "MODEL")]
    pub model: Option<String>,
    /// Print the parameters as JSON (name, default, unit, doc, constraint)
    #[arg(long, conflicts_with = "toml")]
    pub json: bool,
    /// Print the model's default parameter file (TOML), a starting point for --params
    #[arg(long)]
    pub toml: bool,
    #[command(flatten)]
    pub common: GlobalArgs,
}

#[derive(Debug, Clone, Default, Args)]
pub struct PointArgs {
    /// Print a JSON object with an `operating_points` array (state, residual, eigenvalues
    /// with re (1/s), im (rad/s), freq_hz (Hz), damping_ratio (-)) instead of a table
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub common: GlobalArgs,
}

#[derive(Debug, Clone, Args)]
pub struct ModesArgs {
    /// Print the modes as JSON instead of a table
    #[arg(long)]
    pub json: bool,
    /// Number of oscillatory modes to report and plot, least stable first
    #[arg(long, value_name = "N", default_value_t = 6)]
    pub count: usize,
    /// Output directory for modes.json, modes.csv and mode-shape plots
    /// [default: squeal-out/modes]
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub common: GlobalArgs,
}

impl Default for ModesArgs {
    fn default() -> Self {
        ModesArgs {
            common: GlobalArgs::default(),
            json: false,
            count: 6,
            out: None,
        }
    }
}

#[derive(Debug, Clone, Default, Args)]
pub struct MapArgs {
    /// Horizontal grid axis: parameter NAME from START to STOP in COUNT linearly spaced values
    /// (inclusive; COUNT=1 means START only), in the parameter's unit [default: the x axis the
    /// model declares; single_wheel: P_net=100:3000:59]
    #[arg(long, value_name = "NAME=START:STOP:COUNT")]
    pub x: Option<String>,
    /// Vertical grid axis, same syntax as --x [default: the y axis the model declares;
    /// single_wheel: mu_brk=0.1:0.7:49]
    #[arg(long, value_name = "NAME=START:STOP:COUNT")]
    pub y: Option<String>,
    /// Output directory: map.csv (one row per grid point), map.json, map.png, map.svg; replaced
    /// atomically, only when the whole map succeeded [default: squeal-out/map]
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Also print the map summary (stamp, grid, counts, output files) as JSON on stdout
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub common: GlobalArgs,
}

#[derive(Debug, Clone, Default, Args)]
pub struct SweepArgs {
    /// Swept parameter: NAME from START to STOP in COUNT linearly spaced values (inclusive),
    /// in the parameter's unit [default: the sweep the model declares; single_wheel:
    /// P_net=100:3000:59]
    #[arg(long, value_name = "NAME=START:STOP:COUNT")]
    pub param: Option<String>,
    /// Only modes up to this frequency (Hz) are drawn in the root-locus plot [default: all]
    #[arg(long, value_name = "HZ")]
    pub max_freq: Option<f64>,
    /// Output directory: sweep.csv, eigenvalues.csv, sweep.json, root_locus.png/.svg
    /// [default: squeal-out/sweep]
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Also print the sweep summary as JSON on stdout
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub common: GlobalArgs,
}

#[derive(Debug, Clone, Default, Args)]
pub struct SensitivityArgs {
    /// Differentiate the K least stable modes (one per conjugate pair) [default: every
    /// unstable mode, or the least stable one when none is unstable]
    #[arg(long, value_name = "K")]
    pub modes: Option<usize>,
    /// Print the sensitivities as JSON (operating point, per mode λ, condition number and the
    /// ranked levers with d_re (1/s per unit), d_freq_hz (Hz per unit), p_d_re (1/s),
    /// p_d_freq_hz (Hz); the operating point's shift dx*/dp) instead of the table
    #[arg(long)]
    pub json: bool,
    /// Output directory: sensitivity.csv (one row per mode and parameter), sensitivity.json,
    /// sensitivity.png/.svg (the 15 strongest levers of the least stable mode)
    /// [default: squeal-out/sensitivity]
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub common: GlobalArgs,
}

#[derive(Debug, Clone, Args)]
pub struct MonteCarloArgs {
    /// Scatter file (TOML): a distribution per parameter around the model's values, and
    /// optional correlations (docs/montecarlo.md; shipped: models/params/*_scatter.toml)
    #[arg(long, value_name = "FILE")]
    pub scatter: PathBuf,
    /// Number of samples
    #[arg(long, value_name = "N", default_value_t = 1000,
          value_parser = clap::value_parser!(u64).range(1..=squeal_analysis::MAX_SAMPLES))]
    pub samples: u64,
    /// Seed of the sampler: every sample is a pure function of the seed and its index
    #[arg(long, value_name = "S", default_value_t = 1)]
    pub seed: u64,
    /// Sampler: random (counter-based pseudo-random; the interval means what it says) or
    /// sobol (Owen-scrambled Sobol' points, quasi-random)
    #[arg(long, value_name = "SAMPLER", default_value = "random", value_parser = ["random", "sobol"])]
    pub sampler: String,
    /// Print the study as JSON (counts, propensity with its Wilson interval, histogram,
    /// drivers, convergence; the per-sample rows are in samples.csv) instead of the summary
    #[arg(long)]
    pub json: bool,
    /// Output directory: samples.csv, histogram.csv, drivers.csv, convergence.csv,
    /// montecarlo.json, frequencies.png/.svg [default: squeal-out/montecarlo]
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub common: GlobalArgs,
}

#[derive(Debug, Clone, Args)]
pub struct SimulateArgs {
    /// End time of the integration (s)
    #[arg(long, allow_hyphen_values = true, value_name = "SECONDS", default_value_t = DEFAULT_T_END)]
    pub t_end: f64,
    /// Fixed RK4 time step (s); with --method dopri the output sample interval. A warning is
    /// printed when it exceeds 1/20 of the period of the highest natural frequency [default:
    /// 1e-5 where RK4 is stable and accurate with it at the initial state; else the largest
    /// step of the 1-2-5 series that is (within 0.8 of RK4's stability bound, within 1/20 of
    /// that period), with a note; where the accuracy step would take more than 1e6 steps, the
    /// stable one, and the note says which modes it integrates inaccurately]
    #[arg(long, allow_hyphen_values = true, value_name = "SECONDS")]
    pub dt: Option<f64>,
    /// Integrator: rk4 (fixed step, the paper's method) or dopri (adaptive Dormand–Prince 5(4)
    /// reference, tolerances --rtol/--atol)
    #[arg(long, value_name = "METHOD", default_value = "rk4", value_parser = ["rk4", "dopri"])]
    pub method: String,
    /// Relative tolerance of --method dopri (-)
    #[arg(long, value_name = "TOL", default_value_t = squeal_analysis::simulate::DEFAULT_RTOL)]
    pub rtol: f64,
    /// Absolute tolerance of --method dopri (state units: in, rad, in/s, rad/s)
    #[arg(long, value_name = "TOL", default_value_t = squeal_analysis::simulate::DEFAULT_ATOL)]
    pub atol: f64,
    /// Start from the operating point with one state component changed by SIZE: a DOF (in its
    /// unit), a rate `<dof>_dot` (unit/s) or a first-order state
    #[arg(long, value_name = "DOF=SIZE", conflicts_with_all = ["mode_amplitude", "from_state"])]
    pub perturb: Option<String>,
    /// Start from the operating point plus the most unstable mode shape, scaled so its largest
    /// displacement component is A (in or rad), or less where that would move a first-order
    /// state by more than 1 % of its nominal value (a fluid mode; a warning says so)
    /// [default start: 1e-6]
    #[arg(
        long,
        allow_hyphen_values = true,
        value_name = "A",
        conflicts_with = "from_state"
    )]
    pub mode_amplitude: Option<f64>,
    /// Start from the state in a JSON file {"name": value, ...} (DOFs, `<dof>_dot` rates,
    /// first-order states; components not given are the operating point's)
    #[arg(long, value_name = "FILE.json")]
    pub from_state: Option<PathBuf>,
    /// Time-history columns, comma separated: DOFs, `<dof>_dot`, `<dof>_ddot` (accelerations),
    /// model outputs [default: every DOF and first-order state, then the outputs the model
    /// declares for time histories, or all its outputs]
    #[arg(long, value_name = "NAME,...", value_delimiter = ',')]
    pub output: Vec<String>,
    /// Write every K-th step to time_history.csv [default: automatic, at most 20000 rows]
    #[arg(long, value_name = "K")]
    pub every: Option<u64>,
    /// Window T0:T1 (s) of the growth-rate fit [default: automatic, after the first 20 % of the
    /// run and before the envelope reaches 10 % of its maximum]
    #[arg(long, value_name = "T0:T1")]
    pub fit_window: Option<String>,
    /// Run an ensemble instead: one simulation per value of parameter NAME (in parallel),
    /// writing ensemble.csv, ensemble.json and ensemble.png/.svg
    #[arg(long, value_name = "NAME=START:STOP:COUNT")]
    pub ensemble: Option<String>,
    /// Print the summary as JSON: signal and signal_unit (the signal the model declares),
    /// growth_rate (1/s), dominant_freq_hz (Hz), signal_amplitude (in signal_unit; also as
    /// rod_load_amplitude where the signal is the rod load F_rod, in lb), limit_cycle (null or
    /// {amplitude, freq_hz, mean, t_settled}), rim_separation (s or null), full_separation (s
    /// or null), stopped (null or why the run diverged; then the signal measures are null and
    /// signal_measures_reason says why), dt (s)
    #[arg(long)]
    pub json: bool,
    /// Output directory: time_history.csv, spectrum.csv, simulate.json, time_history.png/.svg,
    /// spectrum.png/.svg [default: squeal-out/simulate]
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    #[command(flatten)]
    pub common: GlobalArgs,
}

impl Default for SimulateArgs {
    fn default() -> Self {
        SimulateArgs {
            common: GlobalArgs::default(),
            t_end: DEFAULT_T_END,
            dt: None,
            method: "rk4".to_string(),
            rtol: squeal_analysis::simulate::DEFAULT_RTOL,
            atol: squeal_analysis::simulate::DEFAULT_ATOL,
            perturb: None,
            mode_amplitude: None,
            from_state: None,
            output: Vec::new(),
            every: None,
            fit_window: None,
            ensemble: None,
            json: false,
            out: None,
        }
    }
}

#[derive(Debug, Clone, Args)]
pub struct ContinueArgs {
    /// Continued parameter: NAME from START to STOP, in the parameter's unit; the branch starts
    /// at the primary operating point at START [default: the ends of the sweep the model
    /// declares; single_wheel: P_net=100:3000]
    #[arg(long, value_name = "NAME=START:STOP")]
    pub param: Option<String>,
    /// Quantity plotted along the branch and written as a column: a model output, DOF or
    /// first-order state [default: the signal the model declares; single_wheel: F_rod]
    #[arg(long, value_name = "NAME")]
    pub output: Option<String>,
    /// The branch ends after N continuation steps, 1 to 100000
    #[arg(long, value_name = "N", default_value_t = squeal_analysis::branch::DEFAULT_MAX_STEPS,
          value_parser = clap::value_parser!(u32).range(1..=100_000).map(|v| v as usize))]
    pub max_points: usize,
    /// The parameter moves by at most 1/N of |STOP − START| per step, 1 to 10000
    #[arg(long, value_name = "N", default_value_t = squeal_analysis::branch::DEFAULT_RESOLUTION,
          value_parser = clap::value_parser!(u32).range(1..=10_000).map(|v| v as usize))]
    pub resolution: usize,
    /// Output directory: continuation.csv (one row per branch point), continuation.json (the
    /// special points: kind, parameter, frequency, l1, onset), continuation.png/.svg
    /// [default: squeal-out/continue]
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Also print the summary (stamp, special points, output files) as JSON on stdout
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub common: GlobalArgs,
}

impl Default for ContinueArgs {
    fn default() -> Self {
        ContinueArgs {
            param: None,
            output: None,
            max_points: squeal_analysis::branch::DEFAULT_MAX_STEPS,
            resolution: squeal_analysis::branch::DEFAULT_RESOLUTION,
            out: None,
            json: false,
            common: GlobalArgs::default(),
        }
    }
}

#[derive(Debug, Clone, Args)]
pub struct BoundaryArgs {
    /// Horizontal side of the box: parameter NAME from START to STOP [default: the ends of the
    /// x axis the model declares; single_wheel: P_net=100:3000]
    #[arg(long, value_name = "NAME=START:STOP")]
    pub x: Option<String>,
    /// Vertical side of the box, same syntax as --x [default: the ends of the y axis the model
    /// declares; single_wheel: mu_brk=0.1:0.7]
    #[arg(long, value_name = "NAME=START:STOP")]
    pub y: Option<String>,
    /// A finished `squeal map` output directory over the same two parameters: its max Re λ is
    /// drawn under the traced boundary [default: the boundary alone]
    #[arg(long, value_name = "DIR")]
    pub map_from: Option<PathBuf>,
    /// Points of one traced curve at most, 1 to 100000
    #[arg(long, value_name = "N", default_value_t = squeal_analysis::boundary::DEFAULT_MAX_POINTS,
          value_parser = clap::value_parser!(u32).range(1..=100_000).map(|v| v as usize))]
    pub max_points: usize,
    /// A curve step covers at most 1/N of the box, 1 to 10000
    #[arg(long, value_name = "N", default_value_t = squeal_analysis::boundary::DEFAULT_CURVE_RESOLUTION,
          value_parser = clap::value_parser!(u32).range(1..=10_000).map(|v| v as usize))]
    pub resolution: usize,
    /// The edge scans move by at most 1/N of an edge per step, 1 to 10000
    #[arg(long, value_name = "N", default_value_t = squeal_analysis::boundary::DEFAULT_EDGE_RESOLUTION,
          value_parser = clap::value_parser!(u32).range(1..=10_000).map(|v| v as usize))]
    pub edge_resolution: usize,
    /// Output directory: boundary.csv (one row per curve point), boundary.json (edge crossings,
    /// curves, codimension-2 points), boundary.png/.svg [default: squeal-out/boundary]
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Also print the summary as JSON on stdout
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub common: GlobalArgs,
}

impl Default for BoundaryArgs {
    fn default() -> Self {
        BoundaryArgs {
            x: None,
            y: None,
            map_from: None,
            max_points: squeal_analysis::boundary::DEFAULT_MAX_POINTS,
            resolution: squeal_analysis::boundary::DEFAULT_CURVE_RESOLUTION,
            edge_resolution: squeal_analysis::boundary::DEFAULT_EDGE_RESOLUTION,
            out: None,
            json: false,
            common: GlobalArgs::default(),
        }
    }
}

#[derive(Debug, Clone, Args)]
pub struct CyclesArgs {
    /// Continued parameter and its range NAME=START:STOP, in the parameter's unit; the branch is
    /// followed while the parameter stays inside [default: the range of the sweep the model
    /// declares; single_wheel: P_net=100:3000]
    #[arg(long, value_name = "NAME=START:STOP")]
    pub param: Option<String>,
    /// Where the branch starts: `hopf` — the cycle born at a Hopf point of the operating
    /// points in the range (found by their continuation; --hopf picks one), or `simulation` — the
    /// limit cycle a time history reaches at --at, followed both ways. With regularized Coulomb
    /// friction (single_wheel's default) no small cycle is born at the Hopf point of the
    /// linearization, and `simulation` is the start
    #[arg(long, value_name = "HOW", default_value = "hopf", value_parser = ["hopf", "simulation"])]
    pub start: String,
    /// With --start hopf: the K-th Hopf point met from START
    #[arg(long, value_name = "K", default_value_t = 1)]
    pub hopf: usize,
    /// With --start simulation: the parameter value of the time history (inside the range)
    #[arg(long, allow_hyphen_values = true, value_name = "VALUE")]
    pub at: Option<f64>,
    /// Amplitude of the start (in or rad, the largest displacement of the mode, as simulate's
    /// --mode-amplitude): of the Hopf mode's orbit, or of the time history's mode start
    /// [default: 1e-6 with --start hopf, 1e-2 with --start simulation]
    #[arg(long, allow_hyphen_values = true, value_name = "A")]
    pub amplitude: Option<f64>,
    /// With --start simulation: duration of the time history (s)
    #[arg(long, allow_hyphen_values = true, value_name = "SECONDS", default_value_t = DEFAULT_T_END)]
    pub t_end: f64,
    /// With --start simulation: RK4 step of the time history (s) [default: as simulate's]
    #[arg(long, allow_hyphen_values = true, value_name = "SECONDS")]
    pub dt: Option<f64>,
    /// Shooting segments of a period (1 = single shooting)
    #[arg(long, value_name = "M", default_value_t = squeal_analysis::cycles::request::DEFAULT_SEGMENTS)]
    pub segments: usize,
    /// Fewest RK4 steps per period of the shooting (accuracy); more are taken where the
    /// stiffness along the orbit asks for them (h·ρ ≤ 1)
    #[arg(long, value_name = "N", default_value_t = squeal_analysis::cycles::request::DEFAULT_STEPS_PER_PERIOD)]
    pub steps_per_period: u64,
    /// Most RK4 steps per period; a cycle that needs more is refused with its stiffness
    #[arg(long, value_name = "N", default_value_t = squeal_analysis::cycles::request::DEFAULT_MAX_STEPS_PER_PERIOD)]
    pub max_steps_per_period: u64,
    /// Most points of the branch (1 to 10000)
    #[arg(long, value_name = "N", default_value_t = squeal_analysis::cycles::request::DEFAULT_MAX_POINTS)]
    pub max_points: usize,
    /// Output directory: cycles.csv (one row per branch point), cycles.json, cycles.png/.svg
    /// [default: squeal-out/cycles]
    #[arg(long, value_name = "DIR")]
    pub out: Option<PathBuf>,
    /// Also print the summary (stamp, counts, special points, output files) as JSON on stdout
    #[arg(long)]
    pub json: bool,
    #[command(flatten)]
    pub common: GlobalArgs,
}

impl Default for CyclesArgs {
    fn default() -> Self {
        use squeal_analysis::cycles::request as r;
        CyclesArgs {
            param: None,
            start: "hopf".to_string(),
            hopf: 1,
            at: None,
            amplitude: None,
            t_end: DEFAULT_T_END,
            dt: None,
            segments: r::DEFAULT_SEGMENTS,
            steps_per_period: r::DEFAULT_STEPS_PER_PERIOD,
            max_steps_per_period: r::DEFAULT_MAX_STEPS_PER_PERIOD,
            max_points: r::DEFAULT_MAX_POINTS,
            out: None,
            json: false,
            common: GlobalArgs::default(),
        }
    }
}

impl Command {
    /// The common options given after this subcommand's name.
    pub fn common(&self) -> &GlobalArgs {
        static NONE: GlobalArgs = GlobalArgs {
            model: None,
            params: None,
            set: Vec::new(),
            jobs: None,
            max_output_mb: None,
            max_steps: None,
            quiet: false,
        };
        match self {
            Command::Models => &NONE,
            Command::Params(a) => &a.common,
            Command::Point(a) => &a.common,
            Command::Modes(a) => &a.common,
            Command::Map(a) => &a.common,
            Command::Sweep(a) => &a.common,
            Command::Simulate(a) => &a.common,
            Command::Continue(a) => &a.common,
            Command::Boundary(a) => &a.common,
            Command::Cycles(a) => &a.common,
            Command::Sensitivity(a) => &a.common,
            Command::Montecarlo(a) => &a.common,
        }
    }
}

/// Default output directory of a command: `squeal-out/<command>`.
pub fn default_out(command: &str) -> PathBuf {
    PathBuf::from(DEFAULT_OUT_ROOT).join(command)
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    fn parse(args: &[&str]) -> Cli {
        Cli::try_parse_from(std::iter::once("squeal").chain(args.iter().copied())).unwrap()
    }

    #[test]
    fn definition_is_consistent() {
        Cli::command().debug_assert();
    }

    #[test]
    fn no_arguments_means_default_map() {
        let cli = parse(&[]);
        assert!(cli.command.is_none());
        assert_eq!(cli.global.model_name(), "single_wheel");
    }

    #[test]
    fn global_flags_before_and_after_subcommand() {
        let cli = parse(&[
            "--set",
            "a=1",
            "map",
            "--set",
            "b=2",
            "--model",
            "negative_damping",
        ]);
        let g = cli.effective_global();
        assert_eq!(g.set, vec!["a=1", "b=2"]);
        assert_eq!(g.model_name(), "negative_damping");
        let c2 = parse(&["--model", "a", "-q", "point", "--model", "b"]);
        let g = c2.effective_global();
        assert_eq!((g.model_name(), g.quiet), ("b", true));
        let c3 = parse(&["--jobs", "3", "--set", "x=1"]);
        assert_eq!(c3.effective_global().set, vec!["x=1"]);
        assert_eq!(c3.effective_global().jobs, Some(3));
        match cli.command {
            Some(Command::Map(m)) => {
                assert_eq!((m.x, m.y), (None, None), "the model's axes");
            }
            other => panic!("{other:?}"),
        }
    }

    #[test]
    fn subcommand_flags() {
        match parse(&["simulate", "--t-end", "2", "--dt", "5e-6", "--json"]).command {
            Some(Command::Simulate(s)) => {
                assert_eq!((s.t_end, s.dt, s.json), (2.0, Some(5e-6), true));
            }
            other => panic!("{other:?}"),
        }
        match parse(&["params", "negative_damping", "--json"]).command {
            Some(Command::Params(p)) => {
                assert_eq!(p.model.as_deref(), Some("negative_damping"));
                assert!(p.json);
            }
            other => panic!("{other:?}"),
        }
        match parse(&["sweep", "--param", "K3=1:2:3", "--out", "d"]).command {
            Some(Command::Sweep(s)) => {
                assert_eq!(s.param.as_deref(), Some("K3=1:2:3"));
                assert_eq!(s.out, Some(PathBuf::from("d")));
            }
            other => panic!("{other:?}"),
        }
        match parse(&["sensitivity", "--modes", "3", "--json"]).command {
            Some(Command::Sensitivity(s)) => {
                assert_eq!((s.modes, s.json, s.out), (Some(3), true, None));
            }
            other => panic!("{other:?}"),
        }
        assert!(Cli::try_parse_from(["squeal", "sensitivity", "--modes", "-1"]).is_err());
        assert!(Cli::try_parse_from(["squeal", "map", "--bogus"]).is_err());
        assert!(Cli::try_parse_from(["squeal", "simulate", "--dt", "abc"]).is_err());
    }

    #[test]
    fn defaults_match_clap_defaults() {
        let Some(Command::Map(m)) = parse(&["map"]).command else {
            panic!()
        };
        let d = MapArgs::default();
        assert_eq!((m.x, m.y, m.out, m.json), (d.x, d.y, d.out, d.json));
        let Some(Command::Sweep(m)) = parse(&["sweep"]).command else {
            panic!()
        };
        assert_eq!(m.param, SweepArgs::default().param);
        let Some(Command::Simulate(m)) = parse(&["simulate"]).command else {
            panic!()
        };
        let d = SimulateArgs::default();
        assert_eq!((m.t_end, m.dt), (d.t_end, d.dt));
        let Some(Command::Modes(m)) = parse(&["modes"]).command else {
            panic!()
        };
        assert_eq!(m.count, ModesArgs::default().count);
        let Some(Command::Continue(m)) = parse(&["continue"]).command else {
            panic!()
        };
        let d = ContinueArgs::default();
        assert_eq!((m.max_points, m.resolution), (d.max_points, d.resolution));
        let Some(Command::Boundary(m)) = parse(&["boundary"]).command else {
            panic!()
        };
        let d = BoundaryArgs::default();
        assert_eq!(
            (m.max_points, m.resolution, m.edge_resolution),
            (d.max_points, d.resolution, d.edge_resolution)
        );
        assert!(Cli::try_parse_from(["squeal", "continue", "--max-points", "0"]).is_err());
        let Some(Command::Cycles(m)) = parse(&["cycles"]).command else {
            panic!()
        };
        let d = CyclesArgs::default();
        assert_eq!(
            (m.start, m.hopf, m.t_end, m.segments, m.steps_per_period),
            (d.start, d.hopf, d.t_end, d.segments, d.steps_per_period)
        );
        assert_eq!(
            (m.max_steps_per_period, m.max_points),
            (d.max_steps_per_period, d.max_points)
        );
    }

    #[test]
    fn help_mentions_units() {
        let help = Cli::command().render_long_help().to_string();
        assert!(help.contains("lb, in, s, rad"));
        let mut cmd = Cli::command();
        let sim = cmd.find_subcommand_mut("simulate").unwrap();
        let h = sim.render_long_help().to_string();
        assert!(h.contains("End time of the integration (s)"), "{h}");
        assert!(h.contains("rod_load_amplitude"), "{h}");
        let map = cmd.find_subcommand_mut("map").unwrap();
        let h = map.render_long_help().to_string();
        assert!(h.contains("the x axis the model declares"), "{h}");
    }
}
