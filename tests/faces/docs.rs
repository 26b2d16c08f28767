//! The book's command reference (`docs/src/reference/cli.md`) is generated from the command-line
//! definitions: every command's `--help` as the binary prints it. This test regenerates it and
//! fails when the checked-in page differs; `FTAUV_BLESS=1 cargo test --release --test faces docs::`
//! writes it. It also checks that the README stays a front door (at most 200 lines, no dates).

use std::process::Command;

fn help(args: &[&str]) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_ftauv")).args(args).env_remove("COLUMNS").output().expect("binary runs");
    assert!(o.status.success(), "{args:?}: {}", String::from_utf8_lossy(&o.stderr));
    String::from_utf8(o.stdout).expect("help is UTF-8")
}

/// The subcommands listed under "Commands:" in the top-level help (`help` itself left out).
fn subcommands(top: &str) -> Vec<String> {
    let mut out = vec![];
    let mut inside = false;
    for line in top.lines() {
        if line.starts_with("Commands:") {
            inside = true;
            continue;
        }
        if inside {
            if !line.starts_with("  ") {
                break;
            }
            let name = line.split_whitespace().next().unwrap_or_default();
            if !name.is_empty() && name != "help" && line.starts_with("  ") && !line.starts_with("   ") {
                out.push(name.to_string());
            }
        }
    }
    out
}

fn generated() -> String {
    let top = help(&["--help"]);
    let mut md = String::from(
        "# Commands\n\nGenerated from the command-line definitions: each section is what `ftauv <command> --help` \
         prints. `tests/faces/docs.rs` checks that this page is current; `FTAUV_BLESS=1 cargo test --release --test faces docs::` \
         rewrites it.\n\n## `ftauv`\n\n```text\n",
    );
    md.push_str(top.trim_end());
    md.push_str("\n```\n");
    let subs = subcommands(&top);
    assert!(subs.len() >= 10, "found only {subs:?} in\n{top}");
    for s in subs {
        md.push_str(&format!("\n## `ftauv {s}`\n\n```text\n"));
        md.push_str(help(&[&s, "--help"]).trim_end());
        md.push_str("\n```\n");
    }
    md
}

#[test]
fn the_command_reference_is_current() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/src/reference/cli.md");
    let want = generated();
    if std::env::var_os("FTAUV_BLESS").is_some() {
        std::fs::write(&path, &want).unwrap();
        return;
    }
    let have = std::fs::read_to_string(&path).unwrap_or_default();
    if have != want {
        let first = have.lines().zip(want.lines()).position(|(a, b)| a != b).unwrap_or(have.lines().count().min(want.lines().count()));
        panic!(
            "{} is not what the binary prints (first difference at line {}: {:?} against {:?}); run FTAUV_BLESS=1 cargo test --release --test faces docs::",
            path.display(),
            first + 1,
            have.lines().nth(first),
            want.lines().nth(first)
        );
    }
}

#[test]
fn the_readme_is_a_front_door() {
    let text = std::fs::read_to_string(std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("README.md")).unwrap();
    let n = text.lines().count();
    assert!(n <= 200, "README.md has {n} lines (at most 200: guides and results live in docs/)");
    // no dates, issue numbers or paths outside the repository
    for (i, line) in text.lines().enumerate() {
        let bytes = line.as_bytes();
        let dated = bytes.windows(10).any(|w| {
            w[..4].iter().all(u8::is_ascii_digit) && w[4] == b'-' && w[5..7].iter().all(u8::is_ascii_digit) && w[7] == b'-'
        });
        assert!(!dated, "README.md:{}: a date: {line}", i + 1);
        assert!(!line.to_lowercase().contains("issue "), "README.md:{}: an issue number: {line}", i + 1);
        assert!(!line.contains("../shared"), "README.md:{}: a path outside the repository: {line}", i + 1);
    }
    // every page it links to exists
    for part in text.split("](").skip(1) {
        let target = part.split(')').next().unwrap();
        if target.starts_with("http") || target.starts_with('#') {
            continue;
        }
        let p = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join(target);
        assert!(p.exists(), "README.md links to {target}, which does not exist");
    }
}

/// Every markdown page under `docs/src`, at any depth.
fn book_pages() -> Vec<std::path::PathBuf> {
    let mut dirs = vec![std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/src")];
    let mut pages = vec![];
    while let Some(dir) = dirs.pop() {
        for e in std::fs::read_dir(&dir).unwrap() {
            let p = e.unwrap().path();
            if p.is_dir() {
                dirs.push(p);
            } else if p.extension().is_some_and(|x| x == "md") {
                pages.push(p);
            }
        }
    }
    pages
}

#[test]
fn every_page_of_the_book_is_in_its_summary() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/src");
    let summary = std::fs::read_to_string(root.join("SUMMARY.md")).unwrap();
    let pages: Vec<String> = book_pages()
        .iter()
        .map(|p| p.strip_prefix(&root).unwrap().to_string_lossy().to_string())
        .filter(|p| p != "SUMMARY.md")
        .collect();
    for p in &pages {
        assert!(summary.contains(&format!("]({p})")), "docs/src/{p} is not in SUMMARY.md");
    }
    for part in summary.split("](").skip(1) {
        let target = part.split(')').next().unwrap();
        assert!(root.join(target).exists(), "SUMMARY.md names {target}, which does not exist");
    }
}

#[test]
fn every_link_in_the_book_resolves() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/src");
    let mut bad = vec![];
    for p in book_pages() {
        let text = std::fs::read_to_string(&p).unwrap();
        for part in text.split("](").skip(1) {
            let target = part.split([')', '#', ' ']).next().unwrap();
            if target.is_empty() || target.starts_with("http") {
                continue;
            }
            if !p.parent().unwrap().join(target).exists() {
                bad.push(format!("{}: {target}", p.strip_prefix(&root).unwrap().display()));
            }
        }
    }
    assert!(bad.is_empty(), "links that resolve to nothing:\n{}", bad.join("\n"));
}
