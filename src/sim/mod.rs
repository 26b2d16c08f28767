//! The simulation: scenarios as data, the scheme registry, the closed-loop runner, its log and metrics, one experiment, and the SIMD lanes' loop.

pub mod scenario;
pub mod scheme_name;
pub mod scheme_def;
pub mod builtins;
pub mod registry;
pub mod runner;
pub mod log;
pub mod metrics;
pub mod experiment;
pub mod lanes;
