//! Output directories that never lie: locked, cleared of an earlier run's files, written file by
//! file through temporary names, and marked complete only at the end.
//!
//! An [`OutDir`] is what every command writes into (`run`, `replay`, `paper`, `compare`, the
//! main job):
//! - **one writer**: opening takes an exclusive `flock` on `DIR/.ftauv.lock` (released by the
//!   kernel when the process ends, however it ends); a second process writing into the same
//!   directory is refused with [`OutputError::Busy`] instead of interleaving its rows;
//! - **no stale claims**: opening deletes what the previous run in this directory wrote (the
//!   files named by its `manifest.json`, or by `.ftauv-files`, the list an unfinished run leaves),
//!   its `failure.json`, and leftover temporary files; a user's own files are never touched; a
//!   directory that holds a result file (`summary.json`, ...) with neither list is refused
//!   ([`OutputError::Foreign`]): it was not written by this module and cannot be cleared safely;
//! - **no torn files**: each file is written to `.NAME.ftauv-tmp-PID.EXT` beside its final name
//!   and renamed into place only when complete ([`OutDir::put`]); its name is first appended to
//!   `.ftauv-files`, so that an interrupted run can be cleaned up by the next;
//! - **a completion marker**: [`OutDir::finish`] writes `manifest.json` last, listing every file
//!   with its size and SHA-256 and what produced it. A directory without `manifest.json` is not
//!   a result. [`OutDir::fail`] writes `failure.json` (the error) instead;
//! - **interruptions** ([`signals`]): on SIGINT, SIGTERM or SIGHUP the temporary files are
//!   removed, and so is every file the command wrote but what it needs to be resumed
//!   (`OutDir::keep_on_interrupt`); `failure.json` records the signal and lists what is left,
//!   and the process exits with 128 + the signal number; no rename can happen after that.

pub mod console;
pub mod signals;
mod names;
pub use names::{FAILURE, IN_PROGRESS, LOCK, MANIFEST};
use names::{failure_json, is_plain_rel};

use std::fs::File;
use std::io::{BufRead, Write};
use std::path::{Component, Path, PathBuf};
use std::sync::Mutex;

use serde::Serialize;

use crate::io::provenance::{GIT, sha256_hex};

const TMP_TAG: &str = ".ftauv-tmp-";
/// Result files of ftauv's commands: found without a manifest or an in-progress list, they
/// belong to a result this module did not write, and the directory is refused.
const FOREIGN_CLAIMS: [&str; 6] = ["summary.json", "summaries.json", "summary.md", "report.md", "compare.json", "replay.json"];

/// An output directory that cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum OutputError {
    /// Another process holds the directory's lock.
    #[error(
        "another ftauv process is writing into {0} (it holds {0}/.ftauv.lock): wait for it to finish or choose another --out"
    )]
    Busy(String),
    /// The path exists and is not a directory.
    #[error("output path {0} exists and is not a directory")]
    NotADirectory(String),
    /// An I/O error.
    #[error("{what} {path}: {source}")]
    Io {
        /// What was being done.
        what: &'static str,
        /// The path.
        path: String,
        /// The cause.
        source: std::io::Error,
    },
    /// The directory holds a result without a manifest (an older ftauv's, or another tool's).
    #[error(
        "{0} holds a result that has no manifest.json ({1}: from an older ftauv or another tool); it is neither trusted nor overwritten: remove it or choose another --out"
    )]
    Foreign(String, String),
    /// A file name that would leave the directory.
    #[error("output file name {0} must be a relative path inside the output directory")]
    BadName(String),
    /// The manifest could not be serialised.
    #[error("cannot write the manifest: {0}")]
    Manifest(#[from] serde_json::Error),
}

/// A finished directory that does not check out against its `manifest.json` ([`verify`]).
#[derive(Debug, thiserror::Error)]
pub enum VerifyError {
    /// No manifest (as a regular file).
    #[error("{0} has no {MANIFEST} (as a regular file): it is not a complete result")]
    NoManifest(String),
    /// The manifest cannot be read or parsed.
    #[error("{0}")]
    Unreadable(String),
    /// The manifest does not say complete.
    #[error("{0}/{MANIFEST} does not say complete")]
    Incomplete(String),
    /// An entry that names no regular file inside the directory.
    #[error("{0}")]
    BadEntry(String),
    /// A file whose size or SHA-256 differs from the manifest's.
    #[error("{0}/{1} does not match the manifest{2}")]
    Mismatch(String, String, &'static str),
}

fn io<'a>(what: &'static str, path: &'a Path) -> impl FnOnce(std::io::Error) -> OutputError + 'a {
    move |source| OutputError::Io { what, path: path.display().to_string(), source }
}

/// A relative path made only of normal components (no `..`, no root).
fn checked_rel(rel: &Path) -> Result<&Path, OutputError> {
    if !is_plain_rel(rel) {
        return Err(OutputError::BadName(rel.display().to_string()));
    }
    Ok(rel)
}

/// One line of `manifest.json`.
#[derive(Clone, Debug, Serialize, serde::Deserialize)]
pub struct ManifestEntry {
    /// Path relative to the directory, `/`-separated.
    pub path: String,
    /// Size in bytes.
    pub bytes: u64,
    /// SHA-256 of the content (hex).
    pub sha256: String,
}

#[derive(Serialize, serde::Deserialize)]
struct Manifest {
    complete: bool,
    version: String,
    git: String,
    command: String,
    files: Vec<ManifestEntry>,
}

/// A locked output directory (see the module docs).
pub struct OutDir {
    root: PathBuf,
    _lock: File,
    written: Mutex<Vec<String>>,
    closed: bool,
}

impl OutDir {
    /// Create (if needed) and lock `root`, and clear what an earlier run left there.
    pub fn open(root: &Path) -> Result<OutDir, OutputError> {
        Self::open_keeping(root, &[])
    }

    /// As [`OutDir::open`], but the earlier run's files named in `keep` (relative paths; one
    /// ending in `/` keeps everything under it) stay: what a resumed command continues (a
    /// sweep's `runs.csv` and its logs).
    pub(crate) fn open_keeping(root: &Path, keep: &[&str]) -> Result<OutDir, OutputError> {
        if root.exists() && !root.is_dir() {
            return Err(OutputError::NotADirectory(root.display().to_string()));
        }
        std::fs::create_dir_all(root).map_err(io("cannot create output directory", root))?;
        let lock_path = root.join(LOCK);
        let lock =
            File::options().create(true).truncate(false).write(true).open(&lock_path).map_err(io("cannot open", &lock_path))?;
        match lock.try_lock() {
            Ok(()) => {}
            Err(std::fs::TryLockError::WouldBlock) => return Err(OutputError::Busy(root.display().to_string())),
            Err(std::fs::TryLockError::Error(e)) => return Err(io("cannot lock", &lock_path)(e)),
        }
        let dir = OutDir { root: root.to_path_buf(), _lock: lock, written: Mutex::new(vec![]), closed: false };
        dir.clear_stale(keep)?;
        signals::register(&dir.root);
        Ok(dir)
    }

    /// The directory.
    pub fn root(&self) -> &Path {
        &self.root
    }

    /// What an interruption leaves here (relative paths; one ending in `/` keeps everything
    /// under it): what a resumed command continues. By default nothing: on a signal every file
    /// this command wrote is removed ([`signals`]).
    pub(crate) fn keep_on_interrupt(&self, keep: Vec<String>) {
        signals::keep(&self.root, keep);
    }

    /// The files an earlier run in this directory wrote: from its manifest and its in-progress list.
    fn earlier_files(&self) -> Vec<String> {
        let mut names = vec![];
        let manifest = self.root.join(MANIFEST);
        if let Ok(bytes) = crate::io::input::read_capped(&manifest, 64 << 20, "manifest")
            && let Ok(m) = serde_json::from_slice::<Manifest>(&bytes)
        {
            names.extend(m.files.into_iter().map(|f| f.path));
        }
        if let Ok(f) = File::open(self.root.join(IN_PROGRESS)) {
            names.extend(std::io::BufReader::new(f).lines().map_while(Result::ok));
        }
        names
    }

    fn clear_stale(&self, keep: &[&str]) -> Result<(), OutputError> {
        // a result this module did not write (an older ftauv, another tool): neither trusted
        // nor deleted
        if !self.root.join(MANIFEST).exists()
            && !self.root.join(IN_PROGRESS).exists()
            && let Some(claim) = FOREIGN_CLAIMS.iter().find(|n| self.root.join(n).exists())
        {
            return Err(OutputError::Foreign(self.root.display().to_string(), claim.to_string()));
        }
        let mut dirs = vec![self.root.clone()];
        for name in self.earlier_files() {
            if signals::kept(keep, &name) {
                continue;
            }
            let Ok(rel) = checked_rel(Path::new(&name)) else { continue };
            let p = self.root.join(rel);
            if p.symlink_metadata().is_ok_and(|m| m.is_file()) {
                std::fs::remove_file(&p).map_err(io("cannot remove the earlier run's", &p))?;
            }
            if let Some(d) = p.parent()
                && !dirs.iter().any(|x| x == d)
            {
                dirs.push(d.to_path_buf());
            }
        }
        // temporary files of an interrupted run
        for d in &dirs {
            let Ok(entries) = std::fs::read_dir(d) else { continue };
            for e in entries.flatten() {
                let n = e.file_name();
                let n = n.to_string_lossy();
                if n.starts_with('.') && n.contains(TMP_TAG) {
                    let _ = std::fs::remove_file(e.path());
                }
            }
        }
        for name in [MANIFEST, FAILURE, IN_PROGRESS] {
            let p = self.root.join(name);
            if p.exists() {
                std::fs::remove_file(&p).map_err(io("cannot remove the earlier run's", &p))?;
            }
        }
        Ok(())
    }

    /// Write the file `rel` (relative to the directory; parents are created): `write` is given a
    /// temporary path beside it with the same extension, and the file is renamed into place only
    /// if `write` succeeds.
    pub fn put<E: From<OutputError>>(
        &self,
        rel: impl AsRef<Path>,
        write: impl FnOnce(&Path) -> Result<(), E>,
    ) -> Result<(), E> {
        let rel = checked_rel(rel.as_ref())?;
        let target = self.root.join(rel);
        let parent = target.parent().unwrap_or(&self.root).to_path_buf();
        std::fs::create_dir_all(&parent).map_err(io("cannot create directory", &parent))?;
        let name = rel.to_string_lossy().replace('\\', "/");
        self.note(&name)?;
        let stem = target.file_stem().map(|s| s.to_string_lossy().into_owned()).unwrap_or_default();
        let ext = target.extension().map(|e| format!(".{}", e.to_string_lossy())).unwrap_or_default();
        let tmp = parent.join(format!(".{stem}{TMP_TAG}{}{ext}", std::process::id()));
        signals::track(&tmp);
        let r = write(&tmp)
            .and_then(|()| signals::commit(&tmp, &target).map_err(|e| E::from(io("cannot rename into", &target)(e))));
        if r.is_err() {
            signals::abandon(&tmp);
        }
        r
    }

    /// Write `bytes` to `rel` ([`OutDir::put`]).
    pub fn put_bytes(&self, rel: impl AsRef<Path>, bytes: &[u8]) -> Result<(), OutputError> {
        self.put(rel, |p| {
            let mut f = File::create(p).map_err(io("cannot write", p))?;
            f.write_all(bytes).map_err(io("cannot write", p))?;
            Ok(())
        })
    }

    /// Open `rel` for appending (created if missing), recorded in the in-progress list: a file
    /// that grows as the command runs (a sweep's `runs.csv`), written in place rather than
    /// renamed into place; `manifest.json` lists it with its final size and hash.
    pub fn append(&self, rel: impl AsRef<Path>) -> Result<File, OutputError> {
        let rel = checked_rel(rel.as_ref())?;
        self.note(&rel.to_string_lossy().replace('\\', "/"))?;
        let p = self.root.join(rel);
        File::options().create(true).append(true).open(&p).map_err(io("cannot open", &p))
    }

    /// Record `name` in the in-progress list before it is written.
    fn note(&self, name: &str) -> Result<(), OutputError> {
        let mut w = self.written.lock().unwrap_or_else(|e| e.into_inner());
        if !w.iter().any(|x| x == name) {
            let p = self.root.join(IN_PROGRESS);
            let mut f = File::options().create(true).append(true).open(&p).map_err(io("cannot write", &p))?;
            writeln!(f, "{name}").map_err(io("cannot write", &p))?;
            w.push(name.to_string());
        }
        Ok(())
    }

    /// Mark the directory complete: `manifest.json` (every file written, with its size and
    /// SHA-256, and what produced it) is written last.
    pub fn finish(mut self) -> Result<(), OutputError> {
        let names = std::mem::take(&mut *self.written.lock().unwrap_or_else(|e| e.into_inner()));
        let mut files = vec![];
        for name in names {
            let p = self.root.join(&name);
            let bytes = std::fs::read(&p).map_err(io("cannot read back", &p))?;
            files.push(ManifestEntry { path: name, bytes: bytes.len() as u64, sha256: sha256_hex(&bytes) });
        }
        let m = Manifest {
            complete: true,
            version: env!("CARGO_PKG_VERSION").into(),
            git: GIT.into(),
            command: crate::io::provenance::command_line(),
            files,
        };
        let json = serde_json::to_string_pretty(&m)? + "\n";
        self.put_bytes(MANIFEST, json.as_bytes())?;
        // the manifest lists everything: the in-progress list is no longer needed
        let _ = std::fs::remove_file(self.root.join(IN_PROGRESS));
        self.closed = true;
        Ok(())
    }

    /// Record a failure: `failure.json` with the error and what produced it; no manifest. The
    /// files written so far stay (a failed run's trajectory up to the failure, for instance).
    pub fn fail(mut self, error: &str, details: serde_json::Value) -> Result<(), OutputError> {
        self.put_failure(Path::new(""), error, details)?;
        self.closed = true;
        Ok(())
    }

    /// Write `sub/failure.json` (a failed run inside a study's directory; the directory itself
    /// with `""`).
    pub(crate) fn put_failure(&self, sub: &Path, error: &str, details: serde_json::Value) -> Result<(), OutputError> {
        self.put_bytes(sub.join(FAILURE), failure_json("failed", error, details).as_bytes())
    }
}


impl Drop for OutDir {
    /// A directory dropped without [`OutDir::finish`] or [`OutDir::fail`] (an error returned
    /// early, or a library caller's stop such as a `KeyboardInterrupt` in Python) is treated as
    /// an interrupted one: every file the command wrote is removed but what it registered to be
    /// resumed (`OutDir::keep_on_interrupt`), and `failure.json` ("incomplete") lists what is
    /// left: nothing that stops before the end is left unmarked or reads as a result.
    fn drop(&mut self) {
        if !self.closed {
            let (left, removed) = signals::clear_interrupted(&self.root, &signals::keep_of(&self.root));
            let json = failure_json(
                "incomplete",
                "the command stopped before it finished (see its error message)",
                serde_json::json!({ "removed_files": removed, "left": left }),
            );
            let _ = self.put_bytes(FAILURE, json.as_bytes());
        }
        signals::unregister(&self.root);
    }
}

/// The most bytes a `manifest.json` may have when it is read back.
const MAX_MANIFEST_BYTES: u64 = 64 << 20;

/// Check a finished directory: `manifest.json` exists and every file it lists is a regular file
/// inside the directory (not a link, a device or a path that leaves it) with the recorded size
/// and SHA-256; a size that differs is found before the file is read. Returns the entries.
pub fn verify(root: &Path) -> Result<Vec<ManifestEntry>, VerifyError> {
    let path = root.join(MANIFEST);
    let shown_root = root.display().to_string();
    if !path.symlink_metadata().is_ok_and(|m| m.is_file()) {
        return Err(VerifyError::NoManifest(shown_root));
    }
    let bytes =
        crate::io::input::read_capped(&path, MAX_MANIFEST_BYTES, "manifest").map_err(|e| VerifyError::Unreadable(e.to_string()))?;
    let m: Manifest =
        serde_json::from_slice(&bytes).map_err(|e| VerifyError::Unreadable(format!("{}: {e}", path.display())))?;
    if !m.complete {
        return Err(VerifyError::Incomplete(shown_root));
    }
    for f in &m.files {
        let rel = checked_rel(Path::new(&f.path)).map_err(|_| {
            VerifyError::BadEntry(format!(
                "{}/{MANIFEST} lists `{}`, which is not a path inside the directory",
                root.display(),
                crate::io::input::shown(&f.path)
            ))
        })?;
        let p = root.join(rel);
        let meta = p.symlink_metadata().map_err(|e| VerifyError::BadEntry(format!("{}: {e}", p.display())))?;
        if !meta.is_file() {
            return Err(VerifyError::BadEntry(format!(
                "{} is not a regular file (a link, a directory or a device)",
                p.display()
            )));
        }
        if meta.len() != f.bytes {
            return Err(VerifyError::Mismatch(shown_root, f.path.clone(), " (its size)"));
        }
        let b = std::fs::read(&p).map_err(|e| VerifyError::BadEntry(format!("{}: {e}", p.display())))?;
        if !(b.len() as u64 == f.bytes && sha256_hex(&b) == f.sha256) {
            return Err(VerifyError::Mismatch(shown_root, f.path.clone(), ""));
        }
    }
    Ok(m.files)
}

/// `p` as the file system resolves it, whether or not it exists yet: absolute, with the
/// symbolic links of its longest existing ancestor resolved and `.` and `..` after it applied.
pub fn resolved(p: &Path) -> PathBuf {
    let abs = std::path::absolute(p).unwrap_or_else(|_| p.to_path_buf());
    let mut out = PathBuf::new();
    for c in abs.components() {
        match c {
            Component::Prefix(_) | Component::RootDir => out.push(c),
            Component::CurDir => {}
            // `out` has no symbolic link left where it exists: its parent is the real one
            Component::ParentDir => {
                out.pop();
            }
            Component::Normal(n) => {
                out.push(n);
                if let Ok(real) = out.canonicalize() {
                    out = real;
                }
            }
        }
    }
    out
}

/// Whether the directories `a` and `b` are the same or one holds the other (after
/// [`resolved`]): an output directory must never be its command's input directory, inside it,
/// or around it, or clearing and writing it would touch the input.
pub fn nested(a: &Path, b: &Path) -> bool {
    let (a, b) = (resolved(a), resolved(b));
    a.starts_with(&b) || b.starts_with(&a)
}
