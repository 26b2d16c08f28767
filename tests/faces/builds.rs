//! One build of each dependency for the tests, the wheel and the docs: the features cargo
//! resolves for a package shared by two of these builds are the same in both, so the wheel's
//! build reuses the crate and the dependencies `cargo test --release` compiled, and `cargo doc`
//! reuses the metadata of the no-MuJoCo `cargo check --tests` (`scripts/test.sh`). A new
//! dependency or dev-dependency that turns on another feature of a shared package breaks this
//! silently (CI compiles the crate again, about a minute); this test names the package and the
//! two feature sets, and `Cargo.toml` / `python/Cargo.toml` say how the features are spelled.

use std::collections::BTreeMap;
use std::process::Command;

/// Package (name and version) -> the features cargo resolves for it, for the packages
/// `cargo tree -p <package> -e <edges>` lists (host platform).
fn features(package: &str, edges: &str) -> BTreeMap<String, String> {
    let o = Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
        .args(["tree", "--locked", "-p", package, "-e", edges, "-f", "{p}|{f}", "--prefix", "none"])
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("cargo runs");
    assert!(o.status.success(), "cargo tree -p {package}: {}", String::from_utf8_lossy(&o.stderr));
    let mut m = BTreeMap::new();
    for line in String::from_utf8(o.stdout).unwrap().lines() {
        let line = line.trim_end_matches(" (*)");
        let Some((p, f)) = line.split_once('|') else { continue };
        // the package's name and version, without its path (a workspace member's)
        let p = p.split(" (").next().unwrap().to_string();
        m.insert(p, f.to_string());
    }
    m
}

fn differences(a: &BTreeMap<String, String>, b: &BTreeMap<String, String>) -> Vec<String> {
    a.iter()
        .filter_map(|(p, fa)| b.get(p).filter(|fb| *fb != fa).map(|fb| format!("{p}: [{fa}] against [{fb}]")))
        .collect()
}

#[test]
fn the_wheel_and_the_docs_reuse_the_tests_build_of_the_dependencies() {
    let tests = features("ftauv", "normal,dev");
    let library = features("ftauv", "normal");
    let wheel = features("ftauv-python", "normal");
    assert!(tests.len() > 50 && library.len() > 50 && wheel.len() > 50, "cargo tree listed too little");
    assert!(wheel.keys().any(|p| p.starts_with("ftauv ")), "the wheel's tree has no ftauv");
    let d = differences(&tests, &library);
    assert!(d.is_empty(), "the tests' dev-dependencies change features of the library's dependencies (cargo doc would check them again): {d:#?}");
    let d = differences(&tests, &wheel);
    assert!(d.is_empty(), "the wheel's build resolves other features than the tests' (it would compile the crate again): {d:#?}");
}
