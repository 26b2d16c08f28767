//! What a frame of `render` and `view` shows: the vehicle (the MJCF model) at a logged pose,
//! the reference path `r_d` (51) in white, the path flown so far in the scheme's colour
//! ([`crate::outputs::report::style`]), the target `r_d(t)` as a white ball, the track's wrench
//! (applied in `render`, commanded in `view`) as arrows from the CG: the force `τ₁` red (1 m per
//! `force_scale` N), the moment `τ₂` green along its axis (1 m per `moment_scale` N m), each at
//! most 3 m; and the time and run at the top left.
//!
//! Frames: the log is in the paper's NED frame; MuJoCo's world is `T r` with
//! `T = diag(1, -1, -1)` ([`crate::base::frames`]), and the MJCF body frame is `T` of the paper's.
//! The camera looks at the vehicle from a fixed direction ([`CameraMode::Follow`]) or at the
//! whole path from afar ([`CameraMode::Fixed`]).

use nalgebra::Vector3;

pub use super::CameraMode;
use super::track::{Pose, Track};
use crate::base::frames::{flip, quat_paper_to_mujoco};
use crate::model::mujoco::{CameraPose, Decor, MjError, Renderer};

/// How a run is shown.
#[derive(Clone, Debug)]
pub struct Shot {
    /// Camera.
    pub camera: CameraMode,
    /// Follow camera's distance (m).
    pub distance: f64,
    /// The run, as the overlay names it.
    pub label: String,
    /// Colour of the flown path (the scheme's).
    pub trail: [f32; 4],
    /// Newtons per metre of the force arrow.
    pub force_scale: f64,
    /// Newton metres per metre of the moment arrow.
    pub moment_scale: f64,
    /// The reference path in MuJoCo's world (m), thinned.
    reference: Vec<[f64; 3]>,
    /// The fixed camera's pose.
    overview: CameraPose,
}

/// MuJoCo's world coordinates of a NED position.
pub fn world(r: &Vector3<f64>) -> [f64; 3] {
    let w = flip(r);
    [w.x, w.y, w.z]
}

/// The free joint's `qpos` (world position, MuJoCo attitude `w x y z`) of a logged pose.
pub fn qpos(p: &Pose) -> [f64; 7] {
    let q = quat_paper_to_mujoco(&p.q);
    let r = world(&p.r);
    [r[0], r[1], r[2], q.eta, q.eps.x, q.eps.y, q.eps.z]
}

/// Where a body-frame point `b` (m, the paper's body frame) of the vehicle is in MuJoCo's
/// world at pose `p`.
pub fn body_point(p: &Pose, b: &Vector3<f64>) -> [f64; 3] {
    world(&(p.r + p.q.rot() * b))
}

/// At most `n` of `v`'s elements, evenly spaced, the last included.
fn thinned<T: Copy>(v: &[T], n: usize) -> Vec<T> {
    let step = (v.len() / n.max(1)).max(1);
    let mut out: Vec<T> = v.iter().step_by(step).copied().collect();
    if !(v.len() - 1).is_multiple_of(step)
        && let Some(l) = v.last()
    {
        out.push(*l);
    }
    out
}

impl Shot {
    /// The shot of `track`, labelled `label`, its path in `rgb` (0-255).
    pub fn new(track: &Track, camera: CameraMode, label: &str, rgb: (u8, u8, u8)) -> Self {
        let reference: Vec<[f64; 3]> = thinned(&track.poses, 900).iter().map(|p| world(&p.r_d)).collect();
        let (mut lo, mut hi) = ([f64::INFINITY; 3], [f64::NEG_INFINITY; 3]);
        for p in track.poses.iter().flat_map(|p| [world(&p.r), world(&p.r_d)]) {
            for i in 0..3 {
                lo[i] = lo[i].min(p[i]);
                hi[i] = hi[i].max(p[i]);
            }
        }
        let centre = [0, 1, 2].map(|i| 0.5 * (lo[i] + hi[i]));
        let extent = (0..3).map(|i| hi[i] - lo[i]).fold(2.0, f64::max);
        let c = |x: u8| f32::from(x) / 255.0;
        Shot {
            camera,
            distance: 7.0,
            label: label.to_string(),
            trail: [c(rgb.0), c(rgb.1), c(rgb.2), 1.0],
            force_scale: 400.0,
            moment_scale: 100.0,
            reference,
            // MuJoCo's default 45 deg vertical field of view: the path's extent fits across the frame
            overview: CameraPose { lookat: centre, distance: 1.2 * extent, azimuth: 135.0, elevation: -30.0 },
        }
    }

    /// The camera at pose `p`.
    pub fn camera_at(&self, p: &Pose) -> CameraPose {
        match self.camera {
            CameraMode::Follow => CameraPose { lookat: world(&p.r), distance: self.distance, azimuth: 135.0, elevation: -20.0 },
            CameraMode::Fixed => self.overview,
        }
    }

    /// The geoms drawn besides the vehicle at instant `k` of `track`.
    pub(crate) fn decor_at(&self, track: &Track, k: usize) -> Vec<Decor> {
        let p = &track.poses[k];
        let flown: Vec<[f64; 3]> = thinned(&track.poses[..=k], 500).iter().map(|p| world(&p.r)).collect();
        let at = world(&p.r);
        let d = world(&p.r_d);
        // the ball keeps about the same size on screen however far the camera is
        let s = (self.camera_at(p).distance / 7.0).max(1.0);
        // arrows of at most 3 m (a commanded force can be far past the limits)
        let arrow = |v: Vector3<f64>| world(&(p.r + v * (3.0 / v.norm()).min(1.0)));
        let f = arrow(p.q.rot() * p.force / self.force_scale);
        let m = arrow(p.q.rot() * p.moment / self.moment_scale);
        vec![
            Decor::Path { points: self.reference.clone(), width: 2.0, rgba: [0.92, 0.92, 0.95, 0.9] },
            Decor::Path { points: flown, width: 3.0, rgba: self.trail },
            Decor::Ball { at: d, radius: 0.06 * s, rgba: [1.0, 1.0, 1.0, 1.0] },
            Decor::Arrow { from: at, to: f, width: 0.05 * s.sqrt(), rgba: [0.9, 0.15, 0.1, 1.0] },
            Decor::Arrow { from: at, to: m, width: 0.04 * s.sqrt(), rgba: [0.2, 0.85, 0.3, 1.0] },
        ]
    }

    /// Draw instant `k` of `track` with `renderer`.
    pub fn draw(&self, renderer: &mut Renderer, track: &Track, k: usize, note: &str) -> Result<(), MjError> {
        let p = &track.poses[k];
        renderer.set_qpos(&qpos(p))?;
        let text = format!("t = {:6.2} s   {}{note}", p.t, self.label);
        renderer.draw(&self.camera_at(p), &self.decor_at(track, k), &text)
    }
}

/// The log instants a video of `track` at `fps` frames per second shows, `speed` simulated
/// seconds per second of video: frame `i` shows the instant nearest to `t_0 + i speed / fps`,
/// up to the last instant.
pub fn frame_indices(track: &Track, fps: f64, speed: f64) -> Vec<usize> {
    let (t0, t1) = track.span();
    let n = ((t1 - t0) * fps / speed + 1e-9).floor() as usize + 1;
    (0..n).map(|i| track.index_at(t0 + i as f64 * speed / fps)).collect()
}
