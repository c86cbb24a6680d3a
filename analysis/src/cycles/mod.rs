//! Limit cycles of the full nonlinear equations and their branches in one parameter: periodic
//! orbits by multiple shooting on the RK4 map that `simulate` integrates, their Floquet
//! multipliers and stability, and the continuation of the branch with its bifurcations
//! (docs/analyses-cycles.md).
//!
//! * [`shooting`] — the shooting equations (segments, period, parameter; phase condition;
//!   pseudo-arclength) with exact derivatives of the discrete flow map
//!   ([`squeal_runtime::flow_derivative`]) and their Newton corrector;
//! * [`floquet`] — the multipliers from the monodromy matrix, the trivial one deflated, the
//!   stability decision and the counts that locate bifurcations;
//! * [`orbit`] — one integrated period: the signal's amplitude, the state ranges (the scales),
//!   the stiffness that sets the RK4 step, contact separation;
//! * [`start`] — the start at a Hopf point or on a known orbit (a time history's limit cycle);
//! * [`mod@branch`] — the continuation, step control, special points, the operating-point branch;
//! * [`request`], [`result`] — what is asked for and what comes back.

pub mod branch;
pub mod floquet;
pub mod orbit;
pub mod request;
pub mod result;
pub mod shooting;
pub mod start;

pub use branch::branch;
pub use floquet::{Floquet, Multiplier, FLOQUET_TOL};
pub use request::CycleRequest;
pub use result::{CycleBranch, CyclePoint, EquilibriumPoint, SpecialKind, SpecialPoint};
pub use start::{orbit_from_simulation, CycleStart, OrbitStart};
