//! What happens on SIGINT, SIGTERM and SIGHUP while outputs are being written.
//!
//! [`install`] (called once by the command line) starts a thread that waits for those signals.
//! On one it first lets a command that stops gracefully ([`Grace`]: a sweep, `render`) finish
//! what is in flight, then takes the lock that guards every temporary file and every rename into
//! place (so none can be started or renamed afterwards), removes the temporary files in flight,
//! and in every open output directory applies **the rule for interrupted outputs**: every file the
//! interrupted command wrote there (its `.ftauv-files` list) is removed, except what the command
//! registered as needed to resume it (`super::OutDir::keep_on_interrupt`: a sweep's
//! `sweep.json`, `runs.csv`, `runs.digest` and the logs of the draws whose rows are all in
//! `runs.csv`); `failure.json` ("interrupted", the signal) lists what is left and says that it
//! belongs to the interrupted run. The process exits with 128 + the signal number. So after a
//! signal nothing in the directory reads as a result: no `manifest.json`, no `summary.json`, no
//! video, no report. Without [`install`] (a library user) the default actions apply; the
//! directories then simply lack `manifest.json`, which is what marks a result complete.

use std::path::{Path, PathBuf};
use std::sync::Mutex;

struct State {
    /// Temporary files being written.
    temps: Vec<PathBuf>,
    /// Open output directories, each with what an interruption leaves there (relative paths;
    /// one ending in `/` keeps everything under it).
    roots: Vec<(PathBuf, Vec<String>)>,
}

static STATE: Mutex<State> = Mutex::new(State { temps: vec![], roots: vec![] });

/// A graceful stop: on a signal, `stop` is set and the handler waits (up to `GRACE_S`) for the
/// work in flight to be drained ([`Grace::drained`]) before it does the rest.
pub struct Grace {
    stop: std::sync::atomic::AtomicBool,
    drained: Mutex<bool>,
    cv: std::sync::Condvar,
}

/// The longest the handler waits for a graceful stop (s).
pub(crate) const GRACE_S: u64 = 60;

static GRACE: Mutex<Option<std::sync::Arc<Grace>>> = Mutex::new(None);

impl Grace {
    /// Register a graceful stop for this process (a sweep: finished rows are written before the
    /// process exits). Without [`install`] no signal ever sets it.
    pub fn register() -> std::sync::Arc<Grace> {
        let g = std::sync::Arc::new(Grace {
            stop: std::sync::atomic::AtomicBool::new(false),
            drained: Mutex::new(false),
            cv: std::sync::Condvar::new(),
        });
        *GRACE.lock().unwrap_or_else(|e| e.into_inner()) = Some(g.clone());
        g
    }

    /// The flag a signal sets.
    pub fn stop_flag(&self) -> &std::sync::atomic::AtomicBool {
        &self.stop
    }

    /// The work in flight is written: let the handler finish (it exits the process).
    pub fn drained(&self) {
        *self.drained.lock().unwrap_or_else(|e| e.into_inner()) = true;
        self.cv.notify_all();
    }

    /// Leave the graceful mode (the work that can stop early is done): from now on a signal is
    /// handled at once, as for any command. Returns `true` if a signal has already asked to stop:
    /// the caller then stops and calls [`Grace::drained`].
    pub fn leave(&self) -> bool {
        let mut d = self.drained.lock().unwrap_or_else(|e| e.into_inner());
        if self.stop.load(std::sync::atomic::Ordering::SeqCst) {
            return true;
        }
        *d = true;
        *GRACE.lock().unwrap_or_else(|e| e.into_inner()) = None;
        false
    }

    fn wait(&self) {
        // the flag is set under the same lock as `leave` reads it: either `leave` sees it, or the
        // handler sees the work already left the graceful mode
        let g = self.drained.lock().unwrap_or_else(|e| e.into_inner());
        self.stop.store(true, std::sync::atomic::Ordering::SeqCst);
        let _ = self.cv.wait_timeout_while(g, std::time::Duration::from_secs(GRACE_S), |d| !*d);
    }
}

fn state() -> std::sync::MutexGuard<'static, State> {
    STATE.lock().unwrap_or_else(|e| e.into_inner())
}

pub(super) fn register(root: &Path) {
    state().roots.push((root.to_path_buf(), vec![]));
}

pub(super) fn unregister(root: &Path) {
    let mut s = state();
    if let Some(i) = s.roots.iter().position(|(r, _)| r == root) {
        s.roots.remove(i);
    }
}

/// What an interruption leaves in `root` (see the module docs).
pub(super) fn keep(root: &Path, keep: Vec<String>) {
    if let Some((_, k)) = state().roots.iter_mut().find(|(r, _)| r == root) {
        *k = keep;
    }
}

/// What an interruption leaves in `root` (empty if it is not open).
pub(super) fn keep_of(root: &Path) -> Vec<String> {
    state().roots.iter().find(|(r, _)| r == root).map(|(_, k)| k.clone()).unwrap_or_default()
}

/// Whether `name` (a relative path) is kept by `keep`.
pub(super) fn kept(keep: &[impl AsRef<str>], name: &str) -> bool {
    keep.iter().map(AsRef::as_ref).any(|k| k == name || (k.ends_with('/') && name.starts_with(k)))
}

/// Apply the rule for interrupted outputs to `root` (the module docs): remove every file of the
/// in-progress list that `keep` does not keep (and the directories that leaves empty); returns
/// the kept files that are there.
pub(super) fn clear_interrupted(root: &Path, keep: &[String]) -> (Vec<String>, usize) {
    let list = std::fs::read_to_string(root.join(super::names::IN_PROGRESS)).unwrap_or_default();
    let (mut left, mut removed) = (vec![], 0);
    for name in list.lines() {
        let rel = Path::new(name);
        if !super::names::is_plain_rel(rel) {
            continue;
        }
        let p = root.join(rel);
        if !p.symlink_metadata().is_ok_and(|m| m.is_file()) {
            continue;
        }
        if kept(keep, name) {
            left.push(name.to_string());
        } else if std::fs::remove_file(&p).is_ok() {
            removed += 1;
            // the directories it leaves empty (frames/, a study's run directories)
            let mut d = p.parent();
            while let Some(dir) = d.filter(|d| *d != root && d.starts_with(root)) {
                if std::fs::remove_dir(dir).is_err() {
                    break;
                }
                d = dir.parent();
            }
        }
    }
    left.sort();
    left.dedup();
    (left, removed)
}

/// Record a temporary file before it is created (once a signal is being handled this waits until
/// the process exits, so no temporary file is started after the handler removed the others).
pub(super) fn track(tmp: &Path) {
    state().temps.push(tmp.to_path_buf());
}

/// Rename `tmp` to `target` under the lock (no rename once a signal is being handled).
pub(super) fn commit(tmp: &Path, target: &Path) -> std::io::Result<()> {
    let mut s = state();
    let r = std::fs::rename(tmp, target);
    s.temps.retain(|t| t != tmp);
    r
}

/// Forget and remove a temporary file whose writing failed.
pub(super) fn abandon(tmp: &Path) {
    let mut s = state();
    let _ = std::fs::remove_file(tmp);
    s.temps.retain(|t| t != tmp);
}

/// Handle SIGINT, SIGTERM and SIGHUP as described in the module docs.
pub fn install() -> std::io::Result<()> {
    use signal_hook::consts::{SIGHUP, SIGINT, SIGTERM};
    let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM, SIGHUP])?;
    std::thread::Builder::new().name("ftauv-signals".into()).spawn(move || {
        if let Some(sig) = signals.forever().next() {
            let grace = GRACE.lock().unwrap_or_else(|e| e.into_inner()).clone();
            if let Some(g) = grace {
                g.wait();
            }
            // held until the process exits: no file is renamed into place after this point
            let s = state();
            for t in &s.temps {
                let _ = std::fs::remove_file(t);
            }
            let name = match sig {
                SIGINT => "SIGINT",
                SIGTERM => "SIGTERM",
                _ => "SIGHUP",
            };
            for (r, keep) in &s.roots {
                let (left, removed) = clear_interrupted(r, keep);
                let json = super::names::failure_json(
                    "interrupted",
                    &format!("interrupted by {name} before the command finished"),
                    serde_json::json!({
                        "signal": sig,
                        "removed_files": removed,
                        "left": left,
                        "note": if left.is_empty() {
                            "every file the interrupted command wrote was removed"
                        } else {
                            "the files in `left` belong to the interrupted command: what `--resume` continues (their rows are verified then); they are not a result"
                        },
                    }),
                );
                let _ = std::fs::write(r.join(super::names::FAILURE), json);
                crate::errln!("interrupted by {name}: {} is incomplete (no {})", r.display(), super::names::MANIFEST);
            }
            std::process::exit(128 + sig);
        }
    })?;
    Ok(())
}
