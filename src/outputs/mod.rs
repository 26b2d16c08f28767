//! What runs are written as: CSV and JSON, tables, figures, HTML pages, video.

pub mod error;
pub mod report;
pub mod video;
