//! [`F4`]: four `f64`, one per lane, with the arithmetic of `f64` applied lane by lane.
//!
//! Every operation is the IEEE operation of each lane (`+ - * /`, `sqrt`, comparisons), so lane
//! `i` of any computation equals the same computation on `f64` to the bit. nalgebra's generic
//! code takes it as a scalar (`Vector3<F4>`, `Matrix3<F4>`), so a formula written once in
//! nalgebra's terms does the same operations in the same order for one run or four. The
//! compiler turns the lane loops into SIMD instructions (two SSE2 instructions per operation on
//! the baseline x86-64 target, one with AVX).

use std::fmt;
use std::ops::{Add, AddAssign, Div, DivAssign, Mul, MulAssign, Neg, Sub, SubAssign};

use crate::base::real::Real;

/// The CPU's SIMD level, detected once (`pulp`): code run through its `dispatch` is compiled
/// for that level (AVX2 and FMA where the CPU has them), with the same bits at every level.
pub(crate) fn arch() -> pulp::Arch {
    static ARCH: std::sync::OnceLock<pulp::Arch> = std::sync::OnceLock::new();
    *ARCH.get_or_init(pulp::Arch::new)
}

/// The number of lanes.
pub const LANES: usize = 4;

/// Four `f64` lanes.
#[derive(Clone, Copy, PartialEq)]
#[repr(C, align(32))]
pub struct F4(pub [f64; LANES]);

impl fmt::Debug for F4 {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_list().entries(self.0.iter()).finish()
    }
}

impl F4 {
    /// The same value in every lane.
    #[inline(always)]
    pub(crate) fn splat(x: f64) -> Self {
        F4([x; LANES])
    }

    /// Lane `i`.
    #[inline(always)]
    pub fn lane(&self, i: usize) -> f64 {
        self.0[i]
    }

    /// `f` of each lane's index.
    #[inline(always)]
    pub fn from_fn(mut f: impl FnMut(usize) -> f64) -> Self {
        F4([f(0), f(1), f(2), f(3)])
    }

    /// `f` of each lane (written out lane by lane: straight-line code, which the compiler
    /// turns into SIMD instructions where `f` allows).
    #[inline(always)]
    pub fn map(self, f: impl Fn(f64) -> f64) -> Self {
        let x = self.0;
        F4([f(x[0]), f(x[1]), f(x[2]), f(x[3])])
    }

    /// `|x|`.
    #[inline(always)]
    pub fn abs(self) -> Self {
        self.map(f64::abs)
    }

    /// `sqrt(x)`.
    #[inline(always)]
    pub fn sqrt(self) -> Self {
        self.map(f64::sqrt)
    }

    /// `f64::signum` of each lane (`+-1`, NaN for NaN).
    #[inline(always)]
    pub fn signum(self) -> Self {
        self.map(f64::signum)
    }

    /// Per lane: `yes` where `mask(self)`, else `no`.
    #[inline(always)]
    pub(crate) fn select(self, mask: impl Fn(f64) -> bool, yes: F4, no: F4) -> Self {
        F4::from_fn(|i| if mask(self.0[i]) { yes.0[i] } else { no.0[i] })
    }
}

macro_rules! binop {
    ($tr:ident, $f:ident, $atr:ident, $af:ident, $op:tt) => {
        impl $tr for F4 {
            type Output = F4;
            #[inline(always)]
            fn $f(self, b: F4) -> F4 {
                let (x, y) = (self.0, b.0);
                F4([x[0] $op y[0], x[1] $op y[1], x[2] $op y[2], x[3] $op y[3]])
            }
        }
        impl $atr for F4 {
            #[inline(always)]
            fn $af(&mut self, b: F4) {
                *self = *self $op b;
            }
        }
    };
}

binop!(Add, add, AddAssign, add_assign, +);
binop!(Sub, sub, SubAssign, sub_assign, -);
binop!(Mul, mul, MulAssign, mul_assign, *);
binop!(Div, div, DivAssign, div_assign, /);

impl Neg for F4 {
    type Output = F4;
    #[inline(always)]
    fn neg(self) -> F4 {
        self.map(|x| -x)
    }
}

/// The bits of four lanes, `u64` each (for [`crate::base::power`]: wrapping arithmetic, masks,
/// shifts).
#[derive(Clone, Copy, Debug, PartialEq)]
#[repr(C, align(32))]
pub struct U4(pub [u64; LANES]);

macro_rules! bitop {
    ($tr:ident, $f:ident, $e:expr) => {
        impl std::ops::$tr for U4 {
            type Output = U4;
            #[inline(always)]
            fn $f(self, b: U4) -> U4 {
                let (x, y) = (self.0, b.0);
                let f = $e;
                U4([f(x[0], y[0]), f(x[1], y[1]), f(x[2], y[2]), f(x[3], y[3])])
            }
        }
    };
}

bitop!(Add, add, |a: u64, b: u64| a.wrapping_add(b));
bitop!(Sub, sub, |a: u64, b: u64| a.wrapping_sub(b));
bitop!(BitAnd, bitand, |a: u64, b: u64| a & b);
bitop!(BitOr, bitor, |a: u64, b: u64| a | b);

impl std::ops::Shr<u32> for U4 {
    type Output = U4;
    #[inline(always)]
    fn shr(self, k: u32) -> U4 {
        let x = self.0;
        U4([x[0] >> k, x[1] >> k, x[2] >> k, x[3] >> k])
    }
}

impl std::ops::Shl<u32> for U4 {
    type Output = U4;
    #[inline(always)]
    fn shl(self, k: u32) -> U4 {
        let x = self.0;
        U4([x[0] << k, x[1] << k, x[2] << k, x[3] << k])
    }
}

impl Real for F4 {
    type Bits = U4;
    const LANES: usize = LANES;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        F4::splat(x)
    }
    #[inline(always)]
    fn splat_bits(b: u64) -> U4 {
        U4([b; LANES])
    }
    #[inline(always)]
    fn to_bits(self) -> U4 {
        let x = self.0;
        U4([x[0].to_bits(), x[1].to_bits(), x[2].to_bits(), x[3].to_bits()])
    }
    #[inline(always)]
    fn from_bits(b: U4) -> Self {
        let x = b.0;
        F4([f64::from_bits(x[0]), f64::from_bits(x[1]), f64::from_bits(x[2]), f64::from_bits(x[3])])
    }
    #[inline(always)]
    fn lane(self, i: usize) -> f64 {
        self.0[i]
    }
    #[inline(always)]
    fn from_lanes(f: impl FnMut(usize) -> f64) -> Self {
        F4::from_fn(f)
    }
    #[inline(always)]
    fn mul_add(self, b: F4, c: F4) -> F4 {
        F4::from_fn(|i| self.0[i].mul_add(b.0[i], c.0[i]))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        F4::abs(self)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        F4::sqrt(self)
    }
    #[inline(always)]
    fn signum(self) -> Self {
        F4::signum(self)
    }
    #[inline(always)]
    fn max(self, b: F4) -> F4 {
        F4::from_fn(|i| self.0[i].max(b.0[i]))
    }
    #[inline(always)]
    fn select(self, mask: impl Fn(f64) -> bool, yes: F4, no: F4) -> F4 {
        F4::select(self, mask, yes, no)
    }
    #[inline(always)]
    fn select_lt(a: F4, b: F4, yes: F4, no: F4) -> F4 {
        F4::from_fn(|i| if a.0[i] < b.0[i] { yes.0[i] } else { no.0[i] })
    }
    #[inline(always)]
    fn gather(table: &[f64], i: U4) -> F4 {
        F4::from_fn(|k| table[(i.0[k] as usize).min(table.len() - 1)])
    }
    #[inline(always)]
    fn select_lt_bits(a: F4, b: F4, yes: U4, no: U4) -> U4 {
        let f = |i: usize| if a.0[i] < b.0[i] { yes.0[i] } else { no.0[i] };
        U4([f(0), f(1), f(2), f(3)])
    }
}

impl num_traits::Zero for F4 {
    #[inline(always)]
    fn zero() -> Self {
        F4::splat(0.0)
    }

    fn is_zero(&self) -> bool {
        self.0.iter().all(|x| *x == 0.0)
    }
}

impl num_traits::One for F4 {
    #[inline(always)]
    fn one() -> Self {
        F4::splat(1.0)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Matrix3, Vector3};

    #[test]
    fn lanes_compute_what_f64_computes() {
        let a = Matrix3::new(0.3, -1.2, 2.5, 0.7, 0.1, -0.4, 1.9, -2.2, 0.05);
        let vs = [
            Vector3::new(1.0, 2.0, 3.0),
            Vector3::new(-0.1, 1e-9, 7.0),
            Vector3::new(3.3, -4.4, 0.0),
            Vector3::new(1e300, 2.0, -3.0),
        ];
        let v4 = Vector3::from_fn(|r, _| F4::from_fn(|i| vs[i][r]));
        let a4 = a.map(F4::splat);
        let out = a4 * v4.cross(&v4.component_mul(&v4)) / F4::splat(3.0) + v4 * (v4.dot(&v4));
        for (i, v) in vs.iter().enumerate() {
            let want = a * v.cross(&v.component_mul(v)) / 3.0 + v * v.dot(v);
            for r in 0..3 {
                // the same bits, or NaN in both: IEEE 754 leaves a NaN's sign and payload to the
                // implementation (x86's scalar and SIMD instructions and LLVM's constant folding
                // give different ones), and nothing reads them (1e300 in lane 3 gives inf - inf)
                let (got, want) = (out[r].lane(i), want[r]);
                assert!(got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan()), "lane {i}, row {r}: {got:e} against {want:e}");
            }
        }
    }
}
