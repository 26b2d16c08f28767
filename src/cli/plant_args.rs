//! The plant options shared by `run`, `replay` and `paper`.

use std::path::PathBuf;

use clap::Args;

use super::Failure;
use crate::experiment::{PlantKind, PlantSetup};
use crate::plant::Coupling;

/// `--plant`, `--model`, `--coupling`.
#[derive(Args, Debug, Clone)]
pub struct PlantArgs {
    /// Plant to simulate.
    #[arg(long, value_enum, default_value = "analytic")]
    pub plant: PlantKind,
    /// MJCF model file: required for the MuJoCo plant; for the analytic plant it supplies the
    /// nominal parameters (default: Kambara's built-in Sec. V values).
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// How the MuJoCo plant applies the hydrodynamics: every RK4 stage (callback) or once per
    /// step (xfrc; the control must then be sampled).
    #[arg(long, value_enum, default_value = "callback")]
    pub coupling: Coupling,
}

impl PlantArgs {
    /// The plant setup (checks that the MuJoCo plant has a model file that exists).
    pub fn setup(&self) -> Result<PlantSetup, Failure> {
        PlantSetup::new(self.plant, self.coupling, self.model.as_deref()).map_err(super::run::failure)
    }

    /// Whether the control must be sampled (MuJoCo with the xfrc coupling).
    pub fn needs_sampled_control(&self) -> bool {
        self.plant == PlantKind::Mujoco && self.coupling == Coupling::Xfrc
    }
}
