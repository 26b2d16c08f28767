//! OpenGL contexts for MuJoCo's renderer (`mjr_*`), which draws into whatever context is current
//! on the calling thread; MuJoCo 2.2's own loader then finds the GL functions through
//! `OSMesaGetProcAddress`, `eglGetProcAddress` or `glXGetProcAddressARB`.
//!
//! - [`GlContext::offscreen`]: Mesa's off-screen renderer (OSMesa, Debian `libosmesa6`), in
//!   software: no display, no GPU. Used by `ftauv render`.
//! - [`GlContext::window`]: a GLFW window (Debian `libglfw3`), for `ftauv view`: needs a display
//!   (`DISPLAY`, or Xvfb).
//!
//! Both libraries are opened at run time (`dlopen`, through `libloading`), so that ftauv runs
//! without them and only these commands ask for them, naming the package. A context is bound to
//! the thread that made it (the type is neither `Send` nor `Sync`).

use std::ffi::{CString, c_void};
use std::marker::PhantomData;

use super::error::MjError;

/// A missing library or a context that cannot be made.
fn gl_error(message: String) -> MjError {
    MjError::Graphics(message)
}

type OsMesaCreate = unsafe extern "C" fn(u32, i32, i32, i32, *mut c_void) -> *mut c_void;
type OsMesaMakeCurrent = unsafe extern "C" fn(*mut c_void, *mut c_void, u32, i32, i32) -> u8;
type OsMesaDestroy = unsafe extern "C" fn(*mut c_void);

type GlfwInit = unsafe extern "C" fn() -> i32;
type GlfwTerminate = unsafe extern "C" fn();
type GlfwWindowHint = unsafe extern "C" fn(i32, i32);
type GlfwCreateWindow = unsafe extern "C" fn(i32, i32, *const i8, *mut c_void, *mut c_void) -> *mut c_void;
type GlfwDestroyWindow = unsafe extern "C" fn(*mut c_void);
type GlfwMakeContextCurrent = unsafe extern "C" fn(*mut c_void);
type GlfwSwapInterval = unsafe extern "C" fn(i32);
type GlfwSwapBuffers = unsafe extern "C" fn(*mut c_void);
type GlfwPollEvents = unsafe extern "C" fn();
type GlfwWindowShouldClose = unsafe extern "C" fn(*mut c_void) -> i32;
type GlfwGetKey = unsafe extern "C" fn(*mut c_void, i32) -> i32;
type GlfwGetFramebufferSize = unsafe extern "C" fn(*mut c_void, *mut i32, *mut i32);

const OSMESA_RGBA: u32 = 0x1908;
const GL_UNSIGNED_BYTE: u32 = 0x1401;
const GLFW_VISIBLE: i32 = 0x0002_0004;
const GLFW_SAMPLES: i32 = 0x0002_100D;
const GLFW_PRESS: i32 = 1;

/// A key `view` reads.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Key {
    /// Space: pause and resume.
    Space,
    /// Escape: quit.
    Escape,
    /// Right arrow: faster.
    Right,
    /// Left arrow: slower.
    Left,
}

impl Key {
    fn code(self) -> i32 {
        match self {
            Key::Space => 32,
            Key::Escape => 256,
            Key::Right => 262,
            Key::Left => 263,
        }
    }
}

fn open(names: &[&str], package: &str) -> Result<libloading::Library, MjError> {
    let mut last = String::new();
    for n in names {
        // SAFETY: loading a system library runs its initialisers; Mesa's and GLFW's have no
        // preconditions on the process.
        match unsafe { libloading::Library::new(n) } {
            Ok(l) => return Ok(l),
            Err(e) => last = e.to_string(),
        }
    }
    Err(gl_error(format!("cannot open {} ({last}): apt-get install -y {package}", names.join(" or "))))
}

fn symbol<T: Copy>(lib: &libloading::Library, name: &str) -> Result<T, MjError> {
    // SAFETY: each T used here is the C signature of the named function as declared in
    // GL/osmesa.h or GLFW/glfw3.h.
    unsafe { lib.get::<T>(name.as_bytes()) }.map(|s| *s).map_err(|e| gl_error(format!("{name}: {e}")))
}

enum Kind {
    Osmesa { ctx: *mut c_void, _buffer: Vec<u8>, destroy: OsMesaDestroy },
    Glfw { window: *mut c_void, api: Box<Glfw> },
}

struct Glfw {
    terminate: GlfwTerminate,
    destroy: GlfwDestroyWindow,
    swap: GlfwSwapBuffers,
    poll: GlfwPollEvents,
    should_close: GlfwWindowShouldClose,
    get_key: GlfwGetKey,
    fb_size: GlfwGetFramebufferSize,
}

/// An OpenGL context, current on the thread that made it, until dropped.
pub struct GlContext {
    kind: Kind,
    // keeps the library loaded while the context lives (dropped last)
    _lib: libloading::Library,
    // raw pointers already make this !Send and !Sync; said again for the reader
    _thread_bound: PhantomData<*mut ()>,
}

impl GlContext {
    /// A software context of `width` x `height` pixels with no display (OSMesa), made current.
    pub fn offscreen(width: u32, height: u32) -> Result<Self, MjError> {
        let lib = open(&["libOSMesa.so.8", "libOSMesa.so.6", "libOSMesa.so"], "libosmesa6")?;
        let create: OsMesaCreate = symbol(&lib, "OSMesaCreateContextExt")?;
        let make_current: OsMesaMakeCurrent = symbol(&lib, "OSMesaMakeCurrent")?;
        let destroy: OsMesaDestroy = symbol(&lib, "OSMesaDestroyContext")?;
        // SAFETY: OSMesaCreateContextExt with a format, depth/stencil/accum bits and no share list.
        let ctx = unsafe { create(OSMESA_RGBA, 24, 8, 0, std::ptr::null_mut()) };
        if ctx.is_null() {
            return Err(gl_error("OSMesa could not create a context".into()));
        }
        let mut buffer = vec![0u8; width as usize * height as usize * 4];
        // SAFETY: ctx is a live context; buffer holds width*height RGBA bytes and lives as long
        // as the context (it is kept in the returned value and dropped after the context).
        let ok = unsafe { make_current(ctx, buffer.as_mut_ptr().cast(), GL_UNSIGNED_BYTE, width as i32, height as i32) };
        if ok == 0 {
            // SAFETY: ctx is live and destroyed once.
            unsafe { destroy(ctx) };
            return Err(gl_error("OSMesa could not make its context current".into()));
        }
        Ok(GlContext { kind: Kind::Osmesa { ctx, _buffer: buffer, destroy }, _lib: lib, _thread_bound: PhantomData })
    }

    /// A window `title` of `width` x `height` pixels with its context made current (GLFW; needs a
    /// display), vsync on.
    pub fn window(width: u32, height: u32, title: &str) -> Result<Self, MjError> {
        if std::env::var_os("DISPLAY").is_none() && std::env::var_os("WAYLAND_DISPLAY").is_none() {
            return Err(gl_error(
                "no display (DISPLAY is not set): run on a desktop, or under a virtual one with xvfb-run -a; for video without a display use `ftauv render`".into(),
            ));
        }
        let lib = open(&["libglfw.so.3", "libglfw.so"], "libglfw3")?;
        let init: GlfwInit = symbol(&lib, "glfwInit")?;
        let hint: GlfwWindowHint = symbol(&lib, "glfwWindowHint")?;
        let create: GlfwCreateWindow = symbol(&lib, "glfwCreateWindow")?;
        let make_current: GlfwMakeContextCurrent = symbol(&lib, "glfwMakeContextCurrent")?;
        let interval: GlfwSwapInterval = symbol(&lib, "glfwSwapInterval")?;
        let api = Box::new(Glfw {
            terminate: symbol(&lib, "glfwTerminate")?,
            destroy: symbol(&lib, "glfwDestroyWindow")?,
            swap: symbol(&lib, "glfwSwapBuffers")?,
            poll: symbol(&lib, "glfwPollEvents")?,
            should_close: symbol(&lib, "glfwWindowShouldClose")?,
            get_key: symbol(&lib, "glfwGetKey")?,
            fb_size: symbol(&lib, "glfwGetFramebufferSize")?,
        });
        // SAFETY: glfwInit may be called from the main thread at any time; it returns 0 on failure.
        if unsafe { init() } == 0 {
            return Err(gl_error("GLFW could not initialise (no usable display?)".into()));
        }
        let c_title = CString::new(title.replace('\0', " ")).unwrap_or_default();
        // SAFETY: GLFW is initialised; the hints are valid GLFW hint names; the title is a
        // NUL-terminated string valid for the call; no monitor and no share.
        let window = unsafe {
            hint(GLFW_VISIBLE, 1);
            hint(GLFW_SAMPLES, 4);
            create(width as i32, height as i32, c_title.as_ptr(), std::ptr::null_mut(), std::ptr::null_mut())
        };
        if window.is_null() {
            // SAFETY: GLFW is initialised and terminated once.
            unsafe { (api.terminate)() };
            return Err(gl_error("GLFW could not open a window with an OpenGL context".into()));
        }
        // SAFETY: window is live; making its context current on this thread and setting vsync.
        unsafe {
            make_current(window);
            interval(1);
        }
        Ok(GlContext { kind: Kind::Glfw { window, api }, _lib: lib, _thread_bound: PhantomData })
    }

    /// For a window: show what was drawn, and process its events. Nothing for an off-screen context.
    pub fn present(&mut self) {
        if let Kind::Glfw { window, api } = &self.kind {
            // SAFETY: window is live and its context current on this thread.
            unsafe {
                (api.swap)(*window);
                (api.poll)();
            }
        }
    }

    /// Whether the user asked to close the window (never for an off-screen context).
    pub fn should_close(&self) -> bool {
        match &self.kind {
            // SAFETY: window is live.
            Kind::Glfw { window, api } => unsafe { (api.should_close)(*window) != 0 },
            Kind::Osmesa { .. } => false,
        }
    }

    /// Whether `key` is held down (never for an off-screen context).
    pub fn key_down(&self, key: Key) -> bool {
        match &self.kind {
            // SAFETY: window is live; the key code is a valid GLFW key.
            Kind::Glfw { window, api } => unsafe { (api.get_key)(*window, key.code()) == GLFW_PRESS },
            Kind::Osmesa { .. } => false,
        }
    }

    /// The size of a window's framebuffer (px), or `None` for an off-screen context.
    pub fn framebuffer_size(&self) -> Option<(u32, u32)> {
        match &self.kind {
            Kind::Glfw { window, api } => {
                let (mut w, mut h) = (0, 0);
                // SAFETY: window is live; w and h are valid out-pointers.
                unsafe { (api.fb_size)(*window, &mut w, &mut h) };
                Some((w.max(1) as u32, h.max(1) as u32))
            }
            Kind::Osmesa { .. } => None,
        }
    }

    /// Whether this context draws into a window (else off-screen).
    pub(crate) fn is_window(&self) -> bool {
        matches!(self.kind, Kind::Glfw { .. })
    }
}

impl Drop for GlContext {
    fn drop(&mut self) {
        match &self.kind {
            // SAFETY: the context is live and destroyed once; its buffer is freed after this.
            Kind::Osmesa { ctx, destroy, .. } => unsafe { destroy(*ctx) },
            // SAFETY: the window is live, destroyed once, then GLFW terminated once.
            Kind::Glfw { window, api } => unsafe {
                (api.destroy)(*window);
                (api.terminate)();
            },
        }
    }
}
