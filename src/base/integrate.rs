//! Explicit Runge-Kutta integration over typed states.
//!
//! The dynamics are plain functions `f(t, x) -> x_dot`; the integrator is separate. A
//! [`Tableau`] describes the method (classical RK4, forward Euler), and `StageCombiner` keeps
//! the stage bookkeeping so that a second state (the observer and controller) can be integrated
//! *with the same stages* as a plant whose stage loop we do not own (MuJoCo's `mj_RungeKutta`).

/// A state that can be integrated: `x + h k` for a rate `k` of the same type.
pub trait OdeState: Copy {
    /// `self + h k`.
    fn add_scaled(&self, k: &Self, h: f64) -> Self;
}

impl OdeState for () {
    fn add_scaled(&self, _: &Self, _: f64) -> Self {}
}

impl<A: OdeState, B: OdeState> OdeState for (A, B) {
    #[inline]
    fn add_scaled(&self, k: &Self, h: f64) -> Self {
        (self.0.add_scaled(&k.0, h), self.1.add_scaled(&k.1, h))
    }
}

impl<const N: usize> OdeState for [f64; N] {
    #[inline]
    fn add_scaled(&self, k: &Self, h: f64) -> Self {
        let mut out = *self;
        for (o, ki) in out.iter_mut().zip(k) {
            *o += h * ki;
        }
        out
    }
}

/// Butcher tableau of an explicit method with at most 4 stages.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tableau {
    /// Name for reports.
    pub name: &'static str,
    /// Number of stages.
    pub stages: usize,
    /// Stage coefficients `a[i][j]`, `j < i`.
    pub a: [[f64; 4]; 4],
    /// Weights.
    pub b: [f64; 4],
    /// Nodes (stage times `t + c_i h`).
    pub c: [f64; 4],
}

/// The classical fourth-order Runge-Kutta method (also MuJoCo's `mjINT_RK4`).
pub const RK4: Tableau = Tableau {
    name: "rk4",
    stages: 4,
    a: [[0.0; 4], [0.5, 0.0, 0.0, 0.0], [0.0, 0.5, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]],
    b: [1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0],
    c: [0.0, 0.5, 0.5, 1.0],
};

/// Stage bookkeeping of one explicit step of `tableau` from `x0` with step `h`.
///
/// Call [`StageCombiner::stage_state`] for stage `i`, evaluate the rate there, [`StageCombiner::push`]
/// it, and after the last stage [`StageCombiner::finish`] gives the new state.
#[derive(Clone, Copy, Debug)]
pub(crate) struct StageCombiner<S: OdeState> {
    tableau: &'static Tableau,
    x0: S,
    h: f64,
    k: [S; 4],
    n: usize,
    /// Rates offered after the last stage (a plant that re-evaluated a stage, e.g. MuJoCo after
    /// resetting a bad state): dropped, and the step reports itself incomplete.
    extra: usize,
}

impl<S: OdeState> StageCombiner<S> {
    /// Start a step.
    #[inline(always)]
    pub fn new(tableau: &'static Tableau, x0: S, h: f64) -> Self {
        StageCombiner { tableau, x0, h, k: [x0; 4], n: 0, extra: 0 }
    }

    /// Number of rates pushed so far, extra ones included (the index of the next stage).
    pub(crate) fn next_stage(&self) -> usize {
        self.n + self.extra
    }

    /// The state at the next stage: `x0 + h sum_j a[i][j] k_j`. Past the last stage (which a
    /// correct plant never asks for) it is the last stage's state.
    #[inline(always)]
    pub(crate) fn stage_state(&self) -> S {
        let i = self.n.min(self.tableau.stages - 1);
        let mut x = self.x0;
        for j in 0..i {
            let a = self.tableau.a[i][j];
            if a != 0.0 {
                x = x.add_scaled(&self.k[j], self.h * a);
            }
        }
        x
    }

    /// Record the rate evaluated at the current stage. A rate offered after the last stage is
    /// dropped and makes the step incomplete (checked in release builds too: the stage count
    /// comes from a plant, which may be an engine that re-runs a stage).
    #[inline(always)]
    pub fn push(&mut self, k: S) {
        if self.n < self.tableau.stages {
            self.k[self.n] = k;
            self.n += 1;
        } else {
            self.extra += 1;
        }
    }

    /// Whether every stage has been evaluated, and no more.
    pub(crate) fn is_complete(&self) -> bool {
        self.n == self.tableau.stages && self.extra == 0
    }

    /// `x0 + h sum_i b_i k_i`. Meaningful only when [`StageCombiner::is_complete`] (stages
    /// never evaluated count with the rate 0 there).
    #[inline(always)]
    pub fn finish(&self) -> S {
        let mut x = self.x0;
        for i in 0..self.n {
            x = x.add_scaled(&self.k[i], self.h * self.tableau.b[i]);
        }
        x
    }
}

/// The rate of an ODE at a stage: `rate(stage, t, x)` at stage time `t` and stage state `x`.
/// A closure is one; a type whose `rate` is `#[inline(always)]` is inlined into the step for
/// certain (a closure's body is left to the compiler, which keeps a large one out of line:
/// compiled for the baseline target even inside a `pulp` dispatch).
pub trait Rate<S> {
    /// The rate at stage `stage`, time `t`, state `x`.
    fn rate(&mut self, stage: usize, t: f64, x: &S) -> S;
}

impl<S, F: FnMut(usize, f64, &S) -> S> Rate<S> for F {
    #[inline(always)]
    fn rate(&mut self, stage: usize, t: f64, x: &S) -> S {
        self(stage, t, x)
    }
}

/// One explicit step of `tableau`: `f(stage, t, x)` returns the rate at stage time `t`.
#[inline(always)]
pub fn step<S: OdeState>(tableau: &'static Tableau, t: f64, x: &S, h: f64, f: impl FnMut(usize, f64, &S) -> S) -> S {
    step_with(tableau, t, x, h, f)
}

/// [`step`] with the rate `f.rate(stage, t, x)`.
#[inline(always)]
pub fn step_with<S: OdeState>(tableau: &'static Tableau, t: f64, x: &S, h: f64, mut f: impl Rate<S>) -> S {
    let mut c = StageCombiner::new(tableau, *x, h);
    for i in 0..tableau.stages {
        let xs = c.stage_state();
        c.push(f.rate(i, t + tableau.c[i] * h, &xs));
    }
    c.finish()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rk4_is_fourth_order_on_exp() {
        // x' = x, x(0) = 1 over [0, 1].
        let err = |n: usize| {
            let h = 1.0 / n as f64;
            let mut x = [1.0];
            for k in 0..n {
                x = step(&RK4, k as f64 * h, &x, h, |_, _, x| *x);
            }
            (x[0] - 1f64.exp()).abs()
        };
        let order = (err(20) / err(40)).log2();
        assert!((order - 4.0).abs() < 0.1, "order {order}");
    }

    #[test]
    fn extra_stages_are_dropped_and_reported() {
        // a plant that evaluates a fifth stage (MuJoCo re-running one after a reset) must not
        // index past the tableau, in release builds too
        let mut c = StageCombiner::new(&RK4, [1.0], 0.1);
        for _ in 0..4 {
            let _ = c.stage_state();
            c.push([1.0]);
        }
        assert!(c.is_complete());
        let _ = c.stage_state();
        c.push([2.0]);
        assert!(!c.is_complete());
        assert_eq!(c.next_stage(), 5);
        assert!((c.finish()[0] - 1.1).abs() < 1e-15);
    }

    #[test]
    fn stage_times_match_nodes() {
        let mut seen = vec![];
        step(&RK4, 2.0, &[0.0], 0.1, |i, t, _| {
            seen.push((i, t));
            [1.0]
        });
        assert_eq!(seen.len(), 4);
        assert!((seen[1].1 - 2.05).abs() < 1e-15 && (seen[3].1 - 2.1).abs() < 1e-15);
    }
}
