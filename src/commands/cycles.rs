//! `squeal cycles`: the limit-cycle branch of the nonlinear equations along one parameter, from
//! a Hopf point of the operating points (found by their continuation) or from a time history's
//! limit cycle.

use std::io::Write;
use std::path::PathBuf;

use serde_json::json;
use squeal_analysis::cycles::request::{DEFAULT_HOPF_AMPLITUDE, DEFAULT_SIMULATION_AMPLITUDE};
use squeal_analysis::cycles::{CycleRequest, CycleStart};
use squeal_analysis::ser::number_text;
use squeal_analysis::{AnyStudy, ContinuationOptions, HopfPoint, SimRequest, Start};

use crate::cli::{CyclesArgs, GlobalArgs, DEFAULT_DT};
use crate::commands::{finish, json_summary, open, out_dir, plot_both, stamp};
use crate::error::CliError;
use crate::limits;
use crate::output_dir::OutputDir;
use crate::plot::cycle_diagram::cycle_diagram;
use crate::progress::Bar;
use crate::render::cycles::{cycles_csv, cycles_json, diagram, summary_text};
use crate::spec::{parse_interval, IntervalSpec};

/// Bytes of the output per branch point (a cycles.json point with its named state and
/// multipliers, its CSV row), for the --max-output-mb estimate: a fixed part and a part per
/// state component (measured: 5.6 KB per point for the 17 states of single_wheel).
fn bytes_per_point(n_state: usize) -> f64 {
    1024.0 + 300.0 * n_state as f64
}

/// `--param`, else the range of the sweep `model` declares.
fn interval(model: &dyn AnyStudy, args: &CyclesArgs) -> Result<IntervalSpec, CliError> {
    match (&args.param, model.analysis_info().sweep) {
        (Some(text), _) => Ok(parse_interval("--param", text)?),
        (None, Some(d)) => Ok(IntervalSpec::from_default(&d)),
        (None, None) => Err(CliError::usage(format!(
            "--param: model `{}` declares no default sweep; give --param NAME=START:STOP",
            model.model()
        ))),
    }
}

/// `squeal cycles`. Returns the output directory.
pub fn run(
    model: &dyn AnyStudy,
    global: &GlobalArgs,
    args: &CyclesArgs,
    out: &mut dyn Write,
) -> Result<PathBuf, CliError> {
    let range = interval(model, args)?;
    let mut req = CycleRequest::new(&range.name, range.start, range.stop);
    req.segments = args.segments;
    req.min_steps_per_period = args.steps_per_period;
    req.max_steps_per_period = args.max_steps_per_period;
    req.max_points = args.max_points;
    model.check_cycles(&req)?;
    let simulation = args.start == "simulation";
    if !simulation && args.at.is_some() {
        return Err(CliError::usage(
            "--at is the parameter value of --start simulation's time history; --start hopf \
             starts at a Hopf point",
        ));
    }
    let amplitude = args.amplitude.unwrap_or(if simulation {
        DEFAULT_SIMULATION_AMPLITUDE
    } else {
        DEFAULT_HOPF_AMPLITUDE
    });
    if !(amplitude.is_finite() && amplitude > 0.0) {
        return Err(CliError::usage(format!(
            "--amplitude `{amplitude}`: expected an amplitude > 0 (in or rad)"
        )));
    }
    limits::check_output(
        global,
        &format!("cycles over --param `{range}`"),
        req.max_points as f64 * bytes_per_point(model.n_state()),
        &format!("at most {} branch points", req.max_points),
    )?;
    let study = open(model, global)?;
    let mut dir = OutputDir::create(&out_dir(&args.out, "cycles"))?;
    let bar = Bar::new(global.quiet);
    let result = (|| -> Result<_, CliError> {
        let (start, hopf) = if simulation {
            let at = args.at.ok_or_else(|| {
                CliError::usage(
                    "--start simulation needs --at VALUE: the parameter value at which a time \
                     history reaches the limit cycle the branch starts from",
                )
            })?;
            let here = study.with(&[(range.name.clone(), at)])?;
            let mut sim = SimRequest::new(args.t_end, args.dt.unwrap_or(DEFAULT_DT));
            sim.start = Start::ModeAmplitude(amplitude);
            if args.dt.is_none() {
                if let Some((dt, _)) = here.stable_rk4_step(&sim.start, sim.dt) {
                    sim.dt = dt;
                }
            }
            sim.check()?;
            limits::check_steps(
                global,
                &format!("the time history at {}={}", range.name, number_text(at)),
                sim.t_end / sim.dt,
                "--t-end / --dt",
            )?;
            let o = here.orbit_from_simulation(at, &sim, &bar)?;
            (CycleStart::Orbit(o), None)
        } else {
            let branch =
                study.continuation(&range.to_range(), &ContinuationOptions::default(), &bar)?;
            let hopfs: Vec<HopfPoint> = branch.hopf_points().cloned().collect();
            if hopfs.is_empty() {
                return Err(CliError::analysis(format!(
                    "{}: the operating points over --param `{range}` have no Hopf point (their \
                     branch: {}), so no cycle is born in the range; --start simulation --at \
                     VALUE starts from a time history's limit cycle",
                    model.model(),
                    branch.end.message
                )));
            }
            let k = args.hopf;
            if k == 0 || k > hopfs.len() {
                let at: Vec<String> = hopfs.iter().map(|h| number_text(h.value())).collect();
                return Err(CliError::usage(format!(
                    "--hopf `{k}`: the range has {} Hopf point(s), at {} = {}",
                    hopfs.len(),
                    range.name,
                    at.join(", ")
                )));
            }
            let h = hopfs[k - 1].clone();
            (
                CycleStart::Hopf {
                    point: h.clone(),
                    amplitude,
                },
                Some(h),
            )
        };
        let branch = study.cycles(&start, &req, &bar)?;
        Ok((branch, hopf))
    })();
    bar.finish();
    let (branch, hopf) = result?;
    let unit = model.unit_of(&range.name);
    let grid = json!({
        "param": range.to_json(),
        "start": args.start,
        "hopf": (!simulation).then_some(args.hopf),
        "at": args.at,
        "amplitude": amplitude,
        "t_end": simulation.then_some(args.t_end),
        "segments": req.segments,
        "steps_per_period": req.min_steps_per_period,
        "max_steps_per_period": req.max_steps_per_period,
        "max_points": req.max_points,
    });
    let stamp = stamp(&*study).with_grid(grid);
    dir.write_csv("cycles.csv", &cycles_csv(&branch))?;
    dir.write_json(
        "cycles.json",
        &stamp,
        &cycles_json(&branch, &unit, hopf.as_ref())?,
    )?;
    plot_both(
        &mut dir,
        "cycles",
        &diagram(model.model(), &branch, &unit),
        cycle_diagram,
    )?;
    let (n, stable, unstable) = branch.counts();
    json_summary(
        args.json,
        out,
        &stamp,
        &dir,
        json!({ "n_points": n, "n_stable": stable, "n_unstable": unstable,
                "special_points": branch.special_points.iter()
                    .map(|s| json!({ "kind": s.kind.name(), "value": s.point.value,
                                     "amplitude": s.point.amplitude }))
                    .collect::<Vec<_>>(),
                "stop": branch.stop }),
    )?;
    let summary = summary_text(model.model(), &branch, hopf.as_ref());
    finish(global, args.json, out, dir, &summary)
}
