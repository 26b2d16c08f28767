//! What can go wrong when a result is written: the output directory, a file, a CSV or JSON
//! document, a figure (drawing, its font, its raster), a video (ffmpeg), or a logged trajectory
//! read back to be drawn. One typed error for the outputs layer and the studies above it; the
//! command line maps it to its exit codes.

use crate::io::output::OutputError;

/// Writing a result failed.
#[derive(Debug, thiserror::Error)]
pub enum WriteError {
    /// The output directory (its lock, its in-progress list, a rename into place, the manifest).
    #[error(transparent)]
    Output(#[from] OutputError),
    /// A file could not be written.
    #[error("cannot write {path}: {cause}")]
    File {
        /// The file.
        path: String,
        /// Why.
        cause: std::io::Error,
    },
    /// A CSV file could not be written.
    #[error("cannot write {path}: {cause}")]
    Csv {
        /// The file.
        path: String,
        /// Why.
        cause: csv::Error,
    },
    /// A CSV table could not be made in memory.
    #[error("cannot write a CSV table: {0}")]
    Table(#[from] csv::Error),
    /// A JSON document could not be serialised.
    #[error(transparent)]
    Json(#[from] serde_json::Error),
    /// The plotting backend failed.
    #[error("drawing failed: {0}")]
    Draw(String),
    /// A figure could not be drawn (the failure inside names why).
    #[error("cannot draw {path}: {cause}")]
    Figure {
        /// The figure's file.
        path: String,
        /// Why.
        cause: Box<WriteError>,
    },
    /// The figures' font is missing or unusable.
    #[error("{0}")]
    Font(String),
    /// An SVG figure could not be read or rasterised to PNG.
    #[error("{0}")]
    Raster(String),
    /// The video encoder (ffmpeg) is missing, failed or was interrupted.
    #[error("{0}")]
    Video(String),
    /// A logged trajectory (`timeseries.csv`) that cannot be read back to be drawn.
    #[error("{0}")]
    Track(String),
    /// What the output shows is not in the run (a thruster figure of a run without thrusters).
    #[error("{0}")]
    Missing(String),
}

impl WriteError {
    /// A CSV table in memory that cannot be taken out of its writer.
    pub fn table<W>(e: csv::IntoInnerError<W>) -> WriteError {
        WriteError::Table(e.into_error().into())
    }

    /// `cannot write {path}: {cause}`.
    pub fn file(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> WriteError + '_ {
        move |cause| WriteError::File { path: path.display().to_string(), cause }
    }

    /// `cannot write {path}: {cause}` for a CSV writer.
    pub fn csv(path: &std::path::Path) -> impl FnOnce(csv::Error) -> WriteError + '_ {
        move |cause| WriteError::Csv { path: path.display().to_string(), cause }
    }
}
