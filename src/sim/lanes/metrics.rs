//! The online metrics of four runs in lanes: `crate::sim::metrics::MetricsAcc`'s sums, maxima,
//! counts and settle clocks with one lane per run, pushed once per record for all four.
//!
//! Per record at `t` (shared by the lanes), from each lane's plant state, estimate `(r^, v^)`,
//! desired motion (`e_q`, `v_d`, `omega_d`, as the scheme derived it at that state) and wrenches
//! (`tau_cmd`, `tau_app`, N and N m, body):
//!
//! ```text
//!   e_r = r - r_d (I),  e_v = v - v_d,  e_omega = omega - omega_d (B),  r~ = r - r^,  v~ = v - v^
//!   norms ||e_r||, ||e_v||, ||e_eps||, ||e_omega||, ||r~||, ||v~||   (nalgebra's sqrt(0 + dot))
//!   settle clock per threshold: since = t at the first sample below it, cleared by one not below
//!   tail (t >= end - 20 s): sums and maxima of the norms;  peaks max_t ||tau||_inf;
//!   saturated share: the count of samples whose tau_cmd exceeds the limit (per axis or in norm);
//!   roughness at the control instants (src/roughness.rs): TV sums, sign flips, largest step
//! ```
//!
//! Each is the same IEEE operation in the same order as the single run's accumulator, so lane
//! `i` holds what `crate::sim::metrics::MetricsAcc` would hold for run `i`; `Metrics4::finish`
//! hands each lane's values to that accumulator and finishes them there (one definition of
//! the settle times, means and shares). `tests/sim/lanes.rs` checks the metrics to the bit.
//!
//! Why: pushed lane by lane, each record had to be taken out of the lanes into a
//! [`crate::sim::log::Record`] and a [`crate::sim::log::Sample`] for the scalar accumulator: 800
//! instructions per run and step, a third of a lane-run's cost (callgrind,
//! `examples/sweep_run.rs`).

use super::F4;
use super::{Q4, V3, W4, X4};
use crate::base::real::norm_squared;
use crate::gnc::control::{Saturation, SaturationMode};
use crate::sim::metrics::{Metrics, MetricsAcc};

/// `max(a, b)` of each lane (`f64::max`: a NaN lane takes the other value), as nalgebra's
/// `simd_max`.
#[inline(always)]
fn max(a: F4, b: F4) -> F4 {
    F4::from_fn(|i| a.0[i].max(b.0[i]))
}

/// `||v||_inf` as nalgebra's `amax`: `max(max(|x|, |y|), |z|)`.
#[inline(always)]
fn amax(v: &V3) -> F4 {
    max(max(v.x.abs(), v.y.abs()), v.z.abs())
}

/// `||v||` as nalgebra's `norm`.
#[inline(always)]
fn norm(v: &V3) -> F4 {
    norm_squared(v).sqrt()
}

/// 1 where `yes`, else 0, per lane.
#[inline(always)]
fn count(yes: [bool; 4]) -> F4 {
    F4::from_fn(|i| if yes[i] { 1.0 } else { 0.0 })
}

/// Whether `x` exceeds the limit `l` in each lane ([`Saturation::is_active`]).
#[inline(always)]
fn exceeds(x: &V3, l: Option<f64>, mode: SaturationMode) -> [bool; 4] {
    match (l, mode) {
        (None, _) => [false; 4],
        (Some(l), SaturationMode::PerAxis) => amax(x).0.map(|a| a > l),
        (Some(l), SaturationMode::Norm) => norm(x).0.map(|a| a > l),
    }
}

/// The roughness sums of one 3-vector signal in each lane (`roughness::Sums`).
#[derive(Clone, Copy)]
struct Sums4 {
    tv: F4,
    flips: F4,
    max_step: F4,
}

impl Sums4 {
    const ZERO: Sums4 = Sums4 { tv: F4([0.0; 4]), flips: F4([0.0; 4]), max_step: F4([0.0; 4]) };

    /// `Sums::add` from `a` to `b`.
    #[inline(always)]
    fn add(&mut self, a: &V3, b: &V3) {
        let d = b - a;
        // nalgebra's sum: 0 + |d_x| + |d_y| + |d_z|, left to right
        self.tv += F4::splat(0.0) + d.x.abs() + d.y.abs() + d.z.abs();
        self.max_step = max(self.max_step, amax(&d));
        let (x, y, z) = (a.x * b.x, a.y * b.y, a.z * b.z);
        self.flips += count(std::array::from_fn(|i| x.0[i] < 0.0 || y.0[i] < 0.0 || z.0[i] < 0.0));
    }

    /// Lane `i` as the scalar sums, over `steps` steps.
    fn lane(&self, i: usize, steps: usize) -> crate::sim::metrics::roughness::Sums {
        crate::sim::metrics::roughness::Sums { tv: self.tv.0[i], flips: self.flips.0[i] as usize, steps, max_step: self.max_step.0[i] }
    }
}

/// One record of the four lanes, with the desired motion at each lane's state.
pub(crate) struct Sample4<'a> {
    /// Time (s).
    pub t: f64,
    /// Plant state.
    pub x: &'a X4,
    /// `r_d(t)` (m), I, the same in every lane.
    pub r_d: &'a nalgebra::Vector3<f64>,
    /// `e_q`.
    pub e_q: &'a Q4,
    /// `v_d` (m/s), B.
    pub v_d: &'a V3,
    /// `omega_d` (rad/s), B.
    pub omega_d: &'a V3,
    /// `r^` (m), I.
    pub r_hat: &'a V3,
    /// `v^` (m/s), B.
    pub v_hat: &'a V3,
    /// Commanded wrench.
    pub cmd: &'a W4,
    /// Applied wrench.
    pub app: &'a W4,
}

/// [`MetricsAcc`] of four runs, one per lane.
#[derive(Clone, Copy)]
pub(crate) struct Metrics4 {
    saturation: Saturation,
    every: usize,
    end: f64,
    tail_from: f64,
    count: usize,
    /// Whether each lane's first record had an estimate.
    has_est: Option<[bool; 4]>,
    last_t: f64,
    /// Per threshold (`e_r < 0.05`, `e_r < 0.01`, `r~ < 0.01`, `v~ < 0.01`): the settle clock's
    /// start, NaN where it is not running.
    since: [F4; 4],
    tail_sum: [F4; 6],
    tail_max: [F4; 6],
    tail_n: usize,
    sat: (F4, F4),
    peak_cmd: (F4, F4),
    peak_app: (F4, F4),
    final_e_eta: F4,
    /// Roughness: the first control instant, the first one in the tail, the latest one with
    /// its applied wrench, and the sums (force, moment, force in the tail, moment in the tail).
    rough_first: Option<f64>,
    rough_tail_t: Option<f64>,
    rough_prev: Option<(f64, W4)>,
    rough_steps: (usize, usize),
    rough: [Sums4; 4],
    /// The latest record's applied wrench if it was not a control instant.
    pending_rough: Option<(f64, W4)>,
}

/// The settle thresholds, in the order of [`Metrics4::since`], and the norm each reads.
const SETTLE: [(f64, usize); 4] = [(0.05, 0), (0.01, 0), (0.01, 4), (0.01, 5)];

impl Metrics4 {
    /// For runs that end at `end` (s) under `saturation` with `control_every` plant steps per
    /// control sample ([`MetricsAcc::new`]).
    pub fn new(saturation: &Saturation, control_every: usize, end: f64) -> Self {
        let zero = F4::splat(0.0);
        Metrics4 {
            saturation: *saturation,
            every: control_every.max(1),
            end,
            tail_from: crate::sim::metrics::tail_from(end),
            count: 0,
            has_est: None,
            last_t: f64::NAN,
            since: [F4::splat(f64::NAN); 4],
            tail_sum: [zero; 6],
            tail_max: [F4::splat(f64::NEG_INFINITY); 6],
            tail_n: 0,
            sat: (zero, zero),
            peak_cmd: (zero, zero),
            peak_app: (zero, zero),
            final_e_eta: F4::splat(f64::NAN),
            rough_first: None,
            rough_tail_t: None,
            rough_prev: None,
            rough_steps: (0, 0),
            rough: [Sums4::ZERO; 4],
            pending_rough: None,
        }
    }

    /// The next record of every lane, in time order ([`MetricsAcc::push`]).
    #[inline(always)]
    pub fn push(&mut self, s: &Sample4<'_>) {
        let k = self.count;
        self.count += 1;
        let x = s.x;
        let r_d = V3::new(F4::splat(s.r_d.x), F4::splat(s.r_d.y), F4::splat(s.r_d.z));
        // a lane whose r^ is NaN has no estimate (`Sample::with_tracking`): its observer norms
        // are NaN
        let est = F4::from_fn(|i| if s.r_hat.x.0[i].is_nan() { f64::NAN } else { 0.0 });
        if self.has_est.is_none() {
            self.has_est = Some(est.0.map(|e| e == 0.0));
        }
        let n = [
            norm(&(x.r - r_d)),
            norm(&(x.v - s.v_d)),
            norm(&s.e_q.eps),
            norm(&(x.w - s.omega_d)),
            norm(&(x.r - s.r_hat)) + est,
            norm(&(x.v - s.v_hat)) + est,
        ];
        self.last_t = s.t;
        let t = F4::splat(s.t);
        for (since, (threshold, j)) in self.since.iter_mut().zip(SETTLE) {
            let v = n[j];
            *since = F4::from_fn(|i| {
                if !(v.0[i] < threshold) {
                    f64::NAN
                } else if since.0[i].is_nan() {
                    t.0[i]
                } else {
                    since.0[i]
                }
            });
        }
        if s.t >= self.tail_from {
            for ((sum, m), v) in self.tail_sum.iter_mut().zip(&mut self.tail_max).zip(n) {
                *sum += v;
                *m = max(*m, v);
            }
            self.tail_n += 1;
        }
        let sat = &self.saturation;
        self.sat.0 += count(exceeds(&s.cmd.force, sat.force_n, sat.mode));
        self.sat.1 += count(exceeds(&s.cmd.moment, sat.moment_nm, sat.mode));
        self.peak_cmd = (max(self.peak_cmd.0, amax(&s.cmd.force)), max(self.peak_cmd.1, amax(&s.cmd.moment)));
        self.peak_app = (max(self.peak_app.0, amax(&s.app.force)), max(self.peak_app.1, amax(&s.app.moment)));
        self.final_e_eta = s.e_q.eta;
        if k.is_multiple_of(self.every) {
            self.rough_push(s.t, *s.app);
            self.pending_rough = None;
        } else {
            self.pending_rough = Some((s.t, *s.app));
        }
    }

    /// `RoughnessAcc::push` of every lane.
    #[inline(always)]
    fn rough_push(&mut self, t: f64, w: W4) {
        if self.rough_first.is_none() {
            self.rough_first = Some(t);
        }
        if self.rough_tail_t.is_none() && t >= self.tail_from {
            self.rough_tail_t = Some(t);
        }
        if let Some((tp, a)) = self.rough_prev {
            let [f, m, ft, mt] = &mut self.rough;
            f.add(&a.force, &w.force);
            m.add(&a.moment, &w.moment);
            self.rough_steps.0 += 1;
            if tp >= self.tail_from {
                ft.add(&a.force, &w.force);
                mt.add(&a.moment, &w.moment);
                self.rough_steps.1 += 1;
            }
        }
        self.rough_prev = Some((t, w));
    }

    /// The metrics of lane `i` ([`MetricsAcc::finish`] of what it accumulated).
    pub fn finish(&self, i: usize) -> Metrics {
        let mut this = *self;
        if let Some((t, w)) = this.pending_rough.take() {
            this.rough_push(t, w);
        }
        let l = |v: &F4| v.0[i];
        let mut acc = MetricsAcc::new(&self.saturation, self.every, self.end);
        acc.count = self.count;
        acc.has_est = self.has_est.map(|h| h[i]);
        acc.last_t = self.last_t;
        for (s, since) in acc.settle.iter_mut().zip(&self.since) {
            s.since = (!since.0[i].is_nan()).then_some(since.0[i]);
        }
        acc.tail.sum = self.tail_sum.each_ref().map(l);
        acc.tail.max = self.tail_max.each_ref().map(l);
        acc.tail.n = self.tail_n;
        acc.sat = (l(&self.sat.0) as usize, l(&self.sat.1) as usize);
        acc.peak_cmd = crate::sim::metrics::Peak { force_n: l(&self.peak_cmd.0), moment_nm: l(&self.peak_cmd.1) };
        acc.peak_app = crate::sim::metrics::Peak { force_n: l(&self.peak_app.0), moment_nm: l(&self.peak_app.1) };
        acc.final_e_eta = l(&self.final_e_eta);
        let r = &mut acc.rough;
        r.first = this.rough_first;
        r.tail_t = this.rough_tail_t;
        r.prev = this.rough_prev.map(|(t, w)| (t, w.lane(i)));
        let (all, tail) = this.rough_steps;
        let [f, m, ft, mt] = this.rough;
        r.sums = [f.lane(i, all), m.lane(i, all), ft.lane(i, tail), mt.lane(i, tail)];
        acc.finish()
    }
}
