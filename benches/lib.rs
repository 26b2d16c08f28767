//! The `ftauv-benches` package holds benchmarks only (`analytic.rs`, `mujoco.rs`); a package
//! needs a library or binary target, and this empty library is it.
