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
/// the process exits with 128 + the signal within 10 s (no crash, no hang), 4 times each. The
/// test starts its own Xvfb (not xvfb-run, whose clean-up can replace the program's exit status)
/// and runs ftauv as its own child.
#[test]
fn an_interrupted_view_closes_its_window_and_exits() {
    use std::io::BufRead;
    use std::process::Stdio;
    use std::time::{Duration, Instant};
    // -displayfd: Xvfb picks a free display and writes its number once it accepts connections
    let mut xvfb = Command::new("Xvfb")
        .args(["-displayfd", "1", "-screen", "0", "640x480x24", "-nolisten", "tcp"])
        .stdout(Stdio::piped())
        .stderr(Stdio::null())
        .spawn()
        .expect("Xvfb runs (apt-get install -y xvfb)");
    let mut line = String::new();
    std::io::BufReader::new(xvfb.stdout.take().unwrap()).read_line(&mut line).unwrap();
    let display = format!(":{}", line.trim());
    for (i, (signal, code)) in [("INT", 130), ("TERM", 143)].iter().cycle().take(8).enumerate() {
        let mut child = ftauv()
            .args(["view", "--speed", "4", "--size", "320x180", "--duration", "100"])
            .env("DISPLAY", &display)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        std::thread::sleep(Duration::from_millis(400 + 150 * i as u64));
        assert!(Command::new("kill").args([format!("-{signal}"), child.id().to_string()]).status().unwrap().success());
        let sent = Instant::now();
        let status = loop {
            if let Some(s) = child.try_wait().unwrap() {
                break s;
            }
            if sent.elapsed() > Duration::from_secs(10) {
                let _ = child.kill();
                let _ = xvfb.kill();
                panic!("trial {i} ({signal}): no exit within 10 s of the signal");
            }
            std::thread::sleep(Duration::from_millis(20));
        };
        let mut err = String::new();
        std::io::Read::read_to_string(child.stderr.as_mut().unwrap(), &mut err).unwrap();
        let by_default = std::os::unix::process::ExitStatusExt::signal(&status) == Some(code - 128);
        assert!(status.code() == Some(*code) || by_default, "trial {i} ({signal}): {status:?}: {err}");
        assert!(!err.contains("panicked"), "trial {i}: {err}");
    }
    let _ = xvfb.kill();
    let _ = xvfb.wait();
}
