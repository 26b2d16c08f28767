//! Frames into a video file through `ffmpeg` (Debian `ffmpeg`), which reads raw RGB frames on
//! its standard input: H.264 in MP4 (`yuv420p`, CRF 20, `+faststart`) or an animated GIF with
//! a palette made from the frames themselves. ffmpeg is told to be bit-exact and to write no
//! metadata, so the same frames give the same bytes. A stopped or failed encoding leaves no
//! file (the caller writes into a temporary path that is renamed only on success).

use std::io::Write;
use std::path::Path;
use std::process::{Child, ChildStdin, Command, Stdio};

use crate::outputs::error::WriteError;

/// The container and codec, from the output's extension.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Format {
    /// H.264 in MP4.
    Mp4,
    /// Animated GIF.
    Gif,
}

impl Format {
    /// The format of a file name (`.mp4` or `.gif`).
    pub fn of(path: &Path) -> Result<Self, WriteError> {
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase).as_deref() {
            Some("mp4") => Ok(Format::Mp4),
            Some("gif") => Ok(Format::Gif),
            _ => Err(WriteError::Video(format!("{}: a video is written as .mp4 or .gif", path.display()))),
        }
    }
}

/// An ffmpeg process encoding frames into a file.
pub struct Encoder {
    child: Option<Child>,
    stdin: Option<ChildStdin>,
    frame_bytes: usize,
    frames: usize,
}

impl Encoder {
    /// Start encoding `width` x `height` RGB frames at `fps` into `path` as `format`.
    pub fn start(path: &Path, format: Format, width: u32, height: u32, fps: f64) -> Result<Self, WriteError> {
        if format == Format::Mp4 && (!width.is_multiple_of(2) || !height.is_multiple_of(2)) {
            return Err(WriteError::Video(format!("an MP4 (yuv420p) needs an even width and height, not {width} x {height}")));
        }
        let mut cmd = Command::new("ffmpeg");
        cmd.args(["-hide_banner", "-loglevel", "error", "-nostdin", "-y"])
            .args(["-f", "rawvideo", "-pix_fmt", "rgb24", "-s", &format!("{width}x{height}"), "-r", &format!("{fps}")])
            .args(["-i", "pipe:0", "-map_metadata", "-1", "-fflags", "+bitexact", "-flags:v", "+bitexact"]);
        match format {
            Format::Mp4 => cmd.args(["-c:v", "libx264", "-preset", "medium", "-crf", "20", "-pix_fmt", "yuv420p"]).args([
                "-movflags",
                "+faststart",
                "-f",
                "mp4",
            ]),
            Format::Gif => cmd
                .args(["-vf", "split[a][b];[a]palettegen=stats_mode=full[p];[b][p]paletteuse=dither=bayer:bayer_scale=3"])
                .args(["-f", "gif"]),
        };
        cmd.arg(path).stdin(Stdio::piped()).stdout(Stdio::null()).stderr(Stdio::piped());
        let mut child = cmd.spawn().map_err(|e| {
            if e.kind() == std::io::ErrorKind::NotFound {
                WriteError::Video("a video needs ffmpeg: apt-get install -y ffmpeg (or write PNG frames only with --frames-only)".into())
            } else {
                WriteError::Video(format!("cannot start ffmpeg: {e}"))
            }
        })?;
        let stdin = child.stdin.take();
        Ok(Encoder { child: Some(child), stdin, frame_bytes: width as usize * height as usize * 3, frames: 0 })
    }

    /// Add one frame (RGB, top row first).
    pub fn push(&mut self, rgb: &[u8]) -> Result<(), WriteError> {
        if rgb.len() != self.frame_bytes {
            return Err(WriteError::Video(format!("a frame of {} bytes, not {}", rgb.len(), self.frame_bytes)));
        }
        let Some(stdin) = self.stdin.as_mut() else { return Err(WriteError::Video("the encoder is closed".into())) };
        if stdin.write_all(rgb).is_err() {
            // ffmpeg stopped: its own message says why
            return Err(self.failure());
        }
        self.frames += 1;
        Ok(())
    }

    /// Close ffmpeg's input and wait for it: its status and what it said.
    fn wait(&mut self) -> Result<std::process::Output, WriteError> {
        self.stdin = None;
        let child = self.child.take().ok_or_else(|| WriteError::Video("the encoder is closed".into()))?;
        child.wait_with_output().map_err(|e| WriteError::Video(format!("ffmpeg failed: {e}")))
    }

    fn failure(&mut self) -> WriteError {
        match self.wait() {
            Ok(o) => WriteError::Video(format!("ffmpeg failed ({}): {}", o.status, String::from_utf8_lossy(&o.stderr).trim())),
            Err(e) => WriteError::Video(format!("ffmpeg failed: {e}")),
        }
    }

    /// Close the input and wait for ffmpeg to write the file; returns the number of frames.
    pub fn finish(self) -> Result<usize, WriteError> {
        self.finish_unless(&std::sync::atomic::AtomicBool::new(false))
    }

    /// As [`Encoder::finish`], but once `stop` is set (a signal) ffmpeg is killed and this
    /// returns an error within about 20 ms: a GIF's palette pass can take seconds.
    pub fn finish_unless(mut self, stop: &std::sync::atomic::AtomicBool) -> Result<usize, WriteError> {
        use std::io::Read;
        self.stdin = None;
        let mut child = self.child.take().ok_or_else(|| WriteError::Video("the encoder is closed".into()))?;
        // ffmpeg's messages, read beside the wait so that a full pipe never blocks it
        let reader = child.stderr.take().map(|mut e| {
            std::thread::spawn(move || {
                let mut s = Vec::new();
                let _ = e.read_to_end(&mut s);
                s
            })
        });
        let status = loop {
            if let Some(st) = child.try_wait().map_err(|e| WriteError::Video(format!("ffmpeg failed: {e}")))? {
                break st;
            }
            if stop.load(std::sync::atomic::Ordering::SeqCst) {
                let _ = child.kill();
                let _ = child.wait();
                return Err(WriteError::Video("interrupted while ffmpeg was writing the video".into()));
            }
            std::thread::sleep(std::time::Duration::from_millis(20));
        };
        let stderr = reader.and_then(|r| r.join().ok()).unwrap_or_default();
        if !status.success() {
            return Err(WriteError::Video(format!("ffmpeg failed ({status}): {}", String::from_utf8_lossy(&stderr).trim())));
        }
        Ok(self.frames)
    }
}

impl Drop for Encoder {
    fn drop(&mut self) {
        // not finished (an error on the way): stop ffmpeg; the caller removes its partial file
        self.stdin = None;
        if let Some(mut c) = self.child.take() {
            let _ = c.kill();
            let _ = c.wait();
        }
    }
}
