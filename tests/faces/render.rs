//! `ftauv render`: a run drawn by MuJoCo's renderer off-screen (OSMesa), with no display; the
//! frames are not blank, and the vehicle is in a frame where the log has it.

#![cfg(feature = "mujoco")]

use std::path::Path;

use nalgebra::Vector3;

use ftauv::sim::experiment::{RunSpec, run};
use ftauv::model::mujoco::{GlContext, Model, Renderer};
use ftauv::sim::scenario::Scenario;
use ftauv::outputs::video::shot::{CameraMode, Shot, body_point, frame_indices};
use ftauv::outputs::video::track::Track;

const MODEL: &str = concat!(env!("CARGO_MANIFEST_DIR"), "/models/kambara.xml");

/// Whether an RGB pixel is the hull's yellow (material `hull`, rgba 0.95 0.75 0.10, lit).
fn yellow(p: &[u8]) -> bool {
    let (r, g, b) = (f64::from(p[0]), f64::from(p[1]), f64::from(p[2]));
    r > 90.0 && g > 0.55 * r && b < 0.45 * r
}

fn pixel(rgb: &[u8], w: u32, x: f64, y: f64) -> &[u8] {
    let i = (y.round() as usize * w as usize + x.round() as usize) * 3;
    &rgb[i..i + 3]
}

/// A 6 s paper run on the analytic plant.
fn track() -> Track {
    let mut sc = Scenario::paper();
    sc.duration_s = 6.0;
    Track::from_log(&run(&RunSpec::analytic(ftauv::sim::registry::SchemeName::FT_OUTPUT, sc)).unwrap().log)
}

/// The hulls' centre lines in the paper's body frame (the MJCF's `fromto` points, y and z
/// flipped: the model's body frame is forward-left-up).
fn hull_points() -> Vec<Vector3<f64>> {
    let mut v = vec![];
    for y in [0.45, -0.45] {
        for x in [-0.35, 0.0, 0.35] {
            v.push(Vector3::new(x, -y, -0.25));
        }
    }
    v
}

/// Frames at 0, 2, 4, 6 s from the following camera: every hull point the log's pose puts in
/// the frame is drawn in the hull's yellow (within 1 px), and points 1.5 m above and beside
/// the vehicle are not; from the fixed camera, the yellow pixels' centroid lies within 4 px of
/// the hulls' projected centre. Drawn without the decorations, so that nothing hides the hull.
#[test]
fn a_frame_shows_the_vehicle_where_the_log_has_it() {
    let track = track();
    let (w, h) = (480, 360);
    let model = Model::load(Path::new(MODEL)).unwrap();
    let mut r = Renderer::new(&model, GlContext::offscreen(w, h).unwrap(), w, h).unwrap();
    let mut rgb = vec![];
    for mode in [CameraMode::Follow, CameraMode::Fixed] {
        let shot = Shot::new(&track, mode, "test", (0, 114, 178));
        for t in [0.0, 2.0, 4.0, 6.0] {
            let k = track.index_at(t);
            let p = &track.poses[k];
            r.set_qpos(&ftauv::outputs::video::shot::qpos(p)).unwrap();
            r.draw(&shot.camera_at(p), &[], "").unwrap();
            r.read_rgb(&mut rgb).unwrap();
            assert_eq!(rgb.len(), (w * h * 3) as usize);
            let near_yellow = |x: f64, y: f64| {
                (-1..=1).any(|dx| (-1..=1).any(|dy| yellow(pixel(&rgb, w, x + f64::from(dx), y + f64::from(dy)))))
            };
            let hull: Vec<(f64, f64)> = hull_points().iter().map(|b| r.project(body_point(p, b)).unwrap()).collect();
            match mode {
                CameraMode::Follow => {
                    for (i, &(x, y)) in hull.iter().enumerate() {
                        assert!(near_yellow(x, y), "t = {t} s: hull point {i} at ({x:.1}, {y:.1}) px is not drawn yellow");
                    }
                    for off in [Vector3::new(0.0, 0.0, -1.5), Vector3::new(0.0, 1.6, 0.0), Vector3::new(0.0, -1.6, 0.0)] {
                        let (x, y) = r.project(body_point(p, &off)).unwrap();
                        if x > 1.0 && y > 1.0 && x < f64::from(w) - 2.0 && y < f64::from(h) - 2.0 {
                            assert!(!near_yellow(x, y), "t = {t} s: empty water at ({x:.1}, {y:.1}) px is yellow");
                        }
                    }
                }
                CameraMode::Fixed => {
                    let (mut sx, mut sy, mut n) = (0.0, 0.0, 0.0);
                    for (i, px) in rgb.chunks_exact(3).enumerate() {
                        if yellow(px) {
                            sx += (i % w as usize) as f64;
                            sy += (i / w as usize) as f64;
                            n += 1.0;
                        }
                    }
                    assert!(n >= 4.0, "t = {t} s: the vehicle is not in the fixed camera's frame ({n} yellow pixels)");
                    let cx = hull.iter().map(|p| p.0).sum::<f64>() / hull.len() as f64;
                    let cy = hull.iter().map(|p| p.1).sum::<f64>() / hull.len() as f64;
                    let d = ((sx / n - cx).powi(2) + (sy / n - cy).powi(2)).sqrt();
                    assert!(d < 4.0, "t = {t} s: the hulls are drawn {d:.1} px from where the log puts them");
                }
            }
        }
    }
}

fn ftauv(args: &[&str]) -> std::process::Output {
    std::process::Command::new(env!("CARGO_BIN_EXE_ftauv"))
        .args(args)
        .env_remove("DISPLAY")
        .env_remove("WAYLAND_DISPLAY")
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .unwrap()
}

/// `ftauv render` with no display: 31 frames of a 6 s run at 10 fps and 2x, each not blank
/// (many colours, the hull in it), the MP4 and the GIF written, the same bytes from the same
/// run twice, the frame times in render.json; a bad run directory is refused with exit 2.
#[test]
fn render_writes_a_video_without_a_display() {
    let dir = tempfile::tempdir().unwrap();
    let run_dir = dir.path().join("run");
    let o = ftauv(&["run", "--plant", "analytic", "--duration", "6", "--out", run_dir.to_str().unwrap()]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let out = dir.path().join("render");
    let args = |out: &Path, format: &str| {
        let mut v: Vec<String> = ["render", "--run", run_dir.to_str().unwrap(), "--out", out.to_str().unwrap()]
            .iter()
            .map(|s| s.to_string())
            .collect();
        v.extend(["--size", "320x180", "--fps", "10", "--speed", "2", "--format", format].map(String::from));
        v
    };
    let mut a = args(&out, "mp4");
    a.push("--frames".into());
    let o = ftauv(&a.iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let mp4 = std::fs::read(out.join("render.mp4")).unwrap();
    assert_eq!(&mp4[4..8], b"ftyp", "not an MP4");
    assert!(mp4.len() > 10_000, "{} bytes", mp4.len());
    let info: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("render.json")).unwrap()).unwrap();
    assert_eq!(info["frames"], 31);
    assert_eq!(info["frame_t_s"][30].as_f64().unwrap(), 6.0);
    assert!(out.join("manifest.json").exists());
    for i in 0..31 {
        let png = std::fs::read(out.join(format!("frames/{i:06}.png"))).unwrap();
        let pix = resvg::tiny_skia::Pixmap::decode_png(&png).unwrap();
        assert_eq!((pix.width(), pix.height()), (320, 180));
        let colours: std::collections::BTreeSet<[u8; 3]> = pix.pixels().iter().map(|p| [p.red(), p.green(), p.blue()]).collect();
        let hull = pix.pixels().iter().filter(|p| yellow(&[p.red(), p.green(), p.blue()])).count();
        assert!(colours.len() > 100, "frame {i}: {} colours: blank", colours.len());
        assert!(hull > 50, "frame {i}: {hull} hull pixels: the vehicle is not in the frame");
    }
    // the same run, the same bytes
    let again = dir.path().join("again");
    let o = ftauv(&args(&again, "mp4").iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert!(std::fs::read(again.join("render.mp4")).unwrap() == mp4, "a second render gave other bytes");
    let gif = dir.path().join("gif");
    let o = ftauv(&args(&gif, "gif").iter().map(String::as_str).collect::<Vec<_>>());
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    assert_eq!(&std::fs::read(gif.join("render.gif")).unwrap()[..6], b"GIF89a");
    // the user's mistakes: exit 2 with the cause named
    let o = ftauv(&["render", "--run", dir.path().to_str().unwrap(), "--out", dir.path().join("x").to_str().unwrap()]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("no timeseries.csv"));
    let o = ftauv(&["render", "--run", run_dir.to_str().unwrap(), "--size", "321x180"]);
    assert_eq!(o.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&o.stderr).contains("even"));
}

/// The frames of a video: one per `speed / fps` simulated seconds, the last instant included.
#[test]
fn frames_are_spaced_by_the_speed() {
    let track = track();
    let f = frame_indices(&track, 10.0, 2.0);
    assert_eq!(f.len(), 31);
    assert_eq!(*f.last().unwrap(), track.poses.len() - 1);
    for (i, &k) in f.iter().enumerate() {
        assert!((track.poses[k].t - 0.2 * i as f64).abs() < 1e-9, "frame {i}: t = {}", track.poses[k].t);
    }
}

/// `--out` equal to, inside or around `--run` (also through `..` and a symbolic link) is exit
/// 2 and leaves the run as it was; the frame count and size are bounded before anything is
/// allocated, each refusal naming its flags.
#[test]
fn render_never_writes_into_its_input_and_bounds_its_size() {
    let dir = tempfile::tempdir().unwrap();
    let run_dir = dir.path().join("run");
    let r = run_dir.to_str().unwrap();
    let o = ftauv(&["run", "--plant", "analytic", "--duration", "6", "--out", r]);
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let link = dir.path().join("link");
    std::os::unix::fs::symlink(&run_dir, &link).unwrap();
    let inside = run_dir.join("render");
    let dotted = format!("{}/../run/.", r);
    for out in [r, inside.to_str().unwrap(), dir.path().to_str().unwrap(), &dotted, link.to_str().unwrap()] {
        let o = ftauv(&["render", "--run", r, "--out", out, "--size", "64x36", "--fps", "1"]);
        assert_eq!(o.status.code(), Some(2), "--out {out}: {}", String::from_utf8_lossy(&o.stderr));
        assert!(String::from_utf8_lossy(&o.stderr).contains("would clear or write into its own input"), "{out}");
    }
    ftauv::io::output::verify(&run_dir).expect("the run is as it was");
    assert!(!inside.exists());
    let out = dir.path().join("out");
    let out = out.to_str().unwrap();
    for (extra, needle) in [
        (vec!["--speed", "1e-9"], "--speed 1e-9 must lie in [0.001, 1000]"),
        (vec!["--fps", "1e-300"], "--fps 1e-300 must lie in [1, 240]"),
        (vec!["--fps", "nan"], "--fps NaN must lie in [1, 240]"),
        (vec!["--speed", "0.001", "--fps", "30"], "the render would have 180001 frames"),
        (vec!["--size", "4096x4096", "--speed", "0.01", "--fps", "30"], "pixels in all"),
        (vec!["--frames-only", "--size", "1920x1080", "--speed", "0.01"], "PNG frames (--frames/--frames-only)"),
    ] {
        let mut a = vec!["render", "--run", r, "--out", out];
        a.extend(extra);
        let o = ftauv(&a);
        assert_eq!(o.status.code(), Some(2), "{a:?}: {}", String::from_utf8_lossy(&o.stderr));
        assert!(String::from_utf8_lossy(&o.stderr).contains(needle), "{needle}: {}", String::from_utf8_lossy(&o.stderr));
        assert!(!Path::new(out).exists(), "refused before the output directory is made");
    }
}

/// SIGINT or SIGTERM at moments spread over a render (before the first frame, while drawing, while
/// ffmpeg finishes the file): it ends with 128 + the signal within 10 s, the renderer torn down on
/// its own thread (no crash, no hang), and nothing that reads as a result is left: no video, no
/// render.json, no frames, no manifest; failure.json says "interrupted". A render the signal came
/// too late for is complete and verified. 20 trials (about 20 s); `FTAUV_RENDER_TRIALS=50` for more.
#[test]
fn an_interrupted_render_ends_at_once_and_leaves_no_result() {
    use std::process::{Command, Stdio};
    use std::time::{Duration, Instant};
    let dir = tempfile::tempdir().unwrap();
    let run_dir = dir.path().join("run");
    let r = run_dir.to_str().unwrap();
    assert!(ftauv(&["run", "--plant", "analytic", "--duration", "4", "--out", r]).status.success());
    let out = dir.path().join("out");
    let args = |format: &str| {
        let o = out.to_str().unwrap().to_string();
        ["render", "--run", r, "--out", &o, "--size", "160x90", "--fps", "10", "--speed", "1", "--frames", "--format", format]
            .map(String::from)
    };
    // how long a whole render takes here: the moments are spread over it. The fastest of two
    // (the first pays for cold caches), and after that the fastest render a trial saw finish:
    // on a loaded machine (CI runs the Python tests beside these) a render's time varies by 2x,
    // and moments spread over a slow one would mostly come after a fast one has finished
    let mut whole = f64::INFINITY;
    for _ in 0..2 {
        let _ = std::fs::remove_dir_all(&out);
        let t0 = Instant::now();
        assert!(ftauv(&args("gif").iter().map(String::as_str).collect::<Vec<_>>()).status.success());
        whole = whole.min(t0.elapsed().as_secs_f64());
    }
    let trials: usize = std::env::var("FTAUV_RENDER_TRIALS").ok().and_then(|v| v.parse().ok()).unwrap_or(20);
    let (mut interrupted, mut finished, mut early) = (0, 0, 0);
    for i in 0..trials {
        let _ = std::fs::remove_dir_all(&out);
        let (signal, code) = if i % 2 == 0 { ("INT", 130) } else { ("TERM", 143) };
        let format = if i % 4 < 2 { "gif" } else { "mp4" };
        let mut child = Command::new(env!("CARGO_BIN_EXE_ftauv"))
            .args(args(format))
            .env_remove("DISPLAY")
            .current_dir(env!("CARGO_MANIFEST_DIR"))
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .unwrap();
        let spawned = Instant::now();
        std::thread::sleep(Duration::from_secs_f64(whole * 0.9 * i as f64 / trials as f64));
        let _ = Command::new("kill").args([format!("-{signal}"), child.id().to_string()]).status();
        let sent = Instant::now();
        let status = loop {
            if let Some(s) = child.try_wait().unwrap() {
                break s;
            }
            if sent.elapsed() > Duration::from_secs(10) {
                let _ = child.kill();
                panic!("trial {i} ({signal}, {format}): no exit within 10 s of the signal");
            }
            std::thread::sleep(Duration::from_millis(10));
        };
        if status.code() == Some(0) {
            finished += 1;
            whole = whole.min(spawned.elapsed().as_secs_f64());
            ftauv::io::output::verify(&out).unwrap();
            continue;
        }
        // a signal before the handler is installed (the first milliseconds) takes the default
        // action: the process ends by the signal, before it has written anything
        if std::os::unix::process::ExitStatusExt::signal(&status) == Some(code - 128) {
            assert!(!out.exists(), "trial {i}: killed by the signal after it had opened its output");
            early += 1;
            continue;
        }
        assert_eq!(status.code(), Some(code), "trial {i} ({signal}, {format}): {status:?}");
        interrupted += 1;
        if out.exists() {
            let mut left: Vec<String> = std::fs::read_dir(&out)
                .unwrap()
                .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
                .filter(|n| n != ".ftauv.lock" && n != ".ftauv-files")
                .collect();
            left.sort();
            assert!(left.is_empty() || left == ["failure.json"], "trial {i} ({signal}, {format}): left {left:?}");
            if !left.is_empty() {
                let f: serde_json::Value = serde_json::from_slice(&std::fs::read(out.join("failure.json")).unwrap()).unwrap();
                assert_eq!(f["status"], "interrupted", "trial {i}");
            }
        }
    }
    eprintln!(
        "{trials} trials: {interrupted} interrupted cleanly, {early} stopped by the signal before its handler was installed, {finished} finished first"
    );
    assert!(interrupted >= trials / 2, "{interrupted} of {trials} trials interrupted ({finished} finished first)");
}
