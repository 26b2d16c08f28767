//! Draws of `x^a` by [`ftauv::base::power::pow_pos`] and by the C library's `powf`, as hex bits, for
//! `scripts/power_accuracy.py` to hold against a 50-digit reference (the accuracy stated in
//! `src/power.rs`):
//!
//! ```sh
//! cargo run --release --example power_dump -- 200000 | python3 scripts/power_accuracy.py
//! ```
//!
//! Half the draws take `x` log-uniform over `[1e-300, 1e300]`, half over `[1e-3, 10]` (where the
//! schemes' errors lie); half of the exponents are uniform over `[0.3, 2]`, half are the
//! exponents the schemes use (`1/p`, `2p - 1` for the paper's and nearby `p`).
use std::io::Write;

fn main() {
    let n: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(200_000);
    let mut s = 0x1234_5678_9abc_def1u64;
    let mut next = || {
        s ^= s << 13;
        s ^= s >> 7;
        s ^= s << 17;
        (s >> 11) as f64 / (1u64 << 53) as f64
    };
    let used = [0.5, 0.6, 0.75, 1.0 / 3.0, 0.7, 1.5, 1.54, 0.85];
    let out = std::io::stdout();
    let mut out = std::io::BufWriter::new(out.lock());
    for i in 0..n {
        let x = if i % 2 == 0 { 10f64.powf(-300.0 + 600.0 * next()) } else { 10f64.powf(-3.0 + 4.0 * next()) };
        let a = if i % 4 < 2 { 0.3 + 1.7 * next() } else { used[(next() * 8.0) as usize] };
        let p = ftauv::base::power::pow_pos(x, a);
        let line = writeln!(out, "{:016x} {:016x} {:016x} {:016x}", x.to_bits(), a.to_bits(), p.to_bits(), x.powf(a).to_bits());
        if line.is_err() {
            return; // the reader closed the pipe
        }
    }
}
