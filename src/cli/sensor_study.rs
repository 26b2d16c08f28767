//! The set-up shared by the studies over sensor sets (`noise`, `navigation`).

use std::path::Path;

use ftauv::io::output::OutDir;
use ftauv::sim::experiment::PlantSetup;
use ftauv::sim::registry::SchemeName;

use super::overrides::Overrides;
use super::shared::{Failure, output_failure, scheme_names};

/// What a study over sensor sets (`noise`, `navigation`) starts from: its base scenario
/// ([`super::run::study_base`]), with `--sensor-seed` seeding the sensors the study gives it and,
/// where the study keeps it, `--sensor-scale` scaling them (checked as a scenario's sensors
/// are); the schemes (default: the noise study's); the plant; and the output directory.
pub(crate) struct SensorStudy {
    pub(crate) base: ftauv::sim::scenario::Scenario,
    pub(crate) schemes: Vec<SchemeName>,
    pub(crate) plant: PlantSetup,
    pub(crate) dir: OutDir,
}

impl SensorStudy {
    /// `varied`: the flags the study sets itself, each with whether it was given (any given is a
    /// usage error naming them all); `keep_scale`: whether `--sensor-scale` is the user's.
    #[allow(clippy::too_many_arguments)]
    pub(crate) fn open(
        command: &str,
        varied: &[(&str, bool)],
        scenario: &str,
        schemes: &[String],
        plant: &super::plant_args::PlantArgs,
        overrides: &Overrides,
        keep_scale: bool,
        out: &Path,
    ) -> Result<Self, Failure> {
        if varied.iter().any(|(_, given)| *given) {
            let names: Vec<&str> = varied.iter().map(|(f, _)| *f).collect();
            return Err(Failure::Usage(anyhow::anyhow!("{} are what `{command}` varies: drop them", names.join(" and "))));
        }
        let mut overrides = overrides.clone();
        let seed = overrides.sensor_seed.take();
        let scale = if keep_scale { overrides.sensor_scale.take() } else { None };
        let mut base = super::run::study_base(scenario, &overrides)?;
        if let Some(s) = seed {
            base.sensors.seed = s;
        }
        if let Some(k) = scale {
            base.sensors.scale = k;
            base.sensors.validate(base.duration_s).map_err(|e| Failure::Usage(anyhow::anyhow!("--sensor-scale: {e}")))?;
        }
        let schemes = scheme_names(schemes, &ftauv::studies::noise::SCHEMES)?;
        plant.check()?;
        let plant = plant.setup_for(&base)?;
        let dir = OutDir::open(out).map_err(output_failure)?;
        Ok(SensorStudy { base, schemes, plant, dir })
    }

    /// Say what is about to run (`per` sensings of each scheme, `what` names them) and start the
    /// clock.
    pub(crate) fn announce(&self, per: usize, what: &str) -> std::time::Instant {
        let n = self.schemes.len();
        ftauv::errln!(
            "running {n} schemes x {per} {what} ({} runs of {} s) on the {} plant ...",
            n * per,
            self.base.duration_s,
            self.plant.name()
        );
        std::time::Instant::now()
    }

    /// Say what was written (`files` after `report.md`) and close the directory: a manifest when
    /// every run finished, else the failures ([`super::shared::finish_study`]).
    pub(crate) fn finish(self, files: &str, failures: Vec<(String, String)>, total: usize, t0: std::time::Instant) -> Result<(), Failure> {
        let failed = failures.len();
        ftauv::outln!(
            "{total} runs in {:.1} s ({failed} failed); wrote {}/report.md, {files}{}",
            t0.elapsed().as_secs_f64(),
            self.dir.root().display(),
            if failed == 0 { ", manifest.json" } else { ", failure.json" }
        );
        super::shared::finish_study(self.dir, failures, total)
    }
}
