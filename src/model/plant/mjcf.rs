//! The vehicle as described by an MJCF file (`models/kambara.xml`, `models/bluerov2-heavy.xml`):
//! reads and checks the layout
//! ftauv needs and the paper's parameters, so that both plants are built from one source.
//!
//! Expected (errors name what is missing): the vehicle, a named body `NAME` carrying the model's
//! first joint, a free joint (read from the model: any vehicle name, `kambara` in
//! `models/kambara.xml`, `bluerov2_heavy` in `models/bluerov2-heavy.xml`), its centre of mass at the body origin with principal axes along the
//! body axes (B origin at the CG, (20)); gravity along MuJoCo's -z; MuJoCo's fluid model off
//! (`density = viscosity = 0`); a site `NAME/cob` (centre of buoyancy) on the body; custom
//! numerics `NAME/added_mass` (6), `NAME/damping_linear` (6), `NAME/damping_quadratic` (6),
//! `NAME/buoyancy` (1). The control wrench is applied by the plugin at the body origin;
//! actuators in the file, if any, are thrusters read by [`crate::gnc::actuation::from_mjcf`] (the
//! MuJoCo plant's own copy of the model drops them: their thrust arrives through the plugin), and
//! other sites are not read.
//!
//! Frames: see [`crate::base::frames`]; the file's body frame is forward-left-up (`T = diag(1,-1,-1)`
//! from the paper's), which changes `r_B`'s sign in y and z only.

use nalgebra::Vector3;

use crate::base::frames::flip;
use crate::model::mujoco::{MjError, Model};
use crate::model::vehicle::VehicleParams;

/// Where things are in a compiled vehicle model.
#[derive(Clone, Debug, PartialEq)]
pub struct Layout {
    /// Body id of the vehicle.
    pub body: usize,
    /// Its name (the prefix of its site and numerics).
    pub name: String,
    /// `|gravity|` (m/s^2).
    pub g: f64,
    /// `diag(M_A)` from `NAME/added_mass`: translational then rotational.
    pub added_mass: [f64; 6],
}

fn model_err(m: &Model, message: String) -> MjError {
    MjError::Model { path: m.path().to_string(), message }
}

fn numeric<const N: usize>(m: &Model, name: &str) -> Result<[f64; N], MjError> {
    let v =
        m.numeric(name).ok_or_else(|| model_err(m, format!("missing <custom><numeric name=\"{name}\" .../> ({N} values)")))?;
    let a: [f64; N] = v.try_into().map_err(|_| model_err(m, format!("numeric `{name}` has {} values, expected {N}", v.len())))?;
    if let Some(bad) = a.iter().find(|x| !x.is_finite() || **x < 0.0) {
        return Err(model_err(
            m,
            format!("numeric `{name}` has the invalid value {} (must be finite and >= 0)", crate::io::input::num(*bad)),
        ));
    }
    Ok(a)
}

/// Read the layout and the nominal vehicle parameters of a vehicle model (any vehicle name).
pub fn read(m: &Model) -> Result<(Layout, VehicleParams), MjError> {
    let body = m.free_body().ok_or_else(|| {
        model_err(m, "the model's first joint must be the vehicle body's free joint (<freejoint/> in its <body>)".into())
    })?;
    let name = m.body_name(body).filter(|n| !n.is_empty()).ok_or_else(|| {
        model_err(m, "the vehicle body (the one with the free joint) needs a name: its site and numerics are NAME/...".into())
    })?;
    let cob_site = format!("{name}/cob");
    let grav = m.gravity();
    if !(grav[0] == 0.0 && grav[1] == 0.0 && grav[2] < 0.0) {
        return Err(model_err(m, format!("gravity must point along MuJoCo's -z (z up), got {grav:?}")));
    }
    let g = -grav[2];
    let (density, viscosity) = m.medium();
    if density != 0.0 || viscosity != 0.0 {
        return Err(model_err(
            m,
            format!(
                "MuJoCo's fluid forces are on (density = {density}, viscosity = {viscosity}); the plugin supplies the hydrodynamics, so set <option density=\"0\" viscosity=\"0\"/>"
            ),
        ));
    }
    let ipos = m.body_ipos(body);
    if ipos.iter().any(|c| c.abs() > 1e-12) {
        return Err(model_err(
            m,
            format!("the centre of mass of `{name}` must be at the body origin (the paper's B origin is the CG), got {ipos:?}"),
        ));
    }
    let iq = m.body_iquat(body);
    if (iq[0].abs() - 1.0).abs() > 1e-9 {
        return Err(model_err(
            m,
            format!("the principal axes of `{name}` must be the body axes (diagonal inertia), got iquat {iq:?}"),
        ));
    }
    let mass = m.body_mass(body);
    let inertia = Vector3::from(m.body_inertia(body));
    let added_mass: [f64; 6] = numeric(m, &format!("{name}/added_mass"))?;
    let d_lin: [f64; 6] = numeric(m, &format!("{name}/damping_linear"))?;
    let d_quad: [f64; 6] = numeric(m, &format!("{name}/damping_quadratic"))?;
    let [buoyancy]: [f64; 1] = numeric(m, &format!("{name}/buoyancy"))?;
    let cob = m.site_id(&cob_site).ok_or_else(|| model_err(m, format!("no site named `{cob_site}` (centre of buoyancy)")))?;
    let (cob_body, cob_pos) = m.site(cob);
    if cob_body != body {
        return Err(model_err(m, format!("site `{cob_site}` must belong to body `{name}`")));
    }
    let v3 = |a: &[f64]| Vector3::new(a[0], a[1], a[2]);
    let params = VehicleParams {
        m1: Vector3::repeat(mass) + v3(&added_mass[..3]),
        m2: inertia + v3(&added_mass[3..]),
        d1_lin: v3(&d_lin[..3]),
        d1_quad: v3(&d_quad[..3]),
        d2_lin: v3(&d_lin[3..]),
        d2_quad: v3(&d_quad[3..]),
        weight: mass * g,
        buoyancy,
        r_g: Vector3::zeros(),
        r_b: flip(&Vector3::from(cob_pos)),
    };
    params.validate().map_err(|e| model_err(m, e.to_string()))?;
    Ok((Layout { body, name, g, added_mass }, params))
}

/// Nominal vehicle parameters from an MJCF file (for the analytic plant and the controllers).
pub fn load_params(path: &std::path::Path) -> Result<VehicleParams, MjError> {
    let m = Model::load(path)?;
    Ok(read(&m)?.1)
}
