//! `squeal simulate`: one time history (streamed to time_history.csv), or an ensemble of them
//! with `--ensemble`.

use std::io::Write;
use std::path::{Path, PathBuf};

use serde_json::{json, Value};
use squeal_analysis::axis::check_count;
use squeal_analysis::{AnyStudy, Linspace, Method, Ref, SimRequest, Start};
use squeal_input::echo;

use crate::cli::{GlobalArgs, SimulateArgs, DEFAULT_DT};
use crate::commands::{finish, open, open_with, out_dir, plot_both, sets, stamp, write_out};
use crate::csv::CsvSink;
use crate::error::{CliError, Names};
use crate::limits;
use crate::output_dir::OutputDir;
use crate::plot::ensemble::ensemble;
use crate::plot::spectrum::spectrum;
use crate::plot::time_history::time_history;
use crate::plot::Axis;
use crate::progress::Bar;
use crate::render::ensemble::{ensemble_counts, ensemble_csv, ensemble_json, ensemble_plot};
use crate::render::number;
use crate::render::simulate::{
    history_plot, spectrum_csv, spectrum_csv_limit, spectrum_plot, summary_json, summary_text,
};
use crate::spec::{parse_number_assignment, parse_range, parse_state};
use crate::stamp::json_text;

/// The start of `--perturb`, `--from-state` (read here) or `--mode-amplitude`.
fn start(args: &SimulateArgs) -> Result<Start, CliError> {
    if let Some(p) = &args.perturb {
        let (name, size) = parse_number_assignment("--perturb", p)?;
        return Ok(Start::Perturb { name, size });
    }
    if let Some(path) = &args.from_state {
        return from_state(path);
    }
    Ok(Start::ModeAmplitude(args.mode_amplitude.unwrap_or(
        squeal_analysis::simulate::DEFAULT_MODE_AMPLITUDE,
    )))
}

/// `--from-state FILE.json`: a JSON object of state components ([`parse_state`]).
fn from_state(path: &Path) -> Result<Start, CliError> {
    let origin = format!("--from-state `{}`", path.display());
    let text = squeal_input::read_text_file(path, "state file")
        .map_err(|e| CliError::input(format!("{origin}: {}", e.reason())))?;
    let values = parse_state(&origin, &text).map_err(CliError::input)?;
    Ok(Start::FromState { origin, values })
}

/// The analysis request of `squeal simulate`'s flags (reads `--from-state`), checked. Errors
/// name the flag (usage/input errors, exit code 2). Without `--dt` the step is [`DEFAULT_DT`]
/// until [`automatic_step`] replaces it.
pub fn request(args: &SimulateArgs) -> Result<SimRequest, CliError> {
    let method = args
        .method
        .parse::<Method>()
        .map_err(|e| Names::default().error(e))?
        .with_tolerances(args.rtol, args.atol);
    let fit_window = match &args.fit_window {
        None => None,
        Some(w) => {
            let bad =
                || CliError::usage(format!("--fit-window `{}`: expected T0:T1 in s", echo(w)));
            let (a, b) = w.split_once(':').ok_or_else(bad)?;
            let a: f64 = a.trim().parse().map_err(|_| bad())?;
            let b: f64 = b.trim().parse().map_err(|_| bad())?;
            Some((a, b))
        }
    };
    // without --dt a placeholder that passes the checks until `automatic_step` chooses
    let dt = args
        .dt
        .unwrap_or(if args.t_end.is_finite() && args.t_end > 0.0 {
            DEFAULT_DT.min(args.t_end)
        } else {
            DEFAULT_DT
        });
    let mut req = SimRequest::new(args.t_end, dt);
    req.method = method;
    req.every = args.every;
    req.fit_window = fit_window;
    req.outputs = (!args.output.is_empty()).then(|| args.output.clone());
    req.start = start(args)?;
    req.check()?;
    Ok(req)
}

/// Without `--dt`, the library's automatic step ([`squeal_analysis::Study::choose_step`], the
/// rule Python's `simulate(dt=None)` follows too): where it is not [`DEFAULT_DT`] its note goes
/// to stderr — as a note where the step meets RK4's accuracy rule, else the run warns with it.
/// A step the user gave is never changed.
fn automatic_step(
    model: &dyn AnyStudy,
    global: &GlobalArgs,
    args: &SimulateArgs,
    req: &mut SimRequest,
) -> Result<(), CliError> {
    if args.dt.is_some() {
        return Ok(());
    }
    let study = open(model, global)?;
    let names = Names::default();
    study.choose_step(req).map_err(|e| names.error(e))?;
    if let Some(c) = &req.auto_step {
        if let (true, Some(n)) = (c.accurate, &c.note) {
            eprintln!("note: {}", names.message(n));
        }
    }
    Ok(())
}

/// The grid stamp of a run: `t_end`, `dt`, `method` (and tolerances of DOPRI).
fn grid(req: &SimRequest) -> Value {
    let mut grid = json!({ "t_end": req.t_end, "dt": req.dt, "method": req.method.name() });
    if let Method::Dopri { rtol, atol } = req.method {
        grid["rtol"] = json!(rtol);
        grid["atol"] = json!(atol);
    }
    grid
}

/// `squeal simulate`. A run stopped by a non-finite state still writes (and commits) its
/// partial results, then fails with exit code 1.
pub fn run(
    model: &dyn AnyStudy,
    global: &GlobalArgs,
    args: &SimulateArgs,
    out: &mut dyn Write,
) -> Result<PathBuf, CliError> {
    let mut req = request(args)?;
    automatic_step(model, global, args, &mut req)?;
    if let Some(e) = &args.ensemble {
        let range = parse_range("--ensemble", e)?;
        let shown = echo(&range.to_string()).into_owned();
        let names = Names::default().with(Ref::Ensemble, shown.clone());
        // the count bounded before anything is estimated or made
        let n = check_count(range.count, Ref::Ensemble).map_err(|e| names.error(e))?;
        let steps = req.steps();
        limits::check_steps(
            global,
            &format!("--ensemble `{shown}`"),
            n as f64 * steps as f64,
            &format!("{n} members × {steps} steps"),
        )?;
        limits::check_output(
            global,
            &format!("--ensemble `{shown}`"),
            limits::ensemble_bytes(n),
            &format!("{n} members, summaries in memory and files"),
        )?;
        return run_ensemble(model, global, args, &req, &range, &names, out);
    }
    let steps = req.steps();
    limits::check_steps(global, "simulate", steps as f64, "--t-end / --dt")?;
    let (rows, cols) = (
        req.rows(),
        1 + req
            .outputs
            .as_ref()
            .map_or_else(|| model.default_columns().len(), Vec::len),
    );
    limits::check_output(
        global,
        "simulate: time_history.csv",
        rows as f64 * cols as f64 * limits::CSV_BYTES_PER_VALUE,
        &format!(
            "{rows} rows × {cols} columns; fewer with a larger --every or fewer --output columns"
        ),
    )?;
    let study = open(model, global)?;
    let names = Names::default();
    let mut dir = OutputDir::create(&out_dir(&args.out, "simulate"))?;
    let stamp = stamp(&*study).with_grid(grid(&req));
    let csv_path = dir.path_for("time_history.csv")?;
    let file = std::fs::File::create(&csv_path)
        .map_err(|e| CliError::io("cannot create", &csv_path, &e))?;
    let mut sink = CsvSink::new(
        std::io::BufWriter::with_capacity(1 << 16, file),
        csv_path.display().to_string(),
    );
    sink.echo_warnings = true;
    let bar = Bar::new(global.quiet);
    let sim = study.simulate(&req, &mut sink, &bar);
    bar.finish();
    let sim = sim.map_err(|e| names.error(e))?;
    drop(sink);
    let f_csv = spectrum_csv_limit(&sim);
    dir.write_csv("spectrum.csv", &spectrum_csv(&sim, f_csv))?;
    let summary = summary_json(&sim, &names)?;
    dir.write_json("simulate.json", &stamp, &summary)?;
    if let Some(h) = history_plot(model.model(), &sim, req.dt) {
        plot_both(&mut dir, "time_history", &h, time_history)?;
    }
    if let Some(s) = spectrum_plot(model.model(), &sim, f_csv) {
        plot_both(&mut dir, "spectrum", &s, spectrum)?;
    }
    if args.json {
        write_out(out, &json_text(&stamp.document(&summary)?))?;
    }
    let text = summary_text(model.model(), &sim, req.dt, study.has_contacts());
    let stopped = sim.summary.stopped.clone();
    let path = finish(global, args.json, out, dir, &text)?;
    match stopped {
        Some(m) => Err(CliError::analysis(format!(
            "{m} (partial results written to {}/)",
            path.display()
        ))),
        None => Ok(path),
    }
}

/// `squeal simulate --ensemble NAME=START:STOP:COUNT`.
fn run_ensemble(
    model: &dyn AnyStudy,
    global: &GlobalArgs,
    args: &SimulateArgs,
    req: &SimRequest,
    range: &Linspace,
    names: &Names,
    out: &mut dyn Write,
) -> Result<PathBuf, CliError> {
    let sets = sets(global)?;
    let study = open_with(model, global, &sets)?;
    let axis = range.axis(Ref::Ensemble).map_err(|e| names.error(e))?;
    // the axis is checked here, before its members are (the ensemble checks it again)
    study
        .check_axis(&axis, Ref::Ensemble)
        .map_err(|e| names.error(e))?;
    study
        .check_against(&[(Ref::Ensemble, &axis)], &sets)
        .map_err(|e| names.error(e))?;
    // A value outside a parameter's valid range is an input error before anything runs, not
    // a member that "failed".
    for &v in &axis.values {
        study.with(&[(range.name.clone(), v)]).map_err(|e| {
            CliError::input(format!(
                "{}: member {} = {}: {}",
                names.name(Ref::Ensemble),
                echo(&range.name),
                number(v),
                names.error(e)
            ))
        })?;
    }
    let mut dir = OutputDir::create(&out_dir(&args.out, "simulate"))?;
    let mut grid = grid(req);
    grid["ensemble"] = json!(range);
    let stamp = stamp(&*study).with_grid(grid);
    let bar = Bar::new(global.quiet);
    let ens = study.ensemble(req, &axis, &bar);
    bar.finish();
    let ens = ens.map_err(|e| names.error(e))?;
    dir.write_csv("ensemble.csv", &ensemble_csv(&ens))?;
    let unit = model.unit_of(&range.name);
    let body = ensemble_json(&ens, &unit);
    dir.write_json("ensemble.json", &stamp, &body)?;
    let (sig_name, sig_unit) = model.signal()?;
    let data = ensemble_plot(model.model(), &ens, &unit, &Axis::new(sig_name, sig_unit));
    plot_both(&mut dir, "ensemble", &data, ensemble)?;
    if args.json {
        write_out(out, &json_text(&stamp.document(&body)?))?;
    }
    let (failed, with_lc) = ensemble_counts(&ens);
    let text = format!(
        "{}: ensemble of {} runs over {range}: {with_lc} with a limit cycle, {failed} failed or stopped",
        model.model(),
        range.count
    );
    let first_error = ens.members.iter().find_map(|m| m.error.clone());
    let path = finish(global, args.json, out, dir, &text)?;
    match first_error {
        // every member failed or stopped: nothing of the ensemble is a result
        Some(e) if failed == ens.members.len() => Err(CliError::analysis(format!(
            "every member of the ensemble over {range} failed or stopped; the first: {e} \
             (summaries written to {}/)",
            path.display()
        ))),
        _ => Ok(path),
    }
}
