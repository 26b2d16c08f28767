//! `ftauv`, the command line: one file per command in `src/cli/`, built on the library's public
//! API (the library is the crate `ftauv`; the command line is not part of it). See `ftauv --help`
//! and the book's command reference (`docs/src/reference/cli.md`).
// the FFI lives in the library's `mujoco` module alone
#![deny(unsafe_code)]
#![allow(clippy::neg_cmp_op_on_partial_ord)]

mod cli;

fn main() -> std::process::ExitCode {
    cli::main()
}
