//! [`Model`]: an owned, compiled `mjModel`, loaded from an MJCF file, freed in `Drop`.

use std::ffi::CString;
use std::os::raw::c_char;
use std::path::Path;
use std::ptr::NonNull;

use super::error::MjError;
use super::ffi;
use super::handlers;

/// A compiled MuJoCo model (`mjModel*`), owned.
///
/// Read-only while any [`super::data::Data`] borrows it; the setters need `&mut self`.
pub struct Model {
    ptr: NonNull<ffi::mjModel>,
    path: String,
}

// SAFETY: an mjModel is plain heap memory owned by this value; MuJoCo only reads it through
// `const mjModel*` during forward/step, and every mutation here takes `&mut self`. So it may be
// moved to and shared between threads.
unsafe impl Send for Model {}
// SAFETY: see above: shared references only read.
unsafe impl Sync for Model {}

impl Drop for Model {
    fn drop(&mut self) {
        // SAFETY: ptr came from mj_loadXML, is freed exactly once here, and no Data outlives the
        // Model (Data borrows it).
        unsafe { ffi::mj_deleteModel(self.ptr.as_ptr()) }
    }
}

/// Which integrator MuJoCo uses.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Integrator {
    /// Semi-implicit Euler.
    Euler,
    /// Classical RK4.
    Rk4,
}

impl Model {
    /// Load and compile an MJCF (or MJB) file. Errors carry MuJoCo's own message.
    pub fn load(path: &Path) -> Result<Self, MjError> {
        handlers::init()?;
        let shown = path.display().to_string();
        // MuJoCo reads the model and what it includes by path, without limits: check them first
        // (regular files of bounded size; a symlink loop or a device is named as such)
        crate::io::input::mjcf_files::model_files(path).map_err(|e| MjError::File { path: e.path, message: e.message })?;
        let c_path = CString::new(path.to_string_lossy().as_bytes())
            .map_err(|_| MjError::File { path: shown.clone(), message: "path contains a NUL byte".into() })?;
        let mut err = vec![0 as c_char; 1000];
        handlers::take_warnings();
        // SAFETY: c_path is NUL-terminated, vfs may be NULL, err has the length we pass.
        let raw = handlers::catch(|| unsafe {
            ffi::mj_loadXML(c_path.as_ptr(), std::ptr::null(), err.as_mut_ptr(), err.len() as i32)
        })?;
        let Some(ptr) = NonNull::new(raw) else {
            // SAFETY: MuJoCo NUL-terminates the error buffer it was given.
            let msg = unsafe { std::ffi::CStr::from_ptr(err.as_ptr()) }.to_string_lossy().trim().replace('\n', " ");
            return Err(MjError::Load { path: shown, message: if msg.is_empty() { "unknown error".into() } else { msg } });
        };
        handlers::take_warnings();
        Ok(Model { ptr, path: shown })
    }

    /// An independent copy (`mj_copyModel`), to be configured without touching `self`.
    pub(crate) fn try_clone(&self) -> Result<Model, MjError> {
        // SAFETY: self is a valid compiled model; a NULL destination makes MuJoCo allocate one.
        let raw = handlers::catch(|| unsafe { ffi::mj_copyModel(std::ptr::null_mut(), self.as_ptr()) })?;
        let ptr = NonNull::new(raw).ok_or(MjError::Allocation)?;
        Ok(Model { ptr, path: self.path.clone() })
    }

    /// The file it was loaded from.
    pub fn path(&self) -> &str {
        &self.path
    }

    pub(super) fn raw(&self) -> &ffi::mjModel {
        // SAFETY: ptr is valid for the life of self; shared access only reads.
        unsafe { self.ptr.as_ref() }
    }

    pub(super) fn raw_mut(&mut self) -> &mut ffi::mjModel {
        // SAFETY: ptr is valid and uniquely borrowed through &mut self (no Data can exist).
        unsafe { self.ptr.as_mut() }
    }

    pub(super) fn as_ptr(&self) -> *const ffi::mjModel {
        self.ptr.as_ptr()
    }

    /// Number of position coordinates.
    pub fn nq(&self) -> usize {
        self.raw().nq as usize
    }

    /// Number of degrees of freedom.
    pub fn nv(&self) -> usize {
        self.raw().nv as usize
    }

    /// Number of actuators.
    pub fn nu(&self) -> usize {
        self.raw().nu as usize
    }

    /// Number of bodies (including the world body).
    pub(crate) fn nbody(&self) -> usize {
        self.raw().nbody as usize
    }

    /// Simulation step (s).
    pub fn timestep(&self) -> f64 {
        self.raw().opt.timestep
    }

    /// Set the simulation step (s).
    pub fn set_timestep(&mut self, dt: f64) {
        self.raw_mut().opt.timestep = dt;
    }

    /// The integrator.
    pub fn integrator(&self) -> Option<Integrator> {
        match self.raw().opt.integrator as u32 {
            ffi::mjtIntegrator__mjINT_EULER => Some(Integrator::Euler),
            ffi::mjtIntegrator__mjINT_RK4 => Some(Integrator::Rk4),
            _ => None,
        }
    }

    /// Select the integrator.
    pub fn set_integrator(&mut self, i: Integrator) {
        self.raw_mut().opt.integrator = match i {
            Integrator::Euler => ffi::mjtIntegrator__mjINT_EULER,
            Integrator::Rk4 => ffi::mjtIntegrator__mjINT_RK4,
        } as i32;
    }

    /// Set an integrator id that MuJoCo does not know (for tests of the error path).
    #[doc(hidden)]
    pub fn set_invalid_integrator(&mut self) {
        self.raw_mut().opt.integrator = 99;
    }

    /// `opt.gravity` (m/s^2), MuJoCo world frame.
    pub fn gravity(&self) -> [f64; 3] {
        self.raw().opt.gravity
    }

    /// `opt.density` and `opt.viscosity` of the medium.
    pub fn medium(&self) -> (f64, f64) {
        (self.raw().opt.density, self.raw().opt.viscosity)
    }

    fn name2id(&self, kind: u32, name: &str) -> Option<usize> {
        let c = CString::new(name).ok()?;
        // SAFETY: valid model, NUL-terminated name.
        let id = unsafe { ffi::mj_name2id(self.as_ptr(), kind as i32, c.as_ptr()) };
        (id >= 0).then_some(id as usize)
    }

    /// Id of the body named `name`.
    pub fn body_id(&self, name: &str) -> Option<usize> {
        self.name2id(ffi::mjtObj__mjOBJ_BODY, name)
    }

    /// Id of the site named `name`.
    pub fn site_id(&self, name: &str) -> Option<usize> {
        self.name2id(ffi::mjtObj__mjOBJ_SITE, name)
    }

    /// The values of the custom numeric field `name`.
    pub fn numeric(&self, name: &str) -> Option<&[f64]> {
        let id = self.name2id(ffi::mjtObj__mjOBJ_NUMERIC, name)?;
        let m = self.raw();
        // SAFETY: id < nnumeric; numeric_adr/size index into numeric_data (nnumericdata long).
        unsafe {
            let adr = *m.numeric_adr.add(id) as usize;
            let size = *m.numeric_size.add(id) as usize;
            Some(std::slice::from_raw_parts(m.numeric_data.add(adr), size))
        }
    }

    /// Mass of body `id` (kg).
    pub fn body_mass(&self, id: usize) -> f64 {
        assert!(id < self.nbody());
        // SAFETY: id < nbody, body_mass has nbody entries.
        unsafe { *self.raw().body_mass.add(id) }
    }

    fn body_vec3(&self, f: *const f64, id: usize) -> [f64; 3] {
        assert!(id < self.nbody());
        // SAFETY: id < nbody and the field has 3 entries per body.
        unsafe { [*f.add(3 * id), *f.add(3 * id + 1), *f.add(3 * id + 2)] }
    }

    /// Principal inertia of body `id` (kg m^2), in its inertial frame.
    pub(crate) fn body_inertia(&self, id: usize) -> [f64; 3] {
        self.body_vec3(self.raw().body_inertia, id)
    }

    /// Centre of mass of body `id` in its body frame (m).
    pub(crate) fn body_ipos(&self, id: usize) -> [f64; 3] {
        self.body_vec3(self.raw().body_ipos, id)
    }

    /// Orientation of body `id`'s inertial frame relative to its body frame, `[w x y z]`.
    pub(crate) fn body_iquat(&self, id: usize) -> [f64; 4] {
        assert!(id < self.nbody());
        let q = self.raw().body_iquat;
        // SAFETY: id < nbody, 4 entries per body.
        unsafe { [*q.add(4 * id), *q.add(4 * id + 1), *q.add(4 * id + 2), *q.add(4 * id + 3)] }
    }

    /// Body owning site `id`, and the site's position in that body's frame (m).
    pub fn site(&self, id: usize) -> (usize, [f64; 3]) {
        let m = self.raw();
        assert!(id < m.nsite as usize);
        // SAFETY: id < nsite; site_bodyid has nsite entries, site_pos 3 per site.
        unsafe {
            (*m.site_bodyid.add(id) as usize, [*m.site_pos.add(3 * id), *m.site_pos.add(3 * id + 1), *m.site_pos.add(3 * id + 2)])
        }
    }

    /// Orientation of site `id` relative to its body's frame, `[w x y z]` (its z axis is the
    /// axis a thruster site points along).
    pub fn site_quat(&self, id: usize) -> [f64; 4] {
        let m = self.raw();
        assert!(id < m.nsite as usize);
        let q = m.site_quat;
        // SAFETY: id < nsite; site_quat has 4 entries per site.
        unsafe { [*q.add(4 * id), *q.add(4 * id + 1), *q.add(4 * id + 2), *q.add(4 * id + 3)] }
    }

    /// Actuator `id` as MJCF declared it (`id < nu`).
    pub fn actuator(&self, id: usize) -> Actuator {
        let m = self.raw();
        assert!(id < self.nu());
        let nuser = m.nuser_actuator.max(0) as usize;
        // SAFETY: id < nu; every actuator_* array has nu rows of the documented widths (trnid 2,
        // ctrlrange 2, gear 6, gainprm mjNGAIN = 10, user nuser_actuator); mj_id2name returns
        // null or a NUL-terminated string owned by the model.
        unsafe {
            let name = ffi::mj_id2name(self.as_ptr(), ffi::mjtObj__mjOBJ_ACTUATOR as i32, id as i32);
            let name = (!name.is_null()).then(|| std::ffi::CStr::from_ptr(name).to_string_lossy().into_owned());
            let trn = *m.actuator_trntype.add(id) as u32;
            let site = (trn == ffi::mjtTrn__mjTRN_SITE).then(|| *m.actuator_trnid.add(2 * id) as usize);
            let gear = std::slice::from_raw_parts(m.actuator_gear.add(6 * id), 6);
            let range = std::slice::from_raw_parts(m.actuator_ctrlrange.add(2 * id), 2);
            Actuator {
                name,
                site,
                gear: [gear[0], gear[1], gear[2], gear[3], gear[4], gear[5]],
                ctrl_limited: *m.actuator_ctrllimited.add(id) != 0,
                ctrl_range: [range[0], range[1]],
                plain_motor: *m.actuator_dyntype.add(id) as u32 == ffi::mjtDyn__mjDYN_NONE
                    && *m.actuator_gaintype.add(id) as u32 == ffi::mjtGain__mjGAIN_FIXED
                    && *m.actuator_biastype.add(id) as u32 == ffi::mjtBias__mjBIAS_NONE
                    && *m.actuator_gainprm.add(10 * id) == 1.0,
                user: std::slice::from_raw_parts(m.actuator_user.add(nuser * id), nuser).to_vec(),
            }
        }
    }

    /// The body that carries the model's first joint, if that joint is free (the vehicle).
    pub(crate) fn free_body(&self) -> Option<usize> {
        let m = self.raw();
        if m.njnt < 1 {
            return None;
        }
        // SAFETY: njnt >= 1; jnt_type/jnt_bodyid have njnt entries.
        let (kind, body) = unsafe { (*m.jnt_type as u32, *m.jnt_bodyid) };
        (kind == ffi::mjtJoint__mjJNT_FREE && body >= 1).then_some(body as usize)
    }

    /// The name of body `id`, if it has one.
    pub(crate) fn body_name(&self, id: usize) -> Option<String> {
        if id >= self.nbody() {
            return None;
        }
        // SAFETY: valid model and id < nbody; MuJoCo returns NULL or a NUL-terminated name that
        // lives as long as the model.
        let p = unsafe { ffi::mj_id2name(self.as_ptr(), ffi::mjtObj__mjOBJ_BODY as i32, id as i32) };
        if p.is_null() {
            return None;
        }
        // SAFETY: non-NULL, NUL-terminated (see above).
        Some(unsafe { std::ffi::CStr::from_ptr(p) }.to_string_lossy().into_owned())
    }

    /// Make this model copy actuator-free for simulation: `nu = 0`, so that MuJoCo neither
    /// computes the actuators' transmissions nor allocates their data. Only for a copy that no
    /// `Data` has been made from yet, and only when no sensor could refer to an actuator (the model
    /// has no sensors); returns whether it was done. The actuators' arrays stay in the model's
    /// buffer (read before, by [`Model::actuator`]) and are freed with it.
    pub(crate) fn drop_actuators(&mut self) -> bool {
        let ptr = self.ptr.as_ptr();
        // SAFETY: &mut self excludes readers, and the caller makes no Data from this copy before
        // (Data::new takes the model by Arc after configuration); every engine loop over actuators
        // (transmission, actuation, ctrl/act arrays in mj_makeData) is bounded by nu, and with no
        // sensors nothing else indexes actuator arrays; the buffer itself is unchanged.
        unsafe {
            let m = &mut *ptr;
            if m.nsensor != 0 || m.na != 0 {
                return false;
            }
            m.nu = 0;
        }
        true
    }

    /// Replace the mass (kg) and principal inertia (kg m^2) of body `id`, then recompute the
    /// model's derived constants (`mj_setConst`) so that nothing cached from the old values
    /// remains.
    pub(crate) fn set_body_inertia(&mut self, id: usize, mass: f64, inertia: [f64; 3]) -> Result<(), MjError> {
        assert!(id < self.nbody());
        let ptr = self.ptr.as_ptr();
        // SAFETY: id < nbody; body_mass has 1 and body_inertia 3 entries per body; &mut self
        // excludes readers. mj_setConst needs a scratch mjData of this model, made and freed here.
        unsafe {
            let m = &mut *ptr;
            *m.body_mass.add(id) = mass;
            for (k, v) in inertia.iter().enumerate() {
                *m.body_inertia.add(3 * id + k) = *v;
            }
            let d = handlers::catch(|| ffi::mj_makeData(ptr))?;
            if d.is_null() {
                return Err(MjError::Allocation);
            }
            let r = handlers::catch(|| ffi::mj_setConst(ptr, d));
            ffi::mj_deleteData(d);
            r
        }
    }

    /// Make every dof "non-simple", so that MuJoCo's factorisation and solves use the
    /// off-diagonal entries of `qM` (needed when the passive hook edits them).
    pub(crate) fn disable_simple_dofs(&mut self) {
        let nv = self.nv();
        let m = self.raw_mut();
        // SAFETY: dof_simplenum has nv entries; &mut self excludes concurrent readers.
        unsafe { std::slice::from_raw_parts_mut(m.dof_simplenum, nv).fill(0) }
    }
}

/// One actuator of a compiled model (what a thruster needs of it).
#[derive(Clone, Debug, PartialEq)]
pub struct Actuator {
    /// Its name, if it has one.
    pub name: Option<String>,
    /// The site it acts at, when its transmission is a site.
    pub site: Option<usize>,
    /// `gear`: the wrench per unit control, in the site's frame (force, then moment).
    pub gear: [f64; 6],
    /// Whether `ctrlrange` applies.
    pub ctrl_limited: bool,
    /// `ctrlrange`: `[min, max]` control.
    pub ctrl_range: [f64; 2],
    /// A plain motor: no activation dynamics, fixed gain 1, no bias (force = gear x ctrl).
    pub plain_motor: bool,
    /// `user` (nuser_actuator values).
    pub user: Vec<f64>,
}
