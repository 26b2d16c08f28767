//! `report.html` of the Python package's studies (`ftauv.tune`, `ftauv.fair`): the page the
//! crate writes beside every `report.md` (`ftauv::outputs::report::html::page`: the markdown
//! through pulldown-cmark, the page reporting on itself), without interactive plots.

use pyo3::prelude::*;

use crate::doc::value_error;

/// The page of `markdown` titled `title`, with `footer` (what produced it) at the end.
#[pyfunction]
pub fn report_page(title: &str, markdown: &str, footer: &str) -> PyResult<String> {
    ftauv::outputs::report::html::page(title, markdown, &[], footer).map_err(value_error)
}
