//! The closed loop: sense -> observe -> reference -> control -> saturate -> disturb -> step -> log.
//!
//! Two timings ([`ControlTiming`]):
//! - **continuous**: at every stage of the plant's integrator the scheme reads the stage state
//!   (through its [`Measurement`] type), computes `tau`, saturates it, and its own state (observer)
//!   is integrated with the *same* stages ([`StageCombiner`]), so plant and controller form one
//!   ODE solved by the plant's RK4. Needs a plant that evaluates forces at its stages.
//! - **sampled** at `rate_hz`: every `1/(rate_hz dt)` steps the scheme reads the state, the
//!   applied wrench is held (zero-order hold), and the observer advances by one forward-Euler
//!   step of the sample period with that measurement and wrench — what a digital implementation
//!   runs; with the measurement held over the period no method can be better than first order.
//!
//! The disturbance `tau_d(t)` is evaluated at the plant's stage times in both cases.

use nalgebra::Vector3;

use crate::control::Saturation;
use crate::disturbance::Disturbance;
use crate::integrate::{OdeState, StageCombiner};
use crate::log::{Log, Sample};
use crate::plant::{Plant, PlantError, PlantState, StageForces, StageInput};
use crate::reference::Reference;
use crate::scenario::ControlTiming;
use crate::scheme::{ObserverInit, Scheme};
use crate::sensing::Measurement;
use crate::wrench::Wrench;

/// Everything the loop needs besides the plant and the scheme.
#[derive(Clone, Copy)]
pub struct LoopConfig<'a> {
    /// Number of plant steps.
    pub steps: usize,
    /// Continuous or sampled.
    pub timing: ControlTiming,
    /// Actuator limits.
    pub saturation: Saturation,
    /// External disturbance.
    pub disturbance: Disturbance,
    /// Observer initial estimates.
    pub observer_init: ObserverInit,
    /// Desired motion (for the logged errors).
    pub reference: &'a dyn Reference,
    /// Nominal `diag(M1)` (for the logged `v_d`).
    pub nominal_m1: Vector3<f64>,
}

/// A failed run.
#[derive(Debug, thiserror::Error)]
pub enum RunError {
    /// The plant failed (divergence, engine error).
    #[error(transparent)]
    Plant(#[from] PlantError),
    /// Continuous control on a plant that holds forces over a step.
    #[error(
        "the {plant} plant holds the wrench over each step, so the control cannot be evaluated at every integrator stage; use a sampled control rate (e.g. --control-rate 1000)"
    )]
    NeedsStages {
        /// Plant name.
        plant: &'static str,
    },
    /// The plant did not evaluate every stage it announced.
    #[error("the {plant} plant evaluated {got} of {want} integrator stages in one step")]
    StageMismatch {
        /// Plant name.
        plant: &'static str,
        /// Stages seen.
        got: usize,
        /// Stages announced.
        want: usize,
    },
    /// Invalid timing for this plant step.
    #[error("control period of {rate_hz} Hz is not a whole number of plant steps of {dt} s")]
    Timing {
        /// Rate.
        rate_hz: f64,
        /// Plant step.
        dt: f64,
    },
}

/// Integrates the scheme's state along the plant's stages (continuous timing).
struct CoIntegrated<'s, S: Scheme> {
    scheme: &'s S,
    saturation: &'s Saturation,
    disturbance: &'s Disturbance,
    comb: StageCombiner<S::State>,
    first: (Wrench, Wrench),
}

impl<S: Scheme> StageInput for CoIntegrated<'_, S> {
    #[inline]
    fn forces(&mut self, stage: usize, t: f64, x: &PlantState) -> StageForces {
        let xc = self.comb.stage_state();
        let y = S::Meas::sense(x);
        let cmd = self.scheme.command(t, &y, &xc);
        let app = self.saturation.apply(&cmd);
        self.comb.push(self.scheme.rate(t, &y, &xc, &app));
        if stage == 0 {
            self.first = (cmd, app);
        }
        StageForces { control: app, disturbance: self.disturbance.at(t) }
    }
}

/// A held control wrench with the disturbance evaluated at stage times (sampled timing).
struct Held<'a> {
    control: Wrench,
    disturbance: &'a Disturbance,
}

impl StageInput for Held<'_> {
    #[inline]
    fn forces(&mut self, _: usize, t: f64, _: &PlantState) -> StageForces {
        StageForces { control: self.control, disturbance: self.disturbance.at(t) }
    }
}

/// Run the closed loop for `cfg.steps` plant steps from the plant's current state.
pub fn run_loop<P: Plant + ?Sized, S: Scheme>(plant: &mut P, scheme: &mut S, cfg: &LoopConfig) -> Result<Log, RunError> {
    let dt = plant.dt();
    let mut log = Log::with_capacity(cfg.steps + 1);
    let t0 = plant.time();
    let y0 = S::Meas::sense(&plant.state());
    let mut xc = scheme.init(t0, &y0, &cfg.observer_init);
    let sample = |t: f64, x: &PlantState, y: &S::Meas, xc: &S::State, cmd: Wrench, app: Wrench| {
        Sample::new(t, x, &cfg.reference.at(t), &cfg.nominal_m1, scheme.estimate(y, xc), cmd, app, cfg.disturbance.at(t))
    };
    match cfg.timing {
        ControlTiming::Continuous => {
            let tableau = plant.stage_tableau().ok_or(RunError::NeedsStages { plant: plant.name() })?;
            for _ in 0..cfg.steps {
                let (t, x) = (plant.time(), plant.state());
                let mut input = CoIntegrated {
                    scheme: &*scheme,
                    saturation: &cfg.saturation,
                    disturbance: &cfg.disturbance,
                    comb: StageCombiner::new(tableau, xc, dt),
                    first: (Wrench::zero(), Wrench::zero()),
                };
                plant.step(&mut input)?;
                if !input.comb.is_complete() {
                    return Err(RunError::StageMismatch {
                        plant: plant.name(),
                        got: input.comb.next_stage(),
                        want: tableau.stages,
                    });
                }
                let (cmd, app) = input.first;
                log.samples.push(sample(t, &x, &S::Meas::sense(&x), &xc, cmd, app));
                xc = input.comb.finish();
            }
        }
        ControlTiming::Sampled { rate_hz } => {
            let m = 1.0 / (rate_hz * dt);
            if m < 1.0 - 1e-9 || (m - m.round()).abs() > 1e-6 {
                return Err(RunError::Timing { rate_hz, dt });
            }
            let every = m.round() as usize;
            let ts = every as f64 * dt;
            let (mut cmd, mut app) = (Wrench::zero(), Wrench::zero());
            // The controller's state as of its last sample (held between samples for the log).
            let mut xc_logged = xc;
            for k in 0..cfg.steps {
                let (t, x) = (plant.time(), plant.state());
                let y = S::Meas::sense(&x);
                if k % every == 0 {
                    xc_logged = xc;
                    cmd = scheme.command(t, &y, &xc);
                    app = cfg.saturation.apply(&cmd);
                    xc = xc.add_scaled(&scheme.rate(t, &y, &xc, &app), ts);
                }
                plant.step(&mut Held { control: app, disturbance: &cfg.disturbance })?;
                log.samples.push(sample(t, &x, &y, &xc_logged, cmd, app));
            }
        }
    }
    // The final instant: the wrench the controller would command there.
    let (t, x) = (plant.time(), plant.state());
    let y = S::Meas::sense(&x);
    let cmd = scheme.command(t, &y, &xc);
    log.samples.push(sample(t, &x, &y, &xc, cmd, cfg.saturation.apply(&cmd)));
    Ok(log)
}
