//! Parameter input of squeal: the one home of the rules for what sets a model's parameters —
//! parameter files (TOML read with spans so every message names the file and line, `base`
//! chains, regular files of bounded size, tables, families, instance tables, named values),
//! `NAME=VALUE` assignments and typed [`Value`]s, which parameters a name sets
//! ([`Schema::target`]), "did you mean" ([`suggest`]) and how messages quote input ([`echo()`]).
//!
//! Why a crate of its own: the same rules run at two times. The model compiler
//! (`squeal-codegen`, a proc-macro dependency built for the host) checks a model's defaults file
//! while the model compiles, against the names its model text declares; the analyses
//! (`squeal-analysis`) read users' files, `--set` values and map axes at run time, against the
//! generated parameter sets. A module of the runtime could not serve the compiler (the runtime
//! is the numerics, far more than a proc macro should build), and a module of the compiler could
//! not serve the analyses. This crate needs only `toml_edit` and `thiserror`; its default
//! feature `runtime` adds [`params`], which applies what is read to the runtime's parameter sets
//! (`squeal_runtime::ParamSet`), and which the compiler builds without.
//!
//! Map: [`load`] (parameter files → the values they set, in the order they apply), [`schema`]
//! (names → parameters, typed values → numbers), [`assign`] (`NAME=VALUE` text → name and
//! [`Value`]), [`scatter`] (the distributions of a Monte Carlo study), [`mod@file`] (reading a file a user names), [`literal`] (numbers that survive
//! conversion to `f64`), [`suggest`], [`mod@echo`], [`error`] ([`ParamError`]).

pub mod assign;
pub mod echo;
pub mod error;
pub mod file;
pub mod literal;
pub mod load;
#[cfg(feature = "runtime")]
pub mod params;
#[cfg(feature = "runtime")]
pub mod scatter;
pub mod schema;
pub mod suggest;

pub use assign::{parse_assignment, AssignSyntax, Value};
pub use echo::{echo, ECHO_CHARS};
pub use error::ParamError;
pub use file::{read_text_file, FileError, MAX_FILE_BYTES};
pub use literal::{check_float_literal, parse_number, LiteralRange, NumberError};
pub use load::{load_file, load_text, Catalog, Loaded, Setting, MAX_BASE_DEPTH, MODEL_KEY};
pub use schema::{Rank, Schema, Target, ValueError};
