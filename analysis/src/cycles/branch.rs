//! Continuation of a limit-cycle branch in one parameter: pseudo-arclength with step control,
//! bounded steps and points; stability and bifurcations of the cycles along it, located by
//! bisection in arclength; the operating-point branch beside it.

use squeal_runtime::eigen::EigenWorkspace;
use squeal_runtime::jacobian::Workspace;
use squeal_runtime::{Model, Regime};

use crate::axis::Axis;
use crate::cycles::floquet::{multipliers, Floquet, Signature};
use crate::cycles::orbit::{measure, segment_starts, signal_value, OrbitMeasure};
use crate::cycles::request::CycleRequest;
use crate::cycles::result::{CycleBranch, CyclePoint, EquilibriumPoint, SpecialKind, SpecialPoint};
use crate::cycles::shooting::{
    condition, tangent, Closing, Layout, NewtonSettings, Phase, Scales, Shooting, Solution,
};
use crate::cycles::start::{hopf_orbit_shape, CycleStart};
use crate::error::{Error, Ref, Result};
use crate::msg;
use crate::operating_point::Engine;
use crate::params::{set_param, validate};
use crate::progress::{advance, Progress};
use crate::ser::number_text;
use crate::simulate::columns::{signal, Col};
use crate::simulate::RK4_STIFF_LIMIT;
use crate::stability::{pairs_once, verdict};
use crate::state_names::{named_state, state_units};

/// Arclength of the first step (scaled, [`Scales`]).
pub const DS_START: f64 = 0.05;
/// Largest arclength step.
pub const DS_MAX: f64 = 0.3;
/// Smallest arclength step before the continuation gives up.
pub const DS_MIN: f64 = 1e-5;
/// A step moves the parameter by at most the range's width over this.
pub const MIN_STEPS_PER_RANGE: f64 = 20.0;
/// The branch ends when the period exceeds this multiple of the first point's (an orbit
/// approaching a homoclinic connection slows down without bound).
pub const MAX_PERIOD_GROWTH: f64 = 50.0;
/// Bisection steps to locate a bifurcation between two branch points.
pub const MAX_BISECTIONS: usize = 16;
/// Bisection stops when the arclength interval is below this fraction of the step.
pub const BISECTION_TOL: f64 = 1e-4;
/// Largest `h ρ` of the shooting's RK4 steps, ρ the stiffness along the orbit
/// ([`OrbitMeasure::stiffness`]). RK4 is stable up to 2.785 and `simulate` takes
/// `STABLE_STEP_SAFETY · RK4_STIFF_LIMIT` = 2; the multipliers of a stick–slip cycle need the
/// transitions of the regularized terms resolved as well: on single_wheel with its default
/// Coulomb friction the branch shows spurious folds and stability changes at `h ρ` ≈ 2 and the
/// same single fold at `h ρ` ≤ 1.1 as at 0.3 (docs/analyses-cycles.md, "Stiffness").
pub const CYCLE_STEP_STIFFNESS: f64 = 1.0;
/// Operating points computed beside the branch (evenly over the range).
pub const OPERATING_POINTS: usize = 41;

/// A converged branch point with everything needed to step from it.
#[derive(Clone)]
struct Node {
    z: Vec<f64>,
    tangent: Vec<f64>,
    scales: Scales,
    floquet: Floquet,
    signature: Signature,
    /// RK4 steps per segment for a step from it (its stiffness's), or why there are none.
    next_steps: std::result::Result<u64, String>,
}

/// RK4 steps per segment: the request's fewest per period, or more where the stiffness asks
/// for them (`h ρ ≤ CYCLE_STEP_STIFFNESS`), a multiple of `m`; refused above
/// the request's most. `current` (the steps of the point stepped from) is kept while the need
/// lies between half of it and it: the discrete map changes with the step, and a branch of one
/// map is smoother than a branch whose map changes at every point.
fn steps_per_segment(
    period: f64,
    stiffness: f64,
    req: &CycleRequest,
    m: usize,
    current: Option<u64>,
    at: &str,
) -> Result<u64> {
    let stable = (period * stiffness / CYCLE_STEP_STIFFNESS).ceil();
    let want = if stable.is_finite() {
        stable.max(req.min_steps_per_period as f64)
    } else {
        f64::INFINITY
    };
    if want > req.max_steps_per_period as f64 {
        return Err(Error::analysis(msg![
            format!(
                "{at}: the cycle needs {want:.3e} RK4 steps per period (stiffness {stiffness:.4e} \
                 1/s along the orbit, period {period:.4e} s, h·ρ at most \
                 {CYCLE_STEP_STIFFNESS}; RK4 is stable up to {RK4_STIFF_LIMIT}), more than "
            ),
            Ref::MaxStepsPerPeriod,
            format!(
                " = {}: raise it, or widen the regularization of the stiff terms",
                req.max_steps_per_period
            )
        ]));
    }
    let m = m as u64;
    let need = (want as u64).div_ceil(m).max(1);
    Ok(match current {
        Some(c) if need <= c && 2 * need >= c => c,
        _ => need,
    })
}

/// Stiffness at a state: the larger of the spectral radius of the Jacobian of the regularized
/// equations and its largest diagonal entry in magnitude.
fn stiffness_at<M: Model>(ws: &mut Workspace<M>, x: &[f64]) -> Result<f64> {
    let n = M::N_STATE;
    let mut a = vec![0.0; n * n];
    ws.jacobian(Regime::Nonlinear, x, &mut a)
        .map_err(|e| Error::analysis(e.to_string()))?;
    let diag = (0..n).map(|i| a[i * n + i].abs()).fold(0.0f64, f64::max);
    let rho = EigenWorkspace::new(n)
        .eigenvalues(&a, n)
        .map(|v| v.iter().map(|z| z.norm()).fold(0.0f64, f64::max))
        .unwrap_or(0.0);
    Ok(diag.max(rho))
}

/// The state scales of a measured orbit.
fn scales_of<M: Model>(o: &OrbitMeasure, period: f64, width: f64) -> Scales {
    let ranges: Vec<f64> = o.max.iter().zip(&o.min).map(|(a, b)| a - b).collect();
    Scales::from_ranges(&ranges, &o.mean, &state_units::<M>(), period, width)
}

/// The largest displacement half range of an orbit (second-order DOFs; every state of a model
/// without them), in or rad: the measure of [`CycleStart::Hopf`]'s amplitude.
fn orbit_size<M: Model>(o: &OrbitMeasure) -> f64 {
    let k = if M::N2 > 0 { M::N2 } else { M::N_STATE };
    (0..k).map(|i| o.half_range(i)).fold(0.0, f64::max)
}

/// The limit-cycle branch of model `M` with parameters `base` from `start` over `req`'s range
/// (module docs of [`crate::cycles`]).
pub fn branch<M: Model>(
    base: &M::Params,
    start: &CycleStart,
    req: &CycleRequest,
    progress: &dyn Progress,
) -> Result<CycleBranch> {
    req.check_for::<M::Params>()?;
    if M::N_STATE < 2 {
        return Err(Error::request(format!(
            "{}: a periodic orbit needs at least two state components",
            M::NAME
        )));
    }
    let (lo, hi) = req.range();
    let width = hi - lo;
    let v0 = start.value();
    if !(v0 >= lo - 1e-12 * width && v0 <= hi + 1e-12 * width) {
        return Err(Error::request(msg![
            Ref::Param,
            format!(
                " `{}={}:{}`: the start at {} = {} lies outside the range",
                req.param,
                number_text(req.start),
                number_text(req.stop),
                req.param,
                number_text(v0)
            )
        ]));
    }
    let (sig, sig_name, sig_unit) = signal::<M>()?;
    // a Hopf point carries the values of the parameters it was solved in: the continued one
    // first (it must be the branch's), then those of a boundary curve's point
    let mut base = base.clone();
    if let CycleStart::Hopf { point, .. } = start {
        match point.params.first() {
            Some((name, _)) if *name == req.param => {}
            other => {
                return Err(Error::request(msg![
                    Ref::Param,
                    format!(
                        " `{}`: the Hopf point was located in `{}`, not in the branch's \
                         parameter",
                        req.param,
                        other.map_or("nothing", |o| o.0.as_str())
                    )
                ]))
            }
        }
        for (name, v) in &point.params[1..] {
            set_param(
                &mut base,
                name,
                *v,
                msg![format!("the Hopf point's `{name}`")],
            )?;
        }
    }
    let base = &base;
    let mut p0 = base.clone();
    set_param(&mut p0, &req.param, v0, msg![Ref::Param])?;
    validate(&p0)?;
    let m = req.segments;
    let n = M::N_STATE;
    let layout = Layout { n, m };
    let at = |v: f64| format!("{}: {} = {}", M::NAME, req.param, number_text(v));
    progress.begin("cycles", req.max_points as u64);

    let mut sh = Shooting::<M>::new(&p0, &req.param, v0, m, 1)?;
    let newton = NewtonSettings::default();
    let mut notes = Vec::new();
    let mut special = Vec::new();

    // the first point's guess, phase reference, closing equation and prior tangent
    let (z0, phase, predicted, prior, hopf_size, hopf_point) = match start {
        CycleStart::Hopf { point, amplitude } => {
            let (vr, vi) = hopf_orbit_shape::<M>(&p0, point, &req.param, *amplitude)?;
            let period = 2.0 * std::f64::consts::PI / point.omega;
            let ranges: Vec<f64> = vr.iter().zip(&vi).map(|(a, b)| 2.0 * a.hypot(*b)).collect();
            let sc = Scales::from_ranges(&ranges, &point.state, &state_units::<M>(), period, width);
            let rho = stiffness_at(&mut sh.ws, &point.state)?;
            sh.steps = steps_per_segment(period, rho, req, m, None, &at(v0))?;
            let mut z = Vec::with_capacity(layout.unknowns());
            let mut base_z = Vec::with_capacity(layout.unknowns());
            for i in 0..m {
                let th = 2.0 * std::f64::consts::PI * i as f64 / m as f64;
                z.extend((0..n).map(|k| point.state[k] + vr[k] * th.cos() - vi[k] * th.sin()));
                base_z.extend_from_slice(&point.state);
            }
            z.extend([period, v0]);
            base_z.extend([period, v0]);
            let mut t: Vec<f64> = z.iter().zip(&base_z).map(|(a, b)| a - b).collect();
            let norm = sc.norm(&layout, &t);
            for x in &mut t {
                *x /= norm;
            }
            let x0 = layout.segment(&z, 0).to_vec();
            let g = sh.rhs(&x0);
            let hopf = CyclePoint::at_hopf::<M>(v0, period, point, &sh.ws, sig);
            (
                z.clone(),
                (Phase { x: x0, g }, sc),
                Some(z),
                t,
                Some(*amplitude),
                Some(hopf),
            )
        }
        CycleStart::Orbit(o) => {
            if o.state.len() != n || !(o.period.is_finite() && o.period > 0.0) {
                return Err(Error::request(format!(
                    "{}: the orbit start needs a state of {n} components and a period > 0",
                    M::NAME
                )));
            }
            // steps from the stiffness along the start orbit, measured at the fewest steps
            let trial = req.min_steps_per_period.div_ceil(m as u64) * m as u64;
            let o1 = measure(&mut sh.ws, &o.state, o.period / trial as f64, trial, sig)?;
            sh.steps = steps_per_segment(o.period, o1.stiffness, req, m, None, &at(v0))?;
            let h = sh.step(o.period);
            let mut z = segment_starts(&mut sh.ws, &o.state, h, m, sh.steps)?;
            z.extend([o.period, v0]);
            let sc = scales_of::<M>(&o1, o.period, width);
            let g = sh.rhs(&o.state);
            let mut t = vec![0.0; layout.unknowns()];
            t[layout.param()] = (req.stop - req.start).signum() * sc.param;
            (
                z,
                (
                    Phase {
                        x: o.state.clone(),
                        g,
                    },
                    sc,
                ),
                None,
                t,
                None,
                None,
            )
        }
    };
    let (phase, sc0) = phase;
    let closing = match &predicted {
        Some(zp) => Closing::Arclength {
            tangent: &prior,
            predicted: zp,
        },
        None => Closing::Parameter(v0),
    };
    let sol = sh
        .correct(z0, &phase, closing, &sc0, &newton)
        .map_err(|why| {
            Error::analysis(format!(
                "{}: no periodic orbit at the {} start: {why}",
                at(v0),
                start.kind()
            ))
        })?;
    if let Some(h) = hopf_point {
        special.push(SpecialPoint {
            kind: SpecialKind::Hopf,
            point: h,
            after: 0,
            located: "the start".into(),
        });
    }
    let rec = Recorder {
        sig,
        width,
        layout,
        newton,
        req: req.clone(),
    };
    let (node, (first, orbit)) = rec.accept(&mut sh, sol, &prior, &sc0)?;
    advance(progress, 1)?;
    let size = orbit_size::<M>(&orbit);
    let end = Ending {
        hopf_size,
        first_size: size,
        first_period: node.z[layout.period()],
    };
    let budget = req.max_points - 1;
    let (points, special, stop) = if hopf_size.is_some() {
        // away from the operating point only
        let leg = rec.follow(&mut sh, node, &end, budget, progress)?;
        let mut points = vec![first];
        points.extend(leg.points);
        special.extend(
            leg.special
                .into_iter()
                .map(|(j, s)| SpecialPoint { after: j, ..s }),
        );
        (points, special, leg.stop)
    } else {
        // from the orbit both ways: toward `stop` (the prior tangent's way), then back
        let mut back = node.clone();
        for t in &mut back.tangent {
            *t = -*t;
        }
        let ahead = rec.follow(&mut sh, node, &end, budget.div_ceil(2), progress)?;
        let behind = rec.follow(&mut sh, back, &end, budget - ahead.points.len(), progress)?;
        let nb = behind.points.len();
        let mut points: Vec<CyclePoint> = behind.points.into_iter().rev().collect();
        points.push(first);
        points.extend(ahead.points);
        special.extend(
            behind
                .special
                .into_iter()
                .map(|(j, s)| SpecialPoint {
                    after: nb.saturating_sub(j + 1),
                    ..s
                })
                .rev(),
        );
        special.extend(
            ahead
                .special
                .into_iter()
                .map(|(j, s)| SpecialPoint { after: nb + j, ..s }),
        );
        let stop = format!(
            "toward {} = {}: {}; toward {} = {}: {}",
            req.param,
            number_text(req.stop),
            ahead.stop,
            req.param,
            number_text(req.start),
            behind.stop
        );
        (points, special, stop)
    };
    if points
        .iter()
        .any(|p| p.steps_per_period > req.min_steps_per_period)
    {
        let most = points.iter().map(|p| p.steps_per_period).max().unwrap_or(0);
        let rho = points.iter().map(|p| p.stiffness).fold(0.0f64, f64::max);
        notes.push(format!(
            "stiff orbits: up to {most} RK4 steps per period (stiffness up to {rho:.3e} 1/s) \
             where {} suffice for accuracy",
            req.min_steps_per_period
        ));
    }
    let operating_points = operating_branch::<M>(base, &req.param, lo, hi, sig, &mut notes)?;
    Ok(CycleBranch {
        param: req.param.clone(),
        range: (lo, hi),
        signal: sig_name,
        signal_unit: sig_unit,
        start: start.kind().to_string(),
        start_value: v0,
        segments: m,
        points,
        special_points: special,
        operating_points,
        stop,
        notes,
    })
}

/// When a leg of the branch ends besides the range and the point budget.
struct Ending {
    /// The Hopf start's amplitude: the branch ends on an operating point when its orbit shrinks
    /// below half of it.
    hopf_size: Option<f64>,
    /// The first point's orbit size (an orbit start ends on an operating point below 1e-3 of
    /// the largest size seen).
    first_size: f64,
    first_period: f64,
}

/// One direction of the continuation: its points (the start excluded), its special points
/// (with the index `j` of the leg point they precede), why it ended.
struct Leg {
    points: Vec<CyclePoint>,
    special: Vec<(usize, SpecialPoint)>,
    stop: String,
}

/// What every branch point needs besides the shooting: the signal, the range, the layout.
struct Recorder {
    sig: Col,
    width: f64,
    layout: Layout,
    newton: NewtonSettings,
    req: CycleRequest,
}

impl Recorder {
    /// Continue from `node` along its tangent for at most `budget` points (module docs of
    /// [`crate::cycles`]).
    fn follow<M: Model>(
        &self,
        sh: &mut Shooting<M>,
        mut node: Node,
        end: &Ending,
        budget: usize,
        progress: &dyn Progress,
    ) -> Result<Leg> {
        let l = self.layout;
        let req = &self.req;
        let (lo, hi) = req.range();
        let width = self.width;
        let mut points: Vec<CyclePoint> = Vec::new();
        let mut special = Vec::new();
        let mut largest = end.first_size;
        let mut ds = DS_START;
        let stop;
        loop {
            if points.len() >= budget {
                stop = format!("reached the most points ({})", req.max_points);
                break;
            }
            // bounded step: at most width / MIN_STEPS_PER_RANGE in the parameter
            let tp = node.tangent[l.param()].abs();
            let cap = if tp > 0.0 {
                width / MIN_STEPS_PER_RANGE / tp
            } else {
                DS_MAX
            };
            ds = ds.min(DS_MAX).min(cap);
            let sol = match self.step(sh, &node, ds) {
                Ok(s) => s,
                Err(why) => {
                    ds *= 0.5;
                    if ds < DS_MIN {
                        stop = format!(
                            "the corrector failed down to the smallest step {DS_MIN:e} at {} = \
                             {}: {why}",
                            req.param,
                            number_text(node.z[l.param()])
                        );
                        break;
                    }
                    continue;
                }
            };
            let value = sol.z[l.param()];
            let leaving = value < lo || value > hi;
            let (sol, used) = if leaving {
                // put the last point on the bound it leaves by
                let bound = if value > hi { hi } else { lo };
                let pa = node.z[l.param()];
                let th = ((bound - pa) / (value - pa)).clamp(0.0, 1.0);
                let guess: Vec<f64> = node
                    .z
                    .iter()
                    .zip(&sol.z)
                    .map(|(a, b)| a + th * (b - a))
                    .collect();
                sh.steps = node.next_steps.clone().map_err(Error::analysis)?;
                let phase = self.phase(sh, &node)?;
                if th * ds <= 1e-9 {
                    stop = format!(
                        "at the end of the range, {} = {}",
                        req.param,
                        number_text(bound)
                    );
                    break;
                }
                match sh.correct(
                    guess,
                    &phase,
                    Closing::Parameter(bound),
                    &node.scales,
                    &self.newton,
                ) {
                    Ok(s) => (s, th * ds),
                    Err(why) => {
                        stop = format!(
                            "left the range at {} = {}, and the cycle on the bound was not \
                             found: {why}",
                            req.param,
                            number_text(value)
                        );
                        break;
                    }
                }
            } else {
                (sol, ds)
            };
            let iterations = sol.iterations;
            let (next, (point, orbit)) = self.accept(sh, sol, &node.tangent, &node.scales)?;
            for (kind, at, located) in self.bifurcations(sh, &node, (&next, &point), used) {
                special.push((
                    points.len(),
                    SpecialPoint {
                        kind,
                        point: at,
                        after: 0,
                        located,
                    },
                ));
            }
            let size = orbit_size::<M>(&orbit);
            largest = largest.max(size);
            let period = next.z[l.period()];
            points.push(point);
            advance(progress, 1)?;
            if leaving {
                stop = format!(
                    "reached the end of the range at {} = {}",
                    req.param,
                    number_text(next.z[l.param()])
                );
                break;
            }
            let collapsed = match end.hopf_size {
                Some(a) => points.len() > 1 && size < 0.5 * a,
                None => size < 1e-3 * largest,
            };
            if collapsed {
                let last = points.last().expect("a point").clone();
                stop = format!(
                    "the cycle shrinks onto an operating point (a Hopf point) near {} = {}",
                    req.param,
                    number_text(last.value)
                );
                special.push((
                    points.len(),
                    SpecialPoint {
                        kind: SpecialKind::Hopf,
                        point: last,
                        after: 0,
                        located: "the orbit's size fell below the end criterion: the last point"
                            .into(),
                    },
                ));
                break;
            }
            if period > MAX_PERIOD_GROWTH * end.first_period {
                stop = format!(
                    "the period grew to {} s, {MAX_PERIOD_GROWTH} times the first point's (an \
                     orbit approaching a homoclinic connection?)",
                    number_text(period)
                );
                break;
            }
            node = next;
            ds = if iterations <= 3 {
                ds * 1.5
            } else if iterations >= 7 {
                ds * 0.6
            } else {
                ds
            };
        }
        Ok(Leg {
            points,
            special,
            stop,
        })
    }

    /// The phase reference of a step from `node`: its first segment start and the flow there.
    fn phase<M: Model>(&self, sh: &mut Shooting<M>, node: &Node) -> Result<Phase> {
        sh.set_value(node.z[self.layout.param()])?;
        let x = self.layout.segment(&node.z, 0).to_vec();
        let g = sh.rhs(&x);
        Ok(Phase { x, g })
    }

    /// The corrector at arclength `ds` from `node` along its tangent, with the steps its
    /// stiffness asks for. `Err` says why it failed.
    fn step<M: Model>(
        &self,
        sh: &mut Shooting<M>,
        node: &Node,
        ds: f64,
    ) -> std::result::Result<Solution, String> {
        let predicted: Vec<f64> = node
            .z
            .iter()
            .zip(&node.tangent)
            .map(|(z, t)| z + ds * t)
            .collect();
        let phase = self.phase(sh, node).map_err(|e| e.to_string())?;
        sh.steps = node.next_steps.clone()?;
        sh.correct(
            predicted.clone(),
            &phase,
            Closing::Arclength {
                tangent: &node.tangent,
                predicted: &predicted,
            },
            &node.scales,
            &self.newton,
        )
    }

    /// A converged solution as a branch node and a reported point: its orbit measured, its
    /// Floquet multipliers, its tangent (oriented along `prior`), the steps for the next one.
    fn accept<M: Model>(
        &self,
        sh: &mut Shooting<M>,
        sol: Solution,
        prior: &[f64],
        sc: &Scales,
    ) -> Result<(Node, (CyclePoint, OrbitMeasure))> {
        let l = self.layout;
        let value = sol.z[l.param()];
        let period = sol.z[l.period()];
        sh.set_value(value)?;
        let x0 = l.segment(&sol.z, 0).to_vec();
        let total = sh.steps * l.m as u64;
        let h = sh.step(period);
        let orbit = measure(&mut sh.ws, &x0, h, total, self.sig)?;
        let scales = scales_of::<M>(&orbit, period, self.width);
        let g = sh.rhs(&x0);
        let blocks: Vec<&[f64]> = sol.blocks.iter().map(Vec::as_slice).collect();
        let floquet = multipliers(&blocks, &g, &scales.state, l.n)?;
        let mut t = tangent(&l, &sol, prior, sc)?;
        let norm = scales.norm(&l, &t);
        for x in &mut t {
            *x /= norm;
        }
        let defect = (0..l.n)
            .map(|i| (orbit.end[i] - x0[i]).abs() / scales.state[i])
            .fold(0.0f64, f64::max);
        let point = CyclePoint {
            value,
            period,
            freq_hz: 1.0 / period,
            amplitude: orbit.amplitude(),
            signal_max: orbit.signal_max,
            signal_min: orbit.signal_min,
            signal_mean: orbit.signal_mean,
            max_multiplier: floquet.max_abs(),
            stable: floquet.stable(),
            trivial_multiplier: floquet.trivial,
            multipliers: floquet.multipliers.clone(),
            steps_per_period: total,
            stiffness: orbit.stiffness,
            newton_iterations: sol.iterations,
            condition: condition(&sol.jac, l.unknowns()),
            defect,
            rim_separation: orbit.rim_separation,
            full_separation: orbit.full_separation,
            state: named_state::<M>(&x0),
        };
        let at = format!("{}: {} = {}", M::NAME, self.req.param, number_text(value));
        let next_steps =
            steps_per_segment(period, orbit.stiffness, &self.req, l.m, Some(sh.steps), &at)
                .map_err(|e| e.to_string());
        let node = Node {
            z: sol.z,
            tangent: t,
            signature: floquet.signature(),
            floquet: floquet.clone(),
            scales,
            next_steps,
        };
        Ok((node, (point, orbit)))
    }

    /// The tangent and the multiplier counts of a solution near `a` (in `a`'s scales): what
    /// the bisection of [`Self::bifurcations`] needs, without measuring the orbit.
    fn probe<M: Model>(&self, sh: &mut Shooting<M>, sol: &Solution, a: &Node) -> Result<Node> {
        let l = self.layout;
        sh.set_value(sol.z[l.param()])?;
        let x0 = l.segment(&sol.z, 0).to_vec();
        let g = sh.rhs(&x0);
        let blocks: Vec<&[f64]> = sol.blocks.iter().map(Vec::as_slice).collect();
        let floquet = multipliers(&blocks, &g, &a.scales.state, l.n)?;
        Ok(Node {
            z: sol.z.clone(),
            tangent: tangent(&l, sol, &a.tangent, &a.scales)?,
            scales: a.scales.clone(),
            signature: floquet.signature(),
            floquet,
            next_steps: a.next_steps.clone(),
        })
    }

    /// The bifurcations between neighbouring nodes `a` and `b` (`b` at arclength `ds` from
    /// `a`, reported as `b_point`), each located by bisection in arclength on the test that
    /// detected it: the sign of the tangent's parameter component (fold) or the parity of a
    /// multiplier count ([`Signature`]).
    fn bifurcations<M: Model>(
        &self,
        sh: &mut Shooting<M>,
        a: &Node,
        b: (&Node, &CyclePoint),
        ds: f64,
    ) -> Vec<(SpecialKind, CyclePoint, String)> {
        let pc = self.layout.param();
        let (b, b_point) = b;
        let fold = (a.tangent[pc] > 0.0) != (b.tangent[pc] > 0.0);
        let (sa, sb) = (a.signature, b.signature);
        let mut kinds = Vec::new();
        if fold {
            kinds.push(SpecialKind::Fold);
        }
        if sa.real_below_minus_one % 2 != sb.real_below_minus_one % 2 {
            kinds.push(SpecialKind::PeriodDoubling);
        }
        if !fold && sa.real_above_one % 2 != sb.real_above_one % 2 {
            kinds.push(SpecialKind::BranchPoint);
        }
        if sa.complex_outside != sb.complex_outside {
            kinds.push(SpecialKind::NeimarkSacker);
        }
        let mut out = Vec::new();
        for kind in kinds {
            let v0 = test_value(kind, a, pc);
            let side = |n: &Node| (test_value(kind, n, pc) > 0.0) != (v0 > 0.0);
            let (mut s0, mut s1) = (0.0, ds);
            let (mut f0, mut f1) = (v0, test_value(kind, b, pc));
            let mut best: Option<Solution> = None;
            let mut steps = 0;
            while steps < MAX_BISECTIONS && s1 - s0 > BISECTION_TOL * ds {
                let s = 0.5 * (s0 + s1);
                steps += 1;
                let Ok(sol) = self.step(sh, a, s) else {
                    break;
                };
                let Ok(node) = self.probe(sh, &sol, a) else {
                    break;
                };
                if side(&node) {
                    (s1, f1) = (s, test_value(kind, &node, pc));
                    best = Some(sol);
                } else {
                    (s0, f0) = (s, test_value(kind, &node, pc));
                }
            }
            // one regula falsi step on the bracket: the test functions are smooth through
            // their zero (module docs), so it takes the location from the bracket's width to
            // its square
            if f0.is_finite() && f1.is_finite() && f1 != f0 {
                let s = s0 - f0 * (s1 - s0) / (f1 - f0);
                if s > s0 && s < s1 {
                    if let Ok(sol) = self.step(sh, a, s) {
                        best = Some(sol);
                    }
                }
            }
            let located = format!(
                "{steps} bisection steps in arclength to a bracket of {:.2e} of the step, then \
                 a regula falsi step (the parameter within {:.2e} before it)",
                (s1 - s0) / ds,
                (s1 - s0) * a.tangent[pc].abs()
            );
            let point = best
                .and_then(|sol| self.accept(sh, sol, &a.tangent, &a.scales).ok())
                .map_or_else(|| b_point.clone(), |(_, (p, _))| p);
            out.push((kind, point, located));
        }
        out
    }
}

/// The test function of a bifurcation, smooth through zero where it happens: the tangent's
/// parameter component (fold); `μ + 1` of the real multiplier nearest −1 (period doubling);
/// `μ − 1` of the real multiplier nearest +1 (branch point); `|μ| − 1` of the complex
/// multiplier nearest the unit circle (Neimark–Sacker). `NaN` without such a multiplier.
fn test_value(kind: SpecialKind, n: &Node, pc: usize) -> f64 {
    let nearest = |real: bool, target: f64| {
        n.floquet
            .multipliers
            .iter()
            .filter(|m| (m.im == 0.0) == real)
            .map(|m| if real { m.re - target } else { m.abs - 1.0 })
            .min_by(|a, b| a.abs().total_cmp(&b.abs()))
            .unwrap_or(f64::NAN)
    };
    match kind {
        SpecialKind::Fold => n.tangent[pc],
        SpecialKind::PeriodDoubling => nearest(true, -1.0),
        SpecialKind::BranchPoint => nearest(true, 1.0),
        SpecialKind::NeimarkSacker | SpecialKind::Hopf => nearest(false, 1.0),
    }
}

impl CyclePoint {
    /// The zero-amplitude cycle at a Hopf point: the operating point, period 2π/ω, the
    /// multipliers on the unit circle.
    fn at_hopf<M: Model>(
        value: f64,
        period: f64,
        h: &crate::hopf::HopfPoint,
        ws: &Workspace<M>,
        sig: Col,
    ) -> CyclePoint {
        let mut ws = ws.clone();
        let mut out = vec![0.0; M::output_info().len()];
        let mut ds = vec![0.0; M::N_STATE];
        let s = signal_value(&mut ws, sig, &h.state, &mut out, &mut ds);
        CyclePoint {
            value,
            period,
            freq_hz: 1.0 / period,
            amplitude: 0.0,
            signal_max: s,
            signal_min: s,
            signal_mean: s,
            max_multiplier: 1.0,
            stable: None,
            trivial_multiplier: crate::cycles::floquet::Multiplier::new(1.0, 0.0),
            multipliers: Vec::new(),
            steps_per_period: 0,
            stiffness: f64::NAN,
            newton_iterations: 0,
            condition: f64::NAN,
            defect: 0.0,
            rim_separation: false,
            full_separation: false,
            state: named_state::<M>(&h.state),
        }
    }
}

/// The primary operating point at [`OPERATING_POINTS`] values over `[lo, hi]` (continuation
/// from the neighbour), with its stability in the cycles' equations and in the linearization.
/// Values without an operating point are left out (and noted).
fn operating_branch<M: Model>(
    base: &M::Params,
    name: &str,
    lo: f64,
    hi: f64,
    sig: Col,
    notes: &mut Vec<String>,
) -> Result<Vec<EquilibriumPoint>> {
    let axis = Axis::linspace(name, lo, hi, OPERATING_POINTS);
    let mut engine: Option<Engine<M>> = None;
    let mut prev: Option<Vec<f64>> = None;
    let mut out = Vec::new();
    let mut missing = 0;
    let n = M::N_STATE;
    for &v in &axis.values {
        let mut p = base.clone();
        set_param(&mut p, name, v, msg![Ref::Param])?;
        if validate(&p).is_err() {
            missing += 1;
            continue;
        }
        let e = match engine.as_mut() {
            Some(e) => {
                e.set_params(p.clone())?;
                e
            }
            None => engine.insert(Engine::<M>::new(p.clone())?),
        };
        let guesses: Vec<&[f64]> = prev.iter().map(Vec::as_slice).collect();
        let Ok((root, _)) = e.primary_from(&guesses) else {
            missing += 1;
            prev = None;
            continue;
        };
        let linearized = e.eigenvalues(&root.state).ok();
        let mut ws = Workspace::<M>::new(p).map_err(|e| Error::analysis(e.to_string()))?;
        let mut a = vec![0.0; n * n];
        let nonlinear = ws
            .jacobian(Regime::Nonlinear, &root.state, &mut a)
            .ok()
            .and_then(|_| {
                EigenWorkspace::new(n)
                    .eigenvalues(&a, n)
                    .ok()
                    .map(pairs_once)
            });
        let mut outs = vec![0.0; M::output_info().len()];
        let mut ds = vec![0.0; n];
        out.push(EquilibriumPoint {
            value: v,
            signal: signal_value(&mut ws, sig, &root.state, &mut outs, &mut ds),
            stable: nonlinear.and_then(|e| verdict(&e).stable()),
            linearized_stable: linearized.and_then(|e| verdict(&e).stable()),
        });
        prev = Some(root.state);
    }
    if missing > 0 {
        notes.push(format!(
            "no operating point at {missing} of the {OPERATING_POINTS} values over the range"
        ));
    }
    Ok(out)
}
