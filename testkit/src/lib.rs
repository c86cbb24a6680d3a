//! The shared test kit of the squeal workspace (a dev-dependency only, never published).
//!
//! * [`Rng`] — the one deterministic PRNG of the tests and benchmarks (splitmix64);
//! * [`fd`] — finite-difference Jacobians (central differences with one Richardson
//!   extrapolation, or the whole Richardson tableau with an error estimate per entry) to check
//!   the exact dual-number Jacobians against;
//! * [`cli`] — running the `squeal` binary in end-to-end tests ([`squeal!`]), scratch
//!   directories and CSV rows;
//! * [`quadrature`] — the independent 2-D adaptive quadrature over the compressed part of an
//!   annulus that the compression-only contact is checked against;
//! * `derivatives` (feature `models`) — exact parameter derivatives of a model against its own
//!   f64 code and against finite differences;
//! * `random` (feature `models`) — random parameter sets and states of any compiled model;
//! * [`mod@line`] — Womersley's laminar pipe impedance and the uniform transmission line, the
//!   closed forms the hydraulic models' unsteady friction and supply line are checked against;
//! * `models` (feature `models`) — small fixture models with known analytic results, written in
//!   the model DSL, for the runtime's tests and benchmarks.

pub mod cli;
#[cfg(feature = "models")]
pub mod derivatives;
pub mod fd;
pub mod line;
#[cfg(feature = "models")]
pub mod models;
pub mod quadrature;
#[cfg(feature = "models")]
pub mod random;
mod rng;

pub use rng::Rng;
