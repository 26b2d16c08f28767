//! [`Data`]: an owned `mjData` that keeps its [`Model`] alive (an `Arc`), freed in `Drop`, with
//! checked `step`/`forward`: a fatal MuJoCo error or any raised warning counter (e.g. the silent
//! state reset after a bad `qacc`) is returned as an error, never passed off as a result.

use std::ptr::NonNull;
use std::sync::Arc;

use super::passive::{self, PassiveHook};
use super::error::MjError;
use super::model::Model;
use super::ffi;
use super::handlers;

/// Simulation state of one model (`mjData*`), owned.
pub struct Data {
    ptr: NonNull<ffi::mjData>,
    /// Shared, read-only: MuJoCo only reads the model during a step, and nothing can mutate a
    /// model inside an `Arc` (the setters take `&mut Model`).
    model: Arc<Model>,
    poisoned: bool,
}

// SAFETY: an mjData is plain heap memory owned by this value and only touched through &mut self
// (or &self for reads); MuJoCo keeps no thread affinity; the model is an Arc of a Send + Sync
// Model. Moving it to another thread is safe.
unsafe impl Send for Data {}

impl Drop for Data {
    fn drop(&mut self) {
        // SAFETY: ptr came from mj_makeData and is freed exactly once, before the Arc of its
        // model is released (fields drop after this body).
        unsafe { ffi::mj_deleteData(self.ptr.as_ptr()) }
    }
}

const WARNING_NAMES: [&str; 8] = [
    "mjWARN_INERTIA (near-singular inertia)",
    "mjWARN_CONTACTFULL",
    "mjWARN_CNSTRFULL",
    "mjWARN_VGEOMFULL",
    "mjWARN_BADQPOS (bad qpos: MuJoCo reset the state)",
    "mjWARN_BADQVEL (bad qvel: MuJoCo reset the state)",
    "mjWARN_BADQACC (bad qacc: MuJoCo reset the state)",
    "mjWARN_BADCTRL (bad control)",
];

impl Data {
    /// Allocate data for `model`, at its reference configuration; the data keeps the model alive.
    pub fn new(model: Arc<Model>) -> Result<Self, MjError> {
        // SAFETY: model is a valid compiled model.
        let raw = handlers::catch(|| unsafe { ffi::mj_makeData(model.as_ptr()) })?;
        let ptr = NonNull::new(raw).ok_or(MjError::Allocation)?;
        Ok(Data { ptr, model, poisoned: false })
    }

    /// The model.
    pub fn model(&self) -> &Model {
        &self.model
    }

    fn raw(&self) -> &ffi::mjData {
        // SAFETY: valid for the life of self.
        unsafe { self.ptr.as_ref() }
    }

    pub(super) fn as_mut_ptr(&mut self) -> *mut ffi::mjData {
        self.ptr.as_ptr()
    }

    fn raw_mut(&mut self) -> &mut ffi::mjData {
        // SAFETY: valid and uniquely borrowed.
        unsafe { self.ptr.as_mut() }
    }

    /// Simulation time (s).
    pub fn time(&self) -> f64 {
        self.raw().time
    }

    /// Set the simulation time (s).
    pub(crate) fn set_time(&mut self, t: f64) {
        self.raw_mut().time = t;
    }

    /// `qpos` (nq).
    pub fn qpos(&self) -> &[f64] {
        // SAFETY: qpos has nq entries for the life of self.
        unsafe { std::slice::from_raw_parts(self.raw().qpos, self.model.nq()) }
    }

    /// `qpos` (nq), writable.
    pub fn qpos_mut(&mut self) -> &mut [f64] {
        let n = self.model.nq();
        // SAFETY: qpos has nq entries, uniquely borrowed.
        unsafe { std::slice::from_raw_parts_mut(self.raw_mut().qpos, n) }
    }

    /// `qvel` (nv).
    pub fn qvel(&self) -> &[f64] {
        // SAFETY: qvel has nv entries.
        unsafe { std::slice::from_raw_parts(self.raw().qvel, self.model.nv()) }
    }

    /// `qvel` (nv), writable.
    pub fn qvel_mut(&mut self) -> &mut [f64] {
        let n = self.model.nv();
        // SAFETY: qvel has nv entries, uniquely borrowed.
        unsafe { std::slice::from_raw_parts_mut(self.raw_mut().qvel, n) }
    }

    /// `qacc` (nv) of the last evaluation.
    pub fn qacc(&self) -> &[f64] {
        // SAFETY: qacc has nv entries.
        unsafe { std::slice::from_raw_parts(self.raw().qacc, self.model.nv()) }
    }

    /// `qfrc_bias` (nv): Coriolis, centrifugal and gravitational generalized forces of the last
    /// evaluation (left-hand side of `M qacc + qfrc_bias = qfrc_total`).
    pub(crate) fn qfrc_bias(&self) -> &[f64] {
        // SAFETY: qfrc_bias has nv entries.
        unsafe { std::slice::from_raw_parts(self.raw().qfrc_bias, self.model.nv()) }
    }

    /// `ctrl` (nu), writable.
    pub fn ctrl_mut(&mut self) -> &mut [f64] {
        let n = self.model.nu();
        // SAFETY: ctrl has nu entries, uniquely borrowed.
        unsafe { std::slice::from_raw_parts_mut(self.raw_mut().ctrl, n) }
    }

    /// `qfrc_actuator` (nv) of the last evaluation.
    pub fn qfrc_actuator(&self) -> &[f64] {
        // SAFETY: qfrc_actuator has nv entries.
        unsafe { std::slice::from_raw_parts(self.raw().qfrc_actuator, self.model.nv()) }
    }

    /// `xfrc_applied` (nbody x 6: world-frame force, torque at each body's COM), writable.
    pub fn xfrc_applied_mut(&mut self) -> &mut [f64] {
        let n = 6 * self.model.nbody();
        // SAFETY: xfrc_applied has 6 nbody entries, uniquely borrowed.
        unsafe { std::slice::from_raw_parts_mut(self.raw_mut().xfrc_applied, n) }
    }

    /// Zero MuJoCo's warning counters.
    fn clear_warnings(&mut self) {
        for w in self.raw_mut().warning.iter_mut() {
            w.number = 0;
        }
        handlers::take_warnings();
    }

    /// Turn raised warning counters into an error.
    fn check_warnings(&mut self) -> Result<(), MjError> {
        let time = self.time();
        if !self.raw().warning.iter().any(|w| w.number > 0) {
            handlers::take_warnings();
            return Ok(());
        }
        let raised: Vec<&str> = (self.raw().warning.iter().enumerate())
            .filter(|(_, w)| w.number > 0)
            .map(|(i, _)| WARNING_NAMES.get(i).copied().unwrap_or("unknown warning"))
            .collect();
        let messages = handlers::take_warnings();
        if !raised.is_empty() {
            self.clear_warnings();
            return Err(MjError::Warning { time, kind: raised.join(", "), message: messages.join("; ") });
        }
        Ok(())
    }

    fn checked(&mut self, call: impl FnOnce(*const ffi::mjModel, *mut ffi::mjData)) -> Result<(), MjError> {
        if self.poisoned {
            return Err(MjError::Poisoned);
        }
        self.clear_warnings();
        let (m, d) = (self.model.as_ptr(), self.ptr.as_ptr());
        if let Err(e) = handlers::catch(|| call(m, d)) {
            self.poisoned = true;
            return Err(e);
        }
        self.check_warnings()
    }

    /// `mj_forward`: evaluate the dynamics at the current state.
    pub fn forward(&mut self) -> Result<(), MjError> {
        // SAFETY: m and d are the valid model/data pair of self.
        self.checked(|m, d| unsafe { ffi::mj_forward(m, d) })
    }

    /// `mj_step` (no passive hook on this thread: the process-global callback does nothing).
    pub fn step(&mut self) -> Result<(), MjError> {
        // SAFETY: m and d are the valid model/data pair of self.
        self.checked(|m, d| unsafe { ffi::mj_step(m, d) })
    }

    /// `mj_step` with `hook` called at every evaluation of the passive forces (every RK4 stage).
    /// The hook is active on the calling thread only, for this call only.
    pub fn step_with(&mut self, hook: &mut dyn PassiveHook) -> Result<(), MjError> {
        let d = self.ptr.as_ptr();
        // SAFETY: m and d are the valid model/data pair of self; the hook outlives the call.
        let r = passive::with_hook(d, hook, || self.checked(|m, d| unsafe { ffi::mj_step(m, d) }));
        self.resume_hook_panic(r)
    }

    /// `mj_forward` with `hook` as the passive hook (one evaluation of the dynamics at the
    /// current state, with the plugin's forces).
    pub fn forward_with(&mut self, hook: &mut dyn PassiveHook) -> Result<(), MjError> {
        let d = self.ptr.as_ptr();
        // SAFETY: m and d are the valid model/data pair of self; the hook outlives the call.
        let r = passive::with_hook(d, hook, || self.checked(|m, d| unsafe { ffi::mj_forward(m, d) }));
        self.resume_hook_panic(r)
    }

    /// A hook that panicked left the evaluation unfinished (its remaining stages skipped): poison
    /// the data, then resume the hook's first panic.
    fn resume_hook_panic(&mut self, r: Result<Result<(), MjError>, passive::HookPanic>) -> Result<(), MjError> {
        match r {
            Ok(r) => r,
            Err(p) => {
                self.poisoned = true;
                std::panic::resume_unwind(p.0)
            }
        }
    }

    /// `mj_resetData`: back to the model's reference configuration, time 0.
    pub fn reset(&mut self) {
        // SAFETY: valid pair; resetting also clears the stack after a fatal error.
        unsafe { ffi::mj_resetData(self.model.as_ptr(), self.ptr.as_ptr()) };
        self.poisoned = false;
    }
}
