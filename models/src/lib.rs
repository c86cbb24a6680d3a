//! Brake configurations of squeal, written in the model DSL.
pub mod negative_damping;
pub mod single_wheel;
