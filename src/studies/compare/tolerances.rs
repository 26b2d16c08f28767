//! The agreement the two plants must reach, and how a check is printed.


/// How the tables print a tolerance check: `yes`, `NO`, or `-` where none applies.
pub fn verdict(within: Option<bool>) -> &'static str {
    within.map_or("-", |b| if b { "yes" } else { "NO" })
}

use serde::Serialize;


/// The agreement the two plants must reach.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Tolerances {
    /// Step of the open-loop check (s).
    pub dt: f64,
    /// Duration of the open-loop check (s).
    pub duration_s: f64,
    /// `callback`: maximum position difference (m).
    pub callback_pos_m: f64,
    /// `callback`: maximum attitude difference (rad).
    pub callback_att_rad: f64,
    /// `xfrc`: maximum position difference (m).
    pub xfrc_pos_m: f64,
    /// Closed loop: relative tolerance of settle times and tail errors.
    pub closed_loop_rel: f64,
    /// Closed loop: absolute tolerance (s or m), when larger.
    pub closed_loop_abs: f64,
}

/// The tolerances.
pub const TOLERANCES: Tolerances = Tolerances {
    dt: 1e-3,
    duration_s: 20.0,
    callback_pos_m: 1e-4,
    callback_att_rad: 1e-4,
    xfrc_pos_m: 1e-2,
    closed_loop_rel: 0.05,
    closed_loop_abs: 1e-3,
};
