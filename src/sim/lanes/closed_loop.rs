//! The closed loops of [`crate::sim::runner`] for four or eight runs of one scheme at once (a
//! lane type `L`: [`F4`], [`F8`]; the same code for both, compiled for the CPU's SIMD level).
//!
//! - **Sampled**: at every control instant sense -> reference -> the laws ((46), (47) with
//!   either discretisation, (48), (49), or the PID) -> saturate -> the observer ((42) or (50))
//!   and the laws' integrals by one forward-Euler step of the sample period; between them the
//!   applied wrench is held.
//! - **Continuous** (the runner's `CoIntegrated`): the same evaluation at each of RK4's four
//!   stages, at the stage time and state, with the continuous law; the scheme's own state
//!   (observer, integrals) is stepped with the same stages (`StageCombiner`), so plant and
//!   scheme are one ODE.
//!
//! With ideal thrusters (`[actuation]` with `response = "ideal"`) each lane's saturated command is
//! allocated by the single run's own allocator at every evaluation (`LaneThrusters`: the
//! active-set solve has branches of its own per run, so it runs lane by lane, in `f64`), and
//! the plant and the scheme get the wrench the set-points deliver, as in the single run.
//!
//! The plant (24)-(25) takes RK4 steps of `dt` with the disturbance at its stage times. The
//! records go to the single run's accumulator with a lane per run (`MetricsAcc<L>`) with what
//! the single-run loop hands its `crate::sim::metrics::online::OnlineMetrics` (the same record,
//! the same desired motion), so each lane's metrics are that run's to the bit.

use std::sync::Arc;

use crate::base::real::splat3;
use crate::base::simd::{F4, F8, Lanes};
use crate::gnc::control::discrete::Solve3;
use crate::sim::metrics::{MetricsAcc, Point};
use crate::base::integrate::{OdeState, RK4, StageCombiner};
use crate::model::plant::rk4_step_in;
use crate::gnc::control::backstepping::Integrals;
use crate::gnc::control::pid::Pid;
use crate::gnc::control::{Backstepping, Discretization, FtLaws, Saturation};
use crate::gnc::observer::ObserverState;
use crate::sim::scheme_name::SchemeName;
use super::{LawKind, ObserverKind};
use crate::sim::experiment::RunSpec;
use crate::base::math::sgn_nonzero;
use crate::sim::metrics::Metrics;
use crate::gnc::observer::{FtObserver, PassiveObserver};
use crate::model::plant::PlantState;
use crate::gnc::reference::{Reference, Target};

use crate::sim::scenario::ControlTiming;
use crate::gnc::actuation::{Allocator, MAX_THRUSTERS, Thrusts};
use crate::sim::metrics::thruster_usage::UsageAcc;

/// A 3-vector of lanes.
type V3<L> = nalgebra::Vector3<L>;
/// A wrench per lane.
type W<L> = crate::base::wrench::Wrench<L>;
/// A vehicle per lane.
type P<L> = crate::model::vehicle::VehicleParams<L>;
/// A plant state per lane.
type X<L> = crate::base::state::PlantState<L>;
/// The observer state per lane.
type Z<L> = ObserverState<L>;

/// What the loop asks of its lane type: lanes ([`Lanes`]) with the sampled law's solves
/// ([`Solve3`]).
pub(crate) trait LaneType: Lanes + Solve3 {}

impl<L: Lanes + Solve3> LaneType for L {}

/// An observer in every lane: (42)-(44) or (50).
enum LaneObserver<L: LaneType> {
    Ft(FtObserver<L>),
    Passive(PassiveObserver<L>),
}

impl<L: LaneType> LaneObserver<L> {
    /// `(z^1_dot, z^2_dot)` for the measured `r`, `q` (`rot = R(q)`) and the applied `tau1`.
    #[inline(always)]
    fn rate(&self, r: &V3<L>, q: &crate::base::math::Quat<L>, rot: &nalgebra::Matrix3<L>, x: &Z<L>, tau1: &V3<L>) -> Z<L> {
        match self {
            LaneObserver::Ft(o) => o.rate_with(r, q, rot, x, tau1),
            LaneObserver::Passive(o) => o.rate_with(r, q, rot, x, tau1),
        }
    }

    /// The body-frame injection `M1^-1 R^T` of its `z^2_dot` (what backstepping differentiates).
    #[inline(always)]
    fn injection(&self, r: &V3<L>, rot: &nalgebra::Matrix3<L>, x: &Z<L>) -> V3<L> {
        match self {
            LaneObserver::Ft(o) => o.injection_with(r, rot, x),
            LaneObserver::Passive(o) => o.injection_with(r, rot, x),
        }
    }
}

/// Laws in every lane: the finite-time (35)/(46), (39)/(47), or backstepping (48), (49).
enum LaneLaws<L: LaneType> {
    Ft(FtLaws<L>),
    Backstepping(Backstepping<L>),
    Pid(Pid<L>),
}

/// The scheme in every lane, the single run's own parts: the laws, the observer (none: the
/// measured `r`, `v`, as `ft-state`) and the limits.
struct LaneScheme<L: LaneType> {
    laws: LaneLaws<L>,
    observer: Option<LaneObserver<L>>,
    saturation: Saturation,
    m1: V3<L>,
}

/// The scheme `name` in every lane, from the scenario's gains tables as the registry builds it
/// (`crate::sim::builtins`); `None` for a scheme the lanes do not run.
fn scheme_of<L: LaneType>(name: &SchemeName, sc: &crate::sim::scenario::Scenario, nominal: &crate::model::vehicle::VehicleParams) -> Option<LaneScheme<L>> {
    let (g, bs) = (&sc.scheme.finite_time, &sc.scheme.backstepping);
    let ft_observer = || LaneObserver::Ft(FtObserver::in_lanes(&FtObserver::new(g.l1, g.l2, g.alpha1.value(), nominal)));
    let passive = || LaneObserver::Passive(PassiveObserver::in_lanes(&PassiveObserver::new(bs.k3, bs.k4, nominal)));
    let ft_laws = || LaneLaws::Ft(FtLaws::in_lanes(&FtLaws::new(g, nominal)));
    let backstepping = || LaneLaws::Backstepping(Backstepping::in_lanes(&Backstepping::new(bs, nominal)));
    let (laws, observer) = super::parts(name)?;
    let laws = match laws {
        LawKind::FiniteTime => ft_laws(),
        LawKind::Backstepping => backstepping(),
        LawKind::Pid => LaneLaws::Pid(Pid::in_lanes(&Pid::new(sc.scheme.pid, nominal))),
    };
    let observer = observer.map(|o| match o {
        ObserverKind::FiniteTime => ft_observer(),
        ObserverKind::Passive => passive(),
    });
    Some(LaneScheme { laws, observer, saturation: sc.limits, m1: crate::base::real::splat3(&nominal.m1) })
}


/// Ideal thrusters in every lane (the single run's `LoopConfig::evaluate` with thrusters and its
/// `ThrusterBank` of `ideal` response): each lane's allocator, the set-points of its latest
/// evaluation, the set-points its thrusters hold (those of the step's first evaluation, which
/// the single run hands `ThrusterBank::set`; an ideal thruster's thrust is its set-point) and
/// its thruster-usage accumulator (the single run's `OnlineMetrics::thrust` and `push`).
struct LaneThrusters<'a> {
    alloc: Vec<&'a Allocator>,
    latest: Vec<Thrusts>,
    held: Vec<Thrusts>,
    usage: Vec<UsageAcc>,
    /// Each lane's allocated wrench of the latest evaluation (scratch).
    achieved: [crate::base::wrench::Wrench; crate::base::real::MAX_LANES],
}

impl<'a> LaneThrusters<'a> {
    /// For the lanes' allocators (one per lane).
    fn new(alloc: Vec<&'a Allocator>) -> Self {
        let n = alloc.len();
        let usage = alloc.iter().map(|a| UsageAcc::new(a.layout())).collect();
        let none = vec![[0.0; MAX_THRUSTERS]; n];
        LaneThrusters { alloc, latest: none.clone(), held: none, usage, achieved: Default::default() }
    }

    /// Each lane's saturated command `sat` allocated (the single run's
    /// `th.allocator.allocate(&sat)`): its set-points kept as the latest, the wrench they
    /// deliver, `B u`, returned in its lane.
    #[inline(always)]
    fn allocate<L: LaneType>(&mut self, sat: &W<L>) -> W<L> {
        for i in 0..L::LANES {
            let a = self.alloc[i].allocate(&sat.lane(i));
            self.latest[i] = a.u;
            self.achieved[i] = a.achieved;
        }
        W::<L>::from_lanes(|i| self.achieved[i])
    }

    /// The thrusters take the latest evaluation's set-points (`ThrusterBank::set`).
    #[inline(always)]
    fn hold(&mut self) {
        self.held.copy_from_slice(&self.latest);
    }

    /// A record's thruster use in every lane, before the record itself (the single run's
    /// `log.thrust(u, bank.thrusts_at(0))`, then `OnlineMetrics::push`'s `UsageAcc::record` of the
    /// saturated and the applied wrench): the set-points given are the held ones, or at the
    /// final instant (`last`) the final evaluation's, which the thrusters never take.
    #[inline(always)]
    fn record<L: LaneType>(&mut self, saturation: &Saturation, t: f64, cmd: &W<L>, app: &W<L>, last: bool) {
        for i in 0..L::LANES {
            let set = if last { &self.latest[i] } else { &self.held[i] };
            self.usage[i].thrust(set, &self.held[i]);
            self.usage[i].record(t, &saturation.apply(&cmd.lane(i)), &app.lane(i));
        }
    }
}

/// What one record of the lanes holds.
struct Rec<'a, L: LaneType> {
    t: f64,
    x: &'a X<L>,
    z1: &'a V3<L>,
    v_hat: &'a V3<L>,
    cmd: &'a W<L>,
    app: &'a W<L>,
    target: Option<&'a Target<L>>,
}

/// One lane's run, set up as `experiment::run_metrics` sets it up.
struct Setup {
    params: crate::model::vehicle::VehicleParams,
    x0: PlantState,
    z0: crate::gnc::observer::ObserverState,
    s: f64,
    disturbance: crate::model::disturbance::Disturbance,
    /// The run's ocean current (`experiment::run_metrics`' `Scenario::current_from` at `t = 0`).
    current: Option<crate::model::current::Current>,
}

/// `spec`'s true plant, initial state, observer start and `s = sgn(e_eta(0))`; `None` where the
/// single-run path would fail before its first step (it then reports the error itself).
fn setup(spec: &RunSpec, reference: &dyn Reference) -> Option<Setup> {
    let sc = &spec.scenario;
    let params = sc.uncertainty.apply(&spec.nominal).ok()?;
    params.validate().ok()?;
    let x0 = sc.initial_state();
    crate::model::plant::check_new_state(0.0, &x0).ok()?;
    let init = sc.observer_init();
    // Composed::init: the observer's (both observers start at ObserverState::initial) and the
    // laws' (FtLaws::init's s; the backstepping integrals start at zero)
    let z0 = crate::gnc::observer::ObserverState::initial(&spec.nominal.m1, &x0.q, &init.r_hat, &init.v_hat);
    let target0 = Target::new(reference, 0.0, &spec.nominal.m1, &x0.q, &x0.w);
    let current = sc.current_from(0.0).ok()?;
    Some(Setup { params, x0, z0, s: sgn_nonzero(target0.des.e_q.eta), disturbance: sc.disturbance, current })
}

/// Run `specs` (batchable together: [`super::batch_key`] equal) in batches of their key's width
/// ([`super::BatchKey::width`]) and return each one's metrics, or `None` for a run that failed
/// (set-up or divergence), which the caller runs on its own to report the failure as the
/// single-run path does.
pub fn run_metrics(specs: &[&RunSpec]) -> Vec<Option<Metrics>> {
    let Some(first) = specs.first() else {
        return vec![];
    };
    let width = super::batch_key(first).map_or(4, |k| k.width());
    specs.chunks(width).flat_map(|batch| run_metrics_in(width, batch)).collect()
}

/// [`run_metrics`] in `lanes` lanes (4 or 8; `specs.len() <= lanes`), whatever the CPU: each
/// lane's metrics are the same to the bit at either width (`tests/sim/lanes.rs`).
pub fn run_metrics_in(lanes: usize, specs: &[&RunSpec]) -> Vec<Option<Metrics>> {
    assert!(lanes == 4 || lanes == 8, "4 or 8 lanes");
    assert!((1..=lanes).contains(&specs.len()), "1 to {lanes} runs in {lanes} lanes");
    // the loop compiled for one SIMD level per width, the same IEEE operations, so the same bits
    // at any level: eight lanes for AVX-512 only, four for AVX2 (one instruction per lane
    // operation) or the baseline (SSE2: two). AVX-512 with four lanes was measured no faster
    // than AVX2 (CHANGELOG, 2026-12-22); eight lanes asked for on a CPU without AVX-512 run as
    // two batches of four (the same bits).
    if lanes == 8 && !crate::base::simd::has_avx512() {
        return specs.chunks(4).flat_map(|half| run_metrics_in(4, half)).collect();
    }
    use pulp::Simd;
    #[cfg(target_arch = "x86_64")]
    {
        if lanes == 8 {
            let v4 = pulp::x86::V4::try_new().expect("AVX-512, checked above");
            return Simd::vectorize(v4, Batch::<F8>(specs, std::marker::PhantomData));
        }
        if let Some(v3) = pulp::x86::V3::try_new() {
            return Simd::vectorize(v3, Batch::<F4>(specs, std::marker::PhantomData));
        }
    }
    pulp::Scalar::new().vectorize(Batch::<F4>(specs, std::marker::PhantomData))
}

/// The loop as pulp's unit of dispatch: `with_simd` is instantiated once per SIMD level it is
/// run at, each compiled with that level's instructions, and the loop (all `inline(always)`) is
/// inlined into it (a closure would not be: the compiler keeps a body this large out of line,
/// compiled for the baseline).
struct Batch<'a, L>(&'a [&'a RunSpec], std::marker::PhantomData<L>);

impl<L: LaneType> pulp::WithSimd for Batch<'_, L> {
    type Output = Vec<Option<Metrics>>;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, simd: S) -> Self::Output {
        run_lanes::<L, S>(self.0, simd)
    }
}

#[inline(always)]
fn run_lanes<L: LaneType, S: pulp::Simd>(specs: &[&RunSpec], simd: S) -> Vec<Option<Metrics>> {
    let n = L::LANES;
    assert!((1..=n).contains(&specs.len()), "1 to {n} runs in the lanes");
    let first = specs[0];
    let sc = &first.scenario;
    let dt = sc.dt_s;
    // the sampled law's period and discretisation, or `None`: continuous control
    let sampled = match sc.control {
        ControlTiming::Sampled { rate_hz, discretization } => {
            let m = 1.0 / (rate_hz * dt);
            if m < 1.0 - 1e-9 || (m - m.round()).abs() > 1e-6 {
                return vec![None; specs.len()];
            }
            Some((m.round() as usize, discretization))
        }
        ControlTiming::Continuous => None,
    };
    let reference: Arc<dyn Reference> = Arc::new(sc.reference.clone());
    let Some(mut scheme) = scheme_of::<L>(&first.scheme, sc, &first.nominal) else {
        return vec![None; specs.len()];
    };
    let observed = scheme.observer.is_some();
    let setups: Vec<Option<Setup>> = specs.iter().map(|s| setup(s, &*reference)).collect();
    // lanes without a run (fewer than the width, or a failed set-up) repeat a lane that has one
    let Some(filler) = setups.iter().position(Option::is_some) else {
        return vec![None; specs.len()];
    };
    // the run lane `i` holds: its own, or the filler's
    let run_of = |i: usize| if setups.get(i).is_some_and(Option::is_some) { i } else { filler };
    let pick = |i: usize| setups[run_of(i)].as_ref().expect("a run with a set-up");
    // ideal thrusters (the batch key: every run of the batch has them or none): each lane's
    // allocator is its run's
    let mut thrusters = first.thrusters.as_ref().map(|_| {
        LaneThrusters::new((0..n).map(|i| &specs[run_of(i)].thrusters.as_ref().expect("the batch key: all or none").allocator).collect())
    });
    let p = P::<L>::from_lanes(|i| pick(i).params.clone());
    let mut x = X::<L>::from_lanes(|i| pick(i).x0);
    // without an observer nothing is logged as an estimate: NaN in the records (the lanes'
    // accumulator reads a NaN `r^` as no estimate)
    let none = V3::repeat(L::splat(f64::NAN));
    let z = if observed { Z::<L>::from_lanes(|i| pick(i).z0) } else { Z { z1: none, z2: none } };
    let mut xc = Ctrl { z, ints: Integrals::zero(), pid: V3::zeros() };
    let s = L::from_lanes(|i| pick(i).s);
    let dist: Vec<crate::model::disturbance::Disturbance> = (0..n).map(|i| pick(i).disturbance).collect();
    let disturbed = dist.iter().any(|d| d.enabled);
    // each lane's current, where the batch has one (its key: every run of it or none)
    let currents: Option<Vec<crate::model::current::Current>> = (0..n).map(|i| pick(i).current.clone()).collect();
    let currents = currents.as_deref();
    let mut env = Env { reference: &*reference, s, dist: &dist, disturbed, cached: None };
    // which lanes hold a live run, a bit each
    let mut alive: u64 = (0..n).filter(|&i| setups.get(i).is_some_and(Option::is_some)).fold(0, |m, i| m | 1 << i);

    let steps = sc.steps();
    let end = steps as f64 * dt;
    let mut online = MetricsAcc::<L>::new(&sc.limits, sc.steps_per_sample(), end);
    let mut clock = crate::model::plant::Clock::new(0.0, dt);
    let m1 = scheme.m1;

    let zero = W::<L>::default();
    let (mut cmd, mut app) = (zero, zero);
    let mut xc_logged = xc.z;
    // the law of every evaluation: the sampled one (period, discretisation), or the continuous
    // one (which the explicit discretisation evaluates, whatever the period)
    let law = match sampled {
        Some((every, d)) => (every as f64 * dt, d),
        None => (dt, Discretization::Explicit),
    };
    for k in 0..steps {
        let t = clock.time();
        let (next, rec_z1, v_hat_logged, target) = match sampled {
            Some((every, _)) => {
                let mut target = None;
                let v_hat_logged;
                if k % every == 0 {
                    let (tg, v_hat, c, a) = evaluate_in(simd, &mut scheme, thrusters.as_mut(), env.reference, s, t, &x, &xc, law);
                    if let Some(th) = &mut thrusters {
                        th.hold();
                    }
                    xc_logged = xc.z;
                    (cmd, app) = (c, a);
                    // Composed::rate, one forward-Euler step of the sample period (the
                    // observer's, the integrals' of the estimate z^1 before the step)
                    xc = xc.add_scaled(&scheme.rate(&x, &xc, &tg, &app), law.0);
                    v_hat_logged = if observed { v_hat } else { none };
                    target = Some(tg);
                } else if observed {
                    v_hat_logged = xc_logged.v_hat(&m1, &x.q);
                } else {
                    v_hat_logged = none;
                }
                // the applied wrench held over the step, plus each lane's disturbance at the
                // stage times
                let next = rk4_step_in(&p, currents, t, &x, dt, Held { env: &mut env, control: app });
                (next, xc_logged.z1, v_hat_logged, target)
            }
            None => {
                // CoIntegrated: the scheme at every stage's state, its own state integrated
                // with the same stages
                let mut stages = Stages {
                    simd,
                    scheme: &mut scheme,
                    thrusters: thrusters.as_mut(),
                    env: &mut env,
                    law,
                    comb: StageCombiner::new(&RK4, xc, dt),
                    first: None,
                };
                let next = rk4_step_in(&p, currents, t, &x, dt, &mut stages);
                let Stages { comb, first, .. } = stages;
                let (tg, v_hat, c, a) = first.expect("RK4 evaluates its first stage");
                (cmd, app) = (c, a);
                let z1 = xc.z.z1;
                xc = comb.finish();
                (next, z1, if observed { v_hat } else { none }, Some(tg))
            }
        };
        record(
            &mut online,
            env.reference,
            &m1,
            Rec { t, x: &x, z1: &rec_z1, v_hat: &v_hat_logged, cmd: &cmd, app: &app, target: target.as_ref() },
        );
        if let Some(th) = &mut thrusters {
            th.record(&scheme.saturation, t, &cmd, &app, false);
        }
        let ok = next.plausible();
        alive &= ok;
        if alive == 0 {
            return vec![None; specs.len()];
        }
        // a lane that failed goes on with a copy of a live one's state (no NaN or overflow in
        // its arithmetic); nothing of it is recorded
        x = next;
        if ok != (1u64 << n) - 1 {
            let live = alive.trailing_zeros() as usize;
            let (xs, zs) = (x.lane(live), xc.z.lane(live));
            let ok = |i: usize| ok >> i & 1 == 1;
            x = X::<L>::from_lanes(|i| if ok(i) { x.lane(i) } else { xs });
            xc.z = Z::<L>::from_lanes(|i| if ok(i) { xc.z.lane(i) } else { zs });
        }
        clock.advance();
    }
    // the final instant, with the run's law
    let t = clock.time();
    let (tg, v_hat, c, a) = evaluate_in(simd, &mut scheme, thrusters.as_mut(), env.reference, s, t, &x, &xc, law);
    let v_hat = if observed { v_hat } else { none };
    record(&mut online, env.reference, &m1, Rec { t, x: &x, z1: &xc.z.z1, v_hat: &v_hat, cmd: &c, app: &a, target: Some(&tg) });
    if let Some(th) = &mut thrusters {
        th.record(&scheme.saturation, t, &c, &a, true);
    }
    let mut usage = thrusters.map(|th| th.usage.into_iter());
    (0..specs.len())
        .map(|i| {
            let lane = online.lane(i);
            let lane = match usage.as_mut().and_then(Iterator::next) {
                Some(u) => lane.with_usage(u),
                None => lane,
            };
            (alive >> i & 1 == 1).then(|| lane.finish())
        })
        .collect()
}

/// The scheme's own state in every lane (the single run's `(O::State, C::State)`): the
/// observer's `z` (NaN without one), the backstepping integrals (48), (49) and the PID's
/// integral (zero where the laws have none).
#[derive(Clone, Copy)]
struct Ctrl<L: LaneType> {
    z: Z<L>,
    ints: Integrals<L>,
    pid: V3<L>,
}

impl<L: LaneType> OdeState for Ctrl<L> {
    /// Each part's own `x + h k` (the PID's: `[f64; 3]`'s).
    #[inline(always)]
    fn add_scaled(&self, k: &Self, h: f64) -> Self {
        Ctrl { z: self.z.add_scaled(&k.z, h), ints: self.ints.add_scaled(&k.ints, h), pid: self.pid + k.pid * L::splat(h) }
    }
}

/// What every evaluation reads besides the scheme: the desired motion, `s = sgn(e_eta(0))` of
/// each lane, and each lane's disturbance (with the last stage time's value).
struct Env<'a, L: LaneType> {
    reference: &'a dyn Reference,
    s: L,
    dist: &'a [crate::model::disturbance::Disturbance],
    disturbed: bool,
    cached: Option<(f64, W<L>)>,
}

impl<L: LaneType> Env<'_, L> {
    /// `control` plus each lane's disturbance at the stage time `ts` (the plant's
    /// `f.control + f.disturbance`; without a disturbance, `+ 0` as there).
    #[inline(always)]
    fn total(&mut self, control: W<L>, ts: f64) -> W<L> {
        if self.disturbed { control + disturbance(self.dist, &mut self.cached, ts) } else { control + W::default() }
    }
}

/// The applied wrench held over a step, plus each lane's disturbance at the stage times (the
/// single run's `Held`; a type, not a closure, so that it is inlined into the loop's SIMD level).
struct Held<'a, 'e, L: LaneType> {
    env: &'a mut Env<'e, L>,
    control: W<L>,
}

impl<L: LaneType> crate::model::plant::StageWrench<L> for Held<'_, '_, L> {
    #[inline(always)]
    fn at(&mut self, _: usize, t: f64, _: &X<L>) -> W<L> {
        self.env.total(self.control, t)
    }
}

/// Continuous control over one RK4 step (the single run's `CoIntegrated`): at every stage the
/// whole control system at the stage state, the scheme's state at the same stage, and the
/// first stage's evaluation kept for the record.
struct Stages<'a, 'e, 't, L: LaneType, S> {
    simd: S,
    scheme: &'a mut LaneScheme<L>,
    thrusters: Option<&'a mut LaneThrusters<'t>>,
    env: &'a mut Env<'e, L>,
    law: (f64, Discretization),
    comb: StageCombiner<Ctrl<L>>,
    first: Option<(Target<L>, V3<L>, W<L>, W<L>)>,
}

impl<L: LaneType, S: pulp::Simd> crate::model::plant::StageWrench<L> for &mut Stages<'_, '_, '_, L, S> {
    #[inline(always)]
    fn at(&mut self, stage: usize, t: f64, x: &X<L>) -> W<L> {
        let xc = self.comb.stage_state();
        let (tg, v_hat, cmd, app) = evaluate_in(self.simd, self.scheme, self.thrusters.as_deref_mut(), self.env.reference, self.env.s, t, x, &xc, self.law);
        // the thrusters take the first stage's set-points for the step
        if stage == 0
            && let Some(th) = self.thrusters.as_deref_mut()
        {
            th.hold();
        }
        self.comb.push(self.scheme.rate(x, &xc, &tg, &app));
        let total = self.env.total(app, t);
        if stage == 0 {
            self.first = Some((tg, v_hat, cmd, app));
        }
        total
    }
}

impl<L: LaneType> LaneScheme<L> {
    /// `Composed::rate`: the observer's (42) or (50) with the applied force, the backstepping
    /// integrals' of the estimate `z^1`, the PID integral's of the measured `r` (each zero where
    /// the scheme has none).
    #[inline(always)]
    fn rate(&self, x: &X<L>, xc: &Ctrl<L>, tg: &Target<L>, app: &W<L>) -> Ctrl<L> {
        let zero = V3::zeros();
        let z = match &self.observer {
            Some(observer) => observer.rate(&x.r, &x.q, &tg.des.rot, &xc.z, &app.force),
            None => Z { z1: zero, z2: zero },
        };
        let (ints, pid) = match &self.laws {
            LaneLaws::Backstepping(_) => (Integrals::rate(&tg.rs, &xc.z.z1, &x.q), zero),
            LaneLaws::Pid(pid) => (Integrals::zero(), pid.integral_rate(&tg.rs, &x.r, &xc.pid)),
            LaneLaws::Ft(_) => (Integrals::zero(), zero),
        };
        Ctrl { z, ints, pid }
    }
}

/// sense -> target -> command -> saturate (-> allocate, with thrusters) at `(t, x)` with the
/// observer state `xc` (`LoopConfig::evaluate` of the single-run loop): the reference sample
/// with the desired motion, the estimate `v^`, the commanded and the applied wrench.
///
/// A function of its own ([`Evaluate`]), compiled at the loop's SIMD level (`simd`'s) and
/// called from the loop rather than inlined at each of its six places (the sampled law's, the
/// four RK4 stages' of continuous control, the final instant's): one copy of the control system
/// in the loop's code, which keeps the optimiser's work on the loop short (the library's build 2.5
/// times shorter, and the loop no slower: `CHANGELOG.md`, 2026-12-25).
#[inline(always)]
#[allow(clippy::too_many_arguments)]
fn evaluate_in<L: LaneType, S: pulp::Simd>(
    simd: S,
    scheme: &mut LaneScheme<L>,
    thrusters: Option<&mut LaneThrusters<'_>>,
    reference: &dyn Reference,
    s: L,
    t: f64,
    x: &X<L>,
    ctrl: &Ctrl<L>,
    law: (f64, Discretization),
) -> (Target<L>, V3<L>, W<L>, W<L>) {
    simd.vectorize(Evaluate { scheme, thrusters, reference, s, t, x, ctrl, law })
}

/// [`evaluate_in`]'s arguments, as pulp's unit of dispatch.
struct Evaluate<'a, 't, L: LaneType> {
    scheme: &'a mut LaneScheme<L>,
    thrusters: Option<&'a mut LaneThrusters<'t>>,
    reference: &'a dyn Reference,
    s: L,
    t: f64,
    x: &'a X<L>,
    ctrl: &'a Ctrl<L>,
    law: (f64, Discretization),
}

impl<L: LaneType> pulp::WithSimd for Evaluate<'_, '_, L> {
    type Output = (Target<L>, V3<L>, W<L>, W<L>);

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) -> Self::Output {
        let Evaluate { scheme, thrusters, reference, s, t, x, ctrl, law: (h, discretization) } = self;
        let (xc, ints, pid_int) = (&ctrl.z, &ctrl.ints, &ctrl.pid);
        let m1 = &scheme.m1;
        let target = Target::<L>::new(reference, t, m1, &x.q, &x.w);
        let rot = &target.des.rot;
        let (r_hat, v_hat) = match scheme.observer {
            Some(_) => xc.estimate(m1, rot),
            None => (x.r, x.v),
        };
        let cmd = match (&mut scheme.laws, &scheme.observer) {
            (LaneLaws::Ft(laws), _) => laws.sampled_wrench(&target, s, &x.q, &x.w, &r_hat, &v_hat, h, discretization),
            (LaneLaws::Backstepping(b), Some(observer)) => {
                let injection = observer.injection(&x.r, rot, xc);
                let f = b.tau1(&target.rs, &x.q, &x.w, rot, &r_hat, &xc.z2, &injection, &ints.e);
                W::new(f, b.tau2(&target.rs, &x.q, &x.w, &v_hat, &ints.q))
            }
            (LaneLaws::Backstepping(_), None) => unreachable!("backstepping always has an observer (scheme_of)"),
            (LaneLaws::Pid(pid), _) => pid.wrench(&target, &x.q, &x.w, &r_hat, &v_hat, pid_int),
        };
        let sat = scheme.saturation.apply(&cmd);
        // with thrusters: the wrench each lane's set-points deliver
        let app = match thrusters {
            Some(th) => th.allocate(&sat),
            None => sat,
        };
        (target, v_hat, cmd, app)
    }
}

/// The disturbance of each lane at the stage time `ts`, computed once per distinct time
/// (the single-run loop's `DisturbanceCache`: RK4's middle stages share `t + dt/2`).
#[inline(always)]
fn disturbance<L: LaneType>(dist: &[crate::model::disturbance::Disturbance], cached: &mut Option<(f64, W<L>)>, ts: f64) -> W<L> {
    match *cached {
        Some((t0, w)) if t0 == ts => w,
        _ => {
            let d = crate::model::disturbance::Disturbance::at_lanes(dist, ts);
            *cached = Some((ts, d));
            d
        }
    }
}

/// A record of every lane (a lane that failed is recorded too, and its metrics are dropped):
/// the state at `t`, the estimate, the wrenches, and the desired motion at each lane's state:
/// at a control instant the one the scheme derived there (the single-run loop's `Target`), else
/// derived here (`Sample::new`'s `Tracking::new`).
#[inline(always)]
fn record<L: LaneType>(online: &mut MetricsAcc<L>, reference: &dyn Reference, m1: &V3<L>, rec: Rec<'_, L>) {
    let own;
    let Target { rs, des, .. } = match rec.target {
        Some(target) => target,
        None => {
            own = Target::<L>::new(reference, rec.t, m1, &rec.x.q, &rec.x.w);
            &own
        }
    };
    // `Sample::with_tracking`'s errors (a NaN `r^` has no estimate: its errors are NaN)
    let x = rec.x;
    let errors = [x.r - splat3(&rs.r_d), x.v - des.v_d, des.e_q.eps, x.w - des.omega_d, x.r - rec.z1, x.v - rec.v_hat];
    online.push_point(&Point { t: rec.t, errors, e_eta: des.e_q.eta, cmd: rec.cmd, app: rec.app });
}
