//! The stability boundary of the primary operating point traced directly: the Hopf curves in a
//! box of two parameters (e.g. P_net × mu_brk, paper Fig. 4), with the first Lyapunov
//! coefficient and the frequency along them and the codimension-2 points met on the way.
//!
//! # Method
//!
//! 1. **Edge scans.** The branch of the primary operating point is continued along each of the
//!    four edges of the box ([`crate::branch`]: bottom `y = y.start`, right `x = x.stop`, top
//!    `y = y.stop`, left `x = x.start`, in that order round the box); every Hopf point on an
//!    edge is a place where a Hopf curve crosses it.
//! 2. **Curves.** From every edge crossing that no traced curve has reached yet, the Hopf curve
//!    is followed into the box by pseudo-arclength continuation ([`crate::arclength`]) of the
//!    standard Hopf system in both parameters ([`crate::hopf`]: `m + 2N + 2` equations in
//!    `m + 2N + 3` unknowns), the step measured in the two parameters scaled by the box (at
//!    most 1/[`BoundaryOptions::curve_resolution`] of it per step, shorter where the curve
//!    turns by more than [`MAX_TURN`] between two points), the eigenvector's reference
//!    renewed at every point. A curve ends where it leaves the box — on the edge crossing it
//!    meets there, which is then done — after [`BoundaryOptions::max_points`] points, or where
//!    the corrector fails. Every branch of the boundary that crosses the box is found this
//!    way: each edge crossing is either a start or the end of a traced curve. A closed curve
//!    inside the box that touches no edge is not found.
//! 3. **Along a curve** every point carries l₁ ([`crate::lyapunov`]) and ω, and the
//!    eigenvalues of the state matrix. Between two points a codimension-2 point is detected and
//!    bracketed by regula falsi on its test function ([`Codim2Kind`]): a sign change of l₁
//!    (generalised Hopf, where the onset changes from soft to hard), another complex pair
//!    crossing the axis (double Hopf), a real eigenvalue crossing zero (fold-Hopf), ω falling
//!    to zero (Bogdanov–Takens, where the standard Hopf system becomes singular: reported at the
//!    last point reached, with its ω).

use rayon::prelude::*;
use serde::Serialize;
use squeal_runtime::eigen::{EigenWorkspace, C64};
use squeal_runtime::jacobian::{expand_unknowns, reduce_state};
use squeal_runtime::Model;

use crate::arclength::{correct, tangent, Corrector, Solved, Steps, Tracer};
use crate::branch::{continuation, ContinuationOptions, EndReason, ParamRange};
use crate::derivatives::{eval_err, Jets, REGIME};
use crate::error::{Error, Ref, Result};
use crate::hopf::{HopfPoint, HopfSystem, Onset};
use crate::lyapunov::first_lyapunov;
use crate::msg;
use crate::params::set_param;
use crate::progress::{advance, Progress};
use crate::ser::{number_text, ser_f64};
use crate::stability::STABILITY_TOL;

/// Default bound on the points of one traced curve.
pub const DEFAULT_MAX_POINTS: usize = 1000;
/// Largest bound on the points of one curve a request may set.
pub const MAX_POINTS: usize = 100_000;
/// Default curve resolution: a step covers at most 1/25 of the box (less where the curve bends,
/// [`MAX_TURN`]).
pub const DEFAULT_CURVE_RESOLUTION: usize = 25;
/// Default resolution of the edge scans (1/25 of an edge per step).
pub const DEFAULT_EDGE_RESOLUTION: usize = 25;
/// Largest turn of a traced curve's tangent in the box-scaled plane between two points (rad):
/// the curve gets its points where it bends ([`crate::arclength::Steps::max_angle`]).
pub const MAX_TURN: f64 = 0.25;
/// Largest number of curves traced (each starts at an edge crossing).
pub const MAX_CURVES: usize = 64;
/// A curve whose ω falls below this fraction of the largest ω along it approaches a
/// Bogdanov–Takens point.
pub const BT_OMEGA_FRACTION: f64 = 0.05;

/// Bounds of a boundary trace's work.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct BoundaryOptions {
    /// Points of one traced curve at most (1 to [`MAX_POINTS`]).
    pub max_points: usize,
    /// A curve step covers at most 1/`curve_resolution` of the box (in the box-scaled plane).
    pub curve_resolution: usize,
    /// The edge scans' parameter step is at most 1/`edge_resolution` of the edge.
    pub edge_resolution: usize,
}

impl Default for BoundaryOptions {
    fn default() -> Self {
        BoundaryOptions {
            max_points: DEFAULT_MAX_POINTS,
            curve_resolution: DEFAULT_CURVE_RESOLUTION,
            edge_resolution: DEFAULT_EDGE_RESOLUTION,
        }
    }
}

impl BoundaryOptions {
    pub fn check(&self) -> Result<()> {
        if !(1..=MAX_POINTS).contains(&self.max_points) {
            return Err(Error::request(format!(
                "max_points {} must be from 1 to {MAX_POINTS}",
                self.max_points
            )));
        }
        for (what, v) in [
            ("curve_resolution", self.curve_resolution),
            ("edge_resolution", self.edge_resolution),
        ] {
            if !(1..=crate::branch::MAX_RESOLUTION).contains(&v) {
                return Err(Error::request(format!(
                    "{what} {v} must be from 1 to {}",
                    crate::branch::MAX_RESOLUTION
                )));
            }
        }
        Ok(())
    }
}

/// An edge of the box.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Edge {
    /// `y = y.start`, x from x.start to x.stop.
    YStart,
    /// `x = x.stop`, y from y.start to y.stop.
    XStop,
    /// `y = y.stop`, x from x.stop to x.start.
    YStop,
    /// `x = x.start`, y from y.stop to y.start.
    XStart,
}

impl Edge {
    pub const ALL: [Edge; 4] = [Edge::YStart, Edge::XStop, Edge::YStop, Edge::XStart];

    /// Whether the edge runs along x (y fixed).
    pub fn along_x(self) -> bool {
        matches!(self, Edge::YStart | Edge::YStop)
    }
}

/// A Hopf point on an edge of the box: where a Hopf curve crosses it.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct EdgeCrossing {
    pub edge: Edge,
    /// The Hopf point; its parameters are the one along the edge, then the fixed one.
    pub hopf: HopfPoint,
    /// Found where a traced curve left the box, not by the edge scan.
    pub found_by_trace: bool,
}

/// A point of a traced Hopf curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct CurvePoint {
    #[serde(serialize_with = "ser_f64")]
    pub x: f64,
    #[serde(serialize_with = "ser_f64")]
    pub y: f64,
    /// Frequency of the critical pair (rad/s).
    #[serde(serialize_with = "ser_f64")]
    pub omega: f64,
    #[serde(serialize_with = "ser_f64")]
    pub freq_hz: f64,
    /// First Lyapunov coefficient ([`crate::lyapunov`]); NaN (null) where it could not be
    /// computed.
    #[serde(serialize_with = "ser_f64")]
    pub l1: f64,
    /// Soft / hard / degenerate from l₁ (degenerate where it could not be computed).
    pub onset: Onset,
}

/// Why a traced curve ended.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum CurveEnd {
    /// It left the box through an edge.
    Edge,
    /// The point bound was reached.
    MaxPoints,
    /// The corrector failed at every step length.
    Corrector,
    /// ω reached zero (a Bogdanov–Takens point).
    BogdanovTakens,
}

/// One traced Hopf curve, from an edge crossing into the box.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct BoundaryCurve {
    /// Index into [`Boundary::edge_crossings`] of the crossing it starts from.
    pub start: usize,
    /// Index of the crossing it ends on (when it left the box).
    pub end_crossing: Option<usize>,
    pub points: Vec<CurvePoint>,
    pub end: CurveEnd,
    /// One line on how it ended.
    pub message: String,
}

/// The kind of a codimension-2 point on a Hopf curve.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Codim2Kind {
    /// l₁ = 0 (Bautin): the onset changes from soft to hard.
    GeneralizedHopf,
    /// A second complex pair on the imaginary axis.
    DoubleHopf,
    /// A real eigenvalue at zero beside the pair (zero-Hopf).
    FoldHopf,
    /// ω = 0: the pair merges into a double zero eigenvalue.
    BogdanovTakens,
}

/// A codimension-2 point met on a Hopf curve.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Codim2Point {
    pub kind: Codim2Kind,
    /// Index into [`Boundary::curves`].
    pub curve: usize,
    #[serde(serialize_with = "ser_f64")]
    pub x: f64,
    #[serde(serialize_with = "ser_f64")]
    pub y: f64,
    /// Frequency of the traced pair there (Hz).
    #[serde(serialize_with = "ser_f64")]
    pub freq_hz: f64,
    /// Frequency of the second pair (double Hopf, Hz); NaN (null) otherwise.
    #[serde(serialize_with = "ser_f64")]
    pub second_freq_hz: f64,
    /// The value of the test function where the location stopped (l₁, Re λ, λ or ω).
    #[serde(serialize_with = "ser_f64")]
    pub test: f64,
}

/// The traced stability boundary.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Boundary {
    pub x: ParamRange,
    pub y: ParamRange,
    pub edge_crossings: Vec<EdgeCrossing>,
    pub curves: Vec<BoundaryCurve>,
    pub codim2: Vec<Codim2Point>,
    /// Edge scans that ended early, crossings that could not be traced: one line each.
    pub notes: Vec<String>,
}

/// Check the box: two distinct known parameters, finite distinct ends.
pub fn check_box<P: squeal_runtime::ParamSet>(x: &ParamRange, y: &ParamRange) -> Result<()> {
    if x.name == y.name {
        return Err(Error::request(msg![
            Ref::X,
            " and ",
            Ref::Y,
            " name the same parameter; choose two different ones"
        ]));
    }
    x.check::<P>(Ref::X)?;
    y.check::<P>(Ref::Y)
}

/// The Hopf curve system in (x, y) with its tracer state.
struct Trace<M: Model> {
    sys: HopfSystem<M>,
    tracer: Tracer,
}

fn index_of_param(m: usize, which: usize) -> usize {
    m + which
}

/// The eigenvalues of the state matrix at the Hopf system's point `p`.
fn eigenvalues<M: Model>(
    sys: &mut HopfSystem<M>,
    eig: &mut EigenWorkspace,
    p: &Solved,
) -> Result<Vec<C64>> {
    let n = M::N_STATE;
    let l = sys.layout();
    sys.apply_params(&p.u)?;
    let mut s = vec![0.0; n];
    expand_unknowns::<M>(&p.u[..l.m], &mut s);
    let mut a = vec![0.0; n * n];
    sys.jets.ws.jacobian(REGIME, &s, &mut a).map_err(eval_err)?;
    Ok(eig
        .eigenvalues(&a, n)
        .map_err(|e| Error::analysis(format!("{}: eigenvalues: {e}", M::NAME)))?
        .to_vec())
}

/// l₁ at the Hopf system's point `p` (NaN where it cannot be computed).
fn l1_at<M: Model>(sys: &mut HopfSystem<M>, p: &Solved) -> Result<(f64, Onset)> {
    let l = sys.layout();
    let n = l.n;
    sys.apply_params(&p.u)?;
    let mut s = vec![0.0; n];
    expand_unknowns::<M>(&p.u[..l.m], &mut s);
    let omega = p.u[l.omega()];
    let (vr, vi) = (&p.u[l.vr()..l.vi()], &p.u[l.vi()..l.vi() + n]);
    Ok(match first_lyapunov(&mut sys.jets, &s, omega, vr, vi) {
        Ok(nf) => {
            let onset = if nf.degenerate() {
                Onset::Degenerate
            } else if nf.l1 < 0.0 {
                Onset::Soft
            } else {
                Onset::Hard
            };
            (nf.l1, onset)
        }
        Err(_) => (f64::NAN, Onset::Degenerate),
    })
}

/// The eigenvalues other than the traced pair (the one nearest ±iω removed).
fn others(values: &[C64], omega: f64) -> Vec<C64> {
    let mut v = values.to_vec();
    for target in [C64::new(0.0, omega), C64::new(0.0, -omega)] {
        if let Some(i) = v
            .iter()
            .enumerate()
            .min_by(|a, b| (*a.1 - target).norm().total_cmp(&(*b.1 - target).norm()))
            .map(|(i, _)| i)
        {
            v.swap_remove(i);
        }
    }
    v
}

/// The number of real eigenvalues above the stability tolerance; `None` when one lies at zero
/// within it.
fn unstable_reals(values: &[C64]) -> Option<usize> {
    let rho = values.iter().map(|z| z.norm()).fold(0.0, f64::max);
    let tol = STABILITY_TOL * rho;
    let real = values.iter().filter(|z| z.im.abs() <= tol);
    if real.clone().any(|z| z.re.abs() <= tol) {
        return None;
    }
    Some(real.filter(|z| z.re > tol).count())
}

/// Real eigenvalues of `b` whose nearest real eigenvalue of `a` has the other sign (one of the
/// two resolved): `(λ_a, λ_b)`.
fn real_crossings(a: &[C64], b: &[C64]) -> Vec<(f64, f64)> {
    let rho = a.iter().chain(b).map(|z| z.norm()).fold(0.0, f64::max);
    let tol = STABILITY_TOL * rho;
    let real = |v: &[C64]| -> Vec<f64> {
        v.iter()
            .filter(|z| z.im.abs() <= tol)
            .map(|z| z.re)
            .collect()
    };
    let (ra, rb) = (real(a), real(b));
    let mut out = Vec::new();
    let mut used = vec![false; ra.len()];
    for &zb in &rb {
        let best = ra
            .iter()
            .enumerate()
            .filter(|(i, _)| !used[*i])
            .min_by(|x, y| (x.1 - zb).abs().total_cmp(&(y.1 - zb).abs()));
        if let Some((i, &za)) = best {
            used[i] = true;
            if (za.abs() > tol || zb.abs() > tol) && za * zb < 0.0 {
                out.push((za, zb));
            }
        }
    }
    out
}

/// The boundary of the module docs, on top of `base`.
pub fn boundary<M: Model>(
    base: &M::Params,
    x: &ParamRange,
    y: &ParamRange,
    opts: &BoundaryOptions,
    progress: &dyn Progress,
) -> Result<Boundary> {
    check_box::<M::Params>(x, y)?;
    opts.check()?;
    for (xv, yv) in [
        (x.start, y.start),
        (x.stop, y.start),
        (x.stop, y.stop),
        (x.start, y.stop),
    ] {
        let mut p = base.clone();
        set_param(&mut p, &x.name, xv, msg![Ref::X])?;
        set_param(&mut p, &y.name, yv, msg![Ref::Y])?;
        crate::params::validate(&p).map_err(|e| {
            e.context(format!(
                "corner {}={}, {}={}",
                x.name,
                number_text(xv),
                y.name,
                number_text(yv)
            ))
        })?;
    }
    progress.begin("boundary", 8);
    let mut notes = Vec::new();
    let mut crossings: Vec<EdgeCrossing> = Vec::new();
    let edge_opts = ContinuationOptions {
        resolution: opts.edge_resolution,
        ..ContinuationOptions::default()
    };
    // the four edge scans are independent: in parallel on the current rayon pool
    let scans: Vec<(Edge, String, f64, String, Result<crate::branch::Branch>)> = Edge::ALL
        .into_par_iter()
        .map(|edge| {
            let (fixed_name, fixed, range) = match edge {
                Edge::YStart => (&y.name, y.start, ParamRange::new(&x.name, x.start, x.stop)),
                Edge::XStop => (&x.name, x.stop, ParamRange::new(&y.name, y.start, y.stop)),
                Edge::YStop => (&y.name, y.stop, ParamRange::new(&x.name, x.stop, x.start)),
                Edge::XStart => (&x.name, x.start, ParamRange::new(&y.name, y.stop, y.start)),
            };
            let edge_name = format!("{fixed_name}={}", number_text(fixed));
            let mut p = base.clone();
            let result = set_param(&mut p, fixed_name, fixed, msg![Ref::Param])
                .and_then(|_| continuation::<M>(&p, &range, &edge_opts, &crate::progress::Silent));
            let _ = advance(progress, 1);
            (edge, fixed_name.clone(), fixed, edge_name, result)
        })
        .collect();
    for (edge, fixed_name, fixed, edge_name, result) in scans {
        match result {
            Ok(br) => {
                if br.end.reason != EndReason::Stop {
                    notes.push(format!(
                        "the edge scan along {edge_name} ended early ({}); crossings of that \
                         edge beyond it are found only by the traced curves",
                        br.end.message
                    ));
                }
                for n in &br.notes {
                    notes.push(format!("edge {edge_name}: {n}"));
                }
                for h in br.hopf_points() {
                    let mut h = h.clone();
                    h.params.push((fixed_name.clone(), fixed));
                    crossings.push(EdgeCrossing {
                        edge,
                        hopf: h,
                        found_by_trace: false,
                    });
                }
            }
            Err(Error::Cancelled) => return Err(Error::Cancelled),
            Err(e) => notes.push(format!("the edge scan along {edge_name} failed: {e}")),
        }
    }
    advance(progress, 0)?;
    let mut curves: Vec<BoundaryCurve> = Vec::new();
    let mut codim2: Vec<Codim2Point> = Vec::new();
    let mut done = vec![false; crossings.len()];
    let mut k = 0;
    while k < crossings.len() {
        if done[k] {
            k += 1;
            continue;
        }
        if curves.len() >= MAX_CURVES {
            notes.push(format!(
                "{} edge crossing(s) left untraced: at most {MAX_CURVES} curves are traced",
                done.iter().filter(|d| !**d).count()
            ));
            break;
        }
        done[k] = true;
        let ci = curves.len();
        match trace_curve::<M>(base, x, y, &crossings[k], opts, ci, &mut codim2)? {
            Ok((mut curve, exit)) => {
                curve.start = k;
                if let Some((edge, hopf)) = exit {
                    let value = hopf.params[0].1;
                    let len = if edge.along_x() {
                        x.length()
                    } else {
                        y.length()
                    };
                    let hit = crossings.iter().enumerate().position(|(i, c)| {
                        let _ = i;
                        c.edge == edge
                            && (c.hopf.params[0].1 - value).abs() <= 1e-6 * len
                            && (c.hopf.omega - hopf.omega).abs() <= 1e-4 * hopf.omega
                    });
                    let idx = match hit {
                        Some(i) => i,
                        None => {
                            crossings.push(EdgeCrossing {
                                edge,
                                hopf,
                                found_by_trace: true,
                            });
                            done.push(true);
                            crossings.len() - 1
                        }
                    };
                    done[idx] = true;
                    curve.end_crossing = Some(idx);
                }
                curves.push(curve);
            }
            Err(why) => notes.push(format!(
                "the Hopf curve from the edge crossing at {} could not be traced: {why}",
                describe(&crossings[k].hopf)
            )),
        }
        advance(progress, 0)?;
        k += 1;
    }
    advance(progress, 4)?;
    Ok(Boundary {
        x: x.clone(),
        y: y.clone(),
        edge_crossings: crossings,
        curves,
        codim2,
        notes,
    })
}

fn describe(h: &HopfPoint) -> String {
    h.params
        .iter()
        .map(|(n, v)| format!("{n}={}", number_text(*v)))
        .collect::<Vec<_>>()
        .join(", ")
}

type Exit = Option<(Edge, HopfPoint)>;

/// Trace the Hopf curve from `start` into the box (module docs). `Ok(Err)` when it cannot be
/// started.
fn trace_curve<M: Model>(
    base: &M::Params,
    x: &ParamRange,
    y: &ParamRange,
    start: &EdgeCrossing,
    opts: &BoundaryOptions,
    index: usize,
    codim2: &mut Vec<Codim2Point>,
) -> Result<std::result::Result<(BoundaryCurve, Exit), String>> {
    let (n, m) = (M::N_STATE, M::N2 + M::N1);
    let h = &start.hopf;
    let (px, py) = if start.edge.along_x() {
        (h.params[0].1, h.params[1].1)
    } else {
        (h.params[1].1, h.params[0].1)
    };
    let mut p = base.clone();
    set_param(&mut p, &x.name, px, msg![Ref::X])?;
    set_param(&mut p, &y.name, py, msg![Ref::Y])?;
    let jets = Jets::<M>::new(p)?;
    let mut sys = HopfSystem::new(
        jets,
        vec![x.name.clone(), y.name.clone()],
        h.eigenvector_re.clone(),
        h.eigenvector_im.clone(),
    );
    let l = sys.layout();
    let mut u = vec![0.0; l.unknowns()];
    reduce_state::<M>(&h.state, &mut u[..m]);
    u[l.m] = px;
    u[l.m + 1] = py;
    u[l.omega()] = h.omega;
    u[l.vr()..l.vi()].copy_from_slice(&h.eigenvector_re);
    u[l.vi()..].copy_from_slice(&h.eigenvector_im);
    // the start, solved with the edge's fixed parameter held
    let fixed = if start.edge.along_x() { 1 } else { 0 };
    let mut c = vec![0.0; l.unknowns()];
    c[index_of_param(m, fixed)] = 1.0;
    let corrector = Corrector::default();
    let first = match correct(&mut sys, &u, &c, u[index_of_param(m, fixed)], &corrector)? {
        Ok(p) => p,
        Err(f) => {
            return Ok(Err(format!(
                "the start does not solve the Hopf system: {f}"
            )))
        }
    };
    let (lx, ly) = (x.length(), y.length());
    let mut w = vec![0.0; l.unknowns()];
    w[l.m] = 1.0 / (lx * lx);
    w[l.m + 1] = 1.0 / (ly * ly);
    // into the box: the inward normal of the edge
    let mut inward = vec![0.0; l.unknowns()];
    let (sx, sy) = ((x.stop - x.start).signum(), (y.stop - y.start).signum());
    match start.edge {
        Edge::YStart => inward[l.m + 1] = sy,
        Edge::YStop => inward[l.m + 1] = -sy,
        Edge::XStart => inward[l.m] = sx,
        Edge::XStop => inward[l.m] = -sx,
    }
    let ds_max = 1.0 / opts.curve_resolution as f64;
    let steps = Steps {
        ds0: 0.25 * ds_max,
        ds_max,
        ds_min: 1e-6 * ds_max,
        max_angle: MAX_TURN,
        corrector,
    };
    let tracer = match Tracer::new(first, &inward, w, steps) {
        Ok(t) => t,
        Err(e) => return Ok(Err(e.to_string())),
    };
    let _ = n;
    let mut eig = EigenWorkspace::new(M::N_STATE);
    let mut tr = Trace { sys, tracer };
    let (xlo, xhi) = x.bounds();
    let (ylo, yhi) = y.bounds();
    let mut points = Vec::new();
    let point_of = |tr: &mut Trace<M>, p: &Solved| -> Result<CurvePoint> {
        let (l1, onset) = l1_at(&mut tr.sys, p)?;
        let omega = p.u[l.omega()];
        Ok(CurvePoint {
            x: p.u[l.m],
            y: p.u[l.m + 1],
            omega,
            freq_hz: omega / (2.0 * std::f64::consts::PI),
            l1,
            onset,
        })
    };
    let p0 = tr.tracer.point.clone();
    points.push(point_of(&mut tr, &p0)?);
    let mut spectrum = eigenvalues(&mut tr.sys, &mut eig, &p0)?;
    let mut omega_max = p0.u[l.omega()];
    let (end, message, exit) = loop {
        if points.len() >= opts.max_points {
            break (
                CurveEnd::MaxPoints,
                format!("the point bound ({}) was reached", opts.max_points),
                None,
            );
        }
        let prev = tr.tracer.clone();
        // leaving the box within the next step: land on the edge
        let ds = tr.tracer.ds;
        let pred = |k: usize| tr.tracer.point.u[k] + ds * tr.tracer.tangent[k];
        let (nx, ny) = (pred(l.m), pred(l.m + 1));
        let mut exit_edge: Option<(Edge, usize, f64)> = None;
        let frac = |v: f64, lo: f64, hi: f64, cur: f64| -> Option<(f64, f64)> {
            let b = if v > hi {
                hi
            } else if v < lo {
                lo
            } else {
                return None;
            };
            Some(((b - cur) / (v - cur), b))
        };
        let cx = frac(nx, xlo, xhi, tr.tracer.point.u[l.m]);
        let cy = frac(ny, ylo, yhi, tr.tracer.point.u[l.m + 1]);
        let pick_x = match (cx, cy) {
            (Some(a), Some(b)) => Some(a.0 <= b.0),
            (Some(_), None) => Some(true),
            (None, Some(_)) => Some(false),
            (None, None) => None,
        };
        if let Some(px_first) = pick_x {
            let (k, b) = if px_first {
                (l.m, cx.expect("x crossed").1)
            } else {
                (l.m + 1, cy.expect("y crossed").1)
            };
            let edge = if px_first {
                if b == x.start {
                    Edge::XStart
                } else {
                    Edge::XStop
                }
            } else if b == y.start {
                Edge::YStart
            } else {
                Edge::YStop
            };
            exit_edge = Some((edge, k, b));
        }
        let mut landed: Option<Edge> = None;
        if let Some((edge, k, b)) = exit_edge {
            if let Ok(p) = tr.tracer.land(&mut tr.sys, k, b)? {
                tr.tracer.point = p;
                landed = Some(edge);
            }
        }
        if landed.is_none() {
            if let Err(e) = tr.tracer.step(&mut tr.sys, None)? {
                let om = tr.tracer.point.u[l.omega()];
                if om < BT_OMEGA_FRACTION * omega_max {
                    let q = tr.tracer.point.u.clone();
                    codim2.push(Codim2Point {
                        kind: Codim2Kind::BogdanovTakens,
                        curve: index,
                        x: q[l.m],
                        y: q[l.m + 1],
                        freq_hz: om / (2.0 * std::f64::consts::PI),
                        second_freq_hz: f64::NAN,
                        test: om,
                    });
                    break (
                        CurveEnd::BogdanovTakens,
                        format!("ω fell to {om:.3e} rad/s (Bogdanov–Takens): {e}"),
                        None,
                    );
                }
                break (CurveEnd::Corrector, e.to_string(), None);
            }
        }
        // renew the eigenvector's reference and the tangent with it
        let mut cur = tr.tracer.point.clone();
        tr.sys.renormalize_point(&mut cur);
        if landed.is_some() {
            if let Some(t) = tangent(&cur.jac, &prev.tangent, &tr.tracer.weights) {
                tr.tracer.tangent = t;
            }
        } else {
            tr.sys.project_tangent(&cur.u, &mut tr.tracer.tangent);
        }
        tr.tracer.point = cur.clone();
        let om = cur.u[l.omega()];
        omega_max = omega_max.max(om);
        let cp = point_of(&mut tr, &cur)?;
        let spec = eigenvalues(&mut tr.sys, &mut eig, &cur)?;
        // codimension-2 points between the previous point and this one
        let ds1: f64 = prev
            .tangent
            .iter()
            .zip(&prev.weights)
            .zip(cur.u.iter().zip(&prev.point.u))
            .map(|((t, w), (b, a))| t * w * (b - a))
            .sum();
        let last = points.last().expect("the start is in").clone();
        let lp: &CurvePoint = &last;
        if lp.l1.is_finite()
            && cp.l1.is_finite()
            && lp.onset != Onset::Degenerate
            && cp.onset != Onset::Degenerate
            && (lp.l1 < 0.0) != (cp.l1 < 0.0)
        {
            let mut test =
                |s: &mut HopfSystem<M>, p: &Solved| -> Result<f64> { Ok(l1_at(s, p)?.0) };
            let r = prev.locate(
                &mut tr.sys,
                (0.0, lp.l1),
                (ds1, cp.l1),
                1e-9 * lp.l1.abs().max(cp.l1.abs()),
                12,
                &mut test,
            )?;
            if let Some((q, f)) = r {
                codim2.push(codim2_at(
                    Codim2Kind::GeneralizedHopf,
                    index,
                    &q,
                    l,
                    f,
                    None,
                ));
            }
        }
        let (oa, ob) = (others(&spectrum, lp.omega), others(&spec, cp.omega));
        // another eigenvalue crossing the axis ([`Tracer::crossings_within`]), then located
        let complex = |x: &[C64], y: &[C64]| crate::branch::complex_crossings(x, y);
        let real = |x: &[C64], y: &[C64]| -> Vec<(C64, C64)> {
            real_crossings(x, y)
                .into_iter()
                .map(|(a, b)| (C64::new(a, 0.0), C64::new(b, 0.0)))
                .collect()
        };
        type Matcher<'a> = &'a dyn Fn(&[C64], &[C64]) -> Vec<(C64, C64)>;
        type Count = fn(&[C64]) -> Option<usize>;
        let kinds: [(Codim2Kind, Matcher<'_>, Count); 2] = [
            (
                Codim2Kind::DoubleHopf,
                &complex,
                crate::branch::unstable_pairs,
            ),
            (Codim2Kind::FoldHopf, &real, unstable_reals),
        ];
        for (kind, pairs, count) in kinds {
            let mut eigs = |s: &mut HopfSystem<M>, p: &Solved| -> Result<Vec<C64>> {
                let v = eigenvalues(s, &mut eig, p)?;
                Ok(others(&v, p.u[l.omega()]))
            };
            let (brackets, _) = prev.crossings_within(
                &mut tr.sys,
                ds1,
                (&oa, &ob),
                crate::branch::SUB_STEPS,
                &mut eigs,
                pairs,
                &count,
            )?;
            for ((sa, a), (sb, b)) in brackets {
                let mut second = a;
                let mut test = |s: &mut HopfSystem<M>, p: &Solved| -> Result<f64> {
                    let v = eigenvalues(s, &mut eig, p)?;
                    let rest = others(&v, p.u[l.omega()]);
                    let at: f64 =
                        p.u.iter()
                            .zip(&prev.point.u)
                            .zip(prev.tangent.iter().zip(&prev.weights))
                            .map(|((b, a), (t, w))| t * w * (b - a))
                            .sum();
                    let target = a + (b - a) * ((at - sa) / (sb - sa)).clamp(0.0, 1.0);
                    Ok(rest
                        .iter()
                        .filter(|z| if a.im == 0.0 { z.im == 0.0 } else { z.im > 0.0 })
                        .min_by(|x, y| (*x - target).norm().total_cmp(&(*y - target).norm()))
                        .map_or(f64::NAN, |z| {
                            second = *z;
                            z.re
                        }))
                };
                if let Some((q, f)) = prev.locate(
                    &mut tr.sys,
                    (sa, a.re),
                    (sb, b.re),
                    1e-8 * a.norm().max(b.norm()),
                    10,
                    &mut test,
                )? {
                    let w2 = (kind == Codim2Kind::DoubleHopf).then_some(second.im);
                    codim2.push(codim2_at(kind, index, &q, l, f, w2));
                }
            }
        }
        points.push(cp);
        spectrum = spec;
        if om <= 0.0 {
            codim2.push(codim2_at(
                Codim2Kind::BogdanovTakens,
                index,
                &cur,
                l,
                om,
                None,
            ));
            break (
                CurveEnd::BogdanovTakens,
                format!("ω reached {om:.3e} rad/s (Bogdanov–Takens)"),
                None,
            );
        }
        if let Some(edge) = landed {
            let along = if edge.along_x() { &x.name } else { &y.name };
            let mut hp = crate::hopf::hopf_point(&mut tr.sys, &cur, along)?;
            if !edge.along_x() {
                hp.params.swap(0, 1);
            }
            break (
                CurveEnd::Edge,
                format!("the curve left the box at {}", describe(&hp)),
                Some((edge, hp)),
            );
        }
    };
    Ok(Ok((
        BoundaryCurve {
            start: 0,
            end_crossing: None,
            points,
            end,
            message,
        },
        exit,
    )))
}

fn codim2_at(
    kind: Codim2Kind,
    curve: usize,
    p: &Solved,
    l: crate::hopf::Layout,
    test: f64,
    second: Option<f64>,
) -> Codim2Point {
    let omega = p.u[l.omega()];
    Codim2Point {
        kind,
        curve,
        x: p.u[l.m],
        y: p.u[l.m + 1],
        freq_hz: omega / (2.0 * std::f64::consts::PI),
        second_freq_hz: second.map_or(f64::NAN, |w| w / (2.0 * std::f64::consts::PI)),
        test,
    }
}
