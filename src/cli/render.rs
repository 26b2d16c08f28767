//! `ftauv render --run DIR`: a logged run (its `timeseries.csv`) drawn by MuJoCo's own renderer,
//! off-screen in software (OSMesa: no display, no GPU), into `render.mp4` or `render.gif`, with
//! the reference path, the flown path, the applied wrench and a camera that follows the vehicle
//! (or a fixed one). Writes into `--out`: the video, `render.json` (what produced it and the time
//! of every frame), optionally `frames/NNNNNN.png`, and `manifest.json` last.

use super::choice::choice;
use std::path::PathBuf;

use clap::Args;

use super::shared::Failure;
use ftauv::outputs::video::CameraMode;

/// Arguments of `render`.
#[derive(Args, Debug)]
pub struct RenderArgs {
    /// A run's output directory (with `timeseries.csv`; `summary.json`, if there, names the run).
    #[arg(long)]
    pub run: PathBuf,
    /// The vehicle's MJCF model.
    #[arg(long, default_value = "models/kambara.xml")]
    pub model: PathBuf,
    /// Output directory (default: `results/render-<run directory's name>`).
    #[arg(long)]
    pub out: Option<PathBuf>,
    /// The video's format.
    #[arg(long, value_enum, default_value_t = VideoFormat::Mp4)]
    pub format: VideoFormat,
    /// Frame size `WIDTHxHEIGHT` (px), each side 16 to 4096.
    #[arg(long, default_value = "960x540", value_parser = parse_size)]
    pub size: (u32, u32),
    /// Frames per second of video, in [1, 240].
    #[arg(long, default_value_t = 30.0)]
    pub fps: f64,
    /// Simulated seconds per second of video, in [0.001, 1000]. The frame count (the run's
    /// duration x fps / speed + 1) must be at most 100000, and frames x width x height at most
    /// 4e10 pixels (about 10 min of 1920x1080 at 30 fps); with `--frames` or `--frames-only`, at
    /// most 20000 frames and 1e10 pixels.
    #[arg(long, default_value_t = 4.0)]
    pub speed: f64,
    /// Camera.
    #[arg(long, value_parser = choice::<CameraMode>(), default_value = "follow")]
    pub camera: CameraMode,
    /// Also write every frame as `frames/NNNNNN.png`.
    #[arg(long)]
    pub frames: bool,
    /// Write the PNG frames only, no video (needs no ffmpeg).
    #[arg(long)]
    pub frames_only: bool,
}

/// A video format.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum VideoFormat {
    /// H.264 in MP4.
    Mp4,
    /// Animated GIF.
    Gif,
}

pub(super) fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let (w, h) =
        s.split_once('x').ok_or_else(|| format!("`{}`: a size is WIDTHxHEIGHT, e.g. 960x540", ftauv::io::input::shown(s)))?;
    let p = |v: &str| v.trim().parse::<u32>().ok().filter(|v| (16..=4096).contains(v));
    match (p(w), p(h)) {
        (Some(w), Some(h)) => Ok((w, h)),
        _ => Err(format!("`{}`: each side must be a whole number of pixels from 16 to 4096", ftauv::io::input::shown(s))),
    }
}

/// `--speed` (of `render` and `view`): in (0, 1000] simulated seconds per second.
pub(super) fn check_speed(speed: f64) -> Result<(), Failure> {
    if speed.is_finite() && speed > 0.0 && speed <= 1000.0 {
        Ok(())
    } else {
        Err(Failure::Usage(anyhow::anyhow!(
            "--speed {} must lie in (0, 1000] simulated seconds per second",
            ftauv::io::input::num(speed)
        )))
    }
}

/// The most frames a video may have.
pub const MAX_FRAMES: u64 = 100_000;
/// The most pixels (frames x width x height) a video may have: about 10 min of 1920 x 1080 at
/// 30 fps, and about 1.7 h of rendering at the 34 ms per 640 x 360 frame measured here.
pub const MAX_PIXELS: f64 = 4e10;
/// The most PNG frames `--frames` or `--frames-only` may write.
pub const MAX_PNG_FRAMES: u64 = 20_000;
/// The most pixels those PNG frames may have (30 GB of raw RGB; PNG is smaller).
pub const MAX_PNG_PIXELS: f64 = 1e10;

/// The frame count of a render of `span_s` seconds of a run at `fps` and `speed`, checked
/// against the bounds above before anything is allocated.
fn frame_count(a: &RenderArgs, span_s: f64) -> Result<usize, Failure> {
    let n = (span_s * a.fps / a.speed + 1e-9).floor() + 1.0;
    let pixels = n * f64::from(a.size.0) * f64::from(a.size.1);
    let png = a.frames || a.frames_only;
    let (max_n, max_px, what) =
        if png { (MAX_PNG_FRAMES, MAX_PNG_PIXELS, "PNG frames (--frames/--frames-only)") } else { (MAX_FRAMES, MAX_PIXELS, "frames") };
    if n > max_n as f64 || pixels > max_px {
        return Err(Failure::Usage(anyhow::anyhow!(
            "the render would have {} {what} ({} s of the run x --fps {} / --speed {}) of {}x{} px, {} pixels in all; the most is {max_n} {what} and {} pixels: raise --speed, lower --fps or --size",
            ftauv::io::input::num(n),
            ftauv::io::input::num(span_s),
            ftauv::io::input::num(a.fps),
            ftauv::io::input::num(a.speed),
            a.size.0,
            a.size.1,
            ftauv::io::input::num(pixels),
            ftauv::io::input::num(max_px)
        )));
    }
    Ok(n as usize)
}

/// Run `render`.
pub fn render(a: &RenderArgs) -> Result<(), Failure> {
    let usage = |m: String| Failure::Usage(anyhow::anyhow!(m));
    if !(a.fps.is_finite() && (1.0..=240.0).contains(&a.fps)) {
        return Err(usage(format!("--fps {} must lie in [1, 240]", ftauv::io::input::num(a.fps))));
    }
    if !(a.speed.is_finite() && (1e-3..=1000.0).contains(&a.speed)) {
        return Err(usage(format!(
            "--speed {} must lie in [0.001, 1000] simulated seconds per second of video",
            ftauv::io::input::num(a.speed)
        )));
    }
    if a.format == VideoFormat::Mp4 && !a.frames_only && (!a.size.0.is_multiple_of(2) || !a.size.1.is_multiple_of(2)) {
        return Err(usage(format!("--size {}x{}: an MP4 needs an even width and height", a.size.0, a.size.1)));
    }
    let ts = a.run.join("timeseries.csv");
    if !ts.is_file() {
        let why = if ts.exists() { "its timeseries.csv is not a regular file" } else { "no timeseries.csv" };
        return Err(usage(format!("{}: {why} (give --run a run's output directory)", a.run.display())));
    }
    let name = a.run.file_name().map_or_else(|| "run".to_string(), |n| n.to_string_lossy().into_owned());
    let out = a.out.clone().unwrap_or_else(|| PathBuf::from(format!("results/render-{name}")));
    // the output directory is cleared and written: it must not be the run's, nor inside it,
    // nor around it
    if ftauv::io::output::nested(&out, &a.run) {
        return Err(usage(format!(
            "--out {} and --run {} are the same directory or one holds the other: the render would clear or write into its own input; choose another --out",
            out.display(),
            a.run.display()
        )));
    }
    let track = ftauv::outputs::video::track::Track::from_csv(&ts).map_err(|e| Failure::Usage(e.into()))?;
    let (t0, t1) = track.span();
    let n = frame_count(a, t1 - t0)?;
    imp::render(a, &track, n, &out)
}

#[cfg(feature = "mujoco")]
pub(super) use imp::write_png;

#[cfg(feature = "mujoco")]
mod imp {
    use std::path::Path;

    use crate::cli::shared::Failure;
use super::RenderArgs;
use super::VideoFormat;
    use ftauv::model::mujoco::{GlContext, Model, Renderer};
    use ftauv::io::output::OutDir;
    use ftauv::outputs::video::encode::{Encoder, Format};
    use ftauv::outputs::video::shot::{Shot, frame_indices};
    use ftauv::outputs::video::track::Track;

    /// `scheme, scenario, plant` from the run's summary.json, if it has one.
    fn label(run: &Path) -> (String, String) {
        let v: Option<serde_json::Value> =
            std::fs::read(run.join("summary.json")).ok().and_then(|b| serde_json::from_slice(&b).ok());
        let get = |k: &str| v.as_ref().and_then(|v| v.get(k)).and_then(|s| s.as_str()).map(str::to_string);
        match (get("scheme"), get("scenario"), get("plant")) {
            (Some(s), Some(c), Some(p)) => (s.clone(), format!("{s}, {c}, {p} plant")),
            _ => (String::new(), run.display().to_string()),
        }
    }

    /// The render was stopped by a signal.
    #[derive(Debug, thiserror::Error)]
    #[error("interrupted")]
    struct Stopped;

    pub(super) fn render(a: &RenderArgs, track: &Track, n: usize, out: &Path) -> Result<(), Failure> {
        // from here a signal only asks to stop: the renderer is made, used and dropped on this
        // thread, which stops between frames (a process exit while OSMesa renders on another
        // thread crashes or deadlocks in its teardown)
        let grace = ftauv::io::output::signals::Grace::register();
        let model = Model::load(&a.model).map_err(|e| Failure::Usage(e.into()))?;
        let (w, h) = a.size;
        let (scheme, text) = label(&a.run);
        let c = ftauv::outputs::report::style::scheme_colour(&scheme);
        let shot = Shot::new(track, a.camera, &text, (c.0, c.1, c.2));
        let frames = frame_indices(track, a.fps, a.speed);
        debug_assert_eq!(frames.len(), n);
        let dir = OutDir::open(out).map_err(crate::cli::shared::output_failure)?;
        // a signal stops the render between frames, on this thread: the renderer and ffmpeg
        // are torn down here before the signal handler records the interruption and exits
        let stop = grace.stop_flag();
        let stopped = || stop.load(std::sync::atomic::Ordering::SeqCst);
        let gl = GlContext::offscreen(w, h).map_err(|e| Failure::Runtime(e.into()))?;
        let mut renderer = Renderer::new(&model, gl, w, h).map_err(|e| Failure::Runtime(e.into()))?;
        let ext = match a.format {
            VideoFormat::Mp4 => "mp4",
            VideoFormat::Gif => "gif",
        };
        let video = format!("render.{ext}");
        let note = format!("   x{}", ftauv::io::input::num(a.speed));
        let mut rgb = vec![];
        let mut draw = |k: usize, rgb: &mut Vec<u8>| -> anyhow::Result<()> {
            if stopped() {
                return Err(Stopped.into());
            }
            shot.draw(&mut renderer, track, k, &note)?;
            renderer.read_rgb(rgb)?;
            Ok(())
        };
        let result: anyhow::Result<()> = (|| {
            if a.frames_only {
                for (i, &k) in frames.iter().enumerate() {
                    draw(k, &mut rgb)?;
                    dir.put(format!("frames/{i:06}.png"), |p| write_png(p, &rgb, w, h))?;
                }
            } else {
                let format = Format::of(Path::new(&video))?;
                dir.put(&video, |p| -> anyhow::Result<()> {
                    let mut enc = Encoder::start(p, format, w, h, a.fps)?;
                    for (i, &k) in frames.iter().enumerate() {
                        draw(k, &mut rgb)?;
                        enc.push(&rgb)?;
                        if a.frames {
                            dir.put(format!("frames/{i:06}.png"), |p| write_png(p, &rgb, w, h))?;
                        }
                    }
                    enc.finish_unless(stop)?;
                    Ok(())
                })?;
            }
            if stopped() {
                return Err(Stopped.into());
            }
            let times: Vec<f64> = frames.iter().map(|&k| track.poses[k].t).collect();
            let info = serde_json::json!({
                "run": a.run.display().to_string(),
                "timeseries_sha256": track.sha256,
                "model": a.model.display().to_string(),
                "video": if a.frames_only { serde_json::Value::Null } else { video.clone().into() },
                "size_px": [w, h],
                "fps": a.fps,
                "speed": a.speed,
                "camera": a.camera,
                "frames": frames.len(),
                "frame_t_s": times,
                "renderer": "MuJoCo 2.2.2 mjr_render, OSMesa (software) off-screen",
                "provenance": {
                    "version": env!("CARGO_PKG_VERSION"),
                    "git": ftauv::io::provenance::GIT,
                    "command": ftauv::io::provenance::command_line(),
                },
            });
            dir.put_bytes("render.json", (serde_json::to_string_pretty(&info)? + "\n").as_bytes())?;
            Ok(())
        })();
        // the renderer (and its OpenGL context) goes on this thread, before anything else
        drop(draw);
        drop(renderer);
        if grace.leave() {
            // a signal asked to stop: the handler removes what this render wrote, records the
            // interruption and exits with 128 + the signal
            let _dir = dir;
            grace.drained();
            loop {
                std::thread::park();
            }
        }
        match result {
            Ok(()) => {
                dir.finish().map_err(Failure::runtime)?;
                ftauv::outln!(
                    "{} frames ({w} x {h}, {} fps, x{}) of {}; wrote {}/{}render.json, manifest.json",
                    frames.len(),
                    a.fps,
                    ftauv::io::input::num(a.speed),
                    a.run.display(),
                    out.display(),
                    if a.frames_only { "frames/, ".to_string() } else { format!("{video}, ") }
                );
                Ok(())
            }
            Err(e) => {
                let msg = format!("{e:#}");
                let _ = dir.fail(&msg, serde_json::json!({"run": a.run.display().to_string()}));
                Err(Failure::Runtime(e))
            }
        }
    }

    /// A frame as a PNG (tiny-skia's encoder, through resvg).
    pub(crate) fn write_png(path: &Path, rgb: &[u8], w: u32, h: u32) -> anyhow::Result<()> {
        let mut rgba = Vec::with_capacity(rgb.len() / 3 * 4);
        for p in rgb.chunks_exact(3) {
            rgba.extend_from_slice(&[p[0], p[1], p[2], 255]);
        }
        let size = resvg::tiny_skia::IntSize::from_wh(w, h).ok_or_else(|| anyhow::anyhow!("a frame of {w} x {h}"))?;
        let pix = resvg::tiny_skia::Pixmap::from_vec(rgba, size).ok_or_else(|| anyhow::anyhow!("a frame of {w} x {h}"))?;
        std::fs::write(path, pix.encode_png().map_err(|e| anyhow::anyhow!("encoding a frame: {e}"))?)
            .map_err(|e| anyhow::anyhow!("cannot write {}: {e}", path.display()))?;
        Ok(())
    }
}

#[cfg(not(feature = "mujoco"))]
mod imp {
    use crate::cli::shared::Failure;
use super::RenderArgs;

    pub(super) fn render(_: &RenderArgs, _: &ftauv::outputs::video::track::Track, _: usize, _: &std::path::Path) -> Result<(), Failure> {
        Err(crate::cli::shared::experiment_failure(ftauv::sim::experiment::ExperimentError::NoMujoco))
    }
}
