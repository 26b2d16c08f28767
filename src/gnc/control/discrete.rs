//! The finite-time laws in a digital controller: how the feedback of (35)/(46) and (39)/(47) is
//! computed when the control is sampled every `h` seconds and held (zero-order hold).
//!
//! **Explicit** (the continuous law evaluated at the sample, as in the paper): with the exact
//! model the closed loop (A.15), (B.19) becomes the forward-Euler map
//! ```text
//!   e+ = e + h beta,   beta+ = beta - h k2 sig^(2p1-1)(sig^(1/p1)(beta) + k1^(1/p1) e)
//! ```
//! whose gain `d beta+/d beta = 1 - h k2 (2p1-1)/p1 |phi|^(2p1-2) |beta|^(1/p1-1)` is unbounded as
//! the error goes to zero (the fractional power): below some error it exceeds 2 in magnitude and
//! the sampled loop oscillates from sample to sample. With Table I's `k2 = 240` even the linear
//! part is too fast for 100 Hz (`h k2 = 2.4 > 2`). Saturation bounds the oscillation at the
//! limits: that is the chattering (README, "The finite-time laws in a digital controller").
//!
//! **Implicit** (backward Euler, the chattering-free discretisation of set-valued and
//! finite-time feedback: V. Acary, B. Brogliato, "Implicit Euler numerical scheme and
//! chattering-free implementation of sliding mode systems", *Systems & Control Letters*
//! 59(5):284-293, 2010; A. Polyakov, D. Efimov, B. Brogliato, "Consistent discretization of
//! finite-time and fixed-time stable systems", *SIAM J. Control Optim.* 57(1):78-103, 2019): the
//! feedback is chosen so that the nominal error follows the backward-Euler map of the same
//! closed loop,
//! ```text
//!   e+ = e + h beta+,   beta+ = beta - h k2 sig^(2p1-1)(sig^(1/p1)(beta+) + k1^(1/p1) e+)
//! ```
//! i.e. the commanded acceleration is `a = (beta+ - beta)/h` with `beta+` the root of one scalar,
//! strictly increasing equation per axis (`Feedback::implicit_rates`, warm-started from the previous sample). Its gain is `1/(1 + h g)` with
//! `g >= 0`: never above one, whatever `h` and however small the error, so the held command
//! cannot oscillate; it tends to the explicit law as `h -> 0` (consistent), and uses the same
//! measurement, estimate and model terms. The rotational law is discretised the same way on
//! `e_w` and `s e_eps`, with the kinematics `e_eps+ = e_eps + h (e_eta/2) e_w+` (the first-order
//! part of (28): the cross term `S(e_eps) e_w / 2` is second order in the error; `s e_eta/2` is
//! taken as 0 where negative, which keeps the equation monotone).

use serde::{Deserialize, Serialize};

use nalgebra::Vector3;

use crate::base::choice::Choice;
use crate::base::math::{Sig, sig_lanes};
#[cfg(test)]
use crate::base::math::sig;
use crate::base::power::pow_lanes;
use crate::base::simd::{F4, F8, Lanes, arch};

/// How a sampled controller computes its finite-time feedback.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Discretization {
    /// Backward Euler of the closed loop (chattering-free); the default.
    #[default]
    Implicit,
    /// The continuous law evaluated at the sample (what the paper's formulas give).
    Explicit,
}

impl Choice for Discretization {
    const CHOICES: &'static [(Self, &'static str, &'static str)] = &[
        (Discretization::Implicit, Discretization::Implicit.name(), "Backward Euler of the closed loop (chattering-free); the default"),
        (Discretization::Explicit, Discretization::Explicit.name(), "The continuous law evaluated at the sample (what the paper's formulas give)"),
    ];
}

impl Discretization {
    /// Name in files and on the command line.
    pub const fn name(self) -> &'static str {
        match self {
            Discretization::Implicit => "implicit",
            Discretization::Explicit => "explicit",
        }
    }
}

/// One axis of a finite-time feedback `x_dot = -k sig^q(sig^(1/p)(x) + c y)`, `q = 2p - 1`,
/// `0 < q <= 1`, `k, c > 0`: (A.15) with `x = beta2_i`, `y = e_z1,i`, `k = k2`, `c = k1^(1/p1)`;
/// (B.19) with `x = e_w,i`, `y = s e_eps,i`, `k = k4`, `c = k3^(1/p2)`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Feedback {
    /// `k`.
    pub k: f64,
    /// `q = 2p - 1`.
    pub q: f64,
    /// `1/p`.
    pub inv_p: f64,
    /// `c`.
    pub c: f64,
    /// The factors of the Newton step's error bound ([`Feedback::implicit_rates`]):
    /// `|1/p - 1| f(1/p)`, `|1/q - 1| f(1/q)`, `g(1/p)`, `g(1/q)`.
    bound: [f64; 4],
}

impl Feedback {
    /// `x_dot = -k sig^q(sig^(1/p)(x) + c y)` with `q` and `1/p` given.
    pub fn new(k: f64, q: f64, inv_p: f64, c: f64) -> Self {
        // over [r/2, 3r/2]: f bounds |.|^(r-2) from above, g |.|^(r-1) from below (relative to r)
        let f = |r: f64| (2f64.powf(2.0 - r)).max(1.5f64.powf(r - 2.0));
        let g = |r: f64| (2f64.powf(1.0 - r)).min(1.5f64.powf(r - 1.0));
        let inv_q = 1.0 / q;
        let bound = [(inv_p - 1.0).abs() * f(inv_p), (inv_q - 1.0).abs() * f(inv_q), g(inv_p), g(inv_q)];
        Feedback { k, q, inv_p, c, bound }
    }

    /// The explicit feedback `-k sig^q(sig^(1/p)(x) + c y)` (the tests' reference for the
    /// implicit step's limit).
    #[cfg(test)]
    fn explicit_rate(&self, x: f64, y: f64) -> f64 {
        -self.k * sig(sig(x, self.inv_p) + self.c * y, self.q)
    }

    /// The rates `(x+ - x)/h` of the backward-Euler steps over `h > 0` of up to four axes at
    /// once, one per lane of `x` and `y`, with `y_dot = m x` (`m >= 0`), i.e. with `x+` the root of
    /// ```text
    ///   F(x+) = x+ - x + h k sig^q(sig^(1/p)(x+) + c (y + h m x+)) = 0.
    /// ```
    /// `F` is continuous and strictly increasing, so the root is unique; it lies between `x`
    /// and the zero of the argument of `sig^q`, and is found by Newton's method safeguarded by
    /// bisection on that bracket, to `1e-13 max(|x|, |x - x+|)`: stopped at a Newton step below
    /// that, or at a step whose error is bounded below a tenth of it by Taylor's theorem (the
    /// bound below, from the powers the step already computed: no further evaluation); at most
    /// 100 iterations.
    ///
    /// The lanes iterate together: the powers of every lane in one [`pow_lanes`] of four (the
    /// dear part: two per iteration), the bracket, the start and the stopping test lane by lane,
    /// a lane that has stopped left as it is while the others go on. Each lane does the
    /// operations one axis alone would, in the same order, whatever the other lanes hold: the
    /// same bits as solving the axes one at a time, so the lanes may be the three axes of one run
    /// or one axis of four runs (each with its own `m`).
    ///
    /// Newton starts from `start` where it is given and finite in that lane (each lane's roots of
    /// the earlier samples, extrapolated: [`WarmStart`]), else from the explicit step where it is
    /// inside the bracket. A warm start needs the a-priori bracket (one more power, for all lanes at once)
    /// only where a step leaves the bracket of the signs seen or after four iterations; a lane
    /// takes it only where it needs it. The root is the same to the tolerance from any
    /// start (tested); its last bits depend on where Newton started.
    pub(crate) fn implicit_rates<L: Lanes>(&self, x: L, y: L, m: L, h: f64, start: Option<L>) -> (L, L) {
        arch().dispatch(Implicit { fb: *self, x, y, m, h, start })
    }

    /// [`Feedback::implicit_rates`] of the three axes of a vector (the fourth lane repeats the
    /// third, as in [`crate::base::math::sig_v`]), started from the earlier samples' roots in
    /// `warm` (extrapolated; none at the first sample), which then holds this sample's too.
    pub(crate) fn implicit_rate_v(&self, x: &Vector3<f64>, y: &Vector3<f64>, m: f64, h: f64, warm: &mut WarmStart) -> Vector3<f64> {
        let (r, w) = self.implicit_rates(F4([x.x, x.y, x.z, x.z]), F4([y.x, y.y, y.z, y.z]), F4::splat(m), h, warm.start());
        warm.push(w);
        Vector3::new(r.0[0], r.0[1], r.0[2])
    }

    /// [`Feedback::implicit_rates`] of one axis, from the explicit step.
    #[cfg(test)]
    fn implicit_rate(&self, x: f64, y: f64, m: f64, h: f64) -> f64 {
        self.implicit_rates(F4::splat(x), F4::splat(y), F4::splat(m), h, None).0.0[0]
    }
}

/// The backward-Euler solves of a law's three axes, for one run (`f64`: the three axes in the
/// lanes of one solve) or for one run per lane (`F4`, `F8`: one solve per axis, four or eight
/// runs in its lanes), each lane with its own warm start; the same bits either way (each lane of a solve is
/// what it would be alone).
pub trait Solve3: Sig {
    /// The earlier samples' roots of the three axes ([`WarmStart`]).
    type Warm: Copy + Default + std::fmt::Debug + PartialEq + Send + Sync;
    /// The three axes' rates (`Feedback::implicit_rate_v` for this number type), with `m` per run.
    fn implicit_rate_v(fb: &Feedback, x: &Vector3<Self>, y: &Vector3<Self>, m: Self, h: f64, warm: &mut Self::Warm) -> Vector3<Self>;
}

impl Solve3 for f64 {
    type Warm = WarmStart;
    #[inline]
    fn implicit_rate_v(fb: &Feedback, x: &Vector3<f64>, y: &Vector3<f64>, m: f64, h: f64, warm: &mut WarmStart) -> Vector3<f64> {
        fb.implicit_rate_v(x, y, m, h, warm)
    }
}

/// One solve per axis, the runs in its lanes (the same for every lane type).
macro_rules! solve_in_lanes {
    ($l:ty) => {
        impl Solve3 for $l {
            type Warm = [WarmStart<$l>; 3];
            #[inline]
            fn implicit_rate_v(fb: &Feedback, x: &Vector3<$l>, y: &Vector3<$l>, m: $l, h: f64, warm: &mut [WarmStart<$l>; 3]) -> Vector3<$l> {
                Vector3::from_fn(|i, _| {
                    let (rate, root) = fb.implicit_rates(x[i], y[i], m, h, warm[i].start());
                    warm[i].push(root);
                    rate
                })
            }
        }
    };
}

solve_in_lanes!(F4);
solve_in_lanes!(F8);

/// Where a sampled finite-time law's next backward-Euler solves start: the roots `w = x - x+` of
/// its three axes at the last three samples, extrapolated to this one by the parabola through
/// them (`3 (w_1 - w_2) + w_3`; the line `2 w_1 - w_2` after two samples, the last root after
/// one, none before). The error moves smoothly between samples, so Newton starts next to the
/// root, and one step, with the error bound of `Feedback::implicit_rates`, is usually the
/// root. Lane-iterations a solve, measured (the paper's scenario at 1000 N, 100 s):
///
/// | run | from the last root | the line | the parabola |
/// |---|---|---|---|
/// | `ft-output`, 1 kHz | 1.91 | 1.08 | **1.01** |
/// | `ft-state`, 1 kHz | 1.94 | 1.05 | **1.01** |
/// | `ft-output`, 100 Hz | 2.04 | 1.44 | **1.09** |
/// | `ft-output`, 20 Hz | 2.26 | 1.78 | **1.44** |
/// | `paper-disturbed`, 1 kHz | 2.60 | 1.95 | **1.22** |
/// | `paper-realistic` (noisy sensors), 100 Hz | 3.53 | 3.54 | **3.66** |
///
/// (from the last root with the error bound; the earlier heuristic stopping test took 2.0 on the
/// first row, the explicit step as start 7.0). With noisy sensors the error is not smooth, and
/// no extrapolation helps. Where it starts changes only the root's last bits (tested). A law
/// keeps one per solve, and starts again without one at
/// [`crate::gnc::control::Controller::init`].
///
/// `L` is the lanes of one solve: the three axes of one run ([`F4`]), or one axis of four or
/// eight runs.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WarmStart<L = F4> {
    /// The roots of the last three samples, the latest first.
    roots: [Option<L>; 3],
}

impl<L> Default for WarmStart<L> {
    fn default() -> Self {
        WarmStart { roots: [None, None, None] }
    }
}

impl<L: Lanes> WarmStart<L> {
    /// The start of this sample's solve (in a lane where it is not finite, the solve starts
    /// cold).
    #[inline]
    fn start(&self) -> Option<L> {
        match self.roots {
            [Some(w1), Some(w2), Some(w3)] => Some(L::splat(3.0) * (w1 - w2) + w3),
            [Some(w1), Some(w2), None] => Some(w1 + w1 - w2),
            [w1, ..] => w1,
        }
    }

    /// This sample's roots.
    #[inline]
    fn push(&mut self, w: L) {
        self.roots = [Some(w), self.roots[0], self.roots[1]];
    }
}

/// One call of [`Feedback::implicit_rates`], as pulp's unit of dispatch: compiled for the CPU's
/// SIMD level, with the powers inline.
struct Implicit<L> {
    fb: Feedback,
    x: L,
    y: L,
    m: L,
    h: f64,
    start: Option<L>,
}

impl<L: Lanes> pulp::WithSimd for Implicit<L> {
    /// The rates and the roots `w`.
    type Output = (L, L);

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) -> (L, L) {
        let Implicit { fb: Feedback { k, q, inv_p, c, bound: [mp, mq, gp, gq] }, x, y, m, h, start } = self;
        let sp = L::splat;
        let lanes = 0..L::LANES;
        // Solved for w = x - x+ = h k sig^q(arg(x+)) rather than x+: with arg(b) =
        // sig^(1/p)(b) + c (y + h m b), the root is the zero of
        //   G(w) = arg(x - w) - sig^(1/q)(w / (h k)),
        // strictly decreasing with a finite, continuous slope (1/p, 1/q > 1), where F itself is
        // infinitely steep at its root whenever arg(x+) = 0 (the steady state), which would make
        // Newton on F converge only linearly.
        let hk = h * k;
        let inv_q = 1.0 / q;
        // The error bound of a Newton step s from w (G(w) + G'(w) s = 0): by Taylor's theorem
        // G(w + s) = G''(xi) s^2 / 2 for some xi between, and the root is within |G(w + s)| / mu
        // of w + s, mu a lower bound of |G'| around it. On I = [w - 2|s|, w + 2|s|], kept at least
        // half its distance from the two points where G'' is singular (|s| <= min(|x - w|, |w|)/4:
        // d = x - w and w keep at least half their size), with G'' = (1/p - 1) |d|^(1/p - 2) sgn(d)
        // - (1/q - 1) |b|^(1/q - 2) sgn(w) / (h k)^2 (b = w / (h k)):
        //   |G''| <= M = |1/p - 1| f_p da / a + |1/q - 1| f_q db / (b h k),   f_r = max(2^(2-r), 1.5^(r-2)),
        //   |G'| >= mu = c h m + g_p da + g_q db,                                g_r = min(2^(1-r), 1.5^(r-1)),
        // (da, db the terms of G'(w) below; the factors from `Feedback::new`), so the step's
        // error is at most M s^2 / (2 mu) while that is below |s| (the root is then inside I).
        let mq = mq / hk;
        // G(w) and G'(w) = -(|x - w|^(1/p - 1)/p + c h m) - |w/(h k)|^(1/q - 1) / (q h k), from
        // one power per term (|a|^(r-1) = |a|^r / |a|; a power of 0 is taken as 0), and the
        // Newton step from w (NaN where G' is not negative): every lane's divisions and powers
        // computed, then the lanes' values chosen without a branch
        let positive = |v: L, t: L| v.select(|a| a > 0.0, t, sp(0.0));
        let newton_step = |w: L| {
            let d = x - w;
            let (a, b) = (d.abs(), (w / sp(hk)).abs());
            let pa = positive(a, pow_lanes(a, inv_p));
            let pb = positive(b, pow_lanes(b, inv_q));
            let g = d.signum() * pa + sp(c) * (y + sp(h) * m * d) - w.signum() * pb;
            let da = positive(a, sp(inv_p) * pa / a);
            let db = positive(b, sp(inv_q) * pb / b / sp(hk));
            let slope = -(da + sp(c * h) * m) - db;
            let step = w - g / slope;
            // the step's error per s^2 (M / (2 mu)), and how far the step may go for it to hold
            let per_s2 = sp(0.5) * (sp(mp) * da / a + sp(mq) * db / b) / (sp(c * h) * m + sp(gp) * da + sp(gq) * db);
            let reach = sp(0.25) * L::from_lanes(|i| a[i].min(w[i].abs()));
            (g, slope.select(|s| s < 0.0, step, sp(f64::NAN)), per_s2, reach)
        };
        // The root x+ lies between x and the zero b0 of arg, and |b0| <= (c |y|)^p (the term
        // c h m b only brings b0 nearer 0): x+ in [min(x, -B), max(x, B)], B = (c |y|)^p, so
        // w in [x - max(x, B), x - min(x, -B)], with G >= 0 at the left end and <= 0 at the right.
        // Narrowed by the sign of every G evaluated (G is decreasing). A cold start needs it to
        // check the explicit step; a warm one only where a Newton step leaves the bracket of the
        // signs seen so far while one of its ends is still open, or after four iterations (one
        // power for all lanes, once). Where the two brackets' intersection is empty (rounding
        // of G's sign at the a-priori ends), the bisection's test below ends the solve.
        let (mut lo, mut hi) = (sp(f64::NEG_INFINITY), sp(f64::INFINITY));
        let mut apriori: Option<(L, L)> = None;
        let mut bounded: u32 = 0;
        let mut bound = |i: usize, lo: &mut L, hi: &mut L| {
            let (alo, ahi) = *apriori.get_or_insert_with(|| {
                let big_b = pow_lanes(sp(c) * y.abs(), 1.0 / inv_p);
                (L::from_lanes(|i| x[i] - x[i].max(big_b[i])), L::from_lanes(|i| x[i] - x[i].min(-big_b[i])))
            });
            if bounded >> i & 1 == 0 {
                bounded |= 1 << i;
                lo[i] = lo[i].max(alo[i]);
                hi[i] = hi[i].min(ahi[i]);
            }
        };
        // start from the warm start where it is finite, or from the explicit step
        // (the root when h is small) where it is inside the bracket
        // the lanes with a finite start, a bit each
        let warm = start.map_or(0, |w0| crate::base::real::mask(w0, f64::is_finite));
        let mut w = start.unwrap_or(sp(0.0));
        if warm != (1 << L::LANES) - 1 {
            let e = sp(hk) * sig_lanes(sig_lanes(x, inv_p) + sp(c) * y, q);
            for i in lanes.clone().filter(|&i| warm >> i & 1 == 0) {
                bound(i, &mut lo, &mut hi);
                w[i] = if e[i] > lo[i] && e[i] < hi[i] { e[i] } else { 0.5 * (lo[i] + hi[i]) };
            }
        }
        // which lanes have stopped, a bit each (the bits past L's lanes set from the start)
        let mut done: u32 = !((1u32 << L::LANES) - 1);
        for it in 0..100 {
            // a warm start far from the root (after a jump of the reference, say) can take many
            // Newton steps on these powers: past four, the a-priori bracket, and its middle for a
            // lane outside it
            if it == 4 {
                for i in lanes.clone().filter(|&i| done >> i & 1 == 0) {
                    bound(i, &mut lo, &mut hi);
                    if !(w[i] > lo[i] && w[i] < hi[i]) {
                        w[i] = 0.5 * (lo[i] + hi[i]);
                    }
                }
            }
            let (g, newton, per_s2, reach) = newton_step(w);
            for i in lanes.clone() {
                if done >> i & 1 == 1 {
                    continue;
                }
                let (wi, gw, newton) = (w[i], g[i], newton[i]);
                if gw == 0.0 {
                    done |= 1 << i;
                    continue;
                }
                if gw > 0.0 {
                    lo[i] = wi;
                } else {
                    hi[i] = wi;
                }
                // converged: a Newton step below 1e-13 max(|w|, |x|), the accuracy x+ = x - w can
                // have (G is evaluated to rounding of its terms, which may be much larger than G
                // near the root; such a step may also land on the bracket's end w itself)
                let (step, tol) = ((newton - wi).abs(), 1e-13 * wi.abs().max(x[i].abs()));
                if step <= tol {
                    done |= 1 << i;
                    continue;
                }
                let inside = newton > lo[i] && newton < hi[i];
                if !inside && !(lo[i].is_finite() && hi[i].is_finite()) {
                    bound(i, &mut lo, &mut hi);
                }
                w[i] = if inside { newton } else { 0.5 * (lo[i] + hi[i]) };
                // the Newton step's error bounded by a tenth of the tolerance: it is the root
                if inside && step <= reach[i] && per_s2[i] * step * step <= 0.1 * tol {
                    done |= 1 << i;
                    continue;
                }
                if hi[i] - lo[i] <= 4.0 * f64::EPSILON * wi.abs().max(f64::MIN_POSITIVE) {
                    done |= 1 << i;
                }
            }
            if done == u32::MAX {
                break;
            }
        }
        (-w / sp(h), w)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::base::simd::LANES;

    const P: f64 = 15.0 / 17.0;

    fn law(k: f64, c: f64) -> Feedback {
        Feedback::new(k, 2.0 * P - 1.0, 1.0 / P, c)
    }

    /// `x+` is the root of `F`: `F` changes sign within `1e-12 max(|x+|, |x - x+|)` of it (the
    /// residual itself is no measure: `F` is infinitely steep where `sig^q`'s argument is 0).
    #[test]
    fn the_root_solves_the_backward_euler_equation() {
        let (fb, m) = (law(240.0, 10.4), 1.0);
        for &(x, y) in &[(1.0, 0.0), (-0.3, 2.0), (1e-9, -1e-7), (0.0, 1e-3), (5.0, -5.0), (1e-300, 0.0), (0.0, 0.0)] {
            for &h in &[1e-4, 1e-3, 1e-2, 0.1] {
                let b = x + h * fb.implicit_rate(x, y, m, h);
                if x == 0.0 && y == 0.0 {
                    assert_eq!(b, 0.0);
                    continue;
                }
                assert!(is_root(&fb, x, y, m, h, b), "x {x} y {y} h {h}: x+ = {b} is not the root");
            }
        }
    }

    /// The backward-Euler gain never exceeds one: from any error, `|x+| <= |x|` when `y = 0`, and
    /// `x+` has the sign of `x` (no overshoot, so no sample-to-sample oscillation).
    #[test]
    fn no_overshoot() {
        for &x in &[1.0, 1e-3, 1e-8, -2.0, -1e-12] {
            for &h in &[1e-3, 1e-2, 0.1, 1.0] {
                let b = x + h * law(240.0, 10.4).implicit_rate(x, 0.0, 1.0, h);
                assert!(b.abs() <= x.abs() && b * x >= 0.0, "x {x} h {h}: x+ {b}");
            }
        }
    }

    /// Consistent: as `h -> 0` the implicit rate tends to the explicit law `-k sig^q(...)`.
    #[test]
    fn tends_to_the_explicit_law() {
        let (x, y, k, c) = (0.2, -0.05, 240.0, 10.4);
        let explicit = law(k, c).explicit_rate(x, y);
        let err = |h: f64| (law(k, c).implicit_rate(x, y, 1.0, h) - explicit).abs();
        assert!(err(1e-6) < 1e-2 * explicit.abs());
        assert!(err(1e-7) < 0.2 * err(1e-6));
    }

    /// Solved in lanes, each axis gives the bits it gives alone (every lane the same axis), whatever
    /// the other lanes hold and however many iterations they take: from a steady state (a root
    /// at once), small and large errors, the bisection's ends, a zero and a huge error.
    #[test]
    fn each_lane_is_the_axis_alone() {
        let fb = law(240.0, 10.4);
        let xs = [0.0, 1e-9, -0.3, 5.0, 1e-300, 2.0, -1e-7, 1e6];
        let ys = [0.0, -1e-7, 2.0, -5.0, 0.0, 1e-3, 0.4, -3.0];
        for &(m, h) in &[(1.0, 1e-3), (0.4, 1e-2), (0.0, 0.1)] {
            for start in 0..xs.len() {
                let pick = |v: &[f64; 8]| F4::from_fn(|i| v[(start + 3 * i) % 8]);
                let (x, y) = (pick(&xs), pick(&ys));
                let together = fb.implicit_rates(x, y, F4::splat(m), h, None).0;
                for i in 0..LANES {
                    let alone = fb.implicit_rate(x.0[i], y.0[i], m, h);
                    assert_eq!(together.0[i].to_bits(), alone.to_bits(), "lane {i}: x {} y {} m {m} h {h}", x.0[i], y.0[i]);
                }
            }
        }
    }

    /// Warm-started or cold, each lane also gives what it gives alone from its own start and with
    /// its own `m` (one axis of a sweep's runs in the lanes of one solve), whatever the other
    /// lanes' starts: finite or not, next to the root or far, a lane needing the a-priori bracket
    /// beside ones that do not; in four lanes and in eight (`F8`, a sweep's width on AVX-512).
    fn each_lane_is_the_axis_alone_in<L: Lanes + std::fmt::Debug>(strides: [usize; 4]) {
        let fb = law(240.0, 10.4);
        let xs = [0.0, 1e-9, -0.3, 5.0, 1e-300, 2.0, -1e-7, 1e6];
        let ys = [0.0, -1e-7, 2.0, -5.0, 0.0, 1e-3, 0.4, -3.0];
        let ms = [1.0, 0.4, 0.0, 0.7, 1.0, 0.2, 0.9, 0.5];
        let starts = [f64::NAN, 0.0, 1e6, -1e-3, 2e-9, -5.0, 0.3, f64::INFINITY];
        for &h in &[1e-3, 1e-2, 0.1] {
            for k in 0..8 {
                let pick = |v: &[f64; 8], o: usize| L::from_lanes(|i| v[(k + o * i) % 8]);
                let [sx, sy, sm, ss] = strides;
                let (x, y, m, start) = (pick(&xs, sx), pick(&ys, sy), pick(&ms, sm), pick(&starts, ss));
                for warm in [None, Some(start)] {
                    let (rates, roots) = fb.implicit_rates(x, y, m, h, warm);
                    for i in 0..L::LANES {
                        let one = |v: L| F4::splat(v[i]);
                        let (rate, root) = fb.implicit_rates(one(x), one(y), one(m), h, warm.map(one));
                        assert_eq!(rates[i].to_bits(), rate.0[0].to_bits(), "lane {i}: x {} y {} m {} from {warm:?}", x[i], y[i], m[i]);
                        assert_eq!(roots[i].to_bits(), root.0[0].to_bits());
                    }
                }
            }
        }
    }

    #[test]
    fn each_lane_is_the_axis_alone_from_its_own_start() {
        each_lane_is_the_axis_alone_in::<F4>([3, 3, 5, 1]);
    }

    #[test]
    fn each_of_eight_lanes_is_the_axis_alone() {
        each_lane_is_the_axis_alone_in::<F8>([3, 5, 1, 7]);
    }

    /// `b` solves the backward-Euler equation of `(x, y, m, h)` to `1e-12 max(|b|, |x - b|)`:
    /// `F` changes sign within that of it (the solver's accuracy is relative to the step
    /// `w = x - x+`, which is what the rate is).
    fn is_root(fb: &Feedback, x: f64, y: f64, m: f64, h: f64, b: f64) -> bool {
        let f = |b: f64| b - x + h * fb.k * sig(sig(b, fb.inv_p) + fb.c * (y + h * m * b), fb.q);
        let d = 1e-12 * b.abs().max((x - b).abs()).max(1e-300);
        (x == 0.0 && y == 0.0 && b == 0.0) || (f(b - d) <= 0.0 && f(b + d) >= 0.0)
    }

    /// Started anywhere (next to the root, at 0, far on either side, beyond the a-priori
    /// bracket, at a non-finite value), the solve finds the root the cold start finds, to the
    /// tolerance.
    #[test]
    fn a_warm_start_finds_the_same_root() {
        let fb = law(240.0, 10.4);
        for &(x, y) in &[(1.0, 0.0), (-0.3, 2.0), (1e-9, -1e-7), (0.0, 1e-3), (5.0, -5.0), (1e-300, 0.0), (2e-4, 3e-5)] {
            for &(m, h) in &[(1.0, 1e-3), (0.4, 1e-2), (1.0, 0.1)] {
                let (cold, root) = fb.implicit_rates(F4::splat(x), F4::splat(y), F4::splat(m), h, None);
                let (cold, root) = (cold.0[0], root.0[0]);
                for s in [root * (1.0 + 1e-3), root * (1.0 - 1e-6), 0.0, -10.0 * x - 1.0, 1e6, -1e6, f64::NAN] {
                    let start = F4([s, root, s, -s]);
                    let (warm, _) = fb.implicit_rates(F4::splat(x), F4::splat(y), F4::splat(m), h, Some(start));
                    for i in 0..LANES {
                        let b = x + h * warm.0[i];
                        assert!(is_root(&fb, x, y, m, h, b), "x {x} y {y} m {m} h {h} from {}: x+ = {b} is not the root", start.0[i]);
                        let scale = b.abs().max((x - b).abs()).max(1e-300);
                        assert!((h * (warm.0[i] - cold)).abs() <= 2e-12 * scale, "x {x} y {y} m {m} h {h} from {}: {} against {cold}", start.0[i], warm.0[i]);
                    }
                }
            }
        }
    }

    /// The start is the last root, then the line through the last two, then the parabola through
    /// the last three: exact on a sequence of roots that is one.
    #[test]
    fn the_warm_start_extrapolates_the_roots() {
        let w = |k: f64| F4([1.0 + 2.0 * k - 0.5 * k * k, -3.0 * k, 0.25, 4.0 + k * k]);
        let mut warm = WarmStart::default();
        assert_eq!(warm.start(), None);
        warm.push(w(0.0));
        assert_eq!(warm.start(), Some(w(0.0)));
        warm.push(w(1.0));
        assert_eq!(warm.start().unwrap().0[1], w(2.0).0[1]);
        warm.push(w(2.0));
        assert_eq!(warm.start(), Some(w(3.0)));
        warm.push(w(3.0));
        assert_eq!(warm.start(), Some(w(4.0)));
    }

    /// Along a decaying, turning error (what a sampled loop feeds it), each solve started from
    /// the previous one's root gives the cold start's root to the tolerance.
    #[test]
    fn warm_starts_along_a_trajectory_give_the_cold_roots() {
        let fb = law(240.0, 10.4);
        let h = 1e-3;
        let mut warm = WarmStart::default();
        for k in 0..5000 {
            let t = k as f64 * h;
            let decay = (-t / 0.8).exp();
            let x = Vector3::new(0.5 * decay * (7.0 * t).cos(), -0.2 * decay * decay, 1e-6 * (3.0 * t).sin());
            let y = Vector3::new(0.1 * decay * (5.0 * t).sin(), 0.3 * decay, -2e-7 * (2.0 * t).cos());
            let r = fb.implicit_rate_v(&x, &y, 1.0, h, &mut warm);
            for i in 0..3 {
                let cold = fb.implicit_rate(x[i], y[i], 1.0, h);
                let b = x[i] + h * r[i];
                assert!(is_root(&fb, x[i], y[i], 1.0, h, b), "sample {k} axis {i}: x+ = {b} is not the root");
                let scale = b.abs().max((x[i] - b).abs()).max(1e-300);
                assert!((h * (r[i] - cold)).abs() <= 2e-12 * scale, "sample {k} axis {i}: {} against {cold}", r[i]);
            }
        }
    }
}
