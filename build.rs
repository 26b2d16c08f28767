//! Build script: records the git commit for provenance and, with the `mujoco` feature, generates
//! the MuJoCo 2.2 bindings from Debian's `libmujoco-dev` headers and links `libmujoco`.

use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git").args(args).output().ok()?;
    out.status.success().then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn record_git() {
    for p in [".git/HEAD", ".git/index", ".git/refs/heads"] {
        if std::path::Path::new(p).exists() {
            println!("cargo:rerun-if-changed={p}");
        }
    }
    let commit = git(&["rev-parse", "--short=12", "HEAD"]).unwrap_or_else(|| "unknown".into());
    let dirty = git(&["status", "--porcelain", "--untracked-files=no"]).is_some_and(|s| !s.is_empty());
    println!("cargo:rustc-env=FTAUV_GIT={commit}{}", if dirty { "-dirty" } else { "" });
}

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    record_git();
}
