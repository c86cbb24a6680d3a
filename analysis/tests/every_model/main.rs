//! The checks that run on every registered model, in one test binary: each is generic over the
//! model (`squeal_models::with_model`), so each instantiates the runtime's and the analyses'
//! code for all of them, and one binary compiles those instantiations once instead of once per
//! file.
//!
//! * [`constants`]: the parameter-only constants checked finite, an overflow blamed on its
//!   parameters;
//! * [`jacobian_fd`]: the dual-number Jacobians against central differences;
//! * [`param_derivative`]: the parameter derivatives against central differences;
//! * [`sensitivity`]: the eigenvalue sensitivities against the recomputed eigenvalues.
mod constants;
mod jacobian_fd;
mod param_derivative;
mod sensitivity;
