//! The files an MJCF model makes MuJoCo read, checked before MuJoCo opens any of them.
//!
//! `mj_loadXML` reads the model and every file it names (`<include file=..>`, `<mesh file=..>`,
//! `<texture file=.. fileright=..>`, `<hfield>`, `<skin>`) by path, with no size limit: a model
//! that names `/dev/zero` would never load. [`model_files`] finds every `file*="..."` attribute
//! (resolved against the model's directory and its `meshdir`, `texturedir` or `assetdir`),
//! follows included XML files, and checks each existing one with [`check_file`]: a regular file
//! of at most [`MAX_MODEL_BYTES`]. Files that do not exist are left to MuJoCo, whose message
//! names them.

use std::path::{Path, PathBuf};

use super::files::{InputError, MAX_MODEL_BYTES, check_file, read_text};

/// How deeply includes may nest.
const MAX_DEPTH: usize = 8;

/// The values of the attributes whose name starts with `prefix` (e.g. `file`, `fileright`).
fn attributes<'a>(xml: &'a str, prefix: &str) -> Vec<(&'a str, &'a str)> {
    let mut out = vec![];
    let b = xml.as_bytes();
    let mut from = 0;
    while let Some(i) = xml[from..].find(prefix).map(|i| i + from) {
        from = i + prefix.len();
        if i == 0 || !b[i - 1].is_ascii_whitespace() {
            continue;
        }
        let name_end = i + xml[i..].bytes().take_while(|c| c.is_ascii_alphanumeric() || *c == b'_').count();
        let rest = xml[name_end..].trim_start();
        let Some(rest) = rest.strip_prefix('=') else { continue };
        let rest = rest.trim_start();
        let Some(q) = rest.chars().next().filter(|c| *c == '"' || *c == '\'') else { continue };
        if let Some(end) = rest[1..].find(q) {
            out.push((&xml[i..name_end], &rest[1..1 + end]));
        }
    }
    out
}

/// The model file and every existing file it makes MuJoCo read, each checked; in the order met.
pub(crate) fn model_files(path: &Path) -> Result<Vec<PathBuf>, InputError> {
    let mut seen = vec![];
    visit(path, 0, &mut seen)?;
    Ok(seen)
}

fn visit(path: &Path, depth: usize, seen: &mut Vec<PathBuf>) -> Result<(), InputError> {
    let what = if depth == 0 { "model file" } else { "file included by the model" };
    check_file(path, MAX_MODEL_BYTES, what)?;
    let canonical = path.canonicalize().unwrap_or_else(|_| path.to_path_buf());
    if seen.contains(&canonical) {
        return Ok(());
    }
    seen.push(canonical);
    if depth > 0 && path.extension().is_none_or(|e| !e.eq_ignore_ascii_case("xml")) {
        return Ok(());
    }
    if depth > MAX_DEPTH {
        return Err(InputError {
            what,
            path: path.display().to_string(),
            message: format!("includes nest more than {MAX_DEPTH} deep"),
        });
    }
    let xml = read_text(path, MAX_MODEL_BYTES, what)?;
    let dir = path.parent().unwrap_or(Path::new("."));
    let mut bases = vec![dir.to_path_buf()];
    for (name, v) in
        attributes(&xml, "meshdir").into_iter().chain(attributes(&xml, "texturedir")).chain(attributes(&xml, "assetdir"))
    {
        if matches!(name, "meshdir" | "texturedir" | "assetdir") {
            bases.push(dir.join(v));
        }
    }
    for (_, f) in attributes(&xml, "file") {
        for base in &bases {
            let p = base.join(f);
            if p.symlink_metadata().is_ok() {
                visit(&p, depth + 1, seen)?;
                break;
            }
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn finds_and_checks_named_files() {
        let x = r#"<mujoco><compiler meshdir="m"/><include file="a.xml"/><mesh  file = 'b.stl'/><texture fileright="c.png"/><geom profile="x"/></mujoco>"#;
        let names: Vec<_> = attributes(x, "file").into_iter().map(|(_, v)| v).collect();
        assert_eq!(names, ["a.xml", "b.stl", "c.png"]);
        let d = tempfile::tempdir().unwrap();
        let main = d.path().join("main.xml");
        std::fs::write(&main, r#"<mujoco><include file="inc.xml"/></mujoco>"#).unwrap();
        std::fs::write(d.path().join("inc.xml"), r#"<mujocoinclude><mesh file="/dev/zero"/></mujocoinclude>"#).unwrap();
        let e = model_files(&main).unwrap_err();
        assert!(e.path == "/dev/zero" && e.message.contains("not a regular file"), "{e}");
        std::fs::write(d.path().join("inc.xml"), r#"<mujocoinclude><include file="main.xml"/></mujocoinclude>"#).unwrap();
        assert_eq!(model_files(&main).unwrap().len(), 2);
    }
}
