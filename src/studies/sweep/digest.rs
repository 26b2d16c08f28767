//! `runs.digest`: a SHA-256 chain over the rows of `runs.csv`, written beside it as the rows are
//! written, so that a resumed or merged sweep keeps only rows it can show this sweep wrote.
//!
//! With `S` the bytes of the sweep's `sweep.json` (its identity: the spec, the base scenario, the
//! model's hash, the ftauv build, the shard) and `H` the header line of `runs.csv`,
//!
//! ```text
//! h_0 = SHA-256("ftauv runs.csv chain v1\0" || S || H)
//! h_i = SHA-256(h_{i-1} || row_i)          (row i with its line break, i = 1, 2, ...)
//! ```
//!
//! and `runs.digest` holds one line per `h_i`, from `i = 0`: `i` and `h_i` in hex, separated by
//! a space. The digest lines of a block of rows are appended (and flushed) after the block is
//! flushed to `runs.csv`, so a kill between the two leaves rows without a digest: those are not
//! kept (they run again). A row whose bytes were edited, a row moved, dropped or taken from
//! another sweep (another `S`, so another `h_0`) breaks the chain at its own line.
//!
//! What it does not stop: someone who edits a row and recomputes the chain (SHA-256 is public).
//! Against that, resume and merge also run a sample of the kept rows again and compare the
//! bytes ([`super::verify`]).

use sha2::{Digest, Sha256};

/// The file beside `runs.csv`.
pub const FILE: &str = "runs.digest";

const DOMAIN: &[u8] = b"ftauv runs.csv chain v1\0";

/// A digest: 32 bytes.
pub(crate) type Hash = [u8; 32];

/// The chain as rows are added.
#[derive(Clone, Debug)]
pub struct Chain {
    h: Hash,
    n: usize,
}

impl Chain {
    /// `h_0` of the sweep whose `sweep.json` is `sweep_json` and whose header line is `header`.
    pub fn new(sweep_json: &[u8], header: &[u8]) -> Self {
        let mut d = Sha256::new();
        d.update(DOMAIN);
        d.update(sweep_json);
        d.update(header);
        Chain { h: d.finalize().into(), n: 0 }
    }

    /// The chain after `n` rows whose last digest is `h` (as read back from `runs.digest`).
    pub fn at(n: usize, h: Hash) -> Self {
        Chain { h, n }
    }

    /// The current digest `h_n`.
    pub fn hash(&self) -> Hash {
        self.h
    }

    /// Rows in the chain.
    pub fn rows(&self) -> usize {
        self.n
    }

    /// Add `row` (with its line break): `h_{n+1}`.
    pub fn push(&mut self, row: &[u8]) -> Hash {
        let mut d = Sha256::new();
        d.update(self.h);
        d.update(row);
        self.h = d.finalize().into();
        self.n += 1;
        self.h
    }

    /// The line of `runs.digest` for the current digest.
    pub fn line(&self) -> String {
        format!("{} {}\n", self.n, hex(&self.h))
    }
}

/// `h` in lower-case hex.
pub fn hex(h: &Hash) -> String {
    h.iter().map(|b| format!("{b:02x}")).collect()
}

/// The digests of `runs.digest`'s complete lines (`h_0, h_1, ...`) and the bytes they take; a
/// last line without a line break (a write cut short) is left out. A complete line that is not
/// `i hex` with `i` its own index is an error naming it.
pub fn parse(bytes: &[u8]) -> Result<(Vec<Hash>, usize), String> {
    let mut out = vec![];
    let mut len = 0;
    for line in super::rows::complete_lines(bytes) {
        let i = out.len();
        let text = std::str::from_utf8(line).ok().map(|s| s.trim_end_matches('\n'));
        let parsed = text.and_then(|t| {
            let (n, h) = t.split_once(' ')?;
            (n.parse::<usize>().ok()? == i && h.len() == 64).then_some(())?;
            let mut hash = [0u8; 32];
            for (k, b) in hash.iter_mut().enumerate() {
                *b = u8::from_str_radix(h.get(2 * k..2 * k + 2)?, 16).ok()?;
            }
            Some(hash)
        });
        let Some(hash) = parsed else {
            return Err(format!(
                "{FILE} line {}: `{}` is not `{i} <64 hex digits>`",
                i + 1,
                crate::io::input::shown(&String::from_utf8_lossy(line).trim_end_matches('\n'))
            ));
        };
        out.push(hash);
        len += line.len();
    }
    Ok((out, len))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_chain_reads_back_and_names_a_bad_line() {
        let mut c = Chain::new(b"{}", b"draw,seed\n");
        let mut text = c.line();
        for row in [&b"0,1\n"[..], b"1,2\n"] {
            c.push(row);
            text += &c.line();
        }
        let (hashes, len) = parse(text.as_bytes()).unwrap();
        assert_eq!((hashes.len(), len), (3, text.len()));
        assert_eq!(hashes[2], c.hash());
        // a cut last line is left out
        let (h, n) = parse(&text.as_bytes()[..text.len() - 5]).unwrap();
        assert_eq!((h.len(), n), (2, text.lines().take(2).map(|l| l.len() + 1).sum()));
        let bad = text.replacen("1 ", "7 ", 1);
        assert!(parse(bad.as_bytes()).unwrap_err().contains("line 2"));
        // another sweep, or another header: another h_0
        assert_ne!(Chain::new(b"{ }", b"draw,seed\n").hash(), Chain::new(b"{}", b"draw,seed\n").hash());
    }
}
