//! Monte Carlo sweeps: every scheme on the same `N` draws of the plant's parameters, initial
//! state, disturbance, sensor noise and current (common random numbers, so that the comparison
//! of two schemes is paired), run in parallel, streamed into `runs.csv` as they finish,
//! resumable, shardable, and reduced to aggregates with confidence intervals.
//!
//! - [`spec`]: the specification file; [`draw`]: draw `i` as a pure function of `(seed, i)`;
//! - [`rows`]: the rows of `runs.csv`; [`stats`]: percentiles, bootstrap, Wilson, Spearman;
//! - [`aggregate`]: `aggregate.json` from `runs.csv`; the report is
//!   [`crate::studies::sweep::report`].
//!
//! **Runs.** Each run computes its metrics online ([`crate::sim::metrics::online`]): nothing of it is
//! kept but its row, so the memory of a sweep does not grow with `N`. The model file is read
//! once per sweep (the nominal vehicle and the thrusters), not once per run.
//!
//! **Order and bytes.** Rows are written in unit order (draw-major, scheme-minor over the
//! shard's draws): units run in parallel in blocks of 32 per thread, and each block's
//! finished prefix is appended and flushed before the next block starts. Within a block, up to
//! four consecutive units of one scheme that run in lanes ([`crate::sim::lanes`]) are one task, the
//! others one task each. A row depends only on the spec and its unit (a unit's row is the same
//! in lanes, in any company, or alone), so the file's bytes do not depend on the thread count.
//!
//! **Resume.** `sweep.json` (written first) records everything that determines the rows, and
//! `runs.digest` ([`digest`]) chains a SHA-256 over the rows as they are written; a resumed
//! sweep must produce the same `sweep.json`, keeps only the rows [`verify`] accepts (each the
//! next unit's, with this spec's draw, complete, continuing the chain; a sample run again), cuts
//! anything after them (a line a kill cut short, rows written without their digests), and runs
//! the rest. The result equals an uninterrupted sweep's, byte for byte.
//!
//! **Shards.** `k/N` runs draws `k-1, k-1+N, k-1+2N, ...` and writes `runs.csv`, `runs.digest`
//! and `sweep.json` only; `merge_rows` checks that the shards are the `N` parts of one sweep,
//! each complete and verified row by row, and writes what the unsharded sweep writes
//! (`manifest.json` aside, which records the command).

pub mod aggregate;
pub mod digest;
pub mod draw;
pub mod job;
pub mod report;
pub mod rows;
pub mod spec;
pub mod stats;
pub mod verify;
mod engine;



pub use draw::Draw;
pub use spec::{SpecError, SweepSpec};

pub use engine::*;
