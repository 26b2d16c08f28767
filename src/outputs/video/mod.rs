//! A run drawn by MuJoCo's own renderer: `ftauv render` (a logged run into an MP4 or GIF,
//! off-screen and headless, through OSMesa) and `ftauv view` (the co-simulation live in a
//! window).
//!
//! - [`track`]: the logged trajectory (from `timeseries.csv` or a log in memory);
//! - [`shot`]: what a frame shows (vehicle, reference path, flown path, force arrow, camera);
//! - [`encode`]: frames into a video through ffmpeg.

use crate::base::choice::Choice;

pub mod encode;
#[cfg(feature = "mujoco")]
pub mod shot;
pub mod track;

/// Where the camera is.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize)]
#[serde(rename_all = "kebab-case")]
pub enum CameraMode {
    /// Behind and above the vehicle, moving with it.
    Follow,
    /// Still, framing the whole reference path and trajectory.
    Fixed,
}

impl Choice for CameraMode {
    const CHOICES: &'static [(Self, &'static str, &'static str)] = &[
        (CameraMode::Follow, "follow", "Behind and above the vehicle, moving with it"),
        (CameraMode::Fixed, "fixed", "Still, framing the whole reference path and trajectory"),
    ];
}
