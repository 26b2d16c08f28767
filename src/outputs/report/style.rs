//! The figures' visual language, the same in every figure: one colour per scheme (the reference
//! always black), and, where a panel shows the components of one scheme's signal, shades of that
//! scheme's colour told apart by dash as well (so that a figure printed in grey still reads).
//!
//! The scheme colours are the Okabe-Ito palette (safe for the common colour-vision
//! deficiencies). A scheme this table does not know (a user's own) gets a colour from its name,
//! the same in every figure.

use crate::sim::scheme_name::builtin;
use std::sync::OnceLock;

use crate::outputs::error::WriteError;
use plotters::style::{FontStyle, RGBColor};

/// The reference `r_d` (51), and the limits drawn in a panel.
pub const REFERENCE: RGBColor = RGBColor(0, 0, 0);
/// A limit line (actuator limits, thresholds).
pub const LIMIT: RGBColor = RGBColor(110, 110, 110);

const BLUE: RGBColor = RGBColor(0, 114, 178);
const VERMILION: RGBColor = RGBColor(213, 94, 0);
const GREEN: RGBColor = RGBColor(0, 158, 115);
const PURPLE: RGBColor = RGBColor(204, 121, 167);
const ORANGE: RGBColor = RGBColor(230, 159, 0);
const SKY: RGBColor = RGBColor(86, 180, 233);
const GREY: RGBColor = RGBColor(90, 90, 90);

const KNOWN: [(&str, RGBColor); 9] = [
    (builtin::FT_OUTPUT, BLUE),
    ("finite-time", BLUE),
    (builtin::BACKSTEPPING, VERMILION),
    (builtin::FT_STATE, GREEN),
    (builtin::FT_OBSERVER_BACKSTEPPING, PURPLE),
    (builtin::PASSIVE_OBSERVER_FT, ORANGE),
    (builtin::FT_STATE_DIFFERENTIATED, SKY),
    (builtin::PID, GREY),
    ("reference", REFERENCE),
];

/// Colours for schemes the table does not know, and for lines that are not schemes.
const OTHERS: [RGBColor; 5] =
    [RGBColor(120, 60, 160), RGBColor(160, 120, 40), RGBColor(40, 120, 120), RGBColor(170, 40, 80), RGBColor(70, 90, 30)];

/// The colour of scheme `name` (a registered name, or `finite-time` for the paper's scheme), the
/// same in every figure.
pub fn scheme_colour(name: &str) -> RGBColor {
    // a label "scheme: detail" takes the scheme's colour
    let key = name.split(':').next().unwrap_or(name).trim();
    KNOWN.iter().find(|(n, _)| *n == key).map(|(_, c)| *c).unwrap_or_else(|| {
        let h = key.bytes().fold(0u32, |h, b| h.wrapping_mul(31).wrapping_add(u32::from(b)));
        OTHERS[h as usize % OTHERS.len()]
    })
}

/// The colour of the `i`-th of several named lines: its scheme's if `name` is a known scheme,
/// else the `i`-th of the colours for other lines.
pub(crate) fn colour_of(name: &str, i: usize) -> RGBColor {
    let key = name.split(':').next().unwrap_or(name).trim();
    KNOWN.iter().find(|(n, _)| *n == key).map_or_else(|| other_colour(i), |(_, c)| *c)
}

/// Colours for lines that are not schemes (thrusters, couplings): the schemes' colours, then
/// the others.
const LINES: [RGBColor; 12] =
    [BLUE, VERMILION, GREEN, PURPLE, ORANGE, SKY, GREY, OTHERS[0], OTHERS[1], OTHERS[2], OTHERS[3], OTHERS[4]];

/// A colour for the `i`-th of several lines that are not schemes (thrusters, draws' groups).
pub(crate) fn other_colour(i: usize) -> RGBColor {
    LINES[i % LINES.len()]
}

/// `#RRGGBB` of a colour (SVG, HTML).
pub fn hex(c: RGBColor) -> String {
    format!("#{:02X}{:02X}{:02X}", c.0, c.1, c.2)
}

/// How a line is dashed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Dash {
    /// Solid.
    Solid,
    /// Long dashes.
    Dashed,
    /// Dots.
    Dotted,
    /// Dash and dot.
    DashDot,
}

impl Dash {
    /// The SVG `stroke-dasharray` for a line `width` px wide (`None`: solid).
    pub(crate) fn dasharray(self, width: f64) -> Option<String> {
        let w = width.max(1.0);
        match self {
            Dash::Solid => None,
            Dash::Dashed => Some(format!("{} {}", 4.0 * w, 2.5 * w)),
            Dash::Dotted => Some(format!("{} {}", 0.1 * w, 2.0 * w)),
            Dash::DashDot => Some(format!("{} {} {} {}", 4.0 * w, 2.0 * w, 0.1 * w, 2.0 * w)),
        }
    }
}

/// The `k`-th component of a signal of the scheme coloured `base`: the scheme's colour, darker or
/// lighter, with its own dash (component 1 solid, 2 dashed, 3 dotted, 4 dash-dot).
pub fn component(base: RGBColor, k: usize) -> (RGBColor, Dash) {
    let mix = |c: RGBColor, to: f64, s: f64| {
        let f = |x: u8| (f64::from(x) * (1.0 - s) + to * s).round() as u8;
        RGBColor(f(c.0), f(c.1), f(c.2))
    };
    match k % 4 {
        0 => (base, Dash::Solid),
        1 => (mix(base, 0.0, 0.45), Dash::Dashed),
        2 => (mix(base, 255.0, 0.35), Dash::Dotted),
        _ => (mix(base, 0.0, 0.7), Dash::DashDot),
    }
}

/// One line of a panel, with its legend label and style.
#[derive(Clone, Debug)]
pub struct Line {
    /// Legend label (empty: not in the legend).
    pub label: String,
    /// Colour.
    pub colour: RGBColor,
    /// Dash.
    pub dash: Dash,
    /// A dot at every point as well.
    pub markers: bool,
    /// The axes are fitted to this line (else it may run off the panel and is clipped there: a
    /// commanded force far past the limits the applied one stays within).
    pub fit: bool,
    /// The points `(x, y)`; non-finite ones, and non-positive ones on a log axis, are left out.
    pub points: Vec<(f64, f64)>,
}

impl Line {
    /// A solid line.
    pub fn new(label: impl Into<String>, colour: RGBColor, points: Vec<(f64, f64)>) -> Self {
        Line { label: label.into(), colour, dash: Dash::Solid, markers: false, fit: true, points }
    }

    /// The same line with dash `dash`.
    pub(crate) fn dashed(mut self, dash: Dash) -> Self {
        self.dash = dash;
        self
    }

    /// The same line with a dot at each point.
    pub(crate) fn with_markers(mut self) -> Self {
        self.markers = true;
        self
    }

    /// The same line, not fitted into the axes: it is clipped where it leaves the panel.
    pub(crate) fn off_scale(mut self) -> Self {
        self.fit = false;
        self
    }

    /// A horizontal limit line at `y` over `[x0, x1]`.
    pub fn limit(label: impl Into<String>, y: f64, x0: f64, x1: f64) -> Self {
        Line { label: label.into(), colour: LIMIT, dash: Dash::Dashed, markers: false, fit: true, points: vec![(x0, y), (x1, y)] }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_scheme_has_one_colour_and_components_differ() {
        assert_eq!(scheme_colour("finite-time"), scheme_colour("ft-output"));
        assert_eq!(scheme_colour("backstepping: observer (50) ||r~||"), scheme_colour("backstepping"));
        assert_ne!(scheme_colour("ft-output"), scheme_colour("backstepping"));
        assert_eq!(scheme_colour("my-scheme"), scheme_colour("my-scheme"));
        let c: Vec<_> = (0..4).map(|k| component(scheme_colour("ft-output"), k)).collect();
        for i in 0..4 {
            for j in 0..i {
                assert_ne!(c[i], c[j]);
            }
        }
        assert_eq!(Dash::Solid.dasharray(2.0), None);
        assert_eq!(Dash::Dashed.dasharray(2.0).as_deref(), Some("8 5"));
    }
}

const FONT_PATHS: [&str; 2] = ["/usr/share/fonts/truetype/dejavu/DejaVuSans.ttf", "/usr/share/fonts/dejavu/DejaVuSans.ttf"];

static FONT: OnceLock<Result<&'static [u8], String>> = OnceLock::new();

/// Register the font once (for plotters' text layout, and for the rasteriser of the PNGs).
pub fn ensure_font() -> Result<(), WriteError> {
    font_bytes().map(|_| ())
}

/// The font file's bytes (read and registered once).
pub(crate) fn font_bytes() -> Result<&'static [u8], WriteError> {
    FONT.get_or_init(|| {
        let candidates: Vec<String> = std::env::var("FTAUV_FONT").ok().into_iter().chain(FONT_PATHS.iter().map(|s| s.to_string())).collect();
        let bytes = candidates.iter().find_map(|p| std::fs::read(p).ok()).ok_or_else(|| {
            format!("figures need the DejaVu Sans font: apt-get install -y fonts-dejavu-core (or set FTAUV_FONT to a .ttf file); looked in {}", candidates.join(", "))
        })?;
        let font: &'static [u8] = Box::leak(bytes.into_boxed_slice());
        plotters::style::register_font("sans-serif", FontStyle::Normal, font).map_err(|_| "the font file is not a usable TrueType font".to_string())?;
        Ok(font)
    })
    .clone()
    .map_err(WriteError::Font)
}

/// A drawing backend's error as ours.
pub(crate) fn plot_err<E: std::fmt::Debug>(e: E) -> WriteError {
    WriteError::Draw(format!("{e:?}"))
}
