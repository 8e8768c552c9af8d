//! The float type the law is written over: `f32` on a flight controller's FPU,
//! `f64` to compare with the lab's core.
//!
//! Only what the law uses: the four operations, comparisons, |·|, max, and sin/cos
//! through `libm::sincos` in f64, so the f64 build calls the very function the core
//! calls and agrees with it bit for bit. In f32, [`sincos_f32`]: libm's `sincosf`
//! evaluates its polynomials in f64, which a Cortex-M4F's single-precision FPU
//! does in software (measured: most of a control step's instructions under QEMU). `clamp` is written out here
//! because `f32::clamp` asserts `min <= max` (a panic path); this one cannot panic.

use core::ops::{Add, Div, Mul, Neg, Sub};

/// A floating-point number the controller can run in.
pub trait Real:
    Copy
    + PartialOrd
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
{
    const ZERO: Self;
    const ONE: Self;
    /// The nearest value of this type (a rounding for f32).
    fn of(v: f64) -> Self;
    fn to_f64(self) -> f64;
    fn abs(self) -> Self;
    /// IEEE maxNum, as `f64::max`: a NaN operand loses.
    fn max(self, o: Self) -> Self;
    /// (sin, cos) through libm.
    fn sin_cos(self) -> (Self, Self);
    fn is_finite(self) -> bool;

    /// `lo` below `lo`, `hi` above `hi`, NaN stays NaN (as `f64::clamp`, without its assert).
    #[inline(always)]
    fn clamp_to(self, lo: Self, hi: Self) -> Self {
        if self < lo {
            lo
        } else if self > hi {
            hi
        } else {
            self
        }
    }
}

impl Real for f32 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    #[inline(always)]
    fn of(v: f64) -> Self {
        v as f32
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f32::abs(self)
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        f32::max(self, o)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        sincos_f32(self)
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        f32::is_finite(self)
    }
}

impl Real for f64 {
    const ZERO: Self = 0.0;
    const ONE: Self = 1.0;
    #[inline(always)]
    fn of(v: f64) -> Self {
        v
    }
    #[inline(always)]
    fn to_f64(self) -> f64 {
        self
    }
    #[inline(always)]
    fn abs(self) -> Self {
        f64::abs(self)
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        f64::max(self, o)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        libm::sincos(self)
    }
    #[inline(always)]
    fn is_finite(self) -> bool {
        f64::is_finite(self)
    }
}

/// sin and cos in f32 arithmetic only, derived here (not ported):
///
/// 1. Range reduction: k = round(x·2/π), r = x − k·π/2 with π/2 split into three
///    f32 parts (P1 with 8 significant bits, P2 with 12, P3 the rest), so that k·P1
///    and k·P2 are exact for |k| < 2¹² (|x| ≤ 4096 gives |k| ≤ 2608), and the
///    subtractions lose nothing; |r| ≤ π/4 (plus a rounding).
/// 2. On |r| ≤ π/4 the Taylor series: sin r = r − r³/3! + … − r¹¹/11! truncated
///    after r⁹ (next term ≤ 0.785¹¹/11! ≈ 1.8e-9) and cos r = 1 − r²/2 + … truncated
///    after r¹⁰ (next term ≤ 1.2e-10), both far below f32's 2⁻²⁴ ≈ 6e-8.
/// 3. The quadrant k mod 4 picks (sin, cos) from (±sin r, ±cos r).
///
/// Beyond |x| = 4096 (and for NaN or ±∞) it defers to `libm::sincosf`. Checked
/// against f64 sin/cos in the test `sincos_f32_is_within_two_ulp`.
pub fn sincos_f32(x: f32) -> (f32, f32) {
    // NaN and ±∞ go to libm too (which returns NaN).
    if x.is_nan() || x.abs() > 4096.0 {
        return libm::sincosf(x);
    }
    const FRAC_2_PI: f32 = core::f32::consts::FRAC_2_PI;
    const P1: f32 = 1.5703125;
    const P2: f32 = 4.837513e-4;
    const P3: f32 = 7.54979e-8;
    let half = if x >= 0.0 { 0.5 } else { -0.5 };
    // Truncation of x·2/π ± 1/2: round half away from zero; |k| ≤ 2608 fits i32.
    let k = (x * FRAC_2_PI + half) as i32;
    let kf = k as f32;
    let r = ((x - kf * P1) - kf * P2) - kf * P3;
    let z = r * r;
    let s =
        r + r * z * (-1.0 / 6.0 + z * (1.0 / 120.0 + z * (-1.0 / 5040.0 + z * (1.0 / 362880.0))));
    let c = 1.0
        + z * (-0.5
            + z * (1.0 / 24.0 + z * (-1.0 / 720.0 + z * (1.0 / 40320.0 + z * (-1.0 / 3628800.0)))));
    match k & 3 {
        0 => (s, c),
        1 => (c, -s),
        2 => (-s, -c),
        _ => (-c, s),
    }
}

#[cfg(test)]
mod tests {
    use super::sincos_f32;

    /// Over a dense grid of |x| ≤ 4096 (and the quadrant edges), within two f32
    /// ulps of 1 (2.4e-7) of f64's sin and cos of the same f32 input.
    #[test]
    fn sincos_f32_is_within_two_ulp() {
        let mut worst = 0.0f64;
        let mut check = |x: f32| {
            let (s, c) = sincos_f32(x);
            let (s64, c64) = libm::sincos(f64::from(x));
            let e = (f64::from(s) - s64).abs().max((f64::from(c) - c64).abs());
            assert!(
                e <= 2.0 * f64::from(f32::EPSILON),
                "x = {x}: sin {s} vs {s64}, cos {c} vs {c64}"
            );
            worst = worst.max(e);
        };
        let mut x = -4096.0f32;
        while x <= 4096.0 {
            check(x);
            x += 0.0137;
        }
        for k in -2000..2000 {
            let edge = k as f32 * core::f32::consts::FRAC_PI_4;
            for d in [-1e-6f32, 0.0, 1e-6] {
                check(edge + d);
            }
        }
        for x in [
            0.0f32,
            -0.0,
            1e-30,
            -1e-30,
            1e-8,
            0.5,
            1.0,
            1.5,
            core::f32::consts::PI,
            core::f32::consts::TAU,
        ] {
            check(x);
        }
        assert!(worst > 0.0);
        let (s, c) = sincos_f32(f32::NAN);
        assert!(s.is_nan() && c.is_nan());
        let (s, c) = sincos_f32(1.0e6);
        let (s64, c64) = libm::sincos(1.0e6);
        assert!((f64::from(s) - s64).abs() < 1e-6 && (f64::from(c) - c64).abs() < 1e-6);
    }
}
