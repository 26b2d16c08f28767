//! PNG figures rasterised from their SVG (resvg): anti-aliased, and the same picture as the SVG.
//! plotters' bitmap backend draws thick strokes past the clip of their panel (a 500 N force
//! line seemed to exceed its limit in `fig07_control.png`) and leaves jagged spurs at sharp
//! turns; the SVG has neither, and resvg renders it as a browser would.
//!
//! Text uses the figures' font (DejaVu Sans, as [`super::style::ensure_font`] reads it) for the generic
//! `sans-serif` family plotters writes; no system font is read, so the bytes of a PNG depend only
//! on its SVG and the font file.

use std::path::Path;
use std::sync::{Arc, OnceLock};

use crate::outputs::error::WriteError;

static FONTS: OnceLock<Arc<resvg::usvg::fontdb::Database>> = OnceLock::new();

fn fonts() -> Result<Arc<resvg::usvg::fontdb::Database>, WriteError> {
    let bytes = super::style::font_bytes()?;
    Ok(FONTS
        .get_or_init(|| {
            let mut db = resvg::usvg::fontdb::Database::new();
            db.load_font_data(bytes.to_vec());
            let family = db.faces().next().and_then(|f| f.families.first()).map(|(n, _)| n.clone());
            if let Some(f) = family {
                db.set_sans_serif_family(f.clone());
                db.set_serif_family(f);
            }
            Arc::new(db)
        })
        .clone())
}

/// The picture of the SVG document `svg` as PNG bytes, at the SVG's size in pixels.
pub fn png(svg: &str) -> Result<Vec<u8>, WriteError> {
    let opt = resvg::usvg::Options { fontdb: fonts()?, font_family: "sans-serif".into(), ..Default::default() };
    let tree = resvg::usvg::Tree::from_str(svg, &opt).map_err(|e| WriteError::Raster(format!("the figure's SVG: {e}")))?;
    let size = tree.size().to_int_size();
    let mut pixmap = resvg::tiny_skia::Pixmap::new(size.width(), size.height())
        .ok_or_else(|| WriteError::Raster(format!("a figure of {} x {} pixels", size.width(), size.height())))?;
    resvg::render(&tree, resvg::tiny_skia::Transform::identity(), &mut pixmap.as_mut());
    pixmap.encode_png().map_err(|e| WriteError::Raster(format!("encoding the PNG: {e}")))
}

/// Rasterise `svg` into the PNG file `path`.
pub fn write_png(svg: &str, path: &Path) -> Result<(), WriteError> {
    std::fs::write(path, png(svg)?).map_err(WriteError::file(path))
}

/// Every text node of `svg`, laid out with the figures' font, and the canvas size.
fn texts(svg: &str) -> Result<(Vec<resvg::usvg::Text>, f32, f32), WriteError> {
    let opt = resvg::usvg::Options { fontdb: fonts()?, font_family: "sans-serif".into(), ..Default::default() };
    let tree = resvg::usvg::Tree::from_str(svg, &opt).map_err(|e| WriteError::Raster(format!("the figure's SVG: {e}")))?;
    let (w, h) = (tree.size().width(), tree.size().height());
    let mut out = vec![];
    let mut stack = vec![tree.root().clone()];
    while let Some(g) = stack.pop() {
        for node in g.children() {
            match node {
                resvg::usvg::Node::Group(g) => stack.push((**g).clone()),
                resvg::usvg::Node::Text(t) => out.push((**t).clone()),
                _ => {}
            }
        }
    }
    Ok((out, w, h))
}

fn content(t: &resvg::usvg::Text) -> String {
    t.chunks().iter().map(|c| c.text()).collect()
}

/// The text of `svg` that does not lie wholly inside its canvas (with half a pixel of slack),
/// each with its laid-out box `[left, top, right, bottom]` (px): a title or tick label cut off.
/// Laid out with the figures' font, as the PNG is drawn.
pub fn text_outside_canvas(svg: &str) -> Result<Vec<(String, [f32; 4])>, WriteError> {
    let (texts, w, h) = texts(svg)?;
    Ok(texts
        .iter()
        .filter_map(|t| {
            let b = t.abs_bounding_box();
            (b.left() < -0.5 || b.top() < -0.5 || b.right() > w + 0.5 || b.bottom() > h + 0.5)
                .then(|| (content(t), [b.left(), b.top(), b.right(), b.bottom()]))
        })
        .collect())
}

/// The characters of `svg`'s text that the figures' font has no glyph for (drawn as empty
/// boxes), with the text they are in: a math label (τ₁, ẽ, ṽ) the font cannot show.
pub fn missing_glyphs(svg: &str) -> Result<Vec<(String, String)>, WriteError> {
    let (texts, _, _) = texts(svg)?;
    let mut out = vec![];
    for t in &texts {
        for g in t.layouted().iter().flat_map(|s| s.positioned_glyphs.iter()) {
            if g.id.0 == 0 && !g.text.trim().is_empty() {
                out.push((g.text.clone(), content(t)));
            }
        }
    }
    Ok(out)
}
