//! Rendering of the analyses' results as the command line writes them: text tables, CSV
//! tables, JSON bodies and the data of the figures. Nothing here computes physics.

pub mod ensemble;
pub mod map;
pub mod models;
pub mod modes;
pub mod params;
pub mod point;
pub mod sensitivity;
pub mod simulate;
pub mod sweep;
