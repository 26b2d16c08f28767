//! The closed loop: sense -> observe -> reference -> control -> saturate -> disturb -> step -> log.
//!
//! Two timings ([`ControlTiming`]):
//! - **continuous**: at every stage of the plant's integrator the scheme reads the stage state
//!   (through its [`Measurement`] type), computes `tau`, saturates it, and its own state (observer)
//!   is integrated with the *same* stages (`StageCombiner`), so plant and controller form one
//!   ODE solved by the plant's RK4. Needs a plant that evaluates forces at its stages.
//! - **sampled** at `rate_hz`: every `1/(rate_hz dt)` steps the scheme reads the state, the
//!   applied wrench is held (zero-order hold), and the observer advances by one forward-Euler
//!   step of the sample period with that measurement and wrench — what a digital implementation
//!   runs; with the measurement held over the period no method can be better than first order.
//!
//! The disturbance `tau_d(t)` is evaluated at the plant's stage times in both cases.
//!
//! With thrusters ([`crate::gnc::actuation`]) the saturated command is allocated at each evaluation
//! (the scheme is told the allocated wrench), the thrusters take the set-point of each step's
//! first evaluation, and the plant gets their wrench at every stage time.

use nalgebra::Vector3;

use crate::gnc::actuation::{ThrusterBank, ThrusterModel, Thrusters, Thrusts};
use crate::gnc::control::Saturation;
use crate::model::disturbance::Disturbance;
use crate::base::integrate::{OdeState, StageCombiner};
use crate::sim::log::{Record, Recorder};
use crate::model::plant::{Plant, PlantError, PlantState, StageForces, StageInput};
use std::sync::Arc;

use crate::gnc::reference::{Reference, Target};
use crate::sim::scenario::ControlTiming;
use crate::gnc::scheme::{ObserverInit, Scheme};
use crate::gnc::sensing::Measurement;
use crate::gnc::sensors::{Sensors, SensorsConfig};
use crate::gnc::navigation::{Filter, NavAccumulator, NavigationConfig, Navigator, stats::as_state};
use crate::base::wrench::Wrench;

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
    /// Desired motion.
    pub reference: &'a Arc<dyn Reference>,
    /// Nominal `diag(M1)` (for the logged `v_d`).
    pub nominal_m1: Vector3<f64>,
    /// The sensors ([`crate::gnc::sensors`]; ideal: the schemes read the state itself).
    pub sensors: &'a SensorsConfig,
    /// The thrusters (`None`: the paper's wrench at the CG).
    pub thrusters: Option<&'a Thrusters>,
    /// The navigation (`filter = "none"`: the schemes read the sensors' held values).
    pub navigation: &'a NavigationConfig,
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
    /// The scheme could not command (a controller written outside the crate that raised or
    /// returned no wrench: [`Scheme::failure`]); the log holds the steps before.
    #[error("the scheme's controller failed at t = {} s: {why}", crate::io::input::num(*.t))]
    Scheme {
        /// When.
        t: f64,
        /// Its reason (for a Python controller, the exception and its traceback, on one line).
        why: String,
    },
    /// No scheme of that name is registered.
    #[error(transparent)]
    UnknownScheme(crate::gnc::scheme::UnknownScheme),
    /// A scheme's own gains table that it cannot use.
    #[error(transparent)]
    SchemeGains(Box<crate::gnc::scheme::SchemeGainsError>),
    /// Invalid timing for this plant step.
    #[error("control period of {} Hz is not a whole number of plant steps of {} s", crate::io::input::num(*.rate_hz), crate::io::input::num(*.dt))]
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
    cfg: &'s LoopConfig<'s>,
    sensors: &'s Sensors,
    /// The navigation filter, when the schemes read its estimate.
    nav: Option<&'s Navigator>,
    comb: StageCombiner<S::State>,
    /// The commanded and applied wrench of the first stage (and its thrust set-points).
    first: Option<(Wrench, Wrench, Option<Thrusts>)>,
    /// The first stage's time, state and target, when the scheme saw that state itself (ideal
    /// sensors) and the recorder reads it: the record of the step's start can reuse the target.
    first_target: Option<(f64, PlantState, Target)>,
    /// Whether to keep it.
    keep_target: bool,
    /// The thrusters' states and the step's start time.
    bank: Option<(&'s mut ThrusterBank, f64)>,
    /// The disturbance at the latest stage time.
    disturbance: &'s mut DisturbanceCache,
}

/// The wrench the plant gets at time `t` of a step that started at `t0`: the applied wrench
/// itself, or the thrusters' (ideal thrusters: the evaluation's own allocation).
#[inline]
fn plant_control(cfg: &LoopConfig, bank: &Option<(&mut ThrusterBank, f64)>, t: f64, app: Wrench) -> Wrench {
    match (bank, cfg.thrusters) {
        (Some((b, t0)), Some(th)) if b.model() != ThrusterModel::Ideal => th.layout().wrench(&b.thrusts_at(t - t0)),
        _ => app,
    }
}

impl<S: Scheme> StageInput for CoIntegrated<'_, S> {
    #[inline]
    fn forces(&mut self, stage: usize, t: f64, x: &PlantState) -> StageForces {
        let xc = self.comb.stage_state();
        // ideal sensors: the stage state itself, without a copy
        let seen;
        let y = if let Some(nav) = self.nav {
            seen = as_state(&nav.estimate_at(t));
            &seen
        } else if self.sensors.is_ideal() {
            x
        } else {
            seen = self.sensors.read(x);
            &seen
        };
        let e = self.cfg.evaluate(t, y, |y, target| self.scheme.command(y, &xc, target));
        self.comb.push(self.scheme.rate(&e.y, &xc, &e.target, &e.app));
        if stage == 0 {
            self.first = Some((e.cmd, e.app, e.u));
            if self.keep_target {
                self.first_target = Some((t, *x, e.target));
            }
            if let (Some((b, _)), Some(u)) = (&mut self.bank, &e.u) {
                b.set(u);
            }
        }
        StageForces {
            control: plant_control(self.cfg, &self.bank, t, e.app),
            disturbance: self.disturbance.at(&self.cfg.disturbance, t),
        }
    }
}

/// The disturbance at a stage time, remembered for the next stage at the same time (RK4's
/// second and third stages share `t + h/2`, and a step's last stage is often the next step's
/// first): the same value, computed once. Off, it costs nothing.
#[derive(Clone, Copy, Default)]
struct DisturbanceCache(Option<(f64, Wrench)>);

impl DisturbanceCache {
    #[inline]
    fn at(&mut self, d: &Disturbance, t: f64) -> Wrench {
        if !d.enabled {
            return Wrench::zero();
        }
        match self.0 {
            Some((t0, w)) if t0 == t => w,
            _ => {
                let w = d.at(t);
                self.0 = Some((t, w));
                w
            }
        }
    }
}

/// A held control wrench with the disturbance evaluated at stage times (sampled timing).
struct Held<'a> {
    control: Wrench,
    cfg: &'a LoopConfig<'a>,
    bank: Option<(&'a mut ThrusterBank, f64)>,
    disturbance: &'a mut DisturbanceCache,
}

impl StageInput for Held<'_> {
    #[inline]
    fn forces(&mut self, _: usize, t: f64, _: &PlantState) -> StageForces {
        StageForces {
            control: plant_control(self.cfg, &self.bank, t, self.control),
            disturbance: self.disturbance.at(&self.cfg.disturbance, t),
        }
    }
}

/// One evaluation of the control system at an instant.
struct Evaluation<M> {
    /// What the scheme measured.
    y: M,
    /// The desired motion, with the measured attitude and rate.
    target: Target,
    /// The commanded wrench.
    cmd: Wrench,
    /// The applied wrench: saturated, and allocated when there are thrusters.
    app: Wrench,
    /// The thrust set-points (none without thrusters).
    u: Option<Thrusts>,
}

impl LoopConfig<'_> {
    /// The desired motion at `t` as seen with the measured attitude and rate.
    #[inline]
    fn target<M: Measurement>(&self, t: f64, y: &M) -> Target {
        let o = y.output();
        Target::new(&**self.reference, t, &self.nominal_m1, &o.q, &o.w)
    }

    /// sense -> target -> command -> saturate at `(t, x)`: the one evaluation of the control
    /// system, used at every RK4 stage (continuous), at every sample (sampled) and at the final
    /// instant. `command` is the scheme's law at what it measured and the desired motion: its
    /// continuous law ([`Scheme::command`]) or its digital one ([`Scheme::command_sampled`]).
    #[inline]
    fn evaluate<M: Measurement>(&self, t: f64, x: &PlantState, command: impl FnOnce(&M, &Target) -> Wrench) -> Evaluation<M> {
        let y = M::sense(x);
        let target = self.target(t, &y);
        let cmd = command(&y, &target);
        let sat = self.saturation.apply(&cmd);
        let (app, u) = match self.thrusters {
            None => (sat, None),
            Some(th) => {
                let a = th.allocator.allocate(&sat);
                (a.achieved, Some(a.u))
            }
        };
        Evaluation { y, target, cmd, app, u }
    }
}

/// A scheme built by its registry entry ([`crate::sim::scheme_def::SchemeDef::build`]), ready to
/// be run: the loop is compiled for each scheme type (the blanket impl below), so a run by name
/// costs one dynamic call per run, not per step.
pub trait Runnable {
    /// Run the closed loop with this scheme on `plant`, handing every record to `rec`.
    fn run_into(&mut self, plant: &mut dyn Plant, cfg: &LoopConfig, rec: &mut dyn Recorder) -> Result<(), RunError>;
}

impl<S: Scheme> Runnable for S {
    fn run_into(&mut self, plant: &mut dyn Plant, cfg: &LoopConfig, rec: &mut dyn Recorder) -> Result<(), RunError> {
        run_loop_into(plant, self, cfg, rec)
    }
}

/// Run the closed loop, handing every record to `rec` (the records up to a failure, then the
/// error).
pub(crate) fn run_loop_into<P: Plant + ?Sized, S: Scheme, R: Recorder + ?Sized>(
    plant: &mut P,
    scheme: &mut S,
    cfg: &LoopConfig,
    log: &mut R,
) -> Result<(), RunError> {
    let dt = plant.dt();
    let mut sensors = Sensors::new(cfg.sensors, dt, plant.time(), &plant.state());
    // the navigation filter, when the schemes read it
    let mut nav = match cfg.navigation.filter {
        Filter::Eskf => cfg.navigation.navigator(cfg.sensors, plant.time(), &plant.state()),
        Filter::None => None,
    };
    let mut nav_acc = NavAccumulator::default();
    if nav.is_some() {
        sensors.keep_fresh();
    }
    sensors.update(plant.time(), &plant.state());
    feed(&mut sensors, &mut nav, cfg.sensors);
    let y0 = S::Meas::sense(&seen_by_scheme(&nav, &sensors, plant.time(), &plant.state()));
    let mut xc = scheme.init(&y0, &cfg.target(plant.time(), &y0), &cfg.observer_init);
    let ideal = sensors.is_ideal();
    // the scheme's desired motion at a record's own state, for a recorder that reads it
    let keep_target = ideal && log.uses_target();
    let mut bank = cfg.thrusters.map(|th| ThrusterBank::new(th.layout(), th.response));
    if let Some(th) = cfg.thrusters {
        log.thrusters(th.layout(), cfg.steps + 1);
    }
    // the thrusters' set-points and thrusts at a record's time
    let record_thrust = |log: &mut R, bank: &Option<ThrusterBank>, u: &Option<Thrusts>| {
        if let (Some(b), Some(u)) = (bank, u) {
            log.thrust(u, &b.thrusts_at(0.0));
        }
    };
    // one record: the true state, what the scheme saw (`seen`, the sensors' reading), its
    // estimate from that, and the wrenches
    // (`seen`: what the scheme read; `raw`: the sensors' values, which the log keeps as the
    // measured ones)
    let record = |log: &mut R,
                  scheme: &S,
                  t: f64,
                  x: &PlantState,
                  (seen, raw): (&PlantState, &PlantState),
                  xc: &S::State,
                  cmd: Wrench,
                  app: Wrench,
                  target: Option<&Target>| {
        log.record(Record::new(t, x, scheme.estimate(&S::Meas::sense(seen), xc), cmd, app), raw, ideal, target);
    };
    // the law of the final instant's evaluation: the continuous one, or the sampled one
    let mut final_law = None;
    let mut dist = DisturbanceCache::default();
    match cfg.timing {
        ControlTiming::Continuous => {
            let tableau = plant.stage_tableau().ok_or(RunError::NeedsStages { plant: plant.name() })?;
            for k in 0..cfg.steps {
                let (t, x) = (plant.time(), plant.state());
                if k > 0 {
                    sensors.update(t, &x);
                    feed(&mut sensors, &mut nav, cfg.sensors);
                }
                let raw = sensors.read(&x);
                let seen = navigated(&nav, &mut nav_acc, log, t, &x).unwrap_or(raw);
                let mut input = CoIntegrated {
                    scheme: &*scheme,
                    cfg,
                    sensors: &sensors,
                    nav: nav.as_ref(),
                    comb: StageCombiner::new(tableau, xc, dt),
                    first: None,
                    first_target: None,
                    keep_target,
                    bank: bank.as_mut().map(|b| (b, t)),
                    disturbance: &mut dist,
                };
                let stepped = plant.step(&mut input);
                let CoIntegrated { first, comb, first_target, .. } = input;
                if let Some(why) = scheme.failure() {
                    return Err(RunError::Scheme { t, why });
                }
                // the first stage's target, if it was evaluated at this record's time and state
                let target = first_target.filter(|(t1, x1, _)| *t1 == t && *x1 == x).map(|f| f.2);
                if let Some((_, _, u)) = &first {
                    record_thrust(log, &bank, u);
                }
                if let Some(b) = &mut bank {
                    b.finish(dt);
                }
                if let Err(e) = stepped {
                    // keep the last valid state (the start of the failed step) in the log
                    if let Some((cmd, app, _)) = first {
                        record(log, scheme, t, &x, (&seen, &raw), &xc, cmd, app, target.as_ref());
                    }
                    return Err(e.into());
                }
                let (Some((cmd, app, _)), true) = (first, comb.is_complete()) else {
                    return Err(RunError::StageMismatch { plant: plant.name(), got: comb.next_stage(), want: tableau.stages });
                };
                record(log, scheme, t, &x, (&seen, &raw), &xc, cmd, app, target.as_ref());
                xc = comb.finish();
            }
        }
        ControlTiming::Sampled { rate_hz, discretization } => {
            let m = 1.0 / (rate_hz * dt);
            if m < 1.0 - 1e-9 || (m - m.round()).abs() > 1e-6 {
                return Err(RunError::Timing { rate_hz, dt });
            }
            let every = m.round() as usize;
            let ts = every as f64 * dt;
            final_law = Some((ts, discretization));
            let (mut cmd, mut app, mut u) = (Wrench::zero(), Wrench::zero(), None);
            // The controller's state as of its last sample (held between samples for the log).
            let mut xc_logged = xc;
            for k in 0..cfg.steps {
                let (t, x) = (plant.time(), plant.state());
                if k > 0 {
                    sensors.update(t, &x);
                    feed(&mut sensors, &mut nav, cfg.sensors);
                }
                let raw = sensors.read(&x);
                let seen = navigated(&nav, &mut nav_acc, log, t, &x).unwrap_or(raw);
                let mut target = None;
                if k % every == 0 {
                    let e = cfg.evaluate(t, &seen, |y, target| scheme.command_sampled(y, &xc, target, ts, discretization));
                    if let Some(why) = scheme.failure() {
                        return Err(RunError::Scheme { t, why });
                    }
                    if keep_target {
                        target = Some(e.target);
                    }
                    xc_logged = xc;
                    (cmd, app, u) = (e.cmd, e.app, e.u);
                    // one forward-Euler step of the sample period, with the measurement held:
                    // `xc + ts rate` (what `integrate::step(&EULER, ..)` gives, to the bit,
                    // without the stage bookkeeping)
                    let rate = scheme.rate(&e.y, &xc, &e.target, &e.app);
                    xc = xc.add_scaled(&rate, ts);
                }
                if let (Some(b), Some(u)) = (&mut bank, &u) {
                    b.set(u);
                }
                record_thrust(log, &bank, &u);
                let stepped =
                    plant.step(&mut Held { control: app, cfg, bank: bank.as_mut().map(|b| (b, t)), disturbance: &mut dist });
                if let Some(b) = &mut bank {
                    b.finish(dt);
                }
                record(log, scheme, t, &x, (&seen, &raw), &xc_logged, cmd, app, target.as_ref());
                stepped?;
            }
        }
    }
    // The final instant: the wrench the controller would command there (with its own law).
    let (t, x) = (plant.time(), plant.state());
    sensors.update(t, &x);
    feed(&mut sensors, &mut nav, cfg.sensors);
    let raw = sensors.read(&x);
    let seen = navigated(&nav, &mut nav_acc, log, t, &x).unwrap_or(raw);
    let e = cfg.evaluate(t, &seen, |y, target| match final_law {
        None => scheme.command(y, &xc, target),
        Some((h, d)) => scheme.command_sampled(y, &xc, target, h, d),
    });
    if let Some(why) = scheme.failure() {
        return Err(RunError::Scheme { t, why });
    }
    record_thrust(log, &bank, &e.u);
    record(log, scheme, t, &x, (&seen, &raw), &xc, e.cmd, e.app, keep_target.then_some(&e.target));
    if let Some(n) = &nav {
        log.navigation_stats(&nav_acc.finish(n));
    }
    Ok(())
}

/// Hand the readings taken since the last call to the filter (nothing without one).
fn feed(sensors: &mut Sensors, nav: &mut Option<Navigator>, cfg: &SensorsConfig) {
    if let Some(nav) = nav {
        crate::gnc::navigation::feed(nav, sensors.drain_fresh(), cfg);
    }
}

/// With a filter: its estimate at `t` as the state the schemes read, its errors against the true
/// `x` accumulated, and its sample handed to the log.
fn navigated<R: Recorder + ?Sized>(nav: &Option<Navigator>, acc: &mut NavAccumulator, log: &mut R, t: f64, x: &PlantState) -> Option<PlantState> {
    let nav = nav.as_ref()?;
    let e = nav.estimate_at(t);
    log.navigation(&acc.add(nav, &e, x));
    Some(as_state(&e))
}

/// What the schemes read at `(t, x)`: the filter's estimate, or the sensors' values.
fn seen_by_scheme(nav: &Option<Navigator>, sensors: &Sensors, t: f64, x: &PlantState) -> PlantState {
    match nav {
        Some(n) => as_state(&n.estimate_at(t)),
        None => sensors.read(x),
    }
}
