//! Simulation time as `t0 + n dt`: the time after `n` steps of length `dt` from `t0`, computed
//! from the step count rather than by adding `dt` `n` times (which drifts: after 3491 steps of
//! 1 ms the sum is 3.4909999999997265 s, the product 3.491 s).

/// The time of a plant that steps by `dt` from `t0`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Clock {
    t0: f64,
    n: u64,
    dt: f64,
}

impl Clock {
    /// At `t0`, steps of `dt`.
    pub fn new(t0: f64, dt: f64) -> Self {
        Clock { t0, n: 0, dt }
    }

    /// `t0 + n dt` (s).
    #[inline]
    pub fn time(&self) -> f64 {
        self.t0 + self.n as f64 * self.dt
    }

    /// The time one step later.
    #[inline]
    pub fn next(&self) -> f64 {
        self.t0 + (self.n + 1) as f64 * self.dt
    }

    /// Count one step.
    #[inline]
    pub fn advance(&mut self) {
        self.n += 1;
    }

    /// Restart at `t` (the step count from there).
    pub fn reset(&mut self, t: f64) {
        self.t0 = t;
        self.n = 0;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn time_is_a_product_not_a_sum() {
        let mut c = Clock::new(0.0, 1e-3);
        for _ in 0..3491 {
            c.advance();
        }
        assert_eq!(c.time(), 3.491);
        c.reset(2.0);
        assert_eq!((c.time(), c.next()), (2.0, 2.001));
    }
}
