//! Control allocation: the thrusts `u` that deliver the commanded body wrench `tau` within the
//! thrusters' limits (Fossen 2021, ch. 11; Johansen and Fossen, "Control allocation — a survey",
//! Automatica 49(5), 2013).
//!
//! **`qp`** (the default): the weighted least-squares allocation of Härkegård ("Efficient active
//! set algorithms for solving constrained least squares problems in aircraft control allocation",
//! CDC 2002), a strictly convex quadratic program
//! ```text
//!   min_u  ||u||^2 + gamma ||W (B u - tau)||^2     s.t.  -reverse_i <= u_i <= forward_i
//! ```
//! with `gamma = 1e8`: when `tau` is reachable the residual `B u - tau` is below `1e-6` of the
//! thrusts (tested) and `u` is the smallest such thrust vector; when it is not, `u` minimises the
//! weighted residual, and the **priority** decides what gives: `W = diag(w_f I, w_m I)` with
//! `attitude` (the default) `w_f = 1, w_m = 10 /m` (a moment residual costs 100 times a force
//! residual of the same size: the attitude is kept, the position gives), `position`
//! `w_f = 10, w_m = 1`, `balanced` `w_f = w_m = 1`. It is solved exactly by a primal active-set
//! method started from the clipped pseudo-inverse: each iteration solves the equality-constrained
//! problem on the free thrusts (Cholesky of `H_FF`, `H = I + gamma B^T W^2 B`), steps to the first
//! bound it meets, or, at the optimum of the working set, frees the bound thrust whose multiplier
//! has the wrong sign; it ends at the KKT point (tested against the enumeration of every active
//! set). For `n` thrusters it takes at most `4n + 10` iterations (a guard; never reached in the
//! tests).
//!
//! **`pseudo-inverse`** (the simple alternative): `u = B^+ tau` (the minimum-norm solution), then
//! scaled down uniformly, `u / s` with `s = max_i u_i / limit_i` when `s > 1`: the wrench keeps its
//! direction and shrinks as a whole.
//!
//! Units: N and N m for `tau`, N for `u`; frames: the paper's body frame B ([`super::layout`]).

// dense kernels over the first n of fixed-size arrays: indices read as the algebra does
#![allow(clippy::needless_range_loop)]

use nalgebra::DMatrix;
use serde::{Deserialize, Serialize};

use super::layout::{MAX_THRUSTERS, ThrusterLayout, Thrusts};
use crate::base::wrench::Wrench;

/// How the wrench is mapped to thrusts.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum AllocationMethod {
    /// Bounded weighted least squares, solved exactly (active set).
    #[default]
    Qp,
    /// Pseudo-inverse, then uniform scaling into the limits.
    PseudoInverse,
}

/// What gives when the wrench is not reachable (the QP's weights).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Priority {
    /// Moments first (`w_f = 1, w_m = 10 /m`).
    #[default]
    Attitude,
    /// Forces first (`w_f = 10, w_m = 1 /m`).
    Position,
    /// Equal weights.
    Balanced,
}

impl Priority {
    /// `(w_f, w_m)`.
    pub(crate) fn weights(&self) -> (f64, f64) {
        match self {
            Priority::Attitude => (1.0, 10.0),
            Priority::Position => (10.0, 1.0),
            Priority::Balanced => (1.0, 1.0),
        }
    }
}

/// The residual weight `gamma` of the QP.
pub(crate) const GAMMA: f64 = 1e8;

/// One allocation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Allocation {
    /// Thrusts (N), first `n` used.
    pub u: Thrusts,
    /// The wrench they deliver, `B u`.
    pub achieved: Wrench,
    /// Active-set iterations (0 for the pseudo-inverse, and for a QP whose optimum without
    /// bounds is inside them).
    pub iterations: u32,
}

/// A configured allocator for one layout (everything that does not depend on `tau` precomputed).
#[derive(Clone, Debug)]
pub struct Allocator {
    layout: ThrusterLayout,
    method: AllocationMethod,
    n: usize,
    lo: Thrusts,
    hi: Thrusts,
    /// `H = I + gamma B^T W^2 B` (row-major, n x n in a MAX x MAX block).
    h: [[f64; MAX_THRUSTERS]; MAX_THRUSTERS],
    /// `gamma B^T W^2` (n x 6): `c = gamma B^T W^2 tau`.
    g: [[f64; 6]; MAX_THRUSTERS],
    /// `B^+` (n x 6).
    pinv: [[f64; 6]; MAX_THRUSTERS],
    /// `K = H^-1 gamma B^T W^2` (n x 6): the QP's optimum without bounds is `K tau`.
    k: [[f64; 6]; MAX_THRUSTERS],
}

impl Allocator {
    /// The allocator of `layout` with `method` and `priority`.
    pub fn new(layout: &ThrusterLayout, method: AllocationMethod, priority: Priority) -> Self {
        let n = layout.len();
        let (wf, wm) = priority.weights();
        let w2 = [wf * wf, wf * wf, wf * wf, wm * wm, wm * wm, wm * wm];
        let cols: Vec<_> = (0..n).map(|i| layout.column(i)).collect();
        let mut h = [[0.0; MAX_THRUSTERS]; MAX_THRUSTERS];
        let mut g = [[0.0; 6]; MAX_THRUSTERS];
        for i in 0..n {
            for j in 0..n {
                h[i][j] = GAMMA * (0..6).map(|k| cols[i][k] * w2[k] * cols[j][k]).sum::<f64>() + if i == j { 1.0 } else { 0.0 };
            }
            for k in 0..6 {
                g[i][k] = GAMMA * cols[i][k] * w2[k];
            }
        }
        let b = DMatrix::from_fn(6, n, |r, c| cols[c][r]);
        let p = b.pseudo_inverse(1e-12).expect("the pseudo-inverse of a finite matrix exists");
        let mut pinv = [[0.0; 6]; MAX_THRUSTERS];
        for (i, row) in pinv.iter_mut().enumerate().take(n) {
            for (k, x) in row.iter_mut().enumerate() {
                *x = p[(i, k)];
            }
        }
        let hm = DMatrix::from_fn(n, n, |r, c| h[r][c]);
        let gm = DMatrix::from_fn(n, 6, |r, c| g[r][c]);
        let km = hm.cholesky().expect("H = I + gamma B^T W^2 B is positive definite").solve(&gm);
        let mut k = [[0.0; 6]; MAX_THRUSTERS];
        for (i, row) in k.iter_mut().enumerate().take(n) {
            for (j, x) in row.iter_mut().enumerate() {
                *x = km[(i, j)];
            }
        }
        let (lo, hi) = layout.bounds();
        Allocator { layout: layout.clone(), method, n, lo, hi, h, g, pinv, k }
    }

    /// The layout.
    pub fn layout(&self) -> &ThrusterLayout {
        &self.layout
    }

    /// The method.
    pub fn method(&self) -> AllocationMethod {
        self.method
    }

    /// The thrusts for the wrench `tau`.
    #[inline]
    pub fn allocate(&self, tau: &Wrench) -> Allocation {
        let t = tau.to_vector6();
        let mut u = [0.0; MAX_THRUSTERS];
        let iterations = match self.method {
            AllocationMethod::PseudoInverse => {
                for i in 0..self.n {
                    u[i] = (0..6).map(|k| self.pinv[i][k] * t[k]).sum();
                }
                let s = (0..self.n).map(|i| if u[i] > 0.0 { u[i] / self.hi[i] } else { u[i] / self.lo[i] }).fold(0.0, f64::max);
                if s > 1.0 {
                    u.iter_mut().take(self.n).for_each(|x| *x /= s);
                }
                0
            }
            AllocationMethod::Qp => {
                // the optimum without bounds; when it is inside them it is the optimum
                for i in 0..self.n {
                    u[i] = (0..6).map(|k| self.k[i][k] * t[k]).sum();
                }
                if (0..self.n).all(|i| u[i] >= self.lo[i] && u[i] <= self.hi[i]) {
                    0
                } else {
                    let mut c = [0.0; MAX_THRUSTERS];
                    for i in 0..self.n {
                        c[i] = (0..6).map(|k| self.g[i][k] * t[k]).sum();
                    }
                    self.active_set(&c, &mut u)
                }
            }
        };
        Allocation { u, achieved: self.layout.wrench(&u), iterations }
    }

    /// `J(u) = u^T H u - 2 c^T u` (the QP's objective up to a constant) for `tau` (the tests'
    /// check of optimality).
    #[cfg(test)]
    fn objective(&self, tau: &Wrench, u: &Thrusts) -> f64 {
        let t = tau.to_vector6();
        let mut j = 0.0;
        for i in 0..self.n {
            let ci: f64 = (0..6).map(|k| self.g[i][k] * t[k]).sum();
            let hu: f64 = (0..self.n).map(|k| self.h[i][k] * u[k]).sum();
            j += u[i] * hu - 2.0 * ci * u[i];
        }
        j
    }

    /// Primal active set from `u` clipped into the bounds (see the module documentation);
    /// returns the iterations.
    fn active_set(&self, c: &Thrusts, u: &mut Thrusts) -> u32 {
        let n = self.n;
        // 0: free, -1: at its lower bound, +1: at its upper bound
        let mut state = [0i8; MAX_THRUSTERS];
        for i in 0..n {
            if u[i] <= self.lo[i] {
                u[i] = self.lo[i];
                state[i] = -1;
            } else if u[i] >= self.hi[i] {
                u[i] = self.hi[i];
                state[i] = 1;
            }
        }
        let max_iter = 4 * n as u32 + 10;
        let mut it = 0;
        while it < max_iter {
            it += 1;
            // the optimum over the free thrusts with the bound ones fixed
            let mut target = *u;
            let (mut idx, mut nf) = ([0usize; MAX_THRUSTERS], 0);
            for i in (0..n).filter(|&i| state[i] == 0) {
                idx[nf] = i;
                nf += 1;
            }
            let free = &idx[..nf];
            if !free.is_empty() {
                let mut rhs = [0.0; MAX_THRUSTERS];
                for (a, &i) in free.iter().enumerate() {
                    rhs[a] = c[i] - (0..n).filter(|&k| state[k] != 0).map(|k| self.h[i][k] * u[k]).sum::<f64>();
                }
                let sol = solve_spd(&self.h, free, &rhs);
                for (a, &i) in free.iter().enumerate() {
                    target[i] = sol[a];
                }
            }
            // step towards it, stopping at the first bound met
            let mut alpha = 1.0;
            let mut block = None;
            for &i in free {
                let p = target[i] - u[i];
                let a = if p > 0.0 && target[i] > self.hi[i] {
                    (self.hi[i] - u[i]) / p
                } else if p < 0.0 && target[i] < self.lo[i] {
                    (self.lo[i] - u[i]) / p
                } else {
                    continue;
                };
                if a < alpha {
                    alpha = a;
                    block = Some(i);
                }
            }
            for &i in free {
                u[i] += alpha * (target[i] - u[i]);
            }
            if let Some(j) = block {
                let up = target[j] > u[j];
                u[j] = if up { self.hi[j] } else { self.lo[j] };
                state[j] = if up { 1 } else { -1 };
                continue;
            }
            // optimal on the working set: check the multipliers of the bound thrusts
            // (gradient/2 = H u - c must point out of the box at every bound thrust)
            // (a violation counts when it exceeds the rounding of the gradient's terms)
            let mut worst = (0.0, None);
            for i in (0..n).filter(|&i| state[i] != 0) {
                let (hu, size) =
                    (0..n).fold((0.0, c[i].abs()), |(s, a), k| (s + self.h[i][k] * u[k], a + (self.h[i][k] * u[k]).abs()));
                let grad = hu - c[i];
                // at the upper bound the objective must not decrease upwards: grad <= 0 is fine
                let wrong = if state[i] > 0 { grad } else { -grad };
                if wrong > 1e-12 * (size + 1.0) && wrong > worst.0 {
                    worst = (wrong, Some(i));
                }
            }
            match worst.1 {
                Some(i) => state[i] = 0,
                None => break,
            }
        }
        it
    }
}

/// Solve `H_FF x = rhs` for the index set `free` of the symmetric positive definite `h`
/// (Cholesky, on the stack).
#[inline]
fn solve_spd(h: &[[f64; MAX_THRUSTERS]; MAX_THRUSTERS], free: &[usize], rhs: &Thrusts) -> Thrusts {
    let m = free.len();
    let mut l = [[0.0; MAX_THRUSTERS]; MAX_THRUSTERS];
    for a in 0..m {
        for b in 0..=a {
            let mut s = h[free[a]][free[b]];
            for k in 0..b {
                s -= l[a][k] * l[b][k];
            }
            if a == b {
                l[a][a] = s.max(f64::MIN_POSITIVE).sqrt();
            } else {
                l[a][b] = s / l[b][b];
            }
        }
    }
    let mut y = [0.0; MAX_THRUSTERS];
    for a in 0..m {
        let mut s = rhs[a];
        for k in 0..a {
            s -= l[a][k] * y[k];
        }
        y[a] = s / l[a][a];
    }
    for a in (0..m).rev() {
        let mut s = y[a];
        for k in a + 1..m {
            s -= l[k][a] * y[k];
        }
        y[a] = s / l[a][a];
    }
    y
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::gnc::actuation::layout::tests::eight;
    use nalgebra::Vector3;

    /// The optimum by enumeration: every assignment of each thruster to free / lower / upper,
    /// the free ones solved, the feasible candidate of least objective.
    fn brute_force(a: &Allocator, tau: &Wrench) -> Thrusts {
        let n = a.n;
        let t = tau.to_vector6();
        let mut c = [0.0; MAX_THRUSTERS];
        for i in 0..n {
            c[i] = (0..6).map(|k| a.g[i][k] * t[k]).sum();
        }
        let mut best = (f64::INFINITY, [0.0; MAX_THRUSTERS]);
        for code in 0..3usize.pow(n as u32) {
            let mut u = [0.0; MAX_THRUSTERS];
            let mut free = vec![];
            let mut k = code;
            for i in 0..n {
                match k % 3 {
                    0 => free.push(i),
                    1 => u[i] = a.lo[i],
                    _ => u[i] = a.hi[i],
                }
                k /= 3;
            }
            let mut rhs = [0.0; MAX_THRUSTERS];
            for (x, &i) in free.iter().enumerate() {
                rhs[x] = c[i] - (0..n).filter(|j| !free.contains(j)).map(|j| a.h[i][j] * u[j]).sum::<f64>();
            }
            let sol = solve_spd(&a.h, &free, &rhs);
            for (x, &i) in free.iter().enumerate() {
                u[i] = sol[x];
            }
            if (0..n).all(|i| u[i] >= a.lo[i] - 1e-9 && u[i] <= a.hi[i] + 1e-9) {
                let j = a.objective(tau, &u);
                if j < best.0 {
                    best = (j, u);
                }
            }
        }
        best.1
    }

    fn wrench(seed: u64, scale: f64) -> Wrench {
        let mut rng = crate::base::rng::stream(seed, "allocation-test");
        let f = crate::base::rng::normal3(&mut rng) * 40.0 * scale;
        let m = crate::base::rng::normal3(&mut rng) * 6.0 * scale;
        Wrench::new(f, m)
    }

    #[test]
    fn the_active_set_finds_the_enumerated_optimum() {
        for priority in [Priority::Attitude, Priority::Position, Priority::Balanced] {
            let a = Allocator::new(&eight(), AllocationMethod::Qp, priority);
            for seed in 0..40 {
                let tau = wrench(seed, if seed % 2 == 0 { 0.5 } else { 3.0 });
                let got = a.allocate(&tau);
                let want = brute_force(&a, &tau);
                let (jg, jw) = (a.objective(&tau, &got.u), a.objective(&tau, &want));
                let du = (0..8).map(|i| (got.u[i] - want[i]).abs()).fold(0.0, f64::max);
                // H's condition number is 1e8 to 1e10 (gamma w^2): the two computations agree in the
                // objective to rounding, and in the thrusts to 1e-4 N (2e-6 of the limits)
                assert!(jg - jw <= 1e-12 * jw.abs(), "{priority:?} seed {seed}: objective {jg} > {jw}");
                assert!(du < 1e-4, "{priority:?} seed {seed}: thrusts differ by {du} N ({jg} vs {jw})");
                assert!(got.iterations < 4 * 8 + 10, "the guard was reached");
                if seed % 2 == 1 {
                    assert!(got.iterations > 0, "seed {seed}: a wrench 3x the typical size should need the active set");
                }
            }
        }
    }

    #[test]
    fn a_reachable_wrench_is_delivered_exactly() {
        let a = Allocator::new(&eight(), AllocationMethod::Qp, Priority::Attitude);
        for seed in 0..50 {
            let tau = wrench(seed, 0.3);
            let got = a.allocate(&tau);
            let (lo, hi) = a.layout.bounds();
            assert!((0..8).all(|i| got.u[i] >= lo[i] && got.u[i] <= hi[i]));
            let r = (got.achieved - tau).to_vector6().norm();
            assert!(r < 1e-4, "seed {seed}: residual {r}");
        }
    }

    #[test]
    fn the_priority_decides_what_gives() {
        // far beyond reach in every axis
        let tau = Wrench::new(Vector3::new(400.0, 300.0, 300.0), Vector3::new(20.0, 20.0, 20.0));
        let res = |p| {
            let a = Allocator::new(&eight(), AllocationMethod::Qp, p).allocate(&tau);
            let r = a.achieved - tau;
            (r.force.norm() / tau.force.norm(), r.moment.norm() / tau.moment.norm())
        };
        let (fa, ma) = res(Priority::Attitude);
        let (fp, mp) = res(Priority::Position);
        assert!(ma < mp && fp < fa, "attitude first: force {fa} moment {ma}; position first: force {fp} moment {mp}");
    }

    #[test]
    fn the_pseudo_inverse_keeps_the_direction() {
        let a = Allocator::new(&eight(), AllocationMethod::PseudoInverse, Priority::Attitude);
        let tau = wrench(3, 5.0);
        let got = a.allocate(&tau);
        let (v, w) = (got.achieved.to_vector6(), tau.to_vector6());
        assert!((v.normalize() - w.normalize()).norm() < 1e-9);
        assert!(v.norm() < w.norm());
        let (lo, hi) = a.layout.bounds();
        assert!((0..8).all(|i| got.u[i] >= lo[i] - 1e-9 && got.u[i] <= hi[i] + 1e-9));
        assert!((0..8).any(|i| (got.u[i] - lo[i]).abs() < 1e-9 || (got.u[i] - hi[i]).abs() < 1e-9), "one at its limit");
    }
}
