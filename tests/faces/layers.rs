//! The import graph of `src/`, read from the code: every file-to-file import (`use crate::...`,
//! `crate::...` paths, `super::...`, `self::...`, and a `mod.rs` naming its own submodules), with
//! comments, string literals and `#[cfg(test)]` items left out (a doc link in a `//!` comment is
//! not an import). Two rules, both held here:
//!
//! 1. **No import circles** between files (Tarjan's strongly connected components over the file
//!    graph: every component is a single file).
//! 2. **No import runs up a layer**: each top-level folder of `src/` is a layer, ordered in
//!    [`LAYERS`]; a file may import its own layer or a lower one, never a higher one.
//!
//! `FTAUV_LAYERS_REPORT=1 cargo test --test layers -- --nocapture` prints the graph's figures.
//! The tests at the end show that each rule can fail: a deliberate upward import and a
//! deliberate circle, added to a copy of the graph, are caught.

use std::collections::{BTreeMap, BTreeSet};
use std::fs;
use std::path::{Path, PathBuf};

/// The layers, lowest first. A file in layer i may import files of layers 0..=i only.
/// `lib.rs` and `main.rs` (the crate root and the binary) sit above every layer.
const LAYERS: &[(&str, &str)] = &[
    // `base`, not `core`: a module named `core` would shadow the language's `core` crate in paths
    ("base", "math, powers, SIMD lanes, random streams, wrench, state, frames, integrator"),
    ("io", "input limits and strict parsing, atomic outputs, the console, provenance"),
    ("model", "vehicle, hydrodynamics, current, disturbance, plants, the MuJoCo bindings"),
    ("gnc", "sensors, reference, observers, controllers, actuation, schemes, feasibility"),
    ("sim", "scenario, scheme registry, runner, log, metrics, one experiment, lanes"),
    ("outputs", "report writers, tables, figures, HTML, video"),
    ("studies", "paper, compare, replay, sampling, noise, sweep"),
    ("cli", "the command line (binary-side face)"),
];

/// One source file: its module path (`["plant", "analytic"]`) and its code with comments,
/// strings and `#[cfg(test)]` items removed.
struct SourceFile {
    rel: String,
    module: Vec<String>,
    is_mod_file: bool,
    code: String,
}

fn src_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("src")
}

fn collect(dir: &Path, out: &mut Vec<PathBuf>) {
    let mut entries: Vec<_> = fs::read_dir(dir).unwrap().map(|e| e.unwrap().path()).collect();
    entries.sort();
    for p in entries {
        if p.is_dir() {
            collect(&p, out);
        } else if p.extension().is_some_and(|e| e == "rs") {
            out.push(p);
        }
    }
}

/// Removes comments, string and char literals (their contents could look like paths).
fn strip(src: &str) -> String {
    let b: Vec<char> = src.chars().collect();
    let mut out = String::with_capacity(src.len());
    let mut i = 0;
    while i < b.len() {
        let c = b[i];
        let next = b.get(i + 1).copied();
        if c == '/' && next == Some('/') {
            while i < b.len() && b[i] != '\n' {
                i += 1;
            }
        } else if c == '/' && next == Some('*') {
            let mut depth = 0;
            while i < b.len() {
                if b[i] == '/' && b.get(i + 1) == Some(&'*') {
                    depth += 1;
                    i += 2;
                } else if b[i] == '*' && b.get(i + 1) == Some(&'/') {
                    depth -= 1;
                    i += 2;
                    if depth == 0 {
                        break;
                    }
                } else {
                    i += 1;
                }
            }
            out.push(' ');
        } else if c == 'r' && (next == Some('"') || (next == Some('#') && is_raw_start(&b, i + 1)))
            && !(i > 0 && (b[i - 1].is_alphanumeric() || b[i - 1] == '_'))
        {
            // raw string r"..." / r#"..."#
            let mut j = i + 1;
            let mut hashes = 0;
            while b[j] == '#' {
                hashes += 1;
                j += 1;
            }
            j += 1; // the opening quote
            loop {
                if j >= b.len() {
                    break;
                }
                if b[j] == '"' && (0..hashes).all(|k| b.get(j + 1 + k) == Some(&'#')) {
                    j += 1 + hashes;
                    break;
                }
                j += 1;
            }
            out.push_str("\"\"");
            i = j;
        } else if c == '"' {
            i += 1;
            while i < b.len() && b[i] != '"' {
                if b[i] == '\\' {
                    i += 1;
                }
                i += 1;
            }
            i += 1;
            out.push_str("\"\"");
        } else if c == '\'' {
            // a char literal ('a', '\n', '\u{..}') or a lifetime ('a)
            if next == Some('\\') {
                let mut j = i + 2;
                while j < b.len() && b[j] != '\'' {
                    j += 1;
                }
                i = j + 1;
                out.push_str("' '");
            } else if b.get(i + 2) == Some(&'\'') {
                i += 3;
                out.push_str("' '");
            } else {
                out.push(c);
                i += 1;
            }
        } else {
            out.push(c);
            i += 1;
        }
    }
    out
}

fn is_raw_start(b: &[char], mut j: usize) -> bool {
    while j < b.len() && b[j] == '#' {
        j += 1;
    }
    j < b.len() && b[j] == '"'
}

/// Removes every item that follows `#[cfg(test)]` (a `mod tests { ... }`, a `use ...;`, a fn).
fn drop_cfg_test(code: &str) -> String {
    let mut out = String::new();
    let mut rest = code;
    while let Some(k) = rest.find("#[cfg(test)]") {
        out.push_str(&rest[..k]);
        let after = &rest[k + "#[cfg(test)]".len()..];
        let brace = after.find('{');
        let semi = after.find(';');
        match (brace, semi) {
            (Some(bp), Some(sp)) if sp < bp => rest = &after[sp + 1..],
            (Some(bp), _) => rest = &after[(closing_brace(after, bp) + 1).min(after.len())..],
            (None, Some(sp)) => rest = &after[sp + 1..],
            (None, None) => rest = "",
        }
    }
    out.push_str(rest);
    out
}

fn load() -> Vec<SourceFile> {
    let root = src_dir();
    let mut paths = Vec::new();
    collect(&root, &mut paths);
    paths
        .into_iter()
        .map(|p| {
            let rel = p.strip_prefix(&root).unwrap().to_string_lossy().replace('\\', "/");
            let mut parts: Vec<String> = rel.trim_end_matches(".rs").split('/').map(String::from).collect();
            let last = parts.last().unwrap().clone();
            let is_mod_file = last == "mod" || rel == "lib.rs" || rel == "main.rs";
            if last == "mod" {
                parts.pop();
            }
            if rel == "lib.rs" || rel == "main.rs" {
                parts.clear();
            }
            let text = fs::read_to_string(&p).unwrap();
            SourceFile { rel, module: parts, is_mod_file, code: drop_cfg_test(&strip(&text)) }
        })
        .collect()
}

fn is_ident(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

/// Expands the path tree that starts at `s` (just after `crate::`): `a::b::{c, d::{e}}` gives
/// `[a, b, c]`, `[a, b, d, e]`. Only the module prefixes matter, so a path stops at anything
/// that is not an identifier, `::`, a group or a comma inside a group.
fn expand(s: &str) -> Vec<Vec<String>> {
    fn parse(s: &[char], i: &mut usize, prefix: Vec<String>, out: &mut Vec<Vec<String>>) {
        let mut path = prefix;
        loop {
            while *i < s.len() && s[*i].is_whitespace() {
                *i += 1;
            }
            if *i < s.len() && s[*i] == '{' {
                *i += 1;
                loop {
                    parse(s, i, path.clone(), out);
                    while *i < s.len() && s[*i].is_whitespace() {
                        *i += 1;
                    }
                    if *i < s.len() && s[*i] == ',' {
                        *i += 1;
                        continue;
                    }
                    if *i < s.len() && s[*i] == '}' {
                        *i += 1;
                    }
                    return;
                }
            }
            let start = *i;
            while *i < s.len() && is_ident(s[*i]) {
                *i += 1;
            }
            if *i == start {
                if !path.is_empty() {
                    out.push(path);
                }
                return;
            }
            path.push(s[start..*i].iter().collect());
            if s.get(*i) == Some(&':') && s.get(*i + 1) == Some(&':') {
                *i += 2;
            } else {
                // `as x`, `}` and `,` end the path here
                out.push(path);
                while *i < s.len() && s[*i].is_whitespace() {
                    *i += 1;
                }
                if s[*i..].starts_with(&['a', 's', ' ']) {
                    *i += 3;
                    while *i < s.len() && (is_ident(s[*i]) || s[*i].is_whitespace()) {
                        *i += 1;
                    }
                }
                return;
            }
        }
    }
    let chars: Vec<char> = s.chars().take(4000).collect();
    let mut out = Vec::new();
    let mut i = 0;
    parse(&chars, &mut i, Vec::new(), &mut out);
    out
}

/// The index of the `}` that closes the `{` at `open` (the end of `code` if none does).
fn closing_brace(code: &str, open: usize) -> usize {
    let mut depth = 0usize;
    for (j, c) in code.bytes().enumerate().skip(open) {
        match c {
            b'{' => depth += 1,
            b'}' => {
                depth -= 1;
                if depth == 0 {
                    return j;
                }
            }
            _ => {}
        }
    }
    code.len()
}

/// The byte ranges of the inline `mod name { ... }` blocks of `code`.
fn inline_mods(code: &str) -> Vec<(usize, usize)> {
    let mut out = Vec::new();
    let mut from = 0;
    while let Some(k) = code[from..].find("mod ") {
        let at = from + k;
        from = at + 4;
        if at > 0 && is_ident(code[..at].chars().next_back().unwrap()) {
            continue;
        }
        let name_end = at + 4 + code[at + 4..].chars().take_while(|c| is_ident(*c)).count();
        let after = code[name_end..].trim_start();
        if !after.starts_with('{') {
            continue;
        }
        let open = code.len() - after.len();
        out.push((open, closing_brace(code, open)));
    }
    out
}

/// The file graph: file index -> the set of file indices it imports.
struct Graph {
    files: Vec<String>,
    edges: Vec<BTreeSet<usize>>,
}

fn graph() -> Graph {
    let files = load();
    let by_module: BTreeMap<Vec<String>, usize> =
        files.iter().enumerate().filter(|(_, f)| f.rel != "main.rs").map(|(i, f)| (f.module.clone(), i)).collect();
    // #[macro_export] macros live at the crate root by name; map each to its defining file
    let mut macros: BTreeMap<String, usize> = BTreeMap::new();
    for (i, f) in files.iter().enumerate() {
        let mut rest = f.code.as_str();
        while let Some(k) = rest.find("#[macro_export]") {
            rest = &rest[k + 15..];
            if let Some(m) = rest.find("macro_rules!") {
                let name: String =
                    rest[m + 12..].trim_start().chars().take_while(|c| is_ident(*c)).collect();
                macros.insert(name, i);
            }
        }
    }
    let resolve = |path: &[String]| -> Option<usize> {
        if path.len() == 1 {
            if let Some(&m) = macros.get(&path[0]) {
                return Some(m);
            }
        }
        (1..=path.len()).rev().find_map(|n| by_module.get(&path[..n]).copied())
    };
    let mut edges = vec![BTreeSet::new(); files.len()];
    for (i, f) in files.iter().enumerate() {
        let code = &f.code;
        // the module that `self::` names and the one `super::` names
        let here: Vec<String> = f.module.clone();
        let parent: Vec<String> = if f.is_mod_file || f.module.is_empty() {
            here.iter().take(here.len().saturating_sub(1)).cloned().collect()
        } else {
            here[..here.len() - 1].to_vec()
        };
        let self_mod: Vec<String> = if f.is_mod_file { here.clone() } else { here.clone() };
        let inline = inline_mods(code);
        let depth_at = |at: usize| inline.iter().filter(|(a, b)| *a < at && at < *b).count();
        let mut targets: Vec<Vec<String>> = Vec::new();
        // the binary (main.rs and the command line in cli/) reaches the library as `ftauv::`
        let binary = f.rel == "main.rs" || f.rel.starts_with("cli/");
        let kws: &[&str] = if binary { &["crate::", "super::", "self::", "ftauv::"] } else { &["crate::", "super::", "self::"] };
        for &kw in kws {
            let mut from = 0;
            while let Some(k) = code[from..].find(kw) {
                let at = from + k;
                from = at + kw.len();
                let before = code[..at].chars().next_back();
                if before.is_some_and(|c| is_ident(c) || c == ':') && !code[..at].ends_with('$') {
                    continue;
                }
                let mut rest = &code[at + kw.len()..];
                // the module this path starts from: the crate root, this file's module, or an
                // ancestor (`super::super::`), counting the inline `mod x { ... }` blocks the
                // path sits in (their `super::` is this file)
                let base: Vec<String> = match kw {
                    "crate::" | "ftauv::" => Vec::new(),
                    "self::" if depth_at(at) > 0 => continue,
                    "self::" => self_mod.clone(),
                    _ => {
                        let mut ups = 1;
                        while let Some(r) = rest.strip_prefix("super::") {
                            ups += 1;
                            rest = r;
                        }
                        let ups = ups - depth_at(at).min(ups);
                        if ups == 0 {
                            continue;
                        }
                        let mut m = parent.clone();
                        for _ in 1..ups {
                            m.pop();
                        }
                        m
                    }
                };
                for p in expand(rest) {
                    let mut full = base.clone();
                    full.extend(p);
                    targets.push(full);
                }
            }
        }
        // a mod file naming its own submodules: `child::X` paths and `pub use child::...`
        if f.is_mod_file {
            for (j, g) in files.iter().enumerate() {
                if g.module.len() == here.len() + 1 && g.module[..here.len()] == here[..] && g.rel != "main.rs" {
                    let name = &g.module[here.len()];
                    let mut from = 0;
                    let pat = format!("{name}::");
                    while let Some(k) = code[from..].find(&pat) {
                        let at = from + k;
                        from = at + pat.len();
                        let before = code[..at].chars().next_back();
                        if before.is_some_and(|c| is_ident(c) || c == ':') {
                            continue;
                        }
                        edges[i].insert(j);
                    }
                }
            }
        }
        for t in targets {
            if let Some(j) = resolve(&t) {
                if j != i {
                    edges[i].insert(j);
                }
            }
        }
    }
    Graph { files: files.into_iter().map(|f| f.rel).collect(), edges }
}

/// Tarjan's strongly connected components; returns those with more than one file.
fn circles(g: &Graph) -> Vec<Vec<String>> {
    struct T<'a> {
        g: &'a Graph,
        index: Vec<Option<usize>>,
        low: Vec<usize>,
        on: Vec<bool>,
        stack: Vec<usize>,
        next: usize,
        out: Vec<Vec<usize>>,
    }
    fn visit(t: &mut T, v: usize) {
        t.index[v] = Some(t.next);
        t.low[v] = t.next;
        t.next += 1;
        t.stack.push(v);
        t.on[v] = true;
        for &w in t.g.edges[v].clone().iter() {
            match t.index[w] {
                None => {
                    visit(t, w);
                    t.low[v] = t.low[v].min(t.low[w]);
                }
                Some(iw) if t.on[w] => t.low[v] = t.low[v].min(iw),
                _ => {}
            }
        }
        if Some(t.low[v]) == t.index[v] {
            let mut comp = Vec::new();
            loop {
                let w = t.stack.pop().unwrap();
                t.on[w] = false;
                comp.push(w);
                if w == v {
                    break;
                }
            }
            t.out.push(comp);
        }
    }
    let n = g.files.len();
    let mut t = T { g, index: vec![None; n], low: vec![0; n], on: vec![false; n], stack: Vec::new(), next: 0, out: Vec::new() };
    for v in 0..n {
        if t.index[v].is_none() {
            visit(&mut t, v);
        }
    }
    let mut out: Vec<Vec<String>> = t
        .out
        .into_iter()
        .filter(|c| c.len() > 1)
        .map(|c| {
            let mut names: Vec<String> = c.into_iter().map(|i| g.files[i].clone()).collect();
            names.sort();
            names
        })
        .collect();
    out.sort();
    out
}

/// The layer of a file: the index of its top-level folder in [`LAYERS`]; the crate root and the
/// binary are above every layer; `None` for a file outside every layer.
fn layer(rel: &str) -> Option<usize> {
    if rel == "lib.rs" || rel == "main.rs" {
        return Some(LAYERS.len());
    }
    let top = rel.split('/').next().unwrap();
    LAYERS.iter().position(|(name, _)| *name == top)
}

/// Every import that runs up a layer, and every file outside the layers.
fn upward(g: &Graph) -> (Vec<String>, Vec<String>) {
    let mut up = Vec::new();
    let mut outside = Vec::new();
    for (i, f) in g.files.iter().enumerate() {
        let Some(li) = layer(f) else {
            outside.push(f.clone());
            continue;
        };
        for &j in &g.edges[i] {
            if let Some(lj) = layer(&g.files[j]) {
                if lj > li {
                    up.push(format!("{f} ({}) imports {} ({})", layer_name(li), g.files[j], layer_name(lj)));
                }
            }
        }
    }
    (up, outside)
}

fn layer_name(i: usize) -> &'static str {
    LAYERS.get(i).map_or("crate root", |l| l.0)
}

fn report(g: &Graph) {
    if std::env::var_os("FTAUV_LAYERS_REPORT").is_none() {
        return;
    }
    let n_edges: usize = g.edges.iter().map(|e| e.len()).sum();
    let c = circles(g);
    let (up, outside) = upward(g);
    println!("{} files, {} file-to-file imports, {} circles", g.files.len(), n_edges, c.len());
    for comp in &c {
        println!("circle of {}: {}", comp.len(), comp.join(" "));
    }
    println!("{} upward imports", up.len());
    for u in &up {
        println!("  {u}");
    }
    println!("{} files outside the layers: {}", outside.len(), outside.join(" "));
    for (i, f) in g.files.iter().enumerate() {
        let names: Vec<&str> = g.edges[i].iter().map(|&j| g.files[j].as_str()).collect();
        println!("  {f} -> {}", names.join(" "));
    }
}

#[test]
fn no_file_is_outside_the_layers() {
    let g = graph();
    report(&g);
    let (_, outside) = upward(&g);
    assert!(outside.is_empty(), "files outside every layer of {LAYERS:?}: {outside:?}");
}

#[test]
fn no_import_runs_up_a_layer() {
    let g = graph();
    let (up, _) = upward(&g);
    assert!(up.is_empty(), "{} imports run up a layer:\n{}", up.len(), up.join("\n"));
}

#[test]
fn no_import_circles() {
    let g = graph();
    let c = circles(&g);
    assert!(c.is_empty(), "{} import circles: {c:#?}", c.len());
}

/// The crates that belong to the faces (the command line, the Python crate), never to the
/// library: `clap` (argument parsing and its derives) and `anyhow` (untyped errors).
const FACE_CRATES: [&str; 2] = ["clap", "anyhow"];

/// Files of the library (everything under `src/` but the binary's `main.rs` and `cli/`) that
/// name one of `crates` in their code (comments and strings removed), with the crate named.
fn library_files_naming(files: &[SourceFile], crates: &[&str]) -> Vec<String> {
    let mut found = vec![];
    for f in files.iter().filter(|f| !(f.rel == "main.rs" || f.rel.starts_with("cli/"))) {
        for c in crates {
            let hit = f.code.match_indices(c).any(|(i, _)| {
                let before = f.code[..i].chars().next_back();
                let after = &f.code[i + c.len()..];
                !before.is_some_and(|b| is_ident(b) || b == ':') && after.starts_with("::")
            });
            if hit {
                found.push(format!("{} names {c}", f.rel));
            }
        }
    }
    found
}

#[test]
fn the_library_leaves_clap_and_anyhow_to_the_faces() {
    let found = library_files_naming(&load(), &FACE_CRATES);
    assert!(found.is_empty(), "the library's errors are typed and its enums parse without clap:\n{}", found.join("\n"));
    // and the check can fail: a library file that derives clap's trait or returns anyhow's
    let planted = SourceFile {
        rel: "gnc/planted.rs".into(),
        module: vec!["gnc".into(), "planted".into()],
        is_mod_file: false,
        code: drop_cfg_test(&strip(
            "#[derive(clap::ValueEnum)] enum A { B }\nfn f() -> anyhow::Result<()> { Ok(()) }\n// clap::Parser in a comment\n",
        )),
    };
    assert_eq!(library_files_naming(&[planted], &FACE_CRATES), ["gnc/planted.rs names clap", "gnc/planted.rs names anyhow"]);
}

#[test]
fn the_graph_is_read_from_the_code() {
    // the reader finds the imports it must: a sanity check that a broken parser cannot pass the
    // rules above by finding no edges at all
    let g = graph();
    let n_edges: usize = g.edges.iter().map(|e| e.len()).sum();
    assert!(g.files.len() > 100 && n_edges > 300, "{} files, {n_edges} imports", g.files.len());
    let idx = |name: &str| g.files.iter().position(|f| f == name).unwrap_or_else(|| panic!("no {name}"));
    // known imports are found: a `use` group, a `super::` path, a path in an expression
    for (from, to) in [
        ("sim/runner.rs", "sim/log.rs"),
        ("gnc/control/finite_time.rs", "gnc/control/controller.rs"),
        ("model/plant/analytic.rs", "model/vehicle/mod.rs"),
    ] {
        assert!(g.edges[idx(from)].contains(&idx(to)), "{from} -> {to} not found");
    }
}

#[test]
fn the_rules_can_fail() {
    // a deliberate upward import: the lowest layer's first file importing the CLI
    let mut g = graph();
    let low = g.files.iter().position(|f| layer(f) == Some(0)).unwrap();
    let high = g.files.iter().position(|f| layer(f) == Some(LAYERS.len() - 1)).unwrap();
    g.edges[low].insert(high);
    let (up, _) = upward(&g);
    assert!(up.iter().any(|u| u.starts_with(&g.files[low])), "an upward import was not caught");
    // and back down: a circle
    g.edges[high].insert(low);
    assert!(!circles(&g).is_empty(), "a circle was not caught");
    // the comment and string stripping: an import in a doc comment or a string is not one
    let code = drop_cfg_test(&strip(
        "//! see [`crate::cli`]\nconst A: &str = \"crate::cli\";\n#[cfg(test)]\nmod tests { use crate::cli; }\nuse crate::core::{math::{skew, R}, rng};\n",
    ));
    assert!(!code.contains("cli"), "{code}");
    let paths = expand(&code[code.find("crate::").unwrap() + 7..]);
    assert_eq!(paths, vec![vec!["core", "math", "skew"], vec!["core", "math", "R"], vec!["core", "rng"]]);
}
