//! `x^a` for `x > 0`, `a > 0` in plain arithmetic with fused multiply-adds: the fractional
//! powers of `sig^a` (Sec. II-A), 15 per evaluation of the finite-time scheme (35)/(39),
//! (42)-(47). The method is Tang's table-driven logarithm and exponential (P. T. P. Tang, ACM
//! TOMS 15(2), 1989 and 16(4), 1990; J.-M. Muller, *Elementary Functions*, 3rd ed., ch. 6),
//! with the logarithm carried in two doubles so that `a ln x` keeps about 100 bits:
//!
//! ```text
//!   x = 2^k m,  m in [sqrt(1/2), sqrt(2))                 (exponent and mantissa from the bits)
//!   m in bucket j of 128:  r = fma(m, 1/c_j, -1),  |r| < 0.0040
//!   ln x = k ln2 + ln c_j + ln(1 + r),   ln(1 + r) = r + r^2 P(r),  P to r^5 (next term < 6e-20)
//!        = hi + lo                       (two-sums; ln2 and ln c_j each in two doubles)
//!   y = a ln x = yhi + ylo               (ylo = fma(a, hi, -yhi) + a lo)
//!   n = round(128 yhi / ln2),  r' = yhi - n ln2/128 + ylo,  |r'| <= ln2/256
//!   x^a = 2^(n div 128) T_j e^r',  T_j = 2^((n mod 128)/128) in two doubles,
//!   e^r' - 1 = r' + ... + r'^5/120  (next term < 6e-19)
//!   T_j e^r' = T_hi + fma(T_hi, e^r' - 1, T_lo)              (one rounding at the end)
//! ```
//!
//! The tables are `src/base/power_tables.rs`, written by `scripts/power_tables.py` in 60-digit
//! arithmetic and rounded once per double.
//!
//! **Accuracy**, measured (`examples/power_dump.rs | scripts/power_accuracy.py`, 187,270 draws
//! with a normal result, against `exp(a ln x)` in 50-digit decimal): at most 0.506 ulp
//! (the C library's `powf`: 0.505), correctly rounded in 99.89 % of draws (`powf`: 99.93 %),
//! the same bits as `powf` in 99.89 %; `tests/model/math.rs` checks at most one ulp from `powf` over
//! `x` in `[1e-320, 1e300]`, `a` in `[0.3, 2]`. Overflow gives `+inf`, underflow 0 through the
//! subnormals (there rounded twice), `+inf` gives `+inf`, NaN gives NaN; `x <= 0` is not in the
//! domain ([`crate::base::math::sig`] handles 0 and the sign).
//!
//! **The same bits on every machine.** Each step is an IEEE operation or a fused multiply-add
//! (`f64::mul_add`: one rounding, defined by IEEE 754 whether the CPU has the instruction or
//! not), so the result does not depend on the CPU or on the C library (whose `pow` changes
//! between versions and between its FMA and non-FMA code). `pow4` and [`pow_pos`] run the code
//! compiled for the CPU's SIMD level, chosen once at run time (`pulp`): with AVX2 and FMA here,
//! a hardware `vfmadd` each; without FMA, the C library's correctly rounded `fma`, slower.
//!
//! **Why not `powf`**: the C library's power is a call the compiler cannot put in the lanes of
//! a SIMD instruction. `pow_lanes` is straight-line code (selects and table reads, no branches,
//! no calls) written once for any [`Real`]: [`crate::sim::lanes`] runs it on four draws of a sweep
//! at once ([`crate::base::simd::F4`]), the single run on the three components of a vector
//! ([`crate::base::math::sig_v`], the observer's `sig_pair`) or on one `f64` ([`pow_pos`]), and every
//! lane of each gives the same bits.

use crate::base::real::Real;
use crate::base::simd::{F4, arch};


/// `2^54`, the scale that makes a subnormal `x` normal.
const TWO54: f64 = 18014398509481984.0;
/// `1.5 2^52`: added to a float of magnitude below `2^51`, it rounds it to an integer held in
/// the low bits of the sum.
const ROUND: f64 = 6755399441055744.0;
/// `ln 2` in two parts (fdlibm's): the high part ends in 21 zero bits, so `k ln2_hi` is exact
/// for `|k| < 2^21`; together they hold `ln 2` to about 2^-85.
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

/// `(s, e)` with `s = fl(a + b)` and `a + b = s + e` exactly (Knuth's two-sum, any order of
/// magnitude).
#[inline(always)]
fn two_sum<T: Real>(a: T, b: T) -> (T, T) {
    let s = a + b;
    let bb = s - a;
    (s, (a - (s - bb)) + (b - bb))
}

/// `ln x = hi + lo` for a positive finite `x` (`|lo| <~ ulp(hi)`; error about 2^-70 relative):
/// `m` in bucket `j` (of 128) has `r = m (1/c_j) - 1` (one rounding, `|r| < 0.0040`), and
/// `ln(1 + r) = r + r^2 P(r)`, `P` its series to `r^5` (the next term is below `6e-20`),
/// evaluated by Estrin's scheme.
#[inline(always)]
fn ln2d<T: Real>(x: T) -> (T, T) {
    let c = |v: f64| T::splat(v);
    let (k, m) = split(x);
    let (_, j) = nearest((m - c(tables::LOG_A)) * c(tables::LOG_INV_W) - c(0.5));
    let invc = T::gather(&tables::LOG_INVC, j);
    let (lch, lcl) = (T::gather(&tables::LOG_LOGC_HI, j), T::gather(&tables::LOG_LOGC_LO, j));
    let r = m.mul_add(invc, c(-1.0));
    let r2 = r * r;
    // -1/2 + r/3 - r^2/4 + r^3/5 - r^4/6 + r^5/7
    let q0 = r.mul_add(c(1.0 / 3.0), c(-0.5));
    let q1 = r.mul_add(c(0.2), c(-0.25));
    let q2 = r.mul_add(c(1.0 / 7.0), c(-1.0 / 6.0));
    let p = (r2 * r2).mul_add(q2, r2.mul_add(q1, q0));
    // k ln2_hi is exact; the two sums keep what the roundings of hi drop
    let (s1, e1) = two_sum(k * c(LN2_HI), lch);
    let (hi, e2) = two_sum(s1, r);
    let lo = (e1 + e2) + (k.mul_add(c(LN2_LO), lcl) + r2 * p);
    (hi, lo)
}

/// `e^(yhi + ylo)` (`|ylo| <~ ulp(yhi)`): `+inf` above `ln(2^1024)`, 0 (through the subnormals)
/// below `ln(2^-1075)`. With `n = round(128 yhi / ln 2)`, `r = yhi - n ln2/128 + ylo`
/// (`|r| <= ln2/256`): `e^y = 2^(n div 128) 2^((n mod 128)/128) e^r`, the middle factor from a
/// table in two doubles and `e^r - 1` its series to `r^5` (the next term is below `6e-19`).
#[inline(always)]
fn exp2d<T: Real>(yhi: T, ylo: T) -> T {
    let c = |v: f64| T::splat(v);
    // past +-1416 the result is inf or 0 either way; the clamp keeps |n div 128| <= 2044, where
    // `n ln2_hi/128` is exact and 2^(n div 128) splits into two normal numbers (NaN stays NaN)
    let y = T::select_lt(c(1416.0), yhi, c(1416.0), yhi);
    let y = T::select_lt(y, c(-1416.0), c(-1416.0), y);
    let (nf, n) = nearest(y * c(128.0 * LOG2_E));
    // y - n ln2_hi/128 is exact (|n| ln2_hi/128 is exact and within a factor 2 of y, or n = 0)
    let r = nf.mul_add(c(-LN2_HI / 128.0), y);
    let r = nf.mul_add(c(-LN2_LO / 128.0), r) + ylo;
    let r2 = r * r;
    // e^r - 1 = r + r^2 (1/2 + r/6 + r^2/24 + r^3/120)
    let q = r2.mul_add(r.mul_add(c(1.0 / 120.0), c(1.0 / 24.0)), r.mul_add(c(1.0 / 6.0), c(0.5)));
    let em1 = r2.mul_add(q, r);
    // nb = n + 2048 128 > 0: j = n mod 128, e = n div 128 = nb/128 - 2048 as 2^e1 2^e2,
    // e1 = floor(e/2): eb = e + 2048, e1 + 1023 = eb/2 - 1, e2 + 1023 = eb - eb/2 - 1; one
    // rounding, into the subnormals or to inf where the result lies there
    let nb = n + T::splat_bits(2048 * 128);
    let jj = nb & T::splat_bits(127);
    let (th, tl) = (T::gather(&tables::EXP2_HI, jj), T::gather(&tables::EXP2_LO, jj));
    let t = th + th.mul_add(em1, tl);
    let eb = nb >> 7;
    let half = eb >> 1;
    let one = T::splat_bits(1);
    t * T::from_bits((half - one) << 52) * T::from_bits((eb - half - one) << 52)
}

/// `x^a` for `x > 0`, `a > 0` (of any size: past `|a ln x| = 1416` the result is inf or 0), in
/// each lane of `x`. Inline code for a caller already compiled for its SIMD level (the lanes'
/// loop); elsewhere call [`pow4`] or [`pow_pos`], which are.
#[inline(always)]
pub(crate) fn pow_lanes<T: Real>(x: T, a: f64) -> T {
    let (hi, lo) = ln2d(x);
    let a = T::splat(a);
    let yhi = a * hi;
    let ylo = a.mul_add(hi, T::splat(0.0) - yhi) + a * lo;
    let r = exp2d(yhi, ylo);
    // inf and NaN pass through (the split reads inf as 2^1024, NaN as a number)
    T::select_lt(x, T::splat(f64::INFINITY), r, x)
}

/// [`pow_lanes`] of one value or four, as pulp's unit of dispatch (compiled once per SIMD
/// level, with that level's instructions: FMA where there is one).
struct Pow<T>(T, f64);

impl<T: Real> pulp::WithSimd for Pow<T> {
    type Output = T;

    #[inline(always)]
    fn with_simd<S: pulp::Simd>(self, _: S) -> T {
        pow_lanes(self.0, self.1)
    }
}

/// `x^a` of each lane of `x` (each `> 0`; [`pow_lanes`] at the CPU's SIMD level): what
/// [`pow_pos`] gives each lane, to the bit.
#[inline]
pub(crate) fn pow4(x: F4, a: f64) -> F4 {
    arch().dispatch(Pow(x, a))
}

/// `x^a` for `x > 0`, `a > 0` (`pow_lanes` of one `f64`, at the CPU's SIMD level).
#[inline]
pub fn pow_pos(x: f64, a: f64) -> f64 {
    arch().dispatch(Pow(x, a))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn exact_cases_and_ends() {
        assert_eq!(pow_pos(1.0, 0.7), 1.0);
        assert_eq!(pow_pos(4.0, 0.5), 2.0);
        assert_eq!(pow_pos(8.0, 1.0 / 3.0), 2.0);
        assert_eq!(pow_pos(f64::INFINITY, 0.7), f64::INFINITY);
        assert!(pow_pos(f64::NAN, 0.7).is_nan());
        assert_eq!(pow_pos(f64::MAX, 1.5), f64::INFINITY);
        assert_eq!(pow_pos(f64::MIN_POSITIVE, 1.5), 0.0);
        // a subnormal argument, and a subnormal result
        let x = 1e-310;
        assert!((pow_pos(x, 0.5) / x.powf(0.5) - 1.0).abs() < 1e-15);
        let y = pow_pos(1e-200, 1.54);
        assert!(y > 0.0 && y < f64::MIN_POSITIVE && (y / 1e-200f64.powf(1.54) - 1.0).abs() < 1e-8);
        assert_eq!(split(5e-324), (-1074.0, 1.0));
        assert_eq!(split(f64::MAX).0, 1024.0);
    }

    /// The dispatched code (FMA instructions here), the code compiled for the baseline target
    /// (the C library's `fma`) and each lane of four give the same bits: the result does not
    /// depend on the CPU.
    #[test]
    fn same_bits_at_every_simd_level() {
        let mut s = 0x9e37_79b9_7f4a_7c15u64;
        let mut next = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        for _ in 0..20_000 {
            let x = 10f64.powf(-320.0 + 620.0 * next());
            let a = 0.3 + 1.7 * next();
            let baseline = pow_lanes::<f64>(x, a);
            assert_eq!(pow_pos(x, a).to_bits(), baseline.to_bits(), "x = {x:e}, a = {a}");
            let four = pow4(F4([x, 2.0 * x, x, 0.5 * x]), a);
            assert_eq!(four.0[0].to_bits(), baseline.to_bits());
            assert_eq!(four.0[2].to_bits(), baseline.to_bits());
            assert_eq!(four.0[1].to_bits(), pow_lanes::<f64>(2.0 * x, a).to_bits());
        }
    }
}
