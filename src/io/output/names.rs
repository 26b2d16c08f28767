//! The names every output directory holds (its lock, its list of files in progress, its
//! manifest, its failure record), and the content of `failure.json`.

use std::path::{Component, Path};

use crate::io::provenance::GIT;

/// The lock file (never deleted: a lock must stay on one inode).
pub const LOCK: &str = ".ftauv.lock";
/// The list of files an unfinished run has written or started.
pub const IN_PROGRESS: &str = ".ftauv-files";
/// The completion marker.
pub const MANIFEST: &str = "manifest.json";
/// The record of a failed or interrupted run.
pub const FAILURE: &str = "failure.json";

/// Whether `rel` is a relative path made only of normal components (no `..`, no root).
pub(crate) fn is_plain_rel(rel: &Path) -> bool {
    !rel.as_os_str().is_empty() && rel.components().all(|c| matches!(c, Component::Normal(_)))
}

/// The content of `failure.json`.
pub(crate) fn failure_json(status: &str, error: &str, details: serde_json::Value) -> String {
    let v = serde_json::json!({
        "complete": false,
        "status": status,
        "error": error,
        "details": details,
        "version": env!("CARGO_PKG_VERSION"),
        "git": GIT,
        "command": crate::io::provenance::command_line(),
    });
    serde_json::to_string_pretty(&v).unwrap_or_default() + "\n"
}
