//! `report.html` of `paper`, the main job and `sweep`, loaded in headless Chromium: the page is
//! self-contained (no script, style or image fetched from anywhere), loads without a console
//! message or script error, and every plot is drawn (a canvas in each); a screenshot of each is
//! kept in `target/tmp/` (`CARGO_TARGET_TMPDIR`) as the test's artifact.

use std::path::Path;
use std::process::{Command, Output};

fn ftauv(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_ftauv")).args(args).current_dir(env!("CARGO_MANIFEST_DIR")).output().unwrap()
}

fn chromium() -> String {
    for c in ["chromium", "chromium-browser", "google-chrome"] {
        if Command::new(c).arg("--version").output().is_ok_and(|o| o.status.success()) {
            return c.to_string();
        }
    }
    panic!("no Chromium: apt-get install -y chromium (CI installs it)");
}

/// Load `page` headless: its DOM after the scripts ran, and Chromium's log (console messages
/// appear in it as `CONSOLE`); a screenshot into `shot`.
fn browse(page: &Path, shot: &Path) -> (String, String) {
    let profile = tempfile::tempdir().unwrap();
    let url = format!("file://{}", page.canonicalize().unwrap().display());
    let run = |extra: &[&str]| {
        Command::new(chromium())
            .args([
                "--headless=new",
                "--no-sandbox",
                "--disable-gpu",
                "--no-first-run",
                "--enable-logging=stderr",
                "--log-level=0",
            ])
            .arg(format!("--user-data-dir={}", profile.path().display()))
            .args(["--virtual-time-budget=10000"])
            .args(extra)
            .arg(&url)
            .output()
            .unwrap()
    };
    let dom = run(&["--dump-dom"]);
    assert!(dom.status.success(), "{}", String::from_utf8_lossy(&dom.stderr));
    let pic = run(&["--window-size=1280,6000", &format!("--screenshot={}", shot.display())]);
    assert!(pic.status.success(), "{}", String::from_utf8_lossy(&pic.stderr));
    let log = String::from_utf8_lossy(&dom.stderr).into_owned() + &String::from_utf8_lossy(&pic.stderr);
    (String::from_utf8_lossy(&dom.stdout).into_owned(), log)
}

fn attr(dom: &str, name: &str) -> usize {
    let status = dom.split("id=\"ftauv-status\"").nth(1).expect("no #ftauv-status");
    let at = status.find(&format!("{name}=\"")).unwrap_or_else(|| panic!("no {name}")) + name.len() + 2;
    status[at..].split('"').next().unwrap().parse().unwrap()
}

/// The checks of one page: `plots` plots, every one drawn, no error, nothing fetched.
fn check(page: &Path, name: &str, plots: usize, texts: &[&str]) {
    let html = std::fs::read_to_string(page).unwrap();
    // (a URL in text or in a licence comment fetches nothing)
    for s in ["<script src=", "<link ", "<img ", "<iframe", "src=\"http", "url(http", "@import"] {
        assert!(!html.contains(s), "{name}: the page would fetch something (`{s}`)");
    }
    for t in texts {
        assert!(html.contains(t), "{name}: `{t}` missing");
    }
    let shot = Path::new(env!("CARGO_TARGET_TMPDIR")).join(format!("report-{name}.png"));
    let (dom, log) = browse(page, &shot);
    let console: Vec<&str> = log.lines().filter(|l| l.contains(":CONSOLE")).collect();
    assert!(console.is_empty(), "{name}: console messages:\n{}", console.join("\n"));
    assert_eq!(attr(&dom, "data-done"), 1, "{name}: the page's script did not finish");
    assert_eq!(attr(&dom, "data-errors"), 0, "{name}: script errors");
    assert_eq!(attr(&dom, "data-plots"), plots, "{name}: plots");
    assert_eq!(attr(&dom, "data-rendered"), plots, "{name}: not every plot was drawn");
    for k in 0..plots {
        let div = dom.split(&format!("id=\"plot-{k}\"")).nth(1).unwrap_or_else(|| panic!("{name}: no plot {k}"));
        let next = div.find("id=\"plot-").unwrap_or(div.len());
        assert!(div[..next].contains("<canvas"), "{name}: plot {k} has no canvas");
    }
    let png = std::fs::read(&shot).unwrap();
    assert!(png.starts_with(b"\x89PNG") && png.len() > 50_000, "{name}: screenshot of {} bytes", png.len());
}

#[test]
fn paper_report_html_loads_and_draws_every_plot() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("paper");
    let o = ftauv(&["paper", "--plant", "analytic", "--out", out.to_str().unwrap(), "--duration", "20", "--no-thrusters"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    // 4 cases and the 2 feasible ones again over 40 s, 6 plots each
    check(&out.join("report.html"), "paper", 36, &["claims", "<table>", "paper-1000N-40s"]);
}

#[test]
fn sweep_report_html_loads_and_draws_every_plot() {
    let dir = tempfile::tempdir().unwrap();
    let spec = dir.path().join("s.toml");
    std::fs::write(
        &spec,
        "name = \"html\"\nscenario = \"paper\"\nschemes = [\"ft-output\", \"backstepping\"]\ndraws = 6\nseed = 5\n[base]\nduration_s = 20.0\nlimit_force_n = 1000.0\n[parameters]\ndistribution = \"uniform\"\nrelative = 0.05\n",
    )
    .unwrap();
    let out = dir.path().join("sweep");
    let o = ftauv(&["sweep", "--spec", spec.to_str().unwrap(), "--out", out.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    check(&out.join("report.html"), "sweep", 2, &["<table>", "settle time", "html, analytic plant"]);
    // the sweep's figures name the plant, and none of their text is cut off
    for f in ["settle_ecdf.svg", "tail_error_box.svg", "failure_driver.svg"] {
        let svg = std::fs::read_to_string(out.join(f)).unwrap();
        assert!(svg.contains("html, analytic plant"), "{f}: the title names no plant");
        assert_eq!(ftauv::outputs::report::raster::text_outside_canvas(&svg).unwrap(), vec![], "{f}: text cut off");
    }
}

#[cfg(feature = "mujoco")]
#[test]
fn main_job_report_html_loads_and_draws_every_plot() {
    let dir = tempfile::tempdir().unwrap();
    let out = dir.path().join("results");
    let o = ftauv(&["--model", "models/kambara.xml", "--out", out.to_str().unwrap(), "--duration", "5"]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    check(&out.join("report.html"), "main-job", 24, &["<table>", "paper-disturbed-1000N"]);
}
