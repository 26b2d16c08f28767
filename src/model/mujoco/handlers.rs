//! MuJoCo's error and warning handlers, the version check, and the process-global passive-force
//! callback, installed once per process before any model is loaded.
//!
//! - `mju_user_error`: MuJoCo's default prints, waits on stdin (`getchar`) and exits. Ours
//!   unwinds (ABI `C-unwind`; `libmujoco` carries unwind tables) with an [`MjFatal`] payload,
//!   without running the panic hook, to the [`catch`] around the MuJoCo call, which returns
//!   [`MjError::Fatal`]. MuJoCo's internals are then inconsistent: the data is poisoned.
//! - `mju_user_warning`: records the text in a thread-local buffer (nothing goes to stdout or to
//!   `MUJOCO_LOG.TXT`); the caller turns warning counters into errors after each step.
//! - `mjcb_passive`: the [`super::passive`] trampoline, which dispatches to the hook of the plant
//!   stepping on the calling thread.

use std::cell::RefCell;
use std::ffi::CStr;
use std::os::raw::c_char;
use std::panic::{AssertUnwindSafe, catch_unwind, resume_unwind};
use std::sync::OnceLock;

use super::error::{MjError, MjFatal};
use super::ffi;


thread_local! {
    static WARNINGS: RefCell<Vec<String>> = const { RefCell::new(Vec::new()) };
}

fn text(msg: *const c_char) -> String {
    if msg.is_null() {
        return String::new();
    }
    // SAFETY: MuJoCo passes a NUL-terminated message buffer valid for the duration of the call.
    unsafe { CStr::from_ptr(msg) }.to_string_lossy().trim().to_string()
}

/// MuJoCo's error handler: unwinds with [`MjFatal`].
///
/// # Safety
/// Called by MuJoCo only, with a NUL-terminated message (or NULL), inside a MuJoCo call made
/// through [`catch`], which stops the unwinding.
unsafe extern "C-unwind" fn on_error(msg: *const c_char) {
    // Must not return (mju_error would continue). resume_unwind skips the panic hook.
    resume_unwind(Box::new(MjFatal(text(msg))));
}

/// MuJoCo's warning handler: records the text for this thread.
///
/// # Safety
/// Called by MuJoCo only, with a NUL-terminated message (or NULL).
unsafe extern "C-unwind" fn on_warning(msg: *const c_char) {
    let t = text(msg);
    WARNINGS.with(|w| w.borrow_mut().push(t));
}

/// Take the warning texts MuJoCo reported on this thread since the last call.
pub(crate) fn take_warnings() -> Vec<String> {
    WARNINGS.with(|w| std::mem::take(&mut *w.borrow_mut()))
}

/// Run a MuJoCo call, turning an unwinding `mju_error` into [`MjError::Fatal`].
pub fn catch<T>(f: impl FnOnce() -> T) -> Result<T, MjError> {
    match catch_unwind(AssertUnwindSafe(f)) {
        Ok(v) => Ok(v),
        Err(payload) => match payload.downcast::<MjFatal>() {
            Ok(fatal) => Err(MjError::Fatal(fatal.0)),
            // a Rust panic (a bug), not a MuJoCo error: keep unwinding
            Err(other) => resume_unwind(other),
        },
    }
}

static INIT: OnceLock<Result<(), MjError>> = OnceLock::new();

/// Check the library version and install the handlers and the passive callback (once).
pub fn init() -> Result<(), MjError> {
    INIT.get_or_init(|| {
        // SAFETY: mj_version has no preconditions.
        let library = unsafe { ffi::mj_version() };
        let header = ffi::mjVERSION_HEADER as i32;
        if library != 222 || header != 222 {
            return Err(MjError::Version { library, header });
        }
        // SAFETY: writing MuJoCo's global hook pointers once, before any other MuJoCo call of this
        // process (OnceLock serialises concurrent first calls); the functions never return
        // normally from an error and are valid for the life of the process.
        unsafe {
            ffi::mju_user_error = Some(on_error);
            ffi::mju_user_warning = Some(on_warning);
            ffi::mjcb_passive = Some(super::passive::trampoline);
        }
        Ok(())
    })
    .clone()
}
