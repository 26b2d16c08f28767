//! Standard output and standard error that never panic.
//!
//! `println!` and `eprintln!` panic when their stream is a pipe whose reader has gone
//! (`ftauv sweep ... | head`, `2>&1 | true`): the process would exit with 101 in the middle of its
//! work, or after it with its results complete but its exit code wrong. Every line ftauv prints
//! goes through [`out`] and [`err`] instead (the macros [`crate::outln`], [`crate::out`],
//! [`crate::errln`]): a write that fails (a closed pipe, a full disk, a closed descriptor) is
//! dropped, and once a stream has failed nothing more is written to it. The command goes on and
//! ends with the exit code of what it did; its files are written as they would be otherwise. A
//! test (`tests/faces/hostile.rs`) checks that no other module of the crate prints directly.

use std::fmt;
use std::io::Write;
use std::sync::atomic::{AtomicBool, Ordering};

static STDOUT_GONE: AtomicBool = AtomicBool::new(false);
static STDERR_GONE: AtomicBool = AtomicBool::new(false);

fn write_to(gone: &AtomicBool, mut w: impl Write, args: fmt::Arguments) {
    if gone.load(Ordering::Relaxed) {
        return;
    }
    if w.write_fmt(args).and_then(|()| w.flush()).is_err() {
        gone.store(true, Ordering::Relaxed);
    }
}

/// Write to standard output; a failed write is dropped (see the module docs).
pub fn out(args: fmt::Arguments) {
    write_to(&STDOUT_GONE, std::io::stdout().lock(), args);
}

/// Write to standard error; a failed write is dropped (see the module docs).
pub fn err(args: fmt::Arguments) {
    write_to(&STDERR_GONE, std::io::stderr().lock(), args);
}

/// `print!` that never panics ([`out`]).
#[macro_export]
macro_rules! out {
    ($($t:tt)*) => { $crate::io::output::console::out(format_args!($($t)*)) };
}

/// `println!` that never panics ([`out`]).
#[macro_export]
macro_rules! outln {
    () => { $crate::io::output::console::out(format_args!("\n")) };
    ($($t:tt)*) => { $crate::io::output::console::out(format_args!("{}\n", format_args!($($t)*))) };
}

/// `eprintln!` that never panics ([`err`]).
#[macro_export]
macro_rules! errln {
    () => { $crate::io::output::console::err(format_args!("\n")) };
    ($($t:tt)*) => { $crate::io::output::console::err(format_args!("{}\n", format_args!($($t)*))) };
}

/// `eprint!` that never panics ([`err`]).
#[macro_export]
macro_rules! errout {
    ($($t:tt)*) => { $crate::io::output::console::err(format_args!($($t)*)) };
}
