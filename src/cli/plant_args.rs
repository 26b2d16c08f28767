//! The plant options shared by `run`, `replay` and `paper`.

use super::choice::choice;
use std::path::PathBuf;

use clap::Args;

use super::shared::Failure;
use ftauv::sim::experiment::{PlantKind, PlantSetup};
use ftauv::model::plant::Coupling;

/// `--plant`, `--model`, `--coupling`.
#[derive(Args, Debug, Clone)]
pub struct PlantArgs {
    /// Plant to simulate.
    #[arg(long, value_parser = choice::<PlantKind>(), default_value = "analytic")]
    pub plant: PlantKind,
    /// MJCF model file: required for the MuJoCo plant; for the analytic plant it supplies the
    /// nominal parameters (default: Kambara's built-in Sec. V values).
    #[arg(long)]
    pub model: Option<PathBuf>,
    /// How the MuJoCo plant applies the hydrodynamics: every RK4 stage (callback, the default)
    /// or once per step (xfrc; the control must then be sampled). MuJoCo plant only.
    #[arg(long, value_parser = choice::<Coupling>())]
    pub coupling: Option<Coupling>,
    /// A vehicle file (`vehicles/*.toml`) for the analytic plant's nominal vehicle (default:
    /// Kambara's Sec. V values); the MuJoCo plant takes its vehicle from `--model`.
    #[arg(long)]
    pub vehicle: Option<PathBuf>,
}

impl PlantArgs {
    /// The coupling (callback unless given).
    pub fn coupling(&self) -> Coupling {
        self.coupling.unwrap_or(Coupling::Callback)
    }

    /// Refuse options that the chosen plant would ignore.
    pub fn check(&self) -> Result<(), Failure> {
        if self.plant == PlantKind::Analytic && self.coupling.is_some() {
            return Err(Failure::Usage(anyhow::anyhow!(
                "--coupling applies to the MuJoCo plant only (add --plant mujoco, or drop --coupling)"
            )));
        }
        Ok(())
    }

    /// The plant setup (checks that the MuJoCo plant has a model file that exists).
    pub fn setup(&self) -> Result<PlantSetup, Failure> {
        self.check()?;
        let setup = PlantSetup::new(self.plant, self.coupling(), self.model.as_deref()).map_err(super::shared::experiment_failure)?;
        match &self.vehicle {
            Some(v) => setup.with_vehicle_file(v).map_err(super::shared::experiment_failure),
            None => Ok(setup),
        }
    }

    /// The plant setup for a run of `scenario`: `--model` and `--vehicle`, or the files the
    /// scenario names where they are not given (a file given both ways must be the same).
    pub fn setup_for(&self, scenario: &ftauv::sim::scenario::Scenario) -> Result<PlantSetup, Failure> {
        self.check()?;
        PlantSetup::for_scenario(self.plant, self.coupling(), self.model.as_deref(), self.vehicle.as_deref(), scenario)
            .map_err(super::shared::experiment_failure)
    }

    /// Whether the control must be sampled (MuJoCo with the xfrc coupling).
    pub fn needs_sampled_control(&self) -> bool {
        self.plant == PlantKind::Mujoco && self.coupling() == Coupling::Xfrc
    }
}
