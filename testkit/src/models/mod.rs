//! Fixture models for the runtime's tests and benchmarks, written in the model DSL (so they are
//! compiled exactly as the brake models are), each with known analytic results:
//!
//! * [`Chain`] — 3 equal masses between two walls, stiffness-proportional damping (exact
//!   eigenvalues);
//! * [`TwoRoot`] — two operating points in closed form, one with the contact gap closed;
//! * [`Lag`] — an oscillator with a first-order lag (block-triangular, exact eigenvalues);
//! * [`Duffing`] — a forced Duffing oscillator in autonomous form (time integration);
//! * [`Chain8`] — 8 DOFs + 1 state, the size of the single-wheel model (benchmarks);
//! * [`HopfNormalForm`] — the planar Hopf normal form with quadratic terms and a slave
//!   direction (Hopf point and first Lyapunov coefficient in closed form);
//! * [`SoftSpring`] — a softening spring under a load (a fold of equilibria in closed form);
//! * [`ModeCoupling`] — the two-DOF mode-coupling friction oscillator (flutter threshold and,
//!   damped, its Hopf point in closed form);
//! * [`Bautin`] — the generalized Hopf normal form (periodic orbits, their fold and Floquet
//!   multipliers in closed form);
//! * [`RootSlope`] — an oscillator whose damping grows as `√U` of a parameter `U = 0`: an
//!   infinite slope in one parameter beside ordinary derivatives in the others.

mod bautin;
mod chain;
mod chain8;
mod duffing;
mod hopf_normal_form;
mod lag;
mod mode_coupling;
mod root_slope;
mod soft_spring;
mod two_root;

pub use bautin::{Bautin, BautinParams, NormalFormCycle};
pub use chain::{Chain, ChainParams};
pub use chain8::{Chain8, Chain8Params};
pub use duffing::{Duffing, DuffingParams};
pub use hopf_normal_form::{HopfNormalForm, HopfNormalFormParams};
pub use lag::{Lag, LagParams};
pub use mode_coupling::{ModeCoupling, ModeCouplingParams};
pub use root_slope::{RootSlope, RootSlopeParams};
pub use soft_spring::{SoftSpring, SoftSpringParams};
pub use two_root::{TwoRoot, TwoRootParams};
