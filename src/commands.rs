//! Command handlers: everything a command does except the numerics, which come from a
//! [`Catalog`] of models and their [`Analysis`] implementations (the runtime, wired in `main`).
//!
//! Each handler parses and checks its arguments, resolves the model and parameters, asks the
//! analysis for plain results ([`crate::report`]), and writes tables, JSON and plots through an
//! atomic [`OutputDir`]. Human-readable text goes to `out` (stdout in the binary); with `--json`
//! stdout carries only the JSON document and notes go to stderr.

use std::io::Write;
use std::path::{Path, PathBuf};

use serde_json::{json, Value};
use squeal_runtime::ParamInfo;

use crate::cli::{
    default_out, Cli, Command, GlobalArgs, MapArgs, ModesArgs, ParamsArgs, PointArgs, SimulateArgs,
    SweepArgs,
};
use crate::contour::contour_segments;
use crate::error::CliError;
use crate::output::{finite_or_null, json_text, OutputDir, Stamp};
use crate::plot;
use crate::progress::Progress;
use crate::report::{
    is_unstable, least_stable, GridPoint, MapResult, ModesResult, OperatingPoint, Simulation,
    SweepResult,
};
use crate::spec::{parse_assignments, parse_range, Assignment, RangeSpec};

/// Largest grid a map or sweep accepts (points), to catch typos like COUNT=60000.
pub const MAX_GRID_POINTS: usize = 1_000_000;
/// Largest number of RK4 steps `simulate` accepts.
pub const MAX_STEPS: f64 = 1e8;

/// Static description of a model for `squeal models`.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct ModelSummary {
    pub name: String,
    pub doc: String,
    /// Number of second-order DOFs.
    pub n2: usize,
    /// Number of first-order states.
    pub n1: usize,
}

/// The models compiled into the tool. Implemented once over all `runtime::Model`s.
pub trait Catalog {
    /// All models, in listing order.
    fn models(&self) -> Vec<ModelSummary>;
    /// Parameter descriptions of `model` (`M::Params::info()`); only called with a listed name.
    fn param_info(&self, model: &str) -> &'static [ParamInfo];
    /// The model's embedded default parameter file (`M::default_toml()`).
    fn default_toml(&self, model: &str) -> Option<&'static str>;
    /// Resolve the parameter set (use [`crate::params::resolve`]) and return the model's
    /// analyses bound to it. Only called with a listed name.
    fn open(
        &self,
        model: &str,
        params_file: Option<&Path>,
        sets: &[Assignment],
    ) -> Result<Box<dyn Analysis>, CliError>;
}

/// The numerical analyses of one model with a resolved parameter set. Every method returns
/// plain data; errors are [`CliError::analysis`] (exit code 1) with a message that says what
/// failed where (e.g. which grid point).
pub trait Analysis {
    /// All parameters with the values in use, declaration order (for the stamp).
    fn parameters(&self) -> Vec<(&'static str, f64)>;
    /// All operating points (Eq. 35) in the search range, with eigenvalues (Eq. 39).
    fn operating_points(&self) -> Result<Vec<OperatingPoint>, CliError>;
    /// Stability map: for each grid point (row-major, `k = iy * nx + ix`, parameter `x.name`
    /// set to `x.values()[ix]` and `y.name` to `y.values()[iy]`) the operating points found.
    /// A point where none was found is an empty [`GridPoint`], not an error.
    /// [`crate::grid::map_rows`] gives parallel rows with continuation.
    fn map(
        &self,
        x: &RangeSpec,
        y: &RangeSpec,
        progress: &Progress,
    ) -> Result<Vec<GridPoint>, CliError>;
    /// One-parameter sweep, one [`GridPoint`] per value of `param.values()`.
    fn sweep(&self, param: &RangeSpec, progress: &Progress) -> Result<Vec<GridPoint>, CliError>;
    /// One line saying how a map point is computed (continuation, what `n_operating_points`
    /// counts), recorded in the `grid` stamp of map.csv / map.json; `None` if not stated.
    fn map_method(&self) -> Option<String> {
        None
    }
    /// Eigenvalues and eigenvectors at each operating point.
    fn modes(&self) -> Result<Vec<ModesResult>, CliError>;
    /// Time integration of the nonlinear equations as `req` says (start, method, columns,
    /// decimation; or an ensemble over `req.ensemble`), streaming the time-history rows into
    /// `sink` while integrating, with post-processing ([`crate::simulation`]). A run stopped by
    /// a non-finite state is `Ok` with `summary.stopped` set (the rows written stay valid).
    fn simulate(
        &self,
        req: &crate::simulation::SimRequest,
        sink: &mut dyn crate::simulation::RowSink,
        progress: &Progress,
    ) -> Result<Simulation, CliError>;
}

fn write_out(out: &mut dyn Write, text: &str) -> Result<(), CliError> {
    out.write_all(text.as_bytes())
        .and_then(|_| out.flush())
        .map_err(|e| CliError::output(format!("cannot write to stdout: {e}")))
}

fn note(global: &GlobalArgs, text: &str) {
    if !global.quiet {
        eprintln!("{text}");
    }
}

/// Run the parsed command line. No subcommand = the default map.
pub fn run(cli: &Cli, catalog: &dyn Catalog, out: &mut dyn Write) -> Result<(), CliError> {
    let g = &cli.effective_global();
    crate::grid::configure_threads(g.jobs)?;
    match &cli.command {
        None => cmd_map(g, &MapArgs::default(), catalog, out).map(|_| ()),
        Some(Command::Models) => cmd_models(catalog, out),
        Some(Command::Params(a)) => cmd_params(g, a, catalog, out),
        Some(Command::Point(a)) => cmd_point(g, a, catalog, out),
        Some(Command::Modes(a)) => cmd_modes(g, a, catalog, out).map(|_| ()),
        Some(Command::Map(a)) => cmd_map(g, a, catalog, out).map(|_| ()),
        Some(Command::Sweep(a)) => cmd_sweep(g, a, catalog, out).map(|_| ()),
        Some(Command::Simulate(a)) => cmd_simulate(g, a, catalog, out).map(|_| ()),
    }
}

/// Check that `name` is a listed model; the error suggests close names.
pub fn find_model(catalog: &dyn Catalog, name: &str) -> Result<ModelSummary, CliError> {
    let models = catalog.models();
    if let Some(m) = models.iter().find(|m| m.name == name) {
        return Ok(m.clone());
    }
    let names: Vec<&str> = models.iter().map(|m| m.name.as_str()).collect();
    let list = if names.is_empty() {
        "none are available in this build".to_string()
    } else {
        format!("available: {}", names.join(", "))
    };
    let hint = crate::params::suggestion(name, &names);
    let hint = if hint.starts_with(';') {
        hint
    } else {
        String::new()
    };
    Err(CliError::input(format!(
        "--model `{name}`: no such model{hint} ({list})"
    )))
}

/// Unit of parameter `name` of a model ("" if unknown).
fn unit_of(info: &[ParamInfo], name: &str) -> String {
    info.iter()
        .find(|i| i.name == name)
        .map_or(String::new(), |i| i.unit.to_string())
}

fn check_axis(info: &[ParamInfo], flag: &str, r: &RangeSpec) -> Result<(), CliError> {
    if info.iter().any(|i| i.name == r.name) {
        return Ok(());
    }
    let names: Vec<&str> = info.iter().map(|i| i.name).collect();
    Err(CliError::input(format!(
        "{flag} `{r}`: the model has no parameter `{}`{}",
        r.name,
        crate::params::suggestion(&r.name, &names)
    )))
}

struct Session {
    model: ModelSummary,
    info: &'static [ParamInfo],
    analysis: Box<dyn Analysis>,
}

fn open(global: &GlobalArgs, catalog: &dyn Catalog) -> Result<Session, CliError> {
    let sets = parse_assignments("--set", &global.set)?;
    let model = find_model(catalog, global.model_name())?;
    let info = catalog.param_info(&model.name);
    let analysis = catalog.open(&model.name, global.params.as_deref(), &sets)?;
    Ok(Session {
        model,
        info,
        analysis,
    })
}

impl Session {
    fn stamp(&self) -> Stamp {
        Stamp::new(&self.model.name, self.analysis.parameters())
    }
}

/// `squeal models`.
pub fn cmd_models(catalog: &dyn Catalog, out: &mut dyn Write) -> Result<(), CliError> {
    let models = catalog.models();
    let w = models
        .iter()
        .map(|m| m.name.len())
        .max()
        .unwrap_or(4)
        .max(4);
    let mut s = format!(
        "{:<w$}  {:>5}  {:>5}  description\n",
        "name", "DOFs", "first"
    );
    for m in &models {
        s.push_str(&format!(
            "{:<w$}  {:>5}  {:>5}  {}\n",
            m.name, m.n2, m.n1, m.doc
        ));
    }
    if models.is_empty() {
        s.push_str("(no models in this build)\n");
    }
    write_out(out, &s)
}

/// `squeal params [MODEL]`.
pub fn cmd_params(
    global: &GlobalArgs,
    args: &ParamsArgs,
    catalog: &dyn Catalog,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let name = args.model.as_deref().unwrap_or(global.model_name());
    let model = find_model(catalog, name)?;
    if args.toml {
        let text = catalog.default_toml(&model.name).ok_or_else(|| {
            CliError::input(format!(
                "model `{}` has no default parameter file",
                model.name
            ))
        })?;
        return write_out(out, text);
    }
    let info = catalog.param_info(&model.name);
    if args.json {
        write_out(
            out,
            &json_text(&crate::params::params_json(&model.name, info)),
        )
    } else {
        write_out(out, &crate::params::params_table(&model.name, info))
    }
}

/// JSON body of one operating point: `state` (name → value), `residual`, `stable`,
/// `max_real`, `eigenvalues` (re, im, freq_hz, damping_ratio), `outputs`.
pub fn operating_point_json(p: &OperatingPoint) -> Value {
    let obj = |v: &[(String, f64)]| -> Value {
        Value::Object(
            v.iter()
                .map(|(k, x)| (k.clone(), finite_or_null(*x)))
                .collect(),
        )
    };
    json!({
        "state": obj(&p.state),
        "residual": finite_or_null(p.residual),
        "stable": !is_unstable(&p.eigenvalues),
        "max_real": finite_or_null(least_stable(&p.eigenvalues).map_or(f64::NAN, |i| p.eigenvalues[i].re)),
        "eigenvalues": serde_json::to_value(&p.eigenvalues).expect("eigenvalues serialize"),
        "outputs": obj(&p.outputs),
        "primary": p.primary,
        "compressive": p.compressive,
        "min_contact_compression": p.min_contact_compression.map_or(Value::Null, finite_or_null),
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
            if is_unstable(&p.eigenvalues) {
                "UNSTABLE"
            } else {
                "stable"
            },
            p.residual,
            match p.min_contact_compression {
                None => "none".to_string(),
                Some(c) if p.compressive => format!("compressive everywhere, min a − R_o|b| = {c:.4e} in"),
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
        let rho = p
            .eigenvalues
            .iter()
            .map(|e| e.re.hypot(e.im))
            .fold(0.0, f64::max);
        for e in eigs {
            s.push_str(&format!(
                "    {:>14.6e} {:>14.6e} {:>11.3} {:>10.5}{}\n",
                e.re,
                e.im,
                e.freq_hz,
                e.damping_ratio,
                if e.re > crate::report::STABILITY_REL_TOL * rho {
                    "  <- unstable"
                } else {
                    ""
                }
            ));
        }
    }
    s
}

/// `squeal point`.
pub fn cmd_point(
    global: &GlobalArgs,
    args: &PointArgs,
    catalog: &dyn Catalog,
    out: &mut dyn Write,
) -> Result<(), CliError> {
    let s = open(global, catalog)?;
    let points = s.analysis.operating_points()?;
    if points.is_empty() {
        return Err(CliError::analysis(format!(
            "{}: no operating point found",
            s.model.name
        )));
    }
    if args.json {
        let body = json!({
            "operating_points": points.iter().map(operating_point_json).collect::<Vec<_>>()
        });
        write_out(out, &json_text(&s.stamp().document(&body)?))
    } else {
        write_out(out, &operating_points_text(&s.model.name, &points))
    }
}

fn out_dir(arg: &Option<PathBuf>, command: &str) -> PathBuf {
    arg.clone().unwrap_or_else(|| default_out(command))
}

fn finish(
    global: &GlobalArgs,
    json_mode: bool,
    out: &mut dyn Write,
    dir: OutputDir,
    summary: &str,
) -> Result<PathBuf, CliError> {
    let files: Vec<String> = dir.files().to_vec();
    let path = dir.commit()?;
    let text = format!(
        "{summary}\nwrote {} files to {}/: {}\n",
        files.len(),
        path.display(),
        files.join(", ")
    );
    if json_mode {
        note(global, text.trim_end());
        Ok(path)
    } else {
        write_out(out, &text)?;
        Ok(path)
    }
}

fn plot_both<T>(
    dir: &mut OutputDir,
    stem: &str,
    data: &T,
    f: fn(&Path, &T) -> Result<(), plot::PlotError>,
) -> Result<(), CliError> {
    for ext in ["png", "svg"] {
        let path = dir.path_for(&format!("{stem}.{ext}"))?;
        f(&path, data)?;
    }
    Ok(())
}

/// `squeal map` (and `squeal` with no arguments). Returns the output directory.
pub fn cmd_map(
    global: &GlobalArgs,
    args: &MapArgs,
    catalog: &dyn Catalog,
    out: &mut dyn Write,
) -> Result<PathBuf, CliError> {
    let x = parse_range("--x", &args.x)?;
    let y = parse_range("--y", &args.y)?;
    if x.name == y.name {
        return Err(CliError::usage(format!(
            "--x `{}` and --y `{}` sweep the same parameter; choose two different ones",
            args.x, args.y
        )));
    }
    let n = x
        .count
        .checked_mul(y.count)
        .filter(|&n| n <= MAX_GRID_POINTS)
        .ok_or_else(|| {
            CliError::usage(format!(
                "--x `{}` × --y `{}`: grid too large (at most {MAX_GRID_POINTS} points)",
                args.x, args.y
            ))
        })?;
    let s = open(global, catalog)?;
    check_axis(s.info, "--x", &x)?;
    check_axis(s.info, "--y", &y)?;
    let mut dir = OutputDir::create(&out_dir(&args.out, "map"))?;

    let progress = Progress::new(n as u64, "map", global.quiet);
    let points = s.analysis.map(&x, &y, &progress);
    progress.finish();
    let points = points?;
    if points.len() != n {
        return Err(CliError::analysis(format!(
            "map returned {} grid points, expected {n}",
            points.len()
        )));
    }
    let result = MapResult { x, y, points };
    let (total, found, unstable) = result.counts();
    if found == 0 {
        return Err(CliError::analysis(format!(
            "{}: no operating point found at any of the {total} grid points",
            s.model.name
        )));
    }
    let mut grid = result.grid_json();
    if let (Some(m), Some(obj)) = (s.analysis.map_method(), grid.as_object_mut()) {
        obj.insert("method".into(), Value::String(m));
    }
    let stamp = s.stamp().with_grid(grid);
    dir.write_csv("map.csv", &stamp, &result.csv())?;
    let pd = result.plot_data(&s.model.name, &|n| unit_of(s.info, n));
    let boundary = contour_segments(&pd.xs, &pd.ys, &pd.max_real, 0.0);
    let nx = pd.xs.len();
    let rows = |v: &[f64]| -> Vec<Vec<Value>> {
        v.chunks(nx)
            .map(|r| r.iter().map(|&x| finite_or_null(x)).collect())
            .collect()
    };
    let body = json!({
        "x": { "name": pd.x.name, "unit": pd.x.unit, "values": pd.xs },
        "y": { "name": pd.y.name, "unit": pd.y.unit, "values": pd.ys },
        "n_points": total,
        "n_with_operating_point": found,
        "n_unstable": unstable,
        "max_real": rows(&pd.max_real),
        "freq_hz": rows(&pd.freq_hz),
        "stability_boundary": boundary.iter().map(|s| json!([[s[0].0, s[0].1], [s[1].0, s[1].1]])).collect::<Vec<_>>(),
    });
    dir.write_json("map.json", &stamp, &body)?;
    plot_both(&mut dir, "map", &pd, plot::stability_map)?;
    if args.json {
        write_out(
            out,
            &json_text(&stamp.document(&json!({
                "n_points": total,
                "n_with_operating_point": found,
                "n_unstable": unstable,
                "out_dir": dir.target().display().to_string(),
                "files": dir.files(),
            }))?),
        )?;
    }
    let summary = format!(
        "{}: map of {} × {}: {total} grid points, {found} with an operating point, {unstable} unstable",
        s.model.name, result.x, result.y
    );
    finish(global, args.json, out, dir, &summary)
}

/// `squeal sweep`.
pub fn cmd_sweep(
    global: &GlobalArgs,
    args: &SweepArgs,
    catalog: &dyn Catalog,
    out: &mut dyn Write,
) -> Result<PathBuf, CliError> {
    let param = parse_range("--param", &args.param)?;
    if param.count > MAX_GRID_POINTS {
        return Err(CliError::usage(format!(
            "--param `{}`: too many values (at most {MAX_GRID_POINTS})",
            args.param
        )));
    }
    if let Some(f) = args.max_freq {
        if !(f.is_finite() && f > 0.0) {
            return Err(CliError::usage(format!(
                "--max-freq `{f}`: expected a frequency > 0 (Hz)"
            )));
        }
    }
    let s = open(global, catalog)?;
    check_axis(s.info, "--param", &param)?;
    let mut dir = OutputDir::create(&out_dir(&args.out, "sweep"))?;
    let progress = Progress::new(param.count as u64, "sweep", global.quiet);
    let points = s.analysis.sweep(&param, &progress);
    progress.finish();
    let points = points?;
    if points.len() != param.count {
        return Err(CliError::analysis(format!(
            "sweep returned {} points, expected {}",
            points.len(),
            param.count
        )));
    }
    let result = SweepResult { param, points };
    let found = result
        .points
        .iter()
        .filter(|p| !p.points.is_empty())
        .count();
    if found == 0 {
        return Err(CliError::analysis(format!(
            "{}: no operating point found at any of the {} sweep values",
            s.model.name, result.param.count
        )));
    }
    let unstable = result
        .points
        .iter()
        .filter(|p| p.summary().unstable)
        .count();
    let stamp = s.stamp().with_grid(result.grid_json());
    dir.write_csv("sweep.csv", &stamp, &result.csv())?;
    dir.write_csv("eigenvalues.csv", &stamp, &result.eigen_csv())?;
    let unit = unit_of(s.info, &result.param.name);
    let body = json!({
        "param": { "name": result.param.name, "unit": unit, "values": result.param.values() },
        "points": result.points.iter().map(|p| json!({
            "summary": p.summary(),
            "operating_points": p.points.iter().map(|op| json!({
                "residual": finite_or_null(op.residual),
                "eigenvalues": op.eigenvalues,
            })).collect::<Vec<_>>(),
        })).collect::<Vec<_>>(),
    });
    dir.write_json("sweep.json", &stamp, &body)?;
    let locus = result.plot_data(&s.model.name, &unit, args.max_freq);
    plot_both(&mut dir, "root_locus", &locus, plot::root_locus)?;
    if args.json {
        write_out(
            out,
            &json_text(&stamp.document(&json!({
                "n_values": result.param.count,
                "n_with_operating_point": found,
                "n_unstable": unstable,
                "out_dir": dir.target().display().to_string(),
                "files": dir.files(),
            }))?),
        )?;
    }
    let summary = format!(
        "{}: sweep of {}: {} values, {found} with an operating point, {unstable} unstable",
        s.model.name, result.param, result.param.count
    );
    finish(global, args.json, out, dir, &summary)
}

/// `squeal modes`.
pub fn cmd_modes(
    global: &GlobalArgs,
    args: &ModesArgs,
    catalog: &dyn Catalog,
    out: &mut dyn Write,
) -> Result<PathBuf, CliError> {
    if args.count == 0 {
        return Err(CliError::usage(
            "--count `0`: expected a number of modes ≥ 1",
        ));
    }
    let s = open(global, catalog)?;
    let mut dir = OutputDir::create(&out_dir(&args.out, "modes"))?;
    let sets = s.analysis.modes()?;
    if sets.is_empty() {
        return Err(CliError::analysis(format!(
            "{}: no operating point found",
            s.model.name
        )));
    }
    let stamp = s.stamp();
    let mut table = crate::output::CsvTable::new(
        [
            "operating_point",
            "mode",
            "re",
            "im",
            "freq_hz",
            "damping_ratio",
        ]
        .into_iter()
        .map(String::from)
        .chain(
            sets[0]
                .dofs
                .iter()
                .flat_map(|(n, _)| [format!("{n}_amp"), format!("{n}_phase_deg")]),
        ),
    );
    let mut json_sets = Vec::new();
    let mut text = String::new();
    for (k, set) in sets.iter().enumerate() {
        let selected = set.selected(args.count);
        text.push_str(&format!(
            "operating point {}{}: {} oscillatory mode{} (least stable first); {}\n",
            k + 1,
            if set.point.primary { " (primary)" } else { "" },
            selected.len(),
            if selected.len() == 1 { "" } else { "s" },
            if set.normalization.is_empty() {
                "amplitudes relative to the largest component"
            } else {
                set.normalization.as_str()
            }
        ));
        let mut jm = Vec::new();
        for (j, m) in selected.iter().enumerate() {
            if m.shape.len() != set.dofs.len() {
                return Err(CliError::analysis(format!(
                    "mode {} has {} shape components for {} DOFs",
                    j + 1,
                    m.shape.len(),
                    set.dofs.len()
                )));
            }
            let re: Vec<f64> = m.shape.iter().map(|c| c.0).collect();
            let im: Vec<f64> = m.shape.iter().map(|c| c.1).collect();
            // Shapes arrive normalized by the analysis (`set.normalization`); only when none
            // is stated are they normalized here to the largest component.
            let (amp, phase) = if set.normalization.is_empty() {
                plot::normalize_mode(&re, &im)
            } else {
                shape_polar(&re, &im)
            }
            .ok_or_else(|| {
                CliError::analysis(format!("mode {} has a zero or non-finite shape", j + 1))
            })?;
            let mut row: Vec<crate::output::Cell> = vec![
                (k + 1).into(),
                (j + 1).into(),
                m.eigen.re.into(),
                m.eigen.im.into(),
                m.eigen.freq_hz.into(),
                m.eigen.damping_ratio.into(),
            ];
            if set.dofs.len() == sets[0].dofs.len() {
                for (a, p) in amp.iter().zip(&phase) {
                    row.push((*a).into());
                    row.push((*p).into());
                }
                table.push(row)?;
            }
            // Dominant DOFs by kinetic-energy share (unit-consistent) when the analysis gives
            // it, else by normalized amplitude.
            let dominant = if m.energy.len() == set.dofs.len() {
                dominant_dofs(&set.dofs, &m.energy)
            } else {
                dominant_dofs(&set.dofs, &amp)
            };
            let family_text = m.family.as_ref().map_or(String::new(), |f| {
                format!(
                    "  [{}: θ_s phase {:+.0}°{}]",
                    f.label,
                    f.theta_phase_deg,
                    f.lug_load
                        .map_or(String::new(), |l| format!(", lug load {l:.4e} lb/unit"))
                )
            });
            text.push_str(&format!(
                "  mode {}: {:9.3} Hz  re {:+.4e} 1/s  ζ {:+.5}  {}  dominant DOFs {}{}{}\n",
                j + 1,
                m.eigen.freq_hz,
                m.eigen.re,
                m.eigen.damping_ratio,
                if is_unstable(&set.point.eigenvalues)
                    && Some(m.eigen)
                        == least_stable(&set.point.eigenvalues).map(|i| set.point.eigenvalues[i])
                {
                    "UNSTABLE (most unstable mode)"
                } else if m.eigen.re > 0.0 {
                    "growing"
                } else {
                    "decaying"
                },
                dominant.join(", "),
                if m.energy.len() == set.dofs.len() {
                    " (by kinetic energy)"
                } else {
                    ""
                },
                family_text
            ));
            let shape = plot::ModeShape {
                title: format!(
                    "{}: mode {} at operating point {}: {:.2} Hz, Re λ = {:.4} 1/s, ζ = {:.5}",
                    s.model.name,
                    j + 1,
                    k + 1,
                    m.eigen.freq_hz,
                    m.eigen.re,
                    m.eigen.damping_ratio
                ) + if set.normalization.is_empty() {
                    ""
                } else {
                    " (amplitudes per DOF kind)"
                },
                dofs: set.dofs.iter().map(|d| d.0.clone()).collect(),
                amplitude: amp.clone(),
                phase_deg: phase.clone(),
            };
            let stem = if sets.len() == 1 {
                format!("mode_{:02}", j + 1)
            } else {
                format!("op{}_mode_{:02}", k + 1, j + 1)
            };
            plot_both(&mut dir, &stem, &shape, plot::mode_shape)?;
            jm.push(json!({
                "eigenvalue": m.eigen,
                "dominant_dofs": dominant,
                "family": m.family.as_ref().map(|f| json!({
                    "family": f.label,
                    "theta_phase_deg": f.theta_phase_deg,
                    "lug_load": f.lug_load,
                    "lug_ratio": f.lug_ratio,
                })),
                "shape": set.dofs.iter().zip(amp.iter().zip(&phase)).enumerate().map(|(i, ((n, u), (a, p)))| json!({
                    "dof": n, "unit": u, "amplitude": a, "phase_deg": p,
                    "kinetic_energy_share": m.energy.get(i).map_or(Value::Null, |e| finite_or_null(*e)),
                })).collect::<Vec<_>>(),
            }));
        }
        json_sets.push(json!({
            "operating_point": operating_point_json(&set.point),
            "normalization": set.normalization,
            "modes": jm,
        }));
    }
    let body = json!({ "operating_points": json_sets });
    dir.write_csv("modes.csv", &stamp, &table)?;
    dir.write_json("modes.json", &stamp, &body)?;
    if args.json {
        write_out(out, &json_text(&stamp.document(&body)?))?;
    } else {
        write_out(out, &text)?;
    }
    finish(
        global,
        args.json,
        out,
        dir,
        &format!("{}: modes", s.model.name),
    )
}

/// Fraction of the largest (normalized) amplitude that makes a DOF dominant in a mode.
pub const DOMINANT_FRACTION: f64 = 0.3;

/// Names of the DOFs with amplitude ≥ [`DOMINANT_FRACTION`] of the largest, largest first.
pub fn dominant_dofs(dofs: &[(String, String)], amp: &[f64]) -> Vec<String> {
    let top = amp.iter().copied().fold(0.0, f64::max);
    let mut v: Vec<(f64, &str)> = dofs
        .iter()
        .zip(amp)
        .filter(|(_, a)| **a >= DOMINANT_FRACTION * top && **a > 0.0)
        .map(|(d, a)| (*a, d.0.as_str()))
        .collect();
    v.sort_by(|a, b| b.0.total_cmp(&a.0));
    v.into_iter().map(|(_, n)| n.to_string()).collect()
}

/// Amplitude and phase (degrees, (−180, 180]) of already-normalized complex components.
pub fn shape_polar(re: &[f64], im: &[f64]) -> Option<(Vec<f64>, Vec<f64>)> {
    if re.is_empty() || re.len() != im.len() || re.iter().chain(im).any(|v| !v.is_finite()) {
        return None;
    }
    let amp: Vec<f64> = re.iter().zip(im).map(|(a, b)| a.hypot(*b)).collect();
    if amp.iter().all(|a| *a == 0.0) {
        return None;
    }
    let phase = re
        .iter()
        .zip(im)
        .map(|(a, b)| {
            let p = b.atan2(*a).to_degrees();
            if p <= -180.0 {
                p + 360.0
            } else {
                p
            }
        })
        .collect();
    Some((amp, phase))
}

/// Check `--t-end` and `--dt`.
pub fn check_time_args(t_end: f64, dt: f64) -> Result<(), CliError> {
    if !(t_end.is_finite() && t_end > 0.0) {
        return Err(CliError::usage(format!(
            "--t-end `{t_end}`: expected a time > 0 (s)"
        )));
    }
    if !(dt.is_finite() && dt > 0.0) {
        return Err(CliError::usage(format!(
            "--dt `{dt}`: expected a time step > 0 (s)"
        )));
    }
    if dt > t_end {
        return Err(CliError::usage(format!(
            "--dt `{dt}` is longer than --t-end `{t_end}`"
        )));
    }
    if t_end / dt > MAX_STEPS {
        return Err(CliError::usage(format!(
            "--t-end `{t_end}` / --dt `{dt}`: {:.3e} steps is more than the limit of {MAX_STEPS:e}",
            t_end / dt
        )));
    }
    Ok(())
}

/// Build the [`crate::simulation::SimRequest`] of `squeal simulate` from its flags (reads
/// `--from-state`). Errors name the flag (usage/input errors, exit code 2).
pub fn simulate_request(args: &SimulateArgs) -> Result<crate::simulation::SimRequest, CliError> {
    use crate::simulation::{Method, SimRequest, Start, DEFAULT_MODE_AMPLITUDE};
    check_time_args(args.t_end, args.dt)?;
    let method = match args.method.as_str() {
        "rk4" => Method::Rk4,
        "dopri" => Method::Dopri {
            rtol: args.rtol,
            atol: args.atol,
        },
        m => {
            return Err(CliError::usage(format!(
                "--method `{m}`: expected rk4 or dopri"
            )))
        }
    };
    let start = if let Some(p) = &args.perturb {
        let a = crate::spec::parse_assignment("--perturb", p)?;
        Start::Perturb {
            name: a.name,
            size: a.value,
        }
    } else if let Some(path) = &args.from_state {
        let origin = format!("--from-state `{}`", path.display());
        let text = squeal_runtime::params::read_text_file(path, "state file")
            .map_err(|e| CliError::input(format!("{origin}: {}", e.reason())))?;
        let v: Value = serde_json::from_str(&text).map_err(|e| {
            CliError::input(format!(
                "{origin}: invalid JSON at line {}, column {}: {e}",
                e.line(),
                e.column()
            ))
        })?;
        let Value::Object(map) = v else {
            return Err(CliError::input(format!(
                "{origin}: expected a JSON object {{\"name\": value, ...}}"
            )));
        };
        let mut values = Vec::new();
        for (k, x) in map {
            let x = x.as_f64().ok_or_else(|| {
                CliError::input(format!("{origin}: `{k}` is {x}, expected a number"))
            })?;
            values.push((k, x));
        }
        Start::FromState { origin, values }
    } else {
        Start::ModeAmplitude(args.mode_amplitude.unwrap_or(DEFAULT_MODE_AMPLITUDE))
    };
    let fit_window = match &args.fit_window {
        None => None,
        Some(w) => {
            let bad = || CliError::usage(format!("--fit-window `{w}`: expected T0:T1 in s"));
            let (a, b) = w.split_once(':').ok_or_else(bad)?;
            let a: f64 = a.trim().parse().map_err(|_| bad())?;
            let b: f64 = b.trim().parse().map_err(|_| bad())?;
            Some((a, b))
        }
    };
    let ensemble = match &args.ensemble {
        None => None,
        Some(e) => {
            let r = parse_range("--ensemble", e)?;
            if r.count > MAX_GRID_POINTS {
                return Err(CliError::usage(format!(
                    "--ensemble `{e}`: too many values (at most {MAX_GRID_POINTS})"
                )));
            }
            Some(r)
        }
    };
    let req = SimRequest {
        t_end: args.t_end,
        dt: args.dt,
        method,
        start,
        outputs: (!args.output.is_empty()).then(|| args.output.clone()),
        every: args.every,
        fit_window,
        ensemble,
    };
    crate::simulation::check_request(&req)?;
    Ok(req)
}

/// `squeal simulate`: one time history (streamed to time_history.csv), or an ensemble with
/// `--ensemble`. A run stopped by a non-finite state still writes (and commits) its partial
/// results, then fails with exit code 1.
pub fn cmd_simulate(
    global: &GlobalArgs,
    args: &SimulateArgs,
    catalog: &dyn Catalog,
    out: &mut dyn Write,
) -> Result<PathBuf, CliError> {
    use crate::simulation::{CsvSink, Method};
    let req = simulate_request(args)?;
    let s = open(global, catalog)?;
    let mut grid = json!({ "t_end": req.t_end, "dt": req.dt, "method": req.method.name() });
    if let Method::Dopri { rtol, atol } = req.method {
        grid["rtol"] = json!(rtol);
        grid["atol"] = json!(atol);
    }
    if let Some(e) = &req.ensemble {
        grid["ensemble"] = e.to_json();
        return cmd_ensemble(global, args, &req, &s, grid, out);
    }
    let mut dir = OutputDir::create(&out_dir(&args.out, "simulate"))?;
    let steps = (req.t_end / req.dt).ceil() as u64;
    let stamp = s.stamp().with_grid(grid);
    let csv_path = dir.path_for("time_history.csv")?;
    let file = std::fs::File::create(&csv_path)
        .map_err(|e| CliError::io("cannot create", &csv_path, &e))?;
    let mut sink = CsvSink::new(
        std::io::BufWriter::with_capacity(1 << 16, file),
        stamp.clone(),
        csv_path.display().to_string(),
    );
    sink.echo_warnings = true;
    let progress = Progress::new(steps, "simulate", global.quiet);
    let sim = s.analysis.simulate(&req, &mut sink, &progress);
    progress.finish();
    let sim = sim?;
    drop(sink);
    if let Some(bad) = sim.series.iter().find(|x| x.values.len() != sim.t.len()) {
        return Err(CliError::analysis(format!(
            "series `{}` has {} samples for {} times",
            bad.name,
            bad.values.len(),
            sim.t.len()
        )));
    }
    let sm = &sim.summary;
    let nyquist = sim.spectrum.freq_hz.last().copied().unwrap_or(0.0);
    let f_csv = if sm.max_natural_freq_hz.is_finite() {
        (2.0 * sm.max_natural_freq_hz).min(nyquist)
    } else {
        nyquist
    };
    dir.write_csv("spectrum.csv", &stamp, &sim.spectrum_csv(f_csv))?;
    let mut summary_json = serde_json::to_value(sm)
        .map_err(|e| CliError::output(format!("cannot serialize the summary: {e}")))?;
    summary_json["spectrum_signal"] = json!(sim.spectrum.signal);
    summary_json["method"] = json!(sim.method);
    summary_json["start"] = sim.start.clone();
    summary_json["columns"] = json!(sim.columns.iter().map(|c| &c.0).collect::<Vec<_>>());
    summary_json["initial_state"] = Value::Object(
        sim.initial_state
            .iter()
            .map(|(k, v)| (k.clone(), finite_or_null(*v)))
            .collect(),
    );
    summary_json["warnings"] = json!(sim.warnings);
    dir.write_json("simulate.json", &stamp, &summary_json)?;
    let method = if sim.method == "dopri" {
        "Dormand–Prince 5(4)"
    } else {
        "RK4"
    };
    if sim.t.len() >= 2 && !sim.series.is_empty() {
        let history = plot::TimeHistory {
            title: format!(
                "{}: time history ({method}, dt = {} s){}",
                s.model.name,
                req.dt,
                if sm.stopped.is_some() {
                    " — stopped: non-finite state"
                } else {
                    ""
                }
            ),
            t: sim.t.clone(),
            series: sim.series.clone(),
        };
        plot_both(&mut dir, "time_history", &history, plot::time_history)?;
    }
    let f_plot = if sm.dominant_freq_hz.is_finite() {
        (4.0 * sm.dominant_freq_hz).max(500.0).min(f_csv)
    } else {
        f_csv
    };
    let nplot = sim.spectrum.freq_hz.partition_point(|f| *f <= f_plot);
    if nplot >= 2 {
        let spec = plot::Spectrum {
            title: format!(
                "{}: spectrum of {} (Hann window, 0 – {:.3} s)",
                s.model.name, sim.spectrum.signal, sm.t_reached
            ),
            freq_hz: sim.spectrum.freq_hz[..nplot].to_vec(),
            amplitude: sim.spectrum.amplitude[..nplot].to_vec(),
            amplitude_label: plot::Axis::new(
                format!("{} amplitude", sim.spectrum.signal),
                sim.spectrum.unit.clone(),
            )
            .label(),
            peak_hz: sm
                .dominant_freq_hz
                .is_finite()
                .then_some(sm.dominant_freq_hz),
        };
        plot_both(&mut dir, "spectrum", &spec, plot::spectrum)?;
    }
    let lc = match &sm.limit_cycle {
        Some(c) => format!(
            "amplitude {:.4e} {} at {:.3} Hz about {:.6e} (settled at {:.3} s)",
            c.amplitude, sim.spectrum.unit, c.freq_hz, c.mean, c.t_settled
        ),
        None => "none".to_string(),
    };
    let text = format!(
        "{}: simulated {} s with {method}, dt = {} s ({} steps, {} rows)\n  \
         growth rate          {:+.4} 1/s (linearized: {:+.4} 1/s)\n  \
         dominant frequency   {:.3} Hz (linearized: {:.3} Hz)\n  \
         {:<20} {:.4e} {}\n  \
         limit cycle          {lc}\n  \
         rim separation       {}{}",
        s.model.name,
        sm.t_reached,
        req.dt,
        sm.steps,
        sm.rows,
        sm.growth_rate,
        sm.linear_growth_rate,
        sm.dominant_freq_hz,
        sm.linear_freq_hz,
        if sim.spectrum.signal == "F_rod" {
            "rod load amplitude".to_string()
        } else {
            format!("{} amplitude", sim.spectrum.signal)
        },
        sm.rod_load_amplitude,
        sim.spectrum.unit,
        sm.rim_separation
            .map_or("none".to_string(), |t| format!("at t = {t:.6} s")),
        sm.stopped
            .as_ref()
            .map_or(String::new(), |m| format!("\n  STOPPED: {m}")),
    );
    if args.json {
        write_out(out, &json_text(&stamp.document(&summary_json)?))?;
    }
    let stopped = sm.stopped.clone();
    let path = finish(global, args.json, out, dir, &text)?;
    match stopped {
        Some(m) => Err(CliError::analysis(format!(
            "{m} (partial results written to {}/)",
            path.display()
        ))),
        None => Ok(path),
    }
}

fn cmd_ensemble(
    global: &GlobalArgs,
    args: &SimulateArgs,
    req: &crate::simulation::SimRequest,
    s: &Session,
    grid: Value,
    out: &mut dyn Write,
) -> Result<PathBuf, CliError> {
    let range = req.ensemble.as_ref().expect("ensemble request");
    check_axis(s.info, "--ensemble", range)?;
    let mut dir = OutputDir::create(&out_dir(&args.out, "simulate"))?;
    let stamp = s.stamp().with_grid(grid);
    let progress = Progress::new(range.count as u64, "ensemble", global.quiet);
    let sim = s
        .analysis
        .simulate(req, &mut crate::simulation::NullSink, &progress);
    progress.finish();
    let sim = sim?;
    if sim.ensemble.len() != range.count {
        return Err(CliError::analysis(format!(
            "ensemble returned {} members, expected {}",
            sim.ensemble.len(),
            range.count
        )));
    }
    dir.write_csv("ensemble.csv", &stamp, &sim.ensemble_csv(&range.name))?;
    let unit = unit_of(s.info, &range.name);
    let members: Vec<Value> = sim
        .ensemble
        .iter()
        .map(|m| json!({ "value": m.value, "summary": m.summary, "error": m.error }))
        .collect();
    let failed = sim.ensemble.iter().filter(|m| m.error.is_some()).count();
    let with_lc = sim
        .ensemble
        .iter()
        .filter(|m| m.summary.as_ref().is_some_and(|s| s.limit_cycle.is_some()))
        .count();
    let body = json!({
        "param": { "name": range.name, "unit": unit, "values": range.values() },
        "members": members,
        "n_failed": failed,
        "n_limit_cycle": with_lc,
    });
    dir.write_json("ensemble.json", &stamp, &body)?;
    let data = crate::simulation::EnsemblePlot::from_members(
        &format!("{}: ensemble over {}", s.model.name, range.name),
        plot::Axis::new(range.name.clone(), unit).label(),
        &sim.ensemble,
    );
    plot_both(
        &mut dir,
        "ensemble",
        &data,
        crate::simulation::plot_ensemble,
    )?;
    if args.json {
        write_out(out, &json_text(&stamp.document(&body)?))?;
    }
    let text = format!(
        "{}: ensemble of {} runs over {range}: {with_lc} with a limit cycle, {failed} failed or stopped",
        s.model.name, range.count
    );
    finish(global, args.json, out, dir, &text)
}

#[cfg(test)]
mod tests {
    //! End-to-end tests of the handlers with an analytic stand-in for the runtime: a model whose
    //! "eigenvalues" are closed-form functions of (P_net, mu_brk), unstable above the line
    //! mu_brk = 0.1 + P_net/5000 (the trend of paper Fig. 4).
    use super::*;
    use crate::cli::Cli;
    use crate::params::tests::TestParams;
    use crate::plot::Series;
    use crate::report::{Eigen, Mode, PointSummary};
    use clap::Parser;
    use squeal_runtime::ParamSet;
    use std::f64::consts::PI;

    struct Toy {
        p: TestParams,
        fail_map: bool,
    }

    fn eigs(p_net: f64, mu: f64) -> Vec<Eigen> {
        let a = 40.0 * (mu - 0.1 - p_net / 5000.0);
        let w = 2.0 * PI * (150.0 + p_net / 30.0);
        vec![Eigen::new(a, w), Eigen::new(a, -w), Eigen::new(-800.0, 0.0)]
    }

    fn point(p: &TestParams) -> OperatingPoint {
        OperatingPoint {
            state: vec![("x_s".into(), p.P_net * 1e-5), ("omega_w".into(), 40.0)],
            residual: 1e-13,
            eigenvalues: eigs(p.P_net, p.mu_brk),
            outputs: vec![("F_rod".into(), 12.0 * p.P_net)],
            compressive: true,
            min_contact_compression: Some(1e-3),
            primary: true,
        }
    }

    impl Analysis for Toy {
        fn parameters(&self) -> Vec<(&'static str, f64)> {
            crate::params::values(&self.p)
        }
        fn operating_points(&self) -> Result<Vec<OperatingPoint>, CliError> {
            Ok(vec![point(&self.p)])
        }
        fn map(
            &self,
            x: &RangeSpec,
            y: &RangeSpec,
            progress: &Progress,
        ) -> Result<Vec<GridPoint>, CliError> {
            let (xs, ys) = (x.values(), y.values());
            crate::grid::map_rows(
                xs.len(),
                ys.len(),
                progress,
                |ix, iy, _prev: Option<&GridPoint>| {
                    if self.fail_map && ix == 2 && iy == 1 {
                        return Err(CliError::analysis("Newton failed at grid point (2, 1)"));
                    }
                    let mut p = self.p.clone();
                    *p.get_mut(&x.name).unwrap() = xs[ix];
                    *p.get_mut(&y.name).unwrap() = ys[iy];
                    // One grid point without an operating point.
                    if ix == 0 && iy == 0 {
                        return Ok(GridPoint::default());
                    }
                    Ok(GridPoint {
                        points: vec![PointSummary::from(&point(&p))],
                    })
                },
            )
        }
        fn sweep(
            &self,
            param: &RangeSpec,
            progress: &Progress,
        ) -> Result<Vec<GridPoint>, CliError> {
            crate::grid::map_sweep(param.count, progress, |i, _prev: Option<&GridPoint>| {
                let mut p = self.p.clone();
                *p.get_mut(&param.name).unwrap() = param.values()[i];
                Ok(GridPoint {
                    points: vec![PointSummary::from(&point(&p))],
                })
            })
        }
        fn modes(&self) -> Result<Vec<ModesResult>, CliError> {
            let e = eigs(self.p.P_net, self.p.mu_brk);
            Ok(vec![ModesResult {
                dofs: vec![
                    ("x_s".into(), "in".into()),
                    ("phi_s".into(), "rad".into()),
                    ("omega_w".into(), "rad/s".into()),
                ],
                point: point(&self.p),
                modes: vec![
                    Mode {
                        eigen: e[0],
                        shape: vec![(1.0, 0.0), (0.0, 0.5), (0.1, 0.0)],
                        energy: Vec::new(),
                        family: None,
                    },
                    Mode {
                        eigen: e[1],
                        shape: vec![(1.0, 0.0), (0.0, -0.5), (0.1, 0.0)],
                        energy: Vec::new(),
                        family: None,
                    },
                    Mode {
                        eigen: e[2],
                        shape: vec![(0.0, 0.0), (0.0, 0.0), (1.0, 0.0)],
                        energy: Vec::new(),
                        family: None,
                    },
                ],
                normalization: String::new(),
            }])
        }
        fn simulate(
            &self,
            req: &crate::simulation::SimRequest,
            sink: &mut dyn crate::simulation::RowSink,
            progress: &Progress,
        ) -> Result<Simulation, CliError> {
            // A 180 Hz oscillation of the rod load that grows (logistic envelope) onto a
            // 100 lb limit cycle about 3600 lb; every step is one row.
            let dt = req.dt;
            let n = (req.t_end / dt).round() as usize + 1;
            let columns = vec![
                ("x_s".to_string(), "in".to_string()),
                ("F_rod".to_string(), "lb".to_string()),
            ];
            sink.begin(&columns)?;
            let (mut t, mut x, mut f) = (Vec::new(), Vec::new(), Vec::new());
            for i in 0..n {
                let ti = i as f64 * dt;
                let a = 1.0 / (1.0 + (-200.0 * (ti - 0.04)).exp());
                let xi = 1e-3 * a * (2.0 * PI * 180.0 * ti).sin();
                let fi = 3600.0 + 1e5 * xi;
                sink.row(ti, &[xi, fi])?;
                t.push(ti);
                x.push(xi);
                f.push(fi);
            }
            sink.finish()?;
            progress.inc(n as u64);
            let (mut summary, mut spectrum) = crate::simulation::analyse_signal(
                &f,
                &crate::simulation::SignalSettings {
                    dt,
                    level: Some(3600.0),
                    fit_window: None,
                },
                None,
            );
            spectrum.signal = "F_rod".into();
            spectrum.unit = "lb".into();
            summary.t_reached = t[n - 1];
            summary.steps = n as u64 - 1;
            summary.rows = n as u64;
            Ok(Simulation {
                columns,
                t,
                series: vec![
                    Series {
                        name: "F_rod".into(),
                        unit: "lb".into(),
                        values: f,
                    },
                    Series {
                        name: "x_s".into(),
                        unit: "in".into(),
                        values: x,
                    },
                ],
                spectrum,
                summary,
                method: req.method.name().into(),
                ..Simulation::default()
            })
        }
    }

    struct ToyCatalog {
        fail_map: bool,
    }

    impl Catalog for ToyCatalog {
        fn models(&self) -> Vec<ModelSummary> {
            vec![ModelSummary {
                name: "toy".into(),
                doc: "analytic stand-in".into(),
                n2: 2,
                n1: 1,
            }]
        }
        fn param_info(&self, _model: &str) -> &'static [ParamInfo] {
            TestParams::info()
        }
        fn default_toml(&self, _model: &str) -> Option<&'static str> {
            Some("P_net = 300.0\n")
        }
        fn open(
            &self,
            _model: &str,
            file: Option<&Path>,
            sets: &[Assignment],
        ) -> Result<Box<dyn Analysis>, CliError> {
            Ok(Box::new(Toy {
                p: crate::params::resolve(file, sets)?,
                fail_map: self.fail_map,
            }))
        }
    }

    fn scratch(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("squeal-cmd-test-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// Run a command line against the toy catalog; (result, stdout).
    fn run_args(args: &[&str], fail_map: bool) -> (Result<(), CliError>, String) {
        let all = std::iter::once("squeal")
            .chain(args.iter().copied())
            .chain(["--model", "toy", "-q"]);
        let cli = Cli::try_parse_from(all).unwrap();
        let mut out = Vec::new();
        let r = run(&cli, &ToyCatalog { fail_map }, &mut out);
        (r, String::from_utf8(out).unwrap())
    }

    fn data_lines(csv: &str) -> Vec<&str> {
        csv.lines().filter(|l| !l.starts_with('#')).collect()
    }

    #[test]
    fn map_writes_csv_json_and_plots() {
        let root = scratch("map");
        let out = root.join("fig4");
        let (r, text) = run_args(
            &[
                "map",
                "--x",
                "P_net=100:3000:12",
                "--y",
                "mu_brk=0.1:0.7:9",
                "--out",
                out.to_str().unwrap(),
                "--set",
                "K3=1e6",
            ],
            false,
        );
        r.unwrap();
        assert!(
            text.contains("108 grid points, 107 with an operating point"),
            "{text}"
        );
        assert!(
            text.contains(&format!("wrote 4 files to {}/", out.display())),
            "{text}"
        );
        let csv = std::fs::read_to_string(out.join("map.csv")).unwrap();
        assert!(csv.starts_with("# model: toy\n# software: squeal "));
        assert!(
            csv.contains(r#""K3":1000000.0"#),
            "stamp has the --set value"
        );
        let rows = data_lines(&csv);
        assert_eq!(
            rows[0],
            "P_net,mu_brk,n_operating_points,max_real,freq_hz,damping_ratio,unstable,max_residual,family"
        );
        assert_eq!(rows.len(), 1 + 108);
        assert_eq!(
            rows[1], "100,0.1,0,,,,0,,",
            "grid point without operating point: empty fields"
        );
        // Row for (ix=1, iy=0): P_net = 100 + 2900/11, mu_brk = 0.1 → stable, max_real < 0.
        let f: Vec<&str> = rows[2].split(',').collect();
        let p: f64 = f[0].parse().unwrap();
        assert!((p - (100.0 + 2900.0 / 11.0)).abs() < 1e-9);
        let mr: f64 = f[3].parse().unwrap();
        assert!((mr - 40.0 * (0.1 - 0.1 - p / 5000.0)).abs() < 1e-9);
        let top_left: Vec<&str> = rows[1 + 8 * 12].split(',').collect();
        assert_eq!((top_left[0], top_left[1], top_left[6]), ("100", "0.7", "1"));
        // (3000, 0.7) lies exactly on the analytic boundary: max_real = 0 is not unstable.
        let top_right: Vec<&str> = rows[108].split(',').collect();
        assert_eq!(
            (top_right[0], top_right[1], top_right[6]),
            ("3000", "0.7", "0")
        );

        let j: Value =
            serde_json::from_str(&std::fs::read_to_string(out.join("map.json")).unwrap()).unwrap();
        assert_eq!(j["model"], "toy");
        assert_eq!(j["grid"]["x"]["count"], 12);
        assert_eq!(j["parameters"]["K3"], 1e6);
        assert_eq!(j["max_real"].as_array().unwrap().len(), 9);
        assert!(j["max_real"][0][0].is_null());
        assert!(j["stability_boundary"].as_array().unwrap().len() > 5);
        for f in ["map.png", "map.svg", crate::output::MARKER_FILE] {
            assert!(out.join(f).is_file(), "{f}");
        }
        std::fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn failed_map_leaves_no_output() {
        let root = scratch("mapfail");
        let out = root.join("m");
        let (r, _) = run_args(
            &[
                "map",
                "--x",
                "P_net=100:3000:5",
                "--y",
                "mu_brk=0.1:0.7:4",
                "--out",
                out.to_str().unwrap(),
            ],
            true,
        );
        let e = r.unwrap_err();
        assert_eq!(e.exit_code(), 1);
        assert_eq!(e.to_string(), "Newton failed at grid point (2, 1)");
        assert_eq!(
            std::fs::read_dir(&root).unwrap().count(),
            0,
            "nothing left behind"
        );
        std::fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn input_and_usage_errors() {
        let cases: &[(&[&str], i32, &str)] = &[
            (
                &["map", "--x", "P_net=100:3000"],
                2,
                "--x `P_net=100:3000`: expected NAME=START:STOP:COUNT, got 2 fields after `=`",
            ),
            (
                &["map", "--x", "P_nt=1:2:3"],
                2,
                "--x `P_nt=1:2:3`: the model has no parameter `P_nt`; did you mean `P_net`?",
            ),
            (
                &["map", "--x", "P_net=1:2:3", "--y", "P_net=1:2:3"],
                2,
                "sweep the same parameter",
            ),
            (
                &["map", "--x", "P_net=1:2:2000", "--y", "mu_brk=1:2:2000"],
                2,
                "grid too large",
            ),
            (
                &["point", "--set", "mu_brk"],
                2,
                "--set `mu_brk`: expected name=value (no `=` found)",
            ),
            (
                &["point", "--set", "mu=0.3"],
                2,
                "the model has no parameter `mu`",
            ),
            (
                &["point", "--set", "P_net=-5"],
                2,
                "invalid parameters: P_net = -5 must be ≥ 0",
            ),
            (
                &["point", "--params", "/nonexistent/p.toml"],
                2,
                "--params `/nonexistent/p.toml`",
            ),
            (
                &["simulate", "--dt", "0"],
                2,
                "--dt `0`: expected a time step > 0 (s)",
            ),
            (
                &["simulate", "--t-end", "1", "--dt", "2"],
                2,
                "longer than --t-end",
            ),
            (
                &["simulate", "--t-end", "1e9", "--dt", "1e-6"],
                2,
                "steps is more than the limit",
            ),
            (
                &["sweep", "--param", "K3=1:2:0"],
                2,
                "COUNT must be an integer ≥ 1, got 0",
            ),
            (&["modes", "--count", "0"], 2, "--count `0`"),
        ];
        for (args, code, msg) in cases {
            let (r, _) = run_args(args, false);
            let e = r.unwrap_err();
            assert_eq!(e.exit_code(), *code, "{args:?}: {e}");
            assert!(e.to_string().contains(msg), "{args:?}: {e}");
            assert!(!e.to_string().contains('\n'));
        }
        let cli = Cli::try_parse_from(["squeal", "point", "--model", "single_whel"]).unwrap();
        let e = run(&cli, &ToyCatalog { fail_map: false }, &mut Vec::new()).unwrap_err();
        assert_eq!(
            e.to_string(),
            "--model `single_whel`: no such model (available: toy)"
        );
        assert_eq!(e.exit_code(), 2);
    }

    #[test]
    fn point_json_contract() {
        let (r, text) = run_args(
            &[
                "point",
                "--json",
                "--set",
                "P_net=1500",
                "--set",
                "mu_brk=0.6",
            ],
            false,
        );
        r.unwrap();
        let j: Value = serde_json::from_str(&text).unwrap();
        assert_eq!(j["software"], crate::output::software_id());
        assert_eq!(j["parameters"]["P_net"], 1500.0);
        let op = &j["operating_points"][0];
        assert_eq!(op["state"]["omega_w"], 40.0);
        assert_eq!(op["residual"], 1e-13);
        assert_eq!(op["stable"], false);
        let e = &op["eigenvalues"][0];
        assert!((e["re"].as_f64().unwrap() - 40.0 * (0.6 - 0.1 - 0.3)).abs() < 1e-12);
        assert!((e["freq_hz"].as_f64().unwrap() - 200.0).abs() < 1e-9);
        assert!(e["im"].is_f64() && e["damping_ratio"].as_f64().unwrap() < 0.0);
        let (r, text) = run_args(&["point"], false);
        r.unwrap();
        assert!(
            text.contains("toy: 1 operating point") && text.contains("stable"),
            "{text}"
        );
    }

    #[test]
    fn sweep_modes_simulate_outputs() {
        let root = scratch("others");
        let o = |n: &str| root.join(n).to_str().unwrap().to_string();
        let (r, _) = run_args(
            &["sweep", "--param", "P_net=100:3000:15", "--out", &o("sw")],
            false,
        );
        r.unwrap();
        let csv = std::fs::read_to_string(root.join("sw/sweep.csv")).unwrap();
        assert_eq!(data_lines(&csv).len(), 16);
        let ev = std::fs::read_to_string(root.join("sw/eigenvalues.csv")).unwrap();
        assert_eq!(data_lines(&ev).len(), 1 + 15 * 3);
        assert!(
            root.join("sw/root_locus.png").is_file() && root.join("sw/root_locus.svg").is_file()
        );

        let (r, text) = run_args(&["modes", "--out", &o("md"), "--json"], false);
        r.unwrap();
        let j: Value = serde_json::from_str(&text).unwrap();
        let modes = j["operating_points"][0]["modes"].as_array().unwrap();
        assert_eq!(modes.len(), 1, "only the oscillatory mode with im > 0");
        assert_eq!(modes[0]["shape"][0]["amplitude"], 1.0);
        assert_eq!(modes[0]["shape"][1]["phase_deg"], 90.0);
        assert!(root.join("md/mode_01.png").is_file());
        let mc = std::fs::read_to_string(root.join("md/modes.csv")).unwrap();
        assert!(data_lines(&mc)[0].ends_with("omega_w_amp,omega_w_phase_deg"));

        let (r, text) = run_args(
            &[
                "simulate",
                "--t-end",
                "0.2",
                "--dt",
                "1e-4",
                "--json",
                "--out",
                &o("sim"),
            ],
            false,
        );
        r.unwrap();
        let j: Value = serde_json::from_str(&text).unwrap();
        for k in [
            "growth_rate",
            "dominant_freq_hz",
            "rod_load_amplitude",
            "limit_cycle",
        ] {
            assert!(!j[k].is_null(), "{k}");
        }
        let lc = &j["limit_cycle"];
        assert!(
            (lc["amplitude"].as_f64().unwrap() - 100.0).abs() < 1.0,
            "{lc}"
        );
        assert!(
            (lc["freq_hz"].as_f64().unwrap() - 180.0).abs() < 0.5,
            "{lc}"
        );
        assert!((lc["mean"].as_f64().unwrap() - 3600.0).abs() < 1.0, "{lc}");
        assert!((j["dominant_freq_hz"].as_f64().unwrap() - 180.0).abs() < 0.5);
        assert!(j["rim_separation"].is_null() && j["stopped"].is_null());
        assert_eq!(j["grid"]["dt"], 1e-4);
        let th = std::fs::read_to_string(root.join("sim/time_history.csv")).unwrap();
        assert_eq!(data_lines(&th)[0], "t,x_s,F_rod");
        assert_eq!(data_lines(&th).len(), 1 + 2001);
        for f in [
            "time_history.png",
            "time_history.svg",
            "spectrum.png",
            "spectrum.svg",
            "spectrum.csv",
            "simulate.json",
        ] {
            assert!(root.join("sim").join(f).is_file(), "{f}");
        }
        std::fs::remove_dir_all(&root).unwrap();
    }

    #[test]
    fn models_and_params_listing() {
        let mut out = Vec::new();
        cmd_models(&ToyCatalog { fail_map: false }, &mut out).unwrap();
        assert!(String::from_utf8(out).unwrap().contains("toy"));
        let (r, text) = run_args(&["params"], false);
        r.unwrap();
        assert!(text.contains("P_net") && text.contains("psi"));
        let (r, text) = run_args(&["params", "--toml"], false);
        r.unwrap();
        assert_eq!(text, "P_net = 300.0\n");
    }

    #[test]
    fn main_with_exit_codes() {
        let cat = ToyCatalog { fail_map: false };
        let args = |v: &[&str]| v.iter().map(std::ffi::OsString::from).collect::<Vec<_>>();
        let mut out = Vec::new();
        assert_eq!(
            crate::main_with(args(&["squeal", "--help"]), &cat, &mut out),
            0
        );
        assert!(String::from_utf8(out).unwrap().contains("Exit codes"));
        assert_eq!(
            crate::main_with(args(&["squeal", "map", "--bogus"]), &cat, &mut Vec::new()),
            2
        );
        assert_eq!(
            crate::main_with(
                args(&["squeal", "point", "--model", "nope"]),
                &cat,
                &mut Vec::new()
            ),
            2
        );
        let e = crate::error::from_clap(&Cli::try_parse_from(["squeal", "mapp"]).unwrap_err());
        assert!(
            e.to_string().starts_with("unrecognized subcommand 'mapp'"),
            "{e}"
        );
        assert!(!e.to_string().contains('\n'));
    }
}
