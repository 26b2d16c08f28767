//! `x^a` for `x > 0` in plain arithmetic: the fractional powers of `sig^a` (Sec. II-A), 15 per
//! evaluation of the finite-time scheme (35)/(39), (42)-(47).
//!
//! ```text
//!   x = 2^k m,  m in [sqrt(1/2), sqrt(2))                 (exponent and mantissa from the bits)
//!   m in bucket j of 128:  r = m / c_j - 1,  |r| < 0.004
//!   ln m = ln c_j + ln(1 + r),  ln(1 + r) = r - r^2/2 + ... - r^6/6          (next term < 1.1e-17)
//!   y = a (k ln 2 + ln m)
//!   n = round(128 y / ln 2),  r' = y - n ln2/128,  |r'| <= ln2/256
//!   x^a = e^y = 2^(n div 128) 2^((n mod 128)/128) e^r',  e^r' = 1 + r' + ... + r'^5/120  (next < 5.5e-19)
//! ```
//! The tables (`1/c_j`, `-ln(1/c_j)` of the stored `1/c_j`, `2^(j/128)`) are
//! `src/power_tables.rs`, written by `scripts/power_tables.py` in 50-digit arithmetic and
//! rounded once. `ln 2` is split Cody-Waite style so that `k ln2_hi` and `n ln2_hi/128` are
//! exact; the polynomials are evaluated by Estrin's scheme (short dependency chains).
//!
//! Accuracy: the relative error against `powf` is below `2 eps (4 + |y|)` (`eps = 2^-52`; the
//! `|y| eps` is the rounding of `y` itself, which `exp2(a log2 x)` has too); the worst of 3
//! million draws of `x` in `[1e-320, 1e300]`, `a` in `[0.3, 2]` reached 1.37 of `eps (4 + |y|)`,
//! and 1.85 `eps` where `|y| < 1`. Tested in `tests/math.rs`, subnormal `x` included.
//!
//! Why not `powf` or `exp2(a log2 x)`: they are calls into the C library, and the compiler
//! cannot run four of them in the lanes of one SIMD instruction. [`pow_lanes`] is straight-line
//! code (selects and table reads, no branches, no calls) written once for any [`Real`]:
//! [`crate::lanes`] runs it on four draws of a sweep at once ([`crate::lanes::F4`]), the single
//! run on one `f64` ([`pow_pos`]) or on the three components of a vector
//! ([`crate::math::sig_v`]), and each lane gives the same bits. On one `f64` it is slower than
//! the C library's (about 50 against 45 instructions, but a longer dependency chain without
//! FMA): a single 100 s run takes about 30 % longer than with `exp2(a log2 x)`.
//!
//! `+inf` gives `+inf`, NaN gives NaN, and `x <= 0` is not in its domain ([`crate::math::sig`]
//! handles 0 and the sign).

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Shl, Shr, Sub};

/// What the algorithm needs of a number type: `f64` (one value) or
/// [`crate::lanes::F4`] (four lanes), with its bits as unsigned integers of the same width. The
/// one implementation below, instantiated for both, does the same operations in each lane as on
/// one `f64`: the same bits.
pub trait Real: Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self> {
    /// The bits (`u64` lane by lane).
    type Bits: Copy
        + Add<Output = Self::Bits>
        + Sub<Output = Self::Bits>
        + BitAnd<Output = Self::Bits>
        + BitOr<Output = Self::Bits>
        + Shr<u32, Output = Self::Bits>
        + Shl<u32, Output = Self::Bits>;
    /// `x` in every lane.
    fn splat(x: f64) -> Self;
    /// `b` in every lane.
    fn splat_bits(b: u64) -> Self::Bits;
    /// The bits of each lane.
    fn to_bits(self) -> Self::Bits;
    /// The number of each lane's bits.
    fn from_bits(b: Self::Bits) -> Self;
    /// Per lane: `yes` where `a < b`, else `no`.
    fn select_lt(a: Self, b: Self, yes: Self, no: Self) -> Self;
    /// Per lane: `yes` where `a < b`, else `no` (bits).
    fn select_lt_bits(a: Self, b: Self, yes: Self::Bits, no: Self::Bits) -> Self::Bits;
    /// Per lane: `table[i]` (an index past the end reads the last entry).
    fn gather(table: &[f64], i: Self::Bits) -> Self;
}

impl Real for f64 {
    type Bits = u64;
    #[inline(always)]
    fn splat(x: f64) -> Self {
        x
    }
    #[inline(always)]
    fn splat_bits(b: u64) -> u64 {
        b
    }
    #[inline(always)]
    fn to_bits(self) -> u64 {
        f64::to_bits(self)
    }
    #[inline(always)]
    fn from_bits(b: u64) -> Self {
        f64::from_bits(b)
    }
    #[inline(always)]
    fn select_lt(a: f64, b: f64, yes: f64, no: f64) -> f64 {
        if a < b { yes } else { no }
    }
    #[inline(always)]
    fn select_lt_bits(a: f64, b: f64, yes: u64, no: u64) -> u64 {
        if a < b { yes } else { no }
    }
    #[inline(always)]
    fn gather(table: &[f64], i: u64) -> f64 {
        table[(i as usize).min(table.len() - 1)]
    }
}

/// `2^54`, the scale that makes a subnormal `x` normal.
const TWO54: f64 = 18014398509481984.0;
/// `1.5 2^52`: added to a float of magnitude below `2^51`, it rounds it to an integer held in
/// the low bits of the sum.
const ROUND: f64 = 6755399441055744.0;
/// `ln 2` in two parts (fdlibm's): the high part ends in 21 zero bits, so `k ln2_hi` is exact
/// for `|k| < 2^11`.
const LN2_HI: f64 = f64::from_bits(0x3fe6_2e42_fee0_0000); // 6.93147180369123816490e-01
const LN2_LO: f64 = f64::from_bits(0x3dea_39ef_3579_3c76); // 1.90821492927058770002e-10
const LOG2_E: f64 = std::f64::consts::LOG2_E;
const SQRT2: f64 = std::f64::consts::SQRT_2;

#[path = "power_tables.rs"]
mod tables;

/// `(k, m)` with `x = 2^k m`, `m` in `[sqrt(1/2), sqrt(2))`, for a positive finite `x`.
#[inline(always)]
fn split<T: Real>(x: T) -> (T, T) {
    let min = T::splat(f64::MIN_POSITIVE);
    let xs = T::select_lt(x, min, x * T::splat(TWO54), x);
    let bits = xs.to_bits();
    // the biased exponent, less the bias (1023, and 54 more for a scaled subnormal), held as the
    // integer in the low bits of 1.5 2^52 + k: `k` as a float by one subtraction
    let bias = T::select_lt_bits(x, min, T::splat_bits(1023 + 54), T::splat_bits(1023));
    let round = T::splat_bits(ROUND.to_bits());
    // the mantissa with the exponent of 1: [1, 2)
    let m = T::from_bits((bits & T::splat_bits(0x000f_ffff_ffff_ffff)) | T::splat_bits(0x3ff0_0000_0000_0000));
    // m >= sqrt 2: halve it and add 1 to k
    let low = T::select_lt_bits(m, T::splat(SQRT2), T::splat_bits(0), T::splat_bits(1));
    let k = T::from_bits(round + (bits >> 52) + low - bias) - T::splat(ROUND);
    (k, T::select_lt(m, T::splat(SQRT2), m, T::splat(0.5) * m))
}

/// The integer nearest to `q` (`|q| < 2^51`; ties to even), as the low bits of `1.5 2^52 + q`.
#[inline(always)]
fn nearest<T: Real>(q: T) -> (T, T::Bits) {
    let t = q + T::splat(ROUND);
    (t - T::splat(ROUND), t.to_bits() - T::splat_bits(ROUND.to_bits()))
}

/// `ln m` for `m` in `[sqrt(1/2), sqrt(2))`, as `(-ln(1/c_j), ln(1 + r))`: `m` in bucket `j`
/// (of 128) has `r = m (1/c_j) - 1`, `|r| < 0.004`, and `ln(1 + r)` is its series to `r^6`
/// (the next term is below `1.1e-17`), evaluated by Estrin's scheme.
#[inline(always)]
fn ln_mantissa<T: Real>(m: T) -> (T, T) {
    let (_, j) = nearest((m - T::splat(tables::LOG_A)) * T::splat(tables::LOG_INV_W) - T::splat(0.5));
    let (invc, logc) = (T::gather(&tables::LOG_INVC, j), T::gather(&tables::LOG_LOGC, j));
    let r = m * invc - T::splat(1.0);
    let r2 = r * r;
    let c = |x: f64| T::splat(x);
    // -1/2 + r/3 - r^2/4 + r^3/5 - r^4/6
    let p = (c(-0.5) + r * c(1.0 / 3.0)) + r2 * (c(-0.25) + r * c(0.2)) + (r2 * r2) * c(-1.0 / 6.0);
    (logc, r + r2 * p)
}

/// `e^y`: `+inf` above `ln(2^1024)`, 0 (through the subnormals) below `ln(2^-1075)`. With
/// `n = round(128 y / ln 2)`, `r = y - n ln2/128` (`|r| <= ln2/256`):
/// `e^y = 2^(n div 128) 2^((n mod 128)/128) e^r`, the middle factor from a table and `e^r` its
/// series to `r^5` (the next term is below `5.5e-19`).
#[inline(always)]
fn exp<T: Real>(y: T) -> T {
    // past +-1416 the result is inf or 0 either way; the clamp keeps |n div 128| <= 2044, where
    // `n ln2_hi/128` is exact and 2^(n div 128) splits into two normal numbers (NaN stays NaN)
    let (hi, lo) = (T::splat(1416.0), T::splat(-1416.0));
    let y = T::select_lt(hi, y, hi, y);
    let y = T::select_lt(y, lo, lo, y);
    let (nf, n) = nearest(y * T::splat(128.0 * LOG2_E));
    let r = (y - nf * T::splat(LN2_HI / 128.0)) - nf * T::splat(LN2_LO / 128.0);
    let r2 = r * r;
    let c = |x: f64| T::splat(x);
    // 1 + r + r^2 (1/2 + r/6 + r^2/24 + r^3/120)
    let q = (c(0.5) + r * c(1.0 / 6.0)) + r2 * (c(1.0 / 24.0) + r * c(1.0 / 120.0));
    let p = c(1.0) + (r + r2 * q);
    // nb = n + 2048 128 > 0: j = n mod 128, e = n div 128 = nb/128 - 2048 as 2^e1 2^e2,
    // e1 = floor(e/2): eb = e + 2048, e1 + 1023 = eb/2 - 1, e2 + 1023 = eb - eb/2 - 1; one
    // rounding, into the subnormals or to inf where the result lies there
    let nb = n + T::splat_bits(2048 * 128);
    let t = T::gather(&tables::EXP2_J, nb & T::splat_bits(127));
    let eb = nb >> 7;
    let half = eb >> 1;
    let one = T::splat_bits(1);
    (t * p) * T::from_bits((half - one) << 52) * T::from_bits((eb - half - one) << 52)
}

/// `x^a` for `x > 0` (an `a` of any size: past `|a ln x| = 1416` the result is inf or 0), in
/// each lane of `x`.
#[inline(always)]
pub fn pow_lanes<T: Real>(x: T, a: f64) -> T {
    let (k, m) = split(x);
    let (logc, l1p) = ln_mantissa(m);
    let y = T::splat(a) * ((k * T::splat(LN2_HI) + logc) + (k * T::splat(LN2_LO) + l1p));
    let r = exp(y);
    // inf and NaN pass through (the split reads inf as 2^1024, NaN as a number)
    T::select_lt(x, T::splat(f64::INFINITY), r, x)
}

/// `x^a` for `x > 0` ([`pow_lanes`] of one `f64`).
#[inline(always)]
pub fn pow_pos(x: f64, a: f64) -> f64 {
    pow_lanes(x, a)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_cases_and_ends() {
        assert_eq!(pow_pos(1.0, 0.7), 1.0);
        assert_eq!(pow_pos(4.0, 0.5), 2.0);
        assert_eq!(pow_pos(f64::INFINITY, 0.7), f64::INFINITY);
        assert!(pow_pos(f64::NAN, 0.7).is_nan());
        assert_eq!(pow_pos(f64::MAX, 1.5), f64::INFINITY);
        assert_eq!(pow_pos(f64::MIN_POSITIVE, 1.5), 0.0);
        // a subnormal argument, and a subnormal result
        let x = 1e-310;
        assert!((pow_pos(x, 0.5) / x.powf(0.5) - 1.0).abs() < 1e-14);
        let y = pow_pos(1e-200, 1.54);
        assert!(y > 0.0 && y < f64::MIN_POSITIVE && (y / 1e-200f64.powf(1.54) - 1.0).abs() < 1e-8);
        assert_eq!(split(5e-324), (-1074.0, 1.0));
        assert_eq!(split(f64::MAX).0, 1024.0);
    }
}
