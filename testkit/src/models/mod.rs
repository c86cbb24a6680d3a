//! Fixture models for the runtime's tests and benchmarks, written in the model DSL (so they are
//! compiled exactly as the brake models are), each with known analytic results:
//!
//! * [`Chain`] — 3 equal masses between two walls, stiffness-proportional damping (exact
//!   eigenvalues);
//! * [`TwoRoot`] — two operating points in closed form, one with the contact gap closed;
//! * [`Lag`] — an oscillator with a first-order lag (block-triangular, exact eigenvalues);
//! * [`Duffing`] — a forced Duffing oscillator in autonomous form (time integration);
//! * [`Chain8`] — 8 DOFs + 1 state, the size of the single-wheel model (benchmarks);
//! * [`Bautin`] — the generalized Hopf normal form (periodic orbits, their fold and Floquet
//!   multipliers in closed form).

mod bautin;
mod chain;
mod chain8;
mod duffing;
mod lag;
mod two_root;

pub use bautin::{Bautin, BautinParams, NormalFormCycle};
pub use chain::{Chain, ChainParams};
pub use chain8::{Chain8, Chain8Params};
pub use duffing::{Duffing, DuffingParams};
pub use lag::{Lag, LagParams};
pub use two_root::{TwoRoot, TwoRootParams};
