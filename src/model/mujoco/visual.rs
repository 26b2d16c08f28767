//! MuJoCo's renderer (`mjv_*` scene, `mjr_*` OpenGL), for a model whose pose the caller sets:
//! [`Renderer`] owns a GL context ([`super::gl::GlContext`]), a copy of the model sized for the
//! requested frame, its data, the abstract scene, camera and options, and the `mjrContext`.
//!
//! Frames: MuJoCo's world W (x north, y west, z up, [`crate::base::frames`]). [`Decor`] adds geoms the
//! model does not have (a path, an arrow) to the scene after `mjv_updateScene`, each in world
//! coordinates (m). [`Renderer::project`] maps a world point to frame pixels with the camera
//! `mjv_updateScene` computed (`mjvGLCamera`: position, forward, up and the near-plane frustum;
//! `mjr_render` widens the frustum to the viewport's aspect ratio), so a test can hold a frame
//! against the log.

use std::ffi::CString;
use std::sync::Arc;

use super::gl::GlContext;
use super::data::Data;
use super::error::MjError;
use super::model::Model;
use super::ffi;
use super::handlers;

/// Something drawn into the scene besides the model, in world coordinates (m); colours RGBA in
/// `[0, 1]`.
#[derive(Clone, Debug)]
pub enum Decor {
    /// A polyline (GL lines: cheap however many segments).
    Path {
        /// Its vertices (world, m).
        points: Vec<[f64; 3]>,
        /// Line width (px).
        width: f64,
        /// Colour.
        rgba: [f32; 4],
    },
    /// A ball.
    Ball {
        /// Centre (world, m).
        at: [f64; 3],
        /// Radius (m).
        radius: f64,
        /// Colour.
        rgba: [f32; 4],
    },
    /// An arrow.
    Arrow {
        /// Tail (world, m).
        from: [f64; 3],
        /// Head (world, m).
        to: [f64; 3],
        /// Thickness (m).
        width: f64,
        /// Colour.
        rgba: [f32; 4],
    },
}

/// How the camera looks at the scene.
#[derive(Clone, Copy, Debug)]
pub struct CameraPose {
    /// The point looked at (world, m).
    pub lookat: [f64; 3],
    /// Distance from it (m).
    pub distance: f64,
    /// Azimuth (deg, about world z).
    pub azimuth: f64,
    /// Elevation (deg; negative looks down).
    pub elevation: f64,
}

/// MuJoCo's renderer on one model, bound to the thread that made it.
pub struct Renderer {
    // drop order: the MuJoCo GL resources first (they need the context current), the context last
    con: Box<ffi::mjrContext>,
    scn: Box<ffi::mjvScene>,
    cam: ffi::mjvCamera,
    opt: ffi::mjvOption,
    data: Data,
    size: (u32, u32),
    gl: GlContext,
}

impl Drop for Renderer {
    fn drop(&mut self) {
        // SAFETY: con and scn were made by mjr_makeContext / mjv_makeScene, are freed once, and
        // the GL context they belong to is still current on this thread (it drops after this).
        unsafe {
            ffi::mjr_freeContext(&mut *self.con);
            ffi::mjv_freeScene(&mut *self.scn);
        }
    }
}

/// Extra geoms the scene holds beyond the model's.
const DECOR_GEOMS: i32 = 6000;

impl Renderer {
    /// A renderer of `model` into frames of `width` x `height` pixels, in `gl` (which must be
    /// current on this thread: it is, from [`GlContext::offscreen`] or [`GlContext::window`]).
    pub fn new(model: &Model, gl: GlContext, width: u32, height: u32) -> Result<Self, MjError> {
        if width == 0 || height == 0 || width > 8192 || height > 8192 {
            return Err(MjError::Graphics(format!("a frame of {width} x {height} pixels: each side must be 1 to 8192")));
        }
        let mut m = model.try_clone()?;
        {
            let vis = &mut m.raw_mut().vis;
            // 4x multisampling of the off-screen buffer: smooth edges
            vis.quality.offsamples = 4;
            let (g, q) = (&mut vis.global, &mut vis.quality);
            if gl.is_window() {
                g.offwidth = g.offwidth.max(width as i32);
                g.offheight = g.offheight.max(height as i32);
            } else {
                // frames are drawn into the off-screen buffer: exactly their size (the model's
                // 1280 x 960 would be cleared and multisampled at every frame for nothing), and
                // the light's shadow map (drawn at every frame, MuJoCo's default 4096 x 4096) at
                // twice the frame's larger side, a power of two from 512 up to the model's size:
                // the same for 1280 x 720, a sixty-fourth of the work for a 160 x 90 thumbnail
                (g.offwidth, g.offheight) = (width as i32, height as i32);
                let side = (2 * width.max(height)).next_power_of_two().max(512) as i32;
                q.shadowsize = q.shadowsize.min(side);
            }
        }
        let data = Data::new(Arc::new(m))?;
        let mut scn: Box<ffi::mjvScene> = Box::default();
        let mut con: Box<ffi::mjrContext> = Box::default();
        let mut cam = ffi::mjvCamera::default();
        let mut opt = ffi::mjvOption::default();
        let mp = data.model().as_ptr();
        // SAFETY: the defaults initialise plain structs; makeScene/makeContext allocate for the
        // valid model mp, with the GL context current on this thread; errors unwind to catch.
        handlers::catch(|| unsafe {
            ffi::mjv_defaultCamera(&mut cam);
            ffi::mjv_defaultOption(&mut opt);
            ffi::mjv_defaultScene(&mut *scn);
            ffi::mjr_defaultContext(&mut *con);
            ffi::mjv_makeScene(mp, &mut *scn, DECOR_GEOMS + 2000);
            ffi::mjr_makeContext(mp, &mut *con, ffi::mjtFontScale__mjFONTSCALE_150 as i32);
        })?;
        if con.offWidth < width as i32 || con.offHeight < height as i32 {
            return Err(MjError::Graphics(format!(
                "MuJoCo made an off-screen buffer of {} x {}, smaller than the {width} x {height} asked for",
                con.offWidth, con.offHeight
            )));
        }
        let mut r = Renderer { con, scn, cam, opt, data, size: (width, height), gl };
        if !r.gl.is_window() {
            // SAFETY: con is a live context; rendering goes to its off-screen buffer.
            handlers::catch(|| unsafe { ffi::mjr_setBuffer(ffi::mjtFramebuffer__mjFB_OFFSCREEN as i32, &mut *r.con) })?;
        }
        Ok(r)
    }

    /// The frame size (px).
    pub fn size(&self) -> (u32, u32) {
        self.size
    }

    /// Resize the frames (a window's framebuffer changed size).
    pub fn set_size(&mut self, width: u32, height: u32) {
        self.size = (width.max(1), height.max(1));
    }

    /// The GL context (for a window's events).
    pub fn gl(&mut self) -> &mut GlContext {
        &mut self.gl
    }

    /// Set the free joint's `qpos` (world position, attitude `w x y z`) and compute the poses of
    /// every body and geom (`mj_forward`).
    pub fn set_qpos(&mut self, qpos: &[f64]) -> Result<(), MjError> {
        let q = self.data.qpos_mut();
        let n = q.len().min(qpos.len());
        q[..n].copy_from_slice(&qpos[..n]);
        self.data.forward()
    }

    /// Draw the scene from `pose` with `decor` added and `overlay` text at the top left.
    pub fn draw(&mut self, pose: &CameraPose, decor: &[Decor], overlay: &str) -> Result<(), MjError> {
        self.cam.type_ = ffi::mjtCamera__mjCAMERA_FREE as i32;
        self.cam.lookat = pose.lookat;
        self.cam.distance = pose.distance;
        self.cam.azimuth = pose.azimuth;
        self.cam.elevation = pose.elevation;
        let (mp, dp) = (self.data.model().as_ptr(), self.data.as_mut_ptr());
        let (opt, cam, scn) = (&self.opt, &mut self.cam, &mut *self.scn);
        // SAFETY: model, data, option, camera and scene are valid; no perturbation object.
        handlers::catch(|| unsafe {
            ffi::mjv_updateScene(mp, dp, opt, std::ptr::null(), cam, ffi::mjtCatBit__mjCAT_ALL as i32, scn)
        })?;
        for d in decor {
            match d {
                Decor::Path { points, width, rgba } => {
                    for w in points.windows(2) {
                        self.add_connector(ffi::mjtGeom__mjGEOM_LINE as i32, *width, w[0], w[1], *rgba);
                    }
                }
                Decor::Ball { at, radius, rgba } => self.add_ball(*at, *radius, *rgba),
                Decor::Arrow { from, to, width, rgba } => {
                    self.add_connector(ffi::mjtGeom__mjGEOM_ARROW as i32, *width, *from, *to, *rgba);
                }
            }
        }
        let viewport = ffi::mjrRect { left: 0, bottom: 0, width: self.size.0 as i32, height: self.size.1 as i32 };
        let text = CString::new(overlay.replace('\0', " ")).unwrap_or_default();
        let (scn, con) = (&mut *self.scn, &*self.con);
        // SAFETY: a valid scene and context, the context current on this thread; the text is
        // NUL-terminated and outlives the call.
        handlers::catch(|| unsafe {
            ffi::mjr_render(viewport, scn, con);
            if !text.as_bytes().is_empty() {
                ffi::mjr_overlay(
                    ffi::mjtFont__mjFONT_NORMAL as i32,
                    ffi::mjtGridPos__mjGRID_TOPLEFT as i32,
                    viewport,
                    text.as_ptr(),
                    std::ptr::null(),
                    con,
                );
            }
        })
    }

    fn add_connector(&mut self, kind: i32, width: f64, a: [f64; 3], b: [f64; 3], rgba: [f32; 4]) {
        let scn = &mut *self.scn;
        if scn.ngeom >= scn.maxgeom || a == b {
            return;
        }
        // SAFETY: ngeom < maxgeom, so geoms + ngeom is inside the scene's geom buffer; initGeom
        // sets every field, makeConnector its type, size, pos and mat.
        unsafe {
            let g = scn.geoms.add(scn.ngeom as usize);
            ffi::mjv_initGeom(g, kind, std::ptr::null(), std::ptr::null(), std::ptr::null(), rgba.as_ptr());
            ffi::mjv_makeConnector(g, kind, width, a[0], a[1], a[2], b[0], b[1], b[2]);
            (*g).category = ffi::mjtCatBit__mjCAT_DECOR as i32;
        }
        scn.ngeom += 1;
    }

    fn add_ball(&mut self, at: [f64; 3], radius: f64, rgba: [f32; 4]) {
        let scn = &mut *self.scn;
        if scn.ngeom >= scn.maxgeom {
            return;
        }
        let size = [radius, radius, radius];
        // SAFETY: ngeom < maxgeom, so the geom is inside the buffer; size, pos and rgba are
        // arrays of the lengths initGeom reads (3, 3, 4); a null mat is the identity.
        unsafe {
            let g = scn.geoms.add(scn.ngeom as usize);
            ffi::mjv_initGeom(g, ffi::mjtGeom__mjGEOM_SPHERE as i32, size.as_ptr(), at.as_ptr(), std::ptr::null(), rgba.as_ptr());
            (*g).category = ffi::mjtCatBit__mjCAT_DECOR as i32;
        }
        scn.ngeom += 1;
    }

    /// The frame just drawn as RGB bytes, top row first (`width * height * 3`).
    pub fn read_rgb(&self, out: &mut Vec<u8>) -> Result<(), MjError> {
        let (w, h) = (self.size.0 as usize, self.size.1 as usize);
        let mut raw = vec![0u8; w * h * 3];
        let viewport = ffi::mjrRect { left: 0, bottom: 0, width: w as i32, height: h as i32 };
        let con = &*self.con;
        // SAFETY: raw holds width*height*3 bytes, as mjr_readPixels writes for this viewport; no
        // depth buffer is asked for.
        handlers::catch(|| unsafe { ffi::mjr_readPixels(raw.as_mut_ptr(), std::ptr::null_mut(), viewport, con) })?;
        out.clear();
        out.reserve(w * h * 3);
        // OpenGL's rows run bottom first
        for row in raw.chunks_exact(w * 3).rev() {
            out.extend_from_slice(row);
        }
        Ok(())
    }

    /// Show the frame just drawn (a window), and process the window's events.
    pub fn present(&mut self) {
        self.gl.present();
    }

    /// Where world point `p` (m) appears in the frame just drawn: `(x, y)` in pixels from the top
    /// left, or `None` behind the camera.
    pub fn project(&self, p: [f64; 3]) -> Option<(f64, f64)> {
        let c = &self.scn.camera[0];
        let v = |a: [f32; 3]| [f64::from(a[0]), f64::from(a[1]), f64::from(a[2])];
        let (pos, fwd, up) = (v(c.pos), v(c.forward), v(c.up));
        let right = [fwd[1] * up[2] - fwd[2] * up[1], fwd[2] * up[0] - fwd[0] * up[2], fwd[0] * up[1] - fwd[1] * up[0]];
        let d = [p[0] - pos[0], p[1] - pos[1], p[2] - pos[2]];
        let dot = |a: [f64; 3], b: [f64; 3]| a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
        let (xc, yc, zc) = (dot(d, right), dot(d, up), dot(d, fwd));
        if zc <= 0.0 {
            return None;
        }
        let (w, h) = (f64::from(self.size.0), f64::from(self.size.1));
        let (near, bottom, top) = (f64::from(c.frustum_near), f64::from(c.frustum_bottom), f64::from(c.frustum_top));
        let half = 0.5 * (top - bottom) * w / h;
        let left = f64::from(c.frustum_center) - half;
        let (xn, yn) = (near * xc / zc, near * yc / zc);
        Some(((xn - left) / (2.0 * half) * w, h - (yn - bottom) / (top - bottom) * h))
    }
}
