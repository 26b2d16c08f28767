//! Input files read with a size cap and a type check.
//!
//! A path a user gives may name a directory, a device (`/dev/zero` never ends), a FIFO, a
//! symlink loop or a file of gigabytes. [`read_capped`] reads regular files and pipes up to a
//! cap and says which limit was hit; [`check_file`] checks a file that another library will read
//! by path (MuJoCo's `mj_loadXML`) without reading it. Messages name the file and the cause.

use std::io::Read;
use std::path::Path;

use sha2::{Digest, Sha256};

/// The most bytes a scenario or initial-state TOML file may have (a complete scenario is 3 KB).
pub const MAX_TOML_BYTES: u64 = 1 << 20;
/// The most bytes an MJCF model file (and each file it includes) may have.
pub const MAX_MODEL_BYTES: u64 = 64 << 20;
/// The most bytes a replay CSV file may have (a 10^7-row `timeseries.csv` at decimation 1 is
/// about 15 GB; the row count is capped separately).
pub const MAX_CSV_BYTES: u64 = 16 << 30;
/// The longest line a replay CSV file may have (a `timeseries.csv` row is about 1.5 KB).
pub const MAX_CSV_LINE: usize = 64 << 10;

/// An input file that cannot be used.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("cannot read {what} {path}: {message}")]
pub struct InputError {
    /// What the file is for (`scenario file`, `model file`, ...).
    pub what: &'static str,
    /// The path as given.
    pub path: String,
    /// Why it cannot be used.
    pub message: String,
}

fn size(n: u64) -> String {
    match n {
        n if n >= 1 << 30 => format!("{} GiB", n >> 30),
        n if n >= 1 << 20 => format!("{} MiB", n >> 20),
        n if n >= 1 << 10 => format!("{} KiB", n >> 10),
        n => format!("{n} bytes"),
    }
}

/// What kind of file `path` names, following symlinks: `Ok(true)` for a regular file,
/// `Ok(false)` for a pipe, an error for anything else (missing, a loop, a directory, a device).
fn kind(path: &Path, what: &'static str) -> Result<(bool, u64), InputError> {
    use std::os::unix::fs::FileTypeExt;
    let err = |message: String| InputError { what, path: path.display().to_string(), message };
    let meta = std::fs::metadata(path).map_err(|e| match e.kind() {
        std::io::ErrorKind::NotFound if path.symlink_metadata().is_ok() => err("is a dangling symbolic link".into()),
        std::io::ErrorKind::NotFound => err("no such file".into()),
        _ => err(e.to_string()),
    })?;
    let t = meta.file_type();
    if t.is_file() {
        Ok((true, meta.len()))
    } else if t.is_fifo() {
        Ok((false, 0))
    } else if t.is_dir() {
        Err(err("is a directory, not a file".into()))
    } else {
        Err(err("is not a regular file (a device or a socket)".into()))
    }
}

/// Check that `path` is a regular file of at most `cap` bytes (for a file another library reads
/// by path).
pub fn check_file(path: &Path, cap: u64, what: &'static str) -> Result<(), InputError> {
    let (regular, len) = kind(path, what)?;
    let err = |message: String| InputError { what, path: path.display().to_string(), message };
    if !regular {
        return Err(err("is a pipe: give a regular file".into()));
    }
    if len > cap {
        return Err(err(format!("is {} long; the most accepted is {}", size(len), size(cap))));
    }
    Ok(())
}

/// Read a regular file or a pipe of at most `cap` bytes.
pub fn read_capped(path: &Path, cap: u64, what: &'static str) -> Result<Vec<u8>, InputError> {
    let (regular, len) = kind(path, what)?;
    let err = |message: String| InputError { what, path: path.display().to_string(), message };
    let too_long = || err(format!("is longer than {}, the most accepted", size(cap)));
    if regular && len > cap {
        return Err(err(format!("is {} long; the most accepted is {}", size(len), size(cap))));
    }
    let f = std::fs::File::open(path).map_err(|e| err(e.to_string()))?;
    let mut bytes = Vec::new();
    f.take(cap + 1).read_to_end(&mut bytes).map_err(|e| err(e.to_string()))?;
    if bytes.len() as u64 > cap {
        return Err(too_long());
    }
    Ok(bytes)
}

/// Read a UTF-8 text file of at most `cap` bytes.
pub fn read_text(path: &Path, cap: u64, what: &'static str) -> Result<String, InputError> {
    let bytes = read_capped(path, cap, what)?;
    String::from_utf8(bytes).map_err(|e| InputError {
        what,
        path: path.display().to_string(),
        message: format!("is not UTF-8 text (invalid byte at offset {})", e.utf8_error().valid_up_to()),
    })
}

/// A reader that fails once more than `max_bytes` have been read in all, or a line is longer
/// than `max_line` bytes: a stream parser behind it (the CSV reader) never buffers more. It
/// hashes what passes through (for provenance, without reading the file twice).
pub(crate) struct Capped<R> {
    inner: R,
    sha: Sha256,
    total: u64,
    line: usize,
    max_bytes: u64,
    max_line: usize,
}

impl<R: Read> Capped<R> {
    /// Wrap `inner`.
    pub fn new(inner: R, max_bytes: u64, max_line: usize) -> Self {
        Capped { inner, sha: Sha256::new(), total: 0, line: 0, max_bytes, max_line }
    }

    /// SHA-256 (hex) of the bytes read so far.
    pub fn sha256_hex(self) -> String {
        self.sha.finalize().iter().map(|b| format!("{b:02x}")).collect()
    }
}

impl<R: Read> Read for Capped<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.sha.update(&buf[..n]);
        self.total += n as u64;
        if self.total > self.max_bytes {
            return Err(std::io::Error::new(
                std::io::ErrorKind::InvalidData,
                format!("the file is longer than {}, the most accepted", size(self.max_bytes)),
            ));
        }
        for &b in &buf[..n] {
            if b == b'\n' {
                self.line = 0;
            } else {
                self.line += 1;
                if self.line > self.max_line {
                    return Err(std::io::Error::new(
                        std::io::ErrorKind::InvalidData,
                        format!("a line is longer than {}, the most accepted", size(self.max_line as u64)),
                    ));
                }
            }
        }
        Ok(n)
    }
}

/// Open a regular file or a pipe for streaming through [`Capped`].
pub(crate) fn open_capped(
    path: &Path,
    max_bytes: u64,
    max_line: usize,
    what: &'static str,
) -> Result<Capped<std::fs::File>, InputError> {
    let (regular, len) = kind(path, what)?;
    let err = |message: String| InputError { what, path: path.display().to_string(), message };
    if regular && len > max_bytes {
        return Err(err(format!("is {} long; the most accepted is {}", size(len), size(max_bytes))));
    }
    let f = std::fs::File::open(path).map_err(|e| err(e.to_string()))?;
    Ok(Capped::new(f, max_bytes, max_line))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn devices_directories_loops_and_big_files_are_refused() {
        let e = read_capped(Path::new("/dev/zero"), 100, "scenario file").unwrap_err();
        assert!(e.message.contains("not a regular file"), "{e}");
        assert!(read_capped(Path::new("/"), 100, "x").unwrap_err().message.contains("directory"));
        let d = tempfile::tempdir().unwrap();
        let (a, b) = (d.path().join("a"), d.path().join("b"));
        std::os::unix::fs::symlink(&b, &a).unwrap();
        std::os::unix::fs::symlink(&a, &b).unwrap();
        let e = read_capped(&a, 100, "model file").unwrap_err();
        assert!(e.message.to_lowercase().contains("symbolic links"), "{e}");
        let f = d.path().join("f");
        std::fs::write(&f, vec![b'x'; 101]).unwrap();
        assert!(read_capped(&f, 100, "x").unwrap_err().message.contains("most accepted"));
        assert_eq!(read_capped(&f, 101, "x").unwrap().len(), 101);
        assert!(check_file(&f, 100, "x").is_err() && check_file(&f, 101, "x").is_ok());
        let e = read_capped(&d.path().join("nope"), 100, "x").unwrap_err();
        assert!(e.message.contains("no such file"), "{e}");
    }

    #[test]
    fn capped_reader_stops_on_long_lines_and_streams() {
        let mut r = Capped::new(std::io::repeat(b'0'), 1 << 20, 1000);
        let mut buf = vec![0; 4096];
        let e = loop {
            if let Err(e) = r.read(&mut buf) {
                break e;
            }
        };
        assert!(e.to_string().contains("line is longer"), "{e}");
        let mut r = Capped::new(std::io::repeat(b'\n'), 10_000, 1000);
        assert!(std::io::copy(&mut r, &mut std::io::sink()).unwrap_err().to_string().contains("longer than"));
    }
}
