//! `ftauv view`: the co-simulation live in a GLFW window, here under a virtual display (Xvfb);
//! and the clear refusal without any display.

#![cfg(feature = "mujoco")]

use std::process::Command;

fn ftauv() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_ftauv"));
    c.current_dir(env!("CARGO_MANIFEST_DIR"));
    c
}

/// Without a display `view` stops at once with exit 2 and says what to do.
#[test]
fn view_without_a_display_says_so() {
    let o = ftauv().args(["view", "--frames", "3"]).env_remove("DISPLAY").env_remove("WAYLAND_DISPLAY").output().unwrap();
    assert_eq!(o.status.code(), Some(2), "{}", String::from_utf8_lossy(&o.stderr));
    let e = String::from_utf8_lossy(&o.stderr);
    assert!(e.contains("no display") && e.contains("xvfb-run") && e.contains("ftauv render"), "{e}");
}

/// Under Xvfb: 40 frames of the paper's run at 8x in a window, the last one written: the
/// vehicle is in it, and the run advanced (past 0.5 s of simulated time).
#[test]
fn view_shows_the_run_in_a_window_under_xvfb() {
    if Command::new("xvfb-run").arg("--help").output().is_err() {
        panic!("xvfb-run is missing: apt-get install -y xvfb xauth (CI installs it)");
    }
    let dir = tempfile::tempdir().unwrap();
    let shot = dir.path().join("view.png");
    let o = Command::new("xvfb-run")
        .args(["-a", "-s", "-screen 0 1024x768x24", env!("CARGO_BIN_EXE_ftauv")])
        .args(["view", "--frames", "40", "--speed", "8", "--size", "480x270", "--duration", "10", "--screenshot"])
        .arg(&shot)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = String::from_utf8_lossy(&o.stdout);
    let t: f64 = out.split("shown up to t = ").nth(1).and_then(|s| s.split(' ').next()).and_then(|s| s.parse().ok()).unwrap();
    assert!(t > 0.5, "the run did not advance: {out}");
    let pix = resvg::tiny_skia::Pixmap::decode_png(&std::fs::read(&shot).unwrap()).unwrap();
    assert_eq!((pix.width(), pix.height()), (480, 270));
    let yellow = pix
        .pixels()
        .iter()
        .filter(|p| {
            let (r, g, b) = (f64::from(p.red()), f64::from(p.green()), f64::from(p.blue()));
            r > 90.0 && g > 0.55 * r && b < 0.45 * r
        })
        .count();
    assert!(yellow > 100, "{yellow} hull pixels: the vehicle is not in the window");
    let colours: std::collections::BTreeSet<[u8; 3]> = pix.pixels().iter().map(|p| [p.red(), p.green(), p.blue()]).collect();
    assert!(colours.len() > 100, "{} colours: a blank window", colours.len());
}

/// SIGINT or SIGTERM while the window shows the run: the window is closed on its own thread and
/// the process exits with 128 + the signal within 10 s (no crash, no hang), 4 times each.
#[test]
fn an_interrupted_view_closes_its_window_and_exits() {
    use std::time::{Duration, Instant};
    for (i, (signal, code)) in [("INT", 130), ("TERM", 143)].iter().cycle().take(4).enumerate() {
        // Xvfb with ftauv as its child: the signal goes to ftauv itself
        let mut child = Command::new("xvfb-run")
            .args(["-a", "-s", "-screen 0 640x480x24", env!("CARGO_BIN_EXE_ftauv")])
            .args(["view", "--speed", "4", "--size", "320x180", "--duration", "100"])
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .stdout(std::process::Stdio::null())
            .stderr(std::process::Stdio::null())
            .spawn()
            .unwrap();
        // until ftauv runs (xvfb-run's child, beside Xvfb: found by its parent and its arguments)
        let t0 = Instant::now();
        let pid = loop {
            let o = Command::new("pgrep").args(["-P", &child.id().to_string(), "-f", "ftauv view"]).output();
            let pid = o.ok().and_then(|o| String::from_utf8_lossy(&o.stdout).trim().parse::<u32>().ok());
            if let Some(p) = pid {
                break p;
            }
            assert!(t0.elapsed() < Duration::from_secs(60), "view never started");
            std::thread::sleep(Duration::from_millis(50));
        };
        std::thread::sleep(Duration::from_millis(700 + 400 * i as u64));
        assert!(Command::new("kill").args([format!("-{signal}"), pid.to_string()]).status().unwrap().success());
        let sent = Instant::now();
        let status = loop {
            if let Some(s) = child.try_wait().unwrap() {
                break s;
            }
            assert!(sent.elapsed() < Duration::from_secs(10), "trial {i} ({signal}): no exit within 10 s");
            std::thread::sleep(Duration::from_millis(20));
        };
        assert_eq!(status.code(), Some(*code), "trial {i} ({signal})");
    }
}
