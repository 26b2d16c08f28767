//! Errors reported by MuJoCo, with MuJoCo's own text.

/// Something MuJoCo refused or reported.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum MjError {
    /// The loaded library is not the version the bindings were generated for.
    #[error(
        "MuJoCo version mismatch: the library reports {library} but ftauv needs 2.2.2 (headers {header}); install Debian's libmujoco-dev 2.2.2"
    )]
    Version {
        /// `mj_version()` of the loaded library (222 = 2.2.2).
        library: i32,
        /// `mjVERSION_HEADER` of the headers.
        header: i32,
    },
    /// The model file does not exist or cannot be named to C.
    #[error("model file {path}: {message}")]
    File {
        /// Path as given.
        path: String,
        /// What is wrong.
        message: String,
    },
    /// `mj_loadXML` failed; `message` is MuJoCo's error text.
    #[error("cannot load model {path}: {message}")]
    Load {
        /// Path as given.
        path: String,
        /// MuJoCo's message (schema violation, parse error, ...).
        message: String,
    },
    /// `mj_makeData` failed.
    #[error("MuJoCo could not allocate memory for the model or its data")]
    Allocation,
    /// The model lacks something ftauv needs.
    #[error("model {path}: {message}")]
    Model {
        /// Path.
        path: String,
        /// What is missing or wrong.
        message: String,
    },
    /// A fatal MuJoCo error (`mju_error`) during a call; the data is no longer usable.
    #[error("MuJoCo error: {0}")]
    Fatal(String),
    /// A MuJoCo warning during a step (e.g. a bad acceleration made MuJoCo reset the state).
    #[error("MuJoCo warning at t = {time:.4} s: {kind}{}", if .message.is_empty() { String::new() } else { format!(" ({})", .message) })]
    Warning {
        /// Simulation time (s).
        time: f64,
        /// Which warning counters rose (`mjWARN_BADQACC`, ...), comma-separated.
        kind: String,
        /// MuJoCo's text, if it printed one.
        message: String,
    },
    /// No OpenGL context for the renderer: a library, a display or a context is missing.
    #[error("{0}")]
    Graphics(String),
    /// The data was poisoned by an earlier fatal error.
    #[error("MuJoCo data unusable after an earlier fatal error")]
    Poisoned,
}

/// The payload of an unwinding `mju_error` (raised by the error handler, caught by
/// [`super::handlers::catch`]).
pub(crate) struct MjFatal(pub String);
