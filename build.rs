//! Build script: records the git commit for provenance and, with the `mujoco` feature, generates
//! the MuJoCo 2.2 bindings from Debian's `libmujoco-dev` headers (bindgen, libclang) and links
//! `libmujoco`.
//!
//! Search paths can be overridden with `MUJOCO_INCLUDE_DIR` (the directory holding `mujoco/`)
//! and `MUJOCO_LIB_DIR`.

use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    // GIT_OPTIONAL_LOCKS=0: `git status` must not refresh (rewrite) .git/index, which this script
    // watches: a rewrite would make every later cargo call (the wheel's build, the next test run)
    // run this script again and recompile the crate
    let out = Command::new("git").args(args).env("GIT_OPTIONAL_LOCKS", "0").output().ok()?;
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

#[cfg(feature = "mujoco")]
mod mujoco {
    use std::path::PathBuf;

    const INSTALL: &str = "install Debian's MuJoCo 2.2 development files and libclang:\n\n    \
        apt-get install -y libmujoco-dev libclang-dev\n\n  \
        (or set MUJOCO_INCLUDE_DIR / MUJOCO_LIB_DIR), or build without the MuJoCo plant: \
        cargo build --no-default-features";

    fn fail(what: &str) -> ! {
        eprintln!("\nerror: {what}\n  To build ftauv with its MuJoCo plant, {INSTALL}\n");
        // exit rather than panic: cargo shows this message without a backtrace
        std::process::exit(1)
    }

    fn include_dir() -> PathBuf {
        println!("cargo:rerun-if-env-changed=MUJOCO_INCLUDE_DIR");
        let candidates: Vec<PathBuf> = match std::env::var_os("MUJOCO_INCLUDE_DIR") {
            Some(d) => vec![PathBuf::from(d)],
            None => vec!["/usr/include".into(), "/usr/local/include".into()],
        };
        let shown: Vec<String> = candidates.iter().map(|d| d.display().to_string()).collect();
        candidates
            .into_iter()
            .find(|d| d.join("mujoco/mujoco.h").exists())
            .unwrap_or_else(|| fail(&format!("MuJoCo headers (mujoco/mujoco.h) not found in {}", shown.join(" or "))))
    }

    fn lib_dir() -> PathBuf {
        println!("cargo:rerun-if-env-changed=MUJOCO_LIB_DIR");
        let arch = std::env::var("CARGO_CFG_TARGET_ARCH").unwrap_or_default();
        let multiarch = format!("/usr/lib/{arch}-linux-gnu");
        let candidates: Vec<PathBuf> = match std::env::var_os("MUJOCO_LIB_DIR") {
            Some(d) => vec![PathBuf::from(d)],
            None => vec![multiarch.into(), "/usr/lib".into(), "/usr/local/lib".into()],
        };
        let shown: Vec<String> = candidates.iter().map(|d| d.display().to_string()).collect();
        candidates
            .into_iter()
            .find(|d| d.join("libmujoco.so").exists())
            .unwrap_or_else(|| fail(&format!("the MuJoCo library (libmujoco.so) was not found in {}", shown.join(" or "))))
    }

    pub fn build() {
        let inc = include_dir();
        let lib = lib_dir();
        let header = inc.join("mujoco/mujoco.h");
        println!("cargo:rerun-if-changed={}", header.display());
        println!("cargo:rustc-link-search=native={}", lib.display());
        println!("cargo:rustc-link-lib=dylib=mujoco");

        let builder = bindgen::Builder::default()
            .header(header.to_string_lossy())
            .clang_arg(format!("-I{}", inc.display()))
            .allowlist_function("mj[uvr]?_.*")
            .allowlist_type("mj.*")
            .allowlist_var("mj.*")
            .layout_tests(false)
            .derive_default(true)
            .generate_comments(false)
            .override_abi(bindgen::Abi::CUnwind, ".*");
        // bindgen panics when it cannot load libclang; turn that into the same advice
        let generated = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| builder.generate()));
        let bindings = match generated {
            Ok(Ok(b)) => b,
            Ok(Err(e)) => fail(&format!("bindgen could not process {}: {e}", header.display())),
            Err(_) => fail("bindgen could not run libclang (is libclang-dev installed?)"),
        };
        let out = PathBuf::from(std::env::var("OUT_DIR").expect("cargo sets OUT_DIR"));
        bindings.write_to_file(out.join("mujoco_bindings.rs")).expect("write bindings");
    }
}

fn main() {
    println!("cargo:rerun-if-changed=build.rs");
    record_git();
    #[cfg(feature = "mujoco")]
    mujoco::build();
}
