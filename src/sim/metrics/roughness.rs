//! How rough the applied control is: the actuator-side metrics that show chattering before it
//! shows as tracking error (one definition, used by every summary, table and report).
//!
//! For the applied force `tau1` (N) and moment `tau2` (N m), body frame, read at the instants
//! where the command can change — every plant step under continuous control, every control
//! sample under sampled control (between samples it is held) — `tau_0 .. tau_N` at
//! `t_0 .. t_N`, with `d_k = tau_k - tau_(k-1)`:
//! ```text
//!   TV per second          sum_k ||d_k||_1 / (t_N - t_0)                        (N/s, N m/s)
//!   TV per second, tail    the same over the samples of the last 20 s
//!   sign-change share      #{k : tau_k,i tau_(k-1),i < 0 for some axis i} / N   (0..1)
//!   largest step           max_k ||d_k||_inf                                    (N, N m)
//! ```
//! A smooth command changes sign a few times per reference period (a share of order 1e-4 at
//! 1 kHz); a command that chatters reverses at most samples (a share near 1). TV is the sum over
//! the three axes of each axis's total variation. The final instant's command (the one the
//! controller would give at the end) counts as a sample.

use serde::Serialize;

use nalgebra::Vector3;

use crate::base::real::{Real, amax};
use crate::base::wrench::Wrench;

/// The roughness of one 3-vector signal.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct SignalRoughness {
    /// Total variation per second over the run.
    pub tv_per_s: f64,
    /// Total variation per second over the tail (last 20 s).
    pub tv_per_s_tail: f64,
    /// Share of samples at which some axis reverses sign against the previous sample.
    pub sign_change_share: f64,
    /// The same over the tail.
    pub sign_change_share_tail: f64,
    /// Largest change between consecutive samples, any axis.
    pub max_step: f64,
    /// The same over the tail.
    pub max_step_tail: f64,
}

/// The roughness of the applied force and moment.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Roughness {
    /// `tau1` (N).
    pub force: SignalRoughness,
    /// `tau2` (N m).
    pub moment: SignalRoughness,
}

/// The sums of one 3-vector signal (one run, or one per lane: [`Real`]); `flips` counts in the
/// number type (exact to 2^53).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Sums<T: Real = f64> {
    pub(crate) tv: T,
    pub(crate) flips: T,
    pub(crate) steps: usize,
    pub(crate) max_step: T,
}

impl<T: Real> Sums<T> {
    fn zero() -> Self {
        Sums { tv: T::zero(), flips: T::zero(), steps: 0, max_step: T::zero() }
    }

    /// From `a` to `b`: `|b - a|_1` (nalgebra's sum, `0 + |d_x| + |d_y| + |d_z|`), the largest
    /// component step, and a sign flip where some axis has `a_i b_i < 0`; per lane.
    #[inline(always)]
    fn add(&mut self, a: &Vector3<T>, b: &Vector3<T>) {
        let d = b - a;
        self.tv += T::zero() + d.x.abs() + d.y.abs() + d.z.abs();
        self.max_step = self.max_step.max(amax(&d));
        let (x, y, z) = (a.x * b.x, a.y * b.y, a.z * b.z);
        self.flips += T::from_lanes(|l| if x.lane(l) < 0.0 || y.lane(l) < 0.0 || z.lane(l) < 0.0 { 1.0 } else { 0.0 });
        self.steps += 1;
    }

    /// Lane `i`.
    fn lane(&self, i: usize) -> Sums {
        Sums { tv: self.tv.lane(i), flips: self.flips.lane(i), steps: self.steps, max_step: self.max_step.lane(i) }
    }
}

fn share(n: usize, of: usize) -> f64 {
    if of == 0 { 0.0 } else { n as f64 / of as f64 }
}

fn per_s(x: f64, span: f64) -> f64 {
    if span > 0.0 { x / span } else { 0.0 }
}

impl Roughness {
    /// From the applied wrench at the control instants `(t_k, tau_k)`, in time order.
    pub fn of(samples: impl IntoIterator<Item = (f64, Wrench)>) -> Self {
        let v: Vec<(f64, Wrench)> = samples.into_iter().collect();
        let Some(last) = v.last() else { return Roughness::default() };
        let mut acc = RoughnessAcc::new(last.0);
        for (t, w) in v {
            acc.push(t, w);
        }
        acc.finish()
    }
    /// Whether the command chatters: its sign reverses at more than 1 % of the tail's samples
    /// on some axis (a smooth command: about 1e-4).
    pub fn chatters(&self) -> bool {
        self.force.sign_change_share_tail > 0.01 || self.moment.sign_change_share_tail > 0.01
    }
}

/// [`Roughness::of`] one control instant at a time, for a signal that ends at a known time
/// (the tail is its last 20 s); one run, or one per lane (the instants are shared).
#[derive(Clone, Copy, Debug)]
pub(crate) struct RoughnessAcc<T: Real = f64> {
    tail_from: f64,
    pub(crate) first: Option<f64>,
    pub(crate) prev: Option<(f64, Wrench<T>)>,
    /// The time of the first sample in the tail.
    pub(crate) tail_t: Option<f64>,
    /// Force, moment, force over the tail, moment over the tail.
    pub(crate) sums: [Sums<T>; 4],
}

impl<T: Real> RoughnessAcc<T> {
    /// For a signal whose last sample is at `end` (s).
    pub fn new(end: f64) -> Self {
        RoughnessAcc {
            tail_from: crate::sim::metrics::tail::tail_from(end),
            first: None,
            prev: None,
            tail_t: None,
            sums: [Sums::zero(); 4],
        }
    }

    /// The next control instant.
    #[inline(always)]
    pub fn push(&mut self, t: f64, w: Wrench<T>) {
        if self.first.is_none() {
            self.first = Some(t);
        }
        if self.tail_t.is_none() && t >= self.tail_from {
            self.tail_t = Some(t);
        }
        if let Some((tp, a)) = self.prev {
            let [f, m, ft, mt] = &mut self.sums;
            f.add(&a.force, &w.force);
            m.add(&a.moment, &w.moment);
            if tp >= self.tail_from {
                ft.add(&a.force, &w.force);
                mt.add(&a.moment, &w.moment);
            }
        }
        self.prev = Some((t, w));
    }

    /// Lane `i`'s accumulator.
    pub(crate) fn lane(&self, i: usize) -> RoughnessAcc {
        RoughnessAcc {
            tail_from: self.tail_from,
            first: self.first,
            prev: self.prev.map(|(t, w)| (t, w.lane(i))),
            tail_t: self.tail_t,
            sums: self.sums.each_ref().map(|s| s.lane(i)),
        }
    }
}

impl RoughnessAcc {
    /// The roughness of the instants pushed.
    pub fn finish(&self) -> Roughness {
        let (Some(t0), Some((t_end, _))) = (self.first, self.prev) else { return Roughness::default() };
        let t_tail = self.tail_t.unwrap_or(t_end);
        let [f, m, ft, mt] = self.sums;
        let signal = |all: Sums, tail: Sums| SignalRoughness {
            tv_per_s: per_s(all.tv, t_end - t0),
            tv_per_s_tail: per_s(tail.tv, t_end - t_tail),
            sign_change_share: share(all.flips as usize, all.steps),
            sign_change_share_tail: share(tail.flips as usize, tail.steps),
            max_step: all.max_step,
            max_step_tail: tail.max_step,
        };
        Roughness { force: signal(f, ft), moment: signal(m, mt) }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn w(f: f64) -> Wrench {
        Wrench::new(Vector3::new(f, 0.0, 0.0), Vector3::zeros())
    }

    #[test]
    fn definitions_on_a_square_wave() {
        // +-1 N alternating at every sample over 30 s at 1 Hz sampling: TV = 2 N per step
        let s: Vec<(f64, Wrench)> = (0..=30).map(|k| (k as f64, w(if k % 2 == 0 { 1.0 } else { -1.0 }))).collect();
        let r = Roughness::of(s);
        assert_eq!(r.force.tv_per_s, 2.0);
        assert_eq!(r.force.tv_per_s_tail, 2.0);
        assert_eq!(r.force.sign_change_share, 1.0);
        assert_eq!(r.force.max_step, 2.0);
        assert_eq!(r.moment, SignalRoughness::default());
        assert!(r.chatters());
    }

    #[test]
    fn a_ramp_is_smooth() {
        let s: Vec<(f64, Wrench)> = (0..=1000).map(|k| (k as f64 * 0.1, w(k as f64 * 0.1 - 10.0))).collect();
        let r = Roughness::of(s);
        assert!((r.force.tv_per_s - 1.0).abs() < 1e-12);
        assert!((r.force.tv_per_s_tail - 1.0).abs() < 1e-12);
        assert_eq!(r.force.sign_change_share, 0.0);
        assert!((r.force.max_step - 0.1).abs() < 1e-12);
        assert!(!r.chatters());
    }

    #[test]
    fn empty_and_single() {
        assert_eq!(Roughness::of(vec![]), Roughness::default());
        assert_eq!(Roughness::of(vec![(0.0, w(3.0))]), Roughness::default());
    }
}
