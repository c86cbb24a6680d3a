//! Empty: the benchmark is benches/eigen.rs.
