//! Input and output discipline: strictly parsed, capped input files; locked, atomically written output directories; the console; provenance.

pub mod error_chain;
pub mod input;
pub mod output;
pub mod provenance;
